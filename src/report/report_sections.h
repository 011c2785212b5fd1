/* report_sections.h: what index.html and report.pdf both show, as text: the flight
 * summary rows and the comparison with published results, with the number formatting
 * both use. */
#ifndef AP_REPORT_SECTIONS_H
#define AP_REPORT_SECTIONS_H

#include <stddef.h>

#include "campaign.h"
#include "reference.h"

struct ap_report_row {
	char label[96], value[96], unit[16];
};

struct ap_report_summary {
	struct ap_report_row flight[16];
	size_t nflight;
	struct ap_report_row compare[AP_REFERENCE_MAX]; /* label, "theirs | ours | diff | rel" kept apart below */
	char cmp[AP_REFERENCE_MAX][4][32];
	size_t ncompare;
};

/* 'x' with 'dec' decimals into 'buf' (returned), or an em dash when it is not a number. */
const char *ap_report_num(char *buf, size_t size, double x, int dec);

/* A signed difference, without a sign when it rounds to zero. */
void ap_report_signed_num(char *buf, size_t size, double x, int dec);

/* The summary of 'c', compared with 'ref' (may be NULL: no comparison). */
void ap_report_summary_build(const struct ap_campaign *c, const struct ap_reference *ref,
                             struct ap_report_summary *s);

#endif
