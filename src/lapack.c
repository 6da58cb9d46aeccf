/* lapack.c - every call into LAPACKE goes through this file. */
#include "internal.h"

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

qcar_status qcar_lapack_dgeev_lwork(int n, int *lwork)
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

qcar_status qcar_lapack_dgeev(int n, double *a, double *wr, double *wi, double *vr,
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

qcar_status qcar_lapack_dsygv(int n, double *k, double *m, double *w)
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
