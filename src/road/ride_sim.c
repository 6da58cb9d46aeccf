/* ride_sim.c - route 3 on any ride model: the road of ride_synth.c, the
 * model stepped exactly (its state's deviation from the static position on
 * the road of the instant, driven by the road's slopes), each weighted row
 * through its weighting's exact step, the RMS of the stationary part with
 * its expected statistical error, and Welch estimates
 * (doc/theory-road.md, section 11). */
#include "road/road_private.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum {
	MAXC = QCAR_RIDE_MAX_CONTACT,
	MAXS = QCAR_RIDE_MAX_STATE,
	MAXO = QCAR_RIDE_MAX_OUTPUT,
	MAXR = QCAR_RIDE_ROAD_MAX_ROWS,
	MAXV = MAXS / 4,                   /* vectors of four of a state */
	MAXZ = MAXS + 2 * MAXC,            /* what an output reads: state, roads, rates */
	MAXOV = (MAXO + 3) / 4,
	BLOCK = 64                        /* samples stepped between the sums */
};

#define LOAD4(v, p) memcpy(&(v), (p), sizeof(road_v4d))
#define STORE4(p, v) memcpy((p), &(v), sizeof(road_v4d))

void qcar_ride_road_sim_free(qcar_ride_road_sim *sim)
{
	if (!sim)
		return;
	free(sim->f_hz);
	free(sim->q_psd);
	for (int r = 0; r < MAXR; r++)
		free(sim->psd[r]);
	for (int c = 0; c < MAXC; c++)
		free(sim->stretch_road[c]);
	for (int d = 0; d < QCAR_RIDE_MAX_DOF; d++)
		free(sim->stretch_dof[d]);
	memset(sim, 0, sizeof *sim);
}

/* The model's poles, eigenvalues of A (dgeev). */
static qcar_status model_poles(const qcar_ride *m, double *wr, double *wi)
{
	const int n = m->nstate;
	int lwork;
	qcar_status st = core_lapack_dgeev_lwork(n, &lwork);
	if (st != QCAR_OK)
		return st;
	double *a = malloc(sizeof(double) * (size_t)(2 * n * n + lwork));
	if (!a)
		return QCAR_ENOMEM;
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			a[j * n + i] = m->a[i * n + j];
	st = core_lapack_dgeev(n, a, wr, wi, a + n * n, a + 2 * n * n, lwork);
	free(a);
	return st;
}

/* The refusals, and what they find on the way: the record and the fastest
 * and slowest rates of the model. */
typedef struct checked {
	size_t samples, n_fft;
	double slowest_rate;     /* min -Re(pole), 1/s */
} checked;

static qcar_status check(const qcar_ride *m, const qcar_road *road,
                         const qcar_road_sim_options *o, checked *ck, qcar_error *err)
{
	core_error_clear(err);
	if (!m || !road || !o)
		return QCAR_EINVAL;
	if (!m->assembled || m->ncontact < 1)
		return core_error_set(err, QCAR_EINVAL, "model", "not assembled, or no road contact");
	qcar_status st = road_sim_check_record(o, &ck->samples, &ck->n_fft, err);
	if (st != QCAR_OK)
		return st;
	if ((st = qcar_road_check(road, err)) != QCAR_OK)
		return st;
	double wr[MAXS], wi[MAXS], fn = 0.0, slow = INFINITY;
	if ((st = model_poles(m, wr, wi)) != QCAR_OK)
		return core_error_set(err, st, "simulation", "the model's poles: %s", qcar_strerror(st));
	for (int i = 0; i < m->nstate; i++) {
		if (!(wr[i] < 0.0))
			return core_error_set(err, QCAR_ENONFINITE, "model",
			                      "a mode without damping (pole %.4g%+.4gi /s): no stationary "
			                      "random response to simulate", wr[i], wi[i]);
		slow = fmin(slow, -wr[i]);
		if (wi[i] != 0.0)
			fn = fmax(fn, hypot(wr[i], wi[i]) / CORE_TWO_PI);
	}
	ck->slowest_rate = slow;
	if ((st = road_sim_check_band(road, o->dt_s, ck->n_fft, err)) != QCAR_OK)
		return st;
	return road_sim_check_step(o->dt_s, fn, err);
}

qcar_status qcar_ride_road_sim_check(const qcar_ride *model, const qcar_road *road,
                                     const qcar_road_sim_options *options, qcar_error *err)
{
	checked ck;
	return check(model, road, options, &ck, err);
}

/* ---- the model's exact step ----
 *
 * With xi = x + A^-1 B r, the deviation of the state from the static one
 * on the road of the instant, xi' = A xi + A^-1 B r' and every output is
 * y = sc xi + g r + se r', g = sd - sc A^-1 B the static gain.  The road
 * linear between samples has a constant slope over each step, so the
 * exact step is a zero-order hold on the slope: xi <- phi xi + psi (r_k+1
 * - r_k) / dt, [phi, psi dt] from expm([[A, A^-1 B], [0, 0]] dt).  xi
 * stays of the size of the dynamic response where x follows the road
 * (doc/theory-road.md). */
typedef struct stepper {
	int ns, nc, nsv, nz, nov;
	/* modal: the state is eta = T^-1 xi in the real modal basis of A (a
	 * pair of states per complex pole pair, as Wk's step), stepped as eta
	 * <- p0 eta + p1 swap(eta) + psi d; else xi itself, by phi */
	int modal;
	road_v4d phi[MAXS * MAXV];       /* column j of phi: phi[j * nsv + v] */
	road_v4d p0[MAXV], p1[MAXV];
	road_v4d psi[MAXC * MAXV];       /* column c of psi / dt (T^-1 psi / dt when modal) */
	road_v4d out[MAXZ * MAXOV];      /* column i of the outputs' rows, [sc (sc T), g, se] */
	double ainvb[MAXS * MAXC];       /* A^-1 B, row-major */
	double t_dof[QCAR_RIDE_MAX_DOF * MAXS];   /* modal: T's rows of the DOFs */
	int rate_of[MAXC];               /* the rate's place in z, -1 when no output reads it */
} stepper;

/* The modal form of the step: A's eigenvectors (dgeev) as T = [Re v, Im v,
 * ...] for its complex pairs, then its real eigenvectors; T^-1 phi T is
 * then block diagonal, 2 x 2 blocks [[c, s], [-s, c]] e^(sigma dt) for the
 * pairs and 1 x 1 for the real poles.  What it holds outside those blocks
 * is rounding, measured against its largest entry: beyond
 * ROAD_WK_STEP_OFF_MAX (a defective or badly conditioned A) the form is
 * not taken, nor when LAPACK fails; the dense step stays.  phi and psi
 * row-major, psi already over dt; sums in long double. */
static void stepper_modal(const qcar_ride *m, stepper *s, const double *phi, const double *psi)
{
	const int n = s->ns, nc = s->nc;
	int lwork;
	if (core_lapack_dgeev_lwork(n, &lwork) != QCAR_OK)
		return;
	double *buf = malloc(sizeof(double) * (size_t)(6 * n * n + 2 * n + lwork));
	int ipiv[MAXS];
	if (!buf)
		return;
	double *a = buf, *vr = a + n * n, *t = vr + n * n, *lu = t + n * n, *tinv = lu + n * n;
	double *pt = tinv + n * n, *wr = pt + n * n, *wi = wr + n, *work = wi + n;
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			a[j * n + i] = m->a[i * n + j];   /* column-major */
	if (core_lapack_dgeev(n, a, wr, wi, vr, work, lwork) != QCAR_OK)
		goto done;
	/* T, column-major: the pairs first (dgeev gives Re v, Im v of each in
	 * two columns, wi > 0 first), then the real poles */
	int col = 0, paired_states = 0;
	for (int pass = 0; pass < 2; pass++)
		for (int j = 0; j < n; j++) {
			const int pair = wi[j] != 0.0;
			if (pair && (wi[j] < 0.0 || j + 1 >= n || wi[j + 1] != -wi[j]))
				continue;
			if (pair != (pass == 0))
				continue;
			for (int k = 0; k <= pair; k++, col++)
				memcpy(t + col * n, vr + (j + k) * n, sizeof(double) * (size_t)n);
		}
	for (int j = 0; j < n; j++)
		paired_states += wi[j] != 0.0;
	if (col != n)
		goto done;
	memcpy(lu, t, sizeof(double) * (size_t)(n * n));
	memset(tinv, 0, sizeof(double) * (size_t)(n * n));
	for (int i = 0; i < n; i++)
		tinv[i * n + i] = 1.0;
	if (core_lapack_dgesv(n, n, lu, ipiv, tinv) != QCAR_OK)
		goto done;
	/* phi T (row-major), then T^-1 phi T: its blocks */
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++) {
			long double x = 0.0L;
			for (int k = 0; k < n; k++)
				x += (long double)phi[i * n + k] * t[j * n + k];
			pt[i * n + j] = (double)x;
		}
	/* state i is of a pair when i < paired_states; two real poles share a
	 * slot of the vectors with p1 = 0 */
	double largest = 0.0, off = 0.0, p0[MAXS], p1[MAXS] = { 0 };
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++) {
			long double x = 0.0L;
			for (int k = 0; k < n; k++)
				x += (long double)tinv[k * n + i] * pt[k * n + j];
			const double v = (double)x;
			largest = fmax(largest, fabs(v));
			if (j == i)
				p0[i] = v;
			else if (j == (i ^ 1) && i < paired_states)
				p1[i] = v;
			else
				off = fmax(off, fabs(v));
		}
	if (!(off <= ROAD_WK_STEP_OFF_MAX * largest))
		goto done;
	memset(s->p0, 0, sizeof s->p0);
	memset(s->p1, 0, sizeof s->p1);
	for (int i = 0; i < n; i++) {
		s->p0[i / 4][i % 4] = p0[i];
		s->p1[i / 4][i % 4] = p1[i];
		for (int c = 0; c < nc; c++) {
			long double x = 0.0L;
			for (int k = 0; k < n; k++)
				x += (long double)tinv[k * n + i] * psi[k * nc + c];
			s->psi[c * s->nsv + i / 4][i % 4] = (double)x;
		}
	}
	for (int o = 0; o < m->noutput; o++)
		for (int j = 0; j < n; j++) {
			long double x = 0.0L;
			for (int k = 0; k < n; k++)
				x += (long double)m->output[o].sc[k] * t[j * n + k];
			s->out[j * s->nov + o / 4][o % 4] = (double)x;
		}
	for (int d = 0; d < m->ndof; d++)
		for (int j = 0; j < n; j++)
			s->t_dof[d * n + j] = t[j * n + d];
	s->modal = 1;
done:
	free(buf);
}

/* z, what the outputs read, for a sample: xi (ns, padded to 4 nsv), the
 * roads (nc), the rates that some output reads. */
static qcar_status stepper_init(const qcar_ride *m, double dt, stepper *s)
{
	const int ns = m->nstate, nc = m->ncontact, no = m->noutput;
	s->ns = ns;
	s->nc = nc;
	s->nsv = (ns + 3) / 4;
	s->nov = (no + 3) / 4;
	memset(s->phi, 0, sizeof s->phi);
	memset(s->psi, 0, sizeof s->psi);
	memset(s->out, 0, sizeof s->out);
	int nz = 4 * s->nsv + nc;
	for (int c = 0; c < nc; c++) {
		int any = 0;
		for (int o = 0; o < no; o++)
			any |= m->output[o].se[c] != 0.0;
		s->rate_of[c] = any ? nz++ : -1;
	}
	s->nz = nz;

	/* A^-1 B by one LU (column-major copies) */
	const int na = ns + nc;
	double *buf = malloc(sizeof(double) * (size_t)(ns * ns + ns * nc + 2 * na * na));
	int ipiv[MAXS];
	if (!buf)
		return QCAR_ENOMEM;
	double *lu = buf, *x = lu + ns * ns, *aug = x + ns * nc, *e = aug + na * na;
	for (int i = 0; i < ns; i++) {
		for (int j = 0; j < ns; j++)
			lu[j * ns + i] = m->a[i * ns + j];
		for (int c = 0; c < nc; c++)
			x[c * ns + i] = m->b[i * nc + c];
	}
	qcar_status st = core_lapack_dgesv(ns, nc, lu, ipiv, x);
	qcar_expm_workspace *ws = NULL;
	if (st != QCAR_OK)
		goto done;
	for (int i = 0; i < ns; i++)
		for (int c = 0; c < nc; c++)
			s->ainvb[i * nc + c] = x[c * ns + i];
	/* [[A, A^-1 B], [0, 0]] dt, row-major */
	memset(aug, 0, sizeof(double) * (size_t)(na * na));
	for (int i = 0; i < ns; i++) {
		for (int j = 0; j < ns; j++)
			aug[i * na + j] = m->a[i * ns + j] * dt;
		for (int c = 0; c < nc; c++)
			aug[i * na + ns + c] = s->ainvb[i * nc + c] * dt;
	}
	if (!(ws = qcar_expm_workspace_alloc(na))) {
		st = QCAR_ENOMEM;
		goto done;
	}
	if ((st = qcar_expm_compute(na, aug, e, NULL, ws)) != QCAR_OK)
		goto done;
	/* phi and psi / dt row-major, into lu and x (done with) */
	double *phi = lu, *psi = x;
	for (int i = 0; i < ns; i++) {
		for (int j = 0; j < ns; j++)
			phi[i * ns + j] = s->phi[j * s->nsv + i / 4][i % 4] = e[i * na + j];
		for (int c = 0; c < nc; c++)
			psi[i * nc + c] = s->psi[c * s->nsv + i / 4][i % 4] = e[i * na + ns + c] / dt;
	}
	/* the outputs' rows on z */
	for (int o = 0; o < no; o++) {
		const qcar_ride_output *out = &m->output[o];
		for (int i = 0; i < ns; i++)
			s->out[i * s->nov + o / 4][o % 4] = out->sc[i];
		for (int c = 0; c < nc; c++) {
			long double g = out->sd[c];
			for (int i = 0; i < ns; i++)
				g -= (long double)out->sc[i] * s->ainvb[i * nc + c];
			s->out[(4 * s->nsv + c) * s->nov + o / 4][o % 4] = (double)g;
			if (s->rate_of[c] >= 0)
				s->out[s->rate_of[c] * s->nov + o / 4][o % 4] = out->se[c];
		}
	}
	s->modal = 0;
	stepper_modal(m, s, phi, psi);
done:
	qcar_expm_workspace_free(ws);
	free(buf);
	return st;
}

qcar_status road_ride_step_form(const qcar_ride *m, double dt, int *modal)
{
	stepper *s = aligned_alloc(32, (sizeof *s + 31) / 32 * 32);
	if (!s)
		return QCAR_ENOMEM;
	const qcar_status st = stepper_init(m, dt, s);
	*modal = s->modal;
	free(s);
	return st;
}

/* body for v = 0 .. n - 1, n <= 4 a constant where it is inlined:
 * unrolled by hand (GCC's -O2 does not unroll loops that grow the code),
 * so that the accumulators indexed by v stay in registers. */
#define EACH4(n, v, ...)                                       \
	do {                                                       \
		{ const int v = 0; if (v < (n)) { __VA_ARGS__ } }      \
		{ const int v = 1; if (v < (n)) { __VA_ARGS__ } }      \
		{ const int v = 2; if (v < (n)) { __VA_ARGS__ } }      \
		{ const int v = 3; if (v < (n)) { __VA_ARGS__ } }      \
	} while (0)

/* Vectors v0 .. v0 + n - 1 of a product sum_j col[j] x[j] over the
 * columns j < nx of col (col[j * stride + v]) plus, where nu > 0,
 * sum_c u_col[c] u[c]: into dst[4 v0 ..].  Two accumulators per vector
 * (the even and the odd columns) halve the chain of dependent sums. */
static inline __attribute__((always_inline)) void
product(const int n, int v0, int stride, const road_v4d *restrict col, int nx,
        const double *restrict x, const road_v4d *restrict u_col, int nu,
        const double *restrict u, double *restrict dst)
{
	road_v4d a0[4], a1[4];
	col += v0;
	u_col += v0;
	EACH4(n, v, a0[v] = col[v] * x[0]; a1[v] = col[stride + v] * x[1];);
	int j = 2;
	for (; j + 1 < nx; j += 2) {
		const double e = x[j], o = x[j + 1];
		EACH4(n, v, a0[v] += col[j * stride + v] * e; a1[v] += col[(j + 1) * stride + v] * o;);
	}
	if (j < nx) {
		const double e = x[j];
		EACH4(n, v, a0[v] += col[j * stride + v] * e;);
	}
	for (int c = 0; c < nu; c++) {
		const double e = u[c];
		EACH4(n, v, a1[v] += u_col[c * stride + v] * e;);
	}
	EACH4(n, v, const road_v4d t = a0[v] + a1[v]; STORE4(dst + 4 * (v0 + v), t););
}

/* product() over all nv vectors, four at a time. */
static inline __attribute__((always_inline)) void
products(int nv, const road_v4d *restrict col, int nx, const double *restrict x,
         const road_v4d *restrict u_col, int nu, const double *restrict u, double *restrict dst)
{
	int v0 = 0;
	for (; v0 + 4 <= nv; v0 += 4)
		product(4, v0, nv, col, nx, x, u_col, nu, u, dst);
	switch (nv - v0) {
	case 1: product(1, v0, nv, col, nx, x, u_col, nu, u, dst); break;
	case 2: product(2, v0, nv, col, nx, x, u_col, nu, u, dst); break;
	case 3: product(3, v0, nv, col, nx, x, u_col, nu, u, dst); break;
	default: break;
	}
}

/* Vectors v0 .. v0 + n - 1 of the modal step from x into dst: p0 x + p1
 * swap(x) + sum_c psi_c d_c, the pairs of states within a vector. */
static inline __attribute__((always_inline)) void
modal_step(const int n, int v0, const stepper *restrict s, const double *restrict x,
           const double *restrict d, double *restrict dst)
{
	const int nsv = s->nsv;
	road_v4d u[4];
	EACH4(n, v, u[v] = s->psi[v0 + v] * d[0];);
	for (int c = 1; c < s->nc; c++) {
		const double e = d[c];
		EACH4(n, v, u[v] += s->psi[c * nsv + v0 + v] * e;);
	}
	EACH4(n, v, road_v4d e; LOAD4(e, x + 4 * (v0 + v));
	      const road_v4d t = (s->p0[v0 + v] * e + s->p1[v0 + v] * ROAD_SWAP_PAIRS(e)) + u[v];
	      STORE4(dst + 4 * (v0 + v), t););
}

static inline __attribute__((always_inline)) void
modal_steps(const stepper *restrict s, const double *restrict x, const double *restrict d,
            double *restrict dst)
{
	int v0 = 0;
	for (; v0 + 4 <= s->nsv; v0 += 4)
		modal_step(4, v0, s, x, d, dst);
	switch (s->nsv - v0) {
	case 1: modal_step(1, v0, s, x, d, dst); break;
	case 2: modal_step(2, v0, s, x, d, dst); break;
	case 3: modal_step(3, v0, s, x, d, dst); break;
	default: break;
	}
}

/* One block: the rows z[i] = [xi, r, r'] at samples k0 + i (z[0]'s xi
 * from *xi), xi stepped after each of the first `steps` rows on the
 * slopes of the roads, the last one's successor back into *xi; the
 * outputs y[i][0 .. 4 nov) from z[i]. */
#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
static void step_block(const stepper *s, double *xi, size_t k0, size_t count, size_t steps,
                       const double *const *r, const double *const *rate, double *restrict z,
                       double *restrict y)
{
	const int nz = s->nz, nc = s->nc, base = 4 * s->nsv;
	memcpy(z, xi, sizeof(double) * (size_t)base);
	for (size_t i = 0; i < count; i++) {
		double *zi = z + i * (size_t)nz;
		const size_t k = k0 + i;
		for (int c = 0; c < nc; c++) {
			zi[base + c] = r[c][k];
			if (s->rate_of[c] >= 0)
				zi[s->rate_of[c]] = rate[c][k];
		}
		if (i < steps) {
			double d[MAXC];
			for (int c = 0; c < nc; c++)
				d[c] = r[c][k + 1] - r[c][k];
			double *next = i + 1 < count ? zi + nz : xi;
			if (s->modal)
				modal_steps(s, zi, d, next);
			else
				products(s->nsv, s->phi, s->ns, zi, s->psi, nc, d, next);
		}
	}
	const int nu = nz - base;
	const road_v4d *out_u = s->out + base * s->nov;
	for (size_t i = 0; i < count; i++)
		products(s->nov, s->out, s->ns, z + i * (size_t)nz, out_u, nu, z + i * (size_t)nz + base,
		         y + i * (size_t)(4 * s->nov));
}

/* sum[4 w + l] += the sum over i < count of y[i * stride + 4 w + l]^2,
 * for w < nv: each sum in the order of the samples. */
#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
static void add_squares(int nv, size_t count, const double *y, size_t stride, double *sum)
{
	for (int w = 0; w < nv; w++) {
		road_v4d acc = { 0.0, 0.0, 0.0, 0.0 };
		for (size_t i = 0; i < count; i++) {
			road_v4d v;
			LOAD4(v, y + i * stride + 4 * (size_t)w);
			acc += v * v;
		}
		for (int l = 0; l < 4; l++)
			sum[4 * w + l] += acc[l];
	}
}

/* ---- the run ---- */

typedef struct run {
	const qcar_ride *m;
	stepper *s;
	int nrows;
	qcar_ride_row rows[MAXR];
	int nw;                          /* weighted rows */
	int w_row[MAXO];
	road_wk_step wstep[MAXO];
	double wx[MAXO + 3][QCAR_WK_NSTATE], wu[MAXO + 3];   /* three spare */
	double sum[MAXR];                /* the WEIGHTED rows' sums of squares over the kept samples */
	double out_sum[4 * MAXOV];       /* each output's (and the padding's) */
	size_t samples, skip, kept;
	road_welch_stream welch;
	double *welch_sum[MAXR + 1];
	int welching, front;
	size_t n_stretch;
	double *const *stretch_dof;
} run;

/* The rows of one block into the sums, the Welch buffers and the stretch. */
static void take_block(run *u, size_t k0, size_t count, const double *z, const double *y,
                       double *const *wy, const double *const *r)
{
	const stepper *s = u->s;
	const int nop = 4 * s->nov;
	const size_t i0 = k0 >= u->skip ? 0 : u->skip - k0 < count ? u->skip - k0 : count;
	/* the weightings four at a time; a group short of four fills its lanes
	 * with copies of its first filter on spare states and outputs */
	for (int q0 = 0; q0 < u->nw; q0 += 4) {
		const road_wk_step *f[4];
		const double *in[4];
		double *o[4];
		for (int l = 0; l < 4; l++) {
			const int q = q0 + l < u->nw ? q0 + l : q0;
			f[l] = &u->wstep[q];
			in[l] = y + u->rows[u->w_row[q]].output;
			o[l] = wy[q0 + l];
		}
		road_wk_step_run4(f, u->wx + q0, u->wu + q0, k0 == 0, count, in, (size_t)nop, o);
	}
	if (i0 == count)
		return;
	/* every output's sum of squares, four outputs a vector; the weighted
	 * rows' four samples a vector */
	add_squares(s->nov, count - i0, y + i0 * (size_t)nop, (size_t)nop, u->out_sum);
	for (int q = 0; q < u->nw; q++) {
		const size_t n4 = (count - i0) / 4 * 4;
		double acc[4] = { 0.0, 0.0, 0.0, 0.0 }, tail = 0.0;
		add_squares(1, n4 / 4, wy[q] + i0, 4, acc);
		for (size_t i = i0 + n4; i < count; i++)
			tail += wy[q][i] * wy[q][i];
		u->sum[u->w_row[q]] += ((acc[0] + acc[1]) + (acc[2] + acc[3])) + tail;
	}
	/* the stretch: each DOF's displacement x = xi - A^-1 B r */
	for (size_t i = i0; i < count && u->kept + (i - i0) < u->n_stretch; i++) {
		const double *zi = z + i * (size_t)s->nz;
		for (int d = 0; d < u->m->ndof; d++) {
			double v = 0.0;
			if (s->modal)
				for (int j = 0; j < s->ns; j++)
					v += s->t_dof[d * s->ns + j] * zi[j];
			else
				v = zi[d];
			for (int c = 0; c < s->nc; c++)
				v -= s->ainvb[d * s->nc + c] * r[c][k0 + i];
			u->stretch_dof[d][u->kept + (i - i0)] = v;
		}
	}
	if (u->welching) {
		const double *sig[MAXR + 1];
		size_t stride[MAXR + 1];
		size_t n = 0;
		for (int g = 0; g < u->nrows; g++) {
			const qcar_ride_row *row = &u->rows[g];
			if (row->kind == QCAR_RIDE_ROW_OUTPUT) {
				sig[n] = y + i0 * (size_t)nop + (size_t)row->output;
				stride[n++] = (size_t)nop;
			} else if (row->kind == QCAR_RIDE_ROW_WEIGHTED) {
				for (int q = 0; q < u->nw; q++)
					if (u->w_row[q] == g)
						sig[n] = wy[q] + i0;
				stride[n++] = 1;
			}
		}
		sig[n] = r[u->front] + k0 + i0;
		stride[n++] = 1;
		road_welch_stream_push(&u->welch, count - i0, sig, stride);
	}
	u->kept += count - i0;
}

static qcar_status run_model(run *u, const double *const *r, const double *const *rate)
{
	const stepper *s = u->s;
	double *z = malloc(sizeof(double) * BLOCK * (size_t)s->nz);
	double *y = malloc(sizeof(double) * BLOCK * (size_t)(4 * s->nov));
	const int nw4 = (u->nw + 3) / 4 * 4;
	double *wbuf = malloc(sizeof(double) * BLOCK * (size_t)(nw4 > 0 ? nw4 : 1));
	double *wy[MAXO + 3];
	double xi[MAXS] = { 0 };   /* at rest on the road at t = 0 */
	if (!z || !y || !wbuf) {
		free(z);
		free(y);
		free(wbuf);
		return QCAR_ENOMEM;
	}
	for (int q = 0; q < nw4; q++)
		wy[q] = wbuf + (size_t)q * BLOCK;
	for (size_t k0 = 0; k0 < u->samples; k0 += BLOCK) {
		const size_t count = u->samples - k0 < BLOCK ? u->samples - k0 : BLOCK;
		const size_t steps = k0 + count < u->samples ? count : count - 1;
		step_block(s, xi, k0, count, steps, r, rate, z, y);
		take_block(u, k0, count, z, y, wy, r);
	}
	free(z);
	free(y);
	free(wbuf);
	for (int i = 0; i < s->ns; i++)
		if (!isfinite(xi[i]))
			return QCAR_ENONFINITE;
	return QCAR_OK;
}

/* The one-sided cross-spectrum of rows a and b (OUTPUT or WEIGHTED) at
 * one frequency: g W_a W_b^* sum_pq rho_pq Y_a,p Y_b,q^*, Y_o,p the
 * response of output o to profile p (its contacts at their delays). */
static double complex cross(const road_tracks *t, double rho[ROAD_MAX_TRACKS][ROAD_MAX_TRACKS],
                            const double complex *yp, const qcar_ride_row *rows,
                            const double complex *wgt, double g, int a, int b)
{
	double complex s = 0.0;
	const int oa = rows[a].output, ob = rows[b].output;
	for (int p = 0; p < t->n; p++)
		for (int q = 0; q < t->n; q++)
			s += rho[p][q] * yp[oa * t->n + p] * conj(yp[ob * t->n + q]);
	return s * g * wgt[a] * conj(wgt[b]);
}

/* ---- the expected statistical error ----
 *
 * sd(rms) = sqrt(integral G_y^2 df / T) / (2 rms) for each row (road.h,
 * route 3); for a comfort row's a_v^2 = sum k_i^2 m_i, m_i the mean
 * squares of its rows, Var = (1 / T) sum_ij k_i^2 k_j^2 integral
 * |G_ij|^2 df with G_ij their cross-spectra, and sd(a_v) = sqrt(Var) /
 * (2 a_v).  Each PSD in units of the variance (as the quarter car's),
 * log trapezoid over the band.  A row cancelled to rounding
 * (ROAD_SIM_CANCELLED) has sd 0. */
static qcar_status expected_errors(const qcar_ride *m, int modal, const qcar_road *band,
                                   qcar_coherence coherence, const road_tracks *t,
                                   const double *tau, const qcar_ride_row *rows, int nrows,
                                   const double *rms_band, double record_s, double *rms_sd)
{
	const int nc = m->ncontact, no = m->noutput, np = QCAR_ROAD_SIM_ERR_POINTS;
	const double v = band->speed_m_s;
	const double lo = band->band_lo_cyc_m * v, hi = band->band_hi_cyc_m * v;
	const double step = log(hi / lo) / (np - 1);
	/* a comfort row's rows (their weighted ones) and factors squared */
	int src[MAXR][MAXO];
	double k2[MAXR][MAXO];
	for (int r = 0; r < nrows; r++) {
		if (rows[r].kind != QCAR_RIDE_ROW_COMFORT)
			continue;
		const qcar_ride_comfort *cg = &m->comfort[rows[r].comfort];
		for (int a = 0; a < cg->n; a++) {
			src[r][a] = -1;
			for (int b = 0; b < nrows; b++)
				if (rows[b].output == cg->output[a] &&
				    (src[r][a] < 0 || rows[b].kind == QCAR_RIDE_ROW_WEIGHTED))
					src[r][a] = b;
			const double k = m->output[cg->output[a]].factor.value;
			k2[r][a] = k * k;
		}
	}
	/* the modal form where the model's step is modal, else (a defective
	 * or badly conditioned A) the closed one */
	qcar_ride_freq *fr = NULL;
	qcar_status st = modal ? qcar_ride_freq_alloc(m, &fr) : QCAR_OK;
	if (st != QCAR_OK && st != QCAR_ELAPACK)
		return st;
	double complex *h = malloc(sizeof(double complex) * (size_t)(no * nc + no * t->n));
	if (!h) {
		qcar_ride_freq_free(fr);
		return QCAR_ENOMEM;
	}
	double complex *yp = h + no * nc;     /* each output's response to each profile */
	/* the profiles' coherence on the grid, pair by pair */
	const int npair = t->n * (t->n - 1) / 2;
	double *rho_grid = malloc(sizeof(double) * (size_t)(np * (npair > 0 ? npair : 1)));
	if (!rho_grid) {
		free(h);
		qcar_ride_freq_free(fr);
		return QCAR_ENOMEM;
	}
	for (int p = 1, q = 0; p < t->n; p++)
		for (int s = 0; s < p; s++, q++)
			road_coherence_grid(coherence, band->waviness, fabs(t->y_m[p] - t->y_m[s]), lo / v,
			                    step, 1, (size_t)np, rho_grid + (size_t)q * (size_t)np);
	double integral[MAXR] = { 0 }, own[MAXR] = { 0 };
	for (int i = 0; i < np; i++) {
		const double f = lo * exp(step * i), w = CORE_TWO_PI * f;
		const double weight = (i == 0 || i == np - 1 ? 0.5 : 1.0) * step * f;
		if ((st = fr ? qcar_ride_freq_eval(fr, f, h) : qcar_ride_freq_closed(m, f, h)) != QCAR_OK)
			break;
		const double g = qcar_road_psd_temporal(band, f);
		double rho[ROAD_MAX_TRACKS][ROAD_MAX_TRACKS];
		for (int p = 0, q = 0; p < t->n; p++) {
			rho[p][p] = 1.0;
			for (int s = 0; s < p; s++, q++)
				rho[p][s] = rho[s][p] = rho_grid[(size_t)q * (size_t)np + (size_t)i];
		}
		double complex delay[MAXC];
		for (int c = 0; c < nc; c++)
			delay[c] = CMPLX(cos(w * tau[c]), -sin(w * tau[c]));
		for (int o = 0; o < no; o++) {
			for (int p = 0; p < t->n; p++)
				yp[o * t->n + p] = 0.0;
			for (int c = 0; c < nc; c++)
				yp[o * t->n + t->of[c]] += core_cmul(h[o * nc + c], delay[c]);
		}
		double complex wgt[MAXR];
		for (int r = 0; r < nrows; r++) {
			const qcar_ride_row *row = &rows[r];
			wgt[r] = row->kind == QCAR_RIDE_ROW_WEIGHTED ? qcar_weight_eval(row->weight, f) : 1.0;
			if (row->kind == QCAR_RIDE_ROW_COMFORT)
				continue;
			/* what the contacts give each on its own */
			double sq = 0.0;
			for (int c = 0; c < nc; c++) {
				const double complex x = h[row->output * nc + c];
				sq += creal(x) * creal(x) + cimag(x) * cimag(x);
			}
			own[r] += weight * g * sq * (creal(wgt[r]) * creal(wgt[r]) +
			                             cimag(wgt[r]) * cimag(wgt[r]));
			const double var = rms_band[r] * rms_band[r];
			const double p = var > 0.0 ? creal(cross(t, rho, yp, rows, wgt, g, r, r)) / var : 0.0;
			integral[r] += weight * p * p;
		}
		for (int r = 0; r < nrows; r++) {
			const double av2 = rms_band[r] * rms_band[r];
			if (rows[r].kind != QCAR_RIDE_ROW_COMFORT || !(av2 > 0.0))
				continue;
			const int n = m->comfort[rows[r].comfort].n;
			double sum = 0.0;
			for (int a = 0; a < n; a++)
				for (int b = 0; b < n; b++) {
					const double complex x =
						cross(t, rho, yp, rows, wgt, g, src[r][a], src[r][b]) / av2;
					sum += k2[r][a] * k2[r][b] * (creal(x) * creal(x) + cimag(x) * cimag(x));
				}
			integral[r] += weight * sum;
		}
	}
	free(h);
	free(rho_grid);
	qcar_ride_freq_free(fr);
	if (st != QCAR_OK)
		return st;
	for (int r = 0; r < nrows; r++)
		if (rows[r].kind == QCAR_RIDE_ROW_COMFORT)
			for (int a = 0; a < m->comfort[rows[r].comfort].n; a++)
				own[r] += k2[r][a] * own[src[r][a]];
	for (int r = 0; r < nrows; r++) {
		const double var = rms_band[r] * rms_band[r];
		const int cancelled = !(var > ROAD_SIM_CANCELLED * DBL_EPSILON * own[r]);
		rms_sd[r] = !cancelled && isfinite(var) ? 0.5 * rms_band[r] * sqrt(integral[r] / record_s)
		                                        : 0.0;
	}
	return QCAR_OK;
}

/* ---- the route ---- */

/* The model as simulated, for the exact RMS of its band: the quadrature
 * takes two contacts on different tracks at their own distance apart,
 * which two profiles cannot be when a track's contacts lie at different
 * places (the full car's front and rear tracks differ); the simulation
 * puts each track at the mean place of its contacts.  *placed is a copy
 * with every contact at its track's place, NULL when that is the model
 * itself (one profile, no isotropic coherence, or contacts already so). */
static qcar_status placed_on_tracks(const qcar_ride *m, qcar_coherence coherence,
                                    const road_tracks *t, qcar_ride **placed)
{
	*placed = NULL;
	if (coherence != QCAR_COHERENCE_ISOTROPIC || t->n < 2)
		return QCAR_OK;
	int moved = 0;
	for (int c = 0; c < m->ncontact; c++)
		moved |= m->contact[c].y.value != t->y_m[t->of[c]];
	if (!moved)
		return QCAR_OK;
	qcar_ride *copy = qcar_ride_alloc();
	if (!copy || qcar_ride_copy(copy, m) != QCAR_OK) {
		qcar_ride_free(copy);
		return QCAR_ENOMEM;
	}
	/* a contact's place enters no matrix: only the delays (x) and the
	 * coherence (y) read it */
	for (int c = 0; c < m->ncontact; c++)
		copy->contact[c].y.value = t->y_m[t->of[c]];
	*placed = copy;
	return QCAR_OK;
}

/* The PSD arrays of *out (OUTPUT and WEIGHTED rows in order, then the
 * road at the foremost contact) and the stream that sums into them. */
static qcar_status welch_prepare(run *u, qcar_ride_road_sim *out, double dt, size_t kept,
                                 qcar_error *err)
{
	const size_t l = road_sim_welch_segment(dt, kept);
	if (kept < l)
		return core_error_set(err, QCAR_ERANGE, "duration", "too short for a Welch estimate");
	out->segment = l;
	out->n_psd = l / 2;
	size_t n = 0;
	int ok = (out->f_hz = malloc(out->n_psd * sizeof *out->f_hz)) != NULL;
	for (int g = 0; g < u->nrows && ok; g++)
		if (u->rows[g].kind != QCAR_RIDE_ROW_COMFORT)
			ok = (u->welch_sum[n++] = out->psd[g] = calloc(out->n_psd, sizeof(double))) != NULL;
	ok = ok && (u->welch_sum[n++] = out->q_psd = calloc(out->n_psd, sizeof(double))) != NULL;
	if (!ok)
		return core_error_set(err, QCAR_ENOMEM, "welch", "out of memory");
	for (size_t i = 0; i < out->n_psd; i++)
		out->f_hz[i] = (double)(i + 1) / ((double)l * dt);
	qcar_status st = road_welch_stream_init(&u->welch, l, n, u->welch_sum);
	if (st != QCAR_OK)
		return core_error_set(err, st, "welch", "%s", qcar_strerror(st));
	u->welching = 1;
	return QCAR_OK;
}

qcar_status qcar_ride_road_simulate(const qcar_ride *model, const qcar_road *road,
                                    qcar_coherence coherence,
                                    const qcar_road_sim_options *options,
                                    qcar_ride_road_sim *out, qcar_error *err)
{
	core_error_clear(err);
	if (!out)
		return QCAR_EINVAL;
	memset(out, 0, sizeof *out);
	if (!model || !road || !options || (int)coherence < 0 || coherence > QCAR_COHERENCE_IDENTICAL)
		return QCAR_EINVAL;
	checked ck;
	qcar_status st = check(model, road, options, &ck, err);
	if (st != QCAR_OK)
		return st;
	const qcar_ride *m = model;
	const double dt = options->dt_s;
	const int nc = m->ncontact;
	run *u = calloc(1, sizeof *u);
	stepper *s = aligned_alloc(32, (sizeof *s + 31) / 32 * 32);
	qcar_ride *placed = NULL;
	double *r[MAXC] = { NULL }, *rate[MAXC] = { NULL };
	const size_t r_bytes = road_ride_array_bytes(ck.n_fft);
	if (!u || !s) {
		st = core_error_set(err, QCAR_ENOMEM, "simulation", "out of memory");
		goto done;
	}
	u->m = m;
	u->s = s;
	u->nrows = qcar_ride_road_rows(m, u->rows);
	out->nrows = u->nrows;
	out->dt_s = dt;

	/* the transient: 30 of the slowest time constants of the model and of
	 * the weightings of its rows */
	double slow = ck.slowest_rate;
	for (int g = 0; g < u->nrows; g++) {
		if (u->rows[g].kind != QCAR_RIDE_ROW_WEIGHTED)
			continue;
		qcar_weight_ss ws;
		qcar_weight_state_space(u->rows[g].weight, &ws);
		for (int i = 0; i < ws.n; i++)
			slow = fmin(slow, -ws.a[i][i]);
		u->w_row[u->nw] = g;
		if ((st = road_weight_step_init(u->rows[g].weight, dt, &u->wstep[u->nw])) != QCAR_OK) {
			core_error_set(err, st, "weighting", "the discretisation of %s failed",
			               qcar_weighting_name(u->rows[g].weight));
			goto done;
		}
		u->nw++;
	}
	out->settle_s = QCAR_ROAD_SIM_SETTLE_TAUS / slow;
	u->samples = ck.samples;
	u->skip = (size_t)ceil(out->settle_s / dt);
	if (u->skip + 2 > u->samples) {
		st = core_error_set(err, QCAR_ERANGE, "duration",
		                    "shorter than the transient discarded from the record (%.3g s)",
		                    out->settle_s);
		goto done;
	}
	out->samples = ck.samples;
	out->n_fft = ck.n_fft;
	out->f_lo_hz = 1.0 / ((double)ck.n_fft * dt);
	out->f_hi_hz = (double)(ck.n_fft / 2 - 1) * out->f_lo_hz;
	if ((st = stepper_init(m, dt, s)) != QCAR_OK) {
		core_error_set(err, st, "simulation", "the discretisation of the model failed: %s",
		               qcar_strerror(st));
		goto done;
	}

	/* the road */
	double tau[MAXC];
	road_tracks tracks;
	qcar_ride_delays(m, road->speed_m_s, tau);
	road_tracks_of(m, coherence, &tracks);
	int want_rate[MAXC];
	for (int c = 0; c < nc; c++)
		want_rate[c] = s->rate_of[c] >= 0;
	/* the foremost contact, whose road Welch estimates */
	u->front = 0;
	while (tau[u->front] != 0.0)
		u->front++;
	if ((st = road_ride_synthesise(m, road, coherence, &tracks, tau, dt, ck.n_fft,
	                               options->seed, want_rate, r, rate)) != QCAR_OK) {
		core_error_set(err, st, "synthesis", st == QCAR_ENOMEM ? "out of memory"
		                                                       : "FFTW could not make a plan");
		goto done;
	}

	/* the stretch for a plot, and Welch */
	const size_t kept = u->samples - u->skip;
	u->n_stretch = kept < QCAR_ROAD_SIM_STRETCH ? kept : QCAR_ROAD_SIM_STRETCH;
	out->n_stretch = u->n_stretch;
	out->stretch_t0_s = (double)u->skip * dt;
	for (int c = 0; c < nc; c++)
		if (!(out->stretch_road[c] = malloc(u->n_stretch * sizeof(double)))) {
			st = core_error_set(err, QCAR_ENOMEM, "simulation", "out of memory");
			goto done;
		}
	for (int d = 0; d < m->ndof; d++)
		if (!(out->stretch_dof[d] = malloc(u->n_stretch * sizeof(double)))) {
			st = core_error_set(err, QCAR_ENOMEM, "simulation", "out of memory");
			goto done;
		}
	u->stretch_dof = out->stretch_dof;
	if (options->welch) {
		if ((st = welch_prepare(u, out, dt, kept, err)) != QCAR_OK)
			goto done;
	}

	if ((st = run_model(u, (const double *const *)r, (const double *const *)rate)) != QCAR_OK) {
		core_error_set(err, st, "simulation", "the response is not finite");
		goto done;
	}
	for (int c = 0; c < nc; c++)
		memcpy(out->stretch_road[c], r[c] + u->skip, u->n_stretch * sizeof(double));
	out->record_s = (double)u->kept * dt;
	for (int g = 0; g < u->nrows; g++)
		out->rms[g] = sqrt((u->rows[g].kind == QCAR_RIDE_ROW_OUTPUT ? u->out_sum[u->rows[g].output]
		                                                            : u->sum[g]) /
		                   (double)u->kept);
	qcar_ride_road_comfort(m, u->rows, u->nrows, out->rms);
	if (u->welching)
		road_welch_stream_finish(&u->welch, dt);
	out->segments = u->welch.segments;

	/* What the realisation estimates: the response to the synthesised band. */
	qcar_road band = *road;
	band.band_lo_cyc_m = fmax(road->band_lo_cyc_m, out->f_lo_hz / road->speed_m_s);
	band.band_hi_cyc_m = fmin(road->band_hi_cyc_m, out->f_hi_hz / road->speed_m_s);
	if (band.band_hi_cyc_m > band.band_lo_cyc_m) {
		qcar_ride_road_quad quad;
		const qcar_ride *as_simulated = m;
		if ((st = placed_on_tracks(m, coherence, &tracks, &placed)) != QCAR_OK) {
			core_error_set(err, st, "quadrature", "out of memory");
			goto done;
		}
		if (placed)
			as_simulated = placed;
		st = qcar_ride_road_quadrature(as_simulated, &band, coherence, &quad);
		/* A defective A has no modal form for the quadrature: the band's
		 * exact RMS and z are then unknown (NaN), the expected error is
		 * judged against the simulated RMS itself. */
		const int exact = st == QCAR_OK;
		if (!exact && st != QCAR_ELAPACK) {
			core_error_set(err, st, "quadrature", "the band of the realisation: %s",
			               qcar_strerror(st));
			goto done;
		}
		st = QCAR_OK;
		for (int g = 0; g < u->nrows; g++)
			out->rms_band[g] = exact ? quad.rms[g] : NAN;
		if ((st = expected_errors(m, s->modal, &band, coherence, &tracks, tau, u->rows, u->nrows,
		                          exact ? out->rms_band : out->rms, out->record_s,
		                          out->rms_sd)) != QCAR_OK) {
			core_error_set(err, st, "simulation", "the expected error: %s", qcar_strerror(st));
			goto done;
		}
		for (int g = 0; g < u->nrows; g++)
			out->z[g] = !exact ? NAN
			          : out->rms_sd[g] > 0.0 ? (out->rms[g] - out->rms_band[g]) / out->rms_sd[g]
			                                 : 0.0;
	}
done:
	for (int c = 0; c < nc; c++) {
		core_fftw_free_huge(r[c], r_bytes);
		core_fftw_free_huge(rate[c], r_bytes);
	}
	if (u)
		road_welch_stream_free(&u->welch);
	qcar_ride_free(placed);
	free(u);
	free(s);
	return st;
}
