/* format_oracle.h - what qcar_number_format must write for a double, judged
 * without its code: strtod reads the string back, and glibc's printf, whose
 * %e digits are exact (correctly rounded from the double's exact decimal
 * expansion, ties to even), gives the neighbours and the rounding.  Shared
 * by tests/test_number_format.c and the soak run of
 * tests/bench/bench_format.c.  Four checks (doc/theory-format.md):
 *   1. strtod(s) is x, bit for bit;
 *   2. shortness: with d the significant digits of s, neither (d-1)-digit
 *      neighbour of x (its exact expansion truncated to d - 1 digits, and
 *      that plus one unit in the last place) reads back to x, so no
 *      (d-1)-digit decimal does (the rounding interval of x is an interval);
 *   3. nearest: the digits are printf's "%.*e" with d digits, unless that
 *      one does not read back, which only the narrow lower gap below a
 *      power of two allows: then s is the d-digit neighbour above x;
 *   4. layout: s is the string built here from those digits and exponent
 *      by the %.17g rule, and where %.{d}g chooses the same style, it is
 *      printf's %.{d}g byte for byte.
 * And nothing is written past the QCAR_NUMBER_FORMAT_MAX bytes of buf. */
#ifndef QCAR_FORMAT_ORACLE_H
#define QCAR_FORMAT_ORACLE_H

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qcar.h"

#define FO_MAX_DIGITS 800   /* a double's exact expansion has at most 767 */

/* A positive decimal: digits d[0 .. n-1] (no leading or trailing zero),
 * value 0.d[0]d[1]... times 10^(e + 1), i.e. e is the exponent of d[0]. */
typedef struct fo_decimal {
	char d[FO_MAX_DIGITS + 1];
	int n, e;
} fo_decimal;

static inline uint64_t fo_bits(double x)
{
	uint64_t b;
	memcpy(&b, &x, sizeof b);
	return b;
}

/* Parses printf's "%.*e" of a positive number. */
static inline void fo_from_e(const char *s, fo_decimal *dec)
{
	int n = 0;
	for (; *s && *s != 'e'; s++)
		if (*s >= '0' && *s <= '9')
			dec->d[n++] = *s;
	dec->e = atoi(s + 1);
	while (n > 1 && dec->d[n - 1] == '0')
		n--;
	dec->n = n;
	dec->d[n] = '\0';
}

/* The exact decimal expansion of ax > 0, finite.  A rounding to 25 digits
 * suffices unless its digits 18 to 25 are all zero (a carry may then have
 * reached the 17th digit, or the expansion may end there), and then the
 * whole expansion is asked for: ax = c 2^q with c odd ends at the digit
 * of 10^q when q < 0 (2^q = 5^-q 10^q), at the units or before when
 * q >= 0.  *complete says which: without it only the first 17 digits are
 * the expansion's, and some digit after them is not zero. */
static inline void fo_exact(double ax, fo_decimal *dec, int *complete)
{
	char s[FO_MAX_DIGITS + 16];
	snprintf(s, sizeof s, "%.24e", ax);
	int tail_zero = 1;
	for (int i = 18; i <= 25; i++)   /* s is d.ddd: digit i sits at s[i] */
		tail_zero &= s[i] == '0';
	if (tail_zero) {
		int q;
		double c = frexp(ax, &q);   /* ax = c 2^q, 1/2 <= c < 1 */
		while (c != floor(c)) {
			c *= 2.0;
			q--;
		}
		/* the rounding's exponent is the expansion's or one above */
		const int e = atoi(strchr(s, 'e') + 1);
		const int after = e - (q < 0 ? q : 0);
		snprintf(s, sizeof s, "%.*e", after < FO_MAX_DIGITS ? after : FO_MAX_DIGITS - 1, ax);
	}
	fo_from_e(s, dec);
	*complete = tail_zero;
}

/* The m-digit neighbours of ax: lo truncated, hi = lo + one unit in the
 * m-th digit.  Returns 1 when ax has at most m digits (then lo = ax). */
static inline int fo_neighbours(const fo_decimal *ex, int complete, int m, fo_decimal *lo,
                                fo_decimal *hi)
{
	int exact = complete ? ex->n <= m : 0;
	if (!complete && m > 17)
		return -1;   /* beyond the trusted digits */
	int n = ex->n < m ? ex->n : m;
	memcpy(lo->d, ex->d, (size_t)n);
	lo->n = n;
	lo->e = ex->e;
	while (lo->n > 1 && lo->d[lo->n - 1] == '0')
		lo->n--;
	lo->d[lo->n] = '\0';
	/* hi: lo padded to m digits, plus one in the last */
	char t[FO_MAX_DIGITS + 2];
	memcpy(t, ex->d, (size_t)n);
	memset(t + n, '0', (size_t)(m - n));
	int i = m - 1;
	while (i >= 0 && t[i] == '9')
		t[i--] = '0';
	hi->e = ex->e;
	if (i < 0) {   /* 99..9 + 1: the next power of ten */
		hi->d[0] = '1';
		hi->n = 1;
		hi->e++;
	} else {
		t[i]++;
		memcpy(hi->d, t, (size_t)m);
		hi->n = m;
		while (hi->n > 1 && hi->d[hi->n - 1] == '0')
			hi->n--;
	}
	hi->d[hi->n] = '\0';
	return exact;
}

static inline double fo_read(const fo_decimal *dec)
{
	char s[FO_MAX_DIGITS + 16];
	snprintf(s, sizeof s, "%c.%se%d", dec->d[0], dec->d + 1, dec->e);
	return strtod(s, NULL);
}

static inline int fo_same(const fo_decimal *a, const fo_decimal *b)
{
	return a->n == b->n && a->e == b->e && memcmp(a->d, b->d, (size_t)a->n) == 0;
}

/* The %.17g layout of dec (at most 17 digits) with sign, built by
 * string pieces. */
static inline void fo_layout(const fo_decimal *dec, int negative, char *out, size_t size)
{
	const char *sign = negative ? "-" : "";
	const int n = dec->n < 17 ? dec->n : 17, e = dec->e;
	const char *d = dec->d;
	if (e >= -4 && e < 17) {
		if (e < 0)
			snprintf(out, size, "%s0.%.*s%.*s", sign, -e - 1, "0000", n, d);
		else if (n <= e + 1)
			snprintf(out, size, "%s%.*s%.*s", sign, n, d, e + 1 - n, "0000000000000000");
		else
			snprintf(out, size, "%s%.*s.%.*s", sign, e + 1, d, n - e - 1, d + e + 1);
	} else {
		snprintf(out, size, "%s%c%s%.*se%c%02d", sign, d[0], n > 1 ? "." : "", n - 1, d + 1,
		         e < 0 ? '-' : '+', e < 0 ? -e : e);
	}
}

/* Significant digits and exponent of a plain or %e string from
 * qcar_number_format; 0 when it is not one. */
static inline int fo_parse(const char *s, fo_decimal *dec)
{
	if (*s == '-')
		s++;
	char all[64];
	int n = 0, point = -1, lead = 0;
	for (; (*s >= '0' && *s <= '9') || *s == '.'; s++) {
		if (*s == '.') {
			if (point >= 0)
				return 0;
			point = n;
			continue;
		}
		if (n >= 60)
			return 0;
		all[n++] = *s;
	}
	if (point < 0)
		point = n;
	int ex = 0;
	if (*s == 'e') {
		char *end;
		ex = (int)strtol(s + 1, &end, 10);
		s = end;
	}
	if (*s != '\0')
		return 0;
	while (lead < n && all[lead] == '0')
		lead++;
	if (lead == n)
		return 0;
	int last = n;
	while (all[last - 1] == '0')
		last--;
	dec->n = last - lead;
	memcpy(dec->d, all + lead, (size_t)dec->n);
	dec->d[dec->n] = '\0';
	dec->e = point - lead - 1 + ex;
	return 1;
}

/* Checks qcar_number_format(x) for finite, nonzero x; 0 when right, else
 * 1 with what is wrong in why. */
static inline int fo_check(double x, char *why, size_t size)
{
	char s[QCAR_NUMBER_FORMAT_MAX + 16], want[64];
	memset(s, 'x', sizeof s);
	const int len = qcar_number_format(x, s);
	if (len < 0 || len >= QCAR_NUMBER_FORMAT_MAX || (size_t)len != strlen(s)) {
		snprintf(why, size, "%a: bad length %d", x, len);
		return 1;
	}
	for (size_t i = QCAR_NUMBER_FORMAT_MAX; i < sizeof s; i++)
		if (s[i] != 'x') {
			snprintf(why, size, "%a: wrote past QCAR_NUMBER_FORMAT_MAX bytes", x);
			return 1;
		}
	/* 1. round trip */
	const double y = strtod(s, NULL);
	if (fo_bits(y) != fo_bits(x)) {
		snprintf(why, size, "%a: \"%s\" reads back as %a", x, s, y);
		return 1;
	}
	fo_decimal got, ex, lo, hi, r;
	if (!fo_parse(s, &got) || (s[0] == '-') != (x < 0)) {
		snprintf(why, size, "%a: \"%s\" is not a decimal of the same sign", x, s);
		return 1;
	}
	const double ax = fabs(x);
	const int d = got.n;
	/* 2. shortness */
	int complete;
	fo_exact(ax, &ex, &complete);
	if (d > 1) {
		if (fo_neighbours(&ex, complete, d - 1, &lo, &hi) != 0 || fo_read(&lo) == ax ||
		    fo_read(&hi) == ax) {
			snprintf(why, size, "%a: \"%s\" has %d digits, %.20s 10^%d or %.20s 10^%d reads back",
			         x, s, d, lo.d, lo.e, hi.d, hi.e);
			return 1;
		}
	}
	/* 3. nearest */
	char e_form[64];
	snprintf(e_form, sizeof e_form, "%.*e", d - 1, ax);
	fo_from_e(e_form, &r);
	if (!fo_same(&got, &r)) {
		const int pow2 = (fo_bits(ax) & ((1ull << 52) - 1)) == 0 && fo_bits(ax) >> 52 > 1;
		const int at_most_d = fo_neighbours(&ex, complete, d, &lo, &hi);
		if (!pow2 || fo_read(&r) == ax || at_most_d != 0 || !fo_same(&r, &lo) ||
		    !fo_same(&got, &hi)) {
			snprintf(why, size, "%a: \"%s\", but %s (rounded to %d digits) is nearer", x, s,
			         e_form, d);
			return 1;
		}
	}
	/* 4. layout */
	fo_layout(&got, x < 0, want, sizeof want);
	if (strcmp(s, want) != 0) {
		snprintf(why, size, "%a: \"%s\", laid out \"%s\"", x, s, want);
		return 1;
	}
	if (fo_same(&got, &r) && !(got.e >= d && got.e <= 16)) {
		snprintf(want, sizeof want, "%.*g", d, x);
		if (strcmp(s, want) != 0) {
			snprintf(why, size, "%a: \"%s\", %%.%dg \"%s\"", x, s, d, want);
			return 1;
		}
	}
	return 0;
}

#endif
