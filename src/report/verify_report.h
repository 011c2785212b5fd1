/* verify_report.h: the verification suite (verify.h) where it meets the report layer:
 * a reference file's reported numbers as checks (the reference loader lives here), and
 * the checks as JUnit test cases (junit.h) for `apogee verify --junit` and the report's
 * --junit. */
#ifndef AP_VERIFY_REPORT_H
#define AP_VERIFY_REPORT_H

#include "junit.h"
#include "reference.h"
#include "verify.h"

/* Each row of 'ref' that 'c' computed, as an ap_verify_reported check "<name>-<quantity>"
 * (underscores as hyphens: "paper-apogee", "paper-stage-dv-1"), when 'c' flew the
 * reference's run (ap_reference_matches) and the row's study (ap_reference_row_matches).
 * Returns the checks added; 0 with 'why' (may be NULL; size 'size') saying why when the
 * run is not the reference's. */
size_t ap_verify_add_reference(struct ap_verify_suite *s, const struct ap_reference *ref, const char *name,
                               const struct ap_campaign *c, char *why, size_t size);

/* The campaign's verification as one suite: the checks ap_campaign_verify ran, then the
 * reference's (ap_verify_add_reference with 'ref' named 'name'; 'ref' may be NULL). */
void ap_verify_campaign_suite(struct ap_verify_suite *s, const struct ap_campaign *c,
                              const struct ap_reference *ref, const char *name);

/* The JUnit cases of a suite: one per check, classname "apogee.verify.<group>", name the
 * check's id; a failing one carries "expected E, achieved A (error X, tolerance T)" and
 * what it checks against where. The cases point into 'j' (and its suite's strings): keep
 * both alive while writing. 'j->suite' is the <testsuite name="verification">. */
struct ap_verify_junit {
	struct ap_junit_case cases[AP_VERIFY_MAX];
	char message[AP_VERIFY_MAX][192];
	char detail[AP_VERIFY_MAX][256];
	struct ap_junit_suite suite;
};
void ap_verify_junit_cases(const struct ap_verify_suite *s, struct ap_verify_junit *j);

/* A check's expected, achieved, error and tolerance as text (buffers of 'size'): values
 * to 'digits' significant digits, a relative error as "1.2e-09", a tolerance with "rel" or
 * its unit. For the CLI's table, the report's and the JUnit messages alike. */
void ap_verify_check_text(const struct ap_verify_check *k, int digits, char *expected, char *achieved,
                          char *error, char *tol, size_t size);

#endif
