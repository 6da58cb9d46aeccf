/* cmd_paper.c - `qcar paper`: the paper's study re-done on one vehicle,
 * every result cross-checked, and the paper's claims judged. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { OPT_OUTDIR = 1 };

static const cli_option paper_options[] = {
	{ "outdir", "DIR", "also write every CSV, every plot and report.md into DIR", OPT_OUTDIR },
	{ NULL, NULL, NULL, 0 },
};

typedef struct paper_opts {
	const char *outdir;
} paper_opts;

static int on_option(void *ctx, const cli_option *opt, const char *value)
{
	paper_opts *o = ctx;
	if (opt->id == OPT_OUTDIR) {
		if (!*value)
			return cli_error(CLI_USAGE, "--outdir", "empty directory name");
		o->outdir = value;
	}
	return CLI_OK;
}

static const cli_command paper_command = {
	"paper", "the paper's study on one vehicle, with its claims checked",
	"Re-does the study of the paper on the vehicle (Table 1 by default): the\n"
	"parameters, the modes, the transmissibility peaks, the response to the paper's\n"
	"road pulse (0.8 m from 1 s to 2 s, 5 s), the FFT of that response against the\n"
	"analytic spectrum, the sensitivity of each mode to each parameter, every\n"
	"cross-check, and a verdict on each claim of the paper with the measured figure\n"
	"beside the paper's.  --format csv prints the claims only, as\n"
	"id,claim,paper_value,measured,verdict,criterion.",
	paper_options, on_option,
};

/* Band and grid of the transmissibility study: those of `qcar bode`. */
#define PAPER_FMIN_HZ 0.1
#define PAPER_FMAX_HZ 100.0
#define PAPER_POINTS 1000
/* Relative step of the central differences checking the sensitivities. */
#define PAPER_SENS_STEP 1e-6

static const qcar_signal peak_signals[] = {
	QCAR_SIG_BODY, QCAR_SIG_WHEEL, QCAR_SIG_TRAVEL, QCAR_SIG_TIRE,
};
#define N_PEAK_SIGNALS (sizeof peak_signals / sizeof peak_signals[0])
static const qcar_signal bode_signals[] = {
	QCAR_SIG_BODY, QCAR_SIG_WHEEL, QCAR_SIG_BODY_ACC, QCAR_SIG_TRAVEL, QCAR_SIG_TIRE,
};
#define N_BODE_SIGNALS (sizeof bode_signals / sizeof bode_signals[0])

typedef struct study {
	qcar_vehicle vehicle;
	qcar_modes modes;
	qcar_undamped undamped;
	qcar_sensitivity sens[2];        /* per oscillatory mode, analytic */
	int n_sens;
	double sens_diff;                /* largest |analytic - numeric| */
	qcar_peak peaks[N_PEAK_SIGNALS][QCAR_FREQ_MAX_PEAKS];
	size_t n_peaks[N_PEAK_SIGNALS];
	double bode_diff;                /* largest |H_ss - H| / |H| over the grid */
	qcar_input input;
	double dt_s, duration_s;
	qcar_sim_summary pulse;
	qcar_sim_check modal, dopri;
	cli_fft_figures fft;
	qcar_evidence evidence;
	qcar_claim claims[QCAR_CLAIM_COUNT];
} study;

static double highest_peak_hz(const qcar_peak *p, size_t n)
{
	double best = 0.0, gain = 0.0;
	for (size_t i = 0; i < n; i++) {
		if (p[i].unbounded)
			return 0.0;   /* no finite peak to rank: the evidence is missing */
		if (p[i].gain > gain) {
			gain = p[i].gain;
			best = p[i].f_hz;
		}
	}
	return best;
}

static int compute_frequency(study *s, const qcar_model *model)
{
	qcar_status st;
	for (size_t i = 0; i < N_PEAK_SIGNALS; i++) {
		st = qcar_freq_peaks(&s->vehicle, peak_signals[i], PAPER_FMIN_HZ, PAPER_FMAX_HZ,
		                     PAPER_POINTS, s->peaks[i], QCAR_FREQ_MAX_PEAKS, &s->n_peaks[i]);
		if (st != QCAR_OK)
			return cli_status_error(st, "peaks");
		if (s->n_peaks[i] > QCAR_FREQ_MAX_PEAKS)
			s->n_peaks[i] = QCAR_FREQ_MAX_PEAKS;
	}
	double f[PAPER_POINTS];
	double complex h[PAPER_POINTS], hs[PAPER_POINTS];
	if ((st = qcar_freq_grid_log(PAPER_FMIN_HZ, PAPER_FMAX_HZ, PAPER_POINTS, f)) != QCAR_OK)
		return cli_status_error(st, "bode");
	s->bode_diff = 0.0;
	for (size_t i = 0; i < N_BODE_SIGNALS; i++) {
		if ((st = qcar_freq_closed(model, bode_signals[i], f, PAPER_POINTS, h)) ||
		    (st = qcar_freq_ss(model, bode_signals[i], f, PAPER_POINTS, hs)))
			return cli_status_error(st, "bode");
		for (size_t k = 0; k < PAPER_POINTS; k++)
			s->bode_diff = fmax(s->bode_diff, cabs(hs[k] - h[k]) / cabs(h[k]));
	}
	return CLI_OK;
}

static int compute_modes(study *s, const qcar_model *model)
{
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	if (!ws)
		return cli_error(CLI_RUNTIME, "modes", "cannot set up the eigen-solver workspace "
		                 "(out of memory, or the LAPACK workspace query failed)");
	qcar_status st = qcar_modes_compute(model, &s->modes, ws);
	if (st == QCAR_OK)
		st = qcar_modes_undamped(model, &s->undamped);
	s->n_sens = 0;
	s->sens_diff = 0.0;
	for (int i = 0; st == QCAR_OK && i < QCAR_NSTATE && s->n_sens < 2; i++) {
		const qcar_pole *p = &s->modes.pole[i];
		if (p->im <= 0.0)
			continue;
		qcar_sensitivity num;
		st = qcar_sensitivity_analytic(&s->vehicle, p->re, p->im, &s->sens[s->n_sens]);
		if (st == QCAR_OK)
			st = qcar_sensitivity_numeric(&s->vehicle, p->mode, PAPER_SENS_STEP, ws, &num);
		for (int k = 0; st == QCAR_OK && k < QCAR_PARAM_COUNT; k++) {
			s->sens_diff = fmax(s->sens_diff, fabs(num.dln_fn[k] - s->sens[s->n_sens].dln_fn[k]));
			s->sens_diff = fmax(s->sens_diff, fabs(num.dzeta[k] - s->sens[s->n_sens].dzeta[k]));
		}
		s->n_sens++;
	}
	qcar_modes_workspace_free(ws);
	return st == QCAR_OK ? CLI_OK : cli_status_error(st, "modes");
}

static int compute_pulse(study *s, const qcar_model *model)
{
	s->input = qcar_input_paper();
	s->dt_s = 0.001;
	s->duration_s = 5.0;
	qcar_sim_plan plan;
	qcar_status st = qcar_sim_plan_init(&plan, model, &s->input, s->dt_s, s->duration_s, NULL);
	if (st != QCAR_OK)
		return cli_status_error(st, "pulse");
	size_t n = qcar_sim_plan_samples(&plan);
	double *q = malloc(n * sizeof *q), *y = malloc(n * QCAR_SIG_COUNT * sizeof *y);
	if (!q || !y)
		st = QCAR_ENOMEM;
	if (st == QCAR_OK)
		st = qcar_sim_plan_run(&plan, q, y);
	if (st == QCAR_OK)
		st = qcar_sim_summarize_arrays(&plan, q, y, &s->pulse);
	free(q);
	free(y);
	qcar_modes_workspace *ws = st == QCAR_OK ? qcar_modes_workspace_alloc() : NULL;
	if (st == QCAR_OK)
		st = ws ? qcar_sim_check_modal(&plan, &s->modal, ws) : QCAR_ENOMEM;
	qcar_modes_workspace_free(ws);
	if (st == QCAR_OK)
		st = qcar_sim_check_dopri(&plan, QCAR_SIM_DOPRI_RTOL, QCAR_SIM_DOPRI_ATOL, &s->dopri);
	return st == QCAR_OK ? CLI_OK : cli_status_error(st, "pulse");
}

static void add_check(qcar_evidence *e, const char *name, double value, double bound)
{
	qcar_evidence_add_check(e, name, value, bound);
}

static void gather_evidence(study *s)
{
	qcar_evidence *e = &s->evidence;
	memset(e, 0, sizeof *e);
	for (int i = 0; i < QCAR_NSTATE && e->n_oscillatory < 2; i++) {
		const qcar_pole *p = &s->modes.pole[i];
		if (p->im <= 0.0)
			continue;
		int k = e->n_oscillatory++;
		e->mode_fn_hz[k] = p->fn_hz;
		e->mode_label[k] = p->label;
		e->mode_body_energy[k] = p->body_energy;
	}
	e->bode_body_peak_hz = highest_peak_hz(s->peaks[0], s->n_peaks[0]);
	e->bode_wheel_peak_hz = highest_peak_hz(s->peaks[1], s->n_peaks[1]);
	/* A spectrum of a record that has not decayed is not accurate: its
	 * modes are no evidence. */
	for (size_t i = 0; !s->fft.truncated && i < s->fft.n_found; i++) {
		const qcar_identified_mode *m = &s->fft.found[i];
		if (m->label == QCAR_MODE_BODY && e->fft_body_hz == 0.0)
			e->fft_body_hz = m->peak.f_hz;
		if (m->label == QCAR_MODE_WHEEL_HOP && e->fft_wheel_hz == 0.0)
			e->fft_wheel_hz = m->peak.f_hz;
	}
	const qcar_signal_summary *body = &s->pulse.signal[QCAR_SIG_BODY];
	const qcar_signal_summary *wheel = &s->pulse.signal[QCAR_SIG_WHEEL];
	e->pulse_amplitude_m = s->input.amplitude_m;
	e->pulse_start_s = s->input.start_s;
	e->pulse_end_s = s->pulse.input_end_s;
	e->body_peak_m = body->max;
	e->body_settle_s = body->settle_time_s;
	e->settle_band_m = body->settle_band;
	e->body_extrema_after_end = body->extrema_outside_band;
	e->wheel_follow_rms = s->pulse.wheel_follow_rms;
	e->body_follow_rms = s->pulse.body_follow_rms;
	e->wheel_settle_s = wheel->settle_time_s;
	e->wheel_vel_peak = fabs(s->pulse.signal[QCAR_SIG_WHEEL_VEL].peak);
	e->body_vel_peak = fabs(s->pulse.signal[QCAR_SIG_BODY_VEL].peak);
	e->wheel_vel_rms = s->pulse.signal[QCAR_SIG_WHEEL_VEL].rms;
	e->body_vel_rms = s->pulse.signal[QCAR_SIG_BODY_VEL].rms;

	/* Bounds: residuals in units of eps are of order one for a backward-
	 * stable solver (the polynomial one grows with the spread of the roots
	 * of an overdamped vehicle, hence 1000); the two exact time-domain routes agree to rounding
	 * (a few hundred eps of the peak over 5000 steps); the integrator to
	 * 1000 times its relative tolerance; the FFT of a 5 s record to the
	 * truncation of the body's tail (about 2 %) within 5 %. */
	const qcar_modes *m = &s->modes;
	add_check(e, "poles in the characteristic polynomial (eps)", m->max_poly_residual, 1000.0);
	add_check(e, "eigen residual (eps)", m->max_eig_residual, 100.0);
	add_check(e, "trace and determinant of A", fmax(m->trace_rel_error, m->det_rel_error), 1e-12);
	add_check(e, "Bode: closed form vs state space", s->bode_diff, 1e-9);
	add_check(e, "pulse: exact vs modal solution", s->modal.max_rel_diff, 1e-9);
	add_check(e, "pulse: exact vs Dormand-Prince", s->dopri.max_rel_diff, 1000 * QCAR_SIM_DOPRI_RTOL);
	add_check(e, "FFT vs H(j2pif)Q(f), body and wheel to 20 Hz",
	          fmax(s->fft.max_rel[1], s->fft.max_rel[2]), 0.05);
	add_check(e, "sensitivity: analytic vs central differences", s->sens_diff, 1e-6);
}

/* ---- output ----------------------------------------------------------- */

static void csv_text(FILE *f, const char *text)
{
	if (!strpbrk(text, ",\"\n")) {
		fputs(text, f);
		return;
	}
	fputc('"', f);
	for (const char *p = text; *p; p++) {
		if (*p == '"')
			fputc('"', f);
		fputc(*p, f);
	}
	fputc('"', f);
}

static int write_claims_csv(FILE *f, const void *data)
{
	const study *s = data;
	fprintf(f, "id,claim,paper_value,measured,verdict,criterion\n");
	for (int i = 0; i < QCAR_CLAIM_COUNT; i++) {
		const qcar_claim *c = &s->claims[i];
		const char *fields[] = { c->name, c->claim, c->paper_value, c->measured,
		                         qcar_verdict_name(c->verdict), c->criterion };
		for (size_t k = 0; k < 6; k++) {
			if (k)
				fputc(',', f);
			csv_text(f, fields[k]);
		}
		fputc('\n', f);
	}
	return ferror(f) ? CLI_RUNTIME : CLI_OK;
}

static const char *sig_title(qcar_signal s)
{
	switch (s) {
	case QCAR_SIG_BODY:   return "body z2/q";
	case QCAR_SIG_WHEEL:  return "wheel z1/q";
	case QCAR_SIG_TRAVEL: return "travel (z2-z1)/q";
	case QCAR_SIG_TIRE:   return "tire (z1-q)/q";
	default:              return qcar_signal_name(s);
	}
}

static void write_table(FILE *f, const study *s)
{
	const qcar_vehicle *v = &s->vehicle;
	const qcar_modes *m = &s->modes;
	fprintf(f, "qcar paper: the quarter-car study of the paper, re-done and cross-checked\n\n");
	fprintf(f, "1. Parameters\n"
	           "   m1 %g kg (wheel), m2 %g kg (body), K %g N/m, C %g N s/m, Kt %g N/m\n\n",
	        v->wheel_mass_kg, v->body_mass_kg, v->spring_n_m, v->damping_ns_m, v->tire_n_m);

	fprintf(f, "2. Modes (eigenvalues of A)\n"
	           "   mode  label       fn (Hz)   zeta (%%)  fd (Hz)   |body/wheel|  phase (deg)  body energy (%%)\n");
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &m->pole[i];
		if (p->im < 0.0)
			continue;
		fprintf(f, "   %-5d %-11s %-9.5g %-9.4g %-9.5g %-13.4g %-12.4g %.2f\n", p->mode,
		        qcar_mode_label_name(p->label), p->fn_hz, 100 * p->zeta, p->fd_hz,
		        p->shape_mag, p->shape_phase_deg, 100 * p->body_energy);
	}
	const qcar_undamped *u = &s->undamped;
	fprintf(f, "   undamped (C = 0): %s %.5g Hz, %s %.5g Hz; classical estimates: body "
	           "sqrt(K Kt/(K+Kt)/m2) %.5g Hz, wheel sqrt((K+Kt)/m1) %.5g Hz\n\n",
	        qcar_mode_label_name(u->label[0]), u->fn_hz[0], qcar_mode_label_name(u->label[1]),
	        u->fn_hz[1], u->body_estimate_hz, u->wheel_estimate_hz);

	fprintf(f, "3. Transmissibility peaks (%.3g to %.3g Hz)\n"
	           "   output             f_peak (Hz)  |H|         zeta_hp (%%)  nearest mode\n",
	        PAPER_FMIN_HZ, PAPER_FMAX_HZ);
	for (size_t i = 0; i < N_PEAK_SIGNALS; i++) {
		if (s->n_peaks[i] == 0)
			fprintf(f, "   %-18s none\n", sig_title(peak_signals[i]));
		for (size_t k = 0; k < s->n_peaks[i]; k++) {
			const qcar_peak *p = &s->peaks[i][k];
			const qcar_pole *near = qcar_modes_nearest(m, p->f_hz);
			char gain[24], zeta[16];
			if (p->unbounded)
				snprintf(gain, sizeof gain, "unbounded");
			else
				snprintf(gain, sizeof gain, "%.5g", p->gain);
			if (!p->unbounded && p->has_lo && p->has_hi)
				snprintf(zeta, sizeof zeta, "%.3g", 100 * p->zeta_hp);
			else
				snprintf(zeta, sizeof zeta, "-");
			fprintf(f, "   %-18s %-12.5g %-11s %-12s %s %.4g Hz, zeta %.3g %%\n",
			        k ? "" : sig_title(peak_signals[i]), p->f_hz, gain, zeta,
			        near ? qcar_mode_label_name(near->label) : "-", near ? near->fn_hz : 0.0,
			        near ? 100 * near->zeta : 0.0);
		}
	}

	const qcar_sim_summary *ps = &s->pulse;
	const qcar_signal_summary *body = &ps->signal[QCAR_SIG_BODY];
	const qcar_signal_summary *wheel = &ps->signal[QCAR_SIG_WHEEL];
	const qcar_signal_summary *bv = &ps->signal[QCAR_SIG_BODY_VEL];
	const qcar_signal_summary *wv = &ps->signal[QCAR_SIG_WHEEL_VEL];
	fprintf(f, "\n4. Pulse response (road pulse %.3g m from %.3g s to %.3g s, %.3g s, dt %.3g s, "
	           "exact zero-order hold)\n", s->input.amplitude_m, s->input.start_s,
	        ps->input_end_s, s->duration_s, s->dt_s);
	fprintf(f, "   body   peak %.5g m at %.4g s (%.1f%% above the input); flat (+-%.3g m) from "
	           "%.4g s; %d extrema outside the band after the pulse\n",
	        body->max, body->max_time_s, 100 * (body->max / s->input.amplitude_m - 1),
	        body->settle_band, body->settle_time_s, body->extrema_outside_band);
	fprintf(f, "   wheel  peak %.5g m at %.4g s; flat from %.4g s; RMS |z - q|/a in the "
	           "pulse: wheel %.3g, body %.3g\n", wheel->max, wheel->max_time_s,
	        wheel->settle_time_s, ps->wheel_follow_rms, ps->body_follow_rms);
	fprintf(f, "   velocity  wheel peak %.4g m/s, RMS %.4g m/s; body peak %.4g m/s, RMS %.4g m/s\n",
	        fabs(wv->peak), wv->rms, fabs(bv->peak), bv->rms);

	const cli_fft_figures *ff = &s->fft;
	static const char *const rec[3] = { "road q", "body", "wheel" };
	fprintf(f, "\n5. Spectrum of the pulse response (|dt DFT| against |H(j2pif) Q(f)| up to %.3g Hz)\n",
	        ff->band_hz);
	for (int i = 0; i < 3; i++)
		fprintf(f, "   %-7s largest relative difference %.3g at %.4g Hz, limited by %s\n", rec[i],
		        ff->max_rel[i], ff->f_at_max_hz[i], ff->limit[i]);
	if (ff->truncated)
		fprintf(f, "   warning: a response has not decayed by the end of the record\n");
	fprintf(f, "   modes identified from the FFT transmissibility:\n");
	for (size_t i = 0; i < ff->n_found; i++) {
		const qcar_identified_mode *im = &ff->found[i];
		const qcar_pole *near = qcar_modes_nearest(m, im->peak.f_hz);
		fprintf(f, "     %-10s f_peak %.5g Hz, zeta %.3g (|body/wheel| %.3g); eigen-analysis "
		           "fd %.5g Hz, zeta %.3g\n", qcar_mode_label_name(im->label), im->peak.f_hz,
		        im->peak.zeta, im->body_wheel_ratio, near ? near->fd_hz : 0.0,
		        near ? near->zeta : 0.0);
	}

	fprintf(f, "\n6. Sensitivity (analytic, from the characteristic polynomial; central "
	           "differences agree to %.2g)\n   mode       quantity       ", s->sens_diff);
	for (int k = 0; k < QCAR_PARAM_COUNT; k++)
		fprintf(f, "%-9s", qcar_param_name((qcar_param)k));
	fputc('\n', f);
	for (int i = 0, n = 0; i < QCAR_NSTATE && n < s->n_sens; i++) {
		const qcar_pole *p = &m->pole[i];
		if (p->im <= 0.0)
			continue;
		const qcar_sensitivity *se = &s->sens[n++];
		fprintf(f, "   %-10s d ln fn/d ln p ", qcar_mode_label_name(p->label));
		for (int k = 0; k < QCAR_PARAM_COUNT; k++)
			fprintf(f, "%-+9.3f", se->dln_fn[k]);
		fprintf(f, "\n   %-10s d zeta/d ln p  ", "");
		for (int k = 0; k < QCAR_PARAM_COUNT; k++)
			fprintf(f, "%-+9.3f", se->dzeta[k]);
		fputc('\n', f);
	}

	const qcar_evidence *e = &s->evidence;
	fprintf(f, "\n7. Cross-checks (each result against an independent route)\n");
	for (int i = 0; i < e->n_checks; i++)
		fprintf(f, "   %-50s %-10.3g bound %-8.3g %s\n", e->check[i].name, e->check[i].value,
		        e->check[i].bound, e->check[i].value <= e->check[i].bound ? "ok" : "FAILED");

	fprintf(f, "\n8. Claims of the paper\n");
	for (int i = 0; i < QCAR_CLAIM_COUNT; i++) {
		const qcar_claim *c = &s->claims[i];
		fprintf(f, "   %-13s %-12s %s\n", c->name, qcar_verdict_name(c->verdict), c->claim);
		fprintf(f, "   %-26s paper:     %s\n", "", c->paper_value);
		fprintf(f, "   %-26s measured:  %s\n", "", c->measured);
		fprintf(f, "   %-26s criterion: %s\n", "", c->criterion);
	}
}

/* ---- --outdir ---------------------------------------------------------- */

/* mkdir -p: every missing component of dir. */
static int make_dirs(const char *dir)
{
	char path[4096];
	size_t len = strlen(dir);
	if (len >= sizeof path)
		return cli_error(CLI_USAGE, "--outdir", "path too long");
	memcpy(path, dir, len + 1);
	for (char *p = path + 1; ; p++) {
		if (*p == '/' || *p == '\0') {
			char saved = *p;
			*p = '\0';
			if (mkdir(path, 0777) != 0 && errno != EEXIST)
				return cli_error(CLI_RUNTIME, dir, "cannot create directory: %s",
				                 strerror(errno));
			*p = saved;
			if (!saved)
				break;
		}
	}
	struct stat sb;
	if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
		return cli_error(CLI_RUNTIME, dir, "not a directory");
	return CLI_OK;
}

typedef struct vehicle_args {
	char value[5][32];
	const char *argv[10];
} vehicle_args;

static void vehicle_argv(const qcar_vehicle *v, vehicle_args *a)
{
	static const char *const names[5] = { "--m1", "--m2", "--k", "--c", "--kt" };
	const double x[5] = { v->wheel_mass_kg, v->body_mass_kg, v->spring_n_m, v->damping_ns_m,
	                      v->tire_n_m };
	for (int i = 0; i < 5; i++) {
		snprintf(a->value[i], sizeof a->value[i], "%.17g", x[i]);
		a->argv[2 * i] = names[i];
		a->argv[2 * i + 1] = a->value[i];
	}
}

/* Runs one command with argv = base..., vehicle options, NULL. */
static int run_command(int (*cmd)(int, char **), const char *const *base, int n_base,
                       const vehicle_args *va)
{
	const char *argv[32];
	int argc = 0;
	for (int i = 0; i < n_base; i++)
		argv[argc++] = base[i];
	for (int i = 0; i < 10; i++)
		argv[argc++] = va->argv[i];
	argv[argc] = NULL;
	return cmd(argc, (char **)argv);
}

static void md_row(FILE *f, const char *const *cells, int n)
{
	fputc('|', f);
	for (int i = 0; i < n; i++) {
		fputc(' ', f);
		for (const char *p = cells[i]; *p; p++) {
			if (*p == '|')
				fputc('\\', f);
			fputc(*p, f);
		}
		fputs(" |", f);
	}
	fputc('\n', f);
}

static int write_report(FILE *f, const void *data)
{
	const study *s = data;
	const qcar_vehicle *v = &s->vehicle;
	fprintf(f, "# qcar paper: the quarter-car study, re-done\n\n");
	fprintf(f, "Vehicle: m1 %g kg (wheel), m2 %g kg (body), K %g N/m, C %g N s/m, Kt %g N/m.\n\n",
	        v->wheel_mass_kg, v->body_mass_kg, v->spring_n_m, v->damping_ns_m, v->tire_n_m);
	fprintf(f, "## Claims\n\n");
	const char *head[] = { "id", "the paper says", "paper", "measured", "verdict", "criterion" };
	md_row(f, head, 6);
	fprintf(f, "|---|---|---|---|---|---|\n");
	for (int i = 0; i < QCAR_CLAIM_COUNT; i++) {
		const qcar_claim *c = &s->claims[i];
		const char *cells[] = { c->name, c->claim, c->paper_value, c->measured,
		                        qcar_verdict_name(c->verdict), c->criterion };
		md_row(f, cells, 6);
	}
	fprintf(f, "\n## Modes\n\n| mode | label | fn (Hz) | zeta | fd (Hz) | body share of energy |\n"
	           "|---|---|---|---|---|---|\n");
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &s->modes.pole[i];
		if (p->im < 0.0)
			continue;
		fprintf(f, "| %d | %s | %.5g | %.4g | %.5g | %.1f %% |\n", p->mode,
		        qcar_mode_label_name(p->label), p->fn_hz, p->zeta, p->fd_hz,
		        100 * p->body_energy);
	}
	fprintf(f, "\n![Pole map](poles.png)\n\n## Transmissibility\n\n![Bode plot](bode.png)\n\n"
	           "## Response to the road pulse (the paper's Fig. 4)\n\n![Pulse response](pulse.png)\n\n"
	           "## Spectrum of the pulse response\n\n![FFT against the analytic spectrum](fft.png)\n\n");
	fprintf(f, "## Cross-checks\n\n| check | value | bound |\n|---|---|---|\n");
	const qcar_evidence *e = &s->evidence;
	for (int i = 0; i < e->n_checks; i++)
		fprintf(f, "| %s | %.3g | %.3g |\n", e->check[i].name, e->check[i].value,
		        e->check[i].bound);
	fprintf(f, "\nData: modes.csv, bode.csv, pulse.csv, fft.csv, claims.csv; the full table: "
	           "paper.txt.\n");
	return ferror(f) ? CLI_RUNTIME : CLI_OK;
}

static int write_file(const char *dir, const char *name, int (*writer)(FILE *, const void *),
                      const study *s)
{
	char path[4200];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	cli_out out;
	int rc = cli_out_open(&out, path);
	if (rc)
		return rc;
	writer(out.stream, s);
	return cli_out_close(&out);
}

static int write_table_file(FILE *f, const void *data)
{
	write_table(f, data);
	return CLI_OK;
}

static int write_outdir(const char *dir, const study *s)
{
	int rc = make_dirs(dir);
	if (rc)
		return rc;
	vehicle_args va;
	vehicle_argv(&s->vehicle, &va);
	char path[8][4200];
	static const char *const names[8] = { "modes.csv", "poles.png", "bode.csv", "bode.png",
	                                      "pulse.csv", "pulse.png", "fft.csv", "fft.png" };
	for (int i = 0; i < 8; i++)
		snprintf(path[i], sizeof path[i], "%s/%s", dir, names[i]);
	const char *modes[] = { "modes", "--format", "csv", "-o", path[0], "--plot", path[1] };
	const char *bode[] = { "bode", "--outputs", "body,wheel,body_acc,travel,tire", "--format",
	                       "csv", "-o", path[2], "--plot", path[3] };
	const char *pulse[] = { "pulse", "--format", "csv", "-o", path[4], "--plot", path[5] };
	const char *fft[] = { "fft", "--format", "csv", "-o", path[6], "--plot", path[7] };
	if ((rc = run_command(cmd_modes, modes, 7, &va)) ||
	    (rc = run_command(cmd_bode, bode, 9, &va)) ||
	    (rc = run_command(cmd_pulse, pulse, 7, &va)) ||
	    (rc = run_command(cmd_fft, fft, 7, &va)))
		return rc;
	if ((rc = write_file(dir, "claims.csv", write_claims_csv, s)) ||
	    (rc = write_file(dir, "paper.txt", write_table_file, s)) ||
	    (rc = write_file(dir, "report.md", write_report, s)))
		return rc;
	return CLI_OK;
}

int cmd_paper(int argc, char **argv)
{
	paper_opts o = { NULL };
	cli_common common;
	int rc = cli_parse(argc, argv, &paper_command, &o, &common);
	if (rc)
		return rc;
	if (common.plot)
		return cli_error(CLI_USAGE, "--plot", "qcar paper draws its plots into --outdir DIR");

	study *s = calloc(1, sizeof *s);
	if (!s)
		return cli_error(CLI_RUNTIME, "paper", "out of memory");
	s->vehicle = common.vehicle;
	qcar_model model;
	qcar_status st = qcar_model_init(&model, &s->vehicle);
	if (st != QCAR_OK)
		rc = cli_status_error(st, "vehicle");
	if (!rc)
		rc = compute_modes(s, &model);
	if (!rc)
		rc = compute_frequency(s, &model);
	if (!rc)
		rc = compute_pulse(s, &model);
	if (!rc)
		rc = cli_fft_study(&s->vehicle, &s->fft);
	if (!rc) {
		gather_evidence(s);
		qcar_claims_judge(&s->evidence, s->claims);
	}
	/* The directory first: a failure there must leave stdout empty. */
	if (!rc && o.outdir)
		rc = write_outdir(o.outdir, s);
	if (!rc) {
		cli_out out;
		rc = cli_out_open(&out, common.output);
		if (!rc) {
			if (common.format == CLI_CSV)
				write_claims_csv(out.stream, s);
			else
				write_table(out.stream, s);
			rc = cli_out_close(&out);
		}
	}
	free(s);
	return rc;
}
