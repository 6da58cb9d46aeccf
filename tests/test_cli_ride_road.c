/* test_cli_ride_road.c - `qcar road --model` run as a program: the rows
 * in the contract's order, the routes agreeing within their bounds, the
 * quarter car inside quarter-seat, infinite rows and their reasons, the
 * PSD columns, the plot.  Bad input: tests/cases/errors-models.txt. */
#include <criterion/criterion.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define RUN(...) tu_run((const char *const[]){ "qcar", "road", __VA_ARGS__, NULL })

enum { MAXROW = 64, NCOL = 7 };

typedef struct table {
	int n;
	char name[MAXROW][48];
	double v[MAXROW][NCOL - 2];   /* lyapunov .. simulation_sd; NAN for an empty cell */
} table;

/* The CSV of qcar road into t; the header checked. */
static void parse(const char *csv, table *t)
{
	const char *header = "metric,unit,lyapunov,quadrature,simulation,quadrature_err,"
	                     "simulation_sd\n";
	cr_assert(strncmp(csv, header, strlen(header)) == 0, "header: %.80s", csv);
	t->n = 0;
	for (const char *p = csv + strlen(header); *p && t->n < MAXROW; t->n++) {
		const char *end = strchr(p, '\n');
		cr_assert(end);
		const char *c = strchr(p, ',');
		snprintf(t->name[t->n], sizeof t->name[0], "%.*s", (int)(c - p), p);
		c = strchr(c + 1, ',');   /* past the unit */
		for (int k = 0; k < NCOL - 2; k++) {
			const char *cell = c + 1;
			const char *next = k < NCOL - 3 ? strchr(cell, ',') : end;
			cr_assert(next && next <= end, "row %d", t->n);
			if (next == cell)
				t->v[t->n][k] = NAN;
			else if (strncmp(cell, "inf", 3) == 0)
				t->v[t->n][k] = INFINITY;
			else
				t->v[t->n][k] = strtod(cell, NULL);
			c = next;
		}
		p = end + 1;
	}
}

static int row(const table *t, const char *name)
{
	for (int i = 0; i < t->n; i++)
		if (strcmp(t->name[i], name) == 0)
			return i;
	cr_assert_fail("no row %s", name);
	return -1;
}

/* The half car: the rows of the contract in order; Lyapunov (exact, with
 * the delay) and quadrature within the quadrature's own bound; the
 * simulation within four of its expected errors of the exact value. */
Test(cli_ride_road, half_car_rows_and_routes, .timeout = 60)
{
	run_result r = RUN("--model", "half", "--format", "csv", "--duration", "200");
	cr_assert_eq(r.status, 0, "%s", r.err);
	table t;
	parse(r.out, &t);
	static const char *const order[] = {
		"heave_acc", "heave_acc_wk", "pitch_acc", "pitch_acc_we", "seat_acc", "seat_acc_wk",
		"travel_front", "travel_rear", "tire_load_front", "tire_load_rear",
		"tire_load_ratio_front", "tire_load_ratio_rear", "seat"
	};
	cr_assert_eq(t.n, 13);
	for (int i = 0; i < 13; i++) {
		cr_expect_str_eq(t.name[i], order[i]);
		const double lyap = t.v[i][0], quad = t.v[i][1], sim = t.v[i][2];
		const double err = t.v[i][3], sd = t.v[i][4];
		cr_expect(isfinite(lyap) && lyap > 0.0, "%s: lyapunov %g", order[i], lyap);
		cr_expect(fabs(quad - lyap) <= err + 1e-14 * lyap, "%s: %.17g, %.17g +- %g", order[i],
		          quad, lyap, err);
		cr_expect(fabs(sim - lyap) <= 4.0 * sd, "%s: simulated %g, exact %g, sd %g", order[i],
		          sim, lyap, sd);
	}
	tu_free(&r);
}

/* quarter-seat with a seat of a gram is the quarter car: each of the
 * quarter car's rows within 1e-5 (the seat's mass is 3e-6 of the body's,
 * and it rides on the body with a mode at 1 kHz). */
Test(cli_ride_road, a_vanishing_seat_is_the_quarter_car, .timeout = 60)
{
	run_result q = RUN("--no-simulation", "--format", "csv");
	run_result s = RUN("--model", "quarter-seat", "--set", "ms=1e-3", "--no-simulation",
	                   "--format", "csv");
	cr_assert_eq(q.status, 0, "%s", q.err);
	cr_assert_eq(s.status, 0, "%s", s.err);
	table tq, ts;
	parse(q.out, &tq);
	parse(s.out, &ts);
	for (int i = 0; i < tq.n; i++) {
		const int j = row(&ts, tq.name[i]);
		const double a = tq.v[i][0], b = ts.v[j][0];
		cr_expect(fabs(a - b) <= 1e-5 * a, "%s: quarter %.12g, quarter-seat %.12g", tq.name[i],
		          a, b);
	}
	tu_free(&q);
	tu_free(&s);
}

/* The full car on independent tracks: its warp follows the road's random
 * walk, so travel and tyre loads read inf on both exact routes, have no
 * simulated value, and the table says why; the weighted accelerations
 * stay finite.  A band makes every row finite. */
Test(cli_ride_road, full_car_warp_on_independent_tracks, .timeout = 60)
{
	run_result r = RUN("--model", "full", "--coherence", "independent", "--no-simulation",
	                   "--format", "csv");
	cr_assert_eq(r.status, 0, "%s", r.err);
	table t;
	parse(r.out, &t);
	const int load = row(&t, "tire_load_fl"), wk = row(&t, "seat_acc_wk");
	cr_expect(isinf(t.v[load][0]) && isinf(t.v[load][1]) && isnan(t.v[load][2]));
	cr_expect(isfinite(t.v[wk][0]) && isfinite(t.v[wk][1]));
	tu_free(&r);
	r = RUN("--model", "full", "--coherence", "independent", "--no-simulation");
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect(strstr(r.out, "tire_load_fl: it follows the road's height, or two tracks' "
	                        "difference, at low frequency"), "%s", r.out);
	tu_free(&r);
	r = RUN("--model", "full", "--coherence", "independent", "--band", "0.011,2.83",
	        "--no-simulation", "--format", "csv");
	cr_assert_eq(r.status, 0, "%s", r.err);
	parse(r.out, &t);
	for (int i = 0; i < t.n; i++)
		cr_expect(isfinite(t.v[i][1]) && t.v[i][1] > 0.0, "%s with a band: %g", t.name[i],
		          t.v[i][1]);
	tu_free(&r);
}

/* The isotropic surface lies between the two extremes for the roll
 * acceleration, which only the difference of the tracks drives. */
Test(cli_ride_road, isotropic_between_identical_and_independent, .timeout = 60)
{
	double roll[3];
	const char *coh[] = { "identical", "isotropic", "independent" };
	for (int k = 0; k < 3; k++) {
		run_result r = RUN("--model", "full", "--coherence", coh[k], "--no-simulation",
		                   "--format", "csv");
		cr_assert_eq(r.status, 0, "%s", r.err);
		table t;
		parse(r.out, &t);
		roll[k] = t.v[row(&t, "roll_acc_we")][1];
		tu_free(&r);
	}
	cr_expect(roll[0] < 1e-9 * roll[2], "identical tracks do not roll the car: %g", roll[0]);
	cr_expect(roll[0] < roll[1] && roll[1] < roll[2], "%g %g %g", roll[0], roll[1], roll[2]);
}

/* --psd: f_hz,q_psd then X_psd,X_psd_sim for the rows named. */
Test(cli_ride_road, psd_columns_of_the_rows_named, .timeout = 60)
{
	run_result r = RUN("--model", "half", "--psd", "--outputs", "heave_acc,seat_acc_wk",
	                   "--duration", "100", "--format", "csv");
	cr_assert_eq(r.status, 0, "%s", r.err);
	const char *h = "f_hz,q_psd,heave_acc_psd,heave_acc_psd_sim,seat_acc_wk_psd,"
	                "seat_acc_wk_psd_sim\n";
	cr_expect(strncmp(r.out, h, strlen(h)) == 0, "%.120s", r.out);
	cr_expect_gt(tu_lines(r.out), 1000);
	tu_free(&r);
}

/* The plot of the full car: an SVG naming the coherence panel and the
 * body's heave and pitch. */
Test(cli_ride_road, full_car_plot, .timeout = 60)
{
	char dir[] = "/tmp/qcar-test-rroad-XXXXXX";
	cr_assert(mkdtemp(dir));
	char img[128];
	snprintf(img, sizeof img, "%s/road.svg", dir);
	run_result r = RUN("--model", "full", "--duration", "100", "--plot", img);
	if (!tu_gnuplot_missing(&r)) {
		cr_assert_eq(r.status, 0, "%s", r.err);
		size_t n;
		char *data = tu_slurp(img, &n);
		cr_assert(data && n > 1000);
		cr_expect(strstr(data, "coherence"), "the coherence panel");
		cr_expect(strstr(data, "body heave"), "the body's heave");
		cr_expect(strstr(data, "body.pitch"), "the body's pitch");
		free(data);
		unlink(img);
	}
	tu_free(&r);
	rmdir(dir);
}
