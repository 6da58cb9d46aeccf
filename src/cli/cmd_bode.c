/* cmd_bode.c - `qcar bode`: transfer functions per unit road displacement,
 * their resonance peaks beside the modes, and the cross-check of the closed
 * form against the state-space evaluation. */
#include "cli.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define BODE_FREQ_LO 1e-6       /* Hz, the range any frequency may take */
#define BODE_FREQ_HI 1e9
#define BODE_MAX_POINTS 1000000L

enum { OPT_FMIN = 1, OPT_FMAX, OPT_POINTS, OPT_OUTPUTS, OPT_FREQ, OPT_PEAKS };

static const cli_option bode_options[] = {
	{ "fmin", "HZ", "lowest frequency of the log grid, default 0.1", OPT_FMIN },
	{ "fmax", "HZ", "highest frequency of the log grid, default 100", OPT_FMAX },
	{ "points", "N", "number of grid frequencies, both ends included, default 1000",
	  OPT_POINTS },
	{ "outputs", "LIST", "comma-separated outputs, default body,wheel (names above)",
	  OPT_OUTPUTS },
	{ "freq", "LIST", "comma-separated frequencies in Hz for the data rows instead of the grid",
	  OPT_FREQ },
	{ "peaks", NULL, "write the resonance peaks instead of the data rows", OPT_PEAKS },
	{ NULL, NULL, NULL, 0 },
};

typedef struct bode_opts {
	double fmin, fmax;
	const char *fmin_text, *fmax_text;
	long points;
	qcar_signal out[QCAR_SIG_COUNT];
	size_t n_out;
	double *freq;           /* --freq values, owned */
	size_t n_freq;
	int peaks_only;
} bode_opts;

static int in_range(const char *opt, const char *text, double x)
{
	if (x < BODE_FREQ_LO || x > BODE_FREQ_HI)
		return cli_error(CLI_USAGE, opt, "must be between %g and %g Hz, got '%s'",
		                 BODE_FREQ_LO, BODE_FREQ_HI, text);
	return CLI_OK;
}

static int parse_outputs(bode_opts *o, const char *value)
{
	char name[32];
	size_t n = 0;
	const char *p = value;
	for (;;) {
		size_t len = strcspn(p, ",");
		if (len == 0 || len >= sizeof name)
			return cli_error(CLI_USAGE, "--outputs",
			                 len ? "unknown output in '%s'" : "empty output name in '%s'",
			                 value);
		memcpy(name, p, len);
		name[len] = '\0';
		qcar_signal sig;
		if (qcar_signal_from_name(name, &sig) != QCAR_OK)
			return cli_error(CLI_USAGE, "--outputs",
			                 "unknown output '%s' in '%s' (body, wheel, body_vel, wheel_vel, "
			                 "body_acc, wheel_acc, travel, tire)", name, value);
		for (size_t i = 0; i < n; i++)
			if (o->out[i] == sig)
				return cli_error(CLI_USAGE, "--outputs", "output '%s' given twice in '%s'",
				                 name, value);
		o->out[n++] = sig;
		if (!p[len])
			break;
		p += len + 1;
	}
	o->n_out = n;
	return CLI_OK;
}

static int parse_freq(bode_opts *o, const char *value)
{
	size_t count = 1;
	for (const char *p = value; *p; p++)
		count += *p == ',';
	if (count > (size_t)BODE_MAX_POINTS)
		return cli_error(CLI_USAGE, "--freq", "more than %ld frequencies", BODE_MAX_POINTS);
	free(o->freq);
	o->n_freq = 0;
	o->freq = malloc(count * sizeof *o->freq);
	if (!o->freq)
		return cli_error(CLI_RUNTIME, "--freq", "out of memory");
	const char *p = value;
	char item[64];
	for (size_t k = 0; k < count; k++) {
		size_t len = strcspn(p, ",");
		if (len == 0)
			return cli_error(CLI_USAGE, "--freq", "empty frequency in '%s'", value);
		double x;
		int bad = len >= sizeof item;
		if (!bad) {
			memcpy(item, p, len);
			item[len] = '\0';
			bad = qcar_number_parse(item, &x) != QCAR_OK;
		}
		if (bad)
			return cli_error(CLI_USAGE, "--freq", "expected decimal numbers, got '%.*s' in '%s'",
			                 (int)(len < 40 ? len : 40), p, value);
		if (!(x >= BODE_FREQ_LO && x <= BODE_FREQ_HI))
			return cli_error(CLI_USAGE, "--freq",
			                 "frequencies must be between %g and %g Hz, got '%s' in '%s'",
			                 BODE_FREQ_LO, BODE_FREQ_HI, item, value);
		o->freq[o->n_freq++] = x;
		p += len + (p[len] ? 1 : 0);
	}
	return CLI_OK;
}

static int on_option(void *ctx, const cli_option *opt, const char *value)
{
	bode_opts *o = ctx;
	int rc;
	switch (opt->id) {
	case OPT_FMIN:
		rc = cli_positive("--fmin", value, &o->fmin);
		o->fmin_text = value;
		return rc ? rc : in_range("--fmin", value, o->fmin);
	case OPT_FMAX:
		rc = cli_positive("--fmax", value, &o->fmax);
		o->fmax_text = value;
		return rc ? rc : in_range("--fmax", value, o->fmax);
	case OPT_POINTS:
		return cli_count("--points", value, 2, BODE_MAX_POINTS, &o->points);
	case OPT_OUTPUTS:
		return parse_outputs(o, value);
	case OPT_FREQ:
		return parse_freq(o, value);
	case OPT_PEAKS:
		o->peaks_only = 1;
		return CLI_OK;
	}
	return cli_error(CLI_USAGE, opt->name, "unexpected option");
}

static const cli_command bode_command = {
	"bode", "frequency response to the road: magnitude, phase, resonance peaks",
	"Transfer functions H(j 2 pi f) from the road displacement q to each output,\n"
	"evaluated by the hand-derived closed form and checked against the state-space\n"
	"form C (sI - A)^-1 B + D.  The table gives the resonance peaks of every output\n"
	"(refined beyond the grid, with half-power bandwidth and the damping ratio it\n"
	"implies) beside the modes, the largest relative difference between the two\n"
	"evaluations, then the data: |H|, dB and unwrapped phase per output.\n"
	"\n"
	"Outputs (ratios to q): body z2/q, wheel z1/q, body_vel, wheel_vel (1/s),\n"
	"body_acc z2''/q, wheel_acc (1/s^2), travel (z2 - z1)/q, tire (z1 - q)/q.\n"
	"CSV columns: f_hz, then X_mag,X_db,X_phase_deg for each output X in the order\n"
	"given.  --freq gives the data rows at those frequencies (any order, kept);\n"
	"the peaks are still sought on the --fmin/--fmax/--points grid.\n"
	"Frequencies must lie between 1e-06 and 1e+09 Hz.",
	bode_options, on_option,
};

/* Everything the outputs need, computed before any is written. */
typedef struct bode_result {
	const qcar_vehicle *vehicle;
	const bode_opts *opts;
	const double *f;
	size_t n;
	double *mag, *db, *phase;          /* [k * n + i] for output k */
	double maxrel[QCAR_SIG_COUNT], maxrel_f[QCAR_SIG_COUNT];
	/* The same difference over |c S| |S^-1 x| + |d|, the scale at which a
	 * backward-stable solve in the balanced coordinates errs
	 * (doc/theory-freq.md). */
	double maxnorm[QCAR_SIG_COUNT];
	qcar_peak peaks[QCAR_SIG_COUNT][QCAR_FREQ_MAX_PEAKS];
	size_t n_peaks[QCAR_SIG_COUNT];
	qcar_modes modes;
	size_t *order;                     /* rows by ascending f, for the plot */
} bode_result;

static const char *unit_of(qcar_signal s)
{
	switch (s) {
	case QCAR_SIG_WHEEL_VEL: case QCAR_SIG_BODY_VEL: return "1/s";
	case QCAR_SIG_WHEEL_ACC: case QCAR_SIG_BODY_ACC: return "1/s^2";
	default: return "m/m";
	}
}

static const char *meaning_of(qcar_signal s)
{
	switch (s) {
	case QCAR_SIG_WHEEL:     return "z1/q";
	case QCAR_SIG_BODY:      return "z2/q";
	case QCAR_SIG_WHEEL_VEL: return "z1'/q";
	case QCAR_SIG_BODY_VEL:  return "z2'/q";
	case QCAR_SIG_WHEEL_ACC: return "z1''/q";
	case QCAR_SIG_BODY_ACC:  return "z2''/q";
	case QCAR_SIG_TRAVEL:    return "(z2-z1)/q";
	default:                 return "(z1-q)/q";
	}
}

/* x rounded to 1/scale, without a "-0". */
static double tidy(double x, double scale)
{
	double y = nearbyint(x * scale) / scale;
	return y == 0.0 ? 0.0 : y;
}

static int compute(bode_result *r, const bode_opts *o, const qcar_vehicle *v)
{
	const size_t n = r->n, n_out = o->n_out;
	qcar_model model;
	qcar_status st = qcar_model_init(&model, v);
	if (st != QCAR_OK)
		return cli_status_error(st, "vehicle");
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	if (!ws)
		return cli_error(CLI_RUNTIME, "bode", "cannot set up the eigen-solver workspace "
		                 "(out of memory, or the LAPACK workspace query failed)");
	st = qcar_modes_compute(&model, &r->modes, ws);
	qcar_modes_workspace_free(ws);
	if (st != QCAR_OK)
		return cli_status_error(st, "modes");
	/* C = 0: |H| is infinite at the undamped natural frequencies.  At a
	 * frequency within sqrt(eps) of one the value computed is set by
	 * rounding, not by the vehicle: say so instead of printing 300 dB. */
	if (v->damping_ns_m == 0.0) {
		qcar_undamped u;
		st = qcar_modes_undamped(&model, &u);
		if (st != QCAR_OK)
			return cli_status_error(st, "modes");
		for (size_t i = 0; i < n; i++)
			for (int j = 0; j < 2; j++)
				if (fabs(r->f[i] - u.fn_hz[j]) <= 1.5e-8 * u.fn_hz[j])
					return cli_error(CLI_RUNTIME, "bode",
					                 "|H| is unbounded at %.17g Hz, the undamped %s "
					                 "natural frequency (C = 0)",
					                 r->f[i], qcar_mode_label_name(u.label[j]));
	}

	qcar_freq_ss_plan plan;
	st = qcar_freq_ss_plan_init(&plan, &model);
	if (st != QCAR_OK)
		return cli_status_error(st, "state space");
	double complex *hc = malloc(n * sizeof *hc), *hs = malloc(n * n_out * sizeof *hs);
	if (!hc || !hs) {
		free(hc);
		free(hs);
		return cli_error(CLI_RUNTIME, "bode", "out of memory");
	}
	st = qcar_freq_ss_eval(&plan, o->out, n_out, r->f, n, hs);
	if (st != QCAR_OK) {
		free(hc);
		free(hs);
		return cli_error(CLI_RUNTIME, "state space", "%s (a frequency at an undamped pole?)",
		                 qcar_strerror(st));
	}
	/* The state vector x = (z1, z2, z1', z2') per unit q, by the closed form. */
	static const qcar_signal states[QCAR_NSTATE] = {
		QCAR_SIG_WHEEL, QCAR_SIG_BODY, QCAR_SIG_WHEEL_VEL, QCAR_SIG_BODY_VEL,
	};
	double *xnorm = calloc(n ? n : 1, sizeof *xnorm);
	if (!xnorm) {
		free(hc);
		free(hs);
		return cli_error(CLI_RUNTIME, "bode", "out of memory");
	}
	for (int j = 0; j < QCAR_NSTATE && st == QCAR_OK; j++) {
		st = qcar_freq_closed(v, states[j], r->f, n, hc);
		for (size_t i = 0; i < n && st == QCAR_OK; i++)
			xnorm[i] += creal(hc[i] * conj(hc[i])) / (plan.scale[j] * plan.scale[j]);
	}
	for (size_t i = 0; i < n; i++)
		xnorm[i] = sqrt(xnorm[i]);
	int rc = CLI_OK;
	if (st != QCAR_OK)
		rc = cli_error(CLI_RUNTIME, "bode", "%s (a frequency at an undamped pole?)",
		               qcar_strerror(st));
	for (size_t k = 0; k < n_out && !rc; k++) {
		const qcar_signal s = o->out[k];
		const char *name = qcar_signal_name(s);
		st = qcar_freq_closed(v, s, r->f, n, hc);
		if (st == QCAR_OK)
			st = qcar_freq_phase(v, s, r->f, n, hc, r->phase + k * n);
		if (st != QCAR_OK) {
			rc = cli_error(CLI_RUNTIME, name, "%s (a frequency at an undamped pole?)",
			               qcar_strerror(st));
			break;
		}
		r->maxrel[s] = r->maxnorm[s] = 0.0;
		r->maxrel_f[s] = r->f[0];
		double cnorm = 0.0;
		for (int j = 0; j < QCAR_NSTATE; j++)
			cnorm += model.c[s][j] * model.c[s][j] * plan.scale[j] * plan.scale[j];
		cnorm = sqrt(cnorm);
		for (size_t i = 0; i < n; i++) {
			const double a = cabs(hc[i]);
			const double diff = cabs(hc[i] - hs[k * n + i]);
			const double rel = diff == 0.0 ? 0.0 : diff / fmax(a, cabs(hs[k * n + i]));
			const double scaled = diff == 0.0 ? 0.0
			                    : diff / (cnorm * xnorm[i] + fabs(model.d[s]));
			if (rel > r->maxrel[s]) {
				r->maxrel[s] = rel;
				r->maxrel_f[s] = r->f[i];
			}
			if (scaled > r->maxnorm[s])
				r->maxnorm[s] = scaled;
			r->mag[k * n + i] = a;
			r->db[k * n + i] = 20.0 * log10(a);
			if (!(isfinite(r->db[k * n + i]) && isfinite(r->phase[k * n + i]))) {
				rc = cli_error(CLI_RUNTIME, name, "|H| is zero or not finite at %.17g Hz",
				               r->f[i]);
				break;
			}
		}
		if (rc)
			break;
		size_t np;
		st = qcar_freq_peaks(v, s, o->fmin, o->fmax, (size_t)o->points, r->peaks[s],
		                     QCAR_FREQ_MAX_PEAKS, &np);
		if (st != QCAR_OK)
			rc = cli_error(CLI_RUNTIME, name, "peak search: %s", qcar_strerror(st));
		r->n_peaks[s] = np < QCAR_FREQ_MAX_PEAKS ? np : QCAR_FREQ_MAX_PEAKS;
	}
	free(hc);
	free(hs);
	free(xnorm);
	return rc;
}

static void write_csv_header(FILE *f, const bode_opts *o)
{
	fprintf(f, "f_hz");
	for (size_t k = 0; k < o->n_out; k++) {
		const char *name = qcar_signal_name(o->out[k]);
		fprintf(f, ",%s_mag,%s_db,%s_phase_deg", name, name, name);
	}
	fputc('\n', f);
}

static void write_csv_row(FILE *f, const bode_result *r, size_t i)
{
	cli_csv_number(f, r->f[i]);
	for (size_t k = 0; k < r->opts->n_out; k++) {
		const size_t j = k * r->n + i;
		fputc(',', f);
		cli_csv_number(f, r->mag[j]);
		fputc(',', f);
		cli_csv_number(f, r->db[j]);
		fputc(',', f);
		cli_csv_number(f, r->phase[j]);
	}
	fputc('\n', f);
}

static void write_csv(FILE *f, const bode_result *r)
{
	write_csv_header(f, r->opts);
	for (size_t i = 0; i < r->n; i++)
		write_csv_row(f, r, i);
}

/* For gnuplot: the same columns, rows by ascending frequency. */
static int write_plot_csv(FILE *f, const void *data)
{
	const bode_result *r = data;
	write_csv_header(f, r->opts);
	for (size_t i = 0; i < r->n; i++)
		write_csv_row(f, r, r->order[i]);
	return ferror(f) ? cli_error(CLI_RUNTIME, "--plot", "cannot write the plot data") : CLI_OK;
}

static void csv_field(FILE *f, int present, double x)
{
	fputc(',', f);
	if (present && isfinite(x))
		cli_csv_number(f, x);
}

static void write_peaks_csv(FILE *f, const bode_result *r)
{
	fprintf(f, "output,peak,f_hz,gain,gain_db,unbounded,f_lo_hz,f_hi_hz,bandwidth_hz,zeta_hp,"
	           "mode,mode_label,mode_fn_hz,mode_zeta\n");
	for (size_t k = 0; k < r->opts->n_out; k++) {
		const qcar_signal s = r->opts->out[k];
		for (size_t j = 0; j < r->n_peaks[s]; j++) {
			const qcar_peak *p = &r->peaks[s][j];
			fprintf(f, "%s,%zu", qcar_signal_name(s), j + 1);
			csv_field(f, 1, p->f_hz);
			csv_field(f, !p->unbounded, p->gain);
			csv_field(f, !p->unbounded, 20.0 * log10(p->gain));
			fprintf(f, ",%d", p->unbounded);
			csv_field(f, p->has_lo, p->f_lo_hz);
			csv_field(f, p->has_hi, p->f_hi_hz);
			csv_field(f, p->has_lo && p->has_hi, p->bandwidth_hz);
			csv_field(f, p->has_lo && p->has_hi, p->zeta_hp);
			const qcar_pole *m = qcar_modes_nearest(&r->modes, p->f_hz);
			if (m) {
				fprintf(f, ",%d,%s", m->mode, qcar_mode_label_name(m->label));
				csv_field(f, 1, m->fn_hz);
				csv_field(f, 1, m->zeta);
			} else {
				fprintf(f, ",,,,");
			}
			fputc('\n', f);
		}
	}
}

static void write_summary(FILE *f, const bode_result *r)
{
	const qcar_vehicle *v = r->vehicle;
	const bode_opts *o = r->opts;
	fprintf(f, "vehicle: m1 %g kg, m2 %g kg, K %g N/m, C %g N s/m, Kt %g N/m\n", v->wheel_mass_kg,
	        v->body_mass_kg, v->spring_n_m, v->damping_ns_m, v->tire_n_m);
	fprintf(f, "peak search: %ld log-spaced frequencies from %g to %g Hz; peaks located to "
	           "better than %g relative\n\n", o->points, o->fmin, o->fmax, QCAR_FREQ_PEAK_RTOL);

	fprintf(f, "modes (eigenvalues of A, as qcar modes):\n");
	fprintf(f, "  mode  label       fn (Hz)     fd (Hz)     zeta (%%)\n");
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &r->modes.pole[i];
		if (p->im < 0.0)
			continue;
		fprintf(f, "  %-5d %-11s %-11.6g %-11.6g %.4g\n", p->mode,
		        qcar_mode_label_name(p->label), p->fn_hz, p->fd_hz, tidy(100.0 * p->zeta, 1e4));
	}

	fprintf(f, "\nresonance peaks of |H| (half-power points where |H| = peak/sqrt(2); "
	           "zeta_hp = (f_hi - f_lo)/(2 f_peak)):\n");
	fprintf(f, "  %-10s %-12s %-18s %-8s %-10s %-10s %-9s %s\n", "output", "f_peak (Hz)",
	        "|H| peak", "dB", "f_lo (Hz)", "f_hi (Hz)", "zeta_hp", "nearest mode: fn (Hz), zeta");
	int any_unbounded = 0;
	for (size_t k = 0; k < o->n_out; k++) {
		const qcar_signal s = o->out[k];
		const char *name = qcar_signal_name(s);
		if (r->n_peaks[s] == 0) {
			fprintf(f, "  %-10s none between %g and %g Hz\n", name, o->fmin, o->fmax);
			continue;
		}
		for (size_t j = 0; j < r->n_peaks[s]; j++) {
			const qcar_peak *p = &r->peaks[s][j];
			char gain[32], db[16], lo[16], hi[16], zeta[16], mode[64];
			if (p->unbounded) {
				any_unbounded = 1;
				snprintf(gain, sizeof gain, "unbounded (C = 0)");
				snprintf(db, sizeof db, "-");
			} else {
				snprintf(gain, sizeof gain, "%.6g %s", p->gain, unit_of(s));
				snprintf(db, sizeof db, "%.2f", 20.0 * log10(p->gain));
			}
			snprintf(lo, sizeof lo, p->has_lo ? "%.6g" : "-", p->f_lo_hz);
			snprintf(hi, sizeof hi, p->has_hi ? "%.6g" : "-", p->f_hi_hz);
			if (p->has_lo && p->has_hi)
				snprintf(zeta, sizeof zeta, "%.2f %%", 100.0 * p->zeta_hp);
			else
				snprintf(zeta, sizeof zeta, "-");
			const qcar_pole *m = qcar_modes_nearest(&r->modes, p->f_hz);
			if (m)
				snprintf(mode, sizeof mode, "%s: %.6g, %.2f %%", qcar_mode_label_name(m->label),
				         m->fn_hz, tidy(100.0 * m->zeta, 100.0));
			else
				snprintf(mode, sizeof mode, "-");
			fprintf(f, "  %-10s %-12.9g %-18s %-8s %-10s %-10s %-9s %s\n", j ? "" : name,
			        p->f_hz, gain, db, lo, hi, zeta, mode);
		}
	}
	if (any_unbounded)
		fprintf(f, "  (without damping |H| grows without bound at the undamped natural "
		           "frequencies)\n");
	fprintf(f, "  (\"-\": |H| does not fall to peak/sqrt(2) on that side before a valley, "
	           "f -> 0, or a factor 100 away)\n");

	fprintf(f, "\nclosed form against state space C (sI - A)^-1 B + D over the %zu data rows:\n",
	        r->n);
	fprintf(f, "  %-10s %-24s %-12s %s\n", "output", "largest |dH|/|H|", "at (Hz)",
	        "largest |dH|/(|cS| |S^-1 x| + |d|)");
	for (size_t k = 0; k < o->n_out; k++) {
		const qcar_signal s = o->out[k];
		char rel[32];
		snprintf(rel, sizeof rel, "%.3g (%.3g eps)", r->maxrel[s], r->maxrel[s] / DBL_EPSILON);
		fprintf(f, "  %-10s %-24s %-12.6g %.3g eps\n", qcar_signal_name(s), rel, r->maxrel_f[s],
		        r->maxnorm[s] / DBL_EPSILON);
	}
	fprintf(f, "  (x the state vector, S the balancing scale: the solve errs by about eps |S^-1 x| "
	           "times the\n   condition of jwI - A, so |dH|/|H| grows where the output is small "
	           "beside the state,\n   and both grow near a lightly damped pole)\n");
}

static void write_data_table(FILE *f, const bode_result *r)
{
	const bode_opts *o = r->opts;
	fprintf(f, "%-13s", "f (Hz)");
	for (size_t k = 0; k < o->n_out; k++) {
		const qcar_signal s = o->out[k];
		char head[48];
		snprintf(head, sizeof head, "%s |H| (%s)", qcar_signal_name(s), unit_of(s));
		fprintf(f, "  %-20s %-8s %-11s", head, "dB", "phase (deg)");
	}
	fputc('\n', f);
	for (size_t i = 0; i < r->n; i++) {
		fprintf(f, "%-13.7g", r->f[i]);
		for (size_t k = 0; k < o->n_out; k++) {
			const size_t j = k * r->n + i;
			fprintf(f, "  %-20.7g %-8.3f %-11.3f", r->mag[j], tidy(r->db[j], 1e3),
			        tidy(r->phase[j], 1e3));
		}
		fputc('\n', f);
	}
}

static int cmp_f(const void *pa, const void *pb)
{
	const double *a = pa, *b = pb;   /* pairs (f, index) */
	if (a[0] != b[0])
		return a[0] < b[0] ? -1 : 1;
	return (a[1] > b[1]) - (a[1] < b[1]);
}

static int sort_rows(bode_result *r)
{
	double *pairs = malloc(2 * r->n * sizeof *pairs);
	r->order = malloc(r->n * sizeof *r->order);
	if (!pairs || !r->order) {
		free(pairs);
		return cli_error(CLI_RUNTIME, "bode", "out of memory");
	}
	for (size_t i = 0; i < r->n; i++) {
		pairs[2 * i] = r->f[i];
		pairs[2 * i + 1] = (double)i;
	}
	qsort(pairs, r->n, 2 * sizeof *pairs, cmp_f);
	for (size_t i = 0; i < r->n; i++)
		r->order[i] = (size_t)pairs[2 * i + 1];
	free(pairs);
	return CLI_OK;
}

static int plot(const bode_result *r, const char *path)
{
	const bode_opts *o = r->opts;
	char n_out[8], titles[512] = "", modes_f[128] = "", modes_l[128] = "", title[256];
	snprintf(n_out, sizeof n_out, "%zu", o->n_out);
	for (size_t k = 0; k < o->n_out; k++) {
		size_t len = strlen(titles);
		snprintf(titles + len, sizeof titles - len, "%s\"%s %s (%s)\"", k ? " " : "",
		         qcar_signal_name(o->out[k]), meaning_of(o->out[k]), unit_of(o->out[k]));
	}
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &r->modes.pole[i];
		if (!(p->im > 0.0))
			continue;
		size_t a = strlen(modes_f), b = strlen(modes_l);
		snprintf(modes_f + a, sizeof modes_f - a, "%s%.17g", a ? " " : "", p->fn_hz);
		snprintf(modes_l + b, sizeof modes_l - b, "%s%s", b ? " " : "",
		         qcar_mode_label_name(p->label));
	}
	const qcar_vehicle *v = r->vehicle;
	snprintf(title, sizeof title,
	         "m1 %g kg, m2 %g kg, K %g N/m, C %g N s/m, Kt %g N/m", v->wheel_mass_kg,
	         v->body_mass_kg, v->spring_n_m, v->damping_ns_m, v->tire_n_m);
	const char *extra[] = { n_out, titles, modes_f, modes_l, title, NULL };
	return cli_plot("bode", path, write_plot_csv, r, extra);
}

int cmd_bode(int argc, char **argv)
{
	bode_opts o;
	memset(&o, 0, sizeof o);
	o.fmin = 0.1;
	o.fmax = 100.0;
	o.points = 1000;
	o.out[0] = QCAR_SIG_BODY;
	o.out[1] = QCAR_SIG_WHEEL;
	o.n_out = 2;
	cli_common common;
	bode_result r;
	memset(&r, 0, sizeof r);
	double *grid = NULL;
	int rc = cli_parse(argc, argv, &bode_command, &o, &common);
	if (rc)
		goto done;
	if (!(o.fmin < o.fmax)) {
		if (o.fmax_text)
			rc = cli_error(CLI_USAGE, "--fmax", "must be greater than --fmin (%g Hz), got '%s'",
			               o.fmin, o.fmax_text);
		else
			rc = cli_error(CLI_USAGE, "--fmin", "must be less than --fmax (%g Hz), got '%s'",
			               o.fmax, o.fmin_text);
		goto done;
	}
	qcar_status st = qcar_vehicle_validate(&common.vehicle);
	if (st != QCAR_OK) {
		rc = cli_status_error(st, "vehicle");
		goto done;
	}

	r.vehicle = &common.vehicle;
	r.opts = &o;
	if (o.freq) {
		r.f = o.freq;
		r.n = o.n_freq;
	} else {
		grid = malloc((size_t)o.points * sizeof *grid);
		if (!grid) {
			rc = cli_error(CLI_RUNTIME, "--points", "out of memory");
			goto done;
		}
		qcar_freq_grid_log(o.fmin, o.fmax, (size_t)o.points, grid);
		r.f = grid;
		r.n = (size_t)o.points;
	}
	const size_t cells = r.n * o.n_out;
	r.mag = malloc(cells * sizeof *r.mag);
	r.db = malloc(cells * sizeof *r.db);
	r.phase = malloc(cells * sizeof *r.phase);
	if (!r.mag || !r.db || !r.phase) {
		rc = cli_error(CLI_RUNTIME, "bode", "out of memory");
		goto done;
	}
	rc = compute(&r, &o, &common.vehicle);
	if (!rc && common.plot)
		rc = sort_rows(&r);
	if (rc)
		goto done;

	/* The summary is for people: on stdout in table format, and alone
	 * there when the data go to a file -- printed once the file (and the
	 * plot) are complete, so that a failure leaves stdout empty. */
	cli_out out;
	rc = cli_out_open(&out, common.output);
	if (rc)
		goto done;
	if (common.format == CLI_CSV) {
		if (o.peaks_only)
			write_peaks_csv(out.stream, &r);
		else
			write_csv(out.stream, &r);
	} else {
		if (!common.output || o.peaks_only)
			write_summary(out.stream, &r);
		if (!o.peaks_only) {
			if (!common.output)
				fprintf(out.stream, "\ndata (closed form; phase unwrapped):\n");
			write_data_table(out.stream, &r);
		}
	}
	rc = cli_out_close(&out);
	if (!rc && common.plot)
		rc = plot(&r, common.plot);
	if (!rc && common.format == CLI_TABLE && common.output && !o.peaks_only)
		write_summary(stdout, &r);
done:
	free(grid);
	free(o.freq);
	free(r.mag);
	free(r.db);
	free(r.phase);
	free(r.order);
	return rc;
}
