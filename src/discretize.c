/* discretize.c - exact zero- and first-order-hold discretisation (Van Loan). */
#include "internal.h"

#include <math.h>
#include <string.h>

qcar_status qcar_discrete_init(qcar_discrete *dm, const qcar_model *model, double dt_s,
                               qcar_hold hold)
{
	if (!dm || !model || !isfinite(dt_s) || !(dt_s > 0.0) ||
	    (hold != QCAR_HOLD_ZERO && hold != QCAR_HOLD_FIRST))
		return QCAR_EINVAL;
	enum { N = QCAR_NSTATE, MAXN = QCAR_NSTATE + 2 };
	const int n = hold == QCAR_HOLD_ZERO ? N + 1 : N + 2;
	double m[MAXN * MAXN], e[MAXN * MAXN], scratch[QCAR_EXPM_SCRATCH(MAXN)];
	int ipiv[MAXN];
	memset(m, 0, sizeof m);
	/* [[A, B, 0], [0, 0, 1/dt], [0, 0, 0]] dt: the input q and, for FOH,
	 * its slope become states that the exponential carries along. */
	for (int i = 0; i < N; i++) {
		for (int j = 0; j < N; j++)
			m[i * n + j] = model->a[i][j] * dt_s;
		m[i * n + N] = model->b[i] * dt_s;
	}
	if (hold == QCAR_HOLD_FIRST)
		m[N * n + N + 1] = 1.0;
	qcar_discrete out;
	memset(&out, 0, sizeof out);
	qcar_status st = qcar_expm_core(n, m, e, &out.expm, scratch, ipiv);
	if (st != QCAR_OK)
		return st;
	out.dt_s = dt_s;
	out.hold = hold;
	for (int i = 0; i < N; i++) {
		for (int j = 0; j < N; j++)
			out.phi[i][j] = e[i * n + j];
		if (hold == QCAR_HOLD_ZERO) {
			out.gamma0[i] = e[i * n + N];
		} else {
			out.gamma1[i] = e[i * n + N + 1];
			out.gamma0[i] = e[i * n + N] - out.gamma1[i];
		}
	}
	memcpy(out.c, model->c, sizeof out.c);
	memcpy(out.d, model->d, sizeof out.d);
	*dm = out;
	return QCAR_OK;
}
