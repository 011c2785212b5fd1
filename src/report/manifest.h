/* manifest.h: a report's provenance: the SHA-256 of every file it read (definition,
 * vehicle, motors, thrust curves, pitch, atmosphere, Cd and wind tables, the reference,
 * the --baseline report's summary.json and trajectory.csv, the templates), the program
 * (version, git commit, compiler and flags), the solver settings the reference flight
 * used, the seed, SOURCE_DATE_EPOCH and the command that reproduces it. summary.json
 * carries it as "manifest", index.html and report.pdf show it, and `apogee report
 * --check` compares a rerun's with it (ap_manifest_compare).
 *
 * Paths are recorded relative to the share folder (the source tree, or the installed
 * $(pkgdatadir)) when below it, else relative to the definition's folder when below that,
 * else as they were given, so the same report made from two checkouts is the same bytes. */
#ifndef AP_MANIFEST_H
#define AP_MANIFEST_H

#include <stddef.h>

#include "report.h"
#include "sha256.h"

#define AP_MANIFEST_MAX_INPUTS 96

struct ap_manifest_input {
	char role[16];          /* "definition", "vehicle", "motor", "thrust_curve", "pitch_table",
	                           "atmosphere", "cd_table", "wind_table", "reference", "baseline",
	                           "template" */
	char path[4200];        /* as recorded (see above) */
	char sha256[AP_SHA256_HEX];
};

struct ap_manifest {
	struct ap_manifest_input in[AP_MANIFEST_MAX_INPUTS];
	size_t n;
	const char *version, *commit, *compiler, *cflags;
	char source_date_epoch[32]; /* "" when not set */
};

/* The program's git commit (`git describe --always --dirty` when built from a git work
 * tree, else "unknown"), compiler and CFLAGS, as built. */
const char *ap_manifest_commit(void);

/* Hash every file the report of 'c' read (o->def, o->sources, o->template_dir) into 'm'
 * (large: allocate it). AP_EIO names a file that cannot be read now. */
enum ap_status ap_manifest_build(struct ap_manifest *m, const struct ap_campaign *c, const struct ap_report_opts *o,
                                 struct ap_diag *diag);

struct ap_json;

/* The "manifest" member of summary.json. */
void ap_manifest_json(struct ap_json *j, const struct ap_manifest *m, const struct ap_campaign *c,
                      const struct ap_report_opts *o);

/* A digest of the whole list (the SHA-256 of its "role path sha256" lines), short enough
 * for the page's footer line: two reports that read the same files show the same one. */
void ap_manifest_digest(const struct ap_manifest *m, char hex[AP_SHA256_HEX]);

/* What `apogee report --check` found: one line per difference. */
struct ap_manifest_diffs {
	char **line;
	size_t n, cap;
	int oom;
};

/* Compare the report in folder 'orig' with its rerun in folder 'rerun': every input of
 * the manifests (data/summary.json in each) whose SHA-256 changed ("vehicle
 * data/vehicles/pegasus-xl.ini changed (sha256 1a2b... -> 3c4d...)"), that only one of
 * them read, a different program version, commit, compiler or flags, then every file
 * that differs byte for byte or is only in one folder ("differs: figures/fig4.png").
 * 'out' (zeroed or freed) receives the lines; none when the reports are the same.
 * Returns AP_OK, AP_EDATA when a manifest cannot be read (naming it), AP_EIO for a folder
 * or file that cannot be read, AP_ENOMEM. */
enum ap_status ap_manifest_compare(const char *orig, const char *rerun, struct ap_manifest_diffs *out,
                                   struct ap_diag *diag);

void ap_manifest_diffs_free(struct ap_manifest_diffs *d);

#endif
