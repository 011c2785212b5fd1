/* manifest.c: the report's provenance (see manifest.h): the files a report read, hashed
 * where they are, the program and solver it ran with, and the comparison of a report with
 * its rerun that `apogee report --check` prints. */
#include <config.h>

#include "manifest.h"
#include "apogee-commit.h"
#include "export.h"
#include "json_read.h"
#include "report_io.h"
#include "text.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

const char *ap_manifest_commit(void)
{
	return AP_GIT_COMMIT;
}

/* --- which files, recorded how ---------------------------------------------------------- */

/* 'file' relative to folder 'base' into 'out' when it is below it (both resolved), else
 * 0 and 'out' untouched. */
static int below(char *out, size_t size, const char *file_real, const char *base)
{
	char b[PATH_MAX];
	size_t n;

	if (!base || !base[0] || !realpath(base, b))
		return 0;
	n = strlen(b);
	if (strncmp(file_real, b, n) != 0 || file_real[n] != '/')
		return 0;
	ap_text_copy(out, size, file_real + n + 1);
	return 1;
}

/* The folder of the definition, for paths relative to it. */
static void def_folder(char *out, size_t size, const struct ap_campaign_def *def)
{
	const char *slash = strrchr(def->path, '/');

	if (slash)
		snprintf(out, size, "%.*s", (int)(slash - def->path), def->path);
	else
		snprintf(out, size, ".");
}

static void record_path(char *out, size_t size, const char *file, const struct ap_report_opts *o)
{
	char real[PATH_MAX], dir[4096];

	ap_text_copy(out, size, file);
	if (!realpath(file, real))
		return;
	def_folder(dir, sizeof dir, o->def);
	if (!below(out, size, real, o->sources ? o->sources->share_dir : NULL))
		below(out, size, real, dir);
}

/* Add 'file' under 'role' (once: the same file in the same role is listed once). */
static enum ap_status add(struct ap_manifest *m, const char *role, const char *file, const struct ap_report_opts *o,
                          struct ap_diag *diag)
{
	struct ap_manifest_input *in;
	char path[4200];
	size_t i;

	if (!file || !file[0])
		return AP_OK;
	record_path(path, sizeof path, file, o);
	for (i = 0; i < m->n; i++)
		if (strcmp(m->in[i].role, role) == 0 && strcmp(m->in[i].path, path) == 0)
			return AP_OK;
	if (m->n == AP_MANIFEST_MAX_INPUTS)
		return ap_diag_set(diag, AP_EIO, "the report read more than %d files: the manifest has no room for %s",
		                   AP_MANIFEST_MAX_INPUTS, file);
	in = &m->in[m->n];
	ap_text_copy(in->role, sizeof in->role, role);
	ap_text_copy(in->path, sizeof in->path, path);
	if (ap_sha256_file(file, in->sha256, diag) != AP_OK)
		return AP_EIO;
	m->n++;
	return AP_OK;
}

/* A curve's path is "FILE" or "FILE:NAME" (a motor of a file of several): the file. */
static void curve_file(char *out, size_t size, const char *spec)
{
	const char *colon = strrchr(spec, ':');
	struct stat st;

	ap_text_copy(out, size, spec);
	if (colon && stat(spec, &st) != 0 && (size_t)(colon - spec) < size)
		out[colon - spec] = '\0';
}

/* An atmosphere's file: a table's own, or the molecular-weight table US 1976 reads. */
static enum ap_status add_atmosphere(struct ap_manifest *m, const struct ap_atmos *a, const struct ap_report_opts *o,
                                     struct ap_diag *diag)
{
	char path[4200];

	if (!a)
		return AP_OK;
	if (a->kind == AP_ATMOS_TABLE)
		return add(m, "atmosphere", a->path, o, diag);
	if (!o->sources || !o->sources->data_dir)
		return AP_OK;
	snprintf(path, sizeof path, "%s/atmosphere/us1976-molecular-weight.csv", o->sources->data_dir);
	return add(m, "atmosphere", path, o, diag);
}

static enum ap_status add_vehicle(struct ap_manifest *m, const struct ap_vehicle *v, const struct ap_report_opts *o,
                                  struct ap_diag *diag)
{
	char file[4200];
	size_t i;

	if (add(m, "vehicle", v->path, o, diag) != AP_OK)
		return AP_EIO;
	for (i = 0; i < v->nstages; i++) {
		const struct ap_stage *s = &v->stage[i];

		if (add(m, "motor", s->motor.path, o, diag) != AP_OK)
			return AP_EIO;
		if (s->motor.curve && s->motor.curve->path[0]) {
			curve_file(file, sizeof file, s->motor.curve->path);
			if (add(m, "thrust_curve", file, o, diag) != AP_OK)
				return AP_EIO;
		}
		if (add(m, "pitch_table", s->steer.pitch_path, o, diag) != AP_OK)
			return AP_EIO;
	}
	return AP_OK;
}

enum ap_status ap_manifest_build(struct ap_manifest *m, const struct ap_campaign *c, const struct ap_report_opts *o,
                                 struct ap_diag *diag)
{
	const struct ap_report_sources *src = o->sources;
	const char *sde = getenv("SOURCE_DATE_EPOCH");
	char path[4300];
	size_t k;

	memset(m, 0, sizeof *m);
	m->version = PACKAGE_VERSION;
	m->commit = AP_GIT_COMMIT;
	m->compiler = AP_COMPILER;
	m->cflags = AP_CFLAGS;
	if (sde)
		ap_text_copy(m->source_date_epoch, sizeof m->source_date_epoch, sde);
	if (add(m, "definition", o->def->path, o, diag) != AP_OK || add_vehicle(m, &c->vehicle, o, diag) != AP_OK ||
	    add_atmosphere(m, c->atm, o, diag) != AP_OK)
		return AP_EIO;
	for (k = 0; src && k < 2; k++)
		if (add_atmosphere(m, src->verify_atm[k], o, diag) != AP_OK)
			return AP_EIO;
	if (src && src->aero && strncmp(src->aero->path, "constant Cd", 11) != 0 &&
	    add(m, "cd_table", src->aero->path, o, diag) != AP_OK)
		return AP_EIO;
	if (src && (add(m, "wind_table", src->wind_path, o, diag) != AP_OK ||
	            add(m, "reference", src->reference_path, o, diag) != AP_OK))
		return AP_EIO;
	snprintf(path, sizeof path, "%s/report.html", o->template_dir);
	if (add(m, "template", path, o, diag) != AP_OK)
		return AP_EIO;
	snprintf(path, sizeof path, "%s/report.css", o->template_dir);
	return add(m, "template", path, o, diag) != AP_OK ? AP_EIO : AP_OK;
}

/* --- summary.json ----------------------------------------------------------------------- */

static void json_solver(struct ap_json *j, const struct ap_campaign *c)
{
	const struct ap_flight_opts *f = &c->opts;
	int adaptive = f->method == AP_METHOD_DOPRI5;

	ap_json_object(j, "solver");
	ap_json_string(j, "method", ap_method_name(f->method));
	ap_json_number(j, "dt_s", adaptive ? NAN : f->dt);
	ap_json_number(j, "rtol", adaptive ? f->rtol : NAN);
	ap_json_number(j, "atol", adaptive ? f->atol : NAN);
	ap_json_uint(j, "max_steps", f->max_steps ? f->max_steps : AP_FLIGHT_MAX_STEPS);
	ap_json_number(j, "t_max_s", f->t_max); /* null: until impact */
	if (c->atm) {
		ap_json_string(j, "atmosphere", c->atm->kind == AP_ATMOS_US1976 ? "us1976" : "table");
		ap_json_string(j, "density_interp", c->atm->kind == AP_ATMOS_TABLE && c->atm->log_density ? "log" : "linear");
	}
	ap_json_string(j, "drag", f->drag ? "on" : "off");
	ap_json_string(j, "gravity", ap_gravity_name(f->gravity));
	ap_json_number(j, "trace_interval_s", f->trace_interval);
	ap_json_end(j, '}');
}

/* SOURCE_DATE_EPOCH as a number when it is one (as the writers read it), else its text. */
static void json_epoch(struct ap_json *j, const char *sde)
{
	char *end;
	unsigned long long v;

	errno = 0;
	v = strtoull(sde, &end, 10);
	if (!sde[0])
		ap_json_number(j, "source_date_epoch", NAN);
	else if (sde[0] >= '0' && sde[0] <= '9' && !*end && !errno)
		ap_json_uint(j, "source_date_epoch", v);
	else
		ap_json_string(j, "source_date_epoch", sde);
}

void ap_manifest_json(struct ap_json *j, const struct ap_manifest *m, const struct ap_campaign *c,
                      const struct ap_report_opts *o)
{
	size_t i;

	ap_json_object(j, "manifest");
	ap_json_object(j, "program");
	ap_json_string(j, "version", m->version);
	ap_json_string(j, "commit", m->commit);
	ap_json_string(j, "compiler", m->compiler);
	ap_json_string(j, "cflags", m->cflags);
	ap_json_end(j, '}');
	ap_json_array(j, "inputs");
	for (i = 0; i < m->n; i++) {
		ap_json_object(j, NULL);
		ap_json_string(j, "role", m->in[i].role);
		ap_json_string(j, "path", m->in[i].path);
		ap_json_string(j, "sha256", m->in[i].sha256);
		ap_json_end(j, '}');
	}
	ap_json_end(j, ']');
	json_solver(j, c);
	ap_json_number(j, "seed", NAN); /* no report definition runs a dispersion yet */
	json_epoch(j, m->source_date_epoch);
	ap_json_array(j, "command");
	for (i = 0; o->sources && i < o->sources->argc; i++)
		ap_json_string(j, NULL, o->sources->argv[i]);
	ap_json_end(j, ']');
	ap_json_end(j, '}');
}

void ap_manifest_digest(const struct ap_manifest *m, char hex[AP_SHA256_HEX])
{
	struct ap_sha256 s;
	unsigned char d[AP_SHA256_BYTES];
	size_t i;

	ap_sha256_init(&s);
	for (i = 0; i < m->n; i++) {
		const struct ap_manifest_input *in = &m->in[i];

		ap_sha256_update(&s, in->role, strlen(in->role));
		ap_sha256_update(&s, " ", 1);
		ap_sha256_update(&s, in->path, strlen(in->path));
		ap_sha256_update(&s, " ", 1);
		ap_sha256_update(&s, in->sha256, strlen(in->sha256));
		ap_sha256_update(&s, "\n", 1);
	}
	ap_sha256_final(&s, d);
	for (i = 0; i < AP_SHA256_BYTES; i++)
		snprintf(hex + 2 * i, 3, "%02x", d[i]);
}
