/* fmt_pulse.c - a pulse result as CSV, as the table of qcar pulse, and
 * as the plot. */
#include "cli.h"

#include <math.h>
#include <string.h>

/* At most this many rows go to the plot; longer runs are thinned evenly. */
#define PULSE_PLOT_ROWS 200000
/* The plot's columns after t and q: the first four (displacements and
 * velocities). */
#define PULSE_PLOT_COLUMNS 4

typedef struct writer {
	FILE *f;
	const qcar_pulse_result *r;
	size_t every;       /* write rows k with k % every == 0 (and the last) */
	int ncol;           /* columns of r->column written */
} writer;

static void csv_header(FILE *f, const qcar_pulse_result *r, int ncol)
{
	fputs("t,q", f);
	for (int i = 0; i < ncol; i++)
		fprintf(f, ",%s", qcar_signal_name(r->column[i]));
	fputc('\n', f);
}

static qcar_status csv_sink(void *ctx, size_t k0, size_t count, const double *q,
                            const double *y)
{
	const writer *w = ctx;
	const qcar_sim_plan *p = &w->r->plan;
	cli_csv_line l;
	cli_csv_begin(&l, w->f);
	for (size_t i = 0; i < count; i++) {
		size_t k = k0 + i;
		if (k % w->every != 0 && k != p->steps)
			continue;
		const double *row = y + i * QCAR_SIG_COUNT;
		int finite = isfinite(q[i]);
		for (int s = 0; s < QCAR_SIG_COUNT; s++)
			finite &= isfinite(row[s]) != 0;
		if (!finite) {   /* the rows before it are written, as they were */
			cli_csv_end(&l);
			return QCAR_ENONFINITE;
		}
		cli_csv_put(&l, (double)k * p->dt_s);
		cli_csv_char(&l, ',');
		cli_csv_put(&l, q[i]);
		for (int c = 0; c < w->ncol; c++) {
			cli_csv_char(&l, ',');
			cli_csv_put(&l, row[w->r->column[c]]);
		}
		cli_csv_char(&l, '\n');
	}
	cli_csv_end(&l);
	return ferror(w->f) ? QCAR_EIO : QCAR_OK;
}

int cli_pulse_write_csv(FILE *f, const qcar_pulse_result *r, const char *where)
{
	writer w = { f, r, 1, r->n_columns };
	csv_header(f, r, w.ncol);
	qcar_status st = qcar_sim_plan_stream(&r->plan, csv_sink, &w);
	if (st == QCAR_EIO)
		return cli_error(CLI_RUNTIME, where, "write failed");
	return st == QCAR_OK ? CLI_OK : cli_status_error(st, "pulse");
}

static int write_plot_csv(FILE *f, const void *data)
{
	const qcar_pulse_result *r = data;
	size_t n = qcar_sim_plan_samples(&r->plan);
	writer w = { f, r, (n + PULSE_PLOT_ROWS - 1) / PULSE_PLOT_ROWS, PULSE_PLOT_COLUMNS };
	csv_header(f, r, w.ncol);
	qcar_status st = qcar_sim_plan_stream(&r->plan, csv_sink, &w);
	return st == QCAR_OK ? CLI_OK : cli_status_error(st, "--plot");
}

static void describe_input(FILE *f, const qcar_pulse_result *r)
{
	const qcar_input *in = &r->input;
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
		fprintf(f, "profile %s (%zu samples, linear between them)", r->options.profile_path,
		        in->n_samples);
		break;
	}
}

int cli_pulse_plot(const char *path, const qcar_pulse_result *r)
{
	char title[160], desc[140];
	FILE *tf = fmemopen(desc, sizeof desc, "w");
	if (tf) {
		describe_input(tf, r);
		fclose(tf);
	} else {
		snprintf(desc, sizeof desc, "road input");
	}
	snprintf(title, sizeof title, "Response to a %s", desc);
	/* The body's peak is labelled from the summary, the exact run, never
	 * from the plotted rows, which a long run thins. */
	char peak[32] = "", peak_t[32] = "";
	if (r->has_summary) {
		const qcar_signal_summary *b = &r->summary.signal[QCAR_SIG_BODY];
		snprintf(peak, sizeof peak, "%.17g", b->peak);
		snprintf(peak_t, sizeof peak_t, "%.17g", b->peak_time_s);
	}
	const char *extra[] = { title, r->has_summary ? peak : NULL, peak_t, NULL };
	return cli_plot("pulse", path, write_plot_csv, r, extra);
}

static const char *unit_of(qcar_signal s)
{
	switch (s) {
	case QCAR_SIG_WHEEL_VEL: case QCAR_SIG_BODY_VEL: return "m/s";
	case QCAR_SIG_WHEEL_ACC: case QCAR_SIG_BODY_ACC: return "m/s^2";
	default: return "m";
	}
}

static void write_signals(FILE *f, const qcar_pulse_result *r)
{
	const qcar_sim_summary *sm = &r->summary;
	fprintf(f, "signal     unit    peak         at (s)   min          at (s)   max          "
	           "at (s)   rms\n");
	for (int c = 0; c < r->n_columns; c++) {
		const qcar_signal_summary *g = &sm->signal[r->column[c]];
		fprintf(f, "%-10s %-7s %-12.6g %-8.4f %-12.6g %-8.4f %-12.6g %-8.4f %.6g\n",
		        qcar_signal_name(r->column[c]), unit_of(r->column[c]), g->peak,
		        g->peak_time_s, g->min, g->min_time_s, g->max, g->max_time_s, g->rms);
	}
	const double amp = fabs(r->input.amplitude_m);
	if (amp > 0.0) {
		const qcar_signal_summary *w = &sm->signal[QCAR_SIG_WHEEL], *b = &sm->signal[QCAR_SIG_BODY];
		fprintf(f, "\npeak over the amplitude %g m: wheel %.4f (overshoot %+.2f %%), "
		           "body %.4f (overshoot %+.2f %%)\n",
		        amp, w->peak_ratio, 100.0 * w->overshoot, b->peak_ratio, 100.0 * b->overshoot);
	}
}

static void write_settling(FILE *f, const qcar_pulse_result *r)
{
	const qcar_sim_summary *sm = &r->summary;
	fprintf(f, "\nafter the input ends at %.6g s (band: %g %% of the amplitude for "
	           "displacements, %g %% of the signal's peak otherwise):\n",
	        sm->input_end_s, 100.0 * QCAR_SETTLE_FRACTION, 100.0 * QCAR_SETTLE_FRACTION);
	fprintf(f, "signal     final        band         settled at (s)  extrema  outside band\n");
	for (int c = 0; c < r->n_columns; c++) {
		const qcar_signal_summary *g = &sm->signal[r->column[c]];
		char when[32];
		if (g->settled)
			snprintf(when, sizeof when, "%.4f", g->settle_time_s);
		else
			snprintf(when, sizeof when, "not by %.4g", g->settle_time_s);
		fprintf(f, "%-10s %-12.6g %-12.6g %-15s %-8d %d\n", qcar_signal_name(r->column[c]),
		        g->final_value, g->settle_band, when, g->extrema, g->extrema_outside_band);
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

static void write_check(FILE *f, const char *what, const qcar_sim_check *c)
{
	fprintf(f, "  %s\n    largest difference: wheel %.2e m, body %.2e m; worst relative to "
	           "the signal's peak %.2e (%s)\n",
	        what, c->max_diff[QCAR_SIG_WHEEL], c->max_diff[QCAR_SIG_BODY], c->max_rel_diff,
	        qcar_signal_name((qcar_signal)c->worst_signal));
}

static void write_checks(FILE *f, const qcar_pulse_result *r)
{
	if (!r->has_checks) {
		fprintf(f, "\ncross-checks: skipped (--no-check)\n");
		return;
	}
	fprintf(f, "\ncross-checks against the exact run, over all %zu samples:\n",
	        qcar_sim_plan_samples(&r->plan));
	if (r->modal_status == QCAR_OK)
		write_check(f, "analytic modal solution (eigen-decomposition, superposed steps)",
		            &r->modal);
	else
		fprintf(f, "  analytic modal solution: %s\n",
		        r->modal_status == QCAR_EINVAL
		                ? "not available for this input (step and pulse only)"
		                : qcar_strerror(r->modal_status));
	char what[160];
	snprintf(what, sizeof what, "Dormand-Prince 5(4), rtol %g, atol %g: %ld steps, "
	         "%ld rejected", QCAR_SIM_DOPRI_RTOL, QCAR_SIM_DOPRI_ATOL, r->dopri.steps,
	         r->dopri.rejected);
	write_check(f, what, &r->dopri);
}

void cli_pulse_write_table(FILE *f, const qcar_pulse_result *r)
{
	const qcar_sim_plan *p = &r->plan;
	const qcar_vehicle *v = &r->vehicle;
	const qcar_sim_summary *sm = &r->summary;
	fprintf(f, "input: ");
	describe_input(f, r);
	fprintf(f, "\nrun: 0 to %.10g s at dt %.10g s, %zu samples; exact %s discretisation "
	           "(Pade degree %d, %d squarings)\n",
	        (double)p->steps * p->dt_s, p->dt_s, qcar_sim_plan_samples(p),
	        p->disc.hold == QCAR_HOLD_ZERO    ? "zero-order-hold"
	        : p->disc.hold == QCAR_HOLD_FIRST ? "first-order-hold"
	                                          : "sinusoidal-hold",
	        p->disc.expm.degree, p->disc.expm.squarings);
	char vehicle[200];
	cli_vehicle_text(v, vehicle, sizeof vehicle);
	fprintf(f, "vehicle: %s\n\n", vehicle);
	write_signals(f, r);
	if (sm->input_ends)
		write_settling(f, r);
	if (fabs(r->input.amplitude_m) > 0.0 && r->input.kind != QCAR_INPUT_STEP)
		fprintf(f, "\nfollowing the road while the input acts, RMS of (z - q)/|a|: "
		           "wheel %.4f, body %.4f\n", sm->wheel_follow_rms, sm->body_follow_rms);
	const qcar_signal_summary *wv = &sm->signal[QCAR_SIG_WHEEL_VEL];
	const qcar_signal_summary *bv = &sm->signal[QCAR_SIG_BODY_VEL];
	fprintf(f, "velocities: wheel peak %.4g m/s, RMS %.4g m/s; body peak %.4g m/s, "
	           "RMS %.4g m/s; wheel/body: peak %.3f, RMS %.3f\n",
	        fabs(wv->peak), wv->rms, fabs(bv->peak), bv->rms, sm->vel_peak_ratio,
	        sm->vel_rms_ratio);
	write_checks(f, r);
}
