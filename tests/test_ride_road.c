/* test_ride_road.c - the random road on any ride model by quadrature:
 * the coherence of an isotropic surface against closed forms, a
 * recurrence and Abramowitz and Stegun's tables; the reasons a variance
 * is infinite against the Lyapunov route's; each row against the exact
 * Lyapunov routes, against the quarter car's own quadrature (different
 * code) on other roads, and its error bound against the true error. */
#include <criterion/criterion.h>

#include "testutil.h"
#include "road/road_private.h"
#include "reference/ride_iso_reference.h"

static qcar_ride *builtin(const char *name)
{
	qcar_ride *m = qcar_ride_alloc();
	cr_assert(m);
	qcar_error err;
	cr_assert_eq(qcar_ride_builtin(name, m, &err), QCAR_OK, "%s: %s", name, err.message);
	return m;
}

static qcar_ride *from_text(const char *text)
{
	qcar_ride *m = qcar_ride_alloc();
	cr_assert(m);
	qcar_error err;
	cr_assert_eq(qcar_ride_load_text(text, strlen(text), m, &err), QCAR_OK, "%s", err.message);
	return m;
}

static const char *const models[] = { "quarter", "quarter-seat", "half", "full" };

/* ---- the modified Bessel function and the coherence ---- */

/* K_1/2(a) = sqrt(pi / (2 a)) e^-a and K_3/2(a) = K_1/2(a) (1 + 1/a)
 * (A&S 10.2.17), from a = 1e-3 to 300. */
Test(ride_coherence, bessel_k_half_orders_in_closed_form)
{
	for (double a = 1e-3; a < 300.0; a *= 1.7) {
		const double half = sqrt(M_PI / (2.0 * a));
		const double k12 = road_bessel_k_scaled(0.5, a), k32 = road_bessel_k_scaled(1.5, a);
		cr_expect(fabs(k12 - half) <= 16 * DBL_EPSILON * half, "a %g: %.17g %.17g", a, k12, half);
		cr_expect(fabs(k32 - half * (1.0 + 1.0 / a)) <= 16 * DBL_EPSILON * half * (1.0 + 1.0 / a),
		          "a %g: %.17g", a, k32);
	}
}

/* K_(nu+1)(a) = K_(nu-1)(a) + (2 nu / a) K_nu(a) (A&S 9.6.26), three
 * evaluations of the rule at other orders, every term positive. */
Test(ride_coherence, bessel_k_recurrence)
{
	const double nus[] = { 0.3, 1.0, 1.2, 1.77, 2.5 };
	for (int i = 0; i < 5; i++)
		for (double a = 0.01; a < 100.0; a *= 2.3) {
			const double nu = nus[i];
			const double lhs = road_bessel_k_scaled(nu + 1.0, a);
			const double rhs = road_bessel_k_scaled(nu - 1.0, a) +
			                   2.0 * nu / a * road_bessel_k_scaled(nu, a);
			cr_expect(fabs(lhs - rhs) <= 32 * DBL_EPSILON * lhs, "nu %g a %g: %.17g %.17g", nu, a,
			          lhs, rhs);
		}
}

/* Abramowitz and Stegun, Table 9.8: e^x K_0(x), e^x K_1(x) for x <= 2,
 * x^(1/2) e^x K_n(x) beyond, ten figures. */
Test(ride_coherence, bessel_k_published_table)
{
	static const struct {
		double x, k0, k1;
		int sqrt_x;
	} t[] = {
		{ 0.1, 2.682326102, 10.89018268, 0 }, { 0.5, 1.524109386, 2.731009708, 0 },
		{ 1.0, 1.144463080, 1.636153486, 0 }, { 2.0, 0.8415682151, 1.033476847, 0 },
		{ 5.0, 1.224934952, 1.342253153, 1 }, { 10.0, 1.238448917, 1.298957950, 1 },
	};
	for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
		const double s = t[i].sqrt_x ? sqrt(t[i].x) : 1.0;
		const double k0 = s * road_bessel_k_scaled(0.0, t[i].x);
		const double k1 = s * road_bessel_k_scaled(1.0, t[i].x);
		cr_expect(fabs(k0 - t[i].k0) <= 6e-10 * t[i].k0, "x %g: K0 %.12g %.12g", t[i].x, k0, t[i].k0);
		cr_expect(fabs(k1 - t[i].k1) <= 6e-10 * t[i].k1, "x %g: K1 %.12g %.12g", t[i].x, k1, t[i].k1);
	}
	/* and through the coherence of w = 2, rho = a K_1(a): K_1(1) =
	 * 0.6019072302, K_1(0.5) = 1.656441120 (the same table times e^-x) */
	cr_expect(fabs(qcar_road_coherence(QCAR_COHERENCE_ISOTROPIC, 2.0, 1.0 / (2.0 * M_PI), 1.0) -
	               0.6019072302) <= 1e-10);
	cr_expect(fabs(qcar_road_coherence(QCAR_COHERENCE_ISOTROPIC, 2.0, 0.5 / (2.0 * M_PI), 1.0) -
	               0.5 * 1.656441120) <= 1e-9);
}

/* rho of w = 1 is e^-a and of w = 3 (1 + a) e^-a (the half orders); 1 -
 * rho, which the warp term needs near n = 0, to a few eps of itself
 * against -expm1(-a) and a^2/2 - a^3/3 + a^4/8 - ..., and for w = 2
 * against its small-a expansion (a^2 / 2) (ln(2 / a) + 1/2 - gamma). */
Test(ride_coherence, closed_forms_and_one_minus_rho_near_zero)
{
	for (double a = 1e-9; a < 60.0; a *= 1.9) {
		double rho, om;
		road_coherence_iso(0.5, a, &rho, &om);
		cr_expect(fabs(rho - exp(-a)) <= 8 * DBL_EPSILON, "w 1 a %g: %.17g", a, rho);
		cr_expect(fabs(om + expm1(-a)) <= 16 * DBL_EPSILON * -expm1(-a), "w 1 a %g: %.17g", a, om);
		road_coherence_iso(1.5, a, &rho, &om);
		cr_expect(fabs(rho - (1.0 + a) * exp(-a)) <= 8 * DBL_EPSILON, "w 3 a %g: %.17g", a, rho);
		/* 1 - (1 + a) e^-a = sum_{k >= 2} (-1)^k (k - 1) a^k / k! for small a */
		if (a < 0.1) {
			double sum = 0.0, p = a;
			for (int k = 2; k < 30; k++) {
				p *= a / k;
				sum += (k % 2 ? -1.0 : 1.0) * (k - 1) * p;
			}
			cr_expect(fabs(om - sum) <= 16 * DBL_EPSILON * sum, "w 3 a %g: %.17g %.17g", a, om, sum);
		}
	}
	const double gamma = 0.57721566490153286061;
	for (double a = 1e-8; a < 1e-3; a *= 3.0) {
		double rho, om;
		road_coherence_iso(1.0, a, &rho, &om);
		const double lead = 0.5 * a * a * (log(2.0 / a) + 0.5 - gamma);
		/* the next term is O(a^4 ln a) */
		cr_expect(fabs(om - lead) <= 4.0 * a * a * lead + 16 * DBL_EPSILON * lead,
		          "a %g: %.17g %.17g", a, om, lead);
	}
}

Test(ride_coherence, the_three_coherences_and_refusals)
{
	cr_expect_eq(qcar_road_coherence(QCAR_COHERENCE_IDENTICAL, 2.0, 0.3, 1.6), 1.0);
	cr_expect_eq(qcar_road_coherence(QCAR_COHERENCE_INDEPENDENT, 2.0, 0.3, 1.6), 0.0);
	cr_expect_eq(qcar_road_coherence(QCAR_COHERENCE_ISOTROPIC, 2.0, 0.3, 0.0), 1.0);
	const double r = qcar_road_coherence(QCAR_COHERENCE_ISOTROPIC, 2.5, 0.3, 1.6);
	cr_expect(r > 0.0 && r < 1.0);
	/* falls with the separation and the frequency */
	cr_expect(qcar_road_coherence(QCAR_COHERENCE_ISOTROPIC, 2.5, 0.6, 1.6) < r);
	cr_expect(qcar_road_coherence(QCAR_COHERENCE_ISOTROPIC, 2.5, 0.3, 3.2) < r);
	cr_expect(isnan(qcar_road_coherence(QCAR_COHERENCE_ISOTROPIC, 2.0, 0.0, 1.0)));
	cr_expect(isnan(qcar_road_coherence(QCAR_COHERENCE_ISOTROPIC, 2.0, 0.1, -1.0)));
	cr_expect(isnan(qcar_road_coherence(QCAR_COHERENCE_ISOTROPIC, 5.0, 0.1, 1.0)));
	cr_expect(isnan(qcar_road_coherence(QCAR_COHERENCE_ISOTROPIC, NAN, 0.1, 1.0)));
	cr_expect(isnan(qcar_road_coherence((qcar_coherence)7, 2.0, 0.1, 1.0)));
	cr_expect(isnan(road_bessel_k_scaled(1.0, 0.0)));
}

/* ---- why a variance is infinite ---- */

/* Every weighting is 0 at f = 0, to second order (its high-pass Hh =
 * s^2 / ...), and falls at least as f^-3: a weighted row can be infinite
 * only through an undamped pole. */
Test(ride_classify, every_weighting_vanishes_at_zero_and_falls_fast)
{
	for (qcar_weighting w = QCAR_WEIGHT_WK; w <= QCAR_WEIGHT_WF; w++) {
		const double g1 = cabs(qcar_weight_eval(w, 1e-6)), g2 = cabs(qcar_weight_eval(w, 2e-6));
		cr_expect(g1 < 1e-9, "%s at 1e-6 Hz: %g", qcar_weighting_name(w), g1);
		cr_expect(fabs(g2 / g1 - 4.0) < 1e-4, "%s: %g", qcar_weighting_name(w), g2 / g1);
		const double h1 = cabs(qcar_weight_eval(w, 1e5)), h2 = cabs(qcar_weight_eval(w, 2e5));
		cr_expect(h1 / h2 >= 8.0 * (1.0 - 1e-3), "%s: %g", qcar_weighting_name(w), h1 / h2);
	}
}

/* On a road of waviness 2 without a band the Lyapunov route says which
 * outputs are infinite; the reasons agree on every built-in model and
 * both coherences it takes. */
Test(ride_classify, agrees_with_lyapunov_on_the_built_in_models)
{
	for (int i = 0; i < 4; i++) {
		qcar_ride *m = builtin(models[i]);
		qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
		const int n = qcar_ride_road_rows(m, rows);
		for (qcar_coherence c = QCAR_COHERENCE_INDEPENDENT; c <= QCAR_COHERENCE_IDENTICAL; c++) {
			qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
			double rms[QCAR_RIDE_MAX_OUTPUT];
			qcar_ride_infinite why[QCAR_RIDE_ROAD_MAX_ROWS];
			cr_assert_eq(qcar_ride_road_lyapunov(m, &road, c, rms), QCAR_OK);
			cr_assert_eq(qcar_ride_road_classify(m, &road, c, why), QCAR_OK);
			for (int r = 0; r < n; r++)
				if (rows[r].kind == QCAR_RIDE_ROW_OUTPUT)
					cr_expect_eq(isinf(rms[rows[r].output]) != 0, why[r] != QCAR_RIDE_FINITE,
					             "%s %s %s: lyapunov %g, why %d", models[i],
					             qcar_coherence_name(c), rows[r].name, rms[rows[r].output], why[r]);
		}
		qcar_ride_free(m);
	}
}

/* A body that heaves but cannot pitch, on two axles of one track: a
 * grade of the road deflects its suspensions. */
static const char *no_pitch =
    "[model]\nname = no pitch\n"
    "[body body]\nmass = 900\n"
    "[mass wf]\nmass = 40\nat = 1.2,0\n"
    "[mass wr]\nmass = 35\nat = -1.5,0\n"
    "[road f]\nat = 1.2,0\n[road r]\nat = -1.5,0\n"
    "[spring sf]\nbetween = body wf\nk = 20000\nc = 1500\n"
    "[spring sr]\nbetween = body wr\nk = 24000\nc = 1600\n"
    "[spring tf]\nbetween = wf f\nk = 180000\n"
    "[spring tr]\nbetween = wr r\nk = 180000\n"
    "[output travel_front]\ndeflection = sf\n"
    "[output heave_acc]\nacc = body\nweight = Wk\n";

/* The full car's warp: on independent tracks without a band the tyre
 * loads follow the difference of the tracks, whose PSD goes as f^-2 at
 * low frequency; a band closed below, or the isotropic surface (1 - rho
 * ~ a^2 ln(1/a)), makes them finite. */
Test(ride_classify, warp_and_delays)
{
	qcar_ride *m = builtin("full");
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0), banded = road;
	banded.band_lo_cyc_m = 0.011, banded.band_hi_cyc_m = 2.83;
	qcar_ride_infinite open[QCAR_RIDE_ROAD_MAX_ROWS], closed[QCAR_RIDE_ROAD_MAX_ROWS],
	    iso[QCAR_RIDE_ROAD_MAX_ROWS];
	cr_assert_eq(qcar_ride_road_classify(m, &road, QCAR_COHERENCE_INDEPENDENT, open), QCAR_OK);
	cr_assert_eq(qcar_ride_road_classify(m, &banded, QCAR_COHERENCE_INDEPENDENT, closed), QCAR_OK);
	cr_assert_eq(qcar_ride_road_classify(m, &road, QCAR_COHERENCE_ISOTROPIC, iso), QCAR_OK);
	for (int r = 0; r < n; r++) {
		const int load = strncmp(rows[r].name, "tire_load", 9) == 0;
		if (load)
			cr_expect_eq(open[r], QCAR_RIDE_INF_STATIC, "%s", rows[r].name);
		cr_expect_eq(closed[r], QCAR_RIDE_FINITE, "%s", rows[r].name);
		cr_expect_eq(iso[r], QCAR_RIDE_FINITE, "%s", rows[r].name);
		if (rows[r].kind != QCAR_RIDE_ROW_OUTPUT)
			cr_expect_eq(open[r], QCAR_RIDE_FINITE, "%s", rows[r].name);
	}
	qcar_ride_road_quad q;
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_INDEPENDENT, &q), QCAR_OK);
	const int fl = qcar_ride_output_index(m, "tire_load_fl");
	for (int r = 0; r < n; r++)
		if (rows[r].output == fl && rows[r].kind == QCAR_RIDE_ROW_OUTPUT) {
			cr_expect(isinf(q.rms[r]) && q.why[r] == QCAR_RIDE_INF_STATIC);
			cr_expect_str_eq(qcar_ride_infinite_reason(q.why[r]),
			                 "it follows the road's height, or two tracks' difference, "
			                 "at low frequency");
		}
	cr_assert_eq(qcar_ride_road_quadrature(m, &banded, QCAR_COHERENCE_INDEPENDENT, &q), QCAR_OK);
	for (int r = 0; r < n; r++)
		cr_expect(isfinite(q.rms[r]) && q.rms[r] > 0.0, "%s banded: %g", rows[r].name, q.rms[r]);
	qcar_ride_free(m);

	/* A body that cannot pitch on two axles: lifting the front alone
	 * deflects both suspensions, and a grade does, so the travel's static
	 * gains cancel only across the delay (Z0 = 0, Z1 = -sum tau y0 != 0),
	 * where the Lyapunov route answers NaN: PSD ~ f^(2 - w) G at low
	 * frequency, finite below w = 3. */
	m = from_text(no_pitch);
	const int travel = qcar_ride_output_index(m, "travel_front");
	const int nh = qcar_ride_road_rows(m, rows);
	double ly[QCAR_RIDE_MAX_OUTPUT];
	cr_assert_eq(qcar_ride_road_lyapunov(m, &road, QCAR_COHERENCE_IDENTICAL, ly), QCAR_OK);
	cr_expect(isnan(ly[travel]), "%g", ly[travel]);
	qcar_ride_infinite why[QCAR_RIDE_ROAD_MAX_ROWS];
	for (int k = 0; k < 3; k++) {
		road.waviness = k == 0 ? 2.0 : k == 1 ? 2.9 : 3.0;
		cr_assert_eq(qcar_ride_road_classify(m, &road, QCAR_COHERENCE_IDENTICAL, why), QCAR_OK);
		for (int r = 0; r < nh; r++)
			if (rows[r].output == travel && rows[r].kind == QCAR_RIDE_ROW_OUTPUT)
				cr_expect_eq(why[r], k == 2 ? QCAR_RIDE_INF_STATIC : QCAR_RIDE_FINITE, "w %g",
				             road.waviness);
	}
	road.waviness = 2.0;
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_IDENTICAL, &q), QCAR_OK);
	for (int r = 0; r < nh; r++)
		cr_expect(isfinite(q.rms[r]) && q.rms_err[r] < 1e-9 * q.rms[r], "%s: %g +- %g",
		          rows[r].name, q.rms[r], q.rms_err[r]);
	qcar_ride_free(m);
}

/* A damper to the road: its force holds c r', whose PSD (2 pi f)^2 G ~
 * f^(2 - w) is not integrable above unless the band closes or w > 3. */
static const char *damped_tyre =
    "[model]\nname = damped tyre\n"
    "[body body]\nmass = 300\n"
    "[mass wheel]\nmass = 40\nat = 0,0\n"
    "[road road]\nat = 0,0\n"
    "[spring susp]\nbetween = body wheel\nk = 20000\nc = 1500\n"
    "[spring tyre]\nbetween = wheel road\nk = 180000\nc = 200\n"
    "[output tyre_force]\nforce = tyre\n"
    "[output travel]\ndeflection = susp\n"
    "[output body_acc]\nacc = body\nweight = Wk\n";

Test(ride_classify, damper_to_the_road_is_feedthrough)
{
	qcar_ride *m = from_text(damped_tyre);
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_ride_road_quad q;
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_ISOTROPIC, &q), QCAR_OK);
	for (int r = 0; r < n; r++) {
		const int force = strcmp(rows[r].name, "tyre_force") == 0;
		cr_expect_eq(q.why[r], force ? QCAR_RIDE_INF_FEEDTHROUGH : QCAR_RIDE_FINITE, "%s",
		             rows[r].name);
		cr_expect_eq(isinf(q.rms[r]) != 0, force, "%s: %g", rows[r].name, q.rms[r]);
	}
	double ly[QCAR_RIDE_MAX_OUTPUT];
	cr_assert_eq(qcar_ride_road_lyapunov(m, &road, QCAR_COHERENCE_IDENTICAL, ly), QCAR_OK);
	cr_expect(isinf(ly[qcar_ride_output_index(m, "tyre_force")]));
	/* a band closed above, or w > 3, leaves it finite */
	qcar_road banded = road, wavy = road;
	banded.band_hi_cyc_m = 2.83;
	wavy.waviness = 3.5;
	qcar_ride_infinite why[QCAR_RIDE_ROAD_MAX_ROWS];
	cr_assert_eq(qcar_ride_road_classify(m, &banded, QCAR_COHERENCE_ISOTROPIC, why), QCAR_OK);
	cr_expect_eq(why[0], QCAR_RIDE_FINITE);
	cr_assert_eq(qcar_ride_road_classify(m, &wavy, QCAR_COHERENCE_ISOTROPIC, why), QCAR_OK);
	cr_expect_eq(why[0], QCAR_RIDE_FINITE);
	cr_assert_eq(qcar_ride_road_quadrature(m, &banded, QCAR_COHERENCE_ISOTROPIC, &q), QCAR_OK);
	cr_expect(isfinite(q.rms[0]) && q.rms[0] > 0.0);
	qcar_ride_free(m);
}

/* C = 0: every mode undamped, every row (the weighted ones too) infinite
 * for that reason; a band that holds no mode leaves them finite. */
Test(ride_classify, no_damping_is_undamped)
{
	qcar_ride *m = builtin("quarter");
	qcar_error err;
	cr_assert_eq(qcar_ride_set(m, "c", 0.0, &err), QCAR_OK);
	cr_assert_eq(qcar_ride_assemble(m, &err), QCAR_OK, "%s", err.message);
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_ride_road_quad q;
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_ISOTROPIC, &q), QCAR_OK);
	for (int r = 0; r < n; r++) {
		cr_expect_eq(q.why[r], QCAR_RIDE_INF_UNDAMPED, "%s", rows[r].name);
		cr_expect(isinf(q.rms[r]), "%s", rows[r].name);
	}
	cr_expect_str_eq(qcar_ride_infinite_reason(QCAR_RIDE_INF_UNDAMPED), "no damping on a mode");
	/* the modes at 1.2 and 10 Hz; a band of 2 to 3 Hz at 1 m/s holds none */
	qcar_road band = qcar_road_iso(QCAR_ROAD_CLASS_C, 1.0);
	band.band_lo_cyc_m = 2.0, band.band_hi_cyc_m = 3.0;
	qcar_ride_infinite why[QCAR_RIDE_ROAD_MAX_ROWS];
	cr_assert_eq(qcar_ride_road_classify(m, &band, QCAR_COHERENCE_ISOTROPIC, why), QCAR_OK);
	for (int r = 0; r < n; r++)
		cr_expect_eq(why[r], QCAR_RIDE_FINITE, "%s", rows[r].name);
	qcar_ride_free(m);
}

/* ---- the quadrature against exact routes ---- */

/* Each row against the Lyapunov routes (the unweighted ones by
 * qcar_ride_road_lyapunov, every row by qcar_ride_road_lyapunov_rows) on
 * w = 2 without a band, at speeds down to 1 m/s, where the cross terms of
 * the axles turn every 0.35 Hz: within 1e-9, and within the bound the
 * quadrature reports (plus the Lyapunov route's own rounding). */
static void against_lyapunov(const char *name, qcar_coherence coh, double speed)
{
	qcar_ride *m = builtin(name);
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, speed);
	double out[QCAR_RIDE_MAX_OUTPUT], all[QCAR_RIDE_ROAD_MAX_ROWS];
	qcar_ride_road_quad q;
	cr_assert_eq(qcar_ride_road_lyapunov(m, &road, coh, out), QCAR_OK);
	cr_assert_eq(qcar_ride_road_lyapunov_rows(m, &road, coh, all), QCAR_OK);
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, coh, &q), QCAR_OK);
	cr_expect_eq(q.nrows, n);
	int compared = 0;
	for (int r = 0; r < n; r++) {
		/* a row that is zero (a roll on identical tracks) is judged
		 * against the largest of its unit: both routes leave rounding */
		double scale = 0.0;
		for (int s = 0; s < n; s++)
			if (strcmp(rows[s].unit, rows[r].unit) == 0 && isfinite(all[s]))
				scale = fmax(scale, all[s]);
		const double ref = all[r];
		if (ref < 1e-6 * scale) {
			cr_expect(q.rms[r] < 1e-6 * scale, "%s %s: %g of %g", name, rows[r].name, q.rms[r],
			          scale);
			continue;
		}
		if (rows[r].kind == QCAR_RIDE_ROW_OUTPUT && !isnan(out[rows[r].output]))
			cr_expect(out[rows[r].output] == ref || fabs(out[rows[r].output] - ref) <= 1e-12 * ref,
			          "%s: the two Lyapunov routes", rows[r].name);
		if (isnan(ref))
			continue;
		if (isinf(ref)) {
			cr_expect(isinf(q.rms[r]), "%s %s %g m/s %s: %g", name, qcar_coherence_name(coh),
			          speed, rows[r].name, q.rms[r]);
			continue;
		}
		const double d = fabs(q.rms[r] - ref);
		cr_expect(d <= 1e-9 * ref, "%s %s %g m/s %s: %.17g against %.17g", name,
		          qcar_coherence_name(coh), speed, rows[r].name, q.rms[r], ref);
		cr_expect(d <= q.rms_err[r] + 64 * DBL_EPSILON * ref,
		          "%s %s %g m/s %s: off by %.3g, bound %.3g", name, qcar_coherence_name(coh), speed,
		          rows[r].name, d, q.rms_err[r]);
		compared++;
	}
	cr_expect(compared > 0);
	cr_expect(q.intervals > 0 && q.evaluations >= 15 * q.intervals);
	qcar_ride_free(m);
}

Test(ride_quadrature, half_car_against_lyapunov)
{
	const double speeds[] = { 1.0, 5.0, 20.0, 45.0 };
	for (int s = 0; s < 4; s++)
		against_lyapunov("half", QCAR_COHERENCE_IDENTICAL, speeds[s]);
}

Test(ride_quadrature, full_car_against_lyapunov)
{
	const double speeds[] = { 1.0, 7.0, 20.0 };
	for (int s = 0; s < 3; s++) {
		against_lyapunov("full", QCAR_COHERENCE_IDENTICAL, speeds[s]);
		against_lyapunov("full", QCAR_COHERENCE_INDEPENDENT, speeds[s]);
	}
}

Test(ride_quadrature, quarter_models_against_lyapunov)
{
	against_lyapunov("quarter", QCAR_COHERENCE_IDENTICAL, 20.0);
	against_lyapunov("quarter-seat", QCAR_COHERENCE_IDENTICAL, 3.0);
}

/* The built-in quarter model against the quarter car's own routes, which
 * share nothing with it (closed-form transfer functions of the vehicle):
 * qcar_road_quadrature on banded roads and on w other than 2, to 1e-9. */
Test(ride_quadrature, quarter_against_the_quarter_cars_quadrature)
{
	qcar_ride *m = builtin("quarter");
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model qm;
	cr_assert_eq(qcar_model_init(&qm, &v), QCAR_OK);
	const double ws[] = { 2.0, 1.3, 2.5, 3.6 };
	for (int b = 0; b < 2; b++)
		for (int i = 0; i < 4; i++) {
			qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_D, 15.0);
			road.waviness = ws[i];
			if (b)
				road.band_lo_cyc_m = 0.011, road.band_hi_cyc_m = 2.83;
			qcar_ride_road_quad q;
			qcar_road_quad ref;
			cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_ISOTROPIC, &q), QCAR_OK);
			cr_assert_eq(qcar_road_quadrature(&qm, &road, &ref), QCAR_OK);
			cr_assert_eq(q.nrows, QCAR_ROAD_METRIC_COUNT);
			for (int r = 0; r < QCAR_ROAD_METRIC_COUNT; r++) {
				const double d = fabs(q.rms[r] - ref.rms[r]);
				cr_expect(d <= 1e-9 * ref.rms[r], "w %g band %d row %d: %.17g against %.17g",
				          ws[i], b, r, q.rms[r], ref.rms[r]);
				cr_expect(d <= q.rms_err[r] + ref.rms_err[r], "w %g band %d row %d: %.3g, bounds %.3g %.3g",
				          ws[i], b, r, d, q.rms_err[r], ref.rms_err[r]);
			}
		}
	/* and on w = 2 without a band against the quarter car's Lyapunov route */
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_ride_road_quad q;
	double ref[QCAR_ROAD_METRIC_COUNT];
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_INDEPENDENT, &q), QCAR_OK);
	cr_assert_eq(qcar_road_lyapunov(&qm, &road, ref, NULL), QCAR_OK);
	for (int r = 0; r < QCAR_ROAD_METRIC_COUNT; r++)
		cr_expect(fabs(q.rms[r] - ref[r]) <= 1e-9 * ref[r], "row %d: %.17g %.17g", r, q.rms[r], ref[r]);
	qcar_ride_free(m);
}

/* The isotropic surface lies between independent and identical tracks:
 * the full car's tyre loads (a band, so that the independent tracks'
 * warp is finite), and every row of the half car is the same on all
 * three (one track). */
Test(ride_quadrature, isotropic_lies_between)
{
	qcar_ride *m = builtin("full");
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	road.band_lo_cyc_m = 0.011, road.band_hi_cyc_m = 2.83;
	qcar_ride_road_quad ind, iso, ide;
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_INDEPENDENT, &ind), QCAR_OK);
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_ISOTROPIC, &iso), QCAR_OK);
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_IDENTICAL, &ide), QCAR_OK);
	int loads = 0;
	for (int r = 0; r < n; r++) {
		if (strncmp(rows[r].name, "tire_load", 9) != 0)
			continue;
		const double lo = fmin(ind.rms[r], ide.rms[r]), hi = fmax(ind.rms[r], ide.rms[r]);
		cr_expect(iso.rms[r] > lo && iso.rms[r] < hi, "%s: %g %g %g", rows[r].name, ind.rms[r],
		          iso.rms[r], ide.rms[r]);
		cr_expect(hi - lo > 1e-3 * hi, "%s: the coherence matters", rows[r].name);
		loads++;
	}
	cr_expect_eq(loads, 8);
	/* without a band the isotropic surface keeps the warp finite (1 - rho
	 * ~ a^2 ln(1/a)), and it lies below the identical tracks' loads there
	 * too, where the warp does not enter */
	qcar_road open = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	cr_assert_eq(qcar_ride_road_quadrature(m, &open, QCAR_COHERENCE_ISOTROPIC, &iso), QCAR_OK);
	for (int r = 0; r < n; r++)
		cr_expect(isfinite(iso.rms[r]) && iso.rms_err[r] < 1e-8 * iso.rms[r], "%s: %g +- %g",
		          rows[r].name, iso.rms[r], iso.rms_err[r]);
	qcar_ride_free(m);

	m = builtin("half");
	const int nh = qcar_ride_road_rows(m, rows);
	road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	road.waviness = 2.5;
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_INDEPENDENT, &ind), QCAR_OK);
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_ISOTROPIC, &iso), QCAR_OK);
	for (int r = 0; r < nh; r++)
		cr_expect(fabs(iso.rms[r] - ind.rms[r]) <= 1e-12 * ind.rms[r], "%s", rows[r].name);
	qcar_ride_free(m);
}

/* Two bands that split the road add up to the whole, which the Lyapunov
 * route gives: a split at 10 Hz (inside the part the rule resolves) and
 * at 57 Hz (where the delayed cross terms are taken along a ray, from the
 * band's edge), the full car on identical tracks. */
Test(ride_quadrature, bands_add_up)
{
	qcar_ride *m = builtin("full");
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	double all[QCAR_RIDE_ROAD_MAX_ROWS];
	cr_assert_eq(qcar_ride_road_lyapunov_rows(m, &road, QCAR_COHERENCE_IDENTICAL, all), QCAR_OK);
	const double split[] = { 0.5, 2.83 };
	for (int k = 0; k < 2; k++) {
		qcar_road lo = road, hi = road;
		lo.band_hi_cyc_m = hi.band_lo_cyc_m = split[k];
		qcar_ride_road_quad a, b;
		cr_assert_eq(qcar_ride_road_quadrature(m, &lo, QCAR_COHERENCE_IDENTICAL, &a), QCAR_OK);
		cr_assert_eq(qcar_ride_road_quadrature(m, &hi, QCAR_COHERENCE_IDENTICAL, &b), QCAR_OK);
		for (int r = 0; r < n; r++) {
			if (rows[r].kind == QCAR_RIDE_ROW_COMFORT || !(all[r] > 1e-6))
				continue;
			const double sum = sqrt(a.rms[r] * a.rms[r] + b.rms[r] * b.rms[r]);
			cr_expect(fabs(sum - all[r]) <= 1e-9 * all[r], "split %g %s: %.17g against %.17g",
			          split[k], rows[r].name, sum, all[r]);
		}
	}
	qcar_ride_free(m);
}

/* As the tracks close up, the isotropic surface tends to identical
 * tracks, the difference in variance going as a^2 ln(1/a) (1 - rho of w
 * = 2): a tenth of the track, about 1/70 of the difference (1/100 for a
 * law in a^2 alone, 1/10 for one in a). */
Test(ride_quadrature, isotropic_tends_to_identical_as_the_tracks_close)
{
	qcar_ride *m = builtin("full");
	qcar_error err;
	const int heave = 0;   /* heave_acc, the first row */
	double diff[2];
	for (int k = 0; k < 2; k++) {
		const double t = k ? 1e-3 : 1e-2;
		cr_assert_eq(qcar_ride_set(m, "tf", t, &err), QCAR_OK);
		cr_assert_eq(qcar_ride_set(m, "tr", t, &err), QCAR_OK);
		cr_assert_eq(qcar_ride_set(m, "ys", 0.3 * t, &err), QCAR_OK);
		cr_assert_eq(qcar_ride_assemble(m, &err), QCAR_OK, "%s", err.message);
		qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
		qcar_ride_road_quad iso, ide;
		cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_ISOTROPIC, &iso), QCAR_OK);
		cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_IDENTICAL, &ide), QCAR_OK);
		diff[k] = ide.rms[heave] * ide.rms[heave] - iso.rms[heave] * iso.rms[heave];
		cr_expect(diff[k] > 0.0 && diff[k] < 1e-3 * ide.rms[heave] * ide.rms[heave], "%g: %g", t,
		          diff[k]);
	}
	cr_expect(diff[0] / diff[1] > 40.0 && diff[0] / diff[1] < 100.0, "%g", diff[0] / diff[1]);
	qcar_ride_free(m);
}

/* The full car on the isotropic surface against an integration that
 * owes nothing to the library (tests/reference/ride_iso_reference.py: the
 * car written from its parameters, the closed form per frequency, at 40
 * digits below 0.05 Hz, K_1 by mpmath, Gauss-Legendre on fixed panels):
 * the weighted heave, and the rear travel and tyre load, whose low end is
 * the warp's a^2 ln(1/a). */
Test(ride_quadrature, full_car_isotropic_against_an_independent_integration)
{
	qcar_ride *m = builtin("full");
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_ride_road_quad q;
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_ISOTROPIC, &q), QCAR_OK);
	static const struct {
		const char *row;
		double ref;
	} t[] = { { "heave_acc_wk", RIDE_ISO_REF_HEAVE_ACC_WK },
		      { "travel_rl", RIDE_ISO_REF_TRAVEL_RL },
		      { "tire_load_rl", RIDE_ISO_REF_TIRE_LOAD_RL } };
	for (size_t k = 0; k < sizeof t / sizeof t[0]; k++) {
		int r = 0;
		while (r < n && strcmp(rows[r].name, t[k].row) != 0)
			r++;
		cr_assert(r < n);
		/* 3e-14 measured; the reference's panels leave less than 1e-13 */
		const double d = fabs(q.rms[r] - t[k].ref);
		cr_expect(d <= 1e-12 * t[k].ref, "%s: %.17g against %.17g", t[k].row, q.rms[r], t[k].ref);
		cr_expect(d <= q.rms_err[r] + 1e-13 * t[k].ref, "%s: off by %g, bound %g", t[k].row, d,
		          q.rms_err[r]);
	}
	qcar_ride_free(m);
}

/* The PSD of the quarter model's rows against the quarter car's
 * qcar_road_psd_response (its closed forms), and the road's own. */
Test(ride_quadrature, psd_against_the_quarter_car)
{
	qcar_ride *m = builtin("quarter");
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model qm;
	cr_assert_eq(qcar_model_init(&qm, &v), QCAR_OK);
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	road.waviness = 2.3;
	enum { NF = 7 };
	const double f[NF] = { 0.01, 0.3, 1.1, 3.0, 10.4, 40.0, 300.0 };
	double psd[QCAR_ROAD_METRIC_COUNT * NF], q[NF];
	cr_assert_eq(qcar_ride_road_psd(m, &road, QCAR_COHERENCE_ISOTROPIC, f, NF, psd, q), QCAR_OK);
	for (int k = 0; k < NF; k++) {
		double ref[QCAR_ROAD_METRIC_COUNT];
		cr_assert_eq(qcar_road_psd_response(&qm, &road, f[k], ref), QCAR_OK);
		for (int r = 0; r < QCAR_ROAD_METRIC_COUNT; r++)
			cr_expect(fabs(psd[r * NF + k] - ref[r]) <= 1e-9 * ref[r], "%g Hz row %d: %.17g %.17g",
			          f[k], r, psd[r * NF + k], ref[r]);
		cr_expect_eq(q[k], qcar_road_psd_temporal(&road, f[k]));
	}
	cr_expect_eq(qcar_ride_road_psd(m, &road, QCAR_COHERENCE_ISOTROPIC, f, 0, NULL, NULL), QCAR_OK);
	const double bad = -1.0;
	cr_expect_eq(qcar_ride_road_psd(m, &road, QCAR_COHERENCE_ISOTROPIC, &bad, 1, psd, q),
	             QCAR_EINVAL);
	qcar_ride_free(m);
}

Test(ride_quadrature, refusals)
{
	qcar_ride *m = builtin("half");
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0), bad = road;
	bad.waviness = 6.0;
	qcar_ride_road_quad q;
	qcar_ride_infinite why[QCAR_RIDE_ROAD_MAX_ROWS];
	double psd[64];
	const double f = 1.0;
	cr_expect_eq(qcar_ride_road_quadrature(NULL, &road, QCAR_COHERENCE_ISOTROPIC, &q), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_road_quadrature(m, NULL, QCAR_COHERENCE_ISOTROPIC, &q), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_ISOTROPIC, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_road_quadrature(m, &road, (qcar_coherence)9, &q), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_road_quadrature(m, &bad, QCAR_COHERENCE_ISOTROPIC, &q), QCAR_ERANGE);
	cr_expect_eq(qcar_ride_road_psd(m, &bad, QCAR_COHERENCE_ISOTROPIC, &f, 1, psd, NULL),
	             QCAR_ERANGE);
	cr_expect_eq(qcar_ride_road_psd(m, &road, QCAR_COHERENCE_ISOTROPIC, &f, 1, NULL, NULL),
	             QCAR_EINVAL);
	cr_expect_eq(qcar_ride_road_classify(m, &road, QCAR_COHERENCE_ISOTROPIC, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_road_classify(m, &bad, QCAR_COHERENCE_ISOTROPIC, why), QCAR_EINVAL);
	qcar_ride *empty = qcar_ride_alloc();
	cr_expect_eq(qcar_ride_road_quadrature(empty, &road, QCAR_COHERENCE_ISOTROPIC, &q), QCAR_EINVAL);
	qcar_ride_free(empty);
	qcar_ride_free(m);
}
