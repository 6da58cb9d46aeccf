/* natfreq.c - print the natural frequencies of a quarter-car with libqcar.
 *
 *   cc natfreq.c $(pkg-config --cflags --libs qcar) -o natfreq
 *   ./natfreq [vehicle.ini]
 */
#include <qcar.h>
#include <stdio.h>

int main(int argc, char **argv)
{
	qcar_vehicle vehicle = qcar_vehicle_table1();
	if (argc > 1) {
		qcar_error err;
		qcar_status st = qcar_vehicle_load(argv[1], &vehicle, &err);
		if (st != QCAR_OK) {
			fprintf(stderr, "natfreq: %s:%d: %s\n", argv[1], err.line, err.message);
			return 2;
		}
	}
	qcar_model model;
	qcar_status st = qcar_model_init(&model, &vehicle);
	if (st != QCAR_OK) {
		fprintf(stderr, "natfreq: %s\n", qcar_strerror(st));
		return 2;
	}
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	qcar_modes modes;
	st = ws ? qcar_modes_compute(&model, &modes, ws) : QCAR_ENOMEM;
	qcar_modes_workspace_free(ws);
	if (st != QCAR_OK) {
		fprintf(stderr, "natfreq: %s\n", qcar_strerror(st));
		return 1;
	}
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &modes.pole[i];
		if (p->im < 0.0)
			continue;   /* one line per mode */
		printf("%-9s %.4f Hz  zeta %.4f\n", qcar_mode_label_name(p->label), p->fn_hz, p->zeta);
	}
	return 0;
}
