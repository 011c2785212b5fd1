/* chart.h: line and scatter charts drawn on a caller's cairo_t, so one routine makes PNG,
 * PDF and SVG. A chart borrows its data; it never owns a surface and never checks
 * cairo_status (the writers do, once). Non-finite points are skipped (a line breaks
 * there); a chart with no finite data, or a zero-width range, shows "no data".
 * Labels never cover data: the series and markers are rasterised into an occupancy grid
 * and every marker label, the legend and the note take the nearest free place (with a
 * leader line when they had to move away). Text colours reach WCAG AA contrast (4.5:1)
 * against the background, in the light and the dark theme. */
#ifndef AP_CHART_H
#define AP_CHART_H

#include <cairo.h>
#include <stddef.h>

#include "ticks.h"

#define AP_CHART_MAX_SERIES 8
#define AP_CHART_MAX_MARKERS 12
#define AP_CHART_FONT "DejaVu Sans"

/* The Okabe-Ito colour-blind-safe palette, in the order series use it. */
enum ap_colour {
	AP_BLUE, AP_VERMILLION, AP_GREEN, AP_ORANGE, AP_PURPLE, AP_SKY, AP_YELLOW, AP_BLACK,
	AP_GREY, AP_NCOLOURS
};
void ap_colour_rgb(enum ap_colour c, double rgb[3]);

/* WCAG 2.x relative luminance of an sRGB colour (components 0..1), and the contrast
 * ratio (L1 + 0.05) / (L2 + 0.05) of two colours, 1..21. */
double ap_colour_luminance(const double rgb[3]);
double ap_colour_contrast(const double a[3], const double b[3]);

/* 'c' mixed towards black (on a light 'bg') or white (on a dark one) just enough to reach
 * 'ratio' against 'bg': the colour text of that hue is drawn in. */
void ap_colour_readable(enum ap_colour c, const double bg[3], double ratio, double rgb[3]);

enum ap_series_kind { AP_SERIES_LINE, AP_SERIES_SCATTER, AP_SERIES_LINE_POINTS };

struct ap_series {
	const char *label;          /* legend text, NULL: not in the legend */
	const double *x, *y;        /* borrowed, n each */
	size_t n;
	enum ap_series_kind kind;
	enum ap_colour colour;
	int dashed;
};

enum ap_marker_kind {
	AP_MARK_VLINE,  /* a vertical line at x */
	AP_MARK_HLINE,  /* a horizontal line at y */
	AP_MARK_POINT   /* a marked point at (x, y) with its label beside it */
};

struct ap_marker {
	enum ap_marker_kind kind;
	double x, y;
	const char *label;          /* borrowed; may be NULL */
	enum ap_colour colour;
};

struct ap_axis {
	const char *label;          /* with its unit: "Altitude (km)" */
	int log;                    /* logarithmic axis */
	double min, max;            /* NAN: from the data */
};

struct ap_chart {
	const char *title;
	struct ap_axis x, y;
	struct ap_series series[AP_CHART_MAX_SERIES];
	size_t nseries;
	struct ap_marker marker[AP_CHART_MAX_MARKERS];
	size_t nmarkers;
	int legend;                 /* a legend of the labelled series: 0 none, or where
	                               (AP_LEGEND_BOTTOM_RIGHT, _TOP_RIGHT, _TOP_LEFT) */
	const char *note;           /* one line of text in the plot's lower left, or NULL */
};

enum { AP_LEGEND_NONE, AP_LEGEND_BOTTOM_RIGHT, AP_LEGEND_TOP_RIGHT, AP_LEGEND_TOP_LEFT };

/* A placed label, legend or note: its box in user units (rotated labels: the rotated
 * box), and whether a leader line joins it to what it labels. */
enum ap_box_kind { AP_BOX_LABEL, AP_BOX_LEGEND, AP_BOX_NOTE };
struct ap_chart_box {
	double x, y, w, h;
	enum ap_box_kind kind;
	int marker;                       /* the marker's index for AP_BOX_LABEL, else -1 */
	int leader;                       /* a leader line was drawn to it */
	int rotated;                      /* the text runs upwards along a vertical line */
};
#define AP_CHART_MAX_BOXES (AP_CHART_MAX_MARKERS + 2)

/* Where a drawn chart put things, in the cairo_t's user units. */
struct ap_chart_layout {
	double left, right, top, bottom;  /* the plot area */
	struct ap_ticks xt, yt;           /* the axes' spans and ticks */
	int empty;                        /* "no data" was drawn */
	struct ap_chart_box box[AP_CHART_MAX_BOXES]; /* every label, the legend, the note */
	size_t nboxes;
	size_t ncrowded;                  /* boxes that found no free place and overlap data */
};

/* One text item as the chart draws it, for writers that keep text as text (SVG) and for
 * tests. The anchor point (x, y) is on the baseline; the text starts there (anchor 0),
 * is centred on it (0.5) or ends there (1), and is rotated about it by 'angle'. */
enum ap_text_role { AP_TEXT_TITLE, AP_TEXT_AXIS, AP_TEXT_TICK, AP_TEXT_LABEL, AP_TEXT_LEGEND,
                    AP_TEXT_NOTE, AP_TEXT_EMPTY };
struct ap_chart_text {
	const char *text;           /* UTF-8 as drawn (minus signs typeset); valid during the call */
	double x, y;                /* user units */
	double anchor;
	double angle;               /* radians, Cairo's sense: -pi/2 reads upwards */
	double size;                /* font size, user units */
	int bold;
	double rgb[3];
	enum ap_text_role role;
};
typedef void (*ap_chart_text_fn)(const struct ap_chart_text *t, void *user);

/* How to draw: the theme, and an optional observer of the text. NULL means light, glyphs. */
struct ap_chart_style {
	int dark;                   /* dark background, light text, series lightened to 4:1 */
	ap_chart_text_fn text;      /* NULL, or called for every text item drawn */
	void *user;                 /* passed to 'text' */
	int text_only;              /* with 'text': record text items instead of drawing glyphs */
};

/* The background colour of a chart drawn in 'style' (may be NULL). */
void ap_chart_background(const struct ap_chart_style *style, double rgb[3]);

/* Zero 'c' and set the axes to automatic ranges. */
void ap_chart_init(struct ap_chart *c, const char *title, const char *xlabel, const char *ylabel);

/* Append a series / marker; returns it, or NULL when the chart is full. */
struct ap_series *ap_chart_add_series(struct ap_chart *c, enum ap_series_kind kind, const char *label,
                                      const double *x, const double *y, size_t n, enum ap_colour colour);
struct ap_marker *ap_chart_add_marker(struct ap_chart *c, enum ap_marker_kind kind, double x, double y,
                                      const char *label, enum ap_colour colour);

/* Draw 'c' into the rectangle (x, y, w, h) of 'cr'. 'layout' (may be NULL) receives
 * where the plot and the labels went, for callers and tests. Negative numbers in any
 * chart text ("-341" after a space, '(' or '=') are typeset with the minus sign. */
void ap_chart_draw(cairo_t *cr, const struct ap_chart *c, double x, double y, double w, double h,
                   struct ap_chart_layout *layout);
/* The same in 'style' (may be NULL: light, glyphs). */
void ap_chart_draw_styled(cairo_t *cr, const struct ap_chart *c, double x, double y, double w, double h,
                          const struct ap_chart_style *style, struct ap_chart_layout *layout);

/* The position of data coordinates on the drawn chart. */
double ap_chart_px(const struct ap_chart_layout *l, double x);
double ap_chart_py(const struct ap_chart_layout *l, double y);

/* The occupancy grid labels are placed against (public for its tests): w x h cells of one
 * user unit, cell (0, 0) at (left, top), kept as a summed-area table of (w + 1) x (h + 1)
 * counts so that a rectangle's occupied cells are four look-ups. */
struct ap_chart_grid {
	unsigned *sat;              /* owned; NULL: an empty grid (every count is 0) */
	int w, h;
	double left, top;           /* user units */
};

/* Build 'g' from a w x h 'mask' (a byte per cell, nonzero: occupied; 'stride' bytes a row).
 * Returns 0, or -1 (with g->sat NULL) when w or h is not positive or memory runs out.
 * ap_chart_grid_free(g) releases it; a NULL 'g' is fine. */
int ap_chart_grid_init(struct ap_chart_grid *g, const unsigned char *mask, int stride, int w, int h, double left,
                       double top);
void ap_chart_grid_free(struct ap_chart_grid *g);

/* Occupied cells in the rectangle [x0, x1] x [y0, y1] in user units: the cells from
 * floor(x0 - left) to ceil(x1 - left) (exclusive) and the same for y, clipped to the grid. */
unsigned ap_chart_grid_count(const struct ap_chart_grid *g, double x0, double y0, double x1, double y1);

/* How many samples of the segment from (x0, y0) to (x1, y1) lie near data: the samples
 * are at distances t = 2.5, 3.5, ... < its length from (x0, y0), at
 * x0 + (x1 - x0) * t / length (and the same for y), and one is near data when
 * ap_chart_grid_count() of the box 1 unit around it is not 0. The count stops at 'cap':
 * the result is exact below 'cap' and only known to be >= 'cap' otherwise. */
unsigned ap_chart_grid_leader(const struct ap_chart_grid *g, double x0, double y0, double x1, double y1,
                              unsigned cap);

#endif
