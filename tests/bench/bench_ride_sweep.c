/* bench_ride_sweep.c - a ride model's sweep per design, single core: the
 * half car with the rear wheel's delay, every road row exact (Wk, We and
 * the seat's total included) and the modes, by qcar_ride_sweep_eval; where
 * the time goes (the assembly, dgeev's eigenvalues alone and with
 * vectors, the rest of the kernel); the same design by the library's
 * reference routes (qcar_ride_modes_compute and
 * qcar_ride_road_lyapunov_rows, each with its own eigen-decomposition);
 * the whole engine with its CSV text on one and two threads; the full
 * car, exact on identical tracks and by quadrature on isotropic ones.
 * Designs drawn as tests/bench/peers/ride_sweep.py draws its own (kf, kr,
 * cf, cr +-30 %).  CPU time, minima of several runs; figures only. */
#include "bench.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/core_private.h"

enum { N = 4096, RUNS = 7 };

static volatile double sink;

static qcar_ride_sweep *plan(const char *model, qcar_coherence coherence, uint64_t n)
{
	qcar_ride *m = qcar_ride_alloc();
	qcar_error err;
	qcar_ride_sweep *s = NULL;
	if (!m || qcar_ride_builtin(model, m, &err) != QCAR_OK ||
	    qcar_ride_sweep_alloc(m, &s, &err) != QCAR_OK)
		abort();
	static const char *const name[] = { "kf", "kr", "cf", "cr" };
	for (int i = 0; i < 4; i++) {
		const int p = qcar_ride_param_index(m, name[i]);
		const double x = m->param[p].value;
		char text[64];
		snprintf(text, sizeof text, "%.17g:%.17g", 0.7 * x, 1.3 * x);
		qcar_range r;
		if (qcar_range_parse_any(text, name[i], 1, &r, &err) != QCAR_OK ||
		    qcar_ride_sweep_set_range(s, p, &r, &err) != QCAR_OK)
			abort();
	}
	qcar_ride_sweep_set_random(s, n, 1);
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	if (qcar_ride_sweep_set_road(s, &road, coherence) != QCAR_OK)
		abort();
	qcar_ride_free(m);
	return s;
}

/* Seconds per design of qcar_ride_sweep_eval over n designs, the minimum
 * of RUNS. */
static double per_design(const qcar_ride_sweep *s, uint64_t n)
{
	qcar_ride_design *rows = qcar_ride_designs_alloc(s, (size_t)n);
	qcar_ride_sweep_workspace *ws = qcar_ride_sweep_workspace_alloc(s);
	qcar_error err;
	double best = INFINITY;
	for (int r = 0; r < RUNS; r++) {
		const double t0 = bench_cpu_s();
		if (qcar_ride_sweep_eval(s, 0, n, rows, ws, NULL, &err) != QCAR_OK)
			abort();
		best = fmin(best, bench_cpu_s() - t0);
		sink += rows[n - 1].value[0];
	}
	qcar_ride_sweep_workspace_free(ws);
	qcar_ride_designs_free(rows);
	return best / (double)n;
}

/* The parts, each over the n designs' models: assembly; dgeev's
 * eigenvalues alone, and with vectors; the reference routes. */
typedef struct parts {
	double assemble, values, vectors, reference;
} parts;

static parts split(const qcar_ride_sweep *s, uint64_t n)
{
	const qcar_ride *base = qcar_ride_sweep_model(s);
	qcar_ride *m = qcar_ride_alloc();
	qcar_ride_modes *md = malloc(sizeof *md);
	qcar_road road;
	qcar_coherence coh;
	qcar_ride_sweep_road(s, &road, &coh);
	qcar_ride_copy(m, base);
	const int ns = base->nstate;
	int lwork;
	core_lapack_dgeev_lwork(ns, &lwork);
	double *work = malloc(sizeof(double) * (size_t)lwork);
	double a[QCAR_RIDE_MAX_STATE * QCAR_RIDE_MAX_STATE], vr[QCAR_RIDE_MAX_STATE * QCAR_RIDE_MAX_STATE];
	double wr[QCAR_RIDE_MAX_STATE], wi[QCAR_RIDE_MAX_STATE], rms[QCAR_RIDE_ROAD_MAX_ROWS];
	double x[QCAR_RIDE_MAX_PARAM];
	parts t = { INFINITY, INFINITY, INFINITY, INFINITY };
	for (int r = 0; r < RUNS; r++) {
		double ta = 0.0, tv = 0.0, tw = 0.0, tr = 0.0;
		for (uint64_t i = 0; i < n; i++) {
			qcar_ride_sweep_design(s, i, x);
			double t0 = bench_cpu_s();
			for (int p = 0; p < base->nparam; p++)
				if (qcar_ride_sweep_range(s, p))
					qcar_ride_set(m, base->param[p].name, x[p], NULL);
			qcar_ride_assemble(m, NULL);
			double t1 = bench_cpu_s();
			for (int k = 0; k < ns * ns; k++)
				a[k] = m->a[(k % ns) * ns + k / ns];
			core_lapack_dgeev_values(ns, a, wr, wi, work, lwork);
			double t2 = bench_cpu_s();
			for (int k = 0; k < ns * ns; k++)
				a[k] = m->a[(k % ns) * ns + k / ns];
			core_lapack_dgeev(ns, a, wr, wi, vr, work, lwork);
			double t3 = bench_cpu_s();
			qcar_ride_modes_compute(m, md);
			qcar_ride_road_lyapunov_rows(m, &road, QCAR_COHERENCE_IDENTICAL, rms);
			double t4 = bench_cpu_s();
			ta += t1 - t0, tv += t2 - t1, tw += t3 - t2, tr += t4 - t3;
			sink += wr[0] + rms[0];
		}
		t.assemble = fmin(t.assemble, ta / (double)n);
		t.values = fmin(t.values, tv / (double)n);
		t.vectors = fmin(t.vectors, tw / (double)n);
		t.reference = fmin(t.reference, tr / (double)n);
	}
	free(work);
	free(md);
	qcar_ride_free(m);
	return t;
}

static qcar_status drop(void *ctx, const qcar_ride_design *rows, size_t n, const char *text,
                        size_t len)
{
	(void)ctx, (void)rows, (void)n, (void)text;
	sink += (double)len;
	return QCAR_OK;
}

/* CPU seconds per design of the engine with the rows' text (every
 * thread's), and the wall seconds into *wall. */
static double engine(const qcar_ride_sweep *s, uint64_t n, long threads, double *wall)
{
	const qcar_batch_ride_options opt = { 0, n, threads, 1, drop, NULL, 0, NULL };
	double best = INFINITY;
	*wall = INFINITY;
	for (int r = 0; r < 3; r++) {
		qcar_error err;
		const double t0 = bench_cpu_s(), w0 = bench_now_s();
		if (qcar_batch_ride_run(s, &opt, NULL, &err) != QCAR_OK)
			abort();
		best = fmin(best, bench_cpu_s() - t0);
		*wall = fmin(*wall, (bench_now_s() - w0) / (double)n);
	}
	return best / (double)n;
}

int main(void)
{
	qcar_ride_sweep *half = plan("half", QCAR_COHERENCE_ISOTROPIC, 4 * N);
	const double t_half = per_design(half, N);
	const parts p = split(half, N);
	double w_one, w_two;
	const double t_one = engine(half, 4 * N, 1, &w_one), t_two = engine(half, 4 * N, 2, &w_two);
	qcar_ride_sweep *full = plan("full", QCAR_COHERENCE_IDENTICAL, N);
	const double t_full = per_design(full, N / 4);
	qcar_ride_sweep *iso = plan("full", QCAR_COHERENCE_ISOTROPIC, N);
	const double t_iso = per_design(iso, 64);
	printf("half car with delay, %d designs (kf, kr, cf, cr +-30 %%), every road row "
	       "exact and the modes, CPU time per design (minimum of %d runs):\n", N, RUNS);
	printf("  qcar_ride_sweep_eval                              %8.2f us\n", 1e6 * t_half);
	printf("    of which the assembly (qcar_ride_set, assemble)  %8.2f us\n",
	       1e6 * p.assemble);
	printf("    of which dgeev, eigenvalues alone               %8.2f us"
	       "  (with vectors %.2f us)\n", 1e6 * p.values, 1e6 * p.vectors);
	printf("    the rest: vectors, statics, modal sums, rows    %8.2f us\n",
	       1e6 * (t_half - p.assemble - p.values));
	printf("  the library's reference routes on the assembled design, qcar_ride_modes_compute +\n"
	       "    qcar_ride_road_lyapunov_rows                    %8.2f us  (%.1fx the sweep "
	       "beyond the assembly)\n", 1e6 * p.reference, p.reference / (t_half - p.assemble));
	printf("  the engine with the CSV text, %d designs, CPU (wall) per design: 1 thread "
	       "%.2f us (%.2f), 2 threads %.2f us (%.2f)\n", 4 * N, 1e6 * t_one, 1e6 * w_one,
	       1e6 * t_two, 1e6 * w_two);
	printf("full car, every row: identical tracks (exact) %.2f us, isotropic (quadrature) "
	       "%.0f us\n", 1e6 * t_full, 1e6 * t_iso);
	qcar_ride_sweep_free(half);
	qcar_ride_sweep_free(full);
	qcar_ride_sweep_free(iso);
	return sink == 12345.0;
}
