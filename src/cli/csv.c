/* csv.c - numbers as the CSV files write them: the bytes of %.17g, fast.
 *
 * %.17g is exact, and glibc gets it exact by multiple-precision arithmetic:
 * most of the time of a CSV file.  Where the 17 digits can be had exactly
 * in 128-bit integers (1e-11 <= |x| < 1e17, the range of nearly every
 * number qcar writes) they are computed here; everywhere else, and on an
 * exact tie, snprintf does it.  Either way the bytes are printf's
 * (tests/test_cli_csv.c compares them on 2 million random numbers
 * and the edges). */
#include "cli.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* 5^p, p = 0 .. 27: all below 2^63. */
static const uint64_t pow5[] = {
	1ull, 5ull, 25ull, 125ull, 625ull, 3125ull, 15625ull, 78125ull, 390625ull, 1953125ull,
	9765625ull, 48828125ull, 244140625ull, 1220703125ull, 6103515625ull, 30517578125ull,
	152587890625ull, 762939453125ull, 3814697265625ull, 19073486328125ull,
	95367431640625ull, 476837158203125ull, 2384185791015625ull, 11920928955078125ull,
	59604644775390625ull, 298023223876953125ull, 1490116119384765625ull,
	7450580596923828125ull,
};
#define POW5_MAX ((int)(sizeof pow5 / sizeof pow5[0]) - 1)
#define E16 10000000000000000ull    /* 10^16: the smallest 17-digit integer */
#define E17 100000000000000000ull

#ifdef __SIZEOF_INT128__
__extension__ typedef unsigned __int128 u128;

/* x > 0 rounded to 17 significant digits: *d (E16 <= d < E17) times
 * 10^(*k - 16), so that *k is the exponent %e shows.  0 when it is not
 * decided here: x subnormal or out of the range, or an exact tie. */
static int digits17(double x, uint64_t *d, int *k)
{
	uint64_t bits;
	memcpy(&bits, &x, sizeof bits);
	const int biased = (int)((bits >> 52) & 0x7ff);
	if (biased == 0 || biased == 0x7ff)
		return 0;
	const uint64_t m = (bits & ((1ull << 52) - 1)) | (1ull << 52);
	const int e = biased - 1075;   /* x = m 2^e */
	/* log10 2 times the binary exponent: the decimal one, or one off. */
	int kk = (int)floor((double)(biased - 1023) * 0.30102999566398120);
	for (int tries = 0; tries < 4; tries++) {
		const int p = 16 - kk;     /* x 10^p = m 5^p 2^(e + p), in [E16, E17) */
		if (p < 0 || p > POW5_MAX)
			return 0;
		const u128 n = (u128)m * pow5[p];
		const int t = e + p;
		uint64_t q;   /* x 10^p truncated */
		int up;       /* and whether it rounds up */
		if (t >= 0) {
			if (t > 10 || (n >> (64 - t)) != 0)
				return 0;
			q = (uint64_t)(n << t);
			up = 0;
		} else {
			const int s = -t;
			if (s > 126)
				return 0;
			const u128 one = (u128)1 << s;
			const u128 rem = n & (one - 1), half = one >> 1, qq = n >> s;
			if (rem == half || (qq >> 64) != 0)
				return 0;
			q = (uint64_t)qq;
			up = rem > half;
		}
		/* 10^kk <= x < 10^(kk+1) holds before rounding, not after. */
		if (q < E16) {
			kk--;
			continue;
		}
		if (q >= E17) {
			kk++;
			continue;
		}
		q += (uint64_t)up;
		if (q == E17) {   /* 9.99...95 rounds to the next power of ten */
			q = E16;
			kk++;
		}
		*d = q;
		*k = kk;
		return 1;
	}
	return 0;
}
#else
/* Without 128-bit integers every number goes to snprintf. */
static int digits17(double x, uint64_t *d, int *k)
{
	(void)x, (void)d, (void)k;
	return 0;
}
#endif

/* The 8 decimal digits of v < 10^8, two at a time. */
static void eight_digits(char *out, uint32_t v)
{
	static const char pairs[] =
		"00010203040506070809101112131415161718192021222324252627282930313233343536373839"
		"40414243444546474849505152535455565758596061626364656667686970717273747576777879"
		"8081828384858687888990919293949596979899";
	for (int i = 6; i >= 0; i -= 2, v /= 100)
		memcpy(out + i, pairs + 2 * (v % 100), 2);
}

size_t cli_csv_format(char *buf, double x)
{
	if (x == 0.0) {   /* no "-0": the sign of a zero is rounding history */
		buf[0] = '0';
		buf[1] = '\0';
		return 1;
	}
	uint64_t d;
	int k;
	if (!digits17(fabs(x), &d, &k))
		return (size_t)snprintf(buf, CLI_CSV_NUMBER_MAX, "%.17g", x);
	char dig[17];
	dig[0] = (char)('0' + d / E16);
	d %= E16;
	eight_digits(dig + 1, (uint32_t)(d / 100000000u));
	eight_digits(dig + 9, (uint32_t)(d % 100000000u));
	int last = 16;   /* %g drops trailing zeros */
	while (last > 0 && dig[last] == '0')
		last--;
	char *o = buf;
	if (x < 0.0)
		*o++ = '-';
	if (k >= -4 && k < 17) {   /* %g's fixed style */
		if (k >= 0) {
			memcpy(o, dig, (size_t)k + 1);
			o += k + 1;
			if (last > k) {
				*o++ = '.';
				memcpy(o, dig + k + 1, (size_t)(last - k));
				o += last - k;
			}
		} else {
			*o++ = '0';
			*o++ = '.';
			for (int i = 0; i < -k - 1; i++)
				*o++ = '0';
			memcpy(o, dig, (size_t)last + 1);
			o += last + 1;
		}
	} else {                   /* %e style, at least two exponent digits */
		*o++ = dig[0];
		if (last > 0) {
			*o++ = '.';
			memcpy(o, dig + 1, (size_t)last);
			o += last;
		}
		*o++ = 'e';
		*o++ = k < 0 ? '-' : '+';
		int ex = k < 0 ? -k : k;
		if (ex >= 100) {
			*o++ = (char)('0' + ex / 100);
			ex %= 100;
		}
		*o++ = (char)('0' + ex / 10);
		*o++ = (char)('0' + ex % 10);
	}
	*o = '\0';
	return (size_t)(o - buf);
}

void cli_csv_begin(cli_csv_line *l, FILE *f)
{
	l->f = f;
	l->n = 0;
}

void cli_csv_end(cli_csv_line *l)
{
	if (l->n)
		fwrite(l->buf, 1, l->n, l->f);
	l->n = 0;
}

/* Room for one more number and a separator, or the buffer goes out. */
static void make_room(cli_csv_line *l)
{
	if (l->n + CLI_CSV_NUMBER_MAX + 1 > sizeof l->buf)
		cli_csv_end(l);
}

void cli_csv_put(cli_csv_line *l, double x)
{
	make_room(l);
	l->n += cli_csv_format(l->buf + l->n, x);
}

void cli_csv_char(cli_csv_line *l, char c)
{
	make_room(l);
	l->buf[l->n++] = c;
}
