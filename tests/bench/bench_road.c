/* bench_road.c - cost of the routes of qcar road on Table 1, class C at
 * 20 m/s: the six Lyapunov metrics (Wk included), the quadrature, the
 * default simulation (600 s at 1 ms) with and without its Welch estimates,
 * and the whole study; the synthesis's transform of 600,250 points split
 * in four steps beside FFTW's own plan of that length (the baseline, in
 * the same runs).  Figures only; medians of several runs. */
#include "bench.h"
#include <complex.h>
#include <stdio.h>

#include "qcar.h"
#include "core/core_private.h"

enum { RUNS = 9 };

static volatile double sink;
static qcar_model model;
static qcar_road road;

typedef qcar_status (*lyapunov_fn)(const qcar_model *, const qcar_road *, double *, double *);

/* Per call, the residual asked for or not. */
static double time_lyapunov(lyapunov_fn f, int residual)
{
	const int n = 20000;
	double rms[QCAR_ROAD_METRIC_COUNT], res = 0.0;
	const double t0 = bench_now_s();
	for (int i = 0; i < n; i++) {
		f(&model, &road, rms, residual ? &res : NULL);
		sink += rms[0] + res;
	}
	return (bench_now_s() - t0) / n;
}

static double time_quadrature(double *cpu)
{
	const int n = 200;
	qcar_road_quad q;
	const double c0 = bench_cpu_s(), t0 = bench_now_s();
	for (int i = 0; i < n; i++) {
		qcar_road_quadrature(&model, &road, &q);
		sink += q.rms[0];
	}
	*cpu = (bench_cpu_s() - c0) / n;
	return (bench_now_s() - t0) / n;
}

/* Wall time; *cpu the CPU time of the same call. */
static double time_simulation(int welch, double *cpu)
{
	qcar_road_sim_options o = qcar_road_sim_options_default();
	o.welch = welch;
	qcar_road_sim s;
	const double c0 = bench_cpu_s(), t0 = bench_now_s();
	qcar_road_simulate(&model, &road, &o, &s, NULL);
	const double t = bench_now_s() - t0;
	*cpu = bench_cpu_s() - c0;
	sink += s.rms[0];
	qcar_road_sim_free(&s);
	return t;
}

/* CPU time of one c2r of the default record's length, planned, executed
 * and destroyed as the synthesis does: split (core_fftw_c2r_split) or by
 * FFTW's plan of the whole length.  The arrays are the synthesis's (huge
 * pages), allocated outside the timing. */
static double time_c2r(int split)
{
	enum { N = 600250 };
	const size_t bytes = (N / 2 + 1) * sizeof(double complex);
	double complex *x = core_fftw_alloc_huge(bytes);
	double *q = core_fftw_alloc_huge(N * sizeof(double));
	if (!x || !q)
		return 0.0;
	for (size_t k = 0; k <= N / 2; k++)
		x[k] = CMPLX(1.0 / (double)(k + 1), 0.5 / (double)(k + 1));
	const double c0 = bench_cpu_s();
	if (split) {
		core_fftw_c2r_split(N, x, q);
	} else {
		core_fftw_plan *p = NULL;
		if (core_fftw_c2r_plan(N, x, q, &p) == QCAR_OK)
			core_fftw_c2r_execute(p, x, q);
		core_fftw_destroy(p);
	}
	const double t = bench_cpu_s() - c0;
	sink += q[1];
	core_fftw_free_huge(x, bytes);
	core_fftw_free_huge(q, N * sizeof(double));
	return t;
}

static double time_study(double *cpu)
{
	const qcar_vehicle v = qcar_vehicle_table1();
	qcar_road_options o = qcar_road_options_default();
	qcar_road_result r;
	const double c0 = bench_cpu_s(), t0 = bench_now_s();
	qcar_road_study(&v, &o, &r, NULL);
	const double t = bench_now_s() - t0;
	*cpu = bench_cpu_s() - c0;
	sink += r.exact[0];
	qcar_road_result_free(&r);
	return t;
}

int main(void)
{
	const qcar_vehicle v = qcar_vehicle_table1();
	if (qcar_model_init(&model, &v) != QCAR_OK)
		return 1;
	road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	double t[5][RUNS], ly[3][RUNS], ratio[RUNS], cpu[4][RUNS], c2r[2][RUNS], c2r_ratio[RUNS];
	for (int r = 0; r < RUNS; r++) {
		ly[0][r] = time_lyapunov(qcar_road_lyapunov_schur, 0);
		ly[1][r] = time_lyapunov(qcar_road_lyapunov, 1);
		t[0][r] = time_lyapunov(qcar_road_lyapunov, 0);
		ratio[r] = ly[0][r] / t[0][r];
		t[1][r] = time_quadrature(&cpu[3][r]);
		t[2][r] = time_simulation(0, &cpu[0][r]);
		t[3][r] = time_simulation(1, &cpu[1][r]);
		t[4][r] = time_study(&cpu[2][r]);
		c2r[0][r] = time_c2r(0);
		c2r[1][r] = time_c2r(1);
		c2r_ratio[r] = c2r[1][r] / c2r[0][r];
	}
	printf("road, Table 1, class C, 20 m/s (median of %d runs)\n", RUNS);
	printf("  lyapunov, six metrics with Wk   %8.2f us (direct route; with its residual %.2f us)\n",
	       1e6 * bench_median(t[0], RUNS), 1e6 * bench_median(ly[1], RUNS));
	printf("  lyapunov by LAPACK's Schur form %8.2f us (%.2fx the direct route, paired median)\n",
	       1e6 * bench_median(ly[0], RUNS), bench_median(ratio, RUNS));
	printf("  quadrature, six metrics         %8.1f us (CPU %.1f us)\n", 1e6 * bench_median(t[1], RUNS),
	       1e6 * bench_median(cpu[3], RUNS));
	printf("  simulation 600 s at 1 ms        %8.1f ms (CPU %.1f ms)\n", 1e3 * bench_median(t[2], RUNS),
	       1e3 * bench_median(cpu[0], RUNS));
	printf("  simulation with Welch           %8.1f ms (CPU %.1f ms)\n", 1e3 * bench_median(t[3], RUNS),
	       1e3 * bench_median(cpu[1], RUNS));
	printf("  the study (three routes)        %8.1f ms (CPU %.1f ms)\n", 1e3 * bench_median(t[4], RUNS),
	       1e3 * bench_median(cpu[2], RUNS));
	printf("  c2r of 600,250, FFTW's plan     %8.1f ms CPU (planned, executed, destroyed)\n",
	       1e3 * bench_median(c2r[0], RUNS));
	printf("  c2r of 600,250, split           %8.1f ms CPU (%.2fx FFTW's plan, paired median)\n",
	       1e3 * bench_median(c2r[1], RUNS), bench_median(c2r_ratio, RUNS));
	printf("targets: lyapunov <= 5 us, quadrature <= 200 us, simulation with Welch <= 30 ms;\n"
	       "         a whole qcar road <= 50 ms (bench_startup)\n");
	return 0;
}
