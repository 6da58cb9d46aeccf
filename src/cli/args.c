/* args.c - the command line: vehicle, output and command options, --help. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

/* Ids of the options every command takes; a vehicle parameter p has the id
 * OPT_PARAM + p. */
enum { OPT_VEHICLE = 1000, OPT_MODEL, OPT_SET, OPT_FORMAT, OPT_OUTPUT, OPT_PLOT, OPT_HELP,
       OPT_PARAM = 2000 };



static const cli_option model_options[] = {
	{ "model", "NAME|FILE", "quarter (default), quarter-seat, half, full, or a model file",
	  OPT_MODEL },
	{ "set", "NAME=VALUE", "a parameter of the model (repeatable; qcar model lists them)",
	  OPT_SET },
};
enum { N_MODEL = sizeof model_options / sizeof model_options[0] };

static const cli_option output_options[] = {
	{ "format", "table|csv", "output format, default table", OPT_FORMAT },
	{ "output", "FILE", "write the data to FILE instead of stdout (also -o)", OPT_OUTPUT },
	{ "plot", "FILE", "draw with gnuplot into FILE.png, .svg or .pdf", OPT_PLOT },
	{ "help", NULL, "show this help", OPT_HELP },
};
enum { N_OUTPUT = sizeof output_options / sizeof output_options[0] };

/* The options of every command, in the order of --help: --vehicle, one per
 * row of the parameter table, the output options; terminated by a NULL
 * name.  help holds the texts made from the table. */
typedef struct common_options {
	cli_option opt[1 + QCAR_PARAM_COUNT + N_MODEL + N_OUTPUT + 1];
	char help[1 + QCAR_PARAM_COUNT][128];
} common_options;

static void common_options_init(common_options *t)
{
	memset(t, 0, sizeof *t);
	char *keys = t->help[0];
	size_t cap = sizeof t->help[0];
	snprintf(keys, cap, "INI file with a [vehicle] section (keys");
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		size_t n = strlen(keys);
		snprintf(keys + n, cap - n, " %s", qcar_param_describe((qcar_param)p)->ini_key);
	}
	size_t n = strlen(keys);
	snprintf(keys + n, cap - n, ")");

	int k = 0;
	t->opt[k++] = (cli_option){ "vehicle", "FILE", keys, OPT_VEHICLE };
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		const qcar_param_info *info = qcar_param_describe((qcar_param)p);
		snprintf(t->help[1 + p], sizeof t->help[0], "%s, default %g", info->meaning,
		         info->table1);
		t->opt[k++] = (cli_option){ info->option, info->metavar, t->help[1 + p], OPT_PARAM + p };
	}
	for (int i = 0; i < N_MODEL; i++)
		t->opt[k++] = model_options[i];
	for (int i = 0; i < N_OUTPUT; i++)
		t->opt[k++] = output_options[i];
}

static const cli_option *find(const cli_option *opts, const char *name, size_t len)
{
	for (const cli_option *o = opts; o && o->name; o++)
		if (strlen(o->name) == len && strncmp(o->name, name, len) == 0)
			return o;
	return NULL;
}

/* The options of opts that shadow does not take over. */
static void print_options(const cli_option *opts, const cli_option *shadow)
{
	for (const cli_option *o = opts; o->name; o++) {
		if (find(shadow, o->name, strlen(o->name)))
			continue;
		char left[64];
		snprintf(left, sizeof left, "--%s%s%s", o->name, o->arg ? " " : "",
		         o->arg ? o->arg : "");
		printf("  %-24s %s\n", left, o->help);
	}
}

static void print_help(const cli_command *cmd, const common_options *common)
{
	printf("usage: qcar %s [OPTIONS]\n\n%s\n", cmd->name, cmd->description);
	if (cmd->options && cmd->options[0].name) {
		printf("\n%s options:\n", cmd->name);
		print_options(cmd->options, NULL);
	}
	printf("\nvehicle and output options:\n");
	print_options(common->opt, cmd->options);
	printf("\nExit status: 0 success, 1 runtime failure, 2 usage or input error.\n");
}

int cli_unexpected_option(const cli_option *opt)
{
	char where[80];
	snprintf(where, sizeof where, "--%s", opt->name);
	return cli_error(CLI_USAGE, where, "unexpected option");
}

/* What the command line asked for, before the vehicle file is read:
 * parameters given as options override the file's wherever they stand. */
#define MAX_SETS QCAR_RIDE_MAX_PARAM

typedef struct request {
	const char *vehicle_file;
	double param[QCAR_PARAM_COUNT];
	int param_set[QCAR_PARAM_COUNT];
	/* --set NAME=VALUE and, on a model other than the quarter car, --m1
	 * ...: in the order given. */
	int n_sets;
	struct {
		char name[QCAR_RIDE_NAME_MAX];
		double value;
		char shown[128];  /* the option as an error names it */
	} set[MAX_SETS];
} request;

/* The model of the command line (cli_model), owned here. */
static qcar_ride *current_model;
static int model_freed_at_exit;

static void free_model(void)
{
	qcar_ride_free(current_model);
	current_model = NULL;
}

const qcar_ride *cli_model(void)
{
	return current_model;
}

static int add_set(request *req, const char *shown, const char *name, size_t len, double value)
{
	if (req->n_sets >= MAX_SETS)
		return cli_error(CLI_USAGE, shown, "more than %d parameters set", MAX_SETS);
	if (len == 0 || len >= QCAR_RIDE_NAME_MAX)
		return cli_error(CLI_USAGE, shown, "expected NAME=VALUE with a parameter's name");
	memcpy(req->set[req->n_sets].name, name, len);
	req->set[req->n_sets].name[len] = '\0';
	req->set[req->n_sets].value = value;
	snprintf(req->set[req->n_sets].shown, sizeof req->set[0].shown, "%s", shown);
	req->n_sets++;
	return CLI_OK;
}

/* --set NAME=VALUE.  On the quarter car NAME is one of the parameter
 * table's, checked as --NAME would be; on another model any parameter of
 * the model, judged when the model is assembled. */
static int on_set(const char *shown, const char *value, request *req)
{
	const char *eq = strchr(value, '=');
	if (!eq || eq == value)
		return cli_error(CLI_USAGE, shown, "expected NAME=VALUE, got '%s'", value);
	size_t len = (size_t)(eq - value);
	char where[128];
	snprintf(where, sizeof where, "%s %.*s", shown, (int)(len < 40 ? len : 40), value);
	if (!current_model) {
		for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
			const char *name = qcar_param_describe((qcar_param)p)->name;
			if (strlen(name) == len && strncmp(name, value, len) == 0) {
				req->param_set[p] = 1;
				return cli_param_value(where, (qcar_param)p, eq + 1, &req->param[p]);
			}
		}
		return cli_error(CLI_USAGE, shown, "the model 'quarter' has no parameter '%.*s' "
		                 "(m1, m2, k, c, kt)", (int)(len < 40 ? len : 40), value);
	}
	char name[QCAR_RIDE_NAME_MAX];
	if (len >= sizeof name || (memcpy(name, value, len), name[len] = '\0',
	                           qcar_ride_param_index(current_model, name) < 0))
		return cli_error(CLI_USAGE, shown, "the model '%s' has no parameter '%.*s' "
		                 "(qcar model --model ... lists them)", current_model->name,
		                 (int)(len < 40 ? len : 40), value);
	double x;
	int rc = cli_number(where, eq + 1, &x);
	return rc ? rc : add_set(req, where, value, len, x);
}

/* One of the options every command takes; shown is the option as typed. */
static int on_common(const cli_option *opt, const char *shown, const char *value,
                     request *req, cli_common *common)
{
	if (opt->id >= OPT_PARAM) {
		qcar_param p = (qcar_param)(opt->id - OPT_PARAM);
		if (current_model) {
			const char *name = qcar_param_describe(p)->name;
			if (qcar_ride_param_index(current_model, name) < 0)
				return cli_error(CLI_USAGE, shown, "the model '%s' has no parameter '%s'",
				                 current_model->name, name);
			double x;
			int rc = cli_number(shown, value, &x);
			return rc ? rc : add_set(req, shown, name, strlen(name), x);
		}
		req->param_set[p] = 1;
		return cli_param_value(shown, p, value, &req->param[p]);
	}
	switch (opt->id) {
	case OPT_VEHICLE:
		if (current_model)
			return cli_error(CLI_USAGE, shown, "a vehicle file sets the quarter car; with "
			                 "--model %s use --set", current_model->name);
		req->vehicle_file = value;
		return *value ? CLI_OK : cli_error(CLI_USAGE, shown, "empty file name");
	case OPT_MODEL:
		return CLI_OK;   /* read before the other options (find_model) */
	case OPT_SET:
		return on_set(shown, value, req);
	case OPT_FORMAT:
		if (strcmp(value, "table") == 0)
			common->format = CLI_TABLE;
		else if (strcmp(value, "csv") == 0)
			common->format = CLI_CSV;
		else
			return cli_error(CLI_USAGE, shown, "expected 'table' or 'csv', got '%s'", value);
		return CLI_OK;
	case OPT_OUTPUT:
		common->output = value;
		return *value ? CLI_OK : cli_error(CLI_USAGE, shown, "empty file name");
	case OPT_PLOT:
		common->plot = value;
		return cli_plot_check_path(value);
	}
	return cli_unexpected_option(opt);
}

/* The vehicle: *vehicle (Table 1), then the file, then the parameter
 * options. */
static int make_vehicle(const request *req, cli_common *common)
{
	qcar_vehicle *vehicle = &common->vehicle;
	if (req->vehicle_file) {
		qcar_error err;
		common->vehicle_file = req->vehicle_file;
		qcar_status st = qcar_vehicle_load_lines(req->vehicle_file, vehicle,
		                                         common->param_line, &err);
		if (st != QCAR_OK) {
			char where[320];
			if (err.line > 0)
				snprintf(where, sizeof where, "%s:%d", req->vehicle_file, err.line);
			else
				snprintf(where, sizeof where, "%s", req->vehicle_file);
			return cli_error(st == QCAR_ENOMEM ? CLI_RUNTIME : CLI_USAGE, where, "%s",
			                 err.message[0] ? err.message : qcar_strerror(st));
		}
	}
	for (int p = 0; p < QCAR_PARAM_COUNT; p++)
		if (req->param_set[p]) {
			qcar_vehicle_set(vehicle, (qcar_param)p, req->param[p]);
			common->param_line[p] = 0;
		}
	return CLI_OK;
}

/* The error of a model that does not assemble: at the file's line, or at
 * the --set whose value made it fail. */
static int model_error(qcar_status st, const qcar_error *err, const char *source,
                       const char *shown)
{
	char where[320];
	if (shown)
		snprintf(where, sizeof where, "%s", shown);
	else if (err->line > 0)
		snprintf(where, sizeof where, "%s:%d", source, err->line);
	else
		snprintf(where, sizeof where, "%s", source);
	return cli_error(st == QCAR_ENOMEM ? CLI_RUNTIME : CLI_USAGE, where, "%s",
	                 err->message[0] ? err->message : qcar_strerror(st));
}

/* The --set values on the model, each assembled on its own first so that
 * a value that makes the model invalid is the one named. */
static int apply_sets(const request *req, const char *source)
{
	qcar_error err;
	for (int i = 0; i < req->n_sets; i++) {
		qcar_status st = qcar_ride_set(current_model, req->set[i].name, req->set[i].value, &err);
		if (st == QCAR_OK)
			st = qcar_ride_assemble(current_model, &err);
		if (st != QCAR_OK)
			return model_error(st, &err, source, req->set[i].shown);
	}
	return CLI_OK;
}

/* Whether the file at path holds exactly the text of the built-in quarter
 * car: then it is the quarter car, with its own commands' bytes. */
static int is_quarter_file(const char *path)
{
	const char *text = qcar_ride_builtin_text("quarter");
	FILE *f = fopen(path, "rb");
	if (!f || !text)
		return f ? fclose(f), 0 : 0;
	size_t n = strlen(text), i = 0;
	int c, same = 1;
	while (same && (c = getc(f)) != EOF)
		same = i < n && (unsigned char)text[i++] == c;
	fclose(f);
	return same && i == n;
}

/* --model, read before the other options so that their handlers know the
 * model (cli_model).  *source receives what its errors are named by. */
static int find_model(int argc, char **argv, const cli_command *cmd, const char **source)
{
	const char *value = NULL;
	*source = NULL;
	for (int i = 1; i < argc; i++) {
		const char *v = NULL;
		if (strcmp(argv[i], "--model") == 0 && i + 1 < argc)
			v = argv[++i];
		else if (strncmp(argv[i], "--model=", 8) == 0)
			v = argv[i] + 8;
		if (v && value)
			return cli_error(CLI_USAGE, "--model", "given twice ('%s', '%s')", value, v);
		if (v)
			value = v;
	}
	if (!value)
		return CLI_OK;
	if (cmd->models == CLI_MODELS_NONE)
		return cli_error(CLI_USAGE, "--model", "qcar %s is the study of the paper's quarter "
		                 "car; got '%s'", cmd->name, value);
	if (!*value)
		return cli_error(CLI_USAGE, "--model", "empty model name");
	/* A built-in name, the library's list; the quarter car is the first. */
	int builtin = qcar_ride_builtin_text(value) != NULL;
	if (strcmp(value, "quarter") == 0 || (!builtin && is_quarter_file(value)))
		return CLI_OK;
	if (cmd->models != CLI_MODELS_ANY)
		return cli_error(CLI_USAGE, "--model", "qcar %s analyses the quarter car only; got "
		                 "'%s' (models go to modes, bode, pulse, fft, road, sweep and model)", cmd->name,
		                 value);
	if (!builtin && !strchr(value, '/') && !strchr(value, '.')) {
		FILE *f = fopen(value, "r");
		if (!f)
			return cli_error(CLI_USAGE, "--model", "no built-in model or file '%s' (models: "
			                 "quarter, quarter-seat, half, full)", value);
		fclose(f);
	}
	current_model = qcar_ride_alloc();
	if (!current_model)
		return cli_error(CLI_RUNTIME, "--model", "out of memory");
	if (!model_freed_at_exit)
		model_freed_at_exit = atexit(free_model) == 0;
	qcar_error err;
	qcar_status st = builtin ? qcar_ride_builtin(value, current_model, &err)
	                             : qcar_ride_load(value, current_model, &err);
	*source = value;
	if (st != QCAR_OK)
		return model_error(st, &err, value, NULL);
	return CLI_OK;
}

int cli_parse(int argc, char **argv, const cli_command *cmd, void *ctx, cli_common *common)
{
	free_model();
	memset(common, 0, sizeof *common);
	common->vehicle = qcar_vehicle_table1();
	common->format = CLI_TABLE;
	common_options options;
	common_options_init(&options);
	request req;
	memset(&req, 0, sizeof req);
	const char *source;
	int rc0 = find_model(argc, argv, cmd, &source);
	if (rc0)
		return rc0;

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
		int is_common = !opt;
		if (is_common)
			opt = find(options.opt, name, len);
		if (strcmp(arg, "-o") == 0)
			snprintf(shown, sizeof shown, "-o");
		else
			snprintf(shown, sizeof shown, "--%.*s", (int)len, name);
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

		int rc;
		if (is_common && opt->id == OPT_HELP) {
			print_help(cmd, &options);
			return CLI_HELP;
		} else if (is_common) {
			rc = on_common(opt, shown, value, &req, common);
		} else {
			rc = cmd->on_option ? cmd->on_option(ctx, opt, value) : cli_unexpected_option(opt);
		}
		if (rc)
			return rc;
	}
	if (current_model) {
		common->ride = current_model;
		return apply_sets(&req, source);
	}
	return make_vehicle(&req, common);
}
