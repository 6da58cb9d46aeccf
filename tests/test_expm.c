/* test_expm.c - the matrix exponential against closed forms, the semigroup
 * property and the eigen-decomposition; the Pade degree choice; errors. */
#include <criterion/criterion.h>

#include <complex.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "core/core_private.h"
#include "testutil.h"

#define EPS DBL_EPSILON

static qcar_expm_workspace *ws;
static void setup(void) { ws = qcar_expm_workspace_alloc(8); }
static void teardown(void) { qcar_expm_workspace_free(ws); }
TestSuite(expm, .init = setup, .fini = teardown);

/* max |a - b| over n*n entries, relative to max |b|. */
static double rel_diff(int n, const double *a, const double *b)
{
	double d = 0.0, s = 0.0;
	for (int i = 0; i < n * n; i++) {
		d = fmax(d, fabs(a[i] - b[i]));
		s = fmax(s, fabs(b[i]));
	}
	return d / s;
}

Test(expm, zero_is_identity_exactly)
{
	double a[9] = { 0 }, e[9];
	cr_assert_eq(qcar_expm_compute(3, a, e, NULL, ws), QCAR_OK);
	for (int i = 0; i < 9; i++)
		cr_assert_eq(e[i], i % 4 == 0 ? 1.0 : 0.0);
}

Test(expm, scalar_matches_exp)
{
	/* Every degree and several squarings; exp() is correctly rounded to
	 * about 1 ulp, so agreement within a few hundred eps is the algorithm's. */
	const double xs[] = { 1e-3, -0.01, 0.2, -0.9, 2.0, -5.0, 10.0, -30.0, 100.0 };
	for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
		double e;
		cr_assert_eq(qcar_expm_compute(1, &xs[i], &e, NULL, ws), QCAR_OK);
		cr_expect(tu_close_rel(e, exp(xs[i]), 200 * EPS), "x = %g: %.17g vs %.17g", xs[i],
		          e, exp(xs[i]));
	}
}

Test(expm, rotation)
{
	/* [[0, w], [-w, 0]] generates the rotation by w. */
	const double ws_[] = { 0.01, 0.5, 1.0, 3.0, 10.0, 50.0 };
	for (size_t i = 0; i < sizeof ws_ / sizeof ws_[0]; i++) {
		double w = ws_[i], a[4] = { 0, w, -w, 0 }, e[4];
		double ref[4] = { cos(w), sin(w), -sin(w), cos(w) };
		qcar_expm_info info;
		cr_assert_eq(qcar_expm_compute(2, a, e, &info, ws), QCAR_OK);
		/* Squaring s times multiplies the rounding error by about 2^s, so
		 * the bound grows with the norm: 100 eps (1 + ||A||). */
		cr_expect(rel_diff(2, e, ref) <= 100 * EPS * (1 + w), "w = %g: %g (m %d s %d)", w,
		          rel_diff(2, e, ref) / EPS, info.degree, info.squarings);
	}
}

Test(expm, triangular_decay)
{
	/* [[l1, c], [0, l2]]: off-diagonal c (e^l1 - e^l2) / (l1 - l2). */
	const double l1 = -0.5, l2 = -3.0, c = 2.0;
	double a[4] = { l1, c, 0, l2 }, e[4];
	double ref[4] = { exp(l1), c * (exp(l1) - exp(l2)) / (l1 - l2), 0, exp(l2) };
	cr_assert_eq(qcar_expm_compute(2, a, e, NULL, ws), QCAR_OK);
	cr_expect(rel_diff(2, e, ref) <= 100 * EPS, "%g eps", rel_diff(2, e, ref) / EPS);
}

Test(expm, defective_jordan_block)
{
	/* J = l I + N, N the shift: e^J = e^l (I + N + N^2 / 2). */
	const double l = -1.7;
	double a[9] = { l, 1, 0, 0, l, 1, 0, 0, l }, e[9];
	double el = exp(l);
	double ref[9] = { el, el, el / 2, 0, el, el, 0, 0, el };
	cr_assert_eq(qcar_expm_compute(3, a, e, NULL, ws), QCAR_OK);
	cr_expect(rel_diff(3, e, ref) <= 100 * EPS, "%g eps", rel_diff(3, e, ref) / EPS);
}

Test(expm, nilpotent)
{
	/* Strictly upper triangular N: the series stops, e^N = I + N + N^2/2 + N^3/6,
	 * worked out by hand for this N. */
	double a[16] = { 0, 1, 2, 3,
	                 0, 0, 4, 5,
	                 0, 0, 0, 6,
	                 0, 0, 0, 0 };
	/* N^2 = [[0,0,4,17],[0,0,0,24],0,0], N^3 = [[0,0,0,24],0,0,0]. */
	double ref[16] = { 1, 1, 2 + 2, 3 + 17.0 / 2 + 4,
	                   0, 1, 4, 5 + 12,
	                   0, 0, 1, 6,
	                   0, 0, 0, 1 };
	double e[16];
	cr_assert_eq(qcar_expm_compute(4, a, e, NULL, ws), QCAR_OK);
	cr_expect(rel_diff(4, e, ref) <= 100 * EPS, "%g eps", rel_diff(4, e, ref) / EPS);
}

Test(expm, diagonal_widely_spread)
{
	/* Each diagonal entry to a relative accuracy, however small it is. */
	const double d[4] = { -40.0, -1e-3, 0.7, 20.0 };
	double a[16] = { 0 }, e[16];
	for (int i = 0; i < 4; i++)
		a[i * 5] = d[i];
	cr_assert_eq(qcar_expm_compute(4, a, e, NULL, ws), QCAR_OK);
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++) {
			if (i == j)
				cr_expect(tu_close_rel(e[i * 5], exp(d[i]), 200 * EPS), "d = %g: %.17g",
				          d[i], e[i * 5]);
			else
				cr_expect_eq(e[i * 4 + j], 0.0);
		}
}

Test(expm, degree_choice_follows_the_theta_bounds)
{
	/* Higham's theta_m; just below each the degree is m, just above the next. */
	const double theta[] = { 1.495585217958292e-2, 2.539398330063230e-1,
	                         9.504178996162932e-1, 2.097847961257068e0 };
	const int deg[] = { 3, 5, 7, 9 };
	for (int i = 0; i < 4; i++) {
		qcar_expm_info info;
		double x = -theta[i] * (1 - 1e-12), e;
		cr_assert_eq(qcar_expm_compute(1, &x, &e, &info, ws), QCAR_OK);
		cr_expect_eq(info.degree, deg[i]);
		cr_expect_eq(info.squarings, 0);
		x = -theta[i] * (1 + 1e-12);
		cr_assert_eq(qcar_expm_compute(1, &x, &e, &info, ws), QCAR_OK);
		cr_expect_eq(info.degree, i < 3 ? deg[i + 1] : 13);
	}
	/* ||A||_1 = 100: s = ceil(log2(100 / 5.3719...)) = 5. */
	double x = 100.0, e;
	qcar_expm_info info;
	cr_assert_eq(qcar_expm_compute(1, &x, &e, &info, ws), QCAR_OK);
	cr_expect_eq(info.degree, 13);
	cr_expect_eq(info.squarings, 5);
	cr_expect_eq(info.norm1, 100.0);
}

static void quarter_car_a(double t, double *a)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m;
	qcar_model_init(&m, &v);
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++)
			a[i * 4 + j] = m.a[i][j] * t;
}

static void matmul4(const double *a, const double *b, double *c)
{
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++) {
			double s = 0;
			for (int k = 0; k < 4; k++)
				s += a[i * 4 + k] * b[k * 4 + j];
			c[i * 4 + j] = s;
		}
}

Test(expm, semigroup_on_the_quarter_car)
{
	const double pairs[][2] = { { 0.001, 0.002 }, { 0.05, 0.2 }, { 0.3, 0.7 }, { 1.0, 2.5 } };
	for (size_t p = 0; p < sizeof pairs / sizeof pairs[0]; p++) {
		double a1[16], a2[16], a12[16], e1[16], e2[16], e12[16], prod[16];
		quarter_car_a(pairs[p][0], a1);
		quarter_car_a(pairs[p][1], a2);
		quarter_car_a(pairs[p][0] + pairs[p][1], a12);
		cr_assert_eq(qcar_expm_compute(4, a1, e1, NULL, ws), QCAR_OK);
		cr_assert_eq(qcar_expm_compute(4, a2, e2, NULL, ws), QCAR_OK);
		cr_assert_eq(qcar_expm_compute(4, a12, e12, NULL, ws), QCAR_OK);
		matmul4(e1, e2, prod);
		/* A's entries span 1 to 4e3 (1/s^2 against 1/s), so the bound is
		 * norm-wise: 1000 eps of the largest entry, times (1 + ||A t||_1). */
		double tol = 1000 * EPS * (1 + 4300 * (pairs[p][0] + pairs[p][1]));
		cr_expect(rel_diff(4, prod, e12) <= tol, "t = %g + %g: %g eps", pairs[p][0],
		          pairs[p][1], rel_diff(4, prod, e12) / EPS);
	}
}

Test(expm, agrees_with_the_eigendecomposition)
{
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model m;
	qcar_model_init(&m, &v);
	qcar_modes_workspace *mws = qcar_modes_workspace_alloc();
	qcar_modes modes;
	cr_assert_eq(qcar_modes_compute(&m, &modes, mws), QCAR_OK);
	qcar_modes_workspace_free(mws);
	const double ts[] = { 0.001, 0.01, 0.1, 1.0, 3.0 };
	for (size_t it = 0; it < sizeof ts / sizeof ts[0]; it++) {
		double t = ts[it];
		/* V e^{L t} V^-1 as the solution X of V^T X^T = (V e^{Lt})^T. */
		double complex vt[16], rhs[16];
		int ipiv[4];
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++) {
				double complex vij = CMPLX(modes.pole[j].vec_re[i], modes.pole[j].vec_im[i]);
				double complex l = CMPLX(modes.pole[j].re, modes.pole[j].im);
				vt[j + i * 4] = vij;                 /* column-major V^T */
				rhs[j + i * 4] = vij * cexp(l * t);  /* column-major (V e^{Lt})^T */
			}
		cr_assert_eq(tu_zgesv(4, 4, vt, ipiv, rhs), 0);
		double ref[16], a[16], e[16];
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++)
				ref[i * 4 + j] = creal(rhs[j + i * 4]);   /* E(i, j) = X(j, i) */
		quarter_car_a(t, a);
		cr_assert_eq(qcar_expm_compute(4, a, e, NULL, ws), QCAR_OK);
		/* Both are backward stable; the eigenvector matrix's condition
		 * number (about 1e2 here) and the norm of A t set the bound. */
		double tol = 1e4 * EPS * (1 + 4300 * t);
		cr_expect(rel_diff(4, e, ref) <= tol, "t = %g: %g eps", t, rel_diff(4, e, ref) / EPS);
	}
}

Test(expm, errors)
{
	double a[4] = { 0 }, e[4];
	cr_expect_eq(qcar_expm_compute(2, NULL, e, NULL, ws), QCAR_EINVAL);
	cr_expect_eq(qcar_expm_compute(2, a, NULL, NULL, ws), QCAR_EINVAL);
	cr_expect_eq(qcar_expm_compute(2, a, e, NULL, NULL), QCAR_EINVAL);
	cr_expect_eq(qcar_expm_compute(0, a, e, NULL, ws), QCAR_EINVAL);
	cr_expect_eq(qcar_expm_compute(9, a, e, NULL, ws), QCAR_EINVAL);   /* bigger than ws */
	a[1] = NAN;
	cr_expect_eq(qcar_expm_compute(2, a, e, NULL, ws), QCAR_ENONFINITE);
	a[1] = INFINITY;
	cr_expect_eq(qcar_expm_compute(2, a, e, NULL, ws), QCAR_ENONFINITE);
	double big = 800.0, out;   /* e^800 overflows */
	cr_expect_eq(qcar_expm_compute(1, &big, &out, NULL, ws), QCAR_ENONFINITE);
	cr_expect_null(qcar_expm_workspace_alloc(0));
	cr_expect_null(qcar_expm_workspace_alloc(1 << 30));
	qcar_expm_workspace_free(NULL);
}
