/* modal_response.c - the analytic step and pulse response from the
 * eigen-decomposition of A, as a cross-check of the exact run. */
#include "time/time_private.h"

#include <complex.h>
#include <math.h>
#include <string.h>

typedef struct modal_ctx {
	const qcar_sim_plan *plan;
	double complex lambda[QCAR_NSTATE];
	double complex cv[QCAR_NSTATE][QCAR_NSTATE];   /* c_i v_i: [mode][state] */
	qcar_sim_check *check;
	double *y_out;     /* NULL, or where the modal outputs go */
} modal_ctx;

/* The state at tau >= 0 after a unit step at tau = 0, from rest:
 * x(tau) = x_s - sum_i c_i v_i e^{lambda_i tau} with V c = x_s. */
static void unit_step(const modal_ctx *c, double tau, double x[QCAR_NSTATE])
{
	double complex s[QCAR_NSTATE] = { 0 };
	for (int i = 0; i < QCAR_NSTATE; i++) {
		double complex e = cexp(c->lambda[i] * tau);
		for (int j = 0; j < QCAR_NSTATE; j++)
			s[j] += c->cv[i][j] * e;
	}
	/* Static deflection of a unit step: both masses rise by 1, at rest. */
	const double xs[QCAR_NSTATE] = { 1.0, 1.0, 0.0, 0.0 };
	for (int j = 0; j < QCAR_NSTATE; j++)
		x[j] = xs[j] - creal(s[j]);
}

static qcar_status modal_sink(void *vctx, size_t k0, size_t count, const double *q,
                              const double *y)
{
	const modal_ctx *c = vctx;
	const qcar_sim_plan *p = c->plan;
	const qcar_model *m = &p->model;
	for (size_t i = 0; i < count; i++) {
		const size_t k = k0 + i;
		double x[QCAR_NSTATE] = { 0.0, 0.0, 0.0, 0.0 };
		for (int e = 0; e < p->priv.n_jumps; e++) {
			if (k < p->priv.jump_index[e])
				continue;
			double tau = p->priv.jump_on_grid[e] ? (double)(k - p->priv.jump_index[e]) * p->dt_s
			                                : (double)k * p->dt_s - p->priv.jump_time_s[e];
			double xu[QCAR_NSTATE];
			unit_step(c, tau, xu);
			for (int j = 0; j < QCAR_NSTATE; j++)
				x[j] += p->priv.jump_size[e] * xu[j];
		}
		double other[QCAR_SIG_COUNT];
		for (int s = 0; s < QCAR_SIG_COUNT; s++) {
			double v = m->d[s] * q[i];
			for (int j = 0; j < QCAR_NSTATE; j++)
				v += m->c[s][j] * x[j];
			other[s] = v;
		}
		time_sim_check_add(c->check, k, y + i * QCAR_SIG_COUNT, other);
		if (c->y_out)
			memcpy(c->y_out + k * QCAR_SIG_COUNT, other, sizeof other);
	}
	return QCAR_OK;
}

static qcar_status modal(const qcar_sim_plan *plan, double *y_out, qcar_sim_check *out,
                         qcar_modes_workspace *ws)
{
	if (plan->input.kind != QCAR_INPUT_STEP && plan->input.kind != QCAR_INPUT_PULSE)
		return QCAR_EINVAL;
	qcar_modes modes;
	qcar_status st = qcar_modes_compute(&plan->model, &modes, ws);
	if (st != QCAR_OK)
		return st;

	enum { N = QCAR_NSTATE };
	modal_ctx c;
	memset(&c, 0, sizeof c);
	c.plan = plan;
	double complex v[N * N], rhs[N] = { 1.0, 1.0, 0.0, 0.0 };
	int ipiv[N];
	for (int i = 0; i < N; i++) {
		c.lambda[i] = CMPLX(modes.pole[i].re, modes.pole[i].im);
		for (int j = 0; j < N; j++)   /* column-major: column i is v_i */
			v[j + i * N] = CMPLX(modes.pole[i].vec_re[j], modes.pole[i].vec_im[j]);
	}
	if ((st = core_lapack_zgesv(N, 1, v, ipiv, rhs)) != QCAR_OK)
		return st;
	for (int i = 0; i < N; i++)
		for (int j = 0; j < N; j++)
			c.cv[i][j] = rhs[i] * CMPLX(modes.pole[i].vec_re[j], modes.pole[i].vec_im[j]);

	qcar_sim_check chk;
	time_sim_check_begin(&chk);
	c.check = &chk;
	c.y_out = y_out;
	if ((st = qcar_sim_plan_stream(plan, modal_sink, &c)) != QCAR_OK)
		return st;
	time_sim_check_end(&chk);
	if (out)
		*out = chk;
	return QCAR_OK;
}

qcar_status qcar_sim_check_modal(const qcar_sim_plan *plan, qcar_sim_check *out,
                                 qcar_modes_workspace *ws)
{
	if (!plan || !out || !ws)
		return QCAR_EINVAL;
	return modal(plan, NULL, out, ws);
}

qcar_status qcar_sim_modal_run(const qcar_sim_plan *plan, double *y, qcar_sim_check *check,
                               qcar_modes_workspace *ws)
{
	if (!plan || !y || !ws)
		return QCAR_EINVAL;
	return modal(plan, y, check, ws);
}
