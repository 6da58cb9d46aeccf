/* scan.c - a shard's CSV read back line by line and judged: the header,
 * the rows (fields, index order, the shard's bounds) and the trailer that
 * says which shard of which sweep the file holds.  The caller reads the
 * file; the messages are those of `qcar merge` (doc/shards.md). */
#include "core/core_private.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int qcar_batch_row_field(const char *row, int k, const char **start, size_t *len)
{
	const char *p = row;
	for (int i = 0; i < k; i++) {
		p = strchr(p, ',');
		if (!p)
			return 0;
		p++;
	}
	*start = p;
	*len = strcspn(p, ",\n");
	return 1;
}

/* The name of column k of the header, into buf. */
static const char *column_name(int k, char *buf, size_t cap)
{
	const char *start;
	size_t len;
	if (!qcar_batch_row_field(qcar_batch_header(), k, &start, &len))
		len = 0;
	snprintf(buf, cap, "%.*s", (int)len, len ? start : "?");
	return buf;
}

/* Columns of a row: the index, the parameters, the values (the RMS ones
 * from QCAR_SWEEP_BODY_ACC on, which may be inf), feasible. */
enum { FIRST_PARAM = 1, FIRST_VALUE = 1 + QCAR_PARAM_COUNT };

/* field (n bytes, NUL-terminated) as a finite number: 0, or -1 if it is
 * none.  Whether it is written as qcar sweep writes it is judged after.
 * strtod straight, at a fifth of qcar_number_parse's cost (which keeps
 * the floating-point environment as it was): with no "e+" among at most
 * 63 characters the value cannot overflow, so no trap can fire; the rest
 * go through qcar_number_parse. */
static int read_number(const char *field, size_t n, double *x)
{
	if (strstr(field, "e+") || strstr(field, "E+"))
		return qcar_number_parse(field, x) == QCAR_OK ? 0 : -1;
	/* strtod would take "nan", "inf", hexadecimal and blanks: the text
	 * begins with a digit, or a sign, point and digit. */
	const char *p = field + (*field == '-' || *field == '+');
	if (*p == '.')
		p++;
	if (*p < '0' || *p > '9')
		return -1;
	char *end;
	*x = strtod(field, &end);
	return end == field + n && isfinite(*x) ? 0 : -1;
}

/* What is wrong with field k (text, n bytes) of a row, as qcar sweep
 * writes it, into why (cap bytes); 0 when nothing. */
static int bad_field(int k, const char *text, size_t n, char *why, size_t cap)
{
	char name[32], field[64], canonical[QCAR_NUMBER_FORMAT_MAX];
	if (n >= sizeof field) {
		column_name(k, name, sizeof name);
		snprintf(why, cap, "%s: expected a number as qcar sweep writes it, got '%.*s'", name,
		         (int)n, text);
		return 1;
	}
	memcpy(field, text, n);
	field[n] = '\0';
	const int param = k < FIRST_VALUE;
	const int rms = k >= FIRST_VALUE + QCAR_SWEEP_BODY_ACC;
	if (n == 0) {
		if (!param)
			return 0;   /* a value the design does not have (a mode not oscillatory) */
		snprintf(why, cap, "%s: empty, a parameter of the design",
		         column_name(k, name, sizeof name));
		return 1;
	}
	if (rms && strcmp(field, "inf") == 0)
		return 0;       /* C = 0: no finite stationary response */
	double x;
	if (read_number(field, n, &x) != 0) {
		snprintf(why, cap, "%s: expected a number as qcar sweep writes it%s, got '%s'",
		         column_name(k, name, sizeof name), rms ? " (or inf)" : "", field);
		return 1;
	}
	if (param && qcar_param_check((qcar_param)(k - FIRST_PARAM), x) != QCAR_OK) {
		snprintf(why, cap, "%s: must be %s, got '%s'", column_name(k, name, sizeof name),
		         qcar_param_describe((qcar_param)(k - FIRST_PARAM))->bound_text, field);
		return 1;
	}
	if (!param && !(x >= 0)) {
		snprintf(why, cap, "%s: must be >= 0, got '%s'", column_name(k, name, sizeof name),
		         field);
		return 1;
	}
	qcar_number_format(x + 0.0, canonical);
	if (strcmp(canonical, field) != 0) {
		snprintf(why, cap, "%s: '%s' is not as qcar sweep writes it ('%s', the shortest "
		         "form)", column_name(k, name, sizeof name), field, canonical);
		return 1;
	}
	return 0;
}

/* The characters numbers have: digits, ".eE+-" and those of "inf". */
static const unsigned char number_char[256] = {
	['0'] = 1, ['1'] = 1, ['2'] = 1, ['3'] = 1, ['4'] = 1, ['5'] = 1, ['6'] = 1, ['7'] = 1,
	['8'] = 1, ['9'] = 1, ['.'] = 1, ['e'] = 1, ['E'] = 1, ['+'] = 1, ['-'] = 1, ['i'] = 1,
	['n'] = 1, ['f'] = 1, ['a'] = 1,
};

/* The index a row starts with, its digits line .. *digits_end, into *v;
 * 1 with why (cap bytes) when it is not a whole number or passes
 * UINT64_MAX, else 0. */
static int bad_index(const char *line, const char **digits_end, uint64_t *v, char *why,
                     size_t cap)
{
	const char *p = line;
	uint64_t x = 0;
	if (*p < '0' || *p > '9') {
		snprintf(why, cap, "not a row: the index is not a whole number");
		return 1;
	}
	for (; *p >= '0' && *p <= '9'; p++) {
		if (x > (UINT64_MAX - 9) / 10) {
			snprintf(why, cap, "index out of range");
			return 1;
		}
		x = x * 10 + (uint64_t)(*p - '0');
	}
	*digits_end = p;
	*v = x;
	return 0;
}

/* 1 with why when the index's digits line .. digits_end have a leading
 * zero, which qcar sweep never writes. */
static int leading_zero(const char *line, const char *digits_end, char *why, size_t cap)
{
	if (line[0] == '0' && digits_end - line > 1) {
		snprintf(why, cap, "index '%.*s' is not as qcar sweep writes it (a leading zero)",
		         (int)(digits_end - line), line);
		return 1;
	}
	return 0;
}

/* What is wrong with a row (len bytes, its newline included), into why
 * (cap bytes); 0 when nothing, its index then into *index.  The fields
 * one by one only with fields (a file read again is judged by its
 * checksum against the first reading). */
static int bad_row(const char *line, size_t len, int fields, uint64_t *index, char *why,
                   size_t cap)
{
	const char *p;
	uint64_t v;
	if (bad_index(line, &p, &v, why, cap))
		return 1;
	int commas = 0;
	for (const char *q = p; q < line + len - 1; q++) {
		if (*q == ',') {
			commas++;
		} else if (!number_char[(unsigned char)*q]) {
			snprintf(why, cap, "not a row: a character no number has");
			return 1;
		}
	}
	if (*p != ',' || commas != QCAR_BATCH_COLUMNS - 1) {
		snprintf(why, cap, "not a row: expected %d fields", QCAR_BATCH_COLUMNS);
		return 1;
	}
	if (leading_zero(line, p, why, cap))
		return 1;
	const char *last = line + len - 2;   /* before the newline */
	if (last[-1] != ',' || (*last != '0' && *last != '1')) {
		snprintf(why, cap, "not a row: feasible is not 0 or 1");
		return 1;
	}
	const char *f = p + 1;
	for (int k = 1; fields && k < QCAR_BATCH_COLUMNS - 1; k++) {
		size_t n = strcspn(f, ",");
		if (bad_field(k, f, n, why, cap))
			return 1;
		f += n + 1;
	}
	*index = v;
	return 0;
}

/* ---- a ride model's rows ---- */

/* The fields of a header line of a ride model's sweep: "index", names
 * (words of letters, digits, '-', '_', '.'), ending "feasible,route";
 * 0 when it is none. */
static int ride_header_columns(const char *line)
{
	static const char word[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_.";
	if (strncmp(line, "index,", 6) != 0)
		return 0;
	const size_t len = strlen(line);
	if (len < 21 || strcmp(line + len - 15, ",feasible,route") != 0)
		return 0;
	int n = 1;
	for (const char *p = line + 6;; n++) {
		size_t k = strspn(p, word);
		if (k == 0)
			return 0;
		p += k;
		if (*p == '\0')
			return n + 1;
		if (*p != ',')
			return 0;
		p++;
	}
}

int qcar_shard_header_kind(const char *line)
{
	if (!line)
		return 0;
	if (strcmp(line, qcar_batch_header()) == 0)
		return 1;
	return ride_header_columns(line) ? 2 : 0;
}

/* What is wrong with a ride model's row (len bytes, newline included) of
 * columns fields, into why; 0 when nothing, its index into *index. */
static int bad_ride_row(const char *line, size_t len, int columns, int fields, uint64_t *index,
                        char *why, size_t cap)
{
	const char *p, *end = line + len - 1;
	uint64_t v;
	if (bad_index(line, &p, &v, why, cap))
		return 1;
	int commas = 0;
	for (const char *q = p; q < end; q++)
		commas += *q == ',';
	if (*p != ',' || commas != columns - 1) {
		snprintf(why, cap, "not a row: expected %d fields", columns);
		return 1;
	}
	if (leading_zero(line, p, why, cap))
		return 1;
	const char *route = end;
	while (route[-1] != ',')
		route--;
	const size_t nr = (size_t)(end - route);
	if (!(nr == 0 || (nr == 8 && memcmp(route, "lyapunov", 8) == 0) ||
	      (nr == 10 && memcmp(route, "quadrature", 10) == 0))) {
		snprintf(why, cap, "not a row: route is not lyapunov, quadrature or empty");
		return 1;
	}
	const char *feasible = route - 2;
	if (feasible[-1] != ',' || (*feasible != '0' && *feasible != '1')) {
		snprintf(why, cap, "not a row: feasible is not 0 or 1");
		return 1;
	}
	const char *f = p + 1;
	for (int k = 1; fields && k < columns - 2; k++) {
		const size_t n = strcspn(f, ",");
		char field[64], canonical[QCAR_NUMBER_FORMAT_MAX];
		double x;
		if (n >= sizeof field || (memcpy(field, f, n), field[n] = '\0',
		                          n && strcmp(field, "inf") != 0 && read_number(field, n, &x) != 0)) {
			snprintf(why, cap, "field %d: expected a number as qcar sweep writes it (or inf, or "
			         "empty), got '%.*s'", k + 1, (int)(n < 64 ? n : 64), f);
			return 1;
		}
		if (n && strcmp(field, "inf") != 0) {
			qcar_number_format(x + 0.0, canonical);
			if (strcmp(canonical, field) != 0) {
				snprintf(why, cap, "field %d: '%s' is not as qcar sweep writes it ('%s', the "
				         "shortest form)", k + 1, field, canonical);
				return 1;
			}
		}
		f += n + 1;
	}
	*index = v;
	return 0;
}

static qcar_status at(const qcar_shard_scan *s, qcar_error *err, const char *fmt,
                      const char *what)
{
	return core_error_line(err, QCAR_EPARSE, (long)s->lines, fmt, what);
}

void qcar_shard_scan_init(qcar_shard_scan *s, int check_fields)
{
	memset(s, 0, sizeof *s);
	s->check_fields = check_fields;
	s->checksum = QCAR_FNV1A_OFFSET;
}

qcar_status qcar_shard_scan_line(qcar_shard_scan *s, char *line, size_t len, const char **row,
                                 size_t *row_len, uint64_t *index, qcar_error *err)
{
	if (!s || !line || !row || !row_len || !index)
		return core_error_set(err, QCAR_EINVAL, "merge", "bad arguments");
	core_error_clear(err);
	*row = NULL;
	*row_len = 0;
	s->lines++;
	if (memchr(line, '\0', len))
		return at(s, err, "%s", "a NUL byte: not a CSV file");
	if (len == 0 || line[len - 1] != '\n')
		return at(s, err, "%s", "last line cut off (no newline): a torn file?");
	/* What a tool of another system may have added, as INI and profile
	 * files accept it: a CRLF line end (the rows go on with LF, as qcar
	 * writes them) and a UTF-8 byte-order mark at the start. */
	if (len >= 2 && line[len - 2] == '\r') {
		line[len - 2] = '\n';
		len--;
	}
	if (s->lines == 1 && len >= 3 && memcmp(line, "\xEF\xBB\xBF", 3) == 0) {
		line += 3;
		len -= 3;
	}
	if (memchr(line, '\r', len - 1))
		return at(s, err, "%s", "a carriage return inside the line (only a CRLF line end is "
		          "accepted)");
	if (len >= 3 && memcmp(line, "\xEF\xBB\xBF", 3) == 0)   /* files joined by cat */
		return at(s, err, "%s", "a UTF-8 byte-order mark after the start of the file");
	if (s->lines == 1) {
		line[len - 1] = '\0';
		if (s->header && strcmp(line, s->header) != 0)
			return strcmp(s->header, qcar_batch_header()) == 0
			       ? at(s, err, "header differs from qcar sweep's '%s'", qcar_batch_header())
			       : at(s, err, "header differs from the first file's '%.300s'", s->header);
		s->columns = QCAR_BATCH_COLUMNS;
		if (strcmp(line, qcar_batch_header()) == 0)
			return QCAR_OK;
		if (!(s->columns = ride_header_columns(line)))
			return at(s, err, "header differs from qcar sweep's '%s'", qcar_batch_header());
		s->ride = 1;
		return QCAR_OK;
	}
	if (s->have_trailer)
		return at(s, err, "%s", "a line after the shard trailer");
	if (line[0] == '#') {
		line[len - 1] = '\0';
		if (!qcar_shard_trailer_parse(line, &s->trailer))
			return at(s, err, "not a shard trailer: '%.120s'", line);
		s->have_trailer = 1;
		return QCAR_OK;
	}
	uint64_t v;
	char why[200];
	if (s->ride ? bad_ride_row(line, len, s->columns, s->check_fields, &v, why, sizeof why)
	            : bad_row(line, len, s->check_fields, &v, why, sizeof why))
		return at(s, err, "%s", why);
	qcar_batch_fnv1a(&s->checksum, line, len);
	if (s->rows && v <= s->last) {
		char num[24];
		snprintf(num, sizeof num, "%llu", (unsigned long long)v);
		return at(s, err, v == s->last ? "index %s repeats" : "index %s out of order", num);
	}
	if (s->rows && v > s->last + 1 && !s->gap_line) {
		s->gap_line = s->lines;
		s->gap_from = s->last + 1;
		s->gap_to = v - 1;
	}
	if (!s->rows)
		s->first = v;
	s->last = v;
	s->rows++;
	*row = line;
	*row_len = len;
	*index = v;
	return QCAR_OK;
}

const char *qcar_shard_designs_text(char *buf, size_t cap, uint64_t i0, uint64_t i1)
{
	if (i1 <= i0)
		snprintf(buf, cap, "no designs");
	else
		snprintf(buf, cap, "designs %llu to %llu", (unsigned long long)i0,
		         (unsigned long long)i1 - 1);
	return buf;
}

qcar_status qcar_shard_scan_end(qcar_shard_scan *s, qcar_error *err)
{
	if (!s)
		return core_error_set(err, QCAR_EINVAL, "merge", "bad arguments");
	core_error_clear(err);
	if (s->lines == 0)
		return core_error_line(err, QCAR_EPARSE, 0, "empty file");
	if (!s->have_trailer)
		return core_error_line(err, QCAR_EPARSE, 0, "no shard trailer at the end (written by "
		                       "qcar sweep --shard, and complete?)");
	const qcar_shard_trailer *t = &s->trailer;
	if (qcar_shard_bounds(t->total, t->i, t->n, &s->i0, &s->i1) != QCAR_OK)
		return core_error_line(err, QCAR_EPARSE, 0, "bad shard trailer");
	char designs[64];
	if (s->rows && (s->first < s->i0 || s->last >= s->i1))
		return core_error_line(err, QCAR_EPARSE, 0, "index %llu outside shard %llu/%llu (%s)",
		                       (unsigned long long)(s->first < s->i0 ? s->first : s->last),
		                       (unsigned long long)t->i, (unsigned long long)t->n,
		                       qcar_shard_designs_text(designs, sizeof designs, s->i0, s->i1));
	/* Rows missing or out of place are named as such; only rows that
	 * look whole are judged by the checksum. */
	if (t->pareto || s->rows == s->i1 - s->i0) {
		if (t->has_checksum && t->checksum != s->checksum)
			return core_error_line(err, QCAR_EPARSE, 0, "the rows do not match the trailer's "
			                       "checksum (%016llx, the rows give %016llx): an edited or "
			                       "damaged file", (unsigned long long)t->checksum,
			                       (unsigned long long)s->checksum);
		return QCAR_OK;
	}
	uint64_t from = s->rows ? s->last + 1 : s->i0, to = s->i1 - 1;
	long line = 0;
	if (s->gap_line) {
		from = s->gap_from;
		to = s->gap_to;
		line = (long)s->gap_line;
	} else if (s->rows && s->first > s->i0) {
		from = s->i0;
		to = s->first - 1;
	}
	return core_error_line(err, QCAR_EPARSE, line, "designs %llu to %llu missing",
	                       (unsigned long long)from, (unsigned long long)to);
}

double qcar_batch_row_number(const char *row, int k)
{
	const char *s;
	size_t n;
	if (!row || !qcar_batch_row_field(row, k, &s, &n) || n == 0)
		return NAN;
	return n == 3 && memcmp(s, "inf", 3) == 0 ? INFINITY : strtod(s, NULL);
}

void qcar_batch_row_read(const char *row, size_t len, uint64_t index, qcar_design *d)
{
	memset(d, 0, sizeof *d);
	d->index = index;
	for (int v = 0; v < QCAR_SWEEP_VALUE_COUNT; v++) {
		const char *s;
		size_t n;
		qcar_batch_row_field(row, 1 + QCAR_PARAM_COUNT + v, &s, &n);
		d->value[v] = n ? strtod(s, NULL) : NAN;
	}
	d->feasible = row[len - 2] == '1';
}
