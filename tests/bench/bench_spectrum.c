/* bench_spectrum.c - the spectrum step of qcar fft (qcar_spectrum_execute:
 * copy, FFTW r2c, scaling by dt) on 2^20 samples against a bare FFTW r2c of
 * the same size, same run, same planner flags.  Figures only; medians. */
#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <qcar.h>

#include "bench.h"

enum { N = 1 << 20, RUNS = 21 };

/* A decaying two-mode response, like the body and wheel records. */
static void fill(double *x)
{
	for (size_t i = 0; i < N; i++) {
		double t = (double)i * 1e-5;
		x[i] = exp(-2.0 * t) * sin(7.75 * t) + 0.1 * exp(-17.0 * t) * sin(65.5 * t);
	}
}

static double sink;   /* keeps the results alive */

/* aligned: the caller's arrays come from fftw_malloc, so qcar_spectrum_execute
 * can hand them to FFTW without a copy; otherwise malloc's. */
static void bench(const char *label, unsigned fftw_flags, unsigned qcar_flags, int aligned)
{
	double t_bare[RUNS], t_qcar[RUNS], t_bare_once[RUNS], t_qcar_once[RUNS];
	double *in = fftw_alloc_real(N);
	fftw_complex *out = fftw_alloc_complex(N / 2 + 1);
	double *x = aligned ? fftw_alloc_real(N) : malloc(N * sizeof *x);
	double complex *X = aligned ? fftw_alloc_complex(N / 2 + 1) : malloc((N / 2 + 1) * sizeof *X);
	if (!in || !out || !x || !X) {
		fprintf(stderr, "bench_spectrum: out of memory\n");
		exit(1);
	}

	fftw_plan p = fftw_plan_dft_r2c_1d(N, in, out, fftw_flags);
	qcar_spectrum *sp = NULL;
	if (!p || qcar_spectrum_alloc(N, N, 1e-5, QCAR_WINDOW_NONE, qcar_flags, &sp) != QCAR_OK) {
		fprintf(stderr, "bench_spectrum: planning failed\n");
		exit(1);
	}
	fill(in);
	fill(x);
	for (int r = 0; r < RUNS; r++) {
		double t0 = bench_now_s();
		fftw_execute(p);
		double t1 = bench_now_s();
		qcar_spectrum_execute(sp, x, X);
		double t2 = bench_now_s();
		t_bare[r] = t1 - t0;
		t_qcar[r] = t2 - t1;
		sink += creal(out[1]) + creal(X[1]);
	}
	fftw_destroy_plan(p);
	qcar_spectrum_free(sp);

	/* One-shot, as the command runs it: plan, execute, destroy. */
	int one_shot = fftw_flags == FFTW_ESTIMATE && !aligned;
	for (int r = 0; r < RUNS && one_shot; r++) {
		double t0 = bench_now_s();
		/* FFTW_ESTIMATE leaves in as filled. */
		fftw_plan q = fftw_plan_dft_r2c_1d(N, in, out, fftw_flags);
		fftw_execute(q);
		fftw_destroy_plan(q);
		double t1 = bench_now_s();
		qcar_spectrum *s = NULL;
		qcar_spectrum_alloc(N, N, 1e-5, QCAR_WINDOW_NONE, qcar_flags, &s);
		qcar_spectrum_execute(s, x, X);
		qcar_spectrum_free(s);
		double t2 = bench_now_s();
		t_bare_once[r] = t1 - t0;
		t_qcar_once[r] = t2 - t1;
		sink += creal(out[2]) + creal(X[2]);
	}

	double b = bench_median(t_bare, RUNS), q = bench_median(t_qcar, RUNS);
	printf("%-8s execute: bare fftw r2c %8.3f ms   qcar_spectrum_execute %8.3f ms   ratio %.3f\n",
	       label, 1e3 * b, 1e3 * q, q / b);
	if (one_shot) {
		double bo = bench_median(t_bare_once, RUNS), qo = bench_median(t_qcar_once, RUNS);
		printf("%-8s one-shot (plan + run + free): bare %8.3f ms   qcar %8.3f ms   ratio %.3f\n",
		       label, 1e3 * bo, 1e3 * qo, qo / bo);
	}
	fftw_free(in);
	fftw_free(out);
	if (aligned) {
		fftw_free(x);
		fftw_free(X);
	} else {
		free(x);
		free(X);
	}
}

int main(void)
{
	printf("bench_spectrum: n = 2^20 = %d real samples, %d runs, medians\n", N, RUNS);
	bench("estimate", FFTW_ESTIMATE, 0, 0);
	bench("aligned", FFTW_ESTIMATE, 0, 1);
	bench("measure", FFTW_MEASURE, QCAR_SPECTRUM_MEASURE, 0);
	printf("(target: execute ratio within 1.5; sink %g)\n", sink);
	return 0;
}
