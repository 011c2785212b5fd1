/* report_baseline.h: `apogee report --baseline DIR`: an earlier report read back (its
 * data/summary.json and data/trajectory.csv; the report layer never flies it again), the
 * changes from it to this run (diff.h, exact), and what the report shows of them: the
 * "Changes since the baseline" section's tables in the report's units (km, s, m/s ...),
 * the overlay figures (this run's altitude and speed against time, and for a 3-DOF
 * flight altitude against downrange, over the baseline's drawn in grey), and a short
 * Markdown table for summary.md. */
#ifndef AP_REPORT_BASELINE_H
#define AP_REPORT_BASELINE_H

#include <stdio.h>

#include "campaign.h"
#include "diff.h"
#include "json_read.h"
#include "report_sections.h"

struct ap_figure; /* figure.h (Cairo): the CLI includes this header without Cairo's */

/* The most figures ap_baseline_figures adds. */
#define AP_BASELINE_FIGURES 3

struct ap_baseline {
	char dir[4096];              /* as given */
	char summary[4200];          /* DIR/data/summary.json */
	char trajectory[4200];       /* DIR/data/trajectory.csv */
	struct ap_jdoc old;          /* the baseline's summary.json */
	/* the baseline's trace: time (s), altitude (m), velocity (m/s: the vertical speed of
	 * a 3-DOF flight), downrange (m; only when 'has_downrange') */
	double *t, *h, *v, *x;
	size_t n;
	int has_downrange;
	/* after ap_baseline_compare: this run's summary.json (as written) and the changes */
	struct ap_jdoc run;
	struct ap_diff diff;
	int compared;
};

/* Read the report in 'dir' into 'b' (overwritten; free with ap_baseline_free even on
 * error). AP_EINVAL when 'dir' is missing or not a report folder (no data/summary.json
 * or data/trajectory.csv), AP_EDATA when one of them cannot be read or parsed (the
 * message names the file and its line). */
enum ap_status ap_baseline_load(struct ap_baseline *b, const char *dir, struct ap_diag *diag);

/* Compare the baseline with this run: 'put_summary' writes this run's summary.json
 * (the report's own writer, given 'arg'), which is read back and compared exactly.
 * AP_ENOMEM, or AP_EDATA should the text not read back (a bug). */
typedef void (*ap_baseline_summary_fn)(FILE *f, const void *arg);
enum ap_status ap_baseline_compare(struct ap_baseline *b, ap_baseline_summary_fn put_summary, const void *arg,
                                   struct ap_diag *diag);

void ap_baseline_free(struct ap_baseline *b);

/* The changes as a table in the report's units: key, unit, baseline, this run, change,
 * relative change. 'part' 0 holds the flight's own keys (those of `apogee fly --json`),
 * 1 the studies' (grid, stage sweeps, verification, convergence); from change 'first'
 * of that part, at most AP_REPORT_ROWS rows. Returns the number of that part's changes
 * (call again from first + AP_REPORT_ROWS for the next rows). */
size_t ap_baseline_table(const struct ap_baseline *b, int part, size_t first, struct ap_report_table *t);

/* One row of the table in the report's units: the unit ("km", "" for none), the
 * baseline's and this run's values, the change and the relative change ("-3.33 %"),
 * each at most AP_REPORT_CELL bytes; an absent value is an em dash. Units by the key's
 * suffix: _m in km (3 decimals), _s in s (2), _mps in m/s (1), _kg in kg (1), _pa in kPa
 * (3), _g0 (3), _deg in degrees (3), _ns in MN s (3), others with 6 significant digits;
 * up to four more digits until the two values differ in print (a smaller change shows in
 * the change alone, with two significant digits). */
void ap_baseline_cells(const struct ap_diff_entry *e, char unit[AP_REPORT_CELL], char old[AP_REPORT_CELL],
                       char new[AP_REPORT_CELL], char abs[AP_REPORT_CELL], char rel[AP_REPORT_CELL]);

/* Is this change one of the flight's own keys (part 0) rather than a study's? */
int ap_baseline_is_flight_key(const char *path);

/* The section's opening sentence: what was compared and how many values changed. */
void ap_baseline_intro(const struct ap_baseline *b, char *buf, size_t size);

/* Add the overlay figures of this run 'c' over the baseline to 'out' (room for
 * AP_BASELINE_FIGURES), '*n' (their count) set; AP_ENOMEM with 'diag' (the figures
 * made so far are freed, '*n' 0). */
enum ap_status ap_baseline_figures(const struct ap_baseline *b, const struct ap_campaign *c, struct ap_figure *out,
                                   size_t *n, struct ap_diag *diag);

/* index.html's values for the section (templates/report.html): have_baseline,
 * baseline_intro, the list baseline_parts (title, fold: "1" for the studies' part, shown
 * folded; rows: key, unit, old, new, abs, rel), and have_baseline_figures with
 * baseline_figures (id, n, title, what, sep: ",", " and" or "") of the figures among
 * 'fig' made by ap_baseline_figures. Nothing when 'b' is NULL or not compared. */
struct ap_tpl;
void ap_baseline_tpl(struct ap_tpl *t, const struct ap_baseline *b, const struct ap_figure *fig, size_t nfig);

/* summary.md's hook: the changes as a short Markdown table (the flight's top-level
 * numbers, at most 15 rows, in the report's units) and a line counting the rest; "No
 * changes since the baseline." when nothing changed. Nothing when 'b' is NULL or not
 * compared. */
void ap_baseline_write_md(FILE *f, const struct ap_baseline *b);

#endif
