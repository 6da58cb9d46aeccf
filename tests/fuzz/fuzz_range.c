/* fuzz_range.c - libFuzzer harness for the sweep's range parser,
 * qcar_range_parse (what --m1 ... --kt of qcar sweep take).  The first
 * byte picks the parameter (its value mod 5) and the form (--random when
 * its bit 3 is set); the rest is the text, cut at a NUL.  Properties: the
 * status is QCAR_OK, QCAR_ESYNTAX, QCAR_ERANGE, the parameter's invalid
 * status or QCAR_ENOMEM; a refusal leaves *out untouched and says one line
 * naming the parameter; an accepted range has 1 <= n, lo <= hi, and its
 * values (the first, the last and some between) are finite, pass the
 * parameter's check, lie in [lo, hi] and, but for a list, never
 * decrease. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "qcar.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_values(const qcar_range *r, qcar_param param)
{
	const uint64_t picks[] = { 0, 1, 2, r->n / 3, r->n / 2, r->n - 2, r->n - 1 };
	double prev = -INFINITY;
	uint64_t prev_j = 0;
	for (size_t i = 0; i < sizeof picks / sizeof picks[0]; i++) {
		const uint64_t j = picks[i];
		if (j >= r->n || (i > 0 && j < prev_j))
			continue;
		const double v = qcar_range_value(r, j);
		if (!isfinite(v) || qcar_param_check(param, v) != QCAR_OK)
			abort();
		if (r->kind == QCAR_RANGE_LIST)
			continue;
		if (v < r->lo || v > r->hi || v < prev)
			abort();
		prev = v;
		prev_j = j;
	}
	if (r->kind != QCAR_RANGE_LIST && r->n > 0 &&
	    (qcar_range_value(r, 0) != r->lo || (r->n > 1 && qcar_range_value(r, r->n - 1) != r->hi)))
		abort();   /* both ends exact */
	if (!isnan(qcar_range_value(r, r->n)))
		abort();   /* past the last value */
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size == 0)
		return 0;
	const qcar_param param = (qcar_param)(data[0] % QCAR_PARAM_COUNT);
	const int random = (data[0] & 8) != 0;
	char *text = malloc(size);
	if (!text)
		return 0;
	memcpy(text, data + 1, size - 1);
	text[size - 1] = '\0';
	qcar_range r, before;
	memset(&r, 0xa5, sizeof r);
	before = r;
	qcar_error err;
	qcar_status st = qcar_range_parse(text, param, random, &r, &err);
	free(text);
	if (st == QCAR_OK) {
		if (r.n < 1 || !(r.lo <= r.hi) || (r.kind == QCAR_RANGE_LIST && r.n > QCAR_RANGE_LIST_MAX))
			abort();
		check_values(&r, param);
		return 0;
	}
	const qcar_status invalid = qcar_param_describe(param)->invalid;
	if (st != QCAR_ESYNTAX && st != QCAR_ERANGE && st != invalid && st != QCAR_ENOMEM)
		abort();
	if (memcmp(&r, &before, sizeof r) != 0)
		abort();   /* untouched on failure */
	size_t n = strnlen(err.message, sizeof err.message);
	if (n == 0 || n == sizeof err.message || memchr(err.message, '\n', n) || !err.field ||
	    strcmp(err.field, qcar_param_name(param)) != 0)
		abort();
	return 0;
}
