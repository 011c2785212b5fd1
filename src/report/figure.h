/* figure.h: a figure is one to three chart panels with a title, a caption and alt text,
 * plus the storage its panels' data and labels live in; and the writers that turn it
 * into PNG (through libpng, with text chunks), PDF and SVG. Only the writers own Cairo
 * surfaces, and they check cairo_status once, at the end. */
#ifndef AP_FIGURE_H
#define AP_FIGURE_H

#include <cairo.h>
#include <stddef.h>

#include "chart.h"
#include "status.h"

#define AP_FIGURE_MAX_PANELS 3
#define AP_FIGURE_MAX_LABELS 48
/* Every figure is this wide, in points, whatever its panels, so that a page showing each
 * PNG at the same CSS width (width: 100% of one column) shows all chart text at one type
 * size. At the report's 2x PNG scale, 1 pt is one CSS px at the natural size. */
#define AP_FIGURE_WIDTH 720.0

struct ap_figure {
	char id[32];            /* file stem: figures/<id>.png */
	char title[160];        /* the heading, and the PNG/PDF title */
	char caption[1024];     /* what it shows and which inputs made it */
	char alt[512];          /* alt text for the image */
	size_t npanels;
	int columns;            /* panels per row */
	struct ap_chart panel[AP_FIGURE_MAX_PANELS];
	double width, height;   /* points (1/72 in) */
	double *owned[32];      /* owned: the arrays the panels' series borrow */
	size_t nowned;
	char label[AP_FIGURE_MAX_LABELS][128]; /* owned: marker labels and notes */
	size_t nlabels;
};

/* Start an empty figure of 'npanels' panels, AP_FIGURE_WIDTH x 'height' points. 'width'
 * is kept for the callers written before every figure had one width, and ignored. */
void ap_figure_init(struct ap_figure *f, const char *id, size_t npanels, int columns, double width,
                    double height);

void ap_figure_free(struct ap_figure *f);

/* An array of 'n' doubles owned by the figure (freed by ap_figure_free); NULL if out of
 * memory or the figure already holds 32 arrays. */
double *ap_figure_alloc(struct ap_figure *f, size_t n);

/* A printf-formatted label kept by the figure (an empty string when full). */
const char *ap_figure_label(struct ap_figure *f, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Draw the figure's panels at the origin of 'cr', in points; styled: in 'style' (may be
 * NULL: light, glyphs), see ap_chart_draw_styled. 'layouts' (may be NULL) receives each
 * panel's layout, f->npanels of them. The narrow variant (AP_PNG_NARROW): see below. */
void ap_figure_draw(cairo_t *cr, const struct ap_figure *f);
void ap_figure_draw_styled(cairo_t *cr, const struct ap_figure *f, const struct ap_chart_style *style,
                           struct ap_chart_layout *layouts);
void ap_figure_draw_narrow(cairo_t *cr, const struct ap_figure *f, const struct ap_chart_style *style,
                           struct ap_chart_layout *layouts);

struct ap_writer_meta {
	const char *software;     /* "apogee 0.1.0" */
	const char *description;  /* the inputs that made the figure */
	const char *create_date;  /* ISO 8601 for PDF metadata, or "" for none */
};

/* The creation date the writers put in PDF metadata: SOURCE_DATE_EPOCH as ISO 8601 when
 * it is set (and a valid number), otherwise "" (none), so reruns are byte-identical.
 * Read once for the process (thread-safe); the string stays valid. */
const char *ap_writer_create_date(void);

/* Write 'f' as a PNG at 'scale' x its size in points, through libpng, with Title,
 * Software and Description text chunks and no time stamp. Atomic: on error (AP_EIO with
 * the path) the previous file is untouched. */
enum ap_status ap_figure_write_png(const struct ap_figure *f, const char *path, double scale,
                                   const struct ap_writer_meta *meta, struct ap_diag *diag);
/* Variants of the PNG for the page: AP_PNG_DARK draws the dark theme (a dark background,
 * light text, series lightened to 4:1 on it) for prefers-color-scheme: dark;
 * AP_PNG_NARROW draws the figure AP_FIGURE_NARROW_WIDTH wide with its panels stacked one
 * per row (each at most AP_FIGURE_NARROW_PANEL high), same type sizes, for a phone
 * (<picture><source media="(max-width: ...)">). The labels are placed anew for the size. */
#define AP_PNG_DARK 1u
#define AP_PNG_NARROW 2u
#define AP_FIGURE_NARROW_WIDTH 360.0
#define AP_FIGURE_NARROW_PANEL 300.0
enum ap_status ap_figure_write_png_variant(const struct ap_figure *f, const char *path, double scale,
                                           unsigned flags, const struct ap_writer_meta *meta,
                                           struct ap_diag *diag);

/* Where a PNG writer's time went, in CPU seconds of the calling thread (benchmarks). */
struct ap_figure_times {
	double draw;    /* Cairo drawing into the image */
	double encode;  /* PNG encoding (libpng, zlib) and writing the file */
};

/* ap_figure_write_png_variant that also adds its times to '*times' (may be NULL). It
 * may run on several threads at once, each with its own figure file. */
enum ap_status ap_figure_write_png_timed(const struct ap_figure *f, const char *path, double scale,
                                         unsigned flags, const struct ap_writer_meta *meta,
                                         struct ap_figure_times *times, struct ap_diag *diag);

/* Cairo settles how a font renders (its hinting) from the first surface that uses it
 * and keeps that for every later surface, PNG or PDF. Writers running on several threads
 * would race for that first use, so the caller of a parallel writer first calls
 * ap_figure_fonts_hold: it uses the charts' faces on an image surface at 'scale' pixels
 * per point, as the first PNG of the serial writer did, and keeps them alive (so they are
 * never settled anew) until ap_figure_fonts_release. Neither can fail; release is a
 * no-op on a zeroed hold. */
struct ap_figure_fonts {
	cairo_font_face_t *face[2];   /* regular, bold */
};
void ap_figure_fonts_hold(struct ap_figure_fonts *h, double scale);
void ap_figure_fonts_release(struct ap_figure_fonts *h);

/* The size in points of 'f' drawn as 'flags' (AP_PNG_NARROW or not). */
void ap_figure_size(const struct ap_figure *f, unsigned flags, double *width, double *height);

/* One vector page of 'f' as PDF / SVG, atomically. The SVG keeps every chart text as a
 * <text> element (not glyph outlines) and opens with a <title> (f->title) and a <desc>
 * (f->alt). */
enum ap_status ap_figure_write_pdf(const struct ap_figure *f, const char *path,
                                   const struct ap_writer_meta *meta, struct ap_diag *diag);
enum ap_status ap_figure_write_svg(const struct ap_figure *f, const char *path,
                                   const struct ap_writer_meta *meta, struct ap_diag *diag);

/* Called to draw page 'page' (0-based) of a multi-page PDF of size w x h points. */
typedef void (*ap_page_fn)(cairo_t *cr, size_t page, double w, double h, void *user);

/* A multi-page PDF of 'npages' pages of w x h points, each drawn by 'draw'. */
enum ap_status ap_pdf_write_pages(const char *path, size_t npages, double w, double h, ap_page_fn draw,
                                  void *user, const char *title, const struct ap_writer_meta *meta,
                                  struct ap_diag *diag);

#endif
