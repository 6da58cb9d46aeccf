/* quartic.c - the modes of a design from its characteristic quartic: two
 * real quadratic factors by Newton from the undamped modes or Ferrari's
 * closed form, the poles from the factors, shapes from the null vector of
 * M s^2 + C s + K; qcar_modes_compute where the roots nearly coincide. */
#include "core/core_private.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* The monic quartic of the poles in sigma = s / w0, w0 the geometric mean
 * of the undamped frequencies, (K Kt / (m1 m2))^(1/4):
 *   sigma^4 + a1 sigma^3 + a2 sigma^2 + a3 sigma + a4,
 *   a1 = (C/m1 + C/m2) / w0,  a2 = (K/m1 + K/m2 + Kt/m1) / w0^2,
 *   a3 = (C/m2)(Kt/m1) / w0^3, a4 = (K/m2)(Kt/m1) / w0^4 (1 but for rounding),
 * qcar_model_charpoly divided by m1 m2 w0^4.  Only ratios of like
 * quantities enter, so a vehicle scaled by any factor gives the same a.
 * disc = a2^2 - 4 a4 is written as a sum of squares, free of cancellation. */
typedef struct quartic {
	double w0, a1, a2, a3, a4, disc;
	double mu;       /* m2 / m1: the body's weight in the kinetic energy */
	double gamma;    /* C / (m2 w0): damping in the unit of the body mass */
	double kappa;    /* K / (m2 w0^2) */
	double tau;      /* Kt / (m2 w0^2) */
} quartic;

static int quartic_of(const qcar_vehicle *v, quartic *q)
{
	const double m1 = v->wheel_mass_kg, m2 = v->body_mass_kg;
	const double wk1 = v->spring_n_m / m1, wk2 = v->spring_n_m / m2;
	const double wt = v->tire_n_m / m1, d1 = v->damping_ns_m / m1;
	const double d2 = v->damping_ns_m / m2;
	const double w02 = sqrt(wk2) * sqrt(wt);
	q->w0 = sqrt(w02);
	const double u1 = wk1 / w02, u2 = wk2 / w02, ut = wt / w02;
	q->a1 = (d1 + d2) / q->w0;
	q->a2 = u1 + u2 + ut;
	q->a3 = d2 / q->w0 * ut;
	q->a4 = u2 * ut;
	q->disc = (u2 - ut) * (u2 - ut) + u1 * (u1 + 2.0 * u2 + 2.0 * ut);
	q->mu = m2 / m1;
	q->gamma = d2 / q->w0;
	q->kappa = u2;
	q->tau = v->tire_n_m / m2 / w02;
	const double all[] = { q->w0, q->a1, q->a2, q->a3, q->a4, q->disc, q->mu, q->gamma,
	                       q->kappa, q->tau };
	for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
		if (!isfinite(all[i]))
			return 0;
	return q->w0 > 0.0 && q->a2 > 0.0 && q->a4 > 0.0 && q->mu > 0.0;
}

/* Newton on (sigma^2 + b1 sigma + c1)(sigma^2 + b2 sigma + c2) = quartic,
 * f = (b1 + b2 - a1, c1 + c2 + b1 b2 - a2, b1 c2 + b2 c1 - a3, c1 c2 - a4).
 * The Jacobian is the Sylvester matrix of the two factors; eliminating db2
 * and dc2 leaves a 2 x 2 system whose determinant is their resultant,
 * D^2 + b1 e D + c1 e^2 with D = c2 - c1, e = b1 - b2.  The equations
 * for the b's carry no term of the c's size, so a tiny b (2 zeta w of a
 * lightly damped pair) keeps its relative accuracy.  f holds the start
 * (b1, c1, b2, c2) and receives the factors; the number of steps when one
 * below QCAR_MODES_QUARTIC_STEP_TOL was taken, 0 when none was. */
static int factor(const quartic *q, double f[4])
{
	double b1 = f[0], c1 = f[1], b2 = f[2], c2 = f[3];
	for (int it = 0; it < QCAR_MODES_QUARTIC_MAX_ITER; it++) {
		const double r1 = b1 + b2 - q->a1, r2 = c1 + c2 + b1 * b2 - q->a2;
		const double r3 = b1 * c2 + b2 * c1 - q->a3, r4 = c1 * c2 - q->a4;
		const double dd = c2 - c1, e = b1 - b2;
		const double g2 = r2 - b1 * r1;
		const double h1 = r3 - c1 * r1 - b1 * g2, h2 = r4 - c1 * g2;
		const double det = dd * (dd + b1 * e) + c1 * e * e;
		if (!(fabs(det) > 0.0))
			return 0;
		const double db1 = (h1 * dd + e * h2) / det;
		const double dc1 = ((dd + b1 * e) * h2 - c1 * e * h1) / det;
		const double db2 = r1 - db1, dc2 = g2 + e * db1 - dc1;
		b1 -= db1;
		c1 -= dc1;
		b2 -= db2;
		c2 -= dc2;
		/* Each step at most the tolerance relative to its coefficient,
		 * written without division (and false for NaN: the fallback). */
		const double tol = QCAR_MODES_QUARTIC_STEP_TOL;
		if (fabs(db1) <= tol * fabs(b1) && fabs(db2) <= tol * fabs(b2) &&
		    fabs(dc1) <= tol * fabs(c1) && fabs(dc2) <= tol * fabs(c2)) {
			f[0] = b1;
			f[1] = c1;
			f[2] = b2;
			f[3] = c2;
			return isfinite(b1 + b2 + c1 + c2) ? it + 1 : 0;
		}
	}
	return 0;
}

/* A start for factor from the constant coefficient c1 of one factor and
 * c2 = a4 / c1 of the other: the b's from the two equations linear in
 * them, b1 + b2 = a1 and b1 c2 + b2 c1 = a3. */
static void start_from(const quartic *q, double c1, double f[4])
{
	const double c2 = q->a4 / c1;
	f[0] = (q->a3 - q->a1 * c1) / (c2 - c1);
	f[1] = c1;
	f[2] = q->a1 - f[0];
	f[3] = c2;
}

/* The largest real root of y^3 + e2 y^2 + e1 y + e0, in closed form
 * (Cardano with one real root, Viete's cosine with three), then a Newton
 * step to repair the closed form's cancellations (a start: the factors'
 * Newton polishes what is left; with the step it needs one step for all
 * but 2 in 10^5 random designs, without it for all but 10). */
static double cubic_largest_root(double e2, double e1, double e0)
{
	const double s = e2 * (1.0 / 3.0);
	const double p = e1 - e2 * s, r = (2.0 * s * s - e1) * s + e0;   /* t^3 + p t + r */
	const double h = 0.25 * r * r + p * p * p * (1.0 / 27.0);
	double t;
	if (h > 0.0) {
		const double u = cbrt(-0.5 * r - copysign(sqrt(h), r));
		t = u != 0.0 ? u - p / (3.0 * u) : 0.0;
	} else {
		const double m = sqrt(-p * (1.0 / 3.0));
		const double x = m > 0.0 ? fmax(-1.0, fmin(1.0, -0.5 * r / (m * m * m))) : 0.0;
		t = 2.0 * m * cos(acos(x) * (1.0 / 3.0));
	}
	const double y = t - s;
	const double f = ((y + e2) * y + e1) * y + e0, d = (3.0 * y + 2.0 * e2) * y + e1;
	return d != 0.0 ? y - f / d : y;
}

/* Ferrari's start: y = c1 + c2 is a root of the resolvent cubic
 *   y^3 - a2 y^2 + (a1 a3 - 4 a4) y + (4 a2 a4 - a1^2 a4 - a3^2),
 * and its largest root gives a factorisation into real quadratics
 * (y = |r1|^2 + |r2|^2 for two pairs, the only real one of the three
 * pairings then).  c1 c2 = a4 gives the c's, the linear equations the b's;
 * where the c's nearly coincide those equations are singular and
 * b1 b2 = a2 - y with b1 + b2 = a1 serves instead, paired by the
 * remaining equation b1 c2 + b2 c1 = a3. */
static void ferrari_start(const quartic *q, double f[4])
{
	const double y = cubic_largest_root(-q->a2, q->a1 * q->a3 - 4.0 * q->a4,
	                                    4.0 * q->a2 * q->a4 - q->a1 * q->a1 * q->a4 -
	                                            q->a3 * q->a3);
	const double dc = sqrt(fmax(0.0, y * y - 4.0 * q->a4));
	const double cb = 0.5 * (y + dc), cs = q->a4 / cb;
	if (cb - cs > QCAR_MODES_QUARTIC_MIN_SEPARATION * cb) {
		start_from(q, cs, f);
		return;
	}
	const double db = sqrt(fmax(0.0, q->a1 * q->a1 - 4.0 * (q->a2 - y)));
	const double bb = 0.5 * (q->a1 + db), bs = (q->a2 - y) / bb;
	const int swap = fabs(bb * cb + bs * cs - q->a3) < fabs(bs * cb + bb * cs - q->a3);
	f[0] = swap ? bb : bs;
	f[1] = cs;
	f[2] = swap ? bs : bb;
	f[3] = cb;
}

/* Body share of the kinetic energy at the pole sigma = (x, y) of the
 * dimensionless equations (M s^2 + C s + K) / (m2 w0^2):
 *   wheel row  [sigma^2 / mu + gamma sigma + kappa + tau, -(gamma sigma + kappa)]
 *   body row   [-(gamma sigma + kappa), sigma^2 + gamma sigma + kappa].
 * The null vector is taken from the row with the larger diagonal, whose
 * product with the other diagonal is the off-diagonal squared: the small
 * diagonal is where cancellation lives, and it is not used. */
static double body_energy_at(const quartic *q, double x, double y)
{
	const double s2r = x * x - y * y, s2i = 2.0 * x * y;
	const double offr = q->gamma * x + q->kappa, offi = q->gamma * y;
	const double bodyr = s2r + offr, bodyi = s2i + offi;
	const double wheelr = s2r / q->mu + offr + q->tau, wheeli = s2i / q->mu + offi;
	/* Squared moduli: the quantities are dimensionless and moderate; an
	 * overflow or underflow gives a NaN share and the fallback. */
	const double nb = bodyr * bodyr + bodyi * bodyi, nw = wheelr * wheelr + wheeli * wheeli;
	const double no = offr * offr + offi * offi;
	double vw2, vb2;   /* squared moduli of the null vector (wheel, body) */
	if (nb >= nw) {
		vw2 = nb;     /* (body diagonal, off-diagonal) */
		vb2 = no;
	} else {
		vw2 = no;     /* (off-diagonal, wheel diagonal) */
		vb2 = nw;
	}
	/* m2 |v_body|^2 / (m1 |v_wheel|^2 + m2 |v_body|^2), divided by m1 */
	const double eb = q->mu * vb2;
	return isfinite(eb + vw2) ? eb / (eb + vw2) : NAN;
}

typedef struct root {
	double re, im;   /* sigma, im >= 0 */
	double mag;      /* |sigma| */
	double zeta;     /* -re / mag, for a pair */
} root;

/* The roots of sigma^2 + b sigma + c, a pair with im >= 0 first.  Zeta
 * of a pair is b / (2 sqrt(c)), exact to rounding however small b. */
static void quadratic_roots(double b, double c, root r[2])
{
	const double h = 0.5 * b, d = c - h * h;
	if (d > 0.0) {
		r[0].re = r[1].re = 0.0 - h;   /* +0, not -0, when b = 0 */
		r[0].im = sqrt(d);
		r[1].im = -r[0].im;
		r[0].mag = r[1].mag = sqrt(c);
		r[0].zeta = r[1].zeta = h / r[0].mag;
		return;
	}
	/* The larger root without cancellation, the smaller from the product. */
	const double big = -(h + copysign(sqrt(-d), h));
	r[0].re = big;
	r[1].re = c / big;
	r[0].im = r[1].im = 0.0;
	r[0].mag = fabs(r[0].re);
	r[1].mag = fabs(r[1].re);
	r[0].zeta = r[1].zeta = 1.0;
}

/* Whether two roots are apart by at least QCAR_MODES_QUARTIC_MIN_SEPARATION
 * times the larger modulus (squares: no hypot, no division). */
static int apart(const root *x, const root *y)
{
	const double dr = x->re - y->re, di = x->im - y->im, m = fmax(x->mag, y->mag);
	const double sep = QCAR_MODES_QUARTIC_MIN_SEPARATION;
	return dr * dr + di * di >= sep * sep * (m * m);
}

static void fill_brief(const quartic *q, const root r[4], qcar_modes_brief *out)
{
	memset(out, 0, sizeof *out);
	for (int i = 0; i < 4; i++) {
		if (r[i].im > 0.0) {
			qcar_mode_brief *m = &out->osc[out->n_osc++];
			m->re = r[i].re * q->w0;
			m->im = r[i].im * q->w0;
			m->fn_hz = r[i].mag * q->w0 / CORE_TWO_PI;
			m->zeta = r[i].zeta;
			m->body_energy = body_energy_at(q, r[i].re, r[i].im);
			m->label = m->body_energy >= 0.5 ? QCAR_MODE_BODY : QCAR_MODE_WHEEL_HOP;
		} else if (r[i].im == 0.0) {
			out->real[out->n_real++] = r[i].re * q->w0;
		}
	}
	if (out->n_osc == 2 && out->osc[1].fn_hz < out->osc[0].fn_hz) {
		qcar_mode_brief t = out->osc[0];
		out->osc[0] = out->osc[1];
		out->osc[1] = t;
	}
	/* Insertion sort by |lambda|: at most four. */
	for (int i = 1; i < out->n_real; i++) {
		double key = out->real[i];
		int j = i - 1;
		for (; j >= 0 && fabs(out->real[j]) > fabs(key); j--)
			out->real[j + 1] = out->real[j];
		out->real[j + 1] = key;
	}
}

/* The quartic path proper; 0 where the fallback must answer. */
static int modes_by_quartic(const qcar_vehicle *v, qcar_modes_brief *out)
{
	quartic q;
	if (!quartic_of(v, &q))
		return 0;
	double f[4];
	if (v->damping_ns_m == 0.0) {
		/* Conservative: sigma^2 = -c exactly, the poles on the axis. */
		f[0] = f[2] = 0.0;
		f[3] = 0.5 * (q.a2 + sqrt(q.disc));
		f[1] = q.a4 / f[3];
	} else {
		/* The undamped start (first-order modal damping) serves lightly
		 * damped designs, where Newton needs two or three steps from it;
		 * elsewhere Ferrari's start, within rounding of the factors, needs
		 * one.  Where one fails the other is tried.  Light: both b < a1
		 * and both c > a4 / a2, so a1^2 a2 < 4 z^2 a4 bounds both damping
		 * ratios by z without a square root. */
		const double z = QCAR_MODES_QUARTIC_LIGHT_ZETA;
		const int light = q.a1 * q.a1 * q.a2 < 4.0 * z * z * q.a4;
		if (light)
			start_from(&q, q.a4 / (0.5 * (q.a2 + sqrt(q.disc))), f);
		else
			ferrari_start(&q, f);
		if (!factor(&q, f)) {
			if (light)
				ferrari_start(&q, f);
			else
				start_from(&q, q.a4 / (0.5 * (q.a2 + sqrt(q.disc))), f);
			if (!factor(&q, f))
				return 0;
		}
		if (!(f[0] > 0.0) || !(f[2] > 0.0) || !(f[1] > 0.0) || !(f[3] > 0.0))
			return 0;   /* a factor outside the left half-plane */
	}
	root r[4];
	quadratic_roots(f[0], f[1], r);
	quadratic_roots(f[2], f[3], r + 2);
	/* Nearly coincident roots (a pair and its conjugate included: a factor
	 * near critical damping): poles ill-conditioned, and whether a pair is
	 * oscillatory or two reals, or which of two modes is lower, is for
	 * rounding to decide; qcar_modes_compute decides it. */
	for (int i = 0; i < 4; i++)
		for (int j = i + 1; j < 4; j++)
			if (!apart(&r[i], &r[j]))
				return 0;
	fill_brief(&q, r, out);
	for (int i = 0; i < out->n_osc; i++) {
		const qcar_mode_brief *m = &out->osc[i];
		if (!isfinite(m->re) || !isfinite(m->im) || !isfinite(m->fn_hz) ||
		    !isfinite(m->body_energy))
			return 0;
		/* A label the rounding of the shape could flip is left to the
		 * eigenvectors of qcar_modes_compute. */
		if (!(fabs(m->body_energy - 0.5) >= QCAR_MODES_QUARTIC_LABEL_MARGIN))
			return 0;
	}
	for (int i = 0; i < out->n_real; i++)
		if (!isfinite(out->real[i]))
			return 0;
	return 1;
}

static qcar_status modes_by_fallback(const qcar_vehicle *v, qcar_modes_brief *out,
                                     qcar_modes_workspace *ws)
{
	qcar_model model;
	qcar_modes modes;
	qcar_status st = qcar_model_init(&model, v);
	if (st == QCAR_OK)
		st = qcar_modes_compute(&model, &modes, ws);
	if (st != QCAR_OK)
		return st;
	qcar_modes_brief b;
	memset(&b, 0, sizeof b);
	b.fallback = 1;
	for (int i = 0; i < QCAR_NSTATE; i++) {
		const qcar_pole *p = &modes.pole[i];
		if (p->label == QCAR_MODE_REAL) {
			b.real[b.n_real++] = p->re;
		} else if (p->im > 0.0 && b.n_osc < 2) {
			qcar_mode_brief *m = &b.osc[b.n_osc++];
			m->label = p->label;
			m->re = p->re;
			m->im = p->im;
			m->fn_hz = p->fn_hz;
			m->zeta = p->zeta;
			m->body_energy = p->body_energy;
		}
	}
	*out = b;
	return QCAR_OK;
}

qcar_status qcar_modes_quartic(const qcar_vehicle *vehicle, qcar_modes_brief *out,
                               qcar_modes_workspace *ws)
{
	if (!vehicle || !out || !ws)
		return QCAR_EINVAL;
	qcar_status st = qcar_vehicle_validate(vehicle);
	if (st != QCAR_OK)
		return st;
	qcar_modes_brief b;
	if (!modes_by_quartic(vehicle, &b))
		return modes_by_fallback(vehicle, out, ws);
	*out = b;
	return QCAR_OK;
}
