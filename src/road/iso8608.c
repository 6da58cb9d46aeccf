/* iso8608.c - the road of ISO 8608: classes, the spatial, temporal and
 * velocity PSDs, and which roads give every metric a finite variance. */
#include "road/road_private.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const class_names[QCAR_ROAD_CLASS_COUNT] = {
	"A", "B", "C", "D", "E", "F", "G", "H"
};

const char *qcar_road_class_name(qcar_road_class cls)
{
	return (unsigned)cls < QCAR_ROAD_CLASS_COUNT ? class_names[cls] : NULL;
}

qcar_status qcar_road_class_from_name(const char *name, qcar_road_class *cls)
{
	if (!name || !cls)
		return QCAR_EINVAL;
	for (int i = 0; i < QCAR_ROAD_CLASS_COUNT; i++)
		if (strcmp(name, class_names[i]) == 0) {
			*cls = (qcar_road_class)i;
			return QCAR_OK;
		}
	return QCAR_EINVAL;
}

double qcar_road_class_gd0(qcar_road_class cls)
{
	if ((unsigned)cls >= QCAR_ROAD_CLASS_COUNT)
		return NAN;
	/* 4^i exactly: a power of two. */
	return QCAR_ROAD_GD0_CLASS_A_M3 * ldexp(1.0, 2 * (int)cls);
}

qcar_status qcar_road_class_of(double gd0_m3, qcar_road_class *cls)
{
	if (!cls || !isfinite(gd0_m3) || !(gd0_m3 > 0.0))
		return QCAR_EINVAL;
	int i = 0;
	while (i < QCAR_ROAD_CLASS_COUNT - 1 &&
	       gd0_m3 >= 2.0 * qcar_road_class_gd0((qcar_road_class)i))
		i++;
	*cls = (qcar_road_class)i;
	return QCAR_OK;
}

qcar_road qcar_road_iso(qcar_road_class cls, double speed_m_s)
{
	qcar_road r = { qcar_road_class_gd0(cls), 2.0, speed_m_s, 0.0, INFINITY };
	return r;
}

static qcar_status refuse(qcar_error *err, const char *field, const char *fmt, double a,
                          double b)
{
	if (err) {
		err->line = 0;
		err->field = field;
		snprintf(err->message, sizeof err->message, fmt, a, b);
	}
	return QCAR_ERANGE;
}

qcar_status qcar_road_check(const qcar_road *road, qcar_error *err)
{
	if (!road)
		return QCAR_EINVAL;
	if (!isfinite(road->gd0_m3) || !(road->gd0_m3 > 0.0))
		return refuse(err, "gd0", "Gd(n0) must be finite and > 0, got %g m^3", road->gd0_m3,
		              0.0);
	if (!isfinite(road->speed_m_s) || !(road->speed_m_s > 0.0))
		return refuse(err, "speed", "must be finite and > 0, got %g m/s", road->speed_m_s, 0.0);
	if (!(road->waviness > 0.0 && road->waviness < QCAR_ROAD_WAVINESS_MAX))
		return refuse(err, "waviness", "w must lie in (0, %g), got %g",
		              QCAR_ROAD_WAVINESS_MAX, road->waviness);
	const double lo = road->band_lo_cyc_m, hi = road->band_hi_cyc_m;
	if (!isfinite(lo) || !(lo >= 0.0) || !(hi > lo))
		return refuse(err, "band", "needs 0 <= LO < HI, got %g .. %g cycles/m", lo, hi);
	/* The tire deflection tends to -q at high frequency, so its PSD falls
	 * like the road's, f^-w: integrable at infinity only for w > 1. */
	if (isinf(hi) && road->waviness <= 1.0) {
		if (lo == 0.0)
			return refuse(err, "waviness", "w = %g: the variance of the tire deflection "
			              "diverges for w <= 1 without a band bounded above", road->waviness,
			              0.0);
		return refuse(err, "band", "open above (HI = inf) with w = %g <= 1: the variance of "
		              "the tire deflection diverges", road->waviness, 0.0);
	}
	return QCAR_OK;
}

int qcar_road_velocity_is_white(const qcar_road *road)
{
	return road && road->waviness == 2.0 && road->band_lo_cyc_m == 0.0 &&
	       isinf(road->band_hi_cyc_m) && road->band_hi_cyc_m > 0.0;
}

double qcar_road_psd_spatial(const qcar_road *road, double n_cyc_m)
{
	if (!road || !isfinite(n_cyc_m) || !(n_cyc_m > 0.0))
		return NAN;
	if (n_cyc_m < road->band_lo_cyc_m || n_cyc_m > road->band_hi_cyc_m)
		return 0.0;
	return road->gd0_m3 * pow(n_cyc_m / QCAR_ROAD_N0_CYC_M, -road->waviness);
}

double qcar_road_psd_temporal(const qcar_road *road, double f_hz)
{
	if (!road || !isfinite(f_hz) || !(f_hz > 0.0))
		return NAN;
	return qcar_road_psd_spatial(road, f_hz / road->speed_m_s) / road->speed_m_s;
}

double qcar_road_psd_velocity(const qcar_road *road, double f_hz)
{
	if (!road || !isfinite(f_hz) || !(f_hz > 0.0))
		return NAN;
	const double n = f_hz / road->speed_m_s;
	if (n < road->band_lo_cyc_m || n > road->band_hi_cyc_m)
		return 0.0;
	/* (2 pi f)^2 Gd(f/v)/v = 4 pi^2 n0^2 Gd(n0) v (n / n0)^(2 - w): no
	 * f^2 f^-w cancellation at w = 2, where it is the constant. */
	const double white = 4.0 * CORE_PI * CORE_PI * QCAR_ROAD_N0_CYC_M * QCAR_ROAD_N0_CYC_M *
	                     road->gd0_m3 * road->speed_m_s;
	return road->waviness == 2.0 ? white
	                             : white * pow(n / QCAR_ROAD_N0_CYC_M, 2.0 - road->waviness);
}
