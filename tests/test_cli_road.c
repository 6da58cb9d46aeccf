/* test_cli_road.c - `qcar road --plot` run as a program: an image in each
 * format that carries the exact RMS values, the table beside it, and bad
 * plot paths refused with nothing written.  The other bad input is the
 * table tests/cases/errors-road.txt (test_cli_errors.c). */
#include <criterion/criterion.h>

#include <sys/stat.h>

#include "testutil.h"

#define RUN(...) tu_run((const char *const[]){ "qcar", "road", __VA_ARGS__, NULL })

static int gnuplot_missing(const run_result *r)
{
	if (r->status == 1 && strstr(r->err, "gnuplot not found")) {
		cr_log_warn("gnuplot missing: plot not tested");
		return 1;
	}
	return 0;
}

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
		if (gnuplot_missing(&r)) {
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
	if (!gnuplot_missing(&r)) {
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
	if (!gnuplot_missing(&r)) {
		cr_expect_eq(r.status, 1, "%s", r.err);
		struct stat st;
		cr_expect_neq(stat(csv, &st), 0, "no data file after a failed plot");
	}
	unlink(csv);
	rmdir(dir);
	tu_free(&r);
}
