/* format.c - a double as the shortest decimal that reads back to it, by
 * Schubfach (R. Giulietti, "The Schubfach way to render doubles", 2020):
 * the rounding interval of x scaled by one 126-bit power of ten, the one
 * multiple of 10^(k+1) it may hold, else the multiple of 10^k nearest x.
 * doc/theory-format.md has the reasoning; tests/test_number_format.c
 * checks it against strtod and glibc's exact printf. */
#include "core/core_private.h"

#include <string.h>

/* format_pow10[FORMAT_K_MAX - k]: g(k), made by tools/format_pow10.c. */
#include "format_pow10.h"

#define SIGNIFICAND_BITS 52
#define EXPONENT_MASK 0x7ff
#define EXPONENT_BIAS 1075        /* x = c 2^(biased - EXPONENT_BIAS) when normal */
#define Q_MIN (-1074)             /* binary exponent of subnormals and smallest normals */
#define C_MIN (1ull << SIGNIFICAND_BITS)   /* the significand of a power of two */
#define LOW63 ((1ull << 63) - 1)

/* cb << h must fit 64 bits, cb < 2^55. */
_Static_assert(FORMAT_H_MIN >= 0 && FORMAT_H_MAX <= 9, "shift range");

#ifdef __SIZEOF_INT128__
__extension__ typedef unsigned __int128 u128;

/* a b = *hi 2^64 + return. */
static inline uint64_t mul64(uint64_t a, uint64_t b, uint64_t *hi)
{
	const u128 p = (u128)a * b;
	*hi = (uint64_t)(p >> 64);
	return (uint64_t)p;
}
#else
static inline uint64_t mul64(uint64_t a, uint64_t b, uint64_t *hi)
{
	const uint64_t a0 = (uint32_t)a, a1 = a >> 32, b0 = (uint32_t)b, b1 = b >> 32;
	const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
	const uint64_t mid = (p00 >> 32) + (uint32_t)p01 + (uint32_t)p10;
	*hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
	return (mid << 32) | (uint32_t)p00;
}
#endif

/* g cp / 2^127 rounded to odd: its floor, with the last bit set when
 * beta cp / 2^127 is not an integer.  g = floor(beta) + 1 exceeds beta by
 * less than 1, so g cp exceeds beta cp by less than cp < 2^64: the bits of
 * g cp below 2^64 say nothing about beta cp and are left out of the test
 * (the paper's rop, section 9; looking at them would call every exact
 * product inexact where beta is an integer, 10^e for small e). */
static inline uint64_t rop(const uint64_t g[2], uint64_t cp)
{
	uint64_t lo_hi, mid_hi;
	(void)mul64(g[1], cp, &lo_hi);
	uint64_t mid = mul64(g[0], cp, &mid_hi);
	mid += lo_hi;
	mid_hi += mid < lo_hi;
	/* floor(g cp / 2^64) = mid_hi 2^64 + mid */
	const uint64_t whole = mid_hi << 1 | mid >> 63;
	return whole | ((mid & LOW63) != 0);
}

/* The shortest decimal f 10^*e10 in the rounding interval of c 2^q, the
 * nearest c 2^q of those (ties to even f); f may end in zeros. */
static uint64_t shortest(uint64_t c, int q, int *e10)
{
	/* In units of 2^(q-2): x is cb, the interval [cbl, cbr], open when c is
	 * odd (strtod rounds a tie to the even significand). */
	const uint64_t out = c & 1, cb = c << 2, cbr = cb + 2;
	uint64_t cbl;
	int k;
	if (c != C_MIN || q == Q_MIN) {
		cbl = cb - 2;
		k = core_flog10_pow2(q);
	} else {   /* a power of two: the gap below is half the gap above */
		cbl = cb - 1;
		k = core_flog10_three_quarters_pow2(q);
	}
	/* 10^k <= the interval's width < 10^(k+1); scaled by 4 10^-k. */
	const int h = q + core_flog2_pow10(-k) + 2;
	const uint64_t *g = format_pow10[FORMAT_K_MAX - k];
	const uint64_t vb = rop(g, cb << h), vbl = rop(g, cbl << h), vbr = rop(g, cbr << h);
	const uint64_t s = vb >> 2;   /* floor(x 10^-k) */

	/* One digit fewer: at most one multiple of 10^(k+1) fits. */
	const uint64_t sp = s / 10;
	const int upin = vbl + out <= sp * 40, wpin = sp * 40 + 40 + out <= vbr;
	if (upin != wpin) {
		*e10 = k + 1;
		return sp + (uint64_t)wpin;
	}
	/* Else at least one multiple of 10^k fits: the nearer of s and s + 1. */
	const uint64_t t = s + 1;
	const int uin = vbl + out <= s << 2, win = (t << 2) + out <= vbr;
	*e10 = k;
	if (uin != win)
		return uin ? s : t;
	const uint64_t mid = (s << 2) + 2;   /* (s + t) / 2, scaled */
	return vb < mid || (vb == mid && (s & 1) == 0) ? s : t;
}

/* The n digits of f, written to end[-n .. -1], two at a time. */
static void put_digits(char *end, uint64_t f)
{
	static const char pairs[] =
		"00010203040506070809101112131415161718192021222324252627282930313233343536373839"
		"40414243444546474849505152535455565758596061626364656667686970717273747576777879"
		"8081828384858687888990919293949596979899";
	while (f >= 100) {
		end -= 2;
		memcpy(end, pairs + 2 * (f % 100), 2);
		f /= 100;
	}
	if (f >= 10) {
		end -= 2;
		memcpy(end, pairs + 2 * f, 2);
	} else {
		end[-1] = (char)('0' + f);
	}
}

static int digit_count(uint64_t f)
{
	int n = 1;
	for (uint64_t p = 10; n < 20 && f >= p; p *= 10)
		n++;
	return n;
}

/* f 10^e with f < 10^17 and no trailing zero, laid out as %.17g would. */
static char *layout(char *o, uint64_t f, int e)
{
	const int n = digit_count(f);
	const int x = e + n - 1;   /* the exponent of the first digit */
	if (x >= -4 && x <= 16) {
		if (x < 0) {           /* 0.000ddd */
			o[0] = '0';
			o[1] = '.';
			memset(o + 2, '0', (size_t)(-x - 1));
			put_digits(o + 1 - x + n, f);
			return o + 1 - x + n;
		}
		if (n <= x + 1) {      /* ddd000 */
			put_digits(o + n, f);
			memset(o + n, '0', (size_t)(x + 1 - n));
			return o + x + 1;
		}
		put_digits(o + n + 1, f);   /* ddd.ddd */
		memmove(o, o + 1, (size_t)x + 1);
		o[x + 1] = '.';
		return o + n + 1;
	}
	put_digits(o + n + 1, f);       /* d.ddde+xx */
	o[0] = o[1];
	if (n > 1) {
		o[1] = '.';
		o += n + 1;
	} else {
		o += 1;
	}
	*o++ = 'e';
	*o++ = x < 0 ? '-' : '+';
	int ax = x < 0 ? -x : x;
	if (ax >= 100) {
		*o++ = (char)('0' + ax / 100);
		ax %= 100;
	}
	*o++ = (char)('0' + ax / 10);
	*o++ = (char)('0' + ax % 10);
	return o;
}

int qcar_number_format(double x, char buf[QCAR_NUMBER_FORMAT_MAX])
{
	uint64_t bits;
	memcpy(&bits, &x, sizeof bits);
	const int biased = (int)(bits >> SIGNIFICAND_BITS & EXPONENT_MASK);
	const uint64_t fraction = bits & (C_MIN - 1);
	char *o = buf;
	if (biased == EXPONENT_MASK && fraction) {   /* every NaN, whatever its sign */
		memcpy(buf, "nan", 4);
		return 3;
	}
	if (bits >> 63)
		*o++ = '-';
	if (biased == EXPONENT_MASK) {
		memcpy(o, "inf", 4);
		return (int)(o - buf) + 3;
	}
	if (biased == 0 && fraction == 0) {
		memcpy(o, "0", 2);
		return (int)(o - buf) + 1;
	}
	const uint64_t c = biased ? fraction | C_MIN : fraction;
	const int q = biased ? biased - EXPONENT_BIAS : Q_MIN;
	uint64_t f;
	int e;
	if (q <= 0 && q > -SIGNIFICAND_BITS - 1 && (c & ((1ull << -q) - 1)) == 0) {
		/* An integer below 2^53 is its own shortest decimal: no other
		 * integer is within half a unit of it. */
		f = c >> -q;
		e = 0;
	} else {
		f = shortest(c, q, &e);
	}
	while (f % 10 == 0) {
		f /= 10;
		e++;
	}
	o = layout(o, f, e);
	*o = '\0';
	return (int)(o - buf);
}
