/* report_html.h: index.html, the report's page, from the template folder's report.html
 * and report.css. */
#ifndef AP_REPORT_HTML_H
#define AP_REPORT_HTML_H

#include "figure.h"
#include "report.h"
#include "report_sections.h"

/* Write 'dir'/index.html (and 'dir'/report.css unless o->self_contained) for 'c', whose
 * figures 'fig' ('nfig') are already written under 'dir'/figures/ (read back for data
 * URIs when self-contained). */
enum ap_status ap_report_html_write(const struct ap_campaign *c, const struct ap_report_opts *o,
                                    const struct ap_report_summary *s, const struct ap_figure *fig, size_t nfig,
                                    const char *dir, struct ap_diag *diag);

#endif
