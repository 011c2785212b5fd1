/* report_disp.h: the report's Dispersion section (a report definition's [dispersion],
 * run by the campaign): its text and tables (the summary of every output, the
 * thresholds, the regression coefficients and the tornado's swings), its figures (those
 * of fig_dispersion.h) and its files (the dispersion/ folder). index.html and report.pdf
 * both lay out what is built here. */
#ifndef AP_REPORT_DISP_H
#define AP_REPORT_DISP_H

#include "campaign.h"
#include "figure.h"
#include "report_sections.h"
#include "status.h"

/* The most figures of the section: histogram, box plots, scatter, convergence, impact
 * points (3-DOF), tornado. */
#define AP_REPORT_DISP_FIGS 6
/* Where its figures' files go, under the report's folder. */
#define AP_REPORT_DISP_FIG_DIR "dispersion/figures"

struct ap_report_disp {
	int have;                        /* the campaign ran a dispersion */
	char intro[1536];                /* what was sampled and how */
	char summary_note[768];          /* how to read the summary table */
	struct ap_report_table summary;  /* a column per output, a row per statistic */
	char failed_note[512];           /* "" or the failed samples and why */
	struct ap_report_table thresholds;
	char thresholds_note[256];
	struct ap_report_table src;      /* per input: SRCs and the tornado's swings */
	char src_note[768];
	size_t nfig;                     /* the section's figures (set by the writer) */
};

/* Fill 'r' from c->disp ('have' 0 without one). */
void ap_report_disp_build(const struct ap_campaign *c, struct ap_report_disp *r);

/* Build the section's figures into 'out' (AP_REPORT_DISP_FIGS of them); returns how
 * many (0 without a dispersion), or (size_t)-1 with 'diag' set when out of memory. */
size_t ap_report_disp_figures(const struct ap_campaign *c, struct ap_figure *out, struct ap_diag *diag);

/* The dispersion's data files into 'dir'/dispersion/ (created): samples.jsonl,
 * summary.json, sensitivity.json. */
enum ap_status ap_report_disp_write_data(const struct ap_campaign *c, const char *dir, struct ap_diag *diag);

#endif
