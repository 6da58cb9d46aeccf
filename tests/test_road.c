/* test_road.c - the random road: ISO 8608 PSDs from their definitions,
 * Wk against the design values of ISO 8041-1, the Lyapunov route against
 * the closed-form variances of the quarter car and against a Kronecker
 * solve of another realisation, the quadrature against Lyapunov and
 * against a trapezoidal rule on the closed-form transfer functions, the
 * scaling laws, and every refusal. */
#include <criterion/criterion.h>
#include <complex.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "qcar.h"
#include "reference/road_reference.h"
#include "road/road_private.h"

#define EPS DBL_EPSILON
#define TWO_PI (2.0 * M_PI)

static qcar_model model_of(qcar_vehicle v)
{
	qcar_model m;
	cr_assert_eq(qcar_model_init(&m, &v), QCAR_OK);
	return m;
}

static qcar_vehicle vehicle(double m1, double m2, double k, double c, double kt)
{
	qcar_vehicle v = { m1, m2, k, c, kt };
	return v;
}

/* Table 1 and designs far from it: soft, stiff, light and heavy damping. */
static const qcar_vehicle *designs(int *n)
{
	static qcar_vehicle d[6];
	d[0] = qcar_vehicle_table1();
	d[1] = vehicle(45.4, 317.5, 22000.0, 150.0, 192000.0);
	d[2] = vehicle(45.4, 317.5, 22000.0, 9000.0, 192000.0);
	d[3] = vehicle(30.0, 500.0, 60000.0, 3000.0, 250000.0);
	d[4] = vehicle(80.0, 200.0, 12000.0, 800.0, 120000.0);
	d[5] = vehicle(1.0, 1.0, 1.0, 1.0, 1.0);
	*n = 6;
	return d;
}

/* ---- ISO 8608 ---- */

Test(road_iso8608, classes_are_16e_6_times_powers_of_4)
{
	const char *names = "ABCDEFGH";
	for (int i = 0; i < QCAR_ROAD_CLASS_COUNT; i++) {
		const double want = 16e-6 * pow(4.0, i);
		cr_assert(tu_close_rel(qcar_road_class_gd0((qcar_road_class)i), want, 2 * EPS),
		          "class %d", i);
		char name[2] = { names[i], '\0' };
		qcar_road_class c;
		cr_assert_eq(qcar_road_class_from_name(name, &c), QCAR_OK);
		cr_assert_eq((int)c, i);
		cr_assert_str_eq(qcar_road_class_name(c), name);
	}
	cr_assert(tu_close_rel(qcar_road_class_gd0(QCAR_ROAD_CLASS_H), 262144e-6, 2 * EPS));
	qcar_road_class c;
	cr_assert_eq(qcar_road_class_from_name("c", &c), QCAR_EINVAL);
	cr_assert_eq(qcar_road_class_from_name("I", &c), QCAR_EINVAL);
	cr_assert_eq(qcar_road_class_from_name(NULL, &c), QCAR_EINVAL);
	cr_assert_null(qcar_road_class_name(QCAR_ROAD_CLASS_COUNT));
	cr_assert(isnan(qcar_road_class_gd0(QCAR_ROAD_CLASS_COUNT)));
}

Test(road_iso8608, class_spans_run_from_half_to_twice_the_mean)
{
	for (int i = 0; i < QCAR_ROAD_CLASS_COUNT; i++) {
		const double g = qcar_road_class_gd0((qcar_road_class)i);
		qcar_road_class c;
		cr_assert_eq(qcar_road_class_of(g, &c), QCAR_OK);
		cr_assert_eq((int)c, i);
		if (i > 0) {
			cr_assert_eq(qcar_road_class_of(0.5 * g, &c), QCAR_OK);
			cr_assert_eq((int)c, i, "lower limit of class %d", i);
			cr_assert_eq(qcar_road_class_of(nextafter(0.5 * g, 0.0), &c), QCAR_OK);
			cr_assert_eq((int)c, i - 1, "just below class %d", i);
		}
	}
	qcar_road_class c;
	cr_assert_eq(qcar_road_class_of(1e-12, &c), QCAR_OK);
	cr_assert_eq(c, QCAR_ROAD_CLASS_A);
	cr_assert_eq(qcar_road_class_of(1.0, &c), QCAR_OK);
	cr_assert_eq(c, QCAR_ROAD_CLASS_H);
	cr_assert_eq(qcar_road_class_of(0.0, &c), QCAR_EINVAL);
	cr_assert_eq(qcar_road_class_of(NAN, &c), QCAR_EINVAL);
}

Test(road_iso8608, white_velocity_of_class_c_at_20_m_s)
{
	const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	cr_assert(qcar_road_velocity_is_white(&r));
	/* 4 pi^2 n0^2 Gd(n0) v = 2.0213e-3 m^2/s to the 5 figures quoted */
	for (double f = 0.01; f < 1000.0; f *= 3.7) {
		const double g = qcar_road_psd_velocity(&r, f);
		cr_assert(fabs(g - 2.0213e-3) <= 0.5e-7, "at %g Hz: %.8g", f, g);
		cr_assert(tu_close_rel(g, 4.0 * M_PI * M_PI * 0.01 * 256e-6 * 20.0, 4 * EPS));
	}
}

Test(road_iso8608, temporal_and_velocity_psd_follow_from_the_spatial_one)
{
	const double ws[] = { 0.5, 1.5, 2.0, 2.5, 3.0, 4.9 };
	for (int k = 0; k < 6; k++) {
		qcar_road r = { 1e-4, ws[k], 13.0, 0.0, INFINITY };
		for (double f = 0.003; f < 3000.0; f *= 2.9) {
			const double n = f / 13.0;
			const double gd = 1e-4 * pow(n / 0.1, -ws[k]);
			cr_assert(tu_close_rel(qcar_road_psd_spatial(&r, n), gd, 8 * EPS));
			cr_assert(tu_close_rel(qcar_road_psd_temporal(&r, f), gd / 13.0, 16 * EPS));
			cr_assert(tu_close_rel(qcar_road_psd_velocity(&r, f),
			                       TWO_PI * f * TWO_PI * f * gd / 13.0, 64 * EPS),
			          "w %g f %g", ws[k], f);
		}
	}
}

Test(road_iso8608, band_zeroes_the_psd_outside)
{
	qcar_road r = { 256e-6, 2.0, 20.0, 0.011, 2.83 };
	cr_assert(!qcar_road_velocity_is_white(&r));
	cr_assert_eq(qcar_road_psd_spatial(&r, 0.0109), 0.0);
	cr_assert_eq(qcar_road_psd_spatial(&r, 2.84), 0.0);
	cr_assert(qcar_road_psd_spatial(&r, 0.011) > 0.0);
	cr_assert(qcar_road_psd_spatial(&r, 2.83) > 0.0);
	cr_assert_eq(qcar_road_psd_temporal(&r, 20.0 * 0.0109), 0.0);
	cr_assert_eq(qcar_road_psd_velocity(&r, 20.0 * 2.84), 0.0);
	cr_assert(isnan(qcar_road_psd_temporal(&r, 0.0)));
	cr_assert(isnan(qcar_road_psd_velocity(NULL, 1.0)));
}

static void refused(qcar_road r, const char *field)
{
	qcar_error e = { 0, NULL, "" };
	cr_assert_eq(qcar_road_check(&r, &e), QCAR_ERANGE, "field %s", field);
	cr_assert_str_eq(e.field, field);
	cr_assert(e.message[0] != '\0');
	cr_assert_eq(qcar_road_check(&r, NULL), QCAR_ERANGE);
}

Test(road_iso8608, check_names_the_fault)
{
	const qcar_road ok = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	cr_assert_eq(qcar_road_check(&ok, NULL), QCAR_OK);
	cr_assert_eq(qcar_road_check(NULL, NULL), QCAR_EINVAL);
	qcar_road r = ok;
	r.gd0_m3 = 0.0, refused(r, "gd0");
	r.gd0_m3 = -1.0, refused(r, "gd0");
	r.gd0_m3 = INFINITY, refused(r, "gd0");
	r = ok, r.speed_m_s = 0.0, refused(r, "speed");
	r.speed_m_s = NAN, refused(r, "speed");
	r = ok, r.waviness = 0.0, refused(r, "waviness");
	r.waviness = 5.0, refused(r, "waviness");
	r.waviness = NAN, refused(r, "waviness");
	r = ok, r.band_lo_cyc_m = 2.0, r.band_hi_cyc_m = 1.0, refused(r, "band");
	r.band_lo_cyc_m = r.band_hi_cyc_m = 1.0, refused(r, "band");
	r.band_lo_cyc_m = -1.0, refused(r, "band");
	r.band_lo_cyc_m = NAN, refused(r, "band");
	/* the tire deflection's PSD falls as f^-w: divergent for w <= 1 unless
	 * the band closes above */
	r = ok, r.waviness = 1.0, refused(r, "waviness");
	r.waviness = 0.5, refused(r, "waviness");
	r.band_lo_cyc_m = 0.011, refused(r, "band");
	r.band_hi_cyc_m = 2.83;
	cr_assert_eq(qcar_road_check(&r, NULL), QCAR_OK);
	r = ok, r.waviness = nextafter(1.0, 2.0);
	cr_assert_eq(qcar_road_check(&r, NULL), QCAR_OK);
	r.waviness = nextafter(5.0, 0.0);
	cr_assert_eq(qcar_road_check(&r, NULL), QCAR_OK);
}

/* ---- ISO 2631-1 Wk ---- */

Test(road_wk, design_values_of_iso_8041_annex_b)
{
	static const struct {
		int n;          /* band number: f = 10^(n/10) Hz exactly */
		double mag;     /* |Wk|, 4 significant figures */
	} row[] = {
		{ -10, 0.03121 }, { 0, 0.4825 }, { 6, 0.9648 }, { 8, 1.054 },
		{ 10, 0.9884 }, { 12, 0.7743 }, { 20, 0.08873 },
	};
	for (size_t i = 0; i < sizeof row / sizeof row[0]; i++) {
		const double f = pow(10.0, row[i].n / 10.0);
		const double mag = cabs(qcar_wk_eval(f));
		/* half a unit of the 4th significant figure */
		const double half_unit = 0.5 * pow(10.0, floor(log10(row[i].mag)) - 3.0);
		cr_assert(fabs(mag - row[i].mag) <= half_unit, "%g Hz: %.6g vs %.4g", f, mag,
		          row[i].mag);
	}
	const double phase = carg(qcar_wk_eval(1.0)) * 180.0 / M_PI;
	cr_assert(fabs(phase - 40.06) <= 0.005, "phase at 1 Hz %.5f deg", phase);
}

/* The sections as written in ISO 2631-1 (not the library's table). */
static double complex wk_iso(double f)
{
	const double complex p = CMPLX(0.0, TWO_PI * f);
	const double w1 = TWO_PI * 0.4, w2 = TWO_PI * 100.0, w3 = TWO_PI * 12.5, w4 = TWO_PI * 12.5;
	const double w5 = TWO_PI * 2.37, w6 = TWO_PI * 3.35;
	const double complex hh = 1.0 / (1.0 + sqrt(2.0) * w1 / p + (w1 / p) * (w1 / p));
	const double complex hl = 1.0 / (1.0 + sqrt(2.0) * p / w2 + (p / w2) * (p / w2));
	const double complex ht = (1.0 + p / w3) / (1.0 + p / (0.63 * w4) + (p / w4) * (p / w4));
	const double complex hs = (1.0 + p / (0.91 * w5) + (p / w5) * (p / w5)) /
	                          (1.0 + p / (0.91 * w6) + (p / w6) * (p / w6)) * (w5 / w6) *
	                          (w5 / w6);
	return hh * hl * ht * hs;
}

Test(road_wk, eval_is_the_product_of_the_iso_sections)
{
	for (double f = 0.01; f < 2000.0; f *= 1.37) {
		const double complex a = qcar_wk_eval(f), b = wk_iso(f);
		cr_assert(cabs(a - b) <= 64 * EPS * cabs(b), "%g Hz", f);
	}
	cr_assert_eq(qcar_wk_eval(0.0), 0.0);
	cr_assert(isnan(creal(qcar_wk_eval(-1.0))));
}

/* wk_iso in long double: the oracle of the sections the Lyapunov route's
 * fixed basis is made from. */
static long double complex wk_iso_ld(long double f)
{
	const long double two_pi = 6.283185307179586476925286766559005768L;
	const long double complex p = CMPLXL(0.0L, two_pi * f);
	const long double w1 = two_pi * 0.4, w2 = two_pi * 100.0, w3 = two_pi * 12.5;
	const long double w4 = two_pi * 12.5, w5 = two_pi * 2.37, w6 = two_pi * 3.35;
	const long double sqrt2 = sqrtl(2.0L);
	const long double complex hh = 1.0L / (1.0L + sqrt2 * w1 / p + (w1 / p) * (w1 / p));
	const long double complex hl = 1.0L / (1.0L + sqrt2 * p / w2 + (p / w2) * (p / w2));
	const long double complex ht =
		(1.0L + p / w3) / (1.0L + p / (0.63 * w4) + (p / w4) * (p / w4));
	const long double complex hs = (1.0L + p / (0.91 * w5) + (p / w5) * (p / w5)) /
	                               (1.0L + p / (0.91 * w6) + (p / w6) * (p / w6)) *
	                               (w5 / w6) * (w5 / w6);
	return hh * hl * ht * hs;
}

/* The long double sections are Wk to long double precision (the double
 * ones, rounded in more places, are 1e-16 off; the test holds them to
 * 64 eps above), and the other weightings' agree with their double
 * evaluation. */
Test(road_wk, long_double_sections_are_wk_to_long_double_precision)
{
	road_section_ld s[QCAR_WEIGHT_MAX_NSTATE / 2];
	cr_assert_eq(road_weight_sections_ld(QCAR_WEIGHT_WK, s), 4);
	cr_assert_eq(road_weight_sections_ld(QCAR_WEIGHT_NONE, s), 0);
	cr_assert_eq(road_weight_sections_ld((qcar_weighting)99, s), 0);
	for (long double f = 0.01L; f < 2000.0L; f *= 1.37L) {
		const long double complex p = CMPLXL(0.0L, 6.283185307179586476925286766559005768L * f);
		long double complex h = 1.0L;
		for (int k = 0; k < 4; k++)
			h *= ((s[k].n2 * p + s[k].n1) * p + s[k].n0) / ((p + s[k].a1) * p + s[k].a0);
		const long double complex want = wk_iso_ld(f);
		cr_assert(cabsl(h - want) <= 64 * LDBL_EPSILON * cabsl(want), "%Lg Hz: %Lg", f,
		          cabsl(h / want - 1.0L));
	}
	for (int w = QCAR_WEIGHT_WK; w <= QCAR_WEIGHT_WF; w++) {
		const int n = road_weight_sections_ld((qcar_weighting)w, s);
		cr_assert_eq(2 * n, qcar_weight_nstate((qcar_weighting)w), "weighting %d", w);
		for (double f = 0.01; f < 2000.0; f *= 1.9) {
			const long double complex p = CMPLXL(0.0L, TWO_PI * f);
			long double complex h = 1.0L;
			for (int k = 0; k < n; k++)
				h *= ((s[k].n2 * p + s[k].n1) * p + s[k].n0) / ((p + s[k].a1) * p + s[k].a0);
			const double complex want = qcar_weight_eval((qcar_weighting)w, f);
			cr_assert(cabs((double complex)h - want) <= 64 * EPS * cabs(want), "%d at %g Hz",
			          w, f);
		}
	}
}

Test(road_wk, state_space_realises_wk_in_schur_form)
{
	qcar_wk wk;
	cr_assert_eq(qcar_wk_state_space(&wk), QCAR_OK);
	cr_assert_eq(qcar_wk_state_space(NULL), QCAR_EINVAL);
	cr_assert_eq(wk.d, 0.0);
	const int n = QCAR_WK_NSTATE;
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++) {
			const int bi = i / 2, bj = j / 2;
			if (bi > bj)
				cr_assert_eq(wk.a[i][j], 0.0, "a[%d][%d] below the blocks", i, j);
			if (bi == bj && i % 2 == 1 && j % 2 == 0) {
				/* [[s, w], [-w, s]] */
				cr_assert_eq(wk.a[i][i], wk.a[j][j]);
				cr_assert_eq(wk.a[i][j], -wk.a[j][i]);
				cr_assert(wk.a[j][i] > 0.0);
			}
		}
	for (double f = 0.05; f < 500.0; f *= 1.9) {
		double complex m[QCAR_WK_NSTATE * QCAR_WK_NSTATE], x[QCAR_WK_NSTATE];
		int piv[QCAR_WK_NSTATE];
		for (int i = 0; i < n; i++) {
			for (int j = 0; j < n; j++)
				m[i + n * j] = (i == j ? CMPLX(0.0, TWO_PI * f) : 0.0) - wk.a[i][j];
			x[i] = wk.b[i];
		}
		cr_assert_eq(tu_zgesv(n, 1, m, piv, x), 0);
		double complex h = wk.d;
		for (int i = 0; i < n; i++)
			h += wk.c[i] * x[i];
		const double complex want = wk_iso(f);
		cr_assert(cabs(h - want) <= 1e-12 * cabs(want), "%g Hz: %g", f, cabs(h / want - 1.0));
	}
}

Test(road_wk, comfort_reading_of_annex_c)
{
	static const struct {
		double a;
		qcar_comfort first, last;
	} row[] = {
		{ 0.0, QCAR_COMFORT_NOT, QCAR_COMFORT_NOT },
		{ 0.3149, QCAR_COMFORT_NOT, QCAR_COMFORT_NOT },
		{ 0.315, QCAR_COMFORT_A_LITTLE, QCAR_COMFORT_A_LITTLE },
		{ 0.4, QCAR_COMFORT_A_LITTLE, QCAR_COMFORT_A_LITTLE },
		{ 0.5, QCAR_COMFORT_A_LITTLE, QCAR_COMFORT_FAIRLY },
		{ 0.63, QCAR_COMFORT_A_LITTLE, QCAR_COMFORT_FAIRLY },
		{ 0.7, QCAR_COMFORT_FAIRLY, QCAR_COMFORT_FAIRLY },
		{ 0.9, QCAR_COMFORT_FAIRLY, QCAR_COMFORT_UNCOMFORTABLE },
		{ 1.2, QCAR_COMFORT_UNCOMFORTABLE, QCAR_COMFORT_UNCOMFORTABLE },
		{ 1.20378735688, QCAR_COMFORT_UNCOMFORTABLE, QCAR_COMFORT_UNCOMFORTABLE },
		{ 1.5, QCAR_COMFORT_UNCOMFORTABLE, QCAR_COMFORT_VERY },
		{ 2.0, QCAR_COMFORT_VERY, QCAR_COMFORT_VERY },
		{ 2.2, QCAR_COMFORT_VERY, QCAR_COMFORT_EXTREMELY },
		{ 30.0, QCAR_COMFORT_EXTREMELY, QCAR_COMFORT_EXTREMELY },
	};
	for (size_t i = 0; i < sizeof row / sizeof row[0]; i++) {
		qcar_comfort a, b;
		cr_assert_eq(qcar_comfort_of(row[i].a, &a, &b), QCAR_OK);
		cr_assert(a == row[i].first && b == row[i].last, "%g: %s .. %s", row[i].a,
		          qcar_comfort_name(a), qcar_comfort_name(b));
	}
	qcar_comfort a, b;
	cr_assert_eq(qcar_comfort_of(-0.1, &a, &b), QCAR_EINVAL);
	cr_assert_eq(qcar_comfort_of(NAN, &a, &b), QCAR_EINVAL);
	cr_assert_eq(qcar_comfort_of(1.0, NULL, &b), QCAR_EINVAL);
	cr_assert_str_eq(qcar_comfort_name(QCAR_COMFORT_NOT), "not uncomfortable");
	cr_assert_str_eq(qcar_comfort_name(QCAR_COMFORT_EXTREMELY), "extremely uncomfortable");
	cr_assert_null(qcar_comfort_name(QCAR_COMFORT_COUNT));
}

/* ---- closed forms ----
 * Variances of the quarter car on a road of white velocity, one-sided PSD
 * Gv, from the integral tables of rational spectra (James, Nichols and
 * Phillips: I4 with the denominator m1 m2 s^4 + C (m1+m2) s^3 +
 * (K (m1+m2) + m2 Kt) s^2 + C Kt s + K Kt), simplified by hand
 * (doc/theory-road.md):
 *   body_acc^2 = Gv (Kt C^2 + (m1+m2) K^2) / (4 C m2^2)
 *   travel^2   = Gv (m1+m2) / (4 C)
 *   tire^2     = Gv (m1 m2^2 Kt^2 - 2 K Kt m1 m2 (m1+m2) + Kt C^2 (m1+m2)^2
 *                    + K^2 (m1+m2)^3) / (4 C Kt^2 m2^2) */
static void closed_form(const qcar_vehicle *v, double gv, double *acc, double *travel,
                        double *tire)
{
	const double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg, k = v->spring_n_m;
	const double c = v->damping_ns_m, kt = v->tire_n_m, M = m1 + m2;
	*acc = sqrt(gv * (kt * c * c + M * k * k) / (4.0 * c * m2 * m2));
	*travel = sqrt(gv * M / (4.0 * c));
	*tire = sqrt(gv * (m1 * m2 * m2 * kt * kt - 2.0 * k * kt * m1 * m2 * M + kt * c * c * M * M +
	                   k * k * M * M * M) /
	             (4.0 * c * kt * kt * m2 * m2));
}

Test(road_lyapunov, reference_figures_of_table_1_class_c_20_m_s)
{
	const qcar_model m = model_of(qcar_vehicle_table1());
	const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	double rms[QCAR_ROAD_METRIC_COUNT], res;
	cr_assert_eq(qcar_road_lyapunov(&m, &r, rms, &res), QCAR_OK);
	cr_assert(res <= QCAR_ROAD_LYAPUNOV_RESIDUAL_MAX, "residual %g", res);
	/* to the figures quoted: 1.42906 m/s^2, 10.9839 mm, 824.383 N */
	cr_assert(fabs(rms[QCAR_ROAD_BODY_ACC] - 1.42906) <= 0.5e-5, "%.8g", rms[0]);
	cr_assert(fabs(rms[QCAR_ROAD_TRAVEL] * 1e3 - 10.9839) <= 0.5e-4, "%.8g", rms[2]);
	cr_assert(fabs(rms[QCAR_ROAD_TIRE_LOAD] - 824.383) <= 0.5e-3, "%.8g", rms[4]);
	cr_assert(tu_close_rel(rms[QCAR_ROAD_TIRE_LOAD], 192000.0 * rms[QCAR_ROAD_TIRE], 2 * EPS));
	cr_assert(tu_close_rel(rms[QCAR_ROAD_TIRE_LOAD_RATIO],
	                       rms[QCAR_ROAD_TIRE_LOAD] / (362.9 * 9.80665), 4 * EPS));
	/* Wk passes little below 2 Hz and above 20 Hz: less than unweighted */
	cr_assert(rms[QCAR_ROAD_BODY_ACC_WK] < rms[QCAR_ROAD_BODY_ACC]);
	cr_assert(rms[QCAR_ROAD_BODY_ACC_WK] > 0.5 * rms[QCAR_ROAD_BODY_ACC]);
}

Test(road_lyapunov, unweighted_metrics_equal_the_closed_forms)
{
	int n;
	const qcar_vehicle *d = designs(&n);
	for (int i = 0; i < n; i++) {
		const qcar_model m = model_of(d[i]);
		const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_D, 27.0);
		double rms[QCAR_ROAD_METRIC_COUNT], res, acc, travel, tire;
		cr_assert_eq(qcar_road_lyapunov(&m, &r, rms, &res), QCAR_OK);
		cr_assert(res <= QCAR_ROAD_LYAPUNOV_RESIDUAL_MAX, "design %d residual %g", i, res);
		closed_form(&d[i], qcar_road_psd_velocity(&r, 1.0), &acc, &travel, &tire);
		/* backward stable solve of a problem of condition ~ 1 / zeta */
		cr_assert(tu_close_rel(rms[QCAR_ROAD_BODY_ACC], acc, 1e-11), "design %d acc %.3g", i,
		          rms[QCAR_ROAD_BODY_ACC] / acc - 1.0);
		cr_assert(tu_close_rel(rms[QCAR_ROAD_TRAVEL], travel, 1e-11), "design %d travel %.3g",
		          i, rms[QCAR_ROAD_TRAVEL] / travel - 1.0);
		cr_assert(tu_close_rel(rms[QCAR_ROAD_TIRE], tire, 1e-11), "design %d tire %.3g", i,
		          rms[QCAR_ROAD_TIRE] / tire - 1.0);
	}
}

Test(road_lyapunov, variance_times_4_per_class_and_linear_in_speed)
{
	const qcar_model m = model_of(qcar_vehicle_table1());
	double base[QCAR_ROAD_METRIC_COUNT], x[QCAR_ROAD_METRIC_COUNT];
	qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_A, 10.0);
	cr_assert_eq(qcar_road_lyapunov(&m, &r, base, NULL), QCAR_OK);
	for (int c = 1; c < QCAR_ROAD_CLASS_COUNT; c++) {
		r = qcar_road_iso((qcar_road_class)c, 10.0);
		cr_assert_eq(qcar_road_lyapunov(&m, &r, x, NULL), QCAR_OK);
		for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++)
			cr_assert(tu_close_rel(x[k], ldexp(base[k], c), 64 * EPS), "class %d metric %d",
			          c, k);
	}
	const double speeds[] = { 0.5, 3.0, 40.0, 90.0 };
	for (int s = 0; s < 4; s++) {
		r = qcar_road_iso(QCAR_ROAD_CLASS_A, speeds[s]);
		cr_assert_eq(qcar_road_lyapunov(&m, &r, x, NULL), QCAR_OK);
		for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++)
			cr_assert(tu_close_rel(x[k] * x[k], base[k] * base[k] * speeds[s] / 10.0, 64 * EPS),
			          "speed %g metric %d", speeds[s], k);
	}
}

/* Another realisation of the same system: the car with states z1 - q,
 * z2 - q, z1', z2', then the Wk sections of ISO 2631-1 each in
 * controllable canonical form, in cascade; its Lyapunov equation as
 * (I (x) A + A (x) I) vec P = -vec(B W B^T), by the tests' own
 * elimination. */
static double weighted_by_kronecker(const qcar_vehicle *v, double gv)
{
	enum { NC = 4, N = 12 };
	const double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg, k = v->spring_n_m;
	const double c = v->damping_ns_m, kt = v->tire_n_m;
	double a[N][N] = { { 0 } }, b[N] = { 0 }, out[N] = { 0 };
	a[0][2] = 1.0, a[1][3] = 1.0;
	const double acc[NC] = { k / m2, -k / m2, c / m2, -c / m2 };
	a[2][0] = -(kt + k) / m1, a[2][1] = k / m1, a[2][2] = -c / m1, a[2][3] = c / m1;
	for (int j = 0; j < NC; j++)
		a[3][j] = acc[j];
	b[0] = b[1] = -1.0;
	const double w1 = TWO_PI * 0.4, w2 = TWO_PI * 100.0, w3 = TWO_PI * 12.5, w4 = TWO_PI * 12.5;
	const double w5 = TWO_PI * 2.37, w6 = TWO_PI * 3.35;
	/* (n2 s^2 + n1 s + n0) / (s^2 + a1 s + a0) */
	const double sec[4][5] = {
		{ 1.0, 0.0, 0.0, sqrt(2.0) * w1, w1 * w1 },
		{ 0.0, 0.0, w2 * w2, sqrt(2.0) * w2, w2 * w2 },
		{ 0.0, w4 * w4 / w3, w4 * w4, w4 / 0.63, w4 * w4 },
		{ 1.0, w5 / 0.91, w5 * w5, w6 / 0.91, w6 * w6 },
	};
	double in[N];   /* the current section's input as a row over the states */
	for (int j = 0; j < N; j++)
		in[j] = j < NC ? acc[j] : 0.0;
	for (int s = 0; s < 4; s++) {
		const int p = NC + 2 * s;
		const double n2 = sec[s][0], n1 = sec[s][1], n0 = sec[s][2];
		const double a1 = sec[s][3], a0 = sec[s][4];
		a[p][p + 1] = 1.0;
		a[p + 1][p] = -a0, a[p + 1][p + 1] = -a1;
		for (int j = 0; j < N; j++)
			a[p + 1][j] += in[j];
		double y[N];
		for (int j = 0; j < N; j++)
			y[j] = n2 * in[j];
		y[p] += n0 - n2 * a0, y[p + 1] += n1 - n2 * a1;
		for (int j = 0; j < N; j++)
			in[j] = y[j];
	}
	for (int j = 0; j < N; j++)
		out[j] = in[j];
	double *kron = calloc((size_t)N * N * N * N, sizeof *kron);
	double rhs[N * N];
	int piv[N * N];
	cr_assert_not_null(kron);
	/* row (i, j) of A P + P A^T: sum_l a[i][l] P[l][j] + P[i][l] a[j][l] */
	for (int i = 0; i < N; i++)
		for (int j = 0; j < N; j++) {
			const int row = i + N * j;
			for (int l = 0; l < N; l++) {
				kron[row + N * N * (l + N * j)] += a[i][l];
				kron[row + N * N * (i + N * l)] += a[j][l];
			}
			rhs[row] = -0.5 * gv * b[i] * b[j];
		}
	cr_assert_eq(tu_dgesv(N * N, 1, kron, piv, rhs), 0);
	free(kron);
	double var = 0.0;
	for (int i = 0; i < N; i++)
		for (int j = 0; j < N; j++)
			var += out[i] * rhs[i + N * j] * out[j];
	return sqrt(var);
}

Test(road_lyapunov, weighted_acceleration_equals_a_kronecker_solve)
{
	int n;
	const qcar_vehicle *d = designs(&n);
	for (int i = 0; i < n; i++) {
		const qcar_model m = model_of(d[i]);
		const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_B, 15.0);
		double rms[QCAR_ROAD_METRIC_COUNT];
		cr_assert_eq(qcar_road_lyapunov(&m, &r, rms, NULL), QCAR_OK);
		const double want = weighted_by_kronecker(&d[i], qcar_road_psd_velocity(&r, 1.0));
		/* the Kronecker system of the companion forms is the worse
		 * conditioned of the two (entries from 1 to 4e5) */
		cr_assert(tu_close_rel(rms[QCAR_ROAD_BODY_ACC_WK], want, 1e-9), "design %d: %.3g", i,
		          rms[QCAR_ROAD_BODY_ACC_WK] / want - 1.0);
	}
}

/* Designs uniform over the ranges of bench_modes (m1 20-200 kg, m2
 * 100-2000 kg, K 5e3-2e5 N/m, C 50-2e4 N s/m, Kt 5e4-1e6 N/m) from a
 * fixed 64-bit LCG, and the smaller damping ratio of the two modes'
 * uncoupled estimates. */
static qcar_vehicle random_design(unsigned long long *state, double *zeta)
{
	double u[5];
	for (int i = 0; i < 5; i++) {
		*state = *state * 6364136223846793005ull + 1442695040888963407ull;
		u[i] = (double)(*state >> 11) * 0x1p-53;
	}
	const qcar_vehicle v = vehicle(20.0 + 180.0 * u[0], 100.0 + 1900.0 * u[1],
	                               5e3 + 1.95e5 * u[2], 50.0 + 19950.0 * u[3],
	                               5e4 + 9.5e5 * u[4]);
	const double zb = v.damping_ns_m / (2.0 * sqrt(v.spring_n_m * v.body_mass_kg));
	const double zw = v.damping_ns_m /
	                  (2.0 * sqrt((v.spring_n_m + v.tire_n_m) * v.wheel_mass_kg));
	*zeta = fmin(zb, zw);
	return v;
}

/* The direct route (no LAPACK) against the closed forms over many
 * designs: the variances of body_acc and travel are sums of positive
 * terms, exact to a few ulps, so the bound is the solver's own. */
Test(road_lyapunov, direct_route_equals_the_closed_forms_over_random_designs)
{
	unsigned long long state = 12345;
	const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	for (int i = 0; i < 2000; i++) {
		double zeta;
		const qcar_vehicle v = random_design(&state, &zeta);
		const qcar_model m = model_of(v);
		double rms[QCAR_ROAD_METRIC_COUNT], res, acc, travel, tire;
		cr_assert_eq(qcar_road_lyapunov(&m, &r, rms, &res), QCAR_OK);
		cr_assert(res <= QCAR_ROAD_LYAPUNOV_RESIDUAL_MAX, "design %d residual %g", i, res);
		closed_form(&v, qcar_road_psd_velocity(&r, 1.0), &acc, &travel, &tire);
		cr_assert(tu_close_rel(rms[QCAR_ROAD_BODY_ACC], acc, 256 * EPS), "design %d: %.3g", i,
		          rms[QCAR_ROAD_BODY_ACC] / acc - 1.0);
		cr_assert(tu_close_rel(rms[QCAR_ROAD_TRAVEL], travel, 256 * EPS), "design %d: %.3g",
		          i, rms[QCAR_ROAD_TRAVEL] / travel - 1.0);
	}
}

/* The two routes, the direct one and Bartels-Stewart on LAPACK's Schur
 * form, on every metric.  Both are backward stable; their forward errors
 * grow as the damping ratio falls, the Schur route's faster (against the
 * closed forms it is the one that differs), so the bound is 1e-12 for
 * zeta >= 0.1 and 1e-13 / zeta below. */
Test(road_lyapunov, direct_and_schur_routes_agree)
{
	unsigned long long state = 777;
	const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_E, 33.0);
	for (int i = 0; i < 2000; i++) {
		double zeta;
		const qcar_vehicle v = i ? random_design(&state, &zeta) : qcar_vehicle_table1();
		const qcar_model m = model_of(v);
		double a[QCAR_ROAD_METRIC_COUNT], b[QCAR_ROAD_METRIC_COUNT], ra, rb;
		cr_assert_eq(qcar_road_lyapunov(&m, &r, a, &ra), QCAR_OK);
		cr_assert_eq(qcar_road_lyapunov_schur(&m, &r, b, &rb), QCAR_OK);
		cr_assert(ra <= QCAR_ROAD_LYAPUNOV_RESIDUAL_MAX, "design %d residual %g", i, ra);
		cr_assert(rb <= QCAR_ROAD_LYAPUNOV_RESIDUAL_MAX, "design %d residual %g", i, rb);
		const double tol = i ? fmax(1e-12, 1e-13 / zeta) : 1e-12;
		for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++)
			cr_assert(tu_close_rel(a[k], b[k], tol), "design %d metric %d: %.3g", i, k,
			          a[k] / b[k] - 1.0);
	}
}

/* m1 = 1e-300 kg under a 1e10 N/m tire: Kt / m1 overflows, so there is
 * no state matrix (qcar_model_init refuses the vehicle, the model is made
 * by hand), but the metrics, from the parameters, are finite: the direct
 * route gives them, the same with or without the residual, which cannot
 * be formed and is +INFINITY. */
Test(road_lyapunov, metrics_without_a_state_matrix_and_an_infinite_residual)
{
	qcar_model m;
	memset(&m, 0, sizeof m);
	m.vehicle = vehicle(1e-300, 317.5, 22000.0, 1520.0, 1e10);
	cr_assert_neq(qcar_model_init(&(qcar_model){ 0 }, &m.vehicle), QCAR_OK);
	const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	double a[QCAR_ROAD_METRIC_COUNT], b[QCAR_ROAD_METRIC_COUNT], res = 0.0, acc, travel, tire;
	cr_assert_eq(qcar_road_lyapunov(&m, &r, a, NULL), QCAR_OK);
	cr_assert_eq(qcar_road_lyapunov(&m, &r, b, &res), QCAR_OK);
	cr_expect(isinf(res) && res > 0.0, "residual %g", res);
	for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++)
		cr_expect_eq(a[k], b[k], "metric %d", k);
	closed_form(&m.vehicle, qcar_road_psd_velocity(&r, 1.0), &acc, &travel, &tire);
	cr_expect(tu_close_rel(a[QCAR_ROAD_BODY_ACC], acc, 8 * EPS), "%.17g %.17g", a[0], acc);
	cr_expect(tu_close_rel(a[QCAR_ROAD_TRAVEL], travel, 8 * EPS));
	cr_expect(tu_close_rel(a[QCAR_ROAD_TIRE], tire, 8 * EPS));
	cr_expect(a[QCAR_ROAD_BODY_ACC_WK] > 0.0 && a[QCAR_ROAD_BODY_ACC_WK] < a[QCAR_ROAD_BODY_ACC]);
}

/* What both Lyapunov routes refuse, each with rms left untouched. */
typedef qcar_status (*lyapunov_route)(const qcar_model *, const qcar_road *, double *, double *);

static void lyapunov_refusals(lyapunov_route route)
{
	const qcar_model m = model_of(qcar_vehicle_table1());
	qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	double rms[QCAR_ROAD_METRIC_COUNT] = { 7.0 };
	cr_assert_eq(route(NULL, &r, rms, NULL), QCAR_EINVAL);
	cr_assert_eq(route(&m, NULL, rms, NULL), QCAR_EINVAL);
	cr_assert_eq(route(&m, &r, NULL, NULL), QCAR_EINVAL);
	r.waviness = 2.5;
	cr_assert_eq(route(&m, &r, rms, NULL), QCAR_EINVAL);
	r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0), r.band_hi_cyc_m = 2.83;
	cr_assert_eq(route(&m, &r, rms, NULL), QCAR_EINVAL);
	r = qcar_road_iso(QCAR_ROAD_CLASS_C, -1.0);
	cr_assert_eq(route(&m, &r, rms, NULL), QCAR_ERANGE);
	const qcar_model undamped = model_of(vehicle(45.4, 317.5, 22000.0, 0.0, 192000.0));
	r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	cr_assert_eq(route(&undamped, &r, rms, NULL), QCAR_ENONFINITE);
	cr_assert_eq(rms[0], 7.0, "rms untouched on failure");
}

Test(road_lyapunov, schur_route_refusals)
{
	lyapunov_refusals(qcar_road_lyapunov_schur);
}

Test(road_lyapunov, refusals)
{
	lyapunov_refusals(qcar_road_lyapunov);
}

/* ---- quadrature ---- */

/* ---- 60-digit references (tests/reference/road_reference.py) ----
 * The route's own figures, measured: the unweighted metrics within 1.7
 * eps of every reference; body_acc_wk within 0.7 eps wherever Wk passes
 * more than 1/100 of body_acc (the sum over Wk's poles in long double),
 * 84 eps (1.9e-14) and 1.2e-12 where it passes 1/500 and 1/5000 of it at
 * damping ratios of 1e-11 and below: the cancellation of the sum, a
 * body's acceleration far below Wk's high-pass.  The route in Wk's real
 * Schur form was 0.6 to 190 eps off where Wk passes more than 1/100,
 * 2.1e4 eps and 6.8e-10 at 1/500 and 1/5000; before the car's block was
 * taken in closed form, sweep_2847 failed ("result is not finite") and
 * heavy_wheel_locked was 7e-9 off in body_acc_wk. */
static double weighted_tolerance(const struct road_ref *ref)
{
	const double passed = ref->rms[QCAR_ROAD_BODY_ACC_WK] / ref->rms[QCAR_ROAD_BODY_ACC];
	return passed > 1e-2 ? 4 * EPS : passed > 1e-3 ? 512 * EPS : 1e-11;
}

Test(road_lyapunov, direct_route_equals_the_60_digit_references)
{
	const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	for (int i = 0; i < ROAD_REF_COUNT; i++) {
		const struct road_ref *ref = &road_ref[i];
		const qcar_model m = model_of(vehicle(ref->m1, ref->m2, ref->k, ref->c, ref->kt));
		double rms[QCAR_ROAD_METRIC_COUNT], res;
		cr_assert_eq(qcar_road_lyapunov(&m, &r, rms, &res), QCAR_OK, "%s", ref->name);
		cr_expect(res <= QCAR_ROAD_LYAPUNOV_RESIDUAL_MAX, "%s: residual %g", ref->name, res);
		for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++) {
			const double tol = k == QCAR_ROAD_BODY_ACC_WK ? weighted_tolerance(ref) : 8 * EPS;
			cr_expect(tu_close_rel(rms[k], ref->rms[k], tol), "%s %s: %.17g against %.17g",
			          ref->name, qcar_road_metric_name((qcar_road_metric)k), rms[k],
			          ref->rms[k]);
		}
	}
}

/* Designs of the sweep's ranges, among them those of the golden cases and
 * the six of 10^6 where the route in Wk's real Schur form was furthest
 * off (17 to 32 eps): body_acc_wk within 2 eps of the 60-digit solution
 * (measured 0.8; the rounding of the road's intensity W, the same for
 * every metric, beside a correctly rounded result). */
Test(road_lyapunov, weighted_acceleration_within_2_eps_over_the_sweep_references)
{
	const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	for (int i = 0; i < ROAD_REF_SWEEP_COUNT; i++) {
		const struct road_ref *ref = &road_ref_sweep[i];
		const qcar_model m = model_of(vehicle(ref->m1, ref->m2, ref->k, ref->c, ref->kt));
		double rms[QCAR_ROAD_METRIC_COUNT], res;
		cr_assert_eq(qcar_road_lyapunov(&m, &r, rms, &res), QCAR_OK, "%s", ref->name);
		cr_expect(res <= QCAR_ROAD_LYAPUNOV_RESIDUAL_MAX, "%s: residual %g", ref->name, res);
		for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++) {
			const double tol = k == QCAR_ROAD_BODY_ACC_WK ? 2 * EPS : 8 * EPS;
			cr_expect(tu_close_rel(rms[k], ref->rms[k], tol), "%s %s: %.17g against %.17g",
			          ref->name, qcar_road_metric_name((qcar_road_metric)k), rms[k],
			          ref->rms[k]);
		}
	}
}

/* The quadrature on every reference.  The locked damper of sweep_2847
 * has its mode at zeta = 1.3e-9 at sqrt(Kt / (m1 + m2)), where the
 * estimate of zeta to first order in C (0.5) saw nothing: the 1024
 * intervals ran out (QCAR_ENOCONVERGE).  At zeta of 1e-11 and below the
 * rounding at the peak exceeded the Kronrod estimates: heavy_wheel_locked,
 * light_wheel_mode, ratio_1e5 and ratio_1e-5 were 2 to 34 times their
 * bound off.  Now each converges, every value within its bound (at most
 * 0.27 of it, measured). */
Test(road_quadrature, every_reference_within_its_bound)
{
	const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	for (int i = 0; i < ROAD_REF_COUNT; i++) {
		const struct road_ref *ref = &road_ref[i];
		const qcar_model m = model_of(vehicle(ref->m1, ref->m2, ref->k, ref->c, ref->kt));
		qcar_road_quad q;
		cr_assert_eq(qcar_road_quadrature(&m, &r, &q), QCAR_OK, "%s", ref->name);
		for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++)
			cr_expect(fabs(q.rms[k] - ref->rms[k]) <= q.rms_err[k] + 4 * EPS * ref->rms[k],
			          "%s %s: %.17g against %.17g, bound %.3g", ref->name,
			          qcar_road_metric_name((qcar_road_metric)k), q.rms[k], ref->rms[k],
			          q.rms_err[k]);
	}
}

Test(road_quadrature, agrees_with_lyapunov_within_its_bound)
{
	int n;
	const qcar_vehicle *d = designs(&n);
	for (int i = 0; i < n; i++) {
		const qcar_model m = model_of(d[i]);
		const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
		double exact[QCAR_ROAD_METRIC_COUNT];
		qcar_road_quad q;
		cr_assert_eq(qcar_road_lyapunov(&m, &r, exact, NULL), QCAR_OK);
		cr_assert_eq(qcar_road_quadrature(&m, &r, &q), QCAR_OK, "design %d", i);
		for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++) {
			const double diff = fabs(q.rms[k] - exact[k]);
			cr_assert(diff <= 1e-8 * exact[k], "design %d %s: %.3g", i,
			          qcar_road_metric_name((qcar_road_metric)k), diff / exact[k]);
			/* the bound holds, beside the Lyapunov solve's own rounding */
			cr_assert(diff <= q.rms_err[k] + 1e-13 * exact[k], "design %d %s: %.3g > %.3g", i,
			          qcar_road_metric_name((qcar_road_metric)k), diff, q.rms_err[k]);
			cr_assert(q.rms_err[k] <= 1e-10 * exact[k], "design %d %s: bound %.3g", i,
			          qcar_road_metric_name((qcar_road_metric)k), q.rms_err[k] / exact[k]);
		}
		cr_assert(q.intervals > 0 && q.intervals <= QCAR_ROAD_QUAD_MAX_INTERVALS);
		cr_assert(q.evaluations >= 15 * q.intervals);
	}
}

/* Lightly damped vehicles: a peak 1e-9 wide, which the undamped cuts
 * alone missed until the interval limit (QCAR_ENOCONVERGE), and a PSD
 * rounded to eps / zeta near it.  Quadrature converges to its rounding
 * floor and agrees with the Lyapunov route (a different algorithm, the
 * same linear system) within its bound. */
Test(road_quadrature, lightly_damped_peaks_are_found_within_the_bound)
{
	const qcar_vehicle v[] = {
		{ 376.87, 14221.2, 1.08e6, 2.856, 6172 },   /* body zeta 4.6e-9 */
		{ 45.4, 317.5, 22000, 1e-3, 192000 },        /* Table 1, C 1e-3 */
		{ 45.4, 317.5, 22000, 1.0, 192000 },
	};
	const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
		const qcar_model m = model_of(v[i]);
		double exact[QCAR_ROAD_METRIC_COUNT];
		qcar_road_quad q;
		cr_assert_eq(qcar_road_lyapunov(&m, &r, exact, NULL), QCAR_OK);
		cr_assert_eq(qcar_road_quadrature(&m, &r, &q), QCAR_OK, "vehicle %zu", i);
		for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++) {
			const double diff = fabs(q.rms[k] - exact[k]);
			cr_expect(diff <= q.rms_err[k] + 1e-12 * exact[k] && q.rms_err[k] <= 1e-6 * exact[k],
			          "vehicle %zu %s: |quad - lyap| %.3g, bound %.3g (relative)", i,
			          qcar_road_metric_name((qcar_road_metric)k), diff / exact[k],
			          q.rms_err[k] / exact[k]);
		}
	}
}

/* |H|^2 from the road displacement, from the closed-form transfer
 * functions of equation (1) (doc/theory-road.md), times G(f) and |Wk|^2
 * as ISO writes them: the PSDs of body_acc, body_acc_wk, travel, tire. */
static void psd_closed(const qcar_vehicle *v, const qcar_road *r, double f, double psd[4])
{
	const double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg, k = v->spring_n_m;
	const double c = v->damping_ns_m, kt = v->tire_n_m, M = m1 + m2;
	const double complex s = CMPLX(0.0, TWO_PI * f);
	const double complex den = m1 * m2 * s * s * s * s + c * M * s * s * s +
	                           (k * M + m2 * kt) * s * s + c * kt * s + k * kt;
	const double complex acc = s * s * kt * (c * s + k) / den;
	const double complex travel = -kt * m2 * s * s / den;
	const double complex tire = -s * s * (m1 * m2 * s * s + c * M * s + k * M) / den;
	const double g = r->gd0_m3 * pow(f / r->speed_m_s / 0.1, -r->waviness) / r->speed_m_s;
	const double wk = cabs(wk_iso(f));
	psd[0] = cabs(acc) * cabs(acc) * g;
	psd[1] = psd[0] * wk * wk;
	psd[2] = cabs(travel) * cabs(travel) * g;
	psd[3] = cabs(tire) * cabs(tire) * g;
}

/* Trapezoidal rule in u = ln f over [lo, hi]: the integrand is analytic
 * in a strip about the real axis and decays exponentially at both ends,
 * so the rule converges geometrically (to rounding at this step). */
static void trapezoid(const qcar_vehicle *v, const qcar_road *r, double lo, double hi,
                      double var[4])
{
	const double h = 0.01;
	for (int m = 0; m < 4; m++)
		var[m] = 0.0;
	for (double u = lo; u <= hi; u += h) {
		double p[4];
		psd_closed(v, r, exp(u), p);
		for (int m = 0; m < 4; m++)
			var[m] += h * p[m] * exp(u);
	}
}

Test(road_quadrature, any_waviness_matches_a_trapezoidal_rule)
{
	const double ws[] = { 1.5, 2.5, 3.0, 4.0 };
	const qcar_vehicle v[2] = { qcar_vehicle_table1(), vehicle(30.0, 500.0, 60000.0, 3000.0,
	                                                            250000.0) };
	const int metric[4] = { QCAR_ROAD_BODY_ACC, QCAR_ROAD_BODY_ACC_WK, QCAR_ROAD_TRAVEL,
	                        QCAR_ROAD_TIRE };
	for (int d = 0; d < 2; d++)
		for (int i = 0; i < 4; i++) {
			const qcar_model m = model_of(v[d]);
			const qcar_road r = { 256e-6, ws[i], 20.0, 0.0, INFINITY };
			qcar_road_quad q;
			double var[4];
			cr_assert_eq(qcar_road_quadrature(&m, &r, &q), QCAR_OK);
			trapezoid(&v[d], &r, -60.0, 60.0, var);
			for (int k = 0; k < 4; k++) {
				const double want = sqrt(var[k]), got = q.rms[metric[k]];
				cr_assert(tu_close_rel(got, want, 1e-10), "design %d w %g %s: %.3g", d, ws[i],
				          qcar_road_metric_name((qcar_road_metric)metric[k]), got / want - 1.0);
				cr_assert(q.rms_err[metric[k]] <= 1e-9 * got);
			}
		}
}

/* Near the ends of the range of w, a good part of the variance lies in
 * the tails that are integrated as power laws: w = 1.3 leaves the tire
 * deflection's PSD falling as f^-1.3, w = 4.7 the body's rising as f^0.7
 * towards f = 0.  The trapezoidal rule then needs a range of e^+-140. */
Test(road_quadrature, slowly_decaying_tails_match_a_trapezoidal_rule)
{
	const qcar_model m = model_of(qcar_vehicle_table1());
	const qcar_vehicle v = qcar_vehicle_table1();
	const double ws[2] = { 1.3, 4.7 };
	const int metric[4] = { QCAR_ROAD_BODY_ACC, QCAR_ROAD_BODY_ACC_WK, QCAR_ROAD_TRAVEL,
	                        QCAR_ROAD_TIRE };
	for (int i = 0; i < 2; i++) {
		const qcar_road r = { 256e-6, ws[i], 20.0, 0.0, INFINITY };
		qcar_road_quad q;
		double var[4];
		cr_assert_eq(qcar_road_quadrature(&m, &r, &q), QCAR_OK);
		trapezoid(&v, &r, -140.0, 150.0, var);
		for (int k = 0; k < 4; k++) {
			const double want = sqrt(var[k]), got = q.rms[metric[k]];
			cr_assert(tu_close_rel(got, want, 1e-10), "w %g %s: %.3g", ws[i],
			          qcar_road_metric_name((qcar_road_metric)metric[k]), got / want - 1.0);
			cr_assert(fabs(got - want) <= q.rms_err[metric[k]] + 1e-13 * want);
		}
	}
}

static double variance_in_band(const qcar_model *m, double w, double lo, double hi, int metric)
{
	const qcar_road r = { 256e-6, w, 20.0, lo, hi };
	qcar_road_quad q;
	cr_assert_eq(qcar_road_quadrature(m, &r, &q), QCAR_OK, "band %g %g", lo, hi);
	return q.rms[metric] * q.rms[metric];
}

Test(road_quadrature, bands_add_up_to_the_whole_road)
{
	const qcar_model m = model_of(qcar_vehicle_table1());
	const qcar_road white = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	double exact[QCAR_ROAD_METRIC_COUNT];
	cr_assert_eq(qcar_road_lyapunov(&m, &white, exact, NULL), QCAR_OK);
	/* cuts inside the tails, at resonances and in between */
	const double cut[] = { 0.0, 1e-12, 0.011, 0.06, 0.5, 2.83, 1e9, INFINITY };
	for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++) {
		double sum = 0.0;
		for (int i = 0; i + 1 < 8; i++)
			sum += variance_in_band(&m, 2.0, cut[i], cut[i + 1], k);
		cr_assert(tu_close_rel(sum, exact[k] * exact[k], 1e-10), "%s: %.3g",
		          qcar_road_metric_name((qcar_road_metric)k), sum / (exact[k] * exact[k]) - 1.0);
	}
	/* and for a road that is not white, against the unbanded quadrature */
	for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++) {
		const double whole = variance_in_band(&m, 3.0, 0.0, INFINITY, k);
		const double parts = variance_in_band(&m, 3.0, 0.0, 0.011, k) +
		                     variance_in_band(&m, 3.0, 0.011, 2.83, k) +
		                     variance_in_band(&m, 3.0, 2.83, INFINITY, k);
		cr_assert(tu_close_rel(parts, whole, 1e-10));
	}
}

Test(road_quadrature, divergent_and_undamped_refused)
{
	const qcar_model m = model_of(qcar_vehicle_table1());
	qcar_road_quad q;
	q.rms[0] = 7.0;
	qcar_road r = { 256e-6, 1.0, 20.0, 0.0, INFINITY };
	cr_assert_eq(qcar_road_quadrature(&m, &r, &q), QCAR_ERANGE);
	r.band_hi_cyc_m = 2.83;
	cr_assert_eq(qcar_road_quadrature(&m, &r, &q), QCAR_OK, "a band closes the integral");
	r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	const qcar_model undamped = model_of(vehicle(45.4, 317.5, 22000.0, 0.0, 192000.0));
	q.rms[0] = 7.0;
	cr_assert_eq(qcar_road_quadrature(&undamped, &r, &q), QCAR_ENONFINITE);
	cr_assert_eq(q.rms[0], 7.0);
	cr_assert_eq(qcar_road_quadrature(NULL, &r, &q), QCAR_EINVAL);
	cr_assert_eq(qcar_road_quadrature(&m, NULL, &q), QCAR_EINVAL);
	cr_assert_eq(qcar_road_quadrature(&m, &r, NULL), QCAR_EINVAL);
}

Test(road_psd, response_psd_equals_the_closed_form)
{
	int n;
	const qcar_vehicle *d = designs(&n);
	for (int i = 0; i < n; i++) {
		const qcar_model m = model_of(d[i]);
		const qcar_road r = { 64e-6, 2.7, 17.0, 0.0, INFINITY };
		for (double f = 0.02; f < 2000.0; f *= 1.7) {
			double got[QCAR_ROAD_METRIC_COUNT], want[4];
			cr_assert_eq(qcar_road_psd_response(&m, &r, f, got), QCAR_OK);
			psd_closed(&d[i], &r, f, want);
			const int metric[4] = { QCAR_ROAD_BODY_ACC, QCAR_ROAD_BODY_ACC_WK,
			                        QCAR_ROAD_TRAVEL, QCAR_ROAD_TIRE };
			for (int k = 0; k < 4; k++)
				cr_assert(tu_close_rel(got[metric[k]], want[k], 1e-11), "design %d %g Hz %s",
				          i, f, qcar_road_metric_name((qcar_road_metric)metric[k]));
			const double kt = d[i].tire_n_m;
			const double w = (d[i].wheel_mass_kg + d[i].body_mass_kg) * 9.80665;
			cr_assert(tu_close_rel(got[QCAR_ROAD_TIRE_LOAD], kt * kt * want[3], 1e-11));
			cr_assert(tu_close_rel(got[QCAR_ROAD_TIRE_LOAD_RATIO], kt * kt * want[3] / (w * w),
			                       1e-11));
		}
	}
	const qcar_model m = model_of(qcar_vehicle_table1());
	const qcar_road r = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	double p[QCAR_ROAD_METRIC_COUNT];
	cr_assert_eq(qcar_road_psd_response(&m, &r, 0.0, p), QCAR_EINVAL);
	cr_assert_eq(qcar_road_psd_response(&m, NULL, 1.0, p), QCAR_EINVAL);
	const qcar_road bad = { 256e-6, 6.0, 20.0, 0.0, INFINITY };
	cr_assert_eq(qcar_road_psd_response(&m, &bad, 1.0, p), QCAR_ERANGE);
}

Test(road_metrics, names_units_and_contact)
{
	static const char *const name[] = { "body_acc", "body_acc_wk", "travel", "tire",
		                                "tire_load", "tire_load_ratio" };
	static const char *const unit[] = { "m/s^2", "m/s^2", "m", "m", "N", "1" };
	for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++) {
		cr_assert_str_eq(qcar_road_metric_name((qcar_road_metric)k), name[k]);
		cr_assert_str_eq(qcar_road_metric_unit((qcar_road_metric)k), unit[k]);
	}
	cr_assert_null(qcar_road_metric_name(QCAR_ROAD_METRIC_COUNT));
	/* P(|Z| > 3) and P(|Z| > 2) of a standard normal */
	cr_assert(fabs(qcar_road_contact_loss_probability(1.0 / 3.0) - 2.699796063e-3) <= 1e-12);
	cr_assert(fabs(qcar_road_contact_loss_probability(0.5) - 4.550026390e-2) <= 1e-11);
	cr_assert_eq(qcar_road_contact_loss_probability(0.0), 0.0);
	cr_assert(isnan(qcar_road_contact_loss_probability(-1.0)));
}
