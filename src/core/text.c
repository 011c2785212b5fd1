/* text.c: bounded reading of input files, UTF-8 checks and cuts, durations in words
 * (see text.h). */
#include <config.h>

#include "text.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *file_kind(mode_t mode)
{
	if (S_ISDIR(mode)) return "a folder";
	if (S_ISCHR(mode)) return "a character device";
	if (S_ISBLK(mode)) return "a block device";
	if (S_ISFIFO(mode)) return "a FIFO";
	if (S_ISSOCK(mode)) return "a socket";
	return "not a plain file";
}

/* Read 'fd' to its end into a growing buffer; more than 'max' bytes is an error (a file
 * that grew after fstat). Returns 0, -1 with errno set, or 1 when over 'max'. */
static int read_all(int fd, size_t hint, size_t max, char **data, size_t *len)
{
	size_t cap = (hint < max ? hint : max) + 1, n = 0;
	char *buf = malloc(cap + 1), *p;
	ssize_t got;

	if (!buf)
		return -1;
	for (;;) {
		if (n == cap) {
			if (cap > max)
				break;
			cap = cap * 2 > max + 1 ? max + 1 : cap * 2;
			if (!(p = realloc(buf, cap + 1)))
				goto fail;
			buf = p;
		}
		got = read(fd, buf + n, cap - n);
		if (got < 0 && errno == EINTR)
			continue;
		if (got < 0)
			goto fail;
		if (got == 0)
			break;
		n += (size_t)got;
	}
	if (n > max) {
		free(buf);
		return 1;
	}
	buf[n] = '\0';
	*data = buf;
	*len = n;
	return 0;
fail:
	free(buf);
	return -1;
}

enum ap_status ap_text_read_file(const char *path, size_t max, char **data, size_t *len,
                                 struct ap_diag *diag)
{
	struct stat st;
	int fd, rc, err;

	*data = NULL;
	*len = 0;
	/* O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below. */
	fd = open(path, O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
	if (fd < 0) {
		err = errno;
		return ap_diag_set(diag, AP_EDATA, "%s: cannot open: %s", path, strerror(err));
	}
	if (fstat(fd, &st) != 0) {
		err = errno;
		close(fd);
		return ap_diag_set(diag, AP_EDATA, "%s: cannot read: %s", path, strerror(err));
	}
	if (!S_ISREG(st.st_mode)) {
		close(fd);
		return ap_diag_set(diag, AP_EDATA, "%s: not a regular file (%s)", path, file_kind(st.st_mode));
	}
	if ((unsigned long long)st.st_size > max) {
		close(fd);
		return ap_diag_set(diag, AP_EDATA, "%s: %lld bytes is more than an input file may hold (%zu bytes)",
		                   path, (long long)st.st_size, max);
	}
	rc = read_all(fd, (size_t)st.st_size, max, data, len);
	err = errno;
	close(fd);
	if (rc > 0)
		return ap_diag_set(diag, AP_EDATA, "%s: grew past %zu bytes while being read", path, max);
	if (rc < 0 && err == ENOMEM)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory reading %s", path);
	if (rc < 0)
		return ap_diag_set(diag, AP_EDATA, "%s: read error: %s", path, strerror(err));
	return AP_OK;
}

/* The length of the valid UTF-8 character at 's' (at most 'len' bytes), or 0. */
static size_t utf8_char(const unsigned char *s, size_t len)
{
	unsigned c = s[0];
	size_t n, i;
	unsigned long cp;

	if (c < 0x80)
		return 1;
	if (c >= 0xc2 && c <= 0xdf)
		n = 2, cp = c & 0x1f;
	else if (c >= 0xe0 && c <= 0xef)
		n = 3, cp = c & 0x0f;
	else if (c >= 0xf0 && c <= 0xf4)
		n = 4, cp = c & 0x07;
	else
		return 0;
	if (len < n)
		return 0;
	for (i = 1; i < n; i++) {
		if ((s[i] & 0xc0) != 0x80)
			return 0;
		cp = cp << 6 | (s[i] & 0x3f);
	}
	/* overlong forms, UTF-16 surrogates and code points past U+10FFFF */
	if ((n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000) || (cp >= 0xd800 && cp <= 0xdfff) || cp > 0x10ffff)
		return 0;
	return n;
}

void ap_text_xml(const char *s, enum ap_xml_mode mode, ap_text_put_fn put, void *user)
{
	static const char fffd[] = "\xef\xbf\xbd";
	const unsigned char *p = (const unsigned char *)(s ? s : ""), *run = p;

	while (*p) {
		const char *rep = NULL;
		size_t n = 1;

		if (*p < 0x80) {
			switch (*p) {
			case '&': rep = "&amp;"; break;
			case '<': rep = "&lt;"; break;
			case '>': rep = "&gt;"; break;
			case '"': rep = "&quot;"; break;
			case '\'': rep = "&#39;"; break;
			case '\r': rep = "&#13;"; break;
			case '\t': rep = mode == AP_XML_ATTR ? "&#9;" : NULL; break;
			case '\n': rep = mode == AP_XML_ATTR ? "&#10;" : NULL; break;
			default: rep = *p < 0x20 || *p == 0x7f ? fffd : NULL;
			}
		} else if ((n = utf8_char(p, 4)) == 0 || (n == 3 && p[0] == 0xef && p[1] == 0xbf && p[2] >= 0xbe)) {
			rep = fffd; /* utf8_char stops at the NUL: it never reads past the string */
			n = 1;
			while ((p[n] & 0xc0) == 0x80)
				n++;
		}
		if (rep) {
			if (p > run)
				put(user, (const char *)run, (size_t)(p - run));
			put(user, rep, strlen(rep));
			run = p + n;
		}
		p += n;
	}
	if (p > run)
		put(user, (const char *)run, (size_t)(p - run));
}

size_t ap_text_utf8_prefix(const char *s, size_t len)
{
	size_t i = 0, n;

	while (i < len && (n = utf8_char((const unsigned char *)s + i, len - i)) != 0)
		i += n;
	return i;
}

enum ap_status ap_text_check(const char *path, const char *data, size_t len, struct ap_diag *diag)
{
	const unsigned char *s = (const unsigned char *)data;
	size_t i = 0, line_start = 0, n;
	int line = 1;

	while (i < len) {
		unsigned c = s[i];

		if (c == '\n') {
			line++;
			line_start = ++i;
			continue;
		}
		if (c == 0)
			return ap_diag_set_at(diag, AP_EDATA, path, line, "NUL byte in column %zu (this is not a text file)",
			                      i - line_start + 1);
		if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f)
			return ap_diag_set_at(diag, AP_EDATA, path, line, "control character 0x%02x in column %zu", c,
			                      i - line_start + 1);
		if ((n = utf8_char(s + i, len - i)) == 0)
			return ap_diag_set_at(diag, AP_EDATA, path, line, "invalid UTF-8: byte 0x%02x in column %zu", c,
			                      i - line_start + 1);
		if (n >= 3) { /* the noncharacters: Unicode's "never interchanged" code points */
			unsigned long cp = n == 3 ? (c & 0x0fUL) << 12 | (s[i + 1] & 0x3fUL) << 6 | (s[i + 2] & 0x3fUL)
			                          : (c & 0x07UL) << 18 | (s[i + 1] & 0x3fUL) << 12 |
			                                (s[i + 2] & 0x3fUL) << 6 | (s[i + 3] & 0x3fUL);

			if ((cp >= 0xfdd0 && cp <= 0xfdef) || (cp & 0xfffe) == 0xfffe)
				return ap_diag_set_at(diag, AP_EDATA, path, line,
				                      "noncharacter U+%04lX in column %zu (Unicode reserves it; PDF, SVG and "
				                      "XML cannot hold it)", cp, i - line_start + 1);
		}
		i += n;
	}
	return AP_OK;
}

size_t ap_text_copy(char *dst, size_t size, const char *src)
{
	size_t len = strlen(src), n = len;

	if (size == 0)
		return len;
	if (n >= size) {
		n = size - 1;
		/* step back over continuation bytes to the start of the character that is cut */
		while (n > 0 && ((unsigned char)src[n] & 0xc0) == 0x80)
			n--;
	}
	memcpy(dst, src, n);
	dst[n] = '\0';
	return len;
}

void ap_text_duration(char *buf, size_t size, double s)
{
	const double ten_years = 10 * 365.25 * 86400;

	if (isnan(s))
		snprintf(buf, size, "unknown");
	else if (s >= ten_years)
		snprintf(buf, size, "more than 10 years");
	else if (s < 0.0005)
		snprintf(buf, size, "0 ms");
	else if (s < 1)
		snprintf(buf, size, "%.0f ms", s * 1000);
	else if (s < 60)
		snprintf(buf, size, "%.1f s", s);
	else if (s < 3600)
		snprintf(buf, size, "%d min %d s", (int)(s / 60), (int)fmod(s, 60));
	else
		snprintf(buf, size, "%ld h %d min", (long)(s / 3600), (int)fmod(s / 60, 60));
}
