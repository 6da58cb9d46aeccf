/* sweep_options.c - the command line of `qcar sweep`: ranges, the road,
 * constraints, objectives, threads and --shard. */
#include "cli.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum {
	OPT_RANDOM = 1, OPT_SEED, OPT_CLASS, OPT_GD0, OPT_SPEED, OPT_MAX, OPT_PARETO,
	OPT_OBJECTIVES, OPT_CHECK, OPT_THREADS, OPT_SHARD, OPT_QUIET, OPT_SET, OPT_COHERENCE,
	OPT_RANGE = 100
};

/* The most threads --threads takes. */
#define SWEEP_THREADS_MAX 1024

const cli_option cli_sweep_options[] = {
	{ "m1", "RANGE", "wheel mass, kg: X, LO:HI:N, LO:HI:N:log or A,B,C", OPT_RANGE },
	{ "m2", "RANGE", "body mass, kg (a range as --m1)", OPT_RANGE + 1 },
	{ "k", "RANGE", "suspension stiffness, N/m (a range as --m1)", OPT_RANGE + 2 },
	{ "c", "RANGE", "damping, N s/m (a range as --m1)", OPT_RANGE + 3 },
	{ "kt", "RANGE", "tire stiffness, N/m (a range as --m1)", OPT_RANGE + 4 },
	{ "set", "NAME=RANGE", "a range of any parameter of the model (repeatable; qcar model "
	  "lists them)", OPT_SET },
	{ "random", "N", "N random designs in the ranges (LO:HI, LO:HI:log) instead of "
	  "their product", OPT_RANDOM },
	{ "seed", "S", "seed of --random, default 1", OPT_SEED },
	{ "class", "A..H", "ISO 8608 road class; default C", OPT_CLASS },
	{ "gd0", "M3", "Gd(n0) in m^3 directly (instead of --class)", OPT_GD0 },
	{ "speed", "M/S", "forward speed; default 20", OPT_SPEED },
	{ "coherence", "C", "with --model: isotropic (default), independent or identical "
	  "left and right tracks", OPT_COHERENCE },
	{ "max", "METRIC=X", "constraint: feasible only where METRIC <= X (repeatable)", OPT_MAX },
	{ "pareto", NULL, "write only the feasible designs no other dominates", OPT_PARETO },
	{ "objectives", "LIST", "objectives of --pareto, minimised; default "
	  "body_acc_wk,tire_load_ratio", OPT_OBJECTIVES },
	{ "check", NULL, "compare every design's modes with dgeev (default: a sample)",
	  OPT_CHECK },
	{ "threads", "N", "worker threads, default the online processors", OPT_THREADS },
	{ "shard", "I/N", "shard I of N (0 <= I < N) only, default from SLURM_ARRAY_TASK_*; "
	  "none: all", OPT_SHARD },
	{ "quiet", NULL, "no progress line and no check line on stderr", OPT_QUIET },
	{ NULL, NULL, NULL, 0 },
};

void cli_sweep_args_init(cli_sweep_args *a)
{
	memset(a, 0, sizeof *a);
	qcar_space space;
	memset(&space, 0, sizeof space);
	space.seed = 1;
	a->sweep = qcar_sweep_default(&space);
	a->objectives[0] = QCAR_SWEEP_BODY_ACC_WK;
	a->objectives[1] = QCAR_SWEEP_TIRE_LOAD_RATIO;
	a->n_objectives = 2;
}

void cli_sweep_args_free(cli_sweep_args *a)
{
	qcar_ride_sweep_free(a->ride);
	a->ride = NULL;
}

/* --max NAME=X on a model: the name is a column of its sweep, known once
 * the model's modes are (cli_sweep_resolve). */
static int parse_model_max(cli_sweep_args *a, const char *value, const char *eq)
{
	double x;
	const size_t len = (size_t)(eq - value);
	if (qcar_number_parse(eq + 1, &x) != QCAR_OK)
		return cli_error(CLI_USAGE, "--max", "expected a decimal number after '%.*s=', got "
		                 "'%s'", (int)(len < 64 ? len : 64), value, eq + 1);
	for (int k = 0; k < a->n_max; k++)
		if (a->max[k].len == len && strncmp(a->max[k].name, value, len) == 0) {
			a->max[k].x = x;   /* the same column again: its last value */
			a->max[k].text = eq + 1;
			return CLI_OK;
		}
	if (a->n_max == QCAR_RIDE_SWEEP_MAX_VALUES)
		return cli_error(CLI_USAGE, "--max", "more constraints than columns");
	a->max[a->n_max].name = value;
	a->max[a->n_max].len = len;
	a->max[a->n_max].x = x;
	a->max[a->n_max].text = eq + 1;
	a->n_max++;
	return CLI_OK;
}

/* A range of parameter param of the model, as option shown gave it. */
static int add_model_range(cli_sweep_args *a, int param, const char *text, const char *shown)
{
	int k = 0;
	while (k < a->n_sets && a->set[k].param != param)
		k++;
	if (k == a->n_sets)
		a->n_sets++;   /* at most one per parameter: no overflow */
	a->set[k].param = param;
	a->set[k].text = text;
	snprintf(a->set[k].shown, sizeof a->set[k].shown, "%s", shown);
	return CLI_OK;
}

/* --set NAME=RANGE: on the quarter car NAME is one of --m1 ... --kt; on
 * another model any of its parameters. */
static int parse_set(cli_sweep_args *a, const char *value)
{
	const char *eq = strchr(value, '=');
	if (!eq || eq == value)
		return cli_error(CLI_USAGE, "--set", "expected NAME=RANGE, got '%s'", value);
	const size_t len = (size_t)(eq - value);
	const int shown_len = (int)(len < 40 ? len : 40);
	char shown[80];
	snprintf(shown, sizeof shown, "--set %.*s", shown_len, value);
	const qcar_ride *m = cli_model();
	if (!m) {
		for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
			const char *name = qcar_param_name((qcar_param)p);
			if (strlen(name) == len && strncmp(name, value, len) == 0) {
				a->range_text[p] = eq + 1;
				snprintf(a->range_where[p], sizeof a->range_where[p], "%s", shown);
				return CLI_OK;
			}
		}
		return cli_error(CLI_USAGE, "--set", "the model 'quarter' has no parameter '%.*s' "
		                 "(m1, m2, k, c, kt)", shown_len, value);
	}
	char name[QCAR_RIDE_NAME_MAX];
	int param = -1;
	if (len < sizeof name) {
		memcpy(name, value, len);
		name[len] = '\0';
		param = qcar_ride_param_index(m, name);
	}
	if (param < 0)
		return cli_error(CLI_USAGE, "--set", "the model '%s' has no parameter '%.*s' (qcar "
		                 "model --model ... lists them)", m->name, shown_len, value);
	return add_model_range(a, param, eq + 1, shown);
}

static int parse_max(cli_sweep_args *a, const char *value)
{
	const char *eq = strchr(value, '=');
	char name[64];
	qcar_sweep_value v;
	if (eq && eq > value && cli_model())
		return parse_model_max(a, value, eq);
	if (!eq || (size_t)(eq - value) >= sizeof name)
		return cli_error(CLI_USAGE, "--max", "expected METRIC=X, got '%s'", value);
	memcpy(name, value, (size_t)(eq - value));
	name[eq - value] = '\0';
	if (qcar_sweep_value_from_name(name, &v) != QCAR_OK)
		return cli_error(CLI_USAGE, "--max", "unknown metric '%s' (body_fn_hz, body_zeta, "
		                 "wheel_fn_hz, wheel_zeta, body_acc, body_acc_wk, travel, tire_load, "
		                 "tire_load_ratio)", name);
	/* The same metric again: its last value, as for any option. */
	double x;
	if (qcar_number_parse(eq + 1, &x) != QCAR_OK)
		return cli_error(CLI_USAGE, "--max", "expected a decimal number after '%s=', got "
		                 "'%s'", name, eq + 1);
	a->sweep.max[v] = x;
	a->max_text[v] = eq + 1;
	return CLI_OK;
}

/* "I/N" with 0 <= I < N, or "none". */
static int parse_shard(cli_sweep_args *a, const char *value)
{
	if (strcmp(value, "none") == 0) {
		a->sharded = 0;
		a->no_shard = 1;
		return CLI_OK;
	}
	a->no_shard = 0;
	const char *slash = strchr(value, '/');
	char left[32];
	long i, n;
	if (!slash || (size_t)(slash - value) >= sizeof left)
		return cli_error(CLI_USAGE, "--shard", "expected I/N or none, got '%s'", value);
	memcpy(left, value, (size_t)(slash - value));
	left[slash - value] = '\0';
	if (cli_count("--shard", left, 0, LONG_MAX, &i) || cli_count("--shard", slash + 1, 1,
	                                                              LONG_MAX, &n))
		return CLI_USAGE;
	if (i >= n)
		return cli_error(CLI_USAGE, "--shard", "need 0 <= I < N, got '%s'", value);
	a->sharded = 1;
	a->shard_i = (uint64_t)i;
	a->shard_n = (uint64_t)n;
	return CLI_OK;
}

int cli_sweep_on_option(void *ctx, const cli_option *opt, const char *value)
{
	cli_sweep_args *a = ctx;
	qcar_road *road = &a->sweep.road;
	const char *bad;
	long n;
	if (opt->id >= OPT_RANGE && opt->id < OPT_RANGE + QCAR_PARAM_COUNT) {
		const qcar_ride *m = cli_model();
		char shown[16];
		snprintf(shown, sizeof shown, "--%s", opt->name);
		if (!m) {
			a->range_text[opt->id - OPT_RANGE] = value;
			snprintf(a->range_where[opt->id - OPT_RANGE], sizeof a->range_where[0], "%s", shown);
			return CLI_OK;
		}
		/* On another model --m1 is --set m1, when it has an m1. */
		const int param = qcar_ride_param_index(m, opt->name);
		if (param < 0)
			return cli_error(CLI_USAGE, shown, "the model '%s' has no parameter '%s' (with "
			                 "--model use --set NAME=RANGE)", m->name, opt->name);
		return add_model_range(a, param, value, shown);
	}
	switch (opt->id) {
	case OPT_RANDOM:
		if (cli_count("--random", value, 1, LONG_MAX, &n))
			return CLI_USAGE;
		a->sweep.space.random_n = (uint64_t)n;
		return CLI_OK;
	case OPT_SEED:
		if (cli_count("--seed", value, 0, LONG_MAX, &n))
			return CLI_USAGE;
		a->sweep.space.seed = (uint64_t)n;
		a->has_seed = 1;
		return CLI_OK;
	case OPT_CLASS:
	case OPT_GD0:
	case OPT_SPEED:
		return cli_road_option(opt->name, value, road, &a->has_class, &a->has_gd0);
	case OPT_MAX:
		return parse_max(a, value);
	case OPT_PARETO:
		a->pareto = 1;
		return CLI_OK;
	case OPT_SET:
		return parse_set(a, value);
	case OPT_COHERENCE:
		if (!cli_model())
			return cli_error(CLI_USAGE, "--coherence", "applies with --model (the quarter car "
			                 "has one track)");
		if (qcar_coherence_from_name(value, &a->coherence) != QCAR_OK)
			return cli_error(CLI_USAGE, "--coherence", "expected isotropic, independent or "
			                 "identical, got '%s'", value);
		a->has_coherence = 1;
		return CLI_OK;
	case OPT_OBJECTIVES:
		a->has_objectives = 1;
		if (cli_model()) {   /* the model's columns, resolved with the plan */
			a->objectives_text = value;
			return CLI_OK;
		}
		a->n_objectives = qcar_batch_objectives_parse(value, a->objectives, &bad);
		return a->n_objectives ? CLI_OK
		                       : cli_error(CLI_USAGE, "--objectives", "%s in '%s'", bad, value);
	case OPT_CHECK:
		a->sweep.check_all = 1;
		return CLI_OK;
	case OPT_THREADS:
		if (cli_count("--threads", value, 1, SWEEP_THREADS_MAX, &a->threads))
			return CLI_USAGE;
		return CLI_OK;
	case OPT_SHARD:
		return parse_shard(a, value);
	case OPT_QUIET:
		a->quiet = 1;
		return CLI_OK;
	}
	return cli_unexpected_option(opt);
}

/* The ranges, and the option to name when the product is too large. */
static int make_space(cli_sweep_args *a, const cli_common *common)
{
	qcar_space *space = &a->sweep.space;
	const int random = space->random_n != 0;
	uint64_t product = 1;
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		char where[80];
		if (a->range_text[p])
			snprintf(where, sizeof where, "%s", a->range_where[p]);
		else
			snprintf(where, sizeof where, "--%s", qcar_param_describe((qcar_param)p)->option);
		qcar_range *r = &space->range[p];
		if (!a->range_text[p]) {
			memset(r, 0, sizeof *r);
			r->kind = QCAR_RANGE_FIXED;
			r->lo = r->hi = qcar_vehicle_get(&common->vehicle, (qcar_param)p);
			r->n = 1;
		} else {
			qcar_error err;
			err.message[0] = '\0';
			qcar_status st = qcar_range_parse(a->range_text[p], (qcar_param)p, random, r, &err);
			if (st != QCAR_OK)
				return cli_error(st == QCAR_ENOMEM ? CLI_RUNTIME : CLI_USAGE, where, "%s",
				                 err.message[0] ? err.message : qcar_strerror(st));
		}
		if (!random && product > QCAR_SPACE_MAX_DESIGNS / r->n)
			return cli_error(CLI_USAGE, where, "more than 2^63 designs in the product of the "
			                 "ranges");
		product *= r->n;
	}
	if (qcar_space_count(space, &a->total) != QCAR_OK)
		return cli_error(CLI_USAGE, random ? "--random" : "--kt", "more than 2^63 designs");
	return CLI_OK;
}

static int resolve_run(cli_sweep_args *a, const char *(*env)(const char *name));

/* The objectives of a model's sweep without --objectives: the first
 * comfort row (else the first weighted row, else the first row), and the
 * first load_ratio output's row beside it. */
static int default_objectives(const qcar_ride_sweep *sweep, int *out)
{
	const qcar_ride *m = qcar_ride_sweep_model(sweep);
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(sweep);
	const int first = 2 * c->nmode;
	int comfort = -1, weighted = -1, ratio = -1;
	for (int r = 0; r < c->nrow; r++) {
		const qcar_ride_row *row = &c->row[r];
		if (row->kind == QCAR_RIDE_ROW_COMFORT && comfort < 0)
			comfort = r;
		if (row->kind == QCAR_RIDE_ROW_WEIGHTED && weighted < 0)
			weighted = r;
		if (row->kind == QCAR_RIDE_ROW_OUTPUT && ratio < 0 &&
		    m->output[row->output].kind == QCAR_OUTPUT_LOAD_RATIO)
			ratio = r;
	}
	int n = 0;
	out[n++] = first + (comfort >= 0 ? comfort : weighted >= 0 ? weighted : 0);
	if (ratio >= 0 && first + ratio != out[0])
		out[n++] = first + ratio;
	return n;
}

/* The error of a model that --set made invalid, at that option. */
static int model_refused(qcar_status st, const qcar_error *err, const char *shown)
{
	return cli_error(st == QCAR_ENOMEM ? CLI_RUNTIME : CLI_USAGE, shown, "%s",
	                 err->message[0] ? err->message : qcar_strerror(st));
}

/* A sweep of another model than the quarter car: its plan.  Single
 * values first, on the base design whose modes name the columns; then
 * the ranges, each assembled at its ends; the road, constraints and
 * objectives. */
static int resolve_model(cli_sweep_args *a, const cli_common *common)
{
	const int random = a->sweep.space.random_n != 0;
	if (common->plot)
		return cli_error(CLI_USAGE, "--plot", "draws the quarter car's sweep only (with "
		                 "--model, plot the CSV's columns)");
	qcar_ride *base = qcar_ride_alloc();
	qcar_range *range = malloc(sizeof *range * (size_t)(a->n_sets ? a->n_sets : 1));
	if (!base || !range) {
		qcar_ride_free(base);
		free(range);
		return cli_error(CLI_RUNTIME, "sweep", "out of memory");
	}
	qcar_ride_copy(base, common->ride);
	int rc = CLI_OK;
	qcar_error err;
	for (int k = 0; rc == CLI_OK && k < a->n_sets; k++) {
		const char *name = base->param[a->set[k].param].name;
		err.message[0] = '\0';
		qcar_status st = qcar_range_parse_any(a->set[k].text, name, random, &range[k], &err);
		if (st == QCAR_OK && range[k].kind == QCAR_RANGE_FIXED &&
		    (st = qcar_ride_set(base, name, range[k].lo, &err)) == QCAR_OK)
			st = qcar_ride_assemble(base, &err);
		if (st != QCAR_OK)
			rc = model_refused(st, &err, a->set[k].shown);
	}
	if (rc == CLI_OK) {
		err.message[0] = '\0';
		qcar_status st = qcar_ride_sweep_alloc(base, &a->ride, &err);
		if (st != QCAR_OK)
			rc = cli_error(CLI_RUNTIME, "sweep", "%s", err.message[0] ? err.message
			                                                        : qcar_strerror(st));
	}
	for (int k = 0; rc == CLI_OK && k < a->n_sets; k++) {
		if (range[k].kind == QCAR_RANGE_FIXED)
			continue;
		err.message[0] = '\0';
		qcar_status st = qcar_ride_sweep_set_range(a->ride, a->set[k].param, &range[k], &err);
		if (st != QCAR_OK)
			rc = model_refused(st, &err, a->set[k].shown);
	}
	qcar_ride_free(base);
	free(range);
	if (rc != CLI_OK)
		return rc;
	qcar_ride_sweep_set_random(a->ride, a->sweep.space.random_n, a->sweep.space.seed);
	qcar_ride_sweep_set_check_all(a->ride, a->sweep.check_all);
	a->coherence = a->has_coherence ? a->coherence : QCAR_COHERENCE_ISOTROPIC;
	if (qcar_ride_sweep_set_road(a->ride, &a->sweep.road, a->coherence) != QCAR_OK)
		return cli_error(CLI_USAGE, "--speed", "a road the sweep cannot take");
	const char *model = qcar_ride_sweep_model(a->ride)->name;
	for (int k = 0; k < a->n_max; k++) {
		char name[QCAR_RIDE_SWEEP_NAME_MAX];
		int v = -1;
		if (a->max[k].len < sizeof name) {
			memcpy(name, a->max[k].name, a->max[k].len);
			name[a->max[k].len] = '\0';
			v = qcar_ride_sweep_value_index(a->ride, name);
		}
		if (v < 0)
			return cli_error(CLI_USAGE, "--max", "no column '%.*s' in the sweep of model '%s' "
			                 "(the header of --format csv names them)",
			                 (int)(a->max[k].len < 64 ? a->max[k].len : 64), a->max[k].name,
			                 model);
		a->max_column[k] = v;
		qcar_ride_sweep_set_max(a->ride, v, a->max[k].x);
	}
	if (a->objectives_text) {
		const char *bad;
		a->n_objectives = qcar_batch_ride_objectives_parse(a->ride, a->objectives_text,
		                                                   a->ride_objectives, &bad);
		if (!a->n_objectives)
			return cli_error(CLI_USAGE, "--objectives", "%s in '%s' (columns of the sweep of "
			                 "model '%s')", bad, a->objectives_text, model);
	} else {
		a->n_objectives = default_objectives(a->ride, a->ride_objectives);
	}
	qcar_status st = qcar_ride_sweep_count(a->ride, &a->total);
	if (st != QCAR_OK)
		return cli_error(CLI_USAGE, random ? "--random" : "--set", "more than 2^63 designs in "
		                 "the product of the ranges");
	return CLI_OK;
}

int cli_sweep_resolve(cli_sweep_args *a, const cli_common *common,
                      const char *(*env)(const char *name))
{
	int rc;
	if ((rc = cli_road_given(a->has_class, a->has_gd0)) != CLI_OK)
		return rc;
	if (a->has_seed && !a->sweep.space.random_n)
		return cli_error(CLI_USAGE, "--seed", "applies to --random only");
	if (common->ride) {
		if (a->has_objectives && common->format == CLI_CSV && !a->pareto)
			return cli_error(CLI_USAGE, "--objectives", "applies to --pareto or the table's "
			                 "summary (the CSV of every design has no objectives)");
		if ((rc = resolve_model(a, common)) != CLI_OK)
			return rc;
		return resolve_run(a, env);
	}
	/* The objectives serve the front, the plot and the table's summary: a
	 * CSV of every design has no use for them. */
	if (a->has_objectives && common->format == CLI_CSV && !a->pareto && !common->plot)
		return cli_error(CLI_USAGE, "--objectives", "applies to --pareto, --plot or the "
		                 "table's summary (the CSV of every design has no objectives)");
	if (common->plot && a->n_objectives < 2)
		return cli_error(CLI_USAGE, "--plot", "needs two objectives to draw (--objectives A,B)");
	if ((rc = make_space(a, common)) != CLI_OK)
		return rc;
	return resolve_run(a, env);
}

/* The shard and the threads. */
static int resolve_run(cli_sweep_args *a, const char *(*env)(const char *name))
{
	int rc;
	if (!a->sharded && !a->no_shard && (rc = cli_sweep_slurm_shard(a, env)) != CLI_OK)
		return rc;
	if (!a->sharded) {
		a->shard_i = 0;
		a->shard_n = 1;
	}
	qcar_shard_bounds(a->total, a->shard_i, a->shard_n, &a->i0, &a->i1);
	if (!a->threads) {
		long n = sysconf(_SC_NPROCESSORS_ONLN);
		a->threads = n < 1 ? 1 : n > SWEEP_THREADS_MAX ? SWEEP_THREADS_MAX : n;
	}
	return CLI_OK;
}
