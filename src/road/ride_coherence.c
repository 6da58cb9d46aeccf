/* ride_coherence.c - the coherence of the road heights on two parallel
 * tracks of an isotropic surface (Dodds and Robson), rho = 2^(1 - nu)
 * a^nu K_nu(a) / Gamma(nu), and 1 - rho without cancellation as a -> 0
 * (doc/theory-road.md, "The road on any model"). */
#include "road/road_private.h"

#include <float.h>
#include <math.h>

/* Both rules below are trapezoid rules on the whole line for integrands
 * that are entire and decay in the strip |Im t| < pi/2: their error falls
 * as exp(-pi^2 / h) times |Gamma(nu + 2 pi i / h)| / Gamma(nu), below
 * 1e-19 of the normaliser at this step for every nu <= 5/2. */
#define COH_STEP 0.2
/* A term below exp(-COH_CUT) of the largest is left out. */
#define COH_CUT 46.0
/* Below this a the difference rule gives 1 - rho; above it rho is at
 * most 0.86 (nu = 5/2) and 1 - rho loses at most one digit to the subtraction. */
#define COH_SMALL_A 1.0

static const double LN2 = 0.693147180559945309417232121458176568;

double road_bessel_k_scaled(double nu, double a)
{
	if (!(a > 0.0) || !isfinite(a) || !isfinite(nu))
		return NAN;
	/* e^a K_nu(a) = int_0^inf exp(-a (cosh t - 1)) cosh(nu t) dt, the
	 * integrand even in t: h (f(0) / 2 + sum_k f(k h)).  cosh t - 1 =
	 * 2 sinh^2(t / 2) without cancellation. */
	nu = fabs(nu);
	const double h = COH_STEP;
	double sum = 0.5, peak = 1.0;
	for (int k = 1;; k++) {
		const double t = k * h, sh = sinh(0.5 * t);
		const double e = -2.0 * a * sh * sh + nu * t;
		/* cosh(nu t) = (e^(nu t) + e^(-nu t)) / 2, the second part folded in */
		const double term = 0.5 * (exp(e) + exp(e - 2.0 * nu * t));
		sum += term;
		peak = fmax(peak, term);
		/* past the maximum of the exponent (a sinh t > nu) and negligible */
		if (a * sinh(t) > nu && term < exp(-COH_CUT) * peak)
			break;
	}
	return h * sum;
}

/* rho and 1 - rho for a < COH_SMALL_A by the difference rule.  With
 * x = (a / 2) e^t, Gamma(nu) (2 / a)^nu = int e^(nu t - x) dt and
 * 2 K_nu(a) = int e^(nu t - x - z / x) dt (z = a^2 / 4) over the whole
 * line, so
 *     rho     = (1 / Gamma(nu)) int e^(nu t - e^t - z e^-t) dt
 *     1 - rho = (1 / Gamma(nu)) int e^(nu t - e^t) (1 - e^(-z e^-t)) dt,
 * the second with a positive integrand: no cancellation.  Nodes t_k =
 * k h; where z e^-t > COH_CUT the factor 1 - e^(-z e^-t) is 1 to within
 * e^-COH_CUT and the rest of the sum, down to -infinity, is geometric:
 *     h sum_{k <= k0} e^(nu k h - e^(k h))
 *       = h sum_m (-1)^m / m! e^((nu + m) k0 h) / (1 - e^(-(nu + m) h)). */
static void small_a(double nu, double a, double *rho, double *one_minus)
{
	const double h = COH_STEP, z = 0.25 * a * a;
	/* the largest k whose z e^(-k h) still exceeds COH_CUT */
	const int k0 = (int)floor(log(z / COH_CUT) / h);
	/* the upper end: e^t - nu t > COH_CUT + 2 */
	double s_rho = 0.0, s_one = 0.0;
	for (int k = k0 + 1;; k++) {
		const double t = k * h, x = exp(t);
		const double base = exp(nu * t - x);
		s_one += base * -expm1(-z / x);
		s_rho += base * exp(-z / x);
		if (x - nu * t > COH_CUT + 2.0 && x > nu)
			break;
	}
	/* rho's terms below k0 + 1 fall double-exponentially: the exponent
	 * nu t - z e^-t decreases with t */
	for (int k = k0;; k--) {
		const double t = k * h, x = exp(t);
		const double term = exp(nu * t - x - z / x);
		s_rho += term;
		if (!(term >= exp(-COH_CUT) * s_rho))
			break;
	}
	/* 1 - rho's geometric tail */
	const double x0 = exp(k0 * h);
	double tail = 0.0, pm = 1.0;   /* pm = (-x0)^m / m! */
	for (int m = 0; m < 40; m++) {
		const double q = nu + m;
		const double t = pm * exp(nu * k0 * h) / -expm1(-q * h);
		tail += t;
		pm *= -x0 / (m + 1);
		if (fabs(pm) < 1e-22)
			break;
	}
	s_one += tail;
	const double g = tgamma(nu);
	*rho = h * s_rho / g;
	*one_minus = h * s_one / g;
}

void road_coherence_iso(double nu, double a, double *rho, double *one_minus)
{
	if (a == 0.0) {
		*rho = 1.0, *one_minus = 0.0;
		return;
	}
	if (a < COH_SMALL_A) {
		small_a(nu, a, rho, one_minus);
		return;
	}
	/* rho = 2^(1 - nu) a^nu e^-a (e^a K_nu(a)) / Gamma(nu) */
	const double k = road_bessel_k_scaled(nu, a);
	*rho = exp((1.0 - nu) * LN2 + nu * log(a) - a - lgamma(nu)) * k;
	*one_minus = 1.0 - *rho;
}

double qcar_road_coherence(qcar_coherence coherence, double waviness, double n_cyc_m,
                           double dy_m)
{
	if (!isfinite(n_cyc_m) || !(n_cyc_m > 0.0) || !isfinite(dy_m) || !(dy_m >= 0.0))
		return NAN;
	switch (coherence) {
	case QCAR_COHERENCE_IDENTICAL:
		return 1.0;
	case QCAR_COHERENCE_INDEPENDENT:
		return 0.0;
	case QCAR_COHERENCE_ISOTROPIC: {
		if (!isfinite(waviness) || !(waviness > 0.0) || !(waviness < QCAR_ROAD_WAVINESS_MAX))
			return NAN;
		double rho, one_minus;
		road_coherence_iso(0.5 * waviness, CORE_TWO_PI * n_cyc_m * dy_m, &rho, &one_minus);
		return rho;
	}
	}
	return NAN;
}
