/* sensitivity.c - d ln fn / d ln p and d zeta / d ln p, analytically from
 * the characteristic polynomial and numerically from the eigen-solver. */
#include "core/core_private.h"

#include <complex.h>
#include <math.h>

/* From dlambda / dln p to the two reported sensitivities. */
static void to_fn_zeta(double complex lambda, double complex dlambda, int p,
                       qcar_sensitivity *out)
{
	double mag2 = creal(lambda) * creal(lambda) + cimag(lambda) * cimag(lambda);
	double mag = sqrt(mag2);
	/* d|lambda| = Re(conj(lambda) dlambda) / |lambda| */
	double dmag = creal(conj(lambda) * dlambda) / mag;
	out->dln_fn[p] = dmag / mag;
	/* zeta = -Re(lambda) / |lambda| */
	out->dzeta[p] = -(creal(dlambda) * mag - creal(lambda) * dmag) / mag2;
}

qcar_status qcar_sensitivity_analytic(const qcar_vehicle *v, double re, double im,
                                      qcar_sensitivity *out)
{
	if (!v || !out)
		return QCAR_EINVAL;
	if (qcar_vehicle_validate(v) != QCAR_OK)
		return QCAR_EINVAL;
	const double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg, k = v->spring_n_m;
	const double c = v->damping_ns_m, kt = v->tire_n_m;
	const double complex s = CMPLX(re, im), s2 = s * s, s3 = s2 * s, s4 = s2 * s2;
	/* p = m1 m2 s^4 + C (m1 + m2) s^3 + (m1 K + m2 K + m2 Kt) s^2 + C Kt s + K Kt */
	double complex dp_ds = 4.0 * m1 * m2 * s3 + 3.0 * c * (m1 + m2) * s2 +
	                       2.0 * (m1 * k + m2 * k + m2 * kt) * s + c * kt;
	if (dp_ds == 0.0)
		return QCAR_ENONFINITE;
	/* p * dp/dp for each parameter: derivative with respect to ln p. */
	double complex dp_dlnp[QCAR_PARAM_COUNT] = {
		[QCAR_PARAM_M1] = m1 * (m2 * s4 + c * s3 + k * s2),
		[QCAR_PARAM_M2] = m2 * (m1 * s4 + c * s3 + (k + kt) * s2),
		[QCAR_PARAM_K] = k * ((m1 + m2) * s2 + kt),
		[QCAR_PARAM_C] = c * ((m1 + m2) * s3 + kt * s),
		[QCAR_PARAM_KT] = kt * (m2 * s2 + c * s + k),
	};
	qcar_sensitivity r;
	for (int p = 0; p < QCAR_PARAM_COUNT; p++)
		to_fn_zeta(s, -dp_dlnp[p] / dp_ds, p, &r);
	*out = r;
	return QCAR_OK;
}

static qcar_status pole_of_mode(const qcar_vehicle *v, int mode, qcar_modes_workspace *ws,
                                double complex *lambda)
{
	qcar_model model;
	qcar_modes modes;
	qcar_status st = qcar_model_init(&model, v);
	if (st == QCAR_OK)
		st = qcar_modes_compute(&model, &modes, ws);
	if (st != QCAR_OK)
		return st;
	for (int i = 0; i < QCAR_NSTATE; i++) {
		if (modes.pole[i].mode == mode && modes.pole[i].im >= 0.0) {
			*lambda = CMPLX(modes.pole[i].re, modes.pole[i].im);
			return QCAR_OK;
		}
	}
	return QCAR_EINVAL;
}

qcar_status qcar_sensitivity_numeric(const qcar_vehicle *v, int mode, double rel_step,
                                     qcar_modes_workspace *ws, qcar_sensitivity *out)
{
	if (!v || !ws || !out || !(rel_step > 0.0 && rel_step < 0.1) || mode < 1)
		return QCAR_EINVAL;
	double complex lambda;
	qcar_status st = pole_of_mode(v, mode, ws, &lambda);
	if (st != QCAR_OK)
		return st;
	if (cimag(lambda) == 0.0)
		return QCAR_EINVAL;   /* a real pole has no fn, zeta pair to follow */
	qcar_sensitivity r;
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		const qcar_param q = (qcar_param)p;
		qcar_vehicle up = *v, down = *v;
		double base = qcar_vehicle_get(v, q);
		qcar_vehicle_set(&up, q, base * (1.0 + rel_step));
		qcar_vehicle_set(&down, q, base * (1.0 - rel_step));
		/* The step actually taken, in ln p, after rounding of p (1 +- h). */
		double dlnp = base > 0.0 ? log(qcar_vehicle_get(&up, q) / qcar_vehicle_get(&down, q))
		                         : 0.0;
		double complex lu, ld;
		if (dlnp == 0.0) {
			r.dln_fn[p] = 0.0;
			r.dzeta[p] = 0.0;
			continue;
		}
		if ((st = pole_of_mode(&up, mode, ws, &lu)) != QCAR_OK ||
		    (st = pole_of_mode(&down, mode, ws, &ld)) != QCAR_OK)
			return st;
		/* Difference fn and zeta themselves, not lambda, so that no formula
		 * is shared with the analytic route. */
		r.dln_fn[p] = log(cabs(lu) / cabs(ld)) / dlnp;
		r.dzeta[p] = (-creal(lu) / cabs(lu) + creal(ld) / cabs(ld)) / dlnp;
	}
	*out = r;
	return QCAR_OK;
}
