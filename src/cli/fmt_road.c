/* fmt_road.c - a road result as the CSV of the contract, as the table of
 * qcar road, its PSD rows, and its plot. */
#include "cli.h"

#include <math.h>
#include <string.h>

const char *const cli_road_default_outputs = "body_acc,travel,tire_load";

static void csv_cell(FILE *f, int has, double x)
{
	fputc(',', f);
	if (has && isfinite(x))
		cli_csv_number(f, x);
}

void cli_road_write_csv(FILE *f, const qcar_road_result *r)
{
	fputs("metric,unit,lyapunov,quadrature,simulation,quadrature_err,simulation_sd\n", f);
	for (int m = 0; m < QCAR_ROAD_METRIC_COUNT; m++) {
		fprintf(f, "%s,%s", qcar_road_metric_name((qcar_road_metric)m),
		        qcar_road_metric_unit((qcar_road_metric)m));
		csv_cell(f, r->has_lyapunov, r->lyapunov[m]);
		csv_cell(f, 1, r->quadrature.rms[m]);
		csv_cell(f, r->has_simulation, r->simulation.rms[m]);
		csv_cell(f, 1, r->quadrature.rms_err[m]);
		csv_cell(f, r->has_simulation, r->simulation.rms_sd[m]);
		fputc('\n', f);
	}
}

void cli_road_write_psd(FILE *f, const qcar_road_result *r, const qcar_road_metric *out, int n,
                        int csv)
{
	const qcar_road_sim *s = &r->simulation;
	fputs(csv ? "f_hz,q_psd" : "f_hz         q_psd       ", f);
	for (int i = 0; i < n; i++) {
		const char *name = qcar_road_metric_name(out[i]);
		if (csv)
			fprintf(f, ",%s_psd,%s_psd_sim", name, name);
		else
			fprintf(f, " %-12.12s %-12.12s", name, "(welch)");
	}
	fputc('\n', f);
	for (size_t k = 0; k < s->n_psd; k++) {
		const double q = r->q_psd[k];
		if (csv) {
			cli_csv_number(f, s->f_hz[k]);
			csv_cell(f, 1, q);
		} else {
			fprintf(f, "%-12.6g %-12.5g", s->f_hz[k], q);
		}
		for (int i = 0; i < n; i++) {
			if (csv) {
				csv_cell(f, 1, r->psd_exact[out[i]][k]);
				csv_cell(f, 1, s->psd[out[i]][k]);
			} else {
				fprintf(f, " %-12.5g %-12.5g", r->psd_exact[out[i]][k], s->psd[out[i]][k]);
			}
		}
		fputc('\n', f);
	}
}

static void rel_cell(FILE *f, int has, double x, double ref)
{
	if (has && ref != 0.0)
		fprintf(f, "%-+10.2e  ", x / ref - 1.0);
	else
		fprintf(f, "%-10s  ", "");
}

static void comfort_line(FILE *f, const qcar_road_result *r)
{
	fprintf(f, "comfort (ISO 2631-1 Annex C): body_acc_wk %.4g m/s^2 is %s",
	        r->exact[QCAR_ROAD_BODY_ACC_WK], qcar_comfort_name(r->comfort_first));
	if (r->comfort_last != r->comfort_first)
		fprintf(f, " or %s (the bands overlap)", qcar_comfort_name(r->comfort_last));
	fputc('\n', f);
}

void cli_road_write_line(FILE *f, const qcar_road *road, qcar_road_class cls)
{
	fprintf(f, "road: ISO 8608 class %s, Gd(n0) %g m^3 at n0 = 0.1 cycles/m, w %g, ",
	        qcar_road_class_name(cls), road->gd0_m3, road->waviness);
	if (road->band_lo_cyc_m == 0.0 && isinf(road->band_hi_cyc_m))
		fputs("no band", f);
	else
		fprintf(f, "band %g .. %g cycles/m", road->band_lo_cyc_m, road->band_hi_cyc_m);
	fprintf(f, ", speed %g m/s\n", road->speed_m_s);
}

void cli_road_write_sim_legend(FILE *f)
{
	fputs("expected sd: standard error of the simulated RMS for the record (Gaussian "
	      "road), relative;\nz: simulated minus the exact RMS of the synthesised band, "
	      "in expected sd\n", f);
}

void cli_road_write_table(FILE *f, const qcar_road_result *r)
{
	const qcar_road *road = &r->options.road;
	char vehicle[256];
	cli_vehicle_text(&r->vehicle, vehicle, sizeof vehicle);
	fprintf(f, "vehicle: %s\n", vehicle);
	cli_road_write_line(f, road, r->road_class);
	fprintf(f, "road velocity PSD: %.5g m^2/s%s\n", r->velocity_psd,
	        r->has_lyapunov ? " (white)" : " at n0");
	const qcar_road_sim *s = &r->simulation;
	if (r->has_simulation)
		fprintf(f, "simulation: %g s at %g s, seed %llu, %zu samples; the first %.3g s "
		        "discarded (%g time constants), %.6g s averaged; road synthesised over "
		        "%.4g .. %.4g Hz\n",
		        r->options.sim.duration_s, r->options.sim.dt_s, r->options.sim.seed,
		        s->samples, s->settle_s, QCAR_ROAD_SIM_SETTLE_TAUS, s->record_s, s->f_lo_hz,
		        s->f_hi_hz);
	fputs("\nmetric           unit    lyapunov      quadrature    quad-exact  "
	      "simulation   sim-exact   expected sd  z\n", f);
	for (int m = 0; m < QCAR_ROAD_METRIC_COUNT; m++) {
		fprintf(f, "%-16s %-7s", qcar_road_metric_name((qcar_road_metric)m),
		        qcar_road_metric_unit((qcar_road_metric)m));
		if (r->has_lyapunov)
			fprintf(f, " %-13.6g", r->lyapunov[m]);
		else
			fprintf(f, " %-13s", "");
		fprintf(f, " %-13.6g ", r->quadrature.rms[m]);
		rel_cell(f, r->has_lyapunov, r->quadrature.rms[m], r->exact[m]);
		if (r->has_simulation) {
			fprintf(f, "%-13.6g", s->rms[m]);
			rel_cell(f, 1, s->rms[m], r->exact[m]);
			fprintf(f, "%-11.2e", s->rms_sd[m] / r->exact[m]);
			fprintf(f, "  %+.2f", s->z[m]);
		}
		fputc('\n', f);
	}
	fputs("\nquad-exact, sim-exact: relative differences from ", f);
	fputs(r->has_lyapunov ? "Lyapunov" : "quadrature (no Lyapunov: the road velocity is "
	      "not white)", f);
	double bound = 0.0;
	for (int m = 0; m < QCAR_ROAD_METRIC_COUNT; m++)
		bound = fmax(bound, r->quadrature.rms_err[m] / r->quadrature.rms[m]);
	fprintf(f, "; quadrature error bound at most %.1e relative\n", bound);
	if (r->has_simulation)
		cli_road_write_sim_legend(f);
	int beyond = 0;
	for (int m = 0; r->has_simulation && m < QCAR_ROAD_METRIC_COUNT; m++)
		if (fabs(s->z[m]) > QCAR_ROAD_SIM_Z_MAX)
			fprintf(f, "%s%s", beyond++ ? ", " : "warning: |z| > 3 for ",
			        qcar_road_metric_name((qcar_road_metric)m));
	if (beyond)
		fputs(": the simulation is further from the exact RMS of its band than chance "
		      "explains\n", f);
	fputc('\n', f);
	comfort_line(f, r);
	const double ratio = r->exact[QCAR_ROAD_TIRE_LOAD_RATIO];
	fprintf(f, "tire load: RMS %.4g N, %.3g of the static load; P(|F| > static) = %.3g "
	        "(Gaussian)\n", r->exact[QCAR_ROAD_TIRE_LOAD], ratio, r->contact_loss_probability);
	if (r->contact_doubtful)
		fprintf(f, "warning: permanent tire contact is doubtful: the dynamic tire load's RMS "
		        "exceeds %.3g of the static load\n", QCAR_ROAD_CONTACT_RATIO_MAX);
}

static const qcar_road_metric plotted[] = {
	QCAR_ROAD_BODY_ACC, QCAR_ROAD_BODY_ACC_WK, QCAR_ROAD_TRAVEL, QCAR_ROAD_TIRE_LOAD
};
enum { N_PLOTTED = sizeof plotted / sizeof plotted[0] };

/* Three blocks for plots/road.gp, two blank lines apart: the analytic
 * PSDs, the Welch estimates, the stretch of road and body. */
static int write_plot_csv(FILE *f, const void *data)
{
	const qcar_road_result *r = data;
	const qcar_road_sim *s = &r->simulation;
	fputs("# f_hz,q_psd,body_acc,body_acc_wk,travel,tire_load: analytic, unit^2/Hz\n", f);
	for (int i = 0; i < QCAR_ROAD_PSD_CURVE_POINTS; i++) {
		cli_csv_number(f, r->curve_f_hz[i]);
		cli_plot_cell(f, r->curve_q_psd[i]);
		for (int m = 0; m < N_PLOTTED; m++)
			cli_plot_cell(f, r->curve_psd[plotted[m]][i]);
		fputc('\n', f);
	}
	fputs("\n\n# f_hz,body_acc,body_acc_wk,travel,tire_load: Welch, unit^2/Hz\n", f);
	for (size_t k = 0; k < s->n_psd; k++) {
		cli_csv_number(f, s->f_hz[k]);
		for (int m = 0; m < N_PLOTTED; m++)
			cli_plot_cell(f, s->psd[plotted[m]][k]);
		fputc('\n', f);
	}
	fputs("\n\n# t_s,q_m,body_m: after the transient\n", f);
	for (size_t i = 0; i < s->n_stretch; i++) {
		cli_csv_number(f, s->stretch_t0_s + (double)i * r->options.sim.dt_s);
		fputc(',', f);
		cli_csv_number(f, s->stretch_q[i]);
		fputc(',', f);
		cli_csv_number(f, s->stretch_body[i]);
		fputc('\n', f);
	}
	return ferror(f) ? cli_error(CLI_RUNTIME, "--plot", "cannot write the plot data") : CLI_OK;
}

int cli_road_plot(const char *path, const qcar_road_result *r)
{
	const qcar_road *road = &r->options.road;
	char title[420], vehicle[200], rms[N_PLOTTED][64], speed[32];
	cli_vehicle_text(&r->vehicle, vehicle, sizeof vehicle);
	char band[96] = "";
	if (road->band_lo_cyc_m > 0.0 || isfinite(road->band_hi_cyc_m))
		snprintf(band, sizeof band, ", band %g .. %g cycles/m", road->band_lo_cyc_m,
		         road->band_hi_cyc_m);
	snprintf(title, sizeof title, "ISO 8608 class %s road (Gd(n_0) %g m^3, w %g%s), %g m/s\n%s",
	         qcar_road_class_name(r->road_class), road->gd0_m3, road->waviness, band,
	         road->speed_m_s, vehicle);
	for (int m = 0; m < N_PLOTTED; m++)
		snprintf(rms[m], sizeof rms[m], "%.4g", r->exact[plotted[m]]);
	snprintf(speed, sizeof speed, "%.17g", road->speed_m_s);
	const char *extra[] = { title, rms[0], rms[1], rms[2], rms[3], speed, NULL };
	return cli_plot("road", path, write_plot_csv, r, extra);
}
