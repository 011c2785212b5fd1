/* disp_export.h: the files of a Monte Carlo dispersion (issue 12), from what the core
 * computed: the definition's echo (definition.json), one sample's line of samples.jsonl
 * (and reading it back), summary.json, sensitivity.json, the summary table as text, and
 * the page (dispersion.html with its figures, fig_dispersion.h). `apogee dispersion`,
 * `apogee merge` and a report that embeds a dispersion write them through these, so the
 * same results give the same bytes wherever they are written. The report layer: it
 * writes, it never flies a sample.
 *
 * A whole folder, from a finished accumulator (dispersion.h):
 *
 *     struct ap_disp_stat st[AP_DISP_NOUT];
 *     struct ap_disp_thr_stat ts[AP_DISP_MAX_THRESHOLDS];
 *     struct ap_disp_src src;
 *     ap_disp_acc_summary(&acc, def.seed, st, ts, &diag);
 *     ap_disp_acc_src(&acc, &def, &src, &diag);
 *     struct ap_disp_export e = { &def, echo_text, 1, 1, &acc, st, ts, &src, nominal, tornado, ntornado };
 *     ap_disp_export_folder(dir, &e, "apogee " PACKAGE_VERSION, &diag);
 */
#ifndef AP_DISP_EXPORT_H
#define AP_DISP_EXPORT_H

#include <stdint.h>
#include <stdio.h>

#include "dispersion.h"
#include "fig_dispersion.h"
#include "flight.h"
#include "status.h"
#include "vehicle.h"

/* Everything a dispersion's summary, sensitivity and page say. All borrowed. */
struct ap_disp_export {
	const struct ap_disp_def *def;       /* the definition (seed, thresholds, nout; the inputs,
	                                        for the page and sensitivity.json: a definition
	                                        read back from an echo has none) */
	const char *echo;                    /* definition.json's text (ap_disp_export_definition_json),
	                                        embedded in summary.json as "definition" */
	unsigned shard_k, shard_n;           /* shard K/N (1/1: the whole run; a shard has no page) */
	const struct ap_disp_acc *acc;       /* the samples accumulated in index order: counts,
	                                        failures, and what the figures draw */
	const struct ap_disp_stat *st;       /* acc->nout outputs' statistics (ap_disp_acc_summary) */
	const struct ap_disp_thr_stat *ts;   /* the thresholds' (ap_disp_acc_summary) */
	const struct ap_disp_src *src;       /* the regression coefficients (ap_disp_acc_src); NULL:
	                                        none (no sensitivity.json, no line in the table) */
	const double *nominal;               /* the nominal flight's outputs (AP_DISP_NOUT, NAN where
	                                        none); NULL: not flown */
	const struct ap_tornado_item *tornado; /* the apogee's swing per input (km); NULL: none */
	size_t ntornado;
};

/* definition.json: what decides the samples ('d' bound, 'v' the nominal vehicle, 'o' the
 * flight options, 'hash' ap_disp_def_hash), one member a line, '\n' at the end. */
void ap_disp_export_definition_json(FILE *f, const struct ap_disp_def *d, const struct ap_vehicle *v,
                                    const struct ap_flight_opts *o, uint64_t hash);

/* Read back what the summary needs from definition.json's 'text' into 'd' (overwritten):
 * samples, seed, the outputs and the thresholds, and the definition hash into '*hash'.
 * Returns 0, or -1 for a text that is not one of ours (the caller names the file). */
int ap_disp_export_definition_read(const char *text, struct ap_disp_def *d, uint64_t *hash);

/* The definition an echo describes, as a definition file for ap_disp_def_load: its
 * [dispersion] (samples, seed, every input's distribution, every threshold) and its
 * [report] model keys (method, payload_kg, dt_s, rtol, atol; not the vehicle), written
 * to 'f' with the echo's numbers as they stand (they read back exactly); the vehicle's
 * name (not its file) into 'vehicle_name'. What `apogee merge` flies the nominal flight
 * and the tornado from. Returns 0, or -1 for an echo that is not one of ours. */
int ap_disp_export_definition_ini(FILE *f, const char *text, char *vehicle_name, size_t vsize);

/* The threshold's test as the definition writes it: "apogee_m >= 1100000". */
void ap_disp_export_threshold_text(char *buf, size_t size, const struct ap_disp_threshold *t);

/* One sample's line of samples.jsonl, '\n' included: {"sample": I, "inputs": {...},
 * "outputs": {...}} or, failed, {"sample": I, "inputs": {...}, "error": "...", "reason": "..."}.
 * The caller checks ferror. */
void ap_disp_export_sample_line(FILE *f, const struct ap_disp_def *d, const struct ap_disp_sample *s);

/* Read back a line of ours (without its '\n'): its index, its 'nout' outputs (NAN: null;
 * all NAN for a failed sample), whether it failed and its reason. Returns 0, or -1 for a
 * line that is not one. */
int ap_disp_export_sample_parse(const char *line, size_t nout, uint64_t *index, double *out, int *failed,
                                char *reason, size_t rsize);

/* summary.json: the echo, the shard (if one), the sample and failure counts, each
 * output's mean, sd, min, max, P1..P99 with their 95 % intervals and the Wilks bounds,
 * and each threshold's probability with its Wilson and Clopper-Pearson intervals. */
void ap_disp_export_summary_json(FILE *f, const struct ap_disp_export *e);

/* sensitivity.json: every output's R^2 and standardized regression coefficients (e->src,
 * which must be set). */
void ap_disp_export_sensitivity_json(FILE *f, const struct ap_disp_export *e);

/* The summary as a text table (what `apogee dispersion` prints): the counts, every
 * output's mean, sd, P5, P50, P95 with intervals, the failures, the thresholds and the
 * apogee's regression coefficients, largest first. */
void ap_disp_export_table(FILE *f, const struct ap_disp_export *e);

/* 'dir'/dispersion.html and 'dir'/figures/ (fig_dispersion.h's page: the summary table
 * and the figures of e->acc's samples, the inputs drawn again from e->def, the nominal
 * values and the tornado where given), atomically. A whole run or a merge only (sample i
 * of the accumulator is sample i of the definition). AP_EIO naming the path, AP_ENOMEM. */
enum ap_status ap_disp_export_page(const char *dir, const struct ap_disp_export *e, const char *software,
                                   struct ap_diag *diag);

/* The whole folder's results: 'dir'/summary.json, and unless e is a shard
 * dispersion.html with its figures and, with e->src, sensitivity.json; each atomically
 * (samples.jsonl and definition.json are the caller's: it streams them). */
enum ap_status ap_disp_export_folder(const char *dir, const struct ap_disp_export *e, const char *software,
                                     struct ap_diag *diag);

#endif
