/* input.c - road inputs: their kinds, values and the check of an input
 * against a grid. */
#include "time/time_private.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const kind_names[] = { "step", "pulse", "bump", "sine", "samples" };
enum { N_KINDS = sizeof kind_names / sizeof kind_names[0] };

const char *qcar_input_kind_name(qcar_input_kind kind)
{
	if ((int)kind < 0 || (int)kind >= N_KINDS)
		return NULL;
	return kind_names[kind];
}

qcar_status qcar_input_kind_from_name(const char *name, qcar_input_kind *kind)
{
	if (!name || !kind)
		return QCAR_EINVAL;
	for (int i = 0; i < N_KINDS; i++)
		if (strcmp(name, kind_names[i]) == 0) {
			*kind = (qcar_input_kind)i;
			return QCAR_OK;
		}
	return QCAR_EINVAL;
}

qcar_input qcar_input_paper(void)
{
	qcar_input in;
	memset(&in, 0, sizeof in);
	in.kind = QCAR_INPUT_PULSE;
	in.amplitude_m = 0.8;
	in.start_s = 1.0;
	in.width_s = 1.0;
	in.frequency_hz = 1.0;
	return in;
}

double qcar_input_value(const qcar_input *in, double t, double dt_s)
{
	if (!in || !(t >= 0.0))
		return 0.0;
	const double a = in->amplitude_m, t0 = in->start_s;
	switch (in->kind) {
	case QCAR_INPUT_STEP:
		return t >= t0 ? a : 0.0;
	case QCAR_INPUT_PULSE:
		return t >= t0 && t < t0 + in->width_s ? a : 0.0;
	case QCAR_INPUT_BUMP:
		/* sin(pi) would round to 1e-16, not 0: the end is excluded. */
		return t >= t0 && t < t0 + in->width_s ? a * sin(CORE_PI * (t - t0) / in->width_s)
		                                      : 0.0;
	case QCAR_INPUT_SINE:
		return t >= t0 ? a * sin(CORE_TWO_PI * in->frequency_hz * (t - t0)) : 0.0;
	case QCAR_INPUT_SAMPLES: {
		if (!in->samples || in->n_samples == 0 || !(dt_s > 0.0))
			return 0.0;
		double r = t / dt_s;
		if (r >= (double)(in->n_samples - 1))
			return in->samples[in->n_samples - 1];
		size_t k = (size_t)r;
		double f = r - (double)k;
		return in->samples[k] + f * (in->samples[k + 1] - in->samples[k]);
	}
	}
	return 0.0;
}

size_t time_sim_steps(double dt, double duration)
{
	return (size_t)floor(duration / dt + TIME_GRID_SNAP);
}

/* The check of a sampled input: enough finite samples for the run. */
static qcar_status validate_samples(const qcar_input *in, double dt, double duration,
                                    qcar_error *err)
{
	size_t need = time_sim_steps(dt, duration) + 1;
	if (!in->samples || in->n_samples < need)
		return core_error_set(err, QCAR_EINVAL, "samples", "%zu given where the run needs %zu",
				      in->samples ? in->n_samples : 0, need);
	for (size_t k = 0; k < need; k++)
		if (!isfinite(in->samples[k]))
			return core_error_set(err, QCAR_EINVAL, "samples", "sample %zu is not finite", k);
	return QCAR_OK;
}

/* The check of a shaped input's start, width and frequency. */
static qcar_status validate_shape(const qcar_input *in, double dt, double duration,
                                  qcar_error *err)
{
	const char *kind = kind_names[in->kind];
	if (!isfinite(in->start_s) || in->start_s < 0.0 || in->start_s >= duration)
		return core_error_set(err, QCAR_EINVAL, "start", "the input must start inside [0, %g) s",
				      duration);
	if (in->kind == QCAR_INPUT_PULSE || in->kind == QCAR_INPUT_BUMP) {
		if (!isfinite(in->width_s) || !(in->width_s > 0.0))
			return core_error_set(err, QCAR_EINVAL, "width", "must be finite and > 0");
		if (in->start_s + in->width_s > duration * (1.0 + 1e-12))
			return core_error_set(err, QCAR_ERANGE, "width", "the %s from %g s to %g s ends "
					      "after the duration %g s", kind, in->start_s,
					      in->start_s + in->width_s, duration);
		if (in->kind == QCAR_INPUT_BUMP && in->width_s < 2.0 * dt)
			return core_error_set(err, QCAR_ERANGE, "width", "a bump needs at least 2 dt = %g s",
					      2.0 * dt);
	}
	if (in->kind == QCAR_INPUT_SINE) {
		if (!isfinite(in->frequency_hz) || !(in->frequency_hz > 0.0))
			return core_error_set(err, QCAR_EINVAL, "frequency", "must be finite and > 0");
		if (!(CORE_TWO_PI * in->frequency_hz * dt < CORE_PI))
			return core_error_set(err, QCAR_ERANGE, "frequency", "must be below the Nyquist "
					      "frequency 1/(2 dt) = %g Hz", 0.5 / dt);
	}
	return QCAR_OK;
}

qcar_status qcar_input_validate(const qcar_input *in, double dt, double duration,
                                qcar_error *err)
{
	core_error_clear(err);
	if (!in)
		return QCAR_EINVAL;
	if (!isfinite(dt) || !(dt > 0.0))
		return core_error_set(err, QCAR_EINVAL, "dt", "must be finite and > 0");
	if (!isfinite(duration) || !(duration > 0.0))
		return core_error_set(err, QCAR_EINVAL, "duration", "must be finite and > 0");
	if (dt > duration)
		return core_error_set(err, QCAR_EINVAL, "dt", "must not exceed the duration %g s",
				      duration);
	if (!(duration / dt + 1.0 <= (double)QCAR_SIM_MAX_STEPS))
		return core_error_set(err, QCAR_ERANGE, "duration", "%.6g s at dt %.6g s is %.4g steps, "
				      "more than the limit of %ld", duration, dt, duration / dt,
				      QCAR_SIM_MAX_STEPS);
	if ((int)in->kind < 0 || (int)in->kind >= N_KINDS)
		return core_error_set(err, QCAR_EINVAL, "kind", "unknown input kind %d", (int)in->kind);
	if (!isfinite(in->amplitude_m))
		return core_error_set(err, QCAR_EINVAL, "amplitude", "must be finite");
	return in->kind == QCAR_INPUT_SAMPLES ? validate_samples(in, dt, duration, err)
	                                      : validate_shape(in, dt, duration, err);
}
