/* dopri.c - adaptive Dormand-Prince 5(4) integrator with step-size control. */
#include "time/time_private.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Dormand and Prince (1980), the tableau of Hairer, Norsett and Wanner,
 * "Solving Ordinary Differential Equations I", Table 5.2. */
static const double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
static const double a21 = 1.0 / 5;
static const double a31 = 3.0 / 40, a32 = 9.0 / 40;
static const double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
static const double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                    a54 = -212.0 / 729;
static const double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                    a64 = 49.0 / 176, a65 = -5103.0 / 18656;
static const double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192,
                    a75 = -2187.0 / 6784, a76 = 11.0 / 84;
/* Fifth-order weights minus the embedded fourth-order ones. */
static const double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                    e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;

/* The continuous extension of Dormand and Prince (Hairer et al., II.6,
 * the dense output of their DOPRI5): a fourth-order interpolant of each
 * accepted step from its stages, with no evaluation more. */
static const double dc1 = -12715105075.0 / 11282082432.0, dc3 = 87487479700.0 / 32700410799.0,
                    dc4 = -10690763975.0 / 1880347072.0, dc5 = 701980252875.0 / 199316789632.0,
                    dc6 = -1453857185.0 / 822651844.0, dc7 = 69997945.0 / 29380423.0;

/* Step-size control (Hairer et al., II.4): safety factor and the bounds of
 * the change of h per step. */
static const double safety = 0.9, grow_max = 5.0, shrink_min = 0.2;

struct qcar_dopri {
	int n;
	qcar_ode_rhs rhs;
	void *ctx;
	double rtol, atol;
	double h;            /* step to try next, s; 0 = choose one */
	int fsal_valid;      /* k1 holds f(t, x) of the current point */
	qcar_dopri_stats stats;
	double *work;        /* 9 n doubles: k1 .. k7, y, ynew; then 6 n: the dense output */
	int dense_valid;     /* the last qcar_dopri_step's interpolant is kept */
	double t_old, t_new, h_dense;
};

enum { WORK = 9, DENSE = 6 };   /* n doubles each */

qcar_status qcar_dopri_alloc(int n, qcar_ode_rhs rhs, void *ctx, double rtol, double atol,
                             qcar_dopri **out)
{
	if (out)
		*out = NULL;
	if (!out || n < 1 || n > (1 << 20) || !rhs || !isfinite(rtol) || !isfinite(atol) ||
	    !(rtol >= 1e-14) || !(atol >= 0.0))
		return QCAR_EINVAL;
	qcar_dopri *d = calloc(1, sizeof *d);
	if (!d)
		return QCAR_ENOMEM;
	d->work = malloc((WORK + DENSE) * (size_t)n * sizeof *d->work);
	if (!d->work) {
		free(d);
		return QCAR_ENOMEM;
	}
	d->n = n;
	d->rhs = rhs;
	d->ctx = ctx;
	d->rtol = rtol;
	d->atol = atol;
	*out = d;
	return QCAR_OK;
}

void qcar_dopri_free(qcar_dopri *d)
{
	if (!d)
		return;
	free(d->work);
	free(d);
}

qcar_dopri_stats qcar_dopri_get_stats(const qcar_dopri *d)
{
	qcar_dopri_stats none = { 0, 0, 0 };
	return d ? d->stats : none;
}

void qcar_dopri_reset(qcar_dopri *d)
{
	if (d)
		d->fsal_valid = 0;
}

static qcar_status eval(qcar_dopri *d, double t, const double *x, double *dx)
{
	d->stats.evaluations++;
	qcar_status st = d->rhs(d->ctx, t, x, dx);
	if (st != QCAR_OK)
		return st;
	for (int i = 0; i < d->n; i++)
		if (!isfinite(dx[i]))
			return QCAR_ENONFINITE;
	return QCAR_OK;
}

/* Hairer's starting step (II.4): from the sizes of x and f and an estimate
 * of the second derivative, capped by span. */
static qcar_status initial_step(qcar_dopri *d, double t, const double *x, const double *k1,
                                double span, double *h_out)
{
	const int n = d->n;
	double *y1 = d->work + 7 * (size_t)n, *f1 = d->work + 8 * (size_t)n;
	double d0 = 0.0, d1 = 0.0;
	for (int i = 0; i < n; i++) {
		double sc = d->atol + d->rtol * fabs(x[i]);
		if (sc == 0.0)
			sc = DBL_MIN;
		d0 = fmax(d0, fabs(x[i]) / sc);
		d1 = fmax(d1, fabs(k1[i]) / sc);
	}
	double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
	h0 = fmin(h0, span);
	for (int i = 0; i < n; i++)
		y1[i] = x[i] + h0 * k1[i];
	qcar_status st = eval(d, t + h0, y1, f1);
	if (st != QCAR_OK)
		return st;
	double d2 = 0.0;
	for (int i = 0; i < n; i++) {
		double sc = d->atol + d->rtol * fabs(x[i]);
		if (sc == 0.0)
			sc = DBL_MIN;
		d2 = fmax(d2, fabs(f1[i] - k1[i]) / sc / h0);
	}
	double big = fmax(d1, d2);
	double h1 = big <= 1e-15 ? fmax(1e-6, h0 * 1e-3) : pow(0.01 / big, 1.0 / 5.0);
	*h_out = fmin(fmin(100.0 * h0, h1), span);
	return QCAR_OK;
}

/* The interpolant of the step of length h from x (at t) to ynew (at
 * t_new, which is t_end for the last step, not always t + h in floating
 * point), before k1 is overwritten: Hairer's five coefficients per
 * component, evaluated by qcar_dopri_dense. */
static void keep_dense(qcar_dopri *d, double t, double t_new, double h, const double *x)
{
	const size_t n = (size_t)d->n;
	const double *k1 = d->work, *k3 = k1 + 2 * n, *k4 = k3 + n, *k5 = k4 + n, *k6 = k5 + n,
	             *k7 = k6 + n, *ynew = k7 + 2 * n;
	double *c = d->work + WORK * n;
	for (size_t i = 0; i < n; i++) {
		double ydiff = ynew[i] - x[i], bspl = h * k1[i] - ydiff;
		c[i] = x[i];
		c[n + i] = ydiff;
		c[2 * n + i] = bspl;
		c[3 * n + i] = ydiff - h * k7[i] - bspl;
		c[4 * n + i] = h * (dc1 * k1[i] + dc3 * k3[i] + dc4 * k4[i] + dc5 * k5[i] +
		                    dc6 * k6[i] + dc7 * k7[i]);
		c[5 * n + i] = ynew[i];
	}
	d->t_old = t;
	d->t_new = t_new;
	d->h_dense = h;
	d->dense_valid = 1;
}

/* One try of a step from *t_io towards t_end, the last one landing on it:
 * *accepted is 1 when the step is within the tolerance (x and *t_io moved
 * on, its interpolant kept if dense), else 0 (d->h shrunk). */
static qcar_status try_step(qcar_dopri *d, double *t_io, double t_end, double *x, long *tries,
                            int dense, int *accepted)
{
	const size_t n = (size_t)d->n;
	double *k1 = d->work, *k2 = k1 + n, *k3 = k2 + n, *k4 = k3 + n, *k5 = k4 + n;
	double *k6 = k5 + n, *k7 = k6 + n, *y = k7 + n, *ynew = y + n;
	double t = *t_io;
	qcar_status st;
	*accepted = 0;
	if (!d->fsal_valid) {
		if ((st = eval(d, t, x, k1)) != QCAR_OK)
			return st;
		d->fsal_valid = 1;
	}
	double span = t_end - t;
	if (!(d->h > 0.0)) {
		if ((st = initial_step(d, t, x, k1, span, &d->h)) != QCAR_OK)
			return st;
	}
	/* Stretch a step by up to 1 % to avoid a sliver before t_end. */
	int last = d->h * 1.01 >= span;
	double h = last ? span : d->h;
	double t_new = last ? t_end : t + h;
	if (h <= 16.0 * DBL_EPSILON * fmax(fabs(t), fabs(t_end)) && !last)
		return QCAR_ENOCONVERGE;
	if (++*tries > QCAR_DOPRI_MAX_STEPS)
		return QCAR_ENOCONVERGE;

	for (size_t i = 0; i < n; i++)
		y[i] = x[i] + h * a21 * k1[i];
	if ((st = eval(d, t + c2 * h, y, k2)) != QCAR_OK)
		return st;
	for (size_t i = 0; i < n; i++)
		y[i] = x[i] + h * (a31 * k1[i] + a32 * k2[i]);
	if ((st = eval(d, t + c3 * h, y, k3)) != QCAR_OK)
		return st;
	for (size_t i = 0; i < n; i++)
		y[i] = x[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
	if ((st = eval(d, t + c4 * h, y, k4)) != QCAR_OK)
		return st;
	for (size_t i = 0; i < n; i++)
		y[i] = x[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
	if ((st = eval(d, t + c5 * h, y, k5)) != QCAR_OK)
		return st;
	for (size_t i = 0; i < n; i++)
		y[i] = x[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] +
		                   a65 * k5[i]);
	/* c6 = c7 = 1: both at the end of the step, never beyond t_end. */
	if ((st = eval(d, t_new, y, k6)) != QCAR_OK)
		return st;
	for (size_t i = 0; i < n; i++)
		ynew[i] = x[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] +
		                      a76 * k6[i]);
	if ((st = eval(d, t_new, ynew, k7)) != QCAR_OK)
		return st;

	double err = 0.0;
	for (size_t i = 0; i < n; i++) {
		double e = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] +
		                e6 * k6[i] + e7 * k7[i]);
		double sc = d->atol + d->rtol * fmax(fabs(x[i]), fabs(ynew[i]));
		double r = sc > 0.0 ? fabs(e) / sc : (e == 0.0 ? 0.0 : INFINITY);
		if (r > err)
			err = r;
	}
	if (!isfinite(err))
		err = 1e10;   /* shrink hard; a finite solution is checked below */
	double fac = err > 0.0 ? safety * pow(err, -0.2) : grow_max;
	if (err <= 1.0) {
		for (size_t i = 0; i < n; i++)
			if (!isfinite(ynew[i]))
				return QCAR_ENONFINITE;
		if (dense)
			keep_dense(d, t, t_new, h, x);
		for (size_t i = 0; i < n; i++) {
			x[i] = ynew[i];
			k1[i] = k7[i];
		}
		*t_io = t_new;
		*accepted = 1;
		d->stats.steps++;
		double h_next = h * fmin(grow_max, fmax(shrink_min, fac));
		/* A step cut short to land on t_end says nothing against d->h. */
		d->h = last ? fmax(d->h, h_next) : h_next;
	} else {
		d->stats.rejected++;
		d->h = h * fmax(shrink_min, fac);
	}
	return QCAR_OK;
}

static int bad_span(const qcar_dopri *d, const double *t_io, double t_end, const double *x)
{
	return !d || !t_io || !x || !isfinite(*t_io) || !isfinite(t_end) || t_end < *t_io;
}

qcar_status qcar_dopri_advance(qcar_dopri *d, double *t_io, double t_end, double *x)
{
	if (bad_span(d, t_io, t_end, x))
		return QCAR_EINVAL;
	double t = *t_io;
	long tries = 0;
	int accepted;
	while (t < t_end) {
		qcar_status st = try_step(d, &t, t_end, x, &tries, 0, &accepted);
		if (st != QCAR_OK)
			return st;
	}
	*t_io = t_end;
	return QCAR_OK;
}

qcar_status qcar_dopri_step(qcar_dopri *d, double *t_io, double t_end, double *x)
{
	if (bad_span(d, t_io, t_end, x))
		return QCAR_EINVAL;
	long tries = 0;
	int accepted = *t_io == t_end;
	while (!accepted) {
		qcar_status st = try_step(d, t_io, t_end, x, &tries, 1, &accepted);
		if (st != QCAR_OK)
			return st;
	}
	return QCAR_OK;
}

qcar_status qcar_dopri_dense(const qcar_dopri *d, double t, double *x)
{
	if (!d || !x || !d->dense_valid || !(t >= d->t_old && t <= d->t_new))
		return QCAR_EINVAL;
	const size_t n = (size_t)d->n;
	const double *c = d->work + WORK * n;
	if (t == d->t_new) {
		memcpy(x, c + 5 * n, n * sizeof *x);
		return QCAR_OK;
	}
	double s = (t - d->t_old) / d->h_dense, s1 = 1.0 - s;
	for (size_t i = 0; i < n; i++)
		x[i] = c[i] + s * (c[n + i] + s1 * (c[2 * n + i] + s * (c[3 * n + i] +
		                                                         s1 * c[4 * n + i])));
	return QCAR_OK;
}
