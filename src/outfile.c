/* outfile.c - output files written whole or not at all (temporary + rename). */
#include "internal.h"

#include <errno.h>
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
	size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
	size_t cap = len + 64;
	of->temp = malloc(cap);
	if (!of->temp) {
		outfile_free(of);
		return QCAR_ENOMEM;
	}
	struct timespec now;
	clock_gettime(CLOCK_REALTIME, &now);
	unsigned long salt = (unsigned long)now.tv_nsec ^ (unsigned long)(uintptr_t)of;
	int fd = -1;
	for (int attempt = 0; attempt < 100 && fd < 0; attempt++) {
		memcpy(of->temp, path, dirlen);
		snprintf(of->temp + dirlen, cap - dirlen, ".%s.tmp.%ld.%lx", path + dirlen,
		         (long)getpid(), salt + (unsigned long)attempt);
		fd = open(of->temp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
		if (fd < 0 && errno != EEXIST)
			break;
	}
	if (fd < 0 || !(of->stream = fdopen(fd, "w"))) {
		if (fd >= 0) {
			close(fd);
			unlink(of->temp);
		}
		outfile_free(of);
		return QCAR_EIO;
	}
	*out = of;
	return QCAR_OK;
}

FILE *qcar_outfile_stream(qcar_outfile *of)
{
	return of ? of->stream : NULL;
}

const char *qcar_outfile_temp_path(const qcar_outfile *of)
{
	return of ? of->temp : NULL;
}

qcar_status qcar_outfile_commit(qcar_outfile *of)
{
	if (!of)
		return QCAR_EINVAL;
	int bad = ferror(of->stream);
	bad |= fflush(of->stream) != 0;
	bad |= fclose(of->stream) != 0;
	of->stream = NULL;
	if (!of->direct) {
		if (!bad)
			bad = rename(of->temp, of->target) != 0;
		if (bad)
			unlink(of->temp);
	}
	outfile_free(of);
	return bad ? QCAR_EIO : QCAR_OK;
}

void qcar_outfile_abort(qcar_outfile *of)
{
	if (!of)
		return;
	if (of->stream)
		fclose(of->stream);
	if (!of->direct)
		unlink(of->temp);
	outfile_free(of);
}
