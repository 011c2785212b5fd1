/* verify_report.c: the reference's numbers as verification checks, and the checks as
 * JUnit cases (see verify_report.h). */
#include <config.h>

#include "verify_report.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

size_t ap_verify_add_reference(struct ap_verify_suite *s, const struct ap_reference *ref, const char *name,
                               const struct ap_campaign *c, char *why, size_t size)
{
	char id[40], src[96], row_why[400];
	size_t i, n = 0, k;

	if (!ap_reference_matches(ref, c, why ? why : row_why, why ? size : sizeof row_why))
		return 0;
	snprintf(src, sizeof src, "%s, as printed (%s.ini)", ref->title, name);
	for (i = 0; i < ref->n; i++) {
		const struct ap_reference_row *rr = &ref->row[i];
		double ours = ap_reference_ours(c, rr->quantity);

		if (!isfinite(ours) || !ap_reference_row_matches(ref, rr, c, row_why, sizeof row_why))
			continue;
		snprintf(id, sizeof id, "%s-%s", name, rr->quantity);
		for (k = 0; id[k]; k++)
			if (id[k] == '_')
				id[k] = '-';
		if (ap_verify_reported(s, id, rr->label, src, rr->text, ours, rr->unit))
			n++;
	}
	return n;
}

void ap_verify_campaign_suite(struct ap_verify_suite *s, const struct ap_campaign *c,
                              const struct ap_reference *ref, const char *name)
{
	*s = c->checks;
	if (ref && c->verified)
		ap_verify_add_reference(s, ref, name, c, NULL, 0);
}

void ap_verify_check_text(const struct ap_verify_check *k, int digits, char *expected, char *achieved, char *error,
                          char *tol, size_t size)
{
	snprintf(expected, size, "%.*g", digits, k->expected);
	snprintf(achieved, size, "%.*g", digits, k->achieved);
	if (!isfinite(k->error))
		snprintf(error, size, "\u2014");
	else
		snprintf(error, size, k->rel ? "%+.1e" : "%+.3g", k->error);
	if (k->rel)
		snprintf(tol, size, "%g rel", k->tol);
	else
		snprintf(tol, size, "%g%s%s", k->tol, k->unit[0] ? " " : "", k->unit);
}

static const char *const classnames[AP_VERIFY_NGROUPS] = {
	"apogee.verify.closed-form", "apogee.verify.order", "apogee.verify.reference", "apogee.verify.atmosphere"
};

void ap_verify_junit_cases(const struct ap_verify_suite *s, struct ap_verify_junit *j)
{
	char e[48], a[48], err[48], tol[48];
	size_t i;

	for (i = 0; i < s->n && i < AP_VERIFY_MAX; i++) {
		const struct ap_verify_check *k = &s->check[i];
		struct ap_junit_case *jc = &j->cases[i];

		ap_verify_check_text(k, 10, e, a, err, tol, sizeof e);
		snprintf(j->message[i], sizeof j->message[i], "expected %s%s%s, achieved %s (error %s, tolerance %s)", e,
		         k->unit[0] ? " " : "", k->unit, a, err, tol);
		snprintf(j->detail[i], sizeof j->detail[i], "%s; expected from %s", k->what, k->source);
		*jc = (struct ap_junit_case){ classnames[k->group], k->id, 0, !k->pass, 0, k->pass ? NULL : j->message[i],
			                      k->pass ? NULL : j->detail[i] };
	}
	j->suite = (struct ap_junit_suite){ "verification", j->cases, i };
}
