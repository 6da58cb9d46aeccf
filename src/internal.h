/* internal.h - declarations shared inside libqcar, never installed. */
#ifndef QCAR_INTERNAL_H
#define QCAR_INTERNAL_H

#define QCAR_BUILDING 1
#include "qcar.h"

#include <complex.h>
#include <stddef.h>

/* glibc defines CMPLX only for gcc >= 4.7 as it sees it; clang identifies
 * itself as gcc 4.2 but has the same builtin. */
#ifndef CMPLX
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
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

/* vehicle_file.c: the parser behind qcar_vehicle_load, on text already in
 * memory (for the fuzzing harness and the tests).  buf holds size bytes and
 * buf[size] must be '\0'.  Same results as qcar_vehicle_load, QCAR_EINVAL
 * if buf is not terminated. */
qcar_status qcar_vehicle_parse(const char *buf, size_t size, qcar_vehicle *vehicle,
                               qcar_error *err);

#endif
