/* report_io.c: the report's file helpers (see report_io.h). */
#include <config.h>

#include "report_io.h"
#include "atomic.h"

#include <errno.h>
#include <ftw.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

enum ap_status ap_report_mkdir_p(const char *path, struct ap_diag *diag)
{
	char buf[4096], *p;

	if (strlen(path) >= sizeof buf)
		return ap_diag_set(diag, AP_EIO, "%s: path too long", path);
	strcpy(buf, path);
	for (p = buf + 1; *p; p++) {
		if (*p != '/')
			continue;
		*p = '\0';
		if (mkdir(buf, 0777) != 0 && errno != EEXIST)
			return ap_diag_set(diag, AP_EIO, "%s: cannot create: %s", buf, strerror(errno));
		*p = '/';
	}
	if (mkdir(buf, 0777) != 0 && errno != EEXIST)
		return ap_diag_set(diag, AP_EIO, "%s: cannot create: %s", buf, strerror(errno));
	return AP_OK;
}

/* A failure to remove one entry does not stop the walk: what can go, goes. */
static int rm_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
	(void)st, (void)flag, (void)ftw;
	remove(path);
	return 0;
}

void ap_report_rm_rf(const char *path)
{
	if (path[0])
		nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

enum ap_status ap_report_write_file(const char *dir, const char *name, ap_report_writer_fn fn, const void *arg,
                                    struct ap_diag *diag)
{
	struct ap_atomic_file a;
	char path[4200];
	enum ap_status st;

	snprintf(path, sizeof path, "%s/%s", dir, name);
	if ((st = ap_atomic_open(&a, path, diag)) != AP_OK)
		return st;
	fn(a.f, arg);
	return ap_atomic_commit(&a, diag);
}

enum ap_status ap_report_read_file(const char *path, struct ap_buf *out, struct ap_diag *diag)
{
	char chunk[65536];
	size_t n;
	FILE *f = fopen(path, "rb");

	if (!f)
		return ap_diag_set(diag, AP_EDATA, "%s: cannot open: %s", path, strerror(errno));
	while ((n = fread(chunk, 1, sizeof chunk, f)) > 0)
		ap_buf_add(out, chunk, n);
	n = (size_t)ferror(f);
	fclose(f);
	if (n)
		return ap_diag_set(diag, AP_EDATA, "%s: read error", path);
	if (out->oom)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory reading %s", path);
	return AP_OK;
}

void ap_report_put_buf(FILE *f, const void *arg)
{
	const struct ap_buf *b = arg;

	fwrite(b->p, 1, b->n, f);
}
