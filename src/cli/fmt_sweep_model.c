/* fmt_sweep_model.c - the table format of `qcar sweep --model M`: the
 * model and its space, the counts, the routes, the best design per
 * objective, the front and the check, for people. */
#include "cli.h"

#include <math.h>
#include <string.h>

int cli_sweep_model_summary_init(cli_sweep_model_summary *s, const cli_sweep_args *a)
{
	memset(s, 0, sizeof *s);
	if (!(s->best = qcar_ride_designs_alloc(a->ride, QCAR_PARETO_MAX_OBJECTIVES)))
		return cli_error(CLI_RUNTIME, "sweep", "out of memory");
	return CLI_OK;
}

void cli_sweep_model_summary_free(cli_sweep_model_summary *s)
{
	qcar_ride_designs_free(s->best);
	s->best = NULL;
}

static void copy_design(const cli_sweep_args *a, qcar_ride_design *to, const qcar_ride_design *d)
{
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(a->ride);
	to->index = d->index;
	to->feasible = d->feasible;
	to->route = d->route;
	to->status = d->status;
	memcpy(to->param, d->param, sizeof(double) * (size_t)c->nparam);
	memcpy(to->value, d->value, sizeof(double) * (size_t)c->nvalue);
}

void cli_sweep_model_summary_add(cli_sweep_model_summary *s, const cli_sweep_args *a,
                                 const qcar_ride_design *rows, size_t n)
{
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(a->ride);
	for (size_t i = 0; i < n; i++) {
		const qcar_ride_design *d = &rows[i];
		s->evaluated++;
		s->lyapunov += d->route == QCAR_RIDE_ROUTE_LYAPUNOV;
		s->quadrature += d->route == QCAR_RIDE_ROUTE_QUADRATURE;
		int empty = 0;
		for (int m = 0; d->status == QCAR_OK && m < c->nmode; m++)
			empty |= isnan(d->value[2 * m]);
		s->empty_modes += (uint64_t)empty;
		if (!d->feasible)
			continue;
		s->feasible++;
		/* The first of equal values wins: rows come in index order. */
		for (int k = 0; k < a->n_objectives; k++) {
			const int v = a->ride_objectives[k];
			const double x = d->value[v];
			if (!isnan(x) && (!s->has_best[k] || x < s->best[k].value[v])) {
				copy_design(a, &s->best[k], d);
				s->has_best[k] = 1;
			}
		}
	}
}

static void write_space(FILE *f, const cli_sweep_args *a)
{
	const qcar_ride *m = qcar_ride_sweep_model(a->ride);
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(a->ride);
	uint64_t random_n, seed;
	qcar_ride_sweep_random(a->ride, &random_n, &seed);
	fprintf(f, "Model: %s (%s): %d parameters, %d modes, %d road rows\n", m->name,
	        m->description, c->nparam, c->nmode, c->nrow);
	if (random_n)
		fprintf(f, "Space: %llu random designs, seed %llu\n", (unsigned long long)random_n,
		        (unsigned long long)seed);
	else
		fprintf(f, "Space: %llu designs, the product of the ranges (the last parameter in "
		        "model order varies fastest)\n", (unsigned long long)a->total);
	int fixed = 0;
	for (int p = 0; p < c->nparam; p++) {
		const qcar_range *r = qcar_ride_sweep_range(a->ride, p);
		if (!r) {
			fixed++;
			continue;
		}
		fprintf(f, "  %-8s %-8s ", m->param[p].name, m->param[p].unit);
		cli_sweep_write_range(f, r, random_n != 0);
	}
	if (fixed) {
		fprintf(f, "  fixed:");
		char num[QCAR_NUMBER_FORMAT_MAX];
		for (int p = 0, k = 0; p < c->nparam; p++)
			if (!qcar_ride_sweep_range(a->ride, p))
				fprintf(f, "%s %s %s", k++ ? "," : "", m->param[p].name,
				        cli_echo_number(num, m->param[p].value));
		fputc('\n', f);
	}
	qcar_road road;
	qcar_coherence coherence;
	qcar_ride_sweep_road(a->ride, &road, &coherence);
	qcar_road_class cls;
	qcar_road_class_of(road.gd0_m3, &cls);
	int one_track = 1;
	for (int i = 1; i < m->ncontact; i++)
		one_track &= m->contact[i].track == m->contact[0].track;
	fprintf(f, "Road: Gd(n0) = %.4g m^3 (class %s), %.4g m/s, w = 2, no band; %s%s\n",
	        road.gd0_m3, qcar_road_class_name(cls), road.speed_m_s,
	        one_track ? "one track" : "tracks ", one_track ? "" : qcar_coherence_name(coherence));
	for (int k = 0; k < a->n_max; k++)
		fprintf(f, "Constraint: %s <= %s\n", c->name[a->max_column[k]], a->max[k].text);
	cli_sweep_write_shard(f, a);
}

/* The width of a column: its name's, at least 12. */
static int width_of(const char *name)
{
	const int n = (int)strlen(name);
	return n > 12 ? n : 12;
}

/* index, the ranged parameters, then the objectives. */
static void write_design_header(FILE *f, const cli_sweep_args *a, const char *first)
{
	const qcar_ride *m = qcar_ride_sweep_model(a->ride);
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(a->ride);
	fprintf(f, "  %-24s %10s", first, "index");
	for (int p = 0; p < c->nparam; p++)
		if (qcar_ride_sweep_range(a->ride, p))
			fprintf(f, " %*s", width_of(m->param[p].name), m->param[p].name);
	for (int k = 0; k < a->n_objectives; k++) {
		const char *name = c->name[a->ride_objectives[k]];
		fprintf(f, " %*s", width_of(name), name);
	}
	fputc('\n', f);
}

static void write_design(FILE *f, const cli_sweep_args *a, const char *first,
                         const qcar_ride_design *d)
{
	const qcar_ride *m = qcar_ride_sweep_model(a->ride);
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(a->ride);
	char num[32];
	fprintf(f, "  %-24s %10llu", first, (unsigned long long)d->index);
	for (int p = 0; p < c->nparam; p++)
		if (qcar_ride_sweep_range(a->ride, p)) {
			const int w = width_of(m->param[p].name);
			fprintf(f, " %*s", w, cli_fit_number(num, sizeof num, d->param[p], 8, w));
		}
	/* A mode that is not oscillatory has no fn or zeta: "-", as the
	 * CSV's empty field (never "nan"). */
	for (int k = 0; k < a->n_objectives; k++) {
		const int w = width_of(c->name[a->ride_objectives[k]]);
		const double x = d->value[a->ride_objectives[k]];
		fprintf(f, " %*s", w, isnan(x) ? "-" : cli_fit_number(num, sizeof num, x, 8, w));
	}
	fputc('\n', f);
}

void cli_sweep_model_write_table(FILE *f, const cli_sweep_args *a,
                                 const cli_sweep_model_summary *s, const qcar_ride_design *front,
                                 size_t n_front, const qcar_sweep_check *check)
{
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(a->ride);
	write_space(f, a);
	cli_sweep_write_counts(f, s->evaluated, s->feasible, check);
	fprintf(f, "Road rows          %llu exact (Lyapunov), %llu by the quadrature\n",
	        (unsigned long long)s->lyapunov, (unsigned long long)s->quadrature);
	fprintf(f, "Modes empty        %llu (a mode of the base design no longer oscillatory, "
	        "or labelled otherwise)\n", (unsigned long long)s->empty_modes);
	fprintf(f, "\nBest feasible design per objective (minimised):\n");
	write_design_header(f, a, "objective");
	for (int k = 0; k < a->n_objectives; k++) {
		const char *name = c->name[a->ride_objectives[k]];
		if (s->has_best[k])
			write_design(f, a, name, &s->best[k]);
		else
			fprintf(f, "  %-24s none feasible\n", name);
	}
	cli_sweep_write_front_title(f, n_front);
	if (n_front) {
		write_design_header(f, a, "");
		for (size_t i = 0; i < n_front && i < CLI_SWEEP_TABLE_FRONT; i++)
			write_design(f, a, "", &front[i]);
	}
	fprintf(f, "\nCheck against qcar_ride_modes_compute and qcar_ride_road_lyapunov_rows: %llu "
	        "designs compared%s\n", (unsigned long long)check->checked,
	        qcar_ride_sweep_check_all(a->ride) ? " (--check: all)" : ", a fixed sample");
	if (check->checked)
		fprintf(f, "  largest relative difference: fn %.3g (design %llu), zeta %.3g (design "
		        "%llu)\n", check->max_fn_rel, (unsigned long long)check->worst_fn_index,
		        check->max_zeta_rel, (unsigned long long)check->worst_zeta_index);
	if (check->worst_rms_index != UINT64_MAX)
		fprintf(f, "  largest relative difference of a road row: %.3g (design %llu)\n",
		        check->max_rms_rel, (unsigned long long)check->worst_rms_index);
	fprintf(f, "  mode mismatches: %llu\n", (unsigned long long)check->label_mismatches);
	if (check->infinite_disagreements)
		fprintf(f, "  designs where one route finds a row infinite and the other finite: %llu "
		        "(the sweep judges static gains by K, the reference by its modal sums)\n",
		        (unsigned long long)check->infinite_disagreements);
}
