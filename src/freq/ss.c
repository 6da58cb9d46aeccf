/* ss.c - the state-space path C (sI - A)^-1 B + D through a
 * Hessenberg form of A computed once (Laub's method). */
#include "freq/freq_private.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { N = QCAR_NSTATE };

/* Fills *plan from model; plan untouched on failure. */
static qcar_status plan_init(qcar_freq_ss_plan *plan, const qcar_model *model)
{
	double a[N * N], q[N * N], scale[N];
	for (int i = 0; i < N; i++)
		for (int j = 0; j < N; j++) {
			a[i + j * N] = model->a[i][j];   /* column-major */
			if (!isfinite(a[i + j * N]))
				return QCAR_ENONFINITE;   /* LAPACK gets finite input only */
		}
	/* Balancing first: A's entries span 1 to Kt/m1, and an unbalanced
	 * sI - A would cost digits in the solve. */
	qcar_status st = core_lapack_dgebal(N, a, scale);
	if (st == QCAR_OK)
		st = core_lapack_dgehrd(N, a, q);
	if (st != QCAR_OK)
		return st;
	qcar_freq_ss_plan p;
	memset(&p, 0, sizeof p);
	for (int i = 0; i < N; i++)
		for (int j = 0; j < N; j++) {
			p.hess[i][j] = a[i + j * N];
			p.q[i][j] = q[i + j * N];
		}
	for (int i = 0; i < N; i++)
		p.scale[i] = scale[i];
	/* With x = S Q x~ (S = diag(scale)): x~' = H x~ + Q^T S^-1 B q and
	 * y = C S Q x~ + D q. */
	for (int i = 0; i < N; i++) {
		double s = 0.0;
		for (int k = 0; k < N; k++)
			s += p.q[k][i] * model->b[k] / scale[k];
		p.b[i] = s;
	}
	for (int sig = 0; sig < QCAR_SIG_COUNT; sig++) {
		for (int j = 0; j < N; j++) {
			double s = 0.0;
			for (int k = 0; k < N; k++)
				s += model->c[sig][k] * scale[k] * p.q[k][j];
			p.c[sig][j] = s;
		}
		p.d[sig] = model->d[sig];
	}
	*plan = p;
	return QCAR_OK;
}

qcar_status qcar_freq_ss_plan_alloc(const qcar_model *model, qcar_freq_ss_plan **plan)
{
	if (!plan)
		return QCAR_EINVAL;
	*plan = NULL;
	if (!model)
		return QCAR_EINVAL;
	qcar_freq_ss_plan p;
	qcar_status st = plan_init(&p, model);
	if (st != QCAR_OK)
		return st;
	qcar_freq_ss_plan *out = malloc(sizeof *out);
	if (!out)
		return QCAR_ENOMEM;
	*out = p;
	*plan = out;
	return QCAR_OK;
}

void qcar_freq_ss_plan_free(qcar_freq_ss_plan *plan)
{
	free(plan);
}

qcar_status qcar_freq_ss_plan_scale(const qcar_freq_ss_plan *plan, double scale[QCAR_NSTATE])
{
	if (!plan || !scale)
		return QCAR_EINVAL;
	for (int i = 0; i < N; i++)
		scale[i] = plan->scale[i];
	return QCAR_OK;
}

/* x = (j w I - H)^-1 b by Gaussian elimination on the Hessenberg matrix:
 * step k eliminates the one subdiagonal entry of column k, pivoting
 * between rows k and k + 1.  LANES frequencies go through together, each
 * in its own lane: the elimination is a chain of dependent divisions, and
 * independent lanes let the processor overlap them (and the compiler
 * vectorise them).  Complex numbers are split into real and imaginary
 * arrays, which also keeps GCC's library calls for C99 complex multiply
 * and divide out of the loop. */
enum { LANES = 4 };

static void hess_solve(const qcar_freq_ss_plan *p, const double w[LANES],
                       double xr[N][LANES], double xi[N][LANES])
{
	double mr[N][N][LANES], mi[N][N][LANES], rr[N][LANES], ri[N][LANES];
	double invr[N][LANES], invi[N][LANES];
	for (int i = 0; i < N; i++) {
		for (int j = 0; j < N; j++)
			for (int l = 0; l < LANES; l++) {
				mr[i][j][l] = -p->hess[i][j];
				mi[i][j][l] = i == j ? w[l] : 0.0;
			}
		for (int l = 0; l < LANES; l++) {
			rr[i][l] = p->b[i];
			ri[i][l] = 0.0;
		}
	}
	for (int k = 0; k < N - 1; k++) {
		for (int l = 0; l < LANES; l++) {
			const int swap = fabs(mr[k + 1][k][l]) + fabs(mi[k + 1][k][l]) >
			                 fabs(mr[k][k][l]) + fabs(mi[k][k][l]);
			for (int j = k; j < N; j++) {
				const double ar = mr[k][j][l], ai = mi[k][j][l];
				const double br = mr[k + 1][j][l], bi = mi[k + 1][j][l];
				mr[k][j][l] = swap ? br : ar;
				mi[k][j][l] = swap ? bi : ai;
				mr[k + 1][j][l] = swap ? ar : br;
				mi[k + 1][j][l] = swap ? ai : bi;
			}
			const double ar = rr[k][l], ai = ri[k][l], br = rr[k + 1][l], bi = ri[k + 1][l];
			rr[k][l] = swap ? br : ar;
			ri[k][l] = swap ? bi : ai;
			rr[k + 1][l] = swap ? ar : br;
			ri[k + 1][l] = swap ? ai : bi;
		}
		for (int l = 0; l < LANES; l++) {
			const double dr = mr[k][k][l], di = mi[k][k][l];
			const double s = 1.0 / (dr * dr + di * di);
			invr[k][l] = dr * s;
			invi[k][l] = -di * s;
			/* multiplier = m[k+1][k] / m[k][k] */
			const double er = mr[k + 1][k][l], ei = mi[k + 1][k][l];
			const double lr = er * invr[k][l] - ei * invi[k][l];
			const double li = er * invi[k][l] + ei * invr[k][l];
			for (int j = k + 1; j < N; j++) {
				mr[k + 1][j][l] -= lr * mr[k][j][l] - li * mi[k][j][l];
				mi[k + 1][j][l] -= lr * mi[k][j][l] + li * mr[k][j][l];
			}
			const double tr = lr * rr[k][l] - li * ri[k][l];
			const double ti = lr * ri[k][l] + li * rr[k][l];
			rr[k + 1][l] -= tr;
			ri[k + 1][l] -= ti;
		}
	}
	for (int l = 0; l < LANES; l++) {
		const double dr = mr[N - 1][N - 1][l], di = mi[N - 1][N - 1][l];
		const double s = 1.0 / (dr * dr + di * di);
		invr[N - 1][l] = dr * s;
		invi[N - 1][l] = -di * s;
	}
	for (int k = N - 1; k >= 0; k--)
		for (int l = 0; l < LANES; l++) {
			double sr = rr[k][l], si = ri[k][l];
			for (int j = k + 1; j < N; j++) {
				sr -= mr[k][j][l] * xr[j][l] - mi[k][j][l] * xi[j][l];
				si -= mr[k][j][l] * xi[j][l] + mi[k][j][l] * xr[j][l];
			}
			xr[k][l] = sr * invr[k][l] - si * invi[k][l];
			xi[k][l] = sr * invi[k][l] + si * invr[k][l];
		}
}

qcar_status qcar_freq_ss_eval(const qcar_freq_ss_plan *plan, const qcar_signal *sig,
                              size_t n_sig, const double *f_hz, size_t n, double complex *h)
{
	if (!plan)
		return QCAR_EINVAL;
	if (n == 0 || n_sig == 0)
		return QCAR_OK;
	if (!sig || !f_hz || !h)
		return QCAR_EINVAL;
	for (size_t k = 0; k < n_sig; k++)
		if ((int)sig[k] < 0 || sig[k] >= QCAR_SIG_COUNT)
			return QCAR_EINVAL;
	for (size_t i = 0; i < n; i++)
		if (!isfinite(f_hz[i]))
			return QCAR_ERANGE;
	int bad = 0;
	for (size_t i0 = 0; i0 < n; i0 += LANES) {
		const size_t m = n - i0 < LANES ? n - i0 : LANES;
		double w[LANES], xr[N][LANES], xi[N][LANES];
		for (size_t l = 0; l < LANES; l++)   /* a short last batch repeats its last point */
			w[l] = CORE_TWO_PI * f_hz[i0 + (l < m ? l : m - 1)];
		hess_solve(plan, w, xr, xi);
		for (size_t k = 0; k < n_sig; k++) {
			const double *c = plan->c[sig[k]];
			for (size_t l = 0; l < m; l++) {
				double re = plan->d[sig[k]], im = 0.0;
				for (int j = 0; j < N; j++) {
					re += c[j] * xr[j][l];
					im += c[j] * xi[j][l];
				}
				bad |= !(isfinite(re) && isfinite(im));
				h[k * n + i0 + l] = CMPLX(re, im);
			}
		}
	}
	return bad ? QCAR_ENONFINITE : QCAR_OK;
}

qcar_status qcar_freq_ss(const qcar_model *model, qcar_signal sig, const double *f_hz,
                         size_t n, double complex *h)
{
	qcar_status st = freq_check_args(model, sig, f_hz, n, h);
	if (st != QCAR_OK)
		return st;
	/* The plan on the stack: this path allocates nothing. */
	qcar_freq_ss_plan plan;
	st = plan_init(&plan, model);
	if (st != QCAR_OK)
		return st;
	return qcar_freq_ss_eval(&plan, &sig, 1, f_hz, n, h);
}
