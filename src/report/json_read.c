/* json_read.c: a strict JSON reader flattening a document into its scalar leaves (see
 * json_read.h). Recursive descent over the text, one path buffer extended and cut back as
 * the parser enters and leaves members. */
#include <config.h>

#include "json_read.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_DEPTH 64
#define MAX_PATH 4096

struct parser {
	const char *s, *end;
	int line;
	struct ap_jdoc *doc;
	char path[MAX_PATH];
	size_t plen;
	char *err;
	size_t errsize;
	int failed;
};

static int fail(struct parser *p, const char *fmt, ...)
{
	va_list ap;
	int n;

	if (p->failed)
		return -1;
	p->failed = 1;
	n = snprintf(p->err, p->errsize, "line %d: ", p->line);
	if (n < 0 || (size_t)n >= p->errsize)
		return -1;
	va_start(ap, fmt);
	vsnprintf(p->err + n, p->errsize - (size_t)n, fmt, ap);
	va_end(ap);
	return -1;
}

static void skip_ws(struct parser *p)
{
	while (p->s < p->end && (*p->s == ' ' || *p->s == '\t' || *p->s == '\n' || *p->s == '\r')) {
		if (*p->s == '\n')
			p->line++;
		p->s++;
	}
}

/* What the parser sees, for messages: "'x'" or "the end of the text". */
static const char *seen(const struct parser *p, char *buf, size_t size)
{
	if (p->s >= p->end)
		return "the end of the text";
	if ((unsigned char)*p->s < 0x20 || (unsigned char)*p->s >= 0x7f)
		snprintf(buf, size, "byte 0x%02x", (unsigned char)*p->s);
	else
		snprintf(buf, size, "'%c'", *p->s);
	return buf;
}

static int add_leaf(struct parser *p, enum ap_jtype type, double num, char *str, int line)
{
	struct ap_jdoc *d = p->doc;
	struct ap_jleaf *l;

	if (d->n == d->cap) {
		size_t cap = d->cap ? 2 * d->cap : 64;
		struct ap_jleaf *nl = realloc(d->leaf, cap * sizeof *nl);

		if (!nl) {
			free(str);
			return fail(p, "out of memory");
		}
		d->leaf = nl, d->cap = cap;
	}
	l = &d->leaf[d->n];
	if (!(l->path = malloc(p->plen + 1))) {
		free(str);
		return fail(p, "out of memory");
	}
	memcpy(l->path, p->path, p->plen);
	l->path[p->plen] = '\0';
	l->type = type, l->num = num, l->str = str, l->line = line;
	d->n++;
	return 0;
}

static void put_utf8(char *o, size_t *n, uint32_t c)
{
	if (c < 0x80) {
		o[(*n)++] = (char)c;
	} else if (c < 0x800) {
		o[(*n)++] = (char)(0xc0 | c >> 6);
		o[(*n)++] = (char)(0x80 | (c & 0x3f));
	} else if (c < 0x10000) {
		o[(*n)++] = (char)(0xe0 | c >> 12);
		o[(*n)++] = (char)(0x80 | (c >> 6 & 0x3f));
		o[(*n)++] = (char)(0x80 | (c & 0x3f));
	} else {
		o[(*n)++] = (char)(0xf0 | c >> 18);
		o[(*n)++] = (char)(0x80 | (c >> 12 & 0x3f));
		o[(*n)++] = (char)(0x80 | (c >> 6 & 0x3f));
		o[(*n)++] = (char)(0x80 | (c & 0x3f));
	}
}

static int hex4(struct parser *p, uint32_t *v)
{
	int i;

	*v = 0;
	for (i = 0; i < 4; i++, p->s++) {
		char c = p->s < p->end ? *p->s : 0;

		*v <<= 4;
		if (c >= '0' && c <= '9')
			*v |= (uint32_t)(c - '0');
		else if (c >= 'a' && c <= 'f')
			*v |= (uint32_t)(c - 'a' + 10);
		else if (c >= 'A' && c <= 'F')
			*v |= (uint32_t)(c - 'A' + 10);
		else
			return fail(p, "expected four hexadecimal digits after \\u");
	}
	return 0;
}

/* A string at p->s (the opening quote) into a new buffer '*out'. */
static int string(struct parser *p, char **out)
{
	const char *q;
	char *o;
	size_t n = 0;

	p->s++;
	for (q = p->s; q < p->end && *q != '"'; q++)
		if (*q == '\\')
			q++;
	if (q >= p->end)
		return fail(p, "a string that does not end");
	/* escapes never lengthen the text: \uXXXX (6 bytes) makes at most 4 */
	if (!(o = malloc((size_t)(q - p->s) + 1)))
		return fail(p, "out of memory");
	while (*p->s != '"') {
		unsigned char c = (unsigned char)*p->s;

		if (c < 0x20) {
			free(o);
			return fail(p, "a control character (byte 0x%02x) inside a string", c);
		}
		if (c != '\\') {
			o[n++] = (char)c;
			p->s++;
			continue;
		}
		p->s++;
		switch (*p->s++) {
		case '"': o[n++] = '"'; break;
		case '\\': o[n++] = '\\'; break;
		case '/': o[n++] = '/'; break;
		case 'b': o[n++] = '\b'; break;
		case 'f': o[n++] = '\f'; break;
		case 'n': o[n++] = '\n'; break;
		case 'r': o[n++] = '\r'; break;
		case 't': o[n++] = '\t'; break;
		case 'u': {
			uint32_t u, lo;

			if (hex4(p, &u) != 0) {
				free(o);
				return -1;
			}
			if (u >= 0xd800 && u < 0xdc00) {
				if (p->end - p->s < 6 || p->s[0] != '\\' || p->s[1] != 'u') {
					free(o);
					return fail(p, "a lone high surrogate \\u%04X", (unsigned)u);
				}
				p->s += 2;
				if (hex4(p, &lo) != 0 || lo < 0xdc00 || lo >= 0xe000) {
					free(o);
					return fail(p, "a high surrogate not followed by a low one");
				}
				u = 0x10000 + ((u - 0xd800) << 10) + (lo - 0xdc00);
			} else if (u >= 0xdc00 && u < 0xe000) {
				free(o);
				return fail(p, "a lone low surrogate \\u%04X", (unsigned)u);
			}
			put_utf8(o, &n, u);
			break;
		}
		default:
			free(o);
			p->s--;
			return fail(p, "an unknown escape \\%c in a string", *p->s);
		}
	}
	p->s++;
	o[n] = '\0';
	*out = o;
	return 0;
}

/* RFC 8259's number grammar, then strtod on a copy (the text need not end in NUL). */
static int number(struct parser *p, double *x)
{
	const char *q = p->s;
	char buf[512], *e;

	if (q < p->end && *q == '-')
		q++;
	if (q < p->end && *q == '0')
		q++;
	else if (q < p->end && *q >= '1' && *q <= '9')
		while (q < p->end && *q >= '0' && *q <= '9')
			q++;
	else
		return fail(p, "a number without digits");
	if (q < p->end && *q == '.') {
		q++;
		if (q >= p->end || *q < '0' || *q > '9')
			return fail(p, "a number with no digit after its '.'");
		while (q < p->end && *q >= '0' && *q <= '9')
			q++;
	}
	if (q < p->end && (*q == 'e' || *q == 'E')) {
		q++;
		if (q < p->end && (*q == '+' || *q == '-'))
			q++;
		if (q >= p->end || *q < '0' || *q > '9')
			return fail(p, "a number with no digit in its exponent");
		while (q < p->end && *q >= '0' && *q <= '9')
			q++;
	}
	if ((size_t)(q - p->s) >= sizeof buf)
		return fail(p, "a number longer than %zu characters", sizeof buf - 1);
	memcpy(buf, p->s, (size_t)(q - p->s));
	buf[q - p->s] = '\0';
	errno = 0;
	*x = strtod(buf, &e);
	if (isinf(*x)) /* RFC 8259 allows it; a double cannot hold it, and inf would hide a change */
		return fail(p, "the number %s is out of range (beyond +-1.8e308)", buf);
	p->s = q;
	return 0;
}

static int literal(struct parser *p, const char *word)
{
	size_t n = strlen(word);

	if ((size_t)(p->end - p->s) < n || memcmp(p->s, word, n) != 0)
		return fail(p, "expected a value (a number, a string, true, false, null, '{' or '[')");
	p->s += n;
	return 0;
}

/* Extend the path by ".key" (or "key" at the top) or "[i]"; returns the old length. */
static int path_push(struct parser *p, const char *key, size_t index, size_t *old)
{
	int n;

	*old = p->plen;
	if (key)
		n = snprintf(p->path + p->plen, MAX_PATH - p->plen, "%s%s", p->plen ? "." : "", key);
	else
		n = snprintf(p->path + p->plen, MAX_PATH - p->plen, "[%zu]", index);
	if (n < 0 || (size_t)n >= MAX_PATH - p->plen)
		return fail(p, "a path longer than %d characters", MAX_PATH - 1);
	p->plen += (size_t)n;
	return 0;
}

static int value(struct parser *p, int depth);

/* After a member or an element: 1 at a ',' (another follows), 0 at 'close' (the end),
 * -1 (an error naming 'what') at anything else. */
static int next_item(struct parser *p, char close, const char *what)
{
	char tmp[16];

	skip_ws(p);
	if (p->s < p->end && (*p->s == ',' || *p->s == close))
		return *p->s++ == ',';
	return fail(p, "expected ',' or '%c' in %s, found %s", close, what, seen(p, tmp, sizeof tmp));
}

static int object(struct parser *p, int depth)
{
	char tmp[16];

	p->s++;
	skip_ws(p);
	if (p->s < p->end && *p->s == '}') {
		p->s++;
		return 0;
	}
	for (;;) {
		char *key;
		size_t old;
		int rc;

		skip_ws(p);
		if (p->s >= p->end || *p->s != '"')
			return fail(p, "expected a member's name in quotes, found %s", seen(p, tmp, sizeof tmp));
		if (string(p, &key) != 0)
			return -1;
		rc = path_push(p, key, 0, &old);
		free(key);
		if (rc != 0)
			return -1;
		skip_ws(p);
		if (p->s >= p->end || *p->s != ':')
			return fail(p, "expected ':' after a member's name, found %s", seen(p, tmp, sizeof tmp));
		p->s++;
		if (value(p, depth + 1) != 0)
			return -1;
		p->plen = old;
		if ((rc = next_item(p, '}', "an object")) <= 0)
			return rc;
	}
}

static int array(struct parser *p, int depth)
{
	size_t i;
	int rc;

	p->s++;
	skip_ws(p);
	if (p->s < p->end && *p->s == ']') {
		p->s++;
		return 0;
	}
	for (i = 0;; i++) {
		size_t old;

		if (path_push(p, NULL, i, &old) != 0 || value(p, depth + 1) != 0)
			return -1;
		p->plen = old;
		if ((rc = next_item(p, ']', "an array")) <= 0)
			return rc;
	}
}

static int value(struct parser *p, int depth)
{
	char *str, tmp[16];
	double x;
	int line;

	if (depth > MAX_DEPTH)
		return fail(p, "nesting deeper than %d levels", MAX_DEPTH);
	skip_ws(p);
	line = p->line;
	if (p->s >= p->end)
		return fail(p, "expected a value, found the end of the text");
	switch (*p->s) {
	case '{':
		return object(p, depth);
	case '[':
		return array(p, depth);
	case '"':
		return string(p, &str) != 0 ? -1 : add_leaf(p, AP_JSTR, 0, str, line);
	case 't':
		return literal(p, "true") != 0 ? -1 : add_leaf(p, AP_JBOOL, 1, NULL, line);
	case 'f':
		return literal(p, "false") != 0 ? -1 : add_leaf(p, AP_JBOOL, 0, NULL, line);
	case 'n':
		return literal(p, "null") != 0 ? -1 : add_leaf(p, AP_JNULL, 0, NULL, line);
	default:
		if (*p->s == '-' || (*p->s >= '0' && *p->s <= '9'))
			return number(p, &x) != 0 ? -1 : add_leaf(p, AP_JNUM, x, NULL, line);
		return fail(p, "expected a value (a number, a string, true, false, null, '{' or '['), found %s",
		            seen(p, tmp, sizeof tmp));
	}
}

int ap_json_read(const char *text, size_t len, struct ap_jdoc *doc, char *err, size_t errsize)
{
	struct parser p;
	char tmp[16];

	memset(doc, 0, sizeof *doc);
	memset(&p, 0, sizeof p);
	p.s = text, p.end = text + len, p.line = 1, p.doc = doc, p.err = err, p.errsize = errsize;
	if (errsize)
		err[0] = '\0';
	if (len >= 3 && memcmp(text, "\xef\xbb\xbf", 3) == 0)
		p.s += 3; /* a UTF-8 byte-order mark */
	if (value(&p, 0) == 0) {
		skip_ws(&p);
		if (p.s == p.end)
			return 0;
		fail(&p, "expected the end of the text after the value, found %s", seen(&p, tmp, sizeof tmp));
	}
	ap_jdoc_free(doc);
	return -1;
}

int ap_json_read_file(const char *path, struct ap_jdoc *doc, char *err, size_t errsize)
{
	FILE *f = fopen(path, "rb");
	char *text = NULL, msg[512];
	size_t n = 0, cap = 0;
	int rc;

	memset(doc, 0, sizeof *doc);
	if (!f) {
		snprintf(err, errsize, "%s: %s", path, strerror(errno));
		return -1;
	}
	for (;;) {
		size_t got;

		if (n == cap) {
			char *nt = realloc(text, cap = cap ? 2 * cap : 65536);

			if (!nt) {
				free(text);
				fclose(f);
				snprintf(err, errsize, "%s: out of memory", path);
				return -1;
			}
			text = nt;
		}
		got = fread(text + n, 1, cap - n, f);
		n += got;
		if (got == 0)
			break;
	}
	if (ferror(f)) {
		snprintf(err, errsize, "%s: %s", path, strerror(errno ? errno : EIO));
		fclose(f);
		free(text);
		return -1;
	}
	fclose(f);
	if ((rc = ap_json_read(text, n, doc, msg, sizeof msg)) != 0)
		snprintf(err, errsize, "%s:%s", path, msg + (strncmp(msg, "line ", 5) == 0 ? 5 : 0));
	free(text);
	return rc;
}

const struct ap_jleaf *ap_jdoc_get(const struct ap_jdoc *doc, const char *path)
{
	size_t i;

	for (i = 0; i < doc->n; i++)
		if (strcmp(doc->leaf[i].path, path) == 0)
			return &doc->leaf[i];
	return NULL;
}

int ap_jdoc_number(const struct ap_jdoc *doc, const char *path, double *x)
{
	const struct ap_jleaf *l = ap_jdoc_get(doc, path);

	if (!l || l->type != AP_JNUM)
		return -1;
	*x = l->num;
	return 0;
}

const char *ap_jdoc_string(const struct ap_jdoc *doc, const char *path)
{
	const struct ap_jleaf *l = ap_jdoc_get(doc, path);

	return l && l->type == AP_JSTR ? l->str : NULL;
}

void ap_jdoc_free(struct ap_jdoc *doc)
{
	size_t i;

	for (i = 0; i < doc->n; i++)
		free(doc->leaf[i].path), free(doc->leaf[i].str);
	free(doc->leaf);
	memset(doc, 0, sizeof *doc);
}
