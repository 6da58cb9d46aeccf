/* fmt_ride_signals.c - how `qcar bode`, `pulse` and `fft` write a ride
 * model other than the quarter car: CSV, tables, plots. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The unit of |H| of an output to the road height (m). */
static const char *gain_unit(const char *unit)
{
	static const struct { const char *unit, *gain; } t[] = {
		{ "m", "m/m" }, { "m/s", "1/s" }, { "m/s^2", "1/s^2" }, { "rad", "rad/m" },
		{ "rad/s", "rad/(m s)" }, { "rad/s^2", "rad/(m s^2)" }, { "N", "N/m" }, { "1", "1/m" },
	};
	for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
		if (strcmp(unit, t[i].unit) == 0)
			return t[i].gain;
	return "?";
}

static void write_input_line(FILE *f, const qcar_ride *m, int input, double speed,
                             const double *tau)
{
	char buf[QCAR_NUMBER_FORMAT_MAX], b2[32];
	if (input >= 0) {
		fprintf(f, "input: the road at contact %s alone\n", m->contact[input].name);
		return;
	}
	fprintf(f, "input: the road at every contact, each delayed by its place at %s m/s:",
	        cli_echo_number(buf, speed));
	for (int c = 0; c < m->ncontact; c++)
		fprintf(f, "%s %s %s s", c ? "," : "", m->contact[c].name,
		        cli_fit_number(b2, sizeof b2, tau[c], 5, 10));
	fputc('\n', f);
}

/* ---- bode ---- */

static void bode_csv(FILE *f, const qcar_ride *m, const qcar_ride_bode_result *r)
{
	fprintf(f, "f_hz");
	for (size_t k = 0; k < r->n_outputs; k++) {
		const char *name = m->output[r->outputs[k]].name;
		fprintf(f, ",%s_mag,%s_db,%s_phase_deg", name, name, name);
	}
	fputc('\n', f);
	cli_csv_line l;
	cli_csv_begin(&l, f);
	for (size_t i = 0; i < r->n; i++) {
		cli_csv_put(&l, r->f_hz[i]);
		for (size_t k = 0; k < r->n_outputs; k++) {
			const size_t j = k * r->n + i;
			cli_csv_char(&l, ',');
			cli_csv_put(&l, r->mag[j]);
			cli_csv_char(&l, ',');
			cli_csv_put(&l, r->db[j]);
			cli_csv_char(&l, ',');
			cli_csv_put(&l, r->phase_deg[j]);
		}
		cli_csv_char(&l, '\n');
	}
	cli_csv_end(&l);
}

static void bode_table(FILE *f, const qcar_ride *m, const qcar_ride_bode_result *r)
{
	char a[32], b[32];
	fprintf(f, "%-14s", "f (Hz)");
	for (size_t k = 0; k < r->n_outputs; k++)
		fprintf(f, " %14.14s", m->output[r->outputs[k]].name);
	fputc('\n', f);
	for (size_t i = 0; i < r->n; i++) {
		fprintf(f, "%-14s", cli_fit_number(a, sizeof a, r->f_hz[i], 6, 14));
		for (size_t k = 0; k < r->n_outputs; k++)
			fprintf(f, " %14s", cli_fit_number(b, sizeof b, r->mag[k * r->n + i], 6, 14));
		fputc('\n', f);
	}
}

/* The local maxima of |H| on the grid (f ascending), with the largest
 * first among them. */
static void bode_summary(FILE *f, const qcar_ride *m, const qcar_ride_bode_result *r)
{
	fprintf(f, "model: %s\n", m->name);
	write_input_line(f, m, r->input, r->speed_m_s, r->tau_s);
	fprintf(f, "closed form (M s^2 + C s + K)^-1 (K_r + C_r s) against the modal state "
	           "space: largest difference %.3g of |H|\n\n", r->max_rel_diff);
	if (!r->grid) {
		fprintf(f, "peaks: listed for the --fmin/--fmax/--points grid, not for --freq rows\n\n");
		return;
	}
	fprintf(f, "peaks of |H| on the grid:\n  %-24s %-12s %s\n", "output", "unit",
	        "f (Hz) and |H| of each local maximum");
	for (size_t k = 0; k < r->n_outputs; k++) {
		const int o = r->outputs[k];
		fprintf(f, "  %-24s %-12s", m->output[o].name,
		        gain_unit(qcar_ride_output_unit(m, o)));
		const double *mag = r->mag + k * r->n;
		int shown = 0;
		for (size_t i = 1; i + 1 < r->n && shown < 6; i++) {
			if (mag[i] > mag[i - 1] && mag[i] >= mag[i + 1]) {
				char fa[32], ha[32];
				fprintf(f, "%s%s Hz: %s", shown ? ";  " : " ",
				        cli_fit_number(fa, sizeof fa, r->f_hz[i], 4, 9),
				        cli_fit_number(ha, sizeof ha, mag[i], 4, 11));
				shown++;
			}
		}
		if (!shown)
			fprintf(f, " none inside the grid");
		fputc('\n', f);
	}
	fputc('\n', f);
}

/* Plot data: the CSV rows by ascending frequency, as plots/ride_bode.gp
 * reads them. */
typedef struct bode_plot {
	const qcar_ride *m;
	const qcar_ride_bode_result *r;
} bode_plot;

static int bode_plot_csv(FILE *f, const void *data)
{
	const bode_plot *p = data;
	bode_csv(f, p->m, p->r);
	return ferror(f) ? cli_error(CLI_RUNTIME, "--plot", "cannot write the plot data") : CLI_OK;
}

void cli_plot_panels(const char *const *unit, size_t n, char *groups, size_t cap, char *units,
                     size_t ucap)
{
	const char *seen[QCAR_RIDE_MAX_OUTPUT];
	size_t nseen = 0;
	groups[0] = units[0] = '\0';
	for (size_t k = 0; k < n; k++) {
		int known = !unit[k];
		for (size_t i = 0; i < nseen && !known; i++)
			known = strcmp(seen[i], unit[k]) == 0;
		if (!known)
			seen[nseen++] = unit[k];
	}
	for (size_t i = 0; i < nseen; i++) {
		size_t len = strlen(groups);
		int first = 1;
		snprintf(groups + len, cap - len, "%s", i ? "|" : "");
		for (size_t k = 0; k < n; k++) {
			if (!unit[k] || strcmp(unit[k], seen[i]) != 0)
				continue;
			len = strlen(groups);
			snprintf(groups + len, cap - len, "%s%zu", first ? "" : " ", k + 1);
			first = 0;
		}
		len = strlen(units);
		snprintf(units + len, ucap - len, "%s%s", i ? "|" : "", seen[i]);
	}
}

/* Whether output k of r is zero to rounding beside the largest |H| of
 * its unit (roll on a symmetric car under identical tracks): drawn on a
 * log axis it would be noise. */
static int zero_to_rounding(const qcar_ride *m, const qcar_ride_bode_result *r, size_t k)
{
	const char *u = qcar_ride_output_unit(m, r->outputs[k]);
	double own = 0.0, most = 0.0;
	for (size_t l = 0; l < r->n_outputs; l++) {
		if (strcmp(qcar_ride_output_unit(m, r->outputs[l]), u) != 0)
			continue;
		for (size_t i = 0; i < r->n; i++) {
			most = fmax(most, r->mag[l * r->n + i]);
			if (l == k)
				own = fmax(own, r->mag[l * r->n + i]);
		}
	}
	return own <= 1e-10 * most;
}

int cli_ride_bode_write(const qcar_ride *m, const qcar_ride_bode_result *r, int format,
                        const char *output, const char *plot)
{
	cli_out out;
	int rc = cli_out_open(&out, output);
	if (rc)
		return rc;
	if (format == CLI_CSV)
		bode_csv(out.stream, m, r);
	else {
		if (output)
			bode_summary(out.stream, m, r);
		bode_table(out.stream, m, r);
	}
	rc = cli_out_close(&out);
	if (rc == CLI_OK && plot) {
		bode_plot p = { m, r };
		char groups[512], units[512], titles[2048] = "", subtitle[256];
		const char *unit[QCAR_RIDE_MAX_OUTPUT];
		for (size_t k = 0; k < r->n_outputs; k++)
			unit[k] = zero_to_rounding(m, r, k) ? NULL
			                                    : gain_unit(qcar_ride_output_unit(m, r->outputs[k]));
		cli_plot_panels(unit, r->n_outputs, groups, sizeof groups, units, sizeof units);
		for (size_t k = 0; k < r->n_outputs; k++) {
			size_t n = strlen(titles);
			snprintf(titles + n, sizeof titles - n, "%s%s", k ? " " : "",
			         m->output[r->outputs[k]].name);
		}
		if (r->input >= 0)
			snprintf(subtitle, sizeof subtitle, "road at %s alone", m->contact[r->input].name);
		else
			snprintf(subtitle, sizeof subtitle, "whole road, contacts delayed at %g m/s",
			         r->speed_m_s);
		for (size_t k = 0, first = 1; k < r->n_outputs; k++)
			if (!unit[k]) {
				size_t n = strlen(subtitle);
				snprintf(subtitle + n, sizeof subtitle - n, "%s%s", first ? "; zero to "
				         "rounding, not drawn: " : ", ", m->output[r->outputs[k]].name);
				first = 0;
			}
		const char *extra[] = { m->name, groups, units, titles, subtitle, NULL };
		rc = cli_plot("ride_bode", plot, bode_plot_csv, &p, extra);
	}
	if (rc == CLI_OK && format != CLI_CSV && !output)
		bode_summary(stdout, m, r);
	return rc;
}

/* ---- pulse ---- */

static void pulse_csv(FILE *f, const qcar_ride *m, const qcar_ride_pulse_result *r)
{
	fprintf(f, "t");
	for (int c = 0; c < m->ncontact; c++)
		fprintf(f, ",q_%s", m->contact[c].name);
	for (int o = 0; o < m->noutput; o++)
		fprintf(f, ",%s", m->output[o].name);
	fputc('\n', f);
	cli_csv_line l;
	cli_csv_begin(&l, f);
	for (size_t k = 0; k < r->n; k++) {
		cli_csv_put(&l, (double)k * r->pulse.dt_s);
		for (int c = 0; c < m->ncontact; c++) {
			cli_csv_char(&l, ',');
			cli_csv_put(&l, r->q[k * (size_t)m->ncontact + (size_t)c]);
		}
		for (int o = 0; o < m->noutput; o++) {
			cli_csv_char(&l, ',');
			cli_csv_put(&l, r->y[k * (size_t)m->noutput + (size_t)o]);
		}
		cli_csv_char(&l, '\n');
	}
	cli_csv_end(&l);
}

static void pulse_table(FILE *f, const qcar_ride *m, const qcar_ride_pulse_result *r)
{
	char a[32], b[32], c2[32], d[32], e[32];
	const qcar_ride_pulse *p = &r->pulse;
	fprintf(f, "model: %s\n", m->name);
	fprintf(f, "pulse: %s m from %s s for %s s; run 0 to %s s at dt %s s, %zu samples; exact "
	           "discretisation, steps split at the contacts' edges\n",
	        cli_fit_number(a, sizeof a, p->amplitude_m, 6, 12),
	        cli_fit_number(b, sizeof b, p->start_s, 6, 12),
	        cli_fit_number(c2, sizeof c2, p->width_s, 6, 12),
	        cli_fit_number(d, sizeof d, p->duration_s, 6, 12), cli_fit_number(e, sizeof e, p->dt_s, 6, 12),
	        r->n);
	write_input_line(f, m, p->only, r->speed_m_s, r->tau_s);
	fprintf(f, "\n%-24s %-9s %-14s %-10s %-14s %s\n", "output", "unit", "peak |y|", "at (s)",
	        "rms", "modal route, max |diff| / peak");
	for (int o = 0; o < m->noutput; o++)
		fprintf(f, "%-24s %-9s %-14s %-10s %-14s %.3g\n", m->output[o].name,
		        qcar_ride_output_unit(m, o), cli_fit_number(a, sizeof a, r->peak[o], 6, 14),
		        cli_fit_number(b, sizeof b, r->peak_t_s[o], 5, 10),
		        cli_fit_number(c2, sizeof c2, r->rms[o], 6, 14), r->modal_rel_diff[o]);
	fprintf(f, "\ncross-check: the sum of the modal step responses at each edge against the "
	           "exact discretisation, largest %.3g of an output's peak\n",
	        r->max_modal_rel_diff);
}

typedef struct pulse_plot {
	const qcar_ride *m;
	const qcar_ride_pulse_result *r;
} pulse_plot;

static int pulse_plot_csv(FILE *f, const void *data)
{
	const pulse_plot *p = data;
	pulse_csv(f, p->m, p->r);
	return ferror(f) ? cli_error(CLI_RUNTIME, "--plot", "cannot write the plot data") : CLI_OK;
}

int cli_ride_pulse_write(const qcar_ride *m, const qcar_ride_pulse_result *r, int format,
                         const char *output, const char *plot)
{
	cli_out out;
	int rc = cli_out_open(&out, output);
	if (rc)
		return rc;
	if (format == CLI_CSV)
		pulse_csv(out.stream, m, r);
	else
		pulse_table(out.stream, m, r);
	rc = cli_out_close(&out);
	if (rc == CLI_OK && plot) {
		pulse_plot p = { m, r };
		char groups[512], units[512], nc[16], subtitle[256];
		const char *unit[QCAR_RIDE_MAX_OUTPUT];
		for (int o = 0; o < m->noutput; o++)
			unit[o] = qcar_ride_output_unit(m, o);
		cli_plot_panels(unit, (size_t)m->noutput, groups, sizeof groups, units, sizeof units);
		snprintf(nc, sizeof nc, "%d", m->ncontact);
		snprintf(subtitle, sizeof subtitle, "pulse of %g m from %g s for %g s, at %g m/s",
		         r->pulse.amplitude_m, r->pulse.start_s, r->pulse.width_s, r->speed_m_s);
		const char *extra[] = { m->name, nc, groups, units, subtitle, NULL };
		rc = cli_plot("ride_pulse", plot, pulse_plot_csv, &p, extra);
	}
	return rc;
}

/* ---- fft ---- */

/* The name of record k of r: the road, an output, a DOF. */
static const char *record_name(const qcar_ride *m, size_t k)
{
	if (k == 0)
		return "q";
	if (k <= (size_t)m->noutput)
		return m->output[k - 1].name;
	return m->dof[k - 1 - (size_t)m->noutput].name;
}

static void fft_csv(FILE *f, const qcar_ride *m, const qcar_ride_fft_result *r)
{
	const size_t nrec = 1 + (size_t)m->noutput + (size_t)r->n_dof_records;
	fprintf(f, "f_hz");
	for (size_t k = 0; k < nrec; k++)
		fprintf(f, ",%s_fft,%s_analytic", record_name(m, k), record_name(m, k));
	fputc('\n', f);
	cli_csv_line l;
	cli_csv_begin(&l, f);
	for (size_t i = 0; i < r->bins; i++) {
		cli_csv_put(&l, r->f_hz[i]);
		for (size_t k = 0; k < nrec; k++) {
			cli_csv_char(&l, ',');
			cli_csv_put(&l, r->fft[k * r->bins + i]);
			cli_csv_char(&l, ',');
			cli_csv_put(&l, r->analytic[k * r->bins + i]);
		}
		cli_csv_char(&l, '\n');
	}
	cli_csv_end(&l);
}

static void fft_table(FILE *f, const qcar_ride *m, const qcar_ride_fft_result *r)
{
	char a[32], b[32];
	fprintf(f, "model: %s\n", m->name);
	write_input_line(f, m, r->pulse.pulse.only, r->pulse.speed_m_s, r->pulse.tau_s);
	fprintf(f, "record: %zu samples at dt %s s, %zu one-sided bins %s Hz apart, |dt DFT| "
	           "against |H(j 2 pi f) Q(f)| with each contact's delay\n\n",
	        r->pulse.n, cli_fit_number(a, sizeof a, r->pulse.pulse.dt_s, 6, 12), r->bins,
	        cli_fit_number(b, sizeof b, r->bins > 1 ? r->f_hz[1] : 0.0, 6, 12));
	fprintf(f, "%-24s %-16s %-12s %-20s %s\n", "record", "peak |X| at (Hz)", "|X| peak",
	        "sampling (DFT vs", "truncation (|H Q| vs");
	fprintf(f, "%-24s %-16s %-12s %-20s %s\n", "", "", "", "record's transform)",
	        "record's transform)");
	const size_t nrec = 1 + (size_t)m->noutput + (size_t)r->n_dof_records;
	for (size_t k = 0; k < nrec; k++) {
		const double *x = r->fft + k * r->bins;
		size_t at = 0;
		for (size_t i = 1; i < r->bins; i++)
			if (x[i] > x[at])
				at = i;
		fprintf(f, "%-24s %-16s %-12s %-20.3g %.3g\n", k ? record_name(m, k) : "road (front)",
		        cli_fit_number(a, sizeof a, r->f_hz[at], 5, 12),
		        cli_fit_number(b, sizeof b, x[at], 5, 12), r->sampling_diff[k],
		        r->truncation[k]);
	}
	fprintf(f, "\ndifferences: the largest over the bins up to %s Hz (%g of the sampling rate), "
	           "over the largest |H Q| of the records of the same unit.  The record's exact "
	           "transform integrates the modal response from 0 to the record's end in closed "
	           "form; the truncation is what the response after the end carries.\n",
	        cli_fit_number(a, sizeof a, r->f_check_hz, 5, 12), QCAR_RIDE_FFT_CHECK_FRACTION);
}

int cli_ride_fft_write(const qcar_ride *m, const qcar_ride_fft_result *r, int format,
                       const char *output)
{
	cli_out out;
	int rc = cli_out_open(&out, output);
	if (rc)
		return rc;
	if (format == CLI_CSV)
		fft_csv(out.stream, m, r);
	else
		fft_table(out.stream, m, r);
	return cli_out_close(&out);
}
