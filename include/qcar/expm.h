/* qcar/expm.h - the matrix exponential by scaling and squaring with Pade
 * approximants (Higham 2005).  Theory: doc/theory-time.md. */
#ifndef QCAR_EXPM_H
#define QCAR_EXPM_H

#include "status.h"

/* How an exponential was computed. */
typedef struct qcar_expm_info {
	int degree;        /* Pade degree m, one of 3, 5, 7, 9, 13 */
	int squarings;     /* s: A was scaled by 2^-s and the result squared s times */
	double norm1;      /* ||A||_1 of the matrix given, which chose m and s */
} qcar_expm_info;

/* Scratch space for n x n exponentials; one per thread. */
typedef struct qcar_expm_workspace qcar_expm_workspace;

/* Workspace for matrices up to n x n (n >= 1).  NULL when n < 1, when n is
 * so large that the sizes overflow, or when out of memory. */
QCAR_API qcar_expm_workspace *qcar_expm_workspace_alloc(int n);
/* NULL is a no-op. */
QCAR_API void qcar_expm_workspace_free(qcar_expm_workspace *ws);

/* e^A of the n x n matrix a (row-major, n*n doubles) into out (row-major,
 * n*n doubles; may not overlap a), by Algorithm 2.3 of N. J. Higham, "The
 * scaling and squaring method for the matrix exponential revisited", SIAM
 * J. Matrix Anal. Appl. 26(4), 2005: the smallest Pade degree m in
 * {3, 5, 7, 9} with ||A||_1 <= theta_m, otherwise m = 13 after scaling A
 * by 2^-s with s = max(0, ceil(log2(||A||_1 / theta_13))), then s
 * squarings.  The linear solve is LAPACK dgesv.  info (may be NULL) says
 * which m and s were used.  Does not allocate.
 * Errors: QCAR_EINVAL for NULL pointers, n < 1 or n larger than the
 * workspace; QCAR_ENONFINITE when a holds NaN or Inf or the result
 * overflows; QCAR_ELAPACK when the Pade denominator is singular (cannot
 * happen within the theta bounds in exact arithmetic).  out is
 * unspecified on failure. */
QCAR_API qcar_status qcar_expm_compute(int n, const double *a, double *out,
                                       qcar_expm_info *info, qcar_expm_workspace *ws);

#endif
