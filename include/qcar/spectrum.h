/* qcar/spectrum.h - spectra of sampled responses (through FFTW), the
 * analytic spectrum of the rectangular road pulse, masking of the bins
 * where the pulse has no energy, the empirical transmissibility, and the
 * modes identified from it.  Theory, scaling and choices:
 * doc/theory-spectrum.md.
 *
 * Scaling, everywhere: the estimate of the continuous Fourier transform
 *
 *     X(f) = integral x(t) exp(-j 2 pi f t) dt       (m s for x in m)
 *
 * from samples x[n] = x(n dt), n = 0 .. N-1 (t = 0 is sample 0), is
 *
 *     X_k = dt * sum_n x[n] exp(-j 2 pi k n / Nfft),   f_k = k / (Nfft dt),
 *
 * one-sided: k = 0 .. Nfft/2 (Nfft/2 + 1 bins), Nfft >= N with zeros
 * appended (zero padding). */
#ifndef QCAR_SPECTRUM_H
#define QCAR_SPECTRUM_H

#include <complex.h>
#include <stddef.h>

#include "core.h"
#include "model.h"
#include "modes.h"
#include "time.h"

typedef enum qcar_window {
	QCAR_WINDOW_NONE = 0,   /* rectangular: the record as it is */
	QCAR_WINDOW_HANN,       /* w[n] = (1 - cos(2 pi n / (N-1))) / 2, gain-corrected */
	QCAR_WINDOW_COUNT
} qcar_window;

/* "none", "hann"; NULL when out of range. */
QCAR_API const char *qcar_window_name(qcar_window window);
/* Looks name up among the names above; QCAR_EINVAL if unknown or NULL. */
QCAR_API qcar_status qcar_window_from_name(const char *name, qcar_window *window);

/* Flag of qcar_spectrum_alloc: plan with FFTW_MEASURE (slower to make,
 * faster to run, may pick a different algorithm from run to run, so the
 * last bits of the output may differ between runs) instead of the default
 * FFTW_ESTIMATE (deterministic: same input, same bits). */
#define QCAR_SPECTRUM_MEASURE 1u

/* Largest transform length accepted (FFTW takes an int). */
#define QCAR_SPECTRUM_MAX_LENGTH ((size_t)1 << 30)

/* A planned spectrum of records of n_samples samples, transformed at
 * length n_fft: plan once, execute on many records, free.  Owns its
 * aligned buffers; the FFTW plan is made once per n_fft and planner and
 * shared by the spectra of that length alive at the time (a windowed and
 * a plain one, say), freed with the last.  Making and freeing one is not
 * thread-safe (FFTW's planner is global to the process); executing
 * distinct objects from distinct threads is. */
typedef struct qcar_spectrum qcar_spectrum;

/* Makes *out for records of n_samples >= 1 samples dt_s > 0 s apart,
 * transformed at n_fft >= n_samples (n_fft - n_samples zeros appended),
 * with the given window applied to the n_samples samples before padding.
 * flags: 0 or QCAR_SPECTRUM_MEASURE.  QCAR_EINVAL for a NULL out, a zero
 * size, n_fft < n_samples, dt not finite and > 0, an unknown window or
 * flag; QCAR_ERANGE for n_fft > QCAR_SPECTRUM_MAX_LENGTH; QCAR_ENOMEM;
 * QCAR_EFFTW.  *out is NULL on failure. */
QCAR_API qcar_status qcar_spectrum_alloc(size_t n_samples, size_t n_fft, double dt_s,
                                         qcar_window window, unsigned flags,
                                         qcar_spectrum **out);
/* NULL is a no-op. */
QCAR_API void qcar_spectrum_free(qcar_spectrum *sp);

/* Number of one-sided bins, n_fft / 2 + 1; 0 for NULL. */
QCAR_API size_t qcar_spectrum_bins(const qcar_spectrum *sp);
/* Bin spacing 1 / (n_fft dt), Hz; 0 for NULL. */
QCAR_API double qcar_spectrum_df_hz(const qcar_spectrum *sp);

/* f_hz[k] = k / (n_fft dt) for the qcar_spectrum_bins(sp) bins.
 * QCAR_EINVAL on NULL. */
QCAR_API qcar_status qcar_spectrum_frequencies(const qcar_spectrum *sp, double *f_hz);

/* X[k] = dt * sum_n g w[n] x[n] exp(-j 2 pi k n / n_fft) for the
 * qcar_spectrum_bins(sp) bins, x the n_samples samples; w the window and
 * g = N / sum_n w[n] its coherent-gain correction (w = g = 1 for none).
 * x is not modified; X is caller-owned.  Does not allocate.  With no
 * window and n_fft = n_samples, arrays with the SIMD alignment of FFTW's
 * own buffers are transformed without a copy; others are copied into
 * them first (the result is the same).  QCAR_EINVAL on NULL. */
QCAR_API qcar_status qcar_spectrum_execute(qcar_spectrum *sp, const double *x,
                                           double complex *X);

/* The Fourier transform of the rectangular pulse q(t) = amplitude for
 * start_s <= t < start_s + width_s, 0 elsewhere:
 *
 *     Q(f) = A (exp(-j 2 pi f t0) - exp(-j 2 pi f (t0 + w))) / (j 2 pi f)
 *          = A w sinc(f w) exp(-j 2 pi f (t0 + w/2)),  Q(0) = A w,
 *
 * sinc(x) = sin(pi x) / (pi x), evaluated in the second form, which has no
 * cancellation near f = 0.  q[i] = Q(f_hz[i]) for i < n, m s for A in m.
 * QCAR_EINVAL for NULL arrays with n > 0, amplitude or start not finite,
 * width not finite and > 0, or an f_hz[i] not finite. */
QCAR_API qcar_status qcar_spectrum_pulse(double amplitude, double start_s, double width_s,
                                         const double *f_hz, size_t n, double complex *q);

/* Masks the bins where the excitation is too weak to divide by:
 * masked[k] = 1 when |q[k]| < fraction * max_k |q[k]|, else 0, for k < n.
 * n_masked (may be NULL) receives the count.  fraction in [0, 1].
 * QCAR_EINVAL for NULL arrays, n = 0 or fraction outside [0, 1]. */
QCAR_API qcar_status qcar_spectrum_mask(const double complex *q, size_t n, double fraction,
                                        unsigned char *masked, size_t *n_masked);

/* Empirical transmissibility h[k] = y[k] / q[k] on the bins with
 * masked[k] == 0; h[k] = 0 on masked bins (no meaning: check the mask).
 * QCAR_EINVAL for NULL arrays or n = 0; QCAR_ENONFINITE when an unmasked
 * ratio is not finite (q[k] = 0 not masked); h is then incomplete. */
QCAR_API qcar_status qcar_spectrum_transmissibility(const double complex *y,
                                                    const double complex *q,
                                                    const unsigned char *masked, size_t n,
                                                    double complex *h);

/* Largest relative difference of magnitudes, | |x[k]| - |ref[k]| | / |ref[k]|,
 * over the bins k < n with f_hz[k] <= f_max_hz, masked[k] == 0 (masked may
 * be NULL: none) and ref[k] != 0. */
typedef struct qcar_spectrum_error {
	double max_rel;      /* 0 when no bin was compared */
	double f_at_max_hz;  /* frequency of that bin */
	size_t bin_at_max;
	size_t n_compared;   /* bins compared */
} qcar_spectrum_error;

/* QCAR_EINVAL for NULL x, ref, f_hz or err, or f_max_hz NaN. */
QCAR_API qcar_status qcar_spectrum_compare(const double complex *x, const double complex *ref,
                                           const double *f_hz, const unsigned char *masked,
                                           size_t n, double f_max_hz, qcar_spectrum_error *err);

/* How far a response has decayed by the end of its record, and the size
 * of the transform of what the record misses.  tail_estimate assumes the
 * envelope decays after the record like exp(-t / tau_s), tau_s the slowest
 * time constant of the system (the largest qcar_pole.tau_s):
 *
 *     | integral_T^inf y(t) exp(-j 2 pi f t) dt | <~ end_peak * tau_s.
 *
 * truncation compares it with the transform's natural scale: it is
 * tail_estimate / (dt sum |y[n]|), the relative error truncation can bring
 * to the spectrum where it is largest.  Compare it with a tolerance such
 * as QCAR_TRUNCATION_TOL. */
typedef struct qcar_decay {
	double peak;           /* max |y[n]| over the record, signal units */
	double end_peak;       /* max |y[n]| over its last end_fraction */
	double end_ratio;      /* end_peak / peak, 0 for a zero signal */
	double tail_estimate;  /* end_peak * tau_s, signal units x s */
	double truncation;     /* tail_estimate / (dt sum |y|), 0 for a zero signal */
} qcar_decay;

/* The tolerance qcar fft flags a record with: truncation above 1 % means
 * the record is too short to be read as the response's spectrum. */
#define QCAR_TRUNCATION_TOL 1e-2
/* The part of the record whose peak is end_peak in qcar fft. */
#define QCAR_DECAY_END_FRACTION 0.1

/* Decay of the n samples y, dt_s apart.  end_fraction in (0, 1] (at least
 * one sample is used), tau_s finite and >= 0.  QCAR_EINVAL for NULL
 * pointers, n = 0, dt not finite and > 0, or the ranges above. */
QCAR_API qcar_status qcar_spectrum_decay(const double *y, size_t n, double dt_s,
                                         double end_fraction, double tau_s, qcar_decay *out);

/* What limits the agreement between the spectrum of a record and the
 * analytic one.  For a record y[k] = y(k dt), k = 0 .. N-1, of the
 * zero-order-hold discretisation dm driven from rest by the sampled input
 * q[k], with q = 0 from sample N-1 on (the input ends inside the record),
 * the record's spectrum is exactly, with z = exp(j 2 pi f dt),
 *
 *     dt DFT(y)(f) = H_d(z) Qs(f) - T(f),
 *     H_d(z) = C (z I - Phi)^-1 Gamma0 + D,        discrete transmissibility
 *     Qs(f)  = dt DFT(q)(f),                        the sampled input's spectrum
 *     T(f)   = dt z^-(N-1) C (z I - Phi)^-1 Phi x[N-1],
 *
 * T the transform of the free response after the record.  So the error
 * against H(j 2 pi f) Q(f) splits into sampling (H_d Qs - H Q: aliasing
 * and the pulse's edges on the grid of dt) and truncation (-T).  The
 * identity is exact when the input's jumps lie on the grid (as
 * qcar_sim_plan_run then computes exactly); off the grid it is an
 * estimate.  Both functions solve one 4 x 4 complex system per frequency
 * (LAPACK zgesv) and do not allocate. */

/* h[i] = H_d(exp(j 2 pi f_hz[i] dt)) for signal sig of dm (hold must be
 * QCAR_HOLD_ZERO).  QCAR_EINVAL for NULL pointers, a bad signal, a
 * first-order hold or an f not finite; QCAR_ELAPACK when z is an
 * eigenvalue of Phi (a pole on the unit circle: an undamped mode at its
 * own frequency, met exactly). */
QCAR_API qcar_status qcar_spectrum_discrete_frf(const qcar_discrete *dm, qcar_signal sig,
                                                const double *f_hz, size_t n,
                                                double complex *h);

/* tail[i] = T(f_hz[i]) for signal sig of dm, the record's last sample
 * being number last_index with state x_last (wheel, body, wheel velocity,
 * body velocity: the first QCAR_NSTATE signals of the run).  Meaningful
 * for a stable model (|eigenvalues of Phi| < 1).  Errors as
 * qcar_spectrum_discrete_frf. */
QCAR_API qcar_status qcar_spectrum_tail(const qcar_discrete *dm, qcar_signal sig,
                                        const double x_last[QCAR_NSTATE], size_t last_index,
                                        const double *f_hz, size_t n, double complex *tail);

/* Both of the above for the n_sig signals sig[0 .. n_sig-1] at once:
 * h[j][i] and tail[j][i] as qcar_spectrum_discrete_frf and
 * qcar_spectrum_tail give them for sig[j], bit for bit, from one solve per
 * frequency with both right-hand sides (a quarter of the solves for two
 * signals).  Errors as there; QCAR_EINVAL also for NULL arrays with
 * n_sig > 0. */
QCAR_API qcar_status qcar_spectrum_discrete_split(const qcar_discrete *dm,
                                                  const double x_last[QCAR_NSTATE],
                                                  size_t last_index, const double *f_hz,
                                                  size_t n, const qcar_signal *sig, size_t n_sig,
                                                  double complex *const *h,
                                                  double complex *const *tail);

/* A resonance peak of a transmissibility magnitude.  The maximum is found
 * on the bins and refined by the vertex of the parabola through the
 * logarithms of the magnitudes at the bin and its nearest unmasked
 * neighbours, kept within half-way to them (exact for a Gaussian peak;
 * within a small fraction of a bin for a resonance sampled finer than its
 * bandwidth).  The half-power frequencies are where the magnitude falls
 * to mag / sqrt(2), linear in log magnitude between bins, looked for on
 * each side until the magnitude rises above the peak again (then that
 * side has none); masked bins are stepped over.  The damping ratio is the
 * half-power estimate zeta = (f_hi - f_lo) / (2 f_peak), or, with one
 * side only, |f_side - f_peak| / f_peak.  A maximum with no half-power
 * point on either side (less than 3 dB of prominence) is not a peak. */
typedef struct qcar_spectrum_peak {
	size_t bin;            /* bin of the maximum */
	double f_hz;           /* interpolated frequency of the maximum */
	double mag;            /* interpolated maximum */
	double f_lo_hz;        /* lower half-power frequency, 0 when none */
	double f_hi_hz;        /* upper half-power frequency, 0 when none */
	double zeta;           /* half-power damping ratio */
	int sides;             /* half-power points found: 1 or 2 */
} qcar_spectrum_peak;

/* Peaks of mag (n values at the equally spaced, increasing frequencies
 * f_hz), skipping bins with masked[k] != 0 (masked may be NULL), the
 * largest first; at most max_peaks into peaks, their number into
 * *n_found.  QCAR_EINVAL for NULL pointers or n < 3. */
QCAR_API qcar_status qcar_spectrum_identify_peaks(const double *f_hz, const double *mag,
                                         const unsigned char *masked, size_t n,
                                         qcar_spectrum_peak *peaks, size_t max_peaks, size_t *n_found);

/* A vibration mode read off the empirical transmissibilities of body and
 * wheel.  Only peaks with both half-power points count (a maximum whose
 * flank climbs to a higher peak is a ripple on that peak, as next to the
 * masked nulls of the pulse).  Each peak of either is assigned to the mass that moves more at
 * its frequency: a peak of |H_body| is kept when |H_body| >= |H_wheel|
 * there, a peak of |H_wheel| when |H_wheel| > |H_body|; so each mode is
 * read where its resonance is clearest.  The kept peaks are ranked by
 * magnitude (both transmissibilities are 1 at f = 0) and the
 * QCAR_NSTATE / 2 largest returned in ascending frequency. */
typedef struct qcar_identified_mode {
	qcar_spectrum_peak peak;
	qcar_signal source;        /* QCAR_SIG_BODY or QCAR_SIG_WHEEL */
	double body_wheel_ratio;   /* |H_body / H_wheel| at the peak bin */
	qcar_mode_label label;     /* QCAR_MODE_BODY when the ratio is >= 1, else
	                            * QCAR_MODE_WHEEL_HOP */
} qcar_identified_mode;

/* Modes from the transmissibilities h_body and h_wheel (n bins at f_hz,
 * masked as for qcar_spectrum_identify_peaks) into modes[0 .. *n_modes - 1],
 * *n_modes <= QCAR_NSTATE / 2.  Does not allocate.  QCAR_EINVAL for NULL
 * pointers or n < 3. */
QCAR_API qcar_status qcar_spectrum_identify_modes(const double *f_hz, const double complex *h_body,
                                         const double complex *h_wheel,
                                         const unsigned char *masked, size_t n,
                                         qcar_identified_mode modes[QCAR_NSTATE / 2],
                                         size_t *n_modes);

#endif
