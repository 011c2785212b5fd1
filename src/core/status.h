/* status.h: the small set of outcomes every apogee library call returns, and the
 * diagnostic that carries the human message (with "file:line: " where one applies).
 * Libraries fill a diagnostic and return; only main() prints it. */
#ifndef AP_STATUS_H
#define AP_STATUS_H

#include <stdarg.h>
#include <stddef.h>

enum ap_status {
	AP_OK = 0,
	AP_EINVAL,  /* a value given by the user is out of range or malformed */
	AP_EDATA,   /* a data file is missing, unreadable or malformed */
	AP_EIO,     /* an output could not be written */
	AP_ENOMEM,  /* out of memory */
	AP_ESIM,    /* the simulation could not run (e.g. a non-finite state) */
	AP_ECANCEL  /* stopped by the caller's cancel flag (a signal) */
};

#define AP_DIAG_MAX 512

struct ap_diag {
	char msg[AP_DIAG_MAX]; /* empty when no error was recorded */
};

/* A short English phrase for 'status'. This function can't fail. */
const char *ap_strerror(enum ap_status status);

/* Format a message into 'diag' (which may be NULL: the message is dropped) and return
 * 'status', so a caller can write: return ap_diag_set(d, AP_EINVAL, "..."). */
enum ap_status ap_diag_set(struct ap_diag *diag, enum ap_status status,
                           const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* Like ap_diag_set, prefixing "file:line: " (line 0 omits the line). */
enum ap_status ap_diag_set_at(struct ap_diag *diag, enum ap_status status,
                              const char *file, int line, const char *fmt, ...)
	__attribute__((format(printf, 5, 6)));

/* Prefix the message already in 'diag' with 'prefix' (e.g. a file name). */
void ap_diag_prefix(struct ap_diag *diag, const char *prefix);

/* Parse a finite double from all of 'text' (leading/trailing blanks allowed).
 * Returns 0 and stores it in '*out' on success, -1 if 'text' is not such a number. */
int ap_parse_double(const char *text, double *out);

/* Parse a comma-separated list of finite numbers from 'text' into 'out' (at most 'max');
 * '*n' receives the count. An empty list, an empty item, too many items or an item that
 * is not a finite number is AP_EINVAL, named in 'diag'. */
enum ap_status ap_parse_list(const char *text, double *out, size_t max, size_t *n, struct ap_diag *diag);

#endif
