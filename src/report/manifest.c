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
	if (o->baseline && (add(m, "baseline", o->baseline->summary, o, diag) != AP_OK ||
	                    add(m, "baseline", o->baseline->trajectory, o, diag) != AP_OK))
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
	if (c->disp) /* the [dispersion]'s: it decides every sample */
		ap_json_uint(j, "seed", c->disp->def.seed);
	else
		ap_json_number(j, "seed", NAN);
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

/* --- --check: a report against its rerun ------------------------------------------------ */

/* Append the malloc'd string 's' to the growing array '*v' ('*n' used of '*cap'); on
 * failure 's' is freed and -1 returned. */
static int push(char ***v, size_t *n, size_t *cap, char *s)
{
	if (*n == *cap) {
		size_t c = *cap ? 2 * *cap : 32;
		char **p = realloc(*v, c * sizeof *p);

		if (!p) {
			free(s);
			return -1;
		}
		*v = p;
		*cap = c;
	}
	(*v)[(*n)++] = s;
	return 0;
}

static void diff_add(struct ap_manifest_diffs *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void diff_add(struct ap_manifest_diffs *d, const char *fmt, ...)
{
	va_list ap;
	char *s = NULL;
	int n;

	if (d->oom)
		return;
	va_start(ap, fmt);
	n = vasprintf(&s, fmt, ap);
	va_end(ap);
	if (n < 0 || push(&d->line, &d->n, &d->cap, s) != 0)
		d->oom = 1;
}

void ap_manifest_diffs_free(struct ap_manifest_diffs *d)
{
	size_t i;

	for (i = 0; i < d->n; i++)
		free(d->line[i]);
	free(d->line);
	memset(d, 0, sizeof *d);
}

/* The string at "manifest.inputs[i].KEY" of 'doc', or NULL. */
static const char *input_field(const struct ap_jdoc *doc, size_t i, const char *key)
{
	char path[96];

	snprintf(path, sizeof path, "manifest.inputs[%zu].%s", i, key);
	return ap_jdoc_string(doc, path);
}

/* The input of 'doc' read in 'role' from 'path' (its index), or -1. */
static long find_input(const struct ap_jdoc *doc, const char *role, const char *path)
{
	const char *r, *p;
	size_t i;

	for (i = 0; (r = input_field(doc, i, "role")) != NULL; i++)
		if ((p = input_field(doc, i, "path")) && strcmp(r, role) == 0 && strcmp(p, path) == 0)
			return (long)i;
	return -1;
}

static void compare_inputs(const struct ap_jdoc *a, const struct ap_jdoc *b, struct ap_manifest_diffs *out)
{
	const char *role, *path, *sa, *sb;
	size_t i;
	long k;

	for (i = 0; (role = input_field(a, i, "role")) != NULL; i++) {
		path = input_field(a, i, "path");
		sa = input_field(a, i, "sha256");
		if (!path || !sa)
			continue;
		if ((k = find_input(b, role, path)) < 0)
			diff_add(out, "%s %s was read then, not now", role, path);
		else if ((sb = input_field(b, (size_t)k, "sha256")) && strcmp(sa, sb) != 0)
			diff_add(out, "%s %s changed (sha256 %s -> %s)", role, path, sa, sb);
	}
	for (i = 0; (role = input_field(b, i, "role")) != NULL; i++)
		if ((path = input_field(b, i, "path")) && find_input(a, role, path) < 0)
			diff_add(out, "%s %s is read now, not then", role, path);
}

static void compare_program(const struct ap_jdoc *a, const struct ap_jdoc *b, struct ap_manifest_diffs *out)
{
	static const char *const key[] = { "version", "commit", "compiler", "cflags" };
	char path[64];
	size_t i;

	for (i = 0; i < sizeof key / sizeof key[0]; i++) {
		const char *va, *vb;

		snprintf(path, sizeof path, "manifest.program.%s", key[i]);
		va = ap_jdoc_string(a, path);
		vb = ap_jdoc_string(b, path);
		if (!va || !vb || strcmp(va, vb) != 0)
			diff_add(out, "program %s %s -> %s", key[i], va ? va : "(none)", vb ? vb : "(none)");
	}
}

struct names {
	char **name;
	size_t n, cap;
};

static int cmp_names(const void *x, const void *y)
{
	return strcmp(*(char *const *)x, *(char *const *)y);
}

/* The files below 'top'/'rel' (their paths below 'top') appended to 'list'; folders are
 * descended into, symbolic links listed as files. -1 when one cannot be read. */
static int list_files(const char *top, const char *rel, struct names *list)
{
	char dir[4300], sub[4300], full[8700];
	struct dirent *e;
	struct stat st;
	DIR *d;
	int rc = 0;

	snprintf(dir, sizeof dir, "%s%s%s", top, rel[0] ? "/" : "", rel);
	if (!(d = opendir(dir)))
		return -1;
	while (rc == 0 && (e = readdir(d)) != NULL) {
		if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
			continue;
		snprintf(sub, sizeof sub, "%s%s%s", rel, rel[0] ? "/" : "", e->d_name);
		snprintf(full, sizeof full, "%s/%s", dir, e->d_name);
		if (lstat(full, &st) != 0) {
			rc = -1;
			break;
		}
		if (S_ISDIR(st.st_mode)) {
			rc = list_files(top, sub, list);
			continue;
		}
		if (push(&list->name, &list->n, &list->cap, strdup(sub)) != 0 || !list->name[list->n - 1]) {
			rc = -1;
			break;
		}
	}
	closedir(d);
	return rc;
}

static void names_free(struct names *l)
{
	size_t i;

	for (i = 0; i < l->n; i++)
		free(l->name[i]);
	free(l->name);
}

/* 1 when the two files hold the same bytes, 0 when not, -1 when one cannot be read. */
static int same_bytes(const char *pa, const char *pb)
{
	static char ba[65536], bb[65536];
	FILE *fa = fopen(pa, "rb"), *fb = fopen(pb, "rb");
	size_t na, nb;
	int same = 1;

	if (!fa || !fb) {
		if (fa)
			fclose(fa);
		if (fb)
			fclose(fb);
		return -1;
	}
	do {
		na = fread(ba, 1, sizeof ba, fa);
		nb = fread(bb, 1, sizeof bb, fb);
		if (na != nb || memcmp(ba, bb, na) != 0)
			same = 0;
	} while (same && na > 0);
	if (ferror(fa) || ferror(fb))
		same = -1;
	fclose(fa);
	fclose(fb);
	return same;
}

static enum ap_status compare_files(const char *a, const char *b, struct ap_manifest_diffs *out, struct ap_diag *diag)
{
	struct names la = { NULL, 0, 0 }, lb = { NULL, 0, 0 };
	enum ap_status st = AP_OK;
	size_t i = 0, k = 0;

	if (list_files(a, "", &la) != 0 || list_files(b, "", &lb) != 0) {
		st = ap_diag_set(diag, AP_EIO, "cannot list the files of %s or of its rerun: %s", a, strerror(errno));
		goto out;
	}
	qsort(la.name, la.n, sizeof *la.name, cmp_names);
	qsort(lb.name, lb.n, sizeof *lb.name, cmp_names);
	while (i < la.n || k < lb.n) {
		int c = i == la.n ? 1 : k == lb.n ? -1 : strcmp(la.name[i], lb.name[k]);

		if (c < 0) {
			diff_add(out, "only in the report: %s", la.name[i++]);
		} else if (c > 0) {
			diff_add(out, "only in the rerun: %s", lb.name[k++]);
		} else {
			char pa[8700], pb[8700];
			int same;

			snprintf(pa, sizeof pa, "%s/%s", a, la.name[i]);
			snprintf(pb, sizeof pb, "%s/%s", b, lb.name[k]);
			if ((same = same_bytes(pa, pb)) < 0) {
				st = ap_diag_set(diag, AP_EIO, "%s: cannot read: %s", pa, strerror(errno));
				goto out;
			}
			if (!same)
				diff_add(out, "differs: %s", la.name[i]);
			i++, k++;
		}
	}
out:
	names_free(&la);
	names_free(&lb);
	return st;
}

enum ap_status ap_manifest_compare(const char *orig, const char *rerun, struct ap_manifest_diffs *out,
                                   struct ap_diag *diag)
{
	struct ap_jdoc a = { NULL, 0, 0 }, b = { NULL, 0, 0 };
	char path[4300], err[512];
	enum ap_status st = AP_OK;

	snprintf(path, sizeof path, "%s/data/summary.json", orig);
	if (ap_json_read_file(path, &a, err, sizeof err) != 0)
		return ap_diag_set(diag, AP_EDATA, "%s", err);
	snprintf(path, sizeof path, "%s/data/summary.json", rerun);
	if (ap_json_read_file(path, &b, err, sizeof err) != 0) {
		ap_jdoc_free(&a);
		return ap_diag_set(diag, AP_EDATA, "%s", err);
	}
	compare_inputs(&a, &b, out);
	compare_program(&a, &b, out);
	st = compare_files(orig, rerun, out, diag);
	ap_jdoc_free(&a);
	ap_jdoc_free(&b);
	if (st == AP_OK && out->oom)
		st = ap_diag_set(diag, AP_ENOMEM, "out of memory");
	return st;
}
