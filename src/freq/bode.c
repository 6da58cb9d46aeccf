/* bode.c - Bode data of one signal: |H|, 20 log10 |H| and the unwrapped
 * phase, from the closed form. */
#include "freq/freq_private.h"

#include <math.h>

qcar_status qcar_freq_bode(const qcar_model *model, const qcar_modes *modes, qcar_signal sig,
                           const double *f_hz, size_t n, double *mag, double *db,
                           double *phase_deg)
{
	if (!model || (n > 0 && !f_hz) || (phase_deg && !modes))
		return QCAR_EINVAL;
	qcar_status st = freq_check_args(model, sig, f_hz, n, f_hz);
	if (st != QCAR_OK)
		return st;
	freq_trend trend;
	if (phase_deg)
		freq_trend_init(&trend, &model->vehicle, modes, sig);
	enum { CHUNK = 256 };
	double complex h[CHUNK];
	for (size_t at = 0; at < n; at += CHUNK) {
		size_t m = n - at < CHUNK ? n - at : CHUNK;
		st = qcar_freq_closed(model, sig, f_hz + at, m, h);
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
				phase_deg[at + i] = freq_phase_deg(&trend, h[i],
				                                   CORE_TWO_PI * f_hz[at + i]);
		}
	}
	return QCAR_OK;
}
