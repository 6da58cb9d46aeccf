/* weight.c - the frequency weightings of ISO 2631-1 (Wk, Wd, We, Wc, Wf)
 * as cascades of second-order sections: their responses and a
 * state-space realisation in real Schur form. */
#include "road/road_private.h"

#include <math.h>
#include <string.h>

/* H(s) = (n2 s^2 + n1 s + n0) / (s^2 + a1 s + a0), in the order the
 * signal passes them. */
typedef struct section {
	double n2, n1, n0, a1, a0;
} section;

enum { MAX_SECTION = QCAR_WEIGHT_MAX_NSTATE / 2 };

/* ISO 2631-1 Table A.2 (the same in ISO 8041-1): INFINITY where the
 * standard writes an infinite frequency. */
static const qcar_weight_constants table[] = {
	[QCAR_WEIGHT_WK] = { QCAR_WK_F1_HZ, QCAR_WK_F2_HZ, QCAR_WK_F3_HZ, QCAR_WK_F4_HZ, QCAR_WK_Q4,
	                     QCAR_WK_F5_HZ, QCAR_WK_Q5, QCAR_WK_F6_HZ, QCAR_WK_Q6 },
	[QCAR_WEIGHT_WD] = { 0.4, 100.0, 2.0, 2.0, 0.63, INFINITY, 1.0, INFINITY, 1.0 },
	[QCAR_WEIGHT_WE] = { 0.4, 100.0, 1.0, 1.0, 0.63, INFINITY, 1.0, INFINITY, 1.0 },
	[QCAR_WEIGHT_WC] = { 0.4, 100.0, 8.0, 8.0, 0.63, INFINITY, 1.0, INFINITY, 1.0 },
	[QCAR_WEIGHT_WF] = { 0.08, 0.63, INFINITY, 0.25, 0.86, 0.0625, 0.80, 0.1, 0.80 },
};

static int known(qcar_weighting w)
{
	return w >= QCAR_WEIGHT_WK && w <= QCAR_WEIGHT_WF;
}

/* The body of the sections of weighting w (known(w)) into s, computed in
 * the floating type T with the constants two_pi and sqrt2 of that type;
 * returns their count.  One text for the double sections (the
 * realisation, the gains) and the long double ones (the fixed basis of
 * the Lyapunov route, road_weight_sections_ld). */
#define SECTIONS_BODY(T, SECTION, w, s, two_pi, sqrt2)                                        \
	const qcar_weight_constants *p = &table[w];                                            \
	const T w1 = two_pi * p->f1_hz, w2 = two_pi * p->f2_hz;                                \
	const T w3 = two_pi * p->f3_hz, w4 = two_pi * p->f4_hz;                                \
	/* high-pass and low-pass of the band limitation (Butterworth, 1 / Q1 = 1 / Q2 =     \
	 * sqrt 2) */                                                                          \
	s[0] = (SECTION){ 1.0, 0.0, 0.0, sqrt2 * w1, w1 * w1 };                                \
	s[1] = (SECTION){ 0.0, 0.0, w2 * w2, sqrt2 * w2, w2 * w2 };                            \
	/* acceleration-velocity transition: w4^2 (1 + s/w3) over the poles;                   \
	 * f3 infinite (Wf) leaves the poles alone */                                          \
	s[2] = (SECTION){ 0.0, isinf(p->f3_hz) ? 0.0 : w4 * w4 / w3, w4 * w4, w4 / p->q4, w4 * w4 }; \
	if (isinf(p->f5_hz))                                                                   \
		return 3; /* no upward step */                                                     \
	/* upward step, from (f5 / f6)^2 below f5 to 1 above f6 */                             \
	const T w5 = two_pi * p->f5_hz, w6 = two_pi * p->f6_hz;                                \
	s[3] = (SECTION){ 1.0, w5 / p->q5, w5 * w5, w6 / p->q6, w6 * w6 };                     \
	return 4

/* The sections in double.  Inline, so that for a constant w the compiler
 * folds the table in. */
static inline int sections(qcar_weighting w, section s[MAX_SECTION])
{
	SECTIONS_BODY(double, section, w, s, CORE_TWO_PI, 1.41421356237309504880168872420969808);
}

/* A literal of CORE_PI's digits as a long double. */
#define LONG_LITERAL_(x) x##L
#define LONG_LITERAL(x) LONG_LITERAL_(x)

int road_weight_sections_ld(qcar_weighting w, road_section_ld s[QCAR_WEIGHT_MAX_NSTATE / 2])
{
	if (!known(w))
		return 0;
	SECTIONS_BODY(long double, road_section_ld, w, s, 2.0L * LONG_LITERAL(CORE_PI),
	              1.41421356237309504880168872420969808L);
}

qcar_status qcar_weight_constants_of(qcar_weighting w, qcar_weight_constants *c)
{
	if (!c || !known(w))
		return QCAR_EINVAL;
	*c = table[w];
	return QCAR_OK;
}

int qcar_weight_nstate(qcar_weighting w)
{
	if (w == QCAR_WEIGHT_NONE)
		return 0;
	if (!known(w))
		return -1;
	section s[MAX_SECTION];
	return 2 * sections(w, s);
}

double complex qcar_weight_eval(qcar_weighting w, double f_hz)
{
	if (!isfinite(f_hz) || !(f_hz >= 0.0) || !(w == QCAR_WEIGHT_NONE || known(w)))
		return CMPLX(NAN, NAN);
	if (w == QCAR_WEIGHT_NONE)
		return 1.0;
	section s[MAX_SECTION];
	const int n = sections(w, s);
	const double om = CORE_TWO_PI * f_hz, om2 = om * om;
	double complex h = 1.0;
	for (int i = 0; i < n; i++)
		h *= CMPLX(s[i].n0 - s[i].n2 * om2, s[i].n1 * om) / CMPLX(s[i].a0 - om2, s[i].a1 * om);
	return h;
}

double complex road_weight_eval_s(qcar_weighting w, double complex s)
{
	if (w == QCAR_WEIGHT_NONE)
		return 1.0;
	if (!known(w))
		return CMPLX(NAN, NAN);
	section sec[MAX_SECTION];
	const int n = sections(w, sec);
	double complex h = 1.0;
	for (int i = 0; i < n; i++)
		h *= ((sec[i].n2 * s + sec[i].n1) * s + sec[i].n0) / ((s + sec[i].a1) * s + sec[i].a0);
	return h;
}

double complex qcar_wk_eval(double f_hz)
{
	return qcar_weight_eval(QCAR_WEIGHT_WK, f_hz);
}

static inline double gain2(const section *s, int n, double omega_rad_s)
{
	const double om2 = omega_rad_s * omega_rad_s;
	double num = 1.0, den = 1.0;
	for (int i = 0; i < n; i++) {
		const double nr = s[i].n0 - s[i].n2 * om2, ni = s[i].n1 * omega_rad_s;
		const double dr = s[i].a0 - om2, di = s[i].a1 * omega_rad_s;
		num *= nr * nr + ni * ni;
		den *= dr * dr + di * di;
	}
	return num / den;
}

double road_weight_gain2(qcar_weighting w, double omega_rad_s)
{
	if (w == QCAR_WEIGHT_NONE)
		return 1.0;
	if (!known(w) || !isfinite(omega_rad_s))
		return NAN;
	section s[MAX_SECTION];
	const int n = sections(w, s);
	return gain2(s, n, omega_rad_s);
}

/* Wk's sections as constants (the quadrature's inner loop calls this). */
double road_wk_gain2(double omega_rad_s)
{
	section s[MAX_SECTION];
	const int n = sections(QCAR_WEIGHT_WK, s);
	return gain2(s, n, omega_rad_s);
}

int road_weight_poles(qcar_weighting w, double complex *pole, double complex *residue)
{
	if (!known(w) || !pole || !residue)
		return -1;
	section s[MAX_SECTION];
	const int ns = sections(w, s);
	for (int k = 0; k < ns; k++) {
		const double sigma = -0.5 * s[k].a1;
		const double omega = sqrt(s[k].a0 - sigma * sigma);   /* complex poles, Q > 1/2 */
		for (int half = 0; half < 2; half++) {
			const double complex p = CMPLX(sigma, half ? -omega : omega);
			/* this section's residue, (n2 p^2 + n1 p + n0) / (p - conj p),
			 * times the other sections' values at p */
			double complex r = (s[k].n2 * p * p + s[k].n1 * p + s[k].n0) / (p - conj(p));
			for (int j = 0; j < ns; j++)
				if (j != k)
					r *= (s[j].n2 * p * p + s[j].n1 * p + s[j].n0) /
					     (p * p + s[j].a1 * p + s[j].a0);
			pole[2 * k + half] = p;
			residue[2 * k + half] = r;
		}
	}
	return 2 * ns;
}

qcar_status qcar_weight_state_space(qcar_weighting w, qcar_weight_ss *ss)
{
	if (!ss || !(w == QCAR_WEIGHT_NONE || known(w)))
		return QCAR_EINVAL;
	memset(ss, 0, sizeof *ss);
	if (w == QCAR_WEIGHT_NONE) {
		ss->d = 1.0;   /* y = u, no states */
		return QCAR_OK;
	}
	section s[MAX_SECTION];
	const int ns = sections(w, s);
	ss->n = 2 * ns;
	/* Section k = d + (r1 s + r0) / ((s - sigma)^2 + omega^2), realised as
	 * x' = [[sigma, omega], [-omega, sigma]] x + (0, 1)^T u,
	 * y = (c1, c2) x + d u, with c2 = r1, c1 = (r0 + r1 sigma) / omega.
	 * Section k sits at rows 2 (ns - 1 - k): later sections first, so
	 * that every section depends on the ones below it only and A is upper
	 * block triangular. */
	double c[MAX_SECTION][2], d[MAX_SECTION];
	int at[MAX_SECTION];
	for (int k = 0; k < ns; k++) {
		const double sigma = -0.5 * s[k].a1;
		/* every section of the five: complex poles (Q > 1/2) */
		const double omega = sqrt(s[k].a0 - sigma * sigma);
		const double r1 = s[k].n1 - s[k].n2 * s[k].a1, r0 = s[k].n0 - s[k].n2 * s[k].a0;
		const int p = at[k] = 2 * (ns - 1 - k);
		ss->a[p][p] = sigma, ss->a[p][p + 1] = omega;
		ss->a[p + 1][p] = -omega, ss->a[p + 1][p + 1] = sigma;
		c[k][0] = (r0 + r1 * sigma) / omega, c[k][1] = r1;
		d[k] = s[k].n2;
	}
	/* The input of section k is y_(k-1) = c_(k-1) x_(k-1) + d_(k-1) u_(k-1):
	 * unrolled, gain[j] is what state block j contributes to it and g_u
	 * what u contributes. */
	double gain[MAX_SECTION][2] = { { 0 } };
	double g_u = 1.0;
	for (int k = 0; k < ns; k++) {
		const int p = at[k];
		for (int j = 0; j < k; j++)
			for (int m = 0; m < 2; m++)
				ss->a[p + 1][at[j] + m] = gain[j][m];
		ss->b[p + 1] = g_u;
		/* now the output of section k */
		for (int j = 0; j < k; j++)
			for (int m = 0; m < 2; m++)
				gain[j][m] *= d[k];
		gain[k][0] = c[k][0], gain[k][1] = c[k][1];
		g_u *= d[k];
	}
	for (int k = 0; k < ns; k++)
		for (int m = 0; m < 2; m++)
			ss->c[at[k] + m] = gain[k][m];
	ss->d = g_u;
	return QCAR_OK;
}

qcar_status qcar_wk_state_space(qcar_wk *wk)
{
	if (!wk)
		return QCAR_EINVAL;
	qcar_weight_ss ss;
	qcar_weight_state_space(QCAR_WEIGHT_WK, &ss);
	_Static_assert(QCAR_WK_NSTATE == QCAR_WEIGHT_MAX_NSTATE, "Wk fills the largest realisation");
	memcpy(wk->a, ss.a, sizeof wk->a);
	memcpy(wk->b, ss.b, sizeof wk->b);
	memcpy(wk->c, ss.c, sizeof wk->c);
	wk->d = ss.d;
	return QCAR_OK;
}
