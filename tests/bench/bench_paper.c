/* bench_paper.c - wall time of a whole `qcar paper` run (no plots), against
 * `qcar --version` (process start-up alone) measured in the same run. */
#include "bench.h"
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
	qsort(tp, RUNS, sizeof tp[0], bench_cmp);
	qsort(tv, RUNS, sizeof tv[0], bench_cmp);
	printf("qcar paper (whole study, no plots), %d runs:\n", RUNS);
	printf("  median %.1f ms (min %.1f, max %.1f); process start-up alone (qcar --version) "
	       "median %.1f ms\n", 1e3 * tp[RUNS / 2], 1e3 * tp[0], 1e3 * tp[RUNS - 1],
	       1e3 * tv[RUNS / 2]);
	printf("  target < 50 ms\n");
	return 0;
}
