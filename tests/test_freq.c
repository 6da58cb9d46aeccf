/* test_freq.c - frequency response: the closed form against a direct
 * solve of equation (1), the state-space path against the closed form
 * within its rounding bound, phase unwrapping against a fine sequential
 * unwrap, and peaks against analytic single-degree-of-freedom results. */
#include <criterion/criterion.h>
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdint.h>

#include "qcar.h"
#include "testutil.h"   /* CMPLX for clang */
#include "freq/freq_private.h"   /* the plan's layout, to check its similarity */

#define TWO_PI (2.0 * 3.14159265358979323846)
#define EPS DBL_EPSILON

static qcar_vehicle with_damping(double c)
{
	qcar_vehicle v = qcar_vehicle_table1();
	v.damping_ns_m = c;
	return v;
}

static qcar_model model_of(const qcar_vehicle *v)
{
	qcar_model m;
	cr_assert_eq(qcar_model_init(&m, v), QCAR_OK);
	return m;
}

static qcar_modes modes_of(const qcar_model *m)
{
	qcar_modes modes;
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	cr_assert_not_null(ws);
	cr_assert_eq(qcar_modes_compute(m, &modes, ws), QCAR_OK);
	qcar_modes_workspace_free(ws);
	return modes;
}

Test(freq_grid, ends_exact_and_ratio_constant)
{
	double f[1000];
	cr_assert_eq(qcar_freq_grid_log(0.1, 100.0, 1000, f), QCAR_OK);
	cr_assert_eq(f[0], 0.1);
	cr_assert_eq(f[999], 100.0);
	const double ratio = pow(1000.0, 1.0 / 999.0);
	for (int i = 1; i < 1000; i++)
		cr_assert(fabs(f[i] / f[i - 1] - ratio) <= 16 * EPS, "ratio at %d", i);
}

Test(freq_grid, invalid_grids)
{
	double f[4];
	cr_assert_eq(qcar_freq_grid_log(0.0, 1.0, 4, f), QCAR_ERANGE);
	cr_assert_eq(qcar_freq_grid_log(-1.0, 1.0, 4, f), QCAR_ERANGE);
	cr_assert_eq(qcar_freq_grid_log(2.0, 1.0, 4, f), QCAR_ERANGE);
	cr_assert_eq(qcar_freq_grid_log(1.0, 1.0, 4, f), QCAR_ERANGE);
	cr_assert_eq(qcar_freq_grid_log(1.0, INFINITY, 4, f), QCAR_ERANGE);
	cr_assert_eq(qcar_freq_grid_log(1.0, 2.0, 1, f), QCAR_ERANGE);
	cr_assert_eq(qcar_freq_grid_log(1.0, 2.0, 4, NULL), QCAR_EINVAL);
}

Test(freq_closed, matches_equation_1_for_every_output)
{
	const double cs[] = { 1520.0, 150.0, 0.0, 40000.0 };
	double f[300];
	double complex h[300];
	qcar_freq_grid_log(0.01, 1000.0, 300, f);
	for (size_t ci = 0; ci < 4; ci++) {
		qcar_vehicle v = with_damping(cs[ci]);
		qcar_model m = model_of(&v);
		for (int s = 0; s < QCAR_SIG_COUNT; s++) {
			cr_assert_eq(qcar_freq_closed(&m, (qcar_signal)s, f, 300, h), QCAR_OK);
			for (int i = 0; i < 300; i++) {
				double scale;
				double complex ref = tu_freq_direct(&v, (qcar_signal)s, f[i], &scale);
				/* Both sides are a few operations from the same
				 * data; C = 0 near a pole loses what |det| does. */
				cr_assert(cabs(h[i] - ref) <= 1e-12 * scale,
				          "C %g %s f %g: %g vs %g", cs[ci], qcar_signal_name((qcar_signal)s),
				          f[i], cabs(h[i]), cabs(ref));
			}
		}
	}
}

Test(freq_closed, dc_gains)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m = model_of(&v);
	double f0 = 0.0;
	double complex h;
	qcar_freq_closed(&m, QCAR_SIG_BODY, &f0, 1, &h);
	cr_assert(cabs(h - 1.0) <= 2 * EPS);
	qcar_freq_closed(&m, QCAR_SIG_WHEEL, &f0, 1, &h);
	cr_assert(cabs(h - 1.0) <= 2 * EPS);
	qcar_freq_closed(&m, QCAR_SIG_TRAVEL, &f0, 1, &h);
	cr_assert_eq(cabs(h), 0.0);
	qcar_freq_closed(&m, QCAR_SIG_TIRE, &f0, 1, &h);
	cr_assert_eq(cabs(h), 0.0);
	/* Leading low-frequency terms, derived by hand: travel ~ m2 w^2 / K,
	 * tire ~ (m1 + m2) w^2 / Kt, both real positive; relative O(w^2). */
	/* f = 1e-6 Hz: the first-order term j w C / K is 4e-7. */
	double f = 1e-6, w = TWO_PI * f;
	qcar_freq_closed(&m, QCAR_SIG_TRAVEL, &f, 1, &h);
	cr_assert(cabs(h / (v.body_mass_kg * w * w / v.spring_n_m) - 1.0) < 1e-6);
	qcar_freq_closed(&m, QCAR_SIG_TIRE, &f, 1, &h);
	cr_assert(cabs(h / ((v.wheel_mass_kg + v.body_mass_kg) * w * w / v.tire_n_m) - 1.0) < 1e-6);
	qcar_freq_closed(&m, QCAR_SIG_BODY, &f, 1, &h);
	cr_assert(cabs(h - 1.0) < 1e-6);
}

Test(freq_closed, high_frequency_slopes)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m = model_of(&v);
	double f[2] = { 1e4, 1e5 };
	double complex h[2];
	qcar_freq_closed(&m, QCAR_SIG_BODY, f, 2, h);
	double slope = log(cabs(h[1]) / cabs(h[0])) / log(10.0);
	cr_assert(fabs(slope + 3.0) < 1e-3, "body slope %g", slope);
	/* Asymptote Kt C / (m1 m2 w^3), relative error O(f_wheel / f). */
	double w = TWO_PI * f[1];
	double asym = v.tire_n_m * v.damping_ns_m / (v.wheel_mass_kg * v.body_mass_kg * w * w * w);
	cr_assert(fabs(cabs(h[1]) / asym - 1.0) < 1e-3);
	qcar_freq_closed(&m, QCAR_SIG_WHEEL, f, 2, h);
	slope = log(cabs(h[1]) / cabs(h[0])) / log(10.0);
	cr_assert(fabs(slope + 2.0) < 1e-3, "wheel slope %g", slope);
	asym = v.tire_n_m / (v.wheel_mass_kg * w * w);
	cr_assert(fabs(cabs(h[1]) / asym - 1.0) < 1e-3);
}

Test(freq_closed, errors)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m = model_of(&v), bad_m = m;
	qcar_modes modes = modes_of(&m);
	bad_m.vehicle.wheel_mass_kg = -1.0;   /* a model not made by qcar_model_init */
	double f = 1.0, bad = NAN, huge = 1e300;
	double complex h;
	cr_assert_eq(qcar_freq_closed(NULL, QCAR_SIG_BODY, &f, 1, &h), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_closed(&m, QCAR_SIG_BODY, NULL, 1, &h), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_closed(&m, QCAR_SIG_BODY, &f, 1, NULL), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_closed(&m, QCAR_SIG_COUNT, &f, 1, &h), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_closed(&m, QCAR_SIG_BODY, NULL, 0, NULL), QCAR_OK);
	cr_assert_eq(qcar_freq_closed(&m, QCAR_SIG_BODY, &bad, 1, &h), QCAR_ERANGE);
	cr_assert_eq(qcar_freq_closed(&m, QCAR_SIG_BODY, &huge, 1, &h), QCAR_ENONFINITE);
	cr_assert_eq(qcar_freq_closed(&bad_m, QCAR_SIG_BODY, &f, 1, &h), QCAR_EWHEEL_MASS);
	cr_assert_eq(qcar_freq_ss(&bad_m, QCAR_SIG_BODY, &f, 1, &h), QCAR_EWHEEL_MASS);
	cr_assert_eq(qcar_freq_ss(NULL, QCAR_SIG_BODY, &f, 1, &h), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_ss(&m, QCAR_SIG_BODY, &bad, 1, &h), QCAR_ERANGE);
	/* The Hessenberg solve degrades gracefully: x underflows to 0. */
	cr_assert_eq(qcar_freq_ss(&m, QCAR_SIG_BODY, &huge, 1, &h), QCAR_OK);
	cr_assert(cabs(h) < 1e-300);
	cr_assert_eq(qcar_freq_ss(&m, (qcar_signal)-1, &f, 1, &h), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_ss_eval(NULL, NULL, 0, NULL, 0, NULL), QCAR_EINVAL);
	double mag, db, ph;
	cr_assert_eq(qcar_freq_bode(&m, &modes, QCAR_SIG_BODY, &huge, 1, &mag, &db, &ph),
	             QCAR_ENONFINITE);
	cr_assert_eq(qcar_freq_bode(&m, NULL, QCAR_SIG_BODY, &f, 1, &mag, &db, &ph), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_bode(&m, NULL, QCAR_SIG_BODY, &f, 1, &mag, &db, NULL), QCAR_OK);
	cr_assert_eq(qcar_freq_bode(NULL, &modes, QCAR_SIG_BODY, &f, 1, &mag, &db, &ph),
	             QCAR_EINVAL);
	cr_assert_eq(qcar_freq_bode(&bad_m, &modes, QCAR_SIG_BODY, &f, 1, &mag, &db, &ph),
	             QCAR_EWHEEL_MASS);
	/* |H| = 0 has no dB: travel at f = 0. */
	double zero = 0.0;
	cr_assert_eq(qcar_freq_bode(&m, &modes, QCAR_SIG_TRAVEL, &zero, 1, &mag, NULL, &ph), QCAR_OK);
	cr_assert_eq(mag, 0.0);
	cr_assert_eq(qcar_freq_bode(&m, &modes, QCAR_SIG_TRAVEL, &zero, 1, &mag, &db, &ph),
	             QCAR_ENONFINITE);
	cr_assert_eq(qcar_freq_phase(&m, &modes, QCAR_SIG_BODY, &bad, 1, &h, &ph), QCAR_ERANGE);
	cr_assert_eq(qcar_freq_phase(NULL, &modes, QCAR_SIG_BODY, &f, 1, &h, &ph), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_phase(&m, NULL, QCAR_SIG_BODY, &f, 1, &h, &ph), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_phase(&m, &modes, QCAR_SIG_BODY, &f, 1, &h, NULL), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_phase(&m, &modes, QCAR_SIG_COUNT, &f, 1, &h, &ph), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_phase(&bad_m, &modes, QCAR_SIG_BODY, &f, 1, &h, &ph),
	             QCAR_EWHEEL_MASS);
}

/* Complex Gauss-Jordan inverse of a 4 x 4 matrix, partial pivoting; the
 * test's own, to bound the condition of j w I - A. */
static void inverse4(double complex m[4][4], double complex inv[4][4])
{
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++)
			inv[i][j] = i == j;
	for (int k = 0; k < 4; k++) {
		int p = k;
		for (int i = k + 1; i < 4; i++)
			if (cabs(m[i][k]) > cabs(m[p][k]))
				p = i;
		for (int j = 0; j < 4; j++) {
			double complex t = m[k][j]; m[k][j] = m[p][j]; m[p][j] = t;
			t = inv[k][j]; inv[k][j] = inv[p][j]; inv[p][j] = t;
		}
		double complex piv = m[k][k];
		for (int j = 0; j < 4; j++) {
			m[k][j] /= piv;
			inv[k][j] /= piv;
		}
		for (int i = 0; i < 4; i++) {
			if (i == k)
				continue;
			double complex l = m[i][k];
			for (int j = 0; j < 4; j++) {
				m[i][j] -= l * m[k][j];
				inv[i][j] -= l * inv[k][j];
			}
		}
	}
}

static double frob(double complex m[4][4])
{
	double s = 0.0;
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++)
			s += creal(m[i][j] * conj(m[i][j]));
	return sqrt(s);
}

/* The bound the state-space path is held to (doc/theory-freq.md): a
 * backward-stable solve of (j w I - A_b) x_b = b_b errs by about
 * eps cond(j w I - A_b) |x_b|, so
 *   |H_ss - H| <= 8 eps (cond_F(j w I - A_b) |c_b| |x_b| + |d|)
 * in the balanced coordinates (A_b = S^-1 A S, x_b = S^-1 x, c_b = c S). */
static void check_ss_bound(const qcar_vehicle *v, double *worst)
{
	qcar_model model = model_of(v);
	qcar_freq_ss_plan *plan;
	cr_assert_eq(qcar_freq_ss_plan_alloc(&model, &plan), QCAR_OK);
	enum { NF = 1000 };
	static double f[NF];
	static double complex hs[QCAR_SIG_COUNT * NF];
	qcar_signal all[QCAR_SIG_COUNT];
	for (int s = 0; s < QCAR_SIG_COUNT; s++)
		all[s] = (qcar_signal)s;
	qcar_freq_grid_log(0.1, 100.0, NF, f);
	cr_assert_eq(qcar_freq_ss_eval(plan, all, QCAR_SIG_COUNT, f, NF, hs), QCAR_OK);
	double sc[QCAR_NSTATE];
	cr_assert_eq(qcar_freq_ss_plan_scale(plan, sc), QCAR_OK);
	qcar_freq_ss_plan_free(plan);
	for (int i = 0; i < NF; i++) {
		const double w = TWO_PI * f[i];
		double complex m[4][4], inv[4][4];
		for (int r = 0; r < 4; r++)
			for (int c = 0; c < 4; c++)
				m[r][c] = (r == c ? CMPLX(0.0, w) : 0.0) - model.a[r][c] * sc[c] / sc[r];
		double mn = frob(m);
		inverse4(m, inv);
		const double cond = mn * frob(inv);
		double dummy, xb = 0.0;
		const qcar_signal st[4] = { QCAR_SIG_WHEEL, QCAR_SIG_BODY, QCAR_SIG_WHEEL_VEL,
		                            QCAR_SIG_BODY_VEL };
		for (int j = 0; j < 4; j++) {
			double complex x = tu_freq_direct(v, st[j], f[i], &dummy);
			xb += creal(x * conj(x)) / (sc[j] * sc[j]);
		}
		xb = sqrt(xb);
		for (int s = 0; s < QCAR_SIG_COUNT; s++) {
			double cb = 0.0;
			for (int j = 0; j < 4; j++)
				cb += model.c[s][j] * model.c[s][j] * sc[j] * sc[j];
			const double bound = 8 * EPS * (cond * sqrt(cb) * xb + fabs(model.d[s]));
			double complex hc;
			cr_assert_eq(qcar_freq_closed(&model, (qcar_signal)s, &f[i], 1, &hc), QCAR_OK);
			const double diff = cabs(hs[s * NF + i] - hc);
			cr_assert(diff <= bound, "%s at %g Hz: diff %g bound %g",
			          qcar_signal_name((qcar_signal)s), f[i], diff, bound);
			if (diff / bound > *worst)
				*worst = diff / bound;
		}
	}
}

Test(freq_ss, agrees_with_closed_form_within_rounding_bound)
{
	double worst = 0.0;
	qcar_vehicle v = qcar_vehicle_table1();
	check_ss_bound(&v, &worst);
	v = with_damping(150.0);
	check_ss_bound(&v, &worst);
	v = with_damping(0.0);
	check_ss_bound(&v, &worst);
	cr_log_info("state space: worst difference %.3g of the bound", worst);
}

Test(freq_ss, table1_disagreement_is_small)
{
	/* The figure qcar bode reports, Table 1, default grid: relative
	 * differences stay below 1e-11 for every output (the bound above,
	 * evaluated, peaks at about 2e-12 for wheel_acc at 0.1 Hz). */
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m = model_of(&v);
	double f[1000];
	double complex hc[1000], hs[1000];
	qcar_freq_grid_log(0.1, 100.0, 1000, f);
	for (int s = 0; s < QCAR_SIG_COUNT; s++) {
		qcar_freq_closed(&m, (qcar_signal)s, f, 1000, hc);
		cr_assert_eq(qcar_freq_ss(&m, (qcar_signal)s, f, 1000, hs), QCAR_OK);
		for (int i = 0; i < 1000; i++)
			cr_assert(cabs(hc[i] - hs[i]) <= 1e-11 * cabs(hc[i]), "%s %g",
			          qcar_signal_name((qcar_signal)s), f[i]);
	}
}

Test(freq_ss, plan_is_a_hessenberg_similarity)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model model = model_of(&v);
	qcar_freq_ss_plan *plan;
	cr_assert_eq(qcar_freq_ss_plan_alloc(&model, NULL), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_ss_plan_alloc(NULL, &plan), QCAR_EINVAL);
	cr_assert_null(plan);
	qcar_model nan_model = model;
	nan_model.a[3][0] = NAN;
	cr_assert_eq(qcar_freq_ss_plan_alloc(&nan_model, &plan), QCAR_ENONFINITE);
	cr_assert_null(plan);
	cr_assert_eq(qcar_freq_ss_plan_alloc(&model, &plan), QCAR_OK);
	const struct qcar_freq_ss_plan p = *plan;
	double sc[QCAR_NSTATE];
	cr_assert_eq(qcar_freq_ss_plan_scale(plan, sc), QCAR_OK);
	cr_assert_eq(qcar_freq_ss_plan_scale(NULL, sc), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_ss_plan_scale(plan, NULL), QCAR_EINVAL);
	qcar_freq_ss_plan_free(plan);
	qcar_freq_ss_plan_free(NULL);
	double anorm = 0.0;
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++)
			anorm += model.a[i][j] * model.a[i][j];
	anorm = sqrt(anorm);
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++) {
			if (i > j + 1)
				cr_assert_eq(p.hess[i][j], 0.0);
			double qtq = 0.0, back = 0.0;
			for (int k = 0; k < 4; k++)
				qtq += p.q[k][i] * p.q[k][j];
			cr_assert(fabs(qtq - (i == j)) <= 8 * EPS);
			/* A = S Q H Q^T S^-1 */
			for (int k = 0; k < 4; k++)
				for (int l = 0; l < 4; l++)
					back += p.q[i][k] * p.hess[k][l] * p.q[j][l];
			back *= sc[i] / sc[j];
			cr_assert(fabs(back - model.a[i][j]) <= 64 * EPS * anorm, "A[%d][%d]", i, j);
		}
}

Test(freq_ss, several_outputs_equal_one_at_a_time)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model model = model_of(&v);
	qcar_freq_ss_plan *p;
	cr_assert_eq(qcar_freq_ss_plan_alloc(&model, &p), QCAR_OK);
	double f[7] = { 0.3, 1.2, 4.0, 10.4, 33.0, 100.0, 0.05 };
	qcar_signal sig[3] = { QCAR_SIG_TIRE, QCAR_SIG_BODY, QCAR_SIG_WHEEL_ACC };
	double complex all[21], one[7];
	cr_assert_eq(qcar_freq_ss_eval(p, sig, 3, f, 7, all), QCAR_OK);
	for (int k = 0; k < 3; k++) {
		qcar_freq_ss(&model, sig[k], f, 7, one);
		for (int i = 0; i < 7; i++)
			cr_assert_eq(all[k * 7 + i], one[i]);
	}
	qcar_signal badsig = QCAR_SIG_COUNT;
	cr_assert_eq(qcar_freq_ss_eval(p, &badsig, 1, f, 1, all), QCAR_EINVAL);
	qcar_freq_ss_plan_free(p);
}

/* The classical sequential unwrap on a fine grid: steps below 180 degrees
 * are followed, so the result is the continuous phase; it is anchored at
 * the principal value of the first point. */
static void fine_unwrap(const qcar_vehicle *v, qcar_signal s, double fmin, double fmax, int n,
                        double *f, double *ph)
{
	static double complex h[200001];
	qcar_model m = model_of(v);
	qcar_freq_grid_log(fmin, fmax, (size_t)n, f);
	qcar_freq_closed(&m, s, f, (size_t)n, h);
	ph[0] = carg(h[0]) * 180.0 / 3.14159265358979323846;
	for (int i = 1; i < n; i++) {
		double p = carg(h[i]) * 180.0 / 3.14159265358979323846;
		ph[i] = p + 360.0 * nearbyint((ph[i - 1] - p) / 360.0);
	}
}

Test(freq_phase, coarse_grid_is_continuous)
{
	enum { NF = 100000 + 1 };
	static double ff[NF], fph[NF];
	const double cs[] = { 1520.0, 150.0 };
	for (int ci = 0; ci < 2; ci++) {
		qcar_vehicle v = with_damping(cs[ci]);
		qcar_model m = model_of(&v);
		qcar_modes modes = modes_of(&m);
		for (int s = 0; s < QCAR_SIG_COUNT; s++) {
			fine_unwrap(&v, (qcar_signal)s, 0.1, 100.0, NF, ff, fph);
			/* 10 points: every 11111th point of the fine grid. */
			double f[10], ph[10];
			double complex h[10];
			for (int i = 0; i < 10; i++)
				f[i] = ff[i * 11111];
			qcar_freq_closed(&m, (qcar_signal)s, f, 10, h);
			cr_assert_eq(qcar_freq_phase(&m, &modes, (qcar_signal)s, f, 10, h, ph), QCAR_OK);
			for (int i = 0; i < 10; i++)
				cr_assert(fabs(ph[i] - fph[i * 11111]) < 1e-9, "C %g %s f %g: %g vs %g",
				          cs[ci], qcar_signal_name((qcar_signal)s), f[i], ph[i],
				          fph[i * 11111]);
		}
	}
}

/* The rough arctangent that chooses the turn, against libm's atan2 over
 * every octant's ratio from 1e-300 to 1e300 and the axes. */
Test(freq_phase, rough_arctangent_is_within_its_bound)
{
	cr_assert_eq(freq_atan2_rough(0.0, 0.0), 0.0);
	cr_assert_eq(freq_atan2_rough(0.0, 3.0), 0.0);
	cr_assert_eq(freq_atan2_rough(2.0, 0.0), atan2(2.0, 0.0));
	cr_assert_eq(freq_atan2_rough(-2.0, 0.0), atan2(-2.0, 0.0));
	cr_assert(isnan(freq_atan2_rough(NAN, 1.0)));
	double worst = 0.0;
	for (int e = -300; e <= 300; e += 7)
		for (int i = 0; i < 2000; i++) {
			const double x = pow(10.0, e), y = x * tan(CORE_PI * (i + 0.5) / 4000.0 - 0.5 * CORE_PI);
			worst = fmax(worst, fabs(freq_atan2_rough(y, x) - atan2(y, x)));
		}
	cr_assert(worst <= FREQ_ATAN2_ROUGH_ERR, "worst %g", worst);
	cr_assert(worst > 1e-9, "worst %g: not the polynomial measured", worst);
}

/* The phase from the rough trend is the phase from the exact one, bit for
 * bit, over random vehicles (the ranges of bench_modes, a third of them
 * undamped or nearly), every signal and frequencies from 1e-6 to 1e9 Hz:
 * the trends differ by far less than the half turn that would change the
 * choice. */
Test(freq_phase, rough_trend_chooses_the_exact_turn)
{
	uint64_t seed = 12345;
	double f[400];
	qcar_freq_grid_log(1e-6, 1e9, 400, f);
	size_t compared = 0;
	for (int d = 0; d < 300; d++) {
		double u[5];
		for (int j = 0; j < 5; j++) {
			seed = seed * 6364136223846793005u + 1442695040888963407u;
			u[j] = (double)(seed >> 11) * 0x1p-53;
		}
		qcar_vehicle v = qcar_vehicle_table1();
		v.wheel_mass_kg = 20.0 + 180.0 * u[0];
		v.body_mass_kg = 100.0 + 1900.0 * u[1];
		v.spring_n_m = 5e3 + 1.95e5 * u[2];
		v.damping_ns_m = d % 3 == 0 ? (d % 2 ? 0.0 : 1e-3 * u[3]) : 2e4 * u[3];
		v.tire_n_m = 5e4 + 9.5e5 * u[4];
		qcar_model m = model_of(&v);
		qcar_modes modes = modes_of(&m);
		for (int s = 0; s < QCAR_SIG_COUNT; s++) {
			freq_trend t;
			freq_trend_init(&t, &v, &modes, (qcar_signal)s);
			double complex h[400];
			if (qcar_freq_closed(&m, (qcar_signal)s, f, 400, h) != QCAR_OK)
				continue;
			for (int i = 0; i < 400; i++) {
				const double w = CORE_TWO_PI * f[i];
				const double exact = freq_snap_deg(h[i], freq_trend_deg(&t, w));
				const double rough = freq_phase_deg(&t, h[i], w);
				cr_assert(exact == rough || (isnan(exact) && isnan(rough)),
				          "design %d %s f %g: %.17g vs %.17g", d,
				          qcar_signal_name((qcar_signal)s), f[i], rough, exact);
				const double r = freq_phase_deg(&t, 0.0, w) - freq_trend_deg(&t, w);
				cr_assert_eq(r, 0.0);   /* h = 0: the exact trend */
				compared += isfinite(exact);
			}
		}
	}
	cr_assert(compared > 900000, "%zu phases compared", compared);
}

Test(freq_phase, limits_and_symmetry)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m = model_of(&v);
	qcar_modes modes = modes_of(&m);
	/* Low and high frequency phases of each output, from the degrees of
	 * its numerator and denominator (doc/theory-freq.md). */
	const double lo[QCAR_SIG_COUNT] = { 0, 0, 90, 90, 180, 180, 0, 0 };
	const double hi[QCAR_SIG_COUNT] = { -180, -270, -90, -180, 0, -90, -360, -180 };
	double f[4] = { 1e-4, 1e6, 3.0, -3.0 };
	for (int s = 0; s < QCAR_SIG_COUNT; s++) {
		double complex h[4];
		double ph[4];
		qcar_freq_closed(&m, (qcar_signal)s, f, 4, h);
		cr_assert_eq(qcar_freq_phase(&m, &modes, (qcar_signal)s, f, 4, h, ph), QCAR_OK);
		cr_assert(fabs(ph[0] - lo[s]) < 0.01, "%s low %g", qcar_signal_name((qcar_signal)s),
		          ph[0]);
		cr_assert(fabs(ph[1] - hi[s]) < 0.01, "%s high %g", qcar_signal_name((qcar_signal)s),
		          ph[1]);
		cr_assert(fabs(ph[2] + ph[3]) < 1e-9);
	}
}

Test(freq_phase, undamped_jumps_by_half_turns)
{
	/* Without damping H is real: the phase is a multiple of 180 and falls
	 * by 180 through each pole, rises by 180 through a zero. */
	qcar_vehicle v = with_damping(0.0);
	qcar_model m = model_of(&v);
	qcar_modes modes = modes_of(&m);
	double f[400], ph[400];
	qcar_freq_grid_log(0.1, 100.0, 400, f);
	cr_assert_eq(qcar_freq_bode(&m, &modes, QCAR_SIG_BODY, f, 400, NULL, NULL, ph), QCAR_OK);
	cr_assert(fabs(ph[0]) < 1e-9);
	cr_assert(fabs(ph[399] + 360.0) < 1e-9, "body end %g", ph[399]);
	cr_assert_eq(qcar_freq_bode(&m, &modes, QCAR_SIG_WHEEL, f, 400, NULL, NULL, ph), QCAR_OK);
	/* poles at 1.25 and 10.9 Hz, the zero sqrt(K/m2)/2pi = 1.32 Hz */
	cr_assert(fabs(ph[399] + 180.0) < 1e-9, "wheel end %g", ph[399]);
	for (int i = 0; i < 400; i++)
		cr_assert(fabs(remainder(ph[i], 180.0)) < 1e-9);
}

Test(freq_bode, consistent_with_closed_form)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m = model_of(&v);
	qcar_modes modes = modes_of(&m);
	double f[300], mag[300], db[300], ph[300], ph2[300];
	double complex h[300];
	qcar_freq_grid_log(0.1, 100.0, 300, f);
	cr_assert_eq(qcar_freq_bode(&m, &modes, QCAR_SIG_TRAVEL, f, 300, mag, db, ph), QCAR_OK);
	qcar_freq_closed(&m, QCAR_SIG_TRAVEL, f, 300, h);
	qcar_freq_phase(&m, &modes, QCAR_SIG_TRAVEL, f, 300, h, ph2);
	for (int i = 0; i < 300; i++) {
		cr_assert_eq(mag[i], cabs(h[i]));
		cr_assert(fabs(db[i] - 20.0 * log10(cabs(h[i]))) <= 1e-12);
		cr_assert_eq(ph[i], ph2[i]);
	}
}

/* ---- peaks ---- */

/* Very stiff tire: the wheel follows the road and body/q tends to the
 * base-excited oscillator T(s) = (C s + K) / (m2 s^2 + C s + K), whose
 * peak is at r^2 = (sqrt(1 + 8 zeta^2) - 1) / (4 zeta^2), r = w / wn.
 * With Kt = 1e16 N/m the model differs from the limit by O(K/Kt) = 2e-12. */
Test(freq_peaks, single_degree_of_freedom_limit)
{
	qcar_vehicle v = qcar_vehicle_table1();
	v.tire_n_m = 1e16;
	const double m = v.body_mass_kg, k = v.spring_n_m, c = v.damping_ns_m;
	const double wn = sqrt(k / m), zeta = c / (2.0 * sqrt(k * m));
	const double r2 = (sqrt(1.0 + 8.0 * zeta * zeta) - 1.0) / (4.0 * zeta * zeta);
	const double u = r2 * wn * wn, f_pk = sqrt(u) / TWO_PI;
	const double g2 = (k * k + c * c * u) / ((k - m * u) * (k - m * u) + c * c * u);
	/* Half-power points: 2 (K^2 + C^2 u) = G^2 ((K - m u)^2 + C^2 u). */
	const double qa = m * m * g2, qb = g2 * (c * c - 2.0 * k * m) - 2.0 * c * c;
	const double qc = k * k * (g2 - 2.0);
	const double disc = sqrt(qb * qb - 4.0 * qa * qc);
	const double u_hi = (-qb + disc) / (2.0 * qa), u_lo = qc / (qa * u_hi);

	qcar_peak pk[QCAR_FREQ_MAX_PEAKS];
	size_t n;
	cr_assert_eq(qcar_freq_peaks(&v, QCAR_SIG_BODY, 0.1, 100.0, 1000, pk, 4, &n), QCAR_OK);
	cr_assert_eq(n, 1);
	cr_assert(fabs(pk[0].f_hz / f_pk - 1.0) < 1e-9, "%.15g vs %.15g", pk[0].f_hz, f_pk);
	cr_assert(pk[0].f_rel_err <= QCAR_FREQ_PEAK_RTOL);
	/* The gain carries the model difference O(K/Kt) itself (3e-12 seen). */
	cr_assert(fabs(pk[0].gain / sqrt(g2) - 1.0) < 2e-11, "gain %.17g vs %.17g", pk[0].gain,
	          sqrt(g2));
	cr_assert(!pk[0].unbounded && pk[0].has_lo && pk[0].has_hi);
	cr_assert(fabs(pk[0].f_lo_hz / (sqrt(u_lo) / TWO_PI) - 1.0) < 1e-9);
	cr_assert(fabs(pk[0].f_hi_hz / (sqrt(u_hi) / TWO_PI) - 1.0) < 1e-9);
	cr_assert(fabs(pk[0].zeta_hp - (pk[0].f_hi_hz - pk[0].f_lo_hz) / (2.0 * pk[0].f_hz)) <
	          1e-15);
}

/* Undamped: the peaks are the undamped natural frequencies, the roots of
 * m1 m2 u^2 - (m1 K + m2 K + m2 Kt) u + K Kt = 0, and unbounded. */
Test(freq_peaks, undamped_peaks_are_unbounded)
{
	qcar_vehicle v = with_damping(0.0);
	const double a = v.wheel_mass_kg * v.body_mass_kg;
	const double b = -(v.wheel_mass_kg * v.spring_n_m + v.body_mass_kg * v.spring_n_m +
	                   v.body_mass_kg * v.tire_n_m);
	const double c = v.spring_n_m * v.tire_n_m;
	const double u_hi = (-b + sqrt(b * b - 4.0 * a * c)) / (2.0 * a), u_lo = c / (a * u_hi);
	const double fn[2] = { sqrt(u_lo) / TWO_PI, sqrt(u_hi) / TWO_PI };
	const qcar_signal sigs[] = { QCAR_SIG_BODY, QCAR_SIG_WHEEL, QCAR_SIG_TRAVEL, QCAR_SIG_TIRE,
	                             QCAR_SIG_BODY_ACC };
	for (int s = 0; s < 5; s++) {
		qcar_peak pk[QCAR_FREQ_MAX_PEAKS];
		size_t n;
		cr_assert_eq(qcar_freq_peaks(&v, sigs[s], 0.1, 100.0, 1000, pk, 4, &n), QCAR_OK);
		cr_assert_eq(n, 2, "%s: %zu peaks", qcar_signal_name(sigs[s]), n);
		for (int i = 0; i < 2; i++) {
			cr_assert(fabs(pk[i].f_hz / fn[i] - 1.0) < 1e-12);
			cr_assert(pk[i].unbounded);
			cr_assert(isinf(pk[i].gain));
			cr_assert(!pk[i].has_lo && !pk[i].has_hi && isnan(pk[i].zeta_hp));
		}
	}
}

/* Where |H| by the direct solve crosses level between a and b (one side
 * above it, the other below), by bisection to the rounding of f. */
static double level_crossing(const qcar_vehicle *v, qcar_signal s, double a, double b,
                             double level)
{
	double scale;
	const int a_above = cabs(tu_freq_direct(v, s, a, &scale)) > level;
	for (int it = 0; it < 200 && fabs(b - a) > 2 * EPS * fabs(a); it++) {
		const double m = 0.5 * (a + b);
		if ((cabs(tu_freq_direct(v, s, m, &scale)) > level) == a_above)
			a = m;
		else
			b = m;
	}
	return 0.5 * (a + b);
}

/* The half-power points of pk against the direct solve: |H| is above
 * gain/sqrt(2) from f_lo to f_hi (sampled), below just outside, and
 * crosses it at f_lo and f_hi to QCAR_FREQ_PEAK_RTOL. */
static void check_half_power(const qcar_vehicle *v, qcar_signal s, const qcar_peak *pk)
{
	double scale;
	const double level = cabs(tu_freq_direct(v, s, pk->f_hz, &scale)) / sqrt(2.0);
	const double side[2] = { pk->f_lo_hz, pk->f_hi_hz };
	cr_assert(pk->has_lo && pk->has_hi);
	for (int k = 0; k < 2; k++) {
		const double sign = k ? 1.0 : -1.0;
		const double in = side[k] * (1.0 - sign * 1e-6), out = side[k] * (1.0 + sign * 1e-6);
		cr_assert(cabs(tu_freq_direct(v, s, out, &scale)) < level, "%s %g: beyond %g",
		          qcar_signal_name(s), pk->f_hz, side[k]);
		for (int i = 0; i <= 100; i++) {
			const double f = pk->f_hz + (in - pk->f_hz) * i / 100.0;
			cr_assert(cabs(tu_freq_direct(v, s, f, &scale)) > level, "%s %g: dips at %g",
			          qcar_signal_name(s), pk->f_hz, f);
		}
		const double x = level_crossing(v, s, in, out, level);
		cr_assert(fabs(x / side[k] - 1.0) <= QCAR_FREQ_PEAK_RTOL, "%s %g: %.15g vs %.15g",
		          qcar_signal_name(s), pk->f_hz, side[k], x);
	}
	cr_assert(fabs(pk->zeta_hp - (pk->f_hi_hz - pk->f_lo_hz) / (2.0 * pk->f_hz)) <= 4 * EPS);
}

/* Light damping (C = 150 N s/m): both peaks on body and wheel, the same
 * whatever the grid (2, 10 or 1000 points), beside the modes, with the
 * half-power points where |H| of the direct solve puts them (all four
 * peaks).  The half-power damping estimate zeta_hp matches the modal
 * damping within 5 % where the numerator of H is flat across the band, as
 * for an isolated mode: three of the four peaks.  The body-mode peak of the
 * wheel is not such a peak: z1/q has the numerator N = m2 s^2 + C s + K,
 * an antiresonance at sqrt(K/m2)/2pi = 1.32 Hz only 6 % above the body mode
 * (1.25 Hz) while the half-power band is 2 zeta = 5 % wide, so |N| halves
 * across the band; the band is skewed and zeta_hp (3.2 %) estimates no
 * modal damping (2.4 %).  No bound of the modal kind holds there: the test
 * checks that premise (|N| changes by more than half between the
 * half-power points) and holds the peak to its definition instead. */
Test(freq_peaks, light_damping_keeps_its_peaks_on_any_grid)
{
	qcar_vehicle v = with_damping(150.0);
	qcar_model model = model_of(&v);
	qcar_modes modes = modes_of(&model);
	const qcar_pole *body = &modes.pole[0], *hop = &modes.pole[2];
	const qcar_signal sigs[] = { QCAR_SIG_BODY, QCAR_SIG_WHEEL };
	const size_t grids[] = { 1000, 10, 2 };
	for (int s = 0; s < 2; s++) {
		qcar_peak ref[4];
		size_t nref;
		cr_assert_eq(qcar_freq_peaks(&v, sigs[s], 0.1, 100.0, 1000, ref, 4, &nref), QCAR_OK);
		cr_assert_eq(nref, 2);
		cr_assert(fabs(ref[0].f_hz / body->fd_hz - 1.0) < 0.02);
		cr_assert(fabs(ref[1].f_hz / hop->fd_hz - 1.0) < 0.02);
		for (int i = 0; i < 2; i++)
			check_half_power(&v, sigs[s], &ref[i]);
		cr_assert(fabs(ref[1].zeta_hp / hop->zeta - 1.0) < 0.05, "hop zeta_hp %g vs %g",
		          ref[1].zeta_hp, hop->zeta);
		if (sigs[s] == QCAR_SIG_BODY) {
			cr_assert(fabs(ref[0].zeta_hp / body->zeta - 1.0) < 0.05, "body zeta_hp %g vs %g",
			          ref[0].zeta_hp, body->zeta);
		} else {
			/* |m2 (jw)^2 + C jw + K| at the two half-power points. */
			const double m2 = v.body_mass_kg, c = v.damping_ns_m, k = v.spring_n_m;
			const double wl = TWO_PI * ref[0].f_lo_hz, wh = TWO_PI * ref[0].f_hi_hz;
			const double nl = cabs(CMPLX(k - m2 * wl * wl, c * wl));
			const double nh = cabs(CMPLX(k - m2 * wh * wh, c * wh));
			cr_assert(nl / nh > 1.5, "numerator change %g across the band", nl / nh);
		}
		for (int g = 1; g < 3; g++) {
			qcar_peak pk[4];
			size_t n;
			cr_assert_eq(qcar_freq_peaks(&v, sigs[s], 0.1, 100.0, grids[g], pk, 4, &n), QCAR_OK);
			cr_assert_eq(n, 2, "grid %zu: %zu peaks", grids[g], n);
			for (int i = 0; i < 2; i++)
				cr_assert(fabs(pk[i].f_hz / ref[i].f_hz - 1.0) < 1e-12);
		}
	}
}

/* Golden-section search on |H| itself, the test's own: it can place the
 * maximum only to about sqrt(eps) relative, which bounds the agreement. */
Test(freq_peaks, agrees_with_golden_section_on_the_magnitude)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m = model_of(&v);
	const qcar_signal sigs[] = { QCAR_SIG_BODY, QCAR_SIG_WHEEL, QCAR_SIG_BODY_ACC,
	                             QCAR_SIG_TRAVEL, QCAR_SIG_TIRE };
	for (int s = 0; s < 5; s++) {
		qcar_peak pk[4];
		size_t n;
		qcar_freq_peaks(&v, sigs[s], 0.1, 100.0, 1000, pk, 4, &n);
		cr_assert(n >= 1);
		for (size_t i = 0; i < n; i++) {
			double a = pk[i].f_hz * 0.9, b = pk[i].f_hz * 1.1;
			const double gr = (sqrt(5.0) - 1.0) / 2.0;
			for (int it = 0; it < 200 && b - a > 1e-14 * b; it++) {
				double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
				double complex h1, h2;
				qcar_freq_closed(&m, sigs[s], &x1, 1, &h1);
				qcar_freq_closed(&m, sigs[s], &x2, 1, &h2);
				if (cabs(h1) > cabs(h2))
					b = x2;
				else
					a = x1;
			}
			double fg = 0.5 * (a + b);
			cr_assert(fabs(fg / pk[i].f_hz - 1.0) < 1e-6, "%s %g vs %g",
			          qcar_signal_name(sigs[s]), fg, pk[i].f_hz);
			double complex h;
			qcar_freq_closed(&m, sigs[s], &pk[i].f_hz, 1, &h);
			cr_assert(fabs(cabs(h) / pk[i].gain - 1.0) < 1e-13);
		}
	}
}

Test(freq_peaks, truncation_and_errors)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_peak pk[2];
	pk[1].f_hz = -7.0;
	size_t n;
	cr_assert_eq(qcar_freq_peaks(&v, QCAR_SIG_WHEEL, 0.1, 100.0, 100, pk, 1, &n), QCAR_OK);
	cr_assert_eq(n, 2);
	cr_assert_eq(pk[1].f_hz, -7.0);
	cr_assert_eq(qcar_freq_peaks(&v, QCAR_SIG_WHEEL, 0.1, 100.0, 100, NULL, 0, &n), QCAR_OK);
	cr_assert_eq(n, 2);
	cr_assert_eq(qcar_freq_peaks(&v, QCAR_SIG_WHEEL, 0.1, 100.0, 100, pk, 2, NULL), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_peaks(&v, QCAR_SIG_WHEEL, 0.1, 100.0, 100, NULL, 2, &n), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_peaks(NULL, QCAR_SIG_WHEEL, 0.1, 100.0, 100, pk, 2, &n), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_peaks(&v, QCAR_SIG_COUNT, 0.1, 100.0, 100, pk, 2, &n), QCAR_EINVAL);
	cr_assert_eq(qcar_freq_peaks(&v, QCAR_SIG_WHEEL, 0.0, 100.0, 100, pk, 2, &n), QCAR_ERANGE);
	cr_assert_eq(qcar_freq_peaks(&v, QCAR_SIG_WHEEL, 10.0, 1.0, 100, pk, 2, &n), QCAR_ERANGE);
	cr_assert_eq(qcar_freq_peaks(&v, QCAR_SIG_WHEEL, 0.1, 100.0, 1, pk, 2, &n), QCAR_ERANGE);
	v.damping_ns_m = -1.0;
	cr_assert_eq(qcar_freq_peaks(&v, QCAR_SIG_WHEEL, 0.1, 100.0, 100, pk, 2, &n), QCAR_EDAMPING);
}
