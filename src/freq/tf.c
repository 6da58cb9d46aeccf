/* tf.c - the hand-derived transfer functions of equation (1), as
 * polynomial coefficients, and the argument checks shared by the
 * frequency-response entry points. */
#include "freq/freq_private.h"

#include <limits.h>
#include <math.h>
#include <string.h>

/* The vehicle with every parameter times one power of two, chosen so that
 * the largest and smallest parameter straddle 1.  Every numerator and the
 * denominator of H are homogeneous of degree two in the parameters, so H
 * is unchanged, exactly (a power of two), while its coefficients (products
 * of two parameters) and the peak search's squares of them neither
 * overflow nor underflow for a vehicle scaled by 1e80 or 1e-160. */
static qcar_vehicle balanced(const qcar_vehicle *v)
{
	qcar_vehicle b = *v;
	double *p[] = { &b.wheel_mass_kg, &b.body_mass_kg, &b.spring_n_m, &b.damping_ns_m,
	                &b.tire_n_m };
	int emax = INT_MIN, emin = INT_MAX;
	for (size_t i = 0; i < sizeof p / sizeof p[0]; i++) {
		if (!(*p[i] > 0.0))
			continue;   /* C = 0 */
		int e;
		frexp(*p[i], &e);
		emax = e > emax ? e : emax;
		emin = e < emin ? e : emin;
	}
	const int shift = -(emax + emin) / 2;
	for (size_t i = 0; i < sizeof p / sizeof p[0]; i++)
		*p[i] = ldexp(*p[i], shift);
	return b;
}

/* Numerators over Delta(s) = m1 m2 s^4 + C (m1 + m2) s^3
 * + (m1 K + m2 K + m2 Kt) s^2 + C Kt s + K Kt; derivation in
 * doc/theory-freq.md.  travel and tire are written without the
 * subtraction z2 - z1 or z1 - q, which would cancel at low frequency. */
void freq_tf(const qcar_vehicle *vehicle, qcar_signal sig, double num[5], double den[5])
{
	const qcar_vehicle b = balanced(vehicle), *v = &b;
	const double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg;
	const double k = v->spring_n_m, c = v->damping_ns_m, kt = v->tire_n_m;
	den[0] = k * kt;
	den[1] = c * kt;
	den[2] = m1 * k + m2 * k + m2 * kt;
	den[3] = c * (m1 + m2);
	den[4] = m1 * m2;
	memset(num, 0, 5 * sizeof num[0]);
	switch (sig) {
	case QCAR_SIG_WHEEL:      /* Kt (m2 s^2 + C s + K) */
	case QCAR_SIG_WHEEL_VEL:  /* times s */
	case QCAR_SIG_WHEEL_ACC:  /* times s^2 */
	{
		int shift = sig == QCAR_SIG_WHEEL ? 0 : sig == QCAR_SIG_WHEEL_VEL ? 1 : 2;
		num[shift] = kt * k;
		num[shift + 1] = kt * c;
		num[shift + 2] = kt * m2;
		break;
	}
	case QCAR_SIG_BODY:       /* Kt (C s + K) */
	case QCAR_SIG_BODY_VEL:
	case QCAR_SIG_BODY_ACC:
	{
		int shift = sig == QCAR_SIG_BODY ? 0 : sig == QCAR_SIG_BODY_VEL ? 1 : 2;
		num[shift] = kt * k;
		num[shift + 1] = kt * c;
		break;
	}
	case QCAR_SIG_TRAVEL:     /* body - wheel = -Kt m2 s^2 */
		num[2] = -kt * m2;
		break;
	case QCAR_SIG_TIRE:       /* wheel - 1 = -s^2 (m1 m2 s^2 + C (m1+m2) s + K (m1+m2)) */
		num[2] = -k * (m1 + m2);
		num[3] = -c * (m1 + m2);
		num[4] = -m1 * m2;
		break;
	case QCAR_SIG_COUNT:
		break;
	}
}

qcar_status freq_check_args(const qcar_model *model, qcar_signal sig, const double *f_hz,
                            size_t n, const void *out)
{
	if (!model || (n > 0 && (!f_hz || !out)))
		return QCAR_EINVAL;
	if ((int)sig < 0 || sig >= QCAR_SIG_COUNT)
		return QCAR_EINVAL;
	qcar_status st = qcar_vehicle_validate(&model->vehicle);
	if (st != QCAR_OK)
		return st;
	for (size_t i = 0; i < n; i++)
		if (!isfinite(f_hz[i]))
			return QCAR_ERANGE;
	return QCAR_OK;
}
