/* simulate.c - route 3: a realisation of the road by random-phase
 * synthesis, the car through the exact time-domain engine, Wk by its exact
 * discretisation, the RMS of the stationary part with its expected
 * statistical error, and Welch estimates of the PSDs. */
#include "road/road_private.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

qcar_road_sim_options qcar_road_sim_options_default(void)
{
	qcar_road_sim_options o = { QCAR_ROAD_SIM_DEFAULT_DURATION_S, QCAR_ROAD_SIM_DEFAULT_DT_S,
		                        QCAR_ROAD_SIM_DEFAULT_SEED, 0 };
	return o;
}

void qcar_road_sim_free(qcar_road_sim *sim)
{
	if (!sim)
		return;
	free(sim->f_hz);
	for (int m = 0; m < QCAR_ROAD_METRIC_COUNT; m++)
		free(sim->psd[m]);
	free(sim->stretch_q);
	free(sim->stretch_body);
	memset(sim, 0, sizeof *sim);
}

static qcar_status fail(qcar_error *err, qcar_status st, const char *field, const char *fmt,
                        double value)
{
	if (err) {
		err->line = 0;
		err->field = field;
		snprintf(err->message, sizeof err->message, fmt, value);
	}
	return st;
}

size_t road_sim_fft_size(size_t n)
{
	for (size_t m = n + (n & 1);; m += 2) {
		size_t r = m;
		static const size_t p[4] = { 2, 3, 5, 7 };
		for (int i = 0; i < 4; i++)
			while (r % p[i] == 0)
				r /= p[i];
		if (r == 1)
			return m;
	}
}

/* The synthesis, four bins at a time in vectors (GCC's and clang's vector
 * extensions).  Per bin j (from 1): the j-th SplitMix64 draw z of the
 * seed, u = (z >> 11) 2^-53 its fraction of a turn, and cos and sin of
 * 2 pi u: u = m 2^-53 with m an integer below 2^53 is reduced exactly to
 * r = u - q / 4 in [-1/8, 1/8], q = floor(4 u + 1/2) = (m + 2^50) >> 51
 * the nearest quarter turn, r = (m - q 2^51) 2^-53 an integer below 2^51
 * times 2^-53 (converted through the 2^52 + 2^51 bias: there is no vector
 * conversion of 64-bit integers before AVX-512), so the only rounding of
 * the angle is that of x = 2 pi r in [-pi/4, pi/4]; there sine and cosine
 * are their Taylor series, sin to x^17 and cos to x^18: the first terms
 * left out, (pi/4)^19 / 19! and (pi/4)^20 / 20!, are below 1e-19, far
 * under an ulp, so what remains is the rounding of the sums (measured
 * within 1.5 ulp, doc/theory-road.md).  The quarter turns q pi / 2 are
 * exact swaps and signs, by masks on the bits (the quadrant is random: a
 * branch on it would be mispredicted half the time).
 *
 * phases4: cos and sin of the phases of the four bins after *state, which
 * moves on. */
static inline void phases4(uint64_t *state, road_v4d *cos_out, road_v4d *sin_out)
{
	/* (-1)^k / (2k+1)! and (-1)^k / (2k)!, correctly rounded at compile time */
	const double S1 = -1.0 / 6.0, S2 = 1.0 / 120.0, S3 = -1.0 / 5040.0, S4 = 1.0 / 362880.0,
	             S5 = -1.0 / 39916800.0, S6 = 1.0 / 6227020800.0, S7 = -1.0 / 1307674368000.0,
	             S8 = 1.0 / 355687428096000.0;
	const double C2 = 1.0 / 24.0, C3 = -1.0 / 720.0, C4 = 1.0 / 40320.0,
	             C5 = -1.0 / 3628800.0, C6 = 1.0 / 479001600.0, C7 = -1.0 / 87178291200.0,
	             C8 = 1.0 / 20922789888000.0, C9 = -1.0 / 6402373705728000.0;
	const uint64_t st = *state;
	const uint64_t g = CORE_SPLITMIX_GAMMA;
	road_v4u z = { st + g, st + 2 * g, st + 3 * g, st + 4 * g };
	*state = st + 4 * g;
	CORE_SPLITMIX_MIX(z);
	const road_v4u m = z >> 11;
	const road_v4u q = (m + ((uint64_t)1 << 50)) >> 51;
	const road_v4u rb = (road_v4u)((road_v4i)m - (road_v4i)(q << 51)) + 0x4338000000000000u;
	road_v4d r;
	memcpy(&r, &rb, sizeof r);
	r = (r - 6755399441055744.0) * 0x1p-53;   /* 2^52 + 2^51 */
	const road_v4d x = CORE_TWO_PI * r, zz = x * x, w = zz * zz;
	/* sin x = x + x z (S1 + z (S2 + ...)), the small part summed first */
	const road_v4d sr = S2 + zz * (S3 + zz * S4) + w * zz * (S5 + zz * S6) +
	               w * w * zz * (S7 + zz * S8);
	const road_v4d sx = x + zz * x * (S1 + zz * sr);
	/* cos x = 1 - z/2 + z^2 (C2 + z C3 + ...): 1 - z/2 with its rounding
	 * error recovered, then the rest */
	const road_v4d cr = C2 + zz * (C3 + zz * C4) + w * zz * (C5 + zz * C6) +
	               w * w * zz * (C7 + zz * (C8 + zz * C9));
	const road_v4d hz = 0.5 * zz, cw = 1.0 - hz;
	const road_v4d cx = cw + (((1.0 - cw) - hz) + w * cr);
	/* (cos, sin) of q pi / 2 + x: q = 0 (c, s), 1 (-s, c), 2 (-c, -s), 3
	 * (s, -c) */
	road_v4u cb, sb;
	memcpy(&cb, &cx, sizeof cb);
	memcpy(&sb, &sx, sizeof sb);
	const road_v4u swap = (cb ^ sb) & (0 - (q & 1));
	cb ^= swap;
	sb ^= swap;
	cb ^= (((q + 1) >> 1) & 1) << 63;
	sb ^= ((q >> 1) & 1) << 63;
	memcpy(cos_out, &cb, sizeof cb);
	memcpy(sin_out, &sb, sizeof sb);
}

/* X_j = A_j e^(i phi_j) / 2 for j = 1 .. half - 1; amp0 as in synthesise:
 * for w = 2 A_j is amp0 / j (the division of the white velocity),
 * otherwise amp0 (f_j / (v n0))^(-w/2); 0 outside the band.  A phase is
 * drawn for every bin, so that a band leaves the others' alone. */
#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
static void synth_bins(const qcar_road *road, double df, double amp0, size_t half,
                       uint64_t seed, double complex *restrict spec)
{
	const double v = road->speed_m_s, lo = road->band_lo_cyc_m, hi = road->band_hi_cyc_m;
	const int white = road->waviness == 2.0;
	const double half_w = -0.5 * road->waviness, scale = 1.0 / (v * QCAR_ROAD_N0_CYC_M);
	double *restrict re = (double *)spec;
	uint64_t state = seed;
	for (size_t j0 = 1; j0 < half; j0 += 4) {
		road_v4d c, s;
		phases4(&state, &c, &s);
		const double jb = (double)j0;
		const road_v4d j = { jb, jb + 1.0, jb + 2.0, jb + 3.0 };
		road_v4d a;
		if (white) {
			a = amp0 / j;
		} else {
			for (int k = 0; k < 4; k++)
				a[k] = amp0 * pow(j[k] * df * scale, half_w);
		}
		const road_v4d n = j * df / v;
		road_v4u ab;
		memcpy(&ab, &a, sizeof ab);
		ab &= ~(road_v4u)((n < lo) | (n > hi));
		memcpy(&a, &ab, sizeof a);
		const road_v4d rc = a * c, rs = a * s;
		/* the last four may run past half - 1: those bins are not stored */
		const size_t m = half - j0 < 4 ? half - j0 : 4;
		for (size_t k = 0; k < m; k++) {
			re[2 * (j0 + k)] = rc[k];
			re[2 * (j0 + k) + 1] = rs[k];
		}
	}
}

void road_sim_spectrum(const qcar_road *road, double dt, size_t n_fft, uint64_t seed,
                       double complex *spec)
{
	const size_t half = n_fft / 2;
	const double df = 1.0 / ((double)n_fft * dt);
	/* c2r sums X_j e^(...) + conj: X_j = A_j / 2 e^(i phi_j); for w = 2,
	 * A_j = sqrt(2 Gd(n0) v / df) n0 / j. */
	const double v = road->speed_m_s, gd0 = road->gd0_m3;
	const double amp0 = road->waviness == 2.0 ? 0.5 * QCAR_ROAD_N0_CYC_M * sqrt(2.0 * gd0 * v / df)
	                                          : 0.5 * sqrt(2.0 * gd0 * df / v);
	spec[0] = spec[half] = 0.0;
	synth_bins(road, df, amp0, half, seed, spec);
}

/* q[0 .. n_fft-1] = sum_j A_j cos(2 pi j k / n_fft + phi_j),
 * A_j = sqrt(2 G(f_j) df) = sqrt(2 Gd(n0) df / v) (f_j / (v n0))^(-w/2). */
static qcar_status synthesise(const qcar_road *road, double dt, size_t n_fft,
                              unsigned long long seed, double *q)
{
	const size_t bytes = (n_fft / 2 + 1) * sizeof(double complex);
	double complex *spec = core_fftw_alloc_huge(bytes);
	if (!spec)
		return QCAR_ENOMEM;
	road_sim_spectrum(road, dt, n_fft, seed, spec);
	qcar_status st = core_fftw_c2r_split(n_fft, spec, q);
	core_fftw_free_huge(spec, bytes);
	return st;
}

/* What the sink accumulates.  With Welch, the signals pass through a
 * buffer of one segment per signal, two halves: when both are full the
 * segment's periodogram is added, and the newer half becomes the first of
 * the next segment while the older one is refilled (50 % overlap), so
 * memory stays at a segment whatever the record. */
typedef struct run {
	const road_wk_step *wk;
	size_t skip;                      /* first sample kept */
	double x[QCAR_WK_NSTATE], u_prev;
	double sum[ROAD_NOUT];
	size_t kept;
	road_welch *welch;                /* NULL: no Welch */
	double *buf[ROAD_NOUT];           /* a segment of each signal */
	double *psd[ROAD_NOUT];           /* the periodograms' sums */
	size_t fill, segments;            /* samples of the segment so far */
	size_t older;                     /* 0 or 1: the half holding the segment's start */
	double *stretch_q, *stretch_body;
	size_t n_stretch;
} run;

/* Rows i0 .. i1 - 1 of a block into r's sums and, from buffer position
 * at on, into the Welch buffers: a stretch that stays within one half of
 * the segment, so that the position only counts up. */
static void take_rows(run *r, const double *y, const double *wk, size_t i0, size_t i1,
                      size_t at)
{
	double *sum = r->sum, s0 = sum[0], s1 = sum[1], s2 = sum[2], s3 = sum[3];
	double *b0 = r->welch ? r->buf[0] + at : NULL, *b1 = r->welch ? r->buf[1] + at : NULL;
	double *b2 = r->welch ? r->buf[2] + at : NULL, *b3 = r->welch ? r->buf[3] + at : NULL;
	for (size_t i = i0; i < i1; i++) {
		const double *row = y + i * QCAR_SIG_COUNT;
		const double v0 = row[QCAR_SIG_BODY_ACC], v1 = wk[i], v2 = row[QCAR_SIG_TRAVEL],
		             v3 = row[QCAR_SIG_TIRE];
		s0 += v0 * v0, s1 += v1 * v1, s2 += v2 * v2, s3 += v3 * v3;
		if (b0) {
			const size_t k = i - i0;
			b0[k] = v0, b1[k] = v1, b2[k] = v2, b3[k] = v3;
		}
	}
	sum[0] = s0, sum[1] = s1, sum[2] = s2, sum[3] = s3;
}

static qcar_status sink(void *ctx, size_t k0, size_t count, const double *q, const double *y)
{
	_Static_assert(ROAD_NOUT == 4, "take_rows sums four signals");
	run *r = ctx;
	double wk[QCAR_SIM_BLOCK];
	road_wk_step_run(r->wk, r->x, &r->u_prev, k0 == 0, count, y + QCAR_SIG_BODY_ACC,
	                 QCAR_SIG_COUNT, wk);
	size_t i = k0 >= r->skip ? 0 : r->skip - k0 < count ? r->skip - k0 : count;
	/* the stretch of the record kept for the plot */
	for (size_t j = i; j < count && r->kept + (j - i) < r->n_stretch; j++) {
		r->stretch_q[r->kept + (j - i)] = q[j];
		r->stretch_body[r->kept + (j - i)] = y[j * QCAR_SIG_COUNT + QCAR_SIG_BODY];
	}
	r->kept += count - i;
	if (!r->welch) {
		take_rows(r, y, wk, i, count, 0);
		return QCAR_OK;
	}
	const size_t half = r->welch->segment / 2;
	while (i < count) {
		/* the rest of the half being filled, or of the block */
		const size_t in_half = r->fill < half ? r->fill : r->fill - half;
		const size_t m = half - in_half < count - i ? half - in_half : count - i;
		const size_t at = (r->fill < half ? r->older : 1 - r->older) * half + in_half;
		take_rows(r, y, wk, i, i + m, at);
		i += m;
		r->fill += m;
		if (r->fill == r->welch->segment) {
			for (int s = 0; s < ROAD_NOUT; s++)
				road_welch_add(r->welch, r->buf[s] + r->older * half,
				               r->buf[s] + (1 - r->older) * half, r->psd[s]);
			r->older = 1 - r->older;
			r->fill = half;
			r->segments++;
		}
	}
	return QCAR_OK;
}

/* The car's poles (LAPACK's real Schur form of its state matrix). */
static qcar_status car_poles(const road_car *car, double wr[ROAD_NX], double wi[ROAD_NX])
{
	double a[ROAD_NX * ROAD_NX], vs[ROAD_NX * ROAD_NX];
	memcpy(a, car->a, sizeof a);
	return core_lapack_dgees(ROAD_NX, a, wr, wi, vs);
}

/* The slowest time constant of the car and of Wk, s. */
static qcar_status slowest_tau(const road_car *car, double *tau)
{
	double wr[ROAD_NX], wi[ROAD_NX];
	qcar_status st = car_poles(car, wr, wi);
	if (st != QCAR_OK)
		return st;
	qcar_wk wk;
	qcar_wk_state_space(&wk);
	double slow = INFINITY;
	for (int i = 0; i < ROAD_NX; i++)
		slow = fmin(slow, -wr[i]);
	for (int i = 0; i < QCAR_WK_NSTATE; i++)
		slow = fmin(slow, -wk.a[i][i]);
	if (!(slow > 0.0))
		return QCAR_ENONFINITE;
	*tau = 1.0 / slow;
	return QCAR_OK;
}

/* x rounded down to three significant digits (a limit to quote that the
 * value quoted does not exceed). */
static double down3(double x)
{
	const double p = pow(10.0, floor(log10(x)) - 2.0);
	return floor(x / p) * p;
}

qcar_status road_sim_check_record(const qcar_road_sim_options *options, size_t *samples,
                                  size_t *n_fft, qcar_error *err)
{
	const double duration = options->duration_s, dt = options->dt_s;
	if (!isfinite(duration) || !(duration > 0.0))
		return fail(err, QCAR_EINVAL, "duration", "must be finite and > 0", 0.0);
	if (!isfinite(dt) || !(dt > 0.0) || !(dt < duration))
		return fail(err, QCAR_EINVAL, "dt", "must be finite, > 0 and below the duration", 0.0);
	const double steps = floor(duration / dt + 1e-9);
	if (steps + 1.0 > (double)QCAR_ROAD_SIM_MAX_SAMPLES)
		return fail(err, QCAR_ERANGE, "duration",
		            "too many samples: duration / dt + 1 = %.17g exceeds 2^25", steps + 1.0);
	*samples = (size_t)steps + 1;
	*n_fft = road_sim_fft_size(*samples);
	return QCAR_OK;
}

qcar_status road_sim_check_band(const qcar_road *road, double dt, size_t n_fft, qcar_error *err)
{
	const double f_lo = 1.0 / ((double)n_fft * dt), f_hi = (double)(n_fft / 2 - 1) * f_lo;
	const double v = road->speed_m_s;
	if (road->band_lo_cyc_m * v < f_hi && road->band_hi_cyc_m * v > f_lo)
		return QCAR_OK;
	if (err) {
		err->field = "band";
		snprintf(err->message, sizeof err->message, "%g .. %g cycles/m at %g m/s is "
		         "%.4g .. %.4g Hz, outside the simulation's %.4g .. %.4g Hz (up to 1/(2 "
		         "dt)): it would see no road",
		         road->band_lo_cyc_m, road->band_hi_cyc_m, v, road->band_lo_cyc_m * v,
		         road->band_hi_cyc_m * v, f_lo, f_hi);
	}
	return QCAR_ERANGE;
}

qcar_status road_sim_check_step(double dt, double fn_hz, qcar_error *err)
{
	const double nyquist = 0.5 / dt;
	if (!(fn_hz > QCAR_ROAD_SIM_NYQUIST_FRACTION * nyquist))
		return QCAR_OK;
	if (err) {
		/* the bias of the hold, to first order in (f dt)^2 */
		const double bias = CORE_PI * CORE_PI * fn_hz * fn_hz * dt * dt / 3.0;
		char biased[48];
		if (bias < 0.1)
			snprintf(biased, sizeof biased, "an RMS biased by about %.2g %%", 100.0 * bias);
		else
			snprintf(biased, sizeof biased, "an RMS biased by 10 %% or more");
		err->field = "dt";
		snprintf(err->message, sizeof err->message, "%g s puts the fastest mode, %.4g Hz, "
		         "above %g of the Nyquist frequency %.4g Hz (%s); must be at most %.3g s",
		         dt, fn_hz, QCAR_ROAD_SIM_NYQUIST_FRACTION, nyquist, biased,
		         down3(QCAR_ROAD_SIM_NYQUIST_FRACTION * 0.5 / fn_hz));
	}
	return QCAR_ERANGE;
}

qcar_status qcar_road_sim_check(const qcar_model *model, const qcar_road *road,
                                const qcar_road_sim_options *options, qcar_error *err)
{
	if (err)
		err->line = 0, err->field = NULL, err->message[0] = '\0';
	if (!model || !road || !options)
		return QCAR_EINVAL;
	size_t samples, n_fft;
	qcar_status st = road_sim_check_record(options, &samples, &n_fft, err);
	if (st != QCAR_OK)
		return st;
	if ((st = qcar_road_check(road, err)) != QCAR_OK)
		return st;
	if (model->vehicle.damping_ns_m == 0.0)
		return fail(err, QCAR_ENONFINITE, "c",
		            "C = 0 has no finite random response (undamped resonances)", 0.0);
	road_car car;
	if ((st = road_car_build(model, &car)) != QCAR_OK)
		return fail(err, st, "c", "no finite random response", 0.0);
	if ((st = road_sim_check_band(road, options->dt_s, n_fft, err)) != QCAR_OK)
		return st;

	double wr[ROAD_NX], wi[ROAD_NX], fn = 0.0;
	if ((st = car_poles(&car, wr, wi)) != QCAR_OK)
		return fail(err, st, "simulation", "LAPACK routine failed", 0.0);
	for (int i = 0; i < ROAD_NX; i++)
		if (wi[i] != 0.0)
			fn = fmax(fn, hypot(wr[i], wi[i]) / CORE_TWO_PI);
	return road_sim_check_step(options->dt_s, fn, err);
}

/* integral of (G / var)^2 over [lo, hi] for each metric, G its PSD and var
 * its variance (0 gives 0), log trapezoid. */
static qcar_status psd_squared(const qcar_model *model, const qcar_road *road, double lo,
                               double hi, const double var[QCAR_ROAD_METRIC_COUNT],
                               double out[QCAR_ROAD_METRIC_COUNT])
{
	const int n = QCAR_ROAD_SIM_ERR_POINTS;
	const double step = log(hi / lo) / (n - 1);
	for (int m = 0; m < QCAR_ROAD_METRIC_COUNT; m++)
		out[m] = 0.0;
	for (int i = 0; i < n; i++) {
		const double f = lo * exp(step * i);
		double p[QCAR_ROAD_METRIC_COUNT];
		qcar_status st = qcar_road_psd_response(model, road, f, p);
		if (st != QCAR_OK)
			return st;
		const double w = (i == 0 || i == n - 1 ? 0.5 : 1.0) * step * f;
		for (int m = 0; m < QCAR_ROAD_METRIC_COUNT; m++) {
			const double r = var[m] > 0.0 ? p[m] / var[m] : 0.0;
			out[m] += w * r * r;
		}
	}
	return QCAR_OK;
}

size_t road_sim_welch_segment(double dt, size_t record)
{
	const double sqrt2 = 1.41421356237309504880168872420969808;
	size_t l = 2;
	while (l * 2 <= record / 4 && (double)(l * 2) * dt <= QCAR_ROAD_WELCH_SEGMENT_S * sqrt2)
		l *= 2;
	return l;
}

static const int welch_metric[ROAD_NOUT] = { QCAR_ROAD_BODY_ACC, QCAR_ROAD_BODY_ACC_WK,
	                                           QCAR_ROAD_TRAVEL, QCAR_ROAD_TIRE };

/* The PSD arrays of *out, the segment buffers and the plan, before the
 * run. */
static qcar_status welch_prepare(run *r, size_t kept, double dt, road_welch *w,
                                 qcar_road_sim *out, qcar_error *err)
{
	const size_t l = road_sim_welch_segment(dt, kept);
	if (kept < l)
		return fail(err, QCAR_ERANGE, "duration", "too short for a Welch estimate", 0.0);
	out->segment = l;
	out->n_psd = l / 2;
	out->f_hz = malloc(out->n_psd * sizeof *out->f_hz);
	for (int m = 0; m < QCAR_ROAD_METRIC_COUNT; m++)
		out->psd[m] = calloc(out->n_psd, sizeof *out->psd[m]);
	for (int m = 0; m < ROAD_NOUT; m++)
		r->buf[m] = malloc(l * sizeof *r->buf[m]);
	for (int m = 0; m < QCAR_ROAD_METRIC_COUNT; m++)
		if (!out->psd[m] || !out->f_hz || (m < ROAD_NOUT && !r->buf[m]))
			return fail(err, QCAR_ENOMEM, "welch", "out of memory", 0.0);
	for (size_t i = 0; i < out->n_psd; i++)
		out->f_hz[i] = (double)(i + 1) / ((double)l * dt);
	for (int m = 0; m < ROAD_NOUT; m++)
		r->psd[m] = out->psd[welch_metric[m]];
	qcar_status st = road_welch_init(w, l);
	if (st != QCAR_OK)
		return fail(err, st, "welch", qcar_strerror(st), 0.0);
	r->welch = w;
	return QCAR_OK;
}

/* The segments' sums to PSDs, and the tire load's from the tire's. */
static void welch_finish(const qcar_vehicle *v, const run *r, double dt, qcar_road_sim *out)
{
	out->segments = r->segments;
	for (int m = 0; m < ROAD_NOUT; m++)
		road_welch_finish(r->welch, dt, r->segments, r->psd[m]);
	const double load = v->tire_n_m;
	const double ratio = load / ((v->wheel_mass_kg + v->body_mass_kg) * QCAR_ROAD_G_M_S2);
	for (size_t i = 0; i < out->n_psd; i++) {
		out->psd[QCAR_ROAD_TIRE_LOAD][i] = load * load * out->psd[QCAR_ROAD_TIRE][i];
		out->psd[QCAR_ROAD_TIRE_LOAD_RATIO][i] = ratio * ratio * out->psd[QCAR_ROAD_TIRE][i];
	}
}

qcar_status qcar_road_simulate(const qcar_model *model, const qcar_road *road,
                               const qcar_road_sim_options *options, qcar_road_sim *out,
                               qcar_error *err)
{
	if (err)
		err->line = 0, err->field = NULL, err->message[0] = '\0';
	if (!out)
		return QCAR_EINVAL;
	memset(out, 0, sizeof *out);
	if (!model || !road || !options)
		return QCAR_EINVAL;
	qcar_status st = qcar_road_sim_check(model, road, options, err);
	if (st != QCAR_OK)
		return st;
	const double duration = options->duration_s, dt = options->dt_s;
	const double steps = floor(duration / dt + 1e-9);
	road_car car;
	if ((st = road_car_build(model, &car)) != QCAR_OK)
		return fail(err, st, "c", "no finite random response", 0.0);
	const size_t samples = (size_t)steps + 1;
	double tau;
	if ((st = slowest_tau(&car, &tau)) != QCAR_OK)
		return fail(err, st, "simulation", st == QCAR_ELAPACK ? "LAPACK routine failed"
		                                                      : "no time constant", 0.0);
	out->settle_s = QCAR_ROAD_SIM_SETTLE_TAUS * tau;
	const size_t skip = (size_t)ceil(out->settle_s / dt);
	if (skip + 2 > samples)
		return fail(err, QCAR_ERANGE, "duration",
		            "shorter than the transient discarded from the record (%.3g s)",
		            out->settle_s);

	out->samples = samples;
	out->n_fft = road_sim_fft_size(samples);
	out->f_lo_hz = 1.0 / ((double)out->n_fft * dt);
	out->f_hi_hz = (double)(out->n_fft / 2 - 1) * out->f_lo_hz;
	const size_t q_bytes = out->n_fft * sizeof(double);
	double *q = core_fftw_alloc_huge(q_bytes);
	if (!q)
		return fail(err, QCAR_ENOMEM, "synthesis", "out of memory", 0.0);
	if ((st = synthesise(road, dt, out->n_fft, options->seed, q)) != QCAR_OK) {
		core_fftw_free_huge(q, q_bytes);
		return fail(err, st, "synthesis", st == QCAR_ENOMEM ? "out of memory"
		                                                    : "FFTW could not make a plan", 0.0);
	}

	road_wk_step wk;
	run r;
	memset(&r, 0, sizeof r);
	r.wk = &wk;
	r.skip = skip;
	const size_t kept = samples - skip;
	r.n_stretch = kept < QCAR_ROAD_SIM_STRETCH ? kept : QCAR_ROAD_SIM_STRETCH;
	r.stretch_q = out->stretch_q = malloc(r.n_stretch * sizeof *r.stretch_q);
	r.stretch_body = out->stretch_body = malloc(r.n_stretch * sizeof *r.stretch_body);
	out->n_stretch = r.n_stretch;
	out->stretch_t0_s = (double)skip * dt;
	road_welch welch;
	memset(&welch, 0, sizeof welch);
	st = r.stretch_q && r.stretch_body ? QCAR_OK : QCAR_ENOMEM;
	if (st != QCAR_OK) {
		fail(err, st, "simulation", "out of memory", 0.0);
		goto done;
	}
	if ((st = road_wk_step_init(dt, &wk)) != QCAR_OK) {
		fail(err, st, "Wk", "the discretisation of Wk failed", 0.0);
		goto done;
	}
	if (options->welch && (st = welch_prepare(&r, kept, dt, &welch, out, err)) != QCAR_OK)
		goto done;
	qcar_sim_plan plan;
	qcar_input input = { QCAR_INPUT_SAMPLES, 0.0, 0.0, 0.0, 0.0, q, samples };
	qcar_error e2;
	if ((st = qcar_sim_plan_init(&plan, model, &input, dt, duration, &e2)) != QCAR_OK ||
	    (st = qcar_sim_plan_stream(&plan, sink, &r)) != QCAR_OK) {
		fail(err, st, "simulation", "the time-domain run failed", 0.0);
		goto done;
	}
	out->record_s = (double)r.kept * dt;
	double var[ROAD_NOUT];
	for (int m = 0; m < ROAD_NOUT; m++)
		var[m] = r.sum[m] / (double)r.kept;
	if ((st = road_metrics_from_variances(&model->vehicle, var, out->rms)) != QCAR_OK) {
		fail(err, st, "simulation", "the response is not finite", 0.0);
		goto done;
	}

	/* What the realisation estimates: the response to the synthesised band. */
	qcar_road band = *road;
	band.band_lo_cyc_m = fmax(road->band_lo_cyc_m, out->f_lo_hz / road->speed_m_s);
	band.band_hi_cyc_m = fmin(road->band_hi_cyc_m, out->f_hi_hz / road->speed_m_s);
	if (band.band_hi_cyc_m > band.band_lo_cyc_m) {
		qcar_road_quad quad;
		if ((st = qcar_road_quadrature(model, &band, &quad)) != QCAR_OK) {
			fail(err, st, "quadrature", "the band of the realisation", 0.0);
			goto done;
		}
		memcpy(out->rms_band, quad.rms, sizeof out->rms_band);
		double g2[QCAR_ROAD_METRIC_COUNT], var_band[QCAR_ROAD_METRIC_COUNT];
		for (int m = 0; m < QCAR_ROAD_METRIC_COUNT; m++)
			var_band[m] = out->rms_band[m] * out->rms_band[m];
		const double lo = band.band_lo_cyc_m * road->speed_m_s;
		const double hi = band.band_hi_cyc_m * road->speed_m_s;
		if ((st = psd_squared(model, &band, lo, hi, var_band, g2)) != QCAR_OK) {
			fail(err, st, "simulation", "the expected error", 0.0);
			goto done;
		}
		/* sd = sqrt(integral of G^2 / T) / (2 rms), with G measured in
		 * units of the variance (g2 holds the integral of (G / rms^2)^2),
		 * so that neither a stiff tire's G^2 overflows nor a soft one's
		 * underflows (a vehicle scaled uniformly by 1e80 or 1e-160). */
		for (int m = 0; m < QCAR_ROAD_METRIC_COUNT; m++) {
			out->rms_sd[m] = out->rms_band[m] > 0.0
			                 ? 0.5 * out->rms_band[m] * sqrt(g2[m] / out->record_s) : 0.0;
			out->z[m] = out->rms_sd[m] > 0.0 ? (out->rms[m] - out->rms_band[m]) / out->rms_sd[m]
			                                 : 0.0;
		}
	}
	if (options->welch)
		welch_finish(&model->vehicle, &r, dt, out);
done:
	for (int m = 0; m < ROAD_NOUT; m++)
		free(r.buf[m]);
	if (r.welch)
		road_welch_free(&welch);
	core_fftw_free_huge(q, q_bytes);
	return st;
}
