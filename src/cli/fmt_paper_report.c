/* fmt_paper_report.c - report.md of `qcar paper --outdir`: the claims,
 * the modes, the figures and the cross-checks, in Markdown. */
#include "cli.h"

#include <math.h>

static void md_row(FILE *f, const char *const *cells, int n)
{
	fputc('|', f);
	for (int i = 0; i < n; i++) {
		fputc(' ', f);
		for (const char *p = cells[i]; *p; p++) {
			if (*p == '|')
				fputc('\\', f);
			fputc(*p, f);
		}
		fputs(" |", f);
	}
	fputc('\n', f);
}

void cli_paper_write_report(FILE *f, const qcar_paper_result *s)
{
	const qcar_vehicle *v = &s->vehicle;
	fprintf(f, "# qcar paper: the quarter-car study, re-done\n\n");
	char num[QCAR_PARAM_COUNT][QCAR_NUMBER_FORMAT_MAX];
	fprintf(f, "Vehicle: m1 %s kg (wheel), m2 %s kg (body), K %s N/m, C %s N s/m, Kt %s N/m.\n\n",
	        cli_echo_number(num[0], v->wheel_mass_kg), cli_echo_number(num[1], v->body_mass_kg),
	        cli_echo_number(num[2], v->spring_n_m), cli_echo_number(num[3], v->damping_ns_m),
	        cli_echo_number(num[4], v->tire_n_m));
	fprintf(f, "## Claims\n\n");
	const char *head[] = { "id", "the paper says", "paper", "measured", "verdict", "criterion" };
	md_row(f, head, 6);
	fprintf(f, "|---|---|---|---|---|---|\n");
	for (int i = 0; i < QCAR_CLAIM_COUNT; i++) {
		const qcar_claim *c = &s->claims[i];
		const char *cells[] = { c->name, c->claim, c->paper_value, c->measured,
		                        qcar_verdict_name(c->verdict), c->criterion };
		md_row(f, cells, 6);
	}
	fprintf(f, "\n## Modes\n\n| mode | label | fn (Hz) | zeta | fd (Hz) | body share of energy |\n"
	           "|---|---|---|---|---|---|\n");
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &s->modes.pole[i];
		if (p->im < 0.0)
			continue;
		fprintf(f, "| %d | %s | %.5g | %.4g | %.5g | %.1f %% |\n", p->mode,
		        qcar_mode_label_name(p->label), p->fn_hz, p->zeta, p->fd_hz,
		        100 * p->body_energy);
	}
	fprintf(f, "\n![Pole map](poles.png)\n\n## Transmissibility\n\n![Bode plot](bode.png)\n\n"
	           "## Response to the road pulse (the paper's Fig. 4)\n\n![Pulse response](pulse.png)\n\n"
	           "## Spectrum of the pulse response\n\n![FFT against the analytic spectrum](fft.png)\n\n");
	fprintf(f, "## Cross-checks\n\n| check | value | bound |\n|---|---|---|\n");
	const qcar_evidence *e = &s->evidence;
	for (int i = 0; i < e->n_checks; i++)
		if (isnan(e->check[i].value))
			fprintf(f, "| %s | missing | %.3g |\n", e->check[i].name, e->check[i].bound);
		else
			fprintf(f, "| %s | %.3g | %.3g |\n", e->check[i].name, e->check[i].value,
			        e->check[i].bound);
	fprintf(f, "\nData: modes.csv, bode.csv, pulse.csv, fft.csv, claims.csv; the full table: "
	           "paper.txt.\n");
}

