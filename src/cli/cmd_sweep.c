/* cmd_sweep.c - `qcar sweep`: many designs, their modes and ride metrics,
 * constraints and the Pareto front, in threads and in shards. */
#include "cli.h"

#include <stdlib.h>
#include <unistd.h>

const cli_command cli_sweep_command = {
	"sweep", "many designs: modes, ride metrics, constraints, Pareto fronts",
	"Evaluates every design of a space: each vehicle option takes a range, X\n"
	"(fixed), LO:HI:N (N values, linear, both ends), LO:HI:N:log or A,B,C; the\n"
	"designs are their product, numbered from 0 with kt varying fastest, then c,\n"
	"k, m2, m1 (or --random N designs drawn in the ranges).  For each design: the\n"
	"body and wheel-hop modes and the RMS ride metrics on the ISO 8608 road\n"
	"(w = 2, no band, as qcar road's lyapunov column).  CSV: one row per design in\n"
	"index order, numbers in their shortest exact form; --pareto keeps the feasible\n"
	"designs no other dominates.  The table is a summary.  --shard I/N (or a Slurm\n"
	"job array) evaluates one part; qcar merge joins the parts.\n\n"
	"With --model M (quarter-seat, half, full or a model file), --set NAME=RANGE\n"
	"gives any of its parameters a range (the last parameter of the model varies\n"
	"fastest) and each design has the model's parameters, its modes by label and\n"
	"every row of qcar road --model, exact by the Lyapunov route or else by\n"
	"quadrature (the CSV's last column, route, says which).",
	cli_sweep_options, cli_sweep_on_option, CLI_MODELS_ANY,
};

typedef struct sink_ctx {
	FILE *f;
	const char *where;
	qcar_pareto *front;
	uint64_t candidates;    /* designs offered that can be on the front */
	cli_sweep_summary *summary;
	cli_sweep_plot *plot;   /* NULL without --plot */
	const cli_sweep_args *a;
	uint64_t checksum;      /* of the rows written, for a shard's trailer */
	cli_progress *progress;
	int rc;                 /* CLI_OK, or the code of the failure the sink reported */
} sink_ctx;

/* The rows of one block, in index order, from qcar_batch_run. */
static qcar_status sink(void *ctx, const qcar_design *rows, size_t n, const char *text,
                        size_t len)
{
	sink_ctx *s = ctx;
	if (text && (fwrite(text, 1, len, s->f) != len || ferror(s->f))) {
		s->rc = cli_error(CLI_RUNTIME, s->where, "write failed");
		return QCAR_EIO;
	}
	if (text && s->a->sharded)
		qcar_batch_fnv1a(&s->checksum, text, len);
	for (size_t i = 0; s->front && i < n; i++) {
		if (qcar_pareto_add(s->front, &rows[i]) != QCAR_OK) {
			s->rc = cli_error(CLI_RUNTIME, "--pareto", "out of memory");
			return QCAR_ENOMEM;
		}
		s->candidates += (uint64_t)qcar_batch_front_candidate(&rows[i], s->a->objectives,
		                                                      s->a->n_objectives);
	}
	if (s->summary)
		cli_sweep_summary_add(s->summary, s->a, rows, n);
	if (s->plot)
		cli_sweep_plot_add(s->plot, s->a, rows, n);
	return QCAR_OK;
}

static void progress(void *ctx, uint64_t done)
{
	cli_progress_update(((sink_ctx *)ctx)->progress, done);
}

/* The sweep's designs through the library's engine, in a->threads threads. */
static int evaluate(const cli_sweep_args *a, int want_text, sink_ctx *s, qcar_sweep_check *check)
{
	const qcar_batch_options opt = { a->i0, a->i1, a->threads, want_text, sink, progress,
	                                 1000 / CLI_PROGRESS_HZ, s };
	qcar_error err;
	qcar_status st = qcar_batch_run(&a->sweep, &opt, check, &err);
	if (s->rc != CLI_OK)
		return s->rc;
	if (st != QCAR_OK)
		return cli_error(CLI_RUNTIME, "sweep", "%s", err.message[0] ? err.message
		                                                     : qcar_strerror(st));
	return CLI_OK;
}

static const char *environment(const char *name)
{
	return getenv(name);
}

static int check_failed(const qcar_sweep_check *c)
{
	if (c->label_mismatches)
		return cli_error(CLI_RUNTIME, "check", "%llu designs whose mode labels differ from "
		                 "dgeev's", (unsigned long long)c->label_mismatches);
	return cli_sweep_check_modes(c);
}

/* What follows the rows: the plot, then the front (--pareto) and a
 * shard's trailer, or the table. */
static int finish(const cli_sweep_args *a, int csv, sink_ctx *s, const qcar_sweep_check *check,
                  const char *plot_path)
{
	size_t n_front = 0;
	const qcar_design *front = s->front ? qcar_pareto_designs(s->front, &n_front) : NULL;
	if (!front && s->candidates)
		return cli_error(CLI_RUNTIME, "--pareto", "out of memory");
	/* The plot before the data are complete: if it fails, no file. */
	int rc = s->plot ? cli_sweep_plot_draw(s->plot, a, plot_path, front, n_front) : CLI_OK;
	if (rc != CLI_OK)
		return rc;
	if (!csv) {
		cli_sweep_write_table(s->f, a, s->summary, front, n_front, check);
		return CLI_OK;
	}
	char row[QCAR_BATCH_ROW_MAX];
	for (size_t i = 0; a->pareto && i < n_front; i++) {
		size_t len = qcar_batch_row_format(&front[i], row);
		fwrite(row, 1, len, s->f);
		qcar_batch_fnv1a(&s->checksum, row, len);
	}
	if (a->sharded) {
		qcar_shard_trailer t = { a->shard_i, a->shard_n, a->total,
		                         qcar_batch_hash(&a->sweep, a->objectives, a->n_objectives), 1,
		                         s->checksum, a->pareto, { 0 }, a->n_objectives, "" };
		for (int k = 0; k < a->n_objectives; k++)
			t.objectives[k] = a->objectives[k];
		char line[QCAR_SHARD_TRAILER_MAX];
		fwrite(line, 1, qcar_shard_trailer_format(&t, line), s->f);
	}
	return CLI_OK;
}

static int run(const cli_sweep_args *a, const cli_common *common, qcar_pareto *front)
{
	const int csv = common->format == CLI_CSV;
	cli_sweep_summary summary;
	cli_sweep_summary_init(&summary);
	cli_sweep_plot plot;
	int rc = common->plot ? cli_sweep_plot_init(&plot, a) : CLI_OK;
	cli_out out;
	if (rc == CLI_OK)
		rc = cli_out_open(&out, common->output);
	if (rc != CLI_OK) {
		if (common->plot)
			cli_sweep_plot_free(&plot);
		return rc;
	}
	cli_progress progress_line;
	sink_ctx s = { out.stream, out.where, front, 0, csv ? NULL : &summary,
	               common->plot ? &plot : NULL, a, QCAR_FNV1A_OFFSET, &progress_line, CLI_OK };
	if (csv)
		fprintf(out.stream, "%s\n", qcar_batch_header());
	/* Rows streaming onto a terminal show the progress themselves. */
	const int rows_on_tty = csv && !a->pareto && !common->output && isatty(1);
	cli_progress_start(&progress_line, a->i1 - a->i0, !a->quiet && isatty(2) && !rows_on_tty);
	qcar_sweep_check check = qcar_sweep_check_init();
	rc = evaluate(a, csv && !a->pareto, &s, &check);
	cli_progress_end(&progress_line);
	if (rc == CLI_OK)
		rc = check_failed(&check);
	if (rc == CLI_OK)
		rc = finish(a, csv, &s, &check, common->plot);
	if (common->plot)
		cli_sweep_plot_free(&plot);
	if (rc != CLI_OK) {
		cli_out_abort(&out);
		return rc;
	}
	if ((rc = cli_out_close(&out)) != CLI_OK)
		return rc;
	if (csv)
		cli_sweep_unsolved_notice(stderr, &check);
	if (csv && !a->quiet)
		fprintf(stderr, "qcar: checked %llu designs against dgeev: fn %.2g, zeta %.2g, %llu "
		        "fallbacks\n", (unsigned long long)check.checked, check.max_fn_rel,
		        check.max_zeta_rel, (unsigned long long)check.fallbacks);
	return CLI_OK;
}

int cmd_sweep(int argc, char **argv)
{
	cli_sweep_args a;
	cli_sweep_args_init(&a);
	cli_common common;
	int rc = cli_parse(argc, argv, &cli_sweep_command, &a, &common);
	if (rc)
		return rc;
	if ((rc = cli_sweep_resolve(&a, &common, environment)) != CLI_OK) {
		cli_sweep_args_free(&a);
		return rc;
	}
	/* A shard taken from the environment is not what the command line
	 * says: tell, whatever --quiet (a cluster's log keeps it). */
	cli_sweep_shard_notice(stderr, &a);
	if (a.ride) {
		rc = cli_sweep_model_run(&a, &common);
		cli_sweep_args_free(&a);
		return rc;
	}
	/* The table's summary shows the front too. */
	qcar_pareto *front = NULL;
	const int want_front = a.pareto || common.plot || common.format != CLI_CSV;
	if (want_front && !(front = qcar_pareto_alloc(a.objectives, a.n_objectives)))
		return cli_error(CLI_RUNTIME, "--pareto", "out of memory");
	rc = run(&a, &common, front);
	qcar_pareto_free(front);
	return rc;
}
