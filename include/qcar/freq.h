/* qcar/freq.h - frequency response of the quarter-car: the transfer function
 * H(j 2 pi f) from the road displacement q to each output signal, by the
 * hand-derived closed form and, independently, by the state-space model;
 * magnitude, unwrapped phase, and resonance peaks refined beyond the grid.
 *
 * Units: frequencies in Hz.  H is the output per metre of road: m/m for
 * wheel, body, travel and tire; (m/s)/m = 1/s for the velocities; 1/s^2 for
 * the accelerations.  Every function is reentrant and allocates nothing,
 * except qcar_freq_ss_plan_alloc.  The closed form and the phase take the
 * model of qcar_model_init; the closed form reads only its vehicle (the
 * parameters), never its matrices, which keeps it independent of the
 * state-space path it cross-checks.  The phase takes the poles from a
 * qcar_modes of the same model, computed once by the caller.
 * Theory (transfer functions, unwrapping, peak refinement):
 * doc/theory-freq.md. */
#ifndef QCAR_FREQ_H
#define QCAR_FREQ_H

#include <complex.h>
#include <stddef.h>

#include "core.h"
#include "model.h"
#include "modes.h"
#include "ride.h"

/* n frequencies log-spaced from fmin_hz to fmax_hz into f_hz[0..n):
 * f_i = fmin (fmax/fmin)^(i/(n-1)); f_hz[0] = fmin_hz and f_hz[n-1] = fmax_hz
 * exactly, strictly increasing.  QCAR_EINVAL if f_hz is NULL; QCAR_ERANGE
 * unless 0 < fmin_hz < fmax_hz, both finite, and n >= 2. */
QCAR_API qcar_status qcar_freq_grid_log(double fmin_hz, double fmax_hz, size_t n,
                                        double *f_hz);

/* Closed form H(j 2 pi f) of signal sig per unit road displacement, for n
 * frequencies: h[i] = N_sig(s) / Delta(s) at s = j 2 pi f_hz[i], with the
 * hand-derived rational functions of doc/theory-freq.md (Delta the
 * characteristic polynomial of qcar_model_charpoly) of model->vehicle.
 * Any finite frequency, negative ones giving the conjugate.  f_hz and h
 * may be NULL when n is 0.  Errors: QCAR_EINVAL (NULL argument, sig out of
 * range), the status of qcar_vehicle_validate(&model->vehicle),
 * QCAR_ERANGE (a frequency not finite), QCAR_ENONFINITE (a result
 * overflowed, or f is a pole of an undamped vehicle); h is unspecified
 * after a failure. */
QCAR_API qcar_status qcar_freq_closed(const qcar_model *model, qcar_signal sig,
                                      const double *f_hz, size_t n, double complex *h);

/* The state-space path, C (sI - A)^-1 B + D, prepared once: A is balanced
 * by a diagonal similarity S (LAPACK dgebal) and reduced to upper Hessenberg
 * form H = Q^T S^-1 A S Q (dgehrd/dorghr), B and the output rows are
 * transformed with it (x = S Q x~), so that each frequency costs one O(n^2)
 * Hessenberg solve shared by every output asked for.  Opaque; read-only
 * once made, so one plan may serve several threads.
 *
 *     qcar_freq_ss_plan *plan;
 *     if (qcar_freq_ss_plan_alloc(&model, &plan) == QCAR_OK) {
 *         qcar_freq_ss_eval(plan, sig, n_sig, f_hz, n, h);
 *         qcar_freq_ss_plan_free(plan);
 *     } */
typedef struct qcar_freq_ss_plan qcar_freq_ss_plan;

/* Makes the plan of model (qcar_model_init) into *plan, NULL on failure.
 * Errors: QCAR_EINVAL (NULL argument), QCAR_ENONFINITE (A not finite),
 * QCAR_ELAPACK (the reduction failed), QCAR_ENOMEM. */
QCAR_API qcar_status qcar_freq_ss_plan_alloc(const qcar_model *model, qcar_freq_ss_plan **plan);
/* NULL is a no-op. */
QCAR_API void qcar_freq_ss_plan_free(qcar_freq_ss_plan *plan);

/* The diagonal of the balancing similarity S into scale[0..QCAR_NSTATE),
 * in the order of the state vector: the plan solves for x_b = S^-1 x, so a
 * backward-stable solve errs by about eps |S^-1 x| times the condition of
 * j w I - S^-1 A S (the scale qcar bode judges its cross-check by,
 * doc/theory-freq.md).  QCAR_EINVAL on NULL. */
QCAR_API qcar_status qcar_freq_ss_plan_scale(const qcar_freq_ss_plan *plan,
                                             double scale[QCAR_NSTATE]);

/* H of each of the n_sig signals sig[0..n_sig) at the n frequencies f_hz:
 * h[k * n + i] is signal sig[k] at f_hz[i] (one block of n per signal).
 * Pivoting is partial, between the two rows each elimination step touches.
 * Errors: QCAR_EINVAL (NULL argument with n, n_sig > 0; a signal out of
 * range), QCAR_ERANGE (a frequency not finite), QCAR_ENONFINITE (sI - A
 * singular at some f, i.e. f is a pole of an undamped vehicle, or overflow);
 * h is unspecified after a failure. */
QCAR_API qcar_status qcar_freq_ss_eval(const qcar_freq_ss_plan *plan, const qcar_signal *sig,
                                       size_t n_sig, const double *f_hz, size_t n,
                                       double complex *h);

/* State space C (sI - A)^-1 B + D with the contract of qcar_freq_closed:
 * makes a plan on the stack (about a microsecond, no allocation), then
 * qcar_freq_ss_eval for the one signal.  For many calls on one model,
 * keep a plan instead.  Errors: those of qcar_freq_closed, QCAR_ELAPACK. */
QCAR_API qcar_status qcar_freq_ss(const qcar_model *model, qcar_signal sig,
                                  const double *f_hz, size_t n, double complex *h);

/* Unwrapped phase, in degrees, of h[i] = H_sig(j 2 pi f_hz[i]) as returned
 * by qcar_freq_closed or qcar_freq_ss_eval: the value of carg(h[i]) plus the
 * multiple of 360 nearest to the analytic phase trend
 *     phi0 + sum over zeros z of arg(jw - z) - sum over poles p of arg(jw - p)
 * (each term continuous for a stable root; doc/theory-freq.md).  The zeros
 * come by formula from model->vehicle, the poles from modes, which must be
 * qcar_modes_compute of the same model: no eigen-solver runs here, however
 * many calls.  The result is continuous in f whatever the spacing or order
 * of f_hz, starts at low frequency at 0 for displacement ratios (body,
 * wheel, travel, tire), +90 for velocities and +180 for accelerations, and
 * is odd in f.  At a frequency where h[i] is 0 the trend itself is
 * returned.  Errors: QCAR_EINVAL (NULL argument), vehicle errors,
 * QCAR_ERANGE (f not finite). */
QCAR_API qcar_status qcar_freq_phase(const qcar_model *model, const qcar_modes *modes,
                                     qcar_signal sig, const double *f_hz, size_t n,
                                     const double complex *h, double *phase_deg);

/* Bode data of signal sig by the closed form: |H| into mag, 20 log10 |H|
 * into db, unwrapped phase (qcar_freq_phase, with the poles of modes) into
 * phase_deg, each n long; any of the three may be NULL, and modes may be
 * NULL when phase_deg is.  Errors: those of qcar_freq_closed and
 * qcar_freq_phase; QCAR_ENONFINITE also when |H| is 0 and db is asked. */
QCAR_API qcar_status qcar_freq_bode(const qcar_model *model, const qcar_modes *modes,
                                    qcar_signal sig, const double *f_hz, size_t n, double *mag,
                                    double *db, double *phase_deg);

/* Relative tolerance in frequency to which peaks and half-power points are
 * located (a bound on the final bracket; the result is typically at
 * rounding level). */
#define QCAR_FREQ_PEAK_RTOL 1e-9
/* No transfer function of the model has more local maxima than this. */
#define QCAR_FREQ_MAX_PEAKS 4

/* One local maximum of |H| of one signal. */
typedef struct qcar_peak {
	double f_hz;          /* where d|H|/df = 0 */
	double f_rel_err;     /* bound on the relative error of f_hz (final bracket) */
	double gain;          /* |H| there; INFINITY when unbounded */
	int unbounded;        /* 1 for an undamped vehicle (C = 0): |H| -> infinity at f_hz */
	int has_lo, has_hi;   /* half-power point found below / above f_hz */
	double f_lo_hz, f_hi_hz;  /* where |H| = gain / sqrt(2); NAN when absent */
	double bandwidth_hz;  /* f_hi_hz - f_lo_hz; NAN unless both exist */
	double zeta_hp;       /* bandwidth_hz / (2 f_hz), the half-power damping estimate */
} qcar_peak;

/* Every local maximum of |H_sig(j 2 pi f)| with fmin_hz < f < fmax_hz, in
 * ascending frequency.  The sign of d|H|^2/d(w^2), an exact polynomial
 * expression, is scanned on grid_points log-spaced frequencies together with
 * the undamped natural frequencies and the antiresonances, so no peak is lost
 * to a coarse grid however light the damping; each change from rising to
 * falling is refined by Brent's method on that derivative to
 * QCAR_FREQ_PEAK_RTOL.  Half-power points are sought outward from each
 * bounded peak, up to a valley of |H| or a factor 100 in frequency, and
 * refined the same way; they may lie outside [fmin_hz, fmax_hz].
 * For C = 0 the peaks sit at the undamped natural frequencies with
 * unbounded = 1, gain = INFINITY and no half-power points.
 * At most max_peaks are stored into peaks; *n_peaks receives the number
 * found (which may exceed max_peaks; QCAR_FREQ_MAX_PEAKS always suffices).
 * Errors: QCAR_EINVAL (NULL pointer, sig out of range, peaks NULL with
 * max_peaks > 0), vehicle errors, QCAR_ERANGE (the grid as for
 * qcar_freq_grid_log), QCAR_ENOCONVERGE (a refinement failed),
 * QCAR_ENONFINITE (|H|^2 overflowed: frequencies above about 1e16 Hz). */
QCAR_API qcar_status qcar_freq_peaks(const qcar_vehicle *vehicle, qcar_signal sig,
                                     double fmin_hz, double fmax_hz, size_t grid_points,
                                     qcar_peak *peaks, size_t max_peaks, size_t *n_peaks);

/* ---- frequency response of any ride model (include/qcar/ride.h) ----
 * h holds H[o * ncontact + c], the response of output o to the road at
 * contact c alone, at j w = j 2 pi f_hz.  Two independent routes:
 *   closed form: (cq + j w cv - w^2 ca) (K - w^2 M + j w C)^-1
 *                (K_r + j w C_r) + dr + j w dv   (one complex LU);
 *   modal form:  sc V (j w I - Lambda)^-1 V^-1 B + sd + j w se, with A =
 *                V Lambda V^-1 computed once (qcar_ride_freq_alloc), so a
 *                frequency costs O(noutput ncontact nstate).
 * doc/theory-models.md. */
QCAR_API qcar_status qcar_ride_freq_closed(const qcar_ride *model, double f_hz,
                                           double complex *h);

typedef struct qcar_ride_freq qcar_ride_freq;
/* The eigendecomposition of an assembled model's A.  QCAR_EINVAL,
 * QCAR_ENOMEM, QCAR_ELAPACK (also when V is singular or its condition
 * ||V||_1 ||V^-1||_1 exceeds QCAR_RIDE_FREQ_COND_MAX: A defective, or so
 * nearly that the modal form would keep fewer than 6 digits). */
#define QCAR_RIDE_FREQ_COND_MAX 1e10
QCAR_API qcar_status qcar_ride_freq_alloc(const qcar_ride *model, qcar_ride_freq **out);
QCAR_API void qcar_ride_freq_free(qcar_ride_freq *fr);
/* The modal form at f_hz.  Reentrant on one fr. */
QCAR_API qcar_status qcar_ride_freq_eval(const qcar_ride_freq *fr, double f_hz,
                                         double complex *h);

/* The modal form's parts, owned by fr: the poles lambda[j] (nstate), sc V
 * as cv[o * nstate + j] and V^-1 B as wb[j + c * nstate]. */
QCAR_API void qcar_ride_freq_modal(const qcar_ride_freq *fr, const double complex **lambda,
                                   const double complex **cv, const double complex **wb);

/* The whole road: each contact delayed by tau[c] (qcar_ride_delays):
 * out[o] = sum_c h[o * nc + c] e^{-j w tau_c}; with only >= 0, the one
 * contact alone. */
QCAR_API void qcar_ride_freq_combine(const qcar_ride *model, double f_hz, const double *tau,
                                     int only, const double complex *h, double complex *out);

/* Unwrapped phase in degrees of h[0 .. n-1] (consecutive frequencies):
 * continuous, the first value in (-180, 180]. */
QCAR_API void qcar_phase_unwrap_deg(const double complex *h, size_t n, size_t stride,
                                    double *phase_deg);

#endif
