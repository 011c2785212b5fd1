/* flight3.c: the 3-DOF point-mass flight (flight3.h) on the generic integrators (ode.h).
 *
 * The model: position r and velocity v in the inertial frame, gravity from geo.h
 * (inverse-square, with J2 if the planet has one; or the CLI's uniform or none), the
 * atmosphere at the altitude |r| - R turning with the planet (the air moves at
 * omega x r, plus the wind table's east and north components), drag against the
 * air-relative velocity with Cd at its Mach number, thrust T_vac - p_a A_e (clamped at 0)
 * along the stage's steering direction, the mass of the 1-D model's pieces
 * (flight_model.h: the same arithmetic). Four loss integrals ride along outside the
 * error norm: gravity -g.u, drag (D/m) u_air.u, pressure ((T_vac - T)/m) d.u and
 * steering (T_vac/m)(1 - d.u), with u the inertial velocity's direction and d the
 * thrust's, so ideal - losses = the change in inertial speed, exactly.
 *
 * Events, on each step's dense output: burnouts (piece ends), the Karman line both ways,
 * apogees (the radial velocity turning down), impact (altitude 0), orbit (the osculating
 * perigee at or above opts->orbit_altitude), and the ascent's and descent's maxima of
 * Mach, q and acceleration. Steps end on the table knots that matter (rk4, dopri5) and on
 * the steering's own boundaries through the integrator's cut hook. */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flight3.h"
#include "flight_model.h"
#include "geo.h"
#include "ode.h"
#include "table.h"

enum { S_R = 0, S_V = 3, S_LG = 6, S_LD, S_LP, S_LS, NS };

#define DEG (M_PI / 180.0)

/* The pad's height (m): below it a vehicle that started on the ground is still on the
 * pad, which holds it up (a rotating planet's ground is a circle the integrator follows
 * only to its tolerance, so exactly 0 would let rounding drop the vehicle off it). */
#define AP_PAD_H 1e-3

struct f3 {
	const struct ap_vehicle *v;
	const struct ap_atmos *atm;
	const struct ap_table *cd;
	const struct ap_table *wind; /* NULL: still air */
	const struct ap_flight_opts *o;
	struct ap_planet pl;
	const struct phase *p;       /* the piece flying */
	const struct ap_steering *steer; /* the burning stage's; NULL while coasting */
	double t_shift;              /* s, the ignition delay: the pieces' times are shifted by it */
	double half_area;            /* m^2, 0 without drag */
	double heading;              /* rad, the launch heading */
	double plane_n[3];           /* the launch heading's plane (through the planet's centre,
	                                fixed in the inertial frame at the launch): its unit normal */
	int on_pad;                  /* on the ground at rest: the pad holds the vehicle up */
	size_t ia, ic, iw, ip;       /* table hints */
	/* the last evaluation's point (the integrators' last is at the step's end), so the
	 * events need not evaluate it again */
	double last_t, last_y[6], last_h, last_mach, last_q, last_drag_m, last_felt[3];
};

/* Everything one point of the flight shows. */
struct pt3 {
	struct ap_geo_state gs;
	double h, rho, temp, mach, q, cd, drag, thrust, m, accel_g0;
	double dir[3];
};

static double dot3(const double *a, const double *b)
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double norm3(const double *a)
{
	return sqrt(dot3(a, a));
}

/* The local vertical, east and north at r (no trig: east = z x up, north = up x east;
 * at a pole east is +y). */
static void local_frame(const double *r, double *up, double *east, double *north, double *rr)
{
	double inv, rxy;

	*rr = norm3(r);
	inv = 1 / *rr;
	up[0] = r[0] * inv, up[1] = r[1] * inv, up[2] = r[2] * inv;
	rxy = sqrt(up[0] * up[0] + up[1] * up[1]);
	if (rxy > 1e-12) {
		double ix = 1 / rxy;

		east[0] = -up[1] * ix, east[1] = up[0] * ix;
	} else {
		east[0] = 0, east[1] = 1;
	}
	east[2] = 0;
	north[0] = -up[2] * east[1];
	north[1] = up[2] * east[0];
	north[2] = up[0] * east[1] - up[1] * east[0];
}

/* A direction at elevation 'el' above the horizontal and azimuth 'az' from north. */
static void direction(const double *up, const double *east, const double *north, double el, double az, double *d)
{
	double ce = cos(el), se = sin(el), ca = cos(az), sa = sin(az);
	int c;

	for (c = 0; c < 3; c++)
		d[c] = se * up[c] + ce * (ca * north[c] + sa * east[c]);
}

/* The pitch program's angle (rad above the horizontal) at flight time 't'. */
static double pitch_at(struct f3 *c, const struct ap_table *tab, double t)
{
	return ap_table_eval(tab, 0, t, &c->ip) * DEG;
}

/* A direction at elevation 'el' above the horizontal in the launch heading's plane (a
 * great circle, so a path over a pole keeps going the same way), forward along the
 * launch heading; the local launch heading where the plane is lost (up along its
 * normal). */
static void in_plane(const struct f3 *c, const double *up, const double *east, const double *north, double el,
                     double *d)
{
	const double *n = c->plane_n;
	double hd[3] = { n[1] * up[2] - n[2] * up[1], n[2] * up[0] - n[0] * up[2], n[0] * up[1] - n[1] * up[0] };
	double len = norm3(hd), ce = cos(el), se = sin(el);
	int k;

	if (!(len > 1e-9)) {
		direction(up, east, north, el, c->heading, d);
		return;
	}
	for (k = 0; k < 3; k++)
		d[k] = se * up[k] + ce * hd[k] / len;
}

/* The thrust's direction for steering 's' at time 't' (flight time), with the local
 * frame and the air-relative velocity. */
static void steer_dir(struct f3 *c, const struct ap_steering *s, double t, double h, const double *up,
                      const double *east, const double *north, const double *vair, double sair, double *d)
{
	double az = isnan(s->azimuth_deg) ? c->heading : s->azimuth_deg * DEG;

	switch (s->kind) {
	case AP_STEER_FIXED:
		if (isnan(s->azimuth_deg))
			in_plane(c, up, east, north, s->elevation_deg * DEG, d);
		else
			direction(up, east, north, s->elevation_deg * DEG, az, d);
		return;
	case AP_STEER_PITCH_PROGRAM:
		in_plane(c, up, east, north, pitch_at(c, s->pitch, t), d);
		return;
	case AP_STEER_GRAVITY_TURN: {
		int rising = !isnan(s->turn_start_s) ? t < s->turn_start_s
		             : !isnan(s->turn_start_altitude_m) ? h < s->turn_start_altitude_m : 0;
		double kick = s->pitch_kick_deg * DEG;

		if (rising || !(sair > 1e-6))
			break;
		/* pitched 'kick' from the vertical until the air-relative velocity has turned as
		 * far, then along it */
		if (dot3(vair, up) / sair > cos(kick)) {
			in_plane(c, up, east, north, M_PI / 2 - kick, d);
			return;
		}
		d[0] = vair[0] / sair, d[1] = vair[1] / sair, d[2] = vair[2] / sair;
		return;
	}
	case AP_STEER_VERTICAL:
		break;
	}
	d[0] = up[0], d[1] = up[1], d[2] = up[2];
}

/* f = y' at flight time t, and the point's quantities into 'q' (may be NULL). */
static void eval3(struct f3 *c, double t, const double *y, double *f, struct pt3 *q)
{
	const struct phase *p = c->p;
	const double *r = y + S_R, *v = y + S_V;
	const double w = c->pl.rotation_rad_s;
	double up[3], east[3], north[3], vair[3], g[3], d[3], a[3], u[3];
	double rr, h, rho, temp, pa = 0, sair, mach, cd, drag, m, tvac, tnet, inv_m, kd;
	double we = 0, wn = 0, sp;
	int k;

	local_frame(r, up, east, north, &rr);
	h = rr - c->pl.radius_m;
	if (c->wind && c->wind->n > 0) {
		we = ap_table_eval(c->wind, 0, h, &c->iw);
		wn = ap_table_eval(c->wind, 1, h, &c->iw);
	}
	vair[0] = v[0] + w * r[1] - we * east[0] - wn * north[0];
	vair[1] = v[1] - w * r[0] - we * east[1] - wn * north[1];
	vair[2] = v[2] - we * east[2] - wn * north[2];
	sair = norm3(vair);
	if (p->exit_area > 0)
		ap_atmos_eval_p(c->atm, h, &c->ia, &rho, &temp, &pa);
	else
		ap_atmos_eval(c->atm, h, &c->ia, &rho, &temp);
	mach = model_mach(sair, temp);
	cd = ap_table_eval(c->cd, 0, mach, &c->ic);
	drag = c->half_area * rho * sair * sair * cd;
	m = model_mass(p, t - c->t_shift - p->t_start, &tvac, 0);
	inv_m = 1.0 / m;
	tnet = tvac - pa * p->exit_area;
	if (!(tnet > 0))
		tnet = 0;
	if (c->steer && tvac > 0)
		steer_dir(c, c->steer, t, h, up, east, north, vair, sair, d);
	else
		d[0] = up[0], d[1] = up[1], d[2] = up[2];
	if (c->o->gravity == AP_GRAVITY_INVERSE_SQUARE && c->pl.j2 != 0) {
		ap_geo_gravity(&c->pl, r, g);
	} else if (c->o->gravity == AP_GRAVITY_INVERSE_SQUARE) { /* -mu / r^2 along up: geo.c's, from 'up' */
		double gk = -c->pl.mu_m3_s2 / (rr * rr);

		g[0] = gk * up[0], g[1] = gk * up[1], g[2] = gk * up[2];
	} else {
		double g0 = c->o->gravity == AP_GRAVITY_NONE ? 0.0 : AP_G0;

		g[0] = -g0 * up[0], g[1] = -g0 * up[1], g[2] = -g0 * up[2];
	}
	kd = sair > 0 ? drag * inv_m / sair : 0;
	for (k = 0; k < 3; k++)
		a[k] = tnet * inv_m * d[k] + g[k] - kd * vair[k];
	sp = norm3(v);
	if (sp > 0) {
		double is = 1 / sp;

		u[0] = v[0] * is, u[1] = v[1] * is, u[2] = v[2] * is;
	} else {
		u[0] = d[0], u[1] = d[1], u[2] = d[2];
	}
	f[S_LG] = -dot3(g, u);
	if (c->on_pad && h <= AP_PAD_H && dot3(a, up) < 0) {
		/* held on the pad, turning with the planet: the pad bears what the thrust does
		 * not (the acceleration is the ground's own, omega x (omega x r)) */
		f[S_LG] = tnet * inv_m * dot3(d, up);
		a[0] = -w * w * r[0], a[1] = -w * w * r[1], a[2] = 0;
	}
	for (k = 0; k < 3; k++)
		f[S_R + k] = v[k], f[S_V + k] = a[k];
	f[S_LD] = kd * dot3(vair, u);
	f[S_LP] = (tvac - tnet) * inv_m * dot3(d, u);
	f[S_LS] = tvac * inv_m * (1 - dot3(d, u));
	c->last_t = t;
	memcpy(c->last_y, y, sizeof c->last_y);
	c->last_h = h, c->last_mach = mach, c->last_q = 0.5 * rho * sair * sair, c->last_drag_m = drag * inv_m;
	for (k = 0; k < 3; k++) /* the acceleration felt: what is not gravity (thrust, drag, the pad) */
		c->last_felt[k] = f[S_V + k] - g[k];
	if (q) {
		ap_geo_state(&c->pl, t, r, v, we, wn, &q->gs);
		q->h = h, q->rho = rho, q->temp = temp, q->mach = mach, q->cd = cd;
		q->q = 0.5 * rho * sair * sair;
		q->drag = drag, q->thrust = tnet, q->m = m;
		q->accel_g0 = norm3(c->last_felt) / AP_G0;
		memcpy(q->dir, d, sizeof q->dir);
	}
}

static void rhs3(double t, const double *y, double *f, void *ctx)
{
	eval3(ctx, t, y, f, NULL);
}

static void point3(struct f3 *c, double t, const double *y, struct pt3 *q)
{
	double f[NS];

	eval3(c, t, y, f, q);
}

/* --- the driver ------------------------------------------------------------------------ */

enum { Q_MACH, Q_Q, Q_ACCEL, NQ };
enum { SIDE_UP, SIDE_DOWN };

struct max3 {
	double best, t, h;
};

struct drive3 {
	struct f3 c;
	struct ap_ode e;
	struct ap_ode_system sys;
	struct ap_flight_result *r;
	struct ap_trace *trace;
	const struct ap_flight_opts *o;
	double lat0, lon0;          /* rad, the launch point */
	double trace_dt, trace_next;
	unsigned long long trace_k;
	struct max3 mx[2][NQ];      /* each side's maxima */
	struct max3 win[NQ][2];     /* the last two samples of each quantity */
	double sc_t, sc_y[6], sc_h, sc_mach, sc_dm; /* the last step end's altitude, Mach, D/m */
	int nwin[NQ];
	int side, descended, karman, airborne, orbit;
	int traced;                 /* the trace has its last sample */
	int lit;                    /* stage 1 has ignited (or there is no stage): apogees count
	                               from then on, not in the fall after an air launch's release */
	double v_launch;            /* m/s, the inertial speed at the start (stage 1's delta-v is
	                               counted from it) */
	double apogee, t_apogee;
	unsigned long long budget;
	int knots;                  /* steps end on table knots (rk4, dopri5) */
	struct ap_validity *ledger; /* the model-validity ledger; NULL: none */
	struct ap_validity_limits lim;
};

/* The altitude of state y. */
static double alt_of(const struct drive3 *d, const double *y)
{
	return norm3(y + S_R) - d->c.pl.radius_m;
}

static double g_alt(double t, const double *y, void *ctx)
{
	const double *lvl = ctx;

	(void)t;
	return norm3(y + S_R) - lvl[0] - lvl[1];
}

static double g_radial(double t, const double *y, void *ctx)
{
	(void)t, (void)ctx;
	return dot3(y + S_R, y + S_V);
}

/* Fill a final-state block at time t from state y. */
static void fill_final(struct drive3 *d, double t, const double *y, struct ap_final_state *fs)
{
	struct pt3 q;

	point3(&d->c, t, y, &q);
	fs->t_s = t;
	fs->altitude_m = q.h;
	fs->speed_mps = q.gs.v_air_mps;
	fs->vertical_speed_mps = q.gs.vertical_speed_mps;
	fs->latitude_deg = q.gs.latitude / DEG;
	fs->longitude_deg = q.gs.longitude / DEG;
	fs->downrange_m = ap_geo_downrange(&d->c.pl, d->lat0, d->lon0, q.gs.latitude, q.gs.longitude);
}

static void fill_orbit(const struct drive3 *d, const double *y, struct ap_orbit_elems *oe)
{
	struct ap_orbit o;

	ap_orbit_from_state(&d->c.pl, y + S_R, y + S_V, &o);
	oe->sma_m = o.sma_m;
	oe->eccentricity = o.eccentricity;
	oe->perigee_alt_m = o.perigee_alt_m;
	oe->apogee_alt_m = o.apogee_alt_m;
	oe->inclination_deg = o.inclination_rad / DEG;
}

/* The quantities tracked for maxima at (t, y). */
static void quantities(struct drive3 *d, double t, const double *y, double *qv, double *h)
{
	struct f3 *c = &d->c;

	if (!(c->last_t == t && memcmp(c->last_y, y, sizeof c->last_y) == 0)) {
		double f[NS];

		eval3(c, t, y, f, NULL);
	}
	qv[Q_MACH] = c->last_mach, qv[Q_Q] = c->last_q, qv[Q_ACCEL] = norm3(c->last_felt) / AP_G0;
	*h = c->last_h;
}

/* The altitude, Mach number and drag per mass at (t, y), from the cache when the last
 * evaluation was there. */
static void hmd(struct drive3 *d, double t, const double *y, double *h, double *mach, double *drag_m)
{
	struct f3 *c = &d->c;

	if (!(c->last_t == t && memcmp(c->last_y, y, sizeof c->last_y) == 0)) {
		double f[NS];

		eval3(c, t, y, f, NULL);
	}
	*h = c->last_h, *mach = c->last_mach, *drag_m = c->last_drag_m;
}

static void keep_max(struct drive3 *d, int which, double v, double t, double h)
{
	struct max3 *m = &d->mx[d->side][which];

	if (v > m->best)
		*m = (struct max3){ v, t, h };
}

/* A new sample (t, v, h) of quantity 'which': kept if the side's highest, and where the
 * sample before it was a peak (above both neighbours), the vertex of the parabola
 * through the three (the maximum between samples). */
static void quantities(struct drive3 *d, double t, const double *y, double *qv, double *h);

/* The maximum of quantity 'which' on the last step's dense output in [a, b] (golden
 * section: a kink, such as a table knot's, is found as well as a smooth peak). */
static void refine_max(struct drive3 *d, int which, double a, double b)
{
	const double gr = 0.6180339887498949;
	double y[NS], qv[NQ], h, x1 = b - gr * (b - a), x2 = a + gr * (b - a), f1, f2;
	int it;

	ap_ode_dense(&d->e, x1, y), quantities(d, x1, y, qv, &h), f1 = qv[which];
	ap_ode_dense(&d->e, x2, y), quantities(d, x2, y, qv, &h), f2 = qv[which];
	for (it = 0; it < 60 && b - a > 1e-7 * (d->e.t1 - d->e.t0); it++) {
		if (f1 < f2) {
			a = x1, x1 = x2, f1 = f2, x2 = a + gr * (b - a);
			ap_ode_dense(&d->e, x2, y), quantities(d, x2, y, qv, &h), f2 = qv[which];
		} else {
			b = x2, x2 = x1, f2 = f1, x1 = b - gr * (b - a);
			ap_ode_dense(&d->e, x1, y), quantities(d, x1, y, qv, &h), f1 = qv[which];
		}
	}
	x1 = 0.5 * (a + b);
	ap_ode_dense(&d->e, x1, y);
	quantities(d, x1, y, qv, &h);
	keep_max(d, which, qv[which], x1, h);
}

/* A new sample (t, v, h) of quantity 'which': kept if the side's highest, and where the
 * sample before it was a peak (above both neighbours) inside this step, the maximum
 * between its neighbours located on the dense output. */
static void sample_q(struct drive3 *d, int which, double t, double v, double h)
{
	struct max3 *w = d->win[which];

	keep_max(d, which, v, t, h);
	if (d->nwin[which] >= 2 && w[1].best > w[0].best && w[1].best >= v && w[0].t >= d->e.t0 && w[1].t > d->e.t0)
		refine_max(d, which, w[0].t, t);
	w[0] = w[1];
	w[1] = (struct max3){ v, t, h };
	if (d->nwin[which] < 2)
		d->nwin[which]++;
}

/* Sample the tracked quantities at 't' on the last step's dense output. */
static void sample_all(struct drive3 *d, double t)
{
	double y[NS], qv[NQ], h;
	int k;

	if (t >= d->e.t1)
		memcpy(y, d->e.y1, sizeof y);
	else
		ap_ode_dense(&d->e, t, y);
	quantities(d, t, y, qv, &h);
	for (k = 0; k < NQ; k++)
		sample_q(d, k, t, qv[k], h);
}

/* Trace samples due inside the last step (and its end when 'last'). */
static int trace3(struct drive3 *d, size_t stage, double t_until, int last)
{
	struct ap_trace *tr = d->trace;

	if (!tr)
		return 0;
	for (;;) {
		double t = d->trace_next, y[NS];
		struct pt3 q;
		struct ap_trace_point pt;

		if (!(t <= t_until)) {
			if (!last)
				return 0;
			t = t_until;
		}
		if (tr->n >= AP_TRACE_MAX_POINTS)
			return -3;
		ap_ode_dense(&d->e, t, y);
		point3(&d->c, t, y, &q);
		memset(&pt, 0, sizeof pt);
		pt.t = t, pt.h = q.h, pt.v = q.gs.vertical_speed_mps, pt.a_g0 = q.accel_g0, pt.mach = q.mach;
		pt.m = q.m, pt.thrust = q.thrust, pt.drag = q.drag, pt.q = q.q, pt.rho = q.rho, pt.cd = q.cd;
		pt.stage = (int)stage;
		pt.speed = q.gs.v_air_mps;
		pt.v_inertial = q.gs.v_inertial_mps;
		pt.latitude_deg = q.gs.latitude / DEG;
		pt.longitude_deg = q.gs.longitude / DEG;
		pt.downrange = ap_geo_downrange(&d->c.pl, d->lat0, d->lon0, q.gs.latitude, q.gs.longitude);
		pt.flight_path_angle_deg = q.gs.flight_path_angle / DEG;
		pt.heading_deg = q.gs.heading / DEG;
		if (tr->n == tr->cap) {
			size_t cap = tr->cap ? 2 * tr->cap : 1024;
			struct ap_trace_point *np = realloc(tr->p, cap * sizeof *np);

			if (!np)
				return -2;
			tr->p = np, tr->cap = cap;
		}
		tr->p[tr->n++] = pt;
		if (t >= t_until) {
			if (t == d->trace_next)
				d->trace_next = d->trace_dt * (double)++d->trace_k;
			return 0;
		}
		d->trace_next = d->trace_dt * (double)++d->trace_k;
	}
}

/* Could state y be on an orbit with its perigee at the orbit altitude? Only if its
 * semi-major axis reaches that far (the perigee is at most a): the energy decides,
 * without the orbit's elements. */
static int orbit_possible(const struct drive3 *d, const double *y)
{
	const double mu = d->c.pl.mu_m3_s2, r = norm3(y + S_R), v2 = dot3(y + S_V, y + S_V);
	const double e = 0.5 * v2 - mu / r, rp = d->c.pl.radius_m + d->o->orbit_altitude;

	return e >= 0 || -mu / (2 * e) >= rp;
}

/* The osculating perigee's altitude at (t, y) less the orbit altitude: orbit's root. */
static double perigee_above(double t, const double *y, void *ctx)
{
	const struct drive3 *d = ctx;
	struct ap_orbit o;

	(void)t;
	ap_orbit_from_state(&d->c.pl, y + S_R, y + S_V, &o);
	return o.perigee_alt_m - d->o->orbit_altitude;
}

/* The top of the atmosphere's table (m): above it the air is the top's, and drag at
 * its density is what an escape must be clear of. */
static double atmos_top(const struct ap_atmos *a)
{
	return a->kind == AP_ATMOS_US1976 ? 1000e3 : a->t.n ? a->t.x[a->t.n - 1] : 0;
}

/* The event work after each step: Karman, apogee, impact, orbit, maxima. Returns 1 when
 * the flight ends (impact), else 0. */
static int events3(struct drive3 *d, int coast)
{
	struct ap_flight_result *r = d->r;
	const double R = d->c.pl.radius_m;
	const double t0 = d->e.t0, t1 = d->e.t1;
	double h0 = alt_of(d, d->e.y0), h1 = alt_of(d, d->e.y1), te = t1, he = h1;
	double rv0 = dot3(d->e.y0 + S_R, d->e.y0 + S_V), rv1 = dot3(d->e.y1 + S_R, d->e.y1 + S_V);
	int k, impact = 0;

	if (!d->airborne && h1 > AP_PAD_H)
		d->airborne = 1, d->c.on_pad = 0;
	/* an impact ends the flight inside the step: nothing after it counts */
	if (d->airborne && h1 <= 0) {
		double lvl[2] = { R, 0 };

		impact = 1;
		te = h0 > 0 ? ap_ode_root(&d->e, g_alt, lvl, t0, h0, t1, h1) : t0;
		he = 0;
	}
	if (he > r->h_max)
		r->h_max = he, r->t_h_max = te;
	/* the Karman line */
	if (d->karman == 0 && h1 >= AP_KARMAN) {
		double lvl[2] = { R, AP_KARMAN };

		r->t_karman_up = h0 >= AP_KARMAN ? t0 : ap_ode_root(&d->e, g_alt, lvl, t0, h0 - AP_KARMAN, t1, h1 - AP_KARMAN);
		d->karman = 1;
	} else if (d->karman == 1 && h1 < AP_KARMAN) {
		double lvl[2] = { R, AP_KARMAN };

		r->t_karman_down = ap_ode_root(&d->e, g_alt, lvl, t0, h0 - AP_KARMAN, t1, h1 - AP_KARMAN);
		d->karman = 2;
	}
	/* the maxima: samples at the step's end (and, for an adaptive step, a quarter,
	 * half and three quarters through it), each peak refined on the dense output */
	if (d->airborne && d->o->until != AP_UNTIL_APOGEE) {
		if (d->e.type->adaptive)
			for (k = 1; k < 4; k++)
				if (t0 + 0.25 * k * (t1 - t0) < te)
					sample_all(d, t0 + 0.25 * k * (t1 - t0));
		sample_all(d, te);
	}
	/* an apogee: the radial velocity turning from up to down */
	if (d->airborne && d->lit && rv0 > 0 && rv1 <= 0) {
		double ta = ap_ode_root(&d->e, g_radial, NULL, t0, rv0, t1, rv1), y[NS], ha;

		if (ta <= te) {
			ap_ode_dense(&d->e, ta, y);
			ha = alt_of(d, y);
			if (ha > r->h_max)
				r->h_max = ha, r->t_h_max = ta;
			if (!(ha > d->apogee) && !isnan(d->apogee))
				ha = d->apogee, ta = d->t_apogee;
			d->apogee = ha, d->t_apogee = ta;
			/* the ascent ends at the first apogee of the final coast (an air launch falls
			 * before it climbs: that is not the descent) */
			if (d->side == SIDE_UP && coast)
				d->side = SIDE_DOWN, d->descended = 1;
			if (d->o->until == AP_UNTIL_APOGEE && coast) {
				r->end = AP_END_APOGEE;
				r->t_end = ta;
				return 1;
			}
			if (d->orbit && coast && !isfinite(d->o->t_max)) { /* in orbit, at its apogee: nothing
			                                                       more will happen (a t_max flies on) */
				r->end = AP_END_ORBIT;
				r->t_end = ta;
				return 1;
			}
			if (coast && d->o->gravity == AP_GRAVITY_INVERSE_SQUARE && !isfinite(d->o->t_max)) {
				struct ap_orbit o;

				/* a closed orbit clear of the air (perigee above 100 km) that misses the orbit
				 * altitude: round again and again; a lower one comes down, so it flies on */
				ap_orbit_from_state(&d->c.pl, y + S_R, y + S_V, &o);
				if (o.perigee_alt_m >= AP_KARMAN && o.eccentricity < 1) {
					r->end = AP_END_ORBIT_LOW;
					r->t_end = ta;
					return 1;
				}
			}
		}
	}
	/* orbit: the osculating perigee reaching the chosen altitude, located on the step */
	if (!d->orbit && !impact && orbit_possible(d, d->e.y1)) {
		struct ap_orbit o;

		ap_orbit_from_state(&d->c.pl, d->e.y1 + S_R, d->e.y1 + S_V, &o);
		if (o.perigee_alt_m >= d->o->orbit_altitude && o.eccentricity < 1) {
			double p0 = perigee_above(t0, d->e.y0, d), y[NS];

			d->orbit = 1;
			r->t_orbit = p0 >= 0 ? t0 : ap_ode_root(&d->e, perigee_above, d, t0, p0, t1, perigee_above(t1, d->e.y1, d));
			ap_ode_dense(&d->e, r->t_orbit, y);
			fill_orbit(d, y, &r->orbit_reached);
		}
	}
	if (impact) {
		double y[NS];
		struct ap_final_state fs;
		struct pt3 q;

		ap_ode_dense(&d->e, te, y);
		point3(&d->c, te, y, &q);
		r->t_impact = te;
		r->v_impact = q.gs.v_air_mps;
		fill_final(d, te, y, &fs);
		r->impact_latitude_deg = fs.latitude_deg;
		r->impact_longitude_deg = fs.longitude_deg;
		r->impact_downrange_m = fs.downrange_m;
		r->end = AP_END_IMPACT;
		r->t_end = te;
		return 1;
	}
	if (coast && !d->airborne && !isfinite(d->o->t_max)) { /* on the ground, nothing left to burn */
		r->end = AP_END_NO_LIFTOFF;
		r->t_end = t1;
		return 1;
	}
	/* escaping: unbound, climbing, and above the atmosphere's table (no drag to stop it) */
	if (coast && d->airborne && d->o->gravity == AP_GRAVITY_INVERSE_SQUARE && rv1 > 0 &&
	    (h1 >= atmos_top(d->c.atm) || !(d->c.half_area > 0))) {
		struct ap_orbit o;

		ap_orbit_from_state(&d->c.pl, d->e.y1 + S_R, d->e.y1 + S_V, &o);
		if (o.energy_j_kg >= 0) {
			r->end = AP_END_ESCAPE;
			r->t_end = t1;
			return 1;
		}
	}
	return 0;
}

struct mach_level {
	struct drive3 *d;
	double level;
};

static double g_mach_level(double t, const double *y, void *ctx)
{
	struct mach_level *m = ctx;
	struct pt3 q;

	point3(&m->d->c, t, y, &q);
	return q.mach - m->level;
}

/* The first of the increasing knots 'x' (n) strictly between a and b (either order). */
static double knot_between(const double *x, size_t n, double a, double b)
{
	size_t i;

	if (b > a) {
		for (i = 0; i < n; i++)
			if (x[i] > a && x[i] < b)
				return x[i];
	} else {
		for (i = n; i-- > 0;)
			if (x[i] < a && x[i] > b)
				return x[i];
	}
	return NAN;
}

/* The cut hook: the first knot the last step crossed whose kink matters (an atmosphere
 * table's altitude knot or a drag-table Mach knot, where drag is not negligible), a
 * pitch program's time knot, or a gravity turn's start. */
static double cut3(const struct ap_ode *e, void *ctx)
{
	struct drive3 *d = ctx;
	const double t0 = e->t0, t1 = e->t1, w = t1 - t0;
	double best = NAN;
	const struct ap_steering *s = d->c.steer;

	/* the steering's boundaries: a pitch program's knots, a gravity turn's start */
	if (s && s->kind == AP_STEER_PITCH_PROGRAM && s->pitch) {
		double k = knot_between(s->pitch->x, s->pitch->n, t0, t1);

		if (!isnan(k))
			best = k;
	}
	if (s && s->kind == AP_STEER_GRAVITY_TURN) {
		if (!isnan(s->turn_start_s) && s->turn_start_s > t0 && s->turn_start_s < t1 &&
		    (isnan(best) || s->turn_start_s < best))
			best = s->turn_start_s;
		if (isnan(s->turn_start_s) && !isnan(s->turn_start_altitude_m)) {
			double h0 = alt_of(d, e->y0) - s->turn_start_altitude_m, h1 = alt_of(d, e->y1) - s->turn_start_altitude_m;

			if (h0 < 0 && h1 > 0) {
				double lvl[2] = { d->c.pl.radius_m, s->turn_start_altitude_m };
				double tc = ap_ode_root(e, g_alt, lvl, t0, h0, t1, h1);

				if (isnan(best) || tc < best)
					best = tc;
			}
		}
	}
	if (!d->knots || !(d->c.half_area > 0))
		return best;
	{
		/* the table knots, where drag matters: D/m over the step above a tenth of the
		 * velocity tolerance */
		struct { double h, mach, dm; } q0, q1;
		double tol = 0.1 * (d->o->atol + d->o->rtol * norm3(e->y1 + S_V));

		if (d->sc_t == t0 && memcmp(d->sc_y, e->y0, sizeof d->sc_y) == 0) /* the last step's end */
			q0.h = d->sc_h, q0.mach = d->sc_mach, q0.dm = d->sc_dm;
		else
			hmd(d, t0, e->y0, &q0.h, &q0.mach, &q0.dm);
		hmd(d, t1, e->y1, &q1.h, &q1.mach, &q1.dm);
		if (fmax(q0.dm, q1.dm) * w < tol)
			return best;
		if (d->c.atm->kind == AP_ATMOS_TABLE) {
			double k = knot_between(d->c.atm->t.x, d->c.atm->t.n, q0.h, q1.h);

			if (!isnan(k)) {
				double lvl[2] = { d->c.pl.radius_m, k };
				double tc = ap_ode_root(e, g_alt, lvl, t0, q0.h - k, t1, q1.h - k);

				if (isnan(best) || tc < best)
					best = tc;
			}
		}
		{
			double k = knot_between(d->c.cd->x, d->c.cd->n, q0.mach, q1.mach);

			if (!isnan(k)) {
				struct mach_level ml = { d, k };
				double tc = ap_ode_root(e, g_mach_level, &ml, t0, q0.mach - k, t1, q1.mach - k);

				if (isnan(best) || tc < best)
					best = tc;
			}
		}
	}
	return best;
}

/* The flight's pieces with the ignition delay in front: a coast of the whole vehicle
 * while it falls (or is carried) before stage 1 lights. */
static size_t pieces(const struct ap_vehicle *v, struct phase *ph, double *m_ign, double *peak)
{
	size_t n;

	if (v->nstages == 0) {
		ph[0] = (struct phase){ 0, 0, v->payload, 0, 0, 0, INFINITY, 0, 0, 1 };
		return 1;
	}
	n = build_phases(v, ph, m_ign, peak);
	return n;
}

/* One table limit of the ledger over [ta, tb] of the step just taken, where the quantity
 * is monotone, from 'qa' to 'qb' (altitude 'hb' at tb): 'g' the quantity less the limit
 * on the dense output ('ctx' its context), beyond the limit above ('above' 1) or below. A
 * span opens or closes where the dense output crosses the limit. */
static void ledger3_piece(struct drive3 *d, enum ap_validity_kind kind, double (*g)(double, const double *, void *),
                          void *ctx, double limit, int above, double ta, double qa, double tb, double qb, double hb)
{
	struct ap_validity *l = d->ledger;
	const int out = above ? qb > limit : qb < limit, was = above ? qa > limit : qa < limit;
	double tc, y[NS];

	if (out != (l->open[kind] != 0)) {
		tc = out == was ? ta : ap_ode_root(&d->e, g, ctx, ta, qa - limit, tb, qb - limit);
		ap_ode_dense(&d->e, tc, y);
		if (out)
			ap_validity_open(l, kind, tc, fmax(alt_of(d, y), 0.0), limit, was ? qa : g(tc, y, ctx) + limit, 0);
		else
			ap_validity_close(l, kind, tc, fmax(alt_of(d, y), 0.0));
	}
	if (out)
		ap_validity_extend(l, kind, tb, hb, qb);
}

/* ledger3_piece over the step from (t0, q0) to (te, qe, he), cut at 'tcut' (NAN: none),
 * a turn of the quantity inside the step, where it is 'qcut' at altitude 'hcut'. */
static void ledger3_limit(struct drive3 *d, enum ap_validity_kind kind, double (*g)(double, const double *, void *),
                          void *ctx, double limit, int above, double q0, double te, double qe, double he,
                          double tcut, double qcut, double hcut)
{
	double ta = d->e.t0, qa = q0;

	if (tcut > ta && tcut < te) {
		ledger3_piece(d, kind, g, ctx, limit, above, ta, qa, tcut, qcut, hcut);
		ta = tcut, qa = qcut;
	}
	ledger3_piece(d, kind, g, ctx, limit, above, ta, qa, te, qe, he);
}

/* The ledger after the step just taken (which ended the flight inside it: 'ended'). */
static __attribute__((noinline)) void ledger3_step(struct drive3 *d, int ended)
{
	const struct ap_validity_limits *lim = &d->lim;
	double te = d->e.t1, y[NS], h0, m0, dm, he, me, lvl_hi[2] = { d->c.pl.radius_m, lim->h_hi };
	double lvl_lo[2] = { d->c.pl.radius_m, lim->h_lo };
	struct mach_level mhi = { d, lim->mach_hi }, mlo = { d, lim->mach_lo };

	hmd(d, d->e.t0, d->e.y0, &h0, &m0, &dm);
	if (ended && d->r->t_end < te)
		te = d->r->t_end;
	ap_ode_dense(&d->e, te, y);
	hmd(d, te, te == d->e.t1 ? d->e.y1 : y, &he, &me, &dm);
	if (ended && d->r->end == AP_END_IMPACT)
		he = 0;
	/* the apogee inside the step: the altitude's turn */
	ledger3_limit(d, AP_VALID_ALT_ABOVE_ATM, g_alt, lvl_hi, lim->h_hi, 1, h0, te, he, he, d->t_apogee, d->apogee,
	              d->apogee);
	ledger3_limit(d, AP_VALID_ALT_BELOW_ATM, g_alt, lvl_lo, lim->h_lo, 0, h0, te, he, he, NAN, NAN, NAN);
	if (isfinite(lim->mach_hi)) { /* located to the step ends and the crossings (no turn of Mach sought) */
		ledger3_limit(d, AP_VALID_MACH_ABOVE_CD, g_mach_level, &mhi, lim->mach_hi, 1, m0, te, me, he, NAN, NAN, NAN);
		ledger3_limit(d, AP_VALID_MACH_BELOW_CD, g_mach_level, &mlo, lim->mach_lo, 0, m0, te, me, he, NAN, NAN, NAN);
	}
}

/* Steps between looks at the cancel flag and the budget. */
#define POLL3 1024

enum ap_status ap_flight3_run(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                              const struct ap_flight_opts *opts, struct ap_flight_result *r,
                              struct ap_trace *trace, struct ap_diag *diag)
{
	return ap_flight3_run_ledger(v, atm, aero, opts, r, trace, NULL, diag);
}

enum ap_status ap_flight3_run_ledger(const struct ap_vehicle *v, const struct ap_atmos *atm,
                                     const struct ap_aero *aero, const struct ap_flight_opts *opts,
                                     struct ap_flight_result *r, struct ap_trace *trace,
                                     struct ap_validity *ledger, struct ap_diag *diag)
{
	struct drive3 *d;
	struct phase *ph;
	double m_ign[AP_MAX_STAGES], peak[AP_MAX_STAGES], y[NS] = { 0 }, y_ign[NS] = { 0 }, speed, t = 0, t_stop;
	const struct ap_launch *L = &v->launch;
	const double delay = L->ignition_delay_s > 0 ? L->ignition_delay_s : 0;
	const struct ap_ode_step_type *type = opts->method == AP_METHOD_EULER ? &ap_ode_euler
	                                      : opts->method == AP_METHOD_RK4 ? &ap_ode_rk4 : &ap_ode_dopri5;
	enum ap_status st = AP_OK;
	size_t np, k, i, nst = v->nstages;
	int rc = 0;

	if ((st = ap_flight_opts_check(opts, diag)) != AP_OK)
		return st;
	if (nst > AP_MAX_STAGES)
		return ap_diag_set(diag, AP_EINVAL, "a vehicle has at most %d stages", AP_MAX_STAGES);
	if (opts->cancel && *opts->cancel)
		return ap_diag_set(diag, AP_ECANCEL, "cancelled");
	d = calloc(1, sizeof *d);
	ph = malloc((count_phases(v) + 1) * sizeof *ph);
	if (!d || !ph) {
		free(d), free(ph);
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for a flight");
	}
	memset(r, 0, sizeof *r);
	r->nstages = nst;
	r->three_dof = 1;
	r->apogee = r->t_apogee = r->t_karman_up = r->t_karman_down = r->t_impact = r->v_impact = NAN;
	r->t_orbit = r->impact_latitude_deg = r->impact_longitude_deg = r->impact_downrange_m = NAN;
	r->orbit_reached = r->orbit_final = (struct ap_orbit_elems){ NAN, NAN, NAN, NAN, NAN };
	for (i = 0; i < AP_MAX_STAGES; i++) {
		r->burnout[i].t = r->burnout[i].h = r->burnout[i].v = NAN;
		r->stage_dv[i] = NAN;
		r->budget[i] = (struct ap_dv_budget){ NAN, NAN, NAN, NAN, NAN };
		r->backpressure[i] = (struct ap_backpressure){ NAN, NAN, NAN, 0, 0, NAN, NAN, 0, NAN, NAN, NAN };
		r->orbit_burnout[i] = (struct ap_orbit_elems){ NAN, NAN, NAN, NAN, NAN };
		r->steering_loss[i] = NAN;
	}
	np = pieces(v, ph, m_ign, peak);
	if (nst > 0 && delay > 0) { /* the pieces fly 'delay' later, the vehicle falls first */
		memmove(ph + 1, ph, np * sizeof *ph);
		ph[0] = (struct phase){ 0, 0, ph[1].m_start, 0, 0, -delay, 0, 0, 0, 0 };
		np++;
	}
	d->o = opts, d->r = r, d->trace = trace;
	memset(&d->c, 0, sizeof d->c);
	d->c.v = v, d->c.atm = atm, d->c.cd = &aero->cd, d->c.wind = opts->wind, d->c.o = opts;
	d->c.p = ph, d->c.t_shift = delay;
	d->c.half_area = opts->drag ? 0.5 * v->ref_area * opts->drag_scale : 0.0;
	d->c.heading = L->heading_deg * DEG;
	d->c.last_t = NAN;
	ap_planet_default(&d->c.pl);
	if (v->planet.set) {
		d->c.pl.radius_m = v->planet.radius_m;
		d->c.pl.mu_m3_s2 = v->planet.mu_m3_s2;
		d->c.pl.rotation_rad_s = v->planet.rotation_rad_s;
		d->c.pl.j2 = v->planet.j2;
	}
	d->knots = opts->method != AP_METHOD_EULER;
	d->budget = opts->max_steps ? opts->max_steps : AP_FLIGHT_MAX_STEPS;
	if ((d->ledger = ledger) != NULL) {
		ap_validity_init(ledger);
		ap_validity_limits_get(&d->lim, atm, aero, opts->drag);
	}
	d->apogee = d->t_apogee = NAN;
	d->sc_t = NAN;
	for (k = 0; k < NQ; k++)
		d->mx[0][k] = d->mx[1][k] = (struct max3){ -INFINITY, NAN, NAN };
	d->lat0 = L->latitude_deg * DEG, d->lon0 = L->longitude_deg * DEG;
	speed = L->speed_mps > 0 ? L->speed_mps : 0;
	if (!isnan(L->mach) && L->mach > 0) {
		double rho, temp;
		size_t hint = 0;

		ap_atmos_eval(atm, L->altitude_m, &hint, &rho, &temp);
		speed = L->mach * sqrt(AP_GAMMA * AP_R_AIR * temp);
	}
	ap_geo_launch_state(&d->c.pl, 0, d->lat0, d->lon0, L->altitude_m, speed, L->flight_path_angle_deg * DEG,
	                    L->heading_deg * DEG, y + S_R, y + S_V);
	{ /* the launch heading's plane: up x (the heading's horizontal direction), at t = 0 */
		double up[3], east[3], north[3], rr, h0[3], nn;

		local_frame(y + S_R, up, east, north, &rr);
		if (fabs(fabs(L->latitude_deg) - 90) < 1e-9) { /* at a pole: the launch meridian's north */
			double lon = L->longitude_deg * DEG, sg = L->latitude_deg > 0 ? -1 : 1;

			north[0] = sg * cos(lon), north[1] = sg * sin(lon), north[2] = 0;
			east[0] = north[1] * up[2] - north[2] * up[1]; /* north x up, as geo.c's */
			east[1] = north[2] * up[0] - north[0] * up[2];
			east[2] = north[0] * up[1] - north[1] * up[0];
		}
		direction(up, east, north, 0, L->heading_deg * DEG, h0);
		d->c.plane_n[0] = up[1] * h0[2] - up[2] * h0[1];
		d->c.plane_n[1] = up[2] * h0[0] - up[0] * h0[2];
		d->c.plane_n[2] = up[0] * h0[1] - up[1] * h0[0];
		nn = norm3(d->c.plane_n);
		for (k = 0; k < 3; k++)
			d->c.plane_n[k] /= nn;
	}
	d->c.on_pad = !(L->altitude_m > 0) && !(speed > 0);
	d->airborne = !d->c.on_pad;
	d->v_launch = norm3(y + S_V);
	d->sys = (struct ap_ode_system){ NS, 3, 6, rhs3, &d->c };
	ap_ode_init(&d->e, type, &d->sys, opts->rtol, opts->atol);
	d->e.cut = cut3, d->e.cut_ctx = d;
	t_stop = fmin(opts->t_max, AP_FLIGHT_T_CAP);
	/* flight time runs from the drop (t = 0 at the launch state); the pieces' own times
	 * run from ignition, so the clock is shifted by 'delay' in the model */
	if (trace) {
		trace->n = 0;
		trace->three_dof = 1;
		d->trace_dt = opts->trace_interval > 0 ? opts->trace_interval
		                                      : opts->method == AP_METHOD_DOPRI5 ? 0.1 : opts->dt;
		d->trace_next = 0, d->trace_k = 0;
	}
	r->h_max = L->altitude_m, r->t_h_max = 0;
	d->karman = L->altitude_m >= AP_KARMAN ? 1 : 0;
	if (d->karman)
		r->t_karman_up = 0; /* launched above the line: in space from the start */
	for (k = 0; k < np && rc == 0; k++) {
		const struct phase *p = &ph[k];
		const int coast = p->stage >= nst || (delay > 0 && k == 0);
		const double t_end = fmin(p->t_end + delay, t_stop);
		const int fresh = !coast && (k == 0 || ph[k - 1].stage != p->stage || (delay > 0 && k == 1));
		double t_base;
		unsigned long long n = 0;

		if (fresh)
			memcpy(y_ign, k == 0 ? y : d->e.y1, sizeof y_ign);
		d->c.p = p;
		d->lit = d->lit || !coast || nst == 0;
		d->c.steer = !coast ? &v->stage[p->stage].steer : NULL;
		if (delay > 0 && k == 0) /* the pre-ignition coast: no thrust, the whole vehicle */
			d->c.steer = NULL;
		for (size_t q = 0; q < NQ; q++) /* no parabola across the piece's boundary (a jump) */
			d->nwin[q] = 0;
		if (k == 0)
			ap_ode_reset(&d->e, 0, y, 1);
		else
			ap_ode_reset(&d->e, d->e.t1, d->e.y1, 0);
		t = t_base = d->e.t1; /* the fixed steps count from the piece's start */
		while (t < t_end) {
			int s;

			if (type->adaptive) {
				s = ap_ode_step(&d->e, t_end);
			} else {
				double t1 = t_base + (double)(n + 1) * opts->dt;

				if (t1 > t_end - 1e-9 * opts->dt)
					t1 = t_end;
				s = ap_ode_step_to(&d->e, t1);
				/* after a cut onto a knot, on from the grid point before it */
				n = (unsigned long long)floor((d->e.t1 - t_base) / opts->dt + 1e-9);
			}
			if (s != 0) {
				rc = -1;
				break;
			}
			t = d->e.t1;
			{
				int ended = events3(d, coast && p->t_end == INFINITY);

				if (d->ledger)
					ledger3_step(d, ended);
				if ((rc = trace3(d, coast ? 0 : p->stage + 1, ended ? r->t_end : t, ended)) != 0)
					break;
				if (ended) {
					d->traced = 1;
					rc = 1;
					break;
				}
			}
			if (d->knots) { /* for the next step's cut: its start */
				hmd(d, d->e.t1, d->e.y1, &d->sc_h, &d->sc_mach, &d->sc_dm);
				d->sc_t = d->e.t1;
				memcpy(d->sc_y, d->e.y1, sizeof d->sc_y);
			}
			if ((d->e.steps + d->e.rejected) % POLL3 == 0) {
				if (opts->cancel && *opts->cancel) {
					rc = -5;
					break;
				}
			}
			if (d->e.steps + d->e.rejected >= d->budget) {
				rc = -4;
				break;
			}
		}
		if (rc == 0 && t >= t_stop) {
			r->end = opts->t_max <= AP_FLIGHT_T_CAP ? AP_END_T_MAX : AP_END_T_CAP;
			r->t_end = t;
			rc = 1;
		}
		if (rc == 0 && !coast && p->last) { /* a burnout */
			const size_t si = p->stage;
			const double *y1 = d->e.y1;
			struct ap_dv_budget *b = &r->budget[si];
			const struct ap_stage *sg = &v->stage[si];
			const struct ap_curve *cv = sg->motor.curve;
			double v1 = norm3(y1 + S_V), v0 = norm3(y_ign + S_V);

			r->burnout[si] = (struct ap_burnout){ t, alt_of(d, y1), v1 };
			if (!cv || cv->constant) {
				double m1 = p->m_start - p->mdot * (p->t_end - p->t_start);

				b->ideal = p->thrust / p->mdot * log(p->m_start / m1);
			} else {
				b->ideal = cv->total_impulse / sg->motor.m_prop * log(m_ign[si] / (m_ign[si] - sg->motor.m_prop));
			}
			b->gravity_loss = y1[S_LG] - y_ign[S_LG];
			b->drag_loss = y1[S_LD] - y_ign[S_LD];
			b->pressure_loss = y1[S_LP] - y_ign[S_LP];
			r->steering_loss[si] = y1[S_LS] - y_ign[S_LS];
			b->achieved = v1 - v0;
			fill_orbit(d, y1, &r->orbit_burnout[si]);
		}
	}
	if (rc < 0 && d->ledger) {
		if (rc == -4)
			ap_validity_open(d->ledger, AP_VALID_STEP_BUDGET, t, fmax(alt_of(d, d->e.y1), 0.0), (double)d->budget,
			                 NAN, 0);
		ap_validity_close_all(d->ledger, t, fmax(alt_of(d, d->e.y1), 0.0));
	}
	if (rc < 0) {
		switch (rc) {
		case -2:
			st = ap_diag_set(diag, AP_ENOMEM, "out of memory growing the flight trace");
			break;
		case -3:
			st = ap_diag_set(diag, AP_EINVAL, "the flight trace would hold more than %d samples (at t = %g s); "
			                 "sample less often", AP_TRACE_MAX_POINTS, t);
			break;
		case -4:
			st = ap_diag_set(diag, AP_ESIM, "the flight used its budget of %llu steps (--max-steps) at t = %g s "
			                 "without ending; take a longer step or raise --max-steps", d->budget, t);
			break;
		case -5:
			st = ap_diag_set(diag, AP_ECANCEL, "cancelled at t = %g s", t);
			break;
		default:
			st = ap_diag_set(diag, AP_ESIM, "the state stopped being finite at t = %g s", t);
		}
		goto out;
	}
	if (d->trace && !d->traced && trace3(d, 0, d->e.t1, 1) != 0) {
		st = ap_diag_set(diag, AP_ENOMEM, "out of memory growing the flight trace");
		goto out;
	}
	{
		double yend[NS], prev = d->v_launch;

		if (r->end == AP_END_IMPACT || r->end == AP_END_APOGEE || r->end == AP_END_ORBIT || r->end == AP_END_ORBIT_LOW)
			ap_ode_dense(&d->e, r->t_end, yend);
		else
			memcpy(yend, d->e.y1, sizeof yend), r->t_end = d->e.t1;
		fill_final(d, r->t_end, yend, &r->final);
		fill_orbit(d, yend, &r->orbit_final);
		if (d->ledger)
			ap_validity_close_all(d->ledger, r->t_end, fmax(r->final.altitude_m, 0.0));
		if (!isnan(d->apogee)) {
			r->apogee = d->apogee, r->t_apogee = d->t_apogee;
		}
		if (r->end == AP_END_ESCAPE)
			r->apogee = r->t_apogee = NAN;
		r->mach_max_up = d->mx[0][Q_MACH].best, r->t_mach_max_up = d->mx[0][Q_MACH].t, r->h_mach_max_up = d->mx[0][Q_MACH].h;
		r->q_max_ascent = d->mx[0][Q_Q].best, r->t_q_max_ascent = d->mx[0][Q_Q].t, r->h_q_max_ascent = d->mx[0][Q_Q].h;
		r->accel_max_ascent_g0 = d->mx[0][Q_ACCEL].best, r->t_accel_max_ascent = d->mx[0][Q_ACCEL].t,
		r->h_accel_max_ascent = d->mx[0][Q_ACCEL].h;
		r->mach_max_down = d->mx[1][Q_MACH].best, r->t_mach_max_down = d->mx[1][Q_MACH].t,
		r->h_mach_max_down = d->mx[1][Q_MACH].h;
		r->q_max_descent = d->mx[1][Q_Q].best, r->t_q_max_descent = d->mx[1][Q_Q].t, r->h_q_max_descent = d->mx[1][Q_Q].h;
		r->accel_max_descent_g0 = d->mx[1][Q_ACCEL].best, r->t_accel_max_descent = d->mx[1][Q_ACCEL].t,
		r->h_accel_max_descent = d->mx[1][Q_ACCEL].h;
		if (!d->airborne) {
			r->mach_max_up = r->t_mach_max_up = r->h_mach_max_up = NAN;
			r->q_max_ascent = r->t_q_max_ascent = r->h_q_max_ascent = NAN;
			r->accel_max_ascent_g0 = r->t_accel_max_ascent = r->h_accel_max_ascent = NAN;
			if (r->end != AP_END_T_MAX)
				r->end = AP_END_NO_LIFTOFF;
		}
		if (!d->descended || !isfinite(r->mach_max_down)) {
			r->mach_max_down = r->t_mach_max_down = r->h_mach_max_down = NAN;
			r->q_max_descent = r->t_q_max_descent = r->h_q_max_descent = NAN;
			r->accel_max_descent_g0 = r->t_accel_max_descent = r->h_accel_max_descent = NAN;
		}
		for (i = 0; i < nst && !isnan(r->burnout[i].v); i++) {
			r->stage_dv[i] = r->burnout[i].v - prev;
			prev = r->burnout[i].v;
		}
	}
	r->steps = d->e.steps;
	r->rejected = d->e.rejected;
	r->rhs_evals = d->e.evals;
	/* (a flight that ends where it starts, launched into the ground, has nothing to resolve) */
	if (opts->method != AP_METHOD_DOPRI5 && opts->dt > r->t_end + delay && r->t_end > 0)
		st = ap_diag_set(diag, AP_EINVAL, "time step %g s is longer than the whole flight (%g s): no step "
		                 "of it is resolved", opts->dt, r->t_end);
out:
	r->steps = d->e.steps; /* a failed flight's work too (ap_flight_estimate reads it) */
	r->rejected = d->e.rejected;
	r->rhs_evals = d->e.evals;
	free(ph);
	free(d);
	return st;
}
