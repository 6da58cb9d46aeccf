/* ride_freq.c - the frequency response of any ride model, by the closed
 * form of M, C, K and by the modal form of A. */
#include "core/core_private.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { MAXD = QCAR_RIDE_MAX_DOF, MAXC = QCAR_RIDE_MAX_CONTACT, MAXS = QCAR_RIDE_MAX_STATE };

qcar_status qcar_ride_freq_closed(const qcar_ride *m, double f_hz, double complex *h)
{
	if (!m || !h || !m->assembled || !isfinite(f_hz))
		return QCAR_EINVAL;
	const int n = m->ndof, nc = m->ncontact;
	if (nc < 1)
		return QCAR_EINVAL;
	const double w = CORE_TWO_PI * f_hz;
	double complex d[MAXD * MAXD], x[MAXD * MAXC];
	for (int i = 0; i < n; i++) {
		for (int j = 0; j < n; j++)
			d[i + j * n] = CMPLX(m->k[i * n + j] - w * w * m->m[i * n + j], w * m->c[i * n + j]);
		for (int c = 0; c < nc; c++)
			x[i + c * n] = CMPLX(m->kr[i * nc + c], w * m->cr[i * nc + c]);
	}
	qcar_status st = core_csolve(n, nc, d, x, NULL);
	if (st != QCAR_OK)
		return st;
	for (int o = 0; o < m->noutput; o++) {
		const qcar_ride_output *out = &m->output[o];
		double complex row[MAXD];
		for (int i = 0; i < n; i++)
			row[i] = CMPLX(out->cq[i] - w * w * out->ca[i], w * out->cv[i]);
		for (int c = 0; c < nc; c++) {
			double complex y = CMPLX(out->dr[c], w * out->dv[c]);
			for (int i = 0; i < n; i++)
				y += core_cmul(row[i], x[i + c * n]);
			h[o * nc + c] = y;
		}
	}
	return QCAR_OK;
}

/* The modal form, with each conjugate pair (lambda, conj lambda) of
 * residues (P, conj P) summed as one real-coefficient term:
 *     P / (jw - l) + conj P / (jw - conj l) = (alpha + j w beta) / D,
 *     alpha = -2 Re(P conj l), beta = 2 Re(P),
 *     D = |l|^2 - w^2 - 2 j w Re(l),
 * which halves the work and keeps it in real arithmetic. */
struct qcar_ride_freq {
	const qcar_ride *model;
	int ns, nc, no;
	double complex lambda[MAXS];
	double complex *cv;   /* no x ns: sc V */
	double complex *wb;   /* ns x nc: V^-1 B */
	double cond;          /* ||V||_1 ||V^-1||_1 */
	int npair, nreal;
	double pair_re[MAXS], pair_abs2[MAXS];   /* Re l, |l|^2 of each pair */
	double real_pole[MAXS];
	double *alpha, *beta; /* [(o nc + c) npair + p] */
	double *res;          /* [(o nc + c) nreal + r]: the real poles' residues */
};

static qcar_status pair_terms(qcar_ride_freq *fr)
{
	const int ns = fr->ns, nc = fr->nc, no = fr->no;
	for (int j = 0; j < ns; j++) {
		if (cimag(fr->lambda[j]) > 0.0) {
			fr->pair_re[fr->npair] = creal(fr->lambda[j]);
			fr->pair_abs2[fr->npair++] = creal(fr->lambda[j]) * creal(fr->lambda[j]) +
			                             cimag(fr->lambda[j]) * cimag(fr->lambda[j]);
		} else if (cimag(fr->lambda[j]) == 0.0) {
			fr->real_pole[fr->nreal++] = creal(fr->lambda[j]);
		}
	}
	const size_t terms = (size_t)(no * nc) * (size_t)(2 * fr->npair + fr->nreal) + 1;
	fr->alpha = malloc(terms * sizeof *fr->alpha);
	if (!fr->alpha)
		return QCAR_ENOMEM;
	fr->beta = fr->alpha + (size_t)(no * nc * fr->npair);
	fr->res = fr->beta + (size_t)(no * nc * fr->npair);
	for (int o = 0; o < no; o++)
		for (int c = 0; c < nc; c++) {
			int p = 0, r = 0;
			const int oc = o * nc + c;
			for (int j = 0; j < ns; j++) {
				double complex res = core_cmul(fr->cv[o * ns + j], fr->wb[j + c * ns]);
				if (cimag(fr->lambda[j]) > 0.0) {
					fr->alpha[oc * fr->npair + p] = -2.0 * creal(core_cmul(res, conj(fr->lambda[j])));
					fr->beta[oc * fr->npair + p] = 2.0 * creal(res);
					p++;
				} else if (cimag(fr->lambda[j]) == 0.0) {
					fr->res[oc * fr->nreal + r++] = creal(res);
				}
			}
		}
	return QCAR_OK;
}

void qcar_ride_freq_free(qcar_ride_freq *fr)
{
	if (!fr)
		return;
	free(fr->cv);
	free(fr->wb);
	free(fr->alpha);
	free(fr);
}

qcar_status qcar_ride_freq_alloc(const qcar_ride *m, qcar_ride_freq **out)
{
	if (!m || !out || !m->assembled || m->ncontact < 1)
		return QCAR_EINVAL;
	const int ns = m->nstate, nc = m->ncontact, no = m->noutput;
	qcar_ride_freq *fr = calloc(1, sizeof *fr);
	double *at = malloc(sizeof(double) * (size_t)(2 * ns * ns));
	double complex *v = malloc(sizeof(double complex) * (size_t)(ns * ns));
	int lwork = 0;
	qcar_status st = core_lapack_dgeev_lwork(ns, &lwork);
	double *work = st == QCAR_OK ? malloc(sizeof(double) * (size_t)(lwork + 2 * ns)) : NULL;
	if (fr) {
		fr->cv = malloc(sizeof(double complex) * (size_t)(no > 0 ? no * ns : 1));
		fr->wb = malloc(sizeof(double complex) * (size_t)(ns * nc));
	}
	if (st == QCAR_OK && (!fr || !at || !v || !work || !fr->cv || !fr->wb))
		st = QCAR_ENOMEM;
	if (st == QCAR_OK) {
		fr->model = m;
		fr->ns = ns, fr->nc = nc, fr->no = no;
		double *vr = at + ns * ns, *wr = work + lwork, *wi = wr + ns;
		for (int i = 0; i < ns; i++)
			for (int j = 0; j < ns; j++)
				at[i + j * ns] = m->a[i * ns + j];
		st = core_lapack_dgeev(ns, at, wr, wi, vr, work, lwork);
		if (st == QCAR_OK) {
			for (int j = 0; j < ns; j++) {
				fr->lambda[j] = CMPLX(wr[j], wi[j]);
				for (int i = 0; i < ns; i++) {
					if (wi[j] == 0.0)
						v[i + j * ns] = vr[i + j * ns];
					else if (wi[j] > 0.0)
						v[i + j * ns] = CMPLX(vr[i + j * ns], vr[i + (j + 1) * ns]);
					else
						v[i + j * ns] = CMPLX(vr[i + (j - 1) * ns], -vr[i + j * ns]);
				}
			}
			for (int o = 0; o < no; o++)
				for (int j = 0; j < ns; j++) {
					double complex s = 0.0;
					for (int i = 0; i < ns; i++)
						s += m->output[o].sc[i] * v[i + j * ns];
					fr->cv[o * ns + j] = s;
				}
			for (int i = 0; i < ns; i++)
				for (int c = 0; c < nc; c++)
					fr->wb[i + c * ns] = m->b[i * nc + c];
			double norm = 0.0;   /* ||V||_1 */
			for (int j = 0; j < ns; j++) {
				double col = 0.0;
				for (int i = 0; i < ns; i++)
					col += cabs(v[i + j * ns]);
				norm = fmax(norm, col);
			}
			/* V^-1 too, from the same factors, for the condition of V */
			double complex *inv = calloc((size_t)(ns * (ns + nc)), sizeof *inv);
			if (!inv)
				st = QCAR_ENOMEM;
			if (st == QCAR_OK) {
				for (int j = 0; j < ns; j++)
					inv[j + j * ns] = 1.0;
				for (int c = 0; c < nc; c++)
					for (int i = 0; i < ns; i++)
						inv[ns * ns + i + c * ns] = fr->wb[i + c * ns];
				st = core_csolve(ns, ns + nc, v, inv, NULL);
			}
			if (st == QCAR_OK) {
				double ninv = 0.0;
				for (int j = 0; j < ns; j++) {
					double col = 0.0;
					for (int i = 0; i < ns; i++)
						col += cabs(inv[i + j * ns]);
					ninv = fmax(ninv, col);
				}
				fr->cond = norm * ninv;
				/* A defective A (a double pole with one eigenvector: a
				 * critically damped mode) has no modal form; nearly so,
				 * the form loses cond eps of every response. */
				if (!(fr->cond <= QCAR_RIDE_FREQ_COND_MAX))
					st = QCAR_ELAPACK;
				memcpy(fr->wb, inv + ns * ns, sizeof(double complex) * (size_t)(ns * nc));
			}
			free(inv);
		}
	}
	if (st == QCAR_OK)
		st = pair_terms(fr);
	free(at);
	free(v);
	free(work);
	if (st != QCAR_OK) {
		qcar_ride_freq_free(fr);
		return st;
	}
	*out = fr;
	return QCAR_OK;
}

qcar_status qcar_ride_freq_eval(const qcar_ride_freq *fr, double f_hz, double complex *h)
{
	if (!fr || !h || !isfinite(f_hz))
		return QCAR_EINVAL;
	const qcar_ride *m = fr->model;
	const int nc = fr->nc, np = fr->npair, nr = fr->nreal;
	const double w = CORE_TWO_PI * f_hz;
	/* 1/D of each pair as (u, v), and w u, w v; 1/(jw - l) of each real pole. */
	double u[MAXS], v[MAXS], wu[MAXS], wv[MAXS], ru[MAXS], rv[MAXS];
	for (int p = 0; p < np; p++) {
		double complex inv = core_cinv(CMPLX(fr->pair_abs2[p] - w * w, -2.0 * w * fr->pair_re[p]));
		u[p] = creal(inv), v[p] = cimag(inv);
		wu[p] = w * u[p], wv[p] = w * v[p];
	}
	for (int r = 0; r < nr; r++) {
		double complex inv = core_cinv(CMPLX(-fr->real_pole[r], w));
		ru[r] = creal(inv), rv[r] = cimag(inv);
	}
	for (int o = 0; o < fr->no; o++) {
		const qcar_ride_output *out = &m->output[o];
		for (int c = 0; c < nc; c++) {
			const int oc = o * nc + c;
			const double *al = fr->alpha + oc * np, *be = fr->beta + oc * np;
			const double *rs = fr->res + oc * nr;
			double re = out->sd[c], im = w * out->se[c];
			for (int p = 0; p < np; p++) {
				re += al[p] * u[p] - be[p] * wv[p];
				im += al[p] * v[p] + be[p] * wu[p];
			}
			for (int r = 0; r < nr; r++) {
				re += rs[r] * ru[r];
				im += rs[r] * rv[r];
			}
			h[oc] = CMPLX(re, im);
		}
	}
	return QCAR_OK;
}

void qcar_ride_freq_modal(const qcar_ride_freq *fr, const double complex **lambda,
                          const double complex **cv, const double complex **wb)
{
	*lambda = fr->lambda;
	*cv = fr->cv;
	*wb = fr->wb;
}

void qcar_ride_freq_combine(const qcar_ride *m, double f_hz, const double *tau, int only,
                            const double complex *h, double complex *out)
{
	const int nc = m->ncontact;
	const double w = CORE_TWO_PI * f_hz;
	/* e^{-j w tau_c} once per contact, not per output. */
	double complex delay[MAXC];
	for (int c = 0; c < nc; c++) {
		double ph = -w * tau[c];
		delay[c] = only >= 0 && c != only ? 0.0 : CMPLX(cos(ph), sin(ph));
	}
	for (int o = 0; o < m->noutput; o++) {
		double complex y = 0.0;
		for (int c = 0; c < nc; c++)
			if (only < 0 || c == only)
				y += core_cmul(h[o * nc + c], delay[c]);
		out[o] = y;
	}
}

void qcar_phase_unwrap_deg(const double complex *h, size_t n, size_t stride, double *phase_deg)
{
	double prev = 0.0;
	for (size_t i = 0; i < n; i++) {
		double p = carg(h[i * stride]) * (180.0 / CORE_PI);
		if (i > 0)
			p += 360.0 * round((prev - p) / 360.0);
		phase_deg[i] = p;
		prev = p;
	}
}
