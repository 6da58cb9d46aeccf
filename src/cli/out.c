/* out.c - where the data go: -o FILE, written whole or not at all, or
 * stdout; and how numbers and the vehicle are written. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int cli_out_open(cli_out *out, const char *path)
{
	memset(out, 0, sizeof *out);
	if (!path || strcmp(path, "-") == 0) {
		out->stream = stdout;
		out->where = "stdout";
		return CLI_OK;
	}
	out->where = path;
	qcar_status st = qcar_outfile_open(path, &out->file);
	if (st == QCAR_ENOMEM)
		return cli_error(CLI_RUNTIME, path, "cannot create output file: out of memory");
	if (st != QCAR_OK)
		return cli_error(CLI_RUNTIME, path, "cannot create output file: %s", strerror(errno));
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
	char buf[CLI_CSV_NUMBER_MAX];
	cli_csv_format(buf, x);   /* the bytes of %.17g, "0" for -0 */
	fputs(buf, f);
}

void cli_csv_finite(FILE *f, double x)
{
	if (isfinite(x))
		cli_csv_number(f, x);
}

void cli_plot_cell(FILE *f, double x)
{
	fputc(',', f);
	if (isfinite(x) && x > 0.0)
		cli_csv_number(f, x);
}

const char *cli_fit_number(char *buf, size_t cap, double x, int digits, int width)
{
	if (x == 0.0)
		x = 0.0;
	for (; digits >= 1; digits--) {
		int w = snprintf(buf, cap, "%.*g", digits, x);
		if (w >= 0 && w <= width)
			break;
	}
	if (digits < 1)
		snprintf(buf, cap, "%.1g", x);
	return buf;
}

const char *cli_echo_number(char buf[QCAR_NUMBER_FORMAT_MAX], double x)
{
	if (x == 0.0)
		x = 0.0;   /* "c = -0" in a file means zero */
	const int n = qcar_number_format(x, buf);
	if (!isfinite(x) || strchr(buf, 'e'))
		return buf;
	/* Plain layout: its significant digits, the zeros that pad an integer
	 * aside; the same digits in exponent form where that is shorter by four
	 * characters or more ("1e+09", not "1000000000"; but "200000", as
	 * typed more often than 2e5), if it reads back the same. */
	int first = -1, last = -1;
	for (int i = 0; i < n; i++)
		if (buf[i] >= '1' && buf[i] <= '9') {
			if (first < 0)
				first = i;
			last = i;
		}
	if (first < 0)
		return buf;
	int digits = 0;
	for (int i = first; i <= last; i++)
		digits += buf[i] != '.';
	char sci[QCAR_NUMBER_FORMAT_MAX];
	const int m = snprintf(sci, sizeof sci, "%.*e", digits - 1, x);
	if (m > 0 && m + 4 <= n && strtod(sci, NULL) == x)
		memcpy(buf, sci, (size_t)m + 1);
	return buf;
}

void cli_vehicle_text(const qcar_vehicle *vehicle, char *buf, size_t cap)
{
	size_t n = 0;
	if (cap)
		buf[0] = '\0';
	for (int p = 0; p < QCAR_PARAM_COUNT && n < cap; p++) {
		const qcar_param_info *info = qcar_param_describe((qcar_param)p);
		char num[QCAR_NUMBER_FORMAT_MAX];
		int w = snprintf(buf + n, cap - n, "%s%s %s %s", p ? ", " : "", info->symbol,
		                 cli_echo_number(num, qcar_vehicle_get(vehicle, (qcar_param)p)),
		                 info->unit);
		if (w < 0)
			break;
		n += (size_t)w;
	}
}

const char *cli_param_where(const cli_common *common, qcar_param p, char *buf, size_t cap)
{
	if (common->vehicle_file && common->param_line[p] > 0)
		snprintf(buf, cap, "%s:%d", common->vehicle_file, common->param_line[p]);
	else
		snprintf(buf, cap, "--%s", qcar_param_describe(p)->option);
	return buf;
}
