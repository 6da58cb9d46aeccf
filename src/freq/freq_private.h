/* freq_private.h - pieces shared by the frequency-response files, never
 * installed: the rational transfer functions (tf.c), the phase trend
 * (phase.c) and the layout of the state-space plan (ss.c).
 * Files: tf.c <- closed.c, phase.c, peaks.c; closed.c, phase.c <- bode.c;
 * ss.c stands alone. */
#ifndef FREQ_PRIVATE_H
#define FREQ_PRIVATE_H

#include "core/core_private.h"

/* ---- tf.c ---- */

/* The argument checks every frequency-response entry point shares:
 * QCAR_EINVAL for NULL pointers (out may be NULL only when n = 0) or sig
 * out of range, the status of qcar_vehicle_validate(&model->vehicle),
 * QCAR_ERANGE for a non-finite frequency. */
qcar_status freq_check_args(const qcar_model *model, qcar_signal sig, const double *f_hz,
                            size_t n, const void *out);

/* H_sig(s) = num(s) / den(s), coefficients in ASCENDING powers of s
 * (num[k] multiplies s^k), den the characteristic polynomial, both of the
 * vehicle with every parameter times the power of two that centres their
 * exponents on 1 (H is unchanged, exactly).  vehicle must be valid and sig
 * in range. */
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

/* ---- phase.c ---- */

/* The analytic phase trend of one transfer function: its value at w -> 0+
 * and the roots whose arguments it sums (doc/theory-freq.md). */
typedef struct freq_trend {
	double phi0_deg;
	int n_zero, n_pole;
	double zero_re[2], zero_im[2];     /* zeros other than s = 0 */
	double pole_re[QCAR_NSTATE], pole_im[QCAR_NSTATE];
	/* freq_atan2_rough(-im, x) of each root: its turn at w = 0 */
	double zero_base[2], pole_base[QCAR_NSTATE];
} freq_trend;

/* The trend of signal sig: zeros by formula from the vehicle, poles copied
 * from modes (qcar_modes_compute of the same vehicle's model).  vehicle
 * must be valid and sig in range; no failure, no LAPACK call. */
void freq_trend_init(freq_trend *t, const qcar_vehicle *vehicle, const qcar_modes *modes,
                     qcar_signal sig);
/* The trend in degrees at angular frequency w (rad/s), odd in w. */
double freq_trend_deg(const freq_trend *t, double w);
/* carg(h) in degrees plus the multiple of 360 nearest to trend_deg. */
double freq_snap_deg(double complex h, double trend_deg);
/* The unwrapped phase of h = H(jw) in degrees: freq_snap_deg with the
 * trend summed from freq_atan2_rough, which only chooses the turn, or the
 * trend itself where h is 0.  The same value as freq_snap_deg(h,
 * freq_trend_deg(t, w)) unless the two trends fall on either side of a
 * half turn from carg(h) (doc/theory-freq.md, "Unwrapping"). */
double freq_phase_deg(const freq_trend *t, double complex h, double w);
/* atan2(y, x) for x >= 0 (or y and x 0, giving 0) within
 * FREQ_ATAN2_ROUGH_ERR radians: a polynomial, no libm call. */
double freq_atan2_rough(double y, double x);
#define FREQ_ATAN2_ROUGH_ERR 5e-8

/* ---- ss.c ---- */

/* The plan of qcar_freq_ss_plan_alloc: x = S Q x~ with S = diag(scale)
 * from balancing and Q orthogonal from the Hessenberg reduction. */
struct qcar_freq_ss_plan {
	double hess[QCAR_NSTATE][QCAR_NSTATE];    /* H = Q^T S^-1 A S Q, zero below the subdiagonal */
	double b[QCAR_NSTATE];                    /* Q^T S^-1 B */
	double c[QCAR_SIG_COUNT][QCAR_NSTATE];    /* C S Q, one row per signal */
	double d[QCAR_SIG_COUNT];                 /* D */
	double q[QCAR_NSTATE][QCAR_NSTATE];       /* Q, row-major */
	double scale[QCAR_NSTATE];                /* diagonal of S */
};

#endif
