/* flight.h: one vertical flight of a vehicle through an atmosphere: the paper's explicit
 * Euler integration (or RK4, DOPRI5), the flight's events (burnouts, Karman line, apogee,
 * impact; the ascent's and the descent's maxima of Mach, dynamic pressure and
 * acceleration) and, only when asked for, a sampled trace of the state. */
#ifndef AP_FLIGHT_H
#define AP_FLIGHT_H

#include <signal.h>
#include <stddef.h>

#include "atmos.h"
#include "model.h"
#include "status.h"
#include "validity.h"
#include "vehicle.h"

/* A flight left to run "until impact" stops at this time all the same (about 11.6 days),
 * so a vehicle on a very long ellipse cannot run forever. */
#define AP_FLIGHT_T_CAP 1.0e6 /* s */

/* The default step budget of one flight (ap_flight_opts.max_steps 0). The paper's flight
 * takes 119,828 Euler steps at dt 0.01 s and about 1.2 million at 0.001 s; a budget of
 * 10^8 is dt 1e-5 s on it, a few seconds of Euler, so no sensible run reaches it. */
#define AP_FLIGHT_MAX_STEPS 100000000ULL

/* The tightest relative tolerance dopri5 accepts. Double precision resolves about
 * 2.2e-16 of a value, and the error estimate is a difference of seven stages each
 * rounded at that level, so below some 50 epsilons the controller chases rounding noise
 * and shrinks the step without end; 1e-14 (45 epsilons) is the last decade it can
 * deliver. */
#define AP_FLIGHT_RTOL_MIN 1e-14

/* The shortest trace interval (s) and the most samples a trace may hold (96 bytes each:
 * 384 MB, some 1.2 GB of CSV with the force columns, 190 bytes a row typically): a trace
 * larger than that is refused, not grown. */
#define AP_TRACE_INTERVAL_MIN 1e-4
#define AP_TRACE_MAX_POINTS 4000000

enum ap_gravity {
	AP_GRAVITY_INVERSE_SQUARE, /* g0 (Re / (Re + h))^2, the paper's model */
	AP_GRAVITY_UNIFORM,        /* g0 at every altitude (for closed-form checks) */
	AP_GRAVITY_NONE            /* no gravity at all (closed forms such as Tsiolkovsky's);
	                              nothing brings the vehicle down: give a t_max */
};

enum ap_end {
	AP_END_IMPACT,     /* returned to h <= 0 */
	AP_END_T_MAX,      /* reached the caller's t_max */
	AP_END_T_CAP,      /* reached AP_FLIGHT_T_CAP without an impact */
	AP_END_ESCAPE,     /* coasting upward faster than the escape speed */
	AP_END_NO_LIFTOFF, /* thrust never exceeded weight: the vehicle stayed on the pad */
	AP_END_APOGEE,     /* stopped at the apogee, as asked (AP_UNTIL_APOGEE) */
	AP_END_ORBIT,      /* 3-DOF: coasting on an orbit whose perigee is at or above
	                      opts.orbit_altitude, stopped at its first apogee (the apogee
	                      and its time are that orbit's); with a t_max the flight flies on */
	AP_END_ORBIT_LOW   /* 3-DOF: coasting on a closed orbit clear of the ground whose
	                      perigee is below opts.orbit_altitude, stopped at its first apogee
	                      (drag may bring it down, over more orbits than a flight flies);
	                      with a t_max the flight flies on */
};

/* How far a flight is flown. */
enum ap_until {
	AP_UNTIL_IMPACT,   /* to the ground (or t_max): every event and maximum (the default) */
	AP_UNTIL_APOGEE    /* to the first apogee only, with no maxima tracked: what a sweep's
	                      points need (apogee, its time); the later events, the descent, the
	                      loss integrals and the maxima of Mach, q and acceleration are NAN
	                      (end AP_END_APOGEE). The apogee, its time and the burnouts are the
	                      whole flight's to the bit. Euler's fast path (no trace, no exit
	                      area) integrates the losses and keeps its trackers on the way all
	                      the same (it costs no more), and reports them as NAN too */
};

enum ap_method {
	AP_METHOD_EULER,   /* the paper's: a from the state, v += a dt, h += v dt (new v) */
	AP_METHOD_RK4,     /* classical fourth-order Runge-Kutta, fixed step */
	AP_METHOD_DOPRI5   /* Dormand-Prince 5(4), adaptive step, dense output */
};

struct ap_flight_opts {
	enum ap_method method;
	double dt;              /* s, the fixed step of euler and rk4, > 0 */
	double rtol, atol;      /* dopri5: relative and absolute (m, m/s) tolerances, > 0 */
	double t_max;           /* s, > 0; INFINITY runs until impact */
	int drag;               /* 0 turns drag off */
	enum ap_gravity gravity;
	double trace_interval;  /* s between trace samples (0: every step of a fixed-step
	                           method, 0.1 s for dopri5); used with a trace */
	volatile sig_atomic_t *cancel; /* set (by a signal handler) to stop the flight and any
	                                  study flying it with AP_ECANCEL; NULL: never */
	unsigned long long max_steps;  /* step budget (accepted plus rejected steps); more is
	                                  AP_ESIM naming it; 0: AP_FLIGHT_MAX_STEPS */
	enum ap_until until;           /* AP_UNTIL_IMPACT (0, the default) or AP_UNTIL_APOGEE */
	const struct ap_table *wind;   /* 3-DOF: wind against altitude (m): east and north
	                                  components (m/s); NULL or empty: still air */
	double drag_scale;             /* drag x this (a dispersion's cd_scale x density_scale);
	                                  default 1 */
	double orbit_altitude;         /* m, 3-DOF: the osculating perigee altitude at or above
	                                  which the flight is in orbit (default AP_KARMAN) */
};

/* A stage's delta-v budget: ideal (Tsiolkovsky, v_e ln(m_ignition / m_burnout) with
 * v_e = vacuum thrust / mass flow) = achieved + gravity loss + drag loss + pressure loss. */
struct ap_dv_budget {
	double ideal;         /* m/s */
	double gravity_loss;  /* m/s, the integral of g over the burn */
	double drag_loss;     /* m/s, the integral of D/m over the burn */
	double pressure_loss; /* m/s, the integral of (T_vac - T) / m over the burn: p_a A_e / m
	                         where the net thrust stays positive; 0 without an exit area */
	double achieved;      /* m/s, burnout speed minus ignition speed */
};

/* What back-pressure did to one stage's burn (only with a nozzle exit area). The net
 * thrust T_vac - p_a A_e is clamped at 0: a nozzle does not pull. A stage that would
 * ignite with p_a A_e at or above its peak vacuum thrust is an error (AP_ESIM); one
 * whose net thrust is clamped while the vacuum thrust is at least 5 % of its peak (say
 * a slow start low in the atmosphere) is flown and recorded here, for a warning. */
struct ap_backpressure {
	double p_ignition;  /* Pa, ambient pressure at ignition; NAN without an exit area or
	                       when the stage never ignited */
	double back_ignition; /* N, p_a A_e at ignition (NAN as p_ignition) */
	double vac_ignition;  /* N, the vacuum thrust at ignition (NAN as p_ignition) */
	int clamped;          /* 1: the net thrust was clamped at 0 while the vacuum thrust was
	                         at least 5 % of its peak */
	int at_ignition;      /* 1: clamped so from ignition on */
	double t_positive;    /* s, where the net thrust first turned positive after such a
	                         clamp; NAN if it never was clamped or never turned positive */
	double h_positive;    /* m, the altitude there (NAN with t_positive) */
	int later;            /* 1: clamped again after it had turned positive (a dip of the
	                         vacuum thrust later in the burn) */
	double t_later;       /* s, where the first such later clamp began (NAN without one) */
	double h_later;       /* m, the altitude there */
	double t_later_end;   /* s, where the net thrust last turned positive after a later
	                         clamp; NAN without one or if it stayed clamped to burnout */
};

struct ap_burnout {
	double t; /* s   (NAN when the flight ended before this burnout) */
	double h; /* m   */
	double v; /* m/s */
};

/* An osculating orbit (two-body, the planet's mu); NAN where not flown. */
struct ap_orbit_elems {
	double sma_m;           /* semi-major axis (m); negative for a hyperbola */
	double eccentricity;
	double perigee_alt_m;   /* m above the planet's radius */
	double apogee_alt_m;    /* m; INFINITY for an open orbit */
	double inclination_deg; /* to the equator, 0..180 */
};

/* The flight's last state (at impact, the apogee it stopped at, or t_max). */
struct ap_final_state {
	double t_s;
	double altitude_m;
	double speed_mps;          /* air-relative */
	double vertical_speed_mps;
	double latitude_deg, longitude_deg;
	double downrange_m;        /* great-circle distance from the launch point */
};

/* Every event below that did not happen in the flight (the flight ended first, or the
 * vehicle never left the pad or never came down) is NAN, never 0 or the last state. */
struct ap_flight_result {
	size_t nstages;
	double apogee;          /* m, the highest altitude at the (highest) apogee, where the vertical
	                           velocity turns from up to down; NAN if it never did (t_max before
	                           the apogee, escape, no lift-off) */
	double t_apogee;        /* s; NAN with 'apogee' */
	double h_max;           /* m, the highest altitude reached (always set; 0 on the pad) */
	double t_h_max;         /* s */
	double t_karman_up;     /* s, first time at or above 100 km; NAN if never */
	double t_karman_down;   /* s, first time back below 100 km; NAN if never */
	double t_impact;        /* s, return to h <= 0; NAN if none */
	double v_impact;        /* m/s, speed at impact; NAN if none */
	/* Maxima of Mach number, dynamic pressure 1/2 rho v^2 and |acceleration| on the ascent
	 * (lift-off until the vertical velocity turns down) and on the descent (after that),
	 * located inside steps too; NAN (time and altitude too) for a part never flown. */
	double mach_max_up;     /* highest Mach number while climbing */
	double t_mach_max_up;   /* s */
	double h_mach_max_up;   /* m */
	double mach_max_down;   /* highest Mach number while falling */
	double t_mach_max_down; /* s */
	double h_mach_max_down; /* m */
	double q_max_ascent;    /* Pa */
	double t_q_max_ascent;  /* s */
	double h_q_max_ascent;  /* m */
	double q_max_descent;   /* Pa */
	double t_q_max_descent; /* s */
	double h_q_max_descent; /* m */
	double accel_max_ascent_g0;  /* highest |acceleration| on the ascent, in g0 */
	double t_accel_max_ascent;   /* s */
	double h_accel_max_ascent;   /* m */
	double accel_max_descent_g0; /* in g0 */
	double t_accel_max_descent;  /* s */
	double h_accel_max_descent;  /* m */
	struct ap_burnout burnout[AP_MAX_STAGES];
	double stage_dv[AP_MAX_STAGES]; /* m/s, burnout speed minus the previous burnout's */
	struct ap_dv_budget budget[AP_MAX_STAGES];
	struct ap_backpressure backpressure[AP_MAX_STAGES];
	unsigned long long steps;       /* integration steps accepted */
	unsigned long long rejected;    /* dopri5 steps rejected by the error control */
	unsigned long long rhs_evals;   /* right-hand-side evaluations: the integrator's and the
	                                   event locator's (not the trace's) */
	enum ap_end end;
	double t_end;           /* s, time of the last state */
	struct ap_final_state final;
	/* 3-DOF (three_dof 1; a 1-D flight leaves them NAN): the osculating orbit at each
	 * burnout and at the end, the first time the perigee reached opts.orbit_altitude
	 * (and that orbit), the impact point, each burn's steering loss (m/s: the integral of
	 * (T_vac/m)(1 - cos) of the angle between thrust and velocity). For a 3-DOF flight
	 * burnout[].v, the budgets and stage_dv are in inertial speed. */
	int three_dof;
	struct ap_orbit_elems orbit_burnout[AP_MAX_STAGES];
	struct ap_orbit_elems orbit_final;
	struct ap_orbit_elems orbit_reached;
	double t_orbit;         /* s; NAN if never */
	double impact_latitude_deg, impact_longitude_deg, impact_downrange_m;
	double steering_loss[AP_MAX_STAGES];
};

struct ap_trace_point {
	double t;     /* s */
	double h;     /* m */
	double v;     /* m/s */
	double a_g0;  /* acceleration in units of g0 */
	double mach;
	double m;     /* kg */
	double thrust; /* N, net thrust: the vacuum thrust less p_a A_e, never below 0 */
	double drag;  /* N, the drag force's magnitude (opposing the velocity) */
	double q;     /* Pa, dynamic pressure */
	double rho;   /* kg/m^3, air density */
	double cd;    /* drag coefficient */
	int stage;    /* burning stage 1..n, 0 once the last has burnt out */
	/* 3-DOF only (0 in a 1-D trace): */
	double speed;          /* m/s, air-relative speed */
	double v_inertial;     /* m/s, inertial speed */
	double latitude_deg, longitude_deg;
	double downrange;      /* m, great-circle distance from the launch point */
	double flight_path_angle_deg; /* of the ground-relative velocity, above the horizontal */
	double heading_deg;    /* of the ground-relative velocity, from north clockwise */
};

struct ap_trace {
	int three_dof;            /* the 3-DOF columns are filled */
	size_t n, cap;
	struct ap_trace_point *p; /* owned; ap_trace_free releases it */
};

/* Fill 'o' with the paper's settings: Euler, dt 0.01 s, until impact, drag,
 * inverse-square; dopri5 tolerances rtol 1e-9, atol 1e-6. */
void ap_flight_opts_default(struct ap_flight_opts *o);

/* Check 'o' (dt and t_max finite/positive, dt no longer than the flight may last, rtol
 * >= AP_FLIGHT_RTOL_MIN, trace_interval 0 or >= AP_TRACE_INTERVAL_MIN); AP_EINVAL names
 * the bad value. ap_flight_run checks too; this lets a caller validate before a long study. */
enum ap_status ap_flight_opts_check(const struct ap_flight_opts *o, struct ap_diag *diag);

/* Fly 'v' through 'atm'. A stage's thrust is its motor's constant average (no curve, or
 * a constant one: the paper's arithmetic exactly) or its thrust curve, with the mass
 * following the delivered impulse; every method steps exactly onto each curve point
 * (a knot, where the thrust's slope jumps) as onto each burnout. With a nozzle exit area
 * the thrust is T_vac - p_a(h) A_e, clamped at 0 (see struct ap_backpressure). The drag
 * table is 'aero'; the results go to 'r'. 'trace' may be NULL (no
 * trace is kept, nothing is allocated); otherwise it is emptied and filled with a sample
 * every opts->trace_interval. Returns AP_EINVAL for bad options (also a fixed step longer
 * than the whole flight, and a trace beyond AP_TRACE_MAX_POINTS), AP_ENOMEM if the trace
 * cannot grow, AP_ESIM if the state stops being finite or the flight needs more than its
 * step budget, AP_EINVAL if a stage with a nozzle exit area would ignite where p_a A_e is
 * at least its peak vacuum thrust (the message names the stage, both forces and the
 * altitude),
 * AP_ECANCEL soon (every few thousand steps) after *opts->cancel is set. */
enum ap_status ap_flight_run(const struct ap_vehicle *v, const struct ap_atmos *atm,
                             const struct ap_aero *aero, const struct ap_flight_opts *opts,
                             struct ap_flight_result *r, struct ap_trace *trace,
                             struct ap_diag *diag);

/* ap_flight_run that also fills the model-validity ledger 'ledger' (validity.h; NULL:
 * none, ap_flight_run itself): each span where the flight left a table's range (the
 * atmosphere's altitudes, the drag table's Mach numbers, with drag on), where a stage's
 * net thrust was clamped at 0 by back-pressure (while its vacuum thrust was at least 5 %
 * of its peak, as struct ap_backpressure), and where the step budget ran out. The spans'
 * ends are located on the steps' dense output (linear for Euler, so to the step's
 * accuracy, not to its end), the altitudes at the span's ends and the steps' ends in it.
 * The flight's numbers are the same to the bit (Euler takes the general loop instead of
 * its fast one: the trace's path, some 2x slower). On AP_ESIM for the budget the ledger
 * holds the flight so far and the step_budget span. */
enum ap_status ap_flight_run_ledger(const struct ap_vehicle *v, const struct ap_atmos *atm,
                                    const struct ap_aero *aero, const struct ap_flight_opts *opts,
                                    struct ap_flight_result *r, struct ap_trace *trace,
                                    struct ap_validity *ledger, struct ap_diag *diag);

/* The steps a flight with 'opts' is expected to take, from a pilot flight at a coarse
 * step (dt 0.1 s for euler and rk4, rtol 1e-6 for dopri5, or 'opts' own when coarser):
 * its steps scaled by the step ratio (fixed steps) or by the tolerance ratio to the
 * power 1/5 (dopri5). '*pilot_steps' (may be NULL) receives the pilot's steps, so a
 * caller that times this call can tell the time per step. */
/* The fixed step of a pilot flight for 'o' (ap_flight_estimate's first, ap_sweep_pilot's):
 * 0.1 s, or o->dt when coarser, or a hundredth of a flight capped shorter. */
double ap_flight_pilot_dt(const struct ap_flight_opts *o);

enum ap_status ap_flight_estimate(const struct ap_vehicle *v, const struct ap_atmos *atm,
                                  const struct ap_aero *aero, const struct ap_flight_opts *opts,
                                  double *steps, unsigned long long *pilot_steps, struct ap_diag *diag);

/* Name of an end reason, for messages ("impact", "t_max", ...). */
const char *ap_flight_end_name(enum ap_end end);

/* "inverse-square", "uniform", "none": a gravity model's name in the CLI, the report
 * definition and the JSON. */
const char *ap_gravity_name(enum ap_gravity g);

/* "euler", "rk4", "dopri5"; and back (returns -1 for an unknown name). */
const char *ap_method_name(enum ap_method m);
int ap_method_parse(const char *name, enum ap_method *m);

void ap_trace_init(struct ap_trace *t);
void ap_trace_free(struct ap_trace *t);

#endif
