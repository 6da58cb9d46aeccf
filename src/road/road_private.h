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
double road_wk_gain2(double omega_rad_s);

/* The second-order sections of weighting w, H(s) = (n2 s^2 + n1 s + n0) /
 * (s^2 + a1 s + a0), in the order the signal passes them, computed in long
 * double from the constants of ISO 2631-1 (the double sections of the
 * realisation and the gains, rounded in fewer places): returns their
 * count, 0 for a w without sections (QCAR_WEIGHT_NONE, unknown). */
typedef struct road_section_ld {
	long double n2, n1, n0, a1, a0;
} road_section_ld;
int road_weight_sections_ld(qcar_weighting w, road_section_ld s[QCAR_WEIGHT_MAX_NSTATE / 2]);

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
 * for a road qcar_road_check refuses, road_car_build's status (car NULL:
 * no car built, QCAR_ENONFINITE for C = 0 alone); *w the two-sided
 * intensity of the white road velocity, m^2/s. */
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

#endif
