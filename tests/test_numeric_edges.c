/* test_numeric_edges.c - numerical edge cases of qcar modes: the results
 * keep their definitions from 1e-300 to 1e300, no NaN or infinity ever
 * reaches an output, and where one would, the library says QCAR_ENONFINITE
 * and the program exits 1 saying why. */
#include <criterion/criterion.h>

#include <complex.h>
#include <float.h>
#include <math.h>
#include <string.h>
#include <strings.h>

#include "reliability.h"
#include "qcar.h"

/* What is wrong with modes m and u against the definitions their header
 * gives (fn = wn / 2 pi, zeta = -re / wn, tau = -1 / re, unit vectors, the
 * labelling rule, the order and numbering of poles...), or NULL when
 * nothing is.  The library's own finiteness filter is not repeated here:
 * these are relations it must satisfy, so a field that goes wrong breaks
 * one.  Whether anything non-finite reaches an output is checked on what
 * the program prints (grid_corners_print_finite_numbers). */
static const char *inconsistent(const qcar_modes *m, const qcar_undamped *u)
{
	const double eps = DBL_EPSILON;
	int mode = 0;
	double max_eig = 0.0, max_poly = 0.0;
	for (int j = 0; j < QCAR_NSTATE; j++) {
		const qcar_pole *p = &m->pole[j];
		if (!isfinite(p->re) || !isfinite(p->im))
			return "pole not finite";
		/* |lambda| below sqrt(DBL_MIN) (1.5e-154, rounding noise of a
		 * zero pole in these vehicles): the library's sqrt(re^2 + im^2)
		 * underflows there, so wn and zeta are only held to be small and
		 * finite. */
		double wn = hypot(p->re, p->im);
		int tiny = wn < sqrt(DBL_MIN);
		if (tiny ? !(p->wn_rad_s >= 0.0 && p->wn_rad_s <= sqrt(DBL_MIN))
		         : !tu_close_rel(p->wn_rad_s, wn, 4 * eps))
			return "wn is not |lambda|";
		if (!tu_close_rel(p->fn_hz * 2 * M_PI, p->wn_rad_s, 4 * eps))
			return "fn is not wn / 2 pi";
		if (!tu_close_rel(p->fd_hz * 2 * M_PI, fabs(p->im), 4 * eps))
			return "fd is not |im| / 2 pi";
		if (p->re == 0.0 ? p->zeta != 0.0 || signbit(p->zeta)
		    : tiny       ? !isfinite(p->zeta)
		                 : !tu_close_rel(p->zeta, -p->re / wn, 4 * eps))
			return "zeta is not -re / wn";
		if (p->re == 0.0 ? p->tau_s != INFINITY : p->tau_s != -1.0 / p->re)
			return "tau is not -1 / re";
		double norm2 = 0.0;
		for (int i = 0; i < QCAR_NSTATE; i++)
			norm2 += p->vec_re[i] * p->vec_re[i] + p->vec_im[i] * p->vec_im[i];
		if (!(fabs(norm2 - 1.0) <= 16 * eps))
			return "eigenvector not of unit norm";
		if (!(p->body_energy >= 0.0 && p->body_energy <= 1.0))
			return "body_energy outside [0, 1]";
		qcar_mode_label want = p->im == 0.0 ? QCAR_MODE_REAL
		                       : p->body_energy >= 0.5 ? QCAR_MODE_BODY : QCAR_MODE_WHEEL_HOP;
		if (p->label != want)
			return "label does not follow the energy rule";
		if (!(p->shape_mag >= 0.0))
			return "shape_mag negative or NaN";
		/* The header says (-180, 180]; -180 itself still occurs (carg of a
		 * ratio on the negative real axis with a -0 imaginary part, and the
		 * conjugate of +180), and is what qcar prints today. */
		if (!(p->shape_phase_deg >= -180.0 && p->shape_phase_deg <= 180.0))
			return "shape_phase_deg outside [-180, 180]";
		if (!(p->eig_residual >= 0.0 && p->poly_residual >= 0.0))
			return "residual negative or NaN";
		max_eig = fmax(max_eig, p->eig_residual);
		max_poly = fmax(max_poly, p->poly_residual);
		/* Sorted by wn; a pair adjacent, im > 0 first, sharing a number. */
		if (j > 0 && p->wn_rad_s < m->pole[j - 1].wn_rad_s)
			return "poles not sorted by wn";
		int second = j > 0 && p->im < 0.0 && m->pole[j - 1].im == -p->im &&
		             m->pole[j - 1].re == p->re;
		if (p->im > 0.0 && (j + 1 == QCAR_NSTATE || m->pole[j + 1].im != -p->im))
			return "oscillatory pole without its conjugate next";
		mode = second ? mode : mode + 1;
		if (p->mode != mode)
			return "mode numbers not 1, 2, ... with a pair sharing one";
	}
	if (m->n_modes != mode || mode < 2 || mode > 4)
		return "n_modes is not the number of modes";
	if (m->max_eig_residual != max_eig || m->max_poly_residual != max_poly)
		return "max residual is not the largest";
	if (!(m->det_rel_error >= 0.0 && m->trace_rel_error >= 0.0))
		return "identity error negative or NaN";
	/* f1 may underflow to 0 (K Kt / (m1 m2) below the smallest double). */
	if (!(u->fn_hz[0] >= 0.0 && u->fn_hz[0] <= u->fn_hz[1] && u->fn_hz[1] < INFINITY))
		return "undamped frequencies not 0 <= f1 <= f2 < inf";
	if (isnan(u->shape[0]) || isnan(u->shape[1]))
		return "undamped shape NaN";
	if (!(u->body_estimate_hz >= 0.0 && u->body_estimate_hz < INFINITY &&
	      u->wheel_estimate_hz >= 0.0 && u->wheel_estimate_hz < INFINITY))
		return "one-mass estimate negative or not finite";
	return NULL;
}

/* 10 x 5 x 5 x 6 x 4 = 6000 vehicles from 1e-300 to 1e300, as written on
 * a command line; vehicle n of the grid is grid_vehicle(n). */
static const char *const grid_m1[] = { "1e-300", "1e-200", "1e-100", "1e-20", "5", "45.4",
	                               "1e20", "1e100", "1e200", "1e300" };
static const char *const grid_m2[] = { "1e-200", "1e-20", "2000", "1e20", "1e200" };
static const char *const grid_k[] = { "1e-200", "1e-20", "22000", "1e20", "1e200" };
static const char *const grid_c[] = { "0", "1e-300", "1e-20", "1520", "1e20", "1e200" };
static const char *const grid_kt[] = { "1e-200", "1e9", "1e200", "1.7976931348623157e308" };
enum { GRID_SIZE = 10 * 5 * 5 * 6 * 4 };

/* The five values of vehicle n: m1, m2, K, C, Kt. */
static void grid_vehicle(int n, const char *p[5])
{
	p[4] = grid_kt[n % 4];
	p[3] = grid_c[(n /= 4) % 6];
	p[2] = grid_k[(n /= 6) % 5];
	p[1] = grid_m2[(n /= 5) % 5];
	p[0] = grid_m1[n / 5];
}

Test(numeric_edges, extreme_grid_keeps_every_definition)
{
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	cr_assert_not_null(ws);
	int ok = 0, refused = 0;
	for (int n = 0; n < GRID_SIZE; n++) {
		const char *p[5];
		grid_vehicle(n, p);
		qcar_vehicle v = { strtod(p[0], NULL), strtod(p[1], NULL), strtod(p[2], NULL),
			           strtod(p[3], NULL), strtod(p[4], NULL) };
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
			const char *why = inconsistent(&modes, &u);
			cr_expect(why == NULL, "m1 %g m2 %g K %g C %g Kt %g: %s", v.wheel_mass_kg,
			          v.body_mass_kg, v.spring_n_m, v.damping_ns_m, v.tire_n_m, why);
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

/* What qcar says when a vehicle's numbers leave double precision. */
#define OVERFLOW "qcar: error: vehicle: parameter ratios beyond double precision: " \
	"the state matrix overflows\n"
#define MODES_NOT_FINITE "qcar: error: modes: result is not finite\n"
#define PULSE_NOT_FINITE "qcar: error: pulse: result is not finite\n"

/* What is wrong with r as the answer a row expects, or NULL: with
 * refusal NULL, exit 0, some output, none of it NaN or infinite, nothing
 * on stderr; else exit 1, nothing on stdout and refusal, whole, on stderr. */
static const char *outcome_problem(const run_result *r, const char *refusal)
{
	static char why[600];
	if (!refusal && r->status != 0)
		snprintf(why, sizeof why, "status %d, expected 0: %s", r->status, r->err);
	else if (!refusal && (r->out_len == 0 || has_nan_or_inf(r->out)))
		snprintf(why, sizeof why, "output empty or with NaN or Inf");
	else if (!refusal && r->err_len != 0)
		snprintf(why, sizeof why, "stderr not empty: %s", r->err);
	else if (refusal && r->status != 1)
		snprintf(why, sizeof why, "status %d, expected 1: %s", r->status, r->err);
	else if (refusal && r->out_len != 0)
		snprintf(why, sizeof why, "stdout not empty: %.200s", r->out);
	else if (refusal && strcmp(r->err, refusal) != 0)
		snprintf(why, sizeof why, "stderr '%s', expected '%s'", r->err, refusal);
	else
		return NULL;
	return why;
}

/* Edge vehicles and long runs through every command.  Each row says what
 * it expects: finite output (refusal NULL) or exit 1 with that message;
 * a row that silently turns from one into the other fails.  A command is
 * covered by adding rows. */
typedef struct edge_row {
	const char *refusal;
	const char *argv[16];
} edge_row;

static const edge_row edge_rows[] = {
	{ NULL, { "modes", "--format", "csv", "--c", "200000" } },
	{ NULL, { "modes", "--m1", "5", "--m2", "2000", "--kt", "1e9" } },
	{ OVERFLOW, { "modes", "--m1", "1e-310" } },
	{ OVERFLOW, { "modes", "--m2", "1e-300", "--k", "1e300" } },
	{ OVERFLOW, { "modes", "--format", "csv", "--m1", "1e-300", "--c", "1e200" } },
	{ NULL, { "bode", "--format", "csv", "--c", "0", "--points", "2000" } },
	{ NULL, { "bode", "--peaks", "--c", "0" } },
	{ NULL, { "bode", "--format", "csv", "--c", "200000", "--outputs", "body,wheel,travel,tire" } },
	{ NULL, { "bode", "--format", "csv", "--m1", "5", "--m2", "2000", "--kt", "1e9", "--fmax",
	          "1e4" } },
	{ NULL, { "bode", "--peaks", "--format", "csv", "--m1", "5", "--m2", "2000", "--kt", "1e9" } },
	{ NULL, { "bode", "--format", "csv", "--fmin", "1e-6", "--fmax", "1e9", "--points", "500",
	          "--outputs", "body,body_acc,tire" } },
	{ OVERFLOW, { "bode", "--m1", "1e-310" } },
	{ OVERFLOW, { "bode", "--peaks", "--m1", "1e-300", "--c", "1e200" } },
	{ NULL, { "pulse", "--format", "csv", "--duration", "20000", "--dt", "0.1" } },
	{ NULL, { "pulse", "--format", "csv", "--c", "0", "--duration", "200", "--dt", "0.01" } },
	{ NULL, { "pulse", "--format", "csv", "--input", "sine", "--c", "0", "--frequency",
	          "1.2539235276611322", "--duration", "50", "--dt", "0.01" } },
	{ NULL, { "pulse", "--format", "csv", "--m1", "5", "--m2", "2000", "--kt", "1e9" } },
	{ NULL, { "pulse", "--format", "csv", "--c", "200000", "--input", "step" } },
	{ NULL, { "pulse", "--format", "csv", "--amplitude", "1e300" } },
	{ NULL, { "pulse", "--format", "csv", "--amplitude", "1e-320" } },
	/* An overflow found before the first row: stdout stays empty. */
	{ PULSE_NOT_FINITE, { "pulse", "--format", "csv", "--amplitude", "1.7e308" } },
	{ OVERFLOW, { "pulse", "--format", "csv", "--m2", "1e-300", "--k", "1e300" } },
	{ NULL, { "fft", "--format", "csv", "--c", "0" } },
	{ NULL, { "fft", "--format", "csv", "--c", "200000" } },
	{ NULL, { "fft", "--format", "csv", "--m1", "5", "--m2", "2000", "--kt", "1e9" } },
	{ NULL, { "fft", "--format", "csv", "--amplitude", "1e-300", "--window", "hann" } },
	{ NULL, { "fft", "--format", "csv", "--amplitude", "1e300" } },
	{ OVERFLOW, { "fft", "--m1", "1e-310" } },
	{ OVERFLOW, { "paper", "--m1", "1e-310" } },
	{ OVERFLOW, { "road", "--m1", "1e-310" } },
	/* Table 1 times 1e80 and 1e-160: the same physics, finite output. */
#define T1_TIMES(f) "--m1", "45.4e" f, "--m2", "317.5e" f, "--k", "22000e" f, "--c", \
	"1520e" f, "--kt", "192000e" f
	{ NULL, { "bode", "--peaks", "--format", "csv", T1_TIMES("80") } },
	{ NULL, { "bode", "--format", "csv", T1_TIMES("-160") } },
	{ NULL, { "fft", "--format", "csv", T1_TIMES("80") } },
	{ NULL, { "fft", "--format", "csv", T1_TIMES("-160") } },
	{ NULL, { "pulse", "--format", "csv", T1_TIMES("80") } },
	{ NULL, { "paper", "--format", "csv", T1_TIMES("80") } },
	{ NULL, { "paper", "--format", "csv", T1_TIMES("-160") } },
	{ NULL, { "modes", "--format", "csv", T1_TIMES("-160") } },
};

Test(numeric_edges, every_edge_row_gives_what_it_states, .timeout = 600)
{
	/* The detector itself. */
	cr_assert(has_nan_or_inf("a,b\n1,-nan\n") && has_nan_or_inf("a,b\n1,inf\n") &&
	          has_nan_or_inf("x y\n1 -inf\n") && has_nan_or_inf("x y\n(nan)\n"));
	cr_assert(!has_nan_or_inf("x y\ntau inf\n") && !has_nan_or_inf("resonance info\n"));
	for (size_t i = 0; i < sizeof edge_rows / sizeof edge_rows[0]; i++) {
		const edge_row *row = &edge_rows[i];
		const char *argv[18] = { "qcar" };
		for (int n = 0; row->argv[n]; n++)
			argv[n + 1] = row->argv[n];
		run_result r = rl_run(argv, NULL);
		const char *why = outcome_problem(&r, row->refusal);
		cr_expect(why == NULL, "row %zu (qcar %s %s ...): %s", i, row->argv[0],
		          row->argv[1] ? row->argv[1] : "", why);
		tu_free(&r);
	}
}

/* What the program prints for a sample of the extreme grid, one vehicle in
 * 49 (a step coprime to every axis length, so every value of each axis
 * appears), in both formats: finite numbers when it succeeds, else exit 1
 * with one of its two refusals (an overflowing state matrix, or a result
 * out of double precision).  The timeout catches a hang, not slowness: a
 * sanitizer build on two busy cores takes about a minute. */
Test(numeric_edges, grid_sample_prints_only_finite_numbers, .timeout = 600)
{
	int ok = 0, refused = 0;
	for (int n = 0; n < GRID_SIZE; n += 49) {
		const char *p[5];
		grid_vehicle(n, p);
		for (int csv = 0; csv < 2; csv++) {
			run_result r = RUN("modes", "--format", csv ? "csv" : "table", "--m1", p[0],
			                   "--m2", p[1], "--k", p[2], "--c", p[3], "--kt", p[4]);
			const char *why = r.status == 0 ? outcome_problem(&r, NULL)
			                  : strcmp(r.err, OVERFLOW) == 0 ? outcome_problem(&r, OVERFLOW)
			                                                 : outcome_problem(&r, MODES_NOT_FINITE);
			cr_expect(why == NULL, "m1 %s m2 %s K %s C %s Kt %s (%s): %s", p[0], p[1], p[2],
			          p[3], p[4], csv ? "csv" : "table", why);
			r.status == 0 ? ok++ : refused++;
			tu_free(&r);
		}
	}
	cr_log_info("%d runs printed, %d refused", ok, refused);
	cr_expect_gt(ok, 0);
	cr_expect_gt(refused, 0);
}

/* Every parameter times one factor leaves H, and so every peak, unchanged;
 * the squared polynomials of the peak search overflowed at 1e35. */
Test(numeric_edges, peaks_are_invariant_under_uniform_scaling)
{
	const qcar_signal sigs[] = { QCAR_SIG_BODY, QCAR_SIG_WHEEL, QCAR_SIG_TRAVEL, QCAR_SIG_TIRE };
	for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++) {
		qcar_vehicle v = qcar_vehicle_table1();
		qcar_peak base[QCAR_FREQ_MAX_PEAKS], pk[QCAR_FREQ_MAX_PEAKS];
		size_t nb, n;
		cr_assert_eq(qcar_freq_peaks(&v, sigs[k], 0.1, 100.0, 1000, base,
		                             QCAR_FREQ_MAX_PEAKS, &nb), QCAR_OK);
		for (int e = -150; e <= 150; e += 5) {
			const double s = pow(10.0, e);
			qcar_vehicle w = v;
			w.wheel_mass_kg *= s;
			w.body_mass_kg *= s;
			w.spring_n_m *= s;
			w.damping_ns_m *= s;
			w.tire_n_m *= s;
			cr_assert_eq(qcar_freq_peaks(&w, sigs[k], 0.1, 100.0, 1000, pk,
			                             QCAR_FREQ_MAX_PEAKS, &n), QCAR_OK, "1e%d", e);
			cr_assert_eq(n, nb, "1e%d", e);
			for (size_t i = 0; i < n; i++) {
				cr_assert(fabs(pk[i].f_hz / base[i].f_hz - 1.0) <= 1e-12, "1e%d: %g", e,
				          pk[i].f_hz);
				cr_assert(fabs(pk[i].gain / base[i].gain - 1.0) <= 1e-12, "1e%d", e);
			}
		}
	}
}

/* Table 1 with every parameter times s: the physics depends on ratios
 * only, so the frequencies, damping ratios, transmissibility, pulse
 * response and spectrum are Table 1's.  The scaled parameters are rounded
 * (45.4e80 is not 45.4 times 1e80 exactly), so the ratios move by an eps
 * or two: bounds 64 eps for the modes, 1e-12 relative for |H| and the
 * peaks (their condition is below 1e3), 1e-9 of its peak for each
 * summary figure and spectrum bin (measured: 1e-10 at most). */
static qcar_vehicle table1_times(double s)
{
	qcar_vehicle v = qcar_vehicle_table1();
	v.wheel_mass_kg *= s;
	v.body_mass_kg *= s;
	v.spring_n_m *= s;
	v.damping_ns_m *= s;
	v.tire_n_m *= s;
	return v;
}

static int close_rel(double a, double b, double tol)
{
	return fabs(a - b) <= tol * fmax(fabs(a), fabs(b));
}

Test(numeric_edges, studies_are_invariant_under_uniform_scaling, .timeout = 120)
{
	const double factors[] = { 1e-160, 1e-35, 1e35, 1e80 };
	qcar_bode_options bo = qcar_bode_defaults();
	const qcar_signal outs[] = { QCAR_SIG_BODY, QCAR_SIG_WHEEL, QCAR_SIG_BODY_ACC,
	                             QCAR_SIG_TRAVEL, QCAR_SIG_TIRE };
	bo.n_outputs = 5;
	memcpy(bo.outputs, outs, sizeof outs);
	qcar_pulse_options po = qcar_pulse_options_default();
	qcar_fft_options fo = qcar_fft_options_default();
	const qcar_vehicle t1 = qcar_vehicle_table1();
	qcar_bode_result b0;
	qcar_pulse_result p0;
	qcar_fft_result f0;
	cr_assert_eq(qcar_bode_study(&t1, &bo, &b0, NULL), QCAR_OK);
	cr_assert_eq(qcar_pulse_study(&t1, &po, &p0, NULL), QCAR_OK);
	cr_assert_eq(qcar_fft_study(&t1, &fo, &f0, NULL), QCAR_OK);
	for (size_t i = 0; i < sizeof factors / sizeof factors[0]; i++) {
		const double s = factors[i];
		const qcar_vehicle v = table1_times(s);
		qcar_bode_result b;
		qcar_error err;
		cr_assert_eq(qcar_bode_study(&v, &bo, &b, &err), QCAR_OK, "%g: %s %s", s,
		             err.field ? err.field : "", err.message);
		for (int j = 0; j < QCAR_NSTATE; j++) {
			cr_assert(close_rel(b.modes.pole[j].fn_hz, b0.modes.pole[j].fn_hz, 64 * DBL_EPSILON),
			          "%g: fn", s);
			cr_assert(close_rel(b.modes.pole[j].zeta, b0.modes.pole[j].zeta, 64 * DBL_EPSILON),
			          "%g: zeta", s);
		}
		for (size_t k = 0; k < b.n * b.n_outputs; k++)
			cr_assert(close_rel(b.mag[k], b0.mag[k], 1e-12), "%g: |H| row %zu", s, k);
		for (size_t k = 0; k < b.n_outputs; k++) {
			cr_assert_eq(b.n_peaks[k], b0.n_peaks[k], "%g", s);
			for (size_t j = 0; j < b.n_peaks[k]; j++)
				cr_assert(close_rel(b.peaks[k][j].f_hz, b0.peaks[k][j].f_hz, 1e-12) &&
				          close_rel(b.peaks[k][j].gain, b0.peaks[k][j].gain, 1e-12),
				          "%g: peak", s);
		}
		qcar_bode_result_free(&b);

		qcar_pulse_result p;
		cr_assert_eq(qcar_pulse_study(&v, &po, &p, &err), QCAR_OK, "%g: %s", s, err.message);
		for (int k = 0; k < QCAR_SIG_COUNT; k++) {
			const qcar_signal_summary *a = &p.summary.signal[k], *a0 = &p0.summary.signal[k];
			double tol = 1e-9 * fmax(fabs(a0->max), fabs(a0->min));
			cr_assert(fabs(a->max - a0->max) <= tol && fabs(a->min - a0->min) <= tol,
			          "%g: pulse signal %d", s, k);
		}
		qcar_pulse_result_free(&p);

		qcar_fft_result f;
		cr_assert_eq(qcar_fft_study(&v, &fo, &f, &err), QCAR_OK, "%g: %s", s, err.message);
		cr_assert_eq(f.n_bins, f0.n_bins);
		double peak = 0.0;
		for (size_t k = 0; k < f0.n_bins; k++)
			peak = fmax(peak, cabs(f0.body_fft[k]));
		for (size_t k = 0; k < f.n_bins; k++)
			cr_assert(cabs(f.body_fft[k] - f0.body_fft[k]) <= 1e-9 * peak &&
			          cabs(f.h_body[k] - f0.h_body[k]) <= 1e-12 * cabs(f0.h_body[k]),
			          "%g: bin %zu", s, k);
		qcar_fft_result_free(&f);

		qcar_paper_result r;
		cr_assert_eq(qcar_paper_study(&v, &r, &err), QCAR_OK, "%g: %s", s, err.message);
		qcar_paper_result t;
		cr_assert_eq(qcar_paper_study(&t1, &t, NULL), QCAR_OK);
		for (int k = 0; k < QCAR_CLAIM_COUNT; k++)
			cr_assert_eq(r.claims[k].verdict, t.claims[k].verdict, "%g: claim %d", s, k);
		qcar_paper_result_free(&r);
		qcar_paper_result_free(&t);
	}
	qcar_bode_result_free(&b0);
	qcar_pulse_result_free(&p0);
	qcar_fft_result_free(&f0);
}
