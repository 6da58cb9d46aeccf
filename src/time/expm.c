/* expm.c - matrix exponential by scaling and squaring with Pade approximants. */
#include "time/time_private.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct qcar_expm_workspace {
	int n;
	double *scratch;   /* TIME_EXPM_SCRATCH(n) doubles */
	int *ipiv;
};

/* Higham 2005, Table 2.3: the largest ||A||_1 for which the [m/m] Pade
 * approximant has backward error <= 2^-53. */
static const double theta3 = 1.495585217958292e-2;
static const double theta5 = 2.539398330063230e-1;
static const double theta7 = 9.504178996162932e-1;
static const double theta9 = 2.097847961257068e0;
static const double theta13 = 5.371920351148152e0;

/* Coefficients b_j of the numerator p_m(x) = sum b_j x^j (the denominator
 * is p_m(-x)), integers with b_m = 1 as in Higham (2005). */
static const double b3[] = { 120.0, 60.0, 12.0, 1.0 };
static const double b5[] = { 30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0 };
static const double b7[] = { 17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0,
                             56.0, 1.0 };
static const double b9[] = { 17643225600.0, 8821612800.0, 2075673600.0, 302702400.0,
                             30270240.0, 2162160.0, 110880.0, 3960.0, 90.0, 1.0 };
static const double b13[] = { 64764752532480000.0, 32382376266240000.0,
                              7771770303897600.0, 1187353796428800.0, 129060195264000.0,
                              10559470521600.0, 670442572800.0, 33522128640.0,
                              1323241920.0, 40840800.0, 960960.0, 16380.0, 182.0, 1.0 };

qcar_expm_workspace *qcar_expm_workspace_alloc(int n)
{
	if (n < 1 || (size_t)n > SIZE_MAX / sizeof(double) / 8 / (size_t)n)
		return NULL;
	qcar_expm_workspace *ws = malloc(sizeof *ws);
	if (!ws)
		return NULL;
	ws->n = n;
	ws->scratch = malloc(TIME_EXPM_SCRATCH((size_t)n) * sizeof(double));
	ws->ipiv = malloc((size_t)n * sizeof(int));
	if (!ws->scratch || !ws->ipiv) {
		qcar_expm_workspace_free(ws);
		return NULL;
	}
	return ws;
}

void qcar_expm_workspace_free(qcar_expm_workspace *ws)
{
	if (!ws)
		return;
	free(ws->scratch);
	free(ws->ipiv);
	free(ws);
}

/* c = a b, all n x n row-major; c must not overlap a or b. */
static void matmul(size_t n, const double *a, const double *b, double *c)
{
	memset(c, 0, n * n * sizeof *c);
	for (size_t i = 0; i < n; i++)
		for (size_t k = 0; k < n; k++) {
			const double aik = a[i * n + k];
			for (size_t j = 0; j < n; j++)
				c[i * n + j] += aik * b[k * n + j];
		}
}

/* out = sum_i coef[i] * m[i] + c0 I over nm matrices. */
static void lincomb(size_t n, int nm, const double *const *m, const double *coef, double c0,
                    double *out)
{
	for (size_t e = 0; e < n * n; e++) {
		double s = 0.0;
		for (int i = 0; i < nm; i++)
			s += coef[i] * m[i][e];
		out[e] = s;
	}
	for (size_t i = 0; i < n; i++)
		out[i * n + i] += c0;
}

static double norm1(size_t n, const double *a)
{
	double best = 0.0;
	for (size_t j = 0; j < n; j++) {
		double s = 0.0;
		for (size_t i = 0; i < n; i++)
			s += fabs(a[i * n + j]);
		if (!(s <= best))
			best = s;    /* also propagates NaN */
	}
	return best;
}

qcar_status time_expm_core(int n_int, const double *a, double *out, qcar_expm_info *info,
                           double *scratch, int *ipiv)
{
	if (n_int < 1 || !a || !out || !scratch || !ipiv)
		return QCAR_EINVAL;
	const size_t n = (size_t)n_int, nn = n * n;
	double *as = scratch, *a2 = as + nn, *a4 = a2 + nn, *a6 = a4 + nn, *a8 = a6 + nn;
	double *t = a8 + nn, *u = t + nn, *v = u + nn;

	const double nrm = norm1(n, a);
	if (!isfinite(nrm))
		return QCAR_ENONFINITE;
	int m, s = 0;
	if (nrm <= theta3)
		m = 3;
	else if (nrm <= theta5)
		m = 5;
	else if (nrm <= theta7)
		m = 7;
	else if (nrm <= theta9)
		m = 9;
	else {
		m = 13;
		while (ldexp(nrm, -s) > theta13)
			s++;
	}
	/* Scaling by a power of two is exact. */
	for (size_t e = 0; e < nn; e++)
		as[e] = ldexp(a[e], -s);
	matmul(n, as, as, a2);

	if (m == 13) {
		matmul(n, a2, a2, a4);
		matmul(n, a4, a2, a6);
		const double *mu[] = { a6, a4, a2 };
		const double cu[] = { b13[13], b13[11], b13[9] };
		lincomb(n, 3, mu, cu, 0.0, t);
		matmul(n, a6, t, a8);       /* a8 is free for m = 13: a temporary */
		const double cu2[] = { b13[7], b13[5], b13[3] };
		lincomb(n, 3, mu, cu2, b13[1], t);
		for (size_t e = 0; e < nn; e++)
			t[e] += a8[e];
		matmul(n, as, t, u);
		const double cv[] = { b13[12], b13[10], b13[8] };
		lincomb(n, 3, mu, cv, 0.0, t);
		matmul(n, a6, t, v);
		const double cv2[] = { b13[6], b13[4], b13[2] };
		lincomb(n, 3, mu, cv2, b13[0], t);
		for (size_t e = 0; e < nn; e++)
			v[e] += t[e];
	} else {
		const double *b = m == 3 ? b3 : m == 5 ? b5 : m == 7 ? b7 : b9;
		const double *pw[4] = { a2, a4, a6, a8 };
		int npow = (m - 1) / 2;          /* powers A^2 ... A^(m-1) */
		if (npow >= 2)
			matmul(n, a2, a2, a4);
		if (npow >= 3)
			matmul(n, a4, a2, a6);
		if (npow >= 4)
			matmul(n, a6, a2, a8);
		double cu[4], cv[4];
		for (int j = 0; j < npow; j++) {
			cu[j] = b[2 * j + 3];
			cv[j] = b[2 * j + 2];
		}
		lincomb(n, npow, pw, cu, b[1], t);
		matmul(n, as, t, u);
		lincomb(n, npow, pw, cv, b[0], v);
	}

	/* R = (V - U)^-1 (V + U).  U and V are polynomials in A, so they
	 * commute and R = (V + U)(V - U)^-1 too: the row-major arrays, read
	 * column-major by LAPACK, are the transposes, and solving
	 * (V - U)^T X = (V + U)^T gives X = R^T, which read row-major is R. */
	for (size_t e = 0; e < nn; e++) {
		t[e] = v[e] - u[e];
		out[e] = v[e] + u[e];
	}
	qcar_status st = core_lapack_dgesv(n_int, n_int, t, ipiv, out);
	if (st != QCAR_OK)
		return st;
	for (int k = 0; k < s; k++) {
		matmul(n, out, out, t);
		memcpy(out, t, nn * sizeof *out);
	}
	for (size_t e = 0; e < nn; e++)
		if (!isfinite(out[e]))
			return QCAR_ENONFINITE;
	if (info) {
		info->degree = m;
		info->squarings = s;
		info->norm1 = nrm;
	}
	return QCAR_OK;
}

qcar_status qcar_expm_compute(int n, const double *a, double *out, qcar_expm_info *info,
                              qcar_expm_workspace *ws)
{
	if (!ws || n < 1 || n > ws->n)
		return QCAR_EINVAL;
	return time_expm_core(n, a, out, info, ws->scratch, ws->ipiv);
}
