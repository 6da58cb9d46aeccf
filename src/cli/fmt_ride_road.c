/* fmt_ride_road.c - what `qcar road --model` writes: the rows by the
 * three routes as CSV or a table with the reasons for an infinite row and
 * the comfort readings, the PSDs, and the plot. */
#include "cli.h"

#include <math.h>
#include <string.h>

/* An exact route's cell: the number, "inf", or empty (NaN: not this
 * route's). */
static void exact_cell(FILE *f, double x)
{
	fputc(',', f);
	if (isinf(x))
		fputs("inf", f);
	else if (isfinite(x))
		cli_csv_number(f, x);
}

static void finite_cell(FILE *f, int has, double x)
{
	fputc(',', f);
	if (has && isfinite(x))
		cli_csv_number(f, x);
}

/* The simulated RMS of a finite row (an infinite one has none). */
static int simulated(const qcar_ride_road_result *r, int i)
{
	return r->has_simulation && r->why[i] == QCAR_RIDE_FINITE;
}

void cli_ride_road_write_csv(FILE *f, const qcar_ride_road_result *r)
{
	fputs("metric,unit,lyapunov,quadrature,simulation,quadrature_err,simulation_sd\n", f);
	for (int i = 0; i < r->nrows; i++) {
		fprintf(f, "%s,%s", r->rows[i].name, r->rows[i].unit);
		exact_cell(f, r->lyapunov[i]);
		exact_cell(f, r->quadrature.rms[i]);
		finite_cell(f, simulated(r, i), r->simulation.rms[i]);
		finite_cell(f, r->why[i] == QCAR_RIDE_FINITE, r->quadrature.rms_err[i]);
		finite_cell(f, simulated(r, i), r->simulation.rms_sd[i]);
		fputc('\n', f);
	}
}

int cli_ride_road_psd_rows(const qcar_ride_row *all, int nall, const char *list, int *rows,
                           int *n)
{
	*n = 0;
	if (!list) {
		for (int i = 0; i < nall; i++)
			if (all[i].kind != QCAR_RIDE_ROW_COMFORT)
				rows[(*n)++] = i;
		return CLI_OK;
	}
	char buf[1024];
	if (strlen(list) >= sizeof buf || !*list)
		return cli_error(CLI_USAGE, "--outputs", "expected a list of the model's rows, got '%s'",
		                 list);
	strcpy(buf, list);
	for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok;
	     tok = strtok_r(NULL, ",", &save)) {
		int found = -1;
		for (int i = 0; i < nall; i++)
			if (strcmp(tok, all[i].name) == 0)
				found = i;
		if (found < 0 || all[found].kind == QCAR_RIDE_ROW_COMFORT)
			return cli_error(CLI_USAGE, "--outputs", found < 0 ? "no row '%s' in this model "
			                 "(qcar road --model M lists them)" : "'%s' is a comfort total, "
			                 "which has no PSD", tok);
		for (int k = 0; k < *n; k++)
			if (rows[k] == found)
				return cli_error(CLI_USAGE, "--outputs", "'%s' listed twice", tok);
		rows[(*n)++] = found;
	}
	return CLI_OK;
}

void cli_ride_road_write_psd(FILE *f, const qcar_ride_road_result *r, const int *rows, int n,
                             int csv)
{
	const qcar_ride_road_sim *s = &r->simulation;
	fputs(csv ? "f_hz,q_psd" : "f_hz         q_psd       ", f);
	for (int i = 0; i < n; i++) {
		const char *name = r->rows[rows[i]].name;
		if (csv)
			fprintf(f, ",%s_psd,%s_psd_sim", name, name);
		else
			fprintf(f, " %-12.12s %-12.12s", name, "(welch)");
	}
	fputc('\n', f);
	for (size_t k = 0; k < s->n_psd; k++) {
		if (csv) {
			cli_csv_number(f, s->f_hz[k]);
			finite_cell(f, 1, r->q_psd[k]);
		} else {
			fprintf(f, "%-12.6g %-12.5g", s->f_hz[k], r->q_psd[k]);
		}
		for (int i = 0; i < n; i++) {
			const double a = r->psd_exact[(size_t)rows[i] * s->n_psd + k];
			const double w = s->psd[rows[i]][k];
			if (csv) {
				finite_cell(f, 1, a);
				finite_cell(f, 1, w);
			} else {
				fprintf(f, " %-12.5g %-12.5g", a, w);
			}
		}
		fputc('\n', f);
	}
}

static void rel_cell(FILE *f, int has, double x, double ref)
{
	if (has && ref != 0.0 && isfinite(ref) && isfinite(x))
		fprintf(f, "%-+10.2e  ", x / ref - 1.0);
	else
		fprintf(f, "%-10s  ", "");
}

static void number_cell(FILE *f, double x)
{
	if (isinf(x))
		fprintf(f, " %-13s", "inf");
	else if (isfinite(x))
		fprintf(f, " %-13.6g", x);
	else
		fprintf(f, " %-13s", "");
}

static void road_lines(FILE *f, const qcar_ride *m, const qcar_ride_road_result *r)
{
	const qcar_road *road = &r->options.road;
	char b[32];
	fprintf(f, "model: %s (%d DOFs, %d road input%s", m->name, m->ndof, m->ncontact,
	        m->ncontact == 1 ? "" : "s");
	for (int p = 0, first = 1; p < m->nparam; p++)
		if (m->param[p].overridden) {
			fprintf(f, "%s%s %s", first ? "; set: " : ", ", m->param[p].name,
			        cli_fit_number(b, sizeof b, m->param[p].value, 6, 14));
			first = 0;
		}
	fputs(")\n", f);
	cli_road_write_line(f, road, r->road_class);
	fputs("contacts (delay behind the foremost):", f);
	for (int c = 0; c < m->ncontact; c++)
		fprintf(f, "%s %s %s s", c ? "," : "", m->contact[c].name,
		        cli_fit_number(b, sizeof b, r->tau_s[c], 5, 10));
	fputc('\n', f);
	if (r->tracks > 1)
		fprintf(f, "tracks: %d, coherence %s%s\n", r->tracks,
		        qcar_coherence_name(r->options.coherence),
		        r->options.coherence == QCAR_COHERENCE_ISOTROPIC
		                ? " (isotropic surface: rho = a K1(a), a = 2 pi n |y_i - y_j| at w = 2)"
		                : "");
	const qcar_ride_road_sim *s = &r->simulation;
	if (r->has_simulation)
		fprintf(f, "simulation: %g s at %g s, seed %llu, %zu samples; the first %.3g s "
		        "discarded, %.6g s averaged; road synthesised over %.4g .. %.4g Hz\n",
		        r->options.sim.duration_s, r->options.sim.dt_s, r->options.sim.seed,
		        s->samples, s->settle_s, s->record_s, s->f_lo_hz, s->f_hi_hz);
}

void cli_ride_road_write_table(FILE *f, const qcar_ride *m, const qcar_ride_road_result *r)
{
	road_lines(f, m, r);
	const qcar_ride_road_sim *s = &r->simulation;
	fputs("\nmetric                 unit     lyapunov      quadrature    quad-exact  "
	      "simulation   sim-exact   expected sd  z\n", f);
	int infinite = 0, beyond = 0;
	double bound = 0.0;
	for (int i = 0; i < r->nrows; i++) {
		const qcar_ride_row *row = &r->rows[i];
		fprintf(f, "%-22s %-8s", row->name, row->unit);
		number_cell(f, r->lyapunov[i]);
		number_cell(f, r->quadrature.rms[i]);
		fputc(' ', f);
		rel_cell(f, isfinite(r->lyapunov[i]), r->quadrature.rms[i], r->exact[i]);
		if (simulated(r, i)) {
			fprintf(f, "%-13.6g", s->rms[i]);
			rel_cell(f, 1, s->rms[i], r->exact[i]);
			if (row->kind != QCAR_RIDE_ROW_COMFORT && r->exact[i] > 0.0) {
				fprintf(f, "%-11.2e", s->rms_sd[i] / r->exact[i]);
				fprintf(f, "  %+.2f", s->z[i]);
				beyond |= fabs(s->z[i]) > QCAR_ROAD_SIM_Z_MAX;
			}
		}
		infinite |= r->why[i] != QCAR_RIDE_FINITE;
		if (r->why[i] == QCAR_RIDE_FINITE && r->quadrature.rms[i] > 0.0)
			bound = fmax(bound, r->quadrature.rms_err[i] / r->quadrature.rms[i]);
		fputc('\n', f);
	}
	fputs("\nquad-exact, sim-exact: relative differences from ", f);
	fputs(r->has_lyapunov ? "Lyapunov where it is exact, else quadrature"
	                      : "quadrature (no Lyapunov: the road velocity is not white, or "
	                        "isotropic tracks)", f);
	fprintf(f, "; quadrature error bound at most %.1e relative\n", bound);
	if (r->has_simulation)
		cli_road_write_sim_legend(f);
	if (beyond) {
		fputs("warning: |z| > 3 for ", f);
		for (int i = 0, n = 0; i < r->nrows; i++)
			if (simulated(r, i) && fabs(s->z[i]) > QCAR_ROAD_SIM_Z_MAX)
				fprintf(f, "%s%s", n++ ? ", " : "", r->rows[i].name);
		fputs(": the simulation is further from the exact RMS of its band than chance "
		      "explains\n", f);
	}
	if (infinite) {
		fputs("\ninf: no finite variance on this road", f);
		fputs(r->options.road.band_lo_cyc_m == 0.0 || isinf(r->options.road.band_hi_cyc_m)
		              ? " (a --band bounds it)\n" : "\n", f);
		for (int i = 0; i < r->nrows; i++)
			if (r->why[i] != QCAR_RIDE_FINITE)
				fprintf(f, "  %s: %s\n", r->rows[i].name,
				        qcar_ride_infinite_reason(r->why[i]));
	}
	int header = 0;
	for (int i = 0; i < r->nrows; i++) {
		if (r->rows[i].kind != QCAR_RIDE_ROW_COMFORT || !isfinite(r->exact[i]))
			continue;
		if (!header++)
			fputc('\n', f);
		fprintf(f, "comfort (ISO 2631-1 Annex C): %s a_v %.4g m/s^2 is %s", r->rows[i].name,
		        r->exact[i], qcar_comfort_name(r->comfort_first[i]));
		if (r->comfort_last[i] != r->comfort_first[i])
			fprintf(f, " or %s (the bands overlap)", qcar_comfort_name(r->comfort_last[i]));
		fputc('\n', f);
	}
	/* the contact of each tyre whose load ratio is a row */
	for (int i = 0; i < r->nrows; i++) {
		const qcar_ride_row *row = &r->rows[i];
		if (row->kind != QCAR_RIDE_ROW_OUTPUT ||
		    m->output[row->output].kind != QCAR_OUTPUT_LOAD_RATIO || !isfinite(r->exact[i]))
			continue;
		fprintf(f, "%s: %.3g of the static load; P(|F| > static) = %.3g (Gaussian)%s\n",
		        row->name, r->exact[i], qcar_road_contact_loss_probability(r->exact[i]),
		        r->exact[i] > QCAR_ROAD_CONTACT_RATIO_MAX ? "; permanent contact doubtful" : "");
	}
}

/* ---- the plot ---- */

typedef struct road_plot {
	const qcar_ride *m;
	const qcar_ride_road_result *r;
	int rows[QCAR_RIDE_ROAD_MAX_ROWS], n;   /* the OUTPUT rows drawn */
	int front, rear;                        /* contacts */
	int heave, pitch;                       /* DOFs of the first rigid body, -1 if none */
} road_plot;

/* Four blocks for plots/ride_road.gp, two blank lines apart: the analytic
 * PSDs, the Welch estimates, the tracks' coherence, the stretch. */
static int write_plot_csv(FILE *f, const void *data)
{
	const road_plot *p = data;
	const qcar_ride_road_result *r = p->r;
	const qcar_ride_road_sim *s = &r->simulation;
	enum { P = QCAR_ROAD_PSD_CURVE_POINTS };
	fputs("# f_hz, then each output's PSD: analytic, unit^2/Hz\n", f);
	for (int i = 0; i < P; i++) {
		cli_csv_number(f, r->curve_f_hz[i]);
		for (int k = 0; k < p->n; k++)
			cli_plot_cell(f, r->curve_psd[(size_t)p->rows[k] * P + (size_t)i]);
		fputc('\n', f);
	}
	fputs("\n\n# f_hz, then each output's PSD: Welch, unit^2/Hz\n", f);
	for (size_t i = 0; i < s->n_psd; i++) {
		cli_csv_number(f, s->f_hz[i]);
		for (int k = 0; k < p->n; k++)
			cli_plot_cell(f, s->psd[p->rows[k]][i]);
		fputc('\n', f);
	}
	fputs("\n\n# f_hz,rho: the coherence of the two tracks\n", f);
	for (int i = 0; i < P; i++) {
		cli_csv_number(f, r->curve_f_hz[i]);
		fputc(',', f);
		if (isfinite(r->curve_rho[i]))
			cli_csv_number(f, r->curve_rho[i]);
		fputc('\n', f);
	}
	fputs("\n\n# t_s,road_front_m,road_rear_m,heave_m,pitch_rad: after the transient\n", f);
	for (size_t i = 0; i < s->n_stretch; i++) {
		cli_csv_number(f, s->stretch_t0_s + (double)i * s->dt_s);
		fputc(',', f);
		cli_csv_number(f, s->stretch_road[p->front][i]);
		fputc(',', f);
		cli_csv_number(f, s->stretch_road[p->rear][i]);
		fputc(',', f);
		if (p->heave >= 0)
			cli_csv_number(f, s->stretch_dof[p->heave][i]);
		fputc(',', f);
		if (p->pitch >= 0)
			cli_csv_number(f, s->stretch_dof[p->pitch][i]);
		fputc('\n', f);
	}
	return ferror(f) ? cli_error(CLI_RUNTIME, "--plot", "cannot write the plot data") : CLI_OK;
}

int cli_ride_road_plot(const char *path, const qcar_ride *m, const qcar_ride_road_result *r)
{
	road_plot p = { .m = m, .r = r, .front = 0, .rear = 0, .heave = -1, .pitch = -1 };
	char unit_text[QCAR_RIDE_ROAD_MAX_ROWS][24];
	const char *unit[QCAR_RIDE_ROAD_MAX_ROWS];
	for (int i = 0; i < r->nrows; i++)
		if (r->rows[i].kind == QCAR_RIDE_ROW_OUTPUT) {
			const char *u = r->rows[i].unit;
			if (strcmp(u, "1") == 0)
				snprintf(unit_text[p.n], sizeof unit_text[0], "1/Hz");
			else if (!strpbrk(u, "/^"))
				snprintf(unit_text[p.n], sizeof unit_text[0], "%s^2/Hz", u);
			else
				snprintf(unit_text[p.n], sizeof unit_text[p.n], "(%s)^2/Hz", u);
			unit[p.n] = unit_text[p.n];
			p.rows[p.n++] = i;
		}
	for (int c = 1; c < m->ncontact; c++) {
		if (r->tau_s[c] < r->tau_s[p.front])
			p.front = c;
		if (r->tau_s[c] > r->tau_s[p.rear])
			p.rear = c;
	}
	for (int b = 0; b < m->nbody && p.heave < 0; b++)
		if (!m->body[b].is_point_mass)
			p.heave = m->body[b].dof_heave, p.pitch = m->body[b].dof_pitch;
	char groups[1024], units[1024], titles[4096] = "", sub[512], b1[32];
	cli_plot_panels(unit, (size_t)p.n, groups, sizeof groups, units, sizeof units);
	for (int k = 0; k < p.n; k++) {
		size_t len = strlen(titles);
		snprintf(titles + len, sizeof titles - len, "%s%s", k ? " " : "",
		         r->rows[p.rows[k]].name);
	}
	const qcar_road *road = &r->options.road;
	snprintf(sub, sizeof sub, "ISO 8608 class %s road (Gd(n_0) %g m^3, w %g), %s m/s",
	         qcar_road_class_name(r->road_class), road->gd0_m3, road->waviness,
	         cli_fit_number(b1, sizeof b1, road->speed_m_s, 6, 14));
	if (r->tracks > 1) {
		size_t len = strlen(sub);
		snprintf(sub + len, sizeof sub - len, ", %s tracks",
		         qcar_coherence_name(r->options.coherence));
	}
	char title[640], first[48], keys[256];
	snprintf(title, sizeof title, "The %s model on a random road\n%s", m->name, sub);
	snprintf(first, sizeof first, "%d|%.17g", r->tracks > 1, road->speed_m_s);
	snprintf(keys, sizeof keys, "road at %s|road at %s|%s|%s", m->contact[p.front].name,
	         m->contact[p.rear].name, p.heave >= 0 ? m->dof[p.heave].name : "",
	         p.pitch >= 0 ? m->dof[p.pitch].name : "");
	const char *extra[] = { title, groups, units, titles, first, keys, NULL };
	return cli_plot("ride_road", path, write_plot_csv, &p, extra);
}
