/* fmt_paper.c - what `qcar paper` prints of its study: the claims as CSV
 * and the full table. */
#include "cli.h"

#include <math.h>
#include <string.h>

static void csv_text(FILE *f, const char *text)
{
	if (!strpbrk(text, ",\"\n")) {
		fputs(text, f);
		return;
	}
	fputc('"', f);
	for (const char *p = text; *p; p++) {
		if (*p == '"')
			fputc('"', f);
		fputc(*p, f);
	}
	fputc('"', f);
}

void cli_paper_write_claims_csv(FILE *f, const qcar_paper_result *s)
{
	fprintf(f, "id,claim,paper_value,measured,verdict,criterion\n");
	for (int i = 0; i < QCAR_CLAIM_COUNT; i++) {
		const qcar_claim *c = &s->claims[i];
		const char *fields[] = { c->name, c->claim, c->paper_value, c->measured,
		                         qcar_verdict_name(c->verdict), c->criterion };
		for (size_t k = 0; k < 6; k++) {
			if (k)
				fputc(',', f);
			csv_text(f, fields[k]);
		}
		fputc('\n', f);
	}
}

static const char *sig_title(qcar_signal s)
{
	switch (s) {
	case QCAR_SIG_BODY:   return "body z2/q";
	case QCAR_SIG_WHEEL:  return "wheel z1/q";
	case QCAR_SIG_TRAVEL: return "travel (z2-z1)/q";
	case QCAR_SIG_TIRE:   return "tire (z1-q)/q";
	default:              return qcar_signal_name(s);
	}
}

void cli_paper_write_table(FILE *f, const qcar_paper_result *s)
{
	const qcar_vehicle *v = &s->vehicle;
	const qcar_modes *m = &s->modes;
	fprintf(f, "qcar paper: the quarter-car study of the paper, re-done and cross-checked\n\n");
	char num[QCAR_PARAM_COUNT][QCAR_NUMBER_FORMAT_MAX];
	fprintf(f, "1. Parameters\n"
	           "   m1 %s kg (wheel), m2 %s kg (body), K %s N/m, C %s N s/m, Kt %s N/m\n\n",
	        cli_echo_number(num[0], v->wheel_mass_kg), cli_echo_number(num[1], v->body_mass_kg),
	        cli_echo_number(num[2], v->spring_n_m), cli_echo_number(num[3], v->damping_ns_m),
	        cli_echo_number(num[4], v->tire_n_m));

	fprintf(f, "2. Modes (eigenvalues of A)\n"
	           "   mode  label       fn (Hz)   zeta (%%)  fd (Hz)   |body/wheel|  phase (deg)  body energy (%%)\n");
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &m->pole[i];
		if (p->im < 0.0)
			continue;
		char fn[24], zeta[24], fd[24], mag[24], phase[24];
		fprintf(f, "   %-5d %-11s %-9s %-9s %-9s %-13s %-12s %.2f\n", p->mode,
		        qcar_mode_label_name(p->label), cli_fit_number(fn, sizeof fn, p->fn_hz, 5, 9),
		        cli_fit_number(zeta, sizeof zeta, 100 * p->zeta, 4, 9),
		        cli_fit_number(fd, sizeof fd, p->fd_hz, 5, 9),
		        cli_fit_number(mag, sizeof mag, p->shape_mag, 4, 13),
		        cli_fit_number(phase, sizeof phase, p->shape_phase_deg, 4, 12),
		        100 * p->body_energy);
	}
	const qcar_undamped *u = &s->undamped;
	fprintf(f, "   undamped (C = 0): %s %.5g Hz, %s %.5g Hz; classical estimates: body "
	           "sqrt(K Kt/(K+Kt)/m2) %.5g Hz, wheel sqrt((K+Kt)/m1) %.5g Hz\n\n",
	        qcar_mode_label_name(u->label[0]), u->fn_hz[0], qcar_mode_label_name(u->label[1]),
	        u->fn_hz[1], u->body_estimate_hz, u->wheel_estimate_hz);

	fprintf(f, "3. Transmissibility peaks (%.3g to %.3g Hz)\n"
	           "   output             f_peak (Hz)  |H|         zeta_hp (%%)  nearest mode\n",
	        s->bode.fmin_hz, s->bode.fmax_hz);
	for (size_t i = 0; i < QCAR_PAPER_PEAK_OUTPUTS; i++) {
		if (s->n_peaks[i] == 0)
			fprintf(f, "   %-18s none\n", sig_title(s->peak_outputs[i]));
		for (size_t k = 0; k < s->n_peaks[i]; k++) {
			const qcar_peak *p = &s->peaks[i][k];
			const qcar_pole *near = qcar_modes_nearest(m, p->f_hz);
			char gain[24], zeta[16];
			if (p->unbounded)
				snprintf(gain, sizeof gain, "unbounded");
			else
				snprintf(gain, sizeof gain, "%.5g", p->gain);
			if (!p->unbounded && p->has_lo && p->has_hi)
				snprintf(zeta, sizeof zeta, "%.3g", 100 * p->zeta_hp);
			else
				snprintf(zeta, sizeof zeta, "-");
			fprintf(f, "   %-18s %-12.5g %-11s %-12s %s %.4g Hz, zeta %.3g %%\n",
			        k ? "" : sig_title(s->peak_outputs[i]), p->f_hz, gain, zeta,
			        near ? qcar_mode_label_name(near->label) : "-", near ? near->fn_hz : 0.0,
			        near ? 100 * near->zeta : 0.0);
		}
	}

	const qcar_pulse_result *pr = &s->pulse;
	const qcar_sim_summary *ps = &pr->summary;
	const qcar_signal_summary *body = &ps->signal[QCAR_SIG_BODY];
	const qcar_signal_summary *wheel = &ps->signal[QCAR_SIG_WHEEL];
	const qcar_signal_summary *bv = &ps->signal[QCAR_SIG_BODY_VEL];
	const qcar_signal_summary *wv = &ps->signal[QCAR_SIG_WHEEL_VEL];
	fprintf(f, "\n4. Pulse response (road pulse %.3g m from %.3g s to %.3g s, %.3g s, dt %.3g s, "
	           "exact zero-order hold)\n", pr->input.amplitude_m, pr->input.start_s,
	        ps->input_end_s, pr->duration_s, pr->dt_s);
	fprintf(f, "   body   peak %.5g m at %.4g s (%.1f%% above the input); flat (+-%.3g m) from "
	           "%.4g s; %d extrema outside the band after the pulse\n",
	        body->max, body->max_time_s, 100 * (body->max / pr->input.amplitude_m - 1),
	        body->settle_band, body->settle_time_s, body->extrema_outside_band);
	fprintf(f, "   wheel  peak %.5g m at %.4g s; flat from %.4g s; RMS |z - q|/a in the "
	           "pulse: wheel %.3g, body %.3g\n", wheel->max, wheel->max_time_s,
	        wheel->settle_time_s, ps->wheel_follow_rms, ps->body_follow_rms);
	fprintf(f, "   velocity  wheel peak %.4g m/s, RMS %.4g m/s; body peak %.4g m/s, RMS %.4g m/s\n",
	        fabs(wv->peak), wv->rms, fabs(bv->peak), bv->rms);

	const qcar_fft_result *ff = &s->fft;
	static const char *const rec[3] = { "road q", "body", "wheel" };
	fprintf(f, "\n5. Spectrum of the pulse response (|dt DFT| against |H(j2pif) Q(f)| up to %.3g Hz)\n",
	        ff->options.band_hz);
	for (int i = 0; i < 3; i++)
		fprintf(f, "   %-7s largest relative difference %.3g at %.4g Hz, limited by %s\n", rec[i],
		        ff->agreement[i].max_rel, ff->agreement[i].f_at_max_hz,
		        qcar_fft_limit_name(ff->limit[i]));
	if (ff->truncated)
		fprintf(f, "   warning: a response has not decayed by the end of the record\n");
	fprintf(f, "   modes identified from the FFT transmissibility:\n");
	for (size_t i = 0; i < ff->n_found; i++) {
		const qcar_identified_mode *im = &ff->found[i];
		const qcar_pole *near = qcar_modes_nearest(m, im->peak.f_hz);
		fprintf(f, "     %-10s f_peak %.5g Hz, zeta %.3g (|body/wheel| %.3g); eigen-analysis ",
		        qcar_mode_label_name(im->label), im->peak.f_hz, im->peak.zeta,
		        im->body_wheel_ratio);
		if (near)
			fprintf(f, "fd %.5g Hz, zeta %.3g\n", near->fd_hz, near->zeta);
		else
			fprintf(f, "none (no oscillatory mode)\n");
	}

	fprintf(f, "\n6. Sensitivity (analytic, from the characteristic polynomial; central "
	           "differences agree to %.2g)\n   mode       quantity       ", s->sens_diff);
	for (int k = 0; k < QCAR_PARAM_COUNT; k++)
		fprintf(f, "%-9s", qcar_param_name((qcar_param)k));
	fputc('\n', f);
	for (int i = 0, n = 0; i < QCAR_NSTATE && n < s->n_sens; i++) {
		const qcar_pole *p = &m->pole[i];
		if (p->im <= 0.0)
			continue;
		const qcar_sensitivity *se = &s->sens[n++];
		fprintf(f, "   %-10s d ln fn/d ln p ", qcar_mode_label_name(p->label));
		for (int k = 0; k < QCAR_PARAM_COUNT; k++)
			fprintf(f, "%-+9.3f", se->dln_fn[k]);
		fprintf(f, "\n   %-10s d zeta/d ln p  ", "");
		for (int k = 0; k < QCAR_PARAM_COUNT; k++)
			fprintf(f, "%-+9.3f", se->dzeta[k]);
		fputc('\n', f);
	}

	const qcar_evidence *e = &s->evidence;
	fprintf(f, "\n7. Cross-checks (each result against an independent route)\n");
	for (int i = 0; i < e->n_checks; i++)
		if (isnan(e->check[i].value))
			fprintf(f, "   %-50s %-10s bound %-8.3g missing evidence\n", e->check[i].name, "-",
			        e->check[i].bound);
		else
			fprintf(f, "   %-50s %-10.3g bound %-8.3g %s\n", e->check[i].name,
			        e->check[i].value, e->check[i].bound,
			        e->check[i].value <= e->check[i].bound ? "ok" : "FAILED");

	fprintf(f, "\n8. Claims of the paper\n");
	for (int i = 0; i < QCAR_CLAIM_COUNT; i++) {
		const qcar_claim *c = &s->claims[i];
		fprintf(f, "   %-13s %-12s %s\n", c->name, qcar_verdict_name(c->verdict), c->claim);
		fprintf(f, "   %-26s paper:     %s\n", "", c->paper_value);
		fprintf(f, "   %-26s measured:  %s\n", "", c->measured);
		fprintf(f, "   %-26s criterion: %s\n", "", c->criterion);
	}
}

