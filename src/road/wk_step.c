/* wk_step.c - an ISO 2631-1 weighting (Wk first, hence the name) stepped
 * exactly in time, for an input linear between samples, in the real modal
 * form of its state matrix (doc/theory-road.md, "Wk in the time domain"). */
#include "road/road_private.h"

#include <math.h>
#include <string.h>

enum { N = QCAR_WK_NSTATE, NA = QCAR_WK_NSTATE + 2 };

/* The exact first-order-hold step of the realisation x' = A x + b u,
 * y = c x (its n states): x <- phi x + g0 u_prev + g1 u, from one matrix
 * exponential, expm([[A, b, 0], [0, 0, 1/dt], [0, 0, 0]] dt) = [[phi,
 * G0 + g1, g1], ...] (row-major, phi[i][j]). */
static qcar_status foh(double dt, const qcar_weight_ss *ss, double phi[N][N], double g0[N],
                       double g1[N])
{
	const int n = ss->n, na = n + 2;
	double m[NA * NA] = { 0 }, e[NA * NA];
	for (int i = 0; i < n; i++) {
		for (int j = 0; j < n; j++)
			m[i * na + j] = ss->a[i][j] * dt;
		m[i * na + n] = ss->b[i] * dt;
	}
	m[n * na + n + 1] = 1.0;
	qcar_expm_workspace *ws = qcar_expm_workspace_alloc(na);
	if (!ws)
		return QCAR_ENOMEM;
	qcar_status st = qcar_expm_compute(na, m, e, NULL, ws);
	qcar_expm_workspace_free(ws);
	if (st != QCAR_OK)
		return st;
	for (int i = 0; i < n; i++) {
		for (int j = 0; j < n; j++)
			phi[i][j] = e[i * na + j];
		g1[i] = e[i * na + n + 1];
		g0[i] = e[i * na + n] - g1[i];
	}
	return QCAR_OK;
}

qcar_status road_wk_step_init(double dt, road_wk_step *f)
{
	return road_weight_step_init(QCAR_WEIGHT_WK, dt, f);
}

qcar_status road_weight_step_init(qcar_weighting w, double dt, road_wk_step *f)
{
	if (!f || !isfinite(dt) || !(dt > 0.0))
		return QCAR_EINVAL;
	memset(f, 0, sizeof *f);
	qcar_weight_ss wk;
	if (w == QCAR_WEIGHT_NONE || qcar_weight_state_space(w, &wk) != QCAR_OK)
		return QCAR_EINVAL;
	/* the states past n (a weighting of 6) stay 0: coefficients 0 */
	const int n = wk.n;
	double phi[N][N], g0[N], g1[N];
	qcar_status st = foh(dt, &wk, phi, g0, g1);
	if (st != QCAR_OK)
		return st;

	/* A's eigenvectors: for a pair sigma +- j omega with vector vr + j vi,
	 * A vr = sigma vr - omega vi and A vi = omega vr + sigma vi, so in the
	 * basis T = [vr vi ...] every pair is the block [[sigma, omega],
	 * [-omega, sigma]], and so is phi's (e^(sigma dt) times a rotation). */
	double a[N * N], wr[N], wi[N], t[N * N], work[64 * N];   /* column-major, n x n */
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			a[j * n + i] = wk.a[i][j];
	/* dgeev takes any workspace of 4 n or more, and blocks with more */
	int lwork;
	if ((st = core_lapack_dgeev_lwork(n, &lwork)) != QCAR_OK)
		return st;
	if (lwork > 64 * N)
		lwork = 64 * N;
	if ((st = core_lapack_dgeev(n, a, wr, wi, t, work, lwork)) != QCAR_OK)
		return st;
	for (int k = 0; k < n; k += 2)
		if (!(wi[k] > 0.0) || wi[k + 1] != -wi[k])
			return QCAR_ELAPACK;   /* every section of a weighting has complex poles */
	/* T^-1 from T, by one solve with the identity. */
	double lu[N * N], tinv[N * N] = { 0 };
	int ipiv[N];
	memcpy(lu, t, sizeof(double) * (size_t)(n * n));
	for (int i = 0; i < n; i++)
		tinv[i * n + i] = 1.0;
	if ((st = core_lapack_dgesv(n, n, lu, ipiv, tinv)) != QCAR_OK)
		return st;
	/* phi in the modal basis, T^-1 phi T: its blocks; what lies outside
	 * them is rounding, measured into f->off. */
	double pt[N][N];   /* phi T */
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++) {
			long double s = 0.0L;
			for (int k = 0; k < n; k++)
				s += (long double)phi[i][k] * t[j * n + k];
			pt[i][j] = (double)s;
		}
	double largest = 0.0, off = 0.0;
	for (int i = 0; i < n; i++) {
		long double s0 = 0.0L, s1 = 0.0L, c = 0.0L;
		for (int k = 0; k < n; k++) {
			s0 += (long double)tinv[k * n + i] * g0[k];
			s1 += (long double)tinv[k * n + i] * g1[k];
			c += (long double)wk.c[k] * t[i * n + k];
		}
		f->g0[i] = (double)s0;
		f->g1[i] = (double)s1;
		f->c[i] = (double)c;
		for (int j = 0; j < n; j++) {
			long double s = 0.0L;
			for (int k = 0; k < n; k++)
				s += (long double)tinv[k * n + i] * pt[k][j];
			const double v = (double)s;
			largest = fmax(largest, fabs(v));
			if (j == i)
				f->p0[i] = v;
			else if (j == (i ^ 1))
				f->p1[i] = v;
			else
				off = fmax(off, fabs(v));
		}
	}
	f->off = largest > 0.0 ? off / largest : 0.0;
	return f->off <= ROAD_WK_STEP_OFF_MAX ? QCAR_OK : QCAR_ELAPACK;
}

/* out[i] = c x at row i, x advanced from the row before (none before the
 * first row of a run).  The state is kept twice, as x and swapped (sw =
 * swap(x)), in vectors of four: x <- p0 x + p1 sw + (g0 u_prev + g1 u)
 * and sw <- p0s sw + p1s x + (g0s u_prev + g1s u), the s-coefficients
 * being the swapped ones.  That is the same arithmetic per state as the
 * pairs (each product and sum in the same order), with no shuffle, and
 * the chain from one sample to the next is one product and two sums. */

/* a vector from four doubles (a macro: a function returning a vector
 * would have an ABI of its own in the default clone) */
#define LOAD4(v, p) memcpy(&(v), (p), sizeof(road_v4d))

static inline void swap_pairs(const double *in, double *out)
{
	for (int a = 0; a < N; a++)
		out[a] = in[a ^ 1];
}

#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void road_wk_step_run(const road_wk_step *f, double x[QCAR_WK_NSTATE], double *u_prev, int first,
                      size_t count, const double *u, size_t stride, double *restrict out)
{
	double sw[N], p0s[N], p1s[N], g0s[N], g1s[N];
	swap_pairs(x, sw);
	swap_pairs(f->p0, p0s);
	swap_pairs(f->p1, p1s);
	swap_pairs(f->g0, g0s);
	swap_pairs(f->g1, g1s);
	road_v4d p0a, p0b, p1a, p1b, q0a, q0b, q1a, q1b;
	road_v4d g0a, g0b, g1a, g1b, h0a, h0b, h1a, h1b, ca, cb;
	road_v4d xa, xb, ya, yb;
	LOAD4(p0a, f->p0), LOAD4(p0b, f->p0 + 4), LOAD4(p1a, f->p1), LOAD4(p1b, f->p1 + 4);
	LOAD4(q0a, p0s), LOAD4(q0b, p0s + 4), LOAD4(q1a, p1s), LOAD4(q1b, p1s + 4);
	LOAD4(g0a, f->g0), LOAD4(g0b, f->g0 + 4), LOAD4(g1a, f->g1), LOAD4(g1b, f->g1 + 4);
	LOAD4(h0a, g0s), LOAD4(h0b, g0s + 4), LOAD4(h1a, g1s), LOAD4(h1b, g1s + 4);
	LOAD4(ca, f->c), LOAD4(cb, f->c + 4);
	LOAD4(xa, x), LOAD4(xb, x + 4), LOAD4(ya, sw), LOAD4(yb, sw + 4);
	double u0 = *u_prev;
	for (size_t i = 0; i < count; i++) {
		const double u1 = u[i * stride];
		if (!first || i > 0) {
			const road_v4d na = p0a * xa + (p1a * ya + (g0a * u0 + g1a * u1));
			const road_v4d nb = p0b * xb + (p1b * yb + (g0b * u0 + g1b * u1));
			const road_v4d ma = q0a * ya + (q1a * xa + (h0a * u0 + h1a * u1));
			const road_v4d mb = q0b * yb + (q1b * xb + (h0b * u0 + h1b * u1));
			xa = na, xb = nb, ya = ma, yb = mb;
		}
		u0 = u1;
		const road_v4d y = ca * xa + cb * xb;
		out[i] = (y[0] + y[1]) + (y[2] + y[3]);
	}
	memcpy(x, &xa, sizeof xa);
	memcpy(x + 4, &xb, sizeof xb);
	*u_prev = u0;
}

/* Four weightings at once, one per lane: state a of filter l in lane l of
 * s_a, so that x <- p0 x + p1 swap(x) + (g0 u_prev + g1 u) is, per lane,
 * road_wk_step_run's arithmetic, product for product and sum for sum, and
 * the chains of the four filters run side by side.  The eight states are
 * written out one by one (a loop over them is not unrolled at -O2, and
 * its copies then go through memory). */
#if defined(__GNUC__) && defined(__x86_64__) && defined(__linux__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void road_wk_step_run4(const road_wk_step *const f[4], double x[4][QCAR_WK_NSTATE],
                       double u_prev[4], int first, size_t count, const double *const u[4],
                       size_t stride, double *restrict const out[4])
{
	_Static_assert(N == 8, "the eight states are written out");
	road_v4d p0[N], p1[N], g0[N], g1[N], c[N], s[N];
	for (int a = 0; a < N; a++)
		for (int l = 0; l < 4; l++) {
			p0[a][l] = f[l]->p0[a];
			p1[a][l] = f[l]->p1[a];
			g0[a][l] = f[l]->g0[a];
			g1[a][l] = f[l]->g1[a];
			c[a][l] = f[l]->c[a];
			s[a][l] = x[l][a];
		}
	road_v4d s0 = s[0], s1 = s[1], s2 = s[2], s3 = s[3], s4 = s[4], s5 = s[5], s6 = s[6],
	         s7 = s[7];
	road_v4d u0 = { u_prev[0], u_prev[1], u_prev[2], u_prev[3] };
	const double *u_0 = u[0], *u_1 = u[1], *u_2 = u[2], *u_3 = u[3];
	double *restrict o0 = out[0], *restrict o1 = out[1], *restrict o2 = out[2],
	                 *restrict o3 = out[3];
	for (size_t i = 0; i < count; i++) {
		const road_v4d u1 = { u_0[i * stride], u_1[i * stride], u_2[i * stride],
			                  u_3[i * stride] };
		if (!first || i > 0) {
#define STATE(a, self, pair) (p0[a] * self + (p1[a] * pair + (g0[a] * u0 + g1[a] * u1)))
			const road_v4d n0 = STATE(0, s0, s1), n1 = STATE(1, s1, s0);
			const road_v4d n2 = STATE(2, s2, s3), n3 = STATE(3, s3, s2);
			const road_v4d n4 = STATE(4, s4, s5), n5 = STATE(5, s5, s4);
			const road_v4d n6 = STATE(6, s6, s7), n7 = STATE(7, s7, s6);
#undef STATE
			s0 = n0, s1 = n1, s2 = n2, s3 = n3, s4 = n4, s5 = n5, s6 = n6, s7 = n7;
		}
		u0 = u1;
		const road_v4d y = ((c[0] * s0 + c[4] * s4) + (c[1] * s1 + c[5] * s5)) +
		                   ((c[2] * s2 + c[6] * s6) + (c[3] * s3 + c[7] * s7));
		o0[i] = y[0];
		o1[i] = y[1];
		o2[i] = y[2];
		o3[i] = y[3];
	}
	s[0] = s0, s[1] = s1, s[2] = s2, s[3] = s3, s[4] = s4, s[5] = s5, s[6] = s6, s[7] = s7;
	for (int a = 0; a < N; a++)
		for (int l = 0; l < 4; l++)
			x[l][a] = s[a][l];
	for (int l = 0; l < 4; l++)
		u_prev[l] = u0[l];
}
