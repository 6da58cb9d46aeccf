/* failshim.c - failure injection for the tests, loaded with LD_PRELOAD in
 * front of build/qcar (which links libqcar statically and LAPACKE, FFTW and
 * libc dynamically, so these definitions take the place of the real ones).
 *
 *   QCAR_FAIL=NAME[:N][,NAME[:N]...]
 *       NAME is a LAPACKE routine without prefix and suffix (dgeev for
 *       LAPACKE_dgeev_work, dsygv, dgebal, dgehrd, dorghr, dgesv, zgesv,
 *       dgetrf, zgetrf, dgees), "fftw" for every FFTW planner,
 *       "fftw_c2r" for the complex-to-real one alone (and the complex
 *       planner of its split form, fftw_plan_many_dft), "fftw_r2c" for the
 *       one-dimensional real-to-complex one alone, or "fftw_alloc" for
 *       fftw_malloc, fftw_alloc_real and fftw_alloc_complex.  Without :N every call fails; with :N only the
 *       N-th call (1-based) does.  A failing LAPACKE call returns info = 1
 *       (the algorithm failed) and leaves its outputs untouched; a failing
 *       planner returns NULL, as FFTW does when it cannot plan.
 *   QCAR_FAIL_MALLOC_AFTER=N
 *       the first N calls of malloc, calloc and realloc made directly by the
 *       program's own code (the qcar binary with libqcar in it) succeed, the
 *       following ones return NULL with errno ENOMEM.  Calls from inside
 *       libc, LAPACK or the dynamic loader are never failed: only the
 *       program's own handling of a NULL is under test.
 *   QCAR_FPTRAP=1
 *       enables the floating-point traps FE_INVALID, FE_DIVBYZERO and
 *       FE_OVERFLOW before main: any such exception kills the program with
 *       SIGFPE (exit status 128 + 8 as the tests see it).
 *   QCAR_FAIL_LOG=FILE
 *       appends one line per injected failure (for the tests to check that
 *       the failure really happened).
 *
 * Only what the tests need: not thread-safe, glibc only (__libc_malloc). */
#include <dlfcn.h>
#include <errno.h>
#include <fenv.h>
#include <fcntl.h>
#include <link.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void *__libc_malloc(size_t size);
void *__libc_calloc(size_t n, size_t size);
void *__libc_realloc(void *p, size_t size);

/* ---- which calls fail ---- */

static void note(const char *what)
{
	const char *log = getenv("QCAR_FAIL_LOG");
	if (!log || !*log)
		return;
	int fd = open(log, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
	if (fd < 0)
		return;
	char line[128];
	int n = snprintf(line, sizeof line, "injected %s\n", what);
	if (n > 0 && write(fd, line, (size_t)n) < 0)
		n = 0;
	close(fd);
}

/* Counts calls per name; returns 1 if this call is to fail. */
static int should_fail(const char *name, unsigned long *calls)
{
	++*calls;
	const char *spec = getenv("QCAR_FAIL");
	if (!spec)
		return 0;
	size_t len = strlen(name);
	for (const char *p = spec; *p;) {
		const char *end = strchr(p, ',');
		size_t item = end ? (size_t)(end - p) : strlen(p);
		if (item >= len && strncmp(p, name, len) == 0 &&
		    (item == len || p[len] == ':')) {
			unsigned long nth = item == len ? 0 : strtoul(p + len + 1, NULL, 10);
			if (nth == 0 || nth == *calls) {
				note(name);
				return 1;
			}
		}
		p += item;
		if (*p == ',')
			p++;
	}
	return 0;
}

static void *next(const char *symbol)
{
	void *f = dlsym(RTLD_NEXT, symbol);
	if (!f) {
		static const char msg[] = "failshim: symbol not found\n";
		if (write(2, msg, sizeof msg - 1) < 0)
			_exit(99);
		_exit(99);
	}
	return f;
}

/* ---- LAPACKE ---- */

typedef int lapack_int;

#define LAPACKE_SHIM(name, short_name, params, args)                          \
	lapack_int name params;                                               \
	lapack_int name params                                                \
	{                                                                     \
		static unsigned long calls;                                   \
		static lapack_int (*real) params;                             \
		if (should_fail(short_name, &calls))                          \
			return 1;                                             \
		if (!real)                                                    \
			*(void **)&real = next(#name);                        \
		return real args;                                             \
	}

LAPACKE_SHIM(LAPACKE_dgeev_work, "dgeev",
             (int layout, char jobvl, char jobvr, lapack_int n, double *a, lapack_int lda,
              double *wr, double *wi, double *vl, lapack_int ldvl, double *vr,
              lapack_int ldvr, double *work, lapack_int lwork),
             (layout, jobvl, jobvr, n, a, lda, wr, wi, vl, ldvl, vr, ldvr, work, lwork))

LAPACKE_SHIM(LAPACKE_dsygv_work, "dsygv",
             (int layout, lapack_int itype, char jobz, char uplo, lapack_int n, double *a,
              lapack_int lda, double *b, lapack_int ldb, double *w, double *work,
              lapack_int lwork),
             (layout, itype, jobz, uplo, n, a, lda, b, ldb, w, work, lwork))

LAPACKE_SHIM(LAPACKE_dgesv_work, "dgesv",
             (int layout, lapack_int n, lapack_int nrhs, double *a, lapack_int lda,
              lapack_int *ipiv, double *b, lapack_int ldb),
             (layout, n, nrhs, a, lda, ipiv, b, ldb))

/* Complex routines take pointers to complex; void * is enough here. */
LAPACKE_SHIM(LAPACKE_zgesv_work, "zgesv",
             (int layout, lapack_int n, lapack_int nrhs, void *a, lapack_int lda,
              lapack_int *ipiv, void *b, lapack_int ldb),
             (layout, n, nrhs, a, lda, ipiv, b, ldb))

LAPACKE_SHIM(LAPACKE_dgebal_work, "dgebal",
             (int layout, char job, lapack_int n, double *a, lapack_int lda, lapack_int *ilo,
              lapack_int *ihi, double *scale),
             (layout, job, n, a, lda, ilo, ihi, scale))

LAPACKE_SHIM(LAPACKE_dgehrd_work, "dgehrd",
             (int layout, lapack_int n, lapack_int ilo, lapack_int ihi, double *a,
              lapack_int lda, double *tau, double *work, lapack_int lwork),
             (layout, n, ilo, ihi, a, lda, tau, work, lwork))

LAPACKE_SHIM(LAPACKE_dorghr_work, "dorghr",
             (int layout, lapack_int n, lapack_int ilo, lapack_int ihi, double *a,
              lapack_int lda, const double *tau, double *work, lapack_int lwork),
             (layout, n, ilo, ihi, a, lda, tau, work, lwork))

LAPACKE_SHIM(LAPACKE_dgetrf_work, "dgetrf",
             (int layout, lapack_int m, lapack_int n, double *a, lapack_int lda,
              lapack_int *ipiv),
             (layout, m, n, a, lda, ipiv))

LAPACKE_SHIM(LAPACKE_zgetrf_work, "zgetrf",
             (int layout, lapack_int m, lapack_int n, void *a, lapack_int lda,
              lapack_int *ipiv),
             (layout, m, n, a, lda, ipiv))

LAPACKE_SHIM(LAPACKE_dgees_work, "dgees",
             (int layout, char jobvs, char sort, void *select, lapack_int n, double *a,
              lapack_int lda, lapack_int *sdim, double *wr, double *wi, double *vs,
              lapack_int ldvs, double *work, lapack_int lwork, void *bwork),
             (layout, jobvs, sort, select, n, a, lda, sdim, wr, wi, vs, ldvs, work, lwork,
              bwork))

/* ---- FFTW planners: NULL is how FFTW says it cannot plan ---- */

typedef void *fftw_plan;
typedef double fftw_r2r_kind_dummy;

#define FFTW_SHIM(name, params, args)                                         \
	fftw_plan name params;                                                \
	fftw_plan name params                                                 \
	{                                                                     \
		static unsigned long calls;                                   \
		static fftw_plan (*real) params;                              \
		if (should_fail("fftw", &calls))                              \
			return NULL;                                          \
		if (!real)                                                    \
			*(void **)&real = next(#name);                        \
		return real args;                                             \
	}

/* Fails for "fftw" and for "fftw_r2c" (both counted). */
fftw_plan fftw_plan_dft_r2c_1d(int n, double *in, void *out, unsigned flags);
fftw_plan fftw_plan_dft_r2c_1d(int n, double *in, void *out, unsigned flags)
{
	static unsigned long calls, r2c_calls;
	static fftw_plan (*real)(int, double *, void *, unsigned);
	if (should_fail("fftw", &calls) | should_fail("fftw_r2c", &r2c_calls))
		return NULL;
	if (!real)
		*(void **)&real = next("fftw_plan_dft_r2c_1d");
	return real(n, in, out, flags);
}
/* Fails for "fftw" and for "fftw_c2r" (both counted). */
fftw_plan fftw_plan_dft_c2r_1d(int n, void *in, double *out, unsigned flags);
fftw_plan fftw_plan_dft_c2r_1d(int n, void *in, double *out, unsigned flags)
{
	static unsigned long calls, c2r_calls;
	static fftw_plan (*real)(int, void *, double *, unsigned);
	if (should_fail("fftw", &calls) | should_fail("fftw_c2r", &c2r_calls))
		return NULL;
	if (!real)
		*(void **)&real = next("fftw_plan_dft_c2r_1d");
	return real(n, in, out, flags);
}
/* Fails for "fftw" and for "fftw_c2r" (core_fftw_c2r_split's planner). */
fftw_plan fftw_plan_many_dft(int rank, const int *n, int howmany, void *in, const int *inembed,
                             int istride, int idist, void *out, const int *onembed, int ostride,
                             int odist, int sign, unsigned flags);
fftw_plan fftw_plan_many_dft(int rank, const int *n, int howmany, void *in, const int *inembed,
                             int istride, int idist, void *out, const int *onembed, int ostride,
                             int odist, int sign, unsigned flags)
{
	static unsigned long calls, c2r_calls;
	static fftw_plan (*real)(int, const int *, int, void *, const int *, int, int, void *,
	                         const int *, int, int, int, unsigned);
	if (should_fail("fftw", &calls) | should_fail("fftw_c2r", &c2r_calls))
		return NULL;
	if (!real)
		*(void **)&real = next("fftw_plan_many_dft");
	return real(rank, n, howmany, in, inembed, istride, idist, out, onembed, ostride, odist,
	            sign, flags);
}
FFTW_SHIM(fftw_plan_dft_1d, (int n, void *in, void *out, int sign, unsigned flags),
          (n, in, out, sign, flags))
FFTW_SHIM(fftw_plan_r2r_1d, (int n, double *in, double *out, int kind, unsigned flags),
          (n, in, out, kind, flags))
FFTW_SHIM(fftw_plan_dft_r2c, (int rank, const int *n, double *in, void *out, unsigned flags),
          (rank, n, in, out, flags))
FFTW_SHIM(fftw_plan_many_dft_r2c,
          (int rank, const int *n, int howmany, double *in, const int *inembed, int istride,
           int idist, void *out, const int *onembed, int ostride, int odist, unsigned flags),
          (rank, n, howmany, in, inembed, istride, idist, out, onembed, ostride, odist, flags))

/* FFTW's own allocators (QCAR_FAIL=fftw_alloc): NULL as from malloc. */
#define FFTW_ALLOC_SHIM(name)                                                 \
	void *name(size_t n);                                                 \
	void *name(size_t n)                                                  \
	{                                                                     \
		static unsigned long calls;                                   \
		static void *(*real)(size_t);                                 \
		if (should_fail("fftw_alloc", &calls))                        \
			return NULL;                                          \
		if (!real)                                                    \
			*(void **)&real = next(#name);                        \
		return real(n);                                               \
	}

FFTW_ALLOC_SHIM(fftw_alloc_real)
FFTW_ALLOC_SHIM(fftw_alloc_complex)
FFTW_ALLOC_SHIM(fftw_malloc)

/* ---- allocation ---- */

static uintptr_t prog_lo[8], prog_hi[8];
static int prog_segments;
static long malloc_budget = -1;   /* -1: never fail */

static int find_program(struct dl_phdr_info *info, size_t size, void *data)
{
	(void)size; (void)data;
	/* The first object is the program itself. */
	for (int i = 0; i < info->dlpi_phnum && prog_segments < 8; i++) {
		const ElfW(Phdr) *ph = &info->dlpi_phdr[i];
		if (ph->p_type == PT_LOAD && (ph->p_flags & PF_X)) {
			prog_lo[prog_segments] = info->dlpi_addr + ph->p_vaddr;
			prog_hi[prog_segments] = info->dlpi_addr + ph->p_vaddr + ph->p_memsz;
			prog_segments++;
		}
	}
	return 1;
}

__attribute__((constructor)) static void init(void)
{
	const char *trap = getenv("QCAR_FPTRAP");
	if (trap && *trap == '1')
		feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
	const char *n = getenv("QCAR_FAIL_MALLOC_AFTER");
	if (n && *n) {
		dl_iterate_phdr(find_program, NULL);
		malloc_budget = strtol(n, NULL, 10);
	}
}

static int fail_alloc(const void *caller)
{
	if (malloc_budget < 0)
		return 0;
	uintptr_t pc = (uintptr_t)caller;
	int ours = 0;
	for (int i = 0; i < prog_segments; i++)
		ours |= pc >= prog_lo[i] && pc < prog_hi[i];
	if (!ours)
		return 0;
	if (malloc_budget > 0) {
		malloc_budget--;
		return 0;
	}
	note("malloc");
	errno = ENOMEM;
	return 1;
}

void *malloc(size_t size)
{
	if (fail_alloc(__builtin_return_address(0)))
		return NULL;
	return __libc_malloc(size);
}

void *calloc(size_t n, size_t size)
{
	if (fail_alloc(__builtin_return_address(0)))
		return NULL;
	return __libc_calloc(n, size);
}

void *realloc(void *p, size_t size)
{
	if (fail_alloc(__builtin_return_address(0)))
		return NULL;
	return __libc_realloc(p, size);
}
