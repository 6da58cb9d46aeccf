/* pareto.c - the exact Pareto front of the designs offered, holding only
 * the front: for two objectives a treap in the order of the first, so
 * that testing an offer, removing what it dominates and inserting it take
 * O(log h) each; for more, one scan of the front (doc/theory-sweep.md). */
#include "sweep/sweep_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NIL SIZE_MAX

/* A member of a two-objective front: the design, its two objectives
 * (f, g) and its place in the treap (a binary search tree in the order
 * (f, g, index), a heap in prio). */
typedef struct node {
	qcar_design d;
	double f, g;
	size_t left, right;     /* NIL: none; a free node's right links the free list */
	uint64_t prio;
} node;

struct qcar_pareto {
	int n_obj;
	qcar_sweep_value obj[QCAR_PARETO_MAX_OBJECTIVES];
	/* Two objectives: the treap, its nodes in node[0 .. node_cap), of
	 * which members; the unused ones on a free list. */
	node *node;
	size_t node_cap, members, root, free_list;
	uint64_t rng;           /* the priorities: deterministic, per front */
	/* More objectives: the front, d[0 .. n), in no order.  Two: the
	 * copy qcar_pareto_designs hands out. */
	qcar_design *d;
	size_t n, cap;
	int by_index;           /* d sorted by index and, for two, up to date */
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
	f->root = f->free_list = NIL;
	f->rng = UINT64_C(0x9e3779b97f4a7c15);
	return f;
}

void qcar_pareto_free(qcar_pareto *front)
{
	if (!front)
		return;
	free(front->node);
	free(front->d);
	free(front);
}

/* Room for one more design in d. */
static qcar_status reserve_d(qcar_pareto *f, size_t need)
{
	if (need <= f->cap)
		return QCAR_OK;
	size_t cap = f->cap ? f->cap : 64;
	while (cap < need)
		cap *= 2;
	if (cap > SIZE_MAX / sizeof *f->d)
		return QCAR_ENOMEM;
	qcar_design *d = realloc(f->d, cap * sizeof *d);
	if (!d)
		return QCAR_ENOMEM;
	f->d = d;
	f->cap = cap;
	return QCAR_OK;
}

/* ---- two objectives: the treap ----
 *
 * Along the in-order sequence f rises and g falls strictly between
 * distinct points, equal points side by side.  Splits are by predicates
 * that hold on a prefix of that sequence. */

static size_t node_new(qcar_pareto *f, const qcar_design *d)
{
	if (f->free_list == NIL) {
		const size_t cap = f->node_cap ? 2 * f->node_cap : 64;
		if (cap > SIZE_MAX / sizeof *f->node)
			return NIL;
		node *grown = realloc(f->node, cap * sizeof *grown);
		if (!grown)
			return NIL;
		for (size_t i = cap; i-- > f->node_cap;) {
			grown[i].right = f->free_list;
			f->free_list = i;
		}
		f->node = grown;
		f->node_cap = cap;
	}
	const size_t i = f->free_list;
	node *x = &f->node[i];
	f->free_list = x->right;
	x->d = *d;
	x->f = d->value[f->obj[0]];
	x->g = d->value[f->obj[1]];
	x->left = x->right = NIL;
	/* xorshift64*: the tree's shape, not the front, depends on it */
	f->rng ^= f->rng >> 12;
	f->rng ^= f->rng << 25;
	f->rng ^= f->rng >> 27;
	x->prio = f->rng * UINT64_C(2685821657736338717);
	f->members++;
	return i;
}

/* Returns the subtree t to the free list. */
static void free_subtree(qcar_pareto *f, size_t t)
{
	while (t != NIL) {
		free_subtree(f, f->node[t].left);
		const size_t right = f->node[t].right;
		f->node[t].right = f->free_list;
		f->free_list = t;
		f->members--;
		t = right;
	}
}

typedef enum split_by {
	BEFORE_F,        /* f < a */
	G_AT_LEAST,      /* g >= b */
	BEFORE_KEY       /* (f, g, index) < (a, b, index) */
} split_by;

static int holds(const node *x, split_by by, double a, double b, uint64_t index)
{
	switch (by) {
	case BEFORE_F:
		return x->f < a;
	case G_AT_LEAST:
		return x->g >= b;
	case BEFORE_KEY:
		break;
	}
	if (x->f != a)
		return x->f < a;
	if (x->g != b)
		return x->g < b;
	return x->d.index < index;
}

/* t into *l (the prefix where the predicate holds) and *r. */
static void split(qcar_pareto *f, size_t t, split_by by, double a, double b, uint64_t index,
                  size_t *l, size_t *r)
{
	if (t == NIL) {
		*l = *r = NIL;
		return;
	}
	node *x = &f->node[t];
	if (holds(x, by, a, b, index)) {
		split(f, x->right, by, a, b, index, &x->right, r);
		*l = t;
	} else {
		split(f, x->left, by, a, b, index, l, &x->left);
		*r = t;
	}
}

/* l followed by r. */
static size_t merge(qcar_pareto *f, size_t l, size_t r)
{
	if (l == NIL)
		return r;
	if (r == NIL)
		return l;
	if (f->node[l].prio > f->node[r].prio) {
		f->node[l].right = merge(f, f->node[l].right, r);
		return l;
	}
	f->node[r].left = merge(f, l, f->node[r].left);
	return r;
}

/* The member with the least g among those with f <= a: the last of them. */
static const node *last_at_most(const qcar_pareto *f, double a)
{
	const node *best = NULL;
	for (size_t t = f->root; t != NIL;) {
		const node *x = &f->node[t];
		if (x->f <= a) {
			best = x;
			t = x->right;
		} else {
			t = x->left;
		}
	}
	return best;
}

/* p = (a, b) is dominated exactly when the last member with f <= a is no
 * better; else it dominates exactly the members with f >= a and g >= b,
 * a run from the first member with f >= a. */
static qcar_status add_two(qcar_pareto *f, const qcar_design *p)
{
	const double a = p->value[f->obj[0]], b = p->value[f->obj[1]];
	const node *q = last_at_most(f, a);
	if (q && (q->g < b || (q->g == b && q->f < a)))
		return QCAR_OK;
	const int tie = q && q->g == b;   /* equal to q; read before node_new moves q */
	const size_t x = node_new(f, p);
	if (x == NIL)
		return QCAR_ENOMEM;
	f->by_index = 0;
	size_t l, r;
	if (tie) {   /* kept beside its equals */
		split(f, f->root, BEFORE_KEY, a, b, p->index, &l, &r);
		f->root = merge(f, merge(f, l, x), r);
		return QCAR_OK;
	}
	size_t run, rest;
	split(f, f->root, BEFORE_F, a, b, 0, &l, &r);
	split(f, r, G_AT_LEAST, a, b, 0, &run, &rest);
	free_subtree(f, run);
	f->root = merge(f, merge(f, l, x), rest);
	return QCAR_OK;
}

static void copy_in_order(const qcar_pareto *f, size_t t, qcar_design *out, size_t *n)
{
	while (t != NIL) {
		copy_in_order(f, f->node[t].left, out, n);
		out[(*n)++] = f->node[t].d;
		t = f->node[t].right;
	}
}

/* ---- more objectives: the scan ---- */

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

/* One pass.  A member that dominates p ends it before anything was
 * dropped: had p dominated an earlier member, that member would be
 * dominated by a member of the front. */
static qcar_status add_scan(qcar_pareto *f, const qcar_design *p)
{
	qcar_status st = reserve_d(f, f->n + 1);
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

static int by_index(const void *pa, const void *pb)
{
	const qcar_design *a = pa, *b = pb;
	return (a->index > b->index) - (a->index < b->index);
}

const qcar_design *qcar_pareto_designs(qcar_pareto *front, size_t *n)
{
	if (n)
		*n = 0;
	if (!front || !n)
		return NULL;
	if (!front->by_index) {
		if (front->n_obj == 2) {
			if (reserve_d(front, front->members) != QCAR_OK)
				return NULL;
			front->n = 0;
			copy_in_order(front, front->root, front->d, &front->n);
		}
		if (front->n > 1)   /* qsort must not see the NULL of an empty front */
			qsort(front->d, front->n, sizeof *front->d, by_index);
		front->by_index = 1;
	}
	*n = front->n;
	return front->n ? front->d : NULL;
}
