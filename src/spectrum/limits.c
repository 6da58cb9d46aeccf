/* spectrum_limits.c - the exact split of a record's spectrum error into
 * sampling and truncation, through the discrete transfer function. */
#include "core/core_private.h"

#include <complex.h>
#include <math.h>
#include <string.h>

/* v = (z I - Phi)^-1 b for z = exp(j 2 pi f dt), for nrhs right-hand
 * sides of QCAR_NSTATE values each, one after the other in b and v. */
static qcar_status resolvent(const qcar_discrete *dm, double f_hz, int nrhs,
                             const double complex *b, double complex *v)
{
	enum { N = QCAR_NSTATE };
	double th = CORE_TWO_PI * f_hz * dm->dt_s;
	double complex z = CMPLX(cos(th), sin(th));
	double complex a[N * N];
	int ipiv[N];
	for (int i = 0; i < N; i++)
		for (int j = 0; j < N; j++)
			a[i + j * N] = (i == j ? z : 0.0) - dm->phi[i][j];   /* column-major */
	memcpy(v, b, (size_t)(nrhs * N) * sizeof *v);
	return core_lapack_zgesv(N, nrhs, a, ipiv, v);
}

/* The tail's right-hand side, Phi x_last. */
static void tail_rhs(const qcar_discrete *dm, const double x_last[QCAR_NSTATE],
                     double complex b[QCAR_NSTATE])
{
	for (int i = 0; i < QCAR_NSTATE; i++) {
		b[i] = 0.0;
		for (int j = 0; j < QCAR_NSTATE; j++)
			b[i] += dm->phi[i][j] * x_last[j];
	}
}

/* dt z^-(N-1) = dt exp(-j 2 pi f dt (N-1)), the phase reduced first: what
 * the tail's sum is multiplied by. */
static double complex tail_factor(const qcar_discrete *dm, double f_hz, size_t last_index)
{
	double cycles = f_hz * dm->dt_s * (double)last_index;
	double ph = -CORE_TWO_PI * (cycles - floor(cycles));
	return dm->dt_s * CMPLX(cos(ph), sin(ph));
}

static int bad_args(const qcar_discrete *dm, qcar_signal sig, const double *f_hz, size_t n,
                    const void *out)
{
	if (!dm || (n > 0 && (!f_hz || !out)) || (unsigned)sig >= QCAR_SIG_COUNT ||
	    dm->hold != QCAR_HOLD_ZERO || !(isfinite(dm->dt_s) && dm->dt_s > 0.0))
		return 1;
	for (size_t i = 0; i < n; i++)
		if (!isfinite(f_hz[i]))
			return 1;
	return 0;
}

qcar_status qcar_spectrum_discrete_frf(const qcar_discrete *dm, qcar_signal sig,
                                       const double *f_hz, size_t n, double complex *h)
{
	if (bad_args(dm, sig, f_hz, n, h))
		return QCAR_EINVAL;
	double complex b[QCAR_NSTATE], v[QCAR_NSTATE];
	for (int i = 0; i < QCAR_NSTATE; i++)
		b[i] = dm->gamma0[i];
	for (size_t k = 0; k < n; k++) {
		qcar_status st = resolvent(dm, f_hz[k], 1, b, v);
		if (st != QCAR_OK)
			return st;
		double complex sum = dm->d[sig];
		for (int i = 0; i < QCAR_NSTATE; i++)
			sum += dm->c[sig][i] * v[i];
		h[k] = sum;
	}
	return QCAR_OK;
}

qcar_status qcar_spectrum_tail(const qcar_discrete *dm, qcar_signal sig,
                               const double x_last[QCAR_NSTATE], size_t last_index,
                               const double *f_hz, size_t n, double complex *tail)
{
	if (bad_args(dm, sig, f_hz, n, tail) || !x_last)
		return QCAR_EINVAL;
	double complex b[QCAR_NSTATE], v[QCAR_NSTATE];
	tail_rhs(dm, x_last, b);
	for (size_t k = 0; k < n; k++) {
		qcar_status st = resolvent(dm, f_hz[k], 1, b, v);
		if (st != QCAR_OK)
			return st;
		double complex sum = 0.0;
		for (int i = 0; i < QCAR_NSTATE; i++)
			sum += dm->c[sig][i] * v[i];
		tail[k] = tail_factor(dm, f_hz[k], last_index) * sum;
	}
	return QCAR_OK;
}

qcar_status qcar_spectrum_discrete_split(const qcar_discrete *dm,
                                         const double x_last[QCAR_NSTATE], size_t last_index,
                                         const double *f_hz, size_t n, const qcar_signal *sig,
                                         size_t n_sig, double complex *const *h,
                                         double complex *const *tail)
{
	enum { N = QCAR_NSTATE };
	if (!x_last || (n_sig > 0 && (!sig || !h || !tail)))
		return QCAR_EINVAL;
	for (size_t j = 0; j < n_sig; j++)
		if (bad_args(dm, sig[j], f_hz, n, h[j]) || !tail[j])
			return QCAR_EINVAL;
	if (n_sig == 0)
		return QCAR_OK;
	/* The two right-hand sides, gamma0 and phi x_last, as in the two
	 * functions above: each column of a zgesv is solved on its own, so
	 * the solutions are theirs bit for bit. */
	double complex b[2 * N], v[2 * N];
	for (int i = 0; i < N; i++)
		b[i] = dm->gamma0[i];
	tail_rhs(dm, x_last, b + N);
	for (size_t k = 0; k < n; k++) {
		qcar_status st = resolvent(dm, f_hz[k], 2, b, v);
		if (st != QCAR_OK)
			return st;
		const double complex turn = tail_factor(dm, f_hz[k], last_index);
		for (size_t s = 0; s < n_sig; s++) {
			const double *c = dm->c[sig[s]];
			double complex sum = dm->d[sig[s]], sum_tail = 0.0;
			for (int i = 0; i < N; i++) {
				sum += c[i] * v[i];
				sum_tail += c[i] * v[N + i];
			}
			h[s][k] = sum;
			tail[s][k] = turn * sum_tail;
		}
	}
	return QCAR_OK;
}
