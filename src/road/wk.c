/* wk.c - the ISO 2631-1 weighting Wk as four second-order sections: its
 * response, a state-space realisation in real Schur form, and the comfort
 * reading of ISO 2631-1 Annex C. */
#include "road/road_private.h"

#include <math.h>
#include <string.h>

/* H(s) = (n2 s^2 + n1 s + n0) / (s^2 + a1 s + a0), in the order the
 * signal passes them. */
typedef struct section {
	double n2, n1, n0, a1, a0;
} section;

enum { NSECTION = QCAR_WK_NSTATE / 2 };

static void sections(section s[NSECTION])
{
	const double w1 = CORE_TWO_PI * QCAR_WK_F1_HZ, w2 = CORE_TWO_PI * QCAR_WK_F2_HZ;
	const double w3 = CORE_TWO_PI * QCAR_WK_F3_HZ, w4 = CORE_TWO_PI * QCAR_WK_F4_HZ;
	const double w5 = CORE_TWO_PI * QCAR_WK_F5_HZ, w6 = CORE_TWO_PI * QCAR_WK_F6_HZ;
	const double sqrt2 = 1.41421356237309504880168872420969808;   /* 1 / Q1 */
	/* high-pass and low-pass of the band limitation (Butterworth) */
	s[0] = (section){ 1.0, 0.0, 0.0, sqrt2 * w1, w1 * w1 };
	s[1] = (section){ 0.0, 0.0, w2 * w2, sqrt2 * w2, w2 * w2 };
	/* acceleration-velocity transition: w4^2 (1 + s/w3) over the poles */
	s[2] = (section){ 0.0, w4 * w4 / w3, w4 * w4, w4 / QCAR_WK_Q4, w4 * w4 };
	/* upward step */
	s[3] = (section){ 1.0, w5 / QCAR_WK_Q5, w5 * w5, w6 / QCAR_WK_Q6, w6 * w6 };
}

double complex qcar_wk_eval(double f_hz)
{
	if (!isfinite(f_hz) || !(f_hz >= 0.0))
		return CMPLX(NAN, NAN);
	section s[NSECTION];
	sections(s);
	const double w = CORE_TWO_PI * f_hz, w2 = w * w;
	double complex h = 1.0;
	for (int i = 0; i < NSECTION; i++)
		h *= CMPLX(s[i].n0 - s[i].n2 * w2, s[i].n1 * w) / CMPLX(s[i].a0 - w2, s[i].a1 * w);
	return h;
}

double road_wk_gain2(double omega_rad_s)
{
	section s[NSECTION];
	sections(s);
	const double w2 = omega_rad_s * omega_rad_s;
	double num = 1.0, den = 1.0;
	for (int i = 0; i < NSECTION; i++) {
		const double nr = s[i].n0 - s[i].n2 * w2, ni = s[i].n1 * omega_rad_s;
		const double dr = s[i].a0 - w2, di = s[i].a1 * omega_rad_s;
		num *= nr * nr + ni * ni;
		den *= dr * dr + di * di;
	}
	return num / den;
}

qcar_status qcar_wk_state_space(qcar_wk *wk)
{
	if (!wk)
		return QCAR_EINVAL;
	section s[NSECTION];
	sections(s);
	memset(wk, 0, sizeof *wk);
	/* Section k = d + (r1 s + r0) / ((s - sigma)^2 + omega^2), realised as
	 * x' = [[sigma, omega], [-omega, sigma]] x + (0, 1)^T u,
	 * y = (c1, c2) x + d u, with c2 = r1, c1 = (r0 + r1 sigma) / omega.
	 * Section k sits at rows 2 (NSECTION - 1 - k): later sections first,
	 * so that every section depends on the ones below it only and A is
	 * upper block triangular. */
	double c[NSECTION][2], d[NSECTION];
	int at[NSECTION];
	for (int k = 0; k < NSECTION; k++) {
		const double sigma = -0.5 * s[k].a1;
		const double omega = sqrt(s[k].a0 - sigma * sigma);   /* every section: complex poles */
		const double r1 = s[k].n1 - s[k].n2 * s[k].a1, r0 = s[k].n0 - s[k].n2 * s[k].a0;
		const int p = at[k] = 2 * (NSECTION - 1 - k);
		wk->a[p][p] = sigma, wk->a[p][p + 1] = omega;
		wk->a[p + 1][p] = -omega, wk->a[p + 1][p + 1] = sigma;
		c[k][0] = (r0 + r1 * sigma) / omega, c[k][1] = r1;
		d[k] = s[k].n2;
	}
	/* The input of section k is y_(k-1) = c_(k-1) x_(k-1) + d_(k-1) u_(k-1):
	 * unrolled, gain[j] is what state block j contributes to it and g_u
	 * what u contributes. */
	double gain[NSECTION][2] = { { 0 } };
	double g_u = 1.0;
	for (int k = 0; k < NSECTION; k++) {
		const int p = at[k];
		for (int j = 0; j < k; j++)
			for (int m = 0; m < 2; m++)
				wk->a[p + 1][at[j] + m] = gain[j][m];
		wk->b[p + 1] = g_u;
		/* now the output of section k */
		for (int j = 0; j < k; j++)
			for (int m = 0; m < 2; m++)
				gain[j][m] *= d[k];
		gain[k][0] = c[k][0], gain[k][1] = c[k][1];
		g_u *= d[k];
	}
	for (int k = 0; k < NSECTION; k++)
		for (int m = 0; m < 2; m++)
			wk->c[at[k] + m] = gain[k][m];
	wk->d = g_u;
	return QCAR_OK;
}

static const char *const comfort_names[QCAR_COMFORT_COUNT] = {
	"not uncomfortable", "a little uncomfortable", "fairly uncomfortable",
	"uncomfortable", "very uncomfortable", "extremely uncomfortable"
};

const char *qcar_comfort_name(qcar_comfort comfort)
{
	return (unsigned)comfort < QCAR_COMFORT_COUNT ? comfort_names[comfort] : NULL;
}

qcar_status qcar_comfort_of(double awk_m_s2, qcar_comfort *first, qcar_comfort *last)
{
	if (!first || !last || !isfinite(awk_m_s2) || !(awk_m_s2 >= 0.0))
		return QCAR_EINVAL;
	/* Annex C, m/s^2; the two ends open. */
	static const double lo[QCAR_COMFORT_COUNT] = { -INFINITY, 0.315, 0.5, 0.8, 1.25, 2.0 };
	static const double hi[QCAR_COMFORT_COUNT] = { 0.315, 0.63, 1.0, 1.6, 2.5, INFINITY };
	int a = -1, b = -1;
	for (int i = 0; i < QCAR_COMFORT_COUNT; i++) {
		const int in = i == 0 ? awk_m_s2 < hi[i]
		             : i == QCAR_COMFORT_COUNT - 1 ? awk_m_s2 > lo[i]
		             : awk_m_s2 >= lo[i] && awk_m_s2 <= hi[i];
		if (in) {
			if (a < 0)
				a = i;
			b = i;
		}
	}
	*first = (qcar_comfort)a;
	*last = (qcar_comfort)b;
	return QCAR_OK;
}
