/* json_read.h: a small JSON reader for apogee's own outputs (summary.json, definition
 * echoes): a document read whole and flattened into its scalar leaves, each named by its
 * path ("apogee_m", "grid.flights", "burnout[0].t_s", "stage_mr[2]"), in document order.
 * Strict RFC 8259 syntax (no comments, no trailing commas); numbers are read with strtod
 * in the C locale, so a number apogee wrote reads back to the same double. */
#ifndef AP_JSON_READ_H
#define AP_JSON_READ_H

#include <stddef.h>

enum ap_jtype { AP_JNUM, AP_JSTR, AP_JBOOL, AP_JNULL };

struct ap_jleaf {
	char *path;          /* "a.b[3].c"; a key holding '.', '[' or ']' is kept as written */
	enum ap_jtype type;
	double num;          /* AP_JNUM: the number; AP_JBOOL: 0 or 1 */
	char *str;           /* AP_JSTR: the string, unescaped (UTF-8), NUL-terminated */
	int line;            /* the line of the value in the text (1-based) */
};

struct ap_jdoc {
	struct ap_jleaf *leaf;
	size_t n, cap;
};

/* Parse 'text' ('len' bytes) into 'doc' (overwritten). Returns 0, or -1 with 'err'
 * (size 'errsize') saying "line L: what was expected" (or "out of memory"); 'doc' is
 * then empty. Nesting deeper than 64 levels is refused. */
int ap_json_read(const char *text, size_t len, struct ap_jdoc *doc, char *err, size_t errsize);

/* Read file 'path' whole and parse it. -1 with 'err' naming the file ("PATH: ..."). */
int ap_json_read_file(const char *path, struct ap_jdoc *doc, char *err, size_t errsize);

/* The leaf at 'path', or NULL. */
const struct ap_jleaf *ap_jdoc_get(const struct ap_jdoc *doc, const char *path);

/* The number at 'path' into '*x': 0, or -1 when there is none or it is not a number. */
int ap_jdoc_number(const struct ap_jdoc *doc, const char *path, double *x);

/* The string at 'path', or NULL when there is none or it is not a string. */
const char *ap_jdoc_string(const struct ap_jdoc *doc, const char *path);

void ap_jdoc_free(struct ap_jdoc *doc);

#endif
