/* phase.c - unwrapped phase against the analytic phase trend, whose poles
 * come from a modal analysis already made (no eigen-solver here). */
#include "freq/freq_private.h"

#include <math.h>

#define DEG (180.0 / CORE_PI)

/* Principal value in (-180, 180]. */
static double principal_deg(double a)
{
	a = fmod(a, 360.0);
	if (a > 180.0)
		a -= 360.0;
	else if (a <= -180.0)
		a += 360.0;
	return a;
}

/* Roots of c0 + c1 s + c2 s^2 (degree 0 to 2, leading coefficient nonzero). */
static int small_roots(const double *c, int degree, double *re, double *im)
{
	if (degree == 1) {
		re[0] = -c[0] / c[1];
		im[0] = 0.0;
		return 1;
	}
	if (degree != 2)
		return 0;
	const double a = c[2], b = c[1], cc = c[0];
	const double disc = b * b - 4.0 * a * cc;
	if (disc < 0.0) {
		re[0] = re[1] = -b / (2.0 * a);
		im[0] = sqrt(-disc) / (2.0 * a);
		im[1] = -im[0];
	} else {
		/* The form without cancellation. */
		const double q = -0.5 * (b + copysign(sqrt(disc), b));
		re[0] = q / a;
		re[1] = q != 0.0 ? cc / q : 0.0;
		im[0] = im[1] = 0.0;
	}
	return 2;
}

/* The real part of jw - r for a root r = re + j im in the closed left
 * half plane: -re, and 0 for a root on the axis (C = 0, or a rounding
 * error of that size), taken as the limit from the left. */
static double root_x(double re)
{
	return re < 0.0 ? -re : 0.0;
}

void freq_trend_init(freq_trend *t, const qcar_vehicle *vehicle, const qcar_modes *modes,
                     qcar_signal sig)
{
	double num[5], den[5];
	freq_tf(vehicle, sig, num, den);
	int lo = 0, hi = 4;
	while (lo < 4 && num[lo] == 0.0)
		lo++;
	while (hi > lo && num[hi] == 0.0)
		hi--;
	/* Near w = 0, H ~ num[lo] (jw)^lo / den[0]: lo quarter turns, and half a
	 * turn more for a negative coefficient. */
	t->phi0_deg = principal_deg(90.0 * lo + (num[lo] / den[0] < 0.0 ? 180.0 : 0.0));
	t->n_zero = small_roots(num + lo, hi - lo, t->zero_re, t->zero_im);
	/* The poles are the eigenvalues of A, whatever the output. */
	t->n_pole = QCAR_NSTATE;
	for (int i = 0; i < QCAR_NSTATE; i++) {
		t->pole_re[i] = modes->pole[i].re;
		t->pole_im[i] = modes->pole[i].im;
	}
	for (int i = 0; i < t->n_zero; i++)
		t->zero_base[i] = freq_atan2_rough(-t->zero_im[i], root_x(t->zero_re[i]));
	for (int i = 0; i < t->n_pole; i++)
		t->pole_base[i] = freq_atan2_rough(-t->pole_im[i], root_x(t->pole_re[i]));
}

/* atan(t) / t as a polynomial in t^2 on [0, 1], least squares on
 * Chebyshev nodes: within 4.1e-8 of atan(t) (tests/test_freq.c checks
 * FREQ_ATAN2_ROUGH_ERR against atan2). */
static const double atan_poly[] = {
	0.99999943684314718, -0.33330106677687943, 0.19948508985754804, -0.13915802260627813,
	0.09656256470275984, -0.056063176726411701, 0.021946611030654553, -0.0040733094639073125,
};

double freq_atan2_rough(double y, double x)
{
	const double ay = fabs(y);
	if (!(ay > 0.0 || x > 0.0))
		return ay == 0.0 && x == 0.0 ? 0.0 : NAN;
	const int steep = ay > x;
	const double t = steep ? x / ay : ay / x, u = t * t;
	double p = atan_poly[7];
	for (int k = 6; k >= 0; k--)
		p = p * u + atan_poly[k];
	const double a = steep ? 0.5 * CORE_PI - t * p : t * p;
	return copysign(a, y);
}

/* arg(jw - r) - arg(-r) for a root r: jw - r has a real part >= 0, so
 * the argument stays in [-90, 90] degrees and never wraps.  By libm's
 * atan2, or by freq_atan2_rough less the root's turn at w = 0 (base). */
static double root_turn(double re, double im, double base, double w, int rough)
{
	const double x = root_x(re);
	return rough ? freq_atan2_rough(w - im, x) - base : atan2(w - im, x) - atan2(-im, x);
}

/* The trend in degrees: the roots' turns summed, by either arctangent;
 * rough, within (n_zero + n_pole) 2 FREQ_ATAN2_ROUGH_ERR radians of the
 * libm sum. */
static double trend_sum_deg(const freq_trend *t, double w, int rough)
{
	const double aw = fabs(w);
	double sum = 0.0;
	for (int i = 0; i < t->n_zero; i++)
		sum += root_turn(t->zero_re[i], t->zero_im[i], t->zero_base[i], aw, rough);
	for (int i = 0; i < t->n_pole; i++)
		sum -= root_turn(t->pole_re[i], t->pole_im[i], t->pole_base[i], aw, rough);
	const double deg = t->phi0_deg + sum * DEG;
	return w < 0.0 ? -deg : deg;
}

double freq_trend_deg(const freq_trend *t, double w)
{
	return trend_sum_deg(t, w, 0);
}

double freq_phase_deg(const freq_trend *t, double complex h, double w)
{
	if (creal(h) == 0.0 && cimag(h) == 0.0)
		return freq_trend_deg(t, w);
	return freq_snap_deg(h, trend_sum_deg(t, w, 1));
}

double freq_snap_deg(double complex h, double trend_deg)
{
	if (creal(h) == 0.0 && cimag(h) == 0.0)
		return trend_deg;
	const double p = carg(h) * DEG;
	return p + 360.0 * nearbyint((trend_deg - p) / 360.0);
}

qcar_status qcar_freq_phase(const qcar_model *model, const qcar_modes *modes, qcar_signal sig,
                            const double *f_hz, size_t n, const double complex *h,
                            double *phase_deg)
{
	if (!modes || (n > 0 && !phase_deg))
		return QCAR_EINVAL;
	qcar_status st = freq_check_args(model, sig, f_hz, n, h);
	if (st != QCAR_OK)
		return st;
	freq_trend t;
	freq_trend_init(&t, &model->vehicle, modes, sig);
	for (size_t i = 0; i < n; i++)
		phase_deg[i] = freq_phase_deg(&t, h[i], CORE_TWO_PI * f_hz[i]);
	return QCAR_OK;
}
