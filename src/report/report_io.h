/* report_io.h: the report's file helpers: folders, whole files written atomically
 * through a callback, whole files read into a buffer, and removing a folder tree. */
#ifndef AP_REPORT_IO_H
#define AP_REPORT_IO_H

#include <stdio.h>

#include "status.h"
#include "template.h"

/* Create 'path' and its parents (like mkdir -p). AP_EIO names the folder that failed. */
enum ap_status ap_report_mkdir_p(const char *path, struct ap_diag *diag);

/* Remove the tree at 'path' (nothing when 'path' is ""). Errors are ignored: this is
 * clean-up. */
void ap_report_rm_rf(const char *path);

/* Writes a file's content to 'f'; 'arg' is the caller's. */
typedef void (*ap_report_writer_fn)(FILE *f, const void *arg);

/* Write 'dir'/'name' atomically with 'fn'; on error the previous file is untouched. */
enum ap_status ap_report_write_file(const char *dir, const char *name, ap_report_writer_fn fn, const void *arg,
                                    struct ap_diag *diag);

/* A writer for ap_report_write_file that writes an ap_buf ('arg') as it is. */
void ap_report_put_buf(FILE *f, const void *arg);

/* Append the whole of 'path' to 'out'. AP_EDATA when it cannot be read, AP_ENOMEM. */
enum ap_status ap_report_read_file(const char *path, struct ap_buf *out, struct ap_diag *diag);

#endif
