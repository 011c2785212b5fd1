/* curve_rse.c: the RockSim .rse reader, with expat. The file is
 *   <engine-database><engine-list><engine code= mfg= dia= len= ...>
 *     <data><eng-data t= f= m= cg=/>...</data></engine>...</engine-list></engine-database>
 * with RockSim's units: dia, len, throatDia, exitDia in mm; initWt, propWt and each point's
 * m (the motor's mass at t) in grams; Itot in N s; t in s, f in N; cg (mm) is not kept.
 * Several engines may share a file ('code' names each). A DOCTYPE is refused, so no entity
 * can be declared. The point rules are the shared ones of curve_io.h, and an Itot more
 * than 1 % from the points' impulse is an error naming both. */
#include <config.h>

#include "curve.h"
#include "curve_io.h"
#include "text.h"

#include <expat.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum rse_kind { K_NONE, K_DB, K_LIST, K_ENGINE, K_DATA, K_POINT, K_SKIP };

#define RSE_DEPTH 8

struct rse_state {
	struct curve_ctx *x;
	XML_Parser p;
	int depth;                      /* open elements */
	enum rse_kind kind[RSE_DEPTH];  /* what each open element is (K_SKIP beyond) */
	int in_engine, data_seen, engine_line;
	double itot;                    /* N s, 0 when the engine does not state it */
	struct ap_curve hdr;
	struct curve_build b;
};

/* The current line of the parse. */
static int rse_line(struct rse_state *s)
{
	XML_Size l = XML_GetCurrentLineNumber(s->p);

	return l > INT_MAX ? INT_MAX : (int)l;
}

/* The value of attribute 'name' in 'atts', or NULL. */
static const char *rse_att(const XML_Char **atts, const char *name)
{
	for (; atts[0]; atts += 2)
		if (strcmp(atts[0], name) == 0)
			return atts[1];
	return NULL;
}

/* A non-negative number attribute 'name' (0 when absent) times 10^'shift'; -1 when bad. */
static int rse_num(struct rse_state *s, const XML_Char **atts, const char *name, int shift, double *out)
{
	const char *v = rse_att(atts, name);

	*out = 0;
	if (!v)
		return 0;
	if (curve_num_parse(v, shift, out) != 0 || *out < 0) {
		curve_problem(s->x, rse_line(s), 0, "%s=\"%.40s\" is not a number of 0 or more", name, v);
		*out = 0;
		return -1;
	}
	return 0;
}

/* A text attribute into 'dst' (64 bytes); -1 when too long. */
static int rse_text(struct rse_state *s, const XML_Char **atts, const char *name, char *dst)
{
	const char *v = rse_att(atts, name);

	struct ap_diag d;

	if (v && strpbrk(v, "\r\n")) {
		curve_problem(s->x, rse_line(s), 0, "%s=\"...\" holds a line break", name);
		return -1;
	}
	/* a character reference XML allows but text may not hold (&#xFDD0;, a noncharacter) */
	if (v && ap_text_check("", v, strlen(v), &d) != AP_OK) {
		curve_problem(s->x, rse_line(s), 0, "%s=\"...\" holds a %s", name,
		              strstr(d.msg, ": ") ? strstr(d.msg, ": ") + 2 : d.msg);
		return -1;
	}
	if (v && ap_text_copy(dst, 64, v) >= 64) {
		curve_problem(s->x, rse_line(s), 0, "%s=\"%.40s...\" is longer than 63 bytes", name, v);
		dst[0] = '\0';
		return -1;
	}
	return 0;
}

/* The delays attribute: RockSim's comma-separated list, stored the RASP way. */
static int rse_delays(struct rse_state *s, const XML_Char **atts, char *dst)
{
	const char *v = rse_att(atts, "delays");
	size_t k = 0;

	if (!v)
		return 0;
	for (; *v && k < 63; v++)
		if (*v != ' ' && *v != '\t')
			dst[k++] = *v;
	dst[k] = '\0';
	if (*v || (k > 0 && curve_delays_check(dst, 1) != 0)) {
		curve_problem(s->x, rse_line(s), 0, "delays=\"%.40s\" is neither P (plugged) nor whole seconds "
		              "separated by commas (0,5,7)", rse_att(atts, "delays"));
		dst[0] = '\0';
		return -1;
	}
	return 0;
}

/* An <engine>: its attributes into s->hdr, and a new point list. */
static void rse_engine_start(struct rse_state *s, const XML_Char **atts)
{
	struct ap_curve *h = &s->hdr;
	int bad = 0;

	ap_curve_init(h);
	s->in_engine = 1;
	s->data_seen = 0;
	s->engine_line = rse_line(s);
	bad |= rse_text(s, atts, "code", h->name);
	if (!rse_att(atts, "code") || (!h->name[0] && !bad)) { /* (a code refused is named above) */
		curve_problem(s->x, s->engine_line, 0, "an <engine> needs a code=\"...\" (the motor's designation)");
		bad = -1;
	}
	bad |= rse_text(s, atts, "mfg", h->manufacturer);
	bad |= rse_delays(s, atts, h->delays);
	bad |= rse_num(s, atts, "dia", -3, &h->diameter);
	bad |= rse_num(s, atts, "len", -3, &h->length);
	bad |= rse_num(s, atts, "initWt", -3, &h->m_total);
	bad |= rse_num(s, atts, "propWt", -3, &h->m_prop);
	bad |= rse_num(s, atts, "throatDia", -3, &h->throat_diameter);
	bad |= rse_num(s, atts, "exitDia", -3, &h->exit_diameter);
	bad |= rse_num(s, atts, "Itot", 0, &s->itot);
	if (h->m_prop > 0 && h->m_total > 0 && !(h->m_prop < h->m_total)) {
		curve_problem(s->x, s->engine_line, 0, "propWt=\"%s\" (g) is not less than initWt=\"%s\" (g)",
		              rse_att(atts, "propWt"), rse_att(atts, "initWt"));
		bad = -1;
	}
	curve_build_init(s->x, &s->b);
	if (bad)
		s->b.bad = 1;
}

/* An <eng-data t= f= m=/> point. */
static void rse_point(struct rse_state *s, const XML_Char **atts)
{
	const char *ts = rse_att(atts, "t"), *fs = rse_att(atts, "f"), *ms = rse_att(atts, "m");
	int line = rse_line(s);
	double t, f, m = NAN;

	if (!ts || !fs || curve_num_parse(ts, 0, &t) != 0 || curve_num_parse(fs, 0, &f) != 0) {
		curve_problem(s->x, line, 0, "an <eng-data> needs t=\"time (s)\" and f=\"thrust (N)\" as numbers");
		s->b.bad = 1;
		return;
	}
	if (ms && curve_num_parse(ms, -3, &m) != 0) {
		curve_problem(s->x, line, 0, "m=\"%.40s\" is not a mass in grams", ms);
		s->b.bad = 1;
		return;
	}
	curve_build_point(s->x, &s->b, line, t, f, m);
}

/* The end of an <engine>: the Itot check, then the shared end. */
static void rse_engine_end(struct rse_state *s)
{
	struct curve_build *b = &s->b;
	double imp = 0;
	size_t i;

	for (i = 1; i < b->n; i++)
		imp += 0.5 * (b->f[i - 1] + b->f[i]) * (b->t[i] - b->t[i - 1]);
	if (s->itot > 0 && !b->bad && imp > 0 && fabs(s->itot - imp) > 0.01 * imp) {
		char a[CURVE_NUM_MAX], c[CURVE_NUM_MAX];

		curve_num_format(a, s->itot, 0);
		curve_num_format(c, imp, 0);
		curve_problem(s->x, s->engine_line, 0, "Itot is %s N s but the points give %s N s: %.1f %% apart "
		              "(at most 1 %% is allowed)", a, c, 100 * fabs(s->itot - imp) / imp);
		b->bad = 1;
	}
	curve_build_end(s->x, b, &s->hdr, s->engine_line);
	s->in_engine = 0;
}

/* What an element 'name' inside one of kind 'parent' is. */
static enum rse_kind rse_classify(struct rse_state *s, enum rse_kind parent, const char *name)
{
	static const struct { enum rse_kind parent, kind; const char *name; } known[] = {
		{ K_NONE, K_DB, "engine-database" }, { K_DB, K_LIST, "engine-list" },
		{ K_LIST, K_ENGINE, "engine" }, { K_ENGINE, K_DATA, "data" }, { K_DATA, K_POINT, "eng-data" },
		{ K_ENGINE, K_SKIP, "comments" },
	};
	size_t i;

	if (parent == K_SKIP || parent == K_POINT)
		return K_SKIP;
	for (i = 0; i < sizeof known / sizeof known[0]; i++)
		if (known[i].parent == parent && strcmp(known[i].name, name) == 0)
			return known[i].kind;
	if (parent == K_NONE) {
		curve_problem(s->x, rse_line(s), 0, "the root element is <%.40s>, not <engine-database>", name);
		XML_StopParser(s->p, XML_FALSE);
	} else {
		curve_problem(s->x, rse_line(s), 1, "unknown element <%.40s> ignored", name);
	}
	return K_SKIP;
}

/* expat's start-element handler: classify, track the depth, read engines and points. */
static void XMLCALL rse_start(void *data, const XML_Char *name, const XML_Char **atts)
{
	struct rse_state *s = data;
	enum rse_kind parent = s->depth == 0 ? K_NONE : s->depth > RSE_DEPTH ? K_SKIP : s->kind[s->depth - 1];
	enum rse_kind k = rse_classify(s, parent, name);

	if (s->depth < RSE_DEPTH)
		s->kind[s->depth] = k;
	s->depth++;
	if (k == K_ENGINE) {
		rse_engine_start(s, atts);
	} else if (k == K_DATA) {
		if (s->data_seen++)
			curve_problem(s->x, rse_line(s), 0, "a second <data> in one <engine>; an engine has one");
	} else if (k == K_POINT && s->data_seen == 1) {
		rse_point(s, atts);
	}
	if (s->x->st == AP_ENOMEM)
		XML_StopParser(s->p, XML_FALSE);
}

/* expat's end-element handler: an engine's end builds it. */
static void XMLCALL rse_end(void *data, const XML_Char *name)
{
	struct rse_state *s = data;

	(void)name;
	s->depth--;
	if (s->depth < RSE_DEPTH && s->kind[s->depth] == K_ENGINE)
		rse_engine_end(s);
}

/* expat's DOCTYPE handler: refused (no DTD, so no entity can be declared or expanded). */
static void XMLCALL rse_doctype(void *data, const XML_Char *name, const XML_Char *sysid, const XML_Char *pubid,
                                int has_internal_subset)
{
	struct rse_state *s = data;

	(void)name, (void)sysid, (void)pubid, (void)has_internal_subset;
	curve_problem(s->x, rse_line(s), 0, "a DOCTYPE is not allowed in an .rse file");
	XML_StopParser(s->p, XML_FALSE);
}

void curve_rse_read(struct curve_ctx *x, const char *text, size_t len)
{
	struct rse_state s;

	memset(&s, 0, sizeof s);
	s.x = x;
	if (len > INT_MAX) {
		curve_problem(x, 0, 0, "too large for an .rse file (%zu bytes)", len);
		return;
	}
	s.p = XML_ParserCreate(NULL);
	if (!s.p) {
		curve_nomem(x);
		return;
	}
	XML_SetUserData(s.p, &s);
	XML_SetElementHandler(s.p, rse_start, rse_end);
	XML_SetStartDoctypeDeclHandler(s.p, rse_doctype);
	if (XML_Parse(s.p, text, (int)len, XML_TRUE) == XML_STATUS_ERROR) {
		enum XML_Error e = XML_GetErrorCode(s.p);

		if (e == XML_ERROR_NO_MEMORY)
			curve_nomem(x);
		else if (e != XML_ERROR_ABORTED)
			curve_problem(x, rse_line(&s), 0, "malformed XML: %s", XML_ErrorString(e));
		if (s.in_engine) {
			curve_name_add(x, s.hdr.name, s.engine_line);
			curve_build_free(&s.b);
		}
	}
	XML_ParserFree(s.p);
	if (x->n_names == 0 && x->st == AP_OK)
		curve_problem(x, 0, 0, "no <engine> in <engine-database><engine-list>");
}
