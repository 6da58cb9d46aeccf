/* ride_modal.c - one design of a ride model's sweep from one
 * eigen-decomposition of its A: the modes of the mode columns and the
 * exact road rows, the unweighted ones by the modal sums of
 * qcar_ride_road_lyapunov, the weighted ones with the weighting's poles
 * appended in partial fractions (doc/theory-sweep.md, "Sweeps of any
 * model"). */
#include "sweep/sweep_private.h"
#include "road/road_private.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

enum {
	MAXS = QCAR_RIDE_MAX_STATE, MAXC = QCAR_RIDE_MAX_CONTACT,
	MAXW = QCAR_WEIGHT_MAX_NSTATE,
	MAXPAIR = MAXC * (MAXC + 1) / 2
};

/* A variance below zero by at most this many eps of its bound (rms_of)
 * is a zero that rounding made negative. */
#define ZERO_EPS 1e4

/* Two contacts that see one profile: a pair's term of the variance. */
typedef struct pair {
	int first, second;      /* the earlier contact first */
	double delta_s;         /* tau[second] - tau[first] */
	double mult;            /* 1 for a contact with itself, 2 for two (both orders) */
} pair;

/* What a weighting appended to the design's poles needs, once per
 * design and weighting. */
typedef struct appended {
	int state;                         /* 0: not yet, 1: ready, -1: a pole too near */
	double complex gl[MAXS * MAXW];    /* 1 / (lambda_p + mu_m), gl[p + m MAXS] */
	double complex inv[MAXS * MAXW];   /* 1 / (lambda_p - mu_m) */
	double complex w_at[MAXS];         /* W(lambda_p) */
	double complex e[MAXPAIR][MAXW];   /* e^{mu_m delta} of each pair */
} appended;

struct sweep_ride_kernel {
	int lwork;
	double *work;
	double at[MAXS * MAXS], vr[MAXS * MAXS], wr[MAXS], wi[MAXS];
	double complex lambda[MAXS];       /* the model's poles */
	double half[MAXS];                 /* 2 for im > 0, 1 for a real pole, 0 for im < 0 */
	int partner[MAXS];                 /* the conjugate pole: j + 1 for im > 0, j - 1 for
	                                      im < 0 (dgeev's order), j for a real pole */
	double complex v[MAXS * MAXS];     /* V, column-major */
	double complex lu[MAXS * MAXS];
	double complex beta[MAXS * MAXC];  /* Lambda^-1 V^-1 B, beta[k + c ns] */
	double complex g[MAXS * MAXS];     /* 1 / (lambda_p + lambda_q), g[p + q MAXS] */
	double complex e[MAXPAIR][MAXS];   /* e^{lambda_p delta} of each pair */
	pair pairs[MAXPAIR];
	int npair;
	/* The state at rest on a road raised by 1 at contact c alone, x_s[i + c
	 * ns] = [K^-1 K_r; -M^-1 C_r] (x' = 0: x_s = -A^-1 B). */
	double xs[MAXS * MAXC];
	/* sum over the pairs of mult half_k beta_kf e_k g_kl beta_ls: every
	 * unweighted row's variance is -W Re cv Q cv^T. */
	double complex q[MAXS * MAXS];
	appended wt[QCAR_WEIGHT_WF + 1];   /* indexed by qcar_weighting */
};

sweep_ride_kernel *sweep_ride_kernel_alloc(const qcar_ride_sweep *s)
{
	sweep_ride_kernel *k = malloc(sizeof *k);
	if (!k)
		return NULL;
	if (core_lapack_dgeev_lwork(s->base->nstate, &k->lwork) != QCAR_OK ||
	    !(k->work = malloc(sizeof(double) * (size_t)k->lwork))) {
		free(k);
		return NULL;
	}
	return k;
}

void sweep_ride_kernel_free(sweep_ride_kernel *k)
{
	if (!k)
		return;
	free(k->work);
	free(k);
}

/* |z| and 1 / z without the care of hypot and Smith's scaling for
 * overflow: these are poles and their sums, far from it (|z| < 1e150). */
static inline double mag(double complex z)
{
	return sqrt(creal(z) * creal(z) + cimag(z) * cimag(z));
}

static inline double complex recip(double complex z)
{
	const double d = 1.0 / (creal(z) * creal(z) + cimag(z) * cimag(z));
	return CMPLX(creal(z) * d, -cimag(z) * d);
}

/* ---- modes ---- */

typedef struct osc {
	double wn, im, re, fn, zeta;
	int dof;
} osc;

/* The order of qcar_ride_modes_compute among the poles with im > 0: wn,
 * then |im| descending, re, the DOF of the label. */
static int osc_order(const void *pa, const void *pb)
{
	const osc *a = pa, *b = pb;
	if (a->wn != b->wn)
		return a->wn < b->wn ? -1 : 1;
	if (a->im != b->im)
		return a->im > b->im ? -1 : 1;
	if (a->re != b->re)
		return a->re < b->re ? -1 : 1;
	return (a->dof > b->dof) - (a->dof < b->dof);
}

/* Each oscillatory mode of the design into the column of its label and
 * rank, as qcar_ride_modes_compute labels it: the DOF with the largest
 * share of the kinetic energy m_ii |v_i|^2. */
static void modes(const sweep_ride_kernel *k, const qcar_ride_sweep *s, const qcar_ride *m,
                  double *value)
{
	const int ns = m->nstate, n = m->ndof;
	const qcar_ride_sweep_columns *c = &s->cols;
	osc o[MAXS];
	int no = 0;
	for (int j = 0; j < ns; j++) {
		if (!(k->wi[j] > 0.0))
			continue;
		const double complex *v = &k->v[j * ns];
		double largest = -1.0;
		int best = 0;
		for (int i = 0; i < n; i++) {
			const double energy = m->m[i * n + i] * (creal(v[i]) * creal(v[i]) +
			                                         cimag(v[i]) * cimag(v[i]));
			if (energy > largest)
				largest = energy, best = i;
		}
		osc *p = &o[no++];
		p->re = k->wr[j];
		p->im = k->wi[j];
		p->wn = mag(CMPLX(p->re, p->im));
		p->fn = p->wn / CORE_TWO_PI;
		p->zeta = p->re == 0.0 ? 0.0 : -p->re / p->wn;
		p->dof = best;
	}
	qsort(o, (size_t)no, sizeof o[0], osc_order);
	for (int i = 0; i < 2 * c->nmode; i++)
		value[i] = NAN;
	int seen[MAXS] = { 0 };
	for (int i = 0; i < no; i++) {
		const char *label = m->dof[o[i].dof].label;
		int rank = 1;
		for (int j = 0; j < i; j++)
			rank += strcmp(m->dof[o[j].dof].label, label) == 0;
		for (int col = 0; col < c->nmode; col++)
			if (!seen[col] && c->mode_rank[col] == rank && strcmp(c->mode_label[col], label) == 0) {
				seen[col] = 1;
				value[2 * col] = o[i].fn;
				value[2 * col + 1] = o[i].zeta;
				break;
			}
	}
}

/* ---- the road ---- */

/* The pairs of contacts that see one profile; the model's pole sums g and
 * exponentials e; Q. */
static void pairs_and_poles(sweep_ride_kernel *k, const qcar_ride_sweep *s, const qcar_ride *m,
                            const double *tau)
{
	const int ns = m->nstate, nc = m->ncontact;
	k->npair = 0;
	for (int i = 0; i < nc; i++)
		for (int j = i; j < nc; j++) {
			if (s->coherence_exact != QCAR_COHERENCE_IDENTICAL &&
			    m->contact[i].track != m->contact[j].track)
				continue;
			pair *p = &k->pairs[k->npair++];
			p->first = tau[i] <= tau[j] ? i : j;
			p->second = p->first == i ? j : i;
			p->delta_s = tau[p->second] - tau[p->first];
			p->mult = i == j ? 1.0 : 2.0;
		}
	/* Only the rows of the poles with im >= 0 are summed (half). */
	for (int p = 0; p < ns; p++)
		for (int q = 0; q < ns && k->half[p] != 0.0; q++)
			k->g[p + q * MAXS] = recip(k->lambda[p] + k->lambda[q]);
	for (int q = 0; q < k->npair; q++)
		for (int p = 0; p < ns && k->pairs[q].delta_s > 0.0; p++)
			k->e[q][p] = k->wi[p] < 0.0 ? conj(k->e[q][p - 1])
			                            : cexp(k->lambda[p] * k->pairs[q].delta_s);
	/* The unweighted rows' residues are cv_k beta_kc: summed over the
	 * pairs once, every output's variance is one quadratic form in cv. */
	for (int l = 0; l < ns; l++)
		for (int p = 0; p < ns; p++)
			k->q[p + l * MAXS] = 0.0;
	for (int q = 0; q < k->npair; q++) {
		const pair *pr = &k->pairs[q];
		const double complex *bf = &k->beta[pr->first * ns], *bs = &k->beta[pr->second * ns];
		for (int p = 0; p < ns; p++) {
			if (k->half[p] == 0.0)
				continue;
			const double complex x = pr->delta_s > 0.0 ? core_cmul(bf[p], k->e[q][p]) : bf[p];
			const double complex xm = pr->mult * k->half[p] * x;
			for (int l = 0; l < ns; l++)
				k->q[p + l * MAXS] += core_cmul(xm, core_cmul(k->g[p + l * MAXS], bs[l]));
		}
	}
	for (int w = 0; w <= QCAR_WEIGHT_WF; w++)
		k->wt[w].state = 0;
}

/* Re sum_kl cv_k q_kl cv_l: the rows of q with im < 0 are zero and those
 * with im > 0 counted twice (half), for conjugate poles give conjugate
 * terms. */
static double quadratic(const sweep_ride_kernel *k, int ns, const double complex *cv)
{
	double sum = 0.0;
	for (int p = 0; p < ns; p++) {
		if (k->half[p] == 0.0)
			continue;
		double complex t = 0.0;
		for (int l = 0; l < ns; l++)
			t += core_cmul(k->q[p + l * MAXS], cv[l]);
		sum += creal(core_cmul(cv[p], t));
	}
	return sum;
}

/* The variance a response would have with residues of sizes x[p] at
 * every pole (the model's, then nw of the weighting ap, pf) from every
 * contact of the pairs: what a variance is judged against. */
static double bound(const sweep_ride_kernel *k, const sweep_weight_pf *pf,
                    int ns, int nw, const double *x, double w)
{
	double mult = 0.0, sum = 0.0;
	for (int q = 0; q < k->npair; q++)
		mult += k->pairs[q].mult;
	for (int p = 0; p < ns + nw; p++)
		for (int l = 0; l < ns + nw; l++) {
			const double complex lp = p < ns ? k->lambda[p] : pf->pole[p - ns];
			const double complex ll = l < ns ? k->lambda[l] : pf->pole[l - ns];
			sum += x[p] * x[l] / mag(lp + ll);
		}
	return w * mult * sum;
}

/* The RMS of a variance var: a variance below zero by no more than
 * ZERO_EPS eps of what the same response with every modal input at the
 * largest would have (bound) is a zero that rounding made negative (a
 * response the road does not reach: roll on identical tracks); further
 * below it is NaN. */
static double rms_of(double var, double bound_var)
{
	if (var >= 0.0)
		return sqrt(var);
	return -var <= ZERO_EPS * DBL_EPSILON * bound_var ? 0.0 : NAN;
}

/* The largest modal input |beta_kc|. */
static double beta_max(const sweep_ride_kernel *k, int ns, int nc)
{
	double b = 0.0;
	for (int i = 0; i < ns * nc; i++)
		b = fmax(b, mag(k->beta[i]));
	return b;
}

/* Weighting pf appended to the design's poles: its sums with them, its
 * exponentials, 1 / (lambda - mu) and W(lambda); -1 when one of its poles
 * lies within QCAR_RIDE_SWEEP_POLE_SEPARATION of one of the model's. */
static int append_weight(sweep_ride_kernel *k, const sweep_weight_pf *pf, appended *ap, int ns)
{
	/* Each for the poles with im >= 0; its conjugate's by conjugation
	 * (the conjugate of pole m of W is pf->partner[m]). */
	for (int p = 0; p < ns; p++) {
		if (k->half[p] == 0.0)
			continue;
		double complex wl = 0.0;
		for (int m = 0; m < pf->n; m++) {
			const double complex mu = pf->pole[m];
			if (mag(k->lambda[p] - mu) < QCAR_RIDE_SWEEP_POLE_SEPARATION * mag(mu))
				return -1;
			ap->gl[p + m * MAXS] = recip(k->lambda[p] + mu);
			const double complex inv = recip(k->lambda[p] - mu);
			ap->inv[p + m * MAXS] = inv;
			wl += core_cmul(pf->residue[m], inv);
		}
		ap->w_at[p] = wl;
	}
	for (int p = 0; p < ns; p++) {
		if (k->half[p] != 0.0)
			continue;
		const int pp = k->partner[p];
		for (int m = 0; m < pf->n; m++) {
			ap->gl[p + m * MAXS] = conj(ap->gl[pp + pf->partner[m] * MAXS]);
			ap->inv[p + m * MAXS] = conj(ap->inv[pp + pf->partner[m] * MAXS]);
		}
		ap->w_at[p] = conj(ap->w_at[pp]);
	}
	for (int q = 0; q < k->npair; q++)
		for (int m = 0; m < pf->n && k->pairs[q].delta_s > 0.0; m++)
			ap->e[q][m] = pf->half[m] != 0.0 ? cexp(pf->pole[m] * k->pairs[q].delta_s) : 0.0;
	for (int q = 0; q < k->npair; q++)
		for (int m = 0; m < pf->n && k->pairs[q].delta_s > 0.0; m++)
			if (pf->half[m] == 0.0)
				ap->e[q][m] = conj(ap->e[q][pf->partner[m]]);
	return 1;
}

/* The state at rest of a road raised at each contact, from the statics
 * K q = K_r r by Cholesky (K is positive definite: the assembly solved
 * with it): the static gains then owe nothing to the modal sums, whose
 * cancellation in designs with modes decades apart can leave more than
 * rounding.  0 when K is not positive definite after all. */
static int statics(sweep_ride_kernel *k, const qcar_ride *m)
{
	const int n = m->ndof, ns = m->nstate, nc = m->ncontact;
	double l[QCAR_RIDE_MAX_DOF * QCAR_RIDE_MAX_DOF];
	if (!road_ride_cholesky(m, l))
		return 0;
	for (int c = 0; c < nc; c++) {
		double *x = &k->xs[c * ns];
		for (int i = 0; i < n; i++)
			x[i] = m->kr[i * nc + c];
		road_ride_cholesky_solve(n, l, x);
		for (int i = 0; i < n; i++)
			x[n + i] = (0.0 - m->cr[i * nc + c]) / m->m[i * n + i];
	}
	return 1;
}

/* Output o: cv = s_c V, its residues a[k + c MAXS] = cv_k beta_kc at the
 * model's poles, its static gains gain[c] = s_d + s_c x_s and their scale
 * (the size of the terms that cancel in them); returns whether the road
 * velocity reaches it directly. */
static int residues(const sweep_ride_kernel *k, const qcar_ride *m, int o, double complex *cv,
                    double complex *a, double *gain, double *scale)
{
	const qcar_ride_output *out = &m->output[o];
	const int ns = m->nstate, nc = m->ncontact;
	/* Each for the poles with im >= 0; the conjugate's by conjugation. */
	for (int j = 0; j < ns; j++) {
		if (k->half[j] == 0.0)
			continue;
		double complex t = 0.0;
		for (int i = 0; i < ns; i++)
			t += out->sc[i] * k->v[i + j * ns];
		cv[j] = t;
	}
	for (int j = 0; j < ns; j++)
		if (k->half[j] == 0.0)
			cv[j] = conj(cv[k->partner[j]]);
	int any_se = 0;
	*scale = 0.0;
	for (int c = 0; c < nc; c++) {
		for (int j = 0; j < ns; j++) {
			if (k->half[j] == 0.0)
				continue;
			const double complex t = core_cmul(cv[j], k->beta[j + c * ns]);
			a[j + c * MAXS] = t;
			a[k->partner[j] + c * MAXS] = conj(t);
		}
		double sum = out->sd[c], size = fabs(out->sd[c]);
		for (int i = 0; i < ns; i++) {
			const double t = out->sc[i] * k->xs[i + c * ns];
			sum += t;
			size += fabs(t);
		}
		gain[c] = sum;
		*scale = fmax(*scale, size);
		any_se |= out->se[c] != 0.0;
	}
	return any_se;
}

/* The unweighted row of output o: +INFINITY when the road's velocity or
 * its uncancelled height reaches it, NaN when its gains cancel only
 * across delays (road increments: not this route's), else the RMS. */
static double unweighted(const sweep_ride_kernel *k, const qcar_ride_sweep *s,
                         const qcar_ride *m, const double *tau, const double complex *cv,
                         const double *gain, double scale, int any_se, double w)
{
	const int nc = m->ncontact;
	if (any_se)
		return INFINITY;
	const double decided = road_ride_static_gains(m, gain, tau, s->coherence_exact, scale);
	if (decided != 0.0)
		return decided;
	const int ns = m->nstate;
	const double var = -w * quadratic(k, ns, cv);
	if (var >= 0.0)
		return sqrt(var);
	double x[MAXS];
	const double b = beta_max(k, ns, nc);
	for (int p = 0; p < ns; p++)
		x[p] = mag(cv[p]) * b;
	return rms_of(var, bound(k, NULL, ns, 0, x, w));
}

/* The weighted row of output o through W = sum_m rho_m / (s - mu_m): the
 * response to road velocity c is W(s) (sum_k a_k / (s - lambda_k) +
 * gain / s + se), whose residues are a_k W(lambda_k) at lambda_k and
 * rho_m (sum_k a_k / (mu_m - lambda_k) + gain / mu_m + se) at mu_m (W(0)
 * = 0: no pole at 0).  The variance sums over the pairs and over both
 * sets of poles, each block of pole sums from its own table.  NaN when a
 * pole of W is too near the model's. */
static double weighted(sweep_ride_kernel *k, const qcar_ride_sweep *s, const qcar_ride *m, int o,
                       const double complex *cv, const double complex *a, const double *gain,
                       double w)
{
	const qcar_weighting kind = m->output[o].weight;
	const sweep_weight_pf *pf = &s->weight[kind];
	appended *ap = &k->wt[kind];
	const int ns = m->nstate, nc = m->ncontact, nw = pf->n;
	if (ap->state == 0)
		ap->state = append_weight(k, pf, ap, ns);
	if (ap->state < 0)
		return NAN;
	/* rl[j + c MAXS] at the model's poles, rw[q + c MAXW] at W's */
	double complex rl[MAXS * MAXC], rw[MAXW * MAXC];
	for (int c = 0; c < nc; c++) {
		const double complex *ac = &a[c * MAXS];
		for (int j = 0; j < ns; j++)
			if (k->half[j] != 0.0) {
				rl[j + c * MAXS] = core_cmul(ac[j], ap->w_at[j]);
				rl[k->partner[j] + c * MAXS] = conj(rl[j + c * MAXS]);
			}
		for (int q = 0; q < nw; q++) {
			if (pf->half[q] == 0.0)
				continue;
			double complex h = gain[c] * pf->inv_pole[q] + m->output[o].se[c];
			for (int j = 0; j < ns; j++)
				h -= core_cmul(ac[j], ap->inv[j + q * MAXS]);
			rw[q + c * MAXW] = core_cmul(pf->residue[q], h);
			rw[pf->partner[q] + c * MAXW] = conj(rw[q + c * MAXW]);
		}
	}
	double var = 0.0;
	for (int pi = 0; pi < k->npair; pi++) {
		const pair *pr = &k->pairs[pi];
		const int f = pr->first, sc = pr->second;
		const int delayed = pr->delta_s > 0.0;
		double sum = 0.0;
		for (int p = 0; p < ns; p++) {   /* a model's pole p, its sums with every pole */
			if (k->half[p] == 0.0)
				continue;
			double complex t = 0.0;
			for (int l = 0; l < ns; l++)
				t += core_cmul(k->g[p + l * MAXS], rl[l + sc * MAXS]);
			for (int q = 0; q < nw; q++)
				t += core_cmul(ap->gl[p + q * MAXS], rw[q + sc * MAXW]);
			const double complex x = delayed ? core_cmul(rl[p + f * MAXS], k->e[pi][p])
			                                 : rl[p + f * MAXS];
			sum += k->half[p] * creal(core_cmul(x, t));
		}
		for (int q = 0; q < nw; q++) {   /* a pole of W */
			if (pf->half[q] == 0.0)
				continue;
			double complex t = 0.0;
			for (int l = 0; l < ns; l++)
				t += core_cmul(ap->gl[l + q * MAXS], rl[l + sc * MAXS]);
			for (int r = 0; r < nw; r++)
				t += core_cmul(pf->g[q + r * MAXW], rw[r + sc * MAXW]);
			const double complex x = delayed ? core_cmul(rw[q + f * MAXW], ap->e[pi][q])
			                                 : rw[q + f * MAXW];
			sum += pf->half[q] * creal(core_cmul(x, t));
		}
		var -= pr->mult * w * sum;
	}
	if (var >= 0.0)
		return sqrt(var);
	/* The sizes the residues above would have at the largest modal input. */
	double x[MAXS + MAXW], gmax = 0.0, semax = 0.0;
	const double b = beta_max(k, ns, nc);
	for (int c = 0; c < nc; c++) {
		gmax = fmax(gmax, fabs(gain[c]));
		semax = fmax(semax, fabs(m->output[o].se[c]));
	}
	for (int j = 0; j < ns; j++)
		x[j] = mag(cv[j]) * b * mag(ap->w_at[j]);
	for (int q = 0; q < nw; q++) {
		double h = gmax / mag(pf->pole[q]) + semax;
		for (int j = 0; j < ns; j++)
			h += mag(cv[j]) * b * mag(ap->inv[j + q * MAXS]);
		x[ns + q] = mag(pf->residue[q]) * h;
	}
	return rms_of(var, bound(k, pf, ns, nw, x, w));
}

/* The poles from wr, wi: lambda, half, partner; C = 0 (undamped) puts
 * the poles exactly on the imaginary axis, as qcar_ride_modes_compute
 * has them. */
static void poles(sweep_ride_kernel *k, int ns, int undamped)
{
	for (int j = 0; j < ns; j++) {
		if (undamped && k->wi[j] != 0.0)
			k->wr[j] = 0.0;
		k->lambda[j] = CMPLX(k->wr[j], k->wi[j]);
		k->half[j] = k->wi[j] > 0.0 ? 2.0 : k->wi[j] < 0.0 ? 0.0 : 1.0;
		k->partner[j] = k->wi[j] > 0.0 ? j + 1 : k->wi[j] < 0.0 ? j - 1 : j;
	}
}

/* The eigenvectors from the model's own form: for each pole lambda, phi
 * spanning the null space of P = lambda^2 M + lambda C + K (complete
 * pivoting: the last pivot is the one lambda makes zero) and v = [phi;
 * lambda phi], what x = [q; q' - M^-1 C_r r] is in a free motion; an n x
 * n complex elimination per pair of poles where dgeev would reduce A to
 * Schur form and back-substitute for every vector of the 2n x 2n.  Into
 * k->v; 0 when a pole lies within QCAR_RIDE_SWEEP_POLE_SEPARATION of
 * another (the null space is then ill-determined), and dgeev's vectors
 * serve. */
static int model_vectors(sweep_ride_kernel *k, const qcar_ride *m)
{
	const int n = m->ndof, ns = m->nstate;
	for (int p = 0; p < ns; p++)
		for (int q = p + 1; q < ns; q++)
			if (mag(k->lambda[p] - k->lambda[q]) <
			    QCAR_RIDE_SWEEP_POLE_SEPARATION * mag(k->lambda[p]))
				return 0;
	for (int j = 0; j < ns; j++) {
		if (k->half[j] == 0.0)
			continue;
		const double complex l = k->lambda[j], l2 = core_cmul(l, l);
		double complex *a = k->lu;   /* P, column-major, n x n */
		for (int c = 0; c < n; c++)
			for (int r = 0; r < n; r++)
				a[r + c * n] = (r == c ? m->m[r * n + c] * l2 : 0.0) + m->c[r * n + c] * l +
				               m->k[r * n + c];
		int col[QCAR_RIDE_MAX_DOF];
		for (int c = 0; c < n; c++)
			col[c] = c;
		for (int d = 0; d < n - 1; d++) {
			int pr = d, pc = d;
			double best = -1.0;
			for (int c = d; c < n; c++)
				for (int r = d; r < n; r++)
					if (core_csize1(a[r + c * n]) > best)
						best = core_csize1(a[r + c * n]), pr = r, pc = c;
			if (!(best > 0.0))
				return 0;   /* a null space of two dimensions or more */
			for (int c = 0; c < n; c++) {
				const double complex t = a[d + c * n];
				a[d + c * n] = a[pr + c * n];
				a[pr + c * n] = t;
			}
			for (int r = 0; r < n; r++) {
				const double complex t = a[r + d * n];
				a[r + d * n] = a[r + pc * n];
				a[r + pc * n] = t;
			}
			const int t = col[d];
			col[d] = col[pc];
			col[pc] = t;
			const double complex inv = recip(a[d + d * n]);
			for (int r = d + 1; r < n; r++) {
				const double complex f = core_cmul(a[r + d * n], inv);
				for (int c = d + 1; c < n; c++)
					a[r + c * n] -= core_cmul(f, a[d + c * n]);
			}
		}
		/* U y = 0 with y_{n-1} = 1, phi = Q y */
		double complex y[QCAR_RIDE_MAX_DOF];
		y[n - 1] = 1.0;
		for (int r = n - 2; r >= 0; r--) {
			double complex t = 0.0;
			for (int c = r + 1; c < n; c++)
				t += core_cmul(a[r + c * n], y[c]);
			y[r] = -core_cmul(t, recip(a[r + r * n]));
		}
		const int jj = k->partner[j];
		for (int r = 0; r < n; r++) {
			const double complex phi = y[r];
			k->v[col[r] + j * ns] = phi;
			k->v[n + col[r] + j * ns] = core_cmul(l, phi);
		}
		for (int r = 0; r < ns; r++)
			k->v[r + jj * ns] = conj(k->v[r + j * ns]);
	}
	return 1;
}

/* dgeev's eigenvectors: where the model's own form does not serve. */
static qcar_status dgeev_vectors(sweep_ride_kernel *k, const qcar_ride *m, int undamped)
{
	const int ns = m->nstate;
	for (int i = 0; i < ns; i++)
		for (int j = 0; j < ns; j++)
			k->at[i + j * ns] = m->a[i * ns + j];
	qcar_status st = core_lapack_dgeev(ns, k->at, k->wr, k->wi, k->vr, k->work, k->lwork);
	if (st != QCAR_OK)
		return st;
	poles(k, ns, undamped);
	for (int j = 0; j < ns; j++)
		for (int i = 0; i < ns; i++) {
			if (k->wi[j] == 0.0)
				k->v[i + j * ns] = k->vr[i + j * ns];
			else if (k->wi[j] > 0.0)
				k->v[i + j * ns] = CMPLX(k->vr[i + j * ns], k->vr[i + (j + 1) * ns]);
			else
				k->v[i + j * ns] = CMPLX(k->vr[i + (j - 1) * ns], -k->vr[i + j * ns]);
		}
	return QCAR_OK;
}

qcar_status sweep_ride_kernel_eval(sweep_ride_kernel *k, const qcar_ride_sweep *s,
                                   const qcar_ride *m, double *value, double *rms)
{
	const int ns = m->nstate, n = m->ndof, nc = m->ncontact;
	const qcar_ride_sweep_columns *cols = &s->cols;
	for (int i = 0; i < ns; i++)
		for (int j = 0; j < ns; j++)
			k->at[i + j * ns] = m->a[i * ns + j];
	qcar_status st = core_lapack_dgeev_values(ns, k->at, k->wr, k->wi, k->work, k->lwork);
	if (st != QCAR_OK)
		return st;
	int undamped = 1;
	for (int i = 0; i < n * n; i++)
		undamped &= m->c[i] == 0.0;
	poles(k, ns, undamped);
	if (!model_vectors(k, m) && (st = dgeev_vectors(k, m, undamped)) != QCAR_OK)
		return st;
	modes(k, s, m, value);

	const int nrow = cols->nrow;
	if (undamped) {   /* no stationary response at all */
		for (int r = 0; r < nrow; r++)
			rms[r] = INFINITY;
		return QCAR_OK;
	}
	for (int r = 0; r < nrow; r++)
		rms[r] = NAN;
	/* Isotropic tracks: their coherence varies with frequency, which no
	 * modal sum of this route carries. */
	if (s->coherence_exact == QCAR_COHERENCE_ISOTROPIC)
		return QCAR_OK;
	/* A pole not in the open left half-plane (a mode no damper reaches):
	 * the quadrature says which rows it makes infinite. */
	for (int j = 0; j < ns; j++)
		if (!(k->wr[j] < 0.0))
			return QCAR_OK;

	double tau[MAXC];
	if ((st = qcar_ride_delays(m, s->road.speed_m_s, tau)) != QCAR_OK)
		return st;
	if (!statics(k, m))
		return QCAR_OK;
	const double w = 0.5 * qcar_road_psd_velocity(&s->road, QCAR_ROAD_N0_CYC_M * s->road.speed_m_s);
	/* V^-1 B by one solve with the V the sums use, whatever its source:
	 * then sum_k v_k (V^-1 B)_k is B to rounding, and a static gain that
	 * cancels does so in the sums too. */
	memcpy(k->lu, k->v, sizeof(double complex) * (size_t)(ns * ns));
	for (int i = 0; i < ns; i++)
		for (int c = 0; c < nc; c++)
			k->beta[i + c * ns] = m->b[i * nc + c];
	if ((st = core_csolve(ns, nc, k->lu, k->beta, NULL)) != QCAR_OK)
		return st;
	for (int j = 0; j < ns; j++) {
		const double complex inv = recip(k->lambda[j]);
		for (int c = 0; c < nc; c++)
			k->beta[j + c * ns] = core_cmul(k->beta[j + c * ns], inv);
	}
	pairs_and_poles(k, s, m, tau);

	for (int r = 0; r < nrow;) {
		const qcar_ride_row *row = &cols->row[r];
		if (row->kind == QCAR_RIDE_ROW_COMFORT) {
			r++;
			continue;
		}
		const int o = row->output;
		double complex a[MAXC * MAXS], cv[MAXS];
		double gain[MAXC], scale;
		const int any_se = residues(k, m, o, cv, a, gain, &scale);
		for (; r < nrow && cols->row[r].output == o; r++)
			rms[r] = cols->row[r].kind == QCAR_RIDE_ROW_OUTPUT
			         ? unweighted(k, s, m, tau, cv, gain, scale, any_se, w)
			         : weighted(k, s, m, o, cv, a, gain, w);
	}
	qcar_ride_road_comfort(m, cols->row, nrow, rms);
	return QCAR_OK;
}
