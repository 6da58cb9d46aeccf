/* sweep_private.h - what the files of src/sweep/ share, never installed. */
#ifndef SWEEP_PRIVATE_H
#define SWEEP_PRIVATE_H

#include "core/core_private.h"

/* The value of LINEAR or LOG range r at the fraction t in [0, 1] of the
 * way from lo to hi: lo + (hi - lo) t, or lo (hi / lo)^t, kept within
 * [lo, hi]; t = 0 gives lo and t = 1 hi exactly.  range.c. */
double sweep_range_at(const qcar_range *r, double t);

/* QCAR_OK when r is a range qcar_range_value can read: a known kind,
 * n >= 1 (1 for FIXED, at most QCAR_RANGE_LIST_MAX for LIST), lo <= hi,
 * neither NaN.  QCAR_EINVAL otherwise.  range.c. */
qcar_status sweep_range_valid(const qcar_range *r);

/* Value of random range r for design i, stream the parameter's
 * (core_splitmix_output(seed, p + 1)): what qcar_space_design draws, for
 * the quarter car's parameters and a ride model's alike.  space.c. */
double sweep_random_value(const qcar_range *r, uint64_t stream, uint64_t i);

/* ---- a sweep of a ride model (ride_space.c, ride_eval.c, ride_road.c) ---- */

/* The partial fractions of one weighting, W(s) = sum_m residue[m] / (s -
 * pole[m]), n = its states (0: not used by the model). */
typedef struct sweep_weight_pf {
	int n;
	double complex pole[QCAR_WEIGHT_MAX_NSTATE], residue[QCAR_WEIGHT_MAX_NSTATE];
	double half[QCAR_WEIGHT_MAX_NSTATE];   /* 2 for im > 0, 1 real, 0 im < 0 */
	int partner[QCAR_WEIGHT_MAX_NSTATE];   /* the conjugate pole (dgeev's order) */
	double complex inv_pole[QCAR_WEIGHT_MAX_NSTATE];   /* 1 / pole[m] */
	/* 1 / (pole[m] + pole[l]), g[m + l QCAR_WEIGHT_MAX_NSTATE] */
	double complex g[QCAR_WEIGHT_MAX_NSTATE * QCAR_WEIGHT_MAX_NSTATE];
} sweep_weight_pf;

struct qcar_ride_sweep {
	qcar_ride *base;                      /* assembled: the base design */
	qcar_ride_sweep_columns cols;
	int ranged[QCAR_RIDE_MAX_PARAM];      /* 1: range[p] applies */
	int derived[QCAR_RIDE_MAX_PARAM];     /* 1: its base expression uses a ranged one */
	qcar_range range[QCAR_RIDE_MAX_PARAM];
	uint64_t random_n, seed;
	qcar_road road;
	qcar_coherence coherence;             /* as asked */
	/* What the exact route is given: identical when every contact is on
	 * one track (the coherence across tracks then plays no part). */
	qcar_coherence coherence_exact;
	double max[QCAR_RIDE_SWEEP_MAX_VALUES];
	int check_all;
	sweep_weight_pf weight[QCAR_WEIGHT_WF + 1];   /* indexed by qcar_weighting */
};

/* A design's parameters, set on model (a worker's copy of the base):
 * every ranged parameter by value.  ride_space.c. */
void sweep_ride_set_design(const qcar_ride_sweep *s, uint64_t index, qcar_ride *model);

/* The exact road rows of an assembled design from its modal form: rms[r]
 * for each row of s->cols (NaN where the route is not exact: then the
 * design goes to the quadrature), and its modes into the mode columns of
 * value[] (NaN where it has none).  ride_road.c. */
typedef struct sweep_ride_kernel sweep_ride_kernel;
sweep_ride_kernel *sweep_ride_kernel_alloc(const qcar_ride_sweep *s);
void sweep_ride_kernel_free(sweep_ride_kernel *k);
qcar_status sweep_ride_kernel_eval(sweep_ride_kernel *k, const qcar_ride_sweep *s,
                                   const qcar_ride *model, double *value, double *rms);

/* Folds one difference rel of design index into a maximum and its design:
 * the larger difference, the lower index on a tie.  sweep.c. */
void sweep_check_worst(double *max, uint64_t *worst, double rel, uint64_t index);

#endif
