/* discretize.c - exact zero- and first-order-hold discretisation (Van Loan). */
#include "time/time_private.h"

#include <math.h>
#include <string.h>

static qcar_status discretize(qcar_discrete *dm, const qcar_model *model, double dt_s,
                              qcar_hold hold, double omega)
{
	enum { N = QCAR_NSTATE, MAXN = QCAR_NSTATE + 2 };
	const int n = hold == QCAR_HOLD_ZERO ? N + 1 : N + 2;
	double m[MAXN * MAXN], e[MAXN * MAXN], scratch[TIME_EXPM_SCRATCH(MAXN)];
	int ipiv[MAXN];
	memset(m, 0, sizeof m);
	/* [[A, B, 0], [0, 0, 1/dt], [0, 0, 0]] dt: the input q and, for FOH,
	 * its slope become states that the exponential carries along.  For the
	 * sinusoidal hold the two extra states are an oscillator (u, v) with
	 * u' = w v, v' = -w u, and q = u. */
	for (int i = 0; i < N; i++) {
		for (int j = 0; j < N; j++)
			m[i * n + j] = model->a[i][j] * dt_s;
		m[i * n + N] = model->b[i] * dt_s;
	}
	if (hold == QCAR_HOLD_FIRST)
		m[N * n + N + 1] = 1.0;
	if (hold == QCAR_HOLD_SINE) {
		m[N * n + N + 1] = omega * dt_s;
		m[(N + 1) * n + N] = -omega * dt_s;
	}
	qcar_discrete out;
	memset(&out, 0, sizeof out);
	qcar_status st = time_expm_core(n, m, e, &out.expm, scratch, ipiv);
	if (st != QCAR_OK)
		return st;
	out.dt_s = dt_s;
	out.hold = hold;
	out.omega_rad_s = hold == QCAR_HOLD_SINE ? omega : 0.0;
	const double sw = sin(omega * dt_s), cw = cos(omega * dt_s);
	for (int i = 0; i < N; i++) {
		for (int j = 0; j < N; j++)
			out.phi[i][j] = e[i * n + j];
		if (hold == QCAR_HOLD_ZERO) {
			out.gamma0[i] = e[i * n + N];
		} else if (hold == QCAR_HOLD_FIRST) {
			out.gamma1[i] = e[i * n + N + 1];
			out.gamma0[i] = e[i * n + N] - out.gamma1[i];
		} else {
			/* Start (u, v) = (1, 0) gives the response to cos(w s), Pc;
			 * (0, 1) the response to sin(w s), Ps. */
			const double pc = e[i * n + N], ps = e[i * n + N + 1];
			out.gamma1[i] = ps / sw;
			out.gamma0[i] = pc - ps * cw / sw;
		}
	}
	memcpy(out.c, model->c, sizeof out.c);
	memcpy(out.d, model->d, sizeof out.d);
	*dm = out;
	return QCAR_OK;
}

qcar_status qcar_discrete_init(qcar_discrete *dm, const qcar_model *model, double dt_s,
                               qcar_hold hold)
{
	if (!dm || !model || !isfinite(dt_s) || !(dt_s > 0.0) ||
	    (hold != QCAR_HOLD_ZERO && hold != QCAR_HOLD_FIRST))
		return QCAR_EINVAL;
	return discretize(dm, model, dt_s, hold, 0.0);
}

qcar_status qcar_discrete_init_sine(qcar_discrete *dm, const qcar_model *model, double dt_s,
                                    double omega_rad_s)
{
	if (!dm || !model || !isfinite(dt_s) || !(dt_s > 0.0) || !isfinite(omega_rad_s) ||
	    !(omega_rad_s > 0.0) || !(omega_rad_s * dt_s < CORE_PI))
		return QCAR_EINVAL;
	return discretize(dm, model, dt_s, QCAR_HOLD_SINE, omega_rad_s);
}

qcar_status time_discrete_sine_part(const qcar_model *model, double tau_s, double omega_rad_s,
                                    double psin[QCAR_NSTATE])
{
	if (!model || !psin || !isfinite(tau_s) || !(tau_s > 0.0) || !isfinite(omega_rad_s))
		return QCAR_EINVAL;
	enum { N = QCAR_NSTATE, n = QCAR_NSTATE + 2 };
	double m[n * n], e[n * n], scratch[TIME_EXPM_SCRATCH(n)];
	int ipiv[n];
	memset(m, 0, sizeof m);
	for (int i = 0; i < N; i++) {
		for (int j = 0; j < N; j++)
			m[i * n + j] = model->a[i][j] * tau_s;
		m[i * n + N] = model->b[i] * tau_s;
	}
	m[N * n + N + 1] = omega_rad_s * tau_s;
	m[(N + 1) * n + N] = -omega_rad_s * tau_s;
	qcar_status st = time_expm_core(n, m, e, NULL, scratch, ipiv);
	if (st != QCAR_OK)
		return st;
	for (int i = 0; i < N; i++)
		psin[i] = e[i * n + N + 1];
	return QCAR_OK;
}
