/* figures.c: the paper's figures from a campaign's results (see figures.h).
 *
 * Every figure is drawn at one design width (FIG_W points), so the page can show them
 * all at one type size. Numbers in titles, captions, labels and alt text are printed as
 * the page's tables print them (report.c): apogees and altitudes in km with 3 decimals,
 * times in s with 2, Mach numbers with 3, mass fractions with 4, slopes with 1. */
#include <config.h>

#include "figures.h"
#include "fig_thrust.h"
#include "ticks.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FIG_W AP_FIGURE_WIDTH /* points: every figure's width (figure.h) */
#define FIG_H1 440.0  /* points: the height of a one-panel figure */
#define FIG_HN 420.0  /* points: the height of a row of two or three panels */
#define MINUS "\u2212"

void ap_figures_mr_text(const struct ap_vehicle *v, char *buf, size_t size)
{
	size_t i, used = 0;

	buf[0] = '\0';
	for (i = 0; i < v->nstages && used < size; i++) {
		snprintf(buf + used, size - used, "%s%.4f", i ? ", " : "", v->stage[i].mr);
		used = strlen(buf);
	}
}

void ap_figures_method_text(const struct ap_flight_opts *o, char *buf, size_t size)
{
	if (o->method == AP_METHOD_DOPRI5)
		snprintf(buf, size, "DOPRI5, rtol %g, atol %g", o->rtol, o->atol);
	else
		snprintf(buf, size, "%s, dt = %g s", o->method == AP_METHOD_RK4 ? "RK4" : "Euler", o->dt);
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

/* "Pegasus XL (wingless), stage mass fractions ... (overall ...), payload 3000.0 kg": the
 * vehicle, stated once (in the first figure); the method has its own text. */
static void inputs_text(const struct ap_campaign *c, char *buf, size_t size)
{
	char mr[256];

	ap_figures_mr_text(&c->vehicle, mr, sizeof mr);
	snprintf(buf, size, "%s, stage mass fractions %s (overall %.4f), payload %.1f kg%s%s", c->vehicle.name, mr,
	         ap_vehicle_mr_overall(&c->vehicle), c->vehicle.payload, c->opts.drag ? "" : ", no drag",
	         c->opts.gravity == AP_GRAVITY_UNIFORM ? ", uniform gravity" : "");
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

/* The last burnout that happened, or NULL if none did. */
static const struct ap_burnout *last_burnout(const struct ap_flight_result *r)
{
	const struct ap_burnout *b = NULL;
	size_t i;

	for (i = 0; i < r->nstages; i++)
		if (!isnan(r->burnout[i].t))
			b = &r->burnout[i];
	return b;
}

/* The burns' window: from lift-off to the first tick at or after the last burnout plus
 * 8 % (so the axis ends on a tick and the start of the coast shows). '*n' receives the
 * number of trace samples inside it. Returns NAN (and the whole trace) when there is no
 * burnout or the window would not be shorter than the flight. */
static double burn_window(const struct ap_campaign *c, size_t *n)
{
	const struct ap_trace *tr = &c->trace;
	const struct ap_burnout *b = last_burnout(&c->flight);
	double tb = b ? b->t : NAN;
	struct ap_ticks t;
	size_t i;

	*n = tr->n;
	if (tr->n < 2 || !(tb > 0) || ap_ticks_linear(0, 1.08 * tb, 6, &t) != 0 || !(t.hi < tr->p[tr->n - 1].t))
		return NAN;
	for (i = 0; i < tr->n && tr->p[i].t <= t.hi * (1 + 1e-12); i++)
		;
	*n = i;
	return t.hi;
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

/* The sample of the first 'n' of column 'col' with the largest (sign +1) or smallest
 * (sign -1) value. */
static size_t extreme_sample(const double *col, size_t n, int sign)
{
	size_t i, best = 0;

	for (i = 1; i < n; i++)
		if (sign * col[i] > sign * col[best])
			best = i;
	return best;
}

enum { TM_BURNOUTS = 1, TM_EVENTS = 2 };

/* Vertical lines at each burnout (TM_BURNOUTS in 'which') and the Kármán-line crossings
 * and the apogee (TM_EVENTS); only those at or before 't_end' (INFINITY: all). */
static void time_markers(struct ap_figure *f, struct ap_chart *ch, const struct ap_flight_result *r, int which,
                         double t_end)
{
	size_t i;

	for (i = 0; (which & TM_BURNOUTS) && i < r->nstages; i++)
		if (!isnan(r->burnout[i].t) && r->burnout[i].t <= t_end)
			ap_chart_add_marker(ch, AP_MARK_VLINE, r->burnout[i].t, 0,
			                    ap_figure_label(f, "stage %zu burnout %.2f s", i + 1, r->burnout[i].t), AP_GREY);
	if (!(which & TM_EVENTS))
		return;
	if (!isnan(r->t_karman_up) && r->t_karman_up <= t_end)
		ap_chart_add_marker(ch, AP_MARK_VLINE, r->t_karman_up, 0,
		                    ap_figure_label(f, "100 km up %.2f s", r->t_karman_up), AP_SKY);
	if (!isnan(r->t_karman_down) && r->t_karman_down <= t_end)
		ap_chart_add_marker(ch, AP_MARK_VLINE, r->t_karman_down, 0,
		                    ap_figure_label(f, "100 km down %.2f s", r->t_karman_down), AP_SKY);
	if (!isnan(r->apogee) && r->t_apogee <= t_end)
		ap_chart_add_marker(ch, AP_MARK_VLINE, r->t_apogee, 0, ap_figure_label(f, "apogee %.2f s", r->t_apogee),
		                    AP_VERMILLION);
}

/* "69.10, 138.80, 206.50 s", or "none" */
static void burnout_list(const struct ap_flight_result *r, char *buf, size_t size)
{
	size_t i, used = 0;

	snprintf(buf, size, "none");
	for (i = 0; i < r->nstages && !isnan(r->burnout[i].t); i++) {
		snprintf(buf + used, size - used, "%s%.2f", i ? ", " : "", r->burnout[i].t);
		used = strlen(buf);
	}
	if (used)
		snprintf(buf + used, size - used, " s");
}

/* "at 1198.27 s", or "not reached" for an event that did not happen. */
static const char *at_time(char *buf, size_t size, double t)
{
	if (isnan(t))
		snprintf(buf, size, "not reached");
	else
		snprintf(buf, size, "at %.2f s", t);
	return buf;
}

/* How the flight ends, for a caption: "returns to the ground at 1198.27 s". */
static const char *end_text(char *buf, size_t size, const struct ap_flight_result *r)
{
	if (r->end == AP_END_IMPACT && !isnan(r->t_impact))
		snprintf(buf, size, "returns to the ground at %.2f s", r->t_impact);
	else if (r->end == AP_END_ORBIT)
		snprintf(buf, size, "is in orbit from %.2f s, on a %.1f \u00d7 %.1f km orbit (the run stops at its first "
		         "apogee, %.2f s)", r->t_orbit, r->orbit_final.perigee_alt_m / 1000,
		         r->orbit_final.apogee_alt_m / 1000, r->t_end);
	else
		snprintf(buf, size, "is still flying when the run stops at %.2f s (%s)", r->t_end,
		         ap_flight_end_name(r->end));
	return buf;
}

/* Paper Fig. 4 (a): altitude against time. 'inputs' is the vehicle's text when this is
 * the first figure, else NULL. */
/* Does some stage burn a shaped thrust curve (not the paper's constant thrust)? */
static int shaped_thrust(const struct ap_vehicle *v)
{
	size_t i;

	for (i = 0; i < v->nstages; i++)
		if (v->stage[i].motor.curve && !v->stage[i].motor.curve->constant)
			return 1;
	return 0;
}

static int fig_trajectory(struct ap_figure *f, const struct ap_campaign *c, const char *method, const char *inputs)
{
	const struct ap_flight_result *r = &c->flight;
	double *col[NCOLS];
	char bl[128], up[48], end[128], apo[96] = "", apo_alt[96] = "";
	struct ap_chart *ch;

	ap_figure_init(f, "trajectory", 1, 1, FIG_W, FIG_H1);
	if (trace_columns(f, &c->trace, col) != 0)
		return -1;
	ch = &f->panel[0];
	ap_chart_init(ch, "Trajectory", "Time (s)", "Altitude (km)");
	ch->x.min = 0;
	ch->y.min = 0;
	ap_chart_add_series(ch, AP_SERIES_LINE, NULL, col[COL_T], col[COL_H_KM], c->trace.n, AP_BLUE);
	time_markers(f, ch, r, TM_BURNOUTS, INFINITY);
	ap_chart_add_marker(ch, AP_MARK_HLINE, 0, AP_KARMAN / 1000, "K\u00e1rm\u00e1n line 100 km", AP_SKY);
	if (!isnan(r->apogee))
		ap_chart_add_marker(ch, AP_MARK_POINT, r->t_apogee, r->apogee / 1000,
		                    ap_figure_label(f, "apogee %.3f km at %.2f s", r->apogee / 1000, r->t_apogee),
		                    AP_VERMILLION);
	burnout_list(r, bl, sizeof bl);
	end_text(end, sizeof end, r);
	if (!isnan(r->apogee)) {
		snprintf(apo, sizeof apo, " reaches its apogee of %.3f km at %.2f s and", r->apogee / 1000, r->t_apogee);
		snprintf(apo_alt, sizeof apo_alt, " to the apogee, %.3f km at %.2f s%s", r->apogee / 1000,
		         r->t_apogee, r->three_dof && r->end != AP_END_IMPACT ? "" : ", and falls back");
	}
	snprintf(f->title, sizeof f->title, "Trajectory: altitude against time (paper Fig. 4 (a))");
	snprintf(f->caption, sizeof f->caption,
	         "The reference flight%s%s (%s). The vehicle burns its stages one after another (burnouts %s, dashed), "
	         "passes the K\u00e1rm\u00e1n line (100 km) going up %s,%s %s.", inputs ? " of the " : "",
	         inputs ? inputs : "", method, bl, at_time(up, sizeof up, r->t_karman_up), apo, end);
	snprintf(f->alt, sizeof f->alt, "Trajectory: altitude rises through the burns (burnouts %s)%s; the vehicle %s.", bl,
	         apo_alt, end);
	return 0;
}

/* The speed figure's words for a 3-DOF flight: its 'v' is the vertical speed (the climb
 * rate), which a flight to orbit takes back to zero while it speeds up along its path. */
static void speed_3dof_text(struct ap_figure *f, const struct ap_flight_result *r, double *col[], size_t n, size_t hi,
                            size_t lo, const char *method)
{
	char end[160], fall[128] = "";

	end_text(end, sizeof end, r);
	if (n && col[COL_V][lo] < 0)
		snprintf(fall, sizeof fall, "; it sinks fastest, at %.1f m/s, at %.2f s", -col[COL_V][lo], col[COL_T][lo]);
	snprintf(f->title, sizeof f->title, "Vertical speed: the rate of climb against time");
	snprintf(f->caption, sizeof f->caption,
	         "The rate of climb, positive up (%s): the vertical component of the velocity, not the speed along "
	         "the path (see the flight-path angle and speed figure). It peaks at %.1f m/s at %.2f s%s; the vehicle %s. "
	         "Dashed lines mark the burnouts, the K\u00e1rm\u00e1n-line crossings and the apogee.", method,
	         n ? col[COL_V][hi] : 0.0,
	         n ? col[COL_T][hi] : 0.0, fall, end);
	snprintf(f->alt, sizeof f->alt, "Vertical speed: the climb rate peaks at %.1f m/s at %.2f s%s%s.",
	         n ? col[COL_V][hi] : 0.0, n ? col[COL_T][hi] : 0.0,
	         isnan(r->apogee) ? "" : " and comes back to zero at the apogee", fall);
}

/* Paper Fig. 4 (b): vertical velocity against time. */
static int fig_speed(struct ap_figure *f, const struct ap_campaign *c, const char *method)
{
	const struct ap_flight_result *r = &c->flight;
	const struct ap_burnout *b = last_burnout(r);
	double *col[NCOLS], coast;
	size_t hi, lo, n = c->trace.n;
	char end[128], imp[48], coast_s[128] = "", fall[128] = "", coast_alt[96] = "", fall_alt[96] = "";
	struct ap_chart *ch;

	ap_figure_init(f, "speed", 1, 1, FIG_W, FIG_H1);
	if (trace_columns(f, &c->trace, col) != 0)
		return -1;
	ch = &f->panel[0];
	/* a 3-DOF trace's 'v' is the climb rate, not the speed: the path speeds have their own figure */
	if (r->three_dof)
		ap_chart_init(ch, "Vertical speed", "Time (s)", "Vertical speed (m/s)");
	else
		ap_chart_init(ch, "Speed", "Time (s)", "Vertical velocity (m/s)");
	ch->x.min = 0;
	ap_chart_add_series(ch, AP_SERIES_LINE, NULL, col[COL_T], col[COL_V], n, AP_BLUE);
	time_markers(f, ch, r, TM_BURNOUTS | TM_EVENTS, INFINITY);
	hi = extreme_sample(col[COL_V], n, 1);
	lo = extreme_sample(col[COL_V], n, -1);
	/* the mean deceleration of the coast from the last burnout to the apogee, in g0 */
	coast = b && !isnan(r->apogee) && r->t_apogee > b->t && !r->three_dof ? b->v / (r->t_apogee - b->t) / AP_G0 : NAN;
	end_text(end, sizeof end, r);
	imp[0] = '\0';
	if (!isnan(r->v_impact))
		snprintf(imp, sizeof imp, " at %.1f m/s", r->v_impact);
	if (!isnan(coast)) {
		snprintf(coast_s, sizeof coast_s, "; the coast then slows by %.3f g\u2080 on average to zero at the apogee "
		         "(%.2f s)", coast, r->t_apogee);
		snprintf(coast_alt, sizeof coast_alt, ", crosses zero at the apogee (%.2f s)", r->t_apogee);
	}
	if (n && col[COL_V][lo] < 0) {
		snprintf(fall, sizeof fall, ". Falling, it is fastest, %.1f m/s downward, at %.2f s", -col[COL_V][lo],
		         col[COL_T][lo]);
		snprintf(fall_alt, sizeof fall_alt, " and falls at up to %.1f m/s at %.2f s", -col[COL_V][lo],
		         col[COL_T][lo]);
	}
	if (r->three_dof) {
		speed_3dof_text(f, r, col, n, hi, lo, method);
		return 0;
	}
	snprintf(f->title, sizeof f->title, "Speed: vertical velocity against time (paper Fig. 4 (b))");
	snprintf(f->caption, sizeof f->caption,
	         "Vertical velocity, positive up (%s). The burns take it to %.1f m/s at %.2f s%s%s; the vehicle %s%s. "
	         "Dashed lines mark the burnouts, the K\u00e1rm\u00e1n-line crossings and the apogee.", method,
	         n ? col[COL_V][hi] : 0.0, n ? col[COL_T][hi] : 0.0, coast_s, fall, end, imp);
	snprintf(f->alt, sizeof f->alt, "Speed: vertical velocity peaks at %.1f m/s at %.2f s%s%s.", n ? col[COL_V][hi] : 0.0,
	         n ? col[COL_T][hi] : 0.0, coast_alt, fall_alt);
	return 0;
}

/* Paper Fig. 4 (c): acceleration against time, the burns in their own panel (a), so the
 * re-entry braking of the whole flight (b) does not squash them. */
static int fig_acceleration(struct ap_figure *f, const struct ap_campaign *c, const char *method)
{
	const struct ap_flight_result *r = &c->flight;
	const struct ap_burnout *b = last_burnout(r);
	double *col[NCOLS], tw, a_up, t_up, a_dn, t_dn;
	size_t nw, n = c->trace.n, up, top, coast;
	char win[64], coast_s[96] = "", whole[256];
	struct ap_chart *a = &f->panel[0], *w = &f->panel[1];

	ap_figure_init(f, "acceleration", 2, 2, FIG_W, FIG_HN);
	if (trace_columns(f, &c->trace, col) != 0)
		return -1;
	tw = burn_window(c, &nw);
	if (isnan(tw))
		snprintf(win, sizeof win, "the whole flight");
	else
		snprintf(win, sizeof win, "0 to %.0f s", tw);
	ap_chart_init(a, ap_figure_label(f, "(a) Acceleration during the burns"), "Time (s)",
	              r->three_dof ? "Sensed acceleration (g\u2080)" : "Acceleration (g\u2080)");
	ap_chart_init(w, "(b) Acceleration over the whole flight", "Time (s)",
	              r->three_dof ? "Sensed acceleration (g\u2080)" : "Acceleration (g\u2080)");
	a->x.min = w->x.min = 0;
	if (!isnan(tw))
		a->x.max = tw;
	ap_chart_add_series(a, AP_SERIES_LINE, NULL, col[COL_T], col[COL_A], nw, AP_BLUE);
	ap_chart_add_series(w, AP_SERIES_LINE, NULL, col[COL_T], col[COL_A], n, AP_BLUE);
	time_markers(f, a, r, TM_BURNOUTS, isnan(tw) ? INFINITY : tw);
	time_markers(f, w, r, TM_EVENTS, INFINITY);
	up = extreme_sample(col[COL_A], nw, 1);  /* the ascent's peak, inside the window */
	top = extreme_sample(col[COL_A], n, 1);  /* the whole flight's */
	for (coast = 0; b && coast + 1 < n && col[COL_T][coast] <= b->t; coast++)
		;
	snprintf(f->title, sizeof f->title, "Acceleration: acceleration in g\u2080 against time (paper Fig. 4 (c))");
	if (!n)
		return 0; /* no trace: the panels say "no data" */
	w->x.max = col[COL_T][n - 1]; /* to the end of the data: no empty tick interval after it */
	/* the peaks the flight located on its dense output (the trace's samples where it has none) */
	a_up = isfinite(r->accel_max_ascent_g0) ? r->accel_max_ascent_g0 : col[COL_A][up];
	t_up = isfinite(r->accel_max_ascent_g0) ? r->t_accel_max_ascent : col[COL_T][up];
	a_dn = isfinite(r->accel_max_descent_g0) ? r->accel_max_descent_g0 : col[COL_A][top];
	t_dn = isfinite(r->accel_max_descent_g0) ? r->t_accel_max_descent : col[COL_T][top];
	if (r->three_dof) {
		/* the drawn samples' peaks: the 3-DOF flight's located maximum at a burnout does not
		 * yet agree with its own trace (issue noted for the core), and the caption must
		 * not contradict the chart */
		a_up = col[COL_A][up], t_up = col[COL_T][up];
		a_dn = col[COL_A][top], t_dn = col[COL_T][top];
	}
	if (b && col[COL_T][coast] > b->t && r->three_dof)
		snprintf(coast_s, sizeof coast_s, "; on the coast after the last burnout only drag is felt, %.3f g\u2080",
		         fabs(col[COL_A][coast]));
	else if (b && col[COL_T][coast] > b->t)
		snprintf(coast_s, sizeof coast_s, "; the coast after the last burnout %s at %.3f g\u2080",
		         col[COL_A][coast] < 0 ? "decelerates" : "accelerates", fabs(col[COL_A][coast]));
	if (!isnan(r->apogee) && isfinite(r->accel_max_descent_g0))
		snprintf(whole, sizeof whole, "braking in the lower atmosphere on the way down reaches %.3f g\u2080 at "
		         "%.2f s, %.1f times the ascent's peak%s", a_dn, t_dn, a_dn / a_up,
		         a_dn > 2 * a_up ? ", which is why the burns have their own axis" : "");
	else
		snprintf(whole, sizeof whole, "the peak is %.3f g\u2080 at %.2f s", a_dn, t_dn);
	snprintf(f->caption, sizeof f->caption,
	         "%s in units of g\u2080 = %.3f m/s\u00b2 (%s). (a) The burns, %s: %s, to %.3f g\u2080 at "
	         "%.2f s, and drops at each burnout%s. (b) The whole flight: %s.",
	         r->three_dof ? "The sensed acceleration (thrust and drag over the mass: gravity is not felt)" : "Acceleration",
	         AP_G0, method, win,
	         shaped_thrust(&c->vehicle) ? (r->three_dof ? "the acceleration follows the thrust curves (see the thrust "
	                                       "figure) as the mass falls" : "the acceleration follows the thrust curves "
	                                       "(Figure 10) as the mass falls")
	                                    : "as propellant burns at a constant thrust the acceleration grows",
	         a_up, t_up, coast_s, whole);
	snprintf(f->alt, sizeof f->alt, "Acceleration: during the burns it peaks at %.3f g\u2080 at %.2f s%s; over the "
	         "whole flight %s.", a_up, t_up, coast_s, whole);
	return 0;
}

/* Paper Fig. 4 (d): altitude against Mach number, the ascent and the descent as two
 * series in two colours. */
static int fig_mach_altitude(struct ap_figure *f, const struct ap_campaign *c, const char *method)
{
	const struct ap_flight_result *r = &c->flight;
	const struct ap_trace *tr = &c->trace;
	double *col[NCOLS];
	struct ap_chart *ch;
	size_t i, k = 0, n = tr->n;
	char down[160], down_alt[128], up[160], up_alt[128];

	ap_figure_init(f, "mach-altitude", 1, 1, FIG_W, FIG_H1);
	if (trace_columns(f, tr, col) != 0)
		return -1;
	ch = &f->panel[0];
	ap_chart_init(ch, "Mach-altitude profile", "Mach number", "Altitude (km)");
	ch->x.min = 0;
	ch->y.min = 0;
	ch->legend = AP_LEGEND_TOP_RIGHT;
	if (n)
		k = isnan(r->apogee) ? n - 1 : extreme_sample(col[COL_H_KM], n, 1); /* the apogee's sample */
	/* both series hold the apogee's sample, so the curve is unbroken */
	ap_chart_add_series(ch, AP_SERIES_LINE, "ascent", col[COL_MACH], col[COL_H_KM], n ? k + 1 : 0, AP_BLUE);
	/* an orbit stops at its apogee: the samples after it are no descent */
	if (n && k + 1 < n && r->end != AP_END_ORBIT)
		ap_chart_add_series(ch, AP_SERIES_LINE, "descent", col[COL_MACH] + k, col[COL_H_KM] + k, n - k,
		                    AP_VERMILLION);
	ap_chart_add_marker(ch, AP_MARK_HLINE, 0, AP_KARMAN / 1000, "K\u00e1rm\u00e1n line 100 km", AP_SKY);
	for (i = 0; i < r->nstages; i++)
		if (!isnan(r->burnout[i].t))
			ap_chart_add_marker(ch, AP_MARK_POINT, tr->p[nearest_sample(tr, r->burnout[i].t)].mach,
			                    r->burnout[i].h / 1000, ap_figure_label(f, "stage %zu burnout", i + 1), AP_GREY);
	if (!isnan(r->apogee))
		ap_chart_add_marker(ch, AP_MARK_POINT, tr->p[k].mach, r->apogee / 1000,
		                    ap_figure_label(f, "apogee %.3f km", r->apogee / 1000), AP_VERMILLION);
	snprintf(f->title, sizeof f->title, "Mach-altitude profile: altitude against Mach number (paper Fig. 4 (d))");
	if (!n)
		return 0;
	down[0] = down_alt[0] = '\0';
	if (!isnan(r->apogee) && k + 1 < n && r->mach_max_down > 0) {
		snprintf(down, sizeof down, "; it coasts to its apogee of %.3f km and, falling, reaches Mach %.3f at "
		         "%.3f km", r->apogee / 1000, r->mach_max_down, r->h_mach_max_down / 1000);
		snprintf(down_alt, sizeof down_alt, "; on the descent it peaks at %.3f near %.3f km; the apogee is %.3f km",
		         r->mach_max_down, r->h_mach_max_down / 1000, r->apogee / 1000);
	}
	if (isfinite(r->mach_max_up)) {
		snprintf(up, sizeof up, "Climbing, the vehicle reaches Mach %.3f at %.3f km", r->mach_max_up,
		         r->h_mach_max_up / 1000);
		snprintf(up_alt, sizeof up_alt, "on the ascent the Mach number peaks at %.3f near %.3f km", r->mach_max_up,
		         r->h_mach_max_up / 1000);
	} else { /* no ascent: it never left the pad (the flight's end says why) */
		snprintf(up, sizeof up, "The vehicle does not climb (%s)",
		         r->end == AP_END_NO_LIFTOFF ? "its thrust never exceeds its weight: it stays on the pad"
		                                     : "the flight ends first");
		snprintf(up_alt, sizeof up_alt, "the vehicle does not climb");
	}
	snprintf(f->caption, sizeof f->caption,
	         "The ascent (blue)%s of the reference flight (%s). %s%s. "
	         "The kinks are the atmosphere table's rows: the speed of sound follows its temperature.",
	         down[0] ? " and the descent (vermillion)" : "", method, up, down);
	snprintf(f->alt, sizeof f->alt, "Mach-altitude profile: %s%s.", up_alt, down_alt);
	return 0;
}

/* Paper Fig. 4 (e): the vehicle's mass, windowed to the burns (it is constant after). */
static int fig_mass(struct ap_figure *f, const struct ap_campaign *c, const char *method)
{
	const struct ap_flight_result *r = &c->flight;
	double *col[NCOLS], tw;
	size_t nw, n = c->trace.n;
	int shaped = shaped_thrust(&c->vehicle);
	char bl[128], after[160];
	struct ap_chart *ch;

	ap_figure_init(f, "mass", 1, 1, FIG_W, FIG_H1);
	if (trace_columns(f, &c->trace, col) != 0)
		return -1;
	tw = burn_window(c, &nw);
	ch = &f->panel[0];
	ap_chart_init(ch, "Mass", "Time (s)", "Vehicle mass (kg)");
	ch->x.min = 0;
	ch->y.min = 0;
	if (!isnan(tw))
		ch->x.max = tw;
	ap_chart_add_series(ch, AP_SERIES_LINE, NULL, col[COL_T], col[COL_M], nw, AP_BLUE);
	time_markers(f, ch, r, TM_BURNOUTS, isnan(tw) ? INFINITY : tw);
	burnout_list(r, bl, sizeof bl);
	after[0] = '\0';
	if (!isnan(tw) && n)
		snprintf(after, sizeof after, " The axis ends at %.0f s: from the last burnout to the end of the flight "
		         "(%.2f s) the mass stays %.1f kg.", tw, col[COL_T][n - 1], col[COL_M][n - 1]);
	snprintf(f->title, sizeof f->title, "Mass: vehicle mass during the burns (paper Fig. 4 (e))");
	snprintf(f->caption, sizeof f->caption,
	         "The vehicle's mass (%s): %.1f kg at %s, falling %s and "
	         "dropping each spent stage at its burnout (%s, dashed), to the payload and the spent last stage, "
	         "%.1f kg.%s", method, ap_vehicle_mass0(&c->vehicle), r->three_dof ? "the launch" : "lift-off",
	         shaped ? "as each stage's propellant flow follows its thrust curve" : "at each stage's constant propellant flow",
	         bl, n ? col[COL_M][n - 1] : NAN, after);
	snprintf(f->alt, sizeof f->alt,
	         "Mass: from %.1f kg at %s the mass falls %s, with a drop at each burnout (%s), to "
	         "%.1f kg, and stays there.", ap_vehicle_mass0(&c->vehicle), r->three_dof ? "the launch" : "lift-off",
	         shaped ? "with the impulse delivered" : "in straight lines", bl, n ? col[COL_M][n - 1] : NAN);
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

	ap_figure_init(f, "convergence", 2, 2, FIG_W, FIG_HN);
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
	snprintf(f->title, sizeof f->title, "%s convergence (paper Fig. 3)", tol ? "Tolerance" : "Time-step");
	if (!isfinite(c->conv_ref.apogee)) { /* escape, or a flight cut short: nothing to converge to */
		snprintf(f->caption, sizeof f->caption,
		         "(a) Apogee against the %s %s: the converged run (DOPRI5 at rtol %g) reaches no apogee (it ends "
		         "%s), so there is no error to plot in (b). %s.", method, tol ? "relative tolerance" : "time step",
		         c->conv_ref_opts.rtol, ap_flight_end_name(c->conv_ref.end), inputs);
		snprintf(f->alt, sizeof f->alt, "Two empty charts: the converged flight reaches no apogee (%s).",
		         ap_flight_end_name(c->conv_ref.end));
		return 0;
	}
	snprintf(f->caption, sizeof f->caption,
	         "(a) Apogee against the %s %s on a logarithmic axis, %zu runs from %g%s to %g%s; "
	         "(b) the apogee's distance from the converged value against the right-hand-side evaluations the run "
	         "cost, on log-log axes, with dashed slope guides: an order-p method's error falls as the evaluations to the power \u2212p. The "
	         "converged value, %.3f km (green line), is a separate DOPRI5 run at rtol %g, atol %g. %s.",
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

/* Paper Fig. 5: the mass-fraction grid. */
static int fig_sweep(struct ap_figure *f, const struct ap_campaign *c, const char *method)
{
	const struct ap_sweep *s = &c->grid;
	double *x, *y, b = ap_figures_sweep_slope(s);
	char slope[96] = "";

	ap_figure_init(f, "sweep", 1, 1, FIG_W, FIG_H1);
	if (!(x = ap_figure_alloc(f, s->n)) || !(y = ap_figure_alloc(f, s->n)))
		return -1;
	ap_figures_sweep_xy(s, x, y);
	ap_chart_init(&f->panel[0], "Sweep", "Overall mass fraction m\u2080 / payload mass", "Maximum altitude (km)");
	ap_chart_add_series(&f->panel[0], AP_SERIES_SCATTER, NULL, x, y, s->n, AP_BLUE);
	ap_chart_add_marker(&f->panel[0], AP_MARK_POINT, x[s->best], y[s->best],
	                    ap_figure_label(f, "best %.3f km at MR %.4f", y[s->best], x[s->best]), AP_VERMILLION);
	if (!isnan(b))
		snprintf(slope, sizeof slope, ", about %.1f km per unit of overall mass fraction on a least-squares line",
		         -b);
	snprintf(f->title, sizeof f->title, "Sweep: apogee against overall mass fraction (paper Fig. 5)");
	if (!s->n || !isfinite(y[s->best])) { /* no apogee anywhere (a --t-max before it, no liftoff) */
		snprintf(f->caption, sizeof f->caption,
		         "The apogee of each of the %zu flights of the mass-fraction grid (%s) against the vehicle's overall "
		         "mass fraction: no flight of the grid reaches its apogee, so there is none to plot.", s->n, method);
		snprintf(f->alt, sizeof f->alt, "Sweep: none of the %zu flights reaches its apogee.", s->n);
		return 0;
	}
	snprintf(f->caption, sizeof f->caption,
	         "The apogee of each of the %zu flights of the mass-fraction grid (%s) against the vehicle's overall "
	         "mass fraction. The heavier the vehicle for its payload, the lower it flies%s: from %.3f km at "
	         "MR %.4f (marked) down to %.3f km at MR %.4f. At one overall mass fraction the spread is where the "
	         "extra mass sits (see the stage sweeps).", s->n, method, slope, y[s->best], x[s->best], y[s->worst],
	         x[s->worst]);
	snprintf(f->alt, sizeof f->alt,
	         "Sweep: %zu apogees fall from %.3f km at overall mass fraction %.4f to %.3f km at %.4f.", s->n,
	         y[s->best], x[s->best], y[s->worst], x[s->worst]);
	return 0;
}

/* Paper Fig. 8 (a)-(c): each stage's sweep on one pair of axes, in its own colour, with
 * its least-squares line drawn over its points: the steeper line is the costlier stage. */
static int fig_stage_sweeps(struct ap_figure *f, const struct ap_campaign *c, const char *method)
{
	static const enum ap_colour colour[] = { AP_BLUE, AP_GREEN, AP_VERMILLION, AP_PURPLE };
	/* named in the caption too: the narrow figure (phones) has no room for the legend */
	static const char *const colour_name[] = { "blue", "green", "vermillion", "purple" };
	size_t k, n = c->vehicle.nstages, used, steep;
	double slope[AP_MAX_STAGES], *fx[AP_MAX_STAGES], *fy[AP_MAX_STAGES];
	struct ap_chart *ch = &f->panel[0];
	char list[512] = "", letters[16];

	if (n > sizeof colour / sizeof colour[0]) /* the chart's series: a scatter and a line per stage */
		n = sizeof colour / sizeof colour[0];
	ap_figure_init(f, "stage-sweeps", 1, 1, FIG_W, FIG_H1);
	ap_chart_init(ch, "Stage sweeps", "Overall mass fraction m\u2080 / payload mass", "Maximum altitude (km)");
	ch->legend = AP_LEGEND_TOP_RIGHT;
	for (k = 0; k < n && c->stage[k].n; k++) {
		const struct ap_sweep *s = &c->stage[k];
		double *x, *y, a;

		if (!(x = ap_figure_alloc(f, s->n)) || !(y = ap_figure_alloc(f, s->n)) || !(fx[k] = ap_figure_alloc(f, 2)) ||
		    !(fy[k] = ap_figure_alloc(f, 2)))
			return -1;
		ap_figures_sweep_xy(s, x, y);
		slope[k] = NAN;
		if (ap_fit_line(x, y, s->n, &a, &slope[k], NULL) == 0) {
			fx[k][0] = x[s->best];
			fx[k][1] = x[s->worst];
			fy[k][0] = a + slope[k] * fx[k][0];
			fy[k][1] = a + slope[k] * fx[k][1];
		}
		if (isnan(slope[k])) { /* fewer than two mass fractions: no line, no slope */
			ap_chart_add_series(ch, AP_SERIES_SCATTER, ap_figure_label(f, "(%c) stage %zu, %s", (int)('a' + k),
			                    k + 1, c->vehicle.stage[k].motor.name), x, y, s->n, colour[k]);
			continue;
		}
		ap_chart_add_series(ch, AP_SERIES_SCATTER,
		                    ap_figure_label(f, "(%c) stage %zu, %s: %s%.1f km/MR", (int)('a' + k), k + 1,
		                                    c->vehicle.stage[k].motor.name, slope[k] < 0 ? MINUS : "",
		                                    fabs(slope[k])),
		                    x, y, s->n, colour[k]);
		used = strlen(list);
		snprintf(list + used, sizeof list - used, "%s %.1f km on stage %zu (%s, %s)",
		         used ? (k + 1 == c->vehicle.nstages || k + 1 == sizeof colour / sizeof colour[0] ? " and" : ",") : "",
		         -slope[k], k + 1, c->vehicle.stage[k].motor.name, colour_name[k]);
	}
	n = k;
	/* the lines after every point, so no stage's points cover another's line */
	for (k = 0; k < n; k++)
		if (!isnan(slope[k]))
			ap_chart_add_series(ch, AP_SERIES_LINE, k ? NULL : "least-squares lines", fx[k], fy[k], 2,
			                    AP_BLACK)->dashed = 1;
	if (n > 1 && !isnan(slope[0]) && !isnan(slope[n - 1]) && slope[0] != 0)
		ch->note = ap_figure_label(f, "stage %zu costs %.2f\u00d7 stage 1", n,
		                           slope[n - 1] / slope[0]);
	if (n > 1)
		snprintf(letters, sizeof letters, "(a)\u2013(%c)", (int)('a' + n - 1));
	else
		snprintf(letters, sizeof letters, "(a)");
	snprintf(f->title, sizeof f->title, "Stage sweeps: apogee against overall mass fraction, one stage at a time "
	         "(paper Fig. 8 %s)", letters);
	snprintf(f->caption, sizeof f->caption,
	         "Each stage's mass fraction varied alone, the others held at the reference vehicle's (%s), on one pair "
	         "of axes. One unit of overall mass fraction is %.1f kg (the payload's mass) added at lift-off; %s%s.",
	         method, c->vehicle.payload, list[0] ? "on the fitted lines it costs the apogee" :
	         "no stage has two mass fractions to fit a line to", list);
	if (n > 1 && !isnan(slope[0]) && !isnan(slope[n - 1]) && slope[0] != 0) {
		used = strlen(f->caption);
		snprintf(f->caption + used, sizeof f->caption - used,
		         " Mass on stage %zu costs %.2f times what it costs on stage 1: it is carried, and accelerated, "
		         "through every burn.", n, slope[n - 1] / slope[0]);
	}
	for (k = 1, steep = 0; k < n; k++)
		if (slope[k] < slope[steep] || isnan(slope[steep]))
			steep = k;
	if (list[0])
		snprintf(f->alt, sizeof f->alt, "Stage sweeps: apogee falls in a straight line as each stage gets heavier; "
		         "per unit of overall mass fraction it loses%s; stage %zu's line is the steepest.", list, steep + 1);
	else
		snprintf(f->alt, sizeof f->alt, "Stage sweeps: the apogee of each stage's sweep against overall mass "
		         "fraction; no stage has two mass fractions to fit a line to.");
	return 0;
}

/* Sample 'atm' at 'n' altitudes from 0 to 'top' (m) into dh (km), dr, dt, with the code
 * `apogee atmosphere` prints (ap_atmos_point). */
static void sample_atmos(const struct ap_atmos *atm, double top, size_t n, double *dh, double *dr, double *dt)
{
	struct ap_atmos_point pt;
	size_t i, hint = 0;

	for (i = 0; i < n; i++) {
		double h = top * (double)i / (double)(n - 1);

		ap_atmos_point(atm, h, &hint, &pt);
		dh[i] = h / 1000;
		dr[i] = pt.rho;
		dt[i] = pt.temp;
	}
}

/* The 1976 standard's defining levels (geometric km): the seven layer bases below 86 km
 * (geopotential 0, 11, 20, 32, 47, 51, 71 km'), then 86, 91, 110, 120, 500 and 1000 km. */
static const double us1976_levels_km[] = { 0, 11.019, 20.063, 32.162, 47.350, 51.413, 71.802,
                                           86, 91, 110, 120, 500, 1000 };

/* Paper Fig. 7 (a), (b): density and temperature against altitude, from the ground to
 * the flight's apogee (above the table's last row the simulator keeps its values), and
 * (c) the temperature below the Kármán line, where the table's rows are close together. */
static int fig_atmosphere(struct ap_figure *f, const struct ap_campaign *c)
{
	const struct ap_atmos *atm = c->atm;
	const int us = atm->kind == AP_ATMOS_US1976;
	/* the knots: the table's rows, or the standard's defining levels */
	const size_t dense = 600, low = 401,
	             nk = us ? sizeof us1976_levels_km / sizeof us1976_levels_km[0] : atm->t.n;
	double *kh, *kr, *ktemp, *dh, *dr, *dtm, *lh, *lr, *ltm, last, top;
	size_t i, hint = 0, nlow = 0, tmin = 0;
	const char *knots = us ? "defining levels" : "table rows";
	const char *name = us ? "the U.S. Standard Atmosphere 1976"
	                   : strrchr(atm->path, '/') ? strrchr(atm->path, '/') + 1 : atm->path;
	char above[192] = "";

	last = us ? us1976_levels_km[nk - 1] * 1000 : atm->t.x[nk - 1];
	top = last;
	if (isfinite(c->flight.apogee) && c->flight.apogee > top)
		top = c->flight.apogee;
	ap_figure_init(f, "atmosphere", 3, 3, FIG_W, FIG_HN);
	if (!(kh = ap_figure_alloc(f, nk)) || !(kr = ap_figure_alloc(f, nk)) || !(ktemp = ap_figure_alloc(f, nk)) ||
	    !(dh = ap_figure_alloc(f, dense)) || !(dr = ap_figure_alloc(f, dense)) || !(dtm = ap_figure_alloc(f, dense)) ||
	    !(lh = ap_figure_alloc(f, low)) || !(lr = ap_figure_alloc(f, low)) || !(ltm = ap_figure_alloc(f, low)))
		return -1;
	for (i = 0; i < nk; i++) {
		struct ap_atmos_point pt;
		double x = us ? us1976_levels_km[i] * 1000 : atm->t.x[i];

		ap_atmos_point(atm, x, &hint, &pt);
		kh[i] = x / 1000;
		kr[i] = pt.rho;
		ktemp[i] = pt.temp;
		if (x <= AP_KARMAN)
			nlow = i + 1;
	}
	/* the atmosphere as the simulator reads it (for a table interpolated linearly, not a
	 * straight line on the logarithmic density axis) */
	sample_atmos(atm, top, dense, dh, dr, dtm);
	sample_atmos(atm, AP_KARMAN, low, lh, lr, ltm);
	for (i = 1; i < low; i++)
		if (ltm[i] < ltm[tmin])
			tmin = i;
	ap_chart_init(&f->panel[0], "(a) Air density", "Density (kg/m\u00b3)", "Altitude (km)");
	ap_chart_init(&f->panel[1], "(b) Temperature", "Temperature (K)", "Altitude (km)");
	ap_chart_init(&f->panel[2], "(c) 0\u2013100 km", "Temperature (K)", "Altitude (km)");
	f->panel[0].x.log = 1;
	f->panel[0].y.min = f->panel[1].y.min = f->panel[2].y.min = 0;
	f->panel[2].y.max = AP_KARMAN / 1000;
	ap_chart_add_series(&f->panel[0], AP_SERIES_LINE, us ? "from its equations" : "as interpolated", dr, dh, dense,
	                    AP_BLUE);
	ap_chart_add_series(&f->panel[0], AP_SERIES_SCATTER, knots, kr, kh, nk, AP_VERMILLION);
	ap_chart_add_series(&f->panel[1], AP_SERIES_LINE, us ? "from its equations" : "as interpolated", dtm, dh, dense,
	                    AP_BLUE);
	ap_chart_add_series(&f->panel[1], AP_SERIES_SCATTER, knots, ktemp, kh, nk, AP_VERMILLION);
	ap_chart_add_series(&f->panel[2], AP_SERIES_LINE, NULL, ltm, lh, low, AP_BLUE);
	ap_chart_add_series(&f->panel[2], AP_SERIES_SCATTER, NULL, ktemp, kh, nlow, AP_VERMILLION);
	if (top > last) {
		ap_chart_add_marker(&f->panel[0], AP_MARK_HLINE, 0, last / 1000,
		                    ap_figure_label(f, us ? "top %.0f km" : "last row %.0f km", last / 1000), AP_GREY);
		ap_chart_add_marker(&f->panel[1], AP_MARK_HLINE, 0, last / 1000,
		                    ap_figure_label(f, us ? "top %.0f km" : "last row %.0f km", last / 1000), AP_GREY);
		snprintf(above, sizeof above, " Above the last row (%.0f km) the simulator keeps its values, up to the "
		         "apogee, %.3f km.", last / 1000, top / 1000);
	}
	f->panel[1].legend = AP_LEGEND_TOP_LEFT; /* one legend for both: the second has room at the top left */
	snprintf(f->title, sizeof f->title, "Atmosphere: density and temperature against altitude (paper Fig. 7 (a), (b))");
	if (us)
		snprintf(f->caption, sizeof f->caption,
		         "%s from its equations: density on a logarithmic axis (a) and temperature (b) from the "
		         "ground to %.3f km, and (c) the temperature below 100 km. Below 86 km its seven layers; above, "
		         "its kinetic-temperature profile and the diffusion of N\u2082, O, O\u2082, Ar, He and H "
		         "integrated from their 86 km values (its %zu defining levels marked). The density falls from "
		         "%.4g kg/m\u00b3 at the ground to %.4g kg/m\u00b3 at %.3f km; the coldest air below 100 km is "
		         "%.2f K at %.3f km.", name, top / 1000, nk, dr[0], dr[dense - 1], top / 1000, ltm[tmin],
		         lh[tmin]);
	else
		snprintf(f->caption, sizeof f->caption,
		         "The atmosphere as the simulator interpolates it (%s between the %zu rows of %s, marked): density on "
		         "a logarithmic axis (a) and temperature (b) from the ground to %.3f km, and (c) the temperature "
		         "below 100 km. The density falls from %.4g kg/m\u00b3 at the ground to %.4g kg/m\u00b3 at %.0f km; "
		         "the coldest air below 100 km is %.2f K at %.3f km.%s", atm->log_density ? "linearly in "
		         "log(density)" : "linearly", nk, name, top / 1000, kr[0], kr[nk - 1], last / 1000, ltm[tmin],
		         lh[tmin], above);
	snprintf(f->alt, sizeof f->alt,
	         "Atmosphere: density falls by %.1f decades, from %.4g kg/m\u00b3 at the ground to %.4g kg/m\u00b3 at "
	         "%.3f km; the temperature dips to %.2f K at %.3f km and rises to %.2f K above.",
	         log10(dr[0] / dr[dense - 1]), dr[0], dr[dense - 1], top / 1000, ltm[tmin], lh[tmin], dtm[dense - 1]);
	return 0;
}

/* --- the 3-DOF flight's figures (only for a flight that is not vertical) ------------------ */

/* "28.50° N, 79.50° W" */
static const char *latlon_text(char *buf, size_t size, double lat, double lon)
{
	snprintf(buf, size, "%.2f\u00b0 %c, %.2f\u00b0 %c", fabs(lat), lat < 0 ? 'S' : 'N', fabs(lon), lon < 0 ? 'W' : 'E');
	return buf;
}

/* Where the flight ends on its path, for a marker: the orbit insertion (the sample at
 * t_orbit), or the impact; '*k' the trace sample, or n when neither happened. */
static const char *path_end(struct ap_figure *f, const struct ap_flight_result *r, const struct ap_trace *tr, size_t *k)
{
	*k = tr->n;
	if (!tr->n)
		return NULL;
	if (!isnan(r->t_orbit)) {
		*k = nearest_sample(tr, r->t_orbit);
		return ap_figure_label(f, "orbit insertion %.2f s", r->t_orbit);
	}
	if (!isnan(r->t_impact)) {
		*k = tr->n - 1;
		return ap_figure_label(f, "impact %.2f s", r->t_impact);
	}
	return NULL;
}

/* Altitude against downrange: the flight's path in its plane. */
static int fig_path(struct ap_figure *f, const struct ap_campaign *c, const char *method)
{
	const struct ap_flight_result *r = &c->flight;
	const struct ap_trace *tr = &c->trace;
	double *x, *y;
	size_t i, n = tr->n, k;
	const char *end;
	char bl[160] = "", endc[192] = "", e[160];
	struct ap_chart *ch = &f->panel[0];

	ap_figure_init(f, "path", 1, 1, FIG_W, FIG_H1);
	if (!(x = ap_figure_alloc(f, n ? n : 1)) || !(y = ap_figure_alloc(f, n ? n : 1)))
		return -1;
	for (i = 0; i < n; i++) {
		x[i] = tr->p[i].downrange / 1000;
		y[i] = tr->p[i].h / 1000;
	}
	ap_chart_init(ch, "Flight path", "Downrange (km)", "Altitude (km)");
	ch->x.min = ch->y.min = 0;
	ap_chart_add_series(ch, AP_SERIES_LINE, NULL, x, y, n, AP_BLUE);
	ap_chart_add_marker(ch, AP_MARK_HLINE, 0, AP_KARMAN / 1000, "K\u00e1rm\u00e1n line 100 km", AP_SKY);
	for (i = 0; n && i < r->nstages; i++)
		if (!isnan(r->burnout[i].t)) {
			size_t j = nearest_sample(tr, r->burnout[i].t);
			size_t used = strlen(bl);

			ap_chart_add_marker(ch, AP_MARK_POINT, x[j], r->burnout[i].h / 1000,
			                    ap_figure_label(f, "stage %zu burnout", i + 1), AP_GREY);
			snprintf(bl + used, sizeof bl - used, "%s%.1f km", used ? ", " : "", x[j]);
		}
	if ((end = path_end(f, r, tr, &k)) && k < n) {
		int impact = isnan(r->t_orbit);

		/* an impact is on the ground, where the flight located it (the last sample may be
		 * a hair below) */
		ap_chart_add_marker(ch, AP_MARK_POINT, impact ? r->impact_downrange_m / 1000 : x[k], impact ? 0 : y[k], end,
		                    AP_VERMILLION);
		if (impact)
			snprintf(endc, sizeof endc, " It comes down %.1f km downrange.", r->impact_downrange_m / 1000);
		else
			snprintf(endc, sizeof endc, " It is in orbit %.1f km downrange, %.3f km up.", x[k], y[k]);
	}
	if (!isnan(r->apogee) && n)
		ap_chart_add_marker(ch, AP_MARK_POINT, x[extreme_sample(y, n, 1)], r->apogee / 1000,
		                    ap_figure_label(f, "apogee %.3f km", r->apogee / 1000), AP_ORANGE);
	snprintf(f->title, sizeof f->title, "Flight path: altitude against downrange distance");
	if (!n)
		return 0;
	end_text(e, sizeof e, r);
	snprintf(f->caption, sizeof f->caption,
	         "The reference flight's path (%s): altitude against the great-circle distance from the launch point "
	         "over the rotating planet, from %.3f km up at the launch. The stages burn out %s downrange (marked)."
	         "%s The run ends %.1f km downrange: the vehicle %s. The axes are not to the same scale.", method,
	         y[0], bl[0] ? bl : "nowhere", endc, x[n - 1], e);
	snprintf(f->alt, sizeof f->alt, "Flight path: the altitude climbs from %.3f km to %.3f km over %.1f km of "
	         "downrange; the stages burn out at %s downrange.", y[0], y[extreme_sample(y, n, 1)], x[n - 1],
	         bl[0] ? bl : "none");
	return 0;
}

/* The ground track: latitude against longitude. A jump across the antimeridian breaks
 * the line (the sample before it is left out) instead of drawing across the map. */
static int fig_ground_track(struct ap_figure *f, const struct ap_campaign *c, const char *method)
{
	const struct ap_flight_result *r = &c->flight;
	const struct ap_trace *tr = &c->trace;
	const struct ap_launch *l = &c->vehicle.launch;
	double *x, *y;
	size_t i, n = tr->n, k;
	const char *end;
	char a[64], b[64], endc[192] = "";
	struct ap_chart *ch = &f->panel[0];

	ap_figure_init(f, "ground-track", 1, 1, FIG_W, FIG_H1);
	if (!(x = ap_figure_alloc(f, n ? n : 1)) || !(y = ap_figure_alloc(f, n ? n : 1)))
		return -1;
	for (i = 0; i < n; i++) {
		x[i] = tr->p[i].longitude_deg;
		y[i] = tr->p[i].latitude_deg;
		if (i && fabs(x[i] - x[i - 1]) > 180)
			y[i - 1] = NAN;
	}
	ap_chart_init(ch, "Ground track", "Longitude (\u00b0 east)", "Latitude (\u00b0 north)");
	ap_chart_add_series(ch, AP_SERIES_LINE, NULL, x, y, n, AP_BLUE);
	ap_chart_add_marker(ch, AP_MARK_POINT, l->longitude_deg, l->latitude_deg, "launch", AP_BLACK);
	end = path_end(f, r, tr, &k);
	for (i = 0; n && i < r->nstages; i++)
		if (!isnan(r->burnout[i].t)) {
			size_t j = nearest_sample(tr, r->burnout[i].t);

			/* a burnout within a few seconds of the orbit insertion is the same point on
			 * this map: one marker says both */
			if (end && !isnan(r->t_orbit) && fabs(r->burnout[i].t - r->t_orbit) < 5) {
				end = ap_figure_label(f, "stage %zu burnout, in orbit", i + 1);
				continue;
			}
			ap_chart_add_marker(ch, AP_MARK_POINT, tr->p[j].longitude_deg, tr->p[j].latitude_deg,
			                    ap_figure_label(f, "stage %zu burnout", i + 1), AP_GREY);
		}
	if (n && isnan(r->t_impact)) /* an impact marks the end already */
		ap_chart_add_marker(ch, AP_MARK_POINT, x[n - 1], tr->p[n - 1].latitude_deg,
		                    ap_figure_label(f, "end %.2f s", tr->p[n - 1].t), AP_BLUE);
	if (end && k < n) {
		double lat = isnan(r->t_orbit) ? r->impact_latitude_deg : tr->p[k].latitude_deg;
		double lon = isnan(r->t_orbit) ? r->impact_longitude_deg : tr->p[k].longitude_deg;

		ap_chart_add_marker(ch, AP_MARK_POINT, lon, lat, end, AP_VERMILLION);
		snprintf(endc, sizeof endc, " %s at %s.", isnan(r->t_orbit) ? "It comes down" : "It reaches orbit",
		         latlon_text(b, sizeof b, lat, lon));
	}
	snprintf(f->title, sizeof f->title, "Ground track: latitude against longitude");
	if (!n)
		return 0;
	snprintf(f->caption, sizeof f->caption,
	         "The point under the vehicle (%s) on the rotating planet, from the launch at %s, heading %.1f\u00b0, to "
	         "the end of the run at %s, %.1f km downrange; the stage burnouts are marked.%s The degrees of longitude "
	         "and latitude are not drawn to the same scale.", method, latlon_text(a, sizeof a, l->latitude_deg,
	         l->longitude_deg), l->heading_deg, latlon_text(b, sizeof b, tr->p[n - 1].latitude_deg,
	         tr->p[n - 1].longitude_deg), tr->p[n - 1].downrange / 1000, endc);
	snprintf(f->alt, sizeof f->alt, "Ground track from %s to %s, %.1f km of great-circle distance.",
	         latlon_text(a, sizeof a, l->latitude_deg, l->longitude_deg),
	         latlon_text(b, sizeof b, tr->p[n - 1].latitude_deg, tr->p[n - 1].longitude_deg),
	         tr->p[n - 1].downrange / 1000);
	return 0;
}

/* (a) The flight-path angle and (b) the air-relative and inertial speeds against time. */
static int fig_path_speed(struct ap_figure *f, const struct ap_campaign *c, const char *method)
{
	const struct ap_flight_result *r = &c->flight;
	const struct ap_trace *tr = &c->trace;
	struct ap_chart *a = &f->panel[0], *b = &f->panel[1];
	const struct ap_burnout *lb;
	double *t, *fpa, *va, *vi, tw;
	size_t i, n = tr->n, hi, nw;
	char orbit[160] = "", win[256] = "";

	ap_figure_init(f, "path-speed", 2, 2, FIG_W, FIG_HN);
	if (!(t = ap_figure_alloc(f, n ? n : 1)) || !(fpa = ap_figure_alloc(f, n ? n : 1)) ||
	    !(va = ap_figure_alloc(f, n ? n : 1)) || !(vi = ap_figure_alloc(f, n ? n : 1)))
		return -1;
	for (i = 0; i < n; i++) {
		t[i] = tr->p[i].t;
		fpa[i] = tr->p[i].flight_path_angle_deg;
		va[i] = tr->p[i].speed;
		vi[i] = tr->p[i].v_inertial;
	}
	if (n && fabs(fpa[n - 1]) < 0.005)
		fpa[n - 1] = 0; /* printed with 2 decimals: no "-0.00" (the last sample is drawn the same) */
	ap_chart_init(a, "(a) Flight-path angle", "Time (s)", "Flight-path angle (\u00b0)");
	ap_chart_init(b, "(b) Speed", "Time (s)", "Speed (m/s)");
	a->x.min = b->x.min = 0;
	b->y.min = 0;
	/* the burns' window, as the acceleration's panel (a): after it both barely change */
	tw = burn_window(c, &nw);
	if (!isnan(tw))
		a->x.max = b->x.max = tw;
	else if (n)
		a->x.max = b->x.max = t[n - 1];
	ap_chart_add_series(a, AP_SERIES_LINE, NULL, t, fpa, nw, AP_BLUE);
	ap_chart_add_series(b, AP_SERIES_LINE, NULL, t, vi, nw, AP_VERMILLION);
	ap_chart_add_series(b, AP_SERIES_LINE, NULL, t, va, nw, AP_BLUE);
	time_markers(f, a, r, TM_BURNOUTS, isnan(tw) ? INFINITY : tw);
	time_markers(f, b, r, TM_BURNOUTS, isnan(tw) ? INFINITY : tw);
	/* the two lines named where they end their burns (a legend finds no room between
	 * the burnouts' lines) */
	if ((lb = last_burnout(r)) && n) {
		size_t j = nearest_sample(tr, lb->t);

		ap_chart_add_marker(b, AP_MARK_POINT, t[j], vi[j], ap_figure_label(f, "inertial %.1f m/s", vi[j]),
		                    AP_VERMILLION);
		ap_chart_add_marker(b, AP_MARK_POINT, t[j], va[j], ap_figure_label(f, "air-relative %.1f m/s", va[j]),
		                    AP_BLUE);
	}
	if (!isnan(tw) && n)
		snprintf(win, sizeof win, " The axes end at %.0f s; at the end of the run, %.2f s, the angle is %.2f\u00b0 "
		         "and the speeds %.1f m/s (air-relative) and %.1f m/s (inertial).", tw, t[n - 1], fpa[n - 1],
		         va[n - 1], vi[n - 1]);
	if (!isnan(r->t_orbit) && !(r->t_orbit > tw)) {
		ap_chart_add_marker(b, AP_MARK_VLINE, r->t_orbit, 0, ap_figure_label(f, "in orbit %.2f s", r->t_orbit),
		                    AP_GREEN);
		snprintf(orbit, sizeof orbit, " The perigee reaches %.0f km at %.2f s: the vehicle is in orbit from there on.",
		         c->opts.orbit_altitude / 1000, r->t_orbit);
	}
	snprintf(f->title, sizeof f->title, "Flight-path angle and speed against time");
	if (!n)
		return 0;
	hi = extreme_sample(fpa, n, 1);
	snprintf(f->caption, sizeof f->caption,
	         "(a) The angle of the ground-relative velocity above the local horizontal (%s): %.2f\u00b0 at the "
	         "launch, highest, %.2f\u00b0, at %.2f s. (b) The speed relative to the air and in the inertial frame "
	         "(vermillion and blue; the planet's rotation makes them differ by %.1f m/s at the launch). Dashed "
	         "lines mark the burnouts.%s%s", method, fpa[0], fpa[hi], t[hi], vi[0] - va[0], orbit, win);
	snprintf(f->alt, sizeof f->alt, "Two charts: the flight-path angle, from %.2f\u00b0 up to %.2f\u00b0 and back "
	         "to %.2f\u00b0; and the speed, inertial and air-relative, rising through the burns to %.1f m/s "
	         "inertial.", fpa[0], fpa[hi], fpa[n - 1], vi[extreme_sample(vi, n, 1)]);
	return 0;
}

size_t ap_figures_build(const struct ap_campaign *c, struct ap_figure *out, struct ap_diag *diag)
{
	char inputs[512], method[96];
	size_t n = 0;
	int bad = 0;

	inputs_text(c, inputs, sizeof inputs);
	ap_figures_method_text(&c->opts, method, sizeof method);
	/* the vehicle is stated once, in the first figure */
	if (c->nconv)
		bad |= fig_convergence(&out[n++], c, inputs);
	if (!bad)
		bad |= fig_trajectory(&out[n++], c, method, c->nconv ? NULL : inputs);
	/* a flight that is not vertical: its path, its ground track, its angle and speeds */
	if (!bad && c->flight.three_dof && c->trace.three_dof) {
		bad |= fig_path(&out[n++], c, method);
		if (!bad)
			bad |= fig_ground_track(&out[n++], c, method);
		if (!bad)
			bad |= fig_path_speed(&out[n++], c, method);
	}
	if (!bad)
		bad |= fig_speed(&out[n++], c, method);
	if (!bad)
		bad |= fig_acceleration(&out[n++], c, method);
	if (!bad)
		bad |= fig_mach_altitude(&out[n++], c, method);
	if (!bad)
		bad |= fig_mass(&out[n++], c, method);
	if (!bad && c->grid.n)
		bad |= fig_sweep(&out[n++], c, method);
	if (!bad && c->stage[0].n)
		bad |= fig_stage_sweeps(&out[n++], c, method);
	if (!bad)
		bad |= fig_atmosphere(&out[n++], c);
	/* after the paper's figures, so their numbers stay the paper report's */
	if (!bad)
		bad |= ap_fig_thrust_stages(&out[n++], c, method);
	if (bad) {
		while (n > 0)
			ap_figure_free(&out[--n]);
		ap_diag_set(diag, AP_ENOMEM, "out of memory building the figures");
	}
	return n;
}
