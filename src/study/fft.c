/* fft.c - the spectrum study: the pulse response's spectra against the
 * analytic ones, what limits their agreement, the records' decay and the
 * modes read off the empirical transmissibility.
 * Theory of the error split: doc/theory-spectrum.md. */
#include "core/core_private.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const record_names[QCAR_FFT_RECORDS] = { "q", "body", "wheel" };

const char *qcar_fft_record_name(qcar_fft_record record)
{
	if ((int)record < 0 || (int)record >= QCAR_FFT_RECORDS)
		return NULL;
	return record_names[record];
}

const char *qcar_fft_limit_name(qcar_fft_limit limit)
{
	switch (limit) {
	case QCAR_FFT_LIMIT_SAMPLING:   return "sampling (dt: aliasing, pulse edges)";
	case QCAR_FFT_LIMIT_TRUNCATION: return "truncation (record too short)";
	case QCAR_FFT_LIMIT_WINDOW:     return "leakage (window)";
	}
	return NULL;
}

qcar_fft_options qcar_fft_options_default(void)
{
	qcar_fft_options o;
	memset(&o, 0, sizeof o);
	o.input = qcar_input_paper();
	o.duration_s = QCAR_PULSE_DEFAULT_DURATION_S;
	o.dt_s = QCAR_PULSE_DEFAULT_DT_S;
	o.pad = 1;
	o.window = QCAR_WINDOW_NONE;
	o.band_hz = QCAR_FFT_DEFAULT_BAND_HZ;
	o.mask = QCAR_FFT_DEFAULT_MASK;
	return o;
}

/* The options that are the study's own (the pulse is judged by
 * qcar_input_validate). */
static qcar_status check_options(const qcar_fft_options *o, qcar_error *err)
{
	if (o->input.kind != QCAR_INPUT_PULSE)
		return core_error_set(err, QCAR_EINVAL, "kind", "the spectrum study takes a pulse");
	/* A zero input has a zero spectrum: no transmissibility to show. */
	if (o->input.amplitude_m == 0.0)
		return core_error_set(err, QCAR_EINVAL, "amplitude", "must not be 0");
	if (o->pad < 1 || o->pad > QCAR_FFT_MAX_PAD)
		return core_error_set(err, QCAR_EINVAL, "pad", "must be between 1 and %ld", QCAR_FFT_MAX_PAD);
	if (!qcar_window_name(o->window))
		return core_error_set(err, QCAR_EINVAL, "window", "unknown window %d", (int)o->window);
	if (!isfinite(o->band_hz) || !(o->band_hz > 0.0))
		return core_error_set(err, QCAR_EINVAL, "band", "must be finite and > 0");
	if (!(o->mask >= 0.0 && o->mask < 1.0))
		return core_error_set(err, QCAR_EINVAL, "mask", "must be in [0, 1)");
	return QCAR_OK;
}

/* The limits on the transform's size, checked before anything large is
 * attempted: samples as the simulation counts them, duration / dt + 1. */
static qcar_status check_size(const qcar_fft_options *o, qcar_error *err)
{
	double samples = floor(o->duration_s / o->dt_s + 1e-9) + 1.0;
	if (samples > (double)QCAR_FFT_MAX_POINTS)
		return core_error_set(err, QCAR_ERANGE, "dt", "%.0f samples exceed the limit of %ld (about "
				      "0.4 GB); raise dt or shorten the duration", samples, QCAR_FFT_MAX_POINTS);
	if (samples * (double)o->pad > (double)QCAR_FFT_MAX_POINTS)
		return core_error_set(err, QCAR_ERANGE, "pad", "%.0f samples x %ld exceed the limit of %ld "
				      "points (about 0.4 GB)", samples, o->pad, QCAR_FFT_MAX_POINTS);
	return QCAR_OK;
}

static int all_finite(const double complex *x, size_t n)
{
	for (size_t k = 0; k < n; k++)
		if (!isfinite(creal(x[k])) || !isfinite(cimag(x[k])))
			return 0;
	return 1;
}

static qcar_fft_limit limit_of(double sampling, double truncation, double window)
{
	if (window >= sampling && window >= truncation && window > 0.0)
		return QCAR_FFT_LIMIT_WINDOW;
	if (truncation > sampling)
		return QCAR_FFT_LIMIT_TRUNCATION;
	return QCAR_FFT_LIMIT_SAMPLING;
}

/* The scratch of one study, freed at its end. */
typedef struct scratch {
	double *q, *y;                 /* the run: n_samples, n_samples x QCAR_SIG_COUNT */
	double *body, *wheel;          /* the records of y */
	double complex *hd[2], *tail[2];   /* body, wheel: n_bins each */
	double complex *an, *raw_q, *unwindowed;   /* n_bins each */
	unsigned char *mask_an;
	qcar_spectrum *sp, *plain;     /* the windowed and, with a window, the plain transform */
} scratch;

static void scratch_free(scratch *w)
{
	free(w->q);
	free(w->y);
	free(w->body);
	free(w->wheel);
	for (int s = 0; s < 2; s++) {
		free(w->hd[s]);
		free(w->tail[s]);
	}
	free(w->an);
	free(w->raw_q);
	free(w->unwindowed);
	free(w->mask_an);
	qcar_spectrum_free(w->sp);
	qcar_spectrum_free(w->plain);
}

static qcar_status alloc_arrays(qcar_fft_result *r, scratch *w)
{
	const size_t n = r->n_samples, nb = r->n_bins;
	w->q = malloc(n * sizeof *w->q);
	w->y = malloc(n * QCAR_SIG_COUNT * sizeof *w->y);
	w->body = malloc(n * sizeof *w->body);
	w->wheel = malloc(n * sizeof *w->wheel);
	w->mask_an = malloc(nb);
	r->f_hz = malloc(nb * sizeof *r->f_hz);
	r->masked = malloc(nb);
	int ok = w->q && w->y && w->body && w->wheel && w->mask_an && r->f_hz && r->masked;
	double complex **arrays[] = { &r->q_fft, &r->body_fft, &r->wheel_fft, &r->q_analytic,
	                              &r->h_body, &r->h_wheel, &r->body_frf, &r->wheel_frf,
	                              &w->hd[0], &w->hd[1], &w->tail[0], &w->tail[1], &w->an,
	                              &w->raw_q, &w->unwindowed };
	for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++)
		ok &= (*arrays[i] = malloc(nb * sizeof **arrays[i])) != NULL;
	return ok ? QCAR_OK : QCAR_ENOMEM;
}

/* The records' spectra, the analytic ones, the mask and the empirical
 * transmissibility on every bin. */
static qcar_status spectra(qcar_fft_result *r, const qcar_model *model, scratch *w)
{
	const qcar_fft_options *o = &r->options;
	const size_t nb = r->n_bins;
	qcar_status st;
	unsigned flags = o->measure ? QCAR_SPECTRUM_MEASURE : 0u;
	if ((st = qcar_spectrum_alloc(r->n_samples, r->n_fft, o->dt_s, o->window, flags, &w->sp)))
		return st;
	r->df_hz = qcar_spectrum_df_hz(w->sp);
	qcar_spectrum_frequencies(w->sp, r->f_hz);
	qcar_spectrum_execute(w->sp, w->q, r->q_fft);
	qcar_spectrum_execute(w->sp, w->body, r->body_fft);
	qcar_spectrum_execute(w->sp, w->wheel, r->wheel_fft);

	const qcar_input *in = &o->input;
	if ((st = qcar_spectrum_pulse(in->amplitude_m, in->start_s, in->width_s, r->f_hz, nb,
	                              r->q_analytic)) ||
	    (st = qcar_freq_closed(model, QCAR_SIG_BODY, r->f_hz, nb, r->h_body)) ||
	    (st = qcar_freq_closed(model, QCAR_SIG_WHEEL, r->f_hz, nb, r->h_wheel)))
		return st;
	/* Masked where either the measured or the analytic excitation is weak
	 * (they differ under a window, which moves the nulls). */
	if ((st = qcar_spectrum_mask(r->q_fft, nb, o->mask, r->masked, NULL)) ||
	    (st = qcar_spectrum_mask(r->q_analytic, nb, o->mask, w->mask_an, NULL)))
		return st;
	r->n_masked = 0;
	for (size_t k = 0; k < nb; k++) {
		r->masked[k] |= w->mask_an[k];
		r->n_masked += r->masked[k];
	}
	if ((st = qcar_spectrum_transmissibility(r->body_fft, r->q_fft, r->masked, nb,
	                                         r->body_frf)) ||
	    (st = qcar_spectrum_transmissibility(r->wheel_fft, r->q_fft, r->masked, nb,
	                                         r->wheel_frf)))
		return st;
	r->q_peak = 0.0;
	for (size_t k = 0; k < nb; k++) {
		r->q_peak = fmax(r->q_peak, cabs(r->q_fft[k]));
		if (r->f_hz[k] <= o->band_hz) {
			r->n_band = k + 1;
			r->n_band_masked += r->masked[k];
		}
	}
	return QCAR_OK;
}

/* The agreement up to the band, and its split (doc/theory-spectrum.md):
 * unwindowed, dt DFT(y) = H_d Qs - T exactly; the window adds its own
 * difference from the unwindowed spectrum. */
static qcar_status agreement(qcar_fft_result *r, const qcar_sim_plan *plan, scratch *w)
{
	const qcar_fft_options *o = &r->options;
	const size_t n = r->n_samples, nband = r->n_band;
	qcar_status st;
	if (o->window != QCAR_WINDOW_NONE) {
		unsigned flags = o->measure ? QCAR_SPECTRUM_MEASURE : 0u;
		if ((st = qcar_spectrum_alloc(n, r->n_fft, o->dt_s, QCAR_WINDOW_NONE, flags,
		                              &w->plain)))
			return st;
		qcar_spectrum_execute(w->plain, w->q, w->raw_q);
	} else {
		memcpy(w->raw_q, r->q_fft, r->n_bins * sizeof *w->raw_q);
	}
	const double complex *fft[QCAR_FFT_RECORDS] = { r->q_fft, r->body_fft, r->wheel_fft };
	const double complex *h[QCAR_FFT_RECORDS] = { NULL, r->h_body, r->h_wheel };
	const double *rec[QCAR_FFT_RECORDS] = { w->q, w->body, w->wheel };
	/* The discrete-time transfer functions and the tails of body and
	 * wheel, from one solve per frequency. */
	const qcar_signal sig[2] = { QCAR_SIG_BODY, QCAR_SIG_WHEEL };
	const double *x_last = w->y + (n - 1) * QCAR_SIG_COUNT;
	if ((st = qcar_spectrum_discrete_split(&plan->disc, x_last, n - 1, r->f_hz, nband, sig, 2,
	                                       w->hd, w->tail)))
		return st;
	for (int s = 0; s < QCAR_FFT_RECORDS; s++) {
		/* The analytic spectrum of the signal. */
		for (size_t k = 0; k < nband; k++)
			w->an[k] = h[s] ? h[s][k] * r->q_analytic[k] : r->q_analytic[k];
		if ((st = qcar_spectrum_compare(fft[s], w->an, r->f_hz, r->masked, nband, o->band_hz,
		                                &r->agreement[s])))
			return st;
		const double complex *hd = s > 0 ? w->hd[s - 1] : NULL;
		const double complex *tail = s > 0 ? w->tail[s - 1] : NULL;
		if (w->plain)
			qcar_spectrum_execute(w->plain, rec[s], w->unwindowed);
		/* Each stage's effect on the magnitude, over |H Q|: sampling from
		 * |H Q| to |H_d Qs|, truncation from there to the record's |X|,
		 * the window from that to the windowed |X|. */
		double smax = 0.0, tmax = 0.0, wmax = 0.0;
		for (size_t k = 0; k < nband; k++) {
			double ref = cabs(w->an[k]);
			if (r->masked[k] || ref == 0.0)
				continue;
			double sampled = cabs(s > 0 ? hd[k] * w->raw_q[k] : w->raw_q[k]);
			double record = s > 0 ? cabs(hd[k] * w->raw_q[k] - tail[k]) : sampled;
			smax = fmax(smax, fabs(sampled - ref) / ref);
			tmax = fmax(tmax, fabs(record - sampled) / ref);
			if (w->plain)
				wmax = fmax(wmax, fabs(cabs(fft[s][k]) - cabs(w->unwindowed[k])) / ref);
		}
		r->sampling_rel[s] = smax;
		r->truncation_rel[s] = tmax;
		r->window_rel[s] = wmax;
		r->limit[s] = limit_of(smax, tmax, wmax);
	}
	return QCAR_OK;
}

/* Decay of the records against the slowest time constant. */
static qcar_status decay(qcar_fft_result *r, const qcar_model *model, const scratch *w,
                         qcar_error *err)
{
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	if (!ws)
		return core_error_set(err, QCAR_ENOMEM, "modes", "cannot set up the eigen-solver");
	qcar_status st = qcar_modes_compute(model, &r->modes, ws);
	qcar_modes_workspace_free(ws);
	if (st)
		return core_error_set(err, st, "modes", "%s", qcar_strerror(st));
	r->tau_slow_s = 0.0;
	for (int i = 0; i < QCAR_NSTATE; i++)
		if (isfinite(r->modes.pole[i].tau_s))
			r->tau_slow_s = fmax(r->tau_slow_s, r->modes.pole[i].tau_s);
	const double *rec[QCAR_FFT_RECORDS] = { NULL, w->body, w->wheel };
	r->truncated = 0;
	for (int s = QCAR_FFT_BODY; s < QCAR_FFT_RECORDS; s++) {
		if ((st = qcar_spectrum_decay(rec[s], r->n_samples, r->options.dt_s,
		                              QCAR_DECAY_END_FRACTION, r->tau_slow_s, &r->decay[s])))
			return core_error_set(err, st, "spectrum", "%s", qcar_strerror(st));
		r->truncated |= r->decay[s].truncation > QCAR_TRUNCATION_TOL;
	}
	return QCAR_OK;
}

/* Everything after the run, from the records in w. */
static qcar_status analyse(qcar_fft_result *r, const qcar_sim_plan *plan, scratch *w,
                           qcar_error *err)
{
	const size_t n = r->n_samples, nb = r->n_bins;
	for (size_t k = 0; k < n; k++) {
		w->body[k] = w->y[k * QCAR_SIG_COUNT + QCAR_SIG_BODY];
		w->wheel[k] = w->y[k * QCAR_SIG_COUNT + QCAR_SIG_WHEEL];
	}
	qcar_status st;
	if ((st = spectra(r, &plan->model, w)) || (st = agreement(r, plan, w)))
		return core_error_set(err, st, "spectrum", "%s", qcar_strerror(st));
	if ((st = decay(r, &plan->model, w, err)))
		return st;
	if (r->n_band >= 3 &&
	    (st = qcar_spectrum_identify_modes(r->f_hz, r->body_frf, r->wheel_frf, r->masked,
	                                       r->n_band, r->found, &r->n_found)))
		return core_error_set(err, st, "spectrum", "%s", qcar_strerror(st));
	/* A peak belongs to the eigen-mode nearest in frequency, and takes its
	 * label (the kinetic-energy rule of qcar modes): which record shows it
	 * more says nothing of the mode when the masses are unequal (m1 > m2
	 * puts the wheel-hop peak higher in |H_body|). */
	for (size_t i = 0; i < r->n_found; i++) {
		const qcar_pole *p = qcar_modes_nearest(&r->modes, r->found[i].peak.f_hz);
		if (p)
			r->found[i].label = p->label;
	}
	const double complex *check[] = { r->q_fft, r->body_fft, r->wheel_fft, r->q_analytic,
	                                  r->h_body, r->h_wheel, r->body_frf, r->wheel_frf };
	for (size_t i = 0; i < sizeof check / sizeof check[0]; i++)
		if (!all_finite(check[i], nb))
			return core_error_set(err, QCAR_ENONFINITE, "spectrum", "%s",
					      qcar_strerror(QCAR_ENONFINITE));
	return QCAR_OK;
}

qcar_status qcar_fft_study(const qcar_vehicle *vehicle, const qcar_fft_options *options,
                           qcar_fft_result *result, qcar_error *err)
{
	core_error_clear(err);
	if (result)
		memset(result, 0, sizeof *result);
	if (!vehicle || !options || !result)
		return QCAR_EINVAL;
	qcar_fft_result *r = result;
	r->options = *options;
	r->vehicle = *vehicle;
	const qcar_fft_options *o = &r->options;
	qcar_model model;
	qcar_status st = qcar_model_init(&model, vehicle);
	if (st != QCAR_OK)
		return core_error_set(err, st, "vehicle", "%s", qcar_strerror(st));
	if ((st = check_options(o, err)) ||
	    (st = qcar_input_validate(&o->input, o->dt_s, o->duration_s, err)) ||
	    (st = check_size(o, err)))
		return st;
	qcar_sim_plan plan;
	if ((st = qcar_sim_plan_init(&plan, &model, &o->input, o->dt_s, o->duration_s, err))) {
		if (err && !err->field)
			err->field = "simulation";
		return st;
	}
	r->n_samples = qcar_sim_plan_samples(&plan);
	r->n_fft = r->n_samples * (size_t)o->pad;
	r->n_bins = r->n_fft / 2 + 1;
	scratch w;
	memset(&w, 0, sizeof w);
	if ((st = alloc_arrays(r, &w)))
		st = core_error_set(err, st, "simulation", "%s", qcar_strerror(st));
	else if ((st = qcar_sim_plan_run(&plan, w.q, w.y)))
		st = core_error_set(err, st, "simulation", "%s", qcar_strerror(st));
	else
		st = analyse(r, &plan, &w, err);
	scratch_free(&w);
	return st;
}

void qcar_fft_result_free(qcar_fft_result *result)
{
	if (!result)
		return;
	free(result->f_hz);
	free(result->q_fft);
	free(result->body_fft);
	free(result->wheel_fft);
	free(result->q_analytic);
	free(result->h_body);
	free(result->h_wheel);
	free(result->body_frf);
	free(result->wheel_frf);
	free(result->masked);
	memset(result, 0, sizeof *result);
}
