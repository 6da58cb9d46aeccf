/* values.c - option values: numbers and counts, refused with the option's
 * name and the text given. */
#include "cli.h"

#include <string.h>

int cli_number(const char *opt, const char *value, double *out)
{
	qcar_status st = qcar_number_parse(value, out);
	if (st == QCAR_ESYNTAX)
		return cli_error(CLI_USAGE, opt, "expected a decimal number, got '%s'", value);
	if (st != QCAR_OK)
		return cli_error(CLI_USAGE, opt, "number out of range: '%s'", value);
	if (*out == 0.0)
		*out = 0.0;   /* "-0" means zero */
	return CLI_OK;
}

int cli_positive(const char *opt, const char *value, double *out)
{
	double x;
	int rc = cli_number(opt, value, &x);
	if (rc)
		return rc;
	if (!(x > 0.0))
		return cli_error(CLI_USAGE, opt, "must be > 0, got '%s'", value);
	*out = x;
	return CLI_OK;
}

int cli_nonnegative(const char *opt, const char *value, double *out)
{
	double x;
	int rc = cli_number(opt, value, &x);
	if (rc)
		return rc;
	if (!(x >= 0.0))
		return cli_error(CLI_USAGE, opt, "must be >= 0, got '%s'", value);
	*out = x;
	return CLI_OK;
}

int cli_param_value(const char *opt, qcar_param param, const char *value, double *out)
{
	double x;
	int rc = cli_number(opt, value, &x);
	if (rc)
		return rc;
	if (qcar_param_check(param, x) != QCAR_OK)
		return cli_error(CLI_USAGE, opt, "must be %s, got '%s'",
		                 qcar_param_describe(param)->bound_text, value);
	*out = x;
	return CLI_OK;
}

int cli_count(const char *opt, const char *value, long min, long max, long *out)
{
	const char *p = value;
	if (*p == '+')
		p++;
	long n = 0;
	int digits = 0;
	for (; *p >= '0' && *p <= '9'; p++, digits++) {
		if (n > (max - (*p - '0')) / 10) {
			n = max + 1L;   /* saturate: reported as out of range below */
			while (p[1] >= '0' && p[1] <= '9')
				p++;
			p++;
			digits++;
			break;
		}
		n = n * 10 + (*p - '0');
	}
	if (!digits || *p)
		return cli_error(CLI_USAGE, opt, "expected a whole number, got '%s'", value);
	if (n < min || n > max)
		return cli_error(CLI_USAGE, opt, "must be between %ld and %ld, got '%s'", min, max,
		                 value);
	*out = n;
	return CLI_OK;
}

int cli_road_option(const char *name, const char *value, qcar_road *road, int *has_class,
                    int *has_gd0)
{
	if (!strcmp(name, "speed"))
		return cli_positive("--speed", value, &road->speed_m_s);
	if (!strcmp(name, "gd0")) {
		*has_gd0 = 1;
		return cli_positive("--gd0", value, &road->gd0_m3);
	}
	qcar_road_class cls;
	if (qcar_road_class_from_name(value, &cls) != QCAR_OK)
		return cli_error(CLI_USAGE, "--class", "unknown class '%s' (A to H)", value);
	road->gd0_m3 = qcar_road_class_gd0(cls);
	*has_class = 1;
	return CLI_OK;
}

int cli_road_given(int has_class, int has_gd0)
{
	if (has_class && has_gd0)
		return cli_error(CLI_USAGE, "--gd0", "not with --class (both set Gd(n0))");
	return CLI_OK;
}
