/* qcar/sweep.h - many designs: design spaces, their evaluation in blocks,
 * constraints and Pareto fronts.  Folder src/sweep/.  Theory and the
 * decisions (value spacing, the random generator, ties on the front):
 * doc/theory-sweep.md.
 *
 * A design is a vehicle; a design space gives each parameter a range, and
 * numbers its designs from 0.  qcar_sweep_eval fills a block [i0, i1) of
 * designs into caller-owned rows, reentrantly, so that callers may
 * evaluate disjoint blocks in several threads at once (one workspace and
 * one check record per thread).  Nothing here prints or starts threads. */
#ifndef QCAR_SWEEP_H
#define QCAR_SWEEP_H

#include <stddef.h>
#include <stdint.h>

#include "core.h"
#include "model.h"
#include "modes.h"
#include "road.h"

/* ---- one parameter's values ---- */

typedef enum qcar_range_kind {
	QCAR_RANGE_FIXED = 0,   /* "X": one value */
	QCAR_RANGE_LINEAR,      /* "LO:HI:N": N values, evenly spaced, both ends */
	QCAR_RANGE_LOG,         /* "LO:HI:N:log": N values, evenly spaced in log */
	QCAR_RANGE_LIST         /* "A,B,C": the values as written */
} qcar_range_kind;

/* The most values a list may hold. */
#define QCAR_RANGE_LIST_MAX 256

typedef struct qcar_range {
	qcar_range_kind kind;
	double lo, hi;          /* the ends; for a list its least and greatest value */
	uint64_t n;             /* values in the product: 1, N, N, the list's length */
	double list[QCAR_RANGE_LIST_MAX];   /* QCAR_RANGE_LIST: the n values */
} qcar_range;

/* Parses text as the range of param.  With random nonzero the forms of
 * --random are read: "LO:HI" and "LO:HI:log" as well (N, if given, is
 * ignored).  Every value and both ends must pass qcar_param_check; LO <=
 * HI; N >= 1; log bounds > 0.  On failure returns QCAR_ESYNTAX (not a
 * range), QCAR_ERANGE (LO > HI, N < 1, N too large, log bound <= 0, a list
 * too long) or param's invalid status, with err->message one line naming
 * the offending value (the caller names the option); *out is then
 * untouched.  err may be NULL. */
QCAR_API qcar_status qcar_range_parse(const char *text, qcar_param param, int random,
                                      qcar_range *out, qcar_error *err);

/* Value j (0 <= j < r->n) of the Cartesian form: FIXED lo; LINEAR
 * lo + (hi - lo) j / (n - 1); LOG lo (hi / lo)^(j / (n - 1)); both ends
 * exact (n = 1 gives lo); LIST list[j].  NaN for NULL r or j out of range. */
QCAR_API double qcar_range_value(const qcar_range *r, uint64_t j);

/* ---- the design space ---- */

/* The most designs a space may hold: 2^63. */
#define QCAR_SPACE_MAX_DESIGNS (UINT64_C(1) << 63)

typedef struct qcar_space {
	qcar_range range[QCAR_PARAM_COUNT];   /* indexed by qcar_param */
	uint64_t random_n;      /* 0: the Cartesian product; else this many random designs */
	uint64_t seed;          /* of the random designs */
} qcar_space;

/* The number of designs: the product of the ranges' n (Cartesian) or
 * random_n.  QCAR_ERANGE when it exceeds QCAR_SPACE_MAX_DESIGNS,
 * QCAR_EINVAL on NULL arguments. */
QCAR_API qcar_status qcar_space_count(const qcar_space *space, uint64_t *count);

/* The vehicle of design index (index < count) into *out.  Cartesian: the
 * index read as a mixed-radix number, kt varying fastest, then c, k, m2,
 * m1.  Random: parameter p of design i is a function of (seed, i, p) alone
 * (a counter-based generator, doc/theory-sweep.md), uniform in [lo, hi],
 * log-uniform for a LOG range, uniform over the values of a LIST, the
 * value itself for FIXED.  QCAR_EINVAL on NULL arguments or index out of
 * range. */
QCAR_API qcar_status qcar_space_design(const qcar_space *space, uint64_t index,
                                       qcar_vehicle *out);

/* Shard i of n (0 <= i < n) of total designs: the indices
 * floor(i total / n) <= index < floor((i + 1) total / n), exact for every
 * total <= QCAR_SPACE_MAX_DESIGNS.  QCAR_EINVAL for NULL outputs, n = 0 or
 * i >= n. */
QCAR_API qcar_status qcar_shard_bounds(uint64_t total, uint64_t i, uint64_t n, uint64_t *i0,
                                       uint64_t *i1);

/* ---- what is computed for each design ---- */

/* The computed columns of a design row, in the contract's column order. */
typedef enum qcar_sweep_value {
	QCAR_SWEEP_BODY_FN = 0,         /* body_fn_hz */
	QCAR_SWEEP_BODY_ZETA,           /* body_zeta */
	QCAR_SWEEP_WHEEL_FN,            /* wheel_fn_hz */
	QCAR_SWEEP_WHEEL_ZETA,          /* wheel_zeta */
	QCAR_SWEEP_BODY_ACC,            /* body_acc, m/s^2 */
	QCAR_SWEEP_BODY_ACC_WK,         /* body_acc_wk, m/s^2 */
	QCAR_SWEEP_TRAVEL,              /* travel, m */
	QCAR_SWEEP_TIRE_LOAD,           /* tire_load, N */
	QCAR_SWEEP_TIRE_LOAD_RATIO,     /* tire_load_ratio, 1 */
	QCAR_SWEEP_VALUE_COUNT
} qcar_sweep_value;

/* The column name above; NULL when out of range. */
QCAR_API const char *qcar_sweep_value_name(qcar_sweep_value value);
/* Looks a column name up.  QCAR_EINVAL if unknown or NULL. */
QCAR_API qcar_status qcar_sweep_value_from_name(const char *name, qcar_sweep_value *value);

/* One evaluated design. */
typedef struct qcar_design {
	uint64_t index;
	qcar_vehicle vehicle;
	/* NaN where a mode column has no oscillatory mode of that label (the
	 * CSV's empty field); the RMS values are those of qcar_road_lyapunov,
	 * +INFINITY when C = 0 (no finite stationary response). */
	double value[QCAR_SWEEP_VALUE_COUNT];
	int feasible;           /* every constraint met */
} qcar_design;

/* ---- the sweep ---- */

typedef struct qcar_sweep {
	qcar_space space;
	qcar_road road;         /* qcar_road_velocity_is_white */
	/* Constraint value <= max[v]; +INFINITY where there is none.  A NaN
	 * value (no such mode) fails a constraint on it. */
	double max[QCAR_SWEEP_VALUE_COUNT];
	int check_all;          /* nonzero: compare every design with qcar_modes_compute */
} qcar_sweep;

/* The sweep of the given space with no constraints and Table 1's road
 * (class C at 20 m/s, w = 2, no band). */
QCAR_API qcar_sweep qcar_sweep_default(const qcar_space *space);

/* What the comparison of the quartic path with qcar_modes_compute found.
 * Without check_all, the designs whose index is a multiple of
 * QCAR_SWEEP_CHECK_STRIDE are compared (the same ones whatever the
 * partition into blocks). */
#define QCAR_SWEEP_CHECK_STRIDE 1024
typedef struct qcar_sweep_check {
	uint64_t checked;           /* designs compared */
	uint64_t fallbacks;         /* designs whose poles came from the fallback */
	uint64_t label_mismatches;  /* designs whose mode labels differ */
	double max_fn_rel;          /* largest |dfn| / fn over compared modes */
	double max_zeta_rel;        /* largest |dzeta| / zeta (|dzeta| where zeta = 0) */
	uint64_t worst_fn_index, worst_zeta_index;   /* the designs of those */
} qcar_sweep_check;

/* An empty record (zero counts, maxima 0). */
QCAR_API qcar_sweep_check qcar_sweep_check_init(void);
/* Folds from into into: sums and maxima, a tie going to the lower index,
 * so that the result does not depend on how blocks were merged. */
QCAR_API void qcar_sweep_check_merge(qcar_sweep_check *into, const qcar_sweep_check *from);

/* Per-thread scratch space of qcar_sweep_eval. */
typedef struct qcar_sweep_workspace qcar_sweep_workspace;
/* NULL when out of memory. */
QCAR_API qcar_sweep_workspace *qcar_sweep_workspace_alloc(void);
/* NULL is a no-op. */
QCAR_API void qcar_sweep_workspace_free(qcar_sweep_workspace *ws);

/* Evaluates designs i0 <= index < i1 of sweep into rows[0 .. i1 - i0)
 * (modes by qcar_modes_quartic, RMS values by qcar_road_lyapunov,
 * feasibility by sweep->max) and adds the comparisons made to *check (may
 * be NULL: nothing compared).  Reentrant: disjoint or not, blocks may be
 * evaluated at once in several threads, each with its own ws and check.
 * QCAR_EINVAL for bad arguments or i1 beyond the space; a numerical
 * failure of one design returns its status with err (may be NULL) naming
 * the design (err->line unused, field "design", the message giving its
 * index and parameters); rows are then partly written. */
QCAR_API qcar_status qcar_sweep_eval(const qcar_sweep *sweep, uint64_t i0, uint64_t i1,
                                     qcar_design *rows, qcar_sweep_workspace *ws,
                                     qcar_sweep_check *check, qcar_error *err);

/* ---- the Pareto front ----
 *
 * Design a dominates b when a is no worse on every objective and better
 * on one (all minimised).  The front holds every feasible design that no
 * other feasible design offered dominates; designs with equal objective
 * vectors do not dominate each other, so all of them stay.  A design with
 * a NaN objective is never on the front.  Designs may be offered in any
 * order; the front is the same.  Two objectives: O(log h) per design
 * offered (h the front's size) plus the moves of the sorted front; more:
 * O(h) per design. */
typedef struct qcar_pareto qcar_pareto;

/* The most objectives of a front. */
#define QCAR_PARETO_MAX_OBJECTIVES QCAR_SWEEP_VALUE_COUNT

/* A front over objectives[0 .. n) (distinct, 1 <= n <=
 * QCAR_PARETO_MAX_OBJECTIVES); NULL when out of memory or the objectives
 * are invalid. */
QCAR_API qcar_pareto *qcar_pareto_alloc(const qcar_sweep_value *objectives, int n);
/* NULL is a no-op. */
QCAR_API void qcar_pareto_free(qcar_pareto *front);
/* Offers design d (copied when it enters the front; an infeasible design
 * is ignored).  QCAR_EINVAL for NULL arguments, QCAR_ENOMEM. */
QCAR_API qcar_status qcar_pareto_add(qcar_pareto *front, const qcar_design *d);
/* The designs on the front now, in index order: *n of them at the
 * returned pointer, valid until the next add or free.  NULL with *n = 0
 * when the front is empty; NULL with *n = 0 and QCAR_ENOMEM are not
 * distinguished (sorting happens in place). */
QCAR_API const qcar_design *qcar_pareto_designs(qcar_pareto *front, size_t *n);

#endif
