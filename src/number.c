/* number.c - strict decimal number parsing shared by the CLI and file readers. */
#include "internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>

static const char *digits(const char *p, int *count)
{
	*count = 0;
	while (isdigit((unsigned char)*p)) {
		p++;
		(*count)++;
	}
	return p;
}

qcar_status qcar_parse_number(const char *text, double *out)
{
	if (!text || !out)
		return QCAR_EINVAL;
	/* Check the grammar first: strtod alone would take hex, nan and inf. */
	const char *p = text;
	int n_int, n_frac = 0, n_exp;
	if (*p == '+' || *p == '-')
		p++;
	p = digits(p, &n_int);
	if (*p == '.')
		p = digits(p + 1, &n_frac);
	if (n_int + n_frac == 0)
		return QCAR_ESYNTAX;
	if (*p == 'e' || *p == 'E') {
		p++;
		if (*p == '+' || *p == '-')
			p++;
		p = digits(p, &n_exp);
		if (n_exp == 0)
			return QCAR_ESYNTAX;
	}
	if (*p != '\0')
		return QCAR_ESYNTAX;

	errno = 0;
	double x = strtod(text, NULL);
	if (errno == ERANGE && isinf(x))
		return QCAR_ERANGE;
	*out = x;
	return QCAR_OK;
}
