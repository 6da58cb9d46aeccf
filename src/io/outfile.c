/* outfile.c - output files written whole or not at all (temporary + rename).
 *
 * Where the system allows it (Linux O_TMPFILE and /proc mounted) the data go
 * to an unnamed file in the target's directory, which commit links in:
 * directly under the target's name when there is no target yet, else under a
 * temporary name that is at once renamed over the target.  A process killed
 * while writing (SIGKILL cannot be caught) then leaves nothing behind; only a
 * kill between the link and the rename, two system calls apart, can leave a
 * (complete) temporary, which the next qcar_outfile_open of the same target
 * removes.  Elsewhere a named temporary .NAME.tmp.PID.SALT is created at
 * open. */
#define _GNU_SOURCE 1   /* O_TMPFILE, linkat's AT_SYMLINK_FOLLOW */
#include "io/io_private.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

struct qcar_outfile {
	FILE *stream;
	char *target;
	char *temp;     /* equals target when writing directly */
	int direct;
	int anonymous;  /* data in an unnamed O_TMPFILE file, not yet linked */
	size_t dirlen;  /* length of the directory part of target, with '/' */
	unsigned long salt;
};

static void outfile_free(qcar_outfile *of)
{
	if (!of)
		return;
	if (of->temp != of->target)
		free(of->temp);
	free(of->target);
	free(of);
}

/* Removes the temporaries .BASE.tmp.PID.* of target whose process is gone:
 * left by a process killed between linking its file and renaming it (or,
 * without O_TMPFILE, at any time while writing).  A process that exists, or
 * that belongs to another user (EPERM), keeps its file.  Errors are
 * ignored: this is housekeeping. */
static void remove_stale(const qcar_outfile *of)
{
	char dirname[4096];
	if (of->dirlen >= sizeof dirname)
		return;
	memcpy(dirname, of->target, of->dirlen);
	dirname[of->dirlen] = '\0';
	DIR *d = opendir(of->dirlen ? dirname : ".");
	if (!d)
		return;
	const char *base = of->target + of->dirlen;
	size_t blen = strlen(base);
	struct dirent *e;
	while ((e = readdir(d))) {
		const char *n = e->d_name;
		if (n[0] != '.' || strncmp(n + 1, base, blen) != 0 ||
		    strncmp(n + 1 + blen, ".tmp.", 5) != 0)
			continue;
		char *end;
		long pid = strtol(n + blen + 6, &end, 10);
		if (end == n + blen + 6 || *end != '.' || pid <= 0 || pid == (long)getpid())
			continue;
		if (kill((pid_t)pid, 0) == 0 || errno != ESRCH)
			continue;
		unlinkat(dirfd(d), n, 0);
	}
	closedir(d);
}

static void temp_name(qcar_outfile *of, unsigned long attempt)
{
	size_t cap = strlen(of->target) + 64;
	memcpy(of->temp, of->target, of->dirlen);
	snprintf(of->temp + of->dirlen, cap - of->dirlen, ".%s.tmp.%ld.%lx",
	         of->target + of->dirlen, (long)getpid(), of->salt + attempt);
}

qcar_status qcar_outfile_open(const char *path, qcar_outfile **out)
{
	if (!path || !*path || !out)
		return QCAR_EINVAL;
	*out = NULL;
	qcar_outfile *of = calloc(1, sizeof *of);
	if (!of)
		return QCAR_ENOMEM;
	size_t len = strlen(path);
	of->target = malloc(len + 1);
	if (!of->target) {
		outfile_free(of);
		return QCAR_ENOMEM;
	}
	memcpy(of->target, path, len + 1);

	struct stat sb;
	if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
		/* A device or pipe cannot be replaced by rename: write through. */
		if (S_ISDIR(sb.st_mode)) {
			outfile_free(of);
			return QCAR_EIO;
		}
		of->direct = 1;
		of->temp = of->target;
		of->stream = fopen(path, "w");
		if (!of->stream) {
			outfile_free(of);
			return QCAR_EIO;
		}
		*out = of;
		return QCAR_OK;
	}

	/* Temporary name in the same directory, dir/.base.tmp.PID.N, created
	 * exclusively with mode 0666 so the umask applies as for any new file
	 * (mkstemp would force 0600, and umask() cannot be read thread-safely). */
	const char *slash = strrchr(path, '/');
	of->dirlen = slash ? (size_t)(slash - path) + 1 : 0;
	size_t cap = len + 64;
	of->temp = malloc(cap);
	if (!of->temp) {
		outfile_free(of);
		return QCAR_ENOMEM;
	}
	struct timespec now;
	clock_gettime(CLOCK_REALTIME, &now);
	of->salt = (unsigned long)now.tv_nsec ^ (unsigned long)(uintptr_t)of;
	remove_stale(of);
	int fd = -1;
#ifdef O_TMPFILE
	if (access("/proc/self/fd", X_OK) == 0) {
		/* The directory name, "." for a bare file name. */
		memcpy(of->temp, path, of->dirlen);
		snprintf(of->temp + of->dirlen, cap - of->dirlen, "%s", of->dirlen ? "" : ".");
		fd = open(of->temp, O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
		of->anonymous = fd >= 0;
		/* EOPNOTSUPP, EISDIR, EINVAL: this file system cannot; fall back. */
	}
#endif
	for (int attempt = 0; attempt < 100 && fd < 0; attempt++) {
		temp_name(of, (unsigned long)attempt);
		fd = open(of->temp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
		if (fd < 0 && errno != EEXIST)
			break;
	}
	if (fd < 0 || !(of->stream = fdopen(fd, "w"))) {
		if (fd >= 0) {
			close(fd);
			if (!of->anonymous)
				unlink(of->temp);
		}
		outfile_free(of);
		return QCAR_EIO;
	}
	*out = of;
	return QCAR_OK;
}

/* Links the unnamed file under path; 0 on success, else -1 with errno. */
static int link_anonymous(qcar_outfile *of, const char *path)
{
	char proc[64];
	snprintf(proc, sizeof proc, "/proc/self/fd/%d", fileno(of->stream));
	return linkat(AT_FDCWD, proc, AT_FDCWD, path, AT_SYMLINK_FOLLOW);
}

/* Gives the unnamed file a temporary name beside the target. */
static int name_anonymous(qcar_outfile *of)
{
	for (unsigned long attempt = 0; attempt < 100; attempt++) {
		temp_name(of, attempt);
		if (link_anonymous(of, of->temp) == 0) {
			of->anonymous = 0;
			return 0;
		}
		if (errno != EEXIST)
			return -1;
	}
	return -1;
}

FILE *qcar_outfile_stream(qcar_outfile *of)
{
	return of ? of->stream : NULL;
}

const char *qcar_outfile_temp_path(qcar_outfile *of)
{
	if (!of)
		return NULL;
	/* Another program is to write the file by name: name it now. */
	if (of->anonymous && (fflush(of->stream) != 0 || name_anonymous(of) != 0))
		return NULL;
	return of->temp;
}

qcar_status qcar_outfile_commit(qcar_outfile *of)
{
	if (!of)
		return QCAR_EINVAL;
	int bad = ferror(of->stream);
	bad |= fflush(of->stream) != 0;
	int linked = 0;
	if (!bad && of->anonymous) {
		/* No target yet: link under its name, atomically and without a
		 * temporary name.  EEXIST: replace it by way of a temporary. */
		if (link_anonymous(of, of->target) == 0)
			linked = 1;
		else if (errno != EEXIST || name_anonymous(of) != 0)
			bad = 1;
	}
	bad |= fclose(of->stream) != 0;
	of->stream = NULL;
	if (linked && bad)
		unlink(of->target);   /* close failed after the link: undo it */
	if (!of->direct && !of->anonymous && !linked) {
		if (!bad)
			bad = rename(of->temp, of->target) != 0;
		if (bad)
			unlink(of->temp);
	}
	/* Still unnamed: the close discarded it. */
	outfile_free(of);
	return bad ? QCAR_EIO : QCAR_OK;
}

void qcar_outfile_abort(qcar_outfile *of)
{
	if (!of)
		return;
	if (of->stream)
		fclose(of->stream);
	if (!of->direct && !of->anonymous)
		unlink(of->temp);
	outfile_free(of);
}
