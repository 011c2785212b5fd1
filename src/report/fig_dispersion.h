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
};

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
 * freedom) and states in its caption the fraction of samples each holds. */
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

#endif
