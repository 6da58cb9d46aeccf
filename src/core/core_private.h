/* core_private.h - what every file of libqcar shares, never installed:
 * the public API with its symbols exported, pi, C11's CMPLX where the C
 * library lacks it (glibc with clang), and the one gateway to each outside
 * numerical library. */
#ifndef CORE_PRIVATE_H
#define CORE_PRIVATE_H

#define QCAR_BUILDING 1
#include "qcar.h"

#include <stddef.h>
#include <complex.h>
#include <math.h>
#include <stdint.h>

#ifndef CMPLX
static inline double complex core_cmplx_(double re, double im)
{
	double complex z;
	((double *)&z)[0] = re;   /* C11 6.2.5: a complex is an array of two reals */
	((double *)&z)[1] = im;
	return z;
}
#define CMPLX(re, im) core_cmplx_((re), (im))
#endif
#ifndef CMPLXL
static inline long double complex core_cmplxl_(long double re, long double im)
{
	long double complex z;
	((long double *)&z)[0] = re;
	((long double *)&z)[1] = im;
	return z;
}
#define CMPLXL(re, im) core_cmplxl_((re), (im))
#endif

#define CORE_PI 3.14159265358979323846264338327950288
#define CORE_TWO_PI (2.0 * CORE_PI)

/* The plain complex product and reciprocal, for finite operands: C's
 * complex * and / check for infinities and NaNs on every call (Annex G),
 * which costs more than the arithmetic in the small kernels here. */
static inline double complex core_cmul(double complex a, double complex b)
{
	return CMPLX(creal(a) * creal(b) - cimag(a) * cimag(b),
	             creal(a) * cimag(b) + cimag(a) * creal(b));
}
static inline double complex core_cinv(double complex z)
{
	/* Scaled by the larger part (Smith), so that |z|^2 neither overflows
	 * nor underflows. */
	double re = creal(z), im = cimag(z);
	if (fabs(re) >= fabs(im)) {
		double r = im / re, d = re + im * r;
		return CMPLX(1.0 / d, -r / d);
	}
	double r = re / im, d = re * r + im;
	return CMPLX(r / d, -1.0 / d);
}
/* a / b, Smith's scaling as core_cinv (core_cinv(z) is core_cdiv(1, z)
 * bit for bit). */
static inline double complex core_cdiv(double complex a, double complex b)
{
	double ar = creal(a), ai = cimag(a), re = creal(b), im = cimag(b);
	if (fabs(re) >= fabs(im)) {
		double r = im / re, d = re + im * r;
		return CMPLX((ar + ai * r) / d, (ai - ar * r) / d);
	}
	double r = re / im, d = re * r + im;
	return CMPLX((ar * r + ai) / d, (ai * r - ar) / d);
}

/* SplitMix64 (Steele, Lea and Flood 2014; Vigna's constants): the state
 * advances by CORE_SPLITMIX_GAMMA per draw, each output is the state
 * through the finaliser, so the k-th output (k >= 1) from seed s is
 * core_splitmix_output(s, k), a function of (s, k) alone.
 * CORE_SPLITMIX_MIX is the finaliser written once, for a uint64_t lvalue
 * or a GCC/clang vector of them (the operators act lane by lane). */
#define CORE_SPLITMIX_GAMMA UINT64_C(0x9e3779b97f4a7c15)
#define CORE_SPLITMIX_MIX(z)                                         \
	((z) = ((z) ^ ((z) >> 30)) * UINT64_C(0xbf58476d1ce4e5b9),   \
	 (z) = ((z) ^ ((z) >> 27)) * UINT64_C(0x94d049bb133111eb),   \
	 (z) = (z) ^ ((z) >> 31))
static inline uint64_t core_splitmix_mix(uint64_t z)
{
	CORE_SPLITMIX_MIX(z);
	return z;
}
static inline uint64_t core_splitmix_output(uint64_t seed, uint64_t k)
{
	return core_splitmix_mix(seed + k * CORE_SPLITMIX_GAMMA);
}

/* core/csolve.c: solves a x = b for a small complex a (n x n, n <= 64,
 * column-major, overwritten by its LU factors with partial pivoting, the
 * row swaps in piv) and b (n x nrhs, column-major, overwritten by x).  The
 * determinant is then the product of a's diagonal times the sign of the
 * swaps (*swaps, may be NULL, counts them).  QCAR_ELAPACK for an exactly
 * zero pivot (a singular), QCAR_EINVAL for a bad size.  Without LAPACK:
 * for n of a few units its calls cost more than the arithmetic.
 * core_csolve_inline is the same, for callers with a constant n in a hot
 * loop (the compiler unrolls it there). */
qcar_status core_csolve(int n, int nrhs, double complex *a, double complex *b, int *swaps);
/* |re| + |im|: a pivot's size, as LAPACK's izamax judges it. */
static inline double core_csize1(double complex z)
{
	return fabs(creal(z)) + fabs(cimag(z));
}
static inline qcar_status core_csolve_inline(int n, int nrhs, double complex *a, double complex *b,
                                             int *swaps)
{
	if (n < 1 || n > 64 || nrhs < 0 || !a || (nrhs > 0 && !b))
		return QCAR_EINVAL;
	int nswap = 0;
	for (int k = 0; k < n; k++) {
		int p = k;
		double best = core_csize1(a[k + k * n]);
		for (int i = k + 1; i < n; i++)
			if (core_csize1(a[i + k * n]) > best)
				best = core_csize1(a[i + k * n]), p = i;
		if (best == 0.0)
			return QCAR_ELAPACK;
		if (p != k) {
			nswap++;
			for (int j = 0; j < n; j++) {
				double complex t = a[k + j * n];
				a[k + j * n] = a[p + j * n];
				a[p + j * n] = t;
			}
			for (int j = 0; j < nrhs; j++) {
				double complex t = b[k + j * n];
				b[k + j * n] = b[p + j * n];
				b[p + j * n] = t;
			}
		}
		const double complex inv = core_cinv(a[k + k * n]);
		for (int i = k + 1; i < n; i++) {
			const double complex l = core_cmul(a[i + k * n], inv);
			a[i + k * n] = l;
			for (int j = k + 1; j < n; j++)
				a[i + j * n] -= core_cmul(l, a[k + j * n]);
			for (int j = 0; j < nrhs; j++)
				b[i + j * n] -= core_cmul(l, b[k + j * n]);
		}
	}
	for (int j = 0; j < nrhs; j++)
		for (int i = n - 1; i >= 0; i--) {
			double complex s = b[i + j * n];
			for (int l = i + 1; l < n; l++)
				s -= core_cmul(a[i + l * n], b[l + j * n]);
			b[i + j * n] = core_cmul(s, core_cinv(a[i + i * n]));
		}
	if (swaps)
		*swaps = nswap;
	return QCAR_OK;
}

/* Solves a x = b for a small real a (n x n, row-major, overwritten by its
 * eliminated form) and b (n values, overwritten by x), by Gaussian
 * elimination with partial pivoting; 0 for an exactly zero pivot.  Inline
 * for the quartic's Newton step, where a LAPACK call costs more than the
 * arithmetic of a 4 x 4. */
static inline int core_dsolve_inline(int n, double *a, double *b)
{
	for (int k = 0; k < n; k++) {
		int piv = k;
		for (int i = k + 1; i < n; i++)
			if (fabs(a[i * n + k]) > fabs(a[piv * n + k]))
				piv = i;
		if (!(fabs(a[piv * n + k]) > 0.0))
			return 0;
		if (piv != k) {
			for (int c = 0; c < n; c++) {
				double t = a[k * n + c];
				a[k * n + c] = a[piv * n + c];
				a[piv * n + c] = t;
			}
			double t = b[k];
			b[k] = b[piv];
			b[piv] = t;
		}
		for (int i = k + 1; i < n; i++) {
			double l = a[i * n + k] / a[k * n + k];
			for (int c = k; c < n; c++)
				a[i * n + c] -= l * a[k * n + c];
			b[i] -= l * b[k];
		}
	}
	for (int k = n - 1; k >= 0; k--) {
		double s = b[k];
		for (int c = k + 1; c < n; c++)
			s -= a[k * n + c] * b[c];
		b[k] = s / a[k * n + k];
	}
	return 1;
}

/* core/error.c: filling a qcar_error (any of them may be NULL: then only
 * the status is returned).  clear empties it; at records the field at
 * fault with no message; set records field and a one-line message; line
 * records the 1-based line of an input file and a message.  Each but clear
 * returns st, so that a failure reads `return core_error_set(err, st, ...)`. */
void core_error_clear(qcar_error *err);
qcar_status core_error_at(qcar_error *err, qcar_status st, const char *field);
qcar_status core_error_set(qcar_error *err, qcar_status st, const char *field, const char *fmt,
                           ...) __attribute__((format(printf, 4, 5)));
qcar_status core_error_line(qcar_error *err, qcar_status st, long line, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));

/* core/lapack.c: the only file that calls LAPACKE.  Column-major arguments.
 * Each returns QCAR_OK, QCAR_EINVAL for bad sizes or QCAR_ELAPACK. */

/* Workspace size (in doubles) dgeev needs for right eigenvectors of n x n. */
qcar_status core_lapack_dgeev_lwork(int n, int *lwork);
/* Eigenvalues (wr, wi) and right eigenvectors vr (n x n) of a (overwritten). */
qcar_status core_lapack_dgeev(int n, double *a, double *wr, double *wi, double *vr,
                              double *work, int lwork);
/* The eigenvalues alone (dgeev without vectors: the same balancing and
 * Hessenberg QR, a third less work); work of core_lapack_dgeev_lwork. */
qcar_status core_lapack_dgeev_values(int n, double *a, double *wr, double *wi, double *work,
                                     int lwork);
/* Generalised symmetric-definite problem K phi = w M phi; eigenvalues
 * ascending into w, eigenvectors into k, m overwritten.  n <= 8. */
qcar_status core_lapack_dsygv(int n, double *k, double *m, double *w);
/* Balancing by a diagonal similarity (dgebal, job 'S', no permutation):
 * a is overwritten by D^-1 a D, scale receives the diagonal of D. */
qcar_status core_lapack_dgebal(int n, double *a, double *scale);
/* Hessenberg reduction a = Q H Q^T (dgehrd, dorghr): a is overwritten by H
 * with the entries below the subdiagonal set to zero, q receives Q.
 * n <= 8. */
qcar_status core_lapack_dgehrd(int n, double *a, double *q);
/* Solves a x = b by LU with partial pivoting: a (n x n) is overwritten by
 * its factors, b (n x nrhs) by x, ipiv gets n pivots.  QCAR_ELAPACK when a
 * is exactly singular. */
qcar_status core_lapack_dgesv(int n, int nrhs, double *a, int *ipiv, double *b);
/* The same for complex a and b (C99 double _Complex, layout of LAPACK's). */
qcar_status core_lapack_zgesv(int n, int nrhs, double _Complex *a, int *ipiv,
                              double _Complex *b);

/* Solves a x = b for symmetric positive definite a by Cholesky (dposv,
 * lower triangle read): a is overwritten by its factor, b (n x nrhs) by x.
 * QCAR_ELAPACK when a is not positive definite, with *bad_pivot (may be
 * NULL) the 0-based index of the first pivot that is not positive, else
 * -1. */
qcar_status core_lapack_dposv(int n, int nrhs, double *a, double *b, int *bad_pivot);

/* Real Schur form a = vs T vs^T (dgees, no ordering): a (n x n) is
 * overwritten by T, upper quasi-triangular with 2x2 blocks in standard
 * form for complex pairs; eigenvalues into (wr, wi), the orthogonal vs
 * (n x n).  n <= 16. */
qcar_status core_lapack_dgees(int n, double *a, double *wr, double *wi, double *vs);

/* core/fftw.c: the only file that calls FFTW.  Sizes are at most INT_MAX.
 * Planning and destroying are not thread-safe (FFTW's planner and the
 * table of shared plans are global); executing a plan is. */
typedef struct core_fftw_plan core_fftw_plan;

/* SIMD-aligned arrays of n doubles / complex doubles; NULL when out of
 * memory or n is 0 or too large.  Freed with core_fftw_free (NULL: no-op). */
double *core_fftw_alloc_real(size_t n);
double _Complex *core_fftw_alloc_complex(size_t n);
void core_fftw_free(void *p);
/* An array of a long record (bytes of it): from bytes >=
 * CORE_FFTW_HUGE_MIN_BYTES on, aligned to 2 MB and advised for
 * transparent huge pages where the system has them, so that first
 * touching it costs a page fault per 2 MB instead of one per 4 kB
 * (doc/performance.md); smaller, as core_fftw_alloc_real.  SIMD-aligned
 * either way.  NULL when out of memory or bytes is 0 or above what a
 * transform takes.  Freed with core_fftw_free_huge and the same bytes
 * (NULL: no-op). */
#define CORE_FFTW_HUGE_MIN_BYTES ((size_t)4 << 20)
void *core_fftw_alloc_huge(size_t bytes);
void core_fftw_free_huge(void *p, size_t bytes);
/* Plan of the length-n real-to-complex DFT from in to out (n/2+1 values),
 * unnormalised: out[k] = sum_j in[j] exp(-2 pi i j k / n).  measure selects
 * FFTW_MEASURE (which overwrites in and out) over FFTW_ESTIMATE.  Planned
 * once per length and planner: while a plan of n lives, asking again
 * returns it (counted; in and out untouched), each destroy releases one.
 * QCAR_EINVAL, QCAR_ENOMEM, QCAR_EFFTW. */
qcar_status core_fftw_r2c_plan(size_t n, double *in, double _Complex *out, int measure,
                               core_fftw_plan **plan);
/* Executes plan on in and out, which must have the alignment of the arrays
 * it was made with (core_fftw_same_alignment); in is preserved. */
void core_fftw_r2c_execute(core_fftw_plan *plan, double *in, double _Complex *out);
/* Plan of the length-n complex-to-real DFT from in (n/2+1 values, the
 * half spectrum of a real sequence) to out, unnormalised:
 * out[j] = sum_k in[k] exp(2 pi i j k / n) over the full Hermitian
 * spectrum.  Executing overwrites in.  FFTW_ESTIMATE (deterministic).
 * QCAR_EINVAL (n < 2), QCAR_EFFTW. */
qcar_status core_fftw_c2r_plan(size_t n, double _Complex *in, double *out, core_fftw_plan **plan);
void core_fftw_c2r_execute(core_fftw_plan *plan, double _Complex *in, double *out);
/* The same complex-to-real DFT as core_fftw_c2r_plan's, for even n >= 4,
 * computed as one complex DFT of m = n/2 (even and odd samples as real
 * and imaginary parts) in four steps, m = m1 m2 with m1 the largest
 * divisor <= sqrt m: m1 transforms of m2, twiddles, m2 transforms of m1.
 * Its twiddle factors come from two tables of about sqrt n values each
 * (correctly rounded, products within 2 ulp), where FFTW's plan of n
 * computes every one of them in long double on every plan: the dearest
 * part of a long record's synthesis (doc/theory-road.md, section 9).
 * in (n/2 + 1 values) is overwritten; out (n doubles) must have FFTW's
 * alignment (core_fftw_alloc_*).  Planned, executed and destroyed in one
 * call.  QCAR_EINVAL, QCAR_ENOMEM, QCAR_EFFTW. */
qcar_status core_fftw_c2r_split(size_t n, double _Complex *in, double *out);
/* Nonzero when a and b have the same SIMD alignment. */
int core_fftw_same_alignment(const void *a, const void *b);
/* NULL is a no-op. */
void core_fftw_destroy(core_fftw_plan *plan);

/* core/format.c: the decimal exponents of Schubfach (doc/theory-format.md)
 * by fixed-point multiplication (arithmetic right shift): floor(q log10 2),
 * floor(log10(3/4 2^q)) and floor(e log2 10).  tools/format_pow10.c, run
 * at build time, checks each against exact arithmetic over the exponents
 * of the doubles and fails the build if one is off. */
static inline int core_flog10_pow2(int q)
{
	return (int)((int64_t)q * 661971961083 >> 41);
}
static inline int core_flog10_three_quarters_pow2(int q)
{
	return (int)(((int64_t)q * 661971961083 - 274743187321) >> 41);
}
static inline int core_flog2_pow10(int e)
{
	return (int)((int64_t)e * 913124641741 >> 38);
}

#endif
