/* bench_paper.c - the studies in this process (no start-up, no printing):
 * qcar fft's study as the first thing the process does, as the command
 * runs it (FFTW's first plan included), in wall and CPU time; then the
 * paper study and its parts (bode, pulse with its two cross-checks, fft),
 * medians of later calls.  Whole processes against /bin/true:
 * bench_startup.  Figures only. */
#include "bench.h"
#include "qcar.h"
#include <stdio.h>
#include <stdlib.h>

enum { RUNS = 21 };

static double cpu_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(void)
{
	const qcar_vehicle vehicle = qcar_vehicle_table1();
	qcar_fft_options fo0 = qcar_fft_options_default();
	qcar_fft_result f0;
	double w0 = bench_now_s(), c0 = cpu_s();
	qcar_status s0 = qcar_fft_study(&vehicle, &fo0, &f0, NULL);
	double fft_wall = bench_now_s() - w0, fft_cpu = cpu_s() - c0;
	qcar_fft_result_free(&f0);
	if (s0 != QCAR_OK)
		return 1;
	double first = 0.0, ts[RUNS], tb[RUNS], tp[RUNS], tf[RUNS];
	for (int i = 0; i <= RUNS; i++) {
		qcar_paper_result r;
		double t0 = bench_now_s();
		qcar_status st = qcar_paper_study(&vehicle, &r, NULL);
		double t = bench_now_s() - t0;
		qcar_paper_result_free(&r);
		if (st != QCAR_OK) {
			fprintf(stderr, "bench_paper: qcar_paper_study: %s\n", qcar_strerror(st));
			return 1;
		}
		if (i == 0)
			first = t;
		else
			ts[i - 1] = t;
	}
	for (int i = 0; i < RUNS; i++) {
		qcar_bode_options bo = qcar_bode_defaults();
		qcar_bode_result b;
		qcar_pulse_options po = qcar_pulse_options_default();
		qcar_pulse_result p;
		qcar_fft_options fo = qcar_fft_options_default();
		qcar_fft_result f;
		double t0 = bench_now_s();
		qcar_status s1 = qcar_bode_study(&vehicle, &bo, &b, NULL);
		double t1 = bench_now_s();
		qcar_status s2 = qcar_pulse_study(&vehicle, &po, &p, NULL);
		double t2 = bench_now_s();
		qcar_status s3 = qcar_fft_study(&vehicle, &fo, &f, NULL);
		double t3 = bench_now_s();
		qcar_bode_result_free(&b);
		qcar_pulse_result_free(&p);
		qcar_fft_result_free(&f);
		if (s1 || s2 || s3)
			return 1;
		tb[i] = t1 - t0;
		tp[i] = t2 - t1;
		tf[i] = t3 - t2;
	}
	printf("qcar_fft_study with its defaults as the first thing in this process (FFTW's first\n"
	       "plan included): %.2f ms wall, %.2f ms CPU; target qcar fft <= 2 ms of compute\n",
	       1e3 * fft_wall, 1e3 * fft_cpu);
	printf("qcar_paper_study in this process (the study alone, no start-up, no output):\n");
	printf("  first call %.2f ms; later calls median %.2f ms of %d\n", 1e3 * first,
	       1e3 * bench_median(ts, RUNS), RUNS);
	printf("  its parts with their own defaults, later calls, median ms: bode %.2f, "
	       "pulse %.2f, fft %.2f\n", 1e3 * bench_median(tb, RUNS), 1e3 * bench_median(tp, RUNS),
	       1e3 * bench_median(tf, RUNS));
	printf("  whole processes against /bin/true: bench_startup\n");
	return 0;
}
