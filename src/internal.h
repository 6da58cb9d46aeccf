/* internal.h - declarations shared inside libqcar, never installed. */
#ifndef QCAR_INTERNAL_H
#define QCAR_INTERNAL_H

#define QCAR_BUILDING 1
#include "qcar.h"

#include <stddef.h>
#include "cmplx.h"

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

/* fftw.c: the only file that calls FFTW.  Sizes are at most INT_MAX.
 * Planning and destroying are not thread-safe (FFTW's planner is global);
 * executing a plan is. */
typedef struct qcar_fftw_plan qcar_fftw_plan;

/* SIMD-aligned arrays of n doubles / complex doubles; NULL when out of
 * memory or n is 0 or too large.  Freed with qcar_fftw_free (NULL: no-op). */
double *qcar_fftw_alloc_real(size_t n);
double _Complex *qcar_fftw_alloc_complex(size_t n);
void qcar_fftw_free(void *p);
/* Plan of the length-n real-to-complex DFT from in to out (n/2+1 values),
 * unnormalised: out[k] = sum_j in[j] exp(-2 pi i j k / n).  measure selects
 * FFTW_MEASURE (which overwrites in and out) over FFTW_ESTIMATE.
 * QCAR_EINVAL, QCAR_EFFTW. */
qcar_status qcar_fftw_r2c_plan(size_t n, double *in, double _Complex *out, int measure,
                               qcar_fftw_plan **plan);
/* Executes plan on in and out, which must have the alignment of the arrays
 * it was made with (qcar_fftw_same_alignment); in is preserved. */
void qcar_fftw_r2c_execute(qcar_fftw_plan *plan, double *in, double _Complex *out);
/* Nonzero when a and b have the same SIMD alignment. */
int qcar_fftw_same_alignment(const void *a, const void *b);
/* NULL is a no-op. */
void qcar_fftw_destroy(qcar_fftw_plan *plan);

/* vehicle_file.c: the parser behind qcar_vehicle_load, on text already in
 * memory (for the fuzzing harness and the tests).  buf holds size bytes and
 * buf[size] must be '\0'.  Same results as qcar_vehicle_load, QCAR_EINVAL
 * if buf is not terminated. */
qcar_status qcar_vehicle_parse(const char *buf, size_t size, qcar_vehicle *vehicle,
                               qcar_error *err);

#endif
