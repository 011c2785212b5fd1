/* diff.h: comparing two reports' summaries (data/summary.json, read with json_read.h):
 * every leaf that changed, appeared or disappeared, in document order, with the absolute
 * and relative change of each number, judged against per-key tolerances; and the three
 * ways `apogee diff` prints the result (text, Markdown, JSON).
 *
 * The default is exact: without a tolerance any change at all, down to the last bit of a
 * double, counts (apogee's outputs are byte-reproducible, so a number that moved is a
 * number that changed). A changed string, boolean or type, and a key that appeared or
 * disappeared, always count: a tolerance is for numbers. A key given to
 * ap_diff_ignore_add is left out of the comparison altogether. */
#ifndef AP_DIFF_H
#define AP_DIFF_H

#include <stddef.h>
#include <stdio.h>

#include "json_read.h"

#define AP_DIFF_MAX_TOLS 64
#define AP_DIFF_KEY 128

/* A tolerance: for the leaves whose path matches 'key' (a path, or a pattern in which each
 * '*' matches any run of characters, dots and brackets included: "burnout[*].t_s",
 * "grid.*", "*_s", "*"), a number may move by at most 'value' (inclusive): |new - old|
 * when 'rel' is 0, |new - old| / |old| when it is 1 (a number that was 0 may then not
 * move at all). Or, with 'ignore', the leaves are not compared. */
struct ap_diff_tol {
	char key[AP_DIFF_KEY];
	int rel;
	int ignore;
	double value;        /* >= 0; a fraction when 'rel' (given as a percentage) */
	char text[40];       /* as given after '=': "0.5", "1%" ("ignored" for an ignore) */
};

struct ap_diff_tols {
	struct ap_diff_tol t[AP_DIFF_MAX_TOLS];
	size_t n;
};

/* Add the tolerance 'arg' to 'ts': "KEY=ABS" or "KEY=REL%" (ABS and REL finite numbers
 * >= 0), or a bare "ABS" or "REL%", the default, which is "*=ABS" / "*=REL%". Returns 0,
 * or -1 with 'err' (size 'errsize') saying what is wrong with it. */
int ap_diff_tol_add(struct ap_diff_tols *ts, const char *arg, char *err, size_t errsize);

/* Leave the leaves matching 'pattern' out of the comparison. 0, or -1 with 'err'. */
int ap_diff_ignore_add(struct ap_diff_tols *ts, const char *pattern, char *err, size_t errsize);

/* Does 'pattern' ('*' matches any run of characters, everything else itself) match the
 * whole of 'path'? */
int ap_diff_match(const char *pattern, const char *path);

/* The tolerance (or ignore) that applies to 'path', or NULL (exact): the most specific
 * that matches: a pattern without '*' (the path itself) first, then the one with the most
 * characters other than '*'; of equals, the one added last. 'ts' may be NULL. */
const struct ap_diff_tol *ap_diff_tol_find(const struct ap_diff_tols *ts, const char *path);

enum ap_diff_kind { AP_DIFF_CHANGED, AP_DIFF_ADDED, AP_DIFF_REMOVED };

struct ap_diff_entry {
	enum ap_diff_kind kind;
	const struct ap_jleaf *old, *new;  /* borrowed from the documents; NULL when absent */
	int numeric;                       /* both are numbers: 'abs' and 'rel' hold */
	double abs;                        /* new - old */
	double rel;                        /* (new - old) / |old|; NAN when old is 0 */
	const struct ap_diff_tol *tol;     /* the tolerance that judged it (borrowed), NULL: exact */
	int past;                          /* moved past its tolerance */
};

struct ap_diff {
	struct ap_diff_entry *e;           /* owned */
	size_t n, cap;
	size_t npast;                      /* entries with 'past' set */
	size_t compared;                   /* leaves compared (those of either document not ignored) */
};

/* Compare 'old' with 'new' under 'ts' (NULL: exact) into 'd' (overwritten). The entries
 * borrow the documents' leaves and the tolerances: keep those alive while 'd' is used.
 * Order: the new document's order, a leaf that disappeared placed where it was among
 * its old neighbours. A path held twice in a document (a key repeated in an object) is
 * compared at its first place. Returns 0, or -1 when out of memory ('d' is then empty). */
int ap_diff_compare(const struct ap_jdoc *old, const struct ap_jdoc *new, const struct ap_diff_tols *ts,
                    struct ap_diff *d);

void ap_diff_free(struct ap_diff *d);

/* A leaf's value as text: a number in the shortest form that reads back exactly
 * ("3000", "1145137.7725705598"), a string in double quotes, true, false or null; "" for
 * NULL. Returns 'buf'. */
const char *ap_diff_value_text(char *buf, size_t size, const struct ap_jleaf *l);

/* The tolerance of 'e' as text: its text ("0.5", "1%"), or "exact". */
const char *ap_diff_tol_text(const struct ap_diff_entry *e);

/* The result for people: with no entry, "no changes (N values compared)"; otherwise a
 * line saying how many changes there are and how many moved past their tolerance, then
 * one row per entry, those past tolerance first (each part in document order), marked
 * "PAST" or "ok": the key, old and new values, the change and the relative change (a
 * percentage), the tolerance. 'old_name' and 'new_name' are the files compared. */
void ap_diff_write_text(FILE *f, const struct ap_diff *d, const char *old_name, const char *new_name);

/* The same as a Markdown table (a pull request comment). */
void ap_diff_write_markdown(FILE *f, const struct ap_diff *d, const char *old_name, const char *new_name);

/* The same as JSON: {"old", "new", "compared", "changes", "past_tolerance", "entries": [{"key",
 * "kind" ("changed", "added", "removed"), "old", "new" (the values, absent when the key
 * is), "abs", "rel" (numbers only; rel a fraction, null when old is 0), "tolerance" (its
 * text, null: exact), "past_tolerance"}, ...]}, the entries in document order. */
void ap_diff_write_json(FILE *f, const struct ap_diff *d, const char *old_name, const char *new_name);

/* The summary.json a command-line argument names: 'arg' itself when it is not a folder;
 * for a folder, 'arg'/data/summary.json (a report folder), else 'arg'/summary.json (its
 * data folder). Returns 0, or -1 with 'err' saying why 'arg' names none. */
int ap_diff_summary_path(const char *arg, char *out, size_t size, char *err, size_t errsize);

#endif
