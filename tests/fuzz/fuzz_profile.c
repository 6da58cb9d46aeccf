/* fuzz_profile.c - libFuzzer harness for the road-profile reader.  The
 * input is the file's content, read through io_profile_parse (the routine
 * behind qcar_profile_read) from a memory stream, with a row limit of
 * 1000 so that the limit is reached too.  Properties: the reader returns
 * QCAR_OK, QCAR_EPARSE or QCAR_ENOMEM; an accepted profile has at least
 * two rows and at most the limit, finite samples, a finite dt > 0 and a
 * span of (n - 1) dt; a refused one is all zero, with one non-empty line
 * of message. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/io_private.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { MAX_ROWS = 1000 };

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	FILE *f = fmemopen(size ? (void *)data : (void *)"", size, "r");
	if (!f)
		return 0;
	qcar_profile p;
	qcar_error err;
	qcar_status st = io_profile_parse(f, MAX_ROWS, &p, &err);
	fclose(f);
	if (st == QCAR_OK) {
		if (p.n < 2 || p.n > MAX_ROWS || !p.q || !isfinite(p.dt_s) || !(p.dt_s > 0.0) ||
		    p.span_s != (double)(p.n - 1) * p.dt_s)
			abort();
		for (size_t i = 0; i < p.n; i++)
			if (!isfinite(p.q[i]))
				abort();
		qcar_profile_free(&p);
		return 0;
	}
	if (st != QCAR_EPARSE && st != QCAR_ENOMEM)
		abort();
	if (p.q || p.n || p.dt_s != 0.0 || p.span_s != 0.0)
		abort();
	size_t n = strnlen(err.message, sizeof err.message);
	if (n == 0 || n == sizeof err.message || memchr(err.message, '\n', n) || err.line < 0)
		abort();
	return 0;
}
