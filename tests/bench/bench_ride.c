/* bench_ride.c - the ride models' costs in one process: loading a
 * built-in model, its modes, and the frequency response of the 14-state
 * full car over 1000 frequencies with all 17 outputs and 4 contacts by
 * the modal form (what qcar bode's cross-check and the library use), by
 * the closed form (one complex LU of the 7 x 7 dynamic stiffness per
 * frequency, what qcar bode prints), and by what python-control does, a
 * dense complex solve of (j w I - A) X = B per frequency (LAPACK zgesv
 * called directly); the simulation route of qcar road on the full car and
 * on the quarter model (600 s at 1 ms, class C at 20 m/s, isotropic
 * tracks: the road, the run, the band's quadrature and the expected
 * errors).  Medians of several runs, figures only. */
#include "bench.h"
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/core_private.h"
#include <lapacke.h>

enum { NF = 1000, RUNS = 15 };

static double f[NF];
static qcar_ride *model;
static double complex h[QCAR_RIDE_MAX_OUTPUT * QCAR_RIDE_MAX_CONTACT];
static volatile double sink;

typedef void (*job)(void);

static void load(void)
{
	qcar_error err;
	if (qcar_ride_builtin("full", model, &err) != QCAR_OK)
		abort();
	sink += model->k[0];
}

static void modes(void)
{
	static qcar_ride_modes md;
	if (qcar_ride_modes_compute(model, &md) != QCAR_OK)
		abort();
	sink += md.pole[0].fn_hz;
}

static void modal(void)
{
	qcar_ride_freq *p;
	if (qcar_ride_freq_alloc(model, &p) != QCAR_OK)
		abort();
	for (int i = 0; i < NF; i++)
		qcar_ride_freq_eval(p, f[i], h);
	qcar_ride_freq_free(p);
	sink += creal(h[0]);
}

static void closed(void)
{
	for (int i = 0; i < NF; i++)
		qcar_ride_freq_closed(model, f[i], h);
	sink += creal(h[0]);
}

/* python-control's frequency response: X = (j w I - A)^-1 B by a dense
 * LU per frequency, then Y = C X + D. */
static void dense(void)
{
	const int ns = model->nstate, nc = model->ncontact, no = model->noutput;
	double complex a[QCAR_RIDE_MAX_STATE * QCAR_RIDE_MAX_STATE];
	double complex x[QCAR_RIDE_MAX_STATE * QCAR_RIDE_MAX_CONTACT];
	lapack_int ipiv[QCAR_RIDE_MAX_STATE];
	for (int i = 0; i < NF; i++) {
		const double w = CORE_TWO_PI * f[i];
		for (int r = 0; r < ns; r++) {
			for (int c = 0; c < ns; c++)
				a[r + c * ns] = -model->a[r * ns + c] + (r == c ? I * w : 0.0);
			for (int c = 0; c < nc; c++)
				x[r + c * ns] = model->b[r * nc + c];
		}
		LAPACKE_zgesv(LAPACK_COL_MAJOR, ns, nc, (lapack_complex_double *)a, ns, ipiv,
		              (lapack_complex_double *)x, ns);
		for (int o = 0; o < no; o++)
			for (int c = 0; c < nc; c++) {
				double complex y = model->output[o].sd[c];
				for (int k = 0; k < ns; k++)
					y += model->output[o].sc[k] * x[k + c * ns];
				h[o * nc + c] = y;
			}
	}
	sink += creal(h[0]);
}

/* The default simulation of qcar road on m: wall time, *cpu its CPU. */
static double time_road_sim(const qcar_ride *m, double *cpu)
{
	const qcar_road road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	const qcar_road_sim_options o = qcar_road_sim_options_default();
	qcar_ride_road_sim s;
	const double c0 = bench_cpu_s(), t0 = bench_now_s();
	if (qcar_ride_road_simulate(m, &road, QCAR_COHERENCE_ISOTROPIC, &o, &s, NULL) != QCAR_OK)
		abort();
	const double t = bench_now_s() - t0;
	*cpu = bench_cpu_s() - c0;
	sink += s.rms[0];
	qcar_ride_road_sim_free(&s);
	return t;
}

static double time_job(job j)
{
	double t[RUNS];
	for (int r = 0; r < RUNS; r++) {
		double t0 = bench_now_s();
		j();
		t[r] = bench_now_s() - t0;
	}
	return bench_median(t, RUNS);
}

int main(void)
{
	model = qcar_ride_alloc();
	if (!model || qcar_freq_grid_log(0.1, 100.0, NF, f) != QCAR_OK)
		return 1;
	load();
	const double t_load = time_job(load);
	const double t_modes = time_job(modes);
	const double t_modal = time_job(modal);
	const double t_closed = time_job(closed);
	const double t_dense = time_job(dense);
	printf("full car (%d DOFs, %d states, %d contacts, %d outputs), medians of %d runs:\n",
	       model->ndof, model->nstate, model->ncontact, model->noutput, RUNS);
	printf("  load the built-in model (parse, assemble)    %9.1f us\n", 1e6 * t_load);
	printf("  modes (dgeev, shapes, det check)             %9.1f us\n", 1e6 * t_modes);
	printf("  frequency response, %d points, all outputs and contacts:\n", NF);
	printf("    modal form (eigendecomposition once)       %9.1f us  %6.0f ns/point\n",
	       1e6 * t_modal, 1e9 * t_modal / NF);
	printf("    closed form (7 x 7 complex LU per point)   %9.1f us  %6.0f ns/point\n",
	       1e6 * t_closed, 1e9 * t_closed / NF);
	printf("    dense (j w I - A) X = B per point (zgesv)  %9.1f us  %6.0f ns/point"
	       "  (python-control's method; modal is %.1fx faster)\n",
	       1e6 * t_dense, 1e9 * t_dense / NF, t_dense / t_modal);
	enum { SIM_RUNS = 7 };
	qcar_ride *quarter = qcar_ride_alloc();
	qcar_error err;
	if (!quarter || qcar_ride_builtin("quarter", quarter, &err) != QCAR_OK)
		return 1;
	const qcar_ride *sims[2] = { model, quarter };
	const char *names[2] = { "full car", "quarter model" };
	printf("road simulation, 600 s at 1 ms, class C at 20 m/s, isotropic (medians of %d runs):\n",
	       SIM_RUNS);
	for (int k = 0; k < 2; k++) {
		double wall[SIM_RUNS], cpu[SIM_RUNS];
		for (int r = 0; r < SIM_RUNS; r++)
			wall[r] = time_road_sim(sims[k], &cpu[r]);
		printf("  %-14s %9.1f ms (CPU %.1f ms)\n", names[k], 1e3 * bench_median(wall, SIM_RUNS),
		       1e3 * bench_median(cpu, SIM_RUNS));
	}
	printf("target: the whole qcar road --model full (quadrature and this simulation) <= 150 ms\n");
	qcar_ride_free(quarter);
	qcar_ride_free(model);
	return sink == 12345.0;
}
