/* cmd_fft.c - `qcar fft`: spectra of the simulated pulse response beside
 * the analytic H(j 2 pi f) Q(f), the empirical transmissibility, what
 * limits their agreement, and the modes read off the spectrum. */
#include "cli.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Largest transform (samples times padding): about 100 bytes a point are
 * held, so 2^22 points take about 0.4 GB. */
#define FFT_MAX_POINTS (1L << 22)
#define FFT_MAX_PAD 1024L
#define FFT_DEFAULT_BAND_HZ 20.0
#define FFT_DEFAULT_MASK 0.01

enum {
	OPT_AMPLITUDE = 1, OPT_WIDTH, OPT_START, OPT_DURATION, OPT_DT, OPT_PAD, OPT_WINDOW,
	OPT_BAND, OPT_MASK, OPT_MEASURE
};

static const cli_option fft_options[] = {
	{ "amplitude", "M", "pulse height, default 0.8", OPT_AMPLITUDE },
	{ "width", "S", "pulse width, default 1.0", OPT_WIDTH },
	{ "start", "S", "pulse start, default 1.0", OPT_START },
	{ "duration", "S", "length of the record, default 5.0", OPT_DURATION },
	{ "dt", "S", "sampling interval, default 0.001", OPT_DT },
	{ "pad", "N", "transform N times the record length (zero padding), default 1",
	  OPT_PAD },
	{ "window", "none|hann", "window applied to the record, default none", OPT_WINDOW },
	{ "band", "HZ", "compare and identify up to this frequency, default 20", OPT_BAND },
	{ "mask", "FRACTION", "mask bins where |Q_fft| < FRACTION of its maximum, default 0.01",
	  OPT_MASK },
	{ "measure", NULL, "plan with FFTW_MEASURE (faster for long records, not bit-reproducible)",
	  OPT_MEASURE },
	{ NULL, NULL, NULL, 0 },
};

typedef struct fft_opts {
	double amplitude, width, start, duration, dt, band, mask;
	const char *text[OPT_DT + 1];   /* the values as given, for messages */
	long pad;
	qcar_window window;
	int measure;
} fft_opts;

static int on_option(void *ctx, const cli_option *opt, const char *value)
{
	fft_opts *o = ctx;
	switch (opt->id) {
	case OPT_AMPLITUDE:
		o->text[OPT_AMPLITUDE] = value;
		if (cli_number("--amplitude", value, &o->amplitude))
			return CLI_USAGE;
		/* A zero input has a zero spectrum: no transmissibility to show. */
		if (o->amplitude == 0.0)
			return cli_error(CLI_USAGE, "--amplitude", "must not be 0 (a zero input has "
			                 "no spectrum to compare), got '%s'", value);
		return CLI_OK;
	case OPT_WIDTH:
		o->text[OPT_WIDTH] = value;
		return cli_positive("--width", value, &o->width);
	case OPT_START:
		o->text[OPT_START] = value;
		return cli_nonnegative("--start", value, &o->start);
	case OPT_DURATION:
		o->text[OPT_DURATION] = value;
		return cli_positive("--duration", value, &o->duration);
	case OPT_DT:
		o->text[OPT_DT] = value;
		return cli_positive("--dt", value, &o->dt);
	case OPT_PAD:
		return cli_count("--pad", value, 1, FFT_MAX_PAD, &o->pad);
	case OPT_WINDOW:
		if (qcar_window_from_name(value, &o->window) != QCAR_OK)
			return cli_error(CLI_USAGE, "--window", "expected 'none' or 'hann', got '%s'",
			                 value);
		return CLI_OK;
	case OPT_BAND:
		return cli_positive("--band", value, &o->band);
	case OPT_MASK: {
		int rc = cli_nonnegative("--mask", value, &o->mask);
		if (rc == CLI_OK && !(o->mask < 1.0))
			rc = cli_error(CLI_USAGE, "--mask", "must be below 1, got '%s'", value);
		return rc;
	}
	case OPT_MEASURE:
		o->measure = 1;
		return CLI_OK;
	}
	return cli_error(CLI_USAGE, opt->name, "unexpected option");
}

static const cli_command fft_command = {
	"fft", "spectra of the pulse response against H(j2pif) Q(f); modes from the FFT",
	"Simulates the road pulse of qcar pulse, transforms the road, body and wheel\n"
	"records with FFTW (X(f) = dt * DFT(x), one-sided, m s) and sets them beside the\n"
	"analytic spectra Q(f) and H(j 2 pi f) Q(f).  Bins where the pulse has almost no\n"
	"energy (its nulls at multiples of 1/width) are masked.  Reports the largest\n"
	"relative difference up to --band and what limits it (sampling: dt; truncation:\n"
	"the record is too short; leakage: the window), the empirical transmissibility\n"
	"H_est = Y_fft / Q_fft, and the modes read off its peaks (half-power damping)\n"
	"beside the eigen-analysis.  CSV: one row per bin up to the Nyquist frequency;\n"
	"body_frf and wheel_frf are empty on masked bins.  --plot draws the spectra and\n"
	"transmissibilities on log axes with the modal frequencies marked.",
	fft_options, on_option,
};

/* Everything computed, before anything is written. */
typedef struct fft_result {
	const fft_opts *opts;
	qcar_vehicle vehicle;
	size_t n_samples, n_fft, n_bins;
	double df_hz;
	double *f_hz;
	double complex *q_fft, *body_fft, *wheel_fft;  /* the records' spectra */
	double complex *q_an, *h_body, *h_wheel;       /* Q and H */
	double complex *body_est, *wheel_est;          /* Y_fft / Q_fft */
	unsigned char *masked;
	size_t n_masked, n_band, n_band_masked;
	double q_peak;                                 /* max |Q_fft| */
	/* Agreement up to the band: index 0 q, 1 body, 2 wheel. */
	qcar_spectrum_error err[3];
	double sampling_rel[3], truncation_rel[3], window_rel[3];
	qcar_decay decay[2];                           /* body, wheel */
	double tau_slow_s;
	int truncated;
	qcar_modes modes;
	qcar_identified_mode found[QCAR_NSTATE / 2];
	size_t n_found;
} fft_result;

static void result_free(fft_result *r)
{
	free(r->f_hz);
	free(r->q_fft);
	free(r->body_fft);
	free(r->wheel_fft);
	free(r->q_an);
	free(r->h_body);
	free(r->h_wheel);
	free(r->body_est);
	free(r->wheel_est);
	free(r->masked);
}

static const char *const signal_label[3] = { "q", "body", "wheel" };

/* The option a field of qcar_input_validate belongs to. */
static int input_error(const fft_opts *o, qcar_status st, const char *field)
{
	static const struct { const char *field; int id; } map[] = {
		{ "dt", OPT_DT }, { "duration", OPT_DURATION }, { "amplitude", OPT_AMPLITUDE },
		{ "start", OPT_START }, { "width", OPT_WIDTH },
	};
	static const char *const defaults[OPT_DT + 1] = { NULL, "0.8", "1.0", "1.0", "5.0",
	                                                  "0.001" };
	for (size_t i = 0; field && i < sizeof map / sizeof map[0]; i++) {
		if (strcmp(field, map[i].field) != 0)
			continue;
		const char *text = o->text[map[i].id] ? o->text[map[i].id] : defaults[map[i].id];
		char opt[16];
		snprintf(opt, sizeof opt, "--%s", field);
		if (strcmp(field, "width") == 0 && st == QCAR_ERANGE)
			return cli_error(CLI_USAGE, opt, "the pulse must end inside the record "
			                 "(start + width <= duration), got '%s'", text);
		if (strcmp(field, "start") == 0)
			return cli_error(CLI_USAGE, opt, "must be below the duration, got '%s'", text);
		if (strcmp(field, "duration") == 0 && st == QCAR_ERANGE)
			return cli_error(CLI_USAGE, opt, "too many samples for dt, got '%s'", text);
		if (strcmp(field, "dt") == 0)
			return cli_error(CLI_USAGE, opt, "must be > 0 and at most the duration, got '%s'",
			                 text);
		return cli_error(CLI_USAGE, opt, "%s, got '%s'", qcar_strerror(st), text);
	}
	return cli_status_error(st, "fft");
}

static int all_finite(const double complex *x, size_t n)
{
	for (size_t k = 0; k < n; k++)
		if (!isfinite(creal(x[k])) || !isfinite(cimag(x[k])))
			return 0;
	return 1;
}

static qcar_status compute(fft_result *r, const qcar_sim_plan *plan, const double *q,
                           const double *y)
{
	const fft_opts *o = r->opts;
	const size_t n = r->n_samples, nb = r->n_bins;
	qcar_status st = QCAR_OK;
	qcar_spectrum *sp = NULL, *plain = NULL;
	double *body = malloc(n * sizeof *body), *wheel = malloc(n * sizeof *wheel);
	double complex *hd = malloc(nb * sizeof *hd), *tail = malloc(nb * sizeof *tail),
	               *an = malloc(nb * sizeof *an), *raw_q = malloc(nb * sizeof *raw_q),
	               *unwindowed = malloc(nb * sizeof *unwindowed);
	unsigned char *mask_an = malloc(nb);
	if (!body || !wheel || !hd || !tail || !an || !raw_q || !unwindowed || !mask_an) {
		st = QCAR_ENOMEM;
		goto done;
	}
	for (size_t k = 0; k < n; k++) {
		body[k] = y[k * QCAR_SIG_COUNT + QCAR_SIG_BODY];
		wheel[k] = y[k * QCAR_SIG_COUNT + QCAR_SIG_WHEEL];
	}

	unsigned flags = o->measure ? QCAR_SPECTRUM_MEASURE : 0u;
	if ((st = qcar_spectrum_alloc(n, r->n_fft, o->dt, o->window, flags, &sp)) != QCAR_OK)
		goto done;
	r->df_hz = qcar_spectrum_df_hz(sp);
	qcar_spectrum_frequencies(sp, r->f_hz);
	qcar_spectrum_execute(sp, q, r->q_fft);
	qcar_spectrum_execute(sp, body, r->body_fft);
	qcar_spectrum_execute(sp, wheel, r->wheel_fft);

	if ((st = qcar_spectrum_pulse(o->amplitude, o->start, o->width, r->f_hz, nb, r->q_an)))
		goto done;
	if ((st = qcar_freq_closed(&plan->model, QCAR_SIG_BODY, r->f_hz, nb, r->h_body)) ||
	    (st = qcar_freq_closed(&plan->model, QCAR_SIG_WHEEL, r->f_hz, nb, r->h_wheel)))
		goto done;
	/* Masked where either the measured or the analytic excitation is weak
	 * (they differ under a window, which moves the nulls). */
	if ((st = qcar_spectrum_mask(r->q_fft, nb, o->mask, r->masked, NULL)) ||
	    (st = qcar_spectrum_mask(r->q_an, nb, o->mask, mask_an, NULL)))
		goto done;
	r->n_masked = 0;
	for (size_t k = 0; k < nb; k++) {
		r->masked[k] |= mask_an[k];
		r->n_masked += r->masked[k];
	}
	if ((st = qcar_spectrum_transmissibility(r->body_fft, r->q_fft, r->masked, nb,
	                                         r->body_est)) ||
	    (st = qcar_spectrum_transmissibility(r->wheel_fft, r->q_fft, r->masked, nb,
	                                         r->wheel_est)))
		goto done;
	r->q_peak = 0.0;
	for (size_t k = 0; k < nb; k++) {
		r->q_peak = fmax(r->q_peak, cabs(r->q_fft[k]));
		if (r->f_hz[k] <= o->band) {
			r->n_band = k + 1;
			r->n_band_masked += r->masked[k];
		}
	}

	/* The agreement, and its split over the band (doc/theory-spectrum.md):
	 * unwindowed, dt DFT(y) = H_d Qs - T exactly; the window adds its own
	 * difference from the unwindowed spectrum. */
	if (o->window != QCAR_WINDOW_NONE) {
		if ((st = qcar_spectrum_alloc(n, r->n_fft, o->dt, QCAR_WINDOW_NONE, flags, &plain)))
			goto done;
		qcar_spectrum_execute(plain, q, raw_q);
	} else {
		memcpy(raw_q, r->q_fft, nb * sizeof *raw_q);
	}
	const double complex *fft[3] = { r->q_fft, r->body_fft, r->wheel_fft };
	const double complex *h[3] = { NULL, r->h_body, r->h_wheel };
	const double *rec[3] = { q, body, wheel };
	const qcar_signal sig[3] = { QCAR_SIG_COUNT, QCAR_SIG_BODY, QCAR_SIG_WHEEL };
	const size_t nband = r->n_band;
	for (int s = 0; s < 3; s++) {
		/* The analytic spectrum of the signal. */
		for (size_t k = 0; k < nband; k++)
			an[k] = h[s] ? h[s][k] * r->q_an[k] : r->q_an[k];
		if ((st = qcar_spectrum_compare(fft[s], an, r->f_hz, r->masked, nband, o->band,
		                                &r->err[s])))
			goto done;
		if (s > 0) {
			if ((st = qcar_spectrum_discrete_frf(&plan->disc, sig[s], r->f_hz, nband, hd)))
				goto done;
			const double *x_last = y + (n - 1) * QCAR_SIG_COUNT;
			if ((st = qcar_spectrum_tail(&plan->disc, sig[s], x_last, n - 1, r->f_hz, nband,
			                             tail)))
				goto done;
		}
		if (plain)
			qcar_spectrum_execute(plain, rec[s], unwindowed);
		/* Each stage's effect on the magnitude, over |H Q|: sampling from
		 * |H Q| to |H_d Qs|, truncation from there to the record's |X|,
		 * the window from that to the windowed |X|. */
		double smax = 0.0, tmax = 0.0, wmax = 0.0;
		for (size_t k = 0; k < nband; k++) {
			double ref = cabs(an[k]);
			if (r->masked[k] || ref == 0.0)
				continue;
			double sampled = cabs(s > 0 ? hd[k] * raw_q[k] : raw_q[k]);
			double record = s > 0 ? cabs(hd[k] * raw_q[k] - tail[k]) : sampled;
			smax = fmax(smax, fabs(sampled - ref) / ref);
			tmax = fmax(tmax, fabs(record - sampled) / ref);
			if (plain)
				wmax = fmax(wmax, fabs(cabs(fft[s][k]) - cabs(unwindowed[k])) / ref);
		}
		r->sampling_rel[s] = smax;
		r->truncation_rel[s] = tmax;
		r->window_rel[s] = wmax;
	}

	/* Decay of the records against the slowest time constant. */
	qcar_model model;
	qcar_modes_workspace *ws = NULL;
	if ((st = qcar_model_init(&model, &r->vehicle)))
		goto done;
	if (!(ws = qcar_modes_workspace_alloc())) {
		st = QCAR_ENOMEM;
		goto done;
	}
	st = qcar_modes_compute(&model, &r->modes, ws);
	qcar_modes_workspace_free(ws);
	if (st)
		goto done;
	r->tau_slow_s = 0.0;
	for (int i = 0; i < QCAR_NSTATE; i++)
		if (isfinite(r->modes.pole[i].tau_s))
			r->tau_slow_s = fmax(r->tau_slow_s, r->modes.pole[i].tau_s);
	const double *dec[2] = { body, wheel };
	r->truncated = 0;
	for (int s = 0; s < 2; s++) {
		if ((st = qcar_spectrum_decay(dec[s], n, o->dt, QCAR_DECAY_END_FRACTION,
		                              r->tau_slow_s, &r->decay[s])))
			goto done;
		r->truncated |= r->decay[s].truncation > QCAR_TRUNCATION_TOL;
	}

	if (nband >= 3) {
		if ((st = qcar_spectrum_identify_modes(r->f_hz, r->body_est, r->wheel_est, r->masked, nband,
		                              r->found, &r->n_found)))
			goto done;
	}

	const double complex *check[] = { r->q_fft, r->body_fft, r->wheel_fft, r->q_an,
	                                  r->h_body, r->h_wheel, r->body_est, r->wheel_est };
	for (size_t i = 0; i < sizeof check / sizeof check[0]; i++)
		if (!all_finite(check[i], nb))
			st = QCAR_ENONFINITE;
done:
	qcar_spectrum_free(sp);
	qcar_spectrum_free(plain);
	free(body);
	free(wheel);
	free(hd);
	free(tail);
	free(an);
	free(raw_q);
	free(unwindowed);
	free(mask_an);
	return st;
}

/* The CSV rows; a write error shows in ferror(f), reported by the caller
 * (cli_out_close names the output file, write_csv the plot data). */
static void write_rows(FILE *f, const fft_result *r)
{
	fprintf(f, "f_hz,q_fft,q_analytic,body_fft,body_analytic,wheel_fft,wheel_analytic,"
	           "body_frf,body_frf_analytic,wheel_frf,wheel_frf_analytic,masked\n");
	for (size_t k = 0; k < r->n_bins; k++) {
		double q = cabs(r->q_an[k]);
		double v[] = {
			r->f_hz[k], cabs(r->q_fft[k]), q, cabs(r->body_fft[k]), cabs(r->h_body[k]) * q,
			cabs(r->wheel_fft[k]), cabs(r->h_wheel[k]) * q,
		};
		for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
			cli_csv_number(f, v[i]);
			fputc(',', f);
		}
		if (!r->masked[k])
			cli_csv_number(f, cabs(r->body_est[k]));
		fputc(',', f);
		cli_csv_number(f, cabs(r->h_body[k]));
		fputc(',', f);
		if (!r->masked[k])
			cli_csv_number(f, cabs(r->wheel_est[k]));
		fputc(',', f);
		cli_csv_number(f, cabs(r->h_wheel[k]));
		fprintf(f, ",%d\n", r->masked[k] ? 1 : 0);
	}
}

static int write_csv(FILE *f, const void *data)
{
	write_rows(f, data);
	return ferror(f) ? cli_error(CLI_RUNTIME, "--plot", "cannot write the plot data") : CLI_OK;
}

static const char *limit_name(const fft_result *r, int s)
{
	double a = r->sampling_rel[s], t = r->truncation_rel[s], w = r->window_rel[s];
	if (w >= a && w >= t && w > 0.0)
		return "leakage (window)";
	if (t > a)
		return "truncation (record too short)";
	return "sampling (dt: aliasing, pulse edges)";
}

static const qcar_pole *eigen_pole(const qcar_modes *m, qcar_mode_label label)
{
	for (int i = 0; i < QCAR_NSTATE; i++)
		if (m->pole[i].label == label && m->pole[i].im > 0.0)
			return &m->pole[i];
	return NULL;
}

static void write_table(FILE *f, const fft_result *r)
{
	const fft_opts *o = r->opts;
	const qcar_vehicle *v = &r->vehicle;
	fprintf(f, "vehicle: m1 %g kg, m2 %g kg, K %g N/m, C %g N s/m, Kt %g N/m\n", v->wheel_mass_kg,
	        v->body_mass_kg, v->spring_n_m, v->damping_ns_m, v->tire_n_m);
	fprintf(f, "pulse: %g m from %g s to %g s; record %g s, dt %g s, %zu samples\n",
	        o->amplitude, o->start, o->start + o->width, o->duration, o->dt, r->n_samples);
	fprintf(f, "transform: %zu points (pad %ld), window %s, df %.5g Hz, X(f) = dt * DFT(x), "
	           "one-sided, m s\n", r->n_fft, o->pad, qcar_window_name(o->window), r->df_hz);
	fprintf(f, "mask: |Q_fft| < %g x max |Q_fft| (%.4g m s): %zu of %zu bins up to %g Hz, "
	           "%zu of %zu in all\n\n", o->mask, r->q_peak, r->n_band_masked, r->n_band,
	        o->band, r->n_masked, r->n_bins);

	fprintf(f, "|dt DFT| against |H Q| up to %g Hz on unmasked bins (relative):\n", o->band);
	fprintf(f, "signal  max diff    at (Hz)   sampling    truncation  window      limited by\n");
	for (int s = 0; s < 3; s++) {
		char w[16];
		if (o->window == QCAR_WINDOW_NONE)
			snprintf(w, sizeof w, "-");
		else
			snprintf(w, sizeof w, "%.3g", r->window_rel[s]);
		fprintf(f, "%-7s %-11.3g %-9.4g %-11.3g %-11.3g %-11s %s\n", signal_label[s],
		        r->err[s].max_rel, r->err[s].f_at_max_hz, r->sampling_rel[s],
		        r->truncation_rel[s], w, limit_name(r, s));
	}
	fprintf(f, "(what each stage does to the magnitude, over |H Q|, largest over the band:\n"
	           " sampling |H_d Qs| - |H Q|, truncation |H_d Qs - T| - |H_d Qs|, window\n"
	           " |X_window| - |X_none|; see qcar(1))\n\n");

	fprintf(f, "decay by the end of the record (last %g %%, slowest time constant %.4g s):\n",
	        100.0 * QCAR_DECAY_END_FRACTION, r->tau_slow_s);
	fprintf(f, "signal  end/peak    tail estimate (m s)  truncation  verdict\n");
	for (int s = 0; s < 2; s++) {
		const qcar_decay *d = &r->decay[s];
		fprintf(f, "%-7s %-11.3g %-20.3g %-11.3g %s\n", signal_label[s + 1], d->end_ratio,
		        d->tail_estimate, d->truncation,
		        d->truncation > QCAR_TRUNCATION_TOL ? "TRUNCATED: lengthen --duration"
		                                            : "decayed");
	}
	fputc('\n', f);

	fprintf(f, "modes from the peaks of |H_est| (half-power damping) against the eigen-analysis:\n");
	fprintf(f, "mode  label       read from  f_peak (Hz)  zeta    |body/wheel|  "
	           "fn (Hz)   fd (Hz)   zeta    f_peak-fd  zeta diff\n");
	for (size_t i = 0; i < r->n_found; i++) {
		const qcar_identified_mode *m = &r->found[i];
		const qcar_pole *p = eigen_pole(&r->modes, m->label);
		fprintf(f, "%-5zu %-11s %-10s %-12.5g %-7.4f %-13.4g ", i + 1,
		        qcar_mode_label_name(m->label), qcar_signal_name(m->source), m->peak.f_hz,
		        m->peak.zeta, m->body_wheel_ratio);
		if (p) {
			char pct[16], zpct[16];
			snprintf(pct, sizeof pct, "%+.2f %%", 100.0 * (m->peak.f_hz - p->fd_hz) / p->fd_hz);
			/* An undamped vehicle's zeta is rounding: no relative difference. */
			if (p->zeta > 1e-6)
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
		fprintf(f, "(no resonance peak with 3 dB of prominence up to %g Hz)\n", o->band);
	for (size_t i = 0; i < r->n_found; i++)
		fprintf(f, "%s %s moves most at %.3g Hz", i ? "; the" : "The",
		        r->found[i].label == QCAR_MODE_BODY ? "body" : "wheel", r->found[i].peak.f_hz);
	if (r->n_found)
		fprintf(f, ".\n");
	if (r->truncated)
		fprintf(f, "warning: a response has not decayed by the end of the record; the "
		           "spectrum and the modes above are not accurate\n");
	fputc('\n', f);

	fprintf(f, "spectrum, bins up to %g Hz (--format csv for all %zu); |X| in m s, |H| in m/m:\n",
	        o->band, r->n_bins);
	fprintf(f, "f (Hz)     |Q| fft     |Q|         |body| fft  |body|      |wheel| fft |wheel|"
	           "     |H_body| fft |H_body|    |H_wheel| fft |H_wheel|  masked\n");
	for (size_t k = 0; k < r->n_band; k++) {
		double q = cabs(r->q_an[k]);
		fprintf(f, "%-10.5g %-11.5g %-11.5g %-11.5g %-11.5g %-11.5g %-11.5g ", r->f_hz[k],
		        cabs(r->q_fft[k]), q, cabs(r->body_fft[k]), cabs(r->h_body[k]) * q,
		        cabs(r->wheel_fft[k]), cabs(r->h_wheel[k]) * q);
		if (r->masked[k])
			fprintf(f, "%-12s %-11.5g %-13s %-10.5g yes\n", "-", cabs(r->h_body[k]), "-",
			        cabs(r->h_wheel[k]));
		else
			fprintf(f, "%-12.5g %-11.5g %-13.5g %-10.5g no\n", cabs(r->body_est[k]),
			        cabs(r->h_body[k]), cabs(r->wheel_est[k]), cabs(r->h_wheel[k]));
	}
}

static void fft_defaults(fft_opts *o)
{
	memset(o, 0, sizeof *o);
	o->amplitude = 0.8;
	o->width = 1.0;
	o->start = 1.0;
	o->duration = 5.0;
	o->dt = 0.001;
	o->pad = 1;
	o->window = QCAR_WINDOW_NONE;
	o->band = FFT_DEFAULT_BAND_HZ;
	o->mask = FFT_DEFAULT_MASK;
}

/* Simulates the pulse of o on vehicle v and computes everything into *r
 * (to be released with result_free, also on failure). */
static int run_study(const fft_opts *o, const qcar_vehicle *v, fft_result *r)
{
	memset(r, 0, sizeof *r);
	r->opts = o;
	r->vehicle = *v;
	qcar_model model;
	qcar_status st = qcar_model_init(&model, v);
	if (st != QCAR_OK)
		return cli_status_error(st, "vehicle");
	qcar_input input = qcar_input_paper();
	input.amplitude_m = o->amplitude;
	input.start_s = o->start;
	input.width_s = o->width;
	const char *field = NULL;
	st = qcar_input_validate(&input, o->dt, o->duration, &field);
	if (st != QCAR_OK)
		return input_error(o, st, field);
	/* Samples, checked before the plan is made so that nothing large is
	 * attempted: duration / dt + 1, as the simulation counts them. */
	double samples = floor(o->duration / o->dt + 1e-9) + 1.0;
	if (samples > (double)FFT_MAX_POINTS)
		return cli_error(CLI_USAGE, "--dt", "%.0f samples exceed the limit of %ld (about "
		                 "0.4 GB); raise dt or shorten the duration, got '%s'", samples,
		                 FFT_MAX_POINTS, o->text[OPT_DT] ? o->text[OPT_DT] : "0.001");
	if (samples * (double)o->pad > (double)FFT_MAX_POINTS)
		return cli_error(CLI_USAGE, "--pad", "%.0f samples x %ld exceed the limit of %ld "
		                 "points (about 0.4 GB), got '%ld'", samples, o->pad, FFT_MAX_POINTS,
		                 o->pad);

	qcar_sim_plan plan;
	st = qcar_sim_plan_init(&plan, &model, &input, o->dt, o->duration, &field);
	if (st != QCAR_OK)
		return field ? input_error(o, st, field) : cli_status_error(st, "fft");

	r->n_samples = qcar_sim_plan_samples(&plan);
	r->n_fft = r->n_samples * (size_t)o->pad;
	r->n_bins = r->n_fft / 2 + 1;
	const size_t nb = r->n_bins;
	int rc = CLI_OK;
	double *q = malloc(r->n_samples * sizeof *q);
	double *y = malloc(r->n_samples * QCAR_SIG_COUNT * sizeof *y);
	r->f_hz = malloc(nb * sizeof *r->f_hz);
	r->masked = malloc(nb);
	double complex **arrays[] = { &r->q_fft, &r->body_fft, &r->wheel_fft, &r->q_an, &r->h_body,
	                              &r->h_wheel, &r->body_est, &r->wheel_est };
	int ok = q && y && r->f_hz && r->masked;
	for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++)
		ok &= (*arrays[i] = malloc(nb * sizeof **arrays[i])) != NULL;
	if (!ok) {
		rc = cli_error(CLI_RUNTIME, "fft", "out of memory");
		goto done;
	}
	st = qcar_sim_plan_run(&plan, q, y);
	if (st == QCAR_OK)
		st = compute(r, &plan, q, y);
	if (st != QCAR_OK)
		rc = cli_error(CLI_RUNTIME, "fft", "%s", qcar_strerror(st));
done:
	free(q);
	free(y);
	return rc;
}

int cli_fft_study(const qcar_vehicle *v, cli_fft_figures *out)
{
	fft_opts o;
	fft_defaults(&o);
	fft_result r;
	int rc = run_study(&o, v, &r);
	if (rc == CLI_OK) {
		memset(out, 0, sizeof *out);
		out->band_hz = o.band;
		for (int s = 0; s < 3; s++) {
			out->max_rel[s] = r.err[s].max_rel;
			out->f_at_max_hz[s] = r.err[s].f_at_max_hz;
			out->limit[s] = limit_name(&r, s);
		}
		out->truncated = r.truncated;
		out->n_found = r.n_found;
		memcpy(out->found, r.found, sizeof out->found);
	}
	result_free(&r);
	return rc;
}

int cmd_fft(int argc, char **argv)
{
	fft_opts o;
	fft_defaults(&o);
	cli_common common;
	int rc = cli_parse(argc, argv, &fft_command, &o, &common);
	if (rc)
		return rc;
	fft_result r;
	rc = run_study(&o, &common.vehicle, &r);
	if (rc)
		goto done;

	cli_out out;
	rc = cli_out_open(&out, common.output);
	if (rc)
		goto done;
	if (common.format == CLI_CSV)
		write_rows(out.stream, &r);
	else
		write_table(out.stream, &r);
	rc = cli_out_close(&out);
	if (rc == CLI_OK && common.plot) {
		char arg[5][128];
		const qcar_pole *body = eigen_pole(&r.modes, QCAR_MODE_BODY);
		const qcar_pole *wheel = eigen_pole(&r.modes, QCAR_MODE_WHEEL_HOP);
		double id[4] = { 0.0, 0.0, 0.0, 0.0 };
		for (size_t i = 0; i < r.n_found; i++) {
			int at = r.found[i].label == QCAR_MODE_BODY ? 0 : 2;
			id[at] = r.found[i].peak.f_hz;
			id[at + 1] = r.found[i].peak.mag;
		}
		snprintf(arg[0], sizeof arg[0], "%.6g", body ? body->fn_hz : 0.0);
		snprintf(arg[1], sizeof arg[1], "%.6g", wheel ? wheel->fn_hz : 0.0);
		snprintf(arg[2], sizeof arg[2], "%.6g", o.band);
		snprintf(arg[3], sizeof arg[3], "%.6g", 1.0 / (2.0 * o.dt));
		/* gnuplot takes at most nine script arguments: one word list. */
		snprintf(arg[4], sizeof arg[4], "%.6g %.6g %.6g %.6g", id[0], id[1], id[2], id[3]);
		const char *extra[] = { arg[0], arg[1], arg[2], arg[3], arg[4], NULL };
		rc = cli_plot("fft", common.plot, write_csv, &r, extra);
	}
done:
	result_free(&r);
	return rc;
}
