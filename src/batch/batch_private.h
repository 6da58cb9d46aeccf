/* batch_private.h - what the files of src/batch/ share, never installed:
 * a job the engine runs, whatever its rows are (the quarter car's
 * qcar_design, a ride model's qcar_ride_design), and the pieces of a
 * row's text and of a sweep's hash. */
#ifndef BATCH_PRIVATE_H
#define BATCH_PRIVATE_H

#include "core/core_private.h"

#include <string.h>

/* What the engine of run.c needs of a sweep: its rows' storage, per-thread
 * workspaces, the evaluation of a block, the text of a row (at most
 * row_max bytes), and the sink that receives a block. */
typedef struct batch_job {
	const void *sweep;
	size_t row_max;
	void *(*rows_alloc)(const void *sweep, size_t n);
	void (*rows_free)(void *rows);
	void *(*ws_alloc)(const void *sweep);
	void (*ws_free)(void *ws);
	qcar_status (*eval)(const void *sweep, uint64_t i0, uint64_t i1, void *rows, void *ws,
	                    qcar_sweep_check *check, qcar_error *err);
	size_t (*format)(const void *sweep, const void *rows, size_t i, char *buf);
	qcar_status (*sink)(const void *sink_ctx, const void *rows, size_t n, const char *text,
	                    size_t len);
	const void *sink_ctx;   /* what the sink needs: the caller's options */
	int has_sink;
} batch_job;

/* The run of qcar_batch_run and qcar_batch_ride_run: designs [i0, i1) in
 * threads, progress as their options say.  run.c. */
qcar_status batch_run(const batch_job *job, uint64_t i0, uint64_t i1, long threads,
                      int want_text, qcar_batch_progress progress, long progress_ms, void *ctx,
                      qcar_sweep_check *check, qcar_error *err);

/* The text of a row (row.c, ride.c): the decimal digits of v at o,
 * returns their count; x by qcar_number_format at o (a zero of either
 * sign as "0", +INFINITY as "inf"), nothing for NaN, returns the bytes. */
static inline size_t batch_put_integer(char *o, uint64_t v)
{
	char tmp[24];
	size_t n = 0;
	do {
		tmp[n++] = (char)('0' + v % 10);
		v /= 10;
	} while (v);
	for (size_t k = 0; k < n; k++)
		o[k] = tmp[n - 1 - k];
	return n;
}

static inline size_t batch_put_number(char *o, double x)
{
	if (isnan(x))
		return 0;
	return (size_t)qcar_number_format(x + 0.0, o);
}

/* The hash of a sweep (shard.c, ride.c): text s into *h by
 * qcar_batch_fnv1a; x by qcar_number_format, then a ';'. */
static inline void batch_fnv(uint64_t *h, const char *s)
{
	qcar_batch_fnv1a(h, s, strlen(s));
}

static inline void batch_fnv_number(uint64_t *h, double x)
{
	char buf[QCAR_NUMBER_FORMAT_MAX];
	qcar_number_format(x, buf);
	batch_fnv(h, buf);
	batch_fnv(h, ";");
}

#endif
