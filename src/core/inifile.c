/* inifile.c: INI files through inih's ini_parse_stream, fed one line at a time from a
 * bounded, UTF-8-checked copy of the file (see inifile.h). Reading the file ourselves is
 * what lets every line number be exact: a line too long for inih's fixed buffer (which
 * inih would split and count twice) is an error at its own line, and so are the things
 * inih would accept silently: a repeated section or key, and an indented line (inih's
 * "continuation", which would replace a value). */
#include <config.h>

#include "inifile.h"
#include "text.h"

#include <ctype.h>
#include <ini.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* inih keeps section names in a 50-byte buffer and cuts longer ones. */
#define SECTION_MAX 49

/* A set of byte strings with the line each was first seen at (open addressing). */
struct seen {
	struct seen_entry {
		char *s;
		size_t n;
		int line;
	} *e;
	size_t n, cap;
};

static size_t hash(const char *s, size_t n)
{
	size_t h = 14695981039346656037u, i;

	for (i = 0; i < n; i++)
		h = (h ^ (unsigned char)s[i]) * 1099511628211u;
	return h;
}

/* Add 's' ('n' bytes) seen at 'line': returns 0, the line it was first seen at, or -1
 * when out of memory. */
static int seen_add(struct seen *t, const char *s, size_t n, int line)
{
	size_t i;

	if (2 * (t->n + 1) > t->cap) {
		struct seen old = *t;
		size_t cap = old.cap ? 2 * old.cap : 64;

		t->e = calloc(cap, sizeof *t->e);
		if (!t->e) {
			*t = old;
			return -1;
		}
		t->cap = cap;
		t->n = 0;
		for (i = 0; i < old.cap; i++)
			if (old.e[i].s) {
				size_t j = hash(old.e[i].s, old.e[i].n) & (cap - 1);

				while (t->e[j].s)
					j = (j + 1) & (cap - 1);
				t->e[j] = old.e[i];
				t->n++;
			}
		free(old.e);
	}
	for (i = hash(s, n) & (t->cap - 1); t->e[i].s; i = (i + 1) & (t->cap - 1))
		if (t->e[i].n == n && memcmp(t->e[i].s, s, n) == 0)
			return t->e[i].line;
	if (!(t->e[i].s = malloc(n ? n : 1)))
		return -1;
	memcpy(t->e[i].s, s, n);
	t->e[i].n = n;
	t->e[i].line = line;
	t->n++;
	return 0;
}

static void seen_free(struct seen *t)
{
	size_t i;

	for (i = 0; i < t->cap; i++)
		free(t->e[i].s);
	free(t->e);
}

struct ini_ctx {
	const char *path;
	const char *data;       /* the whole file, checked as UTF-8 */
	size_t len, pos;
	int line;               /* line number of the last line handed to inih */
	int error_line;         /* 0 until something fails */
	ap_ini_handler handler;
	void *user;
	enum ap_status st;
	struct ap_diag msg;     /* the message, without "path:line: " */
	struct seen sections, keys;
	char prev_key[64];      /* the last key of the current section, for indented lines */
	int prev_key_line;
};

/* Stop at the current line with status 'st' and a message (without "path:line: "). */
static void ctx_fail(struct ini_ctx *c, enum ap_status st, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));
static void ctx_fail(struct ini_ctx *c, enum ap_status st, const char *fmt, ...)
{
	va_list ap;

	c->st = st;
	c->error_line = c->line;
	va_start(ap, fmt);
	vsnprintf(c->msg.msg, sizeof c->msg.msg, fmt, ap);
	va_end(ap);
}

/* A "[section]" line as inih will read it: record it, refusing a repeated or long name. */
static void check_section(struct ini_ctx *c, const char *s)
{
	const char *end = strchr(s + 1, ']'), *p;
	char name[SECTION_MAX + 1];
	int first;

	if (!end)
		return; /* inih reports the malformed line */
	for (p = s + 1; p < end; p++)
		if (*p == ';' && isspace((unsigned char)p[-1]))
			return; /* an inline comment before ']': malformed, as inih says */
	if (end - (s + 1) > SECTION_MAX) {
		ctx_fail(c, AP_EDATA, "section name of %d bytes is longer than the %d a section may have",
		         (int)(end - (s + 1)), SECTION_MAX);
		return;
	}
	memcpy(name, s + 1, (size_t)(end - (s + 1)));
	name[end - (s + 1)] = '\0';
	c->prev_key[0] = '\0';
	first = seen_add(&c->sections, name, strlen(name), c->line);
	if (first < 0)
		ctx_fail(c, AP_ENOMEM, "out of memory");
	else if (first > 0)
		ctx_fail(c, AP_EDATA, "section [%s] given twice (first at line %d)", name, first);
}

/* An fgets for inih that hands over one whole line of the file at a time. */
static char *line_reader(char *str, int num, void *stream)
{
	struct ini_ctx *c = stream;
	const char *p, *nl, *s;
	size_t n;

	if (c->st != AP_OK || c->pos >= c->len)
		return NULL;
	p = c->data + c->pos;
	nl = memchr(p, '\n', c->len - c->pos);
	n = nl ? (size_t)(nl - p) : c->len - c->pos;
	c->pos += n + (nl != NULL);
	c->line++;
	if (n > 0 && p[n - 1] == '\r')
		n--;
	/* inih's buffer holds num - 1 characters: the line, its '\n' */
	if (num < 2 || n > (size_t)num - 2) {
		ctx_fail(c, AP_EDATA, "line of %zu bytes is longer than the %d an INI line may have", n,
		         num < 2 ? 0 : num - 2);
		return NULL;
	}
	memcpy(str, p, n);
	str[n] = '\n';
	str[n + 1] = '\0';
	s = str;
	if (c->line == 1 && strncmp(s, "\xef\xbb\xbf", 3) == 0)
		s += 3;
	while (isspace((unsigned char)*s))
		s++;
	if (*s == '\0' || *s == ';' || *s == '#')
		return str;
	if (s > str && c->prev_key[0] && !(c->line == 1 && s == str + 3))
		ctx_fail(c, AP_EDATA, "indented line: it would continue the value of '%s' (line %d); write each "
		         "key = value on one line, unindented", c->prev_key, c->prev_key_line);
	else if (*s == '[')
		check_section(c, s);
	return c->st == AP_OK ? str : NULL;
}

static int ini_trampoline(void *user, const char *section, const char *name, const char *value)
{
	struct ini_ctx *c = user;
	char key[SECTION_MAX + 1 + 256];
	size_t ls = strlen(section), ln = strlen(name), i;
	int first;

	if (c->st != AP_OK)
		return 1;
	/* a key is "section\0name", the name in lower case: keys are matched without case */
	if (ls + 1 + ln <= sizeof key) {
		memcpy(key, section, ls + 1);
		for (i = 0; i < ln; i++)
			key[ls + 1 + i] = (char)tolower((unsigned char)name[i]);
		first = seen_add(&c->keys, key, ls + 1 + ln, c->line);
		if (first < 0) {
			ctx_fail(c, AP_ENOMEM, "out of memory");
			return 0;
		}
		if (first > 0) {
			ctx_fail(c, AP_EDATA, "key '%s' given twice in %s%s%s (first at line %d)", name,
			         section[0] ? "[" : "the part before any section", section, section[0] ? "]" : "", first);
			return 0;
		}
	}
	ap_text_copy(c->prev_key, sizeof c->prev_key, name);
	c->prev_key_line = c->line;
	c->st = c->handler(c->user, section, name, value, c->line, &c->msg);
	if (c->st != AP_OK) {
		c->error_line = c->line;
		return 0;
	}
	return 1;
}

enum ap_status ap_ini_parse(const char *path, ap_ini_handler handler, void *user,
                            struct ap_diag *diag)
{
	struct ini_ctx c;
	char *data;
	size_t len;
	enum ap_status st;
	int rc;

	st = ap_text_read_file(path, AP_TEXT_MAX_FILE, &data, &len, diag);
	if (st != AP_OK)
		return st;
	if ((st = ap_text_check(path, data, len, diag)) != AP_OK) {
		free(data);
		return st;
	}
	memset(&c, 0, sizeof c);
	c.path = path;
	c.data = data;
	c.len = len;
	c.handler = handler;
	c.user = user;
	/* inih calls the handler through 'user'; the reader gets the same context. */
	rc = ini_parse_stream(line_reader, &c, ini_trampoline, &c);
	free(data);
	seen_free(&c.sections);
	seen_free(&c.keys);
	/* inih's first malformed line may come before what stopped the reader or handler */
	if (rc > 0 && (c.st == AP_OK || rc < c.error_line))
		return ap_diag_set_at(diag, AP_EDATA, path, rc,
		                      "malformed line (expected 'key = value', '[section]' or a comment)");
	if (c.st != AP_OK)
		return ap_diag_set_at(diag, c.st, path, c.error_line, "%s", c.msg.msg);
	if (rc == -2)
		return ap_diag_set(diag, AP_ENOMEM, "%s: out of memory", path);
	if (rc != 0)
		return ap_diag_set(diag, AP_EDATA, "%s: cannot be read", path);
	return AP_OK;
}
