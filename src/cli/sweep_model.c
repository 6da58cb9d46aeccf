/* sweep_model.c - `qcar sweep --model M` for a model other than the
 * quarter car: the library's plan run by its engine (qcar_batch_ride_run),
 * the rows streamed, the front, a shard's trailer or the table. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct model_sink {
	FILE *f;
	const char *where;
	const cli_sweep_args *a;
	qcar_pareto *front;     /* over the objectives' values (qcar_ride_design_point) */
	uint64_t candidates;
	cli_sweep_model_summary *summary;   /* NULL for the CSV */
	uint64_t checksum;
	cli_progress *progress;
	int rc;
} model_sink;

static qcar_status sink(void *ctx, const qcar_ride_design *rows, size_t n, const char *text,
                        size_t len)
{
	model_sink *s = ctx;
	const cli_sweep_args *a = s->a;
	if (text && (fwrite(text, 1, len, s->f) != len || ferror(s->f))) {
		s->rc = cli_error(CLI_RUNTIME, s->where, "write failed");
		return QCAR_EIO;
	}
	if (text && a->sharded)
		qcar_batch_fnv1a(&s->checksum, text, len);
	for (size_t i = 0; s->front && i < n; i++) {
		qcar_design point;
		qcar_ride_design_point(&rows[i], a->ride_objectives, a->n_objectives, &point);
		if (qcar_pareto_add(s->front, &point) != QCAR_OK) {
			s->rc = cli_error(CLI_RUNTIME, "--pareto", "out of memory");
			return QCAR_ENOMEM;
		}
		s->candidates += (uint64_t)qcar_batch_ride_front_candidate(&rows[i], a->ride_objectives,
		                                                           a->n_objectives);
	}
	if (s->summary)
		cli_sweep_model_summary_add(s->summary, a, rows, n);
	return QCAR_OK;
}

static void progress(void *ctx, uint64_t done)
{
	cli_progress_update(((model_sink *)ctx)->progress, done);
}

static int check_failed(const qcar_sweep_check *c)
{
	if (c->label_mismatches)
		return cli_error(CLI_RUNTIME, "check", "%llu designs whose modes differ from "
		                 "qcar_ride_modes_compute's", (unsigned long long)c->label_mismatches);
	int rc = cli_sweep_check_modes(c);
	if (rc != CLI_OK)
		return rc;
	if (!(c->max_rms_rel <= QCAR_RIDE_SWEEP_CHECK_RMS_RTOL))
		return cli_error(CLI_RUNTIME, "check", "design %llu: a road row differs from "
		                 "qcar_ride_road_lyapunov_rows' by %.3g (relative), above %g",
		                 (unsigned long long)c->worst_rms_index, c->max_rms_rel,
		                 QCAR_RIDE_SWEEP_CHECK_RMS_RTOL);
	return CLI_OK;
}

/* The front's designs evaluated again, whole (a design is a function of
 * its index): rows[0 .. n), or NULL when out of memory. */
static qcar_ride_design *front_rows(const cli_sweep_args *a, const qcar_design *front, size_t n,
                                    qcar_error *err)
{
	if (!n)
		return NULL;
	qcar_ride_design *rows = qcar_ride_designs_alloc(a->ride, n);
	qcar_ride_sweep_workspace *ws = qcar_ride_sweep_workspace_alloc(a->ride);
	qcar_status st = rows && ws ? QCAR_OK : QCAR_ENOMEM;
	for (size_t i = 0; st == QCAR_OK && i < n; i++)
		st = qcar_ride_sweep_eval(a->ride, front[i].index, front[i].index + 1, &rows[i], ws, NULL,
		                          err);
	qcar_ride_sweep_workspace_free(ws);
	if (st != QCAR_OK) {
		qcar_ride_designs_free(rows);
		return NULL;
	}
	return rows;
}

/* The trailer's list of objectives: the columns' names. */
static void objective_names(const cli_sweep_args *a, char *buf, size_t cap)
{
	const qcar_ride_sweep_columns *c = qcar_ride_sweep_columns_of(a->ride);
	size_t len = 0;
	buf[0] = '\0';
	for (int k = 0; k < a->n_objectives; k++)
		len += (size_t)snprintf(buf + len, len < cap ? cap - len : 0, "%s%s", k ? "," : "",
		                        c->name[a->ride_objectives[k]]);
}

static int finish(const cli_sweep_args *a, int csv, model_sink *s, const qcar_sweep_check *check)
{
	size_t n_front = 0;
	const qcar_design *front = s->front ? qcar_pareto_designs(s->front, &n_front) : NULL;
	if (!front && s->candidates)
		return cli_error(CLI_RUNTIME, "--pareto", "out of memory");
	qcar_error err;
	err.message[0] = '\0';
	qcar_ride_design *rows = front_rows(a, front, n_front, &err);
	if (n_front && !rows)
		return cli_error(CLI_RUNTIME, "--pareto", "%s", err.message[0] ? err.message
		                                                       : "out of memory");
	if (!csv) {
		cli_sweep_model_write_table(s->f, a, s->summary, rows, n_front, check);
		qcar_ride_designs_free(rows);
		return CLI_OK;
	}
	const size_t cap = qcar_batch_ride_row_max(a->ride);
	char *row = malloc(cap);
	if (!row) {
		qcar_ride_designs_free(rows);
		return cli_error(CLI_RUNTIME, "sweep", "out of memory");
	}
	for (size_t i = 0; a->pareto && i < n_front; i++) {
		size_t len = qcar_batch_ride_row_format(a->ride, &rows[i], row);
		fwrite(row, 1, len, s->f);
		qcar_batch_fnv1a(&s->checksum, row, len);
	}
	free(row);
	qcar_ride_designs_free(rows);
	if (a->sharded) {
		qcar_shard_trailer t;
		memset(&t, 0, sizeof t);
		t.i = a->shard_i;
		t.n = a->shard_n;
		t.total = a->total;
		t.hash = qcar_batch_ride_hash(a->ride, a->ride_objectives, a->n_objectives);
		t.has_checksum = 1;
		t.checksum = s->checksum;
		t.pareto = a->pareto;
		t.n_objectives = a->n_objectives;
		objective_names(a, t.objective_names, sizeof t.objective_names);
		char line[QCAR_SHARD_TRAILER_MAX];
		fwrite(line, 1, qcar_shard_trailer_format(&t, line), s->f);
	}
	return CLI_OK;
}

int cli_sweep_model_run(const cli_sweep_args *a, const cli_common *common)
{
	const int csv = common->format == CLI_CSV;
	/* The table's summary shows the front too. */
	qcar_pareto *front = NULL;
	if (a->pareto || !csv) {
		qcar_sweep_value obj[QCAR_PARETO_MAX_OBJECTIVES];
		for (int k = 0; k < a->n_objectives; k++)
			obj[k] = (qcar_sweep_value)k;   /* the points hold the objectives in order */
		if (!(front = qcar_pareto_alloc(obj, a->n_objectives)))
			return cli_error(CLI_RUNTIME, "--pareto", "out of memory");
	}
	cli_sweep_model_summary summary;
	int rc = csv ? CLI_OK : cli_sweep_model_summary_init(&summary, a);
	cli_out out;
	if (rc == CLI_OK && (rc = cli_out_open(&out, common->output)) != CLI_OK && !csv)
		cli_sweep_model_summary_free(&summary);
	if (rc != CLI_OK) {
		qcar_pareto_free(front);
		return rc;
	}
	cli_progress progress_line;
	model_sink s = { out.stream, out.where, a, front, 0, csv ? NULL : &summary,
	                 QCAR_FNV1A_OFFSET, &progress_line, CLI_OK };
	if (csv) {
		const size_t n = qcar_batch_ride_header(a->ride, NULL, 0);
		char *header = malloc(n + 1);
		if (!header)
			rc = cli_error(CLI_RUNTIME, "sweep", "out of memory");
		else {
			qcar_batch_ride_header(a->ride, header, n + 1);
			fprintf(out.stream, "%s\n", header);
			free(header);
		}
	}
	const int rows_on_tty = csv && !a->pareto && !common->output && isatty(1);
	qcar_sweep_check check = qcar_sweep_check_init();
	if (rc == CLI_OK) {
		cli_progress_start(&progress_line, a->i1 - a->i0, !a->quiet && isatty(2) && !rows_on_tty);
		const qcar_batch_ride_options opt = { a->i0, a->i1, a->threads, csv && !a->pareto, sink,
		                                      progress, 1000 / CLI_PROGRESS_HZ, &s };
		qcar_error err;
		err.message[0] = '\0';
		qcar_status st = qcar_batch_ride_run(a->ride, &opt, &check, &err);
		cli_progress_end(&progress_line);
		if (s.rc != CLI_OK)
			rc = s.rc;
		else if (st != QCAR_OK)
			rc = cli_error(CLI_RUNTIME, "sweep", "%s", err.message[0] ? err.message
			                                                     : qcar_strerror(st));
	}
	if (rc == CLI_OK)
		rc = check_failed(&check);
	if (rc == CLI_OK)
		rc = finish(a, csv, &s, &check);
	if (!csv)
		cli_sweep_model_summary_free(&summary);
	qcar_pareto_free(front);
	if (rc != CLI_OK) {
		cli_out_abort(&out);
		return rc;
	}
	if ((rc = cli_out_close(&out)) != CLI_OK)
		return rc;
	if (csv)
		cli_sweep_unsolved_notice(stderr, &check);
	if (csv && !a->quiet)
		fprintf(stderr, "qcar: checked %llu designs against qcar_ride_modes_compute and "
		        "qcar_ride_road_lyapunov_rows: fn %.2g, zeta %.2g, rms %.2g%s\n",
		        (unsigned long long)check.checked, check.max_fn_rel, check.max_zeta_rel,
		        check.max_rms_rel, check.infinite_disagreements ? " (some rows infinite by one "
		        "route only: see the table)" : "");
	return CLI_OK;
}
