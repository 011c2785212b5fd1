/* report_req.h: a report's requirements as the report shows them: evaluated against the
 * numbers of its own data/summary.json (written to memory and read back, so a requirement
 * key and a summary.json key can never disagree), the compliance table's text (index.html
 * and report.pdf both lay it out), summary.json's "requirements" array, summary.md (a
 * Markdown summary for a pull-request comment) and the JUnit XML of --junit (with the
 * verification checks of verify_report.h). */
#ifndef AP_REPORT_REQ_H
#define AP_REPORT_REQ_H

#include <stdio.h>

#include "campaign.h"
#include "export.h"
#include "junit.h"
#include "reference.h"
#include "requirements.h"

struct ap_baseline;

/* Evaluate the requirements of 'def' on 'c' (after ap_campaign_run and any verification):
 * a flight key against ap_report_summary_json's numbers (without the requirements), a
 * statistic through ap_campaign_disp_value. AP_EDATA "path:line: ..." for a key summary.json
 * does not have; AP_ENOMEM. */
enum ap_status ap_report_req_evaluate(const struct ap_campaign *c, const struct ap_campaign_def *def,
                                      struct ap_req_eval *ev, struct ap_diag *diag);

/* One row of the compliance table, as text. 'cls' is "pass", "fail" or "not" (not evaluated). */
struct ap_req_row {
	char id[AP_REQ_ID], text[AP_REQ_TEXT];
	char required[64], achieved[96], margin[48], margin_pct[32], verdict[24], cls[8];
};

struct ap_req_table {
	struct ap_req_row row[AP_REQ_MAX];
	size_t n;
	int all_pass;
	char verdict[256];  /* "All 4 requirements pass." / "1 of 4 requirements fails: R-002." */
};

/* The compliance table of 'def' evaluated as 'ev' (n = 0 when the definition has none).
 * Values are shown in the unit the report's other tables use (km for a length over 10 km,
 * kPa or MPa for a pressure, g0, km/s for a speed over 1 km/s ...). */
void ap_report_req_table(const struct ap_campaign_def *def, const struct ap_req_eval *ev, struct ap_req_table *t);

/* summary.json's "requirements": [{id, key, op, limit, statistic, achieved, margin, pass}],
 * 'limit', 'achieved' and 'margin' in the key's unit; 'pass' false also for one not
 * evaluated (then 'achieved' is null and 'note' says why). */
void ap_report_req_json(struct ap_json *j, const struct ap_campaign_def *def, const struct ap_req_eval *ev);

/* What summary.md is made of; 'baseline' (--baseline, report_baseline.h) adds its deltas. */
struct ap_report_md {
	const struct ap_campaign *c;
	const struct ap_campaign_def *def;
	const struct ap_req_table *req;
	const struct ap_baseline *baseline;  /* NULL: none */
};

/* summary.md: the title, a one-line verdict, the requirements, the headline numbers (apogee
 * and its time, the 100 km crossings, the impact, max q, max acceleration, each stage's
 * delta-v) and the baseline deltas, sized for a pull-request comment (under 60 lines and
 * 4 KB: up to 15 requirements listed, each text cut at 80 bytes; beyond 15 only those not
 * passing, the others counted). A writer for ap_report_write_file ('arg' a struct
 * ap_report_md). */
void ap_report_req_put_md(FILE *f, const void *arg);

/* The JUnit cases of the requirements (classname "apogee.requirements", name "R-001
 * apogee_m >= 1000 km"; a failing or not evaluated one with a <failure> saying what was
 * required and achieved), their texts in 'store' (the caller's, alive while the cases are
 * used). Returns the cases written ('max' at most). */
struct ap_report_junit_store {
	char name[AP_REQ_MAX][256];
	char message[AP_REQ_MAX][320];
	char detail[AP_REQ_MAX][512];
};
size_t ap_report_req_junit_cases(const struct ap_campaign_def *def, const struct ap_req_eval *ev,
                                 struct ap_junit_case *cases, size_t max, struct ap_report_junit_store *store);

/* Write 'path' atomically: the suite "requirements", then (when the report verified) the
 * suite "verification" of its checks (verify_report.h: as apogee verify --junit, 'ref' the
 * definition's reference or NULL), then 'more' ('nmore' suites; may be NULL). AP_EIO
 * naming the file, AP_ENOMEM. */
enum ap_status ap_report_junit_write(const char *path, const struct ap_campaign *c, const struct ap_campaign_def *def,
                                     const struct ap_reference *ref, const struct ap_req_eval *ev,
                                     const struct ap_junit_suite *more, size_t nmore, struct ap_diag *diag);

#endif
