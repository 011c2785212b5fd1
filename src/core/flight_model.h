/* flight_model.h: the vertical flight's model, internal to the core: the state's
 * components, the pieces of a flight (phases) and the right-hand side. Included by
 * flight.c (one flight, every method) and by the batched Euler of sweeps, so both fly
 * the same arithmetic from one source. Not an installed or public header. */
#ifndef AP_FLIGHT_MODEL_H
#define AP_FLIGHT_MODEL_H

#include <math.h>
#include <stddef.h>

#include "atmos.h"
#include "flight.h"
#include "model.h"
#include "table.h"
#include "vehicle.h"

enum { Y_H, Y_V, Y_LG, Y_LD, Y_LP, NY };

/* --- the model: phases and the right-hand side --------------------------------------- */

/* One piece of a burn (or the final coast) as the integrator sees it: within it the
 * vacuum thrust is linear and the mass quadratic in the time since its start. */
struct phase {
	double thrust;   /* N, vacuum thrust at t_start */
	double slope;    /* N/s, the vacuum thrust's rate of change */
	double m_start;  /* kg, vehicle mass at t_start */
	double mdot;     /* kg/s, mass flow at t_start */
	double mcurve;   /* kg/s^2: m = m_start - dt (mdot + mcurve dt), dt = t - t_start */
	double t_start;  /* s */
	double t_end;    /* s; INFINITY for the final coast */
	double exit_area; /* m^2, the nozzle's exit area; 0: no back-pressure */
	size_t stage;    /* the stage burning, from 0; the vehicle's stage count for the coast */
	int last;        /* the stage's last piece: it burns out at t_end */
};

struct model {
	const struct ap_atmos *atm;
	struct ap_table cd;      /* a shallow copy, so the loop keeps it in registers */
	double half_area;        /* m^2, 0 without drag */
	int uniform;             /* gravity g_uniform everywhere (uniform or none) */
	double g_uniform;        /* m/s^2: AP_G0, or 0 for no gravity */
	int on_pad;              /* not yet airborne: the pad holds the vehicle up (2: whatever
	                            the acceleration, model_pad_holds) */
	unsigned long long evals;
	size_t ia, ic;           /* table hints */
	const struct ap_table *cd_tab; /* the drag table a held segment comes from (rhs_core's
	                                  'hc'): not 'cd', whose address would keep the model
	                                  out of registers */
	int clamp_pin;           /* 0: the net thrust is clamped at 0 where back-pressure exceeds
	                            the vacuum thrust; 1: never (the unclamped side, extended);
	                            2: always 0 (a step that ends where the clamp starts or stops
	                            keeps its start's side throughout: flight.c, clamp_cut) */
	int pin_atm;             /* the atmosphere is evaluated at row 'ia', not located (a piece
	                            with back-pressure, which hunts, in a step landing on one of
	                            its knots: flight.c's holds_pin) */
};

/* What the right-hand side also computes, for events and the trace. */
struct aux {
	double mach, q, a, m;
};

/* The forces at one point, for the trace only (rhs fills them when asked). */
struct forces {
	double thrust, drag, rho, cd;
};

/* The vacuum thrust (N) of piece 'p' at 't'. */
static inline double vac_thrust(const struct phase *p, double t)
{
	return p->thrust + p->slope * (t - p->t_start);
}

/* The most pieces the flight of 'v' can have: one per curve piece (one per constant
 * burn) and the coast. */
static inline size_t count_phases(const struct ap_vehicle *v)
{
	size_t i, n = 1;

	for (i = 0; i < v->nstages; i++) {
		const struct ap_curve *c = v->stage[i].motor.curve;

		n += c && !c->constant ? c->n - 1 : 1;
	}
	return n;
}

/* The pieces of stage 's' (0-based index 'i', ignition mass 'above') into ph[*n...]. A
 * constant burn (no curve or a constant one) is one piece with the paper's constant
 * thrust and mass flow; a curve gives one piece per pair of distinct consecutive times,
 * the mass following the impulse delivered: m = m_ign - m_prop I(tau) / I_total. */
static inline void stage_phases(const struct ap_stage *s, size_t i, double above, struct phase *ph, size_t *n)
{
	const struct ap_curve *c = s->motor.curve;
	double rate;
	size_t k, first = *n;

	if (!c || c->constant) {
		ph[(*n)++] = (struct phase){ c ? c->f[0] : s->motor.thrust, 0, above, s->mdot, 0, s->t_ignite,
		                             s->t_burnout, s->motor.exit_area, i, 1 };
		return;
	}
	rate = s->motor.m_prop / c->total_impulse; /* kg of propellant per N s */
	for (k = 0; k + 1 < c->n; k++) {
		double t0 = s->t_ignite + c->t[k], t1 = k + 2 == c->n ? s->t_burnout : s->t_ignite + c->t[k + 1];
		double slope;

		if (!(c->t[k + 1] > c->t[k]) || !(t1 > t0))
			continue; /* a step, or a sliver rounding cannot hold */
		slope = (c->f[k + 1] - c->f[k]) / (c->t[k + 1] - c->t[k]);
		ph[(*n)++] = (struct phase){ c->f[k], slope, above - rate * c->impulse[k], rate * c->f[k], 0.5 * rate * slope,
		                             t0, t1, s->motor.exit_area, i, 0 };
	}
	if (*n == first) /* not reachable for a valid curve: a burn always has a piece */
		ph[(*n)++] = (struct phase){ 0, 0, above, 0, 0, s->t_ignite, s->t_burnout, s->motor.exit_area, i, 0 };
	ph[*n - 1].t_end = s->t_burnout;
	ph[*n - 1].last = 1;
}

/* Fill 'ph' (count_phases(v) entries) with the flight's pieces, the coast last; each
 * stage's ignition mass and peak vacuum thrust into 'm_ign' and 'peak'. Returns the
 * number of pieces. */
static inline size_t build_phases(const struct ap_vehicle *v, struct phase *ph, double *m_ign, double *peak)
{
	double above = v->payload;
	size_t i, n = 0, ns = v->nstages;

	for (i = 0; i < ns; i++)
		above += v->stage[i].m0;
	for (i = 0; i < ns; i++) {
		const struct ap_stage *s = &v->stage[i];

		m_ign[i] = above;
		peak[i] = s->motor.curve ? s->motor.curve->peak : s->motor.thrust;
		stage_phases(s, i, above, ph, &n);
		above -= s->m0;
	}
	ph[n++] = (struct phase){ 0, 0, v->payload + v->stage[ns - 1].mf, 0, 0, v->stage[ns - 1].t_burnout, INFINITY,
	                          0, ns, 0 };
	return n;
}

/* --- held table segments ---------------------------------------------------------------- */

/* One segment of a table, held while the argument stays in [lo, hi): column k's value is
 * c[k] + s[k] dx with dx = x > x0 ? x - x0 : 0. That is what ap_table_locate and
 * ap_table_at compute anywhere in it, to the bit: the first segment reaches down to -inf
 * (below its knot dx is 0), the last up to +inf with x0 = +inf (its dx is 0). 'i' is the
 * row ap_table_locate would return, the model's hint. */
struct hold {
	double lo, hi, x0;
	double c[2], s[2]; /* columns col[0], col[1] of the table (both col[0] if one) */
	size_t i;
};

/* Hold row 'i' of 't', columns 'c0' and 'c1'. */
static inline void hold_at(struct hold *hd, const struct ap_table *t, size_t i, size_t c0, size_t c1)
{
	const int last = i + 1 >= t->n;

	hd->lo = i == 0 ? -INFINITY : t->x[i];
	hd->hi = last ? INFINITY : t->x[i + 1];
	hd->x0 = last ? INFINITY : t->x[i];
	hd->c[0] = t->y[c0][i], hd->s[0] = t->slope[c0][i];
	hd->c[1] = t->y[c1][i], hd->s[1] = t->slope[c1][i];
	hd->i = i;
}

/* Hold the segment of 't' holding 'x' (hunting from the one held). Rare: out of line. */
static __attribute__((noinline)) void hold_find(struct hold *hd, const struct ap_table *t, double x, size_t c0,
                                                size_t c1)
{
	size_t i = hd->i;
	double dx;

	hold_at(hd, t, ap_table_locate(t, x, &i, &dx), c0, c1);
}

/* dx of 'x' in the segment of 't' that holds it, moving 'hd' there if 'x' has left it
 * (and the hint '*hint' with it). */
static inline __attribute__((always_inline)) double hold_dx(struct hold *hd, const struct ap_table *t, double x,
                                                            size_t c0, size_t c1, size_t *hint)
{
	/* the usual case first: [x0, hi) lies in [lo, hi), and there x > x0 ? x - x0 : 0 is
	 * x - x0. Past the last row (x0 infinite) it fails, and the branch below predicts dx 0
	 * without waiting for x (made x - x0 there, the Euler loop took 16 % longer). */
	if (__builtin_expect(x >= hd->x0 && x < hd->hi, 1))
		return x - hd->x0;
	if (__builtin_expect(!(x >= hd->lo && x < hd->hi), 0)) {
		hold_find(hd, t, x, c0, c1);
		*hint = hd->i;
	}
	return x > hd->x0 ? x - hd->x0 : 0.0;
}

/* A held knot of the 1976 standard: its run [lo, hi), so a flight in it does not hunt.
 * The hunt stays within knots [cap_lo, cap_hi] (all of them but while a landing step is
 * pinned to one side of a band edge: holds_pin in flight.c), and the knot at a cap
 * extends its cubics past it. */
struct hold_us {
	double lo, hi;
	double x0, xc; /* the cubics' origin (the knot), and below xc their dx is 0 */
	const struct ap_us1976_knot *k;
	size_t i, cap_lo, cap_hi;
};

/* Hold knot 'i' of the 1976 standard 'a' (within the caps). */
static inline void hold_us_at(struct hold_us *hu, const struct ap_atmos *a, size_t i)
{
	int last;

	i = i < hu->cap_lo ? hu->cap_lo : i > hu->cap_hi ? hu->cap_hi : i;
	last = i + 1 >= a->nknot;
	hu->lo = i == 0 || i == hu->cap_lo ? -INFINITY : a->kx[i];
	hu->hi = last || i == hu->cap_hi ? INFINITY : a->kx[i + 1];
	hu->k = &a->knot[i];
	hu->x0 = hu->k->x;
	/* ap_us1976_eval's dx: h - x above it, 0 below and at the top; a capped knot's cubics
	 * run on below it */
	hu->xc = last ? INFINITY : i > 0 && i == hu->cap_lo ? -INFINITY : hu->k->x;
	hu->i = i;
}

/* Hold knot 'i' of 'a' with no caps. */
static inline void hold_us_init(struct hold_us *hu, const struct ap_atmos *a, size_t i)
{
	hu->cap_lo = 0, hu->cap_hi = a->nknot - 1;
	hold_us_at(hu, a, i);
}

/* Hold the knot holding 'h' (ap_us1976_eval's search from the one held), within the
 * caps. Out of line. */
static __attribute__((noinline)) void hold_us_find(struct hold_us *hu, const struct ap_atmos *a, double h)
{
	size_t i = hu->i;
	double rho, temp;

	ap_us1976_eval(a, h, &i, &rho, &temp, NULL);
	hold_us_at(hu, a, i);
}

/* Density and temperature at 'h' from the held knot, moved (with '*hint') if 'h' left
 * it: ap_us1976_eval's numbers (the same ap_us1976_at_knot) without its search. */
static inline __attribute__((always_inline)) void hold_us_eval(struct hold_us *hu, const struct ap_atmos *a,
                                                              double h, size_t *hint, double *rho, double *temp)
{
	if (__builtin_expect(!(h >= hu->lo && h < hu->hi), 0)) {
		hold_us_find(hu, a, h);
		*hint = hu->i;
	}
	ap_us1976_at_knot(hu->k, h > hu->xc ? h - hu->x0 : 0.0, rho, temp, NULL);
}

/* Can the atmosphere be held (a linearly interpolated table)? */
static inline int hold_atmos_ok(const struct ap_atmos *atm)
{
	return atm->kind == AP_ATMOS_TABLE && !atm->log_density;
}

/* --- the model's arithmetic, one source for every caller ------------------------------ */

/* The vehicle's mass (kg) at 'dtp' s into piece 'p' and its vacuum thrust (N) into
 * '*tvac'. With no curve and no exit area (slope and mcurve 0) this is the paper's
 * constant-thrust arithmetic to the last bit: thrust + 0 dt and mdot + 0 dt are exactly
 * thrust and mdot; 'simple' (a constant: such a piece) leaves that arithmetic out. */
static inline __attribute__((always_inline)) double model_mass_const(double m_start, double mdot, double dtp)
{
	return m_start - mdot * dtp;
}

static inline __attribute__((always_inline)) double model_mass(const struct phase *p, double dtp, double *tvac,
                                                               const int simple)
{
	if (simple) {
		*tvac = p->thrust;
		return model_mass_const(p->m_start, p->mdot, dtp);
	}
	*tvac = p->thrust + p->slope * dtp;
	return p->m_start - dtp * (p->mdot + p->mcurve * dtp);
}

/* The Mach number at speed 'speed' (m/s) in air at 'temp' (K). */
static inline __attribute__((always_inline)) double model_mach(double speed, double temp)
{
	return speed / sqrt(AP_GAMMA * AP_R_AIR * temp);
}

/* The drag force (N, along 'v': the caller subtracts it) at density 'rho', vertical
 * velocity 'v', speed |v| 'speed' and drag coefficient 'cd'; 'half_area' A / 2 (m^2). */
static inline __attribute__((always_inline)) double model_drag(double half_area, double rho, double v,
                                                               double speed, double cd)
{
	return half_area * rho * v * speed * cd;
}

/* Inverse-square gravity (m/s^2) at altitude 'h'. */
static inline __attribute__((always_inline)) double model_gravity_r2(double h)
{
	const double re2 = AP_RE * AP_RE;

	return AP_G0 * re2 / ((AP_RE + h) * (AP_RE + h));
}

/* Gravity (m/s^2) at altitude 'h'. */
static inline __attribute__((always_inline)) double model_gravity(const struct model *md, double h)
{
	return md->uniform ? md->g_uniform : model_gravity_r2(h);
}

/* The vertical acceleration (m/s^2) from net thrust 'tnet', mass 'm' (1 / m: 'inv_m'),
 * gravity 'g' and drag 'drag'. */
static inline __attribute__((always_inline)) double model_accel(double tnet, double m, double inv_m, double g,
                                                                double drag)
{
	return (tnet - m * g - drag) * inv_m;
}

/* Does the pad hold the vehicle up ('on_pad': 1 until airborne; 2 holds it whatever the
 * acceleration, for a step that ends at the liftoff: flight.c's liftoff_cut; acceleration
 * 'a', altitude 'h')? */
static inline __attribute__((always_inline)) int model_pad_holds(int on_pad, double a, double h)
{
	return on_pad && (a < 0 || on_pad == 2) && h <= 0;
}

/* Coasting up at 'v' (m/s) from altitude 'h' (m): at or above the escape speed? */
static inline __attribute__((always_inline)) int model_escaping(double h, double v)
{
	const double two_mu = 2.0 * AP_G0 * AP_RE * AP_RE;

	return v > 0 && v * v * (AP_RE + h) >= two_mu;
}

/* f = y' at (t, y) in phase 'p'; 'x' receives Mach, q, a and m, and 'fo' (NULL in the
 * integrators, so the work folds away) the forces. Always inlined: the Euler loop keeps
 * 'md' in registers only if nothing takes its address. 'simple': see model_mass; it also
 * leaves out the exit area's test and uniform gravity's (a simple piece flies in the
 * inverse-square field). 'ha', 'hu' and 'hc' (constants NULL, or the Euler
 * loop's held segments of a held table atmosphere, hold_atmos_ok, or of the 1976
 * standard, and of the drag table) replace the hunts of the atmosphere and the drag
 * table for the same numbers; never 'ha' or 'hu' for a piece with an exit area. */
static inline __attribute__((always_inline)) void rhs_core(struct model *md, struct hold *ha, struct hold_us *hu,
                                                           struct hold *hc,
                                                           const struct phase *p, double t, const double *y,
                                                           double *f, struct aux *x, struct forces *fo,
                                                           const int simple)
{
	double rho, temp, speed, mach, drag, g, m, inv_m, a, dx, cd, tvac, tnet;
	size_t i;

	md->evals++;
	m = model_mass(p, t - p->t_start, &tvac, simple);
	inv_m = 1.0 / m; /* depends on t only: off the chain from one state to the next */
	if (!simple && p->exit_area > 0) {
		double pa;

		if (md->pin_atm)
			ap_atmos_eval_p_at(md->atm, y[Y_H], md->ia, &rho, &temp, &pa);
		else
			ap_atmos_eval_p(md->atm, y[Y_H], &md->ia, &rho, &temp, &pa);
		tnet = tvac - pa * p->exit_area;
		if (md->clamp_pin == 2 || (!(tnet > 0) && md->clamp_pin != 1))
			tnet = 0; /* a nozzle does not pull */
	} else if (ha) {
		dx = hold_dx(ha, &md->atm->t, y[Y_H], AP_ATMOS_TEMP, AP_ATMOS_RHO, &md->ia);
		temp = ha->c[0] + ha->s[0] * dx;
		rho = ha->c[1] + ha->s[1] * dx;
		tnet = tvac;
	} else if (hu) {
		hold_us_eval(hu, md->atm, y[Y_H], &md->ia, &rho, &temp);
		tnet = tvac;
	} else {
		ap_atmos_eval(md->atm, y[Y_H], &md->ia, &rho, &temp);
		tnet = tvac;
	}
	speed = fabs(y[Y_V]);
	mach = model_mach(speed, temp);
	if (hc) {
		dx = hold_dx(hc, md->cd_tab, mach, 0, 0, &md->ic);
		cd = hc->c[0] + hc->s[0] * dx;
	} else {
		i = ap_table_locate(&md->cd, mach, &md->ic, &dx);
		cd = ap_table_at(&md->cd, 0, i, dx);
	}
	drag = model_drag(md->half_area, rho, y[Y_V], speed, cd);
	g = simple ? model_gravity_r2(y[Y_H]) : model_gravity(md, y[Y_H]);
	a = model_accel(tnet, m, inv_m, g, drag);
	f[Y_LG] = g;
	if (model_pad_holds(md->on_pad, a, y[Y_H])) {
		/* held on the pad until thrust exceeds weight: the pad bears what the thrust does
		 * not, so only the thrust spent against gravity counts as gravity loss (and the
		 * budget still closes for a curve that starts below the weight) */
		f[Y_LG] = g + a;
		a = 0;
	}
	f[Y_H] = y[Y_V];
	f[Y_V] = a;
	f[Y_LD] = drag * inv_m;
	if (!simple) /* a simple piece's is 0 throughout, as its caller's f holds it */
		f[Y_LP] = (tvac - tnet) * inv_m;
	x->mach = mach;
	x->q = 0.5 * rho * y[Y_V] * y[Y_V];
	x->a = a;
	x->m = m;
	if (fo)
		*fo = (struct forces){ tnet, fabs(drag), rho, cd };
}

/* rhs_core hunting the tables (no held segments). */
static inline __attribute__((always_inline)) void rhs_k(struct model *md, const struct phase *p, double t,
                                                        const double *y, double *f, struct aux *x,
                                                        struct forces *fo, const int simple)
{
	rhs_core(md, NULL, NULL, NULL, p, t, y, f, x, fo, simple);
}

/* rhs_k for any piece. */
static inline __attribute__((always_inline)) void rhs(struct model *md, const struct phase *p, double t,
                                                      const double *y, double *f, struct aux *x,
                                                      struct forces *fo)
{
	rhs_k(md, p, t, y, f, x, fo, 0);
}

/* Mach number and dynamic pressure from the state alone (no right-hand side). */
static inline void mach_q(struct model *md, double h, double v, double *mach, double *q)
{
	double rho, temp;

	ap_atmos_eval(md->atm, h, &md->ia, &rho, &temp);
	*mach = fabs(v) / sqrt(AP_GAMMA * AP_R_AIR * temp);
	*q = 0.5 * rho * v * v;
}

#endif
