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
	 * independent route, and the bound it must meet. */
	int n_checks;
	struct {
		const char *name;    /* static string, e.g. "poles vs polynomial" */
		double value, bound;
	} check[8];
} qcar_evidence;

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
	const char *name;        /* the id of CLAIMS.md: "low_high", ... */
	const char *claim;       /* the paper's statement, short */
	char paper_value[80];    /* the paper's figure */
	char measured[320];      /* the measured figure(s) */
	char criterion[400];     /* the tolerance or rule that decided */
	qcar_verdict verdict;
} qcar_claim;

/* Judges every claim from e into out[0 .. QCAR_CLAIM_COUNT-1], in the
 * order of qcar_claim_id.  QCAR_EINVAL on NULL arguments. */
QCAR_API qcar_status qcar_claims_judge(const qcar_evidence *e,
                                       qcar_claim out[QCAR_CLAIM_COUNT]);

/* ---- bode: the frequency-response study of `qcar bode` ---- */
/* ---- end bode ---- */

/* ---- pulse: the time-response study of `qcar pulse` ---- */
/* ---- end pulse ---- */

/* ---- fft: the spectrum study of `qcar fft` ---- */
/* ---- end fft ---- */

/* ---- paper: the study of `qcar paper` ---- */
/* ---- end paper ---- */

#endif
