/* test_identify.c - peak picking and half-power damping on curves whose
 * peaks are known in closed form, and modes identified from the
 * transmissibilities against the eigen-analysis. */
#include <criterion/criterion.h>

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "core/core_private.h"
#include "testutil.h"

/* A Gaussian in f is a parabola in log magnitude: the interpolation is
 * exact whatever the bin offset. */
Test(identify, gaussian_peak_is_located_exactly)
{
	enum { N = 200 };
	double f[N], mag[N];
	const double f0 = 7.3141, s = 0.9, df = 0.1;
	for (int k = 0; k < N; k++) {
		f[k] = df * k;
		mag[k] = 2.5 * exp(-pow((f[k] - f0) / s, 2));
	}
	qcar_spectrum_peak p[4];
	size_t n = 99;
	cr_assert_eq(qcar_spectrum_identify_peaks(f, mag, NULL, N, p, 4, &n), QCAR_OK);
	cr_assert_eq(n, 1);
	cr_expect(tu_close_rel(p[0].f_hz, f0, 64 * DBL_EPSILON), "%.17g", p[0].f_hz);
	cr_expect(tu_close_rel(p[0].mag, 2.5, 64 * DBL_EPSILON), "%.17g", p[0].mag);
	cr_expect_eq(p[0].bin, 73);
	cr_expect_eq(p[0].sides, 2);
	/* Half power at f0 +- s sqrt(ln 2 / 2); the chord in log magnitude
	 * between bins misses the parabola -(f - f0)^2 / s^2 by at most
	 * (2 / s^2) df^2 / 8 in log, i.e. a frequency error below that over
	 * the slope |d ln m / df| = 2 h / s^2 there. */
	double h = s * sqrt(log(2.0) / 2.0);
	double slope = 2.0 * h / (s * s);
	double tol = df * df / (4.0 * s * s) / slope;
	cr_expect_leq(fabs(p[0].f_lo_hz - (f0 - h)), tol, "%g", p[0].f_lo_hz - (f0 - h));
	cr_expect_leq(fabs(p[0].f_hi_hz - (f0 + h)), tol, "%g", p[0].f_hi_hz - (f0 + h));
	cr_expect(tu_close_rel(p[0].zeta, h / f0, 2.0 * tol / (2.0 * h)));
}

/* |H| of a one-degree-of-freedom oscillator, 1 / |1 - r^2 + 2 j zeta r|:
 * the maximum is at r = sqrt(1 - 2 zeta^2) with value 1 / (2 zeta
 * sqrt(1 - zeta^2)), and the half-power points satisfy
 * r^2 = 1 - 2 zeta^2 -+ 2 zeta sqrt(1 - zeta^2) (hand-derived from
 * |H|^2 = peak^2 / 2). */
static void sdof(double fn, double zeta, double df, int n, double *f, double *mag)
{
	for (int k = 0; k < n; k++) {
		f[k] = df * k;
		double r = f[k] / fn;
		mag[k] = 1.0 / cabs(CMPLX(1.0 - r * r, 2.0 * zeta * r));
	}
}

Test(identify, one_degree_of_freedom_resonance)
{
	enum { N = 50000 };
	static double f[N], mag[N];
	const double fn = 10.0;
	const double zetas[] = { 0.005, 0.02, 0.1, 0.3 };
	for (int i = 0; i < 4; i++) {
		double z = zetas[i];
		double df = fn * z / 20.0;   /* 40 bins across the half-power band */
		sdof(fn, z, df, N, f, mag);
		qcar_spectrum_peak p;
		size_t n;
		cr_assert_eq(qcar_spectrum_identify_peaks(f, mag, NULL, N, &p, 1, &n), QCAR_OK);
		cr_assert_eq(n, 1, "zeta %g", z);
		double r_peak = sqrt(1.0 - 2.0 * z * z);
		double a = 2.0 * z * sqrt(1.0 - z * z);
		double r_lo = sqrt(1.0 - 2.0 * z * z - a), r_hi = sqrt(1.0 - 2.0 * z * z + a);
		/* The log magnitude is not a parabola: a bin-offset error of a
		 * few thousandths of the half-power band, df = band / 40. */
		cr_expect_leq(fabs(p.f_hz - fn * r_peak), 0.1 * df, "zeta %g: %g", z,
		              p.f_hz - fn * r_peak);
		cr_expect(tu_close_rel(p.mag, 1.0 / a, 1e-3), "zeta %g: %g", z, p.mag);
		cr_expect_leq(fabs(p.f_lo_hz - fn * r_lo), 0.05 * df);
		cr_expect_leq(fabs(p.f_hi_hz - fn * r_hi), 0.05 * df);
		/* The half-power estimate itself is (r_hi - r_lo) / (2 r_peak),
		 * which approaches zeta as zeta -> 0: */
		double hp = (r_hi - r_lo) / (2.0 * r_peak);
		cr_expect(tu_close_rel(p.zeta, hp, 5e-3), "zeta %g: %g vs %g", z, p.zeta, hp);
		if (z <= 0.02)
			cr_expect(tu_close_rel(p.zeta, z, 2e-3), "zeta %g: %g", z, p.zeta);
	}
}

Test(identify, masked_bins_are_stepped_over)
{
	enum { N = 400 };
	double f[N], mag[N], clean[N];
	unsigned char mask[N] = { 0 };
	sdof(5.0, 0.05, 0.025, N, f, clean);
	qcar_spectrum_peak ref, p;
	size_t n;
	cr_assert_eq(qcar_spectrum_identify_peaks(f, clean, NULL, N, &ref, 1, &n), QCAR_OK);
	/* Spoil bins on the way down to the half-power points, as the nulls
	 * of the pulse spoil the measured transmissibility, and mask them. */
	for (int k = 0; k < N; k++)
		mag[k] = clean[k];
	for (int k = 185; k < 190; k++) {
		mag[k] = 1e3;
		mask[k] = 1;
	}
	for (int k = 205; k < 208; k++) {
		mag[k] = 0.0;
		mask[k] = 1;
	}
	cr_assert_eq(qcar_spectrum_identify_peaks(f, mag, mask, N, &p, 1, &n), QCAR_OK);
	cr_assert_eq(n, 1);
	cr_expect(tu_close_rel(p.f_hz, ref.f_hz, 1e-12));
	cr_expect_eq(p.sides, 2);
	/* Crossings now interpolated over the wider gaps: within a bin. */
	cr_expect_leq(fabs(p.f_lo_hz - ref.f_lo_hz), 0.025);
	cr_expect_leq(fabs(p.f_hi_hz - ref.f_hi_hz), 0.025);
	/* Unmasked, the spike is the largest peak. */
	qcar_spectrum_peak two[2];
	cr_assert_eq(qcar_spectrum_identify_peaks(f, mag, NULL, N, two, 2, &n), QCAR_OK);
	cr_expect_geq(two[0].mag, 1e3);
}

Test(identify, shoulders_and_monotonic_curves_are_not_peaks)
{
	enum { N = 100 };
	double f[N], mag[N];
	qcar_spectrum_peak p[2];
	size_t n = 9;
	for (int k = 0; k < N; k++) {
		f[k] = k;
		mag[k] = 1.0 / (1.0 + k);
	}
	cr_assert_eq(qcar_spectrum_identify_peaks(f, mag, NULL, N, p, 2, &n), QCAR_OK);
	cr_expect_eq(n, 0);
	/* A bump of less than 3 dB on a slope. */
	for (int k = 0; k < N; k++)
		mag[k] = 1.0 + 0.2 * exp(-pow((k - 50) / 5.0, 2));
	cr_assert_eq(qcar_spectrum_identify_peaks(f, mag, NULL, N, p, 2, &n), QCAR_OK);
	cr_expect_eq(n, 0);
	/* max_peaks 0 reports nothing. */
	for (int k = 0; k < N; k++)
		mag[k] = exp(-pow((k - 50) / 5.0, 2));
	cr_assert_eq(qcar_spectrum_identify_peaks(f, mag, NULL, N, NULL, 0, &n), QCAR_OK);
	cr_expect_eq(n, 0);
}

Test(identify, the_largest_peaks_first)
{
	enum { N = 300 };
	double f[N], mag[N];
	for (int k = 0; k < N; k++) {
		f[k] = k;
		mag[k] = 1e-3 + 1.0 * exp(-pow((k - 40) / 4.0, 2)) + 3.0 * exp(-pow((k - 150) / 4.0, 2)) +
		         2.0 * exp(-pow((k - 250) / 4.0, 2));
	}
	qcar_spectrum_peak p[2];
	size_t n;
	cr_assert_eq(qcar_spectrum_identify_peaks(f, mag, NULL, N, p, 2, &n), QCAR_OK);
	cr_assert_eq(n, 2);
	cr_expect_eq(p[0].bin, 150);
	cr_expect_eq(p[1].bin, 250);
}

Test(identify, bad_arguments_are_refused)
{
	double f[3] = { 0, 1, 2 }, m[3] = { 0, 1, 0 };
	double complex h[3] = { 0 };
	qcar_spectrum_peak p;
	qcar_identified_mode modes[QCAR_NSTATE / 2];
	size_t n;
	cr_expect_eq(qcar_spectrum_identify_peaks(f, m, NULL, 2, &p, 1, &n), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_identify_peaks(NULL, m, NULL, 3, &p, 1, &n), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_identify_peaks(f, NULL, NULL, 3, &p, 1, &n), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_identify_peaks(f, m, NULL, 3, NULL, 1, &n), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_identify_peaks(f, m, NULL, 3, &p, 1, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_identify_modes(f, h, h, NULL, 2, modes, &n), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_identify_modes(f, NULL, h, NULL, 3, modes, &n), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_identify_modes(f, h, NULL, NULL, 3, modes, &n), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_identify_modes(f, h, h, NULL, 3, NULL, &n), QCAR_EINVAL);
	cr_expect_eq(qcar_spectrum_identify_modes(f, h, h, NULL, 3, modes, NULL), QCAR_EINVAL);
}

/* Transmissibilities derived by hand from equation (1) with z = Z e^{st}:
 *   (m2 s^2 + C s + K) z2 = (C s + K) z1
 *   (m1 s^2 + C s + K + Kt) z1 - (C s + K) z2 = Kt q
 * so z2/q = Kt (C s + K) / p(s) and z1/q = Kt (m2 s^2 + C s + K) / p(s),
 * p(s) = (m1 s^2 + C s + K + Kt)(m2 s^2 + C s + K) - (C s + K)^2. */
static void hand_frf(const qcar_vehicle *v, double f_hz, double complex *body,
                     double complex *wheel)
{
	double complex s = CMPLX(0.0, CORE_TWO_PI * f_hz);
	double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg, k = v->spring_n_m,
	       c = v->damping_ns_m, kt = v->tire_n_m;
	double complex coupling = c * s + k;
	double complex p = (m1 * s * s + c * s + k + kt) * (m2 * s * s + c * s + k) -
	                   coupling * coupling;
	*body = kt * coupling / p;
	*wheel = kt * (m2 * s * s + c * s + k) / p;
}

static void eigen(const qcar_vehicle *v, qcar_modes *modes)
{
	qcar_model model;
	cr_assert_eq(qcar_model_init(&model, v), QCAR_OK);
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	cr_assert_not_null(ws);
	cr_assert_eq(qcar_modes_compute(&model, modes, ws), QCAR_OK);
	qcar_modes_workspace_free(ws);
}

static const qcar_pole *eigen_pole(const qcar_modes *modes, qcar_mode_label label)
{
	for (int i = 0; i < QCAR_NSTATE; i++)
		if (modes->pole[i].label == label && modes->pole[i].im > 0.0)
			return &modes->pole[i];
	return NULL;
}

/* Identification on the exact transmissibilities, sampled every df. */
static void identify_exact(const qcar_vehicle *v, double df, double f_tol, double zeta_tol,
                           double zeta_tol_wheel)
{
	enum { N = 20000 };
	static double f[N];
	static double complex hb[N], hw[N];
	for (int k = 0; k < N; k++) {
		f[k] = df * k;
		hand_frf(v, f[k], &hb[k], &hw[k]);
	}
	qcar_identified_mode found[QCAR_NSTATE / 2];
	size_t n;
	cr_assert_eq(qcar_spectrum_identify_modes(f, hb, hw, NULL, N, found, &n), QCAR_OK);
	cr_assert_eq(n, 2);
	qcar_modes modes;
	eigen(v, &modes);
	cr_expect_eq(found[0].label, QCAR_MODE_BODY);
	cr_expect_eq(found[0].source, QCAR_SIG_BODY);
	cr_expect_eq(found[1].label, QCAR_MODE_WHEEL_HOP);
	cr_expect_eq(found[1].source, QCAR_SIG_WHEEL);
	const qcar_pole *body = eigen_pole(&modes, QCAR_MODE_BODY);
	const qcar_pole *wheel = eigen_pole(&modes, QCAR_MODE_WHEEL_HOP);
	cr_assert(body && wheel);
	cr_expect(tu_close_rel(found[0].peak.f_hz, body->fd_hz, f_tol), "body %g vs %g Hz",
	          found[0].peak.f_hz, body->fd_hz);
	cr_expect(tu_close_rel(found[1].peak.f_hz, wheel->fd_hz, f_tol), "wheel %g vs %g Hz",
	          found[1].peak.f_hz, wheel->fd_hz);
	cr_expect(tu_close_rel(found[0].peak.zeta, body->zeta, zeta_tol), "body zeta %g vs %g",
	          found[0].peak.zeta, body->zeta);
	cr_expect(tu_close_rel(found[1].peak.zeta, wheel->zeta, zeta_tol_wheel),
	          "wheel zeta %g vs %g", found[1].peak.zeta, wheel->zeta);
	cr_expect_gt(found[0].body_wheel_ratio, 1.0);
	cr_expect_lt(found[1].body_wheel_ratio, 1.0);
}

/* Light damping (C = 100 N s/m, zeta 1.6 % for both modes): the
 * half-power method is accurate to O(zeta^2) and the peak sits at the
 * damped frequency within O(zeta^2): 0.1 % and 1 % are generous. */
Test(identify, lightly_damped_vehicle_from_exact_transmissibility)
{
	qcar_vehicle v = qcar_vehicle_table1();
	v.damping_ns_m = 100.0;
	identify_exact(&v, 0.002, 1e-3, 0.01, 0.01);
}

/* Table 1 (zeta 0.25 for both modes): a resonance that broad is skewed by
 * the C s + K numerator of the base excitation and by the other mode, and
 * a displacement peak sits near fn sqrt(1 - 2 zeta^2), below fd.  Stated
 * bounds: frequencies within 5 % of fd, damping ratios within 20 %. */
Test(identify, table1_vehicle_from_exact_transmissibility)
{
	qcar_vehicle v = qcar_vehicle_table1();
	identify_exact(&v, 0.002, 0.05, 0.20, 0.20);
}

/* ---- From the simulated pulse response, as qcar fft does it ---------- */

typedef struct pipeline {
	qcar_identified_mode found[QCAR_NSTATE / 2];
	size_t n_found;
	qcar_decay decay_body;
	qcar_modes modes;
} pipeline;

static void from_simulation(const qcar_vehicle *v, double duration, size_t pad, pipeline *out)
{
	const double dt = 0.001;
	qcar_model model;
	cr_assert_eq(qcar_model_init(&model, v), QCAR_OK);
	qcar_input in = qcar_input_paper();
	qcar_sim_plan plan;
	cr_assert_eq(qcar_sim_plan_init(&plan, &model, &in, dt, duration, NULL), QCAR_OK);
	size_t n = qcar_sim_plan_samples(&plan);
	double *q = malloc(n * sizeof *q), *y = malloc(n * QCAR_SIG_COUNT * sizeof *y);
	double *body = malloc(n * sizeof *body), *wheel = malloc(n * sizeof *wheel);
	cr_assert_eq(qcar_sim_plan_run(&plan, q, y), QCAR_OK);
	for (size_t k = 0; k < n; k++) {
		body[k] = y[k * QCAR_SIG_COUNT + QCAR_SIG_BODY];
		wheel[k] = y[k * QCAR_SIG_COUNT + QCAR_SIG_WHEEL];
	}
	qcar_spectrum *sp;
	cr_assert_eq(qcar_spectrum_alloc(n, pad * n, dt, QCAR_WINDOW_NONE, 0, &sp), QCAR_OK);
	size_t nb = qcar_spectrum_bins(sp);
	double *f = malloc(nb * sizeof *f);
	double complex *Q = malloc(nb * sizeof *Q), *B = malloc(nb * sizeof *B),
	               *W = malloc(nb * sizeof *W), *hb = malloc(nb * sizeof *hb),
	               *hw = malloc(nb * sizeof *hw);
	unsigned char *mask = malloc(nb);
	qcar_spectrum_frequencies(sp, f);
	qcar_spectrum_execute(sp, q, Q);
	qcar_spectrum_execute(sp, body, B);
	qcar_spectrum_execute(sp, wheel, W);
	cr_assert_eq(qcar_spectrum_mask(Q, nb, 0.01, mask, NULL), QCAR_OK);
	cr_assert_eq(qcar_spectrum_transmissibility(B, Q, mask, nb, hb), QCAR_OK);
	cr_assert_eq(qcar_spectrum_transmissibility(W, Q, mask, nb, hw), QCAR_OK);
	size_t band = 0;
	while (band < nb && f[band] <= 20.0)
		band++;
	cr_assert_eq(qcar_spectrum_identify_modes(f, hb, hw, mask, band, out->found, &out->n_found),
	             QCAR_OK);
	eigen(v, &out->modes);
	double tau = 0.0;
	for (int i = 0; i < QCAR_NSTATE; i++)
		tau = fmax(tau, out->modes.pole[i].tau_s);
	cr_assert_eq(qcar_spectrum_decay(body, n, dt, QCAR_DECAY_END_FRACTION, tau,
	                                 &out->decay_body), QCAR_OK);
	free(q); free(y); free(body); free(wheel); free(f); free(Q); free(B); free(W);
	free(hb); free(hw); free(mask);
	qcar_spectrum_free(sp);
}

static void expect_modes(const pipeline *p, double f_tol, double zeta_tol)
{
	cr_assert_eq(p->n_found, 2);
	const qcar_mode_label want[2] = { QCAR_MODE_BODY, QCAR_MODE_WHEEL_HOP };
	for (int i = 0; i < 2; i++) {
		const qcar_identified_mode *m = &p->found[i];
		cr_expect_eq(m->label, want[i], "mode %d", i);
		const qcar_pole *e = eigen_pole(&p->modes, want[i]);
		cr_assert_not_null(e);
		cr_expect(tu_close_rel(m->peak.f_hz, e->fd_hz, f_tol), "%s: %g vs fd %g Hz",
		          qcar_mode_label_name(want[i]), m->peak.f_hz, e->fd_hz);
		cr_expect(tu_close_rel(m->peak.zeta, e->zeta, zeta_tol), "%s: zeta %g vs %g",
		          qcar_mode_label_name(want[i]), m->peak.zeta, e->zeta);
	}
}

/* The paper's experiment, padded 8 times for the peak picking: the same
 * bounds as on the exact transmissibility (the method, not the FFT, limits
 * them at zeta = 0.25). */
Test(identify, table1_modes_from_the_simulated_pulse)
{
	qcar_vehicle v = qcar_vehicle_table1();
	pipeline p;
	from_simulation(&v, 5.0, 8, &p);
	cr_expect_lt(p.decay_body.truncation, QCAR_TRUNCATION_TOL);
	expect_modes(&p, 0.05, 0.20);
	/* From the simulation alone: the body moves at the low, the wheel at the
	 * high frequency. */
	cr_expect_gt(p.found[0].body_wheel_ratio, 1.0);
	cr_expect_lt(p.found[1].body_wheel_ratio, 1.0);
	cr_expect_lt(p.found[0].peak.f_hz, p.found[1].peak.f_hz);
}

/* Light damping, C = 100 N s/m (zeta 1.6 %): the body's time constant is
 * 7.9 s, so a 60 s record has decayed; 1 % in frequency and 15 % in
 * damping (the half-power band of the wheel-hop mode spans the pulse's
 * null at 11 Hz, whose masked bins the crossing search steps over). */
Test(identify, lightly_damped_modes_from_the_simulated_pulse)
{
	qcar_vehicle v = qcar_vehicle_table1();
	v.damping_ns_m = 100.0;
	pipeline p;
	from_simulation(&v, 60.0, 2, &p);
	cr_expect_lt(p.decay_body.truncation, QCAR_TRUNCATION_TOL, "%g", p.decay_body.truncation);
	expect_modes(&p, 0.01, 0.15);
}

/* The same vehicle over the paper's 5 s: the record is cut while the body
 * still rings at half its peak; the decay check says so. */
Test(identify, undecayed_record_is_flagged)
{
	qcar_vehicle v = qcar_vehicle_table1();
	v.damping_ns_m = 100.0;
	pipeline p;
	from_simulation(&v, 5.0, 1, &p);
	cr_expect_gt(p.decay_body.truncation, QCAR_TRUNCATION_TOL, "%g", p.decay_body.truncation);
	cr_expect_gt(p.decay_body.end_ratio, 0.3, "%g", p.decay_body.end_ratio);
}
