/* report.h: the whole report of a campaign: figures (PNG, and PDF/SVG on request),
 * report.pdf, the data files and index.html, written into a temporary folder and moved
 * into place at the end, so a failed or interrupted run leaves the previous report as it
 * was and never a half-written one. */
#ifndef AP_REPORT_H
#define AP_REPORT_H

#include <signal.h>
#include <stdio.h>

#include "campaign.h"
#include "reference.h"
#include "report_baseline.h"

/* Where ap_report_write's time went (for benchmarks): CPU seconds summed over its
 * threads, and the wall time of the whole call. Each call adds to the fields. */
struct ap_report_times {
	double build;    /* the figures built from the results (ap_figures_build) */
	double draw;     /* Cairo drawing of the PNGs */
	double encode;   /* PNG encoding (libpng, zlib) and writing those files */
	double vector;   /* report.pdf and the figures' PDF and SVG files (drawing and writing) */
	double files;    /* the data files, index.html and report.css */
	double wall;     /* ap_report_write from start to end */
};

/* What a report read besides what its campaign and definition record (the vehicle, its
 * motors, curves and pitch tables, the flown atmosphere), and how it was started: the
 * manifest's sources (manifest.h). Every field may be NULL. */
struct ap_report_sources {
	const char *share_dir;          /* paths below it are recorded relative to it
	                                   ("data/vehicles/pegasus-xl.ini") */
	const char *data_dir;           /* the data folder (US 1976's table is in its atmosphere/) */
	const struct ap_aero *aero;     /* the drag table flown (a constant Cd reads none) */
	const struct ap_atmos *verify_atm[2]; /* the verification's atmospheres */
	const char *wind_path;          /* the wind table read ("" or NULL: none) */
	const char *reference_path;     /* the reference results read */
	const char *const *argv;        /* the words of the command that reproduces the report */
	size_t argc;
};

struct ap_manifest;

struct ap_report_opts {
	const char *out_dir;         /* the report's folder, e.g. reports/out/paper */
	const char *template_dir;    /* holds report.html and report.css */
	int pdf, svg;                /* per-figure PDF / SVG besides the PNG */
	int self_contained;          /* index.html with the CSS inline and PNGs as data URIs */
	double png_scale;            /* pixels per point (2: sharp on high-density screens) */
	const char *software;        /* "apogee 0.1.0" */
	const char *command;         /* the command that reproduces the report */
	const struct ap_campaign_def *def;
	const struct ap_reference *reference; /* may be NULL */
	volatile sig_atomic_t *cancel;        /* set by a signal handler to stop; may be NULL */
	unsigned threads;                     /* files written at once (0: one); the output is
	                                         the same whatever the number */
	struct ap_report_times *times;        /* filled when not NULL */
	/* the definition's requirements evaluated (ap_report_req_evaluate): the compliance
	 * table, summary.json's "requirements" and summary.md; NULL: none evaluated */
	const struct ap_req_eval *requirements;
	struct ap_baseline *baseline;         /* --baseline: loaded (report_baseline.h), compared
	                                         with this run by ap_report_write; NULL: none */
	const struct ap_report_sources *sources; /* for the manifest; may be NULL */
	const struct ap_manifest *manifest;   /* set by ap_report_write for its writers: leave NULL */
};

/* May a report be written to 'out_dir' (a symbolic link followed)? Yes when it does not
 * exist, is an empty folder, or is an earlier report: an index.html apogee wrote and
 * nothing a report does not write beside it. Else AP_EINVAL saying why, since writing
 * would replace the folder whole and delete what it holds (AP_EIO: it cannot be read). */
enum ap_status ap_report_dir_check(const char *out_dir, struct ap_diag *diag);

/* Write the report of 'c': the figures' files, report.pdf and the data files on
 * o->threads threads (every file is made by one thread alone, from the same inputs, so
 * the bytes never depend on the threads), then index.html. On success 'index' (size 'isize') holds the path of the new
 * index.html. On failure nothing replaces the previous report; AP_EIO names the file,
 * AP_ECANCEL says '*cancel' was set. An 'out_dir' that is a symbolic link is followed:
 * the folder it leads to is replaced and the link stays; a folder ap_report_dir_check
 * refuses is not touched (AP_EINVAL). The temporary folder beside it
 * is .NAME.tmp-PID-XXXXXX; those of runs that were killed are removed first. */
enum ap_status ap_report_write(const struct ap_campaign *c, const struct ap_report_opts *o, char *index,
                               size_t isize, struct ap_diag *diag);

/* data/summary.json of 'c' to 'f': the flight's members (apogee fly --json), the studies'
 * ranges, when 'req' is not NULL and 'def' has requirements their "requirements", and when
 * 'o' (may be NULL) holds a manifest, the "manifest". */
void ap_report_summary_json(FILE *f, const struct ap_campaign *c, const struct ap_campaign_def *def,
                            const struct ap_req_eval *req, const struct ap_report_opts *o);

#endif
