/* fmt_fft.c - a spectrum result as the CSV of the contract, as the
 * table of qcar fft, and as the plot. */
#include "cli.h"

#include <complex.h>
#include <math.h>

/* Below this damping ratio the eigen-analysis's zeta is rounding (an
 * undamped vehicle): no relative difference is shown. */
#define FFT_ZETA_FLOOR 1e-6

void cli_fft_write_csv(FILE *f, const qcar_fft_result *r)
{
	fprintf(f, "f_hz,q_fft,q_analytic,body_fft,body_analytic,wheel_fft,wheel_analytic,"
	           "body_frf,body_frf_analytic,wheel_frf,wheel_frf_analytic,masked\n");
	cli_csv_line l;
	cli_csv_begin(&l, f);
	for (size_t k = 0; k < r->n_bins; k++) {
		double q = cabs(r->q_analytic[k]);
		double v[] = {
			r->f_hz[k], cabs(r->q_fft[k]), q, cabs(r->body_fft[k]), cabs(r->h_body[k]) * q,
			cabs(r->wheel_fft[k]), cabs(r->h_wheel[k]) * q,
		};
		for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
			cli_csv_put(&l, v[i]);
			cli_csv_char(&l, ',');
		}
		if (!r->masked[k])
			cli_csv_put(&l, cabs(r->body_frf[k]));
		cli_csv_char(&l, ',');
		cli_csv_put(&l, cabs(r->h_body[k]));
		cli_csv_char(&l, ',');
		if (!r->masked[k])
			cli_csv_put(&l, cabs(r->wheel_frf[k]));
		cli_csv_char(&l, ',');
		cli_csv_put(&l, cabs(r->h_wheel[k]));
		cli_csv_char(&l, ',');
		cli_csv_char(&l, r->masked[k] ? '1' : '0');
		cli_csv_char(&l, '\n');
	}
	cli_csv_end(&l);
}

static int write_plot_csv(FILE *f, const void *data)
{
	cli_fft_write_csv(f, data);
	return ferror(f) ? cli_error(CLI_RUNTIME, "--plot", "cannot write the plot data") : CLI_OK;
}

/* The oscillatory pole of a mode, positive imaginary part, or NULL. */

/* The oscillatory pole of a mode, positive imaginary part, or NULL. */
static const qcar_pole *eigen_pole(const qcar_modes *m, qcar_mode_label label)
{
	for (int i = 0; i < QCAR_NSTATE; i++)
		if (m->pole[i].label == label && m->pole[i].im > 0.0)
			return &m->pole[i];
	return NULL;
}

static void write_agreement(FILE *f, const qcar_fft_result *r)
{
	const qcar_fft_options *o = &r->options;
	fprintf(f, "|dt DFT| against |H Q| up to %g Hz on unmasked bins (relative):\n", o->band_hz);
	fprintf(f, "signal  max diff    at (Hz)   sampling    truncation  window      limited by\n");
	for (int s = 0; s < QCAR_FFT_RECORDS; s++) {
		char w[16];
		if (o->window == QCAR_WINDOW_NONE)
			snprintf(w, sizeof w, "-");
		else
			snprintf(w, sizeof w, "%.3g", r->window_rel[s]);
		fprintf(f, "%-7s %-11.3g %-9.4g %-11.3g %-11.3g %-11s %s\n",
		        qcar_fft_record_name((qcar_fft_record)s), r->agreement[s].max_rel,
		        r->agreement[s].f_at_max_hz, r->sampling_rel[s], r->truncation_rel[s], w,
		        qcar_fft_limit_name(r->limit[s]));
	}
	fprintf(f, "(what each stage does to the magnitude, over |H Q|, largest over the band:\n"
	           " sampling |H_d Qs| - |H Q|, truncation |H_d Qs - T| - |H_d Qs|, window\n"
	           " |X_window| - |X_none|; see qcar(1))\n\n");

	fprintf(f, "decay by the end of the record (last %g %%, slowest time constant %.4g s):\n",
	        100.0 * QCAR_DECAY_END_FRACTION, r->tau_slow_s);
	fprintf(f, "signal  end/peak    tail estimate (m s)  truncation  verdict\n");
	for (int s = QCAR_FFT_BODY; s < QCAR_FFT_RECORDS; s++) {
		const qcar_decay *d = &r->decay[s];
		fprintf(f, "%-7s %-11.3g %-20.3g %-11.3g %s\n", qcar_fft_record_name((qcar_fft_record)s),
		        d->end_ratio, d->tail_estimate, d->truncation,
		        d->truncation > QCAR_TRUNCATION_TOL ? "TRUNCATED: lengthen --duration"
		                                            : "decayed");
	}
	fputc('\n', f);
}

static void write_modes(FILE *f, const qcar_fft_result *r)
{
	fprintf(f, "modes from the peaks of |H_est| (half-power damping) against the eigen-analysis:\n");
	fprintf(f, "mode  label       read from  f_peak (Hz)  zeta    |body/wheel|  "
	           "fn (Hz)   fd (Hz)   zeta    f_peak-fd  zeta diff\n");
	for (size_t i = 0; i < r->n_found; i++) {
		const qcar_identified_mode *m = &r->found[i];
		/* Numbered and labelled as qcar modes does: the nearest mode. */
		const qcar_pole *p = qcar_modes_nearest(&r->modes, m->peak.f_hz);
		fprintf(f, "%-5d %-11s %-10s %-12.5g %-7.4f %-13.4g ", p ? p->mode : (int)i + 1,
		        qcar_mode_label_name(m->label), qcar_signal_name(m->source), m->peak.f_hz,
		        m->peak.zeta, m->body_wheel_ratio);
		if (p) {
			char pct[16], zpct[16];
			snprintf(pct, sizeof pct, "%+.2f %%", 100.0 * (m->peak.f_hz - p->fd_hz) / p->fd_hz);
			if (p->zeta > FFT_ZETA_FLOOR)
				snprintf(zpct, sizeof zpct, "%+.1f %%",
				         100.0 * (m->peak.zeta - p->zeta) / p->zeta);
			else
				snprintf(zpct, sizeof zpct, "-");
			fprintf(f, "%-9.5g %-9.5g %-7.4f %-10s %s\n", p->fn_hz, p->fd_hz, fabs(p->zeta), pct,
			        zpct);
		} else
			fprintf(f, "-\n");
	}
	if (r->n_found == 0)
		fprintf(f, "(no resonance peak with 3 dB of prominence up to %g Hz)\n",
		        r->options.band_hz);
	for (size_t i = 0; i < r->n_found; i++)
		fprintf(f, "%s %s moves most at %.3g Hz", i ? "; the" : "The",
		        r->found[i].source == QCAR_SIG_BODY ? "body" : "wheel", r->found[i].peak.f_hz);
	if (r->n_found)
		fprintf(f, ".\n");
	if (r->truncated)
		fprintf(f, "warning: a response has not decayed by the end of the record; the "
		           "spectrum and the modes above are not accurate\n");
	fputc('\n', f);
}

void cli_fft_write_table(FILE *f, const qcar_fft_result *r)
{
	const qcar_fft_options *o = &r->options;
	const qcar_input *in = &o->input;
	const qcar_vehicle *v = &r->vehicle;
	char vehicle[200];
	cli_vehicle_text(v, vehicle, sizeof vehicle);
	fprintf(f, "vehicle: %s\n", vehicle);
	fprintf(f, "pulse: %g m from %g s to %g s; record %g s, dt %g s, %zu samples\n",
	        in->amplitude_m, in->start_s, in->start_s + in->width_s, o->duration_s, o->dt_s,
	        r->n_samples);
	fprintf(f, "transform: %zu points (pad %ld), window %s, df %.5g Hz, X(f) = dt * DFT(x), "
	           "one-sided, m s\n", r->n_fft, o->pad, qcar_window_name(o->window), r->df_hz);
	fprintf(f, "mask: |Q_fft| < %g x max |Q_fft| (%.4g m s): %zu of %zu bins up to %g Hz, "
	           "%zu of %zu in all\n\n", o->mask, r->q_peak, r->n_band_masked, r->n_band,
	        o->band_hz, r->n_masked, r->n_bins);
	write_agreement(f, r);
	write_modes(f, r);

	fprintf(f, "spectrum, bins up to %g Hz (--format csv for all %zu); |X| in m s, |H| in m/m:\n",
	        o->band_hz, r->n_bins);
	fprintf(f, "f (Hz)     |Q| fft     |Q|         |body| fft  |body|      |wheel| fft |wheel|"
	           "     |H_body| fft |H_body|    |H_wheel| fft |H_wheel|  masked\n");
	for (size_t k = 0; k < r->n_band; k++) {
		double q = cabs(r->q_analytic[k]);
		fprintf(f, "%-10.5g %-11.5g %-11.5g %-11.5g %-11.5g %-11.5g %-11.5g ", r->f_hz[k],
		        cabs(r->q_fft[k]), q, cabs(r->body_fft[k]), cabs(r->h_body[k]) * q,
		        cabs(r->wheel_fft[k]), cabs(r->h_wheel[k]) * q);
		if (r->masked[k])
			fprintf(f, "%-12s %-11.5g %-13s %-10.5g yes\n", "-", cabs(r->h_body[k]), "-",
			        cabs(r->h_wheel[k]));
		else
			fprintf(f, "%-12.5g %-11.5g %-13.5g %-10.5g no\n", cabs(r->body_frf[k]),
			        cabs(r->h_body[k]), cabs(r->wheel_frf[k]), cabs(r->h_wheel[k]));
	}
}

int cli_fft_plot(const char *path, const qcar_fft_result *r)
{
	char arg[5][128];
	const qcar_pole *body = eigen_pole(&r->modes, QCAR_MODE_BODY);
	const qcar_pole *wheel = eigen_pole(&r->modes, QCAR_MODE_WHEEL_HOP);
	double id[4] = { 0.0, 0.0, 0.0, 0.0 };
	for (size_t i = 0; i < r->n_found; i++) {
		int at = r->found[i].label == QCAR_MODE_BODY ? 0 : 2;
		id[at] = r->found[i].peak.f_hz;
		id[at + 1] = r->found[i].peak.mag;
	}
	snprintf(arg[0], sizeof arg[0], "%.6g", body ? body->fn_hz : 0.0);
	snprintf(arg[1], sizeof arg[1], "%.6g", wheel ? wheel->fn_hz : 0.0);
	snprintf(arg[2], sizeof arg[2], "%.6g", r->options.band_hz);
	snprintf(arg[3], sizeof arg[3], "%.6g", 1.0 / (2.0 * r->options.dt_s));
	/* gnuplot takes at most nine script arguments: one word list. */
	snprintf(arg[4], sizeof arg[4], "%.6g %.6g %.6g %.6g", id[0], id[1], id[2], id[3]);
	const char *extra[] = { arg[0], arg[1], arg[2], arg[3], arg[4], NULL };
	return cli_plot("fft", path, write_plot_csv, r, extra);
}
