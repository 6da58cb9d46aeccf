/* test_pulse_study.c - the time-response study of qcar pulse as a library
 * call: the run it resolves (shapes and profiles), its columns, summary
 * and cross-checks against second routes, and every refusal with the
 * field it names. */
#include <criterion/criterion.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "qcar.h"

#define EPS DBL_EPSILON

static char path[64];

/* A profile file of n rows t = k dt, q = level (a header first). */
static const char *write_profile(size_t n, double dt, double level)
{
	snprintf(path, sizeof path, "/tmp/qcar-pulse-study-XXXXXX");
	int fd = mkstemp(path);
	cr_assert_geq(fd, 0);
	FILE *f = fdopen(fd, "w");
	cr_assert_not_null(f);
	fputs("t,q\n", f);
	for (size_t k = 0; k < n; k++)
		fprintf(f, "%.17g,%.17g\n", (double)k * dt, level);
	fclose(f);
	return path;
}

static qcar_pulse_result study(const qcar_pulse_options *o)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_pulse_result r;
	qcar_error err;
	cr_assert_eq(qcar_pulse_study(&v, o, &r, &err), QCAR_OK, "%s: %s",
	             err.field ? err.field : "-", err.message);
	return r;
}

Test(pulse_study, defaults_are_the_paper_run)
{
	qcar_pulse_options o = qcar_pulse_options_default();
	qcar_input paper = qcar_input_paper();
	cr_expect(memcmp(&o.input, &paper, sizeof paper) == 0);
	cr_expect_eq(o.duration_s, 5.0);
	cr_expect_eq(o.dt_s, 0.001);
	cr_expect_null(o.profile_path);
	cr_expect_eq(o.n_extra, 0);
	cr_expect(o.summary && o.checks);
}

Test(pulse_study, paper_run_with_summary_and_both_checks)
{
	qcar_pulse_options o = qcar_pulse_options_default();
	qcar_pulse_result r = study(&o);
	cr_expect_eq(r.plan.steps, 5000);
	cr_expect_eq(r.dt_s, 0.001);
	cr_expect_eq(r.duration_s, 5.0);
	cr_expect_eq(r.n_columns, QCAR_PULSE_BASE_COLUMNS);
	cr_expect_eq(r.column[0], QCAR_SIG_WHEEL);
	cr_expect_eq(r.column[5], QCAR_SIG_BODY_ACC);
	cr_assert(r.has_summary && r.has_checks);
	/* The streamed summary equals the one from arrays of the same plan. */
	size_t n = qcar_sim_plan_samples(&r.plan);
	double *q = malloc(n * sizeof *q), *y = malloc(n * QCAR_SIG_COUNT * sizeof *y);
	cr_assert(q && y);
	cr_assert_eq(qcar_sim_plan_run(&r.plan, q, y), QCAR_OK);
	qcar_sim_summary arrays;
	cr_assert_eq(qcar_sim_summarize_arrays(&r.plan, q, y, &arrays), QCAR_OK);
	cr_expect(memcmp(&arrays, &r.summary, sizeof arrays) == 0);
	free(q);
	free(y);
	/* Modal solution to rounding of a stable recursion (steps x eps);
	 * the integrator to 1000 times its relative tolerance. */
	cr_expect_eq(r.modal_status, QCAR_OK);
	cr_expect_leq(r.modal.max_rel_diff, 5000 * EPS);
	cr_expect_leq(r.dopri.max_rel_diff, 1000 * QCAR_SIM_DOPRI_RTOL);
	cr_expect_gt(r.dopri.steps, 0);
	qcar_pulse_result_free(&r);
	cr_expect_eq(r.plan.steps, 0);
	qcar_pulse_result_free(&r);   /* twice: a no-op */
	qcar_pulse_result_free(NULL);
}

Test(pulse_study, summary_and_checks_only_when_asked)
{
	qcar_pulse_options o = qcar_pulse_options_default();
	o.summary = 0;
	o.checks = 0;
	qcar_pulse_result r = study(&o);
	cr_expect(!r.has_summary && !r.has_checks);
	qcar_pulse_result_free(&r);
	/* A sine has no modal solution here; the integrator still runs. */
	o = qcar_pulse_options_default();
	o.input.kind = QCAR_INPUT_SINE;
	o.input.frequency_hz = 2.0;
	o.duration_s = 2.0;
	r = study(&o);
	cr_expect(r.has_checks);
	cr_expect_eq(r.modal_status, QCAR_EINVAL);
	cr_expect_leq(r.dopri.max_rel_diff, 1000 * QCAR_SIM_DOPRI_RTOL);
	qcar_pulse_result_free(&r);
}

Test(pulse_study, extra_columns)
{
	qcar_pulse_options o = qcar_pulse_options_default();
	cr_expect_eq(qcar_pulse_add_column(&o, QCAR_SIG_TIRE), QCAR_OK);
	cr_expect_eq(qcar_pulse_add_column(&o, QCAR_SIG_TIRE), QCAR_EINVAL);    /* again */
	cr_expect_eq(qcar_pulse_add_column(&o, QCAR_SIG_BODY), QCAR_EINVAL);    /* a base one */
	cr_expect_eq(qcar_pulse_add_column(&o, QCAR_SIG_COUNT), QCAR_EINVAL);
	cr_expect_eq(qcar_pulse_add_column(NULL, QCAR_SIG_TIRE), QCAR_EINVAL);
	cr_expect_eq(qcar_pulse_add_column(&o, QCAR_SIG_TRAVEL), QCAR_OK);
	cr_expect_eq(o.n_extra, 2);
	o.checks = 0;
	qcar_pulse_result r = study(&o);
	cr_expect_eq(r.n_columns, QCAR_PULSE_BASE_COLUMNS + 2);
	cr_expect_eq(r.column[6], QCAR_SIG_TIRE);
	cr_expect_eq(r.column[7], QCAR_SIG_TRAVEL);
	qcar_pulse_result_free(&r);
	/* Filled by hand, the study checks them the same way. */
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_error err;
	o.extra[1] = QCAR_SIG_TIRE;
	cr_expect_eq(qcar_pulse_study(&v, &o, &r, &err), QCAR_EINVAL);
	cr_expect_str_eq(err.field, "extra");
	cr_expect_str_eq(err.message, "signal 'tire' is already a column");
	qcar_pulse_result_free(&r);
}

Test(pulse_study, a_level_profile_is_the_step_to_that_level)
{
	/* Read as linear between samples, q = 0.3 m from t = 0 is the step of
	 * 0.3 m at t = 0: first-order and zero-order hold, equal to rounding. */
	write_profile(3001, 0.001, 0.3);
	qcar_pulse_options o = qcar_pulse_options_default();
	o.profile_path = path;
	o.duration_s = 0.0;   /* the whole file */
	o.dt_s = 1.0;         /* not used: the file's spacing */
	qcar_pulse_result a = study(&o);
	unlink(path);
	cr_expect_eq(a.input.kind, QCAR_INPUT_SAMPLES);
	cr_expect_eq(a.input.amplitude_m, 0.3);
	cr_expect_eq(a.input.n_samples, 3001);
	cr_expect_eq(a.dt_s, 0.001);
	cr_expect(fabs(a.duration_s - 3.0) <= 4 * EPS);
	cr_expect_eq(a.profile.n, 3001);
	cr_expect(a.plan.input.samples == a.profile.q);
	cr_expect_eq(a.modal_status, QCAR_EINVAL);   /* no modal solution for samples */

	qcar_pulse_options s = qcar_pulse_options_default();
	s.input.kind = QCAR_INPUT_STEP;
	s.input.start_s = 0.0;
	s.input.amplitude_m = 0.3;
	s.duration_s = 3.0;
	qcar_pulse_result b = study(&s);
	cr_assert_eq(a.plan.steps, b.plan.steps);
	for (int c = 0; c < QCAR_SIG_COUNT; c++) {
		const qcar_signal_summary *ga = &a.summary.signal[c], *gb = &b.summary.signal[c];
		double tol = 3000 * EPS * fabs(gb->peak);
		cr_expect(fabs(ga->peak - gb->peak) <= tol, "%s", qcar_signal_name((qcar_signal)c));
		cr_expect(fabs(ga->rms - gb->rms) <= tol, "%s", qcar_signal_name((qcar_signal)c));
	}
	qcar_pulse_result_free(&a);
	qcar_pulse_result_free(&b);
}

Test(pulse_study, duration_against_the_profile_span)
{
	write_profile(11, 0.1, 0.0);   /* span 1 s */
	qcar_pulse_options o = qcar_pulse_options_default();
	o.profile_path = path;
	o.checks = 0;
	o.duration_s = 0.5;            /* shorter: taken */
	qcar_pulse_result r = study(&o);
	cr_expect_eq(r.plan.steps, 5);
	qcar_pulse_result_free(&r);
	o.duration_s = 1.0 + 0.5e-9;   /* within QCAR_PULSE_SPAN_TOL: the span */
	r = study(&o);
	cr_expect_eq(r.plan.steps, 10);
	qcar_pulse_result_free(&r);
	o.duration_s = 1.0 + 2e-9;     /* beyond */
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_error err;
	cr_expect_eq(qcar_pulse_study(&v, &o, &r, &err), QCAR_EINVAL);
	cr_expect_str_eq(err.field, "duration");
	cr_expect_str_eq(err.message, "longer than the profile (1 s)");
	cr_expect_eq(r.profile.span_s, 1.0);   /* kept for the message */
	qcar_pulse_result_free(&r);
	unlink(path);
	/* The reader's own errors keep their line. */
	snprintf(path, sizeof path, "/tmp/qcar-pulse-study-XXXXXX");
	FILE *f = fdopen(mkstemp(path), "w");
	fputs("t,q\n0,0\n0.1,x\n", f);
	fclose(f);
	cr_expect_eq(qcar_pulse_study(&v, &o, &r, &err), QCAR_EPARSE);
	cr_expect_str_eq(err.field, "profile");
	cr_expect_eq(err.line, 3);
	cr_expect_str_eq(err.message, "expected two numbers t,q, got '0.1,x'");
	qcar_pulse_result_free(&r);
	unlink(path);
	cr_expect_eq(qcar_pulse_study(&v, &o, &r, &err), QCAR_EFILE);
	cr_expect_str_eq(err.field, "profile");
	qcar_pulse_result_free(&r);
}

/* o is refused with st and err naming field. */
static void expect_refused(const qcar_pulse_options *o, qcar_status st, const char *field)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_pulse_result r;
	qcar_error err;
	cr_expect_eq(qcar_pulse_study(&v, o, &r, &err), st, "%s", field);
	cr_expect(err.field && strcmp(err.field, field) == 0, "want %s, got %s", field,
	          err.field ? err.field : "NULL");
	cr_expect_gt(strlen(err.message), 0, "%s: no message", field);
	/* The values judged are kept for the message. */
	cr_expect_eq(r.dt_s, o->dt_s);
	cr_expect_eq(r.duration_s, o->duration_s);
	qcar_pulse_result_free(&r);
}

Test(pulse_study, every_refusal_names_its_field)
{
	qcar_pulse_options d = qcar_pulse_options_default(), o;
	o = d; o.dt_s = 6.0;                    expect_refused(&o, QCAR_EINVAL, "dt");
	o = d; o.dt_s = 1e-12;                  expect_refused(&o, QCAR_ERANGE, "duration");
	o = d; o.input.start_s = 5.0;           expect_refused(&o, QCAR_EINVAL, "start");
	o = d; o.input.width_s = 4.5;           expect_refused(&o, QCAR_ERANGE, "width");
	o = d; o.input.amplitude_m = NAN;       expect_refused(&o, QCAR_EINVAL, "amplitude");
	o = d; o.input.kind = QCAR_INPUT_SINE; o.input.frequency_hz = 500.0;
	expect_refused(&o, QCAR_ERANGE, "frequency");
	o = d; o.input.kind = QCAR_INPUT_SAMPLES;   /* no samples given */
	expect_refused(&o, QCAR_EINVAL, "samples");
	o = d; o.n_extra = QCAR_SIG_COUNT;      expect_refused(&o, QCAR_EINVAL, "extra");

	qcar_vehicle bad = qcar_vehicle_table1();
	bad.body_mass_kg = -1.0;
	qcar_pulse_result r;
	qcar_error err;
	cr_expect_eq(qcar_pulse_study(&bad, &d, &r, &err), QCAR_EBODY_MASS);
	cr_expect_str_eq(err.field, "vehicle");
	qcar_pulse_result_free(&r);
	cr_expect_eq(qcar_pulse_study(NULL, &d, &r, &err), QCAR_EINVAL);
	cr_expect_null(err.field);
	cr_expect_eq(qcar_pulse_study(&bad, NULL, &r, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_pulse_study(&bad, &d, NULL, NULL), QCAR_EINVAL);
}
