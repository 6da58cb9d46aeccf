/* sim_check.c - how a second method compares with the exact run, and the
 * Dormand-Prince integrator as that second method. */
#include "time/time_private.h"

#include <math.h>
#include <string.h>

/* ---- Comparison against the exact run --------------------------------- */

void time_sim_check_begin(qcar_sim_check *c)
{
	memset(c, 0, sizeof *c);
}

void time_sim_check_add(qcar_sim_check *c, size_t k, const double *exact, const double *other)
{
	for (int s = 0; s < QCAR_SIG_COUNT; s++) {
		double d = fabs(other[s] - exact[s]);
		if (!(d <= c->max_diff[s]) && !isnan(c->max_diff[s])) {
			c->max_diff[s] = d;   /* a NaN, once in, stays */
			c->max_diff_step[s] = k;
		}
		if (fabs(exact[s]) > c->max_abs[s])
			c->max_abs[s] = fabs(exact[s]);
	}
}

void time_sim_check_end(qcar_sim_check *c)
{
	c->max_rel_diff = 0.0;
	c->worst_signal = 0;
	for (int s = 0; s < QCAR_SIG_COUNT; s++) {
		double r = c->max_abs[s] > 0.0 ? c->max_diff[s] / c->max_abs[s] : c->max_diff[s];
		if (!(r <= c->max_rel_diff) && !isnan(c->max_rel_diff)) {
			c->max_rel_diff = r;
			c->worst_signal = s;
		}
	}
	c->worst_step = c->max_diff_step[c->worst_signal];
	c->max_disp_diff = fmax(c->max_diff[QCAR_SIG_WHEEL], c->max_diff[QCAR_SIG_BODY]);
}

/* ---- Dormand-Prince cross-check --------------------------------------- */

typedef struct dp_ctx {
	const qcar_sim_plan *plan;
	int constant;      /* step, pulse: q is q_seg on the current segment */
	double q_seg;
	qcar_dopri *dp;
	double t, x[QCAR_NSTATE];
	double t_last;     /* the last sample's time: no step goes beyond it */
	qcar_sim_check *check;
	double *y_out;
} dp_ctx;

static qcar_status dp_rhs(void *vctx, double t, const double *x, double *dx)
{
	const dp_ctx *c = vctx;
	const qcar_model *m = &c->plan->model;
	double q = c->constant ? c->q_seg : qcar_input_value(&c->plan->input, t, c->plan->dt_s);
	for (int i = 0; i < QCAR_NSTATE; i++) {
		double s = m->b[i] * q;
		for (int j = 0; j < QCAR_NSTATE; j++)
			s += m->a[i][j] * x[j];
		dx[i] = s;
	}
	return QCAR_OK;
}

/* Next time after t where q jumps or bends, or +inf. */
static double next_break(const qcar_sim_plan *p, double t)
{
	double best = INFINITY;
	for (int j = 0; j < p->priv.n_jumps; j++)
		if (p->priv.jump_time_s[j] > t && p->priv.jump_time_s[j] < best)
			best = p->priv.jump_time_s[j];
	for (int j = 0; j < p->priv.n_breaks; j++)
		if (p->priv.break_time_s[j] > t && p->priv.break_time_s[j] < best)
			best = p->priv.break_time_s[j];
	return best;
}

/* q on the segment that starts at t (right-continuous). */
static double segment_q(const qcar_sim_plan *p, double t)
{
	double v = 0.0;
	for (int j = 0; j < p->priv.n_jumps; j++)
		if (t >= p->priv.jump_time_s[j])
			v += p->priv.jump_size[j];
	if (p->input.kind == QCAR_INPUT_PULSE && t >= p->priv.jump_time_s[1])
		v = 0.0;
	return v;
}

static qcar_status dp_sink(void *vctx, size_t k0, size_t count, const double *q,
                           const double *y)
{
	dp_ctx *c = vctx;
	const qcar_sim_plan *p = c->plan;
	const qcar_model *m = &p->model;
	for (size_t i = 0; i < count; i++) {
		size_t k = k0 + i;
		double tk = (double)k * p->dt_s;
		/* Steps of the integrator's own size until one covers t_k, each
		 * ending at the next break if it reaches one; the sample is read
		 * off the covering step's interpolant.  Samples of a road profile
		 * are linear between the instants, with a kink at every one: there
		 * every instant is a break. */
		while (c->t < tk) {
			double tb = next_break(p, c->t);
			double t_to = p->input.kind == QCAR_INPUT_SAMPLES ? tk
			            : tb < c->t_last ? tb : c->t_last;
			qcar_status st = qcar_dopri_step(c->dp, &c->t, t_to, c->x);
			if (st != QCAR_OK)
				return st;
			if (c->t == tb) {
				c->q_seg = segment_q(p, tb);
				qcar_dopri_reset(c->dp);
			}
		}
		double xk[QCAR_NSTATE];
		if (tk == c->t)
			memcpy(xk, c->x, sizeof xk);
		else if (qcar_dopri_dense(c->dp, tk, xk) != QCAR_OK)
			return QCAR_EINVAL;   /* t_k lies in the last step: cannot happen */
		double other[QCAR_SIG_COUNT];
		for (int s = 0; s < QCAR_SIG_COUNT; s++) {
			double v = m->d[s] * q[i];
			for (int j = 0; j < QCAR_NSTATE; j++)
				v += m->c[s][j] * xk[j];
			other[s] = v;
		}
		time_sim_check_add(c->check, k, y + i * QCAR_SIG_COUNT, other);
		if (c->y_out)
			memcpy(c->y_out + k * QCAR_SIG_COUNT, other, sizeof other);
	}
	return QCAR_OK;
}

static qcar_status dopri(const qcar_sim_plan *plan, double rtol, double atol, double *y_out,
                         qcar_sim_check *out)
{
	dp_ctx c;
	memset(&c, 0, sizeof c);
	c.plan = plan;
	c.constant = plan->input.kind == QCAR_INPUT_STEP || plan->input.kind == QCAR_INPUT_PULSE;
	c.q_seg = segment_q(plan, 0.0);
	qcar_sim_check chk;
	time_sim_check_begin(&chk);
	c.check = &chk;
	c.y_out = y_out;
	c.t_last = (double)plan->steps * plan->dt_s;
	qcar_status st = qcar_dopri_alloc(QCAR_NSTATE, dp_rhs, &c, rtol, atol, &c.dp);
	if (st != QCAR_OK)
		return st;
	st = qcar_sim_plan_stream(plan, dp_sink, &c);
	qcar_dopri_stats stats = qcar_dopri_get_stats(c.dp);
	chk.steps = stats.steps;
	chk.rejected = stats.rejected;
	chk.evaluations = stats.evaluations;
	qcar_dopri_free(c.dp);
	if (st != QCAR_OK)
		return st;
	time_sim_check_end(&chk);
	if (out)
		*out = chk;
	return QCAR_OK;
}

qcar_status qcar_sim_check_dopri(const qcar_sim_plan *plan, double rtol, double atol,
                                 qcar_sim_check *out)
{
	if (!plan || !out)
		return QCAR_EINVAL;
	return dopri(plan, rtol, atol, NULL, out);
}

qcar_status qcar_sim_dopri_run(const qcar_sim_plan *plan, double rtol, double atol, double *y,
                               qcar_sim_check *check)
{
	if (!plan || !y)
		return QCAR_EINVAL;
	return dopri(plan, rtol, atol, y, check);
}
