/* testutil.h - helpers shared by the test programs: running the built qcar
 * binary and comparing numbers with stated tolerances. */
#ifndef QCAR_TESTUTIL_H
#define QCAR_TESTUTIL_H

#include <fcntl.h>
#include <complex.h>

/* C11's CMPLX where the C library does not provide it (glibc with clang). */
#ifndef CMPLX
static inline double complex qcar_cmplx_(double re, double im)
{
	double complex z;
	((double *)&z)[0] = re;   /* C11 6.2.5: a complex is an array of two reals */
	((double *)&z)[1] = im;
	return z;
}
#define CMPLX(re, im) qcar_cmplx_((re), (im))
#endif
#include <float.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef QCAR_BUILD_DIR
#define QCAR_BUILD_DIR "build"
#endif
#define QCAR_BIN QCAR_BUILD_DIR "/qcar"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

extern char **environ;

typedef struct run_result {
	int status;          /* exit status, or 128 + signal */
	char *out, *err;     /* NUL-terminated captured stdout and stderr */
	size_t out_len, err_len;
} run_result;

static inline char *tu_slurp(const char *path, size_t *len)
{
	FILE *f = fopen(path, "rb");
	if (!f) {
		*len = 0;
		return NULL;
	}
	size_t cap = 4096, n = 0;
	char *buf = malloc(cap);
	size_t got;
	while (buf && (got = fread(buf + n, 1, cap - n - 1, f)) > 0) {
		n += got;
		if (cap - n < 2) {
			cap *= 2;
			buf = realloc(buf, cap);
		}
	}
	fclose(f);
	if (buf)
		buf[n] = '\0';
	*len = n;
	return buf;
}

/* Runs qcar with argv (argv[0] ignored, NULL-terminated), stdin from
 * /dev/null, capturing stdout and stderr. */
static inline run_result tu_run(const char *const *argv)
{
	run_result r = { -1, NULL, NULL, 0, 0 };
	char out[] = "/tmp/qcar-test-out-XXXXXX", err[] = "/tmp/qcar-test-err-XXXXXX";
	int fo = mkstemp(out), fe = mkstemp(err);
	posix_spawn_file_actions_t fa;
	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
	posix_spawn_file_actions_adddup2(&fa, fo, 1);
	posix_spawn_file_actions_adddup2(&fa, fe, 2);
	const char *args[64];
	args[0] = QCAR_BIN;
	int n = 1;
	for (; argv[n] && n < 63; n++)
		args[n] = argv[n];
	args[n] = NULL;
	pid_t pid;
	if (posix_spawn(&pid, QCAR_BIN, &fa, NULL, (char *const *)args, environ) == 0) {
		int ws;
		waitpid(pid, &ws, 0);
		r.status = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
	}
	posix_spawn_file_actions_destroy(&fa);
	close(fo);
	close(fe);
	r.out = tu_slurp(out, &r.out_len);
	r.err = tu_slurp(err, &r.err_len);
	unlink(out);
	unlink(err);
	return r;
}

static inline void tu_free(run_result *r)
{
	free(r->out);
	free(r->err);
}

/* Number of '\n' in s. */
static inline int tu_lines(const char *s)
{
	int n = 0;
	for (; s && *s; s++)
		n += *s == '\n';
	return n;
}

/* What is wrong with r as the answer to bad input, or NULL when it is one:
 * exit status 2, nothing on stdout, exactly one line on stderr starting
 * "qcar: error: WHERE" and holding fragment (when not NULL or empty). */
static inline const char *tu_usage_problem(const run_result *r, const char *where,
                                           const char *fragment)
{
	static char why[600];
	char prefix[256];
	snprintf(prefix, sizeof prefix, "qcar: error: %s", where);
	if (r->status != 2)
		snprintf(why, sizeof why, "status %d, stderr '%s'", r->status, r->err ? r->err : "");
	else if (r->out_len != 0)
		snprintf(why, sizeof why, "stdout not empty: '%.200s'", r->out);
	else if (tu_lines(r->err) != 1)
		snprintf(why, sizeof why, "stderr not one line: '%.400s'", r->err ? r->err : "");
	else if (strncmp(r->err, prefix, strlen(prefix)) != 0)
		snprintf(why, sizeof why, "stderr '%s' does not start '%s'", r->err, prefix);
	else if (fragment && *fragment && !strstr(r->err, fragment))
		snprintf(why, sizeof why, "stderr '%s' lacks '%s'", r->err, fragment);
	else
		return NULL;
	return why;
}

/* |a - b| <= tol * max(|a|, |b|), or both zero. */
static inline int tu_close_rel(double a, double b, double tol)
{
	double scale = fmax(fabs(a), fabs(b));
	return fabs(a - b) <= tol * scale;
}

#endif
