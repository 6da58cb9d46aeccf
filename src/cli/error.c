/* error.c - the program's one error record: the first error wins, main
 * prints it. */
#include "cli.h"

#include <stdarg.h>
#include <string.h>

static struct {
	int set;
	char line[512];
} last_error;

int cli_error(int code, const char *where, const char *fmt, ...)
{
	if (last_error.set)
		return code;
	last_error.set = 1;
	int n = snprintf(last_error.line, sizeof last_error.line, "qcar: error: %s: ", where);
	if (n < 0 || (size_t)n >= sizeof last_error.line)
		n = 0;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(last_error.line + n, sizeof last_error.line - (size_t)n, fmt, ap);
	va_end(ap);
	/* One line of text, whatever the value contained: no line end, and no
	 * control character for a terminal to act on (an escape sequence
	 * among a file's bytes); UTF-8 passes. */
	for (char *p = last_error.line; *p; p++)
		if ((unsigned char)*p < 0x20 || *p == 0x7f)
			*p = ' ';
	return code;
}

/* Input errors: bad values (a vehicle parameter out of its range among
 * them) and bad files. */
static int is_input_error(qcar_status status)
{
	switch (status) {
	case QCAR_EINVAL: case QCAR_ESYNTAX: case QCAR_ERANGE: case QCAR_EFILE: case QCAR_EPARSE:
		return 1;
	default:
		break;
	}
	for (int p = 0; p < QCAR_PARAM_COUNT; p++)
		if (qcar_param_describe((qcar_param)p)->invalid == status)
			return 1;
	return 0;
}

int cli_status_error(qcar_status status, const char *where)
{
	return cli_error(is_input_error(status) ? CLI_USAGE : CLI_RUNTIME, where, "%s",
	                 qcar_strerror(status));
}

int cli_vehicle_error(qcar_status status)
{
	/* Each parameter valid, the model not representable: say so, not
	 * merely that a result is not finite. */
	if (status == QCAR_ENONFINITE)
		return cli_error(CLI_RUNTIME, "vehicle", "parameter ratios beyond double precision: "
		                 "the state matrix overflows");
	return cli_status_error(status, "vehicle");
}

int cli_study_error(qcar_status status, const qcar_error *err, const char *stage,
                    const cli_option *options)
{
	char where[64];
	snprintf(where, sizeof where, "%s", err && err->field ? err->field : stage);
	if (strcmp(where, "vehicle") == 0 && !(err && err->message[0]))
		return cli_vehicle_error(status);
	for (const cli_option *o = options; o && o->name; o++)
		if (strcmp(where, o->name) == 0)
			snprintf(where, sizeof where, "--%s", o->name);
	int code = is_input_error(status) ? CLI_USAGE : CLI_RUNTIME;
	if (err && err->message[0])
		return cli_error(code, where, "%s", err->message);
	return cli_error(code, where, "%s", qcar_strerror(status));
}

void cli_error_reset(void)
{
	last_error.set = 0;
	last_error.line[0] = '\0';
}

void cli_report(void)
{
	if (last_error.set)
		fprintf(stderr, "%s\n", last_error.line);
}
