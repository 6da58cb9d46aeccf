/* quadrature.c - route 2: the variances as integrals of the response PSDs
 * over the band, globally adaptive Gauss-Kronrod in ln f between tails
 * that are integrated as power laws, each part with its error bound. */
#include "road/road_private.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Gauss-Kronrod 7-15 on [-1, 1] (Piessens et al., QUADPACK qk15): the
 * abscissae of K15, the odd ones (1, 3, 5, 7) are G7's. */
const double road_gk15_x[8] = {
	0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
	0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
	0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
	0.207784955007898467600689403773245, 0.0
};
const double road_gk15_wk[8] = {
	0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
	0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
	0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
	0.204432940075298892414161999234649, 0.209482141084727828012999174891714
};
const double road_gk15_wg[4] = {
	0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
	0.381830050505118944950369775488975, 0.417959183673469387755102040816327
};

/* An interval [a, b] of u = ln f with its Kronrod integrals and |K - G|. */
typedef struct span {
	double a, b;
	double k[ROAD_NOUT], e[ROAD_NOUT];
} span;

/* The car's transfer functions from the road velocity u, in closed form
 * (doc/theory-road.md, section 2): with D(s) = a4 s^4 + a3 s^3 + a2 s^2 +
 * a1 s + a0, at s = j w
 *     |body_acc / u|^2 = w^2 Kt^2 (C^2 w^2 + K^2) / |D|^2
 *     |travel / u|^2   = w^2 Kt^2 m2^2 / |D|^2
 *     |tire / u|^2     = w^2 ((K M - m1 m2 w^2)^2 + (C M w)^2) / |D|^2,
 * M = m1 + m2: a few dozen operations where the 4 x 4 complex elimination
 * of road_car_tf takes some hundreds (this is the inner loop). */
typedef struct car_gains {
	double a0, a1, a2, a3, a4;
	double kt2, c2, k2, m2sq, km, m12, cm;
} car_gains;

/* The gains of the vehicle scaled by a power of two (exactly): every ratio
 * above is homogeneous of degree 0 in (m1, m2, K, C, Kt), so a vehicle
 * scaled uniformly has the same PSDs, and the products of two parameters
 * stay far from overflow and underflow when the parameters' binary
 * exponents are centred on 0. */
static car_gains car_gains_of(const qcar_vehicle *v)
{
	const double p[] = { v->wheel_mass_kg, v->body_mass_kg, v->spring_n_m, v->damping_ns_m,
		                 v->tire_n_m };
	int sum = 0, n = 0;
	for (int i = 0; i < 5; i++)
		if (p[i] > 0.0) {
			sum += ilogb(p[i]);
			n++;
		}
	const int e = n ? -sum / n : 0;
	const double m1 = ldexp(p[0], e), m2 = ldexp(p[1], e), k = ldexp(p[2], e);
	const double c = ldexp(p[3], e), kt = ldexp(p[4], e), m = m1 + m2;
	return (car_gains){ .a0 = k * kt, .a1 = c * kt, .a2 = k * m + m2 * kt, .a3 = c * m,
		                .a4 = m1 * m2, .kt2 = kt * kt, .c2 = c * c, .k2 = k * k,
		                .m2sq = m2 * m2, .km = k * m, .m12 = m1 * m2, .cm = c * m };
}

typedef struct integrand {
	car_gains car;
	double white;     /* PSD of q' at n0, (m/s)^2/Hz */
	double ln_fref;   /* ln(v n0) */
	double slope;     /* 2 - w: the PSD of q' is white (f / (v n0))^slope */
} integrand;

/* The four response PSDs at f (per Hz). */
static qcar_status psd_at(const integrand *g, double f, double y[ROAD_NOUT])
{
	const car_gains *c = &g->car;
	const double w = CORE_TWO_PI * f, w2 = w * w;
	const double dre = (c->a4 * w2 - c->a2) * w2 + c->a0, dim = (c->a1 - c->a3 * w2) * w;
	const double z = c->km - c->m12 * w2, cmw = c->cm * w;
	const double gv = g->slope == 0.0 ? g->white
	                                  : g->white * exp(g->slope * (log(f) - g->ln_fref));
	const double scale = w2 * gv / (dre * dre + dim * dim);
	const double wk2 = road_wk_gain2(w);
	const double acc = c->kt2 * (c->c2 * w2 + c->k2) * scale;
	y[ROAD_OUT_BODY_ACC] = acc;
	y[ROAD_OUT_BODY_ACC_WK] = acc * wk2;
	y[ROAD_OUT_TRAVEL] = c->kt2 * c->m2sq * scale;
	y[ROAD_OUT_TIRE] = (z * z + cmw * cmw) * scale;
	for (int m = 0; m < ROAD_NOUT; m++)
		if (!isfinite(y[m]))
			return QCAR_ENONFINITE;
	return QCAR_OK;
}

/* K15 and |K15 - G7| of the PSDs over s->a .. s->b in u (dF = F f du). */
static qcar_status gk15(const integrand *g, span *s, int *evaluations)
{
	const double c = 0.5 * (s->a + s->b), h = 0.5 * (s->b - s->a);
	double kr[ROAD_NOUT] = { 0 }, ga[ROAD_NOUT] = { 0 }, y[ROAD_NOUT];
	/* node j = 7 is the centre, taken once; the others in pairs */
	for (int j = 0; j < 8; j++)
		for (int side = j == 7 ? 1 : 0; side < 2; side++) {
			const double u = c + (side ? h : -h) * road_gk15_x[j], f = exp(u);
			qcar_status st = psd_at(g, f, y);
			if (st != QCAR_OK)
				return st;
			++*evaluations;
			for (int m = 0; m < ROAD_NOUT; m++) {
				const double w = y[m] * f;
				kr[m] += road_gk15_wk[j] * w;
				if (j % 2 == 1)
					ga[m] += road_gk15_wg[j / 2] * w;
			}
		}
	for (int m = 0; m < ROAD_NOUT; m++) {
		s->k[m] = h * kr[m];
		s->e[m] = fabs(h * (kr[m] - ga[m]));
	}
	return QCAR_OK;
}

/* Fujiwara's bound: every root of sum c[i] s^i (c[n] != 0) has
 * |s| <= 2 max(|c[n-1]/c[n]|, |c[n-2]/c[n]|^(1/2), ..., |c[0]/(2 c[n])|^(1/n)). */
static double root_bound(const double *c, int n)
{
	double r = 0.0;
	for (int k = 1; k <= n; k++) {
		const double q = fabs(c[n - k] / c[n]) / (k == n ? 2.0 : 1.0);
		r = fmax(r, pow(q, 1.0 / k));
	}
	return 2.0 * r;
}

/* Lower bound on the root magnitudes: the reciprocal polynomial's bound. */
static double root_floor(const double *c, int n)
{
	double rev[8];
	for (int i = 0; i <= n; i++)
		rev[i] = c[n - i];
	return 1.0 / root_bound(rev, n);
}

/* Bounds r <= |p| <= R, rad/s, on every pole and nonzero zero of the
 * transfer functions of the four signals. */
static void factor_bounds(const qcar_vehicle *v, double *r, double *R)
{
	const double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg, k = v->spring_n_m;
	const double c = v->damping_ns_m, kt = v->tire_n_m;
	const double poles[5] = { k * kt, c * kt, m1 * k + m2 * k + m2 * kt, c * (m1 + m2), m1 * m2 };
	const double tire[3] = { k * (m1 + m2), c * (m1 + m2), m1 * m2 };
	*r = fmin(fmin(root_floor(poles, 4), root_floor(tire, 2)), k / c);
	*R = fmax(fmax(root_bound(poles, 4), root_bound(tire, 2)), k / c);
	/* Wk: poles of magnitude w1, w2, w4, w6, zeros w3, w5 (and two at 0). */
	const double wk[6] = { QCAR_WK_F1_HZ, QCAR_WK_F2_HZ, QCAR_WK_F3_HZ, QCAR_WK_F4_HZ,
	                       QCAR_WK_F5_HZ, QCAR_WK_F6_HZ };
	for (int i = 0; i < 6; i++) {
		*r = fmin(*r, CORE_TWO_PI * wk[i]);
		*R = fmax(*R, CORE_TWO_PI * wk[i]);
	}
}

int road_resonance_cuts(double w, double zeta, double *out, double *zeta_min)
{
	int n = 0;
	if (!isfinite(zeta) || !(zeta > 0.0) || !isfinite(w) || !(w > 0.0))
		return 0;
	*zeta_min = fmin(*zeta_min, zeta);
	for (double s = fmax(zeta, 4.0 * DBL_EPSILON); s < 0.5 && n < 2 * ROAD_MODE_CUTS; s *= 4.0) {
		out[n++] = w * (1.0 - s);
		out[n++] = w * (1.0 + s);
	}
	return n;
}

/* The damping ratio of the mode at the undamped natural frequency w
 * (rad/s) to first order in C: with the shape r = phi_body / phi_wheel =
 * K / (K - m2 w^2), zeta = C (r - 1)^2 / (2 w (m1 + m2 r^2)). */
static double undamped_zeta(const qcar_vehicle *v, double w)
{
	const double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg, k = v->spring_n_m;
	const double r = k / (k - m2 * w * w);
	return v->damping_ns_m * (r - 1.0) * (r - 1.0) / (2.0 * w * (m1 + m2 * r * r));
}

/* The other end: a damper so stiff that it locks the masses together,
 * at w = sqrt(Kt / (m1 + m2)), to first order in 1/C.  The body then
 * needs the force m2 w^2 z, which the damper passes with the relative
 * velocity m2 w^2 z / C; the energy it takes per cycle over 4 pi times
 * the energy stored gives zeta = m2^2 w / (2 C (m1 + m2)). */
static double locked_zeta(const qcar_vehicle *v, double w)
{
	const double m2 = v->body_mass_kg;
	return m2 * m2 * w / (2.0 * v->damping_ns_m * (v->wheel_mass_kg + m2));
}

/* (exp(x) - 1) / x, 1 at x = 0. */
static double expm1_x(double x)
{
	return x == 0.0 ? 1.0 : expm1(x) / x;
}

/* The integral of F(end) (f / end)^p between f = end and f = other (either
 * side, other may be 0 or infinity where the integral converges), and
 * |F| f as for a positive orientation. */
static double power_law(double f_end_value, double end, double p, double other)
{
	const double l = log(other / end);
	if (isinf(l))
		return f_end_value * end / fabs(p + 1.0);
	return f_end_value * end * fabs(l) * expm1_x((p + 1.0) * l);
}

static void add_span_totals(const span *s, int n, double k[ROAD_NOUT], double e[ROAD_NOUT])
{
	for (int m = 0; m < ROAD_NOUT; m++)
		k[m] = e[m] = 0.0;
	for (int i = 0; i < n; i++)
		for (int m = 0; m < ROAD_NOUT; m++) {
			k[m] += s[i].k[m];
			e[m] += s[i].e[m];
		}
}

static int cmp_double(const void *a, const void *b)
{
	const double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

qcar_status qcar_road_quadrature(const qcar_model *model, const qcar_road *road,
                                 qcar_road_quad *out)
{
	if (!model || !road || !out)
		return QCAR_EINVAL;
	if (qcar_road_check(road, NULL) != QCAR_OK)
		return QCAR_ERANGE;
	integrand g;
	road_car car;   /* built for its checks: C = 0, entries not finite */
	qcar_status st = road_car_build(model, &car);
	g.car = car_gains_of(&model->vehicle);
	if (st != QCAR_OK)
		return st;
	const qcar_vehicle *v = &model->vehicle;
	const double speed = road->speed_m_s;
	g.ln_fref = log(speed * QCAR_ROAD_N0_CYC_M);
	g.slope = 2.0 - road->waviness;
	g.white = 4.0 * CORE_PI * CORE_PI * QCAR_ROAD_N0_CYC_M * QCAR_ROAD_N0_CYC_M * road->gd0_m3 *
	          speed;

	/* The band in Hz, and the frequencies beyond which the PSDs follow
	 * their power laws within the tail bound. */
	const double f_lo = speed * road->band_lo_cyc_m, f_hi = speed * road->band_hi_cyc_m;
	double r, R;
	factor_bounds(v, &r, &R);
	const double delta = QCAR_ROAD_QUAD_TAIL_DELTA;
	const double f_a = delta * r / CORE_TWO_PI, f_b = R / delta / CORE_TWO_PI;
	const double mid_lo = fmax(f_lo, f_a), mid_hi = fmin(f_hi, f_b);
	const double tail_rel = pow((1.0 + delta) / (1.0 - delta), 2.0 * QCAR_ROAD_QUAD_TAIL_FACTORS) -
	                        1.0;
	int evaluations = 0;

	double tail[ROAD_NOUT] = { 0 }, tail_err[ROAD_NOUT] = { 0 }, y[ROAD_NOUT];
	if (f_lo < f_a) {
		const double end = fmin(f_a, f_hi);
		if ((st = psd_at(&g, end, y)) != QCAR_OK)
			return st;
		evaluations++;
		for (int m = 0; m < ROAD_NOUT; m++) {
			const double t = power_law(y[m], end, road_psd_beta(m, road->waviness), f_lo);
			tail[m] += t;
			tail_err[m] += tail_rel * t;
		}
	}
	if (f_hi > f_b) {
		const double end = fmax(f_b, f_lo);
		if ((st = psd_at(&g, end, y)) != QCAR_OK)
			return st;
		evaluations++;
		for (int m = 0; m < ROAD_NOUT; m++) {
			const double t = power_law(y[m], end, -road_psd_gamma(m, road->waviness), f_hi);
			tail[m] += t;
			tail_err[m] += tail_rel * t;
		}
	}

	/* The middle, cut first where the PSDs have their features: the car's
	 * undamped modes, its locked and its uncoupled ones, the zero K/C, and
	 * the corners of Wk. */
	span spans[QCAR_ROAD_QUAD_MAX_INTERVALS];
	int n = 0;
	double zeta_min = INFINITY;
	if (mid_lo < mid_hi) {
		const double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg, k = v->spring_n_m;
		const double c = v->damping_ns_m, kt = v->tire_n_m;
		const double pb = (m1 * k + m2 * k + m2 * kt) / (m1 * m2), pc = k * kt / (m1 * m2);
		const double disc = sqrt(fmax(pb * pb - 4.0 * pc, 0.0));
		double cut[11 + 6 * ROAD_MODE_CUTS] = {
			sqrt(pc / (0.5 * (pb + disc))),   /* the product of the roots: no cancellation */
			sqrt(0.5 * (pb + disc)), sqrt(kt / (m1 + m2)), sqrt(k / m2), sqrt((k + kt) / m1),
			k / c, CORE_TWO_PI * QCAR_WK_F1_HZ, CORE_TWO_PI * QCAR_WK_F2_HZ,
			CORE_TWO_PI * QCAR_WK_F3_HZ, CORE_TWO_PI * QCAR_WK_F5_HZ,
			CORE_TWO_PI * QCAR_WK_F6_HZ
		};
		int ncut = 11;
		for (int i = 0; i < 2; i++)
			ncut += road_resonance_cuts(cut[i], undamped_zeta(v, cut[i]), cut + ncut, &zeta_min);
		ncut += road_resonance_cuts(cut[2], locked_zeta(v, cut[2]), cut + ncut, &zeta_min);
		for (int i = 0; i < ncut; i++)
			cut[i] /= CORE_TWO_PI;
		qsort(cut, (size_t)ncut, sizeof cut[0], cmp_double);
		double prev = log(mid_lo);
		for (int i = 0; i <= ncut; i++) {
			const double at = i < ncut ? cut[i] : mid_hi;
			if (at <= mid_lo || at > mid_hi || !(log(at) > prev))
				continue;
			spans[n].a = prev;
			spans[n].b = log(at);
			prev = spans[n].b;
			if ((st = gk15(&g, &spans[n], &evaluations)) != QCAR_OK)
				return st;
			n++;
		}
	}

	/* Bisect the span with the largest error relative to its variance
	 * until every variance meets the tolerance. */
	double k[ROAD_NOUT], e[ROAD_NOUT];
	const double tol = fmax(QCAR_ROAD_QUAD_REL_TOL, QCAR_ROAD_QUAD_ROUNDING * DBL_EPSILON / zeta_min);
	for (;;) {
		add_span_totals(spans, n, k, e);
		int worst = -1;
		double worst_rel = 0.0, over = 0.0;
		for (int m = 0; m < ROAD_NOUT; m++) {
			const double total = k[m] + tail[m];
			if (total > 0.0)
				over = fmax(over, e[m] / (tol * total));
		}
		if (n == 0 || over <= 1.0)
			break;
		for (int i = 0; i < n; i++)
			for (int m = 0; m < ROAD_NOUT; m++) {
				const double total = k[m] + tail[m];
				const double rel = total > 0.0 ? spans[i].e[m] / total : 0.0;
				if (rel > worst_rel)
					worst_rel = rel, worst = i;
			}
		if (n == QCAR_ROAD_QUAD_MAX_INTERVALS || worst < 0)
			break;
		span *s = &spans[worst], *t = &spans[n];
		const double mid = 0.5 * (s->a + s->b);
		t->a = mid, t->b = s->b;
		s->b = mid;
		if ((st = gk15(&g, s, &evaluations)) != QCAR_OK ||
		    (st = gk15(&g, t, &evaluations)) != QCAR_OK)
			return st;
		n++;
	}

	/* Where the rounding near a lightly damped peak sets the target, the
	 * Kronrod estimates cannot see it: it enters the bound itself. */
	const double rounding = QCAR_ROAD_QUAD_ROUNDING * DBL_EPSILON / zeta_min;
	double var[ROAD_NOUT], bound[ROAD_NOUT];
	int converged = 1;
	for (int m = 0; m < ROAD_NOUT; m++) {
		var[m] = k[m] + tail[m];
		bound[m] = e[m] + tail_err[m];
		if (rounding > QCAR_ROAD_QUAD_REL_TOL)
			bound[m] += rounding * var[m];
		if (e[m] > tol * var[m])
			converged = 0;
	}
	qcar_road_quad res;
	st = road_metrics_from_variances(v, var, res.rms);
	if (st != QCAR_OK)
		return st;
	/* sqrt(V) - sqrt(V - E) <= E / (2 sqrt(V - E)) bounds the rms error. */
	double var_err[ROAD_NOUT];
	for (int m = 0; m < ROAD_NOUT; m++)
		var_err[m] = bound[m] >= var[m] ? INFINITY
		                                : bound[m] / (2.0 * sqrt(var[m] - bound[m]));
	const double load = v->tire_n_m;
	const double ratio = load / ((v->wheel_mass_kg + v->body_mass_kg) * QCAR_ROAD_G_M_S2);
	res.rms_err[QCAR_ROAD_BODY_ACC] = var_err[ROAD_OUT_BODY_ACC];
	res.rms_err[QCAR_ROAD_BODY_ACC_WK] = var_err[ROAD_OUT_BODY_ACC_WK];
	res.rms_err[QCAR_ROAD_TRAVEL] = var_err[ROAD_OUT_TRAVEL];
	res.rms_err[QCAR_ROAD_TIRE] = var_err[ROAD_OUT_TIRE];
	res.rms_err[QCAR_ROAD_TIRE_LOAD] = load * var_err[ROAD_OUT_TIRE];
	res.rms_err[QCAR_ROAD_TIRE_LOAD_RATIO] = ratio * var_err[ROAD_OUT_TIRE];
	res.intervals = n;
	res.evaluations = evaluations;
	*out = res;
	return converged ? QCAR_OK : QCAR_ENOCONVERGE;
}
