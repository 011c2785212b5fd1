/* figure.c: figures (panels, storage) and their PNG, PDF and SVG writers (see figure.h). */
#include <config.h>

#include "figure.h"
#include "atomic.h"
#include "text.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <errno.h>
#include <math.h>
#include <png.h>
#include <pthread.h>
#include <stdint.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void ap_figure_init(struct ap_figure *f, const char *id, size_t npanels, int columns, double width,
                    double height)
{
	size_t i;

	memset(f, 0, sizeof *f);
	snprintf(f->id, sizeof f->id, "%s", id);
	f->npanels = npanels > AP_FIGURE_MAX_PANELS ? AP_FIGURE_MAX_PANELS : npanels;
	f->columns = columns > 0 ? columns : 1;
	(void)width; /* one width for every figure: one type size on the page */
	f->width = AP_FIGURE_WIDTH;
	f->height = height;
	for (i = 0; i < f->npanels; i++)
		ap_chart_init(&f->panel[i], NULL, NULL, NULL);
}

void ap_figure_free(struct ap_figure *f)
{
	size_t i;

	if (!f)
		return;
	for (i = 0; i < f->nowned; i++)
		free(f->owned[i]);
	f->nowned = 0;
}

double *ap_figure_alloc(struct ap_figure *f, size_t n)
{
	double *p;

	if (f->nowned == sizeof f->owned / sizeof f->owned[0])
		return NULL;
	p = calloc(n ? n : 1, sizeof *p);
	if (p)
		f->owned[f->nowned++] = p;
	return p;
}

const char *ap_figure_label(struct ap_figure *f, const char *fmt, ...)
{
	va_list ap;
	char *s;

	if (f->nlabels == AP_FIGURE_MAX_LABELS)
		return "";
	s = f->label[f->nlabels++];
	va_start(ap, fmt);
	vsnprintf(s, sizeof f->label[0], fmt, ap);
	va_end(ap);
	return s;
}

void ap_figure_size(const struct ap_figure *f, unsigned flags, double *width, double *height)
{
	size_t rows = (f->npanels + (size_t)f->columns - 1) / (size_t)f->columns;
	double ph = f->height / (double)(rows ? rows : 1);

	*width = f->width;
	*height = f->height;
	if (flags & AP_PNG_NARROW) {
		*width = AP_FIGURE_NARROW_WIDTH;
		*height = fmin(ph, AP_FIGURE_NARROW_PANEL) * (double)(f->npanels ? f->npanels : 1);
	}
}

/* Panels on a 'columns'-wide grid of w x h points. */
static void draw_panels(cairo_t *cr, const struct ap_figure *f, int columns, double w, double h,
                        const struct ap_chart_style *style, struct ap_chart_layout *layouts)
{
	size_t i, rows = (f->npanels + (size_t)columns - 1) / (size_t)columns;
	double pw = w / columns, ph = h / (double)(rows ? rows : 1), bg[3];

	cairo_save(cr);
	ap_chart_background(style, bg);
	cairo_set_source_rgb(cr, bg[0], bg[1], bg[2]);
	cairo_paint(cr);
	for (i = 0; i < f->npanels; i++)
		ap_chart_draw_styled(cr, &f->panel[i], pw * (double)(i % (size_t)columns), ph * (double)(i / (size_t)columns),
		                     pw, ph, style, layouts ? &layouts[i] : NULL);
	cairo_restore(cr);
}

void ap_figure_draw_styled(cairo_t *cr, const struct ap_figure *f, const struct ap_chart_style *style,
                           struct ap_chart_layout *layouts)
{
	draw_panels(cr, f, f->columns, f->width, f->height, style, layouts);
}

void ap_figure_draw_narrow(cairo_t *cr, const struct ap_figure *f, const struct ap_chart_style *style,
                           struct ap_chart_layout *layouts)
{
	double w, h;

	ap_figure_size(f, AP_PNG_NARROW, &w, &h);
	draw_panels(cr, f, 1, w, h, style, layouts);
}

void ap_figure_draw(cairo_t *cr, const struct ap_figure *f)
{
	ap_figure_draw_styled(cr, f, NULL, NULL);
}

void ap_figure_fonts_hold(struct ap_figure_fonts *h, double scale)
{
	cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
	cairo_t *cr = cairo_create(s);
	cairo_text_extents_t e;
	int bold;

	cairo_scale(cr, scale, scale);
	for (bold = 0; bold < 2; bold++) {
		h->face[bold] = cairo_toy_font_face_create(AP_CHART_FONT, CAIRO_FONT_SLANT_NORMAL,
		                                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
		cairo_set_font_face(cr, h->face[bold]);
		cairo_set_font_size(cr, 10);
		cairo_text_extents(cr, "0", &e); /* the face's first scaled font: settles it */
	}
	cairo_destroy(cr);
	cairo_surface_destroy(s);
}

void ap_figure_fonts_release(struct ap_figure_fonts *h)
{
	int i;

	for (i = 0; i < 2; i++) {
		cairo_font_face_destroy(h->face[i]); /* NULL is fine */
		h->face[i] = NULL;
	}
}

/* SOURCE_DATE_EPOCH as an ISO 8601 date, read once for the process: the report's writer
 * threads all read the one string (a per-thread buffer handed from one thread to another
 * was a race). */
static char create_date[32];
static pthread_once_t create_date_once = PTHREAD_ONCE_INIT;

static void create_date_read(void)
{
	const char *env = getenv("SOURCE_DATE_EPOCH");
	char *end;
	long long v;
	time_t t;
	struct tm tm;

	if (!env || !*env)
		return;
	errno = 0;
	v = strtoll(env, &end, 10);
	if (*end || errno || v < 0)
		return;
	t = (time_t)v;
	if (gmtime_r(&t, &tm))
		strftime(create_date, sizeof create_date, "%Y-%m-%dT%H:%M:%S", &tm);
}

const char *ap_writer_create_date(void)
{
	pthread_once(&create_date_once, create_date_read);
	return create_date;
}

/* --- PNG through libpng ------------------------------------------------------------- */

/* zlib level and row filter of every PNG, chosen by measuring the paper's report's 20
 * PNGs (CPU time of the encoding, bytes of the files):
 *   libpng's default (level 6, adaptive filters)   517 ms  1,549,088 B
 *   level 1, adaptive filters                      395 ms  1,771,884 B
 *   level 1, NONE                                  122 ms  1,825,298 B
 *   level 3, NONE                                  124 ms  1,733,648 B
 *   level 3, UP                                    143 ms  1,771,359 B
 *   level 3, SUB                                   146 ms  2,029,707 B
 *   level 6, NONE                                  251 ms  1,415,457 B
 *   Z_RLE, UP                                      132 ms  2,000,083 B
 *   level 0 (stored: the floor of rows, CRC, Adler) 52 ms 58,173,788 B
 * The charts are flat colours: deflate finds their runs without a filter, and the
 * adaptive filter choice costs more than the deflating. Level 3 with NONE is as fast as
 * level 1 and 5 % smaller; both are fixed choices, so the files stay byte-reproducible. */
#define PNG_ZLIB_LEVEL 3
#define PNG_ROW_FILTER PNG_FILTER_NONE

/* CPU seconds of the calling thread. */
static double thread_cpu(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

struct png_job {
	FILE *f;
	const unsigned char *data; /* Cairo ARGB32, premultiplied, native endian */
	int width, height, stride;
	png_text text[3];
	int ntext;
	double scale;
	char *err;      /* what went wrong, for the diagnostic */
	size_t errsize;
};

/* libpng's error handler: the message (or, for a failed write, the system's reason, as
 * errno says it at once) into the job's 'err' instead of stderr, then back to setjmp. */
static void png_on_error(png_structp png, png_const_charp msg)
{
	struct png_job *j = png_get_error_ptr(png);
	int e = errno;

	if (e != 0 && strstr(msg, "Write Error"))
		snprintf(j->err, j->errsize, "cannot write: %s", strerror(e));
	else
		snprintf(j->err, j->errsize, "cannot write the PNG: libpng: %s", msg);
	png_longjmp(png, 1);
}

/* libpng's warnings (none for what this writer does) are not printed: only main prints. */
static void png_on_warning(png_structp png, png_const_charp msg)
{
	(void)png, (void)msg;
}

/* The setjmp lives alone in this function, so no caller's locals are at risk. */
static int png_encode(struct png_job *j, char *err, size_t errsize)
{
	png_structp png;
	png_infop info;
	png_bytep row = NULL;
	int y, x;

	j->err = err;
	j->errsize = errsize;
	snprintf(err, errsize, "libpng failed");
	png = png_create_write_struct(PNG_LIBPNG_VER_STRING, j, png_on_error, png_on_warning);
	info = png ? png_create_info_struct(png) : NULL;
	if (!png || !info) {
		png_destroy_write_struct(&png, NULL);
		snprintf(err, errsize, "out of memory");
		return -1;
	}
	row = malloc((size_t)j->width * 3);
	if (!row) {
		png_destroy_write_struct(&png, &info);
		snprintf(err, errsize, "out of memory");
		return -1;
	}
	if (setjmp(png_jmpbuf(png))) {
		png_destroy_write_struct(&png, &info);
		free(row);
		return -1; /* 'err' says why (png_on_error) */
	}
	errno = 0; /* so a failed write's errno is the write's own */
	png_init_io(png, j->f);
	png_set_IHDR(png, info, (png_uint_32)j->width, (png_uint_32)j->height, 8, PNG_COLOR_TYPE_RGB,
	             PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
	/* 72 dpi x scale, so viewers that honour pHYs show the figure at its size in points */
	png_set_pHYs(png, info, (png_uint_32)(72.0 * j->scale / 0.0254 + 0.5),
	             (png_uint_32)(72.0 * j->scale / 0.0254 + 0.5), PNG_RESOLUTION_METER);
	png_set_text(png, info, j->text, j->ntext);
	png_set_compression_level(png, PNG_ZLIB_LEVEL);
	png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_ROW_FILTER);
	png_write_info(png, info);
	for (y = 0; y < j->height; y++) {
		const uint32_t *src = (const uint32_t *)(j->data + (size_t)y * (size_t)j->stride);

		for (x = 0; x < j->width; x++) { /* the background is opaque: no unpremultiplying */
			row[3 * x] = (png_byte)(src[x] >> 16);
			row[3 * x + 1] = (png_byte)(src[x] >> 8);
			row[3 * x + 2] = (png_byte)src[x];
		}
		png_write_row(png, row);
	}
	png_write_end(png, info);
	png_destroy_write_struct(&png, &info);
	free(row);
	return 0;
}

static void png_set_chunk(png_text *t, const char *key, const char *value)
{
	memset(t, 0, sizeof *t);
	t->compression = PNG_ITXT_COMPRESSION_NONE; /* iTXt: UTF-8 text */
	t->key = (png_charp)key;
	t->text = (png_charp)value;
	t->lang = (png_charp) "";
	t->lang_key = (png_charp) "";
}

enum ap_status ap_figure_write_png(const struct ap_figure *f, const char *path, double scale,
                                   const struct ap_writer_meta *meta, struct ap_diag *diag)
{
	return ap_figure_write_png_variant(f, path, scale, 0, meta, diag);
}

enum ap_status ap_figure_write_png_variant(const struct ap_figure *f, const char *path, double scale,
                                           unsigned flags, const struct ap_writer_meta *meta,
                                           struct ap_diag *diag)
{
	return ap_figure_write_png_timed(f, path, scale, flags, meta, NULL, diag);
}

enum ap_status ap_figure_write_png_timed(const struct ap_figure *f, const char *path, double scale,
                                         unsigned flags, const struct ap_writer_meta *meta,
                                         struct ap_figure_times *times, struct ap_diag *diag)
{
	struct ap_chart_style style = { (flags & AP_PNG_DARK) != 0, NULL, NULL, 0 };
	double fw, fh;
	struct ap_atomic_file a;
	struct png_job j;
	cairo_surface_t *s;
	cairo_t *cr;
	char err[128];
	enum ap_status st;
	double t0 = thread_cpu(), t1;

	memset(&j, 0, sizeof j);
	ap_figure_size(f, flags, &fw, &fh);
	j.width = (int)(fw * scale + 0.5);
	j.height = (int)(fh * scale + 0.5);
	j.scale = scale;
	s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, j.width, j.height);
	cr = cairo_create(s);
	cairo_scale(cr, scale, scale);
	if (flags & AP_PNG_NARROW)
		ap_figure_draw_narrow(cr, f, &style, NULL);
	else
		ap_figure_draw_styled(cr, f, &style, NULL);
	cairo_destroy(cr);
	cairo_surface_flush(s);
	if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
		st = ap_diag_set(diag, AP_EIO, "%s: drawing failed: %s", path,
		                 cairo_status_to_string(cairo_surface_status(s)));
		cairo_surface_destroy(s);
		return st;
	}
	t1 = thread_cpu();
	if (times)
		times->draw += t1 - t0;
	j.data = cairo_image_surface_get_data(s);
	j.stride = cairo_image_surface_get_stride(s);
	png_set_chunk(&j.text[j.ntext++], "Title", f->title);
	png_set_chunk(&j.text[j.ntext++], "Software", meta->software);
	png_set_chunk(&j.text[j.ntext++], "Description", meta->description ? meta->description : "");
	if ((st = ap_atomic_open(&a, path, diag)) != AP_OK) {
		cairo_surface_destroy(s);
		return st;
	}
	j.f = a.f;
	if (png_encode(&j, err, sizeof err) != 0) {
		ap_atomic_abort(&a);
		cairo_surface_destroy(s);
		return ap_diag_set(diag, AP_EIO, "%s: %s", path, err);
	}
	cairo_surface_destroy(s);
	st = ap_atomic_commit(&a, diag);
	if (times)
		times->encode += thread_cpu() - t1;
	return st;
}

/* --- PDF and SVG through Cairo streams into an atomic file ------------------------------ */

static cairo_status_t stream_write(void *closure, const unsigned char *data, unsigned int length)
{
	return fwrite(data, 1, length, closure) == length ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

static void pdf_meta(cairo_surface_t *s, const char *title, const struct ap_writer_meta *meta)
{
	cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_TITLE, title);
	cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATOR, meta->software);
	if (meta->description)
		cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_SUBJECT, meta->description);
	/* An empty date stops Cairo from stamping the current time. */
	cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE, meta->create_date ? meta->create_date : "");
	cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_MOD_DATE, meta->create_date ? meta->create_date : "");
}

/* Finish 's' (owned), then commit or abort 'a'. */
static enum ap_status finish_vector(cairo_surface_t *s, struct ap_atomic_file *a, struct ap_diag *diag)
{
	cairo_status_t cs;

	cairo_surface_finish(s);
	cs = cairo_surface_status(s);
	cairo_surface_destroy(s);
	if (cs != CAIRO_STATUS_SUCCESS) {
		ap_atomic_abort(a);
		return ap_diag_set(diag, AP_EIO, "%s: %s", a->path, cairo_status_to_string(cs));
	}
	return ap_atomic_commit(a, diag);
}

static void draw_figure_page(cairo_t *cr, size_t page, double w, double h, void *user)
{
	(void)page, (void)w, (void)h;
	ap_figure_draw(cr, user);
}

enum ap_status ap_figure_write_pdf(const struct ap_figure *f, const char *path,
                                   const struct ap_writer_meta *meta, struct ap_diag *diag)
{
	return ap_pdf_write_pages(path, 1, f->width, f->height, draw_figure_page, (void *)f, f->title, meta, diag);
}

enum ap_status ap_pdf_write_pages(const char *path, size_t npages, double w, double h, ap_page_fn draw,
                                  void *user, const char *title, const struct ap_writer_meta *meta,
                                  struct ap_diag *diag)
{
	struct ap_atomic_file a;
	cairo_surface_t *s;
	cairo_t *cr;
	enum ap_status st;
	size_t i;

	if ((st = ap_atomic_open(&a, path, diag)) != AP_OK)
		return st;
	s = cairo_pdf_surface_create_for_stream(stream_write, a.f, w, h);
	pdf_meta(s, title, meta);
	cr = cairo_create(s);
	for (i = 0; i < npages; i++) {
		cairo_save(cr);
		draw(cr, i, w, h, user);
		cairo_restore(cr);
		cairo_show_page(cr);
	}
	cairo_destroy(cr);
	return finish_vector(s, &a, diag);
}

/* --- SVG: Cairo draws the shapes, the text goes in as <text> ------------------------------ */

/* A growing byte buffer; 'fail' once memory ran out. */
struct buf {
	char *p;
	size_t len, cap;
	int fail;
};

static void buf_put(struct buf *b, const char *s, size_t n)
{
	char *q;

	if (b->fail)
		return;
	if (b->len + n + 1 > b->cap) {
		size_t cap = b->cap ? b->cap : 4096;

		while (cap < b->len + n + 1)
			cap *= 2;
		if (!(q = realloc(b->p, cap))) {
			b->fail = 1;
			return;
		}
		b->p = q;
		b->cap = cap;
	}
	memcpy(b->p + b->len, s, n);
	b->len += n;
	b->p[b->len] = '\0';
}

static void buf_printf(struct buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void buf_printf(struct buf *b, const char *fmt, ...)
{
	char tmp[512];
	va_list ap;
	int n;

	va_start(ap, fmt);
	n = vsnprintf(tmp, sizeof tmp, fmt, ap);
	va_end(ap);
	if (n > 0)
		buf_put(b, tmp, (size_t)n < sizeof tmp ? (size_t)n : sizeof tmp - 1);
}

static void buf_put_cb(void *b, const char *s, size_t n)
{
	buf_put(b, s, n);
}

/* 's' as XML character data or an attribute value (ap_text_xml). */
static void buf_escaped(struct buf *b, const char *s)
{
	ap_text_xml(s, AP_XML_TEXT, buf_put_cb, b);
}

static cairo_status_t buf_write(void *closure, const unsigned char *data, unsigned int length)
{
	struct buf *b = closure;

	buf_put(b, (const char *)data, length);
	return b->fail ? CAIRO_STATUS_NO_MEMORY : CAIRO_STATUS_SUCCESS;
}

static int hex_byte(double v) { return (int)(fmax(0, fmin(1, v)) * 255 + 0.5); }

/* One chart text as an SVG <text>: the anchor on the baseline, rotated about it. */
static void svg_text(const struct ap_chart_text *t, void *user)
{
	struct buf *b = user;

	buf_printf(b, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"%.2f\"%s fill=\"#%02x%02x%02x\"%s", t->x, t->y,
	           t->size, t->bold ? " font-weight=\"bold\"" : "", hex_byte(t->rgb[0]), hex_byte(t->rgb[1]),
	           hex_byte(t->rgb[2]), t->anchor > 0.75 ? " text-anchor=\"end\"" : t->anchor > 0.25 ? " text-anchor=\"middle\"" : "");
	if (t->angle != 0)
		buf_printf(b, " transform=\"rotate(%.2f %.2f %.2f)\"", t->angle * 180 / M_PI, t->x, t->y);
	buf_put(b, ">", 1);
	buf_escaped(b, t->text);
	buf_put(b, "</text>\n", 8);
}

/* Cairo names an SVG surface by its id, a count of the surfaces the whole process has
 * made: with the figures written on several threads that count differs from run to run,
 * and the file must not. So the ids are renumbered 1, 2 ... in the order they first
 * appear in the file (one table for the whole file); ids past the table's 16 keep
 * their number (none of our figures has more than one). */
struct renumber {
	unsigned long id[16];
	size_t n;
};

/* 'n' bytes of Cairo's SVG at 'p' (inside a NUL-terminated buffer) with every "surfaceN"
 * renumbered through 'r'. */
static void buf_put_renumbered(struct buf *b, const char *p, size_t n, struct renumber *r)
{
	const char *end = p + n, *q;
	unsigned long id;
	char *stop;
	size_t k;

	while (p < end) {
		if (!(q = memmem(p, (size_t)(end - p), "surface", 7))) {
			buf_put(b, p, (size_t)(end - p));
			return;
		}
		buf_put(b, p, (size_t)(q + 7 - p));
		p = q + 7;
		if (p >= end || *p < '0' || *p > '9')
			continue;
		id = strtoul(p, &stop, 10);
		for (k = 0; k < r->n && r->id[k] != id; k++)
			;
		if (k == r->n && r->n < sizeof r->id / sizeof r->id[0])
			r->id[r->n++] = id;
		if (k < r->n)
			buf_printf(b, "%zu", k + 1);
		else
			buf_printf(b, "%lu", id);
		p = stop;
	}
}

/* Cairo's SVG 'svg' with <title> and <desc> after the opening tag and the text items
 * before the closing one, its surfaces renumbered; 0, or -1 when 'svg' is not the SVG
 * Cairo writes. */
static int svg_assemble(const struct ap_figure *f, const struct buf *svg, const struct buf *text, struct buf *out)
{
	const char *open = strstr(svg->p, "<svg"), *body, *close, *p;
	struct renumber r = { { 0 }, 0 };

	if (!open || !(body = strchr(open, '>')))
		return -1;
	body++;
	for (close = NULL, p = body; (p = strstr(p, "</svg>")); p++)
		close = p;
	if (!close)
		return -1;
	buf_put_renumbered(out, svg->p, (size_t)(body - svg->p), &r);
	buf_put(out, "\n<title>", 8);
	buf_escaped(out, f->title);
	buf_put(out, "</title>\n<desc>", 15);
	buf_escaped(out, f->alt);
	buf_put(out, "</desc>", 7);
	buf_put_renumbered(out, body, (size_t)(close - body), &r);
	buf_printf(out, "<g font-family=\"%s, sans-serif\">\n", AP_CHART_FONT);
	if (text->len)
		buf_put(out, text->p, text->len);
	buf_put(out, "</g>\n</svg>\n", 12);
	return out->fail ? -1 : 0;
}

enum ap_status ap_figure_write_svg(const struct ap_figure *f, const char *path,
                                   const struct ap_writer_meta *meta, struct ap_diag *diag)
{
	struct buf svg = { 0 }, text = { 0 }, out = { 0 };
	struct ap_chart_style style = { 0, svg_text, &text, 1 };
	struct ap_atomic_file a;
	cairo_surface_t *s;
	cairo_status_t cs;
	cairo_t *cr;
	enum ap_status st;

	(void)meta;
	s = cairo_svg_surface_create_for_stream(buf_write, &svg, f->width, f->height);
	cairo_svg_surface_restrict_to_version(s, CAIRO_SVG_VERSION_1_1);
	cr = cairo_create(s);
	ap_figure_draw_styled(cr, f, &style, NULL);
	cairo_destroy(cr);
	cairo_surface_finish(s);
	cs = cairo_surface_status(s);
	cairo_surface_destroy(s);
	if (cs != CAIRO_STATUS_SUCCESS || svg.fail || text.fail || svg_assemble(f, &svg, &text, &out) != 0) {
		st = ap_diag_set(diag, AP_EIO, "%s: %s", path,
		                 cs != CAIRO_STATUS_SUCCESS ? cairo_status_to_string(cs) : "out of memory writing SVG");
		goto out;
	}
	if ((st = ap_atomic_open(&a, path, diag)) != AP_OK)
		goto out;
	if (fwrite(out.p, 1, out.len, a.f) != out.len) {
		ap_atomic_abort(&a);
		st = ap_diag_set(diag, AP_EIO, "%s: write failed", path);
		goto out;
	}
	st = ap_atomic_commit(&a, diag);
out:
	free(svg.p);
	free(text.p);
	free(out.p);
	return st;
}
