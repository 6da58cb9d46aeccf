/* reliability.h - helpers for the reliability tests: running build/qcar
 * with a chosen environment, stdout target and user, and looking at a
 * directory and a file's content and time stamp. */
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

#define RL_SHIM QCAR_BUILD_DIR "/tests/libfailshim.so"

typedef struct rl_opts {
	const char *const *env;   /* extra NAME=VALUE entries, NULL-terminated, or NULL */
	const char *out_path;     /* stdout goes there (NULL: captured) */
	int as_nobody;            /* run as uid/gid 65534 (only when root) */
	int preload_shim;         /* LD_PRELOAD the failure-injection shim */
	const char *cwd;          /* run in this directory (NULL: the current one) */
} rl_opts;

/* Like tu_run, with options.  argv[0] is ignored, the list NULL-terminated. */
static inline run_result rl_run(const char *const *argv, const rl_opts *o)
{
	run_result r = { -1, NULL, NULL, 0, 0 };
	char out[] = "/tmp/qcar-rl-out-XXXXXX", err[] = "/tmp/qcar-rl-err-XXXXXX";
	int fo = mkstemp(out), fe = mkstemp(err);
	if (fo < 0 || fe < 0)
		return r;
	const char *args[256];
	args[0] = QCAR_BIN;
	int n = 1;
	for (; argv[n] && n < 255; n++)
		args[n] = argv[n];
	args[n] = NULL;
	char preload[4096], bin[4096], cwd[2048];
	if (!getcwd(cwd, sizeof cwd))
		cwd[0] = '\0';
	snprintf(preload, sizeof preload, "%s/%s", cwd, RL_SHIM);
	snprintf(bin, sizeof bin, "%s/%s", cwd, QCAR_BIN);
	/* User nobody may not reach the build tree (a checkout under a 0700
	 * directory): it runs a copy in a directory of its own. */
	char copy_dir[] = "/tmp/qcar-rl-bin-XXXXXX";
	int made_dir = 0, copied = 0;
	if (o && o->as_nobody && getuid() == 0 && mkdtemp(copy_dir)) {
		made_dir = 1;
		char dst[64];
		snprintf(dst, sizeof dst, "%s/qcar", copy_dir);
		size_t len;
		char *image = tu_slurp(bin, &len);
		int fd = image ? open(dst, O_WRONLY | O_CREAT | O_TRUNC, 0755) : -1;
		if (fd >= 0 && write(fd, image, len) == (ssize_t)len && close(fd) == 0 &&
		    chmod(copy_dir, 0755) == 0) {
			snprintf(bin, sizeof bin, "%s", dst);
			copied = 1;
		} else if (fd >= 0) {
			close(fd);
		}
		free(image);
	}
	fflush(NULL);
	pid_t pid = fork();
	if (pid == 0) {
		int in = open("/dev/null", O_RDONLY);
		dup2(in, 0);
		if (o && o->out_path) {
			int fd = open(o->out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
			if (fd < 0)
				_exit(120);
			dup2(fd, 1);
		} else {
			dup2(fo, 1);
		}
		dup2(fe, 2);
		if (o && o->env)
			for (const char *const *e = o->env; *e; e++) {
				char name[128];
				const char *eq = strchr(*e, '=');
				if (!eq || (size_t)(eq - *e) >= sizeof name)
					_exit(123);
				memcpy(name, *e, (size_t)(eq - *e));
				name[eq - *e] = '\0';
				setenv(name, eq + 1, 1);
			}
		if (o && o->preload_shim)
			setenv("LD_PRELOAD", preload, 1);
		if (o && o->as_nobody && getuid() == 0) {
			if (setgid(65534) != 0 || setuid(65534) != 0)
				_exit(121);
		}
		if (o && o->cwd && chdir(o->cwd) != 0)
			_exit(124);
		execv(bin, (char *const *)args);
		_exit(122);
	}
	if (pid > 0) {
		int ws;
		while (waitpid(pid, &ws, 0) < 0 && errno == EINTR)
			;
		r.status = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
	}
	if (copied)
		unlink(bin);
	if (made_dir)
		rmdir(copy_dir);
	close(fo);
	close(fe);
	r.out = tu_slurp(out, &r.out_len);
	r.err = tu_slurp(err, &r.err_len);
	unlink(out);
	unlink(err);
	return r;
}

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
