/* freq_private.h - pieces shared by the frequency-response files, never
 * installed: the rational transfer functions and the phase trend. */
#ifndef FREQ_PRIVATE_H
#define FREQ_PRIVATE_H

#include "core/core_private.h"

/* H_sig(s) = num(s) / den(s), coefficients in ASCENDING powers of s
 * (num[k] multiplies s^k), den the characteristic polynomial.  vehicle
 * must be valid and sig in range. */
/* The argument checks every frequency-response entry point shares:
 * QCAR_EINVAL for NULL pointers (out may be NULL only when n = 0) or sig
 * out of range, the vehicle's status, QCAR_ERANGE for a non-finite
 * frequency. */
qcar_status freq_check_args(const qcar_vehicle *vehicle, qcar_signal sig,
                                 const double *f_hz, size_t n, const void *out);

void freq_tf(const qcar_vehicle *vehicle, qcar_signal sig, double num[5], double den[5]);

/* Real and imaginary parts of a polynomial p (ascending, 5 coefficients)
 * at s = j w, written through u = w^2: p(jw) = E(u) + j w O(u) with
 * E(u) = p0 - p2 u + p4 u^2 and O(u) = p1 - p3 u. */
static inline double freq_even(const double p[5], double u)
{
	return p[0] - p[2] * u + p[4] * u * u;
}
static inline double freq_odd(const double p[5], double u)
{
	return p[1] - p[3] * u;
}

/* The analytic phase trend of one transfer function: its value at w -> 0+
 * and the roots whose arguments it sums (doc/theory-freq.md). */
typedef struct freq_trend {
	double phi0_deg;
	int n_zero, n_pole;
	double zero_re[2], zero_im[2];     /* zeros other than s = 0 */
	double pole_re[4], pole_im[4];
} freq_trend;

/* QCAR_ELAPACK if the poles cannot be computed. */
qcar_status freq_trend_init(freq_trend *t, const qcar_vehicle *vehicle,
                                 qcar_signal sig);
/* The trend in degrees at angular frequency w (rad/s), odd in w. */
double freq_trend_deg(const freq_trend *t, double w);
/* carg(h) in degrees plus the multiple of 360 nearest to trend_deg. */
double freq_snap_deg(double complex h, double trend_deg);

#endif
