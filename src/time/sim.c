/* sim.c - road inputs, simulation plans, the exact run (arrays or streamed)
 * and the Dormand-Prince cross-check. */
#include "time/time_private.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const char *const kind_names[] = { "step", "pulse", "bump", "sine", "samples" };
enum { N_KINDS = sizeof kind_names / sizeof kind_names[0] };

/* How close to a grid point an edge must be to count as on it, in steps. */
static const double grid_snap = 1e-9;

const char *qcar_input_kind_name(qcar_input_kind kind)
{
	if ((int)kind < 0 || (int)kind >= N_KINDS)
		return NULL;
	return kind_names[kind];
}

qcar_status qcar_input_kind_from_name(const char *name, qcar_input_kind *kind)
{
	if (!name || !kind)
		return QCAR_EINVAL;
	for (int i = 0; i < N_KINDS; i++)
		if (strcmp(name, kind_names[i]) == 0) {
			*kind = (qcar_input_kind)i;
			return QCAR_OK;
		}
	return QCAR_EINVAL;
}

qcar_input qcar_input_paper(void)
{
	qcar_input in;
	memset(&in, 0, sizeof in);
	in.kind = QCAR_INPUT_PULSE;
	in.amplitude_m = 0.8;
	in.start_s = 1.0;
	in.width_s = 1.0;
	in.frequency_hz = 1.0;
	return in;
}

double qcar_input_value(const qcar_input *in, double t, double dt_s)
{
	if (!in || !(t >= 0.0))
		return 0.0;
	const double a = in->amplitude_m, t0 = in->start_s;
	switch (in->kind) {
	case QCAR_INPUT_STEP:
		return t >= t0 ? a : 0.0;
	case QCAR_INPUT_PULSE:
		return t >= t0 && t < t0 + in->width_s ? a : 0.0;
	case QCAR_INPUT_BUMP:
		/* sin(pi) would round to 1e-16, not 0: the end is excluded. */
		return t >= t0 && t < t0 + in->width_s ? a * sin(CORE_PI * (t - t0) / in->width_s)
		                                      : 0.0;
	case QCAR_INPUT_SINE:
		return t >= t0 ? a * sin(CORE_TWO_PI * in->frequency_hz * (t - t0)) : 0.0;
	case QCAR_INPUT_SAMPLES: {
		if (!in->samples || in->n_samples == 0 || !(dt_s > 0.0))
			return 0.0;
		double r = t / dt_s;
		if (r >= (double)(in->n_samples - 1))
			return in->samples[in->n_samples - 1];
		size_t k = (size_t)r;
		double f = r - (double)k;
		return in->samples[k] + f * (in->samples[k + 1] - in->samples[k]);
	}
	}
	return 0.0;
}

static size_t count_steps(double dt, double duration)
{
	return (size_t)floor(duration / dt + grid_snap);
}

/* Fails validation: the status, with err naming the field and why. */
static qcar_status bad(qcar_error *err, qcar_status st, const char *field, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));

static qcar_status bad(qcar_error *err, qcar_status st, const char *field, const char *fmt, ...)
{
	if (err) {
		err->line = 0;
		err->field = field;
		va_list ap;
		va_start(ap, fmt);
		vsnprintf(err->message, sizeof err->message, fmt, ap);
		va_end(ap);
	}
	return st;
}

qcar_status qcar_input_validate(const qcar_input *in, double dt, double duration,
                                qcar_error *err)
{
	if (err) {
		err->line = 0;
		err->field = NULL;
		err->message[0] = '\0';
	}
	if (!in)
		return QCAR_EINVAL;
	if (!isfinite(dt) || !(dt > 0.0))
		return bad(err, QCAR_EINVAL, "dt", "must be finite and > 0");
	if (!isfinite(duration) || !(duration > 0.0))
		return bad(err, QCAR_EINVAL, "duration", "must be finite and > 0");
	if (dt > duration)
		return bad(err, QCAR_EINVAL, "dt", "must not exceed the duration %g s", duration);
	if (!(duration / dt + 1.0 <= (double)QCAR_SIM_MAX_STEPS))
		return bad(err, QCAR_ERANGE, "duration",
		           "%.6g s at dt %.6g s is %.4g steps, more than the limit of %ld", duration,
		           dt, duration / dt, QCAR_SIM_MAX_STEPS);
	if ((int)in->kind < 0 || (int)in->kind >= N_KINDS)
		return bad(err, QCAR_EINVAL, "kind", "unknown input kind %d", (int)in->kind);
	if (!isfinite(in->amplitude_m))
		return bad(err, QCAR_EINVAL, "amplitude", "must be finite");
	if (in->kind == QCAR_INPUT_SAMPLES) {
		size_t need = count_steps(dt, duration) + 1;
		if (!in->samples || in->n_samples < need)
			return bad(err, QCAR_EINVAL, "samples", "%zu given where the run needs %zu",
			           in->samples ? in->n_samples : 0, need);
		for (size_t k = 0; k < need; k++)
			if (!isfinite(in->samples[k]))
				return bad(err, QCAR_EINVAL, "samples", "sample %zu is not finite", k);
		return QCAR_OK;
	}
	const char *kind = kind_names[in->kind];
	if (!isfinite(in->start_s) || in->start_s < 0.0 || in->start_s >= duration)
		return bad(err, QCAR_EINVAL, "start", "the input must start inside [0, %g) s",
		           duration);
	if (in->kind == QCAR_INPUT_PULSE || in->kind == QCAR_INPUT_BUMP) {
		if (!isfinite(in->width_s) || !(in->width_s > 0.0))
			return bad(err, QCAR_EINVAL, "width", "must be finite and > 0");
		if (in->start_s + in->width_s > duration * (1.0 + 1e-12))
			return bad(err, QCAR_ERANGE, "width", "the %s from %g s to %g s ends after the "
			           "duration %g s", kind, in->start_s, in->start_s + in->width_s,
			           duration);
		if (in->kind == QCAR_INPUT_BUMP && in->width_s < 2.0 * dt)
			return bad(err, QCAR_ERANGE, "width", "a bump needs at least 2 dt = %g s",
			           2.0 * dt);
	}
	if (in->kind == QCAR_INPUT_SINE) {
		if (!isfinite(in->frequency_hz) || !(in->frequency_hz > 0.0))
			return bad(err, QCAR_EINVAL, "frequency", "must be finite and > 0");
		if (!(CORE_TWO_PI * in->frequency_hz * dt < CORE_PI))
			return bad(err, QCAR_ERANGE, "frequency", "must be below the Nyquist frequency "
			           "1/(2 dt) = %g Hz", 0.5 / dt);
	}
	return QCAR_OK;
}

/* A jump of q at time te: snapped to the grid or prepared as a part-step. */
static qcar_status add_jump(qcar_sim_plan *p, double te, double size)
{
	int j = p->priv.n_jumps++;
	double r = te / p->dt_s, kr = nearbyint(r);
	p->priv.jump_size[j] = size;
	if (fabs(r - kr) <= grid_snap) {
		p->priv.jump_on_grid[j] = 1;
		p->priv.jump_index[j] = (size_t)kr;
		p->priv.jump_time_s[j] = kr * p->dt_s;
		return QCAR_OK;
	}
	size_t k = (size_t)floor(r);
	p->priv.jump_on_grid[j] = 0;
	p->priv.jump_index[j] = k + 1;
	p->priv.jump_time_s[j] = te;
	/* The hold took q before the edge for the whole step; the part after
	 * it, of length tau, adds G0(tau) times the jump. */
	double tau = (double)(k + 1) * p->dt_s - te;
	qcar_discrete part;
	qcar_status st = qcar_discrete_init(&part, &p->model, tau, QCAR_HOLD_ZERO);
	if (st != QCAR_OK)
		return st;
	int f = p->priv.n_fixes++;
	p->priv.fix_index[f] = k + 1;
	for (int i = 0; i < QCAR_NSTATE; i++)
		p->priv.fix_state[f][i] = part.gamma0[i] * size;
	return QCAR_OK;
}

/* Where a sinusoid of amplitude a starts (or, for the bump, ends: it goes
 * on as a sinusoid through zero) inside a step: the hold read the samples
 * as one sinusoid over the whole step.  With tau the part after the edge,
 * the exact part is a Ps(tau), the hold gave gamma1 a sin(w tau); add the
 * difference.  Nothing to do on the grid. */
static qcar_status add_sine_edge(qcar_sim_plan *p, double te, double a, double omega)
{
	double r = te / p->dt_s, kr = nearbyint(r);
	if (fabs(r - kr) <= grid_snap)
		return QCAR_OK;
	size_t k = (size_t)floor(r);
	double tau = (double)(k + 1) * p->dt_s - te, ps[QCAR_NSTATE];
	qcar_status st = time_discrete_sine_part(&p->model, tau, omega, ps);
	if (st != QCAR_OK)
		return st;
	int f = p->priv.n_fixes++;
	p->priv.fix_index[f] = k + 1;
	for (int i = 0; i < QCAR_NSTATE; i++)
		p->priv.fix_state[f][i] = a * (ps[i] - p->disc.gamma1[i] * sin(omega * tau));
	return QCAR_OK;
}

qcar_status qcar_sim_plan_init(qcar_sim_plan *plan, const qcar_model *model,
                               const qcar_input *input, double dt_s, double duration_s,
                               qcar_error *err)
{
	if (err) {
		err->line = 0;
		err->field = NULL;
		err->message[0] = '\0';
	}
	if (!plan || !model || !input)
		return QCAR_EINVAL;
	qcar_status st = qcar_input_validate(input, dt_s, duration_s, err);
	if (st != QCAR_OK)
		return st;
	if ((st = qcar_vehicle_validate(&model->vehicle)) != QCAR_OK)
		return bad(err, st, "vehicle", "%s", qcar_strerror(st));
	qcar_sim_plan p;
	memset(&p, 0, sizeof p);
	p.model = *model;
	p.input = *input;
	p.dt_s = dt_s;
	p.duration_s = duration_s;
	p.steps = count_steps(dt_s, duration_s);
	const qcar_input_kind kind = input->kind;
	const double a = input->amplitude_m, t0 = input->start_s, w = input->width_s;
	const double omega = kind == QCAR_INPUT_BUMP ? CORE_PI / w
	                                             : CORE_TWO_PI * input->frequency_hz;
	if (kind == QCAR_INPUT_STEP || kind == QCAR_INPUT_PULSE)
		st = qcar_discrete_init(&p.disc, model, dt_s, QCAR_HOLD_ZERO);
	else if (kind == QCAR_INPUT_SAMPLES)
		st = qcar_discrete_init(&p.disc, model, dt_s, QCAR_HOLD_FIRST);
	else
		st = qcar_discrete_init_sine(&p.disc, model, dt_s, omega);
	if (st != QCAR_OK)
		return bad(err, st, NULL, "the discretisation failed: %s", qcar_strerror(st));

	p.input_ends = 1;
	switch (kind) {
	case QCAR_INPUT_STEP:
		st = add_jump(&p, t0, a);
		p.input_end_s = p.priv.jump_time_s[0];
		p.final_q = a;
		break;
	case QCAR_INPUT_PULSE:
		st = add_jump(&p, t0, a);
		if (st == QCAR_OK)
			st = add_jump(&p, t0 + w, -a);
		p.input_end_s = p.priv.jump_time_s[1];
		break;
	case QCAR_INPUT_BUMP:
		p.priv.n_breaks = 2;
		p.priv.break_time_s[0] = t0;
		p.priv.break_time_s[1] = t0 + w;
		p.input_end_s = t0 + w;
		st = add_sine_edge(&p, t0, a, omega);
		if (st == QCAR_OK)
			st = add_sine_edge(&p, t0 + w, a, omega);
		break;
	case QCAR_INPUT_SINE:
		p.priv.n_breaks = 1;
		p.priv.break_time_s[0] = t0;
		p.input_ends = 0;
		p.input_end_s = duration_s;
		st = add_sine_edge(&p, t0, a, omega);
		break;
	case QCAR_INPUT_SAMPLES: {
		const double *s = input->samples;
		size_t last = p.steps, j = last;
		while (j > 0 && s[j - 1] == s[last])
			j--;
		p.input_end_s = (double)j * dt_s;
		p.final_q = s[last];
		break;
	}
	}
	if (st != QCAR_OK)
		return bad(err, st, NULL, "the discretisation failed: %s", qcar_strerror(st));
	*plan = p;
	return QCAR_OK;
}

size_t qcar_sim_plan_samples(const qcar_sim_plan *plan)
{
	return plan ? plan->steps + 1 : 0;
}

/* q_k for k = k0 .. k0 + count (one more than the rows: FOH needs q_{k+1});
 * indices past N repeat q_N. */
static void fill_input(const qcar_sim_plan *p, size_t k0, size_t count, double *q)
{
	const qcar_input *in = &p->input;
	const size_t last = p->steps;
	switch (in->kind) {
	case QCAR_INPUT_STEP:
	case QCAR_INPUT_PULSE:
		for (size_t i = 0; i <= count; i++) {
			size_t k = k0 + i;
			double v = 0.0;
			for (int j = 0; j < p->priv.n_jumps; j++)
				if (k >= p->priv.jump_index[j])
					v += p->priv.jump_size[j];
			q[i] = v;
		}
		/* Exactly 0 after a pulse, not a - a rounded. */
		if (in->kind == QCAR_INPUT_PULSE)
			for (size_t i = 0; i <= count; i++)
				if (k0 + i >= p->priv.jump_index[1])
					q[i] = 0.0;
		break;
	case QCAR_INPUT_SAMPLES:
		for (size_t i = 0; i <= count; i++) {
			size_t k = k0 + i;
			q[i] = in->samples[k > last ? last : k];
		}
		break;
	default:
		for (size_t i = 0; i <= count; i++) {
			size_t k = k0 + i;
			q[i] = qcar_input_value(in, (double)(k > last ? last : k) * p->dt_s, p->dt_s);
		}
	}
}

/* The hot loop: count rows of outputs y = C x + D q from x, advancing x by
 * x <- phi x + gamma0 q_k + gamma1 q_{k+1}.  Two steps are taken per
 * iteration, x_{k+2} = phi^2 x_k + (phi gamma0) q_k + (phi gamma1 + gamma0)
 * q_{k+1} + gamma1 q_{k+2}, with x_{k+1} computed beside it for the
 * outputs: the same recursion, but the chain of dependent operations from
 * one iteration to the next is half as long, which is what bounds the
 * speed.  Coefficients are copied to locals so that the stores to y cannot
 * alias them. */
#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__) && !defined(__clang__)
/* AVX2 and FMA where the processor has them (chosen once at load time). */
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
static void advance(const qcar_discrete *dm, double x[QCAR_NSTATE], const double *q,
                    size_t count, double *restrict y)
{
	enum { N = QCAR_NSTATE, S = QCAR_SIG_COUNT };
	double ct[N][S], d[S], pt[N][N], p2t[N][N], g0[N], g1[N], h0[N], h1[N];
	for (int i = 0; i < S; i++) {
		for (int j = 0; j < N; j++)
			ct[j][i] = dm->c[i][j];
		d[i] = dm->d[i];
	}
	for (int i = 0; i < N; i++) {
		double s0 = 0.0, s1 = 0.0;
		for (int j = 0; j < N; j++) {
			pt[j][i] = dm->phi[i][j];
			double s = 0.0;
			for (int l = 0; l < N; l++)
				s += dm->phi[i][l] * dm->phi[l][j];
			p2t[j][i] = s;
			s0 += dm->phi[i][j] * dm->gamma0[j];
			s1 += dm->phi[i][j] * dm->gamma1[j];
		}
		g0[i] = dm->gamma0[i];
		g1[i] = dm->gamma1[i];
		h0[i] = s0;
		h1[i] = s1 + dm->gamma0[i];
	}
	double x0 = x[0], x1 = x[1], x2 = x[2], x3 = x[3];
	size_t k = 0;
	for (; k + 1 < count; k += 2) {
		const double qa = q[k], qb = q[k + 1], qc = q[k + 2];
		double *restrict yk = y + k * S;
		double xm[N], xn[N];
		for (int i = 0; i < N; i++)
			xm[i] = ((pt[0][i] * x0 + pt[1][i] * x1) + (pt[2][i] * x2 + pt[3][i] * x3)) +
			        (g0[i] * qa + g1[i] * qb);
		for (int i = 0; i < N; i++)
			xn[i] = ((p2t[0][i] * x0 + p2t[1][i] * x1) + (p2t[2][i] * x2 + p2t[3][i] * x3)) +
			        ((h0[i] * qa + h1[i] * qb) + g1[i] * qc);
		for (int i = 0; i < S; i++)
			yk[i] = ((ct[0][i] * x0 + ct[1][i] * x1) + (ct[2][i] * x2 + ct[3][i] * x3)) +
			        d[i] * qa;
		for (int i = 0; i < S; i++)
			yk[S + i] = ((ct[0][i] * xm[0] + ct[1][i] * xm[1]) +
			             (ct[2][i] * xm[2] + ct[3][i] * xm[3])) + d[i] * qb;
		x0 = xn[0];
		x1 = xn[1];
		x2 = xn[2];
		x3 = xn[3];
	}
	if (k < count) {
		const double qa = q[k], qb = q[k + 1];
		double *restrict yk = y + k * S;
		double xm[N];
		for (int i = 0; i < S; i++)
			yk[i] = ((ct[0][i] * x0 + ct[1][i] * x1) + (ct[2][i] * x2 + ct[3][i] * x3)) +
			        d[i] * qa;
		for (int i = 0; i < N; i++)
			xm[i] = ((pt[0][i] * x0 + pt[1][i] * x1) + (pt[2][i] * x2 + pt[3][i] * x3)) +
			        (g0[i] * qa + g1[i] * qb);
		x0 = xm[0];
		x1 = xm[1];
		x2 = xm[2];
		x3 = xm[3];
	}
	x[0] = x0;
	x[1] = x1;
	x[2] = x2;
	x[3] = x3;
}

static qcar_status drive(const qcar_sim_plan *p, double *q_out, double *y_out,
                         qcar_sim_sink sink, void *ctx)
{
	enum { S = QCAR_SIG_COUNT };
	double qbuf[QCAR_SIM_BLOCK + 1], ybuf[QCAR_SIM_BLOCK * S];
	double x[QCAR_NSTATE] = { 0.0, 0.0, 0.0, 0.0 };
	const size_t total = p->steps + 1;
	size_t k0 = 0;
	while (k0 < total) {
		size_t count = total - k0 < QCAR_SIM_BLOCK ? total - k0 : QCAR_SIM_BLOCK;
		/* End a block at the step that holds an off-grid edge, so the
		 * part-step correction can be added before the next row. */
		for (int j = 0; j < p->priv.n_fixes; j++) {
			size_t e = p->priv.fix_index[j] - 1;
			if (e >= k0 && e < k0 + count)
				count = e - k0 + 1;
		}
		fill_input(p, k0, count, qbuf);
		double *y = y_out ? y_out + k0 * S : ybuf;
		advance(&p->disc, x, qbuf, count, y);
		for (int j = 0; j < p->priv.n_fixes; j++)
			if (p->priv.fix_index[j] == k0 + count)
				for (int i = 0; i < QCAR_NSTATE; i++)
					x[i] += p->priv.fix_state[j][i];
		if (q_out)
			memcpy(q_out + k0, qbuf, count * sizeof *qbuf);
		if (sink) {
			qcar_status st = sink(ctx, k0, count, qbuf, y);
			if (st != QCAR_OK)
				return st;
		}
		k0 += count;
	}
	return QCAR_OK;
}

qcar_status qcar_sim_plan_run(const qcar_sim_plan *plan, double *q, double *y)
{
	if (!plan || !y)
		return QCAR_EINVAL;
	return drive(plan, q, y, NULL, NULL);
}

qcar_status qcar_sim_plan_stream(const qcar_sim_plan *plan, qcar_sim_sink sink, void *ctx)
{
	if (!plan || !sink)
		return QCAR_EINVAL;
	return drive(plan, NULL, NULL, sink, ctx);
}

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
		/* Integrate up to t_k, stopping at each break on the way. */
		while (c->t < tk) {
			double tb = next_break(p, c->t);
			double t_to = tb < tk ? tb : tk;
			qcar_status st = qcar_dopri_advance(c->dp, &c->t, t_to, c->x);
			if (st != QCAR_OK)
				return st;
			if (t_to == tb) {
				c->q_seg = segment_q(p, tb);
				qcar_dopri_reset(c->dp);
			}
		}
		double other[QCAR_SIG_COUNT];
		for (int s = 0; s < QCAR_SIG_COUNT; s++) {
			double v = m->d[s] * q[i];
			for (int j = 0; j < QCAR_NSTATE; j++)
				v += m->c[s][j] * c->x[j];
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
