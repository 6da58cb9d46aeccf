/* ride_synth.c - the road of a ride model's simulation: one profile per
 * track, the tracks mixed to the coherence asked for, every contact's road
 * sampled at its own delay (doc/theory-road.md, section 11). */
#include "road/road_private.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void road_tracks_of(const qcar_ride *m, qcar_coherence coherence, road_tracks *t)
{
	memset(t, 0, sizeof *t);
	int track[ROAD_MAX_TRACKS];
	int count[ROAD_MAX_TRACKS] = { 0 };
	for (int c = 0; c < m->ncontact; c++) {
		int p = 0;
		if (coherence != QCAR_COHERENCE_IDENTICAL) {
			while (p < t->n && track[p] != (int)m->contact[c].track)
				p++;
			if (p == t->n)
				track[t->n++] = (int)m->contact[c].track;
		} else {
			t->n = 1;
		}
		t->of[c] = p;
		t->y_m[p] += m->contact[c].y.value;
		count[p]++;
	}
	for (int p = 0; p < t->n; p++)
		t->y_m[p] /= count[p];
}

/* The coherence on a grid: rho at n_i = n0 + i step (geometric: n0 e^(i
 * step)), i = 0 .. count - 1.  qcar_road_coherence costs a microsecond or
 * more, and a record's synthesis has tens of thousands of lines below the
 * coherence's fall to nothing; rho is smooth on the scale of the lines,
 * so it is taken exactly at RHO_NODES Chebyshev nodes of each block of
 * lines and interpolated between them.  A block spans at most RHO_BLOCK
 * lines and, in a = 2 pi n dy, at most RHO_SPAN of its start: rho's one
 * singularity is at a = 0, so the interpolant's error is within about
 * 2 (RHO_SPAN / 2)^RHO_NODES / 2^(RHO_NODES - 1), under 1e-17; what is
 * left is rounding: the nodes' own (qcar_road_coherence moves by up to 2.5
 * eps between neighbouring arguments) through the interpolant, and
 * Clenshaw's sum, about 10 eps in all (test_ride_sim).  Each block is also
 * checked against the exact value halfway between two nodes, and taken
 * line by line where they differ by more than RHO_CHECK, a failure of
 * smoothness and not rounding; blocks too short for the nodes are too.
 * Past the first block that starts below ROAD_RHO_NEGLIGIBLE the rest is
 * 0 (the coherence of the isotropic surface falls monotonically). */
enum { RHO_NODES = 13, RHO_BLOCK = 256 };
#define RHO_SPAN 0.2
#define RHO_CHECK (64.0 * DBL_EPSILON)

static double grid_n(double n0, double step, int geometric, double i)
{
	return geometric ? n0 * exp(step * i) : n0 + step * i;
}

/* sum_m coef[m] T_m(t), m < RHO_NODES, by Clenshaw's recurrence. */
static double clenshaw(const double *coef, double t)
{
	double b1 = 0.0, b2 = 0.0;
	for (int m = RHO_NODES - 1; m > 0; m--) {
		const double b0 = coef[m] + 2.0 * t * b1 - b2;
		b2 = b1, b1 = b0;
	}
	return coef[0] + t * b1 - b2;
}

void road_coherence_grid(qcar_coherence coherence, double waviness, double dy_m, double n0,
                         double step, int geometric, size_t count, double *rho)
{
	if (coherence != QCAR_COHERENCE_ISOTROPIC || dy_m == 0.0) {
		const double v = coherence == QCAR_COHERENCE_INDEPENDENT && dy_m != 0.0 ? 0.0 : 1.0;
		for (size_t i = 0; i < count; i++)
			rho[i] = v;
		return;
	}
	double node_t[RHO_NODES], basis[RHO_NODES][RHO_NODES];   /* T_m(t_k) */
	for (int k = 0; k < RHO_NODES; k++) {
		node_t[k] = cos(CORE_PI * (k + 0.5) / RHO_NODES);
		for (int m = 0; m < RHO_NODES; m++)
			basis[m][k] = cos(CORE_PI * m * (k + 0.5) / RHO_NODES);
	}
	size_t i0 = 0;
	while (i0 < count) {
		const double n_start = grid_n(n0, step, geometric, (double)i0);
		const double first = qcar_road_coherence(coherence, waviness, n_start, dy_m);
		if (fabs(first) < ROAD_RHO_NEGLIGIBLE) {
			for (size_t i = i0; i < count; i++)
				rho[i] = 0.0;
			return;
		}
		/* the block: lines i0 .. i1, n up to (1 + RHO_SPAN) n_start */
		size_t w = 1;
		while (w < RHO_BLOCK && i0 + w < count &&
		       grid_n(n0, step, geometric, (double)(i0 + w)) <= (1.0 + RHO_SPAN) * n_start)
			w++;
		const size_t i1 = i0 + w - 1;
		int direct = w < 2 * RHO_NODES;
		if (!direct) {
			const double c = 0.5 * (double)(i0 + i1), h = 0.5 * (double)(i1 - i0);
			double f[RHO_NODES], coef[RHO_NODES];
			for (int k = 0; k < RHO_NODES; k++)
				f[k] = qcar_road_coherence(coherence, waviness,
				                           grid_n(n0, step, geometric, c + h * node_t[k]), dy_m);
			for (int m = 0; m < RHO_NODES; m++) {
				double sum = 0.0;
				for (int k = 0; k < RHO_NODES; k++)
					sum += f[k] * basis[m][k];
				coef[m] = (m == 0 ? 1.0 : 2.0) * sum / RHO_NODES;
			}
			const double t_check = 0.5 * (node_t[RHO_NODES / 2] + node_t[RHO_NODES / 2 + 1]);
			const double exact = qcar_road_coherence(coherence, waviness,
			                                         grid_n(n0, step, geometric, c + h * t_check),
			                                         dy_m);
			direct = !(fabs(clenshaw(coef, t_check) - exact) <= RHO_CHECK);
			if (!direct)
				for (size_t i = i0; i <= i1; i++)
					rho[i] = clenshaw(coef, ((double)i - c) / h);
		}
		if (direct) {
			rho[i0] = first;
			for (size_t i = i0 + 1; i <= i1; i++)
				rho[i] = qcar_road_coherence(coherence, waviness,
				                             grid_n(n0, step, geometric, (double)i), dy_m);
		}
		i0 = i1 + 1;
	}
}

/* Row p of the Cholesky factor of the profiles' coherence matrix at n_cyc_m
 * (lower triangular, unit diagonal of rho): l[p][s], s <= p.  A matrix that
 * rounding leaves a little indefinite (rho near 1 at long wavelengths) has
 * the pivot taken as 0, and the column below it too. */
static void cholesky(int n, double rho[ROAD_MAX_TRACKS][ROAD_MAX_TRACKS],
                     double l[ROAD_MAX_TRACKS][ROAD_MAX_TRACKS])
{
	for (int p = 0; p < n; p++)
		for (int s = 0; s <= p; s++) {
			double v = rho[p][s];
			for (int k = 0; k < s; k++)
				v -= l[p][k] * l[s][k];
			if (s == p)
				l[p][p] = v > 0.0 ? sqrt(v) : 0.0;
			else
				l[p][s] = l[s][s] > 0.0 ? v / l[s][s] : 0.0;
		}
}

/* The profiles' half spectra from their independent ones (spec[p], each
 * the quarter car's synthesis from its own seed): profile p becomes
 * sum_s L_ps spec[s], L the Cholesky factor of the coherence at the line,
 * so that the cross-spectrum of profiles p and s is rho_ps G.  Done from
 * the last profile down, so that each reads spectra not yet mixed.  Where
 * every coherence is 0 the factor is the identity: the spectra stay. */
static qcar_status mix(const road_tracks *t, qcar_coherence coherence, const qcar_road *road,
                       double df, size_t half, double _Complex *const *spec)
{
	const int np = t->n * (t->n - 1) / 2;
	double *rho = malloc(sizeof(double) * half * (size_t)np);
	if (!rho)
		return QCAR_ENOMEM;
	const double dn = df / road->speed_m_s;
	int q = 0;
	for (int p = 1; p < t->n; p++)
		for (int s = 0; s < p; s++, q++)
			road_coherence_grid(coherence, road->waviness, fabs(t->y_m[p] - t->y_m[s]), dn, dn, 0,
			                    half - 1, rho + (size_t)q * half);
	for (size_t j = 1; j < half; j++) {
		double r[ROAD_MAX_TRACKS][ROAD_MAX_TRACKS], l[ROAD_MAX_TRACKS][ROAD_MAX_TRACKS];
		int coherent = 0;
		q = 0;
		for (int p = 0; p < t->n; p++) {
			r[p][p] = 1.0;
			for (int s = 0; s < p; s++, q++) {
				r[p][s] = r[s][p] = rho[(size_t)q * half + j - 1];
				coherent |= r[p][s] != 0.0;
			}
		}
		if (!coherent)
			continue;
		cholesky(t->n, r, l);
		for (int p = t->n - 1; p > 0; p--) {
			double _Complex v = 0.0;
			for (int s = 0; s <= p; s++)
				v += l[p][s] * spec[s][j];
			spec[p][j] = v;
		}
	}
	free(rho);
	return QCAR_OK;
}

/* e^(-2 pi i j theta) for j = 1024 h + l as hi[h] lo[l], each computed in
 * long double from the fraction of a turn (theta = tau / (N dt) turns a
 * bin), so that no error grows with j. */
enum { ROT_LO = 1024 };

static void rotation_tables(long double theta, size_t half, double _Complex *lo,
                            double _Complex *hi)
{
	const long double two_pi = 6.283185307179586476925286766559005768L;
	for (size_t k = 0; k < ROT_LO; k++) {
		long double turns = (long double)k * theta;
		turns -= floorl(turns);
		lo[k] = CMPLX((double)cosl(two_pi * turns), -(double)sinl(two_pi * turns));
	}
	for (size_t k = 0; k <= half / ROT_LO; k++) {
		long double turns = (long double)(k * ROT_LO) * theta;
		turns -= floorl(turns);
		hi[k] = CMPLX((double)cosl(two_pi * turns), -(double)sinl(two_pi * turns));
	}
}

/* out[j] = in[j] e^(-2 pi i j theta) (j < half; out[half] = 0 as in[half]),
 * times 2 pi i f_j when rate: the road's derivative. */
static void delayed(const double _Complex *in, size_t half, const double _Complex *lo,
                    const double _Complex *hi, int shift, int rate, double df,
                    double _Complex *out)
{
	out[0] = 0.0;
	out[half] = 0.0;
	for (size_t j = 1; j < half; j++) {
		double _Complex v = in[j];
		if (shift)
			v = core_cmul(core_cmul(v, hi[j / ROT_LO]), lo[j % ROT_LO]);
		if (rate)
			v = CMPLX(-cimag(v), creal(v)) * (CORE_TWO_PI * (double)j * df);
		out[j] = v;
	}
}

/* Arrays of a half spectrum (half + 1 complex), which also hold a road
 * (n_fft + 2 doubles): the synthesis's spectra become roads as they are
 * used up, so that no more than the profiles' spectra and the roads are
 * ever held at once, less one (the first profile's spectrum becomes the
 * last road).  get takes a free one or a new one; put returns one. */
typedef struct pool {
	size_t bytes;
	int n;
	void *free[2 * QCAR_RIDE_MAX_CONTACT + ROAD_MAX_TRACKS];
} pool;

static void *pool_get(pool *p)
{
	return p->n > 0 ? p->free[--p->n] : core_fftw_alloc_huge(p->bytes);
}

static void pool_put(pool *p, void *a)
{
	p->free[p->n++] = a;
}

qcar_status road_ride_synthesise(const qcar_ride *m, const qcar_road *road,
                                 qcar_coherence coherence, const road_tracks *t,
                                 const double *tau, double dt, size_t n_fft, uint64_t seed,
                                 const int *want_rate, double **r, double **rate)
{
	const size_t half = n_fft / 2;
	const double df = 1.0 / ((double)n_fft * dt);
	pool pl = { road_ride_array_bytes(n_fft), 0, { NULL } };
	double _Complex *spec[ROAD_MAX_TRACKS] = { NULL };
	double _Complex *tables = NULL;
	qcar_status st = QCAR_ENOMEM;
	for (int c = 0; c < m->ncontact; c++)
		r[c] = rate[c] = NULL;
	for (int p = 0; p < t->n; p++)
		if (!(spec[p] = pool_get(&pl)))
			goto done;
	if (!(tables = core_fftw_alloc_complex(ROT_LO + half / ROT_LO + 1)))
		goto done;
	for (int p = 0; p < t->n; p++)
		road_sim_spectrum(road, dt, n_fft, road_track_seed(seed, p), spec[p]);
	if (coherence == QCAR_COHERENCE_ISOTROPIC && t->n > 1 && (st = mix(t, coherence, road, df,
	                                                                   half, spec)) != QCAR_OK)
		goto done;

	/* Each contact from its profile, a profile at a time.  A rate, and a
	 * contact that is not its profile's last, take a delayed copy of the
	 * profile's spectrum; the last contact takes the spectrum itself,
	 * delayed in place, and frees it. */
	for (int p = 0; p < t->n; p++)
		for (int c = 0; c < m->ncontact; c++) {
			if (t->of[c] != p)
				continue;
			int last = 1;
			for (int d = c + 1; d < m->ncontact; d++)
				last &= t->of[d] != p;
			const int shift = tau[c] != 0.0;
			if (shift)
				rotation_tables((long double)tau[c] / ((long double)n_fft * dt), half, tables,
				                tables + ROT_LO);
			double _Complex *work;
			st = QCAR_ENOMEM;
			if (want_rate[c]) {
				if (!(work = pool_get(&pl)) || !(rate[c] = pool_get(&pl)))
					goto done;
				delayed(spec[p], half, tables, tables + ROT_LO, shift, 1, df, work);
				st = core_fftw_c2r_split(n_fft, work, rate[c]);
				pool_put(&pl, work);
				if (st != QCAR_OK)
					goto done;
			}
			if (last) {
				work = spec[p];
				spec[p] = NULL;
				if (shift)
					delayed(work, half, tables, tables + ROT_LO, shift, 0, df, work);
			} else {
				if (!(work = pool_get(&pl)))
					goto done;
				delayed(spec[p], half, tables, tables + ROT_LO, shift, 0, df, work);
			}
			if (!(r[c] = pool_get(&pl))) {
				pool_put(&pl, work);
				goto done;
			}
			st = core_fftw_c2r_split(n_fft, work, r[c]);
			pool_put(&pl, work);
			if (st != QCAR_OK)
				goto done;
		}
	st = QCAR_OK;
done:
	core_fftw_free(tables);
	for (int p = 0; p < t->n; p++)
		core_fftw_free_huge(spec[p], pl.bytes);
	while (pl.n > 0)
		core_fftw_free_huge(pl.free[--pl.n], pl.bytes);
	if (st != QCAR_OK)
		for (int c = 0; c < m->ncontact; c++) {
			core_fftw_free_huge(r[c], pl.bytes);
			core_fftw_free_huge(rate[c], pl.bytes);
			r[c] = rate[c] = NULL;
		}
	return st;
}
