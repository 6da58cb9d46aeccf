/* test_ride_sim.c - the simulation route of the random road on any ride
 * model: every row of the built-in half and full cars within its expected
 * statistical error of the exact RMS of the synthesised band (several
 * seeds and coherences), the built-in quarter model against the quarter
 * car's own simulation, each contact's road at its delay against the
 * random-phase sum evaluated directly, the cross-spectrum of two coherent
 * tracks against rho G by Welch, a damper to the road, the same seed the
 * same bytes, and the refusals. */
#include <criterion/criterion.h>
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "qcar.h"
#include "road/road_private.h"   /* the tracks' synthesis, the weightings' steps */

static qcar_ride *builtin(const char *name)
{
	qcar_ride *m = qcar_ride_alloc();
	cr_assert(m);
	qcar_error err;
	cr_assert_eq(qcar_ride_builtin(name, m, &err), QCAR_OK, "%s", err.message);
	return m;
}

static qcar_ride *from_text(const char *text)
{
	qcar_ride *m = qcar_ride_alloc();
	cr_assert(m);
	qcar_error err;
	cr_assert_eq(qcar_ride_load_text(text, strlen(text), m, &err), QCAR_OK, "line %d: %s",
	             err.line, err.message);
	return m;
}

static void simulate(const qcar_ride *m, const qcar_road *road, qcar_coherence coh,
                     double duration, double dt, unsigned long long seed, int welch,
                     qcar_ride_road_sim *s)
{
	qcar_road_sim_options o = { duration, dt, seed, welch };
	qcar_error err;
	const qcar_status st = qcar_ride_road_simulate(m, road, coh, &o, s, &err);
	cr_assert_eq(st, QCAR_OK, "%s: %s: %s", qcar_strerror(st), err.field ? err.field : "-",
	             err.message);
}

/* z of every row within QCAR_ROAD_SIM_Z_MAX: the simulated RMS within its
 * expected statistical error of the exact RMS of the band it synthesised
 * (a Gaussian road would pass 99.7 % of the time per row; random phases
 * scatter less).  Rows cancelled to rounding (the roll of the symmetric
 * full car on identical tracks) have sd 0 and z 0; no other. */
static void expect_within(const qcar_ride *m, const qcar_ride_road_sim *s, const char *what)
{
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	cr_assert_eq(s->nrows, n);
	for (int r = 0; r < n; r++) {
		cr_expect(isfinite(s->rms[r]) && s->rms[r] >= 0.0, "%s %s: rms %g", what, rows[r].name,
		          s->rms[r]);
		cr_expect(fabs(s->z[r]) <= QCAR_ROAD_SIM_Z_MAX, "%s %s: %.6g against %.6g, sd %.3g, z %.2f",
		          what, rows[r].name, s->rms[r], s->rms_band[r], s->rms_sd[r], s->z[r]);
		if (s->rms_sd[r] > 0.0)
			cr_expect(s->rms_sd[r] < 0.1 * s->rms_band[r], "%s %s: sd %g of %g", what,
			          rows[r].name, s->rms_sd[r], s->rms_band[r]);
	}
}

Test(ride_road_sim, half_and_full_cars_within_their_statistical_error)
{
	const char *models[] = { "half", "full" };
	const qcar_coherence cohs[] = { QCAR_COHERENCE_ISOTROPIC, QCAR_COHERENCE_INDEPENDENT,
		                            QCAR_COHERENCE_IDENTICAL };
	const unsigned long long seeds[] = { 1, 20240611 };
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	for (int i = 0; i < 2; i++) {
		qcar_ride *m = builtin(models[i]);
		for (int c = 0; c < 3; c++)
			for (int k = 0; k < 2; k++) {
				/* the half car has one track: one coherence is enough */
				if (i == 0 && c > 0)
					continue;
				qcar_ride_road_sim s;
				simulate(m, &road, cohs[c], 300.0, 0.001, seeds[k], 0, &s);
				char what[64];
				snprintf(what, sizeof what, "%s %s seed %llu", models[i],
				         qcar_coherence_name(cohs[c]), seeds[k]);
				expect_within(m, &s, what);
				int zero = 0;
				for (int r = 0; r < s.nrows; r++)
					zero += s.rms_sd[r] == 0.0;
				/* only the full car on identical tracks cancels: roll_acc and
				 * roll_acc_we */
				cr_expect_eq(zero, i == 1 && c == 2 ? 2 : 0, "%s: %d rows without an error", what,
				             zero);
				qcar_ride_road_sim_free(&s);
			}
		qcar_ride_free(m);
	}
}

/* Another road: a band, a waviness other than 2, another speed. */
Test(ride_road_sim, a_banded_road_of_other_waviness)
{
	qcar_ride *m = builtin("full");
	const qcar_road road = { 64e-6, 2.5, 12.0, 0.05, 2.83 };
	qcar_ride_road_sim s;
	simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, 300.0, 0.001, 5, 0, &s);
	expect_within(m, &s, "full, w 2.5, band");
	qcar_ride_road_sim_free(&s);
	qcar_ride_free(m);
}

/* The built-in quarter model is Table 1; its simulation is the quarter
 * car's: the same road bit for bit (one track, no delay: the same phases
 * and transform), and, stepped by another exact discretisation in
 * another basis, the same RMS to rounding (1e-10, where the statistical
 * error is 1e-2). */
Test(ride_road_sim, the_quarter_model_is_the_quarter_cars_simulation)
{
	qcar_ride *m = builtin("quarter");
	const qcar_vehicle v = qcar_vehicle_table1();
	qcar_model qm;
	cr_assert_eq(qcar_model_init(&qm, &v), QCAR_OK);
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_road_sim_options o = qcar_road_sim_options_default();
	o.duration_s = 200.0;
	qcar_road_sim q;
	cr_assert_eq(qcar_road_simulate(&qm, &road, &o, &q, NULL), QCAR_OK);
	qcar_ride_road_sim s;
	simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, o.duration_s, o.dt_s, o.seed, 0, &s);

	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	cr_assert_eq(qcar_ride_road_rows(m, rows), QCAR_ROAD_METRIC_COUNT);
	cr_assert_eq(s.samples, q.samples);
	cr_assert_eq(s.n_fft, q.n_fft);
	cr_assert(tu_close_rel(s.settle_s, q.settle_s, 1e-12), "%.17g %.17g", s.settle_s, q.settle_s);
	cr_assert_eq(s.record_s, q.record_s);
	cr_assert_eq(s.n_stretch, q.n_stretch);
	cr_assert_eq(memcmp(s.stretch_road[0], q.stretch_q, q.n_stretch * sizeof(double)), 0);
	/* the body's displacement, absolute in both */
	double worst = 0.0, scale = 0.0;
	for (size_t i = 0; i < q.n_stretch; i++) {
		worst = fmax(worst, fabs(s.stretch_dof[0][i] - q.stretch_body[i]));
		scale = fmax(scale, fabs(q.stretch_body[i]));
	}
	cr_expect(worst <= 1e-12 * scale, "body displacement off by %g of %g", worst, scale);
	for (int k = 0; k < QCAR_ROAD_METRIC_COUNT; k++) {
		cr_expect_str_eq(rows[k].name, qcar_road_metric_name((qcar_road_metric)k));
		cr_expect(tu_close_rel(s.rms[k], q.rms[k], 1e-10), "%s: %.17g against %.17g",
		          rows[k].name, s.rms[k], q.rms[k]);
		cr_expect(tu_close_rel(s.rms_band[k], q.rms_band[k], 1e-9), "%s band: %.17g against %.17g",
		          rows[k].name, s.rms_band[k], q.rms_band[k]);
		cr_expect(tu_close_rel(s.rms_sd[k], q.rms_sd[k], 1e-6), "%s sd: %.17g against %.17g",
		          rows[k].name, s.rms_sd[k], q.rms_sd[k]);
	}
	qcar_road_sim_free(&q);
	qcar_ride_road_sim_free(&s);
	qcar_ride_free(m);
}

/* The documented sum for profile 0, evaluated directly in long double at
 * t - tau: sum_j A_j cos(2 pi f_j (t - tau) + 2 pi u_j), A_j = sqrt(2 G(f_j)
 * df), u_j the j-th SplitMix64 draw of the seed (53 bits, times 2^-53). */
static long double road_at(const qcar_road *r, size_t n, double dt, uint64_t seed, size_t k,
                           double tau)
{
	const long double two_pi = 6.283185307179586476925286766559005768L;
	const double df = 1.0 / ((double)n * dt);
	/* tau in turns of the fundamental, j times it reduced below */
	const long double tau_turns = (long double)tau / ((long double)n * dt);
	long double q = 0.0L;
	uint64_t state = seed;
	for (size_t j = 1; j < n / 2; j++) {
		uint64_t z = (state += 0x9E3779B97F4A7C15u);
		z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
		z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
		z ^= z >> 31;
		const double nu = (double)j * df / r->speed_m_s;
		if (nu < r->band_lo_cyc_m || nu > r->band_hi_cyc_m)
			continue;
		const long double g = (long double)r->gd0_m3 *
		                      powl((long double)nu / QCAR_ROAD_N0_CYC_M, -r->waviness) /
		                      r->speed_m_s;
		long double delay = (long double)j * tau_turns;
		delay -= floorl(delay);
		const long double turn = (long double)((j * k) % n) / (long double)n - delay +
		                         (long double)(z >> 11) * 0x1p-53L;
		q += sqrtl(2.0L * g * df) * cosl(two_pi * turn);
	}
	return q;
}

/* Each contact's road at its delay, a fraction of a step (the half car at
 * 17 m/s: (a + b) / v = 0.16971 s, 169.71 steps of 1 ms): the rear road
 * against the direct sum at t - tau, not t - 170 dt; and the front one at
 * t. */
Test(ride_road_sim, the_rear_road_is_the_front_one_a_fraction_of_a_step_later)
{
	qcar_ride *m = builtin("half");
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 17.0);
	const double dt = 0.001;
	qcar_ride_road_sim s;
	simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, 45.0, dt, 99, 0, &s);
	double tau[2];
	cr_assert_eq(qcar_ride_delays(m, road.speed_m_s, tau), QCAR_OK);
	const int front = qcar_ride_contact_index(m, "front"), rear = qcar_ride_contact_index(m, "rear");
	cr_assert(tau[front] == 0.0 && tau[rear] > 0.0);
	const double steps = tau[rear] / dt;
	cr_assert(fabs(steps - nearbyint(steps)) > 0.2, "%g steps", steps);
	const size_t k0 = (size_t)llround(s.stretch_t0_s / dt);
	long double var = 0.0L;
	{
		const double df = 1.0 / ((double)s.n_fft * dt);
		for (size_t j = 1; j < s.n_fft / 2; j++)
			var += (long double)qcar_road_psd_temporal(&road, (double)j * df) * df;
	}
	const double rms = (double)sqrtl(var);
	double worst = 0.0, rounded = 0.0;
	for (size_t i = 0; i < 12; i++) {
		const size_t k = k0 + i * (s.n_stretch / 12);
		const double want_f = (double)road_at(&road, s.n_fft, dt, 99, k, 0.0);
		const double want_r = (double)road_at(&road, s.n_fft, dt, 99, k, tau[rear]);
		const double whole = (double)road_at(&road, s.n_fft, dt, 99, k, 170.0 * dt);
		worst = fmax(worst, fabs(s.stretch_road[front][k - k0] - want_f) / rms);
		worst = fmax(worst, fabs(s.stretch_road[rear][k - k0] - want_r) / rms);
		rounded = fmax(rounded, fabs(whole - want_r) / rms);
	}
	cr_expect(worst < 1e-12, "%g of the road's rms", worst);
	/* rounding the delay to a step would be visible */
	cr_expect(rounded > 1e-3, "a whole step moves the road by %g only", rounded);
	qcar_ride_road_sim_free(&s);
	qcar_ride_free(m);
}

/* The two tracks of the full car synthesised over a long record (fl and
 * fr, both at delay 0), their cross-spectrum by Welch (Hann, 50 %
 * overlap) against rho G, rho the isotropic coherence at the tracks'
 * distance: in octave bands, the estimated coherence Re S_lr / sqrt(S_ll
 * S_rr) within 5 standard errors of the band's mean rho (the error of a
 * Welch coherence over K segments and B bins, (1 - rho^2) / sqrt(K B / 2),
 * the halving for the bins' overlap), its imaginary part within the same
 * of 0; the autospectra within 5 of theirs, 1 / sqrt(K B / 2), of G. */
Test(ride_road_sim, two_tracks_cross_spectrum_is_rho_g)
{
	qcar_ride *m = builtin("full");
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	const double dt = 0.01;
	const size_t n_fft = road_sim_fft_size((size_t)1 << 18);
	road_tracks t;
	road_tracks_of(m, QCAR_COHERENCE_ISOTROPIC, &t);
	cr_assert_eq(t.n, 2);
	const double dy = fabs(t.y_m[1] - t.y_m[0]);
	/* the tracks at the mean of their contacts' places: (tf + tr) / 2 apart */
	cr_assert(tu_close_rel(dy, 0.5 * (1.595 + 1.631), 1e-12), "%.17g", dy);
	double tau[QCAR_RIDE_MAX_CONTACT];
	cr_assert_eq(qcar_ride_delays(m, road.speed_m_s, tau), QCAR_OK);
	double *r[QCAR_RIDE_MAX_CONTACT], *rate[QCAR_RIDE_MAX_CONTACT];
	const int no_rate[QCAR_RIDE_MAX_CONTACT] = { 0 };
	cr_assert_eq(road_ride_synthesise(m, &road, QCAR_COHERENCE_ISOTROPIC, &t, tau, dt, n_fft, 3,
	                                  no_rate, r, rate), QCAR_OK);
	const int fl = qcar_ride_contact_index(m, "fl"), fr = qcar_ride_contact_index(m, "fr");
	cr_assert(tau[fl] == 0.0 && tau[fr] == 0.0);

	enum { L = 2048 };
	/* FFTW's alignment for all four, so that one plan does for both */
	double *wl = core_fftw_alloc_real(L), *wr = core_fftw_alloc_real(L), win[L], w2 = 0.0;
	double complex *xl = core_fftw_alloc_complex(L / 2 + 1), *xr = core_fftw_alloc_complex(L / 2 + 1);
	cr_assert(wl && wr && xl && xr);
	double sll[L / 2] = { 0 }, srr[L / 2] = { 0 };
	double complex slr[L / 2] = { 0 };
	for (int i = 0; i < L; i++) {
		win[i] = 0.5 * (1.0 - cos(2.0 * M_PI * i / L));
		w2 += win[i] * win[i];
	}
	/* the segments' DFTs by FFTW through the library's gateway (which
	 * test_spectrum checks against direct sums) */
	core_fftw_plan *plan = NULL;
	cr_assert_eq(core_fftw_r2c_plan(L, wl, xl, 0, &plan), QCAR_OK);
	size_t segments = 0;
	for (size_t start = 0; start + L <= n_fft; start += L / 2, segments++) {
		for (int i = 0; i < L; i++) {
			wl[i] = win[i] * r[fl][start + (size_t)i];
			wr[i] = win[i] * r[fr][start + (size_t)i];
		}
		core_fftw_r2c_execute(plan, wl, xl);
		core_fftw_r2c_execute(plan, wr, xr);
		for (int k = 1; k < L / 2; k++) {
			sll[k] += creal(xl[k] * conj(xl[k]));
			srr[k] += creal(xr[k] * conj(xr[k]));
			slr[k] += xl[k] * conj(xr[k]);
		}
	}
	const double scale = 2.0 * dt / (w2 * (double)segments), df = 1.0 / (L * dt);
	int bands = 0;
	for (double lo = 0.2; lo < 20.0; lo *= 2.0) {
		const int k0 = (int)ceil(lo / df), k1 = (int)floor(2.0 * lo / df);
		double coh = 0.0, im = 0.0, rho = 0.0, pl = 0.0, pr = 0.0;
		for (int k = k0; k < k1; k++) {
			const double f = k * df, g = qcar_road_psd_temporal(&road, f);
			coh += creal(slr[k]) / sqrt(sll[k] * srr[k]);
			im += cimag(slr[k]) / sqrt(sll[k] * srr[k]);
			rho += qcar_road_coherence(QCAR_COHERENCE_ISOTROPIC, road.waviness, f / road.speed_m_s,
			                           dy);
			pl += scale * sll[k] / g;
			pr += scale * srr[k] / g;
		}
		const int b = k1 - k0;
		coh /= b, im /= b, rho /= b, pl /= b, pr /= b;
		const double se = (1.0 - rho * rho) / sqrt((double)segments * b / 2.0);
		const double se_auto = 1.0 / sqrt((double)segments * b / 2.0);
		cr_expect(fabs(coh - rho) <= 5.0 * se + 1e-3, "%g .. %g Hz: coherence %.4f, rho %.4f "
		          "(se %.2g)", lo, 2 * lo, coh, rho, se);
		cr_expect(fabs(im) <= 5.0 * se + 1e-3, "%g .. %g Hz: imaginary part %.4f", lo, 2 * lo, im);
		cr_expect(fabs(pl - 1.0) <= 5.0 * se_auto && fabs(pr - 1.0) <= 5.0 * se_auto,
		          "%g .. %g Hz: the autospectra %.4f and %.4f of G (se %.3f)", lo, 2 * lo, pl, pr,
		          se_auto);
		bands++;
	}
	cr_assert_eq(bands, 7);
	core_fftw_destroy(plan);
	for (int c = 0; c < m->ncontact; c++)
		core_fftw_free_huge(r[c], road_ride_array_bytes(n_fft));
	core_fftw_free(wl);
	core_fftw_free(wr);
	core_fftw_free(xl);
	core_fftw_free(xr);
	qcar_ride_free(m);
}

/* The coherence at the synthesis's lines (linear in n) and at the error
 * integral's points (geometric), interpolated between exact nodes: every
 * value within 16 eps of qcar_road_coherence at that n (rounding: the
 * exact function moves by 2.5 eps between neighbouring arguments; 10.5 eps
 * measured), and 0 only where the coherence has fallen below 2^-64;
 * independent and identical tracks 0 and 1 exactly. */
Test(ride_road_sim, the_coherence_on_a_grid_is_the_coherence)
{
	enum { N = 60000 };
	double *rho = malloc(N * sizeof *rho);
	cr_assert(rho);
	const double waviness[] = { 2.0, 2.5, 1.2 };
	for (int w = 0; w < 3; w++)
		for (int geometric = 0; geometric < 2; geometric++) {
			/* 600 s at 1 ms and 20 m/s; 2048 points over 5.5 decades */
			const double n0 = geometric ? 1e-4 : 1.0 / 600.25 / 20.0;
			const double step = geometric ? log(5.5e4) / 2047.0 : n0;
			const size_t count = geometric ? 2048 : N;
			road_coherence_grid(QCAR_COHERENCE_ISOTROPIC, waviness[w], 1.613, n0, step, geometric,
			                    count, rho);
			double worst = 0.0;
			size_t zeros = 0;
			for (size_t i = 0; i < count; i++) {
				const double n = geometric ? n0 * exp(step * (double)i) : n0 + step * (double)i;
				const double exact = qcar_road_coherence(QCAR_COHERENCE_ISOTROPIC, waviness[w], n,
				                                         1.613);
				if (rho[i] == 0.0) {
					zeros++;
					cr_expect(exact < 0x1p-64, "w %g: 0 at n %g where rho is %g", waviness[w], n,
					          exact);
				} else {
					worst = fmax(worst, fabs(rho[i] - exact));
				}
			}
			cr_expect(worst <= 16.0 * DBL_EPSILON, "w %g, %s grid: off by %g", waviness[w],
			          geometric ? "geometric" : "linear", worst);
			cr_expect(zeros > 0 && zeros < count, "w %g: %zu zeros", waviness[w], zeros);
		}
	road_coherence_grid(QCAR_COHERENCE_INDEPENDENT, 2.0, 1.6, 0.01, 0.01, 0, 100, rho);
	for (int i = 0; i < 100; i++)
		cr_assert_eq(rho[i], 0.0);
	road_coherence_grid(QCAR_COHERENCE_IDENTICAL, 2.0, 1.6, 0.01, 0.01, 0, 100, rho);
	for (int i = 0; i < 100; i++)
		cr_assert_eq(rho[i], 1.0);
	free(rho);
}

/* The same seed, the same bytes; another seed, another road. */
Test(ride_road_sim, same_seed_same_bytes)
{
	qcar_ride *m = builtin("full");
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_B, 25.0);
	qcar_ride_road_sim a, b, c;
	simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, 60.0, 0.001, 42, 1, &a);
	simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, 60.0, 0.001, 42, 1, &b);
	simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, 60.0, 0.001, 43, 1, &c);
	cr_assert_eq(memcmp(a.rms, b.rms, sizeof a.rms), 0);
	cr_assert_eq(memcmp(a.z, b.z, sizeof a.z), 0);
	for (int k = 0; k < m->ncontact; k++)
		cr_assert_eq(memcmp(a.stretch_road[k], b.stretch_road[k], a.n_stretch * sizeof(double)), 0);
	for (int r = 0; r < a.nrows; r++) {
		cr_assert_neq(a.rms[r], c.rms[r]);
		if (a.psd[r])
			cr_assert_eq(memcmp(a.psd[r], b.psd[r], a.n_psd * sizeof(double)), 0);
	}
	cr_assert_eq(memcmp(a.q_psd, b.q_psd, a.n_psd * sizeof(double)), 0);
	qcar_ride_road_sim_free(&a);
	qcar_ride_road_sim_free(&b);
	qcar_ride_road_sim_free(&c);
	qcar_ride_free(m);
}

/* Welch's estimates: one per OUTPUT and WEIGHTED row, none for a comfort
 * row; the road's own against G from 1 to 64 Hz; each row's integrated
 * over its bins near its mean square (the band's edges and the window's
 * leakage aside: 5 %). */
Test(ride_road_sim, welch_estimates)
{
	qcar_ride *m = builtin("half");
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_ride_road_sim s;
	simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, 300.0, 0.001, 8, 1, &s);
	cr_assert(s.n_psd > 0 && s.f_hz && s.q_psd && s.segments >= 7);
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	qcar_ride_road_rows(m, rows);
	/* in octave bands, the mean of the estimate over G within five
	 * standard errors of a Welch mean over K segments and B bins,
	 * 1 / sqrt(K B / 2) (the halving for the bins' overlap) */
	for (double lo = 1.0; lo < 50.0; lo *= 2.0) {
		double ratio = 0.0;
		int b = 0;
		for (size_t i = 0; i < s.n_psd; i++)
			if (s.f_hz[i] >= lo && s.f_hz[i] < 2.0 * lo) {
				ratio += s.q_psd[i] / qcar_road_psd_temporal(&road, s.f_hz[i]);
				b++;
			}
		ratio /= b;
		const double se = 1.0 / sqrt((double)s.segments * b / 2.0);
		cr_expect(fabs(ratio - 1.0) < 5.0 * se, "road, %g .. %g Hz: %.4f of G (se %.3f)", lo,
		          2.0 * lo, ratio, se);
	}
	const double df = s.f_hz[0];
	for (int r = 0; r < s.nrows; r++) {
		if (rows[r].kind == QCAR_RIDE_ROW_COMFORT) {
			cr_expect_null(s.psd[r]);
			continue;
		}
		cr_assert_not_null(s.psd[r]);
		double var = 0.0;
		for (size_t i = 0; i < s.n_psd; i++)
			var += s.psd[r][i] * df;
		cr_expect(fabs(sqrt(var) / s.rms[r] - 1.0) < 0.05, "%s: %g against %g", rows[r].name,
		          sqrt(var), s.rms[r]);
	}
	qcar_ride_road_sim_free(&s);
	qcar_ride_free(m);
}

/* The comfort row is the vibration total value of the simulated weighted
 * rows (qcar_comfort_total's formula, by hand). */
Test(ride_road_sim, the_comfort_row_totals_the_simulated_rows)
{
	qcar_ride *m = builtin("full");
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_ride_road_sim s;
	simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, 100.0, 0.001, 4, 0, &s);
	qcar_ride_row rows[QCAR_RIDE_ROAD_MAX_ROWS];
	const int n = qcar_ride_road_rows(m, rows);
	const char *src[] = { "seat_acc_wk", "pitch_acc_we", "roll_acc_we" };
	const double k[] = { 1.0, 0.40, 0.63 };
	double sum = 0.0;
	for (int i = 0; i < 3; i++)
		for (int r = 0; r < n; r++)
			if (strcmp(rows[r].name, src[i]) == 0)
				sum += k[i] * k[i] * s.rms[r] * s.rms[r];
	cr_assert_str_eq(rows[n - 1].name, "seat");
	cr_expect(tu_close_rel(s.rms[n - 1], sqrt(sum), 4 * DBL_EPSILON), "%.17g against %.17g",
	          s.rms[n - 1], sqrt(sum));
	qcar_ride_road_sim_free(&s);
	qcar_ride_free(m);
}

/* A damper to the road (the tyre damped, a force output with r' in it):
 * infinite without a band, its simulated RMS that of the band, within
 * its statistical error (the road's rate synthesised exactly at the
 * samples, not the slope between them). */
Test(ride_road_sim, a_damper_to_the_road)
{
	qcar_ride *m = from_text("[model]\nname = damped tyre\n"
	                         "[body body]\nmass = 317.5\n"
	                         "[mass wheel]\nmass = 45.4\nat = 0, 0\n"
	                         "[road road]\nat = 0, 0\n"
	                         "[spring suspension]\nbetween = body wheel\nk = 22000\nc = 1520\n"
	                         "[spring tire]\nbetween = wheel road\nk = 192000\nc = 150\n"
	                         "[output body_acc]\nacc = body\nweight = Wk\n"
	                         "[output tire_load]\nforce = tire\n");
	cr_assert(m->output[1].se[0] != 0.0);
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_ride_road_sim s;
	simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, 300.0, 0.001, 12, 0, &s);
	expect_within(m, &s, "damped tyre");
	/* the rate matters: c r' alone, white up to 500 Hz, holds 150^2 Gv
	 * f_hi of the variance */
	const double white = 150.0 * sqrt(qcar_road_psd_velocity(&road, 1.0) * s.f_hi_hz);
	cr_expect(s.rms[2] > white, "%g against the rate's part alone %g", s.rms[2], white);
	qcar_ride_road_sim_free(&s);
	qcar_ride_free(m);
}

/* The model's step in the real modal form of A where A has complex
 * poles (the built-ins), with real ones too (an overdamped quarter car):
 * each within its statistical error. */
Test(ride_road_sim, modal_steps_with_complex_and_real_poles)
{
	static const char *const overdamped =
		"[model]\nname = overdamped\n"
		"[body body]\nmass = 317.5\n"
		"[mass wheel]\nmass = 45.4\nat = 0, 0\n"
		"[road road]\nat = 0, 0\n"
		"[spring suspension]\nbetween = body wheel\nk = 22000\nc = 40000\n"
		"[spring tire]\nbetween = wheel road\nk = 192000\n"
		"[output body_acc]\nacc = body\nweight = Wk\n"
		"[output tire_load]\nforce = tire\n";
	qcar_ride *models[] = { builtin("full"), from_text(overdamped) };
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	for (int i = 0; i < 2; i++) {
		int modal = -1;
		cr_assert_eq(road_ride_step_form(models[i], 0.001, &modal), QCAR_OK);
		cr_expect_eq(modal, 1, "%s", models[i]->name);
		qcar_ride_road_sim s;
		simulate(models[i], &road, QCAR_COHERENCE_ISOTROPIC, 300.0, 0.001, 31, 0, &s);
		expect_within(models[i], &s, models[i]->name);
		qcar_ride_road_sim_free(&s);
		qcar_ride_free(models[i]);
	}
}

/* A defective A (a unit mass on a unit spring to the road, critically
 * damped to the ground: a double pole at -1) is stepped densely; its
 * acceleration, s^2 / (s + 1)^2 from the road, and its spring's force,
 * 1 / (s + 1)^2 - 1 = -(s^2 + 2 s) / (s + 1)^2, against their exact RMS
 * over the synthesised band (trapezoid in ln f, 20,000 points) within
 * five of their statistical errors sqrt(integral G_y^2 df / T) / (2 rms),
 * both of the closed form. */
Test(ride_road_sim, a_defective_model_is_stepped_densely)
{
	qcar_ride *m = from_text("[model]\nname = critical\n"
	                         "[mass mass]\nmass = 1\nat = 0, 0\n"
	                         "[road road]\nat = 0, 0\n"
	                         "[spring spring]\nbetween = mass road\nk = 1\n"
	                         "[spring damper]\nbetween = mass ground\nk = 0\nc = 2\n"
	                         "[output acc]\nacc = mass\n"
	                         "[output force]\nforce = spring\n");
	int modal = -1;
	cr_assert_eq(road_ride_step_form(m, 0.001, &modal), QCAR_OK);
	cr_expect_eq(modal, 0);
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_ride_road_sim s;
	simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, 600.0, 0.001, 31, 0, &s);
	enum { P = 20000 };
	const double lo = s.f_lo_hz, hi = s.f_hi_hz, step = log(hi / lo) / (P - 1);
	for (int r = 0; r < 2; r++) {
		double var = 0.0, g2 = 0.0;
		for (int i = 0; i < P; i++) {
			const double f = lo * exp(step * i), w = 2.0 * M_PI * f;
			const double h2 = (pow(w, 4) + (r == 1 ? 4.0 * w * w : 0.0)) / pow(1.0 + w * w, 2);
			const double g = h2 * qcar_road_psd_temporal(&road, f);
			const double weight = (i == 0 || i == P - 1 ? 0.5 : 1.0) * step * f;
			var += weight * g;
			g2 += weight * g * g;
		}
		const double rms = sqrt(var), sd = sqrt(g2 / s.record_s) / (2.0 * rms);
		cr_expect(fabs(s.rms[r] - rms) <= 5.0 * sd, "row %d: %.6g against %.6g (sd %.3g)", r,
		          s.rms[r], rms, sd);
		cr_expect(sd < 0.05 * rms, "row %d: sd %g of %g", r, sd, rms);
	}
	qcar_ride_road_sim_free(&s);
	qcar_ride_free(m);
}

/* The four-lane step of the weightings is road_wk_step_run on each lane,
 * bit for bit, in blocks (lanes sharing an input and repeating a
 * filter). */
Test(ride_road_sim, four_weightings_side_by_side_are_each_alone)
{
	const qcar_weighting w[4] = { QCAR_WEIGHT_WK, QCAR_WEIGHT_WE, QCAR_WEIGHT_WF, QCAR_WEIGHT_WK };
	road_wk_step f[4];
	for (int l = 0; l < 4; l++)
		cr_assert_eq(road_weight_step_init(w[l], 0.001, &f[l]), QCAR_OK);
	enum { N = 3000, BLK = 777 };
	double *u = malloc(2 * N * sizeof *u), *ref = malloc(4 * N * sizeof *ref);
	double *got = malloc(4 * N * sizeof *got);
	cr_assert(u && ref && got);
	uint64_t st = 5;
	for (size_t i = 0; i < 2 * N; i++)
		u[i] = ((double)(tu_xorshift64s(&st) >> 11) * 0x1p-53 - 0.5);
	/* lanes 0 and 3 read signal 0, lanes 1 and 2 signal 1: stride 2 */
	const int sig[4] = { 0, 1, 1, 0 };
	for (int l = 0; l < 4; l++) {
		double x[QCAR_WK_NSTATE] = { 0 }, up = 0.0;
		for (size_t k0 = 0; k0 < N; k0 += BLK) {
			const size_t n = N - k0 < BLK ? N - k0 : BLK;
			road_wk_step_run(&f[l], x, &up, k0 == 0, n, u + 2 * k0 + (size_t)sig[l], 2,
			                 ref + (size_t)l * N + k0);
		}
	}
	double x4[4][QCAR_WK_NSTATE] = { { 0 } }, up4[4] = { 0 };
	const road_wk_step *fp[4] = { &f[0], &f[1], &f[2], &f[3] };
	for (size_t k0 = 0; k0 < N; k0 += BLK) {
		const size_t n = N - k0 < BLK ? N - k0 : BLK;
		const double *in[4];
		double *out[4];
		for (int l = 0; l < 4; l++) {
			in[l] = u + 2 * k0 + (size_t)sig[l];
			out[l] = got + (size_t)l * N + k0;
		}
		road_wk_step_run4(fp, x4, up4, k0 == 0, n, in, 2, out);
	}
	cr_assert_eq(memcmp(ref, got, 4 * N * sizeof *ref), 0);
	free(u);
	free(ref);
	free(got);
}

/* The largest step the message names is allowed, and a little more is
 * refused; the other refusals name their field. */
Test(ride_road_sim, refusals)
{
	qcar_ride *m = builtin("full");
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	qcar_road_sim_options o = qcar_road_sim_options_default();
	qcar_error err;
	o.dt_s = 0.005;
	cr_assert_eq(qcar_ride_road_sim_check(m, &road, &o, &err), QCAR_ERANGE);
	cr_assert_str_eq(err.field, "dt");
	const char *at = strstr(err.message, "must be at most ");
	cr_assert(at, "%s", err.message);
	const double largest = strtod(at + strlen("must be at most "), NULL);
	/* the fastest mode, by the modes stage: 0.05 of Nyquist is at most it */
	qcar_ride_modes *md = malloc(sizeof *md);
	cr_assert(md);
	cr_assert_eq(qcar_ride_modes_compute(m, md), QCAR_OK);
	double fn = 0.0;
	for (int i = 0; i < md->npole; i++)
		if (md->pole[i].im != 0.0)
			fn = fmax(fn, md->pole[i].fn_hz);
	free(md);
	cr_assert(largest <= QCAR_ROAD_SIM_NYQUIST_FRACTION * 0.5 / fn &&
	          largest > 0.99 * QCAR_ROAD_SIM_NYQUIST_FRACTION * 0.5 / fn, "%g, fastest %g Hz",
	          largest, fn);
	o.dt_s = largest;
	o.duration_s = 100.0;
	cr_expect_eq(qcar_ride_road_sim_check(m, &road, &o, &err), QCAR_OK, "%s", err.message);
	o.dt_s = largest * 1.01;
	cr_expect_eq(qcar_ride_road_sim_check(m, &road, &o, &err), QCAR_ERANGE);

	o = qcar_road_sim_options_default();
	qcar_ride_road_sim s;
	cr_expect_eq(qcar_ride_road_simulate(NULL, &road, QCAR_COHERENCE_ISOTROPIC, &o, &s, &err),
	             QCAR_EINVAL);
	cr_expect_eq(qcar_ride_road_simulate(m, NULL, QCAR_COHERENCE_ISOTROPIC, &o, &s, &err),
	             QCAR_EINVAL);
	cr_expect_eq(qcar_ride_road_simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, NULL, &s, &err),
	             QCAR_EINVAL);
	cr_expect_eq(qcar_ride_road_simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, &o, NULL, &err),
	             QCAR_EINVAL);
	cr_expect_eq(qcar_ride_road_simulate(m, &road, (qcar_coherence)7, &o, &s, &err), QCAR_EINVAL);
	cr_expect_eq(qcar_ride_road_sim_check(m, &road, NULL, &err), QCAR_EINVAL);
	qcar_ride_road_sim_free(&s);
	qcar_ride_road_sim_free(NULL);

	struct {
		double duration, dt;
		qcar_status st;
		const char *field;
	} bad[] = {
		{ 0.0, 0.001, QCAR_EINVAL, "duration" },
		{ NAN, 0.001, QCAR_EINVAL, "duration" },
		{ 10.0, 0.0, QCAR_EINVAL, "dt" },
		{ 10.0, 10.0, QCAR_EINVAL, "dt" },
		{ 4e4, 0.001, QCAR_ERANGE, "duration" },   /* 4e7 samples: over 2^25 */
	};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		o.duration_s = bad[i].duration;
		o.dt_s = bad[i].dt;
		cr_expect_eq(qcar_ride_road_sim_check(m, &road, &o, &err), bad[i].st, "case %zu", i);
		cr_expect(err.field && strcmp(err.field, bad[i].field) == 0, "case %zu: %s", i,
		          err.field ? err.field : "(none)");
	}
	o = qcar_road_sim_options_default();
	/* a road refused by qcar_road_check, and one wholly above the band */
	qcar_road bad_road = road;
	bad_road.speed_m_s = -1.0;
	cr_expect_eq(qcar_ride_road_sim_check(m, &bad_road, &o, &err), QCAR_ERANGE);
	cr_expect_str_eq(err.field, "speed");
	bad_road = road;
	bad_road.band_lo_cyc_m = 30.0;
	bad_road.band_hi_cyc_m = 40.0;
	cr_expect_eq(qcar_ride_road_sim_check(m, &bad_road, &o, &err), QCAR_ERANGE);
	cr_expect_str_eq(err.field, "band");
	/* a record shorter than the transient */
	o.duration_s = 5.0;
	cr_expect_eq(qcar_ride_road_simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, &o, &s, &err),
	             QCAR_ERANGE);
	cr_expect_str_eq(err.field, "duration");
	qcar_ride_road_sim_free(&s);
	/* no damping: no stationary response */
	qcar_ride *undamped = builtin("half");
	cr_assert_eq(qcar_ride_set(undamped, "cf", 0.0, NULL), QCAR_OK);
	cr_assert_eq(qcar_ride_set(undamped, "cr", 0.0, NULL), QCAR_OK);
	cr_assert_eq(qcar_ride_assemble(undamped, NULL), QCAR_OK);
	o = qcar_road_sim_options_default();
	cr_expect_eq(qcar_ride_road_sim_check(undamped, &road, &o, &err), QCAR_ENONFINITE);
	cr_expect_str_eq(err.field, "model");
	qcar_ride_free(undamped);
	/* an unassembled model */
	qcar_ride *empty = qcar_ride_alloc();
	cr_expect_eq(qcar_ride_road_sim_check(empty, &road, &o, &err), QCAR_EINVAL);
	qcar_ride_free(empty);
	qcar_ride_free(m);
}
