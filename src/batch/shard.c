/* shard.c - what ties a shard to its sweep: the hash of the sweep and the
 * trailer line that carries it with the checksum of the shard's rows. */
#include "batch/batch_private.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>

void qcar_batch_fnv1a(uint64_t *h, const void *p, size_t n)
{
	uint64_t x = *h;
	for (const unsigned char *q = p, *end = q + n; q < end; q++) {
		x ^= *q;
		x *= UINT64_C(0x100000001b3);
	}
	*h = x;
}

uint64_t qcar_batch_hash(const qcar_sweep *sweep, const qcar_sweep_value *objectives,
                         int n_objectives)
{
	static const char *const kind[] = { "fixed", "lin", "log", "list" };
	const qcar_space *space = &sweep->space;
	uint64_t h = QCAR_FNV1A_OFFSET;
	char buf[64];
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		const qcar_range *r = &space->range[p];
		snprintf(buf, sizeof buf, "%s=%s:", qcar_param_name((qcar_param)p), kind[r->kind]);
		batch_fnv(&h, buf);
		if (r->kind == QCAR_RANGE_LIST) {
			for (uint64_t j = 0; j < r->n; j++)
				batch_fnv_number(&h, r->list[j]);
		} else {
			batch_fnv_number(&h, r->lo);
			batch_fnv_number(&h, r->hi);
			if (!space->random_n) {   /* --random ignores N */
				snprintf(buf, sizeof buf, "n%llu;", (unsigned long long)r->n);
				batch_fnv(&h, buf);
			}
		}
	}
	snprintf(buf, sizeof buf, "random=%llu;seed=%llu;road=",
	         (unsigned long long)space->random_n,
	         space->random_n ? (unsigned long long)space->seed : 0ull);
	batch_fnv(&h, buf);
	batch_fnv_number(&h, sweep->road.gd0_m3);
	batch_fnv_number(&h, sweep->road.speed_m_s);
	for (int v = 0; v < QCAR_SWEEP_VALUE_COUNT; v++)
		if (sweep->max[v] != INFINITY) {
			snprintf(buf, sizeof buf, "max %s=", qcar_sweep_value_name((qcar_sweep_value)v));
			batch_fnv(&h, buf);
			batch_fnv_number(&h, sweep->max[v]);
		}
	batch_fnv(&h, "objectives=");
	for (int k = 0; k < n_objectives; k++) {
		batch_fnv(&h, qcar_sweep_value_name(objectives[k]));
		batch_fnv(&h, ",");
	}
	return h;
}

size_t qcar_shard_trailer_format(const qcar_shard_trailer *t, char *buf)
{
	/* At most 13 + 3 x 20 + 50 + 2 x 16 characters before the list, and
	 * the list is of distinct names of at most 16 characters. */
	int n = snprintf(buf, QCAR_SHARD_TRAILER_MAX, "# qcar shard %" PRIu64 "/%" PRIu64 " of %"
	                 PRIu64 " designs, sweep %016" PRIx64 ", checksum %016" PRIx64, t->i, t->n,
	                 t->total, t->hash, t->checksum);
	size_t len = (size_t)n;
	if (t->pareto && t->objective_names[0]) {
		len += (size_t)snprintf(buf + len, QCAR_SHARD_TRAILER_MAX - len, ", pareto %s",
		                        t->objective_names);
	} else if (t->pareto) {
		len += (size_t)snprintf(buf + len, QCAR_SHARD_TRAILER_MAX - len, ", pareto ");
		for (int k = 0; k < t->n_objectives; k++)
			len += (size_t)snprintf(buf + len, QCAR_SHARD_TRAILER_MAX - len, "%s%s",
			                        k ? "," : "", qcar_sweep_value_name(t->objectives[k]));
	}
	len += (size_t)snprintf(buf + len, QCAR_SHARD_TRAILER_MAX - len, "\n");
	return len;
}

/* Digits at *p as a uint64_t, advancing *p; 0 when there are none or
 * they overflow. */
static int get_integer(const char **p, uint64_t *out)
{
	const char *s = *p;
	uint64_t v = 0;
	if (*s < '0' || *s > '9')
		return 0;
	for (; *s >= '0' && *s <= '9'; s++) {
		if (v > (UINT64_MAX - 9) / 10)
			return 0;
		v = v * 10 + (uint64_t)(*s - '0');
	}
	*p = s;
	*out = v;
	return 1;
}

/* The literal text lit at *p, advancing *p. */
static int get_literal(const char **p, const char *lit)
{
	size_t n = strlen(lit);
	if (strncmp(*p, lit, n) != 0)
		return 0;
	*p += n;
	return 1;
}

/* 16 lower-case hexadecimal digits at *p, advancing *p. */
static int get_hex(const char **p, uint64_t *out)
{
	uint64_t v = 0;
	const char *s = *p;
	for (int k = 0; k < 16; k++, s++) {
		int d = *s >= '0' && *s <= '9' ? *s - '0' : *s >= 'a' && *s <= 'f' ? *s - 'a' + 10 : -1;
		if (d < 0)
			return 0;
		v = v << 4 | (uint64_t)d;
	}
	*p = s;
	*out = v;
	return 1;
}

/* A list of at most QCAR_PARETO_MAX_OBJECTIVES distinct names (words of
 * letters, digits, '-', '_', '.') separated by commas: their count, else 0. */
static int name_list(const char *s)
{
	int n = 0;
	const char *tok[QCAR_PARETO_MAX_OBJECTIVES];
	size_t len[QCAR_PARETO_MAX_OBJECTIVES];
	for (;;) {
		size_t k = strspn(s, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_.");
		if (k == 0 || n == QCAR_PARETO_MAX_OBJECTIVES)
			return 0;
		for (int i = 0; i < n; i++)
			if (len[i] == k && memcmp(tok[i], s, k) == 0)
				return 0;
		tok[n] = s;
		len[n++] = k;
		if (s[k] == '\0')
			return n;
		if (s[k] != ',')
			return 0;
		s += k + 1;
	}
}

int qcar_shard_trailer_parse(const char *line, qcar_shard_trailer *t)
{
	const char *p = line;
	memset(t, 0, sizeof *t);
	if (!get_literal(&p, "# qcar shard ") || !get_integer(&p, &t->i) || !get_literal(&p, "/") ||
	    !get_integer(&p, &t->n) || !get_literal(&p, " of ") || !get_integer(&p, &t->total) ||
	    !get_literal(&p, " designs, sweep "))
		return 0;
	if (!get_hex(&p, &t->hash))
		return 0;
	if (get_literal(&p, ", checksum ")) {
		if (!get_hex(&p, &t->checksum))
			return 0;
		t->has_checksum = 1;
	}
	if (get_literal(&p, ", pareto ")) {
		const char *bad;
		t->pareto = 1;
		if (strlen(p) >= sizeof t->objective_names)
			return 0;
		t->n_objectives = qcar_batch_objectives_parse(p, t->objectives, &bad);
		if (!t->n_objectives && !(t->n_objectives = name_list(p)))
			return 0;
		memcpy(t->objective_names, p, strlen(p) + 1);
		p += strlen(p);
	}
	return *p == '\0' && t->n >= 1 && t->i < t->n;
}
