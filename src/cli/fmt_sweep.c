/* fmt_sweep.c - the table format of `qcar sweep`: the space, the counts,
 * the best design per objective, the front and the check, for people;
 * the lines a model's table (fmt_sweep_model.c) writes alike. */
#include "cli.h"

#include <math.h>
#include <string.h>

void cli_sweep_summary_init(cli_sweep_summary *s)
{
	memset(s, 0, sizeof *s);
}

void cli_sweep_summary_add(cli_sweep_summary *s, const cli_sweep_args *a,
                           const qcar_design *rows, size_t n)
{
	for (size_t i = 0; i < n; i++) {
		const qcar_design *d = &rows[i];
		s->evaluated++;
		if (isnan(d->value[QCAR_SWEEP_BODY_FN]) || isnan(d->value[QCAR_SWEEP_WHEEL_FN]))
			s->overdamped++;
		if (!d->feasible)
			continue;
		s->feasible++;
		/* The first of equal values wins: rows come in index order. */
		for (int k = 0; k < a->n_objectives; k++) {
			const double x = d->value[a->objectives[k]];
			if (!isnan(x) && (!s->has_best[k] || x < s->best[k].value[a->objectives[k]])) {
				s->best[k] = *d;
				s->has_best[k] = 1;
			}
		}
	}
}

void cli_sweep_write_range(FILE *f, const qcar_range *r, int random)
{
	switch (r->kind) {
	case QCAR_RANGE_FIXED:
		fprintf(f, "%-.8g (fixed)\n", r->lo);
		break;
	case QCAR_RANGE_LINEAR:
	case QCAR_RANGE_LOG:
		fprintf(f, "%.8g to %.8g", r->lo, r->hi);
		if (random)
			fprintf(f, ", %s\n", r->kind == QCAR_RANGE_LOG ? "log-uniform" : "uniform");
		else
			fprintf(f, ", %llu values%s\n", (unsigned long long)r->n,
			        r->kind == QCAR_RANGE_LOG ? ", log-spaced" : "");
		break;
	case QCAR_RANGE_LIST:
		for (uint64_t j = 0; j < r->n && j < 8; j++)
			fprintf(f, "%s%.8g", j ? ", " : "", r->list[j]);
		fprintf(f, "%s (%llu values%s)\n", r->n > 8 ? ", ..." : "", (unsigned long long)r->n,
		        random ? ", uniform" : "");
		break;
	}
}

void cli_sweep_write_shard(FILE *f, const cli_sweep_args *a)
{
	char designs[64];
	if (a->sharded)
		fprintf(f, "Shard %llu of %llu: %s%s\n", (unsigned long long)a->shard_i,
		        (unsigned long long)a->shard_n,
		        qcar_shard_designs_text(designs, sizeof designs, a->i0, a->i1),
		        a->i0 == a->i1 ? " (more shards than designs: this one is empty)" : "");
}

void cli_sweep_write_counts(FILE *f, uint64_t evaluated, uint64_t feasible,
                            const qcar_sweep_check *check)
{
	fprintf(f, "\nDesigns evaluated  %llu\n", (unsigned long long)evaluated);
	fprintf(f, "Feasible           %llu\n", (unsigned long long)feasible);
	if (check->unsolved)
		fprintf(f, "Unsolved           %llu (first: design %llu; its columns empty, "
		        "not feasible)\n", (unsigned long long)check->unsolved,
		        (unsigned long long)check->first_unsolved_index);
}

void cli_sweep_write_front_title(FILE *f, size_t n)
{
	fprintf(f, "\nPareto front (feasible designs no other dominates): %zu designs", n);
	if (n > CLI_SWEEP_TABLE_FRONT)
		fprintf(f, ", the first %d shown (--format csv --pareto writes them all)",
		        CLI_SWEEP_TABLE_FRONT);
	fputc('\n', f);
}

static void write_space(FILE *f, const cli_sweep_args *a)
{
	const qcar_space *space = &a->sweep.space;
	if (space->random_n)
		fprintf(f, "Space: %llu random designs, seed %llu\n",
		        (unsigned long long)space->random_n, (unsigned long long)space->seed);
	else
		fprintf(f, "Space: %llu designs, the product of the ranges (kt varies fastest)\n",
		        (unsigned long long)a->total);
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		const qcar_param_info *info = qcar_param_describe((qcar_param)p);
		fprintf(f, "  %-3s %-6s ", info->name, info->unit);
		cli_sweep_write_range(f, &space->range[p], space->random_n != 0);
	}
	const qcar_road *road = &a->sweep.road;
	qcar_road_class cls;
	qcar_road_class_of(road->gd0_m3, &cls);
	fprintf(f, "Road: Gd(n0) = %.4g m^3 (class %s), %.4g m/s, w = 2, no band\n", road->gd0_m3,
	        qcar_road_class_name(cls), road->speed_m_s);
	for (int v = 0; v < QCAR_SWEEP_VALUE_COUNT; v++)
		if (a->max_text[v])
			fprintf(f, "Constraint: %s <= %s\n", qcar_sweep_value_name((qcar_sweep_value)v),
			        a->max_text[v]);
	cli_sweep_write_shard(f, a);
}

/* index, the five parameters, then the objectives. */
static void write_design_header(FILE *f, const cli_sweep_args *a, const char *first)
{
	fprintf(f, "  %-16s %10s", first, "index");
	for (int p = 0; p < QCAR_PARAM_COUNT; p++)
		fprintf(f, " %12s", qcar_param_name((qcar_param)p));
	for (int k = 0; k < a->n_objectives; k++)
		fprintf(f, " %16s", qcar_sweep_value_name(a->objectives[k]));
	fputc('\n', f);
}

static void write_design(FILE *f, const cli_sweep_args *a, const char *first,
                         const qcar_design *d)
{
	char num[32];
	fprintf(f, "  %-16s %10llu", first, (unsigned long long)d->index);
	for (int p = 0; p < QCAR_PARAM_COUNT; p++)
		fprintf(f, " %12s", cli_fit_number(num, sizeof num,
		                                   qcar_vehicle_get(&d->vehicle, (qcar_param)p), 8, 12));
	/* A mode that is not oscillatory has no fn or zeta: "-", as the
	 * CSV's empty field (never "nan"). */
	for (int k = 0; k < a->n_objectives; k++) {
		const double x = d->value[a->objectives[k]];
		fprintf(f, " %16s", isnan(x) ? "-" : cli_fit_number(num, sizeof num, x, 8, 16));
	}
	fputc('\n', f);
}

static void write_front(FILE *f, const cli_sweep_args *a, const qcar_design *front, size_t n)
{
	cli_sweep_write_front_title(f, n);
	if (!n)
		return;
	write_design_header(f, a, "");
	for (size_t i = 0; i < n && i < CLI_SWEEP_TABLE_FRONT; i++)
		write_design(f, a, "", &front[i]);
}

void cli_sweep_write_table(FILE *f, const cli_sweep_args *a, const cli_sweep_summary *s,
                           const qcar_design *front, size_t n_front,
                           const qcar_sweep_check *check)
{
	write_space(f, a);
	cli_sweep_write_counts(f, s->evaluated, s->feasible, check);
	fprintf(f, "Overdamped         %llu (a mode not oscillatory)\n",
	        (unsigned long long)s->overdamped);
	fprintf(f, "\nBest feasible design per objective (minimised):\n");
	write_design_header(f, a, "objective");
	for (int k = 0; k < a->n_objectives; k++) {
		const char *name = qcar_sweep_value_name(a->objectives[k]);
		if (s->has_best[k])
			write_design(f, a, name, &s->best[k]);
		else
			fprintf(f, "  %-16s none feasible\n", name);
	}
	write_front(f, a, front, n_front);
	fprintf(f, "\nCheck against dgeev (qcar_modes_compute): %llu designs compared%s\n",
	        (unsigned long long)check->checked, a->sweep.check_all ? " (--check: all)"
	                                                               : ", a fixed sample");
	if (check->checked)
		fprintf(f, "  largest relative difference: fn %.3g (design %llu), zeta %.3g "
		        "(design %llu)\n", check->max_fn_rel, (unsigned long long)check->worst_fn_index,
		        check->max_zeta_rel, (unsigned long long)check->worst_zeta_index);
	fprintf(f, "  fallbacks to dgeev (nearly coincident roots): %llu; label mismatches: %llu\n",
	        (unsigned long long)check->fallbacks, (unsigned long long)check->label_mismatches);
}
