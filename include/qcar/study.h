/* qcar/study.h - studies: what each qcar command computes, as one library
 * call each.  Folder src/study/.
 *
 * The paper's claims judged from computed figures.
 *
 * The caller measures (modes, frequency response, pulse response, spectrum)
 * and fills a qcar_evidence; qcar_claims_judge turns it into one verdict per
 * claim of the paper, each with the measured figure beside the paper's and
 * the criterion that decided it.  Nothing here is a fixed answer: every
 * verdict follows from the numbers passed in. */
#ifndef QCAR_STUDY_H
#define QCAR_STUDY_H

#include "core.h"
#include "modes.h"

typedef enum qcar_claim_id {
	QCAR_CLAIM_LOW_HIGH = 0,  /* body vibrates at the low, wheel at the high frequency */
	QCAR_CLAIM_BODY_PEAK,     /* body overshoots the input, peak about 1.25 */
	QCAR_CLAIM_BODY_SETTLE,   /* about four damped oscillations, flat by about 4.0 s */
	QCAR_CLAIM_WHEEL_FOLLOWS, /* wheel looks like the road, decays rapidly after 2 s */
	QCAR_CLAIM_WHEEL_FASTER,  /* wheel velocity greater than the body's */
	QCAR_CLAIM_MODEL_VALID,   /* every result agrees with an independent method */
	QCAR_CLAIM_COUNT
} qcar_claim_id;

typedef enum qcar_verdict {
	QCAR_CONFIRMED = 0,
	QCAR_REFUTED,
	QCAR_INCONCLUSIVE
} qcar_verdict;

/* "confirmed", "refuted", "inconclusive"; NULL when out of range. */
QCAR_API const char *qcar_verdict_name(qcar_verdict verdict);

/* Room for cross-checks in a qcar_evidence. */
#define QCAR_EVIDENCE_MAX_CHECKS 16

/* One cross-check: the largest disagreement value of a result with its
 * independent route, and the bound it must meet (value <= bound).  A value
 * of NaN is missing evidence (the comparison could not be made fairly, e.g.
 * a truncated record): neither passed nor failed, it leaves model_valid
 * inconclusive. */
typedef struct qcar_check {
	const char *name;    /* static string, e.g. "eigen residual (eps)" */
	double value, bound;
} qcar_check;

/* Frequencies in Hz, displacements in m, velocities in m/s, times in s from
 * the start of the simulation.  A frequency of 0 means "not found" (no
 * peak, no identified mode): that piece of evidence is then missing. */
typedef struct qcar_evidence {
	/* Eigen-analysis: the oscillatory modes, ascending in frequency. */
	int n_oscillatory;
	double mode_fn_hz[2];
	qcar_mode_label mode_label[2];
	double mode_body_energy[2];
	/* Frequency response: frequency of the highest peak of |body/q| and of
	 * |wheel/q| over the analysed band. */
	double bode_body_peak_hz, bode_wheel_peak_hz;
	/* 1 when that output's resonance is unbounded (C = 0): its frequency
	 * is then 0, missing evidence, and is reported as "unbounded". */
	int bode_body_unbounded, bode_wheel_unbounded;
	/* Spectrum of the pulse responses: the dominant mode identified from
	 * the body's and from the wheel's transmissibility. */
	double fft_body_hz, fft_wheel_hz;
	/* Pulse response (the paper's pulse unless told otherwise). */
	double pulse_amplitude_m, pulse_start_s, pulse_end_s;
	double body_peak_m;          /* largest body displacement */
	double body_settle_s;        /* time after which |body| stays within the band */
	double settle_band_m;        /* the band: a fraction of the amplitude */
	int body_extrema_after_end;  /* extrema of the body after the pulse ends, outside the band */
	/* RMS of (z - q) / amplitude while the pulse acts: how closely each
	 * mass follows the road (0 = exactly). */
	double wheel_follow_rms, body_follow_rms;
	double wheel_settle_s;       /* as body_settle_s, for the wheel */
	double wheel_vel_peak, body_vel_peak;   /* max |z1'|, max |z2'| */
	double wheel_vel_rms, body_vel_rms;
	/* Cross-checks: each the largest disagreement of a result with its
	 * independent route, and the bound it must meet; filled by
	 * qcar_evidence_add_check, in the order added. */
	int n_checks;
	qcar_check check[QCAR_EVIDENCE_MAX_CHECKS];
} qcar_evidence;

/* Appends the cross-check (name, value, bound) to e.  name must outlive e
 * (a static string).  QCAR_EINVAL for NULL e or name, or an n_checks out
 * of 0 .. QCAR_EVIDENCE_MAX_CHECKS; QCAR_ERANGE when e already holds
 * QCAR_EVIDENCE_MAX_CHECKS checks (e is then unchanged). */
QCAR_API qcar_status qcar_evidence_add_check(qcar_evidence *e, const char *name, double value,
                                             double bound);

/* Paper figures and decision thresholds, named so they can be quoted. */
#define QCAR_PAPER_BODY_PEAK_M 1.25
#define QCAR_PAPER_SETTLE_S 4.0
#define QCAR_PAPER_OSCILLATIONS 4
/* low_high: a piece of evidence supports the claim when the wheel-side
 * frequency is at least this many times the body-side one (and, for the
 * mode shapes, the lower mode is labelled body); confirmed when all three
 * support, refuted when none does and at least two contradict. */
#define QCAR_CLAIM_SEPARATION 1.5
/* body_peak: confirmed within 10 % of the paper's figure, refuted beyond 25 %. */
#define QCAR_CLAIM_PEAK_TOL 0.10
#define QCAR_CLAIM_PEAK_REFUTE 0.25
/* body_settle: an oscillation is a pair of extrema outside the band after
 * the pulse ends.  Confirmed within 0.5 s of 4.0 s and 4 +- 1
 * oscillations; refuted beyond 1.5 s or 4 +- 2. */
#define QCAR_CLAIM_SETTLE_TOL_S 0.5
#define QCAR_CLAIM_SETTLE_REFUTE_S 1.5
#define QCAR_CLAIM_OSC_TOL 1.0
#define QCAR_CLAIM_OSC_REFUTE 2.0
/* wheel_follows, judged against the body: confirmed when the wheel's RMS
 * deviation from the road is at most half the body's and it settles after
 * the pulse in at most half the body's time; refuted when it does no better
 * than the body on either. */
#define QCAR_CLAIM_FOLLOW_RATIO 0.5

typedef struct qcar_claim {
	qcar_claim_id id;
	const char *name;        /* the id of doc/claims.md: "low_high", ... */
	const char *claim;       /* the paper's statement, short */
	char paper_value[80];    /* the paper's figure */
	char measured[320];      /* the measured figure(s) */
	char criterion[400];     /* the tolerance or rule that decided */
	qcar_verdict verdict;
} qcar_claim;

/* Judges every claim from e into out[0 .. QCAR_CLAIM_COUNT-1], in the
 * order of qcar_claim_id.  QCAR_EINVAL on NULL arguments or an n_checks
 * out of 0 .. QCAR_EVIDENCE_MAX_CHECKS. */
QCAR_API qcar_status qcar_claims_judge(const qcar_evidence *e,
                                       qcar_claim out[QCAR_CLAIM_COUNT]);

/* ---- modes: the modal study of `qcar modes` ---- */

/* The poles, shapes and cross-checks of the quarter car with a vehicle
 * (qcar_modes_compute) and its undamped modes (qcar_modes_undamped).
 *
 *     qcar_modes_result r;
 *     qcar_error err;
 *     if (qcar_modes_study(&vehicle, &r, &err) == QCAR_OK)
 *         ... r.modes.pole[i].fn_hz, r.undamped.fn_hz[0] ...
 */
typedef struct qcar_modes_result {
	qcar_vehicle vehicle;
	qcar_modes modes;
	qcar_undamped undamped;
} qcar_modes_result;

/* Fills *result (nothing to free).  err (may be NULL) names the fault:
 * "vehicle" (the status of qcar_model_init), "workspace" (QCAR_ENOMEM:
 * the eigen-solver's workspace could not be set up), "modes" (the status
 * of qcar_modes_compute or qcar_modes_undamped).  QCAR_EINVAL with field
 * NULL for NULL arguments. */
QCAR_API qcar_status qcar_modes_study(const qcar_vehicle *vehicle, qcar_modes_result *result,
                                      qcar_error *err);
/* ---- end modes ---- */

/* ---- bode: the frequency-response study of `qcar bode` ---- */
/*
 * Transfer functions of the outputs asked for, on a log grid or at given
 * frequencies: |H|, dB and unwrapped phase by the closed form, checked
 * against the state-space path; the resonance peaks of each output on the
 * grid; the modes beside them.  Frequencies in Hz.
 *
 *     qcar_bode_options o = qcar_bode_defaults();
 *     qcar_bode_result r;
 *     qcar_error err;
 *     if (qcar_bode_study(&vehicle, &o, &r, &err) == QCAR_OK) {
 *         ... r.mag[k * r.n + i] ...
 *         qcar_bode_result_free(&r);
 *     }
 */
#include "freq.h"

/* The range any frequency of the study may take (grid ends, explicit
 * frequencies), and the most grid points or explicit frequencies. */
#define QCAR_BODE_FREQ_MIN_HZ 1e-6
#define QCAR_BODE_FREQ_MAX_HZ 1e9
#define QCAR_BODE_MAX_POINTS 1000000
/* Undamped vehicle (C = 0): |H| is infinite at the undamped natural
 * frequencies, and at a frequency within this relative distance of one
 * (about sqrt(eps)) the value computed is set by rounding, not by the
 * vehicle.  The study refuses such a frequency rather than report
 * hundreds of dB. */
#define QCAR_BODE_UNDAMPED_RTOL 1.5e-8

typedef struct qcar_bode_options {
	double fmin_hz, fmax_hz;  /* the log grid: data rows and peak search */
	size_t points;            /* grid frequencies, both ends included */
	qcar_signal outputs[QCAR_SIG_COUNT];  /* in the order of the result */
	size_t n_outputs;         /* 1 to QCAR_SIG_COUNT, each signal once */
	/* Data rows at these n_freq frequencies, in this order, instead of at
	 * the grid (the peaks are still sought on the grid); NULL for the
	 * grid.  Read during the call only. */
	const double *freq_hz;
	size_t n_freq;
	int find_peaks;           /* 0: skip the peak search (n_peaks all 0) */
} qcar_bode_options;

/* The defaults of `qcar bode`: 0.1 to 100 Hz, 1000 points, outputs body
 * and wheel, the grid, peaks sought. */
QCAR_API qcar_bode_options qcar_bode_defaults(void);

typedef struct qcar_bode_result {
	qcar_vehicle vehicle;
	double fmin_hz, fmax_hz;  /* the grid of the options */
	size_t points;
	size_t n_outputs;
	qcar_signal outputs[QCAR_SIG_COUNT];
	size_t n;                 /* data rows */
	double *f_hz;             /* [n]: the grid ascending, or the explicit list as given */
	/* [k * n + i]: output k at f_hz[i].  phase_deg is unwrapped
	 * (qcar_freq_phase). */
	double *mag, *db, *phase_deg;
	size_t *order;            /* [n]: row indices by ascending f_hz (ties by index) */
	/* Closed form against state space, per output k over the n rows: the
	 * largest |dH| / max(|H_closed|, |H_ss|), the frequency where it
	 * occurs (f_hz[0] when every difference is 0), and the largest
	 * |dH| / (|c S| |S^-1 x| + |d|), the scale at which a backward-stable
	 * solve in the balanced coordinates errs (x the state by the closed
	 * form, S of qcar_freq_ss_plan_scale; doc/theory-freq.md). */
	double max_rel[QCAR_SIG_COUNT], max_rel_f_hz[QCAR_SIG_COUNT];
	double max_scaled[QCAR_SIG_COUNT];
	/* The scaled difference over the condition ||M||_F ||M^-1||_F of the
	 * balanced solve at each row, M = j w I - S^-1 A S: the largest, of
	 * order eps when both routes are right, whatever the vehicle (the
	 * figure qcar paper judges). */
	double max_conditioned[QCAR_SIG_COUNT];
	/* Resonance peaks of output k on the grid (qcar_freq_peaks), at most
	 * QCAR_FREQ_MAX_PEAKS kept. */
	qcar_peak peaks[QCAR_SIG_COUNT][QCAR_FREQ_MAX_PEAKS];
	size_t n_peaks[QCAR_SIG_COUNT];
	qcar_modes modes;         /* of the vehicle, as qcar modes */
} qcar_bode_result;

/* Runs the study of vehicle with options o into *result, which the caller
 * frees with qcar_bode_result_free.  On failure *result is empty (nothing
 * to free) and *err says where: field is an option ("fmin", "fmax",
 * "points", "outputs", "freq"), a stage ("vehicle", "modes",
 * "state space", "bode") or the name of the output at fault ("body", ...);
 * message is empty when the status says it all.  Errors: QCAR_EINVAL
 * (NULL argument; outputs empty, repeated or out of range; freq_hz with
 * n_freq 0), QCAR_ERANGE (a frequency outside QCAR_BODE_FREQ_MIN_HZ ..
 * QCAR_BODE_FREQ_MAX_HZ, fmin_hz >= fmax_hz, points or n_freq outside
 * 2 .. QCAR_BODE_MAX_POINTS or 1 .. QCAR_BODE_MAX_POINTS), vehicle errors
 * (field "vehicle"), QCAR_ENOMEM, QCAR_ELAPACK (modes, state space),
 * QCAR_ENONFINITE (C = 0 and a frequency within QCAR_BODE_UNDAMPED_RTOL
 * of an undamped natural frequency, field "bode"; |H| zero or not finite
 * at some frequency, field the output), QCAR_ENOCONVERGE (a peak search,
 * field the output).  err may be NULL. */
QCAR_API qcar_status qcar_bode_study(const qcar_vehicle *vehicle, const qcar_bode_options *o,
                                     qcar_bode_result *result, qcar_error *err);

/* Frees the arrays of result and empties it; NULL is a no-op. */
QCAR_API void qcar_bode_result_free(qcar_bode_result *result);
/* ---- end bode ---- */

/* ---- pulse: the time-response study of `qcar pulse` ---- */

#include "io.h"
#include "time.h"

/* The response to one road input, simulated exactly (qcar_sim_plan), with
 * the summary the paper discusses (qcar_sim_summary) and two independent
 * cross-checks: the analytic modal solution and the Dormand-Prince
 * integrator at QCAR_SIM_DOPRI_RTOL, QCAR_SIM_DOPRI_ATOL.  The samples
 * themselves are not stored: stream them from result.plan
 * (qcar_sim_plan_stream), memory then does not grow with the steps.
 *
 *     qcar_pulse_options o = qcar_pulse_options_default();
 *     qcar_pulse_result r;
 *     qcar_error err;
 *     if (qcar_pulse_study(&vehicle, &o, &r, &err) == QCAR_OK)
 *         ... r.summary.signal[QCAR_SIG_BODY].peak, r.modal.max_rel_diff ...
 *     qcar_pulse_result_free(&r);     // also after a failure
 */

/* The paper's run: 5 s at 1 ms (with qcar_input_paper). */
#define QCAR_PULSE_DEFAULT_DURATION_S 5.0
#define QCAR_PULSE_DEFAULT_DT_S 0.001
/* The columns of every run after t and q, in the order of result.column:
 * wheel, body, wheel_vel, body_vel, wheel_acc, body_acc. */
#define QCAR_PULSE_BASE_COLUMNS 6
/* A duration asked of a profile may exceed its span by this fraction (the
 * rounding of decimal times) and means the span. */
#define QCAR_PULSE_SPAN_TOL 1e-9

typedef struct qcar_pulse_options {
	qcar_input input;          /* the road input (not used with profile_path) */
	double duration_s;         /* simulated time, > 0; with profile_path, 0 = the whole file */
	double dt_s;               /* time step, > 0 (not used with profile_path: the file's) */
	/* NULL, or a road profile file (qcar_profile_read) that replaces input:
	 * its samples, linear in between, with its spacing as dt. */
	const char *profile_path;
	/* Columns after the base ones, in order: none of those and no repeats
	 * (qcar_pulse_add_column checks). */
	qcar_signal extra[QCAR_SIG_COUNT];
	int n_extra;
	int summary;               /* nonzero: compute result.summary */
	int checks;                /* nonzero: run the two cross-checks */
} qcar_pulse_options;

/* The paper's pulse (qcar_input_paper), the default duration and dt, no
 * profile, no extra column, summary and checks on. */
QCAR_API qcar_pulse_options qcar_pulse_options_default(void);

/* Appends column to options->extra.  QCAR_EINVAL (nothing changed) when
 * it is not a signal, a base column, already there, or options is NULL. */
QCAR_API qcar_status qcar_pulse_add_column(qcar_pulse_options *options, qcar_signal column);

typedef struct qcar_pulse_result {
	qcar_pulse_options options;    /* as given (the path is not copied) */
	qcar_vehicle vehicle;
	/* The run as resolved from the options, set as soon as known so that
	 * the error of a failed study can be reported with them: with a
	 * profile, input is its samples (kind QCAR_INPUT_SAMPLES, amplitude
	 * the largest |q|, the scale of the bands and ratios), dt its spacing
	 * and duration its span unless a shorter one was asked. */
	qcar_input input;
	double dt_s, duration_s;
	qcar_profile profile;          /* the file read (owned); all zero without one */
	/* The columns after t and q: the base ones, then the extra ones. */
	int n_columns;
	qcar_signal column[QCAR_SIG_COUNT];
	qcar_sim_plan plan;            /* the exact run; its samples are profile.q */
	int has_summary;
	qcar_sim_summary summary;
	int has_checks;
	/* QCAR_OK: modal holds the comparison with the modal solution;
	 * QCAR_EINVAL: not for this input (step and pulse only);
	 * QCAR_ELAPACK: A is not diagonalisable (a defective vehicle). */
	qcar_status modal_status;
	qcar_sim_check modal;
	qcar_sim_check dopri;          /* the Dormand-Prince comparison, always run */
} qcar_pulse_result;

/* Simulates the options' input on vehicle and fills *result; nothing is
 * written anywhere.  result must be released with qcar_pulse_result_free,
 * on failure too, and not be copied (plan points into profile).  err (may
 * be NULL) says what failed: err->field is
 *   "vehicle"        the status of qcar_vehicle_validate;
 *   "extra"          QCAR_EINVAL, a column refused by qcar_pulse_add_column;
 *   "profile"        the status, err->line and err->message of
 *                    qcar_profile_read (the file's own errors);
 *   "duration"       QCAR_EINVAL, longer than the profile's span (beyond
 *                    QCAR_PULSE_SPAN_TOL);
 *   a field of qcar_input_validate, with its status (result->input,
 *                    dt_s and duration_s hold the values it judged);
 *   "simulation", "summary", "modal check", "Dormand-Prince check"
 *                    a failure of that stage (QCAR_ENOMEM, QCAR_ELAPACK,
 *                    QCAR_ENONFINITE, QCAR_ENOCONVERGE, ...);
 * with err->message one line saying it in words.  QCAR_EINVAL with
 * field NULL for NULL arguments. */
QCAR_API qcar_status qcar_pulse_study(const qcar_vehicle *vehicle,
                                      const qcar_pulse_options *options,
                                      qcar_pulse_result *result, qcar_error *err);
/* Releases what result owns and empties it; NULL is a no-op. */
QCAR_API void qcar_pulse_result_free(qcar_pulse_result *result);

/* ---- end pulse ---- */

/* ---- fft: the spectrum study of `qcar fft` ---- */

#include <complex.h>
#include <stddef.h>

#include "spectrum.h"

/* The spectra of the pulse response set beside the analytic ones: the
 * road pulse is simulated exactly, the road, body and wheel records are
 * transformed (X = dt DFT(x), one-sided, include/qcar/spectrum.h), the
 * analytic Q(f) and H(j 2 pi f) Q(f) evaluated on the same bins, the bins
 * where the pulse has almost no energy masked, and the empirical
 * transmissibility X_fft / Q_fft formed.  Up to the band the agreement is
 * measured and split into what sampling, truncation and the window each
 * do to it; the decay of each record says whether it is long enough; the
 * modes are read off the transmissibility's peaks. */

/* The largest transform, samples times pad: about 100 bytes a point are
 * held, so 2^22 points take about 0.4 GB. */
#define QCAR_FFT_MAX_POINTS (1L << 22)
#define QCAR_FFT_MAX_PAD 1024L
/* Compare and identify up to this frequency. */
#define QCAR_FFT_DEFAULT_BAND_HZ 20.0
/* Mask the bins where |Q| is below this fraction of its maximum. */
#define QCAR_FFT_DEFAULT_MASK 0.01

/* The three records, index of the per-record arrays below. */
typedef enum qcar_fft_record {
	QCAR_FFT_ROAD = 0,    /* q */
	QCAR_FFT_BODY,        /* z2 */
	QCAR_FFT_WHEEL,       /* z1 */
	QCAR_FFT_RECORDS
} qcar_fft_record;

/* "q", "body", "wheel"; NULL when out of range. */
QCAR_API const char *qcar_fft_record_name(qcar_fft_record record);

/* What limits a record's agreement with the analytic spectrum: the
 * largest of the three parts of result.sampling_rel, truncation_rel and
 * window_rel (the window when it is at least as large as both and not 0,
 * truncation when larger than sampling, else sampling). */
typedef enum qcar_fft_limit {
	QCAR_FFT_LIMIT_SAMPLING = 0,   /* dt: aliasing, the pulse's edges on the grid */
	QCAR_FFT_LIMIT_TRUNCATION,     /* the record is too short */
	QCAR_FFT_LIMIT_WINDOW          /* leakage of the window */
} qcar_fft_limit;

/* "sampling (dt: aliasing, pulse edges)", "truncation (record too
 * short)", "leakage (window)"; NULL when out of range. */
QCAR_API const char *qcar_fft_limit_name(qcar_fft_limit limit);

typedef struct qcar_fft_options {
	qcar_input input;       /* a pulse (kind QCAR_INPUT_PULSE), amplitude != 0 */
	double duration_s;      /* length of the record, s */
	double dt_s;            /* sampling interval, s */
	long pad;               /* transform pad times the samples, 1 .. QCAR_FFT_MAX_PAD */
	qcar_window window;
	double band_hz;         /* > 0 */
	double mask;            /* in [0, 1) */
	int measure;            /* nonzero: plan with QCAR_SPECTRUM_MEASURE */
} qcar_fft_options;

/* The paper's pulse over the defaults of the pulse study, pad 1, no
 * window, QCAR_FFT_DEFAULT_BAND_HZ, QCAR_FFT_DEFAULT_MASK, FFTW_ESTIMATE. */
QCAR_API qcar_fft_options qcar_fft_options_default(void);

typedef struct qcar_fft_result {
	qcar_fft_options options;
	qcar_vehicle vehicle;
	size_t n_samples;           /* of each record */
	size_t n_fft;               /* transform length, n_samples x pad */
	size_t n_bins;              /* n_fft / 2 + 1 */
	double df_hz;
	/* Per bin, n_bins each, owned: */
	double *f_hz;
	double complex *q_fft, *body_fft, *wheel_fft;   /* the records' spectra, m s */
	double complex *q_analytic;                     /* Q(f), m s */
	double complex *h_body, *h_wheel;               /* H(j 2 pi f), m/m */
	double complex *body_frf, *wheel_frf;           /* X_fft / Q_fft; 0 where masked */
	unsigned char *masked;      /* 1 where |Q_fft| or |Q| is below mask x its maximum */
	size_t n_masked;
	size_t n_band;              /* bins with f <= band_hz */
	size_t n_band_masked;       /* of those, masked */
	double q_peak;              /* max |Q_fft|, m s */
	/* Up to the band, on unmasked bins, per record: the largest relative
	 * difference of |X_fft| from |H Q| and where, and how much of it each
	 * stage makes (relative to |H Q|; window_rel 0 without a window). */
	qcar_spectrum_error agreement[QCAR_FFT_RECORDS];
	double sampling_rel[QCAR_FFT_RECORDS];
	double truncation_rel[QCAR_FFT_RECORDS];
	double window_rel[QCAR_FFT_RECORDS];
	qcar_fft_limit limit[QCAR_FFT_RECORDS];
	/* Decay of the body and wheel records (decay[QCAR_FFT_ROAD] is not
	 * computed, all 0) over their last QCAR_DECAY_END_FRACTION, against
	 * the slowest time constant; truncated when one exceeds
	 * QCAR_TRUNCATION_TOL (the spectrum and the modes are then not
	 * accurate). */
	double tau_slow_s;
	qcar_decay decay[QCAR_FFT_RECORDS];
	int truncated;
	qcar_modes modes;           /* the eigen-analysis, to compare with */
	/* Ascending in frequency; each labelled as the oscillatory mode of
	 * modes nearest its peak (qcar_modes_nearest), not by the record it
	 * was read from. */
	qcar_identified_mode found[QCAR_NSTATE / 2];
	size_t n_found;
} qcar_fft_result;

/* Runs the study of options on vehicle into *result (release it with
 * qcar_fft_result_free, on failure too).  err (may be NULL) says what
 * failed: err->field is
 *   "vehicle"        the status of qcar_vehicle_validate;
 *   "kind", "amplitude", "pad", "window", "band", "mask"
 *                    QCAR_EINVAL, the option out of its range above;
 *   a field of qcar_input_validate, with its status;
 *   "dt"             QCAR_ERANGE, more samples than QCAR_FFT_MAX_POINTS;
 *   "pad"            QCAR_ERANGE, samples x pad above QCAR_FFT_MAX_POINTS;
 *   "simulation", "spectrum", "modes"
 *                    a failure of that stage (QCAR_ENOMEM, QCAR_EFFTW,
 *                    QCAR_ELAPACK, QCAR_ENONFINITE, ...);
 * err->message one line saying it in words (the limits with the numbers).
 * QCAR_EINVAL with field NULL for NULL arguments.  It makes FFTW plans, so
 * two studies must not run at once in two threads (qcar_spectrum_alloc). */
QCAR_API qcar_status qcar_fft_study(const qcar_vehicle *vehicle,
                                    const qcar_fft_options *options,
                                    qcar_fft_result *result, qcar_error *err);
/* Releases the arrays and empties result; NULL is a no-op. */
QCAR_API void qcar_fft_result_free(qcar_fft_result *result);

/* ---- end fft ---- */

/* ---- paper: the study of `qcar paper` ---- */
/*
 * The paper's study re-done on one vehicle: modes and their sensitivity,
 * transmissibility peaks, the frequency-response study of `qcar bode`, the
 * pulse study and the spectrum study with their defaults (the paper's
 * pulse), every cross-check against its bound, and the verdicts.
 *
 *     qcar_paper_result r;
 *     qcar_error err;
 *     if (qcar_paper_study(&vehicle, &r, &err) == QCAR_OK)
 *         ... r.claims[QCAR_CLAIM_BODY_PEAK].verdict ...
 *     qcar_paper_result_free(&r);     // also after a failure
 */

/* The transmissibility peaks the study reports, in its order: body,
 * wheel, travel, tire; and the outputs of its frequency-response study:
 * body, wheel, body_acc, travel, tire (the contract's five). */
#define QCAR_PAPER_PEAK_OUTPUTS 4
#define QCAR_PAPER_BODE_OUTPUTS 5
/* Relative step of the central differences that check the sensitivities
 * (error O(h^2) + O(eps / h), smallest near 1e-6). */
#define QCAR_PAPER_SENS_STEP 1e-6

/* Bounds of the cross-checks, in the order the study adds them.
 * Residuals in units of eps are of order one for a backward-stable
 * solver; the polynomial one grows with the spread of the roots of an
 * overdamped vehicle, hence 1000 for it. */
#define QCAR_PAPER_BOUND_POLY_EPS 1000.0   /* poles in the characteristic polynomial */
#define QCAR_PAPER_BOUND_EIG_EPS 100.0     /* eigen residual */
/* Product and sum of the poles against det A and trace A, relative. */
#define QCAR_PAPER_BOUND_TRACE_DET 1e-12
/* Closed form against state space, in units of eps times the condition
 * of the solve: the largest |dH| / ((|c S| |S^-1 x| + |d|) kappa) of the
 * frequency-response study over its five outputs (max_conditioned / eps),
 * kappa = ||M||_F ||M^-1||_F, M = j w I - S^-1 A S at each frequency.  A
 * backward-stable solve errs by about eps |S^-1 x| kappa, which grows
 * without bound on a lightly damped resonance or for a stiff vehicle, where
 * |dH| / |H| grows too for an output small beside the state (Kt = 1e9:
 * 2.4e-9 relative, 492 eps scaled, though both routes are right); over
 * 3000 random vehicles (masses 1e-2 to 1e4 kg, K 10 to 1e9, C 1e-6 to 1e6,
 * Kt 10 to 1e11) this figure stays below 1.4. */
#define QCAR_PAPER_BOUND_BODE_EPS 100.0
/* The two exact time-domain routes (zero-order hold, modal) agree to
 * rounding: a few hundred eps of the peak over 5000 steps.  The modal
 * route's poles err by about eps ||A|| (dgeev is backward stable), and
 * exp(l t) turns that into a phase error of eps ||A|| t, which grows over
 * the record: the bound used is the larger of QCAR_PAPER_BOUND_MODAL and
 * QCAR_PAPER_BOUND_MODAL_EPS eps ||A||_1 T (T the duration; the factor
 * covers the condition of the eigenvector matrix of a well-posed vehicle).
 * Table 1: 5e-10, so 1e-9 holds; m1 1000, m2 1, K 1e6 (||A|| ~ 1e6):
 * 1.1e-7 against a measured 2.1e-9; Kt 1e9 beside C 1e-9: 2.4e-6 against
 * 1.5e-9. */
#define QCAR_PAPER_BOUND_MODAL 1e-9
#define QCAR_PAPER_BOUND_MODAL_EPS 100.0
/* Dormand-Prince against the exact run.  The integrator keeps each step's
 * error of each state x_j within about rtol |x_j|, so a signal y_s = C_s x
 * + D_s q errs by rtol times the size of its terms, sum_j |C_sj| max |x_j|
 * + |D_s| max |q|, not of itself (travel z2 - z1 on a 1000:1 vehicle is a
 * small difference of large displacements): the check is each signal's
 * largest difference over that scale.  Local errors add up over the
 * record in a mode that does not damp them: the bound used is this times
 * 1 + max over the poles of min(wn T, 1/zeta) (radians over which a mode
 * carries its errors; min(|lambda| T, 1) for a real pole).  Table 1:
 * 3.9e-11 against 5.1e-7; m1 1000, m2 1, K 1e6, C 1, Kt 1000: 5.4e-8
 * against 2e-4; 150 random vehicles (masses 1 to 1e4 kg, K 1e3 to 1e7,
 * C 1e-3 to 1e5, Kt 1e3 to 1e10, log-uniform): at most 1.9e-9 (1 +
 * growth), a 53rd of the bound, the same worst case as when the
 * integrator stopped at every sample. */
#define QCAR_PAPER_BOUND_DOPRI (1000 * QCAR_SIM_DOPRI_RTOL)
/* The FFT of the 5 s record against H(j2pif) Q(f), body and wheel up to
 * the band: the bound used is this beyond what sampling, the record's end
 * and the window are computed to make of the difference
 * (qcar_fft_result's sampling_rel + truncation_rel + window_rel, the worse
 * record; Table 1: 0.0179 of truncation).  Where those effects alone
 * exceed this bound (an undamped mode, or a wheel-hop mode aliased from
 * above the Nyquist frequency: Kt 5e9 beside m1 2 kg, 3.9 relative) the
 * record cannot test the transform, and the check is missing evidence, as
 * for a truncated record.
 * When the record is truncated (qcar_fft_result.truncated: a response has
 * not decayed, C 5e4, a tiny C, m1 >> m2) the two cannot agree however
 * right both are: the check is then missing evidence (value NaN), which
 * leaves model_valid inconclusive without a FAILED. */
#define QCAR_PAPER_BOUND_FFT 0.05
/* Sensitivities, analytic against central differences. */
#define QCAR_PAPER_BOUND_SENS 1e-6

/* Not to be copied: pulse is a qcar_pulse_result. */
typedef struct qcar_paper_result {
	qcar_vehicle vehicle;
	qcar_modes modes;
	qcar_undamped undamped;
	/* Analytic sensitivities of the oscillatory modes, ascending, and the
	 * largest difference from central differences over all of them. */
	int n_sens;
	qcar_sensitivity sens[2];
	double sens_diff;
	/* Peaks of |H| of peak_outputs[i] on qcar bode's grid (at most
	 * QCAR_FREQ_MAX_PEAKS kept). */
	qcar_signal peak_outputs[QCAR_PAPER_PEAK_OUTPUTS];
	qcar_peak peaks[QCAR_PAPER_PEAK_OUTPUTS][QCAR_FREQ_MAX_PEAKS];
	size_t n_peaks[QCAR_PAPER_PEAK_OUTPUTS];
	/* qcar_bode_study of the five outputs on qcar bode's grid, without
	 * its peak search; bode_diff the largest of its max_scaled, in
	 * units of eps (see QCAR_PAPER_BOUND_BODE_EPS). */
	qcar_bode_result bode;
	double bode_diff;
	/* qcar_pulse_study and qcar_fft_study with their defaults: the
	 * paper's pulse, its summary, its two cross-checks, its spectrum. */
	qcar_pulse_result pulse;
	qcar_fft_result fft;
	qcar_evidence evidence;
	qcar_claim claims[QCAR_CLAIM_COUNT];
} qcar_paper_result;

/* Runs the study on vehicle into *result, which the caller releases with
 * qcar_paper_result_free, on failure too.  err (may be NULL) names the
 * stage at fault: "vehicle" (the status of qcar_model_init), "modes"
 * (message: the eigen-solver workspace could not be set up, or empty),
 * "peaks", "bode", "pulse" (the modal check included: a vehicle without a
 * modal solution fails it), "fft", with an empty message beyond the
 * status; "paper" for NULL arguments (QCAR_EINVAL) and for evidence that
 * outgrows its checks (QCAR_ERANGE). */
QCAR_API qcar_status qcar_paper_study(const qcar_vehicle *vehicle, qcar_paper_result *result,
                                      qcar_error *err);

/* Gathers result->evidence afresh from the figures in result (the
 * spectrum's modes only when its records decayed), with the cross-checks
 * and their QCAR_PAPER_BOUND_* bounds, and judges the claims into
 * result->claims; qcar_paper_study ends with it.  QCAR_EINVAL on NULL,
 * QCAR_ERANGE should the checks outgrow QCAR_EVIDENCE_MAX_CHECKS. */
QCAR_API qcar_status qcar_paper_judge(qcar_paper_result *result);

/* Frees what result holds and empties it; NULL is a no-op. */
QCAR_API void qcar_paper_result_free(qcar_paper_result *result);
/* ---- end paper ---- */

/* ---- road: the random-road study of `qcar road` ---- */

#include "road.h"

/* The six ride metrics of a vehicle on an ISO 8608 road by the three
 * routes of include/qcar/road.h: Lyapunov (w = 2 and no band only),
 * quadrature (always), simulation (when asked), with the ISO 2631-1
 * comfort reading and the tire-contact probability.
 *
 *     qcar_road_options o = qcar_road_options_default();
 *     qcar_road_result r;
 *     qcar_error err;
 *     if (qcar_road_study(&vehicle, &o, &r, &err) == QCAR_OK)
 *         ... r.lyapunov[QCAR_ROAD_BODY_ACC_WK], r.comfort_first ...
 *     qcar_road_result_free(&r);      // also after a failure
 */

typedef struct qcar_road_options {
	qcar_road road;                /* class C at 20 m/s, w = 2, no band */
	int simulate;                  /* nonzero: the simulation route too */
	qcar_road_sim_options sim;     /* its record; sim.welch for the PSDs */
} qcar_road_options;

/* Class C at 20 m/s, w = 2, no band; simulation on with its defaults (600 s
 * at 1 ms, seed 1), no Welch. */
QCAR_API qcar_road_options qcar_road_options_default(void);

#define QCAR_ROAD_PSD_CURVE_POINTS 600

typedef struct qcar_road_result {
	qcar_road_options options;
	qcar_vehicle vehicle;
	qcar_road_class road_class;    /* the class whose span holds Gd(n0) */
	/* The PSD of the road velocity at n0 (the constant of a white road). */
	double velocity_psd;
	int has_lyapunov;              /* the road is white in velocity */
	double lyapunov[QCAR_ROAD_METRIC_COUNT];
	double lyapunov_residual;
	qcar_road_quad quadrature;
	int has_simulation;
	qcar_road_sim simulation;      /* owned */
	/* At the simulation's Welch bins (simulation.f_hz, n_psd of them): the
	 * road's temporal PSD q_psd[i], m^2/Hz, and each metric's analytic
	 * PSD psd_exact[m][i], unit^2/Hz (qcar_road_psd_response; NaN where it
	 * fails); owned, NULL without Welch. */
	double *q_psd;
	double *psd_exact[QCAR_ROAD_METRIC_COUNT];
	/* The same on the QCAR_ROAD_PSD_CURVE_POINTS frequencies curve_f_hz[i]
	 * evenly spaced in log f from the first Welch bin to the last (the
	 * curve a plot draws); owned with q_psd, NULL without Welch. */
	double *curve_f_hz, *curve_q_psd;
	double *curve_psd[QCAR_ROAD_METRIC_COUNT];
	/* The exact value the reading and the warning are taken from:
	 * Lyapunov where there is one, else quadrature. */
	double exact[QCAR_ROAD_METRIC_COUNT];
	qcar_comfort comfort_first, comfort_last;   /* of exact body_acc_wk */
	double contact_loss_probability;            /* of exact tire_load_ratio */
	int contact_doubtful;          /* ratio > QCAR_ROAD_CONTACT_RATIO_MAX */
} qcar_road_result;

/* Computes every route into *result; release it with
 * qcar_road_result_free, on failure too.  err (may be NULL) names the
 * fault: "vehicle" (the status of qcar_vehicle_validate), "c"
 * (QCAR_ENONFINITE: C = 0 has no finite random response), a field of
 * qcar_road_check ("gd0", "speed", "waviness", "band"; QCAR_ERANGE), of
 * qcar_road_simulate ("duration", "dt"), or the stage that failed
 * ("lyapunov", "quadrature", "simulation", "synthesis", "Wk", "welch",
 * "psd": QCAR_ENOMEM for the analytic PSDs).  Every input is judged before any route runs.  QCAR_EINVAL with field
 * NULL for NULL arguments. */
QCAR_API qcar_status qcar_road_study(const qcar_vehicle *vehicle, const qcar_road_options *options,
                                     qcar_road_result *result, qcar_error *err);
/* Releases what result owns and empties it; NULL is a no-op. */
QCAR_API void qcar_road_result_free(qcar_road_result *result);
/* ---- end road ---- */

/* ---- the studies of any ride model (include/qcar/ride.h) ----
 * What `qcar bode`, `pulse` and `fft` compute for a model other than the
 * quarter car.  Outputs are indices into model->output; input is a
 * contact index, or -1 for the whole road with each contact delayed by
 * its position at speed_m_s (qcar_ride_delays).  Results own their arrays
 * (_free, NULL-safe); err names the option at fault. */

typedef struct qcar_ride_bode_options {
	double fmin_hz, fmax_hz;
	size_t points;               /* the log grid, both ends */
	const double *freq_hz;       /* instead of the grid when not NULL */
	size_t n_freq;
	int outputs[QCAR_RIDE_MAX_OUTPUT];
	size_t n_outputs;            /* 0: every output of the model */
	int input;                   /* -1: the whole road */
	double speed_m_s;
} qcar_ride_bode_options;

/* 0.1 to 100 Hz, 1000 points, every output, the whole road at 20 m/s. */
QCAR_API qcar_ride_bode_options qcar_ride_bode_defaults(void);

typedef struct qcar_ride_bode_result {
	size_t n, n_outputs;
	int outputs[QCAR_RIDE_MAX_OUTPUT];
	int input;
	double speed_m_s;
	double tau_s[QCAR_RIDE_MAX_CONTACT];
	int grid;                    /* 1: f_hz is the log grid; 0: the list given */
	double *f_hz;                /* [n] */
	/* [k * n + i]: output k at f_hz[i], from the closed form; phase
	 * unwrapped (qcar_phase_unwrap_deg). */
	double *mag, *db, *phase_deg;
	/* The modal form against the closed form over every frequency,
	 * output and contact: |H_modal - H_closed| / max over the contacts
	 * of |H_closed| of that output there. */
	double max_rel_diff;
} qcar_ride_bode_result;

QCAR_API qcar_status qcar_ride_bode_study(const qcar_ride *model,
                                          const qcar_ride_bode_options *o,
                                          qcar_ride_bode_result *r, qcar_error *err);
QCAR_API void qcar_ride_bode_result_free(qcar_ride_bode_result *r);

typedef struct qcar_ride_pulse_result {
	qcar_ride_pulse pulse;
	double speed_m_s;
	double tau_s[QCAR_RIDE_MAX_CONTACT];
	size_t n;                    /* samples */
	int ncontact, noutput;
	double *q;                   /* [k * ncontact + c] */
	double *y;                   /* [k * noutput + o] */
	/* Per output: peak |y| and its time, RMS over the record, and the
	 * modal route against the exact one, max |diff| over the peak. */
	double peak[QCAR_RIDE_MAX_OUTPUT], peak_t_s[QCAR_RIDE_MAX_OUTPUT];
	double rms[QCAR_RIDE_MAX_OUTPUT], modal_rel_diff[QCAR_RIDE_MAX_OUTPUT];
	double max_modal_rel_diff;
} qcar_ride_pulse_result;

/* QCAR_EINVAL (err->field "amplitude", "width", "start" (also at or
 * after the duration), "duration", "dt", "speed"), QCAR_ENOMEM,
 * QCAR_ENONFINITE, QCAR_ELAPACK.  qcar_ride_fft_study also refuses a
 * pulse that ends after the record at the last contact ("duration"). */
QCAR_API qcar_status qcar_ride_pulse_study(const qcar_ride *model, const qcar_ride_pulse *p,
                                           double speed_m_s, qcar_ride_pulse_result *r,
                                           qcar_error *err);
QCAR_API void qcar_ride_pulse_result_free(qcar_ride_pulse_result *r);

/* Bins above this fraction of the sampling rate are left out of the
 * checks of qcar_ride_fft_result: there the sampled edges alias. */
#define QCAR_RIDE_FFT_CHECK_FRACTION 0.02

typedef struct qcar_ride_fft_result {
	qcar_ride_pulse_result pulse;
	size_t bins;
	double *f_hz;                /* [bins] */
	/* [k * bins + i]: |dt DFT| of the record and |H Q| of the continuous
	 * transform (the response to the end of time), for the road at the
	 * foremost contact (k = 0), each output (k = 1 + o), then the
	 * displacement of each DOF (k = 1 + noutput + i, i < n_dof_records);
	 * pulse holds the records of the outputs and the DOFs alike. */
	double *fft, *analytic;
	/* Two differences per record over the bins up to f_check_hz, each
	 * over the largest |analytic| among the records of the same unit:
	 * sampling_diff, the DFT against the exact transform of the record
	 * itself (the modal response integrated in closed form from 0 to
	 * n dt): what sampling alone leaves; truncation, |H Q| against that
	 * exact record transform: what ending the record leaves. */
	double sampling_diff[1 + QCAR_RIDE_MAX_OUTPUT];
	double truncation[1 + QCAR_RIDE_MAX_OUTPUT];
	double f_check_hz;
	int n_dof_records;           /* DOFs after the outputs (as many as fit in 64) */
} qcar_ride_fft_result;

QCAR_API qcar_status qcar_ride_fft_study(const qcar_ride *model, const qcar_ride_pulse *p,
                                         double speed_m_s, qcar_ride_fft_result *r,
                                         qcar_error *err);
QCAR_API void qcar_ride_fft_result_free(qcar_ride_fft_result *r);

/* ---- the random road on any ride model: what `qcar road --model`
 * computes.  The rows of qcar_ride_road_rows by the three routes of
 * road.h: Lyapunov where it is exact (w = 2, no band, coherence
 * independent or identical, and the row one it can carry), quadrature
 * with its bound for every row, and the simulation; an infinite row is
 * INFINITY on the exact routes with why[] saying why, and has no
 * simulated value (what a finite record gives of it is not its RMS). */
typedef struct qcar_ride_road_options {
	qcar_road road;                /* class C at 20 m/s, w = 2, no band */
	qcar_coherence coherence;      /* isotropic */
	int simulate;                  /* 1 */
	qcar_road_sim_options sim;     /* sim.welch for the PSDs and the plot */
} qcar_ride_road_options;

QCAR_API qcar_ride_road_options qcar_ride_road_options_default(void);

typedef struct qcar_ride_road_result {
	qcar_ride_road_options options;
	qcar_road_class road_class;
	double velocity_psd;           /* the road velocity's PSD at n0, m^2/s */
	double tau_s[QCAR_RIDE_MAX_CONTACT];
	int tracks;                    /* distinct tracks among the contacts */
	int nrows;
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	qcar_ride_infinite why[QCAR_RIDE_ROAD_MAX_ROWS];
	int has_lyapunov;              /* the route applied (white road, coherence 0 or 1) */
	double lyapunov[QCAR_RIDE_ROAD_MAX_ROWS];   /* NaN where not exact */
	qcar_ride_road_quad quadrature;
	int has_simulation;
	qcar_ride_road_sim simulation; /* owned */
	/* The reference each row is judged against: Lyapunov where it has a
	 * value, else the quadrature. */
	double exact[QCAR_RIDE_ROAD_MAX_ROWS];
	/* ISO 2631-1 Annex C of each COMFORT row (valid where exact is finite). */
	qcar_comfort comfort_first[QCAR_RIDE_ROAD_MAX_ROWS], comfort_last[QCAR_RIDE_ROAD_MAX_ROWS];
	/* With sim.welch: the analytic PSDs at the Welch bins, psd_exact[r *
	 * n_psd + i] (simulation.f_hz), q_psd the road's there; and on
	 * QCAR_ROAD_PSD_CURVE_POINTS log-spaced frequencies curve_f_hz[i],
	 * curve_psd[r * QCAR_ROAD_PSD_CURVE_POINTS + i], curve_q_psd, and the
	 * coherence of the two tracks there, curve_rho (NaN for one track).
	 * One block, owned. */
	double *psd_exact, *q_psd;
	double *curve_f_hz, *curve_psd, *curve_q_psd, *curve_rho;
} qcar_ride_road_result;

/* The study of an assembled model.  err names the fault as
 * qcar_road_study does (the road's fields, "duration", "dt", or the
 * stage).  Release result with qcar_ride_road_result_free, on failure
 * too. */
QCAR_API qcar_status qcar_ride_road_study(const qcar_ride *model,
                                          const qcar_ride_road_options *options,
                                          qcar_ride_road_result *result, qcar_error *err);
QCAR_API void qcar_ride_road_result_free(qcar_ride_road_result *result);

#endif
