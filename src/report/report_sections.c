/* report_sections.c: the text both index.html and report.pdf show (see report_sections.h). */
#include <config.h>

#include "report_sections.h"
#include "figures.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *ap_report_num(char *buf, size_t size, double x, int dec)
{
	if (!isfinite(x))
		snprintf(buf, size, "\u2014");
	else
		snprintf(buf, size, "%.*f", dec, fabs(x) < 0.5 * pow(10, -dec) ? 0.0 : x);
	return buf;
}

static void add_row(struct ap_report_summary *s, const char *label, const char *value, const char *unit)
{
	struct ap_report_row *r = &s->flight[s->nflight++];

	snprintf(r->label, sizeof r->label, "%s", label);
	snprintf(r->value, sizeof r->value, "%s", value);
	snprintf(r->unit, sizeof r->unit, "%s", unit);
}

/* Decimals for our side of a comparison: enough to show the difference from a figure
 * the paper gives to four digits. */
static int ref_decimals(const char *unit)
{
	return strcmp(unit, "s") == 0 ? 2 : 3;
}

void ap_report_signed_num(char *buf, size_t size, double x, int dec)
{
	if (fabs(x) < 0.5 * pow(10, -dec))
		snprintf(buf, size, "%.*f", dec, 0.0);
	else
		snprintf(buf, size, "%+.*f", dec, x);
}

void ap_report_summary_build(const struct ap_campaign *c, const struct ap_reference *ref, struct ap_report_summary *s)
{
	const struct ap_flight_result *r = &c->flight;
	char b[96], b2[64];
	size_t i;

	memset(s, 0, sizeof *s);
	ap_figures_mr_text(&c->vehicle, b, sizeof b);
	add_row(s, "Stage mass fractions", b, "");
	add_row(s, "Overall mass fraction", ap_report_num(b, sizeof b, ap_vehicle_mr_overall(&c->vehicle), 4), "");
	add_row(s, "Maximum altitude", ap_report_num(b, sizeof b, r->apogee / 1000, 3), "km");
	add_row(s, "Apogee time", ap_report_num(b, sizeof b, r->t_apogee, 2), "s");
	snprintf(b, sizeof b, "%s / %s", ap_report_num(b2, 32, r->mach_max_up, 3), ap_report_num(b2 + 32, 32, r->mach_max_down, 3));
	add_row(s, "Maximum Mach, ascent / descent", b, "");
	snprintf(b, sizeof b, "%s to %s", ap_report_num(b2, 32, r->t_karman_up, 2), ap_report_num(b2 + 32, 32, r->t_karman_down, 2));
	add_row(s, "Above 100 km", b, "s");
	add_row(s, "Time above 100 km", ap_report_num(b, sizeof b, r->t_karman_down - r->t_karman_up, 2), "s");
	add_row(s, "Impact (crash) time", ap_report_num(b, sizeof b, r->t_impact, 2), "s");
	add_row(s, "Impact speed", ap_report_num(b, sizeof b, r->v_impact, 1), "m/s");
	snprintf(b, sizeof b, "%llu", r->steps);
	add_row(s, "Integration steps", b, "");
	for (i = 0; ref && i < ref->n; i++) {
		const struct ap_reference_row *rr = &ref->row[i];
		double ours = ap_reference_ours(c, rr->quantity);
		int dec = ref_decimals(rr->unit);

		snprintf(s->compare[i].label, sizeof s->compare[i].label, "%s", rr->label);
		snprintf(s->compare[i].unit, sizeof s->compare[i].unit, "%s", rr->unit);
		snprintf(s->cmp[i][0], 32, "%s", rr->text);
		ap_report_num(s->cmp[i][1], 32, ours, dec);
		if (isfinite(ours)) {
			ap_report_signed_num(s->cmp[i][2], 32, ours - rr->value, dec);
			ap_report_signed_num(s->cmp[i][3], 28, 100 * (ours - rr->value) / rr->value, 2);
			strcat(s->cmp[i][3], " %");
		} else {
			snprintf(s->cmp[i][2], 32, "\u2014");
			snprintf(s->cmp[i][3], 32, "\u2014");
		}
		s->ncompare++;
	}
}
