/* qcar/dopri.h - adaptive Dormand-Prince 5(4) integrator for x' = f(t, x)
 * (the pair behind MATLAB's ode45 and Simulink's default solver).
 * Theory: doc/theory-time.md. */
#ifndef QCAR_DOPRI_H
#define QCAR_DOPRI_H

#include <stddef.h>

#include "status.h"

/* Right-hand side: writes f(t, x) into dx (n doubles each).  Returns
 * QCAR_OK, or any other status to stop the integration with it. */
typedef qcar_status (*qcar_ode_rhs)(void *ctx, double t, const double *x, double *dx);

/* Integrator state; fields other than the counters are private. */
typedef struct qcar_dopri {
	int n;
	qcar_ode_rhs rhs;
	void *ctx;
	double rtol, atol;   /* error per step: |err_i| <= atol + rtol max(|x_i|, |x_new_i|) */
	double h;            /* step to try next, s; 0 = choose one */
	int fsal_valid;      /* k1 holds f(t, x) of the current point */
	long steps;          /* accepted steps */
	long rejected;       /* rejected steps */
	long evaluations;    /* calls of rhs */
	double *work;        /* 9 n doubles, owned */
} qcar_dopri;

/* The largest number of steps (accepted or rejected) one qcar_dopri_advance
 * may take before giving up with QCAR_ENOCONVERGE. */
#define QCAR_DOPRI_MAX_STEPS 10000000L

/* Sets up *d for n equations (n >= 1) with tolerances rtol > 0, atol >= 0
 * (both finite, rtol >= 1e-14).  Allocates its work space: release it with
 * qcar_dopri_free.  QCAR_EINVAL for bad arguments, QCAR_ENOMEM. */
QCAR_API qcar_status qcar_dopri_init(qcar_dopri *d, int n, qcar_ode_rhs rhs, void *ctx,
                                     double rtol, double atol);
/* Frees the work space; NULL or a freed d is a no-op. */
QCAR_API void qcar_dopri_free(qcar_dopri *d);

/* Forget the stored f(t, x): call after the right-hand side changed
 * discontinuously at the current point (an input edge). */
QCAR_API void qcar_dopri_reset(qcar_dopri *d);

/* Integrates x (n doubles, updated in place) from *t to t_end (> *t, or
 * equal for a no-op), with adaptive steps whose last one ends exactly at
 * t_end; *t becomes t_end.  f is never evaluated beyond t_end, so a right-
 * hand side that jumps at t_end is integrated correctly (then call
 * qcar_dopri_reset).  Does not allocate.  Errors: QCAR_EINVAL (t_end < *t,
 * non-finite times), QCAR_ENONFINITE (the solution or its derivative is
 * not finite), QCAR_ENOCONVERGE (step size underflow or more than
 * QCAR_DOPRI_MAX_STEPS steps), or the status of rhs. */
QCAR_API qcar_status qcar_dopri_advance(qcar_dopri *d, double *t, double t_end, double *x);

#endif
