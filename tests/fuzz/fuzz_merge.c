/* fuzz_merge.c - libFuzzer harness for `qcar merge`, the reader of shard
 * CSVs written on other machines.  The input is a shard file's content:
 * written to a scratch file, it is merged as it is (cmd_merge, the
 * command's own code, output to /dev/null) and with --pareto, and beside
 * itself as a second shard.  Property: the command returns CLI_OK,
 * CLI_USAGE or CLI_RUNTIME; the sanitizers watch every byte it reads. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

static char path[] = "/tmp/qcar-fuzz-merge-XXXXXX";

static void remove_path(void)
{
	unlink(path);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
	(void)argc; (void)argv;
	int fd = mkstemp(path);
	if (fd < 0)
		abort();
	close(fd);
	atexit(remove_path);
	/* The merged CSV goes to stdout: keep the fuzzer's own output readable. */
	if (!freopen("/dev/null", "w", stdout))
		abort();
	return 0;
}

static void merge(char **argv)
{
	int argc = 0;
	while (argv[argc])
		argc++;
	cli_error_reset();
	int rc = cmd_merge(argc, argv);
	if (rc != CLI_OK && rc != CLI_USAGE && rc != CLI_RUNTIME)
		abort();
	cli_error_reset();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	FILE *f = fopen(path, "wb");
	if (!f)
		abort();
	if (fwrite(data, 1, size, f) != size || fclose(f) != 0)
		abort();
	merge((char *[]){ "merge", path, NULL });
	merge((char *[]){ "merge", "--pareto", path, NULL });
	merge((char *[]){ "merge", path, path, NULL });
	return 0;
}
