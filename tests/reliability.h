/* reliability.h - helpers for the reliability tests: looking at a
 * directory and a file's content and time stamp (running qcar with options,
 * rl_run, is in testutil.h). */
#ifndef QCAR_RELIABILITY_H
#define QCAR_RELIABILITY_H

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testutil.h"

/* Number of entries in dir other than . and .., and the first one whose
 * name starts with prefix (into found, if not NULL). */
static inline int rl_entries(const char *dir, const char *prefix, char *found, size_t cap)
{
	DIR *d = opendir(dir);
	if (!d)
		return -1;
	int n = 0;
	struct dirent *e;
	if (found && cap)
		found[0] = '\0';
	while ((e = readdir(d))) {
		if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
			continue;
		if (!prefix || strncmp(e->d_name, prefix, strlen(prefix)) == 0) {
			n++;
			if (found && cap && !found[0])
				snprintf(found, cap, "%s", e->d_name);
		}
	}
	closedir(d);
	return n;
}

/* Writes content (len bytes) to path; 0 on success. */
static inline int rl_write(const char *path, const char *content, size_t len)
{
	FILE *f = fopen(path, "wb");
	if (!f)
		return -1;
	size_t put = fwrite(content, 1, len, f);
	return (fclose(f) != 0 || put != len) ? -1 : 0;
}

/* A pre-existing output target: known content, time stamp in the past. */
#define RL_OLD_CONTENT "old content, must survive\n"
static const struct timespec rl_old_time[2] = { { 1000000000, 123456789 },
	                                            { 1000000000, 123456789 } };

static inline int rl_make_target(const char *path)
{
	if (rl_write(path, RL_OLD_CONTENT, strlen(RL_OLD_CONTENT)) != 0)
		return -1;
	return utimensat(AT_FDCWD, path, rl_old_time, 0);
}

/* 1 if the target still holds the old content with the old mtime. */
static inline int rl_target_intact(const char *path)
{
	struct stat sb;
	if (stat(path, &sb) != 0)
		return 0;
	if (sb.st_mtim.tv_sec != rl_old_time[1].tv_sec ||
	    sb.st_mtim.tv_nsec != rl_old_time[1].tv_nsec)
		return 0;
	size_t len;
	char *s = tu_slurp(path, &len);
	int same = s && len == strlen(RL_OLD_CONTENT) && memcmp(s, RL_OLD_CONTENT, len) == 0;
	free(s);
	return same;
}

static inline void rl_rmtree(const char *dir)
{
	char cmd[512];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	if (system(cmd) != 0)
		fprintf(stderr, "cannot remove %s\n", dir);
}

#endif
