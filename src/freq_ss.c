/* freq_ss.c - the state-space path C (sI - A)^-1 B + D through a
 * Hessenberg form of A computed once (Laub's method). */
#include "freq_internal.h"

#include <math.h>
#include <string.h>

enum { N = QCAR_NSTATE };

qcar_status qcar_freq_ss_plan_init(qcar_freq_ss_plan *plan, const qcar_model *model)
{
	if (!plan || !model)
		return QCAR_EINVAL;
	double a[N * N], q[N * N], scale[N];
	for (int i = 0; i < N; i++)
		for (int j = 0; j < N; j++)
			a[i + j * N] = model->a[i][j];   /* column-major */
	/* Balancing first: A's entries span 1 to Kt/m1, and an unbalanced
	 * sI - A would cost digits in the solve. */
	qcar_status st = qcar_lapack_dgebal(N, a, scale);
	if (st == QCAR_OK)
		st = qcar_lapack_dgehrd(N, a, q);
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

/* Complex numbers as pairs of doubles: GCC's C99 complex multiply and
 * divide call library routines for their NaN and overflow rules, which
 * would dominate a 4 x 4 solve. */
typedef struct { double re, im; } cpx;

static inline cpx c_mul(cpx a, cpx b)
{
	return (cpx){ a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re };
}
static inline cpx c_sub(cpx a, cpx b) { return (cpx){ a.re - b.re, a.im - b.im }; }
static inline cpx c_inv(cpx a)
{
	const double s = 1.0 / (a.re * a.re + a.im * a.im);
	return (cpx){ a.re * s, -a.im * s };
}
static inline double c_norm1(cpx a) { return fabs(a.re) + fabs(a.im); }

/* x = (j w I - H)^-1 b by Gaussian elimination on the Hessenberg matrix:
 * step k eliminates the one subdiagonal entry of column k, pivoting
 * between rows k and k + 1. */
static void hess_solve(const qcar_freq_ss_plan *p, double w, cpx x[N])
{
	cpx m[N][N], r[N];
	for (int i = 0; i < N; i++) {
		for (int j = 0; j < N; j++)
			m[i][j] = (cpx){ -p->hess[i][j], 0.0 };
		m[i][i].im = w;
		r[i] = (cpx){ p->b[i], 0.0 };
	}
	cpx inv[N];
	for (int k = 0; k < N - 1; k++) {
		if (c_norm1(m[k + 1][k]) > c_norm1(m[k][k])) {
			for (int j = k; j < N; j++) {
				cpx t = m[k][j];
				m[k][j] = m[k + 1][j];
				m[k + 1][j] = t;
			}
			cpx t = r[k];
			r[k] = r[k + 1];
			r[k + 1] = t;
		}
		inv[k] = c_inv(m[k][k]);
		const cpx l = c_mul(m[k + 1][k], inv[k]);
		for (int j = k + 1; j < N; j++)
			m[k + 1][j] = c_sub(m[k + 1][j], c_mul(l, m[k][j]));
		r[k + 1] = c_sub(r[k + 1], c_mul(l, r[k]));
	}
	inv[N - 1] = c_inv(m[N - 1][N - 1]);
	for (int k = N - 1; k >= 0; k--) {
		cpx s = r[k];
		for (int j = k + 1; j < N; j++)
			s = c_sub(s, c_mul(m[k][j], x[j]));
		x[k] = c_mul(s, inv[k]);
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
	for (size_t i = 0; i < n; i++) {
		cpx x[N];
		hess_solve(plan, QCAR_TWO_PI * f_hz[i], x);
		for (size_t k = 0; k < n_sig; k++) {
			const double *c = plan->c[sig[k]];
			double re = plan->d[sig[k]], im = 0.0;
			for (int j = 0; j < N; j++) {
				re += c[j] * x[j].re;
				im += c[j] * x[j].im;
			}
			bad |= !(isfinite(re) && isfinite(im));
			h[k * n + i] = CMPLX(re, im);
		}
	}
	return bad ? QCAR_ENONFINITE : QCAR_OK;
}

qcar_status qcar_freq_ss(const qcar_vehicle *vehicle, qcar_signal sig, const double *f_hz,
                         size_t n, double complex *h)
{
	if (!vehicle || (n > 0 && (!f_hz || !h)))
		return QCAR_EINVAL;
	if ((int)sig < 0 || sig >= QCAR_SIG_COUNT)
		return QCAR_EINVAL;
	qcar_model model;
	qcar_status st = qcar_model_init(&model, vehicle);
	if (st != QCAR_OK)
		return st;
	qcar_freq_ss_plan plan;
	st = qcar_freq_ss_plan_init(&plan, &model);
	if (st != QCAR_OK)
		return st;
	return qcar_freq_ss_eval(&plan, &sig, 1, f_hz, n, h);
}
