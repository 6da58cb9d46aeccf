/* bench_paper.c - wall time of a whole `qcar paper` run (no plots), against
 * `qcar --version` (process start-up alone) measured in the same run, and
 * of the library's study alone (qcar_paper_study) in this process. */
#include "bench.h"
#include "qcar.h"
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

/* Seconds for one run of argv with stdout and stderr to /dev/null. */
static double run_once(char *const *argv)
{
	posix_spawn_file_actions_t fa;
	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
	posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
	double t0 = bench_now_s();
	pid_t pid;
	if (posix_spawn(&pid, argv[0], &fa, NULL, argv, environ) != 0)
		return -1.0;
	int ws;
	waitpid(pid, &ws, 0);
	double t = bench_now_s() - t0;
	posix_spawn_file_actions_destroy(&fa);
	return WIFEXITED(ws) && WEXITSTATUS(ws) == 0 ? t : -1.0;
}

int main(int argc, char **argv)
{
	const char *qcar = argc > 1 ? argv[1] : "build/qcar";
	enum { RUNS = 15 };
	char *paper[] = { (char *)qcar, "paper", NULL };
	char *version[] = { (char *)qcar, "--version", NULL };
	double tp[RUNS], tv[RUNS];
	for (int i = 0; i < RUNS; i++) {
		tv[i] = run_once(version);
		tp[i] = run_once(paper);
		if (tv[i] < 0 || tp[i] < 0) {
			fprintf(stderr, "bench_paper: cannot run %s\n", qcar);
			return 1;
		}
	}
	double ts[RUNS];
	const qcar_vehicle vehicle = qcar_vehicle_table1();
	for (int i = 0; i < RUNS; i++) {
		qcar_paper_result r;
		double t0 = bench_now_s();
		qcar_status st = qcar_paper_study(&vehicle, &r, NULL);
		ts[i] = bench_now_s() - t0;
		qcar_paper_result_free(&r);
		if (st != QCAR_OK) {
			fprintf(stderr, "bench_paper: qcar_paper_study: %s\n", qcar_strerror(st));
			return 1;
		}
	}
	qsort(tp, RUNS, sizeof tp[0], bench_cmp);
	qsort(tv, RUNS, sizeof tv[0], bench_cmp);
	const double study = bench_median(ts, RUNS);
	printf("qcar paper (whole study, no plots), %d runs:\n", RUNS);
	printf("  median %.1f ms (min %.1f, max %.1f); process start-up alone (qcar --version) "
	       "median %.1f ms\n", 1e3 * tp[RUNS / 2], 1e3 * tp[0], 1e3 * tp[RUNS - 1],
	       1e3 * tv[RUNS / 2]);
	printf("  the study alone (qcar_paper_study, in this process): median %.1f ms\n", 1e3 * study);
	printf("  target < 50 ms\n");
	return 0;
}
