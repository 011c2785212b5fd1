/* requirements.c: parsing a definition's [requirements] and evaluating them (see
 * requirements.h). A limit is kept in its key's own unit, converted once when read. */
#include <config.h>

#include "requirements.h"
#include "dispersion.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* The units a limit may be written in, by the key's suffix. */
struct unit_dim {
	const char *suffix, *dim, *list;
	const char *name[3];
	double scale[3];
};

static const struct unit_dim dims[] = {
	{ "_mps", "a speed", "m/s or km/s", { "m/s", "km/s", NULL }, { 1, 1e3, 0 } },
	{ "_m", "a length", "m or km", { "m", "km", NULL }, { 1, 1e3, 0 } },
	{ "_s", "a time", "s, min or h", { "s", "min", "h" }, { 1, 60, 3600 } },
	{ "_pa", "a pressure", "Pa, kPa or MPa", { "Pa", "kPa", "MPa" }, { 1, 1e3, 1e6 } },
	{ "_g0", "an acceleration in standard gravities", "g0", { "g0", NULL, NULL }, { 1, 0, 0 } },
	{ "_kg", "a mass", "kg or t", { "kg", "t", NULL }, { 1, 1e3, 0 } },
	{ "_ns", "an impulse", "Ns, kNs or MNs", { "Ns", "kNs", "MNs" }, { 1, 1e3, 1e6 } },
	{ "_deg", "an angle", "deg", { "deg", NULL, NULL }, { 1, 0, 0 } },
};

static const char *const stats[] = { "mean", "sd", "P1", "P5", "P50", "P95", "P99", "min", "max" };

const char *ap_req_op_text(enum ap_req_op op)
{
	static const char *const t[] = { ">=", "<=", ">", "<" };

	return t[op];
}

/* The last component of a path without its index: "burnout[0].t_s" -> "t_s". */
static void last_name(const char *key, char *out, size_t size)
{
	const char *dot = strrchr(key, '.');
	size_t n;

	snprintf(out, size, "%s", dot ? dot + 1 : key);
	n = strlen(out);
	while (n > 0 && out[n - 1] == ']') {
		char *open = strrchr(out, '[');

		if (!open)
			break;
		*open = '\0';
		n = strlen(out);
	}
}

static const struct unit_dim *key_dim(const char *key)
{
	char name[AP_REQ_KEY];
	size_t i, n, m;

	last_name(key, name, sizeof name);
	n = strlen(name);
	for (i = 0; i < sizeof dims / sizeof dims[0]; i++) {
		m = strlen(dims[i].suffix);
		if (n > m && strcmp(name + n - m, dims[i].suffix) == 0)
			return &dims[i];
	}
	return NULL;
}

const char *ap_req_key_dimension(const char *key, const char **units)
{
	const struct unit_dim *d = key_dim(key);

	if (units)
		*units = d ? d->list : NULL;
	return d ? d->dim : NULL;
}

static int valid_id(const char *s, size_t n)
{
	size_t i;

	if (n == 0 || n >= AP_REQ_ID)
		return 0;
	for (i = 0; i < n; i++)
		if (!isalnum((unsigned char)s[i]) && s[i] != '-' && s[i] != '_')
			return 0;
	return 1;
}

static int key_char(int c)
{
	return isalnum(c) || c == '_' || c == '.' || c == '[' || c == ']';
}

/* The next blank-separated token of '*p' into 'tok' ("" at the end); advances '*p'. */
static void next_token(const char **p, char *tok, size_t size)
{
	size_t n;

	while (isspace((unsigned char)**p))
		(*p)++;
	n = strcspn(*p, " \t");
	snprintf(tok, size, "%.*s", (int)n, *p);
	*p += n;
}

static enum ap_status parse_op(const char **p, enum ap_req_op *op, const char *key, struct ap_diag *diag)
{
	static const char *const ops[] = { ">=", "<=", ">", "<" };
	const char *q = *p;
	size_t i, n;

	while (isspace((unsigned char)*q))
		q++;
	n = strspn(q, "<>=!");
	for (i = 0; i < 4; i++)
		if (n == strlen(ops[i]) && strncmp(q, ops[i], n) == 0) {
			*op = (enum ap_req_op)i;
			*p = q + n;
			return AP_OK;
		}
	if (n)
		return ap_diag_set(diag, AP_EDATA, "'%.*s' is not a comparison (expected >=, <=, > or <)", (int)n, q);
	if (!*q)
		return ap_diag_set(diag, AP_EDATA, "'%s' needs a comparison and a limit (e.g. %s >= 1000)", key, key);
	return ap_diag_set(diag, AP_EDATA, "'%.40s' after '%s' is not a comparison (expected >=, <=, > or <)", q, key);
}

/* 'tok' a unit of 'key': its scale into '*scale'. */
static enum ap_status parse_unit(const char *tok, const char *key, double *scale, struct ap_diag *diag)
{
	const struct unit_dim *d = key_dim(key);
	size_t i;

	if (!d)
		return ap_diag_set(diag, AP_EDATA, "'%s': %s takes no unit (its name ends in none of _m, _s, _pa, _g0, "
		                   "_mps, _kg, _ns, _deg: write the limit alone, or check the key)", tok, key);
	for (i = 0; i < 3 && d->name[i]; i++)
		if (strcmp(tok, d->name[i]) == 0) {
			*scale = d->scale[i];
			return AP_OK;
		}
	return ap_diag_set(diag, AP_EDATA, "'%s' is not a unit of %s, %s (expected %s)", tok, key, d->dim, d->list);
}

static enum ap_status parse_stat(const char *tok, const char *key, char *out, size_t size, struct ap_diag *diag)
{
	char names[256];
	size_t i, len = 0;

	for (i = 0; i < sizeof stats / sizeof stats[0]; i++)
		if (strcasecmp(tok, stats[i]) == 0)
			break;
	if (i == sizeof stats / sizeof stats[0])
		return ap_diag_set(diag, AP_EDATA, "'%s' is not a statistic (expected mean, sd, P1, P5, P50, P95, P99, "
		                   "min or max)", tok);
	snprintf(out, size, "%s", stats[i]);
	if (ap_disp_output_parse(key) >= 0)
		return AP_OK;
	for (i = 0; i < AP_DISP_NOUT; i++)
		len += (size_t)snprintf(names + len, sizeof names - len, "%s%s", i ? ", " : "", ap_disp_output_name(i));
	return ap_diag_set(diag, AP_EDATA, "at %s: the dispersion does not report '%s' (its outputs: %s)", out, key,
	                   names);
}

/* "KEY OP LIMIT [UNIT] [at STATISTIC]" into 'r'. */
static enum ap_status parse_value(struct ap_req *r, const char *value, struct ap_diag *diag)
{
	const char *p = value;
	char tok[128];
	double x, scale = 1;
	size_t n;

	while (isspace((unsigned char)*p))
		p++;
	for (n = 0; key_char((unsigned char)p[n]); n++)
		;
	if (n == 0)
		return ap_diag_set(diag, AP_EDATA, "'%.60s' does not start with an output key (expected KEY OP LIMIT "
		                   "[UNIT] [at STATISTIC], e.g. apogee_m >= 1000 km)", value);
	if (n >= sizeof r->key)
		return ap_diag_set(diag, AP_EDATA, "'%.60s...': the key is too long", value);
	snprintf(r->key, sizeof r->key, "%.*s", (int)n, p);
	p += n;
	if (parse_op(&p, &r->op, r->key, diag) != AP_OK)
		return AP_EDATA;
	next_token(&p, tok, sizeof tok);
	if (!tok[0])
		return ap_diag_set(diag, AP_EDATA, "'%s %s' needs a limit (a number, e.g. 1000e3)", r->key,
		                   ap_req_op_text(r->op));
	if (ap_parse_double(tok, &x) != 0)
		return ap_diag_set(diag, AP_EDATA, "'%s' is not a number (the limit, e.g. 1000e3 or 1000 km)", tok);
	snprintf(r->limit_text, sizeof r->limit_text, "%s", tok);
	next_token(&p, tok, sizeof tok);
	if (tok[0] && strcasecmp(tok, "at") != 0) {
		if (parse_unit(tok, r->key, &scale, diag) != AP_OK)
			return AP_EDATA;
		n = strlen(r->limit_text);
		snprintf(r->limit_text + n, sizeof r->limit_text - n, " %s", tok);
		next_token(&p, tok, sizeof tok);
	}
	r->limit = x * scale;
	if (tok[0]) { /* "at" */
		next_token(&p, tok, sizeof tok);
		if (!tok[0])
			return ap_diag_set(diag, AP_EDATA, "'at' needs a statistic (mean, sd, P1, P5, P50, P95, P99, min or max)");
		if (parse_stat(tok, r->key, r->stat, sizeof r->stat, diag) != AP_OK)
			return AP_EDATA;
		next_token(&p, tok, sizeof tok);
	}
	if (tok[0])
		return ap_diag_set(diag, AP_EDATA, "unexpected '%s' after the requirement (expected KEY OP LIMIT [UNIT] "
		                   "[at STATISTIC])", tok);
	return AP_OK;
}

static struct ap_req *find(struct ap_req_set *s, const char *id, size_t n)
{
	size_t i;

	for (i = 0; i < s->n; i++)
		if (strlen(s->req[i].id) == n && strncasecmp(s->req[i].id, id, n) == 0)
			return &s->req[i];
	return NULL;
}

static enum ap_status parse_text(struct ap_req_set *s, const char *key, size_t idlen, const char *value, int line,
                                 struct ap_diag *diag)
{
	struct ap_req *r = find(s, key, idlen);

	if (strcmp(key + idlen, ".text") != 0)
		return ap_diag_set(diag, AP_EDATA, "'%s': unknown attribute '%s' (expected %.*s.text)", key,
		                   key + idlen + 1, (int)idlen, key);
	if (!value[0])
		return ap_diag_set(diag, AP_EDATA, "%s: an empty text", key);
	if (r) {
		snprintf(r->text, sizeof r->text, "%s", value);
		r->text_line = line;
		return AP_OK;
	}
	if (s->npend == AP_REQ_MAX)
		return ap_diag_set(diag, AP_EDATA, "more than %d requirement texts", AP_REQ_MAX);
	snprintf(s->pend[s->npend].id, sizeof s->pend[0].id, "%.*s", (int)idlen, key);
	snprintf(s->pend[s->npend].text, sizeof s->pend[0].text, "%s", value);
	s->pend[s->npend++].line = line;
	return AP_OK;
}

enum ap_status ap_req_parse_line(struct ap_req_set *s, const char *key, const char *value, int line,
                                 struct ap_diag *diag)
{
	size_t idlen = strcspn(key, ".");
	struct ap_req *r, *first;

	if (!valid_id(key, idlen))
		return ap_diag_set(diag, AP_EDATA, "'%s' is not a requirement id (letters, digits, '-' and '_', at most "
		                   "%d, e.g. R-001)", key, AP_REQ_ID - 1);
	if (key[idlen])
		return parse_text(s, key, idlen, value, line, diag);
	if ((first = find(s, key, idlen)) != NULL)
		return ap_diag_set(diag, AP_EDATA, "requirement '%s' given twice (first at line %d)", key, first->line);
	if (s->n == AP_REQ_MAX)
		return ap_diag_set(diag, AP_EDATA, "more than %d requirements", AP_REQ_MAX);
	r = &s->req[s->n];
	memset(r, 0, sizeof *r);
	snprintf(r->id, sizeof r->id, "%s", key);
	r->line = line;
	if (parse_value(r, value, diag) != AP_OK) {
		ap_diag_prefix(diag, ": ");
		ap_diag_prefix(diag, key);
		return AP_EDATA;
	}
	s->n++;
	return AP_OK;
}

enum ap_status ap_req_set_finish(struct ap_req_set *s, const char *path, struct ap_diag *diag)
{
	struct ap_req *r;
	size_t i;

	for (i = 0; i < s->npend; i++) {
		if (!(r = find(s, s->pend[i].id, strlen(s->pend[i].id))))
			return ap_diag_set_at(diag, AP_EDATA, path, s->pend[i].line, "%s.text: no requirement '%s' in "
			                      "[requirements]", s->pend[i].id, s->pend[i].id);
		if (!r->text_line) {
			snprintf(r->text, sizeof r->text, "%s", s->pend[i].text);
			r->text_line = s->pend[i].line;
		}
	}
	s->npend = 0;
	for (i = 0; i < s->n; i++) {
		r = &s->req[i];
		if (!r->text_line)
			snprintf(r->text, sizeof r->text, "%s %s %s%s%s", r->key, ap_req_op_text(r->op), r->limit_text,
			         r->stat[0] ? " at " : "", r->stat);
	}
	return AP_OK;
}

/* --- evaluation ------------------------------------------------------------------------- */

/* Levenshtein distance of 'a' and 'b' (each cut at 95 bytes). */
static size_t distance(const char *a, const char *b)
{
	size_t row[96], n = strlen(a), m = strlen(b), i, j, diag, up;

	n = n > 95 ? 95 : n;
	m = m > 95 ? 95 : m;
	for (j = 0; j <= m; j++)
		row[j] = j;
	for (i = 1; i <= n; i++) {
		diag = row[0];
		row[0] = i;
		for (j = 1; j <= m; j++) {
			up = row[j];
			row[j] = a[i - 1] == b[j - 1] ? diag : 1 + (diag < up ? (diag < row[j - 1] ? diag : row[j - 1])
			                                                     : (up < row[j - 1] ? up : row[j - 1]));
			diag = up;
		}
	}
	return row[m];
}

/* The numeric keys closest to 'key' (at most four) into 'buf', or "". */
static void close_keys(const char *key, const struct ap_req_value *v, size_t nv, char *buf, size_t size)
{
	size_t i, k, used = 0, best[4], nbest = 0, limit = strlen(key) / 4 + 2;

	for (i = 0; i < nv && nbest < 4; i++) {
		if (v[i].kind == AP_REQ_OTHER)
			continue;
		if (distance(key, v[i].key) <= limit || strstr(v[i].key, key))
			best[nbest++] = i;
	}
	buf[0] = '\0';
	for (k = 0; k < nbest; k++)
		used += (size_t)snprintf(buf + used, size - used, "%s%s", k ? (k + 1 == nbest ? " or " : ", ") : "",
		                         v[best[k]].key);
}

static enum ap_status unknown_key(const struct ap_req *r, const struct ap_req_value *v, size_t nv, const char *path,
                                  struct ap_diag *diag)
{
	char near[400];

	close_keys(r->key, v, nv, near, sizeof near);
	if (near[0])
		return ap_diag_set_at(diag, AP_EDATA, path, r->line, "%s: no output '%s' (did you mean %s?)", r->id, r->key,
		                      near);
	return ap_diag_set_at(diag, AP_EDATA, path, r->line, "%s: no output '%s' (the keys are those of the report's "
	                      "data/summary.json, e.g. apogee_m, t_apogee_s, q_max_ascent_pa, accel_max_ascent_g0, "
	                      "stage_dv_mps[0])", r->id, r->key);
}

static void judge(const struct ap_req *r, struct ap_req_result *res, double x)
{
	int pass;

	res->achieved = x;
	res->margin = r->op == AP_REQ_GE || r->op == AP_REQ_GT ? x - r->limit : r->limit - x;
	res->margin_pct = r->limit != 0 ? 100 * res->margin / fabs(r->limit) : NAN;
	switch (r->op) {
	case AP_REQ_GE: pass = x >= r->limit; break;
	case AP_REQ_LE: pass = x <= r->limit; break;
	case AP_REQ_GT: pass = x > r->limit; break;
	default: pass = x < r->limit; break;
	}
	res->verdict = pass ? AP_REQ_PASS : AP_REQ_FAIL;
}

static enum ap_status eval_one(const struct ap_req *r, const struct ap_req_value *v, size_t nv, ap_req_stat_fn stat,
                               void *user, const char *path, struct ap_req_result *res, struct ap_diag *diag)
{
	double x;
	size_t i;

	memset(res, 0, sizeof *res);
	res->achieved = res->margin = res->margin_pct = NAN;
	if (r->stat[0]) {
		if (!stat || stat(user, r->key, r->stat, &x) != 0) {
			/* a dispersion that ran answers for its first output: then it lacks this one
			 * (a 3-DOF output of a vertical flight) */
			int ran = stat && stat(user, ap_disp_output_name(0), "mean", &x) == 0;

			res->verdict = AP_REQ_NOT_EVALUATED;
			if (ran)
				snprintf(res->note, sizeof res->note, "not evaluated: the dispersion has no %s", r->key);
			else
				snprintf(res->note, sizeof res->note, "not evaluated: the report ran no dispersion");
			return AP_OK;
		}
		judge(r, res, x);
		return AP_OK;
	}
	for (i = 0; i < nv && strcmp(v[i].key, r->key) != 0; i++)
		;
	if (i == nv)
		return unknown_key(r, v, nv, path, diag);
	if (v[i].kind == AP_REQ_OTHER)
		return ap_diag_set_at(diag, AP_EDATA, path, r->line, "%s: '%s' is not a number in the report's "
		                      "data/summary.json (a requirement compares a number)", r->id, r->key);
	if (v[i].kind == AP_REQ_NULL) {
		res->verdict = AP_REQ_FAIL;
		snprintf(res->note, sizeof res->note, "not reached (null in summary.json)");
		return AP_OK;
	}
	judge(r, res, v[i].x);
	return AP_OK;
}

enum ap_status ap_req_evaluate(const struct ap_req_set *s, const struct ap_req_value *v, size_t nv,
                               ap_req_stat_fn stat, void *user, const char *path, struct ap_req_eval *ev,
                               struct ap_diag *diag)
{
	size_t i;

	memset(ev, 0, sizeof *ev);
	for (i = 0; i < s->n; i++) {
		if (eval_one(&s->req[i], v, nv, stat, user, path, &ev->r[i], diag) != AP_OK) {
			memset(ev, 0, sizeof *ev);
			return AP_EDATA;
		}
		ev->npass += ev->r[i].verdict == AP_REQ_PASS;
		ev->nfail += ev->r[i].verdict == AP_REQ_FAIL;
		ev->nnot += ev->r[i].verdict == AP_REQ_NOT_EVALUATED;
	}
	ev->n = s->n;
	return AP_OK;
}

int ap_req_all_pass(const struct ap_req_eval *ev)
{
	return ev->nfail == 0 && ev->nnot == 0;
}
