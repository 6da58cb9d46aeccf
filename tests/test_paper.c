/* test_paper.c - the study of `qcar paper` (qcar_paper_study and
 * qcar_paper_judge): its figures against the studies they come from and
 * against independent ones, the cross-checks with their named bounds, the
 * evidence rules, and its errors. */
#include <criterion/criterion.h>
#include <float.h>
#include <math.h>

#include "qcar.h"
#include "testutil.h"

/* The result is filled in place: it holds a pulse result, not to be
 * copied. */
static void table1(qcar_paper_result *r)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_error err;
	cr_assert_eq(qcar_paper_study(&v, r, &err), QCAR_OK, "%s: %s", err.field, err.message);
}

Test(paper_study, figures_come_from_their_studies)
{
	qcar_paper_result r;
	table1(&r);
	/* Peaks: qcar_freq_peaks on qcar bode's grid, body wheel travel tire. */
	const qcar_signal want[QCAR_PAPER_PEAK_OUTPUTS] = { QCAR_SIG_BODY, QCAR_SIG_WHEEL,
	                                                     QCAR_SIG_TRAVEL, QCAR_SIG_TIRE };
	for (int i = 0; i < QCAR_PAPER_PEAK_OUTPUTS; i++) {
		cr_assert_eq(r.peak_outputs[i], want[i]);
		qcar_peak pk[QCAR_FREQ_MAX_PEAKS];
		size_t n;
		cr_assert_eq(qcar_freq_peaks(&r.vehicle, want[i], 0.1, 100.0, 1000, pk,
		                             QCAR_FREQ_MAX_PEAKS, &n), QCAR_OK);
		cr_assert_eq(r.n_peaks[i], n);
		for (size_t j = 0; j < n; j++)
			cr_assert_eq(r.peaks[i][j].f_hz, pk[j].f_hz);
	}
	/* The frequency-response study: the contract's five outputs, the
	 * default grid, bode_diff its largest scaled difference in eps. */
	const qcar_signal five[QCAR_PAPER_BODE_OUTPUTS] = { QCAR_SIG_BODY, QCAR_SIG_WHEEL,
	                                                     QCAR_SIG_BODY_ACC, QCAR_SIG_TRAVEL,
	                                                     QCAR_SIG_TIRE };
	cr_assert_eq(r.bode.n_outputs, QCAR_PAPER_BODE_OUTPUTS);
	cr_assert_eq(r.bode.n, 1000);
	double worst = 0.0;
	for (int k = 0; k < QCAR_PAPER_BODE_OUTPUTS; k++) {
		cr_assert_eq(r.bode.outputs[k], five[k]);
		worst = fmax(worst, r.bode.max_conditioned[k] / DBL_EPSILON);
	}
	cr_assert_eq(r.bode_diff, worst);
	cr_assert(r.bode_diff > 0.0 && r.bode_diff <= QCAR_PAPER_BOUND_BODE_EPS);
	/* Two oscillatory modes, each with its sensitivities. */
	cr_assert_eq(r.n_sens, 2);
	cr_assert(r.sens_diff <= QCAR_PAPER_BOUND_SENS);
	/* The paper's pulse, summarised and checked, and its spectrum. */
	qcar_input paper = qcar_input_paper();
	cr_assert_eq(r.pulse.input.kind, QCAR_INPUT_PULSE);
	cr_assert_eq(r.pulse.input.amplitude_m, paper.amplitude_m);
	cr_assert_eq(r.pulse.dt_s, QCAR_PULSE_DEFAULT_DT_S);
	cr_assert_eq(r.pulse.duration_s, QCAR_PULSE_DEFAULT_DURATION_S);
	cr_assert(r.pulse.has_summary && r.pulse.has_checks);
	cr_assert_eq(r.pulse.modal_status, QCAR_OK);
	cr_assert_eq(r.fft.options.band_hz, QCAR_FFT_DEFAULT_BAND_HZ);
	cr_assert_eq(r.fft.n_found, 2);
	/* The claims are judged. */
	for (int i = 0; i < QCAR_CLAIM_COUNT; i++)
		cr_assert_eq(r.claims[i].id, (qcar_claim_id)i);
	cr_assert_eq(r.claims[QCAR_CLAIM_MODEL_VALID].verdict, QCAR_CONFIRMED);
	qcar_paper_result_free(&r);
}

/* The body's peak of the pulse response by an independent route (the
 * modal solution), against the figure the study reports. */
Test(paper_study, body_peak_by_the_modal_solution)
{
	qcar_paper_result r;
	table1(&r);
	const double peak = tu_modal_body_peak(&r.vehicle);
	cr_assert(isfinite(peak), "the modal solution failed");
	const double got = r.pulse.summary.signal[QCAR_SIG_BODY].max;
	cr_assert(fabs(got - peak) <= QCAR_PAPER_BOUND_MODAL * peak, "%.17g vs %.17g", got, peak);
	cr_assert_eq(r.evidence.body_peak_m, got);
	qcar_paper_result_free(&r);
}

/* Eight cross-checks in their order, each with its named bound; all within
 * it for Table 1. */
Test(paper_study, cross_checks_and_their_bounds)
{
	qcar_paper_result r;
	table1(&r);
	const qcar_evidence *e = &r.evidence;
	static const char *const names[] = {
		"poles in the characteristic polynomial (eps)", "eigen residual (eps)",
		"trace and determinant of A", "Bode: closed form vs state space (eps x condition)",
		"pulse: exact vs modal solution", "pulse: exact vs Dormand-Prince (scaled)",
		"FFT vs H(j2pif)Q(f), body and wheel to 20 Hz",
		"sensitivity: analytic vs central differences",
	};
	const double bounds[] = {
		QCAR_PAPER_BOUND_POLY_EPS, QCAR_PAPER_BOUND_EIG_EPS, QCAR_PAPER_BOUND_TRACE_DET,
		QCAR_PAPER_BOUND_BODE_EPS, QCAR_PAPER_BOUND_MODAL, 0.0 /* below */,
		0.0 /* below */, QCAR_PAPER_BOUND_SENS,
	};
	cr_assert_eq(e->n_checks, 8);
	for (int i = 0; i < 8; i++) {
		cr_assert_str_eq(e->check[i].name, names[i]);
		if (i != 5 && i != 6)
			cr_assert_eq(e->check[i].bound, bounds[i]);
		cr_assert(e->check[i].value <= e->check[i].bound, "%s: %g", names[i],
		          e->check[i].value);
	}
	cr_assert_eq(e->check[3].value, r.bode_diff);
	cr_assert_eq(e->check[4].value, r.pulse.modal.max_rel_diff);
	/* Dormand-Prince, scaled: never more than the unscaled figure, and its
	 * bound at least the fixed one; the FFT's at least its own. */
	cr_assert_leq(e->check[5].value, r.pulse.dopri.max_rel_diff);
	cr_assert_geq(e->check[5].bound, QCAR_PAPER_BOUND_DOPRI);
	cr_assert_geq(e->check[6].bound, QCAR_PAPER_BOUND_FFT);
	cr_assert_eq(e->check[6].value, fmax(r.fft.agreement[QCAR_FFT_BODY].max_rel,
	                                     r.fft.agreement[QCAR_FFT_WHEEL].max_rel));
	cr_assert_eq(e->check[7].value, r.sens_diff);
	cr_assert_eq(r.claims[QCAR_CLAIM_MODEL_VALID].verdict, QCAR_CONFIRMED);
	/* A check beyond its bound leaves the model claim open. */
	r.fft.agreement[QCAR_FFT_BODY].max_rel = 2 * QCAR_PAPER_BOUND_FFT;
	cr_assert_eq(qcar_paper_judge(&r), QCAR_OK);
	cr_assert_eq(r.evidence.n_checks, 8);   /* gathered afresh, not appended */
	cr_assert_eq(r.claims[QCAR_CLAIM_MODEL_VALID].verdict, QCAR_INCONCLUSIVE);
	qcar_paper_result_free(&r);
}

/* The evidence: modes ascending, the highest peaks, the spectrum's modes
 * unless its record was truncated. */
Test(paper_study, evidence_rules)
{
	qcar_paper_result r;
	table1(&r);
	r.fft.n_found = 2;
	r.fft.found[0].label = QCAR_MODE_BODY;
	r.fft.found[0].peak.f_hz = 1.2;
	r.fft.found[1].label = QCAR_MODE_WHEEL_HOP;
	r.fft.found[1].peak.f_hz = 9.5;
	cr_assert_eq(qcar_paper_judge(&r), QCAR_OK);
	const qcar_evidence *e = &r.evidence;
	cr_assert_eq(e->n_oscillatory, 2);
	cr_assert(e->mode_fn_hz[0] < e->mode_fn_hz[1]);
	cr_assert_eq(e->mode_label[0], QCAR_MODE_BODY);
	cr_assert_eq(e->fft_body_hz, 1.2);
	cr_assert_eq(e->fft_wheel_hz, 9.5);
	double best = 0.0, f = 0.0;
	for (size_t j = 0; j < r.n_peaks[0]; j++)
		if (r.peaks[0][j].gain > best) {
			best = r.peaks[0][j].gain;
			f = r.peaks[0][j].f_hz;
		}
	cr_assert_eq(e->bode_body_peak_hz, f);
	cr_assert_eq(e->body_peak_m, r.pulse.summary.signal[QCAR_SIG_BODY].max);
	r.fft.truncated = 1;
	cr_assert_eq(qcar_paper_judge(&r), QCAR_OK);
	cr_assert_eq(r.evidence.fft_body_hz, 0.0);
	cr_assert_eq(r.evidence.fft_wheel_hz, 0.0);
	qcar_paper_result_free(&r);

	/* Undamped: the peaks are unbounded, no finite peak to rank. */
	qcar_vehicle v = qcar_vehicle_table1();
	v.damping_ns_m = 0.0;
	cr_assert_eq(qcar_paper_study(&v, &r, NULL), QCAR_OK);
	cr_assert_eq(r.evidence.bode_body_peak_hz, 0.0);
	cr_assert_eq(r.evidence.bode_wheel_peak_hz, 0.0);
	cr_assert(r.evidence.bode_body_unbounded && r.evidence.bode_wheel_unbounded);
	cr_assert_not_null(strstr(r.claims[QCAR_CLAIM_LOW_HIGH].measured,
	                          "Bode peaks body unbounded, wheel unbounded"));
	qcar_paper_result_free(&r);
}

Test(paper_study, errors)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_paper_result r;
	qcar_error err;
	cr_assert_eq(qcar_paper_study(NULL, &r, &err), QCAR_EINVAL);
	cr_assert_str_eq(err.field, "paper");
	cr_assert_eq(qcar_paper_study(&v, NULL, &err), QCAR_EINVAL);
	cr_assert_eq(qcar_paper_study(&v, NULL, NULL), QCAR_EINVAL);
	cr_assert_eq(qcar_paper_judge(NULL), QCAR_EINVAL);
	v.body_mass_kg = -1.0;
	cr_assert_eq(qcar_paper_study(&v, &r, &err), QCAR_EBODY_MASS);
	cr_assert_str_eq(err.field, "vehicle");
	cr_assert_str_eq(err.message, "");
	cr_assert_null(r.bode.f_hz);
	cr_assert_null(r.fft.f_hz);
	v = qcar_vehicle_table1();
	v.wheel_mass_kg = 1e-310;   /* K / m1 overflows: no model */
	cr_assert_eq(qcar_paper_study(&v, &r, &err), QCAR_ENONFINITE);
	cr_assert_str_eq(err.field, "vehicle");
	qcar_paper_result_free(NULL);
	qcar_paper_result_free(&r);
}

/* Every cross-check is judged in units of the conditioning of what it
 * compares, so that only a wrong result fails it: Kt = 1e9 (closed form vs
 * state space 2.4e-9 relative for right results), masses 1000:1 with
 * C = 1 N s/m (Dormand-Prince 2.6e-5 of the travel's peak, travel a small
 * difference of large displacements; 4.7e-7 with K = 22000), a stiff tire
 * beside a 2 kg wheel (the wheel-hop mode far above the Nyquist frequency
 * aliases the FFT).  No check FAILS for any of them. */
Test(paper_study, no_check_fails_for_right_results, .timeout = 120)
{
	const double veh[][5] = {
		{ 40.0, 300.0, 20000.0, 1520.0, 1e9 },
		{ 45.4, 317.5, 22000.0, 5e4, 1e9 },
		{ 1000.0, 1.0, 1e6, 1.0, 1000.0 },
		{ 1000.0, 1.0, 22000.0, 1.0, 1000.0 },
		{ 5000.0, 5.0, 22000.0, 1520.0, 192000.0 },
		{ 1.97977, 6.92422, 1962.82, 21.6425, 4.99152e+09 },
		{ 4.07398, 1080.52, 1557.22, 27897.5, 1.73002e+09 },
	};
	for (size_t i = 0; i < sizeof veh / sizeof veh[0]; i++) {
		qcar_vehicle v = { veh[i][0], veh[i][1], veh[i][2], veh[i][3], veh[i][4] };
		qcar_paper_result r;
		qcar_error err;
		cr_assert_eq(qcar_paper_study(&v, &r, &err), QCAR_OK, "%s", err.message);
		for (int k = 0; k < r.evidence.n_checks; k++) {
			const qcar_check *c = &r.evidence.check[k];
			cr_assert(isnan(c->value) || c->value <= c->bound, "vehicle %zu, %s: %g > %g", i,
			          c->name, c->value, c->bound);
		}
		cr_assert_neq(r.claims[QCAR_CLAIM_MODEL_VALID].verdict, QCAR_REFUTED, "vehicle %zu", i);
		qcar_paper_result_free(&r);
	}
}

/* The scaled bounds still catch a wrong result: each comparison perturbed
 * by what a real fault would make of it (closed form and state space
 * apart by 1000 times rounding, a Dormand-Prince sample off by 1e-4 of the
 * states' peaks, a spectrum off by 20 %) FAILS its check, on Table 1 and on the 1000:1
 * vehicle whose bounds are the widest. */
Test(paper_study, a_wrong_result_still_fails, .timeout = 120)
{
	qcar_vehicle vs[2] = { qcar_vehicle_table1(), { 1000.0, 1.0, 1e6, 1.0, 1000.0 } };
	for (int k = 0; k < 2; k++) {
		qcar_paper_result r;
		cr_assert_eq(qcar_paper_study(&vs[k], &r, NULL), QCAR_OK);
		const qcar_check *c = r.evidence.check;

		/* Bode: a difference 1000 times the largest that rounding made
		 * over 3000 random vehicles (1.4 eps x condition). */
		double saved = r.bode_diff;
		r.bode_diff = 1.4e3;
		cr_assert_eq(qcar_paper_judge(&r), QCAR_OK);
		cr_assert_gt(c[3].value, c[3].bound, "vehicle %d: a 1e-6 error passes Bode", k);
		r.bode_diff = saved;

		/* Dormand-Prince: body 1e-4 of the peak of every state away. */
		qcar_sim_check keep = r.pulse.dopri;
		r.pulse.dopri.max_diff[QCAR_SIG_BODY] = 1e-4 * (r.pulse.dopri.max_abs[QCAR_SIG_WHEEL] +
		                                                 r.pulse.dopri.max_abs[QCAR_SIG_BODY] +
		                                                 r.pulse.dopri.max_abs[QCAR_SIG_WHEEL_VEL] +
		                                                 r.pulse.dopri.max_abs[QCAR_SIG_BODY_VEL]);
		cr_assert_eq(qcar_paper_judge(&r), QCAR_OK);
		cr_assert_gt(c[5].value, c[5].bound, "vehicle %d: %g <= %g", k, c[5].value, c[5].bound);
		r.pulse.dopri = keep;

		/* FFT (Table 1 only: the other record is truncated, no evidence). */
		if (!r.fft.truncated) {
			r.fft.agreement[QCAR_FFT_BODY].max_rel += 0.2;
			cr_assert_eq(qcar_paper_judge(&r), QCAR_OK);
			cr_assert_gt(c[6].value, c[6].bound, "vehicle %d", k);
		}
		cr_assert_eq(r.claims[QCAR_CLAIM_MODEL_VALID].verdict, QCAR_INCONCLUSIVE);
		qcar_paper_result_free(&r);
	}
}

/* A truncated record cannot match H Q however right both are: the FFT
 * check is missing evidence, not FAILED, and model_valid stays
 * inconclusive; the truncation is the fft study's own verdict. */
Test(paper_study, truncated_record_is_missing_evidence, .timeout = 60)
{
	static const double c[] = { 5e4, 1e-9 };
	for (size_t k = 0; k < 3; k++) {
		qcar_vehicle v = qcar_vehicle_table1();
		if (k < 2) {
			v.damping_ns_m = c[k];
		} else {   /* m1 >> m2 */
			v.wheel_mass_kg = 500;
			v.body_mass_kg = 50;
			v.spring_n_m = 20000;
			v.damping_ns_m = 1000;
			v.tire_n_m = 200000;
		}
		qcar_paper_result r;
		cr_assert_eq(qcar_paper_study(&v, &r, NULL), QCAR_OK);
		cr_assert(r.fft.truncated, "vehicle %zu: record expected truncated", k);
		const qcar_evidence *e = &r.evidence;
		int found = 0;
		for (int i = 0; i < e->n_checks; i++)
			if (strstr(e->check[i].name, "FFT vs")) {
				found = 1;
				cr_assert(isnan(e->check[i].value), "vehicle %zu: FFT check %g, not missing", k,
				          e->check[i].value);
			}
		cr_assert(found);
		const qcar_claim *mv = &r.claims[QCAR_CLAIM_COUNT - 1];
		cr_assert_str_eq(mv->name, "model_valid");
		cr_assert_eq(mv->verdict, QCAR_INCONCLUSIVE);
		cr_assert_not_null(strstr(mv->measured, "missing"), "%s", mv->measured);
		qcar_paper_result_free(&r);
	}
	/* Table 1 decays within its record: every check is a comparison. */
	qcar_paper_result t;
	table1(&t);
	cr_assert(!t.fft.truncated);
	for (int i = 0; i < t.evidence.n_checks; i++)
		cr_assert(!isnan(t.evidence.check[i].value));
	qcar_paper_result_free(&t);
}

/* The modal check's bound grows with eps ||A|| T: stiff vehicles whose two
 * exact routes agree to rounding pass it; Table 1 keeps the fixed bound. */
Test(paper_study, modal_bound_scales_with_the_norm_of_a, .timeout = 60)
{
	qcar_vehicle vs[2] = { qcar_vehicle_table1(), qcar_vehicle_table1() };
	vs[0].wheel_mass_kg = 1000;
	vs[0].body_mass_kg = 1;
	vs[0].spring_n_m = 1e6;
	vs[0].damping_ns_m = 1;
	vs[0].tire_n_m = 1000;
	vs[1].damping_ns_m = 1e-9;
	vs[1].tire_n_m = 1e9;
	for (int k = 0; k < 2; k++) {
		qcar_paper_result r;
		cr_assert_eq(qcar_paper_study(&vs[k], &r, NULL), QCAR_OK);
		const qcar_check *c = &r.evidence.check[4];
		cr_assert_str_eq(c->name, "pulse: exact vs modal solution");
		cr_assert_gt(c->value, QCAR_PAPER_BOUND_MODAL, "vehicle %d: the fixed bound would fail", k);
		cr_assert_leq(c->value, c->bound, "vehicle %d: %g > %g", k, c->value, c->bound);
		cr_assert_lt(c->bound, 1e-5, "still a rounding-sized bound");
		qcar_paper_result_free(&r);
	}
	qcar_paper_result t;
	table1(&t);
	cr_assert_eq(t.evidence.check[4].bound, QCAR_PAPER_BOUND_MODAL);
	qcar_paper_result_free(&t);
}
