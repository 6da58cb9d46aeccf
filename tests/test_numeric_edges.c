/* test_numeric_edges.c - numerical edge cases of qcar modes: no NaN or
 * infinity ever reaches an output; where one would, the library says
 * QCAR_ENONFINITE and the program exits 1 saying why. */
#include <criterion/criterion.h>

#include <strings.h>

#include "reliability.h"
#include "qcar.h"

/* Every field a caller may print is finite, except tau_s (+inf only when
 * re = 0) and shape_mag (+inf only, wheel at rest). */
static int printable(const qcar_modes *m, const qcar_undamped *u)
{
	for (int j = 0; j < QCAR_NSTATE; j++) {
		const qcar_pole *p = &m->pole[j];
		const double v[] = { p->re, p->im, p->wn_rad_s, p->fn_hz, p->zeta, p->fd_hz,
		                     p->shape_phase_deg, p->body_energy, p->eig_residual,
		                     p->poly_residual };
		for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
			if (!isfinite(v[i]))
				return 0;
		if (isnan(p->tau_s) || (isinf(p->tau_s) && !(p->re == 0.0 && p->tau_s > 0)))
			return 0;
		if (isnan(p->shape_mag) || p->shape_mag < 0)
			return 0;
	}
	const double w[] = { m->max_eig_residual, m->max_poly_residual, m->det_rel_error,
		             m->trace_rel_error, u->fn_hz[0], u->fn_hz[1], u->body_estimate_hz,
		             u->wheel_estimate_hz };
	for (size_t i = 0; i < sizeof w / sizeof w[0]; i++)
		if (!isfinite(w[i]))
			return 0;
	return !isnan(u->shape[0]) && !isnan(u->shape[1]);
}

/* 10 x 5 x 5 x 6 x 4 = 6000 vehicles from 1e-300 to 1e300. */
Test(numeric_edges, extreme_grid_never_gives_nan_or_inf)
{
	static const double m1s[] = { 1e-300, 1e-200, 1e-100, 1e-20, 5, 45.4, 1e20, 1e100, 1e200,
		                      1e300 };
	static const double m2s[] = { 1e-200, 1e-20, 2000, 1e20, 1e200 };
	static const double ks[] = { 1e-200, 1e-20, 22000, 1e20, 1e200 };
	static const double cs[] = { 0, 1e-300, 1e-20, 1520, 1e20, 1e200 };
	static const double kts[] = { 1e-200, 1e9, 1e200, 1.7976931348623157e308 };
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	cr_assert_not_null(ws);
	int ok = 0, refused = 0;
	for (size_t a = 0; a < 10; a++)
		for (size_t b = 0; b < 5; b++)
			for (size_t c = 0; c < 5; c++)
				for (size_t d = 0; d < 6; d++)
					for (size_t e = 0; e < 4; e++) {
		qcar_vehicle v = { m1s[a], m2s[b], ks[c], cs[d], kts[e] };
		qcar_model m;
		qcar_modes modes;
		qcar_undamped u;
		qcar_status st = qcar_model_init(&m, &v);
		if (st == QCAR_OK)
			st = qcar_modes_compute(&m, &modes, ws);
		if (st == QCAR_OK)
			st = qcar_modes_undamped(&m, &u);
		if (st == QCAR_OK) {
			ok++;
			cr_expect(printable(&modes, &u), "m1 %g m2 %g K %g C %g Kt %g: not finite",
			          v.wheel_mass_kg, v.body_mass_kg, v.spring_n_m, v.damping_ns_m,
			          v.tire_n_m);
		} else {
			refused++;
			cr_expect_eq(st, QCAR_ENONFINITE, "m1 %g m2 %g K %g C %g Kt %g: status %d",
			             v.wheel_mass_kg, v.body_mass_kg, v.spring_n_m, v.damping_ns_m,
			             v.tire_n_m, (int)st);
		}
	}
	qcar_modes_workspace_free(ws);
	cr_log_info("%d computed, %d refused as not finite", ok, refused);
	cr_expect_gt(ok, 0);
	cr_expect_gt(refused, 0);
}

/* 1 if a field of the output is a NaN or an infinity as printf writes
 * them ("nan", "-nan", "inf", "-inf", any case).  Fields are separated by
 * blanks, commas and parentheses.  In a table (not CSV) the word "inf"
 * alone is allowed: it is how the table says infinite. */
static int has_nan_or_inf(const char *s)
{
	/* CSV: a header line of names and commas, no blanks. */
	size_t head = strcspn(s, "\n");
	int csv = memchr(s, ',', head) != NULL && memchr(s, ' ', head) == NULL;
	const char *p = s;
	while (*p) {
		while (*p && strchr(" ,\t\n()", *p))
			p++;
		const char *start = p;
		while (*p && !strchr(" ,\t\n()", *p))
			p++;
		size_t n = (size_t)(p - start);
		const char *w = start;
		if (n && (*w == '-' || *w == '+'))
			w++, n--;
		if (n == 3 && (strncasecmp(w, "nan", 3) == 0 ||
		               (strncasecmp(w, "inf", 3) == 0 && (csv || w != start))))
			return 1;
		if (n == 8 && strncasecmp(w, "infinity", 8) == 0)
			return 1;
	}
	return 0;
}

#define RUN(...) rl_run((const char *const[]){ "qcar", __VA_ARGS__, NULL }, NULL)

/* C = 0: zeta is exactly zero and the time constant, infinite in theory,
 * is an empty CSV field, "inf" in the table; never a huge number. */
Test(numeric_edges, undamped_says_so)
{
	run_result r = RUN("modes", "--format", "csv", "--c", "0");
	cr_assert_eq(r.status, 0, "%s", r.err);
	const char *line = strchr(r.out, '\n') + 1;
	for (int i = 0; i < 4; i++) {
		/* fields: mode,label,re,im,wn,fn,zeta,fd,tau,... */
		const char *f = line;
		for (int k = 0; k < 6; k++)
			f = strchr(f, ',') + 1;
		cr_expect_eq(strncmp(f, "0,", 2), 0, "zeta not exactly 0: %.60s", f);
		f = strchr(strchr(f, ',') + 1, ',') + 1;
		cr_expect_eq(*f, ',', "tau not empty: %.60s", f);
		cr_expect(strncmp(strchr(line, ',') + 1, "body", 4) == 0 ||
		          strncmp(strchr(line, ',') + 1, "wheel-hop", 9) == 0);
		cr_expect(strncmp(strchr(strchr(line, ',') + 1, ',') + 1, "0,", 2) == 0,
		          "pole_re not exactly 0: %.60s", line);
		line = strchr(line, '\n') + 1;
	}
	tu_free(&r);
	r = RUN("modes", "--c", "0");
	cr_assert_eq(r.status, 0);
	cr_expect_not_null(strstr(r.out, " inf\n"));
	cr_expect(!has_nan_or_inf(r.out), "%s", r.out);
	tu_free(&r);
}

/* Overdamped: four real poles, no oscillation, labels "real". */
Test(numeric_edges, overdamped_real_poles)
{
	run_result r = RUN("modes", "--format", "csv", "--c", "200000");
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect(!has_nan_or_inf(r.out), "%s", r.out);
	int real = 0;
	for (const char *p = r.out; (p = strstr(p, ",real,")); p++)
		real++;
	cr_expect_geq(real, 2, "an overdamped vehicle has real poles: %s", r.out);
	tu_free(&r);
}

/* m1 = 5 kg under m2 = 2000 kg, Kt = 1e9 N/m: the modes separate so far
 * that the classical one-mass estimates become exact to the mass ratio
 * (m1/m2 = 1/400) and K/Kt (2.2e-5): checked to 1 %. */
Test(numeric_edges, extreme_ratios)
{
	run_result r = RUN("modes", "--format", "csv", "--m1", "5", "--m2", "2000", "--kt", "1e9");
	cr_assert_eq(r.status, 0, "%s", r.err);
	cr_expect(!has_nan_or_inf(r.out), "%s", r.out);
	double k = 22000, kt = 1e9;
	double body = sqrt(k * kt / (k + kt) / 2000) / (2 * M_PI);
	double wheel = sqrt((k + kt) / 5) / (2 * M_PI);
	const char *line = strchr(r.out, '\n') + 1;
	double fn[4];
	for (int i = 0; i < 4; i++) {
		int mode;
		char label[16];
		double re, im, wn;
		cr_assert_eq(sscanf(line, "%d,%15[^,],%lf,%lf,%lf,%lf", &mode, label, &re, &im, &wn,
		                    &fn[i]), 6);
		line = strchr(line, '\n') + 1;
	}
	cr_expect(tu_close_rel(fn[0], body, 0.01), "body %g vs %g", fn[0], body);
	cr_expect(tu_close_rel(fn[2], wheel, 0.01), "wheel %g vs %g", fn[2], wheel);
	tu_free(&r);
}

/* Valid parameters whose ratios overflow: exit 1, one line saying why,
 * nothing on stdout. */
Test(numeric_edges, overflow_fails_saying_why)
{
	static const char *const rows[][8] = {
		{ "modes", "--m1", "1e-310", NULL },
		{ "modes", "--m2", "1e-300", "--k", "1e300", NULL },
		{ "modes", "--format", "csv", "--m1", "1e-300", "--c", "1e200", NULL },
	};
	for (size_t i = 0; i < 3; i++) {
		const char *argv[10] = { "qcar" };
		for (int k = 0; rows[i][k]; k++)
			argv[k + 1] = rows[i][k], argv[k + 2] = NULL;
		run_result r = rl_run(argv, NULL);
		cr_expect_eq(r.status, 1, "row %zu: %d %s", i, r.status, r.out);
		cr_expect_eq(r.out_len, 0);
		cr_expect_eq(tu_lines(r.err), 1);
		cr_expect(strstr(r.err, "double precision") != NULL, "row %zu: %s", i, r.err);
		tu_free(&r);
	}
}

/* Edge vehicles and long runs through every command: exit 0 and no NaN or
 * infinity in the output, or exit 1 with one line saying why.  A command
 * is covered by adding rows. */
Test(numeric_edges, no_nan_or_inf_reaches_any_output, .timeout = 60)
{
	static const char *const rows[][16] = {
		{ "modes", "--format", "csv", "--c", "200000", NULL },
		{ "modes", "--m1", "5", "--m2", "2000", "--kt", "1e9", NULL },
		{ "bode", "--format", "csv", "--c", "0", "--points", "2000", NULL },
		{ "bode", "--peaks", "--c", "0", NULL },
		{ "bode", "--format", "csv", "--c", "200000", "--outputs", "body,wheel,travel,tire",
		  NULL },
		{ "bode", "--format", "csv", "--m1", "5", "--m2", "2000", "--kt", "1e9", "--fmax",
		  "1e4", NULL },
		{ "bode", "--peaks", "--format", "csv", "--m1", "5", "--m2", "2000", "--kt", "1e9",
		  NULL },
		{ "bode", "--format", "csv", "--fmin", "1e-6", "--fmax", "1e9", "--points", "500",
		  "--outputs", "body,body_acc,tire", NULL },
		{ "pulse", "--format", "csv", "--duration", "20000", "--dt", "0.1", NULL },
		{ "pulse", "--format", "csv", "--c", "0", "--duration", "200", "--dt", "0.01", NULL },
		{ "pulse", "--format", "csv", "--input", "sine", "--c", "0", "--frequency",
		  "1.2539235276611322", "--duration", "50", "--dt", "0.01", NULL },
		{ "pulse", "--format", "csv", "--m1", "5", "--m2", "2000", "--kt", "1e9", NULL },
		{ "pulse", "--format", "csv", "--c", "200000", "--input", "step", NULL },
		{ "pulse", "--format", "csv", "--amplitude", "1e300", NULL },
		{ "pulse", "--format", "csv", "--amplitude", "1e-320", NULL },
		{ "fft", "--format", "csv", "--c", "0", NULL },
		{ "fft", "--format", "csv", "--c", "200000", NULL },
		{ "fft", "--format", "csv", "--m1", "5", "--m2", "2000", "--kt", "1e9", NULL },
		{ "fft", "--format", "csv", "--amplitude", "1e-300", "--window", "hann", NULL },
		{ "fft", "--format", "csv", "--amplitude", "1e300", NULL },
	};
	/* The detector itself. */
	cr_assert(has_nan_or_inf("a,b\n1,-nan\n") && has_nan_or_inf("a,b\n1,inf\n") &&
	          has_nan_or_inf("x y\n1 -inf\n") && has_nan_or_inf("x y\n(nan)\n"));
	cr_assert(!has_nan_or_inf("x y\ntau inf\n") && !has_nan_or_inf("resonance info\n"));
	int ok = 0, refused = 0;
	for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
		const char *argv[18] = { "qcar" };
		int n = 0;
		for (; rows[i][n]; n++)
			argv[n + 1] = rows[i][n];
		argv[n + 1] = NULL;
		run_result r = rl_run(argv, NULL);
		if (r.status == 0) {
			ok++;
			cr_expect(!has_nan_or_inf(r.out), "row %zu (%s): NaN or Inf in the output", i,
			          rows[i][0]);
		} else {
			refused++;
			cr_expect_eq(r.status, 1, "row %zu (%s): status %d: %s", i, rows[i][0], r.status,
			             r.err);
			cr_expect_eq(r.out_len, 0, "row %zu: stdout not empty", i);
			cr_expect_eq(tu_lines(r.err), 1, "row %zu: %s", i, r.err);
		}
		tu_free(&r);
	}
	cr_log_info("%d rows ran clean, %d failed saying why", ok, refused);
}
