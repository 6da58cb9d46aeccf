/* lyapunov_direct.c - route 1 without LAPACK: the stationary covariance
 * of the car with Wk appended, solved in the car's own coordinates by the
 * structure of the system (doc/theory-road.md, "The direct solve").
 *
 * The system matrix is [[A_f, b_f c], [0, A_c]] (Wk's 8 states first, fed
 * by the body acceleration c x of the car's 4), the noise enters the car
 * only, so its covariance P = [[X_ff, X_fc], [X_fc^T, X_cc]] follows in
 * three stages, each from the one before:
 *
 *     A_c X_cc + X_cc A_c^T + W g g^T = 0            10 unknowns, one solve
 *     A_f X_fc + X_fc A_c^T + b_f c X_cc = 0         a complex 4 x 4 per section
 *     A_f X_ff + X_ff A_f^T + b_f c X_fc^T + X_fc c^T b_f^T = 0
 *                                                    2 x 2 blocks in closed form
 *
 * A_f is upper block triangular with 2 x 2 blocks [[s, o], [-o, s]]
 * (qcar_wk), which act on a pair of rows (r0, r1) as the complex number
 * s - j o on r0 + j r1. */
#include "road/road_private.h"

#include <math.h>
#include <string.h>

enum { NF = QCAR_WK_NSTATE, NC = ROAD_NX, NB = QCAR_WK_NSTATE / 2, NU = NC * (NC + 1) / 2 };

typedef struct cx {
	double re, im;
} cx;

static inline cx cx_mul(cx a, cx b)
{
	return (cx){ a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re };
}

/* a / b by Smith's scaling. */
static inline cx cx_div(cx a, cx b)
{
	if (fabs(b.re) >= fabs(b.im)) {
		const double r = b.im / b.re, d = b.re + b.im * r;
		return (cx){ (a.re + a.im * r) / d, (a.im - a.re * r) / d };
	}
	const double r = b.re / b.im, d = b.re * r + b.im;
	return (cx){ (a.re * r + a.im) / d, (a.im * r - a.re) / d };
}

/* Index of X_ij (= X_ji) among the NU unknowns of the symmetric X_cc. */
static int sym(int i, int j)
{
	if (i > j) {
		const int t = i;
		i = j, j = t;
	}
	return i * NC - i * (i - 1) / 2 + (j - i);
}

/* LU factors with partial pivoting of the car block's NU x NU operator. */
typedef struct lu {
	double f[NU][NU];
	int piv[NU];
} lu;

/* QCAR_ENONFINITE for a zero pivot (the operator is singular: no stable
 * car). */
static qcar_status lu_factor(double m[NU][NU], lu *d)
{
	memcpy(d->f, m, sizeof d->f);
	for (int k = 0; k < NU; k++) {
		int p = k;
		for (int i = k + 1; i < NU; i++)
			if (fabs(d->f[i][k]) > fabs(d->f[p][k]))
				p = i;
		d->piv[k] = p;
		if (d->f[p][k] == 0.0)
			return QCAR_ENONFINITE;
		if (p != k)
			for (int j = 0; j < NU; j++) {
				const double t = d->f[k][j];
				d->f[k][j] = d->f[p][j], d->f[p][j] = t;
			}
		const double inv = 1.0 / d->f[k][k];
		for (int i = k + 1; i < NU; i++) {
			const double l = d->f[i][k] *= inv;
			if (l != 0.0)
				for (int j = k + 1; j < NU; j++)
					d->f[i][j] -= l * d->f[k][j];
		}
	}
	return QCAR_OK;
}

static void lu_solve(const lu *d, double r[NU])
{
	/* the rows were swapped whole, multipliers included: all the swaps
	 * first, then the unit lower triangle */
	for (int k = 0; k < NU; k++) {
		const int p = d->piv[k];
		const double t = r[k];
		r[k] = r[p], r[p] = t;
	}
	for (int k = 0; k < NU; k++)
		for (int i = k + 1; i < NU; i++)
			r[i] -= d->f[i][k] * r[k];
	for (int i = NU - 1; i >= 0; i--) {
		double s = r[i];
		for (int j = i + 1; j < NU; j++)
			s -= d->f[i][j] * r[j];
		r[i] = s / d->f[i][i];
	}
}

/* A X + X A^T + W g g^T = 0 for the car (A row-major), by its NU
 * equations (i <= j) in the NU unknowns X_ij, i <= j.  Gaussian
 * elimination alone loses digits where the car's time scales lie far
 * apart (heavy damping: poles near -C/m1 and -K/C); a step of refinement
 * with the residual in long double recovers them. */
static qcar_status car_block(double a[NC][NC], const double g[NC], double w,
                             double x[NC][NC])
{
	double m[NU][NU], rhs[NU], u[NU], du[NU];
	memset(m, 0, sizeof m);
	for (int i = 0; i < NC; i++)
		for (int j = i; j < NC; j++) {
			const int e = sym(i, j);
			for (int k = 0; k < NC; k++) {
				m[e][sym(k, j)] += a[i][k];
				m[e][sym(i, k)] += a[j][k];
			}
			rhs[e] = -w * g[i] * g[j];
		}
	lu d;
	qcar_status st = lu_factor(m, &d);
	if (st != QCAR_OK)
		return st;
	memcpy(u, rhs, sizeof u);
	lu_solve(&d, u);
	for (int i = 0; i < NU; i++) {
		long double s = rhs[i];
		for (int j = 0; j < NU; j++)
			s -= (long double)m[i][j] * u[j];
		du[i] = (double)s;
	}
	lu_solve(&d, du);
	for (int i = 0; i < NU; i++)
		u[i] += du[i];
	for (int i = 0; i < NC; i++)
		for (int j = 0; j < NC; j++)
			x[i][j] = u[sym(i, j)];
	return QCAR_OK;
}

/* z (mu I + A^T) = rho for the row z: (A + mu I) z^T = rho^T, a complex
 * 4 x 4 with partial pivoting, z overwriting rho. */
static qcar_status car_shifted_solve(double a[NC][NC], cx mu, cx z[NC])
{
	cx m[NC][NC], inv[NC];
	for (int i = 0; i < NC; i++)
		for (int j = 0; j < NC; j++)
			m[i][j] = (cx){ a[i][j] + (i == j ? mu.re : 0.0), i == j ? mu.im : 0.0 };
	for (int k = 0; k < NC; k++) {
		int p = k;
		double best = fabs(m[k][k].re) + fabs(m[k][k].im);
		for (int i = k + 1; i < NC; i++) {
			const double size = fabs(m[i][k].re) + fabs(m[i][k].im);
			if (size > best)
				best = size, p = i;
		}
		if (best == 0.0)
			return QCAR_ENONFINITE;
		if (p != k) {
			for (int j = k; j < NC; j++) {
				const cx t = m[k][j];
				m[k][j] = m[p][j], m[p][j] = t;
			}
			const cx t = z[k];
			z[k] = z[p], z[p] = t;
		}
		inv[k] = cx_div((cx){ 1.0, 0.0 }, m[k][k]);
		for (int i = k + 1; i < NC; i++) {
			if (m[i][k].re == 0.0 && m[i][k].im == 0.0)
				continue;
			const cx l = cx_mul(m[i][k], inv[k]);
			for (int j = k + 1; j < NC; j++) {
				const cx t = cx_mul(l, m[k][j]);
				m[i][j].re -= t.re, m[i][j].im -= t.im;
			}
			const cx t = cx_mul(l, z[k]);
			z[i].re -= t.re, z[i].im -= t.im;
		}
	}
	for (int i = NC - 1; i >= 0; i--) {
		cx s = z[i];
		for (int j = i + 1; j < NC; j++) {
			const cx t = cx_mul(m[i][j], z[j]);
			s.re -= t.re, s.im -= t.im;
		}
		z[i] = cx_mul(s, inv[i]);
	}
	return QCAR_OK;
}

/* A_k Y + Y A_l^T = R for the 2 x 2 blocks A = s I + o J, J = [[0, 1],
 * [-1, 0]]: Y splits into a part that commutes with J (alpha I + beta J)
 * and one that anticommutes (gamma K + delta L, K = diag(1, -1), L =
 * [[0, 1], [1, 0]]); on each, J acts as j resp. -j, so that
 *     (s_k + s_l + j (o_k - o_l)) (alpha + j beta)  = the R part alike,
 *     (s_k + s_l - j (o_k + o_l)) (gamma + j delta) = the R part alike.
 * s_k + s_l < 0: never singular. */
static void block_2x2(double sk, double ok, double sl, double ol, double r[2][2],
                      double y[2][2])
{
	const double s = sk + sl;
	const cx p = cx_div((cx){ 0.5 * (r[0][0] + r[1][1]), 0.5 * (r[0][1] - r[1][0]) },
	                    (cx){ s, ok - ol });
	const cx q = cx_div((cx){ 0.5 * (r[0][0] - r[1][1]), 0.5 * (r[0][1] + r[1][0]) },
	                    (cx){ s, -(ok + ol) });
	y[0][0] = p.re + q.re, y[0][1] = p.im + q.im;
	y[1][0] = q.im - p.im, y[1][1] = p.re - q.re;
}

qcar_status qcar_road_lyapunov(const qcar_model *model, const qcar_road *road,
                               double rms[QCAR_ROAD_METRIC_COUNT], double *residual)
{
	road_car car;
	double w;
	qcar_status st = road_lyapunov_setup(model, road, rms, &car, &w);
	if (st != QCAR_OK)
		return st;
	double a[NC][NC], acc[NC];
	for (int i = 0; i < NC; i++)
		for (int j = 0; j < NC; j++)
			a[i][j] = car.a[i + NC * j];
	memcpy(acc, car.c[ROAD_ROW_BODY_ACC], sizeof acc);
	qcar_wk wk;
	qcar_wk_state_space(&wk);

	double xcc[NC][NC];
	if ((st = car_block(a, car.b, w, xcc)) != QCAR_OK)
		return st;
	double cx_cc[NC];   /* c X_cc */
	for (int j = 0; j < NC; j++) {
		double s = 0.0;
		for (int k = 0; k < NC; k++)
			s += acc[k] * xcc[k][j];
		cx_cc[j] = s;
	}

	/* X_fc by block rows from the bottom: each section needs the ones
	 * below it (A_f upper block triangular). */
	double xfc[NF][NC];
	for (int b = NB - 1; b >= 0; b--) {
		const int r0 = 2 * b, r1 = r0 + 1;
		cx z[NC];
		for (int j = 0; j < NC; j++) {
			double s0 = wk.b[r0] * cx_cc[j], s1 = wk.b[r1] * cx_cc[j];
			for (int m = r1 + 1; m < NF; m++) {
				s0 += wk.a[r0][m] * xfc[m][j];
				s1 += wk.a[r1][m] * xfc[m][j];
			}
			z[j] = (cx){ -s0, -s1 };
		}
		const cx mu = { wk.a[r0][r0], -wk.a[r0][r1] };
		if ((st = car_shifted_solve(a, mu, z)) != QCAR_OK)
			return st;
		for (int j = 0; j < NC; j++)
			xfc[r0][j] = z[j].re, xfc[r1][j] = z[j].im;
	}
	double v[NF];   /* X_fc c^T */
	for (int i = 0; i < NF; i++) {
		double s = 0.0;
		for (int k = 0; k < NC; k++)
			s += xfc[i][k] * acc[k];
		v[i] = s;
	}

	/* X_ff block by block, on and above the diagonal, from the bottom
	 * right (each block needs those below it and to its right). */
	double xff[NF][NF];
	for (int k = NB - 1; k >= 0; k--)
		for (int l = NB - 1; l >= k; l--) {
			double r[2][2], y[2][2];
			for (int i = 0; i < 2; i++)
				for (int j = 0; j < 2; j++) {
					const int ri = 2 * k + i, cj = 2 * l + j;
					double s = wk.b[ri] * v[cj] + v[ri] * wk.b[cj];
					for (int m = 2 * k + 2; m < NF; m++)
						s += wk.a[ri][m] * xff[m][cj];
					for (int n = 2 * l + 2; n < NF; n++)
						s += xff[ri][n] * wk.a[cj][n];
					r[i][j] = -s;
				}
			block_2x2(wk.a[2 * k][2 * k], wk.a[2 * k][2 * k + 1], wk.a[2 * l][2 * l],
			          wk.a[2 * l][2 * l + 1], r, y);
			for (int i = 0; i < 2; i++)
				for (int j = 0; j < 2; j++)
					xff[2 * k + i][2 * l + j] = xff[2 * l + j][2 * k + i] = y[i][j];
		}

	double var[ROAD_NOUT], cfc = 0.0, cff = 0.0;
	var[ROAD_OUT_BODY_ACC] = 0.0;
	for (int k = 0; k < NC; k++)
		var[ROAD_OUT_BODY_ACC] += cx_cc[k] * acc[k];
	for (int i = 0; i < NF; i++) {
		double s = 0.0;
		for (int j = 0; j < NF; j++)
			s += xff[i][j] * wk.c[j];
		cff += wk.c[i] * s;
		cfc += wk.c[i] * v[i];
	}
	var[ROAD_OUT_BODY_ACC_WK] = cff + 2.0 * wk.d * cfc + wk.d * wk.d * var[ROAD_OUT_BODY_ACC];
	var[ROAD_OUT_TRAVEL] = xcc[ROAD_X_TRAVEL][ROAD_X_TRAVEL];
	var[ROAD_OUT_TIRE] = xcc[ROAD_X_TIRE][ROAD_X_TIRE];
	double out[QCAR_ROAD_METRIC_COUNT];
	if ((st = road_metrics_from_variances(&model->vehicle, var, out)) != QCAR_OK)
		return st;

	if (residual) {
		/* ||A P + P A^T + Q||_F by blocks, A's zeros skipped:
		 *   R_cc = A_c X_cc + X_cc A_c^T + W g g^T
		 *   R_fc = A_f X_fc + b_f c X_cc + X_fc A_c^T
		 *   R_ff = (A_f X_ff + b_f v^T) + its transpose */
		double r2 = 0.0, a2 = 0.0, p2 = 0.0, q2 = 0.0;
		for (int i = 0; i < NC; i++)
			for (int j = 0; j < NC; j++) {
				double s = w * car.b[i] * car.b[j];
				q2 += s * s;
				for (int k = 0; k < NC; k++)
					s += a[i][k] * xcc[k][j] + xcc[i][k] * a[j][k];
				r2 += s * s;
				a2 += a[i][j] * a[i][j];
				p2 += xcc[i][j] * xcc[i][j];
			}
		for (int i = 0; i < NF; i++)
			for (int j = 0; j < NC; j++) {
				double s = wk.b[i] * cx_cc[j];
				for (int m = 2 * (i / 2); m < NF; m++)
					s += wk.a[i][m] * xfc[m][j];
				for (int k = 0; k < NC; k++)
					s += xfc[i][k] * a[j][k];
				r2 += 2.0 * s * s;
				p2 += 2.0 * xfc[i][j] * xfc[i][j];
				a2 += wk.b[i] * acc[j] * wk.b[i] * acc[j];
			}
		double af[NF][NF];
		for (int i = 0; i < NF; i++)
			for (int j = 0; j < NF; j++) {
				double s = wk.b[i] * v[j];
				for (int m = 2 * (i / 2); m < NF; m++)
					s += wk.a[i][m] * xff[m][j];
				af[i][j] = s;
				a2 += wk.a[i][j] * wk.a[i][j];
				p2 += xff[i][j] * xff[i][j];
			}
		for (int i = 0; i < NF; i++)
			for (int j = 0; j < NF; j++)
				r2 += (af[i][j] + af[j][i]) * (af[i][j] + af[j][i]);
		const double denom = 2.0 * sqrt(a2) * sqrt(p2) + sqrt(q2);
		*residual = denom > 0.0 ? sqrt(r2) / denom : 0.0;
	}
	memcpy(rms, out, sizeof out);
	return QCAR_OK;
}
