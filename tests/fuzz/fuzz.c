/* fuzz.c: the harnesses' temporary input file and text copies (see fuzz.h). The file is
 * a memfd opened by its /proc/self/fd/N path where Linux has them: ten times the
 * executions per second of a file in /tmp on a disk. */
#include <config.h>

#include "fuzz.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

static char fuzz_path[64];
static int fuzz_fd = -1;

static int fuzz_is_memfd;

static void fuzz_cleanup(void)
{
	if (fuzz_fd >= 0) {
		close(fuzz_fd);
		if (!fuzz_is_memfd)
			unlink(fuzz_path);
	}
}

/* A memfd and its path, or -1. */
static int open_memfd(void)
{
#ifdef MFD_CLOEXEC
	int fd = memfd_create("apogee-fuzz", MFD_CLOEXEC);

	if (fd >= 0) {
		snprintf(fuzz_path, sizeof fuzz_path, "/proc/self/fd/%d", fd);
		if (access(fuzz_path, R_OK) == 0)
			return fd;
		close(fd);
	}
#endif
	return -1;
}

const char *ap_fuzz_file(const uint8_t *data, size_t size, const char *suffix)
{
	size_t done = 0;

	if (fuzz_fd < 0 && (fuzz_fd = open_memfd()) >= 0) {
		fuzz_is_memfd = 1;
		atexit(fuzz_cleanup);
	}
	if (fuzz_fd < 0) {
		const char *tmp = getenv("TMPDIR");

		snprintf(fuzz_path, sizeof fuzz_path, "%s/apogee-fuzz-XXXXXX%s",
		         tmp && *tmp && strlen(tmp) < 32 ? tmp : "/tmp", suffix);
		fuzz_fd = mkstemps(fuzz_path, (int)strlen(suffix));
		if (fuzz_fd < 0) {
			perror(fuzz_path);
			abort();
		}
		atexit(fuzz_cleanup);
	}
	if (ftruncate(fuzz_fd, 0) != 0)
		abort();
	while (done < size) {
		ssize_t n = pwrite(fuzz_fd, data + done, size - done, (off_t)done);

		if (n <= 0)
			abort();
		done += (size_t)n;
	}
	return fuzz_path;
}

char *ap_fuzz_text(const uint8_t *data, size_t size)
{
	char *s = malloc(size + 1);

	if (!s)
		abort();
	memcpy(s, data, size);
	s[size] = '\0';
	return s;
}
