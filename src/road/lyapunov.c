/* lyapunov.c - route 1 through LAPACK: the stationary covariance of the
 * car with Wk appended, on a road of white velocity, by Bartels-Stewart
 * on the real Schur form (the cross-check of lyapunov_direct.c). */
#include "road/road_private.h"

#include <math.h>
#include <string.h>

/* Filter states first, then the car's: with Wk already quasi-triangular
 * and feeding on the car only, the whole system matrix is quasi-triangular
 * once the car's block is (doc/theory-road.md). */
enum { NF = QCAR_WK_NSTATE, N = QCAR_WK_NSTATE + ROAD_NX };

#define IX(i, j) ((i) + N * (j))

static double frobenius(const double *x, int n)
{
	double s = 0.0;
	for (int i = 0; i < n; i++)
		s += x[i] * x[i];
	return sqrt(s);
}

/* Solves the small block equation  A X + X B^T = R  (A m x m, B n x n,
 * m, n in {1, 2}; X and R m x n, column-major with leading dimension N)
 * through its Kronecker form (I (x) A + B (x) I) vec X = vec R, by
 * Gaussian elimination with complete pivoting (as LAPACK's dlasy2).
 * QCAR_ENONFINITE when the system is singular (A and -B share an
 * eigenvalue: no stable car). */
static qcar_status block_solve(const double *a, const double *b, int m, int n, double *x)
{
	const int k = m * n;
	double g[4][4], rhs[4];
	int perm[4];
	for (int c = 0; c < n; c++)
		for (int r = 0; r < m; r++) {
			const int row = r + m * c;
			for (int cc = 0; cc < n; cc++)
				for (int rr = 0; rr < m; rr++)
					g[row][rr + m * cc] = (cc == c ? a[IX(r, rr)] : 0.0) +
					                      (rr == r ? b[IX(c, cc)] : 0.0);
			rhs[row] = x[IX(r, c)];
			perm[row] = row;
		}
	for (int p = 0; p < k; p++) {
		int pr = p, pc = p;
		for (int i = p; i < k; i++)
			for (int j = p; j < k; j++)
				if (fabs(g[i][j]) > fabs(g[pr][pc]))
					pr = i, pc = j;
		if (g[pr][pc] == 0.0)
			return QCAR_ENONFINITE;
		for (int j = 0; j < k; j++) {
			double t = g[p][j];
			g[p][j] = g[pr][j];
			g[pr][j] = t;
		}
		double t = rhs[p];
		rhs[p] = rhs[pr];
		rhs[pr] = t;
		for (int i = 0; i < k; i++) {
			t = g[i][p];
			g[i][p] = g[i][pc];
			g[i][pc] = t;
		}
		int tp = perm[p];
		perm[p] = perm[pc];
		perm[pc] = tp;
		for (int i = p + 1; i < k; i++) {
			const double f = g[i][p] / g[p][p];
			for (int j = p; j < k; j++)
				g[i][j] -= f * g[p][j];
			rhs[i] -= f * rhs[p];
		}
	}
	double v[4];
	for (int i = k - 1; i >= 0; i--) {
		double t = rhs[i];
		for (int j = i + 1; j < k; j++)
			t -= g[i][j] * v[j];
		v[i] = t / g[i][i];
	}
	for (int i = 0; i < k; i++)
		x[IX(perm[i] % m, perm[i] / m)] = v[i];
	return QCAR_OK;
}

/* T X + X T^T = C for T upper quasi-triangular (1x1 and 2x2 diagonal
 * blocks, exact zeros below them) and C symmetric, X overwriting C.  By
 * symmetry only the blocks on and above the diagonal are solved, from the
 * bottom right: each needs the blocks below it and to its right (SLICOT's
 * SB03MY order), and its mirror is stored at once. */
static qcar_status lyapunov_solve(const double *t, double *x)
{
	int start[N + 1], nb = 0;
	for (int i = 0; i < N; nb++) {
		start[nb] = i;
		i += i + 1 < N && t[IX(i + 1, i)] != 0.0 ? 2 : 1;
	}
	start[nb] = N;
	for (int k = nb - 1; k >= 0; k--)
		for (int l = nb - 1; l >= k; l--) {
			const int r0 = start[k], r1 = start[k + 1], c0 = start[l], c1 = start[l + 1];
			for (int c = c0; c < c1; c++)
				for (int r = r0; r < r1; r++) {
					double s = x[IX(r, c)];
					for (int i = r1; i < N; i++)
						s -= t[IX(r, i)] * x[IX(i, c)];
					for (int j = c1; j < N; j++)
						s -= x[IX(r, j)] * t[IX(c, j)];
					x[IX(r, c)] = s;
				}
			qcar_status st = block_solve(&t[IX(r0, r0)], &t[IX(c0, c0)], r1 - r0, c1 - c0,
			                             &x[IX(r0, c0)]);
			if (st != QCAR_OK)
				return st;
			for (int c = c0; c < c1; c++)
				for (int r = r0; r < r1; r++)
					x[IX(c, r)] = x[IX(r, c)];
		}
	return QCAR_OK;
}

qcar_status road_lyapunov_setup(const qcar_model *model, const qcar_road *road,
                                const double *rms, road_car *car, double *w)
{
	if (!model || !road || !rms)
		return QCAR_EINVAL;
	if (qcar_road_check(road, NULL) != QCAR_OK)
		return QCAR_ERANGE;
	if (!qcar_road_velocity_is_white(road))
		return QCAR_EINVAL;
	if (car) {
		qcar_status st = road_car_build(model, car);
		if (st != QCAR_OK)
			return st;
	} else if (model->vehicle.damping_ns_m == 0.0) {
		return QCAR_ENONFINITE;   /* as road_car_build */
	}
	/* Two-sided intensity of the white road velocity: half its one-sided
	 * PSD (its value at any frequency). */
	*w = 0.5 * qcar_road_psd_velocity(road, QCAR_ROAD_N0_CYC_M * road->speed_m_s);
	return QCAR_OK;
}

qcar_status qcar_road_lyapunov_schur(const qcar_model *model, const qcar_road *road,
                                     double rms[QCAR_ROAD_METRIC_COUNT], double *residual)
{
	road_car car;
	double w;
	qcar_status st = road_lyapunov_setup(model, road, rms, &car, &w);
	if (st != QCAR_OK)
		return st;

	/* The car's block: A_c = U T_c U^T. */
	double tc[ROAD_NX * ROAD_NX], u[ROAD_NX * ROAD_NX], wr[ROAD_NX], wi[ROAD_NX];
	memcpy(tc, car.a, sizeof tc);
	st = core_lapack_dgees(ROAD_NX, tc, wr, wi, u);
	if (st != QCAR_OK)
		return st;

	qcar_wk wk;
	qcar_wk_state_space(&wk);

	/* Rows of the four signals in the new coordinates (x_car = U z). */
	double row[ROAD_NOUT][N];
	memset(row, 0, sizeof row);
	double acc_u[ROAD_NX];
	for (int j = 0; j < ROAD_NX; j++) {
		double s = 0.0;
		for (int i = 0; i < ROAD_NX; i++)
			s += car.c[ROAD_ROW_BODY_ACC][i] * u[i + ROAD_NX * j];
		acc_u[j] = s;
		row[ROAD_OUT_BODY_ACC][NF + j] = s;
		row[ROAD_OUT_BODY_ACC_WK][NF + j] = wk.d * s;
		row[ROAD_OUT_TRAVEL][NF + j] = u[ROAD_X_TRAVEL + ROAD_NX * j];
		row[ROAD_OUT_TIRE][NF + j] = u[ROAD_X_TIRE + ROAD_NX * j];
	}
	for (int j = 0; j < NF; j++)
		row[ROAD_OUT_BODY_ACC_WK][j] = wk.c[j];

	/* T = [[A_f, B_f c U], [0, T_c]], the noise enters through U^T b. */
	double t[N * N] = { 0 }, q[N * N] = { 0 }, g[N] = { 0 };
	for (int i = 0; i < NF; i++) {
		for (int j = 0; j < NF; j++)
			t[IX(i, j)] = wk.a[i][j];
		for (int j = 0; j < ROAD_NX; j++)
			t[IX(i, NF + j)] = wk.b[i] * acc_u[j];
	}
	for (int i = 0; i < ROAD_NX; i++) {
		for (int j = 0; j < ROAD_NX; j++)
			t[IX(NF + i, NF + j)] = tc[i + ROAD_NX * j];
		double s = 0.0;
		for (int k = 0; k < ROAD_NX; k++)
			s += u[k + ROAD_NX * i] * car.b[k];
		g[NF + i] = s;
	}
	double x[N * N];
	for (int j = 0; j < N; j++)
		for (int i = 0; i < N; i++) {
			q[IX(i, j)] = w * g[i] * g[j];
			x[IX(i, j)] = -q[IX(i, j)];
		}

	/* T X + X T^T = -Q */
	if ((st = lyapunov_solve(t, x)) != QCAR_OK)
		return st;
	for (int i = 0; i < N * N; i++)
		if (!isfinite(x[i]))
			return QCAR_ENONFINITE;

	double var[ROAD_NOUT];
	for (int s = 0; s < ROAD_NOUT; s++) {
		double v = 0.0;
		for (int j = 0; j < N; j++) {
			if (row[s][j] == 0.0)
				continue;
			double xr = 0.0;
			for (int i = 0; i < N; i++)
				xr += x[IX(i, j)] * row[s][i];
			v += xr * row[s][j];
		}
		var[s] = v;
	}
	double out[QCAR_ROAD_METRIC_COUNT];
	st = road_metrics_from_variances(&model->vehicle, var, out);
	if (st != QCAR_OK)
		return st;

	if (residual) {
		double r[N * N];
		for (int j = 0; j < N; j++)
			for (int i = 0; i < N; i++) {
				double s = q[IX(i, j)];
				for (int k = 0; k < N; k++)
					s += t[IX(i, k)] * x[IX(k, j)] + x[IX(i, k)] * t[IX(j, k)];
				r[IX(i, j)] = s;
			}
		const double denom = 2.0 * frobenius(t, N * N) * frobenius(x, N * N) +
		                     frobenius(q, N * N);
		*residual = denom > 0.0 ? frobenius(r, N * N) / denom : 0.0;
	}
	memcpy(rms, out, sizeof out);
	return QCAR_OK;
}
