/* pareto.c - the exact Pareto front of the designs offered, holding only
 * the front: sorted by the first objective and searched by bisection for
 * two objectives, scanned for more (doc/theory-sweep.md). */
#include "sweep/sweep_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct qcar_pareto {
	int n_obj;
	qcar_sweep_value obj[QCAR_PARETO_MAX_OBJECTIVES];
	qcar_design *d;          /* the front, d[0 .. n) */
	size_t n, cap;
	/* Two objectives keep d by (objective 1, objective 2, index), so that
	 * objective 2 is non-increasing along it; qcar_pareto_designs sorts it
	 * by index instead (by_index), and the next offer sorts it back.  More
	 * objectives keep d in no order; by_index says whether it is sorted. */
	int by_index;
};

qcar_pareto *qcar_pareto_alloc(const qcar_sweep_value *objectives, int n)
{
	if (!objectives || n < 1 || n > QCAR_PARETO_MAX_OBJECTIVES)
		return NULL;
	for (int i = 0; i < n; i++) {
		if ((unsigned)objectives[i] >= QCAR_SWEEP_VALUE_COUNT)
			return NULL;
		for (int j = 0; j < i; j++)
			if (objectives[j] == objectives[i])
				return NULL;
	}
	qcar_pareto *f = calloc(1, sizeof *f);
	if (!f)
		return NULL;
	f->n_obj = n;
	memcpy(f->obj, objectives, (size_t)n * sizeof *objectives);
	return f;
}

void qcar_pareto_free(qcar_pareto *front)
{
	if (!front)
		return;
	free(front->d);
	free(front);
}

static qcar_status reserve(qcar_pareto *f)
{
	if (f->n < f->cap)
		return QCAR_OK;
	const size_t cap = f->cap ? 2 * f->cap : 64;
	if (cap > SIZE_MAX / sizeof *f->d)
		return QCAR_ENOMEM;
	qcar_design *d = realloc(f->d, cap * sizeof *d);
	if (!d)
		return QCAR_ENOMEM;
	f->d = d;
	f->cap = cap;
	return QCAR_OK;
}

/* The order of d: by_objectives, objective 1, objective 2, index (the
 * order of add_two); else index alone. */
static int before(const qcar_pareto *f, const qcar_design *x, const qcar_design *y,
                  int by_objectives)
{
	for (int k = 0; by_objectives && k < f->n_obj && k < 2; k++) {
		const double u = x->value[f->obj[k]], v = y->value[f->obj[k]];
		if (u != v)
			return u < v;
	}
	return x->index < y->index;
}

static void swap(qcar_design *x, qcar_design *y)
{
	const qcar_design t = *x;
	*x = *y;
	*y = t;
}

/* Heapsort in place: no memory beyond the front, and qsort could not be
 * told the objectives without a global. */
static void sort_front(qcar_pareto *f, int by_objectives)
{
	qcar_design *d = f->d;
	const size_t n = f->n;
	for (size_t end = n, start = n / 2;;) {
		size_t root;
		if (start > 0) {
			root = --start;          /* building the heap */
		} else {
			if (end < 2)
				break;
			swap(&d[0], &d[--end]);   /* the greatest to its place */
			root = 0;
		}
		for (size_t child; (child = 2 * root + 1) < end; root = child) {
			if (child + 1 < end && before(f, &d[child], &d[child + 1], by_objectives))
				child++;
			if (!before(f, &d[root], &d[child], by_objectives))
				break;
			swap(&d[root], &d[child]);
		}
	}
}

/* Two objectives.  Along d, objective 1 rises and objective 2 falls
 * strictly between distinct points, equal points side by side.  The
 * member with the least objective 2 among those with objective 1 <= a is
 * the last of them: p is dominated exactly when it is no better than that
 * one.  What p dominates has objective 1 >= a and objective 2 >= b: a run
 * that begins at the first member with objective 1 >= a. */
static qcar_status add_two(qcar_pareto *f, const qcar_design *p)
{
	if (f->by_index) {
		sort_front(f, 1);
		f->by_index = 0;
	}
	const double a = p->value[f->obj[0]], b = p->value[f->obj[1]];
	const qcar_sweep_value o1 = f->obj[0], o2 = f->obj[1];
	qcar_design *d = f->d;
	size_t lo = 0, hi = f->n;   /* first member with objective 1 > a */
	while (lo < hi) {
		const size_t mid = lo + (hi - lo) / 2;
		if (d[mid].value[o1] <= a)
			lo = mid + 1;
		else
			hi = mid;
	}
	const size_t after = lo;
	if (after > 0) {
		const double q1 = d[after - 1].value[o1], q2 = d[after - 1].value[o2];
		if (q2 < b || (q2 == b && q1 < a))
			return QCAR_OK;   /* dominated */
		if (q2 == b) {          /* equal to the points before after: a tie */
			qcar_status st = reserve(f);
			if (st != QCAR_OK)
				return st;
			memmove(&f->d[after + 1], &f->d[after], (f->n - after) * sizeof *f->d);
			f->d[after] = *p;
			f->n++;
			return QCAR_OK;
		}
	}
	lo = 0;
	hi = after;                  /* first member with objective 1 >= a */
	while (lo < hi) {
		const size_t mid = lo + (hi - lo) / 2;
		if (d[mid].value[o1] < a)
			lo = mid + 1;
		else
			hi = mid;
	}
	const size_t start = lo;
	hi = f->n;                   /* first member from start with objective 2 < b */
	while (lo < hi) {
		const size_t mid = lo + (hi - lo) / 2;
		if (d[mid].value[o2] >= b)
			lo = mid + 1;
		else
			hi = mid;
	}
	const size_t end = lo;
	if (end == start) {
		qcar_status st = reserve(f);
		if (st != QCAR_OK)
			return st;
		memmove(&f->d[start + 1], &f->d[start], (f->n - start) * sizeof *f->d);
		f->n++;
	} else if (end > start + 1) {
		memmove(&f->d[start + 1], &f->d[end], (f->n - end) * sizeof *f->d);
		f->n -= end - start - 1;
	}
	f->d[start] = *p;
	return QCAR_OK;
}

/* 1: q dominates p; -1: p dominates q; 0: neither (equal points too). */
static int dominance(const qcar_pareto *f, const qcar_design *q, const qcar_design *p)
{
	int q_better = 0, p_better = 0;
	for (int k = 0; k < f->n_obj; k++) {
		const double x = q->value[f->obj[k]], y = p->value[f->obj[k]];
		q_better |= x < y;
		p_better |= y < x;
	}
	return q_better && !p_better ? 1 : p_better && !q_better ? -1 : 0;
}

/* Any number of objectives: one pass.  A member that dominates p ends it
 * before anything was dropped: had p dominated an earlier member, that
 * member would be dominated by a member of the front. */
static qcar_status add_scan(qcar_pareto *f, const qcar_design *p)
{
	qcar_status st = reserve(f);
	if (st != QCAR_OK)
		return st;
	size_t keep = 0;
	for (size_t i = 0; i < f->n; i++) {
		const int dom = dominance(f, &f->d[i], p);
		if (dom > 0)
			return QCAR_OK;
		if (dom < 0)
			continue;
		if (keep != i)
			f->d[keep] = f->d[i];
		keep++;
	}
	f->d[keep] = *p;
	f->n = keep + 1;
	f->by_index = 0;
	return QCAR_OK;
}

qcar_status qcar_pareto_add(qcar_pareto *front, const qcar_design *d)
{
	if (!front || !d)
		return QCAR_EINVAL;
	if (!d->feasible)
		return QCAR_OK;
	for (int k = 0; k < front->n_obj; k++)
		if (isnan(d->value[front->obj[k]]))
			return QCAR_OK;
	return front->n_obj == 2 ? add_two(front, d) : add_scan(front, d);
}

const qcar_design *qcar_pareto_designs(qcar_pareto *front, size_t *n)
{
	if (n)
		*n = 0;
	if (!front || !n || front->n == 0)
		return NULL;
	if (!front->by_index) {
		sort_front(front, 0);
		front->by_index = 1;
	}
	*n = front->n;
	return front->d;
}
