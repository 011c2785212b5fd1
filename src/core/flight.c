/* flight.c: one vertical flight (see flight.h).
 *
 * The state is y = (h, v, Lg, Ld, Lp): altitude, vertical velocity, and the gravity, drag
 * and back-pressure losses integrated alongside (Lg' = g, Ld' = D/m, Lp' = (T_vac - T)/m),
 * so each stage's delta-v budget adds up to the integrator's accuracy. Mass is known in
 * closed form within a burn. Thrust and mass jump at every burnout, and a thrust curve's
 * slope jumps at each of its points, so the flight is integrated piece by piece (a
 * "phase": one stretch of a burn between consecutive curve times, or a whole constant
 * burn, or the final coast), each carrying its stage's index. Within a piece the vacuum
 * thrust is linear, T0 + s (t - t0), and the mass quadratic,
 * m0 - (t - t0) (mdot0 + c (t - t0)), from the curve's exact cumulative impulse. Every
 * method steps exactly onto each piece's end (Euler and RK4 shorten their last step of
 * one); Euler and RK4 count their steps afresh from it, DOPRI5 keeps its step size across
 * the pieces of one stage and at a burnout restarts from the larger of Hairer's starting
 * step and half the step it had. With a nozzle exit area the net
 * thrust is T_vac - p_a A_e, clamped at 0 (net_thrust_watch records a clamp; a stage that
 * could never push is refused at its ignition, ignition_check).
 * RK4 and DOPRI5 also end their steps on the table knots the trajectory crosses where
 * the kink matters (atmosphere knots, the 1976 standard's band edges, Cd Mach knots:
 * kinks of the right-hand side): where the jump in the acceleration's rate that the knot
 * puts in drag or back-pressure (kink_jerk_atm, kink_jerk_mach) would cost a step over it more than a tenth
 * of its velocity tolerance (kink_error; the embedded error estimate sees only a twelfth
 * of that cost, so the control alone lets it through). As an event: predicted before
 * the step (knot_ahead), and cut at on the dense output after it (knot_cut, taking the
 * step again to the knot). A DOPRI5 step that lands on a knot flies the segment it comes
 * from throughout, extended past the knot (holds_pin: its stages overshoot the step's
 * end), and a predicted landing a little off the knot is moved onto it by a Newton step
 * on its dense output (land_on_knot). The clamp of a nozzle's net thrust at 0 and the
 * liftoff off the pad are step boundaries of RK4 and DOPRI5 the same way (clamp_cut,
 * liftoff_cut: the step taken again to the crossing, on its start's side throughout).
 * DOPRI5's stages fly held table segments (flight_model.h: no hunt while the state stays
 * in a segment), as Euler's loop does; the event searches hunt.
 * AP_UNTIL_APOGEE (a sweep's point) integrates h and v alone, with the same arithmetic
 * for them as the whole flight, and stops at the apogee: no maxima, no losses.
 * Euler keeps its fixed step, landing only on the pieces' ends: the paper's numbers.
 * Events are found on each step's dense output: linear for Euler (the paper's method is
 * first order), cubic Hermite for RK4, Shampine's quartic for DOPRI5.
 * Crossings (Karman line, apogee, impact) are located by regula falsi (Illinois) and
 * extrema (Mach, dynamic pressure, acceleration) by golden-section search on it: between
 * samples at step ends that bracket them, and inside a step (scan_interval) at the table
 * knots it crosses and in the smooth pieces between. The extrema are kept for the ascent
 * and for the descent apart, switching where the vertical velocity changes sign. */
#include <config.h>

#include "flight.h"
#include "dopri5.h"
#include "fastmath.h"
#include "flight3.h"
#include "flight_model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* fmin and fmax for numbers that are not NAN, inline (libm's are calls: 16 a step) */
static inline double min2(double a, double b)
{
	return b < a ? b : a;
}

static inline double max2(double a, double b)
{
	return b > a ? b : a;
}

void ap_flight_opts_default(struct ap_flight_opts *o)
{
	o->method = AP_METHOD_EULER;
	o->dt = 0.01;
	o->rtol = 1e-9;
	o->atol = 1e-6;
	o->t_max = INFINITY;
	o->drag = 1;
	o->gravity = AP_GRAVITY_INVERSE_SQUARE;
	o->trace_interval = 0.0;
	o->cancel = NULL;
	o->max_steps = AP_FLIGHT_MAX_STEPS;
	o->until = AP_UNTIL_IMPACT;
	o->wind = NULL;
	o->orbit_altitude = AP_KARMAN;
	o->drag_scale = 1;
}

enum ap_status ap_flight_opts_check(const struct ap_flight_opts *o, struct ap_diag *diag)
{
	if (o->method != AP_METHOD_EULER && o->method != AP_METHOD_RK4 && o->method != AP_METHOD_DOPRI5)
		return ap_diag_set(diag, AP_EINVAL, "unknown integration method");
	if (!isfinite(o->dt) || !(o->dt > 0))
		return ap_diag_set(diag, AP_EINVAL, "time step %g s must be a positive number", o->dt);
	if (!isfinite(o->rtol) || !(o->rtol > 0) || !isfinite(o->atol) || !(o->atol > 0))
		return ap_diag_set(diag, AP_EINVAL, "tolerances rtol %g and atol %g must be positive numbers", o->rtol,
		                   o->atol);
	if (o->method == AP_METHOD_DOPRI5 && o->rtol < AP_FLIGHT_RTOL_MIN)
		return ap_diag_set(diag, AP_EINVAL, "relative tolerance %g is below %g, the tightest double precision "
		                   "can deliver", o->rtol, AP_FLIGHT_RTOL_MIN);
	if (!isfinite(o->drag_scale) || !(o->drag_scale > 0))
		return ap_diag_set(diag, AP_EINVAL, "drag scale %g must be a positive number", o->drag_scale);
	if (isnan(o->orbit_altitude))
		return ap_diag_set(diag, AP_EINVAL, "the orbit altitude is not a number");
	if (isnan(o->t_max) || !(o->t_max > 0))
		return ap_diag_set(diag, AP_EINVAL, "t_max %g s must be a positive number", o->t_max);
	if (o->method != AP_METHOD_DOPRI5 && o->dt > fmin(o->t_max, AP_FLIGHT_T_CAP))
		return ap_diag_set(diag, AP_EINVAL, "time step %g s is longer than the flight may last (%g s)", o->dt,
		                   fmin(o->t_max, AP_FLIGHT_T_CAP));
	if (!isfinite(o->trace_interval) || o->trace_interval < 0 ||
	    (o->trace_interval > 0 && o->trace_interval < AP_TRACE_INTERVAL_MIN))
		return ap_diag_set(diag, AP_EINVAL, "trace interval %g s must be 0 or at least %g s",
		                   o->trace_interval, AP_TRACE_INTERVAL_MIN);
	if (o->gravity != AP_GRAVITY_INVERSE_SQUARE && o->gravity != AP_GRAVITY_UNIFORM &&
	    o->gravity != AP_GRAVITY_NONE)
		return ap_diag_set(diag, AP_EINVAL, "unknown gravity model");
	if (o->until != AP_UNTIL_IMPACT && o->until != AP_UNTIL_APOGEE)
		return ap_diag_set(diag, AP_EINVAL, "unknown flight extent (until)");
	return AP_OK;
}

const char *ap_flight_end_name(enum ap_end end)
{
	switch (end) {
	case AP_END_IMPACT: return "impact";
	case AP_END_T_MAX: return "t_max";
	case AP_END_T_CAP: return "t_cap";
	case AP_END_ESCAPE: return "escape";
	case AP_END_NO_LIFTOFF: return "no_liftoff";
	case AP_END_APOGEE: return "apogee";
	case AP_END_ORBIT: return "orbit";
	case AP_END_ORBIT_LOW: return "orbit_low";
	}
	return "unknown";
}

const char *ap_gravity_name(enum ap_gravity g)
{
	return g == AP_GRAVITY_UNIFORM ? "uniform" : g == AP_GRAVITY_NONE ? "none" : "inverse-square";
}

const char *ap_method_name(enum ap_method m)
{
	return m == AP_METHOD_RK4 ? "rk4" : m == AP_METHOD_DOPRI5 ? "dopri5" : "euler";
}

int ap_method_parse(const char *name, enum ap_method *m)
{
	if (strcmp(name, "euler") == 0)
		*m = AP_METHOD_EULER;
	else if (strcmp(name, "rk4") == 0)
		*m = AP_METHOD_RK4;
	else if (strcmp(name, "dopri5") == 0)
		*m = AP_METHOD_DOPRI5;
	else
		return -1;
	return 0;
}

void ap_trace_init(struct ap_trace *t)
{
	memset(t, 0, sizeof *t);
}

void ap_trace_free(struct ap_trace *t)
{
	if (!t)
		return;
	free(t->p);
	memset(t, 0, sizeof *t);
}

/* Returns -2 out of memory, -3 at AP_TRACE_MAX_POINTS (RC_NOMEM, RC_TRACE_FULL below). */
static int trace_push(struct ap_trace *t, const struct ap_trace_point *pt)
{
	if (t->n >= AP_TRACE_MAX_POINTS)
		return -3;
	if (t->n == t->cap) {
		size_t cap = t->cap ? 2 * t->cap : 4096;
		struct ap_trace_point *p = realloc(t->p, cap * sizeof *p);

		if (!p)
			return -2;
		t->p = p;
		t->cap = cap;
	}
	t->p[t->n++] = *pt;
	return 0;
}

/* --- the model (phases, the right-hand side) is in flight_model.h ------------------- */

/* --- one step and its dense output ------------------------------------------------------ */

/* The dense output of one accepted step [t0, t1] for h and v. */
struct seg {
	double t0, t1;
	double y0[2], y1[2], f0[2], f1[2];
	double rc[5][2];     /* DOPRI5 continuous-extension coefficients */
	double q0[3], q1[3]; /* Mach, q and |a|/g0 at t0 and t1, when 'has_q' */
	int has_q;
	int kind;            /* an enum ap_method */
	const struct phase *p;
};

/* h and v at 't' in [t0, t1]. */
static inline void seg_eval(const struct seg *s, double t, double *hv)
{
	double dt = s->t1 - s->t0, th = dt > 0 ? (t - s->t0) / dt : 1;
	int c;

	for (c = 0; c < 2; c++) {
		if (s->kind == AP_METHOD_EULER) {
			hv[c] = s->y0[c] + th * (s->y1[c] - s->y0[c]);
		} else if (s->kind == AP_METHOD_RK4) { /* cubic Hermite from values and slopes */
			double t2 = th * th, t3 = t2 * th;

			hv[c] = (2 * t3 - 3 * t2 + 1) * s->y0[c] + (t3 - 2 * t2 + th) * dt * s->f0[c] +
			        (-2 * t3 + 3 * t2) * s->y1[c] + (t3 - t2) * dt * s->f1[c];
		} else { /* Hairer's contd5 */
			double th1 = 1 - th;

			hv[c] = s->rc[0][c] + th * (s->rc[1][c] + th1 * (s->rc[2][c] + th * (s->rc[3][c] + th1 * s->rc[4][c])));
		}
	}
}

/* The Dormand-Prince 5(4) tableau: dopri5.h, shared with ode.c. */

/* The integrators' held table segments (flight_model.h): the drag table's, and the
 * atmosphere's when it can be held ('kind' 1: a linear table, 2: the 1976 standard). */
struct holds {
	struct hold a, c;
	struct hold_us u;
	int kind;
	int pin_a, pin_c;  /* the atmosphere's or the drag table's segment is pinned (holds_pin) */
};

/* Hold the first segments of the tables of 'md' (whose cd_tab is set). */
static void holds_init(struct holds *hs, const struct model *md)
{
	hs->kind = hold_atmos_ok(md->atm) ? 1 : md->atm->kind == AP_ATMOS_US1976 ? 2 : 0;
	if (hs->kind == 1)
		hold_at(&hs->a, &md->atm->t, 0, AP_ATMOS_TEMP, AP_ATMOS_RHO);
	if (hs->kind == 2)
		hold_us_init(&hs->u, md->atm, 0);
	hold_at(&hs->c, md->cd_tab, 0, 0, 0);
	hs->pin_a = hs->pin_c = 0;
}

/* One DOPRI5 attempt from (t, y) with y' = f, integrating the first 'ny' components (a
 * constant); writes y1, f1 (at t + h, FSAL) and the dense coefficients; returns the
 * scaled error norm over h and v. The right-hand side flies the held segments 'hs' (the
 * same numbers as hunting the tables). */
static inline __attribute__((always_inline)) double dopri5_try_n(struct model *md, struct holds *hs,
                                                                 const struct phase *p, double t,
                                                                 const double *y, const double *f, double h,
                                                                 const struct ap_flight_opts *o, double *y1,
                                                                 double *f1, struct aux *x1, struct seg *sg,
                                                                 const int ny, const int simple, const int held)
{
	/* 'held': the kind of hs (0 none, 1 a table, 2 the 1976 standard) as a constant, for
	 * a piece without an exit area; -1: asked here */
	const int kind = held >= 0 ? held : p->exit_area > 0 ? 0 : hs->kind;
	struct hold *ha = kind == 1 ? &hs->a : NULL;
	struct hold_us *hu = kind == 2 ? &hs->u : NULL;
	double k[7][NY], yt[NY], err = 0;
	struct aux xs;
	int s, j, c;

	memcpy(k[0], f, sizeof k[0]);
	for (c = ny; c < NY; c++) /* a component left out is constant (its derivative 0) */
		yt[c] = y[c];
	/* unrolled: the stages' sums become straight-line code with the coefficients as
	 * constants (the loop over s and j cost a third of a step's time) */
#pragma GCC unroll 7
	for (s = 1; s < 7; s++) {
#pragma GCC unroll 5
		for (c = 0; c < ny; c++) {
			double acc = 0;

#pragma GCC unroll 7
			for (j = 0; j < s; j++)
				acc += DP_A[s][j] * k[j][c];
			yt[c] = y[c] + h * acc;
		}
		/* only the last stage's aux is the step's (x1): the others' go to a local the
		 * compiler drops */
		rhs_core(md, ha, hu, &hs->c, p, t + DP_C[s] * h, yt, k[s], s == 6 ? x1 : &xs, NULL, simple);
	}
	memcpy(y1, yt, sizeof yt); /* stage 7 is at the 5th-order solution */
	memcpy(f1, k[6], sizeof k[6]);
	if (simple)
		f1[Y_LP] = f[Y_LP]; /* 0: a simple rhs leaves it alone */
#pragma GCC unroll 2
	for (c = 0; c < 2; c++) {
		double e = 0, sc = o->atol + o->rtol * max2(fabs(y[c]), fabs(y1[c])), d = 0;

#pragma GCC unroll 7
		for (j = 0; j < 7; j++) {
			e += DP_E[j] * k[j][c];
			d += DP_D[j] * k[j][c];
		}
		err += (h * e / sc) * (h * e / sc);
		sg->rc[0][c] = y[c];
		sg->rc[1][c] = y1[c] - y[c];
		sg->rc[2][c] = h * k[0][c] - sg->rc[1][c];
		sg->rc[3][c] = sg->rc[1][c] - h * k[6][c] - sg->rc[2][c];
		sg->rc[4][c] = h * d;
	}
	return sqrt(err / 2);
}

/* dopri5_try_n over every component with an exit area, else without the pressure loss
 * (0 throughout): the stage sums keep the paper's four lanes, which the compiler unrolls;
 * a constant piece in the inverse-square field also with the simple right-hand side. */
static double dopri5_try(struct model *md, struct holds *hs, const struct phase *p, double t, const double *y,
                         const double *f, double h, const struct ap_flight_opts *o, double *y1, double *f1,
                         struct aux *x1, struct seg *sg, int losses)
{
	const int simple = !(p->exit_area > 0) && p->slope == 0 && p->mcurve == 0 && !md->uniform;

	if (!losses && simple) /* h and v alone: the same arithmetic for them, to the bit */
		return hs->kind == 1 ? dopri5_try_n(md, hs, p, t, y, f, h, o, y1, f1, x1, sg, Y_LG, 1, 1)
		       : hs->kind == 2 ? dopri5_try_n(md, hs, p, t, y, f, h, o, y1, f1, x1, sg, Y_LG, 1, 2)
		                       : dopri5_try_n(md, hs, p, t, y, f, h, o, y1, f1, x1, sg, Y_LG, 1, 0);
	if (!losses)
		return dopri5_try_n(md, hs, p, t, y, f, h, o, y1, f1, x1, sg, Y_LG, 0, -1);
	if (p->exit_area > 0)
		return dopri5_try_n(md, hs, p, t, y, f, h, o, y1, f1, x1, sg, NY, 0, -1);
	if (simple)
		return hs->kind == 1 ? dopri5_try_n(md, hs, p, t, y, f, h, o, y1, f1, x1, sg, Y_LP, 1, 1)
		       : hs->kind == 2 ? dopri5_try_n(md, hs, p, t, y, f, h, o, y1, f1, x1, sg, Y_LP, 1, 2)
		                       : dopri5_try_n(md, hs, p, t, y, f, h, o, y1, f1, x1, sg, Y_LP, 1, 0);
	return dopri5_try_n(md, hs, p, t, y, f, h, o, y1, f1, x1, sg, Y_LP, 0, -1);
}

/* Hairer's starting step for DOPRI5 from (t, y, f) in phase 'p'. */
static double dopri5_initial_step(struct model *md, const struct phase *p, double t, const double *y,
                                  const double *f, const struct ap_flight_opts *o)
{
	double d0 = 0, d1 = 0, d2 = 0, h0, h1, yt[NY], ft[NY];
	struct aux x;
	int c;

	for (c = 0; c < 2; c++) {
		double sc = o->atol + o->rtol * fabs(y[c]);

		d0 += (y[c] / sc) * (y[c] / sc);
		d1 += (f[c] / sc) * (f[c] / sc);
	}
	d0 = sqrt(d0 / 2);
	d1 = sqrt(d1 / 2);
	h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
	for (c = 0; c < NY; c++)
		yt[c] = y[c] + h0 * f[c];
	rhs(md, p, t + h0, yt, ft, &x, NULL);
	for (c = 0; c < 2; c++) {
		double sc = o->atol + o->rtol * fabs(y[c]);

		d2 += ((ft[c] - f[c]) / sc) * ((ft[c] - f[c]) / sc);
	}
	d2 = sqrt(d2 / 2) / h0;
	h1 = fmax(d1, d2) <= 1e-15 ? fmax(1e-6, h0 * 1e-3) : ap_pow_m02(fmax(d1, d2) / 0.01); /* (0.01 / d)^(1/5) */
	/* from rest (y = 0) h0 is a guess of 1e-6 s and 100 h0 would cap the start at 1e-4 s,
	 * five steps of growth short of what the error allows: take h1 then */
	return d0 < 1e-5 ? h1 : fmin(100 * h0, h1);
}

/* --- events and extrema on the dense output -------------------------------------------- */

enum { X_MACH, X_Q, X_ACCEL, NX };
enum { SIDE_UP, SIDE_DOWN };

/* The running maximum of one quantity on the current side of the flight (ascent or
 * descent), sampled at step ends and refined between. */
struct tracker {
	double best, t_best, h_best;
	double last;              /* the previous sample */
	int n;                    /* samples in this phase (0, 1, 2+) */
};

/* A side's maximum of one quantity: its value, time and altitude. */
struct extreme {
	double best, t, h;
};

struct drive {
	struct model md;
	struct holds hs;          /* dopri5's held table segments */
	const struct phase *ph;
	size_t n;                 /* stages */
	const struct ap_vehicle *v;
	double m_ign[AP_MAX_STAGES]; /* kg, the vehicle's mass at each stage's ignition */
	double peak[AP_MAX_STAGES];  /* N, each stage's peak vacuum thrust */
	int clamped_now;          /* the burning stage's net thrust is clamped at 0 */
	int neg_since_ignition;   /* ... and has not been positive since its ignition */
	const struct ap_flight_opts *o;
	struct ap_flight_result *r;
	struct ap_trace *trace;
	double trace_dt, trace_next;
	unsigned long long trace_k;
	struct seg sg[2];         /* the previous and the current step */
	int cur;                  /* index of the current step in sg */
	struct tracker tr[NX];    /* the current side's running maxima */
	struct extreme res[2][NX]; /* each side's maxima, merged in when the side changes */
	int side;                 /* SIDE_UP until the vertical velocity turns down */
	int descended;            /* the side has been SIDE_DOWN */
	size_t ia_end, ic_end;    /* the table hints at the end of the last step */
	double t_stop;            /* s, the flight's stop time */
	double h_max, t_h_max;    /* the highest altitude so far */
	double apogee, t_apogee;  /* the highest altitude at the last apogee; NAN before one */
	int karman;               /* 0 below 100 km so far, 1 above, 2 came back below */
	int airborne;
	int knots;                /* steps end on the table knots that matter (rk4, dopri5) */
	int full;                 /* the whole flight: the maxima of Mach, q and acceleration,
	                             the loss integrals, the descent; 0 with AP_UNTIL_APOGEE,
	                             which integrates h and v alone and stops at the apogee */
	int first_step;           /* dopri5: the step size comes from dopri5_initial_step (at an
	                             ignition or burnout at least half the last step) and no step
	                             of the piece is done yet: it may grow beyond 10x (also when a
	                             cut takes that step again; run_phase clears it) */
	double skip_h, skip_m;    /* the altitude (m) and Mach knot the last step landed on, which
	                             the next step starts at and does not cut at again; NAN: none */
	unsigned long long budget;  /* the step budget (opts->max_steps or the default) */
	unsigned long long poll_at; /* the step count at which to look at the cancel flag and
	                               the budget next */
	struct ap_validity *ledger; /* the model-validity ledger to fill; NULL: none (and Euler's
	                               fast loop) */
	struct ap_validity_limits lim; /* the tables' limits, with a ledger */
	double t_ign, h_ign;      /* the burning stage's ignition: time (s) and altitude (m) */
};

/* The flight's return codes below 0 (run_phase, run_phase_euler). */
enum { RC_NONFINITE = -1, RC_NOMEM = -2, RC_TRACE_FULL = -3, RC_BUDGET = -4, RC_CANCEL = -5, RC_IGNITION = -6 };

/* Steps between looks at the cancel flag: some 4096 x 20 ns of Euler, far below the
 * 100 ms a cancel may take, and rare enough to cost nothing measurable per step. */
#define POLL_STEPS 4096

/* At 'steps' steps: RC_CANCEL if the cancel flag is set, RC_BUDGET if the budget is
 * spent, else 0 with the next poll_at set. Kept out of line: the loops only compare. */
static __attribute__((noinline)) int poll(struct drive *d, unsigned long long steps)
{
	if (d->o->cancel && *d->o->cancel)
		return RC_CANCEL;
	if (steps >= d->budget)
		return RC_BUDGET;
	d->poll_at = steps + POLL_STEPS < d->budget ? steps + POLL_STEPS : d->budget;
	return 0;
}

/* Quantity 'which' at (t, hv) in phase 'p'; its altitude in '*h'. */
static double quantity(struct drive *d, int which, const struct phase *p, double t, const double *hv, double *h)
{
	double mach, q, f[NY], y[NY] = { hv[0], hv[1], 0, 0 };
	struct aux x;

	*h = hv[0];
	if (which == X_ACCEL) {
		rhs(&d->md, p, t, y, f, &x, NULL);
		return fabs(x.a) / AP_G0;
	}
	mach_q(&d->md, hv[0], hv[1], &mach, &q);
	return which == X_Q ? q : mach;
}

/* The quantity at 't' on step 's', or (NULL) on whichever of the last two steps holds it. */
static double quantity_on(struct drive *d, int which, const struct seg *s, double t, double *h)
{
	double hv[2];

	if (!s)
		s = t <= d->sg[d->cur ^ 1].t1 ? &d->sg[d->cur ^ 1] : &d->sg[d->cur];
	seg_eval(s, t, hv);
	return quantity(d, which, s->p, t, hv, h);
}

/* All three quantities at 't' on step 's' (one right-hand-side evaluation) into 'q'; the
 * altitude into '*h'. */
static void seg_values(struct drive *d, const struct seg *s, double t, double *q, double *h)
{
	double hv[2], f[NY], y[NY];
	struct aux x;

	seg_eval(s, t, hv);
	y[Y_H] = hv[0], y[Y_V] = hv[1], y[Y_LG] = y[Y_LD] = y[Y_LP] = 0;
	rhs(&d->md, s->p, t, y, f, &x, NULL);
	q[X_MACH] = x.mach;
	q[X_Q] = x.q;
	q[X_ACCEL] = fabs(x.a) / AP_G0;
	*h = hv[0];
}

/* Golden-section search for the maximum of a quantity over [a, b] on step 's' (NULL: the
 * last two steps). Rare: kept out of line so the step loop stays small. */
static __attribute__((noinline)) void refine_max(struct drive *d, int which, const struct seg *s, double a,
                                                 double b)
{
	const double g = 0.6180339887498949;
	double x1 = b - g * (b - a), x2 = a + g * (b - a), h1, h2, f1, f2;
	struct tracker *tr = &d->tr[which];
	int i;

	f1 = quantity_on(d, which, s, x1, &h1);
	f2 = quantity_on(d, which, s, x2, &h2);
	for (i = 0; i < 60 && b - a > 1e-10 * fmax(1.0, fabs(b)); i++) {
		if (f1 < f2) {
			a = x1, x1 = x2, f1 = f2, h1 = h2;
			x2 = a + g * (b - a);
			f2 = quantity_on(d, which, s, x2, &h2);
		} else {
			b = x2, x2 = x1, f2 = f1, h2 = h1;
			x1 = b - g * (b - a);
			f1 = quantity_on(d, which, s, x1, &h1);
		}
	}
	if (fmax(f1, f2) > tr->best) {
		tr->best = fmax(f1, f2);
		tr->t_best = f1 > f2 ? x1 : x2;
		tr->h_best = fmax(f1 > f2 ? h1 : h2, 0.0); /* the impact step's dense output dips below 0 */
	}
}

/* A candidate value 'v' of quantity 'which' at (t, h), inside a step. */
static inline void candidate(struct drive *d, int which, double t, double v, double h)
{
	struct tracker *tr = &d->tr[which];

	if (v > tr->best)
		tr->best = v, tr->t_best = t, tr->h_best = fmax(h, 0.0);
}

/* A new sample 'v' at the end 't' of the step just taken (altitude 'h'). A previous sample
 * above 'v' that was near the best so far brackets a maximum over the last two steps
 * (the previous step's start to 't'): search it there. */
static inline void sample(struct drive *d, int which, double t, double v, double h)
{
	struct tracker *tr = &d->tr[which];

	if (tr->n >= 2 && tr->last > v && tr->last > 0.999 * tr->best)
		refine_max(d, which, NULL, d->sg[d->cur ^ 1].t0, t);
	if (v > tr->best) {
		tr->best = v;
		tr->t_best = t;
		tr->h_best = h;
	}
	tr->last = v;
	tr->n++;
}

/* Samples at (t, y) with aux 'x'; 'fresh' starts a new phase (no bracket across it). */
static inline void sample_all(struct drive *d, double t, const double *y, const struct aux *x, int fresh)
{
	int k;

	if (fresh)
		for (k = 0; k < NX; k++)
			d->tr[k].n = 0;
	sample(d, X_MACH, t, x->mach, y[Y_H]);
	sample(d, X_Q, t, x->q, y[Y_H]);
	sample(d, X_ACCEL, t, fabs(x->a) * (1.0 / AP_G0), y[Y_H]);
}

/* Merge the current side's running maxima into its results. */
static void side_flush(struct drive *d)
{
	int k;

	for (k = 0; k < NX; k++)
		if (d->tr[k].best > d->res[d->side][k].best)
			d->res[d->side][k] = (struct extreme){ d->tr[k].best, d->tr[k].t_best, d->tr[k].h_best };
}

/* The vertical velocity changed sign: keep the old side's maxima, start the new side's. */
static void side_switch(struct drive *d, int side)
{
	int k;

	side_flush(d);
	d->side = side;
	if (side == SIDE_DOWN)
		d->descended = 1;
	for (k = 0; k < NX; k++)
		d->tr[k] = (struct tracker){ -INFINITY, NAN, NAN, 0, 0 };
}

/* A function of time on one step's dense output, for root_in. */
/* The temperature (K) at altitude 'h' and its slope with altitude (K/m; 0 at and below a
 * segment's knot, as ap_atmos_eval's dx) from the integrators' held atmosphere segment
 * 'hs', if it holds 'h' (1; the same numbers as ap_atmos_eval there); else 0. */
static inline int held_temp(const struct holds *hs, double h, double *temp, double *st)
{
	if (hs->kind == 1 && h >= hs->a.lo && h < hs->a.hi) {
		*temp = hs->a.c[0] + hs->a.s[0] * (h > hs->a.x0 ? h - hs->a.x0 : 0.0);
		*st = h > hs->a.x0 ? hs->a.s[0] : 0;
		return 1;
	}
	if (hs->kind == 2 && h >= hs->u.lo && h < hs->u.hi) {
		*temp = hs->u.k->t + hs->u.k->st * (h > hs->u.xc ? h - hs->u.x0 : 0.0);
		*st = h > hs->u.xc ? hs->u.k->st : 0;
		return 1;
	}
	return 0;
}

typedef double (*seg_fn)(struct drive *d, const struct seg *s, double t);

static double fn_h(struct drive *d, const struct seg *s, double t)
{
	double hv[2];

	(void)d;
	seg_eval(s, t, hv);
	return hv[0];
}

static double fn_mach(struct drive *d, const struct seg *s, double t)
{
	double hv[2], mach, q, temp, st;

	seg_eval(s, t, hv);
	if (held_temp(&d->hs, hv[0], &temp, &st)) /* mach_q's number without its search */
		return model_mach(fabs(hv[1]), temp);
	mach_q(&d->md, hv[0], hv[1], &mach, &q);
	return mach;
}

/* Root of fn - 'level' in [a, b] from its values 'fa', 'fb' there (of opposite signs);
 * regula falsi with the Illinois modification. */
static double root_in(struct drive *d, const struct seg *s, seg_fn fn, double level, double a, double fa, double b,
                      double fb)
{
	int i, side = 0;

	fa -= level, fb -= level;
	if (fa == 0 || fb == 0)
		return fa == 0 ? a : b;
	for (i = 0; i < 100 && b - a > 1e-13 * fmax(1.0, fabs(b)); i++) {
		double t = (a * fb - b * fa) / (fb - fa), ft;

		if (!(t > a && t < b))
			t = 0.5 * (a + b);
		ft = fn(d, s, t) - level;
		if (ft == 0)
			return t;
		if ((ft < 0) == (fa < 0)) {
			a = t, fa = ft;
			if (side == -1)
				fb /= 2;
			side = -1;
		} else {
			b = t, fb = ft;
			if (side == 1)
				fa /= 2;
			side = 1;
		}
	}
	return fabs(fa) < fabs(fb) ? a : b;
}

static double fn_v(struct drive *d, const struct seg *s, double t)
{
	double hv[2];

	(void)d;
	seg_eval(s, t, hv);
	return hv[1];
}

/* Root of component 'c' (0: h, 1: v) of the dense output minus 'level' in [s->t0, s->t1],
 * where it changes sign. */
static double seg_root(struct drive *d, const struct seg *s, int c, double level)
{
	return root_in(d, s, c ? fn_v : fn_h, level, s->t0, s->y0[c], s->t1, s->y1[c]);
}

/* A point of a step's scan: its time, altitude and the three quantities. */
struct scan_pt {
	double t, h, q[NX];
};

#define SCAN_MAX 96

/* Add the point at 't' on 's' to p[0..*n), kept in time order. */
static void scan_add(struct drive *d, const struct seg *s, struct scan_pt *p, size_t *n, double t)
{
	size_t i = *n;

	if (*n >= SCAN_MAX)
		return;
	while (i > 0 && p[i - 1].t > t) {
		p[i] = p[i - 1];
		i--;
	}
	p[i].t = t;
	if (s->has_q && (t == s->t0 || t == s->t1)) { /* the integrator's own values */
		memcpy(p[i].q, t == s->t0 ? s->q0 : s->q1, sizeof p[i].q);
		p[i].h = t == s->t0 ? s->y0[0] : s->y1[0];
	} else {
		seg_values(d, s, t, p[i].q, &p[i].h);
	}
	(*n)++;
}

/* Does the quantity rise at 'a' and fall at 'b' (values 'qa', 'qb'; 'qm' at the middle),
 * so a maximum lies inside? From probes 'ql', 'qr' just inside each end when given (the
 * slopes' signs, exact for one hump), else from the parabola through the three values. */
static int hump(double qa, double qm, double qb, const double *ql, const double *qr)
{
	double c = qa - 2 * qm + qb, th;

	if (ql)
		return *ql > qa && *qr > qb;
	if (qm > qa && qm > qb)
		return 1;
	if (!(c < 0))
		return 0;
	th = (3 * qa - 4 * qm + qb) / (4 * c); /* the vertex, as a fraction of [a, b] */
	return th > 0 && th < 1;
}

/* Every maximum of the three quantities strictly inside [a, b] on step 's', where the
 * vertical velocity keeps one sign (so the altitude is monotone). Step ends alone miss
 * two kinds: a kink where the altitude crosses an atmosphere knot (Mach, q and drag
 * follow the table's slopes) or the Mach number crosses a drag-table knot (Cd's slope
 * changes the acceleration), and a hump inside a long step. So the knot crossings are
 * located and taken as candidates themselves; they split [a, b] into smooth pieces, and a
 * piece whose quantity rises at its start and falls at its end holds a maximum, refined
 * by golden section. Mach and q (cheap, from the state) are probed just inside each end;
 * the acceleration (a right-hand side each) from the piece's middle and the parabola
 * through its three values. A piece with two humps is not searched: the step control
 * keeps a piece far shorter than the flight's features. Costs one right-hand-side
 * evaluation per piece and one per knot crossed. */
static __attribute__((noinline)) void scan_interval(struct drive *d, const struct seg *s, double a, double b)
{
	const struct ap_table *at = d->md.atm->kind == AP_ATMOS_US1976 ? &d->md.atm->upper : &d->md.atm->t;
	const struct ap_table *cd = &d->md.cd;
	struct scan_pt p[SCAN_MAX];
	size_t n = 0, na, i, k;

	if (!(b - a > 1e-12 * fmax(1.0, fabs(b))))
		return;
	scan_add(d, s, p, &n, a);
	scan_add(d, s, p, &n, b);
	for (k = 0; k < at->n; k++) /* atmosphere knots: the altitude is monotone on [a, b] */
		if ((at->x[k] - p[0].h) * (at->x[k] - p[n - 1].h) < 0)
			scan_add(d, s, p, &n, root_in(d, s, fn_h, at->x[k], a, p[0].h, b, p[n - 1].h));
	if (d->md.half_area > 0) { /* drag-table knots, between points in Mach order */
		for (na = n, i = 0; i + 1 < na; i++) {
			struct scan_pt l = p[i], r = p[i + 1]; /* copies: scan_add moves p */

			for (k = 0; k < cd->n; k++)
				if ((cd->x[k] - l.q[X_MACH]) * (cd->x[k] - r.q[X_MACH]) < 0)
					scan_add(d, s, p, &n, root_in(d, s, fn_mach, cd->x[k], l.t, l.q[X_MACH], r.t, r.q[X_MACH]));
		}
	}
	for (i = 1; i + 1 < n; i++)
		for (k = 0; k < NX; k++)
			candidate(d, (int)k, p[i].t, p[i].q[k], p[i].h);
	for (i = 0; i + 1 < n; i++) {
		double w = p[i + 1].t - p[i].t, qm[NX], ql[2], qr[2], hv[2], h;

		if (!(w > 1e-12 * fmax(1.0, fabs(p[i].t))))
			continue;
		seg_values(d, s, p[i].t + 0.5 * w, qm, &h);
		seg_eval(s, p[i].t + 1e-3 * w, hv);
		mach_q(&d->md, hv[0], hv[1], &ql[X_MACH], &ql[X_Q]);
		seg_eval(s, p[i + 1].t - 1e-3 * w, hv);
		mach_q(&d->md, hv[0], hv[1], &qr[X_MACH], &qr[X_Q]);
		for (k = 0; k < NX; k++)
			if (hump(p[i].q[k], qm[k], p[i + 1].q[k], k == X_ACCEL ? NULL : &ql[k], k == X_ACCEL ? NULL : &qr[k]))
				refine_max(d, (int)k, s, p[i].t, p[i + 1].t);
	}
}

static int trace_at(struct drive *d, const struct seg *s, double t, size_t stage)
{
	struct ap_trace_point pt;
	double hv[2], y[NY], f[NY];
	struct aux x;
	struct forces fo;
	unsigned long long evals = d->md.evals;

	seg_eval(s, t, hv);
	y[Y_H] = hv[0], y[Y_V] = hv[1], y[Y_LG] = y[Y_LD] = y[Y_LP] = 0;
	rhs(&d->md, s->p, t, y, f, &x, &fo);
	d->md.evals = evals; /* the trace is output, not integration */
	pt = (struct ap_trace_point){ t, hv[0], hv[1], x.a / AP_G0, x.mach, x.m, fo.thrust, fo.drag, x.q, fo.rho, fo.cd,
	                              stage < d->n ? (int)stage + 1 : 0, fabs(hv[1]), fabs(hv[1]), 0, 0, 0,
	                              hv[1] < 0 ? -90 : 90, 0 };
	return trace_push(d->trace, &pt);
}

/* The vertical velocity changes sign at 't' in step 's' (found by the caller): at an
 * apogee, the highest altitude so far is the apogee; the point itself is a candidate of
 * both sides. */
static void turn(struct drive *d, const struct seg *s, double t)
{
	double q[NX], h;
	int k;

	seg_values(d, s, t, q, &h);
	if (d->side == SIDE_UP) {
		if (h > d->h_max)
			d->h_max = h, d->t_h_max = t;
		d->apogee = d->h_max, d->t_apogee = d->t_h_max;
	}
	for (k = 0; k < NX; k++)
		candidate(d, k, t, q[k], h);
	side_switch(d, d->side == SIDE_UP ? SIDE_DOWN : SIDE_UP);
	for (k = 0; k < NX; k++)
		candidate(d, k, t, q[k], h);
}

/* Step 's' reaches the ground: the impact, after the maxima inside [a, impact]; the last
 * samples are at the ground. */
static void land(struct drive *d, const struct seg *s, double a)
{
	double t = seg_root(d, s, 0, 0), h, hv[2];
	int k;

	scan_interval(d, s, a, t);
	seg_eval(s, t, hv);
	hv[0] = 0; /* the root is the ground, to the locator's tolerance */
	for (k = 0; k < NX; k++)
		sample(d, k, t, quantity(d, k, s->p, t, hv, &h), h);
	d->r->end = AP_END_IMPACT;
	d->r->t_impact = t;
	d->r->v_impact = fabs(hv[1]);
	d->r->t_end = t;
}

/* The events of the step just taken, d->sg[d->cur]. Every method's steps are scanned for
 * maxima inside them where they may hide: every DOPRI5 step (long), and a fixed step that
 * crosses a table knot, turns, lands or ends the phase or the flight (short steps between
 * are covered by the samples' brackets). Returns 1 when the flight ends. */
static inline __attribute__((always_inline)) int step_events_at(struct drive *d, const double *y1,
                                                                 const struct aux *x1)
{
	const struct seg *s = &d->sg[d->cur];
	const size_t ia = d->md.ia, ic = d->md.ic; /* the hints at the step's end */
	int scan = s->kind == AP_METHOD_DOPRI5 || (ia != d->ia_end && ap_atmos_kinked(d->md.atm, ia, d->ia_end)) ||
	           ic != d->ic_end ||
	           s->t1 >= fmin(s->p->t_end, d->t_stop);
	double a = s->t0;
	int ended = 0;

	if (d->karman == 0 && s->y1[0] >= AP_KARMAN) {
		d->karman = 1;
		d->r->t_karman_up = seg_root(d, s, 0, AP_KARMAN);
	} else if (d->karman == 1 && s->y1[0] < AP_KARMAN) {
		d->karman = 2;
		d->r->t_karman_down = seg_root(d, s, 0, AP_KARMAN);
	}
	if (d->side == SIDE_UP ? s->y0[1] > 0 && s->y1[1] <= 0 : s->y1[1] > 0) { /* apogee, or climbing again */
		double t = seg_root(d, s, 1, 0);

		if (!d->full) { /* AP_UNTIL_APOGEE: the apogee ends the flight */
			double hv[2];

			seg_eval(s, t, hv);
			if (hv[0] > d->h_max)
				d->h_max = hv[0], d->t_h_max = t;
			d->apogee = d->h_max, d->t_apogee = d->t_h_max;
			d->r->end = AP_END_APOGEE;
			d->r->t_end = t;
			d->md.ia = d->ia_end = ia, d->md.ic = d->ic_end = ic;
			return 1;
		}
		scan_interval(d, s, a, t); /* turn() takes the root's altitude as the apogee */
		turn(d, s, t);
		a = t;
	}
	if (s->y1[0] > d->h_max) /* still climbing when the flight ends */
		d->h_max = s->y1[0], d->t_h_max = s->t1;
	if (!d->airborne && s->y1[0] > 0)
		d->airborne = 1, d->md.on_pad = 0;
	if (d->airborne && s->y1[0] <= 0) {
		land(d, s, a);
		ended = 1;
	} else if (d->full) {
		if (scan)
			scan_interval(d, s, a, s->t1);
		sample_all(d, s->t1, y1, x1, 0);
	}
	d->md.ia = d->ia_end = ia; /* the searches moved the hints: back to the step's end */
	d->md.ic = d->ic_end = ic;
	return ended;
}

/* step_events out of line, for the Euler loop's rare work (inlined there, it cost the
 * loop's registers); run_phase's every step takes it inlined. */
static __attribute__((noinline)) int step_events(struct drive *d, const double *y1, const struct aux *x1)
{
	return step_events_at(d, y1, x1);
}

/* --- table knots as step boundaries ---------------------------------------------------- */

/* The index of the first of the 'n' increasing knots 'x' strictly between 'a' and 'b',
 * going from 'a' towards 'b', other than 'skip'; 'n' if there is none. The search starts
 * at 'from' (a table hint near 'a'; any index works, a near one is quick: the index of
 * the knot 'a' itself, so the next knot from one found costs a step or two). */
static inline size_t first_knot_from(const double *x, size_t n, size_t from, double a, double b, double skip)
{
	size_t k;

	if (from >= n)
		from = 0;
	if (b > a) {
		while (from > 0 && x[from] > a) /* the hint may lie ahead of 'a' */
			from--;
		for (k = from; k < n && x[k] < b; k++)
			if (x[k] > a && x[k] != skip)
				return k;
	} else {
		while (from + 1 < n && x[from] < a)
			from++;
		for (k = from + 1; k-- > 0 && x[k] > b;)
			if (x[k] < a && x[k] != skip)
				return k;
	}
	return n;
}

/* The temperature (K) and its slope with altitude (K/m) at altitude 'h' (table hint 'ia'
 * copied). */
static void temp_slope(const struct ap_atmos *atm, double h, size_t ia, double *temp, double *st)
{
	double rho;

	ap_atmos_eval(atm, h, &ia, &rho, temp);
	if (atm->kind == AP_ATMOS_US1976)
		*st = ia + 1 < atm->nknot && h > atm->kx[ia] ? atm->knot[ia].st : 0;
	else
		*st = ia + 1 < atm->t.n && h > atm->t.x[ia] ? atm->t.slope[AP_ATMOS_TEMP][ia] : 0;
}

/* temp_slope at 'h' from the integrators' held atmosphere segment when it holds 'h'
 * (held_temp: the same numbers, without ap_atmos_eval's search), else by it. */
static inline __attribute__((always_inline)) void temp_slope_held(const struct drive *d, double h, double *temp,
                                                                  double *st)
{
	if (!held_temp(&d->hs, h, temp, st))
		temp_slope(d->md.atm, h, d->md.ia, temp, st);
}

/* A kink left inside a step may cost at most this share of the step's velocity tolerance
 * (atol + rtol |v|); a larger one is a step boundary. */
#define KINK_SHARE 0.1

/* The size of the kink a table knot puts in the right-hand side: the jump J (m/s^3) in
 * the rate of the acceleration where the trajectory crosses it, from the state (y, f, x;
 * the temperature 'temp' there and its slope with altitude 'st', for a Mach knot):
 * at a drag-table Mach knot i, D/m |dS| / Cd |dM/dt| (dS the jump in dCd/dM there); at
 * an atmosphere knot, |v| times the jumps in the density's and the temperature's
 * logarithmic slopes, through drag (density, and Mach in Cd) and back-pressure (the
 * pressure); at the 1976 standard's band edges (where only the temperature's gradient
 * jumps) a bound. What the state gives every knot is taken once (kink_at), each knot's
 * own jumps then (kink_jerk_mach, kink_jerk_atm): the same numbers as one expression. */
struct kink_at {
	double drag, back, v, mach; /* |Ld'|, |Lp'|, |v|, Mach */
	double rate;                /* Mach knots: |v'| / |v| + |T' v| / (2 T), dM/dt over M */
	double sm;                  /* atmosphere knots: |dCd/dM| / Cd M / 2 in the drag table's segment */
};

/* kink_at's state part (its 'rate' for Mach knots: kink_at_rate). */
static inline void kink_at_init(struct kink_at *ka, const struct drive *d, const double *y, const double *f,
                                const struct aux *x)
{
	const struct ap_table *cd = &d->md.cd;

	ka->drag = fabs(f[Y_LD]), ka->back = fabs(f[Y_LP]), ka->v = fabs(y[Y_V]), ka->mach = x->mach;
	ka->sm = fabs(cd->slope[0][d->md.ic]) / max2(cd->y[0][d->md.ic], 1e-9) * x->mach * 0.5;
}

/* dM/dt = d(|v| / c)/dt over M: the speed's and the sound speed's (temperature's) change,
 * at the temperature 'temp' and its slope 'st'. */
static inline double kink_at_rate(const double *y, const double *f, double temp, double st)
{
	return fabs(f[Y_V]) / max2(fabs(y[Y_V]), 1e-9) + 0.5 * fabs(st * y[Y_V]) / temp;
}

/* The jerk of drag-table Mach knot i (of the whole table). */
static inline double kink_jerk_mach(const struct ap_table *cd, size_t i, const struct kink_at *ka)
{
	double ds = fabs(cd->slope[0][i] - cd->slope[0][i - 1]) / max2(cd->y[0][i], 1e-9);

	return ka->drag * ds * ka->mach * ka->rate;
}

/* The jerk of atmosphere knot i (of the 1976 standard's band edges, 'upper', for it). */
static inline double kink_jerk_atm(const struct ap_atmos *atm, size_t i, const struct kink_at *ka)
{
	const struct ap_table *t = &atm->t;
	double dr, dt_;

	if (atm->kind == AP_ATMOS_US1976) /* band edges: T' jumps by a few K/km, 1e-5 /m of T; bound it by 1e-3 /m */
		return ka->v * (ka->drag + ka->back) * 1e-3;
	if (i == 0 || i >= t->n)
		return INFINITY;
	dr = atm->log_density ? fabs(t->slope[AP_ATMOS_LNRHO][i] - t->slope[AP_ATMOS_LNRHO][i - 1])
	                      : fabs(t->slope[AP_ATMOS_RHO][i] - t->slope[AP_ATMOS_RHO][i - 1]) /
	                            max2(t->y[AP_ATMOS_RHO][i], 1e-300);
	dt_ = fabs(t->slope[AP_ATMOS_TEMP][i] - t->slope[AP_ATMOS_TEMP][i - 1]) / t->y[AP_ATMOS_TEMP][i];
	return ka->v * (ka->drag * (dr + ka->sm * dt_) + ka->back * (dr + dt_));
}

/* The velocity error (m/s) of DOPRI5 across a kink of jerk J inside a step of 'w' at a
 * distance 'delta' from its nearer end: at most 0.0225 J w^2, falling to about 0.13 J w
 * delta near an end (the 5th-order quadrature applied to J (t - t*)_+; its embedded
 * estimate sees only a twelfth of it, so the step control alone does not catch it). */
static double kink_error(double jerk, double w, double delta)
{
	return jerk * min2(0.0225 * w * w, 0.13 * w * delta);
}

/* The tolerances a kink is sized against: DOPRI5's own; RK4's fixed steps, which have
 * none, land on every kink that is not far below rounding (rtol 1e-12, atol 1e-9). */
static inline void kink_tolerances(const struct ap_flight_opts *o, double *rtol, double *atol)
{
	*rtol = o->method == AP_METHOD_DOPRI5 ? o->rtol : 1e-12;
	*atol = o->method == AP_METHOD_DOPRI5 ? o->atol : 1e-9;
}

/* Can no kink of drag or back-pressure matter in a step of 'w' at speed 'v', their
 * rates 'f' (f[Y_LD], f[Y_LP])? When together they change the speed by less than its
 * tolerance: a kink in them cannot cost more. knot_ahead's test at the step's start,
 * knot_cut's at its end with more drag. */
static inline int kinks_negligible(const double *f, double w, double v, double rtol, double atol)
{
	return (fabs(f[Y_LD]) + fabs(f[Y_LP])) * w < atol + rtol * fabs(v);
}

/* The first crossing of a knot of 'x' ('n' increasing knots) by 'fn' on step 's', from
 * 'fa' at its start to 'fb' at its end, that matters: whose kink left inside the step
 * would cost more than 'tol' of velocity, 'rate' times its distance from the nearer end
 * of the step (a kink at a distance delta from an end costs DOPRI5 about 0.1 delta w
 * times the jump in the acceleration's rate; RK4 like it). NAN if none. */
static inline __attribute__((always_inline)) double first_cut(struct drive *d, const struct seg *s, seg_fn fn,
                                                              const double *x, size_t n, size_t off, size_t from,
                                                              const int mach, double fa, double fb, const double *y,
                                                              const double *f, const struct aux *xs, double tol,
                                                              double skip0, double skip1, double *knot,
                                                              double *kjerk)
{
	const double w = s->t1 - s->t0;
	double k = fa, t, jerk;
	struct kink_at ka;
	size_t ki = from;
	int i;

	kink_at_init(&ka, d, y, f, xs);
	if (mach) {
		double temp, st;

		temp_slope_held(d, y[Y_H], &temp, &st);
		ka.rate = kink_at_rate(y, f, temp, st);
	}
	for (i = 0; i < 4 && (ki = first_knot_from(x, n, ki, k, fb, NAN)) < n; i++) {
		k = x[ki];
		jerk = mach ? kink_jerk_mach(&d->md.cd, ki + off, &ka) : kink_jerk_atm(d->md.atm, ki + off, &ka);
		if (!(kink_error(jerk, w, 0.5 * w) > tol))
			continue; /* too small a kink to matter anywhere in the step */
		if ((k == skip0 && kink_error(jerk, w, 2 * w * fabs((k - fa) / (fb - fa))) <= tol) ||
		    (k == skip1 && kink_error(jerk, w, 2 * w * fabs((fb - k) / (fb - fa))) <= tol))
			continue; /* the knot the step started on or was cut to end on, crossed (by the
			             linear estimate, with a margin) too near that end to matter */
		t = root_in(d, s, fn, k, s->t0, fa, s->t1, fb);
		if (kink_error(jerk, w, min2(t - s->t0, s->t1 - t)) > tol) {
			*knot = k, *kjerk = jerk;
			return t;
		}
	}
	return NAN;
}

/* Where the step just taken, d->sg[d->cur] (from the state with derivatives 'f0' and aux
 * 'x0' to the one with 'f1', 'x1'), first crosses a knot where the right-hand side's slope
 * jumps: an atmosphere knot (the 1976 standard's band edges only, ap_atmos_kinked) or a
 * drag-table Mach knot, located on the step's dense output. A kink inside a step costs
 * DOPRI5 accuracy its error estimate does not see, and RK4 its order; a step that ends
 * on it costs neither. A knot is left inside the step where the kink costs less than
 * KINK_SHARE of the velocity's tolerance (dopri5's; for rk4 a 1e-12 relative one), its
 * cost from kink_jerk_atm or kink_jerk_mach at the end of the step with more drag and the crossing's distance
 * from the step's nearer end (kink_error): so knots where drag is negligible are
 * skipped without a search, and a crossing a hair from an end (a landing on the knot,
 * 'end_h' or 'end_m', or the knot the step started on) is not cut again. Returns NAN when there is nothing to
 * cut at; else the crossing's time, the knot in '*knot', whether it is a Mach knot in
 * '*mach' and its kink's jerk in '*kjerk'. The table hints are left at the step's end. */
static __attribute__((noinline)) double knot_cut(struct drive *d, const double *f0, const double *f1,
                                                 const struct aux *x0, const struct aux *x1, double end_h,
                                                 double end_m, double *knot, int *mach, double *kjerk)
{
	const struct seg *s = &d->sg[d->cur];
	const struct ap_atmos *atm = d->md.atm;
	const struct ap_table *at = atm->kind == AP_ATMOS_US1976 ? &atm->upper : &atm->t;
	const size_t ia = d->md.ia, ic = d->md.ic;
	double rtol, atol, tol;
	/* the kinks are sized from the end of the step with more drag and back-pressure */
	const int late = fabs(f1[Y_LD]) + fabs(f1[Y_LP]) > fabs(f0[Y_LD]) + fabs(f0[Y_LP]);
	const double ys[2] = { late ? s->y1[0] : s->y0[0], late ? s->y1[1] : s->y0[1] }, *fs = late ? f1 : f0;
	const struct aux *xs = late ? x1 : x0;
	double tk = NAN, kh = NAN, km = NAN, jh = 0, jm = 0;

	kink_tolerances(d->o, &rtol, &atol);
	tol = KINK_SHARE * (atol + rtol * max2(fabs(s->y0[1]), fabs(s->y1[1])));
	*mach = 0;
	if (kinks_negligible(fs, s->t1 - s->t0, max2(fabs(s->y0[1]), fabs(s->y1[1])), rtol, atol))
		return NAN; /* a knot knot_ahead passed over for this is cut here only if the drag
		               grew past the tolerance */
	if (ia != d->ia_end && ap_atmos_kinked(atm, ia, d->ia_end))
		tk = first_cut(d, s, fn_h, at->x, at->n, 0, atm->kind == AP_ATMOS_US1976 ? 0 : d->ia_end, 0, s->y0[0], s->y1[0], ys, fs, xs, tol, d->skip_h, end_h, &kh, &jh);
	if (ic != d->ic_end && d->md.half_area > 0) {
		double tm = first_cut(d, s, fn_mach, d->md.cd.x + 1, d->md.cd.n - 1, 1, d->ic_end ? d->ic_end - 1 : 0, 1,
		                      x0->mach, x1->mach, ys, fs, xs, tol, d->skip_m, end_m, &km, &jm);

		if (!isnan(tm) && (isnan(tk) || tm < tk))
			tk = tm, *mach = 1;
	}
	d->md.ia = ia, d->md.ic = ic;
	if (isnan(tk))
		return NAN;
	*knot = *mach ? km : kh;
	*kjerk = *mach ? jm : jh;
	return tk;
}

/* The smallest root above 0 of c2 x^2 + c1 x + c0; INFINITY if there is none. */
static inline double first_root(double c2, double c1, double c0)
{
	double disc, q, r1, r2, best = INFINITY;

	if (c2 == 0)
		return c1 != 0 && -c0 / c1 > 0 ? -c0 / c1 : INFINITY;
	disc = c1 * c1 - 4 * c2 * c0;
	if (disc < 0)
		return INFINITY;
	q = -0.5 * (c1 + copysign(sqrt(disc), c1));
	r1 = q / c2;
	r2 = q != 0 ? c0 / q : r1;
	if (r1 > 0)
		best = r1;
	if (r2 > 0 && r2 < best)
		best = r2;
	return best;
}

/* When a step of 'w' from (t, y) with y' = f would first cross a knot that matters (as in
 * knot_cut), predicted from the state's Taylor polynomial: h + v tau + a tau^2 / 2 for an
 * altitude knot; for a Mach knot M_k the same h and v + a tau against the temperature's
 * linear run through the current table segment, (v + a tau)^2 = M_k^2 gamma R (T + T'
 * (h(tau) - h)), a quadratic in tau too; each root then refined for the jerk (a' from the
 * last step) by the chord method. Knots whose kink would cost less than KINK_SHARE of
 * the tolerance (kink_error, 'x' the state's Mach number) are passed over for the next
 * ones (up to four in each direction). Returns INFINITY if no knot that matters is
 * predicted inside the step (away from its ends); else the time, the knot in '*knot',
 * whether it is a Mach knot in '*mach' and its kink's jerk in '*kjerk'. Steps end on
 * it, so they do not straddle a kink:
 * the check after the step (knot_cut) catches a poor prediction. */
static double knot_ahead(struct drive *d, const struct phase *p, double t, const double *y, const double *f,
                         const struct aux *x, double w, double *knot, int *mach, double *kjerk)
{
	const struct seg *prev = &d->sg[d->cur ^ 1];
	const struct ap_atmos *atm = d->md.atm;
	const struct ap_table *at = atm->kind == AP_ATMOS_US1976 ? &atm->upper : &atm->t;
	const struct ap_table *cd = &d->md.cd;
	const double h = y[Y_H], v = y[Y_V], a = f[Y_V];
	double rtol, atol, tol;
	double best = INFINITY, k, from, tau, temp, st, m0, jerk = 0, j6, kj;
	struct kink_at ka;
	size_t ki;
	int dir, j, it, n;

	kink_tolerances(d->o, &rtol, &atol);
	tol = KINK_SHARE * (atol + rtol * fabs(v));
	if (!(w > 0) || kinks_negligible(f, w, v, rtol, atol))
		return INFINITY;
	kink_at_init(&ka, d, y, f, x);
	dir = v != 0 ? (v > 0 ? 1 : -1) : (a > 0 ? 1 : -1);
	if (prev->p == p && prev->t1 == t && prev->t1 > prev->t0)
		jerk = (prev->f1[1] - prev->f0[1]) / (prev->t1 - prev->t0); /* a' from the last step */
	j6 = jerk * (1.0 / 6); /* the chord steps multiply by it: a division there sat on the step's critical path */
	/* the altitude knots ahead, nearest first, until one whose kink matters (or the end
	 * of the step): a knot whose kink costs less than its share of the tolerance is
	 * stepped over */
	for (n = 0, from = h, ki = atm->kind == AP_ATMOS_US1976 ? 0 : d->md.ia; n < 4; n++, from = k) {
		double inv;

		if ((ki = first_knot_from(at->x, at->n, ki, from, dir * INFINITY, d->skip_h)) >= at->n)
			break; /* none */
		k = at->x[ki];
		if (!(kink_error(kj = kink_jerk_atm(atm, ki, &ka), w, 0.5 * w) > tol))
			continue; /* too small to matter anywhere in the step: not solved for */
		if (!((tau = first_root(0.5 * a, v, h - k)) < 2 * w))
			break; /* far beyond the step */
		/* the cubic with the jerk, by the chord method from the quadratic's root (one
		 * division: the jerk's term is small, so the slope hardly moves); two steps: a
		 * third moved the four bench vehicles' apogees by under 1 % of their errors at
		 * rtol 1e-4 and tighter (by under 2e-8 m where the error is below 1e-5 m), and
		 * cost 6 % of a flight's time */
		inv = 1 / (v + tau * (a + 0.5 * tau * jerk));
#pragma GCC unroll 2
		for (it = 0; it < 2; it++)
			tau -= (h - k + tau * (v + tau * (0.5 * a + tau * j6))) * inv;
		if (tau < w && tau > 0)
			best = tau, *knot = k, *mach = 0, *kjerk = kj;
		break;
	}
	if (d->md.half_area > 0 && cd->n > 1) {
		temp_slope_held(d, h, &temp, &st);
		m0 = fabs(v) / sqrt(AP_GAMMA * AP_R_AIR * temp);
		ka.rate = kink_at_rate(y, f, temp, st);
		/* the Mach knots ahead (not Mach 0): M^2 ~ v^2 / T moves as 2 v a T - v^2 T' v */
		j = 2 * v * a * temp - v * v * st * v >= 0 ? 1 : -1;
		for (; j <= 1; j += 2) { /* and, when it falls, the ones above too: it may turn */
			for (n = 0, from = m0, ki = d->md.ic ? d->md.ic - 1 : 0; n < 4; n++, from = k) {
				double kk = AP_GAMMA * AP_R_AIR;

				if ((ki = first_knot_from(cd->x + 1, cd->n - 1, ki, from, j * INFINITY, d->skip_m)) >= cd->n - 1)
					break;
				k = cd->x[ki + 1];
				if (!(kink_error(kj = kink_jerk_mach(cd, ki + 1, &ka), w, 0.5 * w) > tol))
					continue; /* as above */
				kk *= k * k;
				tau = first_root(a * a - 0.5 * kk * st * a, 2 * v * a - kk * st * v, v * v - kk * temp);
				if (!(tau < 2 * w))
					break;
				{ /* with the jerk: the chord method again */
					double vt = v + tau * (a + 0.5 * tau * jerk), inv = 1 / (2 * vt * (a + tau * jerk) - kk * st * vt);

#pragma GCC unroll 2
					for (it = 0; it < 2; it++) {
						double g;

						vt = v + tau * (a + 0.5 * tau * jerk);
						g = vt * vt - kk * (temp + st * tau * (v + tau * (0.5 * a + tau * j6)));
						tau -= g * inv;
					}
				}
				if (tau < w && tau < best && tau > 0)
					best = tau, *knot = k, *mach = 1, *kjerk = kj;
				break;
			}
		}
	}
	if (!(best > 1e-9 * w) || !(best < (1 - 1e-3) * w))
		return INFINITY;
	return t + best;
}

/* --- the driver ------------------------------------------------------------------------ */

/* Take one step of d->o->method from (t, y, f) towards at most 't_lim'; on return y, f, x
 * and *t are the new state and d->sg[d->cur] its dense output. '*h' is the step to try
 * (DOPRI5 updates it). Returns -1 if the state stops being finite. */
static int take_step(struct drive *d, const struct phase *p, double *t, double *y, double *f, struct aux *x,
                     double *h, double t_lim, double t_base, unsigned long long *k)
{
	struct seg *s = &d->sg[d->cur];
	double y1[NY], f1[NY], t1, hh;
	int c;

	s->t0 = *t;
	s->kind = d->o->method;
	s->p = p;
	s->has_q = 1;
	s->q0[X_MACH] = x->mach, s->q0[X_Q] = x->q, s->q0[X_ACCEL] = fabs(x->a) * (1.0 / AP_G0);
	for (c = 0; c < 2; c++)
		s->y0[c] = y[c], s->f0[c] = f[c];
	if (d->o->method == AP_METHOD_DOPRI5) {
		int rej = 0;

		for (;;) {
			double err, fac, h_try = *h;

			hh = min2(*h, t_lim - *t);
			if (t_lim - (*t + hh) < 1e-9 * hh) /* do not leave a sliver before the boundary */
				hh = t_lim - *t;
			err = dopri5_try(&d->md, &d->hs, p, *t, y, f, hh, d->o, y1, f1, x, s, d->full);
			if (!isfinite(err))
				return -1;
			/* 0.9 err^-0.2 within [0.2, 10] (Hairer's DOPRI5 defaults): 10 below err 5.9e-6,
			 * 0.2 above 1845 */
			fac = err < 5.9e-6 ? 10 : err > 1845 ? 0.2 : min2(10.0, max2(0.2, 0.9 * ap_pow_m02(err)));
			/* the starting estimate is a guess (from rest, 0.02 s where a 3 s step keeps to
			 * the tolerance): the first step grows by up to 1e4 (SUNDIALS CVODE's and
			 * ARKODE's first-step bound, etamx1) */
			if (d->first_step && err < 5.9e-6)
				fac = err > 5.9e-21 ? 0.9 * ap_pow_m02(err) : 1e4;
			if (err <= 1) {
				*h = hh * (rej ? min2(fac, 1.0) : fac); /* no growth right after a rejection (Hairer) */
				if (hh < h_try && fac >= 1 && *h < h_try)
					*h = h_try; /* cut short by a boundary: keep the step it had earned */
				t1 = hh == t_lim - *t ? t_lim : *t + hh;
				break;
			}
			d->r->rejected++;
			rej = 1;
			*h = hh * min2(fac, 1.0);
			if (*h < 1e-12 * max2(1.0, fabs(*t)))
				return -1;
		}
	} else {
		/* fixed steps counted from the phase's start, so time does not drift */
		t1 = t_base + (double)(*k + 1) * d->o->dt;
		if (t1 > t_lim - 1e-9 * d->o->dt)
			t1 = t_lim;
		hh = t1 - *t;
		if (d->o->method == AP_METHOD_EULER) { /* the paper's order: v first, then h with it */
			y1[Y_V] = y[Y_V] + f[Y_V] * hh;
			y1[Y_H] = y[Y_H] + y1[Y_V] * hh;
			y1[Y_LG] = y[Y_LG] + f[Y_LG] * hh;
			y1[Y_LD] = y[Y_LD] + f[Y_LD] * hh;
			y1[Y_LP] = y[Y_LP] + f[Y_LP] * hh;
		} else {
			double k2[NY], k3[NY], k4[NY], yt[NY];

			for (c = 0; c < NY; c++)
				yt[c] = y[c] + 0.5 * hh * f[c];
			rhs(&d->md, p, *t + 0.5 * hh, yt, k2, x, NULL);
			for (c = 0; c < NY; c++)
				yt[c] = y[c] + 0.5 * hh * k2[c];
			rhs(&d->md, p, *t + 0.5 * hh, yt, k3, x, NULL);
			for (c = 0; c < NY; c++)
				yt[c] = y[c] + hh * k3[c];
			rhs(&d->md, p, t1, yt, k4, x, NULL);
			for (c = 0; c < NY; c++)
				y1[c] = y[c] + hh / 6 * (f[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
		}
		rhs(&d->md, p, t1, y1, f1, x, NULL);
		(*k)++;
	}
	if (!isfinite(y1[Y_H]) || !isfinite(y1[Y_V]))
		return -1;
	s->t1 = t1;
	s->q1[X_MACH] = x->mach, s->q1[X_Q] = x->q, s->q1[X_ACCEL] = fabs(x->a) * (1.0 / AP_G0);
	for (c = 0; c < 2; c++)
		s->y1[c] = y1[c], s->f1[c] = f1[c];
	memcpy(y, y1, sizeof y1);
	memcpy(f, f1, sizeof f1);
	*t = t1;
	return 0;
}

/* Trace samples due in the step just taken, up to 't_until'; with 'last', also the
 * flight's final state at 't_until'. */
static int trace_step(struct drive *d, size_t stage, double t_until, int last)
{
	const struct seg *s = &d->sg[d->cur];

	if (!d->trace)
		return 0;
	while (d->trace_next <= t_until) {
		int rc = trace_at(d, s, d->trace_next, stage);

		if (rc != 0)
			return rc;
		d->trace_next = (double)++d->trace_k * d->trace_dt;
	}
	if (last && (d->trace->n == 0 || d->trace->p[d->trace->n - 1].t < t_until))
		return trace_at(d, s, t_until, stage);
	return 0;
}

/* After a step to (h, v) in a phase that is the final coast or not ('coast'): the flight
 * ends aloft if every stage has burnt without lifting the vehicle off, or if it coasts
 * away faster than the escape speed. Sets the end reason and returns 1 if so. */
static inline int ended_aloft(struct drive *d, int coast, int airborne, int uniform, double h, double v)
{
	if (!coast)
		return 0;
	if (!airborne)
		d->r->end = AP_END_NO_LIFTOFF;
	else if (!uniform && model_escaping(h, v))
		d->r->end = AP_END_ESCAPE;
	else
		return 0;
	return 1;
}

/* Why a flight that reached its stop time ended. */
static enum ap_end stop_reason(const struct ap_flight_opts *o)
{
	return o->t_max <= AP_FLIGHT_T_CAP ? AP_END_T_MAX : AP_END_T_CAP;
}

/* Build the Euler step [t0, t1] from its end states into d->sg[slot], with the Mach
 * number, q and |a|/g0 at its ends when given ('q0', 'q1'; NULL: none), as take_step
 * keeps them: scan_interval takes them instead of a right-hand side at each end. */
static void euler_seg(struct drive *d, int slot, const struct phase *p, double t0, double h0, double v0,
                      double t1, double h1, double v1, const double *q0, const double *q1)
{
	struct seg *s = &d->sg[slot];

	s->t0 = t0, s->t1 = t1;
	s->y0[0] = h0, s->y0[1] = v0, s->y1[0] = h1, s->y1[1] = v1;
	s->kind = AP_METHOD_EULER;
	s->p = p;
	s->has_q = q0 && q1;
	if (s->has_q)
		memcpy(s->q0, q0, sizeof s->q0), memcpy(s->q1, q1, sizeof s->q1);
}

/* run_phase_euler's trackers, written out per quantity with constant indices so the
 * compiler keeps them in registers: load from and store to d->tr, and keep a maximum.
 * Below two samples a tracker's last is -inf in the loop, so no bracket is seen there
 * without a test of the count (sample() reads 'last' only from two samples on, and the
 * sample that makes the second writes it). */
#define EACH_X(M) do { M(0); M(1); M(2); } while (0)
#define LOAD_X(j) (last[j] = d->tr[j].n >= 2 ? d->tr[j].last : -INFINITY, best[j] = d->tr[j].best, \
                   tbest[j] = d->tr[j].t_best, \
                   hbest[j] = d->tr[j].h_best)
#define STORE_X(j) (d->tr[j] = (struct tracker){ best[j], tbest[j], hbest[j], last[j], n })
#define KEEP_X(j) do { \
		if (s[j] > best[j]) \
			best[j] = s[j], tbest[j] = t1, hbest[j] = yy[Y_H]; \
		last[j] = s[j]; \
	} while (0)

/* The altitudes (band_lo, band_hi), open, in which an Euler step's end needs no event
 * code for the 100 km line (crossing it: 'karman' 0 below, 1 above, 2 back below) or the
 * ground; none for a vehicle not yet 'airborne'. A non-finite altitude is outside. */
static inline void euler_band(int karman, int airborne, double *lo, double *hi)
{
	*lo = !airborne ? INFINITY : karman == 1 ? nextafter(AP_KARMAN, -INFINITY) : 0.0;
	*hi = karman == 0 ? AP_KARMAN : INFINITY;
}

/* The count k of the first step of an Euler piece from 't_base' whose end t_base + k dt
 * (euler_loop's clock, the same arithmetic) lies after 't_last': the piece's last step
 * (0 if none, as for an infinite 't_last': k counts from 1). The clock never falls as k
 * grows, so a doubling and a bisection find it (some 2 log2 k clock readings). */
static unsigned long long euler_last_step(double t_base, double dt, double t_last)
{
	const unsigned long long top = 1ULL << 62;
	unsigned long long lo, hi = 1;

#define CLOCK_PAST(k) (t_base + (double)(long long)(k) * dt > t_last)
	while (hi < top && !CLOCK_PAST(hi))
		hi *= 2;
	if (!CLOCK_PAST(hi))
		return 0;
	lo = hi / 2; /* not past (or 0: the piece's start) */
	while (hi - lo > 1) {
		const unsigned long long mid = lo + (hi - lo) / 2;

		if (CLOCK_PAST(mid))
			hi = mid;
		else
			lo = mid;
	}
#undef CLOCK_PAST
	return hi;
}

/* The paper's method without a trace, the hot path of sweeps: the same steps, events and
 * samples as run_phase, with the state in local variables so it stays in registers. The
 * rare work (root finding, refining a maximum) goes through the shared functions after
 * the locals are written back. Returns as run_phase. */
static inline __attribute__((always_inline)) int euler_loop(struct drive *d, size_t i, double *t, double *y,
                                                            double *f, struct aux *x, double t_stop,
                                                            const int simple, const int held,
                                                            const int coast_k)
{
	const struct phase *p = &d->ph[i];
	const double t_lim = fmin(p->t_end, t_stop), dt = d->o->dt, t_base = *t;
	const double t_last = t_lim - 1e-9 * dt; /* a step ending after this ends the phase */
	const unsigned long long k_last = euler_last_step(t_base, dt, t_last); /* that step */
	const int coast = coast_k < 2 ? coast_k : p->stage == d->n; /* the final coast? (a constant, or asked) */
	struct model md = d->md;
	double yy[NY], ff[NY];
	double tp = *t, hp = y[Y_H], vp = y[Y_V];          /* the previous step's start */
	double t0 = *t, h0 = y[Y_H];                         /* the current step's start */
	double last[NX], best[NX], tbest[NX], hbest[NX], v0, h_max, t_h_max, band_lo, band_hi;
	double climb = d->side == SIDE_DOWN ? -1.0 : 1.0; /* v climb > 0: the side goes on (v = 0
	                                                   * falling too does the rare work: the same) */
	unsigned long long k = 0, k_poll = d->poll_at > d->r->steps ? d->poll_at - d->r->steps : 0;
	int n, rc = 0, karman = d->karman, airborne = d->airborne;
	size_t ia_end = d->ia_end, ic_end = d->ic_end;
	struct aux xx = *x;
	struct hold ha, hc; /* the segments of the atmosphere (when 'held' 1) and of the drag table */
	struct hold_us hu;  /* the 1976 standard's knot (when 'held' 2) */

	md.uniform = 0; /* run_phase_euler's flights have inverse-square gravity: a constant the
	                 * compiler folds into the model's gravity (and the escape test) */
	if (held == 1)
		hold_at(&ha, &md.atm->t, md.ia < md.atm->t.n ? md.ia : 0, AP_ATMOS_TEMP, AP_ATMOS_RHO);
	if (held == 2)
		hold_us_init(&hu, md.atm, md.ia < md.atm->nknot ? md.ia : 0);
	hold_at(&hc, md.cd_tab, md.ic < md.cd.n ? md.ic : 0, 0, 0);
	memcpy(yy, y, sizeof yy);
	memcpy(ff, f, sizeof ff);
	sample_all(d, *t, y, x, 1);
	EACH_X(LOAD_X);
	n = d->tr[0].n;
	h_max = d->h_max, t_h_max = d->t_h_max;
	euler_band(karman, airborne, &band_lo, &band_hi);
	while (t0 < t_lim) {
		double t1 = t_base + (double)(long long)(k + 1) * dt, hh, s[NX], ys[NY]; /* k < 2^63 */
		struct aux xs;

		if (__builtin_expect(k + 1 == k_last, 0)) /* t1 > t_last: the phase's last step */
			t1 = t_lim, band_lo = INFINITY; /* its end does the rare work */
		hh = t1 - t0;
		v0 = yy[Y_V];
		yy[Y_V] += ff[Y_V] * hh; /* the paper's order: v first, then h with the new v */
		yy[Y_H] += yy[Y_V] * hh;
		yy[Y_LG] += ff[Y_LG] * hh;
		yy[Y_LD] += ff[Y_LD] * hh;
		if (!simple)
			yy[Y_LP] += ff[Y_LP] * hh;
		rhs_core(&md, held == 1 ? &ha : NULL, held == 2 ? &hu : NULL, &hc, p, t1, yy, ff, &xx, NULL, simple);
		k++;
		if (k >= k_poll) {
			if (!isfinite(yy[Y_H])) { /* before the poll, as below */
				rc = RC_NONFINITE;
				break;
			}
			if ((rc = poll(d, d->r->steps + k)) != 0)
				break;
			k_poll = d->poll_at - d->r->steps;
		}
		s[X_MACH] = xx.mach;
		s[X_Q] = xx.q;
		s[X_ACCEL] = fabs(xx.a) * (1.0 / AP_G0);
		/* anything to do beyond keeping the maxima? (the vertical velocity turning, a
		 * table knot crossed, a bracketed maximum; the phase's last step empties the band) */
		if (!(yy[Y_H] > band_lo && yy[Y_H] < band_hi) || !(yy[Y_V] * climb > 0) ||
		    (md.ia != ia_end && ap_atmos_kinked(md.atm, md.ia, ia_end)) || md.ic != ic_end ||
		    (last[0] > s[0] && last[0] > 0.999 * best[0]) || (last[1] > s[1] && last[1] > 0.999 * best[1]) ||
		    (last[2] > s[2] && last[2] > 0.999 * best[2])) {
			/* the rare work, through the shared code: write the locals back first */
			if (!isfinite(yy[Y_H])) { /* h takes in v, so a non-finite v shows here too */
				rc = RC_NONFINITE;
				break;
			}
			d->md = md;
			d->cur = 0;
			d->karman = karman, d->airborne = airborne, d->h_max = h_max, d->t_h_max = t_h_max;
			d->ia_end = ia_end, d->ic_end = ic_end;
			{ /* the step's end values, the samples' (the first step's start: the aux given);
			   * copies, as below */
				const double q0[NX] = { k == 1 ? x->mach : last[0], k == 1 ? x->q : last[1],
				                        k == 1 ? fabs(x->a) * (1.0 / AP_G0) : last[2] };
				const double q1[NX] = { s[0], s[1], s[2] };

				euler_seg(d, 1, p, tp, hp, vp, t0, h0, v0, NULL, NULL);
				euler_seg(d, 0, p, t0, h0, v0, t1, yy[Y_H], yy[Y_V], q0, q1);
			}
			EACH_X(STORE_X);
			memcpy(ys, yy, sizeof ys), xs = xx; /* copies: the loop's own never leave registers */
			rc = step_events(d, ys, &xs);
			md = d->md;
			md.uniform = 0; /* as it was, and still a constant */
			EACH_X(LOAD_X);
			karman = d->karman, airborne = d->airborne, h_max = d->h_max, t_h_max = d->t_h_max;
			climb = d->side == SIDE_DOWN ? -1.0 : 1.0, ia_end = d->ia_end, ic_end = d->ic_end;
			euler_band(karman, airborne, &band_lo, &band_hi);
			n = d->tr[0].n;
			if (held == 1 && md.ia != ha.i) /* the hints moved: the holds follow */
				hold_at(&ha, &md.atm->t, md.ia, AP_ATMOS_TEMP, AP_ATMOS_RHO);
			if (held == 2 && md.ia != hu.i)
				hold_us_at(&hu, md.atm, md.ia);
			if (md.ic != hc.i)
				hold_at(&hc, md.cd_tab, md.ic, 0, 0);
			if (rc)
				break;
		} else {
			if (yy[Y_H] > h_max)
				h_max = yy[Y_H], t_h_max = t1;
			EACH_X(KEEP_X);
			n++;
			ia_end = md.ia; /* a knot crossed where the slope does not jump */
		}
		tp = t0, hp = h0, vp = v0;
		t0 = t1, h0 = yy[Y_H];
		if (ended_aloft(d, coast, airborne, md.uniform, yy[Y_H], yy[Y_V])) {
			rc = 1;
			break;
		}
	}
	d->md = md;
	d->r->steps += k;
	d->karman = karman, d->airborne = airborne, d->h_max = h_max, d->t_h_max = t_h_max;
	d->ia_end = ia_end, d->ic_end = ic_end;
	EACH_X(STORE_X);
	memcpy(y, yy, sizeof yy);
	memcpy(f, ff, sizeof ff);
	*x = xx;
	if (rc != 1 || d->r->end != AP_END_IMPACT)
		*t = t0;
	if (rc == 0 && *t >= t_stop) {
		d->r->end = stop_reason(d->o);
		rc = 1;
	}
	return rc;
}

/* euler_loop, for inverse-square gravity (a uniform field flies run_phase), specialised
 * for a constant piece without back-pressure (the paper's every burn and the coast: no
 * thrust slope, no mass curvature; the final coast apart, whose escape test the burns
 * leave out, but not in the 1976 standard: its coast variant took 2.70 against 2.45 ms
 * a default flight) or any other piece, and for a
 * held atmosphere (a linear table, 1; the 1976 standard's knots, 2) or a hunted one (a
 * log-density table, 0). Built without GCC's SLP vectoriser: it packs h and v
 * with the losses into vectors through the stack, on the step's critical path (measured:
 * 0.96-1.00 s against 0.82 s for 300 default flights, the floor 0.86 s). */
static __attribute__((optimize("no-tree-slp-vectorize"))) int run_phase_euler(struct drive *d, size_t i, double *t,
                                                                              double *y, double *f, struct aux *x,
                                                                              double t_stop)
{
	const struct phase *p = &d->ph[i];
	const int held = hold_atmos_ok(d->md.atm) ? 1 : d->md.atm->kind == AP_ATMOS_US1976 ? 2 : 0;

	const int coast = p->stage == d->n;

	if (p->slope == 0 && p->mcurve == 0 && !(p->exit_area > 0) && held == 2) /* one variant: coast asked */
		return euler_loop(d, i, t, y, f, x, t_stop, 1, 2, 2);
	if (p->slope == 0 && p->mcurve == 0 && !(p->exit_area > 0) && coast)
		return held == 1 ? euler_loop(d, i, t, y, f, x, t_stop, 1, 1, 1) : euler_loop(d, i, t, y, f, x, t_stop, 1, 0, 1);
	if (p->slope == 0 && p->mcurve == 0 && !(p->exit_area > 0))
		return held == 1 ? euler_loop(d, i, t, y, f, x, t_stop, 1, 1, 0) : euler_loop(d, i, t, y, f, x, t_stop, 1, 0, 0);
	return held == 1 ? euler_loop(d, i, t, y, f, x, t_stop, 0, 1, 2)
	       : held == 2 ? euler_loop(d, i, t, y, f, x, t_stop, 0, 2, 2) : euler_loop(d, i, t, y, f, x, t_stop, 0, 0, 2);
}

/* The unclamped net thrust T_vac - p_a A_e (N) of piece 'p' at time 't' and altitude
 * 'h' (the table hint is copied: the event code keeps its own). */
static double raw_net_thrust(const struct drive *d, const struct phase *p, double t, double h)
{
	double rho, temp, pa;
	size_t hint = d->md.ia;

	ap_atmos_eval_p(d->md.atm, h, &hint, &rho, &temp, &pa);
	return vac_thrust(p, t) - pa * p->exit_area;
}

/* raw_net_thrust on a step's dense output, for root_in. */
static double fn_net(struct drive *d, const struct seg *s, double t)
{
	double hv[2];

	seg_eval(s, t, hv);
	return raw_net_thrust(d, s->p, t, hv[0]);
}

/* Back-pressure bookkeeping after the step [t0, t1] (d->sg[d->cur]) of burning piece 'p'
 * with an exit area, ending at state 'y': a net thrust clamped at 0 while the vacuum
 * thrust is at least 5 % of the stage's peak marks the stage; where it turns positive
 * again is located on the step's dense output. Rare work: out of line. */
static __attribute__((noinline)) void net_thrust_watch(struct drive *d, const struct phase *p, double t0,
                                                       double t1, const double *y)
{
	struct ap_backpressure *bp;
	double net1, net0, t;

	if (p->stage >= d->n)
		return;
	bp = &d->r->backpressure[p->stage];
	net1 = raw_net_thrust(d, p, t1, y[Y_H]);
	if (!(net1 > 0)) {
		if (vac_thrust(p, t1) >= 0.05 * d->peak[p->stage] && !d->clamped_now) {
			if (bp->clamped && !isnan(bp->t_positive) && !bp->later) { /* a dip after turning positive */
				net0 = fn_net(d, &d->sg[d->cur], t0);
				bp->later = 1;
				bp->t_later = net0 > 0 ? root_in(d, &d->sg[d->cur], fn_net, 0, t0, net0, t1, net1) : t0;
				bp->h_later = fmax(fn_h(d, &d->sg[d->cur], bp->t_later), 0.0);
			}
			bp->clamped = d->clamped_now = 1;
			bp->at_ignition |= d->neg_since_ignition;
			if (d->ledger && d->neg_since_ignition) { /* clamped since the ignition */
				ap_validity_open(d->ledger, AP_VALID_THRUST_CLAMPED, d->t_ign, fmax(d->h_ign, 0.0), 0, NAN,
				                 (int)p->stage + 1);
			} else if (d->ledger) {
				net0 = fn_net(d, &d->sg[d->cur], t0);
				t = net0 > 0 ? root_in(d, &d->sg[d->cur], fn_net, 0, t0, net0, t1, net1) : t0;
				ap_validity_open(d->ledger, AP_VALID_THRUST_CLAMPED, t, fmax(fn_h(d, &d->sg[d->cur], t), 0.0), 0,
				                 NAN, (int)p->stage + 1);
			}
		}
		if (d->ledger)
			ap_validity_extend(d->ledger, AP_VALID_THRUST_CLAMPED, t1, fmax(y[Y_H], 0.0), NAN);
		return;
	}
	d->neg_since_ignition = 0;
	if (!d->clamped_now)
		return;
	net0 = fn_net(d, &d->sg[d->cur], t0);
	t = net0 <= 0 ? root_in(d, &d->sg[d->cur], fn_net, 0, t0, net0, t1, net1) : t0;
	if (isnan(bp->t_positive)) {
		bp->t_positive = t;
		bp->h_positive = fmax(fn_h(d, &d->sg[d->cur], t), 0.0); /* the dense output dips below the pad */
	} else {
		bp->t_later_end = t;
	}
	if (d->ledger)
		ap_validity_close(d->ledger, AP_VALID_THRUST_CLAMPED, t, fmax(fn_h(d, &d->sg[d->cur], t), 0.0));
	d->clamped_now = 0;
}

/* Before stage 'p->stage' ignites at (t, h): with an exit area, the ambient pressure's
 * force p_a A_e against the stage's peak vacuum thrust. At or above it the stage could
 * never push: AP_EINVAL (bad input: the motor's exit area) naming the numbers. Otherwise the ignition figures are recorded
 * and a net thrust already clamped at 0 marks the stage (see net_thrust_watch). */
static enum ap_status ignition_check(struct drive *d, const struct phase *p, double t, double h,
                                     struct ap_diag *diag)
{
	struct ap_backpressure *bp = &d->r->backpressure[p->stage];
	double rho, temp, pa, back, vac;
	size_t hint = d->md.ia;

	if (d->ledger) /* a clamp that lasted to the burnout ends there */
		ap_validity_close(d->ledger, AP_VALID_THRUST_CLAMPED, t, h);
	d->t_ign = t, d->h_ign = h;
	d->clamped_now = d->neg_since_ignition = 0;
	if (p->stage >= d->n || !(p->exit_area > 0))
		return AP_OK;
	ap_atmos_eval_p(d->md.atm, h, &hint, &rho, &temp, &pa);
	back = pa * p->exit_area;
	vac = vac_thrust(p, t);
	if (back >= d->peak[p->stage])
		return ap_diag_set(diag, AP_EINVAL, "stage %zu cannot push: at its ignition (t = %g s, altitude %.3f km) the "
		                   "ambient pressure %g Pa on its nozzle exit area %g m^2 is %g N, at least its peak "
		                   "vacuum thrust %g N", p->stage + 1, t, h / 1000, pa, p->exit_area, back,
		                   d->peak[p->stage]);
	bp->p_ignition = pa, bp->back_ignition = back, bp->vac_ignition = vac;
	d->neg_since_ignition = !(vac - back > 0);
	if (d->neg_since_ignition && vac >= 0.05 * d->peak[p->stage]) {
		bp->clamped = bp->at_ignition = d->clamped_now = 1;
		if (d->ledger)
			ap_validity_open(d->ledger, AP_VALID_THRUST_CLAMPED, t, h, 0, NAN, (int)p->stage + 1);
	}
	return AP_OK;
}

/* One table limit of the ledger over [ta, tb] of step 's', where quantity 'fn' (the
 * altitude or the Mach number) is monotone, from 'qa' to 'qb' (the altitude 'hb' at tb),
 * against 'limit', beyond it above ('above' 1) or below: a span opens or closes where
 * the dense output crosses the limit. */
static void ledger_piece(struct drive *d, const struct seg *s, enum ap_validity_kind kind, seg_fn fn, double limit,
                         int above, double ta, double qa, double tb, double qb, double hb)
{
	struct ap_validity *l = d->ledger;
	const int out = above ? qb > limit : qb < limit, was = above ? qa > limit : qa < limit;
	double tc;

	if (out && !l->open[kind]) {
		tc = was ? ta : root_in(d, s, fn, limit, ta, qa, tb, qb);
		ap_validity_open(l, kind, tc, fmax(fn_h(d, s, tc), 0.0), limit, was ? qa : fn(d, s, tc), 0);
	}
	if (out) {
		ap_validity_extend(l, kind, tb, hb, qb);
	} else if (l->open[kind]) {
		tc = was ? root_in(d, s, fn, limit, ta, qa, tb, qb) : ta;
		ap_validity_close(l, kind, tc, fmax(fn_h(d, s, tc), 0.0));
	}
}

/* One table limit of the ledger on step 's' from its start ('q0') to (te, qe, he), cut
 * into monotone pieces at the times 'cut' (n, increasing; those outside the step are
 * passed over): the altitude's and the Mach number's turns inside a long step. */
static void ledger_limit(struct drive *d, const struct seg *s, enum ap_validity_kind kind, seg_fn fn, double limit,
                         int above, double q0, double te, double qe, double he, const double *cut, size_t n)
{
	double ta = s->t0, qa = q0;
	size_t i;

	for (i = 0; i <= n; i++) {
		double tb = i < n ? cut[i] : te, qb = qe, hb = he;

		if (!(tb > ta) || tb > te || (i < n && tb == te))
			continue;
		if (i < n)
			qb = fn(d, s, tb), hb = fmax(fn_h(d, s, tb), 0.0);
		ledger_piece(d, s, kind, fn, limit, above, ta, qa, tb, qb, hb);
		ta = tb, qa = qb;
	}
}

/* The ledger after the step just taken, d->sg[d->cur] (Mach 'mach' at its end), which
 * ended the flight ('ended': at d->r->t_end, inside the step) or not. A long step may
 * hold the apogee (the altitude's maximum, the Mach number's minimum in a vertical
 * flight) and a maximum of the Mach number: the limits are checked on each side of
 * them. Only with a ledger: the table hints are put back for the flight. */
static __attribute__((noinline)) void ledger_step(struct drive *d, double mach, int ended)
{
	const struct seg *s = &d->sg[d->cur];
	const struct ap_validity_limits *lim = &d->lim;
	const size_t ia = d->md.ia, ic = d->md.ic;
	double te = s->t1, he = s->y1[0], hv[2], q, cut_h[1], cut_m[2];
	size_t nh = 0, nm = 0;

	if (ended && d->r->t_end < s->t1) { /* the impact (or the apogee a flight stops at) */
		te = d->r->t_end;
		seg_eval(s, te, hv);
		he = d->r->end == AP_END_IMPACT ? 0 : hv[0];
		mach_q(&d->md, he, hv[1], &mach, &q);
	}
	if (d->t_apogee > s->t0 && d->t_apogee < te)
		cut_h[nh++] = cut_m[nm++] = d->t_apogee;
	if (d->tr[X_MACH].t_best > s->t0 && d->tr[X_MACH].t_best < te && d->tr[X_MACH].t_best != d->t_apogee) {
		cut_m[nm] = d->tr[X_MACH].t_best;
		if (nm && cut_m[1] < cut_m[0])
			cut_m[1] = cut_m[0], cut_m[0] = d->tr[X_MACH].t_best;
		nm++;
	}
	ledger_limit(d, s, AP_VALID_ALT_ABOVE_ATM, fn_h, lim->h_hi, 1, s->y0[0], te, he, he, cut_h, nh);
	ledger_limit(d, s, AP_VALID_ALT_BELOW_ATM, fn_h, lim->h_lo, 0, s->y0[0], te, he, he, NULL, 0);
	if (isfinite(lim->mach_hi)) {
		ledger_limit(d, s, AP_VALID_MACH_ABOVE_CD, fn_mach, lim->mach_hi, 1, s->q0[X_MACH], te, mach, he, cut_m, nm);
		ledger_limit(d, s, AP_VALID_MACH_BELOW_CD, fn_mach, lim->mach_lo, 0, s->q0[X_MACH], te, mach, he, cut_m,
		             nm);
	}
	d->md.ia = ia, d->md.ic = ic;
}

/* Extend the open span of 'kind' to (t, h) with value 'v', farther beyond its limit
 * upward ('up' 1) or downward: ap_validity_extend, inline for the step loop. */
static inline void span_extend(struct ap_validity *l, int kind, double t, double h, double v, int up)
{
	struct ap_validity_span *sp = &l->span[l->open[kind] - 1];

	sp->t_end = t;
	sp->h_min = min2(sp->h_min, h), sp->h_max = max2(sp->h_max, h);
	sp->extreme = up ? max2(sp->extreme, v) : min2(sp->extreme, v);
}

/* The ledger after the step just taken (Mach 'mach' at its end; the flight ended in it:
 * 'ended'). A step that changes nothing (each kind beyond its limit at the end exactly
 * when its span is open, no turn of the altitude or the Mach number inside it: a long
 * step's excursion past a limit and back) only extends the open spans, inline; any
 * other goes through ledger_step. */
static inline void ledger_after(struct drive *d, double mach, int ended)
{
	const struct seg *s = &d->sg[d->cur];
	const struct ap_validity_limits *lim = &d->lim;
	struct ap_validity *l = d->ledger;
	const int *op = l->open;
	const double h = s->y1[0];
	const int ah = h > lim->h_hi, al = h < lim->h_lo, mh = mach > lim->mach_hi, ml = mach < lim->mach_lo;

	if (ended || ah != (op[AP_VALID_ALT_ABOVE_ATM] != 0) || al != (op[AP_VALID_ALT_BELOW_ATM] != 0) ||
	    mh != (op[AP_VALID_MACH_ABOVE_CD] != 0) || ml != (op[AP_VALID_MACH_BELOW_CD] != 0) ||
	    (d->t_apogee > s->t0 && d->t_apogee < s->t1) ||
	    (d->tr[X_MACH].t_best > s->t0 && d->tr[X_MACH].t_best < s->t1)) {
		ledger_step(d, mach, ended);
		return;
	}
	if (ah)
		span_extend(l, AP_VALID_ALT_ABOVE_ATM, s->t1, h, h, 1);
	if (al)
		span_extend(l, AP_VALID_ALT_BELOW_ATM, s->t1, h, h, 0);
	if (mh)
		span_extend(l, AP_VALID_MACH_ABOVE_CD, s->t1, h, mach, 1);
	if (ml)
		span_extend(l, AP_VALID_MACH_BELOW_CD, s->t1, h, mach, 0);
}

/* The index of 'knot' among the 'n' increasing knots 'x', hunted from 'from'; 'n' if it
 * is not one of them. */
static inline __attribute__((always_inline)) size_t knot_index(const double *x, size_t n, size_t from, double knot)
{
	size_t i = from < n ? from : 0;

	while (i > 0 && x[i] > knot)
		i--;
	while (i + 1 < n && x[i] < knot)
		i++;
	return x[i] == knot ? i : n;
}

/* The segment [x_i, x_i+1) of the 'n' increasing knots 'x' that has 'knot' at its end on
 * the side a trajectory at 'u' comes from: from below (u < knot) the one ending at it,
 * from above the one starting at it; hunted from 'from'. 'n' if 'knot' is not a knot, or
 * if 'u' is not in that segment (nor within 'slack' of its far end: a trajectory that
 * starts on the segment's other knot, a hair outside it). */
static inline __attribute__((always_inline)) size_t seg_to_knot(const double *x, size_t n, size_t from, double knot, double u, double slack)
{
	const size_t i = knot_index(x, n, from, knot);

	if (i >= n)
		return n;
	if (u < knot)
		return i > 0 && u >= x[i - 1] - slack ? i - 1 : n;
	return i + 1 >= n || u < x[i + 1] + slack ? i : n;
}

/* Pin, for the next step (which lands on the altitude or Mach knot 'knot', 'mach'), the
 * held segment of that table on the side the step comes from (the state 'y', 'x'), so
 * that every stage of the step sees that segment's slopes, extended past the knot: the
 * step then integrates one smooth piece of the right-hand side. Without the pin, the
 * stages that overshoot the step's end (DOPRI5's sixth lands metres past it) see the
 * other segment's slope, an error the step control does not see and a smaller tolerance
 * does not shrink (about 3e-4 m/s at the paper's 25 km knot, 0.3 m of apogee, the same
 * from rtol 1e-3 to 1e-7). Only a held table pins (not the hunting right-hand side of a
 * piece with back-pressure; the drag table's segment pins there too); and only when the
 * step starts in that segment, so no skipped knot lies between. The 1976 standard's
 * knots inside a band join smoothly, so there the step may start anywhere in the band:
 * its hunt is capped at the knot (hold_us), and it keeps hunting the knots before it
 * (unpinned, a step landing on the 11 km edge from two knots back saw the next band in
 * its last stages: 2e-5 m/s, the same from rtol 3e-5 to 3e-8). 'w' is the step's
 * length (s), for the slack of a start on the segment's other knot. */
static void holds_pin(struct drive *d, const struct phase *p, int mach, double knot, const double *y,
                      const double *f, const struct aux *x, double w)
{
	struct holds *hs = &d->hs;
	size_t i;

	if (mach) {
		const struct ap_table *t = d->md.cd_tab;
		const double slack = 1e-3 * fabs(x->mach) + 1e-9;

		if ((i = seg_to_knot(t->x, t->n, hs->c.i, knot, x->mach, slack)) < t->n) {
			hold_at(&hs->c, t, i, 0, 0);
			hs->c.lo = -INFINITY, hs->c.hi = INFINITY;
			hs->pin_c = 1;
		}
		return;
	}
	{
		const double slack = 1e-3 * fabs(f[Y_H]) * w + 1e-9 * max2(1.0, fabs(knot));

		if (p->exit_area > 0) {
			/* the right-hand side hunts the atmosphere there: it evaluates the row instead */
			const struct ap_atmos *a = d->md.atm;
			const double *kx = a->kind == AP_ATMOS_US1976 ? a->kx : a->t.x;
			const size_t n = a->kind == AP_ATMOS_US1976 ? a->nknot : a->t.n;

			if (hs->kind != 0 && (i = seg_to_knot(kx, n, d->md.ia, knot, y[Y_H], slack)) < n) {
				d->md.ia = i;
				d->md.pin_atm = 1;
			}
		} else if (hs->kind == 1) {
			const struct ap_table *t = &d->md.atm->t;

			if ((i = seg_to_knot(t->x, t->n, hs->a.i, knot, y[Y_H], slack)) < t->n) {
				hold_at(&hs->a, t, i, AP_ATMOS_TEMP, AP_ATMOS_RHO);
				hs->a.lo = -INFINITY, hs->a.hi = INFINITY;
				hs->pin_a = 1;
			}
		} else if (hs->kind == 2) {
			/* the 1976 standard's knots inside a band join smoothly: the step may start
			 * several of them back; the hunt is capped at the band's side of the knot */
			const struct ap_atmos *a = d->md.atm;
			const size_t band = a->knot[hs->u.i].band; /* the step's start's */

			if ((i = knot_index(a->kx, a->nknot, hs->u.i, knot)) >= a->nknot)
				return;
			if (y[Y_H] < knot && i > 0 && hs->u.i < i && a->knot[i - 1].band == band)
				hs->u.cap_hi = i - 1;
			else if (y[Y_H] > knot && hs->u.i >= i && a->knot[i].band == band)
				hs->u.cap_lo = i;
			else
				return;
			hold_us_at(&hs->u, a, hs->u.i);
			hs->pin_a = 1;
		}
	}
}

/* Undo holds_pin after the step, which ended at (y, x): the pinned segments get their
 * bounds back and move (with the table hints) to where the step ended. Returns 1 if one
 * moved: the step ended past the knot (a predicted landing a little long), where the
 * right-hand side it ended with is the pinned segment's, not the table's. */
static int holds_unpin(struct drive *d, const double *y, const struct aux *x)
{
	struct holds *hs = &d->hs;
	int moved = 0;

	size_t i;

	if (hs->pin_c) { /* its bounds back, then the move hold_dx makes for any argument */
		hold_at(&hs->c, d->md.cd_tab, i = hs->c.i, 0, 0);
		(void)hold_dx(&hs->c, d->md.cd_tab, x->mach, 0, 0, &d->md.ic);
		moved |= hs->c.i != i;
		hs->pin_c = 0;
	}
	if (hs->pin_a && hs->kind == 1) {
		hold_at(&hs->a, &d->md.atm->t, i = hs->a.i, AP_ATMOS_TEMP, AP_ATMOS_RHO);
		(void)hold_dx(&hs->a, &d->md.atm->t, y[Y_H], AP_ATMOS_TEMP, AP_ATMOS_RHO, &d->md.ia);
		moved |= hs->a.i != i;
	} else if (hs->pin_a && hs->kind == 2) {
		hold_us_init(&hs->u, d->md.atm, hs->u.i);
		if (!(y[Y_H] >= hs->u.lo && y[Y_H] < hs->u.hi)) {
			hold_us_find(&hs->u, d->md.atm, y[Y_H]);
			d->md.ia = hs->u.i;
			moved = 1;
		}
	}
	hs->pin_a = 0;
	if (d->md.pin_atm) {
		double rho, temp;

		i = d->md.ia;
		d->md.pin_atm = 0;
		ap_atmos_eval(d->md.atm, y[Y_H], &d->md.ia, &rho, &temp); /* the row the end is in */
		moved |= d->md.ia != i;
	}
	return moved;
}

/* Make the DOPRI5 dense output of 's' span [t0, t_new] instead of [t0, t1]: the same
 * polynomial, in theta' = (t - t0) / (t_new - t0). contd5's form r0 + th (r1 + (1 - th)
 * (r2 + th (r3 + (1 - th) r4))) is a0 + a1 th + ... + a4 th^4 with a0 = r0, a1 = r1 + r2,
 * a2 = r3 + r4 - r2, a3 = -(r3 + 2 r4), a4 = r4; th = lambda th' scales a_k by lambda^k. */
static void seg_rescale(struct seg *s, double t_new)
{
	const double lam = (t_new - s->t0) / (s->t1 - s->t0);
	int c;

	for (c = 0; c < 2; c++) {
		const double r[5] = { s->rc[0][c], s->rc[1][c], s->rc[2][c], s->rc[3][c], s->rc[4][c] };
		double a1, a2, a3, a4;

		a1 = (r[1] + r[2]) * lam;
		a2 = (r[3] + r[4] - r[2]) * lam * lam;
		a3 = -(r[3] + 2 * r[4]) * lam * lam * lam;
		a4 = r[4] * (lam * lam) * (lam * lam);
		s->rc[4][c] = a4;
		s->rc[3][c] = -a3 - 2 * a4;
		s->rc[2][c] = s->rc[3][c] + a4 - a2;
		s->rc[1][c] = a1 - s->rc[2][c];
	}
	s->t1 = t_new;
}

/* After a DOPRI5 step predicted (knot_ahead) to end on the altitude or Mach knot 'knot'
 * ('mach', whose kink's jerk is 'jerk'), which ended at (y, f, x) a little off it (the
 * prediction is a Taylor polynomial's): end the step on the knot's crossing instead, one
 * Newton step from the end (the rate of the altitude or the Mach number there) on its
 * dense output, the pinned segment's smooth piece (which holds a little past the step's
 * end too). A step that ends a hair before a knot leaves the kink inside the next step,
 * a hair from its start, where the Mach knots' cost up to 1e-6 m/s each (a 2 mm apogee
 * plateau at any tolerance). The state there is the dense output's (the loss integrals
 * to first order, over the tiny difference); the derivatives of h and v are v there and
 * the acceleration carried over the difference by its rate at the step's end (the dense
 * output's second derivative of v: an error of the Newton step's size squared), the
 * losses' rates, Mach, q and the mass linearly from the step's start ('f0', 'x0'), so the
 * landing costs no evaluation, and the same in the whole flight as to the apogee.
 * Returns 1 when it moved the step's end; 0, and does nothing, when the miss would cost
 * the next step less than KINK_SHARE of the velocity's tolerance (kink_error); -1, and
 * does nothing, when the crossing is not found within 1 % of the step. */
static int land_on_knot(struct drive *d, double *t, double *y, double *f, struct aux *x,
                        const double *f0, const struct aux *x0, double knot, int mach, double jerk)
{
	struct seg *s = &d->sg[d->cur];
	const double w = s->t1 - s->t0, tol = KINK_SHARE * (d->o->atol + d->o->rtol * fabs(y[Y_V]));
	const double g = (mach ? x->mach : y[Y_H]) - knot;
	double rate, hv[2], dt, jv, a, r;
	int c;

	if (!(w > 0) || isnan(g))
		return -1;
	if (g == 0)
		return 0;
	if (mach) { /* dM/dt = M (v' / v - c' / c), c' / c = T' v / 2 T */
		double temp, st;

		temp_slope_held(d, y[Y_H], &temp, &st);
		rate = y[Y_V] != 0 ? x->mach * (f[Y_V] / y[Y_V] - 0.5 * st * y[Y_V] / temp) : 0;
	} else {
		rate = y[Y_V];
	}
	dt = -g / rate;
	if (!(fabs(dt) < 0.01 * w))
		return -1;
	if (!(kink_error(jerk, w, fabs(dt)) > tol))
		return 0;
	/* v'' at the end: the quartic's second derivative at theta = 1, -2 r2 - 4 r3 + 2 r4 */
	jv = (-2 * s->rc[2][1] - 4 * s->rc[3][1] + 2 * s->rc[4][1]) / (w * w);
	r = dt / w;
	a = f[Y_V] + jv * dt;
	seg_rescale(s, s->t1 + dt);
	seg_eval(s, s->t1, hv);
	y[Y_H] = hv[0], y[Y_V] = hv[1];
	if (d->full)
		for (c = Y_LG; c < NY; c++)
			y[c] += f[c] * dt;
	x->mach = mach ? knot : x->mach + r * (x->mach - x0->mach);
	x->q += r * (x->q - x0->q);
	x->m += r * (x->m - x0->m);
	for (c = Y_LG; c < NY; c++) /* the losses' rates: carried linearly over the difference */
		f[c] += r * (f[c] - f0[c]);
	*t = s->t1;
	f[Y_H] = y[Y_V];
	f[Y_V] = x->a = a;
	for (c = 0; c < 2; c++)
		s->y1[c] = hv[c], s->f1[c] = f[c];
	s->q1[X_MACH] = x->mach, s->q1[X_Q] = x->q, s->q1[X_ACCEL] = fabs(x->a) * (1.0 / AP_G0);
	return 1;
}

/* The right-hand side at the end (t, y) of the step just taken, d->sg[d->cur], from the
 * tables (after holds_unpin moved a segment: the step's own was the pinned one's), into
 * 'f', 'x' and the step's dense output. */
static void end_rhs(struct drive *d, const struct phase *p, double t, const double *y, double *f, struct aux *x)
{
	struct seg *s = &d->sg[d->cur];
	double lp = f[Y_LP];
	int c;

	rhs(&d->md, p, t, y, f, x, NULL);
	if (!d->full)
		f[Y_LP] = lp; /* h and v alone: the rest as the step left it */
	s->q1[X_MACH] = x->mach, s->q1[X_Q] = x->q, s->q1[X_ACCEL] = fabs(x->a) * (1.0 / AP_G0);
	for (c = 0; c < 2; c++)
		s->f1[c] = f[c];
}

/* Did the table hints move, in the step just taken, across the knot 'knot' ('mach') alone:
 * one segment of that table, up or down to that knot, and none of the other (a linear
 * table atmosphere's or the drag table's; not the 1976 standard's knots)? */
static int only_across(const struct drive *d, double knot, int mach)
{
	const struct ap_table *t = mach ? &d->md.cd : &d->md.atm->t;
	const size_t i0 = mach ? d->ic_end : d->ia_end, i1 = mach ? d->md.ic : d->md.ia;

	if ((mach ? d->md.ia != d->ia_end : d->md.ic != d->ic_end) || (!mach && d->md.atm->kind != AP_ATMOS_TABLE))
		return 0;
	return (i1 == i0 + 1 && t->x[i1] == knot) || (i1 + 1 == i0 && t->x[i0] == knot);
}

/* Take the step just taken again from its start ('t0', 'y0', 'f0', 'x0', the step size
 * 'h0' and grid count 'k0' before it) to 'tc', a crossing found on its dense output; the
 * caller pins the side of the crossing the step keeps. Returns 0, -1 if the step failed. */
static int retake(struct drive *d, const struct phase *p, double *t, double *y, double *f, struct aux *x,
                  double *h, double t0, const double *y0, const double *f0, const struct aux *x0, double h0,
                  double tc, double t_base, unsigned long long *k, unsigned long long k0)
{
	int rc;

	memcpy(y, y0, NY * sizeof *y), memcpy(f, f0, NY * sizeof *f), *x = *x0;
	*t = t0, *h = h0, *k = k0;
	rc = take_step(d, p, t, y, f, x, h, tc, t_base, k);
	*k = k0; /* rk4: the fixed step's grid point is still ahead */
	return rc != 0 ? -1 : 0;
}

/* Where the net thrust of a piece with back-pressure, T_vac - p_a A_e, crosses 0 inside
 * the step just taken (from 't0', 'y0', 'f0', 'x0', step size 'h0' and grid count 'k0'
 * before it, to *t, y), the clamp at 0 (a nozzle does not pull) puts a kink in the
 * right-hand side, as a table knot does: the step is taken again to the crossing (found
 * on its dense output), on its start's side of the clamp throughout (the model's
 * clamp_pin), so no stage that overshoots sees the other side. Returns 1 if it took the
 * step again, 0 if not, -1 if the step taken again failed. */
static int clamp_cut(struct drive *d, const struct phase *p, double *t, double *y, double *f, struct aux *x,
                     double *h, double t0, const double *y0, const double *f0, const struct aux *x0, double h0,
                     double t_base, unsigned long long *k, unsigned long long k0)
{
	const double n0 = raw_net_thrust(d, p, t0, y0[Y_H]), n1 = raw_net_thrust(d, p, *t, y[Y_H]);
	const double tiny = 1e-12 * (p->stage < d->n ? d->peak[p->stage] : 1.0);
	double tc;
	int rc;

	if ((n0 > 0) == (n1 > 0) || !(fabs(n0) > tiny) || !(fabs(n1) > tiny))
		return 0;
	tc = root_in(d, &d->sg[d->cur], fn_net, 0, t0, n0, *t, n1);
	if (!(tc > t0 + 1e-9 * (*t - t0)) || !(tc < *t - 1e-9 * (*t - t0)))
		return 0;
	d->md.clamp_pin = n0 > 0 ? 1 : 2;
	rc = retake(d, p, t, y, f, x, h, t0, y0, f0, x0, h0, tc, t_base, k, k0);
	d->md.clamp_pin = 0;
	return rc < 0 ? -1 : 1;
}

/* The net upward force (N) on the vehicle held on the pad at time 't' of piece 'p': the
 * net thrust at the ground (clamped as the model clamps it) less the weight; drag is 0
 * at rest. The right-hand side's acceleration there has its sign. */
static double pad_force(const struct drive *d, const struct phase *p, double t)
{
	double tvac, m = model_mass(p, t - p->t_start, &tvac, 0), tnet = tvac;

	if (p->exit_area > 0 && !((tnet = raw_net_thrust(d, p, t, 0.0)) > 0))
		tnet = 0;
	return tnet - m * model_gravity(&d->md, 0.0);
}

/* A step that left the pad (from rest at 't0', 'y0', 'f0', 'x0', 'h0', 'k0' to *t, y,
 * moving up: an RK4 step whose liftoff falls in its last half ends at h = 0 with v > 0)
 * crossed the liftoff: where the thrust first exceeds the weight the pad lets go, a kink
 * in the right-hand side (the acceleration leaves 0 with the thrust's rate). The step is
 * taken again to that time (bisected on pad_force, a closed form in the time) with the
 * pad holding the vehicle throughout (on_pad 2), so the flight leaves the pad at a step
 * boundary. Returns 1 if it took the step again, 0 if not (a liftoff at a piece's start,
 * or not by thrust), -1 if the step taken again failed. */
static int liftoff_cut(struct drive *d, const struct phase *p, double *t, double *y, double *f, struct aux *x,
                       double *h, double t0, const double *y0, const double *f0, const struct aux *x0, double h0,
                       double t_base, unsigned long long *k, unsigned long long k0)
{
	double a = t0, b = *t, tc;
	int i, rc;

	if (!(pad_force(d, p, a) < 0) || !(pad_force(d, p, b) > 0))
		return 0;
	for (i = 0; i < 200 && b - a > 4e-16 * max2(1.0, fabs(b)); i++) {
		double m = 0.5 * (a + b);

		if (pad_force(d, p, m) > 0)
			b = m;
		else
			a = m;
	}
	tc = b;
	if (!(tc > t0 + 1e-9 * (*t - t0)) || !(tc < *t - 1e-9 * (*t - t0)))
		return 0;
	d->md.on_pad = 2;
	rc = retake(d, p, t, y, f, x, h, t0, y0, f0, x0, h0, tc, t_base, k, k0);
	d->md.on_pad = 1;
	return rc < 0 ? -1 : 1;
}

/* After a step that pinned a segment to land on 'knot' ('mach', jerk 'jerk'): if it did
 * ('on_knot': it was not cut short before it), put its end on the knot (land_on_knot);
 * then unpin. A step that ended past the knot by more than land_on_knot lets pass, or
 * that could not be put on it, takes the right-hand side there afresh from the tables
 * (its own was the pinned segment's); one that ended past it by a negligible miss keeps
 * it (the difference is the kink's, over the miss). Returns 1 if the step ends on the
 * knot (to within a negligible miss). */
static int land_unpin(struct drive *d, const struct phase *p, double *t, double *y, double *f, struct aux *x,
                      const double *f0, const struct aux *x0, int on_knot, double knot, int mach, double jerk)
{
	const int landed = on_knot && d->o->method == AP_METHOD_DOPRI5 ? land_on_knot(d, t, y, f, x, f0, x0, knot,
	                                                                             mach, jerk)
	                                                               : -1;

	if (holds_unpin(d, y, x) && landed < 0)
		end_rhs(d, p, *t, y, f, x);
	return landed >= 0;
}

/* Integrate phase 'i' from (t, y, f) to its end, t_stop, or the end of the flight.
 * '*h' is DOPRI5's step to try, kept from one piece of a stage to the next; 'fresh' (a
 * stage's first piece, or the coast) starts it afresh. Returns 1 when the flight has
 * ended, 0 at the phase's end, -1/-2 on errors. */
static int run_phase(struct drive *d, size_t i, double *t, double *y, double *f, struct aux *x, double t_stop,
                     double *h, int fresh)
{
	const struct phase *p = &d->ph[i];
	const double t_lim = min2(p->t_end, t_stop), t_base = *t;
	const size_t stage = p->stage;
	unsigned long long k = 0;
	int rc;

	if (d->o->method != AP_METHOD_DOPRI5)
		*h = d->o->dt;
	else if (!(*h > 0))
		*h = dopri5_initial_step(&d->md, p, *t, y, f, d->o), d->first_step = 1;
	else if (fresh) /* an ignition or burnout: the acceleration jumps, its smoothness does not */
		*h = max2(dopri5_initial_step(&d->md, p, *t, y, f, d->o), 0.5 * *h), d->first_step = 1;
	if (d->full)
		sample_all(d, *t, y, x, 1);
	while (*t < t_lim) {
		double t0 = *t, y0[NY], f0[NY], h0 = *h, tk, knot;
		unsigned long long k0 = k;
		struct aux x0;
		int mach;

		double t_to = t_lim, kp = NAN, kj = 0;
		int mp = 0, on_knot, landed = 0;

		if (d->knots) {
			double w = d->o->method == AP_METHOD_DOPRI5 ? *h : t_base + (double)(k + 1) * d->o->dt - t0;

			memcpy(y0, y, sizeof y0), memcpy(f0, f, sizeof f0), x0 = *x;
			t_to = min2(t_lim, knot_ahead(d, p, t0, y, f, x, min2(w, t_lim - t0), &kp, &mp, &kj));
		}
		if (t_to < t_lim && d->o->method == AP_METHOD_DOPRI5)
			holds_pin(d, p, mp, kp, y, f, x, t_to - t0);
		if (take_step(d, p, t, y, f, x, h, t_to, t_base, &k) != 0)
			return RC_NONFINITE;
		on_knot = t_to < t_lim && *t == t_to;
		if (d->hs.pin_a || d->hs.pin_c || d->md.pin_atm)
			landed = land_unpin(d, p, t, y, f, x, f0, &x0, on_knot, kp, mp, kj);
		if (on_knot)
			k = k0; /* on the predicted knot; rk4: the fixed step's grid point is still ahead */
		if (d->knots && p->exit_area > 0 && (rc = clamp_cut(d, p, t, y, f, x, h, t0, y0, f0, &x0, h0, t_base, &k, k0)) != 0) {
			if (rc < 0)
				return RC_NONFINITE;
			on_knot = landed = 0;
		}
		if (d->knots && d->md.on_pad == 1 && !(y0[Y_H] > 0) && y0[Y_V] == 0 && (y[Y_H] > 0 || y[Y_V] > 0) &&
		    (rc = liftoff_cut(d, p, t, y, f, x, h, t0, y0, f0, &x0, h0, t_base, &k, k0)) != 0) {
			if (rc < 0)
				return RC_NONFINITE;
			on_knot = landed = 0;
		}
		/* knot_cut only when the step left a table segment (else it has nothing to cut at),
		 * other than across the knot it landed on */
		if (d->knots && (d->md.ia != d->ia_end || d->md.ic != d->ic_end) &&
		    !(landed && only_across(d, kp, mp)) &&
		    !isnan(tk = knot_cut(d, f0, f, &x0, x, on_knot && !mp ? kp : NAN, on_knot && mp ? kp : NAN,
		                         &knot, &mach, &kj))) {
			/* take the step again, to the knot: its state there is the integrator's own */
			if (d->o->method == AP_METHOD_DOPRI5)
				holds_pin(d, p, mach, knot, y0, f0, &x0, tk - t0);
			if (retake(d, p, t, y, f, x, h, t0, y0, f0, &x0, h0, tk, t_base, &k, k0) < 0)
				return RC_NONFINITE;
			if (d->hs.pin_a || d->hs.pin_c || d->md.pin_atm)
				land_unpin(d, p, t, y, f, x, f0, &x0, 1, knot, mach, kj);
			d->skip_h = mach ? NAN : knot;
			d->skip_m = mach ? knot : NAN;
		} else if (on_knot) {
			d->skip_h = mp ? NAN : kp;
			d->skip_m = mp ? kp : NAN;
		} else {
			d->skip_h = d->skip_m = NAN;
		}
		d->first_step = 0; /* the piece's first step is done, cuts and all */
		d->r->steps++;
		if (p->exit_area > 0)
			net_thrust_watch(d, p, t0, *t, y);
		if (step_events_at(d, y, x)) {
			if (d->ledger)
				ledger_after(d, x->mach, 1);
			return (rc = trace_step(d, stage, d->r->t_end, 1)) != 0 ? rc : 1;
		}
		if (d->ledger)
			ledger_after(d, x->mach, 0);
		if ((rc = trace_step(d, stage, *t, 0)) != 0)
			return rc;
		d->cur ^= 1;
		if (ended_aloft(d, p->stage == d->n, d->airborne, d->md.uniform, y[Y_H], y[Y_V]))
			return (rc = trace_step(d, stage, *t, 1)) != 0 ? rc : 1;
		if (d->r->steps + d->r->rejected >= d->poll_at && (rc = poll(d, d->r->steps + d->r->rejected)) != 0)
			return rc;
	}
	if (*t >= t_stop) {
		d->r->end = stop_reason(d->o);
		return (rc = trace_step(d, stage, *t, 1)) != 0 ? rc : 1;
	}
	return 0;
}

static void result_init(struct ap_flight_result *r, size_t nstages)
{
	size_t i;

	memset(r, 0, sizeof *r);
	r->nstages = nstages;
	r->t_karman_up = r->t_karman_down = NAN;
	r->t_impact = r->v_impact = NAN;
	for (i = 0; i < AP_MAX_STAGES; i++) {
		r->burnout[i].t = r->burnout[i].h = r->burnout[i].v = NAN;
		r->stage_dv[i] = NAN;
		r->budget[i] = (struct ap_dv_budget){ NAN, NAN, NAN, NAN, NAN };
		r->backpressure[i] = (struct ap_backpressure){ NAN, NAN, NAN, 0, 0, NAN, NAN, 0, NAN, NAN, NAN };
	}
}

/* One side's maximum into the result's fields; NAN for a side never flown ('valid' 0). */
static void put_extreme(const struct extreme *e, int valid, double *v, double *t, double *h)
{
	int ok = valid && isfinite(e->best);

	*v = ok ? e->best : NAN;
	*t = ok ? e->t : NAN;
	if (h)
		*h = ok ? e->h : NAN;
}

static void result_finish(struct drive *d)
{
	struct ap_flight_result *r = d->r;
	const struct extreme *up = d->res[SIDE_UP], *dn = d->res[SIDE_DOWN];
	double prev = 0;
	size_t i;

	side_flush(d);
	r->h_max = d->h_max;
	r->t_h_max = d->t_h_max;
	r->apogee = d->apogee;
	r->t_apogee = d->t_apogee;
	/* AP_UNTIL_APOGEE tracks no maxima (flight.h): NAN, though Euler's fast path keeps
	 * some on the way (unrefined) */
	put_extreme(&up[X_MACH], d->airborne && d->full, &r->mach_max_up, &r->t_mach_max_up, &r->h_mach_max_up);
	put_extreme(&dn[X_MACH], d->descended, &r->mach_max_down, &r->t_mach_max_down, &r->h_mach_max_down);
	put_extreme(&up[X_Q], d->airborne && d->full, &r->q_max_ascent, &r->t_q_max_ascent, &r->h_q_max_ascent);
	put_extreme(&dn[X_Q], d->descended, &r->q_max_descent, &r->t_q_max_descent, &r->h_q_max_descent);
	put_extreme(&up[X_ACCEL], d->airborne && d->full, &r->accel_max_ascent_g0, &r->t_accel_max_ascent,
	            &r->h_accel_max_ascent);
	put_extreme(&dn[X_ACCEL], d->descended, &r->accel_max_descent_g0, &r->t_accel_max_descent,
	            &r->h_accel_max_descent);
	r->rhs_evals = d->md.evals;
	for (i = 0; i < r->nstages && !isnan(r->burnout[i].v); i++) {
		r->stage_dv[i] = r->burnout[i].v - prev;
		prev = r->burnout[i].v;
	}
	if (r->end == AP_END_ESCAPE)
		r->apogee = r->t_apogee = NAN;
}

/* The last state into r->final: the launch point's latitude and longitude (a vertical
 * flight never leaves it), the impact's or the apogee's state where the flight stopped
 * at one, else the last step's 'y'. */
static void final_state(const struct drive *d, struct ap_flight_result *r, const double *y)
{
	const struct ap_launch *L = &d->v->launch;
	double h = y[Y_H], v = y[Y_V];

	if (r->end == AP_END_IMPACT)
		h = 0, v = -r->v_impact;
	else if (r->end == AP_END_APOGEE)
		h = r->apogee, v = 0;
	r->final = (struct ap_final_state){ r->t_end, h, fabs(v), v, L->latitude_deg, L->longitude_deg, 0 };
	r->orbit_final = r->orbit_reached = (struct ap_orbit_elems){ NAN, NAN, NAN, NAN, NAN };
	r->t_orbit = r->impact_latitude_deg = r->impact_longitude_deg = r->impact_downrange_m = NAN;
	for (size_t i = 0; i < AP_MAX_STAGES; i++) {
		r->orbit_burnout[i] = r->orbit_final;
		r->steering_loss[i] = NAN;
	}
}

/* The burnout at (t, y) that ends piece 'p': the stage's results and its delta-v budget.
 * The ideal delta-v is v_e ln(m_ignition / m_burnout): for a constant burn (one piece)
 * v_e = thrust / mass flow, the paper's arithmetic; for a curve v_e = I_total / m_prop. */
static void burnout(struct drive *d, const struct phase *p, double t, const double *y, const double *y_ign)
{
	const size_t i = p->stage;
	const struct ap_stage *st = &d->v->stage[i];
	const struct ap_curve *c = st->motor.curve;
	struct ap_dv_budget *b = &d->r->budget[i];

	d->r->burnout[i] = (struct ap_burnout){ t, y[Y_H], y[Y_V] };
	if (!c || c->constant) {
		double m1 = p->m_start - p->mdot * (p->t_end - p->t_start);

		b->ideal = p->thrust / p->mdot * log(p->m_start / m1);
	} else {
		b->ideal = c->total_impulse / st->motor.m_prop * log(d->m_ign[i] / (d->m_ign[i] - st->motor.m_prop));
	}
	if (!d->full) { /* AP_UNTIL_APOGEE integrates no losses */
		b->gravity_loss = b->drag_loss = b->pressure_loss = NAN;
	} else {
		b->gravity_loss = y[Y_LG] - y_ign[Y_LG];
		b->drag_loss = y[Y_LD] - y_ign[Y_LD];
		b->pressure_loss = y[Y_LP] - y_ign[Y_LP];
	}
	b->achieved = y[Y_V] - y_ign[Y_V];
}

/* The status and message of a flight that stopped with 'rc' (< 0) at 't'. */
static enum ap_status flight_error(const struct drive *d, int rc, double t, struct ap_diag *diag)
{
	switch (rc) {
	case RC_NOMEM:
		return ap_diag_set(diag, AP_ENOMEM, "out of memory growing the flight trace");
	case RC_TRACE_FULL:
		return ap_diag_set(diag, AP_EINVAL, "the flight trace would hold more than %d samples (at t = %g s); "
		                   "sample less often", AP_TRACE_MAX_POINTS, t);
	case RC_BUDGET:
		return ap_diag_set(diag, AP_ESIM, "the flight used its budget of %llu steps (--max-steps) at t = %g s "
		                   "without ending; take a longer step or raise --max-steps", d->budget, t);
	case RC_CANCEL:
		return ap_diag_set(diag, AP_ECANCEL, "cancelled at t = %g s", t);
	}
	return ap_diag_set(diag, AP_ESIM, "the state stopped being finite at t = %g s", t);
}

/* Integrate every piece of the flight from the start; 'ph' holds 'np' pieces. Returns as
 * run_phase, or RC_IGNITION after ignition_check filled 'diag'. */
static int run_pieces(struct drive *d, const struct phase *ph, size_t np, double *t, double *y, double *f,
                      struct aux *x, struct ap_diag *diag)
{
	const struct ap_flight_opts *o = d->o;
	double y_ign[NY] = { 0 }, h = 0;
	size_t k;
	int rc = 0;

	for (k = 0; k < np && rc == 0; k++) {
		const struct phase *p = &ph[k];
		int fresh = k == 0 || ph[k - 1].stage != p->stage;

		if (fresh) {
			memcpy(y_ign, y, sizeof y_ign);
			if (ignition_check(d, p, *t, y[Y_H], diag) != AP_OK)
				return RC_IGNITION;
		}
		if (o->method == AP_METHOD_EULER && !d->trace && !d->ledger && !(p->exit_area > 0) && !d->md.uniform)
			rc = run_phase_euler(d, k, t, y, f, x, d->t_stop);
		else
			rc = run_phase(d, k, t, y, f, x, d->t_stop, &h, fresh);
		if (rc == 0 && p->stage < d->n) { /* a knot, or a burnout: the next stage ignites at once */
			if (p->last)
				burnout(d, p, *t, y, y_ign);
			rhs(&d->md, &ph[k + 1], *t, y, f, x, NULL);
		}
	}
	return rc;
}

/* The flight's pieces: a stack buffer for the usual few, else the heap. */
#define PHASES_ON_STACK 64

enum ap_status ap_flight_run(const struct ap_vehicle *v, const struct ap_atmos *atm,
                             const struct ap_aero *aero, const struct ap_flight_opts *opts,
                             struct ap_flight_result *r, struct ap_trace *trace,
                             struct ap_diag *diag)
{
	return ap_flight_run_ledger(v, atm, aero, opts, r, trace, NULL, diag);
}

/* The ledger's last words on a flight that stopped at 't' with 'rc' (1 ended, < 0 an
 * error) in state 'y': the budget's span, and every span still open closed there. */
static void ledger_finish(struct drive *d, int rc, double t, const double *y)
{
	const struct ap_flight_result *r = d->r;
	double te = rc == 1 ? r->t_end : t, he = rc == 1 ? r->final.altitude_m : y[Y_H];

	if (rc == RC_BUDGET)
		ap_validity_open(d->ledger, AP_VALID_STEP_BUDGET, t, y[Y_H], (double)d->budget, NAN, 0);
	ap_validity_close_all(d->ledger, te, fmax(he, 0.0));
}

enum ap_status ap_flight_run_ledger(const struct ap_vehicle *v, const struct ap_atmos *atm,
                                    const struct ap_aero *aero, const struct ap_flight_opts *opts,
                                    struct ap_flight_result *r, struct ap_trace *trace,
                                    struct ap_validity *ledger, struct ap_diag *diag)
{
	struct phase stack_ph[PHASES_ON_STACK], *ph = stack_ph;
	struct drive d;
	double t = 0, y[NY] = { 0, 0, 0, 0, 0 }, f[NY];
	const double t_stop = fmin(opts->t_max, AP_FLIGHT_T_CAP);
	struct aux x;
	enum ap_status st = AP_OK;
	size_t i, np;
	int rc = 0;

	if ((st = ap_flight_opts_check(opts, diag)) != AP_OK)
		return st;
	if (ledger)
		ap_validity_init(ledger);
	if (ap_vehicle_is_3dof(v) || v->body || v->nstages == 0) /* the 3-DOF model's: flight3.c */
		return ap_flight3_run_ledger(v, atm, aero, opts, r, trace, ledger, diag);
	if (v->nstages < 1 || v->nstages > AP_MAX_STAGES)
		return ap_diag_set(diag, AP_EINVAL, "a vehicle needs 1 to %d stages", AP_MAX_STAGES);
	if (opts->cancel && *opts->cancel)
		return ap_diag_set(diag, AP_ECANCEL, "cancelled");
	np = count_phases(v);
	if (np > PHASES_ON_STACK && !(ph = malloc(np * sizeof *ph)))
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for the %zu pieces of the flight", np);
	result_init(r, v->nstages);
	memset(&d, 0, sizeof d);
	np = build_phases(v, ph, d.m_ign, d.peak);
	d.md = (struct model){ atm, aero->cd, opts->drag ? 0.5 * v->ref_area * opts->drag_scale : 0.0, opts->gravity != AP_GRAVITY_INVERSE_SQUARE,
	                       opts->gravity == AP_GRAVITY_NONE ? 0.0 : AP_G0, 1, 0, 0, 0, NULL, 0, 0 };
	d.md.cd_tab = &d.md.cd; /* hold_find's: the Euler loop's copy of the model keeps it, so the copy's own
	                           address is never taken and it stays in registers */
	holds_init(&d.hs, &d.md);
	d.ph = ph, d.n = v->nstages, d.v = v, d.o = opts, d.r = r, d.trace = trace;
	d.t_stop = t_stop;
	d.budget = opts->max_steps ? opts->max_steps : AP_FLIGHT_MAX_STEPS;
	d.poll_at = POLL_STEPS < d.budget ? POLL_STEPS : d.budget;
	d.apogee = d.t_apogee = NAN;
	d.knots = opts->method != AP_METHOD_EULER;
	d.full = opts->until != AP_UNTIL_APOGEE;
	d.skip_h = d.skip_m = NAN;
	d.ledger = ledger;
	if (ledger)
		ap_validity_limits_get(&d.lim, atm, aero, opts->drag);
	for (i = 0; i < NX; i++) {
		d.tr[i] = (struct tracker){ -INFINITY, NAN, NAN, 0, 0 };
		d.res[SIDE_UP][i] = d.res[SIDE_DOWN][i] = (struct extreme){ -INFINITY, NAN, NAN };
	}
	if (trace) {
		trace->n = 0;
		trace->three_dof = 0;
		d.trace_dt = opts->trace_interval > 0 ? opts->trace_interval
		                                      : opts->method == AP_METHOD_DOPRI5 ? 0.1 : opts->dt;
	}
	rhs(&d.md, &ph[0], t, y, f, &x, NULL);
	d.ia_end = d.md.ia, d.ic_end = d.md.ic;
	if (trace) { /* the first sample, at t = 0 */
		d.sg[1] = (struct seg){ 0, 0, { 0, 0 }, { 0, 0 }, { f[0], f[1] }, { f[0], f[1] }, { { 0 } }, { 0 }, { 0 },
		                        0, AP_METHOD_EULER, &ph[0] };
		if ((rc = trace_at(&d, &d.sg[1], 0, 0)) != 0)
			goto out;
		d.trace_next = d.trace_dt, d.trace_k = 1;
	}
	rc = run_pieces(&d, ph, np, &t, y, f, &x, diag);
	if (rc < 0) {
		if (ledger && rc != RC_IGNITION)
			ledger_finish(&d, rc, t, y);
		goto out;
	}
	if (r->end != AP_END_IMPACT && r->end != AP_END_APOGEE)
		r->t_end = t;
	result_finish(&d);
	final_state(&d, r, y);
	if (ledger)
		ledger_finish(&d, 1, t, y);
	if (opts->method != AP_METHOD_DOPRI5 && opts->dt > r->t_end && r->t_end > 0)
		st = ap_diag_set(diag, AP_EINVAL, "time step %g s is longer than the whole flight (%g s): no step "
		                 "of it is resolved", opts->dt, r->t_end);
out:
	if (rc == RC_IGNITION)
		st = AP_EINVAL; /* the motor's exit area: bad input (ignition_check) */
	else if (rc < 0)
		st = flight_error(&d, rc, t, diag);
	if (ph != stack_ph)
		free(ph);
	return st;
}

double ap_flight_pilot_dt(const struct ap_flight_opts *o)
{
	return fmax(o->dt, fmin(0.1, fmin(o->t_max, AP_FLIGHT_T_CAP) / 100));
}

/* A pilot flight's own budget: a few tens of milliseconds of flying. */
#define PILOT_STEPS 2000000ULL

enum ap_status ap_flight_estimate(const struct ap_vehicle *v, const struct ap_atmos *atm,
                                  const struct ap_aero *aero, const struct ap_flight_opts *opts,
                                  double *steps, unsigned long long *pilot_steps, struct ap_diag *diag)
{
	struct ap_flight_opts o = *opts;
	struct ap_flight_result r;
	enum ap_status st;
	double ratio;
	int tries;

	if ((st = ap_flight_opts_check(opts, diag)) != AP_OK)
		return st;
	o.max_steps = PILOT_STEPS;
	o.trace_interval = 0;
	if (o.method == AP_METHOD_DOPRI5) {
		o.rtol = fmax(o.rtol, 1e-6);
		o.atol *= o.rtol / opts->rtol; /* the same ratio as rtol (o.rtol >= opts->rtol) */
		ratio = pow(o.rtol / opts->rtol, 0.2);
		st = ap_flight_run(v, atm, aero, &o, &r, NULL, diag);
	} else {
		/* 0.1 s (ten times the paper's step: the paper's flight lasts 1,197 s instead of
		 * 1,198 s, so its steps come out 0.1 % low), or coarser by 100 each time the pilot
		 * runs out of steps (a flight to AP_FLIGHT_T_CAP takes 10^7 steps of 0.1 s) */
		o.dt = ap_flight_pilot_dt(&o);
		for (tries = 0; tries < 4; tries++, o.dt = fmin(o.dt * 100, fmin(o.t_max, AP_FLIGHT_T_CAP) / 100)) {
			st = ap_flight_run(v, atm, aero, &o, &r, NULL, diag);
			if (st != AP_ESIM || r.steps < PILOT_STEPS)
				break;
		}
		ratio = o.dt / opts->dt;
	}
	if (st != AP_OK)
		return st;
	*steps = (double)(r.steps + r.rejected) * ratio;
	if (pilot_steps)
		*pilot_steps = r.steps + r.rejected;
	return AP_OK;
}
