/* test_claims.c - each verdict follows the numbers it is given. */
#include <criterion/criterion.h>

#include "testutil.h"
#include "qcar.h"

/* Figures of the shape a Table 1 study produces (typed from physics
 * expectations, not from qcar's output: only the logic is under test). */
static qcar_evidence typical(void)
{
	qcar_evidence e;
	memset(&e, 0, sizeof e);
	e.n_oscillatory = 2;
	e.mode_fn_hz[0] = 1.3;
	e.mode_fn_hz[1] = 10.8;
	e.mode_label[0] = QCAR_MODE_BODY;
	e.mode_label[1] = QCAR_MODE_WHEEL_HOP;
	e.mode_body_energy[0] = 0.99;
	e.mode_body_energy[1] = 0.03;
	e.bode_body_peak_hz = 1.3;
	e.bode_wheel_peak_hz = 10.0;
	e.fft_body_hz = 1.3;
	e.fft_wheel_hz = 10.5;
	e.pulse_amplitude_m = 0.8;
	e.pulse_start_s = 1.0;
	e.pulse_end_s = 2.0;
	e.body_peak_m = 1.2;
	e.body_settle_s = 3.8;
	e.settle_band_m = 0.016;
	e.body_extrema_after_end = 7;
	e.wheel_follow_rms = 0.1;
	e.body_follow_rms = 0.4;
	e.wheel_settle_s = 2.4;
	e.wheel_vel_peak = 20.0;
	e.body_vel_peak = 3.0;
	e.wheel_vel_rms = 3.0;
	e.body_vel_rms = 1.0;
	cr_assert_eq(qcar_evidence_add_check(&e, "a", 1.0, 100.0), QCAR_OK);
	cr_assert_eq(qcar_evidence_add_check(&e, "b", 1e-12, 1e-9), QCAR_OK);
	return e;
}

static qcar_verdict verdict(qcar_evidence e, qcar_claim_id id)
{
	qcar_claim c[QCAR_CLAIM_COUNT];
	cr_assert_eq(qcar_claims_judge(&e, c), QCAR_OK);
	cr_assert_eq(c[id].id, id);
	cr_assert(c[id].measured[0] && c[id].criterion[0] && c[id].paper_value[0]);
	return c[id].verdict;
}

Test(claims, typical_figures_confirm_everything)
{
	qcar_claim c[QCAR_CLAIM_COUNT];
	qcar_evidence e = typical();
	cr_assert_eq(qcar_claims_judge(&e, c), QCAR_OK);
	const char *ids[] = { "low_high", "body_peak", "body_settle", "wheel_follows",
	                      "wheel_faster", "model_valid" };
	for (int i = 0; i < QCAR_CLAIM_COUNT; i++) {
		cr_assert_str_eq(c[i].name, ids[i]);
		cr_assert_eq(c[i].verdict, QCAR_CONFIRMED, "%s: %s / %s", c[i].name, c[i].measured,
		             c[i].criterion);
	}
	cr_assert_eq(qcar_claims_judge(NULL, c), QCAR_EINVAL);
	cr_assert_eq(qcar_claims_judge(&e, NULL), QCAR_EINVAL);
	cr_assert_str_eq(qcar_verdict_name(QCAR_INCONCLUSIVE), "inconclusive");
	cr_assert_null(qcar_verdict_name((qcar_verdict)9));
}

Test(claims, low_high_follows_its_three_pieces)
{
	qcar_evidence e = typical();
	/* Modes trade places: the low mode is the wheel's. */
	e.mode_label[0] = QCAR_MODE_WHEEL_HOP;
	e.mode_label[1] = QCAR_MODE_BODY;
	e.bode_body_peak_hz = 10.0;
	e.bode_wheel_peak_hz = 1.3;
	e.fft_body_hz = 10.0;
	e.fft_wheel_hz = 1.3;
	cr_assert_eq(verdict(e, QCAR_CLAIM_LOW_HIGH), QCAR_REFUTED);
	/* One piece disagrees: open. */
	e = typical();
	e.fft_wheel_hz = 1.4;
	cr_assert_eq(verdict(e, QCAR_CLAIM_LOW_HIGH), QCAR_INCONCLUSIVE);
	/* Merged: one oscillatory mode, body and wheel peaks together. */
	e = typical();
	e.n_oscillatory = 1;
	e.bode_body_peak_hz = e.bode_wheel_peak_hz = 3.6;
	e.fft_body_hz = e.fft_wheel_hz = 3.6;
	cr_assert_eq(verdict(e, QCAR_CLAIM_LOW_HIGH), QCAR_REFUTED);
	/* Missing evidence cannot confirm; two contradictions and no support
	 * refute even with the third piece missing. */
	e = typical();
	e.fft_body_hz = 0.0;
	cr_assert_eq(verdict(e, QCAR_CLAIM_LOW_HIGH), QCAR_INCONCLUSIVE);
	e.n_oscillatory = 1;
	e.bode_wheel_peak_hz = e.bode_body_peak_hz;
	cr_assert_eq(verdict(e, QCAR_CLAIM_LOW_HIGH), QCAR_REFUTED);
	e.bode_wheel_peak_hz = 0.0;   /* one contradiction only */
	cr_assert_eq(verdict(e, QCAR_CLAIM_LOW_HIGH), QCAR_INCONCLUSIVE);
}

Test(claims, body_peak_thresholds)
{
	qcar_evidence e = typical();
	e.body_peak_m = 1.25 * 1.09;
	cr_assert_eq(verdict(e, QCAR_CLAIM_BODY_PEAK), QCAR_CONFIRMED);
	e.body_peak_m = 1.25 * 0.85;
	cr_assert_eq(verdict(e, QCAR_CLAIM_BODY_PEAK), QCAR_INCONCLUSIVE);
	e.body_peak_m = 1.25 * 0.7;
	cr_assert_eq(verdict(e, QCAR_CLAIM_BODY_PEAK), QCAR_REFUTED);
	e.body_peak_m = 0.79;   /* no overshoot */
	cr_assert_eq(verdict(e, QCAR_CLAIM_BODY_PEAK), QCAR_REFUTED);
}

Test(claims, settle_follows_time_and_count)
{
	qcar_evidence e = typical();
	e.body_settle_s = 4.4;
	cr_assert_eq(verdict(e, QCAR_CLAIM_BODY_SETTLE), QCAR_CONFIRMED);
	e.body_extrema_after_end = 11;   /* 5.5 oscillations */
	cr_assert_eq(verdict(e, QCAR_CLAIM_BODY_SETTLE), QCAR_INCONCLUSIVE);
	e.body_extrema_after_end = 2;    /* 1 oscillation */
	cr_assert_eq(verdict(e, QCAR_CLAIM_BODY_SETTLE), QCAR_REFUTED);
	e = typical();
	e.body_settle_s = 6.0;
	cr_assert_eq(verdict(e, QCAR_CLAIM_BODY_SETTLE), QCAR_REFUTED);
}

Test(claims, wheel_claims)
{
	qcar_evidence e = typical();
	e.wheel_follow_rms = 0.3;   /* better than the body, not by half */
	cr_assert_eq(verdict(e, QCAR_CLAIM_WHEEL_FOLLOWS), QCAR_INCONCLUSIVE);
	e.wheel_follow_rms = 0.45;  /* worse than the body */
	cr_assert_eq(verdict(e, QCAR_CLAIM_WHEEL_FOLLOWS), QCAR_REFUTED);
	e = typical();
	e.wheel_settle_s = e.body_settle_s + 0.1;   /* slower than the body */
	cr_assert_eq(verdict(e, QCAR_CLAIM_WHEEL_FOLLOWS), QCAR_REFUTED);

	e = typical();
	e.wheel_vel_rms = 0.5;
	cr_assert_eq(verdict(e, QCAR_CLAIM_WHEEL_FASTER), QCAR_INCONCLUSIVE);
	e.wheel_vel_peak = 1.0;
	cr_assert_eq(verdict(e, QCAR_CLAIM_WHEEL_FASTER), QCAR_REFUTED);
}

Test(claims, model_valid_needs_every_check)
{
	qcar_evidence e = typical();
	e.check[1].value = 1e-3;
	cr_assert_eq(verdict(e, QCAR_CLAIM_MODEL_VALID), QCAR_INCONCLUSIVE);
	e.n_checks = 0;
	cr_assert_eq(verdict(e, QCAR_CLAIM_MODEL_VALID), QCAR_INCONCLUSIVE);
}

/* The check array is bounded: a check beyond QCAR_EVIDENCE_MAX_CHECKS is
 * refused and changes nothing; a count out of range is refused by both. */
Test(claims, checks_are_bounded)
{
	qcar_evidence e = typical();
	cr_assert_eq(e.n_checks, 2);
	cr_assert_str_eq(e.check[1].name, "b");
	cr_assert_eq(e.check[1].value, 1e-12);
	cr_assert_eq(e.check[1].bound, 1e-9);
	while (e.n_checks < QCAR_EVIDENCE_MAX_CHECKS)
		cr_assert_eq(qcar_evidence_add_check(&e, "more", 0.5, 1.0), QCAR_OK);
	qcar_evidence full = e;
	cr_assert_eq(qcar_evidence_add_check(&e, "one too many", 2.0, 1.0), QCAR_ERANGE);
	cr_assert_eq(memcmp(&e, &full, sizeof e), 0);
	qcar_claim c[QCAR_CLAIM_COUNT];
	cr_assert_eq(qcar_claims_judge(&e, c), QCAR_OK);
	cr_assert_eq(c[QCAR_CLAIM_MODEL_VALID].verdict, QCAR_CONFIRMED);
	char want[64];
	snprintf(want, sizeof want, "%d of %d cross-checks within bounds", QCAR_EVIDENCE_MAX_CHECKS,
	         QCAR_EVIDENCE_MAX_CHECKS);
	cr_assert(strstr(c[QCAR_CLAIM_MODEL_VALID].measured, want), "%s",
	          c[QCAR_CLAIM_MODEL_VALID].measured);

	cr_assert_eq(qcar_evidence_add_check(NULL, "x", 0.0, 1.0), QCAR_EINVAL);
	e = typical();
	cr_assert_eq(qcar_evidence_add_check(&e, NULL, 0.0, 1.0), QCAR_EINVAL);
	cr_assert_eq(e.n_checks, 2);
	e.n_checks = QCAR_EVIDENCE_MAX_CHECKS + 1;
	cr_assert_eq(qcar_evidence_add_check(&e, "x", 0.0, 1.0), QCAR_EINVAL);
	cr_assert_eq(qcar_claims_judge(&e, c), QCAR_EINVAL);
	e.n_checks = -1;
	cr_assert_eq(qcar_evidence_add_check(&e, "x", 0.0, 1.0), QCAR_EINVAL);
	cr_assert_eq(qcar_claims_judge(&e, c), QCAR_EINVAL);
}

/* A peak that does not exist is "none" (or "unbounded", C = 0), never
 * "0 Hz" as if measured, and counts as missing evidence. */
Test(claims, missing_peaks_are_said_to_be_missing)
{
	qcar_evidence e = typical();
	e.fft_body_hz = 0.0;
	e.fft_wheel_hz = 0.0;
	e.bode_body_peak_hz = e.bode_wheel_peak_hz = 0.0;
	e.bode_body_unbounded = e.bode_wheel_unbounded = 1;
	qcar_claim c[QCAR_CLAIM_COUNT];
	cr_assert_eq(qcar_claims_judge(&e, c), QCAR_OK);
	const qcar_claim *lh = &c[QCAR_CLAIM_LOW_HIGH];
	cr_expect_null(strstr(lh->measured, " 0 Hz"), "%s", lh->measured);
	cr_expect_not_null(strstr(lh->measured, "Bode peaks body unbounded, wheel unbounded"), "%s",
	                   lh->measured);
	cr_expect_not_null(strstr(lh->measured, "FFT body none, wheel none"), "%s", lh->measured);
	cr_expect_not_null(strstr(lh->criterion, "1 support, 0 contradict, 2 missing"), "%s",
	                   lh->criterion);
	cr_expect_eq(lh->verdict, QCAR_INCONCLUSIVE);
}
