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
	/* Else at least one multiple of 10^k fits: the nearer of s and s + 1
	 * that does.  Both answers are computed and one is selected, which
	 * costs less than a branch that random input mispredicts. */
	const uint64_t t = s + 1;
	const int uin = vbl + out <= s << 2, win = (t << 2) + out <= vbr;
	const uint64_t mid = (s << 2) + 2;   /* (s + t) / 2, scaled */
	const int below = vb < mid || (vb == mid && (s & 1) == 0);
	const uint64_t nearest = (uin != win ? uin : below) ? s : t;
	const int fewer = upin != wpin;
	*e10 = k + fewer;
	return fewer ? sp + (uint64_t)wpin : nearest;
}

static const char digit_pairs[] =
	"00010203040506070809101112131415161718192021222324252627282930313233343536373839"
	"40414243444546474849505152535455565758596061626364656667686970717273747576777879"
	"8081828384858687888990919293949596979899";

/* The 8 digits of v < 10^8 into out[0 .. 7], in four independent pairs. */
static inline void put8(char *out, uint32_t v)
{
	const uint32_t hi = v / 10000, lo = v % 10000;
	memcpy(out, digit_pairs + 2 * (hi / 100), 2);
	memcpy(out + 2, digit_pairs + 2 * (hi % 100), 2);
	memcpy(out + 4, digit_pairs + 2 * (lo / 100), 2);
	memcpy(out + 6, digit_pairs + 2 * (lo % 100), 2);
}

static const uint64_t pow10_u64[] = {
	1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull, 10000000ull,
	100000000ull, 1000000000ull, 10000000000ull, 100000000000ull, 1000000000000ull,
	10000000000000ull, 100000000000000ull, 1000000000000000ull, 10000000000000000ull,
	100000000000000000ull, 1000000000000000000ull,
};

/* Decimal digits of 0 < f < 10^18. */
static inline int digit_count(uint64_t f)
{
#ifdef __GNUC__
	/* floor(log10 2^bits) is t or t - 1: one comparison decides. */
	const int t = (64 - __builtin_clzll(f)) * 1233 >> 12;
	return t + (f >= pow10_u64[t]);
#else
	int n = 1;
	while (n < 18 && f >= pow10_u64[n])
		n++;
	return n;
#endif
}

/* f 10^*e without its trailing zeros (0 < f < 10^17). */
static inline uint64_t strip_zeros(uint64_t f, int *e)
{
	if (f % 10 != 0)
		return f;
	while (f % 100000000 == 0) {
		f /= 100000000;
		*e += 8;
	}
	if (f % 10000 == 0) {
		f /= 10000;
		*e += 4;
	}
	if (f % 100 == 0) {
		f /= 100;
		*e += 2;
	}
	if (f % 10 == 0) {
		f /= 10;
		*e += 1;
	}
	return f;
}

/* Bytes of a digit field: 17 digits, then zeros enough for every fixed-size
 * copy below to read. */
#define FIELD 40

/* f 10^e with f < 10^17 and no trailing zero, laid out as %.17g would.
 * The digits go to a field of 17, leading zeros included, followed by
 * zeros; its last n are copied in fixed-size blocks, which may write past
 * the end of the string, at most to o[24] (o is buf or buf + 1). */
static char *layout(char *o, uint64_t f, int e)
{
	char field[FIELD];
	const uint64_t hi = f / 100000000, top = hi / 100000000;
	field[0] = (char)('0' + top);
	put8(field + 1, (uint32_t)(hi - top * 100000000));
	put8(field + 9, (uint32_t)(f - hi * 100000000));
	memset(field + 17, '0', FIELD - 17);
	const int n = digit_count(f);
	const char *d = field + 17 - n;   /* the n digits, then zeros */
	const int x = e + n - 1;          /* the exponent of the first digit */

	if (x >= -4 && x <= 16) {
		if (x < 0) {                  /* 0.000ddd */
			memcpy(o, "0.000", 5);
			memcpy(o + 1 - x, d, 17);
			return o + 1 - x + n;
		}
		if (n <= x + 1) {             /* ddd000: the zeros come with the digits */
			memcpy(o, d, 17);
			return o + x + 1;
		}
		memcpy(o, d, 16);             /* ddd.ddd */
		o[x + 1] = '.';
		if (x < 8)
			memcpy(o + x + 2, d + x + 1, 16);
		else                          /* at most 8 digits after the point */
			memcpy(o + x + 2, d + x + 1, 8);
		return o + n + 1;
	}
	o[0] = d[0];                      /* d.ddde+xx */
	o[1] = '.';
	memcpy(o + 2, d + 1, 16);
	o += n > 1 ? n + 1 : 1;
	*o++ = 'e';
	*o++ = x < 0 ? '-' : '+';
	int ax = x < 0 ? -x : x;
	if (ax >= 100) {
		*o++ = (char)('0' + ax / 100);
		ax %= 100;
	}
	memcpy(o, digit_pairs + 2 * ax, 2);
	return o + 2;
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
	f = strip_zeros(f, &e);
	o = layout(o, f, e);
	*o = '\0';
	return (int)(o - buf);
}
