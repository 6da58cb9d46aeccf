/* closed.c - the closed-form transfer functions evaluated on the imaginary
 * axis, and the log-spaced frequency grid. */
#include "freq/freq_private.h"

#include <math.h>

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

qcar_status qcar_freq_closed(const qcar_model *model, qcar_signal sig, const double *f_hz,
                             size_t n, double complex *h)
{
	qcar_status st = freq_check_args(model, sig, f_hz, n, h);
	if (st != QCAR_OK)
		return st;
	double num[5], den[5];
	freq_tf(&model->vehicle, sig, num, den);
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
