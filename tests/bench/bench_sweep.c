/* bench_sweep.c - designs per second per thread of qcar_sweep_eval over
 * random designs in the ranges of issue 14 (m1 20-200 kg, m2 100-2000
 * kg, K 5e3-2e5 N/m, C 0-2e4 N s/m, Kt 5e4-1e6 N/m), split into its
 * parts (drawing the design, the quartic modes, the Lyapunov metrics)
 * beside dgeev's modes and the Schur route's metrics measured in the same
 * run; issue 22's target of 10^6 designs a second per core; two threads
 * against one; Pareto offers per second for two and three objectives.
 * Medians of several runs.  Figures only. */
#include "bench.h"
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qcar.h"

enum { DESIGNS = 20000, RUNS = 7, OFFERS = 1000000 };

static volatile double sink;

static qcar_sweep issue_sweep(uint64_t n)
{
	qcar_space s;
	memset(&s, 0, sizeof s);
	const char *text[QCAR_PARAM_COUNT] = { "20:200", "100:2000", "5e3:2e5", "0:2e4", "5e4:1e6" };
	for (int p = 0; p < QCAR_PARAM_COUNT; p++)
		if (qcar_range_parse(text[p], (qcar_param)p, 1, &s.range[p], NULL) != QCAR_OK)
			exit(1);
	s.random_n = n;
	s.seed = 20261215;
	return qcar_sweep_default(&s);
}

static double median_of(double *v)
{
	return bench_median(v, RUNS);
}

typedef struct job {
	const qcar_sweep *sw;
	uint64_t i0, i1;
	qcar_design *rows;
	qcar_sweep_workspace *ws;
} job;

static void *run_job(void *arg)
{
	job *j = arg;
	qcar_sweep_check c = qcar_sweep_check_init();
	if (qcar_sweep_eval(j->sw, j->i0, j->i1, j->rows, j->ws, &c, NULL) != QCAR_OK)
		exit(1);
	return NULL;
}

/* Offers per second of rows[0 .. n) (indices made distinct per pass). */
static double time_pareto(const qcar_design *rows, size_t n, const qcar_sweep_value *obj,
                          int n_obj, size_t *front)
{
	qcar_pareto *f = qcar_pareto_alloc(obj, n_obj);
	if (!f)
		exit(1);
	const double t0 = bench_now_s();
	for (size_t i = 0; i < n; i++)
		if (qcar_pareto_add(f, &rows[i]) != QCAR_OK)
			exit(1);
	const double t = bench_now_s() - t0;
	qcar_pareto_designs(f, front);
	qcar_pareto_free(f);
	return (double)n / t;
}

int main(void)
{
	qcar_sweep sw = issue_sweep(DESIGNS);
	qcar_design *rows = malloc(DESIGNS * sizeof *rows);
	qcar_vehicle *v = malloc(DESIGNS * sizeof *v);
	qcar_model *model = malloc(DESIGNS * sizeof *model);
	qcar_sweep_workspace *ws = qcar_sweep_workspace_alloc(), *ws2 = qcar_sweep_workspace_alloc();
	qcar_modes_workspace *mws = qcar_modes_workspace_alloc();
	if (!rows || !v || !model || !ws || !ws2 || !mws)
		return 1;
	for (uint64_t i = 0; i < DESIGNS; i++)
		if (qcar_space_design(&sw.space, i, &v[i]) != QCAR_OK ||
		    qcar_model_init(&model[i], &v[i]) != QCAR_OK)
			return 1;

	double draw[RUNS], quartic[RUNS], dgeev[RUNS], lyap[RUNS], eval[RUNS], every[RUNS];
	double schur[RUNS], ratio_schur[RUNS], eval_cpu[RUNS];
	double two[RUNS], ratio2[RUNS];
	for (int r = 0; r < RUNS; r++) {
		double t0 = bench_now_s();
		for (uint64_t i = 0; i < DESIGNS; i++) {
			qcar_vehicle x;
			qcar_space_design(&sw.space, i, &x);
			sink += x.spring_n_m;
		}
		double t1 = bench_now_s();
		draw[r] = (t1 - t0) / DESIGNS * 1e9;

		t0 = bench_now_s();
		for (int i = 0; i < DESIGNS; i++) {
			qcar_modes_brief b;
			if (qcar_modes_quartic(&v[i], &b, mws) != QCAR_OK)
				return 1;
			sink += b.n_osc ? b.osc[0].fn_hz : 0.0;
		}
		t1 = bench_now_s();
		quartic[r] = DESIGNS / (t1 - t0);

		t0 = bench_now_s();
		for (int i = 0; i < DESIGNS; i++) {
			qcar_modes m;
			if (qcar_modes_compute(&model[i], &m, mws) != QCAR_OK)
				return 1;
			sink += m.pole[0].fn_hz;
		}
		t1 = bench_now_s();
		dgeev[r] = DESIGNS / (t1 - t0);

		t0 = bench_now_s();
		for (int i = 0; i < DESIGNS; i++) {
			double rms[QCAR_ROAD_METRIC_COUNT];
			qcar_model m;
			qcar_model_init(&m, &v[i]);
			if (v[i].damping_ns_m > 0.0 && qcar_road_lyapunov(&m, &sw.road, rms, NULL) == QCAR_OK)
				sink += rms[0];
		}
		t1 = bench_now_s();
		lyap[r] = DESIGNS / (t1 - t0);

		/* the baseline of the metrics: Bartels-Stewart through LAPACK */
		t0 = bench_now_s();
		for (int i = 0; i < DESIGNS; i++) {
			double rms[QCAR_ROAD_METRIC_COUNT];
			qcar_model m;
			qcar_model_init(&m, &v[i]);
			if (v[i].damping_ns_m > 0.0 &&
			    qcar_road_lyapunov_schur(&m, &sw.road, rms, NULL) == QCAR_OK)
				sink += rms[0];
		}
		t1 = bench_now_s();
		schur[r] = DESIGNS / (t1 - t0);
		ratio_schur[r] = lyap[r] / schur[r];

		qcar_sweep_check c = qcar_sweep_check_init();
		sw.check_all = 0;
		const double c0 = bench_cpu_s();
		t0 = bench_now_s();
		if (qcar_sweep_eval(&sw, 0, DESIGNS, rows, ws, &c, NULL) != QCAR_OK)
			return 1;
		t1 = bench_now_s();
		eval[r] = DESIGNS / (t1 - t0);
		eval_cpu[r] = DESIGNS / (bench_cpu_s() - c0);

		sw.check_all = 1;
		t0 = bench_now_s();
		if (qcar_sweep_eval(&sw, 0, DESIGNS, rows, ws, &c, NULL) != QCAR_OK)
			return 1;
		t1 = bench_now_s();
		every[r] = DESIGNS / (t1 - t0);
		sw.check_all = 0;

		/* two threads, half each, against one thread on the same designs */
		job j[2] = { { &sw, 0, DESIGNS / 2, rows, ws }, { &sw, DESIGNS / 2, DESIGNS,
		                                                     rows + DESIGNS / 2, ws2 } };
		pthread_t tid[2];
		t0 = bench_now_s();
		for (int k = 0; k < 2; k++)
			if (pthread_create(&tid[k], NULL, run_job, &j[k]) != 0)
				return 1;
		for (int k = 0; k < 2; k++)
			pthread_join(tid[k], NULL);
		t1 = bench_now_s();
		two[r] = DESIGNS / (t1 - t0);
		ratio2[r] = two[r] / eval[r];
	}

	/* Pareto: the evaluated rows, offered under OFFERS distinct indices
	 * (each pass over the rows scaled a little so that passes differ). */
	qcar_design *offer = malloc(OFFERS * sizeof *offer);
	if (!offer)
		return 1;
	for (size_t i = 0; i < OFFERS; i++) {
		offer[i] = rows[i % DESIGNS];
		offer[i].index = i;
		const double scale = 1.0 + 1e-3 * (double)(i / DESIGNS);
		for (int c = 0; c < QCAR_SWEEP_VALUE_COUNT; c++)
			offer[i].value[c] *= scale;
	}
	const qcar_sweep_value obj[3] = { QCAR_SWEEP_BODY_ACC_WK, QCAR_SWEEP_TIRE_LOAD_RATIO,
		                              QCAR_SWEEP_TRAVEL };
	double p2[RUNS], p3[RUNS], b2[RUNS], b3[RUNS];
	size_t h2 = 0, h3 = 0, hb2 = 0, hb3 = 0;
	for (int r = 0; r < RUNS; r++) {
		p2[r] = time_pareto(offer, OFFERS, obj, 2, &h2);
		p3[r] = time_pareto(offer, OFFERS / 10, obj, 3, &h3);
	}
	/* A hard case: points in a thin band along f + g = 1 (and f + g + t
	 * = 1), so that the front is large and keeps changing. */
	uint64_t x = 88172645463325252u;
	for (size_t i = 0; i < OFFERS; i++) {
		double u[3];
		for (int k = 0; k < 3; k++) {
			x ^= x >> 12;
			x ^= x << 25;
			x ^= x >> 27;
			u[k] = (double)((x * 2685821657736338717u) >> 11) * 0x1p-53;
		}
		offer[i].value[obj[0]] = u[0];
		offer[i].value[obj[1]] = 1.0 - u[0] + 1e-4 * u[1];
		offer[i].value[obj[2]] = u[2];
		offer[i].feasible = 1;
	}
	for (int r = 0; r < RUNS; r++) {
		b2[r] = time_pareto(offer, OFFERS, obj, 2, &hb2);
		b3[r] = time_pareto(offer, OFFERS / 100, obj, 3, &hb3);
	}

	printf("sweep, %d random designs (m1 20-200 kg, m2 100-2000 kg, K 5e3-2e5 N/m,\n"
	       "C 0-2e4 N s/m, Kt 5e4-1e6 N/m), class C at 20 m/s, median of %d runs:\n",
	       DESIGNS, RUNS);
	const double e = median_of(eval), q = median_of(quartic), d = median_of(dgeev);
	const double ec = median_of(eval_cpu);
	printf("  qcar_sweep_eval, one thread:   %9.0f designs/s  (%.0f ns each; %.0f designs per "
	       "second of CPU time)\n", e, 1e9 / e, ec);
	printf("    drawing the design:          %9.1f ns\n", median_of(draw));
	printf("    modes, quartic path:         %9.0f designs/s  (%.0f ns each)\n", q, 1e9 / q);
	printf("    modes, dgeev (baseline):     %9.0f designs/s  (%.0f ns each; quartic %.1fx)\n",
	       d, 1e9 / d, q / d);
	const double l = median_of(lyap), ls = median_of(schur);
	printf("    ride metrics, Lyapunov:      %9.0f designs/s  (%.0f ns each)\n", l, 1e9 / l);
	printf("    the same, Schur route (LAPACK, baseline): %.0f designs/s  (%.0f ns each; "
	       "direct %.1fx, median ratio)\n", ls, 1e9 / ls, median_of(ratio_schur));
	const double a = median_of(every);
	printf("  with every design checked:     %9.0f designs/s  (%.0f ns each)\n", a, 1e9 / a);
	printf("  two threads, half each:        %9.0f designs/s  (%.2fx one thread, median ratio)\n",
	       median_of(two), median_of(ratio2));
	/* per core: the CPU time of the thread, which other processes on a
	 * shared core inflate less than the wall clock */
	printf("  target (issue 22): qcar_sweep_eval >= 1e6 designs per second of one core's CPU "
	       "time: %s\n", ec >= 1e6 ? "met" : "NOT MET");
	printf("pareto, offers per second:\n");
	printf("  2 objectives (body_acc_wk, tire_load_ratio), %d offers: %.3g/s, front %zu\n",
	       OFFERS, median_of(p2), h2);
	printf("  3 objectives (+ travel), %d offers:                %.3g/s, front %zu\n",
	       OFFERS / 10, median_of(p3), h3);
	printf("  a thin band along f + g = 1, 2 objectives, %d offers:   %.3g/s, front %zu\n",
	       OFFERS, median_of(b2), hb2);
	printf("  the same, third objective uniform, %d offers:           %.3g/s, front %zu\n",
	       OFFERS / 100, median_of(b3), hb3);
	free(offer);
	free(rows);
	free(v);
	free(model);
	qcar_sweep_workspace_free(ws);
	qcar_sweep_workspace_free(ws2);
	qcar_modes_workspace_free(mws);
	return sink == 0.0;
}
