/* test_whole_or_nothing.c - output files are written whole or not at all:
 * a full device fails cleanly, and runs killed with SIGKILL at random
 * moments leave the target absent, as it was, or complete. */
#include <criterion/criterion.h>
#include <criterion/logging.h>
#include <time.h>

#include "reliability.h"
#include "testutil.h"   /* tu_xorshift64s */

static char dir[64], target[128], target_svg[128];

static void setup(void)
{
	snprintf(dir, sizeof dir, "/tmp/qcar-won-XXXXXX");
	cr_assert_not_null(mkdtemp(dir));
	snprintf(target, sizeof target, "%s/target.csv", dir);
	snprintf(target_svg, sizeof target_svg, "%s/target.svg", dir);
}

static void teardown(void)
{
	rl_rmtree(dir);
}

TestSuite(whole_or_nothing, .init = setup, .fini = teardown);

Test(whole_or_nothing, full_device_as_output_file)
{
	const char *argv[] = { "qcar", "modes", "--format", "csv", "-o", "/dev/full", NULL };
	run_result r = rl_run(argv, NULL);
	cr_expect_eq(r.status, 1, "status %d", r.status);
	cr_expect_eq(r.out_len, 0);
	cr_expect_str_eq(r.err, "qcar: error: /dev/full: write failed\n");
	tu_free(&r);
}

Test(whole_or_nothing, full_device_as_stdout)
{
	static const char *const lines[][6] = {
		{ "qcar", "modes", "--format", "csv", NULL },
		{ "qcar", "modes", NULL },
		{ "qcar", "--help", NULL },
		{ "qcar", "modes", "--help", NULL },
		{ "qcar", "--version", NULL },
	};
	for (size_t i = 0; i < sizeof lines / sizeof lines[0]; i++) {
		rl_opts o = { .out_path = "/dev/full" };
		run_result r = rl_run(lines[i], &o);
		cr_expect_eq(r.status, 1, "%s %s: status %d", lines[i][1], lines[i][2] ? lines[i][2] : "",
		             r.status);
		cr_expect_str_eq(r.err, "qcar: error: stdout: write failed\n");
		tu_free(&r);
	}
}

/* Deterministic pseudo-random numbers (xorshift64*), fixed seed. */
static uint64_t rng_state = 0x9E3779B97F4A7C15ULL;
static double rng_uniform(void)
{
	return (double)(tu_xorshift64s(&rng_state) >> 11) / 9007199254740992.0;
}

static double now_s(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static pid_t start(const char *const *argv)
{
	pid_t pid = fork();
	if (pid == 0) {
		int null = open("/dev/null", O_RDWR);
		dup2(null, 0);
		dup2(null, 1);
		dup2(null, 2);
		execv(QCAR_BIN, (char *const *)argv);
		_exit(127);
	}
	return pid;
}

static void sleep_s(double s)
{
	struct timespec t = { (time_t)s, (long)((s - (double)(time_t)s) * 1e9) };
	while (nanosleep(&t, &t) != 0 && errno == EINTR)
		;
}

/* Command lines killed at random moments; {OUT} is the target.  A command
 * is covered by adding a row.  The bode row writes about 1.7 MB, so many
 * kills land while the data are being written. */
static const char *const kill_rows[][12] = {
	{ "modes", "--format", "csv", "-o", "{OUT}", NULL },
	{ "modes", "-o", "{OUT}", NULL },
	{ "bode", "--format", "csv", "--points", "20000", "-o", "{OUT}", NULL },
	{ "pulse", "--format", "csv", "--duration", "2", "-o", "{OUT}", NULL },
	{ "fft", "--format", "csv", "--duration", "2", "--start", "0.5", "--width", "0.5", "-o",
	  "{OUT}", NULL },
	{ "paper", "--format", "csv", "-o", "{OUT}", NULL },
	/* A plot: gnuplot writes the temporary, which is linked in once
	 * checked; the SVG is byte-identical from run to run. */
	{ "modes", "--plot", "{OUT}", NULL },
	{ "sweep", "--k", "10000:40000:200", "--c", "500:3000:100", "--format", "csv", "--quiet",
	  "-o", "{OUT}", NULL },
};
#define N_KILL_ROWS (sizeof kill_rows / sizeof kill_rows[0])

/* The target of row k (an image for a --plot row) and the prefix of its
 * temporaries. */
static int is_plot_row(size_t k)
{
	for (int n = 0; n < 12 && kill_rows[k][n]; n++)
		if (strcmp(kill_rows[k][n], "--plot") == 0)
			return 1;
	return 0;
}
static const char *row_target(size_t k)
{
	return is_plot_row(k) ? target_svg : target;
}
static const char *row_temp_prefix(size_t k)
{
	return is_plot_row(k) ? ".target.svg.tmp." : ".target.csv.tmp.";
}

/* Runs each row and kills it at uniformly random moments within its usual
 * run time (fixed seed), a few hundred times in at most about 6 s.  After
 * each kill the target must be absent (if it was), the old content, or
 * exactly the complete new content.  The temporary is unnamed until the
 * commit; only a kill between linking it under its temporary name and the
 * rename, two system calls apart, can leave one, and it is then complete
 * and the next run on the same target removes it.  Both are checked when
 * it happens. */
Test(whole_or_nothing, sigkill_at_random_moments, .timeout = 90)
{
	const char *argvs[N_KILL_ROWS][14];
	/* A killed plot leaves its scratch directory in TMPDIR (nothing can
	 * remove it after SIGKILL): a private one, removed at the end. */
	char plot_tmp[64];
	snprintf(plot_tmp, sizeof plot_tmp, "/tmp/qcar-won-plot-XXXXXX");
	cr_assert_not_null(mkdtemp(plot_tmp));
	setenv("TMPDIR", plot_tmp, 1);
	char *full[N_KILL_ROWS];
	size_t full_len[N_KILL_ROWS];
	double run_time[N_KILL_ROWS];
	/* The complete contents, and the usual run time (median of 3). */
	for (size_t k = 0; k < N_KILL_ROWS; k++) {
		argvs[k][0] = QCAR_BIN;
		int n = 0;
		for (; n < 12 && kill_rows[k][n]; n++)
			argvs[k][n + 1] = strcmp(kill_rows[k][n], "{OUT}") == 0 ? row_target(k)
			                                                          : kill_rows[k][n];
		argvs[k][n + 1] = NULL;
		double t[3];
		for (int i = 0; i < 3; i++) {
			unlink(row_target(k));
			double t0 = now_s();
			pid_t pid = start(argvs[k]);
			int ws;
			waitpid(pid, &ws, 0);
			t[i] = now_s() - t0;
			cr_assert(WIFEXITED(ws) && WEXITSTATUS(ws) == 0, "row %zu does not run", k);
		}
		double lo = fmin(t[0], fmin(t[1], t[2])), hi = fmax(t[0], fmax(t[1], t[2]));
		run_time[k] = t[0] + t[1] + t[2] - lo - hi;
		full[k] = tu_slurp(row_target(k), &full_len[k]);
		cr_assert(full[k] && full_len[k] > 0);
		unlink(row_target(k));
	}

	int runs = 0, absent = 0, old = 0, complete = 0, finished = 0, strays = 0, bad = 0;
	int plot_strays = 0;
	/* About 6 s, but at least 40 runs however slow the machine (a
	 * sanitizer build on loaded cores), within 120 s. */
	double t_start = now_s(), t_end = t_start + 6.0, t_hard = t_start + 120.0;
	while (runs < 300 && (now_s() < t_end || (runs < 40 && now_s() < t_hard))) {
		size_t k = (size_t)runs % N_KILL_ROWS;
		const char *tgt = row_target(k);
		int had_target = rng_uniform() < 0.5;
		unlink(tgt);
		if (had_target)
			cr_assert_eq(rl_make_target(tgt), 0);
		double delay = rng_uniform() * 1.2 * run_time[k];
		pid_t pid = start(argvs[k]);
		sleep_s(delay);
		kill(pid, SIGKILL);
		int ws;
		waitpid(pid, &ws, 0);
		if (is_plot_row(k))
			sleep_s(0.2);   /* gnuplot, orphaned by the kill, finishes */
		runs++;
		finished += WIFEXITED(ws);

		struct stat sb;
		if (stat(tgt, &sb) != 0) {
			absent++;
			if (had_target) {
				bad++;
				cr_expect_fail("run %d: the old target vanished", runs);
			}
		} else if (had_target && rl_target_intact(tgt)) {
			old++;
		} else {
			size_t len;
			char *s = tu_slurp(tgt, &len);
			if (s && len == full_len[k] && memcmp(s, full[k], len) == 0) {
				complete++;
			} else {
				bad++;
				cr_expect_fail("run %d (row %zu): target neither old nor complete (%zu bytes)",
				               runs, k, len);
			}
			free(s);
		}
		char name[256];
		int n = rl_entries(dir, row_temp_prefix(k), name, sizeof name);
		if (n > 0) {
			if (is_plot_row(k))
				plot_strays += n;
			else
				strays += n;
			char path[512];
			snprintf(path, sizeof path, "%s/%s", dir, name);
			size_t len;
			char *s = tu_slurp(path, &len);
			/* A plot's temporary is named while gnuplot writes it: a kill
			 * then may leave it partial, never under the target's name. */
			cr_expect(n == 1 && (is_plot_row(k) ||
			                     (s && len == full_len[k] && memcmp(s, full[k], len) == 0)),
			          "run %d: %d temporaries, %s incomplete", runs, n, name);
			free(s);
			/* The next run on the target removes it. */
			pid_t next = start(argvs[k]);
			int ws2;
			waitpid(next, &ws2, 0);
			cr_expect_eq(rl_entries(dir, row_temp_prefix(k), NULL, 0), 0,
			             "run %d: the next run left the stale temporary", runs);
			unlink(path);
		}
		if (is_plot_row(k))
			unlink(tgt);   /* the csv rows' last check counts one file */
	}
	/* A complete run leaves nothing but the target. */
	pid_t last = start(argvs[0]);
	int wl;
	waitpid(last, &wl, 0);
	cr_expect_eq(rl_entries(dir, NULL, NULL, 0), 1, "files beside the target at the end");
	printf("sigkill: %d runs over %zu command lines: absent %d, old %d, complete %d, "
	       "finished %d, stray temporaries %d and %d of plots (removed by the next run), "
	       "bad %d\n", runs, N_KILL_ROWS, absent, old, complete, finished, strays, plot_strays,
	       bad);
	cr_log_info("sigkill: %d runs, absent %d, old %d, complete %d, finished %d, strays %d, "
	            "bad %d", runs, absent, old, complete, finished, strays, bad);
	cr_expect_geq(runs, 40, "too few runs in 120 s");
	cr_expect_eq(bad, 0);
	cr_expect_leq(strays, runs / 20, "the link-rename window is hit far too often");
	/* Some kills landed before and some after the file was complete. */
	cr_expect_gt(old + absent, 0);
	cr_expect_gt(complete, 0);
	for (size_t k = 0; k < N_KILL_ROWS; k++)
		free(full[k]);
	sleep_s(0.2);   /* the last orphaned gnuplot, if any */
	rl_rmtree(plot_tmp);
}

#include "qcar.h"

/* A temporary of a process that no longer exists is removed at the next
 * open of the same target; one of a live process, or of another target,
 * stays. */
Test(whole_or_nothing, stale_temporaries_removed_at_open)
{
	pid_t gone = fork();
	if (gone == 0)
		_exit(0);
	waitpid(gone, NULL, 0);   /* reaped: its PID no longer exists (barring reuse) */
	char stale[256], alive[256], other[256];
	snprintf(stale, sizeof stale, "%s/.target.csv.tmp.%ld.1f", dir, (long)gone);
	snprintf(alive, sizeof alive, "%s/.target.csv.tmp.%ld.2f", dir, (long)getppid());
	snprintf(other, sizeof other, "%s/.other.csv.tmp.%ld.3f", dir, (long)gone);
	cr_assert_eq(rl_write(stale, "x", 1), 0);
	cr_assert_eq(rl_write(alive, "y", 1), 0);
	cr_assert_eq(rl_write(other, "z", 1), 0);
	qcar_outfile *of;
	cr_assert_eq(qcar_outfile_open(target, &of), QCAR_OK);
	fputs("data\n", qcar_outfile_stream(of));
	cr_assert_eq(qcar_outfile_commit(of), QCAR_OK);
	cr_expect_neq(access(stale, F_OK), 0, "the dead process's temporary is still there");
	cr_expect_eq(access(alive, F_OK), 0, "a live process's temporary was removed");
	cr_expect_eq(access(other, F_OK), 0, "another target's temporary was removed");
}

/* No name appears in the directory until the commit, and then the
 * target's own; a temporary path asked for (as the plotter does) is a
 * real file beside the target, renamed over it at commit. */
Test(whole_or_nothing, nothing_named_before_commit)
{
	qcar_outfile *of;
	cr_assert_eq(qcar_outfile_open(target, &of), QCAR_OK);
	fputs("first\n", qcar_outfile_stream(of));
	cr_expect_eq(rl_entries(dir, NULL, NULL, 0), 0, "a file was named before the commit");
	cr_assert_eq(qcar_outfile_commit(of), QCAR_OK);
	size_t len;
	char *s = tu_slurp(target, &len);
	cr_expect_str_eq(s, "first\n");
	free(s);

	cr_assert_eq(qcar_outfile_open(target, &of), QCAR_OK);
	fputs("sec", qcar_outfile_stream(of));
	const char *temp = qcar_outfile_temp_path(of);
	cr_assert_not_null(temp);
	cr_expect_eq(strncmp(temp, dir, strlen(dir)), 0, "temporary %s not beside the target", temp);
	char *t = tu_slurp(temp, &len);
	cr_expect_str_eq(t, "sec", "data written before the call are in the named file");
	free(t);
	fputs("ond\n", qcar_outfile_stream(of));
	cr_assert_eq(qcar_outfile_commit(of), QCAR_OK);
	s = tu_slurp(target, &len);
	cr_expect_str_eq(s, "second\n");
	free(s);
	cr_expect_eq(rl_entries(dir, NULL, NULL, 0), 1);

	/* Abort after naming: the named temporary goes too. */
	cr_assert_eq(qcar_outfile_open(target, &of), QCAR_OK);
	cr_assert_not_null(qcar_outfile_temp_path(of));
	qcar_outfile_abort(of);
	cr_expect_eq(rl_entries(dir, NULL, NULL, 0), 1);
}
