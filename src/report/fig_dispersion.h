/* fig_dispersion.h: the figures and the page of a Monte Carlo dispersion (issue 12):
 * the histogram of an output with its ECDF, box plots of every output, the output
 * against each input (coloured by another), the convergence of P5, P50 and P95 against
 * the sample count, the impact points with coverage ellipses (3-DOF), and the tornado
 * chart of trade factors scaled by each input's dispersion. The report layer draws; the
 * numbers come in these structs (the dispersion's samples, as its command holds them). */
#ifndef AP_FIG_DISPERSION_H
#define AP_FIG_DISPERSION_H

#include <stddef.h>

#include "status.h"

struct ap_figure; /* figure.h */

/* One quantity over the samples: 'v[i]' for sample i (NAN for a failed sample). */
struct ap_disp_series {
	const char *name;    /* JSON key: "apogee_m", "stage1.thrust_scale" */
	const char *label;   /* axis label: "Apogee (km)" */
	double scale;        /* multiply for display: 1e-3 for m -> km */
	const double *v;
	double nominal;      /* the nominal flight's value (NAN: none) */
};

struct ap_disp_data {
	size_t n;                              /* samples */
	const struct ap_disp_series *out;      /* the outputs; out[0] is the headline (apogee) */
	size_t nout;
	const struct ap_disp_series *in;       /* the sampled inputs */
	size_t nin;
	const double *impact_lat_deg, *impact_lon_deg; /* NULL unless the flights were 3-DOF
	                                          and came down (NAN where a sample did not) */
	double launch_lat_deg, launch_lon_deg;
	const char *title;                     /* "Dispersion of the Pegasus XL (10,000 samples)" */
	/* a run too large to draw whole (disp_export.h): the figures draw the first 'n' of
	 * 'n_all' samples (0: n is all), but the convergence of out[0] comes over all of them
	 * as 'nconv' rows of AP_DISP_CONV_COLS: count, P5, P50, P95 (unscaled) */
	size_t n_all;
	const double *conv;
	size_t nconv;
	const char *note;                      /* a sentence for the page's header (NULL: none) */
};

#define AP_DISP_CONV_COLS 4
/* The counts at which the convergence figure takes the percentiles of the first k of
 * 'n' samples: log-spaced from 10 (or n) to n, at most AP_DISP_CONV_STEPS + 1 of them
 * (increasing; the duplicates of small n left out). Returns how many, into 'k'. */
#define AP_DISP_CONV_STEPS 60
size_t ap_disp_conv_counts(size_t n, size_t *k);

/* A trade factor scaled by its input's dispersion: the output's swing (in the output's
 * units) for the input at -1 and +1 standard deviation. */
struct ap_tornado_item {
	const char *name;   /* "stage1.thrust_scale" */
	double lo, hi;      /* output change at -1 SD and +1 SD */
};

/* Build the figures into 'f' (each returns 0, or -1 out of memory). 'which' is the output
 * index for the single-output figures. The convergence figure needs the samples in index
 * order (as the data are). The impact figure draws the 50 %, 90 % and 99 % coverage
 * ellipses of the impact points (from the sample mean and covariance of the east and
 * north displacements, the chi-square quantiles 1.386, 4.605, 9.210 for 2 degrees of
 * freedom) and states in its caption the fraction of samples each holds. The scatter
 * draws 'which' against every input but 'colour_by' (< d->nin; strongest correlation first,
 * at most 3 panels), coloured by the quartile band of input 'colour_by'. */
int ap_fig_disp_histogram(struct ap_figure *f, const struct ap_disp_data *d, size_t which);
int ap_fig_disp_boxes(struct ap_figure *f, const struct ap_disp_data *d);
int ap_fig_disp_scatter(struct ap_figure *f, const struct ap_disp_data *d, size_t which, size_t colour_by);
int ap_fig_disp_convergence(struct ap_figure *f, const struct ap_disp_data *d, size_t which);
int ap_fig_disp_impacts(struct ap_figure *f, const struct ap_disp_data *d);
int ap_fig_tornado(struct ap_figure *f, const struct ap_tornado_item *items, size_t n, const char *out_label);

/* Write the dispersion's page into folder 'dir' (existing): 'dispersion.html' with the
 * figures above as PNGs (wide and narrow, light and dark as the report's), a summary
 * table of the outputs (given as preformatted rows 'rows', 'nrows', each 'ncols' cells
 * with the header 'head'), atomically. 'tornado' may be NULL. AP_EIO naming the path on
 * failure. */
enum ap_status ap_disp_page_write(const char *dir, const struct ap_disp_data *d, const char *const *head,
                                  const char *const *rows, size_t nrows, size_t ncols,
                                  const struct ap_tornado_item *tornado, size_t ntornado,
                                  const char *software, struct ap_diag *diag);

/* --- helpers the figures use, public for their tests and the dispersion command ---------- */

/* The chi-square(2) quantiles of the coverage ellipses, -2 ln(1 - p), and their shares p
 * (0.50, 0.90, 0.99). */
extern const double ap_disp_chi2_2[3];
extern const double ap_disp_coverage_p[3];

/* The p-quantile (p in [0, 1]) of 'n' sorted values, Hyndman & Fan type 7 (linear
 * between order statistics); NAN for n = 0. */
double ap_disp_quantile(const double *sorted, size_t n, double p);

/* The sample mean and covariance (n - 1) of the pairs (x[i], y[i]) that are both finite. */
struct ap_disp_cov {
	size_t n;                 /* pairs used */
	double mx, my;
	double sxx, sxy, syy;
};

/* Fill 'c' from 'x', 'y' ('n' each). Returns 0, or -1 when fewer than 3 pairs are finite or
 * the covariance is singular (the points on one line): no ellipse then. */
int ap_disp_cov2(const double *x, const double *y, size_t n, struct ap_disp_cov *c);

/* The share of the finite pairs whose Mahalanobis distance squared from c's mean is at
 * most 'chi2' (inside the ellipse); NAN when 'c' is singular or no pair is finite. */
double ap_disp_cov2_fraction(const struct ap_disp_cov *c, const double *x, const double *y, size_t n, double chi2);

/* The ellipse (x - m)' C^-1 (x - m) = 'chi2': its semi-major and semi-minor axes 'a' >= 'b'
 * (sqrt(chi2 * eigenvalue), units of x) and the major axis's angle 'theta' (rad, from +x
 * towards +y, in (-pi/2, pi/2]). This function can't fail. */
void ap_disp_cov2_axes(const struct ap_disp_cov *c, double chi2, double *a, double *b, double *theta);

/* The impact points of 'd' (which must have them) as east and north displacements in km
 * from their mean point, on the plane tangent there (sphere of 6371 km), into 'e' and
 * 'north' (d->n each, NAN where a sample has none); the mean point into 'lat0', 'lon0'
 * (degrees). Returns the count of points. */
size_t ap_disp_impact_en(const struct ap_disp_data *d, double *e, double *north, double *lat0, double *lon0);

/* The input most correlated (|Pearson r|) with output 'which': what the page colours the
 * scatter by. 0 when there is none. */
size_t ap_disp_strongest_input(const struct ap_disp_data *d, size_t which);

#endif
