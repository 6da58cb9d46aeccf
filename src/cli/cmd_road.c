/* cmd_road.c - `qcar road`: the ride metrics of the vehicle on an ISO 8608
 * random road by Lyapunov, quadrature and simulation, or their PSDs. */
#include "cli.h"

#include <limits.h>
#include <math.h>
#include <string.h>

enum {
	OPT_CLASS = 1, OPT_GD0, OPT_WAVINESS, OPT_BAND, OPT_SPEED, OPT_DURATION, OPT_DT, OPT_SEED,
	OPT_PSD, OPT_OUTPUTS, OPT_NO_SIM, OPT_COHERENCE
};

static const cli_option road_options[] = {
	{ "class", "A..H", "ISO 8608 road class, Gd(n0) = 16e-6 * 4^i m^3; default C", OPT_CLASS },
	{ "gd0", "M3", "Gd(n0) in m^3 directly (instead of --class)", OPT_GD0 },
	{ "waviness", "W", "exponent w of Gd(n) = Gd(n0) (n/n0)^-w, 0 < w < 5; default 2",
	  OPT_WAVINESS },
	{ "band", "LO,HI", "spatial band in cycles/m outside which Gd = 0 (ISO: 0.011,2.83); "
	  "default none", OPT_BAND },
	{ "speed", "M/S", "forward speed; default 20", OPT_SPEED },
	{ "duration", "S", "length of the simulated road; default 600", OPT_DURATION },
	{ "dt", "S", "time step of the simulation; default 0.001", OPT_DT },
	{ "seed", "N", "seed of the random phases; default 1", OPT_SEED },
	{ "psd", NULL, "write the PSDs (analytic and Welch) instead of the metrics", OPT_PSD },
	{ "outputs", "LIST", "PSD columns: metrics, comma-separated; default "
	  "body_acc,travel,tire_load", OPT_OUTPUTS },
	{ "no-simulation", NULL, "leave the simulation column empty (exact routes only)",
	  OPT_NO_SIM },
	{ "coherence", "NAME", "with --model: tracks isotropic (default), independent or "
	  "identical", OPT_COHERENCE },
	{ NULL, NULL, NULL, 0 },
};

typedef struct road_args {
	qcar_road_options study;
	int has_class, has_gd0, psd, no_sim;
	qcar_road_metric outputs[QCAR_ROAD_METRIC_COUNT];
	int n_outputs;
	const char *outputs_text;        /* --outputs as given (a model's rows) */
	int has_coherence;
	qcar_coherence coherence;
} road_args;

static int parse_outputs(road_args *a, const char *value)
{
	char buf[256];
	if (strlen(value) >= sizeof buf || !*value)
		return cli_error(CLI_USAGE, "--outputs", "expected a list like body_acc,travel, got '%s'",
		                 value);
	strcpy(buf, value);
	a->n_outputs = 0;
	for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok;
	     tok = strtok_r(NULL, ",", &save)) {
		int found = -1;
		for (int m = 0; m < QCAR_ROAD_METRIC_COUNT; m++)
			if (strcmp(tok, qcar_road_metric_name((qcar_road_metric)m)) == 0)
				found = m;
		if (found < 0)
			return cli_error(CLI_USAGE, "--outputs", "unknown metric '%s' (body_acc, "
			                 "body_acc_wk, travel, tire, tire_load, tire_load_ratio)", tok);
		for (int i = 0; i < a->n_outputs; i++)
			if ((int)a->outputs[i] == found)
				return cli_error(CLI_USAGE, "--outputs", "metric '%s' listed twice", tok);
		a->outputs[a->n_outputs++] = (qcar_road_metric)found;
	}
	return CLI_OK;
}

static int parse_band(road_args *a, const char *value)
{
	char buf[128];
	const char *comma = strchr(value, ',');
	double lo, hi;
	if (!comma || strlen(value) >= sizeof buf)
		return cli_error(CLI_USAGE, "--band", "expected LO,HI in cycles/m, got '%s'", value);
	memcpy(buf, value, (size_t)(comma - value));
	buf[comma - value] = '\0';
	if (qcar_number_parse(buf, &lo) != QCAR_OK || qcar_number_parse(comma + 1, &hi) != QCAR_OK ||
	    !isfinite(lo) || !isfinite(hi))
		return cli_error(CLI_USAGE, "--band", "expected LO,HI in cycles/m, got '%s'", value);
	if (!(lo > 0.0) || !(hi > lo))
		return cli_error(CLI_USAGE, "--band", "need 0 < LO < HI, got '%s'", value);
	a->study.road.band_lo_cyc_m = lo;
	a->study.road.band_hi_cyc_m = hi;
	return CLI_OK;
}

static int on_option(void *ctx, const cli_option *opt, const char *value)
{
	road_args *a = ctx;
	qcar_road *road = &a->study.road;
	long seed;
	switch (opt->id) {
	case OPT_CLASS:
	case OPT_GD0:
	case OPT_SPEED:
		return cli_road_option(opt->name, value, road, &a->has_class, &a->has_gd0);
	case OPT_WAVINESS:
		return cli_number("--waviness", value, &road->waviness);
	case OPT_BAND:
		return parse_band(a, value);
	case OPT_DURATION:
		return cli_positive("--duration", value, &a->study.sim.duration_s);
	case OPT_DT:
		return cli_positive("--dt", value, &a->study.sim.dt_s);
	case OPT_SEED:
		if (cli_count("--seed", value, 0, LONG_MAX, &seed) != CLI_OK)
			return CLI_USAGE;
		a->study.sim.seed = (unsigned long long)seed;
		return CLI_OK;
	case OPT_PSD:
		a->psd = 1;
		return CLI_OK;
	case OPT_OUTPUTS:
		a->outputs_text = value;
		return cli_model() ? CLI_OK : parse_outputs(a, value);
	case OPT_COHERENCE:
		if (!cli_model())
			return cli_error(CLI_USAGE, "--coherence", "the quarter car has one track; "
			                 "--coherence applies with --model");
		if (qcar_coherence_from_name(value, &a->coherence) != QCAR_OK)
			return cli_error(CLI_USAGE, "--coherence", "expected isotropic, independent or "
			                 "identical, got '%s'", value);
		a->has_coherence = 1;
		return CLI_OK;
	case OPT_NO_SIM:
		a->no_sim = 1;
		return CLI_OK;
	}
	return cli_unexpected_option(opt);
}

const cli_command cli_road_command = {
	"road", "ride metrics on an ISO 8608 random road: comfort, tire load, travel",
	"The vehicle on a stationary random road with the ISO 8608 displacement PSD\n"
	"Gd(n) = Gd(n0) (n/n0)^-w (n0 = 0.1 cycles/m), driven at constant speed.  Six\n"
	"RMS metrics (body_acc, body_acc_wk weighted by ISO 2631-1 Wk, travel, tire,\n"
	"tire_load, tire_load_ratio) by three routes: the Lyapunov equation (w = 2 and\n"
	"no band: the road velocity is white), quadrature of the response PSD with an\n"
	"error bound (any w and band), and a simulated realisation (random phases,\n"
	"exact time stepping) with its expected statistical error.  The table adds the\n"
	"ISO 2631-1 comfort reading and the probability that the dynamic tire load\n"
	"exceeds the static one.  CSV: metric,unit,lyapunov,quadrature,simulation,\n"
	"quadrature_err,simulation_sd.  --psd: f_hz,q_psd, then X_psd,X_psd_sim per\n"
	"output (one-sided, unit^2/Hz; Welch: Hann, 50 % overlap).\n"
	"\n"
	"With --model: one row per output of the model, then NAME_wk (_wd, _we, ...)\n"
	"for a weighted one, then each comfort group's ISO 2631-1 total a_v; every\n"
	"contact meets the road at its delay, contacts on different tracks are as\n"
	"coherent as --coherence says.  A row without a finite variance reads inf and\n"
	"the table says why; --outputs names the model's rows.",
	road_options, on_option, CLI_MODELS_ANY,
};

static int check_combination(const road_args *a, const cli_common *common)
{
	int rc = cli_road_given(a->has_class, a->has_gd0);
	if (rc)
		return rc;
	if (a->psd && a->no_sim)
		return cli_error(CLI_USAGE, "--psd", "needs the simulation (not with --no-simulation)");
	if (a->outputs_text && !a->psd)
		return cli_error(CLI_USAGE, "--outputs", "applies to --psd only");
	if (common->plot && a->no_sim)
		return cli_error(CLI_USAGE, "--plot", "needs the simulation (not with --no-simulation)");
	char where[4200];
	if (!common->ride && common->vehicle.damping_ns_m == 0.0)
		return cli_error(CLI_USAGE, cli_param_where(common, QCAR_PARAM_C, where, sizeof where),
		                 "C = 0 has no finite random response (the undamped car resonates "
		                 "without bound)");
	return CLI_OK;
}

/* A model other than the quarter car. */
static int ride_road(road_args *a, const cli_common *common)
{
	qcar_ride_road_options o = qcar_ride_road_options_default();
	o.road = a->study.road;
	o.sim = a->study.sim;
	o.simulate = !a->no_sim;
	o.sim.welch = a->psd || common->plot;
	if (a->has_coherence)
		o.coherence = a->coherence;
	/* --outputs before anything is computed */
	qcar_ride_row all[QCAR_RIDE_ROAD_MAX_ROWS];
	int rows[QCAR_RIDE_ROAD_MAX_ROWS], n = 0;
	const int nall = qcar_ride_road_rows(common->ride, all);
	int rc = cli_ride_road_psd_rows(all, nall, a->outputs_text, rows, &n);
	if (rc)
		return rc;
	qcar_ride_road_result r;
	qcar_error err;
	qcar_status st = qcar_ride_road_study(common->ride, &o, &r, &err);
	if (st != QCAR_OK)
		rc = cli_study_error(st, &err, "road", road_options);
	/* The plot first: when it fails, nothing is written at all. */
	if (rc == CLI_OK && common->plot)
		rc = cli_ride_road_plot(common->plot, common->ride, &r);
	cli_out out;
	if (rc == CLI_OK && (rc = cli_out_open(&out, common->output)) == CLI_OK) {
		const int csv = common->format == CLI_CSV;
		if (a->psd)
			cli_ride_road_write_psd(out.stream, &r, rows, n, csv);
		else if (csv)
			cli_ride_road_write_csv(out.stream, &r);
		else
			cli_ride_road_write_table(out.stream, common->ride, &r);
		rc = cli_out_close(&out);
	}
	qcar_ride_road_result_free(&r);
	return rc;
}

int cmd_road(int argc, char **argv)
{
	road_args a;
	memset(&a, 0, sizeof a);
	a.study = qcar_road_options_default();
	cli_common common;
	int rc = cli_parse(argc, argv, &cli_road_command, &a, &common);
	if (rc)
		return rc;
	if ((rc = check_combination(&a, &common)) != CLI_OK)
		return rc;
	a.study.simulate = !a.no_sim;
	if (common.ride)
		return ride_road(&a, &common);
	if (!a.n_outputs && parse_outputs(&a, cli_road_default_outputs) != CLI_OK)
		return CLI_RUNTIME;
	a.study.sim.welch = a.psd || common.plot;
	qcar_road_result r;
	qcar_error err;
	qcar_status st = qcar_road_study(&common.vehicle, &a.study, &r, &err);
	if (st != QCAR_OK) {
		rc = cli_study_error(st, &err, "road", road_options);
		qcar_road_result_free(&r);
		return rc;
	}
	/* The plot first: when it fails, nothing is written at all. */
	if (common.plot && (rc = cli_road_plot(common.plot, &r)) != CLI_OK) {
		qcar_road_result_free(&r);
		return rc;
	}
	cli_out out;
	if ((rc = cli_out_open(&out, common.output)) == CLI_OK) {
		const int csv = common.format == CLI_CSV;
		if (a.psd)
			cli_road_write_psd(out.stream, &r, a.outputs, a.n_outputs, csv);
		else if (csv)
			cli_road_write_csv(out.stream, &r);
		else
			cli_road_write_table(out.stream, &r);
		rc = cli_out_close(&out);
	}
	qcar_road_result_free(&r);
	return rc;
}
