/* report_pdf.h: report.pdf, the report as one PDF: the summary, the verification and
 * every figure as a vector page. */
#ifndef AP_REPORT_PDF_H
#define AP_REPORT_PDF_H

#include "figure.h"
#include "report.h"
#include "report_sections.h"

/* Write report.pdf at 'path' (atomically) for 'c' and its figures. */
enum ap_status ap_report_pdf_write(const char *path, const struct ap_campaign *c, const struct ap_report_opts *o,
                                   const struct ap_report_summary *s, const struct ap_figure *fig, size_t nfig,
                                   struct ap_diag *diag);

#endif
