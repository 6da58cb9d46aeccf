/* test_example.c - the installed-API example builds (make examples) and
 * prints what the library computes. */
#include <criterion/criterion.h>

#include "testutil.h"
#include "qcar.h"

Test(example, natfreq_prints_the_modes)
{
	const char *exe = QCAR_BUILD_DIR "/examples/natfreq";
	cr_assert_eq(access(exe, X_OK), 0, "%s not built: run make examples", exe);
	char cmd[256];
	snprintf(cmd, sizeof cmd, "%s examples/paper.ini", exe);
	FILE *p = popen(cmd, "r");
	cr_assert_not_null(p);
	char label[2][16];
	double fn[2], zeta[2];
	for (int i = 0; i < 2; i++)
		cr_assert_eq(fscanf(p, "%15s %lf Hz zeta %lf", label[i], &fn[i], &zeta[i]), 3);
	cr_assert_eq(pclose(p), 0);

	/* Against the undamped biquadratic and the damping it must lower:
	 * independent of the eigen-solver the example calls. */
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m;
	qcar_model_init(&m, &v);
	qcar_undamped u;
	cr_assert_eq(qcar_modes_undamped(&m, &u), QCAR_OK);
	cr_assert_str_eq(label[0], "body");
	cr_assert_str_eq(label[1], "wheel-hop");
	for (int i = 0; i < 2; i++) {
		cr_assert(fabs(fn[i] - u.fn_hz[i]) < 0.05 * u.fn_hz[i], "fn %g vs undamped %g", fn[i],
		          u.fn_hz[i]);
		cr_assert(zeta[i] > 0.0 && zeta[i] < 1.0);
	}
}

/* ride_modes on the half car of a published student report
 * (GinoAvanzini/analisis-vibraciones), undamped: its four frequencies,
 * 1.6861, 4.0086, 13.5862 and 13.9657 Hz, to the report's digits. */
Test(example, ride_modes_prints_the_half_car_of_the_report)
{
	const char *exe = QCAR_BUILD_DIR "/examples/ride_modes";
	cr_assert_eq(access(exe, X_OK), 0, "%s not built: run make examples", exe);
	char cmd[512];
	snprintf(cmd, sizeof cmd, "%s half m=1000 iy=500 mf=50 mr=50 kf=80000 kr=60000 "
	         "ktf=300000 ktr=300000 a=1.4 b=2 cf=0 cr=0", exe);
	FILE *p = popen(cmd, "r");
	cr_assert_not_null(p);
	char line[256];
	cr_assert_not_null(fgets(line, sizeof line, p));
	const double ref[4] = { 1.6861, 4.0086, 13.5862, 13.9657 };
	for (int i = 0; i < 4; i++) {
		int mode;
		char label[64];
		double fn, zeta;
		cr_assert_eq(fscanf(p, " mode %d %63s %lf Hz zeta %lf %%", &mode, label, &fn, &zeta), 4);
		cr_expect(fabs(fn - ref[i]) <= 0.5e-4, "%s: %.5f Hz against %.4f", label, fn, ref[i]);
		cr_expect_eq(zeta, 0.0);
	}
	cr_assert_eq(pclose(p), 0);
}

/* Reads the whole output of cmd into a string (NULL on failure); *status
 * its exit status. */
static char *read_command(const char *cmd, size_t *len, int *status)
{
	FILE *p = popen(cmd, "r");
	if (!p)
		return NULL;
	size_t cap = 1 << 16, n = 0, got;
	char *buf = malloc(cap);
	while (buf && (got = fread(buf + n, 1, cap - n - 1, p)) > 0) {
		n += got;
		if (cap - n < 2)
			buf = realloc(buf, cap *= 2);
	}
	*status = pclose(p);
	if (buf)
		buf[n] = '\0';
	*len = n;
	return buf;
}

/* examples/sweep through the public batch engine, in three threads over
 * two blocks (c = 0 among them: rows of inf): its CSV is qcar sweep's, byte
 * for byte, and every row's modes are those qcar_modes_compute gives for
 * the parameters the row itself states, in index order. */
Test(example, sweep_prints_the_rows_of_qcar_sweep, .timeout = 120)
{
	const char *exe = QCAR_BUILD_DIR "/examples/sweep";
	cr_assert_eq(access(exe, X_OK), 0, "%s not built: run make examples", exe);
	char cmd[512];
	snprintf(cmd, sizeof cmd, "%s 3 k=1e4:3e4:100 c=0:3000:50 m2=300,350 2>/dev/null", exe);
	size_t len;
	int status;
	char *got = read_command(cmd, &len, &status);
	cr_assert_not_null(got);
	cr_assert_eq(status, 0);
	run_result want = tu_run((const char *const[]){ "qcar", "sweep", "--format", "csv",
	                                                "--quiet", "--threads", "1", "--k",
	                                                "1e4:3e4:100", "--c", "0:3000:50", "--m2",
	                                                "300,350", NULL });
	cr_assert_eq(want.status, 0);
	cr_assert_eq(len, want.out_len);
	cr_assert(memcmp(got, want.out, len) == 0, "the example's CSV differs from qcar sweep's");
	tu_free(&want);

	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	cr_assert_not_null(ws);
	const char *line = strchr(got, '\n') + 1;
	unsigned long long rows = 0, infinite = 0;
	for (; *line; line = strchr(line, '\n') + 1, rows++) {
		unsigned long long index;
		qcar_vehicle v = qcar_vehicle_table1();
		double fn[2];
		char acc[32];
		cr_assert_eq(sscanf(line, "%llu,%lf,%lf,%lf,%lf,%lf,%lf,%*f,%lf,%*f,%31[^,]", &index,
		                    &v.wheel_mass_kg, &v.body_mass_kg, &v.spring_n_m, &v.damping_ns_m,
		                    &v.tire_n_m, &fn[0], &fn[1], acc), 9,
		             "row %llu: %.60s", rows, line);
		cr_assert_eq(index, rows);
		infinite += strcmp(acc, "inf") == 0;
		qcar_model m;
		qcar_modes modes;
		cr_assert_eq(qcar_model_init(&m, &v), QCAR_OK);
		cr_assert_eq(qcar_modes_compute(&m, &modes, ws), QCAR_OK);
		int seen = 0;
		for (int i = 0; i < QCAR_NSTATE; i++) {
			const qcar_pole *p = &modes.pole[i];
			if (!(p->im > 0.0))
				continue;
			const double want_fn = p->label == QCAR_MODE_BODY ? fn[0] : fn[1];
			cr_assert(fabs(p->fn_hz - want_fn) <= 1e-8 * want_fn, "design %llu: %s %.17g "
			          "against %.17g", index, qcar_mode_label_name(p->label), want_fn,
			          p->fn_hz);
			seen++;
		}
		cr_assert_eq(seen, 2, "design %llu", index);
	}
	qcar_modes_workspace_free(ws);
	cr_assert_eq(rows, 100 * 50 * 2);
	cr_assert_eq(infinite, 100 * 2, "the designs with c = 0 read inf");
	free(got);
}

/* Whether two CSV texts hold the same cells: equal text, or numbers
 * within rel of each other (the example links the system's LAPACK, which
 * may be OpenBLAS, whose dgeev rounds otherwise than the reference
 * LAPACK the program carries). */
static int same_cells(const char *a, size_t na, const char *b, size_t nb, double rel,
                      char *where, size_t cap)
{
	size_t i = 0, j = 0;
	int line = 1;
	while (i < na && j < nb) {
		size_t ei = i, ej = j;
		while (ei < na && a[ei] != ',' && a[ei] != '\n')
			ei++;
		while (ej < nb && b[ej] != ',' && b[ej] != '\n')
			ej++;
		const int same_text = ei - i == ej - j && memcmp(a + i, b + j, ei - i) == 0;
		if (!same_text) {
			char x[64], y[64];
			snprintf(x, sizeof x, "%.*s", (int)(ei - i), a + i);
			snprintf(y, sizeof y, "%.*s", (int)(ej - j), b + j);
			char *endx, *endy;
			const double u = strtod(x, &endx), v = strtod(y, &endy);
			if (!*x || !*y || *endx || *endy || !(fabs(u - v) <= rel * fmax(fabs(u), fabs(v)))) {
				snprintf(where, cap, "line %d: '%s' against '%s'", line, x, y);
				return 0;
			}
		}
		if (ei < na && ej < nb && a[ei] != b[ej]) {
			snprintf(where, cap, "line %d: the rows' shapes differ", line);
			return 0;
		}
		line += ei < na && a[ei] == '\n';
		i = ei + 1, j = ej + 1;
	}
	snprintf(where, cap, "line %d: one text ends first", line);
	return i >= na && j >= nb;
}

/* examples/ride_sweep, the half car through the public engine in two
 * threads over two blocks: its CSV is qcar sweep --model half's, cell for
 * cell (byte for byte where the system's LAPACK is the reference one). */
Test(example, ride_sweep_prints_the_rows_of_qcar_sweep, .timeout = 120)
{
	const char *exe = QCAR_BUILD_DIR "/examples/ride_sweep";
	cr_assert_eq(access(exe, X_OK), 0, "%s not built: run make examples", exe);
	char cmd[512];
	snprintf(cmd, sizeof cmd, "%s half 2 kf=12000:24000:90 cr=800:2000:50 2>/dev/null", exe);
	size_t len;
	int status;
	char *got = read_command(cmd, &len, &status);
	cr_assert_not_null(got);
	cr_assert_eq(status, 0);
	run_result want = tu_run((const char *const[]){ "qcar", "sweep", "--model", "half",
	                                                "--format", "csv", "--quiet", "--threads",
	                                                "1", "--set", "cr=800:2000:50", "--set",
	                                                "kf=12000:24000:90", NULL });
	cr_assert_eq(want.status, 0);
	char where[256];
	cr_assert(same_cells(got, len, want.out, want.out_len, 1e-12, where, sizeof where),
	          "the example's CSV differs from qcar sweep's: %s", where);
	tu_free(&want);
	free(got);
}
