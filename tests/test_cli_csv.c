/* test_cli_csv.c - the program's CSV numbers (src/cli/csv.c) are the bytes
 * of printf's %.17g, on the numbers where the integer fast path decides and
 * on those it leaves to snprintf: random doubles over every range, the
 * edges of the fast path, powers of ten and their neighbours, exact ties;
 * and the gathered lines are the bytes fputc and fprintf would write. */
#include <criterion/criterion.h>

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../src/cli/csv.c"

/* The oracle: what cli_csv_number writes. */
static void reference(char *buf, double x)
{
	snprintf(buf, 64, "%.17g", x == 0.0 ? 0.0 : x);
}

static size_t mismatches;
static void expect_same(double x)
{
	char ours[CLI_CSV_NUMBER_MAX + 8], ref[64];
	memset(ours, 'X', sizeof ours);
	size_t n = cli_csv_format(ours, x);
	reference(ref, x);
	if (n != strlen(ours) || strcmp(ours, ref) != 0) {
		if (mismatches++ < 10)
			cr_log_error("%a: %s, printf %s", x, ours, ref);
	}
	cr_assert_lt(n, CLI_CSV_NUMBER_MAX);
}

static uint64_t state = 0x9e3779b97f4a7c15ull;   /* fixed seed */
static uint64_t next(void)
{
	state ^= state << 13;
	state ^= state >> 7;
	state ^= state << 17;
	return state;
}

Test(cli_csv, random_doubles_over_every_range_match_printf)
{
	mismatches = 0;
	for (long i = 0; i < 2000000; i++) {
		double x;
		uint64_t r = next();
		switch (i % 4) {
		case 0:   /* any bit pattern: every exponent, subnormals */
			memcpy(&x, &r, sizeof x);
			if (!isfinite(x))
				continue;
			break;
		case 1:   /* 53-bit mantissas, binary exponents -100 .. 20 */
			x = ldexp((double)(r >> 11), (int)(next() % 120) - 153);
			break;
		case 2:   /* log-uniform over 1e-14 .. 1e20, both signs */
			x = exp((double)(r % 780000) * 1e-4 - 32.236) * (next() & 1 ? 1.0 : -1.0);
			break;
		default:  /* ratios of small integers: short decimals */
			x = (double)(int64_t)(r % 2000001 - 1000000) / (double)(1 + next() % 1000);
		}
		expect_same(x);
	}
	cr_expect_eq(mismatches, 0, "%zu numbers differ from printf", mismatches);
}

Test(cli_csv, edges_powers_of_ten_and_ties_match_printf)
{
	mismatches = 0;
	const double special[] = {
		0.0, -0.0, 1.0, -1.0, 0.5, 0.1, 0.2, 0.3, 1.0 / 3.0, 2.0 / 3.0, 100.0, 1e16, 1e17,
		9007199254740992.0, 9007199254740993.0, 9007199254740991.0, 123456789012345678.0,
		1234567890123456.25,   /* 18 significant digits ending in 5: an exact tie */
		1234567890123456.75, 123456789012345.125, 0.000125, 1.5, 2.5,
		DBL_MAX, -DBL_MAX, DBL_MIN, DBL_TRUE_MIN, 5e-324, 2.2250738585072009e-308,
		1e-11, 1e-12, 9.999999999999999e-12, 1.0000000000000001e-11, 99999999999999999.0,
		0.99999999999999994, 0.99999999999999989, 9.9999999999999995e-8, 9.9999999999999995e-7,
		1e-5, 0.0001, 0.00099999999999999998, 1e21, 1e22, 1e23, 4.35e-5, 317.5, 45.4, 22000.0,
		192000.0, 1520.0, 0.001, 5.001, 19.595999999999997,
	};
	for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) {
		expect_same(special[i]);
		expect_same(-special[i]);
	}
	for (int p = -330; p <= 310; p++) {   /* each power of ten and its neighbours */
		char text[16];
		snprintf(text, sizeof text, "1e%d", p);
		double x = strtod(text, NULL);
		double near[] = { x, nextafter(x, 0.0), nextafter(x, INFINITY), 5.0 * x,
		                  nextafter(5.0 * x, 0.0), 9.5 * x };
		for (size_t j = 0; j < sizeof near / sizeof near[0]; j++)
			if (isfinite(near[j]))
				expect_same(near[j]);
	}
	/* Dyadic numbers with 18 significant digits ending in 5 sit exactly
	 * half-way between two 17-digit ones. */
	for (int i = 0; i < 100000; i++) {
		double x = ldexp((double)(next() >> 11), -(int)(next() % 70));
		expect_same(x);
		expect_same(x + 0.5);
	}
	cr_expect_eq(mismatches, 0, "%zu numbers differ from printf", mismatches);
}

Test(cli_csv, gathered_lines_are_the_bytes_of_stdio)
{
	char *ours = NULL, *ref = NULL;
	size_t n_ours = 0, n_ref = 0;
	FILE *a = open_memstream(&ours, &n_ours), *b = open_memstream(&ref, &n_ref);
	cr_assert(a && b);
	cli_csv_line l;
	cli_csv_begin(&l, a);
	for (int row = 0; row < 3000; row++) {   /* many times the line's buffer */
		for (int c = 0; c < 7; c++) {
			double x = (double)(int64_t)(next() % 20001 - 10000) * 1e-3 / (double)(1 + c);
			char num[64];
			reference(num, x);
			cli_csv_put(&l, x);
			fputs(num, b);
			char sep = c < 6 ? ',' : '\n';
			cli_csv_char(&l, sep);
			fputc(sep, b);
		}
	}
	cli_csv_end(&l);
	cli_csv_end(&l);   /* nothing left: writes nothing */
	fclose(a);
	fclose(b);
	cr_assert_eq(n_ours, n_ref);
	cr_expect_eq(memcmp(ours, ref, n_ref), 0);
	free(ours);
	free(ref);
}
