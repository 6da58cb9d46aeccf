/* qcar/road.h - the quarter car on a random road: the ISO 8608 road
 * profile, the ISO 2631-1 frequency weightings and comfort, and the RMS ride metrics
 * by two exact routes, the Lyapunov equation and quadrature of the
 * response PSD.  Folder src/road/.  Theory, derivations and the error
 * bounds: doc/theory-road.md.
 *
 * Conventions, everywhere:
 * - PSDs are one-sided: the variance of a signal is the integral of its
 *   PSD over 0 < f < infinity (or 0 < n < infinity for the spatial one).
 * - The road is a stationary random profile q(x) with the spatial PSD of
 *   ISO 8608, driven over at constant speed v.
 * - The car is equation (1) of include/qcar/model.h, written for the road
 *   with the relative states  tire deflection z1 - q, travel z2 - z1, z1',
 *   z2'  and the road velocity q' as input: a road with w = 2 has
 *   unbounded displacement but white velocity, and these states stay
 *   stationary.
 * - Every function is reentrant (no static state) and nothing allocates,
 *   except qcar_road_simulate, qcar_ride_road_simulate and
 *   qcar_road_welch: they allocate for the call and plan FFTs, and FFTW's
 *   planner is global to the process, so those three must not run in two
 *   threads at once; the other routes on a ride model say when they
 *   allocate. */
#ifndef QCAR_ROAD_H
#define QCAR_ROAD_H

#include <complex.h>
#include <stddef.h>

#include "core.h"
#include "ride.h"
#include "model.h"

/* ---- the road: ISO 8608 ---- */

/* Reference spatial frequency n0 of ISO 8608, cycles/m. */
#define QCAR_ROAD_N0_CYC_M 0.1
/* Gd(n0) of class A, m^3; each further class multiplies it by 4. */
#define QCAR_ROAD_GD0_CLASS_A_M3 16e-6
/* The waviness accepted: 0 < w < QCAR_ROAD_WAVINESS_MAX.  Every response
 * of the car falls as f^2 towards f = 0 (|H|^2 ~ f^4 from the road
 * displacement), so the variance on an unbounded road converges at low
 * frequency exactly for w < 5. */
#define QCAR_ROAD_WAVINESS_MAX 5.0
/* Standard gravity of tire_load_ratio, m/s^2. */
#define QCAR_ROAD_G_M_S2 9.80665

typedef enum qcar_road_class {
	QCAR_ROAD_CLASS_A = 0, QCAR_ROAD_CLASS_B, QCAR_ROAD_CLASS_C, QCAR_ROAD_CLASS_D,
	QCAR_ROAD_CLASS_E, QCAR_ROAD_CLASS_F, QCAR_ROAD_CLASS_G, QCAR_ROAD_CLASS_H,
	QCAR_ROAD_CLASS_COUNT
} qcar_road_class;

/* "A" ... "H"; NULL when out of range. */
QCAR_API const char *qcar_road_class_name(qcar_road_class cls);
/* Looks name ("A" ... "H", upper case) up.  QCAR_EINVAL if unknown or NULL. */
QCAR_API qcar_status qcar_road_class_from_name(const char *name, qcar_road_class *cls);
/* The geometric mean Gd(n0) of the class, 16e-6 * 4^cls m^3; NaN when out
 * of range. */
QCAR_API double qcar_road_class_gd0(qcar_road_class cls);
/* The class whose span [Gd/2, 2 Gd) (ISO 8608: the class limits are the
 * geometric means of neighbouring classes) holds gd0_m3; gd0 below class
 * A's span reads A, above H's reads H.  QCAR_EINVAL for a NULL cls or
 * gd0 not finite and > 0. */
QCAR_API qcar_status qcar_road_class_of(double gd0_m3, qcar_road_class *cls);

/* The road as the routes see it.  The spatial PSD is
 *
 *     Gd(n) = gd0 (n / n0)^-w   for band_lo <= n <= band_hi,  0 outside,
 *
 * n in cycles/m.  band_lo = 0 and band_hi = INFINITY: no band. */
typedef struct qcar_road {
	double gd0_m3;          /* Gd(n0), m^3, finite and > 0 */
	double waviness;        /* w, in (0, QCAR_ROAD_WAVINESS_MAX) */
	double speed_m_s;       /* v, finite and > 0 */
	double band_lo_cyc_m;   /* >= 0, finite */
	double band_hi_cyc_m;   /* > band_lo, may be INFINITY */
} qcar_road;

/* Class cls at speed_m_s, w = 2, no band (what the Lyapunov route takes).
 * gd0_m3 is NaN when cls is out of range (qcar_road_check refuses it). */
QCAR_API qcar_road qcar_road_iso(qcar_road_class cls, double speed_m_s);

/* QCAR_OK when road describes a road on which every metric of the car has
 * a finite variance; otherwise QCAR_ERANGE (QCAR_EINVAL for NULL road)
 * with err (may be NULL) naming the first fault: field "gd0", "speed",
 * "waviness" or "band" (static strings), and a one-line message.  The
 * variance diverges, besides w >= 5, where the band does not bound the
 * spatial frequency above and w <= 1: the tire deflection tends to the
 * road itself at high frequency.  field is then "waviness" when the road
 * has no band at all, "band" when it has one open above. */
QCAR_API qcar_status qcar_road_check(const qcar_road *road, qcar_error *err);

/* Nonzero when the road velocity is white (w = 2 exactly, no band): the
 * case of the Lyapunov route.  0 for NULL. */
QCAR_API int qcar_road_velocity_is_white(const qcar_road *road);

/* Gd(n) of the formula above, m^3 (cycles/m)^-1; 0 outside the band, NaN
 * for NULL road or n not finite and > 0. */
QCAR_API double qcar_road_psd_spatial(const qcar_road *road, double n_cyc_m);

/* The temporal PSD of q(t) = q(v t): G(f) = Gd(f / v) / v, m^2/Hz, for
 * f > 0 Hz; NaN for NULL road or f not finite and > 0. */
QCAR_API double qcar_road_psd_temporal(const qcar_road *road, double f_hz);

/* The one-sided PSD of the road velocity q', (2 pi f)^2 G(f), (m/s)^2/Hz;
 * at w = 2 (inside the band) the constant 4 pi^2 n0^2 Gd(n0) v
 * (class C at 20 m/s: 2.0213e-3 m^2/s).  NaN as qcar_road_psd_temporal. */
QCAR_API double qcar_road_psd_velocity(const qcar_road *road, double f_hz);

/* ---- ISO 2631-1 frequency weightings ----
 *
 * Wk (vertical, z), Wd (horizontal, x and y), We (rotational), Wc (seat
 * back, x) and Wf (motion sickness, z) of ISO 2631-1 Annex A, qcar_weighting
 * of ride.h; QCAR_WEIGHT_NONE is the unit gain.  Each is the product
 *
 *     W(s) = Hh(s) Hl(s) Ht(s) Hs(s)
 *     Hh = s^2 / (s^2 + w1 s / Q1 + w1^2)            high-pass, Q1 = 1/sqrt 2
 *     Hl = w2^2 / (s^2 + w2 s / Q2 + w2^2)           low-pass, Q2 = 1/sqrt 2
 *     Ht = (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2)
 *     Hs = (s^2 + w5 s / Q5 + w5^2) / (s^2 + w6 s / Q6 + w6^2)
 *
 * wi = 2 pi fi, gain 1, with the constants of the standard's Table A.2:
 *
 *            f1     f2    f3     f4    Q4    f5      Q5    f6    Q6    states
 *     Wk     0.4    100   12.5   12.5  0.63  2.37    0.91  3.35  0.91  8
 *     Wd     0.4    100   2      2     0.63  inf     -     inf   -     6
 *     We     0.4    100   1      1     0.63  inf     -     inf   -     6
 *     Wc     0.4    100   8      8     0.63  inf     -     inf   -     6
 *     Wf     0.08   0.63  inf    0.25  0.86  0.0625  0.80  0.1   0.80  8
 *
 * (Hz).  f3 infinite: Ht is the poles alone; f5 = f6 infinite: no Hs.
 * Every section has complex poles.  doc/theory-road.md, section 3. */

/* The constants of one weighting, Hz; INFINITY where the table has inf
 * (Q5 = Q6 = 1 there, unused). */
typedef struct qcar_weight_constants {
	double f1_hz, f2_hz, f3_hz, f4_hz, q4, f5_hz, q5, f6_hz, q6;
} qcar_weight_constants;

/* Fills *c for Wk ... Wf; QCAR_EINVAL for NULL c, QCAR_WEIGHT_NONE or w out
 * of range. */
QCAR_API qcar_status qcar_weight_constants_of(qcar_weighting w, qcar_weight_constants *c);

/* States of the realisation of w: 8 for Wk and Wf, 6 for Wd, We, Wc, 0 for
 * QCAR_WEIGHT_NONE; -1 for w out of range. */
QCAR_API int qcar_weight_nstate(qcar_weighting w);
#define QCAR_WEIGHT_MAX_NSTATE 8

/* W(j 2 pi f), dimensionless; 1 for QCAR_WEIGHT_NONE; f_hz >= 0 finite and
 * w in range (NaN otherwise). */
QCAR_API double complex qcar_weight_eval(qcar_weighting w, double f_hz);

/* A state-space realisation of w, x' = A x + B u, y = C x + D u, in the
 * leading n x n of a, b, c (the rest 0), n = qcar_weight_nstate(w): A
 * upper block triangular with 2x2 diagonal blocks in the real Schur
 * canonical form [[sigma, omega], [-omega, sigma]], one per section in
 * the order Hs, Ht, Hl, Hh from the top (the section fed by u, Hh, is the
 * last block).  Row-major.  The five are strictly proper: D = 0;
 * QCAR_WEIGHT_NONE has n = 0, D = 1. */
typedef struct qcar_weight_ss {
	int n;
	double a[QCAR_WEIGHT_MAX_NSTATE][QCAR_WEIGHT_MAX_NSTATE];
	double b[QCAR_WEIGHT_MAX_NSTATE];
	double c[QCAR_WEIGHT_MAX_NSTATE];
	double d;
} qcar_weight_ss;

/* Fills *ss; QCAR_EINVAL for NULL ss or w out of range. */
QCAR_API qcar_status qcar_weight_state_space(qcar_weighting w, qcar_weight_ss *ss);

/* ---- Wk, the vertical weighting, by name (what the quarter car uses) ----
 *
 *     Wk(s) = Hh(s) Hl(s) Ht(s) Hs(s)
 *     Hh = s^2 / (s^2 + w1 s / Q1 + w1^2)            high-pass, Q1 = 1/sqrt 2
 *     Hl = w2^2 / (s^2 + w2 s / Q1 + w2^2)           low-pass
 *     Ht = (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2)
 *     Hs = (s^2 + w5 s / Q5 + w5^2) / (s^2 + w6 s / Q6 + w6^2)
 *
 * wi = 2 pi fi.  Hs steps up from (f5 / f6)^2 below f5 to 1 above f6. */
#define QCAR_WK_F1_HZ 0.4     /* band-limiting high-pass */
#define QCAR_WK_F2_HZ 100.0   /* band-limiting low-pass */
#define QCAR_WK_F3_HZ 12.5    /* acceleration-velocity transition, zero */
#define QCAR_WK_F4_HZ 12.5    /* acceleration-velocity transition, poles */
#define QCAR_WK_Q4 0.63
#define QCAR_WK_F5_HZ 2.37    /* upward step, zeros */
#define QCAR_WK_Q5 0.91
#define QCAR_WK_F6_HZ 3.35    /* upward step, poles */
#define QCAR_WK_Q6 0.91
/* States of the realisation of Wk: four second-order sections. */
#define QCAR_WK_NSTATE 8

/* Wk(j 2 pi f), dimensionless; f_hz >= 0 finite (NaN otherwise):
 * qcar_weight_eval(QCAR_WEIGHT_WK, f_hz). */
QCAR_API double complex qcar_wk_eval(double f_hz);

/* A state-space realisation of Wk, x' = A x + B u, y = C x + D u,
 * A upper block triangular with 2x2 diagonal blocks in the real Schur
 * canonical form [[sigma, omega], [-omega, sigma]] (one block per
 * section; the section fed by u is the last block).  Row-major.
 * Wk is strictly proper: D = 0. */
typedef struct qcar_wk {
	double a[QCAR_WK_NSTATE][QCAR_WK_NSTATE];
	double b[QCAR_WK_NSTATE];
	double c[QCAR_WK_NSTATE];
	double d;
} qcar_wk;

/* Fills *wk (QCAR_EINVAL for NULL): qcar_weight_state_space of
 * QCAR_WEIGHT_WK, the same numbers. */
QCAR_API qcar_status qcar_wk_state_space(qcar_wk *wk);

/* ---- comfort: ISO 2631-1, 8.2 and Annex C ---- */

/* The multiplying factors k of the seated comfort evaluation (ISO 2631-1,
 * 8.2, seat surface): translations of the seat surface, and its rotations in m/rad
 * (k times a rotational acceleration in rad/s^2 is in m/s^2). */
#define QCAR_COMFORT_K_X 1.0
#define QCAR_COMFORT_K_Y 1.0
#define QCAR_COMFORT_K_Z 1.0
#define QCAR_COMFORT_K_ROLL_M_RAD 0.63
#define QCAR_COMFORT_K_PITCH_M_RAD 0.40
#define QCAR_COMFORT_K_YAW_M_RAD 0.20

/* The vibration total value a_v = sqrt(sum_i (factor[i] aw[i])^2) of n
 * weighted RMS components aw[i] (m/s^2, or rad/s^2 with factor in m/rad)
 * into *av_m_s2; n = 0 gives 0.  An aw of +INFINITY (an infinite
 * variance) gives a_v infinite unless its factor is 0.  QCAR_EINVAL for
 * NULL av or, with n > 0, NULL arrays, an aw that is NaN or negative, a
 * factor not finite and >= 0; *av untouched then. */
QCAR_API qcar_status qcar_comfort_total(const double *aw, const double *factor, size_t n,
                                        double *av_m_s2);

/* The comfort reading of ISO 2631-1 Annex C for a weighted RMS
 * acceleration or a vibration total value.  The bands overlap, m/s^2:
 *     not uncomfortable       < 0.315
 *     a little uncomfortable  0.315 .. 0.63
 *     fairly uncomfortable    0.5 .. 1
 *     uncomfortable           0.8 .. 1.6
 *     very uncomfortable      1.25 .. 2.5
 *     extremely uncomfortable > 2
 * (bounds inclusive except the two open ends). */
typedef enum qcar_comfort {
	QCAR_COMFORT_NOT = 0, QCAR_COMFORT_A_LITTLE, QCAR_COMFORT_FAIRLY,
	QCAR_COMFORT_UNCOMFORTABLE, QCAR_COMFORT_VERY, QCAR_COMFORT_EXTREMELY,
	QCAR_COMFORT_COUNT
} qcar_comfort;

/* "not uncomfortable", "a little uncomfortable", ..., "extremely
 * uncomfortable"; NULL when out of range. */
QCAR_API const char *qcar_comfort_name(qcar_comfort comfort);
/* The bands that hold awk_m_s2: *first <= *last, equal when one band does,
 * consecutive when two do (never more).  QCAR_EINVAL for NULL outputs or
 * awk not finite and >= 0. */
QCAR_API qcar_status qcar_comfort_of(double awk_m_s2, qcar_comfort *first, qcar_comfort *last);

/* ---- the ride metrics ---- */

/* The metrics, in the order of the command's rows.  Each is an RMS value
 * (standard deviation) of the stationary response. */
typedef enum qcar_road_metric {
	QCAR_ROAD_BODY_ACC = 0,     /* z2'', m/s^2 */
	QCAR_ROAD_BODY_ACC_WK,      /* z2'' weighted by Wk, m/s^2 */
	QCAR_ROAD_TRAVEL,           /* z2 - z1, m */
	QCAR_ROAD_TIRE,             /* z1 - q, m */
	QCAR_ROAD_TIRE_LOAD,        /* Kt (z1 - q), N */
	QCAR_ROAD_TIRE_LOAD_RATIO,  /* tire_load / ((m1 + m2) g), 1 */
	QCAR_ROAD_METRIC_COUNT
} qcar_road_metric;

/* "body_acc", "body_acc_wk", "travel", "tire", "tire_load",
 * "tire_load_ratio"; NULL when out of range. */
QCAR_API const char *qcar_road_metric_name(qcar_road_metric metric);
/* "m/s^2", "m/s^2", "m", "m", "N", "1"; NULL when out of range. */
QCAR_API const char *qcar_road_metric_unit(qcar_road_metric metric);

/* The one-sided PSD of every metric at f_hz > 0, |H(j 2 pi f)|^2 G(f),
 * unit^2/Hz, into psd[QCAR_ROAD_METRIC_COUNT] (0 outside the band).
 * QCAR_EINVAL for NULL arguments or f not finite and > 0; QCAR_ERANGE for
 * a road refused by qcar_road_check; QCAR_ENONFINITE when a PSD is not
 * finite (C = 0 at an undamped resonance). */
QCAR_API qcar_status qcar_road_psd_response(const qcar_model *model, const qcar_road *road,
                                            double f_hz, double psd[QCAR_ROAD_METRIC_COUNT]);

/* The Gaussian probability that the dynamic tire load exceeds the static
 * load in magnitude, P(|F| > (m1 + m2) g) = erfc(1 / (ratio sqrt 2)),
 * ratio the tire_load_ratio; NaN for ratio not finite and >= 0. */
QCAR_API double qcar_road_contact_loss_probability(double tire_load_ratio);
/* The tire_load_ratio above which permanent tire contact is doubtful:
 * the static load is less than three standard deviations of the dynamic
 * one (|F| beyond it 0.27 % of the time or more). */
#define QCAR_ROAD_CONTACT_RATIO_MAX (1.0 / 3.0)

/* ---- route 1: the Lyapunov equation ----
 *
 * The car's 4 road states with the 8 states of Wk appended (fed by z2''),
 * driven by the white road velocity of two-sided intensity W = Gv / 2
 * (Gv = qcar_road_psd_velocity), have the stationary covariance P of
 *
 *     A P + P A^T + B W B^T = 0,
 *
 * and rms[m] = sqrt(c_m P c_m^T).  Two solvers, which agree to 1e-12
 * relative for damping ratios of 0.1 and more (test_road, over random
 * designs); the direct one is the more accurate of the two (the
 * unweighted metrics within 4.6e-16 of the closed forms over 20,000
 * designs, body_acc_wk correctly rounded for nearly all of them,
 * doc/theory-road.md), and the one that stays right where a damper locks
 * the masses:
 *
 * qcar_road_lyapunov, the direct route, no LAPACK (what the study and the
 * sweep call): A is [[A_f, b_f c], [0, A_c]], so P follows block by block
 * in Wk's modal basis (its poles and residues, made once per process in
 * long double from ISO 2631-1's constants): the car's 4 x 4 block in
 * closed form from the parameters, the coupling by one 2 x 2 complex
 * solve per pole pair of Wk, eliminated by hand, and the weighted
 * variance from the coupling as one sum over the poles, taken in long
 * double (it cancels where the body moves slowly beside Wk's high-pass).
 * residual: ||A P + P A^T + B W B^T||_F / (2 ||A||_F ||P||_F +
 * ||B W B^T||_F) in the coordinates of the solve (Wk's 8 complex modal
 * states with unit inputs, then the car's); +INFINITY where the car's
 * state matrix or its block beyond the metrics' entries does not fit in a
 * double (the values are the same with or without the residual).
 *
 * qcar_road_lyapunov_schur, through LAPACK: Bartels-Stewart, the car's
 * block to real Schur form (dgees), Wk's already in it (qcar_wk), then
 * the quasi-triangular Lyapunov equation solved block by block, on and
 * above the diagonal only (it is symmetric); residual as above, in the
 * Schur basis.
 *
 * For both, the residual (may be NULL; only computed when asked for) is a
 * backward error, about DBL_EPSILON for a solve that went well (compare
 * with QCAR_ROAD_LYAPUNOV_RESIDUAL_MAX).
 *
 * QCAR_EINVAL for NULL model, road or rms, or a road that is not
 * qcar_road_velocity_is_white; QCAR_ERANGE for a road refused by
 * qcar_road_check; QCAR_ENONFINITE for C = 0 (the undamped car has poles
 * on the imaginary axis: its stationary variance is infinite; callers that
 * name the damping test C = 0 first) and for a solution not finite;
 * QCAR_ELAPACK (the Schur route only).  rms untouched on failure.
 * Reentrant; neither allocates. */
QCAR_API qcar_status qcar_road_lyapunov(const qcar_model *model, const qcar_road *road,
                                        double rms[QCAR_ROAD_METRIC_COUNT], double *residual);
QCAR_API qcar_status qcar_road_lyapunov_schur(const qcar_model *model, const qcar_road *road,
                                              double rms[QCAR_ROAD_METRIC_COUNT],
                                              double *residual);

/* A backward error of the Lyapunov solve beyond which it is not to be
 * trusted (a few hundred ulps; Bartels-Stewart is backward stable). */
#define QCAR_ROAD_LYAPUNOV_RESIDUAL_MAX (256 * 2.220446049250313e-16)

/* ---- route 2: quadrature of the response PSD ----
 *
 * variance_m = integral over the band of |H_m(j 2 pi f)|^2 G(f) df, any w
 * and band that qcar_road_check accepts.  In u = ln f, globally adaptive
 * Gauss-Kronrod (7-15 points) on the frequencies between the tails, the
 * initial intervals cut at every pole frequency of the car and of Wk; an
 * interval is bisected until the sum of its error estimates |K15 - G7| is
 * at most QCAR_ROAD_QUAD_REL_TOL of each variance.  Where the band is
 * open, the tails below delta r and above R / delta (r, R bounds on the
 * smallest and largest pole and zero, delta = QCAR_ROAD_QUAD_TAIL_DELTA)
 * are integrated as the power laws the PSD has there, with the bound
 * ((1 + delta) / (1 - delta))^(2 QCAR_ROAD_QUAD_TAIL_FACTORS) - 1 on
 * their relative error (doc/theory-road.md). */
#define QCAR_ROAD_QUAD_REL_TOL 1e-12
/* Near a resonance of damping ratio zeta the PSD is a difference of
 * nearly equal terms, rounded to about eps / zeta of itself, so the error
 * estimates cannot fall below that: the target is then
 * max(QCAR_ROAD_QUAD_REL_TOL, QCAR_ROAD_QUAD_ROUNDING eps / zeta), zeta
 * the smallest modal damping ratio estimated (to first order in C at the
 * undamped frequencies, to first order in 1/C at the locked one,
 * sqrt(Kt / (m1 + m2))).  Below zeta = 2e-4 only; the intervals are also
 * cut at w (1 -+ 4^k zeta) around each of those frequencies w, so that a
 * peak of width zeta is found.  That rounding, QCAR_ROAD_QUAD_ROUNDING eps
 * / zeta of each variance, is then part of the bound reported. */
#define QCAR_ROAD_QUAD_ROUNDING 1.0
#define QCAR_ROAD_QUAD_TAIL_DELTA 1e-8
/* An upper bound on the poles and nonzero zeros of any metric's transfer
 * function from the road velocity: 4 poles of the car, at most 2 zeros of
 * its numerator, 8 poles and 3 nonzero zeros of Wk. */
#define QCAR_ROAD_QUAD_TAIL_FACTORS 17
/* The most intervals the adaptive rule may hold; past it, the error
 * target was not met: QCAR_ENOCONVERGE. */
#define QCAR_ROAD_QUAD_MAX_INTERVALS 1024

typedef struct qcar_road_quad {
	double rms[QCAR_ROAD_METRIC_COUNT];
	/* Bound on |rms - exact rms|, unit of the metric: the bound on the
	 * variance (Kronrod estimates plus tail bounds, plus the rounding at
	 * a lightly damped peak where it sets the target) over 2 rms. */
	double rms_err[QCAR_ROAD_METRIC_COUNT];
	int intervals;          /* intervals of the final partition */
	int evaluations;        /* points at which H was evaluated */
} qcar_road_quad;

/* Integrates as above into *out.  QCAR_EINVAL for NULL arguments;
 * QCAR_ERANGE for a road refused by qcar_road_check; QCAR_ENONFINITE for
 * C = 0 (as qcar_road_lyapunov) or an integrand not finite; QCAR_ENOCONVERGE when QCAR_ROAD_QUAD_MAX_INTERVALS
 * did not reach QCAR_ROAD_QUAD_REL_TOL (*out then holds the estimates
 * reached, with their bounds).  *out untouched for the other failures.
 * Does not allocate (the intervals live on the stack, about 80 kB). */
QCAR_API qcar_status qcar_road_quadrature(const qcar_model *model, const qcar_road *road,
                                          qcar_road_quad *out);

/* ---- route 3: simulation ----
 *
 * A realisation of the road by random-phase synthesis: on the grid
 * f_j = j / (N dt), j = 1 .. N/2 - 1 (N >= the samples, a product of
 * small primes, for FFTW),
 *
 *     q(t) = sum_j A_j cos(2 pi f_j t + phi_j),   A_j = sqrt(2 G(f_j) / (N dt)),
 *
 * phi_j uniform on [0, 2 pi) from the seed (SplitMix64; the same seed gives
 * the same road on every machine), summed by one inverse real FFT.  The
 * factor 2 turns the one-sided G into the amplitude: A_j^2 / 2 = G df.
 * The car runs from rest through the exact time-domain engine
 * (qcar_sim_plan, samples linear in between), Wk through its exact
 * first-order-hold discretisation on the sampled body acceleration; the
 * first QCAR_ROAD_SIM_SETTLE_TAUS slowest time constants are discarded
 * and the RMS taken over the rest, of length T.
 *
 * Expected statistical error of each RMS (a Gaussian road, T long against
 * the correlation time): sd(rms) = sqrt(integral G_m^2 df / T) / (2 rms),
 * G_m the metric's one-sided PSD (doc/theory-road.md).  Random phases
 * with fixed amplitudes scatter less than that. */
#define QCAR_ROAD_SIM_DEFAULT_DURATION_S 600.0
#define QCAR_ROAD_SIM_DEFAULT_DT_S 0.001
#define QCAR_ROAD_SIM_DEFAULT_SEED 1u
/* The transient from rest discarded, in slowest time constants of the car
 * and Wk: e^-30 of the initial error left. */
#define QCAR_ROAD_SIM_SETTLE_TAUS 30.0
/* The most samples a realisation may have (the road and its spectrum take
 * 24 bytes a sample; Welch keeps one segment of each signal, not the
 * record). */
#define QCAR_ROAD_SIM_MAX_SAMPLES ((size_t)1 << 25)
/* Points of the log-spaced trapezoidal rule for integral G_m^2 df (two
 * figures are all an error estimate needs). */
#define QCAR_ROAD_SIM_ERR_POINTS 2048
/* Welch: segments of the power of two samples nearest this length (at
 * most a quarter of the record), Hann window, 50 % overlap. */
#define QCAR_ROAD_WELCH_SEGMENT_S 20.0
/* The highest natural frequency of the car's oscillatory modes may be at
 * most this fraction of the Nyquist frequency 1 / (2 dt).  The car sees
 * the road linear between samples, whose gain at f is sinc^2(f dt): a
 * response that resonates at f comes out low by about (pi f dt)^2 / 3 of
 * its RMS, pi^2 r^2 / 12 at r of the Nyquist frequency, 0.21 % at r =
 * 0.05, below the statistical error of the default record
 * (doc/theory-road.md, "The step"). */
#define QCAR_ROAD_SIM_NYQUIST_FRACTION 0.05
/* |z| (qcar_road_sim.z) beyond which a simulated RMS is further from the
 * exact one of its band than its statistical error explains. */
#define QCAR_ROAD_SIM_Z_MAX 3.0

typedef struct qcar_road_sim_options {
	double duration_s;        /* > 0: samples t = 0, dt, ... up to duration */
	double dt_s;              /* > 0, < duration */
	unsigned long long seed;
	int welch;                /* nonzero: keep the signals, estimate PSDs */
} qcar_road_sim_options;

/* 600 s at 1 ms, seed 1, no Welch. */
QCAR_API qcar_road_sim_options qcar_road_sim_options_default(void);

typedef struct qcar_road_sim {
	double rms[QCAR_ROAD_METRIC_COUNT];
	double rms_sd[QCAR_ROAD_METRIC_COUNT];   /* expected statistical error */
	/* The exact RMS (quadrature) of the response to the synthesised band
	 * alone, f_lo_hz .. f_hi_hz with the road's band: what the realisation
	 * estimates; the difference from the full road's is the truncation. */
	double rms_band[QCAR_ROAD_METRIC_COUNT];
	/* (rms - rms_band) / rms_sd, 0 where rms_sd is 0: beyond
	 * QCAR_ROAD_SIM_Z_MAX the difference is more than chance. */
	double z[QCAR_ROAD_METRIC_COUNT];
	double f_lo_hz, f_hi_hz;  /* the synthesised band */
	double settle_s;          /* transient discarded */
	double record_s;          /* T, the stationary part averaged */
	size_t samples;           /* simulated, t = 0 .. duration */
	size_t n_fft;             /* N of the synthesis */
	/* Welch (options.welch): n_psd bins f_hz[i] = (i + 1) / (L dt),
	 * psd[m][i] the one-sided estimate of metric m, unit^2/Hz; owned. */
	size_t n_psd, segment, segments;
	double *f_hz;
	double *psd[QCAR_ROAD_METRIC_COUNT];
	/* The first QCAR_ROAD_SIM_STRETCH samples after the transient of the
	 * road and the body displacement (for a plot), m; owned. */
	size_t n_stretch;
	double stretch_t0_s;
	double *stretch_q, *stretch_body;
} qcar_road_sim;

#define QCAR_ROAD_SIM_STRETCH 10000

/* What qcar_road_simulate refuses before it computes anything: QCAR_OK,
 * or err (may be NULL) naming the fault: "duration", "dt" (QCAR_EINVAL:
 * not finite and > 0, dt >= duration; QCAR_ERANGE: more than
 * QCAR_ROAD_SIM_MAX_SAMPLES samples, or a step so coarse that the
 * fastest oscillatory mode of the car lies above
 * QCAR_ROAD_SIM_NYQUIST_FRACTION of the Nyquist frequency, the message
 * giving the largest step allowed), a field of qcar_road_check
 * (QCAR_ERANGE), "band" (QCAR_ERANGE: the road's band lies wholly
 * outside the synthesised one, f_lo_hz .. f_hi_hz, so that the
 * realisation would hold no road at all), "c" (QCAR_ENONFINITE, C = 0),
 * "simulation" (QCAR_ELAPACK: the car's poles).  QCAR_EINVAL with field
 * NULL for NULL arguments. */
QCAR_API qcar_status qcar_road_sim_check(const qcar_model *model, const qcar_road *road,
                                         const qcar_road_sim_options *options, qcar_error *err);

/* Simulates into *out, which must be released with qcar_road_sim_free (on
 * failure too).  err (may be NULL) names the fault: those of
 * qcar_road_sim_check, "duration" (QCAR_ERANGE: the transient longer than
 * the record), or the stage that failed: "synthesis" (QCAR_ENOMEM,
 * QCAR_EFFTW), "simulation", "Wk", "welch", "quadrature".  QCAR_EINVAL
 * with field NULL for NULL arguments. */
QCAR_API qcar_status qcar_road_simulate(const qcar_model *model, const qcar_road *road,
                                        const qcar_road_sim_options *options,
                                        qcar_road_sim *out, qcar_error *err);
/* Frees what sim owns and zeroes it; NULL is a no-op. */
QCAR_API void qcar_road_sim_free(qcar_road_sim *sim);

/* One-sided Welch PSD of x (n samples dt_s apart): segments of segment
 * samples (>= 2, even), Hann window w_i = (1 - cos(2 pi i / segment)) / 2,
 * 50 % overlap, each periodogram 2 |sum w_i x_i e^(-j 2 pi k i/L)|^2 dt /
 * sum w_i^2 averaged; psd[k - 1] for bins k = 1 .. segment/2 (the Nyquist
 * bin without the factor 2).  *segments (may be NULL) receives the count.
 * QCAR_EINVAL for NULL arrays, an odd or too small segment, n < segment,
 * dt not finite and > 0; QCAR_ENOMEM; QCAR_EFFTW.  Allocates its work
 * space (a segment and its transform) for the call. */
QCAR_API qcar_status qcar_road_welch(const double *x, size_t n, double dt_s, size_t segment,
                                     double *psd, size_t *segments);

/* ---- the random road on any ride model (include/qcar/ride.h) ----
 * Contact i meets the road at its delay tau_i (qcar_ride_delays at
 * road->speed_m_s); contacts on one track see one profile, contacts on
 * different tracks (left, right, centre) are as coherent as asked. */
typedef enum qcar_coherence {
	QCAR_COHERENCE_ISOTROPIC = 0,   /* the isotropic surface (Dodds and Robson) */
	QCAR_COHERENCE_INDEPENDENT,     /* rho = 0 across tracks */
	QCAR_COHERENCE_IDENTICAL        /* rho = 1: every track the same profile */
} qcar_coherence;

/* "isotropic", "independent", "identical"; NULL out of range. */
QCAR_API const char *qcar_coherence_name(qcar_coherence c);
QCAR_API qcar_status qcar_coherence_from_name(const char *name, qcar_coherence *c);

/* The exact RMS of every unweighted output of an assembled model on a road
 * of waviness 2 without a band (qcar_road_velocity_is_white), the
 * Lyapunov route with delays: the state xi = x + A^-1 B r is driven by the
 * road velocities, each pair of contacts i, j (tau_i <= tau_j, coherence
 * rho_ij in {0, 1}) adds rho_ij (e^{A (tau_j - tau_i)} X_ij + X_ij^T),
 * A X_ij + X_ij A^T + W b_i b_j^T = 0, solved in the modal form of A
 * (doc/theory-models.md).  rms[o] for each output o: the RMS; +INFINITY
 * when the variance is infinite (a static gain from the road that no
 * coherent group of contacts cancels: the warp of a four-wheeled car on
 * independent tracks, a damper to the road); NaN where this route cannot
 * be exact (isotropic coherence across tracks, a weighted output, a static gain that
 * cancels only across delayed contacts).  QCAR_EINVAL for a bad argument
 * or a road that is not white in velocity, QCAR_ENOMEM, QCAR_ELAPACK. */
QCAR_API qcar_status qcar_ride_road_lyapunov(const qcar_ride *model, const qcar_road *road,
                                             qcar_coherence coherence, double *rms);


/* ---- the rows of `qcar road` on a ride model ----
 * In model order, each output o, then for a weighted output its weighted
 * RMS "NAME_wk" ("_wd", "_we", "_wc", "_wf"), then one row per [comfort]
 * group: the vibration total value a_v = sqrt(sum (factor a_w)^2) over
 * its outputs' weighted rows (qcar_comfort_total). */
#define QCAR_RIDE_ROAD_MAX_ROWS (2 * QCAR_RIDE_MAX_OUTPUT + QCAR_RIDE_MAX_COMFORT)

typedef enum qcar_ride_row_kind {
	QCAR_RIDE_ROW_OUTPUT = 0,   /* the output itself */
	QCAR_RIDE_ROW_WEIGHTED,     /* the output weighted by its weighting */
	QCAR_RIDE_ROW_COMFORT       /* a [comfort] group's a_v */
} qcar_ride_row_kind;

typedef struct qcar_ride_row {
	char name[QCAR_RIDE_NAME_MAX + 4];
	const char *unit;            /* a static string: the output's, "m/s^2" for comfort */
	qcar_ride_row_kind kind;
	int output;                  /* OUTPUT, WEIGHTED: the output; -1 for COMFORT */
	qcar_weighting weight;       /* WEIGHTED: the output's weighting; NONE otherwise */
	int comfort;                 /* COMFORT: the group; -1 otherwise */
} qcar_ride_row;

/* Fills rows[0 .. n-1] (QCAR_RIDE_ROAD_MAX_ROWS always suffice) and
 * returns n; -1 for NULL arguments or an unassembled model. */
QCAR_API int qcar_ride_road_rows(const qcar_ride *model, qcar_ride_row *rows);

/* The comfort rows of rms[] (indexed as rows) from its WEIGHTED rows:
 * NaN when one of them is NaN, INFINITY when one is infinite. */
QCAR_API void qcar_ride_road_comfort(const qcar_ride *model, const qcar_ride_row *rows, int nrows,
                                     double *rms);

/* Why a row's variance is infinite. */
typedef enum qcar_ride_infinite {
	QCAR_RIDE_FINITE = 0,
	/* A pole of the model on the imaginary axis inside the road's band
	 * (no damping on some mode: C = 0). */
	QCAR_RIDE_INF_UNDAMPED,
	/* The road velocity r' reaches the output directly (a damper to the
	 * road) and the band is open above: |H|^2 G ~ f^(2 - w) is not
	 * integrable at high frequency. */
	QCAR_RIDE_INF_FEEDTHROUGH,
	/* The output follows the road's height, or the difference of two
	 * tracks that are not coherent (the static warp of a four-wheeled car
	 * on independent tracks), as f -> 0, where G ~ f^-w is not integrable
	 * and the band is open below. */
	QCAR_RIDE_INF_STATIC
} qcar_ride_infinite;

/* A phrase for the table: "no damping on a mode", "the road velocity
 * reaches it directly", "it follows the road's height, or two tracks'
 * difference, at low frequency"; "" for QCAR_RIDE_FINITE, NULL out of
 * range. */
QCAR_API const char *qcar_ride_infinite_reason(qcar_ride_infinite why);

/* why[r] for each row of qcar_ride_road_rows (COMFORT rows: the first
 * infinite reason among their outputs' weighted rows).  Any road that
 * qcar_road_check accepts.  QCAR_EINVAL for bad arguments, QCAR_ELAPACK
 * (the model's poles). */
QCAR_API qcar_status qcar_ride_road_classify(const qcar_ride *model, const qcar_road *road,
                                             qcar_coherence coherence, qcar_ride_infinite *why);

/* The coherence rho of the road heights at two contacts on different
 * tracks, |y_i - y_j| = dy_m apart, at spatial frequency n_cyc_m > 0:
 * 1 for identical tracks, 0 for independent ones, and for the isotropic
 * surface of waviness w (Dodds and Robson)
 *     rho = 2^(1 - nu) a^nu K_nu(a) / Gamma(nu),  nu = w / 2,  a = 2 pi n dy,
 * (a K_1(a) for w = 2; 1 for dy = 0), w in (0, QCAR_ROAD_WAVINESS_MAX).
 * NaN for bad arguments (n not finite and > 0, dy not finite and >= 0,
 * coherence out of range, a waviness out of range for the isotropic). */
QCAR_API double qcar_road_coherence(qcar_coherence coherence, double waviness, double n_cyc_m,
                                    double dy_m);

/* The exact route extended to the weighted rows: rms[r] for each row of
 * qcar_ride_road_rows (the unweighted ones as qcar_ride_road_lyapunov
 * gives them; a weighted one by the poles of the weighting appended to
 * the model's, W(s) H(s) / s in partial fractions; the comfort rows by
 * qcar_ride_road_comfort).  NaN where the route cannot be exact.  Errors
 * as qcar_ride_road_lyapunov. */
QCAR_API qcar_status qcar_ride_road_lyapunov_rows(const qcar_ride *model, const qcar_road *road,
                                                  qcar_coherence coherence, double *rms);

/* ---- quadrature on a ride model, any road qcar_road_check accepts ----
 * variance = integral over f of sum_ij H_i S_ij H_j^*, S_ij(f) = G(f)
 * rho_ij(f / v) e^{+j 2 pi f (tau_j - tau_i)} for the contacts' delays,
 * rho_ij = 1 on one track, qcar_road_coherence across tracks; a weighted
 * row multiplies H by W(j 2 pi f).  rms_err bounds |rms - exact| as for
 * the quarter car (doc/theory-road.md): the adaptive rule's estimates,
 * the cross terms' oscillation of period 1 / |tau_j - tau_i| resolved,
 * the tails as power laws, the isotropic warp term near n = 0. */
typedef struct qcar_ride_road_quad {
	int nrows;
	double rms[QCAR_RIDE_ROAD_MAX_ROWS];      /* INFINITY for an infinite row */
	double rms_err[QCAR_RIDE_ROAD_MAX_ROWS];  /* 0 for an infinite row */
	qcar_ride_infinite why[QCAR_RIDE_ROAD_MAX_ROWS];   /* qcar_ride_road_classify */
	int intervals;                            /* of the adaptive rule */
	int evaluations;                          /* of the PSDs, real and complex f */
} qcar_ride_road_quad;

/* Integrates every row (comfort rows by qcar_ride_road_comfort, their
 * bound from their sources') into *out.  QCAR_EINVAL for NULL arguments,
 * an unassembled model or a coherence out of range; QCAR_ERANGE
 * (qcar_road_check); QCAR_ENOMEM; QCAR_ELAPACK; QCAR_ENOCONVERGE when the
 * rule ran out of intervals before every row met its tolerance (the
 * estimates reached, with their bounds, stay in *out).  Allocates its
 * intervals for the call; reentrant. */
QCAR_API qcar_status qcar_ride_road_quadrature(const qcar_ride *model, const qcar_road *road,
                                               qcar_coherence coherence,
                                               qcar_ride_road_quad *out);

/* The one-sided PSD of every OUTPUT and WEIGHTED row at f_hz[k], k < n:
 * psd[r * n + k], unit^2/Hz (NaN for COMFORT rows; an infinite row has a
 * finite PSD at each f but an undamped pole's); and the road's own at the
 * foremost contact, qcar_road_psd_temporal, into q_psd[k] (may be NULL);
 * 0 outside the band.  QCAR_EINVAL for bad arguments or an f not finite
 * and > 0, QCAR_ERANGE (qcar_road_check), QCAR_ENOMEM, QCAR_ELAPACK. */
QCAR_API qcar_status qcar_ride_road_psd(const qcar_ride *model, const qcar_road *road,
                                        qcar_coherence coherence, const double *f_hz, size_t n,
                                        double *psd, double *q_psd);

/* ---- simulation on a ride model ----
 * One synthesised surface: a profile per track (one for all when the
 * tracks are identical), each the random-phase synthesis of the quarter
 * car from a seed of its own (the first from options->seed, so that a
 * model of one track has the quarter car's road bit for bit); on the
 * isotropic surface the profiles mixed at each line by the Cholesky
 * factor of their coherence, rho G their cross-spectrum, each track at
 * the mean y of its contacts.  Every contact's road sampled at its own
 * delay (a phase shift, never a whole number of steps).  The model's
 * state stepped exactly for a road linear between samples, from rest on
 * the road at t = 0; each weighted row through its weighting's exact step
 * on the sampled output; an output with r' (a damper to the road) reads
 * the synthesised rate at the samples.  rms, rms_sd, rms_band and z as
 * for the quarter car (qcar_road_sim), per row; rms_band is the
 * quadrature of the model with every contact at its track's place (what
 * two profiles are; qcar_ride_road_quadrature takes each pair at its own
 * distance), rms_sd of a comfort row from its rows' cross-spectra, and
 * rms_sd and z are 0 for a row cancelled to rounding (the roll of a car
 * symmetric left and right on identical tracks); rms_band and z NaN for
 * a defective A, which has no modal form for the quadrature (rms_sd then
 * judged against rms).  doc/theory-road.md, section 11. */
typedef struct qcar_ride_road_sim {
	int nrows;
	double rms[QCAR_RIDE_ROAD_MAX_ROWS];
	double rms_sd[QCAR_RIDE_ROAD_MAX_ROWS];
	double rms_band[QCAR_RIDE_ROAD_MAX_ROWS];
	double z[QCAR_RIDE_ROAD_MAX_ROWS];
	double f_lo_hz, f_hi_hz, settle_s, record_s;
	size_t samples, n_fft;
	/* Welch (options.welch): psd[r][i] for the OUTPUT and WEIGHTED rows
	 * (NULL for COMFORT), unit^2/Hz at f_hz[i]; q_psd[i] the road at the
	 * foremost contact; owned. */
	size_t n_psd, segment, segments;
	double *f_hz, *q_psd;
	double *psd[QCAR_RIDE_ROAD_MAX_ROWS];
	/* QCAR_ROAD_SIM_STRETCH samples after the transient: the road at
	 * each contact and each DOF's displacement; owned. */
	size_t n_stretch;
	double stretch_t0_s, dt_s;
	double *stretch_road[QCAR_RIDE_MAX_CONTACT];
	double *stretch_dof[QCAR_RIDE_MAX_DOF];
} qcar_ride_road_sim;

/* Refusals before anything is computed: QCAR_OK, or err (may be NULL)
 * naming the fault: "duration" and "dt" as qcar_road_sim_check (the
 * fastest oscillatory mode of the model above
 * QCAR_ROAD_SIM_NYQUIST_FRACTION of the Nyquist frequency: QCAR_ERANGE,
 * the message giving the largest step allowed), a field of
 * qcar_road_check, "band" as there, "model" (QCAR_EINVAL: not assembled or
 * no contact; QCAR_ENONFINITE: a mode without damping, no stationary
 * response), "simulation" (QCAR_ELAPACK: the model's poles).  QCAR_EINVAL
 * with field NULL for NULL arguments. */
QCAR_API qcar_status qcar_ride_road_sim_check(const qcar_ride *model, const qcar_road *road,
                                              const qcar_road_sim_options *options,
                                              qcar_error *err);
/* Simulates into *out, released with qcar_ride_road_sim_free (on failure
 * too).  err names the fault: those of qcar_ride_road_sim_check,
 * "duration" (QCAR_ERANGE: the transient longer than the record, or too
 * short for a Welch estimate), or the stage that failed: "weighting",
 * "synthesis" (QCAR_ENOMEM, QCAR_EFFTW), "simulation", "welch",
 * "quadrature".  QCAR_EINVAL with field NULL for NULL arguments or a
 * coherence out of range.  Allocates for the call and plans FFTs: not in
 * two threads at once (as qcar_road_simulate). */
QCAR_API qcar_status qcar_ride_road_simulate(const qcar_ride *model, const qcar_road *road,
                                             qcar_coherence coherence,
                                             const qcar_road_sim_options *options,
                                             qcar_ride_road_sim *out, qcar_error *err);
/* Frees what sim owns and zeroes it; NULL is a no-op. */
QCAR_API void qcar_ride_road_sim_free(qcar_ride_road_sim *sim);

#endif
