/* check_chart.c: charts rendered to an image surface and read back (a data point's
 * pixel has the series colour; axes and labels are drawn; "no data"; NaN input); labels
 * that cover no drawn data and no other label; axis ranges that fit their data; text in
 * WCAG AA contrast, with minus signs and UTF-8 whole; the PNG writer read back through
 * libpng's reader (size, colour type, text chunks, byte-identical reruns); and the SVG
 * writer's text, parsed as XML by Python; and the occupancy grid's box and leader
 * queries against cell-by-cell counts on random grids. */
#include <config.h>

#include <limits.h>
#include <math.h>
#include <png.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <unistd.h>

#include "chart.h"
#include "figure.h"
#include "testutil.h"

#define W 600
#define H 400

static cairo_surface_t *render(const struct ap_chart *c, struct ap_chart_layout *l)
{
	cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
	cairo_t *cr = cairo_create(s);

	ap_chart_draw(cr, c, 0, 0, W, H, l);
	ck_assert_int_eq(cairo_status(cr), CAIRO_STATUS_SUCCESS);
	cairo_destroy(cr);
	cairo_surface_flush(s);
	return s;
}

static uint32_t pixel(cairo_surface_t *s, double x, double y)
{
	const unsigned char *d = cairo_image_surface_get_data(s);
	int stride = cairo_image_surface_get_stride(s);

	ck_assert_msg(x >= 0 && x < W && y >= 0 && y < H, "pixel (%g, %g) is outside the %dx%d image", x, y, W, H);
	return ((const uint32_t *)(d + (int)y * stride))[(int)x] & 0xffffff;
}

static uint32_t colour_hex(enum ap_colour c)
{
	double rgb[3];

	ap_colour_rgb(c, rgb);
	return ((uint32_t)(rgb[0] * 255 + 0.5) << 16) | ((uint32_t)(rgb[1] * 255 + 0.5) << 8) |
	       (uint32_t)(rgb[2] * 255 + 0.5);
}

/* Pixels in a rectangle that are clearly dark (text, axes). */
static int dark_pixels(cairo_surface_t *s, int x0, int y0, int x1, int y1)
{
	int x, y, n = 0;

	for (y = y0; y < y1; y++)
		for (x = x0; x < x1; x++) {
			uint32_t p = pixel(s, x, y);

			n += ((p >> 16) & 0xff) < 100 && ((p >> 8) & 0xff) < 100 && (p & 0xff) < 100;
		}
	return n;
}

static int count_colour(cairo_surface_t *s, uint32_t c)
{
	int x, y, n = 0;

	for (y = 0; y < H; y++)
		for (x = 0; x < W; x++)
			n += pixel(s, x, y) == c;
	return n;
}

START_TEST(test_point_falls_where_it_must)
{
	static const double x[] = { 2, 7, 4 }, y[] = { 3, 8, 20 };
	struct ap_chart c;
	struct ap_chart_layout l;
	cairo_surface_t *s;
	size_t i;

	ap_chart_init(&c, "Test", "x (m)", "y (s)");
	ap_chart_add_series(&c, AP_SERIES_SCATTER, NULL, x, y, 3, AP_VERMILLION);
	s = render(&c, &l);
	ck_assert(!l.empty);
	for (i = 0; i < 3; i++) {
		double px = ap_chart_px(&l, x[i]), py = ap_chart_py(&l, y[i]);

		ck_assert(px > l.left && px < l.right && py > l.top && py < l.bottom);
		ck_assert_msg(pixel(s, px, py) == colour_hex(AP_VERMILLION), "pixel at (%g, %g) is %06x", px, py,
		              pixel(s, px, py));
	}
	/* and not where no point is: the plot's centre-left is background or grid */
	ck_assert(pixel(s, l.left + 3, (l.top + l.bottom) / 2) != colour_hex(AP_VERMILLION));
	/* axis tick labels below and left of the plot, the title above it */
	ck_assert(dark_pixels(s, (int)l.left, (int)l.bottom + 2, (int)l.right, H) > 50);
	ck_assert(dark_pixels(s, 0, (int)l.top, (int)l.left - 2, (int)l.bottom) > 50);
	ck_assert(dark_pixels(s, 0, 0, W, (int)l.top - 2) > 30);
	cairo_surface_destroy(s);
}
END_TEST

START_TEST(test_line_passes_through_points)
{
	static const double x[] = { 0, 10 }, y[] = { 0, 10 };
	struct ap_chart c;
	struct ap_chart_layout l;
	cairo_surface_t *s;

	ap_chart_init(&c, NULL, NULL, NULL);
	ap_chart_add_series(&c, AP_SERIES_LINE, NULL, x, y, 2, AP_BLUE);
	s = render(&c, &l);
	/* the midpoint (5, 5) of the line, 2 pt wide */
	ck_assert(pixel(s, ap_chart_px(&l, 5), ap_chart_py(&l, 5)) == colour_hex(AP_BLUE));
	cairo_surface_destroy(s);
}
END_TEST

/* A long line is thinned to each column's first, lowest, highest and last point before
 * it is stroked (a measured curve of 99,990 zig-zag points had not been drawn in a
 * minute): its envelope stays where the data put it. 40,000 points zig-zag between 1
 * and 3 over x in [0, 10], with one spike to 5 at x = 7 and a gap (NAN) at x = 3: the
 * band is filled at y = 1.2, 2 and 2.8, nothing is drawn at 3.6 away from the spike, the
 * spike reaches 4.8, and the gap stays empty at the band's middle. */
START_TEST(test_long_line_thinned)
{
	enum { N = 40000 };
	static double x[N], y[N];
	struct ap_chart c;
	struct ap_chart_layout l;
	cairo_surface_t *s;
	const uint32_t blue = colour_hex(AP_BLUE);
	size_t i;

	for (i = 0; i < N; i++) {
		x[i] = 10.0 * (double)i / (N - 1);
		y[i] = i % 2 ? 3 : 1;
	}
	y[N * 7 / 10] = 5;
	for (i = N * 3 / 10 - 200; i < N * 3 / 10 + 200; i++)
		y[i] = NAN;
	ap_chart_init(&c, NULL, NULL, NULL);
	c.y.min = 0, c.y.max = 6;
	ap_chart_add_series(&c, AP_SERIES_LINE, NULL, x, y, N, AP_BLUE);
	s = render(&c, &l);
	ck_assert(pixel(s, ap_chart_px(&l, 5), ap_chart_py(&l, 2)) == blue);
	ck_assert(pixel(s, ap_chart_px(&l, 1.5), ap_chart_py(&l, 1.2)) == blue);
	ck_assert(pixel(s, ap_chart_px(&l, 8.5), ap_chart_py(&l, 2.8)) == blue);
	ck_assert(pixel(s, ap_chart_px(&l, 5), ap_chart_py(&l, 3.6)) != blue);
	ck_assert(pixel(s, ap_chart_px(&l, 7), ap_chart_py(&l, 4.8)) == blue);
	ck_assert(pixel(s, ap_chart_px(&l, 3), ap_chart_py(&l, 2)) != blue);
	cairo_surface_destroy(s);
}
END_TEST

/* A point on the plot's edge is drawn whole, over the frame (it was cut in half by the
 * plot's clip): a scatter point at the axes' lower-left corner shows its colour 2 points
 * outside the plot, a point marker on the top edge its ring 5.5 points above it; a point
 * outside the axes' range is not drawn. */
START_TEST(test_edge_points_whole)
{
	static const double x[] = { 0, 5, 10 }, y[] = { 0, 5, 10.6 };
	struct ap_chart c;
	struct ap_chart_layout l;
	cairo_surface_t *s;

	ap_chart_init(&c, "Edges", "x (m)", "y (s)"); /* a title's margin above the top edge */
	c.x.min = 0, c.x.max = 10, c.y.min = 0, c.y.max = 10;
	ap_chart_add_series(&c, AP_SERIES_SCATTER, NULL, x, y, 3, AP_GREEN);
	ap_chart_add_marker(&c, AP_MARK_POINT, 5, 10, NULL, AP_VERMILLION);
	s = render(&c, &l);
	ck_assert_msg(pixel(s, l.left - 2, l.bottom) == colour_hex(AP_GREEN), "%06x", pixel(s, l.left - 2, l.bottom));
	/* the marker's ring, radius 5.5 (its inside is the background) */
	ck_assert_msg(pixel(s, ap_chart_px(&l, 5), l.top - 5.5) == colour_hex(AP_VERMILLION), "%06x",
	              pixel(s, ap_chart_px(&l, 5), l.top - 5.5));
	ck_assert(pixel(s, ap_chart_px(&l, 10), ap_chart_py(&l, 10.6)) != colour_hex(AP_GREEN));
	cairo_surface_destroy(s);
}
END_TEST

START_TEST(test_no_data)
{
	static const double x[] = { 3, 3, 3 }, y[] = { 1, 2, 3 }, nx[] = { NAN, INFINITY }, ny[] = { 1, 2 };
	struct ap_chart c;
	struct ap_chart_layout l;
	cairo_surface_t *s;

	ap_chart_init(&c, "Empty", "x", "y");
	s = render(&c, &l);
	ck_assert(l.empty);
	/* "no data" is written in the middle of the plot */
	ck_assert(count_colour(s, colour_hex(AP_BLUE)) == 0);
	{
		int x0 = (int)((l.left + l.right) / 2) - 40, y0 = (int)((l.top + l.bottom) / 2) - 10, grey = 0, px, py;

		for (py = y0; py < y0 + 20; py++)
			for (px = x0; px < x0 + 80; px++)
				grey += pixel(s, px, py) != 0xffffff;
		ck_assert_msg(grey > 40, "no 'no data' text (%d pixels)", grey);
	}
	cairo_surface_destroy(s);

	/* a zero-width x range is "no data" too */
	ap_chart_add_series(&c, AP_SERIES_SCATTER, NULL, x, y, 3, AP_BLUE);
	s = render(&c, &l);
	ck_assert(l.empty);
	ck_assert(count_colour(s, colour_hex(AP_BLUE)) == 0);
	cairo_surface_destroy(s);

	/* only non-finite points */
	ap_chart_init(&c, "Empty", "x", "y");
	ap_chart_add_series(&c, AP_SERIES_LINE, NULL, nx, ny, 2, AP_BLUE);
	s = render(&c, &l);
	ck_assert(l.empty);
	cairo_surface_destroy(s);
}
END_TEST

START_TEST(test_nan_and_log)
{
	static const double x[] = { 1, NAN, 3, INFINITY, 5, 10 }, y[] = { 1, 2, NAN, 4, 5, -1 };
	static const double lx[] = { 1e-3, 0, -5, 1e2 }, ly[] = { 1, 2, 3, 4 };
	struct ap_chart c;
	struct ap_chart_layout l;
	cairo_surface_t *s;

	ap_chart_init(&c, "NaN", "x", "y");
	ap_chart_add_series(&c, AP_SERIES_LINE_POINTS, NULL, x, y, 6, AP_GREEN);
	ap_chart_add_marker(&c, AP_MARK_VLINE, NAN, 0, "nothing", AP_GREY);
	ap_chart_add_marker(&c, AP_MARK_POINT, 5, NAN, "nothing", AP_GREY);
	s = render(&c, &l);
	ck_assert(!l.empty);
	ck_assert_msg(pixel(s, ap_chart_px(&l, 5), ap_chart_py(&l, 5)) == colour_hex(AP_GREEN), "%06x at %g,%g", pixel(s, ap_chart_px(&l, 5), ap_chart_py(&l, 5)), ap_chart_px(&l, 5), ap_chart_py(&l, 5));
	cairo_surface_destroy(s);

	/* a log axis skips the values it cannot show */
	ap_chart_init(&c, "Log", "x", "y");
	c.x.log = 1;
	ap_chart_add_series(&c, AP_SERIES_SCATTER, NULL, lx, ly, 4, AP_PURPLE);
	s = render(&c, &l);
	ck_assert(!l.empty && l.xt.log);
	ck_assert(l.xt.lo <= 1e-3 && l.xt.hi >= 1e2);
	ck_assert(pixel(s, ap_chart_px(&l, 1e2), ap_chart_py(&l, 4)) == colour_hex(AP_PURPLE));
	cairo_surface_destroy(s);
}
END_TEST

/* --- labels in free space --------------------------------------------------------------- */

/* A pixel the data drew: inside the plot (off the frame's line), neither the white
 * background nor the light grey of the grid (grey at 0xe0 or lighter). */
static int is_data(uint32_t p)
{
	int r = (p >> 16) & 0xff, g = (p >> 8) & 0xff, b = p & 0xff;
	int lo = r < g ? (r < b ? r : b) : (g < b ? g : b);

	return lo < 0xd8 || abs(r - g) > 6 || abs(g - b) > 6;
}

/* The same chart without its labels, legend and note: the data alone. */
static void strip_labels(const struct ap_chart *c, struct ap_chart *bare)
{
	size_t i;

	*bare = *c;
	bare->legend = AP_LEGEND_NONE;
	bare->note = NULL;
	for (i = 0; i < bare->nmarkers; i++)
		bare->marker[i].label = NULL;
}

/* Whether 'p' is exactly one of the chart's series colours: a pixel a series covers
 * fully. */
static int series_pixel(const struct ap_chart *c, uint32_t p)
{
	size_t i;

	for (i = 0; i < c->nseries; i++)
		if (p == colour_hex(c->series[i].colour))
			return 1;
	return 0;
}

/* The label invariants on 'c': every box inside the plot, apart from the others, over
 * no pixel the data drew (in a render of the chart without labels), and every pixel a
 * series covers fully still the same with the labels on: no halo erased any. */
static void check_labels_free(const struct ap_chart *c, size_t nboxes_expected)
{
	struct ap_chart bare;
	struct ap_chart_layout l, lb;
	cairo_surface_t *s, *sb;
	size_t i, j;
	int x, y, changed = 0;

	strip_labels(c, &bare);
	s = render(c, &l);
	sb = render(&bare, &lb);
	ck_assert(!l.empty);
	ck_assert(l.left == lb.left && l.bottom == lb.bottom);
	ck_assert_uint_eq(l.nboxes, nboxes_expected);
	ck_assert_uint_eq(l.ncrowded, 0);
	for (i = 0; i < l.nboxes; i++) {
		const struct ap_chart_box *b = &l.box[i];

		ck_assert_msg(b->x >= l.left && b->y >= l.top && b->x + b->w <= l.right && b->y + b->h <= l.bottom,
		              "box %zu (%g, %g, %g x %g) leaves the plot", i, b->x, b->y, b->w, b->h);
		for (j = 0; j < i; j++) {
			const struct ap_chart_box *o = &l.box[j];

			ck_assert_msg(!(b->x < o->x + o->w && o->x < b->x + b->w && b->y < o->y + o->h && o->y < b->y + b->h),
			              "boxes %zu and %zu overlap", i, j);
		}
		for (y = (int)floor(b->y); y < (int)ceil(b->y + b->h); y++)
			for (x = (int)floor(b->x); x < (int)ceil(b->x + b->w); x++)
				ck_assert_msg(!is_data(pixel(sb, x, y)), "box %zu (%g, %g, %g x %g) covers data at (%d, %d): %06x", i,
				              b->x, b->y, b->w, b->h, x, y, pixel(sb, x, y));
	}
	for (y = (int)l.top + 2; y < (int)l.bottom - 1; y++)
		for (x = (int)l.left + 2; x < (int)l.right - 1; x++) {
			uint32_t p = pixel(sb, x, y);

			if (series_pixel(c, p) && pixel(s, x, y) != p && changed++ < 5)
				fprintf(stderr, "changed at (%d, %d): %06x -> %06x\n", x, y, p, pixel(s, x, y));
		}
	ck_assert_msg(changed == 0, "%d pixels of data changed under the labels", changed);
	cairo_surface_destroy(s);
	cairo_surface_destroy(sb);
}

/* A paper-like flight: powered climb in three burns, a ballistic arc to about 1145 km,
 * the fall; burnout, Karman-crossing and apogee lines close together. */
#define NT 1201
static double ft[NT], fh[NT], fv[NT];

static void make_flight(void)
{
	size_t i;

	for (i = 0; i < NT; i++) {
		double t = (double)i;

		ft[i] = t;
		/* v rises in three burns to 3260 m/s at 206 s, then falls at g */
		fv[i] = t < 69 ? 2050 * pow(t / 69, 1.6) : t < 139 ? 2050 + 1200 * (t - 69) / 70 : t < 206 ? 3250
		        : 3250 - 9.8 * (t - 206);
		fh[i] = i ? fh[i - 1] + (fv[i] + fv[i - 1]) / 2 / 1000 : 0;
		if (fh[i] < 0)
			fh[i] = 0;
	}
}

static void add_events(struct ap_chart *c)
{
	ap_chart_add_marker(c, AP_MARK_VLINE, 69.1, 0, "stage 1 burnout 69.1 s", AP_GREY);
	ap_chart_add_marker(c, AP_MARK_VLINE, 90, 0, "100 km up 90 s", AP_SKY);
	ap_chart_add_marker(c, AP_MARK_VLINE, 138.8, 0, "stage 2 burnout 138.8 s", AP_GREY);
	ap_chart_add_marker(c, AP_MARK_VLINE, 206.5, 0, "stage 3 burnout 206.5 s", AP_GREY);
	ap_chart_add_marker(c, AP_MARK_VLINE, 537, 0, "apogee 537 s", AP_VERMILLION);
	ap_chart_add_marker(c, AP_MARK_VLINE, 1000, 0, "100 km down 1000 s", AP_SKY);
}

START_TEST(test_labels_trajectory)
{
	struct ap_chart c;
	size_t i, top = 0;

	make_flight();
	for (i = 0; i < NT; i++)
		if (fh[i] > fh[top])
			top = i;
	ap_chart_init(&c, "Trajectory", "Time (s)", "Altitude (km)");
	ap_chart_add_series(&c, AP_SERIES_LINE, NULL, ft, fh, NT, AP_BLUE);
	ap_chart_add_marker(&c, AP_MARK_VLINE, 69.1, 0, "stage 1 burnout 69.1 s", AP_GREY);
	ap_chart_add_marker(&c, AP_MARK_VLINE, 138.8, 0, "stage 2 burnout 138.8 s", AP_GREY);
	ap_chart_add_marker(&c, AP_MARK_VLINE, 206.5, 0, "stage 3 burnout 206.5 s", AP_GREY);
	ap_chart_add_marker(&c, AP_MARK_HLINE, 0, 100, "K\u00e1rm\u00e1n line 100 km", AP_SKY);
	ap_chart_add_marker(&c, AP_MARK_POINT, ft[top], fh[top], "apogee at its top", AP_VERMILLION);
	check_labels_free(&c, 5);
}
END_TEST

START_TEST(test_labels_speed)
{
	struct ap_chart c;

	make_flight();
	ap_chart_init(&c, "Flight speed", "Time (s)", "Vertical velocity (m/s)");
	ap_chart_add_series(&c, AP_SERIES_LINE, NULL, ft, fv, NT, AP_BLUE);
	add_events(&c);
	check_labels_free(&c, 6);
}
END_TEST

START_TEST(test_labels_scatter)
{
	static double x[400], y[400];
	struct ap_chart c;
	unsigned seed = 5;
	size_t i, best = 0;

	for (i = 0; i < 400; i++) { /* a band falling to the right, like the mass-fraction grid */
		seed = seed * 1664525u + 1013904223u;
		x[i] = 8.1 + 0.6 * (double)(seed % 1000) / 1000;
		seed = seed * 1664525u + 1013904223u;
		y[i] = 1145 - 450 * (x[i] - 8.1) - 120 * (double)(seed % 1000) / 1000;
		if (y[i] > y[best])
			best = i;
	}
	ap_chart_init(&c, "Overall rocket performance", "Overall mass fraction", "Maximum altitude (km)");
	ap_chart_add_series(&c, AP_SERIES_SCATTER, "flights", x, y, 400, AP_BLUE);
	ap_chart_add_marker(&c, AP_MARK_POINT, x[best], y[best], "best 1145.1 km at MR 8.095", AP_VERMILLION);
	c.legend = AP_LEGEND_TOP_RIGHT;
	c.note = "slope -341 km per unit MR";
	check_labels_free(&c, 3);
}
END_TEST

START_TEST(test_labels_loop)
{
	static double m[NT], h[NT];
	struct ap_chart c;
	size_t i;

	/* a Mach-altitude-like loop: out fast low, back slow high, out again at the fall */
	make_flight();
	for (i = 0; i < NT; i++) {
		m[i] = fabs(fv[i]) / 300 + (fh[i] < 100 ? 3 * (100 - fh[i]) / 100 : 0);
		h[i] = fh[i];
	}
	ap_chart_init(&c, "Flight profile", "Mach number", "Altitude (km)");
	ap_chart_add_series(&c, AP_SERIES_LINE, NULL, m, h, NT, AP_BLUE);
	ap_chart_add_marker(&c, AP_MARK_HLINE, 0, 100, "Karman line 100 km", AP_SKY);
	ap_chart_add_marker(&c, AP_MARK_POINT, m[69], h[69], "stage 1 burnout", AP_GREY);
	ap_chart_add_marker(&c, AP_MARK_POINT, m[139], h[139], "stage 2 burnout", AP_GREY);
	ap_chart_add_marker(&c, AP_MARK_POINT, m[206], h[206], "stage 3 burnout", AP_GREY);
	ap_chart_add_series(&c, AP_SERIES_LINE, "ascent", m, h, 300, AP_VERMILLION);
	c.legend = AP_LEGEND_BOTTOM_RIGHT;
	check_labels_free(&c, 5);
}
END_TEST

/* --- axis ranges ---------------------------------------------------------------------------- */

/* Every automatic end of a drawn axis covers the data and leaves no more than 10 % of the
 * data's span as room (a decade at most, on a log axis, and 10 % of the decades where the
 * data span three or more); an explicit end is exactly its value. */
static void check_axis(const struct ap_ticks *t, const struct ap_axis *ax, double lo, double hi)
{
	double span = t->log ? log10(hi / lo) : hi - lo;
	double room_lo = t->log ? log10(lo / t->lo) : lo - t->lo, room_hi = t->log ? log10(t->hi / hi) : t->hi - hi;

	if (isfinite(ax->min))
		ck_assert_double_eq(t->lo, ax->min);
	if (isfinite(ax->max))
		ck_assert_double_eq(t->hi, ax->max);
	ck_assert_msg(room_lo >= -1e-9 * span && room_hi >= -1e-9 * span, "[%g, %g] does not cover [%g, %g]", t->lo,
	              t->hi, lo, hi);
	if (t->log) {
		ck_assert_msg(room_lo < 1 && room_hi < 1, "[%g, %g] runs a decade past [%g, %g]", t->lo, t->hi, lo, hi);
		if (span >= 3)
			ck_assert_msg(room_lo <= 0.1 * span && room_hi <= 0.1 * span, "[%g, %g] for [%g, %g]", t->lo, t->hi,
			              lo, hi);
	} else {
		ck_assert_msg(room_lo <= 0.1 * span && room_hi <= 0.1 * span, "[%g, %g] for [%g, %g]", t->lo, t->hi, lo,
		              hi);
	}
	ck_assert(t->n >= 2);
}

static void check_ranges(double x0, double x1, double y0, double y1, int xlog, int ylog, int kind)
{
	double x[40], y[40];
	struct ap_chart c;
	struct ap_chart_layout l;
	cairo_surface_t *s;
	size_t i;

	for (i = 0; i < 40; i++) {
		double f = (double)i / 39;

		x[i] = xlog ? x0 * pow(x1 / x0, f) : x0 + (x1 - x0) * f;
		y[i] = ylog ? y0 * pow(y1 / y0, f * f) : y0 + (y1 - y0) * sin(f * 1.3) / sin(1.3);
	}
	ap_chart_init(&c, "Range", "x", "y");
	c.x.log = xlog;
	c.y.log = ylog;
	ap_chart_add_series(&c, kind, NULL, x, y, 40, AP_BLUE);
	s = render(&c, &l);
	ck_assert(!l.empty);
	check_axis(&l.xt, &c.x, x0, x1);
	check_axis(&l.yt, &c.y, fmin(y0, y1), fmax(y0, y1));
	cairo_surface_destroy(s);
}

START_TEST(test_axis_ranges)
{
	unsigned seed = 3;
	int k;

	/* the cases seen: a speed chart's -4300..3260 m/s went to -6000..4000; the time
	 * steps 0.005..1 s on a log axis went to 10^-3..10^1; densities 3.6e-15..1.225 to
	 * 10^-16..10^2 */
	check_ranges(0, 1200, -4300, 3260, 0, 0, AP_SERIES_LINE);
	check_ranges(0.005, 1, 1127, 1145.2, 1, 0, AP_SERIES_LINE_POINTS);
	check_ranges(3.6e-15, 1.225, 0, 1000, 1, 0, AP_SERIES_SCATTER);
	for (k = 0; k < 300; k++) {
		double a, b, c, d;

		seed = seed * 1664525u + 1013904223u;
		a = ((double)(seed % 20001) - 10000) * pow(10, (double)(seed % 7) - 3);
		seed = seed * 1664525u + 1013904223u;
		b = a + ((double)(seed % 10000) + 1) * pow(10, (double)(seed % 5) - 3);
		seed = seed * 1664525u + 1013904223u;
		c = pow(10, ((double)(seed % 3000) - 1500) / 100);
		seed = seed * 1664525u + 1013904223u;
		d = c * pow(10, ((double)(seed % 1500) + 5) / 100);
		check_ranges(a, b, c, d, 0, 1, k % 3);
		check_ranges(c, d, a, b, 1, 0, k % 3);
	}
}
END_TEST

START_TEST(test_axis_explicit_ends)
{
	static const double x[] = { 0.3, 5, 9.7 }, y[] = { -2, 7, 3 };
	struct ap_chart c;
	struct ap_chart_layout l;
	cairo_surface_t *s;

	ap_chart_init(&c, "Ends", "x", "y");
	ap_chart_add_series(&c, AP_SERIES_LINE, NULL, x, y, 3, AP_BLUE);
	c.x.min = 0;
	c.y.max = 7.5;
	s = render(&c, &l);
	check_axis(&l.xt, &c.x, 0, 9.7);
	check_axis(&l.yt, &c.y, -2, 7.5);
	cairo_surface_destroy(s);
}
END_TEST

/* --- text: contrast, minus signs, UTF-8 --------------------------------------------------- */

/* WCAG 2.1 relative luminance and contrast ratio, written out from the definition. */
static double wcag_channel(double c)
{
	return c <= 0.03928 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

static double wcag_luminance(double r, double g, double b)
{
	return 0.2126 * wcag_channel(r) + 0.7152 * wcag_channel(g) + 0.0722 * wcag_channel(b);
}

static double wcag_ratio(double l1, double l2)
{
	return l1 > l2 ? (l1 + 0.05) / (l2 + 0.05) : (l2 + 0.05) / (l1 + 0.05);
}

#define MAX_TEXTS 200
struct texts {
	size_t n;
	char text[MAX_TEXTS][128];
	double rgb[MAX_TEXTS][3];
	double x[MAX_TEXTS], y[MAX_TEXTS], size[MAX_TEXTS], anchor[MAX_TEXTS];
	enum ap_text_role role[MAX_TEXTS];
};

static void collect(const struct ap_chart_text *t, void *user)
{
	struct texts *tx = user;

	if (tx->n == MAX_TEXTS)
		return;
	snprintf(tx->text[tx->n], sizeof tx->text[0], "%s", t->text);
	memcpy(tx->rgb[tx->n], t->rgb, sizeof tx->rgb[0]);
	tx->x[tx->n] = t->x;
	tx->y[tx->n] = t->y;
	tx->size[tx->n] = t->size;
	tx->anchor[tx->n] = t->anchor;
	tx->role[tx->n++] = t->role;
}

/* A chart with a label in every palette colour, a legend, a note and negative numbers. */
static void make_colourful(struct ap_chart *c)
{
	static const double x[] = { -30, -10, 10, 30, 50 }, y[] = { -5, 2, 8, 3, -1 };
	int k;

	ap_chart_init(c, "K\u00e1rm\u00e1n line, m\u2080 and g\u2080", "Time (s)", "Acceleration (g\u2080)");
	ap_chart_add_series(c, AP_SERIES_LINE, "ascent", x, y, 5, AP_ORANGE);
	ap_chart_add_series(c, AP_SERIES_SCATTER, "knots", x, y, 5, AP_YELLOW);
	for (k = 0; k < AP_NCOLOURS && k < AP_CHART_MAX_MARKERS; k++)
		ap_chart_add_marker(c, k % 2 ? AP_MARK_VLINE : AP_MARK_POINT, x[k % 5] + k, y[k % 5], "label",
		                    (enum ap_colour)k);
	c->legend = AP_LEGEND_TOP_LEFT;
	c->note = "slope -341 km per unit MR";
}

static void check_contrast(int dark)
{
	struct ap_chart_style style = { dark, collect, NULL, 0 };
	struct texts *tx = calloc(1, sizeof *tx);
	struct ap_chart c;
	cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
	cairo_t *cr = cairo_create(s);
	uint32_t bg;
	double lbg;
	size_t i, labels = 0;

	style.user = tx;
	make_colourful(&c);
	ap_chart_draw_styled(cr, &c, 0, 0, W, H, &style, NULL);
	cairo_destroy(cr);
	cairo_surface_flush(s);
	bg = pixel(s, 1, 1); /* the background, as drawn */
	ck_assert(dark ? (bg & 0xff) < 0x60 : bg == 0xffffff);
	lbg = wcag_luminance(((bg >> 16) & 0xff) / 255.0, ((bg >> 8) & 0xff) / 255.0, (bg & 0xff) / 255.0);
	ck_assert(tx->n > 20);
	for (i = 0; i < tx->n; i++) {
		/* 8-bit, as the PNG stores it */
		double r = floor(tx->rgb[i][0] * 255 + 0.5) / 255, g = floor(tx->rgb[i][1] * 255 + 0.5) / 255,
		       b = floor(tx->rgb[i][2] * 255 + 0.5) / 255;
		double ratio = wcag_ratio(wcag_luminance(r, g, b), lbg);

		ck_assert_msg(ratio >= 4.5, "'%s' (role %d) at %.2f:1 on %06x", tx->text[i], tx->role[i], ratio, bg);
		labels += tx->role[i] == AP_TEXT_LABEL;
	}
	ck_assert_uint_eq(labels, AP_NCOLOURS);
	cairo_surface_destroy(s);
	free(tx);
}

START_TEST(test_text_contrast)
{
	double white[3] = { 1, 1, 1 }, rgb[3];

	/* the palette itself: Okabe-Ito orange on white is about 2.0:1 by hand
	 * (L = 0.2126 * 0.791 + 0.7152 * 0.347 + 0.0722 * 0 = 0.416; 1.05 / 0.466) */
	ap_colour_rgb(AP_ORANGE, rgb);
	tu_assert_abs(wcag_ratio(wcag_luminance(rgb[0], rgb[1], rgb[2]), 1), 2.25, 0.05);
	ap_colour_readable(AP_ORANGE, white, 4.5, rgb);
	ck_assert(wcag_ratio(wcag_luminance(rgb[0], rgb[1], rgb[2]), 1) >= 4.5);
	check_contrast(0);
	check_contrast(1);
}
END_TEST

START_TEST(test_text_minus_and_utf8)
{
	struct ap_chart_style style = { 0, collect, NULL, 0 };
	struct texts *tx = calloc(1, sizeof *tx);
	struct ap_chart c;
	cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
	cairo_t *cr = cairo_create(s);
	cairo_glyph_t *glyphs = NULL;
	int nglyphs = 0, negative = 0, k;
	size_t i, found = 0;

	style.user = tx;
	make_colourful(&c);
	ap_chart_draw_styled(cr, &c, 0, 0, W, H, &style, NULL);
	for (i = 0; i < tx->n; i++) {
		if (tx->role[i] == AP_TEXT_TICK) {
			ck_assert_msg(strchr(tx->text[i], '-') == NULL, "tick label '%s' has a hyphen", tx->text[i]);
			negative += strncmp(tx->text[i], "\xe2\x88\x92", 3) == 0;
		}
		if (tx->role[i] == AP_TEXT_NOTE)
			ck_assert_str_eq(tx->text[i], "slope \xe2\x88\x92" "341 km per unit MR");
		if (tx->role[i] == AP_TEXT_TITLE) {
			/* UTF-8 reaches Cairo whole, and the chart font has every glyph: none is
			 * glyph 0, the font's "missing" box */
			ck_assert_str_eq(tx->text[i], "K\xc3\xa1rm\xc3\xa1n line, m\xe2\x82\x80 and g\xe2\x82\x80");
			cairo_select_font_face(cr, AP_CHART_FONT, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
			ck_assert_int_eq(cairo_scaled_font_text_to_glyphs(cairo_get_scaled_font(cr), 0, 0, tx->text[i], -1,
			                                                  &glyphs, &nglyphs, NULL, NULL, NULL),
			                 CAIRO_STATUS_SUCCESS);
			ck_assert_int_eq(nglyphs, 22); /* K á r m á n, space, l i n e , space m ₀ space a n d space g ₀ */
			for (k = 0; k < nglyphs; k++)
				ck_assert_msg(glyphs[k].index != 0, "no glyph for character %d of the title", k);
			cairo_glyph_free(glyphs);
			found++;
		}
	}
	ck_assert_uint_eq(found, 1);
	ck_assert_msg(negative >= 2, "%d negative tick labels with U+2212", negative);
	cairo_destroy(cr);
	cairo_surface_destroy(s);
	free(tx);
}
END_TEST

/* On a narrow panel the x tick labels ("8.100", "8.120", ...) do not touch: measured with
 * the chart's font at the size each was drawn, their extents keep a gap. */
START_TEST(test_tick_labels_apart)
{
	static const double x[] = { 8.095, 8.17, 8.245 }, y[] = { 1145, 1080, 1016 };
	struct ap_chart_style style = { 0, collect, NULL, 0 };
	struct texts *tx = calloc(1, sizeof *tx);
	struct ap_chart c;
	cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
	cairo_t *cr = cairo_create(s);
	double prev_end = -INFINITY;
	size_t i, n = 0;

	style.user = tx;
	ap_chart_init(&c, "(b) stage 2", "Overall mass fraction", "Maximum altitude (km)");
	ap_chart_add_series(&c, AP_SERIES_SCATTER, NULL, x, y, 3, AP_BLUE);
	ap_chart_draw_styled(cr, &c, 0, 0, 240, 400, &style, NULL);
	cairo_select_font_face(cr, AP_CHART_FONT, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
	for (i = 0; i < tx->n; i++) {
		cairo_text_extents_t e;

		if (tx->role[i] != AP_TEXT_TICK || tx->anchor[i] != 0.5) /* x ticks are centred */
			continue;
		cairo_set_font_size(cr, tx->size[i]);
		cairo_text_extents(cr, tx->text[i], &e);
		ck_assert_msg(tx->x[i] - e.x_advance / 2 > prev_end + 2, "x tick '%s' touches its neighbour", tx->text[i]);
		prev_end = tx->x[i] + e.x_advance / 2;
		n++;
	}
	ck_assert_uint_ge(n, 2);
	cairo_destroy(cr);
	cairo_surface_destroy(s);
	free(tx);
}
END_TEST

/* --- PNG round trip ------------------------------------------------------------------ */

static void make_figure(struct ap_figure *f)
{
	static const double x[] = { 0, 1, 2 }, y[] = { 0, 1, 4 };

	ap_figure_init(f, "test", 1, 1, 300, 200); /* 300 is ignored: AP_FIGURE_WIDTH */
	ap_chart_init(&f->panel[0], "Test chart", "x (s)", "y (m)");
	ap_chart_add_series(&f->panel[0], AP_SERIES_LINE, NULL, x, y, 3, AP_BLUE);
	snprintf(f->title, sizeof f->title, "A test figure \u2013 1145 km");
}

static char *slurp(const char *path, size_t *n)
{
	FILE *f = fopen(path, "rb");
	char *p;
	long len;

	ck_assert_ptr_nonnull(f);
	fseek(f, 0, SEEK_END);
	len = ftell(f);
	rewind(f);
	p = malloc((size_t)len);
	ck_assert_uint_eq(fread(p, 1, (size_t)len, f), (size_t)len);
	fclose(f);
	*n = (size_t)len;
	return p;
}

START_TEST(test_png_round_trip)
{
	struct ap_writer_meta meta = { "apogee 9.9.9", "inputs: dt = 0.01 s", "" };
	const char *path = "check_chart.tmp.png", *path2 = "check_chart.tmp2.png";
	struct ap_figure f;
	struct ap_diag d;
	png_structp png;
	png_infop info;
	png_textp text;
	FILE *fp;
	volatile int found = 0;
	int ntext, i;
	char *a, *b;
	size_t na, nb;

	make_figure(&f);
	ck_assert_msg(ap_figure_write_png(&f, path, 2.0, &meta, &d) == AP_OK, "%s", d.msg);
	fp = fopen(path, "rb");
	ck_assert_ptr_nonnull(fp);
	png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
	info = png_create_info_struct(png);
	ck_assert(png && info);
	if (setjmp(png_jmpbuf(png)))
		ck_abort_msg("libpng could not read the file");
	png_init_io(png, fp);
	png_read_info(png, info);
	ck_assert_uint_eq(png_get_image_width(png, info), 1440); /* 720 pt at 2x */
	ck_assert_uint_eq(png_get_image_height(png, info), 400);
	ck_assert_int_eq(png_get_color_type(png, info), PNG_COLOR_TYPE_RGB);
	ck_assert_int_eq(png_get_bit_depth(png, info), 8);
	ntext = png_get_text(png, info, &text, NULL);
	for (i = 0; i < ntext; i++) {
		if (strcmp(text[i].key, "Title") == 0 && strcmp(text[i].text, f.title) == 0)
			found |= 1;
		if (strcmp(text[i].key, "Software") == 0 && strcmp(text[i].text, "apogee 9.9.9") == 0)
			found |= 2;
		if (strcmp(text[i].key, "Description") == 0 && strcmp(text[i].text, "inputs: dt = 0.01 s") == 0)
			found |= 4;
	}
	ck_assert_msg(found == 7, "text chunks found: %d of Title, Software, Description", found);
	ck_assert(!png_get_valid(png, info, PNG_INFO_tIME));
	png_destroy_read_struct(&png, &info, NULL);
	fclose(fp);

	/* a rerun is byte-identical */
	ck_assert_int_eq(ap_figure_write_png(&f, path2, 2.0, &meta, &d), AP_OK);
	a = slurp(path, &na);
	b = slurp(path2, &nb);
	ck_assert(na == nb && memcmp(a, b, na) == 0);
	free(a);
	free(b);
	unlink(path);
	unlink(path2);
	ap_figure_free(&f);
}
END_TEST

/* The dark and narrow PNG variants: the size in pixels (720 pt x 2, or the narrow 360 pt
 * with the panels stacked, each no more than 300 pt high) and the background as drawn. */
START_TEST(test_png_variants)
{
	struct ap_writer_meta meta = { "apogee 9.9.9", "inputs", "" };
	const char *path = "check_chart.tmp3.png";
	struct ap_figure f;
	struct ap_diag d;
	cairo_surface_t *s;
	double w, h;

	make_figure(&f);
	f.npanels = 2; /* a second, empty panel beside the first: "no data" */
	f.columns = 2;
	f.height = 400;
	ck_assert_int_eq(ap_figure_write_png_variant(&f, path, 2.0, AP_PNG_DARK, &meta, &d), AP_OK);
	s = cairo_image_surface_create_from_png(path);
	ck_assert_int_eq(cairo_image_surface_get_width(s), 1440);
	ck_assert_int_eq(cairo_image_surface_get_height(s), 800);
	ck_assert_msg((pixel(s, 2, 2) & 0xff) < 0x40 && ((pixel(s, 2, 2) >> 16) & 0xff) < 0x40, "background %06x",
	              pixel(s, 2, 2));
	cairo_surface_destroy(s);
	ck_assert_int_eq(ap_figure_write_png_variant(&f, path, 2.0, AP_PNG_NARROW, &meta, &d), AP_OK);
	s = cairo_image_surface_create_from_png(path);
	ck_assert_int_eq(cairo_image_surface_get_width(s), 720);       /* 360 pt */
	ck_assert_int_eq(cairo_image_surface_get_height(s), 2 * 600);  /* two panels of 300 pt */
	ck_assert_uint_eq(pixel(s, 2, 2), 0xffffff);
	cairo_surface_destroy(s);
	ap_figure_size(&f, 0, &w, &h);
	ck_assert(w == AP_FIGURE_WIDTH && h == 400);
	unlink(path);
	ap_figure_free(&f);
}
END_TEST

START_TEST(test_vector_writers)
{
	struct ap_writer_meta meta = { "apogee 9.9.9", "inputs", "" };
	struct ap_figure f;
	struct ap_diag d;
	char *a;
	size_t n;

	make_figure(&f);
	ck_assert_msg(ap_figure_write_pdf(&f, "check_chart.tmp.pdf", &meta, &d) == AP_OK, "%s", d.msg);
	a = slurp("check_chart.tmp.pdf", &n);
	ck_assert(n > 100 && memcmp(a, "%PDF-", 5) == 0);
	ck_assert(memmem(a, n, "CreationDate", 12) == NULL);
	free(a);
	ck_assert_msg(ap_figure_write_svg(&f, "check_chart.tmp.svg", &meta, &d) == AP_OK, "%s", d.msg);
	a = slurp("check_chart.tmp.svg", &n);
	ck_assert(memmem(a, n, "<svg", 4) != NULL);
	free(a);
	unlink("check_chart.tmp.pdf");
	unlink("check_chart.tmp.svg");
	/* an unwritable place: an error naming it, and nothing written */
	ck_assert_int_eq(ap_figure_write_png(&f, "no-such-dir/x.png", 1.0, &meta, &d), AP_EIO);
	ck_assert_msg(strstr(d.msg, "no-such-dir/x.png") != NULL, "%s", d.msg);
	ck_assert_int_eq(ap_figure_write_pdf(&f, "no-such-dir/x.pdf", &meta, &d), AP_EIO);
	ap_figure_free(&f);
}
END_TEST

/* The SVG keeps text as text: parsed as XML by Python's xml.etree, it opens with a
 * <title> (the figure's, escaped), has a <desc> (the alt text), and its <text> elements
 * hold the title, the axis labels, the tick labels (with the minus sign) and the marker
 * label; and no glyph is drawn as a path besides. */
START_TEST(test_svg_text)
{
	static const double x[] = { 0, 1, 2 }, y[] = { -3, 1, 4 };
	static const char *want[] = { "Test chart", "x (s)", "y (m)", "\xe2\x88\x92" "2", "0", "4", "mark & sweep", NULL };
	struct ap_writer_meta meta = { "apogee 9.9.9", "inputs", "" };
	const char *path = "check_chart.tmp.svg";
	char cmd[1024], line[512], *svg;
	struct ap_figure f;
	struct ap_diag d;
	size_t i, n;
	int seen[8] = { 0 }, title = 0, desc = 0, first = 0, texts = 0;
	FILE *p;

	ap_figure_init(&f, "test", 1, 1, 300, 200);
	ap_chart_init(&f.panel[0], "Test chart", "x (s)", "y (m)");
	ap_chart_add_series(&f.panel[0], AP_SERIES_LINE, NULL, x, y, 3, AP_BLUE);
	ap_chart_add_marker(&f.panel[0], AP_MARK_POINT, 1, 1, "mark & sweep", AP_ORANGE);
	snprintf(f.title, sizeof f.title, "A <test> figure & more");
	snprintf(f.alt, sizeof f.alt, "A line rising from \xe2\x88\x92" "3 to 4.");
	ck_assert_msg(ap_figure_write_svg(&f, path, &meta, &d) == AP_OK, "%s", d.msg);
	svg = slurp(path, &n);
	ck_assert_msg(memmem(svg, n, "<symbol", 7) == NULL && memmem(svg, n, "glyph", 5) == NULL,
	              "glyphs drawn as outlines");
	free(svg);
	ck_assert_msg(system("python3 -c 'import xml.etree.ElementTree' 2>/dev/null") == 0, "python3 is needed");
	snprintf(cmd, sizeof cmd,
	         "python3 -c 'import sys, xml.etree.ElementTree as E\n"
	         "r = E.parse(sys.argv[1]).getroot(); n = \"{http://www.w3.org/2000/svg}\"\n"
	         "print(\"FIRST\", list(r)[0].tag == n + \"title\")\n"
	         "print(\"TITLE\", r.find(n + \"title\").text)\nprint(\"DESC\", r.find(n + \"desc\").text)\n"
	         "[print(\"TEXT\", t.text) for t in r.iter(n + \"text\")]' %s", path);
	p = popen(cmd, "r");
	ck_assert_ptr_nonnull(p);
	while (fgets(line, sizeof line, p)) {
		line[strcspn(line, "\n")] = '\0';
		first |= strcmp(line, "FIRST True") == 0;
		title |= strcmp(line, "TITLE A <test> figure & more") == 0;
		desc |= strcmp(line, "DESC A line rising from \xe2\x88\x92" "3 to 4.") == 0;
		if (strncmp(line, "TEXT ", 5) == 0) {
			texts++;
			for (i = 0; want[i]; i++)
				seen[i] |= strcmp(line + 5, want[i]) == 0;
		}
	}
	ck_assert_int_eq(pclose(p), 0); /* the XML parsed */
	ck_assert(first && title && desc);
	for (i = 0; want[i]; i++)
		ck_assert_msg(seen[i], "no <text> '%s'", want[i]);
	ck_assert_int_ge(texts, 10);
	unlink(path);
	ap_figure_free(&f);
}
END_TEST

/* --- the occupancy grid's queries against brute force on random grids ---------------------- */

static uint64_t rng_state = 0x9e3779b97f4a7c15u;

static double rnd(void) /* xorshift64*, uniform in [0, 1) */
{
	rng_state ^= rng_state >> 12;
	rng_state ^= rng_state << 25;
	rng_state ^= rng_state >> 27;
	return (double)((rng_state * 0x2545f4914f6cdd1du) >> 11) / 9007199254740992.0;
}

static int clip(double v, int hi) { return v < 0 ? 0 : v > hi ? hi : (int)v; }

/* Occupied cells of 'mask' in [x0, x1] x [y0, y1], cell by cell, as chart.h defines them. */
static unsigned brute_count(const unsigned char *mask, int w, int h, int stride, double left, double top,
                            double x0, double y0, double x1, double y1)
{
	int i, j, i0 = clip(floor(x0 - left), w), i1 = clip(ceil(x1 - left), w);
	int j0 = clip(floor(y0 - top), h), j1 = clip(ceil(y1 - top), h);
	unsigned n = 0;

	for (j = j0; j < j1; j++)
		for (i = i0; i < i1; i++)
			n += mask[(size_t)j * (size_t)stride + (size_t)i] != 0;
	return n;
}

/* The samples of a leader near data, one by one, as chart.h defines them. */
static unsigned brute_leader(const unsigned char *mask, int w, int h, int stride, double left, double top,
                             double x0, double y0, double x1, double y1)
{
	double len = hypot(x1 - x0, y1 - y0), t;
	unsigned n = 0;

	for (t = 2.5; t < len; t += 1) {
		double x = x0 + (x1 - x0) * t / len, y = y0 + (y1 - y0) * t / len;

		n += brute_count(mask, w, h, stride, left, top, x - 1, y - 1, x + 1, y + 1) != 0;
	}
	return n;
}

/* A random mask like a chart's: scattered cells and a few strokes of random width; the
 * bytes past each row's end are set, and must not count. */
static void random_mask(unsigned char *mask, int w, int h, int stride, double density, int strokes)
{
	int i, k;

	for (i = 0; i < stride * h; i++)
		mask[i] = i % stride >= w ? 255 : rnd() < density ? (unsigned char)(1 + rnd() * 254) : 0;
	for (k = 0; k < strokes; k++) {
		double x = rnd() * w, y = rnd() * h, a = rnd() * 2 * M_PI, r = 0.5 + rnd() * 2;
		int step, n = (int)(rnd() * 3 * (w + h));

		for (step = 0; step < n; step++, x += cos(a), y += sin(a), a += (rnd() - 0.5) * 0.3) {
			int cx, cy;

			for (cy = (int)(y - r); cy <= (int)(y + r); cy++)
				for (cx = (int)(x - r); cx <= (int)(x + r); cx++)
					if (cx >= 0 && cy >= 0 && cx < w && cy < h)
						mask[cy * stride + cx] = 255;
		}
	}
}

/* A coordinate for a query: anywhere around the grid, sometimes on a cell's edge. */
static double coord(double origin, int size)
{
	double v = origin - 20 + rnd() * (size + 40);

	return rnd() < 0.2 ? floor(v) : rnd() < 0.1 ? floor(v) + 0.5 : v;
}

START_TEST(test_grid_queries)
{
	static const double density[] = { 0, 0.0005, 0.01, 0.2, 0.9 };
	unsigned char *mask;
	int round, q;

	mask = malloc(308 * 200);
	ck_assert_ptr_nonnull(mask);
	for (round = 0; round < 60; round++) {
		int w = 1 + (int)(rnd() * 299), h = 1 + (int)(rnd() * 199), stride = w + 4 * (round % 3);
		double left = rnd() < 0.5 ? floor(rnd() * 100) : rnd() * 100, top = rnd() * 60;
		struct ap_chart_grid g;

		random_mask(mask, w, h, stride, density[round % 5], (int)(rnd() * 4));
		ck_assert_int_eq(ap_chart_grid_init(&g, mask, stride, w, h, left, top), 0);
		for (q = 0; q < 400; q++) {
			double x0 = coord(left, w), y0 = coord(top, h), x1 = coord(left, w), y1 = coord(top, h);
			unsigned want = brute_leader(mask, w, h, stride, left, top, x0, y0, x1, y1), cap, got;

			if (q % 4 == 0) { /* short leaders too, where sample counting starts */
				x1 = x0 + (rnd() - 0.5) * 12;
				y1 = y0 + (rnd() - 0.5) * 12;
				want = brute_leader(mask, w, h, stride, left, top, x0, y0, x1, y1);
			}
			ck_assert_uint_eq(ap_chart_grid_count(&g, fmin(x0, x1), fmin(y0, y1), fmax(x0, x1), fmax(y0, y1)),
			                  brute_count(mask, w, h, stride, left, top, fmin(x0, x1), fmin(y0, y1), fmax(x0, x1),
			                              fmax(y0, y1)));
			ck_assert_uint_eq(ap_chart_grid_leader(&g, x0, y0, x1, y1, UINT_MAX), want);
			cap = (unsigned)(rnd() * 8);
			got = ap_chart_grid_leader(&g, x0, y0, x1, y1, cap);
			if (want < cap)
				ck_assert_uint_eq(got, want);
			else
				ck_assert_uint_ge(got, cap);
		}
		ap_chart_grid_free(&g);
	}
	ap_chart_grid_free(NULL);
	free(mask);
}
END_TEST

static Suite *chart_suite(void)
{
	Suite *s = suite_create("chart");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_add_test(core, test_point_falls_where_it_must);
	tcase_add_test(core, test_line_passes_through_points);
	tcase_add_test(core, test_long_line_thinned);
	tcase_add_test(core, test_edge_points_whole);
	tcase_add_test(core, test_png_round_trip);
	tcase_add_test(core, test_vector_writers);
	tcase_add_test(core, test_png_variants);
	tcase_add_test(core, test_labels_trajectory);
	tcase_add_test(core, test_labels_speed);
	tcase_add_test(core, test_labels_scatter);
	tcase_add_test(core, test_labels_loop);
	tcase_add_test(core, test_axis_ranges);
	tcase_add_test(core, test_axis_explicit_ends);
	tcase_add_test(core, test_text_contrast);
	tcase_add_test(core, test_text_minus_and_utf8);
	tcase_add_test(core, test_tick_labels_apart);
	tcase_add_test(core, test_svg_text);
	tcase_add_test(core, test_grid_queries);
	tcase_add_test(limits, test_no_data);
	tcase_add_test(limits, test_nan_and_log);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(chart_suite());
}
