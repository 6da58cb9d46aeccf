/* sim.c - simulation plans and the exact run, into arrays or streamed. */
#include "time/time_private.h"

#include <math.h>
#include <string.h>

/* A jump of q at time te: snapped to the grid or prepared as a part-step. */
static qcar_status add_jump(qcar_sim_plan *p, double te, double size)
{
	int j = p->priv.n_jumps++;
	double r = te / p->dt_s, kr = nearbyint(r);
	p->priv.jump_size[j] = size;
	if (fabs(r - kr) <= TIME_GRID_SNAP) {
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
	if (fabs(r - kr) <= TIME_GRID_SNAP)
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
	core_error_clear(err);
	if (!plan || !model || !input)
		return QCAR_EINVAL;
	qcar_status st = qcar_input_validate(input, dt_s, duration_s, err);
	if (st != QCAR_OK)
		return st;
	if ((st = qcar_vehicle_validate(&model->vehicle)) != QCAR_OK)
		return core_error_set(err, st, "vehicle", "%s", qcar_strerror(st));
	qcar_sim_plan p;
	memset(&p, 0, sizeof p);
	p.model = *model;
	p.input = *input;
	p.dt_s = dt_s;
	p.duration_s = duration_s;
	p.steps = time_sim_steps(dt_s, duration_s);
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
		return core_error_set(err, st, NULL, "the discretisation failed: %s", qcar_strerror(st));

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
		return core_error_set(err, st, NULL, "the discretisation failed: %s", qcar_strerror(st));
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
