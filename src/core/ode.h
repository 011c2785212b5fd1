/* ode.h: integrators that know nothing of rockets, in the way GSL's odeiv2 separates
 * them: a system (its size, its right-hand side), step types (Euler, RK4, DOPRI5 as const
 * descriptions), the step-size control (DOPRI5's, Hairer's) and an evolver that takes
 * one accepted step at a time, keeps that step's dense output, locates the roots of any
 * function of the state on it, and ends steps on the model's boundaries (table knots, a
 * rate that jumps) through a cut hook. The 3-DOF flight (flight3.c) flies on it; the 1-D
 * flight (flight.c) keeps its fused fast path with the same tableaux and control. */
#ifndef AP_ODE_H
#define AP_ODE_H

#include <stddef.h>

/* The largest state an evolver holds (the 3-DOF flight: position, velocity, 4 losses). */
#define AP_ODE_MAX_DIM 12

struct ap_ode_system {
	size_t dim;  /* state size, 1..AP_ODE_MAX_DIM */
	size_t npos; /* y[0..npos) are positions whose rates are y[npos..2 npos): Euler
	                updates them with the new rates (the paper's order: v first, then h
	                with the new v); 0: plain explicit Euler */
	size_t nerr; /* DOPRI5's error norm covers y[0..nerr) (the rest, such as loss
	                integrals, ride along unchecked); 0: all of them */
	/* f = y'(t, y) */
	void (*rhs)(double t, const double *y, double *f, void *ctx);
	void *ctx;
};

struct ap_ode_step_type {
	const char *name; /* "euler", "rk4", "dopri5" */
	int order;        /* 1, 4, 5 */
	int adaptive;     /* steps sized by the error control */
	int evals;        /* right-hand-side evaluations per step after the first (FSAL) */
};

extern const struct ap_ode_step_type ap_ode_euler, ap_ode_rk4, ap_ode_dopri5;

struct ap_ode;

/* A step boundary inside the step just taken: returns the time in (t0, t1) where the
 * step should have ended (a table knot the state crossed, where the right-hand side's
 * slope jumps), or NAN for none. The evolver then retakes the step to end there. */
typedef double (*ap_ode_cut_fn)(const struct ap_ode *e, void *ctx);

struct ap_ode {
	const struct ap_ode_step_type *type;
	const struct ap_ode_system *sys;
	double rtol, atol;     /* DOPRI5's tolerances */
	double h;              /* DOPRI5's next step to try (s); 0: pick one at the next step */
	ap_ode_cut_fn cut;     /* NULL: none */
	void *cut_ctx;
	unsigned long long steps, rejected, evals, cuts;
	/* the last step, [t0, t1]: its ends' states and rates and its dense output; after
	 * ap_ode_reset t0 = t1 and both ends are the start */
	double t0, t1;
	double y0[AP_ODE_MAX_DIM], f0[AP_ODE_MAX_DIM];
	double y1[AP_ODE_MAX_DIM], f1[AP_ODE_MAX_DIM];
	double rc[5][AP_ODE_MAX_DIM]; /* DOPRI5's continuous extension (Hairer's contd5) */
	double k[7][AP_ODE_MAX_DIM];
	int rejected_last;     /* the last step followed a rejection (no growth) */
};

/* Set up 'e' for 'sys' with step type 'type' (tolerances used by DOPRI5 only). Returns
 * 0, or -1 if the system is larger than AP_ODE_MAX_DIM or empty. */
int ap_ode_init(struct ap_ode *e, const struct ap_ode_step_type *type, const struct ap_ode_system *sys,
                double rtol, double atol);

/* Start, or restart after the right-hand side jumped (a burnout, an ignition), at
 * (t, y): evaluates f there. DOPRI5 keeps its step size unless 'fresh_h' is set (then it
 * picks a starting step by Hairer's rule). */
void ap_ode_reset(struct ap_ode *e, double t, const double *y, int fresh_h);

/* One step from the current state (t1, y1) to exactly 't_end' (> t1), with no error
 * control: a fixed-step method's grid step, or any method's step onto a boundary.
 * Returns 0, or -1 if the new state is not finite. The cut hook applies. */
int ap_ode_step_to(struct ap_ode *e, double t_end);

/* One accepted DOPRI5 step from the current state, no longer than the control allows and
 * ending at 't_lim' at the latest (a sliver of under 1e-9 of a step before it is taken
 * in). Returns 0, -1 if the state stops being finite, -2 if the step size falls below
 * 1e-12 of the time. The cut hook applies. */
int ap_ode_step(struct ap_ode *e, double t_lim);

/* The state at 't' in [t0, t1] of the last step from its dense output: linear for
 * Euler, the cubic Hermite for RK4, the 4th-order continuous extension for DOPRI5. */
void ap_ode_dense(const struct ap_ode *e, double t, double *y);

/* The component 'c' alone, as ap_ode_dense. */
double ap_ode_dense1(const struct ap_ode *e, double t, size_t c);

/* A root of g(t, y(t)) on the last step's dense output between 'a' and 'b' (within
 * [t0, t1]) where g changes sign ('ga', 'gb' its values there), to a time tolerance of
 * 1e-12 of the step (Illinois). */
double ap_ode_root(const struct ap_ode *e, double (*g)(double t, const double *y, void *ctx), void *ctx,
                   double a, double ga, double b, double gb);

#endif
