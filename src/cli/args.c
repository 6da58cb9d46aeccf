/* args.c - the command line: vehicle, output and command options, --help. */
#include "cli.h"

#include <string.h>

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

int cli_unexpected_option(const cli_option *opt)
{
	char where[80];
	snprintf(where, sizeof where, "--%s", opt->name);
	return cli_error(CLI_USAGE, where, "unexpected option");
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
			rc = cmd->on_option ? cmd->on_option(ctx, opt, value) : cli_unexpected_option(opt);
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
