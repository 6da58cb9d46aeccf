/* test_fptrap.c - the normal cases run with floating-point traps enabled
 * (FE_INVALID, FE_DIVBYZERO, FE_OVERFLOW): an invalid operation, a division
 * by zero or an overflow anywhere in the library, LAPACK included, kills
 * the test with SIGFPE.  Normal cases: Table 1, C = 0, an overdamped
 * vehicle with real poles, extreme ratios (m1 = 5 kg under m2 = 2000 kg,
 * Kt = 1e9 N/m), and the text readers.  The program itself is run the same
 * way through the shim (QCAR_FPTRAP=1), covering formatting and the CLI. */
#define _GNU_SOURCE 1
#include <fenv.h>

#include <criterion/criterion.h>

#include "reliability.h"
#include "io/io_private.h"

static void traps_on(void)
{
	feclearexcept(FE_ALL_EXCEPT);
	cr_assert_neq(feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW), -1);
}

TestSuite(fptrap, .init = traps_on);

static qcar_vehicle vehicle(double m1, double m2, double k, double c, double kt)
{
	qcar_vehicle v = { .wheel_mass_kg = m1, .body_mass_kg = m2, .spring_n_m = k,
		           .damping_ns_m = c, .tire_n_m = kt };
	return v;
}

static const struct {
	const char *name;
	double m1, m2, k, c, kt;
} cases[] = {
	{ "table 1", 45.4, 317.5, 22000, 1520, 192000 },
	{ "undamped", 45.4, 317.5, 22000, 0, 192000 },
	{ "overdamped", 45.4, 317.5, 22000, 200000, 192000 },
	{ "critically damped body, roughly", 45.4, 317.5, 22000, 5300, 192000 },
	{ "light wheel under heavy body, stiff tire", 5, 2000, 22000, 1520, 1e9 },
	{ "heavy wheel, light body", 200, 50, 5000, 300, 50000 },
	{ "soft spring", 45.4, 317.5, 1, 1520, 192000 },
	{ "tiny damping", 45.4, 317.5, 22000, 1e-9, 192000 },
};

Test(fptrap, modes_of_the_normal_cases)
{
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	cr_assert_not_null(ws);
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		qcar_vehicle v = vehicle(cases[i].m1, cases[i].m2, cases[i].k, cases[i].c,
		                         cases[i].kt);
		qcar_model m;
		cr_assert_eq(qcar_model_init(&m, &v), QCAR_OK, "%s", cases[i].name);
		qcar_modes modes;
		cr_assert_eq(qcar_modes_compute(&m, &modes, ws), QCAR_OK, "%s", cases[i].name);
		qcar_undamped u;
		cr_assert_eq(qcar_modes_undamped(&m, &u), QCAR_OK, "%s", cases[i].name);
		double coef[5];
		cr_assert_eq(qcar_model_charpoly(&m, coef), QCAR_OK);
		for (int j = 0; j < QCAR_NSTATE; j++)
			cr_expect(isfinite(modes.pole[j].zeta) && isfinite(modes.pole[j].fn_hz),
			          "%s", cases[i].name);
	}
	qcar_modes_workspace_free(ws);
	cr_expect_eq(fetestexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW), 0);
}

Test(fptrap, undamped_poles_exactly_imaginary)
{
	qcar_vehicle v = qcar_vehicle_table1();
	v.damping_ns_m = 0.0;
	qcar_model m;
	cr_assert_eq(qcar_model_init(&m, &v), QCAR_OK);
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	qcar_modes modes;
	cr_assert_eq(qcar_modes_compute(&m, &modes, ws), QCAR_OK);
	qcar_modes_workspace_free(ws);
	for (int j = 0; j < QCAR_NSTATE; j++) {
		cr_expect_eq(modes.pole[j].re, 0.0);
		cr_expect_eq(modes.pole[j].zeta, 0.0);
		cr_expect(isinf(modes.pole[j].tau_s) && modes.pole[j].tau_s > 0);
	}
}

Test(fptrap, readers_of_the_normal_cases)
{
	static const char *const numbers[] = { "45.4", "-0", "1e-400", "1e308", "4.9e-324",
		                               "+.5", "2.2E4" };
	for (size_t i = 0; i < sizeof numbers / sizeof numbers[0]; i++) {
		double x;
		cr_expect_eq(qcar_number_parse(numbers[i], &x), QCAR_OK, "%s", numbers[i]);
	}
	/* 1e400 overflows in strtod: refused, and strtod's own overflow
	 * signal must not trap either (it sets errno only). */
	static const char ini[] = "\xEF\xBB\xBF[vehicle]\r\nm1 = 5\r\nm2 = 2000\r\nkt = 1e9\r\n";
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_error err;
	cr_expect_eq(io_vehicle_parse(ini, sizeof ini - 1, &v, &err), QCAR_OK, "%s",
	             err.message);
	cr_expect_eq(v.tire_n_m, 1e9);
}

/* The program, traps enabled by the shim before main. */
Test(fptrap, program_on_the_normal_cases)
{
#if defined(__SANITIZE_ADDRESS__)
	cr_skip_test("the shim cannot be preloaded in front of the sanitizer runtime");
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
	cr_skip_test("the shim cannot be preloaded in front of the sanitizer runtime");
#endif
#endif
	static const char *const rows[][14] = {
		{ "qcar", "modes", NULL },
		{ "qcar", "modes", "--format", "csv", NULL },
		{ "qcar", "modes", "--c", "0", NULL },
		{ "qcar", "modes", "--format", "csv", "--c", "0", NULL },
		{ "qcar", "modes", "--c", "200000", NULL },
		{ "qcar", "modes", "--m1", "5", "--m2", "2000", "--kt", "1e9", NULL },
		{ "qcar", "modes", "--m1", "1e400", NULL },     /* refused, exit 2 */
		{ "qcar", "modes", "--help", NULL },
		{ "qcar", "bode", NULL },
		{ "qcar", "bode", "--format", "csv", "--outputs", "body,wheel,body_acc,travel,tire",
		  NULL },
		{ "qcar", "bode", "--peaks", NULL },
		{ "qcar", "bode", "--c", "0", "--peaks", NULL },
		{ "qcar", "bode", "--m1", "5", "--m2", "2000", "--kt", "1e9", "--peaks", NULL },
		{ "qcar", "pulse", NULL },
		{ "qcar", "pulse", "--format", "csv", "--input", "step", NULL },
		{ "qcar", "pulse", "--input", "bump", "--c", "0", NULL },
		{ "qcar", "pulse", "--input", "sine", "--c", "200000", NULL },
		{ "qcar", "fft", NULL },
		{ "qcar", "fft", "--window", "hann", "--pad", "2", NULL },
		{ "qcar", "paper", NULL },
		{ "qcar", "paper", "--format", "csv", "--c", "0", NULL },
	};
	static const char *const env[] = { "QCAR_FPTRAP=1", NULL };
	for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
		rl_opts o = { .env = env, .preload_shim = 1 };
		run_result r = rl_run(rows[i], &o);
		cr_expect(r.status == 0 || r.status == 2, "row %zu: status %d (136 = SIGFPE): %s", i,
		          r.status, r.err);
		tu_free(&r);
	}
}
