/* vehicle_file.c - the [vehicle] INI file, read with inih. */
#include "io/io_private.h"

#include <errno.h>
#include <ini.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

enum { KEY_M1, KEY_M2, KEY_K, KEY_C, KEY_KT, KEY_COUNT };

static const char *const key_names[KEY_COUNT] = { "m1", "m2", "k", "c", "kt" };

typedef struct reader {
	qcar_vehicle vehicle;
	int seen[KEY_COUNT];
	int failed;
	char message[sizeof ((qcar_error *)0)->message];
} reader;

static void fail(reader *r, const char *fmt, ...)
{
	if (r->failed)
		return;
	r->failed = 1;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(r->message, sizeof r->message, fmt, ap);
	va_end(ap);
}

static double *field(qcar_vehicle *v, int key)
{
	switch (key) {
	case KEY_M1: return &v->wheel_mass_kg;
	case KEY_M2: return &v->body_mass_kg;
	case KEY_K:  return &v->spring_n_m;
	case KEY_C:  return &v->damping_ns_m;
	default:     return &v->tire_n_m;
	}
}

/* inih calls this for each "name = value"; returning 0 makes ini_parse
 * report the current line as the first error. */
static int on_pair(void *user, const char *section, const char *name, const char *value)
{
	reader *r = user;
	if (r->failed)
		return 1;   /* keep the first error's line */
	if (strcmp(section, "vehicle") != 0) {
		fail(r, "key '%s' outside the [vehicle] section", name);
		return 0;
	}
	int key = -1;
	for (int i = 0; i < KEY_COUNT; i++)
		if (strcmp(name, key_names[i]) == 0)
			key = i;
	if (key < 0) {
		fail(r, "unknown key '%s' (expected m1, m2, k, c or kt)", name);
		return 0;
	}
	if (r->seen[key]) {
		fail(r, "duplicate key '%s'", name);
		return 0;
	}
	r->seen[key] = 1;
	double x;
	qcar_status st = qcar_number_parse(value, &x);
	if (st != QCAR_OK) {
		fail(r, "%s: %s: '%s'", name, qcar_strerror(st), value);
		return 0;
	}
	qcar_vehicle probe = r->vehicle;
	*field(&probe, key) = x;
	/* Range of this one parameter, judged on a vehicle whose other fields
	 * are known good, so that the status names this key. */
	qcar_vehicle good = qcar_vehicle_table1();
	*field(&good, key) = x;
	st = qcar_vehicle_validate(&good);
	if (st != QCAR_OK) {
		fail(r, "%s: %s, got '%s'", name, key == KEY_C ? "must be >= 0" : "must be > 0",
		     value);
		return 0;
	}
	r->vehicle = probe;
	return 1;
}

/* Checks what inih does not: NUL bytes, overlong lines, section names.
 * Returns the line of the first problem, 0 if none. */
static int prescan(const char *buf, size_t size, reader *r, int *has_vehicle)
{
	int line = 1;
	size_t start = 0;
	*has_vehicle = 0;
	for (size_t i = 0; i <= size; i++) {
		if (i < size && buf[i] == '\0') {
			fail(r, "NUL byte in the file");
			return line;
		}
		if (i < size && buf[i] != '\n')
			continue;
		size_t len = i - start;
		if (len > QCAR_INI_MAX_LINE) {
			fail(r, "line longer than %d bytes", QCAR_INI_MAX_LINE);
			return line;
		}
		const char *p = buf + start, *end = buf + i;
		if (line == 1 && len >= 3 && memcmp(p, "\xEF\xBB\xBF", 3) == 0)
			p += 3;
		while (p < end && (*p == ' ' || *p == '\t'))
			p++;
		if (p < end && *p == '[') {
			const char *q = end;
			while (q > p && (q[-1] == ' ' || q[-1] == '\t' || q[-1] == '\r'))
				q--;
			if (q - p == 9 && memcmp(p, "[vehicle]", 9) == 0) {
				*has_vehicle = 1;
			} else if (q[-1] == ']') {
				fail(r, "unknown section '%.*s' (expected [vehicle])", (int)(q - p), p);
				return line;
			} else {
				fail(r, "expected ']' to close the section name");
				return line;
			}
		}
		start = i + 1;
		line++;
	}
	return 0;
}

qcar_status io_vehicle_parse(const char *buf, size_t size, qcar_vehicle *vehicle,
                               qcar_error *err)
{
	qcar_error scratch;
	if (!err)
		err = &scratch;
	err->line = 0;
	err->field = NULL;
	err->message[0] = '\0';
	if (!buf || !vehicle || buf[size] != '\0')
		return QCAR_EINVAL;

	reader r;
	memset(&r, 0, sizeof r);
	r.vehicle = *vehicle;
	int has_vehicle;
	int line = prescan(buf, size, &r, &has_vehicle);
	if (!line && !has_vehicle) {
		fail(&r, "no [vehicle] section");
		line = 0;
		r.failed = 2;
	}
	if (!r.failed) {
		line = ini_parse_string(buf, on_pair, &r);
		if (line > 0 && !r.failed)
			fail(&r, "expected 'key = value', '[vehicle]' or a comment");
		else if (line < 0)
			fail(&r, "out of memory");
	}
	if (r.failed) {
		err->line = line < 0 ? 0 : line;
		snprintf(err->message, sizeof err->message, "%s", r.message);
		return line < 0 ? QCAR_ENOMEM : QCAR_EPARSE;
	}
	*vehicle = r.vehicle;
	return QCAR_OK;
}

qcar_status qcar_vehicle_load(const char *path, qcar_vehicle *vehicle, qcar_error *err)
{
	qcar_error scratch;
	if (!err)
		err = &scratch;
	err->line = 0;
	err->field = NULL;
	err->message[0] = '\0';
	if (!path || !vehicle)
		return QCAR_EINVAL;

	/* O_NONBLOCK: a FIFO or device named by mistake must not hang the
	 * open; it is refused below as not a regular file. */
	int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
	if (fd < 0) {
		snprintf(err->message, sizeof err->message, "cannot open: %s", strerror(errno));
		return QCAR_EFILE;
	}
	struct stat sb;
	if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
		close(fd);
		snprintf(err->message, sizeof err->message, "not a regular file");
		return QCAR_EFILE;
	}
	if (sb.st_size > QCAR_INI_MAX_SIZE) {
		close(fd);
		snprintf(err->message, sizeof err->message, "larger than %ld bytes", QCAR_INI_MAX_SIZE);
		return QCAR_EPARSE;
	}
	size_t size = (size_t)sb.st_size;
	char *buf = malloc(size + 1);
	if (!buf) {
		close(fd);
		return QCAR_ENOMEM;
	}
	/* Read to the end, whatever fstat said (a file may grow meanwhile). */
	size_t got = 0;
	int read_error = 0;
	for (;;) {
		ssize_t n = read(fd, buf + got, size - got);
		if (n < 0 && errno == EINTR)
			continue;
		if (n < 0) {
			read_error = errno;
			break;
		}
		if (n == 0)
			break;
		got += (size_t)n;
		if (got == size) {
			char extra;
			ssize_t more = read(fd, &extra, 1);
			if (more > 0)
				read_error = -1;   /* grew beyond the size checked */
			break;
		}
	}
	close(fd);
	if (read_error) {
		free(buf);
		if (read_error > 0)
			snprintf(err->message, sizeof err->message, "read error: %s",
			         strerror(read_error));
		else
			snprintf(err->message, sizeof err->message, "changed while being read");
		return QCAR_EFILE;
	}
	buf[got] = '\0';
	qcar_status st = io_vehicle_parse(buf, got, vehicle, err);
	free(buf);
	return st;
}
