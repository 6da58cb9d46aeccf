/* test_sweep_pareto.c - the Pareto front against an O(n^2) brute force on
 * random sets full of ties and duplicates, with NaN objectives and
 * infeasible designs, for one, two and three objectives, in random
 * offering orders, reading the front between offers too. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "qcar.h"
#include "testutil.h"   /* tu_xorshift64s */

static uint64_t rng_state = 0x2545f4914f6cdd1du;
static uint64_t rng_next(void)
{
	return tu_xorshift64s(&rng_state);
}

static const qcar_sweep_value objectives[3] = {
	QCAR_SWEEP_BODY_ACC_WK, QCAR_SWEEP_TIRE_LOAD_RATIO, QCAR_SWEEP_TRAVEL
};

/* A design whose objectives take few distinct values (ties), sometimes
 * on a line of equal sums (many mutually non-dominated points), now and
 * then NaN or infinite, some infeasible. */
static qcar_design random_design(uint64_t index, int levels)
{
	qcar_design d;
	memset(&d, 0, sizeof d);
	d.index = index;
	d.feasible = rng_next() % 8 != 0;
	for (int v = 0; v < QCAR_SWEEP_VALUE_COUNT; v++)
		d.value[v] = (double)(rng_next() % (uint64_t)levels) * 0.25;
	if (rng_next() % 3 == 0)   /* on the anti-diagonal: a front of its own */
		d.value[objectives[1]] = (double)levels * 0.25 - d.value[objectives[0]];
	const uint64_t r = rng_next() % 50;
	if (r == 0)
		d.value[objectives[rng_next() % 3]] = NAN;
	else if (r == 1)
		d.value[objectives[rng_next() % 3]] = INFINITY;
	else if (r == 2)
		d.value[objectives[rng_next() % 3]] = -0.0;
	return d;
}

/* a dominates b on objectives[0 .. m): no worse on every one, better on one. */
static int dominates(const qcar_design *a, const qcar_design *b, int m)
{
	int better = 0;
	for (int k = 0; k < m; k++) {
		const double x = a->value[objectives[k]], y = b->value[objectives[k]];
		if (x > y)
			return 0;
		better |= x < y;
	}
	return better;
}

/* The brute force: every feasible design without a NaN objective that no
 * other such design dominates, in index order (designs are made in it). */
static size_t brute_front(const qcar_design *d, size_t n, int m, uint64_t *out)
{
	size_t h = 0;
	for (size_t i = 0; i < n; i++) {
		int ok = d[i].feasible;
		for (int k = 0; k < m; k++)
			ok &= !isnan(d[i].value[objectives[k]]);
		for (size_t j = 0; ok && j < n; j++) {
			int other = d[j].feasible;
			for (int k = 0; k < m; k++)
				other &= !isnan(d[j].value[objectives[k]]);
			if (other && dominates(&d[j], &d[i], m))
				ok = 0;
		}
		if (ok)
			out[h++] = d[i].index;
	}
	return h;
}

static void check_front(int m, size_t n, int levels, int peek)
{
	qcar_design *d = malloc(n * sizeof *d);
	size_t *order = malloc(n * sizeof *order);
	uint64_t *want = malloc(n * sizeof *want);
	cr_assert(d && order && want);
	for (size_t i = 0; i < n; i++) {
		d[i] = random_design(1000 + 3 * i, levels);
		order[i] = i;
	}
	const size_t h = brute_front(d, n, m, want);
	for (int shuffle = 0; shuffle < 4; shuffle++) {
		for (size_t i = n; i > 1; i--) {   /* Fisher-Yates */
			const size_t j = (size_t)(rng_next() % i);
			const size_t t = order[i - 1];
			order[i - 1] = order[j];
			order[j] = t;
		}
		qcar_pareto *f = qcar_pareto_alloc(objectives, m);
		cr_assert_not_null(f);
		for (size_t i = 0; i < n; i++) {
			cr_assert_eq(qcar_pareto_add(f, &d[order[i]]), QCAR_OK);
			if (peek && rng_next() % 16 == 0) {
				size_t got;
				qcar_pareto_designs(f, &got);   /* resorts; the next offer sorts back */
			}
		}
		size_t got = 12345;
		const qcar_design *front = qcar_pareto_designs(f, &got);
		cr_assert_eq(got, h, "m %d n %zu levels %d: front of %zu, brute force %zu", m, n, levels,
		             got, h);
		cr_assert(h == 0 ? front == NULL : front != NULL);
		for (size_t i = 0; i < h; i++) {
			cr_assert_eq(front[i].index, want[i], "m %d n %zu position %zu: %llu, not %llu", m, n, i,
			             (unsigned long long)front[i].index, (unsigned long long)want[i]);
			const qcar_design *orig = &d[(front[i].index - 1000) / 3];
			cr_assert(memcmp(front[i].value, orig->value, sizeof orig->value) == 0 &&
			          memcmp(&front[i].vehicle, &orig->vehicle, sizeof orig->vehicle) == 0 &&
			          front[i].feasible == orig->feasible, "a copy of the design");
		}
		qcar_pareto_free(f);
	}
	free(d);
	free(order);
	free(want);
}

Test(sweep_pareto, two_objectives_against_brute_force)
{
	const int levels[] = { 2, 3, 5, 20, 1000 };
	for (int l = 0; l < 5; l++)
		for (size_t n = 1; n <= 1200; n = n * 3 + 1)
			check_front(2, n, levels[l], l % 2);
}

Test(sweep_pareto, three_objectives_against_brute_force)
{
	const int levels[] = { 2, 4, 7, 50 };
	for (int l = 0; l < 4; l++)
		for (size_t n = 1; n <= 1200; n = n * 3 + 1)
			check_front(3, n, levels[l], 1);
}

Test(sweep_pareto, one_objective_keeps_every_tie_of_the_least)
{
	for (size_t n = 1; n <= 400; n = n * 2 + 1)
		check_front(1, n, 4, 1);
}

/* Large fronts: points on a few parallel lines f + g = c with ties, now
 * and then one far below that removes a long run; offered in order,
 * backwards and shuffled. */
Test(sweep_pareto, large_fronts_and_long_runs_removed)
{
	enum { N = 6000 };
	qcar_design *d = malloc(N * sizeof *d);
	uint64_t *want = malloc(N * sizeof *want);
	size_t *order = malloc(N * sizeof *order);
	cr_assert(d && want && order);
	for (int m = 2; m <= 3; m++) {
		for (size_t i = 0; i < N; i++) {
			memset(&d[i], 0, sizeof d[i]);
			d[i].index = i;
			d[i].feasible = 1;
			const double f = (double)(rng_next() % 4000) / 4000.0;
			d[i].value[objectives[0]] = f;
			d[i].value[objectives[1]] = 1.0 - f + (double)(rng_next() % 3) * 1e-4 -
			                            (i % 1500 == 1499 ? 0.02 : 0.0);
			d[i].value[objectives[2]] = (double)(rng_next() % 2);
		}
		const size_t h = brute_front(d, N, m, want);
		cr_assert(h > 300, "a large front: %zu", h);
		for (int how = 0; how < 3; how++) {
			for (size_t i = 0; i < N; i++)
				order[i] = how == 1 ? N - 1 - i : i;
			if (how == 2)
				for (size_t i = N; i > 1; i--) {
					const size_t j = (size_t)(rng_next() % i), t = order[i - 1];
					order[i - 1] = order[j];
					order[j] = t;
				}
			qcar_pareto *f = qcar_pareto_alloc(objectives, m);
			for (size_t i = 0; i < N; i++)
				cr_assert_eq(qcar_pareto_add(f, &d[order[i]]), QCAR_OK);
			size_t got;
			const qcar_design *front = qcar_pareto_designs(f, &got);
			cr_assert_eq(got, h, "m %d order %d: %zu, not %zu", m, how, got, h);
			for (size_t i = 0; i < h; i++)
				cr_assert_eq(front[i].index, want[i]);
			qcar_pareto_free(f);
		}
	}
	free(d);
	free(want);
	free(order);
}

/* A front that is all ties, and one that grows to every point offered. */
Test(sweep_pareto, all_equal_and_all_incomparable)
{
	qcar_pareto *f = qcar_pareto_alloc(objectives, 2);
	cr_assert_not_null(f);
	enum { N = 5000 };
	for (uint64_t i = 0; i < N; i++) {
		qcar_design d;
		memset(&d, 0, sizeof d);
		d.index = N - 1 - i;
		d.feasible = 1;
		d.value[objectives[0]] = 1.0;
		d.value[objectives[1]] = 2.0;
		cr_assert_eq(qcar_pareto_add(f, &d), QCAR_OK);
	}
	size_t n;
	const qcar_design *front = qcar_pareto_designs(f, &n);
	cr_assert_eq(n, N);
	for (size_t i = 0; i < n; i++)
		cr_assert_eq(front[i].index, i);
	qcar_pareto_free(f);

	f = qcar_pareto_alloc(objectives, 2);
	for (uint64_t i = 0; i < N; i++) {
		const uint64_t j = (i * 7919) % N;   /* a permutation of 0 .. N-1 */
		qcar_design d;
		memset(&d, 0, sizeof d);
		d.index = j;
		d.feasible = 1;
		d.value[objectives[0]] = (double)j;
		d.value[objectives[1]] = (double)(N - j);
		cr_assert_eq(qcar_pareto_add(f, &d), QCAR_OK);
	}
	front = qcar_pareto_designs(f, &n);
	cr_assert_eq(n, N);
	/* one design that dominates them all leaves alone */
	qcar_design best;
	memset(&best, 0, sizeof best);
	best.index = 77777;
	best.feasible = 1;
	cr_assert_eq(qcar_pareto_add(f, &best), QCAR_OK);
	front = qcar_pareto_designs(f, &n);
	cr_assert_eq(n, 1);
	cr_assert_eq(front[0].index, 77777);
	qcar_pareto_free(f);
}

Test(sweep_pareto, refusals)
{
	const qcar_sweep_value twice[2] = { QCAR_SWEEP_TRAVEL, QCAR_SWEEP_TRAVEL };
	const qcar_sweep_value beyond[1] = { QCAR_SWEEP_VALUE_COUNT };
	qcar_sweep_value all[QCAR_PARETO_MAX_OBJECTIVES + 1];
	for (int v = 0; v < QCAR_SWEEP_VALUE_COUNT; v++)
		all[v] = (qcar_sweep_value)v;
	cr_assert_null(qcar_pareto_alloc(twice, 2));
	cr_assert_null(qcar_pareto_alloc(beyond, 1));
	cr_assert_null(qcar_pareto_alloc(objectives, 0));
	cr_assert_null(qcar_pareto_alloc(NULL, 1));
	cr_assert_null(qcar_pareto_alloc(all, QCAR_PARETO_MAX_OBJECTIVES + 1));
	qcar_pareto *f = qcar_pareto_alloc(all, QCAR_PARETO_MAX_OBJECTIVES);
	cr_assert_not_null(f);
	size_t n = 9;
	cr_assert_null(qcar_pareto_designs(f, &n));
	cr_assert_eq(n, 0);
	cr_assert_eq(qcar_pareto_add(f, NULL), QCAR_EINVAL);
	qcar_design d;
	memset(&d, 0, sizeof d);
	cr_assert_eq(qcar_pareto_add(NULL, &d), QCAR_EINVAL);
	cr_assert_eq(qcar_pareto_add(f, &d), QCAR_OK);   /* infeasible: ignored */
	cr_assert_null(qcar_pareto_designs(f, &n));
	d.feasible = 1;
	cr_assert_eq(qcar_pareto_add(f, &d), QCAR_OK);
	cr_assert_not_null(qcar_pareto_designs(f, &n));
	cr_assert_eq(n, 1);
	cr_assert_null(qcar_pareto_designs(NULL, &n));
	cr_assert_eq(n, 0);
	cr_assert_null(qcar_pareto_designs(f, NULL));
	qcar_pareto_free(f);
	qcar_pareto_free(NULL);
}
