/* ride_road.c - the road study of any ride model: every row of `qcar road
 * --model` by Lyapunov, quadrature and simulation, the reasons a variance
 * is infinite, the comfort readings, and the PSDs a plot shows. */
#include "core/core_private.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

qcar_ride_road_options qcar_ride_road_options_default(void)
{
	qcar_ride_road_options o;
	memset(&o, 0, sizeof o);
	o.road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	o.coherence = QCAR_COHERENCE_ISOTROPIC;
	o.simulate = 1;
	o.sim = qcar_road_sim_options_default();
	return o;
}

void qcar_ride_road_result_free(qcar_ride_road_result *r)
{
	if (!r)
		return;
	qcar_ride_road_sim_free(&r->simulation);
	free(r->psd_exact);
	memset(r, 0, sizeof *r);
}

/* The first two contacts on different tracks, their distance apart in y
 * (0 when the model has one track). */
static double track_gap(const qcar_ride *m)
{
	for (int i = 0; i < m->ncontact; i++)
		for (int j = i + 1; j < m->ncontact; j++)
			if (m->contact[i].track != m->contact[j].track)
				return fabs(m->contact[i].y.value - m->contact[j].y.value);
	return 0.0;
}

static int count_tracks(const qcar_ride *m)
{
	int seen[3] = { 0, 0, 0 }, n = 0;
	for (int c = 0; c < m->ncontact; c++)
		if (!seen[m->contact[c].track]++)
			n++;
	return n;
}

/* The analytic PSDs at the Welch bins and on the plot's curve, one block. */
static qcar_status analytic_psd(const qcar_ride *m, qcar_ride_road_result *r)
{
	enum { P = QCAR_ROAD_PSD_CURVE_POINTS };
	const qcar_ride_road_sim *s = &r->simulation;
	const size_t n = s->n_psd, nr = (size_t)r->nrows;
	if (n == 0)
		return QCAR_OK;
	double *block = malloc(((n + P) * (nr + 1) + 2 * (size_t)P) * sizeof *block);
	if (!block)
		return QCAR_ENOMEM;
	r->psd_exact = block;
	r->q_psd = block + n * nr;
	r->curve_psd = r->q_psd + n;
	r->curve_q_psd = r->curve_psd + (size_t)P * nr;
	r->curve_f_hz = r->curve_q_psd + P;
	r->curve_rho = r->curve_f_hz + P;
	const double lo = s->f_hz[0], hi = s->f_hz[n - 1];
	for (int i = 0; i < P; i++)
		r->curve_f_hz[i] = lo * pow(hi / lo, (double)i / (P - 1));
	const qcar_road *road = &r->options.road;
	qcar_status st = qcar_ride_road_psd(m, road, r->options.coherence, s->f_hz, n, r->psd_exact,
	                                    r->q_psd);
	if (st == QCAR_OK)
		st = qcar_ride_road_psd(m, road, r->options.coherence, r->curve_f_hz, P, r->curve_psd,
		                        r->curve_q_psd);
	const double gap = track_gap(m);
	for (int i = 0; i < P; i++)
		r->curve_rho[i] = gap > 0.0 ? qcar_road_coherence(r->options.coherence, road->waviness,
		                                                  r->curve_f_hz[i] / road->speed_m_s,
		                                                  gap)
		                            : NAN;
	return st;
}

qcar_status qcar_ride_road_study(const qcar_ride *m, const qcar_ride_road_options *options,
                                 qcar_ride_road_result *r, qcar_error *err)
{
	if (err)
		err->line = 0, err->field = NULL, err->message[0] = '\0';
	if (!r)
		return QCAR_EINVAL;
	memset(r, 0, sizeof *r);
	if (!m || !options || !m->assembled)
		return QCAR_EINVAL;
	r->options = *options;
	const qcar_road *road = &options->road;
	qcar_status st = qcar_road_check(road, err);
	if (st != QCAR_OK)
		return st;
	if (options->simulate &&
	    (st = qcar_ride_road_sim_check(m, road, &options->sim, err)) != QCAR_OK)
		return st;
	if ((st = qcar_ride_delays(m, road->speed_m_s, r->tau_s)) != QCAR_OK)
		return core_error_set(err, st, "speed", "%s", qcar_strerror(st));
	r->tracks = count_tracks(m);
	qcar_road_class_of(road->gd0_m3, &r->road_class);
	r->velocity_psd = qcar_road_psd_velocity(road, QCAR_ROAD_N0_CYC_M * road->speed_m_s);
	r->nrows = qcar_ride_road_rows(m, r->rows);
	/* The quadrature first: it judges every row (qcar_ride_road_classify)
	 * on the modal form it builds, and a defective A fails it there. */
	st = qcar_ride_road_quadrature(m, road, options->coherence, &r->quadrature);
	if (st != QCAR_OK)
		return core_error_set(err, st, st == QCAR_ELAPACK ? "modes" : "quadrature", "%s",
		                      st == QCAR_ELAPACK
		                      ? "A has no modal form (defective, or so nearly that it would "
		                        "keep fewer than 6 digits: a critically damped mode)"
		                      : qcar_strerror(st));
	memcpy(r->why, r->quadrature.why, sizeof r->why);

	for (int i = 0; i < r->nrows; i++)
		r->lyapunov[i] = NAN;
	if (qcar_road_velocity_is_white(road) &&
	    (options->coherence != QCAR_COHERENCE_ISOTROPIC || r->tracks == 1)) {
		if ((st = qcar_ride_road_lyapunov_rows(m, road, options->coherence, r->lyapunov)) !=
		    QCAR_OK)
			return core_error_set(err, st, "lyapunov", "%s", qcar_strerror(st));
		r->has_lyapunov = 1;
	}
	if (options->simulate) {
		if ((st = qcar_ride_road_simulate(m, road, options->coherence, &options->sim,
		                                  &r->simulation, err)) != QCAR_OK)
			return st;
		r->has_simulation = 1;
		if (options->sim.welch && (st = analytic_psd(m, r)) != QCAR_OK)
			return core_error_set(err, st, "psd", "%s", qcar_strerror(st));
	}
	for (int i = 0; i < r->nrows; i++) {
		if (r->why[i] != QCAR_RIDE_FINITE) {
			/* both exact routes say so; a record of finite length does not */
			r->lyapunov[i] = r->has_lyapunov ? INFINITY : NAN;
			r->quadrature.rms[i] = INFINITY;
			r->exact[i] = INFINITY;
			continue;
		}
		r->exact[i] = isfinite(r->lyapunov[i]) ? r->lyapunov[i] : r->quadrature.rms[i];
		if (r->rows[i].kind == QCAR_RIDE_ROW_COMFORT && isfinite(r->exact[i]))
			qcar_comfort_of(r->exact[i], &r->comfort_first[i], &r->comfort_last[i]);
	}
	return QCAR_OK;
}
