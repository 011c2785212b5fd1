/* chart.c: drawing line and scatter charts with Cairo (see chart.h). A chart is drawn in
 * four steps: the furniture (title, axis labels, grid, ticks); the data (series and marker
 * shapes), on 'cr' and into an occupancy grid of one cell per user unit; the placement of
 * every label, the legend and the note in free space measured against that grid; and
 * then those texts, last and without halos, so no label covers data. */
#include <config.h>

#include "chart.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TITLE_SIZE 14.0
#define LABEL_SIZE 12.0
#define TICK_SIZE 10.5
#define NOTE_SIZE 10.5
#define PAD 8.0
#define CLEAR 1.5        /* room between a label and the data, user units */
#define INSET 2.0        /* room between a label and the frame */
#define APART 2.0        /* room between two labels */
#define SCAN 2.0         /* the step of the free-place search */
#define POINT_R 6.6      /* a marked point's circle with its stroke */
#define TEXT_RATIO 4.6   /* WCAG AA asks 4.5:1 of text; the margin survives 8-bit rounding */
#define LINE_RATIO 4.0   /* series on the dark theme: past WCAG's 3:1 for graphics, so they do not look dim */

/* --- colours and themes ----------------------------------------------------------------- */

void ap_colour_rgb(enum ap_colour c, double rgb[3])
{
	static const unsigned hex[AP_NCOLOURS] = {
		0x0072B2, 0xD55E00, 0x009E73, 0xE69F00, 0xCC79A7, 0x56B4E9, 0xF0E442, 0x000000, 0x6E6E6E
	};
	unsigned v = hex[(unsigned)c < AP_NCOLOURS ? c : AP_BLACK];

	rgb[0] = ((v >> 16) & 0xff) / 255.0;
	rgb[1] = ((v >> 8) & 0xff) / 255.0;
	rgb[2] = (v & 0xff) / 255.0;
}

static double linear(double c)
{
	return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

double ap_colour_luminance(const double rgb[3])
{
	return 0.2126 * linear(rgb[0]) + 0.7152 * linear(rgb[1]) + 0.0722 * linear(rgb[2]);
}

double ap_colour_contrast(const double a[3], const double b[3])
{
	double la = ap_colour_luminance(a), lb = ap_colour_luminance(b);

	return (fmax(la, lb) + 0.05) / (fmin(la, lb) + 0.05);
}

/* 'rgb' mixed towards black or white (whichever 'bg' is further from) until it reaches
 * 'ratio' against 'bg'; at worst it becomes black or white. */
static void mix_readable(const double in[3], const double bg[3], double ratio, double rgb[3])
{
	double to = ap_colour_luminance(bg) > 0.18 ? 0 : 1;
	int k, i;

	for (k = 0; k <= 100; k++) {
		for (i = 0; i < 3; i++)
			rgb[i] = in[i] + (to - in[i]) * k / 100.0;
		if (ap_colour_contrast(rgb, bg) >= ratio)
			return;
	}
}

void ap_colour_readable(enum ap_colour c, const double bg[3], double ratio, double rgb[3])
{
	double in[3];

	ap_colour_rgb(c, in);
	mix_readable(in, bg, ratio, rgb);
}

struct theme {
	double bg[3], text[3], tick[3], muted[3], grid[3], frame[3], rule[3];
	int dark;
};

static const struct theme light_theme = {
	{ 1, 1, 1 }, { 0.1, 0.1, 0.1 }, { 0.2, 0.2, 0.2 }, { 0.4, 0.4, 0.4 },
	{ 0.88, 0.88, 0.88 }, { 0.3, 0.3, 0.3 }, { 0.75, 0.75, 0.75 }, 0
};
/* the report page's dark background is #16181b; the charts sit a step lighter on it */
static const struct theme dark_theme = {
	{ 0.114, 0.125, 0.141 }, { 0.91, 0.91, 0.92 }, { 0.80, 0.81, 0.82 }, { 0.66, 0.67, 0.69 },
	{ 0.24, 0.255, 0.28 }, { 0.60, 0.62, 0.65 }, { 0.40, 0.42, 0.45 }, 1
};

void ap_chart_background(const struct ap_chart_style *style, double rgb[3])
{
	memcpy(rgb, (style && style->dark ? &dark_theme : &light_theme)->bg, 3 * sizeof *rgb);
}

/* The colour a series or marker line is drawn in: the palette's, lightened on dark. */
static void line_rgb(const struct theme *th, enum ap_colour c, double rgb[3])
{
	if (th->dark)
		ap_colour_readable(c, th->bg, LINE_RATIO, rgb);
	else
		ap_colour_rgb(c, rgb);
}

static void set_rgb(cairo_t *cr, const double rgb[3], double alpha)
{
	cairo_set_source_rgba(cr, rgb[0], rgb[1], rgb[2], alpha);
}

/* --- building a chart ---------------------------------------------------------------------- */

void ap_chart_init(struct ap_chart *c, const char *title, const char *xlabel, const char *ylabel)
{
	memset(c, 0, sizeof *c);
	c->title = title;
	c->x.label = xlabel;
	c->y.label = ylabel;
	c->x.min = c->x.max = c->y.min = c->y.max = NAN;
}

struct ap_series *ap_chart_add_series(struct ap_chart *c, enum ap_series_kind kind, const char *label,
                                      const double *x, const double *y, size_t n, enum ap_colour colour)
{
	struct ap_series *s;

	if (c->nseries == AP_CHART_MAX_SERIES)
		return NULL;
	s = &c->series[c->nseries++];
	*s = (struct ap_series){ label, x, y, n, kind, colour, 0 };
	return s;
}

struct ap_marker *ap_chart_add_marker(struct ap_chart *c, enum ap_marker_kind kind, double x, double y,
                                      const char *label, enum ap_colour colour)
{
	struct ap_marker *m;

	if (c->nmarkers == AP_CHART_MAX_MARKERS)
		return NULL;
	m = &c->marker[c->nmarkers++];
	*m = (struct ap_marker){ kind, x, y, label, colour };
	return m;
}

/* --- axis ranges ---------------------------------------------------------------------------- */

static int usable(double v, int log) { return isfinite(v) && (!log || v > 0); }

static void grow(double v, double *lo, double *hi)
{
	if (v < *lo)
		*lo = v;
	if (v > *hi)
		*hi = v;
}

/* The data span of one axis ('which' 0: x, 1: y) over the series and point markers. */
static void data_span(const struct ap_chart *c, int which, double *lo, double *hi)
{
	const struct ap_axis *ax = which ? &c->y : &c->x;
	size_t i, k;

	*lo = INFINITY;
	*hi = -INFINITY;
	for (i = 0; i < c->nseries; i++) {
		const struct ap_series *s = &c->series[i];

		for (k = 0; k < s->n; k++)
			if (usable(s->x[k], c->x.log) && usable(s->y[k], c->y.log))
				grow(which ? s->y[k] : s->x[k], lo, hi);
	}
	for (i = 0; i < c->nmarkers; i++) {
		const struct ap_marker *m = &c->marker[i];
		double v = which ? m->y : m->x;

		if ((m->kind == AP_MARK_POINT || m->kind == (which ? AP_MARK_HLINE : AP_MARK_VLINE)) &&
		    usable(v, ax->log) && *hi >= *lo)
			grow(v, lo, hi);
	}
	if (isfinite(ax->min))
		*lo = ax->min;
	if (isfinite(ax->max))
		*hi = ax->max;
}

/* Whether a drawn point (a scatter point or a marked point) lies within 1.5 % of 'span'
 * (decades on a log axis) of the axis end 'end', where the frame would cut it. */
static int point_near(const struct ap_chart *c, int which, double end, double span)
{
	int log = (which ? &c->y : &c->x)->log;
	size_t i, k;

#define NEAR(v) (usable(v, log) && fabs(log ? log10((v) / end) : (v) - end) < 0.015 * span)
	for (i = 0; i < c->nseries; i++) {
		const struct ap_series *s = &c->series[i];

		for (k = 0; s->kind != AP_SERIES_LINE && k < s->n; k++)
			if (NEAR(which ? s->y[k] : s->x[k]))
				return 1;
	}
	for (i = 0; i < c->nmarkers; i++)
		if (c->marker[i].kind == AP_MARK_POINT && NEAR(which ? c->marker[i].y : c->marker[i].x))
			return 1;
#undef NEAR
	return 0;
}

/* 'v' moved by 'f' of 'span' (decades on a log axis). */
static double shift(double v, double f, double span, int log)
{
	return log ? v * pow(10, f * span) : v + f * span;
}

/* The axis: nice ticks over the data, with 3 % of room where a point would sit on the
 * frame; an automatic end whose tick lies more than 6 % of the span past the data comes
 * in to 1.5 % (or the points' 3 %) past it, and an explicit end is exactly its value. */
static int axis_ticks(const struct ap_chart *c, int which, struct ap_ticks *t)
{
	const struct ap_axis *ax = which ? &c->y : &c->x;
	int auto_lo = !isfinite(ax->min), auto_hi = !isfinite(ax->max), rc;
	double lo, hi, span, plo, phi, lo_end, hi_end;

	data_span(c, which, &lo, &hi);
	if (!(hi > lo) || (ax->log && !(lo > 0)))
		return -1;
	span = ax->log ? log10(hi / lo) : hi - lo;
	plo = auto_lo && point_near(c, which, lo, span) ? 0.03 : 0;
	phi = auto_hi && point_near(c, which, hi, span) ? 0.03 : 0;
	rc = ax->log ? ap_ticks_log(shift(lo, -plo, span, 1), shift(hi, phi, span, 1), t)
	             : ap_ticks_linear(shift(lo, -plo, span, 0), shift(hi, phi, span, 0), 6, t);
	if (rc != 0)
		return -1;
	lo_end = shift(lo, auto_lo ? -fmax(plo, 0.015) : 0, span, ax->log);
	hi_end = shift(hi, auto_hi ? fmax(phi, 0.015) : 0, span, ax->log);
	ap_ticks_fit(t, lo_end, hi_end, auto_lo ? 0.06 : 0, auto_hi ? 0.06 : 0);
	/* the padding may leave a decade ticks every few decades would keep: not past the data */
	if (ax->log && (log10(lo / t->lo) >= 0.95 || log10(t->hi / hi) >= 0.95))
		ap_ticks_fit(t, lo_end, hi_end, log10(lo / t->lo) >= 0.95 ? 0 : 1, log10(t->hi / hi) >= 0.95 ? 0 : 1);
	return 0;
}

static double frac(const struct ap_ticks *t, double v)
{
	if (t->log)
		return (log10(v) - log10(t->lo)) / (log10(t->hi) - log10(t->lo));
	return (v - t->lo) / (t->hi - t->lo);
}

double ap_chart_px(const struct ap_chart_layout *l, double x)
{
	return l->left + frac(&l->xt, x) * (l->right - l->left);
}

double ap_chart_py(const struct ap_chart_layout *l, double y)
{
	return l->bottom - frac(&l->yt, y) * (l->bottom - l->top);
}

/* --- text ---------------------------------------------------------------------------------- */

/* One drawing of one chart. */
struct draw {
	cairo_t *cr;
	const struct ap_chart *c;
	struct ap_chart_layout *l;
	const struct theme *th;
	const struct ap_chart_style *style;
	double size;                /* the current font */
	int bold;
	struct ap_chart_grid grid;  /* the occupancy grid: one cell per user unit over the plot */
	struct memo {               /* the last leader counted: neighbouring candidates share it */
		double x0, y0, x1, y1;
		unsigned n, cap;        /* its count, exact below 'cap' */
	} memo;
	int soft;                   /* the fallback search: covering data costs, not forbids */
};

static void font(struct draw *d, double size, int bold)
{
	cairo_select_font_face(d->cr, AP_CHART_FONT, CAIRO_FONT_SLANT_NORMAL,
	                       bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
	cairo_set_font_size(d->cr, size);
	d->size = size;
	d->bold = bold;
}

/* 'in' with the hyphen of a negative number ("-341" at the start or after a space, '(',
 * '[', '=', ',' or '/') typeset as the minus sign U+2212. Only ASCII bytes are looked
 * at, so UTF-8 passes through whole. */
static void typeset(const char *in, char *out, size_t size)
{
	size_t o = 0;
	const char *p;

	for (p = in; *p && o + 4 < size; p++) {
		int num = p[1] >= '0' && p[1] <= '9';

		if (*p == '-' && (num || (p[1] == '.' && p[2] >= '0' && p[2] <= '9')) &&
		    (p == in || strchr(" ([=,/", p[-1]))) {
			memcpy(out + o, "\u2212", 3);
			o += 3;
		} else {
			out[o++] = *p;
		}
	}
	out[o] = '\0';
}

static double text_width(struct draw *d, const char *text)
{
	cairo_text_extents_t e;
	char buf[512];

	typeset(text, buf, sizeof buf);
	cairo_text_extents(d->cr, buf, &e);
	return e.x_advance;
}

static double text_height(struct draw *d)
{
	cairo_font_extents_t f;

	cairo_font_extents(d->cr, &f);
	return f.ascent + f.descent;
}

/* Show 'text' in the current font with its anchor at (x, y): ax/ay 0 = left/top,
 * 0.5 = centre, 1 = right/bottom, in the text's own frame rotated by 'angle' about the
 * anchor. The style's observer sees it; with text_only no glyph is drawn. */
static void put_text(struct draw *d, const char *text, double x, double y, double ax, double ay, double angle,
                     enum ap_text_role role, const double rgb[3])
{
	struct ap_chart_text item;
	cairo_text_extents_t e;
	cairo_font_extents_t f;
	char buf[512];
	double b;

	typeset(text, buf, sizeof buf);
	cairo_text_extents(d->cr, buf, &e);
	cairo_font_extents(d->cr, &f);
	b = f.ascent - ay * (f.ascent + f.descent); /* the baseline below the anchor */
	if (d->style && d->style->text) {
		item = (struct ap_chart_text){ buf, x - b * sin(angle), y + b * cos(angle), ax, angle, d->size, d->bold,
		                               { rgb[0], rgb[1], rgb[2] }, role };
		d->style->text(&item, d->style->user);
		if (d->style->text_only)
			return;
	}
	cairo_save(d->cr);
	cairo_translate(d->cr, x, y);
	cairo_rotate(d->cr, angle);
	set_rgb(d->cr, rgb, 1);
	cairo_move_to(d->cr, -ax * e.x_advance, b);
	cairo_show_text(d->cr, buf);
	cairo_new_path(d->cr); /* text leaves a current point; the next path must not join it */
	cairo_restore(d->cr);
}

/* Widest y tick label, to size the left margin. */
static double ylabel_width(struct draw *d, const struct ap_ticks *yt)
{
	char buf[64];
	double w = 0;
	size_t i;

	font(d, TICK_SIZE, 0);
	for (i = 0; i < yt->n; i++) {
		ap_ticks_label(yt, ap_ticks_value(yt, i), buf, sizeof buf);
		w = fmax(w, text_width(d, buf));
	}
	return w;
}

/* --- the furniture ------------------------------------------------------------------------- */

/* The distance between neighbouring ticks of 't' over 'length' user units. */
static double tick_spacing(const struct ap_ticks *t, double length)
{
	return length * t->step / (t->log ? log10(t->hi / t->lo) : t->hi - t->lo);
}

/* Coarser ticks while the labels would touch: x labels need their width and a gap, y
 * labels their height and a gap. */
static void space_tick_labels(struct draw *d)
{
	struct ap_chart_layout *l = d->l;
	char buf[64];
	double w;
	size_t i;

	font(d, TICK_SIZE, 0);
	do {
		for (w = 0, i = 0; i < l->xt.n; i++) {
			ap_ticks_label(&l->xt, ap_ticks_value(&l->xt, i), buf, sizeof buf);
			w = fmax(w, text_width(d, buf));
		}
	} while (w + 8 > tick_spacing(&l->xt, l->right - l->left) && ap_ticks_coarsen(&l->xt) == 0);
	while (text_height(d) + 4 > tick_spacing(&l->yt, l->bottom - l->top) && ap_ticks_coarsen(&l->yt) == 0)
		;
}

static void draw_grid_and_ticks(struct draw *d)
{
	const struct ap_chart_layout *l = d->l;
	cairo_t *cr = d->cr;
	char buf[64];
	size_t i;

	font(d, TICK_SIZE, 0);
	cairo_set_line_width(cr, 0.6);
	for (i = 0; i < l->xt.n; i++) {
		double v = ap_ticks_value(&l->xt, i), px = ap_chart_px(l, v);

		set_rgb(cr, d->th->grid, 1);
		cairo_move_to(cr, px, l->top);
		cairo_line_to(cr, px, l->bottom);
		cairo_stroke(cr);
		ap_ticks_label(&l->xt, v, buf, sizeof buf);
		put_text(d, buf, px, l->bottom + 5, 0.5, 0, 0, AP_TEXT_TICK, d->th->tick);
	}
	for (i = 0; i < l->yt.n; i++) {
		double v = ap_ticks_value(&l->yt, i), py = ap_chart_py(l, v);

		set_rgb(cr, d->th->grid, 1);
		cairo_move_to(cr, l->left, py);
		cairo_line_to(cr, l->right, py);
		cairo_stroke(cr);
		ap_ticks_label(&l->yt, v, buf, sizeof buf);
		put_text(d, buf, l->left - 6, py, 1, 0.5, 0, AP_TEXT_TICK, d->th->tick);
	}
}

static void draw_titles(struct draw *d, double x, double y, double h)
{
	const struct ap_chart_layout *l = d->l;

	if (d->c->title) {
		font(d, TITLE_SIZE, 1);
		put_text(d, d->c->title, l->left, y + PAD, 0, 0, 0, AP_TEXT_TITLE, d->th->text);
	}
	font(d, LABEL_SIZE, 0);
	if (d->c->x.label)
		put_text(d, d->c->x.label, (l->left + l->right) / 2, y + h - PAD, 0.5, 1, 0, AP_TEXT_AXIS, d->th->text);
	if (d->c->y.label)
		put_text(d, d->c->y.label, x + PAD, (l->top + l->bottom) / 2, 0.5, 0, -M_PI / 2, AP_TEXT_AXIS,
		         d->th->text);
}

static void draw_frame(struct draw *d)
{
	const struct ap_chart_layout *l = d->l;

	set_rgb(d->cr, d->th->frame, 1);
	cairo_set_line_width(d->cr, 1.0);
	cairo_rectangle(d->cr, l->left, l->top, l->right - l->left, l->bottom - l->top);
	cairo_stroke(d->cr);
}

/* --- the data, on the chart or (mask) into the occupancy grid -------------------------------- */

/* A line of more points than this is thinned before it is stroked (line_thin): Cairo's
 * stroke of a long line that crosses itself takes time that grows with the square of its
 * points (a measured curve of 99,990 zig-zag points did not finish in a minute; 10,000
 * took 1.3 s). Below it (the report's traces: some 12,000 points) every point is drawn. */
#define LINE_THIN_MIN 16384
#define LINE_THIN_COL 0.25 /* points (user units; 0.5 pixel at the figures' 2x) */

/* The points of one column of width LINE_THIN_COL that line_thin keeps: the first, the
 * lowest and the highest (in the order they came) and the last, so the line's envelope
 * in the column is drawn as it was. */
struct thin {
	long col;
	size_t n, lo_at, hi_at; /* points in the column; the count at its lowest and highest */
	double fx, fy, lx, ly, lox, loy, hix, hiy;
};

static void thin_flush(cairo_t *cr, struct thin *t, int *pen)
{
	const int lo_first = t->lo_at < t->hi_at;

	if (t->n == 0)
		return;
	if (*pen)
		cairo_line_to(cr, t->fx, t->fy);
	else
		cairo_move_to(cr, t->fx, t->fy);
	*pen = 1;
	if (t->n > 1) {
		cairo_line_to(cr, lo_first ? t->lox : t->hix, lo_first ? t->loy : t->hiy);
		cairo_line_to(cr, lo_first ? t->hix : t->lox, lo_first ? t->hiy : t->loy);
		cairo_line_to(cr, t->lx, t->ly);
	}
	t->n = 0;
}

/* Add (x, y) to the thinned line; a point in a new column flushes the last one. */
static void line_thin(cairo_t *cr, struct thin *t, int *pen, double x, double y)
{
	const long col = lround(floor(x / LINE_THIN_COL));

	if (t->n && col != t->col)
		thin_flush(cr, t, pen);
	if (t->n == 0) {
		t->col = col;
		t->fx = t->lox = t->hix = x;
		t->fy = t->loy = t->hiy = y;
		t->lo_at = t->hi_at = 0;
	}
	if (y < t->loy)
		t->lox = x, t->loy = y, t->lo_at = t->n;
	if (y > t->hiy)
		t->hix = x, t->hiy = y, t->hi_at = t->n;
	t->lx = x, t->ly = y;
	t->n++;
}

#define DOT_R 3.2 /* a scatter point's radius (pt) */

/* The points of scatter series 's' (the current colour), all of them, or ('edge') only
 * those whose disc the plot's clip would cut: centred on the plot, within DOT_R of its
 * edge (drawn again, unclipped, after the frame). */
static void scatter_points(cairo_t *cr, const struct draw *d, const struct ap_series *s, int edge)
{
	const struct ap_chart_layout *l = d->l;
	const double in = DOT_R + 0.3;
	size_t k;

	for (k = 0; k < s->n; k++) {
		double px, py;

		if (!usable(s->x[k], d->c->x.log) || !usable(s->y[k], d->c->y.log))
			continue;
		px = ap_chart_px(l, s->x[k]), py = ap_chart_py(l, s->y[k]);
		if (edge && (px < l->left - 0.5 || px > l->right + 0.5 || py < l->top - 0.5 || py > l->bottom + 0.5 ||
		             (px > l->left + in && px < l->right - in && py > l->top + in && py < l->bottom - in)))
			continue; /* outside, or whole already */
		cairo_new_sub_path(cr);
		cairo_arc(cr, px, py, DOT_R, 0, 2 * M_PI);
	}
	cairo_fill(cr);
}

static void draw_series(cairo_t *cr, const struct draw *d, const struct ap_series *s, int mask)
{
	static const double dash[] = { 6, 4 };
	const struct ap_chart *c = d->c;
	const struct ap_chart_layout *l = d->l;
	const int thin = s->n > LINE_THIN_MIN;
	struct thin t = { 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 };
	double rgb[3];
	size_t k;
	int pen = 0;

	line_rgb(d->th, s->colour, rgb);
	set_rgb(cr, rgb, 1);
	cairo_new_path(cr);
	if (s->kind != AP_SERIES_SCATTER) {
		cairo_set_line_width(cr, 2.0);
		cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
		cairo_set_dash(cr, dash, s->dashed && !mask ? 2 : 0, 0);
		for (k = 0; k < s->n; k++) {
			if (!usable(s->x[k], c->x.log) || !usable(s->y[k], c->y.log)) {
				thin_flush(cr, &t, &pen);
				pen = 0;
				continue;
			}
			if (thin) {
				line_thin(cr, &t, &pen, ap_chart_px(l, s->x[k]), ap_chart_py(l, s->y[k]));
				continue;
			}
			if (pen)
				cairo_line_to(cr, ap_chart_px(l, s->x[k]), ap_chart_py(l, s->y[k]));
			else
				cairo_move_to(cr, ap_chart_px(l, s->x[k]), ap_chart_py(l, s->y[k]));
			pen = 1;
		}
		thin_flush(cr, &t, &pen);
		cairo_stroke(cr);
		cairo_set_dash(cr, NULL, 0, 0);
	}
	if (s->kind != AP_SERIES_LINE)
		scatter_points(cr, d, s, 0);
}

/* Where a marker is drawn: 0 when it is off the plot (or its value unusable). */
static int marker_at(const struct draw *d, const struct ap_marker *m, double *px, double *py)
{
	const struct ap_chart_layout *l = d->l;

	*px = usable(m->x, d->c->x.log) ? ap_chart_px(l, m->x) : NAN;
	*py = usable(m->y, d->c->y.log) ? ap_chart_py(l, m->y) : NAN;
	if (m->kind == AP_MARK_VLINE)
		return *px >= l->left && *px <= l->right;
	if (m->kind == AP_MARK_HLINE)
		return *py >= l->top && *py <= l->bottom;
	return isfinite(*px) && isfinite(*py);
}

static void draw_marker_shape(cairo_t *cr, const struct draw *d, const struct ap_marker *m, int mask)
{
	static const double dash[] = { 4, 3 };
	const struct ap_chart_layout *l = d->l;
	double px, py, rgb[3];

	if (!marker_at(d, m, &px, &py))
		return;
	line_rgb(d->th, m->colour, rgb);
	cairo_new_path(cr);
	if (m->kind == AP_MARK_POINT) {
		cairo_arc(cr, px, py, 5.5, 0, 2 * M_PI);
		set_rgb(cr, d->th->bg, 1);
		cairo_fill_preserve(cr);
		set_rgb(cr, rgb, 1);
		cairo_set_line_width(cr, 2.2);
		cairo_stroke(cr);
		return;
	}
	cairo_set_line_width(cr, 1.2);
	set_rgb(cr, rgb, 0.9);
	cairo_set_dash(cr, dash, mask ? 0 : 2, 0); /* the grid sees the dashes' gaps as taken */
	cairo_move_to(cr, m->kind == AP_MARK_VLINE ? px : l->left, m->kind == AP_MARK_VLINE ? l->top : py);
	cairo_line_to(cr, m->kind == AP_MARK_VLINE ? px : l->right, m->kind == AP_MARK_VLINE ? l->bottom : py);
	cairo_stroke(cr);
	cairo_set_dash(cr, NULL, 0, 0);
}

/* Rasterise the series and marker shapes into an A8 mask over the plot area and keep its
 * summed-area table, so that how much data a rectangle covers is four look-ups. On
 * failure the grid stays empty and labels are placed as if the plot were empty. */
static void grid_build(struct draw *d)
{
	const struct ap_chart_layout *l = d->l;
	int gw = (int)ceil(l->right - l->left), gh = (int)ceil(l->bottom - l->top);
	cairo_surface_t *s;
	cairo_t *g;
	size_t k;

	d->grid = (struct ap_chart_grid){ NULL, gw, gh, l->left, l->top };
	if (gw <= 0 || gh <= 0 || gw > 20000 || gh > 20000)
		return;
	s = cairo_image_surface_create(CAIRO_FORMAT_A8, gw, gh);
	g = cairo_create(s);
	cairo_translate(g, -l->left, -l->top);
	for (k = 0; k < d->c->nseries; k++)
		draw_series(g, d, &d->c->series[k], 1);
	for (k = 0; k < d->c->nmarkers; k++)
		draw_marker_shape(g, d, &d->c->marker[k], 1);
	cairo_destroy(g);
	cairo_surface_flush(s);
	if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS)
		ap_chart_grid_init(&d->grid, cairo_image_surface_get_data(s), cairo_image_surface_get_stride(s), gw, gh,
		                   l->left, l->top);
	cairo_surface_destroy(s);
}

/* --- the occupancy grid ------------------------------------------------------------------------ */

int ap_chart_grid_init(struct ap_chart_grid *g, const unsigned char *mask, int stride, int w, int h, double left,
                       double top)
{
	size_t row = (size_t)w + 1;
	int i, j;

	*g = (struct ap_chart_grid){ NULL, w, h, left, top };
	if (w <= 0 || h <= 0 || !(g->sat = malloc(row * ((size_t)h + 1) * sizeof *g->sat)))
		return -1;
	memset(g->sat, 0, row * sizeof *g->sat); /* the first row and column are 0, the rest is written */
	for (j = 0; j < h; j++) {
		const unsigned char *p = mask + (size_t)j * (size_t)stride;
		const unsigned *above = g->sat + (size_t)j * row + 1;
		unsigned *out = g->sat + (size_t)(j + 1) * row + 1;
		unsigned run = 0;

		out[-1] = 0;
		for (i = 0; i < w; i++) {
			run += p[i] != 0;
			out[i] = above[i] + run;
		}
	}
	return 0;
}

void ap_chart_grid_free(struct ap_chart_grid *g)
{
	if (!g)
		return;
	free(g->sat);
	g->sat = NULL;
}

static int clampi(double v, int hi) { return v < 0 ? 0 : v > hi ? hi : (int)v; }

unsigned ap_chart_grid_count(const struct ap_chart_grid *g, double x0, double y0, double x1, double y1)
{
	size_t row = (size_t)g->w + 1;
	int i0, i1, j0, j1;

	if (!g->sat)
		return 0;
	i0 = clampi(floor(x0 - g->left), g->w);
	i1 = clampi(ceil(x1 - g->left), g->w);
	j0 = clampi(floor(y0 - g->top), g->h);
	j1 = clampi(ceil(y1 - g->top), g->h);
	if (i1 <= i0 || j1 <= j0)
		return 0;
	return g->sat[(size_t)j1 * row + (size_t)i1] - g->sat[(size_t)j0 * row + (size_t)i1] -
	       g->sat[(size_t)j1 * row + (size_t)i0] + g->sat[(size_t)j0 * row + (size_t)i0];
}

/* A leader line's samples: sample k is 2.5 + k units from (x0, y0) towards (x1, y1). */
struct leader {
	double x0, y0, dx, dy, len;
};

static void leader_at(const struct leader *s, unsigned k, double *x, double *y)
{
	double t = 2.5 + k;

	*x = s->x0 + s->dx * t / s->len;
	*y = s->y0 + s->dy * t / s->len;
}

/* Samples a..b-1 of 's' that have data within a unit, counted up to 'cap'. Each step of
 * a sample's position is a rounded monotone operation, so the samples between a and b-1
 * lie between theirs and the box spanning those two, grown by a unit, holds every
 * sample's unit box: when it is empty, no sample there is near data (one query instead
 * of one per sample; a long leader through empty space costs a few dozen look-ups). */
static unsigned leader_span(const struct ap_chart_grid *g, const struct leader *s, unsigned a, unsigned b,
                            unsigned cap)
{
	double xa, ya, xb, yb;
	unsigned n = 0, m;

	if (b - a <= 4) {
		for (; a < b && n < cap; a++) {
			leader_at(s, a, &xa, &ya);
			n += ap_chart_grid_count(g, xa - 1, ya - 1, xa + 1, ya + 1) != 0;
		}
		return n;
	}
	leader_at(s, a, &xa, &ya);
	leader_at(s, b - 1, &xb, &yb);
	if (ap_chart_grid_count(g, fmin(xa, xb) - 1, fmin(ya, yb) - 1, fmax(xa, xb) + 1, fmax(ya, yb) + 1) == 0)
		return 0;
	m = a + (b - a) / 2;
	n = leader_span(g, s, a, m, cap);
	return n >= cap ? n : n + leader_span(g, s, m, b, cap - n);
}

unsigned ap_chart_grid_leader(const struct ap_chart_grid *g, double x0, double y0, double x1, double y1,
                              unsigned cap)
{
	struct leader s = { x0, y0, x1 - x0, y1 - y0, hypot(x1 - x0, y1 - y0) };
	unsigned head, n;
	double k;

	if (!g->sat || cap == 0 || !(s.len > 2.5))
		return 0;
	/* the samples are at t = 2.5, 3.5, ... < len; len - 2.5 is exact (both are multiples
	 * of len's last place) and the loops only guard the count against a rounding slip */
	k = ceil(s.len - 2.5);
	if (!(k < 4e9))
		k = 4e9;
	while (k > 0 && !(2.5 + (k - 1) < s.len))
		k--;
	while (k < 4e9 && 2.5 + k < s.len)
		k++;
	/* a leader mostly meets data, if at all, within a few units of what it labels (a
	 * curve through a marked point): those samples one by one, then the rest by halves */
	head = k < 8 ? (unsigned)k : 8;
	n = leader_span(g, &s, 0, head, cap);
	return n >= cap ? n : n + leader_span(g, &s, head, (unsigned)k, cap - n);
}

/* --- placing labels in free space ------------------------------------------------------------ */

struct cand {
	double cost, x, y, w, h;
	int rotated, leader;
	double lx0, ly0, lx1, ly1;  /* the leader line */
};

/* Whether a box may go at (x, y): inside the plot, apart from the boxes placed so far and
 * clear of the data (in the soft search, data it covers adds to '*cost'). */
static int box_ok(struct draw *d, double x, double y, double w, double h, double *cost)
{
	const struct ap_chart_layout *l = d->l;
	unsigned n;
	size_t i;

	if (x < l->left + INSET || y < l->top + INSET || x + w > l->right - INSET || y + h > l->bottom - INSET)
		return 0;
	for (i = 0; i < l->nboxes; i++) {
		const struct ap_chart_box *b = &l->box[i];

		if (x < b->x + b->w + APART && b->x < x + w + APART && y < b->y + b->h + APART && b->y < y + h + APART)
			return 0;
	}
	n = ap_chart_grid_count(&d->grid, x - CLEAR, y - CLEAR, x + w + CLEAR, y + h + CLEAR);
	if (n && !d->soft)
		return 0;
	*cost += 4.0 * n;
	return 1;
}

/* The least number of leader crossings that makes 'cost' no better than 'best': the
 * search need not count past it. */
static unsigned crossings_cap(double cost, double best)
{
	double n;

	if (!isfinite(best) || !((best - cost) / 4 < 4e9))
		return UINT_MAX;
	n = fmax(0, floor((best - cost) / 4));
	while (n > 0 && cost + 4.0 * (n - 1) >= best)
		n--;
	while (cost + 4.0 * n < best)
		n++;
	return (unsigned)n;
}

/* ap_chart_grid_leader(), remembered: the boxes of a row that span what they label share
 * their leader, and a count known to reach a larger cap reaches 'cap' too. */
static unsigned leader_count(struct draw *d, double x0, double y0, double x1, double y1, unsigned cap)
{
	struct memo *m = &d->memo;

	if (x0 != m->x0 || y0 != m->y0 || x1 != m->x1 || y1 != m->y1 || (m->n >= m->cap && m->cap < cap))
		*m = (struct memo){ x0, y0, x1, y1, ap_chart_grid_leader(&d->grid, x0, y0, x1, y1, cap), cap };
	return m->n;
}

/* Try a box at (x, y) for 'cost'; 'lead' draws a leader from (ax, ay) to the box. */
static void try_box(struct draw *d, struct cand *best, double x, double y, double w, double h, int rotated,
                    double cost, int lead, double ax, double ay)
{
	double ex, ey;

	if (cost >= best->cost || !box_ok(d, x, y, w, h, &cost) || cost >= best->cost)
		return;
	ex = fmax(x, fmin(ax, x + w));
	ey = fmax(y, fmin(ay, y + h));
	if (lead) { /* a leader may pass behind data, at a price: it is drawn under it */
		/* the places it passes within a unit of data, sampled every unit from 2.5 units
		 * past its start (which touches what it labels), counted while they matter */
		unsigned cap = crossings_cap(cost, best->cost), n = leader_count(d, ax, ay, ex, ey, cap);

		if (n >= cap)
			return;
		cost += 4.0 * n;
	}
	if (cost >= best->cost)
		return;
	*best = (struct cand){ cost, x, y, w, h, rotated, lead, ax, ay, ex, ey };
}

/* Every position of a w x h box on the plot, at 'base' plus its distance from what it
 * labels: the point (ax, ay), the vertical line x = ax (kind 1), the horizontal line
 * y = ay (kind 2), or for a legend (kind 3) the box's corner nearest (ax, ay). Beyond
 * 'lead' units away it gets a leader line. */
static void scan(struct draw *d, struct cand *best, double w, double h, int rotated, int kind, double ax,
                 double ay, double base, double lead)
{
	const struct ap_chart_layout *l = d->l;
	double x, y, H = l->bottom - l->top, W = l->right - l->left;
	int right = ax >= (l->left + l->right) / 2, below = ay >= (l->top + l->bottom) / 2;

	for (y = l->top + INSET; y + h <= l->bottom - INSET; y += SCAN) {
		double dy = y > ay ? y - ay : ay > y + h ? ay - y - h : 0;
		double cy = fabs((below ? y + h : y) - ay); /* kind 3 */

		/* skip a row (and below, a place before its hypot) whose cost cannot beat the
		 * best: the bound leaves out terms that are >= 0 and is rounded the same way as
		 * the cost, and libm's hypot is faithful, so hypot(a, b) >= |a|, |b| holds in
		 * doubles too; nothing that could win is skipped and the choice is unchanged */
		if ((kind == 0 || kind == 2 ? base + dy : kind == 1 ? base + 10 * (y - l->top) / H : base + cy) >=
		    best->cost)
			continue;
		for (x = l->left + INSET; x + w <= l->right - INSET; x += SCAN) {
			double dx = x > ax ? x - ax : ax > x + w ? ax - x - w : 0;
			double dist, cost, lx = ax, ly = ay;

			if (kind == 0 && base + fmax(dx, dy) >= best->cost)
				continue; /* before its hypot */
			if (kind == 1) { /* along the line: a little for the height, from the top */
				dist = dx;
				ly = fmax(y, fmin(y + h / 2, y + h));
				cost = base + dist + 10 * (y - l->top) / H;
			} else if (kind == 2) {
				dist = dy;
				lx = x + w / 2;
				cost = base + dist + 10 * (l->right - x - w) / W;
			} else if (kind == 3) {
				double cx = (right ? x + w : x) - ax;

				if (base + fmax(fabs(cx), cy) >= best->cost)
					continue;
				dist = hypot(cx, (below ? y + h : y) - ay);
				cost = base + dist;
			} else {
				dist = hypot(dx, dy);
				cost = base + dist;
			}
			if (cost >= best->cost)
				continue;
			if (dist > lead && kind == 0) { /* the leader starts on the point's circle */
				double ex = fmax(x, fmin(ax, x + w)), ey = fmax(y, fmin(ay, y + h)), r = hypot(ex - ax, ey - ay);

				lx = ax + (ex - ax) * POINT_R / r;
				ly = ay + (ey - ay) * POINT_R / r;
			}
			try_box(d, best, x, y, w, h, rotated, cost, dist > lead, lx, ly);
		}
	}
}

/* The candidates for the label of a marked point: beside it first, then anywhere. */
static void place_point(struct draw *d, struct cand *best, double px, double py, double w, double h)
{
	const double r = POINT_R + CLEAR + 2, q = r * 0.75;
	const struct { double x, y; } at[] = {
		{ px + r, py - h / 2 }, { px - r - w, py - h / 2 }, { px + q, py - q - h }, { px + q, py + q },
		{ px - q - w, py - q - h }, { px - q - w, py + q }, { px - w / 2, py - r - h }, { px - w / 2, py + r },
	};
	size_t i;

	for (i = 0; i < sizeof at / sizeof at[0]; i++)
		try_box(d, best, at[i].x, at[i].y, w, h, 0, (double)i * 0.5, 0, px, py);
	scan(d, best, w, h, 0, 0, px, py, 6, 6);
}

/* Along a vertical line: beside it, level or running upwards, nearest the top first. */
static void place_vline(struct draw *d, struct cand *best, double px, double w, double h)
{
	const struct ap_chart_layout *l = d->l;
	const double gap = 0.6 + CLEAR + 1, H = l->bottom - l->top;
	double y;

	for (y = l->top + INSET; y + h <= l->bottom - INSET; y += SCAN) {
		try_box(d, best, px + gap, y, w, h, 0, 10 * (y - l->top) / H, 0, px, y);
		try_box(d, best, px - gap - w, y, w, h, 0, 3 + 10 * (y - l->top) / H, 0, px, y);
	}
	for (y = l->top + INSET; y + w <= l->bottom - INSET; y += SCAN) {
		try_box(d, best, px + gap, y, h, w, 1, 6 + 10 * (y - l->top) / H, 0, px, y);
		try_box(d, best, px - gap - h, y, h, w, 1, 9 + 10 * (y - l->top) / H, 0, px, y);
	}
	scan(d, best, w, h, 0, 1, px, l->top, 30, 6);
	scan(d, best, h, w, 1, 1, px, l->top, 36, 6);
}

/* Along a horizontal line: above it, then below, nearest the right end first. */
static void place_hline(struct draw *d, struct cand *best, double py, double w, double h)
{
	const struct ap_chart_layout *l = d->l;
	const double gap = 0.6 + CLEAR + 1, W = l->right - l->left;
	double x;

	for (x = l->right - INSET - w; x >= l->left + INSET; x -= SCAN) {
		try_box(d, best, x, py - gap - h, w, h, 0, 10 * (l->right - x - w) / W, 0, x, py);
		try_box(d, best, x, py + gap, w, h, 0, 3 + 10 * (l->right - x - w) / W, 0, x, py);
	}
	scan(d, best, w, h, 0, 2, l->right, py, 30, 6);
}

/* Keep 'best' as the next box of the layout; 0 if the layout is full. */
static int keep_box(struct draw *d, const struct cand *best, enum ap_box_kind kind, int marker)
{
	struct ap_chart_layout *l = d->l;

	if (l->nboxes == AP_CHART_MAX_BOXES)
		return 0;
	l->box[l->nboxes++] = (struct ap_chart_box){ best->x, best->y, best->w, best->h, kind, marker, best->leader,
	                                             best->rotated };
	return 1;
}

/* Run 'search' for a free place; when there is none, again with covering data allowed
 * at a price (the chart counts it as crowded). Returns 0 when no place exists at all. */
#define PLACE(d, best, crowded, call)                                                    \
	do {                                                                                  \
		(best)->cost = INFINITY;                                                          \
		(d)->soft = 0;                                                                    \
		call;                                                                             \
		if (!isfinite((best)->cost)) {                                                    \
			(d)->soft = 1;                                                                \
			call;                                                                         \
			(d)->soft = 0;                                                                \
			*(crowded) = isfinite((best)->cost);                                          \
		}                                                                                 \
	} while (0)

/* --- labels, legend and note ---------------------------------------------------------------- */

struct label {
	char line[2][128];          /* the text, on one line or broken in two */
	int nlines;
	struct cand at;
	double rgb[3];
	int placed;
};

/* Break 'text' at the space nearest its middle; 0 when it has none. */
static int split_text(const char *text, char a[128], char b[128])
{
	size_t n = strlen(text), i, best = 0;

	for (i = 1; i + 1 < n && i < 127; i++)
		if (text[i] == ' ' && (best == 0 || fabs((double)i - n / 2.0) < fabs((double)best - n / 2.0)))
			best = i;
	if (best == 0 || n - best > 127)
		return 0;
	snprintf(a, 128, "%.*s", (int)best, text);
	snprintf(b, 128, "%s", text + best + 1);
	return 1;
}

/* The best place for a w x h label of marker 'm' at (px, py); '*crowded' if it covers data. */
static void place_one(struct draw *d, const struct ap_marker *m, double px, double py, double w, double h,
                      struct cand *at, int *crowded)
{
	*crowded = 0;
	if (m->kind == AP_MARK_POINT)
		PLACE(d, at, crowded, place_point(d, at, px, py, w, h));
	else if (m->kind == AP_MARK_VLINE)
		PLACE(d, at, crowded, place_vline(d, at, px, w, h));
	else
		PLACE(d, at, crowded, place_hline(d, at, py, w, h));
}

/* A marker's label: on one line where that finds a place beside its marker, else broken
 * in two lines if that does better (free rather than crowded, or cheaper). */
static void place_label(struct draw *d, const struct ap_marker *m, double px, double py, struct label *lab)
{
	struct cand two;
	double h = text_height(d);
	int crowded, crowded2;

	snprintf(lab->line[0], sizeof lab->line[0], "%s", m->label);
	lab->nlines = 1;
	place_one(d, m, px, py, text_width(d, m->label) + 2, h, &lab->at, &crowded);
	if (!crowded && lab->at.cost < 30)
		return;
	if (!split_text(m->label, lab->line[0], lab->line[1]))
		return;
	place_one(d, m, px, py, fmax(text_width(d, lab->line[0]), text_width(d, lab->line[1])) + 2, 2 * h, &two,
	          &crowded2);
	two.cost += 5;
	if (isfinite(two.cost) && (!isfinite(lab->at.cost) || crowded > crowded2 ||
	                           (crowded == crowded2 && two.cost < lab->at.cost))) {
		lab->at = two;
		lab->nlines = 2;
		crowded = crowded2;
	} else {
		snprintf(lab->line[0], sizeof lab->line[0], "%s", m->label);
	}
	d->l->ncrowded += (size_t)crowded; /* counted here and undone by the caller if dropped */
}

static void place_marker_labels(struct draw *d, struct label *lab)
{
	size_t i, before;

	font(d, NOTE_SIZE, 0);
	for (i = 0; i < d->c->nmarkers; i++) {
		const struct ap_marker *m = &d->c->marker[i];
		double px, py;

		lab[i].placed = 0;
		if (!m->label || !*m->label || !marker_at(d, m, &px, &py))
			continue;
		before = d->l->ncrowded;
		place_label(d, m, px, py, &lab[i]);
		if (!isfinite(lab[i].at.cost) || !keep_box(d, &lab[i].at, AP_BOX_LABEL, (int)i)) {
			d->l->ncrowded = before;
			continue;
		}
		lab[i].placed = 1;
		ap_colour_readable(m->colour, d->th->bg, TEXT_RATIO, lab[i].rgb);
	}
}

/* A box of w x h nearest the plot's corner 'where' (an AP_LEGEND_ value). */
static int place_corner(struct draw *d, struct cand *best, int where, double w, double h, enum ap_box_kind kind)
{
	const struct ap_chart_layout *l = d->l;
	double ax = where == AP_LEGEND_TOP_LEFT || where == 0 ? l->left + 6 : l->right - 6;
	double ay = where == AP_LEGEND_BOTTOM_RIGHT || where == 0 ? l->bottom - 6 : l->top + 6;
	int crowded = 0;

	PLACE(d, best, &crowded, scan(d, best, w, h, 0, 3, ax, ay, 0, INFINITY));
	/* a legend or note that finds no free place is left out rather than drawn over the data
	 * (the figure's caption carries what it says) */
	if (!isfinite(best->cost) || crowded)
		return 0;
	return keep_box(d, best, kind, -1);
}

static size_t legend_rows(const struct ap_chart *c)
{
	size_t i, n = 0;

	for (i = 0; i < c->nseries; i++)
		n += c->series[i].label != NULL;
	return n;
}

static void draw_legend(struct draw *d, const struct cand *at)
{
	cairo_t *cr = d->cr;
	double row, x = at->x + 6, y = at->y + 4, rgb[3];
	size_t i;

	font(d, NOTE_SIZE, 0);
	row = text_height(d) + 4;
	cairo_rectangle(cr, at->x, at->y, at->w, at->h);
	set_rgb(cr, d->th->bg, 1);
	cairo_fill_preserve(cr);
	set_rgb(cr, d->th->rule, 1);
	cairo_set_line_width(cr, 0.8);
	cairo_stroke(cr);
	for (i = 0; i < d->c->nseries; i++) {
		const struct ap_series *s = &d->c->series[i];

		if (!s->label)
			continue;
		line_rgb(d->th, s->colour, rgb);
		set_rgb(cr, rgb, 1);
		if (s->kind == AP_SERIES_SCATTER) {
			cairo_arc(cr, x + 11, y + row / 2, DOT_R, 0, 2 * M_PI);
			cairo_fill(cr);
		} else {
			cairo_set_line_width(cr, 2);
			cairo_move_to(cr, x, y + row / 2);
			cairo_line_to(cr, x + 22, y + row / 2);
			cairo_stroke(cr);
		}
		put_text(d, s->label, x + 28, y + row / 2, 0, 0.5, 0, AP_TEXT_LEGEND, d->th->text);
		y += row;
	}
}

static void draw_label(struct draw *d, const struct label *lab)
{
	const struct cand *a = &lab->at;
	double th;
	int k;

	font(d, NOTE_SIZE, 0);
	th = text_height(d);
	for (k = 0; k < lab->nlines; k++) {
		double off = ((double)k - (lab->nlines - 1) / 2.0) * th; /* the line's centre, across the text */

		if (a->rotated)
			put_text(d, lab->line[k], a->x + a->w / 2 + off, a->y + a->h / 2, 0.5, 0.5, -M_PI / 2, AP_TEXT_LABEL,
			         lab->rgb);
		else
			put_text(d, lab->line[k], a->x + 1, a->y + a->h / 2 + off, 0, 0.5, 0, AP_TEXT_LABEL, lab->rgb);
	}
}

static void draw_leaders(struct draw *d, const struct label *lab, size_t n)
{
	size_t i;

	cairo_set_line_width(d->cr, 0.8);
	for (i = 0; i < n; i++)
		if (lab[i].placed && lab[i].at.leader) {
			set_rgb(d->cr, lab[i].rgb, 1);
			cairo_move_to(d->cr, lab[i].at.lx0, lab[i].at.ly0);
			cairo_line_to(d->cr, lab[i].at.lx1, lab[i].at.ly1);
			cairo_stroke(d->cr);
		}
}

/* --- the whole chart ------------------------------------------------------------------------ */

static void draw_plot(struct draw *d)
{
	struct label lab[AP_CHART_MAX_MARKERS];
	struct cand legend = { INFINITY, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 }, note = legend;
	const struct ap_chart *c = d->c;
	const struct ap_chart_layout *l = d->l;
	size_t i, rows = c->legend ? legend_rows(c) : 0;
	int have_legend = 0, have_note = 0;

	space_tick_labels(d);
	draw_grid_and_ticks(d);
	grid_build(d);
	place_marker_labels(d, lab);
	font(d, NOTE_SIZE, 0);
	if (rows) {
		double w = 0;

		for (i = 0; i < c->nseries; i++)
			if (c->series[i].label)
				w = fmax(w, text_width(d, c->series[i].label));
		have_legend = place_corner(d, &legend, c->legend, w + 40, (double)rows * (text_height(d) + 4) + 8,
		                           AP_BOX_LEGEND);
	}
	if (c->note)
		have_note = place_corner(d, &note, 0, text_width(d, c->note) + 2, text_height(d), AP_BOX_NOTE);
	cairo_save(d->cr);
	cairo_rectangle(d->cr, l->left, l->top, l->right - l->left, l->bottom - l->top);
	cairo_clip(d->cr);
	draw_leaders(d, lab, c->nmarkers); /* under the data, which stays whole */
	for (i = 0; i < c->nseries; i++)
		draw_series(d->cr, d, &c->series[i], 0);
	for (i = 0; i < c->nmarkers; i++)
		if (c->marker[i].kind != AP_MARK_POINT)
			draw_marker_shape(d->cr, d, &c->marker[i], 0);
	cairo_restore(d->cr);
	draw_frame(d);
	/* a point on the plot's edge (an apogee at Mach 0, a table's first and last rows) is
	 * drawn whole, over the frame, not cut in half by the plot's clip; one outside it is
	 * not drawn: the scatter series' points near the edge again, unclipped, then the point
	 * markers */
	for (i = 0; i < c->nseries; i++) {
		double rgb[3];

		if (c->series[i].kind == AP_SERIES_LINE)
			continue;
		line_rgb(d->th, c->series[i].colour, rgb);
		set_rgb(d->cr, rgb, 1);
		cairo_new_path(d->cr);
		scatter_points(d->cr, d, &c->series[i], 1);
	}
	for (i = 0; i < c->nmarkers; i++) {
		double px, py;

		if (c->marker[i].kind == AP_MARK_POINT && marker_at(d, &c->marker[i], &px, &py) &&
		    px >= l->left - 0.5 && px <= l->right + 0.5 && py >= l->top - 0.5 && py <= l->bottom + 0.5)
			draw_marker_shape(d->cr, d, &c->marker[i], 0);
	}
	if (have_legend)
		draw_legend(d, &legend);
	if (have_note) {
		font(d, NOTE_SIZE, 0);
		put_text(d, c->note, note.x + 1, note.y + note.h / 2, 0, 0.5, 0, AP_TEXT_NOTE, d->th->text);
	}
	for (i = 0; i < c->nmarkers; i++)
		if (lab[i].placed)
			draw_label(d, &lab[i]);
	ap_chart_grid_free(&d->grid);
}

void ap_chart_draw_styled(cairo_t *cr, const struct ap_chart *c, double x, double y, double w, double h,
                          const struct ap_chart_style *style, struct ap_chart_layout *layout)
{
	struct ap_chart_layout l;
	struct draw d;

	memset(&l, 0, sizeof l);
	d = (struct draw){ cr, c, &l, style && style->dark ? &dark_theme : &light_theme, style, 0, 0,
	                   { NULL, 0, 0, 0, 0 }, { NAN, NAN, NAN, NAN, 0, 0 }, 0 };
	cairo_save(cr);
	l.empty = axis_ticks(c, 0, &l.xt) != 0 || axis_ticks(c, 1, &l.yt) != 0;
	l.left = x + PAD + LABEL_SIZE + 10 + (l.empty ? 20 : ylabel_width(&d, &l.yt));
	l.right = x + w - PAD - 10;
	l.top = y + PAD + TITLE_SIZE + 12;
	l.bottom = y + h - PAD - LABEL_SIZE - TICK_SIZE - 14;
	set_rgb(cr, d.th->bg, 1);
	cairo_rectangle(cr, x, y, w, h);
	cairo_fill(cr);
	draw_titles(&d, x, y, h);
	if (l.empty) {
		draw_frame(&d);
		font(&d, LABEL_SIZE + 2, 0);
		put_text(&d, "no data", (l.left + l.right) / 2, (l.top + l.bottom) / 2, 0.5, 0.5, 0, AP_TEXT_EMPTY,
		         d.th->muted);
	} else {
		draw_plot(&d);
	}
	cairo_restore(cr);
	if (layout)
		*layout = l;
}

void ap_chart_draw(cairo_t *cr, const struct ap_chart *c, double x, double y, double w, double h,
                   struct ap_chart_layout *layout)
{
	ap_chart_draw_styled(cr, c, x, y, w, h, NULL, layout);
}
