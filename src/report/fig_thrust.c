/* fig_thrust.c: thrust-curve figures (see fig_thrust.h): one motor's curve for
 * `apogee motor show --chart`, and the report's per-stage thrust figure. Numbers are
 * printed as the other figures print theirs: times in s with 2 decimals, thrust in kN
 * (N for a motor whose peak is below 10 kN) with 3 significant decimals, specific
 * impulse in s with 1. */
#include <config.h>

#include "fig_thrust.h"
#include "figure.h"
#include "figures.h"
#include "ticks.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#define FIG_H1 440.0  /* points: a one-panel figure, as figures.c */
#define FIG_HN 420.0  /* points: a row of panels */

/* The time in piece i (linear from f[i] to f[i+1]) where the thrust is 'level'. */
static double cross(const struct ap_curve *c, size_t i, double level)
{
	double df = c->f[i + 1] - c->f[i];

	if (df == 0 || c->t[i + 1] == c->t[i])
		return c->t[i];
	return c->t[i] + (level - c->f[i]) / df * (c->t[i + 1] - c->t[i]);
}

void ap_fig_thrust_window(const struct ap_curve *c, double *t0, double *t1)
{
	double level = 0.05 * c->peak;
	size_t i;

	*t0 = *t1 = 0;
	if (c->n < 2 || !(c->peak > 0))
		return;
	for (i = 0; i < c->n; i++)
		if (c->f[i] >= level) {
			*t0 = i == 0 ? c->t[0] : cross(c, i - 1, level);
			break;
		}
	for (i = c->n; i-- > 0;)
		if (c->f[i] >= level) {
			*t1 = i + 1 == c->n ? c->t[i] : cross(c, i, level);
			break;
		}
}

/* The unit a thrust axis is drawn in: kN from a 10 kN peak up, else N. */
static double thrust_scale(double peak, const char **unit)
{
	if (peak >= 1e4) {
		*unit = "kN";
		return 1e-3;
	}
	*unit = "N";
	return 1;
}

/* An axis end on a tick at least 8 % beyond 'x' (> 0), so a curve's top and its drop
 * at burnout stay clear of the frame; 'x' itself when no ticks fit. */
static double headroom(double x)
{
	struct ap_ticks t;

	if (!(x > 0) || ap_ticks_linear(0, 1.08 * x, 6, &t) != 0)
		return x;
	return t.hi;
}

/* The curve's points as the chart draws them, shifted by 't_shift' s and scaled by
 * 'scale', into arrays owned by 'f': a first point with thrust (the step up at
 * ignition of a constant curve) gets a (0, 0) before it, so the line starts on the
 * axis as the thrust does. Returns the number of points, 0 when out of memory. */
static size_t curve_xy(struct ap_figure *f, const struct ap_curve *c, double t_shift, double scale, double **x,
                       double **y)
{
	size_t i, k = 0, n = c->n + (c->f[0] > 0);

	if (!(*x = ap_figure_alloc(f, n)) || !(*y = ap_figure_alloc(f, n)))
		return 0;
	if (c->f[0] > 0) {
		(*x)[0] = t_shift;
		(*y)[0] = 0;
		k = 1;
	}
	for (i = 0; i < c->n; i++, k++) {
		(*x)[k] = c->t[i] + t_shift;
		(*y)[k] = c->f[i] * scale;
	}
	return n;
}

/* The time of the curve's (first) peak. */
static double peak_time(const struct ap_curve *c)
{
	size_t i;

	for (i = 0; i < c->n; i++)
		if (c->f[i] == c->peak)
			return c->t[i];
	return 0;
}

/* Specific impulse in s, NAN without a propellant mass. */
static double curve_isp(const struct ap_curve *c)
{
	return c->m_prop > 0 ? c->total_impulse / (c->m_prop * AP_MOTOR_ISP_G0) : NAN;
}

int ap_fig_thrust_motor(struct ap_figure *f, const struct ap_curve *c, const char *source)
{
	const char *unit, *name = c->name[0] ? c->name : "the motor";
	double s = thrust_scale(c->peak, &unit), *x, *y, t0, t1, isp = curve_isp(c);
	struct ap_chart *ch = &f->panel[0];
	char isp_s[64] = "", shape[160];
	size_t n;

	ap_figure_init(f, "thrust-curve", 1, 1, AP_FIGURE_WIDTH, FIG_H1);
	if (c->n < 2)
		return 0;
	if (!(n = curve_xy(f, c, 0, s, &x, &y)))
		return -1;
	ap_fig_thrust_window(c, &t0, &t1);
	ap_chart_init(ch, ap_figure_label(f, "%s", name), "Time since ignition (s)",
	              ap_figure_label(f, "Vacuum thrust (%s)", unit));
	ch->x.min = 0;
	ch->y.min = 0;
	ch->x.max = headroom(c->burn_time);
	ch->y.max = headroom(c->peak * s);
	ap_chart_add_series(ch, AP_SERIES_LINE, NULL, x, y, n, AP_BLUE);
	ap_chart_add_marker(ch, AP_MARK_VLINE, t0, 0, ap_figure_label(f, "5 %% burn from %.4g s", t0), AP_GREY);
	ap_chart_add_marker(ch, AP_MARK_VLINE, t1, 0, ap_figure_label(f, "5 %% burn to %.4g s", t1), AP_GREY);
	/* a constant curve is its own average and its own peak */
	if (!c->constant) {
		ap_chart_add_marker(ch, AP_MARK_HLINE, 0, ap_curve_average(c) * s,
		                    ap_figure_label(f, "average %.4g %s", ap_curve_average(c) * s, unit), AP_GREEN);
		ap_chart_add_marker(ch, AP_MARK_POINT, peak_time(c), c->peak * s,
		                    ap_figure_label(f, "peak %.4g %s at %.4g s", c->peak * s, unit, peak_time(c)),
		                    AP_VERMILLION);
	}
	if (!isnan(isp))
		snprintf(isp_s, sizeof isp_s, ", specific impulse %.1f s", isp);
	if (c->constant)
		snprintf(shape, sizeof shape, "a constant thrust of %.4g %s for %.2f s", c->peak * s, unit, c->burn_time);
	else
		snprintf(shape, sizeof shape, "%zu points, peak %.4g %s at %.2f s", c->n, c->peak * s, unit, peak_time(c));
	snprintf(f->title, sizeof f->title, "Thrust curve: %s, vacuum thrust against time", name);
	snprintf(f->caption, sizeof f->caption,
	         "The vacuum thrust of %s%s%s (%s), drawn as the simulator reads it: linear between the points. "
	         "Total impulse %.6g N s over a burn of %.2f s (average %.4g %s%s). The dashed grey lines mark the "
	         "burn by the 5 %%-of-peak convention, %.4g s to %.4g s (%.4g s)%s.",
	         name, source ? " from " : "", source ? source : "", shape, c->total_impulse, c->burn_time,
	         ap_curve_average(c) * s, unit, isp_s, t0, t1, t1 - t0,
	         c->constant ? "" : "; the green line is the average thrust");
	snprintf(f->alt, sizeof f->alt,
	         "Thrust curve of %s: %s; total impulse %.6g N s over %.2f s, the 5 %%-of-peak burn from %.4g s to "
	         "%.4g s.", name, shape, c->total_impulse, c->burn_time, t0, t1);
	return 0;
}

/* 1 when 'path' ends in 'ext' (any case). */
static int has_ext(const char *path, const char *ext)
{
	size_t n = strlen(path), e = strlen(ext);

	return n > e && strcasecmp(path + n - e, ext) == 0;
}

enum ap_status ap_fig_thrust_write(const struct ap_curve *c, const char *source, const char *path,
                                   const char *software, struct ap_diag *diag)
{
	struct ap_writer_meta meta = { software, NULL, ap_writer_create_date() };
	struct ap_figure f;
	enum ap_status st;

	if (!has_ext(path, ".png") && !has_ext(path, ".pdf") && !has_ext(path, ".svg"))
		return ap_diag_set(diag, AP_EINVAL, "%s: a chart's extension must be .png, .pdf or .svg", path);
	if (ap_fig_thrust_motor(&f, c, source) != 0) {
		ap_figure_free(&f);
		return ap_diag_set(diag, AP_ENOMEM, "out of memory drawing the thrust curve");
	}
	meta.description = f.caption;
	if (has_ext(path, ".pdf"))
		st = ap_figure_write_pdf(&f, path, &meta, diag);
	else if (has_ext(path, ".svg"))
		st = ap_figure_write_svg(&f, path, &meta, diag);
	else
		st = ap_figure_write_png(&f, path, 2.0, &meta, diag);
	ap_figure_free(&f);
	return st;
}

/* --- the report's figure ------------------------------------------------------------- */

/* The stage's vacuum curve: its motor's, or (no curve: the paper's model) the constant
 * curve of its average thrust over its burn time, built into 'tmp' (freed by the
 * caller). NULL when that cannot be built. */
static const struct ap_curve *stage_curve(const struct ap_stage *st, struct ap_curve *tmp)
{
	ap_curve_init(tmp);
	if (st->motor.curve)
		return st->motor.curve;
	tmp->m_prop = st->motor.m_prop;
	if (ap_curve_set_constant(tmp, st->motor.thrust, st->motor.burn_time, NULL) != AP_OK)
		return NULL;
	return tmp;
}

/* The net thrust at altitude of stage 'k' (0-based) from the trace's 'thrust' column,
 * its samples while that stage burns, scaled by 's', into arrays owned by 'f'. Returns
 * how many (0: none, or out of memory: then '*oom' is set). */
static size_t net_thrust(struct ap_figure *f, const struct ap_trace *tr, size_t k, double s, double **x,
                         double **y, int *oom)
{
	size_t i, n = 0;

	for (i = 0; i < tr->n; i++)
		n += tr->p[i].stage == (int)k + 1;
	if (!n)
		return 0;
	if (!(*x = ap_figure_alloc(f, n)) || !(*y = ap_figure_alloc(f, n))) {
		*oom = 1;
		return 0;
	}
	for (i = 0, n = 0; i < tr->n; i++)
		if (tr->p[i].stage == (int)k + 1) {
			(*x)[n] = tr->p[i].t;
			(*y)[n++] = isfinite(tr->p[i].thrust) ? tr->p[i].thrust * s : NAN;
		}
	return n;
}

/* Put the time axis of 'ch' around the burns of stages 'from' to 'to' (exclusive), with
 * room on both sides so the steps at ignition and burnout stay clear of the frame. */
static void burn_axis(struct ap_chart *ch, const struct ap_vehicle *v, size_t from, size_t to, double delay)
{
	double lo = v->stage[from].t_ignite + delay, hi = v->stage[to - 1].t_burnout + delay, pad = 0.04 * (hi - lo);
	struct ap_ticks t;

	if (!(hi > lo) || ap_ticks_linear(fmax(0, lo - pad), hi + pad, 6, &t) != 0)
		return;
	ch->x.min = t.lo;
	ch->x.max = t.hi;
}

/* The largest vacuum peak of the stages drawn in one panel, 'from' to 'to' (exclusive). */
static double panel_peak(const struct ap_vehicle *v, size_t from, size_t to)
{
	double peak = 0;
	size_t k;

	for (k = from; k < to; k++) {
		const struct ap_motor *m = &v->stage[k].motor;
		double p = m->curve ? m->curve->peak : m->thrust;

		if (p > peak)
			peak = p;
	}
	return peak;
}

/* The time from the launch to stage 1's ignition: a 3-DOF flight's ignition delay (an
 * air launch falls before it lights), which the stages' own times do not count. */
static double launch_delay(const struct ap_campaign *c)
{
	return c->flight.three_dof && c->vehicle.launch.ignition_delay_s > 0 ? c->vehicle.launch.ignition_delay_s : 0;
}

/* Draw stage 'k' into panel 'ch': its vacuum curve from its ignition, and its net thrust
 * at altitude when its motor has a nozzle exit area. Appends to 'cap' what it shows. */
static int stage_panel(struct ap_figure *f, struct ap_chart *ch, const struct ap_campaign *c, size_t k, double s,
                       const char *unit, int shared, char *cap, size_t capsize, char *alt, size_t altsize)
{
	static const enum ap_colour colour[] = { AP_BLUE, AP_GREEN, AP_PURPLE, AP_ORANGE };
	const struct ap_stage *st = &c->vehicle.stage[k];
	const struct ap_curve *cv;
	struct ap_curve tmp;
	double *x, *y, t_ign = st->t_ignite + launch_delay(c), isp;
	size_t n, used = strlen(cap), aused = strlen(alt);
	enum ap_colour col = shared ? colour[k % 4] : AP_BLUE;
	int oom = 0, back = st->motor.exit_area > 0;

	if (!(c->flight.t_end > t_ign)) { /* the flight ended first: an empty panel, and the caption says why */
		snprintf(cap + used, capsize - used, "%sstage %zu (%s): not flown, the flight ended at %.2f s, before "
		         "its ignition at %.2f s", used ? "; " : "", k + 1, st->motor.name, c->flight.t_end, t_ign);
		snprintf(alt + aused, altsize - aused, "%sstage %zu not flown", aused ? ", " : "", k + 1);
		if (!shared)
			ch->note = ap_figure_label(f, "not flown: the flight ended at %.2f s", c->flight.t_end);
		return 0;
	}
	if (!(cv = stage_curve(st, &tmp)))
		return 0; /* a motor that flew has a thrust: nothing to draw otherwise */
	if (!(n = curve_xy(f, cv, t_ign, s, &x, &y))) {
		ap_curve_free(&tmp);
		return -1;
	}
	isp = st->motor.curve ? curve_isp(cv) : ap_motor_isp(&st->motor);
	ap_chart_add_series(ch, AP_SERIES_LINE, shared || back ? ap_figure_label(f, "stage %zu%s", k + 1,
	                    back ? " vacuum" : "") : NULL, x, y, n, col);
	if (back && (n = net_thrust(f, &c->trace, k, s, &x, &y, &oom)) > 0)
		ap_chart_add_series(ch, AP_SERIES_LINE, ap_figure_label(f, "stage %zu at altitude", k + 1), x, y, n,
		                    AP_VERMILLION)->dashed = 1;
	if (!shared)
		ch->note = ap_figure_label(f, "Isp %.1f s", isp);
	snprintf(alt + aused, altsize - aused, "%sstage %zu %.4g %s average for %.2f s%s", aused ? ", " : "", k + 1,
	         ap_curve_average(cv) * s, unit, cv->burn_time, cv->constant ? " (constant)" : "");
	snprintf(cap + used, capsize - used, "%sstage %zu (%s): %s, %.4g %s average over %.2f s from %.2f s, "
	         "specific impulse %.1f s%s", used ? "; " : "", k + 1, st->motor.name,
	         st->motor.curve ? (cv->constant ? "a constant curve from its thrust-curve file" : "its thrust curve")
	                         : "constant thrust (the paper's model)",
	         ap_curve_average(cv) * s, unit, cv->burn_time, t_ign, isp,
	         back ? ap_figure_label(f, ", nozzle exit %.4g m\u00b2: net thrust at altitude dashed",
	                                st->motor.exit_area) : "");
	ap_curve_free(&tmp);
	return oom ? -1 : 0;
}

int ap_fig_thrust_stages(struct ap_figure *f, const struct ap_campaign *c, const char *method)
{
	const struct ap_vehicle *v = &c->vehicle;
	size_t np = v->nstages < AP_FIGURE_MAX_PANELS ? v->nstages : AP_FIGURE_MAX_PANELS, p, k, from, to;
	char cap[768] = "", alt[384] = "";
	int back = 0, curves = 0;
	/* a 3-DOF flight starts at its launch (a drop, say), not at a lift-off */
	const char *since = c->flight.three_dof ? "Time since launch (s)" : "Time since lift-off (s)";
	const char *from_s = c->flight.three_dof ? "launch" : "lift-off";

	ap_figure_init(f, "thrust", np, (int)np, AP_FIGURE_WIDTH, np > 1 ? FIG_HN : FIG_H1);
	for (k = 0; k < v->nstages; k++) {
		back |= v->stage[k].motor.exit_area > 0;
		curves |= v->stage[k].motor.curve != NULL;
	}
	for (p = 0; p < np; p++) {
		struct ap_chart *ch = &f->panel[p];
		const char *unit;
		double s;

		from = p;
		to = p + 1 < np ? p + 1 : v->nstages; /* the last panel holds the stages beyond it */
		s = thrust_scale(panel_peak(v, from, to), &unit);
		if (to - from > 1)
			ap_chart_init(ch, ap_figure_label(f, "(%c) Stages %zu\u2013%zu", (int)('a' + p), from + 1, to),
			              since, ap_figure_label(f, "Thrust (%s)", unit));
		else
			ap_chart_init(ch, ap_figure_label(f, "%s%s%s", np > 1 ? ap_figure_label(f, "(%c) ", (int)('a' + p)) : "",
			                                  np > 1 ? "" : "Stage 1, ", v->stage[from].motor.name),
			              since, ap_figure_label(f, "Thrust (%s)", unit));
		ch->y.min = 0;
		ch->y.max = headroom(panel_peak(v, from, to) * s);
		burn_axis(ch, v, from, to, launch_delay(c));
		ch->legend = AP_LEGEND_BOTTOM_RIGHT;
		for (k = from; k < to; k++)
			if (stage_panel(f, ch, c, k, s, unit, to - from > 1, cap, sizeof cap, alt, sizeof alt) != 0)
				return -1;
	}
	snprintf(f->title, sizeof f->title, "Thrust: each stage's thrust against time since %s", from_s);
	snprintf(f->caption, sizeof f->caption,
	         "The thrust each stage flew with in the reference flight (%s), against time since %s: %s. %s",
	         method, from_s, cap,
	         back ? "The solid lines are the vacuum thrust of the motor's curve; the dashed ones the net thrust the "
	                "flight integrated, vacuum thrust less the ambient pressure times the nozzle exit area."
	              : curves ? "No motor has a nozzle exit area, so the flight used the vacuum thrust as drawn (no "
	                         "back-pressure term)."
	                       : "No motor has a thrust curve or a nozzle exit area: each burns at its catalog "
	                         "average thrust, as in the paper, with no back-pressure term.");
	snprintf(f->alt, sizeof f->alt, "Thrust of each stage against time since %s: %s%s.", from_s, alt,
	         back ? "; the net thrust at altitude is below the vacuum thrust" : "");
	return 0;
}
