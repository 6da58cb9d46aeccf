/* number.c - strict decimal number parsing shared by the CLI and file readers. */
#include "core/core_private.h"

#include <ctype.h>
#include <errno.h>
#include <fenv.h>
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

qcar_status qcar_number_parse(const char *text, double *out)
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

	/* strtod raises FE_OVERFLOW (and FE_UNDERFLOW) as it sets ERANGE; a
	 * caller running with floating-point traps enabled would die of it.
	 * feholdexcept stops traps, fesetenv brings back the caller's
	 * environment, flags and traps as they were: the overflow is reported
	 * as QCAR_ERANGE instead. */
	fenv_t env;
	int held = feholdexcept(&env) == 0;
	errno = 0;
	double x = strtod(text, NULL);
	int range = errno;
	if (held)
		fesetenv(&env);
	errno = range;
	if (errno == ERANGE && isinf(x))
		return QCAR_ERANGE;
	*out = x;
	return QCAR_OK;
}
