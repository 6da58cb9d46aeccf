/* paper.c - the study of `qcar paper`: every figure the paper's claims are
 * judged from, each cross-checked against an independent route. */
#include "core/core_private.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static const qcar_signal peak_outputs[QCAR_PAPER_PEAK_OUTPUTS] = {
	QCAR_SIG_BODY, QCAR_SIG_WHEEL, QCAR_SIG_TRAVEL, QCAR_SIG_TIRE,
};
static const qcar_signal bode_outputs[QCAR_PAPER_BODE_OUTPUTS] = {
	QCAR_SIG_BODY, QCAR_SIG_WHEEL, QCAR_SIG_BODY_ACC, QCAR_SIG_TRAVEL, QCAR_SIG_TIRE,
};

/* Modes, undamped modes, and the sensitivity of each oscillatory mode by
 * both routes. */
static qcar_status stage_modes(qcar_paper_result *r, const qcar_model *model, qcar_error *err)
{
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	if (!ws) {
		core_error_set(err, QCAR_ENOMEM, "modes", "cannot set up the eigen-solver "
		               "workspace (out of memory, or the LAPACK workspace query failed)");
		return QCAR_ENOMEM;
	}
	qcar_status st = qcar_modes_compute(model, &r->modes, ws);
	if (st == QCAR_OK)
		st = qcar_modes_undamped(model, &r->undamped);
	r->n_sens = 0;
	r->sens_diff = 0.0;
	for (int i = 0; st == QCAR_OK && i < QCAR_NSTATE && r->n_sens < 2; i++) {
		const qcar_pole *p = &r->modes.pole[i];
		if (p->im <= 0.0)
			continue;
		qcar_sensitivity *an = &r->sens[r->n_sens], num;
		st = qcar_sensitivity_analytic(&r->vehicle, p->re, p->im, an);
		if (st == QCAR_OK)
			st = qcar_sensitivity_numeric(&r->vehicle, p->mode, QCAR_PAPER_SENS_STEP, ws, &num);
		for (int k = 0; st == QCAR_OK && k < QCAR_PARAM_COUNT; k++) {
			r->sens_diff = fmax(r->sens_diff, fabs(num.dln_fn[k] - an->dln_fn[k]));
			r->sens_diff = fmax(r->sens_diff, fabs(num.dzeta[k] - an->dzeta[k]));
		}
		r->n_sens++;
	}
	qcar_modes_workspace_free(ws);
	return st == QCAR_OK ? QCAR_OK : core_error_at(err, st, "modes");
}

/* The peaks on qcar bode's grid, then the frequency-response study of the
 * five outputs for the closed form against state space (and the data of
 * bode.csv). */
static qcar_status stage_frequency(qcar_paper_result *r, qcar_error *err)
{
	qcar_bode_options o = qcar_bode_defaults();
	qcar_status st;
	for (size_t i = 0; i < QCAR_PAPER_PEAK_OUTPUTS; i++) {
		r->peak_outputs[i] = peak_outputs[i];
		st = qcar_freq_peaks(&r->vehicle, peak_outputs[i], o.fmin_hz, o.fmax_hz, o.points,
		                     r->peaks[i], QCAR_FREQ_MAX_PEAKS, &r->n_peaks[i]);
		if (st != QCAR_OK)
			return core_error_at(err, st, "peaks");
		if (r->n_peaks[i] > QCAR_FREQ_MAX_PEAKS)
			r->n_peaks[i] = QCAR_FREQ_MAX_PEAKS;
	}
	o.n_outputs = QCAR_PAPER_BODE_OUTPUTS;
	memcpy(o.outputs, bode_outputs, sizeof bode_outputs);
	o.find_peaks = 0;   /* the peaks above are the paper's */
	if ((st = qcar_bode_study(&r->vehicle, &o, &r->bode, NULL)) != QCAR_OK)
		return core_error_at(err, st, "bode");
	r->bode_diff = 0.0;
	for (size_t k = 0; k < r->bode.n_outputs; k++)
		r->bode_diff = fmax(r->bode_diff, r->bode.max_conditioned[k] / DBL_EPSILON);
	return QCAR_OK;
}

/* The pulse and spectrum studies with their defaults: the paper's pulse.
 * The modal check is part of the paper's evidence: a vehicle without a
 * modal solution fails the stage. */
static qcar_status stage_time(qcar_paper_result *r, qcar_error *err)
{
	qcar_pulse_options po = qcar_pulse_options_default();
	qcar_status st = qcar_pulse_study(&r->vehicle, &po, &r->pulse, NULL);
	if (st == QCAR_OK)
		st = r->pulse.modal_status;
	if (st != QCAR_OK)
		return core_error_at(err, st, "pulse");
	qcar_fft_options fo = qcar_fft_options_default();
	if ((st = qcar_fft_study(&r->vehicle, &fo, &r->fft, NULL)) != QCAR_OK)
		return core_error_at(err, st, "fft");
	return QCAR_OK;
}

qcar_status qcar_paper_study(const qcar_vehicle *vehicle, qcar_paper_result *result,
                             qcar_error *err)
{
	core_error_at(err, QCAR_OK, NULL);
	if (result)
		memset(result, 0, sizeof *result);
	if (!vehicle || !result)
		return core_error_at(err, QCAR_EINVAL, "paper");
	result->vehicle = *vehicle;
	qcar_model model;
	qcar_status st = qcar_model_init(&model, vehicle);
	if (st != QCAR_OK)
		core_error_at(err, st, "vehicle");
	if (st == QCAR_OK)
		st = stage_modes(result, &model, err);
	if (st == QCAR_OK)
		st = stage_frequency(result, err);
	if (st == QCAR_OK)
		st = stage_time(result, err);
	if (st == QCAR_OK && (st = qcar_paper_judge(result)) != QCAR_OK)
		core_error_at(err, st, "paper");
	if (st != QCAR_OK)
		qcar_paper_result_free(result);
	return st;
}

/* Frequency of the highest of n peaks; 0 ("not found") when there is
 * none, or an unbounded one leaves no finite peak to rank. */
static double highest_peak_hz(const qcar_peak *p, size_t n)
{
	double best = 0.0, gain = 0.0;
	for (size_t i = 0; i < n; i++) {
		if (p[i].unbounded)
			return 0.0;
		if (p[i].gain > gain) {
			gain = p[i].gain;
			best = p[i].f_hz;
		}
	}
	return best;
}

/* The figures of the spectrum and of the pulse the claims read. */
static void gather_time_and_spectrum(const qcar_paper_result *r, qcar_evidence *e)
{
	/* A spectrum of a record that has not decayed is not accurate: its
	 * modes are no evidence. */
	const qcar_fft_result *sp = &r->fft;
	for (size_t i = 0; !sp->truncated && i < sp->n_found; i++) {
		const qcar_identified_mode *m = &sp->found[i];
		if (m->label == QCAR_MODE_BODY && e->fft_body_hz == 0.0)
			e->fft_body_hz = m->peak.f_hz;
		if (m->label == QCAR_MODE_WHEEL_HOP && e->fft_wheel_hz == 0.0)
			e->fft_wheel_hz = m->peak.f_hz;
	}
	const qcar_sim_summary *ps = &r->pulse.summary;
	const qcar_signal_summary *body = &ps->signal[QCAR_SIG_BODY];
	const qcar_signal_summary *wheel = &ps->signal[QCAR_SIG_WHEEL];
	e->pulse_amplitude_m = r->pulse.input.amplitude_m;
	e->pulse_start_s = r->pulse.input.start_s;
	e->pulse_end_s = ps->input_end_s;
	e->body_peak_m = body->max;
	e->body_settle_s = body->settle_time_s;
	e->settle_band_m = body->settle_band;
	e->body_extrema_after_end = body->extrema_outside_band;
	e->wheel_follow_rms = ps->wheel_follow_rms;
	e->body_follow_rms = ps->body_follow_rms;
	e->wheel_settle_s = wheel->settle_time_s;
	e->wheel_vel_peak = fabs(ps->signal[QCAR_SIG_WHEEL_VEL].peak);
	e->body_vel_peak = fabs(ps->signal[QCAR_SIG_BODY_VEL].peak);
	e->wheel_vel_rms = ps->signal[QCAR_SIG_WHEEL_VEL].rms;
	e->body_vel_rms = ps->signal[QCAR_SIG_BODY_VEL].rms;
}

/* Every cross-check with its bound; QCAR_ERANGE should they outgrow the
 * evidence. */
/* The bound of the modal check (see QCAR_PAPER_BOUND_MODAL_EPS). */
static double modal_bound(const qcar_paper_result *r)
{
	qcar_model model;
	if (qcar_model_init(&model, &r->vehicle) != QCAR_OK)
		return QCAR_PAPER_BOUND_MODAL;
	double norm = 0.0;
	for (int j = 0; j < QCAR_NSTATE; j++) {
		double col = 0.0;
		for (int i = 0; i < QCAR_NSTATE; i++)
			col += fabs(model.a[i][j]);
		norm = fmax(norm, col);
	}
	return fmax(QCAR_PAPER_BOUND_MODAL,
	            QCAR_PAPER_BOUND_MODAL_EPS * DBL_EPSILON * norm * r->pulse.duration_s);
}

/* The Dormand-Prince check, scaled: each signal's largest difference over
 * the largest value the terms it is made of reach, sum_j |C_sj| max |x_j|
 * + |D_s| max |q| (see QCAR_PAPER_BOUND_DOPRI); the largest over the
 * signals.  The states are the first QCAR_NSTATE signals. */
static double dopri_scaled(const qcar_paper_result *r)
{
	qcar_model model;
	if (qcar_model_init(&model, &r->vehicle) != QCAR_OK)
		return NAN;
	const qcar_sim_check *c = &r->pulse.dopri;
	double worst = 0.0;
	for (int s = 0; s < QCAR_SIG_COUNT; s++) {
		double scale = fabs(model.d[s]) * fabs(r->pulse.input.amplitude_m);
		for (int j = 0; j < QCAR_NSTATE; j++)
			scale += fabs(model.c[s][j]) * c->max_abs[j];
		double d = scale > 0.0 ? c->max_diff[s] / scale : c->max_diff[s];
		if (!(d <= worst))
			worst = d;   /* a NaN stays */
	}
	return worst;
}

/* The bound of the Dormand-Prince check: QCAR_PAPER_BOUND_DOPRI times
 * 1 + the largest number of radians (of e-folds, for a real pole) over
 * which a mode carries the integrator's local errors, min(wn T, 1/zeta). */
static double dopri_bound(const qcar_paper_result *r)
{
	const double t = r->pulse.duration_s;
	double growth = 0.0;
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &r->modes.pole[i];
		double turns = p->wn_rad_s * t;
		if (p->im == 0.0)
			turns = fmin(turns, 1.0);
		else if (p->zeta > 0.0)
			turns = fmin(turns, 1.0 / p->zeta);
		growth = fmax(growth, turns);
	}
	return QCAR_PAPER_BOUND_DOPRI * (1.0 + growth);
}

/* What sampling, the record's end and the window are computed to make of
 * the FFT's difference from H Q (qcar_fft_result), the worse of body and
 * wheel; the check's bound is QCAR_PAPER_BOUND_FFT beyond it. */
static double fft_known(const qcar_fft_result *f)
{
	double known = 0.0;
	for (int s = QCAR_FFT_BODY; s <= QCAR_FFT_WHEEL; s++)
		known = fmax(known, f->sampling_rel[s] + f->truncation_rel[s] + f->window_rel[s]);
	return known;
}

/* The FFT check's figure: NaN (missing evidence) when the record cannot
 * match H Q however right both are, truncated or with known effects beyond
 * the bound itself (an undamped or aliased mode). */
static double fft_value(const qcar_fft_result *f)
{
	if (f->truncated || !(fft_known(f) <= QCAR_PAPER_BOUND_FFT))
		return NAN;
	return fmax(f->agreement[QCAR_FFT_BODY].max_rel, f->agreement[QCAR_FFT_WHEEL].max_rel);
}

static qcar_status add_checks(const qcar_paper_result *r, qcar_evidence *e)
{
	const qcar_modes *m = &r->modes;
	const struct { const char *name; double value, bound; } checks[] = {
		{ "poles in the characteristic polynomial (eps)", m->max_poly_residual,
		  QCAR_PAPER_BOUND_POLY_EPS },
		{ "eigen residual (eps)", m->max_eig_residual, QCAR_PAPER_BOUND_EIG_EPS },
		{ "trace and determinant of A", fmax(m->trace_rel_error, m->det_rel_error),
		  QCAR_PAPER_BOUND_TRACE_DET },
		{ "Bode: closed form vs state space (eps x condition)", r->bode_diff,
		  QCAR_PAPER_BOUND_BODE_EPS },
		{ "pulse: exact vs modal solution", r->pulse.modal.max_rel_diff, modal_bound(r) },
		{ "pulse: exact vs Dormand-Prince (scaled)", dopri_scaled(r), dopri_bound(r) },
		{ "FFT vs H(j2pif)Q(f), body and wheel to 20 Hz", fft_value(&r->fft),
		  QCAR_PAPER_BOUND_FFT + fft_known(&r->fft) },
		{ "sensitivity: analytic vs central differences", r->sens_diff,
		  QCAR_PAPER_BOUND_SENS },
	};
	for (size_t i = 0; i < sizeof checks / sizeof checks[0]; i++) {
		qcar_status st = qcar_evidence_add_check(e, checks[i].name, checks[i].value,
		                                         checks[i].bound);
		if (st != QCAR_OK)
			return st;
	}
	return QCAR_OK;
}

qcar_status qcar_paper_judge(qcar_paper_result *r)
{
	if (!r)
		return QCAR_EINVAL;
	qcar_evidence *e = &r->evidence;
	memset(e, 0, sizeof *e);
	for (int i = 0; i < QCAR_NSTATE && e->n_oscillatory < 2; i++) {
		const qcar_pole *p = &r->modes.pole[i];
		if (p->im <= 0.0)
			continue;
		int k = e->n_oscillatory++;
		e->mode_fn_hz[k] = p->fn_hz;
		e->mode_label[k] = p->label;
		e->mode_body_energy[k] = p->body_energy;
	}
	e->bode_body_peak_hz = highest_peak_hz(r->peaks[0], r->n_peaks[0]);
	e->bode_wheel_peak_hz = highest_peak_hz(r->peaks[1], r->n_peaks[1]);
	for (size_t i = 0; i < r->n_peaks[0]; i++)
		e->bode_body_unbounded |= r->peaks[0][i].unbounded;
	for (size_t i = 0; i < r->n_peaks[1]; i++)
		e->bode_wheel_unbounded |= r->peaks[1][i].unbounded;
	gather_time_and_spectrum(r, e);
	qcar_status st = add_checks(r, e);
	if (st == QCAR_OK)
		st = qcar_claims_judge(e, r->claims);
	return st;
}

void qcar_paper_result_free(qcar_paper_result *result)
{
	if (!result)
		return;
	qcar_bode_result_free(&result->bode);
	qcar_pulse_result_free(&result->pulse);
	qcar_fft_result_free(&result->fft);
	memset(result, 0, sizeof *result);
}
