/* ride_quad.c - the random road on any ride model by quadrature: each
 * row's variance as the integral of its PSD, every contact at its delay
 * and the tracks as coherent as asked; why a row's variance is infinite;
 * the PSDs themselves (doc/theory-road.md, section 10). */
#include "road/road_private.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum {
	MAXC = QCAR_RIDE_MAX_CONTACT, MAXS = QCAR_RIDE_MAX_STATE, MAXO = QCAR_RIDE_MAX_OUTPUT,
	MAXR = QCAR_RIDE_ROAD_MAX_ROWS, MAXPAIR = MAXC * (MAXC - 1) / 2
};

/* A static gain, a residue or a sum of direct terms below this many eps
 * of its own scale is the zero the model's statics make it (as
 * qcar_ride_road_lyapunov judges the static gains: a car lifted whole
 * deflects nothing, which rounding leaves at 1e-16). */
#define RIDE_ZERO_EPS 1e4
/* A pole whose real part is below this many eps of the largest entry of
 * A, times the state count, is undamped: what dgeev leaves of a real part
 * that is 0 (C = 0). */
#define RIDE_UNDAMPED_EPS 1e4
/* The low tail starts at RIDE_QUAD_LOW_DELTA of the slowest scale of the
 * PSDs (poles, weighting corners, the coherence's v / (2 pi dy), 1 / (2
 * pi tau)), the high one at the fastest over RIDE_QUAD_HIGH_DELTA.  The
 * high end is nearer: the modal sum of an output that falls as f^-d
 * rounds to eps (f / |p|)^(d - 1) of itself. */
#define RIDE_QUAD_LOW_DELTA 1e-8
#define RIDE_QUAD_HIGH_DELTA 1e-5
/* The rays of the delayed cross terms start where every pole lies at
 * least RIDE_QUAD_RAY_DIST / (2 pi dtau) Hz away (doc/theory-road.md):
 * Gauss-Laguerre of 20 nodes is then exact to rounding. */
#define RIDE_QUAD_RAY_DIST 12.0
/* A pole higher above the real axis than this, in the ray's units s = 2
 * pi dtau Im z, is past the Laguerre nodes (the last at 66.5): it does not
 * constrain the start. */
#define RIDE_QUAD_RAY_HEIGHT 80.0
/* The rays start where a = 2 pi n dy of the isotropic pairs is at least
 * this (road_coherence_iso_large holds there). */
#define RIDE_QUAD_ISO_RAY_A 14.0
/* Above a = this, the isotropic coherence is below 1e-18: 0. */
#define RIDE_QUAD_ISO_A_MAX 46.0
/* A row whose variance is below this fraction of its incoherent sum (the
 * variance each contact alone would give, summed) is judged against that
 * fraction: a roll on identical tracks is zero to rounding. */
#define RIDE_QUAD_SCALE_FLOOR 1e-3
/* Frequencies a decade at which the modal form is held against the
 * closed form (modal_error). */
#define RIDE_QUAD_MODAL_PER_DECADE 16
/* The most intervals the adaptive rule may hold. */
#define RIDE_QUAD_MAX_INTERVALS 16384

/* Gauss-Laguerre nodes and weights, 10 and 20 points (int_0^inf e^-s
 * f(s) ds; computed with mpmath from the roots of L_n). */
static const double lag10_x[10] = {
	0.13779347054049243083, 0.72945454950317049816, 1.8083429017403160482,
	3.4014336978548995145,  5.5524961400638036324,  8.3301527467644967002,
	11.843785837900065565,  16.2792578313781021,    21.996585811980761951,
	29.92069701227389156
};
static const double lag10_w[10] = {
	0.30844111576502014155,  0.40111992915527355152,  0.21806828761180942159,
	0.062087456098677747393, 0.0095015169751811005538, 0.00075300838858753877546,
	0.000028259233495995655674, 4.2493139849626863726e-7, 1.8395648239796307809e-9,
	9.9118272196090085584e-13
};
static const double lag20_x[20] = {
	0.070539889691988753367, 0.37212681800161144379, 0.91658210248327356467,
	1.7073065310283438807,   2.7491992553094321296,  4.0489253138508869224,
	5.6151749708616165141,   7.4590174536710633098,  9.5943928695810967725,
	12.03880254696431631,    14.814293442630739979,  17.948895520519376017,
	21.478788240285010976,   25.451702793186905504,  29.932554631700612007,
	35.013434240479000006,   40.833057056728571062,  47.61999404734650214,
	55.810795750063898891,   66.524416525615753819
};
static const double lag20_w[20] = {
	0.16874680185111386215,   0.29125436200606828172,   0.26668610286700128855,
	0.16600245326950684003,   0.07482606466879237054,   0.024964417309283221073,
	0.0062025508445722368474, 0.001144962386476908242,  0.00015574177302781197478,
	0.000015401440865224915689, 1.0864863665179823515e-6, 5.3301209095567147509e-8,
	1.7579811790505820036e-9, 3.7255024025123208726e-11, 4.7675292515781905245e-13,
	3.3728442433624384124e-15, 1.155014339500398831e-17, 1.5395221405823435535e-20,
	5.2864427255691578288e-24, 1.6564566124990232959e-28
};

/* ---- the contacts: profiles, clusters, pairs ---- */

/* What the contacts share, for one coherence.  A profile is a set of
 * contacts that see one road profile (one track; every track when they
 * are identical; tracks at the same y on an isotropic surface); a cluster
 * the contacts of one profile at one delay.  Pairs across profiles are
 * coherent only on an isotropic surface, by qcar_road_coherence. */
typedef struct contacts {
	int nc;
	double tau[MAXC];
	int profile[MAXC], nprofile;
	int cluster[MAXC], ncluster;
	int iso_i[MAXPAIR], iso_j[MAXPAIR], iso_dy[MAXPAIR], niso;
	double dy[MAXPAIR];
	int ndy;
} contacts;

static int find(int *parent, int i)
{
	while (parent[i] != i)
		i = parent[i] = parent[parent[i]];
	return i;
}

static qcar_status contacts_of(const qcar_ride *m, double speed, qcar_coherence coh,
                               contacts *k)
{
	const int nc = m->ncontact;
	k->nc = nc;
	qcar_status st = qcar_ride_delays(m, speed, k->tau);
	if (st != QCAR_OK)
		return st;
	int parent[MAXC];
	for (int c = 0; c < nc; c++)
		parent[c] = c;
	for (int i = 0; i < nc; i++)
		for (int j = i + 1; j < nc; j++) {
			const double dy = fabs(m->contact[i].y.value - m->contact[j].y.value);
			if (coh == QCAR_COHERENCE_IDENTICAL || m->contact[i].track == m->contact[j].track ||
			    (coh == QCAR_COHERENCE_ISOTROPIC && dy == 0.0))
				parent[find(parent, j)] = find(parent, i);
		}
	int id[MAXC];
	k->nprofile = 0;
	for (int c = 0; c < nc; c++)
		id[c] = -1;
	for (int c = 0; c < nc; c++) {
		const int r = find(parent, c);
		if (id[r] < 0)
			id[r] = k->nprofile++;
		k->profile[c] = id[r];
	}
	/* clusters: one profile, one delay */
	k->ncluster = 0;
	for (int c = 0; c < nc; c++) {
		k->cluster[c] = -1;
		for (int d = 0; d < c; d++)
			if (k->profile[d] == k->profile[c] && k->tau[d] == k->tau[c]) {
				k->cluster[c] = k->cluster[d];
				break;
			}
		if (k->cluster[c] < 0)
			k->cluster[c] = k->ncluster++;
	}
	k->niso = k->ndy = 0;
	if (coh == QCAR_COHERENCE_ISOTROPIC)
		for (int i = 0; i < nc; i++)
			for (int j = i + 1; j < nc; j++) {
				if (k->profile[i] == k->profile[j])
					continue;
				const double dy = fabs(m->contact[i].y.value - m->contact[j].y.value);
				int d = 0;
				while (d < k->ndy && k->dy[d] != dy)
					d++;
				if (d == k->ndy)
					k->dy[k->ndy++] = dy;
				k->iso_i[k->niso] = i, k->iso_j[k->niso] = j, k->iso_dy[k->niso++] = d;
			}
	return QCAR_OK;
}

/* ---- why a variance is infinite ---- */

/* The poles that are undamped: |Re lambda| at rounding level. */
static void undamped_poles(const qcar_ride *m, const double complex *lambda, int *undamped)
{
	const int ns = m->nstate;
	double amax = 0.0;
	for (int i = 0; i < ns * ns; i++)
		amax = fmax(amax, fabs(m->a[i]));
	const double zero = RIDE_UNDAMPED_EPS * DBL_EPSILON * amax * ns;
	for (int k = 0; k < ns; k++)
		undamped[k] = fabs(creal(lambda[k])) <= zero;
}

/* why[r] for rows[0 .. nrows-1] (doc/theory-road.md, section 10). */
static void classify_rows(const qcar_ride *m, const qcar_road *road, qcar_coherence coh,
                          const qcar_ride_freq *fr, const contacts *k, const qcar_ride_row *rows,
                          int nrows, qcar_ride_infinite *why)
{
	const int ns = m->nstate, nc = m->ncontact;
	const double complex *lambda, *cv, *wb;
	qcar_ride_freq_modal(fr, &lambda, &cv, &wb);
	int undamped[MAXS];
	undamped_poles(m, lambda, undamped);
	const double v = road->speed_m_s, w = road->waviness;
	const double f_lo = v * road->band_lo_cyc_m, f_hi = v * road->band_hi_cyc_m;
	qcar_ride_infinite out_why[MAXO];
	double q0[QCAR_RIDE_MAX_DOF * MAXC], q1[QCAR_RIDE_MAX_DOF * MAXC];
	road_ride_taylor(m, q0, q1);   /* K is regular: assemble refuses a floating DOF */
	for (int o = 0; o < m->noutput; o++) {
		const qcar_ride_output *out = &m->output[o];
		qcar_ride_infinite y = QCAR_RIDE_FINITE;
		/* an undamped pole in the band that the output sees */
		double rmax = 0.0;
		for (int j = 0; j < ns; j++)
			for (int c = 0; c < nc; c++)
				rmax = fmax(rmax, cabs(core_cmul(cv[o * ns + j], wb[j + c * ns])));
		for (int j = 0; j < ns && y == QCAR_RIDE_FINITE; j++) {
			const double fj = fabs(cimag(lambda[j])) / CORE_TWO_PI;
			if (!undamped[j] || fj < f_lo || fj > f_hi)
				continue;
			for (int c = 0; c < nc; c++)
				if (cabs(core_cmul(cv[o * ns + j], wb[j + c * ns])) >
				    RIDE_ZERO_EPS * DBL_EPSILON * rmax)
					y = QCAR_RIDE_INF_UNDAMPED;
		}
		/* r' itself in the output, not cancelled within a cluster: the
		 * PSD goes as f^(2 - w) at high frequency */
		if (y == QCAR_RIDE_FINITE && isinf(f_hi) && w <= 3.0)
			for (int cl = 0; cl < k->ncluster; cl++) {
				double sum = 0.0, mag = 0.0;
				for (int c = 0; c < nc; c++)
					if (k->cluster[c] == cl)
						sum += out->se[c], mag += fabs(out->se[c]);
				if (fabs(sum) > RIDE_ZERO_EPS * DBL_EPSILON * mag)
					y = QCAR_RIDE_INF_FEEDTHROUGH;
			}
		/* the low-frequency power law: with y0, y1 the first two Taylor
		 * coefficients of each contact's H, each group's Z0 = sum y0 and
		 * Z1 = sum (y1 - tau y0) (its response to one profile is Z0 + s Z1
		 * + ...), and on an isotropic surface the warp between profiles,
		 * whose PSD goes as f^min(w, 2) G (doc/theory-road.md) */
		if (y == QCAR_RIDE_FINITE && f_lo == 0.0) {
			/* from the statics: a stiff mode's eigenvectors would blur
			 * the zeros */
			double y0[MAXC], y1[MAXC], m0[MAXC], m1[MAXC], s0 = 0.0, s1 = 0.0;
			road_ride_output_taylor(m, q0, q1, o, y0, y1, m0, m1);
			for (int c = 0; c < nc; c++) {
				s0 = fmax(s0, m0[c]);
				s1 = fmax(s1, m1[c] + k->tau[c] * m0[c]);
			}
			int p0 = 0, p2 = 0;
			const int ngroup = coh == QCAR_COHERENCE_INDEPENDENT ? k->nprofile : 1;
			for (int g = 0; g < ngroup; g++) {
				double z0 = 0.0, z1 = 0.0;
				for (int c = 0; c < nc; c++)
					if (ngroup == 1 || k->profile[c] == g)
						z0 += y0[c], z1 += y1[c] - k->tau[c] * y0[c];
				p0 |= fabs(z0) > RIDE_ZERO_EPS * DBL_EPSILON * s0;
				p2 |= fabs(z1) > RIDE_ZERO_EPS * DBL_EPSILON * s1;
			}
			double warp = 0.0, wmag = 0.0;
			for (int p = 0; p < k->niso; p++) {
				const double dy = k->dy[k->iso_dy[p]];
				warp -= dy * dy * y0[k->iso_i[p]] * y0[k->iso_j[p]];
				wmag += dy * dy * fabs(y0[k->iso_i[p]] * y0[k->iso_j[p]]);
			}
			p2 |= fabs(warp) > RIDE_ZERO_EPS * DBL_EPSILON * wmag;
			/* PSD ~ f^(p - w): infinite for p + 1 <= w */
			if ((p0 && w >= 1.0) || (p2 && w >= 3.0))
				y = QCAR_RIDE_INF_STATIC;
		}
		out_why[o] = y;
	}
	for (int r = 0; r < nrows; r++) {
		const qcar_ride_row *row = &rows[r];
		why[r] = QCAR_RIDE_FINITE;
		if (row->kind == QCAR_RIDE_ROW_OUTPUT)
			why[r] = out_why[row->output];
		else if (row->kind == QCAR_RIDE_ROW_WEIGHTED)
			/* W(0) = 0 to second order and W ~ f^-3 at high frequency:
			 * only an undamped pole is left */
			why[r] = out_why[row->output] == QCAR_RIDE_INF_UNDAMPED ? QCAR_RIDE_INF_UNDAMPED
			                                                         : QCAR_RIDE_FINITE;
	}
	for (int r = 0; r < nrows; r++) {
		if (rows[r].kind != QCAR_RIDE_ROW_COMFORT)
			continue;
		const qcar_ride_comfort *g = &m->comfort[rows[r].comfort];
		for (int i = 0; i < g->n && why[r] == QCAR_RIDE_FINITE; i++) {
			/* its source: the weighted row of the output, else the output */
			int src = -1;
			for (int s = 0; s < nrows; s++)
				if (rows[s].output == g->output[i] &&
				    (src < 0 || rows[s].kind == QCAR_RIDE_ROW_WEIGHTED))
					src = s;
			if (src >= 0)
				why[r] = why[src];
		}
	}
}

static int bad_args(const qcar_ride *m, const qcar_road *road, qcar_coherence coh)
{
	return !m || !road || !m->assembled || m->ncontact < 1 || (int)coh < 0 ||
	       coh > QCAR_COHERENCE_IDENTICAL;
}

qcar_status qcar_ride_road_classify(const qcar_ride *m, const qcar_road *road,
                                    qcar_coherence coh, qcar_ride_infinite *why)
{
	if (bad_args(m, road, coh) || !why || qcar_road_check(road, NULL) != QCAR_OK)
		return QCAR_EINVAL;
	contacts k;
	qcar_status st = contacts_of(m, road->speed_m_s, coh, &k);
	if (st != QCAR_OK)
		return st;
	qcar_ride_row rows[MAXR];
	const int nrows = qcar_ride_road_rows(m, rows);
	qcar_ride_freq *fr;
	if ((st = qcar_ride_freq_alloc(m, &fr)) != QCAR_OK)
		return st;
	classify_rows(m, road, coh, fr, &k, rows, nrows, why);
	qcar_ride_freq_free(fr);
	return QCAR_OK;
}

/* ---- the integrand ---- */

/* One quadrature (or PSD) call: the model's modal form, the road, the
 * rows integrated ("live") and the outputs they read. */
typedef struct rq {
	const qcar_ride *m;
	qcar_ride_freq *fr;
	const double complex *lambda;
	double complex *res;      /* [(o nc + c) ns + j]: residue of pole j, output o */
	double *res_abs;          /* |res|, same layout */
	int ns, nc;
	qcar_road road;
	qcar_coherence coh;
	contacts k;
	double nu;                /* w / 2 */
	double g0;                /* G at f = v n0: gd0 / v */
	int nlive, live[MAXR], lslot[MAXR];
	qcar_weighting lw[MAXR];
	int nused, used[MAXO];    /* outputs read, each once */
	int evaluations;
	const double complex *h_given;   /* psd_at's H instead of the modal form's (modal_error) */
} rq;

static void rq_free(rq *q)
{
	free(q->res);
	free(q->res_abs);
	qcar_ride_freq_free(q->fr);
}

/* The modal form and the residues of every output. */
static qcar_status rq_init(rq *q, const qcar_ride *m, const qcar_road *road, qcar_coherence coh)
{
	memset(q, 0, sizeof *q);
	q->m = m, q->road = *road, q->coh = coh;
	q->ns = m->nstate, q->nc = m->ncontact;
	q->nu = 0.5 * road->waviness;
	q->g0 = road->gd0_m3 / road->speed_m_s;
	qcar_status st = contacts_of(m, road->speed_m_s, coh, &q->k);
	if (st != QCAR_OK)
		return st;
	if ((st = qcar_ride_freq_alloc(m, &q->fr)) != QCAR_OK)
		return st;
	const double complex *cv, *wb;
	qcar_ride_freq_modal(q->fr, &q->lambda, &cv, &wb);
	const int no = m->noutput;
	const size_t nres = (size_t)(no > 0 ? no : 1) * (size_t)(q->nc * q->ns);
	q->res = malloc(sizeof(double complex) * nres);
	q->res_abs = malloc(sizeof(double) * nres);
	if (!q->res || !q->res_abs)
		return QCAR_ENOMEM;
	for (int o = 0; o < no; o++)
		for (int c = 0; c < q->nc; c++)
			for (int j = 0; j < q->ns; j++) {
				const int at = (o * q->nc + c) * q->ns + j;
				q->res[at] = core_cmul(cv[o * q->ns + j], wb[j + c * q->ns]);
				q->res_abs[at] = cabs(q->res[at]);
			}
	return QCAR_OK;
}

/* The rows to evaluate: live[r] nonzero. */
static void rq_select(rq *q, const qcar_ride_row *rows, int nrows, const int *live)
{
	int slot[MAXO];
	for (int o = 0; o < MAXO; o++)
		slot[o] = -1;
	q->nlive = q->nused = 0;
	for (int r = 0; r < nrows; r++) {
		if (!live[r])
			continue;
		const int o = rows[r].output;
		if (slot[o] < 0) {
			slot[o] = q->nused;
			q->used[q->nused++] = o;
		}
		q->live[q->nlive] = r;
		q->lslot[q->nlive] = slot[o];
		q->lw[q->nlive++] = rows[r].weight;
	}
}

/* G(f) of the road's power law (inside its band), m^2/Hz. */
static double road_g(const rq *q, double f)
{
	const double x = f / (q->road.speed_m_s * QCAR_ROAD_N0_CYC_M);
	return q->road.waviness == 2.0 ? q->g0 / (x * x) : q->g0 * exp(-q->road.waviness * log(x));
}

enum { PSD_FULL = 0, PSD_UPPER, PSD_COH, PSD_WARP, PSD_MODES };

/* The PSD of each live row at f into y[l], and its incoherent sum (each
 * contact alone, summed) into sc[l] (may be NULL).  PSD_FULL: every pair,
 *     Q = sum over groups |sum_c Y_c|^2 - 2 sum over isotropic pairs (1 - rho) Re(Y_i conj Y_j),
 * Y_c = H_c e^(-j w tau_c), the groups the profiles (independent) or
 * all contacts (identical, isotropic); PSD_UPPER: the clusters and the
 * isotropic pairs at one delay (no delayed cross term: the rays');
 * PSD_COH and PSD_WARP: the two parts of PSD_FULL, the groups' and the
 * isotropic pairs' (the warp), apart for the low tail.  nz (may be
 * NULL): a bound on the rounding of y, from eps times the magnitudes of
 * the terms of each modal sum (a response that vanishes at f = 0 or
 * infinity is their small difference there). */
static void psd_at(rq *q, double f, int mode, double g, double *y, double *sc, double *nz)
{
	const qcar_ride *m = q->m;
	const int nc = q->nc;
	double complex hm[MAXO * MAXC];
	const double complex *h = hm;
	if (q->h_given)
		h = q->h_given;
	else
		qcar_ride_freq_eval(q->fr, f, hm);
	q->evaluations++;
	const double om = CORE_TWO_PI * f;
	double er[MAXC], ei[MAXC];
	for (int c = 0; c < nc; c++) {
		er[c] = cos(om * q->k.tau[c]);
		ei[c] = -sin(om * q->k.tau[c]);
	}
	double one_minus[MAXPAIR], rho[MAXPAIR];
	for (int d = 0; d < q->k.ndy; d++) {
		const double a = om * q->k.dy[d] / q->road.speed_m_s;
		if (a < RIDE_QUAD_ISO_A_MAX) {
			road_coherence_iso(q->nu, a, &rho[d], &one_minus[d]);
		} else {
			rho[d] = 0.0;
			one_minus[d] = 1.0;
		}
	}
	const int ngroup = mode == PSD_UPPER ? q->k.ncluster
	                   : q->coh == QCAR_COHERENCE_INDEPENDENT ? q->k.nprofile : 1;
	const int *gid = mode == PSD_UPPER ? q->k.cluster : q->k.profile;
	double mag[MAXS];
	if (nz)
		for (int j = 0; j < q->ns; j++)
			mag[j] = 1.0 / cabs(CMPLX(-creal(q->lambda[j]), om - cimag(q->lambda[j])));
	double qo[MAXO], so[MAXO], no[MAXO];
	for (int u = 0; u < q->nused; u++) {
		const int o = q->used[u];
		double yr[MAXC], yi[MAXC], gr[MAXC], gi[MAXC], ec[MAXC], ge[MAXC], s = 0.0;
		for (int gg = 0; gg < ngroup; gg++)
			gr[gg] = gi[gg] = ge[gg] = 0.0;
		for (int c = 0; c < nc; c++) {
			const double hr = creal(h[o * nc + c]), hi = cimag(h[o * nc + c]);
			yr[c] = hr * er[c] - hi * ei[c];
			yi[c] = hr * ei[c] + hi * er[c];
			s += yr[c] * yr[c] + yi[c] * yi[c];
			const int gg = ngroup == 1 ? 0 : gid[c];
			gr[gg] += yr[c], gi[gg] += yi[c];
			if (nz) {
				const double *rs = q->res_abs + (o * nc + c) * q->ns;
				double e = fabs(m->output[o].sd[c]) + om * fabs(m->output[o].se[c]);
				for (int j = 0; j < q->ns; j++)
					e += rs[j] * mag[j];
				ec[c] = 4.0 * q->ns * DBL_EPSILON * e;
				ge[gg] += ec[c];
			}
		}
		double sum = 0.0, noise = 0.0;
		for (int gg = 0; gg < ngroup && mode != PSD_WARP; gg++) {
			const double a2 = gr[gg] * gr[gg] + gi[gg] * gi[gg];
			sum += a2;
			noise += 2.0 * sqrt(a2) * ge[gg] + ge[gg] * ge[gg];
		}
		for (int p = 0; p < q->k.niso && mode != PSD_COH; p++) {
			const int i = q->k.iso_i[p], j = q->k.iso_j[p];
			/* PSD_FULL: 1 - rho off the sum over all; PSD_UPPER: rho of
			 * the pairs at one delay (the rays take the others) */
			double c;
			if (mode != PSD_UPPER)
				c = -one_minus[q->k.iso_dy[p]];
			else if (q->k.tau[i] == q->k.tau[j])
				c = rho[q->k.iso_dy[p]];
			else
				continue;
			sum += 2.0 * c * (yr[i] * yr[j] + yi[i] * yi[j]);
			if (nz)
				noise += 2.0 * fabs(c) * (hypot(yr[i], yi[i]) * ec[j] + ec[i] * hypot(yr[j], yi[j]));
		}
		qo[u] = g * sum;
		so[u] = g * s;
		no[u] = g * noise;
	}
	for (int l = 0; l < q->nlive; l++) {
		const double w2 = road_weight_gain2(q->lw[l], om);
		y[l] = qo[q->lslot[l]] * w2;
		if (sc)
			sc[l] = so[q->lslot[l]] * w2;
		if (nz)
			nz[l] = no[q->lslot[l]] * w2;
	}
}

/* ---- quadrature ---- */

/* An interval [a, b] of u = ln f of one region, its Kronrod integrals
 * k[l], |K15 - G7| e[l] and the incoherent sums' Kronrod integrals sc[l]
 * at off * nlive in the arrays of the rule. */
typedef struct span {
	double a, b;
	int mode;
} span;

typedef struct rule {
	rq *q;
	/* row l counts the spans of each mode inside [u_lo, u_hi] */
	double u_lo[PSD_MODES][MAXR], u_hi[PSD_MODES][MAXR];
	int n, cap;
	span *s;
	double *k, *e, *sc, *nz;   /* nz: the rounding of the span's integral */
} rule;

static qcar_status rule_grow(rule *r)
{
	if (r->n < r->cap)
		return QCAR_OK;
	if (r->cap >= RIDE_QUAD_MAX_INTERVALS)
		return QCAR_ENOCONVERGE;
	int cap = r->cap ? 2 * r->cap : 256;
	if (cap > RIDE_QUAD_MAX_INTERVALS)
		cap = RIDE_QUAD_MAX_INTERVALS;
	const size_t nl = (size_t)(r->q->nlive > 0 ? r->q->nlive : 1);
	span *s = realloc(r->s, sizeof *s * (size_t)cap);
	if (!s)
		return QCAR_ENOMEM;
	r->s = s;
	double *arr[4] = { r->k, r->e, r->sc, r->nz };
	for (int i = 0; i < 4; i++) {
		double *p = realloc(arr[i], sizeof(double) * nl * (size_t)cap);
		if (!p)
			return QCAR_ENOMEM;
		arr[i] = p;
		if (i == 0)
			r->k = p;
		else if (i == 1)
			r->e = p;
		else if (i == 2)
			r->sc = p;
		else
			r->nz = p;
	}
	r->cap = cap;
	return QCAR_OK;
}

static void rule_free(rule *r)
{
	free(r->s);
	free(r->k);
	free(r->e);
	free(r->sc);
	free(r->nz);
}

/* K15 and |K15 - G7| of span i (dF = F f du), and the rounding of the
 * integrand at the centre times the span, twice. */
static void gk15(rule *r, int i)
{
	rq *q = r->q;
	const int nl = q->nlive;
	const span *s = &r->s[i];
	const double c = 0.5 * (s->a + s->b), h = 0.5 * (s->b - s->a);
	double kr[MAXR] = { 0 }, ga[MAXR] = { 0 }, ks[MAXR] = { 0 }, y[MAXR], sc[MAXR], nz[MAXR];
	for (int j = 0; j < 8; j++)
		for (int side = j == 7 ? 1 : 0; side < 2; side++) {
			const double u = c + (side ? h : -h) * road_gk15_x[j], f = exp(u);
			psd_at(q, f, s->mode, road_g(q, f), y, sc, j == 7 ? nz : NULL);
			if (j == 7)
				for (int l = 0; l < nl; l++)
					nz[l] *= 4.0 * h * f;
			for (int l = 0; l < nl; l++) {
				const double w = y[l] * f;
				kr[l] += road_gk15_wk[j] * w;
				ks[l] += road_gk15_wk[j] * sc[l] * f;
				if (j % 2 == 1)
					ga[l] += road_gk15_wg[j / 2] * w;
			}
		}
	for (int l = 0; l < nl; l++) {
		/* outside the row's window its tails hold the span */
		const int in = s->a >= r->u_lo[s->mode][l] && s->b <= r->u_hi[s->mode][l];
		r->k[(size_t)i * (size_t)nl + (size_t)l] = in ? h * kr[l] : 0.0;
		r->e[(size_t)i * (size_t)nl + (size_t)l] = in ? fabs(h * (kr[l] - ga[l])) : 0.0;
		r->sc[(size_t)i * (size_t)nl + (size_t)l] = in ? h * ks[l] : 0.0;
		r->nz[(size_t)i * (size_t)nl + (size_t)l] = in ? nz[l] : 0.0;
	}
}

static int cmp_double(const void *a, const void *b)
{
	const double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

typedef struct badness {
	double v;
	int i;
} badness;

static int cmp_badness(const void *a, const void *b)
{
	const double x = ((const badness *)a)->v, y = ((const badness *)b)->v;
	return (x < y) - (x > y);
}

/* Spans of mode between lo and hi (Hz), cut at cuts[0 .. ncut-1] (sorted)
 * and every decade. */
static qcar_status add_region(rule *r, double lo, double hi, int mode, const double *cuts,
                              int ncut)
{
	if (!(lo < hi))
		return QCAR_OK;
	double prev = log(lo);
	const double end = log(hi);
	int i = 0;
	for (;;) {
		/* the next cut: the next listed one, or a decade on */
		while (i < ncut && !(log(cuts[i]) > prev))
			i++;
		double next = prev + log(10.0);
		if (i < ncut && log(cuts[i]) < next)
			next = log(cuts[i]);
		if (next > end)
			next = end;
		qcar_status st = rule_grow(r);
		if (st != QCAR_OK)
			return st;
		r->s[r->n] = (span){ prev, next, mode };
		gk15(r, r->n);
		r->n++;
		prev = next;
		if (!(prev < end))
			break;
	}
	return QCAR_OK;
}

/* The weighting's poles: the largest |Im p| / (2 pi) and the corners. */
static void weight_features(qcar_weighting w, double *fd_max, double *corners, int *ncorner)
{
	qcar_weight_constants k;
	if (qcar_weight_constants_of(w, &k) != QCAR_OK)
		return;
	const double sqrt_half = 0.70710678118654752440;
	const double fq[4][2] = { { k.f1_hz, sqrt_half }, { k.f2_hz, sqrt_half }, { k.f4_hz, k.q4 },
		                      { k.f6_hz, k.q6 } };
	for (int i = 0; i < 4; i++)
		if (isfinite(fq[i][0]))
			*fd_max = fmax(*fd_max, fq[i][0] * sqrt(1.0 - 0.25 / (fq[i][1] * fq[i][1])));
	const double f[6] = { k.f1_hz, k.f2_hz, k.f3_hz, k.f4_hz, k.f5_hz, k.f6_hz };
	for (int i = 0; i < 6; i++)
		if (isfinite(f[i]))
			corners[(*ncorner)++] = f[i];
}

/* H of every used output and contact at the complex s into h[u nc + c]. */
static void modal_at(rq *q, double complex s, double complex *h)
{
	double complex inv[MAXS];
	for (int j = 0; j < q->ns; j++)
		inv[j] = core_cinv(s - q->lambda[j]);
	for (int u = 0; u < q->nused; u++) {
		const qcar_ride_output *out = &q->m->output[q->used[u]];
		for (int c = 0; c < q->nc; c++) {
			const double complex *rs = q->res + (q->used[u] * q->nc + c) * q->ns;
			double complex y = out->sd[c] + core_cmul(s, out->se[c]);
			for (int j = 0; j < q->ns; j++)
				y += core_cmul(rs[j], inv[j]);
			h[u * q->nc + c] = y;
		}
	}
	q->evaluations++;
}

/* A delayed pair of contacts: i meets the road dtau before j; dyi the
 * isotropic coherence's separation (-1: one profile, rho = 1). */
typedef struct dpair {
	int i, j, dyi;
} dpair;

static int delayed_pairs(const rq *q, double dtau, dpair *p)
{
	int n = 0;
	for (int i = 0; i < q->nc; i++)
		for (int j = 0; j < q->nc; j++) {
			if (q->k.tau[j] - q->k.tau[i] != dtau)
				continue;
			int dyi = -1;
			if (q->k.profile[i] != q->k.profile[j]) {
				for (int k = 0; k < q->k.niso; k++)
					if ((q->k.iso_i[k] == i && q->k.iso_j[k] == j) ||
					    (q->k.iso_i[k] == j && q->k.iso_j[k] == i))
						dyi = q->k.iso_dy[k];
				if (dyi < 0)
					continue;   /* independent profiles */
			}
			p[n++] = (dpair){ i, j, dyi };
		}
	return n;
}

/* The isotropic coherence of each separation at the complex z. */
static void rho_at(const rq *q, double complex z, double complex *rho)
{
	for (int d = 0; d < q->k.ndy; d++)
		rho[d] = road_coherence_iso_large(q->nu, CORE_TWO_PI * z * q->k.dy[d] / q->road.speed_m_s);
}

/* sum over the pairs of rho_ij A_i B_j for output u (A, B indexed u nc + c). */
static double complex pair_sum(const rq *q, const dpair *p, int np, int u,
                               const double complex *rho, const double complex *a,
                               const double complex *b)
{
	double complex sum = 0.0;
	for (int k = 0; k < np; k++) {
		double complex t = core_cmul(a[u * q->nc + p[k].i], b[u * q->nc + p[k].j]);
		if (p[k].dyi >= 0)
			t = core_cmul(t, rho[p[k].dyi]);
		sum += t;
	}
	return sum;
}

/* The delayed cross terms above b Hz, 2 Re of
 *     int_b^inf G |W|^2 rho_ij H_i conj(H_j) e^(j 2 pi f dtau) df
 * for every pair (i, j) with tau_j - tau_i = dtau, as the integral
 * along the ray f = b + j t, where the integrand decays as e^(-2 pi
 * dtau t) (Gauss-Laguerre in s = 2 pi dtau t, 20 nodes, |L20 - L10| its
 * error), plus 2 pi j times its residues at the poles it encloses, those
 * of H_i(j 2 pi f) and of W(j 2 pi f) right of b (doc/theory-road.md);
 * into val[l], err[l] (added). */
static void ray(rq *q, double b, double dtau, double *val, double *err)
{
	const int nc = q->nc, nl = q->nlive, ns = q->ns;
	const double kappa = CORE_TWO_PI * dtau;
	const double vn0 = q->road.speed_m_s * QCAR_ROAD_N0_CYC_M;
	dpair pairs[MAXC * MAXC];
	const int np = delayed_pairs(q, dtau, pairs);
	if (np == 0)
		return;
	double complex sum10[MAXR] = { 0 }, sum20[MAXR] = { 0 };
	double complex h1[MAXO * MAXC], h2[MAXO * MAXC];
	for (int rule_n = 0; rule_n < 2; rule_n++) {
		const int n = rule_n ? 20 : 10;
		const double *xs = rule_n ? lag20_x : lag10_x, *ws = rule_n ? lag20_w : lag10_w;
		double complex *sum = rule_n ? sum20 : sum10;
		for (int i = 0; i < n; i++) {
			const double complex z = CMPLX(b, xs[i] / kappa);
			const double complex s1 = CMPLX(-CORE_TWO_PI * cimag(z), CORE_TWO_PI * b);
			const double complex s2 = -s1;
			modal_at(q, s1, h1);
			modal_at(q, s2, h2);
			const double complex g = q->g0 * cexp(-q->road.waviness * clog(z / vn0));
			double complex rho[MAXPAIR];
			rho_at(q, z, rho);
			for (int l = 0; l < nl; l++) {
				double complex f = pair_sum(q, pairs, np, q->lslot[l], rho, h1, h2);
				if (q->lw[l] != QCAR_WEIGHT_NONE)
					f = core_cmul(f, core_cmul(road_weight_eval_s(q->lw[l], s1),
					                           road_weight_eval_s(q->lw[l], s2)));
				sum[l] += ws[i] * core_cmul(g, f);
			}
		}
	}
	/* int_ray = j e^(j kappa b) / kappa int_0^inf F(b + j s / kappa) e^-s ds */
	const double complex pre = CMPLX(-sin(kappa * b), cos(kappa * b)) / kappa;
	double complex res[MAXR] = { 0 };
	/* the poles of H_i(j 2 pi z) at z = lambda / (j 2 pi), right of b:
	 * 2 pi j Res = G W(lambda) W(-lambda) sum_pairs rho r_i H_j(-lambda) e^(j kappa z) */
	for (int k = 0; k < ns; k++) {
		const double complex lam = q->lambda[k];
		if (!(cimag(lam) / CORE_TWO_PI > b))
			continue;
		const double complex z = CMPLX(cimag(lam), -creal(lam)) / CORE_TWO_PI;
		modal_at(q, -lam, h2);
		double complex r1[MAXO * MAXC];
		for (int u = 0; u < q->nused; u++)
			for (int c = 0; c < nc; c++)
				r1[u * nc + c] = q->res[(q->used[u] * nc + c) * ns + k];
		const double complex e = cexp(CMPLX(0.0, kappa) * z);
		const double complex g = q->g0 * cexp(-q->road.waviness * clog(z / vn0));
		double complex rho[MAXPAIR];
		rho_at(q, z, rho);
		for (int l = 0; l < nl; l++) {
			double complex f = pair_sum(q, pairs, np, q->lslot[l], rho, r1, h2);
			if (q->lw[l] != QCAR_WEIGHT_NONE)
				f = core_cmul(f, core_cmul(road_weight_eval_s(q->lw[l], lam),
				                           road_weight_eval_s(q->lw[l], -lam)));
			res[l] += core_cmul(core_cmul(g, e), f);
		}
	}
	/* the poles p of W(j 2 pi z), right of b: 2 pi j Res = G R_p W(-p)
	 * sum_pairs rho H_i(p) H_j(-p) e^(j kappa z) */
	for (int l = 0; l < nl; l++) {
		if (q->lw[l] == QCAR_WEIGHT_NONE)
			continue;
		double complex pole[QCAR_WEIGHT_MAX_NSTATE], rw[QCAR_WEIGHT_MAX_NSTATE];
		const int npole = road_weight_poles(q->lw[l], pole, rw);
		for (int k = 0; k < npole; k++) {
			const double complex p = pole[k];
			if (!(cimag(p) / CORE_TWO_PI > b))
				continue;
			const double complex z = CMPLX(cimag(p), -creal(p)) / CORE_TWO_PI;
			modal_at(q, p, h1);
			modal_at(q, -p, h2);
			const double complex e = cexp(CMPLX(0.0, kappa) * z);
			const double complex g = q->g0 * cexp(-q->road.waviness * clog(z / vn0));
			double complex rho[MAXPAIR];
			rho_at(q, z, rho);
			const double complex f = pair_sum(q, pairs, np, q->lslot[l], rho, h1, h2);
			res[l] += core_cmul(core_cmul(core_cmul(g, e), core_cmul(rw[k],
			                    road_weight_eval_s(q->lw[l], -p))), f);
		}
	}
	for (int l = 0; l < nl; l++) {
		const double complex tail = core_cmul(pre, sum20[l]) + res[l];
		const double v20 = 2.0 * creal(tail);
		const double v10 = 2.0 * creal(core_cmul(pre, sum10[l]) + res[l]);
		val[l] += v20;
		err[l] += fabs(v20 - v10);
	}
}

/* The power-law tails.  Beyond a probe f_end = end0 2^(-dir i) (dir -1
 * below, +1 above, inward up to limit) the PSD is P (f / f_end)^s to
 * within the change of its local log-slope s, and the tail is P f_end /
 * |1 + s|, with the error s' / (1 + s)^2 of it (s' = ds / d ln f, from
 * the next octave) times 4, and the rounding of the three PSDs
 * (doc/theory-road.md).  Row l's tail starts at the probe where that
 * error is smallest; *f_end[l] is that probe (the quadrature covers the
 * rest). */
enum { MAX_PROBE = 64 };

static qcar_status tails(rq *q, double end0, double limit, int dir, int mode, double *val,
                         double *err, double *f_end)
{
	const int nl = q->nlive;
	/* the PSDs and their rounding at the probes, p[i][l] */
	double (*p)[MAXR] = malloc(2 * sizeof *p * MAX_PROBE), (*nz)[MAXR] = p + MAX_PROBE;
	double f[MAX_PROBE];
	if (!p)
		return QCAR_ENOMEM;
	int np = 0;
	for (; np < MAX_PROBE; np++) {
		f[np] = end0 * pow(2.0, -dir * np);
		if (np >= 3 && (dir < 0 ? f[np] > limit : f[np] < limit))
			break;
		psd_at(q, f[np], mode, road_g(q, f[np]), p[np], NULL, nz[np]);
	}
	const double ln2 = log(2.0);
	for (int l = 0; l < nl; l++) {
		/* the probe whose tail has the smallest error */
		double best_t = 0.0, best_e = INFINITY, bound = 0.0;
		f_end[l] = f[0];
		for (int i = 0; i + 2 < np; i++) {
			const double p0 = p[i][l], p1 = p[i + 1][l], p2 = p[i + 2][l];
			bound += fabs(p0) * f[i];
			if (!(p0 > 0.0 && p1 > 0.0 && p2 > 0.0))
				continue;
			/* slopes d ln P / d ln f over the two octaves next to the end */
			const double s1 = dir * log(p0 / p1) / ln2, s2 = dir * log(p1 / p2) / ln2;
			const double ds = dir * (s1 - s2) / ln2;
			const double q1 = dir < 0 ? 1.0 + s1 : -1.0 - s1;
			if (!(q1 > 0.0))
				continue;
			const double rel = nz[i][l] / p0 + nz[i + 1][l] / p1 + nz[i + 2][l] / p2;
			const double t = p0 * f[i] / q1;
			const double e = t * (4.0 * fabs(ds) / (q1 * q1) + 2.0 * fabs(ds) * ln2 / q1 +
			                      rel * (1.0 + 2.0 / (ln2 * q1)) + 64.0 * DBL_EPSILON);
			if (e < best_e)
				best_t = t, best_e = e, f_end[l] = f[i];
		}
		if (!isfinite(best_e)) {
			/* zero to rounding at every probe: a bound, not a law */
			best_t = 0.0;
			best_e = bound;
		}
		val[l] += best_t;
		err[l] += best_e;
	}
	free(p);
	return QCAR_OK;
}

/* sqrt(V) and the bound on |sqrt(V) - sqrt(V_true)| for |V - V_true| <= E. */
static void rms_of(double var, double e, double *rms, double *rms_err)
{
	if (!(var > 0.0)) {
		*rms = 0.0;
		*rms_err = sqrt(fmax(e, 0.0));
		return;
	}
	*rms = sqrt(var);
	if (isinf(var) || isinf(e))
		*rms_err = INFINITY;
	else if (e < 0.5 * var)
		*rms_err = e / (2.0 * sqrt(var - e));   /* >= sqrt(V) - sqrt(V - E) */
	else
		*rms_err = fmax(sqrt(var) - sqrt(fmax(var - e, 0.0)), sqrt(var + e) - sqrt(var));
}

/* What the modal form's own error adds to each live row's variance: the
 * integrand takes H from the modal form, whose eigenvectors a stiff mode
 * (a seat of a gram) leaves less exact than the rounding of its sums
 * (psd_at's nz) says.  The row's PSD with H from the closed form (M s^2 +
 * C s + K)^-1 (K_r + C_r s) instead (one complex LU, no eigenvectors), on
 * RIDE_QUAD_MODAL_PER_DECADE log-spaced frequencies a decade from lo to
 * hi: twice the trapezoid rule in ln f of |PSD_modal - PSD_closed|.  At
 * rounding for a model whose two forms agree; INFINITY when the closed
 * form fails. */
static void modal_error(rq *q, double lo, double hi, double *err)
{
	const int nl = q->nlive;
	for (int l = 0; l < nl; l++)
		err[l] = 0.0;
	if (!(lo > 0.0) || !(hi > lo) || !isfinite(hi))
		return;
	const int n = 1 + (int)ceil(RIDE_QUAD_MODAL_PER_DECADE * log10(hi / lo));
	const double du = log(hi / lo) / (n - 1);
	double complex hc[MAXO * MAXC];
	double ym[MAXR], yc[MAXR];
	for (int i = 0; i < n; i++) {
		const double f = lo * exp(du * i);
		const double wt = (i == 0 || i == n - 1 ? 0.5 : 1.0) * du * f;
		if (qcar_ride_freq_closed(q->m, f, hc) != QCAR_OK) {
			for (int l = 0; l < nl; l++)
				err[l] = INFINITY;
			return;
		}
		const double g = road_g(q, f);
		psd_at(q, f, PSD_FULL, g, ym, NULL, NULL);
		q->h_given = hc;
		psd_at(q, f, PSD_FULL, g, yc, NULL, NULL);
		q->h_given = NULL;
		for (int l = 0; l < nl; l++)
			err[l] += 2.0 * wt * fabs(ym[l] - yc[l]);
	}
}

qcar_status qcar_ride_road_quadrature(const qcar_ride *m, const qcar_road *road,
                                      qcar_coherence coh, qcar_ride_road_quad *out)
{
	if (bad_args(m, road, coh) || !out)
		return QCAR_EINVAL;
	if (qcar_road_check(road, NULL) != QCAR_OK)
		return QCAR_ERANGE;
	qcar_ride_row rows[MAXR];
	const int nrows = qcar_ride_road_rows(m, rows);
	if (nrows < 0)
		return QCAR_EINVAL;
	qcar_ride_road_quad res;
	memset(&res, 0, sizeof res);
	res.nrows = nrows;

	/* the model's modal form once, for the reasons and the integrand */
	rq q;
	qcar_status st = rq_init(&q, m, road, coh);
	if (st != QCAR_OK) {
		rq_free(&q);
		return st;
	}
	classify_rows(m, road, coh, q.fr, &q.k, rows, nrows, res.why);
	int live[MAXR];
	for (int r = 0; r < nrows; r++)
		live[r] = rows[r].kind != QCAR_RIDE_ROW_COMFORT && res.why[r] == QCAR_RIDE_FINITE;
	rq_select(&q, rows, nrows, live);
	const int nl = q.nlive, ns = q.ns;
	const double v = road->speed_m_s;
	const double f_lo = v * road->band_lo_cyc_m, f_hi = v * road->band_hi_cyc_m;

	/* The scales: the poles the rows see, the weightings' corners, the
	 * coherence's v / (2 pi dy), the delays. */
	int undamped[MAXS];
	undamped_poles(m, q.lambda, undamped);
	double r_hz = INFINITY, big_hz = 0.0, fd_max = 0.0, zeta_min = INFINITY;
	int ncorner = 0;
	double corner[6 * MAXR + MAXPAIR];
	for (int j = 0; j < ns; j++) {
		if (undamped[j])
			continue;
		const double fn = cabs(q.lambda[j]) / CORE_TWO_PI;
		r_hz = fmin(r_hz, fn), big_hz = fmax(big_hz, fn);
		fd_max = fmax(fd_max, fabs(cimag(q.lambda[j])) / CORE_TWO_PI);
	}
	int wseen[QCAR_WEIGHT_WF + 1] = { 0 };
	for (int l = 0; l < nl; l++)
		if (q.lw[l] != QCAR_WEIGHT_NONE && !wseen[q.lw[l]]) {
			wseen[q.lw[l]] = 1;
			weight_features(q.lw[l], &fd_max, corner, &ncorner);
		}
	for (int i = 0; i < ncorner; i++)
		r_hz = fmin(r_hz, corner[i]), big_hz = fmax(big_hz, corner[i]);
	for (int d = 0; d < q.k.ndy; d++) {
		corner[ncorner++] = v / (CORE_TWO_PI * q.k.dy[d]);
		r_hz = fmin(r_hz, corner[ncorner - 1]);
	}
	/* the delayed pairs: the largest delay sets the oscillation's period,
	 * the smallest how far from every pole the rays must pass */
	double dtau_max = 0.0, dtau_min = INFINITY, dy_min = INFINITY;
	for (int i = 0; i < q.nc; i++)
		for (int j = 0; j < q.nc; j++) {
			const double dt = q.k.tau[j] - q.k.tau[i];
			if (!(dt > 0.0))
				continue;
			const int same = q.k.profile[i] == q.k.profile[j];
			if (same || coh == QCAR_COHERENCE_ISOTROPIC) {
				dtau_max = fmax(dtau_max, dt);
				dtau_min = fmin(dtau_min, dt);
			}
			if (!same && coh == QCAR_COHERENCE_ISOTROPIC)
				dy_min = fmin(dy_min, fabs(m->contact[i].y.value - m->contact[j].y.value));
		}
	if (dtau_max > 0.0)
		r_hz = fmin(r_hz, 1.0 / (CORE_TWO_PI * dtau_max));
	/* Where the rays start: RIDE_QUAD_RAY_DIST / (2 pi dtau) from 0 and
	 * from the frequency of every pole (the model's, the weightings') near
	 * enough to the real axis to matter, those right of it enclosed (their
	 * residues); where the isotropic coherence's asymptotic series holds;
	 * not below the band. */
	double f_c = INFINITY;
	if (isfinite(dtau_min)) {
		const double kappa = CORE_TWO_PI * dtau_min, dmin = RIDE_QUAD_RAY_DIST / kappa;
		double fz[MAXS + 5 * QCAR_WEIGHT_MAX_NSTATE];
		int nz = 0;
		for (int j = 0; j < ns; j++)
			if (cimag(q.lambda[j]) > 0.0 && -creal(q.lambda[j]) / CORE_TWO_PI * kappa <
			                                    RIDE_QUAD_RAY_HEIGHT)
				fz[nz++] = cimag(q.lambda[j]) / CORE_TWO_PI;
		for (int w = QCAR_WEIGHT_WK; w <= QCAR_WEIGHT_WF; w++) {
			if (!wseen[w])
				continue;
			double complex pole[QCAR_WEIGHT_MAX_NSTATE], rw[QCAR_WEIGHT_MAX_NSTATE];
			const int npole = road_weight_poles((qcar_weighting)w, pole, rw);
			for (int k = 0; k < npole; k++)
				if (cimag(pole[k]) > 0.0 &&
				    -creal(pole[k]) / CORE_TWO_PI * kappa < RIDE_QUAD_RAY_HEIGHT)
					fz[nz++] = cimag(pole[k]) / CORE_TWO_PI;
		}
		qsort(fz, (size_t)nz, sizeof fz[0], cmp_double);
		f_c = fmax(dmin, f_lo);
		if (isfinite(dy_min))
			f_c = fmax(f_c, RIDE_QUAD_ISO_RAY_A * v / (CORE_TWO_PI * dy_min));
		for (int k = 0; k < nz; k++)
			if (fabs(fz[k] - f_c) < dmin)
				f_c = fz[k] + dmin;
	}
	if (!isfinite(r_hz))
		r_hz = 1.0;
	big_hz = fmax(big_hz, 1.0);
	const double f_a = RIDE_QUAD_LOW_DELTA * r_hz;
	double f_b = big_hz / RIDE_QUAD_HIGH_DELTA;
	if (isfinite(f_c))
		f_b = fmax(f_b, 4.0 * f_c);

	/* the cuts: each pole the rows see (and around a lightly damped one),
	 * the corners, the oscillation every half period below f_c */
	const double main_lo = fmax(f_lo, f_a), main_hi = fmin(f_hi, isfinite(f_c) ? f_c : f_b);
	const double up_lo = fmax(f_lo, f_c), up_hi = fmin(f_hi, f_b);
	size_t nlin = 0;
	if (dtau_max > 0.0 && main_hi > 0.5 / dtau_max)
		nlin = (size_t)(main_hi * 2.0 * dtau_max) + 1;
	if (nlin > RIDE_QUAD_MAX_INTERVALS) {
		/* more half periods than intervals: no estimate at all */
		for (int row = 0; row < nrows; row++) {
			const int inf = res.why[row] != QCAR_RIDE_FINITE;
			res.rms[row] = inf ? INFINITY : NAN;
			res.rms_err[row] = inf ? 0.0 : INFINITY;
		}
		*out = res;
		rq_free(&q);
		return QCAR_ENOCONVERGE;
	}
	/* the tails first: where each row's starts is a cut */
	rule r = { .q = &q };
	double tail[MAXR] = { 0 }, tail_err[MAXR] = { 0 }, t_lo[MAXR], t_hi[MAXR], t_w[MAXR];
	for (int l = 0; l < nl; l++) {
		for (int md = 0; md < PSD_MODES; md++)
			r.u_lo[md][l] = -INFINITY, r.u_hi[md][l] = INFINITY;
		t_lo[l] = t_hi[l] = t_w[l] = NAN;
	}
	const int upper_mode = isfinite(f_c) ? PSD_UPPER : PSD_FULL;
	/* On an isotropic surface the low end is two laws: the groups' (the
	 * car lifted whole), a power, and the warp's, G (1 - rho) ~ f^(min(w,
	 * 2) - w) (with ln(1/f) at w = 2), which rounding does not touch: the
	 * first's tail starts where its rounding allows, the second is
	 * integrated down to f_a (its own tail below). */
	const int warp = q.k.niso > 0;
	if (f_lo < f_a && main_lo < main_hi) {
		st = tails(&q, f_a, main_hi / 8.0, -1, warp ? PSD_COH : PSD_FULL, tail, tail_err, t_lo);
		if (st == QCAR_OK && warp)
			st = tails(&q, f_a, 4.0 * f_a, -1, PSD_WARP, tail, tail_err, t_w);
	}
	if (st == QCAR_OK && f_hi > f_b)
		st = tails(&q, f_b, 8.0 * (isfinite(f_c) ? up_lo : main_lo), +1, upper_mode, tail,
		           tail_err, t_hi);
	if (st != QCAR_OK) {
		rq_free(&q);
		return st;
	}
	const size_t maxcut = (size_t)ns * (1 + 2 * ROAD_MODE_CUTS) + (size_t)ncorner + nlin +
	                      3 * (size_t)nl + 1;
	double *cut = malloc(sizeof(double) * maxcut);
	if (!cut) {
		rq_free(&q);
		return QCAR_ENOMEM;
	}
	int ncut = 0;
	double warp_lo = INFINITY, warp_hi = 0.0;
	for (int l = 0; l < nl; l++) {
		if (!isnan(t_lo[l]))
			r.u_lo[PSD_FULL][l] = r.u_hi[PSD_WARP][l] = log(cut[ncut++] = t_lo[l]);
		if (!isnan(t_w[l])) {
			r.u_lo[PSD_WARP][l] = log(cut[ncut++] = t_w[l]);
			warp_lo = fmin(warp_lo, t_w[l]), warp_hi = fmax(warp_hi, t_lo[l]);
		}
		if (!isnan(t_hi[l]))
			r.u_hi[PSD_FULL][l] = r.u_hi[PSD_UPPER][l] = log(cut[ncut++] = t_hi[l]);
	}
	for (int j = 0; j < ns; j++) {
		if (undamped[j] || cimag(q.lambda[j]) < 0.0)
			continue;
		const double wn = cabs(q.lambda[j]);
		cut[ncut++] = wn / CORE_TWO_PI;
		if (cimag(q.lambda[j]) > 0.0) {
			const int n0 = ncut;
			ncut += road_resonance_cuts(wn, -creal(q.lambda[j]) / wn, cut + ncut, &zeta_min);
			for (int i = n0; i < ncut; i++)
				cut[i] /= CORE_TWO_PI;
		}
	}
	for (int i = 0; i < ncorner; i++)
		cut[ncut++] = corner[i];
	for (size_t i = 1; i <= nlin; i++)
		cut[ncut++] = 0.5 * (double)i / dtau_max;
	qsort(cut, (size_t)ncut, sizeof cut[0], cmp_double);

	if ((st = add_region(&r, main_lo, main_hi, PSD_FULL, cut, ncut)) == QCAR_OK &&
	    isfinite(f_c))
		st = add_region(&r, up_lo, up_hi, PSD_UPPER, cut, ncut);
	if (st == QCAR_OK && warp_lo < warp_hi)
		st = add_region(&r, warp_lo, warp_hi, PSD_WARP, cut, ncut);
	free(cut);
	if (st == QCAR_OK) {
		/* the delayed cross terms above f_c, along their rays */
		if (isfinite(f_c) && up_lo < f_hi) {
			double done[MAXC * MAXC];
			int ndone = 0;
			for (int i = 0; i < q.nc; i++)
				for (int j = 0; j < q.nc; j++) {
					const double dt = q.k.tau[j] - q.k.tau[i];
					if (!(dt > 0.0) ||
					    (q.k.profile[i] != q.k.profile[j] && coh != QCAR_COHERENCE_ISOTROPIC))
						continue;
					int seen = 0;
					for (int d = 0; d < ndone; d++)
						seen |= done[d] == dt;
					if (seen)
						continue;
					done[ndone++] = dt;
					ray(&q, up_lo, dt, tail, tail_err);
					if (isfinite(f_hi)) {
						double neg[MAXR] = { 0 };
						ray(&q, f_hi, dt, neg, tail_err);
						for (int l = 0; l < nl; l++)
							tail[l] -= neg[l];
					}
				}
		}
	}

	/* Bisect the worst spans until each row's Kronrod estimates meet the
	 * tolerance. */
	const double rounding = QCAR_ROAD_QUAD_ROUNDING * DBL_EPSILON / zeta_min;
	const double tol = fmax(QCAR_ROAD_QUAD_REL_TOL, rounding);
	double kt[MAXR], et[MAXR], st_[MAXR], nt[MAXR], target[MAXR];
	badness *bad = NULL;
	int converged = 0;
	while (st == QCAR_OK) {
		for (int l = 0; l < nl; l++)
			kt[l] = et[l] = st_[l] = nt[l] = 0.0;
		for (int i = 0; i < r.n; i++)
			for (int l = 0; l < nl; l++) {
				const size_t at = (size_t)i * (size_t)nl + (size_t)l;
				kt[l] += r.k[at], et[l] += r.e[at], st_[l] += r.sc[at], nt[l] += r.nz[at];
			}
		/* the rounding of the integrand sets a floor no bisection lowers */
		int over = 0;
		for (int l = 0; l < nl; l++) {
			target[l] = tol * fmax(fabs(kt[l] + tail[l]), RIDE_QUAD_SCALE_FLOOR * st_[l]) + nt[l];
			over |= et[l] > target[l];
		}
		if (!over || r.n == 0) {
			converged = 1;
			break;
		}
		badness *nb = realloc(bad, sizeof *bad * (size_t)r.n);
		if (!nb) {
			st = QCAR_ENOMEM;
			break;
		}
		bad = nb;
		const int n = r.n;
		for (int i = 0; i < n; i++) {
			bad[i] = (badness){ 0.0, i };
			for (int l = 0; l < nl; l++) {
				const size_t at = (size_t)i * (size_t)nl + (size_t)l;
				if (target[l] > 0.0 && r.e[at] > r.nz[at])
					bad[i].v = fmax(bad[i].v, (r.e[at] - r.nz[at]) / target[l]);
			}
		}
		qsort(bad, (size_t)n, sizeof *bad, cmp_badness);
		/* the fewest worst spans whose removal brings every row to half
		 * its target */
		double left[MAXR];
		for (int l = 0; l < nl; l++)
			left[l] = et[l];
		int split = 0;
		for (int b = 0; b < n; b++) {
			int need = 0;
			for (int l = 0; l < nl; l++)
				need |= left[l] > 0.5 * target[l];
			if (!need)
				break;
			const int i = bad[b].i;
			if (!(bad[b].v > 0.0))
				break;
			for (int l = 0; l < nl; l++)
				left[l] -= r.e[(size_t)i * (size_t)nl + (size_t)l];
			if ((st = rule_grow(&r)) != QCAR_OK)
				break;
			span *s = &r.s[i];
			const double mid = 0.5 * (s->a + s->b);
			r.s[r.n] = (span){ mid, s->b, s->mode };
			s->b = mid;
			gk15(&r, i);
			gk15(&r, r.n);
			r.n++;
			split++;
		}
		if (st == QCAR_OK && split == 0) {
			/* what is left is the integrand's rounding, in the bound */
			converged = 1;
			break;
		}
	}
	free(bad);
	if (st == QCAR_OK || st == QCAR_ENOCONVERGE) {
		double modal[MAXR];
		modal_error(&q, main_lo, fmin(f_hi, f_b), modal);
		for (int l = 0; l < nl; l++) {
			kt[l] = et[l] = 0.0;
			for (int i = 0; i < r.n; i++) {
				const size_t at = (size_t)i * (size_t)nl + (size_t)l;
				kt[l] += r.k[at];
				et[l] += fmax(r.e[at], r.nz[at]);
			}
			const double var = kt[l] + tail[l];
			double e = et[l] + tail_err[l];
			if (rounding > QCAR_ROAD_QUAD_REL_TOL)
				e += rounding * fabs(var);
			e += modal[l];
			const int row = q.live[l];
			rms_of(var, e, &res.rms[row], &res.rms_err[row]);
		}
		for (int row = 0; row < nrows; row++)
			if (rows[row].kind != QCAR_RIDE_ROW_COMFORT && res.why[row] != QCAR_RIDE_FINITE)
				res.rms[row] = INFINITY, res.rms_err[row] = 0.0;
		qcar_ride_road_comfort(m, rows, nrows, res.rms);
		/* a comfort row's bound: a_v of the sources moved by their bounds */
		double hi[MAXR], lo[MAXR];
		for (int row = 0; row < nrows; row++) {
			hi[row] = res.rms[row] + res.rms_err[row];
			lo[row] = fmax(res.rms[row] - res.rms_err[row], 0.0);
		}
		qcar_ride_road_comfort(m, rows, nrows, hi);
		qcar_ride_road_comfort(m, rows, nrows, lo);
		for (int row = 0; row < nrows; row++)
			if (rows[row].kind == QCAR_RIDE_ROW_COMFORT)
				res.rms_err[row] = isinf(res.rms[row]) ? 0.0
				                   : fmax(hi[row] - res.rms[row], res.rms[row] - lo[row]);
		res.intervals = r.n;
		res.evaluations = q.evaluations;
		*out = res;
		if (st == QCAR_OK && !converged)
			st = QCAR_ENOCONVERGE;
	}
	rule_free(&r);
	rq_free(&q);
	return st;
}

qcar_status qcar_ride_road_psd(const qcar_ride *m, const qcar_road *road, qcar_coherence coh,
                               const double *f_hz, size_t n, double *psd, double *q_psd)
{
	if (bad_args(m, road, coh) || (n > 0 && (!f_hz || !psd)))
		return QCAR_EINVAL;
	if (qcar_road_check(road, NULL) != QCAR_OK)
		return QCAR_ERANGE;
	for (size_t i = 0; i < n; i++)
		if (!isfinite(f_hz[i]) || !(f_hz[i] > 0.0))
			return QCAR_EINVAL;
	qcar_ride_row rows[MAXR];
	const int nrows = qcar_ride_road_rows(m, rows);
	int live[MAXR] = { 0 };
	for (int r = 0; r < nrows; r++)
		live[r] = rows[r].kind != QCAR_RIDE_ROW_COMFORT;
	rq q;
	qcar_status st = rq_init(&q, m, road, coh);
	if (st == QCAR_OK) {
		rq_select(&q, rows, nrows, live);
		for (int r = 0; r < nrows; r++)
			if (!live[r])
				for (size_t i = 0; i < n; i++)
					psd[(size_t)r * n + i] = NAN;
		double y[MAXR];
		for (size_t i = 0; i < n; i++) {
			const double g = qcar_road_psd_temporal(road, f_hz[i]);
			psd_at(&q, f_hz[i], PSD_FULL, g, y, NULL, NULL);
			for (int l = 0; l < q.nlive; l++)
				psd[(size_t)q.live[l] * n + i] = y[l];
			if (q_psd)
				q_psd[i] = g;
		}
	}
	rq_free(&q);
	return st;
}
