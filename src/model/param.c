/* param.c - the parameter table: each vehicle parameter described once. */
#include "core/core_private.h"

#include <math.h>

typedef struct row {
	qcar_param_info info;
	size_t offset;            /* of the field in qcar_vehicle */
} row;

/* The short name is also the INI key and the option. */
#define ROW(id, name, symbol, unit, metavar, meaning, table1, bound, invalid, field)          \
	[id] = { { id, name, name, name, symbol, unit, metavar, meaning, table1, bound, invalid }, \
	         offsetof(qcar_vehicle, field) }
#define POSITIVE QCAR_BOUND_POSITIVE, "> 0"
#define NONNEGATIVE QCAR_BOUND_NONNEGATIVE, ">= 0"

static const row table[] = {
	ROW(QCAR_PARAM_M1, "m1", "m1", "kg", "KG", "wheel (unsprung) mass", 45.4,
	    POSITIVE, QCAR_EWHEEL_MASS, wheel_mass_kg),
	ROW(QCAR_PARAM_M2, "m2", "m2", "kg", "KG", "body (sprung) mass", 317.5,
	    POSITIVE, QCAR_EBODY_MASS, body_mass_kg),
	ROW(QCAR_PARAM_K, "k", "K", "N/m", "N/M", "suspension spring stiffness", 22000.0,
	    POSITIVE, QCAR_ESPRING, spring_n_m),
	ROW(QCAR_PARAM_C, "c", "C", "N s/m", "NS/M", "shock absorber damping", 1520.0,
	    NONNEGATIVE, QCAR_EDAMPING, damping_ns_m),
	ROW(QCAR_PARAM_KT, "kt", "Kt", "N/m", "N/M", "tire stiffness", 192000.0,
	    POSITIVE, QCAR_ETIRE, tire_n_m),
};

/* A parameter without a row, or a field of qcar_vehicle without one, does
 * not compile. */
_Static_assert(sizeof table / sizeof table[0] == QCAR_PARAM_COUNT, "one row per parameter");
_Static_assert(sizeof(qcar_vehicle) == QCAR_PARAM_COUNT * sizeof(double),
               "one parameter per field of qcar_vehicle");

static int in_range(qcar_param param)
{
	return (int)param >= 0 && param < QCAR_PARAM_COUNT;
}

const qcar_param_info *qcar_param_describe(qcar_param param)
{
	return in_range(param) ? &table[param].info : NULL;
}

const char *qcar_param_name(qcar_param param)
{
	return in_range(param) ? table[param].info.name : NULL;
}

qcar_status qcar_param_check(qcar_param param, double x)
{
	if (!in_range(param))
		return QCAR_EINVAL;
	const qcar_param_info *p = &table[param].info;
	int ok = isfinite(x) && (p->bound == QCAR_BOUND_POSITIVE ? x > 0.0 : x >= 0.0);
	return ok ? QCAR_OK : p->invalid;
}

double qcar_vehicle_get(const qcar_vehicle *vehicle, qcar_param param)
{
	if (!vehicle || !in_range(param))
		return NAN;
	return *(const double *)((const char *)vehicle + table[param].offset);
}

qcar_status qcar_vehicle_set(qcar_vehicle *vehicle, qcar_param param, double x)
{
	if (!vehicle || !in_range(param))
		return QCAR_EINVAL;
	*(double *)((char *)vehicle + table[param].offset) = x;
	return QCAR_OK;
}

qcar_vehicle qcar_vehicle_table1(void)
{
	qcar_vehicle v;
	for (int p = 0; p < QCAR_PARAM_COUNT; p++)
		qcar_vehicle_set(&v, (qcar_param)p, table[p].info.table1);
	return v;
}

qcar_status qcar_vehicle_validate(const qcar_vehicle *vehicle)
{
	if (!vehicle)
		return QCAR_EINVAL;
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		qcar_status st = qcar_param_check((qcar_param)p, qcar_vehicle_get(vehicle, (qcar_param)p));
		if (st != QCAR_OK)
			return st;
	}
	return QCAR_OK;
}
