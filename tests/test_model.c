/* test_model.c - the state-space model against equation (1) written out. */
#include <criterion/criterion.h>
#include <complex.h>

#include "testutil.h"
#include "qcar.h"

static qcar_vehicle odd_vehicle(void)
{
	/* Distinct, non-round values so that a swapped index shows. */
	qcar_vehicle v = { 37.3, 291.7, 18345.0, 1234.5, 210987.0 };
	return v;
}

Test(model, state_equations_match_equation_1)
{
	qcar_vehicle v = odd_vehicle();
	qcar_model m;
	cr_assert_eq(qcar_model_init(&m, &v), QCAR_OK);
	const double states[3][4] = {
		{ 0.01, -0.02, 0.3, -0.1 }, { -0.7, 0.2, 0.0, 1.5 }, { 1.0, 1.0, 1.0, 1.0 },
	};
	const double q[3] = { 0.05, -0.3, 1.0 };
	for (int s = 0; s < 3; s++) {
		double z1 = states[s][0], z2 = states[s][1], v1 = states[s][2], v2 = states[s][3];
		/* Equation (1) solved for the accelerations by hand. */
		double body_acc = (-v.damping_ns_m * (v2 - v1) - v.spring_n_m * (z2 - z1)) / v.body_mass_kg;
		double wheel_acc = (-v.damping_ns_m * (v1 - v2) - v.spring_n_m * (z1 - z2) -
		                    v.tire_n_m * (z1 - q[s])) / v.wheel_mass_kg;
		double expect[4] = { v1, v2, wheel_acc, body_acc };
		for (int i = 0; i < 4; i++) {
			double dx = m.b[i] * q[s];
			double mag = fabs(m.b[i] * q[s]);
			for (int j = 0; j < 4; j++) {
				dx += m.a[i][j] * states[s][j];
				mag += fabs(m.a[i][j] * states[s][j]);
			}
			cr_assert(fabs(dx - expect[i]) <= 8 * DBL_EPSILON * mag,
			          "row %d state %d: %.17g vs %.17g", i, s, dx, expect[i]);
		}
		/* Output rows: y = C x + D q, against the definitions. */
		double want[QCAR_SIG_COUNT] = { z1, z2, v1, v2, wheel_acc, body_acc, z2 - z1, z1 - q[s] };
		for (int k = 0; k < QCAR_SIG_COUNT; k++) {
			double y = m.d[k] * q[s], mag = fabs(y);
			for (int j = 0; j < 4; j++) {
				y += m.c[k][j] * states[s][j];
				mag += fabs(m.c[k][j] * states[s][j]);
			}
			cr_assert(fabs(y - want[k]) <= 8 * DBL_EPSILON * mag, "signal %s",
			          qcar_signal_name((qcar_signal)k));
		}
	}
}

Test(model, charpoly_is_det_of_quadratic_matrix_pencil)
{
	qcar_vehicle v = odd_vehicle();
	qcar_model m;
	cr_assert_eq(qcar_model_init(&m, &v), QCAR_OK);
	double coef[5];
	cr_assert_eq(qcar_model_charpoly(&m, coef), QCAR_OK);
	const double complex s_values[] = { 1.0, -3.0 + 2.0 * I, 0.5 * I, 40.0 - 70.0 * I };
	for (size_t n = 0; n < sizeof s_values / sizeof s_values[0]; n++) {
		double complex s = s_values[n];
		/* det [[m1 s^2 + C s + K + Kt, -(C s + K)], [-(C s + K), m2 s^2 + C s + K]] */
		double complex a = v.wheel_mass_kg * s * s + v.damping_ns_m * s + v.spring_n_m + v.tire_n_m;
		double complex d = v.body_mass_kg * s * s + v.damping_ns_m * s + v.spring_n_m;
		double complex b = v.damping_ns_m * s + v.spring_n_m;
		double complex det = a * d - b * b;
		double complex p = 0.0;
		double scale = 0.0;
		for (int i = 0; i < 5; i++) {
			p = p * s + coef[i];
			scale = scale * cabs(s) + fabs(coef[i]);
		}
		double scale_det = cabs(a * d) + cabs(b * b);
		cr_assert(cabs(p - det) <= 64 * DBL_EPSILON * fmax(scale, scale_det),
		          "s #%zu: |p - det| = %g", n, cabs(p - det));
	}
}

Test(model, validation_names_each_parameter)
{
	const qcar_vehicle good = qcar_vehicle_table1();
	cr_assert_eq(qcar_vehicle_validate(&good), QCAR_OK);
	cr_assert_eq(qcar_vehicle_validate(NULL), QCAR_EINVAL);
	const double bad_values[] = { 0.0, -1.0, NAN, INFINITY, -INFINITY };
	for (size_t b = 0; b < sizeof bad_values / sizeof bad_values[0]; b++) {
		qcar_vehicle v = good;
		v.wheel_mass_kg = bad_values[b];
		cr_assert_eq(qcar_vehicle_validate(&v), QCAR_EWHEEL_MASS);
		v = good;
		v.body_mass_kg = bad_values[b];
		cr_assert_eq(qcar_vehicle_validate(&v), QCAR_EBODY_MASS);
		v = good;
		v.spring_n_m = bad_values[b];
		cr_assert_eq(qcar_vehicle_validate(&v), QCAR_ESPRING);
		v = good;
		v.tire_n_m = bad_values[b];
		cr_assert_eq(qcar_vehicle_validate(&v), QCAR_ETIRE);
		v = good;
		v.damping_ns_m = bad_values[b];
		/* Zero damping is allowed; negative and non-finite are not. */
		cr_assert_eq(qcar_vehicle_validate(&v), bad_values[b] == 0.0 ? QCAR_OK : QCAR_EDAMPING);
	}
	qcar_model m;
	qcar_vehicle v = good;
	v.tire_n_m = -5.0;
	memset(&m, 0x5a, sizeof m);
	qcar_model before = m;
	cr_assert_eq(qcar_model_init(&m, &v), QCAR_ETIRE);
	cr_assert(memcmp(&m, &before, sizeof m) == 0, "model touched on failure");
	cr_assert_eq(qcar_model_init(NULL, &good), QCAR_EINVAL);
	cr_assert_eq(qcar_model_charpoly(NULL, (double[5]){ 0 }), QCAR_EINVAL);
	cr_assert_eq(qcar_model_charpoly(&m, NULL), QCAR_EINVAL);
}

Test(model, signal_names_round_trip)
{
	for (int k = 0; k < QCAR_SIG_COUNT; k++) {
		qcar_signal s;
		cr_assert_eq(qcar_signal_from_name(qcar_signal_name((qcar_signal)k), &s), QCAR_OK);
		cr_assert_eq((int)s, k);
	}
	qcar_signal s;
	cr_assert_eq(qcar_signal_from_name("chassis", &s), QCAR_EINVAL);
	cr_assert_null(qcar_signal_name(QCAR_SIG_COUNT));
	cr_assert_str_eq(qcar_strerror(QCAR_ETIRE), "tire stiffness Kt must be finite and > 0");
	for (int k = 0; k <= QCAR_STATUS_COUNT; k++)
		cr_assert_not_null(qcar_strerror((qcar_status)k));
}
