/* bench.h - timing helpers shared by the benchmark programs. */
#ifndef QCAR_BENCH_H
#define QCAR_BENCH_H

#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

/* Monotonic wall clock, seconds. */
static inline double bench_now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of the process, seconds: what a loaded machine inflates less
 * than the wall clock (other processes take turns on the cores, not
 * cycles from this one). */
static inline double bench_cpu_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline int bench_cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* Sorts v (n values) ascending and returns its median. */
static inline double bench_median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, bench_cmp);
	return v[n / 2];
}

/* Runs argv[0] with argv and reads the first two numbers it prints: 0 when
 * it printed them and exited with 0.  A benchmark measures a first call
 * (FFTW's first plan, a cold heap) in processes of its own this way. */
static inline int bench_spawn_two(char *const argv[], double *a, double *b)
{
	int fd[2];
	if (pipe(fd) != 0)
		return -1;
	posix_spawn_file_actions_t fa;
	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_adddup2(&fa, fd[1], 1);
	posix_spawn_file_actions_addclose(&fa, fd[0]);
	pid_t pid;
	int ok = posix_spawn(&pid, argv[0], &fa, NULL, argv, environ) == 0;
	posix_spawn_file_actions_destroy(&fa);
	close(fd[1]);
	FILE *in = fdopen(fd[0], "r");
	ok = ok && in && fscanf(in, "%lf %lf", a, b) == 2;
	if (in)
		fclose(in);
	else
		close(fd[0]);
	int ws;
	if (ok)
		ok = waitpid(pid, &ws, 0) == pid && WIFEXITED(ws) && WEXITSTATUS(ws) == 0;
	return ok ? 0 : -1;
}

#endif
