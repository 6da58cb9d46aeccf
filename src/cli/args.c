/* args.c - option parsing, the error record, option values and output. */
#include "cli.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static struct {
	int set;
	char line[512];
} last_error;

int cli_error(int code, const char *where, const char *fmt, ...)
{
	if (last_error.set)
		return code;
	last_error.set = 1;
	int n = snprintf(last_error.line, sizeof last_error.line, "qcar: error: %s: ", where);
	if (n < 0 || (size_t)n >= sizeof last_error.line)
		n = 0;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(last_error.line + n, sizeof last_error.line - (size_t)n, fmt, ap);
	va_end(ap);
	/* One line, whatever the value contained. */
	for (char *p = last_error.line; *p; p++)
		if (*p == '\n' || *p == '\r')
			*p = ' ';
	return code;
}

int cli_status_error(qcar_status status, const char *where)
{
	int code;
	switch (status) {
	case QCAR_EINVAL: case QCAR_EWHEEL_MASS: case QCAR_EBODY_MASS: case QCAR_ESPRING:
	case QCAR_EDAMPING: case QCAR_ETIRE: case QCAR_ESYNTAX: case QCAR_ERANGE:
	case QCAR_EFILE: case QCAR_EPARSE:
		code = CLI_USAGE;
		break;
	default:
		code = CLI_RUNTIME;
	}
	return cli_error(code, where, "%s", qcar_strerror(status));
}

void cli_error_reset(void)
{
	last_error.set = 0;
	last_error.line[0] = '\0';
}

void cli_report(void)
{
	if (last_error.set)
		fprintf(stderr, "%s\n", last_error.line);
}

int cli_number(const char *opt, const char *value, double *out)
{
	qcar_status st = qcar_number_parse(value, out);
	if (st == QCAR_ESYNTAX)
		return cli_error(CLI_USAGE, opt, "expected a decimal number, got '%s'", value);
	if (st != QCAR_OK)
		return cli_error(CLI_USAGE, opt, "number out of range: '%s'", value);
	if (*out == 0.0)
		*out = 0.0;   /* "-0" means zero */
	return CLI_OK;
}

int cli_positive(const char *opt, const char *value, double *out)
{
	double x;
	int rc = cli_number(opt, value, &x);
	if (rc)
		return rc;
	if (!(x > 0.0))
		return cli_error(CLI_USAGE, opt, "must be > 0, got '%s'", value);
	*out = x;
	return CLI_OK;
}

int cli_nonnegative(const char *opt, const char *value, double *out)
{
	double x;
	int rc = cli_number(opt, value, &x);
	if (rc)
		return rc;
	if (!(x >= 0.0))
		return cli_error(CLI_USAGE, opt, "must be >= 0, got '%s'", value);
	*out = x;
	return CLI_OK;
}

int cli_count(const char *opt, const char *value, long min, long max, long *out)
{
	const char *p = value;
	if (*p == '+')
		p++;
	long n = 0;
	int digits = 0;
	for (; *p >= '0' && *p <= '9'; p++, digits++) {
		if (n > (max - (*p - '0')) / 10) {
			n = max + 1L;   /* saturate: reported as out of range below */
			while (p[1] >= '0' && p[1] <= '9')
				p++;
			p++;
			digits++;
			break;
		}
		n = n * 10 + (*p - '0');
	}
	if (!digits || *p)
		return cli_error(CLI_USAGE, opt, "expected a whole number, got '%s'", value);
	if (n < min || n > max)
		return cli_error(CLI_USAGE, opt, "must be between %ld and %ld, got '%s'", min, max,
		                 value);
	*out = n;
	return CLI_OK;
}

enum {
	OPT_VEHICLE = 1000, OPT_M1, OPT_M2, OPT_K, OPT_C, OPT_KT, OPT_FORMAT, OPT_OUTPUT,
	OPT_PLOT, OPT_HELP
};

static const cli_option common_options[] = {
	{ "vehicle", "FILE", "INI file with a [vehicle] section (keys m1 m2 k c kt)", OPT_VEHICLE },
	{ "m1", "KG", "wheel (unsprung) mass, default 45.4", OPT_M1 },
	{ "m2", "KG", "body (sprung) mass, default 317.5", OPT_M2 },
	{ "k", "N/M", "suspension spring stiffness, default 22000", OPT_K },
	{ "c", "NS/M", "shock absorber damping, default 1520", OPT_C },
	{ "kt", "N/M", "tire stiffness, default 192000", OPT_KT },
	{ "format", "table|csv", "output format, default table", OPT_FORMAT },
	{ "output", "FILE", "write the data to FILE instead of stdout (also -o)", OPT_OUTPUT },
	{ "plot", "FILE", "draw with gnuplot into FILE.png, .svg or .pdf", OPT_PLOT },
	{ "help", NULL, "show this help", OPT_HELP },
	{ NULL, NULL, NULL, 0 },
};

static void print_options(const cli_option *opts)
{
	for (const cli_option *o = opts; o->name; o++) {
		char left[64];
		snprintf(left, sizeof left, "--%s%s%s", o->name, o->arg ? " " : "",
		         o->arg ? o->arg : "");
		printf("  %-24s %s\n", left, o->help);
	}
}

static void print_help(const cli_command *cmd)
{
	printf("usage: qcar %s [OPTIONS]\n\n%s\n", cmd->name, cmd->description);
	if (cmd->options && cmd->options[0].name) {
		printf("\n%s options:\n", cmd->name);
		print_options(cmd->options);
	}
	printf("\nvehicle and output options:\n");
	print_options(common_options);
	printf("\nExit status: 0 success, 1 runtime failure, 2 usage or input error.\n");
}

static const cli_option *find(const cli_option *opts, const char *name, size_t len)
{
	for (const cli_option *o = opts; o && o->name; o++)
		if (strlen(o->name) == len && strncmp(o->name, name, len) == 0)
			return o;
	return NULL;
}

int cli_parse(int argc, char **argv, const cli_command *cmd, void *ctx, cli_common *common)
{
	memset(common, 0, sizeof *common);
	common->vehicle = qcar_vehicle_table1();
	common->format = CLI_TABLE;
	const char *vehicle_file = NULL;
	/* Parameters given on the command line override the file's, wherever
	 * they appear, so they are applied after it is read. */
	double param[5];
	int param_set[5] = { 0 };

	for (int i = 1; i < argc; i++) {
		const char *arg = argv[i];
		const char *name, *value = NULL;
		size_t len;
		char shown[80];
		if (strcmp(arg, "-o") == 0) {
			name = "output";
			len = 6;
		} else if (strncmp(arg, "--", 2) == 0 && arg[2]) {
			name = arg + 2;
			const char *eq = strchr(name, '=');
			len = eq ? (size_t)(eq - name) : strlen(name);
			if (eq)
				value = eq + 1;
		} else {
			return cli_error(CLI_USAGE, arg[0] == '-' ? arg : cmd->name,
			                 arg[0] == '-' ? "unknown option (see qcar %s --help)"
			                               : "unexpected argument '%s'",
			                 arg[0] == '-' ? cmd->name : arg);
		}
		const cli_option *opt = find(cmd->options, name, len);
		if (!opt)
			opt = find(common_options, name, len);
		snprintf(shown, sizeof shown, "%s%.*s", strcmp(arg, "-o") == 0 ? "-" : "--",
		         (int)len, name);
		if (strcmp(arg, "-o") == 0)
			snprintf(shown, sizeof shown, "-o");
		if (!opt)
			return cli_error(CLI_USAGE, shown, "unknown option (see qcar %s --help)",
			                 cmd->name);
		if (opt->arg && !value) {
			if (i + 1 >= argc)
				return cli_error(CLI_USAGE, shown, "missing value (%s)", opt->arg);
			value = argv[++i];
		} else if (!opt->arg && value) {
			return cli_error(CLI_USAGE, shown, "takes no value, got '%s'", value);
		}

		int rc = CLI_OK;
		switch (opt->id) {
		case OPT_HELP:
			print_help(cmd);
			return CLI_HELP;
		case OPT_VEHICLE:
			if (!*value)
				rc = cli_error(CLI_USAGE, shown, "empty file name");
			vehicle_file = value;
			break;
		case OPT_M1: case OPT_M2: case OPT_K: case OPT_KT:
			rc = cli_positive(shown, value, &param[opt->id - OPT_M1]);
			param_set[opt->id - OPT_M1] = 1;
			break;
		case OPT_C:
			rc = cli_nonnegative(shown, value, &param[opt->id - OPT_M1]);
			param_set[opt->id - OPT_M1] = 1;
			break;
		case OPT_FORMAT:
			if (strcmp(value, "table") == 0)
				common->format = CLI_TABLE;
			else if (strcmp(value, "csv") == 0)
				common->format = CLI_CSV;
			else
				rc = cli_error(CLI_USAGE, shown, "expected 'table' or 'csv', got '%s'",
				               value);
			break;
		case OPT_OUTPUT:
			if (!*value)
				rc = cli_error(CLI_USAGE, shown, "empty file name");
			common->output = value;
			break;
		case OPT_PLOT:
			rc = cli_plot_check_path(value);
			common->plot = value;
			break;
		default:
			rc = cmd->on_option(ctx, opt, value);
		}
		if (rc)
			return rc;
	}

	if (vehicle_file) {
		qcar_error err;
		qcar_status st = qcar_vehicle_load(vehicle_file, &common->vehicle, &err);
		if (st != QCAR_OK) {
			char where[320];
			if (err.line > 0)
				snprintf(where, sizeof where, "%s:%d", vehicle_file, err.line);
			else
				snprintf(where, sizeof where, "%s", vehicle_file);
			return cli_error(st == QCAR_ENOMEM ? CLI_RUNTIME : CLI_USAGE, where, "%s",
			                 err.message[0] ? err.message : qcar_strerror(st));
		}
	}
	double *fields[5] = {
		&common->vehicle.wheel_mass_kg, &common->vehicle.body_mass_kg,
		&common->vehicle.spring_n_m, &common->vehicle.damping_ns_m,
		&common->vehicle.tire_n_m,
	};
	for (int k = 0; k < 5; k++)
		if (param_set[k])
			*fields[k] = param[k];
	return CLI_OK;
}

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
