/* welch.c - Welch's averaged periodogram: Hann window, 50 % overlap,
 * one-sided, through the one FFTW gateway. */
#include "road/road_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

qcar_status qcar_road_welch(const double *x, size_t n, double dt_s, size_t segment,
                            double *psd, size_t *segments)
{
	if (!x || !psd || segment < 2 || segment % 2 || n < segment || !isfinite(dt_s) ||
	    !(dt_s > 0.0) || segment > (size_t)1 << 30)
		return QCAR_EINVAL;
	const size_t half = segment / 2, bins = half + 1;
	double *w = malloc(segment * sizeof *w);
	double *in = core_fftw_alloc_real(segment);
	double complex *out = core_fftw_alloc_complex(bins);
	core_fftw_plan *plan = NULL;
	qcar_status st = QCAR_ENOMEM;
	if (!w || !in || !out)
		goto done;
	if ((st = core_fftw_r2c_plan(segment, in, out, 0, &plan)) != QCAR_OK)
		goto done;
	double w2 = 0.0;
	for (size_t i = 0; i < segment; i++) {
		/* periodic Hann: the window of a segment that repeats */
		w[i] = 0.5 * (1.0 - cos(CORE_TWO_PI * (double)i / (double)segment));
		w2 += w[i] * w[i];
	}
	for (size_t k = 0; k < half; k++)
		psd[k] = 0.0;
	size_t count = 0;
	for (size_t start = 0; start + segment <= n; start += half, count++) {
		for (size_t i = 0; i < segment; i++)
			in[i] = w[i] * x[start + i];
		core_fftw_r2c_execute(plan, in, out);
		for (size_t k = 1; k <= half; k++)
			psd[k - 1] += creal(out[k]) * creal(out[k]) + cimag(out[k]) * cimag(out[k]);
	}
	/* |X_k|^2 dt / sum w^2 is the two-sided density; twice it one-sided,
	 * except at Nyquist, which has no mirror image. */
	const double scale = dt_s / (w2 * (double)count);
	for (size_t k = 1; k <= half; k++)
		psd[k - 1] *= (k == half ? 1.0 : 2.0) * scale;
	if (segments)
		*segments = count;
	st = QCAR_OK;
done:
	core_fftw_destroy(plan);
	core_fftw_free(out);
	core_fftw_free(in);
	free(w);
	return st;
}
