/* test_model.c - the parameter table against the contract, and the
 * state-space model against equation (1) written out. */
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

/* ---- the parameter table ---- */

/* What the interface contract says of each parameter, written out here so
 * that the table is checked against it rather than against itself. */
static const struct {
	const char *option;   /* also the short name and the INI key */
	const char *metavar;
	double table1;
	int nonnegative;      /* bound >= 0 instead of > 0 */
	qcar_status invalid;
} contract[QCAR_PARAM_COUNT] = {
	[QCAR_PARAM_M1] = { "m1", "KG", 45.4, 0, QCAR_EWHEEL_MASS },
	[QCAR_PARAM_M2] = { "m2", "KG", 317.5, 0, QCAR_EBODY_MASS },
	[QCAR_PARAM_K] = { "k", "N/M", 22000.0, 0, QCAR_ESPRING },
	[QCAR_PARAM_C] = { "c", "NS/M", 1520.0, 1, QCAR_EDAMPING },
	[QCAR_PARAM_KT] = { "kt", "N/M", 192000.0, 0, QCAR_ETIRE },
};

static int nonempty(const char *s) { return s && *s; }

Test(param_table, every_parameter_reachable_by_id)
{
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		const qcar_param_info *info = qcar_param_describe((qcar_param)p);
		cr_assert_not_null(info, "parameter %d", p);
		cr_assert_eq((int)info->id, p);
		cr_assert(nonempty(info->name) && nonempty(info->ini_key) && nonempty(info->option) &&
		          nonempty(info->symbol) && nonempty(info->unit) && nonempty(info->metavar) &&
		          nonempty(info->meaning) && nonempty(info->bound_text), "parameter %d", p);
		cr_assert_str_eq(info->name, contract[p].option);
		cr_assert_str_eq(info->ini_key, contract[p].option);
		cr_assert_str_eq(info->option, contract[p].option);
		cr_assert_str_eq(info->metavar, contract[p].metavar);
		cr_assert_str_eq(qcar_param_name((qcar_param)p), info->name);
	}
	cr_assert_null(qcar_param_describe(QCAR_PARAM_COUNT));
	cr_assert_null(qcar_param_describe((qcar_param)-1));
	cr_assert_null(qcar_param_name(QCAR_PARAM_COUNT));
	cr_assert_null(qcar_param_name((qcar_param)-1));
}

Test(param_table, names_keys_options_and_statuses_are_unique)
{
	for (int a = 0; a < QCAR_PARAM_COUNT; a++) {
		const qcar_param_info *x = qcar_param_describe((qcar_param)a);
		for (int b = a + 1; b < QCAR_PARAM_COUNT; b++) {
			const qcar_param_info *y = qcar_param_describe((qcar_param)b);
			cr_assert_str_neq(x->name, y->name);
			cr_assert_str_neq(x->ini_key, y->ini_key);
			cr_assert_str_neq(x->option, y->option);
			cr_assert_str_neq(x->symbol, y->symbol);
			cr_assert_neq(x->invalid, y->invalid, "%s and %s", x->name, y->name);
		}
	}
}

Test(param_table, defaults_are_table1)
{
	const qcar_vehicle t = qcar_vehicle_table1();
	/* The paper's Table 1, field by field. */
	cr_assert_eq(t.wheel_mass_kg, 45.4);
	cr_assert_eq(t.body_mass_kg, 317.5);
	cr_assert_eq(t.spring_n_m, 22000.0);
	cr_assert_eq(t.damping_ns_m, 1520.0);
	cr_assert_eq(t.tire_n_m, 192000.0);
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		cr_assert_eq(qcar_param_describe((qcar_param)p)->table1, contract[p].table1);
		cr_assert_eq(qcar_vehicle_get(&t, (qcar_param)p), contract[p].table1);
	}
}

Test(param_table, get_and_set_reach_one_field_each)
{
	/* Which field each parameter is, from the header's field comments. */
	const qcar_vehicle v = { .wheel_mass_kg = 37.3, .body_mass_kg = 291.7,
	                         .spring_n_m = 18345.0, .damping_ns_m = 1234.5,
	                         .tire_n_m = 210987.0 };
	const double want[QCAR_PARAM_COUNT] = {
		[QCAR_PARAM_M1] = 37.3, [QCAR_PARAM_M2] = 291.7, [QCAR_PARAM_K] = 18345.0,
		[QCAR_PARAM_C] = 1234.5, [QCAR_PARAM_KT] = 210987.0,
	};
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		cr_assert_eq(qcar_vehicle_get(&v, (qcar_param)p), want[p], "%s",
		             qcar_param_name((qcar_param)p));
		qcar_vehicle w = v;
		cr_assert_eq(qcar_vehicle_set(&w, (qcar_param)p, -7.0), QCAR_OK);
		for (int q = 0; q < QCAR_PARAM_COUNT; q++)
			cr_assert_eq(qcar_vehicle_get(&w, (qcar_param)q), q == p ? -7.0 : want[q],
			             "setting %s", qcar_param_name((qcar_param)p));
	}
	qcar_vehicle w = v;
	cr_assert(isnan(qcar_vehicle_get(NULL, QCAR_PARAM_M1)));
	cr_assert(isnan(qcar_vehicle_get(&v, QCAR_PARAM_COUNT)));
	cr_assert_eq(qcar_vehicle_set(NULL, QCAR_PARAM_M1, 1.0), QCAR_EINVAL);
	cr_assert_eq(qcar_vehicle_set(&w, QCAR_PARAM_COUNT, 1.0), QCAR_EINVAL);
	cr_assert_eq(qcar_vehicle_set(&w, (qcar_param)-1, 1.0), QCAR_EINVAL);
	cr_assert(memcmp(&w, &v, sizeof v) == 0, "a refused set wrote");
}

Test(param_table, validation_per_parameter_gives_its_own_status)
{
	const double tiny = 4.9406564584124654e-324;   /* smallest subnormal */
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		const qcar_param id = (qcar_param)p;
		const qcar_param_info *info = qcar_param_describe(id);
		cr_assert_eq(info->invalid, contract[p].invalid, "%s", info->name);
		cr_assert_eq(info->bound, contract[p].nonnegative ? QCAR_BOUND_NONNEGATIVE
		                                                  : QCAR_BOUND_POSITIVE);
		cr_assert_str_eq(info->bound_text, contract[p].nonnegative ? ">= 0" : "> 0");
		/* The status's own text names the parameter and its bound. */
		const char *text = qcar_strerror(info->invalid);
		cr_assert_not_null(strstr(text, info->symbol), "'%s' for %s", text, info->name);
		cr_assert_not_null(strstr(text, info->bound_text), "'%s' for %s", text, info->name);

		const double bad[] = { -1.0, -tiny, NAN, INFINITY, -INFINITY };
		for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++) {
			qcar_vehicle v = qcar_vehicle_table1();
			qcar_vehicle_set(&v, id, bad[b]);
			cr_assert_eq(qcar_param_check(id, bad[b]), info->invalid, "%s = %g", info->name,
			             bad[b]);
			cr_assert_eq(qcar_vehicle_validate(&v), info->invalid, "%s = %g", info->name,
			             bad[b]);
		}
		const qcar_status zero_status = contract[p].nonnegative ? QCAR_OK : info->invalid;
		cr_assert_eq(qcar_param_check(id, 0.0), zero_status, "%s = 0", info->name);
		cr_assert_eq(qcar_param_check(id, -0.0), zero_status, "%s = -0", info->name);
		cr_assert_eq(qcar_param_check(id, tiny), QCAR_OK, "%s", info->name);
		cr_assert_eq(qcar_param_check(id, 1e308), QCAR_OK, "%s", info->name);
	}
	cr_assert_eq(qcar_param_check(QCAR_PARAM_COUNT, 1.0), QCAR_EINVAL);
	/* Two bad parameters: the first in table order is named. */
	qcar_vehicle v = qcar_vehicle_table1();
	v.tire_n_m = 0.0;
	v.body_mass_kg = NAN;
	cr_assert_eq(qcar_vehicle_validate(&v), QCAR_EBODY_MASS);
}

/* ---- the state-space model ---- */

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
