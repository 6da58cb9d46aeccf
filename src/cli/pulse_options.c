/* pulse_options.c - the road input's options of qcar pulse and qcar fft,
 * and the messages for the failures of their studies. */
#include "cli.h"

#include <math.h>
#include <string.h>

static const char *const option_names[CLI_PULSE_N] = {
	"--amplitude", "--width", "--start", "--duration", "--dt", "--input", "--frequency",
};

void cli_pulse_args_init(cli_pulse_args *a, const char *const default_text[CLI_PULSE_N])
{
	memset(a, 0, sizeof *a);
	a->input = qcar_input_paper();
	a->duration_s = QCAR_PULSE_DEFAULT_DURATION_S;
	a->dt_s = QCAR_PULSE_DEFAULT_DT_S;
	for (int i = 0; i < CLI_PULSE_N; i++)
		a->text[i] = default_text[i];
}

int cli_pulse_is_option(const cli_option *opt)
{
	return opt->id >= CLI_PULSE_ID(0) && opt->id < CLI_PULSE_ID(CLI_PULSE_N);
}

int cli_pulse_on_option(cli_pulse_args *a, const cli_option *opt, const char *value)
{
	const int i = opt->id - CLI_PULSE_ID(0);
	const char *where = option_names[i];
	a->text[i] = value;
	a->given[i] = 1;
	qcar_input *in = &a->input;
	switch (i) {
	case CLI_PULSE_AMPLITUDE: return cli_number(where, value, &in->amplitude_m);
	case CLI_PULSE_WIDTH:     return cli_positive(where, value, &in->width_s);
	case CLI_PULSE_START:     return cli_nonnegative(where, value, &in->start_s);
	case CLI_PULSE_DURATION:  return cli_positive(where, value, &a->duration_s);
	case CLI_PULSE_DT:        return cli_positive(where, value, &a->dt_s);
	case CLI_PULSE_FREQUENCY: return cli_positive(where, value, &in->frequency_hz);
	case CLI_PULSE_INPUT: {
		qcar_input_kind k;
		/* Samples come from --input-file, not by name. */
		if (qcar_input_kind_from_name(value, &k) != QCAR_OK || k == QCAR_INPUT_SAMPLES)
			return cli_error(CLI_USAGE, where, "expected step, pulse, bump or sine, got '%s'",
			                 value);
		in->kind = k;
		return CLI_OK;
	}
	}
	return cli_unexpected_option(opt);
}

/* The option of the table a study's field names, or -1. */
static int option_of(const char *field)
{
	static const char *const fields[CLI_PULSE_N] = {
		"amplitude", "width", "start", "duration", "dt", "kind", "frequency",
	};
	for (int i = 0; field && i < CLI_PULSE_N; i++)
		if (strcmp(field, fields[i]) == 0)
			return i;
	return -1;
}

/* A file's error at where[:line]. */
static int file_fail(const char *path, qcar_status st, const qcar_error *err)
{
	char where[512];
	if (err->line > 0)
		snprintf(where, sizeof where, "%s:%d", path, err->line);
	else
		snprintf(where, sizeof where, "%s", path);
	return cli_error(st == QCAR_ENOMEM ? CLI_RUNTIME : CLI_USAGE, where, "%s",
	                 err->message[0] ? err->message : qcar_strerror(st));
}

/* A limit printed to 6 digits on its allowed side, so that the value
 * printed is itself accepted. */
static double allowed(double limit, int above)
{
	if (!(limit > 0.0) || !isfinite(limit))
		return limit;
	const double unit = pow(10.0, floor(log10(limit)) - 5.0);
	return above ? ceil(limit / unit * (1.0 - 1e-12)) * unit
	             : floor(limit / unit * (1.0 + 1e-12)) * unit;
}

/* Of two options in one limit, the one to blame: the first unless only
 * the second was typed (the user changes what they typed). */
static int blame(const cli_pulse_args *a, int first, int second)
{
	return a->given[first] || !a->given[second] ? first : second;
}

/* "--OPT: WHAT; must be LIMIT, got 'TEXT'" for the option i. */
static int say(const cli_pulse_args *a, int i, const char *what, const char *limit_fmt,
               double limit)
{
	char must[128];
	snprintf(must, sizeof must, limit_fmt, limit);
	return cli_error(CLI_USAGE, option_names[i], "%s%smust be %s, got '%s'", what,
	                 *what ? "; " : "", must, a->text[i]);
}

/* The messages of the limits pulse and fft share: the record (dt,
 * duration), the input inside it.  Each names the option the user can
 * change and its limit; -1 for a field that is not one of them. */
static int window_fail(const cli_pulse_args *a, const qcar_input *in, double dt,
                       double duration, qcar_status st, const char *field)
{
	char what[192];
	const char *kind = qcar_input_kind_name(in->kind);
	const double end = in->start_s + in->width_s;
	int i;
	switch (option_of(field)) {
	case CLI_PULSE_DT:
		if (blame(a, CLI_PULSE_DT, CLI_PULSE_DURATION) == CLI_PULSE_DT)
			return say(a, CLI_PULSE_DT, "", "at most the duration %g s", duration);
		return say(a, CLI_PULSE_DURATION, "", "at least dt = %g s", dt);
	case CLI_PULSE_DURATION:
		if (st != QCAR_ERANGE)
			return -1;
		snprintf(what, sizeof what, "%.6g s at dt %.6g s is %.4g steps, more than the "
		         "limit of 10^9", duration, dt, duration / dt);
		if (blame(a, CLI_PULSE_DT, CLI_PULSE_DURATION) == CLI_PULSE_DT)
			return say(a, CLI_PULSE_DT, what, "at least %g s",
			           allowed(duration / (double)(QCAR_SIM_MAX_STEPS - 1), 1));
		return say(a, CLI_PULSE_DURATION, what, "at most %g s",
		           allowed(dt * (double)(QCAR_SIM_MAX_STEPS - 1), 0));
	case CLI_PULSE_START:
		if (blame(a, CLI_PULSE_START, CLI_PULSE_DURATION) == CLI_PULSE_START)
			return say(a, CLI_PULSE_START, "", "below the duration %g s", duration);
		return say(a, CLI_PULSE_DURATION, "", "more than the start %g s of the input",
		           in->start_s);
	case CLI_PULSE_WIDTH:
		if (in->kind == QCAR_INPUT_BUMP && in->width_s < 2.0 * dt) {
			if (blame(a, CLI_PULSE_WIDTH, CLI_PULSE_DT) == CLI_PULSE_WIDTH)
				return say(a, CLI_PULSE_WIDTH, "", "at least 2 dt = %g s for a bump",
				           2.0 * dt);
			return say(a, CLI_PULSE_DT, "", "at most half the bump's width, %g s",
			           allowed(0.5 * in->width_s, 0));
		}
		snprintf(what, sizeof what, "the %s from %g s to %g s ends after the duration %g s",
		         kind, in->start_s, end, duration);
		i = a->given[CLI_PULSE_WIDTH] ? CLI_PULSE_WIDTH
		  : a->given[CLI_PULSE_START] ? CLI_PULSE_START
		  : a->given[CLI_PULSE_DURATION] ? CLI_PULSE_DURATION : CLI_PULSE_WIDTH;
		if (i == CLI_PULSE_DURATION)
			return say(a, i, what, "at least its end, %g s", allowed(end, 1));
		return say(a, i, what, "at most %g s", allowed(i == CLI_PULSE_WIDTH
		           ? duration - in->start_s : duration - in->width_s, 0));
	case CLI_PULSE_FREQUENCY:
		if (blame(a, CLI_PULSE_FREQUENCY, CLI_PULSE_DT) == CLI_PULSE_FREQUENCY)
			return say(a, CLI_PULSE_FREQUENCY, "", "below the Nyquist frequency "
			           "1/(2 dt) = %g Hz", 0.5 / dt);
		return say(a, CLI_PULSE_DT, "", "below 1/(2 frequency) = %g s", 0.5 / in->frequency_hz);
	}
	return -1;
}

int cli_pulse_fail(const cli_pulse_args *a, const qcar_pulse_result *r, qcar_status st,
                   const qcar_error *err)
{
	const char *field = err->field, *profile = r->options.profile_path;
	const double dt = r->dt_s, duration = r->duration_s;
	int rc;
	if (!field)
		return cli_status_error(st, "pulse");
	if (strcmp(field, "vehicle") == 0)
		return cli_vehicle_error(st);
	if (strcmp(field, "profile") == 0)
		return file_fail(profile, st, err);
	if (strcmp(field, "extra") == 0)
		return cli_error(CLI_USAGE, "--extra", "%s", err->message);
	if (strcmp(field, "samples") == 0)
		return cli_error(CLI_USAGE, profile ? profile : "--input-file", "%s",
		                 a->given[CLI_PULSE_DURATION] ? "shorter than --duration"
		                                              : "a value is not finite");
	if (profile && option_of(field) == CLI_PULSE_DURATION) {
		if (st == QCAR_EINVAL)
			return cli_error(CLI_USAGE, "--duration", "longer than the profile in %s "
			                 "(%.10g s), got '%s'", profile, r->profile.span_s,
			                 a->text[CLI_PULSE_DURATION]);
		if (!a->given[CLI_PULSE_DURATION])   /* the file's own length and spacing */
			return cli_error(CLI_USAGE, profile, "%.6g s at dt %.6g s is %.4g steps, "
			                 "more than the limit of 10^9", duration, dt, duration / dt);
	}
	if ((rc = window_fail(a, &r->input, dt, duration, st, field)) >= 0)
		return rc;
	if (option_of(field) >= 0)
		return cli_error(CLI_USAGE, option_names[option_of(field)], "%s", qcar_strerror(st));
	return cli_status_error(st, "pulse");   /* a stage of the study */
}

/* The fft's limit on samples x pad, with what it costs (measured: a
 * record of QCAR_FFT_MAX_POINTS samples peaks at 764 MB resident). */
#define FFT_LIMIT_TEXT "the limit of %ld points (about 0.8 GB)"

int cli_fft_fail(const cli_pulse_args *a, const qcar_fft_options *o, qcar_status st,
                 const qcar_error *err)
{
	const char *field = err->field;
	if (!field)
		return cli_status_error(st, "fft");
	if (strcmp(field, "vehicle") == 0)
		return cli_vehicle_error(st);
	const double samples = floor(o->duration_s / o->dt_s + 1e-9) + 1.0;
	char what[160];
	if (strcmp(field, "pad") == 0 && st == QCAR_ERANGE) {
		snprintf(what, sizeof what, "%.0f samples x %ld exceed " FFT_LIMIT_TEXT, samples,
		         o->pad, QCAR_FFT_MAX_POINTS);
		return cli_error(CLI_USAGE, "--pad", "%s; must be at most %.0f, got '%ld'", what,
		                 floor((double)QCAR_FFT_MAX_POINTS / samples), o->pad);
	}
	if (strcmp(field, "simulation") == 0 || strcmp(field, "spectrum") == 0 ||
	    strcmp(field, "modes") == 0)
		return cli_error(CLI_RUNTIME, "fft", "%s", qcar_strerror(st));
	/* Too many steps for the run is too many for the transform, whose
	 * limit is the lower: name that one. */
	if ((strcmp(field, "dt") == 0 || strcmp(field, "duration") == 0) && st == QCAR_ERANGE) {
		const double most = (double)QCAR_FFT_MAX_POINTS - 1.0;
		snprintf(what, sizeof what, "%.0f samples exceed " FFT_LIMIT_TEXT, samples,
		         QCAR_FFT_MAX_POINTS);
		if (blame(a, CLI_PULSE_DT, CLI_PULSE_DURATION) == CLI_PULSE_DT)
			return say(a, CLI_PULSE_DT, what, "at least %g s",
			           allowed(o->duration_s / most, 1));
		return say(a, CLI_PULSE_DURATION, what, "at most %g s", allowed(o->dt_s * most, 0));
	}
	int rc = window_fail(a, &o->input, o->dt_s, o->duration_s, st, field);
	if (rc >= 0)
		return rc;
	const int i = option_of(field);
	if (i < 0 || i > CLI_PULSE_DT)
		return cli_status_error(st, "fft");
	return cli_error(CLI_USAGE, option_names[i], "%s, got '%s'", qcar_strerror(st), a->text[i]);
}
