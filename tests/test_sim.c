/* test_sim.c - discretisation identities, the exact run against the modal
 * solution and the integrator, properties of the run (linearity, shift,
 * superposition, streaming), the summary against direct definitions, and
 * every input check. */
#include <criterion/criterion.h>

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/core_private.h"
#include "testutil.h"

#define EPS DBL_EPSILON
enum { S = QCAR_SIG_COUNT };
/* Index of signal s in row k of a run's array. */
#define AT(k, s) ((k) * S + (size_t)(s))

static qcar_model model;
static qcar_modes_workspace *ws;   /* for the modal solution */
static void setup(void)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model_init(&model, &v);
	ws = qcar_modes_workspace_alloc();
	cr_assert_not_null(ws);
}
static void teardown(void)
{
	qcar_modes_workspace_free(ws);
}
TestSuite(sim, .init = setup, .fini = teardown);

static qcar_input pulse(double a, double start, double width)
{
	qcar_input in = qcar_input_paper();
	in.amplitude_m = a;
	in.start_s = start;
	in.width_s = width;
	return in;
}

/* Runs in into fresh arrays; caller frees. */
static size_t run(const qcar_input *in, double dt, double dur, double **q, double **y)
{
	qcar_sim_plan p;
	cr_assert_eq(qcar_sim_plan_init(&p, &model, in, dt, dur, NULL), QCAR_OK);
	size_t n = qcar_sim_plan_samples(&p);
	*q = malloc(n * sizeof **q);
	*y = malloc(n * S * sizeof **y);
	cr_assert_eq(qcar_sim_plan_run(&p, *q, *y), QCAR_OK);
	return n;
}

/* x = a^-1 b for the 4 x 4 A of the model (column-major solve of row-major
 * data solves with the transpose, so transpose first). */
static void solve_a(const qcar_model *m, double *b, int nrhs)
{
	double a[16];
	int ipiv[4];
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++)
			a[i + 4 * j] = m->a[i][j];
	cr_assert_eq(tu_dgesv(4, nrhs, a, ipiv, b), 0);
}

Test(sim, zoh_and_foh_match_their_closed_forms)
{
	/* A is invertible, so G0 = A^-1 (phi - I) B and
	 * G1 = A^-2 (phi - I - A dt) B / dt; phi itself is expm(A dt), tested in
	 * test_expm.  Bound: cond(A) ~ 1e3 times 1000 eps. */
	const double dts[] = { 0.01, 0.05, 0.2 };
	for (int it = 0; it < 3; it++) {
		double dt = dts[it];
		qcar_discrete z, f;
		cr_assert_eq(qcar_discrete_init(&z, &model, dt, QCAR_HOLD_ZERO), QCAR_OK);
		cr_assert_eq(qcar_discrete_init(&f, &model, dt, QCAR_HOLD_FIRST), QCAR_OK);
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++)
				cr_expect_eq(z.phi[i][j], z.phi[i][j]);   /* finite */
		double r[4], g0[4], g1[4];
		for (int i = 0; i < 4; i++) {
			r[i] = 0.0;
			for (int j = 0; j < 4; j++)
				r[i] += (z.phi[i][j] - (i == j)) * model.b[j];
			g0[i] = r[i];
		}
		solve_a(&model, g0, 1);          /* A^-1 (phi - I) B */
		for (int i = 0; i < 4; i++)
			g1[i] = g0[i] - dt * model.b[i];  /* A^-1 (phi - I - A dt) B */
		solve_a(&model, g1, 1);
		double scale0 = 0, scale1 = 0, d0 = 0, d1 = 0, dz = 0;
		for (int i = 0; i < 4; i++) {
			g1[i] /= dt;
			scale0 = fmax(scale0, fabs(g0[i]));
			scale1 = fmax(scale1, fabs(g1[i]));
			dz = fmax(dz, fabs(z.gamma0[i] - g0[i]));
			d0 = fmax(d0, fabs(f.gamma0[i] + f.gamma1[i] - g0[i]));
			d1 = fmax(d1, fabs(f.gamma1[i] - g1[i]));
			cr_expect_eq(z.gamma1[i], 0.0);
		}
		cr_expect(dz <= 1e6 * EPS * scale0, "dt %g ZOH %g", dt, dz / scale0 / EPS);
		cr_expect(d0 <= 1e6 * EPS * scale0, "dt %g FOH G0 %g", dt, d0 / scale0 / EPS);
		cr_expect(d1 <= 1e6 * EPS * scale1, "dt %g FOH G1 %g", dt, d1 / scale1 / EPS);
		/* Both holds share phi. */
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++)
				cr_expect(fabs(z.phi[i][j] - f.phi[i][j]) <= 1e3 * EPS * (1 + fabs(z.phi[i][j])));
	}
}

Test(sim, static_gain_of_a_step)
{
	/* G0 sums to the static deflection: phi^k -> 0 and x -> -A^-1 B = [1 1 0 0]. */
	qcar_input in = qcar_input_paper();
	in.kind = QCAR_INPUT_STEP;
	in.amplitude_m = 1.0;
	in.start_s = 0.0;
	double *q, *y;
	size_t n = run(&in, 0.01, 60.0, &q, &y);
	const double *last = y + (n - 1) * S;
	cr_expect(fabs(last[QCAR_SIG_WHEEL] - 1.0) <= 1e-12);
	cr_expect(fabs(last[QCAR_SIG_BODY] - 1.0) <= 1e-12);
	cr_expect(fabs(last[QCAR_SIG_BODY_VEL]) <= 1e-12);
	cr_expect(fabs(last[QCAR_SIG_TIRE]) <= 1e-12);
	free(q);
	free(y);
}

static void expect_modal(const qcar_input *in, double dt, double dur)
{
	qcar_sim_plan p;
	cr_assert_eq(qcar_sim_plan_init(&p, &model, in, dt, dur, NULL), QCAR_OK);
	qcar_sim_check c;
	cr_assert_eq(qcar_sim_check_modal(&p, &c, ws), QCAR_OK);
	/* The exact run is a stable recursion: rounding grows at most linearly
	 * with the steps.  Bound: steps * eps of each signal's peak. */
	double bound = (double)p.steps * EPS;
	cr_expect(c.max_rel_diff <= bound, "%s dt %g: %g > %g (%s)",
	          qcar_input_kind_name(in->kind), dt, c.max_rel_diff, bound,
	          qcar_signal_name((qcar_signal)c.worst_signal));
	cr_expect_eq(c.steps, 0);
	cr_expect(c.worst_step <= p.steps);
	cr_expect_eq(c.worst_step, c.max_diff_step[c.worst_signal]);
	cr_expect_gt(c.max_abs[QCAR_SIG_BODY], 0.0);
}

Test(sim, exact_matches_the_modal_solution_to_rounding)
{
	qcar_input in = qcar_input_paper();
	expect_modal(&in, 0.001, 5.0);                   /* the paper's pulse */
	in = pulse(-0.05, 0.3, 0.02);
	expect_modal(&in, 0.0001, 1.0);                  /* a short negative pulse */
	in = pulse(0.8, 1.0005, 0.9997);                 /* both edges off the grid */
	expect_modal(&in, 0.001, 5.0);
	in.kind = QCAR_INPUT_STEP;
	in.start_s = 0.0;
	expect_modal(&in, 0.002, 3.0);
	in.start_s = 0.33333;                            /* off the grid */
	expect_modal(&in, 0.002, 3.0);
	/* A different vehicle: undamped (poles on the imaginary axis). */
	qcar_vehicle v = qcar_vehicle_table1();
	v.damping_ns_m = 0.0;
	qcar_model saved = model;
	qcar_model_init(&model, &v);
	in = qcar_input_paper();
	expect_modal(&in, 0.001, 5.0);
	model = saved;
}

Test(sim, modal_and_integrator_runs_fill_arrays_consistent_with_their_checks)
{
	qcar_input in = qcar_input_paper();
	double *q, *y;
	size_t n = run(&in, 0.001, 5.0, &q, &y);
	qcar_sim_plan p;
	cr_assert_eq(qcar_sim_plan_init(&p, &model, &in, 0.001, 5.0, NULL), QCAR_OK);
	double *ym = malloc(n * S * sizeof *ym), *yd = malloc(n * S * sizeof *yd);
	qcar_sim_check cm, cd;
	cr_assert_eq(qcar_sim_modal_run(&p, ym, &cm, ws), QCAR_OK);
	cr_assert_eq(qcar_sim_dopri_run(&p, 1e-10, 1e-12, yd, &cd), QCAR_OK);
	for (int s = 0; s < S; s++) {
		double dm = 0, dd = 0;
		for (size_t k = 0; k < n; k++) {
			dm = fmax(dm, fabs(ym[AT(k, s)] - y[AT(k, s)]));
			dd = fmax(dd, fabs(yd[AT(k, s)] - y[AT(k, s)]));
		}
		cr_expect_eq(dm, cm.max_diff[s]);
		cr_expect_eq(dd, cd.max_diff[s]);
	}
	cr_expect_eq(qcar_sim_modal_run(&p, ym, NULL, ws), QCAR_OK);
	cr_expect_eq(qcar_sim_modal_run(&p, NULL, NULL, ws), QCAR_EINVAL);
	cr_expect_eq(qcar_sim_modal_run(&p, ym, NULL, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_sim_dopri_run(NULL, 1e-10, 1e-12, yd, NULL), QCAR_EINVAL);
	free(q); free(y); free(ym); free(yd);
}

Test(sim, exact_matches_dormand_prince_within_its_tolerance)
{
	const qcar_input_kind kinds[] = { QCAR_INPUT_PULSE, QCAR_INPUT_STEP };
	for (int i = 0; i < 2; i++) {
		qcar_input in = qcar_input_paper();
		in.kind = kinds[i];
		qcar_sim_plan p;
		cr_assert_eq(qcar_sim_plan_init(&p, &model, &in, 0.001, 5.0, NULL), QCAR_OK);
		qcar_sim_check c;
		const double rtol = 1e-10;
		cr_assert_eq(qcar_sim_check_dopri(&p, rtol, 1e-12, &c), QCAR_OK);
		/* Global error of error-per-step control: bound 1000 rtol. */
		cr_expect(c.max_rel_diff <= 1000 * rtol, "%g", c.max_rel_diff);
		cr_expect_gt(c.steps, 0);
		cr_expect_gt(c.evaluations, 6 * c.steps);
	}
}

Test(sim, sine_hold_matches_its_closed_form)
{
	/* The response over one step to e^{j w s}:
	 *   Pc + j Ps = (j w I - A)^-1 (e^{j w dt} I - phi) B,
	 * and the hold's coefficients follow from Pc and Ps. */
	const double cases[][2] = { { 0.001, 2 * CORE_PI * 1.0 }, { 0.01, 2 * CORE_PI * 13.0 },
	                            { 0.002, CORE_PI / 0.5 } };
	for (int c = 0; c < 3; c++) {
		double dt = cases[c][0], w = cases[c][1];
		qcar_discrete d;
		cr_assert_eq(qcar_discrete_init_sine(&d, &model, dt, w), QCAR_OK);
		cr_expect_eq(d.hold, QCAR_HOLD_SINE);
		cr_expect_eq(d.omega_rad_s, w);
		double complex m[16], rhs[4];
		int ipiv[4];
		for (int i = 0; i < 4; i++) {
			double complex pb = 0;
			for (int j = 0; j < 4; j++) {
				m[i + 4 * j] = (i == j ? CMPLX(0, w) : 0) - model.a[i][j];
				pb += d.phi[i][j] * model.b[j];
			}
			rhs[i] = cexp(CMPLX(0, w * dt)) * model.b[i] - pb;
		}
		cr_assert_eq(tu_zgesv(4, 1, m, ipiv, rhs), 0);
		const double sw = sin(w * dt), cw = cos(w * dt);
		double scale = 0, dg0 = 0, dg1 = 0;
		for (int i = 0; i < 4; i++) {
			double pc = creal(rhs[i]), ps = cimag(rhs[i]);
			scale = fmax(scale, fmax(fabs(pc), fabs(ps)) / sw);
			dg1 = fmax(dg1, fabs(d.gamma1[i] - ps / sw));
			dg0 = fmax(dg0, fabs(d.gamma0[i] - (pc - ps * cw / sw)));
		}
		/* (j w I - A) is as well conditioned as A; bound 1e6 eps. */
		cr_expect(dg0 <= 1e6 * EPS * scale && dg1 <= 1e6 * EPS * scale, "case %d: %g %g eps",
		          c, dg0 / scale / EPS, dg1 / scale / EPS);
	}
	qcar_discrete d;
	cr_expect_eq(qcar_discrete_init_sine(&d, &model, 0.001, 0.0), QCAR_EINVAL);
	cr_expect_eq(qcar_discrete_init_sine(&d, &model, 0.001, CORE_PI / 0.001), QCAR_EINVAL);
	cr_expect_eq(qcar_discrete_init_sine(&d, &model, 0.001, NAN), QCAR_EINVAL);
	cr_expect_eq(qcar_discrete_init_sine(NULL, &model, 0.001, 1.0), QCAR_EINVAL);
	cr_expect_eq(qcar_discrete_init(&d, &model, 0.001, QCAR_HOLD_SINE), QCAR_EINVAL);
}

Test(sim, bump_and_sine_are_exact)
{
	/* Against the integrator at tight tolerance: the difference is the
	 * integrator's (a first-order hold would leave ~4e-6 m here). */
	const struct { qcar_input_kind kind; double start, width, f; } cases[] = {
		{ QCAR_INPUT_BUMP, 1.0, 0.5, 0 },
		{ QCAR_INPUT_BUMP, 1.0004, 0.5003, 0 },   /* both edges off the grid */
		{ QCAR_INPUT_SINE, 0.5, 0, 3.0 },
		{ QCAR_INPUT_SINE, 0.5007, 0, 3.0 },
	};
	for (int c = 0; c < 4; c++) {
		qcar_input in = qcar_input_paper();
		in.kind = cases[c].kind;
		in.start_s = cases[c].start;
		in.width_s = cases[c].width;
		in.frequency_hz = cases[c].f;
		qcar_sim_plan p;
		cr_assert_eq(qcar_sim_plan_init(&p, &model, &in, 0.001, 3.0, NULL), QCAR_OK);
		cr_expect_eq(p.disc.hold, QCAR_HOLD_SINE);
		qcar_sim_check chk;
		const double rtol = 1e-12;
		cr_assert_eq(qcar_sim_check_dopri(&p, rtol, 1e-14, &chk), QCAR_OK);
		cr_expect(chk.max_disp_diff <= 1000 * rtol * in.amplitude_m, "case %d: %g m", c,
		          chk.max_disp_diff);
	}
}

Test(sim, sine_runs_at_two_steps_agree_to_rounding)
{
	/* Both runs are exact, so they agree at the common instants. */
	qcar_input in = qcar_input_paper();
	in.kind = QCAR_INPUT_SINE;
	in.frequency_hz = 7.0;
	in.start_s = 0.25;
	double *q1, *y1, *q2, *y2;
	size_t n = run(&in, 0.002, 4.0, &q1, &y1);
	run(&in, 0.001, 4.0, &q2, &y2);
	for (int s = 0; s < S; s++) {
		double d = 0.0, peak = 0.0;
		for (size_t k = 0; k < n; k++) {
			d = fmax(d, fabs(y1[AT(k, s)] - y2[AT(2 * k, s)]));
			peak = fmax(peak, fabs(y2[AT(2 * k, s)]));
		}
		cr_expect(d <= 2.0 * (double)n * EPS * peak, "%s: %g eps",
		          qcar_signal_name((qcar_signal)s), d / peak / EPS);
	}
	free(q1); free(y1); free(q2); free(y2);
}

Test(sim, first_order_hold_is_exact_for_piecewise_linear_samples)
{
	/* A road profile, linear between samples at 0.002 s; resampled at
	 * 0.001 s (midpoints interpolated) it is the same continuous q, so the
	 * two runs agree at the common instants to rounding. */
	enum { N = 2000 };
	static double coarse[N + 1], fine[2 * N + 1];
	for (int k = 0; k <= N; k++)
		coarse[k] = 0.1 * sin(0.013 * k) + 0.05 * ((k / 97) % 2) + 1e-4 * k;
	for (int k = 0; k <= 2 * N; k++)
		fine[k] = k % 2 ? 0.5 * (coarse[k / 2] + coarse[k / 2 + 1]) : coarse[k / 2];
	qcar_input in;
	memset(&in, 0, sizeof in);
	in.kind = QCAR_INPUT_SAMPLES;
	in.samples = coarse;
	in.n_samples = N + 1;
	double *q1, *y1, *q2, *y2;
	run(&in, 0.002, 4.0, &q1, &y1);
	in.samples = fine;
	in.n_samples = 2 * N + 1;
	run(&in, 0.001, 4.0, &q2, &y2);
	double worst = 0.0, peak = 0.0;
	for (int k = 0; k <= N; k++) {
		worst = fmax(worst, fabs(y1[k * S + QCAR_SIG_BODY] - y2[2 * k * S + QCAR_SIG_BODY]));
		peak = fmax(peak, fabs(y1[k * S + QCAR_SIG_BODY]));
		cr_assert_eq(q1[k], q2[2 * k]);
	}
	cr_expect(worst <= 4 * N * EPS * peak, "%g eps", worst / peak / EPS);
	free(q1); free(y1); free(q2); free(y2);
}

Test(sim, linear_and_time_invariant_bit_for_bit)
{
	/* Doubling the amplitude doubles every operand: exactly twice.  A later
	 * start keeps x = 0 until the pulse: exactly shifted. */
	double *qa, *ya, *qb, *yb, *qc, *yc;
	qcar_input a = pulse(0.8, 1.0, 1.0), b = pulse(1.6, 1.0, 1.0), c = pulse(0.8, 1.5, 1.0);
	size_t n = run(&a, 0.001, 5.0, &qa, &ya);
	run(&b, 0.001, 5.0, &qb, &yb);
	run(&c, 0.001, 5.0, &qc, &yc);
	for (size_t k = 0; k < n; k++)
		for (int s = 0; s < S; s++) {
			cr_assert_eq(yb[AT(k, s)], 2.0 * ya[AT(k, s)]);
			if (k >= 500)
				cr_assert_eq(yc[AT(k, s)], ya[AT((k - 500), s)], "k %zu s %d", k, s);
			else
				cr_assert_eq(yc[AT(k, s)], 0.0);
		}
	free(qa); free(ya); free(qb); free(yb); free(qc); free(yc);
}

Test(sim, pulse_is_a_step_minus_a_later_step)
{
	qcar_input p = pulse(0.8, 1.0, 1.0), s1 = p, s2 = p;
	s1.kind = s2.kind = QCAR_INPUT_STEP;
	s2.start_s = 2.0;
	double *qp, *yp, *q1, *y1, *q2, *y2;
	size_t n = run(&p, 0.001, 5.0, &qp, &yp);
	run(&s1, 0.001, 5.0, &q1, &y1);
	run(&s2, 0.001, 5.0, &q2, &y2);
	/* Three recursions, each within steps * eps of its signal's peak. */
	double peak[S] = { 0 };
	for (size_t k = 0; k < n; k++)
		for (int s = 0; s < S; s++)
			peak[s] = fmax(peak[s], fabs(y1[AT(k, s)]));
	for (size_t k = 0; k < n; k++) {
		cr_assert_eq(qp[k], q1[k] - q2[k]);
		for (int s = 0; s < S; s++) {
			double ref = y1[AT(k, s)] - y2[AT(k, s)];
			cr_assert(fabs(yp[AT(k, s)] - ref) <= 3.0 * (double)n * EPS * peak[s],
			          "k %zu s %d", k, s);
		}
	}
	free(qp); free(yp); free(q1); free(y1); free(q2); free(y2);
}

Test(sim, off_grid_edge_agrees_with_a_finer_grid_that_holds_it)
{
	/* Edges at 1.0005 s and 2.0005 s: on the grid of 0.0005 s, between the
	 * points of 0.001 s.  The runs agree at the common instants. */
	qcar_input in = pulse(0.8, 1.0005, 1.0);
	double *q1, *y1, *q2, *y2;
	size_t n = run(&in, 0.001, 5.0, &q1, &y1);
	run(&in, 0.0005, 5.0, &q2, &y2);
	/* Relative to each signal's peak; bound: the finer run's steps * eps. */
	double worst = 0.0;
	for (int s = 0; s < S; s++) {
		double d = 0.0, peak = 0.0;
		for (size_t k = 0; k < n; k++) {
			d = fmax(d, fabs(y1[AT(k, s)] - y2[AT(2 * k, s)]));
			peak = fmax(peak, fabs(y2[AT(2 * k, s)]));
		}
		worst = fmax(worst, d / peak);
	}
	cr_expect(worst <= 2.0 * (double)n * EPS, "%g eps", worst / EPS);
	free(q1); free(y1); free(q2); free(y2);
}

Test(sim, signal_rows_are_the_model_outputs)
{
	/* travel = body - wheel and tire = wheel - q hold row by row. */
	qcar_input in = qcar_input_paper();
	double *q, *y;
	size_t n = run(&in, 0.001, 5.0, &q, &y);
	cr_expect_eq(n, 5001);
	for (size_t k = 0; k < n; k++) {
		const double *r = y + k * S;
		cr_assert(fabs(r[QCAR_SIG_TRAVEL] - (r[QCAR_SIG_BODY] - r[QCAR_SIG_WHEEL])) <= 4 * EPS);
		cr_assert(fabs(r[QCAR_SIG_TIRE] - (r[QCAR_SIG_WHEEL] - q[k])) <= 4 * EPS);
		cr_assert_eq(q[k], k >= 1000 && k < 2000 ? 0.8 : 0.0);
	}
	free(q);
	free(y);
}

typedef struct collect {
	double *q, *y;
	size_t next;
	int calls;
	int stop_after;
} collect;

static qcar_status collect_sink(void *ctx, size_t k0, size_t count, const double *q,
                                const double *y)
{
	collect *c = ctx;
	cr_assert_eq(k0, c->next);
	cr_assert(count >= 1 && count <= QCAR_SIM_BLOCK);
	memcpy(c->q + k0, q, count * sizeof *q);
	memcpy(c->y + k0 * S, y, count * S * sizeof *y);
	c->next += count;
	if (++c->calls == c->stop_after)
		return QCAR_EIO;
	return QCAR_OK;
}

Test(sim, stream_equals_array_bit_for_bit)
{
	qcar_input ins[3] = { qcar_input_paper(), pulse(0.3, 0.1234567, 0.5), qcar_input_paper() };
	ins[2].kind = QCAR_INPUT_SINE;
	ins[2].frequency_hz = 2.5;
	for (int i = 0; i < 3; i++) {
		qcar_sim_plan p;
		cr_assert_eq(qcar_sim_plan_init(&p, &model, &ins[i], 0.001, 2.5, NULL), QCAR_OK);
		size_t n = qcar_sim_plan_samples(&p);
		double *q = malloc(n * sizeof *q), *y = malloc(n * S * sizeof *y);
		collect c = { malloc(n * sizeof *q), malloc(n * S * sizeof *y), 0, 0, -1 };
		cr_assert_eq(qcar_sim_plan_run(&p, q, y), QCAR_OK);
		cr_assert_eq(qcar_sim_plan_stream(&p, collect_sink, &c), QCAR_OK);
		cr_expect_eq(c.next, n);
		cr_expect(memcmp(q, c.q, n * sizeof *q) == 0);
		cr_expect(memcmp(y, c.y, n * S * sizeof *y) == 0);
		/* A sink's status stops the run. */
		c.next = 0;
		c.calls = 0;
		c.stop_after = 2;
		cr_expect_eq(qcar_sim_plan_stream(&p, collect_sink, &c), QCAR_EIO);
		cr_expect_eq(c.calls, 2);
		/* q may be left out. */
		cr_assert_eq(qcar_sim_plan_run(&p, NULL, c.y), QCAR_OK);
		cr_expect(memcmp(y, c.y, n * S * sizeof *y) == 0);
		free(q); free(y); free(c.q); free(c.y);
	}
}

Test(sim, grid_counts_and_sample_times)
{
	qcar_sim_plan p;
	qcar_input in = qcar_input_paper();
	cr_assert_eq(qcar_sim_plan_init(&p, &model, &in, 0.001, 5.0, NULL), QCAR_OK);
	cr_expect_eq(p.steps, 5000);
	cr_expect_eq(p.disc.hold, QCAR_HOLD_ZERO);
	cr_expect_eq(p.priv.n_jumps, 2);
	cr_expect(p.priv.jump_on_grid[0] && p.priv.jump_on_grid[1]);
	cr_expect_eq(p.priv.jump_index[0], 1000);
	cr_expect_eq(p.priv.jump_index[1], 2000);
	cr_assert_eq(qcar_sim_plan_init(&p, &model, &in, 0.003, 5.0, NULL), QCAR_OK);
	cr_expect_eq(p.steps, 1666);            /* last sample 4.998 s */
	cr_expect(!p.priv.jump_on_grid[0]);
	cr_expect_eq(p.priv.jump_index[0], 334);     /* 1.002 s is the first at or after 1 s */
	cr_expect_eq(qcar_sim_plan_samples(NULL), 0);
}

Test(sim, input_values)
{
	qcar_input in = pulse(0.8, 1.0, 1.0);
	cr_expect_eq(qcar_input_value(&in, 0.999, 0), 0.0);
	cr_expect_eq(qcar_input_value(&in, 1.0, 0), 0.8);     /* right-continuous */
	cr_expect_eq(qcar_input_value(&in, 2.0, 0), 0.0);
	in.kind = QCAR_INPUT_BUMP;
	cr_expect(fabs(qcar_input_value(&in, 1.5, 0) - 0.8) <= EPS);
	cr_expect(fabs(qcar_input_value(&in, 1.25, 0) - 0.8 * sqrt(0.5)) <= 2 * EPS);
	in.kind = QCAR_INPUT_SINE;
	in.frequency_hz = 2.0;
	cr_expect(fabs(qcar_input_value(&in, 1.125, 0) - 0.8) <= 4 * EPS);
	cr_expect_eq(qcar_input_value(&in, 0.5, 0), 0.0);
	double s[3] = { 0.0, 1.0, 3.0 };
	in.kind = QCAR_INPUT_SAMPLES;
	in.samples = s;
	in.n_samples = 3;
	cr_expect(fabs(qcar_input_value(&in, 0.15, 0.1) - 2.0) <= 8 * EPS);
	cr_expect_eq(qcar_input_value(&in, 7.0, 0.1), 3.0);
	cr_expect_eq(qcar_input_value(NULL, 1.0, 0.1), 0.0);
	qcar_input_kind k;
	for (int i = 0; i <= QCAR_INPUT_SAMPLES; i++) {
		cr_expect_eq(qcar_input_kind_from_name(qcar_input_kind_name((qcar_input_kind)i), &k),
		             QCAR_OK);
		cr_expect_eq((int)k, i);
	}
	cr_expect_null(qcar_input_kind_name((qcar_input_kind)99));
	cr_expect_eq(qcar_input_kind_from_name("ramp", &k), QCAR_EINVAL);
	cr_expect_eq(qcar_input_kind_from_name(NULL, &k), QCAR_EINVAL);
}

static void expect_bad(qcar_input in, double dt, double dur, qcar_status want,
                       const char *field)
{
	qcar_error err;
	qcar_sim_plan p;
	cr_expect_eq(qcar_sim_plan_init(&p, &model, &in, dt, dur, &err), want, "%s", field);
	const char *got = err.field;
	cr_expect(got && strcmp(got, field) == 0, "want %s, got %s", field, got ? got : "NULL");
	cr_expect_gt(strlen(err.message), 0, "%s: no message", field);
	cr_expect_eq(err.line, 0);
}

Test(sim, every_input_check)
{
	qcar_input ok = qcar_input_paper(), in;
	expect_bad(ok, 0.0, 5.0, QCAR_EINVAL, "dt");
	expect_bad(ok, NAN, 5.0, QCAR_EINVAL, "dt");
	expect_bad(ok, 0.001, -1.0, QCAR_EINVAL, "duration");
	expect_bad(ok, 0.001, INFINITY, QCAR_EINVAL, "duration");
	expect_bad(ok, 6.0, 5.0, QCAR_EINVAL, "dt");
	expect_bad(ok, 1e-6, 1001.0, QCAR_ERANGE, "duration");   /* > 10^9 steps */
	in = ok; in.amplitude_m = NAN;      expect_bad(in, 0.001, 5.0, QCAR_EINVAL, "amplitude");
	in = ok; in.start_s = -0.1;         expect_bad(in, 0.001, 5.0, QCAR_EINVAL, "start");
	in = ok; in.start_s = 5.0;          expect_bad(in, 0.001, 5.0, QCAR_EINVAL, "start");
	in = ok; in.width_s = 0.0;          expect_bad(in, 0.001, 5.0, QCAR_EINVAL, "width");
	in = ok; in.width_s = 4.5;          expect_bad(in, 0.001, 5.0, QCAR_ERANGE, "width");
	in = ok; in.kind = QCAR_INPUT_BUMP; in.width_s = -1.0;
	expect_bad(in, 0.001, 5.0, QCAR_EINVAL, "width");
	in = ok; in.kind = QCAR_INPUT_SINE; in.frequency_hz = 0.0;
	expect_bad(in, 0.001, 5.0, QCAR_EINVAL, "frequency");
	in.frequency_hz = 500.0;                   /* the Nyquist frequency itself */
	expect_bad(in, 0.001, 5.0, QCAR_ERANGE, "frequency");
	in = ok; in.kind = QCAR_INPUT_BUMP; in.width_s = 0.0019;   /* < 2 dt */
	expect_bad(in, 0.001, 5.0, QCAR_ERANGE, "width");
	in = ok; in.kind = (qcar_input_kind)42;
	expect_bad(in, 0.001, 5.0, QCAR_EINVAL, "kind");
	double s[3] = { 0, 1, NAN };
	in = ok; in.kind = QCAR_INPUT_SAMPLES; in.samples = s; in.n_samples = 3;
	expect_bad(in, 0.1, 0.2, QCAR_EINVAL, "samples");          /* a NaN */
	expect_bad(in, 0.1, 0.5, QCAR_EINVAL, "samples");          /* too few */
	in.samples = NULL;
	expect_bad(in, 0.1, 0.2, QCAR_EINVAL, "samples");
	/* The edge cases that are fine. */
	qcar_sim_plan p;
	in = ok; in.start_s = 0.0; in.width_s = 5.0;
	cr_expect_eq(qcar_sim_plan_init(&p, &model, &in, 0.001, 5.0, NULL), QCAR_OK);
	cr_expect_eq(qcar_sim_plan_init(&p, &model, &ok, 5.0, 5.0, NULL), QCAR_OK);
	/* Other arguments. */
	cr_expect_eq(qcar_sim_plan_init(NULL, &model, &ok, 0.001, 5.0, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_input_validate(NULL, 0.001, 5.0, NULL), QCAR_EINVAL);
	qcar_model bad = model;
	bad.vehicle.body_mass_kg = -1.0;
	cr_expect_eq(qcar_sim_plan_init(&p, &bad, &ok, 0.001, 5.0, NULL), QCAR_EBODY_MASS);
	qcar_error err;
	cr_expect_eq(qcar_sim_plan_init(&p, &bad, &ok, 0.001, 5.0, &err), QCAR_EBODY_MASS);
	cr_expect(err.field && strcmp(err.field, "vehicle") == 0);
	/* The message quotes the figures that decided. */
	cr_expect_eq(qcar_input_validate(&ok, 6.0, 5.0, &err), QCAR_EINVAL);
	cr_expect_str_eq(err.message, "must not exceed the duration 5 s");
	cr_expect_eq(qcar_input_validate(NULL, 0.001, 5.0, &err), QCAR_EINVAL);
	cr_expect_null(err.field);
	cr_expect_eq(qcar_sim_plan_run(NULL, NULL, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_sim_plan_run(&p, NULL, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_sim_plan_stream(&p, NULL, NULL), QCAR_EINVAL);
	qcar_discrete d;
	cr_expect_eq(qcar_discrete_init(&d, &model, 0.0, QCAR_HOLD_ZERO), QCAR_EINVAL);
	cr_expect_eq(qcar_discrete_init(&d, &model, 0.1, (qcar_hold)7), QCAR_EINVAL);
	cr_expect_eq(qcar_discrete_init(NULL, &model, 0.1, QCAR_HOLD_ZERO), QCAR_EINVAL);
	qcar_sim_check c;
	cr_expect_eq(qcar_sim_check_modal(NULL, &c, ws), QCAR_EINVAL);
	cr_expect_eq(qcar_sim_check_modal(&p, &c, NULL), QCAR_EINVAL);   /* no workspace */
	cr_expect_eq(qcar_sim_check_dopri(&p, 1e-10, 1e-12, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_sim_check_dopri(&p, 0.0, 1e-12, &c), QCAR_EINVAL);
	in = ok; in.kind = QCAR_INPUT_BUMP;
	cr_assert_eq(qcar_sim_plan_init(&p, &model, &in, 0.001, 5.0, NULL), QCAR_OK);
	cr_expect_eq(qcar_sim_check_modal(&p, &c, ws), QCAR_EINVAL);   /* step and pulse only */
	qcar_sim_summary sm;
	cr_expect_eq(qcar_sim_summarize(NULL, &sm), QCAR_EINVAL);
	cr_expect_eq(qcar_sim_summarize_arrays(&p, NULL, NULL, &sm), QCAR_EINVAL);
}

Test(sim, modal_check_needs_a_diagonalisable_a)
{
	/* Critical damping of a one-mass limit is not reachable with two
	 * masses, but a singular eigenvector matrix is: with A's values
	 * overwritten by a Jordan-like nilpotent block the eigenvectors
	 * coincide and V is singular. */
	qcar_sim_plan p;
	qcar_input in = qcar_input_paper();
	cr_assert_eq(qcar_sim_plan_init(&p, &model, &in, 0.001, 5.0, NULL), QCAR_OK);
	memset(p.model.a, 0, sizeof p.model.a);
	p.model.a[0][1] = p.model.a[1][2] = p.model.a[2][3] = 1.0;
	qcar_sim_check c;
	cr_expect_eq(qcar_sim_check_modal(&p, &c, ws), QCAR_ELAPACK);
}

/* ---- Summary against the definitions, written out here directly ---- */

Test(sim, summary_matches_direct_definitions)
{
	const qcar_input ins[3] = { qcar_input_paper(), pulse(-0.3, 0.2, 0.4), qcar_input_paper() };
	for (int ii = 0; ii < 3; ii++) {
		qcar_input in = ins[ii];
		if (ii == 2) {
			in.kind = QCAR_INPUT_STEP;
			in.start_s = 0.5;
		}
		qcar_sim_plan p;
		cr_assert_eq(qcar_sim_plan_init(&p, &model, &in, 0.001, 5.0, NULL), QCAR_OK);
		size_t n = qcar_sim_plan_samples(&p);
		double *q = malloc(n * sizeof *q), *y = malloc(n * S * sizeof *y);
		cr_assert_eq(qcar_sim_plan_run(&p, q, y), QCAR_OK);
		qcar_sim_summary sm, sa;
		cr_assert_eq(qcar_sim_summarize(&p, &sm), QCAR_OK);
		cr_assert_eq(qcar_sim_summarize_arrays(&p, q, y, &sa), QCAR_OK);
		cr_expect(memcmp(&sm, &sa, sizeof sm) == 0, "stream and array summaries differ");

		const double a = in.amplitude_m, amp = fabs(a), dt = 0.001;
		const double t_end = in.kind == QCAR_INPUT_STEP ? in.start_s : in.start_s + in.width_s;
		const double final_q = in.kind == QCAR_INPUT_STEP ? a : 0.0;
		const size_t k_end = (size_t)llround(t_end / dt);
		cr_expect(fabs(sm.input_end_s - t_end) <= 1e-12);
		for (int s = 0; s < S; s++) {
			const qcar_signal_summary *g = &sm.signal[s];
			double pk = 0, mx = -INFINITY, sq = 0;
			size_t kpk = 0;
			for (size_t k = 0; k < n; k++) {
				double v = y[AT(k, s)];
				if (fabs(v) > fabs(pk)) { pk = v; kpk = k; }
				mx = fmax(mx, v);
				sq += v * v;
			}
			cr_expect_eq(g->peak, pk);
			cr_expect_eq(g->peak_time_s, (double)kpk * dt);
			cr_expect_eq(g->max, mx);
			cr_expect(tu_close_rel(g->rms, sqrt(sq / (double)n), 1e-12));
			int metres = s == QCAR_SIG_WHEEL || s == QCAR_SIG_BODY || s == QCAR_SIG_TRAVEL ||
			             s == QCAR_SIG_TIRE;
			double band = 0.02 * (metres ? amp : fabs(pk));
			cr_expect(tu_close_rel(g->settle_band, band, 4 * EPS));
			double fin = (s == QCAR_SIG_WHEEL || s == QCAR_SIG_BODY) ? final_q : 0.0;
			/* C x_s + D q rounds; bound: 4 eps of the sum of the terms. */
			double terms = (fabs(model.c[s][0]) + fabs(model.c[s][1]) + fabs(model.d[s])) *
			               fabs(final_q);
			cr_expect(fabs(g->final_value - fin) <= 4 * EPS * terms, "%s final %g",
			          qcar_signal_name((qcar_signal)s), g->final_value);
			/* Settling: first sample after the last one outside the band. */
			size_t last_out = 0;
			int any = 0;
			for (size_t k = k_end; k < n; k++)
				if (fabs(y[AT(k, s)] - fin) > band) { last_out = k; any = 1; }
			double want = !any ? t_end : (double)(last_out + 1) * dt;
			if (any && last_out == n - 1)
				want = (double)(n - 1) * dt;
			cr_expect(fabs(g->settle_time_s - want) <= 1e-12, "%s settle %g want %g",
			          qcar_signal_name((qcar_signal)s), g->settle_time_s, want);
			cr_expect_eq(g->settled, !(any && last_out == n - 1));
			/* Extrema: samples strictly above (below) both neighbours after
			 * the end; this test's signals have no plateaus there except
			 * exact rest, which we exclude by checking there is none. */
			int ext = 0, ext_out = 0;
			for (size_t k = k_end + 1; k + 1 < n; k++) {
				double l = y[AT((k - 1), s)], c = y[AT(k, s)], r = y[AT((k + 1), s)];
				cr_assert(c != l && c != r, "plateau at %zu", k);
				if ((c > l && c > r) || (c < l && c < r)) {
					if (ext < QCAR_SUMMARY_EXTREMA)
						cr_expect_eq(g->extremum_time_s[ext], (double)k * dt);
					ext++;
					ext_out += fabs(c - fin) > band;
				}
			}
			cr_expect_eq(g->extrema, ext, "%s extrema %d want %d",
			             qcar_signal_name((qcar_signal)s), g->extrema, ext);
			cr_expect_eq(g->extrema_outside_band, ext_out);
			if (s == QCAR_SIG_WHEEL || s == QCAR_SIG_BODY) {
				cr_expect(g->has_overshoot);
				double ratio = (a > 0 ? mx : -g->min) / amp;
				cr_expect_eq(g->peak_ratio, ratio);
				cr_expect_eq(g->overshoot, ratio - 1.0);
			} else {
				cr_expect(!g->has_overshoot);
			}
		}
		cr_expect(tu_close_rel(sm.vel_peak_ratio, fabs(sm.signal[QCAR_SIG_WHEEL_VEL].peak) /
		                                             fabs(sm.signal[QCAR_SIG_BODY_VEL].peak),
		                       4 * EPS));
		if (in.kind == QCAR_INPUT_PULSE) {
			double f = 0;
			size_t cnt = 0;
			for (size_t k = (size_t)llround(in.start_s / dt); k < k_end; k++, cnt++)
				f += pow(y[k * S + QCAR_SIG_WHEEL] - q[k], 2);
			cr_expect(tu_close_rel(sm.wheel_follow_rms, sqrt(f / (double)cnt) / amp, 1e-12));
		}
		free(q);
		free(y);
	}
}

Test(sim, summary_counts_a_plateau_once_and_reports_unsettled)
{
	/* Hand-made samples through the array summary: q is a profile that is
	 * zero from 0.3 s on; y is chosen, not simulated. */
	enum { N = 10 };
	double q[N + 1] = { 0, 0.5, 1, 0.5, 0 }, y[(N + 1) * S];
	const double body[N + 1] = { 0, 0, 0, 0, 0.5, 0.9, 0.9, 0.9, 0.2, 0.3, 0.3 };
	memset(y, 0, sizeof y);
	for (int k = 0; k <= N; k++)
		y[k * S + QCAR_SIG_BODY] = body[k];
	qcar_input in;
	memset(&in, 0, sizeof in);
	in.kind = QCAR_INPUT_SAMPLES;
	in.samples = q;
	in.n_samples = N + 1;
	in.amplitude_m = 1.0;
	qcar_sim_plan p;
	cr_assert_eq(qcar_sim_plan_init(&p, &model, &in, 0.1, 1.0, NULL), QCAR_OK);
	cr_expect(fabs(p.input_end_s - 0.4) <= 1e-15);
	qcar_sim_summary sm;
	cr_assert_eq(qcar_sim_summarize_arrays(&p, q, y, &sm), QCAR_OK);
	const qcar_signal_summary *g = &sm.signal[QCAR_SIG_BODY];
	/* From k = 4: up to the plateau 0.9 (k 5-7, a maximum at k = 5), down
	 * to 0.2 (a minimum at k = 8), up to 0.3 and flat: two extrema. */
	cr_expect_eq(g->extrema, 2);
	cr_expect(fabs(g->extremum_time_s[0] - 0.5) <= 1e-15);
	cr_expect_eq(g->extremum_value[0], 0.9);
	cr_expect(fabs(g->extremum_time_s[1] - 0.8) <= 1e-15);
	cr_expect_eq(g->extrema_outside_band, 2);
	cr_expect(!g->settled);
	cr_expect(fabs(g->settle_time_s - 1.0) <= 1e-15);
	cr_expect_eq(g->peak, 0.9);
	cr_expect(fabs(g->peak_time_s - 0.5) <= 1e-15);   /* first of the tie */
}
