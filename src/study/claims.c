/* claims.c - verdicts on the paper's claims from measured figures. */
#include "core/core_private.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *qcar_verdict_name(qcar_verdict verdict)
{
	switch (verdict) {
	case QCAR_CONFIRMED:    return "confirmed";
	case QCAR_REFUTED:      return "refuted";
	case QCAR_INCONCLUSIVE: return "inconclusive";
	}
	return NULL;
}

/* A measured frequency as text: "none" when it was not found (0) and
 * "unbounded" for an undamped resonance, never "0 Hz" as if measured. */
static const char *hz_text(double hz, int unbounded, char buf[24])
{
	if (unbounded)
		return "unbounded";
	if (!(hz > 0.0))
		return "none";
	snprintf(buf, 24, "%.3g Hz", hz);
	return buf;
}

/* One piece of low_high evidence: +1 supports, -1 contradicts, 0 missing. */
static int separation_vote(double body_side_hz, double wheel_side_hz)
{
	if (!(body_side_hz > 0.0) || !(wheel_side_hz > 0.0))
		return 0;
	return wheel_side_hz >= QCAR_CLAIM_SEPARATION * body_side_hz ? 1 : -1;
}

/* Confirmed only when every piece supports; refuted when none supports and
 * at least two contradict; anything else is open. */
static qcar_verdict from_votes(int support, int against, int missing)
{
	if (against == 0 && missing == 0)
		return QCAR_CONFIRMED;
	if (support == 0 && against >= 2)
		return QCAR_REFUTED;
	return QCAR_INCONCLUSIVE;
}

static void judge_low_high(const qcar_evidence *e, qcar_claim *c)
{
	/* Mode shapes: two oscillatory modes, the lower one the body's. */
	int shapes;
	if (e->n_oscillatory < 2)
		shapes = -1;   /* one oscillation or none: there are not two parts */
	else if (e->mode_label[0] == QCAR_MODE_BODY && e->mode_label[1] == QCAR_MODE_WHEEL_HOP)
		shapes = separation_vote(e->mode_fn_hz[0], e->mode_fn_hz[1]);
	else
		shapes = -1;
	int bode = separation_vote(e->bode_body_peak_hz, e->bode_wheel_peak_hz);
	int fft = separation_vote(e->fft_body_hz, e->fft_wheel_hz);
	int votes[3] = { shapes, bode, fft }, support = 0, against = 0, missing = 0;
	for (int i = 0; i < 3; i++) {
		support += votes[i] > 0;
		against += votes[i] < 0;
		missing += votes[i] == 0;
	}
	c->verdict = from_votes(support, against, missing);
	snprintf(c->paper_value, sizeof c->paper_value, "body low, wheel high");
	char shape_txt[96];
	if (e->n_oscillatory >= 2)
		snprintf(shape_txt, sizeof shape_txt, "modes %.3g Hz %s (%.1f%% body), %.3g Hz %s",
		         e->mode_fn_hz[0], qcar_mode_label_name(e->mode_label[0]),
		         100.0 * e->mode_body_energy[0], e->mode_fn_hz[1],
		         qcar_mode_label_name(e->mode_label[1]));
	else
		snprintf(shape_txt, sizeof shape_txt, "%d oscillatory mode%s", e->n_oscillatory,
		         e->n_oscillatory == 1 ? "" : "s");
	char t[4][24];
	snprintf(c->measured, sizeof c->measured,
	         "%s; Bode peaks body %s, wheel %s; FFT body %s, wheel %s", shape_txt,
	         hz_text(e->bode_body_peak_hz, e->bode_body_unbounded, t[0]),
	         hz_text(e->bode_wheel_peak_hz, e->bode_wheel_unbounded, t[1]),
	         hz_text(e->fft_body_hz, 0, t[2]), hz_text(e->fft_wheel_hz, 0, t[3]));
	snprintf(c->criterion, sizeof c->criterion,
	         "3 independent pieces (mode shapes, Bode peaks, FFT of pulse responses): %d "
	         "support, %d contradict, %d missing; support = wheel-side frequency >= %.1fx "
	         "body-side and, for shapes, low mode labelled body; confirmed if all 3 support, "
	         "refuted if none does and 2 or more contradict",
	         support, against, missing, QCAR_CLAIM_SEPARATION);
}

static void judge_body_peak(const qcar_evidence *e, qcar_claim *c)
{
	double rel = fabs(e->body_peak_m - QCAR_PAPER_BODY_PEAK_M) / QCAR_PAPER_BODY_PEAK_M;
	int overshoot = e->body_peak_m > e->pulse_amplitude_m;
	if (overshoot && rel <= QCAR_CLAIM_PEAK_TOL)
		c->verdict = QCAR_CONFIRMED;
	else if (!overshoot || rel > QCAR_CLAIM_PEAK_REFUTE)
		c->verdict = QCAR_REFUTED;
	else
		c->verdict = QCAR_INCONCLUSIVE;
	snprintf(c->paper_value, sizeof c->paper_value, "about %.2f m, above the %.2g m input",
	         QCAR_PAPER_BODY_PEAK_M, e->pulse_amplitude_m);
	snprintf(c->measured, sizeof c->measured, "%.4g m (%+.1f%% vs paper; %.0f%% above input)",
	         e->body_peak_m, 100.0 * (e->body_peak_m / QCAR_PAPER_BODY_PEAK_M - 1.0),
	         100.0 * (e->body_peak_m / e->pulse_amplitude_m - 1.0));
	snprintf(c->criterion, sizeof c->criterion,
	         "confirmed if above the input and within %.0f%% of %.2f m; refuted if not above "
	         "the input or off by more than %.0f%%",
	         100 * QCAR_CLAIM_PEAK_TOL, QCAR_PAPER_BODY_PEAK_M, 100 * QCAR_CLAIM_PEAK_REFUTE);
}

static void judge_body_settle(const qcar_evidence *e, qcar_claim *c)
{
	double dt = fabs(e->body_settle_s - QCAR_PAPER_SETTLE_S);
	double osc = e->body_extrema_after_end / 2.0;
	double dn = fabs(osc - QCAR_PAPER_OSCILLATIONS);
	if (dt <= QCAR_CLAIM_SETTLE_TOL_S && dn <= QCAR_CLAIM_OSC_TOL)
		c->verdict = QCAR_CONFIRMED;
	else if (dt > QCAR_CLAIM_SETTLE_REFUTE_S || dn > QCAR_CLAIM_OSC_REFUTE)
		c->verdict = QCAR_REFUTED;
	else
		c->verdict = QCAR_INCONCLUSIVE;
	snprintf(c->paper_value, sizeof c->paper_value, "about %d oscillations, flat by %.1f s",
	         QCAR_PAPER_OSCILLATIONS, QCAR_PAPER_SETTLE_S);
	snprintf(c->measured, sizeof c->measured,
	         "%.3g oscillations (%d extrema) after the pulse ends; flat from %.3g s",
	         osc, e->body_extrema_after_end, e->body_settle_s);
	snprintf(c->criterion, sizeof c->criterion,
	         "flat = within +-%.3g m to the end; oscillation = 2 extrema outside the band; "
	         "confirmed within %.1f s and %.0f oscillation, refuted beyond %.1f s or %.0f",
	         e->settle_band_m, QCAR_CLAIM_SETTLE_TOL_S, QCAR_CLAIM_OSC_TOL,
	         QCAR_CLAIM_SETTLE_REFUTE_S, QCAR_CLAIM_OSC_REFUTE);
}

static void judge_wheel_follows(const qcar_evidence *e, qcar_claim *c)
{
	double wheel_after = fmax(e->wheel_settle_s - e->pulse_end_s, 0.0);
	double body_after = fmax(e->body_settle_s - e->pulse_end_s, 0.0);
	int follows = e->wheel_follow_rms <= QCAR_CLAIM_FOLLOW_RATIO * e->body_follow_rms;
	int fast = wheel_after <= QCAR_CLAIM_FOLLOW_RATIO * body_after;
	if (follows && fast)
		c->verdict = QCAR_CONFIRMED;
	else if (e->wheel_follow_rms >= e->body_follow_rms || wheel_after >= body_after)
		c->verdict = QCAR_REFUTED;
	else
		c->verdict = QCAR_INCONCLUSIVE;
	snprintf(c->paper_value, sizeof c->paper_value, "wheel like the road, decays fast after %.3g s",
	         e->pulse_end_s);
	snprintf(c->measured, sizeof c->measured,
	         "RMS |z - q|/a in the pulse: wheel %.3g, body %.3g; settled %.3g s (wheel) and "
	         "%.3g s (body) after it", e->wheel_follow_rms, e->body_follow_rms, wheel_after,
	         body_after);
	snprintf(c->criterion, sizeof c->criterion,
	         "band +-%.3g m; confirmed if the wheel's deviation and settling time are both at "
	         "most %.0f%% of the body's, refuted if either is no better than the body's",
	         e->settle_band_m, 100 * QCAR_CLAIM_FOLLOW_RATIO);
}

static void judge_wheel_faster(const qcar_evidence *e, qcar_claim *c)
{
	int peak = e->wheel_vel_peak > e->body_vel_peak;
	int rms = e->wheel_vel_rms > e->body_vel_rms;
	c->verdict = peak && rms ? QCAR_CONFIRMED : !peak && !rms ? QCAR_REFUTED : QCAR_INCONCLUSIVE;
	snprintf(c->paper_value, sizeof c->paper_value, "wheel velocity greater");
	snprintf(c->measured, sizeof c->measured,
	         "peak %.3g vs %.3g m/s (x%.2f); RMS %.3g vs %.3g m/s (x%.2f)", e->wheel_vel_peak,
	         e->body_vel_peak, e->wheel_vel_peak / e->body_vel_peak, e->wheel_vel_rms,
	         e->body_vel_rms, e->wheel_vel_rms / e->body_vel_rms);
	snprintf(c->criterion, sizeof c->criterion,
	         "confirmed if both peak and RMS of |z1'| exceed those of |z2'|, refuted if neither");
}

static void judge_model_valid(const qcar_evidence *e, qcar_claim *c)
{
	int failed = 0, missing = 0, worst = -1;
	double worst_ratio = 0.0;
	for (int i = 0; i < e->n_checks; i++) {
		if (isnan(e->check[i].value)) {
			missing++;   /* no comparison: neither within nor beyond */
			continue;
		}
		double ratio = e->check[i].value / e->check[i].bound;
		failed += !(e->check[i].value <= e->check[i].bound);
		if (worst < 0 || !(ratio <= worst_ratio)) {
			worst = i;
			worst_ratio = ratio;
		}
	}
	if (worst < 0)
		snprintf(c->measured, sizeof c->measured, "no cross-check was run");
	else
		snprintf(c->measured, sizeof c->measured,
		         "%d of %d cross-checks within bounds%s%.0d%s; closest to its bound: %s, %.3g "
		         "(bound %.3g)", e->n_checks - failed - missing, e->n_checks, missing ? ", " : "",
		         missing, missing ? " missing" : "", e->check[worst].name, e->check[worst].value,
		         e->check[worst].bound);
	/* A failed check says our numbers disagree, not that the model is
	 * wrong: it leaves the claim open rather than refuting it. */
	c->verdict = e->n_checks > 0 && failed == 0 && missing == 0 ? QCAR_CONFIRMED
	                                                             : QCAR_INCONCLUSIVE;
	snprintf(c->paper_value, sizeof c->paper_value, "feasible, effective, reliable");
	snprintf(c->criterion, sizeof c->criterion,
	         "confirmed only if every result agrees with its independent route within the "
	         "stated bound; a failed check leaves the claim inconclusive");
}

qcar_status qcar_evidence_add_check(qcar_evidence *e, const char *name, double value,
                                    double bound)
{
	if (!e || !name || e->n_checks < 0 || e->n_checks > QCAR_EVIDENCE_MAX_CHECKS)
		return QCAR_EINVAL;
	if (e->n_checks == QCAR_EVIDENCE_MAX_CHECKS)
		return QCAR_ERANGE;
	qcar_check *c = &e->check[e->n_checks++];
	c->name = name;
	c->value = value;
	c->bound = bound;
	return QCAR_OK;
}

qcar_status qcar_claims_judge(const qcar_evidence *e, qcar_claim out[QCAR_CLAIM_COUNT])
{
	if (!e || !out || e->n_checks < 0 || e->n_checks > QCAR_EVIDENCE_MAX_CHECKS)
		return QCAR_EINVAL;
	static const char *const names[QCAR_CLAIM_COUNT] = {
		"low_high", "body_peak", "body_settle", "wheel_follows", "wheel_faster", "model_valid",
	};
	static const char *const statements[QCAR_CLAIM_COUNT] = {
		"vibration has a low- and a high-frequency part: body low, wheel high",
		"body oscillates with more amplitude than the input, about 1.25",
		"about four damped oscillations, body flat by about 4.0 s",
		"wheel displacement looks like the road and decays rapidly after 2 s",
		"wheel velocity is greater than the body's and fluctuates more",
		"the model is feasible, effective and reliable",
	};
	void (*const judge[QCAR_CLAIM_COUNT])(const qcar_evidence *, qcar_claim *) = {
		judge_low_high, judge_body_peak, judge_body_settle,
		judge_wheel_follows, judge_wheel_faster, judge_model_valid,
	};
	for (int i = 0; i < QCAR_CLAIM_COUNT; i++) {
		memset(&out[i], 0, sizeof out[i]);
		out[i].id = (qcar_claim_id)i;
		out[i].name = names[i];
		out[i].claim = statements[i];
		judge[i](e, &out[i]);
	}
	return QCAR_OK;
}
