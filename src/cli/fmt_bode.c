/* fmt_bode.c - the CSV files and the plot of a frequency-response
 * study, and the order in which `qcar bode` writes its outputs. */
#include "cli.h"

#include <math.h>
#include <string.h>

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

static void write_csv_header(FILE *f, const qcar_bode_result *r)
{
	fprintf(f, "f_hz");
	for (size_t k = 0; k < r->n_outputs; k++) {
		const char *name = qcar_signal_name(r->outputs[k]);
		fprintf(f, ",%s_mag,%s_db,%s_phase_deg", name, name, name);
	}
	fputc('\n', f);
}

static void write_csv_row(FILE *f, const qcar_bode_result *r, size_t i)
{
	cli_csv_number(f, r->f_hz[i]);
	for (size_t k = 0; k < r->n_outputs; k++) {
		const size_t j = k * r->n + i;
		fputc(',', f);
		cli_csv_number(f, r->mag[j]);
		fputc(',', f);
		cli_csv_number(f, r->db[j]);
		fputc(',', f);
		cli_csv_number(f, r->phase_deg[j]);
	}
	fputc('\n', f);
}

void cli_bode_write_csv(FILE *f, const qcar_bode_result *r)
{
	write_csv_header(f, r);
	for (size_t i = 0; i < r->n; i++)
		write_csv_row(f, r, i);
}

/* For gnuplot: the same columns, rows by ascending frequency. */
static int write_plot_csv(FILE *f, const void *data)
{
	const qcar_bode_result *r = data;
	write_csv_header(f, r);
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

void cli_bode_write_peaks_csv(FILE *f, const qcar_bode_result *r)
{
	fprintf(f, "output,peak,f_hz,gain,gain_db,unbounded,f_lo_hz,f_hi_hz,bandwidth_hz,zeta_hp,"
	           "mode,mode_label,mode_fn_hz,mode_zeta\n");
	for (size_t k = 0; k < r->n_outputs; k++) {
		for (size_t j = 0; j < r->n_peaks[k]; j++) {
			const qcar_peak *p = &r->peaks[k][j];
			fprintf(f, "%s,%zu", qcar_signal_name(r->outputs[k]), j + 1);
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

int cli_bode_plot(const qcar_bode_result *r, const char *path)
{
	char n_out[8], titles[512] = "", modes_f[128] = "", modes_l[128] = "", title[256];
	snprintf(n_out, sizeof n_out, "%zu", r->n_outputs);
	for (size_t k = 0; k < r->n_outputs; k++) {
		size_t len = strlen(titles);
		snprintf(titles + len, sizeof titles - len, "%s\"%s %s (%s)\"", k ? " " : "",
		         qcar_signal_name(r->outputs[k]), meaning_of(r->outputs[k]),
		         cli_bode_unit(r->outputs[k]));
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
	cli_vehicle_text(&r->vehicle, title, sizeof title);
	const char *extra[] = { n_out, titles, modes_f, modes_l, title, NULL };
	return cli_plot("bode", path, write_plot_csv, r, extra);
}

int cli_bode_write(const qcar_bode_result *r, int format, const char *output, const char *plot,
                   int peaks_only)
{
	cli_out out;
	int rc = cli_out_open(&out, output);
	if (rc)
		return rc;
	if (format == CLI_CSV) {
		if (peaks_only)
			cli_bode_write_peaks_csv(out.stream, r);
		else
			cli_bode_write_csv(out.stream, r);
	} else {
		if (!output || peaks_only)
			cli_bode_write_summary(out.stream, r);
		if (!peaks_only) {
			if (!output)
				fprintf(out.stream, "\ndata (closed form; phase unwrapped):\n");
			cli_bode_write_table(out.stream, r);
		}
	}
	rc = cli_out_close(&out);
	if (!rc && plot)
		rc = cli_bode_plot(r, plot);
	if (!rc && format == CLI_TABLE && output && !peaks_only)
		cli_bode_write_summary(stdout, r);
	return rc;
}
