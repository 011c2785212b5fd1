/* text.h: reading the text files apogee is given (definitions, motors, tables) with
 * bounds, checking them as UTF-8, cutting names at character boundaries, and a duration
 * in words. Every input is a regular file of at most AP_TEXT_MAX_FILE bytes: a device, a
 * FIFO or a folder is an error naming it, never an endless or empty read. */
#ifndef AP_TEXT_H
#define AP_TEXT_H

#include <stddef.h>

#include "status.h"

/* The largest definition, motor or table file apogee reads: 16 MiB. */
#define AP_TEXT_MAX_FILE ((size_t)16 << 20)

/* Read all of 'path' into a new NUL-terminated buffer '*data' ('*len' bytes, not counting
 * the NUL), which the caller frees. The file is opened once and checked through its
 * descriptor (no race between the check and the read): anything but a regular file, or a
 * file over 'max' bytes, is AP_EDATA naming 'path' and what it is. On error '*data' is
 * NULL. */
enum ap_status ap_text_read_file(const char *path, size_t max, char **data, size_t *len,
                                 struct ap_diag *diag);

/* Check that 'data' ('len' bytes) is text: valid UTF-8 (no overlong forms, surrogates or
 * code points above U+10FFFF) with no NUL or other control character except tab, CR and
 * LF, and no noncharacter (U+FDD0..U+FDEF, U+FFFE and U+FFFF in every plane: Cairo's
 * PDF and SVG text and XML refuse them). Errors are AP_EDATA reading "path:line: ..." with the byte and its column. */
enum ap_status ap_text_check(const char *path, const char *data, size_t len, struct ap_diag *diag);

/* The length of the longest prefix of 's' ('len' bytes) that is valid UTF-8 (len when
 * all of it is). This function can't fail. */
size_t ap_text_utf8_prefix(const char *s, size_t len);

/* Copy 'src' into 'dst' ('size' > 0 bytes) as snprintf("%s") would, but when it must be
 * cut, cut before the UTF-8 character that does not fit, never inside it. Returns
 * strlen(src): a value >= 'size' means the copy was cut. */
size_t ap_text_copy(char *dst, size_t size, const char *src);

/* Where ap_text_xml writes: 'n' bytes at 'p', to 'user'. */
typedef void (*ap_text_put_fn)(void *user, const char *p, size_t n);

/* How ap_text_xml escapes: for character data (AP_XML_TEXT: tab and line feed kept) or
 * for an attribute value (AP_XML_ATTR: tab and line feed as references too, which an
 * attribute's normalisation would turn into blanks). */
enum ap_xml_mode { AP_XML_TEXT, AP_XML_ATTR };

/* Write 's' (NULL reads as "") through 'put' as XML 1.0 (and HTML) text: & < > " ' as
 * &amp; &lt; &gt; &quot; &#39;, carriage return as &#13;, and whatever XML 1.0 cannot
 * hold (a control character other than tab, line feed and carriage return, DEL,
 * malformed UTF-8 with the continuation bytes after it, a surrogate, U+FFFE, U+FFFF) as
 * one U+FFFD, the replacement character. Plain runs are passed to 'put' whole. */
void ap_text_xml(const char *s, enum ap_xml_mode mode, ap_text_put_fn put, void *user);

/* A duration for people: "840 ms", "12.5 s", "2 min 5 s", "3 h 20 min"; "unknown" for
 * NaN, "more than 10 years" from 10 years up (and for +inf); a negative duration reads
 * as 0 ms. Never undefined, whatever 'seconds' is. */
void ap_text_duration(char *buf, size_t size, double seconds);

#endif
