/* internal.h - declarations shared inside libqcar, never installed. */
#ifndef QCAR_INTERNAL_H
#define QCAR_INTERNAL_H

#define QCAR_BUILDING 1
#include "qcar.h"

#include <stddef.h>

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
/* Solves a x = b by LU with partial pivoting: a (n x n) is overwritten by
 * its factors, b (n x nrhs) by x, ipiv gets n pivots.  QCAR_ELAPACK when a
 * is exactly singular. */
qcar_status qcar_lapack_dgesv(int n, int nrhs, double *a, int *ipiv, double *b);
/* The same for complex a and b (C99 double _Complex, layout of LAPACK's). */
qcar_status qcar_lapack_zgesv(int n, int nrhs, double _Complex *a, int *ipiv,
                              double _Complex *b);

/* expm.c: qcar_expm_compute on caller scratch of QCAR_EXPM_SCRATCH(n)
 * doubles and n pivots, for callers with a small fixed n (no allocation). */
#define QCAR_EXPM_SCRATCH(n) (8 * (n) * (n))
qcar_status qcar_expm_core(int n, const double *a, double *out, qcar_expm_info *info,
                           double *scratch, int *ipiv);

/* discretize.c: Ps(tau), the state after tau from rest under q = sin(w s)
 * (the exact part-step of a sinusoid that starts inside a step). */
qcar_status qcar_discrete_sine_part(const qcar_model *model, double tau_s, double omega_rad_s,
                                    double psin[QCAR_NSTATE]);

/* sim.c: accumulating a qcar_sim_check over samples (begin, add per
 * sample k with the exact and the other QCAR_SIG_COUNT outputs, end). */
void qcar_sim_check_begin(qcar_sim_check *c);
void qcar_sim_check_add(qcar_sim_check *c, size_t k, const double *exact, const double *other);
void qcar_sim_check_end(qcar_sim_check *c);

#endif
