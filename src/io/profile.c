/* profile.c - road profiles: CSV rows t,q sampled uniformly from t = 0. */
#include "io/io_private.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The message quotes the line limit as written here. */
_Static_assert(QCAR_PROFILE_MAX_LINE == 4096, "the message says 4096 bytes");

/* Room for one more row in t and q (both of *cap doubles). */
static int grow(double **t, double **q, size_t *cap)
{
	size_t n = *cap ? 2 * *cap : 1024;
	double *nt = realloc(*t, n * sizeof *nt);
	if (!nt)
		return 0;
	*t = nt;
	double *nq = realloc(*q, n * sizeof *nq);
	if (!nq)
		return 0;
	*q = nq;
	*cap = n;
	return 1;
}

/* n as "10^k" when it is a power of ten, else in digits. */
static void count_text(size_t n, char *buf, size_t size)
{
	int k = 0;
	size_t p = 1;
	while (p < n && p <= (size_t)-1 / 10) {
		p *= 10;
		k++;
	}
	if (p == n && k > 1)
		snprintf(buf, size, "10^%d", k);
	else
		snprintf(buf, size, "%zu", n);
}

/* One line of f, without its newline, into line (size bytes, NUL
 * terminated): 1, or 0 at the end of the input.  *nul is set when the
 * line holds a NUL byte, *longer when it has more than size - 1 bytes
 * (the rest is not read).  Byte by byte, so that a pipe is read as a
 * file is, NUL bytes included. */
static int read_line(FILE *f, char *line, size_t size, int *nul, int *longer)
{
	size_t n = 0;
	int c = EOF;
	*nul = *longer = 0;
	while ((c = getc(f)) != EOF && c != '\n') {
		if (c == '\0')
			*nul = 1;
		if (n + 1 >= size) {
			*longer = 1;
			break;
		}
		line[n++] = (char)c;
	}
	line[n] = '\0';
	return c != EOF || n > 0 || *nul || *longer;
}

/* text without its leading and trailing blanks (spaces, tabs), in place. */
static char *trim(char *text)
{
	while (*text == ' ' || *text == '\t')
		text++;
	size_t n = strlen(text);
	while (n > 0 && (text[n - 1] == ' ' || text[n - 1] == '\t'))
		text[--n] = '\0';
	return text;
}

/* The rows of f into t and q (*n of them); QCAR_OK or the first error. */
static qcar_status read_rows(FILE *f, size_t max_rows, double **t, double **q, size_t *n,
                             qcar_error *err)
{
	char line[QCAR_PROFILE_MAX_LINE + 1], copy[QCAR_PROFILE_MAX_LINE + 1];
	size_t cap = 0;
	long lineno = 0;
	int nul, longer;
	while (read_line(f, line, sizeof line, &nul, &longer)) {
		lineno++;
		if (nul)
			return core_error_line(err, QCAR_EPARSE, lineno, "NUL byte in the line");
		if (longer)
			return core_error_line(err, QCAR_EPARSE, lineno, "line longer than 4096 bytes");
		/* The CR of a CRLF line end; a CR anywhere else is the line's, and
		 * refused with it (a file with CR line ends would otherwise lose
		 * every row after the first CR of a line). */
		size_t len = strlen(line);
		if (len > 0 && line[len - 1] == '\r')
			line[--len] = '\0';
		if (!line[0] || line[0] == '#')
			continue;
		/* Blanks around either number are allowed ("0.002, 0.1"). */
		memcpy(copy, line, len + 1);
		char *comma = strchr(copy, ',');
		double tv, qv;
		int ok = comma && !strchr(comma + 1, ',');
		if (ok) {
			*comma = '\0';
			ok = qcar_number_parse(trim(copy), &tv) == QCAR_OK &&
			     qcar_number_parse(trim(comma + 1), &qv) == QCAR_OK;
		}
		if (!ok) {
			if (*n == 0 && lineno == 1)
				continue;   /* a header */
			return core_error_line(err, QCAR_EPARSE, lineno, "expected two numbers t,q, got '%s'", line);
		}
		if (*n >= max_rows) {
			char limit[32];
			count_text(max_rows, limit, sizeof limit);
			return core_error_line(err, QCAR_EPARSE, lineno, "more than %s rows", limit);
		}
		if (*n == cap && !grow(t, q, &cap))
			return core_error_line(err, QCAR_ENOMEM, 0, "out of memory");
		/* Times from 0 with the spacing of the first two. */
		const double h = *n >= 2 ? (*t)[1] : 0.0;
		if (*n == 0 && tv != 0.0)
			return core_error_line(err, QCAR_EPARSE, lineno, "first time must be 0, got '%s'", line);
		if (*n == 1 && !(tv > 0.0))
			return core_error_line(err, QCAR_EPARSE, lineno, "times must increase, got '%s'", line);
		if (*n >= 2 && fabs(tv - (double)*n * h) > QCAR_PROFILE_SPACING_TOL * h)
			return core_error_line(err, QCAR_EPARSE, lineno,
					       "times are not uniformly spaced: t = %.10g where %.10g was expected",
					       tv, (double)*n * h);
		(*t)[*n] = tv;
		(*q)[*n] = qv;
		(*n)++;
	}
	if (ferror(f))
		return core_error_line(err, QCAR_EFILE, 0, "read error");
	if (*n < 2)
		return core_error_line(err, QCAR_EPARSE, 0, "needs at least two rows t,q");
	return QCAR_OK;
}

qcar_status qcar_profile_read(const char *path, qcar_profile *profile, qcar_error *err)
{
	core_error_clear(err);
	if (profile)
		memset(profile, 0, sizeof *profile);
	if (!path || !profile)
		return QCAR_EINVAL;
	/* "-" is standard input, whatever it is.  A name is opened without
	 * blocking, so that a FIFO without a writer cannot hang the open (it
	 * then reads as empty); a regular file, a pipe or a socket is read,
	 * devices and directories are refused (as for the vehicle file). */
	const int from_stdin = strcmp(path, "-") == 0;
	int fd = from_stdin ? STDIN_FILENO : open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
	if (fd < 0)
		return core_error_line(err, QCAR_EFILE, 0, "cannot open: %s", strerror(errno));
	struct stat sb;
	int ok = fstat(fd, &sb) == 0;
	const int regular = ok && S_ISREG(sb.st_mode);
	const int stream = ok && (S_ISFIFO(sb.st_mode) || S_ISSOCK(sb.st_mode) ||
	                          (from_stdin && !S_ISDIR(sb.st_mode)));
	if (!regular && !stream) {
		if (!from_stdin)
			close(fd);
		return core_error_line(err, QCAR_EFILE, 0, "not a regular file or pipe");
	}
	if (!from_stdin && !regular) {
		int flags = fcntl(fd, F_GETFL);
		if (flags >= 0)
			fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
	}
	FILE *f = from_stdin ? stdin : fdopen(fd, "r");
	if (!f) {
		int e = errno;
		close(fd);
		return core_error_line(err, QCAR_EFILE, 0, "cannot open: %s", strerror(e));
	}
	qcar_status st = io_profile_parse(f, (size_t)QCAR_PROFILE_MAX_ROWS, profile, err);
	if (!from_stdin)
		fclose(f);
	return st;
}

qcar_status io_profile_parse(FILE *f, size_t max_rows, qcar_profile *profile, qcar_error *err)
{
	core_error_clear(err);
	if (profile)
		memset(profile, 0, sizeof *profile);
	if (!f || !profile)
		return QCAR_EINVAL;
	double *t = NULL, *q = NULL;
	size_t n = 0;
	qcar_status st = read_rows(f, max_rows, &t, &q, &n, err);
	if (st == QCAR_OK) {
		profile->q = q;
		profile->n = n;
		profile->dt_s = t[1];
		profile->span_s = (double)(n - 1) * t[1];
	} else {
		free(q);
	}
	free(t);
	return st;
}

void qcar_profile_free(qcar_profile *profile)
{
	if (!profile)
		return;
	free(profile->q);
	memset(profile, 0, sizeof *profile);
}
