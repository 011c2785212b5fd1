/* report_req.c: requirements in the report (see report_req.h): evaluated against
 * summary.json's own numbers, laid out as the compliance table, summary.md and JUnit. */
#include <config.h>

#include "report_req.h"
#include "atomic.h"
#include "json_read.h"
#include "report.h"
#include "report_baseline.h"
#include "report_sections.h"
#include "verify_report.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* --- evaluation ------------------------------------------------------------------------- */

static int disp_stat(void *user, const char *key, const char *stat, double *x)
{
	return ap_campaign_disp_value(user, key, stat, x);
}

/* summary.json as the report writes it (without "requirements"), read back into 'doc'. */
static enum ap_status summary_leaves(const struct ap_campaign *c, const struct ap_campaign_def *def,
                                     struct ap_jdoc *doc, struct ap_diag *diag)
{
	char *text = NULL, err[256];
	size_t len = 0;
	FILE *f = open_memstream(&text, &len);
	int bad;

	if (!f)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for summary.json");
	ap_report_summary_json(f, c, def, NULL, NULL);
	bad = ferror(f);
	if (fclose(f) != 0 || bad) {
		free(text);
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for summary.json");
	}
	bad = ap_json_read(text, len, doc, err, sizeof err);
	free(text);
	if (bad) /* our own writer's output: only memory can fail here */
		return ap_diag_set(diag, AP_ENOMEM, "summary.json read back: %s", err);
	return AP_OK;
}

enum ap_status ap_report_req_evaluate(const struct ap_campaign *c, const struct ap_campaign_def *def,
                                      struct ap_req_eval *ev, struct ap_diag *diag)
{
	struct ap_jdoc doc = { NULL, 0, 0 };
	struct ap_req_value *v = NULL;
	enum ap_status st;
	size_t i;

	memset(ev, 0, sizeof *ev);
	if (def->requirements.n == 0)
		return AP_OK;
	if ((st = summary_leaves(c, def, &doc, diag)) != AP_OK)
		return st;
	if (!(v = calloc(doc.n ? doc.n : 1, sizeof *v))) {
		ap_jdoc_free(&doc);
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	}
	for (i = 0; i < doc.n; i++) {
		v[i].key = doc.leaf[i].path;
		v[i].x = doc.leaf[i].num;
		v[i].kind = doc.leaf[i].type == AP_JNUM ? AP_REQ_NUMBER : doc.leaf[i].type == AP_JNULL ? AP_REQ_NULL
		                                                                                    : AP_REQ_OTHER;
	}
	st = ap_req_evaluate(&def->requirements, v, doc.n, disp_stat, (void *)c, def->path, ev, diag);
	free(v);
	ap_jdoc_free(&doc);
	return st;
}

/* --- the table's text ------------------------------------------------------------------- */

/* How a key's values are shown: a unit, its scale from the key's own and the decimals. */
struct shown {
	const char *unit;
	double scale;
	int dec;
};

static struct shown shown_unit(const char *key, double a, double b)
{
	const char *dim = ap_req_key_dimension(key, NULL);
	double big = fmax(isfinite(a) ? fabs(a) : 0, isfinite(b) ? fabs(b) : 0);

	if (!dim)
		return (struct shown){ "", 1, -1 };
	if (strcmp(dim, "a length") == 0)
		return big >= 10e3 ? (struct shown){ "km", 1e3, 3 } : (struct shown){ "m", 1, 1 };
	if (strcmp(dim, "a time") == 0)
		return (struct shown){ "s", 1, 2 };
	if (strcmp(dim, "a pressure") == 0)
		return big < 1e6 ? (struct shown){ "kPa", 1e3, 1 } : (struct shown){ "MPa", 1e6, 3 };
	if (strcmp(dim, "a speed") == 0)
		return big >= 1e3 ? (struct shown){ "km/s", 1e3, 3 } : (struct shown){ "m/s", 1, 1 };
	if (strcmp(dim, "a mass") == 0)
		return (struct shown){ "kg", 1, 1 };
	if (strcmp(dim, "an impulse") == 0)
		return big >= 1e6 ? (struct shown){ "MN\u00b7s", 1e6, 3 } : (struct shown){ "N\u00b7s", 1, 0 };
	if (strcmp(dim, "an angle") == 0)
		return (struct shown){ "\u00b0", 1, 3 };
	return (struct shown){ "g\u2080", 1, 3 }; /* standard gravities */
}

/* 'x' in unit 'u' ("1145.138 km"), signed when 'sign'. */
static void shown_text(char *buf, size_t size, const struct shown *u, double x, int sign)
{
	char num[64];

	if (u->dec < 0)
		snprintf(num, sizeof num, sign ? "%+.6g" : "%.6g", x);
	else if (sign)
		ap_report_signed_num(num, sizeof num, x / u->scale, u->dec);
	else
		ap_report_num(num, sizeof num, x / u->scale, u->dec);
	snprintf(buf, size, "%s%s%s", num, u->unit[0] && strcmp(u->unit, "\u00b0") ? " " : "", u->unit);
}

static const char *op_sign(enum ap_req_op op)
{
	static const char *const t[] = { "\u2265", "\u2264", ">", "<" };

	return t[op];
}

static void table_row(const struct ap_req *q, const struct ap_req_result *r, struct ap_req_row *row)
{
	struct shown u = shown_unit(q->key, q->limit, r->achieved);
	char lim[64];

	memset(row, 0, sizeof *row);
	snprintf(row->id, sizeof row->id, "%s", q->id);
	snprintf(row->text, sizeof row->text, "%s", q->text);
	shown_text(lim, sizeof lim, &u, q->limit, 0);
	snprintf(row->required, sizeof row->required, "%s %s%s%s", op_sign(q->op), lim, q->stat[0] ? " at " : "",
	         q->stat);
	if (isfinite(r->achieved)) {
		shown_text(row->achieved, sizeof row->achieved, &u, r->achieved, 0);
		shown_text(row->margin, sizeof row->margin, &u, r->margin, 1);
		if (isfinite(r->margin_pct))
			ap_report_signed_num(row->margin_pct, sizeof row->margin_pct, r->margin_pct, 1);
		else
			snprintf(row->margin_pct, sizeof row->margin_pct, "\u2014");
	} else {
		snprintf(row->achieved, sizeof row->achieved, "%s", r->note);
		snprintf(row->margin, sizeof row->margin, "\u2014");
		snprintf(row->margin_pct, sizeof row->margin_pct, "\u2014");
	}
	if (strcmp(row->margin_pct, "\u2014") != 0)
		strncat(row->margin_pct, " %", sizeof row->margin_pct - strlen(row->margin_pct) - 1);
	/* a symbol and a word besides the colour: readable without it */
	snprintf(row->verdict, sizeof row->verdict, "%s", r->verdict == AP_REQ_PASS ? "\u2713 PASS"
	         : r->verdict == AP_REQ_FAIL ? "\u2717 FAIL" : "? NOT EVALUATED");
	snprintf(row->cls, sizeof row->cls, "%s", r->verdict == AP_REQ_PASS ? "pass" : r->verdict == AP_REQ_FAIL ? "fail"
	                                                                                                         : "not");
}

/* " R-002, R-004" of the requirements with verdict 'v' into 'buf' (at 'used'). */
static size_t ids_with(const struct ap_campaign_def *def, const struct ap_req_eval *ev, enum ap_req_verdict v,
                       char *buf, size_t used, size_t size)
{
	size_t i, k = 0;

	for (i = 0; i < ev->n && used < size; i++)
		if (ev->r[i].verdict == v)
			used += (size_t)snprintf(buf + used, size - used, "%s%s", k++ ? ", " : "", def->requirements.req[i].id);
	return used < size ? used : size - 1;
}

static void verdict_line(const struct ap_campaign_def *def, const struct ap_req_eval *ev, char *buf, size_t size)
{
	size_t used;

	if (ev->n == 0) {
		snprintf(buf, size, "The definition states no requirements.");
		return;
	}
	if (ap_req_all_pass(ev)) {
		snprintf(buf, size, "%s %zu requirement%s pass%s.", ev->n == 1 ? "The" : "All", ev->n, ev->n == 1 ? "" : "s",
		         ev->n == 1 ? "es" : "");
		return;
	}
	used = (size_t)snprintf(buf, size, "%zu of %zu requirement%s", ev->nfail + ev->nnot, ev->n, ev->n == 1 ? "" : "s");
	if (ev->nfail) {
		used += (size_t)snprintf(buf + used, size - used, " fail%s: ", ev->nfail + ev->nnot == 1 ? "s" : "");
		used = ids_with(def, ev, AP_REQ_FAIL, buf, used, size);
	}
	if (ev->nnot) {
		used += (size_t)snprintf(buf + used, size - used, "%s", ev->nfail ? "; not evaluated: " : " not evaluated: ");
		used = ids_with(def, ev, AP_REQ_NOT_EVALUATED, buf, used, size);
	}
	snprintf(buf + used, size - used, ".");
}

void ap_report_req_table(const struct ap_campaign_def *def, const struct ap_req_eval *ev, struct ap_req_table *t)
{
	static const struct ap_req_eval none;
	size_t i;

	if (!ev)
		ev = &none;
	memset(t, 0, sizeof *t);
	for (i = 0; i < ev->n && i < def->requirements.n; i++)
		table_row(&def->requirements.req[i], &ev->r[i], &t->row[i]);
	t->n = i;
	t->all_pass = ap_req_all_pass(ev);
	verdict_line(def, ev, t->verdict, sizeof t->verdict);
}

/* --- summary.json ------------------------------------------------------------------------ */

void ap_report_req_json(struct ap_json *j, const struct ap_campaign_def *def, const struct ap_req_eval *ev)
{
	size_t i;

	ap_json_array(j, "requirements");
	for (i = 0; i < ev->n && i < def->requirements.n; i++) {
		const struct ap_req *q = &def->requirements.req[i];
		const struct ap_req_result *r = &ev->r[i];

		ap_json_object(j, NULL);
		ap_json_string(j, "id", q->id);
		ap_json_string(j, "text", q->text);
		ap_json_string(j, "key", q->key);
		ap_json_string(j, "op", ap_req_op_text(q->op));
		ap_json_number(j, "limit", q->limit);
		if (q->stat[0])
			ap_json_string(j, "statistic", q->stat);
		else
			ap_json_number(j, "statistic", NAN); /* null: the reference flight's value */
		ap_json_number(j, "achieved", r->achieved);
		ap_json_number(j, "margin", r->margin);
		ap_json_number(j, "margin_pct", r->margin_pct);
		ap_json_bool(j, "pass", r->verdict == AP_REQ_PASS);
		if (r->note[0])
			ap_json_string(j, "note", r->note);
		ap_json_end(j, '}');
	}
	ap_json_end(j, ']');
}

/* --- summary.md --------------------------------------------------------------------------- */

/* Markdown table cell text: '|' escaped, line breaks as blanks, cut with an ellipsis after
 * 'max' bytes (0: never) at a character's start. */
static void md_cell(FILE *f, const char *s, size_t max)
{
	size_t n;

	for (n = 0; *s; s++, n++) {
		if (max && n >= max && ((unsigned char)*s & 0xc0) != 0x80) {
			fputs("\u2026", f);
			return;
		}
		if (*s == '|')
			fputs("\\|", f);
		else
			fputc(*s == '\n' || *s == '\r' ? ' ' : *s, f);
	}
}

/* The most requirement rows summary.md lists, and the bytes of a requirement's text there:
 * with 16 stages' delta-v it stays under 60 lines and 4 KB. */
#define MD_ROWS 15
#define MD_TEXT 80

static void md_requirements(FILE *f, const struct ap_req_table *t)
{
	size_t i, shown = 0, left = 0;
	int all = t->n <= MD_ROWS;

	if (t->n == 0)
		return;
	fputs("\n| | ID | Requirement | Required | Achieved | Margin |\n|---|---|---|---|---|---|\n", f);
	for (i = 0; i < t->n; i++) {
		const struct ap_req_row *r = &t->row[i];

		if ((!all && strcmp(r->cls, "pass") == 0) || shown == MD_ROWS) {
			left++;
			continue;
		}
		fprintf(f, "| %s | %s | ", strcmp(r->cls, "pass") == 0 ? "\u2705 PASS" : strcmp(r->cls, "fail") == 0
		        ? "\u274c FAIL" : "\u2753 NOT EVALUATED", r->id);
		md_cell(f, r->text, MD_TEXT);
		fprintf(f, " | %s | ", r->required);
		md_cell(f, r->achieved, 0);
		if (strcmp(r->margin, "\u2014") == 0)
			fputs(" | \u2014 |\n", f);
		else
			fprintf(f, " | %s (%s) |\n", r->margin, r->margin_pct);
		shown++;
	}
	if (left)
		fprintf(f, "\n%zu more (passing) in the report's compliance table.\n", left);
}

static void md_num(FILE *f, const char *label, double x, double scale, int dec, const char *unit, const char *extra)
{
	char b[64];

	if (isfinite(x))
		fprintf(f, "| %s | %s %s%s |\n", label, ap_report_num(b, sizeof b, x / scale, dec), unit, extra);
	else
		fprintf(f, "| %s | not reached |\n", label);
}

static void md_headline(FILE *f, const struct ap_campaign *c)
{
	const struct ap_flight_result *r = &c->flight;
	char b[96], t1[32], t2[32];
	size_t i;

	fputs("\n| Headline | Value |\n|---|---|\n", f);
	md_num(f, "Apogee", r->apogee, 1e3, 3, "km", "");
	md_num(f, "Apogee time", r->t_apogee, 1, 2, "s", "");
	snprintf(t2, sizeof t2, "not reached");
	if (isfinite(r->t_karman_down))
		snprintf(t2, sizeof t2, "%.2f s", r->t_karman_down);
	if (isfinite(r->t_karman_up))
		fprintf(f, "| Above 100 km | %s s to %s |\n", ap_report_num(t1, sizeof t1, r->t_karman_up, 2), t2);
	else
		fputs("| Above 100 km | not reached |\n", f);
	snprintf(b, sizeof b, ", %.1f m/s", r->v_impact);
	md_num(f, "Impact", r->t_impact, 1, 2, "s", isfinite(r->v_impact) ? b : "");
	snprintf(b, sizeof b, " at %.2f s", r->t_q_max_ascent);
	md_num(f, "Max dynamic pressure, ascent", r->q_max_ascent, 1e3, 1, "kPa", b);
	snprintf(b, sizeof b, " at %.2f s", r->t_accel_max_ascent);
	md_num(f, "Max acceleration, ascent", r->accel_max_ascent_g0, 1, 3, "g\u2080", b);
	for (i = 0; i < r->nstages; i++) {
		snprintf(b, sizeof b, "Stage %zu delta-v", i + 1);
		md_num(f, b, r->stage_dv[i], 1e3, 3, "km/s", "");
	}
}

/* The baseline deltas (--baseline, report_baseline.h): nothing without a baseline. */
static void baseline_md(FILE *f, const struct ap_report_md *m)
{
	if (!m->baseline)
		return;
	fputc('\n', f);
	ap_baseline_write_md(f, m->baseline);
}

void ap_report_req_put_md(FILE *f, const void *arg)
{
	const struct ap_report_md *m = arg;
	const struct ap_req_table *t = m->req;

	fputs("## ", f);
	md_cell(f, m->def->title, 0);
	fputs("\n\n", f);
	if (t->n)
		fprintf(f, "**%s** %s\n", t->all_pass ? "\u2705 PASS" : "\u274c FAIL", t->verdict);
	else
		fprintf(f, "%s\n", t->verdict);
	md_requirements(f, t);
	md_headline(f, m->c);
	baseline_md(f, m);
	fprintf(f, "\n<sub>%s, report `%s`: index.html and report.pdf in the report folder.</sub>\n", PACKAGE_STRING,
	        m->def->name);
}

/* --- JUnit --------------------------------------------------------------------------------- */

static const char *sfmt(char *buf, size_t size, const char *f, ...) __attribute__((format(printf, 3, 4)));
static const char *sfmt(char *buf, size_t size, const char *f, ...)
{
	va_list ap;

	va_start(ap, f);
	vsnprintf(buf, size, f, ap);
	va_end(ap);
	return buf;
}

size_t ap_report_req_junit_cases(const struct ap_campaign_def *def, const struct ap_req_eval *ev,
                                 struct ap_junit_case *cases, size_t max, struct ap_report_junit_store *store)
{
	struct ap_req_table *t = malloc(sizeof *t);
	size_t i, n = 0;

	if (!t)
		return 0;
	ap_report_req_table(def, ev, t);
	for (i = 0; i < t->n && n < max && n < AP_REQ_MAX; i++, n++) {
		const struct ap_req *q = &def->requirements.req[i];
		const struct ap_req_row *r = &t->row[i];

		memset(&cases[n], 0, sizeof cases[n]);
		cases[n].classname = "apogee.requirements";
		cases[n].name = sfmt(store->name[n], sizeof store->name[n], "%s %s %s %s%s%s", q->id, q->key,
		                     ap_req_op_text(q->op), q->limit_text, q->stat[0] ? " at " : "", q->stat);
		if (strcmp(r->cls, "pass") == 0)
			continue;
		cases[n].failed = 1;
		cases[n].message = strcmp(r->cls, "not") == 0 ? sfmt(store->message[n], sizeof store->message[n], "%s",
		                                                     r->achieved)
		                   : sfmt(store->message[n], sizeof store->message[n], "required %s, achieved %s (margin %s, "
		                          "%s)", r->required, r->achieved, r->margin, r->margin_pct);
		cases[n].detail = sfmt(store->detail[n], sizeof store->detail[n], "%s (%s:%d): %s", q->text, def->path,
		                       q->line, store->message[n]);
	}
	free(t);
	return n;
}

enum ap_status ap_report_junit_write(const char *path, const struct ap_campaign *c, const struct ap_campaign_def *def,
                                     const struct ap_reference *ref, const struct ap_req_eval *ev,
                                     const struct ap_junit_suite *more, size_t nmore, struct ap_diag *diag)
{
	struct ap_report_junit_store *store = malloc(sizeof *store);
	struct ap_junit_case *cases = calloc(AP_REQ_MAX, sizeof *cases);
	struct ap_junit_suite *suites = calloc(2 + nmore, sizeof *suites);
	struct ap_verify_suite *vs = malloc(sizeof *vs);
	struct ap_verify_junit *vj = malloc(sizeof *vj);
	struct ap_atomic_file a;
	enum ap_status st;
	size_t ns = 0, i;
	char name[128];

	if (!store || !cases || !suites || !vs || !vj) {
		st = ap_diag_set(diag, AP_ENOMEM, "out of memory");
		goto out;
	}
	suites[ns++] = (struct ap_junit_suite){ "requirements", cases,
		                                ap_report_req_junit_cases(def, ev, cases, AP_REQ_MAX, store) };
	if (c->verified) { /* the report's verification checks, as apogee verify --junit writes them */
		ap_verify_campaign_suite(vs, c, ref, def->reference);
		ap_verify_junit_cases(vs, vj);
		suites[ns++] = vj->suite;
	}
	for (i = 0; i < nmore; i++)
		suites[ns++] = more[i];
	snprintf(name, sizeof name, "apogee report %s", def->name);
	if ((st = ap_atomic_open(&a, path, diag)) != AP_OK)
		goto out;
	if (ap_junit_write(a.f, name, suites, ns) != 0) {
		ap_atomic_abort(&a);
		st = ap_diag_set(diag, AP_EIO, "%s: cannot write", path);
		goto out;
	}
	st = ap_atomic_commit(&a, diag);
out:
	free(store);
	free(cases);
	free(suites);
	free(vs);
	free(vj);
	return st;
}
