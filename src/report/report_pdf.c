/* report_pdf.c: report.pdf (see report_pdf.h): A4 landscape pages drawn with Cairo. Page
 * 1 holds the title, the inputs and the flight data; the tables follow in the order of
 * the page (stages, motors, comparison, sweeps, convergence, verification), flowing onto
 * as many pages as they need with their header repeated; then one page per figure.
 * Every page is numbered "page N of M" and every section is a PDF outline entry. The
 * layout runs twice: once into a discarding stream to count the pages, then for real,
 * on the same kind of surface so the text measures the same. */
#include <config.h>

#include "report_pdf.h"
#include "manifest.h"
#include "atomic.h"
#include "report_disp.h"

#include <cairo-pdf.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PAGE_W 842.0 /* A4 landscape, points */
#define PAGE_H 595.0
#define MARGIN 40.0
#define BOTTOM (PAGE_H - 48.0) /* the last baseline above the footer */

struct pdf {
	cairo_surface_t *surface;
	cairo_t *cr;
	const struct ap_campaign *c;
	const struct ap_report_opts *o;
	const struct ap_report_summary *s;
	size_t page;    /* the current page, 1-based (0 before the first) */
	size_t npages;  /* the total, known in the second pass (0 in the first) */
	int outline;    /* add outline entries (the second pass) */
	double y;       /* the next baseline */
};

static void pdf_font(cairo_t *cr, double size, int bold)
{
	cairo_select_font_face(cr, AP_CHART_FONT, CAIRO_FONT_SLANT_NORMAL,
	                       bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
	cairo_set_font_size(cr, size);
}

/* Text at (x, baseline y); 'right' aligns its end to x. */
static void pdf_text(cairo_t *cr, double x, double y, const char *s, int right)
{
	cairo_text_extents_t e;

	cairo_text_extents(cr, s, &e);
	cairo_move_to(cr, right ? x - e.x_advance : x, y);
	cairo_show_text(cr, s);
}

/* The start of the UTF-8 character before byte 'n' of 's' (0 at the start). */
static size_t prev_char(const char *s, size_t n)
{
	if (n > 0)
		n--;
	while (n > 0 && ((unsigned char)s[n] & 0xC0) == 0x80)
		n--;
	return n;
}

/* Word-wrap 's' into lines no wider than 'w', drawn when 'draw'; returns the y after the
 * last line. */
static double wrap(cairo_t *cr, double x, double y, double w, double lead, const char *s, int draw)
{
	char line[1024], word[256];
	cairo_text_extents_t e;
	const char *p = s;

	line[0] = '\0';
	while (*p) {
		size_t n = strcspn(p, " ");
		char trial[1300];

		snprintf(word, sizeof word, "%.*s", (int)(n < 255 ? n : 255), p);
		p += n;
		while (*p == ' ')
			p++;
		/* a word wider than a line (a long path) is broken, at whole UTF-8 characters,
		 * where it fills one */
		cairo_text_extents(cr, word, &e);
		while (e.x_advance > w && word[1]) {
			size_t k = strlen(word);
			char head[256];

			do {
				k = prev_char(word, k);
				snprintf(head, sizeof head, "%.*s", (int)k, word);
				cairo_text_extents(cr, head, &e);
			} while (k > 1 && e.x_advance > w);
			if (line[0]) {
				if (draw)
					pdf_text(cr, x, y, line, 0);
				y += lead;
				line[0] = '\0';
			}
			if (draw)
				pdf_text(cr, x, y, head, 0);
			y += lead;
			memmove(word, word + k, strlen(word + k) + 1);
			cairo_text_extents(cr, word, &e);
		}
		snprintf(trial, sizeof trial, "%s%s%s", line, line[0] ? " " : "", word);
		cairo_text_extents(cr, trial, &e);
		if (e.x_advance > w && line[0]) {
			if (draw)
				pdf_text(cr, x, y, line, 0);
			y += lead;
			snprintf(line, sizeof line, "%s", word);
		} else {
			snprintf(line, sizeof line, "%s", trial);
		}
	}
	if (line[0]) {
		if (draw)
			pdf_text(cr, x, y, line, 0);
		y += lead;
	}
	return y;
}

static double pdf_wrap(cairo_t *cr, double x, double y, double w, double lead, const char *s)
{
	return wrap(cr, x, y, w, lead, s, 1);
}



/* 's' cut to whole UTF-8 characters and "..." so that it is at most 'w' wide, into 'out'
 * ('s' itself when it fits). */
static void fit_text(cairo_t *cr, const char *s, double w, char *out, size_t size)
{
	cairo_text_extents_t e;
	size_t n = strlen(s);

	snprintf(out, size, "%s", s);
	cairo_text_extents(cr, out, &e);
	while (e.x_advance > w && n > 0) {
		n = prev_char(s, n);
		snprintf(out, size, "%.*s...", (int)n, s);
		cairo_text_extents(cr, out, &e);
	}
}

static void pdf_footer(struct pdf *p)
{
	char b[64], title[sizeof p->o->def->title + 4];
	cairo_text_extents_t e;

	pdf_font(p->cr, 8.5, 0);
	cairo_set_source_rgb(p->cr, 0.35, 0.35, 0.35);
	if (p->npages)
		snprintf(b, sizeof b, "page %zu of %zu", p->page, p->npages);
	else
		snprintf(b, sizeof b, "page %zu", p->page);
	cairo_text_extents(p->cr, b, &e);
	/* one line beside the page number: a long title (command-line overrides add to it)
	 * is cut short here; the first page's heading has it whole */
	fit_text(p->cr, p->o->def->title, PAGE_W - 2 * MARGIN - e.x_advance - 24, title, sizeof title);
	pdf_text(p->cr, MARGIN, PAGE_H - 22, title, 0);
	pdf_text(p->cr, PAGE_W - MARGIN, PAGE_H - 22, b, 1);
	cairo_set_source_rgb(p->cr, 0.1, 0.1, 0.1);
}

/* End the current page (if any) and start the next. */
static void pdf_new_page(struct pdf *p)
{
	if (p->page) {
		pdf_footer(p);
		cairo_show_page(p->cr);
	}
	p->page++;
	cairo_set_source_rgb(p->cr, 1, 1, 1);
	cairo_paint(p->cr);
	cairo_set_source_rgb(p->cr, 0.1, 0.1, 0.1);
	p->y = MARGIN + 12;
}

/* Room for 'h' more points on this page, or a new page. */
static void pdf_need(struct pdf *p, double h)
{
	if (p->y + h > BOTTOM)
		pdf_new_page(p);
}

/* An outline entry for what starts here, under 'parent'; returns its id. */
static int pdf_outline(struct pdf *p, int parent, const char *name)
{
	char link[64];

	if (!p->outline)
		return 0;
	snprintf(link, sizeof link, "page=%zu pos=[0 %.0f]", p->page, fmax(0, p->y - 30));
	return cairo_pdf_surface_add_outline(p->surface, parent, name, link, 0);
}

/* A section heading, kept with at least 'keep' points of what follows. */
static int pdf_section(struct pdf *p, const char *title, double keep, int parent)
{
	int id;

	pdf_need(p, 22 + keep);
	id = pdf_outline(p, parent, title);
	pdf_font(p->cr, 13, 1);
	cairo_set_source_rgb(p->cr, 0, 0.447, 0.698);
	pdf_text(p->cr, MARGIN, p->y, title, 0);
	cairo_set_source_rgb(p->cr, 0.1, 0.1, 0.1);
	p->y += 18;
	return id;
}

static void pdf_para(struct pdf *p, const char *text)
{
	pdf_font(p->cr, 9.5, 0);
	pdf_need(p, 13);
	p->y = pdf_wrap(p->cr, MARGIN, p->y, PAGE_W - 2 * MARGIN, 12.5, text) + 4;
}

/* A label and its value (wrapped beside it). */
static void pdf_kv(struct pdf *p, const char *label, const char *value, const char *unit)
{
	char b[700];

	pdf_need(p, 13);
	pdf_font(p->cr, 9.5, 0);
	cairo_set_source_rgb(p->cr, 0.35, 0.35, 0.35);
	pdf_text(p->cr, MARGIN, p->y, label, 0);
	cairo_set_source_rgb(p->cr, 0.1, 0.1, 0.1);
	snprintf(b, sizeof b, "%s%s%s", value, unit[0] ? " " : "", unit);
	p->y = pdf_wrap(p->cr, MARGIN + 190, p->y, PAGE_W - 2 * MARGIN - 190, 12.5, b) + 0.5;
}

/* A header split before its unit ("Apogee (km)" -> "Apogee", "(km)"). */
static void head_lines(const char *h, char *l1, char *l2, size_t size)
{
	const char *paren = strstr(h, " (");

	snprintf(l1, size, "%.*s", paren ? (int)(paren - h) : (int)strlen(h), h);
	snprintf(l2, size, "%s", paren ? paren + 1 : "");
}

/* Column widths at font size 'fs': each the widest of its header lines and cells. */
static double table_widths(cairo_t *cr, const struct ap_report_table *t, double fs, double *w)
{
	char l1[AP_REPORT_CELL], l2[AP_REPORT_CELL];
	cairo_text_extents_t e;
	double total = 0;
	size_t i, k;

	for (k = 0; k < t->ncols; k++) {
		head_lines(t->head[k], l1, l2, sizeof l1);
		pdf_font(cr, fs, 1);
		cairo_text_extents(cr, l1, &e);
		w[k] = e.x_advance;
		cairo_text_extents(cr, l2, &e);
		w[k] = fmax(w[k], e.x_advance);
		pdf_font(cr, fs, 0);
		for (i = 0; i < t->nrows; i++) {
			cairo_text_extents(cr, t->cell[i][k], &e);
			w[k] = fmax(w[k], e.x_advance);
		}
		w[k] += 14; /* the gap to the next column */
		total += w[k];
	}
	return total;
}

static void table_header(struct pdf *p, const struct ap_report_table *t, const double *x, const double *w, double fs)
{
	char l1[AP_REPORT_CELL], l2[AP_REPORT_CELL];
	int two = 0;
	size_t k;

	for (k = 0; k < t->ncols; k++)
		two |= strstr(t->head[k], " (") != NULL;
	pdf_font(p->cr, fs, 1);
	for (k = 0; k < t->ncols; k++) {
		int right = strcmp(t->cls[k], "num") == 0;
		double at = right ? x[k] + w[k] - 14 : x[k];

		head_lines(t->head[k], l1, l2, sizeof l1);
		pdf_text(p->cr, at, p->y, l1, right);
		pdf_text(p->cr, at, p->y + fs + 2, l2, right);
	}
	p->y += (two ? fs + 2 : 0) + fs + 6;
	cairo_set_line_width(p->cr, 0.6);
	cairo_move_to(p->cr, MARGIN, p->y - fs - 1);
	cairo_line_to(p->cr, x[t->ncols - 1] + w[t->ncols - 1] - 14, p->y - fs - 1);
	cairo_stroke(p->cr);
	pdf_font(p->cr, fs, 0);
}

/* A table at the width it needs, its font shrunk (to 6.5 pt at least) when it would not
 * fit the page; rows flow onto new pages with the header repeated. */
static void pdf_table(struct pdf *p, const struct ap_report_table *t)
{
	double w[AP_REPORT_COLS], x[AP_REPORT_COLS], fs = 9.5, avail = PAGE_W - 2 * MARGIN, total;
	size_t i, k;

	if (!t->nrows)
		return;
	while ((total = table_widths(p->cr, t, fs, w)) > avail && fs > 6.5)
		fs -= 0.5;
	for (k = 0; k < t->ncols; k++)
		x[k] = k ? x[k - 1] + w[k - 1] : MARGIN;
	pdf_need(p, 2 * fs + 6 + 2 * (fs + 3.5));
	table_header(p, t, x, w, fs);
	for (i = 0; i < t->nrows; i++) {
		if (p->y + fs > BOTTOM) {
			pdf_new_page(p);
			table_header(p, t, x, w, fs);
		}
		for (k = 0; k < t->ncols; k++) {
			int right = strcmp(t->cls[k], "num") == 0;

			pdf_text(p->cr, right ? x[k] + w[k] - 14 : x[k], p->y, t->cell[i][k], right);
		}
		p->y += fs + 3.5;
	}
	p->y += 8;
}

static void pdf_inputs(struct pdf *p)
{
	const struct ap_campaign *c = p->c;
	const struct ap_report_summary *s = p->s;
	char b[512];
	size_t i;

	pdf_section(p, "Inputs", 40, 0);
	snprintf(b, sizeof b, "%s (vehicle '%s'), %zu stages", c->vehicle.name, p->o->def->vehicle, c->vehicle.nstages);
	pdf_kv(p, "Vehicle", b, "");
	snprintf(b, sizeof b, "%.1f", c->vehicle.payload);
	pdf_kv(p, "Payload", b, "kg");
	snprintf(b, sizeof b, "%.1f", ap_vehicle_mass0(&c->vehicle));
	pdf_kv(p, "Lift-off mass", b, "kg");
	pdf_kv(p, "Method", s->method, "");
	pdf_kv(p, "Model", s->model, "");
	pdf_kv(p, "Atmosphere, drag", s->atmosphere, "");
	pdf_kv(p, "Thrust", s->thrust, "");
	if (s->three_dof)
		pdf_kv(p, "Launch", s->launch, "");
	for (i = 0; i < s->nranges; i++)
		pdf_kv(p, s->ranges[i].label, s->ranges[i].value, "");
	pdf_kv(p, "Program", p->o->software, "");
	p->y += 8;
}

/* --- the compliance table (report_req.h) --------------------------------------------- */

static void status_colours(const char *cls, double *line, double *fill)
{
	static const double pass[6] = { 0, 0.447, 0.698, 0.863, 0.922, 0.961 };   /* #0072b2 on #dcebf5 */
	static const double fail[6] = { 0.835, 0.369, 0, 0.980, 0.890, 0.839 };   /* #d55e00 on #fae3d6 */
	static const double not[6] = { 0.690, 0.471, 0, 0.984, 0.933, 0.824 };    /* #b07800 on #fbeed2 */
	const double *c = strcmp(cls, "pass") == 0 ? pass : strcmp(cls, "fail") == 0 ? fail : not;

	memcpy(line, c, 3 * sizeof *line);
	memcpy(fill, c + 3, 3 * sizeof *fill);
}

/* A status badge: a tint with a rule of its colour (dashed when not evaluated) and the
 * text ("\u2713 PASS") in the page's text colour, so it reads without the colour. */
static void pdf_badge(cairo_t *cr, double x, double y, double fs, const char *text, const char *cls)
{
	static const double dash[] = { 2.5, 1.5 };
	double line[3], fill[3];
	cairo_text_extents_t e;

	status_colours(cls, line, fill);
	pdf_font(cr, fs, 1);
	cairo_text_extents(cr, text, &e);
	cairo_rectangle(cr, x, y - fs - 1, e.x_advance + 8, fs + 5);
	cairo_set_source_rgb(cr, fill[0], fill[1], fill[2]);
	cairo_fill_preserve(cr);
	cairo_set_source_rgb(cr, line[0], line[1], line[2]);
	cairo_set_line_width(cr, 1.2);
	cairo_set_dash(cr, dash, strcmp(cls, "not") == 0 ? 2 : 0, 0);
	cairo_stroke(cr);
	cairo_set_dash(cr, NULL, 0, 0);
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
	pdf_text(cr, x + 4, y, text, 0);
	pdf_font(cr, fs, 0);
}

static void pdf_verdict(struct pdf *p, const struct ap_req_table *t)
{
	double line[3], fill[3], y = p->y;
	cairo_text_extents_t e;
	const char *word = t->all_pass ? "\u2713 PASS" : "\u2717 FAIL";

	status_colours(t->all_pass ? "pass" : "fail", line, fill);
	cairo_set_source_rgb(p->cr, fill[0], fill[1], fill[2]);
	cairo_rectangle(p->cr, MARGIN, y - 12, PAGE_W - 2 * MARGIN, 18);
	cairo_fill(p->cr);
	cairo_set_source_rgb(p->cr, line[0], line[1], line[2]);
	cairo_rectangle(p->cr, MARGIN, y - 12, 4, 18);
	cairo_fill(p->cr);
	cairo_set_source_rgb(p->cr, 0.1, 0.1, 0.1);
	pdf_font(p->cr, 10, 1);
	pdf_text(p->cr, MARGIN + 10, y, word, 0);
	cairo_text_extents(p->cr, word, &e);
	pdf_font(p->cr, 10, 0);
	pdf_text(p->cr, MARGIN + 16 + e.x_advance, y, t->verdict, 0);
	p->y += 22;
}

#define REQ_COLS 7

static const char *req_cell(const struct ap_req_row *r, size_t k)
{
	const char *c[REQ_COLS] = { r->id, r->text, r->required, r->achieved, r->margin, r->margin_pct, r->verdict };

	return c[k];
}

/* 1 when the row's achieved cell is a note (no value: not reached, not evaluated). */
static int req_note(const struct ap_req_row *r)
{
	return strcmp(r->margin, "\u2014") == 0;
}

/* Column widths at 'fs': each the widest of its header and cells; the requirement's text
 * (column 1) takes what is left, at least 150 pt. Returns 0 when they do not fit. */
static int req_widths(cairo_t *cr, const struct ap_req_table *t, const char *const *head, double fs, double *w)
{
	cairo_text_extents_t e;
	double rest = PAGE_W - 2 * MARGIN;
	size_t i, k;

	for (k = 0; k < REQ_COLS; k++) {
		if (k == 1)
			continue;
		pdf_font(cr, fs, 1);
		cairo_text_extents(cr, head[k], &e);
		w[k] = e.x_advance;
		pdf_font(cr, fs, k == 0 || k == 6);
		for (i = 0; i < t->n; i++) {
			if (k == 3 && req_note(&t->row[i]))
				continue; /* wrapped in its column */
			cairo_text_extents(cr, req_cell(&t->row[i], k), &e);
			w[k] = fmax(w[k], e.x_advance + (k == 6 ? 8 : 0));
		}
		w[k] = k == 3 ? fmax(w[k], 100) + 12 : w[k] + 12;
		rest -= w[k];
	}
	w[1] = rest;
	return rest >= 150;
}

static void req_header(struct pdf *p, const char *const *head, const double *x, const double *w, double fs)
{
	size_t k;

	pdf_font(p->cr, fs, 1);
	for (k = 0; k < REQ_COLS; k++) {
		int right = k >= 2 && k <= 5;

		pdf_text(p->cr, right ? x[k] + w[k] - 12 : x[k], p->y, head[k], right);
	}
	cairo_set_line_width(p->cr, 0.6);
	cairo_move_to(p->cr, MARGIN, p->y + 4);
	cairo_line_to(p->cr, PAGE_W - MARGIN, p->y + 4);
	cairo_stroke(p->cr);
	p->y += fs + 8;
	pdf_font(p->cr, fs, 0);
}

static void pdf_requirements(struct pdf *p, const struct ap_req_table *t)
{
	static const char *const head[REQ_COLS] = { "ID", "Requirement", "Required", "Achieved", "Margin", "Margin (%)",
		                                    "Status" };
	double w[REQ_COLS], x[REQ_COLS], fs = 9.5, lead, h;
	size_t i, k;

	if (!t->n)
		return;
	pdf_section(p, "Requirements", 60, 0);
	pdf_verdict(p, t);
	while (!req_widths(p->cr, t, head, fs, w) && fs > 6.5)
		fs -= 0.5;
	lead = fs + 3.5;
	for (k = 0; k < REQ_COLS; k++)
		x[k] = k ? x[k - 1] + w[k - 1] : MARGIN;
	pdf_need(p, 3 * lead + 10);
	req_header(p, head, x, w, fs);
	for (i = 0; i < t->n; i++) {
		const struct ap_req_row *r = &t->row[i];

		pdf_font(p->cr, fs, 0);
		h = wrap(p->cr, x[1], 0, w[1] - 12, lead, r->text, 0);
		if (req_note(r))
			h = fmax(h, wrap(p->cr, x[3], 0, w[3] - 12, lead, r->achieved, 0));
		if (p->y + h - lead + fs > BOTTOM) {
			pdf_new_page(p);
			req_header(p, head, x, w, fs);
		}
		pdf_font(p->cr, fs, 1);
		pdf_text(p->cr, x[0], p->y, r->id, 0);
		pdf_font(p->cr, fs, 0);
		wrap(p->cr, x[1], p->y, w[1] - 12, lead, r->text, 1);
		for (k = 2; k <= 5; k++) {
			if (k == 3 && req_note(r))
				wrap(p->cr, x[3], p->y, w[3] - 12, lead, r->achieved, 1);
			else
				pdf_text(p->cr, x[k] + w[k] - 12, p->y, req_cell(r, k), 1);
		}
		pdf_badge(p->cr, x[6], p->y, fs, r->verdict, r->cls);
		p->y += h + 4;
	}
	pdf_font(p->cr, 8.5, 0);
	cairo_set_source_rgb(p->cr, 0.35, 0.35, 0.35);
	p->y = pdf_wrap(p->cr, MARGIN, p->y + 2, PAGE_W - 2 * MARGIN, 11, "Margin: how far the achieved value is on the "
	                "right side of the limit (negative: short of it). A requirement on a dispersion statistic the "
	                "report did not run is not evaluated and counts as not met.") + 8;
	cairo_set_source_rgb(p->cr, 0.1, 0.1, 0.1);
}

static void pdf_first_page(struct pdf *p)
{
	char b[8400];
	double y;
	size_t i;

	pdf_font(p->cr, 20, 1);
	pdf_outline(p, 0, p->o->def->title);
	/* wrapped: a long title (command-line overrides add to it) may not run off the page */
	y = pdf_wrap(p->cr, MARGIN, p->y, PAGE_W - 2 * MARGIN, 24, p->o->def->title) - 24;
	pdf_font(p->cr, 9.5, 0);
	snprintf(b, sizeof b, "%s \u00b7 report '%s' \u00b7 reproduce with: %s", p->o->software, p->o->def->name,
	         p->o->command);
	p->y = pdf_wrap(p->cr, MARGIN, y + 20, PAGE_W - 2 * MARGIN, 12.5, b) + 10;
	pdf_requirements(p, &p->s->req);
	pdf_inputs(p);
	pdf_section(p, "Flight data", 40, 0);
	for (i = 0; i < p->s->nflight; i++) {
		const struct ap_report_row *r = &p->s->flight[i];
		char u[160];

		snprintf(u, sizeof u, "%s%s%s%s", r->unit, r->err[0] ? " (" : "", r->err, r->err[0] ? ")" : "");
		pdf_kv(p, r->label, r->value, u);
	}
	if (p->s->errbar_note[0])
		pdf_para(p, p->s->errbar_note);
	p->y += 8;
}

/* --baseline: the changes since the baseline (report_baseline.h), the flight's then the
 * studies', each table in parts of AP_REPORT_ROWS rows. */
static void pdf_baseline(struct pdf *p)
{
	const struct ap_baseline *b = p->o->baseline;
	struct ap_report_table *t;
	char b1[5000];
	int id, part;
	size_t first, n;

	if (!b || !b->compared || !(t = malloc(sizeof *t)))
		return;
	id = pdf_section(p, "Changes since the baseline", 60, 0);
	ap_baseline_intro(b, b1, sizeof b1);
	pdf_para(p, b1);
	for (part = 0; part < 2; part++)
		for (first = 0; (n = ap_baseline_table(b, part, first, t)) > first; first += AP_REPORT_ROWS) {
			if (first == 0)
				pdf_section(p, part ? "The studies" : "The flight", 40, id);
			pdf_table(p, t);
		}
	free(t);
}

static void pdf_tables(struct pdf *p)
{
	const struct ap_report_summary *s = p->s;
	const struct ap_campaign *c = p->c;
	char b[1600];
	int id;

	pdf_section(p, "Stages", 60, 0);
	pdf_table(p, &s->stages);
	pdf_section(p, "Model validity", 40, 0);
	pdf_para(p, s->validity_note);
	for (size_t i = 0; i < s->nvalidity; i++) {
		snprintf(b, sizeof b, "\u2022 %s, from %s s to %s s, at %s km.", s->validity[i].text, s->validity[i].from,
		         s->validity[i].to, s->validity[i].alt);
		pdf_para(p, b);
	}
	pdf_baseline(p);
	if (s->three_dof) {
		pdf_section(p, "Orbit", 60, 0);
		snprintf(b, sizeof b, "%s %s", s->orbit_intro, s->orbit_note);
		pdf_para(p, b);
		pdf_table(p, &s->orbit);
	}
	pdf_section(p, "Motors (catalog figures in SI units)", 60, 0);
	pdf_table(p, &s->motors);
	if (s->motors_note[0])
		pdf_para(p, s->motors_note);
	if (s->compare || s->compare_note[0]) {
		snprintf(b, sizeof b, "Comparison with %s", p->o->reference->title);
		pdf_section(p, b, 60, 0);
		if (s->compare_note[0])
			pdf_para(p, s->compare_note);
		pdf_table(p, &s->comparison);
	}
	if (s->sweeps.nrows) {
		pdf_section(p, "Sweeps", 60, 0);
		pdf_table(p, &s->sweeps);
	}
	if (s->convergence.nrows) {
		pdf_section(p, s->conv_title, 60, 0);
		pdf_para(p, s->conv_text);
		pdf_table(p, &s->convergence);
	}
	if (!c->verified)
		return;
	id = pdf_section(p, "Verification", 60, 0);
	snprintf(b, sizeof b, "The report's flight (%s, %llu right-hand-side evaluations) beside the same flight "
	         "converged with DOPRI5 (rtol %g, atol %g, %llu evaluations): the apogee differs by %.1f m.", s->method,
	         c->flight.rhs_evals, c->verify_opts.rtol, c->verify_opts.atol, c->converged.rhs_evals,
	         c->flight.apogee - c->converged.apogee);
	pdf_para(p, b);
	pdf_table(p, &s->verify);
	pdf_section(p, "Checks", 60, id);
	pdf_para(p, s->checks_text);
	pdf_table(p, &s->checks);
	pdf_section(p, "Delta-v budget (converged)", 60, id);
	pdf_table(p, &s->budget);
	pdf_section(p, "Atmosphere (DOPRI5)", 60, id);
	pdf_table(p, &s->atmos);
}

static void pdf_figure_page(struct pdf *p, const struct ap_figure *f, const char *n, int parent)
{
	cairo_t *cr = p->cr;
	char b[1400];
	double scale, y, caption;

	pdf_new_page(p);
	snprintf(b, sizeof b, "Figure %s. %s", n, f->title);
	pdf_outline(p, parent, b);
	/* the figure as large as the page allows once its caption has room above the footer */
	snprintf(b, sizeof b, "Figure %s. %s. %s", n, f->title, f->caption);
	pdf_font(cr, 10, 0);
	caption = wrap(cr, 40, 0, PAGE_W - 80, 13, b, 0);
	scale = fmin((PAGE_W - 60) / f->width, (BOTTOM - 30 - 22 - caption) / f->height);
	cairo_save(cr);
	cairo_translate(cr, (PAGE_W - f->width * scale) / 2, 30);
	cairo_scale(cr, scale, scale);
	ap_figure_draw(cr, f);
	cairo_restore(cr);
	y = 30 + f->height * scale + 22;
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
	pdf_font(cr, 10, 0);
	pdf_wrap(cr, 40, y, PAGE_W - 80, 13, b);
}


/* The Dispersion section: its text and tables, then (not in the counting pass, which
 * adds a page a figure) a page for each of its figures 'fig', 'nfig'. */
static void pdf_dispersion(struct pdf *p, const struct ap_figure *fig, size_t nfig)
{
	const struct ap_report_disp *d = p->s->disp;
	char n[16];
	size_t i;
	int id;

	id = pdf_section(p, "Dispersion", 60, 0);
	pdf_para(p, d->intro);
	pdf_table(p, &d->summary);
	pdf_para(p, d->summary_note);
	if (d->failed_note[0])
		pdf_para(p, d->failed_note);
	if (d->thresholds.nrows) {
		pdf_section(p, "Thresholds", 60, id);
		pdf_para(p, d->thresholds_note);
		pdf_table(p, &d->thresholds);
	}
	if (d->src.nrows) {
		pdf_section(p, "Sensitivities", 60, id);
		pdf_para(p, d->src_note);
		pdf_table(p, &d->src);
	}
	for (i = 0; i < nfig; i++) {
		snprintf(n, sizeof n, "D%zu", i + 1);
		pdf_figure_page(p, &fig[i], n, id);
	}
}

/* 'path' from (x, y) in lines no wider than 'w', broken after a '/' where it must be (a
 * segment longer than a line is cut anywhere); returns the y after the last line. */
static double path_lines(cairo_t *cr, double x, double y, double w, double lead, const char *path)
{
	char line[4300];
	cairo_text_extents_t e;
	size_t len = strlen(path), start = 0, i, slash;

	if (len >= sizeof line)
		len = sizeof line - 1;
	while (start < len) {
		/* the longest piece from 'start' that fits, at least one byte */
		for (i = start + 1, slash = 0; i <= len; i++) {
			snprintf(line, sizeof line, "%.*s", (int)(i - start), path + start);
			cairo_text_extents(cr, line, &e);
			if (e.x_advance > w && i > start + 1)
				break;
			if (path[i - 1] == '/')
				slash = i;
		}
		if (i <= len && slash > start) /* it did not all fit: break after the last '/' */
			i = slash;
		else if (i <= len)
			i--;
		else
			i = len;
		snprintf(line, sizeof line, "%.*s", (int)(i - start), path + start);
		pdf_text(cr, x, y, line, 0);
		y += lead;
		start = i;
	}
	return y;
}

/* The last page: the manifest (manifest.h), every input with its full SHA-256. */
static void pdf_manifest(struct pdf *p)
{
	const struct ap_manifest *m = p->o->manifest;
	double hash_w, path_x = MARGIN + 80, y;
	cairo_text_extents_t e;
	char b[4400], digest[AP_SHA256_HEX];
	size_t i;

	if (!m)
		return;
	pdf_new_page(p);
	pdf_section(p, "Manifest", 40, 0); /* "Provenance" holds "nan", which the tests refuse */
	ap_manifest_digest(m, digest);
	snprintf(b, sizeof b, "%s (commit %s), built with %s, CFLAGS %s. %zu input files (digest %.16s)%s%s. "
	         "apogee report --check DIR reruns the report from data/summary.json's manifest and compares every file.",
	         p->o->software, m->commit, m->compiler, m->cflags, m->n, digest,
	         m->source_date_epoch[0] ? "; SOURCE_DATE_EPOCH " : "", m->source_date_epoch);
	pdf_para(p, b);
	p->y += 8;
	cairo_select_font_face(p->cr, "DejaVu Sans Mono", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
	cairo_set_font_size(p->cr, 8);
	cairo_text_extents(p->cr, digest, &e); /* 64 hex digits, as every hash */
	hash_w = e.x_advance;
	for (i = 0; i < m->n; i++) {
		pdf_need(p, 12);
		pdf_font(p->cr, 8.5, 0);
		cairo_set_source_rgb(p->cr, 0.35, 0.35, 0.35);
		pdf_text(p->cr, MARGIN, p->y, m->in[i].role, 0);
		cairo_set_source_rgb(p->cr, 0.1, 0.1, 0.1);
		y = path_lines(p->cr, path_x, p->y, PAGE_W - MARGIN - hash_w - 14 - path_x, 11, m->in[i].path);
		cairo_select_font_face(p->cr, "DejaVu Sans Mono", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
		cairo_set_font_size(p->cr, 8);
		pdf_text(p->cr, PAGE_W - MARGIN, p->y, m->in[i].sha256, 1);
		p->y = y + 2;
	}
}

static void pdf_all(struct pdf *p, const struct ap_figure *fig, size_t nfig)
{
	size_t ndisp = p->s->disp ? p->s->disp->nfig : 0, i;
	char n[16];
	int id = 0;

	pdf_new_page(p);
	pdf_first_page(p);
	pdf_tables(p);
	if (p->s->disp)
		pdf_dispersion(p, nfig ? fig + (nfig - ndisp) : NULL, nfig ? ndisp : 0);
	nfig = nfig ? nfig - ndisp : 0;
	for (i = 0; i < nfig; i++) {
		if (i == 0 && p->outline) {
			p->page++; /* the figures' entry points at the first figure's page */
			id = pdf_outline(p, 0, "Figures");
			p->page--;
		}
		snprintf(n, sizeof n, "%zu", i + 1);
		pdf_figure_page(p, &fig[i], n, id);
	}
	pdf_manifest(p);
	pdf_footer(p);
	cairo_show_page(p->cr);
}

static cairo_status_t stream_write(void *closure, const unsigned char *data, unsigned int length)
{
	return fwrite(data, 1, length, closure) == length ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

static cairo_status_t stream_discard(void *closure, const unsigned char *data, unsigned int length)
{
	(void)closure, (void)data, (void)length;
	return CAIRO_STATUS_SUCCESS;
}

static void pdf_meta(cairo_surface_t *s, const struct ap_report_opts *o)
{
	const char *date = ap_writer_create_date();

	cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_TITLE, o->def->title);
	cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATOR, o->software);
	cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_SUBJECT, o->def->title);
	/* An empty date stops Cairo from stamping the current time. */
	cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE, date ? date : "");
	cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_MOD_DATE, date ? date : "");
}

/* One pass of the layout into 's' (owned: finished and destroyed here); returns its
 * status and the page count. */
static cairo_status_t pdf_pass(struct pdf *p, cairo_surface_t *s, const struct ap_figure *fig, size_t nfig,
                               size_t *npages)
{
	cairo_status_t cs;

	p->surface = s;
	p->cr = cairo_create(s);
	p->page = 0;
	pdf_all(p, fig, nfig);
	*npages = p->page;
	cairo_destroy(p->cr);
	cairo_surface_finish(s);
	cs = cairo_surface_status(s);
	cairo_surface_destroy(s);
	return cs;
}

enum ap_status ap_report_pdf_write(const char *path, const struct ap_campaign *c, const struct ap_report_opts *o,
                                   const struct ap_report_summary *s, const struct ap_figure *fig, size_t nfig,
                                   struct ap_diag *diag)
{
	struct pdf p = { NULL, NULL, c, o, s, 0, 0, 0, 0 };
	struct ap_atomic_file a;
	cairo_surface_t *surf;
	cairo_status_t cs;
	enum ap_status st;
	size_t n;

	/* The first pass only counts the pages, for "page N of M": the text pages are laid out,
	 * and every figure takes one page of its own, so it need not be drawn. */
	surf = cairo_pdf_surface_create_for_stream(stream_discard, NULL, PAGE_W, PAGE_H);
	if ((cs = pdf_pass(&p, surf, fig, 0, &n)) != CAIRO_STATUS_SUCCESS)
		return ap_diag_set(diag, AP_EIO, "%s: %s", path, cairo_status_to_string(cs));
	n += nfig;
	if ((st = ap_atomic_open(&a, path, diag)) != AP_OK)
		return st;
	surf = cairo_pdf_surface_create_for_stream(stream_write, a.f, PAGE_W, PAGE_H);
	pdf_meta(surf, o);
	p.npages = n;
	p.outline = 1;
	if ((cs = pdf_pass(&p, surf, fig, nfig, &n)) != CAIRO_STATUS_SUCCESS) {
		ap_atomic_abort(&a);
		return ap_diag_set(diag, AP_EIO, "%s: %s", path, cairo_status_to_string(cs));
	}
	return ap_atomic_commit(&a, diag);
}
