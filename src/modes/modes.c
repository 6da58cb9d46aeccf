/* modes.c - eigen-analysis of A: poles, modes, labels and residuals. */
#include "core/core_private.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct qcar_modes_workspace {
	int lwork;
	double *work;
};

const char *qcar_mode_label_name(qcar_mode_label label)
{
	switch (label) {
	case QCAR_MODE_BODY:      return "body";
	case QCAR_MODE_WHEEL_HOP: return "wheel-hop";
	case QCAR_MODE_REAL:      return "real";
	}
	return NULL;
}

qcar_modes_workspace *qcar_modes_workspace_alloc(void)
{
	qcar_modes_workspace *ws = malloc(sizeof *ws);
	if (!ws)
		return NULL;
	if (core_lapack_dgeev_lwork(QCAR_NSTATE, &ws->lwork) != QCAR_OK || ws->lwork < 1) {
		free(ws);
		return NULL;
	}
	ws->work = malloc((size_t)ws->lwork * sizeof *ws->work);
	if (!ws->work) {
		free(ws);
		return NULL;
	}
	return ws;
}

void qcar_modes_workspace_free(qcar_modes_workspace *ws)
{
	if (!ws)
		return;
	free(ws->work);
	free(ws);
}

/* Body share of the kinetic energy of a mode with displacements (wheel, body). */
static double body_energy(const qcar_vehicle *v, double complex wheel, double complex body)
{
	double ew = v->wheel_mass_kg * creal(wheel * conj(wheel));
	double eb = v->body_mass_kg * creal(body * conj(body));
	return eb + ew > 0.0 ? eb / (eb + ew) : 0.0;
}

static double modulus(double complex z)
{
	/* Poles and vector entries are far from overflow; hypot's care is not
	 * needed here and costs more than the rest of the bookkeeping. */
	return sqrt(creal(z) * creal(z) + cimag(z) * cimag(z));
}

static void fill_pole(const qcar_model *model, double anorm, const double coef[5], double re,
                      double im, const double complex vec[QCAR_NSTATE], qcar_pole *p)
{
	double complex lambda = CMPLX(re, im);
	memset(p, 0, sizeof *p);
	p->re = re;
	p->im = im;
	p->wn_rad_s = modulus(lambda);
	p->fn_hz = p->wn_rad_s / CORE_TWO_PI;
	p->zeta = p->wn_rad_s > 0.0 && re != 0.0 ? -re / p->wn_rad_s : 0.0;   /* never -0 */
	p->fd_hz = fabs(im) / CORE_TWO_PI;
	p->tau_s = re != 0.0 ? -1.0 / re : INFINITY;

	/* Unit 2-norm, phase fixed so the largest component is real positive. */
	double norm2 = 0.0, big = -1.0;
	int ibig = 0;
	for (int i = 0; i < QCAR_NSTATE; i++) {
		double m = modulus(vec[i]);
		norm2 += m * m;
		if (m > big) {
			big = m;
			ibig = i;
		}
	}
	double complex scale = big > 0.0 ? conj(vec[ibig]) / (big * sqrt(norm2)) : 1.0;
	double complex v[QCAR_NSTATE];
	for (int i = 0; i < QCAR_NSTATE; i++) {
		v[i] = vec[i] * scale;
		p->vec_re[i] = creal(v[i]);
		p->vec_im[i] = cimag(v[i]);
	}

	double complex wheel = v[QCAR_X_WHEEL], body = v[QCAR_X_BODY];
	if (modulus(wheel) > 0.0) {
		double complex ratio = body / wheel;
		p->shape_mag = modulus(ratio);
		p->shape_phase_deg = carg(ratio) * (180.0 / CORE_PI);
	} else {
		p->shape_mag = INFINITY;
	}
	p->body_energy = body_energy(&model->vehicle, wheel, body);
	if (im == 0.0)
		p->label = QCAR_MODE_REAL;
	else
		p->label = p->body_energy >= 0.5 ? QCAR_MODE_BODY : QCAR_MODE_WHEEL_HOP;

	/* ||A v - lambda v|| / (||A||_F ||v|| eps), ||v|| = 1 */
	double r2 = 0.0;
	for (int i = 0; i < QCAR_NSTATE; i++) {
		double complex av = 0.0;
		for (int j = 0; j < QCAR_NSTATE; j++)
			av += model->a[i][j] * v[j];
		double complex r = av - lambda * v[i];
		r2 += creal(r) * creal(r) + cimag(r) * cimag(r);
	}
	p->eig_residual = sqrt(r2) / (anorm * DBL_EPSILON);

	/* Horner for p(lambda) and the same sum on magnitudes for the scale. */
	double complex pv = 0.0;
	double ps = 0.0, mag = p->wn_rad_s;
	for (int i = 0; i < 5; i++) {
		pv = pv * lambda + coef[i];
		ps = ps * mag + fabs(coef[i]);
	}
	p->poly_residual = modulus(pv) / (ps * DBL_EPSILON);
}

/* Everything a caller may print is finite, except what the header allows
 * to be infinite: tau_s when re = 0, shape_mag when the wheel is at rest. */
static int pole_finite(const qcar_pole *p)
{
	const double v[] = { p->re, p->im, p->wn_rad_s, p->fn_hz, p->zeta, p->fd_hz,
	                     p->shape_phase_deg, p->body_energy, p->eig_residual,
	                     p->poly_residual };
	for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
		if (!isfinite(v[i]))
			return 0;
	for (int i = 0; i < QCAR_NSTATE; i++)
		if (!isfinite(p->vec_re[i]) || !isfinite(p->vec_im[i]))
			return 0;
	if (!isfinite(p->tau_s) && !(p->re == 0.0 && isinf(p->tau_s)))
		return 0;
	if (!isfinite(p->shape_mag) && !(isinf(p->shape_mag) && p->shape_mag > 0.0))
		return 0;
	return 1;
}

static int pole_order(const void *pa, const void *pb)
{
	const qcar_pole *a = pa, *b = pb;
	if (a->wn_rad_s != b->wn_rad_s)
		return a->wn_rad_s < b->wn_rad_s ? -1 : 1;
	if (fabs(a->im) != fabs(b->im))
		return fabs(a->im) > fabs(b->im) ? -1 : 1;
	if (a->im != b->im)
		return a->im > b->im ? -1 : 1;
	return (a->re > b->re) - (a->re < b->re);
}

qcar_status qcar_modes_compute(const qcar_model *model, qcar_modes *modes,
                               qcar_modes_workspace *ws)
{
	if (!model || !modes || !ws)
		return QCAR_EINVAL;
	enum { N = QCAR_NSTATE };
	double a[N * N], wr[N], wi[N], vr[N * N], coef[5];
	for (int i = 0; i < N; i++)
		for (int j = 0; j < N; j++)
			a[i + j * N] = model->a[i][j];   /* column-major */
	qcar_status st = core_lapack_dgeev(N, a, wr, wi, vr, ws->work, ws->lwork);
	if (st != QCAR_OK)
		return st;
	/* C = 0: the system is conservative and its poles are exactly +-j w
	 * (w^2 the eigenvalues of K phi = w^2 M phi, both > 0).  dgeev's real
	 * parts are then rounding noise of order eps ||A||, of either sign, and
	 * would give a time constant of 1e16 s or a negative damping ratio. */
	if (model->vehicle.damping_ns_m == 0.0)
		for (int j = 0; j < N; j++)
			if (wi[j] != 0.0)
				wr[j] = 0.0;
	qcar_model_charpoly(model, coef);

	double anorm = 0.0;
	for (int i = 0; i < N; i++)
		for (int j = 0; j < N; j++)
			anorm += model->a[i][j] * model->a[i][j];
	anorm = sqrt(anorm);

	qcar_modes out;
	memset(&out, 0, sizeof out);
	for (int j = 0; j < N; j++) {
		double complex v[N];
		if (wi[j] == 0.0) {
			for (int i = 0; i < N; i++)
				v[i] = vr[i + j * N];
		} else if (wi[j] > 0.0 && j + 1 < N) {
			/* dgeev stores a pair as columns j (real) and j+1 (imaginary). */
			for (int i = 0; i < N; i++)
				v[i] = CMPLX(vr[i + j * N], vr[i + (j + 1) * N]);
		} else {
			/* The conjugate of the previous pole: everything conjugates. */
			qcar_pole *p = &out.pole[j];
			*p = out.pole[j - 1];
			p->im = -p->im;
			p->shape_phase_deg = -p->shape_phase_deg;
			for (int i = 0; i < N; i++)
				p->vec_im[i] = -p->vec_im[i];
			continue;
		}
		fill_pole(model, anorm, coef, wr[j], wi[j], v, &out.pole[j]);
	}
	/* Insertion sort: four entries, stable, no callbacks. */
	for (int j = 1; j < N; j++) {
		qcar_pole key = out.pole[j];
		int i = j - 1;
		for (; i >= 0 && pole_order(&out.pole[i], &key) > 0; i--)
			out.pole[i + 1] = out.pole[i];
		out.pole[i + 1] = key;
	}

	double complex prod = 1.0;
	double sum = 0.0, trace = 0.0;
	for (int j = 0; j < N; j++) {
		const qcar_pole *p = &out.pole[j];
		if (!pole_finite(p))
			return QCAR_ENONFINITE;
		int pair_second = j > 0 && p->im < 0.0 && out.pole[j - 1].im == -p->im &&
		                  out.pole[j - 1].re == p->re;
		out.pole[j].mode = pair_second ? out.pole[j - 1].mode : ++out.n_modes;
		if (p->eig_residual > out.max_eig_residual)
			out.max_eig_residual = p->eig_residual;
		if (p->poly_residual > out.max_poly_residual)
			out.max_poly_residual = p->poly_residual;
		prod *= CMPLX(p->re, p->im);
		sum += p->re;
		trace += model->a[j][j];
	}
	double det = coef[4] / coef[0];
	out.det_rel_error = cabs(prod - det) / det;
	out.trace_rel_error = trace != 0.0 ? fabs(sum - trace) / fabs(trace) : fabs(sum);
	if (!isfinite(out.det_rel_error) || !isfinite(out.trace_rel_error) ||
	    !isfinite(out.max_eig_residual) || !isfinite(out.max_poly_residual))
		return QCAR_ENONFINITE;
	*modes = out;
	return QCAR_OK;
}

const qcar_pole *qcar_modes_nearest(const qcar_modes *modes, double f_hz)
{
	const qcar_pole *best = NULL;
	double best_d = INFINITY;
	for (int i = 0; modes && i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &modes->pole[i];
		if (!(p->im > 0.0))
			continue;
		double d = fabs(log(f_hz / p->fn_hz));
		if (d < best_d) {
			best_d = d;
			best = p;
		}
	}
	return best;
}

qcar_status qcar_modes_undamped(const qcar_model *model, qcar_undamped *out)
{
	if (!model || !out)
		return QCAR_EINVAL;
	const qcar_vehicle *v = &model->vehicle;
	const double k = v->spring_n_m, kt = v->tire_n_m;
	/* Column-major 2 x 2, index 0 the wheel, 1 the body. */
	double ks[4] = { k + kt, -k, -k, k };
	double ms[4] = { v->wheel_mass_kg, 0.0, 0.0, v->body_mass_kg };
	double w2[2];
	qcar_status st = core_lapack_dsygv(2, ks, ms, w2);
	if (st != QCAR_OK)
		return st;
	qcar_undamped u;
	for (int i = 0; i < 2; i++) {
		double wheel = ks[0 + 2 * i], body = ks[1 + 2 * i];
		u.fn_hz[i] = sqrt(w2[i] > 0.0 ? w2[i] : 0.0) / CORE_TWO_PI;
		u.shape[i] = wheel != 0.0 ? body / wheel : INFINITY;
		u.label[i] = body_energy(v, wheel, body) >= 0.5 ? QCAR_MODE_BODY
		                                                : QCAR_MODE_WHEEL_HOP;
	}
	u.body_estimate_hz = sqrt(k * kt / (k + kt) / v->body_mass_kg) / CORE_TWO_PI;
	u.wheel_estimate_hz = sqrt((k + kt) / v->wheel_mass_kg) / CORE_TWO_PI;
	for (int i = 0; i < 2; i++)
		if (!isfinite(u.fn_hz[i]) || isnan(u.shape[i]))
			return QCAR_ENONFINITE;
	if (!isfinite(u.body_estimate_hz) || !isfinite(u.wheel_estimate_hz))
		return QCAR_ENONFINITE;
	*out = u;
	return QCAR_OK;
}
