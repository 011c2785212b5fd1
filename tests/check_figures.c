/* check_figures.c: the report's figures built from real campaign runs of the paper's
 * vehicle (euler, rk4, dopri5 at coarse settings): their words (the method that ran, the
 * run's own numbers, the paper's figure numbers, one name per chart, symbols) and their
 * axes, as drawn (the burns' window, the atmosphere ranged to its data, one axis for the
 * stage sweeps). Expected values come from the paper and MODEL.md, never from the
 * program's output. */
#include <config.h>

#include "campaign.h"
#include "chart.h"
#include "figures.h"
#include "report_sections.h"
#include "testutil.h"

#include <cairo.h>
#include <ctype.h>
#include <string.h>
#include <strings.h>

/* One run per method, shared by the tests (flying it is the slow part). */
struct run {
	struct tu_model m;
	struct ap_campaign c;
	struct ap_campaign_def def;  /* what the campaign ran (the report's words need it) */
	struct ap_figure fig[AP_FIGURES_MAX];
	size_t nfig;
};

/* euler, rk4, dopri5 on the paper's vehicle; a vehicle that escapes (no apogee, no
 * descent, no impact: tests/fixtures/escape.ini); and the air-launched Pegasus XL, a
 * 3-DOF flight to orbit (data/vehicles/pegasus-xl-air-launch.ini) */
#define NRUNS 5
#define AIR 4
static struct run runs[NRUNS];

static void run_campaign(struct run *r, const char *vehicle, enum ap_method method, double dt, const char *sweep)
{
	struct ap_campaign_def d;
	struct ap_diag diag = { "" };

	memset(r, 0, sizeof *r);
	tu_model_load(&r->m, vehicle);
	memset(&d, 0, sizeof d);
	snprintf(d.name, sizeof d.name, "figures");
	d.payload = NAN;
	ap_flight_opts_default(&d.opts);
	d.opts.method = method;
	d.opts.dt = dt;
	d.opts.trace_interval = 0.1;
	snprintf(d.stage_sweep, sizeof d.stage_sweep, "%s", sweep);
	/* a short convergence study of what the method varies: dt, or dopri5's tolerance */
	d.have_convergence = 1;
	d.conv_dt[0] = 0.2;
	d.conv_dt[1] = 0.1;
	d.nconv_dt = 2;
	d.conv_rtol[0] = 1e-6;
	d.conv_rtol[1] = 1e-8;
	d.nconv_rtol = 2;
	ck_assert_msg(ap_campaign_run(&r->c, &d, &r->m.v, &r->m.atm, &r->m.aero, 2, NULL, NULL, &diag) == AP_OK, "%s",
	              diag.msg);
	r->def = d;
	r->nfig = ap_figures_build(&r->c, r->fig, &diag);
	ck_assert_msg(r->nfig > 0, "%s", diag.msg);
}

static void setup(void)
{
	/* coarse steps, to be quick (the paper's own is 0.01 s); the paper's Fig. 8 sweeps */
	run_campaign(&runs[0], "data/vehicles/pegasus-xl.ini", AP_METHOD_EULER, 0.05, "half:max:0.1");
	run_campaign(&runs[1], "data/vehicles/pegasus-xl.ini", AP_METHOD_RK4, 0.05, "half:max:0.1");
	run_campaign(&runs[2], "data/vehicles/pegasus-xl.ini", AP_METHOD_DOPRI5, 0.05, "half:max:0.1");
	run_campaign(&runs[3], "tests/fixtures/escape.ini", AP_METHOD_EULER, 0.05, "half:max:2");
	run_campaign(&runs[AIR], "data/vehicles/pegasus-xl-air-launch.ini", AP_METHOD_EULER, 0.05, "half:max:2");
}

static void teardown(void)
{
	size_t k, i;

	for (k = 0; k < NRUNS; k++) {
		for (i = 0; i < runs[k].nfig; i++)
			ap_figure_free(&runs[k].fig[i]);
		ap_campaign_free(&runs[k].c);
		tu_model_free(&runs[k].m);
	}
}

static const struct ap_figure *find(const struct run *r, const char *id)
{
	size_t i;

	for (i = 0; i < r->nfig; i++)
		if (strcmp(r->fig[i].id, id) == 0)
			return &r->fig[i];
	ck_abort_msg("no figure '%s'", id);
	return NULL;
}

/* Draw panel 'i' of 'f' where the figure puts it and return its layout. */
static struct ap_chart_layout draw_panel(const struct ap_figure *f, size_t i)
{
	size_t rows = (f->npanels + (size_t)f->columns - 1) / (size_t)f->columns;
	double pw = f->width / f->columns, ph = f->height / (double)rows;
	cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)f->width, (int)f->height);
	cairo_t *cr = cairo_create(s);
	struct ap_chart_layout l;

	ap_chart_draw(cr, &f->panel[i], pw * (double)(i % (size_t)f->columns), ph * (double)(i / (size_t)f->columns),
	              pw, ph, &l);
	cairo_destroy(cr);
	cairo_surface_destroy(s);
	ck_assert_msg(!l.empty, "%s panel %zu drew 'no data'", f->id, i);
	return l;
}

static int contains_ci(const char *hay, const char *needle)
{
	size_t n = strlen(needle);

	for (; *hay; hay++)
		if (strncasecmp(hay, needle, n) == 0)
			return 1;
	return 0;
}

/* --- words ---------------------------------------------------------------------------- */

/* What each method's captions must say: the paper's defaults (flight.h: rtol 1e-9,
 * atol 1e-6) and the test's dt, written by hand. */
static const char *const method_words[3] = { "Euler, dt = 0.05 s", "RK4, dt = 0.05 s", "DOPRI5, rtol 1e-09, atol 1e-06" };

START_TEST(test_captions_name_the_method)
{
	const struct run *r = &runs[_i];
	size_t i;

	for (i = 0; i < r->nfig; i++) {
		const struct ap_figure *f = &r->fig[i];

		if (_i != 0) {
			ck_assert_msg(!strstr(f->caption, "Euler") && !strstr(f->title, "Euler") && !strstr(f->alt, "Euler"),
			              "%s: the %s run's figure says Euler: %s", f->id, method_words[_i], f->caption);
		}
		if (strcmp(f->id, "atmosphere") != 0 && strcmp(f->id, "convergence") != 0)
			ck_assert_msg(strstr(f->caption, method_words[_i]), "%s: caption does not say '%s': %s", f->id,
			              method_words[_i], f->caption);
	}
}
END_TEST

/* The trajectory caption quotes the run's apogee as the page prints it (km, 3 decimals),
 * and that apogee is the paper's 1,145 km (to 0.2 % at this coarse step). */
START_TEST(test_caption_quotes_the_runs_apogee)
{
	const struct run *r = &runs[_i];
	const struct ap_figure *f = find(r, "trajectory");
	char want[64];
	const char *p;

	snprintf(want, sizeof want, "apogee of %.3f km", r->c.flight.apogee / 1000);
	ck_assert_msg(strstr(f->caption, want), "trajectory caption lacks '%s': %s", want, f->caption);
	p = strstr(f->caption, "apogee of ") + strlen("apogee of ");
	tu_assert_rel(strtod(p, NULL), 1145.0, 2e-3);
	snprintf(want, sizeof want, "%.3f km", r->c.flight.apogee / 1000);
	ck_assert_msg(strstr(f->alt, want), "trajectory alt text lacks the apogee '%s': %s", want, f->alt);
	snprintf(want, sizeof want, "Mach %.3f", r->c.flight.mach_max_up);
	ck_assert_msg(strstr(find(r, "mach-altitude")->caption, want), "mach-altitude caption lacks '%s'", want);
	/* the acceleration peaks quoted are the flight's located ones (the page's table prints
	 * the same), not the nearest trace sample's; the ascent's is at stage 1 burnout */
	snprintf(want, sizeof want, "%.3f g\u2080 at %.2f s", r->c.flight.accel_max_ascent_g0,
	         r->c.flight.t_accel_max_ascent);
	ck_assert_msg(strstr(find(r, "acceleration")->caption, want), "acceleration caption lacks '%s': %s", want,
	              find(r, "acceleration")->caption);
	tu_assert_abs(r->c.flight.t_accel_max_ascent, r->c.flight.burnout[0].t, 1e-6);
}
END_TEST

/* Each chart has one name across its file, title, panel and alt text, and its title
 * names the paper's figure (the paper's list: Fig. 4 one flight, 5 the grid, 7 the
 * atmosphere, 8 the stage sweeps). */
START_TEST(test_one_name_and_the_papers_number)
{
	static const struct {
		const char *id, *name, *paper;
	} want[] = {
		{ "trajectory", "Trajectory", "paper Fig. 4 (a)" },
		{ "speed", "Speed", "paper Fig. 4 (b)" },
		{ "acceleration", "Acceleration", "paper Fig. 4 (c)" },
		{ "mach-altitude", "Mach-altitude profile", "paper Fig. 4 (d)" },
		{ "mass", "Mass", "paper Fig. 4 (e)" },
		{ "stage-sweeps", "Stage sweeps", "paper Fig. 8 (a)" },
		{ "atmosphere", "Atmosphere", "paper Fig. 7 (a), (b)" },
	};
	const struct run *r = &runs[0];
	size_t k, i, vehicle = 0;

	for (k = 0; k < sizeof want / sizeof want[0]; k++) {
		const struct ap_figure *f = find(r, want[k].id);

		ck_assert_msg(strncmp(f->title, want[k].name, strlen(want[k].name)) == 0, "%s title: %s", f->id, f->title);
		ck_assert_msg(strncmp(f->alt, want[k].name, strlen(want[k].name)) == 0, "%s alt: %s", f->id, f->alt);
		ck_assert_msg(strstr(f->title, want[k].paper), "%s title lacks '%s': %s", f->id, want[k].paper, f->title);
		/* one panel carries the chart's name; several are lettered as the paper letters them */
		for (i = 0; i < f->npanels; i++) {
			char letter[8];

			snprintf(letter, sizeof letter, "(%c) ", (int)('a' + i));
			ck_assert_msg(f->panel[i].title && (f->npanels == 1 ? strcmp(f->panel[i].title, want[k].name) == 0
			                                                    : strncmp(f->panel[i].title, letter, 4) == 0),
			              "%s panel %zu is called '%s'", f->id, i, f->panel[i].title);
		}
	}
	for (i = 0; i < r->nfig; i++) {
		const struct ap_figure *f = &r->fig[i];

		ck_assert_msg(!strstr(f->caption, f->title), "%s: the caption repeats the title", f->id);
		vehicle += strstr(f->caption, r->c.vehicle.name) != NULL;
	}
	ck_assert_msg(vehicle <= 1, "the vehicle is described in %zu captions", vehicle);
}
END_TEST

/* Kármán with its accents, g₀ and m₀ with subscript zeros (U+2080). */
START_TEST(test_symbols)
{
	const struct run *r = &runs[0];
	const struct ap_figure *acc = find(r, "acceleration"), *sw = find(r, "stage-sweeps");
	size_t i, k;

	for (i = 0; i < r->nfig; i++) {
		const struct ap_figure *f = &r->fig[i];

		ck_assert_msg(!strstr(f->caption, "Karman") && !strstr(f->alt, "Karman"), "%s: 'Karman'", f->id);
		ck_assert_msg(!strstr(f->caption, " g0") && !strstr(f->alt, " g0"), "%s: 'g0'", f->id);
		for (k = 0; k < f->npanels; k++) {
			const struct ap_chart *ch = &f->panel[k];
			size_t m;

			for (m = 0; m < ch->nmarkers; m++)
				ck_assert_msg(!ch->marker[m].label || !strstr(ch->marker[m].label, "Karman"), "%s: 'Karman'",
				              f->id);
		}
	}
	ck_assert(strstr(find(r, "trajectory")->caption, "K\u00e1rm\u00e1n line"));
	ck_assert_str_eq(acc->panel[0].y.label, "Acceleration (g\u2080)");
	ck_assert(strstr(acc->caption, "g\u2080 = 9.820 m/s\u00b2"));
	ck_assert(strstr(sw->panel[0].x.label, "m\u2080"));
}
END_TEST

/* One design width: every figure shows at one type size on the page. */
START_TEST(test_one_width)
{
	size_t i;

	for (i = 1; i < runs[0].nfig; i++)
		ck_assert_msg(runs[0].fig[i].width == runs[0].fig[0].width, "%s is %g points wide, %s %g", runs[0].fig[i].id,
		              runs[0].fig[i].width, runs[0].fig[0].id, runs[0].fig[0].width);
}
END_TEST

/* No number in any words is "nan" or "inf": an event that did not happen is left out or
 * "not reached" (the escaping vehicle has no apogee, descent or impact). */
START_TEST(test_no_nan_in_words)
{
	const struct run *r = &runs[_i];
	size_t i;

	for (i = 0; i < r->nfig; i++) {
		const struct ap_figure *f = &r->fig[i];

		ck_assert_msg(!contains_ci(f->title, "nan") && !contains_ci(f->caption, "nan") &&
		              !contains_ci(f->alt, "nan") && !contains_ci(f->caption, "inf "),
		              "%s (run %d): %s | %s", f->id, _i, f->caption, f->alt);
	}
	if (_i == 3)
		ck_assert_msg(strstr(find(r, "trajectory")->caption, "still flying"), "%s", find(r, "trajectory")->caption);
}
END_TEST

/* --- axes ----------------------------------------------------------------------------- */

/* Paper Fig. 8: its finding (mass on stage 3 costs about 3.5 times what it costs on
 * stage 1; the paper's ranges give (1089 - 1145) / (8.143 - 8.095) over
 * (1004 - 1146) / (8.514 - 8.092) = 3.47) must be readable: one y range for every
 * stage, the lines over the points, the motors named, the slopes stated. */
START_TEST(test_stage_sweeps)
{
	static const char *const motor[] = { "Orion 50S XL", "Orion 50 XL", "Orion 38" }; /* MODEL.md */
	const struct run *r = &runs[0];
	const struct ap_figure *f = find(r, "stage-sweeps");
	double s1 = ap_figures_sweep_slope(&r->c.stage[0]), s3 = ap_figures_sweep_slope(&r->c.stage[2]);
	size_t i, k, last_scatter = 0, first_line = 99, named = 0;
	struct ap_chart_layout l0 = draw_panel(f, 0);
	char want[64];

	for (i = 1; i < f->npanels; i++) {
		struct ap_chart_layout l = draw_panel(f, i);

		ck_assert_msg(l.yt.lo == l0.yt.lo && l.yt.hi == l0.yt.hi, "panel %zu has its own y range", i);
	}
	for (k = 0; k < f->npanels; k++) {
		const struct ap_chart *ch = &f->panel[k];

		ck_assert_msg(contains_ci(ch->x.label, "overall mass fraction"), "x axis: %s", ch->x.label);
		for (i = 0; i < ch->nseries; i++) {
			if (ch->series[i].kind == AP_SERIES_SCATTER)
				last_scatter = i;
			else if (first_line == 99)
				first_line = i;
			if (ch->series[i].label && ch->series[i].kind == AP_SERIES_SCATTER)
				named += strstr(ch->series[i].label, motor[named < 3 ? named : 2]) != NULL;
		}
		ck_assert_msg(first_line > last_scatter, "a fitted line is drawn before a stage's points");
	}
	ck_assert_msg(named == 3 || strstr(f->panel[0].title, motor[0]), "the motors are not named (%zu)", named);
	ck_assert_msg(s3 / s1 > 3.47 * 0.9 && s3 / s1 < 3.47 * 1.1, "stage 3 / stage 1 = %g, the paper's 3.47", s3 / s1);
	snprintf(want, sizeof want, "%.2f times", s3 / s1);
	ck_assert_msg(strstr(f->caption, want), "the caption lacks the ratio '%s': %s", want, f->caption);
	snprintf(want, sizeof want, "%.1f km on stage 1", -s1);
	ck_assert_msg(strstr(f->caption, want), "the caption lacks the slope '%s': %s", want, f->caption);
}
END_TEST

/* Paper Fig. 4 (c): the burns have their own window, ending after the last burnout and
 * before the apogee, whose y range stays below the impact's braking spike. The paper's
 * physics: at stage 1 burnout thrust / mass - g is about 5.9 g0 (the design load),
 * the braking near the ground about 34 g0. */
START_TEST(test_acceleration_window)
{
	const struct run *r = &runs[_i];
	const struct ap_figure *f = find(r, "acceleration");
	const struct ap_trace *tr = &r->c.trace;
	double tb = r->c.flight.burnout[2].t, up = -INFINITY, spike = -INFINITY;
	struct ap_chart_layout l;
	size_t i;

	for (i = 0; i < tr->n; i++) {
		if (tr->p[i].t <= tb)
			up = fmax(up, tr->p[i].a_g0);
		spike = fmax(spike, tr->p[i].a_g0);
	}
	ck_assert(up > 5.0 && up < 6.5);
	ck_assert(spike > 25.0);
	ck_assert_uint_ge(f->npanels, 2);
	l = draw_panel(f, 0);
	ck_assert_msg(l.xt.hi >= tb && l.xt.hi < r->c.flight.t_apogee, "the window ends at %g s", l.xt.hi);
	ck_assert_msg(l.yt.hi >= up && l.yt.hi < spike / 2, "the window's y axis reaches %g g0 (ascent %g, spike %g)",
	              l.yt.hi, up, spike);
	l = draw_panel(find(r, "mass"), 0);
	ck_assert_msg(l.xt.hi >= tb && l.xt.hi < r->c.flight.t_apogee, "the mass axis runs to %g s", l.xt.hi);
}
END_TEST

/* The largest / smallest usable y (which 1) or x (which 0) over a chart's series. */
static void series_span(const struct ap_chart *ch, int which, double *lo, double *hi)
{
	size_t i, k;

	*lo = INFINITY;
	*hi = -INFINITY;
	for (i = 0; i < ch->nseries; i++)
		for (k = 0; k < ch->series[i].n; k++) {
			double v = which ? ch->series[i].y[k] : ch->series[i].x[k];

			if (isfinite(v) && (!(which ? ch->y.log : ch->x.log) || v > 0)) {
				*lo = fmin(*lo, v);
				*hi = fmax(*hi, v);
			}
		}
}

/* No whole empty tick interval past the data: the data's end lies in the axis's last
 * interval (in decades on a logarithmic axis). */
static void assert_tight(const char *what, const struct ap_ticks *t, double lo, double hi)
{
	if (t->log) {
		ck_assert_msg(log10(t->hi) - t->step < log10(hi) && log10(t->lo) + t->step > log10(lo),
		              "%s: axis %g..%g for data %g..%g", what, t->lo, t->hi, lo, hi);
	} else {
		ck_assert_msg(t->hi - t->step < hi && hi <= t->hi + 1e-9 * t->step, "%s: axis to %g (step %g) for data to %g",
		              what, t->hi, t->step, hi);
	}
}

/* Paper Fig. 7: the altitude axes end where the data do (the paper's table to 1000 km,
 * the simulator's reading of it up to the apogee), the density axis spans its data, and
 * one panel shows the lowest 100 km (the Kármán line) on its own. */
START_TEST(test_atmosphere_ranges)
{
	const struct run *r = &runs[0];
	const struct ap_figure *f = find(r, "atmosphere");
	double lo, hi;
	size_t i;
	int low = 0;

	for (i = 0; i < f->npanels; i++) {
		struct ap_chart_layout l = draw_panel(f, i);

		series_span(&f->panel[i], 1, &lo, &hi);
		ck_assert(hi >= 100.0);
		assert_tight("altitude", &l.yt, lo, hi);
		low |= l.yt.hi == 100.0;
		if (f->panel[i].x.log) {
			series_span(&f->panel[i], 0, &lo, &hi);
			tu_assert_rel(hi, 1.2250, 1e-9);   /* the table's sea-level density */
			tu_assert_rel(lo, 3.561e-15, 1e-9); /* and its 1000 km row */
			assert_tight("density", &l.xt, lo, hi);
		}
	}
	ck_assert_msg(low, "no panel for the lowest 100 km");
}
END_TEST

/* Paper Fig. 4 (d): the ascent and the descent are two series in two colours, split at
 * the apogee, in a legend. */
START_TEST(test_mach_altitude_two_series)
{
	const struct run *r = &runs[_i];
	const struct ap_chart *ch = &find(r, "mach-altitude")->panel[0];
	const struct ap_series *a = NULL, *d = NULL;
	size_t i;

	for (i = 0; i < ch->nseries; i++) {
		if (ch->series[i].label && strcmp(ch->series[i].label, "ascent") == 0)
			a = &ch->series[i];
		if (ch->series[i].label && strcmp(ch->series[i].label, "descent") == 0)
			d = &ch->series[i];
	}
	ck_assert_msg(a && d, "no ascent and descent series");
	ck_assert(a->colour != d->colour);
	ck_assert(ch->legend != AP_LEGEND_NONE);
	tu_assert_rel(a->y[a->n - 1], r->c.flight.apogee / 1000, 1e-3); /* the ascent ends at the apogee */
	tu_assert_abs(d->y[d->n - 1], 0.0, 0.01);                          /* the descent at the ground */
	for (i = 0; i + 1 < a->n; i++)
		ck_assert_msg(a->y[i + 1] >= a->y[i] - 1e-9, "the ascent goes down at sample %zu", i);
}
END_TEST


/* --- a flight that is not vertical (3-DOF) ------------------------------------------------ */

static const char *const flight3_ids[] = { "path", "ground-track", "path-speed" };

static int has_figure(const struct run *r, const char *id)
{
	size_t i;

	for (i = 0; i < r->nfig; i++)
		if (strcmp(r->fig[i].id, id) == 0)
			return 1;
	return 0;
}

/* The 3-DOF figures come only with a 3-DOF flight, right after the trajectory; the
 * vertical runs keep the paper's figures and nothing else. */
START_TEST(test_flight3_figures_only_when_not_vertical)
{
	size_t k, i;

	for (k = 0; k < NRUNS; k++)
		for (i = 0; i < sizeof flight3_ids / sizeof flight3_ids[0]; i++)
			ck_assert_msg(has_figure(&runs[k], flight3_ids[i]) == (k == AIR), "run %zu: figure '%s' %s", k,
			              flight3_ids[i], k == AIR ? "missing" : "present in a vertical flight");
	ck_assert_uint_eq(runs[AIR].nfig, runs[0].nfig + 3); /* neither has a grid: nine and twelve */
	for (i = 0; i + 1 < runs[AIR].nfig; i++)
		if (strcmp(runs[AIR].fig[i].id, "trajectory") == 0)
			break;
	ck_assert_str_eq(runs[AIR].fig[i + 1].id, "path");
	ck_assert_str_eq(runs[AIR].fig[i + 2].id, "ground-track");
	ck_assert_str_eq(runs[AIR].fig[i + 3].id, "path-speed");
}
END_TEST

static const struct ap_marker *marker_named(const struct ap_chart *ch, const char *prefix)
{
	size_t m;

	for (m = 0; m < ch->nmarkers; m++)
		if (ch->marker[m].label && strncmp(ch->marker[m].label, prefix, strlen(prefix)) == 0)
			return &ch->marker[m];
	return NULL;
}

/* The ground track starts at the [launch] point of the vehicle file (28.5 N, 79.5 W),
 * marks every burnout (the last may share the orbit insertion's marker) and the orbit
 * insertion; the path starts 11.9 km up (the file's altitude_m) at 0 km downrange. */
START_TEST(test_flight3_points)
{
	const struct run *r = &runs[AIR];
	const struct ap_figure *g = find(r, "ground-track"), *p = find(r, "path");
	const struct ap_marker *m = marker_named(&g->panel[0], "launch");
	size_t k, burnouts = 0;

	ck_assert_msg(m && m->kind == AP_MARK_POINT, "no launch marker");
	tu_assert_abs(m->x, -79.5, 1e-9);
	tu_assert_abs(m->y, 28.5, 1e-9);
	tu_assert_abs(g->panel[0].series[0].x[0], -79.5, 1e-6);
	tu_assert_abs(g->panel[0].series[0].y[0], 28.5, 1e-6);
	for (k = 0; k < g->panel[0].nmarkers; k++)
		burnouts += g->panel[0].marker[k].label && strstr(g->panel[0].marker[k].label, "burnout") != NULL;
	ck_assert_uint_eq(burnouts, 3);
	ck_assert_msg(isfinite(r->c.flight.t_orbit), "the air launch reaches orbit");
	ck_assert_msg(marker_named(&g->panel[0], "stage 3 burnout, in orbit") ||
	              marker_named(&g->panel[0], "orbit insertion"), "the orbit insertion is not marked");
	ck_assert_msg(marker_named(&p->panel[0], "orbit insertion"), "the path does not mark the orbit insertion");
	tu_assert_abs(p->panel[0].series[0].x[0], 0, 1e-6);
	tu_assert_abs(p->panel[0].series[0].y[0], 11.9, 1e-6);
	ck_assert_str_eq(p->panel[0].x.label, "Downrange (km)");
	ck_assert_str_eq(g->panel[0].x.label, "Longitude (\u00b0 east)");
	ck_assert_str_eq(g->panel[0].y.label, "Latitude (\u00b0 north)");
}
END_TEST

/* Every label of the new figures finds a free place, wide and narrow: none covers data. */
START_TEST(test_flight3_labels_clear)
{
	const struct run *r = &runs[AIR];
	size_t i, k, b;

	for (i = 0; i < sizeof flight3_ids / sizeof flight3_ids[0]; i++) {
		const struct ap_figure *f = find(r, flight3_ids[i]);
		struct ap_chart_layout l[AP_FIGURE_MAX_PANELS];
		int narrow;

		for (narrow = 0; narrow < 2; narrow++) {
			cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 800, 1400);
			cairo_t *cr = cairo_create(s);

			if (narrow)
				ap_figure_draw_narrow(cr, f, NULL, l);
			else
				ap_figure_draw_styled(cr, f, NULL, l);
			cairo_destroy(cr);
			cairo_surface_destroy(s);
			for (k = 0; k < f->npanels; k++) {
				size_t labelled = 0, placed = 0, m;

				ck_assert_msg(!l[k].empty, "%s panel %zu: no data", f->id, k);
				ck_assert_msg(l[k].ncrowded == 0, "%s panel %zu (%s): %zu labels over data", f->id, k,
				              narrow ? "narrow" : "wide", l[k].ncrowded);
				for (m = 0; m < f->panel[k].nmarkers; m++)
					labelled += f->panel[k].marker[m].label && f->panel[k].marker[m].label[0];
				for (b = 0; b < l[k].nboxes; b++)
					placed += l[k].box[b].kind == AP_BOX_LABEL;
				ck_assert_msg(placed == labelled, "%s panel %zu (%s): %zu of %zu labels placed", f->id, k,
				              narrow ? "narrow" : "wide", placed, labelled);
			}
		}
	}
}
END_TEST

/* In a 3-DOF trace 'v' is the climb rate: the speed figure says so, and the vertical
 * runs keep the paper's words; the acceleration is the sensed one, and its caption's
 * peak is the drawn one. */
START_TEST(test_flight3_words)
{
	const struct run *r = &runs[AIR];
	const struct ap_figure *sp = find(r, "speed"), *acc = find(r, "acceleration"), *ps = find(r, "path-speed");
	const struct ap_series *a = &acc->panel[0].series[0];
	double peak = -INFINITY;
	char want[64];
	size_t i;

	ck_assert_str_eq(sp->panel[0].y.label, "Vertical speed (m/s)");
	ck_assert_str_eq(find(&runs[0], "speed")->panel[0].y.label, "Vertical velocity (m/s)");
	ck_assert_msg(!strstr(sp->caption, "slows by"), "%s", sp->caption);
	ck_assert_str_eq(acc->panel[0].y.label, "Sensed acceleration (g\u2080)");
	for (i = 0; i < a->n; i++)
		peak = fmax(peak, a->y[i]);
	snprintf(want, sizeof want, "to %.3f g\u2080", peak);
	ck_assert_msg(strstr(acc->caption, want), "acceleration caption lacks the drawn peak '%s': %s", want,
	              acc->caption);
	ck_assert_str_eq(ps->panel[0].y.label, "Flight-path angle (\u00b0)");
	ck_assert_str_eq(ps->panel[1].y.label, "Speed (m/s)");
	ck_assert_uint_eq(ps->panel[1].nseries, 2);
	ck_assert_msg(strstr(find(r, "thrust")->panel[0].x.label, "launch"), "%s", find(r, "thrust")->panel[0].x.label);
	/* the orbit stops at its apogee: no descent in the legend */
	ck_assert_uint_eq(find(r, "mach-altitude")->panel[0].nseries, 1);
	for (i = 0; i < r->nfig; i++)
		ck_assert_msg(!strstr(r->fig[i].caption, "-0.00") && !strstr(r->fig[i].alt, "falls back"),
		              "%s: %s", r->fig[i].id, r->fig[i].caption);
}
END_TEST

/* A stage of the paper's burns at ignition (the thrust figure's step up) where the
 * flight lights it: 5 s after the drop (ignition_delay_s in the vehicle file). */
START_TEST(test_flight3_thrust_from_launch)
{
	const struct ap_figure *f = find(&runs[AIR], "thrust");
	const struct ap_series *s = &f->panel[0].series[0];
	size_t i;

	for (i = 0; i < s->n && !(s->y[i] > 0); i++)
		;
	ck_assert_uint_lt(i, s->n);
	tu_assert_abs(s->x[i], 5.0, 1e-9);
}
END_TEST

/* The orbit table: in time order; each row's numbers obey the ellipse's geometry,
 * a = R + (hp + ha) / 2 and e = (ha - hp) / (2 a), to their printed rounding; an
 * eastward launch from 28.5 N flies an orbit inclined 28.5 degrees (the latitude is the
 * least inclination a launch there can reach, and due east gives it); the orbit is
 * reached where the perigee rises through 100 km. The vertical flight has no table and
 * keeps the paper's words, "flown straight up". */
START_TEST(test_orbit_table)
{
	const struct run *r = &runs[AIR];
	struct ap_report_summary *s = calloc(1, sizeof *s);
	const double re = r->c.vehicle.planet.radius_m / 1000;
	const struct ap_report_table *t;
	double last = -INFINITY;
	size_t i, reached = 0;

	ck_assert_ptr_nonnull(s);
	ap_report_summary_build(&runs[0].c, &runs[0].def, NULL, s);
	ck_assert_int_eq(s->three_dof, 0);
	ck_assert_str_eq(s->flown, "flown straight up");
	ck_assert_uint_eq(s->orbit.nrows, 0);
	ap_report_summary_build(&r->c, &r->def, NULL, s);
	t = &s->orbit;
	ck_assert_int_eq(s->three_dof, 1);
	ck_assert_msg(strstr(s->flown, "28.50\u00b0 N, 79.50\u00b0 W") && strstr(s->flown, "Mach 0.80"), "%s", s->flown);
	ck_assert_uint_eq(t->ncols, 7);
	ck_assert_uint_eq(t->nrows, 3 + 1 + 1); /* three burnouts, orbit reached, the end */
	ck_assert_str_eq(t->cell[t->nrows - 1][0], "End of the run");
	for (i = 0; i < t->nrows; i++) {
		double time = strtod(t->cell[i][1], NULL), hp = strtod(t->cell[i][2], NULL);
		double ha = strtod(t->cell[i][3], NULL), e = strtod(t->cell[i][4], NULL);
		double a = strtod(t->cell[i][5], NULL), inc = strtod(t->cell[i][6], NULL);

		ck_assert_msg(time >= last, "row %zu out of time order", i);
		last = time;
		tu_assert_abs(a, re + (hp + ha) / 2, 0.15);
		tu_assert_abs(e, (ha - hp) / (2 * a), 2e-5);
		tu_assert_abs(inc, 28.5, 0.1);
		if (strcmp(t->cell[i][0], "Orbit reached") == 0) {
			reached++;
			ck_assert_msg(hp >= 100 && hp < 110, "orbit reached with a perigee of %g km", hp);
		}
	}
	ck_assert_uint_eq(reached, 1);
	ck_assert_msg(strstr(s->orbit_note, "Orbit reached at") && strstr(s->orbit_note, "Impact: none"), "%s",
	              s->orbit_note);
	free(s);
}
END_TEST

static Suite *figures_suite(void)
{
	Suite *s = suite_create("figures");
	TCase *words = tcase_create("Core"), *axes = words; /* one case: the runs are flown once */

	tcase_add_unchecked_fixture(words, setup, teardown);
	tcase_set_timeout(words, 600);
	tcase_add_loop_test(words, test_captions_name_the_method, 0, 3);
	tcase_add_loop_test(words, test_caption_quotes_the_runs_apogee, 0, 3);
	tcase_add_test(words, test_one_name_and_the_papers_number);
	tcase_add_test(words, test_symbols);
	tcase_add_test(words, test_one_width);
	tcase_add_loop_test(words, test_no_nan_in_words, 0, NRUNS);
	tcase_add_test(axes, test_stage_sweeps);
	tcase_add_loop_test(axes, test_acceleration_window, 0, 3);
	tcase_add_test(axes, test_atmosphere_ranges);
	tcase_add_loop_test(axes, test_mach_altitude_two_series, 0, 3);
	tcase_add_test(axes, test_flight3_figures_only_when_not_vertical);
	tcase_add_test(axes, test_flight3_points);
	tcase_add_test(axes, test_flight3_labels_clear);
	tcase_add_test(axes, test_flight3_words);
	tcase_add_test(axes, test_flight3_thrust_from_launch);
	tcase_add_test(axes, test_orbit_table);
	suite_add_tcase(s, words);
	return s;
}

int main(void)
{
	return tu_run(figures_suite());
}
