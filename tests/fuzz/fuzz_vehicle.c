/* fuzz_vehicle.c - libFuzzer harness for the [vehicle] INI reader.  The
 * input is the file's content; it goes through io_vehicle_parse, the
 * routine behind qcar_vehicle_load, which must return a status (never crash,
 * never read out of bounds) and, on success, a vehicle that validates. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "io/io_private.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *buf = malloc(size + 1);
	if (!buf)
		return 0;
	memcpy(buf, data, size);
	buf[size] = '\0';
	qcar_vehicle v = qcar_vehicle_table1();
	qcar_error err;
	qcar_status st = io_vehicle_parse(buf, size, &v, &err);
	free(buf);
	if (st == QCAR_OK) {
		if (qcar_vehicle_validate(&v) != QCAR_OK)
			abort();   /* a file accepted must give a valid vehicle */
	} else {
		if (st != QCAR_EPARSE && st != QCAR_ENOMEM)
			abort();
		/* The message is one non-empty, terminated line. */
		size_t n = strnlen(err.message, sizeof err.message);
		if (n == 0 || n == sizeof err.message || err.line < 0)
			abort();
	}
	return 0;
}
