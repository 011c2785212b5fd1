/* verify.c: the verification suite (see verify.h). Every expected value is computed or
 * typed in here, from outside the flight code: the closed forms from the vehicle's
 * masses, thrusts and burn times alone, the 1976 standard's values from its published
 * tables. */
#include <config.h>

#include "verify.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

static const char *const group_names[AP_VERIFY_NGROUPS] = { "closed-form", "order", "reference", "atmosphere" };
static const char *const group_titles[AP_VERIFY_NGROUPS] = { "closed form", "order of convergence", "reference",
	                                                     "atmosphere" };

const char *ap_verify_group_name(enum ap_verify_group g)
{
	return (unsigned)g < AP_VERIFY_NGROUPS ? group_names[g] : "?";
}

const char *ap_verify_group_title(enum ap_verify_group g)
{
	return (unsigned)g < AP_VERIFY_NGROUPS ? group_titles[g] : "?";
}

int ap_verify_group_parse(const char *name, enum ap_verify_group *g)
{
	int i;

	for (i = 0; i < AP_VERIFY_NGROUPS; i++)
		if (strcmp(name, group_names[i]) == 0) {
			*g = (enum ap_verify_group)i;
			return 0;
		}
	return -1;
}

void ap_verify_init(struct ap_verify_suite *s)
{
	s->n = 0;
}

struct ap_verify_check *ap_verify_add(struct ap_verify_suite *s, enum ap_verify_group g, const char *id,
                                      const char *what, const char *source, double expected, double achieved,
                                      double tol, int rel, const char *unit)
{
	struct ap_verify_check *c;

	if (s->n >= AP_VERIFY_MAX)
		return NULL;
	c = &s->check[s->n++];
	c->group = g;
	snprintf(c->id, sizeof c->id, "%s", id);
	snprintf(c->what, sizeof c->what, "%s", what);
	snprintf(c->source, sizeof c->source, "%s", source);
	snprintf(c->unit, sizeof c->unit, "%s", unit);
	c->expected = expected;
	c->achieved = achieved;
	c->tol = tol;
	c->rel = rel;
	c->error = rel ? (achieved - expected) / fabs(expected) : achieved - expected;
	c->pass = isfinite(c->error) && fabs(c->error) <= tol;
	return c;
}

size_t ap_verify_failures(const struct ap_verify_suite *s)
{
	size_t i, n = 0;

	for (i = 0; i < s->n; i++)
		n += !s->check[i].pass;
	return n;
}

/* --- closed forms ----------------------------------------------------------------------- */

int ap_verify_closed_form_applies(const struct ap_vehicle *v, char *why, size_t size)
{
	size_t i;

	if (size)
		why[0] = '\0';
	if (v->body || v->nstages == 0) {
		snprintf(why, size, "the vehicle has no motor stages");
		return 0;
	}
	if (ap_vehicle_is_3dof(v)) {
		snprintf(why, size, "the vehicle is not flown straight up (a [launch], planet or steering is given)");
		return 0;
	}
	for (i = 0; i < v->nstages; i++) {
		const struct ap_motor *m = &v->stage[i].motor;

		if (m->curve || m->exit_area > 0) {
			snprintf(why, size, "stage %zu's thrust is not constant (%s)", i + 1,
			         m->curve ? "a thrust curve" : "a nozzle exit area: back-pressure");
			return 0;
		}
	}
	return 1;
}

/* The drag-free flight of 'v' in uniform gravity g0, stage by stage in closed form. A
 * burn of t_b from mass m0 to m0 / R at exhaust speed v_e (thrust / mass flow) gains
 * v_e ln R - g0 t_b and climbs v t_b + v_e t_b [1 - ln R / (R - 1)] - g0 t_b^2 / 2 (the
 * integral of v_e ln(m0 / m(t))); a gap between burns is a ballistic coast. */
struct closed_form {
	double dv[AP_MAX_STAGES];     /* m/s, each burn's gain */
	double ideal[AP_MAX_STAGES];  /* m/s, v_e ln R */
	double v_bo, h_bo, t_bo;      /* at the last burnout */
	double apogee, t_apogee;      /* the coast's top: h_bo + v_bo^2 / 2 g0, t_bo + v_bo / g0 */
};

static void closed_form(const struct ap_vehicle *v, struct closed_form *cf)
{
	double above = v->payload, h = 0, vel = 0, t = 0;
	size_t i;

	for (i = 0; i < v->nstages; i++)
		above += v->stage[i].m0;
	for (i = 0; i < v->nstages; i++) {
		const struct ap_stage *s = &v->stage[i];
		double gap = s->t_ignite - t, tb = s->t_burnout - s->t_ignite, ve = s->motor.thrust / s->mdot;
		double r = above / (above - s->mdot * tb);

		h += vel * gap - AP_G0 * gap * gap / 2;
		vel -= AP_G0 * gap;
		h += vel * tb + ve * tb * (1 - log(r) / (r - 1)) - AP_G0 * tb * tb / 2;
		cf->ideal[i] = ve * log(r);
		cf->dv[i] = cf->ideal[i] - AP_G0 * tb;
		vel += cf->dv[i];
		t = s->t_burnout;
		above -= s->m0;
	}
	cf->v_bo = vel;
	cf->h_bo = h;
	cf->t_bo = t;
	cf->apogee = h + vel * vel / (2 * AP_G0);
	cf->t_apogee = t + vel / AP_G0;
}

/* One drag-free flight to the apogee. */
static enum ap_status fly(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                          const struct ap_flight_opts *base, enum ap_method method, double step,
                          enum ap_gravity g, struct ap_flight_result *r, struct ap_diag *diag)
{
	struct ap_flight_opts o;

	ap_flight_opts_default(&o);
	o.cancel = base->cancel;
	o.max_steps = base->max_steps;
	o.method = method;
	if (method == AP_METHOD_DOPRI5)
		o.rtol = step, o.atol = step * 1e-3;
	else
		o.dt = step;
	o.drag = 0;
	o.gravity = g;
	o.until = AP_UNTIL_APOGEE;
	return ap_flight_run(v, atm, aero, &o, r, NULL, diag);
}

/* DOPRI5's tolerance for the closed-form flights, and the relative agreement they need:
 * far above the integration error there (about 1e-11), far below any modelling slip
 * (a wrong mass or a step past a burnout is 1e-4 or more). */
#define CF_RTOL 1e-12
#define CF_TOL 1e-8

static void closed_form_stages(struct ap_verify_suite *s, const struct ap_vehicle *v, const struct closed_form *cf,
                               const struct ap_flight_result *r)
{
	char id[40], what[96];
	size_t i;

	for (i = 0; i < v->nstages; i++) {
		snprintf(id, sizeof id, "stage-dv-%zu", i + 1);
		snprintf(what, sizeof what, "stage %zu delta-v", i + 1);
		ap_verify_add(s, AP_VERIFY_CLOSED_FORM, id, what, "v_e ln(m0/mf) - g0 t_b", cf->dv[i],
		              r->stage_dv[i], CF_TOL, 1, "m/s");
		snprintf(id, sizeof id, "tsiolkovsky-dv-%zu", i + 1);
		snprintf(what, sizeof what, "stage %zu ideal delta-v (its budget's)", i + 1);
		ap_verify_add(s, AP_VERIFY_CLOSED_FORM, id, what, "Tsiolkovsky: v_e ln(m0/mf)", cf->ideal[i],
		              r->budget[i].ideal, CF_TOL, 1, "m/s");
	}
}

enum ap_status ap_verify_closed_forms(struct ap_verify_suite *s, const struct ap_vehicle *v,
                                      const struct ap_atmos *atm, const struct ap_aero *aero,
                                      const struct ap_flight_opts *base, struct ap_diag *diag)
{
	const double mu = AP_G0 * AP_RE * AP_RE;
	struct ap_flight_result r;
	struct closed_form cf;
	enum ap_status st;
	size_t last = v->nstages - 1;
	double rb, vb;

	if (!v->nstages)
		return ap_diag_set(diag, AP_EINVAL, "the closed forms need a vehicle with stages");
	closed_form(v, &cf);
	if ((st = fly(v, atm, aero, base, AP_METHOD_DOPRI5, CF_RTOL, AP_GRAVITY_UNIFORM, &r, diag)) != AP_OK)
		return st;
	closed_form_stages(s, v, &cf, &r);
	ap_verify_add(s, AP_VERIFY_CLOSED_FORM, "burnout-speed", "speed at the last burnout",
	              "the stages' v_e ln(m0/mf) - g0 t_b", cf.v_bo, r.burnout[last].v, CF_TOL, 1, "m/s");
	ap_verify_add(s, AP_VERIFY_CLOSED_FORM, "burnout-altitude", "altitude at the last burnout",
	              "the integral of v_e ln(m0/m) - g0 t", cf.h_bo, r.burnout[last].h, CF_TOL, 1, "m");
	ap_verify_add(s, AP_VERIFY_CLOSED_FORM, "vacuum-coast-apogee", "apogee of the coast",
	              "h_bo + v_bo^2 / (2 g0)", cf.apogee, r.apogee, CF_TOL, 1, "m");
	ap_verify_add(s, AP_VERIFY_CLOSED_FORM, "vacuum-coast-apogee-time", "time of that apogee",
	              "t_bo + v_bo / g0", cf.t_apogee, r.t_apogee, CF_TOL, 1, "s");
	/* inverse-square: the coast from the flight's own burnout state, by energy */
	if ((st = fly(v, atm, aero, base, AP_METHOD_DOPRI5, CF_RTOL, AP_GRAVITY_INVERSE_SQUARE, &r, diag)) != AP_OK)
		return st;
	rb = AP_RE + r.burnout[last].h;
	vb = r.burnout[last].v;
	ap_verify_add(s, AP_VERIFY_CLOSED_FORM, "vis-viva-apogee", "apogee, inverse-square gravity",
	              "vis-viva from the burnout state", rb / (1 - rb * vb * vb / (2 * mu)) - AP_RE,
	              r.apogee, CF_TOL, 1, "m");
	return AP_OK;
}

/* --- orders of convergence --------------------------------------------------------------- */

/* The errors of three runs at step h, h/2, h/4 (or three tolerances): 'which' 0 the
 * burnout speed, 1 the apogee, each against the closed form. */
static enum ap_status errors(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                             const struct ap_flight_opts *base, enum ap_method m, const double *step, int which,
                             const struct closed_form *cf, double *err, struct ap_diag *diag)
{
	struct ap_flight_result r;
	enum ap_status st;
	int i;

	for (i = 0; i < 3; i++) {
		if ((st = fly(v, atm, aero, base, m, step[i], AP_GRAVITY_UNIFORM, &r, diag)) != AP_OK)
			return st;
		err[i] = which ? fabs(r.apogee - cf->apogee) : fabs(r.burnout[v->nstages - 1].v - cf->v_bo);
	}
	return AP_OK;
}

enum ap_status ap_verify_orders(struct ap_verify_suite *s, const struct ap_vehicle *v, const struct ap_atmos *atm,
                                const struct ap_aero *aero, const struct ap_flight_opts *base, struct ap_diag *diag)
{
	static const double euler_dt[3] = { 0.04, 0.02, 0.01 }, rk4_dt[3] = { 2, 1, 0.5 };
	static const double rtol[3] = { 1e-6, 1e-8, 1e-10 };
	struct closed_form cf;
	double e[3];
	enum ap_status st;

	if (!v->nstages)
		return ap_diag_set(diag, AP_EINVAL, "the orders need a vehicle with stages");
	closed_form(v, &cf);
	if ((st = errors(v, atm, aero, base, AP_METHOD_EULER, euler_dt, 0, &cf, e, diag)) != AP_OK)
		return st;
	ap_verify_add(s, AP_VERIFY_ORDER, "euler-order", "Euler's order (burnout speed, dt 0.04, 0.02, 0.01 s)",
	              "theory: 1; log2 e(h/2)/e(h/4)", 1, log2(e[1] / e[2]), 0.1, 0, "");
	if ((st = errors(v, atm, aero, base, AP_METHOD_RK4, rk4_dt, 1, &cf, e, diag)) != AP_OK)
		return st;
	ap_verify_add(s, AP_VERIFY_ORDER, "rk4-order", "RK4's order (apogee, dt 2, 1, 0.5 s)",
	              "theory: 4; log2 e(h/2)/e(h/4)", 4, log2(e[1] / e[2]), 0.3, 0, "");
	if ((st = errors(v, atm, aero, base, AP_METHOD_DOPRI5, rtol, 1, &cf, e, diag)) != AP_OK)
		return st;
	ap_verify_add(s, AP_VERIFY_ORDER, "dopri5-order", "DOPRI5: apogee error decades per rtol decade (1e-6 to 1e-10)",
	              "theory: 1 (error ~ rtol)", 1, log10(e[0] / e[2]) / 4, 0.3, 0, "");
	return AP_OK;
}

/* --- the U.S. Standard Atmosphere 1976 ---------------------------------------------------- */

/* A published value at 'km' (geopotential when 'gp'), as its table prints it: T (K), P
 * (Pa; 0: not compared) and rho (kg/m^3). */
struct us76_row {
	const char *name;   /* the id's altitude part: "0km", "11km" */
	const char *label;  /* the altitude in words */
	double km;
	int gp;
	double t, p, rho;
};

/* U.S. Standard Atmosphere, 1976 (NOAA/NASA/USAF, NASA-TM-X-74335): the layer bases'
 * defining values at geopotential altitude (T_b, P_b and the density the tables print
 * there), the top of the lower atmosphere (84.852 km', 86 km geometric), and the
 * tabulated kinetic temperature and density above it at geometric altitude. */
static const struct us76_row us76[] = {
	{ "0km", "sea level", 0, 1, 288.15, 101325.0, 1.2250 },
	{ "11km", "11 km' (geopotential)", 11, 1, 216.65, 22632.06, 0.36392 },
	{ "20km", "20 km' (geopotential)", 20, 1, 216.65, 5474.889, 0.088035 },
	{ "32km", "32 km' (geopotential)", 32, 1, 228.65, 868.0187, 0.013225 },
	{ "47km", "47 km' (geopotential)", 47, 1, 270.65, 110.9063, 1.4275e-3 },
	{ "71km", "71 km' (geopotential)", 71, 1, 214.65, 3.956420, 6.4211e-5 },
	{ "86km", "86 km (84.852 km')", 84.852, 1, 186.87, 0.37338, 6.958e-6 },
	{ "100km", "100 km", 100, 0, 195.08, 0, 5.604e-7 },
	{ "300km", "300 km", 300, 0, 976.01, 0, 1.916e-11 },
	{ "600km", "600 km", 600, 0, 999.85, 0, 1.137e-13 },
	{ "1000km", "1000 km", 1000, 0, 1000.0, 0, 3.561e-15 },
};

/* The agreement asked: up to 86 km the standard's closed-form layers, to its printed five
 * digits (half a unit in the fifth is at most 5e-5); above, its tables' four digits to
 * 0.1 %: the program integrates the diffusion equations there on its own knot grid. */
#define US76_TOL_LOWER 5e-5
#define US76_TOL_UPPER 1e-3

/* The standard's earth radius for geopotential altitude, r0 = 6356.766 km. */
#define US76_R0 6356.766e3

static void us76_check(struct ap_verify_suite *s, const struct us76_row *w, const char *qty, double want,
                       double got, const char *unit)
{
	char id[40], what[96];

	snprintf(id, sizeof id, "us1976-%s-%s", qty, w->name);
	snprintf(what, sizeof what, "%s at %s", qty, w->label);
	ap_verify_add(s, AP_VERIFY_ATMOSPHERE, id, what,
	              w->gp ? "US 1976 (NASA-TM-X-74335), layer base" : "US 1976 (NASA-TM-X-74335), tables",
	              want, got, w->km <= 86 ? US76_TOL_LOWER : US76_TOL_UPPER, 1, unit);
}

void ap_verify_us1976(struct ap_verify_suite *s, const struct ap_atmos *us)
{
	size_t i, hint = 0;

	for (i = 0; i < sizeof us76 / sizeof us76[0]; i++) {
		const struct us76_row *w = &us76[i];
		double h = w->km * 1e3, rho, t, p;

		if (w->gp) /* geometric from geopotential altitude */
			h = US76_R0 * h / (US76_R0 - h);
		ap_us1976_eval(us, h, &hint, &rho, &t, &p);
		us76_check(s, w, "temperature", w->t, t, "K");
		if (w->p > 0)
			us76_check(s, w, "pressure", w->p, p, "Pa");
		us76_check(s, w, "density", w->rho, rho, "kg/m^3");
	}
}

/* --- reported numbers -------------------------------------------------------------------- */

double ap_verify_printed_unit(const char *text)
{
	const char *p = text, *dot = NULL, *last = NULL, *e;
	double x;
	int dec = 0, zeros = 0;

	if (ap_parse_double(text, &x) != 0)
		return NAN;
	while (*p == ' ' || *p == '+' || *p == '-')
		p++;
	for (; *p >= '0' && *p <= '9'; p++)
		if (*p != '0')
			last = p;
	if (*p == '.') {
		dot = p++;
		for (; *p >= '0' && *p <= '9'; p++)
			dec++;
	}
	e = (*p == 'e' || *p == 'E') ? p + 1 : NULL;
	if (!dot) /* an integer's trailing zeros are not significant */
		zeros = last ? (int)(p - last - 1) : 0;
	x = dot ? pow(10, -dec) : pow(10, zeros);
	return e ? x * pow(10, strtod(e, NULL)) : x;
}

struct ap_verify_check *ap_verify_reported(struct ap_verify_suite *s, const char *id, const char *what,
                                           const char *source, const char *text, double achieved,
                                           const char *unit)
{
	double x = NAN;

	if (ap_parse_double(text, &x) != 0)
		x = NAN;
	return ap_verify_add(s, AP_VERIFY_REFERENCE, id, what, source, x, achieved, ap_verify_printed_unit(text), 0,
	                     unit);
}
