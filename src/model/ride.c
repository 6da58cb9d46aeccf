/* ride.c - a ride model's numbers: parameters evaluated, elements
 * assembled into M, C, K, K_r, C_r, the static deflections under gravity,
 * the outputs as rows, the state space (doc/theory-models.md). */
#include "model/model_private.h"

#include <math.h>
#include <string.h>

enum { MAXD = QCAR_RIDE_MAX_DOF, MAXC = QCAR_RIDE_MAX_CONTACT, MAXS = QCAR_RIDE_MAX_STATE };

/* ---- parameters and values ---- */

/* Parameter i and, first, those its expression uses (depth-first; state 1
 * marks the path, so a cycle that finish let through is still refused). */
static qcar_status eval_param(qcar_ride *m, int i, unsigned char *state, double *values,
                              qcar_error *err)
{
	qcar_ride_param *p = &m->param[i];
	if (state[i] == 2)
		return QCAR_OK;
	if (state[i] == 1)
		return core_error_line(err, QCAR_EPARSE, p->def.line,
		                       "parameter '%s' depends on itself", p->name);
	state[i] = 1;
	if (p->overridden) {
		p->value = p->set_value;
	} else {
		for (int j = 0; j < m->nparam; j++) {
			if (j == i || !qcar_expr_uses(&p->def.expr, j))
				continue;
			qcar_status st = eval_param(m, j, state, values, err);
			if (st != QCAR_OK)
				return st;
		}
		if (qcar_expr_uses(&p->def.expr, i))
			return core_error_line(err, QCAR_EPARSE, p->def.line,
			                       "parameter '%s' depends on itself", p->name);
		if (qcar_expr_eval(&p->def.expr, values, &p->value) != QCAR_OK)
			return core_error_line(err, QCAR_ERANGE, p->def.line,
			                       "%s = %s: division by zero or a result beyond a double",
			                       p->name, p->def.text);
	}
	p->def.value = p->value;
	values[i] = p->value;
	state[i] = 2;
	return QCAR_OK;
}

/* What a value must be, and how an error names it. */
typedef enum bound { ANY = 0, POSITIVE, NONNEGATIVE } bound;

static qcar_status eval_value(qcar_ride_value *v, const double *params, double fallback,
                              bound b, const char *what, const char *name, const char *key,
                              qcar_error *err)
{
	if (!v->given) {
		v->value = fallback;
		return QCAR_OK;
	}
	double x;
	if (qcar_expr_eval(&v->expr, params, &x) != QCAR_OK)
		return core_error_line(err, QCAR_ERANGE, v->line,
		                       "%s '%s': %s = %s: division by zero or a result beyond a double",
		                       what, name, key, v->text);
	if ((b == POSITIVE && !(x > 0.0)) || (b == NONNEGATIVE && !(x >= 0.0)))
		return core_error_line(err, QCAR_EINVAL, v->line, "%s '%s': %s = %s is %.17g, must be %s",
		                       what, name, key, v->text, x,
		                       b == POSITIVE ? "> 0" : ">= 0");
	v->value = x;
	return QCAR_OK;
}

/* ---- points and elements ---- */

/* The displacement of point p as g . q + gr . r. */
static qcar_status point_row(const qcar_ride *m, qcar_ride_point *p, const double *params,
                             const char *what, const char *name, double *g, double *gr,
                             qcar_error *err)
{
	memset(g, 0, sizeof(double) * MAXD);
	memset(gr, 0, sizeof(double) * MAXC);
	switch (p->kind) {
	case QCAR_POINT_GROUND:
		return QCAR_OK;
	case QCAR_POINT_DOF:
		g[p->index] = 1.0;
		return QCAR_OK;
	case QCAR_POINT_ROAD:
		gr[p->index] = 1.0;
		return QCAR_OK;
	case QCAR_POINT_BODY_AT: {
		qcar_status st = eval_value(&p->x, params, 0.0, ANY, what, name, "x", err);
		if (st == QCAR_OK)
			st = eval_value(&p->y, params, 0.0, ANY, what, name, "y", err);
		if (st != QCAR_OK)
			return st;
		const qcar_ride_body *body = &m->body[p->index];
		g[body->dof_heave] = 1.0;
		if (body->dof_roll >= 0)
			g[body->dof_roll] = p->y.value;
		if (body->dof_pitch >= 0)
			g[body->dof_pitch] = 0.0 - p->x.value;
		return QCAR_OK;
	}
	}
	return QCAR_EINVAL;
}

static qcar_status element_rows(const qcar_ride *m, qcar_ride_element *e, const double *params,
                                qcar_error *err)
{
	double gp[MAXD], gq[MAXD], rp[MAXC], rq[MAXC];
	const char *what = e->kind == QCAR_ELEMENT_ANTIROLL ? "antiroll" : "spring";
	qcar_status st = point_row(m, &e->p, params, what, e->name, gp, rp, err);
	if (st == QCAR_OK)
		st = point_row(m, &e->q, params, what, e->name, gq, rq, err);
	if (st != QCAR_OK)
		return st;
	for (int i = 0; i < MAXD; i++)
		e->g[i] = gp[i] - gq[i];
	for (int i = 0; i < MAXC; i++)
		e->gr[i] = rp[i] - rq[i];
	st = eval_value(&e->k, params, 0.0, NONNEGATIVE, what, e->name, "k", err);
	if (st == QCAR_OK)
		st = eval_value(&e->c, params, 0.0, NONNEGATIVE, what, e->name, "c", err);
	if (st != QCAR_OK)
		return st;
	e->k_eff = e->k.value;
	e->c_eff = e->c.value;
	if (e->kind == QCAR_ELEMENT_ANTIROLL) {
		st = point_row(m, &e->pr, params, what, e->name, gp, rp, err);
		if (st == QCAR_OK)
			st = point_row(m, &e->qr, params, what, e->name, gq, rq, err);
		if (st == QCAR_OK)
			st = eval_value(&e->track, params, 1.0, POSITIVE, what, e->name, "track",
			                err);
		if (st != QCAR_OK)
			return st;
		for (int i = 0; i < MAXD; i++)
			e->g[i] -= gp[i] - gq[i];
		for (int i = 0; i < MAXC; i++)
			e->gr[i] -= rp[i] - rq[i];
		const double t2 = e->track.value * e->track.value;
		e->k_eff = e->k.value / t2;
		e->c_eff = e->c.value / t2;
	}
	return QCAR_OK;
}

/* A DOF that no chain of stiff elements ties to the ground or the road:
 * the DOFs each element with k > 0 couples are joined, then a set is
 * grounded when one of its elements also reaches the ground or the
 * road. */
static int dof_root(int *parent, int i)
{
	while (parent[i] != i)
		i = parent[i] = parent[parent[i]];
	return i;
}

static int reaches_ground(const qcar_ride *m, const qcar_ride_element *el)
{
	for (int i = 0; i < m->ncontact; i++)
		if (el->gr[i] != 0.0)
			return 1;
	return el->p.kind == QCAR_POINT_GROUND || el->q.kind == QCAR_POINT_GROUND;
}

static int floating_dof(const qcar_ride *m)
{
	int parent[MAXD], grounded[MAXD];
	for (int i = 0; i < m->ndof; i++)
		parent[i] = i, grounded[i] = 0;
	for (int e = 0; e < m->nelement; e++) {
		const qcar_ride_element *el = &m->element[e];
		int first = -1;
		for (int i = 0; i < m->ndof && el->k_eff > 0.0; i++) {
			if (el->g[i] == 0.0)
				continue;
			if (first < 0)
				first = dof_root(parent, i);
			else
				parent[dof_root(parent, i)] = first;
		}
	}
	for (int e = 0; e < m->nelement; e++) {
		const qcar_ride_element *el = &m->element[e];
		if (!(el->k_eff > 0.0) || !reaches_ground(m, el))
			continue;
		for (int i = 0; i < m->ndof; i++)
			if (el->g[i] != 0.0)
				grounded[dof_root(parent, i)] = 1;
	}
	for (int i = 0; i < m->ndof; i++)
		if (!grounded[dof_root(parent, i)])
			return i;
	return -1;
}

/* ---- outputs ---- */

static qcar_status output_rows(qcar_ride *m, qcar_ride_output *o, const double *params,
                               qcar_error *err)
{
	memset(o->cq, 0, sizeof o->cq);
	memset(o->cv, 0, sizeof o->cv);
	memset(o->ca, 0, sizeof o->ca);
	memset(o->dr, 0, sizeof o->dr);
	memset(o->dv, 0, sizeof o->dv);
	qcar_status st = eval_value(&o->factor, params, 1.0, POSITIVE, "output", o->name, "factor",
	                            err);
	if (st != QCAR_OK)
		return st;
	double g[MAXD], gr[MAXC];
	switch (o->kind) {
	case QCAR_OUTPUT_DISP:
	case QCAR_OUTPUT_VEL:
	case QCAR_OUTPUT_ACC:
		st = point_row(m, &o->point, params, "output", o->name, g, gr, err);
		if (st != QCAR_OK)
			return st;
		if (o->kind == QCAR_OUTPUT_DISP) {
			memcpy(o->cq, g, sizeof g);
			memcpy(o->dr, gr, sizeof gr);
		} else if (o->kind == QCAR_OUTPUT_VEL) {
			memcpy(o->cv, g, sizeof g);
			memcpy(o->dv, gr, sizeof gr);
		} else {
			for (int i = 0; i < m->ncontact; i++)
				if (gr[i] != 0.0)
					return core_error_line(err, QCAR_EINVAL, o->point.line,
					                       "output '%s': acc = %s: the acceleration of a "
					                       "road point is not a response", o->name,
					                       o->point.text);
			memcpy(o->ca, g, sizeof g);
		}
		break;
	case QCAR_OUTPUT_DEFLECTION:
	case QCAR_OUTPUT_FORCE:
	case QCAR_OUTPUT_LOAD_RATIO: {
		const qcar_ride_element *e = &m->element[o->element];
		double scale = 1.0;
		if (o->kind == QCAR_OUTPUT_LOAD_RATIO) {
			/* Relative to the largest static force of the model, a load
			 * that rounding alone made is no load. */
			double largest = 0.0;
			for (int i = 0; i < m->nelement; i++)
				largest = fmax(largest, fabs(m->element[i].static_force));
			if (!(fabs(e->static_force) > 1e-12 * largest))
				return core_error_line(err, QCAR_EINVAL, o->line,
				                       "output '%s': load_ratio = %s: the element carries "
				                       "no static load", o->name, e->name);
			scale = 1.0 / e->static_force;
		}
		for (int i = 0; i < m->ndof; i++) {
			if (o->kind == QCAR_OUTPUT_DEFLECTION) {
				o->cq[i] = e->g[i];
			} else {
				o->cq[i] = e->k_eff * e->g[i] * scale;
				o->cv[i] = e->c_eff * e->g[i] * scale;
			}
		}
		for (int i = 0; i < m->ncontact; i++) {
			if (o->kind == QCAR_OUTPUT_DEFLECTION) {
				o->dr[i] = e->gr[i];
			} else {
				o->dr[i] = e->k_eff * e->gr[i] * scale;
				o->dv[i] = e->c_eff * e->gr[i] * scale;
			}
		}
		break;
	}
	}
	return QCAR_OK;
}

/* y = cq q + cv q' + ca q'' + dr r + dv r' in the state x = [q; p],
 * p = q' - M^-1 C_r r, q'' = M^-1 (-K q - C q' + K_r r + C_r r'). */
static void output_state_rows(qcar_ride *m, qcar_ride_output *o, const double *mass)
{
	const int n = m->ndof, nc = m->ncontact;
	double cam[MAXD];   /* ca M^-1 */
	for (int j = 0; j < n; j++)
		cam[j] = o->ca[j] / mass[j];
	for (int j = 0; j < n; j++) {
		double sq = o->cq[j], sv = o->cv[j];
		for (int i = 0; i < n; i++) {
			sq -= cam[i] * m->k[i * n + j];
			sv -= cam[i] * m->c[i * n + j];
		}
		o->sc[j] = sq;
		o->sc[n + j] = sv;
	}
	for (int j = 0; j < nc; j++) {
		/* q' = p + M^-1 C_r r, and C q' brings C M^-1 C_r r. */
		double d = o->dr[j], e = o->dv[j];
		for (int i = 0; i < n; i++) {
			double mcr = m->cr[i * nc + j] / mass[i];
			d += o->cv[i] * mcr;
			double kcr = m->kr[i * nc + j];
			for (int l = 0; l < n; l++)
				kcr -= m->c[i * n + l] * (m->cr[l * nc + j] / mass[l]);
			d += cam[i] * kcr;
			e += cam[i] * m->cr[i * nc + j];
		}
		o->sd[j] = d;
		o->se[j] = e;
	}
}

/* ---- the whole ---- */

qcar_status qcar_ride_assemble(qcar_ride *m, qcar_error *err)
{
	core_error_clear(err);
	if (!m || m->ndof < 1 || m->ndof > MAXD || m->ncontact > MAXC || !m->finished)
		return core_error_set(err, QCAR_EINVAL, "model", "the model is not finished");
	m->assembled = 0;
	const int n = m->ndof, nc = m->ncontact;

	double params[QCAR_RIDE_MAX_PARAM];
	unsigned char state[QCAR_RIDE_MAX_PARAM] = { 0 };
	for (int i = 0; i < m->nparam; i++) {
		qcar_status st = eval_param(m, i, state, params, err);
		if (st != QCAR_OK)
			return st;
	}

	double mass[MAXD];
	for (int b = 0; b < m->nbody; b++) {
		qcar_ride_body *body = &m->body[b];
		const char *what = body->is_point_mass ? "mass" : "body";
		qcar_status st = eval_value(&body->mass, params, 0.0, POSITIVE, what, body->name,
		                            "mass", err);
		if (st == QCAR_OK && body->dof_pitch >= 0)
			st = eval_value(&body->iy, params, 0.0, POSITIVE, what, body->name, "iy", err);
		if (st == QCAR_OK && body->dof_roll >= 0)
			st = eval_value(&body->ix, params, 0.0, POSITIVE, what, body->name, "ix", err);
		if (st == QCAR_OK)
			st = eval_value(&body->x, params, 0.0, ANY, what, body->name, "at", err);
		if (st == QCAR_OK)
			st = eval_value(&body->y, params, 0.0, ANY, what, body->name, "at", err);
		if (st != QCAR_OK)
			return st;
		mass[body->dof_heave] = body->mass.value;
		if (body->dof_pitch >= 0)
			mass[body->dof_pitch] = body->iy.value;
		if (body->dof_roll >= 0)
			mass[body->dof_roll] = body->ix.value;
	}
	for (int i = 0; i < nc; i++) {
		qcar_ride_contact *r = &m->contact[i];
		qcar_status st = eval_value(&r->x, params, 0.0, ANY, "road", r->name, "at", err);
		if (st == QCAR_OK)
			st = eval_value(&r->y, params, 0.0, ANY, "road", r->name, "at", err);
		if (st != QCAR_OK)
			return st;
	}

	/* The matrices as far as their sizes (what qcar_ride_copy copies):
	 * the whole arrays are 32 KB, ten times a half car's assembly. */
	memset(m->m, 0, sizeof(double) * (size_t)(n * n));
	memset(m->c, 0, sizeof(double) * (size_t)(n * n));
	memset(m->k, 0, sizeof(double) * (size_t)(n * n));
	memset(m->kr, 0, sizeof(double) * (size_t)(n * nc));
	memset(m->cr, 0, sizeof(double) * (size_t)(n * nc));
	for (int i = 0; i < n; i++)
		m->m[i * n + i] = mass[i];
	for (int e = 0; e < m->nelement; e++) {
		qcar_ride_element *el = &m->element[e];
		qcar_status st = element_rows(m, el, params, err);
		if (st != QCAR_OK)
			return st;
		model_add_element(n, nc, el->g, el->gr, el->k_eff, el->c_eff, m->k, m->c, m->kr,
		                  m->cr);
	}
	int floats = floating_dof(m);
	if (floats >= 0)
		return core_error_line(err, QCAR_EINVAL, m->body[m->dof[floats].body].line,
		                       "DOF '%s' has no stiffness path to the ground or the road "
		                       "(K is singular)", m->dof[floats].name);

	/* The static deflections K q = f, f the weights on the heave DOFs
	 * (down), and the same factorisation says whether K is positive
	 * definite. */
	double kcol[MAXD * MAXD];
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			kcol[i + j * n] = m->k[i * n + j];
	for (int i = 0; i < n; i++)
		m->q_static[i] = 0.0;
	for (int b = 0; b < m->nbody; b++)
		m->q_static[m->body[b].dof_heave] = -QCAR_RIDE_GRAVITY * m->body[b].mass.value;
	int bad = -1;
	qcar_status st = core_lapack_dposv(n, 1, kcol, m->q_static, &bad);
	if (st == QCAR_ENONFINITE)
		return core_error_set(err, QCAR_ENONFINITE, "model",
		                      "the stiffness matrix holds values beyond a double");
	if (st != QCAR_OK)
		return core_error_line(err, QCAR_EINVAL, bad >= 0 ? m->body[m->dof[bad].body].line : 0,
		                       "K is singular: DOF '%s' has no stiffness of its own beyond "
		                       "what the DOFs before it take", bad >= 0 ? m->dof[bad].name : "?");
	for (int e = 0; e < m->nelement; e++) {
		qcar_ride_element *el = &m->element[e];
		double d = 0.0;
		for (int i = 0; i < n; i++)
			d += el->g[i] * m->q_static[i];
		el->static_force = el->k_eff * d;
	}

	st = model_state_space(n, nc, mass, m->c, m->k, m->kr, m->cr, m->a, m->b);
	if (st != QCAR_OK)
		return core_error_set(err, st, "model",
		                      "parameter ratios beyond the range of a double");
	m->nstate = 2 * n;

	for (int o = 0; o < m->noutput; o++) {
		st = output_rows(m, &m->output[o], params, err);
		if (st != QCAR_OK)
			return st;
		output_state_rows(m, &m->output[o], mass);
	}
	m->assembled = 1;
	return QCAR_OK;
}

qcar_status qcar_ride_delays(const qcar_ride *m, double speed_m_s, double *tau)
{
	if (!m || !m->assembled || !tau || !(speed_m_s > 0.0) || !isfinite(speed_m_s))
		return QCAR_EINVAL;
	double front = -INFINITY;
	for (int i = 0; i < m->ncontact; i++)
		front = fmax(front, m->contact[i].x.value);
	for (int i = 0; i < m->ncontact; i++)
		tau[i] = (front - m->contact[i].x.value) / speed_m_s;
	return QCAR_OK;
}

const char *qcar_ride_output_unit(const qcar_ride *m, int output)
{
	if (!m || output < 0 || output >= m->noutput)
		return NULL;
	const qcar_ride_output *o = &m->output[output];
	static const char *const linear[] = { "m", "m/s", "m/s^2" };
	static const char *const angular[] = { "rad", "rad/s", "rad/s^2" };
	switch (o->kind) {
	case QCAR_OUTPUT_DISP:
	case QCAR_OUTPUT_VEL:
	case QCAR_OUTPUT_ACC: {
		int angle = o->point.kind == QCAR_POINT_DOF &&
		            m->dof[o->point.index].kind != QCAR_DOF_HEAVE;
		return (angle ? angular : linear)[o->kind - QCAR_OUTPUT_DISP];
	}
	case QCAR_OUTPUT_DEFLECTION:
		return "m";
	case QCAR_OUTPUT_FORCE:
		return "N";
	case QCAR_OUTPUT_LOAD_RATIO:
		return "1";
	}
	return NULL;
}

qcar_status qcar_ride_copy(qcar_ride *dst, const qcar_ride *src)
{
	if (!dst || !src)
		return QCAR_EINVAL;
	if (dst == src)
		return QCAR_OK;
	/* Each field by name, each array as far as its count: a change of the
	 * struct that adds a field must add it here (tests/test_ride.c
	 * compares a copy's every result with the original's). */
	memcpy(dst->name, src->name, sizeof dst->name);
	memcpy(dst->description, src->description, sizeof dst->description);
	dst->nparam = src->nparam, dst->nbody = src->nbody, dst->ndof = src->ndof;
	dst->ncontact = src->ncontact, dst->nelement = src->nelement;
	dst->noutput = src->noutput, dst->ncomfort = src->ncomfort;
	memcpy(dst->param, src->param, sizeof src->param[0] * (size_t)src->nparam);
	memcpy(dst->body, src->body, sizeof src->body[0] * (size_t)src->nbody);
	memcpy(dst->dof, src->dof, sizeof src->dof[0] * (size_t)src->ndof);
	memcpy(dst->contact, src->contact, sizeof src->contact[0] * (size_t)src->ncontact);
	memcpy(dst->element, src->element, sizeof src->element[0] * (size_t)src->nelement);
	memcpy(dst->output, src->output, sizeof src->output[0] * (size_t)src->noutput);
	memcpy(dst->comfort, src->comfort, sizeof src->comfort[0] * (size_t)src->ncomfort);
	dst->cur_kind = src->cur_kind, dst->cur_index = src->cur_index;
	dst->finished = src->finished, dst->cur_seen = src->cur_seen;
	dst->model_line = src->model_line;
	dst->assembled = src->assembled;
	dst->nstate = src->nstate;
	const size_t n = (size_t)src->ndof, nc = (size_t)src->ncontact, ns = (size_t)src->nstate;
	memcpy(dst->m, src->m, sizeof(double) * n * n);
	memcpy(dst->c, src->c, sizeof(double) * n * n);
	memcpy(dst->k, src->k, sizeof(double) * n * n);
	memcpy(dst->kr, src->kr, sizeof(double) * n * nc);
	memcpy(dst->cr, src->cr, sizeof(double) * n * nc);
	memcpy(dst->q_static, src->q_static, sizeof(double) * n);
	memcpy(dst->a, src->a, sizeof(double) * ns * ns);
	memcpy(dst->b, src->b, sizeof(double) * ns * nc);
	return QCAR_OK;
}
