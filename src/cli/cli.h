/* cli.h - shared parts of the qcar program: options, errors, output, plots.
 * The program uses only the public API of libqcar.  Files: error.c (the
 * error record) is used by all; args.c (the command line), values.c (option
 * values), csv.c (CSV numbers), out.c (the data destination), plot.c
 * (gnuplot), memory.c (the heap, set up before main); main.c dispatches
 * to the commands cmd_*.c, which format with
 * fmt_*.c. */
#ifndef QCAR_CLI_H
#define QCAR_CLI_H

#include <qcar.h>
#include <stdio.h>

enum { CLI_OK = 0, CLI_RUNTIME = 1, CLI_USAGE = 2, CLI_HELP = -1 };
enum cli_format { CLI_TABLE = 0, CLI_CSV };

/* error.c: the error record. */

/* Records the one-line error "qcar: error: WHERE: WHAT" that main prints,
 * and returns code.  The first error wins.  The line takes at most
 * CLI_ERROR_LINE_MAX bytes (without its newline): a longer WHERE (over 200
 * bytes) or WHAT loses its middle to "...", never its form, its start
 * or its end. */
#define CLI_ERROR_LINE_MAX (QCAR_ERROR_MESSAGE_MAX - 1)
int cli_error(int code, const char *where, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
/* cli_error with qcar_strerror(status); the code is CLI_USAGE for input
 * errors (bad values, a vehicle parameter out of range, bad files) and
 * CLI_RUNTIME for the rest. */
int cli_status_error(qcar_status status, const char *where);
/* The error of a vehicle whose model cannot be built (qcar_model_init):
 * for QCAR_ENONFINITE, parameter ratios beyond double precision; else as
 * cli_status_error at "vehicle".  Every command reports it so. */
int cli_vehicle_error(qcar_status status);
/* Prints the recorded error, if any, to stderr. */
void cli_report(void);
/* Forgets the recorded error, for a program that parses more than one
 * command line (the fuzzing harness). */
void cli_error_reset(void);

/* args.c: the command line. */

/* A command-specific option.  arg is the metavariable shown in --help, NULL
 * for a flag without value. */
typedef struct cli_option {
	const char *name;       /* long name, without "--" */
	const char *arg;
	const char *help;
	int id;                 /* passed back to the command's handler */
} cli_option;

/* A study's failure (include/qcar/study.h) as the one error line: WHERE is
 * the field the study names in err -- shown as --NAME when it is one of
 * options (a table ending with a NULL name, or NULL) -- else stage; WHAT is
 * err's message, else the status's text.  The code as cli_status_error. */
int cli_study_error(qcar_status status, const qcar_error *err, const char *stage,
                    const cli_option *options);

/* What every command accepts: --vehicle FILE, one option per row of the
 * parameter table (include/qcar/model.h: --m1 ... --kt, checked by
 * qcar_param_check), --format, -o/--output, --plot, --help.  A command
 * takes one of these over by listing an option of the same name (a range
 * instead of a value for --m1, say): its handler then gets it, and --help
 * shows it among the command's options only. */
typedef struct cli_common {
	qcar_vehicle vehicle;   /* Table 1, then --vehicle FILE, then --m1 ... */
	/* --model other than the quarter car, assembled with the --set
	 * values; NULL for the quarter car, whose commands take vehicle.
	 * Owned by args.c (freed at exit or by the next cli_parse). */
	qcar_ride *ride;
	int format;             /* enum cli_format */
	const char *output;     /* -o FILE, NULL for stdout */
	const char *plot;       /* --plot FILE, NULL for none */
	const char *vehicle_file;   /* --vehicle FILE, NULL for none */
	int param_line[QCAR_PARAM_COUNT];   /* the file's line of each value it set, else 0 */
} cli_common;

/* Where a vehicle parameter's value came from, for a message refusing it:
 * "FILE:LINE" of the vehicle file that set it, else its option ("--c").
 * Into buf; returns buf. */
const char *cli_param_where(const cli_common *common, qcar_param p, char *buf, size_t cap);

typedef struct cli_command {
	const char *name;
	const char *summary;       /* one line for `qcar --help` */
	const char *description;   /* paragraph for `qcar NAME --help` */
	const cli_option *options; /* terminated by an entry with name NULL */
	/* Handles one of options; value is NULL for a flag.  Returns CLI_OK or
	 * the result of cli_error.  NULL when the command has no options of
	 * its own (cli_unexpected_option is then called). */
	int (*on_option)(void *ctx, const cli_option *opt, const char *value);
	/* Which --model it takes: CLI_MODELS_QUARTER (0, the quarter car
	 * only; --model quarter or its file is accepted), CLI_MODELS_ANY, or
	 * CLI_MODELS_NONE (no --model at all). */
	int models;
} cli_command;
enum { CLI_MODELS_QUARTER = 0, CLI_MODELS_ANY, CLI_MODELS_NONE };

/* Parses argv[1..argc-1] (argv[0] is the command name).  Returns CLI_OK,
 * CLI_USAGE after cli_error, CLI_RUNTIME when the vehicle file cannot be
 * read for want of memory, or CLI_HELP after printing help to stdout. */
int cli_parse(int argc, char **argv, const cli_command *cmd, void *ctx, cli_common *common);

/* The model of the command line being parsed, known before any option of
 * the command is handled (--model is read first): NULL for the quarter
 * car.  For option handlers that name the model's outputs. */
const qcar_ride *cli_model(void);

/* The one fallback of every handler, for an option it does not know:
 * CLI_USAGE after cli_error naming --NAME. */
int cli_unexpected_option(const cli_option *opt);

/* values.c: option values. */

/* Option values.  Each returns CLI_OK or CLI_USAGE (after cli_error naming
 * opt and the value); *out is set only on success. */
int cli_number(const char *opt, const char *value, double *out);       /* finite */
int cli_positive(const char *opt, const char *value, double *out);     /* > 0 */
int cli_nonnegative(const char *opt, const char *value, double *out);  /* >= 0 */
int cli_count(const char *opt, const char *value, long min, long max, long *out);
/* The road options that road and sweep share, by option name ("class",
 * "gd0", "speed"), into *road; *has_class and *has_gd0 record which of the
 * two ways of setting Gd(n0) was taken.  cli_road_given then refuses both. */
int cli_road_option(const char *name, const char *value, qcar_road *road, int *has_class,
                    int *has_gd0);
int cli_road_given(int has_class, int has_gd0);
/* A value of vehicle parameter param: finite and within its bound
 * ("must be > 0, got 'VALUE'" otherwise). */
int cli_param_value(const char *opt, qcar_param param, const char *value, double *out);

/* csv.c: numbers as the CSV files write them, the bytes of %.17g without
 * printf's multiple-precision path (doc/performance.md). */

/* Bytes a CSV number may take, with its terminating NUL. */
#define CLI_CSV_NUMBER_MAX 32
/* x as %.17g, a zero of either sign as "0", into buf (CLI_CSV_NUMBER_MAX
 * bytes), NUL-terminated; returns the length. */
size_t cli_csv_format(char *buf, double x);

/* CSV text gathered in memory and written with fwrite in pieces of up to
 * 64 KB (pieces of 4 KB took 60 writes for a five-output Bode): begin,
 * put numbers and characters, end (which writes what is left; the
 * stream's error flag tells whether writing failed). */
typedef struct cli_csv_line {
	FILE *f;
	size_t n;
	char buf[65536];
} cli_csv_line;
void cli_csv_begin(cli_csv_line *l, FILE *f);
void cli_csv_put(cli_csv_line *l, double x);    /* cli_csv_format of x */
void cli_csv_char(cli_csv_line *l, char c);     /* a separator: ',' or '\n' */
void cli_csv_end(cli_csv_line *l);

/* out.c: the data destination and how numbers are written. */

/* The data destination: -o FILE (whole or nothing) or stdout. */
typedef struct cli_out {
	qcar_outfile *file;
	FILE *stream;
	const char *where;
} cli_out;

int cli_out_open(cli_out *out, const char *path);  /* path NULL: stdout */
int cli_out_close(cli_out *out);                   /* CLI_OK or CLI_RUNTIME */
void cli_out_abort(cli_out *out);

/* CSV number: cli_csv_format of x onto f; "nan"/"inf" never (callers
 * check finiteness). */
void cli_csv_number(FILE *f, double x);
/* cli_csv_number of x, or nothing (an empty field) when x is not finite
 * (tau on the imaginary axis). */
void cli_csv_finite(FILE *f, double x);
/* ",x" for a plot's data, or "," alone (an empty cell, which gnuplot
 * skips) for what a log axis cannot show: x not finite and > 0. */
void cli_plot_cell(FILE *f, double x);

/* x as %.DIGITSg in buf, with fewer digits where that is wider than width
 * characters, so that a table column keeps its width (a tiny zeta prints
 * 1.6e-102, not 1.602e-102); a zero prints "0", never "-0".  Returns buf. */
const char *cli_fit_number(char *buf, size_t cap, double x, int digits, int width);

/* x as the user would have typed it: the shortest text that reads back to
 * x (qcar_number_format), "0" for -0.  buf holds QCAR_NUMBER_FORMAT_MAX
 * bytes.  Returns buf. */
const char *cli_echo_number(char buf[QCAR_NUMBER_FORMAT_MAX], double x);

/* The vehicle as text, every parameter of the table as "SYMBOL VALUE UNIT"
 * (cli_echo_number, the values as typed) joined by ", ": "m1 45.4 kg,
 * m2 317.5 kg, K 22000 N/m, C 1520 N s/m, Kt 192000 N/m" for Table 1.
 * Truncated to cap - 1 bytes. */
void cli_vehicle_text(const qcar_vehicle *vehicle, char *buf, size_t cap);

/* plot.c: gnuplot. */

/* The only place that runs gnuplot.  cli_plot writes data with write_csv
 * into a private temporary file, runs plots/SCRIPT.gp on it with the
 * terminal chosen from the extension of out_path (.png, .svg, .pdf), checks
 * the image and renames it over out_path.  extra are further script
 * arguments (ARG4 ...), NULL-terminated.  Returns CLI_OK, or CLI_USAGE for
 * an unsupported extension, CLI_RUNTIME for any failure (after cli_error).
 * cli_plot_check_path judges the extension alone, for --plot. */
int cli_plot_check_path(const char *out_path);
/* With on nonzero, cli_plot's failures name the image file as WHERE
 * instead of --plot: for paper --outdir, which has no --plot. */
void cli_plot_name_the_file(int on);
int cli_plot(const char *script, const char *out_path,
             int (*write_csv)(FILE *f, const void *data), const void *data,
             const char *const *extra);

/* ---- ride models other than the quarter car ---- */
/* fmt_ride.c: qcar model's table (the parts, delays at speed_m_s, the
 * matrices) and its CSV (name,value,unit); qcar modes' CSV (the quarter
 * car's first columns, then eig_residual, det_residual and energy_DOF per
 * DOF) and table. */
void cli_ride_write_model(FILE *f, const qcar_ride *m, double speed_m_s);
void cli_ride_write_params_csv(FILE *f, const qcar_ride *m);
void cli_ride_modes_write_csv(FILE *f, const qcar_ride *m, const qcar_ride_modes *md);
void cli_ride_modes_write_table(FILE *f, const qcar_ride *m, const qcar_ride_modes *md);
/* The mode shapes drawn (plots/ride_modes.gp): the bodies and wheels
 * displaced in each mode, side view (pitch) and rear view (roll). */
int cli_ride_modes_plot(const char *path, const qcar_ride *m, const qcar_ride_modes *md);
/* The panels of a plot, one per unit: "1 2|3|4 5" into groups lists the
 * records (1-based) of each panel, "m/m|1/s^2|N/m" into units their y
 * labels, in the order the units first appear among unit[0 .. n-1]; a
 * record whose unit is NULL is left out. */
void cli_plot_panels(const char *const *unit, size_t n, char *groups, size_t cap, char *units,
                     size_t ucap);
/* fmt_ride_signals.c: what `qcar bode`, `pulse` and `fft` write of a
 * model's study, in format to output (NULL: stdout), then the plot
 * (plots/ride_bode.gp, ride_pulse.gp: one panel per unit); the bode
 * table's summary goes to stdout after the data and the plot when the
 * data go there too.  CLI_OK or the code of the first failure. */
int cli_ride_bode_write(const qcar_ride *m, const qcar_ride_bode_result *r, int format,
                        const char *output, const char *plot);
int cli_ride_pulse_write(const qcar_ride *m, const qcar_ride_pulse_result *r, int format,
                         const char *output, const char *plot);
int cli_ride_fft_write(const qcar_ride *m, const qcar_ride_fft_result *r, int format,
                       const char *output);
/* ---- end ride ---- */

/* Formatters of each command's study result, shared with `qcar paper
 * --outdir` (one section per command). */
/* ---- modes ---- */
/* fmt_modes.c.  The CSV of the contract (one header row, one row per pole,
 * %.17g; tau_s and shape_mag empty where infinite). */
void cli_modes_write_csv(FILE *f, const qcar_modes *modes);
/* The human-readable report: vehicle, poles, mode shapes, undamped modes,
 * classical estimates and cross-checks. */
void cli_modes_write_table(FILE *f, const qcar_vehicle *vehicle, const qcar_modes *modes,
                           const qcar_undamped *undamped);
/* The pole map (plots/poles.gp, labels laid out by fmt_poles.c) into path,
 * as cli_plot. */
int cli_modes_plot(const char *path, const qcar_modes *modes);
/* ---- end modes ---- */
/* ---- bode ---- */
/* fmt_bode.c (CSV, plot, the order of the outputs) on fmt_bode_table.c
 * (unit, summary, data table): what `qcar bode` prints of a
 * qcar_bode_result, also written by `qcar paper --outdir`. */
/* The unit of |H| of signal s: "m/m", "1/s" or "1/s^2". */
const char *cli_bode_unit(qcar_signal s);
/* f_hz, then X_mag,X_db,X_phase_deg for each output X; rows in the order
 * of r->f_hz (doc/interface.md). */
void cli_bode_write_csv(FILE *f, const qcar_bode_result *r);
/* One row per peak of each output, with its half-power points and the
 * nearest mode. */
void cli_bode_write_peaks_csv(FILE *f, const qcar_bode_result *r);
/* For people: vehicle, modes, peaks, the closed form against state space. */
void cli_bode_write_summary(FILE *f, const qcar_bode_result *r);
/* The data rows as an aligned table. */
void cli_bode_write_table(FILE *f, const qcar_bode_result *r);
/* plots/bode.gp into path, rows by ascending frequency: CLI_OK, or the
 * code of cli_plot. */
int cli_bode_plot(const qcar_bode_result *r, const char *path);
/* Everything `qcar bode` writes, in its order: the data (or with
 * peaks_only the peaks) in format to output (NULL: stdout), then the plot
 * when plot is not NULL; in table format the summary goes to stdout, after
 * the file and the plot are complete, so a failure leaves stdout empty.
 * CLI_OK or the code of the first failure (after cli_error). */
int cli_bode_write(const qcar_bode_result *r, int format, const char *output, const char *plot,
                   int peaks_only);
/* ---- end bode ---- */
/* ---- pulse ---- */
/* The road input's options, one table for qcar pulse and qcar fft: the
 * five both take (CLI_PULSE_OPTIONS, spliced into a command's table), and
 * --input and --frequency, which only pulse lists.  One handler fills a
 * cli_pulse_args; one mapping turns the failure of either study into the
 * message that names the option (pulse_options.c). */
enum cli_pulse_option {
	CLI_PULSE_AMPLITUDE, CLI_PULSE_WIDTH, CLI_PULSE_START, CLI_PULSE_DURATION, CLI_PULSE_DT,
	CLI_PULSE_INPUT, CLI_PULSE_FREQUENCY, CLI_PULSE_N
};
/* Option ids of the table, apart from those of any command's own. */
#define CLI_PULSE_ID(option) (500 + (option))
#define CLI_PULSE_OPTIONS \
	{ "amplitude", "M", "height of pulse or step, peak of bump or sine, default 0.8", \
	  CLI_PULSE_ID(CLI_PULSE_AMPLITUDE) }, \
	{ "width", "S", "pulse width or bump length, default 1", CLI_PULSE_ID(CLI_PULSE_WIDTH) }, \
	{ "start", "S", "time the input begins, default 1", CLI_PULSE_ID(CLI_PULSE_START) }, \
	{ "duration", "S", "simulated time, the record's length; default 5, a profile's span", \
	  CLI_PULSE_ID(CLI_PULSE_DURATION) }, \
	{ "dt", "S", "time step, the sampling interval, default 0.001", CLI_PULSE_ID(CLI_PULSE_DT) }

typedef struct cli_pulse_args {
	qcar_input input;                 /* the paper's pulse, then the options */
	double duration_s, dt_s;
	const char *text[CLI_PULSE_N];    /* as typed, else the command's default text */
	int given[CLI_PULSE_N];
} cli_pulse_args;

/* The paper's pulse over QCAR_PULSE_DEFAULT_DURATION_S and _DT_S, with the
 * texts each command quotes for a default in its messages. */
void cli_pulse_args_init(cli_pulse_args *a, const char *const default_text[CLI_PULSE_N]);
/* Whether opt is one of the table's. */
int cli_pulse_is_option(const cli_option *opt);
/* Parses the value of one of the table's options into a.  CLI_OK or
 * CLI_USAGE after cli_error. */
int cli_pulse_on_option(cli_pulse_args *a, const cli_option *opt, const char *value);

/* The message for a failed qcar_pulse_study (st, err) on the options of a,
 * with the run r as far as it was resolved; returns the exit code. */
int cli_pulse_fail(const cli_pulse_args *a, const qcar_pulse_result *r, qcar_status st,
                   const qcar_error *err);

/* Formatters of a pulse result (fmt_pulse.c).  The CSV rows t, q, then
 * r->column, streamed from r->plan: CLI_OK, or after cli_error CLI_RUNTIME
 * naming where (the output) for a write error. */
int cli_pulse_write_csv(FILE *f, const qcar_pulse_result *r, const char *where);
/* The summary and the cross-checks; r must have them (has_summary). */
void cli_pulse_write_table(FILE *f, const qcar_pulse_result *r);
/* The response drawn into path (cli_plot, script pulse.gp). */
int cli_pulse_plot(const char *path, const qcar_pulse_result *r);
/* ---- end pulse ---- */
/* ---- fft ---- */
/* The message for a failed qcar_fft_study (st, err) on the pulse options of
 * a and the study's options o; returns the exit code. */
int cli_fft_fail(const cli_pulse_args *a, const qcar_fft_options *o, qcar_status st,
                 const qcar_error *err);

/* Formatters of a spectrum result (fmt_fft.c).  The CSV of the contract,
 * one row per bin (a write error shows in ferror(f)); the table; the plot
 * (script fft.gp). */
void cli_fft_write_csv(FILE *f, const qcar_fft_result *r);
void cli_fft_write_table(FILE *f, const qcar_fft_result *r);
int cli_fft_plot(const char *path, const qcar_fft_result *r);
/* ---- end fft ---- */
/* ---- paper ---- */
/* fmt_paper.c, fmt_paper_report.c: what `qcar paper` writes of its study. */
/* id,claim,paper_value,measured,verdict,criterion, one row per claim. */
void cli_paper_write_claims_csv(FILE *f, const qcar_paper_result *r);
/* The full table: parameters, modes, peaks, pulse, spectrum, sensitivity,
 * cross-checks, claims. */
void cli_paper_write_table(FILE *f, const qcar_paper_result *r);
/* report.md of --outdir, naming the files written beside it. */
void cli_paper_write_report(FILE *f, const qcar_paper_result *r);
/* ---- end paper ---- */
/* ---- road ---- */
/* fmt_road.c: what `qcar road` prints of a qcar_road_result. */
/* The PSD columns when --outputs is not given. */
extern const char *const cli_road_default_outputs;
/* metric,unit,lyapunov,quadrature,simulation,quadrature_err,simulation_sd:
 * one row per metric, empty cells for a route not run. */
void cli_road_write_csv(FILE *f, const qcar_road_result *r);
/* The road, the three routes and their differences, the comfort reading
 * and the tire-contact probability (and warning). */
void cli_road_write_table(FILE *f, const qcar_road_result *r);
/* The table's "road: ..." line, and the legend of its simulation columns:
 * the quarter car's and the models' alike. */
void cli_road_write_line(FILE *f, const qcar_road *road, qcar_road_class cls);
void cli_road_write_sim_legend(FILE *f);
/* f_hz,q_psd, then X_psd,X_psd_sim for the n metrics out, one row per
 * Welch bin; aligned columns when csv is 0. */
void cli_road_write_psd(FILE *f, const qcar_road_result *r, const qcar_road_metric *out, int n,
                        int csv);
/* plots/road.gp into path (cli_plot): the PSDs of body_acc, body_acc_wk,
 * travel and tire_load, analytic and Welch, and a stretch of the road and
 * the body.  r must hold the simulation with Welch. */
int cli_road_plot(const char *path, const qcar_road_result *r);
/* fmt_ride_road.c: the same for a model other than the quarter car, its
 * rows by name (cli_ride_road_psd_rows: --outputs among all[0 .. nall-1],
 * NULL for every row with a PSD, into rows[0 .. *n - 1]). */
void cli_ride_road_write_csv(FILE *f, const qcar_ride_road_result *r);
void cli_ride_road_write_table(FILE *f, const qcar_ride *m, const qcar_ride_road_result *r);
int cli_ride_road_psd_rows(const qcar_ride_row *all, int nall, const char *list, int *rows,
                           int *n);
void cli_ride_road_write_psd(FILE *f, const qcar_ride_road_result *r, const int *rows, int n,
                             int csv);
/* plots/ride_road.gp: a panel of PSDs per unit (analytic lines, Welch
 * points), the tracks' coherence, a stretch of the road at the front and
 * rear contacts with the body's heave and pitch. */
int cli_ride_road_plot(const char *path, const qcar_ride *m, const qcar_ride_road_result *r);
/* ---- end road ---- */

/* ---- sweep ---- */
/* What `qcar sweep` was asked (sweep_options.c): the sweep for the
 * library, what to write, how to run. */
typedef struct cli_sweep_args {
	qcar_sweep sweep;       /* space, road, constraints, check_all */
	const char *range_text[QCAR_PARAM_COUNT];   /* as typed; NULL: the vehicle's value */
	char range_where[QCAR_PARAM_COUNT][80];     /* the option that gave it: "--k", "--set k" */
	const char *max_text[QCAR_SWEEP_VALUE_COUNT];   /* X of --max METRIC=X as typed */
	qcar_sweep_value objectives[QCAR_PARETO_MAX_OBJECTIVES];
	int n_objectives;
	int pareto, quiet, has_class, has_gd0, has_seed, has_objectives;
	long threads;           /* 0 until resolved: the online processors */
	int sharded;            /* --shard or a Slurm job array */
	int no_shard;           /* --shard none: the whole sweep, whatever Slurm says */
	int slurm_shard;        /* the shard came from SLURM_ARRAY_* */
	uint64_t shard_i, shard_n;
	long slurm_id, slurm_min;   /* with slurm_shard: SLURM_ARRAY_TASK_ID and _MIN */
	uint64_t total;         /* designs of the whole space */
	uint64_t i0, i1;        /* this run's designs, the shard's */
	/* With --model other than the quarter car: the ranges as typed, by
	 * --set NAME=RANGE (or --NAME RANGE for a parameter of that name),
	 * the constraints and objectives by column name, the coherence; and
	 * once resolved the library's plan (owned: cli_sweep_args_free). */
	int n_sets;
	struct {
		int param;          /* the model's parameter */
		const char *text;   /* RANGE */
		char shown[80];     /* the option as an error names it: "--set kf" */
	} set[QCAR_RIDE_MAX_PARAM];
	int n_max;
	struct {
		const char *name;   /* points into the option's value: NAME=X */
		size_t len;
		double x;
		const char *text;   /* X as typed */
	} max[QCAR_RIDE_SWEEP_MAX_VALUES];
	const char *objectives_text;
	int has_coherence;
	qcar_coherence coherence;
	qcar_ride_sweep *ride;
	int ride_objectives[QCAR_PARETO_MAX_OBJECTIVES];
	int max_column[QCAR_RIDE_SWEEP_MAX_VALUES];   /* of max[k], resolved */
} cli_sweep_args;

/* The option table of `qcar sweep` (the five vehicle options among them,
 * taken over for ranges) and its handler. */
extern const cli_option cli_sweep_options[];
int cli_sweep_on_option(void *ctx, const cli_option *opt, const char *value);
/* Defaults before parsing; what resolving made is freed by
 * cli_sweep_args_free. */
void cli_sweep_args_init(cli_sweep_args *a);
void cli_sweep_args_free(cli_sweep_args *a);
/* After parsing: the ranges (a vehicle option not given is fixed at the
 * vehicle's value; on another model, a->ride: the plan of the model with
 * its ranges, constraints and objectives), the space's size, the shard
 * (--shard, else the SLURM_ARRAY_* variables of env, a getenv-like
 * function), the threads.  CLI_OK or CLI_USAGE after cli_error naming
 * the option or variable. */
int cli_sweep_resolve(cli_sweep_args *a, const cli_common *common,
                      const char *(*env)(const char *name));
/* sweep_shard.c.  Without --shard: the shard of a Slurm job array, from
 * SLURM_ARRAY_TASK_ID, _MIN and _COUNT of env (I = ID - MIN, N = COUNT);
 * nothing when SLURM_ARRAY_TASK_ID is not set.  CLI_OK or CLI_USAGE after
 * cli_error naming the variable. */
int cli_sweep_slurm_shard(cli_sweep_args *a, const char *(*env)(const char *name));
/* The one stderr line that says a shard came from SLURM_ARRAY_* (and how
 * to opt out), to f; nothing when it did not. */
void cli_sweep_shard_notice(FILE *f, const cli_sweep_args *a);
/* The cross-check's modes judged, for the quarter car's sweep and a
 * model's (cmd_sweep.c, sweep_model.c): CLI_OK, or CLI_RUNTIME after
 * cli_error "check" when fn or zeta differs from the reference by more
 * than QCAR_SWEEP_CHECK_FN_RTOL or QCAR_SWEEP_CHECK_ZETA_RTOL. */
static inline int cli_sweep_check_modes(const qcar_sweep_check *c)
{
	if (!(c->max_fn_rel <= QCAR_SWEEP_CHECK_FN_RTOL))
		return cli_error(CLI_RUNTIME, "check", "design %llu: fn differs from dgeev's by %.3g "
		                 "(relative), above %g", (unsigned long long)c->worst_fn_index,
		                 c->max_fn_rel, QCAR_SWEEP_CHECK_FN_RTOL);
	if (!(c->max_zeta_rel <= QCAR_SWEEP_CHECK_ZETA_RTOL))
		return cli_error(CLI_RUNTIME, "check", "design %llu: zeta differs from dgeev's by "
		                 "%.3g (relative), above %g", (unsigned long long)c->worst_zeta_index,
		                 c->max_zeta_rel, QCAR_SWEEP_CHECK_ZETA_RTOL);
	return CLI_OK;
}
/* After the CSV: the stderr line that names the designs the sweep could
 * not evaluate, whatever --quiet; nothing when there are none. */
static inline void cli_sweep_unsolved_notice(FILE *f, const qcar_sweep_check *c)
{
	if (c->unsolved)
		fprintf(f, "qcar: %llu designs could not be evaluated (first: design %llu): "
		        "their columns are empty, feasible 0\n", (unsigned long long)c->unsolved,
		        (unsigned long long)c->first_unsolved_index);
}
/* sweep_progress.c: the progress line on a terminal. */
typedef struct cli_progress {
	int on;
	uint64_t total, done;
	double start_s, last_s;
	size_t drawn;           /* width of what is on the line */
} cli_progress;
/* on nonzero: draw (the caller checks isatty and --quiet). */
void cli_progress_start(cli_progress *p, uint64_t total, int on);
/* done designs of total: redrawn at most CLI_PROGRESS_HZ times a second. */
#define CLI_PROGRESS_HZ 5
void cli_progress_update(cli_progress *p, uint64_t done);
/* Erases the line. */
void cli_progress_end(cli_progress *p);

/* fmt_sweep.c: the table format's summary. */
typedef struct cli_sweep_summary {
	uint64_t evaluated, feasible, overdamped;   /* overdamped: a mode not oscillatory */
	int has_best[QCAR_PARETO_MAX_OBJECTIVES];
	qcar_design best[QCAR_PARETO_MAX_OBJECTIVES];   /* per objective of the args */
} cli_sweep_summary;
/* The front rows shown in full; a larger front shows its first rows. */
#define CLI_SWEEP_TABLE_FRONT 20
void cli_sweep_summary_init(cli_sweep_summary *s);
void cli_sweep_summary_add(cli_sweep_summary *s, const cli_sweep_args *a,
                           const qcar_design *rows, size_t n);
void cli_sweep_write_table(FILE *f, const cli_sweep_args *a, const cli_sweep_summary *s,
                           const qcar_design *front, size_t n_front,
                           const qcar_sweep_check *check);
/* The parts of the table a model's sweep shares (fmt_sweep_model.c):
 * range r after its parameter's name and unit (random: the space is
 * drawn, not a product), to the end of the line; the shard's line (none
 * unless a->sharded); the counts of designs evaluated, feasible and
 * unsolved; the front's title (n designs, the first CLI_SWEEP_TABLE_FRONT
 * shown). */
void cli_sweep_write_range(FILE *f, const qcar_range *r, int random);
void cli_sweep_write_shard(FILE *f, const cli_sweep_args *a);
void cli_sweep_write_counts(FILE *f, uint64_t evaluated, uint64_t feasible,
                            const qcar_sweep_check *check);
void cli_sweep_write_front_title(FILE *f, size_t n);
/* fmt_sweep_plot.c: --plot, the designs on the plane of the first two
 * objectives: a sample of at most CLI_SWEEP_PLOT_POINTS (every stride-th
 * design), the whole front, the Table 1 vehicle (plots/sweep.gp). */
#define CLI_SWEEP_PLOT_POINTS 20000
typedef struct cli_sweep_plot {
	uint64_t stride;
	size_t n;
	double *x, *y;
	unsigned char *feasible;
	double table1[2];       /* Table 1's objectives on the sweep's road */
	int has_table1;
} cli_sweep_plot;
/* CLI_OK or CLI_RUNTIME after cli_error; cli_sweep_plot_free in any case. */
int cli_sweep_plot_init(cli_sweep_plot *p, const cli_sweep_args *a);
void cli_sweep_plot_add(cli_sweep_plot *p, const cli_sweep_args *a, const qcar_design *rows,
                        size_t n);
/* Draws into path (cli_plot): CLI_OK or its code. */
int cli_sweep_plot_draw(const cli_sweep_plot *p, const cli_sweep_args *a, const char *path,
                        const qcar_design *front, size_t n_front);
void cli_sweep_plot_free(cli_sweep_plot *p);
/* sweep_model.c: the sweep of a model other than the quarter car (a->ride
 * resolved): rows, front, trailer or table as for the quarter car.
 * CLI_OK or the code of the first failure (after cli_error). */
int cli_sweep_model_run(const cli_sweep_args *a, const cli_common *common);
/* fmt_sweep_model.c: its table's summary. */
typedef struct cli_sweep_model_summary {
	uint64_t evaluated, feasible, lyapunov, quadrature;
	uint64_t empty_modes;   /* designs with a mode column empty */
	int has_best[QCAR_PARETO_MAX_OBJECTIVES];
	qcar_ride_design *best; /* per objective of the args (qcar_ride_designs_alloc) */
} cli_sweep_model_summary;
/* CLI_OK or CLI_RUNTIME (out of memory) after cli_error. */
int cli_sweep_model_summary_init(cli_sweep_model_summary *s, const cli_sweep_args *a);
void cli_sweep_model_summary_free(cli_sweep_model_summary *s);
void cli_sweep_model_summary_add(cli_sweep_model_summary *s, const cli_sweep_args *a,
                                 const qcar_ride_design *rows, size_t n);
void cli_sweep_model_write_table(FILE *f, const cli_sweep_args *a,
                                 const cli_sweep_model_summary *s, const qcar_ride_design *front,
                                 size_t n_front, const qcar_sweep_check *check);
/* ---- end sweep ---- */

/* ---- merge ---- */
/* merge_scan.c: one shard file of `qcar merge`, read line by line
 * (memory: the longest line) and judged by qcar_shard_scan_line and
 * qcar_shard_scan_end (qcar/batch.h says what they check). */
typedef struct cli_merge_file {
	const char *path;
	/* The header learnt by the first reading (owned: cli_merge_file_free),
	 * and the one it must equal (another file's, NULL for the first). */
	char *header;
	const char *expect_header;
	int ride;               /* the header is a ride model's sweep's */
	int fields;             /* of its rows */
	qcar_shard_trailer trailer;
	uint64_t i0, i1;        /* the shard's designs */
	uint64_t rows, first, last;
	uint64_t checksum;      /* of the rows as read the first time */
	unsigned long long lines;
} cli_merge_file;
/* Called for each row: its index and text (newline included). */
typedef int (*cli_merge_row)(void *ctx, const cli_merge_file *f, uint64_t index,
                             const char *line, size_t len);
/* Reads f->path.  The first time (f->lines 0) it learns f; later reads
 * (row not NULL) hand each row on, and fail with CLI_RUNTIME if the file
 * changed meanwhile.  CLI_OK, CLI_USAGE after cli_error naming FILE or
 * FILE:LINE, CLI_RUNTIME (cannot read), or the code of row. */
int cli_merge_scan(cli_merge_file *f, cli_merge_row row, void *ctx);
void cli_merge_file_free(cli_merge_file *f);
/* merge_front.c.  The objectives of --pareto: those the shards' trailers
 * name, else text (--objectives, may be NULL), else the default; CLI_OK or
 * CLI_USAGE naming --objectives when text is bad or differs from them. */
int cli_merge_objectives(const cli_merge_file *files, const char *text, qcar_sweep_value *obj,
                         int *n);
/* The same for the shards of a ride model's sweep: the fields of the
 * header (field[0 .. *n)) named by the trailers' objectives, else by text;
 * without either, CLI_USAGE naming --objectives (the default objectives
 * of a model are the sweep's, which a merge does not know). */
int cli_merge_model_objectives(const cli_merge_file *files, const char *text, int *field,
                               int *n);
/* Writes the rows of files[0 .. n_files) (learnt and in shard order) that
 * are on the front over obj[0 .. n_obj) (field NULL), or over the fields
 * field[0 .. n_obj) of a ride model's rows, in index order, to out (named
 * where in a write error). */
int cli_merge_write_front(cli_merge_file *files, int n_files, const qcar_sweep_value *obj,
                          const int *field, int n_obj, FILE *out, const char *where);
/* ---- end merge ---- */

/* Commands: each runs with argv[0] its name; each is described once, by
 * its table (name, summary for `qcar --help`, options) in its own file. */
extern const cli_command cli_modes_command, cli_bode_command, cli_pulse_command,
	cli_fft_command, cli_paper_command, cli_road_command, cli_sweep_command, cli_model_command;
/* merge reads file arguments, which cli_parse refuses: only its summary. */
extern const char cli_merge_summary[];
int cmd_modes(int argc, char **argv);
int cmd_bode(int argc, char **argv);
int cmd_pulse(int argc, char **argv);
int cmd_fft(int argc, char **argv);
int cmd_paper(int argc, char **argv);
int cmd_road(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_merge(int argc, char **argv);
int cmd_model(int argc, char **argv);

#endif
