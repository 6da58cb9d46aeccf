/* merge_scan.c - one shard CSV of `qcar merge`, read line by line and
 * judged by the library's scan (qcar/batch.h); the errors named at the
 * file or at its line. */
#include "cli.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

/* The scan's refusal as the error line: FILE:LINE, or FILE. */
static int refused(const cli_merge_file *f, uint64_t line, const qcar_error *err)
{
	char where[PATH_MAX + 32];
	if (line)
		snprintf(where, sizeof where, "%.*s:%llu", PATH_MAX, f->path, (unsigned long long)line);
	else
		snprintf(where, sizeof where, "%.*s", PATH_MAX, f->path);
	return cli_error(CLI_USAGE, where, "%s", err->message);
}

/* After the last line: the first reading learns f, a later one must see
 * the rows it saw. */
static int judge(cli_merge_file *f, qcar_shard_scan *s, int learning)
{
	if (!learning)
		return s->rows == f->rows && s->checksum == f->checksum
		       ? CLI_OK : cli_error(CLI_RUNTIME, f->path, "changed while merging");
	qcar_error err;
	if (qcar_shard_scan_end(s, &err) != QCAR_OK)
		return refused(f, err.line ? s->gap_line : 0, &err);
	f->checksum = s->checksum;
	f->trailer = s->trailer;
	f->rows = s->rows;
	f->first = s->first;
	f->last = s->last;
	f->lines = s->lines;
	f->i0 = s->i0;
	f->i1 = s->i1;
	return CLI_OK;
}

/* The header as the scan left it (its newline cut, a byte-order mark
 * before it). */
static int learn_header(cli_merge_file *f, const char *line, int ride, int fields)
{
	f->fields = fields;
	if (strncmp(line, "\xEF\xBB\xBF", 3) == 0)
		line += 3;
	free(f->header);
	if (!(f->header = strdup(line)))
		return cli_error(CLI_RUNTIME, f->path, "out of memory");
	f->ride = ride;
	return CLI_OK;
}

void cli_merge_file_free(cli_merge_file *f)
{
	free(f->header);
	f->header = NULL;
}

int cli_merge_scan(cli_merge_file *f, cli_merge_row row, void *ctx)
{
	FILE *in = fopen(f->path, "rb");
	if (!in)
		return cli_error(CLI_USAGE, f->path, "cannot open: %s", strerror(errno));
	const int learning = f->lines == 0;
	qcar_shard_scan s;
	qcar_shard_scan_init(&s, learning);
	s.header = f->expect_header;
	char *line = NULL;
	size_t cap = 0;
	ssize_t n;
	int rc = CLI_OK;
	while (rc == CLI_OK && (n = getline(&line, &cap, in)) >= 0) {
		const char *text;
		size_t len;
		uint64_t index;
		qcar_error err;
		if (qcar_shard_scan_line(&s, line, (size_t)n, &text, &len, &index, &err) != QCAR_OK)
			rc = refused(f, s.lines, &err);
		else if (s.lines == 1 && learning)
			rc = learn_header(f, line, s.ride, s.columns);
		else if (text && row)
			rc = row(ctx, f, index, text, len);
	}
	/* getline stops on a read error or for want of memory, as at the end. */
	if (rc == CLI_OK && ferror(in))
		rc = cli_error(CLI_USAGE, f->path, "cannot read: %s", strerror(errno));
	else if (rc == CLI_OK && !feof(in))
		rc = cli_error(CLI_RUNTIME, f->path, "out of memory");
	free(line);
	fclose(in);
	return rc == CLI_OK ? judge(f, &s, learning) : rc;
}
