/* template.c: the report's template engine (see template.h). */
#include <config.h>

#include "template.h"
#include "text.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_DEPTH 16

void ap_buf_init(struct ap_buf *b)
{
	memset(b, 0, sizeof *b);
}

void ap_buf_free(struct ap_buf *b)
{
	free(b->p);
	memset(b, 0, sizeof *b);
}

void ap_buf_add(struct ap_buf *b, const char *s, size_t n)
{
	if (b->oom)
		return;
	if (b->n + n + 1 > b->cap) {
		size_t cap = b->cap ? b->cap : 1024;
		char *p;

		while (cap < b->n + n + 1)
			cap *= 2;
		if (!(p = realloc(b->p, cap))) {
			b->oom = 1;
			return;
		}
		b->p = p;
		b->cap = cap;
	}
	memcpy(b->p + b->n, s, n);
	b->n += n;
	b->p[b->n] = '\0';
}

void ap_buf_addf(struct ap_buf *b, const char *fmt, ...)
{
	char small[512], *big;
	va_list ap;
	int n;

	va_start(ap, fmt);
	n = vsnprintf(small, sizeof small, fmt, ap);
	va_end(ap);
	if (n < 0)
		return;
	if ((size_t)n < sizeof small) {
		ap_buf_add(b, small, (size_t)n);
		return;
	}
	if (!(big = malloc((size_t)n + 1))) {
		b->oom = 1;
		return;
	}
	va_start(ap, fmt);
	vsnprintf(big, (size_t)n + 1, fmt, ap);
	va_end(ap);
	ap_buf_add(b, big, (size_t)n);
	free(big);
}

static void buf_add_cb(void *b, const char *s, size_t n)
{
	ap_buf_add(b, s, n);
}

void ap_buf_add_html(struct ap_buf *b, const char *s)
{
	ap_text_xml(s, AP_XML_TEXT, buf_add_cb, b);
}

/* --- the data model ---------------------------------------------------------------- */

struct entry {
	char *key;
	char *str;             /* a string value, or NULL for a list */
	struct ap_tpl **item;  /* a list value */
	size_t nitems;
};

struct ap_tpl {
	struct entry *e;
	size_t n;
	int oom;
};

struct ap_tpl *ap_tpl_new(void)
{
	return calloc(1, sizeof(struct ap_tpl));
}

void ap_tpl_free(struct ap_tpl *t)
{
	size_t i, k;

	if (!t)
		return;
	for (i = 0; i < t->n; i++) {
		free(t->e[i].key);
		free(t->e[i].str);
		for (k = 0; k < t->e[i].nitems; k++)
			ap_tpl_free(t->e[i].item[k]);
		free(t->e[i].item);
	}
	free(t->e);
	free(t);
}

static struct entry *find(const struct ap_tpl *t, const char *key)
{
	size_t i;

	for (i = 0; i < t->n; i++)
		if (strcmp(t->e[i].key, key) == 0)
			return &t->e[i];
	return NULL;
}

static struct entry *find_or_add(struct ap_tpl *t, const char *key)
{
	struct entry *e = find(t, key), *grown;

	if (e)
		return e;
	if (!(grown = realloc(t->e, (t->n + 1) * sizeof *grown)))
		return NULL;
	t->e = grown;
	e = &t->e[t->n];
	memset(e, 0, sizeof *e);
	if (!(e->key = strdup(key)))
		return NULL;
	t->n++;
	return e;
}

int ap_tpl_set(struct ap_tpl *t, const char *key, const char *fmt, ...)
{
	struct entry *e;
	va_list ap;
	char *s = NULL;
	int n;

	va_start(ap, fmt);
	n = vasprintf(&s, fmt, ap);
	va_end(ap);
	if (n < 0 || !(e = find_or_add(t, key))) {
		if (n >= 0)
			free(s);
		t->oom = 1;
		return -1;
	}
	free(e->str);
	e->str = s;
	return 0;
}

struct ap_tpl *ap_tpl_add(struct ap_tpl *t, const char *key)
{
	struct entry *e = find_or_add(t, key);
	struct ap_tpl **grown, *item;

	if (!e || e->str || !(item = ap_tpl_new())) {
		t->oom = 1;
		return NULL;
	}
	if (!(grown = realloc(e->item, (e->nitems + 1) * sizeof *grown))) {
		ap_tpl_free(item);
		t->oom = 1;
		return NULL;
	}
	e->item = grown;
	e->item[e->nitems++] = item;
	return item;
}

/* --- rendering --------------------------------------------------------------------- */

struct render {
	const char *text, *name;
	const struct ap_tpl *stack[MAX_DEPTH];
	int depth;
	struct ap_buf *out;
	struct ap_diag *diag;
	enum ap_status st;
};

static int line_of(const struct render *r, const char *p)
{
	const char *q;
	int line = 1;

	for (q = r->text; q < p; q++)
		line += *q == '\n';
	return line;
}

static void fail(struct render *r, const char *at, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static void fail(struct render *r, const char *at, const char *fmt, ...)
{
	char msg[AP_DIAG_MAX / 2];
	va_list ap;

	if (r->st != AP_OK)
		return;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	r->st = ap_diag_set_at(r->diag, AP_EINVAL, r->name, line_of(r, at), "%s", msg);
}

static const struct entry *lookup(const struct render *r, const char *key)
{
	int i;

	for (i = r->depth - 1; i >= 0; i--) {
		const struct entry *e = find(r->stack[i], key);

		if (e)
			return e;
	}
	return NULL;
}

struct tag {
	const char *start, *end; /* the whole tag, "{{" to "}}" */
	char kind;               /* 0 variable, '{' raw, '#', '^', '/', '!' */
	char key[64];
};

/* Find the next tag at or after 'p'; returns 0 if there is none, -1 on a bad tag. */
static int next_tag(struct render *r, const char *p, const char *limit, struct tag *t)
{
	const char *open = strstr(p, "{{"), *k, *close;
	size_t len;

	if (!open || open >= limit)
		return 0;
	t->start = open;
	k = open + 2;
	t->kind = (*k == '{' || *k == '#' || *k == '^' || *k == '/' || *k == '!') ? *k++ : 0;
	close = strstr(k, t->kind == '{' ? "}}}" : "}}");
	if (!close || close >= limit) {
		fail(r, open, "unclosed tag '{{' (expected '}}')");
		return -1;
	}
	t->end = close + (t->kind == '{' ? 3 : 2);
	while (*k == ' ')
		k++;
	len = (size_t)(close - k);
	while (len > 0 && k[len - 1] == ' ')
		len--;
	if (t->kind != '!' && (len == 0 || len >= sizeof t->key)) {
		fail(r, open, "a tag needs a name of 1 to 63 characters");
		return -1;
	}
	snprintf(t->key, sizeof t->key, "%.*s", (int)len, k);
	return 1;
}

/* The {{/key}} that closes the section opened by 'open'; NULL (and an error) if none. */
static const char *section_end(struct render *r, const struct tag *open, const char *limit, struct tag *close)
{
	const char *p = open->end;
	int depth = 1, rc;

	while ((rc = next_tag(r, p, limit, close)) == 1) {
		if (close->kind == '#' || close->kind == '^')
			depth++;
		else if (close->kind == '/' && --depth == 0) {
			if (strcmp(close->key, open->key) != 0) {
				fail(r, close->start, "'{{/%s}}' closes a different section", close->key);
				return NULL;
			}
			return close->start;
		}
		p = close->end;
	}
	if (rc == 0)
		fail(r, open->start, "section '%s' is never closed", open->key);
	return NULL;
}

static void render_span(struct render *r, const char *p, const char *limit);

static void render_section(struct render *r, const struct tag *t, const char *body_end)
{
	const struct entry *e = lookup(r, t->key);
	int truthy = e && (e->str ? e->str[0] != '\0' : e->nitems > 0);
	size_t i;

	if (t->kind == '^') {
		if (!truthy)
			render_span(r, t->end, body_end);
		return;
	}
	if (!truthy)
		return;
	if (e->str) {
		render_span(r, t->end, body_end);
		return;
	}
	if (r->depth == MAX_DEPTH) {
		fail(r, t->start, "sections nested too deeply at '%s'", t->key);
		return;
	}
	for (i = 0; i < e->nitems && r->st == AP_OK; i++) {
		r->stack[r->depth++] = e->item[i];
		render_span(r, t->end, body_end);
		r->depth--;
	}
}

static void render_span(struct render *r, const char *p, const char *limit)
{
	struct tag t, close;
	const char *body_end;
	const struct entry *e;
	int rc;

	while (r->st == AP_OK && (rc = next_tag(r, p, limit, &t)) == 1) {
		ap_buf_add(r->out, p, (size_t)(t.start - p));
		p = t.end;
		switch (t.kind) {
		case '!':
			break;
		case '#':
		case '^':
			if (!(body_end = section_end(r, &t, limit, &close)))
				return;
			render_section(r, &t, body_end);
			p = close.end;
			break;
		case '/':
			fail(r, t.start, "'{{/%s}}' closes no open section", t.key);
			return;
		default:
			e = lookup(r, t.key);
			if (!e || !e->str) {
				if (e)
					fail(r, t.start, "'%s' is a list, not a value", t.key);
				else
					fail(r, t.start, "undefined name '%s'", t.key);
				return;
			}
			if (t.kind == '{')
				ap_buf_add(r->out, e->str, strlen(e->str));
			else
				ap_buf_add_html(r->out, e->str);
		}
	}
	if (r->st == AP_OK && rc == 0)
		ap_buf_add(r->out, p, (size_t)(limit - p));
}

static int any_oom(const struct ap_tpl *t)
{
	size_t i, k;

	if (t->oom)
		return 1;
	for (i = 0; i < t->n; i++)
		for (k = 0; k < t->e[i].nitems; k++)
			if (any_oom(t->e[i].item[k]))
				return 1;
	return 0;
}

enum ap_status ap_tpl_render(const char *text, const char *name, const struct ap_tpl *data,
                             struct ap_buf *out, struct ap_diag *diag)
{
	struct render r;

	if (any_oom(data))
		return ap_diag_set(diag, AP_ENOMEM, "out of memory building the data for %s", name);
	memset(&r, 0, sizeof r);
	r.text = text;
	r.name = name;
	r.stack[0] = data;
	r.depth = 1;
	r.out = out;
	r.diag = diag;
	r.st = AP_OK;
	render_span(&r, text, text + strlen(text));
	if (r.st == AP_OK && out->oom)
		r.st = ap_diag_set(diag, AP_ENOMEM, "out of memory rendering %s", name);
	return r.st;
}
