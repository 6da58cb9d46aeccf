/* ride_eval.c - a block of a ride model's designs evaluated: each set on
 * the worker's own copy of the model and assembled, its modes and exact
 * road rows from one eigen-decomposition (ride_modal.c), else the
 * quadrature, the constraints, and the cross-check of a fixed sample (or
 * every design) against qcar_ride_modes_compute and
 * qcar_ride_road_lyapunov_rows. */
#include "sweep/sweep_private.h"

#include <stdlib.h>
#include <string.h>

/* An RMS below this fraction of the largest of its unit is zero to
 * rounding: sqrt(1e4 eps), the RMS of a variance of 1e4 eps of the
 * largest. */
#define CHECK_ZERO 1.5e-6

struct qcar_ride_sweep_workspace {
	qcar_ride *model;              /* the worker's copy of the base design */
	sweep_ride_kernel *kernel;
	qcar_ride_modes *modes;        /* the cross-check's */
	qcar_ride_road_quad quad;
	double rms[QCAR_RIDE_ROAD_MAX_ROWS];
	double check_rms[QCAR_RIDE_ROAD_MAX_ROWS];
};

qcar_ride_sweep_workspace *qcar_ride_sweep_workspace_alloc(const qcar_ride_sweep *s)
{
	if (!s)
		return NULL;
	qcar_ride_sweep_workspace *ws = calloc(1, sizeof *ws);
	if (!ws)
		return NULL;
	ws->model = qcar_ride_alloc();
	ws->kernel = sweep_ride_kernel_alloc(s);
	ws->modes = malloc(sizeof *ws->modes);
	if (!ws->model || !ws->kernel || !ws->modes) {
		qcar_ride_sweep_workspace_free(ws);
		return NULL;
	}
	qcar_ride_copy(ws->model, s->base);
	return ws;
}

void qcar_ride_sweep_workspace_free(qcar_ride_sweep_workspace *ws)
{
	if (!ws)
		return;
	qcar_ride_free(ws->model);
	sweep_ride_kernel_free(ws->kernel);
	free(ws->modes);
	free(ws);
}

/* A numerical failure of one design: flagged, and the sweep goes on. */
static int flaggable(qcar_status st)
{
	return st == QCAR_ENONFINITE || st == QCAR_ENOCONVERGE || st == QCAR_ELAPACK;
}

static void flag(qcar_ride_design *row, qcar_status st, int nvalue, qcar_sweep_check *check)
{
	row->status = st;
	row->route = QCAR_RIDE_ROUTE_NONE;
	for (int v = 0; v < nvalue; v++)
		row->value[v] = NAN;
	if (check) {
		check->unsolved++;
		if (row->index < check->first_unsolved_index)
			check->first_unsolved_index = row->index;
	}
}

static double rel_diff(double x, double ref)
{
	if (x == ref)
		return 0.0;   /* equal infinities too */
	const double d = ref != 0.0 ? fabs(x - ref) / fabs(ref) : fabs(x - ref);
	return isnan(d) ? INFINITY : d;
}

/* The design's modes and road rows against the library's own routes:
 * qcar_ride_modes_compute (the oscillatory modes in order: fn, zeta,
 * label) and qcar_ride_road_lyapunov_rows (every row it gives). */
static qcar_status compare(const qcar_ride_sweep *s, qcar_ride_sweep_workspace *ws,
                           const qcar_ride_design *row, qcar_sweep_check *check)
{
	const qcar_ride *m = ws->model;
	const qcar_ride_sweep_columns *c = &s->cols;
	qcar_status st = qcar_ride_modes_compute(m, ws->modes);
	if (st != QCAR_OK)
		return st;
	check->checked++;
	/* The reference's modes into the columns by the same rule. */
	double fn[QCAR_RIDE_SWEEP_MAX_MODES], zeta[QCAR_RIDE_SWEEP_MAX_MODES];
	int seen[QCAR_RIDE_SWEEP_MAX_MODES] = { 0 };
	for (int j = 0; j < ws->modes->npole; j++) {
		const qcar_ride_pole *p = &ws->modes->pole[j];
		if (!(p->im > 0.0))
			continue;
		int rank = 1;
		for (int i = 0; i < j; i++)
			rank += ws->modes->pole[i].im > 0.0 && strcmp(ws->modes->pole[i].label, p->label) == 0;
		for (int col = 0; col < c->nmode; col++)
			if (c->mode_rank[col] == rank && strcmp(c->mode_label[col], p->label) == 0) {
				seen[col] = 1;
				fn[col] = p->fn_hz;
				zeta[col] = p->zeta;
			}
	}
	int mismatch = 0;
	double dfn = 0.0, dzeta = 0.0;
	for (int col = 0; col < c->nmode; col++) {
		const double x = row->value[2 * col], z = row->value[2 * col + 1];
		if (seen[col] != !isnan(x)) {
			mismatch = 1;
			continue;
		}
		if (!seen[col])
			continue;
		dfn = fmax(dfn, rel_diff(x, fn[col]));
		dzeta = fmax(dzeta, rel_diff(z, zeta[col]));
	}
	check->label_mismatches += (uint64_t)mismatch;
	sweep_check_worst(&check->max_fn_rel, &check->worst_fn_index, dfn, row->index);
	sweep_check_worst(&check->max_zeta_rel, &check->worst_zeta_index, dzeta, row->index);

	if (row->route != QCAR_RIDE_ROUTE_LYAPUNOV)
		return QCAR_OK;
	st = qcar_ride_road_lyapunov_rows(m, &s->road, s->coherence_exact, ws->check_rms);
	if (st != QCAR_OK)
		return st;
	/* A row that both routes find zero to rounding beside the largest row
	 * of its unit (roll on identical tracks) agrees, whatever its digits. */
	double drms = 0.0;
	int infinite = 0;
	for (int r = 0; r < c->nrow; r++) {
		const double ref = ws->check_rms[r], x = row->value[2 * c->nmode + r];
		if (isnan(ref))
			continue;
		if (isinf(ref) != isinf(x)) {
			infinite = 1;
			continue;
		}
		double largest = 0.0;
		for (int q = 0; q < c->nrow; q++)
			if (strcmp(c->row[q].unit, c->row[r].unit) == 0 && isfinite(ws->check_rms[q]))
				largest = fmax(largest, ws->check_rms[q]);
		const double zero = CHECK_ZERO * largest;
		if (!(ref <= zero && x <= zero))
			drms = fmax(drms, rel_diff(x, ref));
	}
	sweep_check_worst(&check->max_rms_rel, &check->worst_rms_index, drms, row->index);
	check->infinite_disagreements += (uint64_t)infinite;
	return QCAR_OK;
}

static qcar_status eval_one(const qcar_ride_sweep *s, uint64_t index, qcar_ride_design *row,
                            qcar_ride_sweep_workspace *ws, qcar_sweep_check *check)
{
	const qcar_ride_sweep_columns *c = &s->cols;
	qcar_ride *m = ws->model;
	row->index = index;
	row->status = QCAR_OK;
	row->route = QCAR_RIDE_ROUTE_LYAPUNOV;
	sweep_ride_set_design(s, index, m);
	qcar_status st = qcar_ride_assemble(m, NULL);
	if (st != QCAR_OK) {
		/* A corner of the ranges where the model is not one (a mass <= 0):
		 * the parameters as far as known without it. */
		qcar_ride_sweep_design(s, index, row->param);
		flag(row, st, c->nvalue, check);
		row->feasible = 0;
		return QCAR_OK;
	}
	for (int p = 0; p < c->nparam; p++)
		row->param[p] = m->param[p].value;

	double *rms = ws->rms;
	st = sweep_ride_kernel_eval(ws->kernel, s, m, row->value, rms);
	int exact = st == QCAR_OK;
	for (int r = 0; exact && r < c->nrow; r++)
		exact = !isnan(rms[r]);
	if (st == QCAR_OK && !exact) {
		row->route = QCAR_RIDE_ROUTE_QUADRATURE;
		st = qcar_ride_road_quadrature(m, &s->road, s->coherence, &ws->quad);
		for (int r = 0; st == QCAR_OK && r < c->nrow; r++)
			rms[r] = ws->quad.rms[r];
	}
	if (st != QCAR_OK) {
		if (!flaggable(st))
			return st;
		flag(row, st, c->nvalue, check);
		row->feasible = 0;
		return QCAR_OK;
	}
	memcpy(row->value + 2 * c->nmode, rms, sizeof(double) * (size_t)c->nrow);

	row->feasible = 1;
	for (int v = 0; v < c->nvalue; v++)
		if (s->max[v] < INFINITY && !(row->value[v] <= s->max[v]))
			row->feasible = 0;
	if (check && (s->check_all || index % QCAR_SWEEP_CHECK_STRIDE == 0) &&
	    (st = compare(s, ws, row, check)) != QCAR_OK && !flaggable(st))
		return st;
	return QCAR_OK;
}

qcar_status qcar_ride_sweep_eval(const qcar_ride_sweep *s, uint64_t i0, uint64_t i1,
                                 qcar_ride_design *rows, qcar_ride_sweep_workspace *ws,
                                 qcar_sweep_check *check, qcar_error *err)
{
	core_error_clear(err);
	uint64_t count;
	if (!s || !ws || (!rows && i1 > i0) || i0 > i1 || qcar_ride_sweep_count(s, &count) != QCAR_OK ||
	    i1 > count)
		return core_error_set(err, QCAR_EINVAL, "sweep", "bad arguments");
	for (uint64_t i = i0; i < i1; i++) {
		qcar_status st = eval_one(s, i, &rows[i - i0], ws, check);
		if (st != QCAR_OK)
			return core_error_set(err, st, "design", "design %llu: %s", (unsigned long long)i,
			                      qcar_strerror(st));
	}
	return QCAR_OK;
}
