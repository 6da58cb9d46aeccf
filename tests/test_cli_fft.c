/* test_cli_fft.c - `qcar fft` as a user runs it: the CSV contract, values
 * against hand-derived references, determinism, the table's verdicts and
 * the plot.  Bad input is the table tests/cases/errors-fft.txt
 * (test_cli_errors.c). */
#include <criterion/criterion.h>

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "testutil.h"

static const char *const header =
	"f_hz,q_fft,q_analytic,body_fft,body_analytic,wheel_fft,wheel_analytic,"
	"body_frf,body_frf_analytic,wheel_frf,wheel_frf_analytic,masked";

enum { NCOL = 12 };

/* One CSV row: the fields as numbers, empty ones flagged. */
typedef struct row {
	double v[NCOL];
	int empty[NCOL];
} row;

/* Parses the data rows of out into a new array; returns the row count.
 * Fails the test on a field that is neither empty nor a finite number. */
static size_t parse_csv(const char *out, row **rows)
{
	const char *p = strchr(out, '\n');
	cr_assert_not_null(p);
	cr_assert_eq((size_t)(p - out), strlen(header), "header length");
	cr_assert(strncmp(out, header, strlen(header)) == 0, "header: %.*s", (int)(p - out), out);
	size_t n = (size_t)tu_lines(out) - 1, k = 0;
	*rows = calloc(n, sizeof **rows);
	for (p++; *p; k++) {
		cr_assert_lt(k, n);
		for (int c = 0; c < NCOL; c++) {
			size_t len = strcspn(p, c == NCOL - 1 ? "\n" : ",");
			(*rows)[k].empty[c] = len == 0;
			if (len) {
				char buf[64], *end;
				cr_assert_lt(len, sizeof buf);
				memcpy(buf, p, len);
				buf[len] = '\0';
				double x = strtod(buf, &end);
				cr_assert(*end == '\0' && isfinite(x), "row %zu col %d: '%s'", k, c, buf);
				(*rows)[k].v[c] = x;
			}
			p += len;
			cr_assert(*p == (c == NCOL - 1 ? '\n' : ','), "row %zu col %d", k, c);
			p++;
		}
	}
	return k;
}

enum { F, QF, QA, BF, BA, WF, WA, BH, BHA, WH, WHA, MASKED };

Test(cli_fft, csv_follows_the_contract)
{
	const char *argv[] = { "qcar", "fft", "--format", "csv", NULL };
	run_result r = tu_run(argv);
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect_eq(r.err_len, 0);
	row *rows;
	size_t n = parse_csv(r.out, &rows);
	/* 5001 samples: bins 0 .. 2500, every 1 / 5.001 Hz up to Nyquist. */
	cr_assert_eq(n, 2501);
	size_t masked = 0;
	for (size_t k = 0; k < n; k++) {
		const row *w = &rows[k];
		cr_expect(tu_close_rel(w->v[F], (double)k / 5.001, 4 * DBL_EPSILON), "f at %zu", k);
		cr_expect(w->v[MASKED] == 0.0 || w->v[MASKED] == 1.0);
		int m = w->v[MASKED] == 1.0;
		masked += (size_t)m;
		/* Masked: X_frf empty, documented; otherwise present. */
		cr_expect_eq(w->empty[BH], m, "bin %zu", k);
		cr_expect_eq(w->empty[WH], m, "bin %zu", k);
		for (int c = 0; c < NCOL; c++)
			if (c != BH && c != WH)
				cr_expect(!w->empty[c], "bin %zu col %d empty", k, c);
		/* The analytic columns are products: X_analytic = |H| |Q|. */
		cr_expect(tu_close_rel(w->v[BA], w->v[BHA] * w->v[QA], 2 * DBL_EPSILON));
		cr_expect(tu_close_rel(w->v[WA], w->v[WHA] * w->v[QA], 2 * DBL_EPSILON));
		if (!m) {
			cr_expect(tu_close_rel(w->v[BH], w->v[BF] / w->v[QF], 4 * DBL_EPSILON));
			cr_expect(tu_close_rel(w->v[WH], w->v[WF] / w->v[QF], 4 * DBL_EPSILON));
		}
	}
	/* The pulse's spectrum falls below 1 % of 0.8 m s everywhere above
	 * 1 / (0.01 pi) = 31.8 Hz, so most bins are masked. */
	cr_expect_gt(masked, 2300);
	free(rows);
	tu_free(&r);
}

/* Hand-derived references: Q(0) = A w = 0.8 m s; H(0) = 1 for body and
 * wheel (static deflection equals the road's); the sampled pulse's
 * spectrum is Q(f) (pi f dt) / sin(pi f dt) in magnitude (geometric
 * series); and up to 20 Hz the body and wheel spectra agree with H Q to
 * the 2 % that the 5 s record's truncation allows (the tail estimate of
 * the table, 0.0024 of the spectrum's scale, is 1.8 % of |H Q| at the
 * smallest unmasked |Y| below 20 Hz). */
Test(cli_fft, values_against_hand_derivations)
{
	const char *argv[] = { "qcar", "fft", "--format", "csv", NULL };
	run_result r = tu_run(argv);
	cr_assert_eq(r.status, 0, "%s", r.err);
	row *rows;
	size_t n = parse_csv(r.out, &rows);
	cr_expect_eq(rows[0].v[QA], 0.8);
	cr_expect(tu_close_rel(rows[0].v[QF], 0.8, 1e3 * DBL_EPSILON), "%.17g", rows[0].v[QF]);
	cr_expect(tu_close_rel(rows[0].v[BHA], 1.0, 4 * DBL_EPSILON));
	cr_expect(tu_close_rel(rows[0].v[WHA], 1.0, 4 * DBL_EPSILON));
	const double dt = 0.001;
	double worst_q = 0.0, worst_y = 0.0;
	for (size_t k = 1; k < n && rows[k].v[F] <= 20.0; k++) {
		if (rows[k].v[MASKED] != 0.0)
			continue;
		double th = 3.14159265358979323846 * rows[k].v[F] * dt;
		double ref = rows[k].v[QA] * th / sin(th);
		worst_q = fmax(worst_q, fabs(rows[k].v[QF] - ref) / ref);
		worst_y = fmax(worst_y, fabs(rows[k].v[BF] - rows[k].v[BA]) / rows[k].v[BA]);
		worst_y = fmax(worst_y, fabs(rows[k].v[WF] - rows[k].v[WA]) / rows[k].v[WA]);
	}
	cr_expect_leq(worst_q, 1e-9, "%g", worst_q);
	cr_expect_leq(worst_y, 0.02, "%g", worst_y);
	free(rows);
	tu_free(&r);
}

Test(cli_fft, output_is_deterministic_and_padding_adds_bins)
{
	const char *argv[] = { "qcar", "fft", "--format", "csv", "--pad", "4", NULL };
	run_result a = tu_run(argv), b = tu_run(argv);
	cr_assert_eq(a.status, 0, "%s", a.err);
	cr_assert_eq(b.status, 0);
	cr_expect_eq(a.out_len, b.out_len);
	cr_expect(memcmp(a.out, b.out, a.out_len) == 0, "two runs differ");
	cr_expect_eq(tu_lines(a.out), 1 + 4 * 5001 / 2 + 1);
	tu_free(&a);
	tu_free(&b);
}

Test(cli_fft, table_reports_limits_modes_and_truncation)
{
	const char *argv[] = { "qcar", "fft", NULL };
	run_result r = tu_run(argv);
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect_not_null(strstr(r.out, "truncation (record too short)"));
	cr_expect_not_null(strstr(r.out, "sampling (dt"));
	cr_expect_not_null(strstr(r.out, "The body moves most at"));
	cr_expect_not_null(strstr(r.out, "wheel-hop"));
	cr_expect_null(strstr(r.out, "TRUNCATED"));
	tu_free(&r);

	/* Light damping over 5 s: flagged, with a warning on the modes. */
	const char *light[] = { "qcar", "fft", "--c", "100", NULL };
	r = tu_run(light);
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect_not_null(strstr(r.out, "TRUNCATED"));
	cr_expect_not_null(strstr(r.out, "warning: a response has not decayed"));
	tu_free(&r);

	/* A coarse dt: the wheel's agreement is then limited by sampling. */
	const char *coarse[] = { "qcar", "fft", "--dt", "0.01", NULL };
	r = tu_run(coarse);
	cr_assert_eq(r.status, 0, "%s", r.err);
	const char *wheel = strstr(r.out, "\nwheel ");
	cr_assert_not_null(wheel);
	const char *eol = strchr(wheel + 1, '\n');
	cr_expect_not_null(strstr(wheel, "sampling (dt"));
	cr_expect(strstr(wheel, "sampling (dt") < eol);
	tu_free(&r);

	/* The window's effect is reported as leakage. */
	const char *hann[] = { "qcar", "fft", "--window", "hann", NULL };
	r = tu_run(hann);
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect_not_null(strstr(r.out, "leakage (window)"));
	tu_free(&r);
}

Test(cli_fft, output_file_and_plot)
{
	char dir[] = "/tmp/qcar-fft-XXXXXX";
	cr_assert_not_null(mkdtemp(dir));
	char csv[64], png[64];
	snprintf(csv, sizeof csv, "%s/fft.csv", dir);
	snprintf(png, sizeof png, "%s/fft.png", dir);
	const char *argv[] = { "qcar", "fft", "--format", "csv", "-o", csv, "--plot", png, NULL };
	run_result r = tu_run(argv);
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect_eq(r.out_len, 0);
	size_t len;
	char *data = tu_slurp(csv, &len);
	cr_assert_not_null(data);
	cr_expect(strncmp(data, header, strlen(header)) == 0);
	cr_expect_eq(tu_lines(data), 2502);
	char *img = tu_slurp(png, &len);
	cr_assert_not_null(img);
	cr_expect(len > 8 && memcmp(img, "\x89PNG", 4) == 0);
	free(data);
	free(img);
	unlink(csv);
	unlink(png);
	rmdir(dir);
	tu_free(&r);
}

Test(cli_fft, help)
{
	const char *argv[] = { "qcar", "fft", "--help", NULL };
	run_result r = tu_run(argv);
	cr_expect_eq(r.status, 0);
	cr_expect_not_null(strstr(r.out, "--pad N"));
	cr_expect_not_null(strstr(r.out, "--window none|hann"));
	cr_expect_eq(r.err_len, 0);
	tu_free(&r);
}

/* FFTW_MEASURE may pick another algorithm: the same bins, values within
 * rounding of the FFT (checked on the road spectrum at f = 0). */
Test(cli_fft, measure_flag)
{
	const char *argv[] = { "qcar", "fft", "--measure", "--format", "csv", NULL };
	run_result r = tu_run(argv);
	cr_assert_eq(r.status, 0, "%s", r.err);
	row *rows;
	size_t n = parse_csv(r.out, &rows);
	cr_expect_eq(n, 2501);
	cr_expect(tu_close_rel(rows[0].v[QF], 0.8, 1e3 * DBL_EPSILON));
	free(rows);
	tu_free(&r);
}

/* The default band of 20 Hz above the Nyquist frequency (dt 0.05 s: 10 Hz)
 * is cut there, and the table says so, not 'up to 20 Hz'. */
Test(cli_fft, default_band_stops_at_the_nyquist_frequency)
{
	const char *argv[] = { "qcar", "fft", "--dt", "0.05", NULL };
	run_result r = tu_run(argv);
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect(strstr(r.out, "against |H Q| up to 10 Hz"), "%.400s", r.out);
	cr_expect_null(strstr(r.out, "up to 20 Hz"));
	tu_free(&r);
}
