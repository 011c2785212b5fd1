/* curve_write.c: a thrust curve written as RASP .eng, RockSim .rse or CSV, with every
 * number in the fewest digits that read back to the same double (see curve.h), and the
 * exact decimal formatting the readers' unit shifts rely on (curve_io.h). */
#include <config.h>

#include "curve.h"
#include "curve_io.h"
#include "text.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void curve_num_format(char *buf, double v, int shift)
{
	char tmp[CURVE_NUM_MAX], digits[24];
	const char *e;
	double back;
	int p, x, nd = 0, i, k = 0;
	const char *q;

	if (v == 0 || !isfinite(v)) {
		snprintf(buf, CURVE_NUM_MAX, "%s", v == 0 ? "0" : "nan");
		return;
	}
	for (p = 1; p <= 17; p++) {
		snprintf(tmp, sizeof tmp, "%.*e", p - 1, v);
		if (curve_num_parse(tmp, 0, &back) == 0 && back == v)
			break;
	}
	/* tmp is "[-]d.ddde[+-]xx": its digits and the decimal exponent of the first */
	e = strchr(tmp, 'e');
	x = atoi(e + 1) + shift;
	for (q = tmp; q < e; q++)
		if (*q >= '0' && *q <= '9')
			digits[nd++] = *q;
	while (nd > 1 && digits[nd - 1] == '0')
		nd--;
	digits[nd] = '\0';
	if (tmp[0] == '-')
		buf[k++] = '-';
	if (x >= -5 && x < 16) {
		if (x < 0) {
			buf[k++] = '0', buf[k++] = '.';
			for (i = -1; i > x; i--)
				buf[k++] = '0';
			for (i = 0; i < nd; i++)
				buf[k++] = digits[i];
		} else {
			for (i = 0; i <= x; i++)
				buf[k++] = i < nd ? digits[i] : '0';
			if (nd > x + 1) {
				buf[k++] = '.';
				for (i = x + 1; i < nd; i++)
					buf[k++] = digits[i];
			}
		}
		buf[k] = '\0';
		return;
	}
	buf[k++] = digits[0];
	if (nd > 1) {
		buf[k++] = '.';
		for (i = 1; i < nd; i++)
			buf[k++] = digits[i];
	}
	snprintf(buf + k, (size_t)(CURVE_NUM_MAX - k), "e%d", x);
}

/* A growing output text. */
struct wbuf {
	char *s;
	size_t n, cap;
	int nomem;
};

/* Append printf-style to 'w' (sets w->nomem on failure). */
static void wb_printf(struct wbuf *w, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void wb_printf(struct wbuf *w, const char *fmt, ...)
{
	va_list ap;
	int len;

	if (w->nomem)
		return;
	va_start(ap, fmt);
	len = vsnprintf(NULL, 0, fmt, ap);
	va_end(ap);
	if (len < 0) {
		w->nomem = 1;
		return;
	}
	if (w->n + (size_t)len + 1 > w->cap) {
		size_t cap = w->cap ? w->cap : 4096;
		char *s;

		while (w->n + (size_t)len + 1 > cap)
			cap *= 2;
		s = realloc(w->s, cap);
		if (!s) {
			w->nomem = 1;
			return;
		}
		w->s = s;
		w->cap = cap;
	}
	va_start(ap, fmt);
	vsnprintf(w->s + w->n, w->cap - w->n, fmt, ap);
	va_end(ap);
	w->n += (size_t)len;
}

/* Append 'v' times 10^'shift' (see curve_num_format). */
static void wb_num(struct wbuf *w, double v, int shift)
{
	char b[CURVE_NUM_MAX];

	curve_num_format(b, v, shift);
	wb_printf(w, "%s", b);
}

/* The first point a format writes: the implicit (0, 0) is left out unless it starts a
 * step at ignition (then "0 0" must be there for the step to read back). */
static size_t first_written(const struct ap_curve *c)
{
	return c->f[0] == 0 && c->t[1] > 0 ? 1 : 0;
}

/* A RASP field: blanks and ';' would split it or end the line, so they become '-'. */
static void eng_field(struct wbuf *w, const char *s)
{
	char b[64];
	size_t i;

	ap_text_copy(b, sizeof b, s);
	for (i = 0; b[i]; i++)
		if (b[i] == ' ' || b[i] == '\t' || b[i] == ';' || b[i] == '\r' || b[i] == '\n')
			b[i] = '-';
	wb_printf(w, "%s", b);
}

/* An .eng needs every header field: AP_EINVAL naming those missing. */
static enum ap_status eng_check(const struct ap_curve *c, struct ap_diag *diag)
{
	char missing[200] = "";
	size_t n = 0;

#define MISSING(cond, what) \
	if (cond) \
		n += (size_t)snprintf(missing + n, sizeof missing - n, "%s" what, n ? ", " : "")
	MISSING(!c->name[0], "name");
	MISSING(!(c->diameter > 0), "diameter");
	MISSING(!(c->length > 0), "length");
	MISSING(!c->delays[0], "delays");
	MISSING(!(c->m_prop > 0), "propellant mass");
	MISSING(!(c->m_total > 0), "total mass");
	MISSING(!c->manufacturer[0], "manufacturer");
#undef MISSING
	if (n)
		return ap_diag_set(diag, AP_EINVAL, "an .eng file needs all seven header fields; this curve has no %s",
		                   missing);
	return AP_OK;
}

/* RASP .eng. */
static void write_eng(struct wbuf *w, const struct ap_curve *c)
{
	size_t i;

	wb_printf(w, "; thrust curve written by apogee\n");
	eng_field(w, c->name);
	wb_printf(w, " ");
	wb_num(w, c->diameter, 3);
	wb_printf(w, " ");
	wb_num(w, c->length, 3);
	wb_printf(w, " ");
	eng_field(w, c->delays);
	wb_printf(w, " ");
	wb_num(w, c->m_prop, 0);
	wb_printf(w, " ");
	wb_num(w, c->m_total, 0);
	wb_printf(w, " ");
	eng_field(w, c->manufacturer);
	wb_printf(w, "\n");
	for (i = first_written(c); i < c->n; i++) {
		wb_num(w, c->t[i], 0);
		wb_printf(w, " ");
		wb_num(w, c->f[i], 0);
		wb_printf(w, "\n");
	}
}

/* A CSV metadata line for a number given (> 0), times 10^'shift'. */
static void csv_meta_num(struct wbuf *w, const char *key, double v, int shift)
{
	if (!(v > 0))
		return;
	wb_printf(w, "# %s: ", key);
	wb_num(w, v, shift);
	wb_printf(w, "\n");
}

/* CSV in the table convention, the header fields as "# key: value" lines. */
static void write_csv(struct wbuf *w, const struct ap_curve *c)
{
	size_t i;

	wb_printf(w, "# thrust curve written by apogee\n");
	if (c->name[0])
		wb_printf(w, "# motor: %s\n", c->name);
	if (c->manufacturer[0])
		wb_printf(w, "# manufacturer: %s\n", c->manufacturer);
	if (c->delays[0])
		wb_printf(w, "# delays: %s\n", c->delays);
	csv_meta_num(w, "diameter (mm)", c->diameter, 3);
	csv_meta_num(w, "length (mm)", c->length, 3);
	csv_meta_num(w, "propellant (kg)", c->m_prop, 0);
	csv_meta_num(w, "total (kg)", c->m_total, 0);
	csv_meta_num(w, "throat diameter (mm)", c->throat_diameter, 3);
	csv_meta_num(w, "exit diameter (mm)", c->exit_diameter, 3);
	wb_printf(w, "time (s),thrust (N)\n");
	for (i = first_written(c); i < c->n; i++) {
		wb_num(w, c->t[i], 0);
		wb_printf(w, ",");
		wb_num(w, c->f[i], 0);
		wb_printf(w, "\n");
	}
}

static void wb_put(void *w, const char *p, size_t n)
{
	wb_printf(w, "%.*s", (int)n, p);
}

/* An XML attribute value, escaped (ap_text_xml: tabs and line ends too, which XML would
 * turn into blanks). U+FFFE and U+FFFF, which the readers' UTF-8 lets through but XML 1.0
 * has no place for, become U+FFFD, the replacement character: the file is well-formed,
 * and reads back (the other readers refuse control characters and surrogates, the rest of
 * what XML excludes). */
static void xml_att(struct wbuf *w, const char *name, const char *v)
{
	wb_printf(w, " %s=\"", name);
	ap_text_xml(v, AP_XML_ATTR, wb_put, w);
	wb_printf(w, "\"");
}

/* A number attribute when given (> 0), times 10^'shift'. */
static void xml_num(struct wbuf *w, const char *name, double v, int shift)
{
	char b[CURVE_NUM_MAX];

	if (!(v > 0))
		return;
	curve_num_format(b, v, shift);
	wb_printf(w, " %s=\"%s\"", name, b);
}

/* RockSim .rse: one engine. Every point is written, (0, 0) too, so a mass at t = 0 is kept. */
static void write_rse(struct wbuf *w, const struct ap_curve *c)
{
	char delays[64];
	size_t i;

	ap_text_copy(delays, sizeof delays, c->delays);
	for (i = 0; delays[i]; i++)
		if (delays[i] == '-')
			delays[i] = ',';
	wb_printf(w, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- thrust curve written by apogee -->\n");
	wb_printf(w, "<engine-database>\n  <engine-list>\n    <engine");
	xml_att(w, "code", c->name);
	if (c->manufacturer[0])
		xml_att(w, "mfg", c->manufacturer);
	if (delays[0])
		xml_att(w, "delays", delays);
	xml_num(w, "dia", c->diameter, 3);
	xml_num(w, "len", c->length, 3);
	xml_num(w, "initWt", c->m_total, 3);
	xml_num(w, "propWt", c->m_prop, 3);
	xml_num(w, "throatDia", c->throat_diameter, 3);
	xml_num(w, "exitDia", c->exit_diameter, 3);
	xml_num(w, "Itot", c->total_impulse, 0);
	xml_num(w, "avgThrust", ap_curve_average(c), 0);
	xml_num(w, "peakThrust", c->peak, 0);
	xml_num(w, "burn-time", c->burn_time, 0);
	wb_printf(w, " auto-calc-mass=\"%d\" auto-calc-cg=\"1\">\n      <data>\n", c->mass ? 0 : 1);
	for (i = 0; i < c->n; i++) {
		wb_printf(w, "        <eng-data t=\"");
		wb_num(w, c->t[i], 0);
		wb_printf(w, "\" f=\"");
		wb_num(w, c->f[i], 0);
		if (c->mass) {
			wb_printf(w, "\" m=\"");
			wb_num(w, c->mass[i], 3);
		}
		wb_printf(w, "\"/>\n");
	}
	wb_printf(w, "      </data>\n    </engine>\n  </engine-list>\n</engine-database>\n");
}

enum ap_status ap_curve_write(const struct ap_curve *c, enum ap_curve_format fmt, char **out, size_t *len,
                              struct ap_diag *diag)
{
	struct wbuf w = { NULL, 0, 0, 0 };
	enum ap_status st;

	*out = NULL;
	if (len)
		*len = 0;
	if (c->n < 2 || !c->t || !c->f)
		return ap_diag_set(diag, AP_EINVAL, "the thrust curve has no points to write");
	if (fmt == AP_CURVE_ENG && (st = eng_check(c, diag)) != AP_OK)
		return st;
	if (fmt == AP_CURVE_RSE && !c->name[0])
		return ap_diag_set(diag, AP_EINVAL, "an .rse file needs the motor's name (its code)");
	if (fmt == AP_CURVE_ENG)
		write_eng(&w, c);
	else if (fmt == AP_CURVE_RSE)
		write_rse(&w, c);
	else
		write_csv(&w, c);
	if (w.nomem || !w.s) {
		free(w.s);
		return ap_diag_set(diag, AP_ENOMEM, "out of memory writing a thrust curve");
	}
	*out = w.s;
	if (len)
		*len = w.n;
	return AP_OK;
}
