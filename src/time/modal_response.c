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
	double complex w[QCAR_NSTATE];                 /* e^{lambda_i dt} */
	/* e^{lambda_i tau_k} of each jump at the current sample, carried from
	 * sample to sample by w and evaluated afresh every
	 * QCAR_SIM_MODAL_ANCHOR samples after the jump. */
	double complex e[2][QCAR_NSTATE];
	qcar_sim_check *check;
	double *y_out;     /* NULL, or where the modal outputs go */
} modal_ctx;

/* The complex product, written out: the rounding the bound of
 * QCAR_SIM_MODAL_ANCHOR counts, with no special-value path. */
static double complex mul(double complex a, double complex b)
{
	return CMPLX(creal(a) * creal(b) - cimag(a) * cimag(b),
	             creal(a) * cimag(b) + cimag(a) * creal(b));
}

/* e^{lambda_i tau} of jump j at sample k (on or after the jump's first
 * sample): directly at the anchors, else the previous sample's times w.
 * The samples come in order, so the previous one is the one before k. */
static void advance(modal_ctx *c, int j, size_t k)
{
	const qcar_sim_plan *p = c->plan;
	const size_t since = k - p->priv.jump_index[j];
	if (since % QCAR_SIM_MODAL_ANCHOR == 0) {
		double tau = p->priv.jump_on_grid[j] ? (double)since * p->dt_s
		                                     : (double)k * p->dt_s - p->priv.jump_time_s[j];
		for (int i = 0; i < QCAR_NSTATE; i++)
			c->e[j][i] = cexp(c->lambda[i] * tau);
	} else {
		for (int i = 0; i < QCAR_NSTATE; i++)
			c->e[j][i] = mul(c->e[j][i], c->w[i]);
	}
}

/* The state at sample k, from rest, the steps that have begun superposed:
 * x = sum_e a_e (x_s - sum_i c_i v_i e^{lambda_i tau_e}) with V c = x_s,
 * a_e the size of step e; the modes' factors summed over the steps first. */
static void state(modal_ctx *c, size_t k, double x[QCAR_NSTATE])
{
	const qcar_sim_plan *p = c->plan;
	double a = 0.0;
	double complex g[QCAR_NSTATE] = { 0 };
	for (int e = 0; e < p->priv.n_jumps; e++) {
		if (k < p->priv.jump_index[e])
			continue;
		advance(c, e, k);
		const double size = p->priv.jump_size[e];
		a += size;
		for (int i = 0; i < QCAR_NSTATE; i++)
			g[i] += size * c->e[e][i];
	}
	/* Static deflection of a unit step: both masses rise by 1, at rest. */
	const double xs[QCAR_NSTATE] = { 1.0, 1.0, 0.0, 0.0 };
	for (int j = 0; j < QCAR_NSTATE; j++) {
		double s = 0.0;
		for (int i = 0; i < QCAR_NSTATE; i++)
			s += creal(c->cv[i][j]) * creal(g[i]) - cimag(c->cv[i][j]) * cimag(g[i]);
		x[j] = a * xs[j] - s;
	}
}

static qcar_status modal_sink(void *vctx, size_t k0, size_t count, const double *q,
                              const double *y)
{
	modal_ctx *c = vctx;
	const qcar_model *m = &c->plan->model;
	for (size_t i = 0; i < count; i++) {
		const size_t k = k0 + i;
		double x[QCAR_NSTATE];
		state(c, k, x);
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
		c.w[i] = cexp(c.lambda[i] * plan->dt_s);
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
