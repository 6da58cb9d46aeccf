/* testutil.h - helpers shared by the test programs: running the built qcar
 * binary (with a chosen environment, stdout target, user or preloaded
 * failure shim), checking what bad input must produce, solving small
 * linear systems for reference values, and comparing numbers with stated
 * tolerances. */
#ifndef QCAR_TESTUTIL_H
#define QCAR_TESTUTIL_H

#include <criterion/logging.h>
#include <errno.h>
#include <fcntl.h>
#include "core/core_private.h"
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef QCAR_BUILD_DIR
#define QCAR_BUILD_DIR "build"
#endif
#define QCAR_BIN QCAR_BUILD_DIR "/qcar"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif


/* The tests' own random numbers, owing nothing to the library's
 * generators: xorshift64* (Vigna 2016), the state advanced in *s. */
static inline uint64_t tu_xorshift64s(uint64_t *s)
{
	*s ^= *s >> 12;
	*s ^= *s << 25;
	*s ^= *s >> 27;
	return *s * 2685821657736338717u;
}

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

#define RL_SHIM QCAR_BUILD_DIR "/tests/libfailshim.so"
/* build/qcar carries LAPACK and FFTW inside, where a preloaded library
 * cannot reach them: the shim runs in front of the same objects linked
 * against the shared libraries (the Makefile's tests/qcar-dynamic). */
#define RL_SHIM_BIN QCAR_BUILD_DIR "/tests/qcar-dynamic"

typedef struct rl_opts {
	const char *const *env;   /* extra NAME=VALUE entries, NULL-terminated, or NULL */
	const char *out_path;     /* stdout goes there (NULL: captured) */
	int as_nobody;            /* run as uid/gid 65534 (only when root) */
	int preload_shim;         /* LD_PRELOAD the failure-injection shim (runs RL_SHIM_BIN) */
	int shim_bin;             /* run RL_SHIM_BIN without the shim */
	const char *cwd;          /* run in this directory (NULL: the current one) */
} rl_opts;

/* Like tu_run, with options.  argv[0] is ignored, the list NULL-terminated. */
static inline run_result rl_run(const char *const *argv, const rl_opts *o)
{
	run_result r = { -1, NULL, NULL, 0, 0 };
	char out[] = "/tmp/qcar-rl-out-XXXXXX", err[] = "/tmp/qcar-rl-err-XXXXXX";
	int fo = mkstemp(out), fe = mkstemp(err);
	if (fo < 0 || fe < 0)
		return r;
	const char *args[256];
	args[0] = QCAR_BIN;
	int n = 1;
	for (; argv[n] && n < 255; n++)
		args[n] = argv[n];
	args[n] = NULL;
	char preload[4096], bin[4096], cwd[2048];
	if (!getcwd(cwd, sizeof cwd))
		cwd[0] = '\0';
	snprintf(preload, sizeof preload, "%s/%s", cwd, RL_SHIM);
	snprintf(bin, sizeof bin, "%s/%s", cwd, o && (o->preload_shim || o->shim_bin) ? RL_SHIM_BIN : QCAR_BIN);
	/* User nobody may not reach the build tree (a checkout under a 0700
	 * directory): it runs a copy in a directory of its own. */
	char copy_dir[] = "/tmp/qcar-rl-bin-XXXXXX";
	int made_dir = 0, copied = 0;
	if (o && o->as_nobody && getuid() == 0 && mkdtemp(copy_dir)) {
		made_dir = 1;
		char dst[64];
		snprintf(dst, sizeof dst, "%s/qcar", copy_dir);
		size_t len;
		char *image = tu_slurp(bin, &len);
		int fd = image ? open(dst, O_WRONLY | O_CREAT | O_TRUNC, 0755) : -1;
		if (fd >= 0 && write(fd, image, len) == (ssize_t)len && close(fd) == 0 &&
		    chmod(copy_dir, 0755) == 0) {
			snprintf(bin, sizeof bin, "%s", dst);
			copied = 1;
		} else if (fd >= 0) {
			close(fd);
		}
		free(image);
	}
	fflush(NULL);
	pid_t pid = fork();
	if (pid == 0) {
		int in = open("/dev/null", O_RDONLY);
		dup2(in, 0);
		if (o && o->out_path) {
			int fd = open(o->out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
			if (fd < 0)
				_exit(120);
			dup2(fd, 1);
		} else {
			dup2(fo, 1);
		}
		dup2(fe, 2);
		if (o && o->env)
			for (const char *const *e = o->env; *e; e++) {
				char name[128];
				const char *eq = strchr(*e, '=');
				if (!eq || (size_t)(eq - *e) >= sizeof name)
					_exit(123);
				memcpy(name, *e, (size_t)(eq - *e));
				name[eq - *e] = '\0';
				setenv(name, eq + 1, 1);
			}
		if (o && o->preload_shim)
			setenv("LD_PRELOAD", preload, 1);
		if (o && o->as_nobody && getuid() == 0) {
			if (setgid(65534) != 0 || setuid(65534) != 0)
				_exit(121);
		}
		if (o && o->cwd && chdir(o->cwd) != 0)
			_exit(124);
		execv(bin, (char *const *)args);
		_exit(122);
	}
	if (pid > 0) {
		int ws;
		while (waitpid(pid, &ws, 0) < 0 && errno == EINTR)
			;
		r.status = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
	}
	if (copied)
		unlink(bin);
	if (made_dir)
		rmdir(copy_dir);
	close(fo);
	close(fe);
	r.out = tu_slurp(out, &r.out_len);
	r.err = tu_slurp(err, &r.err_len);
	unlink(out);
	unlink(err);
	return r;
}

/* Runs qcar with argv (argv[0] ignored, NULL-terminated), stdin from
 * /dev/null, capturing stdout and stderr. */
static inline run_result tu_run(const char *const *argv)
{
	return rl_run(argv, NULL);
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

/* 1 when r is a --plot run that failed only for want of gnuplot (exit 1,
 * "gnuplot not found"), after a warning that the plot goes untested. */
static inline int tu_gnuplot_missing(const run_result *r)
{
	if (r->status == 1 && strstr(r->err, "gnuplot not found")) {
		cr_log_warn("gnuplot missing: plot not tested");
		return 1;
	}
	return 0;
}

/* Reference solvers for oracles that owe nothing to libqcar or LAPACK:
 * Gaussian elimination with partial pivoting.  a is n x n column-major
 * (overwritten by its LU factors), b holds nrhs columns of n and is
 * overwritten by the solution of a x = b; ipiv gets the pivot rows,
 * 1-based like LAPACK's.  0 on success, -1 on a zero pivot. */
static inline int tu_dgesv(int n, int nrhs, double *a, int *ipiv, double *b)
{
	for (int k = 0; k < n; k++) {
		int p = k;
		for (int i = k + 1; i < n; i++)
			if (fabs(a[i + n * k]) > fabs(a[p + n * k]))
				p = i;
		if (a[p + n * k] == 0.0)
			return -1;
		ipiv[k] = p + 1;
		for (int j = 0; p != k && j < n; j++) {
			double t = a[k + n * j];
			a[k + n * j] = a[p + n * j], a[p + n * j] = t;
		}
		for (int r = 0; p != k && r < nrhs; r++) {
			double t = b[k + n * r];
			b[k + n * r] = b[p + n * r], b[p + n * r] = t;
		}
		for (int i = k + 1; i < n; i++) {
			double l = a[i + n * k] /= a[k + n * k];
			for (int j = k + 1; j < n; j++)
				a[i + n * j] -= l * a[k + n * j];
			for (int r = 0; r < nrhs; r++)
				b[i + n * r] -= l * b[k + n * r];
		}
	}
	for (int r = 0; r < nrhs; r++)
		for (int i = n - 1; i >= 0; i--) {
			double s = b[i + n * r];
			for (int j = i + 1; j < n; j++)
				s -= a[i + n * j] * b[j + n * r];
			b[i + n * r] = s / a[i + n * i];
		}
	return 0;
}

/* The same for complex a and b. */
static inline int tu_zgesv(int n, int nrhs, double complex *a, int *ipiv, double complex *b)
{
	for (int k = 0; k < n; k++) {
		int p = k;
		for (int i = k + 1; i < n; i++)
			if (cabs(a[i + n * k]) > cabs(a[p + n * k]))
				p = i;
		if (a[p + n * k] == 0.0)
			return -1;
		ipiv[k] = p + 1;
		for (int j = 0; p != k && j < n; j++) {
			double complex t = a[k + n * j];
			a[k + n * j] = a[p + n * j], a[p + n * j] = t;
		}
		for (int r = 0; p != k && r < nrhs; r++) {
			double complex t = b[k + n * r];
			b[k + n * r] = b[p + n * r], b[p + n * r] = t;
		}
		for (int i = k + 1; i < n; i++) {
			double complex l = a[i + n * k] /= a[k + n * k];
			for (int j = k + 1; j < n; j++)
				a[i + n * j] -= l * a[k + n * j];
			for (int r = 0; r < nrhs; r++)
				b[i + n * r] -= l * b[k + n * r];
		}
	}
	for (int r = 0; r < nrhs; r++)
		for (int i = n - 1; i >= 0; i--) {
			double complex s = b[i + n * r];
			for (int j = i + 1; j < n; j++)
				s -= a[i + n * j] * b[j + n * r];
			b[i + n * r] = s / a[i + n * i];
		}
	return 0;
}

/* |a - b| <= tol * max(|a|, |b|), or both zero. */
static inline int tu_close_rel(double a, double b, double tol)
{
	double scale = fmax(fabs(a), fabs(b));
	return fabs(a - b) <= tol * scale;
}

/* The frequency-response oracle: equation (1) at s = j w, solved by Cramer's rule for (z1, z2) per unit
 * q, then every output from its definition.  *scale is the size of the
 * terms an output is formed from (|z1| + |z2| + 1 for differences). */
static inline double complex tu_freq_direct(const qcar_vehicle *v, qcar_signal sig,
                                            double f_hz, double *scale)
{
	const double w = 2.0 * 3.14159265358979323846 * f_hz;
	const double complex s = CMPLX(0.0, w);
	const double complex a11 = v->wheel_mass_kg * s * s + v->damping_ns_m * s + v->spring_n_m +
	                           v->tire_n_m;
	const double complex a12 = -(v->damping_ns_m * s + v->spring_n_m);
	const double complex a22 = v->body_mass_kg * s * s + v->damping_ns_m * s + v->spring_n_m;
	const double complex det = a11 * a22 - a12 * a12;
	const double complex z1 = v->tire_n_m * a22 / det, z2 = -a12 * v->tire_n_m / det;
	double complex h = 0.0;
	*scale = 0.0;
	switch (sig) {
	case QCAR_SIG_WHEEL: h = z1; break;
	case QCAR_SIG_BODY: h = z2; break;
	case QCAR_SIG_WHEEL_VEL: h = s * z1; break;
	case QCAR_SIG_BODY_VEL: h = s * z2; break;
	case QCAR_SIG_WHEEL_ACC: h = s * s * z1; break;
	case QCAR_SIG_BODY_ACC: h = s * s * z2; break;
	case QCAR_SIG_TRAVEL: h = z2 - z1; *scale = cabs(z1) + cabs(z2); break;
	case QCAR_SIG_TIRE: h = z1 - 1.0; *scale = cabs(z1) + 1.0; break;
	default: break;
	}
	if (*scale == 0.0)
		*scale = cabs(h);
	return h;
}


/* The body's largest displacement under the paper's pulse (qcar_input_paper,
 * 5 s at 1 ms) by the modal solution -- the eigen-decomposition, not the
 * discretisation the studies use.  NaN when a step fails. */
static inline double tu_modal_body_peak(const qcar_vehicle *v)
{
	qcar_model model;
	qcar_input in = qcar_input_paper();
	qcar_sim_plan plan;
	if (qcar_model_init(&model, v) != QCAR_OK ||
	    qcar_sim_plan_init(&plan, &model, &in, QCAR_PULSE_DEFAULT_DT_S,
	                       QCAR_PULSE_DEFAULT_DURATION_S, NULL) != QCAR_OK)
		return NAN;
	const size_t n = qcar_sim_plan_samples(&plan);
	double *y = malloc(n * QCAR_SIG_COUNT * sizeof *y);
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	double peak = NAN;
	if (y && ws && qcar_sim_modal_run(&plan, y, NULL, ws) == QCAR_OK) {
		peak = 0.0;
		for (size_t k = 0; k < n; k++)
			peak = fmax(peak, y[k * QCAR_SIG_COUNT + QCAR_SIG_BODY]);
	}
	qcar_modes_workspace_free(ws);
	free(y);
	return peak;
}

/* Writes len bytes of content into a new file made from template (mkstemp:
 * it ends in XXXXXX and receives the name); 0, or -1 on failure. */
static inline int tu_write_temp(char *template, const char *content, size_t len)
{
	int fd = mkstemp(template);
	if (fd < 0)
		return -1;
	int ok = write(fd, content, len) == (ssize_t)len;
	return close(fd) == 0 && ok ? 0 : -1;
}

#endif
