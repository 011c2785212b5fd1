/* report_sections.c: the text both index.html and report.pdf show (see report_sections.h). */
#include <config.h>

#include "report_sections.h"
#include "figures.h"
#include "verify_report.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *ap_report_num(char *buf, size_t size, double x, int dec)
{
	if (!isfinite(x))
		snprintf(buf, size, "\u2014");
	else
		snprintf(buf, size, "%.*f", dec, fabs(x) < 0.5 * pow(10, -dec) ? 0.0 : x);
	return buf;
}

static void add_row(struct ap_report_summary *s, const char *label, const char *value, const char *unit)
{
	struct ap_report_row *r = &s->flight[s->nflight++];

	snprintf(r->label, sizeof r->label, "%s", label);
	snprintf(r->value, sizeof r->value, "%s", value);
	snprintf(r->unit, sizeof r->unit, "%s", unit);
}

/* 'x' with 'dec' decimals, or "not reached" for an event the flight did not reach (NAN). */
static const char *reached(char *buf, size_t size, double x, int dec)
{
	if (!isfinite(x))
		snprintf(buf, size, "not reached");
	else
		ap_report_num(buf, size, x, dec);
	return buf;
}

/* A row of the flight table for an event: its value and unit, or "not reached". */
static void event_row(struct ap_report_summary *s, const char *label, double x, int dec, const char *unit)
{
	char b[64];

	add_row(s, label, reached(b, sizeof b, x, dec), isfinite(x) ? unit : "");
}


void ap_report_signed_num(char *buf, size_t size, double x, int dec)
{
	if (!isfinite(x))
		snprintf(buf, size, "\u2014");
	else if (fabs(x) < 0.5 * pow(10, -dec))
		snprintf(buf, size, "%.*f", dec, 0.0);
	else
		snprintf(buf, size, "%+.*f", dec, x);
}

/* --- tables ------------------------------------------------------------------------- */

/* Start 't' with its columns: "class:header" each ("num:Apogee (km)", ":Quantity"). */
static void table_init(struct ap_report_table *t, size_t ncols, const char *const *cols)
{
	size_t i;

	t->ncols = ncols < AP_REPORT_COLS ? ncols : AP_REPORT_COLS;
	t->nrows = 0;
	for (i = 0; i < t->ncols; i++) {
		const char *colon = strchr(cols[i], ':');

		snprintf(t->cls[i], sizeof t->cls[i], "%.*s", (int)(colon - cols[i]), cols[i]);
		snprintf(t->head[i], sizeof t->head[i], "%s", colon + 1);
	}
}

void ap_report_table_init(struct ap_report_table *t, size_t ncols, const char *const *cols)
{
	table_init(t, ncols, cols);
}

/* Append a row of t->ncols cells, one string argument each. A full table drops it. */
static void table_row(struct ap_report_table *t, ...)
{
	va_list ap;
	size_t i;

	if (t->nrows == AP_REPORT_ROWS)
		return;
	va_start(ap, t);
	for (i = 0; i < t->ncols; i++)
		snprintf(t->cell[t->nrows][i], AP_REPORT_CELL, "%s", va_arg(ap, const char *));
	va_end(ap);
	t->nrows++;
}

/* Scratch strings for one row's cells. */
struct cells {
	char c[AP_REPORT_COLS][AP_REPORT_CELL];
};

static const char *fmt(char *buf, const char *f, ...) __attribute__((format(printf, 2, 3)));
static const char *fmt(char *buf, const char *f, ...)
{
	va_list ap;

	va_start(ap, f);
	vsnprintf(buf, AP_REPORT_CELL, f, ap);
	va_end(ap);
	return buf;
}

static void build_motors(const struct ap_vehicle *v, struct ap_report_table *t)
{
	static const char *const cols[] = { "num:Stage", "name:Motor", "num:Burn time (s)", "num:Thrust (kN)",
		                            "num:Total impulse (MN\u00b7s)", "num:Isp (s)", "num:Loaded (kg)",
		                            "num:Propellant (kg)", "num:Burnout (kg)", "num:Diameter (m)",
		                            "num:Length (m)", "num:Mass fraction", "num:Maximum" };
	struct cells x;
	size_t i;

	table_init(t, 13, cols);
	for (i = 0; i < v->nstages; i++) {
		const struct ap_motor *m = &v->stage[i].motor;
		const struct ap_curve *cv = m->curve;
		/* a motor with a thrust curve flies the curve's burn, average and impulse */
		double tb = cv ? cv->burn_time : m->burn_time, thrust = cv ? ap_curve_average(cv) : m->thrust;
		double impulse = cv ? cv->total_impulse : m->total_impulse;
		double isp = cv ? cv->total_impulse / (m->m_prop * AP_MOTOR_ISP_G0) : ap_motor_isp(m);

		/* an impulse the file does not state is thrust x burn time, marked '*'; an unknown
		 * length is '-' (as `apogee motors` prints them) */
		ap_report_num(x.c[4], AP_REPORT_CELL, impulse > 0 ? impulse / 1e6 : NAN, 3);
		if (m->impulse_derived && !cv)
			strncat(x.c[4], "*", AP_REPORT_CELL - strlen(x.c[4]) - 1);
		table_row(t, fmt(x.c[0], "%zu", i + 1), m->name, fmt(x.c[2], "%.1f", tb),
		          fmt(x.c[3], "%.3f", thrust / 1e3), x.c[4], ap_report_num(x.c[5], AP_REPORT_CELL, isp, 1),
		          fmt(x.c[6], "%.1f", m->m_loaded), fmt(x.c[7], "%.1f", m->m_prop), fmt(x.c[8], "%.1f", m->m_burnout),
		          fmt(x.c[9], "%.3f", m->diameter), m->length > 0 ? fmt(x.c[10], "%.3f", m->length) : "-",
		          fmt(x.c[11], "%.4f", v->stage[i].mr), fmt(x.c[12], "%.4f", v->stage[i].mr_max));
	}
}

/* 1 when some stage's motor has a nozzle exit area: its thrust loses p_a A_e to the
 * ambient pressure, and the delta-v tables show that loss. Without one (the paper's
 * model) the column is left out rather than shown as zeros, so those tables stay as
 * they were. */
static int back_pressure(const struct ap_vehicle *v)
{
	size_t i;

	for (i = 0; i < v->nstages; i++)
		if (v->stage[i].motor.exit_area > 0)
			return 1;
	return 0;
}

/* A numerical error to two significant figures with its sign ("-0.18", "+3.6e-06"). */
static const char *err_num(char *buf, size_t size, double x)
{
	if (!isfinite(x))
		snprintf(buf, size, "\u2014");
	else if (x == 0)
		snprintf(buf, size, "0");
	else
		snprintf(buf, size, "%+.2g", x);
	return buf;
}

/* The stages table: each stage's delta-v and burnout, the pressure loss with an exit
 * area, and the delta-v's numerical error when 'e' was estimated (the last column, so
 * the others keep their places). */
static void build_stages(const struct ap_flight_result *r, int pressure, const struct ap_errbar *e,
                         struct ap_report_table *t)
{
	static const char *const cols[] = { "num:Stage", "num:Delta-v (km/s)", "num:Burnout time (s)",
		                            "num:Burnout altitude (km)", "num:Burnout speed (km/s)",
		                            "num:Pressure loss (km/s)", "num:Delta-v numerical error (m/s)" };
	const char *use[7];
	const size_t n = 5 + (pressure != 0) + (e->done != 0);
	struct cells x;
	size_t i, k;

	for (i = 0, k = 0; i < 7; i++)
		if ((i != 5 || pressure) && (i != 6 || e->done))
			use[k++] = cols[i];
	table_init(t, n, use);
	for (i = 0; i < r->nstages; i++) {
		ap_report_num(x.c[5], AP_REPORT_CELL, r->budget[i].pressure_loss / 1000, 3);
		err_num(x.c[6], AP_REPORT_CELL, e->stage_dv[i]);
		table_row(t, fmt(x.c[0], "%zu", i + 1), ap_report_num(x.c[1], AP_REPORT_CELL, r->stage_dv[i] / 1000, 3),
		          ap_report_num(x.c[2], AP_REPORT_CELL, r->burnout[i].t, 2),
		          ap_report_num(x.c[3], AP_REPORT_CELL, r->burnout[i].h / 1000, 3),
		          ap_report_num(x.c[4], AP_REPORT_CELL, r->burnout[i].v / 1000, 3), pressure ? x.c[5] : x.c[6],
		          x.c[6]);
	}
}

/* Decimals for our side of a comparison: enough to show the difference from a figure
 * the paper gives to four digits. */
static int ref_decimals(const char *unit)
{
	return strcmp(unit, "s") == 0 ? 2 : 3;
}

/* Decimals to print a difference 'x' with: 'dec', or as many as show two significant
 * digits where 'dec' would print a nonzero difference as 0 (a row of 0.000 beside a
 * relative -0.02 % read as a contradiction); at most 9. */
static int shown_decimals(double x, int dec)
{
	const double a = fabs(x);

	if (!(a > 0) || a >= 0.5 * pow(10, -dec))
		return dec;
	return (int)fmin(9, ceil(-log10(a)) + 1);
}

/* Add "Left out: 'why'." to 'note' unless it says so already. */
static void note_once(char *note, size_t size, const char *why)
{
	size_t used = strlen(note);

	if (strstr(note, why))
		return;
	snprintf(note + used, size - used, "%sLeft out of the comparison: %s.", used ? " " : "", why);
}

static void build_comparison(const struct ap_campaign *c, const struct ap_reference *ref, struct ap_report_summary *s)
{
	const char *cols[] = { ":Quantity", "num:", "num:apogee", "num:Difference", "num:Relative", "unit:Unit" };
	struct ap_report_table *t = &s->comparison;
	char why[400];
	struct cells x;
	size_t i;

	table_init(t, 6, cols);
	snprintf(t->head[1], sizeof t->head[1], "%s", ref->title);
	if (!ap_reference_matches(ref, c, why, sizeof why)) {
		snprintf(s->compare_note, sizeof s->compare_note, "No comparison with %s: %s.", ref->title, why);
		return;
	}
	s->compare = 1;
	for (i = 0; i < ref->n; i++) {
		const struct ap_reference_row *rr = &ref->row[i];
		double ours = ap_reference_ours(c, rr->quantity);
		int dec = ref_decimals(rr->unit);

		if (!ap_reference_row_matches(ref, rr, c, why, sizeof why)) {
			note_once(s->compare_note, sizeof s->compare_note, why);
			continue;
		}
		ap_report_num(x.c[2], AP_REPORT_CELL, ours, dec);
		snprintf(x.c[3], AP_REPORT_CELL, "\u2014");
		snprintf(x.c[4], AP_REPORT_CELL, "\u2014");
		if (isfinite(ours)) {
			const double diff = ours - rr->value, rel = 100 * diff / rr->value;

			ap_report_signed_num(x.c[3], AP_REPORT_CELL, diff, shown_decimals(diff, dec));
			ap_report_signed_num(x.c[4], AP_REPORT_CELL - 4, rel, shown_decimals(rel, 2));
			strcat(x.c[4], " %");
		}
		table_row(t, rr->label, rr->text, x.c[2], x.c[3], x.c[4], rr->unit);
	}
}

static void sweep_row(struct ap_report_table *t, const char *study, const struct ap_sweep *s, int slope)
{
	struct cells x;

	table_row(t, study, fmt(x.c[1], "%zu", s->n), ap_report_num(x.c[2], AP_REPORT_CELL, s->point[s->worst].apogee / 1000, 3),
	          fmt(x.c[3], "%.4f", s->point[s->worst].mr_overall),
	          ap_report_num(x.c[4], AP_REPORT_CELL, s->point[s->best].apogee / 1000, 3),
	          fmt(x.c[5], "%.4f", s->point[s->best].mr_overall),
	          ap_report_num(x.c[6], AP_REPORT_CELL, slope ? ap_figures_sweep_slope(s) : NAN, 1));
}

static void build_sweeps(const struct ap_campaign *c, struct ap_report_table *t)
{
	static const char *const cols[] = { "name:Study", "num:Flights", "num:Lowest apogee (km)", "num:at overall MR",
		                            "num:Highest apogee (km)", "num:at overall MR",
		                            "num:Slope (km per unit MR)" };
	char b[96];
	size_t k;

	table_init(t, 7, cols);
	if (c->grid.n)
		sweep_row(t, "Mass-fraction grid (Fig. 5)", &c->grid, 0);
	for (k = 0; k < c->vehicle.nstages && c->stage[k].n; k++) {
		snprintf(b, sizeof b, "Stage %zu alone (Fig. 8%c)", k + 1, (int)('a' + k));
		sweep_row(t, b, &c->stage[k], 1);
	}
}

/* An error in m with three significant digits in fixed point: -18054, -91.4, -0.000139. */
static const char *err_text(char *buf, double e)
{
	int dec = e == 0 || !isfinite(e) ? 0 : 2 - (int)floor(log10(fabs(e)));

	if (!isfinite(e))
		snprintf(buf, AP_REPORT_CELL, "\u2014");
	else
		snprintf(buf, AP_REPORT_CELL, "%+.*f", dec < 0 ? 0 : dec > 9 ? 9 : dec, e);
	return buf;
}

/* The convergence table and its words: what varied, and the converged value. */
static void build_convergence(const struct ap_campaign *c, const struct ap_campaign_def *def,
                              struct ap_report_summary *s)
{
	static const char *const cols[] = { "num:", "num:Apogee (km)", "num:Change (km)", "num:Apogee time (s)",
		                            "num:Change (s)", "num:Steps", "num:RHS evaluations",
		                            "num:Error vs converged (m)" };
	const struct ap_flight_opts *ro = &c->conv_ref_opts;
	int tol = c->opts.method == AP_METHOD_DOPRI5;
	struct ap_report_table *t = &s->convergence;
	size_t i, used = 0;
	struct cells x;

	table_init(t, 8, cols);
	snprintf(t->head[0], sizeof t->head[0], "%s", tol ? "Relative tolerance rtol" : "Time step dt (s)");
	snprintf(s->conv_title, sizeof s->conv_title, "%s", tol ? "Tolerance convergence" : "Time-step convergence");
	if (!c->nconv)
		return;
	for (i = 0; i < c->nconv; i++) {
		const struct ap_converge_point *p = &c->conv[i], *q = i ? &c->conv[i - 1] : NULL;

		if (q) {
			ap_report_signed_num(x.c[2], AP_REPORT_CELL, (p->apogee - q->apogee) / 1000, 4);
			ap_report_signed_num(x.c[4], AP_REPORT_CELL, p->t_apogee - q->t_apogee, 2);
		}
		table_row(t, fmt(x.c[0], "%g", tol ? p->rtol : p->dt), reached(x.c[1], AP_REPORT_CELL, p->apogee / 1000, 4),
		          q ? x.c[2] : "", reached(x.c[3], AP_REPORT_CELL, p->t_apogee, 2), q ? x.c[4] : "",
		          fmt(x.c[5], "%llu", p->steps), fmt(x.c[6], "%llu", p->rhs_evals),
		          err_text(x.c[7], p->apogee - c->conv_ref.apogee));
	}
	for (i = 0; i < c->nconv && used < sizeof s->conv_values; i++)
		used += (size_t)snprintf(s->conv_values + used, sizeof s->conv_values - used, "%s%s%g", i ? ", " : "",
		                         tol && !i ? "rtol " : "", tol ? c->conv[i].rtol : c->conv[i].dt);
	if (used < sizeof s->conv_values)
		snprintf(s->conv_values + used, sizeof s->conv_values - used, "%s", tol ? " (atol = rtol \u00d7 1e-3)" : " s");
	if (!isfinite(c->conv_ref.apogee)) {
		snprintf(s->conv_text, sizeof s->conv_text,
		         "%s flown once per %s, %zu runs. The converged run (DOPRI5 at rtol %g) reaches no apogee (the "
		         "flight ends: %s), so there is no error to measure.",
		         tol ? "DOPRI5" : c->opts.method == AP_METHOD_RK4 ? "RK4" : "Euler", tol ? "tolerance" : "time step",
		         c->nconv, ro->rtol, ap_flight_end_name(c->conv_ref.end));
		return;
	}
	snprintf(s->conv_text, sizeof s->conv_text,
	         "%s flown once per %s of %s, %zu runs, the mass fractions and model as above. Each error is the apogee "
	         "minus the converged apogee, %.6f km at %.3f s, from a separate DOPRI5 run at rtol %g, atol %g (%llu "
	         "evaluations).", tol ? "DOPRI5" : c->opts.method == AP_METHOD_RK4 ? "RK4" : "Euler",
	         tol ? "tolerance" : "time step",
	         !tol ? "the definition's [convergence] dt_s list"
	         : def->nconv_rtol ? "the definition's [convergence] rtol list"
	                           : "the default list (the definition gives no [convergence] rtol)",
	         c->nconv, c->conv_ref.apogee / 1000, c->conv_ref.t_apogee, ro->rtol, ro->atol, c->conv_ref.rhs_evals);
}

static void verify_row(struct ap_report_table *t, const char *label, double a, double b, int dec, const char *unit)
{
	struct cells x;

	ap_report_signed_num(x.c[3], AP_REPORT_CELL, a - b, dec);
	table_row(t, label, ap_report_num(x.c[1], AP_REPORT_CELL, a, dec), ap_report_num(x.c[2], AP_REPORT_CELL, b, dec),
	          isfinite(a - b) ? x.c[3] : "\u2014", unit);
}

static void atm_row(struct ap_report_table *t, const char *label, const struct ap_flight_result *r, double base)
{
	struct cells x;

	ap_report_signed_num(x.c[2], AP_REPORT_CELL, (r->apogee - base) / 1000, 3);
	table_row(t, label, ap_report_num(x.c[1], AP_REPORT_CELL, r->apogee / 1000, 3),
	          isfinite(r->apogee - base) ? x.c[2] : "\u2014", ap_report_num(x.c[3], AP_REPORT_CELL, r->mach_max_up, 3),
	          ap_report_num(x.c[4], AP_REPORT_CELL, r->mach_max_down, 3),
	          ap_report_num(x.c[5], AP_REPORT_CELL, r->q_max_ascent / 1000, 1));
}

static void build_verification(const struct ap_campaign *c, struct ap_report_summary *s)
{
	static const char *const vcols[] = { "name:Quantity", "num:This report", "num:Converged", "num:Difference",
		                             "unit:Unit" };
	static const char *const bcols[] = { "num:Stage", "num:Ideal (km/s)", "num:Gravity loss (km/s)",
		                             "num:Drag loss (km/s)", "num:Achieved (km/s)" };
	static const char *const pcols[] = { "num:Stage", "num:Ideal (km/s)", "num:Gravity loss (km/s)",
		                             "num:Drag loss (km/s)", "num:Pressure loss (km/s)",
		                             "num:Achieved (km/s)" };
	int pressure = back_pressure(&c->vehicle);
	static const char *const acols[] = { "name:Atmosphere", "num:Apogee (km)", "num:vs the paper's (km)",
		                             "num:Mach, ascent", "num:Mach, descent", "num:Max q, ascent (kPa)" };
	const struct ap_flight_result *e = &c->flight, *v = &c->converged;
	char label[64];
	struct cells x;
	size_t i;

	table_init(&s->verify, 5, vcols);
	if (pressure)
		table_init(&s->budget, 6, pcols);
	else
		table_init(&s->budget, 5, bcols);
	table_init(&s->atmos, 6, acols);
	if (!c->verified)
		return;
	verify_row(&s->verify, "Maximum altitude", e->apogee / 1000, v->apogee / 1000, 3, "km");
	verify_row(&s->verify, "Apogee time", e->t_apogee, v->t_apogee, 3, "s");
	verify_row(&s->verify, "Passes 100 km going up", e->t_karman_up, v->t_karman_up, 3, "s");
	verify_row(&s->verify, "Re-enters 100 km going down", e->t_karman_down, v->t_karman_down, 3, "s");
	verify_row(&s->verify, "Returns to the ground", e->t_impact, v->t_impact, 3, "s");
	verify_row(&s->verify, "Maximum Mach number, ascent", e->mach_max_up, v->mach_max_up, 4, "");
	verify_row(&s->verify, "Maximum Mach number, descent", e->mach_max_down, v->mach_max_down, 4, "");
	verify_row(&s->verify, "Maximum dynamic pressure, ascent", e->q_max_ascent / 1000, v->q_max_ascent / 1000, 2,
	           "kPa");
	verify_row(&s->verify, "Maximum dynamic pressure, descent", e->q_max_descent / 1e6, v->q_max_descent / 1e6, 3,
	           "MPa");
	verify_row(&s->verify, "Maximum acceleration, ascent", e->accel_max_ascent_g0, v->accel_max_ascent_g0, 3,
	           "g\u2080");
	verify_row(&s->verify, "Maximum acceleration, descent", e->accel_max_descent_g0, v->accel_max_descent_g0, 3,
	           "g\u2080");
	for (i = 0; i < c->vehicle.nstages; i++) {
		snprintf(label, sizeof label, "Stage %zu delta-v", i + 1);
		verify_row(&s->verify, label, e->stage_dv[i] / 1000, v->stage_dv[i] / 1000, 4, "km/s");
	}
	atm_row(&s->atmos, "The paper's table, linear in density (the paper's)", &c->atm_linear, c->atm_linear.apogee);
	atm_row(&s->atmos, "The paper's table, linear in log(density)", &c->atm_log, c->atm_linear.apogee);
	atm_row(&s->atmos, "U.S. Standard Atmosphere 1976", &c->atm_us1976, c->atm_linear.apogee);
	for (i = 0; i < c->vehicle.nstages; i++) {
		const struct ap_dv_budget *b = &v->budget[i];

		ap_report_num(x.c[1], AP_REPORT_CELL, b->ideal / 1000, 4);
		ap_report_num(x.c[2], AP_REPORT_CELL, b->gravity_loss / 1000, 4);
		ap_report_num(x.c[3], AP_REPORT_CELL, b->drag_loss / 1000, 4);
		ap_report_num(x.c[4], AP_REPORT_CELL, b->pressure_loss / 1000, 4);
		ap_report_num(x.c[5], AP_REPORT_CELL, b->achieved / 1000, 4);
		if (pressure)
			table_row(&s->budget, fmt(x.c[0], "%zu", i + 1), x.c[1], x.c[2], x.c[3], x.c[4], x.c[5]);
		else
			table_row(&s->budget, fmt(x.c[0], "%zu", i + 1), x.c[1], x.c[2], x.c[3], x.c[5]);
	}
}

/* The verification suite's checks, as one table, and what ran in words. */
static void build_checks(const struct ap_campaign *c, const struct ap_campaign_def *def,
                         const struct ap_reference *ref, struct ap_report_summary *s)
{
	static const char *const cols[] = { "name:ID", ":Check", ":Expected from", "num:Expected", "num:Achieved",
		                            "unit:Unit", "num:Error", "num:Tolerance", ":Result" };
	struct ap_verify_suite suite;
	char e[48], a[48], err[48], tol[48];
	size_t i, failed, used;
	int have[AP_VERIFY_NGROUPS] = { 0 };

	table_init(&s->checks, 9, cols);
	if (!c->verified)
		return;
	ap_verify_campaign_suite(&suite, c, ref, def->reference);
	for (i = 0; i < suite.n; i++) {
		const struct ap_verify_check *k = &suite.check[i];

		have[k->group] = 1;
		ap_verify_check_text(k, 7, e, a, err, tol, sizeof e);
		table_row(&s->checks, k->id, k->what, k->source, e, a, k->unit, err, tol, k->pass ? "PASS" : "FAIL");
	}
	failed = ap_verify_failures(&suite);
	used = (size_t)snprintf(s->checks_text, sizeof s->checks_text,
	                        "The verification suite, the checks the command apogee verify runs, here on this report's run: "
	                        "%zu checks, %zu passed, %zu failed. Each passes when its error is within its tolerance. "
	                        "The closed forms and orders fly this report's vehicle without drag (DOPRI5 at rtol "
	                        "1e-12, uniform gravity g0 unless said) and measure against the exact solution of its "
	                        "equations; reported numbers agree to one unit in their last printed digit; US 1976 "
	                        "is held to its published values.",
	                        suite.n, suite.n - failed, failed);
	if (!have[AP_VERIFY_CLOSED_FORM] && used < sizeof s->checks_text)
		used += (size_t)snprintf(s->checks_text + used, sizeof s->checks_text - used,
		                         " No closed forms or orders: %s.", c->checks_note[0] ? c->checks_note : "none ran");
	if (!have[AP_VERIFY_REFERENCE] && used < sizeof s->checks_text)
		used += (size_t)snprintf(s->checks_text + used, sizeof s->checks_text - used,
		                         " No reported numbers: %s.", ref ? "this run is not the reference's run"
		                                                          : "the definition names no reference");
	if (!have[AP_VERIFY_ATMOSPHERE] && used < sizeof s->checks_text)
		snprintf(s->checks_text + used, sizeof s->checks_text - used, " No US 1976 checks: the standard was not "
		         "loaded.");
}

/* --- the summary ------------------------------------------------------------------------ */

/* A design load with when and where it peaks: a pressure 'pa' in the unit that fits (kPa
 * below 1 MPa, MPa above), else an acceleration in g0; "not reached" when it never was. */
static void load_row(struct ap_report_summary *s, const char *label, double v, double t, double h, int pressure)
{
	char b[96];

	if (!isfinite(v))
		snprintf(b, sizeof b, "not reached");
	else if (pressure)
		snprintf(b, sizeof b, "%.*f %s at %.2f s, %.3f km", v < 1e6 ? 1 : 3, v < 1e6 ? v / 1e3 : v / 1e6,
		         v < 1e6 ? "kPa" : "MPa", t, h / 1000);
	else
		snprintf(b, sizeof b, "%.3f g\u2080 at %.2f s, %.3f km", v, t, h / 1000);
	add_row(s, label, b, "");
}

/* The flight's method as the error bars name it: "Euler dt 0.01 s", "DOPRI5 rtol 1e-09". */
static const char *errbar_method(const struct ap_flight_opts *o, char *buf, size_t size)
{
	if (o->method == AP_METHOD_DOPRI5)
		snprintf(buf, size, "DOPRI5 rtol %g", o->rtol);
	else
		snprintf(buf, size, "%s dt %g s", o->method == AP_METHOD_RK4 ? "RK4" : "Euler", o->dt);
	return buf;
}

/* "numerical error -0.18 km, Euler dt 0.01 s" into 'buf' for error 'x' (in the unit
 * shown, 'unit'), or "" when 'e' was not estimated or 'x' is not a number; 'rounding' > 0
 * (a number located to a step) is added as "±0.015 s located to a step". */
static void numerr_text(char *buf, size_t size, const struct ap_errbar *e, double x, double rounding,
                     const char *unit)
{
	char n[32], r[32], m[64];

	buf[0] = '\0';
	if (!e->done || !isfinite(x))
		return;
	if (rounding > 0)
		snprintf(r, sizeof r, " \u00b1%.2g%s%s", rounding, unit[0] ? " " : "", unit);
	else
		r[0] = '\0';
	snprintf(buf, size, "numerical error %s%s%s%s%s, %s", err_num(n, sizeof n, x), unit[0] ? " " : "", unit, r,
	         rounding > 0 ? " (a step time)" : "", errbar_method(&e->opts, m, sizeof m));
}

/* The numerical error of the row just added (see numerr_text). */
static void row_err(struct ap_report_summary *s, const struct ap_errbar *e, double x, double rounding,
                    const char *unit)
{
	numerr_text(s->flight[s->nflight - 1].err, sizeof s->flight[0].err, e, x, rounding, unit);
}

/* The same for a row of two numbers ("a / b"). */
static void row_err2(struct ap_report_summary *s, const struct ap_errbar *e, double x, double y, const char *unit)
{
	char a[32], b[32], m[64];

	if (!e->done || !(isfinite(x) || isfinite(y)))
		return;
	snprintf(s->flight[s->nflight - 1].err, sizeof s->flight[0].err, "numerical error %s / %s%s%s, %s",
	         err_num(a, sizeof a, x), err_num(b, sizeof b, y), unit[0] ? " " : "", unit,
	         errbar_method(&e->opts, m, sizeof m));
}

/* How the numerical errors were estimated, for the note under the flight rows. */
static void build_errbar_note(const struct ap_campaign *c, struct ap_report_summary *s)
{
	const struct ap_errbar *e = &c->errbar;
	char m[64], fine[96];
	size_t used;

	if (!e->done)
		return;
	errbar_method(&e->opts, m, sizeof m);
	if (e->method == AP_METHOD_DOPRI5) {
		snprintf(fine, sizeof fine, "rtol %g and atol %g", e->rerun_opts.rtol, e->rerun_opts.atol);
		snprintf(s->errbar_note, sizeof s->errbar_note, "Numerical error: each number's integration error "
		         "(%s), the value minus a better value, estimated from a second flight at %s: its error "
		         "scales about with the tolerance, so the error is the difference \u00d7 %.4g (%g/%g). It is "
		         "the integrator's error alone, apart from any dispersion and from the model's own.", m, fine,
		         e->factor, e->opts.rtol / e->rerun_opts.rtol, e->opts.rtol / e->rerun_opts.rtol - 1);
		return;
	}
	snprintf(s->errbar_note, sizeof s->errbar_note, "Numerical error: each number's integration error (%s), the "
	         "value minus a better value, estimated by Richardson extrapolation from a second flight at dt %g s: "
	         "error(dt) \u2248 (x(dt) \u2212 x(dt/2)) \u00d7 2^p/(2^p \u2212 1) with p = %d for %s%s. It is "
	         "the integrator's error alone, apart from any dispersion and from the model's own.", m,
	         e->rerun_opts.dt, e->order, e->method == AP_METHOD_RK4 ? "RK4" : "Euler",
	         e->method == AP_METHOD_RK4 ? " (16/15 of the difference)" : ", twice the difference");
	used = strlen(s->errbar_note);
	if (e->step_rounding[AP_EB_T_APOGEE] > 0)
		snprintf(s->errbar_note + used, sizeof s->errbar_note - used, " Euler's apogee is its highest step end, "
		         "so the apogee time is a step time: rounded to the step by up to %g s (dt/2) beside its "
		         "integration error, and its estimate, a difference of two such times, by up to %.2g s (the "
		         "\u00b1 shown).", e->opts.dt / 2, e->step_rounding[AP_EB_T_APOGEE]);
}

static void build_flight(const struct ap_campaign *c, struct ap_report_summary *s)
{
	const struct ap_flight_result *r = &c->flight;
	const struct ap_errbar *e = &c->errbar;
	const double *er = e->err;
	char b[96], b2[64];

	ap_figures_mr_text(&c->vehicle, b, sizeof b);
	add_row(s, "Stage mass fractions", b, "");
	add_row(s, "Overall mass fraction", ap_report_num(b, sizeof b, ap_vehicle_mr_overall(&c->vehicle), 4), "");
	event_row(s, "Maximum altitude", r->apogee / 1000, 3, "km");
	row_err(s, e, er[AP_EB_APOGEE] / 1000, 0, "km");
	numerr_text(s->lede_err, sizeof s->lede_err, e, er[AP_EB_APOGEE] / 1000, 0, "km");
	if (!isfinite(r->apogee)) {
		snprintf(b, sizeof b, "%.3f km at %.2f s (the flight ended: %s)", r->h_max / 1000, r->t_h_max,
		         ap_flight_end_name(r->end));
		add_row(s, "Highest altitude reached", b, "");
	}
	event_row(s, "Apogee time", r->t_apogee, 2, "s");
	row_err(s, e, er[AP_EB_T_APOGEE], e->step_rounding[AP_EB_T_APOGEE], "s");
	snprintf(b, sizeof b, "%s / %s", reached(b2, 32, r->mach_max_up, 3), reached(b2 + 32, 32, r->mach_max_down, 3));
	add_row(s, "Maximum Mach, ascent / descent", b, "");
	row_err2(s, e, er[AP_EB_MACH_MAX_ASCENT], er[AP_EB_MACH_MAX_DESCENT], "");
	snprintf(b, sizeof b, "%s to %s", reached(b2, 32, r->t_karman_up, 2), reached(b2 + 32, 32, r->t_karman_down, 2));
	add_row(s, "Above 100 km", isfinite(r->t_karman_up) ? b : "not reached", isfinite(r->t_karman_down) ? "s" : "");
	row_err2(s, e, er[AP_EB_T_KARMAN_UP], er[AP_EB_T_KARMAN_DOWN], "s");
	event_row(s, "Time above 100 km", r->t_karman_down - r->t_karman_up, 2, "s");
	row_err(s, e, er[AP_EB_T_KARMAN_DOWN] - er[AP_EB_T_KARMAN_UP], 0, "s");
	event_row(s, "Impact (crash) time", r->t_impact, 2, "s");
	row_err(s, e, er[AP_EB_T_IMPACT], 0, "s");
	event_row(s, "Impact speed", r->v_impact, 1, "m/s");
	row_err(s, e, er[AP_EB_V_IMPACT], 0, "m/s");
	load_row(s, "Maximum dynamic pressure, ascent", r->q_max_ascent, r->t_q_max_ascent, r->h_q_max_ascent, 1);
	row_err(s, e, r->q_max_ascent < 1e6 ? er[AP_EB_Q_MAX_ASCENT] / 1e3 : er[AP_EB_Q_MAX_ASCENT] / 1e6, 0,
	        r->q_max_ascent < 1e6 ? "kPa" : "MPa");
	load_row(s, "Maximum dynamic pressure, descent", r->q_max_descent, r->t_q_max_descent, r->h_q_max_descent, 1);
	row_err(s, e, r->q_max_descent < 1e6 ? er[AP_EB_Q_MAX_DESCENT] / 1e3 : er[AP_EB_Q_MAX_DESCENT] / 1e6, 0,
	        r->q_max_descent < 1e6 ? "kPa" : "MPa");
	load_row(s, "Maximum acceleration, ascent", r->accel_max_ascent_g0, r->t_accel_max_ascent, r->h_accel_max_ascent,
	         0);
	row_err(s, e, er[AP_EB_ACCEL_MAX_ASCENT], 0, "g\u2080");
	load_row(s, "Maximum acceleration, descent", r->accel_max_descent_g0, r->t_accel_max_descent,
	         r->h_accel_max_descent, 0);
	row_err(s, e, er[AP_EB_ACCEL_MAX_DESCENT], 0, "g\u2080");
	snprintf(b, sizeof b, "%llu", r->steps);
	add_row(s, "Integration steps", b, "");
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

static void add_range(struct ap_report_summary *s, const char *label, const char *value)
{
	struct ap_report_kv *r = &s->ranges[s->nranges++];

	snprintf(r->label, sizeof r->label, "%s", label);
	snprintf(r->value, sizeof r->value, "%s", value);
}

/* What thrust the stages flew with, in words, into s->thrust: the paper's constant
 * catalog thrust, or a stage's thrust curve (its file and points), and the nozzle exit
 * area of each motor that has one (the back-pressure term). */
static void build_thrust(const struct ap_vehicle *v, struct ap_report_summary *s)
{
	size_t i, used = 0, curves = 0, areas = 0;
	char *b = s->thrust;
	size_t size = sizeof s->thrust;

	for (i = 0; i < v->nstages; i++) {
		curves += v->stage[i].motor.curve != NULL;
		areas += v->stage[i].motor.exit_area > 0;
	}
	if (!curves && !areas) {
		snprintf(b, size, "each stage's catalog average thrust, constant over its burn time (the paper's model), "
		         "a vacuum value with no back-pressure term");
		return;
	}
	b[0] = '\0';
	for (i = 0; i < v->nstages && used < size; i++) {
		const struct ap_motor *m = &v->stage[i].motor;
		const char *path = m->curve ? m->curve->path : "";
		const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;

		if (m->curve)
			snprintf(b + used, size - used, "%sstage %zu thrust curve %s (%zu points)", i ? "; " : "", i + 1,
			         base[0] ? base : m->curve->name, m->curve->n);
		else
			snprintf(b + used, size - used, "%sstage %zu constant catalog thrust", i ? "; " : "", i + 1);
		used = strlen(b);
		if (m->exit_area > 0 && used < size)
			snprintf(b + used, size - used, ", nozzle exit area %.4g m\u00b2", m->exit_area);
		used = strlen(b);
	}
	if (used < size)
		snprintf(b + used, size - used, areas ? "; the net thrust is the vacuum thrust less the ambient pressure "
		         "\u00d7 the exit area" : "; vacuum thrust, no back-pressure term");
	if (curves)
		snprintf(s->motors_note, sizeof s->motors_note, "A motor with a thrust curve shows the curve's burn time, "
		         "average thrust (its impulse over its burn time), impulse and specific impulse; masses and "
		         "sizes are the motor file's.");
}

/* The inputs: the model in words and the studies' ranges. */
static void build_inputs(const struct ap_campaign *c, const struct ap_campaign_def *def, struct ap_report_summary *s)
{
	const struct ap_atmos *a = c->atm;
	char b[512];

	ap_figures_method_text(&c->opts, s->method, sizeof s->method);
	snprintf(s->model, sizeof s->model, "%s gravity, drag %s",
	         ap_gravity_name(c->opts.gravity), c->opts.drag ? "on" : "off");
	if (a->kind == AP_ATMOS_US1976)
		snprintf(s->atmosphere, sizeof s->atmosphere, "U.S. Standard Atmosphere 1976; %s Cd(Mach) table",
		         c->vehicle.aero);
	else
		snprintf(s->atmosphere, sizeof s->atmosphere, "%s table, %s; %s Cd(Mach) table",
		         strrchr(a->path, '/') ? strrchr(a->path, '/') + 1 : a->path,
		         a->log_density ? "linear in log(density)" : "linear in density", c->vehicle.aero);
	if (c->grid.n) {
		range_text(c->grid_range, c->vehicle.nstages, b, sizeof b);
		add_range(s, "Grid (Fig. 5)", b);
	}
	if (c->stage[0].n) {
		snprintf(b, sizeof b, "each stage over %s, the others at the reference values", def->stage_sweep);
		add_range(s, "Stage sweeps (Fig. 8)", b);
	}
	if (c->nconv)
		add_range(s, c->opts.method == AP_METHOD_DOPRI5 ? "Convergence tolerances" : "Convergence time steps",
		          s->conv_values);
}

/* --- the 3-DOF flight's orbit ---------------------------------------------------------- */

/* An apogee altitude in km: "unbound" for an open orbit. */
static const char *apogee_cell(char *buf, double apo_m)
{
	if (isinf(apo_m) && apo_m > 0)
		snprintf(buf, AP_REPORT_CELL, "unbound");
	else
		ap_report_num(buf, AP_REPORT_CELL, apo_m / 1000, 1);
	return buf;
}

static void orbit_row(struct ap_report_table *t, const char *event, double time, const struct ap_orbit_elems *o)
{
	struct cells x;

	table_row(t, event, ap_report_num(x.c[1], AP_REPORT_CELL, time, 2),
	          ap_report_num(x.c[2], AP_REPORT_CELL, o->perigee_alt_m / 1000, 1), apogee_cell(x.c[3], o->apogee_alt_m),
	          ap_report_num(x.c[4], AP_REPORT_CELL, o->eccentricity, 5),
	          ap_report_num(x.c[5], AP_REPORT_CELL, o->sma_m / 1000, 1),
	          ap_report_num(x.c[6], AP_REPORT_CELL, o->inclination_deg, 2));
}

/* "28.50\u00b0 N, 79.50\u00b0 W" */
static const char *latlon(char *buf, size_t size, double lat, double lon)
{
	snprintf(buf, size, "%.2f\u00b0 %c, %.2f\u00b0 %c", fabs(lat), lat < 0 ? 'S' : 'N', fabs(lon), lon < 0 ? 'W' : 'E');
	return buf;
}

static void build_launch(const struct ap_vehicle *v, struct ap_report_summary *s)
{
	const struct ap_launch *l = &v->launch;
	char speed[64], at[96], ll[64];

	if (!isnan(l->mach))
		snprintf(speed, sizeof speed, "Mach %.2f", l->mach);
	else
		snprintf(speed, sizeof speed, "%.1f m/s", l->speed_mps);
	if (l->altitude_m > 0)
		snprintf(at, sizeof at, "%.1f km up at ", l->altitude_m / 1000);
	else
		at[0] = '\0';
	snprintf(s->launch, sizeof s->launch, "%s%s at %s, %.1f\u00b0 above the horizontal, heading %.1f\u00b0%s",
	         at, latlon(ll, sizeof ll, l->latitude_deg, l->longitude_deg), speed, l->flight_path_angle_deg,
	         l->heading_deg, l->ignition_delay_s > 0 ? "" : "; stage 1 lights at once");
	if (l->ignition_delay_s > 0) {
		size_t used = strlen(s->launch);

		snprintf(s->launch + used, sizeof s->launch - used, "; stage 1 lights %.2f s later", l->ignition_delay_s);
	}
	snprintf(s->flown, sizeof s->flown, "launched %s%s at %s, %.1f\u00b0 above the horizontal, heading %.1f\u00b0, "
	         "and flown in three degrees of freedom over a %s planet", at,
	         latlon(ll, sizeof ll, l->latitude_deg, l->longitude_deg), speed, l->flight_path_angle_deg,
	         l->heading_deg, v->planet.rotation_rad_s != 0 ? "rotating" : "non-rotating");
}

static void build_orbit(const struct ap_campaign *c, struct ap_report_summary *s)
{
	static const char *const cols[] = { "name:Event", "num:Time (s)", "num:Perigee altitude (km)",
		                            "num:Apogee altitude (km)", "num:Eccentricity", "num:Semi-major axis (km)",
		                            "num:Inclination (\u00b0)" };
	const struct ap_flight_result *r = &c->flight;
	char b[64], ll[64];
	size_t i, used;
	int reached_done = 0;

	s->three_dof = 1;
	build_launch(&c->vehicle, s);
	snprintf(s->orbit_intro, sizeof s->orbit_intro, "The osculating orbit (two bodies, the planet's gravitational "
	         "parameter) at each burnout, where the flight reached orbit and at the end of the run. A perigee "
	         "below the surface (negative) is an arc that comes back down.");
	table_init(&s->orbit, 7, cols);
	/* in time order: the orbit may be reached during the last burn */
	for (i = 0; i < r->nstages; i++)
		if (!isnan(r->burnout[i].t)) {
			if (!isnan(r->t_orbit) && r->t_orbit <= r->burnout[i].t && !reached_done++)
				orbit_row(&s->orbit, "Orbit reached", r->t_orbit, &r->orbit_reached);
			snprintf(b, sizeof b, "Stage %zu burnout", i + 1);
			orbit_row(&s->orbit, b, r->burnout[i].t, &r->orbit_burnout[i]);
		}
	if (!isnan(r->t_orbit) && !reached_done)
		orbit_row(&s->orbit, "Orbit reached", r->t_orbit, &r->orbit_reached);
	orbit_row(&s->orbit, "End of the run", r->t_end, &r->orbit_final);
	if (!isnan(r->t_orbit)) {
		snprintf(s->orbit_note, sizeof s->orbit_note, "Orbit reached at %.2f s, where the osculating perigee "
		         "rose to %.0f km: %.1f \u00d7 %.1f km, inclination %.2f\u00b0.", r->t_orbit,
		         c->opts.orbit_altitude / 1000, r->orbit_reached.perigee_alt_m / 1000,
		         r->orbit_reached.apogee_alt_m / 1000, r->orbit_reached.inclination_deg);
		snprintf(s->orbit_lede, sizeof s->orbit_lede, "In orbit from %.2f s; at the end of the run on a %.1f "
		         "\u00d7 %.1f km orbit, inclination %.2f\u00b0.", r->t_orbit, r->orbit_final.perigee_alt_m / 1000,
		         r->orbit_final.apogee_alt_m / 1000, r->orbit_final.inclination_deg);
	} else {
		snprintf(s->orbit_note, sizeof s->orbit_note, "Orbit: not reached (the osculating perigee never rose to "
		         "%.0f km).", c->opts.orbit_altitude / 1000);
	}
	used = strlen(s->orbit_note);
	if (!isnan(r->t_impact))
		snprintf(s->orbit_note + used, sizeof s->orbit_note - used, " Impact at %.2f s at %s, %.1f km downrange "
		         "of the launch.", r->t_impact, latlon(ll, sizeof ll, r->impact_latitude_deg,
		         r->impact_longitude_deg), r->impact_downrange_m / 1000);
	else
		snprintf(s->orbit_note + used, sizeof s->orbit_note - used, " Impact: none (the run ends, %s, at %.2f s, "
		         "%.1f km downrange).", ap_flight_end_name(r->end), r->t_end, r->final.downrange_m / 1000);
	used = strlen(s->orbit_note);
	if (c->errbar.done && isfinite(c->errbar.err[AP_EB_PERIGEE_FINAL])) {
		char pe[128], ap[128];

		numerr_text(pe, sizeof pe, &c->errbar, c->errbar.err[AP_EB_PERIGEE_FINAL] / 1000, 0, "km");
		numerr_text(ap, sizeof ap, &c->errbar, c->errbar.err[AP_EB_APOGEE_FINAL] / 1000, 0, "km");
		snprintf(s->orbit_note + used, sizeof s->orbit_note - used, " The final orbit's perigee: %s; its "
		         "apogee: %s.", pe, ap[0] ? ap : "unbound or not estimated");
	}
}

/* The model-validity ledger of the reference flight: a row per span, or a sentence saying
 * the flight stayed inside every table. */
static void build_validity(const struct ap_campaign *c, struct ap_report_summary *s)
{
	const struct ap_validity *l = &c->validity;
	size_t i, used;

	for (i = 0; i < l->n && i < AP_VALIDITY_MAX; i++) {
		const struct ap_validity_span *sp = &l->span[i];
		struct ap_report_valid_row *w = &s->validity[s->nvalidity++];

		snprintf(w->kind, sizeof w->kind, "%s", ap_validity_kind_name(sp->kind));
		snprintf(w->from, sizeof w->from, "%.1f", sp->t_start);
		snprintf(w->to, sizeof w->to, "%.1f", sp->t_end);
		snprintf(w->alt, sizeof w->alt, "%.1f to %.1f", sp->h_min / 1000, sp->h_max / 1000);
		ap_validity_span_what(sp, w->text, sizeof w->text);
	}
	if (l->n == 0)
		snprintf(s->validity_note, sizeof s->validity_note, "The flight stayed within every table's range: "
		         "the atmosphere's altitudes, the drag table's Mach numbers%s.",
		         back_pressure(&c->vehicle) ? ", and no net thrust clamped at 0 by back-pressure" : "");
	else
		snprintf(s->validity_note, sizeof s->validity_note, "Where the reference flight left a model's valid "
		         "range: there the model holds a table's last value (or clamps the thrust) rather than knowing "
		         "better. Spans are located on the steps' dense output (%s).",
		         c->opts.method == AP_METHOD_EULER ? "linear for Euler" : "the integrator's interpolant");
	used = strlen(s->validity_note);
	if (l->dropped)
		snprintf(s->validity_note + used, sizeof s->validity_note - used, " %zu more spans are not listed.",
		         l->dropped);
}

void ap_report_summary_build(const struct ap_campaign *c, const struct ap_campaign_def *def,
                             const struct ap_reference *ref, struct ap_report_summary *s)
{
	memset(s, 0, sizeof *s);
	build_flight(c, s);
	build_motors(&c->vehicle, &s->motors);
	build_stages(&c->flight, back_pressure(&c->vehicle), &c->errbar, &s->stages);
	if (ref)
		build_comparison(c, ref, s);
	build_sweeps(c, &s->sweeps);
	build_convergence(c, def, s);
	build_verification(c, s);
	build_checks(c, def, ref, s);
	build_inputs(c, def, s);
	build_thrust(&c->vehicle, s);
	build_errbar_note(c, s);
	build_validity(c, s);
	snprintf(s->flown, sizeof s->flown, "flown straight up");
	if (c->flight.three_dof)
		build_orbit(c, s);
}
