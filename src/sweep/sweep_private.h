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

/* Folds one difference rel of design index into a maximum and its design:
 * the larger difference, the lower index on a tie.  sweep.c. */
void sweep_check_worst(double *max, uint64_t *worst, double rel, uint64_t index);

#endif
