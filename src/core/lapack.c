/* lapack.c - every call into LAPACKE goes through this file. */
#include "core/core_private.h"

#include <lapacke.h>
#include <math.h>

/* LAPACK's error handler prints; a NaN or Inf on entry would reach it from
 * deep inside (DGEBAL), so inputs are checked here first. */
static int all_finite(const double *x, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!isfinite(x[i]))
			return 0;
	return 1;
}

qcar_status core_lapack_dgeev_lwork(int n, int *lwork)
{
	if (n < 1 || !lwork)
		return QCAR_EINVAL;
	double query, dummy = 0.0;
	lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', n, &dummy, n,
	                                     &dummy, &dummy, NULL, 1, &dummy, n, &query, -1);
	if (info != 0)
		return QCAR_ELAPACK;
	*lwork = (int)query;
	return QCAR_OK;
}

qcar_status core_lapack_dgeev(int n, double *a, double *wr, double *wi, double *vr,
                              double *work, int lwork)
{
	if (n < 1 || !a || !wr || !wi || !vr || !work)
		return QCAR_EINVAL;
	if (!all_finite(a, (size_t)n * (size_t)n))
		return QCAR_ENONFINITE;
	lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', n, a, n, wr, wi,
	                                     NULL, 1, vr, n, work, lwork);
	return info == 0 ? QCAR_OK : QCAR_ELAPACK;
}

qcar_status core_lapack_dgeev_values(int n, double *a, double *wr, double *wi, double *work,
                                     int lwork)
{
	if (n < 1 || !a || !wr || !wi || !work)
		return QCAR_EINVAL;
	if (!all_finite(a, (size_t)n * (size_t)n))
		return QCAR_ENONFINITE;
	double dummy = 0.0;
	lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', n, a, n, wr, wi, NULL, 1,
	                                     &dummy, 1, work, lwork);
	return info == 0 ? QCAR_OK : QCAR_ELAPACK;
}

qcar_status core_lapack_dsygv(int n, double *k, double *m, double *w)
{
	if (n < 1 || n > 8 || !k || !m || !w)
		return QCAR_EINVAL;
	if (!all_finite(k, (size_t)n * (size_t)n) || !all_finite(m, (size_t)n * (size_t)n))
		return QCAR_ENONFINITE;
	double work[64];
	lapack_int info = LAPACKE_dsygv_work(LAPACK_COL_MAJOR, 1, 'V', 'U', n, k, n, m, n,
	                                     w, work, 64);
	return info == 0 ? QCAR_OK : QCAR_ELAPACK;
}

qcar_status core_lapack_dgebal(int n, double *a, double *scale)
{
	if (n < 1 || !a || !scale)
		return QCAR_EINVAL;
	lapack_int ilo, ihi;
	lapack_int info = LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'S', n, a, n, &ilo, &ihi, scale);
	return info == 0 ? QCAR_OK : QCAR_ELAPACK;
}

qcar_status core_lapack_dgehrd(int n, double *a, double *q)
{
	if (n < 1 || n > 8 || !a || !q)
		return QCAR_EINVAL;
	double tau[8], work[512];
	lapack_int info = LAPACKE_dgehrd_work(LAPACK_COL_MAJOR, n, 1, n, a, n, tau, work, 512);
	if (info != 0)
		return QCAR_ELAPACK;
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++)
			q[i + j * n] = a[i + j * n];
	info = LAPACKE_dorghr_work(LAPACK_COL_MAJOR, n, 1, n, q, n, tau, work, 512);
	if (info != 0)
		return QCAR_ELAPACK;
	/* dgehrd leaves the reflectors below the subdiagonal. */
	for (int j = 0; j < n; j++)
		for (int i = j + 2; i < n; i++)
			a[i + j * n] = 0.0;
	return QCAR_OK;
}

qcar_status core_lapack_dgesv(int n, int nrhs, double *a, int *ipiv, double *b)
{
	if (n < 1 || nrhs < 1 || !a || !ipiv || !b)
		return QCAR_EINVAL;
	lapack_int info = LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, nrhs, a, n, ipiv, b, n);
	return info == 0 ? QCAR_OK : QCAR_ELAPACK;
}

qcar_status core_lapack_zgesv(int n, int nrhs, double _Complex *a, int *ipiv,
                              double _Complex *b)
{
	if (n < 1 || nrhs < 1 || !a || !ipiv || !b)
		return QCAR_EINVAL;
	lapack_int info = LAPACKE_zgesv_work(LAPACK_COL_MAJOR, n, nrhs,
	                                     (lapack_complex_double *)a, n, ipiv,
	                                     (lapack_complex_double *)b, n);
	return info == 0 ? QCAR_OK : QCAR_ELAPACK;
}

qcar_status core_lapack_dgees(int n, double *a, double *wr, double *wi, double *vs)
{
	if (n < 1 || n > 16 || !a || !wr || !wi || !vs)
		return QCAR_EINVAL;
	if (!all_finite(a, (size_t)n * (size_t)n))
		return QCAR_ENONFINITE;
	/* 3n is dgees's minimum; more lets dhseqr block.  No sorting, so
	 * neither select nor bwork is referenced. */
	double work[16 * 8];
	lapack_int sdim;
	lapack_int info = LAPACKE_dgees_work(LAPACK_COL_MAJOR, 'V', 'N', NULL, n, a, n, &sdim,
	                                     wr, wi, vs, n, work, 16 * 8, NULL);
	return info == 0 ? QCAR_OK : QCAR_ELAPACK;
}

qcar_status core_lapack_dposv(int n, int nrhs, double *a, double *b, int *bad_pivot)
{
	if (n < 1 || nrhs < 1 || !a || !b)
		return QCAR_EINVAL;
	if (!all_finite(a, (size_t)n * (size_t)n) || !all_finite(b, (size_t)n * (size_t)nrhs))
		return QCAR_ENONFINITE;
	lapack_int info = LAPACKE_dposv_work(LAPACK_COL_MAJOR, 'L', n, nrhs, a, n, b, n);
	if (bad_pivot)
		*bad_pivot = info > 0 ? (int)info - 1 : -1;
	return info == 0 ? QCAR_OK : QCAR_ELAPACK;
}
