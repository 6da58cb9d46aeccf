/* row.c - the text of a sweep's CSV: its header and rows, and the lists of
 * objectives a command line or a shard's trailer names. */
#include "batch/batch_private.h"

#include <string.h>

static const char header[] = "index,m1,m2,k,c,kt,body_fn_hz,body_zeta,wheel_fn_hz,"
                             "wheel_zeta,body_acc,body_acc_wk,travel,tire_load,"
                             "tire_load_ratio,feasible";

_Static_assert(QCAR_BATCH_COLUMNS == 1 + QCAR_PARAM_COUNT + QCAR_SWEEP_VALUE_COUNT + 1,
               "a row is the index, the parameters, the values and feasible");

const char *qcar_batch_header(void)
{
	return header;
}

size_t qcar_batch_row_format(const qcar_design *d, char *buf)
{
	char *o = buf;
	o += batch_put_integer(o, d->index);
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		*o++ = ',';
		o += batch_put_number(o, qcar_vehicle_get(&d->vehicle, (qcar_param)p));
	}
	for (int v = 0; v < QCAR_SWEEP_VALUE_COUNT; v++) {
		*o++ = ',';
		o += batch_put_number(o, d->value[v]);
	}
	*o++ = ',';
	*o++ = d->feasible ? '1' : '0';
	*o++ = '\n';
	return (size_t)(o - buf);
}

int qcar_batch_front_candidate(const qcar_design *d, const qcar_sweep_value *objectives, int n)
{
	if (!d->feasible)
		return 0;
	for (int k = 0; k < n; k++)
		if (isnan(d->value[objectives[k]]))
			return 0;
	return 1;
}

int qcar_batch_objectives_parse(const char *list, qcar_sweep_value *out, const char **bad)
{
	int n = 0;
	*bad = "expected metric names separated by commas";
	if (!*list || list[strlen(list) - 1] == ',')
		return 0;
	/* Token by token, however long the list: a name too long for any
	 * metric is unknown, a name seen before is a repeat. */
	for (const char *tok = list; *tok;) {
		size_t len = strcspn(tok, ",");
		char name[32];
		qcar_sweep_value v;
		if (len == 0)
			return 0;
		if (len >= sizeof name) {
			*bad = "unknown metric";
			return 0;
		}
		memcpy(name, tok, len);
		name[len] = '\0';
		if (qcar_sweep_value_from_name(name, &v) != QCAR_OK) {
			*bad = "unknown metric";
			return 0;
		}
		for (int i = 0; i < n; i++)
			if (out[i] == v) {
				*bad = "a metric listed twice";
				return 0;
			}
		out[n++] = v;   /* distinct: at most QCAR_SWEEP_VALUE_COUNT */
		tok += len + (tok[len] == ',');
	}
	return n;
}
