/* ride_road.c - the random road on any ride model: the exact RMS of its
 * outputs by the Lyapunov route with the contacts' delays, in the modal
 * form of A (doc/theory-models.md, "Random road"). */
#include "road/road_private.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { MAXC = QCAR_RIDE_MAX_CONTACT, MAXS = QCAR_RIDE_MAX_STATE };

/* A static gain below this many eps of the output's own scale is taken
 * as the zero the model's statics make it: a car lifted whole, or pitched
 * whole, deflects nothing, which rounding leaves at 1e-16. */
#define STATIC_GAIN_EPS 1e4

static const char *const coherence_names[] = { "isotropic", "independent", "identical" };

const char *qcar_coherence_name(qcar_coherence c)
{
	return (int)c >= 0 && c <= QCAR_COHERENCE_IDENTICAL ? coherence_names[c] : NULL;
}

qcar_status qcar_coherence_from_name(const char *name, qcar_coherence *c)
{
	if (!name || !c)
		return QCAR_EINVAL;
	for (int i = 0; i <= QCAR_COHERENCE_IDENTICAL; i++)
		if (strcmp(name, coherence_names[i]) == 0) {
			*c = (qcar_coherence)i;
			return QCAR_OK;
		}
	return QCAR_EINVAL;
}

/* Whether contacts i and j see one profile: the same track, or any two
 * tracks when they are identical. */
static int coherent(const qcar_ride *m, int i, int j, qcar_coherence coh)
{
	return coh == QCAR_COHERENCE_IDENTICAL || m->contact[i].track == m->contact[j].track;
}

/* The impulse response of one row from each contact's road velocity:
 * g_c(t) = sum_k r[k + c * n] e^{mu_k t} + step[c], the poles of the model
 * (and of a weighting) in partial fractions, the step the residue at
 * s = 0 (the static gain H(0), the road's height passed on). */
typedef struct modal_row {
	int n;
	double complex mu[MAXS + QCAR_WEIGHT_MAX_NSTATE];
	double complex r[(MAXS + QCAR_WEIGHT_MAX_NSTATE) * MAXC];
	double step[MAXC];
	double scale;              /* what the step is judged against */
	int feedthrough;           /* r' itself in the output: white */
} modal_row;

/* The state-space parts the rows share: poles, sc V and V^-1 A^-1 B
 * (the modal input of each contact's road velocity). */
typedef struct modal_model {
	int ns, nc;
	const double complex *lambda, *cv, *wb;
	double complex *beta;
	double q0[QCAR_RIDE_MAX_DOF * MAXC], q1[QCAR_RIDE_MAX_DOF * MAXC];   /* road_ride_taylor */
} modal_model;

/* Output o unweighted: residues cv_k beta_kc at lambda_k, and the step,
 * the static gain H(0) (sd - sc A^-1 B in the state space, taken from the
 * statics, where a stiff mode cannot blur a zero). */
static void output_row(const qcar_ride *m, const modal_model *mm, int o, modal_row *row)
{
	const qcar_ride_output *out = &m->output[o];
	const int ns = mm->ns, nc = mm->nc;
	row->n = ns;
	row->scale = 0.0;
	row->feedthrough = 0;
	for (int k = 0; k < ns; k++)
		row->mu[k] = mm->lambda[k];
	double y1[MAXC], s0[MAXC];
	road_ride_output_taylor(m, mm->q0, mm->q1, o, row->step, y1, s0, NULL);
	for (int c = 0; c < nc; c++) {
		for (int k = 0; k < ns; k++)
			row->r[k + c * row->n] = core_cmul(mm->cv[o * ns + k], mm->beta[k + c * ns]);
		row->scale = fmax(row->scale, s0[c]);
		row->feedthrough |= out->se[c] != 0.0;
	}
}

/* Output o through weighting w: W(s) F_c(s), F_c(s) = H_c(s) / s the
 * unweighted response to the road velocity, in partial fractions: at
 * lambda_k the residue W(lambda_k) times F's, at a pole p of W its
 * residue times F_c(p); W(0) = 0 (every weighting opens with the
 * high-pass s^2 / (s^2 + ...)), so no step.  0 when a pole of W lies so
 * near one of the model's that the fractions lose the digits. */
static int weighted_row(const qcar_ride *m, const modal_model *mm, int o, qcar_weighting w,
                        modal_row *row)
{
	const qcar_ride_output *out = &m->output[o];
	const int ns = mm->ns, nc = mm->nc;
	double complex p[QCAR_WEIGHT_MAX_NSTATE], res[QCAR_WEIGHT_MAX_NSTATE];
	const int nw = road_weight_poles(w, p, res);
	if (nw < 0)
		return 0;
	modal_row plain;
	output_row(m, mm, o, &plain);
	const int n = ns + nw;
	row->n = n;
	row->scale = 0.0;
	row->feedthrough = 0;
	for (int k = 0; k < ns; k++)
		row->mu[k] = mm->lambda[k];
	for (int i = 0; i < nw; i++)
		row->mu[ns + i] = p[i];
	for (int k = 0; k < ns; k++) {
		double complex wl = 0.0;
		for (int i = 0; i < nw; i++) {
			if (cabs(mm->lambda[k] - p[i]) < 1e-6 * cabs(p[i]))
				return 0;
			wl += res[i] / (mm->lambda[k] - p[i]);
		}
		for (int c = 0; c < nc; c++)
			row->r[k + c * n] = wl * plain.r[k + c * ns];
	}
	for (int i = 0; i < nw; i++)
		for (int c = 0; c < nc; c++) {
			/* F_c(p) = sum_k r_k / (p - lambda_k) + step / p + se */
			double complex f = plain.step[c] / p[i] + out->se[c];
			for (int k = 0; k < ns; k++)
				f += plain.r[k + c * ns] / (p[i] - mm->lambda[k]);
			row->r[ns + i + c * n] = res[i] * f;
		}
	for (int c = 0; c < nc; c++)
		row->step[c] = 0.0;
	return 1;
}

double road_ride_static_gains(const qcar_ride *m, const double *step, const double *tau,
                              qcar_coherence coh, double scale)
{
	const int nc = m->ncontact;
	const double zero = STATIC_GAIN_EPS * DBL_EPSILON * scale;
	int uncancelled = 0, across_delays = 0;
	for (int c = 0; c < nc; c++) {
		/* The sum over the contacts coherent with c must vanish, or the
		 * random walk of the road shows in y; over those that also meet
		 * the road at c's instant it must vanish too, or y holds road
		 * increments across a delay, which this route does not carry. */
		double sum = 0.0, now = 0.0;
		for (int d = 0; d < nc; d++)
			if (coherent(m, c, d, coh)) {
				sum += step[d];
				if (tau[d] == tau[c])
					now += step[d];
			}
		uncancelled |= fabs(sum) > zero;
		across_delays |= fabs(now) > zero;
	}
	if (uncancelled)
		return INFINITY;
	return across_delays ? NAN : 0.0;
}

/* Var y = sum over coherent pairs i, j of
 *   sum_kl r_ki e^{mu_k (tau_j - tau_i)} r_lj (-W) / (mu_k + mu_l)
 * with i and j swapped when tau_i > tau_j (the pair's term is real and
 * symmetric in the swap).  INFINITY, NAN or the RMS. */
static double row_rms(const qcar_ride *m, const modal_row *row, const double *tau,
                      qcar_coherence coh, double w)
{
	const int nc = m->ncontact, n = row->n;
	if (row->feedthrough)
		return INFINITY;
	const double decided = road_ride_static_gains(m, row->step, tau, coh, row->scale);
	if (decided != 0.0)
		return decided;
	double var = 0.0;
	for (int i = 0; i < nc; i++)
		for (int j = 0; j < nc; j++) {
			if (!coherent(m, i, j, coh))
				continue;
			int first = tau[i] <= tau[j] ? i : j, second = first == i ? j : i;
			const double delta = tau[second] - tau[first];
			double complex t = 0.0;
			for (int k = 0; k < n; k++) {
				double complex ek = row->r[k + first * n];
				if (delta > 0.0)
					ek = core_cmul(ek, cexp(row->mu[k] * delta));
				for (int l = 0; l < n; l++) {
					double complex el = row->r[l + second * n];
					t += core_cmul(core_cmul(ek, el), core_cinv(row->mu[k] + row->mu[l]));
				}
			}
			var -= w * creal(t);
		}
	return var >= 0.0 ? sqrt(var) : NAN;
}

/* rms[] of every row (rows NULL: of every unweighted output, rms[o]). */
static qcar_status lyapunov(const qcar_ride *m, const qcar_road *road, qcar_coherence coh,
                            const qcar_ride_row *rows, int nrows, double *rms)
{
	if (!m || !road || !rms || !m->assembled || m->ncontact < 1 ||
	    (int)coh < 0 || coh > QCAR_COHERENCE_IDENTICAL)
		return QCAR_EINVAL;
	if (qcar_road_check(road, NULL) != QCAR_OK || !qcar_road_velocity_is_white(road))
		return QCAR_EINVAL;
	const int ns = m->nstate, nc = m->ncontact;
	const int n = rows ? nrows : m->noutput;
	for (int r = 0; r < n; r++)
		rms[r] = NAN;
	/* The isotropic surface's cross-spectrum is not rational in f: only
	 * a model on one track is this route's then. */
	for (int c = 1; c < nc; c++)
		if (coh == QCAR_COHERENCE_ISOTROPIC && m->contact[c].track != m->contact[0].track)
			return QCAR_OK;
	double tau[MAXC];
	qcar_status st = qcar_ride_delays(m, road->speed_m_s, tau);
	if (st != QCAR_OK)
		return st;
	/* The road velocity's two-sided intensity: half its one-sided PSD. */
	const double w = 0.5 * qcar_road_psd_velocity(road, QCAR_ROAD_N0_CYC_M * road->speed_m_s);

	qcar_ride_freq *fr;
	if ((st = qcar_ride_freq_alloc(m, &fr)) != QCAR_OK)
		return st;
	modal_model *mm = malloc(sizeof *mm);
	modal_row *row = malloc(sizeof *row);
	double complex *beta = malloc(sizeof(double complex) * (size_t)(ns * nc));
	if (!mm || !row || !beta) {
		free(mm);
		free(row);
		free(beta);
		qcar_ride_freq_free(fr);
		return QCAR_ENOMEM;
	}
	mm->ns = ns, mm->nc = nc, mm->beta = beta;
	qcar_ride_freq_modal(fr, &mm->lambda, &mm->cv, &mm->wb);
	road_ride_taylor(m, mm->q0, mm->q1);   /* K is regular: assemble refuses a floating DOF */
	/* V^-1 A^-1 B = Lambda^-1 V^-1 B */
	for (int c = 0; c < nc; c++)
		for (int k = 0; k < ns; k++)
			mm->beta[k + c * ns] = core_cmul(mm->wb[k + c * ns], core_cinv(mm->lambda[k]));

	for (int r = 0; r < n; r++) {
		const int o = rows ? rows[r].output : r;
		const qcar_ride_row_kind kind = rows ? rows[r].kind : QCAR_RIDE_ROW_OUTPUT;
		if (kind == QCAR_RIDE_ROW_COMFORT || (!rows && m->output[o].weight != QCAR_WEIGHT_NONE))
			continue;
		if (kind == QCAR_RIDE_ROW_WEIGHTED) {
			if (weighted_row(m, mm, o, rows[r].weight, row))
				rms[r] = row_rms(m, row, tau, coh, w);
		} else {
			output_row(m, mm, o, row);
			rms[r] = row_rms(m, row, tau, coh, w);
		}
	}
	if (rows)
		qcar_ride_road_comfort(m, rows, nrows, rms);
	free(row);
	free(beta);
	free(mm);
	qcar_ride_freq_free(fr);
	return QCAR_OK;
}

qcar_status qcar_ride_road_lyapunov(const qcar_ride *m, const qcar_road *road,
                                    qcar_coherence coh, double *rms)
{
	return lyapunov(m, road, coh, NULL, 0, rms);
}

qcar_status qcar_ride_road_lyapunov_rows(const qcar_ride *m, const qcar_road *road,
                                         qcar_coherence coh, double *rms)
{
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	if (n < 0)
		return QCAR_EINVAL;
	return lyapunov(m, road, coh, rows, n, rms);
}
