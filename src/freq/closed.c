/* freq_closed.c - the hand-derived transfer functions of equation (1),
 * their evaluation on the imaginary axis, the log grid and Bode data. */
#include "freq/freq_private.h"

#include <math.h>
#include <string.h>

/* Numerators over Delta(s) = m1 m2 s^4 + C (m1 + m2) s^3
 * + (m1 K + m2 K + m2 Kt) s^2 + C Kt s + K Kt; derivation in
 * doc/theory-freq.md.  travel and tire are written without the
 * subtraction z2 - z1 or z1 - q, which would cancel at low frequency. */
void freq_tf(const qcar_vehicle *v, qcar_signal sig, double num[5], double den[5])
{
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

qcar_status qcar_freq_grid_log(double fmin_hz, double fmax_hz, size_t n, double *f_hz)
{
	if (!f_hz)
		return QCAR_EINVAL;
	if (!(isfinite(fmin_hz) && isfinite(fmax_hz) && fmin_hz > 0.0 && fmin_hz < fmax_hz) ||
	    n < 2)
		return QCAR_ERANGE;
	const double lo = log(fmin_hz), span = log(fmax_hz) - lo;
	const double step = span / (double)(n - 1);
	f_hz[0] = fmin_hz;
	for (size_t i = 1; i + 1 < n; i++)
		f_hz[i] = exp(lo + step * (double)i);
	f_hz[n - 1] = fmax_hz;
	return QCAR_OK;
}

qcar_status freq_check_args(const qcar_vehicle *vehicle, qcar_signal sig,
                                  const double *f_hz, size_t n, const void *out)
{
	if (!vehicle || (n > 0 && (!f_hz || !out)))
		return QCAR_EINVAL;
	if ((int)sig < 0 || sig >= QCAR_SIG_COUNT)
		return QCAR_EINVAL;
	qcar_status st = qcar_vehicle_validate(vehicle);
	if (st != QCAR_OK)
		return st;
	for (size_t i = 0; i < n; i++)
		if (!isfinite(f_hz[i]))
			return QCAR_ERANGE;
	return QCAR_OK;
}

qcar_status qcar_freq_closed(const qcar_vehicle *vehicle, qcar_signal sig, const double *f_hz,
                             size_t n, double complex *h)
{
	qcar_status st = freq_check_args(vehicle, sig, f_hz, n, h);
	if (st != QCAR_OK)
		return st;
	double num[5], den[5];
	freq_tf(vehicle, sig, num, den);
	int bad = 0;
	for (size_t i = 0; i < n; i++) {
		const double w = CORE_TWO_PI * f_hz[i], u = w * w;
		const double dr = freq_even(den, u), di = w * freq_odd(den, u);
		const double nr = freq_even(num, u), ni = w * freq_odd(num, u);
		/* num / den = num conj(den) / |den|^2: one real division. */
		const double inv = 1.0 / (dr * dr + di * di);
		const double re = (nr * dr + ni * di) * inv, im = (ni * dr - nr * di) * inv;
		bad |= !(isfinite(re) && isfinite(im));
		h[i] = CMPLX(re, im);
	}
	return bad ? QCAR_ENONFINITE : QCAR_OK;
}

qcar_status qcar_freq_bode(const qcar_vehicle *vehicle, qcar_signal sig, const double *f_hz,
                           size_t n, double *mag, double *db, double *phase_deg)
{
	if (!vehicle || (n > 0 && !f_hz))
		return QCAR_EINVAL;
	qcar_status st = freq_check_args(vehicle, sig, f_hz, n, f_hz);
	if (st != QCAR_OK)
		return st;
	freq_trend trend;
	if (phase_deg && (st = freq_trend_init(&trend, vehicle, sig)) != QCAR_OK)
		return st;
	enum { CHUNK = 256 };
	double complex h[CHUNK];
	for (size_t at = 0; at < n; at += CHUNK) {
		size_t m = n - at < CHUNK ? n - at : CHUNK;
		st = qcar_freq_closed(vehicle, sig, f_hz + at, m, h);
		if (st != QCAR_OK)
			return st;
		for (size_t i = 0; i < m; i++) {
			double a = cabs(h[i]);
			if (mag)
				mag[at + i] = a;
			if (db) {
				if (!(a > 0.0))
					return QCAR_ENONFINITE;
				db[at + i] = 20.0 * log10(a);
			}
			if (phase_deg)
				phase_deg[at + i] = freq_snap_deg(
					h[i], freq_trend_deg(&trend, CORE_TWO_PI * f_hz[at + i]));
		}
	}
	return QCAR_OK;
}
