/* merge_front.c - `qcar merge --pareto`: the rows of the shards offered
 * to one front (their numbers, written shortest, read back exactly), and
 * the rows on it copied as read. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

typedef struct front_pass {
	qcar_pareto *front;
	FILE *out;
	const char *where;         /* out's name in messages */
	const qcar_design *keep;   /* the front, in index order, for the last pass */
	size_t n_keep, next;
	const qcar_sweep_value *obj;   /* of the front */
	const int *field;          /* a ride model's rows: the objectives' fields; else NULL */
	int n_obj;
	uint64_t candidates;       /* rows offered that can be on the front */
} front_pass;

/* A row as a design: its index, objectives (the quarter car's value
 * columns, or a model's objective fields in order) and feasible. */
static int offer_row(void *ctx, const cli_merge_file *f, uint64_t index, const char *line,
                     size_t len)
{
	front_pass *p = ctx;
	qcar_design d;
	if (p->field) {
		memset(&d, 0, sizeof d);
		d.index = index;
		d.feasible = qcar_batch_row_number(line, f->fields - 2) == 1.0;
		for (int k = 0; k < p->n_obj; k++)
			d.value[k] = qcar_batch_row_number(line, p->field[k]);
	} else {
		qcar_batch_row_read(line, len, index, &d);
	}
	p->candidates += (uint64_t)qcar_batch_front_candidate(&d, p->obj, p->n_obj);
	return qcar_pareto_add(p->front, &d) == QCAR_OK
	       ? CLI_OK : cli_error(CLI_RUNTIME, "--pareto", "out of memory");
}

static int keep_row(void *ctx, const cli_merge_file *f, uint64_t index, const char *line,
                    size_t len)
{
	(void)f;
	front_pass *p = ctx;
	if (p->next < p->n_keep && p->keep[p->next].index == index) {
		p->next++;
		if (fwrite(line, 1, len, p->out) != len)
			return cli_error(CLI_RUNTIME, p->where, "write failed");
	}
	return CLI_OK;
}

int cli_merge_objectives(const cli_merge_file *files, const char *text, qcar_sweep_value *obj,
                         int *n)
{
	const char *bad;
	const qcar_shard_trailer *t = &files[0].trailer;
	*n = 2;
	obj[0] = QCAR_SWEEP_BODY_ACC_WK;
	obj[1] = QCAR_SWEEP_TIRE_LOAD_RATIO;
	if (text &&
	    !(*n = qcar_batch_objectives_parse(text, obj, &bad)))
		return cli_error(CLI_USAGE, "--objectives", "%s in '%s'", bad, text);
	if (!t->pareto)
		return CLI_OK;
	int same = *n == t->n_objectives;
	for (int k = 0; same && k < *n; k++)
		same = obj[k] == t->objectives[k];
	if (text && !same)
		return cli_error(CLI_USAGE, "--objectives", "the shards' fronts are on other "
		                 "objectives (%s's trailer)", files[0].path);
	*n = t->n_objectives;
	memcpy(obj, t->objectives, sizeof t->objectives);
	return CLI_OK;
}

/* The field of the header called name (len bytes), -1 when none. */
static int header_field(const char *header, const char *name, size_t len)
{
	const char *s;
	size_t n;
	for (int k = 0; qcar_batch_row_field(header, k, &s, &n); k++)
		if (n == len && strncmp(s, name, len) == 0)
			return k;
	return -1;
}

int cli_merge_model_objectives(const cli_merge_file *files, const char *text, int *field,
                               int *n)
{
	const qcar_shard_trailer *t = &files[0].trailer;
	const char *list = t->pareto ? t->objective_names : text;
	if (!list)
		return cli_error(CLI_USAGE, "--objectives", "needed for shards of a model's sweep that "
		                 "are not fronts (its default objectives are the sweep's)");
	if (t->pareto && text && strcmp(text, t->objective_names) != 0)
		return cli_error(CLI_USAGE, "--objectives", "the shards' fronts are on other "
		                 "objectives (%s's trailer)", files[0].path);
	*n = 0;
	const int first_value = 1, last_value = files[0].fields - 3;
	for (const char *tok = list; *tok;) {
		const size_t len = strcspn(tok, ",");
		const int k = len ? header_field(files[0].header, tok, len) : -1;
		if (k < first_value || k > last_value)
			return cli_error(CLI_USAGE, "--objectives", "no column '%.*s' in %s's header",
			                 (int)(len < 64 ? len : 64), tok, files[0].path);
		for (int i = 0; i < *n; i++)
			if (field[i] == k)
				return cli_error(CLI_USAGE, "--objectives", "a column listed twice in '%s'",
				                 list);
		if (*n == QCAR_PARETO_MAX_OBJECTIVES)
			return cli_error(CLI_USAGE, "--objectives", "more objectives than a front takes "
			                 "in '%s'", list);
		field[(*n)++] = k;
		tok += len + (tok[len] == ',');
	}
	if (!*n)
		return cli_error(CLI_USAGE, "--objectives", "expected column names separated by "
		                 "commas, got '%s'", list);
	return CLI_OK;
}

int cli_merge_write_front(cli_merge_file *files, int n_files, const qcar_sweep_value *obj,
                          const int *field, int n_obj, FILE *out, const char *where)
{
	int rc = CLI_OK;
	qcar_sweep_value positions[QCAR_PARETO_MAX_OBJECTIVES];
	for (int k = 0; k < n_obj; k++)
		positions[k] = (qcar_sweep_value)k;   /* a model's point holds its objectives in order */
	if (field)
		obj = positions;
	front_pass p = { qcar_pareto_alloc(obj, n_obj), out, where, NULL, 0, 0, obj, field, n_obj,
	                 0 };
	if (!p.front)
		return cli_error(CLI_RUNTIME, "--pareto", "out of memory");
	for (int k = 0; rc == CLI_OK && k < n_files; k++)
		rc = cli_merge_scan(&files[k], offer_row, &p);
	p.keep = qcar_pareto_designs(p.front, &p.n_keep);
	if (rc == CLI_OK && !p.keep && p.candidates)
		rc = cli_error(CLI_RUNTIME, "--pareto", "out of memory");
	for (int k = 0; rc == CLI_OK && k < n_files; k++)
		rc = cli_merge_scan(&files[k], keep_row, &p);
	qcar_pareto_free(p.front);
	return rc;
}

