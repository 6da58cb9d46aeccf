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

typedef struct reader {
	qcar_vehicle vehicle;
	int seen[QCAR_PARAM_COUNT];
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

/* "m1, m2, k, c or kt": the keys of the parameter table. */
static void expected_keys(char *buf, size_t cap)
{
	size_t n = 0;
	buf[0] = '\0';
	for (int p = 0; p < QCAR_PARAM_COUNT && n < cap; p++) {
		const char *sep = p == 0 ? "" : p + 1 < QCAR_PARAM_COUNT ? ", " : " or ";
		int w = snprintf(buf + n, cap - n, "%s%s", sep,
		                 qcar_param_describe((qcar_param)p)->ini_key);
		if (w < 0)
			break;
		n += (size_t)w;
	}
}

static const qcar_param_info *param_of_key(const char *key)
{
	for (int p = 0; p < QCAR_PARAM_COUNT; p++) {
		const qcar_param_info *info = qcar_param_describe((qcar_param)p);
		if (strcmp(key, info->ini_key) == 0)
			return info;
	}
	return NULL;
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
	const qcar_param_info *param = param_of_key(name);
	if (!param) {
		char keys[128];
		expected_keys(keys, sizeof keys);
		fail(r, "unknown key '%s' (expected %s)", name, keys);
		return 0;
	}
	if (r->seen[param->id]) {
		fail(r, "duplicate key '%s'", name);
		return 0;
	}
	r->seen[param->id] = 1;
	double x;
	qcar_status st = qcar_number_parse(value, &x);
	if (st != QCAR_OK) {
		fail(r, "%s: %s: '%s'", name, qcar_strerror(st), value);
		return 0;
	}
	if (qcar_param_check(param->id, x) != QCAR_OK) {
		fail(r, "%s: must be %s, got '%s'", name, param->bound_text, value);
		return 0;
	}
	qcar_vehicle_set(&r->vehicle, param->id, x);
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
