/* fig_dispersion.c: the figures and the page of a Monte Carlo dispersion (see
 * fig_dispersion.h). The chart engine draws lines, points and markers only, so a bar is a
 * rectangle filled with close hatching, a box plot is its outline, and a colour scale is
 * a few series of points, one per quantile band of the colouring input, with a legend.
 * Percentiles are Hyndman & Fan type 7 (linear between order statistics, R's default). */
#include <config.h>

#include "fig_dispersion.h"
#include "figure.h"
#include "stats.h"
#include "report_io.h"
#include "template.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define FIG_H1 440.0     /* points: a one-panel figure, as figures.c */
#define FIG_HN 420.0     /* points: a row of panels */
#define FIG_HMAP 560.0   /* points: the impact map */
#define SHOW_MAX 1500    /* points drawn per scatter panel at most (every k-th sample) */
#define BOX_PER_PANEL 12 /* outputs per box-plot panel: a marker (its name) each */
#define TORNADO_MAX 11   /* bars shown: a marker each, and one for 0 */
#define EARTH_KM 6371.0  /* the paper's sphere (geo.h) */

const double ap_disp_chi2_2[3] = { 1.386294, 4.605170, 9.210340 };
const double ap_disp_coverage_p[3] = { 0.50, 0.90, 0.99 };

/* --- numbers ---------------------------------------------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return x < y ? -1 : x > y;
}

double ap_disp_quantile(const double *sorted, size_t n, double p)
{
	return ap_quantile_sorted(sorted, n, p); /* the summary's own type 7 (stats.c) */
}

/* The finite values of 'v' ('n'), times 'scale', sorted into 'out'; returns how many. */
static size_t finite_sorted(const double *v, size_t n, double scale, double *out)
{
	size_t i, m = 0;

	for (i = 0; v && i < n; i++)
		if (isfinite(v[i]))
			out[m++] = v[i] * scale;
	qsort(out, m, sizeof *out, cmp_double);
	return m;
}

static double series_scale(const struct ap_disp_series *s)
{
	return isfinite(s->scale) && s->scale != 0 ? s->scale : 1;
}

static const char *series_label(const struct ap_disp_series *s)
{
	return s->label && *s->label ? s->label : s->name ? s->name : "value";
}

int ap_disp_cov2(const double *x, const double *y, size_t n, struct ap_disp_cov *c)
{
	double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
	size_t i;

	memset(c, 0, sizeof *c);
	for (i = 0; i < n; i++)
		if (isfinite(x[i]) && isfinite(y[i])) {
			sx += x[i];
			sy += y[i];
			c->n++;
		}
	if (c->n < 3)
		return -1;
	c->mx = sx / (double)c->n;
	c->my = sy / (double)c->n;
	for (i = 0; i < n; i++)
		if (isfinite(x[i]) && isfinite(y[i])) {
			double dx = x[i] - c->mx, dy = y[i] - c->my;

			sxx += dx * dx;
			sxy += dx * dy;
			syy += dy * dy;
		}
	c->sxx = sxx / (double)(c->n - 1);
	c->sxy = sxy / (double)(c->n - 1);
	c->syy = syy / (double)(c->n - 1);
	return c->sxx * c->syy - c->sxy * c->sxy > 0 ? 0 : -1;
}

double ap_disp_cov2_fraction(const struct ap_disp_cov *c, const double *x, const double *y, size_t n, double chi2)
{
	double det = c->sxx * c->syy - c->sxy * c->sxy;
	size_t i, in = 0, m = 0;

	if (!(det > 0))
		return NAN;
	for (i = 0; i < n; i++) {
		double dx, dy;

		if (!isfinite(x[i]) || !isfinite(y[i]))
			continue;
		dx = x[i] - c->mx;
		dy = y[i] - c->my;
		m++;
		/* the Mahalanobis distance squared, with the inverse of [[sxx sxy] [sxy syy]] */
		if ((c->syy * dx * dx - 2 * c->sxy * dx * dy + c->sxx * dy * dy) / det <= chi2)
			in++;
	}
	return m ? (double)in / (double)m : NAN;
}

void ap_disp_cov2_axes(const struct ap_disp_cov *c, double chi2, double *a, double *b, double *theta)
{
	double tr = c->sxx + c->syy, diff = c->sxx - c->syy;
	double r = sqrt(diff * diff / 4 + c->sxy * c->sxy);
	double l1 = tr / 2 + r, l2 = tr / 2 - r;

	*a = sqrt(chi2 * fmax(l1, 0));
	*b = sqrt(chi2 * fmax(l2, 0));
	/* the major axis's direction: the eigenvector of l1 */
	*theta = 0.5 * atan2(2 * c->sxy, diff);
}

/* --- the histogram and the ECDF --------------------------------------------------------- */

/* The bin count and edges of a histogram of the 'm' sorted values 's': the
 * Freedman-Diaconis width, 5 to 60 bins; one bin around a single value. */
static size_t hist_bins(const double *s, size_t m, double *lo, double *w)
{
	double span = s[m - 1] - s[0], iqr = ap_disp_quantile(s, m, 0.75) - ap_disp_quantile(s, m, 0.25);
	double h = 2 * iqr / cbrt((double)m);
	size_t k;

	if (!(span > 0)) {
		double d = s[0] != 0 ? fabs(s[0]) * 0.01 : 1;

		*lo = s[0] - d;
		*w = 2 * d;
		return 1;
	}
	k = h > 0 ? (size_t)ceil(span / h) : (size_t)ceil(sqrt((double)m));
	k = k < 5 ? 5 : k > 60 ? 60 : k;
	*w = span / (double)k;
	*lo = s[0];
	return k;
}

/* The histogram's outline (2k + 2 points) and its fill (vertical hatching close enough to
 * read as solid: 400 lines of 3 points) into arrays of 'f'. Returns the bin count, -1 out
 * of memory. */
static int hist_series(struct ap_figure *f, struct ap_chart *ch, const double *s, size_t m)
{
	double lo, w, *cnt, *ox, *oy, *fx, *fy, ymax = 0;
	size_t k = hist_bins(s, m, &lo, &w), i, nh = 400;

	if (!(cnt = ap_figure_alloc(f, k)) || !(ox = ap_figure_alloc(f, 4 * k + 4)) ||
	    !(fx = ap_figure_alloc(f, 6 * nh)))
		return -1;
	oy = ox + 2 * k + 2;
	fy = fx + 3 * nh;
	for (i = 0; i < m; i++) {
		size_t b = (size_t)((s[i] - lo) / w);

		cnt[b >= k ? k - 1 : b] += 1;
	}
	ox[0] = lo;
	oy[0] = 0;
	for (i = 0; i < k; i++) {
		ox[2 * i + 1] = lo + w * (double)i;
		ox[2 * i + 2] = lo + w * (double)(i + 1);
		oy[2 * i + 1] = oy[2 * i + 2] = cnt[i];
		ymax = fmax(ymax, cnt[i]);
	}
	ox[2 * k + 1] = lo + w * (double)k;
	oy[2 * k + 1] = 0;
	for (i = 0; i < nh; i++) {
		double x = lo + w * (double)k * ((double)i + 0.5) / (double)nh;
		size_t b = (size_t)((x - lo) / w);

		fx[3 * i] = fx[3 * i + 1] = x;
		fx[3 * i + 2] = NAN;
		fy[3 * i] = 0;
		fy[3 * i + 1] = cnt[b >= k ? k - 1 : b];
		fy[3 * i + 2] = NAN;
	}
	ap_chart_add_series(ch, AP_SERIES_LINE, NULL, fx, fy, 3 * nh, AP_SKY);
	ap_chart_add_series(ch, AP_SERIES_LINE, NULL, ox, oy, 2 * k + 2, AP_BLUE);
	ch->y.min = 0;
	ch->y.max = ymax * 1.25; /* room above the bars for the markers' labels */
	return (int)k;
}

/* The ECDF as a step line (m <= 2000) or through 2001 quantiles, in %, into arrays of 'f'. */
static int ecdf_series(struct ap_figure *f, struct ap_chart *ch, const double *s, size_t m)
{
	size_t i, np = m <= 2000 ? 2 * m : 2001;
	double *x = ap_figure_alloc(f, 2 * np), *y;

	if (!x)
		return -1;
	y = x + np;
	for (i = 0; m <= 2000 && i < m; i++) {
		x[2 * i] = x[2 * i + 1] = s[i];
		y[2 * i] = 100.0 * (double)i / (double)m;
		y[2 * i + 1] = 100.0 * (double)(i + 1) / (double)m;
	}
	for (i = 0; m > 2000 && i < np; i++) {
		y[i] = 100.0 * (double)i / (double)(np - 1);
		x[i] = ap_disp_quantile(s, m, y[i] / 100);
	}
	ap_chart_add_series(ch, AP_SERIES_LINE, NULL, x, y, np, AP_BLUE);
	ch->y.min = 0;
	ch->y.max = 100;
	return 0;
}

/* "9,962 of 10,000 samples (38 failed)" or "all 10,000 samples" into 'buf'. */
static void valid_text(size_t m, size_t n, char *buf, size_t size)
{
	if (m == n && n == 1)
		snprintf(buf, size, "its one sample");
	else if (m == n)
		snprintf(buf, size, "all %zu samples", n);
	else
		snprintf(buf, size, "%zu of %zu samples (%zu failed or missing)", m, n, n - m);
}

int ap_fig_disp_histogram(struct ap_figure *f, const struct ap_disp_data *d, size_t which)
{
	const struct ap_disp_series *o;
	struct ap_chart *h = &f->panel[0], *e = &f->panel[1];
	double *s, sc, q5, q50, q95, nom;
	char valid[96];
	size_t m, i;
	int k;

	ap_figure_init(f, "disp-histogram", 2, 2, AP_FIGURE_WIDTH, FIG_HN);
	if (which >= d->nout)
		return 0;
	o = &d->out[which];
	sc = series_scale(o);
	nom = o->nominal * sc;
	ap_chart_init(h, "Histogram", series_label(o), "Samples per bin");
	ap_chart_init(e, "Cumulative distribution (ECDF)", series_label(o), "Samples at or below (%)");
	if (!(s = ap_figure_alloc(f, d->n)))
		return -1;
	m = finite_sorted(o->v, d->n, sc, s);
	if (d->n_all > d->n)
		snprintf(valid, sizeof valid, "%zu of the first %zu samples", m, d->n);
	else
		valid_text(m, d->n, valid, sizeof valid);
	snprintf(f->title, sizeof f->title, "Dispersion of %s: histogram and cumulative distribution", series_label(o));
	if (m == 0) {
		snprintf(f->caption, sizeof f->caption, "No sample of %s has a value (%s).", series_label(o), valid);
		snprintf(f->alt, sizeof f->alt, "No data: no sample of %s has a value.", series_label(o));
		return 0;
	}
	if ((k = hist_series(f, h, s, m)) < 0 || ecdf_series(f, e, s, m) != 0)
		return -1;
	q5 = ap_disp_quantile(s, m, 0.05);
	q50 = ap_disp_quantile(s, m, 0.50);
	q95 = ap_disp_quantile(s, m, 0.95);
	if (isfinite(nom))
		ap_chart_add_marker(h, AP_MARK_VLINE, nom, 0, ap_figure_label(f, "nominal %.5g", nom), AP_BLACK);
	ap_chart_add_marker(h, AP_MARK_VLINE, q5, 0, ap_figure_label(f, "P5 %.5g", q5), AP_VERMILLION);
	ap_chart_add_marker(h, AP_MARK_VLINE, q50, 0, ap_figure_label(f, "P50 %.5g", q50), AP_GREEN);
	ap_chart_add_marker(h, AP_MARK_VLINE, q95, 0, ap_figure_label(f, "P95 %.5g", q95), AP_VERMILLION);
	for (i = 0; i < 3; i++) {
		static const double p[3] = { 5, 50, 95 };
		double q = ap_disp_quantile(s, m, p[i] / 100);

		ap_chart_add_marker(e, AP_MARK_POINT, q, p[i], ap_figure_label(f, "P%.0f", p[i]),
		                    i == 1 ? AP_GREEN : AP_VERMILLION);
	}
	if (isfinite(nom))
		ap_chart_add_marker(e, AP_MARK_VLINE, nom, 0, ap_figure_label(f, "nominal"), AP_BLACK);
	snprintf(f->caption, sizeof f->caption,
	         "%s over %s: the histogram in %s and the empirical cumulative "
	         "distribution. P5 %.5g, P50 %.5g, P95 %.5g (type 7 percentiles: linear between order statistics)%s; "
	         "range %.5g to %.5g. Failed samples are left out, not counted as zero.",
	         series_label(o), valid, k > 1 ? ap_figure_label(f, "%d bins (Freedman-Diaconis width)", k) : "one bin",
	         q5, q50, q95,
	         isfinite(nom) ? ap_figure_label(f, "; the line marked 'nominal' is the nominal flight's %.5g", nom) : "", s[0],
	         s[m - 1]);
	snprintf(f->alt, sizeof f->alt, "Histogram and cumulative distribution of %s over %zu samples: P5 %.5g, P50 "
	         "%.5g, P95 %.5g, range %.5g to %.5g.", series_label(o), m, q5, q50, q95, s[0], s[m - 1]);
	return 0;
}

/* --- box plots -------------------------------------------------------------------------- */

/* One output's box at x = 'x' (deviations 's', 'm' sorted) into the outline, median and
 * outlier arrays at their counts; returns the upper whisker's end. */
static double box_add(const double *s, size_t m, double x, double *bx, double *by, size_t *nb, double *mx,
                      double *my, size_t *nm, double *ox, double *oy, size_t *no, size_t omax)
{
	double q1 = ap_disp_quantile(s, m, 0.25), q3 = ap_disp_quantile(s, m, 0.75), med = ap_disp_quantile(s, m, 0.5);
	double iqr = q3 - q1, wlo = q1, whi = q3, hw = 0.3;
	const double px[] = { x - hw, x + hw, x + hw, x - hw, x - hw, NAN, x, x, NAN, x - hw / 2, x + hw / 2, NAN,
	                      x, x, NAN, x - hw / 2, x + hw / 2, NAN };
	double py[18];
	size_t i, nout = 0, step;

	for (i = 0; i < m; i++)
		if (s[i] >= q1 - 1.5 * iqr) {
			wlo = s[i];
			break;
		}
	for (i = m; i-- > 0;)
		if (s[i] <= q3 + 1.5 * iqr) {
			whi = s[i];
			break;
		}
	py[0] = py[1] = py[4] = q1;
	py[2] = py[3] = q3;
	py[6] = q3;
	py[7] = py[9] = py[10] = whi;
	py[12] = q1;
	py[13] = py[15] = py[16] = wlo;
	py[5] = py[8] = py[11] = py[14] = py[17] = NAN;
	for (i = 0; i < 18; i++) {
		bx[*nb] = px[i];
		by[(*nb)++] = py[i];
	}
	mx[*nm] = x - hw;
	my[(*nm)++] = med;
	mx[*nm] = x + hw;
	my[(*nm)++] = med;
	mx[*nm] = my[*nm] = NAN;
	(*nm)++;
	for (i = 0; i < m; i++)
		nout += s[i] < wlo || s[i] > whi;
	step = nout > omax ? (nout + omax - 1) / omax : 1;
	for (i = 0, nout = 0; i < m; i++)
		if ((s[i] < wlo || s[i] > whi) && nout++ % step == 0) {
			ox[*no] = x;
			oy[(*no)++] = s[i];
		}
	return whi;
}

int ap_fig_disp_boxes(struct ap_figure *f, const struct ap_disp_data *d)
{
	size_t np = (d->nout + BOX_PER_PANEL - 1) / BOX_PER_PANEL, p, i, per, omax = 400;
	double *s, *dev;
	int vs_median = 0;

	np = np < 1 ? 1 : np > AP_FIGURE_MAX_PANELS ? AP_FIGURE_MAX_PANELS : np;
	ap_figure_init(f, "disp-boxes", np, 1, AP_FIGURE_WIDTH, FIG_H1 * (double)np);
	per = (d->nout + np - 1) / np;
	snprintf(f->title, sizeof f->title, "Dispersion of every output: box plots of the deviation from nominal");
	if (!(s = ap_figure_alloc(f, d->n)) || !(dev = ap_figure_alloc(f, d->n)))
		return -1;
	for (p = 0; p < np; p++) {
		struct ap_chart *ch = &f->panel[p];
		size_t k0 = p * per, k1 = k0 + per > d->nout ? d->nout : k0 + per, nb = 0, nm = 0, no = 0, k;
		double *bx, *by, *mx, *my, *ox, *oy, *zx, *zy;

		ap_chart_init(ch, np > 1 ? ap_figure_label(f, "Outputs %zu to %zu", k0 + 1, k1) : NULL,
		              "Output (named at its box)",
		              "Deviation from nominal (%)");
		if (k1 <= k0)
			continue;
		if (!(bx = ap_figure_alloc(f, 2 * (18 + 3 + omax) * (k1 - k0))) || !(zx = ap_figure_alloc(f, 4)))
			return -1;
		zy = zx + 2;
		by = bx + 18 * (k1 - k0);
		mx = by + 18 * (k1 - k0);
		my = mx + 3 * (k1 - k0);
		ox = my + 3 * (k1 - k0);
		oy = ox + omax * (k1 - k0);
		for (k = k0; k < k1; k++) {
			const struct ap_disp_series *o = &d->out[k];
			double ref = o->nominal, whi;
			size_t m;

			m = finite_sorted(o->v, d->n, 1, s);
			if (m == 0)
				continue;
			if (!isfinite(ref) || ref == 0) {
				ref = ap_disp_quantile(s, m, 0.5);
				vs_median = 1;
			}
			for (i = 0; i < m; i++)
				dev[i] = ref != 0 ? (s[i] - ref) / fabs(ref) * 100 : s[i] - ref;
			whi = box_add(dev, m, (double)(k - k0 + 1), bx, by, &nb, mx, my, &nm, ox, oy, &no, omax);
			ap_chart_add_marker(ch, AP_MARK_POINT, (double)(k - k0 + 1), whi,
			                    ap_figure_label(f, "%s%s", series_label(o),
			                                    isfinite(o->nominal) && o->nominal != 0 ? "" : " (vs median)"),
			                    AP_BLUE);
		}
		/* the nominal's line first, under the boxes and their medians */
		zx[0] = 0;
		zx[1] = (double)(k1 - k0) + 1;
		zy[0] = zy[1] = 0;
		ap_chart_add_series(ch, AP_SERIES_LINE, NULL, zx, zy, 2, AP_GREY)->dashed = 1;
		ap_chart_add_series(ch, AP_SERIES_LINE, NULL, bx, by, nb, AP_BLUE);
		ap_chart_add_series(ch, AP_SERIES_LINE, NULL, mx, my, nm, AP_VERMILLION);
		if (no)
			ap_chart_add_series(ch, AP_SERIES_SCATTER, NULL, ox, oy, no, AP_GREY);
		ch->x.min = 0.4;
		ch->x.max = (double)(k1 - k0) + 0.6;
	}
	snprintf(f->caption, sizeof f->caption,
	         "Each output over the samples as its deviation from the nominal flight in %% of the nominal value%s: "
	         "the box spans the quartiles P25 to P75, the red line is the median, the whiskers reach the furthest "
	         "sample within 1.5 times the interquartile range, the grey points are samples beyond it%s. Failed "
	         "samples are left out. The dashed grey line is the nominal (0 %%).",
	         vs_median ? " (outputs marked 'vs median' have no nominal value, or a zero one: from their median)" : "",
	         d->n > omax ? " (at most 400 drawn per output)" : "");
	snprintf(f->alt, sizeof f->alt, "Box plots of the deviation from nominal in percent of %zu outputs over %zu "
	         "samples.", d->nout, d->n);
	return 0;
}

/* --- the output against the inputs ------------------------------------------------------- */

/* Pearson's correlation of the finite pairs of 'x' and 'y'; 0 when undefined. */
static double correlation(const double *x, const double *y, size_t n)
{
	double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, m = 0;
	size_t i;

	for (i = 0; i < n; i++)
		if (isfinite(x[i]) && isfinite(y[i])) {
			sx += x[i];
			sy += y[i];
			m++;
		}
	if (m < 2)
		return 0;
	for (i = 0; i < n; i++)
		if (isfinite(x[i]) && isfinite(y[i])) {
			double a = x[i] - sx / m, b = y[i] - sy / m;

			sxx += a * a;
			syy += b * b;
			sxy += a * b;
		}
	return sxx > 0 && syy > 0 ? sxy / sqrt(sxx * syy) : 0;
}

size_t ap_disp_strongest_input(const struct ap_disp_data *d, size_t which)
{
	size_t k, best = 0;
	double r = -1;

	for (k = 0; which < d->nout && k < d->nin; k++) {
		double c = fabs(correlation(d->in[k].v, d->out[which].v, d->n));

		if (c > r) {
			r = c;
			best = k;
		}
	}
	return best;
}

/* The inputs the panels show: every input but 'colour_by' (unless it is the only one),
 * strongest correlation with the output first, at most AP_FIGURE_MAX_PANELS. */
static size_t scatter_inputs(const struct ap_disp_data *d, size_t which, size_t colour_by, size_t *pick)
{
	double r[AP_FIGURE_MAX_PANELS];
	size_t k, n = 0, j;

	for (k = 0; k < d->nin; k++) {
		double c;

		if (k == colour_by && d->nin > 1)
			continue;
		c = fabs(correlation(d->in[k].v, d->out[which].v, d->n));
		for (j = n; j > 0 && r[j - 1] < c; j--)
			if (j < AP_FIGURE_MAX_PANELS) {
				r[j] = r[j - 1];
				pick[j] = pick[j - 1];
			}
		if (j < AP_FIGURE_MAX_PANELS) {
			r[j] = c;
			pick[j] = k;
			if (n < AP_FIGURE_MAX_PANELS)
				n++;
		}
	}
	return n;
}

#define NBANDS 4

/* The band edges of the colouring input: its quartiles (fewer bands for few samples). */
static size_t colour_bands(const struct ap_figure *f, const double *c, size_t n, double sc, double *s, double *edge)
{
	size_t m = finite_sorted(c, n, sc, s), nb = m < NBANDS ? m : NBANDS, i;

	(void)f;
	if (m == 0 || s[m - 1] == s[0])
		nb = m ? 1 : 0;
	for (i = 0; i <= nb; i++)
		edge[i] = ap_disp_quantile(s, m, (double)i / (double)nb);
	return nb;
}

static size_t band_of(double v, const double *edge, size_t nb)
{
	size_t b = 0;

	while (b + 1 < nb && v > edge[b + 1])
		b++;
	return b;
}

static const enum ap_colour band_colour[NBANDS] = { AP_BLUE, AP_SKY, AP_ORANGE, AP_VERMILLION };

/* One panel of the scatter: output 'o' against input 'x', coloured by 'c' in bands. */
static int scatter_panel(struct ap_figure *f, struct ap_chart *ch, const struct ap_disp_data *d,
                         const struct ap_disp_series *o, const struct ap_disp_series *x,
                         const struct ap_disp_series *c, const double *edge, size_t nb, size_t stride, int legend)
{
	size_t cap = d->n / stride + 1, i, b, at = 0;
	double *px = ap_figure_alloc(f, 2 * cap), *py, so = series_scale(o), sx = series_scale(x);
	double sc = series_scale(c);

	if (!px)
		return -1;
	py = px + cap;
	ap_chart_init(ch, ap_figure_label(f, "Against %s", series_label(x)), series_label(x), series_label(o));
	for (b = 0; b < nb; b++) {
		size_t start = at;

		for (i = 0; i < d->n; i += stride) {
			double cv = c->v[i] * sc;

			if (!isfinite(o->v[i]) || !isfinite(x->v[i]) || !isfinite(cv) || band_of(cv, edge, nb) != b)
				continue;
			px[at] = x->v[i] * sx;
			py[at++] = o->v[i] * so;
		}
		ap_chart_add_series(ch, AP_SERIES_SCATTER,
		                    legend ? (nb == 1 ? ap_figure_label(f, "all %.4g", edge[0])
		                              : ap_figure_label(f, "%.4g to %.4g", edge[b], edge[b + 1])) : NULL,
		                    px + start, py + start, at - start, band_colour[b]);
	}
	if (legend) {
		ch->legend = AP_LEGEND_TOP_RIGHT;
		ch->note = ap_figure_label(f, "colour: %s", series_label(c));
	}
	return 0;
}

int ap_fig_disp_scatter(struct ap_figure *f, const struct ap_disp_data *d, size_t which, size_t colour_by)
{
	size_t pick[AP_FIGURE_MAX_PANELS], np = 0, nb = 0, stride, p, shown;
	double edge[NBANDS + 1], *s, ylo = NAN, yhi = NAN;
	const struct ap_disp_series *o, *c;
	char list[512] = "", left[96] = "";

	if (which < d->nout && colour_by < d->nin)
		np = scatter_inputs(d, which, colour_by, pick);
	ap_figure_init(f, "disp-scatter", np ? np : 1, np ? (int)np : 1, AP_FIGURE_WIDTH, FIG_HN);
	if (np == 0) {
		snprintf(f->title, sizeof f->title, "Output against the inputs");
		snprintf(f->caption, sizeof f->caption, "No sampled input to plot the output against.");
		snprintf(f->alt, sizeof f->alt, "No data: no sampled input.");
		return 0;
	}
	o = &d->out[which];
	c = &d->in[colour_by];
	if (!(s = ap_figure_alloc(f, d->n)))
		return -1;
	nb = colour_bands(f, c->v, d->n, series_scale(c), s, edge);
	stride = d->n > SHOW_MAX ? (d->n + SHOW_MAX - 1) / SHOW_MAX : 1;
	{ /* one y range for every panel, with room at the top for the colour legend */
		size_t m = finite_sorted(o->v, d->n, series_scale(o), s);

		if (m && s[m - 1] > s[0]) {
			double span = s[m - 1] - s[0];

			ylo = s[0] - 0.03 * span;
			yhi = s[m - 1] + (nb > 1 ? 0.6 : 0.1) * span;
		}
	}
	for (p = 0; p < np; p++) {
		if (scatter_panel(f, &f->panel[p], d, o, &d->in[pick[p]], c, edge, nb, stride, p == 0) != 0)
			return -1;
		f->panel[p].y.min = ylo;
		f->panel[p].y.max = yhi;
		snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", p ? ", " : "", series_label(&d->in[pick[p]]));
	}
	shown = np + (d->nin > 1);
	if (d->nin > shown)
		snprintf(left, sizeof left, " (%zu more inputs, weaker, are not drawn)", d->nin - shown);
	snprintf(f->title, sizeof f->title, "%s against the sampled inputs", series_label(o));
	snprintf(f->caption, sizeof f->caption,
	         "%s of each sample against %s, strongest linear correlation first%s; each point coloured by the %s "
	         "band of %s it falls in (the legend gives each band's range). %s Failed samples are left out.",
	         series_label(o), list, left, nb == NBANDS ? "quartile" : "quantile", series_label(c),
	         stride > 1 ? ap_figure_label(f, "One sample in %zu (of %zu) is drawn.", stride, d->n)
	                    : ap_figure_label(f, "All %zu samples are drawn.", d->n));
	snprintf(f->alt, sizeof f->alt, "Scatter plots of %s against %s, coloured by %s.", series_label(o), list,
	         series_label(c));
	return 0;
}

/* --- the convergence of the percentiles -------------------------------------------------- */

/* Merge the sorted 'a' ('na') and 'b' ('nb') into 'out'. */
static void merge(const double *a, size_t na, const double *b, size_t nb, double *out)
{
	size_t i = 0, j = 0, k = 0;

	while (i < na && j < nb)
		out[k++] = a[i] <= b[j] ? a[i++] : b[j++];
	while (i < na)
		out[k++] = a[i++];
	while (j < nb)
		out[k++] = b[j++];
}

#define CONV_STEPS AP_DISP_CONV_STEPS

size_t ap_disp_conv_counts(size_t n, size_t *k)
{
	size_t step, nk = 0, done = 0;

	for (step = 0; step <= CONV_STEPS && done < n; step++) {
		/* log-spaced counts from 10 (or n) to n */
		double lo = log((double)(n < 10 ? n : 10)), hi = log((double)n);
		size_t c = (size_t)llround(exp(lo + (hi - lo) * (double)step / CONV_STEPS));

		if (c <= done)
			continue;
		k[nk++] = done = c;
	}
	return nk;
}

int ap_fig_disp_convergence(struct ap_figure *f, const struct ap_disp_data *d, size_t which)
{
	const struct ap_disp_series *o;
	struct ap_chart *ch = &f->panel[0];
	double *buf, *tmp, *chunk, *xs, *q, sc, nom;
	size_t step, done = 0, m = 0, np = 0, counts[CONV_STEPS + 1], nk, n = d->n;
	int given = which == 0 && d->conv && d->nconv;

	ap_figure_init(f, "disp-convergence", 1, 1, AP_FIGURE_WIDTH, FIG_H1);
	if (which >= d->nout)
		return 0;
	o = &d->out[which];
	sc = series_scale(o);
	nom = o->nominal * sc;
	ap_chart_init(ch, NULL, "Samples drawn", ap_figure_label(f, "Percentile of %s", series_label(o)));
	ch->x.log = 1;
	if (!(buf = ap_figure_alloc(f, given ? 1 : 3 * d->n)) || !(xs = ap_figure_alloc(f, 4 * (CONV_STEPS + 1))))
		return -1;
	tmp = buf + d->n;
	chunk = tmp + d->n;
	q = xs + CONV_STEPS + 1;
	if (given) { /* over all the samples, from the caller */
		for (step = 0; step < d->nconv && step <= CONV_STEPS; step++) {
			const double *row = d->conv + AP_DISP_CONV_COLS * step;

			if (!isfinite(row[1]))
				continue;
			xs[np] = row[0];
			q[np] = row[1] * sc;
			q[CONV_STEPS + 1 + np] = row[2] * sc;
			q[2 * (CONV_STEPS + 1) + np] = row[3] * sc;
			np++;
		}
		n = d->n_all;
	}
	nk = given ? 0 : ap_disp_conv_counts(d->n, counts);
	for (step = 0; step < nk; step++) {
		size_t k = counts[step], nc;
		double *t;

		nc = finite_sorted(o->v + done, k - done, sc, chunk);
		merge(buf, m, chunk, nc, tmp);
		t = buf, buf = tmp, tmp = t;
		m += nc;
		done = k;
		if (m == 0)
			continue;
		xs[np] = (double)k;
		q[np] = ap_disp_quantile(buf, m, 0.05);
		q[CONV_STEPS + 1 + np] = ap_disp_quantile(buf, m, 0.50);
		q[2 * (CONV_STEPS + 1) + np] = ap_disp_quantile(buf, m, 0.95);
		np++;
	}
	ap_chart_add_series(ch, AP_SERIES_LINE_POINTS, "P95", xs, q + 2 * (CONV_STEPS + 1), np, AP_VERMILLION);
	ap_chart_add_series(ch, AP_SERIES_LINE_POINTS, "P50", xs, q + CONV_STEPS + 1, np, AP_GREEN);
	ap_chart_add_series(ch, AP_SERIES_LINE_POINTS, "P5", xs, q, np, AP_BLUE);
	ch->legend = AP_LEGEND_TOP_RIGHT;
	if (isfinite(nom))
		ap_chart_add_marker(ch, AP_MARK_HLINE, 0, nom, ap_figure_label(f, "nominal %.5g", nom), AP_BLACK);
	snprintf(f->title, sizeof f->title, "Convergence of the percentiles of %s with the sample count",
	         series_label(o));
	if (np)
		snprintf(f->caption, sizeof f->caption,
		         "P5, P50 and P95 of %s over the first k samples (in the order they were drawn; failed samples "
		         "left out), at %zu counts k from %.0f to %zu spaced evenly on the log axis. At all %zu samples: "
		         "P5 %.5g, P50 %.5g, P95 %.5g. The curves settle as the sample grows; the tails (P5, P95) settle "
		         "last.", series_label(o), np, xs[0], n, n, q[np - 1], q[CONV_STEPS + np],
		         q[2 * (CONV_STEPS + 1) + np - 1]);
	else
		snprintf(f->caption, sizeof f->caption, "No sample of %s has a value.", series_label(o));
	snprintf(f->alt, sizeof f->alt, "P5, P50 and P95 of %s against the number of samples, on a log axis.",
	         series_label(o));
	return 0;
}

/* --- the impact points -------------------------------------------------------------------- */

/* 'lon' - 'ref' in degrees, in [-180, 180). */
static double dlon(double lon, double ref)
{
	double x = fmod(lon - ref + 540.0, 360.0);

	return (x < 0 ? x + 360.0 : x) - 180.0;
}

/* The impact points as east and north displacements (km) from their mean, into 'e' and
 * 'nn'; the mean into '*lat0', '*lon0'. Returns the count of points. */
size_t ap_disp_impact_en(const struct ap_disp_data *d, double *e, double *nn, double *lat0, double *lon0)
{
	double slat = 0, slon = 0, ref = NAN, c;
	size_t i, m = 0;

	for (i = 0; i < d->n; i++) {
		double la = d->impact_lat_deg[i], lo = d->impact_lon_deg[i];

		if (!isfinite(la) || !isfinite(lo))
			continue;
		if (isnan(ref))
			ref = lo;
		slat += la;
		slon += dlon(lo, ref);
		m++;
	}
	*lat0 = m ? slat / (double)m : NAN;
	*lon0 = m ? ref + slon / (double)m : NAN;
	c = cos(*lat0 * M_PI / 180);
	for (i = 0; i < d->n; i++) {
		double la = d->impact_lat_deg[i], lo = d->impact_lon_deg[i];

		if (!isfinite(la) || !isfinite(lo) || m == 0) {
			e[i] = nn[i] = NAN;
			continue;
		}
		/* the local plane tangent at the mean point: fine for a spread of a few hundred km */
		e[i] = dlon(lo, *lon0) * M_PI / 180 * EARTH_KM * c;
		nn[i] = (la - *lat0) * M_PI / 180 * EARTH_KM;
	}
	return m;
}

/* The ellipse of 'cv' at 'chi2' as a closed line of 'np' points into 'x', 'y'. */
static void ellipse_xy(const struct ap_disp_cov *cv, double chi2, double *x, double *y, size_t np)
{
	double a, b, th;
	size_t i;

	ap_disp_cov2_axes(cv, chi2, &a, &b, &th);
	for (i = 0; i < np; i++) {
		double t = 2 * M_PI * (double)i / (double)(np - 1), u = a * cos(t), v = b * sin(t);

		x[i] = cv->mx + u * cos(th) - v * sin(th);
		y[i] = cv->my + u * sin(th) + v * cos(th);
	}
}

/* The great-circle distance (km) and initial bearing (degrees from north) from 1 to 2. */
static void range_bearing(double lat1, double lon1, double lat2, double lon2, double *km, double *deg)
{
	double p1 = lat1 * M_PI / 180, p2 = lat2 * M_PI / 180, dl = dlon(lon2, lon1) * M_PI / 180;
	double h = pow(sin((p2 - p1) / 2), 2) + cos(p1) * cos(p2) * pow(sin(dl / 2), 2);

	*km = 2 * EARTH_KM * asin(sqrt(fmin(1, h)));
	*deg = fmod(atan2(sin(dl) * cos(p2), cos(p1) * sin(p2) - sin(p1) * cos(p2) * cos(dl)) * 180 / M_PI + 360, 360);
}

/* Axis ends that show the points and the 99 % ellipse with about equal scales on both
 * axes of the full-width figure (plot area about 610 x 470 points). */
static void equal_axes(struct ap_chart *ch, const double *x, const double *y, size_t n)
{
	double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY, cx, cy, hx, hy, r = 610.0 / 470.0;
	size_t i;

	for (i = 0; i < n; i++)
		if (isfinite(x[i]) && isfinite(y[i])) {
			x0 = fmin(x0, x[i]), x1 = fmax(x1, x[i]);
			y0 = fmin(y0, y[i]), y1 = fmax(y1, y[i]);
		}
	if (!(x1 >= x0))
		return;
	cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
	hx = fmax((x1 - x0) / 2 * 1.08, 1e-3), hy = fmax((y1 - y0) / 2 * 1.08, 1e-3);
	if (hx / hy < r)
		hx = hy * r;
	else
		hy = hx / r;
	ch->x.min = cx - hx, ch->x.max = cx + hx;
	ch->y.min = cy - hy, ch->y.max = cy + hy;
}

int ap_fig_disp_impacts(struct ap_figure *f, const struct ap_disp_data *d)
{
	struct ap_chart *ch = &f->panel[0];
	struct ap_disp_cov cv;
	double *e, *nn, *ex, *ey, lat0, lon0, frac[3], km, brg, a[3], b[3], th, hx;
	size_t m, i, ne = 121, stride;
	static const enum ap_colour ec[3] = { AP_GREEN, AP_ORANGE, AP_VERMILLION };
	char where[200] = "";

	ap_figure_init(f, "disp-impacts", 1, 1, AP_FIGURE_WIDTH, FIG_HMAP);
	ap_chart_init(ch, NULL, "East of the mean impact point (km)", "North of the mean impact point (km)");
	snprintf(f->title, sizeof f->title, "Impact points and their coverage ellipses");
	if (!d->impact_lat_deg || !d->impact_lon_deg) {
		snprintf(f->caption, sizeof f->caption, "No impact points: the flights were not 3-DOF.");
		snprintf(f->alt, sizeof f->alt, "No data: no impact points.");
		return 0;
	}
	if (!(e = ap_figure_alloc(f, 2 * d->n)) || !(ex = ap_figure_alloc(f, 6 * ne)))
		return -1;
	nn = e + d->n;
	ey = ex + 3 * ne;
	m = ap_disp_impact_en(d, e, nn, &lat0, &lon0);
	stride = d->n > 4 * SHOW_MAX ? (d->n + 4 * SHOW_MAX - 1) / (4 * SHOW_MAX) : 1;
	if (stride > 1) { /* the drawn points: every stride-th, the rest NAN (the stats use all) */
		double *sx = ap_figure_alloc(f, 2 * d->n);

		if (!sx)
			return -1;
		for (i = 0; i < d->n; i++) {
			sx[i] = i % stride ? NAN : e[i];
			sx[d->n + i] = i % stride ? NAN : nn[i];
		}
		ap_chart_add_series(ch, AP_SERIES_SCATTER, NULL, sx, sx + d->n, d->n, AP_BLUE);
	} else {
		ap_chart_add_series(ch, AP_SERIES_SCATTER, NULL, e, nn, d->n, AP_BLUE);
	}
	if (m && isfinite(d->launch_lat_deg) && isfinite(d->launch_lon_deg)) {
		range_bearing(d->launch_lat_deg, d->launch_lon_deg, lat0, lon0, &km, &brg);
		snprintf(where, sizeof where, "The mean impact point, %.4f\xc2\xb0 %c %.4f\xc2\xb0 %c, is %.1f km from the "
		         "launch site at a bearing of %.0f\xc2\xb0. ", fabs(lat0), lat0 < 0 ? 'S' : 'N', fabs(lon0),
		         lon0 < 0 ? 'W' : 'E', km, brg);
	}
	if (ap_disp_cov2(e, nn, d->n, &cv) != 0) {
		snprintf(f->caption, sizeof f->caption, "%sThe impact points of %zu samples that came down; too few (or "
		         "all on one line) for a covariance, so no coverage ellipses are drawn.", where, m);
		snprintf(f->alt, sizeof f->alt, "Impact points of %zu samples, without coverage ellipses.", m);
		return 0;
	}
	for (i = 0; i < 3; i++) {
		ellipse_xy(&cv, ap_disp_chi2_2[i], ex + i * ne, ey + i * ne, ne);
		frac[i] = ap_disp_cov2_fraction(&cv, e, nn, d->n, ap_disp_chi2_2[i]);
		ap_disp_cov2_axes(&cv, ap_disp_chi2_2[i], &a[i], &b[i], &th);
		ap_chart_add_series(ch, AP_SERIES_LINE, ap_figure_label(f, "%.0f %% ellipse: holds %.1f %%",
		                                                        100 * ap_disp_coverage_p[i], 100 * frac[i]),
		                    ex + i * ne, ey + i * ne, ne, ec[i]);
	}
	ch->legend = AP_LEGEND_TOP_RIGHT;
	ap_chart_add_marker(ch, AP_MARK_POINT, 0, 0, ap_figure_label(f, "mean impact"), AP_BLACK);
	equal_axes(ch, ex + 2 * ne, ey + 2 * ne, ne);
	{ /* the points may reach past the 99 % ellipse: widen to hold them too */
		struct ap_chart tmp = *ch;

		equal_axes(&tmp, e, nn, d->n);
		if (tmp.x.max - tmp.x.min > ch->x.max - ch->x.min) {
			ch->x = tmp.x;
			ch->y = tmp.y;
		}
		/* room at the top for the legend (also in the phone's narrower figure), the same
		 * share added to x to keep the scales equal */
		hx = ch->x.max - ch->x.min;
		ch->y.max += 0.3 * (ch->y.max - ch->y.min);
		ch->x.min -= 0.15 * hx;
		ch->x.max += 0.15 * hx;
		ch->x.label = "East of the mean impact point (km)";
		ch->y.label = "North of the mean impact point (km)";
	}
	snprintf(f->caption, sizeof f->caption,
	         "%sThe impact points of %zu samples that came down (of %zu), as east and north displacements from "
	         "their mean on the local tangent plane, in km. The ellipses bound 50 %%, 90 %% and 99 %% of a "
	         "bivariate normal with the sample's mean and covariance (Mahalanobis distance squared within the "
	         "chi-square(2) quantiles 1.386, 4.605, 9.210; semi-axes %.3g x %.3g, %.3g x %.3g and %.3g x %.3g km, "
	         "major axis %.0f\xc2\xb0 from east). They hold %.1f %%, %.1f %% and %.1f %% of the samples: where "
	         "that differs from the nominal share, the impacts are not normally distributed. An n-sigma ellipse "
	         "is not a coverage region: in two dimensions the 1-, 2- and 3-sigma ellipses hold only 39.3 %%, "
	         "86.5 %% and 98.9 %% of a normal sample.%s",
	         where, m, d->n, a[0], b[0], a[1], b[1], a[2], b[2], th * 180 / M_PI, 100 * frac[0], 100 * frac[1],
	         100 * frac[2], stride > 1 ? ap_figure_label(f, " One point in %zu is drawn; the statistics use all.",
	                                                      stride) : "");
	snprintf(f->alt, sizeof f->alt, "Impact points of %zu samples around their mean, with the 50, 90 and 99 percent "
	         "coverage ellipses holding %.1f, %.1f and %.1f percent of them.", m, 100 * frac[0], 100 * frac[1],
	         100 * frac[2]);
	return 0;
}

/* --- the tornado chart -------------------------------------------------------------------- */

/* Whether item 'a' ranks before item 'b': a larger swing, or the same swing and first. */
static int before(const struct ap_tornado_item *items, size_t a, size_t b)
{
	double sa = fabs(items[a].hi - items[a].lo), sb = fabs(items[b].hi - items[b].lo);

	if (!isfinite(sa))
		sa = 0;
	if (!isfinite(sb))
		sb = 0;
	return sa != sb ? sa > sb : a < b;
}

/* A bar from 0 to 'v' at height y +- hh, as 'nl' horizontal lines (3 points each). */
static void bar_lines(double v, double y, double hh, size_t nl, double *x, double *yy)
{
	size_t j;

	for (j = 0; j < nl; j++) {
		x[3 * j] = 0;
		x[3 * j + 1] = isfinite(v) ? v : 0;
		x[3 * j + 2] = NAN;
		yy[3 * j] = yy[3 * j + 1] = y - hh + 2 * hh * (double)j / (double)(nl - 1);
		yy[3 * j + 2] = NAN;
	}
}

/* Sort the indices 'idx' of 'items' by swing, largest first (ties in input order): an
 * insertion sort, as the inputs are few. */
static void sort_by_swing(const struct ap_tornado_item *items, size_t n, size_t *idx)
{
	size_t i;

	for (i = 0; i < n; i++) {
		size_t v = i, j = i;

		for (; j > 0 && before(items, v, idx[j - 1]); j--)
			idx[j] = idx[j - 1];
		idx[j] = v;
	}
}

int ap_fig_tornado(struct ap_figure *f, const struct ap_tornado_item *items, size_t n, const char *out_label)
{
	struct ap_chart *ch = &f->panel[0];
	size_t k = n > TORNADO_MAX ? TORNADO_MAX : n, r, nl, *idx;
	double *lx, *ly, *hx, *hy, big = 0, hh = 0.2;
	const char *ol = out_label && *out_label ? out_label : "the output";
	char list[640] = "";

	ap_figure_init(f, "disp-tornado", 1, 1, AP_FIGURE_WIDTH, k > 6 ? FIG_H1 + 30.0 * (double)(k - 6) : FIG_H1);
	ap_chart_init(ch, NULL, ap_figure_label(f, "Change in %s, input at -1 SD and +1 SD", ol),
	              "Input, largest swing at the top");
	snprintf(f->title, sizeof f->title, "Tornado chart: the swing of %s over each input's dispersion", ol);
	if (k == 0) {
		snprintf(f->caption, sizeof f->caption, "No trade factors to rank.");
		snprintf(f->alt, sizeof f->alt, "No data: no trade factors.");
		return 0;
	}
	/* lines close enough to read as solid: the plot is about f->height - 80 points high */
	nl = (size_t)ceil(2 * hh * (f->height - 80) / ((double)k + 0.6) / 0.9);
	nl = nl < 2 ? 2 : nl;
	if (!(idx = malloc(n * sizeof *idx)))
		return -1;
	if (!(lx = ap_figure_alloc(f, 12 * nl * k))) {
		free(idx);
		return -1;
	}
	ly = lx + 3 * nl * k;
	hx = ly + 3 * nl * k;
	hy = hx + 3 * nl * k;
	sort_by_swing(items, n, idx);
	for (r = 0; r < k; r++) {
		const struct ap_tornado_item *it = &items[idx[r]];
		double y = (double)(k - r), lo = isfinite(it->lo) ? it->lo : 0, hi = isfinite(it->hi) ? it->hi : 0;
		double end = fabs(hi) >= fabs(lo) ? hi : lo;

		bar_lines(lo, y + hh + 0.02, hh, nl, lx + 3 * nl * r, ly + 3 * nl * r);
		bar_lines(hi, y - hh - 0.02, hh, nl, hx + 3 * nl * r, hy + 3 * nl * r);
		big = fmax(big, fmax(fabs(lo), fabs(hi)));
		ap_chart_add_marker(ch, AP_MARK_POINT, end, fabs(hi) >= fabs(lo) ? y - hh : y + hh,
		                    ap_figure_label(f, "%s", it->name ? it->name : "?"), AP_BLACK);
		snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s %+.4g / %+.4g", r ? "; " : "",
		         it->name ? it->name : "?", lo, hi);
	}
	free(idx);
	ap_chart_add_series(ch, AP_SERIES_LINE, "input at -1 SD", lx, ly, 3 * nl * k, AP_BLUE);
	ap_chart_add_series(ch, AP_SERIES_LINE, "input at +1 SD", hx, hy, 3 * nl * k, AP_VERMILLION);
	ap_chart_add_marker(ch, AP_MARK_VLINE, 0, 0, NULL, AP_BLACK);
	ch->legend = AP_LEGEND_BOTTOM_RIGHT;
	big = big > 0 ? big : 1;
	ch->x.min = -big * 1.45;
	ch->x.max = big * 1.45;
	ch->y.min = 0.3;
	ch->y.max = (double)k + 0.7;
	snprintf(f->caption, sizeof f->caption,
	         "The change in %s when one input moves to one standard deviation below (blue) and above (red) its "
	         "nominal value, the others held at theirs (trade factors scaled by each input's dispersion), sorted "
	         "by the swing between the two: %s.%s", ol, list,
	         n > k ? ap_figure_label(f, " The %zu inputs with the smallest swings are not drawn.", n - k) : "");
	snprintf(f->alt, sizeof f->alt, "Tornado chart of %zu inputs by their swing of %s.", k, ol);
	return 0;
}

/* --- the page ----------------------------------------------------------------------------- */

#define PAGE_FIGS 6

/* The report's look, inline (the page stands alone: no template folder), light and dark. */
static const char page_css[] =
	":root { --fg: #1d1f21; --muted: #5f6368; --bg: #ffffff; --panel: #f6f7f9; --rule: #d9dce1;\n"
	"  --accent: #0072b2; --fig-frame: #d9dce1;\n"
	"  --font: \"DejaVu Sans\", system-ui, -apple-system, \"Segoe UI\", Roboto, sans-serif; }\n"
	"* { box-sizing: border-box; }\n"
	"html { font-size: 16px; }\n"
	"body { margin: 0 auto; max-width: 72rem; padding: 1.5rem 1.25rem 3rem; font-family: var(--font);\n"
	"  line-height: 1.55; color: var(--fg); background: var(--bg); }\n"
	"header { border-bottom: 3px solid var(--accent); padding-bottom: 1rem; margin-bottom: 1.25rem; }\n"
	".kicker { margin: 0; color: var(--accent); font-weight: bold; letter-spacing: 0.04em; text-transform: uppercase;\n"
	"  font-size: 0.8rem; }\n"
	"h1 { font-size: 1.9rem; line-height: 1.25; margin: 0.3rem 0 0.6rem; overflow-wrap: anywhere; }\n"
	"h2 { font-size: 1.35rem; margin: 2.2rem 0 0.8rem; padding-bottom: 0.25rem; border-bottom: 1px solid var(--rule); }\n"
	"a { color: var(--accent); }\n"
	".table-scroll { overflow-x: auto; max-width: 100%; }\n"
	"table { border-collapse: collapse; margin: 0.4rem 0 1rem; font-size: 0.93rem; }\n"
	"th, td { padding: 0.32rem 0.6rem; border-bottom: 1px solid var(--rule); text-align: left; vertical-align: top; }\n"
	"thead th { border-bottom: 2px solid var(--fg); font-weight: bold; vertical-align: bottom; }\n"
	"td { white-space: nowrap; }\n"
	"td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; }\n"
	"tbody tr:hover { background: var(--panel); }\n"
	"figure { margin: 1.6rem 0 2.2rem; }\n"
	"figure img { display: block; width: 100%; max-width: 962px; height: auto; border: 1px solid var(--fig-frame);\n"
	"  border-radius: 4px; background: var(--bg); }\n"
	"figure a, figure picture { display: block; }\n"
	"figcaption { margin-top: 0.55rem; font-size: 0.93rem; max-width: 60rem; }\n"
	"footer { margin-top: 3rem; padding-top: 0.8rem; border-top: 1px solid var(--rule); color: var(--muted);\n"
	"  font-size: 0.85rem; }\n"
	"@media (max-width: 40rem) {\n"
	"  body { padding: 1rem 0.75rem 2rem; }\n"
	"  h1 { font-size: 1.5rem; }\n"
	"  th, td { padding: 0.3rem 0.45rem; }\n"
	"}\n"
	"@media (prefers-color-scheme: dark) {\n"
	"  :root { --fg: #e6e7e9; --muted: #a0a4aa; --bg: #16181b; --panel: #23262b; --rule: #3a3e45; --accent: #56b4e9;\n"
	"    --fig-frame: #4a4f57; }\n"
	"}\n"
	"@media print {\n"
	"  :root { --fg: #000; --muted: #444; --bg: #fff; --panel: #f2f2f2; --rule: #999; --accent: #000; }\n"
	"  body { max-width: none; padding: 0; }\n"
	"  .table-scroll { overflow: visible; }\n"
	"  figure, table { break-inside: avoid; }\n"
	"}\n";

/* The four PNGs of 'f' under 'dir'/figures/. */
static enum ap_status write_pngs(const struct ap_figure *f, const char *dir, const char *software,
                                 struct ap_diag *diag)
{
	static const char *const suffix[4] = { "", "-dark", "-narrow", "-narrow-dark" };
	struct ap_writer_meta meta = { software, f->caption, ap_writer_create_date() };
	char path[4300];
	enum ap_status st;
	unsigned v;

	for (v = 0; v < 4; v++) {
		snprintf(path, sizeof path, "%s/figures/%s%s.png", dir, f->id, suffix[v]);
		if ((st = ap_figure_write_png_variant(f, path, 2.0, v, &meta, diag)) != AP_OK)
			return st;
	}
	return AP_OK;
}

/* Whether a table cell reads as a number (right-aligned). */
static int is_num(const char *s)
{
	if (!s)
		return 0;
	while (*s == ' ')
		s++;
	if (*s == '+' || *s == '-')
		s++;
	else if (strncmp(s, "\xe2\x88\x92", 3) == 0)
		s += 3;
	return (*s >= '0' && *s <= '9') || (*s == '.' && s[1] >= '0' && s[1] <= '9');
}

static void page_table(struct ap_buf *b, const char *const *head, const char *const *rows, size_t nrows,
                       size_t ncols)
{
	size_t i, k;

	ap_buf_addf(b, "<section id=\"summary\">\n<h2>Summary</h2>\n<div class=\"table-scroll\">\n<table>\n");
	if (head) {
		ap_buf_addf(b, "<thead>\n<tr>");
		for (k = 0; k < ncols; k++) {
			ap_buf_addf(b, "<th scope=\"col\"%s>", k && rows && nrows && is_num(rows[k]) ? " class=\"num\"" : "");
			ap_buf_add_html(b, head[k] ? head[k] : "");
			ap_buf_addf(b, "</th>");
		}
		ap_buf_addf(b, "</tr>\n</thead>\n");
	}
	ap_buf_addf(b, "<tbody>\n");
	for (i = 0; rows && i < nrows; i++) {
		ap_buf_addf(b, "<tr>");
		for (k = 0; k < ncols; k++) {
			const char *c = rows[i * ncols + k];

			ap_buf_addf(b, "<td%s>", k && is_num(c) ? " class=\"num\"" : "");
			ap_buf_add_html(b, c ? c : "");
			ap_buf_addf(b, "</td>");
		}
		ap_buf_addf(b, "</tr>\n");
	}
	ap_buf_addf(b, "</tbody>\n</table>\n</div>\n</section>\n");
}

static void page_figure(struct ap_buf *b, const struct ap_figure *f, size_t n)
{
	double w, h;

	ap_figure_size(f, 0, &w, &h);
	ap_buf_addf(b, "<figure id=\"fig-%s\">\n<a href=\"figures/%s.png\"><picture>"
	            "<source media=\"(prefers-color-scheme: dark) and (max-width: 40rem)\" srcset=\"figures/%s-narrow-dark.png\">"
	            "<source media=\"(prefers-color-scheme: dark)\" srcset=\"figures/%s-dark.png\">"
	            "<source media=\"(max-width: 40rem)\" srcset=\"figures/%s-narrow.png\">"
	            "<img src=\"figures/%s.png\" alt=\"", f->id, f->id, f->id, f->id, f->id, f->id);
	ap_buf_add_html(b, f->alt);
	ap_buf_addf(b, "\" width=\"%.0f\" height=\"%.0f\"></picture></a>\n<figcaption><strong>Figure %zu. ", w, h, n);
	ap_buf_add_html(b, f->title);
	ap_buf_addf(b, ".</strong> ");
	ap_buf_add_html(b, f->caption);
	ap_buf_addf(b, "</figcaption>\n</figure>\n");
}

/* Build the page's figures into 'fig'; returns how many, -1 out of memory. */
static int page_figures(const struct ap_disp_data *d, const struct ap_tornado_item *tornado, size_t ntornado,
                        struct ap_figure *fig)
{
	size_t n = 0, i;
	int rc = 0;

	if (d->nout) {
		rc |= ap_fig_disp_histogram(&fig[n++], d, 0);
		rc |= ap_fig_disp_boxes(&fig[n++], d);
		if (d->nin)
			rc |= ap_fig_disp_scatter(&fig[n++], d, 0, ap_disp_strongest_input(d, 0));
		rc |= ap_fig_disp_convergence(&fig[n++], d, 0);
	}
	if (d->impact_lat_deg && d->impact_lon_deg)
		rc |= ap_fig_disp_impacts(&fig[n++], d);
	if (tornado && ntornado)
		rc |= ap_fig_tornado(&fig[n++], tornado, ntornado, d->nout ? series_label(&d->out[0]) : NULL);
	for (i = 0; !rc && d->n_all > d->n && i < n; i++) /* drawn from the first samples only */
		if (strcmp(fig[i].id, "disp-tornado") != 0 && (strcmp(fig[i].id, "disp-convergence") != 0 || !d->conv)) {
			size_t len = strlen(fig[i].caption);

			snprintf(fig[i].caption + len, sizeof fig[i].caption - len,
			         " Drawn from the first %zu of the %zu samples (the summary's numbers are of all of them).",
			         d->n, d->n_all);
		}
	return rc ? -(int)n - 1 : (int)n;
}

enum ap_status ap_disp_page_write(const char *dir, const struct ap_disp_data *d, const char *const *head,
                                  const char *const *rows, size_t nrows, size_t ncols,
                                  const struct ap_tornado_item *tornado, size_t ntornado,
                                  const char *software, struct ap_diag *diag)
{
	struct ap_figure fig[PAGE_FIGS];
	const char *title = d->title && *d->title ? d->title : "Monte Carlo dispersion";
	char path[4300];
	struct ap_buf b;
	struct stat sb;
	enum ap_status st = AP_OK;
	int nfig;
	size_t i;

	ap_buf_init(&b);
	memset(fig, 0, sizeof fig);
	errno = 0;
	nfig = page_figures(d, tornado, ntornado, fig);
	if (nfig < 0) {
		nfig = -nfig - 1;
		st = ap_diag_set(diag, AP_ENOMEM, "out of memory drawing the dispersion's figures");
		goto out;
	}
	if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
		st = ap_diag_set(diag, AP_EIO, "%s: %s", dir, errno && errno != EEXIST ? strerror(errno) : "not a folder");
		goto out;
	}
	snprintf(path, sizeof path, "%s/figures", dir);
	if (mkdir(path, 0777) != 0 && errno != EEXIST) {
		st = ap_diag_set(diag, AP_EIO, "%s: %s", path, strerror(errno));
		goto out;
	}
	for (i = 0; i < (size_t)nfig; i++)
		if ((st = write_pngs(&fig[i], dir, software, diag)) != AP_OK)
			goto out;
	ap_buf_addf(&b, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
	            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
	            "<meta name=\"color-scheme\" content=\"light dark\">\n<meta name=\"generator\" content=\"");
	ap_buf_add_html(&b, software ? software : "apogee");
	ap_buf_addf(&b, "\">\n<title>");
	ap_buf_add_html(&b, title);
	ap_buf_addf(&b, "</title>\n<style>\n%s</style>\n</head>\n<body>\n<header>\n<p class=\"kicker\">apogee "
	            "dispersion</p>\n<h1>", page_css);
	ap_buf_add_html(&b, title);
	ap_buf_addf(&b, "</h1>\n<p>%zu samples, %zu outputs, %zu sampled inputs.", d->n_all > d->n ? d->n_all : d->n,
	            d->nout, d->nin);
	if (d->note) {
		ap_buf_addf(&b, " ");
		ap_buf_add_html(&b, d->note);
	}
	ap_buf_addf(&b, "</p>\n</header>\n<main>\n");
	page_table(&b, head, rows, nrows, ncols);
	ap_buf_addf(&b, "<section id=\"figures\">\n<h2>Figures</h2>\n");
	for (i = 0; i < (size_t)nfig; i++)
		page_figure(&b, &fig[i], i + 1);
	ap_buf_addf(&b, "</section>\n</main>\n<footer>\n<p>Made by ");
	ap_buf_add_html(&b, software ? software : "apogee");
	ap_buf_addf(&b, ". The same samples give the same files, byte for byte.</p>\n</footer>\n</body>\n</html>\n");
	if (b.oom) {
		st = ap_diag_set(diag, AP_ENOMEM, "out of memory writing the dispersion's page");
		goto out;
	}
	st = ap_report_write_file(dir, "dispersion.html", ap_report_put_buf, &b, diag);
out:
	for (i = 0; i < (size_t)nfig; i++)
		ap_figure_free(&fig[i]);
	ap_buf_free(&b);
	return st;
}
