/* ride_sweep.c - a sweep of any ride model (a built-in one or a model
 * file) run through libqcar's batch engine, its rows printed as
 * qcar sweep --model M --format csv prints them.
 *
 *   cc ride_sweep.c $(pkg-config --cflags --libs qcar) -o ride_sweep
 *   ./ride_sweep MODEL THREADS [NAME=RANGE...]
 *       e.g. ./ride_sweep half 2 kf=12000:24000:5 cr=800,1600
 *
 * The parameters not given keep the model's values; the road is class C
 * at 20 m/s with isotropic tracks, as qcar sweep's default. */
#include <qcar.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static qcar_status print_rows(void *ctx, const qcar_ride_design *rows, size_t n,
                              const char *text, size_t len)
{
	(void)rows, (void)n;
	return fwrite(text, 1, len, ctx) == len ? QCAR_OK : QCAR_EIO;
}

/* "NAME=RANGE": the range of the model's parameter NAME; 0 on success. */
static int set_range(qcar_ride_sweep *sweep, const char *arg)
{
	const qcar_ride *model = qcar_ride_sweep_model(sweep);
	const char *eq = strchr(arg, '=');
	char name[QCAR_RIDE_NAME_MAX];
	if (!eq || (size_t)(eq - arg) >= sizeof name) {
		fprintf(stderr, "ride_sweep: expected NAME=RANGE, got '%s'\n", arg);
		return 1;
	}
	memcpy(name, arg, (size_t)(eq - arg));
	name[eq - arg] = '\0';
	const int param = qcar_ride_param_index(model, name);
	if (param < 0) {
		fprintf(stderr, "ride_sweep: the model has no parameter '%s'\n", name);
		return 1;
	}
	qcar_range r;
	qcar_error err;
	if (qcar_range_parse_any(eq + 1, name, 0, &r, &err) != QCAR_OK ||
	    qcar_ride_sweep_set_range(sweep, param, &r, &err) != QCAR_OK) {
		fprintf(stderr, "ride_sweep: %s: %s\n", arg, err.message);
		return 1;
	}
	return 0;
}

int main(int argc, char **argv)
{
	const long threads = argc > 2 ? atol(argv[2]) : 0;
	if (argc < 3 || threads < 1) {
		fprintf(stderr, "usage: ride_sweep MODEL THREADS [NAME=RANGE...]\n");
		return 2;
	}
	qcar_ride *model = qcar_ride_alloc();
	qcar_error err;
	if (!model)
		return 1;
	qcar_status st = qcar_ride_builtin_text(argv[1]) ? qcar_ride_builtin(argv[1], model, &err)
	                                                 : qcar_ride_load(argv[1], model, &err);
	qcar_ride_sweep *sweep = NULL;
	if (st == QCAR_OK)
		st = qcar_ride_sweep_alloc(model, &sweep, &err);
	qcar_ride_free(model);   /* the plan holds its own copy */
	if (st != QCAR_OK) {
		fprintf(stderr, "ride_sweep: %s: %s\n", argv[1], err.message);
		return 2;
	}
	for (int i = 3; i < argc; i++)
		if (set_range(sweep, argv[i]) != 0) {
			qcar_ride_sweep_free(sweep);
			return 2;
		}
	uint64_t count;
	if (qcar_ride_sweep_count(sweep, &count) != QCAR_OK) {
		fprintf(stderr, "ride_sweep: too many designs\n");
		qcar_ride_sweep_free(sweep);
		return 2;
	}

	const size_t cap = qcar_batch_ride_header(sweep, NULL, 0) + 1;
	char *header = malloc(cap);
	if (!header)
		return 1;
	qcar_batch_ride_header(sweep, header, cap);
	printf("%s\n", header);
	free(header);
	qcar_batch_ride_options opt;
	memset(&opt, 0, sizeof opt);
	opt.i1 = count;
	opt.threads = threads;
	opt.want_text = 1;
	opt.sink = print_rows;
	opt.ctx = stdout;
	qcar_sweep_check check = qcar_sweep_check_init();
	st = qcar_batch_ride_run(sweep, &opt, &check, &err);
	qcar_ride_sweep_free(sweep);
	if (st != QCAR_OK) {
		fprintf(stderr, "ride_sweep: %s\n", err.message[0] ? err.message : qcar_strerror(st));
		return 1;
	}
	fprintf(stderr, "ride_sweep: %llu designs, %llu checked against the reference routes "
	        "(rows within %.2g)\n", (unsigned long long)count,
	        (unsigned long long)check.checked, check.max_rms_rel);
	return fflush(stdout) == 0 ? 0 : 1;
}
