/* fmt_sweep_plot.c - `qcar sweep --plot`: the designs as points of the
 * first two objectives, thinned to at most CLI_SWEEP_PLOT_POINTS (every
 * k-th design, k fixed by the number of designs, so that memory stays
 * bounded), the whole Pareto front drawn over them, never thinned, and the
 * Table 1 vehicle on the same road marked (plots/sweep.gp). */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int cli_sweep_plot_init(cli_sweep_plot *p, const cli_sweep_args *a)
{
	memset(p, 0, sizeof *p);
	const uint64_t n = a->i1 - a->i0;
	p->stride = n > CLI_SWEEP_PLOT_POINTS ? (n + CLI_SWEEP_PLOT_POINTS - 1) / CLI_SWEEP_PLOT_POINTS
	                                      : 1;
	p->x = malloc(CLI_SWEEP_PLOT_POINTS * sizeof *p->x);
	p->y = malloc(CLI_SWEEP_PLOT_POINTS * sizeof *p->y);
	p->feasible = malloc(CLI_SWEEP_PLOT_POINTS);
	if (!p->x || !p->y || !p->feasible)
		return cli_error(CLI_RUNTIME, "--plot", "out of memory");
	/* Table 1 on the sweep's road and constraints: a space of one design. */
	qcar_sweep one = a->sweep;
	const qcar_vehicle t1 = qcar_vehicle_table1();
	memset(&one.space, 0, sizeof one.space);
	for (int k = 0; k < QCAR_PARAM_COUNT; k++) {
		qcar_range *r = &one.space.range[k];
		r->kind = QCAR_RANGE_FIXED;
		r->lo = r->hi = qcar_vehicle_get(&t1, (qcar_param)k);
		r->n = 1;
	}
	one.check_all = 0;
	qcar_sweep_workspace *ws = qcar_sweep_workspace_alloc();
	qcar_design d;
	if (ws && qcar_sweep_eval(&one, 0, 1, &d, ws, NULL, NULL) == QCAR_OK) {
		p->table1[0] = d.value[a->objectives[0]];
		p->table1[1] = d.value[a->objectives[1]];
		p->has_table1 = 1;
	}
	qcar_sweep_workspace_free(ws);
	return ws ? CLI_OK : cli_error(CLI_RUNTIME, "--plot", "out of memory");
}

void cli_sweep_plot_add(cli_sweep_plot *p, const cli_sweep_args *a, const qcar_design *rows,
                        size_t n)
{
	for (size_t i = 0; i < n; i++) {
		if ((rows[i].index - a->i0) % p->stride != 0 || p->n >= CLI_SWEEP_PLOT_POINTS)
			continue;
		p->x[p->n] = rows[i].value[a->objectives[0]];
		p->y[p->n] = rows[i].value[a->objectives[1]];
		p->feasible[p->n++] = (unsigned char)(rows[i].feasible != 0);
	}
}

void cli_sweep_plot_free(cli_sweep_plot *p)
{
	free(p->x);
	free(p->y);
	free(p->feasible);
	memset(p, 0, sizeof *p);
}

typedef struct plot_data {
	const cli_sweep_plot *p;
	const cli_sweep_args *a;
	const qcar_design *front;
	size_t n_front;
} plot_data;

static void row(FILE *f, const char *kind, double x, double y)
{
	char bx[QCAR_NUMBER_FORMAT_MAX], by[QCAR_NUMBER_FORMAT_MAX];
	qcar_number_format(x, bx);
	qcar_number_format(y, by);
	fprintf(f, "%s\t%s\t%s\n", kind, bx, by);
}

static const qcar_sweep_value *by_first;   /* the objectives, for the sort */

static int by_first_objective(const void *pa, const void *pb)
{
	const double x = ((const qcar_design *)pa)->value[by_first[0]];
	const double y = ((const qcar_design *)pb)->value[by_first[0]];
	return x < y ? -1 : x > y;
}

/* kind, x, y, tab-separated: the sample, then the front in the order of
 * the first objective (a line through it), then Table 1. */
static int write_data(FILE *f, const void *data)
{
	const plot_data *d = data;
	const cli_sweep_plot *p = d->p;
	fprintf(f, "kind\tx\ty\n");
	for (size_t i = 0; i < p->n; i++)
		if (isfinite(p->x[i]) && isfinite(p->y[i]))
			row(f, p->feasible[i] ? "feasible" : "infeasible", p->x[i], p->y[i]);
	qcar_design *sorted = malloc((d->n_front ? d->n_front : 1) * sizeof *sorted);
	if (!sorted)
		return cli_error(CLI_RUNTIME, "--plot", "out of memory");
	memcpy(sorted, d->front, d->n_front * sizeof *sorted);
	by_first = d->a->objectives;
	qsort(sorted, d->n_front, sizeof *sorted, by_first_objective);
	for (size_t i = 0; i < d->n_front; i++) {
		const double x = sorted[i].value[d->a->objectives[0]];
		const double y = sorted[i].value[d->a->objectives[1]];
		if (isfinite(x) && isfinite(y))
			row(f, "front", x, y);
	}
	free(sorted);
	if (p->has_table1 && isfinite(p->table1[0]) && isfinite(p->table1[1]))
		row(f, "table1", p->table1[0], p->table1[1]);
	return ferror(f) ? cli_error(CLI_RUNTIME, "--plot", "cannot write the plot data") : CLI_OK;
}

/* An axis label: the metric and its unit. */
static void axis_label(char *buf, size_t cap, qcar_sweep_value v)
{
	static const char *const unit[QCAR_SWEEP_VALUE_COUNT] = {
		"Hz", "1", "Hz", "1", "m/s^2", "m/s^2", "m", "N", "1" };
	snprintf(buf, cap, "%s (%s)", qcar_sweep_value_name(v), unit[v]);
}

int cli_sweep_plot_draw(const cli_sweep_plot *p, const cli_sweep_args *a, const char *path,
                        const qcar_design *front, size_t n_front)
{
	char title[200], xlabel[64], ylabel[64], shown[160];
	qcar_road_class cls = QCAR_ROAD_CLASS_C;
	qcar_road_class_of(a->sweep.road.gd0_m3, &cls);
	snprintf(title, sizeof title, "%llu designs, road Gd(n_0) %g m^3 (class %s) at %g m/s",
	         (unsigned long long)(a->i1 - a->i0), a->sweep.road.gd0_m3,
	         qcar_road_class_name(cls), a->sweep.road.speed_m_s);
	axis_label(xlabel, sizeof xlabel, a->objectives[0]);
	axis_label(ylabel, sizeof ylabel, a->objectives[1]);
	if (p->stride > 1)
		snprintf(shown, sizeof shown, "1 in %llu designs", (unsigned long long)p->stride);
	else
		snprintf(shown, sizeof shown, "every design");
	const char *extra[] = { title, xlabel, ylabel, shown, NULL };
	plot_data d = { p, a, front, n_front };
	return cli_plot("sweep", path, write_data, &d, extra);
}
