/* summary.c - what the paper reads off a time response: peaks, overshoot,
 * settling, extrema after the input ends, velocity levels. */
#include "time/time_private.h"

#include <math.h>
#include <string.h>

enum { S = QCAR_SIG_COUNT };

typedef struct extremum_finder {
	int have_prev, dir;
	double prev;
	size_t cand;
} extremum_finder;

typedef struct acc {
	const qcar_sim_plan *plan;
	qcar_sim_summary *out;
	int pass;
	size_t k_start, k_end;       /* input acts on [k_start, k_end) */
	double sum[S], comp[S];      /* sum of squares, Neumaier compensation */
	double follow[2];
	size_t follow_n;
	int outside[S];              /* pass 2: an outside-band sample after the end seen */
	size_t last_outside[S];
	extremum_finder ex[S];
} acc;

static int in_metres(int s)
{
	return s == QCAR_SIG_WHEEL || s == QCAR_SIG_BODY || s == QCAR_SIG_TRAVEL ||
	       s == QCAR_SIG_TIRE;
}

/* First k with t_k = k dt at or after t (t on the grid within 1e-9 steps). */
static size_t first_at_or_after(double t, double dt)
{
	double r = ceil(t / dt - 1e-9);
	return r > 0.0 ? (size_t)r : 0;
}

static void neumaier(double *sum, double *comp, double v)
{
	double t = *sum + v;
	if (fabs(*sum) >= fabs(v))
		*comp += (*sum - t) + v;
	else
		*comp += (v - t) + *sum;
	*sum = t;
}

static void pass1(acc *a, size_t k, double q, const double *y)
{
	const double dt = a->plan->dt_s, t = (double)k * dt;
	for (int s = 0; s < S; s++) {
		qcar_signal_summary *g = &a->out->signal[s];
		double v = y[s];
		if (k == 0 || fabs(v) > fabs(g->peak)) {
			g->peak = v;
			g->peak_time_s = t;
		}
		if (k == 0 || v > g->max) {
			g->max = v;
			g->max_time_s = t;
		}
		if (k == 0 || v < g->min) {
			g->min = v;
			g->min_time_s = t;
		}
		neumaier(&a->sum[s], &a->comp[s], v * v);
	}
	if (k >= a->k_start && k < a->k_end) {
		double w = y[QCAR_SIG_WHEEL] - q, b = y[QCAR_SIG_BODY] - q;
		a->follow[0] += w * w;
		a->follow[1] += b * b;
		a->follow_n++;
	}
}

static void pass2(acc *a, size_t k, const double *y)
{
	if (k < a->k_end || !a->plan->input_ends)
		return;
	const double dt = a->plan->dt_s;
	for (int s = 0; s < S; s++) {
		qcar_signal_summary *g = &a->out->signal[s];
		double v = y[s];
		if (fabs(v - g->final_value) > g->settle_band) {
			a->outside[s] = 1;
			a->last_outside[s] = k;
		}
		extremum_finder *e = &a->ex[s];
		if (!e->have_prev) {
			e->have_prev = 1;
			e->prev = v;
			e->cand = k;
			continue;
		}
		double d = v - e->prev;
		if (d == 0.0)
			continue;     /* a plateau keeps its first sample */
		int dir = d > 0.0 ? 1 : -1;
		if (e->dir != 0 && dir != e->dir) {
			if (g->extrema < QCAR_SUMMARY_EXTREMA) {
				g->extremum_time_s[g->extrema] = (double)e->cand * dt;
				g->extremum_value[g->extrema] = e->prev;
			}
			g->extrema++;
			if (fabs(e->prev - g->final_value) > g->settle_band)
				g->extrema_outside_band++;
		}
		e->dir = dir;
		e->prev = v;
		e->cand = k;
	}
}

static qcar_status acc_sink(void *ctx, size_t k0, size_t count, const double *q,
                            const double *y)
{
	acc *a = ctx;
	for (size_t i = 0; i < count; i++) {
		if (a->pass == 1)
			pass1(a, k0 + i, q[i], y + i * S);
		else
			pass2(a, k0 + i, y + i * S);
	}
	return QCAR_OK;
}

static void setup(acc *a, const qcar_sim_plan *p, qcar_sim_summary *out)
{
	memset(a, 0, sizeof *a);
	memset(out, 0, sizeof *out);
	a->plan = p;
	a->out = out;
	out->input_end_s = p->input_end_s;
	out->input_ends = p->input_ends;
	out->final_q = p->final_q;
	const qcar_input *in = &p->input;
	switch (in->kind) {
	case QCAR_INPUT_STEP:
		a->k_start = a->k_end = p->priv.jump_index[0];
		break;
	case QCAR_INPUT_PULSE:
		a->k_start = p->priv.jump_index[0];
		a->k_end = p->priv.jump_index[1];
		break;
	case QCAR_INPUT_BUMP:
		a->k_start = first_at_or_after(in->start_s, p->dt_s);
		a->k_end = first_at_or_after(p->input_end_s, p->dt_s);
		break;
	case QCAR_INPUT_SINE:
		a->k_start = first_at_or_after(in->start_s, p->dt_s);
		a->k_end = p->steps + 1;
		break;
	case QCAR_INPUT_SAMPLES:
		a->k_start = 0;
		a->k_end = first_at_or_after(p->input_end_s, p->dt_s);
		break;
	}
	a->pass = 1;
}

/* Between the passes: RMS, ratios, final values and bands. */
static void middle(acc *a)
{
	const qcar_sim_plan *p = a->plan;
	qcar_sim_summary *out = a->out;
	const double amp = fabs(p->input.amplitude_m), n = (double)(p->steps + 1);
	const double sgn = p->input.amplitude_m < 0.0 ? -1.0 : 1.0;
	const double fq = p->final_q;
	for (int s = 0; s < S; s++) {
		qcar_signal_summary *g = &out->signal[s];
		g->rms = sqrt(fmax(0.0, a->sum[s] + a->comp[s]) / n);
		if ((s == QCAR_SIG_WHEEL || s == QCAR_SIG_BODY) && amp > 0.0) {
			g->has_overshoot = 1;
			g->peak_ratio = (sgn > 0.0 ? g->max : -g->min) / amp;
			g->overshoot = g->peak_ratio - 1.0;
		}
		/* The static response to a constant q: both masses at q, at rest. */
		g->final_value = p->model.c[s][QCAR_X_WHEEL] * fq + p->model.c[s][QCAR_X_BODY] * fq +
		                 p->model.d[s] * fq;
		g->settle_band = QCAR_SETTLE_FRACTION * (in_metres(s) ? amp : fabs(g->peak));
		g->has_settle = p->input_ends;
	}
	if (a->follow_n > 0 && amp > 0.0) {
		out->wheel_follow_rms = sqrt(a->follow[0] / (double)a->follow_n) / amp;
		out->body_follow_rms = sqrt(a->follow[1] / (double)a->follow_n) / amp;
	}
	const qcar_signal_summary *w = &out->signal[QCAR_SIG_WHEEL_VEL];
	const qcar_signal_summary *b = &out->signal[QCAR_SIG_BODY_VEL];
	out->vel_peak_ratio = b->peak != 0.0 ? fabs(w->peak) / fabs(b->peak) : 0.0;
	out->vel_rms_ratio = b->rms > 0.0 ? w->rms / b->rms : 0.0;
	a->pass = 2;
}

static void finish(acc *a)
{
	const qcar_sim_plan *p = a->plan;
	for (int s = 0; s < S; s++) {
		qcar_signal_summary *g = &a->out->signal[s];
		if (!p->input_ends) {
			g->settle_time_s = 0.0;
			continue;
		}
		g->settled = !(a->outside[s] && a->last_outside[s] == p->steps);
		if (!a->outside[s])
			g->settle_time_s = p->input_end_s;
		else if (!g->settled)
			g->settle_time_s = (double)p->steps * p->dt_s;
		else
			g->settle_time_s = (double)(a->last_outside[s] + 1) * p->dt_s;
	}
}

qcar_status qcar_sim_summarize(const qcar_sim_plan *plan, qcar_sim_summary *out)
{
	if (!plan || !out)
		return QCAR_EINVAL;
	qcar_sim_summary res;
	acc a;
	setup(&a, plan, &res);
	qcar_status st = qcar_sim_plan_stream(plan, acc_sink, &a);
	if (st != QCAR_OK)
		return st;
	middle(&a);
	if ((st = qcar_sim_plan_stream(plan, acc_sink, &a)) != QCAR_OK)
		return st;
	finish(&a);
	*out = res;
	return QCAR_OK;
}

qcar_status qcar_sim_summarize_arrays(const qcar_sim_plan *plan, const double *q,
                                      const double *y, qcar_sim_summary *out)
{
	if (!plan || !q || !y || !out)
		return QCAR_EINVAL;
	qcar_sim_summary res;
	acc a;
	setup(&a, plan, &res);
	const size_t total = plan->steps + 1;
	for (int pass = 1; pass <= 2; pass++) {
		if (pass == 2)
			middle(&a);
		for (size_t k0 = 0; k0 < total; k0 += QCAR_SIM_BLOCK) {
			size_t count = total - k0 < QCAR_SIM_BLOCK ? total - k0 : QCAR_SIM_BLOCK;
			acc_sink(&a, k0, count, q + k0, y + k0 * S);
		}
	}
	finish(&a);
	*out = res;
	return QCAR_OK;
}
