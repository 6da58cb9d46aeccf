/* spectrum.c - planned, scaled one-sided spectra of sampled records, the
 * analytic pulse spectrum, masking, transmissibility, comparison, decay. */
#include "core/core_private.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct qcar_spectrum {
	size_t n_samples, n_fft, n_bins;
	double dt_s;
	qcar_window window;
	double *in;                 /* n_fft, zeros beyond n_samples */
	double complex *out;        /* n_bins */
	double *weight;             /* n_samples: g w[n], NULL for no window */
	core_fftw_plan *plan;
};

const char *qcar_window_name(qcar_window window)
{
	switch (window) {
	case QCAR_WINDOW_NONE: return "none";
	case QCAR_WINDOW_HANN: return "hann";
	case QCAR_WINDOW_COUNT: break;
	}
	return NULL;
}

qcar_status qcar_window_from_name(const char *name, qcar_window *window)
{
	if (!name || !window)
		return QCAR_EINVAL;
	for (int w = 0; w < QCAR_WINDOW_COUNT; w++) {
		if (strcmp(name, qcar_window_name((qcar_window)w)) == 0) {
			*window = (qcar_window)w;
			return QCAR_OK;
		}
	}
	return QCAR_EINVAL;
}

void qcar_spectrum_free(qcar_spectrum *sp)
{
	if (!sp)
		return;
	core_fftw_destroy(sp->plan);
	core_fftw_free(sp->in);
	core_fftw_free(sp->out);
	free(sp->weight);
	free(sp);
}

/* Symmetric Hann window scaled to unit mean (coherent gain 1).  A single
 * sample keeps weight 1. */
static void hann_weights(double *w, size_t n)
{
	if (n == 1) {
		w[0] = 1.0;
		return;
	}
	double sum = 0.0;
	for (size_t i = 0; i < n; i++) {
		w[i] = 0.5 * (1.0 - cos(CORE_TWO_PI * (double)i / (double)(n - 1)));
		sum += w[i];
	}
	double g = (double)n / sum;
	for (size_t i = 0; i < n; i++)
		w[i] *= g;
}

qcar_status qcar_spectrum_alloc(size_t n_samples, size_t n_fft, double dt_s,
                                qcar_window window, unsigned flags, qcar_spectrum **out)
{
	if (!out)
		return QCAR_EINVAL;
	*out = NULL;
	if (n_samples < 1 || n_fft < n_samples || !(isfinite(dt_s) && dt_s > 0.0) ||
	    (unsigned)window >= QCAR_WINDOW_COUNT || (flags & ~QCAR_SPECTRUM_MEASURE))
		return QCAR_EINVAL;
	if (n_fft > QCAR_SPECTRUM_MAX_LENGTH)
		return QCAR_ERANGE;

	qcar_spectrum *sp = calloc(1, sizeof *sp);
	if (!sp)
		return QCAR_ENOMEM;
	sp->n_samples = n_samples;
	sp->n_fft = n_fft;
	sp->n_bins = n_fft / 2 + 1;
	sp->dt_s = dt_s;
	sp->window = window;
	sp->in = core_fftw_alloc_real(n_fft);
	sp->out = core_fftw_alloc_complex(sp->n_bins);
	if (window != QCAR_WINDOW_NONE)
		sp->weight = malloc(n_samples * sizeof *sp->weight);
	if (!sp->in || !sp->out || (window != QCAR_WINDOW_NONE && !sp->weight)) {
		qcar_spectrum_free(sp);
		return QCAR_ENOMEM;
	}
	qcar_status st = core_fftw_r2c_plan(n_fft, sp->in, sp->out,
	                                    (flags & QCAR_SPECTRUM_MEASURE) != 0, &sp->plan);
	if (st != QCAR_OK) {
		qcar_spectrum_free(sp);
		return st;
	}
	/* After planning: FFTW_MEASURE scribbles on the arrays. */
	memset(sp->in, 0, n_fft * sizeof *sp->in);
	if (window == QCAR_WINDOW_HANN)
		hann_weights(sp->weight, n_samples);
	*out = sp;
	return QCAR_OK;
}

size_t qcar_spectrum_bins(const qcar_spectrum *sp)
{
	return sp ? sp->n_bins : 0;
}

double qcar_spectrum_df_hz(const qcar_spectrum *sp)
{
	return sp ? 1.0 / ((double)sp->n_fft * sp->dt_s) : 0.0;
}

qcar_status qcar_spectrum_frequencies(const qcar_spectrum *sp, double *f_hz)
{
	if (!sp || !f_hz)
		return QCAR_EINVAL;
	/* k / (N dt) rather than k * df: one rounding per bin. */
	double span = (double)sp->n_fft * sp->dt_s;
	for (size_t k = 0; k < sp->n_bins; k++)
		f_hz[k] = (double)k / span;
	return QCAR_OK;
}

qcar_status qcar_spectrum_execute(qcar_spectrum *sp, const double *x, double complex *X)
{
	if (!sp || !x || !X)
		return QCAR_EINVAL;
	const size_t n = sp->n_samples, nb = sp->n_bins;
	const double dt = sp->dt_s;
	if (!sp->weight && n == sp->n_fft && core_fftw_same_alignment(x, sp->in) &&
	    core_fftw_same_alignment(X, sp->out)) {
		/* r2c preserves its input, so the caller's array is used as is. */
		core_fftw_r2c_execute(sp->plan, (double *)x, X);
	} else {
		if (sp->weight) {
			for (size_t i = 0; i < n; i++)
				sp->in[i] = sp->weight[i] * x[i];
		} else {
			memcpy(sp->in, x, n * sizeof *x);
		}
		if (core_fftw_same_alignment(X, sp->out)) {
			core_fftw_r2c_execute(sp->plan, sp->in, X);
		} else {
			core_fftw_r2c_execute(sp->plan, sp->in, sp->out);
			memcpy(X, sp->out, nb * sizeof *X);
		}
	}
	for (size_t k = 0; k < nb; k++)
		X[k] *= dt;
	return QCAR_OK;
}

qcar_status qcar_spectrum_pulse(double amplitude, double start_s, double width_s,
                                const double *f_hz, size_t n, double complex *q)
{
	if ((n > 0 && (!f_hz || !q)) || !isfinite(amplitude) || !isfinite(start_s) ||
	    !(isfinite(width_s) && width_s > 0.0))
		return QCAR_EINVAL;
	for (size_t i = 0; i < n; i++)
		if (!isfinite(f_hz[i]))
			return QCAR_EINVAL;
	const double centre = start_s + 0.5 * width_s;
	for (size_t i = 0; i < n; i++) {
		double x = CORE_PI * f_hz[i] * width_s;
		double sinc = x != 0.0 ? sin(x) / x : 1.0;
		double phase = -CORE_TWO_PI * f_hz[i] * centre;
		q[i] = amplitude * width_s * sinc * CMPLX(cos(phase), sin(phase));
	}
	return QCAR_OK;
}

qcar_status qcar_spectrum_mask(const double complex *q, size_t n, double fraction,
                               unsigned char *masked, size_t *n_masked)
{
	if (!q || !masked || n == 0 || !(fraction >= 0.0 && fraction <= 1.0))
		return QCAR_EINVAL;
	double peak = 0.0;
	for (size_t k = 0; k < n; k++)
		peak = fmax(peak, cabs(q[k]));
	double level = fraction * peak;
	size_t count = 0;
	for (size_t k = 0; k < n; k++) {
		masked[k] = cabs(q[k]) < level;
		count += masked[k];
	}
	if (n_masked)
		*n_masked = count;
	return QCAR_OK;
}

qcar_status qcar_spectrum_transmissibility(const double complex *y, const double complex *q,
                                           const unsigned char *masked, size_t n,
                                           double complex *h)
{
	if (!y || !q || !masked || !h || n == 0)
		return QCAR_EINVAL;
	for (size_t k = 0; k < n; k++) {
		if (masked[k]) {
			h[k] = 0.0;
			continue;
		}
		h[k] = y[k] / q[k];
		if (!isfinite(creal(h[k])) || !isfinite(cimag(h[k])))
			return QCAR_ENONFINITE;
	}
	return QCAR_OK;
}

qcar_status qcar_spectrum_compare(const double complex *x, const double complex *ref,
                                  const double *f_hz, const unsigned char *masked, size_t n,
                                  double f_max_hz, qcar_spectrum_error *err)
{
	if (!x || !ref || !f_hz || !err || isnan(f_max_hz))
		return QCAR_EINVAL;
	qcar_spectrum_error e = { 0.0, 0.0, 0, 0 };
	for (size_t k = 0; k < n; k++) {
		if (f_hz[k] > f_max_hz || (masked && masked[k]))
			continue;
		double r = cabs(ref[k]);
		if (r == 0.0)
			continue;
		double rel = fabs(cabs(x[k]) - r) / r;
		if (e.n_compared == 0 || rel > e.max_rel) {
			e.max_rel = rel;
			e.f_at_max_hz = f_hz[k];
			e.bin_at_max = k;
		}
		e.n_compared++;
	}
	*err = e;
	return QCAR_OK;
}

qcar_status qcar_spectrum_decay(const double *y, size_t n, double dt_s, double end_fraction,
                                double tau_s, qcar_decay *out)
{
	if (!y || !out || n == 0 || !(isfinite(dt_s) && dt_s > 0.0) ||
	    !(end_fraction > 0.0 && end_fraction <= 1.0) || !(isfinite(tau_s) && tau_s >= 0.0))
		return QCAR_EINVAL;
	size_t n_end = (size_t)ceil(end_fraction * (double)n);
	if (n_end < 1)
		n_end = 1;
	if (n_end > n)
		n_end = n;
	qcar_decay d = { 0.0, 0.0, 0.0, 0.0, 0.0 };
	double area = 0.0;
	for (size_t i = 0; i < n; i++) {
		double a = fabs(y[i]);
		d.peak = fmax(d.peak, a);
		if (i >= n - n_end)
			d.end_peak = fmax(d.end_peak, a);
		area += a;
	}
	area *= dt_s;
	d.tail_estimate = d.end_peak * tau_s;
	if (d.peak > 0.0) {
		d.end_ratio = d.end_peak / d.peak;
		d.truncation = d.tail_estimate / area;
	}
	*out = d;
	return QCAR_OK;
}
