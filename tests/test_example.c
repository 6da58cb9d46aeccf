/* test_example.c - the installed-API example builds (make examples) and
 * prints what the library computes. */
#include <criterion/criterion.h>

#include "testutil.h"
#include "qcar.h"

Test(example, natfreq_prints_the_modes)
{
	const char *exe = QCAR_BUILD_DIR "/examples/natfreq";
	cr_assert_eq(access(exe, X_OK), 0, "%s not built: run make examples", exe);
	char cmd[256];
	snprintf(cmd, sizeof cmd, "%s examples/paper.ini", exe);
	FILE *p = popen(cmd, "r");
	cr_assert_not_null(p);
	char label[2][16];
	double fn[2], zeta[2];
	for (int i = 0; i < 2; i++)
		cr_assert_eq(fscanf(p, "%15s %lf Hz zeta %lf", label[i], &fn[i], &zeta[i]), 3);
	cr_assert_eq(pclose(p), 0);

	/* Against the undamped biquadratic and the damping it must lower:
	 * independent of the eigen-solver the example calls. */
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m;
	qcar_model_init(&m, &v);
	qcar_undamped u;
	cr_assert_eq(qcar_modes_undamped(&m, &u), QCAR_OK);
	cr_assert_str_eq(label[0], "body");
	cr_assert_str_eq(label[1], "wheel-hop");
	for (int i = 0; i < 2; i++) {
		cr_assert(fabs(fn[i] - u.fn_hz[i]) < 0.05 * u.fn_hz[i], "fn %g vs undamped %g", fn[i],
		          u.fn_hz[i]);
		cr_assert(zeta[i] > 0.0 && zeta[i] < 1.0);
	}
}
