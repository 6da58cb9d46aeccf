/* qcar/sweep.h - many designs: design spaces, their evaluation in blocks,
 * constraints and Pareto fronts.  Folder src/sweep/.  Theory and the
 * decisions (value spacing, the random generator, ties on the front):
 * doc/theory-sweep.md.
 *
 * A design is a vehicle; a design space gives each parameter a range, and
 * numbers its designs from 0.  qcar_sweep_eval fills a block [i0, i1) of
 * designs into caller-owned rows, reentrantly, so that callers may
 * evaluate disjoint blocks in several threads at once (one workspace and
 * one check record per thread).  Nothing here prints or starts threads
 * (qcar_batch_run, qcar/batch.h, runs a sweep in threads). */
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

/* Parses text as the range of param.  Numbers as qcar_number_parse reads
 * them ("-0" is 0); N a whole number (digits, optional sign: "1e3" is
 * not one), 1 <= N <= QCAR_SPACE_MAX_DESIGNS.  N = 1 gives LO alone (as
 * linspace does), LO = HI gives N equal values; a list keeps its values
 * as written, duplicates and order included.  With random nonzero the
 * forms of --random are read: "LO:HI" and "LO:HI:log" as well, with n = 2
 * (the ends); an N given is checked and kept but the draw ignores it.
 * Every value and both ends must pass qcar_param_check; LO <= HI; log
 * bounds > 0.  On failure returns QCAR_ESYNTAX (not a range),
 * QCAR_ERANGE (LO > HI, N < 1, N too large, log bound <= 0, a list too
 * long, a number overflowing a double), param's invalid status
 * (qcar_param_info.invalid) or QCAR_ENOMEM, with err->message one line
 * naming the offending value ("must be > 0, got '0' in '0:10:3'"; the
 * caller names the option) and err->field the parameter's name; *out is
 * then untouched.  QCAR_EINVAL for NULL text or out, or param out of
 * range.  err may be NULL. */
QCAR_API qcar_status qcar_range_parse(const char *text, qcar_param param, int random,
                                      qcar_range *out, qcar_error *err);

/* qcar_range_parse for a parameter of a ride model (qcar/ride.h), whose
 * bounds only its assembly knows: every value a finite number (log bounds
 * still > 0), err->field name (the caller's string).  QCAR_EINVAL for
 * NULL text, name or out. */
QCAR_API qcar_status qcar_range_parse_any(const char *text, const char *name, int random,
                                          qcar_range *out, qcar_error *err);

/* Value j (0 <= j < r->n) of the Cartesian form: FIXED lo; LINEAR
 * lo + (hi - lo) j / (n - 1); LOG lo (hi / lo)^(j / (n - 1)) (by exp and
 * log where hi / lo overflows); both ends exact (n = 1 gives lo), every
 * value within [lo, hi] and non-decreasing in j; LIST list[j].  NaN for
 * NULL r, an invalid range (a kind out of range, n = 0, lo > hi, a list
 * beyond QCAR_RANGE_LIST_MAX, a log range with lo <= 0) or j out of range. */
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
 * random_n.  QCAR_ERANGE when it exceeds QCAR_SPACE_MAX_DESIGNS (products
 * that wrap round 2^64 included), QCAR_EINVAL on NULL arguments or an
 * invalid range (as qcar_range_value). */
QCAR_API qcar_status qcar_space_count(const qcar_space *space, uint64_t *count);

/* The vehicle of design index (index < count) into *out.  Cartesian: the
 * index read as a mixed-radix number, kt varying fastest, then c, k, m2,
 * m1.  Random: parameter p of design i is a function of (seed, i, p) alone
 * (a counter-based generator, doc/theory-sweep.md): with h the (i + 1)-th
 * output of SplitMix64 seeded with the (p + 1)-th output of SplitMix64
 * seeded with seed, and u = (h >> 11) 2^-53 in [0, 1): LINEAR
 * lo + (hi - lo) u, LOG lo (hi / lo)^u (both kept <= hi), LIST
 * list[floor(h n / 2^64)], FIXED its value; the range's n plays no part
 * otherwise.  QCAR_EINVAL on NULL arguments, an invalid range or index out
 * of range.  The vehicle is not validated (qcar_range_parse checked the
 * values). */
QCAR_API qcar_status qcar_space_design(const qcar_space *space, uint64_t index,
                                       qcar_vehicle *out);

/* Shard i of n (0 <= i < n) of total designs: the indices
 * floor(i total / n) <= index < floor((i + 1) total / n), exact (128-bit
 * products) for every total and n; the shards tile [0, total) in order,
 * each floor(total / n) or one more long.  QCAR_EINVAL for NULL outputs,
 * n = 0 or i >= n. */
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
	/* The body columns are those of the oscillatory mode labelled body,
	 * the wheel columns of the one labelled wheel-hop (the labels of
	 * qcar_modes_compute).  Where both oscillatory modes carry one label,
	 * its columns take the mode with the greater share of that member's
	 * kinetic energy (body_energy greatest for body, least for wheel-hop),
	 * and the other label's columns are NaN.  NaN where no oscillatory
	 * mode has the label (the CSV's empty field).  The RMS values are
	 * those of qcar_road_lyapunov, +INFINITY when C = 0 (no finite
	 * stationary response: not an error).  A design that a stage failed
	 * on numerically (its figures beyond double precision, a C below the
	 * normal range) is flagged, not fatal: status holds that stage's
	 * status, the stage's columns are NaN (the four mode columns, or the
	 * RMS values), and feasible is 0 (qcar_sweep_eval). */
	double value[QCAR_SWEEP_VALUE_COUNT];
	int feasible;           /* every constraint met, and status QCAR_OK */
	qcar_status status;     /* QCAR_OK, or the status of the stage that failed */
} qcar_design;

/* ---- the sweep ---- */

typedef struct qcar_sweep {
	qcar_space space;
	qcar_road road;         /* qcar_road_velocity_is_white */
	/* Constraint value <= max[v]; +INFINITY where there is none (NaN is
	 * refused).  A NaN value (no such mode) fails a constraint on it, an
	 * infinite one (C = 0) every finite constraint on it. */
	double max[QCAR_SWEEP_VALUE_COUNT];
	int check_all;          /* nonzero: compare every design with qcar_modes_compute */
} qcar_sweep;

/* The sweep of the given space with no constraints and Table 1's road
 * (class C at 20 m/s, w = 2, no band). */
QCAR_API qcar_sweep qcar_sweep_default(const qcar_space *space);

/* What the comparison of the quartic path with qcar_modes_compute found.
 * Without check_all, the designs whose index is a multiple of
 * QCAR_SWEEP_CHECK_STRIDE are compared (the same ones whatever the
 * partition into blocks).  Compared: the oscillatory pairs in order of
 * frequency (fn, zeta, label), the real poles in order of modulus (fn =
 * |lambda| / 2 pi, into max_fn_rel); a different number of oscillatory
 * pairs or real poles counts as a label mismatch and nothing else of that
 * design is compared. */
#define QCAR_SWEEP_CHECK_STRIDE 1024
/* The differences beyond which the check has failed: a label mismatch, or
 * max_fn_rel > QCAR_SWEEP_CHECK_FN_RTOL, or max_zeta_rel >
 * QCAR_SWEEP_CHECK_ZETA_RTOL.  Over 10^6 random designs in the ranges of
 * issue 14 the two routes agree to 7e-13 (fn) and 1e-14 (zeta); over
 * ranges ten times wider each way to 2e-10 and 1e-9, where dgeev's own
 * error, about eps ||A|| / |lambda| for a pole far smaller than the
 * largest, sets the figure (doc/theory-sweep.md).  A wrong root, pairing
 * or factor differs by far more. */
#define QCAR_SWEEP_CHECK_FN_RTOL 1e-8
#define QCAR_SWEEP_CHECK_ZETA_RTOL 1e-6
typedef struct qcar_sweep_check {
	uint64_t checked;           /* designs compared */
	uint64_t fallbacks;         /* designs evaluated (compared or not) whose poles
	                             * came from the fallback */
	uint64_t label_mismatches;  /* designs whose mode labels differ */
	double max_fn_rel;          /* largest |dfn| / fn over compared modes */
	double max_zeta_rel;        /* largest |dzeta| / zeta (|dzeta| where zeta = 0) */
	/* The designs of those (the lowest index of a tie); UINT64_MAX while
	 * nothing was compared.  A comparison giving NaN counts as +INFINITY. */
	uint64_t worst_fn_index, worst_zeta_index;
	/* Designs flagged unsolved (qcar_design.status not QCAR_OK) and the
	 * lowest index among them (UINT64_MAX while none). */
	uint64_t unsolved, first_unsolved_index;
	/* A ride model's sweep (qcar_ride_sweep_eval): the largest relative
	 * difference of a road row from qcar_ride_road_lyapunov_rows', and its
	 * design (UINT64_MAX while none); 0 for the quarter car. */
	double max_rms_rel;
	uint64_t worst_rms_index;
	/* Designs where one route finds a row's variance infinite and the
	 * other finite: the sweep judges a static gain by K's statics, the
	 * reference by its modal sums, which designs with modes decades apart
	 * leave short of cancelling (doc/theory-sweep.md); not a failure. */
	uint64_t infinite_disagreements;
} qcar_sweep_check;

/* An empty record (zero counts, maxima 0, worst and first indices
 * UINT64_MAX). */
QCAR_API qcar_sweep_check qcar_sweep_check_init(void);
/* Folds from into into: sums and maxima, a tie going to the lower index,
 * so that the result does not depend on how blocks were merged. */
QCAR_API void qcar_sweep_check_merge(qcar_sweep_check *into, const qcar_sweep_check *from);

/* Per-thread scratch space of qcar_sweep_eval. */
typedef struct qcar_sweep_workspace qcar_sweep_workspace;
/* NULL when out of memory (it holds a qcar_modes_workspace). */
QCAR_API qcar_sweep_workspace *qcar_sweep_workspace_alloc(void);
/* NULL is a no-op. */
QCAR_API void qcar_sweep_workspace_free(qcar_sweep_workspace *ws);

/* Evaluates designs i0 <= index < i1 of sweep into rows[0 .. i1 - i0)
 * (modes by qcar_modes_quartic, RMS values by qcar_road_lyapunov,
 * feasibility by sweep->max) and adds the comparisons made to *check (may
 * be NULL: nothing compared).  Reentrant: disjoint or not, blocks may be
 * evaluated at once in several threads, each with its own ws and check.
 * i0 = i1 evaluates nothing.  QCAR_EINVAL for NULL sweep or ws, NULL
 * rows with i1 > i0, i0 > i1, an invalid space, i1 beyond it, a road that
 * is not qcar_road_velocity_is_white or a NaN in max; the status of
 * qcar_road_check (err filled by it) for a road it refuses.  A design
 * whose modes or ride metrics fail numerically (QCAR_ENONFINITE,
 * QCAR_ENOCONVERGE, QCAR_ELAPACK) is flagged in its row
 * (qcar_design.status) and counted in *check, and the block goes on.  Any
 * other failure of a design (an invalid vehicle, no memory, the modal
 * cross-check) returns its status with err (may be NULL) naming the
 * design (err->line unused, field "design", the message "design I (m1 X,
 * m2 X, k X, c X, kt X): STAGE: WHAT", STAGE "modes", "model", "ride
 * metrics" or "modal cross-check"); the rows before it are written, the
 * rest undefined. */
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
 * order; the front is the same.  Each design is to be offered once (a
 * second offer of an index on the front is a second member).  Two
 * objectives: O(log h) expected per design offered (h the front's size; a
 * treap in the order of the first objective, doc/theory-sweep.md); more:
 * O(h) per design.  Memory: the front alone (a qcar_design and a few
 * words per member, and the sorted copy qcar_pareto_designs hands out). */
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
 * when the front is empty, front or n is NULL, or out of memory for the
 * copy (two objectives: the front is copied out of its tree; O(h log h)
 * when it changed since the last call, else O(1)). */
QCAR_API const qcar_design *qcar_pareto_designs(qcar_pareto *front, size_t *n);

/* ---- a sweep of any ride model (qcar/ride.h) ----
 *
 * The plan of a sweep holds a copy of the model, assembled: the base
 * design.  Some of its parameters are given ranges (the others keep the
 * base design's values); design i is the Cartesian product numbered as
 * the quarter car's, the last parameter of the model varying fastest (the
 * quarter car's kt is its last), or with random_n the draw of
 * qcar_space_design, p the parameter's index in the model.  Every design
 * is evaluated on a worker's own copy of the model, set by value and
 * assembled (no copy of the 1.7 MB model per design).
 *
 * A design's columns (qcar_ride_sweep_columns): its parameters in model
 * order, the values in force; for each oscillatory mode of the base
 * design in order of frequency LABEL_fn_hz and LABEL_zeta (a label met a
 * second time is LABEL.2, then LABEL.3, ...); one column per road row of
 * qcar_ride_road_rows.  In a design, column (LABEL, k) holds its k-th
 * oscillatory mode of that label in order of frequency, NaN when it has
 * fewer (a mode no longer oscillatory); a label the base design lacks has
 * no column.  The road rows are exact where the Lyapunov route is
 * (route QCAR_RIDE_ROUTE_LYAPUNOV: modal sums, the weightings' poles
 * appended), else every row of the design comes from
 * qcar_ride_road_quadrature (QCAR_RIDE_ROUTE_QUADRATURE); +INFINITY for
 * an infinite variance.  Theory and decisions: doc/theory-sweep.md,
 * "Sweeps of any model".  Nothing here prints or starts threads
 * (qcar_batch_ride_run runs a sweep in threads). */

/* Mode labels and value columns a design can have. */
#define QCAR_RIDE_SWEEP_MAX_MODES QCAR_RIDE_MAX_DOF
#define QCAR_RIDE_SWEEP_MAX_VALUES (2 * QCAR_RIDE_SWEEP_MAX_MODES + QCAR_RIDE_ROAD_MAX_ROWS)
/* A column's name with its NUL: a label, ".K", "_fn_hz". */
#define QCAR_RIDE_SWEEP_NAME_MAX (QCAR_RIDE_NAME_MAX + 24)

/* Which route gave a design's road rows. */
typedef enum qcar_ride_route {
	QCAR_RIDE_ROUTE_NONE = 0,       /* not evaluated (the design is flagged) */
	QCAR_RIDE_ROUTE_LYAPUNOV,       /* every row exact */
	QCAR_RIDE_ROUTE_QUADRATURE      /* every row by qcar_ride_road_quadrature */
} qcar_ride_route;
/* "", "lyapunov", "quadrature"; NULL out of range. */
QCAR_API const char *qcar_ride_route_name(qcar_ride_route route);

/* A mode whose poles lie nearer than this, relative to their modulus, to
 * a pole of a weighting (or to minus another pole) is not summed in
 * partial fractions: the design's rows then come from the quadrature. */
#define QCAR_RIDE_SWEEP_POLE_SEPARATION 1e-6

typedef struct qcar_ride_sweep_columns {
	int nparam;             /* the model's parameters, in model order */
	int nmode;              /* value[2 m], value[2 m + 1]: mode m's fn (Hz) and zeta */
	int nrow;               /* value[2 nmode + r]: road row r */
	int nvalue;             /* 2 nmode + nrow */
	char name[QCAR_RIDE_SWEEP_MAX_VALUES][QCAR_RIDE_SWEEP_NAME_MAX];   /* per value */
	char mode_label[QCAR_RIDE_SWEEP_MAX_MODES][QCAR_RIDE_NAME_MAX];
	int mode_rank[QCAR_RIDE_SWEEP_MAX_MODES];   /* k of (LABEL, k): 1, 2, ... */
	qcar_ride_row row[QCAR_RIDE_ROAD_MAX_ROWS];
} qcar_ride_sweep_columns;

typedef struct qcar_ride_sweep qcar_ride_sweep;

/* The plan of a sweep of model (assembled; copied, so it may change or go
 * after): the base design and its columns (its modes by
 * qcar_ride_modes_compute), no ranges, Table 1's road (class C at 20 m/s,
 * w = 2, no band), isotropic coherence, no constraints.  QCAR_EINVAL
 * (NULL arguments, an unassembled model, no contact), QCAR_ENOMEM, the
 * status of the modes.  err may be NULL. */
QCAR_API qcar_status qcar_ride_sweep_alloc(const qcar_ride *model, qcar_ride_sweep **out,
                                           qcar_error *err);
/* NULL is a no-op. */
QCAR_API void qcar_ride_sweep_free(qcar_ride_sweep *sweep);

/* The base design (assembled) and the columns; valid until free. */
QCAR_API const qcar_ride *qcar_ride_sweep_model(const qcar_ride_sweep *sweep);
QCAR_API const qcar_ride_sweep_columns *qcar_ride_sweep_columns_of(const qcar_ride_sweep *sweep);
/* The value column called name, -1 when none (the first of equal names). */
QCAR_API int qcar_ride_sweep_value_index(const qcar_ride_sweep *sweep, const char *name);

/* Gives parameter param (its index in the model) the range r (replacing
 * one given before; a FIXED range is a range of one value).  The model
 * is assembled at r's ends, lo and hi, every other parameter at its base
 * value: QCAR_EINVAL for a bad param or invalid r, else the assembly's
 * status with err (may be NULL) naming the parameter (field, the model's
 * string) and "cannot assemble the model at NAME = X: WHY".  Designs
 * within the ends that still fail (two ranges together) are flagged. */
QCAR_API qcar_status qcar_ride_sweep_set_range(qcar_ride_sweep *sweep, int param,
                                               const qcar_range *r, qcar_error *err);
/* n random designs (0: the Cartesian product) of the given seed. */
QCAR_API void qcar_ride_sweep_set_random(qcar_ride_sweep *sweep, uint64_t n, uint64_t seed);
/* The road (qcar_road_velocity_is_white, accepted by qcar_road_check) and
 * the coherence of the tracks.  QCAR_EINVAL otherwise. */
QCAR_API qcar_status qcar_ride_sweep_set_road(qcar_ride_sweep *sweep, const qcar_road *road,
                                              qcar_coherence coherence);
/* Constraint value[column] <= x (+INFINITY: none); the rules of
 * qcar_sweep.max.  QCAR_EINVAL for a column out of range or NaN x. */
QCAR_API qcar_status qcar_ride_sweep_set_max(qcar_ride_sweep *sweep, int column, double x);
/* The difference of a road row from qcar_ride_road_lyapunov_rows' beyond
 * which the check of a ride model's sweep has failed (its modes are held
 * to QCAR_SWEEP_CHECK_FN_RTOL and QCAR_SWEEP_CHECK_ZETA_RTOL, and no
 * label mismatch).  The two sum the same modal terms from eigenvectors
 * found two ways: over 2 x 10^4 random half cars in ranges a decade wide
 * they agree to 2e-11, over ranges of decades (a tyre of 1e8 N/m under a
 * wheel of 1 kg) to 8e-10, where either is as far from exact. */
#define QCAR_RIDE_SWEEP_CHECK_RMS_RTOL 1e-8

/* Nonzero: compare every design with qcar_ride_modes_compute and
 * qcar_ride_road_lyapunov_rows (default: the designs whose index is a
 * multiple of QCAR_SWEEP_CHECK_STRIDE). */
QCAR_API void qcar_ride_sweep_set_check_all(qcar_ride_sweep *sweep, int on);

/* What the plan was given, for the caller's summary: the range of param
 * (NULL when it has none), random_n and seed, road and coherence, the
 * constraint of a column (+INFINITY: none). */
QCAR_API const qcar_range *qcar_ride_sweep_range(const qcar_ride_sweep *sweep, int param);
QCAR_API void qcar_ride_sweep_random(const qcar_ride_sweep *sweep, uint64_t *n, uint64_t *seed);
QCAR_API void qcar_ride_sweep_road(const qcar_ride_sweep *sweep, qcar_road *road,
                                   qcar_coherence *coherence);
QCAR_API double qcar_ride_sweep_max(const qcar_ride_sweep *sweep, int column);
QCAR_API int qcar_ride_sweep_check_all(const qcar_ride_sweep *sweep);

/* The number of designs, as qcar_space_count (QCAR_ERANGE beyond
 * QCAR_SPACE_MAX_DESIGNS). */
QCAR_API qcar_status qcar_ride_sweep_count(const qcar_ride_sweep *sweep, uint64_t *count);
/* The value design index gives each ranged parameter into
 * value[0 .. nparam) (the others: their base values; a parameter whose
 * base expression uses a ranged one, as its expression gives it only
 * once assembled: NaN here).  QCAR_EINVAL for bad arguments or index out
 * of range. */
QCAR_API qcar_status qcar_ride_sweep_design(const qcar_ride_sweep *sweep, uint64_t index,
                                            double *value);

/* One evaluated design.  param and value point into the storage of
 * qcar_ride_designs_alloc. */
typedef struct qcar_ride_design {
	uint64_t index;
	double *param;          /* nparam: the values in force (NaN where unknown: a flagged
	                         * design's parameters derived from a ranged one) */
	double *value;          /* nvalue: NaN for an empty field, +INFINITY */
	int feasible;           /* every constraint met, and status QCAR_OK */
	qcar_ride_route route;
	/* QCAR_OK, or the status of the stage that failed (the model's
	 * assembly: a mass <= 0 at a corner of the ranges; the modes; the
	 * road): the design is flagged, its values NaN, feasible 0, route
	 * NONE. */
	qcar_status status;
} qcar_ride_design;

/* n designs with room for the numbers of sweep's columns (their pointers
 * set); NULL when out of memory.  NULL is a no-op for free. */
QCAR_API qcar_ride_design *qcar_ride_designs_alloc(const qcar_ride_sweep *sweep, size_t n);
QCAR_API void qcar_ride_designs_free(qcar_ride_design *rows);

/* Per-thread scratch space of qcar_ride_sweep_eval (a copy of the base
 * model among it); NULL when out of memory or for NULL sweep. */
typedef struct qcar_ride_sweep_workspace qcar_ride_sweep_workspace;
QCAR_API qcar_ride_sweep_workspace *qcar_ride_sweep_workspace_alloc(const qcar_ride_sweep *sweep);
QCAR_API void qcar_ride_sweep_workspace_free(qcar_ride_sweep_workspace *ws);

/* Evaluates designs i0 <= index < i1 into rows[0 .. i1 - i0) (of
 * qcar_ride_designs_alloc for this sweep) and adds the comparisons made
 * to *check (may be NULL): of the modes with qcar_ride_modes_compute
 * (fn, zeta and label of the mode of each mode column; a column that one
 * fills and the other leaves empty is a label mismatch), of the road rows
 * of the exact route with qcar_ride_road_lyapunov_rows (max_rms_rel;
 * rows both find zero to rounding beside the largest of their unit
 * agree).  Reentrant as qcar_sweep_eval.
 * QCAR_EINVAL for NULL sweep or ws, NULL rows with i1 > i0, i0 > i1, i1
 * beyond the sweep; QCAR_ENOMEM.  A design that fails (its assembly, its
 * modes or its road numerically) is flagged in its row and counted in
 * *check (unsolved), and the block goes on. */
QCAR_API qcar_status qcar_ride_sweep_eval(const qcar_ride_sweep *sweep, uint64_t i0,
                                          uint64_t i1, qcar_ride_design *rows,
                                          qcar_ride_sweep_workspace *ws,
                                          qcar_sweep_check *check, qcar_error *err);

/* Design d as a point of a front (qcar_pareto) over the value columns
 * columns[0 .. n) (1 <= n <= QCAR_PARETO_MAX_OBJECTIVES): out->index and
 * feasible, out->value[k] = d->value[columns[k]]; the rest of out zero.
 * A front over such points takes the objectives 0 .. n - 1. */
QCAR_API void qcar_ride_design_point(const qcar_ride_design *d, const int *columns, int n,
                                     qcar_design *out);

#endif
