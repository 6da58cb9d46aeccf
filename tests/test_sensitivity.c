/* test_sensitivity.c - analytic sensitivities against central differences
 * and against closed-form scaling laws. */
#include <criterion/criterion.h>
#include <complex.h>

#include "testutil.h"
#include "qcar.h"

static qcar_modes modes_of(qcar_vehicle v, qcar_modes_workspace *ws)
{
	qcar_model m;
	qcar_modes out;
	cr_assert_eq(qcar_model_init(&m, &v), QCAR_OK);
	cr_assert_eq(qcar_modes_compute(&m, &out, ws), QCAR_OK);
	return out;
}

static void compare(qcar_vehicle v)
{
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	qcar_modes m = modes_of(v, ws);
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &m.pole[i];
		if (p->im <= 0.0)
			continue;
		qcar_sensitivity a, n;
		cr_assert_eq(qcar_sensitivity_analytic(&v, p->re, p->im, &a), QCAR_OK);
		cr_assert_eq(qcar_sensitivity_numeric(&v, p->mode, 1e-5, ws, &n), QCAR_OK);
		for (int k = 0; k < QCAR_PARAM_COUNT; k++) {
			/* Central differences with h = 1e-5: truncation ~h^2, rounding
			 * ~eps/h * (condition); 1e-7 absolute covers both. */
			cr_assert(fabs(a.dln_fn[k] - n.dln_fn[k]) <= 1e-7, "mode %d %s: dln_fn %.10g vs %.10g",
			          p->mode, qcar_param_name((qcar_param)k), a.dln_fn[k], n.dln_fn[k]);
			cr_assert(fabs(a.dzeta[k] - n.dzeta[k]) <= 1e-7, "mode %d %s: dzeta %.10g vs %.10g",
			          p->mode, qcar_param_name((qcar_param)k), a.dzeta[k], n.dzeta[k]);
		}
	}
	qcar_modes_workspace_free(ws);
}

Test(sensitivity, analytic_matches_central_differences)
{
	compare(qcar_vehicle_table1());
	qcar_vehicle light = qcar_vehicle_table1();
	light.damping_ns_m = 150.0;
	compare(light);
	qcar_vehicle heavy = { 60.0, 500.0, 35000.0, 4000.0, 250000.0 };
	compare(heavy);
}

Test(sensitivity, scaling_laws)
{
	/* Two exact laws of p(s) = det(M s^2 + Cd s + Ks): scaling all five
	 * parameters by one factor leaves the poles where they are; scaling the
	 * stiffnesses by b^2 and the damping by b multiplies every pole by b. */
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	qcar_modes m = modes_of(v, ws);
	for (int i = 0; i < QCAR_NSTATE; i += 2) {
		qcar_sensitivity a;
		cr_assert_eq(qcar_sensitivity_analytic(&v, m.pole[i].re, m.pole[i].im, &a), QCAR_OK);
		double sum_fn = 0.0, sum_zeta = 0.0;
		for (int k = 0; k < QCAR_PARAM_COUNT; k++) {
			sum_fn += a.dln_fn[k];
			sum_zeta += a.dzeta[k];
		}
		cr_assert(fabs(sum_fn) <= 64 * DBL_EPSILON, "sum %g", sum_fn);
		cr_assert(fabs(sum_zeta) <= 64 * DBL_EPSILON, "sum %g", sum_zeta);
		/* Scaling stiffnesses by b^2 and damping by b multiplies s by b:
		 * 2 (dK + dKt) + dC = 1 for ln fn, 0 for zeta. */
		double s = 2 * (a.dln_fn[QCAR_PARAM_K] + a.dln_fn[QCAR_PARAM_KT]) + a.dln_fn[QCAR_PARAM_C];
		double z = 2 * (a.dzeta[QCAR_PARAM_K] + a.dzeta[QCAR_PARAM_KT]) + a.dzeta[QCAR_PARAM_C];
		cr_assert(fabs(s - 1.0) <= 64 * DBL_EPSILON, "%g", s);
		cr_assert(fabs(z) <= 64 * DBL_EPSILON, "%g", z);
	}
	qcar_modes_workspace_free(ws);
}

Test(sensitivity, errors_and_limits)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_sensitivity s;
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	cr_assert_eq(qcar_sensitivity_analytic(NULL, -1, 1, &s), QCAR_EINVAL);
	cr_assert_eq(qcar_sensitivity_analytic(&v, -1, 1, NULL), QCAR_EINVAL);
	cr_assert_eq(qcar_sensitivity_numeric(&v, 1, 0.0, ws, &s), QCAR_EINVAL);
	cr_assert_eq(qcar_sensitivity_numeric(&v, 0, 1e-6, ws, &s), QCAR_EINVAL);
	cr_assert_eq(qcar_sensitivity_numeric(&v, 9, 1e-6, ws, &s), QCAR_EINVAL);
	cr_assert_eq(qcar_sensitivity_numeric(&v, 1, 1e-6, NULL, &s), QCAR_EINVAL);
	v.damping_ns_m = -1.0;
	cr_assert_eq(qcar_sensitivity_analytic(&v, -1, 1, &s), QCAR_EINVAL);
	/* Undamped: the ln C derivative is zero by definition. */
	v.damping_ns_m = 0.0;
	qcar_modes m = modes_of(v, ws);
	cr_assert_eq(qcar_sensitivity_analytic(&v, m.pole[0].re, m.pole[0].im, &s), QCAR_OK);
	cr_assert_eq(s.dln_fn[QCAR_PARAM_C], 0.0);
	cr_assert_eq(qcar_sensitivity_numeric(&v, 1, 1e-6, ws, &s), QCAR_OK);
	cr_assert_eq(s.dzeta[QCAR_PARAM_C], 0.0);
	qcar_modes_workspace_free(ws);
}
