/* test_cli_road.c - `qcar road --plot` run as a program: an image in each
 * format that carries the exact RMS values, the table beside it, and bad
 * plot paths refused with nothing written.  The other bad input is the
 * table tests/cases/errors-road.txt (test_cli_errors.c). */
#include <criterion/criterion.h>

#include <sys/stat.h>

#include "testutil.h"

#define RUN(...) tu_run((const char *const[]){ "qcar", "road", __VA_ARGS__, NULL })

/* Each format by its signature; the SVG's text holds the panel titles with
 * the exact RMS of Table 1 on class C at 20 m/s (1.429 m/s^2, 824.4 N). */
Test(cli_road, plot_in_every_format, .timeout = 60)
{
	char dir[] = "/tmp/qcar-test-road-XXXXXX";
	cr_assert(mkdtemp(dir));
	static const char *const ext[] = { "png", "svg", "pdf" };
	static const char *const magic[] = { "\x89PNG", "<?xml", "%PDF" };
	for (int k = 0; k < 3; k++) {
		char img[128];
		snprintf(img, sizeof img, "%s/road.%s", dir, ext[k]);
		run_result r = RUN("--duration", "100", "--plot", img);
		if (tu_gnuplot_missing(&r)) {
			tu_free(&r);
			break;
		}
		cr_assert_eq(r.status, 0, "%s: %s", ext[k], r.err);
		cr_expect_eq(r.err_len, 0);
		cr_expect(strstr(r.out, "body_acc_wk"), "the table still goes to stdout");
		size_t n;
		char *data = tu_slurp(img, &n);
		cr_assert(data && n > 1000, "%s", ext[k]);
		cr_expect(memcmp(data, magic[k], strlen(magic[k])) == 0, "%s signature", ext[k]);
		if (k == 1) {
			cr_expect(strstr(data, "RMS 1.429 m/s"), "body_acc RMS in the SVG");
			cr_expect(strstr(data, "RMS 824.4 N"), "tire_load RMS in the SVG");
			cr_expect(strstr(data, "Welch"), "estimated points in the key");
		}
		free(data);
		unlink(img);
		tu_free(&r);
	}
	rmdir(dir);
}

/* A path that cannot be written: exit 1, one line, nothing on stdout. */
Test(cli_road, plot_into_a_missing_directory_fails_whole, .timeout = 60)
{
	run_result r = RUN("--duration", "100", "--plot", "/nonexistent-qcar-dir/road.png");
	if (!tu_gnuplot_missing(&r)) {
		cr_expect_eq(r.status, 1, "%s", r.err);
		cr_expect_eq(r.out_len, 0);
		cr_expect_eq(tu_lines(r.err), 1, "%s", r.err);
		cr_expect(strstr(r.err, "qcar: error: "), "%s", r.err);
	}
	tu_free(&r);
}

/* With -o, a failed plot leaves the data file uncreated. */
Test(cli_road, failed_plot_writes_no_data_file, .timeout = 60)
{
	char dir[] = "/tmp/qcar-test-road-XXXXXX";
	cr_assert(mkdtemp(dir));
	char csv[128];
	snprintf(csv, sizeof csv, "%s/out.csv", dir);
	run_result r = RUN("--duration", "100", "--format", "csv", "-o", csv, "--plot",
	                   "/nonexistent-qcar-dir/road.svg");
	if (!tu_gnuplot_missing(&r)) {
		cr_expect_eq(r.status, 1, "%s", r.err);
		struct stat st;
		cr_expect_neq(stat(csv, &st), 0, "no data file after a failed plot");
	}
	unlink(csv);
	rmdir(dir);
	tu_free(&r);
}

/* The fastest mode of the vehicle of issue 23 (m1 5 kg, Kt 1e6 N/m) at
 * 0.14 of the Nyquist frequency of the default step: refused, with the
 * step that is allowed; that step runs.  A record long enough that the
 * hold's bias at the limit (0.2 %) exceeds three of its expected sd: the
 * table says so. */
Test(cli_road, a_step_too_coarse_is_refused_and_a_bias_is_named, .timeout = 120)
{
	run_result r = RUN("--m1", "5", "--m2", "300", "--k", "20000", "--c", "1500", "--kt", "1e6");
	const char *why = tu_usage_problem(&r, "--dt", "0.001 s puts the fastest mode, ");
	cr_expect(!why, "%s", why);
	cr_expect(strstr(r.err, "above 0.05 of the Nyquist frequency 500 Hz"), "%s", r.err);
	const char *at = strstr(r.err, "must be at most ");
	cr_assert(at, "%s", r.err);
	char dt[32];
	cr_assert_eq(sscanf(at, "must be at most %31[0-9.e-] s", dt), 1, "%s", r.err);
	tu_free(&r);
	run_result ok = RUN("--m1", "5", "--m2", "300", "--k", "20000", "--c", "1500", "--kt", "1e6",
	                    "--dt", dt, "--duration", "100");
	cr_expect_eq(ok.status, 0, "--dt %s: %s", dt, ok.err);
	tu_free(&ok);
	r = RUN("--dt", "1");
	why = tu_usage_problem(&r, "--dt", "1 s puts the fastest mode");
	cr_expect(!why, "%s", why);
	tu_free(&r);

	run_result plain = RUN("--duration", "100");
	cr_assert_eq(plain.status, 0, "%s", plain.err);
	cr_expect(!strstr(plain.out, "warning: |z|"), "%s", plain.out);
	tu_free(&plain);
	run_result z = RUN("--dt", "0.0023", "--duration", "77000");
	cr_assert_eq(z.status, 0, "%s", z.err);
	cr_expect(strstr(z.out, "warning: |z| > 3 for "), "%s", z.out);
	tu_free(&z);
}

/* A band above the Nyquist frequency: refused for the simulation, which
 * would hold no road; the exact routes take it. */
Test(cli_road, a_band_above_the_nyquist_frequency_is_refused, .timeout = 60)
{
	run_result r = RUN("--band", "30,40");
	const char *why = tu_usage_problem(&r, "--band", "30 .. 40 cycles/m at 20 m/s is 600 .. 800 Hz");
	cr_expect(!why, "%s", why);
	tu_free(&r);
	run_result exact = RUN("--band", "30,40", "--no-simulation", "--format", "csv");
	cr_expect_eq(exact.status, 0, "%s", exact.err);
	tu_free(&exact);
}
