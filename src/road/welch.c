/* welch.c - Welch's averaged periodogram: Hann window, 50 % overlap,
 * one-sided, through the one FFTW gateway; whole records and streamed
 * segments by the same arithmetic. */
#include "road/road_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

qcar_status road_welch_init(road_welch *w, size_t segment)
{
	memset(w, 0, sizeof *w);
	if (segment < 2 || segment % 2 || segment > (size_t)1 << 30)
		return QCAR_EINVAL;
	w->segment = segment;
	w->window = malloc(segment * sizeof *w->window);
	w->in = core_fftw_alloc_real(segment);
	w->out = core_fftw_alloc_complex(segment / 2 + 1);
	if (!w->window || !w->in || !w->out) {
		road_welch_free(w);
		return QCAR_ENOMEM;
	}
	qcar_status st = core_fftw_r2c_plan(segment, w->in, w->out, 0, &w->plan);
	if (st != QCAR_OK) {
		road_welch_free(w);
		return st;
	}
	w->w2 = 0.0;
	for (size_t i = 0; i < segment; i++) {
		/* periodic Hann: the window of a segment that repeats */
		w->window[i] = 0.5 * (1.0 - cos(CORE_TWO_PI * (double)i / (double)segment));
		w->w2 += w->window[i] * w->window[i];
	}
	return QCAR_OK;
}

/* out[i] = w[i] x[i], and s[k] += |X_(k+1)|^2 for x the bins 1 .. n
 * as pairs of doubles: four at a time, straight-line code that GCC's -O2
 * packs into vectors (its loop vectoriser there only takes trip counts
 * it knows), the same products and sums, element by element, as one at a
 * time.  restrict parameters: what lets the compiler pack them. */
static inline void window_times(size_t n, const double *restrict w, const double *restrict x,
                                double *restrict out)
{
	size_t i = 0;
	for (; i + 4 <= n; i += 4) {
		out[i] = w[i] * x[i];
		out[i + 1] = w[i + 1] * x[i + 1];
		out[i + 2] = w[i + 2] * x[i + 2];
		out[i + 3] = w[i + 3] * x[i + 3];
	}
	for (; i < n; i++)
		out[i] = w[i] * x[i];
}

static inline void add_power(size_t n, const double *restrict x, double *restrict s)
{
	size_t k = 0;
	for (; k + 4 <= n; k += 4) {
		const double *p = x + 2 * k;
		s[k] += p[0] * p[0] + p[1] * p[1];
		s[k + 1] += p[2] * p[2] + p[3] * p[3];
		s[k + 2] += p[4] * p[4] + p[5] * p[5];
		s[k + 3] += p[6] * p[6] + p[7] * p[7];
	}
	for (; k < n; k++)
		s[k] += x[2 * k] * x[2 * k] + x[2 * k + 1] * x[2 * k + 1];
}

#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void road_welch_add(road_welch *w, const double *first, const double *second, double *sum)
{
	const size_t half = w->segment / 2;
	window_times(half, w->window, first, w->in);
	window_times(half, w->window + half, second, w->in + half);
	core_fftw_r2c_execute(w->plan, w->in, w->out);
	add_power(half, (const double *)(w->out + 1), sum);
}

void road_welch_finish(const road_welch *w, double dt_s, size_t count, double *sum)
{
	/* |X_k|^2 dt / sum w^2 is the two-sided density; twice it one-sided,
	 * except at Nyquist, which has no mirror image. */
	const size_t half = w->segment / 2;
	const double scale = dt_s / (w->w2 * (double)count);
	for (size_t k = 1; k <= half; k++)
		sum[k - 1] *= (k == half ? 1.0 : 2.0) * scale;
}

void road_welch_free(road_welch *w)
{
	core_fftw_destroy(w->plan);
	core_fftw_free(w->out);
	core_fftw_free(w->in);
	free(w->window);
	memset(w, 0, sizeof *w);
}

qcar_status qcar_road_welch(const double *x, size_t n, double dt_s, size_t segment,
                            double *psd, size_t *segments)
{
	if (!x || !psd || segment < 2 || segment % 2 || n < segment || !isfinite(dt_s) ||
	    !(dt_s > 0.0) || segment > (size_t)1 << 30)
		return QCAR_EINVAL;
	road_welch w;
	qcar_status st = road_welch_init(&w, segment);
	if (st != QCAR_OK)
		return st;
	const size_t half = segment / 2;
	for (size_t k = 0; k < half; k++)
		psd[k] = 0.0;
	size_t count = 0;
	for (size_t start = 0; start + segment <= n; start += half, count++)
		road_welch_add(&w, x + start, x + start + half, psd);
	road_welch_finish(&w, dt_s, count, psd);
	if (segments)
		*segments = count;
	road_welch_free(&w);
	return QCAR_OK;
}

qcar_status road_welch_stream_init(road_welch_stream *s, size_t segment, size_t nsig,
                                   double **sum)
{
	memset(s, 0, sizeof *s);
	if (!sum || nsig == 0 || segment < 2 || segment % 2 || segment > (size_t)1 << 30)
		return QCAR_EINVAL;
	s->buf = malloc(nsig * segment * sizeof *s->buf);
	if (!s->buf)
		return QCAR_ENOMEM;
	qcar_status st = road_welch_init(&s->welch, segment);
	if (st != QCAR_OK) {
		free(s->buf);
		s->buf = NULL;
		return st;
	}
	s->nsig = nsig;
	s->sum = sum;
	return QCAR_OK;
}

void road_welch_stream_push(road_welch_stream *s, size_t count, const double *const *sig,
                            const size_t *stride)
{
	const size_t segment = s->welch.segment, half = segment / 2;
	size_t i = 0;
	while (i < count) {
		/* the rest of the half being filled, or of the block */
		const size_t in_half = s->fill < half ? s->fill : s->fill - half;
		const size_t m = half - in_half < count - i ? half - in_half : count - i;
		const size_t at = (s->fill < half ? s->older : 1 - s->older) * half + in_half;
		for (size_t g = 0; g < s->nsig; g++) {
			double *b = s->buf + g * segment + at;
			const double *x = sig[g] + i * stride[g];
			for (size_t k = 0; k < m; k++)
				b[k] = x[k * stride[g]];
		}
		i += m;
		s->fill += m;
		if (s->fill == segment) {
			for (size_t g = 0; g < s->nsig; g++) {
				const double *b = s->buf + g * segment;
				road_welch_add(&s->welch, b + s->older * half, b + (1 - s->older) * half,
				               s->sum[g]);
			}
			s->older = 1 - s->older;
			s->fill = half;
			s->segments++;
		}
	}
}

void road_welch_stream_finish(road_welch_stream *s, double dt_s)
{
	for (size_t g = 0; g < s->nsig; g++)
		road_welch_finish(&s->welch, dt_s, s->segments, s->sum[g]);
}

void road_welch_stream_free(road_welch_stream *s)
{
	if (s->buf)
		road_welch_free(&s->welch);
	free(s->buf);
	memset(s, 0, sizeof *s);
}
