/* cmd_pulse.c - `qcar pulse`: the time response to a road input, exact,
 * with two independent cross-checks and the summary the paper discusses. */
#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* At most this many rows go to the plot; longer runs are thinned evenly. */
#define PULSE_PLOT_ROWS 200000
/* Largest --input-file accepted, rows; and the longest line, bytes. */
#define PULSE_FILE_MAX_ROWS 100000000L
#define PULSE_FILE_MAX_LINE 4096

enum {
	OPT_INPUT = 1, OPT_AMPLITUDE, OPT_WIDTH, OPT_START, OPT_DURATION, OPT_DT, OPT_FREQUENCY,
	OPT_INPUT_FILE, OPT_EXTRA, OPT_NO_CHECK, OPT_COUNT
};

static const cli_option pulse_options[] = {
	{ "input", "KIND", "road input: step, pulse, bump or sine; default pulse", OPT_INPUT },
	{ "amplitude", "M", "height of step or pulse, peak of bump or sine, default 0.8",
	  OPT_AMPLITUDE },
	{ "width", "S", "pulse width or bump length, default 1", OPT_WIDTH },
	{ "start", "S", "time the input begins, default 1", OPT_START },
	{ "duration", "S", "simulated time, default 5 (the file's span with --input-file)",
	  OPT_DURATION },
	{ "dt", "S", "time step, default 0.001", OPT_DT },
	{ "frequency", "HZ", "frequency of --input sine, default 1", OPT_FREQUENCY },
	{ "input-file", "FILE", "road profile as CSV rows t,q (s, m), uniformly spaced from t = 0",
	  OPT_INPUT_FILE },
	{ "extra", "LIST", "further columns: travel, tire (comma-separated)", OPT_EXTRA },
	{ "no-check", NULL, "skip the modal and Dormand-Prince cross-checks", OPT_NO_CHECK },
	{ NULL, NULL, NULL, 0 },
};

static const cli_command pulse_command = {
	"pulse", "time response to a road pulse, step, bump, sine or profile",
	"Simulates equation (1) for a road input q(t), by default the paper's pulse of\n"
	"0.8 m from t = 1 s to 2 s over 5 s.  The run is exact to rounding: each time\n"
	"step applies the matrix exponential of the model (zero-order hold for step and\n"
	"pulse, a sinusoidal hold for bump and sine, first-order hold for profiles,\n"
	"which are read as linear between samples).  Samples at t = 0, dt, 2 dt, ...\n"
	"up to and including duration; at most 10^9 steps.  CSV columns: t, q, wheel,\n"
	"body, wheel_vel, body_vel, wheel_acc, body_acc (m, m/s, m/s^2), then the\n"
	"--extra ones.  The table gives the summary (peaks, overshoot, settling into a\n"
	"band of 2 % of the amplitude, extrema after the input ends, velocity levels)\n"
	"and the largest differences from the analytic modal solution and from an\n"
	"adaptive Dormand-Prince 5(4) integrator.",
	pulse_options, NULL,   /* on_option is set in cmd_pulse */
};

typedef struct pulse_args {
	qcar_input input;
	double duration, dt;
	const char *text[OPT_COUNT];   /* option values as typed, for messages */
	int given[OPT_COUNT];
	const char *input_file;
	int extra[QCAR_SIG_COUNT];
	int n_extra;
	int no_check;
} pulse_args;

static const qcar_signal base_columns[] = {
	QCAR_SIG_WHEEL, QCAR_SIG_BODY, QCAR_SIG_WHEEL_VEL, QCAR_SIG_BODY_VEL,
	QCAR_SIG_WHEEL_ACC, QCAR_SIG_BODY_ACC,
};
enum { N_BASE = sizeof base_columns / sizeof base_columns[0] };

static const char *unit_of(int s)
{
	switch (s) {
	case QCAR_SIG_WHEEL_VEL: case QCAR_SIG_BODY_VEL: return "m/s";
	case QCAR_SIG_WHEEL_ACC: case QCAR_SIG_BODY_ACC: return "m/s^2";
	default: return "m";
	}
}

static int parse_extra(pulse_args *a, const char *opt, const char *value)
{
	char buf[256];
	if (strlen(value) >= sizeof buf || !*value)
		return cli_error(CLI_USAGE, opt, "expected a list like travel,tire, got '%s'", value);
	strcpy(buf, value);
	a->n_extra = 0;
	for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok;
	     tok = strtok_r(NULL, ",", &save)) {
		qcar_signal s;
		if (qcar_signal_from_name(tok, &s) != QCAR_OK)
			return cli_error(CLI_USAGE, opt, "unknown signal '%s' (travel, tire)", tok);
		int dup = 0;
		for (int i = 0; i < N_BASE; i++)
			dup |= base_columns[i] == s;
		for (int i = 0; i < a->n_extra; i++)
			dup |= a->extra[i] == (int)s;
		if (dup)
			return cli_error(CLI_USAGE, opt, "signal '%s' is already a column", tok);
		a->extra[a->n_extra++] = (int)s;
	}
	return CLI_OK;
}

static int on_option(void *ctx, const cli_option *opt, const char *value)
{
	pulse_args *a = ctx;
	char where[32];
	snprintf(where, sizeof where, "--%s", opt->name);
	a->text[opt->id] = value;
	a->given[opt->id] = 1;
	switch (opt->id) {
	case OPT_INPUT: {
		qcar_input_kind k;
		if (qcar_input_kind_from_name(value, &k) != QCAR_OK || k == QCAR_INPUT_SAMPLES)
			return cli_error(CLI_USAGE, where,
			                 "expected step, pulse, bump or sine, got '%s'", value);
		a->input.kind = k;
		return CLI_OK;
	}
	case OPT_AMPLITUDE: return cli_number(where, value, &a->input.amplitude_m);
	case OPT_WIDTH:     return cli_positive(where, value, &a->input.width_s);
	case OPT_START:     return cli_nonnegative(where, value, &a->input.start_s);
	case OPT_DURATION:  return cli_positive(where, value, &a->duration);
	case OPT_DT:        return cli_positive(where, value, &a->dt);
	case OPT_FREQUENCY: return cli_positive(where, value, &a->input.frequency_hz);
	case OPT_INPUT_FILE:
		if (!*value)
			return cli_error(CLI_USAGE, where, "empty file name");
		a->input_file = value;
		return CLI_OK;
	case OPT_EXTRA:     return parse_extra(a, where, value);
	case OPT_NO_CHECK:  a->no_check = 1; return CLI_OK;
	}
	return cli_error(CLI_USAGE, where, "unexpected option");
}

/* ---- --input-file ---------------------------------------------------- */

typedef struct profile {
	double *q;
	size_t n;
	double dt;
} profile;

static int file_error(const char *path, long line, const char *fmt, const char *what)
{
	char where[512];
	if (line > 0)
		snprintf(where, sizeof where, "%s:%ld", path, line);
	else
		snprintf(where, sizeof where, "%s", path);
	return cli_error(CLI_USAGE, where, fmt, what);
}

/* Reads rows "t,q"; a first line that is not numbers is a header, lines
 * starting with '#' and blank lines are skipped.  Times must run from 0
 * with one spacing (to 1e-6 of it). */
static int read_profile(const char *path, profile *pr)
{
	memset(pr, 0, sizeof *pr);
	/* O_NONBLOCK: a FIFO or device named by mistake must not hang the
	 * open; only a regular file is read. */
	int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
	if (fd < 0)
		return file_error(path, 0, "cannot open: %s", strerror(errno));
	struct stat sb;
	if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
		close(fd);
		return file_error(path, 0, "not a regular file%s", "");
	}
	FILE *f = fdopen(fd, "r");
	if (!f) {
		close(fd);
		return file_error(path, 0, "cannot open: %s", strerror(errno));
	}
	char line[PULSE_FILE_MAX_LINE + 2];
	size_t cap = 0, n = 0;
	double *t = NULL, *q = NULL;
	long lineno = 0;
	int rc = CLI_OK, data_seen = 0;
	long before = ftell(f);
	while (fgets(line, sizeof line, f)) {
		lineno++;
		size_t len = strlen(line);
		/* fgets reads up to a newline; fewer bytes before the first NUL
		 * than it consumed means the line holds a NUL byte. */
		long after = ftell(f);
		if (before >= 0 && after >= 0 && (size_t)(after - before) != len) {
			rc = file_error(path, lineno, "NUL byte in the line%s", "");
			break;
		}
		before = after;
		if (len == sizeof line - 1 && line[len - 1] != '\n') {
			rc = file_error(path, lineno, "line longer than %s bytes", "4096");
			break;
		}
		line[strcspn(line, "\r\n")] = '\0';
		if (!line[0] || line[0] == '#')
			continue;
		char *comma = strchr(line, ',');
		double tv, qv;
		int ok = comma && !strchr(comma + 1, ',');
		if (ok) {
			*comma = '\0';
			ok = qcar_number_parse(line, &tv) == QCAR_OK &&
			     qcar_number_parse(comma + 1, &qv) == QCAR_OK;
			*comma = ',';
		}
		if (!ok) {
			if (!data_seen && n == 0 && lineno == 1)
				continue;   /* a header */
			rc = file_error(path, lineno, "expected two numbers t,q, got '%s'", line);
			break;
		}
		data_seen = 1;
		if ((long)n >= PULSE_FILE_MAX_ROWS) {
			rc = file_error(path, lineno, "more than %s rows", "10^8");
			break;
		}
		if (n == cap) {
			cap = cap ? 2 * cap : 1024;
			double *nt = realloc(t, cap * sizeof *t), *nq = nt ? realloc(q, cap * sizeof *q)
			                                                  : NULL;
			if (nt)
				t = nt;
			if (!nt || !nq) {
				rc = cli_error(CLI_RUNTIME, path, "out of memory");
				break;
			}
			q = nq;
		}
		/* Times from 0 with the spacing of the first two, to 1e-6 of it. */
		if (n == 0 && tv != 0.0) {
			rc = file_error(path, lineno, "first time must be 0, got '%s'", line);
			break;
		}
		if (n == 1 && !(tv > 0.0)) {
			rc = file_error(path, lineno, "times must increase, got '%s'", line);
			break;
		}
		if (n >= 2 && fabs(tv - (double)n * t[1]) > 1e-6 * t[1]) {
			char v[96];
			snprintf(v, sizeof v, "t = %.10g where %.10g was expected", tv, (double)n * t[1]);
			rc = file_error(path, lineno, "times are not uniformly spaced: %s", v);
			break;
		}
		t[n] = tv;
		q[n] = qv;
		n++;
	}
	if (rc == CLI_OK && ferror(f))
		rc = file_error(path, 0, "read error%s", "");
	fclose(f);
	if (rc == CLI_OK && n < 2)
		rc = file_error(path, 0, "needs at least two rows t,q%s", "");
	double h = rc == CLI_OK ? t[1] : 0.0;
	free(t);
	if (rc != CLI_OK) {
		free(q);
		return rc;
	}
	pr->q = q;
	pr->n = n;
	pr->dt = h;
	return CLI_OK;
}

/* ---- Checks that name the option ------------------------------------- */

static int plan_error(const pulse_args *a, qcar_status st, const char *field)
{
	const qcar_input *in = &a->input;
	char msg[256];
	if (!field)
		return cli_status_error(st, "pulse");
	if (strcmp(field, "dt") == 0) {
		snprintf(msg, sizeof msg, "must not exceed the duration %g s", a->duration);
		return cli_error(CLI_USAGE, "--dt", "%s, got '%s'", msg,
		                 a->text[OPT_DT] ? a->text[OPT_DT] : "0.001");
	}
	if (strcmp(field, "duration") == 0)
		return cli_error(CLI_USAGE, a->input_file && !a->given[OPT_DURATION] ? a->input_file
		                                                                      : "--duration",
		                 "%.6g s at dt %.6g s is %.4g steps, more than the limit of 10^9",
		                 a->duration, a->dt, a->duration / a->dt);
	if (strcmp(field, "start") == 0)
		return cli_error(CLI_USAGE, "--start",
		                 "the input must start inside the window [0, %g) s, got '%s'",
		                 a->duration, a->text[OPT_START] ? a->text[OPT_START] : "1");
	if (strcmp(field, "width") == 0 && in->width_s < 2.0 * a->dt)
		return cli_error(CLI_USAGE, "--width", "a bump needs at least 2 dt = %g s, got '%s'",
		                 2.0 * a->dt, a->text[OPT_WIDTH]);
	if (strcmp(field, "width") == 0)
		return cli_error(CLI_USAGE, "--width",
		                 "the %s from %g s to %g s ends after the duration %g s",
		                 qcar_input_kind_name(in->kind), in->start_s,
		                 in->start_s + in->width_s, a->duration);
	if (strcmp(field, "frequency") == 0)
		return cli_error(CLI_USAGE, "--frequency",
		                 "must be below the Nyquist frequency 1/(2 dt) = %g Hz, got '%s'",
		                 0.5 / a->dt, a->text[OPT_FREQUENCY]);
	if (strcmp(field, "samples") == 0)
		return cli_error(CLI_USAGE, a->input_file ? a->input_file : "--input-file",
		                 "%s", a->given[OPT_DURATION]
		                           ? "shorter than --duration"
		                           : "a value is not finite");
	return cli_error(CLI_USAGE, field, "%s", qcar_strerror(st));
}

/* Options that mean nothing for the chosen input. */
static int check_combination(const pulse_args *a)
{
	static const int shaped[] = { OPT_INPUT, OPT_AMPLITUDE, OPT_WIDTH, OPT_START,
	                              OPT_FREQUENCY, OPT_DT };
	static const char *const names[] = { "--input", "--amplitude", "--width", "--start",
	                                     "--frequency", "--dt" };
	if (a->input_file) {
		for (int i = 0; i < 6; i++)
			if (a->given[shaped[i]])
				return cli_error(CLI_USAGE, names[i], "'%s' not with --input-file (the "
				                 "file gives q, its spacing dt)", a->text[shaped[i]]);
		return CLI_OK;
	}
	qcar_input_kind k = a->input.kind;
	if (a->given[OPT_FREQUENCY] && k != QCAR_INPUT_SINE)
		return cli_error(CLI_USAGE, "--frequency", "applies to --input sine only, got '%s'",
		                 a->text[OPT_FREQUENCY]);
	if (a->given[OPT_WIDTH] && k != QCAR_INPUT_PULSE && k != QCAR_INPUT_BUMP)
		return cli_error(CLI_USAGE, "--width", "applies to --input pulse and bump only, got '%s'",
		                 a->text[OPT_WIDTH]);
	return CLI_OK;
}

/* ---- Output ------------------------------------------------------------ */

typedef struct writer {
	FILE *f;
	const pulse_args *args;
	double dt;
	size_t every;       /* write rows k with k % every == 0 (and the last) */
	size_t last;
	int plot;           /* the plot's columns only */
} writer;

static int csv_header(FILE *f, const pulse_args *a, int plot)
{
	fputs("t,q", f);
	for (int i = 0; i < (plot ? 4 : N_BASE); i++)
		fprintf(f, ",%s", qcar_signal_name(base_columns[i]));
	for (int i = 0; !plot && i < a->n_extra; i++)
		fprintf(f, ",%s", qcar_signal_name((qcar_signal)a->extra[i]));
	fputc('\n', f);
	return CLI_OK;
}

static qcar_status csv_sink(void *ctx, size_t k0, size_t count, const double *q,
                            const double *y)
{
	writer *w = ctx;
	const int ncol = w->plot ? 4 : N_BASE;
	for (size_t i = 0; i < count; i++) {
		size_t k = k0 + i;
		if (k % w->every != 0 && k != w->last)
			continue;
		const double *row = y + i * QCAR_SIG_COUNT;
		if (!isfinite(q[i]))
			return QCAR_ENONFINITE;
		for (int s = 0; s < QCAR_SIG_COUNT; s++)
			if (!isfinite(row[s]))
				return QCAR_ENONFINITE;
		cli_csv_number(w->f, (double)k * w->dt);
		fputc(',', w->f);
		cli_csv_number(w->f, q[i]);
		for (int c = 0; c < ncol; c++) {
			fputc(',', w->f);
			cli_csv_number(w->f, row[base_columns[c]]);
		}
		for (int c = 0; !w->plot && c < w->args->n_extra; c++) {
			fputc(',', w->f);
			cli_csv_number(w->f, row[w->args->extra[c]]);
		}
		fputc('\n', w->f);
	}
	return ferror(w->f) ? QCAR_EIO : QCAR_OK;
}

typedef struct plot_data {
	const qcar_sim_plan *plan;
	const pulse_args *args;
} plot_data;

static int write_plot_csv(FILE *f, const void *vdata)
{
	const plot_data *pd = vdata;
	size_t n = qcar_sim_plan_samples(pd->plan);
	writer w = { f, pd->args, pd->plan->dt_s, (n + PULSE_PLOT_ROWS - 1) / PULSE_PLOT_ROWS,
	             pd->plan->steps, 1 };
	csv_header(f, pd->args, 1);
	qcar_status st = qcar_sim_plan_stream(pd->plan, csv_sink, &w);
	if (st != QCAR_OK)
		return cli_status_error(st, "--plot");
	return CLI_OK;
}

static void describe_input(FILE *f, const qcar_sim_plan *p, const pulse_args *a)
{
	const qcar_input *in = &p->input;
	switch (in->kind) {
	case QCAR_INPUT_STEP:
		fprintf(f, "step of %g m at %g s", in->amplitude_m, in->start_s);
		break;
	case QCAR_INPUT_PULSE:
		fprintf(f, "pulse of %g m from %g s to %g s", in->amplitude_m, in->start_s,
		        in->start_s + in->width_s);
		break;
	case QCAR_INPUT_BUMP:
		fprintf(f, "half-sine bump of %g m from %g s to %g s", in->amplitude_m, in->start_s,
		        in->start_s + in->width_s);
		break;
	case QCAR_INPUT_SINE:
		fprintf(f, "sine of %g m at %g Hz from %g s", in->amplitude_m, in->frequency_hz,
		        in->start_s);
		break;
	case QCAR_INPUT_SAMPLES:
		fprintf(f, "profile %s (%zu samples, linear between them)", a->input_file,
		        in->n_samples);
		break;
	}
}

static void write_check(FILE *f, const char *what, const qcar_sim_check *c)
{
	fprintf(f, "  %s\n    largest difference: wheel %.2e m, body %.2e m; worst relative to "
	           "the signal's peak %.2e (%s)\n",
	        what, c->max_diff[QCAR_SIG_WHEEL], c->max_diff[QCAR_SIG_BODY], c->max_rel_diff,
	        qcar_signal_name((qcar_signal)c->worst_signal));
}

static void write_table(FILE *f, const qcar_vehicle *v, const qcar_sim_plan *p,
                        const pulse_args *a, const qcar_sim_summary *sm, int checked,
                        qcar_status modal_st, const qcar_sim_check *modal,
                        const qcar_sim_check *dp)
{
	int cols[QCAR_SIG_COUNT], ncols = 0;
	for (int i = 0; i < N_BASE; i++)
		cols[ncols++] = (int)base_columns[i];
	for (int i = 0; i < a->n_extra; i++)
		cols[ncols++] = a->extra[i];

	fprintf(f, "input: ");
	describe_input(f, p, a);
	fprintf(f, "\nrun: 0 to %.10g s at dt %.10g s, %zu samples; exact %s discretisation "
	           "(Pade degree %d, %d squarings)\n",
	        (double)p->steps * p->dt_s, p->dt_s, qcar_sim_plan_samples(p),
	        p->disc.hold == QCAR_HOLD_ZERO    ? "zero-order-hold"
	        : p->disc.hold == QCAR_HOLD_FIRST ? "first-order-hold"
	                                          : "sinusoidal-hold",
	        p->disc.expm.degree, p->disc.expm.squarings);
	fprintf(f, "vehicle: m1 %g kg, m2 %g kg, K %g N/m, C %g N s/m, Kt %g N/m\n\n",
	        v->wheel_mass_kg, v->body_mass_kg, v->spring_n_m, v->damping_ns_m, v->tire_n_m);

	fprintf(f, "signal     unit    peak         at (s)   min          at (s)   max          "
	           "at (s)   rms\n");
	for (int c = 0; c < ncols; c++) {
		const qcar_signal_summary *g = &sm->signal[cols[c]];
		fprintf(f, "%-10s %-7s %-12.6g %-8.4f %-12.6g %-8.4f %-12.6g %-8.4f %.6g\n",
		        qcar_signal_name((qcar_signal)cols[c]), unit_of(cols[c]), g->peak,
		        g->peak_time_s, g->min, g->min_time_s, g->max, g->max_time_s, g->rms);
	}

	const double amp = fabs(p->input.amplitude_m);
	if (amp > 0.0) {
		const qcar_signal_summary *w = &sm->signal[QCAR_SIG_WHEEL], *b = &sm->signal[QCAR_SIG_BODY];
		fprintf(f, "\npeak over the amplitude %g m: wheel %.4f (overshoot %+.2f %%), "
		           "body %.4f (overshoot %+.2f %%)\n",
		        amp, w->peak_ratio, 100.0 * w->overshoot, b->peak_ratio, 100.0 * b->overshoot);
	}
	if (sm->input_ends) {
		fprintf(f, "\nafter the input ends at %.6g s (band: %g %% of the amplitude for "
		           "displacements, %g %% of the signal's peak otherwise):\n",
		        sm->input_end_s, 100.0 * QCAR_SETTLE_FRACTION, 100.0 * QCAR_SETTLE_FRACTION);
		fprintf(f, "signal     final        band         settled at (s)  extrema  "
		           "outside band\n");
		for (int c = 0; c < ncols; c++) {
			const qcar_signal_summary *g = &sm->signal[cols[c]];
			char when[32];
			if (g->settled)
				snprintf(when, sizeof when, "%.4f", g->settle_time_s);
			else
				snprintf(when, sizeof when, "not by %.4g", g->settle_time_s);
			fprintf(f, "%-10s %-12.6g %-12.6g %-15s %-8d %d\n",
			        qcar_signal_name((qcar_signal)cols[c]), g->final_value, g->settle_band,
			        when, g->extrema, g->extrema_outside_band);
		}
		const qcar_signal_summary *b = &sm->signal[QCAR_SIG_BODY];
		int shown = b->extrema < QCAR_SUMMARY_EXTREMA ? b->extrema : QCAR_SUMMARY_EXTREMA;
		if (shown > 0) {
			fprintf(f, "body extrema after the end (s: m):");
			for (int i = 0; i < shown && i < 12; i++)
				fprintf(f, "%s %.3f: %.4g", i ? "," : "", b->extremum_time_s[i],
				        b->extremum_value[i]);
			fprintf(f, "%s\n", shown > 12 ? ", ..." : "");
		}
	}
	if (amp > 0.0 && p->input.kind != QCAR_INPUT_STEP)
		fprintf(f, "\nfollowing the road while the input acts, RMS of (z - q)/|a|: "
		           "wheel %.4f, body %.4f\n", sm->wheel_follow_rms, sm->body_follow_rms);
	const qcar_signal_summary *wv = &sm->signal[QCAR_SIG_WHEEL_VEL];
	const qcar_signal_summary *bv = &sm->signal[QCAR_SIG_BODY_VEL];
	fprintf(f, "velocities: wheel peak %.4g m/s, RMS %.4g m/s; body peak %.4g m/s, "
	           "RMS %.4g m/s; wheel/body: peak %.3f, RMS %.3f\n",
	        fabs(wv->peak), wv->rms, fabs(bv->peak), bv->rms, sm->vel_peak_ratio,
	        sm->vel_rms_ratio);

	if (!checked) {
		fprintf(f, "\ncross-checks: skipped (--no-check)\n");
		return;
	}
	fprintf(f, "\ncross-checks against the exact run, over all %zu samples:\n",
	        qcar_sim_plan_samples(p));
	if (modal_st == QCAR_OK)
		write_check(f, "analytic modal solution (eigen-decomposition, superposed steps)",
		            modal);
	else
		fprintf(f, "  analytic modal solution: %s\n",
		        modal_st == QCAR_EINVAL ? "not available for this input (step and pulse only)"
		                                : qcar_strerror(modal_st));
	char what[160];
	snprintf(what, sizeof what, "Dormand-Prince 5(4), rtol %g, atol %g: %ld steps, "
	         "%ld rejected", QCAR_SIM_DOPRI_RTOL, QCAR_SIM_DOPRI_ATOL, dp->steps, dp->rejected);
	write_check(f, what, dp);
}

int cmd_pulse(int argc, char **argv)
{
	pulse_args a;
	memset(&a, 0, sizeof a);
	a.input = qcar_input_paper();
	a.duration = 5.0;
	a.dt = 0.001;
	cli_common common;
	cli_command cmd = pulse_command;
	cmd.on_option = on_option;
	int rc = cli_parse(argc, argv, &cmd, &a, &common);
	if (rc)
		return rc;
	if ((rc = check_combination(&a)) != CLI_OK)
		return rc;

	qcar_model model;
	qcar_status st = qcar_model_init(&model, &common.vehicle);
	if (st != QCAR_OK)
		return cli_status_error(st, "vehicle");

	profile pr = { NULL, 0, 0.0 };
	if (a.input_file) {
		if ((rc = read_profile(a.input_file, &pr)) != CLI_OK)
			return rc;
		double span = (double)(pr.n - 1) * pr.dt;
		if (a.given[OPT_DURATION] && a.duration > span * (1.0 + 1e-9)) {
			free(pr.q);
			return cli_error(CLI_USAGE, "--duration",
			                 "longer than the profile in %s (%.10g s), got '%s'",
			                 a.input_file, span, a.text[OPT_DURATION]);
		}
		if (!a.given[OPT_DURATION])
			a.duration = span;
		a.dt = pr.dt;
		memset(&a.input, 0, sizeof a.input);
		a.input.kind = QCAR_INPUT_SAMPLES;
		a.input.samples = pr.q;
		a.input.n_samples = pr.n;
		/* Amplitude for the bands and ratios: the largest |q|. */
		for (size_t i = 0; i < pr.n; i++)
			if (fabs(pr.q[i]) > a.input.amplitude_m)
				a.input.amplitude_m = fabs(pr.q[i]);
	}

	qcar_sim_plan plan;
	const char *field = NULL;
	st = qcar_sim_plan_init(&plan, &model, &a.input, a.dt, a.duration, &field);
	if (st != QCAR_OK) {
		free(pr.q);
		return field ? plan_error(&a, st, field) : cli_status_error(st, "pulse");
	}

	/* Everything is computed before any output is opened. */
	qcar_sim_summary summary;
	qcar_sim_check modal, dp;
	qcar_status modal_st = QCAR_EINVAL;
	memset(&modal, 0, sizeof modal);
	memset(&dp, 0, sizeof dp);
	int table = common.format == CLI_TABLE;
	if (table) {
		st = qcar_sim_summarize(&plan, &summary);
		if (st == QCAR_OK && !a.no_check) {
			if (a.input.kind == QCAR_INPUT_STEP || a.input.kind == QCAR_INPUT_PULSE) {
				qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
				modal_st = ws ? qcar_sim_check_modal(&plan, &modal, ws) : QCAR_ENOMEM;
				qcar_modes_workspace_free(ws);
				if (modal_st != QCAR_OK && modal_st != QCAR_ELAPACK)
					st = modal_st;
			}
			if (st == QCAR_OK)
				st = qcar_sim_check_dopri(&plan, QCAR_SIM_DOPRI_RTOL, QCAR_SIM_DOPRI_ATOL, &dp);
		}
		if (st != QCAR_OK) {
			free(pr.q);
			return cli_status_error(st, "pulse");
		}
	}

	if (common.plot) {
		plot_data pd = { &plan, &a };
		char title[160], desc[140];
		FILE *tf = fmemopen(desc, sizeof desc, "w");
		if (tf) {
			describe_input(tf, &plan, &a);
			fclose(tf);
		} else {
			snprintf(desc, sizeof desc, "road input");
		}
		snprintf(title, sizeof title, "Response to a %s", desc);
		const char *extra[] = { title, NULL };
		rc = cli_plot("pulse", common.plot, write_plot_csv, &pd, extra);
		if (rc) {
			free(pr.q);
			return rc;
		}
	}

	cli_out out;
	if ((rc = cli_out_open(&out, common.output)) != CLI_OK) {
		free(pr.q);
		return rc;
	}
	if (table) {
		write_table(out.stream, &common.vehicle, &plan, &a, &summary, !a.no_check, modal_st,
		            &modal, &dp);
	} else {
		writer w = { out.stream, &a, plan.dt_s, 1, plan.steps, 0 };
		csv_header(out.stream, &a, 0);
		st = qcar_sim_plan_stream(&plan, csv_sink, &w);
		if (st != QCAR_OK) {
			cli_out_abort(&out);
			free(pr.q);
			return st == QCAR_EIO ? cli_error(CLI_RUNTIME, out.where, "write failed")
			                      : cli_status_error(st, "pulse");
		}
	}
	free(pr.q);
	return cli_out_close(&out);
}
