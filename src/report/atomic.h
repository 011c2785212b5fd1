/* atomic.h: write a file so that readers only ever see the old one or the complete new
 * one: write into a temporary file in the same folder, then rename it over the target.
 * A failed or abandoned write leaves the previous file as it was.
 *
 * What "the target" is: symbolic links are followed and the file they lead to is
 * replaced (the links stay links). An existing file keeps its mode, and its owner and
 * group where the process may set them. A file with other hard links keeps its inode:
 * the complete temporary file is copied into it at commit, so every name sees the new
 * contents (only a failure during that copy, e.g. a full disk, can leave it partial).
 * A path that is not a regular file (a device, a FIFO, a terminal) is written directly,
 * and so is a descriptor of this process: "-", /dev/stdout, /dev/stderr, /dev/fd/N and
 * /proc/self/fd/N. A folder is an error.
 *
 * Temporary files are named 'path'.tmp-PID-XXXXXX (folders .NAME.tmp-PID-XXXXXX, see
 * report.c) so that a later run can tell the leftovers of a killed process from those of
 * a live one: ap_atomic_open removes its target's leftovers whose process is gone. */
#ifndef AP_ATOMIC_H
#define AP_ATOMIC_H

#include <stdio.h>

#include "status.h"

struct ap_atomic_file {
	FILE *f;           /* write here between open and commit */
	char path[4096];   /* the target, its symbolic links followed */
	char tmp[4096];    /* the temporary file beside it; "" when writing directly */
	int direct;        /* 'f' writes the target itself (device, FIFO, descriptor) */
	int copy_in;       /* the target has other hard links: copy into it at commit */
};

/* Create the temporary file for 'path' (or open it directly, see above). On error
 * (AP_EIO, naming the path) nothing is left behind and 'a->f' is NULL. */
enum ap_status ap_atomic_open(struct ap_atomic_file *a, const char *path, struct ap_diag *diag);

/* Flush, close and rename (or copy) into place. On any write error the temporary file is
 * removed, the target is untouched and AP_EIO names the path. A direct write reports
 * its write errors the same way (what was written stays written). */
enum ap_status ap_atomic_commit(struct ap_atomic_file *a, struct ap_diag *diag);

/* Close and remove the temporary file; the target is untouched. Safe after a failed
 * open or a commit. */
void ap_atomic_abort(struct ap_atomic_file *a);

/* Follow the symbolic links of 'path' to the file or folder they lead to (which need not
 * exist) and put its path in 'out'. AP_EIO on a loop or a path too long. */
enum ap_status ap_atomic_resolve(const char *path, char *out, size_t size, struct ap_diag *diag);

/* Remove the leftovers in 'dir' named PREFIX.tmp-PID-XXXXXX whose process PID no longer
 * exists (files, and folders with what they hold). Errors are ignored: this is clean-up.
 * Returns how many were removed. */
int ap_atomic_remove_stale(const char *dir, const char *prefix);

#endif
