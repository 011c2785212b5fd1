/* report_html.c: index.html (see report_html.h): the template's values from the
 * campaign, the figures (linked, or inline as data URIs), then one render. */
#include <config.h>

#include "report_html.h"
#include "figures.h"
#include "report_baseline.h"
#include "report_disp.h"
#include "manifest.h"
#include "report_io.h"
#include "template.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void base64(struct ap_buf *out, const unsigned char *p, size_t n)
{
	static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
	char q[4];
	size_t i;

	for (i = 0; i + 2 < n; i += 3) {
		q[0] = tab[p[i] >> 2];
		q[1] = tab[((p[i] & 3) << 4) | (p[i + 1] >> 4)];
		q[2] = tab[((p[i + 1] & 15) << 2) | (p[i + 2] >> 6)];
		q[3] = tab[p[i + 2] & 63];
		ap_buf_add(out, q, 4);
	}
	if (i < n) {
		q[0] = tab[p[i] >> 2];
		q[1] = tab[((p[i] & 3) << 4) | (i + 1 < n ? p[i + 1] >> 4 : 0)];
		q[2] = i + 1 < n ? tab[(p[i + 1] & 15) << 2] : '=';
		q[3] = '=';
		ap_buf_add(out, q, 4);
	}
}

/* 'path' as a data: URI of type 'type' into 'uri' ('raw' is scratch); both are the
 * caller's to free. */
static enum ap_status data_uri(const char *path, const char *type, struct ap_buf *raw, struct ap_buf *uri,
                               struct ap_diag *diag)
{
	enum ap_status st = ap_report_read_file(path, raw, diag);

	if (st != AP_OK)
		return st;
	ap_buf_addf(uri, "data:%s;base64,", type);
	base64(uri, (const unsigned char *)raw->p, raw->n);
	return uri->oom ? ap_diag_set(diag, AP_ENOMEM, "out of memory encoding %s", path) : AP_OK;
}

/* A table of the sections as the lists 'name'_cols (head, cls) and 'name'_rows (cells:
 * text, cls) the template's tables iterate. */
static void tpl_table(struct ap_tpl *t, const char *name, const struct ap_report_table *tab)
{
	char key[64];
	size_t i, k;

	snprintf(key, sizeof key, "have_%s", name);
	ap_tpl_set(t, key, "%s", tab->nrows ? "1" : "");
	for (k = 0; k < tab->ncols; k++) {
		struct ap_tpl *it;

		snprintf(key, sizeof key, "%s_cols", name);
		if (!(it = ap_tpl_add(t, key)))
			return;
		ap_tpl_set(it, "head", "%s", tab->head[k]);
		ap_tpl_set(it, "cls", "%s", tab->cls[k]);
	}
	for (i = 0; i < tab->nrows; i++) {
		struct ap_tpl *row, *cell;

		snprintf(key, sizeof key, "%s_rows", name);
		if (!(row = ap_tpl_add(t, key)))
			return;
		for (k = 0; k < tab->ncols; k++) {
			if (!(cell = ap_tpl_add(row, "cells")))
				return;
			ap_tpl_set(cell, "text", "%s", tab->cell[i][k]);
			ap_tpl_set(cell, "cls", "%s", tab->cls[k]);
		}
	}
}

/* Set 'key' of 'it' to the content of 'path' as a data: URI. */
static enum ap_status tpl_uri(struct ap_tpl *it, const char *key, const char *path, const char *type,
                              struct ap_diag *diag)
{
	struct ap_buf raw, uri;
	enum ap_status st;

	ap_buf_init(&raw);
	ap_buf_init(&uri);
	if ((st = data_uri(path, type, &raw, &uri, diag)) == AP_OK && ap_tpl_set(it, key, "%s", uri.p) != 0)
		st = ap_diag_set(diag, AP_ENOMEM, "out of memory encoding %s", path);
	ap_buf_free(&raw);
	ap_buf_free(&uri);
	return st;
}

/* A link to the figure 'id' as 'ext' (pdf, svg): its file, or in a self-contained page
 * its content. */
static enum ap_status tpl_format(struct ap_tpl *links, const struct ap_report_opts *o, const char *tmp,
                                 const char *sub, const char *id, const char *ext, struct ap_diag *diag)
{
	struct ap_tpl *f = ap_tpl_add(links, "formats");
	char path[4300];

	if (!f)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	ap_tpl_set(f, "label", "%s", strcmp(ext, "pdf") == 0 ? "PDF" : "SVG");
	if (!o->self_contained) {
		ap_tpl_set(f, "href", "%s/%s.%s", sub, id, ext);
		return AP_OK;
	}
	ap_tpl_set(f, "download", "%s.%s", id, ext);
	snprintf(path, sizeof path, "%s/%s/%s.%s", tmp, sub, id, ext);
	return tpl_uri(f, "href", path, strcmp(ext, "pdf") == 0 ? "application/pdf" : "image/svg+xml", diag);
}

/* The figures as the template's list 'list', their files in 'sub' of the report's
 * folder, numbered 'prefix'1, 'prefix'2, ... */
static enum ap_status tpl_figures(struct ap_tpl *t, const char *list, const char *sub, const char *prefix,
                                  const struct ap_figure *fig, size_t nfig, const struct ap_report_opts *o,
                                  const char *tmp, struct ap_diag *diag)
{
	enum ap_status st = AP_OK;
	char path[4300];
	size_t i;

	for (i = 0; i < nfig; i++) {
		struct ap_tpl *it = ap_tpl_add(t, list), *fl;

		if (!it)
			return ap_diag_set(diag, AP_ENOMEM, "out of memory");
		ap_tpl_set(it, "id", "%s", fig[i].id);
		ap_tpl_set(it, "n", "%s%zu", prefix, i + 1);
		ap_tpl_set(it, "title", "%s", fig[i].title);
		ap_tpl_set(it, "caption", "%s", fig[i].caption);
		ap_tpl_set(it, "alt", "%s", fig[i].alt);
		ap_tpl_set(it, "width", "%.0f", fig[i].width);
		ap_tpl_set(it, "height", "%.0f", fig[i].height);
		if (o->self_contained) {
			snprintf(path, sizeof path, "%s/%s/%s.png", tmp, sub, fig[i].id);
			if ((st = tpl_uri(it, "src", path, "image/png", diag)) != AP_OK)
				return st;
			snprintf(path, sizeof path, "%s/%s/%s-narrow.png", tmp, sub, fig[i].id);
			if ((st = tpl_uri(it, "narrow", path, "image/png", diag)) != AP_OK)
				return st;
		} else {
			ap_tpl_set(it, "src", "%s/%s.png", sub, fig[i].id);
			ap_tpl_set(it, "href", "%s/%s.png", sub, fig[i].id); /* the image links to its full size */
			ap_tpl_set(it, "narrow", "%s/%s-narrow.png", sub, fig[i].id);
		}
		if ((o->pdf || o->svg) && (fl = ap_tpl_add(it, "links")) &&
		    ((o->pdf && (st = tpl_format(fl, o, tmp, sub, fig[i].id, "pdf", diag)) != AP_OK) ||
		     (o->svg && (st = tpl_format(fl, o, tmp, sub, fig[i].id, "svg", diag)) != AP_OK)))
			return st;
	}
	return AP_OK;
}

static void tpl_sections(struct ap_tpl *t, const struct ap_campaign *c, const struct ap_report_summary *s)
{
	size_t i;

	for (i = 0; i < s->nflight; i++) {
		struct ap_tpl *it = ap_tpl_add(t, "flight");

		if (!it)
			return;
		ap_tpl_set(it, "label", "%s", s->flight[i].label);
		ap_tpl_set(it, "value", "%s", s->flight[i].value);
		ap_tpl_set(it, "unit", "%s", s->flight[i].unit);
		ap_tpl_set(it, "err", "%s", s->flight[i].err);
	}
	ap_tpl_set(t, "errbar_note", "%s", s->errbar_note);
	ap_tpl_set(t, "validity_note", "%s", s->validity_note);
	ap_tpl_set(t, "have_validity", "%s", s->nvalidity ? "1" : "");
	for (i = 0; i < s->nvalidity; i++) {
		struct ap_tpl *it = ap_tpl_add(t, "validity");

		if (!it)
			return;
		ap_tpl_set(it, "kind", "%s", s->validity[i].kind);
		ap_tpl_set(it, "from", "%s", s->validity[i].from);
		ap_tpl_set(it, "to", "%s", s->validity[i].to);
		ap_tpl_set(it, "alt", "%s", s->validity[i].alt);
		ap_tpl_set(it, "text", "%s", s->validity[i].text);
	}
	for (i = 0; i < s->nranges; i++) {
		struct ap_tpl *it = ap_tpl_add(t, "ranges");

		if (!it)
			return;
		ap_tpl_set(it, "name", "%s", s->ranges[i].label);
		ap_tpl_set(it, "text", "%s", s->ranges[i].value);
	}
	if (c->grid.n && isfinite(c->grid.point[c->grid.best].apogee)) {
		const struct ap_sweep_point *p = &c->grid.point[c->grid.best];
		char mr[256];

		ap_figures_mr_text(&c->grid.best_vehicle, mr, sizeof mr);
		ap_tpl_set(t, "grid_best", "the grid's best flight: %.3f km with stage mass fractions %s", p->apogee / 1000,
		           mr);
	}
	tpl_table(t, "motors", &s->motors);
	tpl_table(t, "stages", &s->stages);
	ap_tpl_set(t, "have_compare_section", "%s", s->compare || s->compare_note[0] ? "1" : "");
	ap_tpl_set(t, "compare_note", "%s", s->compare_note);
	ap_tpl_set(t, "compare_matches", "%s", s->compare ? "1" : "");
	tpl_table(t, "compare", &s->comparison);
	tpl_table(t, "sweeps", &s->sweeps);
	tpl_table(t, "convergence", &s->convergence);
	ap_tpl_set(t, "convergence_title", "%s", s->conv_title);
	ap_tpl_set(t, "convergence_text", "%s", s->conv_text);
	tpl_table(t, "verify", &s->verify);
	tpl_table(t, "budget", &s->budget);
	tpl_table(t, "atmos", &s->atmos);
	tpl_table(t, "checks", &s->checks);
	ap_tpl_set(t, "checks_text", "%s", s->checks_text);
	ap_tpl_set(t, "flown", "%s", s->flown);
	if (s->three_dof) {
		tpl_table(t, "orbit", &s->orbit);
		ap_tpl_set(t, "orbit_note", "%s", s->orbit_note);
		ap_tpl_set(t, "orbit_lede", "%s", s->orbit_lede);
		ap_tpl_set(t, "orbit_intro", "%s", s->orbit_intro);
		ap_tpl_set(t, "launch_text", "%s", s->launch);
	}
}

/* The compliance table (report_req.h): empty when the definition states no requirements. */
static void tpl_requirements(struct ap_tpl *t, const struct ap_req_table *req)
{
	size_t i;

	ap_tpl_set(t, "have_requirements", "%s", req->n ? "1" : "");
	if (!req->n)
		return;
	ap_tpl_set(t, "req_cls", "%s", req->all_pass ? "pass" : "fail");
	ap_tpl_set(t, "req_word", "%s", req->all_pass ? "\u2713 PASS" : "\u2717 FAIL");
	ap_tpl_set(t, "req_verdict", "%s", req->verdict);
	for (i = 0; i < req->n; i++) {
		const struct ap_req_row *r = &req->row[i];
		struct ap_tpl *it = ap_tpl_add(t, "req_rows");

		if (!it)
			return;
		ap_tpl_set(it, "id", "%s", r->id);
		ap_tpl_set(it, "text", "%s", r->text);
		ap_tpl_set(it, "required", "%s", r->required);
		ap_tpl_set(it, "achieved", "%s", r->achieved);
		ap_tpl_set(it, "note", "%s", strcmp(r->margin, "\u2014") == 0 ? "1" : "");
		ap_tpl_set(it, "margin", "%s", r->margin);
		ap_tpl_set(it, "margin_pct", "%s", r->margin_pct);
		ap_tpl_set(it, "verdict", "%s", r->verdict);
		ap_tpl_set(it, "cls", "%s", r->cls);
	}
}

static void tpl_verification(struct ap_tpl *t, const struct ap_campaign *c, const struct ap_report_summary *s)
{
	const struct ap_flight_result *e = &c->flight, *v = &c->converged;

	ap_tpl_set(t, "have_verification", "%s", c->verified ? "1" : "");
	if (!c->verified)
		return;
	ap_tpl_set(t, "reference_method", "%s", s->method);
	ap_tpl_set(t, "v_rtol", "%g", c->verify_opts.rtol);
	ap_tpl_set(t, "v_atol", "%g", c->verify_opts.atol);
	ap_tpl_set(t, "v_evals", "%llu", v->rhs_evals);
	ap_tpl_set(t, "e_evals", "%llu", e->rhs_evals);
	ap_tpl_set(t, "apogee_diff_m", "%.1f", e->apogee - v->apogee);
}

/* The Dispersion section's text and tables (its figures: tpl_figures). */
static void tpl_dispersion(struct ap_tpl *t, const struct ap_report_disp *d)
{
	ap_tpl_set(t, "have_dispersion", "%s", d ? "1" : "");
	if (!d)
		return;
	ap_tpl_set(t, "disp_intro", "%s", d->intro);
	ap_tpl_set(t, "disp_summary_note", "%s", d->summary_note);
	ap_tpl_set(t, "disp_failed_note", "%s", d->failed_note);
	ap_tpl_set(t, "disp_thresholds_note", "%s", d->thresholds_note);
	ap_tpl_set(t, "disp_src_note", "%s", d->src_note);
	tpl_table(t, "disp_summary", &d->summary);
	tpl_table(t, "disp_thresholds", &d->thresholds);
	tpl_table(t, "disp_src", &d->src);
}

/* Files larger than this are not embedded in a self-contained page. */
#define EMBED_MAX (1024 * 1024)

/* One entry of the Files section: a link to 'name' in the report's folder or, in a
 * self-contained page, to its content as a data: URI (or a note that it is left out). */
static enum ap_status tpl_file(struct ap_tpl *t, const struct ap_report_opts *o, const char *dir, const char *name,
                               const char *type, const char *what, struct ap_diag *diag)
{
	struct ap_tpl *it = ap_tpl_add(t, "files");
	struct ap_buf raw, uri;
	char path[4300];
	enum ap_status st;

	if (!it)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	ap_tpl_set(it, "name", "%s", name);
	ap_tpl_set(it, "what", "%s", what);
	if (!o->self_contained) {
		ap_tpl_set(it, "href", "%s", name);
		return AP_OK;
	}
	if (!type) {
		ap_tpl_set(it, "missing", "not part of a self-contained page: run the report without --self-contained "
		           "for it");
		return AP_OK;
	}
	ap_buf_init(&raw);
	ap_buf_init(&uri);
	snprintf(path, sizeof path, "%s/%s", dir, name);
	if ((st = data_uri(path, type, &raw, &uri, diag)) == AP_OK && raw.n <= EMBED_MAX) {
		ap_tpl_set(it, "href", "%s", uri.p);
		ap_tpl_set(it, "download", "%s", strrchr(name, '/') ? strrchr(name, '/') + 1 : name);
	} else if (st == AP_OK) {
		ap_tpl_set(it, "missing", "too large to embed in a self-contained page (%zu kB): run the report without "
		           "--self-contained for it", (raw.n + 1023) / 1024);
	}
	ap_buf_free(&raw);
	ap_buf_free(&uri);
	return st;
}

static enum ap_status tpl_files(struct ap_tpl *t, const struct ap_campaign *c, const struct ap_report_opts *o,
                                const char *dir, struct ap_diag *diag)
{
	char name[64], what[128];
	enum ap_status st;
	size_t k;

	if ((st = tpl_file(t, o, dir, "report.pdf", NULL, "this report as PDF: the inputs, the flight data and every "
	                   "table, then every figure as a vector page", diag)) != AP_OK ||
	    (st = tpl_file(t, o, dir, "summary.md", "text/markdown", "this report summed up in Markdown for a "
	                   "pull-request comment: the verdict, the requirements, the headline numbers", diag)) != AP_OK ||
	    (st = tpl_file(t, o, dir, "data/summary.json", "application/json", "the flight's results (the keys of apogee "
	                   "fly --json) and the studies' ranges", diag)) != AP_OK ||
	    (st = tpl_file(t, o, dir, "data/trajectory.csv", "text/csv", c->trace.three_dof ? "the reference flight's "
	                   "trace: time, altitude, vertical speed, acceleration, Mach, mass, stage, net thrust, drag, "
	                   "dynamic pressure, density, Cd, air-relative and inertial speed, latitude, longitude, "
	                   "downrange, flight-path angle, heading" : "the reference flight's trace: time, altitude, "
	                   "velocity, acceleration, Mach, mass, stage, net thrust, drag, dynamic pressure, density, Cd",
	                   diag)) != AP_OK)
		return st;
	if (c->atm && (st = tpl_file(t, o, dir, "data/atmosphere.csv", "text/csv", "the atmosphere the flights flew, "
	                             "every kilometre: temperature, pressure, density, speed of sound (as apogee "
	                             "atmosphere prints it)", diag)) != AP_OK)
		return st;
	if (c->nconv && (st = tpl_file(t, o, dir, "data/convergence.csv", "text/csv",
	                               c->opts.method == AP_METHOD_DOPRI5 ? "apogee and apogee time against the tolerance"
	                               : "apogee and apogee time against the time step", diag)) != AP_OK)
		return st;
	if (c->grid.n && (st = tpl_file(t, o, dir, "data/sweep.csv", "text/csv", "every flight of the mass-fraction grid",
	                                diag)) != AP_OK)
		return st;
	for (k = 0; k < c->vehicle.nstages && c->stage[k].n; k++) {
		snprintf(name, sizeof name, "data/stage-sweep-%zu.csv", k + 1);
		snprintf(what, sizeof what, "the flights of the stage %zu sweep", k + 1);
		if ((st = tpl_file(t, o, dir, name, "text/csv", what, diag)) != AP_OK)
			return st;
	}
	if (c->disp && ((st = tpl_file(t, o, dir, "dispersion/samples.jsonl", "application/jsonl", "the dispersion's "
	                               "samples, one JSON line each in index order: inputs and outputs, or why it "
	                               "failed (as apogee dispersion writes them)", diag)) != AP_OK ||
	                (st = tpl_file(t, o, dir, "dispersion/summary.json", "application/json", "the dispersion's "
	                               "statistics: mean, sd, P1 to P99 with bootstrap intervals, Wilks bounds, "
	                               "thresholds", diag)) != AP_OK ||
	                (st = tpl_file(t, o, dir, "dispersion/definition.json", "application/json", "what decides the "
	                               "samples: the inputs and their distributions, the seed, the vehicle, the "
	                               "flight options", diag)) != AP_OK ||
	                (c->disp->nin && (st = tpl_file(t, o, dir, "dispersion/sensitivity.json", "application/json",
	                                                "the standardized regression coefficients of every output",
	                                                diag)) != AP_OK)))
		return st;
	return AP_OK;
}

/* The footer's manifest: the program, a digest of the inputs and their list (full hashes
 * in data/summary.json; the page shows the first 16 hex digits, which wrap on a phone). */
static void tpl_manifest(struct ap_tpl *t, const struct ap_report_opts *o)
{
	const struct ap_manifest *m = o->manifest;
	char digest[AP_SHA256_HEX];
	size_t i;

	if (!m)
		return;
	ap_manifest_digest(m, digest);
	ap_tpl_set(t, "manifest_commit", "%s", m->commit);
	ap_tpl_set(t, "manifest_compiler", "%s", m->compiler);
	ap_tpl_set(t, "manifest_cflags", "%s", m->cflags);
	ap_tpl_set(t, "manifest_count", "%zu", m->n);
	ap_tpl_set(t, "manifest_digest", "%.16s", digest);
	ap_tpl_set(t, "manifest_epoch", "%s", m->source_date_epoch);
	for (i = 0; i < m->n; i++) {
		struct ap_tpl *it = ap_tpl_add(t, "manifest_inputs");

		if (!it)
			return;
		ap_tpl_set(it, "role", "%s", m->in[i].role);
		ap_tpl_set(it, "path", "%s", m->in[i].path);
		ap_tpl_set(it, "sha256", "%s", m->in[i].sha256);
		ap_tpl_set(it, "sha_short", "%.16s", m->in[i].sha256);
	}
}

static void tpl_main(struct ap_tpl *t, const struct ap_campaign *c, const struct ap_report_opts *o,
                     const struct ap_report_summary *s)
{
	const struct ap_campaign_def *d = o->def;
	char mr[256];

	ap_figures_mr_text(&c->vehicle, mr, sizeof mr);
	ap_tpl_set(t, "title", "%s", d->title);
	ap_tpl_set(t, "report_name", "%s", d->name);
	ap_tpl_set(t, "definition", "%s", strrchr(d->path, '/') ? strrchr(d->path, '/') + 1 : d->path);
	ap_tpl_set(t, "software", "%s", o->software);
	ap_tpl_set(t, "command", "%s", o->command);
	ap_tpl_set(t, "self_contained", "%s", o->self_contained ? "1" : "");
	ap_tpl_set(t, "vehicle_name", "%s", c->vehicle.name);
	ap_tpl_set(t, "vehicle_file", "%s", d->vehicle);
	ap_tpl_set(t, "stage_count", "%zu", c->vehicle.nstages);
	ap_tpl_set(t, "payload_kg", "%.1f", c->vehicle.payload);
	ap_tpl_set(t, "liftoff_kg", "%.1f", ap_vehicle_mass0(&c->vehicle));
	ap_tpl_set(t, "mr_list", "%s", mr);
	ap_tpl_set(t, "mr_overall", "%.4f", ap_vehicle_mr_overall(&c->vehicle));
	ap_tpl_set(t, "method", "%s", s->method);
	ap_tpl_set(t, "model", "%s", s->model);
	ap_tpl_set(t, "reference_title", "%s", o->reference ? o->reference->title : "");
	ap_tpl_set(t, "atmosphere", "%s", s->atmosphere);
	ap_tpl_set(t, "thrust", "%s", s->thrust);
	ap_tpl_set(t, "motors_note", "%s", s->motors_note);
	if (isfinite(c->flight.apogee)) {
		ap_tpl_set(t, "apogee_km", "%.3f", c->flight.apogee / 1000);
		ap_tpl_set(t, "t_apogee", "%.2f", c->flight.t_apogee);
		ap_tpl_set(t, "apogee_err", "%s", s->lede_err);
	} else {
		ap_tpl_set(t, "apogee_km", "%s", "");
		ap_tpl_set(t, "no_apogee", "the flight reaches no apogee: it ends (%s) at %.2f s, %.3f km up",
		           ap_flight_end_name(c->flight.end), c->flight.t_end, c->flight.h_max / 1000);
	}
}

enum ap_status ap_report_html_write(const struct ap_campaign *c, const struct ap_report_opts *o,
                                    const struct ap_report_summary *s, const struct ap_figure *fig, size_t nfig,
                                    const char *dir, struct ap_diag *diag)
{
	char path[4300];
	struct ap_buf tpl, css, out;
	struct ap_tpl *t = ap_tpl_new();
	enum ap_status st;
	size_t ndisp;

	ap_buf_init(&tpl);
	ap_buf_init(&css);
	ap_buf_init(&out);
	if (!t) {
		st = ap_diag_set(diag, AP_ENOMEM, "out of memory");
		goto out;
	}
	snprintf(path, sizeof path, "%s/report.html", o->template_dir);
	if ((st = ap_report_read_file(path, &tpl, diag)) != AP_OK)
		goto out;
	snprintf(path, sizeof path, "%s/report.css", o->template_dir);
	if ((st = ap_report_read_file(path, &css, diag)) != AP_OK)
		goto out;
	tpl_main(t, c, o, s);
	tpl_manifest(t, o);
	ap_tpl_set(t, "css", "%s", css.p ? css.p : "");
	tpl_sections(t, c, s);
	tpl_verification(t, c, s);
	tpl_requirements(t, &s->req);
	tpl_dispersion(t, s->disp);
	ndisp = s->disp ? s->disp->nfig : 0;
	ap_baseline_tpl(t, o->baseline, fig, nfig - ndisp); /* "Changes since the baseline" (--baseline) */
	if ((st = tpl_files(t, c, o, dir, diag)) != AP_OK ||
	    (st = tpl_figures(t, "figures", "figures", "", fig, nfig - ndisp, o, dir, diag)) != AP_OK ||
	    (st = tpl_figures(t, "disp_figures", AP_REPORT_DISP_FIG_DIR, "D", fig + (nfig - ndisp), ndisp, o, dir,
	                      diag)) != AP_OK)
		goto out;
	snprintf(path, sizeof path, "%s/report.html", o->template_dir);
	if ((st = ap_tpl_render(tpl.p ? tpl.p : "", path, t, &out, diag)) != AP_OK)
		goto out;
	if ((st = ap_report_write_file(dir, "index.html", ap_report_put_buf, &out, diag)) != AP_OK)
		goto out;
	if (!o->self_contained)
		st = ap_report_write_file(dir, "report.css", ap_report_put_buf, &css, diag);
out:
	ap_tpl_free(t);
	ap_buf_free(&tpl);
	ap_buf_free(&css);
	ap_buf_free(&out);
	return st;
}
