/* identify.c - resonance peaks, half-power damping and modes from the
 * empirical transmissibilities (peak picking; see doc/theory-spectrum.md). */
#include "core/core_private.h"

#include <complex.h>
#include <math.h>
#include <string.h>

/* The magnitudes are either given (mag) or those of h. */
typedef struct magnitudes {
	const double *mag;
	const double complex *h;
	const unsigned char *masked;
	size_t n;
} magnitudes;

static double mag_at(const magnitudes *m, size_t k)
{
	return m->mag ? m->mag[k] : cabs(m->h[k]);
}

static int usable(const magnitudes *m, size_t k)
{
	return !(m->masked && m->masked[k]);
}

/* Nearest usable bin below (dir -1) or above (dir +1) k; 0 if none. */
static int step(const magnitudes *m, size_t k, int dir, size_t *out)
{
	while (dir < 0 ? k > 0 : k + 1 < m->n) {
		k = dir < 0 ? k - 1 : k + 1;
		if (usable(m, k)) {
			*out = k;
			return 1;
		}
	}
	return 0;
}

/* Frequency between bins i and j where the magnitude equals level, linear
 * in log magnitude (linear in magnitude when one of them is 0). */
static double crossing(double fi, double mi, double fj, double mj, double level)
{
	double t;
	if (mi > 0.0 && mj > 0.0)
		t = (log(level) - log(mi)) / (log(mj) - log(mi));
	else
		t = (level - mi) / (mj - mi);
	return fi + t * (fj - fi);
}

/* Half-power point on side dir of the peak at bin k; 0 when none. */
static int half_power(const magnitudes *m, const double *f_hz, size_t k, double peak,
                      int dir, double *f_out)
{
	const double level = peak / sqrt(2.0);
	size_t j = k, i;
	while (step(m, j, dir, &i)) {
		double mi = mag_at(m, i);
		if (!(mi <= peak))
			return 0;   /* higher ground (or NaN) before the half-power level */
		if (mi < level) {
			*f_out = crossing(f_hz[i], mi, f_hz[j], mag_at(m, j), level);
			return 1;
		}
		j = i;
	}
	return 0;
}

/* Inserts p into peaks[0 .. *count-1], sorted by mag descending, capped at cap. */
static void keep_largest(qcar_spectrum_peak *peaks, size_t cap, size_t *count, const qcar_spectrum_peak *p)
{
	size_t pos = *count;
	while (pos > 0 && peaks[pos - 1].mag < p->mag)
		pos--;
	if (pos >= cap)
		return;
	size_t last = *count < cap ? *count : cap - 1;
	memmove(peaks + pos + 1, peaks + pos, (last - pos) * sizeof *peaks);
	peaks[pos] = *p;
	if (*count < cap)
		(*count)++;
}

static void find_peaks(const magnitudes *m, const double *f_hz, qcar_spectrum_peak *peaks, size_t cap,
                       size_t *n_found)
{
	*n_found = 0;
	if (cap == 0)
		return;
	for (size_t k = 0; k < m->n; k++) {
		size_t lo, hi;
		if (!usable(m, k) || !step(m, k, -1, &lo) || !step(m, k, +1, &hi))
			continue;
		double b = mag_at(m, k), ml = mag_at(m, lo), mh = mag_at(m, hi);
		if (!(isfinite(b) && b > 0.0 && b > ml && b >= mh))
			continue;

		qcar_spectrum_peak p;
		memset(&p, 0, sizeof p);
		p.bin = k;
		p.f_hz = f_hz[k];
		p.mag = b;
		if (ml > 0.0 && mh > 0.0) {
			/* Parabola through the logs at the bin and its nearest usable
			 * neighbours (equally spaced unless a neighbour is masked). */
			double x0 = f_hz[lo] - f_hz[k], x2 = f_hz[hi] - f_hz[k];
			double y0 = log(ml) - log(b), y2 = log(mh) - log(b);
			/* y = a x^2 + c x through (x0, y0), (0, 0), (x2, y2). */
			double a = (y0 / x0 - y2 / x2) / (x0 - x2);
			double c = y0 / x0 - a * x0;
			if (a < 0.0) {
				double x = -c / (2.0 * a);
				x = fmax(0.5 * x0, fmin(0.5 * x2, x));
				p.f_hz = f_hz[k] + x;
				p.mag = b * exp(a * x * x + c * x);
			}
		}
		int has_lo = half_power(m, f_hz, k, p.mag, -1, &p.f_lo_hz);
		int has_hi = half_power(m, f_hz, k, p.mag, +1, &p.f_hi_hz);
		if (!has_lo)
			p.f_lo_hz = 0.0;
		if (!has_hi)
			p.f_hi_hz = 0.0;
		p.sides = has_lo + has_hi;
		if (p.sides == 0 || !(p.f_hz > 0.0))
			continue;
		if (p.sides == 2)
			p.zeta = (p.f_hi_hz - p.f_lo_hz) / (2.0 * p.f_hz);
		else
			p.zeta = fabs((has_hi ? p.f_hi_hz : p.f_lo_hz) - p.f_hz) / p.f_hz;
		keep_largest(peaks, cap, n_found, &p);
	}
}

qcar_status qcar_spectrum_identify_peaks(const double *f_hz, const double *mag,
                                const unsigned char *masked, size_t n, qcar_spectrum_peak *peaks,
                                size_t max_peaks, size_t *n_found)
{
	if (!f_hz || !mag || !n_found || (max_peaks > 0 && !peaks) || n < 3)
		return QCAR_EINVAL;
	magnitudes m = { mag, NULL, masked, n };
	find_peaks(&m, f_hz, peaks, max_peaks, n_found);
	return QCAR_OK;
}

/* How many peaks of each transmissibility are considered. */
enum { CANDIDATES = 8, MAX_MODES = QCAR_NSTATE / 2 };

qcar_status qcar_spectrum_identify_modes(const double *f_hz, const double complex *h_body,
                                const double complex *h_wheel, const unsigned char *masked,
                                size_t n, qcar_identified_mode modes[QCAR_NSTATE / 2],
                                size_t *n_modes)
{
	if (!f_hz || !h_body || !h_wheel || !modes || !n_modes || n < 3)
		return QCAR_EINVAL;
	const double complex *h[2] = { h_body, h_wheel };
	const qcar_signal source[2] = { QCAR_SIG_BODY, QCAR_SIG_WHEEL };
	qcar_identified_mode found[MAX_MODES];
	size_t n_found = 0;

	for (int s = 0; s < 2; s++) {
		magnitudes m = { NULL, h[s], masked, n };
		qcar_spectrum_peak cand[CANDIDATES];
		size_t n_cand;
		find_peaks(&m, f_hz, cand, CANDIDATES, &n_cand);
		for (size_t i = 0; i < n_cand; i++) {
			if (cand[i].sides != 2)
				continue;
			size_t k = cand[i].bin;
			double body = cabs(h_body[k]), wheel = cabs(h_wheel[k]);
			int body_moves_more = body >= wheel;
			if (body_moves_more != (source[s] == QCAR_SIG_BODY))
				continue;
			/* Insert by magnitude, largest first, at most MAX_MODES. */
			size_t pos = n_found;
			while (pos > 0 && found[pos - 1].peak.mag < cand[i].mag)
				pos--;
			if (pos >= MAX_MODES)
				continue;
			size_t last = n_found < MAX_MODES ? n_found : MAX_MODES - 1;
			memmove(found + pos + 1, found + pos, (last - pos) * sizeof *found);
			found[pos].peak = cand[i];
			found[pos].source = source[s];
			found[pos].body_wheel_ratio = wheel > 0.0 ? body / wheel : HUGE_VAL;
			found[pos].label = body_moves_more ? QCAR_MODE_BODY : QCAR_MODE_WHEEL_HOP;
			if (n_found < MAX_MODES)
				n_found++;
		}
	}
	/* Ascending frequency (at most MAX_MODES entries). */
	for (size_t i = 1; i < n_found; i++)
		for (size_t j = i; j > 0 && found[j].peak.f_hz < found[j - 1].peak.f_hz; j--) {
			qcar_identified_mode t = found[j];
			found[j] = found[j - 1];
			found[j - 1] = t;
		}
	for (size_t i = 0; i < n_found; i++)
		modes[i] = found[i];
	*n_modes = n_found;
	return QCAR_OK;
}
