/* space.c - the design space: how many designs, design i's vehicle (the
 * mixed-radix Cartesian product or the counter-based random draw), and
 * shards of the index range. */
#include "sweep/sweep_private.h"

#include <math.h>

/* The draws are SplitMix64's k-th outputs (core_splitmix_output): a
 * function of (seed, k) alone, what a counter-based draw needs
 * (doc/theory-sweep.md). */

static qcar_status space_valid(const qcar_space *space)
{
	for (int p = 0; p < QCAR_PARAM_COUNT; p++)
		if (sweep_range_valid(&space->range[p]) != QCAR_OK)
			return QCAR_EINVAL;
	return QCAR_OK;
}

qcar_status qcar_space_count(const qcar_space *space, uint64_t *count)
{
	if (!space || !count || space_valid(space) != QCAR_OK)
		return QCAR_EINVAL;
	if (space->random_n) {
		if (space->random_n > QCAR_SPACE_MAX_DESIGNS)
			return QCAR_ERANGE;
		*count = space->random_n;
		return QCAR_OK;
	}
	uint64_t n = 1;
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		/* n <= 2^63 and range n >= 1 before each step: the test cannot
		 * overflow, and a product beyond 2^63 stops the loop. */
		const uint64_t r = space->range[p].n;
		if (r > QCAR_SPACE_MAX_DESIGNS / n)
			return QCAR_ERANGE;
		n *= r;
	}
	*count = n;
	return QCAR_OK;
}

/* Parameter p of random design i: u in [0, 1) from the top 53 bits of the
 * hash, which the double holds exactly; a list's entry j = floor(h n /
 * 2^64), the high word of the 128-bit product (bias at most n / 2^64). */
double sweep_random_value(const qcar_range *r, uint64_t stream, uint64_t i)
{
	const uint64_t h = core_splitmix_output(stream, i + 1);
	switch (r->kind) {
	case QCAR_RANGE_FIXED:
		return r->lo;
	case QCAR_RANGE_LIST: {
		__extension__ const unsigned __int128 wide = (unsigned __int128)h * r->n;
		return r->list[(uint64_t)(wide >> 64)];
	}
	case QCAR_RANGE_LINEAR:
	case QCAR_RANGE_LOG:
		break;
	}
	return sweep_range_at(r, (double)(h >> 11) * 0x1p-53);
}

qcar_status qcar_space_design(const qcar_space *space, uint64_t index, qcar_vehicle *out)
{
	uint64_t count;
	if (!out || qcar_space_count(space, &count) != QCAR_OK || index >= count)
		return QCAR_EINVAL;
	qcar_vehicle v;
	if (space->random_n) {
		for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
			const uint64_t stream = core_splitmix_output(space->seed, (uint64_t)p + 1);
			qcar_vehicle_set(&v, (qcar_param)p, sweep_random_value(&space->range[p], stream, index));
		}
	} else {
		/* Mixed radix, kt the lowest digit: the parameters in reverse. */
		uint64_t rest = index;
		for (int p = QCAR_PARAM_COUNT - 1; p >= 0; p--) {
			const qcar_range *r = &space->range[p];
			qcar_vehicle_set(&v, (qcar_param)p, qcar_range_value(r, rest % r->n));
			rest /= r->n;
		}
	}
	*out = v;
	return QCAR_OK;
}

qcar_status qcar_shard_bounds(uint64_t total, uint64_t i, uint64_t n, uint64_t *i0, uint64_t *i1)
{
	if (!i0 || !i1 || n == 0 || i >= n)
		return QCAR_EINVAL;
	/* i total < 2^128: exact in 128 bits, and the quotient <= total. */
	__extension__ typedef unsigned __int128 u128;
	*i0 = (uint64_t)((u128)i * total / n);
	*i1 = (uint64_t)((u128)(i + 1) * total / n);
	return QCAR_OK;
}
