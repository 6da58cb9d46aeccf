/* test_bode.c - the frequency-response study (qcar_bode_study): its rows
 * against a direct solve of equation (1), the row order, the cross-check
 * figures against a recomputation, the peaks and modes against the calls
 * they come from, the undamped-pole guard at its stated bound, and every
 * error it reports from its arguments. */
#include <criterion/criterion.h>
#include <complex.h>
#include <float.h>
#include <math.h>

#include "qcar.h"
#include "testutil.h"   /* CMPLX for clang */

#define TWO_PI (2.0 * 3.14159265358979323846)
#define EPS DBL_EPSILON

static qcar_bode_options all_outputs(size_t points)
{
	qcar_bode_options o = qcar_bode_defaults();
	o.points = points;
	o.n_outputs = QCAR_SIG_COUNT;
	for (int s = 0; s < QCAR_SIG_COUNT; s++)
		o.outputs[s] = (qcar_signal)s;
	return o;
}

/* The undamped natural frequencies of v, ascending: roots in w^2 of
 * m1 m2 u^2 - (m1 K + m2 K + m2 Kt) u + K Kt. */
static void undamped_hz(const qcar_vehicle *v, double fn[2])
{
	const double a = v->wheel_mass_kg * v->body_mass_kg;
	const double b = -(v->wheel_mass_kg * v->spring_n_m + v->body_mass_kg * v->spring_n_m +
	                   v->body_mass_kg * v->tire_n_m);
	const double c = v->spring_n_m * v->tire_n_m;
	const double u_hi = (-b + sqrt(b * b - 4.0 * a * c)) / (2.0 * a), u_lo = c / (a * u_hi);
	fn[0] = sqrt(u_lo) / TWO_PI;
	fn[1] = sqrt(u_hi) / TWO_PI;
}

Test(bode_study, defaults_are_those_of_qcar_bode)
{
	qcar_bode_options o = qcar_bode_defaults();
	cr_assert_eq(o.fmin_hz, 0.1);
	cr_assert_eq(o.fmax_hz, 100.0);
	cr_assert_eq(o.points, 1000);
	cr_assert_eq(o.n_outputs, 2);
	cr_assert_eq(o.outputs[0], QCAR_SIG_BODY);
	cr_assert_eq(o.outputs[1], QCAR_SIG_WHEEL);
	cr_assert_null(o.freq_hz);
	cr_assert_eq(o.n_freq, 0);
	cr_assert(o.find_peaks);
}

/* Every output, three dampings: |H| and dB against the direct solve, the
 * phase equal to its principal value modulo 360, continuous from row to
 * row, starting near 0, 90 or 180 degrees by the output's kind (0.01 Hz:
 * within the first-order term w C / K of the stiffest damping, 6 deg). */
Test(bode_study, rows_match_equation_1)
{
	const double cs[] = { 1520.0, 150.0, 40000.0 };
	const double start_deg[QCAR_SIG_COUNT] = { 0, 0, 90, 90, 180, 180, 0, 0 };
	for (int ci = 0; ci < 3; ci++) {
		qcar_vehicle v = qcar_vehicle_table1();
		v.damping_ns_m = cs[ci];
		qcar_bode_options o = all_outputs(400);
		o.fmin_hz = 0.01;
		qcar_bode_result r;
		qcar_error err;
		cr_assert_eq(qcar_bode_study(&v, &o, &r, &err), QCAR_OK, "%s", err.message);
		cr_assert_eq(r.n, 400);
		cr_assert_eq(r.f_hz[0], 0.01);
		cr_assert_eq(r.f_hz[399], 100.0);
		for (size_t k = 0; k < r.n_outputs; k++) {
			const qcar_signal s = r.outputs[k];
			cr_assert_eq(s, (qcar_signal)k);
			for (size_t i = 0; i < r.n; i++) {
				double scale;
				const double complex h = tu_freq_direct(&v, s, r.f_hz[i], &scale);
				const double mag = r.mag[k * r.n + i], db = r.db[k * r.n + i];
				const double ph = r.phase_deg[k * r.n + i];
				cr_assert(fabs(mag - cabs(h)) <= 1e-12 * scale, "C %g %s %g: %g vs %g",
				          cs[ci], qcar_signal_name(s), r.f_hz[i], mag, cabs(h));
				cr_assert(fabs(db - 20.0 * log10(mag)) <= 64 * EPS * fmax(1.0, fabs(db)));
				const double p = carg(h) * 180.0 / 3.14159265358979323846;
				cr_assert(fabs(remainder(ph - p, 360.0)) < 1e-9, "%s %g: %g vs %g",
				          qcar_signal_name(s), r.f_hz[i], ph, p);
				if (i > 0)
					cr_assert(fabs(ph - r.phase_deg[k * r.n + i - 1]) < 90.0);
			}
			cr_assert(fabs(r.phase_deg[k * r.n] - start_deg[k]) < 10.0, "%s starts at %g",
			          qcar_signal_name(s), r.phase_deg[k * r.n]);
		}
		qcar_bode_result_free(&r);
		cr_assert_null(r.f_hz);
	}
}

/* Explicit frequencies: the rows in the order given, the plot order
 * ascending with ties by index, the peaks still from the grid. */
Test(bode_study, explicit_frequencies_keep_their_order)
{
	qcar_vehicle v = qcar_vehicle_table1();
	const double f[5] = { 10.0, 0.5, 3.0, 0.5, 1e-6 };
	qcar_bode_options o = qcar_bode_defaults();
	o.freq_hz = f;
	o.n_freq = 5;
	qcar_bode_result r, g;
	cr_assert_eq(qcar_bode_study(&v, &o, &r, NULL), QCAR_OK);
	o.freq_hz = NULL;
	o.n_freq = 0;
	cr_assert_eq(qcar_bode_study(&v, &o, &g, NULL), QCAR_OK);
	cr_assert_eq(r.n, 5);
	const size_t want[5] = { 4, 1, 3, 2, 0 };
	for (size_t i = 0; i < 5; i++) {
		cr_assert_eq(r.f_hz[i], f[i]);
		cr_assert_eq(r.order[i], want[i], "order[%zu] = %zu", i, r.order[i]);
		cr_assert_eq(g.order[i], i);
	}
	for (size_t k = 0; k < 2; k++) {
		cr_assert_eq(r.n_peaks[k], g.n_peaks[k]);
		for (size_t j = 0; j < r.n_peaks[k]; j++)
			cr_assert_eq(r.peaks[k][j].f_hz, g.peaks[k][j].f_hz);
	}
	qcar_bode_result_free(&r);
	qcar_bode_result_free(&g);
}

/* max_rel: the largest |dH| / max(|H_closed|, |H_ss|) over the rows,
 * recomputed here from the two paths; Table 1 keeps it below 1e-11
 * (doc/theory-freq.md), and the scaled figure within 100 eps. */
Test(bode_study, cross_check_figures)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m;
	cr_assert_eq(qcar_model_init(&m, &v), QCAR_OK);
	qcar_bode_options o = all_outputs(1000);
	qcar_bode_result r;
	cr_assert_eq(qcar_bode_study(&v, &o, &r, NULL), QCAR_OK);
	static double complex hc[1000], hs[1000];
	for (size_t k = 0; k < r.n_outputs; k++) {
		cr_assert_eq(qcar_freq_closed(&m, r.outputs[k], r.f_hz, r.n, hc), QCAR_OK);
		cr_assert_eq(qcar_freq_ss(&m, r.outputs[k], r.f_hz, r.n, hs), QCAR_OK);
		double worst = 0.0, at = r.f_hz[0];
		for (size_t i = 0; i < r.n; i++) {
			const double d = cabs(hc[i] - hs[i]);
			const double rel = d == 0.0 ? 0.0 : d / fmax(cabs(hc[i]), cabs(hs[i]));
			if (rel > worst) {
				worst = rel;
				at = r.f_hz[i];
			}
		}
		cr_assert_eq(r.max_rel[k], worst, "%s", qcar_signal_name(r.outputs[k]));
		cr_assert_eq(r.max_rel_f_hz[k], at);
		cr_assert(r.max_rel[k] <= 1e-11);
		cr_assert(r.max_scaled[k] <= 100 * EPS, "%s: %g eps", qcar_signal_name(r.outputs[k]),
		          r.max_scaled[k] / EPS);
		cr_assert(r.max_scaled[k] > 0.0);   /* the two paths are different computations */
	}
	qcar_bode_result_free(&r);
}

/* Field by field (a struct's padding is not part of its value); NaN
 * matches NaN, for the half-power points that are absent. */
static int same_double(double a, double b)
{
	return a == b || (isnan(a) && isnan(b));
}

static int same_peak(const qcar_peak *a, const qcar_peak *b)
{
	return same_double(a->f_hz, b->f_hz) && same_double(a->f_rel_err, b->f_rel_err) &&
	       same_double(a->gain, b->gain) && a->unbounded == b->unbounded &&
	       a->has_lo == b->has_lo && a->has_hi == b->has_hi &&
	       same_double(a->f_lo_hz, b->f_lo_hz) && same_double(a->f_hi_hz, b->f_hi_hz) &&
	       same_double(a->bandwidth_hz, b->bandwidth_hz) &&
	       same_double(a->zeta_hp, b->zeta_hp);
}

Test(bode_study, peaks_and_modes_are_those_of_the_library_calls)
{
	qcar_vehicle v = qcar_vehicle_table1();
	v.damping_ns_m = 400.0;
	qcar_bode_options o = qcar_bode_defaults();
	o.n_outputs = 3;
	o.outputs[2] = QCAR_SIG_TIRE;
	o.points = 50;
	qcar_bode_result r;
	cr_assert_eq(qcar_bode_study(&v, &o, &r, NULL), QCAR_OK);
	for (size_t k = 0; k < 3; k++) {
		qcar_peak pk[QCAR_FREQ_MAX_PEAKS];
		size_t n;
		cr_assert_eq(qcar_freq_peaks(&v, r.outputs[k], 0.1, 100.0, 50, pk, QCAR_FREQ_MAX_PEAKS,
		                             &n), QCAR_OK);
		cr_assert_eq(r.n_peaks[k], n);
		cr_assert(n >= 1);
		for (size_t j = 0; j < n; j++)
			cr_assert(same_peak(&r.peaks[k][j], &pk[j]), "output %zu, peak %zu", k, j);
	}
	qcar_model m;
	qcar_modes modes;
	qcar_model_init(&m, &v);
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	cr_assert_eq(qcar_modes_compute(&m, &modes, ws), QCAR_OK);
	qcar_modes_workspace_free(ws);
	for (int i = 0; i < QCAR_NSTATE; i++) {
		cr_assert_eq(r.modes.pole[i].re, modes.pole[i].re);
		cr_assert_eq(r.modes.pole[i].im, modes.pole[i].im);
	}
	qcar_bode_result_free(&r);

	o.find_peaks = 0;
	cr_assert_eq(qcar_bode_study(&v, &o, &r, NULL), QCAR_OK);
	for (size_t k = 0; k < 3; k++)
		cr_assert_eq(r.n_peaks[k], 0);
	qcar_bode_result_free(&r);
}

/* C = 0: a row within QCAR_BODE_UNDAMPED_RTOL of an undamped natural
 * frequency is refused, naming it; one just beyond is computed. */
Test(bode_study, undamped_guard)
{
	qcar_vehicle v = qcar_vehicle_table1();
	v.damping_ns_m = 0.0;
	double fn[2];
	undamped_hz(&v, fn);
	static const char *const label[2] = { "body", "wheel-hop" };
	for (int j = 0; j < 2; j++) {
		const double inside[2] = { fn[j] * (1.0 + 0.5 * QCAR_BODE_UNDAMPED_RTOL),
		                           fn[j] * (1.0 - 0.9 * QCAR_BODE_UNDAMPED_RTOL) };
		for (int t = 0; t < 2; t++) {
			double f[2] = { 5.0, inside[t] };
			qcar_bode_options o = qcar_bode_defaults();
			o.freq_hz = f;
			o.n_freq = 2;
			qcar_bode_result r;
			qcar_error err;
			cr_assert_eq(qcar_bode_study(&v, &o, &r, &err), QCAR_ENONFINITE);
			cr_assert_str_eq(err.field, "bode");
			char want[192];
			snprintf(want, sizeof want, "|H| is unbounded at %.17g Hz, the undamped %s natural "
			         "frequency (C = 0)", f[1], label[j]);
			cr_assert_str_eq(err.message, want);
			cr_assert_null(r.f_hz);
			cr_assert_null(r.mag);
			qcar_bode_result_free(&r);
		}
		double f = fn[j] * (1.0 + 1.1 * QCAR_BODE_UNDAMPED_RTOL);
		qcar_bode_options o = qcar_bode_defaults();
		o.freq_hz = &f;
		o.n_freq = 1;
		qcar_bode_result r;
		cr_assert_eq(qcar_bode_study(&v, &o, &r, NULL), QCAR_OK);
		cr_assert(isfinite(r.db[0]) && r.mag[0] > 1e4, "%g", r.mag[0]);
		qcar_bode_result_free(&r);
	}
	/* The same vehicle with a little damping has no such limit. */
	v.damping_ns_m = 1e-3;
	double f = fn[0];
	qcar_bode_options o = qcar_bode_defaults();
	o.freq_hz = &f;
	o.n_freq = 1;
	qcar_bode_result r;
	cr_assert_eq(qcar_bode_study(&v, &o, &r, NULL), QCAR_OK);
	qcar_bode_result_free(&r);
}

/* |H| exactly 0 has no dB: the wheel of an undamped vehicle at its
 * antiresonance sqrt(K/m2), which m2 = K = 1 and w = 1 rad/s hit exactly. */
Test(bode_study, zero_magnitude_is_refused)
{
	qcar_vehicle v = { 1.0, 1.0, 1.0, 0.0, 1.0 };
	qcar_model m;
	cr_assert_eq(qcar_model_init(&m, &v), QCAR_OK);
	double f = nextafter(1.0 / TWO_PI, 0.0), zero_f = 0.0;
	for (int i = 0; i < 8; i++, f = nextafter(f, 1.0)) {
		double complex h;
		qcar_freq_closed(&m, QCAR_SIG_WHEEL, &f, 1, &h);
		if (creal(h) == 0.0 && cimag(h) == 0.0)
			zero_f = f;
	}
	cr_assert(zero_f > 0.0, "no frequency with |H| = 0 found");
	double fs[2] = { 0.05, zero_f };
	qcar_bode_options o = qcar_bode_defaults();
	o.outputs[0] = QCAR_SIG_WHEEL;
	o.n_outputs = 1;
	o.freq_hz = fs;
	o.n_freq = 2;
	qcar_bode_result r;
	qcar_error err;
	cr_assert_eq(qcar_bode_study(&v, &o, &r, &err), QCAR_ENONFINITE);
	cr_assert_str_eq(err.field, "wheel");
	char want[96];
	snprintf(want, sizeof want, "|H| is zero or not finite at %.17g Hz", zero_f);
	cr_assert_str_eq(err.message, want);
	cr_assert_null(r.f_hz);
	/* The body has no zero there. */
	o.outputs[0] = QCAR_SIG_BODY;
	cr_assert_eq(qcar_bode_study(&v, &o, &r, &err), QCAR_OK);
	qcar_bode_result_free(&r);
}

/* One bad option: the status, the field, and an empty result. */
static void expect_error(const qcar_vehicle *v, const qcar_bode_options *o, qcar_status st,
                         const char *field)
{
	qcar_bode_result r;
	qcar_error err;
	cr_assert_eq(qcar_bode_study(v, o, &r, &err), st, "field %s: %s", field, err.message);
	cr_assert_str_eq(err.field, field);
	cr_assert_null(r.f_hz);
	cr_assert_eq(r.n, 0);
	qcar_bode_result_free(&r);
}

Test(bode_study, argument_errors)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_bode_options o = qcar_bode_defaults(), b;
	qcar_bode_result r;
	qcar_error err;
	cr_assert_eq(qcar_bode_study(NULL, &o, &r, &err), QCAR_EINVAL);
	cr_assert_eq(qcar_bode_study(&v, NULL, &r, &err), QCAR_EINVAL);
	cr_assert_eq(qcar_bode_study(&v, &o, NULL, &err), QCAR_EINVAL);
	cr_assert_eq(qcar_bode_study(&v, &o, NULL, NULL), QCAR_EINVAL);

	b = o; b.fmin_hz = 0.9 * QCAR_BODE_FREQ_MIN_HZ; expect_error(&v, &b, QCAR_ERANGE, "fmin");
	b = o; b.fmin_hz = NAN; expect_error(&v, &b, QCAR_ERANGE, "fmin");
	b = o; b.fmax_hz = 1.1 * QCAR_BODE_FREQ_MAX_HZ; expect_error(&v, &b, QCAR_ERANGE, "fmax");
	b = o; b.fmin_hz = 5.0; b.fmax_hz = 5.0; expect_error(&v, &b, QCAR_ERANGE, "fmax");
	b = o; b.points = 1; expect_error(&v, &b, QCAR_ERANGE, "points");
	b = o; b.points = QCAR_BODE_MAX_POINTS + 1; expect_error(&v, &b, QCAR_ERANGE, "points");
	b = o; b.n_outputs = 0; expect_error(&v, &b, QCAR_EINVAL, "outputs");
	b = o; b.n_outputs = QCAR_SIG_COUNT + 1; expect_error(&v, &b, QCAR_EINVAL, "outputs");
	b = o; b.outputs[1] = QCAR_SIG_BODY; expect_error(&v, &b, QCAR_EINVAL, "outputs");
	b = o; b.outputs[1] = QCAR_SIG_COUNT; expect_error(&v, &b, QCAR_EINVAL, "outputs");
	double f[2] = { 1.0, 0.0 };
	b = o; b.freq_hz = f; b.n_freq = 0; expect_error(&v, &b, QCAR_EINVAL, "freq");
	b = o; b.freq_hz = NULL; b.n_freq = 2; expect_error(&v, &b, QCAR_EINVAL, "freq");
	b = o; b.freq_hz = f; b.n_freq = 2; expect_error(&v, &b, QCAR_ERANGE, "freq");
	f[1] = INFINITY;
	expect_error(&v, &b, QCAR_ERANGE, "freq");
	b.n_freq = QCAR_BODE_MAX_POINTS + 1;   /* refused before any is read */
	expect_error(&v, &b, QCAR_ERANGE, "freq");
	f[1] = QCAR_BODE_FREQ_MAX_HZ;
	b.n_freq = 2;
	cr_assert_eq(qcar_bode_study(&v, &b, &r, &err), QCAR_OK);
	qcar_bode_result_free(&r);

	qcar_vehicle bad = v;
	bad.tire_n_m = 0.0;
	expect_error(&bad, &o, QCAR_ETIRE, "vehicle");
	cr_assert_str_eq(err.message, "");
	/* Valid parameters whose ratio K/m1 overflows: no model. */
	bad = v;
	bad.wheel_mass_kg = 1e-310;
	expect_error(&bad, &o, QCAR_ENONFINITE, "vehicle");
}

Test(bode_study, free_is_safe)
{
	qcar_bode_result_free(NULL);
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_bode_options o = qcar_bode_defaults();
	o.points = 10;
	qcar_bode_result r;
	cr_assert_eq(qcar_bode_study(&v, &o, &r, NULL), QCAR_OK);
	qcar_bode_result_free(&r);
	qcar_bode_result_free(&r);   /* emptied by the first */
}
