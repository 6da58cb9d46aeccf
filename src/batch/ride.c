/* ride.c - a ride model's sweep as a batch: the header and rows of its
 * CSV (any width), the hash that ties its shards to it, and its run by
 * the engine of run.c. */
#include "batch/batch_private.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Appends s (n bytes) at buf[*len] within cap (NUL-terminated). */
static void put(char *buf, size_t cap, size_t *len, const char *s)
{
	size_t n = strlen(s);
	if (*len < cap) {
		size_t room = cap - *len - 1;
		memcpy(buf + *len, s, n < room ? n : room);
		buf[*len + (n < room ? n : room)] = '\0';
	}
	*len += n;
}

size_t qcar_batch_ride_header(const qcar_ride_sweep *sweep, char *buf, size_t cap)
{
	size_t len = 0;
	if (cap)
		buf[0] = '\0';
	const qcar_ride *m = qcar_ride_sweep_model(sweep);
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(sweep);
	if (!m || !c)
		return 0;
	put(buf, cap, &len, "index");
	for (int p = 0; p < c->nparam; p++) {
		put(buf, cap, &len, ",");
		put(buf, cap, &len, m->param[p].name);
	}
	for (int v = 0; v < c->nvalue; v++) {
		put(buf, cap, &len, ",");
		put(buf, cap, &len, c->name[v]);
	}
	put(buf, cap, &len, ",feasible,route");
	return len;
}

size_t qcar_batch_ride_row_max(const qcar_ride_sweep *sweep)
{
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(sweep);
	if (!c)
		return 0;
	/* index, the numbers and their commas, feasible, the route's name */
	return 24 + (size_t)(c->nparam + c->nvalue) * (QCAR_NUMBER_FORMAT_MAX + 1) + 16;
}

size_t qcar_batch_ride_row_format(const qcar_ride_sweep *sweep, const qcar_ride_design *d,
                                  char *buf)
{
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(sweep);
	char *o = buf;
	o += batch_put_integer(o, d->index);
	for (int p = 0; p < c->nparam; p++) {
		*o++ = ',';
		o += batch_put_number(o, d->param[p]);
	}
	for (int v = 0; v < c->nvalue; v++) {
		*o++ = ',';
		o += batch_put_number(o, d->value[v]);
	}
	*o++ = ',';
	*o++ = d->feasible ? '1' : '0';
	*o++ = ',';
	const char *route = qcar_ride_route_name(d->route);
	const size_t n = strlen(route);
	memcpy(o, route, n);
	o += n;
	*o++ = '\n';
	return (size_t)(o - buf);
}

int qcar_batch_ride_front_candidate(const qcar_ride_design *d, const int *columns, int n)
{
	if (!d->feasible)
		return 0;
	for (int k = 0; k < n; k++)
		if (isnan(d->value[columns[k]]))
			return 0;
	return 1;
}

int qcar_batch_ride_objectives_parse(const qcar_ride_sweep *sweep, const char *list,
                                     int *out, const char **bad)
{
	int n = 0;
	*bad = "expected column names separated by commas";
	if (!sweep || !*list || list[strlen(list) - 1] == ',')
		return 0;
	for (const char *tok = list; *tok;) {
		size_t len = strcspn(tok, ",");
		char name[QCAR_RIDE_SWEEP_NAME_MAX];
		if (len == 0)
			return 0;
		int v = -1;
		if (len < sizeof name) {
			memcpy(name, tok, len);
			name[len] = '\0';
			v = qcar_ride_sweep_value_index(sweep, name);
		}
		if (v < 0) {
			*bad = "unknown column";
			return 0;
		}
		for (int i = 0; i < n; i++)
			if (out[i] == v) {
				*bad = "a column listed twice";
				return 0;
			}
		if (n == QCAR_PARETO_MAX_OBJECTIVES) {
			*bad = "more objectives than a front takes";
			return 0;
		}
		out[n++] = v;
		tok += len + (tok[len] == ',');
	}
	return n;
}

/* ---- the hash ---- */

static void fnv_numbers(uint64_t *h, const double *x, size_t n)
{
	for (size_t i = 0; i < n; i++)
		batch_fnv_number(h, x[i]);
}

uint64_t qcar_batch_ride_hash(const qcar_ride_sweep *sweep, const int *objectives,
                              int n_objectives)
{
	static const char *const kind[] = { "fixed", "lin", "log", "list" };
	const qcar_ride *m = qcar_ride_sweep_model(sweep);
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(sweep);
	uint64_t h = QCAR_FNV1A_OFFSET;
	if (!m)
		return h;
	/* The model: its columns, its parameters' base values, and its
	 * assembled numbers, so that two models of one name differ. */
	batch_fnv(&h, "model=");
	batch_fnv(&h, m->name);
	for (int v = 0; v < c->nvalue; v++) {
		batch_fnv(&h, c->name[v]);
		batch_fnv(&h, ",");
	}
	const size_t n = (size_t)m->ndof, nc = (size_t)m->ncontact;
	fnv_numbers(&h, m->m, n * n);
	fnv_numbers(&h, m->c, n * n);
	fnv_numbers(&h, m->k, n * n);
	fnv_numbers(&h, m->kr, n * nc);
	fnv_numbers(&h, m->cr, n * nc);
	for (int i = 0; i < m->ncontact; i++) {
		batch_fnv_number(&h, m->contact[i].x.value);
		batch_fnv_number(&h, (double)m->contact[i].track);
	}
	for (int o = 0; o < m->noutput; o++) {
		fnv_numbers(&h, m->output[o].sc, (size_t)m->nstate);
		fnv_numbers(&h, m->output[o].sd, nc);
		fnv_numbers(&h, m->output[o].se, nc);
		batch_fnv_number(&h, m->output[o].factor.value);
	}
	uint64_t random_n, seed;
	qcar_ride_sweep_random(sweep, &random_n, &seed);
	char buf[64 + QCAR_RIDE_NAME_MAX];
	for (int p = 0; p < m->nparam; p++) {
		const qcar_range *r = qcar_ride_sweep_range(sweep, p);
		snprintf(buf, sizeof buf, "%s=", m->param[p].name);
		batch_fnv(&h, buf);
		if (!r) {
			batch_fnv_number(&h, m->param[p].value);
			continue;
		}
		batch_fnv(&h, kind[r->kind]);
		batch_fnv(&h, ":");
		if (r->kind == QCAR_RANGE_LIST) {
			fnv_numbers(&h, r->list, (size_t)r->n);
		} else {
			batch_fnv_number(&h, r->lo);
			batch_fnv_number(&h, r->hi);
			if (!random_n) {   /* --random ignores N */
				snprintf(buf, sizeof buf, "n%llu;", (unsigned long long)r->n);
				batch_fnv(&h, buf);
			}
		}
	}
	qcar_road road;
	qcar_coherence coherence;
	qcar_ride_sweep_road(sweep, &road, &coherence);
	snprintf(buf, sizeof buf, "random=%llu;seed=%llu;coherence=%s;road=",
	         (unsigned long long)random_n, random_n ? (unsigned long long)seed : 0ull,
	         qcar_coherence_name(coherence));
	batch_fnv(&h, buf);
	batch_fnv_number(&h, road.gd0_m3);
	batch_fnv_number(&h, road.speed_m_s);
	for (int v = 0; v < c->nvalue; v++) {
		const double x = qcar_ride_sweep_max(sweep, v);
		if (x != INFINITY) {
			batch_fnv(&h, "max ");
			batch_fnv(&h, c->name[v]);
			batch_fnv(&h, "=");
			batch_fnv_number(&h, x);
		}
	}
	batch_fnv(&h, "objectives=");
	for (int k = 0; k < n_objectives; k++) {
		batch_fnv(&h, c->name[objectives[k]]);
		batch_fnv(&h, ",");
	}
	return h;
}

/* ---- the run ---- */

static void *ride_rows_alloc(const void *sweep, size_t n)
{
	return qcar_ride_designs_alloc(sweep, n);
}

static void ride_rows_free(void *rows)
{
	qcar_ride_designs_free(rows);
}

static void *ride_ws_alloc(const void *sweep)
{
	return qcar_ride_sweep_workspace_alloc(sweep);
}

static void ride_ws_free(void *ws)
{
	qcar_ride_sweep_workspace_free(ws);
}

static qcar_status ride_eval(const void *sweep, uint64_t i0, uint64_t i1, void *rows, void *ws,
                             qcar_sweep_check *check, qcar_error *err)
{
	return qcar_ride_sweep_eval(sweep, i0, i1, rows, ws, check, err);
}

static size_t ride_format(const void *sweep, const void *rows, size_t i, char *buf)
{
	return qcar_batch_ride_row_format(sweep, (const qcar_ride_design *)rows + i, buf);
}

static qcar_status ride_sink(const void *ctx, const void *rows, size_t n, const char *text,
                             size_t len)
{
	const qcar_batch_ride_options *opt = ctx;
	return opt->sink(opt->ctx, rows, n, text, len);
}

qcar_status qcar_batch_ride_run(const qcar_ride_sweep *sweep, const qcar_batch_ride_options *opt,
                                qcar_sweep_check *check, qcar_error *err)
{
	core_error_clear(err);
	if (!sweep || !opt)
		return core_error_set(err, QCAR_EINVAL, "sweep", "bad arguments");
	const batch_job job = { sweep, qcar_batch_ride_row_max(sweep), ride_rows_alloc,
	                        ride_rows_free, ride_ws_alloc, ride_ws_free, ride_eval, ride_format,
	                        ride_sink, opt, opt->sink != NULL };
	return batch_run(&job, opt->i0, opt->i1, opt->threads, opt->want_text, opt->progress,
	                 opt->progress_ms, opt->ctx, check, err);
}
