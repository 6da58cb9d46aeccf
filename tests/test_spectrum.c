/* test_spectrum.c - the spectrum routine by its properties (impulse,
 * linearity, time shift, Parseval, padding), the pulse spectrum Q(f)
 * against the hand-summed geometric series, masking, transmissibility,
 * comparison, decay, and every error path. */
#include <criterion/criterion.h>

#include <complex.h>
#include <float.h>
#include <math.h>
#include <string.h>
#include <stdint.h>
#include <stdlib.h>

#include "core/core_private.h"
#include <fftw3.h>
#include "testutil.h"

/* Fixed-seed xorshift64*: uniform in [-1, 1). */
static double uniform(uint64_t *s)
{
	return (double)(tu_xorshift64s(s) >> 11) * 0x1.0p-52 - 1.0;
}

static qcar_spectrum *make(size_t n, size_t nfft, double dt, qcar_window w, unsigned flags)
{
	qcar_spectrum *sp = NULL;
	qcar_status st = qcar_spectrum_alloc(n, nfft, dt, w, flags, &sp);
	cr_assert_eq(st, QCAR_OK, "alloc(%zu, %zu): %s", n, nfft, qcar_strerror(st));
	return sp;
}

/* sqrt(sum |a - b|^2) / sqrt(sum |b|^2): FFTW's own accuracy measure. */
static double rel_l2(const double complex *a, const double complex *b, size_t n)
{
	double num = 0.0, den = 0.0;
	for (size_t k = 0; k < n; k++) {
		double complex d = a[k] - b[k];
		num += creal(d * conj(d));
		den += creal(b[k] * conj(b[k]));
	}
	return sqrt(num / den);
}

/* The bound used for transforms of length n: FFTW's error grows like
 * sqrt(log n) eps in the mean; 4 log2(n) eps leaves a margin for the
 * scaling by dt and the reference computed in double. */
static double fft_tol(size_t n)
{
	return 4.0 * log2((double)n) * DBL_EPSILON;
}

/* Sizes with different factorisations: powers of two, a prime, mixed,
 * odd (no Nyquist bin). */
static const size_t sizes[] = { 1, 2, 7, 64, 97, 360, 1001, 4096 };
#define NSIZES (sizeof sizes / sizeof sizes[0])

Test(spectrum, impulse_gives_dt_times_a_phase_ramp)
{
	const double dt = 0.001;
	for (size_t s = 0; s < NSIZES; s++) {
		size_t n = sizes[s];
		qcar_spectrum *sp = make(n, n, dt, QCAR_WINDOW_NONE, 0);
		size_t nb = qcar_spectrum_bins(sp);
		cr_assert_eq(nb, n / 2 + 1);
		double *x = calloc(n, sizeof *x);
		double complex *X = malloc(nb * sizeof *X), *ref = malloc(nb * sizeof *ref);
		size_t at = n / 3;
		x[at] = 1.0;
		cr_assert_eq(qcar_spectrum_execute(sp, x, X), QCAR_OK);
		for (size_t k = 0; k < nb; k++) {
			double ph = -CORE_TWO_PI * (double)((k * at) % n) / (double)n;
			ref[k] = dt * CMPLX(cos(ph), sin(ph));
		}
		double e = n > 1 ? rel_l2(X, ref, nb) : cabs(X[0] - ref[0]) / dt;
		cr_expect_leq(e, fft_tol(n < 2 ? 2 : n), "n=%zu: error %g", n, e);
		free(x);
		free(X);
		free(ref);
		qcar_spectrum_free(sp);
	}
}

Test(spectrum, linearity)
{
	uint64_t seed = 0x9e3779b97f4a7c15ULL;
	for (size_t s = 0; s < NSIZES; s++) {
		size_t n = sizes[s];
		qcar_spectrum *sp = make(n, n, 0.01, QCAR_WINDOW_NONE, 0);
		size_t nb = qcar_spectrum_bins(sp);
		double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *z = malloc(n * sizeof *z);
		double complex *X = malloc(nb * sizeof *X), *Y = malloc(nb * sizeof *Y),
		               *Z = malloc(nb * sizeof *Z), *ref = malloc(nb * sizeof *ref);
		double a = uniform(&seed), b = uniform(&seed);
		for (size_t i = 0; i < n; i++) {
			x[i] = uniform(&seed);
			y[i] = uniform(&seed);
			z[i] = a * x[i] + b * y[i];
		}
		qcar_spectrum_execute(sp, x, X);
		qcar_spectrum_execute(sp, y, Y);
		qcar_spectrum_execute(sp, z, Z);
		for (size_t k = 0; k < nb; k++)
			ref[k] = a * X[k] + b * Y[k];
		double e = rel_l2(Z, ref, nb);
		cr_expect_leq(e, fft_tol(n < 2 ? 2 : n) * 2.0, "n=%zu: error %g", n, e);
		free(x); free(y); free(z); free(X); free(Y); free(Z); free(ref);
		qcar_spectrum_free(sp);
	}
}

Test(spectrum, circular_time_shift_multiplies_by_a_phase)
{
	uint64_t seed = 42;
	for (size_t s = 0; s < NSIZES; s++) {
		size_t n = sizes[s], shift = n / 5 + 1;
		qcar_spectrum *sp = make(n, n, 0.5, QCAR_WINDOW_NONE, 0);
		size_t nb = qcar_spectrum_bins(sp);
		double *x = malloc(n * sizeof *x), *xs = malloc(n * sizeof *xs);
		double complex *X = malloc(nb * sizeof *X), *XS = malloc(nb * sizeof *XS),
		               *ref = malloc(nb * sizeof *ref);
		for (size_t i = 0; i < n; i++)
			x[i] = uniform(&seed);
		for (size_t i = 0; i < n; i++)
			xs[(i + shift) % n] = x[i];
		qcar_spectrum_execute(sp, x, X);
		qcar_spectrum_execute(sp, xs, XS);
		for (size_t k = 0; k < nb; k++) {
			double ph = -CORE_TWO_PI * (double)((k * shift) % n) / (double)n;
			ref[k] = X[k] * CMPLX(cos(ph), sin(ph));
		}
		double e = rel_l2(XS, ref, nb);
		cr_expect_leq(e, fft_tol(n < 2 ? 2 : n) * 2.0, "n=%zu: error %g", n, e);
		free(x); free(xs); free(X); free(XS); free(ref);
		qcar_spectrum_free(sp);
	}
}

/* dt sum x^2 = df (|X_0|^2 + 2 sum_{0<k<N/2} |X_k|^2 + |X_{N/2}|^2 [N even]). */
static double parseval_error(size_t n, size_t nfft, uint64_t *seed)
{
	const double dt = 0.001;
	qcar_spectrum *sp = make(n, nfft, dt, QCAR_WINDOW_NONE, 0);
	size_t nb = qcar_spectrum_bins(sp);
	double *x = malloc(n * sizeof *x);
	double complex *X = malloc(nb * sizeof *X);
	double energy = 0.0;
	for (size_t i = 0; i < n; i++) {
		x[i] = uniform(seed);
		energy += x[i] * x[i];
	}
	energy *= dt;
	qcar_spectrum_execute(sp, x, X);
	double spec = 0.0;
	for (size_t k = 0; k < nb; k++) {
		double w = (k == 0 || (nfft % 2 == 0 && k == nfft / 2)) ? 1.0 : 2.0;
		spec += w * creal(X[k] * conj(X[k]));
	}
	spec *= qcar_spectrum_df_hz(sp);
	free(x);
	free(X);
	qcar_spectrum_free(sp);
	return fabs(spec - energy) / energy;
}

Test(spectrum, parseval_to_rounding)
{
	uint64_t seed = 7;
	for (size_t s = 0; s < NSIZES; s++) {
		size_t n = sizes[s];
		double e = parseval_error(n, n, &seed);
		cr_expect_leq(e, fft_tol(n < 2 ? 2 : n), "n=%zu: error %g", n, e);
		/* Zero padding changes neither side. */
		e = parseval_error(n, 3 * n + 1, &seed);
		cr_expect_leq(e, fft_tol(3 * n + 1), "n=%zu padded: error %g", n, e);
	}
}

Test(spectrum, zero_padding_interpolates_between_the_unpadded_bins)
{
	uint64_t seed = 11;
	const size_t n = 1001, pad = 4;
	qcar_spectrum *sp = make(n, n, 0.01, QCAR_WINDOW_NONE, 0);
	qcar_spectrum *pp = make(n, pad * n, 0.01, QCAR_WINDOW_NONE, 0);
	cr_assert_eq(qcar_spectrum_bins(pp), pad * n / 2 + 1);
	double *x = malloc(n * sizeof *x);
	double complex *X = malloc(qcar_spectrum_bins(sp) * sizeof *X);
	double complex *P = malloc(qcar_spectrum_bins(pp) * sizeof *P);
	double complex *sub = malloc(qcar_spectrum_bins(sp) * sizeof *sub);
	for (size_t i = 0; i < n; i++)
		x[i] = uniform(&seed);
	qcar_spectrum_execute(sp, x, X);
	qcar_spectrum_execute(pp, x, P);
	for (size_t k = 0; k < qcar_spectrum_bins(sp); k++)
		sub[k] = P[pad * k];
	double e = rel_l2(sub, X, qcar_spectrum_bins(sp));
	cr_expect_leq(e, fft_tol(pad * n) * 2.0, "error %g", e);
	cr_expect_float_eq(qcar_spectrum_df_hz(pp), 1.0 / ((double)(pad * n) * 0.01), 4 * DBL_EPSILON);
	/* Executing again gives the same bits (plans are deterministic and the
	 * padding stays zero). */
	double complex *again = malloc(qcar_spectrum_bins(pp) * sizeof *again);
	qcar_spectrum_execute(pp, x, again);
	cr_expect(memcmp(again, P, qcar_spectrum_bins(pp) * sizeof *P) == 0);
	free(x); free(X); free(P); free(sub); free(again);
	qcar_spectrum_free(sp);
	qcar_spectrum_free(pp);
}

Test(spectrum, unaligned_arrays_take_the_copying_path)
{
	uint64_t seed = 3;
	const size_t n = 256, nb = n / 2 + 1;
	qcar_spectrum *sp = make(n, n, 1.0, QCAR_WINDOW_NONE, 0);
	double *xbuf = malloc((n + 1) * sizeof *xbuf);
	double complex *Xa = malloc(nb * sizeof *Xa);
	double complex *Xbuf = malloc((nb + 1) * sizeof *Xbuf);
	for (size_t i = 0; i <= n; i++)
		xbuf[i] = uniform(&seed);
	/* xbuf + 1 is only 8-byte aligned: copied into the plan's buffer. */
	double *x = malloc(n * sizeof *x);
	memcpy(x, xbuf + 1, n * sizeof *x);
	qcar_spectrum_execute(sp, x, Xa);
	qcar_spectrum_execute(sp, xbuf + 1, Xbuf + 1);
	cr_expect(memcmp(Xa, Xbuf + 1, nb * sizeof *Xa) == 0);
	free(xbuf); free(x); free(Xa); free(Xbuf);
	qcar_spectrum_free(sp);
}

Test(spectrum, measure_plan_agrees_with_estimate_plan)
{
	uint64_t seed = 5;
	const size_t n = 4096, nb = n / 2 + 1;
	qcar_spectrum *e = make(n, n, 1e-3, QCAR_WINDOW_NONE, 0);
	qcar_spectrum *m = make(n, n, 1e-3, QCAR_WINDOW_NONE, QCAR_SPECTRUM_MEASURE);
	double *x = malloc(n * sizeof *x);
	double complex *A = malloc(nb * sizeof *A), *B = malloc(nb * sizeof *B);
	for (size_t i = 0; i < n; i++)
		x[i] = uniform(&seed);
	qcar_spectrum_execute(e, x, A);
	qcar_spectrum_execute(m, x, B);
	cr_expect_leq(rel_l2(B, A, nb), 2.0 * fft_tol(n));
	free(x); free(A); free(B);
	qcar_spectrum_free(e);
	qcar_spectrum_free(m);
}

/* One FFTW plan per length and planner, shared while it has users: the
 * same handle for the same length, another for another length or
 * planner, and each user's transform unchanged by the others coming and
 * going, bit for bit. */
Test(spectrum, one_plan_per_length_shared_by_its_users)
{
	const size_t n = 5001, nb = n / 2 + 1;
	double *in = core_fftw_alloc_real(n);
	double complex *out = core_fftw_alloc_complex(nb);
	cr_assert(in && out);
	core_fftw_plan *p1, *p2, *p4;
	cr_assert_eq(core_fftw_r2c_plan(n, in, out, 0, &p1), QCAR_OK);
	cr_assert_eq(core_fftw_r2c_plan(n, in, out, 0, &p2), QCAR_OK);
	cr_assert_eq(core_fftw_r2c_plan(n - 1, in, out, 0, &p4), QCAR_OK);
	cr_expect_eq(p1, p2, "a second plan of the same length was made");
	cr_expect_neq(p1, p4);
	core_fftw_destroy(p1);   /* p2 still holds it */
	core_fftw_destroy(p4);

	uint64_t seed = 11;
	double *x = malloc(n * sizeof *x);
	double complex *solo = malloc(nb * sizeof *solo), *X = malloc(nb * sizeof *X);
	for (size_t i = 0; i < n; i++)
		x[i] = uniform(&seed);
	for (size_t i = 0; i < n; i++)
		in[i] = x[i];
	core_fftw_r2c_execute(p2, in, out);   /* the survivor still works */
	core_fftw_destroy(p2);

	qcar_spectrum *a = make(n, n, 1e-3, QCAR_WINDOW_NONE, 0);
	qcar_spectrum_execute(a, x, solo);
	for (size_t k = 0; k < nb; k++)
		cr_expect(solo[k] == 1e-3 * out[k], "bin %zu", k);
	qcar_spectrum *hann = make(n, n, 1e-3, QCAR_WINDOW_HANN, 0);
	qcar_spectrum *other = make(4096, 4096, 1e-3, QCAR_WINDOW_NONE, 0);
	qcar_spectrum_free(a);   /* the plan's first user goes first */
	double complex *H = malloc(nb * sizeof *H);
	qcar_spectrum_execute(hann, x, H);
	qcar_spectrum_free(hann);
	qcar_spectrum_free(other);
	qcar_spectrum *again = make(n, n, 1e-3, QCAR_WINDOW_HANN, 0);
	qcar_spectrum_execute(again, x, X);
	cr_expect_eq(memcmp(X, H, nb * sizeof *X), 0, "shared and fresh plans differ");
	qcar_spectrum_free(again);
	/* Last: FFTW keeps what MEASURE found and later ESTIMATE plans of the
	 * length take it (the bits may change), so it comes after the checks. */
	core_fftw_plan *pe, *pm;
	cr_assert_eq(core_fftw_r2c_plan(n, in, out, 0, &pe), QCAR_OK);
	cr_assert_eq(core_fftw_r2c_plan(n, in, out, 1, &pm), QCAR_OK);
	cr_expect_neq(pe, pm, "the measured plan is its own");
	core_fftw_destroy(pe);
	core_fftw_destroy(pm);
	core_fftw_free(in);
	core_fftw_free(out);
	free(x); free(solo); free(X); free(H);
}

/* The wisdom the library carries for the paper's record (5001 samples,
 * tools/fftw_wisdom.c) rebuilds the very plan FFTW_ESTIMATE finds by
 * searching: the library's transform equals, bit for bit, a bare FFTW
 * plan made after FFTW has forgotten all wisdom. */
Test(spectrum, the_default_records_wisdom_gives_the_searched_plan)
{
	const size_t n = 5001, nb = n / 2 + 1;
	const double dt = 1e-3;
	uint64_t seed = 13;
	double *x = fftw_alloc_real(n);
	double complex *X = fftw_alloc_complex(nb), *Y = fftw_alloc_complex(nb);
	cr_assert(x && X && Y);
	for (size_t i = 0; i < n; i++)
		x[i] = uniform(&seed);
	qcar_spectrum *sp = make(n, n, dt, QCAR_WINDOW_NONE, 0);
	qcar_spectrum_execute(sp, x, X);
	qcar_spectrum_free(sp);
	fftw_forget_wisdom();
	fftw_plan p = fftw_plan_dft_r2c_1d((int)n, x, Y, FFTW_ESTIMATE | FFTW_PRESERVE_INPUT);
	cr_assert_not_null(p);
	fftw_execute(p);
	fftw_destroy_plan(p);
	for (size_t k = 0; k < nb; k++)
		cr_expect(X[k] == dt * Y[k], "bin %zu: %a%+ai against %a%+ai", k, creal(X[k]),
		          cimag(X[k]), creal(dt * Y[k]), cimag(dt * Y[k]));
	fftw_free(x);
	fftw_free(X);
	fftw_free(Y);
}

Test(spectrum, frequencies_are_k_over_n_dt)
{
	qcar_spectrum *sp = make(5001, 5001, 0.001, QCAR_WINDOW_NONE, 0);
	size_t nb = qcar_spectrum_bins(sp);
	cr_assert_eq(nb, 2501);
	double *f = malloc(nb * sizeof *f);
	cr_assert_eq(qcar_spectrum_frequencies(sp, f), QCAR_OK);
	cr_expect_eq(f[0], 0.0);
	for (size_t k = 0; k < nb; k++)
		cr_expect(tu_close_rel(f[k], (double)k / 5.001, 2 * DBL_EPSILON), "bin %zu", k);
	free(f);
	qcar_spectrum_free(sp);
}

Test(spectrum, hann_window_keeps_the_mean_and_zeroes_the_ends)
{
	const size_t n = 1000;
	const double dt = 0.002;
	qcar_spectrum *sp = make(n, n, dt, QCAR_WINDOW_HANN, 0);
	double *x = malloc(n * sizeof *x);
	double complex *X = malloc((n / 2 + 1) * sizeof *X);
	for (size_t i = 0; i < n; i++)
		x[i] = 3.0;
	qcar_spectrum_execute(sp, x, X);
	/* Gain-corrected: the transform at 0 is dt sum x. */
	cr_expect(tu_close_rel(creal(X[0]), 3.0 * (double)n * dt, 64 * DBL_EPSILON), "%.17g",
	          creal(X[0]));
	/* Only the ends carry weight: an impulse at sample 0 disappears. */
	for (size_t i = 0; i < n; i++)
		x[i] = 0.0;
	x[0] = 1.0;
	qcar_spectrum_execute(sp, x, X);
	cr_expect_eq(cabs(X[1]), 0.0);
	free(x);
	free(X);
	qcar_spectrum_free(sp);
}

/* Samples of the pulse A on [t0, t0 + w), t0 = n0 dt, w = m dt. */
static void sampled_pulse(double *x, size_t n, size_t n0, size_t m, double a)
{
	for (size_t i = 0; i < n; i++)
		x[i] = (i >= n0 && i < n0 + m) ? a : 0.0;
}

Test(spectrum, pulse_spectrum_formula_and_its_limit_at_zero)
{
	const double a = 0.8, t0 = 1.0, w = 1.0;
	double f[] = { 0.0, 1e-12, 1e-6, 0.3, 1.0, 2.5, 19.7, 250.0 };
	double complex q[8];
	cr_assert_eq(qcar_spectrum_pulse(a, t0, w, f, 8, q), QCAR_OK);
	cr_expect_eq(creal(q[0]), a * w);
	cr_expect_eq(cimag(q[0]), 0.0);
	/* Near 0: Q = A w (1 - j pi f (2 t0 + w) + O(f^2)). */
	cr_expect(tu_close_rel(creal(q[1]), a * w, 4 * DBL_EPSILON));
	cr_expect(tu_close_rel(cimag(q[2]), -a * w * CORE_PI * 1e-6 * (2 * t0 + w), 1e-10));
	/* Away from 0, the definition itself (no cancellation there). */
	for (int i = 3; i < 8; i++) {
		double complex jw = CMPLX(0.0, CORE_TWO_PI * f[i]);
		double complex def = a * (cexp(-jw * t0) - cexp(-jw * (t0 + w))) / jw;
		cr_expect_leq(cabs(q[i] - def), 64 * DBL_EPSILON * a * w, "f=%g: %g", f[i],
		              cabs(q[i] - def));
	}
	/* Nulls at multiples of 1/w. */
	cr_expect_leq(cabs(q[4]), 4 * DBL_EPSILON * a * w);
}

/* dt DFT of the sampled pulse is a geometric series whose sum is
 * Q(f) (pi f dt / sin(pi f dt)) exp(j pi f dt): the samples are the pulse
 * displaced by half a sample and seen through the Dirichlet kernel. */
Test(spectrum, sampled_pulse_against_q_of_f)
{
	const double a = 0.8, t0 = 1.0, w = 1.0, dt = 0.001;
	const size_t n = 5001, n0 = 1000, m = 1000;
	qcar_spectrum *sp = make(n, n, dt, QCAR_WINDOW_NONE, 0);
	size_t nb = qcar_spectrum_bins(sp);
	double *x = malloc(n * sizeof *x), *f = malloc(nb * sizeof *f);
	double complex *X = malloc(nb * sizeof *X), *Q = malloc(nb * sizeof *Q);
	unsigned char *mask = malloc(nb);
	sampled_pulse(x, n, n0, m, a);
	qcar_spectrum_execute(sp, x, X);
	qcar_spectrum_frequencies(sp, f);
	cr_assert_eq(qcar_spectrum_pulse(a, t0, w, f, nb, Q), QCAR_OK);
	double worst = 0.0;
	for (size_t k = 1; k < nb; k++) {
		double th = CORE_PI * f[k] * dt;
		double complex ref = Q[k] * (th / sin(th)) * CMPLX(cos(th), sin(th));
		worst = fmax(worst, cabs(X[k] - ref));
	}
	/* Absolute, on the scale A w of the spectrum: rounding of a sum of
	 * 1000 terms through the FFT. */
	cr_expect_leq(worst, 64 * log2((double)n) * DBL_EPSILON * a * w, "worst %g", worst);
	cr_expect(tu_close_rel(creal(X[0]), a * w, 1000 * DBL_EPSILON));

	/* Magnitudes up to 20 Hz, off the nulls: within (pi f dt)^2 / 6 + rounding. */
	cr_assert_eq(qcar_spectrum_mask(X, nb, 0.01, mask, NULL), QCAR_OK);
	qcar_spectrum_error err;
	cr_assert_eq(qcar_spectrum_compare(X, Q, f, mask, nb, 20.0, &err), QCAR_OK);
	double bound = pow(CORE_PI * 20.0 * dt, 2) / 6.0 * 1.01;
	cr_expect_leq(err.max_rel, bound, "%g > %g at %g Hz", err.max_rel, bound, err.f_at_max_hz);
	/* 101 bins up to 20 Hz (df = 1 / 5.001 Hz), the 20 next to the nulls
	 * and 2 more near 19 and 20 Hz below 1 % of the peak. */
	cr_expect_geq(err.n_compared, 75, "%zu", err.n_compared);
	free(x); free(f); free(X); free(Q); free(mask);
	qcar_spectrum_free(sp);
}

Test(spectrum, mask_marks_the_nulls_of_the_pulse)
{
	/* Unit pulse of 1 s: nulls at 1, 2, 3 Hz; bins every 0.05 Hz. */
	const size_t nb = 81;
	double f[81];
	double complex q[81];
	unsigned char mask[81];
	for (size_t k = 0; k < nb; k++)
		f[k] = 0.05 * (double)k;
	qcar_spectrum_pulse(1.0, 0.0, 1.0, f, nb, q);
	size_t count = 99;
	cr_assert_eq(qcar_spectrum_mask(q, nb, 0.05, mask, &count), QCAR_OK);
	/* |sinc(f)| < 0.05 exactly at f = 1, 2, 3, 4 and at 2.95 .. 3.05,
	 * 3.9 .. 4.0 (hand-evaluated: |sin(pi f)| / (pi f) < 0.05). */
	size_t expect = 0;
	for (size_t k = 0; k < nb; k++) {
		double s = fabs(sin(CORE_PI * f[k]) / (CORE_PI * f[k]));
		int m = k > 0 && s < 0.05;
		cr_expect_eq(mask[k], m, "bin %zu (%g Hz)", k, f[k]);
		expect += (size_t)m;
	}
	cr_expect_eq(count, expect);
	cr_expect(mask[20] && mask[40] && mask[60] && mask[80]);
	cr_expect(!mask[0] && !mask[10] && !mask[30]);
	cr_expect_eq(qcar_spectrum_mask(q, nb, 0.0, mask, &count), QCAR_OK);
	cr_expect_eq(count, 0);
}

Test(spectrum, transmissibility_divides_unmasked_bins_only)
{
	double complex y[4] = { 2.0, CMPLX(0, 3), 5.0, 1.0 };
	double complex q[4] = { 1.0, CMPLX(0, 1), 0.0, 2.0 };
	unsigned char mask[4] = { 0, 0, 1, 0 };
	double complex h[4];
	cr_assert_eq(qcar_spectrum_transmissibility(y, q, mask, 4, h), QCAR_OK);
	cr_expect(h[0] == 2.0 && h[1] == 3.0 && h[2] == 0.0 && h[3] == 0.5);
	mask[2] = 0;
	cr_expect_eq(qcar_spectrum_transmissibility(y, q, mask, 4, h), QCAR_ENONFINITE);
	cr_expect_eq(qcar_spectrum_transmissibility(NULL, q, mask, 4, h), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_transmissibility(y, q, mask, 0, h), QCAR_EINVAL);
}

Test(spectrum, compare_reports_the_worst_bin_in_band)
{
	double f[5] = { 0, 1, 2, 3, 4 };
	double complex ref[5] = { 1, 2, 0, 4, 1 };
	double complex x[5] = { 1.1, 2, 7, 3, 100 };
	unsigned char mask[5] = { 0, 0, 0, 1, 0 };
	qcar_spectrum_error e;
	cr_assert_eq(qcar_spectrum_compare(x, ref, f, mask, 5, 3.5, &e), QCAR_OK);
	/* bin 2 has ref 0 (skipped), bin 3 masked, bin 4 out of band. */
	cr_expect_eq(e.n_compared, 2);
	cr_expect_eq(e.bin_at_max, 0);
	cr_expect(tu_close_rel(e.max_rel, 0.1, 4 * DBL_EPSILON));
	cr_assert_eq(qcar_spectrum_compare(x, ref, f, NULL, 5, 10.0, &e), QCAR_OK);
	cr_expect_eq(e.n_compared, 4);
	cr_expect_eq(e.bin_at_max, 4);
	cr_expect_eq(qcar_spectrum_compare(x, ref, f, mask, 5, NAN, &e), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_compare(x, NULL, f, mask, 5, 1.0, &e), QCAR_EINVAL);
}

Test(spectrum, decay_flags_a_record_that_has_not_decayed)
{
	const size_t n = 5001;
	const double dt = 0.001, tau = 0.5;
	double *y = malloc(n * sizeof *y);
	qcar_decay d;
	/* exp(-t / tau) sin(2 pi 3 t): decayed to exp(-10) by t = 5. */
	for (size_t i = 0; i < n; i++) {
		double t = (double)i * dt;
		y[i] = exp(-t / tau) * sin(CORE_TWO_PI * 3.0 * t);
	}
	cr_assert_eq(qcar_spectrum_decay(y, n, dt, QCAR_DECAY_END_FRACTION, tau, &d), QCAR_OK);
	cr_expect_leq(d.end_peak, exp(-4.5 / tau));
	/* The sine peaks within a third of a second. */
	cr_expect_geq(d.end_peak, exp(-(4.5 + 1.0 / 3.0) / tau));
	cr_expect(tu_close_rel(d.tail_estimate, d.end_peak * tau, DBL_EPSILON));
	/* The true tail integral of the envelope, tau exp(-5 / tau), is below
	 * the estimate. */
	cr_expect_geq(d.tail_estimate, tau * exp(-5.0 / tau));
	cr_expect_lt(d.truncation, QCAR_TRUNCATION_TOL);
	/* Ten times slower decay: still about 40 % of the peak at the end. */
	for (size_t i = 0; i < n; i++) {
		double t = (double)i * dt;
		y[i] = exp(-t / (10 * tau)) * sin(CORE_TWO_PI * 3.0 * t);
	}
	cr_assert_eq(qcar_spectrum_decay(y, n, dt, QCAR_DECAY_END_FRACTION, 10 * tau, &d),
	             QCAR_OK);
	cr_expect_gt(d.end_ratio, 0.35);
	cr_expect_gt(d.truncation, QCAR_TRUNCATION_TOL);
	/* A zero signal has nothing to truncate. */
	for (size_t i = 0; i < n; i++)
		y[i] = 0.0;
	cr_assert_eq(qcar_spectrum_decay(y, n, dt, 0.1, tau, &d), QCAR_OK);
	cr_expect(d.peak == 0.0 && d.truncation == 0.0 && d.end_ratio == 0.0);
	free(y);
}

Test(spectrum, window_names)
{
	qcar_window w = QCAR_WINDOW_NONE;
	cr_expect_eq(qcar_window_from_name("hann", &w), QCAR_OK);
	cr_expect_eq(w, QCAR_WINDOW_HANN);
	cr_expect_eq(qcar_window_from_name("none", &w), QCAR_OK);
	cr_expect_eq(w, QCAR_WINDOW_NONE);
	cr_expect_eq(qcar_window_from_name("hamming", &w), QCAR_EINVAL);
	cr_expect_eq(qcar_window_from_name(NULL, &w), QCAR_EINVAL);
	cr_expect_str_eq(qcar_window_name(QCAR_WINDOW_HANN), "hann");
	cr_expect_null(qcar_window_name(QCAR_WINDOW_COUNT));
}

Test(spectrum, bad_arguments_are_refused)
{
	qcar_spectrum *sp = (qcar_spectrum *)&sp;   /* must be reset to NULL */
	cr_expect_eq(qcar_spectrum_alloc(0, 8, 1.0, QCAR_WINDOW_NONE, 0, &sp), QCAR_EINVAL);
	cr_expect_null(sp);
	cr_expect_eq(qcar_spectrum_alloc(8, 7, 1.0, QCAR_WINDOW_NONE, 0, &sp), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_alloc(8, 8, 0.0, QCAR_WINDOW_NONE, 0, &sp), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_alloc(8, 8, NAN, QCAR_WINDOW_NONE, 0, &sp), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_alloc(8, 8, INFINITY, QCAR_WINDOW_NONE, 0, &sp), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_alloc(8, 8, 1.0, QCAR_WINDOW_COUNT, 0, &sp), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_alloc(8, 8, 1.0, QCAR_WINDOW_NONE, 2u, &sp), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_alloc(8, 8, 1.0, QCAR_WINDOW_NONE, 0, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_alloc(8, QCAR_SPECTRUM_MAX_LENGTH + 1, 1.0, QCAR_WINDOW_NONE,
	                                 0, &sp), QCAR_ERANGE);
	cr_expect_null(sp);

	sp = make(8, 8, 1.0, QCAR_WINDOW_NONE, 0);
	double x[8] = { 0 }, f[5];
	double complex X[5];
	cr_expect_eq(qcar_spectrum_execute(sp, NULL, X), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_execute(sp, x, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_execute(NULL, x, X), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_frequencies(sp, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_frequencies(NULL, f), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_bins(NULL), 0);
	cr_expect_eq(qcar_spectrum_df_hz(NULL), 0.0);
	qcar_spectrum_free(sp);
	qcar_spectrum_free(NULL);

	double complex q[2];
	double fr[2] = { 0.0, NAN };
	cr_expect_eq(qcar_spectrum_pulse(1.0, 0.0, 0.0, fr, 1, q), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_pulse(1.0, 0.0, -1.0, fr, 1, q), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_pulse(NAN, 0.0, 1.0, fr, 1, q), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_pulse(1.0, INFINITY, 1.0, fr, 1, q), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_pulse(1.0, 0.0, 1.0, fr, 2, q), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_pulse(1.0, 0.0, 1.0, NULL, 1, q), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_pulse(1.0, 0.0, 1.0, NULL, 0, NULL), QCAR_OK);

	unsigned char m[2];
	cr_expect_eq(qcar_spectrum_mask(q, 1, -0.1, m, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_mask(q, 1, 1.5, m, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_mask(q, 1, NAN, m, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_mask(q, 0, 0.1, m, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_mask(NULL, 1, 0.1, m, NULL), QCAR_EINVAL);

	qcar_decay d;
	cr_expect_eq(qcar_spectrum_decay(x, 8, 1.0, 0.0, 1.0, &d), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_decay(x, 8, 1.0, 1.5, 1.0, &d), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_decay(x, 8, 1.0, 0.1, -1.0, &d), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_decay(x, 8, 1.0, 0.1, INFINITY, &d), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_decay(x, 8, 0.0, 0.1, 1.0, &d), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_decay(x, 0, 1.0, 0.1, 1.0, &d), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_decay(NULL, 8, 1.0, 0.1, 1.0, &d), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_decay(x, 8, 1.0, 0.1, 1.0, NULL), QCAR_EINVAL);
}

/* ---- The split of the record's error, on the simulated pulse response ---- */

typedef struct record {
	qcar_sim_plan plan;
	size_t n;
	double *q, *y, *body;
} record;

static void simulate(record *r, const qcar_vehicle *v, double dt, double duration)
{
	qcar_model model;
	cr_assert_eq(qcar_model_init(&model, v), QCAR_OK);
	qcar_input in = qcar_input_paper();
	cr_assert_eq(qcar_sim_plan_init(&r->plan, &model, &in, dt, duration, NULL), QCAR_OK);
	r->n = qcar_sim_plan_samples(&r->plan);
	r->q = malloc(r->n * sizeof *r->q);
	r->y = malloc(r->n * QCAR_SIG_COUNT * sizeof *r->y);
	r->body = malloc(r->n * sizeof *r->body);
	cr_assert_eq(qcar_sim_plan_run(&r->plan, r->q, r->y), QCAR_OK);
	for (size_t k = 0; k < r->n; k++)
		r->body[k] = r->y[k * QCAR_SIG_COUNT + QCAR_SIG_BODY];
}

static void record_free(record *r)
{
	free(r->q);
	free(r->y);
	free(r->body);
}

/* dt DFT(y) = H_d Qs - T holds to rounding, padded or not, decayed or not. */
static void check_split(const qcar_vehicle *v, double duration, size_t pad, double *trunc_rel)
{
	record r;
	simulate(&r, v, 0.001, duration);
	qcar_spectrum *sp = make(r.n, pad * r.n, 0.001, QCAR_WINDOW_NONE, 0);
	size_t nb = qcar_spectrum_bins(sp);
	double *f = malloc(nb * sizeof *f);
	double complex *X = malloc(nb * sizeof *X), *Qs = malloc(nb * sizeof *Qs),
	               *Hd = malloc(nb * sizeof *Hd), *T = malloc(nb * sizeof *T);
	qcar_spectrum_frequencies(sp, f);
	qcar_spectrum_execute(sp, r.body, X);
	qcar_spectrum_execute(sp, r.q, Qs);
	cr_assert_eq(qcar_spectrum_discrete_frf(&r.plan.disc, QCAR_SIG_BODY, f, nb, Hd), QCAR_OK);
	const double *x_last = r.y + (r.n - 1) * QCAR_SIG_COUNT;
	cr_assert_eq(qcar_spectrum_tail(&r.plan.disc, QCAR_SIG_BODY, x_last, r.n - 1, f, nb, T),
	             QCAR_OK);
	double worst = 0.0, scale = 0.0, tmax = 0.0;
	for (size_t k = 0; k < nb; k++) {
		worst = fmax(worst, cabs(X[k] - (Hd[k] * Qs[k] - T[k])));
		scale = fmax(scale, cabs(X[k]));
		tmax = fmax(tmax, cabs(T[k]));
	}
	/* The recursion's rounding over n steps, about n eps relative. */
	double tol = 4.0 * (double)r.n * DBL_EPSILON;
	cr_expect_leq(worst / scale, tol, "duration %g pad %zu: %g", duration, pad, worst / scale);
	*trunc_rel = tmax / scale;
	free(f); free(X); free(Qs); free(Hd); free(T);
	qcar_spectrum_free(sp);
	record_free(&r);
}

Test(spectrum, record_spectrum_splits_into_sampling_and_truncation_exactly)
{
	qcar_vehicle v = qcar_vehicle_table1();
	double t1, t2, t3;
	check_split(&v, 5.0, 1, &t1);
	check_split(&v, 5.0, 4, &t2);
	/* Lightly damped: the record is far from decayed, T is large. */
	v.damping_ns_m = 100.0;
	check_split(&v, 5.0, 1, &t3);
	cr_expect_lt(t1, 1e-2, "%g", t1);
	cr_expect_gt(t3, 0.3, "%g", t3);
}

/* The sampled response is y(k dt) exactly, so by Poisson's formula
 * H_d Qs - H Q = sum_{m != 0} Y(f + m / dt): images of |Y| ~ |H(1 kHz) Q(1 kHz)|,
 * about 1e-11 m s against |Y| > 1e-5 m s on the unmasked bins below 20 Hz.
 * Bound stated: 1e-6 relative, against the hand-derived closed form. */
Test(spectrum, discrete_transmissibility_times_sampled_pulse_matches_h_q)
{
	qcar_vehicle v = qcar_vehicle_table1();
	record r;
	simulate(&r, &v, 0.001, 5.0);
	qcar_spectrum *sp = make(r.n, r.n, 0.001, QCAR_WINDOW_NONE, 0);
	size_t nb = qcar_spectrum_bins(sp);
	double *f = malloc(nb * sizeof *f);
	double complex *Qs = malloc(nb * sizeof *Qs), *Q = malloc(nb * sizeof *Q),
	               *Hd = malloc(nb * sizeof *Hd), *H = malloc(nb * sizeof *H);
	unsigned char *mask = malloc(nb);
	qcar_spectrum_frequencies(sp, f);
	qcar_spectrum_execute(sp, r.q, Qs);
	qcar_spectrum_pulse(0.8, 1.0, 1.0, f, nb, Q);
	qcar_spectrum_mask(Qs, nb, 0.01, mask, NULL);
	cr_assert_eq(qcar_spectrum_discrete_frf(&r.plan.disc, QCAR_SIG_BODY, f, nb, Hd), QCAR_OK);
	cr_assert_eq(qcar_freq_closed(&r.plan.model, QCAR_SIG_BODY, f, nb, H), QCAR_OK);
	double worst = 0.0;
	for (size_t k = 0; k < nb && f[k] <= 20.0; k++) {
		if (mask[k])
			continue;
		double complex y = H[k] * Q[k];
		worst = fmax(worst, cabs(Hd[k] * Qs[k] - y) / cabs(y));
	}
	cr_expect_leq(worst, 1e-6, "%g", worst);
	free(f); free(Qs); free(Q); free(Hd); free(H); free(mask);
	qcar_spectrum_free(sp);
	record_free(&r);
}

Test(spectrum, split_refuses_bad_arguments)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model model;
	qcar_model_init(&model, &v);
	qcar_discrete dz, df;
	cr_assert_eq(qcar_discrete_init(&dz, &model, 0.001, QCAR_HOLD_ZERO), QCAR_OK);
	cr_assert_eq(qcar_discrete_init(&df, &model, 0.001, QCAR_HOLD_FIRST), QCAR_OK);
	double f[2] = { 1.0, NAN }, x[QCAR_NSTATE] = { 0 };
	double complex h[2];
	cr_expect_eq(qcar_spectrum_discrete_frf(&df, QCAR_SIG_BODY, f, 1, h), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_discrete_frf(&dz, QCAR_SIG_COUNT, f, 1, h), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_discrete_frf(&dz, QCAR_SIG_BODY, f, 2, h), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_discrete_frf(NULL, QCAR_SIG_BODY, f, 1, h), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_discrete_frf(&dz, QCAR_SIG_BODY, f, 1, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_tail(&dz, QCAR_SIG_BODY, NULL, 10, f, 1, h), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_tail(&df, QCAR_SIG_BODY, x, 10, f, 1, h), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_tail(&dz, QCAR_SIG_BODY, x, 10, f, 2, h), QCAR_EINVAL);
	/* The two signals' split at once: the same refusals, and the same
	 * failure where z is an eigenvalue of Phi (Phi = I at f = 0). */
	double f0 = 0.0, bad = NAN;
	double complex t1, *hp = h, *tp = &t1;
	qcar_signal body = QCAR_SIG_BODY, none = QCAR_SIG_COUNT;
	qcar_discrete di = dz;
	for (int i = 0; i < QCAR_NSTATE; i++)
		for (int j = 0; j < QCAR_NSTATE; j++)
			di.phi[i][j] = i == j;
	cr_expect_eq(qcar_spectrum_discrete_frf(&di, body, &f0, 1, h), QCAR_ELAPACK);
	cr_expect_eq(qcar_spectrum_discrete_split(&di, x, 10, &f0, 1, &body, 1, &hp, &tp),
	             QCAR_ELAPACK);
	cr_expect_eq(qcar_spectrum_discrete_split(&df, x, 10, &f0, 1, &body, 1, &hp, &tp),
	             QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_discrete_split(&dz, x, 10, &bad, 1, &body, 1, &hp, &tp),
	             QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_discrete_split(&dz, x, 10, &f0, 1, &none, 1, &hp, &tp),
	             QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_discrete_split(&dz, NULL, 10, &f0, 1, &body, 1, &hp, &tp),
	             QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_discrete_split(&dz, x, 10, &f0, 1, &body, 1, NULL, &tp),
	             QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_discrete_split(NULL, x, 10, &f0, 1, &body, 1, &hp, &tp),
	             QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_discrete_split(&dz, x, 10, &f0, 1, &body, 0, NULL, NULL),
	             QCAR_OK, "no signal: nothing to do");
}

/* Both signals' H_d and T from one solve per frequency are the separate
 * functions' values bit for bit (each column of a zgesv is solved on its
 * own), for a decayed and an undecayed record.  Its refusals are tested
 * with theirs below. */
Test(spectrum, split_of_two_signals_is_the_separate_functions_bit_for_bit)
{
	const double damping[] = { 1520.0, 100.0 };
	for (int c = 0; c < 2; c++) {
		qcar_vehicle v = qcar_vehicle_table1();
		v.damping_ns_m = damping[c];
		record r;
		simulate(&r, &v, 0.001, 5.0);
		const size_t nb = 300;
		double f[300];
		for (size_t k = 0; k < nb; k++)
			f[k] = 0.05 * (double)k + 0.01;
		const qcar_signal sig[2] = { QCAR_SIG_WHEEL, QCAR_SIG_BODY };
		double complex h[2][300], t[2][300], h1[300], t1[300];
		double complex *hp[2] = { h[0], h[1] }, *tp[2] = { t[0], t[1] };
		const double *x_last = r.y + (r.n - 1) * QCAR_SIG_COUNT;
		cr_assert_eq(qcar_spectrum_discrete_split(&r.plan.disc, x_last, r.n - 1, f, nb, sig, 2,
		                                          hp, tp), QCAR_OK);
		for (int s = 0; s < 2; s++) {
			cr_assert_eq(qcar_spectrum_discrete_frf(&r.plan.disc, sig[s], f, nb, h1), QCAR_OK);
			cr_assert_eq(qcar_spectrum_tail(&r.plan.disc, sig[s], x_last, r.n - 1, f, nb, t1),
			             QCAR_OK);
			cr_expect(memcmp(h[s], h1, sizeof h1) == 0, "C %g signal %d: H_d", damping[c], s);
			cr_expect(memcmp(t[s], t1, sizeof t1) == 0, "C %g signal %d: T", damping[c], s);
		}
		record_free(&r);
	}
}

/* The split c2r against a direct sum in long double (small lengths, m
 * prime, square and composite) and against FFTW's own c2r at the default
 * road record's length: within a multiple of DBL_EPSILON of the largest
 * sample that grows like log n (the rounding of a transform's stages). */
static double split_error(size_t n, int direct)
{
	const size_t h = n / 2 + 1;
	double complex *x = core_fftw_alloc_complex(h), *x2 = core_fftw_alloc_complex(h);
	double *q = core_fftw_alloc_real(n), *ref = core_fftw_alloc_real(n);
	cr_assert(x && x2 && q && ref);
	uint64_t s = 0x9E3779B97F4A7C15u + n;
	for (size_t k = 0; k < h; k++)
		x[k] = x2[k] = CMPLX(uniform(&s), uniform(&s));
	if (direct) {
		for (size_t j = 0; j < n; j++) {
			long double sum = creal(x[0]) + ((j % 2) ? -1.0L : 1.0L) * creal(x[n / 2]);
			for (size_t k = 1; k < n / 2; k++) {
				const long double a = 2.0L * 3.141592653589793238462643383279503L *
				                      (long double)((j * k) % n) / (long double)n;
				sum += 2.0L * (creal(x[k]) * cosl(a) - cimag(x[k]) * sinl(a));
			}
			ref[j] = (double)sum;
		}
	} else {
		core_fftw_plan *p = NULL;
		cr_assert_eq(core_fftw_c2r_plan(n, x2, ref, &p), QCAR_OK);
		core_fftw_c2r_execute(p, x2, ref);
		core_fftw_destroy(p);
	}
	cr_assert_eq(core_fftw_c2r_split(n, x, q), QCAR_OK, "n = %zu", n);
	double worst = 0.0, scale = 0.0;
	for (size_t j = 0; j < n; j++) {
		worst = fmax(worst, fabs(q[j] - ref[j]));
		scale = fmax(scale, fabs(ref[j]));
	}
	core_fftw_free(x);
	core_fftw_free(x2);
	core_fftw_free(q);
	core_fftw_free(ref);
	return worst / (scale * DBL_EPSILON);
}

Test(spectrum, split_c2r_agrees_with_the_direct_sum_and_with_fftw)
{
	/* m = 2, 7 (prime: one transform of m), 9 (square), 210, 2^11 */
	static const size_t direct[] = { 4, 14, 18, 420, 4096 };
	for (size_t i = 0; i < sizeof direct / sizeof direct[0]; i++) {
		const double e = split_error(direct[i], 1);
		cr_assert(e <= 16.0, "n = %zu: error %.3g eps of the largest sample", direct[i], e);
	}
	const double e = split_error(600250, 0);
	cr_assert(e <= 32.0, "n = 600250: %.3g eps of the largest sample from FFTW's c2r", e);
}

Test(spectrum, split_c2r_refuses_odd_and_short_lengths)
{
	double complex x[4] = { 0 };
	double q[6];
	cr_assert_eq(core_fftw_c2r_split(2, x, q), QCAR_EINVAL);
	cr_assert_eq(core_fftw_c2r_split(5, x, q), QCAR_EINVAL);
	cr_assert_eq(core_fftw_c2r_split(6, NULL, q), QCAR_EINVAL);
	cr_assert_eq(core_fftw_c2r_split(6, x, NULL), QCAR_EINVAL);
}
