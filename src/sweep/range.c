/* range.c - one parameter's values: the text of a range read, and its
 * values with exact ends. */
#include "sweep/sweep_private.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The longest piece of the text a message quotes; longer ones end in
 * "...", so that a message stays within qcar_error's line. */
enum { QUOTE_TEXT = 72, QUOTE_TOKEN = 40 };

typedef struct quote {
	char s[QUOTE_TEXT + 4];
} quote;

static quote shorten(const char *s, size_t max)
{
	quote q;
	size_t n = strlen(s);
	if (n <= max) {
		memcpy(q.s, s, n + 1);
	} else {
		memcpy(q.s, s, max);
		memcpy(q.s + max, "...", 4);
	}
	return q;
}

static const char *form_names(int random)
{
	return random ? "X, LO:HI, LO:HI:log, LO:HI:N, LO:HI:N:log or A,B,C"
	              : "X, LO:HI:N, LO:HI:N:log or A,B,C";
}

/* The parse in progress: the whole text (for messages), the name its
 * errors give, and the quarter car's parameter whose bound every value
 * must pass (param < 0: any finite number, a ride model's parameter). */
typedef struct parse {
	const char *text;
	const char *name;
	int param;
	int random;
	qcar_error *err;
} parse;

/* "WHAT 'TOKEN' in 'TEXT'", or "WHAT 'TEXT'" when the token is the whole
 * text or there is none. */
static qcar_status fail(const parse *p, qcar_status st, const char *what, const char *token)
{
	quote t = shorten(p->text, QUOTE_TEXT);
	if (!token || strcmp(token, p->text) == 0)
		return core_error_set(p->err, st, p->name, "%s '%s'", what, t.s);
	quote k = shorten(token, QUOTE_TOKEN);
	return core_error_set(p->err, st, p->name, "%s '%s' in '%s'", what, k.s, t.s);
}

/* One value of the range: a decimal number that passes qcar_param_check
 * (a ride model's parameter: any finite number). */
static qcar_status read_value(const parse *p, const char *token, double *out)
{
	double x;
	qcar_status st = qcar_number_parse(token, &x);
	if (st == QCAR_ESYNTAX)
		return fail(p, st, "expected a decimal number, got", token);
	if (st != QCAR_OK)
		return fail(p, QCAR_ERANGE, "number out of range:", token);
	if (x == 0.0)
		x = 0.0;   /* "-0" means zero */
	if (p->param < 0) {
		*out = x;
		return QCAR_OK;
	}
	const qcar_param_info *info = qcar_param_describe((qcar_param)p->param);
	if (qcar_param_check((qcar_param)p->param, x) != QCAR_OK) {
		char what[32];
		snprintf(what, sizeof what, "must be %s, got", info->bound_text);
		return fail(p, info->invalid, what, token);
	}
	*out = x;
	return QCAR_OK;
}

/* N: a count, plain digits (no sign), 1 <= N <= QCAR_SPACE_MAX_DESIGNS. */
static qcar_status read_count(const parse *p, const char *token, uint64_t *out)
{
	const char *s = token;
	if (!*s || strspn(s, "0123456789") != strlen(s))
		return fail(p, QCAR_ESYNTAX, "N must be a whole number, got", token);
	uint64_t n = 0;
	int over = 0;
	for (; *s; s++) {
		const uint64_t digit = (uint64_t)(*s - '0');
		if (n > (QCAR_SPACE_MAX_DESIGNS - digit) / 10)
			over = 1;
		else
			n = n * 10 + digit;
	}
	if (n < 1)
		return fail(p, QCAR_ERANGE, "N must be at least 1, got", token);
	if (over)
		return fail(p, QCAR_ERANGE, "N must be at most 2^63, got", token);
	*out = n;
	return QCAR_OK;
}

static qcar_status parse_list(const parse *p, char *copy, qcar_range *r)
{
	size_t count = 1;
	for (const char *s = copy; *s; s++)
		count += *s == ',';
	if (count > QCAR_RANGE_LIST_MAX) {
		char what[64];
		snprintf(what, sizeof what, "a list holds at most %d values, got %zu in", QCAR_RANGE_LIST_MAX,
		         count);
		return fail(p, QCAR_ERANGE, what, NULL);
	}
	r->kind = QCAR_RANGE_LIST;
	r->n = 0;
	char *token = copy;
	for (;;) {
		char *end = strchr(token, ',');
		if (end)
			*end = '\0';
		qcar_status st = read_value(p, token, &r->list[r->n]);
		if (st != QCAR_OK)
			return st;
		r->n++;
		if (!end)
			break;
		token = end + 1;
	}
	r->lo = r->hi = r->list[0];
	for (uint64_t j = 1; j < r->n; j++) {
		r->lo = fmin(r->lo, r->list[j]);
		r->hi = fmax(r->hi, r->list[j]);
	}
	return QCAR_OK;
}

/* "LO:HI[:N][:log]", split at the colons into field[0 .. nfield). */
static qcar_status parse_interval(const parse *p, char **field, int nfield, qcar_range *r)
{
	int is_log = strcmp(field[nfield - 1], "log") == 0;
	int has_n = nfield - is_log == 3;
	if (nfield - is_log != 2 + has_n || (!has_n && !p->random) ||
	    (nfield == 4 && !is_log)) {
		return core_error_set(p->err, QCAR_ESYNTAX, p->name,
		                      "expected %s, got '%s'", form_names(p->random),
		                      shorten(p->text, QUOTE_TEXT).s);
	}
	qcar_status st;
	if ((st = read_value(p, field[0], &r->lo)) != QCAR_OK ||
	    (st = read_value(p, field[1], &r->hi)) != QCAR_OK)
		return st;
	r->n = 2;   /* a random range without N: its two ends */
	if (has_n && (st = read_count(p, field[2], &r->n)) != QCAR_OK)
		return st;
	if (r->lo > r->hi)
		return fail(p, QCAR_ERANGE, "LO must not exceed HI, got", NULL);
	if (is_log && !(r->lo > 0.0))
		return fail(p, QCAR_ERANGE, "log bounds must be > 0, got", NULL);
	r->kind = is_log ? QCAR_RANGE_LOG : QCAR_RANGE_LINEAR;
	return QCAR_OK;
}

static qcar_status parse_range(const parse p, qcar_range *out)
{
	const char *text = p.text;
	const int random = p.random;
	qcar_error *err = p.err;
	const size_t len = strlen(text);
	char *copy = malloc(len + 1);
	if (!copy)
		return QCAR_ENOMEM;
	memcpy(copy, text, len + 1);

	/* Built in a local, committed only on success; large (the list). */
	qcar_range *r = malloc(sizeof *r);
	if (!r) {
		free(copy);
		return QCAR_ENOMEM;
	}
	memset(r, 0, sizeof *r);
	qcar_status st;
	if (strchr(copy, ',') && !strchr(copy, ':')) {
		st = parse_list(&p, copy, r);
	} else if (!strchr(copy, ':')) {
		r->kind = QCAR_RANGE_FIXED;
		r->n = 1;
		st = read_value(&p, copy, &r->lo);
		r->hi = r->lo;
		if (st == QCAR_ESYNTAX)
			st = core_error_set(err, st, p.name, "expected %s, got '%s'",
			                    form_names(random), shorten(text, QUOTE_TEXT).s);
	} else {
		char *field[5];
		int nfield = 0;
		char *s = copy;
		for (;;) {
			char *end = strchr(s, ':');
			if (nfield < 5)
				field[nfield] = s;
			nfield++;
			if (!end)
				break;
			*end = '\0';
			s = end + 1;
		}
		if (nfield > 4 || strchr(text, ','))
			st = core_error_set(err, QCAR_ESYNTAX, p.name,
			                    "expected %s, got '%s'", form_names(random),
			                    shorten(text, QUOTE_TEXT).s);
		else
			st = parse_interval(&p, field, nfield, r);
	}
	if (st == QCAR_OK)
		*out = *r;
	free(r);
	free(copy);
	return st;
}

qcar_status qcar_range_parse(const char *text, qcar_param param, int random, qcar_range *out,
                             qcar_error *err)
{
	core_error_clear(err);
	if (!text || !out || !qcar_param_describe(param))
		return QCAR_EINVAL;
	return parse_range((parse){ text, qcar_param_name(param), (int)param, random, err }, out);
}

qcar_status qcar_range_parse_any(const char *text, const char *name, int random,
                                 qcar_range *out, qcar_error *err)
{
	core_error_clear(err);
	if (!text || !name || !out)
		return QCAR_EINVAL;
	return parse_range((parse){ text, name, -1, random, err }, out);
}

qcar_status sweep_range_valid(const qcar_range *r)
{
	if (!r || isnan(r->lo) || isnan(r->hi) || !(r->lo <= r->hi) || r->n < 1)
		return QCAR_EINVAL;
	switch (r->kind) {
	case QCAR_RANGE_FIXED:
		return r->n == 1 ? QCAR_OK : QCAR_EINVAL;
	case QCAR_RANGE_LINEAR:
		return QCAR_OK;
	case QCAR_RANGE_LOG:
		return r->lo > 0.0 ? QCAR_OK : QCAR_EINVAL;
	case QCAR_RANGE_LIST:
		return r->n <= QCAR_RANGE_LIST_MAX ? QCAR_OK : QCAR_EINVAL;
	}
	return QCAR_EINVAL;
}

/* lo (hi / lo)^t rather than exp(ln lo + t ln(hi / lo)): pow rounds once
 * where exp of a sum of logarithms carries the absolute error of ln lo
 * (eps |ln lo|) into a relative error of the value.  The exp form serves
 * only where hi / lo overflows. */
double sweep_range_at(const qcar_range *r, double t)
{
	if (t <= 0.0 || r->lo == r->hi)
		return r->lo;
	if (t >= 1.0)
		return r->hi;
	double x;
	if (r->kind == QCAR_RANGE_LOG) {
		const double ratio = r->hi / r->lo;
		x = isfinite(ratio) ? r->lo * pow(ratio, t)
		                    : exp(log(r->lo) + t * (log(r->hi) - log(r->lo)));
	} else {
		x = r->lo + (r->hi - r->lo) * t;
	}
	return fmin(fmax(x, r->lo), r->hi);
}

double qcar_range_value(const qcar_range *r, uint64_t j)
{
	if (sweep_range_valid(r) != QCAR_OK || j >= r->n)
		return NAN;
	switch (r->kind) {
	case QCAR_RANGE_FIXED:
		return r->lo;
	case QCAR_RANGE_LIST:
		return r->list[j];
	case QCAR_RANGE_LINEAR:
	case QCAR_RANGE_LOG:
		break;
	}
	if (r->n == 1)
		return r->lo;
	if (j == r->n - 1)
		return r->hi;
	return sweep_range_at(r, (double)j / (double)(r->n - 1));
}
