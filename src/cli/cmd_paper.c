/* cmd_paper.c - `qcar paper`: the paper's study (qcar_paper_study) on one
 * vehicle, its table or claims (fmt_paper.c), and --outdir, where every
 * study's CSV and plot is written by the formatters of its command. */
#include "cli.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>

enum { OPT_OUTDIR = 1 };

static const cli_option paper_options[] = {
	{ "outdir", "DIR", "also write every CSV, every plot and report.md into DIR", OPT_OUTDIR },
	{ NULL, NULL, NULL, 0 },
};

typedef struct paper_opts {
	const char *outdir;
} paper_opts;

static int on_option(void *ctx, const cli_option *opt, const char *value)
{
	paper_opts *o = ctx;
	if (opt->id == OPT_OUTDIR) {
		if (!*value)
			return cli_error(CLI_USAGE, "--outdir", "empty directory name");
		o->outdir = value;
	}
	return CLI_OK;
}

static const cli_command paper_command = {
	"paper", "the paper's study on one vehicle, with its claims checked",
	"Re-does the study of the paper on the vehicle (Table 1 by default): the\n"
	"parameters, the modes, the transmissibility peaks, the response to the paper's\n"
	"road pulse (0.8 m from 1 s to 2 s, 5 s), the FFT of that response against the\n"
	"analytic spectrum, the sensitivity of each mode to each parameter, every\n"
	"cross-check, and a verdict on each claim of the paper with the measured figure\n"
	"beside the paper's.  --format csv prints the claims only, as\n"
	"id,claim,paper_value,measured,verdict,criterion.",
	paper_options, on_option,
};

/* mkdir -p: every missing component of dir. */
static int make_dirs(const char *dir)
{
	char path[4096];
	size_t len = strlen(dir);
	if (len >= sizeof path)
		return cli_error(CLI_USAGE, "--outdir", "path too long");
	memcpy(path, dir, len + 1);
	for (char *p = path + 1; ; p++) {
		if (*p == '/' || *p == '\0') {
			char saved = *p;
			*p = '\0';
			if (mkdir(path, 0777) != 0 && errno != EEXIST)
				return cli_error(CLI_RUNTIME, dir, "cannot create directory: %s",
				                 strerror(errno));
			*p = saved;
			if (!saved)
				break;
		}
	}
	struct stat sb;
	if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
		return cli_error(CLI_RUNTIME, dir, "not a directory");
	return CLI_OK;
}

typedef struct vehicle_args {
	char value[5][32];
	const char *argv[10];
} vehicle_args;

static void vehicle_argv(const qcar_vehicle *v, vehicle_args *a)
{
	static const char *const names[5] = { "--m1", "--m2", "--k", "--c", "--kt" };
	const double x[5] = { v->wheel_mass_kg, v->body_mass_kg, v->spring_n_m, v->damping_ns_m,
	                      v->tire_n_m };
	for (int i = 0; i < 5; i++) {
		snprintf(a->value[i], sizeof a->value[i], "%.17g", x[i]);
		a->argv[2 * i] = names[i];
		a->argv[2 * i + 1] = a->value[i];
	}
}

/* Runs one command with argv = base..., vehicle options, NULL. */
static int run_command(int (*cmd)(int, char **), const char *const *base, int n_base,
                       const vehicle_args *va)
{
	const char *argv[32];
	int argc = 0;
	for (int i = 0; i < n_base; i++)
		argv[argc++] = base[i];
	for (int i = 0; i < 10; i++)
		argv[argc++] = va->argv[i];
	argv[argc] = NULL;
	return cmd(argc, (char **)argv);
}

typedef void (*paper_writer)(FILE *f, const qcar_paper_result *r);

static int write_file(const char *path, paper_writer writer, const qcar_paper_result *r)
{
	cli_out out;
	int rc = cli_out_open(&out, path);
	if (rc)
		return rc;
	writer(out.stream, r);
	return cli_out_close(&out);
}

static int write_outdir(const char *dir, const qcar_paper_result *r)
{
	int rc = make_dirs(dir);
	if (rc)
		return rc;
	static const char *const names[] = { "modes.csv", "poles.png", "bode.csv", "bode.png",
	                                     "pulse.csv", "pulse.png", "fft.csv", "fft.png",
	                                     "claims.csv", "paper.txt", "report.md" };
	enum { N_FILES = sizeof names / sizeof names[0] };
	char path[N_FILES][4200];
	for (int i = 0; i < N_FILES; i++)
		snprintf(path[i], sizeof path[i], "%s/%s", dir, names[i]);
	/* As `qcar modes --format csv -o modes.csv --plot poles.png` and
	 * `qcar bode --outputs body,wheel,body_acc,travel,tire` alike. */
	cli_out out;
	if ((rc = cli_out_open(&out, path[0])))
		return rc;
	cli_modes_write_csv(out.stream, &r->modes);
	if ((rc = cli_out_close(&out)) || (rc = cli_modes_plot(path[1], &r->modes)) ||
	    (rc = cli_bode_write(&r->bode, CLI_CSV, path[2], path[3], 0)))
		return rc;
	vehicle_args va;
	vehicle_argv(&r->vehicle, &va);
	const char *pulse[] = { "pulse", "--format", "csv", "-o", path[4], "--plot", path[5] };
	const char *fft[] = { "fft", "--format", "csv", "-o", path[6], "--plot", path[7] };
	if ((rc = run_command(cmd_pulse, pulse, 7, &va)) ||
	    (rc = run_command(cmd_fft, fft, 7, &va)))
		return rc;
	if ((rc = write_file(path[8], cli_paper_write_claims_csv, r)) ||
	    (rc = write_file(path[9], cli_paper_write_table, r)) ||
	    (rc = write_file(path[10], cli_paper_write_report, r)))
		return rc;
	return CLI_OK;
}

/* The study's error in its own words, with the exit code cli_status_error
 * gives its status. */
static int study_error(qcar_status st, const qcar_error *err)
{
	const char *where = err->field ? err->field : "paper";
	int code = cli_status_error(st, where);
	if (!err->message[0])
		return code;
	cli_error_reset();
	return cli_error(code, where, "%s", err->message);
}

int cmd_paper(int argc, char **argv)
{
	paper_opts o = { NULL };
	cli_common common;
	int rc = cli_parse(argc, argv, &paper_command, &o, &common);
	if (rc)
		return rc;
	if (common.plot)
		return cli_error(CLI_USAGE, "--plot", "qcar paper draws its plots into --outdir DIR");

	qcar_paper_result r;
	qcar_error err;
	qcar_status st = qcar_paper_study(&common.vehicle, &r, &err);
	if (st != QCAR_OK)
		return study_error(st, &err);
	cli_fft_figures fig;
	rc = cli_fft_study(&r.vehicle, &fig);
	if (!rc) {
		r.spectrum.band_hz = fig.band_hz;
		for (int i = 0; i < 3; i++) {
			r.spectrum.max_rel[i] = fig.max_rel[i];
			r.spectrum.f_at_max_hz[i] = fig.f_at_max_hz[i];
			r.spectrum.limit[i] = fig.limit[i];
		}
		r.spectrum.truncated = fig.truncated;
		r.spectrum.n_found = fig.n_found;
		memcpy(r.spectrum.found, fig.found, sizeof r.spectrum.found);
		if ((st = qcar_paper_judge(&r)) != QCAR_OK)
			rc = cli_status_error(st, "paper");
	}
	/* The directory first: a failure there must leave stdout empty. */
	if (!rc && o.outdir)
		rc = write_outdir(o.outdir, &r);
	if (!rc)
		rc = write_file(common.output, common.format == CLI_CSV ? cli_paper_write_claims_csv
		                                                      : cli_paper_write_table, &r);
	qcar_paper_result_free(&r);
	return rc;
}
