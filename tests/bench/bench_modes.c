/* bench_modes.c - modal analyses per second on one core, over random
 * designs drawn (fixed seed) uniformly across realistic ranges: m1 20-200
 * kg, m2 100-2000 kg, K 5e3-2e5 N/m, C 0-2e4 N s/m, Kt 5e4-1e6 N/m.  Both
 * regimes occur: oscillatory pairs and, for heavy damping on light
 * springs, real poles; the share of each is printed.  The model build
 * alone is timed on the same designs for scale.  The quartic path
 * (qcar_modes_quartic, from the vehicle) is timed in the same runs,
 * interleaved with qcar_modes_compute (model build included, as a caller
 * with only a vehicle pays it), and their ratio is taken per run.
 * Figures only. */
#include "bench.h"
#include <qcar.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

enum { DESIGNS = 20000, RUNS = 7 };

/* xorshift64*, fixed seed: the same designs on every run and machine. */
static double uniform(uint64_t *s, double lo, double hi)
{
	*s ^= *s >> 12;
	*s ^= *s << 25;
	*s ^= *s >> 27;
	uint64_t r = *s * 2685821657736338717ULL;
	return lo + (hi - lo) * ((double)(r >> 11) * 0x1.0p-53);
}

static qcar_model models[DESIGNS];

int main(void)
{
	uint64_t seed = 20240601;
	for (int i = 0; i < DESIGNS; i++) {
		qcar_vehicle v;
		v.wheel_mass_kg = uniform(&seed, 20.0, 200.0);
		v.body_mass_kg = uniform(&seed, 100.0, 2000.0);
		v.spring_n_m = uniform(&seed, 5e3, 2e5);
		v.damping_ns_m = uniform(&seed, 0.0, 2e4);
		v.tire_n_m = uniform(&seed, 5e4, 1e6);
		if (qcar_model_init(&models[i], &v) != QCAR_OK)
			return 1;
	}
	qcar_modes_workspace *ws = qcar_modes_workspace_alloc();
	if (!ws)
		return 1;
	double rate[RUNS], build[RUNS], quartic[RUNS], paired[RUNS], ratio[RUNS], sink = 0.0;
	int real_poles = 0, fallbacks = 0;
	for (int r = 0; r < RUNS; r++) {
		double t0 = bench_now_s();
		for (int i = 0; i < DESIGNS; i++) {
			qcar_model m;
			qcar_model_init(&m, &models[i].vehicle);
			sink += m.a[2][2];
		}
		double t1 = bench_now_s();
		for (int i = 0; i < DESIGNS; i++) {
			qcar_modes modes;
			if (qcar_modes_compute(&models[i], &modes, ws) != QCAR_OK)
				return 1;
			sink += modes.pole[0].fn_hz;
			if (r == 0)
				for (int p = 0; p < QCAR_NSTATE; p++)
					real_poles += modes.pole[p].label == QCAR_MODE_REAL;
		}
		double t2 = bench_now_s();
		for (int i = 0; i < DESIGNS; i++) {
			qcar_modes_brief brief;
			if (qcar_modes_quartic(&models[i].vehicle, &brief, ws) != QCAR_OK)
				return 1;
			sink += brief.n_osc > 0 ? brief.osc[0].fn_hz : brief.real[0];
			if (r == 0)
				fallbacks += brief.fallback != 0;
		}
		double t3 = bench_now_s();
		for (int i = 0; i < DESIGNS; i++) {
			qcar_model m;
			qcar_modes modes;
			qcar_model_init(&m, &models[i].vehicle);
			if (qcar_modes_compute(&m, &modes, ws) != QCAR_OK)
				return 1;
			sink += modes.pole[0].fn_hz;
		}
		double t4 = bench_now_s();
		build[r] = (t1 - t0) / DESIGNS * 1e9;
		rate[r] = DESIGNS / (t2 - t1);
		quartic[r] = (t3 - t2) / DESIGNS * 1e9;
		paired[r] = (t4 - t3) / DESIGNS * 1e9;
		ratio[r] = paired[r] / quartic[r];
	}
	qsort(rate, RUNS, sizeof rate[0], bench_cmp);
	qsort(build, RUNS, sizeof build[0], bench_cmp);
	printf("modal analysis (dgeev, eigenvectors, labels, residuals), %d random designs\n"
	       "(m1 20-200 kg, m2 100-2000 kg, K 5e3-2e5 N/m, C 0-2e4 N s/m, Kt 5e4-1e6 N/m;\n"
	       " %.1f %% of the poles real, the rest in oscillatory pairs):\n",
	       DESIGNS, 100.0 * real_poles / (4.0 * DESIGNS));
	printf("  median %.0f analyses/s on one core (min %.0f, max %.0f over %d runs)\n",
	       rate[RUNS / 2], rate[0], rate[RUNS - 1], RUNS);
	printf("  = %.0f ns per analysis; model build alone %.1f ns (median)\n",
	       1e9 / rate[RUNS / 2], build[RUNS / 2]);
	printf("  target >= 300000/s; peers: make bench-peers\n");
	const double quartic_ns = bench_median(quartic, RUNS), paired_ns = bench_median(paired, RUNS);
	const double speedup = bench_median(ratio, RUNS);   /* sorts ratio */
	printf("quartic path (qcar_modes_quartic from the vehicle), same designs, same runs:\n"
	       "  median %.0f ns per design against %.0f ns for model build + "
	       "qcar_modes_compute;\n  %.1fx faster (median of the per-run ratios, %.1fx to "
	       "%.1fx); %d of %d designs fell back\n",
	       quartic_ns, paired_ns, speedup, ratio[0], ratio[RUNS - 1], fallbacks, DESIGNS);
	qcar_modes_workspace_free(ws);
	return sink == 0.0 ? 1 : 0;
}
