/* report_html.c: index.html (see report_html.h): the template's values from the
 * campaign, the figures (linked, or inline as data URIs), then one render. */
#include <config.h>

#include "report_html.h"
#include "figures.h"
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

static void tpl_stages(struct ap_tpl *t, const struct ap_vehicle *v)
{
	char b[64];
	size_t i;

	for (i = 0; i < v->nstages; i++) {
		const struct ap_stage *s = &v->stage[i];
		struct ap_tpl *it = ap_tpl_add(t, "stages");

		if (!it)
			return;
		ap_tpl_set(it, "n", "%zu", i + 1);
		ap_tpl_set(it, "motor", "%s", s->motor.name);
		ap_tpl_set(it, "burn_s", "%.1f", s->motor.burn_time);
		ap_tpl_set(it, "thrust_kn", "%.3f", s->motor.thrust / 1e3);
		ap_tpl_set(it, "impulse", "%s", ap_report_num(b, sizeof b, s->motor.total_impulse > 0 ? s->motor.total_impulse / 1e6 : NAN, 3));
		ap_tpl_set(it, "loaded_kg", "%.1f", s->motor.m_loaded);
		ap_tpl_set(it, "prop_kg", "%.1f", s->motor.m_prop);
		ap_tpl_set(it, "burnout_kg", "%.1f", s->motor.m_burnout);
		ap_tpl_set(it, "diameter_m", "%.3f", s->motor.diameter);
		ap_tpl_set(it, "mr", "%.4f", s->mr);
		ap_tpl_set(it, "mr_max", "%.4f", s->mr_max);
	}
}

static void tpl_flight(struct ap_tpl *t, const struct ap_campaign *c, const struct ap_report_summary *s)
{
	const struct ap_flight_result *r = &c->flight;
	char b[64];
	size_t i;

	for (i = 0; i < s->nflight; i++) {
		struct ap_tpl *it = ap_tpl_add(t, "flight");

		if (!it)
			return;
		ap_tpl_set(it, "label", "%s", s->flight[i].label);
		ap_tpl_set(it, "value", "%s", s->flight[i].value);
		ap_tpl_set(it, "unit", "%s", s->flight[i].unit);
	}
	for (i = 0; i < r->nstages; i++) {
		struct ap_tpl *it = ap_tpl_add(t, "dv");

		if (!it)
			return;
		ap_tpl_set(it, "stage", "%zu", i + 1);
		ap_tpl_set(it, "dv", "%s", ap_report_num(b, sizeof b, r->stage_dv[i] / 1000, 3));
		ap_tpl_set(it, "t", "%s", ap_report_num(b, sizeof b, r->burnout[i].t, 2));
		ap_tpl_set(it, "h", "%s", ap_report_num(b, sizeof b, r->burnout[i].h / 1000, 3));
		ap_tpl_set(it, "v", "%s", ap_report_num(b, sizeof b, r->burnout[i].v / 1000, 3));
	}
	if (c->grid.n) {
		const struct ap_sweep_point *p = &c->grid.point[c->grid.best];
		char mr[256];

		ap_figures_mr_text(&c->grid.best_vehicle, mr, sizeof mr);
		ap_tpl_set(t, "grid_best", "the grid's best flight: %.3f km with stage mass fractions %s", p->apogee / 1000,
		           mr);
	}
}

static void tpl_compare(struct ap_tpl *t, const struct ap_reference *ref, const struct ap_report_summary *s)
{
	size_t i;

	ap_tpl_set(t, "have_compare", "%s", s->ncompare ? "1" : "");
	ap_tpl_set(t, "reference_title", "%s", ref ? ref->title : "");
	for (i = 0; i < s->ncompare; i++) {
		struct ap_tpl *it = ap_tpl_add(t, "compare");

		if (!it)
			return;
		ap_tpl_set(it, "label", "%s", s->compare[i].label);
		ap_tpl_set(it, "unit", "%s", s->compare[i].unit);
		ap_tpl_set(it, "theirs", "%s", s->cmp[i][0]);
		ap_tpl_set(it, "ours", "%s", s->cmp[i][1]);
		ap_tpl_set(it, "diff", "%s", s->cmp[i][2]);
		ap_tpl_set(it, "rel", "%s", s->cmp[i][3]);
	}
}

static void tpl_sweep_row(struct ap_tpl *t, const char *study, const struct ap_sweep *s, int slope)
{
	struct ap_tpl *it = ap_tpl_add(t, "sweeps");
	char buf[64];

	if (!it)
		return;
	ap_tpl_set(it, "study", "%s", study);
	ap_tpl_set(it, "flights", "%zu", s->n);
	ap_tpl_set(it, "min", "%.3f", s->point[s->worst].apogee / 1000);
	ap_tpl_set(it, "min_mr", "%.4f", s->point[s->worst].mr_overall);
	ap_tpl_set(it, "max", "%.3f", s->point[s->best].apogee / 1000);
	ap_tpl_set(it, "max_mr", "%.4f", s->point[s->best].mr_overall);
	ap_tpl_set(it, "slope", "%s", ap_report_num(buf, sizeof buf, slope ? ap_figures_sweep_slope(s) : NAN, 1));
}

static void range_text(const struct ap_range *r, size_t n, char *buf, size_t size)
{
	size_t i, used = 0;

	buf[0] = '\0';
	for (i = 0; i < n && used < size; i++) {
		if (r[i].max > r[i].min)
			snprintf(buf + used, size - used, "%sstage %zu %.4f to %.4f by %g", i ? "; " : "", i + 1, r[i].min,
			         r[i].max, r[i].step);
		else
			snprintf(buf + used, size - used, "%sstage %zu %.4f", i ? "; " : "", i + 1, r[i].min);
		used = strlen(buf);
	}
}

static void tpl_studies(struct ap_tpl *t, const struct ap_campaign *c, const struct ap_campaign_def *def)
{
	char b[512], b2[64];
	size_t i, k;
	struct ap_tpl *it;

	ap_tpl_set(t, "have_sweeps", "%s", c->grid.n || c->stage[0].n ? "1" : "");
	if (c->grid.n) {
		tpl_sweep_row(t, "Mass-fraction grid (Fig. 5)", &c->grid, 0);
		range_text(c->grid_range, c->vehicle.nstages, b, sizeof b);
		if ((it = ap_tpl_add(t, "ranges"))) {
			ap_tpl_set(it, "name", "Grid (Fig. 5)");
			ap_tpl_set(it, "text", "%s", b);
		}
	}
	for (k = 0; k < c->vehicle.nstages && c->stage[k].n; k++) {
		snprintf(b, sizeof b, "Stage %zu alone (Fig. 8%c)", k + 1, (int)('a' + k));
		tpl_sweep_row(t, b, &c->stage[k], 1);
	}
	if (c->stage[0].n && (it = ap_tpl_add(t, "ranges"))) {
		ap_tpl_set(it, "name", "Stage sweeps (Fig. 8)");
		ap_tpl_set(it, "text", "each stage over %s, the others at the reference values", def->stage_sweep);
	}
	ap_tpl_set(t, "have_convergence", "%s", c->nconv ? "1" : "");
	for (i = 0; i < c->nconv; i++) {
		const struct ap_converge_point *p = &c->conv[i];

		if (!(it = ap_tpl_add(t, "convergence")))
			return;
		ap_tpl_set(it, "dt", "%g", p->dt);
		ap_tpl_set(it, "apogee", "%.4f", p->apogee / 1000);
		ap_tpl_set(it, "change", "%s", i ? (snprintf(b2, sizeof b2, "%+.4f", (p->apogee - c->conv[i - 1].apogee) / 1000), b2) : "");
		ap_tpl_set(it, "t_apogee", "%.2f", p->t_apogee);
		ap_tpl_set(it, "t_change", "%s", i ? (snprintf(b2, sizeof b2, "%+.2f", p->t_apogee - c->conv[i - 1].t_apogee), b2) : "");
		ap_tpl_set(it, "steps", "%llu", p->steps);
	}
	if (c->nconv && (it = ap_tpl_add(t, "ranges"))) {
		b[0] = '\0';
		for (i = 0; i < c->nconv; i++)
			snprintf(b + strlen(b), sizeof b - strlen(b), "%s%g", i ? ", " : "", c->conv[i].dt);
		ap_tpl_set(it, "name", "Convergence time steps");
		ap_tpl_set(it, "text", "%s s", b);
	}
}

static enum ap_status tpl_figures(struct ap_tpl *t, const struct ap_figure *fig, size_t nfig,
                                  const struct ap_report_opts *o, const char *tmp, struct ap_diag *diag)
{
	char path[4300];
	size_t i;

	for (i = 0; i < nfig; i++) {
		struct ap_tpl *it = ap_tpl_add(t, "figures"), *fl;

		if (!it)
			return ap_diag_set(diag, AP_ENOMEM, "out of memory");
		ap_tpl_set(it, "id", "%s", fig[i].id);
		ap_tpl_set(it, "n", "%zu", i + 1);
		ap_tpl_set(it, "title", "%s", fig[i].title);
		ap_tpl_set(it, "caption", "%s", fig[i].caption);
		ap_tpl_set(it, "alt", "%s", fig[i].alt);
		ap_tpl_set(it, "width", "%.0f", fig[i].width);
		ap_tpl_set(it, "height", "%.0f", fig[i].height);
		if (o->self_contained) {
			struct ap_buf png, uri;
			enum ap_status st;

			snprintf(path, sizeof path, "%s/figures/%s.png", tmp, fig[i].id);
			ap_buf_init(&png);
			ap_buf_init(&uri);
			if ((st = ap_report_read_file(path, &png, diag)) == AP_OK) {
				ap_buf_addf(&uri, "data:image/png;base64,");
				base64(&uri, (const unsigned char *)png.p, png.n);
				if (uri.oom || ap_tpl_set(it, "src", "%s", uri.p) != 0)
					st = ap_diag_set(diag, AP_ENOMEM, "out of memory encoding %s", path);
			}
			ap_buf_free(&png);
			ap_buf_free(&uri);
			if (st != AP_OK)
				return st;
		} else {
			ap_tpl_set(it, "src", "figures/%s.png", fig[i].id);
			if ((o->pdf || o->svg) && (fl = ap_tpl_add(it, "links"))) {
				struct ap_tpl *f;

				if (o->pdf && (f = ap_tpl_add(fl, "formats"))) {
					ap_tpl_set(f, "href", "figures/%s.pdf", fig[i].id);
					ap_tpl_set(f, "label", "PDF");
				}
				if (o->svg && (f = ap_tpl_add(fl, "formats"))) {
					ap_tpl_set(f, "href", "figures/%s.svg", fig[i].id);
					ap_tpl_set(f, "label", "SVG");
				}
			}
		}
	}
	return AP_OK;
}

static void tpl_vrow(struct ap_tpl *t, const char *label, double a, double b, int dec, const char *unit)
{
	struct ap_tpl *it = ap_tpl_add(t, "verify_rows");
	char x[64];

	if (!it)
		return;
	ap_tpl_set(it, "label", "%s", label);
	ap_tpl_set(it, "a", "%s", ap_report_num(x, sizeof x, a, dec));
	ap_tpl_set(it, "b", "%s", ap_report_num(x, sizeof x, b, dec));
	ap_report_signed_num(x, sizeof x, a - b, dec);
	ap_tpl_set(it, "diff", "%s", isfinite(a - b) ? x : "\u2014");
	ap_tpl_set(it, "unit", "%s", unit);
}

static void tpl_atm_row(struct ap_tpl *t, const char *label, const struct ap_flight_result *r, double base)
{
	struct ap_tpl *it = ap_tpl_add(t, "atm_rows");
	char x[64];

	if (!it)
		return;
	ap_tpl_set(it, "label", "%s", label);
	ap_tpl_set(it, "apogee", "%s", ap_report_num(x, sizeof x, r->apogee / 1000, 3));
	ap_report_signed_num(x, sizeof x, (r->apogee - base) / 1000, 3);
	ap_tpl_set(it, "diff", "%s", isfinite(r->apogee - base) ? x : "\u2014");
	ap_tpl_set(it, "mach", "%s", ap_report_num(x, sizeof x, r->mach_max_up, 3));
	ap_tpl_set(it, "mach_down", "%s", ap_report_num(x, sizeof x, r->mach_max_down, 3));
	ap_tpl_set(it, "q", "%s", ap_report_num(x, sizeof x, r->q_max / 1000, 1));
}

static void tpl_verification(struct ap_tpl *t, const struct ap_campaign *c)
{
	const struct ap_flight_result *e = &c->flight, *v = &c->converged;
	char label[64];
	size_t i;

	ap_tpl_set(t, "have_verification", "%s", c->verified ? "1" : "");
	if (!c->verified)
		return;
	ap_tpl_set(t, "reference_method", "%s, dt = %g s", c->opts.method == AP_METHOD_RK4 ? "RK4" :
	           c->opts.method == AP_METHOD_DOPRI5 ? "DOPRI5" : "Euler", c->opts.dt);
	ap_tpl_set(t, "v_rtol", "%g", c->verify_opts.rtol);
	ap_tpl_set(t, "v_atol", "%g", c->verify_opts.atol);
	ap_tpl_set(t, "v_evals", "%llu", v->rhs_evals);
	ap_tpl_set(t, "e_evals", "%llu", e->rhs_evals);
	ap_tpl_set(t, "apogee_diff_m", "%.1f", e->apogee - v->apogee);
	tpl_vrow(t, "Maximum altitude", e->apogee / 1000, v->apogee / 1000, 3, "km");
	tpl_vrow(t, "Apogee time", e->t_apogee, v->t_apogee, 3, "s");
	tpl_vrow(t, "Passes 100 km going up", e->t_karman_up, v->t_karman_up, 3, "s");
	tpl_vrow(t, "Re-enters 100 km going down", e->t_karman_down, v->t_karman_down, 3, "s");
	tpl_vrow(t, "Returns to the ground", e->t_impact, v->t_impact, 3, "s");
	tpl_vrow(t, "Maximum Mach number, ascent", e->mach_max_up, v->mach_max_up, 4, "");
	tpl_vrow(t, "Maximum Mach number, descent", e->mach_max_down, v->mach_max_down, 4, "");
	tpl_vrow(t, "Maximum dynamic pressure", e->q_max / 1000, v->q_max / 1000, 2, "kPa");
	tpl_vrow(t, "Maximum acceleration", e->accel_max_g0, v->accel_max_g0, 3, "g0");
	for (i = 0; i < c->vehicle.nstages; i++) {
		snprintf(label, sizeof label, "Stage %zu delta-v", i + 1);
		tpl_vrow(t, label, e->stage_dv[i] / 1000, v->stage_dv[i] / 1000, 4, "km/s");
	}
	tpl_atm_row(t, "The paper's table, linear in density (the paper's)", &c->atm_linear, c->atm_linear.apogee);
	tpl_atm_row(t, "The paper's table, linear in log(density)", &c->atm_log, c->atm_linear.apogee);
	tpl_atm_row(t, "U.S. Standard Atmosphere 1976", &c->atm_us1976, c->atm_linear.apogee);
	for (i = 0; i < c->vehicle.nstages; i++) {
		const struct ap_dv_budget *b = &v->budget[i];
		struct ap_tpl *it = ap_tpl_add(t, "budget");
		char x[64];

		if (!it)
			return;
		ap_tpl_set(it, "stage", "%zu", i + 1);
		ap_tpl_set(it, "ideal", "%s", ap_report_num(x, sizeof x, b->ideal / 1000, 4));
		ap_tpl_set(it, "gravity", "%s", ap_report_num(x, sizeof x, b->gravity_loss / 1000, 4));
		ap_tpl_set(it, "drag", "%s", ap_report_num(x, sizeof x, b->drag_loss / 1000, 4));
		ap_tpl_set(it, "achieved", "%s", ap_report_num(x, sizeof x, b->achieved / 1000, 4));
	}
}

static void tpl_file(struct ap_tpl *t, const char *href, const char *what)
{
	struct ap_tpl *it = ap_tpl_add(t, "files");

	if (it) {
		ap_tpl_set(it, "href", "%s", href);
		ap_tpl_set(it, "what", "%s", what);
	}
}

static void tpl_files(struct ap_tpl *t, const struct ap_campaign *c)
{
	char href[64], what[128];
	size_t k;

	tpl_file(t, "report.pdf", "this report as PDF: the summary, then every figure as a vector page");
	tpl_file(t, "data/summary.json", "the flight's results (the keys of apogee fly --json) and the studies' ranges");
	tpl_file(t, "data/trajectory.csv", "the reference flight's trace: time, altitude, velocity, acceleration, Mach, mass");
	if (c->nconv)
		tpl_file(t, "data/convergence.csv", "apogee and apogee time against the time step");
	if (c->grid.n)
		tpl_file(t, "data/sweep.csv", "every flight of the mass-fraction grid");
	for (k = 0; k < c->vehicle.nstages && c->stage[k].n; k++) {
		snprintf(href, sizeof href, "data/stage-sweep-%zu.csv", k + 1);
		snprintf(what, sizeof what, "the flights of the stage %zu sweep", k + 1);
		tpl_file(t, href, what);
	}
}

static void tpl_main(struct ap_tpl *t, const struct ap_campaign *c, const struct ap_report_opts *o)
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
	ap_tpl_set(t, "method", "%s", c->opts.method == AP_METHOD_RK4 ? "RK4" : c->opts.method == AP_METHOD_DOPRI5 ? "DOPRI5" : "Euler");
	if (c->opts.method == AP_METHOD_DOPRI5)
		ap_tpl_set(t, "step", "rtol %g, atol %g", c->opts.rtol, c->opts.atol);
	else
		ap_tpl_set(t, "step", "dt = %g s", c->opts.dt);
	ap_tpl_set(t, "gravity", "%s", c->opts.gravity == AP_GRAVITY_UNIFORM ? "uniform" : "inverse-square");
	ap_tpl_set(t, "drag", "%s", c->opts.drag ? "on" : "off");
	if (c->atm->kind == AP_ATMOS_US1976)
		ap_tpl_set(t, "atmosphere", "U.S. Standard Atmosphere 1976");
	else
		ap_tpl_set(t, "atmosphere", "%s table, %s", strrchr(c->atm->path, '/') ? strrchr(c->atm->path, '/') + 1 :
		           c->atm->path, c->atm->log_density ? "linear in log(density)" : "linear in density");
	ap_tpl_set(t, "aero", "%s Cd(Mach) table", c->vehicle.aero);
	ap_tpl_set(t, "apogee_km", "%.3f", c->flight.apogee / 1000);
	ap_tpl_set(t, "t_apogee", "%.2f", c->flight.t_apogee);
}

enum ap_status ap_report_html_write(const struct ap_campaign *c, const struct ap_report_opts *o,
                                    const struct ap_report_summary *s, const struct ap_figure *fig, size_t nfig,
                                    const char *dir, struct ap_diag *diag)
{
	char path[4300];
	struct ap_buf tpl, css, out;
	struct ap_tpl *t = ap_tpl_new();
	enum ap_status st;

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
	tpl_main(t, c, o);
	ap_tpl_set(t, "css", "%s", css.p ? css.p : "");
	tpl_stages(t, &c->vehicle);
	tpl_flight(t, c, s);
	tpl_compare(t, o->reference, s);
	tpl_studies(t, c, o->def);
	tpl_verification(t, c);
	tpl_files(t, c);
	if ((st = tpl_figures(t, fig, nfig, o, dir, diag)) != AP_OK)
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
