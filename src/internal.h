/* internal.h - declarations shared inside libqcar, never installed. */
#ifndef QCAR_INTERNAL_H
#define QCAR_INTERNAL_H

#define QCAR_BUILDING 1
#include "qcar.h"

#include <stddef.h>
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

#define QCAR_PI 3.14159265358979323846264338327950288
#define QCAR_TWO_PI (2.0 * QCAR_PI)

/* lapack.c: the only file that calls LAPACKE.  Column-major arguments.
 * Each returns QCAR_OK, QCAR_EINVAL for bad sizes or QCAR_ELAPACK. */

/* Workspace size (in doubles) dgeev needs for right eigenvectors of n x n. */
qcar_status qcar_lapack_dgeev_lwork(int n, int *lwork);
/* Eigenvalues (wr, wi) and right eigenvectors vr (n x n) of a (overwritten). */
qcar_status qcar_lapack_dgeev(int n, double *a, double *wr, double *wi, double *vr,
                              double *work, int lwork);
/* Generalised symmetric-definite problem K phi = w M phi; eigenvalues
 * ascending into w, eigenvectors into k, m overwritten.  n <= 8. */
qcar_status qcar_lapack_dsygv(int n, double *k, double *m, double *w);
/* Balancing by a diagonal similarity (dgebal, job 'S', no permutation):
 * a is overwritten by D^-1 a D, scale receives the diagonal of D. */
qcar_status qcar_lapack_dgebal(int n, double *a, double *scale);
/* Hessenberg reduction a = Q H Q^T (dgehrd, dorghr): a is overwritten by H
 * with the entries below the subdiagonal set to zero, q receives Q.
 * n <= 8. */
qcar_status qcar_lapack_dgehrd(int n, double *a, double *q);
/* Solves a x = b for one right-hand side (zgesv): a (n x n) is overwritten
 * by its LU factors, b by x; ipiv has n entries. */
qcar_status qcar_lapack_zgesv(int n, double _Complex *a, int *ipiv, double _Complex *b);

#endif
