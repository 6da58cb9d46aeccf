/* test_determinism.c - the same command line gives byte-identical output,
 * run after run and whatever the locale or time zone in the environment.
 * (-O0 against -O2: make test-O0, tests/optlevels.sh.) */
#include <criterion/criterion.h>

#include "reliability.h"

static const char *const rows[][10] = {
	{ "qcar", "modes", "--format", "csv", NULL },
	{ "qcar", "modes", NULL },
	{ "qcar", "modes", "--format", "csv", "--c", "0", NULL },
	{ "qcar", "modes", "--format", "csv", "--m1", "5", "--m2", "2000", NULL },
	{ "qcar", "bode", "--format", "csv", NULL },
	{ "qcar", "bode", "--peaks", "--format", "csv", NULL },
	{ "qcar", "pulse", "--format", "csv", NULL },
	{ "qcar", "pulse", NULL },
	{ "qcar", "fft", "--format", "csv", NULL },
	{ "qcar", "fft", NULL },
	{ "qcar", "paper", NULL },
	{ "qcar", "paper", "--format", "csv", "--c", "150", NULL },
};

Test(determinism, same_command_same_bytes)
{
	static const char *const env_a[] = { "LC_ALL=C", "TZ=UTC", NULL };
	static const char *const env_b[] = { "LC_ALL=de_DE.UTF-8", "LC_NUMERIC=de_DE.UTF-8",
		                             "TZ=Asia/Kolkata", NULL };
	for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
		const char *argv[12];
		int n = 0;
		for (; n < 10 && rows[i][n]; n++)
			argv[n] = rows[i][n];
		argv[n] = NULL;
		rl_opts oa = { .env = env_a }, ob = { .env = env_b };
		run_result a = rl_run(argv, &oa), b = rl_run(argv, &oa), c = rl_run(argv, &ob);
		cr_assert_eq(a.status, 0, "row %zu: %s", i, a.err);
		cr_expect(a.out_len == b.out_len && memcmp(a.out, b.out, a.out_len) == 0,
		          "row %zu: two runs differ", i);
		cr_expect(a.out_len == c.out_len && memcmp(a.out, c.out, a.out_len) == 0,
		          "row %zu: the environment changed the output", i);
		tu_free(&a);
		tu_free(&b);
		tu_free(&c);
	}
}
