/* test_cli_pulse.c - `qcar pulse` run as a program: CSV shape and values by
 * properties, the table, the input file round trip and the plot.  Bad
 * input is the table tests/cases/errors-pulse.txt (test_cli_errors.c). */
#include <criterion/criterion.h>

#include <sys/stat.h>

#include "testutil.h"

#define RUN(...) tu_run((const char *const[]){ "qcar", "pulse", __VA_ARGS__, NULL })

/* The numbers of one CSV line, up to max; returns how many. */
static int parse_row(const char *line, double *v, int max)
{
	int n = 0;
	const char *p = line;
	while (n < max && *p && *p != '\n') {
		char *end;
		v[n++] = strtod(p, &end);
		p = end;
		if (*p == ',')
			p++;
	}
	return n;
}

Test(cli_pulse, default_csv_has_the_contract_columns_and_rows)
{
	run_result r = RUN("--format", "csv");
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect_eq(r.err_len, 0);
	const char *hdr = "t,q,wheel,body,wheel_vel,body_vel,wheel_acc,body_acc\n";
	cr_assert(strncmp(r.out, hdr, strlen(hdr)) == 0);
	cr_expect_eq(tu_lines(r.out), 5002);   /* header + t = 0 .. 5 s at 1 ms */
	/* Rows: t = k dt, q the paper's pulse, all finite. */
	const char *p = strchr(r.out, '\n') + 1;
	int k = 0;
	double peak_body = 0.0;
	while (*p) {
		double v[9];
		cr_assert_eq(parse_row(p, v, 9), 8, "row %d", k);
		cr_assert(fabs(v[0] - k * 0.001) <= 1e-12, "t at row %d", k);
		cr_assert_eq(v[1], k >= 1000 && k < 2000 ? 0.8 : 0.0, "q at row %d", k);
		for (int i = 0; i < 8; i++)
			cr_assert(isfinite(v[i]));
		if (k < 1000)
			cr_assert_eq(v[3], 0.0);   /* at rest before the pulse */
		peak_body = fmax(peak_body, v[3]);
		p = strchr(p, '\n') + 1;
		k++;
	}
	cr_expect_eq(k, 5001);
	cr_expect_gt(peak_body, 0.8);   /* the body overshoots the road */
	tu_free(&r);
}

Test(cli_pulse, extra_columns_are_travel_and_tire)
{
	run_result r = RUN("--format", "csv", "--extra", "travel,tire", "--duration", "2.5");
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_assert(strncmp(r.out, "t,q,wheel,body,wheel_vel,body_vel,wheel_acc,body_acc,travel,tire\n",
	                  65) == 0);
	const char *p = strchr(r.out, '\n') + 1;
	int rows = 0;
	while (*p) {
		double v[11];
		cr_assert_eq(parse_row(p, v, 11), 10);
		/* travel = body - wheel, tire = wheel - q: %.17g round-trips. */
		cr_assert(fabs(v[8] - (v[3] - v[2])) <= 4 * DBL_EPSILON);
		cr_assert(fabs(v[9] - (v[2] - v[1])) <= 4 * DBL_EPSILON);
		p = strchr(p, '\n') + 1;
		rows++;
	}
	cr_expect_eq(rows, 2501);
	tu_free(&r);
}

Test(cli_pulse, table_reports_summary_and_both_cross_checks)
{
	run_result r = RUN("--dt", "0.002");
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect(strstr(r.out, "pulse of 0.8 m from 1 s to 2 s"));
	cr_expect(strstr(r.out, "peak over the amplitude"));
	cr_expect(strstr(r.out, "settled at (s)"));
	cr_expect(strstr(r.out, "analytic modal solution"));
	cr_expect(strstr(r.out, "Dormand-Prince 5(4)"));
	cr_expect(strstr(r.out, "velocities: wheel peak"));
	tu_free(&r);
	r = RUN("--input", "bump", "--width", "0.5", "--no-check");
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect(strstr(r.out, "half-sine bump"));
	cr_expect(strstr(r.out, "sinusoidal-hold"));
	cr_expect(strstr(r.out, "skipped"));
	tu_free(&r);
	r = RUN("--input", "sine", "--frequency", "1.5", "--duration", "2");
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect(strstr(r.out, "not available for this input"));
	tu_free(&r);
	r = RUN("--input", "step", "--start", "0", "--format", "csv", "--duration", "1");
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect(strstr(r.out, "\n0,0.80000000000000004,0,0,0,0,"));   /* q = a from t = 0 */
	tu_free(&r);
}

/* All numbers of a CSV body (after the header) into v; returns the count. */
static size_t csv_numbers(const char *text, double *v, size_t max)
{
	size_t n = 0;
	for (const char *p = strchr(text, '\n') + 1; *p && n < max; p = strchr(p, '\n') + 1)
		n += (size_t)parse_row(p, v + n, 12);
	return n;
}

Test(cli_pulse, input_file_profile_matches_the_same_road_as_a_step)
{
	/* A profile that stays at 0.3 m from t = 0 is, read as linear between
	 * samples, the step of 0.3 m at t = 0: two exact runs by different
	 * holds (first-order and zero-order), equal to rounding. */
	char path[] = "/tmp/qcar-test-profile-XXXXXX";
	int fd = mkstemp(path);
	FILE *f = fdopen(fd, "w");
	fputs("t,q\n# a level road 0.3 m up\n", f);
	for (int k = 0; k <= 3000; k++)
		fprintf(f, "%.17g,0.3\n", k * 0.001);
	fclose(f);
	run_result a = tu_run((const char *const[]){ "qcar", "pulse", "--input-file", path,
	                                             "--format", "csv", NULL });
	run_result b = RUN("--input", "step", "--start", "0", "--amplitude", "0.3", "--duration",
	                   "3", "--format", "csv");
	cr_assert_eq(a.status, 0, "%s", a.err);
	cr_assert_eq(b.status, 0, "%s", b.err);
	cr_expect_eq(tu_lines(a.out), 3002);
	static double va[3001 * 8], vb[3001 * 8];
	size_t na = csv_numbers(a.out, va, 3001 * 8), nb = csv_numbers(b.out, vb, 3001 * 8);
	cr_assert_eq(na, nb);
	cr_assert_eq(na, 3001 * 8);
	double peak[8] = { 0 }, diff[8] = { 0 };
	for (size_t i = 0; i < na; i++) {
		peak[i % 8] = fmax(peak[i % 8], fabs(vb[i]));
		diff[i % 8] = fmax(diff[i % 8], fabs(va[i] - vb[i]));
	}
	/* Bound: steps * eps of each column's peak (stable recursions). */
	for (int c = 1; c < 8; c++)
		cr_expect(diff[c] <= 3000 * DBL_EPSILON * peak[c], "column %d: %g", c, diff[c]);
	tu_free(&a);
	tu_free(&b);
	/* --duration may shorten the profile's span, not lengthen it. */
	run_result c = tu_run((const char *const[]){ "qcar", "pulse", "--input-file", path,
	                                             "--duration", "2", "--format", "csv", NULL });
	cr_expect_eq(c.status, 0);
	cr_expect_eq(tu_lines(c.out), 2002);
	tu_free(&c);
	c = tu_run((const char *const[]){ "qcar", "pulse", "--input-file", path, "--duration", "6",
	                                  NULL });
	cr_expect_eq(c.status, 2);
	cr_expect(strstr(c.err, "--duration"));
	tu_free(&c);
	unlink(path);
}

Test(cli_pulse, output_file_and_plot)
{
	char dir[] = "/tmp/qcar-test-pulse-XXXXXX";
	cr_assert(mkdtemp(dir));
	char csv[128], png[128];
	snprintf(csv, sizeof csv, "%s/out.csv", dir);
	snprintf(png, sizeof png, "%s/fig4.png", dir);
	run_result r = RUN("--format", "csv", "-o", csv, "--plot", png, "--duration", "3");
	if (r.status == 1 && strstr(r.err, "gnuplot not found")) {
		cr_log_warn("gnuplot missing: plot not tested");
	} else {
		cr_assert_eq(r.status, 0, "%s", r.err);
		cr_expect_eq(r.out_len, 0);
		size_t n;
		char *img = tu_slurp(png, &n);
		cr_expect(img && n > 1000 && memcmp(img, "\x89PNG", 4) == 0);
		free(img);
		char *data = tu_slurp(csv, &n);
		cr_expect(data && tu_lines(data) == 3002);
		free(data);
	}
	tu_free(&r);
	unlink(csv);
	unlink(png);
	rmdir(dir);
}


/* A run longer than the plot's 200000 rows is thinned for gnuplot; the
 * body's peak is still labelled where the table (every step) puts it. */
Test(cli_pulse, plot_labels_the_peak_of_the_exact_run)
{
	char dir[] = "/tmp/qcar-test-pulse-XXXXXX";
	cr_assert(mkdtemp(dir));
	char svg[128];
	snprintf(svg, sizeof svg, "%s/long.svg", dir);
	run_result r = RUN("--format", "csv", "-o", "/dev/null", "--plot", svg,
	                   "--duration", "1000");
	if (r.status == 1 && strstr(r.err, "gnuplot not found")) {
		cr_log_warn("gnuplot missing: plot not tested");
	} else {
		cr_assert_eq(r.status, 0, "%s", r.err);
		run_result t = RUN("--duration", "1000", "--no-check");
		cr_assert_eq(t.status, 0, "%s", t.err);
		/* The table's body row: signal, unit, peak, time of the peak, ... */
		const char *row = strstr(t.out, "\nbody ");
		cr_assert(row);
		double peak, when;
		cr_assert_eq(sscanf(row, " body m %lf %lf", &peak, &when), 2);
		char label[80];
		snprintf(label, sizeof label, "body peak %.3f m at %.3f s", peak, when);
		size_t n;
		char *img = tu_slurp(svg, &n);
		cr_assert(img);
		cr_expect(strstr(img, label), "no '%s' in the plot", label);
		free(img);
		tu_free(&t);
	}
	tu_free(&r);
	unlink(svg);
	rmdir(dir);
}

/* The man page states the run's rounding error for a stiff undamped tyre:
 * 3.4e-10 of the peak against 60-digit arithmetic, which the modal route
 * matches.  The modal check must show a figure of that size, not more. */
Test(cli_pulse, stiff_tyre_rounding_is_as_documented)
{
	run_result r = RUN("--m1", "2.713", "--m2", "316.6", "--k", "1970", "--c", "0",
	                   "--kt", "4.801e7", "--duration", "3", "--dt", "0.002");
	cr_assert_eq(r.status, 0, "%s", r.err);
	const char *p = strstr(r.out, "analytic modal solution");
	cr_assert(p);
	p = strstr(p, "worst relative to the signal's peak ");
	cr_assert(p);
	double rel = strtod(p + strlen("worst relative to the signal's peak "), NULL);
	cr_expect(rel > 0.0 && rel < 1e-9, "modal difference %g, documented 3.4e-10", rel);
	tu_free(&r);
}
