/* test_profile.c - road profiles read from CSV files: what is accepted
 * (headers, comments, blank lines, CRLF, the spacing tolerance), every
 * refusal with its line, and the limits on lines and rows. */
#include <criterion/criterion.h>

#include <sys/stat.h>

#include "io/io_private.h"
#include "testutil.h"

static char path[64];

static const char *write_file(const char *content, size_t len)
{
	snprintf(path, sizeof path, "/tmp/qcar-profile-XXXXXX");
	cr_assert_eq(tu_write_temp(path, content, len), 0);
	return path;
}

/* Reads content (len bytes, so that it may hold NULs) as a profile file. */
static qcar_status read_bytes(const char *content, size_t len, qcar_profile *p, qcar_error *err)
{
	write_file(content, len);
	qcar_status st = qcar_profile_read(path, p, err);
	unlink(path);
	return st;
}

static qcar_status read_text(const char *content, qcar_profile *p, qcar_error *err)
{
	return read_bytes(content, strlen(content), p, err);
}

/* content is refused with status st at line, and a message starting with what. */
static void expect_refused(const char *content, size_t len, qcar_status st, int line,
                           const char *what)
{
	qcar_profile p;
	qcar_error err;
	cr_expect_eq(read_bytes(content, len, &p, &err), st, "%s", what);
	cr_expect_eq(err.line, line, "%s: line %d", what, err.line);
	cr_expect(strncmp(err.message, what, strlen(what)) == 0, "want '%s', got '%s'", what,
	          err.message);
	cr_expect_null(err.field);
	cr_expect(p.q == NULL && p.n == 0 && p.dt_s == 0.0, "%s: profile not left empty", what);
}

#define REFUSED(text, st, line, what) expect_refused(text, sizeof text - 1, st, line, what)

Test(profile, reads_samples_spacing_and_span)
{
	qcar_profile p;
	qcar_error err;
	cr_assert_eq(read_text("t,q\n0,0\n0.25,0.1\n0.5,-0.2\n0.75,0\n", &p, &err), QCAR_OK,
	             "%s", err.message);
	cr_expect_eq(p.n, 4);
	cr_expect_eq(p.dt_s, 0.25);
	cr_expect_eq(p.span_s, 0.75);
	cr_expect_eq(p.q[1], 0.1);
	cr_expect_eq(p.q[2], -0.2);
	qcar_profile_free(&p);
	cr_expect(p.q == NULL && p.n == 0);
	qcar_profile_free(&p);   /* freed twice: a no-op */
	qcar_profile_free(NULL);
}

Test(profile, header_comments_blank_lines_and_crlf)
{
	qcar_profile p;
	qcar_error err;
	/* No header at all; comments and blank lines anywhere; CRLF. */
	cr_assert_eq(read_text("# a road\r\n0,1\r\n\r\n# half-way\r\n0.5,2\r\n1,3\r\n\r\n", &p, &err),
	             QCAR_OK, "%s", err.message);
	cr_expect_eq(p.n, 3);
	cr_expect_eq(p.q[2], 3.0);
	qcar_profile_free(&p);
	/* Any first line that is not two numbers is a header... */
	cr_assert_eq(read_text("time (s), height (m)\n0,0\n1,1\n", &p, &err), QCAR_OK);
	cr_expect_eq(p.n, 2);
	qcar_profile_free(&p);
	/* ... but only the first line of the file. */
	REFUSED("# comment first\nt,q\n0,0\n1,1\n", QCAR_EPARSE, 2,
	        "expected two numbers t,q, got 't,q'");
	/* Only a CR that ends a line is a line end: one inside a line (CR
	 * line ends, or a stray one) is refused, not cut off with what follows. */
	REFUSED("0,0\n0.5,1\r1,2\n1.5,3\n", QCAR_EPARSE, 2, "expected two numbers t,q");
	REFUSED("0,0\r0.5,1\r1,2\r", QCAR_EPARSE, 0, "needs at least two rows");
	/* A last line without its newline is read. */
	cr_assert_eq(read_text("0,0\n1,5", &p, &err), QCAR_OK);
	cr_expect_eq(p.q[1], 5.0);
	qcar_profile_free(&p);
}

Test(profile, spacing_tolerance_is_a_millionth_of_dt)
{
	/* dt = 0.5 is exact in binary: t = 1 + 0.4e-6 is within 1e-6 dt = 0.5e-6
	 * of 2 dt, t = 1 + 0.6e-6 is not. */
	qcar_profile p;
	qcar_error err;
	cr_assert_eq(read_text("0,0\n0.5,0\n1.0000004,1\n1.5,0\n", &p, &err), QCAR_OK, "%s",
	             err.message);
	cr_expect_eq(p.dt_s, 0.5);   /* the second time, not a fit */
	qcar_profile_free(&p);
	cr_assert_eq(read_text("0,0\n0.5,0\n0.9999996,1\n", &p, &err), QCAR_OK, "%s", err.message);
	qcar_profile_free(&p);
	REFUSED("0,0\n0.5,0\n1.0000006,1\n", QCAR_EPARSE, 3,
	        "times are not uniformly spaced: t = 1.0000006 where 1 was expected");
	REFUSED("t,q\n0,0\n0.1,0\n0.25,1\n", QCAR_EPARSE, 4, "times are not uniformly spaced");
}

Test(profile, every_line_error_names_its_line)
{
	REFUSED("t,q\n0,0\n0.001,nan\n", QCAR_EPARSE, 3, "expected two numbers t,q, got '0.001,nan'");
	REFUSED("t,q\n0,0\n0.001\n", QCAR_EPARSE, 3, "expected two numbers t,q, got '0.001'");
	REFUSED("t,q\n0,0\n0.001,1,2\n", QCAR_EPARSE, 3, "expected two numbers t,q, got '0.001,1,2'");
	REFUSED("t,q\n0,0\n0.001,1e400\n", QCAR_EPARSE, 3, "expected two numbers");
	REFUSED("t,q\n0,0\n0.001,1 5\n", QCAR_EPARSE, 3, "expected two numbers");   /* a blank inside */
	REFUSED("t,q\n0.5,0\n0.6,0\n", QCAR_EPARSE, 2, "first time must be 0, got '0.5,0'");
	REFUSED("0,0\n0,1\n", QCAR_EPARSE, 2, "times must increase, got '0,1'");
	REFUSED("0,0\n-1,1\n", QCAR_EPARSE, 2, "times must increase");
	REFUSED("t,q\n0,0\n0.001,0\0\n0.002,0.1\n", QCAR_EPARSE, 3, "NUL byte in the line");
	REFUSED("t,q\n0,0\n0.001,0\n0.002,0.1\0", QCAR_EPARSE, 4, "NUL byte in the line");
}

Test(profile, too_few_rows)
{
	REFUSED("", QCAR_EPARSE, 0, "needs at least two rows t,q");
	REFUSED("t,q\n", QCAR_EPARSE, 0, "needs at least two rows t,q");
	REFUSED("t,q\n0,0\n# only one\n\n", QCAR_EPARSE, 0, "needs at least two rows t,q");
}

Test(profile, line_limit_is_4096_bytes_without_the_line_end)
{
	enum { L = QCAR_PROFILE_MAX_LINE };
	static char text[2 * L + 64];
	/* "1," then zeros: a q of 0 written with L - 2 digits. */
	int n = snprintf(text, sizeof text, "0,0\n1,");
	memset(text + n, '0', L - 2);
	n += L - 2;
	n += snprintf(text + n, sizeof text - (size_t)n, "\n");
	qcar_profile p;
	qcar_error err;
	cr_assert_eq(read_bytes(text, (size_t)n, &p, &err), QCAR_OK, "%s", err.message);
	cr_expect_eq(p.n, 2);
	qcar_profile_free(&p);
	/* One byte more is refused, with or without a line end after it. */
	n = snprintf(text, sizeof text, "0,0\n1,");
	memset(text + n, '0', L - 1);
	n += L - 1;
	expect_refused(text, (size_t)n, QCAR_EPARSE, 2, "line longer than 4096 bytes");
	text[n++] = '\n';
	expect_refused(text, (size_t)n, QCAR_EPARSE, 2, "line longer than 4096 bytes");
}

Test(profile, row_limit)
{
	/* The limit itself needs 10^8 rows; the parser behind it takes any. */
	char text[] = "t,q\n0,0\n1,0\n2,0\n3,0\n";
	qcar_profile p;
	qcar_error err;
	FILE *f = fmemopen(text, strlen(text), "r");
	cr_assert_not_null(f);
	cr_expect_eq(io_profile_parse(f, 3, &p, &err), QCAR_EPARSE);
	cr_expect_eq(err.line, 5);
	cr_expect_str_eq(err.message, "more than 3 rows");
	fclose(f);
	f = fmemopen(text, strlen(text), "r");
	cr_assert_not_null(f);
	cr_expect_eq(io_profile_parse(f, 4, &p, &err), QCAR_OK, "%s", err.message);
	cr_expect_eq(p.n, 4);
	qcar_profile_free(&p);
	fclose(f);
	f = fmemopen(text, strlen(text), "r");
	cr_assert_not_null(f);
	cr_expect_eq(io_profile_parse(f, 100, &p, &err), QCAR_OK);
	qcar_profile_free(&p);
	rewind(f);
	cr_expect_eq(io_profile_parse(f, 1, &p, &err), QCAR_EPARSE);
	cr_expect_str_eq(err.message, "more than 1 rows");
	fclose(f);
	cr_expect_eq(QCAR_PROFILE_MAX_ROWS, 100000000L);
	cr_expect_eq(io_profile_parse(NULL, 3, &p, &err), QCAR_EINVAL);
}

Test(profile, files_that_cannot_be_read)
{
	qcar_profile p;
	qcar_error err;
	cr_expect_eq(qcar_profile_read("/nonexistent/qcar/road.csv", &p, &err), QCAR_EFILE);
	cr_expect_str_eq(err.message, "cannot open: No such file or directory");
	cr_expect_eq(err.line, 0);
	cr_expect_eq(qcar_profile_read("/tmp", &p, &err), QCAR_EFILE);
	cr_expect_str_eq(err.message, "not a regular file or pipe");
	cr_expect_eq(qcar_profile_read("/dev/null", &p, &err), QCAR_EFILE);
	cr_expect_str_eq(err.message, "not a regular file or pipe");
	/* A FIFO without a writer does not block the open: it reads as empty. */
	char fifo[64];
	snprintf(fifo, sizeof fifo, "/tmp/qcar-profile-fifo-%d", (int)getpid());
	cr_assert_eq(mkfifo(fifo, 0600), 0);
	cr_expect_eq(qcar_profile_read(fifo, &p, &err), QCAR_EPARSE);
	cr_expect_str_eq(err.message, "needs at least two rows t,q");
	unlink(fifo);
	/* A regular file whose read fails: /proc/self/mem at address 0. */
	struct stat sb;
	if (stat("/proc/self/mem", &sb) == 0 && S_ISREG(sb.st_mode)) {
		cr_expect_eq(qcar_profile_read("/proc/self/mem", &p, &err), QCAR_EFILE);
		cr_expect_str_eq(err.message, "read error");
	}
	cr_expect_eq(qcar_profile_read(NULL, &p, &err), QCAR_EINVAL);
	cr_expect_eq(qcar_profile_read("/tmp", NULL, &err), QCAR_EINVAL);
	/* err may be NULL. */
	cr_expect_eq(qcar_profile_read("/tmp", &p, NULL), QCAR_EFILE);
}

/* Reads content (len bytes) through a pipe, named as /dev/fd/N. */
static qcar_status read_pipe(const char *content, size_t len, qcar_profile *p, qcar_error *err)
{
	int fd[2];
	cr_assert_eq(pipe(fd), 0);
	cr_assert_eq(write(fd[1], content, len), (ssize_t)len);   /* fits the pipe's buffer */
	close(fd[1]);
	char name[32];
	snprintf(name, sizeof name, "/dev/fd/%d", fd[0]);
	qcar_status st = qcar_profile_read(name, p, err);
	close(fd[0]);
	return st;
}

Test(profile, blanks_around_the_numbers)
{
	qcar_profile p;
	qcar_error err;
	cr_assert_eq(read_text("t,q\n0,0\n0.002, 0.1\n0.004 ,\t0.25 \n", &p, &err), QCAR_OK,
	             "%s", err.message);
	cr_expect_eq(p.n, 3);
	cr_expect_eq(p.dt_s, 0.002);
	cr_expect_eq(p.q[1], 0.1);
	cr_expect_eq(p.q[2], 0.25);
	qcar_profile_free(&p);
	/* A blank inside a number is still no number. */
	REFUSED("0,0\n0.0 02,0.1\n", QCAR_EPARSE, 2, "expected two numbers t,q");
}

Test(profile, a_pipe_reads_as_the_file_does)
{
	static const char text[] = "t,q\n0,0\n0.001,0.1\n0.002,0.3\n";
	qcar_profile p;
	qcar_error err;
	cr_assert_eq(read_pipe(text, sizeof text - 1, &p, &err), QCAR_OK, "%s", err.message);
	cr_expect_eq(p.n, 3);
	cr_expect_eq(p.q[2], 0.3);
	qcar_profile_free(&p);
	/* Its errors keep their lines, NUL bytes included. */
	static const char bad[] = "t,q\n0,0\n0.001,0\0\n";
	cr_expect_eq(read_pipe(bad, sizeof bad - 1, &p, &err), QCAR_EPARSE);
	cr_expect_eq(err.line, 3);
	cr_expect_str_eq(err.message, "NUL byte in the line");
	static const char uneven[] = "0,0\n0.001,0\n0.003,0\n";
	cr_expect_eq(read_pipe(uneven, sizeof uneven - 1, &p, &err), QCAR_EPARSE);
	cr_expect_eq(err.line, 3);
}
