/* out.c - where the data go: -o FILE, written whole or not at all, or
 * stdout; and how a number is written in CSV. */
#include "cli.h"

#include <string.h>

int cli_out_open(cli_out *out, const char *path)
{
	memset(out, 0, sizeof *out);
	if (!path) {
		out->stream = stdout;
		out->where = "stdout";
		return CLI_OK;
	}
	out->where = path;
	qcar_status st = qcar_outfile_open(path, &out->file);
	if (st == QCAR_ENOMEM)
		return cli_error(CLI_RUNTIME, path, "cannot create output file: out of memory");
	if (st != QCAR_OK)
		return cli_error(CLI_RUNTIME, path, "cannot create output file");
	out->stream = qcar_outfile_stream(out->file);
	return CLI_OK;
}

int cli_out_close(cli_out *out)
{
	if (!out->file) {
		if (!out->stream)
			return CLI_OK;
		int bad = ferror(out->stream) | (fflush(out->stream) != 0);
		out->stream = NULL;
		return bad ? cli_error(CLI_RUNTIME, "stdout", "write failed") : CLI_OK;
	}
	qcar_status st = qcar_outfile_commit(out->file);
	out->file = NULL;
	out->stream = NULL;
	return st == QCAR_OK ? CLI_OK : cli_error(CLI_RUNTIME, out->where, "write failed");
}

void cli_out_abort(cli_out *out)
{
	if (out->file)
		qcar_outfile_abort(out->file);
	out->file = NULL;
	out->stream = NULL;
}

void cli_csv_number(FILE *f, double x)
{
	if (x == 0.0)
		x = 0.0;   /* no "-0": the sign of a zero is rounding history */
	fprintf(f, "%.17g", x);
}

