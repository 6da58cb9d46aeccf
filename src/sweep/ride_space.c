/* ride_space.c - the plan of a sweep of any ride model: the base design
 * and its columns, the ranges of its parameters (their ends assembled
 * first), the road, the constraints, the design numbering and the
 * random draw (doc/theory-sweep.md, "Sweeps of any model"). */
#include "sweep/sweep_private.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const route_names[] = { "", "lyapunov", "quadrature" };

const char *qcar_ride_route_name(qcar_ride_route route)
{
	return (int)route >= 0 && route <= QCAR_RIDE_ROUTE_QUADRATURE ? route_names[route] : NULL;
}

/* The mode columns: the base design's oscillatory modes (one pole of each
 * pair, im > 0) in the order of qcar_ride_modes_compute, which is that of
 * frequency; each label's k-th is (LABEL, k), named LABEL, then LABEL.k. */
static qcar_status mode_columns(qcar_ride_sweep *s, qcar_error *err)
{
	qcar_ride_modes *md = malloc(sizeof *md);
	if (!md)
		return core_error_set(err, QCAR_ENOMEM, "sweep", "out of memory");
	qcar_status st = qcar_ride_modes_compute(s->base, md);
	if (st != QCAR_OK) {
		free(md);
		return core_error_set(err, st, "modes", "the base design's modes: %s",
		                      qcar_strerror(st));
	}
	qcar_ride_sweep_columns *c = &s->cols;
	c->nmode = 0;
	for (int j = 0; j < md->npole && c->nmode < QCAR_RIDE_SWEEP_MAX_MODES; j++) {
		const qcar_ride_pole *p = &md->pole[j];
		if (!(p->im > 0.0))
			continue;
		const int m = c->nmode++;
		snprintf(c->mode_label[m], sizeof c->mode_label[m], "%s", p->label);
		int rank = 1;
		for (int i = 0; i < m; i++)
			rank += strcmp(c->mode_label[i], p->label) == 0;
		c->mode_rank[m] = rank;
		if (rank == 1) {
			snprintf(c->name[2 * m], sizeof c->name[0], "%s_fn_hz", p->label);
			snprintf(c->name[2 * m + 1], sizeof c->name[0], "%s_zeta", p->label);
		} else {
			snprintf(c->name[2 * m], sizeof c->name[0], "%s.%d_fn_hz", p->label, rank);
			snprintf(c->name[2 * m + 1], sizeof c->name[0], "%s.%d_zeta", p->label, rank);
		}
	}
	free(md);
	return QCAR_OK;
}

/* The partial fractions of every weighting the model's outputs use, from
 * the eigen-decomposition of its realisation (qcar_weight_state_space):
 * W(s) = c (s I - A)^-1 b = sum_m (c v_m) (V^-1 b)_m / (s - mu_m). */
static qcar_status weight_fractions(qcar_ride_sweep *s)
{
	for (int o = 0; o < s->base->noutput; o++) {
		const qcar_weighting w = s->base->output[o].weight;
		sweep_weight_pf *pf = &s->weight[w];
		if (w == QCAR_WEIGHT_NONE || pf->n)
			continue;
		qcar_weight_ss ss;
		qcar_status st = qcar_weight_state_space(w, &ss);
		if (st != QCAR_OK)
			return st;
		const int n = ss.n;
		int lwork;
		if ((st = core_lapack_dgeev_lwork(n, &lwork)) != QCAR_OK)
			return st;
		double a[QCAR_WEIGHT_MAX_NSTATE * QCAR_WEIGHT_MAX_NSTATE];
		double vr[QCAR_WEIGHT_MAX_NSTATE * QCAR_WEIGHT_MAX_NSTATE];
		double wr[QCAR_WEIGHT_MAX_NSTATE], wi[QCAR_WEIGHT_MAX_NSTATE];
		double *work = malloc(sizeof(double) * (size_t)lwork);
		if (!work)
			return QCAR_ENOMEM;
		for (int i = 0; i < n; i++)
			for (int j = 0; j < n; j++)
				a[i + j * n] = ss.a[i][j];
		st = core_lapack_dgeev(n, a, wr, wi, vr, work, lwork);
		free(work);
		if (st != QCAR_OK)
			return st;
		double complex v[QCAR_WEIGHT_MAX_NSTATE * QCAR_WEIGHT_MAX_NSTATE];
		double complex rhs[QCAR_WEIGHT_MAX_NSTATE];
		for (int j = 0; j < n; j++) {
			pf->pole[j] = CMPLX(wr[j], wi[j]);
			for (int i = 0; i < n; i++) {
				if (wi[j] == 0.0)
					v[i + j * n] = vr[i + j * n];
				else if (wi[j] > 0.0)
					v[i + j * n] = CMPLX(vr[i + j * n], vr[i + (j + 1) * n]);
				else
					v[i + j * n] = CMPLX(vr[i + (j - 1) * n], -vr[i + j * n]);
			}
		}
		double complex cv[QCAR_WEIGHT_MAX_NSTATE];
		for (int j = 0; j < n; j++) {
			cv[j] = 0.0;
			for (int i = 0; i < n; i++)
				cv[j] += ss.c[i] * v[i + j * n];
		}
		for (int i = 0; i < n; i++)
			rhs[i] = ss.b[i];
		if ((st = core_csolve(n, 1, v, rhs, NULL)) != QCAR_OK)
			return st;
		for (int j = 0; j < n; j++) {
			pf->residue[j] = core_cmul(cv[j], rhs[j]);
			pf->half[j] = wi[j] > 0.0 ? 2.0 : wi[j] < 0.0 ? 0.0 : 1.0;
			pf->partner[j] = wi[j] > 0.0 ? j + 1 : wi[j] < 0.0 ? j - 1 : j;
			pf->inv_pole[j] = core_cinv(pf->pole[j]);
			for (int l = 0; l < n; l++)
				pf->g[j + l * QCAR_WEIGHT_MAX_NSTATE] =
					core_cinv(CMPLX(wr[j] + wr[l], wi[j] + wi[l]));
		}
		pf->n = n;
	}
	return QCAR_OK;
}

qcar_status qcar_ride_sweep_alloc(const qcar_ride *model, qcar_ride_sweep **out, qcar_error *err)
{
	core_error_clear(err);
	if (!model || !out || !model->assembled || model->ncontact < 1)
		return core_error_set(err, QCAR_EINVAL, "model", "no model, or not assembled");
	qcar_ride_sweep *s = calloc(1, sizeof *s);
	if (!s || !(s->base = qcar_ride_alloc())) {
		free(s);
		return core_error_set(err, QCAR_ENOMEM, "sweep", "out of memory");
	}
	qcar_ride_copy(s->base, model);
	qcar_ride_sweep_columns *c = &s->cols;
	c->nparam = model->nparam;
	qcar_status st = mode_columns(s, err);
	if (st == QCAR_OK) {
		c->nrow = qcar_ride_road_rows(s->base, c->row);
		for (int r = 0; r < c->nrow; r++)
			snprintf(c->name[2 * c->nmode + r], sizeof c->name[0], "%s", c->row[r].name);
		c->nvalue = 2 * c->nmode + c->nrow;
		if ((st = weight_fractions(s)) != QCAR_OK)
			core_error_set(err, st, "sweep", "the weightings' partial fractions: %s",
			               qcar_strerror(st));
	}
	if (st != QCAR_OK) {
		qcar_ride_sweep_free(s);
		return st;
	}
	for (int v = 0; v < QCAR_RIDE_SWEEP_MAX_VALUES; v++)
		s->max[v] = INFINITY;
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_ride_sweep_set_road(s, &road, QCAR_COHERENCE_ISOTROPIC);
	*out = s;
	return QCAR_OK;
}

void qcar_ride_sweep_free(qcar_ride_sweep *s)
{
	if (!s)
		return;
	qcar_ride_free(s->base);
	free(s);
}

const qcar_ride *qcar_ride_sweep_model(const qcar_ride_sweep *s)
{
	return s ? s->base : NULL;
}

const qcar_ride_sweep_columns *qcar_ride_sweep_columns_of(const qcar_ride_sweep *s)
{
	return s ? &s->cols : NULL;
}

int qcar_ride_sweep_value_index(const qcar_ride_sweep *s, const char *name)
{
	if (!s || !name)
		return -1;
	for (int v = 0; v < s->cols.nvalue; v++)
		if (strcmp(s->cols.name[v], name) == 0)
			return v;
	return -1;
}

/* Whether parameter p's value follows a ranged one: it is not set, and
 * its expression uses a ranged or a derived parameter. */
static int derived(const qcar_ride_sweep *s, int p, int depth)
{
	const qcar_ride_param *q = &s->base->param[p];
	if (s->ranged[p] || q->overridden || depth > s->base->nparam)
		return 0;
	for (int j = 0; j < s->base->nparam; j++)
		if (j != p && qcar_expr_uses(&q->def.expr, j) && (s->ranged[j] || derived(s, j, depth + 1)))
			return 1;
	return 0;
}

/* Assembles scratch, a copy of the base design, with param at x. */
static qcar_status assemble_at(const qcar_ride_sweep *s, qcar_ride *scratch, int param, double x,
                               qcar_error *err)
{
	qcar_ride_copy(scratch, s->base);
	qcar_status st = qcar_ride_set(scratch, s->base->param[param].name, x, err);
	return st == QCAR_OK ? qcar_ride_assemble(scratch, err) : st;
}

qcar_status qcar_ride_sweep_set_range(qcar_ride_sweep *s, int param, const qcar_range *r,
                                      qcar_error *err)
{
	core_error_clear(err);
	if (!s || param < 0 || param >= s->base->nparam || sweep_range_valid(r) != QCAR_OK)
		return core_error_set(err, QCAR_EINVAL, "sweep", "bad arguments");
	qcar_ride *scratch = qcar_ride_alloc();
	if (!scratch)
		return core_error_set(err, QCAR_ENOMEM, "sweep", "out of memory");
	const char *name = s->base->param[param].name;
	const double ends[2] = { r->lo, r->hi };
	qcar_status st = QCAR_OK;
	for (int e = 0; e < 2 && st == QCAR_OK; e++) {
		qcar_error why;
		why.message[0] = '\0';
		if ((st = assemble_at(s, scratch, param, ends[e], &why)) != QCAR_OK) {
			char x[QCAR_NUMBER_FORMAT_MAX];
			qcar_number_format(ends[e] + 0.0, x);
			core_error_set(err, st, name, "cannot assemble the model at %s = %s: %s", name, x,
			               why.message[0] ? why.message : qcar_strerror(st));
		}
	}
	qcar_ride_free(scratch);
	if (st != QCAR_OK)
		return st;
	s->range[param] = *r;
	s->ranged[param] = 1;
	for (int p = 0; p < s->base->nparam; p++)
		s->derived[p] = derived(s, p, 0);
	return QCAR_OK;
}

void qcar_ride_sweep_set_random(qcar_ride_sweep *s, uint64_t n, uint64_t seed)
{
	if (!s)
		return;
	s->random_n = n;
	s->seed = seed;
}

qcar_status qcar_ride_sweep_set_road(qcar_ride_sweep *s, const qcar_road *road,
                                     qcar_coherence coherence)
{
	if (!s || !road || (int)coherence < 0 || coherence > QCAR_COHERENCE_IDENTICAL ||
	    !qcar_road_velocity_is_white(road) || qcar_road_check(road, NULL) != QCAR_OK)
		return QCAR_EINVAL;
	s->road = *road;
	s->coherence = coherence;
	int one_track = 1;
	for (int c = 1; c < s->base->ncontact; c++)
		one_track &= s->base->contact[c].track == s->base->contact[0].track;
	s->coherence_exact = one_track ? QCAR_COHERENCE_IDENTICAL : coherence;
	return QCAR_OK;
}

qcar_status qcar_ride_sweep_set_max(qcar_ride_sweep *s, int column, double x)
{
	if (!s || column < 0 || column >= s->cols.nvalue || isnan(x))
		return QCAR_EINVAL;
	s->max[column] = x;
	return QCAR_OK;
}

void qcar_ride_sweep_set_check_all(qcar_ride_sweep *s, int on)
{
	if (s)
		s->check_all = on != 0;
}

const qcar_range *qcar_ride_sweep_range(const qcar_ride_sweep *s, int param)
{
	return s && param >= 0 && param < s->base->nparam && s->ranged[param] ? &s->range[param]
	                                                                        : NULL;
}

void qcar_ride_sweep_random(const qcar_ride_sweep *s, uint64_t *n, uint64_t *seed)
{
	if (n)
		*n = s ? s->random_n : 0;
	if (seed)
		*seed = s ? s->seed : 0;
}

void qcar_ride_sweep_road(const qcar_ride_sweep *s, qcar_road *road, qcar_coherence *coherence)
{
	if (s && road)
		*road = s->road;
	if (s && coherence)
		*coherence = s->coherence;
}

double qcar_ride_sweep_max(const qcar_ride_sweep *s, int column)
{
	return s && column >= 0 && column < s->cols.nvalue ? s->max[column] : NAN;
}

int qcar_ride_sweep_check_all(const qcar_ride_sweep *s)
{
	return s ? s->check_all : 0;
}

qcar_status qcar_ride_sweep_count(const qcar_ride_sweep *s, uint64_t *count)
{
	if (!s || !count)
		return QCAR_EINVAL;
	if (s->random_n) {
		if (s->random_n > QCAR_SPACE_MAX_DESIGNS)
			return QCAR_ERANGE;
		*count = s->random_n;
		return QCAR_OK;
	}
	uint64_t n = 1;
	for (int p = 0; p < s->base->nparam; p++) {
		if (!s->ranged[p])
			continue;
		const uint64_t r = s->range[p].n;   /* >= 1: n <= 2^63 before each step */
		if (r > QCAR_SPACE_MAX_DESIGNS / n)
			return QCAR_ERANGE;
		n *= r;
	}
	*count = n;
	return QCAR_OK;
}

/* The value of each ranged parameter in design index, into x[]: the
 * Cartesian product read as a mixed-radix number, the last parameter the
 * lowest digit, or the random draw of the quarter car's generator with p
 * the parameter's index in the model. */
static void design_values(const qcar_ride_sweep *s, uint64_t index, double *x)
{
	uint64_t rest = index;
	for (int p = s->base->nparam - 1; p >= 0; p--) {
		if (!s->ranged[p])
			continue;
		const qcar_range *r = &s->range[p];
		if (s->random_n) {
			const uint64_t stream = core_splitmix_output(s->seed, (uint64_t)p + 1);
			x[p] = sweep_random_value(r, stream, index);
		} else {
			x[p] = qcar_range_value(r, rest % r->n);
			rest /= r->n;
		}
	}
}

qcar_status qcar_ride_sweep_design(const qcar_ride_sweep *s, uint64_t index, double *value)
{
	uint64_t count;
	if (!value || qcar_ride_sweep_count(s, &count) != QCAR_OK || index >= count)
		return QCAR_EINVAL;
	for (int p = 0; p < s->base->nparam; p++)
		value[p] = s->derived[p] ? NAN : s->base->param[p].value;
	design_values(s, index, value);
	return QCAR_OK;
}

void sweep_ride_set_design(const qcar_ride_sweep *s, uint64_t index, qcar_ride *model)
{
	double x[QCAR_RIDE_MAX_PARAM];
	design_values(s, index, x);
	for (int p = 0; p < s->base->nparam; p++)
		if (s->ranged[p])
			qcar_ride_set(model, s->base->param[p].name, x[p], NULL);
}

qcar_ride_design *qcar_ride_designs_alloc(const qcar_ride_sweep *s, size_t n)
{
	if (!s || n == 0)
		return NULL;
	const size_t width = (size_t)(s->cols.nparam + s->cols.nvalue);
	if (n > SIZE_MAX / (sizeof(qcar_ride_design) + width * sizeof(double)))
		return NULL;
	/* One block: the rows, then their numbers (doubles, aligned after
	 * the rows: sizeof a row is a multiple of 8). */
	_Static_assert(sizeof(qcar_ride_design) % sizeof(double) == 0, "rows align their numbers");
	qcar_ride_design *rows = calloc(1, n * (sizeof *rows + width * sizeof(double)));
	if (!rows)
		return NULL;
	double *x = (double *)(void *)(rows + n);
	for (size_t i = 0; i < n; i++) {
		rows[i].param = x + i * width;
		rows[i].value = rows[i].param + s->cols.nparam;
	}
	return rows;
}

void qcar_ride_designs_free(qcar_ride_design *rows)
{
	free(rows);
}

void qcar_ride_design_point(const qcar_ride_design *d, const int *columns, int n, qcar_design *out)
{
	memset(out, 0, sizeof *out);
	out->index = d->index;
	out->feasible = d->feasible;
	out->status = d->status;
	for (int k = 0; k < n && k < QCAR_PARETO_MAX_OBJECTIVES; k++)
		out->value[k] = d->value[columns[k]];
}
