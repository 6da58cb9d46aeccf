/* ride_rows.c - the rows of `qcar road` on a ride model: each output,
 * its weighted RMS when it has a weighting, then each [comfort] group's
 * vibration total value; and why a row may have no finite variance. */
#include "road/road_private.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

int qcar_ride_road_rows(const qcar_ride *m, qcar_ride_row *rows)
{
	if (!m || !rows || !m->assembled)
		return -1;
	int n = 0;
	for (int o = 0; o < m->noutput; o++) {
		const qcar_ride_output *out = &m->output[o];
		qcar_ride_row *r = &rows[n++];
		snprintf(r->name, sizeof r->name, "%s", out->name);
		r->unit = qcar_ride_output_unit(m, o);
		r->kind = QCAR_RIDE_ROW_OUTPUT;
		r->output = o;
		r->weight = QCAR_WEIGHT_NONE;
		r->comfort = -1;
		if (out->weight == QCAR_WEIGHT_NONE)
			continue;
		/* NAME_wk: the weighting's name in lower case */
		char w[8];
		const char *wn = qcar_weighting_name(out->weight);
		size_t i = 0;
		for (; wn[i] && i + 1 < sizeof w; i++)
			w[i] = (char)tolower((unsigned char)wn[i]);
		w[i] = '\0';
		r = &rows[n++];
		snprintf(r->name, sizeof r->name, "%s_%s", out->name, w);
		r->unit = qcar_ride_output_unit(m, o);
		r->kind = QCAR_RIDE_ROW_WEIGHTED;
		r->output = o;
		r->weight = out->weight;
		r->comfort = -1;
	}
	for (int g = 0; g < m->ncomfort; g++) {
		qcar_ride_row *r = &rows[n++];
		snprintf(r->name, sizeof r->name, "%s", m->comfort[g].name);
		r->unit = "m/s^2";
		r->kind = QCAR_RIDE_ROW_COMFORT;
		r->output = -1;
		r->weight = QCAR_WEIGHT_NONE;
		r->comfort = g;
	}
	return n;
}

/* The row a comfort group takes of output o: its weighted row, or the
 * output itself when it has no weighting. */
static int comfort_source(const qcar_ride_row *rows, int nrows, int o)
{
	int plain = -1;
	for (int r = 0; r < nrows; r++)
		if (rows[r].output == o) {
			if (rows[r].kind == QCAR_RIDE_ROW_WEIGHTED)
				return r;
			plain = r;
		}
	return plain;
}

void qcar_ride_road_comfort(const qcar_ride *m, const qcar_ride_row *rows, int nrows, double *rms)
{
	if (!m || !rows || !rms)
		return;
	for (int r = 0; r < nrows; r++) {
		if (rows[r].kind != QCAR_RIDE_ROW_COMFORT)
			continue;
		const qcar_ride_comfort *g = &m->comfort[rows[r].comfort];
		double aw[QCAR_RIDE_MAX_OUTPUT], k[QCAR_RIDE_MAX_OUTPUT];
		int nan = 0;
		for (int i = 0; i < g->n; i++) {
			const int s = comfort_source(rows, nrows, g->output[i]);
			aw[i] = s >= 0 ? rms[s] : NAN;
			k[i] = m->output[g->output[i]].factor.value;
			nan |= isnan(aw[i]);
		}
		if (nan || qcar_comfort_total(aw, k, (size_t)g->n, &rms[r]) != QCAR_OK)
			rms[r] = NAN;
	}
}

static const char *const infinite_reasons[] = {
	"", "no damping on a mode", "the road velocity reaches it directly",
	"it follows the road's height, or two tracks' difference, at low frequency"
};

const char *qcar_ride_infinite_reason(qcar_ride_infinite why)
{
	return (int)why >= 0 && why <= QCAR_RIDE_INF_STATIC ? infinite_reasons[why] : NULL;
}

int road_ride_cholesky(const qcar_ride *m, double *l)
{
	const int n = m->ndof;
	for (int i = 0; i < n; i++)
		for (int j = 0; j <= i; j++) {
			double t = m->k[i * n + j];
			for (int p = 0; p < j; p++)
				t -= l[i * n + p] * l[j * n + p];
			if (i == j) {
				if (!(t > 0.0))
					return 0;
				l[i * n + i] = sqrt(t);
			} else {
				l[i * n + j] = t / l[j * n + j];
			}
		}
	return 1;
}

void road_ride_cholesky_solve(int n, const double *l, double *x)
{
	for (int i = 0; i < n; i++) {
		double t = x[i];
		for (int p = 0; p < i; p++)
			t -= l[i * n + p] * x[p];
		x[i] = t / l[i * n + i];
	}
	for (int i = n - 1; i >= 0; i--) {
		double t = x[i];
		for (int p = i + 1; p < n; p++)
			t -= l[p * n + i] * x[p];
		x[i] = t / l[i * n + i];
	}
}

/* q0 = K^-1 K_r and q1 = K^-1 (C_r - C q0): the DOFs' response to the road
 * at contact c to first order in s, q(s) = q0 + s q1 + ..., column c of
 * each (ndof x ncontact, column-major).  From the statics alone, with no
 * eigenvectors: exact to rounding however stiff a mode is.  K factored
 * once for the 2 ncontact solves. */
int road_ride_taylor(const qcar_ride *m, double *q0, double *q1)
{
	const int n = m->ndof, nc = m->ncontact;
	double l[QCAR_RIDE_MAX_DOF * QCAR_RIDE_MAX_DOF];
	if (!road_ride_cholesky(m, l))
		return 0;
	for (int c = 0; c < nc; c++) {
		double *x0 = q0 + c * n, *x1 = q1 + c * n;
		for (int i = 0; i < n; i++)
			x0[i] = m->kr[i * nc + c];
		road_ride_cholesky_solve(n, l, x0);
		for (int i = 0; i < n; i++) {
			double s = m->cr[i * nc + c];
			for (int j = 0; j < n; j++)
				s -= m->c[i * n + j] * x0[j];
			x1[i] = s;
		}
		road_ride_cholesky_solve(n, l, x1);
	}
	return 1;
}

void road_ride_output_taylor(const qcar_ride *m, const double *q0, const double *q1, int o,
                             double *y0, double *y1, double *s0, double *s1)
{
	const qcar_ride_output *out = &m->output[o];
	const int n = m->ndof;
	for (int c = 0; c < m->ncontact; c++) {
		const double *x0 = q0 + c * n, *x1 = q1 + c * n;
		double a = out->dr[c], b = out->dv[c];
		double ma = fabs(a), mb = fabs(b);
		for (int i = 0; i < n; i++) {
			a += out->cq[i] * x0[i];
			b += out->cq[i] * x1[i] + out->cv[i] * x0[i];
			ma += fabs(out->cq[i] * x0[i]);
			mb += fabs(out->cq[i] * x1[i]) + fabs(out->cv[i] * x0[i]);
		}
		y0[c] = a, y1[c] = b;
		if (s0)
			s0[c] = ma;
		if (s1)
			s1[c] = mb;
	}
}
