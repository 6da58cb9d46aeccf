/* lyapunov.c - route 1: the stationary covariance of the car with Wk
 * appended, on a road of white velocity, by Bartels-Stewart. */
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

qcar_status qcar_road_lyapunov(const qcar_model *model, const qcar_road *road,
                               double rms[QCAR_ROAD_METRIC_COUNT], double *residual)
{
	if (!model || !road || !rms)
		return QCAR_EINVAL;
	if (qcar_road_check(road, NULL) != QCAR_OK)
		return QCAR_ERANGE;
	if (!qcar_road_velocity_is_white(road))
		return QCAR_EINVAL;
	road_car car;
	qcar_status st = road_car_build(model, &car);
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
	/* Two-sided intensity of the white road velocity: half its one-sided
	 * PSD (its value at any frequency). */
	const double w = 0.5 * qcar_road_psd_velocity(road, QCAR_ROAD_N0_CYC_M * road->speed_m_s);
	double x[N * N];
	for (int j = 0; j < N; j++)
		for (int i = 0; i < N; i++) {
			q[IX(i, j)] = w * g[i] * g[j];
			x[IX(i, j)] = -q[IX(i, j)];
		}

	/* T X + X T^T = scale (-Q) */
	double scale;
	st = core_lapack_dtrsyl('N', 'T', 1, N, N, t, t, x, &scale);
	if (st != QCAR_OK)
		return st;
	if (!(scale > 0.0))
		return QCAR_ENONFINITE;
	for (int i = 0; i < N * N; i++)
		x[i] /= scale;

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
