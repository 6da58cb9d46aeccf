/* test_number_format.c - qcar_number_format against strtod and glibc's
 * exact printf (tests/format_oracle.h): round trip, no shorter decimal,
 * the nearest of its length, the %.17g layout; on random bit patterns,
 * typical magnitudes and their neighbours, every power of ten and of two,
 * integers, ties, subnormals and the edges.  The soak run over 10^8 and
 * more is tests/bench/bench_format.c --soak N. */
#include <criterion/criterion.h>

#include <float.h>
#include <math.h>

#include "format_oracle.h"
#include "testutil.h"   /* tu_xorshift64s */

/* xorshift64*, fixed seeds: the same numbers on every run. */
static uint64_t next(uint64_t *s)
{
	return tu_xorshift64s(s);
}

static double from_bits(uint64_t b)
{
	double x;
	memcpy(&x, &b, sizeof x);
	return x;
}

/* Zeros are checked by their strings, in known_answers. */
static void check(double x)
{
	if (x == 0.0)
		return;
	char why[512];
	if (fo_check(x, why, sizeof why))
		cr_assert_fail("%s", why);
}

static void check_string(double x, const char *want)
{
	char s[QCAR_NUMBER_FORMAT_MAX];
	const int n = qcar_number_format(x, s);
	cr_assert_str_eq(s, want, "%a", x);
	cr_assert_eq(n, (int)strlen(want), "%a", x);
}

/* Known answers: the digits every shortest round-trip printer gives
 * (Python's repr, Ryu), in the %.17g layout. */
Test(number_format, known_answers_and_special_values)
{
	const struct { double x; const char *s; } known[] = {
		{ 0.0, "0" }, { -0.0, "-0" }, { INFINITY, "inf" }, { -INFINITY, "-inf" },
		{ 1.0, "1" }, { -1.5, "-1.5" }, { 22000.0, "22000" }, { 0.001, "0.001" },
		{ 0.1, "0.1" }, { 0.3, "0.3" }, { 0.1 + 0.2, "0.30000000000000004" },
		{ 1.0 / 3.0, "0.3333333333333333" }, { 2.0 / 3.0, "0.6666666666666666" },
		{ 1e23, "1e+23" }, { 1e21, "1e+21" }, { 1e300, "1e+300" }, { 1e-300, "1e-300" },
		{ 0.0001, "0.0001" }, { 0.00001, "1e-05" }, { 1.5e-5, "1.5e-05" },
		{ 1e16, "10000000000000000" }, { 1e17, "1e+17" },
		{ 12345678901234567.0, "12345678901234568" },
		{ 123456789012345680.0, "1.2345678901234568e+17" },
		{ DBL_MAX, "1.7976931348623157e+308" }, { -DBL_MAX, "-1.7976931348623157e+308" },
		{ DBL_MIN, "2.2250738585072014e-308" }, { 0x1.0p-1074, "5e-324" },
		{ 0x1.0p-1073, "1e-323" }, { 0x3p-1074, "1.5e-323" },
		{ 0x0.fffffffffffffp-1022, "2.225073858507201e-308" },
		{ 9007199254740992.0, "9007199254740992" }, { 9007199254740994.0, "9007199254740994" },
		{ 9007199254740991.0, "9007199254740991" }, { 0x1p54, "18014398509481984" },
		{ 0x1p63, "9.223372036854776e+18" }, { 0x1p64, "1.8446744073709552e+19" },
		{ 0x1p-20, "9.5367431640625e-07" },
		{ 299792458.0, "299792458" }, { 6.02214076e23, "6.02214076e+23" },
		{ 1.7976931348623155e308, "1.7976931348623155e+308" },
	};
	for (size_t i = 0; i < sizeof known / sizeof known[0]; i++)
		check_string(known[i].x, known[i].s);
	check_string(NAN, "nan");
	check_string(-NAN, "nan");
	check_string(from_bits(0x7ff0000000000001ull), "nan");
	check_string(from_bits(0xfff8000000000000ull), "nan");
	for (size_t i = 0; i < sizeof known / sizeof known[0]; i++)
		if (isfinite(known[i].x) && known[i].x != 0.0)
			check(known[i].x);
}

/* The double nearest 10^k is "1e<k>" in its layout, and passes the oracle. */
Test(number_format, every_power_of_ten)
{
	for (int k = -323; k <= 308; k++) {
		char text[16], want[32];
		snprintf(text, sizeof text, "1e%d", k);
		const double x = strtod(text, NULL);
		if (k >= -4 && k < 0)
			snprintf(want, sizeof want, "0.%.*s1", -k - 1, "000");
		else if (k >= 0 && k <= 16)
			snprintf(want, sizeof want, "1%.*s", k, "0000000000000000");
		else
			snprintf(want, sizeof want, "1e%c%02d", k < 0 ? '-' : '+', abs(k));
		check_string(x, want);
		check(x);
		check(-x);
		check(nextafter(x, 0.0));
		check(nextafter(x, INFINITY));
	}
}

/* Powers of two and their neighbours: the gap below 2^e (e > -1022) is half
 * the gap above, the asymmetric interval. */
Test(number_format, every_power_of_two_and_its_neighbours)
{
	for (int e = -1074; e <= 1023; e++) {
		const double x = ldexp(1.0, e);
		check(x);
		check(nextafter(x, 0.0));
		if (e < 1023 || x < DBL_MAX)
			check(nextafter(x, INFINITY));
		/* 3 2^e and 5 2^e sit in the same binade family */
		if (e <= 1021)
			check(3.0 * x);
	}
}

Test(number_format, integers_up_to_2_53_and_beyond)
{
	for (int i = 1; i <= 100000; i++)
		check((double)i);
	uint64_t s = 53;
	for (int i = 0; i < 30000; i++) {
		check((double)(next(&s) >> 11));                    /* below 2^53 */
		check(ldexp((double)(next(&s) >> 11), 1 + i % 40)); /* even, up to 2^93 */
		check((double)(next(&s) % 1000000007ull) * 1e6);    /* ending in zeros */
	}
	check(0x1p53 - 1.0);
	check(0x1p53);
	check(0x1p53 + 2.0);
}

/* Ties: in [2^50, 2^51) a double n + 1/4 has two 17-digit decimals, n.2
 * and n.3, both within its interval (half-width 1/8), none shorter:
 * the even one is written; n + 3/4 likewise gives n.8. */
Test(number_format, ties_go_to_the_even_digit)
{
	uint64_t s = 1950;
	for (int i = 0; i < 20000; i++) {
		const double n = ldexp(1.0, 50) + (double)(next(&s) >> 14);
		char a[QCAR_NUMBER_FORMAT_MAX], b[QCAR_NUMBER_FORMAT_MAX];
		qcar_number_format(n + 0.25, a);
		qcar_number_format(n + 0.75, b);
		cr_assert_eq(a[strlen(a) - 1], '2', "%.2f: %s", n + 0.25, a);
		cr_assert_eq(b[strlen(b) - 1], '8', "%.2f: %s", n + 0.75, b);
		check(n + 0.25);
		check(n + 0.75);
	}
}

Test(number_format, subnormals)
{
	uint64_t s = 1074;
	for (uint64_t c = 1; c <= 5000; c++)
		check(from_bits(c));
	for (int i = 0; i < 30000; i++)
		check(from_bits(next(&s) >> 12));   /* any fraction, exponent 0 */
	check(from_bits((1ull << 52) - 1));     /* largest subnormal */
}

/* 10^6 random bit patterns, every exponent alike (NaN, inf and zero
 * aside), in two halves that run side by side. */
static void random_bit_patterns(uint64_t seed, int count)
{
	int done = 0;
	while (done < count) {
		const double x = from_bits(next(&seed));
		if (!isfinite(x) || x == 0.0)
			continue;
		check(x);
		done++;
	}
}
Test(number_format, random_bit_patterns_a, .timeout = 120)
{
	random_bit_patterns(20240601, 500000);
}
Test(number_format, random_bit_patterns_b, .timeout = 120)
{
	random_bit_patterns(20240602, 500000);
}

/* 10^6 typical numbers: 1e-12 to 1e18 uniform in log, each with its
 * neighbours on both sides (two halves of 166,667 draws). */
static void typical_magnitudes(uint64_t seed, int draws)
{
	for (int i = 0; i < draws; i++) {
		const double u = (double)(next(&seed) >> 11) * 0x1.0p-53;
		const double x = pow(10.0, -12.0 + 30.0 * u) * (i % 2 ? -1.0 : 1.0);
		check(x);
		check(nextafter(x, 0.0));
		check(nextafter(x, 2.0 * x));
	}
}
Test(number_format, typical_magnitudes_and_neighbours_a, .timeout = 120)
{
	typical_magnitudes(1952, 166667);
}
Test(number_format, typical_magnitudes_and_neighbours_b, .timeout = 120)
{
	typical_magnitudes(1953, 166667);
}

/* Short decimals the sweep writes: the doubles nearest k 10^-j come back
 * as k's digits (its trailing zeros dropped). */
Test(number_format, short_decimals_come_back_short)
{
	for (int j = 0; j <= 6; j++)
		for (int k = 1; k <= 20000; k += 7) {
			char text[32], s[QCAR_NUMBER_FORMAT_MAX];
			snprintf(text, sizeof text, "%de-%d", k, j);
			const double x = strtod(text, NULL);
			fo_decimal got, want;
			want.n = snprintf(want.d, sizeof want.d, "%d", k);
			want.e = want.n - 1 - j;
			while (want.d[want.n - 1] == '0')
				want.d[--want.n] = '\0';
			qcar_number_format(x, s);
			cr_assert(fo_parse(s, &got), "%s", s);
			cr_assert(fo_same(&got, &want), "%s gave %s", text, s);
			check(x);
		}
}
