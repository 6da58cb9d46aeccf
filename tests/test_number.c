/* test_number.c - the strict decimal number grammar. */
#include <criterion/criterion.h>

#include "testutil.h"
#include "qcar.h"

Test(number, accepts_plain_decimals)
{
	const struct { const char *text; double value; } ok[] = {
		{ "1520", 1520.0 }, { "-0.5", -0.5 }, { "+3", 3.0 }, { "1.92e5", 192000.0 },
		{ "1E-3", 0.001 }, { ".5", 0.5 }, { "5.", 5.0 }, { "0", 0.0 }, { "-0", -0.0 },
		{ "1e-400", 0.0 }, { "45.4", 45.4 },
	};
	for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
		double x = -1.0;
		cr_assert_eq(qcar_number_parse(ok[i].text, &x), QCAR_OK, "'%s'", ok[i].text);
		cr_assert_eq(x, ok[i].value, "'%s' gave %.17g", ok[i].text, x);
	}
}

Test(number, refuses_everything_else)
{
	const char *bad[] = {
		"", " 1", "1 ", "1e", "1e+", "10kg", "0x1p3", "0x10", "nan", "NaN", "inf",
		"-inf", "infinity", ".", "-", "+", "e5", "1.2.3", "1,5", "--1", "1e5e5",
	};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		double x = 42.0;
		cr_assert_eq(qcar_number_parse(bad[i], &x), QCAR_ESYNTAX, "'%s'", bad[i]);
		cr_assert_eq(x, 42.0, "output touched for '%s'", bad[i]);
	}
	double x = 42.0;
	cr_assert_eq(qcar_number_parse("1e400", &x), QCAR_ERANGE);
	cr_assert_eq(qcar_number_parse("-1e309", &x), QCAR_ERANGE);
	cr_assert_eq(x, 42.0);
	cr_assert_eq(qcar_number_parse(NULL, &x), QCAR_EINVAL);
	cr_assert_eq(qcar_number_parse("1", NULL), QCAR_EINVAL);
}
