/* pulse_options.c - the road input's options of qcar pulse and qcar fft,
 * and the messages for the failures of their studies. */
#include "cli.h"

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
	return cli_error(CLI_USAGE, where, "unexpected option");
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

int cli_pulse_fail(const cli_pulse_args *a, const qcar_pulse_result *r, qcar_status st,
                   const qcar_error *err)
{
	const char *field = err->field, *profile = r->options.profile_path;
	const qcar_input *in = &r->input;
	const double dt = r->dt_s, duration = r->duration_s;
	if (!field)
		return cli_status_error(st, "pulse");
	if (strcmp(field, "vehicle") == 0)
		return cli_status_error(st, "vehicle");
	if (strcmp(field, "profile") == 0)
		return file_fail(profile, st, err);
	if (strcmp(field, "extra") == 0)
		return cli_error(CLI_USAGE, "--extra", "%s", err->message);
	if (strcmp(field, "samples") == 0)
		return cli_error(CLI_USAGE, profile ? profile : "--input-file", "%s",
		                 a->given[CLI_PULSE_DURATION] ? "shorter than --duration"
		                                              : "a value is not finite");
	switch (option_of(field)) {
	case CLI_PULSE_DT:
		return cli_error(CLI_USAGE, "--dt", "must not exceed the duration %g s, got '%s'",
		                 duration, a->text[CLI_PULSE_DT]);
	case CLI_PULSE_DURATION:
		if (st == QCAR_EINVAL && profile)
			return cli_error(CLI_USAGE, "--duration", "longer than the profile in %s "
			                 "(%.10g s), got '%s'", profile, r->profile.span_s,
			                 a->text[CLI_PULSE_DURATION]);
		return cli_error(CLI_USAGE, profile && !a->given[CLI_PULSE_DURATION] ? profile
		                                                                     : "--duration",
		                 "%.6g s at dt %.6g s is %.4g steps, more than the limit of 10^9",
		                 duration, dt, duration / dt);
	case CLI_PULSE_START:
		return cli_error(CLI_USAGE, "--start",
		                 "the input must start inside the window [0, %g) s, got '%s'",
		                 duration, a->text[CLI_PULSE_START]);
	case CLI_PULSE_WIDTH:
		if (in->width_s < 2.0 * dt)
			return cli_error(CLI_USAGE, "--width", "a bump needs at least 2 dt = %g s, got "
			                 "'%s'", 2.0 * dt, a->text[CLI_PULSE_WIDTH]);
		return cli_error(CLI_USAGE, "--width",
		                 "the %s from %g s to %g s ends after the duration %g s",
		                 qcar_input_kind_name(in->kind), in->start_s,
		                 in->start_s + in->width_s, duration);
	case CLI_PULSE_FREQUENCY:
		return cli_error(CLI_USAGE, "--frequency",
		                 "must be below the Nyquist frequency 1/(2 dt) = %g Hz, got '%s'",
		                 0.5 / dt, a->text[CLI_PULSE_FREQUENCY]);
	case CLI_PULSE_AMPLITUDE: case CLI_PULSE_INPUT:
		return cli_error(CLI_USAGE, field, "%s", qcar_strerror(st));
	}
	return cli_status_error(st, "pulse");   /* a stage of the study */
}

int cli_fft_fail(const cli_pulse_args *a, const qcar_fft_options *o, qcar_status st,
                 const qcar_error *err)
{
	const char *field = err->field;
	if (!field)
		return cli_status_error(st, "fft");
	if (strcmp(field, "vehicle") == 0)
		return cli_status_error(st, "vehicle");
	if (strcmp(field, "pad") == 0 && st == QCAR_ERANGE)
		return cli_error(CLI_USAGE, "--pad", "%s, got '%ld'", err->message, o->pad);
	if (strcmp(field, "simulation") == 0 || strcmp(field, "spectrum") == 0 ||
	    strcmp(field, "modes") == 0)
		return cli_error(CLI_RUNTIME, "fft", "%s", qcar_strerror(st));
	const int i = option_of(field);
	if (i < 0 || i > CLI_PULSE_DT)
		return cli_status_error(st, "fft");
	const char *opt = option_names[i], *text = a->text[i];
	switch (i) {
	case CLI_PULSE_DT:
		if (st == QCAR_ERANGE)   /* more samples than the transform takes */
			return cli_error(CLI_USAGE, opt, "%s, got '%s'", err->message, text);
		return cli_error(CLI_USAGE, opt, "must be > 0 and at most the duration, got '%s'",
		                 text);
	case CLI_PULSE_DURATION:
		if (st == QCAR_ERANGE)
			return cli_error(CLI_USAGE, opt, "too many samples for dt, got '%s'", text);
		break;
	case CLI_PULSE_START:
		return cli_error(CLI_USAGE, opt, "must be below the duration, got '%s'", text);
	case CLI_PULSE_WIDTH:
		if (st == QCAR_ERANGE)
			return cli_error(CLI_USAGE, opt, "the pulse must end inside the record "
			                 "(start + width <= duration), got '%s'", text);
		break;
	}
	return cli_error(CLI_USAGE, opt, "%s, got '%s'", qcar_strerror(st), text);
}
