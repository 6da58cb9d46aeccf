/* test_dopri.c - the Dormand-Prince integrator on problems with known
 * solutions, its stopping at t_end, and its errors. */
#include <criterion/criterion.h>

#include <float.h>
#include <math.h>

#include "core/core_private.h"

static qcar_status decay(void *ctx, double t, const double *x, double *dx)
{
	(void)ctx; (void)t;
	dx[0] = -x[0];
	return QCAR_OK;
}

static qcar_status oscillator(void *ctx, double t, const double *x, double *dx)
{
	const double w = *(const double *)ctx;
	(void)t;
	dx[0] = x[1];
	dx[1] = -w * w * x[0];
	return QCAR_OK;
}

Test(dopri, exponential_decay_within_tolerance)
{
	const double tols[] = { 1e-6, 1e-9, 1e-12 };
	for (int i = 0; i < 3; i++) {
		qcar_dopri *d;
		cr_assert_eq(qcar_dopri_alloc(1, decay, NULL, tols[i], 0.0, &d), QCAR_OK);
		double t = 0.0, x = 1.0;
		cr_assert_eq(qcar_dopri_advance(d, &t, 5.0, &x), QCAR_OK);
		cr_expect_eq(t, 5.0);
		/* A global error of a few tens of the per-step tolerance over 5 time
		 * constants is what error-per-step control gives; bound: 100 rtol. */
		cr_expect(fabs(x - exp(-5.0)) <= 100 * tols[i] * exp(-5.0), "rtol %g: rel %g",
		          tols[i], fabs(x - exp(-5.0)) / exp(-5.0));
		qcar_dopri_stats st = qcar_dopri_get_stats(d);
		cr_expect_gt(st.steps, 0);
		/* First same as last: 6 evaluations a tried step, 2 to start. */
		cr_expect_eq(st.evaluations, 6 * (st.steps + st.rejected) + 2);
		qcar_dopri_free(d);
	}
}

Test(dopri, harmonic_oscillator_over_ten_periods)
{
	double w = 2.0 * CORE_PI * 3.0;   /* 3 Hz */
	qcar_dopri *d;
	const double rtol = 1e-10, atol = 1e-12;
	cr_assert_eq(qcar_dopri_alloc(2, oscillator, &w, rtol, atol, &d), QCAR_OK);
	double t = 0.0, x[2] = { 1.0, 0.0 }, worst = 0.0;
	/* Stop at 100 output points; each stop must land exactly. */
	for (int k = 1; k <= 100; k++) {
		double te = k * (10.0 / 3.0) / 100.0;
		cr_assert_eq(qcar_dopri_advance(d, &t, te, x), QCAR_OK);
		cr_assert_eq(t, te);
		worst = fmax(worst, fabs(x[0] - cos(w * te)));
		worst = fmax(worst, fabs(x[1] + w * sin(w * te)) / w);
	}
	/* Ten periods of phase error, each step within rtol: bound 1000 rtol. */
	cr_expect(worst <= 1000 * rtol, "worst %g", worst);
	qcar_dopri_free(d);
}

Test(dopri, fifth_order_convergence)
{
	/* Error-per-step control makes the global error roughly proportional
	 * to the tolerance: tightening it 1000 times shrinks the error by a
	 * factor between 100 and 10000. */
	double err[2];
	const double tol[2] = { 1e-5, 1e-8 };
	double w = 1.0;
	for (int i = 0; i < 2; i++) {
		qcar_dopri *d;
		cr_assert_eq(qcar_dopri_alloc(2, oscillator, &w, tol[i], tol[i], &d), QCAR_OK);
		double t = 0.0, x[2] = { 1.0, 0.0 };
		cr_assert_eq(qcar_dopri_advance(d, &t, 20.0, x), QCAR_OK);
		err[i] = hypot(x[0] - cos(20.0), x[1] + sin(20.0));
		qcar_dopri_free(d);
	}
	cr_expect(err[0] / err[1] > 100 && err[0] / err[1] < 1e4, "ratio %g", err[0] / err[1]);
}

typedef struct jump_ctx {
	double t_jump;
	long late;   /* evaluations beyond the allowed end */
	double t_limit;
} jump_ctx;

static qcar_status step_input(void *vctx, double t, const double *x, double *dx)
{
	jump_ctx *c = vctx;
	if (t > c->t_limit)
		c->late++;
	dx[0] = (t < c->t_jump ? 1.0 : 0.0) - x[0];
	return QCAR_OK;
}

Test(dopri, never_evaluates_beyond_t_end)
{
	/* x' = 1 - x up to t = 1, integrated to exactly 1: x = 1 - e^-1. */
	jump_ctx c = { 1.0, 0, 1.0 };
	qcar_dopri *d;
	cr_assert_eq(qcar_dopri_alloc(1, step_input, &c, 1e-10, 1e-12, &d), QCAR_OK);
	double t = 0.0, x = 0.0;
	cr_assert_eq(qcar_dopri_advance(d, &t, 1.0, &x), QCAR_OK);
	cr_expect_eq(c.late, 0);
	cr_expect(fabs(x - (1.0 - exp(-1.0))) <= 1e-8, "%g", x - (1.0 - exp(-1.0)));
	qcar_dopri_free(d);
}

static qcar_status fails(void *ctx, double t, const double *x, double *dx)
{
	(void)ctx; (void)x;
	dx[0] = 0.0;
	return t > 0.5 ? QCAR_EIO : QCAR_OK;
}

static qcar_status makes_nan(void *ctx, double t, const double *x, double *dx)
{
	(void)ctx; (void)t; (void)x;
	dx[0] = NAN;
	return QCAR_OK;
}

static qcar_status blows_up(void *ctx, double t, const double *x, double *dx)
{
	(void)ctx; (void)t;
	dx[0] = x[0] * x[0];   /* x = 1 / (1 - t): infinite at t = 1 */
	return QCAR_OK;
}

Test(dopri, errors)
{
	qcar_dopri *d;
	cr_expect_eq(qcar_dopri_alloc(1, decay, NULL, 1e-6, 0, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_dopri_alloc(0, decay, NULL, 1e-6, 0, &d), QCAR_EINVAL);
	cr_expect_eq(qcar_dopri_alloc(1, NULL, NULL, 1e-6, 0, &d), QCAR_EINVAL);
	cr_expect_eq(qcar_dopri_alloc(1, decay, NULL, 0.0, 0, &d), QCAR_EINVAL);
	cr_expect_eq(qcar_dopri_alloc(1, decay, NULL, 1e-6, -1.0, &d), QCAR_EINVAL);
	cr_expect_eq(qcar_dopri_alloc(1, decay, NULL, NAN, 0, &d), QCAR_EINVAL);
	cr_expect_null(d);   /* nothing to free after a failure */
	qcar_dopri_stats none = qcar_dopri_get_stats(NULL);
	cr_expect(none.steps == 0 && none.rejected == 0 && none.evaluations == 0);

	cr_assert_eq(qcar_dopri_alloc(1, decay, NULL, 1e-6, 0, &d), QCAR_OK);
	double t = 1.0, x = 1.0;
	cr_expect_eq(qcar_dopri_advance(d, &t, 0.5, &x), QCAR_EINVAL);
	cr_expect_eq(qcar_dopri_advance(d, &t, NAN, &x), QCAR_EINVAL);
	cr_expect_eq(qcar_dopri_advance(d, &t, 1.0, &x), QCAR_OK);   /* empty interval */
	qcar_dopri_free(d);
	qcar_dopri_free(NULL);

	cr_assert_eq(qcar_dopri_alloc(1, fails, NULL, 1e-6, 0, &d), QCAR_OK);
	t = 0.0;
	cr_expect_eq(qcar_dopri_advance(d, &t, 1.0, &x), QCAR_EIO);
	qcar_dopri_free(d);

	cr_assert_eq(qcar_dopri_alloc(1, makes_nan, NULL, 1e-6, 0, &d), QCAR_OK);
	t = 0.0;
	cr_expect_eq(qcar_dopri_advance(d, &t, 1.0, &x), QCAR_ENONFINITE);
	qcar_dopri_free(d);

	cr_assert_eq(qcar_dopri_alloc(1, blows_up, NULL, 1e-6, 1e-6, &d), QCAR_OK);
	t = 0.0;
	x = 1.0;
	qcar_status st = qcar_dopri_advance(d, &t, 2.0, &x);
	cr_expect(st == QCAR_ENOCONVERGE, "status %d", st);
	qcar_dopri_free(d);
}

/* The dense output on one step of a chosen length: a tolerance so loose
 * that the first step is the whole span (the starting step is capped by
 * it) and is accepted.  Returns the interpolant's largest error against
 * e^(lambda t) at seven interior points. */
static double dense_error_one_step(double h)
{
	qcar_dopri *d;
	cr_assert_eq(qcar_dopri_alloc(1, decay, NULL, 1e3, 1e3, &d), QCAR_OK);
	double t = 0.0, x = 1.0;
	cr_assert_eq(qcar_dopri_step(d, &t, h, &x), QCAR_OK);
	cr_assert_eq(t, h, "the one step covers the span");
	cr_assert_eq(qcar_dopri_get_stats(d).steps, 1);
	double worst = 0.0;
	for (int j = 1; j < 8; j++) {
		double tj = h * j / 8.0, xj;
		cr_assert_eq(qcar_dopri_dense(d, tj, &xj), QCAR_OK);
		worst = fmax(worst, fabs(xj - exp(-tj)));
	}
	qcar_dopri_free(d);
	return worst;
}

Test(dopri, dense_output_is_fourth_order)
{
	/* A fourth-order interpolant errs by C h^5 inside the step: halving h
	 * divides the error by 32 (between 24 and 40 allowed, for the h^6
	 * term).  A wrong coefficient of the continuous extension leaves an
	 * O(h) or O(h^2) term, a ratio of 2 or 4. */
	double e1 = dense_error_one_step(0.2), e2 = dense_error_one_step(0.1),
	       e3 = dense_error_one_step(0.05);
	cr_expect(e1 / e2 > 24.0 && e1 / e2 < 40.0, "ratio %g (%g, %g)", e1 / e2, e1, e2);
	cr_expect(e2 / e3 > 24.0 && e2 / e3 < 40.0, "ratio %g (%g, %g)", e2 / e3, e2, e3);
	/* And it is small in absolute terms: h^5 / 120 is the Taylor term. */
	cr_expect(e2 < 1e-5 / 120.0, "error %g at h = 0.1", e2);
}

Test(dopri, dense_output_follows_the_oscillator_between_steps)
{
	double w = 2.0 * CORE_PI * 3.0;   /* 3 Hz */
	const double rtol = 1e-10, atol = 1e-12, t_end = 10.0 / 3.0;
	qcar_dopri *d;
	cr_assert_eq(qcar_dopri_alloc(2, oscillator, &w, rtol, atol, &d), QCAR_OK);
	double t = 0.0, x[2] = { 1.0, 0.0 }, worst = 0.0;
	long steps = 0;
	while (t < t_end) {
		double t0 = t, x0[2] = { x[0], x[1] }, y[2];
		cr_assert_eq(qcar_dopri_step(d, &t, t_end, x), QCAR_OK);
		cr_assert(t > t0 && t <= t_end);
		steps++;
		/* The ends are the step's own points, exactly. */
		cr_assert_eq(qcar_dopri_dense(d, t0, y), QCAR_OK);
		cr_expect(y[0] == x0[0] && y[1] == x0[1]);
		cr_assert_eq(qcar_dopri_dense(d, t, y), QCAR_OK);
		cr_expect(y[0] == x[0] && y[1] == x[1]);
		for (int j = 1; j < 4; j++) {
			double tj = t0 + (t - t0) * j / 4.0;
			cr_assert_eq(qcar_dopri_dense(d, tj, y), QCAR_OK);
			worst = fmax(worst, fabs(y[0] - cos(w * tj)));
			worst = fmax(worst, fabs(y[1] + w * sin(w * tj)) / w);
		}
	}
	cr_expect_eq(t, t_end, "the last step lands on t_end");
	cr_expect_eq(qcar_dopri_get_stats(d).steps, steps);
	/* As the steps themselves over ten periods: 1000 rtol. */
	cr_expect(worst <= 1000 * rtol, "worst %g", worst);
	/* Outside the last step, or before any step: refused. */
	double y[2];
	cr_expect_eq(qcar_dopri_dense(d, t + 1e-3, y), QCAR_EINVAL);
	cr_expect_eq(qcar_dopri_dense(d, 0.0, y), QCAR_EINVAL);
	cr_expect_eq(qcar_dopri_dense(d, NAN, y), QCAR_EINVAL);
	cr_expect_eq(qcar_dopri_step(d, &t, t_end, x), QCAR_OK, "t == t_end: a no-op");
	cr_expect_eq(qcar_dopri_get_stats(d).steps, steps);
	cr_expect_eq(qcar_dopri_step(d, &t, t_end - 1.0, x), QCAR_EINVAL);
	qcar_dopri_free(d);
	cr_assert_eq(qcar_dopri_alloc(2, oscillator, &w, rtol, atol, &d), QCAR_OK);
	cr_expect_eq(qcar_dopri_dense(d, 0.0, y), QCAR_EINVAL, "no step taken yet");
	cr_expect_eq(qcar_dopri_dense(NULL, 0.0, y), QCAR_EINVAL);
	qcar_dopri_free(d);
}

/* The step's end is where it landed, t_end for the last one, though
 * t + (t_end - t) falls one ulp short of t_end here: the interpolant is
 * defined there all the same, and gives the step's x exactly. */
Test(dopri, dense_output_ends_where_the_step_landed)
{
	const double t0 = 0.0038724881763701063, t_end = 0.2059287289166902;
	cr_assert(t0 + (t_end - t0) != t_end, "the case needs t + h off t_end");
	qcar_dopri *d;
	cr_assert_eq(qcar_dopri_alloc(1, decay, NULL, 1e3, 1e3, &d), QCAR_OK);
	double t = t0, x = 1.0, y = 0.0;
	cr_assert_eq(qcar_dopri_step(d, &t, t_end, &x), QCAR_OK);
	cr_assert_eq(t, t_end, "one step covers the span and lands on t_end");
	cr_expect_eq(qcar_dopri_dense(d, t_end, &y), QCAR_OK);
	cr_expect(y == x, "%.17g against %.17g", y, x);
	cr_expect_eq(qcar_dopri_dense(d, t0, &y), QCAR_OK);
	cr_expect(y == 1.0);
	qcar_dopri_free(d);
}
