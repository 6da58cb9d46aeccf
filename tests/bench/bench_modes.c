/* bench_modes.c - modal analyses per second on one core, over a sweep of C. */
#include "bench.h"
#include <qcar.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

int main(void)
{
	enum { SWEEP = 20000, RUNS = 7 };
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	if (!ws)
		return 1;
	qcar_vehicle v = qcar_vehicle_table1();
	double rate[RUNS], build[RUNS], sink = 0.0;
	for (int r = 0; r < RUNS; r++) {
		/* Baseline in the same run: building the model alone. */
		double t0 = bench_now_s();
		for (int i = 0; i < SWEEP; i++) {
			v.damping_ns_m = 100.0 + 5.0 * i;
			qcar_model m;
			qcar_model_init(&m, &v);
			sink += m.a[2][2];
		}
		double t1 = bench_now_s();
		for (int i = 0; i < SWEEP; i++) {
			v.damping_ns_m = 100.0 + 5.0 * i;   /* 100 .. 100100 N s/m */
			qcar_model m;
			qcar_modes modes;
			qcar_model_init(&m, &v);
			if (qcar_modes_compute(&m, &modes, ws) != QCAR_OK)
				return 1;
			sink += modes.pole[0].fn_hz;
		}
		double t2 = bench_now_s();
		build[r] = (t1 - t0) / SWEEP * 1e9;
		rate[r] = SWEEP / (t2 - t1);
	}
	qsort(rate, RUNS, sizeof rate[0], bench_cmp);
	qsort(build, RUNS, sizeof build[0], bench_cmp);
	printf("modal analysis (dgeev, eigenvectors, labels, residuals), sweep of %d C values:\n",
	       SWEEP);
	printf("  median %.0f analyses/s on one core (min %.0f, max %.0f over %d runs)\n",
	       rate[RUNS / 2], rate[0], rate[RUNS - 1], RUNS);
	printf("  = %.0f ns per analysis; model build alone %.1f ns (median)\n",
	       1e9 / rate[RUNS / 2], build[RUNS / 2]);
	printf("  target >= 300000/s; for scale SciPy eigvals ~55000/s, Octave damp ~2800/s\n");
	qcar_modes_workspace_free(ws);
	return sink == 0.0 ? 1 : 0;
}
