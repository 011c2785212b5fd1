/* diff.c: comparing two reports' summaries (see diff.h): tolerances, the comparison in
 * document order, and the text, Markdown and JSON writers of `apogee diff`. */
#include <config.h>

#include "diff.h"
#include "export.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* --- tolerances ------------------------------------------------------------------------ */

int ap_diff_match(const char *pattern, const char *path)
{
	const char *star = NULL, *resume = NULL;

	/* the classic greedy wildcard match with one backtrack point: on a mismatch the last
	 * '*' takes one more character */
	while (*path) {
		if (*pattern == '*') {
			star = ++pattern;
			resume = path;
		} else if (*pattern == *path) {
			pattern++;
			path++;
		} else if (star) {
			pattern = star;
			path = ++resume;
		} else {
			return 0;
		}
	}
	while (*pattern == '*')
		pattern++;
	return *pattern == '\0';
}

/* The characters of 'p' other than '*': how specific a pattern is. */
static size_t literal_length(const char *p)
{
	size_t n = 0;

	for (; *p; p++)
		n += *p != '*';
	return n;
}

const struct ap_diff_tol *ap_diff_tol_find(const struct ap_diff_tols *ts, const char *path)
{
	const struct ap_diff_tol *best = NULL;
	size_t i, best_len = 0;
	int best_exact = 0;

	for (i = 0; ts && i < ts->n; i++) {
		const struct ap_diff_tol *t = &ts->t[i];
		int exact = strchr(t->key, '*') == NULL;
		size_t len = literal_length(t->key);

		if (!ap_diff_match(t->key, path))
			continue;
		/* later ones win ties: '>=' */
		if (!best || exact > best_exact || (exact == best_exact && len >= best_len)) {
			best = t;
			best_len = len;
			best_exact = exact;
		}
	}
	return best;
}

static int check_key(const char *key, size_t len, char *err, size_t errsize)
{
	if (len == 0) {
		snprintf(err, errsize, "an empty key (expected KEY=ABS, KEY=REL%% or a default ABS or REL%%)");
		return -1;
	}
	if (len >= AP_DIFF_KEY) {
		snprintf(err, errsize, "key '%.40s...' too long (at most %d characters)", key, AP_DIFF_KEY - 1);
		return -1;
	}
	return 0;
}

static struct ap_diff_tol *next_tol(struct ap_diff_tols *ts, char *err, size_t errsize)
{
	if (ts->n >= AP_DIFF_MAX_TOLS) {
		snprintf(err, errsize, "too many tolerances (at most %d)", AP_DIFF_MAX_TOLS);
		return NULL;
	}
	memset(&ts->t[ts->n], 0, sizeof ts->t[0]);
	return &ts->t[ts->n];
}

/* The value after '=': "ABS" or "REL%", a finite number >= 0. */
static int parse_value(const char *v, struct ap_diff_tol *t, char *err, size_t errsize)
{
	char *end;
	double x;

	errno = 0;
	x = strtod(v, &end);
	t->rel = end != v && *end == '%';
	if (t->rel)
		end++;
	if (end == v || *end || errno == ERANGE || !isfinite(x) || x < 0 || strlen(v) >= sizeof t->text) {
		snprintf(err, errsize, "'%s' is not a tolerance (expected a number >= 0, absolute in the key's unit, or "
		         "a percentage such as 1%%)", v);
		return -1;
	}
	t->value = t->rel ? x / 100 : x;
	snprintf(t->text, sizeof t->text, "%s", v);
	return 0;
}

int ap_diff_tol_add(struct ap_diff_tols *ts, const char *arg, char *err, size_t errsize)
{
	struct ap_diff_tol *t = next_tol(ts, err, errsize);
	const char *eq = strrchr(arg, '=');
	size_t klen = eq ? (size_t)(eq - arg) : 1;

	if (!t)
		return -1;
	if (eq && check_key(arg, klen, err, errsize) != 0)
		return -1;
	snprintf(t->key, sizeof t->key, "%.*s", (int)klen, eq ? arg : "*");
	if (parse_value(eq ? eq + 1 : arg, t, err, errsize) != 0)
		return -1;
	ts->n++;
	return 0;
}

int ap_diff_ignore_add(struct ap_diff_tols *ts, const char *pattern, char *err, size_t errsize)
{
	struct ap_diff_tol *t = next_tol(ts, err, errsize);

	if (!t || check_key(pattern, strlen(pattern), err, errsize) != 0)
		return -1;
	snprintf(t->key, sizeof t->key, "%s", pattern);
	snprintf(t->text, sizeof t->text, "ignored");
	t->ignore = 1;
	ts->n++;
	return 0;
}

/* --- the comparison -------------------------------------------------------------------- */

/* A document's leaves sorted by path (ties by position), to find a path's first place. */
struct index {
	const struct ap_jdoc *doc;
	size_t *ix;
};

static const struct ap_jdoc *sort_doc; /* qsort has no user pointer; the callers are serial */

static int by_path(const void *a, const void *b)
{
	size_t i = *(const size_t *)a, j = *(const size_t *)b;
	int c = strcmp(sort_doc->leaf[i].path, sort_doc->leaf[j].path);

	return c ? c : (i > j) - (i < j);
}

static int index_build(struct index *x, const struct ap_jdoc *doc)
{
	size_t i;

	x->doc = doc;
	if (!(x->ix = malloc((doc->n ? doc->n : 1) * sizeof *x->ix)))
		return -1;
	for (i = 0; i < doc->n; i++)
		x->ix[i] = i;
	sort_doc = doc;
	qsort(x->ix, doc->n, sizeof *x->ix, by_path);
	return 0;
}

/* The first place of 'path' in the document, or -1. */
static long index_find(const struct index *x, const char *path)
{
	size_t lo = 0, hi = x->doc->n;

	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;

		if (strcmp(x->doc->leaf[x->ix[mid]].path, path) < 0)
			lo = mid + 1;
		else
			hi = mid;
	}
	if (lo < x->doc->n && strcmp(x->doc->leaf[x->ix[lo]].path, path) == 0)
		return (long)x->ix[lo];
	return -1;
}

static int same(const struct ap_jleaf *a, const struct ap_jleaf *b)
{
	if (a->type != b->type)
		return 0;
	if (a->type == AP_JSTR)
		return strcmp(a->str, b->str) == 0;
	return a->type == AP_JNULL || a->num == b->num;
}

static int push(struct ap_diff *d, const struct ap_diff_entry *e)
{
	if (d->n == d->cap) {
		size_t cap = d->cap ? 2 * d->cap : 32;
		struct ap_diff_entry *p = realloc(d->e, cap * sizeof *p);

		if (!p)
			return -1;
		d->e = p;
		d->cap = cap;
	}
	d->e[d->n++] = *e;
	d->npast += e->past != 0;
	return 0;
}

/* Judge a change of 'e' (its old and new set) against 'tol' (NULL: exact). */
static void judge(struct ap_diff_entry *e, const struct ap_diff_tol *tol)
{
	e->tol = tol;
	e->abs = e->rel = NAN;
	e->numeric = e->old && e->new && e->old->type == AP_JNUM && e->new->type == AP_JNUM;
	if (!e->numeric) {
		e->past = 1; /* a string, a boolean, a type, a key: no tolerance covers it */
		return;
	}
	e->abs = e->new->num - e->old->num;
	e->rel = e->old->num != 0 ? e->abs / fabs(e->old->num) : NAN;
	if (!tol)
		e->past = 1;
	else if (tol->rel)
		e->past = e->old->num != 0 ? !(fabs(e->rel) <= tol->value) : e->new->num != 0;
	else
		e->past = !(fabs(e->abs) <= tol->value);
}

struct run {
	const struct ap_jdoc *old, *new;
	struct index io, in;
	const struct ap_diff_tols *ts;
	struct ap_diff *d;
};

/* The old leaf 'k' if it disappeared (not in the new document, not ignored, its path's
 * first place): an entry. */
static int removed(struct run *r, size_t k)
{
	const struct ap_jleaf *l = &r->old->leaf[k];
	const struct ap_diff_tol *t = ap_diff_tol_find(r->ts, l->path);
	struct ap_diff_entry e = { AP_DIFF_REMOVED, l, NULL, 0, NAN, NAN, NULL, 1 };

	if ((t && t->ignore) || index_find(&r->in, l->path) >= 0 || index_find(&r->io, l->path) != (long)k)
		return 0;
	r->d->compared++;
	judge(&e, t);
	return push(r->d, &e);
}

/* The new leaf 'i': unchanged, changed or added; the old leaves that disappeared before
 * its old place go first. '*next' is the first old place not yet passed. */
static int visit(struct run *r, size_t i, size_t *next)
{
	const struct ap_jleaf *l = &r->new->leaf[i];
	const struct ap_diff_tol *t = ap_diff_tol_find(r->ts, l->path);
	struct ap_diff_entry e = { AP_DIFF_ADDED, NULL, l, 0, NAN, NAN, NULL, 1 };
	long k;

	if ((t && t->ignore) || index_find(&r->in, l->path) != (long)i)
		return 0;
	r->d->compared++;
	if ((k = index_find(&r->io, l->path)) >= 0) {
		for (; *next < (size_t)k; (*next)++)
			if (removed(r, *next) != 0)
				return -1;
		if (*next == (size_t)k)
			(*next)++;
		if (same(&r->old->leaf[k], l))
			return 0;
		e.kind = AP_DIFF_CHANGED;
		e.old = &r->old->leaf[k];
	}
	judge(&e, t);
	return push(r->d, &e);
}

int ap_diff_compare(const struct ap_jdoc *old, const struct ap_jdoc *new, const struct ap_diff_tols *ts,
                    struct ap_diff *d)
{
	struct run r = { old, new, { NULL, NULL }, { NULL, NULL }, ts, d };
	size_t i, next = 0;
	int bad = 0;

	memset(d, 0, sizeof *d);
	if (index_build(&r.io, old) != 0 || index_build(&r.in, new) != 0)
		bad = 1;
	for (i = 0; !bad && i < new->n; i++)
		bad = visit(&r, i, &next) != 0;
	for (; !bad && next < old->n; next++)
		bad = removed(&r, next) != 0;
	free(r.io.ix);
	free(r.in.ix);
	if (bad) {
		ap_diff_free(d);
		return -1;
	}
	return 0;
}

void ap_diff_free(struct ap_diff *d)
{
	if (!d)
		return;
	free(d->e);
	memset(d, 0, sizeof *d);
}

/* --- the writers ----------------------------------------------------------------------- */

const char *ap_diff_value_text(char *buf, size_t size, const struct ap_jleaf *l)
{
	if (!l)
		snprintf(buf, size, "%s", "");
	else if (l->type == AP_JNUM)
		ap_format_double(buf, size, l->num);
	else if (l->type == AP_JSTR)
		snprintf(buf, size, "\"%s\"", l->str);
	else if (l->type == AP_JBOOL)
		snprintf(buf, size, "%s", l->num != 0 ? "true" : "false");
	else
		snprintf(buf, size, "%s", "null");
	return buf;
}

const char *ap_diff_tol_text(const struct ap_diff_entry *e)
{
	return e->tol ? e->tol->text : "exact";
}

/* The change and the relative change of 'e' as text: "-100", "-3.333 %"; for a key that
 * appeared or disappeared "added" / "removed"; for another change that is not of numbers
 * "changed" (and no relative change). */
static void change_text(const struct ap_diff_entry *e, char *abs, size_t asize, char *rel, size_t rsize)
{
	rel[0] = '\0';
	if (e->kind != AP_DIFF_CHANGED) {
		snprintf(abs, asize, "%s", e->kind == AP_DIFF_ADDED ? "added" : "removed");
		return;
	}
	if (!e->numeric) {
		snprintf(abs, asize, "%s", "changed");
		return;
	}
	abs[0] = e->abs >= 0 ? '+' : '\0';
	ap_format_double(abs + (e->abs >= 0), asize - 1, e->abs);
	if (isnan(e->rel))
		snprintf(rel, rsize, "%s", "n/a");
	else
		snprintf(rel, rsize, "%+.4g %%", 100 * e->rel);
}

#define NCELLS 7
#define CELL 512

/* The cells of a row: status, key, old, new, change, relative, tolerance. */
static void row_cells(const struct ap_diff_entry *e, char cell[NCELLS][CELL])
{
	const struct ap_jleaf *l = e->new ? e->new : e->old;

	snprintf(cell[0], CELL, "%s", e->past ? "PAST" : "ok");
	snprintf(cell[1], CELL, "%s", l->path);
	ap_diff_value_text(cell[2], CELL, e->old);
	ap_diff_value_text(cell[3], CELL, e->new);
	change_text(e, cell[4], CELL, cell[5], CELL);
	snprintf(cell[6], CELL, "%s", ap_diff_tol_text(e));
}

/* The entries' order in a listing: those past tolerance first, each part in document
 * order. Position 'k' of the listing is entry order(d, k). */
static size_t order(const struct ap_diff *d, size_t k)
{
	size_t i, seen = 0;
	int past = k < d->npast;

	if (!past)
		k -= d->npast;
	for (i = 0; i < d->n; i++)
		if ((d->e[i].past != 0) == past && seen++ == k)
			return i;
	return 0;
}

/* Characters of UTF-8 'p' (its lead bytes), for the columns. */
static size_t width(const char *p)
{
	size_t n = 0;

	for (; *p; p++)
		n += ((unsigned char)*p & 0xc0) != 0x80;
	return n;
}

static void headline(FILE *f, const struct ap_diff *d)
{
	fprintf(f, "%zu change%s, %zu past tolerance (%zu value%s compared)", d->n, d->n == 1 ? "" : "s", d->npast,
	        d->compared, d->compared == 1 ? "" : "s");
}

/* One row of the text table: the numbers right-aligned in their columns, the words left
 * (the last column not padded). */
static void text_row(FILE *f, const char *const cell[NCELLS], const size_t *w)
{
	size_t k;

	for (k = 0; k < NCELLS; k++) {
		int pad = (int)(w[k] - width(cell[k])), right = k >= 2 && k <= 5;

		fprintf(f, "%s%*s%s%*s", k ? "  " : "", right ? pad : 0, "", cell[k], right || k + 1 == NCELLS ? 0 : pad,
		        "");
	}
	fputc('\n', f);
}

void ap_diff_write_text(FILE *f, const struct ap_diff *d, const char *old_name, const char *new_name)
{
	static const char *const head[NCELLS] = { "status", "key", "old", "new", "change", "relative", "tolerance" };
	static char cell[NCELLS][CELL];
	const char *row[NCELLS];
	size_t w[NCELLS], i, k;

	fprintf(f, "old: %s\nnew: %s\n", old_name, new_name);
	if (!d->n) {
		fprintf(f, "no changes (%zu values compared)\n", d->compared);
		return;
	}
	headline(f, d);
	fputs(":\n", f);
	for (k = 0; k < NCELLS; k++) {
		w[k] = width(head[k]);
		row[k] = cell[k];
	}
	for (i = 0; i < d->n; i++) {
		row_cells(&d->e[i], cell);
		for (k = 0; k < NCELLS; k++)
			if (width(cell[k]) > w[k])
				w[k] = width(cell[k]);
	}
	text_row(f, head, w);
	for (i = 0; i < d->n; i++) {
		row_cells(&d->e[order(d, i)], cell);
		text_row(f, row, w);
	}
}

/* A Markdown table cell: '|' escaped, code spans for keys. */
static void md_cell(FILE *f, const char *s, int code)
{
	fputs(code ? " `" : " ", f);
	for (; *s; s++) {
		if (*s == '|')
			fputc('\\', f);
		fputc(*s == '\n' ? ' ' : *s, f);
	}
	fputs(code ? "` |" : " |", f);
}

void ap_diff_write_markdown(FILE *f, const struct ap_diff *d, const char *old_name, const char *new_name)
{
	static char cell[NCELLS][CELL];
	size_t i, k;

	if (!d->n) {
		fprintf(f, "**No changes** (%zu values compared) from `%s` to `%s`.\n", d->compared, old_name, new_name);
		return;
	}
	fputs("**", f);
	headline(f, d);
	fprintf(f, "** from `%s` to `%s`\n\n", old_name, new_name);
	fputs("| | key | old | new | change | relative | tolerance |\n|---|---|---:|---:|---:|---:|---|\n", f);
	for (i = 0; i < d->n; i++) {
		row_cells(&d->e[order(d, i)], cell);
		fputs(d->e[order(d, i)].past ? "| **PAST** |" : "| ok |", f);
		for (k = 1; k < NCELLS; k++)
			md_cell(f, cell[k], k == 1);
		fputc('\n', f);
	}
}

static void json_leaf(struct ap_json *j, const char *key, const struct ap_jleaf *l)
{
	if (!l)
		return;
	if (l->type == AP_JNUM)
		ap_json_number(j, key, l->num);
	else if (l->type == AP_JSTR)
		ap_json_string(j, key, l->str);
	else if (l->type == AP_JBOOL)
		ap_json_bool(j, key, l->num != 0);
	else
		ap_json_number(j, key, NAN); /* null */
}

void ap_diff_write_json(FILE *f, const struct ap_diff *d, const char *old_name, const char *new_name)
{
	static const char *kinds[] = { "changed", "added", "removed" };
	struct ap_json j;
	size_t i;

	ap_json_init(&j, f);
	ap_json_object(&j, NULL);
	ap_json_string(&j, "old", old_name);
	ap_json_string(&j, "new", new_name);
	ap_json_uint(&j, "compared", d->compared);
	ap_json_uint(&j, "changes", d->n);
	ap_json_uint(&j, "past_tolerance", d->npast);
	ap_json_array(&j, "entries");
	for (i = 0; i < d->n; i++) {
		const struct ap_diff_entry *e = &d->e[i];

		ap_json_object(&j, NULL);
		ap_json_string(&j, "key", (e->new ? e->new : e->old)->path);
		ap_json_string(&j, "kind", kinds[e->kind]);
		json_leaf(&j, "old", e->old);
		json_leaf(&j, "new", e->new);
		if (e->numeric) {
			ap_json_number(&j, "abs", e->abs);
			ap_json_number(&j, "rel", e->rel); /* NAN (old 0): null */
		}
		if (e->tol)
			ap_json_string(&j, "tolerance", e->tol->text);
		else
			ap_json_number(&j, "tolerance", NAN);
		ap_json_bool(&j, "past_tolerance", e->past);
		ap_json_end(&j, '}');
	}
	ap_json_end(&j, ']');
	ap_json_end(&j, '}');
}

int ap_diff_summary_path(const char *arg, char *out, size_t size, char *err, size_t errsize)
{
	struct stat st;

	if (stat(arg, &st) != 0 || !S_ISDIR(st.st_mode)) {
		snprintf(out, size, "%s", arg); /* a file (or nothing: the reader says so) */
		return 0;
	}
	snprintf(out, size, "%s/data/summary.json", arg);
	if (stat(out, &st) == 0 && !S_ISDIR(st.st_mode))
		return 0;
	snprintf(out, size, "%s/summary.json", arg);
	if (stat(out, &st) == 0 && !S_ISDIR(st.st_mode))
		return 0;
	snprintf(err, errsize, "%s: not a report folder (it holds no data/summary.json)", arg);
	return -1;
}
