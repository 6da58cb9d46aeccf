/* peaks.c - local maxima of |H|, refined beyond the grid, and their
 * half-power bandwidths. */
#include "freq/freq_private.h"

#include <float.h>
#include <limits.h>
#include <math.h>

typedef struct {
	double num[5], den[5];
	double level;            /* |H|^2 sought by the half-power search */
} tf;

/* P(u) = |p(jw)|^2 = E(u)^2 + u O(u)^2 and dP/du, u = w^2. */
static void power(const double p[5], double u, double *pw, double *dpw)
{
	const double e = freq_even(p, u), de = -p[2] + 2.0 * p[4] * u;
	const double o = freq_odd(p, u), dodu = -p[3];
	*pw = e * e + u * o * o;
	*dpw = 2.0 * e * de + o * o + 2.0 * u * o * dodu;
}

/* Pd^2 d|H|^2/du = Pn' Pd - Pn Pd': its sign is that of the slope of |H|. */
static double slope(const void *ctx, double u)
{
	const tf *t = ctx;
	double pn, dpn, pd, dpd;
	power(t->num, u, &pn, &dpn);
	power(t->den, u, &pd, &dpd);
	return dpn * pd - pn * dpd;
}

/* Pd (|H|^2 - level). */
static double above_level(const void *ctx, double u)
{
	const tf *t = ctx;
	double pn, dpn, pd, dpd;
	power(t->num, u, &pn, &dpn);
	power(t->den, u, &pd, &dpd);
	return pn - t->level * pd;
}

static double gain2(const tf *t, double u)
{
	double pn, dpn, pd, dpd;
	power(t->num, u, &pn, &dpn);
	power(t->den, u, &pd, &dpd);
	return pn / pd;
}

/* Brent's zeroin on [a, b] with fn(a), fn(b) of opposite signs, to the
 * rounding level of the abscissa.  *width receives the final bracket.
 * Returns 0, or -1 without convergence (or a non-finite value). */
static int zeroin(double (*fn)(const void *, double), const void *ctx, double a, double b,
                  double fa, double fb, double *root, double *width)
{
	double c = a, fc = fa, d = b - a, e = d;
	for (int it = 0; it < 300; it++) {
		if ((fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0)) {
			c = a;
			fc = fa;
			d = e = b - a;
		}
		if (fabs(fc) < fabs(fb)) {
			a = b; b = c; c = a;
			fa = fb; fb = fc; fc = fa;
		}
		const double tol = 2.0 * DBL_EPSILON * fabs(b);
		const double m = 0.5 * (c - b);
		if (fabs(m) <= tol || fb == 0.0) {
			*root = b;
			*width = fb == 0.0 ? 0.0 : fabs(c - b);
			return 0;
		}
		if (fabs(e) >= tol && fabs(fa) > fabs(fb)) {
			double p, q, s = fb / fa;
			if (a == c) {
				p = 2.0 * m * s;
				q = 1.0 - s;
			} else {
				const double qq = fa / fc, r = fb / fc;
				p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
				q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
			}
			if (p > 0.0)
				q = -q;
			else
				p = -p;
			if (2.0 * p < fmin(3.0 * m * q - fabs(tol * q), fabs(e * q))) {
				e = d;
				d = p / q;
			} else {
				d = e = m;
			}
		} else {
			d = e = m;
		}
		a = b;
		fa = fb;
		b += fabs(d) > tol ? d : (m > 0.0 ? tol : -tol);
		fb = fn(ctx, b);
		if (!isfinite(fb))
			return -1;
	}
	return -1;
}

static double u_of(double f_hz)
{
	const double w = CORE_TWO_PI * f_hz;
	return w * w;
}

static double f_of(double u)
{
	return sqrt(u) / CORE_TWO_PI;
}

/* Positive roots u of p0 - p2 u + p4 u^2 (the real part of p(jw)): for the
 * denominator the undamped natural frequencies, for a numerator its
 * undamped antiresonances.  Appended to seeds as frequencies. */
static int even_roots(const double p[5], double *seeds)
{
	const double a = p[4], b = -p[2], c = p[0];
	int n = 0;
	double r[2];
	if (a == 0.0) {
		if (b != 0.0)
			r[n++] = -c / b;
	} else {
		const double disc = b * b - 4.0 * a * c;
		if (disc >= 0.0) {
			const double q = -0.5 * (b + copysign(sqrt(disc), b));
			if (q != 0.0) {
				r[n++] = q / a;
				r[n++] = c / q;
			}
		}
	}
	int kept = 0;
	for (int i = 0; i < n; i++)
		if (r[i] > 0.0 && isfinite(r[i]))
			seeds[kept++] = f_of(r[i]);
	return kept;
}

/* Walks from the peak at u_pk in steps of 1 % in frequency (dir +1 up, -1
 * down) until |H|^2 falls below t->level (then refines the crossing), |H|
 * turns back up (a valley first: no half-power point), or a factor 100
 * from the peak. */
static qcar_status half_power(const tf *t, double u_pk, int dir, int *found, double *f_hz)
{
	const double step = dir > 0 ? 1.01 * 1.01 : 1.0 / (1.01 * 1.01);
	const double stop = dir > 0 ? u_pk * 1e4 : u_pk * 1e-4;
	double u_prev = u_pk, f_prev = above_level(t, u_pk);
	*found = 0;
	*f_hz = NAN;
	for (;;) {
		const double u = u_prev * step;
		if (dir > 0 ? u > stop : u < stop)
			return QCAR_OK;
		const double fu = above_level(t, u);
		if (!isfinite(fu))
			return QCAR_ENONFINITE;
		if (fu <= 0.0) {
			double root = u, width;
			if (fu < 0.0 && zeroin(above_level, t, u_prev, u, f_prev, fu, &root, &width))
				return QCAR_ENOCONVERGE;
			*found = 1;
			*f_hz = f_of(root);
			return QCAR_OK;
		}
		const double s = slope(t, u);
		if (dir > 0 ? s >= 0.0 : s <= 0.0)
			return QCAR_OK;
		u_prev = u;
		f_prev = fu;
	}
}

static qcar_status refine(const tf *t, const qcar_vehicle *v, double u_rise, double u_fall,
                          double s_rise, double s_fall, qcar_peak *pk)
{
	double u, width;
	if (zeroin(slope, t, u_rise, u_fall, s_rise, s_fall, &u, &width))
		return QCAR_ENOCONVERGE;
	pk->f_hz = f_of(u);
	/* Relative error in f is half that in u = w^2. */
	pk->f_rel_err = fmax(0.5 * width / u, DBL_EPSILON);
	pk->has_lo = pk->has_hi = 0;
	pk->f_lo_hz = pk->f_hi_hz = pk->bandwidth_hz = pk->zeta_hp = NAN;

	const double *d = t->den;
	const double scale = fabs(d[0]) + fabs(d[2]) * u + fabs(d[4]) * u * u;
	if (v->damping_ns_m == 0.0 && fabs(freq_even(d, u)) <= 64.0 * DBL_EPSILON * scale) {
		/* Undamped: Delta(jw) vanishes here, the peak has no finite value. */
		pk->unbounded = 1;
		pk->gain = INFINITY;
		return QCAR_OK;
	}
	pk->unbounded = 0;
	const double g2 = gain2(t, u);
	if (!isfinite(g2))
		return QCAR_ENONFINITE;
	pk->gain = sqrt(g2);
	tf level = *t;
	level.level = 0.5 * g2;
	qcar_status st = half_power(&level, u, -1, &pk->has_lo, &pk->f_lo_hz);
	if (st == QCAR_OK)
		st = half_power(&level, u, +1, &pk->has_hi, &pk->f_hi_hz);
	if (st != QCAR_OK)
		return st;
	if (pk->has_lo && pk->has_hi) {
		pk->bandwidth_hz = pk->f_hi_hz - pk->f_lo_hz;
		pk->zeta_hp = pk->bandwidth_hz / (2.0 * pk->f_hz);
	}
	return QCAR_OK;
}

qcar_status qcar_freq_peaks(const qcar_vehicle *vehicle, qcar_signal sig, double fmin_hz,
                            double fmax_hz, size_t grid_points, qcar_peak *peaks,
                            size_t max_peaks, size_t *n_peaks)
{
	if (!vehicle || !n_peaks || (max_peaks > 0 && !peaks))
		return QCAR_EINVAL;
	if ((int)sig < 0 || sig >= QCAR_SIG_COUNT)
		return QCAR_EINVAL;
	qcar_status st = qcar_vehicle_validate(vehicle);
	if (st != QCAR_OK)
		return st;
	if (!(isfinite(fmin_hz) && isfinite(fmax_hz) && fmin_hz > 0.0 && fmin_hz < fmax_hz) ||
	    grid_points < 2)
		return QCAR_ERANGE;
	*n_peaks = 0;
	tf t;
	freq_tf(vehicle, sig, t.num, t.den);   /* balanced: no overflow when squared */
	t.level = 0.0;

	/* Extra points that split a cell holding both a sharp peak and a
	 * nearby antiresonance, sorted ascending. */
	double seeds[8];
	int n_seeds = even_roots(t.den, seeds);
	/* A lightly damped peak sits just below its undamped frequency. */
	for (int i = 0, m = n_seeds; i < m; i++) {
		seeds[n_seeds++] = seeds[i] / 1.01;
		seeds[n_seeds++] = seeds[i] * 1.01;
	}
	n_seeds += even_roots(t.num, seeds + n_seeds);
	for (int i = 1; i < n_seeds; i++)
		for (int j = i; j > 0 && seeds[j - 1] > seeds[j]; j--) {
			double tmp = seeds[j];
			seeds[j] = seeds[j - 1];
			seeds[j - 1] = tmp;
		}

	const double lo = log(fmin_hz), step = (log(fmax_hz) - lo) / (double)(grid_points - 1);
	size_t found = 0, next_grid = 0;
	int next_seed = 0;
	double rise_u = 0.0, rise_s = 0.0, last_f = 0.0;
	int last_sign = 0;
	while (next_grid < grid_points) {
		double f = next_grid == 0 ? fmin_hz
		         : next_grid == grid_points - 1 ? fmax_hz
		         : exp(lo + step * (double)next_grid);
		while (next_seed < n_seeds && !(seeds[next_seed] > last_f))
			next_seed++;
		if (next_seed < n_seeds && seeds[next_seed] < f && seeds[next_seed] > fmin_hz)
			f = seeds[next_seed++];
		else
			next_grid++;
		last_f = f;
		const double u = u_of(f), s = slope(&t, u);
		if (!isfinite(s))
			return QCAR_ENONFINITE;
		if (s > 0.0) {
			last_sign = 1;
			rise_u = u;
			rise_s = s;
		} else if (s < 0.0) {
			if (last_sign > 0) {
				qcar_peak pk;
				st = refine(&t, vehicle, rise_u, u, rise_s, s, &pk);
				if (st != QCAR_OK)
					return st;
				if (found < max_peaks)
					peaks[found] = pk;
				found++;
			}
			last_sign = -1;
		}
	}
	*n_peaks = found;
	return QCAR_OK;
}
