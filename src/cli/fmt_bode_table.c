/* fmt_bode_table.c - the table format of a frequency-response study: the
 * unit of each output, the summary (modes, peaks, cross-check) and the
 * data rows. */
#include "cli.h"

#include <float.h>
#include <math.h>

const char *cli_bode_unit(qcar_signal s)
{
	switch (s) {
	case QCAR_SIG_WHEEL_VEL: case QCAR_SIG_BODY_VEL: return "1/s";
	case QCAR_SIG_WHEEL_ACC: case QCAR_SIG_BODY_ACC: return "1/s^2";
	default: return "m/m";
	}
}

/* x rounded to 1/scale, without a "-0". */
static double tidy(double x, double scale)
{
	double y = nearbyint(x * scale) / scale;
	return y == 0.0 ? 0.0 : y;
}

static void write_modes(FILE *f, const qcar_bode_result *r)
{
	fprintf(f, "modes (eigenvalues of A, as qcar modes):\n");
	fprintf(f, "  mode  label       fn (Hz)     fd (Hz)     zeta (%%)\n");
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &r->modes.pole[i];
		if (p->im < 0.0)
			continue;
		char fn[24], fd[24];
		fprintf(f, "  %-5d %-11s %-11s %-11s %.4g\n", p->mode, qcar_mode_label_name(p->label),
		        cli_fit_number(fn, sizeof fn, p->fn_hz, 6, 11),
		        cli_fit_number(fd, sizeof fd, p->fd_hz, 6, 11), tidy(100.0 * p->zeta, 1e4));
	}
}

/* One line of the peaks table; returns 1 when the peak is unbounded. */
static int write_peak(FILE *f, const qcar_bode_result *r, qcar_signal s, const char *name,
                      const qcar_peak *p)
{
	char gain[32], db[16], lo[16], hi[16], zeta[16], mode[64];
	if (p->unbounded) {
		snprintf(gain, sizeof gain, "unbounded (C = 0)");
		snprintf(db, sizeof db, "-");
	} else {
		snprintf(gain, sizeof gain, "%.6g %s", p->gain, cli_bode_unit(s));
		snprintf(db, sizeof db, "%.2f", 20.0 * log10(p->gain));
	}
	char fpeak[24];
	if (p->has_lo)
		cli_fit_number(lo, sizeof lo, p->f_lo_hz, 6, 10);
	else
		snprintf(lo, sizeof lo, "-");
	if (p->has_hi)
		cli_fit_number(hi, sizeof hi, p->f_hi_hz, 6, 10);
	else
		snprintf(hi, sizeof hi, "-");
	if (p->has_lo && p->has_hi)
		snprintf(zeta, sizeof zeta, "%.2f %%", 100.0 * p->zeta_hp);
	else
		snprintf(zeta, sizeof zeta, "-");
	const qcar_pole *m = qcar_modes_nearest(&r->modes, p->f_hz);
	if (m)
		snprintf(mode, sizeof mode, "%s: %.6g, %.2f %%", qcar_mode_label_name(m->label),
		         m->fn_hz, tidy(100.0 * m->zeta, 100.0));
	else
		snprintf(mode, sizeof mode, "-");
	fprintf(f, "  %-10s %-12s %-18s %-8s %-10s %-10s %-9s %s\n", name,
	        cli_fit_number(fpeak, sizeof fpeak, p->f_hz, 9, 12), gain, db, lo, hi, zeta, mode);
	return p->unbounded;
}

static void write_peaks(FILE *f, const qcar_bode_result *r)
{
	fprintf(f, "\nresonance peaks of |H| (half-power points where |H| = peak/sqrt(2); "
	           "zeta_hp = (f_hi - f_lo)/(2 f_peak)):\n");
	fprintf(f, "  %-10s %-12s %-18s %-8s %-10s %-10s %-9s %s\n", "output", "f_peak (Hz)",
	        "|H| peak", "dB", "f_lo (Hz)", "f_hi (Hz)", "zeta_hp", "nearest mode: fn (Hz), zeta");
	int any_unbounded = 0;
	for (size_t k = 0; k < r->n_outputs; k++) {
		const qcar_signal s = r->outputs[k];
		const char *name = qcar_signal_name(s);
		if (r->n_peaks[k] == 0)
			fprintf(f, "  %-10s none between %g and %g Hz\n", name, r->fmin_hz, r->fmax_hz);
		for (size_t j = 0; j < r->n_peaks[k]; j++)
			any_unbounded |= write_peak(f, r, s, j ? "" : name, &r->peaks[k][j]);
	}
	if (any_unbounded)
		fprintf(f, "  (without damping |H| grows without bound at the undamped natural "
		           "frequencies)\n");
	fprintf(f, "  (\"-\": |H| does not fall to peak/sqrt(2) on that side before a valley, "
	           "f -> 0, or a factor 100 away)\n");
}

void cli_bode_write_summary(FILE *f, const qcar_bode_result *r)
{
	char vehicle[256];
	cli_vehicle_text(&r->vehicle, vehicle, sizeof vehicle);
	fprintf(f, "vehicle: %s\n", vehicle);
	fprintf(f, "peak search: %zu log-spaced frequencies from %g to %g Hz; peaks located to "
	           "better than %g relative\n\n", r->points, r->fmin_hz, r->fmax_hz,
	        QCAR_FREQ_PEAK_RTOL);
	write_modes(f, r);
	write_peaks(f, r);

	fprintf(f, "\nclosed form against state space C (sI - A)^-1 B + D over the %zu data rows:\n",
	        r->n);
	fprintf(f, "  %-10s %-24s %-12s %s\n", "output", "largest |dH|/|H|", "at (Hz)",
	        "largest |dH|/(|cS| |S^-1 x| + |d|)");
	for (size_t k = 0; k < r->n_outputs; k++) {
		char rel[32];
		snprintf(rel, sizeof rel, "%.3g (%.3g eps)", r->max_rel[k], r->max_rel[k] / DBL_EPSILON);
		fprintf(f, "  %-10s %-24s %-12.6g %.3g eps\n", qcar_signal_name(r->outputs[k]), rel,
		        r->max_rel_f_hz[k], r->max_scaled[k] / DBL_EPSILON);
	}
	fprintf(f, "  (x the state vector, S the balancing scale: the solve errs by about eps |S^-1 x| "
	           "times the\n   condition of jwI - A, so |dH|/|H| grows where the output is small "
	           "beside the state,\n   and both grow near a lightly damped pole)\n");
}

void cli_bode_write_table(FILE *f, const qcar_bode_result *r)
{
	fprintf(f, "%-13s", "f (Hz)");
	for (size_t k = 0; k < r->n_outputs; k++) {
		const qcar_signal s = r->outputs[k];
		char head[48];
		snprintf(head, sizeof head, "%s |H| (%s)", qcar_signal_name(s), cli_bode_unit(s));
		fprintf(f, "  %-20s %-8s %-11s", head, "dB", "phase (deg)");
	}
	fputc('\n', f);
	for (size_t i = 0; i < r->n; i++) {
		fprintf(f, "%-13.7g", r->f_hz[i]);
		for (size_t k = 0; k < r->n_outputs; k++) {
			const size_t j = k * r->n + i;
			fprintf(f, "  %-20.7g %-8.3f %-11.3f", r->mag[j], tidy(r->db[j], 1e3),
			        tidy(r->phase_deg[j], 1e3));
		}
		fputc('\n', f);
	}
}
