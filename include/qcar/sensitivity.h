/* qcar/sensitivity.h - how each mode's frequency and damping move with each
 * physical parameter. */
#ifndef QCAR_SENSITIVITY_H
#define QCAR_SENSITIVITY_H

#include "status.h"
#include "model.h"
#include "modes.h"

/* Parameters in the order of the qcar_vehicle fields. */
typedef enum qcar_param {
	QCAR_PARAM_M1 = 0, QCAR_PARAM_M2, QCAR_PARAM_K, QCAR_PARAM_C, QCAR_PARAM_KT,
	QCAR_PARAM_COUNT
} qcar_param;

/* "m1", "m2", "k", "c", "kt"; NULL when out of range. */
QCAR_API const char *qcar_param_name(qcar_param param);

/* Logarithmic sensitivities of one pole lambda to each parameter p:
 *   dln_fn[p]  = d ln fn / d ln p   (dimensionless)
 *   dzeta[p]   = d zeta / d ln p    (change of zeta per relative change of p)
 * For C = 0 the derivatives with respect to ln C are 0 (p d/dp at p = 0). */
typedef struct qcar_sensitivity {
	double dln_fn[QCAR_PARAM_COUNT];
	double dzeta[QCAR_PARAM_COUNT];
} qcar_sensitivity;

/* Analytic: implicit differentiation of the characteristic polynomial,
 * p(lambda; m1, m2, K, C, Kt) = 0, so dlambda/dq = -(dp/dq) / (dp/dlambda)
 * at the pole (re, im).  QCAR_EINVAL on NULL arguments or an invalid
 * vehicle; QCAR_ENONFINITE at a repeated pole (dp/dlambda = 0). */
QCAR_API qcar_status qcar_sensitivity_analytic(const qcar_vehicle *vehicle, double re,
                                               double im, qcar_sensitivity *out);

/* Numerical: central differences of the eigenvalues from dgeev, each
 * parameter scaled by (1 +- h) with h = rel_step (1e-6 is a good choice;
 * error O(h^2) + O(eps / h)).  The pole followed is the one of mode
 * number mode (1-based, as in qcar_modes) with im >= 0.  For C = 0 the C
 * column is 0 as above.  QCAR_EINVAL for bad arguments or a mode whose
 * number changes with the step, other statuses from qcar_modes_compute. */
QCAR_API qcar_status qcar_sensitivity_numeric(const qcar_vehicle *vehicle, int mode,
                                              double rel_step, qcar_modes_workspace *ws,
                                              qcar_sensitivity *out);

#endif
