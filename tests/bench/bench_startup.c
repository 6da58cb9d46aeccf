/* bench_startup.c - whole processes: `qcar --version` (start-up alone) and
 * `qcar paper` (the study, no plots) against `/bin/true` (what any process
 * costs here), as paired medians: each round runs the three in turn, in an
 * order that rotates, so that a slow spell of the machine hits all three;
 * the ratio of a round is taken within the round, and the median of the
 * rounds' ratios is reported beside the medians of the times.
 * Usage: bench_startup [QCAR [ROUNDS]].  Figures only, no pass/fail. */
#include "bench.h"

#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

/* Seconds for one run of argv, stdout and stderr to /dev/null; -1 when it
 * cannot be run or fails. */
static double run_once(char *const *argv)
{
	posix_spawn_file_actions_t fa;
	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
	posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
	double t0 = bench_now_s();
	pid_t pid;
	int ok = posix_spawn(&pid, argv[0], &fa, NULL, argv, environ) == 0;
	int ws = 0;
	if (ok)
		ok = waitpid(pid, &ws, 0) == pid && WIFEXITED(ws) && WEXITSTATUS(ws) == 0;
	double t = bench_now_s() - t0;
	posix_spawn_file_actions_destroy(&fa);
	return ok ? t : -1.0;
}

enum { PROGS = 3, MAX_ROUNDS = 1001 };

int main(int argc, char **argv)
{
	const char *qcar = argc > 1 ? argv[1] : "build/qcar";
	int rounds = argc > 2 ? atoi(argv[2]) : 101;
	if (rounds < 3 || rounds > MAX_ROUNDS)
		rounds = 101;
	char *cmd[PROGS][3] = { { "/bin/true", NULL, NULL },
	                        { (char *)qcar, "--version", NULL },
	                        { (char *)qcar, "paper", NULL } };
	const char *name[PROGS] = { "/bin/true", "qcar --version", "qcar paper" };
	static double t[PROGS][MAX_ROUNDS], ratio[PROGS][MAX_ROUNDS];

	for (int w = 0; w < 5; w++)   /* page cache and branch predictors warm */
		for (int p = 0; p < PROGS; p++)
			if (run_once(cmd[p]) < 0) {
				fprintf(stderr, "bench_startup: cannot run %s\n", cmd[p][0]);
				return 1;
			}
	for (int r = 0; r < rounds; r++) {
		for (int i = 0; i < PROGS; i++) {
			int p = (r + i) % PROGS;
			if ((t[p][r] = run_once(cmd[p])) < 0) {
				fprintf(stderr, "bench_startup: %s failed\n", name[p]);
				return 1;
			}
		}
		for (int p = 0; p < PROGS; p++)
			ratio[p][r] = t[p][r] / t[0][r];
	}
	printf("whole processes, %d paired rounds (order rotating), medians:\n", rounds);
	printf("%-16s %10s %10s %10s %14s\n", "command", "median ms", "min ms", "max ms",
	       "x /bin/true");
	for (int p = 0; p < PROGS; p++) {
		double med = bench_median(t[p], rounds);
		printf("%-16s %10.3f %10.3f %10.3f %14.2f\n", name[p], 1e3 * med, 1e3 * t[p][0],
		       1e3 * t[p][rounds - 1], bench_median(ratio[p], rounds));
	}
	printf("targets: qcar --version <= 1.5x /bin/true, qcar paper <= 5x /bin/true\n");
	return 0;
}
