/* figures.c: the paper's figures from a campaign's results (see figures.h). */
#include <config.h>

#include "figures.h"
#include "ticks.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ap_figures_mr_text(const struct ap_vehicle *v, char *buf, size_t size)
{
	size_t i, used = 0;

	buf[0] = '\0';
	for (i = 0; i < v->nstages && used < size; i++) {
		snprintf(buf + used, size - used, "%s%.4f", i ? ", " : "", v->stage[i].mr);
		used = strlen(buf);
	}
}

void ap_figures_sweep_xy(const struct ap_sweep *s, double *x, double *y)
{
	size_t i;

	for (i = 0; i < s->n; i++) {
		x[i] = s->point[i].mr_overall;
		y[i] = s->point[i].apogee / 1000;
	}
}

double ap_figures_sweep_slope(const struct ap_sweep *s)
{
	double *x = malloc(s->n * sizeof *x), *y = malloc(s->n * sizeof *y), a, b = NAN;

	if (x && y) {
		ap_figures_sweep_xy(s, x, y);
		if (ap_fit_line(x, y, s->n, &a, &b, NULL) != 0)
			b = NAN;
	}
	free(x);
	free(y);
	return b;
}

/* "the Pegasus XL (wingless), MR = ..., payload 3000 kg, Euler dt = 0.01 s" */
static void inputs_text(const struct ap_campaign *c, char *buf, size_t size)
{
	char mr[256];

	ap_figures_mr_text(&c->vehicle, mr, sizeof mr);
	snprintf(buf, size, "%s, stage mass fractions %s (overall %.4f), payload %.0f kg, Euler with dt = %g s%s%s",
	         c->vehicle.name, mr, ap_vehicle_mr_overall(&c->vehicle), c->vehicle.payload, c->opts.dt,
	         c->opts.drag ? "" : ", no drag", c->opts.gravity == AP_GRAVITY_UNIFORM ? ", uniform gravity" : "");
}

/* The trace's columns, as the charts plot them. */
enum trace_col { COL_T, COL_H_KM, COL_V, COL_A, COL_MACH, COL_M, NCOLS };

static int trace_columns(struct ap_figure *f, const struct ap_trace *t, double *col[NCOLS])
{
	size_t i, k;

	for (k = 0; k < NCOLS; k++)
		if (!(col[k] = ap_figure_alloc(f, t->n)))
			return -1;
	for (i = 0; i < t->n; i++) {
		col[COL_T][i] = t->p[i].t;
		col[COL_H_KM][i] = t->p[i].h / 1000;
		col[COL_V][i] = t->p[i].v;
		col[COL_A][i] = t->p[i].a_g0;
		col[COL_MACH][i] = t->p[i].mach;
		col[COL_M][i] = t->p[i].m;
	}
	return 0;
}

/* Vertical lines at each burnout and, with 'events', the Karman crossings and the apogee. */
static void time_markers(struct ap_figure *f, struct ap_chart *ch, const struct ap_flight_result *r, int events)
{
	size_t i;

	for (i = 0; i < r->nstages; i++)
		if (!isnan(r->burnout[i].t))
			ap_chart_add_marker(ch, AP_MARK_VLINE, r->burnout[i].t, 0,
			                    ap_figure_label(f, "stage %zu burnout %.1f s", i + 1, r->burnout[i].t), AP_GREY);
	if (events && !isnan(r->t_karman_up))
		ap_chart_add_marker(ch, AP_MARK_VLINE, r->t_karman_up, 0,
		                    ap_figure_label(f, "100 km up %.0f s", r->t_karman_up), AP_SKY);
	if (events && !isnan(r->t_karman_down))
		ap_chart_add_marker(ch, AP_MARK_VLINE, r->t_karman_down, 0,
		                    ap_figure_label(f, "100 km down %.0f s", r->t_karman_down), AP_SKY);
	if (events && !isnan(r->apogee))
		ap_chart_add_marker(ch, AP_MARK_VLINE, r->t_apogee, 0,
		                    ap_figure_label(f, "apogee %.0f s", r->t_apogee), AP_VERMILLION);
}

static void burnout_list(const struct ap_flight_result *r, char *buf, size_t size)
{
	size_t i, used = 0;

	buf[0] = '\0';
	for (i = 0; i < r->nstages && !isnan(r->burnout[i].t); i++) {
		snprintf(buf + used, size - used, "%s%.1f", i ? ", " : "", r->burnout[i].t);
		used = strlen(buf);
	}
	snprintf(buf + used, size - used, " s");
}

static int fig_trajectory(struct ap_figure *f, const struct ap_campaign *c, int which, const char *inputs)
{
	static const struct {
		const char *id, *title, *ylabel, *what;
		enum trace_col col;
	} kinds[] = {
		{ "trajectory", "Trajectory", "Altitude (km)", "Altitude", COL_H_KM },
		{ "speed", "Flight speed", "Vertical velocity (m/s)", "Vertical velocity (positive up)", COL_V },
		{ "acceleration", "Vehicle dynamics", "Acceleration (g0)", "Acceleration in units of g0 = 9.820 m/s\u00b2",
		  COL_A },
		{ "mass", "Rocket mass", "Vehicle mass (kg)", "Vehicle mass", COL_M },
	};
	const struct ap_flight_result *r = &c->flight;
	double *col[NCOLS];
	char bl[128];
	struct ap_chart *ch;

	ap_figure_init(f, kinds[which].id, 1, 1, 720, 430);
	if (trace_columns(f, &c->trace, col) != 0)
		return -1;
	ch = &f->panel[0];
	ap_chart_init(ch, kinds[which].title, "Time (s)", kinds[which].ylabel);
	ch->x.min = 0;
	if (which == 0 || which == 3)
		ch->y.min = 0;
	ap_chart_add_series(ch, AP_SERIES_LINE, NULL, col[COL_T], col[kinds[which].col], c->trace.n, AP_BLUE);
	time_markers(f, ch, r, which != 0);
	if (which == 0) {
		ap_chart_add_marker(ch, AP_MARK_HLINE, 0, AP_KARMAN / 1000, "Karman line 100 km", AP_SKY);
		if (!isnan(r->apogee))
			ap_chart_add_marker(ch, AP_MARK_POINT, r->t_apogee, r->apogee / 1000,
			                    ap_figure_label(f, "apogee %.1f km at %.1f s", r->apogee / 1000, r->t_apogee),
			                    AP_VERMILLION);
	}
	burnout_list(r, bl, sizeof bl);
	snprintf(f->title, sizeof f->title, "%s against time", kinds[which].what);
	snprintf(f->caption, sizeof f->caption,
	         "%s against time for one flight: %s. Dashed lines mark the stage burnouts (%s)%s; the apogee is "
	         "%.3f km at %.2f s.", kinds[which].what, inputs, bl,
	         which == 0 ? " and the Karman line" : ", the Karman-line crossings and the apogee",
	         r->apogee / 1000, r->t_apogee);
	snprintf(f->alt, sizeof f->alt, "Line chart of %s against time from 0 to %.0f s, with the burnouts at %s marked.",
	         kinds[which].what, r->t_end, bl);
	return 0;
}

/* The trace sample nearest to time 't'. */
static size_t nearest_sample(const struct ap_trace *tr, double t)
{
	size_t i, best = 0;

	for (i = 0; i < tr->n; i++)
		if (fabs(tr->p[i].t - t) < fabs(tr->p[best].t - t))
			best = i;
	return best;
}

static int fig_mach_altitude(struct ap_figure *f, const struct ap_campaign *c, const char *inputs)
{
	const struct ap_flight_result *r = &c->flight;
	double *col[NCOLS];
	struct ap_chart *ch;
	size_t i;

	ap_figure_init(f, "mach-altitude", 1, 1, 720, 430);
	if (trace_columns(f, &c->trace, col) != 0)
		return -1;
	ch = &f->panel[0];
	ap_chart_init(ch, "Flight profile", "Mach number", "Altitude (km)");
	ch->x.min = 0;
	ch->y.min = 0;
	ap_chart_add_series(ch, AP_SERIES_LINE, NULL, col[COL_MACH], col[COL_H_KM], c->trace.n, AP_BLUE);
	ap_chart_add_marker(ch, AP_MARK_HLINE, 0, AP_KARMAN / 1000, "Karman line 100 km", AP_SKY);
	for (i = 0; i < r->nstages; i++)
		if (!isnan(r->burnout[i].t))
			ap_chart_add_marker(ch, AP_MARK_POINT, c->trace.p[nearest_sample(&c->trace, r->burnout[i].t)].mach,
			                    r->burnout[i].h / 1000, ap_figure_label(f, "stage %zu burnout", i + 1), AP_GREY);
	if (!isnan(r->apogee))
		ap_chart_add_marker(ch, AP_MARK_POINT, c->trace.p[nearest_sample(&c->trace, r->t_apogee)].mach,
		                    r->apogee / 1000, ap_figure_label(f, "apogee %.1f km", r->apogee / 1000), AP_VERMILLION);
	snprintf(f->title, sizeof f->title, "Flight profile: altitude against Mach number");
	snprintf(f->caption, sizeof f->caption,
	         "Altitude against Mach number over the whole flight: %s. The vehicle climbs to Mach %.3f, coasts to "
	         "its apogee of %.3f km and falls back to Mach %.3f before the ground.",
	         inputs, r->mach_max_up, r->apogee / 1000, r->mach_max_down);
	snprintf(f->alt, sizeof f->alt,
	         "Line chart of altitude against Mach number, peaking at Mach %.2f on the way up and %.2f on the way down.",
	         r->mach_max_up, r->mach_max_down);
	return 0;
}

/* A slope guide for order 'p' on log-log axes: error ~ evals^-p through the point
 * (x0, y0), drawn only where it stays inside the data's ranges [xlo, xhi] x [ylo, yhi],
 * so the guides never widen the axes. Fills fx, fy (2 points); 0 if no part is inside. */
static int slope_guide(double p, double x0, double y0, double xlo, double xhi, double ylo, double yhi, double *fx,
                       double *fy)
{
	double a = fmax(xlo, x0 * pow(yhi / y0, -1 / p)), b = fmin(xhi, x0 * pow(ylo / y0, -1 / p));

	if (!(b > a))
		return 0;
	fx[0] = a;
	fx[1] = b;
	fy[0] = y0 * pow(a / x0, -p);
	fy[1] = y0 * pow(b / x0, -p);
	return 1;
}

/* Panel (b): |apogee error| against rhs evaluations, log-log, with slope guides for the
 * orders of the three methods (1 Euler, 4 RK4, 5 DOPRI5), each through the coarsest run. */
static int convergence_errors(struct ap_figure *f, const struct ap_campaign *c, struct ap_chart *ch)
{
	static const struct {
		double p;
		enum ap_colour colour;
		const char *label;
	} guides[] = { { 1, AP_GREY, "slope \u22121 (order 1)" }, { 4, AP_GREEN, "slope \u22124 (order 4)" },
		       { 5, AP_PURPLE, "slope \u22125 (order 5)" } };
	double *ev, *err, xlo = INFINITY, xhi = 0, ylo = INFINITY, yhi = 0;
	size_t i, n = c->nconv, first = n;

	if (!(ev = ap_figure_alloc(f, n)) || !(err = ap_figure_alloc(f, n)))
		return -1;
	for (i = 0; i < n; i++) {
		ev[i] = (double)c->conv[i].rhs_evals;
		err[i] = fabs(c->conv[i].apogee - c->conv_ref.apogee);
		if (!(err[i] > 0) || !(ev[i] > 0)) {
			err[i] = NAN; /* equal to the converged value: nothing to draw on a log axis */
			continue;
		}
		if (first == n || ev[i] < ev[first])
			first = i;
		xlo = fmin(xlo, ev[i]), xhi = fmax(xhi, ev[i]), ylo = fmin(ylo, err[i]), yhi = fmax(yhi, err[i]);
	}
	ch->x.log = ch->y.log = 1;
	ap_chart_add_series(ch, AP_SERIES_LINE_POINTS, "runs", ev, err, n, AP_VERMILLION);
	for (i = 0; first < n && i < sizeof guides / sizeof guides[0]; i++) {
		double *gx, *gy;

		if (!(gx = ap_figure_alloc(f, 2)) || !(gy = ap_figure_alloc(f, 2)))
			return -1;
		if (slope_guide(guides[i].p, ev[first], err[first], xlo, xhi, ylo, yhi, gx, gy))
			ap_chart_add_series(ch, AP_SERIES_LINE, guides[i].label, gx, gy, 2, guides[i].colour)->dashed = 1;
	}
	ch->legend = AP_LEGEND_TOP_RIGHT; /* the errors fall towards the lower right */
	return 0;
}

static int fig_convergence(struct ap_figure *f, const struct ap_campaign *c, const char *inputs)
{
	int tol = c->opts.method == AP_METHOD_DOPRI5;
	const char *method = tol ? "DOPRI5" : c->opts.method == AP_METHOD_RK4 ? "RK4" : "Euler";
	const char *var = tol ? "Relative tolerance rtol" : "Time step dt (s)";
	double *x, *apo;
	size_t i, n = c->nconv;

	ap_figure_init(f, "convergence", 2, 2, 960, 400);
	if (!(x = ap_figure_alloc(f, n)) || !(apo = ap_figure_alloc(f, n)))
		return -1;
	for (i = 0; i < n; i++) {
		x[i] = tol ? c->conv[i].rtol : c->conv[i].dt;
		apo[i] = c->conv[i].apogee / 1000;
	}
	ap_chart_init(&f->panel[0], ap_figure_label(f, "(a) Apogee against the %s", tol ? "tolerance" : "time step"), var,
	              "Maximum altitude (km)");
	f->panel[0].x.log = 1;
	ap_chart_add_series(&f->panel[0], AP_SERIES_LINE_POINTS, NULL, x, apo, n, AP_BLUE);
	ap_chart_add_marker(&f->panel[0], AP_MARK_HLINE, 0, c->conv_ref.apogee / 1000,
	                    ap_figure_label(f, "converged %.3f km", c->conv_ref.apogee / 1000), AP_GREEN);
	ap_chart_init(&f->panel[1], "(b) Error against cost", "Right-hand-side evaluations",
	              "|Apogee \u2212 converged| (m)");
	if (convergence_errors(f, c, &f->panel[1]) != 0)
		return -1;
	snprintf(f->title, sizeof f->title, "%s convergence", tol ? "Tolerance" : "Time-step");
	snprintf(f->caption, sizeof f->caption,
	         "(a) Apogee against the %s %s on a logarithmic axis (the paper's Fig. 3), %zu runs from %g%s to %g%s; "
	         "(b) the apogee's distance from the converged value against the right-hand-side evaluations the run "
	         "cost, on log-log axes, with dashed slope guides: an order-p method's error falls as evals^-p. The "
	         "converged value, %.6f km (green line), is a separate DOPRI5 run at rtol %g, atol %g. %s.",
	         method, tol ? "relative tolerance (atol = rtol \u00d7 1e-3)" : "time step", n, n ? x[0] : 0.0,
	         tol ? "" : " s", n ? x[n - 1] : 0.0, tol ? "" : " s", c->conv_ref.apogee / 1000, c->conv_ref_opts.rtol,
	         c->conv_ref_opts.atol, inputs);
	snprintf(f->alt, sizeof f->alt,
	         "Two charts: apogee against the %s, approaching %.3f km; and the apogee error against the evaluations "
	         "on log-log axes, falling from %.3g m to %.3g m along the %s guide.", tol ? "tolerance" : "time step",
	         c->conv_ref.apogee / 1000, n ? fabs(c->conv[0].apogee - c->conv_ref.apogee) : 0.0,
	         n ? fabs(c->conv[n - 1].apogee - c->conv_ref.apogee) : 0.0,
	         tol ? "order-5" : c->opts.method == AP_METHOD_RK4 ? "order-4" : "order-1");
	return 0;
}

static int fig_sweep(struct ap_figure *f, const struct ap_campaign *c)
{
	const struct ap_sweep *s = &c->grid;
	double *x, *y;

	ap_figure_init(f, "sweep", 1, 1, 720, 430);
	if (!(x = ap_figure_alloc(f, s->n)) || !(y = ap_figure_alloc(f, s->n)))
		return -1;
	ap_figures_sweep_xy(s, x, y);
	ap_chart_init(&f->panel[0], "Overall rocket performance", "Overall mass fraction m0 / m_payload",
	              "Maximum altitude (km)");
	ap_chart_add_series(&f->panel[0], AP_SERIES_SCATTER, NULL, x, y, s->n, AP_BLUE);
	ap_chart_add_marker(&f->panel[0], AP_MARK_POINT, x[s->best], y[s->best],
	                    ap_figure_label(f, "best %.1f km at MR %.3f", y[s->best], x[s->best]), AP_VERMILLION);
	snprintf(f->title, sizeof f->title, "Maximum altitude against overall mass fraction");
	snprintf(f->caption, sizeof f->caption,
	         "Apogee of each of the %zu flights of the mass-fraction grid (the paper's Fig. 5) against the vehicle's "
	         "overall mass fraction: %s, payload %.0f kg, Euler with dt = %g s. Apogees range from %.3f km (MR %.4f) "
	         "to %.3f km (MR %.4f, marked).", s->n, c->vehicle.name, c->vehicle.payload, c->opts.dt,
	         y[s->worst], x[s->worst], y[s->best], x[s->best]);
	snprintf(f->alt, sizeof f->alt, "Scatter chart of %zu apogees from %.0f to %.0f km against overall mass fraction.",
	         s->n, y[s->worst], y[s->best]);
	return 0;
}

static int fig_stage_sweeps(struct ap_figure *f, const struct ap_campaign *c)
{
	size_t k, n = c->vehicle.nstages > AP_FIGURE_MAX_PANELS ? AP_FIGURE_MAX_PANELS : c->vehicle.nstages;
	size_t used = 0;

	ap_figure_init(f, "stage-sweeps", n, (int)n, 340.0 * (double)n, 400);
	snprintf(f->caption, sizeof f->caption,
	         "Apogee against overall mass fraction when one stage's mass fraction varies alone over %s steps "
	         "and the others stay at the reference vehicle's (the paper's Fig. 8), with least-squares lines:",
	         c->stage[0].n ? "its range's" : "no");
	for (k = 0; k < n; k++) {
		const struct ap_sweep *s = &c->stage[k];
		double *x, *y, *fx, *fy, a, b;
		struct ap_chart *ch = &f->panel[k];

		if (!(x = ap_figure_alloc(f, s->n)) || !(y = ap_figure_alloc(f, s->n)) || !(fx = ap_figure_alloc(f, 2)) ||
		    !(fy = ap_figure_alloc(f, 2)))
			return -1;
		ap_figures_sweep_xy(s, x, y);
		ap_chart_init(ch, ap_figure_label(f, "(%c) stage %zu", (int)('a' + k), k + 1), "Overall mass fraction",
		              "Maximum altitude (km)");
		ap_chart_add_series(ch, AP_SERIES_SCATTER, NULL, x, y, s->n, AP_BLUE);
		if (s->n > 1 && ap_fit_line(x, y, s->n, &a, &b, NULL) == 0) {
			fx[0] = x[s->best];
			fx[1] = x[s->worst];
			fy[0] = a + b * fx[0];
			fy[1] = a + b * fx[1];
			ap_chart_add_series(ch, AP_SERIES_LINE, NULL, fx, fy, 2, AP_VERMILLION)->dashed = 1;
			ch->note = ap_figure_label(f, "slope %.0f km per unit MR", b);
			used = strlen(f->caption);
			snprintf(f->caption + used, sizeof f->caption - used, "%s stage %zu %.3f to %.3f km, slope %.1f km per "
			         "unit of overall mass fraction", k ? ";" : "", k + 1, y[s->worst], y[s->best], b);
		}
	}
	used = strlen(f->caption);
	snprintf(f->caption + used, sizeof f->caption - used, ". %s, payload %.0f kg, Euler with dt = %g s.",
	         c->vehicle.name, c->vehicle.payload, c->opts.dt);
	snprintf(f->title, sizeof f->title, "Stage mass contributions to the apogee");
	snprintf(f->alt, sizeof f->alt, "%zu scatter charts of apogee against overall mass fraction, one per stage, "
	         "each with a fitted straight line.", n);
	return 0;
}

static int fig_atmosphere(struct ap_figure *f, const struct ap_campaign *c)
{
	const struct ap_atmos *atm = c->atm;
	/* the knots: the table's rows, or the standard's published densities above 86 km */
	const struct ap_table *kt_tab = atm->kind == AP_ATMOS_US1976 ? &atm->upper : &atm->t;
	const size_t dense = 600, nk = kt_tab->n;
	double *kh, *kr, *ktemp, *dh, *dr, *dtm, top = kt_tab->x[nk - 1];
	size_t i, hint = 0;
	const char *knots = atm->kind == AP_ATMOS_US1976 ? "published densities" : "table knots";
	const char *name = atm->kind == AP_ATMOS_US1976 ? "the U.S. Standard Atmosphere 1976"
	                   : strrchr(atm->path, '/') ? strrchr(atm->path, '/') + 1 : atm->path;

	ap_figure_init(f, "atmosphere", 2, 2, 960, 440);
	if (!(kh = ap_figure_alloc(f, nk)) || !(kr = ap_figure_alloc(f, nk)) || !(ktemp = ap_figure_alloc(f, nk)) ||
	    !(dh = ap_figure_alloc(f, dense)) || !(dr = ap_figure_alloc(f, dense)) || !(dtm = ap_figure_alloc(f, dense)))
		return -1;
	for (i = 0; i < nk; i++) {
		kh[i] = kt_tab->x[i] / 1000;
		ap_atmos_eval(atm, kt_tab->x[i], &hint, &kr[i], &ktemp[i]);
	}
	/* the atmosphere as the simulator reads it (for a table interpolated linearly, not a
	 * straight line on the logarithmic density axis) */
	for (i = 0; i < dense; i++) {
		double h = top * (double)i / (double)(dense - 1);

		dh[i] = h / 1000;
		ap_atmos_eval(atm, h, &hint, &dr[i], &dtm[i]);
	}
	ap_chart_init(&f->panel[0], "(a) Air density", "Density (kg/m\u00b3)", "Altitude (km)");
	ap_chart_init(&f->panel[1], "(b) Temperature", "Temperature (K)", "Altitude (km)");
	f->panel[0].x.log = 1;
	f->panel[0].y.min = f->panel[1].y.min = 0;
	ap_chart_add_series(&f->panel[0], AP_SERIES_LINE, "as interpolated", dr, dh, dense, AP_BLUE);
	ap_chart_add_series(&f->panel[0], AP_SERIES_SCATTER, knots, kr, kh, nk, AP_VERMILLION);
	ap_chart_add_series(&f->panel[1], AP_SERIES_LINE, "as interpolated", dtm, dh, dense, AP_BLUE);
	ap_chart_add_series(&f->panel[1], AP_SERIES_SCATTER, knots, ktemp, kh, nk, AP_VERMILLION);
	/* where the profiles leave room: high altitude at low density, low altitude at low temperature */
	f->panel[0].legend = AP_LEGEND_TOP_RIGHT;
	f->panel[1].legend = AP_LEGEND_TOP_LEFT;
	snprintf(f->title, sizeof f->title, "Atmospheric conditions by altitude");
	if (atm->kind == AP_ATMOS_US1976)
		snprintf(f->caption, sizeof f->caption,
		         "Air density on a logarithmic axis (a) and temperature (b) against altitude in %s: below 86 km "
		         "from the standard's definition, above it the standard's temperature profile and its %zu published "
		         "densities (marked) interpolated monotonically in log(density). The paper's Fig. 7.", name, nk);
	else
		snprintf(f->caption, sizeof f->caption,
		         "Air density on a logarithmic axis (a) and temperature (b) against altitude, as the simulator "
		         "interpolates them (%s between the %zu knots of %s, marked; above %.0f km the last row's "
		         "values). The paper's Fig. 7.", atm->log_density ? "linearly in log(density)" : "linearly", nk,
		         name, top / 1000);
	snprintf(f->alt, sizeof f->alt, "Two charts of air density and temperature against altitude from 0 to %.0f km "
	         "with %zu knots marked.", top / 1000, nk);
	return 0;
}

size_t ap_figures_build(const struct ap_campaign *c, struct ap_figure *out, struct ap_diag *diag)
{
	char inputs[512];
	size_t n = 0;
	int k, bad = 0;

	inputs_text(c, inputs, sizeof inputs);
	if (c->nconv)
		bad |= fig_convergence(&out[n++], c, inputs);
	for (k = 0; k < 3 && !bad; k++)
		bad |= fig_trajectory(&out[n++], c, k, inputs);
	if (!bad)
		bad |= fig_mach_altitude(&out[n++], c, inputs);
	if (!bad)
		bad |= fig_trajectory(&out[n++], c, 3, inputs);
	if (!bad && c->grid.n)
		bad |= fig_sweep(&out[n++], c);
	if (!bad && c->stage[0].n)
		bad |= fig_stage_sweeps(&out[n++], c);
	if (!bad)
		bad |= fig_atmosphere(&out[n++], c);
	if (bad) {
		while (n > 0)
			ap_figure_free(&out[--n]);
		ap_diag_set(diag, AP_ENOMEM, "out of memory building the figures");
	}
	return n;
}
