/* bench_format.c - nanoseconds per number of qcar_number_format (shortest
 * round trip) against snprintf("%.17g") and the CSV writer's exact %.17g
 * (src/cli/csv.c, compiled in here), on random bit patterns and on typical
 * magnitudes (1e-12 to 1e18, uniform in log); medians of RUNS runs, the
 * three measured in turn within each run.  Figures only.
 *
 * bench_format --soak N [--jobs J]: checks N doubles against the oracle of
 * tests/format_oracle.h (round trip, shortness, nearest, layout), a third
 * each random bit patterns, typical magnitudes and their neighbours, one in
 * 16 a subnormal, split over J processes (default 2); prints how many were
 * checked and how many failed (doc/theory-format.md). */
#include "bench.h"
#include "../format_oracle.h"
#include "../../src/cli/csv.c"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

enum { COUNT = 100000, RUNS = 9, SHOW = 5 };

/* xorshift64*, fixed seeds. */
static uint64_t next(uint64_t *s)
{
	*s ^= *s >> 12;
	*s ^= *s << 25;
	*s ^= *s >> 27;
	return *s * 2685821657736338717ull;
}

static double random_bits(uint64_t *s)
{
	for (;;) {
		const uint64_t b = next(s);
		double x;
		memcpy(&x, &b, sizeof x);
		if (isfinite(x) && x != 0.0)
			return x;
	}
}

static double typical(uint64_t *s)
{
	const double u = (double)(next(s) >> 11) * 0x1.0p-53;
	return pow(10.0, -12.0 + 30.0 * u) * (next(s) & 1 ? -1.0 : 1.0);
}

/* The output goes round a few lines, as a CSV row's numbers do through
 * its buffer: the figures are formatting, not memory traffic. */
enum { LINES = 64 };
static double x_in[COUNT];
static char text[LINES][QCAR_NUMBER_FORMAT_MAX];

static int by_qcar(int i)
{
	return qcar_number_format(x_in[i], text[i % LINES]);
}
static int by_printf(int i)
{
	return snprintf(text[i % LINES], QCAR_NUMBER_FORMAT_MAX, "%.17g", x_in[i]);
}
static int by_csv(int i)
{
	return (int)cli_csv_format(text[i % LINES], x_in[i]);
}

/* CPU time of this thread, seconds: on a shared machine it counts what the
 * formatter did, not the time others had the core. */
static double cpu_now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void measure(const char *what)
{
	int (*const way[])(int) = { by_qcar, by_printf, by_csv };
	const char *name[] = { "qcar_number_format", "snprintf %.17g", "csv.c exact %.17g" };
	double ns[3][RUNS], cpu[3][RUNS];
	long sink = 0;
	for (int r = 0; r < RUNS; r++)
		for (int w = 0; w < 3; w++) {
			const double t0 = bench_now_s(), c0 = cpu_now_s();
			for (int i = 0; i < COUNT; i++)
				sink += way[w](i);
			ns[w][r] = (bench_now_s() - t0) / COUNT * 1e9;
			cpu[w][r] = (cpu_now_s() - c0) / COUNT * 1e9;
		}
	printf("%s, %d numbers, medians of %d runs, wall (CPU):\n", what, COUNT, RUNS);
	double q = 0.0, qc = 0.0;
	for (int w = 0; w < 3; w++) {
		const double m = bench_median(ns[w], RUNS), mc = bench_median(cpu[w], RUNS);
		if (w == 0) {
			q = m;
			qc = mc;
		}
		printf("  %-20s %7.1f ns (%6.1f ns CPU) per number, %5.1fx (%5.1fx CPU)\n", name[w], m,
		       mc, m / q, mc / qc);
	}
	if (sink == 0)
		printf("  (no output?)\n");
}

/* Checks count doubles drawn from seed; returns the failures, printing the
 * first SHOW. */
static long soak(uint64_t seed, long count, long *checked)
{
	char why[512];
	long bad = 0;
	*checked = 0;
	for (long i = 0; i < count; i++) {
		double x;
		switch (i % 3) {
		case 0:
			x = random_bits(&seed);
			if (i % 16 == 0) {   /* a subnormal now and then */
				uint64_t b = next(&seed) >> 12;
				memcpy(&x, &b, sizeof x);
				if (x == 0.0)
					continue;
			}
			break;
		case 1:
			x = typical(&seed);
			break;
		default:
			x = nextafter(typical(&seed), next(&seed) & 1 ? 0.0 : INFINITY);
			break;
		}
		++*checked;
		if (fo_check(x, why, sizeof why)) {
			if (bad < SHOW)
				fprintf(stderr, "mismatch: %s\n", why);
			bad++;
		}
	}
	return bad;
}

static int soak_main(long n, int jobs)
{
	int fd[64][2];
	pid_t pid[64];
	const double t0 = bench_now_s();
	for (int j = 0; j < jobs; j++) {
		if (pipe(fd[j]) != 0 || (pid[j] = fork()) < 0)
			return 1;
		if (pid[j] == 0) {
			long checked;
			const long share = n / jobs + (j < n % jobs);
			const long bad = soak((uint64_t)0x5eed0000 + (uint64_t)j, share, &checked);
			long both[2] = { checked, bad };
			ssize_t w = write(fd[j][1], both, sizeof both);
			_exit(w == (ssize_t)sizeof both ? 0 : 1);
		}
		close(fd[j][1]);
	}
	long checked = 0, bad = 0;
	int ok = 1;
	for (int j = 0; j < jobs; j++) {
		long both[2];
		int status;
		ok &= read(fd[j][0], both, sizeof both) == (ssize_t)sizeof both;
		ok &= waitpid(pid[j], &status, 0) == pid[j] && WIFEXITED(status) &&
		      WEXITSTATUS(status) == 0;
		checked += both[0];
		bad += both[1];
	}
	printf("soak: %ld doubles checked (random bit patterns, typical magnitudes and their\n"
	       "neighbours, subnormals), %ld mismatches, %d processes, %.0f s\n",
	       checked, bad, jobs, bench_now_s() - t0);
	return ok && bad == 0 ? 0 : 1;
}

int main(int argc, char **argv)
{
	if (argc >= 3 && strcmp(argv[1], "--soak") == 0) {
		const long n = atol(argv[2]);
		int jobs = 2;
		if (argc >= 5 && strcmp(argv[3], "--jobs") == 0)
			jobs = atoi(argv[4]);
		if (n < 1 || jobs < 1 || jobs > 64) {
			fprintf(stderr, "usage: bench_format [--soak N [--jobs J]]\n");
			return 2;
		}
		return soak_main(n, jobs);
	}
	uint64_t s = 20261215;
	for (int i = 0; i < COUNT; i++)
		x_in[i] = random_bits(&s);
	measure("random bit patterns (every exponent alike)");
	for (int i = 0; i < COUNT; i++)
		x_in[i] = typical(&s);
	measure("typical magnitudes (1e-12 to 1e18, uniform in log)");
	printf("  soak run of the formatter against its oracle: bench_format --soak N\n");
	return 0;
}
