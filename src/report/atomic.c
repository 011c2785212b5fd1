/* atomic.c: temporary-file-and-rename writes (see atomic.h). */
#include <config.h>

#include "atomic.h"
#include "report_io.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_LINKS 40 /* as the kernel's ELOOP limit */

/* If 'path' names a descriptor of this process ("-", /dev/stdout, /dev/fd/N,
 * /proc/self/fd/N), return it; else -1. Such a path is written through the descriptor:
 * reopening it would truncate or replace what the descriptor's owner holds open. */
static int descriptor_name(const char *path)
{
	char self[64];
	const char *num = NULL;
	char *end;
	long fd;

	if (strcmp(path, "-") == 0 || strcmp(path, "/dev/stdout") == 0)
		return 1;
	if (strcmp(path, "/dev/stderr") == 0)
		return 2;
	snprintf(self, sizeof self, "/proc/%ld/fd/", (long)getpid());
	if (strncmp(path, "/dev/fd/", 8) == 0)
		num = path + 8;
	else if (strncmp(path, "/proc/self/fd/", 14) == 0)
		num = path + 14;
	else if (strncmp(path, self, strlen(self)) == 0)
		num = path + strlen(self);
	if (!num || !*num)
		return -1;
	errno = 0;
	fd = strtol(num, &end, 10);
	return *end || errno || fd < 0 || fd > INT_MAX ? -1 : (int)fd;
}

/* Follow 'path' to its end; 'fd' gets a descriptor named on the way, or -1. */
static enum ap_status resolve(const char *path, char *out, size_t size, int *fd, struct ap_diag *diag)
{
	char link[4096], next[8200];
	struct stat st;
	const char *slash;
	ssize_t n;
	int hops;

	*fd = -1;
	if (strlen(path) >= size)
		return ap_diag_set(diag, AP_EIO, "%s: path too long", path);
	snprintf(out, size, "%s", path);
	for (hops = 0;; hops++) {
		if ((*fd = descriptor_name(out)) >= 0 || lstat(out, &st) != 0 || !S_ISLNK(st.st_mode))
			return AP_OK; /* a missing file is created where the last link points */
		if (hops == MAX_LINKS)
			return ap_diag_set(diag, AP_EIO, "%s: %s", path, strerror(ELOOP));
		if ((n = readlink(out, link, sizeof link - 1)) < 0)
			return ap_diag_set(diag, AP_EIO, "%s: %s", path, strerror(errno));
		link[n] = '\0';
		slash = strrchr(out, '/');
		if (link[0] == '/' || !slash)
			snprintf(next, sizeof next, "%s", link);
		else /* relative to the folder of the link */
			snprintf(next, sizeof next, "%.*s/%s", (int)(slash - out), out, link);
		if (strlen(next) >= size)
			return ap_diag_set(diag, AP_EIO, "%s: path too long", path);
		snprintf(out, size, "%s", next);
	}
}

enum ap_status ap_atomic_resolve(const char *path, char *out, size_t size, struct ap_diag *diag)
{
	int fd;

	return resolve(path, out, size, &fd, diag);
}

/* 'name' is PREFIX.tmp-PID-XXXXXX: return PID, else 0. */
static long temp_owner(const char *name, const char *prefix)
{
	size_t len = strlen(prefix);
	char *end;
	long pid;

	if (strncmp(name, prefix, len) != 0 || strncmp(name + len, ".tmp-", 5) != 0)
		return 0;
	errno = 0;
	pid = strtol(name + len + 5, &end, 10);
	/* six random characters; ".old": a report moved aside (report.c) */
	if (errno || pid <= 0 || *end != '-')
		return 0;
	len = strlen(end + 1);
	if (len != 6 && !(len == 10 && strcmp(end + 7, ".old") == 0))
		return 0;
	return pid;
}

int ap_atomic_remove_stale(const char *dir, const char *prefix)
{
	char path[8300];
	struct dirent *e;
	struct stat st;
	DIR *d = opendir(dir[0] ? dir : ".");
	long pid;
	int n = 0;

	if (!d)
		return 0;
	while ((e = readdir(d)) != NULL) {
		if ((pid = temp_owner(e->d_name, prefix)) == 0 || pid == (long)getpid())
			continue;
		/* ESRCH: no such process. EPERM means it exists (another user's): keep it. */
		if (kill((pid_t)pid, 0) == 0 || errno != ESRCH)
			continue;
		snprintf(path, sizeof path, "%s/%s", dir[0] ? dir : ".", e->d_name);
		if (lstat(path, &st) != 0)
			continue;
		if (S_ISDIR(st.st_mode))
			ap_report_rm_rf(path);
		else
			unlink(path);
		n++;
	}
	closedir(d);
	return n;
}

/* Write the descriptor 'fd' (or the non-regular file 'a->path') directly. */
static enum ap_status open_direct(struct ap_atomic_file *a, int fd, struct ap_diag *diag)
{
	struct stat st;
	int err;

	if (fd >= 0)
		fd = dup(fd);
	else if ((fd = open(a->path, O_WRONLY | O_NOCTTY | O_CLOEXEC)) >= 0 && fstat(fd, &st) == 0 &&
	         S_ISREG(st.st_mode)) {
		close(fd); /* it became a regular file since we looked: do not write it in place */
		return ap_diag_set(diag, AP_EIO, "%s: changed while being opened", a->path);
	}
	if (fd < 0)
		return ap_diag_set(diag, AP_EIO, "%s: cannot open: %s", a->path, strerror(errno));
	a->direct = 1;
	if (!(a->f = fdopen(fd, "w"))) {
		err = errno;
		close(fd);
		return ap_diag_set(diag, AP_EIO, "%s: cannot open: %s", a->path, strerror(err));
	}
	return AP_OK;
}

/* The process's umask, read once: umask() can only be read by setting it, and two
 * threads writing files at once (the report's writers) would otherwise each see the
 * other's 0 and leave it set. The program never changes its umask. */
static pthread_once_t umask_once = PTHREAD_ONCE_INIT;
static mode_t process_umask;

static void read_umask(void)
{
	process_umask = umask(0);
	umask(process_umask);
}

/* Give the new file 'fd' what the old one 'old' had (NULL: what a new file gets). */
static void copy_attributes(int fd, const struct stat *old)
{
	if (!old) { /* mkstemp makes the file 0600; give it an ordinary new file's mode */
		pthread_once(&umask_once, read_umask);
		fchmod(fd, 0666 & ~process_umask);
		return;
	}
	/* owner first (it clears set-id bits), where permitted: root, or a group of ours */
	if (old->st_uid != geteuid() || old->st_gid != getegid())
		if (fchown(fd, old->st_uid, old->st_gid) != 0)
			(void)!fchown(fd, (uid_t)-1, old->st_gid);
	fchmod(fd, old->st_mode & 07777);
}

enum ap_status ap_atomic_open(struct ap_atomic_file *a, const char *path, struct ap_diag *diag)
{
	char dir[4096];
	const char *slash;
	struct stat st;
	enum ap_status s;
	int fd, err, exists;

	memset(a, 0, sizeof *a);
	if ((s = resolve(path, a->path, sizeof a->path, &fd, diag)) != AP_OK)
		return s;
	if (fd >= 0)
		return open_direct(a, fd, diag);
	exists = stat(a->path, &st) == 0;
	if (!exists && errno != ENOENT)
		return ap_diag_set(diag, AP_EIO, "%s: cannot create: %s", path, strerror(errno));
	if (exists && S_ISDIR(st.st_mode))
		return ap_diag_set(diag, AP_EIO, "%s: is a folder", path);
	if (exists && !S_ISREG(st.st_mode))
		return open_direct(a, -1, diag);
	if (strlen(a->path) + 40 > sizeof a->tmp)
		return ap_diag_set(diag, AP_EIO, "%s: path too long", path);
	slash = strrchr(a->path, '/');
	snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - a->path) : 0, a->path);
	if (slash && !dir[0])
		snprintf(dir, sizeof dir, "/");
	ap_atomic_remove_stale(dir, slash ? slash + 1 : a->path);
	snprintf(a->tmp, sizeof a->tmp, "%s.tmp-%ld-XXXXXX", a->path, (long)getpid());
	fd = mkstemp(a->tmp);
	if (fd < 0) {
		err = errno;
		a->tmp[0] = '\0';
		return ap_diag_set(diag, AP_EIO, "%s: cannot create: %s", path, strerror(err));
	}
	copy_attributes(fd, exists ? &st : NULL);
	a->copy_in = exists && st.st_nlink > 1;
	a->f = fdopen(fd, "w");
	if (!a->f) {
		err = errno;
		close(fd);
		unlink(a->tmp);
		a->tmp[0] = '\0';
		return ap_diag_set(diag, AP_EIO, "%s: cannot open: %s", path, strerror(err));
	}
	return AP_OK;
}

/* Copy the complete temporary file into the target in place (it keeps its inode and so
 * its other names). Returns 0 or an errno value. */
static int copy_into(const char *tmp, const char *path)
{
	char buf[65536];
	ssize_t n = 0, w, off;
	int in = open(tmp, O_RDONLY | O_CLOEXEC), out, err = 0;

	if (in < 0)
		return errno;
	if ((out = open(path, O_WRONLY | O_TRUNC | O_NOCTTY | O_CLOEXEC)) < 0) {
		err = errno;
		close(in);
		return err;
	}
	while (!err && (n = read(in, buf, sizeof buf)) > 0)
		for (off = 0; off < n && !err; off += w)
			if ((w = write(out, buf + off, (size_t)(n - off))) < 0)
				err = errno;
	if (!err && n < 0)
		err = errno;
	if (close(out) != 0 && !err)
		err = errno;
	close(in);
	return err;
}

enum ap_status ap_atomic_commit(struct ap_atomic_file *a, struct ap_diag *diag)
{
	int bad, err = 0;

	if (!a->f)
		return ap_diag_set(diag, AP_EIO, "%s: not open", a->path);
	errno = 0;
	bad = fflush(a->f) != 0 || ferror(a->f);
	if (bad)
		err = errno;
	if (fclose(a->f) != 0 && !bad) {
		bad = 1;
		err = errno;
	}
	a->f = NULL;
	if (!bad && !a->direct && a->copy_in && (err = copy_into(a->tmp, a->path)) != 0)
		bad = 1;
	else if (!bad && !a->direct && !a->copy_in && rename(a->tmp, a->path) != 0) {
		bad = 1;
		err = errno;
	}
	if (a->tmp[0] && (bad || a->copy_in))
		unlink(a->tmp);
	a->tmp[0] = '\0';
	if (bad)
		return ap_diag_set(diag, AP_EIO, "%s: write failed: %s", a->path, err ? strerror(err) : "I/O error");
	return AP_OK;
}

void ap_atomic_abort(struct ap_atomic_file *a)
{
	if (a->f)
		fclose(a->f);
	a->f = NULL;
	if (a->tmp[0])
		unlink(a->tmp);
	a->tmp[0] = '\0';
}
