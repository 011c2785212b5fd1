/* report_pdf.c: report.pdf (see report_pdf.h): A4 landscape pages drawn with Cairo, the
 * summary first, then the verification, then one page per figure. */
#include <config.h>

#include "report_pdf.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PAGE_W 842.0 /* A4 landscape, points */
#define PAGE_H 595.0

struct pdf_args {
	const struct ap_campaign *c;
	const struct ap_report_opts *o;
	const struct ap_report_summary *s;
	const struct ap_figure *fig;
	size_t nfig;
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

/* Word-wrap 's' into lines no wider than 'w'; returns the y after the last line. */
static double pdf_wrap(cairo_t *cr, double x, double y, double w, double lead, const char *s)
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
		snprintf(trial, sizeof trial, "%s%s%s", line, line[0] ? " " : "", word);
		cairo_text_extents(cr, trial, &e);
		if (e.x_advance > w && line[0]) {
			pdf_text(cr, x, y, line, 0);
			y += lead;
			snprintf(line, sizeof line, "%s", word);
		} else {
			snprintf(line, sizeof line, "%s", trial);
		}
	}
	if (line[0]) {
		pdf_text(cr, x, y, line, 0);
		y += lead;
	}
	return y;
}

static double pdf_heading(cairo_t *cr, double y, const char *s)
{
	pdf_font(cr, 13, 1);
	cairo_set_source_rgb(cr, 0, 0.447, 0.698);
	pdf_text(cr, 40, y, s, 0);
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
	return y + 18;
}

static void pdf_summary_page(cairo_t *cr, const struct pdf_args *a)
{
	const struct ap_campaign *c = a->c;
	char b[512];
	double y = 52;
	size_t i;

	cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
	pdf_font(cr, 20, 1);
	pdf_text(cr, 40, y, a->o->def->title, 0);
	pdf_font(cr, 10, 0);
	snprintf(b, sizeof b, "%s \u00b7 report '%s' \u00b7 reproduce with: %s", a->o->software, a->o->def->name,
	         a->o->command);
	y = pdf_wrap(cr, 40, y + 20, 760, 13, b) + 10;
	y = pdf_heading(cr, y, "Flight data");
	pdf_font(cr, 10.5, 0);
	for (i = 0; i < a->s->nflight; i++) {
		cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
		pdf_text(cr, 40, y, a->s->flight[i].label, 0);
		cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
		pdf_text(cr, 400, y, a->s->flight[i].value, 1);
		pdf_text(cr, 408, y, a->s->flight[i].unit, 0);
		y += 15;
	}
	y = pdf_heading(cr, y + 10, "Stages");
	pdf_font(cr, 10.5, 0);
	for (i = 0; i < c->vehicle.nstages; i++) {
		const struct ap_stage *s = &c->vehicle.stage[i];
		const struct ap_burnout *bo = &c->flight.burnout[i];

		snprintf(b, sizeof b, "Stage %zu: %s, MR %.4f (max %.4f), delta-v %.3f km/s, burnout at %.2f s, %.3f km, "
		         "%.3f km/s", i + 1, s->motor.name, s->mr, s->mr_max, c->flight.stage_dv[i] / 1000, bo->t, bo->h / 1000,
		         bo->v / 1000);
		pdf_text(cr, 40, y, b, 0);
		y += 15;
	}
	if (a->s->compare) {
		const struct ap_report_table *t = &a->s->comparison;

		y = pdf_heading(cr, y + 10, "Comparison");
		pdf_font(cr, 9.5, 1);
		pdf_text(cr, 40, y, "Quantity", 0);
		pdf_text(cr, 420, y, a->o->reference->title, 1);
		pdf_text(cr, 520, y, "apogee", 1);
		pdf_text(cr, 620, y, "difference", 1);
		pdf_text(cr, 700, y, "relative", 1);
		y += 14;
		pdf_font(cr, 9.5, 0);
		for (i = 0; i < t->nrows && y < PAGE_H - 20; i++) {
			pdf_text(cr, 40, y, t->cell[i][0], 0);
			pdf_text(cr, 420, y, t->cell[i][1], 1);
			pdf_text(cr, 520, y, t->cell[i][2], 1);
			pdf_text(cr, 620, y, t->cell[i][3], 1);
			pdf_text(cr, 700, y, t->cell[i][4], 1);
			pdf_text(cr, 708, y, t->cell[i][5], 0);
			y += 12.5;
		}
	}
}

static void pdf_verification_page(cairo_t *cr, const struct pdf_args *a)
{
	const struct ap_campaign *c = a->c;
	const struct ap_flight_result *e = &c->flight, *v = &c->converged;
	const struct {
		const char *label;
		const struct ap_flight_result *r;
	} atm[] = { { "The paper's table, linear in density", &c->atm_linear },
	            { "The paper's table, linear in log(density)", &c->atm_log },
	            { "U.S. Standard Atmosphere 1976", &c->atm_us1976 } };
	char b[512], x[64];
	double y = 52;
	size_t i;

	cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
	pdf_font(cr, 20, 1);
	pdf_text(cr, 40, y, "Verification", 0);
	pdf_font(cr, 10.5, 0);
	snprintf(b, sizeof b, "The report's flight (%s, dt = %g s, %llu right-hand-side evaluations) beside the same flight "
	         "converged with DOPRI5 (rtol %g, atol %g, %llu evaluations): the apogee differs by %.1f m.",
	         ap_method_name(c->opts.method), c->opts.dt, e->rhs_evals, c->verify_opts.rtol, c->verify_opts.atol,
	         v->rhs_evals, e->apogee - v->apogee);
	y = pdf_wrap(cr, 40, y + 24, 760, 14, b) + 8;
	y = pdf_heading(cr, y, "Apogee and events");
	pdf_font(cr, 10.5, 0);
	snprintf(b, sizeof b, "Maximum altitude: %.3f km (report) vs %.3f km (converged)", e->apogee / 1000, v->apogee / 1000);
	pdf_text(cr, 40, y, b, 0);
	y += 15;
	snprintf(b, sizeof b, "Apogee time: %.3f s vs %.3f s; impact %.3f s vs %.3f s; Mach %.4f / %.4f vs %.4f / %.4f",
	         e->t_apogee, v->t_apogee, e->t_impact, v->t_impact, e->mach_max_up, e->mach_max_down, v->mach_max_up,
	         v->mach_max_down);
	pdf_text(cr, 40, y, b, 0);
	y = pdf_heading(cr, y + 26, "Atmosphere (DOPRI5)");
	pdf_font(cr, 10.5, 0);
	for (i = 0; i < 3; i++) {
		snprintf(b, sizeof b, "%s: apogee %s km", atm[i].label, ap_report_num(x, sizeof x, atm[i].r->apogee / 1000, 3));
		pdf_text(cr, 40, y, b, 0);
		y += 15;
	}
}

static void pdf_figure_page(cairo_t *cr, const struct ap_figure *f, size_t n)
{
	double scale = fmin((PAGE_W - 60) / f->width, (PAGE_H - 120) / f->height);
	char b[1400];
	double y;

	cairo_save(cr);
	cairo_translate(cr, (PAGE_W - f->width * scale) / 2, 30);
	cairo_scale(cr, scale, scale);
	ap_figure_draw(cr, f);
	cairo_restore(cr);
	y = 30 + f->height * scale + 22;
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
	pdf_font(cr, 10, 0);
	snprintf(b, sizeof b, "Figure %zu. %s. %s", n, f->title, f->caption);
	pdf_wrap(cr, 40, y, PAGE_W - 80, 13, b);
}

static void pdf_page(cairo_t *cr, size_t page, double w, double h, void *user)
{
	const struct pdf_args *a = user;

	(void)w, (void)h;
	cairo_set_source_rgb(cr, 1, 1, 1);
	cairo_paint(cr);
	if (page == 0)
		pdf_summary_page(cr, a);
	else if (a->c->verified && page == 1)
		pdf_verification_page(cr, a);
	else
		pdf_figure_page(cr, &a->fig[page - 1 - (size_t)a->c->verified], page - (size_t)a->c->verified);
}

enum ap_status ap_report_pdf_write(const char *path, const struct ap_campaign *c, const struct ap_report_opts *o,
                                   const struct ap_report_summary *s, const struct ap_figure *fig, size_t nfig,
                                   struct ap_diag *diag)
{
	struct ap_writer_meta meta = { o->software, NULL, ap_writer_create_date() };
	struct pdf_args pa = { c, o, s, fig, nfig };

	meta.description = o->def->title;
	return ap_pdf_write_pages(path, nfig + 1 + (size_t)c->verified, PAGE_W, PAGE_H, pdf_page, &pa, o->def->title,
	                          &meta, diag);
}
