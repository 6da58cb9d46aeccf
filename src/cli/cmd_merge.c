/* cmd_merge.c - `qcar merge`: the CSV files of a sweep's shards joined
 * into the file one run would have written, byte for byte.
 *
 * Every file is read through once to check it (header, rows, trailer) and
 * the set of shards (one sweep, each shard once, none missing) before
 * anything is written; then the rows are copied as read, shard after
 * shard, or with --pareto offered to a front whose rows are copied in a
 * last pass.  Memory: a line per file, and the front. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

typedef struct merge_args {
	int pareto;
	const char *output, *objectives_text;
	const char *objectives_bad;   /* not the quarter car's metrics: why */
	cli_merge_file *files;
	int n_files;
} merge_args;

const char cli_merge_summary[] = "joins the CSV files of sweep shards into one";

static void help(void)
{
	printf("usage: qcar merge [--pareto] [--objectives LIST] [-o FILE] FILE...\n\n"
	       "Joins the CSV files of the shards of one qcar sweep (--shard I/N, or a Slurm\n"
	       "job array) into the file a single run would have written: one header, every\n"
	       "row in index order, no trailer.  Each file must end in its shard trailer; the\n"
	       "files may be given in any order, and every shard must be there.\n\n"
	       "merge options:\n"
	       "  --pareto                 keep only the front (needed for shards of sweep\n"
	       "                           --pareto; re-filters the union of their fronts)\n"
	       "  --objectives LIST        objectives of --pareto for shards that do not name\n"
	       "                           them; default body_acc_wk,tire_load_ratio\n"
	       "  --output FILE            write to FILE instead of stdout (also -o)\n"
	       "  --format csv             the only format (accepted for symmetry with sweep)\n"
	       "  --help                   show this help\n\n"
	       "Exit status: 0 success, 1 runtime failure, 2 usage or input error.\n");
}

/* The value of option name at argv[*i] ("--name=V" or "--name V"). */
static int value_of(int argc, char **argv, int *i, const char *name, const char **out)
{
	const char *arg = argv[*i];
	size_t n = strlen(name);
	if (arg[n] == '=') {
		*out = arg + n + 1;
	} else if (*i + 1 < argc) {
		*out = argv[++*i];
	} else {
		return cli_error(CLI_USAGE, name, "missing value");
	}
	return **out ? CLI_OK : cli_error(CLI_USAGE, name, "empty value");
}

static int is_option(const char *arg, const char *name)
{
	size_t n = strlen(name);
	return strncmp(arg, name, n) == 0 && (arg[n] == '\0' || arg[n] == '=');
}

/* Whether the file at path begins with the header of a ride model's
 * sweep (a first look; the scan judges the file). */
static int model_header(const char *path)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return 0;
	char *line = NULL;
	size_t cap = 0;
	ssize_t n = getline(&line, &cap, f);
	fclose(f);
	int kind = 0;
	if (n > 0) {
		line[strcspn(line, "\r\n")] = '\0';
		kind = qcar_shard_header_kind(strncmp(line, "\xEF\xBB\xBF", 3) == 0 ? line + 3 : line);
	}
	free(line);
	return kind == 2;
}

static int parse(int argc, char **argv, merge_args *m)
{
	int rc, only_files = 0;
	for (int i = 1; i < argc; i++) {
		const char *arg = argv[i];
		if (only_files || arg[0] != '-' || !arg[1]) {
			m->files[m->n_files++].path = arg;
		} else if (strcmp(arg, "--") == 0) {
			only_files = 1;
		} else if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
			help();
			return CLI_HELP;
		} else if (strcmp(arg, "--pareto") == 0) {
			m->pareto = 1;
		} else if (strcmp(arg, "-o") == 0 || is_option(arg, "--output")) {
			if ((rc = value_of(argc, argv, &i, arg[1] == 'o' ? "-o" : "--output",
			                   &m->output)) != CLI_OK)
				return rc;
		} else if (is_option(arg, "--format")) {
			const char *format;
			if ((rc = value_of(argc, argv, &i, "--format", &format)) != CLI_OK)
				return rc;
			if (strcmp(format, "csv") != 0)
				return cli_error(CLI_USAGE, "--format", "merge writes CSV only, got '%s'",
				                 format);
		} else if (is_option(arg, "--objectives")) {
			qcar_sweep_value obj[QCAR_PARETO_MAX_OBJECTIVES];
			const char *bad;
			if ((rc = value_of(argc, argv, &i, "--objectives", &m->objectives_text)) != CLI_OK)
				return rc;
			/* Not the quarter car's: perhaps a model's columns (merge_args) */
			m->objectives_bad = qcar_batch_objectives_parse(m->objectives_text, obj, &bad)
			                    ? NULL : bad;
		} else {
			char shown[80];
			snprintf(shown, sizeof shown, "%.*s", (int)strcspn(arg, "="), arg);
			return cli_error(CLI_USAGE, shown, "unknown option (see qcar merge --help)");
		}
	}
	if (m->objectives_text && !m->pareto)
		return cli_error(CLI_USAGE, "--objectives", "applies to --pareto only");
	if (!m->n_files)
		return cli_error(CLI_USAGE, "merge", "no files (qcar merge [--pareto] [-o FILE] "
		                 "FILE...)");
	/* Objectives that are no metrics of the quarter car may be columns of
	 * a model's sweep: the first file's header says. */
	if (m->objectives_bad && !model_header(m->files[0].path))
		return cli_error(CLI_USAGE, "--objectives", "%s in '%s'", m->objectives_bad,
		                 m->objectives_text);
	return CLI_OK;
}

/* The library's fault with the set of shards as the error line, naming
 * the files. */
static int set_refused(const cli_merge_file *files, const qcar_shard_fault *fault)
{
	const cli_merge_file *f = &files[fault->file], *o = &files[fault->other];
	const qcar_shard_trailer *t = &f->trailer, *t0 = &files[0].trailer;
	uint64_t i0, i1;
	char designs[64];
	switch (fault->kind) {
	case QCAR_SHARD_OTHER_SWEEP:
		return cli_error(CLI_USAGE, f->path, "a shard of another sweep (sweep %016llx, %llu "
		                 "designs in %llu shards; %s: sweep %016llx, %llu in %llu)",
		                 (unsigned long long)t->hash, (unsigned long long)t->total,
		                 (unsigned long long)t->n, o->path, (unsigned long long)t0->hash,
		                 (unsigned long long)t0->total, (unsigned long long)t0->n);
	case QCAR_SHARD_FRONT:
		return cli_error(CLI_USAGE, f->path, "holds a Pareto front (sweep --pareto): merge it "
		                 "with qcar merge --pareto");
	case QCAR_SHARD_TWICE:
		return cli_error(CLI_USAGE, f->path, "shard %llu/%llu given twice (also %s): its "
		                 "indices repeat", (unsigned long long)t->i, (unsigned long long)t->n,
		                 o->path);
	case QCAR_SHARD_MISSING:
	default:
		qcar_shard_bounds(t0->total, fault->shard, t0->n, &i0, &i1);
		return cli_error(CLI_USAGE, f->path, "shard %llu/%llu missing (%s)",
		                 (unsigned long long)fault->shard, (unsigned long long)t0->n,
		                 qcar_shard_designs_text(designs, sizeof designs, i0, i1));
	}
}

/* One sweep, each shard once, all of them (qcar_shard_set_check); sorts
 * m->files by shard. */
static int check_set(merge_args *m)
{
	const size_t n = (size_t)m->n_files;
	qcar_shard_trailer *t = malloc(n * sizeof *t);
	size_t *order = malloc(n * sizeof *order);
	cli_merge_file *sorted = malloc(n * sizeof *sorted);
	int rc = CLI_OK;
	qcar_shard_fault fault;
	for (size_t k = 0; t && k < n; k++)
		t[k] = m->files[k].trailer;
	qcar_status st = t && order && sorted
	                 ? qcar_shard_set_check(t, n, m->pareto, order, &fault) : QCAR_ENOMEM;
	if (st == QCAR_EPARSE) {
		rc = set_refused(m->files, &fault);
	} else if (st != QCAR_OK) {
		rc = cli_error(CLI_RUNTIME, "merge", "out of memory");
	} else {
		for (size_t k = 0; k < n; k++)
			sorted[k] = m->files[order[k]];
		memcpy(m->files, sorted, n * sizeof *sorted);
	}
	free(t);
	free(order);
	free(sorted);
	return rc;
}

static int copy_row(void *ctx, const cli_merge_file *f, uint64_t index, const char *line,
                    size_t len)
{
	(void)f, (void)index;
	const cli_out *out = ctx;
	return fwrite(line, 1, len, out->stream) == len
	       ? CLI_OK : cli_error(CLI_RUNTIME, out->where, "write failed");
}

int cmd_merge(int argc, char **argv)
{
	merge_args m;
	memset(&m, 0, sizeof m);
	m.files = calloc((size_t)argc, sizeof *m.files);
	if (!m.files)
		return cli_error(CLI_RUNTIME, "merge", "out of memory");
	int rc = parse(argc, argv, &m);
	/* Every file's header is the first file's. */
	for (int k = 0; rc == CLI_OK && k < m.n_files; k++) {
		m.files[k].expect_header = k ? m.files[0].header : NULL;
		rc = cli_merge_scan(&m.files[k], NULL, NULL);
	}
	if (rc == CLI_OK)
		rc = check_set(&m);
	qcar_sweep_value obj[QCAR_PARETO_MAX_OBJECTIVES];
	int field[QCAR_PARETO_MAX_OBJECTIVES];
	int n_obj = 0;
	const int ride = rc == CLI_OK && m.files[0].ride;
	if (rc == CLI_OK && m.pareto)
		rc = ride ? cli_merge_model_objectives(m.files, m.objectives_text, field, &n_obj)
		          : cli_merge_objectives(m.files, m.objectives_text, obj, &n_obj);
	cli_out out;
	if (rc == CLI_OK && (rc = cli_out_open(&out, m.output)) == CLI_OK) {
		fprintf(out.stream, "%s\n", m.files[0].header);
		if (m.pareto)
			rc = cli_merge_write_front(m.files, m.n_files, obj, ride ? field : NULL, n_obj,
			                           out.stream, out.where);
		for (int k = 0; !m.pareto && rc == CLI_OK && k < m.n_files; k++)
			rc = cli_merge_scan(&m.files[k], copy_row, &out);
		if (rc == CLI_OK)
			rc = cli_out_close(&out);
		else
			cli_out_abort(&out);
	}
	for (int k = 0; k < m.n_files; k++)
		cli_merge_file_free(&m.files[k]);
	free(m.files);
	return rc;
}
