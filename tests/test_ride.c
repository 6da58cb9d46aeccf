/* test_ride.c - ride models of any size: the assembly, the modes, the
 * frequency response, the pulse with delays and its spectrum, against
 * published figures, the quarter car's own path, properties and second
 * routes. */
#include <criterion/criterion.h>

#include "testutil.h"

static qcar_ride *builtin(const char *name)
{
	qcar_ride *m = qcar_ride_alloc();
	cr_assert(m);
	qcar_error err;
	qcar_status st = qcar_ride_builtin(name, m, &err);
	cr_assert_eq(st, QCAR_OK, "%s: %s", name, err.message);
	return m;
}

static void set(qcar_ride *m, const char *name, double x)
{
	qcar_error err;
	cr_assert_eq(qcar_ride_set(m, name, x, &err), QCAR_OK, "%s", name);
}

static void assemble(qcar_ride *m)
{
	qcar_error err;
	cr_assert_eq(qcar_ride_assemble(m, &err), QCAR_OK, "%s", err.message);
}

static qcar_ride *from_text(const char *text, qcar_status *st, qcar_error *err)
{
	qcar_ride *m = qcar_ride_alloc();
	cr_assert(m);
	*st = qcar_ride_load_text(text, strlen(text), m, err);
	return m;
}

/* The oscillatory poles' natural frequencies, ascending, into fn. */
static int frequencies(const qcar_ride_modes *md, double *fn)
{
	int n = 0;
	for (int j = 0; j < md->npole; j++)
		if (md->pole[j].im > 0.0)
			fn[n++] = md->pole[j].fn_hz;
	return n;
}

/* The half car of a published student report (GinoAvanzini/
 * analisis-vibraciones), undamped: 1.6861, 4.0086, 13.5862, 13.9657 Hz,
 * printed to five significant digits. */
Test(ride_modes, half_car_of_the_published_report)
{
	qcar_ride *m = builtin("half");
	set(m, "m", 1000);
	set(m, "iy", 500);
	set(m, "mf", 50);
	set(m, "mr", 50);
	set(m, "kf", 80000);
	set(m, "kr", 60000);
	set(m, "ktf", 300000);
	set(m, "ktr", 300000);
	set(m, "a", 1.4);
	set(m, "b", 2.0);
	set(m, "cf", 0);
	set(m, "cr", 0);
	assemble(m);
	qcar_ride_modes md;
	cr_assert_eq(qcar_ride_modes_compute(m, &md), QCAR_OK);
	double fn[QCAR_RIDE_MAX_STATE];
	cr_assert_eq(frequencies(&md, fn), 4);
	const double ref[4] = { 1.6861, 4.0086, 13.5862, 13.9657 };
	for (int i = 0; i < 4; i++)
		cr_expect(fabs(fn[i] - ref[i]) <= 0.5e-4,
		          "mode %d: %.6f Hz against %.4f", i + 1, fn[i], ref[i]);
	/* C = 0: purely imaginary poles, a conservative model. */
	for (int j = 0; j < md.npole; j++) {
		cr_expect_eq(md.pole[j].re, 0.0);
		cr_expect_eq(md.pole[j].zeta, 0.0);
	}
	cr_expect_lt(md.max_det_residual, 1e3);
	cr_expect_lt(md.max_eig_residual, 1e2);
	qcar_ride_free(m);
}

/* The built-in quarter car is equation (1): its A and B are the quarter
 * car's own, entry for entry, once the DOFs (body, wheel) are put in the
 * quarter car's state order (wheel, body). */
Test(ride_model, quarter_is_equation_one_bit_for_bit)
{
	qcar_ride *m = builtin("quarter");
	cr_assert_eq(m->ndof, 2);
	int body = qcar_ride_dof_index(m, "body"), wheel = qcar_ride_dof_index(m, "wheel");
	cr_assert(body >= 0 && wheel >= 0);
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model q;
	cr_assert_eq(qcar_model_init(&q, &v), QCAR_OK);
	const int perm[4] = { wheel, body, 2 + wheel, 2 + body };
	for (int i = 0; i < 4; i++) {
		for (int j = 0; j < 4; j++)
			cr_expect_eq(m->a[perm[i] * 4 + perm[j]], q.a[i][j], "A[%d][%d]", i, j);
		cr_expect_eq(m->b[perm[i]], q.b[i], "B[%d]", i);
	}
	qcar_ride_free(m);
}

/* The quarter car's own closed forms against the general modal route. */
Test(ride_freq, quarter_matches_the_quarter_cars_closed_form)
{
	qcar_ride *m = builtin("quarter");
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model q;
	cr_assert_eq(qcar_model_init(&q, &v), QCAR_OK);
	qcar_ride_freq *fr;
	cr_assert_eq(qcar_ride_freq_alloc(m, &fr), QCAR_OK);
	const char *name[3] = { "body_acc", "travel", "tire" };
	const qcar_signal sig[3] = { QCAR_SIG_BODY_ACC, QCAR_SIG_TRAVEL, QCAR_SIG_TIRE };
	for (double f = 0.05; f < 200; f *= 1.37) {
		double complex h[QCAR_RIDE_MAX_OUTPUT], hc[QCAR_RIDE_MAX_OUTPUT];
		cr_assert_eq(qcar_ride_freq_eval(fr, f, h), QCAR_OK);
		cr_assert_eq(qcar_ride_freq_closed(m, f, hc), QCAR_OK);
		for (int k = 0; k < 3; k++) {
			double complex ref;
			cr_assert_eq(qcar_freq_closed(&q, sig[k], &f, 1, &ref), QCAR_OK);
			int o = qcar_ride_output_index(m, name[k]);
			cr_assert(o >= 0);
			/* The modal sum cancels below the body mode: |H| falls as f^2
			 * for body_acc and tire while its terms do not. */
			double modal_tol = 1e-12 * fmax(1.0, 1.0 / (f * f));
			cr_expect(cabs(h[o] - ref) <= modal_tol * cabs(ref), "%s at %g Hz: modal %.3g",
			          name[k], f, cabs(h[o] - ref) / cabs(ref));
			cr_expect(cabs(hc[o] - ref) <= 1e-12 * cabs(ref), "%s at %g Hz: closed", name[k], f);
		}
	}
	qcar_ride_freq_free(fr);
	qcar_ride_free(m);
}

/* quarter-seat with a seat of 1 mg: the body and wheel-hop modes of the
 * quarter car, to the seat's mass ratio. */
Test(ride_modes, vanishing_seat_is_the_quarter_car)
{
	qcar_ride *m = builtin("quarter-seat");
	set(m, "ms", 1e-6);
	set(m, "cs", 1e-3);
	assemble(m);
	qcar_ride_modes md;
	cr_assert_eq(qcar_ride_modes_compute(m, &md), QCAR_OK);
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_model q;
	cr_assert_eq(qcar_model_init(&q, &v), QCAR_OK);
	qcar_modes qm;
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	cr_assert_eq(qcar_modes_compute(&q, &qm, ws), QCAR_OK);
	qcar_modes_workspace_free(ws);
	/* The two slowest pairs are the quarter car's. */
	for (int j = 0; j < 4; j++) {
		cr_expect(fabs(md.pole[j].re - qm.pole[j].re) <= 1e-7 * qm.pole[j].wn_rad_s, "re %d", j);
		cr_expect(fabs(md.pole[j].im - qm.pole[j].im) <= 1e-7 * qm.pole[j].wn_rad_s, "im %d", j);
	}
	cr_expect_str_eq(md.pole[0].label, "body");
	cr_expect_str_eq(md.pole[2].label, "wheel-hop");
	qcar_ride_free(m);
}

/* Symmetric, positive definite M and K (a Cholesky factorisation of the
 * test's own succeeds), by construction of the assembly. */
static int positive_definite(const double *a, int n)
{
	double l[QCAR_RIDE_MAX_DOF * QCAR_RIDE_MAX_DOF] = { 0 };
	for (int j = 0; j < n; j++) {
		double d = a[j * n + j];
		for (int k = 0; k < j; k++)
			d -= l[j * n + k] * l[j * n + k];
		if (!(d > 0.0))
			return 0;
		l[j * n + j] = sqrt(d);
		for (int i = j + 1; i < n; i++) {
			double s = a[i * n + j];
			for (int k = 0; k < j; k++)
				s -= l[i * n + k] * l[j * n + k];
			l[i * n + j] = s / l[j * n + j];
		}
	}
	return 1;
}

Test(ride_model, mass_and_stiffness_symmetric_positive_definite)
{
	const char *names[] = { "quarter", "quarter-seat", "half", "full" };
	for (int t = 0; t < 4; t++) {
		qcar_ride *m = builtin(names[t]);
		const int n = m->ndof;
		for (int i = 0; i < n; i++)
			for (int j = 0; j < n; j++) {
				cr_expect_eq(m->k[i * n + j], m->k[j * n + i], "%s K", names[t]);
				cr_expect_eq(m->c[i * n + j], m->c[j * n + i], "%s C", names[t]);
				cr_expect_eq(m->m[i * n + j], m->m[j * n + i], "%s M", names[t]);
			}
		cr_expect(positive_definite(m->k, n), "%s: K", names[t]);
		cr_expect(positive_definite(m->m, n), "%s: M", names[t]);
		/* The tyres carry the whole weight. */
		double weight = 0.0, tyres = 0.0;
		for (int b = 0; b < m->nbody; b++)
			weight += QCAR_RIDE_GRAVITY * m->body[b].mass.value;
		for (int e = 0; e < m->nelement; e++) {
			int to_road = 0;
			for (int c = 0; c < m->ncontact; c++)
				to_road |= m->element[e].gr[c] != 0.0;
			if (to_road)
				tyres += m->element[e].static_force;
		}
		cr_expect(fabs(-tyres - weight) <= 1e-12 * weight, "%s: %.17g N against %.17g N",
		          names[t], -tyres, weight);
		qcar_ride_free(m);
	}
}

/* Energy share of the roll DOF of the full car's body in pole j. */
static double share(const qcar_ride *m, const qcar_ride_pole *p, const char *dof)
{
	return p->energy[qcar_ride_dof_index(m, dof)];
}

/* The mirror symmetry of the full car: a mode is either symmetric (no
 * roll) or antisymmetric (no heave or pitch). */
Test(ride_modes, full_car_symmetry_decouples_roll)
{
	qcar_ride *m = builtin("full");
	qcar_ride_modes md;
	cr_assert_eq(qcar_ride_modes_compute(m, &md), QCAR_OK);
	int rolling = 0;
	for (int j = 0; j < md.npole; j++) {
		const qcar_ride_pole *p = &md.pole[j];
		double roll = share(m, p, "body.roll");
		double bounce = share(m, p, "body") + share(m, p, "body.pitch");
		cr_expect(roll < 1e-20 || bounce < 1e-20, "mode %d: roll %.3g, heave and pitch %.3g",
		          p->mode, roll, bounce);
		rolling += roll > 0.5;
	}
	cr_expect_eq(rolling, 2, "one roll pair");
	qcar_ride_free(m);
}

/* Raising arb_f stiffens roll alone: the symmetric modes keep their
 * frequencies, the roll mode rises. */
Test(ride_modes, antiroll_bar_raises_only_roll)
{
	qcar_ride *soft = builtin("full"), *stiff = builtin("full");
	set(stiff, "arb_f", 20000);
	assemble(stiff);
	qcar_ride_modes a, b;
	cr_assert_eq(qcar_ride_modes_compute(soft, &a), QCAR_OK);
	cr_assert_eq(qcar_ride_modes_compute(stiff, &b), QCAR_OK);
	double roll_a = 0, roll_b = 0;
	for (int j = 0; j < a.npole; j++) {
		const qcar_ride_pole *p = &a.pole[j];
		if (p->im <= 0.0)
			continue;
		if (share(soft, p, "body.roll") > 0.5)
			roll_a = p->fn_hz;
		if (share(soft, p, "body.roll") > 1e-20)
			continue;
		/* A symmetric mode of the soft car is found unchanged in the stiff. */
		int found = 0;
		for (int i = 0; i < b.npole; i++)
			found |= fabs(b.pole[i].re - p->re) <= 1e-10 * p->wn_rad_s &&
			         fabs(b.pole[i].im - p->im) <= 1e-10 * p->wn_rad_s;
		cr_expect(found, "symmetric mode at %.6g Hz moved", p->fn_hz);
	}
	for (int j = 0; j < b.npole; j++)
		if (b.pole[j].im > 0.0 && share(stiff, &b.pole[j], "body.roll") > 0.5)
			roll_b = b.pole[j].fn_hz;
	cr_expect(roll_a > 0 && roll_b > roll_a * 1.05, "roll %.6g Hz -> %.6g Hz", roll_a, roll_b);
	qcar_ride_free(soft);
	qcar_ride_free(stiff);
}

/* The whole road with delays: the closed form of each contact combined
 * by the wheelbase delay reproduces, at every frequency, the transform of
 * the exact time response -- the pulse study's records against the
 * closed-form transform of each record, with the rear delay falling
 * inside a step. */
Test(ride_fft, half_car_records_match_their_exact_transforms)
{
	qcar_ride *m = builtin("half");
	qcar_ride_pulse p = { 0.1, 0.5, 0.3, 6.0, 0.001, -1 };
	qcar_ride_fft_result r;
	qcar_error err;
	cr_assert_eq(qcar_ride_fft_study(m, &p, 17.3, &r, &err), QCAR_OK, "%s", err.message);
	/* Displacements and accelerations are continuous across the edges: the
	 * DFT is the rectangle rule of a smooth integrand, O(dt) at the ends
	 * only; loads jump with the road and take dt/2 of each jump. */
	for (int o = 0; o < m->noutput; o++) {
		const char *name = m->output[o].name;
		double tol = m->output[o].kind == QCAR_OUTPUT_FORCE ||
		                             m->output[o].kind == QCAR_OUTPUT_LOAD_RATIO
		                     ? 0.05 : 2e-3;
		cr_expect_lt(r.sampling_diff[1 + o], tol, "%s: %.3g", name, r.sampling_diff[1 + o]);
	}
	/* And each DOF's displacement, after the outputs. */
	cr_expect_eq(r.n_dof_records, m->ndof);
	for (int i = 0; i < r.n_dof_records; i++)
		cr_expect_lt(r.sampling_diff[1 + m->noutput + i], 2e-3, "%s", m->dof[i].name);
	qcar_ride_fft_result_free(&r);

	/* Halving dt halves the sampling difference of a displacement. */
	qcar_ride_fft_result fine;
	qcar_ride_pulse p2 = p;
	p2.dt_s = 0.0005;
	cr_assert_eq(qcar_ride_fft_study(m, &p, 17.3, &r, &err), QCAR_OK);
	cr_assert_eq(qcar_ride_fft_study(m, &p2, 17.3, &fine, &err), QCAR_OK);
	int o = 1 + qcar_ride_output_index(m, "travel_rear");
	double ratio = r.sampling_diff[o] / fine.sampling_diff[o];
	cr_expect(ratio > 1.6 && ratio < 2.5, "dt ratio 2 gives %.3g", ratio);
	qcar_ride_fft_result_free(&r);
	qcar_ride_fft_result_free(&fine);
	qcar_ride_free(m);
}

/* The exact discretisation splits a step at an edge inside it: at a
 * coarse dt with the rear contact's edges in mid-step it agrees with the
 * modal sum of step responses to rounding, where a run that moved each
 * edge to a sample would be off by a whole step's worth. */
Test(ride_pulse, edges_inside_a_step_are_exact)
{
	qcar_ride *m = builtin("half");
	qcar_ride_pulse p = { 0.05, 0.2, 0.5, 3.0, 0.01, -1 };
	double tau[QCAR_RIDE_MAX_CONTACT];
	cr_assert_eq(qcar_ride_delays(m, 17.3, tau), QCAR_OK);
	double frac = tau[1] / p.dt_s - floor(tau[1] / p.dt_s);
	cr_assert(frac > 0.2 && frac < 0.8, "the rear edge falls inside a step (%.3g)", frac);
	size_t n = qcar_ride_pulse_samples(&p);
	cr_assert_eq(n, 301);
	const int no = m->noutput;
	double *y = malloc(n * (size_t)no * sizeof *y), *ym = malloc(n * (size_t)no * sizeof *ym);
	cr_assert(y && ym);
	cr_assert_eq(qcar_ride_pulse_run(m, &p, tau, NULL, y), QCAR_OK);
	cr_assert_eq(qcar_ride_pulse_modal(m, &p, tau, ym), QCAR_OK);
	for (int o = 0; o < no; o++) {
		double peak = 0, diff = 0;
		for (size_t k = 0; k < n; k++) {
			peak = fmax(peak, fabs(ym[k * (size_t)no + (size_t)o]));
			diff = fmax(diff, fabs(y[k * (size_t)no + (size_t)o] - ym[k * (size_t)no + (size_t)o]));
		}
		cr_expect(diff <= 1e-11 * peak, "%s: %.3g of %.3g", m->output[o].name, diff, peak);
	}
	/* The same with the rear delay rounded to a whole step is measurably
	 * different: the split is not a no-op. */
	double tau2[QCAR_RIDE_MAX_CONTACT] = { tau[0], round(tau[1] / p.dt_s) * p.dt_s };
	double *y2 = malloc(n * (size_t)no * sizeof *y2);
	cr_assert(y2);
	cr_assert_eq(qcar_ride_pulse_run(m, &p, tau2, NULL, y2), QCAR_OK);
	int o = qcar_ride_output_index(m, "travel_rear");
	double diff = 0, peak = 0;
	for (size_t k = 0; k < n; k++) {
		peak = fmax(peak, fabs(ym[k * (size_t)no + (size_t)o]));
		diff = fmax(diff, fabs(y2[k * (size_t)no + (size_t)o] - ym[k * (size_t)no + (size_t)o]));
	}
	cr_expect_gt(diff, 1e-3 * peak);
	free(y);
	free(ym);
	free(y2);
	qcar_ride_free(m);
}

/* The bode study's two routes, the closed form and the modal form, agree
 * over the default grid for every output and contact. */
Test(ride_bode, closed_and_modal_routes_agree)
{
	qcar_ride *m = builtin("half");
	qcar_ride_bode_options o = qcar_ride_bode_defaults();
	qcar_ride_bode_result r;
	qcar_error err;
	cr_assert_eq(qcar_ride_bode_study(m, &o, &r, &err), QCAR_OK, "%s", err.message);
	cr_expect_lt(r.max_rel_diff, 1e-10);
	cr_expect_eq(r.n, 1000);
	cr_expect_eq(r.n_outputs, (size_t)m->noutput);
	qcar_ride_bode_result_free(&r);
	qcar_ride_free(m);
}

static void expect_refused(const char *text, qcar_status want, int line, const char *fragment)
{
	qcar_status st;
	qcar_error err;
	qcar_ride *m = from_text(text, &st, &err);
	cr_expect_eq(st, want, "status %d for %s", st, fragment);
	cr_expect_eq(err.line, line, "line %d for %s (%s)", err.line, fragment, err.message);
	cr_expect(strstr(err.message, fragment), "'%s' not in '%s'", fragment, err.message);
	qcar_ride_free(m);
}

Test(ride_model, numeric_refusals_name_the_line)
{
	/* A mass <= 0 from an expression. */
	expect_refused("[parameters]\nm = 10 - 10\n[body b]\nmass = m\n[road r]\nat = 0,0\n"
	               "[spring s]\nbetween = b r\nk = 1000\n",
	               QCAR_EINVAL, 4, "must be > 0");
	/* A division by zero. */
	expect_refused("[parameters]\nz = 0\n[body b]\nmass = 1/z\n[road r]\nat = 0,0\n"
	               "[spring s]\nbetween = b r\nk = 1000\n",
	               QCAR_ERANGE, 4, "division by zero");
	/* A mass on nothing floats. */
	expect_refused("[body b]\nmass = 10\n[mass w]\nmass = 1\nat = 0,0\n[road r]\nat = 0,0\n"
	               "[spring s]\nbetween = b r\nk = 1000\n",
	               QCAR_EINVAL, 3, "DOF 'w'");
	/* A pitching body held at its centre alone: K is singular in pitch. */
	expect_refused("[body b]\nmass = 10\niy = 2\n[road r]\nat = 0,0\n"
	               "[spring s]\nbetween = b r\nk = 1000\n",
	               QCAR_EINVAL, 1, "b.pitch");
	/* Held at one point off its centre: heave and pitch are tied to the
	 * road together, but by one spring, so K has rank 1. */
	expect_refused("[body b]\nmass = 10\niy = 2\n[road r]\nat = 1,0\n"
	               "[spring s]\nbetween = b@1,0 r\nk = 1000\n",
	               QCAR_EINVAL, 1, "K is singular: DOF 'b.pitch'");
	/* A negative stiffness. */
	expect_refused("[body b]\nmass = 10\n[road r]\nat = 0,0\n[spring s]\nbetween = b r\n"
	               "k = -5\n",
	               QCAR_EINVAL, 7, "must be >= 0");
}

Test(ride_model, set_refuses_unknown_and_non_finite)
{
	qcar_ride *m = builtin("half");
	qcar_error err;
	cr_expect_eq(qcar_ride_set(m, "nope", 1.0, &err), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_set(m, "kf", NAN, &err), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_set(m, "kf", INFINITY, &err), QCAR_EINVAL);
	qcar_ride_free(m);
}

Test(ride_model, delays_follow_the_wheelbase)
{
	qcar_ride *m = builtin("half");
	double tau[QCAR_RIDE_MAX_CONTACT];
	cr_assert_eq(qcar_ride_delays(m, 20.0, tau), QCAR_OK);
	int front = qcar_ride_contact_index(m, "front"), rear = qcar_ride_contact_index(m, "rear");
	cr_expect_eq(tau[front], 0.0);
	cr_expect(fabs(tau[rear] - (1.189 + 1.696) / 20.0) <= 4 * DBL_EPSILON * tau[rear]);
	cr_expect_eq(qcar_ride_delays(m, 0.0, tau), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_delays(m, -1.0, tau), QCAR_EINVAL);
	qcar_ride_free(m);
}

/* A copy computes what the original does, bit for bit, and reassembles
 * after a change as the original would. */
Test(ride_model, copy_is_the_model)
{
	qcar_ride *m = builtin("full"), *c = qcar_ride_alloc();
	cr_assert(c);
	cr_assert_eq(qcar_ride_copy(c, m), QCAR_OK);
	qcar_ride_modes a, b;
	cr_assert_eq(qcar_ride_modes_compute(m, &a), QCAR_OK);
	cr_assert_eq(qcar_ride_modes_compute(c, &b), QCAR_OK);
	cr_expect_eq(memcmp(&a, &b, sizeof a), 0);
	double complex ha[QCAR_RIDE_MAX_OUTPUT * QCAR_RIDE_MAX_CONTACT];
	double complex hb[QCAR_RIDE_MAX_OUTPUT * QCAR_RIDE_MAX_CONTACT];
	cr_assert_eq(qcar_ride_freq_closed(m, 3.3, ha), QCAR_OK);
	cr_assert_eq(qcar_ride_freq_closed(c, 3.3, hb), QCAR_OK);
	cr_expect_eq(memcmp(ha, hb, sizeof(double complex) * (size_t)(m->noutput * m->ncontact)), 0);
	set(m, "kf", 21000);
	set(c, "kf", 21000);
	assemble(m);
	assemble(c);
	cr_assert_eq(qcar_ride_modes_compute(m, &a), QCAR_OK);
	cr_assert_eq(qcar_ride_modes_compute(c, &b), QCAR_OK);
	cr_expect_eq(memcmp(&a, &b, sizeof a), 0);
	cr_expect_eq(qcar_ride_copy(NULL, m), QCAR_EINVAL);
	qcar_ride_free(c);
	qcar_ride_free(m);
}

/* ---- the random road: Lyapunov with delays against quadrature ---- */

/* The test's own quadrature of the output variance over the closed form
 * (M s^2 + C s + K)^-1 (K_r + C_r s), independent of the modal form the
 * route uses: var = int G(f) sum over tracks |sum_c H_c e^{-j w tau_c}|^2
 * df, 8-point Gauss-Legendre on panels log-spaced below 1 Hz and narrower
 * than an eighth of the cross terms' period 1/(tau_j - tau_i) above it,
 * to fmax_hz. */
static double quad_variance_w(const qcar_ride *m, const qcar_road *road, int o, int tracks_apart,
                              double fmax_hz, qcar_weighting weight)
{
	static const double x8[8] = { -0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
	                              -0.1834346424956498, 0.1834346424956498, 0.5255324099163290,
	                              0.7966664774136267, 0.9602898564975363 };
	static const double w8[8] = { 0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
	                              0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
	                              0.2223810344533745, 0.1012285362903763 };
	double tau[QCAR_RIDE_MAX_CONTACT];
	cr_assert_eq(qcar_ride_delays(m, road->speed_m_s, tau), QCAR_OK);
	double span = 0.0;
	for (int c = 0; c < m->ncontact; c++)
		span = fmax(span, tau[c]);
	const double h = span > 0.0 ? fmin(0.05, 1.0 / (8.0 * span)) : 0.05;
	double complex hc[QCAR_RIDE_MAX_OUTPUT * QCAR_RIDE_MAX_CONTACT];
	double var = 0.0;
	/* below 1 Hz: 400 panels in log f from 1e-7 Hz; above: width h */
	const int nlog = 400;
	const double l0 = log(1e-7);
	int npanel = nlog + (int)ceil((fmax_hz - 1.0) / h);
	for (int p = 0; p < npanel; p++) {
		double a, b;
		if (p < nlog) {
			a = exp(l0 + (0.0 - l0) * p / nlog);
			b = exp(l0 + (0.0 - l0) * (p + 1) / nlog);
		} else {
			a = 1.0 + h * (p - nlog);
			b = fmin(a + h, fmax_hz);
		}
		for (int q = 0; q < 8; q++) {
			const double f = 0.5 * (a + b) + 0.5 * (b - a) * x8[q];
			cr_assert_eq(qcar_ride_freq_closed(m, f, hc), QCAR_OK);
			const double wf = 2.0 * M_PI * f;
			double s = 0.0;
			for (int track = 0; track < 3; track++) {
				double complex sum = 0.0;
				for (int c = 0; c < m->ncontact; c++)
					if (!tracks_apart || (int)m->contact[c].track == track)
						sum += hc[o * m->ncontact + c] * cexp(-I * wf * tau[c]);
				s += creal(sum * conj(sum));
				if (!tracks_apart)
					break;
			}
			const double complex wk = qcar_weight_eval(weight, f);
			var += 0.5 * (b - a) * w8[q] * qcar_road_psd_temporal(road, f) * s *
			       creal(wk * conj(wk));
		}
	}
	return var;
}

static double quad_variance(const qcar_ride *m, const qcar_road *road, int o, int tracks_apart,
                            double fmax_hz)
{
	return quad_variance_w(m, road, o, tracks_apart, fmax_hz, QCAR_WEIGHT_NONE);
}

/* The half car at 20, 5 and 2 m/s (at 2 m/s the cross term of the two
 * axles turns every 0.69 Hz): travel, whose response falls as f^-2 above
 * the wheel hop so the quadrature's end at 300 Hz leaves under 1e-12. */
Test(ride_road, half_car_lyapunov_with_delay_against_quadrature)
{
	qcar_ride *m = builtin("half");
	const char *names[] = { "travel_front", "travel_rear" };
	for (int s = 0; s < 3; s++) {
		const double speed[] = { 20.0, 5.0, 2.0 };
		qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, speed[s]);
		double rms[QCAR_RIDE_MAX_OUTPUT];
		cr_assert_eq(qcar_ride_road_lyapunov(m, &road, QCAR_COHERENCE_IDENTICAL, rms), QCAR_OK);
		for (int k = 0; k < 2; k++) {
			int o = qcar_ride_output_index(m, names[k]);
			double ref = sqrt(quad_variance(m, &road, o, 0, 300.0));
			cr_expect(fabs(rms[o] - ref) <= 1e-9 * ref, "%s at %g m/s: %.17g against %.17g",
			          names[k], speed[s], rms[o], ref);
		}
		/* Weighted outputs are not this route's. */
		cr_expect(isnan(rms[qcar_ride_output_index(m, "heave_acc")]));
	}
	qcar_ride_free(m);
}

/* The weighted rows: the weighting's poles appended to the model's in
 * partial fractions, against the quadrature of |W H|^2 G with the delay
 * (W evaluated as the product of its sections, another route), at 20, 5
 * and 2 m/s; the weighted accelerations fall as f^-3 or faster above
 * 100 Hz, so 3 kHz leaves nothing.  The comfort row is the ISO total
 * of the weighted rows, recomputed here. */
Test(ride_road, weighted_rows_against_quadrature)
{
	qcar_ride *m = builtin("half");
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	cr_assert_gt(n, 0);
	for (int s = 0; s < 3; s++) {
		const double speed[] = { 20.0, 5.0, 2.0 };
		qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, speed[s]);
		double rms[QCAR_RIDE_ROAD_MAX_ROWS];
		cr_assert_eq(qcar_ride_road_lyapunov_rows(m, &road, QCAR_COHERENCE_IDENTICAL, rms),
		             QCAR_OK);
		double total = 0.0;
		int weighted = 0;
		for (int r = 0; r < n; r++) {
			if (rows[r].kind != QCAR_RIDE_ROW_WEIGHTED)
				continue;
			weighted++;
			double ref = sqrt(quad_variance_w(m, &road, rows[r].output, 0, 3000.0,
			                                  rows[r].weight));
			cr_expect(fabs(rms[r] - ref) <= 1e-9 * ref, "%s at %g m/s: %.17g against %.17g",
			          rows[r].name, speed[s], rms[r], ref);
			const char *o = m->output[rows[r].output].name;
			if (strcmp(o, "seat_acc") == 0 || strcmp(o, "pitch_acc") == 0) {
				double k = m->output[rows[r].output].factor.value;
				total += k * k * rms[r] * rms[r];
			}
		}
		cr_expect_eq(weighted, 3);
		cr_expect_eq(rows[n - 1].kind, QCAR_RIDE_ROW_COMFORT);
		cr_expect(fabs(rms[n - 1] - sqrt(total)) <= 1e-14 * sqrt(total), "a_v %.17g, %.17g",
		          rms[n - 1], sqrt(total));
	}
	qcar_ride_free(m);
}

/* The built-in quarter model's Wk row against the quarter car's own
 * Lyapunov route (Wk's states appended to the car's, solved block by
 * block: another algorithm). */
Test(ride_road, quarter_wk_row_against_the_quarter_car)
{
	qcar_ride *m = builtin("quarter");
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	double rms[QCAR_RIDE_ROAD_MAX_ROWS], ref[QCAR_ROAD_METRIC_COUNT];
	cr_assert_eq(qcar_ride_road_lyapunov_rows(m, &road, QCAR_COHERENCE_IDENTICAL, rms), QCAR_OK);
	qcar_model q;
	const qcar_vehicle t1 = qcar_vehicle_table1();
	cr_assert_eq(qcar_model_init(&q, &t1), QCAR_OK);
	cr_assert_eq(qcar_road_lyapunov(&q, &road, ref, NULL), QCAR_OK);
	int found = 0;
	for (int r = 0; r < n; r++)
		if (strcmp(rows[r].name, "body_acc_wk") == 0) {
			found = 1;
			cr_expect(fabs(rms[r] - ref[QCAR_ROAD_BODY_ACC_WK]) <=
			          1e-12 * ref[QCAR_ROAD_BODY_ACC_WK], "%.17g against %.17g", rms[r],
			          ref[QCAR_ROAD_BODY_ACC_WK]);
		}
	cr_expect(found);
	qcar_ride_free(m);
}

/* A seat of a gram (poles at -50 and -9e5 1/s) leaves the modal form's
 * eigenvectors less exact than its sums' rounding: the quadrature's
 * bound must still cover its distance from a quadrature of the closed
 * form, which takes no eigenvectors (seat_acc falls as f^-3 above the
 * seat's 8 Hz, so 3 kHz leaves nothing at this level). */
Test(ride_road, a_stiff_seat_stays_within_the_quadrature_bound, .timeout = 120)
{
	qcar_ride *m = builtin("quarter-seat");
	set(m, "ms", 1e-3);
	assemble(m);
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_ride_road_quad q;
	cr_assert_eq(qcar_ride_road_quadrature(m, &road, QCAR_COHERENCE_IDENTICAL, &q), QCAR_OK);
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	int checked = 0;
	for (int r = 0; r < n; r++) {
		if (rows[r].kind == QCAR_RIDE_ROW_COMFORT || strncmp(rows[r].name, "seat_acc", 8) != 0)
			continue;
		const double ref = sqrt(quad_variance_w(m, &road, rows[r].output, 0, 3000.0,
		                                        rows[r].weight));
		cr_expect(fabs(q.rms[r] - ref) <= q.rms_err[r], "%s: %.17g against %.17g, bound %g",
		          rows[r].name, q.rms[r], ref, q.rms_err[r]);
		cr_expect(q.rms_err[r] < 1e-5 * ref, "%s: a bound of %g says little", rows[r].name,
		          q.rms_err[r]);
		checked++;
	}
	cr_expect_eq(checked, 2);
	qcar_ride_free(m);
}

/* Ignoring the delay is wrong, most for the body's accelerations: the
 * built-in half car with its heave and pitch accelerations unweighted
 * (appended as outputs of its own file), the route against the
 * quadrature with the delay, and that quadrature against the same with
 * both axles fed at once.  The accelerations' response falls as f^-1
 * above the wheel hop, so a quadrature ending at 3 kHz leaves an f^-4
 * tail of 1e-8: the bound here is 1e-6. */
Test(ride_road, the_delay_matters)
{
	const char *half = qcar_ride_builtin_text("half");
	cr_assert(half);
	const char *extra = "\n[output heave]\nacc = body\n[output pitch]\nacc = body.pitch\n";
	size_t n = strlen(half) + strlen(extra);
	char *text = malloc(n + 1);
	cr_assert(text);
	snprintf(text, n + 1, "%s%s", half, extra);
	qcar_status st;
	qcar_error err;
	qcar_ride *m = from_text(text, &st, &err);
	free(text);
	cr_assert_eq(st, QCAR_OK, "%s", err.message);
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	double rms[QCAR_RIDE_MAX_OUTPUT];
	cr_assert_eq(qcar_ride_road_lyapunov(m, &road, QCAR_COHERENCE_IDENTICAL, rms), QCAR_OK);
	/* The delay removed: a speed so high that both axles meet the road
	 * together to within 1e-9 s, on a rougher class so that the temporal
	 * PSD is the same. */
	qcar_road fast = road;
	fast.speed_m_s = 3e9;
	fast.gd0_m3 = road.gd0_m3 * road.speed_m_s / fast.speed_m_s;
	const char *names[] = { "heave", "pitch" };
	for (int k = 0; k < 2; k++) {
		int o = qcar_ride_output_index(m, names[k]);
		double with = sqrt(quad_variance(m, &road, o, 0, 3000.0));
		double without = sqrt(quad_variance(m, &fast, o, 0, 3000.0));
		cr_expect(fabs(rms[o] - with) <= 1e-6 * with, "%s: %.17g against %.17g", names[k],
		          rms[o], with);
		cr_expect(fabs(without - with) > 0.2 * with, "%s: %.6g with the delay, %.6g without",
		          names[k], with, without);
	}
	qcar_ride_free(m);
}

/* The full car: on identical tracks the tyre loads are finite and agree
 * with quadrature; on independent tracks the warp of a car on four
 * wheels has no finite variance, while heave-free outputs stay finite. */
Test(ride_road, full_car_tracks)
{
	qcar_ride *m = builtin("full");
	qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	double same[QCAR_RIDE_MAX_OUTPUT], apart[QCAR_RIDE_MAX_OUTPUT];
	cr_assert_eq(qcar_ride_road_lyapunov(m, &road, QCAR_COHERENCE_IDENTICAL, same), QCAR_OK);
	cr_assert_eq(qcar_ride_road_lyapunov(m, &road, QCAR_COHERENCE_INDEPENDENT, apart), QCAR_OK);
	int travel = qcar_ride_output_index(m, "travel_fl");
	double ref = sqrt(quad_variance(m, &road, travel, 0, 300.0));
	cr_expect(fabs(same[travel] - ref) <= 1e-9 * ref, "%.17g against %.17g", same[travel], ref);
	cr_expect(isinf(apart[travel]), "travel on independent tracks: %g", apart[travel]);
	cr_expect(isinf(apart[qcar_ride_output_index(m, "tire_load_rr")]));
	qcar_ride *isotropic = m;
	double iso[QCAR_RIDE_MAX_OUTPUT];
	cr_assert_eq(qcar_ride_road_lyapunov(isotropic, &road, QCAR_COHERENCE_ISOTROPIC, iso), QCAR_OK);
	cr_expect(isnan(iso[travel]));
	qcar_ride_free(m);
}
