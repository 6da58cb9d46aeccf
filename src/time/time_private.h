/* time_private.h - pieces shared by the files of src/time/, never installed. */
#ifndef TIME_PRIVATE_H
#define TIME_PRIVATE_H

#include "core/core_private.h"

/* expm.c: qcar_expm_compute on caller scratch of TIME_EXPM_SCRATCH(n)
 * doubles and n pivots, for callers with a small fixed n (no allocation). */
#define TIME_EXPM_SCRATCH(n) (8 * (n) * (n))
qcar_status time_expm_core(int n, const double *a, double *out, qcar_expm_info *info,
                           double *scratch, int *ipiv);

/* discretize.c: Ps(tau), the state after tau from rest under q = sin(w s)
 * (the exact part-step of a sinusoid that starts inside a step). */
qcar_status time_discrete_sine_part(const qcar_model *model, double tau_s, double omega_rad_s,
                                    double psin[QCAR_NSTATE]);

/* input.c: how close to a grid point an edge must be to count as on it,
 * in steps; the steps of a run, floor(duration / dt + TIME_GRID_SNAP);
 * a failure with err (may be NULL) naming field and saying why. */
#define TIME_GRID_SNAP 1e-9
size_t time_sim_steps(double dt, double duration);

/* sim_check.c: accumulating a qcar_sim_check over samples (begin, add per
 * sample k with the exact and the other QCAR_SIG_COUNT outputs, end). */
void time_sim_check_begin(qcar_sim_check *c);
void time_sim_check_add(qcar_sim_check *c, size_t k, const double *exact, const double *other);
void time_sim_check_end(qcar_sim_check *c);

#endif
