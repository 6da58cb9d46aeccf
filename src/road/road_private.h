/* road_private.h - what the files of src/road/ share: the car written for
 * the road (relative states, road velocity in), its transfer functions,
 * and the step from the variances of the four base signals to the six
 * metrics. */
#ifndef ROAD_PRIVATE_H
#define ROAD_PRIVATE_H

#include "core/core_private.h"

#include <stdint.h>

/* Vectors of four (GCC's and clang's vector extensions), for the loops of
 * the simulation (wk_step.c, simulate.c): element-wise arithmetic, each
 * element rounded as the scalar operation would be. */
typedef double road_v4d __attribute__((vector_size(4 * sizeof(double))));
typedef uint64_t road_v4u __attribute__((vector_size(4 * sizeof(uint64_t))));
typedef int64_t road_v4i __attribute__((vector_size(4 * sizeof(int64_t))));

/* States of the car on the road (doc/theory-road.md):
 *   x' = A x + b q',   q' the road velocity. */
enum {
	ROAD_X_TIRE = 0,      /* z1 - q, tire deflection, m */
	ROAD_X_TRAVEL = 1,    /* z2 - z1, suspension travel, m */
	ROAD_X_WHEEL_VEL = 2, /* z1', m/s */
	ROAD_X_BODY_VEL = 3,  /* z2', m/s */
	ROAD_NX = 4
};

/* The signals every route computes; the metrics follow from them. */
enum {
	ROAD_OUT_BODY_ACC = 0,   /* z2'' */
	ROAD_OUT_BODY_ACC_WK,    /* Wk z2'' */
	ROAD_OUT_TRAVEL,
	ROAD_OUT_TIRE,
	ROAD_NOUT
};

/* The car's outputs without Wk: rows of road_car.c. */
enum { ROAD_ROW_BODY_ACC = 0, ROAD_ROW_TRAVEL, ROAD_ROW_TIRE, ROAD_NROW };

/* A column-major (a[i + ROAD_NX * j]), b, and the output rows; none of the
 * outputs has a direct term in q'. */
typedef struct road_car {
	double a[ROAD_NX * ROAD_NX];
	double b[ROAD_NX];
	double c[ROAD_NROW][ROAD_NX];
} road_car;

/* Builds *car from model->vehicle.  QCAR_EINVAL for NULL; QCAR_ENONFINITE
 * for C = 0 (no finite stationary response) or an entry not finite. */
qcar_status road_car_build(const qcar_model *model, road_car *car);

/* h[r] = c_r (j w I - A)^-1 b for the ROAD_NROW rows, at w = omega_rad_s;
 * core_csolve's elimination with partial pivoting (a LAPACK call per
 * frequency would cost more than the solve).  QCAR_ENONFINITE when
 * j w I - A is singular (an undamped resonance). */
qcar_status road_car_tf(const road_car *car, double omega_rad_s, double complex h[ROAD_NROW]);

/* |W(j w)|^2 in real arithmetic (for the quadrature's inner loop); 1 for
 * QCAR_WEIGHT_NONE, NaN for w out of range or omega not finite.
 * road_wk_gain2 is Wk's. */
double road_weight_gain2(qcar_weighting w, double omega_rad_s);
/* The poles of weighting w (Wk ... Wf) and W's residues there: W(s) =
 * sum residue[i] / (s - pole[i]), the weightings being strictly proper
 * with simple poles.  Returns their count, qcar_weight_nstate(w); -1 for
 * QCAR_WEIGHT_NONE or w out of range. */
int road_weight_poles(qcar_weighting w, double complex *pole, double complex *residue);
double road_wk_gain2(double omega_rad_s);

/* wk_step.c: Wk stepped exactly for an input linear between samples, in
 * the real modal basis of its state matrix (states in pairs, one pair per
 * complex pole pair): x <- p0 .* x + p1 .* swap(x) + g0 u_prev + g1 u,
 * y = c x, swap exchanging the states of each pair.  off: the largest
 * entry of T^-1 phi T outside its blocks over the largest inside, the
 * rounding the form leaves out (at most ROAD_WK_STEP_OFF_MAX). */
typedef struct road_wk_step {
	double p0[QCAR_WK_NSTATE], p1[QCAR_WK_NSTATE];
	double g0[QCAR_WK_NSTATE], g1[QCAR_WK_NSTATE], c[QCAR_WK_NSTATE];
	double off;
} road_wk_step;
#define ROAD_WK_STEP_OFF_MAX 1e-12

/* The step at dt.  QCAR_EINVAL for NULL or dt not positive and finite,
 * QCAR_ENOMEM, QCAR_ELAPACK when LAPACK fails or the form would leave out
 * more than rounding. */
qcar_status road_wk_step_init(double dt, road_wk_step *f);
/* out[i] = y at input u[i * stride] for i < count, carrying the modal
 * state x and the previous input *u_prev from block to block; first: the
 * block starts the run (its row 0 is not stepped, x and *u_prev being
 * 0 there). */
void road_wk_step_run(const road_wk_step *f, double x[QCAR_WK_NSTATE], double *u_prev, int first,
                      size_t count, const double *u, size_t stride, double *restrict out);

/* rms of the six metrics from the variances of the ROAD_NOUT signals (m
 * the vehicle).  QCAR_ENONFINITE
 * when a result is not finite. */
qcar_status road_metrics_from_variances(const qcar_vehicle *v, const double var[ROAD_NOUT],
                                        double rms[QCAR_ROAD_METRIC_COUNT]);

/* What both Lyapunov routes check and build first: QCAR_EINVAL for NULL
 * model, road or rms or a road whose velocity is not white, QCAR_ERANGE
 * for a road qcar_road_check refuses, road_car_build's status; *w the
 * two-sided intensity of the white road velocity, m^2/s. */
qcar_status road_lyapunov_setup(const qcar_model *model, const qcar_road *road,
                                const double *rms, road_car *car, double *w);

/* Welch's estimate a segment at a time (qcar_road_welch's arithmetic, for
 * the simulation, which streams its signals): road_welch_add adds the
 * periodogram |X_k|^2 of the segment whose halves are first[0 .. L/2-1]
 * and second[0 .. L/2-1], Hann-windowed, to sum[k - 1], k = 1 .. L/2; road_welch_finish scales the sums of
 * count segments to the one-sided PSD.  road_welch_init: QCAR_EINVAL for
 * an odd or too small segment, QCAR_ENOMEM, QCAR_EFFTW (*w then needs no
 * freeing); road_welch_free releases what init took. */
typedef struct road_welch {
	size_t segment;
	double *window, w2, *in;
	double _Complex *out;
	core_fftw_plan *plan;
} road_welch;

qcar_status road_welch_init(road_welch *w, size_t segment);
void road_welch_add(road_welch *w, const double *first, const double *second, double *sum);
void road_welch_finish(const road_welch *w, double dt_s, size_t count, double *sum);
void road_welch_free(road_welch *w);

/* Exponents of the power laws of the response PSD of each signal on the
 * road velocity, (PSD of q') x |H|^2: ~ f^beta as f -> 0 and ~ f^-gamma as
 * f -> infinity, for C > 0 (doc/theory-road.md). */
double road_psd_beta(int out, double waviness);
double road_psd_gamma(int out, double waviness);

/* quadrature.c: Gauss-Kronrod 7-15 on [-1, 1] (QUADPACK qk15), the
 * abscissae of K15 (the odd ones, 1, 3, 5, 7, are G7's), K15's weights
 * and G7's; shared by both quadratures. */
extern const double road_gk15_x[8], road_gk15_wk[8], road_gk15_wg[4];

/* Cuts on each side of a lightly damped resonance, per mode and side. */
enum { ROAD_MODE_CUTS = 26 };

/* Cuts at w (1 -+ s) for s = zeta, 4 zeta, 16 zeta, ... below 1/2 (s at
 * least 4 eps) around a lightly damped resonance at w (rad/s) of damping
 * ratio zeta, into out (at most 2 ROAD_MODE_CUTS); *zeta_min takes the
 * smaller of itself and zeta.  The peak of a mode with zeta = 1e-9 is
 * 1e-9 wide on the log scale the spans bisect; cut there, the bisection
 * starts at its width.  Returns the count; 0 for a zeta or w not finite
 * and > 0. */
int road_resonance_cuts(double w, double zeta, double *out, double *zeta_min);

/* W(s) of weighting w at a complex s (the sections of weight.c); 1 for
 * QCAR_WEIGHT_NONE, NaN for w out of range. */
double complex road_weight_eval_s(qcar_weighting w, double complex s);

/* ride_coherence.c: e^a K_nu(a), the modified Bessel function of the
 * second kind of real order nu scaled, for a > 0 finite (NaN otherwise),
 * by the trapezoid rule on int_0^inf exp(-a (cosh t - 1)) cosh(nu t) dt. */
double road_bessel_k_scaled(double nu, double a);
/* The isotropic coherence at a = 2 pi n dy >= 0, order nu = w / 2 in
 * (0, 5/2): *rho and *one_minus = 1 - rho, each to about 1e-19 absolute
 * (1 - rho without the cancellation of the subtraction as a -> 0). */
void road_coherence_iso(double nu, double a, double *rho, double *one_minus);
/* The same rho continued to a complex a with Re a >= 14 (where the ray of
 * the quadrature meets it), by the asymptotic series of K_nu: within
 * about e^(-2 |a|) of itself, 1e-12 at a = 14. */
double complex road_coherence_iso_large(double nu, double complex a);

#endif
