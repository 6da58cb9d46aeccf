/* test_sweep_hard.c - the designs a sweep finds hard: one whose ride
 * metrics cannot be computed is flagged in its row and counted, and the
 * sweep goes on (library and program); the design that ended the sweep
 * of issue 23 at index 2847 is evaluated to its 60-digit reference
 * (tests/reference/road_reference.py). */
#include <criterion/criterion.h>

#include "testutil.h"

#include <float.h>
#include <math.h>
#include <qcar.h>

#include "reference/road_reference.h"

#define SWEEP(...) tu_run((const char *const[]){ "qcar", "sweep", __VA_ARGS__, NULL })

/* The sweep of the ranges text[p] (NULL: Table 1's value), random_n
 * designs (0: their product) of seed 1. */
static qcar_sweep sweep_of(const char *const text[QCAR_PARAM_COUNT], uint64_t random_n)
{
	qcar_space space;
	memset(&space, 0, sizeof space);
	const qcar_vehicle t1 = qcar_vehicle_table1();
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		if (text[p]) {
			cr_assert_eq(qcar_range_parse(text[p], (qcar_param)p, random_n > 0,
			                              &space.range[p], NULL), QCAR_OK, "%s", text[p]);
		} else {
			space.range[p].kind = QCAR_RANGE_FIXED;
			space.range[p].lo = space.range[p].hi = qcar_vehicle_get(&t1, (qcar_param)p);
			space.range[p].n = 1;
		}
	}
	space.random_n = random_n;
	space.seed = 1;
	return qcar_sweep_default(&space);
}

static const struct road_ref *reference(const char *name)
{
	for (int i = 0; i < ROAD_REF_COUNT; i++)
		if (strcmp(road_ref[i].name, name) == 0)
			return &road_ref[i];
	cr_assert_fail("no reference %s", name);
	return NULL;
}

/* The sweep's RMS columns against the reference's metrics. */
static void rms_columns_near(const qcar_design *d, const struct road_ref *ref, double rtol,
                             double rtol_wk)
{
	static const struct {
		qcar_sweep_value column;
		qcar_road_metric metric;
	} col[] = {
		{ QCAR_SWEEP_BODY_ACC, QCAR_ROAD_BODY_ACC },
		{ QCAR_SWEEP_BODY_ACC_WK, QCAR_ROAD_BODY_ACC_WK },
		{ QCAR_SWEEP_TRAVEL, QCAR_ROAD_TRAVEL },
		{ QCAR_SWEEP_TIRE_LOAD, QCAR_ROAD_TIRE_LOAD },
		{ QCAR_SWEEP_TIRE_LOAD_RATIO, QCAR_ROAD_TIRE_LOAD_RATIO },
	};
	for (size_t i = 0; i < sizeof col / sizeof col[0]; i++) {
		const double got = d->value[col[i].column], want = ref->rms[col[i].metric];
		const double tol = col[i].metric == QCAR_ROAD_BODY_ACC_WK ? rtol_wk : rtol;
		cr_expect(fabs(got - want) <= tol * want, "%s %s: %.17g against %.17g",
		          ref->name, qcar_sweep_value_name(col[i].column), got, want);
	}
}

/* C = 1e-310, below the normal range: the travel's variance Gv (m1 + m2)
 * / (4 C) overflows.  Not an invalid vehicle (C > 0), so not an error of
 * the sweep's input either: the row says so. */
Test(sweep_hard, a_design_past_double_precision_is_flagged_and_the_block_goes_on)
{
	const char *const text[QCAR_PARAM_COUNT] = { NULL, NULL, NULL, "1e-310,1520", NULL };
	qcar_sweep sw = sweep_of(text, 0);
	qcar_sweep_workspace *ws = qcar_sweep_workspace_alloc();
	cr_assert(ws);
	qcar_design rows[2];
	qcar_sweep_check check = qcar_sweep_check_init();
	cr_assert_eq(qcar_sweep_eval(&sw, 0, 2, rows, ws, &check, NULL), QCAR_OK);
	cr_expect_eq(rows[0].status, QCAR_ENONFINITE);
	cr_expect_eq(rows[0].feasible, 0);
	for (int c = QCAR_SWEEP_BODY_ACC; c <= QCAR_SWEEP_TIRE_LOAD_RATIO; c++)
		cr_expect(isnan(rows[0].value[c]), "%s: %g",
		          qcar_sweep_value_name((qcar_sweep_value)c), rows[0].value[c]);
	/* its modes were found: only the failed stage's columns are empty */
	cr_expect(rows[0].value[QCAR_SWEEP_BODY_FN] > 1.0 && rows[0].value[QCAR_SWEEP_BODY_FN] < 1.5);
	cr_expect_eq(rows[1].status, QCAR_OK);
	cr_expect_eq(rows[1].feasible, 1);
	rms_columns_near(&rows[1], reference("table1"), 8 * DBL_EPSILON, 8 * DBL_EPSILON);
	cr_expect_eq(check.unsolved, 1);
	cr_expect_eq(check.first_unsolved_index, 0);

	/* without a check record, the row is flagged all the same */
	qcar_design again[2];
	cr_assert_eq(qcar_sweep_eval(&sw, 0, 2, again, ws, NULL, NULL), QCAR_OK);
	cr_expect_eq(again[0].status, QCAR_ENONFINITE);
	cr_expect_eq(again[0].feasible, 0);

	/* the counts add over blocks, the first index is the least */
	qcar_sweep_check a = qcar_sweep_check_init(), b = qcar_sweep_check_init();
	a.unsolved = 2, a.first_unsolved_index = 40;
	b.unsolved = 3, b.first_unsolved_index = 7;
	qcar_sweep_check_merge(&a, &b);
	cr_expect(a.unsolved == 5 && a.first_unsolved_index == 7);
	qcar_sweep_workspace_free(ws);
}

/* Design 2847 of --random 300000 over the ranges of the issue: a 1.8 kg
 * body locked by C = 1.5e6 N s/m to a 795 kg wheel.  The sweep stopped
 * there ("ride metrics: result is not finite"); its metrics are finite. */
Test(sweep_hard, design_2847_of_the_issue_sweep_is_evaluated_to_its_reference)
{
	const char *const text[QCAR_PARAM_COUNT] = { "0.2:20000:log", "1:200000:log",
		                                         "50:2e7:log", "0:2e6", "500:1e8:log" };
	qcar_sweep sw = sweep_of(text, 300000);
	qcar_sweep_workspace *ws = qcar_sweep_workspace_alloc();
	cr_assert(ws);
	qcar_design row;
	qcar_sweep_check check = qcar_sweep_check_init();
	qcar_error err;
	cr_assert_eq(qcar_sweep_eval(&sw, 2847, 2848, &row, ws, &check, &err), QCAR_OK, "%s",
	             err.message);
	const struct road_ref *ref = reference("sweep_2847");
	cr_assert(row.vehicle.wheel_mass_kg == ref->m1 && row.vehicle.body_mass_kg == ref->m2 &&
	          row.vehicle.spring_n_m == ref->k && row.vehicle.damping_ns_m == ref->c &&
	          row.vehicle.tire_n_m == ref->kt, "design 2847 is the reference's vehicle");
	cr_expect_eq(row.status, QCAR_OK);
	cr_expect_eq(check.unsolved, 0);
	/* measured: 1.5 eps and 0.3 eps (body_acc_wk; 22 eps by the route in
	 * Wk's real Schur form) */
	rms_columns_near(&row, ref, 8 * DBL_EPSILON, 8 * DBL_EPSILON);
	qcar_sweep_workspace_free(ws);
}

Test(sweep_hard, the_program_writes_the_flagged_row_and_counts_it)
{
	run_result r = SWEEP("--c", "1e-310,1520", "--format", "csv", "--quiet");
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect(strstr(r.out, "\n0,45.4,317.5,22000,1e-310,192000,"), "%s", r.out);
	const char *row0 = strstr(r.out, "\n0,");
	const char *end = row0 ? strchr(row0 + 1, '\n') : NULL;
	cr_assert(end);
	cr_expect(end - row0 > 7 && strncmp(end - 7, ",,,,,,0", 7) == 0,
	          "empty metrics, feasible 0: %.*s", (int)(end - row0), row0);
	cr_expect(strstr(r.out, ",824.382579228572"), "the other design's tire load: %s", r.out);
	cr_expect(strstr(r.err, "qcar: 1 designs could not be evaluated (first: design 0)"), "%s",
	          r.err);
	tu_free(&r);

	run_result t = SWEEP("--c", "1e-310,1520");
	cr_assert_eq(t.status, 0, "%s", t.err);
	cr_expect(strstr(t.out, "Unsolved           1 (first: design 0"), "%s", t.out);
	cr_expect(strstr(t.out, "Feasible           1\n"), "%s", t.out);
	tu_free(&t);

	/* and the sweep of the issue runs to its end */
	run_result big = SWEEP("--random", "300000", "--m1", "0.2:20000:log", "--m2",
	                       "1:200000:log", "--k", "50:2e7:log", "--c", "0:2e6", "--kt",
	                       "500:1e8:log", "--format", "csv", "--quiet");
	cr_assert_eq(big.status, 0, "%s", big.err);
	cr_expect_eq(tu_lines(big.out), 300001);
	cr_expect(strstr(big.out, "\n2847,794.8654796849601,"), "design 2847's row");
	tu_free(&big);
}
