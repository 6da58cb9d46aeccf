/* road_private.h - what the files of src/road/ share: the car written for
 * the road (relative states, road velocity in), its transfer functions,
 * and the step from the variances of the four base signals to the six
 * metrics.  The sweep of a ride model, a later stage, uses one thing of
 * it: the judgement of an output's static gains (road_ride_static_gains). */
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
/* The lanes of a road_v4d swapped in pairs: (x1, x0, x3, x2). */
#if defined(__clang__)
#define ROAD_SWAP_PAIRS(v) __builtin_shufflevector((v), (v), 1, 0, 3, 2)
#else
#define ROAD_SWAP_PAIRS(v) __builtin_shuffle((v), (road_v4i){ 1, 0, 3, 2 })
#endif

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

/* The second-order sections of weighting w, H(s) = (n2 s^2 + n1 s + n0) /
 * (s^2 + a1 s + a0), in the order the signal passes them, computed in long
 * double from the constants of ISO 2631-1 (the double sections of the
 * realisation and the gains, rounded in fewer places): returns their
 * count, 0 for a w without sections (QCAR_WEIGHT_NONE, unknown). */
typedef struct road_section_ld {
	long double n2, n1, n0, a1, a0;
} road_section_ld;
int road_weight_sections_ld(qcar_weighting w, road_section_ld s[QCAR_WEIGHT_MAX_NSTATE / 2]);

/* wk_step.c: Wk (or any weighting of qcar_weight_state_space) stepped
 * exactly for an input linear between samples, in the real modal basis of
 * its state matrix (states in pairs, one pair per complex pole pair):
 * x <- p0 .* x + p1 .* swap(x) + g0 u_prev + g1 u, y = c x, swap
 * exchanging the states of each pair; a weighting of 6 states has the last
 * pair's coefficients 0.  off: the largest entry of T^-1 phi T outside its
 * blocks over the largest inside, the rounding the form leaves out (at
 * most ROAD_WK_STEP_OFF_MAX). */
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
/* The same for weighting w (QCAR_EINVAL for QCAR_WEIGHT_NONE or out of
 * range); road_wk_step_init is w = QCAR_WEIGHT_WK. */
qcar_status road_weight_step_init(qcar_weighting w, double dt, road_wk_step *f);
/* out[i] = y at input u[i * stride] for i < count, carrying the modal
 * state x and the previous input *u_prev from block to block; first: the
 * block starts the run (its row 0 is not stepped, x and *u_prev being
 * 0 there). */
void road_wk_step_run(const road_wk_step *f, double x[QCAR_WK_NSTATE], double *u_prev, int first,
                      size_t count, const double *u, size_t stride, double *restrict out);

/* Four steps run side by side, filter l of f[l] on u[l] into out[l]
 * (each with its state x[l] and previous input u_prev[l]): the outputs of
 * road_wk_step_run on each, bit for bit; the four may share an input and
 * repeat a filter (fewer than four to run: repeat one). */
void road_wk_step_run4(const road_wk_step *const f[4], double x[4][QCAR_WK_NSTATE],
                       double u_prev[4], int first, size_t count, const double *const u[4],
                       size_t stride, double *restrict const out[4]);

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

/* simulate.c: the parts of route 3 that the simulation of any ride model
 * (ride_sim.c) shares with the quarter car's.
 *
 * road_sim_check_record: the record of options, refused with err naming
 * "duration" or "dt" (QCAR_EINVAL, QCAR_ERANGE) as qcar_road_sim_check
 * does; else its *samples and the synthesis's *n_fft.
 * road_sim_check_band: QCAR_ERANGE (field "band") when the road's band
 * lies wholly outside the synthesised f_lo .. f_hi of n_fft at dt.
 * road_sim_check_step: QCAR_ERANGE (field "dt", the message giving the
 * largest step allowed) when fn_hz, the fastest oscillatory mode, lies
 * above QCAR_ROAD_SIM_NYQUIST_FRACTION of the Nyquist frequency. */
qcar_status road_sim_check_record(const qcar_road_sim_options *options, size_t *samples,
                                  size_t *n_fft, qcar_error *err);
qcar_status road_sim_check_band(const qcar_road *road, double dt, size_t n_fft, qcar_error *err);
qcar_status road_sim_check_step(double dt, double fn_hz, qcar_error *err);
/* The smallest even 2^a 3^b 5^c 7^d >= n: sizes FFTW is fast at. */
size_t road_sim_fft_size(size_t n);
/* The half spectrum spec[0 .. n_fft/2] of the realisation of road at dt
 * from seed (route 3 of road.h): spec[j] = A_j e^(i phi_j) / 2, 0 at j = 0,
 * n_fft/2 and outside the band, phi_j from the j-th SplitMix64 draw of
 * seed; core_fftw_c2r_split of it is the road. */
void road_sim_spectrum(const qcar_road *road, double dt, size_t n_fft, uint64_t seed,
                       double _Complex *spec);
/* Welch's segment for a record of that many samples at dt: the power of
 * two nearest QCAR_ROAD_WELCH_SEGMENT_S (on a log scale), at most a
 * quarter of the record, so that seven half-overlapping segments at least
 * are averaged. */
size_t road_sim_welch_segment(double dt, size_t record);

/* ride_synth.c: the road of a ride model's simulation.  The contacts'
 * profiles: one per track (in the order of the tracks' first contacts),
 * one for all when the tracks are identical; each at the mean lateral
 * place y_m of its contacts, which sets the distance the coherence of two
 * profiles is taken at. */
#define ROAD_MAX_TRACKS 3
typedef struct road_tracks {
	int n;                              /* profiles */
	int of[QCAR_RIDE_MAX_CONTACT];      /* the profile of each contact */
	double y_m[ROAD_MAX_TRACKS];
} road_tracks;
void road_tracks_of(const qcar_ride *model, qcar_coherence coherence, road_tracks *t);
/* rho[i] = qcar_road_coherence(coherence, waviness, n_i, dy_m) on the
 * grid n_i = n0 + i step, or n0 e^(i step) when geometric (i < count,
 * n0 > 0), to rounding: exactly at Chebyshev nodes of blocks of the grid,
 * interpolated between them and checked (ride_synth.c). */
void road_coherence_grid(qcar_coherence coherence, double waviness, double dy_m, double n0,
                         double step, int geometric, size_t count, double *rho);
/* A coherence below this is taken as 0 where the isotropic coherence has
 * fallen below it for good (its terms then lie under the rounding of the
 * profile's own amplitude). */
#define ROAD_RHO_NEGLIGIBLE 0x1p-64
/* The seed of profile p's phases: the options' seed for p = 0 (a one-track
 * model's road is the quarter car's, bit for bit), else SplitMix64's
 * output 2^40 + p of that seed, past every bin's draw. */
static inline uint64_t road_track_seed(uint64_t seed, int p)
{
	return p == 0 ? seed : core_splitmix_output(seed, ((uint64_t)1 << 40) + (uint64_t)p);
}
/* r[c][0 .. n_fft-1], the road at contact c, delayed by tau[c] (s), for
 * every contact, and rate[c][...] its time derivative where want_rate[c]
 * (else NULL): arrays the function allocates, of road_ride_array_bytes
 * each (core_fftw_alloc_huge), which the caller frees with
 * core_fftw_free_huge.  QCAR_ENOMEM, QCAR_EFFTW (then nothing to free). */
qcar_status road_ride_synthesise(const qcar_ride *model, const qcar_road *road,
                                 qcar_coherence coherence, const road_tracks *t,
                                 const double *tau, double dt, size_t n_fft, uint64_t seed,
                                 const int *want_rate, double **r, double **rate);
/* The bytes of each: a half spectrum of n_fft, n_fft + 2 doubles. */
static inline size_t road_ride_array_bytes(size_t n_fft)
{
	return (n_fft / 2 + 1) * sizeof(double _Complex);
}

/* ride_sim.c: whether the model's step at dt is taken in the real modal
 * form of A (*modal 1) or dense (0: a defective or badly conditioned A).
 * Statuses of the discretisation. */
qcar_status road_ride_step_form(const qcar_ride *model, double dt, int *modal);
/* A row whose exact variance over the band is at most this
 * many DBL_EPSILON of what its contacts give each on its own (their
 * responses' squares summed) is cancelled to rounding (the roll of a
 * car symmetric left and right on identical tracks): its expected error
 * is taken as 0, and so its z. */
#define ROAD_SIM_CANCELLED 1e4

/* welch.c: Welch's estimate of several signals streamed a block at a
 * time (road_welch_add's arithmetic, the segments of qcar_road_welch): each
 * signal passes through a buffer of one segment in two halves; when both
 * are full the segment's periodogram is added to sum[i] (segment / 2
 * values, the caller's, zeroed), and the newer half becomes the first of
 * the next segment.  road_welch_stream_push takes count samples of each
 * signal, sample k of signal i at sig[i][k * stride[i]].  init:
 * QCAR_EINVAL, QCAR_ENOMEM, QCAR_EFFTW (nothing to free then). */
typedef struct road_welch_stream {
	road_welch welch;
	size_t nsig, fill, older, segments;
	double *buf;                        /* nsig segments */
	double **sum;
} road_welch_stream;
qcar_status road_welch_stream_init(road_welch_stream *s, size_t segment, size_t nsig,
                                   double **sum);
void road_welch_stream_push(road_welch_stream *s, size_t count, const double *const *sig,
                            const size_t *stride);
/* The sums to one-sided PSDs at dt. */
void road_welch_stream_finish(road_welch_stream *s, double dt_s);
void road_welch_stream_free(road_welch_stream *s);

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

/* ride_road.c: what the static gains step[c] of an output leave of its
 * exact RMS (step[c] the residue at s = 0 of its response to contact c's
 * road velocity, tau[c] the contact's delay in s; a sum within 1e4 eps
 * of scale, the output's own, is the zero the statics make it): INFINITY
 * when the sum over the contacts coherent with some contact does not
 * vanish (the random walk of the road's height shows), NaN when only the
 * sum over those that also meet the road at its instant does not (road
 * increments across a delay: not the Lyapunov route's), else 0 (the modal
 * sums decide).  The sweep of a ride model judges by it too
 * (src/sweep/ride_modal.c), as qcar_ride_road_lyapunov does. */
double road_ride_static_gains(const qcar_ride *m, const double *step, const double *tau,
                              qcar_coherence coh, double scale);

/* ride_rows.c: the low-frequency expansion of a ride model's response to
 * each contact's road, H(s) = y0 + s y1 + ..., from the statics (no
 * eigenvectors: exact to rounding however stiff a mode is).
 * road_ride_taylor fills q0 = K^-1 K_r and q1 = K^-1 (C_r - C q0), ndof x
 * ncontact column-major (0 when K is singular); road_ride_output_taylor
 * gives output o's y0[c], y1[c] and (when not NULL) the sums of the
 * magnitudes of their terms, the scale a zero is judged against. */
int road_ride_taylor(const qcar_ride *model, double *q0, double *q1);
/* K = L L^T (K is positive definite: the assembly solved with it), L
 * lower, row-major ndof x ndof; 0 when a pivot is not positive.
 * road_ride_cholesky_solve: x <- K^-1 x with those factors.  The sweep's
 * statics take them too. */
int road_ride_cholesky(const qcar_ride *model, double *l);
void road_ride_cholesky_solve(int n, const double *l, double *x);
void road_ride_output_taylor(const qcar_ride *model, const double *q0, const double *q1, int o,
                             double *y0, double *y1, double *s0, double *s1);

#endif
