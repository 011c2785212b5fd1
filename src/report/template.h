/* template.h: a small Mustache-like template engine for the HTML report.
 *   {{name}}     the value, HTML-escaped (every inserted string is escaped)
 *   {{{name}}}   the value as it is: only for trusted text the program made (the CSS)
 *   {{#name}}..{{/name}}  a list: once per item, with the item's keys in scope;
 *                         a string: once if it is non-empty
 *   {{^name}}..{{/name}}  once if 'name' is missing, empty or an empty list
 *   {{! comment }}
 * A {{name}} that is not defined anywhere in scope is an error (a typo in a template
 * must not vanish silently); a section of a missing name is simply false. */
#ifndef AP_TEMPLATE_H
#define AP_TEMPLATE_H

#include <stddef.h>

#include "status.h"

/* A growing text buffer; 'oom' is set (and further appends dropped) if memory runs out. */
struct ap_buf {
	char *p;
	size_t n, cap;
	int oom;
};

void ap_buf_init(struct ap_buf *b);
void ap_buf_free(struct ap_buf *b);
void ap_buf_add(struct ap_buf *b, const char *s, size_t n);
void ap_buf_addf(struct ap_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Append 's' with & < > " ' escaped for HTML text and attribute values (ap_text_xml, as
 * character data: what HTML and XML cannot hold as U+FFFD). */
void ap_buf_add_html(struct ap_buf *b, const char *s);

/* The data a template is rendered from: an object of named strings and lists of objects. */
struct ap_tpl;

struct ap_tpl *ap_tpl_new(void);
void ap_tpl_free(struct ap_tpl *t);  /* NULL is fine */

/* Set 'key' to a printf-formatted string (replacing an earlier value). Returns 0, or -1
 * when out of memory (the object is then marked and rendering it fails). */
int ap_tpl_set(struct ap_tpl *t, const char *key, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Append a new, empty object to the list 'key' (created on first use) and return it,
 * owned by 't'; NULL when out of memory. */
struct ap_tpl *ap_tpl_add(struct ap_tpl *t, const char *key);

/* Render 'text' (named 'name' in messages) with 'data' into 'out'. Errors (AP_EINVAL)
 * read "name:line: ..." for an unclosed or mismatched section or an undefined name;
 * AP_ENOMEM when out of memory. */
enum ap_status ap_tpl_render(const char *text, const char *name, const struct ap_tpl *data,
                             struct ap_buf *out, struct ap_diag *diag);

#endif
