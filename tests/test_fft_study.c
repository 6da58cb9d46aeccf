/* test_fft_study.c - the spectrum study of qcar fft as a library call: its
 * bins and spectra against closed forms, the modes it reads against the
 * peaks of the transmissibility written out here, the error split, the
 * decay verdict, and every refusal with the field it names. */
#include <criterion/criterion.h>

#include <complex.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "qcar.h"

#define EPS DBL_EPSILON
#define PI 3.14159265358979323846

static qcar_vehicle table1(void)
{
	return qcar_vehicle_table1();
}

/* |z2/q| and |z1/q| of equation (1) at f, from the two-mass equations
 * solved by hand (not through the library). */
static void transmissibility(const qcar_vehicle *v, double f, double *body, double *wheel)
{
	const double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg, k = v->spring_n_m;
	const double c = v->damping_ns_m, kt = v->tire_n_m;
	double complex s = I * 2.0 * PI * f;
	double complex den = m1 * m2 * s * s * s * s + (m1 + m2) * c * s * s * s +
	                     (m1 * k + m2 * (k + kt)) * s * s + kt * c * s + k * kt;
	*body = cabs((c * s + k) * kt / den);
	*wheel = cabs(kt * (m2 * s * s + c * s + k) / den);
}

/* Frequency of the largest |H| of a mass over [lo, hi], on a 1e-5 Hz grid. */
static double peak_hz(const qcar_vehicle *v, int of_body, double lo, double hi)
{
	double best = 0.0, at = lo;
	for (double f = lo; f <= hi; f += 1e-5) {
		double b, w;
		transmissibility(v, f, &b, &w);
		double m = of_body ? b : w;
		if (m > best) {
			best = m;
			at = f;
		}
	}
	return at;
}

static qcar_fft_result run_default(void)
{
	qcar_vehicle v = table1();
	qcar_fft_options o = qcar_fft_options_default();
	qcar_fft_result r;
	qcar_error err;
	cr_assert_eq(qcar_fft_study(&v, &o, &r, &err), QCAR_OK, "%s: %s",
	             err.field ? err.field : "-", err.message);
	return r;
}

Test(fft_study, defaults_are_the_paper_pulse_and_the_named_constants)
{
	qcar_fft_options o = qcar_fft_options_default();
	qcar_input paper = qcar_input_paper();
	cr_expect_eq(o.input.kind, QCAR_INPUT_PULSE);
	cr_expect_eq(o.input.amplitude_m, paper.amplitude_m);
	cr_expect_eq(o.input.start_s, paper.start_s);
	cr_expect_eq(o.input.width_s, paper.width_s);
	cr_expect_eq(o.duration_s, QCAR_PULSE_DEFAULT_DURATION_S);
	cr_expect_eq(o.dt_s, QCAR_PULSE_DEFAULT_DT_S);
	cr_expect_eq(o.pad, 1);
	cr_expect_eq(o.window, QCAR_WINDOW_NONE);
	cr_expect_eq(o.band_hz, QCAR_FFT_DEFAULT_BAND_HZ);
	cr_expect_eq(o.mask, QCAR_FFT_DEFAULT_MASK);
	cr_expect_eq(o.measure, 0);
}

Test(fft_study, bins_and_the_spectrum_at_zero_frequency)
{
	qcar_fft_result r = run_default();
	cr_expect_eq(r.n_samples, 5001);
	cr_expect_eq(r.n_fft, 5001);
	cr_expect_eq(r.n_bins, 2501);
	cr_expect(fabs(r.df_hz - 1.0 / (5001 * 0.001)) <= 4 * EPS * r.df_hz);
	for (size_t k = 0; k < r.n_bins; k += 250)
		cr_expect(fabs(r.f_hz[k] - (double)k * r.df_hz) <= 8 * EPS * r.f_hz[k]);
	/* X(0) = dt sum q = 1000 samples of 0.8 m at 1 ms = A w, the
	 * analytic Q(0). */
	cr_expect(fabs(creal(r.q_fft[0]) - 0.8) <= 1000 * EPS, "%.17g", creal(r.q_fft[0]));
	cr_expect(fabs(creal(r.q_analytic[0]) - 0.8) <= 4 * EPS);
	cr_expect(fabs(r.q_peak - 0.8) <= 1000 * EPS);
	/* The static gain of both masses is 1. */
	cr_expect(fabs(cabs(r.h_body[0]) - 1.0) <= 16 * EPS);
	cr_expect(fabs(cabs(r.h_wheel[0]) - 1.0) <= 16 * EPS);
	/* The pulse's nulls at multiples of 1/width = 1 Hz are masked: bin 5
	 * is 0.9998 Hz; f = 0 is not. */
	cr_expect_eq(r.masked[5], 1);
	cr_expect_eq(r.masked[0], 0);
	size_t masked = 0, band = 0;
	for (size_t k = 0; k < r.n_bins; k++) {
		masked += r.masked[k];
		band += r.f_hz[k] <= r.options.band_hz;
	}
	cr_expect_eq(masked, r.n_masked);
	cr_expect_eq(band, r.n_band);
	qcar_fft_result_free(&r);
}

Test(fft_study, transmissibility_is_the_ratio_of_the_spectra)
{
	qcar_fft_result r = run_default();
	for (size_t k = 0; k < r.n_bins; k++) {
		if (r.masked[k]) {
			cr_expect_eq(r.body_frf[k], 0.0);
			continue;
		}
		double complex y = r.body_frf[k] * r.q_fft[k];
		cr_expect(cabs(y - r.body_fft[k]) <= 8 * EPS * cabs(r.body_fft[k]) + 1e-300, "bin %zu",
		          k);
		y = r.wheel_frf[k] * r.q_fft[k];
		cr_expect(cabs(y - r.wheel_fft[k]) <= 8 * EPS * cabs(r.wheel_fft[k]) + 1e-300,
		          "bin %zu", k);
	}
	qcar_fft_result_free(&r);
}

Test(fft_study, modes_are_read_at_the_peaks_of_the_transmissibility)
{
	qcar_fft_result r = run_default();
	qcar_vehicle v = table1();
	cr_assert_eq(r.n_found, 2);
	cr_expect_eq(r.found[0].label, QCAR_MODE_BODY);
	cr_expect_eq(r.found[1].label, QCAR_MODE_WHEEL_HOP);
	/* The interpolated peak lies within half a bin of the true maximum of
	 * |H| (1.213 Hz for the body, 10.06 Hz for the wheel). */
	double body = peak_hz(&v, 1, 0.3, 3.0), wheel = peak_hz(&v, 0, 5.0, 20.0);
	cr_expect(fabs(r.found[0].peak.f_hz - body) <= 0.5 * r.df_hz, "body %g vs %g",
	          r.found[0].peak.f_hz, body);
	cr_expect(fabs(r.found[1].peak.f_hz - wheel) <= 0.5 * r.df_hz, "wheel %g vs %g",
	          r.found[1].peak.f_hz, wheel);
	qcar_fft_result_free(&r);
}

Test(fft_study, error_split_and_what_limits_it)
{
	qcar_fft_result r = run_default();
	/* The road record ends at 0: nothing of it is cut off. */
	cr_expect_eq(r.truncation_rel[QCAR_FFT_ROAD], 0.0);
	cr_expect_eq(r.limit[QCAR_FFT_ROAD], QCAR_FFT_LIMIT_SAMPLING);
	/* The body's tail after 5 s dominates its difference (the bound qcar
	 * paper holds it to is 5 %). */
	cr_expect_eq(r.limit[QCAR_FFT_BODY], QCAR_FFT_LIMIT_TRUNCATION);
	cr_expect_lt(r.agreement[QCAR_FFT_BODY].max_rel, 0.05);
	for (int s = 0; s < QCAR_FFT_RECORDS; s++) {
		cr_expect_eq(r.window_rel[s], 0.0);
		cr_expect_gt(r.agreement[s].n_compared, 0);
		/* The parts bound the whole (triangle inequality), to rounding. */
		cr_expect(r.agreement[s].max_rel <=
		          (r.sampling_rel[s] + r.truncation_rel[s]) * (1 + 1e-9) + 1e-9, "%d", s);
	}
	cr_expect_eq(r.truncated, 0);
	qcar_fft_result_free(&r);

	qcar_vehicle v = table1();
	qcar_fft_options o = qcar_fft_options_default();
	o.window = QCAR_WINDOW_HANN;
	cr_assert_eq(qcar_fft_study(&v, &o, &r, NULL), QCAR_OK);
	for (int s = 0; s < QCAR_FFT_RECORDS; s++)
		cr_expect_gt(r.window_rel[s], 0.0);
	cr_expect_eq(r.limit[QCAR_FFT_ROAD], QCAR_FFT_LIMIT_WINDOW);
	qcar_fft_result_free(&r);
}

Test(fft_study, a_short_record_is_flagged_truncated)
{
	/* The body's slowest time constant is 0.51 s: half a second after the
	 * pulse it has not decayed. */
	qcar_vehicle v = table1();
	qcar_fft_options o = qcar_fft_options_default();
	o.duration_s = 2.5;
	qcar_fft_result r;
	cr_assert_eq(qcar_fft_study(&v, &o, &r, NULL), QCAR_OK);
	cr_expect_eq(r.truncated, 1);
	cr_expect_gt(r.decay[QCAR_FFT_BODY].truncation, QCAR_TRUNCATION_TOL);
	cr_expect(fabs(r.tau_slow_s - 0.5079) < 1e-4, "%g", r.tau_slow_s);
	qcar_fft_result_free(&r);
}

Test(fft_study, names)
{
	cr_expect_str_eq(qcar_fft_record_name(QCAR_FFT_ROAD), "q");
	cr_expect_str_eq(qcar_fft_record_name(QCAR_FFT_WHEEL), "wheel");
	cr_expect_null(qcar_fft_record_name(QCAR_FFT_RECORDS));
	cr_expect_str_eq(qcar_fft_limit_name(QCAR_FFT_LIMIT_TRUNCATION),
	                 "truncation (record too short)");
	cr_expect_null(qcar_fft_limit_name((qcar_fft_limit)7));
}

/* o is refused with st, err naming field, and result left empty. */
static void expect_refused(const qcar_vehicle *v, const qcar_fft_options *o, qcar_status st,
                           const char *field)
{
	qcar_fft_result r;
	qcar_error err;
	cr_expect_eq(qcar_fft_study(v, o, &r, &err), st, "%s", field);
	cr_expect(err.field && strcmp(err.field, field) == 0, "want %s, got %s", field,
	          err.field ? err.field : "NULL");
	cr_expect_gt(strlen(err.message), 0, "%s: no message", field);
	cr_expect(r.f_hz == NULL && r.n_bins == 0, "%s: arrays left", field);
	qcar_fft_result_free(&r);
}

Test(fft_study, every_refusal_names_its_field)
{
	qcar_vehicle v = table1();
	qcar_fft_options d = qcar_fft_options_default(), o;
	o = d; o.input.kind = QCAR_INPUT_STEP;  expect_refused(&v, &o, QCAR_EINVAL, "kind");
	o = d; o.input.amplitude_m = 0.0;       expect_refused(&v, &o, QCAR_EINVAL, "amplitude");
	o = d; o.pad = 0;                       expect_refused(&v, &o, QCAR_EINVAL, "pad");
	o = d; o.pad = QCAR_FFT_MAX_PAD + 1;    expect_refused(&v, &o, QCAR_EINVAL, "pad");
	o = d; o.window = QCAR_WINDOW_COUNT;    expect_refused(&v, &o, QCAR_EINVAL, "window");
	o = d; o.band_hz = 0.0;                 expect_refused(&v, &o, QCAR_EINVAL, "band");
	o = d; o.band_hz = NAN;                 expect_refused(&v, &o, QCAR_EINVAL, "band");
	o = d; o.mask = 1.0;                    expect_refused(&v, &o, QCAR_EINVAL, "mask");
	o = d; o.mask = -0.1;                   expect_refused(&v, &o, QCAR_EINVAL, "mask");
	o = d; o.dt_s = 10.0;                   expect_refused(&v, &o, QCAR_EINVAL, "dt");
	o = d; o.input.start_s = 5.0;           expect_refused(&v, &o, QCAR_EINVAL, "start");
	o = d; o.input.width_s = 10.0;          expect_refused(&v, &o, QCAR_ERANGE, "width");
	o = d; o.dt_s = 1e-9;                   expect_refused(&v, &o, QCAR_ERANGE, "duration");
	/* The transform's limits: 5000001 samples, then 5001 x 1000 points. */
	o = d; o.dt_s = 1e-6;                   expect_refused(&v, &o, QCAR_ERANGE, "dt");
	o = d; o.pad = 1000;                    expect_refused(&v, &o, QCAR_ERANGE, "pad");
	qcar_error err;
	qcar_fft_result r;
	cr_expect_eq(qcar_fft_study(&v, &o, &r, &err), QCAR_ERANGE);
	cr_expect_str_eq(err.message, "5001 samples x 1000 exceed the limit of 4194304 points "
	                              "(about 0.4 GB)");
	qcar_vehicle bad = v;
	bad.tire_n_m = 0.0;
	expect_refused(&bad, &d, QCAR_ETIRE, "vehicle");
	cr_expect_eq(qcar_fft_study(NULL, &d, &r, &err), QCAR_EINVAL);
	cr_expect_null(err.field);
	cr_expect_eq(qcar_fft_study(&v, NULL, &r, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_fft_study(&v, &d, NULL, NULL), QCAR_EINVAL);
	qcar_fft_result_free(NULL);
}

/* A peak is the mode nearest it in frequency, labelled as qcar modes
 * labels it: with m1 = 500 kg and m2 = 50 kg the only peak (3.0 Hz, read
 * off |H_body|) is the wheel-hop mode (fd 3.0018 Hz, zeta 0.0453), not the
 * heavily damped body mode at 3.37 Hz. */
Test(fft_study, peaks_are_paired_with_the_nearest_mode, .timeout = 60)
{
	qcar_vehicle v = table1();
	v.wheel_mass_kg = 500.0;
	v.body_mass_kg = 50.0;
	v.spring_n_m = 20000.0;
	v.damping_ns_m = 1000.0;
	v.tire_n_m = 200000.0;
	qcar_fft_options o = qcar_fft_options_default();
	o.duration_s = 30.0;
	qcar_fft_result r;
	qcar_error err;
	cr_assert_eq(qcar_fft_study(&v, &o, &r, &err), QCAR_OK, "%s", err.message);
	cr_assert_eq(r.n_found, 1);
	const qcar_pole *p = qcar_modes_nearest(&r.modes, r.found[0].peak.f_hz);
	cr_assert_not_null(p);
	cr_expect_eq(r.found[0].label, QCAR_MODE_WHEEL_HOP);
	cr_expect_eq(p->label, QCAR_MODE_WHEEL_HOP);
	cr_expect(fabs(r.found[0].peak.zeta - p->zeta) <= 0.05 * p->zeta, "zeta %g vs %g",
	          r.found[0].peak.zeta, p->zeta);
	qcar_fft_result_free(&r);
}
