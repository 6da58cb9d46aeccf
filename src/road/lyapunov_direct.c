/* lyapunov_direct.c - route 1 without LAPACK: the stationary covariance
 * of the car with Wk appended, solved by the structure of the system in
 * Wk's fixed modal basis (doc/theory-road.md, "The direct solve").
 *
 * The system matrix is [[A_f, b_f c], [0, A_c]] (Wk's 8 states first, fed
 * by the body acceleration c x of the car's 4), the noise enters the car
 * only, so its covariance P = [[X_ff, X_fc], [X_fc^T, X_cc]] follows in
 * three stages, each from the one before.  In coordinates where A_f is
 * diag(lambda_i) (Wk's poles, b_f all ones, c_f its residues g_i):
 *
 *     A_c X_cc + X_cc A_c^T + W b_c b_c^T = 0      in closed form
 *     row i of X_fc: x_i^T, (s_i I - A_c) x_i = X_cc c^T, s_i = -lambda_i
 *                                                  a 2 x 2 complex solve each
 *     X_ff[i][l] = -(w_i + w_l) / (lambda_i + lambda_l),  w_i = c x_i
 *
 * and the weighted variance c_f X_ff c_f^T collapses to
 * sum_i kappa_i w_i, kappa_i = 2 g_i Wk(s_i): constants of Wk alone, made
 * once.  The sum cancels where the car moves slowly beside Wk's
 * high-pass, so it is taken in long double. */
#include "road/road_private.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <string.h>

/* NP: Wk's pole pairs, one of each conjugate pair kept (the other's
 * terms are the conjugates). */
enum { NF = QCAR_WK_NSTATE, NC = ROAD_NX, NP = QCAR_WK_NSTATE / 2 };

/* 2^e times x, as ldexp(x, e) (exact, or rounded once where the result
 * is subnormal), by a product where 2^e is a normal double. */
static inline double times_power_of_2(double x, int e)
{
	if (e < DBL_MIN_EXP - 1 || e > DBL_MAX_EXP - 1)
		return ldexp(x, e);
	const uint64_t bits = (uint64_t)(e + 1023) << 52;
	double f;
	memcpy(&f, &bits, sizeof f);
	return x * f;
}

/* ilogb(x) for x > 0 finite, from the exponent bits where x is normal. */
static inline int exponent_of(double x)
{
	uint64_t bits;
	memcpy(&bits, &x, sizeof bits);
	const int biased = (int)(bits >> 52) & 0x7ff;
	return biased == 0 || biased == 0x7ff ? ilogb(x) : biased - 1023;
}

/* The parameters scaled by one power of two (exactly; every entry of the
 * car's block is homogeneous of degree 0 in them), so that their products
 * stay in range: m1, m2, K, C, Kt. */
static void scaled_parameters(const qcar_vehicle *v, double p[5])
{
	p[0] = v->wheel_mass_kg, p[1] = v->body_mass_kg, p[2] = v->spring_n_m;
	p[3] = v->damping_ns_m, p[4] = v->tire_n_m;
	int sum = 0;
	for (int i = 0; i < 5; i++)
		sum += exponent_of(p[i]);
	const int e = -sum / 5;
	for (int i = 0; i < 5; i++)
		p[i] = times_power_of_2(p[i], e);
}

/* The car's block, the stationary covariance X of its four states
 * (tire deflection, travel, z1', z2') under the white road velocity of
 * two-sided intensity w, in closed form (doc/theory-road.md, "The car's
 * block").  A solve of its 10 equations in the state matrix's entries
 * has the condition of the operator X -> A X + X A^T, about ||A|| /
 * (2 min |Re p|) over its poles p: 1e15 where a heavy damper locks a
 * light body to a heavy wheel, and the elimination then returned a
 * negative variance.  The formulas are sums of positive terms but for
 * two off-diagonal entries, each a single difference, so their rounding
 * stays within a few ulps whatever the conditioning.
 *
 * car_variances gives what the metrics read: X_tt (tire deflection),
 * X_rr (travel) and the body acceleration's variance c X c^T (summed
 * from X it would cancel C / m2 (X_12 - X_22), two nearly equal terms of
 * a heavy damper); car_block the whole of X, for the residual. */
static qcar_status car_variances(const qcar_vehicle *v, double w, double *tire, double *travel,
                                 double *acc2)
{
	double p[5];
	scaled_parameters(v, p);
	const double m1 = p[0], m2 = p[1], k = p[2], c = p[3], kt = p[4], m = m1 + m2;
	const double h = 0.5 * w, km = k * m, ktc2m = kt * c * c * m, dv = c * kt * m2 * m2;
	const double tire_stiff = m2 * kt - km;
	*tire = h * (ktc2m * m + m1 * tire_stiff * tire_stiff + m2 * km * km) / (dv * kt);
	*travel = h * m / c;
	*acc2 = h * (k * km + c * c * kt) / (c * m2 * m2);
	return isfinite(*tire) && isfinite(*travel) && isfinite(*acc2) ? QCAR_OK : QCAR_ENONFINITE;
}

static qcar_status car_block(const qcar_vehicle *v, double w, double x[NC][NC])
{
	double acc2;
	qcar_status st = car_variances(v, w, &x[ROAD_X_TIRE][ROAD_X_TIRE],
	                               &x[ROAD_X_TRAVEL][ROAD_X_TRAVEL], &acc2);
	if (st != QCAR_OK)
		return st;
	double p[5];
	scaled_parameters(v, p);
	const double m1 = p[0], m2 = p[1], k = p[2], c = p[3], kt = p[4], m = m1 + m2;
	const double h = 0.5 * w, km = k * m, ktc2m = kt * c * c * m, dv = c * kt * m2 * m2;
	const double wheel = km - kt * m2;
	x[ROAD_X_TIRE][ROAD_X_TRAVEL] = h * (km * m - kt * m1 * m2) / (c * kt * m2);
	x[ROAD_X_TIRE][ROAD_X_WHEEL_VEL] = -h;
	x[ROAD_X_TIRE][ROAD_X_BODY_VEL] = h * m1 / m2;
	x[ROAD_X_TRAVEL][ROAD_X_WHEEL_VEL] = x[ROAD_X_TRAVEL][ROAD_X_BODY_VEL] = -h * m / m2;
	x[ROAD_X_WHEEL_VEL][ROAD_X_WHEEL_VEL] = h * (ktc2m + wheel * wheel + k * kt * m2 * m2) / dv;
	x[ROAD_X_WHEEL_VEL][ROAD_X_BODY_VEL] = h * (ktc2m + km * km - k * kt * m1 * m2) / dv;
	x[ROAD_X_BODY_VEL][ROAD_X_BODY_VEL] = h * (ktc2m + km * km + k * kt * m2 * m2) / dv;
	int finite = 1;
	for (int i = 0; i < NC; i++)
		for (int j = 0; j <= i; j++)
			finite &= isfinite(x[i][j] = x[j][i]);
	return finite ? QCAR_OK : QCAR_ENONFINITE;
}

/* Wk's fixed basis, in long double from ISO 2631-1's constants
 * (road_weight_sections_ld), made once: for each pole pair lambda (Im >
 * 0), and for the sum of wk_variance the powers s^1 .. s^4 of s = -lambda
 * and q s^0 .. q s^2, q = kappa s, their real and imaginary parts each
 * kept as a pair of doubles hi + lo that add up to the long double
 * exactly: a product by a double operand costs the x87 much less than by
 * an 80-bit one. */
typedef long double complex ldcomplex;
static struct {
	double s[4][NP][2][2], q[3][NP][2][2];   /* [power][pole][re, im][hi, lo] */
	ldcomplex lambda[NP];
} basis;
static pthread_once_t basis_once = PTHREAD_ONCE_INIT;

static void split(long double x, double hl[2])
{
	hl[0] = (double)x;
	hl[1] = (double)(x - hl[0]);   /* exact: x has 64 bits, hl[0] its first 53 */
}

/* x times the constant hl[0] + hl[1] */
static inline long double times(long double x, const double hl[2])
{
	return x * hl[0] + x * hl[1];
}

static ldcomplex section_num(const road_section_ld *k, ldcomplex s)
{
	return (k->n2 * s + k->n1) * s + k->n0;
}

static ldcomplex section_den(const road_section_ld *k, ldcomplex s)
{
	return (s + k->a1) * s + k->a0;
}

/* Wk(s) = prod N_k / D_k, D_k = (s - lambda_k) (s - conj lambda_k): its
 * residue at lambda_j is N_j / (lambda_j - conj lambda_j) times the
 * other sections there. */
static void basis_init(void)
{
	road_section_ld sec[NP];
	const int n = road_weight_sections_ld(QCAR_WEIGHT_WK, sec);
	_Static_assert(NP == 4, "Wk has four sections");
	(void)n;
	for (int j = 0; j < NP; j++) {
		/* every section of Wk has complex poles (Q > 1/2) */
		const long double sigma = -0.5L * sec[j].a1;
		basis.lambda[j] = CMPLXL(sigma, sqrtl(sec[j].a0 - sigma * sigma));
	}
	for (int j = 0; j < NP; j++) {
		const ldcomplex l = basis.lambda[j], s = -l;
		ldcomplex g = 1.0L, wk = 1.0L;
		for (int k = 0; k < NP; k++) {
			g *= section_num(&sec[k], l) /
			     (k == j ? l - conjl(l) : section_den(&sec[k], l));
			wk *= section_num(&sec[k], s) / section_den(&sec[k], s);
		}
		ldcomplex sk = s, qk = 2.0L * g * wk * s;
		for (int k = 0; k < 4; k++, sk *= s) {
			split(creall(sk), basis.s[k][j][0]);
			split(cimagl(sk), basis.s[k][j][1]);
			if (k < 3) {
				split(creall(qk), basis.q[k][j][0]);
				split(cimagl(qk), basis.q[k][j][1]);
				qk *= s;
			}
		}
	}
}

/* The variance of Wk's output, sum_i kappa_i w_i over the 8 poles (2 Re
 * over the pairs).  With the states (V1, Y = V2 - V1) of (s I - A_c) x =
 * X_cc c^T eliminated by hand, w = c x = F(s) = -s N(s) / D(s),
 *     N = K p_r (m1 s^2 + Kt) + (K + C s) (Kt p_t - m1 p_1 s)
 *       = m1 (K p_r - C p_1) s^2 + (Kt C p_t - K m1 p_1) s + K Kt (p_r + p_t),
 *     D = m1 m2 s^4 + C M s^3 + (K M + m2 Kt) s^2 + C Kt s + K Kt,
 * D the characteristic polynomial, (p_t, p_r, p_1, 0) = X_cc c^T the
 * covariances of car_block times dv = C Kt m2^2 / h; so kappa w =
 * -Re(q N conj D) / |D|^2 with q = kappa s, and the four fractions are
 * summed over one denominator. */
static long double wk_variance(const qcar_vehicle *v, double w)
{
	const long double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg, k = v->spring_n_m;
	const long double c = v->damping_ns_m, kt = v->tire_n_m, m = m1 + m2, km = k * m;
	const long double ktm2 = kt * m2, kkt = k * kt, ckt = c * kt;
	long double dr[NP], di[NP], num[NP], den[NP];
	{
		const long double d4 = m1 * m2, d3 = c * m, d2 = km + ktm2, d1 = ckt, d0 = kkt;
		for (int j = 0; j < NP; j++) {
			double(*s)[NP][2][2] = basis.s;
			dr[j] = (d0 + times(d1, s[0][j][0])) +
			        (times(d2, s[1][j][0]) + (times(d3, s[2][j][0]) + times(d4, s[3][j][0])));
			di[j] = (times(d1, s[0][j][1]) + times(d2, s[1][j][1])) +
			        (times(d3, s[2][j][1]) + times(d4, s[3][j][1]));
		}
	}
	const long double pt = -((ckt * c * m + km * km) - kkt * m1 * m2);
	const long double pr = -km * ktm2, p1 = ckt * ktm2;
	const long double n2 = m1 * (k * pr - c * p1), n1 = ckt * pt - k * m1 * p1;
	const long double n0 = kkt * (pr + pt);
	for (int j = 0; j < NP; j++) {
		double(*q)[NP][2][2] = basis.q;
		const long double qnr = (times(n0, q[0][j][0]) + times(n1, q[1][j][0])) + times(n2, q[2][j][0]);
		const long double qni = (times(n0, q[0][j][1]) + times(n1, q[1][j][1])) + times(n2, q[2][j][1]);
		num[j] = qnr * dr[j] + qni * di[j];
		den[j] = dr[j] * dr[j] + di[j] * di[j];
	}
	const long double d01 = den[0] * den[1], d23 = den[2] * den[3];
	const long double sum = (num[0] * den[1] + num[1] * den[0]) * d23 +
	                        (num[2] * den[3] + num[3] * den[2]) * d01;
	return -w * sum / ((ckt * m2 * m2) * (d01 * d23));
}

/* For the residual: the parameters, h = w / 2 and X_cc c^T in long
 * double, (-X_12, -h K M / (C m2), h Kt / m2, 0) from the closed forms of
 * car_block. */
typedef struct car_ld {
	long double m1, m2, k, c, kt, h;
	long double p_tire, p_travel, p_wheel;   /* its body velocity entry is 0 */
} car_ld;

static car_ld car_of(const qcar_vehicle *v, double w)
{
	car_ld a;
	a.m1 = v->wheel_mass_kg, a.m2 = v->body_mass_kg, a.k = v->spring_n_m;
	a.c = v->damping_ns_m, a.kt = v->tire_n_m, a.h = 0.5L * w;
	const long double m = a.m1 + a.m2, km = a.k * m, dv = a.c * a.kt * a.m2 * a.m2;
	a.p_tire = -a.h * (a.kt * a.c * a.c * m + km * km - a.k * a.kt * a.m1 * a.m2) / dv;
	a.p_travel = -a.h * km / (a.c * a.m2);
	a.p_wheel = a.h * a.kt / a.m2;
	return a;
}

/* For the residual: the rows x_i of X_fc (the pole pairs' first members;
 * the second's are the conjugates), from the 2 x 2 system
 * in (V1, Y): (m1 s^2 + Kt) V1 - (K + C s) Y = m1 s p_1 - Kt p_t + K p_r,
 * m2 s^2 V1 + (m2 s^2 + C s + K) Y = -K p_r; then T = (V1 + p_t) / s, R =
 * (Y + p_r) / s, V2 = V1 + Y. */
static void coupling_rows(const car_ld *a, ldcomplex x[NP][NC])
{
	for (int j = 0; j < NP; j++) {
		const ldcomplex s = -basis.lambda[j], s2 = s * s;
		const ldcomplex a11 = a->m1 * s2 + a->kt, a12 = -(a->k + a->c * s);
		const ldcomplex a21 = a->m2 * s2, a22 = a21 + a->k + a->c * s;
		const ldcomplex b1 = a->m1 * s * a->p_wheel - a->kt * a->p_tire + a->k * a->p_travel;
		const ldcomplex b2 = -a->k * a->p_travel;
		const ldcomplex det = a11 * a22 - a12 * a21;
		const ldcomplex v1 = (b1 * a22 - a12 * b2) / det, y = (a11 * b2 - a21 * b1) / det;
		x[j][ROAD_X_TIRE] = (v1 + a->p_tire) / s;
		x[j][ROAD_X_TRAVEL] = (y + a->p_travel) / s;
		x[j][ROAD_X_WHEEL_VEL] = v1;
		x[j][ROAD_X_BODY_VEL] = v1 + y;
	}
}

/* ||A P + P A^T + Q||_F / (2 ||A||_F ||P||_F + ||Q||_F) in the coordinates
 * of the solve: Wk's 8 modal states (A_f = diag(lambda), b_f all ones),
 * then the car's; the rows of the conjugate poles are the conjugates. */
static double residual_of(const road_car *car, double w, double xcc[NC][NC], const car_ld *a)
{
	ldcomplex xr[NP][NC], lam[NF], xf[NF][NC], wf[NF];   /* wf = X_fc c^T */
	coupling_rows(a, xr);
	const double *acc = car->c[ROAD_ROW_BODY_ACC];
	for (int j = 0; j < NP; j++) {
		lam[j] = basis.lambda[j], lam[NP + j] = conjl(basis.lambda[j]);
		for (int k = 0; k < NC; k++)
			xf[j][k] = xr[j][k], xf[NP + j][k] = conjl(xr[j][k]);
	}
	for (int i = 0; i < NF; i++) {
		wf[i] = 0.0L;
		for (int k = 0; k < NC; k++)
			wf[i] += acc[k] * xf[i][k];
	}
	long double r2 = 0.0L, a2 = 0.0L, p2 = 0.0L, q2 = 0.0L, cov[NC];
	for (int j = 0; j < NC; j++) {
		long double s = 0.0L;
		for (int k = 0; k < NC; k++)
			s += (long double)acc[k] * xcc[k][j];
		cov[j] = s;
	}
	for (int i = 0; i < NC; i++)
		for (int j = 0; j < NC; j++) {
			long double s = (long double)w * car->b[i] * car->b[j];
			q2 += s * s;
			for (int k = 0; k < NC; k++)
				s += (long double)car->a[i + NC * k] * xcc[k][j] +
				     (long double)xcc[i][k] * car->a[j + NC * k];
			r2 += s * s;
			a2 += (long double)car->a[i + NC * j] * car->a[i + NC * j];
			p2 += (long double)xcc[i][j] * xcc[i][j];
		}
	for (int i = 0; i < NF; i++) {
		a2 += creall(lam[i] * conjl(lam[i]));
		for (int j = 0; j < NC; j++) {
			ldcomplex s = lam[i] * xf[i][j] + cov[j];
			for (int k = 0; k < NC; k++)
				s += xf[i][k] * car->a[j + NC * k];
			r2 += 2.0L * creall(s * conjl(s));
			p2 += 2.0L * creall(xf[i][j] * conjl(xf[i][j]));
			a2 += (long double)acc[j] * acc[j];
		}
		for (int l = 0; l < NF; l++) {
			const ldcomplex xff = -(wf[i] + wf[l]) / (lam[i] + lam[l]);
			const ldcomplex s = (lam[i] + lam[l]) * xff + wf[i] + wf[l];
			r2 += creall(s * conjl(s));
			p2 += creall(xff * conjl(xff));
		}
	}
	const long double denom = 2.0L * sqrtl(a2) * sqrtl(p2) + sqrtl(q2);
	return denom > 0.0L ? (double)(sqrtl(r2) / denom) : 0.0;
}

qcar_status qcar_road_lyapunov(const qcar_model *model, const qcar_road *road,
                               double rms[QCAR_ROAD_METRIC_COUNT], double *residual)
{
	double w;
	qcar_status st = road_lyapunov_setup(model, road, rms, NULL, &w);
	if (st != QCAR_OK)
		return st;
	double tire, travel, acc2;
	if ((st = car_variances(&model->vehicle, w, &tire, &travel, &acc2)) != QCAR_OK)
		return st;
	(void)pthread_once(&basis_once, basis_init);   /* cannot fail: static control */
	const long double wk2 = wk_variance(&model->vehicle, w);

	double var[ROAD_NOUT];
	var[ROAD_OUT_BODY_ACC] = acc2;
	var[ROAD_OUT_BODY_ACC_WK] = (double)wk2;
	var[ROAD_OUT_TRAVEL] = travel;
	var[ROAD_OUT_TIRE] = tire;
	double out[QCAR_ROAD_METRIC_COUNT];
	if ((st = road_metrics_from_variances(&model->vehicle, var, out)) != QCAR_OK)
		return st;
	/* rounded once, from the long double variance */
	out[QCAR_ROAD_BODY_ACC_WK] = (double)sqrtl(wk2);
	if (residual) {
		/* the car's state matrix and the rest of X_cc may lie beyond a
		 * double where the metrics do not: the residual cannot be formed,
		 * the values stand (the same with or without a residual) */
		road_car car;
		double xcc[NC][NC];
		const car_ld a = car_of(&model->vehicle, w);
		*residual = road_car_build(model, &car) == QCAR_OK &&
		                            car_block(&model->vehicle, w, xcc) == QCAR_OK
		                    ? residual_of(&car, w, xcc, &a)
		                    : INFINITY;
	}
	memcpy(rms, out, sizeof out);
	return QCAR_OK;
}
