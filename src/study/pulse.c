/* pulse.c - the pulse study: one road input simulated exactly, with its
 * summary and the modal and Dormand-Prince cross-checks. */
#include "core/core_private.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const qcar_signal base_columns[QCAR_PULSE_BASE_COLUMNS] = {
	QCAR_SIG_WHEEL, QCAR_SIG_BODY, QCAR_SIG_WHEEL_VEL, QCAR_SIG_BODY_VEL,
	QCAR_SIG_WHEEL_ACC, QCAR_SIG_BODY_ACC,
};

qcar_pulse_options qcar_pulse_options_default(void)
{
	qcar_pulse_options o;
	memset(&o, 0, sizeof o);
	o.input = qcar_input_paper();
	o.duration_s = QCAR_PULSE_DEFAULT_DURATION_S;
	o.dt_s = QCAR_PULSE_DEFAULT_DT_S;
	o.summary = 1;
	o.checks = 1;
	return o;
}

/* Whether column may follow the base columns and the first n_extra. */
static int column_free(const qcar_signal *extra, int n_extra, qcar_signal column)
{
	if ((int)column < 0 || (int)column >= QCAR_SIG_COUNT)
		return 0;
	for (int i = 0; i < QCAR_PULSE_BASE_COLUMNS; i++)
		if (base_columns[i] == column)
			return 0;
	for (int i = 0; i < n_extra; i++)
		if (extra[i] == column)
			return 0;
	return 1;
}

qcar_status qcar_pulse_add_column(qcar_pulse_options *o, qcar_signal column)
{
	if (!o || o->n_extra < 0 || o->n_extra >= QCAR_SIG_COUNT ||
	    !column_free(o->extra, o->n_extra, column))
		return QCAR_EINVAL;
	o->extra[o->n_extra++] = column;
	return QCAR_OK;
}

/* The columns of the run, after checking the extra ones. */
static qcar_status set_columns(qcar_pulse_result *r, qcar_error *err)
{
	const qcar_pulse_options *o = &r->options;
	if (o->n_extra < 0 || o->n_extra > QCAR_SIG_COUNT - QCAR_PULSE_BASE_COLUMNS)
		return core_error_set(err, QCAR_EINVAL, "extra", "%d extra columns", o->n_extra);
	for (int i = 0; i < o->n_extra; i++) {
		if (!column_free(o->extra, i, o->extra[i])) {
			const char *name = qcar_signal_name(o->extra[i]);
			return name ? core_error_set(err, QCAR_EINVAL, "extra", "signal '%s' is already a column",
						     name)
						     : core_error_set(err, QCAR_EINVAL, "extra", "unknown signal %d",
						     (int)o->extra[i]);
		}
	}
	r->n_columns = 0;
	for (int i = 0; i < QCAR_PULSE_BASE_COLUMNS; i++)
		r->column[r->n_columns++] = base_columns[i];
	for (int i = 0; i < o->n_extra; i++)
		r->column[r->n_columns++] = o->extra[i];
	return QCAR_OK;
}

/* With a profile, the input, dt and duration of the run become its own. */
static qcar_status resolve_input(qcar_pulse_result *r, qcar_error *err)
{
	const qcar_pulse_options *o = &r->options;
	if (!o->profile_path)
		return QCAR_OK;
	qcar_status st = qcar_profile_read(o->profile_path, &r->profile, err);
	if (st != QCAR_OK) {
		if (err)
			err->field = "profile";
		return st;
	}
	const qcar_profile *pr = &r->profile;
	if (o->duration_s > 0.0 && o->duration_s > pr->span_s * (1.0 + QCAR_PULSE_SPAN_TOL))
		return core_error_set(err, QCAR_EINVAL, "duration", "longer than the profile (%.10g s)",
				      pr->span_s);
	r->duration_s = o->duration_s > 0.0 ? o->duration_s : pr->span_s;
	r->dt_s = pr->dt_s;
	memset(&r->input, 0, sizeof r->input);
	r->input.kind = QCAR_INPUT_SAMPLES;
	r->input.samples = pr->q;
	r->input.n_samples = pr->n;
	/* The scale of the bands and ratios: the largest |q|. */
	for (size_t i = 0; i < pr->n; i++)
		r->input.amplitude_m = fmax(r->input.amplitude_m, fabs(pr->q[i]));
	return QCAR_OK;
}

/* The two cross-checks against the exact run of r->plan. */
static qcar_status run_checks(qcar_pulse_result *r, qcar_error *err)
{
	const qcar_input_kind k = r->input.kind;
	r->modal_status = QCAR_EINVAL;   /* step and pulse only */
	if (k == QCAR_INPUT_STEP || k == QCAR_INPUT_PULSE) {
		qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
		if (!ws)
			return core_error_set(err, QCAR_ENOMEM, "modal check", "cannot set up the eigen-solver");
		r->modal_status = qcar_sim_check_modal(&r->plan, &r->modal, ws);
		qcar_modes_workspace_free(ws);
		/* A defective A has no modal solution: reported, not an error. */
		if (r->modal_status != QCAR_OK && r->modal_status != QCAR_ELAPACK)
			return core_error_set(err, r->modal_status, "modal check", "%s",
					      qcar_strerror(r->modal_status));
	}
	qcar_status st = qcar_sim_check_dopri(&r->plan, QCAR_SIM_DOPRI_RTOL, QCAR_SIM_DOPRI_ATOL,
	                                      &r->dopri);
	if (st != QCAR_OK)
		return core_error_set(err, st, "Dormand-Prince check", "%s", qcar_strerror(st));
	r->has_checks = 1;
	return QCAR_OK;
}

qcar_status qcar_pulse_study(const qcar_vehicle *vehicle, const qcar_pulse_options *options,
                             qcar_pulse_result *result, qcar_error *err)
{
	core_error_clear(err);
	if (result)
		memset(result, 0, sizeof *result);
	if (!vehicle || !options || !result)
		return QCAR_EINVAL;
	qcar_pulse_result *r = result;
	r->options = *options;
	r->vehicle = *vehicle;
	r->input = options->input;
	r->dt_s = options->dt_s;
	r->duration_s = options->duration_s;
	r->modal_status = QCAR_EINVAL;
	qcar_model model;
	qcar_status st = qcar_model_init(&model, vehicle);
	if (st != QCAR_OK)
		return core_error_set(err, st, "vehicle", "%s", qcar_strerror(st));
	if ((st = set_columns(r, err)) != QCAR_OK || (st = resolve_input(r, err)) != QCAR_OK)
		return st;
	st = qcar_sim_plan_init(&r->plan, &model, &r->input, r->dt_s, r->duration_s, err);
	if (st != QCAR_OK) {
		if (err && !err->field)
			err->field = "simulation";
		return st;
	}
	if (options->summary) {
		if ((st = qcar_sim_summarize(&r->plan, &r->summary)) != QCAR_OK)
			return core_error_set(err, st, "summary", "%s", qcar_strerror(st));
		r->has_summary = 1;
	}
	if (options->checks && (st = run_checks(r, err)) != QCAR_OK)
		return st;
	return QCAR_OK;
}

void qcar_pulse_result_free(qcar_pulse_result *result)
{
	if (!result)
		return;
	qcar_profile_free(&result->profile);
	memset(result, 0, sizeof *result);
}
