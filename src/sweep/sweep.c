/* sweep.c - the computed columns by name, the default sweep, and the
 * records of the modal cross-check. */
#include "sweep/sweep_private.h"

#include <math.h>
#include <string.h>

static const char *const value_names[QCAR_SWEEP_VALUE_COUNT] = {
	"body_fn_hz", "body_zeta", "wheel_fn_hz", "wheel_zeta",
	"body_acc", "body_acc_wk", "travel", "tire_load", "tire_load_ratio",
};

const char *qcar_sweep_value_name(qcar_sweep_value value)
{
	return (unsigned)value < QCAR_SWEEP_VALUE_COUNT ? value_names[value] : NULL;
}

qcar_status qcar_sweep_value_from_name(const char *name, qcar_sweep_value *value)
{
	if (!name || !value)
		return QCAR_EINVAL;
	for (int v = 0; v < QCAR_SWEEP_VALUE_COUNT; v++)
		if (strcmp(name, value_names[v]) == 0) {
			*value = (qcar_sweep_value)v;
			return QCAR_OK;
		}
	return QCAR_EINVAL;
}

qcar_sweep qcar_sweep_default(const qcar_space *space)
{
	qcar_sweep s;
	memset(&s, 0, sizeof s);
	if (space)
		s.space = *space;
	s.road = qcar_road_iso(QCAR_ROAD_CLASS_C, 20.0);
	for (int v = 0; v < QCAR_SWEEP_VALUE_COUNT; v++)
		s.max[v] = INFINITY;
	s.check_all = 0;
	return s;
}

qcar_sweep_check qcar_sweep_check_init(void)
{
	qcar_sweep_check c;
	memset(&c, 0, sizeof c);
	c.worst_fn_index = c.worst_zeta_index = c.first_unsolved_index = UINT64_MAX;
	c.worst_rms_index = UINT64_MAX;
	return c;
}

/* The larger difference, the lower index on a tie: associative and
 * commutative, so any grouping of the blocks gives the same record. */
void sweep_check_worst(double *max, uint64_t *worst, double rel, uint64_t index)
{
	if (rel > *max || (rel == *max && index < *worst)) {
		*max = rel;
		*worst = index;
	}
}

void qcar_sweep_check_merge(qcar_sweep_check *into, const qcar_sweep_check *from)
{
	if (!into || !from)
		return;
	into->checked += from->checked;
	into->fallbacks += from->fallbacks;
	into->label_mismatches += from->label_mismatches;
	into->unsolved += from->unsolved;
	into->infinite_disagreements += from->infinite_disagreements;
	if (from->first_unsolved_index < into->first_unsolved_index)
		into->first_unsolved_index = from->first_unsolved_index;
	sweep_check_worst(&into->max_fn_rel, &into->worst_fn_index, from->max_fn_rel,
	                  from->worst_fn_index);
	sweep_check_worst(&into->max_zeta_rel, &into->worst_zeta_index, from->max_zeta_rel,
	                  from->worst_zeta_index);
	sweep_check_worst(&into->max_rms_rel, &into->worst_rms_index, from->max_rms_rel,
	                  from->worst_rms_index);
}
