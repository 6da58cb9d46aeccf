/* bench_freq.c - cost of the frequency-response paths, in nanoseconds per
 * frequency point per output: closed form, state space through the
 * Hessenberg plan (one and five outputs per call), and the baselines the
 * plan replaces, LAPACK's zgesv of (jwI - A) x = B at every frequency
 * (called directly, not through the library's gateway): once per output,
 * and -- the fair one -- once per frequency for all five outputs, since
 * x gives every output as C x + D.  Figures only; medians of several runs
 * measured in the same process. */
#include "bench.h"
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/core_private.h"
#include <lapacke.h>

enum { NF = 1000, RUNS = 9 };

static double f[NF];
static double complex h[5 * NF];
static volatile double sink;

static const qcar_signal contract[5] = { QCAR_SIG_BODY, QCAR_SIG_WHEEL, QCAR_SIG_BODY_ACC,
                                         QCAR_SIG_TRAVEL, QCAR_SIG_TIRE };
static qcar_vehicle vehicle;
static qcar_model model;
static qcar_modes modes;
static qcar_freq_ss_plan *plan;

typedef void (*job)(int rep);

static void closed_one(int rep)
{
	qcar_freq_closed(&model, contract[rep % 5], f, NF, h);
	sink += creal(h[NF / 2]);
}

static void ss_one(int rep)
{
	qcar_freq_ss_eval(plan, &contract[rep % 5], 1, f, NF, h);
	sink += creal(h[NF / 2]);
}

static void ss_five(int rep)
{
	(void)rep;
	qcar_freq_ss_eval(plan, contract, 5, f, NF, h);
	sink += creal(h[NF / 2]);
}

static void ss_unplanned(int rep)
{
	qcar_freq_ss(&model, contract[rep % 5], f, NF, h);
	sink += creal(h[NF / 2]);
}

/* x = (j w I - A)^-1 B at f_hz, by one LAPACK zgesv: the baseline. */
static void resolvent_solve(double f_hz, double complex x[4])
{
	double complex m[16];
	int ipiv[4];
	const double w = 2.0 * CORE_PI * f_hz;
	for (int r = 0; r < 4; r++) {
		for (int c = 0; c < 4; c++)
			m[r + 4 * c] = (r == c ? CMPLX(0.0, w) : 0.0) - model.a[r][c];
		x[r] = model.b[r];
	}
	LAPACKE_zgesv_work(LAPACK_COL_MAJOR, 4, 1, (lapack_complex_double *)m, 4, ipiv,
	                   (lapack_complex_double *)x, 4);
}

static void zgesv_one(int rep)
{
	const qcar_signal s = contract[rep % 5];
	for (int i = 0; i < NF; i++) {
		double complex x[4];
		resolvent_solve(f[i], x);
		double complex y = model.d[s];
		for (int j = 0; j < 4; j++)
			y += model.c[s][j] * x[j];
		h[i] = y;
	}
	sink += creal(h[NF / 2]);
}

/* One solve per frequency serves every output: y_s = C_s x + D_s. */
static void zgesv_all(int rep)
{
	(void)rep;
	for (int i = 0; i < NF; i++) {
		double complex x[4];
		resolvent_solve(f[i], x);
		for (int o = 0; o < 5; o++) {
			const qcar_signal s = contract[o];
			double complex y = model.d[s];
			for (int j = 0; j < 4; j++)
				y += model.c[s][j] * x[j];
			h[(size_t)o * NF + (size_t)i] = y;
		}
	}
	sink += creal(h[NF / 2]);
}

static double phase_deg[NF];
static void phase_one(int rep)
{
	qcar_freq_phase(&model, &modes, contract[rep % 5], f, NF, h, phase_deg);
	sink += phase_deg[NF / 2];
}

static void peaks_one(int rep)
{
	qcar_peak pk[QCAR_FREQ_MAX_PEAKS];
	size_t n;
	qcar_freq_peaks(&vehicle, contract[rep % 5], 0.1, 100.0, NF, pk, QCAR_FREQ_MAX_PEAKS, &n);
	sink += pk[0].f_hz;
}

/* Median over RUNS of the time per call, each run long enough (>= 20 ms). */
static double time_per_call(job fn)
{
	int reps = 1;
	for (;;) {
		double t0 = bench_now_s();
		for (int r = 0; r < reps; r++)
			fn(r);
		if (bench_now_s() - t0 > 0.02)
			break;
		reps *= 2;
	}
	double t[RUNS];
	for (int k = 0; k < RUNS; k++) {
		double t0 = bench_now_s();
		for (int r = 0; r < reps; r++)
			fn(r);
		t[k] = (bench_now_s() - t0) / reps;
	}
	return bench_median(t, RUNS);
}

int main(void)
{
	vehicle = qcar_vehicle_table1();
	qcar_model_init(&model, &vehicle);
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	if (!ws || qcar_modes_compute(&model, &modes, ws) != QCAR_OK ||
	    qcar_freq_ss_plan_alloc(&model, &plan) != QCAR_OK)
		return 1;
	qcar_modes_workspace_free(ws);
	qcar_freq_grid_log(0.1, 100.0, NF, f);
	qcar_freq_closed(&model, QCAR_SIG_BODY, f, NF, h);

	printf("frequency response, Table 1 vehicle, %d log-spaced points 0.1-100 Hz,\n"
	       "outputs cycled over body, wheel, body_acc, travel, tire; median of %d runs\n\n",
	       NF, RUNS);
	const double base = time_per_call(zgesv_one) / NF * 1e9;
	const double fair = time_per_call(zgesv_all) / (5.0 * NF) * 1e9;
	const double closed = time_per_call(closed_one) / NF * 1e9;
	const double ss1 = time_per_call(ss_one) / NF * 1e9;
	const double ss5 = time_per_call(ss_five) / (5.0 * NF) * 1e9;
	const double ssu = time_per_call(ss_unplanned) / NF * 1e9;
	const double ph = time_per_call(phase_one) / NF * 1e9;
	const double pk = time_per_call(peaks_one) * 1e6;

	printf("%-54s %10s %10s %10s\n", "path", "ns/point", "vs zgesv", "vs zgesv");
	printf("%-54s %10s %10s %10s\n", "", "/output", "per output", "for all 5");
	printf("%-54s %10.1f %10.2f %10.2f\n", "baseline: zgesv per frequency and output", base, 1.0,
	       base / fair);
	printf("%-54s %10.1f %10.2f %10.2f\n", "baseline: one zgesv per frequency for all 5 outputs",
	       fair, fair / base, 1.0);
	printf("%-54s %10.1f %10.2f %10.2f\n", "closed form qcar_freq_closed, 1 output", closed,
	       closed / base, closed / fair);
	printf("%-54s %10.1f %10.2f %10.2f\n", "state space, Hessenberg plan, 1 output per call", ss1,
	       ss1 / base, ss1 / fair);
	printf("%-54s %10.1f %10.2f %10.2f\n", "state space, Hessenberg plan, 5 outputs per call",
	       ss5, ss5 / base, ss5 / fair);
	printf("%-54s %10.1f %10.2f %10.2f\n", "state space qcar_freq_ss (plan per call), 1 output",
	       ssu, ssu / base, ssu / fair);
	printf("%-54s %10.1f %10.2f %10.2f\n", "unwrapped phase qcar_freq_phase, 1 output", ph,
	       ph / base, ph / fair);
	printf("\nthe fair speed-up of the Hessenberg plan: one zgesv for all 5 outputs / the plan "
	       "with 5 outputs = %.1fx\n", fair / ss5);
	printf("peak search qcar_freq_peaks, %d-point grid, 1 output: %.1f us per call\n", NF, pk);
	printf("targets: closed form <= 10 ns, state space <= 150 ns per point per output\n");
	qcar_freq_ss_plan_free(plan);
	return sink == 12345.678 ? 1 : 0;
}
