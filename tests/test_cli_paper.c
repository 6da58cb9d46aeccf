/* test_cli_paper.c - `qcar paper`: the claims follow the numbers, on Table 1
 * and on vehicles built to make claims fail; --outdir writes everything. */
#include <criterion/criterion.h>
#include <sys/stat.h>

#include "testutil.h"
#include "qcar.h"

#define RUN(...) tu_run((const char *const[]){ "qcar", __VA_ARGS__, NULL })

static const char *const ids[] = { "low_high", "body_peak", "body_settle", "wheel_follows",
                                   "wheel_faster", "model_valid" };

/* The verdict column of claim id in `qcar paper --format csv` output. */
static char *verdict_of(const char *csv, const char *id, char *buf, size_t cap)
{
	char key[32];
	snprintf(key, sizeof key, "\n%s,", id);
	const char *line = strstr(csv, key);
	cr_assert_not_null(line, "no row %s", id);
	const char *end = strchr(line + 1, '\n');
	/* The verdict is the field before the last: scan the row's fields,
	 * honouring quotes. */
	const char *fields[8];
	int n = 0, quoted = 0;
	fields[n++] = line + 1;
	for (const char *p = line + 1; p < end; p++) {
		if (*p == '"')
			quoted = !quoted;
		else if (*p == ',' && !quoted && n < 8)
			fields[n++] = p + 1;
	}
	cr_assert_eq(n, 6, "row %s has %d fields", id, n);
	size_t len = (size_t)(fields[5] - fields[4] - 1);
	cr_assert_lt(len, cap);
	memcpy(buf, fields[4], len);
	buf[len] = '\0';
	return buf;
}

static run_result paper_csv(const char *const *vehicle)
{
	const char *argv[24] = { "qcar", "paper", "--format", "csv" };
	int n = 4;
	for (; vehicle && *vehicle; vehicle++)
		argv[n++] = *vehicle;
	argv[n] = NULL;
	run_result r = tu_run(argv);
	cr_assert_eq(r.status, 0, "%s", r.err);
	return r;
}

Test(cli_paper, csv_rows_follow_the_contract)
{
	run_result r = paper_csv(NULL);
	const char *head = "id,claim,paper_value,measured,verdict";
	cr_assert(strncmp(r.out, head, strlen(head)) == 0, "%.60s", r.out);
	cr_assert_eq(tu_lines(r.out), 1 + 6);
	char v[32];
	for (int i = 0; i < 6; i++) {
		verdict_of(r.out, ids[i], v, sizeof v);
		cr_assert(!strcmp(v, "confirmed") || !strcmp(v, "refuted") || !strcmp(v, "inconclusive"),
		          "%s: '%s'", ids[i], v);
	}
	tu_free(&r);
}

Test(cli_paper, table1_low_high_is_confirmed_by_physics)
{
	/* Independent expectation: the classical one-mass estimates put the
	 * body far below the wheel for Table 1 (1.25 vs 10.9 Hz). */
	qcar_vehicle v = qcar_vehicle_table1();
	double body = sqrt(v.spring_n_m * v.tire_n_m / (v.spring_n_m + v.tire_n_m) / v.body_mass_kg);
	double wheel = sqrt((v.spring_n_m + v.tire_n_m) / v.wheel_mass_kg);
	cr_assert_gt(wheel, 5 * body);
	run_result r = paper_csv(NULL);
	char buf[32];
	cr_assert_str_eq(verdict_of(r.out, "low_high", buf, sizeof buf), "confirmed");
	cr_assert_str_eq(verdict_of(r.out, "model_valid", buf, sizeof buf), "confirmed");
	tu_free(&r);
}

Test(cli_paper, body_peak_verdict_follows_an_independent_peak)
{
	/* The body's peak from the modal solution (eigen-decomposition, not
	 * the discretisation qcar paper uses), judged by the stated rule. */
	const qcar_vehicle v = qcar_vehicle_table1();
	const double peak = tu_modal_body_peak(&v);
	cr_assert(isfinite(peak), "the modal solution failed");
	const char *expect = peak > 0.8 && fabs(peak - 1.25) <= 0.1 * 1.25 ? "confirmed"
	                     : peak <= 0.8 || fabs(peak - 1.25) > 0.25 * 1.25 ? "refuted"
	                                                                       : "inconclusive";
	run_result r = paper_csv(NULL);
	char buf[32], figure[16];
	cr_assert_str_eq(verdict_of(r.out, "body_peak", buf, sizeof buf), expect);
	snprintf(figure, sizeof figure, "%.4g m", peak);
	cr_assert_not_null(strstr(r.out, figure), "measured %s not in %s", figure, r.out);
	tu_free(&r);
}

Test(cli_paper, modes_that_trade_places_refute_low_high)
{
	/* A heavy wheel on a soft tire under a light body on a stiff spring:
	 * the low mode moves the wheel. */
	const char *const swapped[] = { "--m1", "400", "--m2", "30", "--k", "200000", "--kt",
	                                "15000", "--c", "300", NULL };
	run_result r = paper_csv(swapped);
	char buf[32];
	cr_assert_str_eq(verdict_of(r.out, "low_high", buf, sizeof buf), "refuted");
	tu_free(&r);
}

Test(cli_paper, damping_that_locks_body_and_wheel_refutes_low_high)
{
	/* C = 1e5 N s/m: the damper is nearly rigid, the two masses bounce
	 * together on the tire and only one oscillation is left. */
	const char *const locked[] = { "--c", "100000", NULL };
	run_result r = paper_csv(locked);
	char buf[32];
	cr_assert_str_eq(verdict_of(r.out, "low_high", buf, sizeof buf), "refuted");
	cr_assert_not_null(strstr(r.out, "1 oscillatory mode"));
	tu_free(&r);
}

Test(cli_paper, heavy_damping_refutes_the_four_oscillations)
{
	/* zeta of the body near 1: no repeated oscillation after the pulse. */
	const char *const stiff[] = { "--c", "6000", NULL };
	run_result r = paper_csv(stiff);
	char buf[32];
	cr_assert_str_eq(verdict_of(r.out, "body_settle", buf, sizeof buf), "refuted");
	tu_free(&r);
}

Test(cli_paper, outdir_holds_every_file, .timeout = 60)
{
	char dir[64];
	snprintf(dir, sizeof dir, "/tmp/qcar-paper-%d/sub", (int)getpid());
	run_result r = RUN("paper", "--outdir", dir);
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_assert_not_null(strstr(r.out, "8. Claims of the paper"));
	const char *png[] = { "poles.png", "bode.png", "pulse.png", "fft.png" };
	for (int i = 0; i < 4; i++) {
		char path[128];
		snprintf(path, sizeof path, "%s/%s", dir, png[i]);
		size_t len;
		char *img = tu_slurp(path, &len);
		cr_assert_not_null(img, "%s missing", path);
		cr_assert(len > 1000 && memcmp(img, "\x89PNG", 4) == 0, "%s not a PNG", path);
		free(img);
	}
	/* Each data file is what its own command writes, byte for byte: the
	 * same study through the same formatter. */
	static const struct { const char *file; const char *argv[8]; } same[] = {
		{ "modes.csv", { "qcar", "modes", "--format", "csv", NULL } },
		{ "bode.csv", { "qcar", "bode", "--outputs", "body,wheel,body_acc,travel,tire",
		                "--format", "csv", NULL } },
		{ "pulse.csv", { "qcar", "pulse", "--format", "csv", NULL } },
		{ "fft.csv", { "qcar", "fft", "--format", "csv", NULL } },
		{ "claims.csv", { "qcar", "paper", "--format", "csv", NULL } },
		{ "paper.txt", { "qcar", "paper", NULL } },
	};
	for (size_t i = 0; i < sizeof same / sizeof same[0]; i++) {
		char path[128];
		snprintf(path, sizeof path, "%s/%s", dir, same[i].file);
		size_t len;
		char *content = tu_slurp(path, &len);
		cr_assert_not_null(content, "%s missing", path);
		run_result c = tu_run(same[i].argv);
		cr_assert_eq(c.status, 0, "%s", c.err);
		cr_assert(len == c.out_len && memcmp(content, c.out, len) == 0,
		          "%s differs from qcar %s", same[i].file, same[i].argv[1]);
		free(content);
		tu_free(&c);
	}
	const char *rows[][2] = { { "bode.csv", "f_hz,body_mag,body_db,body_phase_deg,wheel_mag" },
	                          { "pulse.csv", "t,q,wheel,body,wheel_vel,body_vel,wheel_acc,body_acc" },
	                          { "fft.csv", "f_hz,q_fft,q_analytic,body_fft" } };
	for (int i = 0; i < 3; i++) {
		char path[128];
		snprintf(path, sizeof path, "%s/%s", dir, rows[i][0]);
		size_t len;
		char *content = tu_slurp(path, &len);
		cr_assert_not_null(content, "%s", path);
		cr_assert(strncmp(content, rows[i][1], strlen(rows[i][1])) == 0, "%s header", path);
		cr_assert_gt(tu_lines(content), 900);
		free(content);
	}
	char path[128];
	snprintf(path, sizeof path, "%s/report.md", dir);
	size_t len;
	char *report = tu_slurp(path, &len);
	cr_assert_not_null(report);
	for (int i = 0; i < 4; i++) {
		char link[32];
		snprintf(link, sizeof link, "(%s)", png[i]);
		cr_assert_not_null(strstr(report, link), "report lacks %s", link);
	}
	for (int i = 0; i < 6; i++)
		cr_assert_not_null(strstr(report, ids[i]), "report lacks %s", ids[i]);
	free(report);
	tu_free(&r);
	char cmd[128];
	snprintf(cmd, sizeof cmd, "rm -rf /tmp/qcar-paper-%d", (int)getpid());
	cr_assert_eq(system(cmd), 0);
}


/* --help must not offer what the command refuses: --plot is listed as
 * refused, and refused. */
Test(cli_paper, help_says_plot_is_refused)
{
	run_result h = RUN("paper", "--help");
	cr_assert_eq(h.status, 0);
	const char *line = strstr(h.out, "--plot FILE");
	cr_assert(line, "paper --help lists no --plot");
	const char *end = strchr(line, '\n');
	cr_expect(end && strstr(line, "refused") && strstr(line, "refused") < end,
	          "paper --help offers --plot: %.80s", line);
	tu_free(&h);
	run_result r = RUN("paper", "--plot", "x.png");
	cr_expect_eq(r.status, 2);
	tu_free(&r);
}
