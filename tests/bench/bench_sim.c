/* bench_sim.c - cost of the exact simulation per time step (4 states, all
 * 8 outputs), of the one-off discretisation, and of the cross-checks.
 * Figures are medians of several runs; ratios are against a plain
 * step-by-step loop measured in the same run.  No pass/fail. */
#include "bench.h"
#include <qcar.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { RUNS = 9, S = QCAR_SIG_COUNT };

static volatile double sink_guard;

/* The textbook loop: y = C x + D q and x = phi x + gamma q, one step at a
 * time, straight from the discrete model. */
static void plain_loop(const qcar_discrete *dm, const double *q, size_t n, double *y)
{
	double x[4] = { 0, 0, 0, 0 };
	for (size_t k = 0; k < n; k++) {
		for (int s = 0; s < S; s++) {
			double v = dm->d[s] * q[k];
			for (int j = 0; j < 4; j++)
				v += dm->c[s][j] * x[j];
			y[k * S + (size_t)s] = v;
		}
		double xn[4];
		for (int i = 0; i < 4; i++) {
			double v = dm->gamma0[i] * q[k];
			for (int j = 0; j < 4; j++)
				v += dm->phi[i][j] * x[j];
			xn[i] = v;
		}
		memcpy(x, xn, sizeof x);
	}
}

static qcar_status null_sink(void *ctx, size_t k0, size_t count, const double *q,
                             const double *y)
{
	(void)ctx; (void)k0; (void)q;
	sink_guard += y[(count - 1) * S + QCAR_SIG_BODY];
	return QCAR_OK;
}

typedef struct timing {
	double array_ns, stream_ns, plain_ns;
} timing;

static timing time_runs(const qcar_sim_plan *p, int reps)
{
	size_t n = qcar_sim_plan_samples(p);
	double *q = malloc(n * sizeof *q), *y = malloc(n * S * sizeof *y);
	double ta[RUNS], ts[RUNS], tp[RUNS];
	qcar_sim_plan_run(p, q, y);   /* warm up, and q for the plain loop */
	for (int r = 0; r < RUNS; r++) {
		double t0 = bench_now_s();
		for (int i = 0; i < reps; i++)
			qcar_sim_plan_run(p, q, y);
		double t1 = bench_now_s();
		for (int i = 0; i < reps; i++)
			qcar_sim_plan_stream(p, null_sink, NULL);
		double t2 = bench_now_s();
		for (int i = 0; i < reps; i++)
			plain_loop(&p->disc, q, n, y);
		double t3 = bench_now_s();
		sink_guard += y[S];
		ta[r] = (t1 - t0) / reps / (double)n * 1e9;
		ts[r] = (t2 - t1) / reps / (double)n * 1e9;
		tp[r] = (t3 - t2) / reps / (double)n * 1e9;
	}
	free(q);
	free(y);
	timing t = { bench_median(ta, RUNS), bench_median(ts, RUNS), bench_median(tp, RUNS) };
	return t;
}

int main(void)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m;
	qcar_model_init(&m, &v);
	qcar_input paper = qcar_input_paper();
	qcar_sim_plan p;

	printf("exact simulation, 4 states, all %d outputs (ns per time step, median of %d)\n",
	       S, RUNS);
	printf("%-34s %10s %10s %12s %10s\n", "case", "arrays", "streamed", "plain loop*",
	       "speed-up");
	struct { const char *name; qcar_input_kind kind; double dt, dur; int reps; } cases[] = {
		{ "paper pulse, 5001 samples", QCAR_INPUT_PULSE, 0.001, 5.0, 200 },
		{ "pulse, 10^6 samples", QCAR_INPUT_PULSE, 0.0001, 100.0, 2 },
		{ "sine (sin per sample), 10^6", QCAR_INPUT_SINE, 0.0001, 100.0, 2 },
	};
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		qcar_input in = paper;
		in.kind = cases[c].kind;
		if (qcar_sim_plan_init(&p, &m, &in, cases[c].dt, cases[c].dur, NULL) != QCAR_OK)
			return 1;
		timing t = time_runs(&p, cases[c].reps);
		printf("%-34s %10.2f %10.2f %12.2f %9.2fx\n", cases[c].name, t.array_ns, t.stream_ns,
		       t.plain_ns, t.plain_ns / t.array_ns);
	}

	printf("* one step at a time from the discrete model, q precomputed (no sin)\n");
	printf("\none-off costs (microseconds per call, median of %d)\n", RUNS);
	double te[RUNS], tz[RUNS], tf[RUNS], tsn[RUNS], tpl[RUNS];
	qcar_expm_workspace *ws = qcar_expm_workspace_alloc(4);
	double a[16], e[16];
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++)
			a[i * 4 + j] = m.a[i][j] * 0.001;
	enum { CALLS = 2000 };
	qcar_discrete d;
	for (int r = 0; r < RUNS; r++) {
		double t0 = bench_now_s();
		for (int i = 0; i < CALLS; i++)
			qcar_expm_compute(4, a, e, NULL, ws);
		double t1 = bench_now_s();
		for (int i = 0; i < CALLS; i++)
			qcar_discrete_init(&d, &m, 0.001, QCAR_HOLD_ZERO);
		double t2 = bench_now_s();
		for (int i = 0; i < CALLS; i++)
			qcar_discrete_init(&d, &m, 0.001, QCAR_HOLD_FIRST);
		double t3 = bench_now_s();
		for (int i = 0; i < CALLS; i++)
			qcar_sim_plan_init(&p, &m, &paper, 0.001, 5.0, NULL);
		double t4 = bench_now_s();
		for (int i = 0; i < CALLS; i++)
			qcar_discrete_init_sine(&d, &m, 0.001, 6.283185307179586);
		double t5 = bench_now_s();
		sink_guard += e[0] + d.phi[0][0];
		te[r] = (t1 - t0) / CALLS * 1e6;
		tz[r] = (t2 - t1) / CALLS * 1e6;
		tf[r] = (t3 - t2) / CALLS * 1e6;
		tpl[r] = (t4 - t3) / CALLS * 1e6;
		tsn[r] = (t5 - t4) / CALLS * 1e6;
	}
	qcar_expm_workspace_free(ws);
	printf("  expm of A dt (4 x 4)                 %8.3f\n", bench_median(te, RUNS));
	printf("  ZOH discretisation (5 x 5 expm)      %8.3f\n", bench_median(tz, RUNS));
	printf("  FOH discretisation (6 x 6 expm)      %8.3f\n", bench_median(tf, RUNS));
	printf("  sinusoidal hold (6 x 6 expm)         %8.3f\n", bench_median(tsn, RUNS));
	printf("  plan for the paper's pulse           %8.3f\n", bench_median(tpl, RUNS));

	printf("\ncross-checks on the paper's pulse (ns per sample, median of %d)\n", RUNS);
	qcar_sim_plan_init(&p, &m, &paper, 0.001, 5.0, NULL);
	double tm[RUNS], td[RUNS];
	qcar_sim_check c1, c2;
	qcar_modes_workspace *mws = qcar_modes_workspace_alloc();
	for (int r = 0; r < RUNS; r++) {
		double t0 = bench_now_s();
		qcar_sim_check_modal(&p, &c1, mws);
		double t1 = bench_now_s();
		qcar_sim_check_dopri(&p, QCAR_SIM_DOPRI_RTOL, QCAR_SIM_DOPRI_ATOL, &c2);
		double t2 = bench_now_s();
		tm[r] = (t1 - t0) / 5001.0 * 1e9;
		td[r] = (t2 - t1) / 5001.0 * 1e9;
	}
	qcar_modes_workspace_free(mws);
	timing t = time_runs(&p, 50);
	double mm = bench_median(tm, RUNS), dd = bench_median(td, RUNS);
	printf("  modal (eigen-decomposition)          %8.1f   %6.1fx the exact run; largest "
	       "relative difference %.2e\n", mm, mm / t.array_ns, c1.max_rel_diff);
	printf("  Dormand-Prince, rtol 1e-10           %8.1f   %6.1fx the exact run; largest "
	       "relative difference %.2e, %ld steps\n", dd, dd / t.array_ns, c2.max_rel_diff,
	       c2.steps);
	printf("\n(for scale: SciPy 1.10 lsim ~4700 ns and GNU Octave 7 lsim\n"
	       " ~11000 ns per step on this machine; not measured here)\n");
	return sink_guard == 12345.678 ? 1 : 0;
}
