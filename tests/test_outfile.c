/* test_outfile.c - whole-or-nothing output files. */
#include <criterion/criterion.h>
#include <dirent.h>
#include <sys/stat.h>

#include "testutil.h"
#include "qcar.h"

static char dir[64];

static void setup(void)
{
	snprintf(dir, sizeof dir, "/tmp/qcar-outfile-XXXXXX");
	cr_assert_not_null(mkdtemp(dir));
}

static int entries(void)
{
	DIR *d = opendir(dir);
	int n = 0;
	struct dirent *e;
	while ((e = readdir(d)))
		n += e->d_name[0] != '.' || (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."));
	closedir(d);
	return n;
}

static void teardown(void)
{
	char cmd[128];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	cr_assert_eq(system(cmd), 0);
}

TestSuite(outfile, .init = setup, .fini = teardown);

Test(outfile, commit_replaces_the_target_whole)
{
	char target[128];
	snprintf(target, sizeof target, "%s/data.csv", dir);
	FILE *f = fopen(target, "w");
	fputs("old\n", f);
	fclose(f);
	qcar_outfile *of;
	cr_assert_eq(qcar_outfile_open(target, &of), QCAR_OK);
	fputs("new content\n", qcar_outfile_stream(of));
	size_t len;
	char *mid = tu_slurp(target, &len);
	cr_assert_str_eq(mid, "old\n", "target changed before commit");
	free(mid);
	/* The temporary sits beside the target; on Linux it has no name until
	 * the commit (O_TMPFILE), elsewhere it is .data.csv.tmp.*. */
	cr_assert(entries() == 1 || entries() == 2, "at most the target and one temporary");
	cr_assert_eq(qcar_outfile_commit(of), QCAR_OK);
	char *now = tu_slurp(target, &len);
	cr_assert_str_eq(now, "new content\n");
	free(now);
	cr_assert_eq(entries(), 1, "no temporary left");
	struct stat sb;
	stat(target, &sb);
	mode_t mask = umask(0);
	umask(mask);
	cr_assert_eq(sb.st_mode & 0777, 0666 & ~mask);
}

Test(outfile, abort_leaves_the_old_file)
{
	char target[128];
	snprintf(target, sizeof target, "%s/data.csv", dir);
	qcar_outfile *of;
	cr_assert_eq(qcar_outfile_open(target, &of), QCAR_OK);
	fputs("partial", qcar_outfile_stream(of));
	qcar_outfile_abort(of);
	cr_assert_eq(access(target, F_OK), -1, "aborted file exists");
	cr_assert_eq(entries(), 0);
	qcar_outfile_abort(NULL);
}

Test(outfile, write_errors_are_reported)
{
	qcar_outfile *of;
	cr_assert_eq(qcar_outfile_open("/dev/full", &of), QCAR_OK);
	cr_assert_str_eq(qcar_outfile_temp_path(of), "/dev/full", "devices are written directly");
	fputs("x\n", qcar_outfile_stream(of));
	cr_assert_eq(qcar_outfile_commit(of), QCAR_EIO);
	cr_assert_eq(qcar_outfile_open("/nonexistent-dir/x.csv", &of), QCAR_EIO);
	cr_assert_eq(qcar_outfile_open(dir, &of), QCAR_EIO, "a directory is not a target");
	cr_assert_eq(qcar_outfile_open("", &of), QCAR_EINVAL);
	cr_assert_eq(qcar_outfile_open(NULL, &of), QCAR_EINVAL);
	cr_assert_eq(qcar_outfile_commit(NULL), QCAR_EINVAL);
}

/* A failed open says why in errno, for the message "cannot create output
 * file: REASON". */
Test(outfile, open_failures_set_errno)
{
	qcar_outfile *of;
	char path[256];
	errno = 0;
	cr_assert_eq(qcar_outfile_open("/nonexistent-dir/x.csv", &of), QCAR_EIO);
	cr_expect_eq(errno, ENOENT, "errno %d", errno);
	errno = 0;
	cr_assert_eq(qcar_outfile_open(dir, &of), QCAR_EIO);
	cr_expect_eq(errno, EISDIR, "errno %d", errno);
	snprintf(path, sizeof path, "%s/file", dir);
	FILE *f = fopen(path, "w");
	fclose(f);
	snprintf(path, sizeof path, "%s/file/x.csv", dir);
	errno = 0;
	cr_assert_eq(qcar_outfile_open(path, &of), QCAR_EIO);
	cr_expect_eq(errno, ENOTDIR, "errno %d", errno);

	/* A directory without write permission (root would ignore it: the
	 * attempt runs as user nobody then). */
	chmod(dir, 0755);
	char ro[160];
	snprintf(ro, sizeof ro, "%s/ro", dir);
	cr_assert_eq(mkdir(ro, 0555), 0);
	snprintf(path, sizeof path, "%s/x.csv", ro);
	pid_t pid = fork();
	if (pid == 0) {
		if (getuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0))
			_exit(2);
		errno = 0;
		qcar_status st = qcar_outfile_open(path, &of);
		_exit(st == QCAR_EIO && errno == EACCES ? 0 : 1);
	}
	int ws;
	waitpid(pid, &ws, 0);
	cr_expect(WIFEXITED(ws) && WEXITSTATUS(ws) == 0, "no EACCES for a read-only directory");
}
