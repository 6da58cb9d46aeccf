/* ride_coherence.c - the coherence of the road heights on two parallel
 * tracks of an isotropic surface (Dodds and Robson), rho = 2^(1 - nu)
 * a^nu K_nu(a) / Gamma(nu), and 1 - rho without cancellation as a -> 0
 * (doc/theory-road.md, "The road on any model"). */
#include "road/road_private.h"

#include <float.h>
#include <complex.h>
#include <math.h>

/* Both rules below are trapezoid rules on the whole line for integrands
 * that are entire and decay in the strip |Im t| < pi/2: their error falls
 * as exp(-pi^2 / h) times |Gamma(nu + 2 pi i / h)| / Gamma(nu), below
 * 1e-19 of the normaliser at this step for every nu <= 5/2. */
#define COH_STEP 0.2
/* For large a the integrand of K_nu is about exp(-a t^2 / 2), on which
 * the rule errs by 2 exp(-2 pi^2 / (a h^2)): e^-54 for h = 0.6 / sqrt(a). */
#define COH_STEP_A 0.6
/* A term below exp(-COH_CUT) of the largest is left out. */
#define COH_CUT 46.0
/* Below this a the difference rule gives 1 - rho; above it rho is at
 * most 0.86 (nu = 5/2) and 1 - rho loses at most one digit to the subtraction. */
#define COH_SMALL_A 1.0
/* From here on the asymptotic series of K_nu. */
#define COH_LARGE_A 20.0

static const double LN2 = 0.693147180559945309417232121458176568;

/* e^a K_nu(a) for a >= COH_LARGE_A by its asymptotic series (Abramowitz
 * and Stegun 9.7.2), sqrt(pi / (2 a)) sum_k prod_{i <= k} (4 nu^2 - (2 i -
 * 1)^2) / (8 i a): at a = 20 the terms fall below 1e-17 of the sum within
 * 27 of them, long before they grow again (near k = 2 a). */
static double bessel_k_large(double nu, double a)
{
	const double mu = 4.0 * nu * nu;
	double t = 1.0, sum = 1.0;
	for (int k = 1; k < 60; k++) {
		t *= (mu - (2.0 * k - 1.0) * (2.0 * k - 1.0)) / (8.0 * k * a);
		sum += t;
		if (fabs(t) < 1e-17 * fabs(sum))
			break;
	}
	return sqrt(CORE_PI / (2.0 * a)) * sum;
}

double road_bessel_k_scaled(double nu, double a)
{
	if (!(a > 0.0) || !isfinite(a) || !isfinite(nu))
		return NAN;
	/* e^a K_nu(a) = int_0^inf exp(-a (cosh t - 1)) cosh(nu t) dt, the
	 * integrand even in t: h (f(0) / 2 + sum_k f(k h)).  cosh t - 1 =
	 * 2 sinh^2(t / 2) without cancellation; e^(+-nu t) by products. */
	nu = fabs(nu);
	if (a >= COH_LARGE_A)
		return bessel_k_large(nu, a);
	/* the integrand's peak at t = 0 narrows as a^-1/2: the step with it */
	const double h = fmin(COH_STEP, COH_STEP_A / sqrt(a)), up = exp(nu * h), cut = exp(-COH_CUT);
	double sum = 0.5, peak = 1.0, ep = 1.0, em = 1.0;
	for (int k = 1;; k++) {
		const double t = k * h, sh = sinh(0.5 * t);
		ep *= up, em /= up;
		const double term = 0.5 * exp(-2.0 * a * sh * sh) * (ep + em);
		sum += term;
		peak = fmax(peak, term);
		/* past the maximum of the exponent (a sinh t > nu) and negligible */
		if (term < cut * peak && a * 2.0 * sh * sqrt(1.0 + sh * sh) > nu)
			break;
	}
	return h * sum;
}

/* 1 - a K_1(a) for a < COH_SMALL_A (nu = 1, w = 2), from A&S 9.6.11:
 *     1 - a K_1(a) = z sum_k (psi(k + 1) + psi(k + 2) - ln z) z^k / (k! (k + 1)!),
 * z = a^2 / 4; every term is positive for z < e^(1 - 2 gamma) = 0.86. */
static double one_minus_k1(double a)
{
	const double z = 0.25 * a * a, lz = log(z);
	const double euler = 0.577215664901532860606512090082402431;
	double c = 1.0, psi = 1.0 - 2.0 * euler, sum = 0.0, zk = 1.0;   /* psi(1) + psi(2) */
	for (int k = 0; k < 30; k++) {
		const double term = c * zk * (psi - lz);
		sum += term;
		if (term < 1e-18 * sum)
			break;
		zk *= z;
		c /= (k + 1.0) * (k + 2.0);
		psi += 1.0 / (k + 1.0) + 1.0 / (k + 2.0);
	}
	return z * sum;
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
		const double base = exp(nu * t - x), em = expm1(-z / x);
		s_one -= base * em;
		s_rho += base + base * em;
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
		if (nu == 1.0) {
			*one_minus = one_minus_k1(a);
			*rho = 1.0 - *one_minus;
		} else {
			small_a(nu, a, rho, one_minus);
		}
		return;
	}
	/* rho = 2^(1 - nu) a^nu e^-a (e^a K_nu(a)) / Gamma(nu) */
	const double k = road_bessel_k_scaled(nu, a);
	*rho = exp((1.0 - nu) * LN2 + nu * log(a) - a - lgamma(nu)) * k;
	*one_minus = 1.0 - *rho;
}

double complex road_coherence_iso_large(double nu, double complex a)
{
	/* 2^(1 - nu) a^nu K_nu(a) / Gamma(nu), K_nu(a) = sqrt(pi / (2 a)) e^-a
	 * sum_k prod_{i <= k} (4 nu^2 - (2 i - 1)^2) / (8 i a), the terms
	 * taken while they fall (their smallest is about e^(-2 |a|)) */
	const double mu = 4.0 * nu * nu;
	double complex t = 1.0, sum = 1.0;
	const double complex inv = 1.0 / (8.0 * a);
	double prev = 1.0;
	for (int k = 1; k < 80; k++) {
		t *= (mu - (2.0 * k - 1.0) * (2.0 * k - 1.0)) / k * inv;
		const double m = creal(t) * creal(t) + cimag(t) * cimag(t);   /* |t|^2 */
		if (m > prev)
			break;
		sum += t;
		prev = m;
		if (m < 1e-34 * (creal(sum) * creal(sum) + cimag(sum) * cimag(sum)))
			break;
	}
	const double c = (1.0 - nu) * LN2 + 0.5 * log(0.5 * CORE_PI) - lgamma(nu);
	return cexp(c + (nu - 0.5) * clog(a) - a) * sum;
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
