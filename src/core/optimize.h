/* optimize.h: a box-bounded Nelder-Mead minimiser with restarts, generic over a callback
 * (ap_nm_minimize), and on top of it the design optimiser: maximise a flight's output
 * over chosen inputs (stage mass fractions, inputs.h names, steering keys) within bounds
 * and under constraints on outputs (ap_opt_run).
 *
 * Bounds: the simplex lives in the unit box (each input scaled by its own range) and
 * every trial point is projected onto the box, so no point outside the bounds is ever
 * evaluated. Constraints: an exact (L1) penalty, F = -obj / |obj0| + mu sum(viol_i /
 * scale_i), with obj0 the objective at the start, scale_i = max(|VALUE_i|, 1) and mu =
 * AP_OPT_PENALTY: above the constraints' (scaled) multipliers the penalised optimum is the
 * constrained one exactly, and an infeasible start is allowed (a barrier would need a
 * feasible one). */
#ifndef AP_OPTIMIZE_H
#define AP_OPTIMIZE_H

#include <stddef.h>

#include "atmos.h"
#include "flight.h"
#include "inputs.h"
#include "status.h"
#include "trade.h"
#include "vehicle.h"

/* --- the generic minimiser */
#define AP_NM_MAX_DIM 16

/* The function to minimise at 'x' (n values) into '*f'. A non-finite '*f' is taken as
 * +infinity (a point to move away from). Any status but AP_OK stops the minimiser, which
 * returns it. */
typedef enum ap_status (*ap_nm_fn)(const double *x, double *f, void *user, struct ap_diag *diag);

struct ap_nm_opts {
	double init_step;       /* the first simplex's edge, a fraction of each range (0.1) */
	double xtol;            /* stop when the simplex is within this of its best vertex in
	                           every scaled coordinate (1e-7) ... */
	double ftol;            /* ... and its values within this of the best (absolute, 1e-10) */
	unsigned max_evals;     /* evaluations at most, restarts included (5000) */
	unsigned max_restarts;  /* fresh simplices about the best point (5); it stops early
	                           when a restart improves the best by no more than ftol */
};

void ap_nm_opts_default(struct ap_nm_opts *o);

struct ap_nm_result {
	double x[AP_NM_MAX_DIM]; /* the best point */
	double f;                /* its value */
	unsigned evaluations;
	unsigned iterations;     /* Nelder-Mead steps (reflections ...), all restarts */
	unsigned restarts;       /* restarts made */
	int converged;           /* 1: stopped by xtol and ftol, not by max_evals */
};

/* Minimise 'fn' over the box lo <= x <= hi (n values, 1 <= n <= AP_NM_MAX_DIM, lo < hi)
 * from 'x0' (projected into the box). AP_EINVAL for a bad box or n; else the callback's
 * status, or AP_OK with the best point in 'r' (also when max_evals stopped it:
 * r->converged 0). */
enum ap_status ap_nm_minimize(size_t n, const double *x0, const double *lo, const double *hi, ap_nm_fn fn,
                              void *user, const struct ap_nm_opts *o, struct ap_nm_result *r,
                              struct ap_diag *diag);

/* --- the design optimiser */
#define AP_OPT_MAX_CONSTRAINTS 8
#define AP_OPT_PENALTY 1e3

enum ap_opt_var_kind { AP_VAR_MR, AP_VAR_INPUT, AP_VAR_PARAM };

struct ap_opt_var {
	enum ap_opt_var_kind kind;
	size_t stage;           /* AP_VAR_MR: 0-based */
	struct ap_input input;  /* AP_VAR_INPUT */
	char name[48];          /* as written: "mr1", "payload_kg", "pitch_kick_deg" */
	double lo, hi;          /* the box */
};

struct ap_opt_constraint {
	enum ap_output output;
	int greater;            /* 1: output >= value; 0: output <= value */
	double value;
	char text[96];          /* as written, normalised: "apogee_m >= 1e+06" */
};

struct ap_opt_problem {
	enum ap_output objective; /* maximised */
	size_t nvars;
	struct ap_opt_var var[AP_NM_MAX_DIM];
	size_t ncons;
	struct ap_opt_constraint con[AP_OPT_MAX_CONSTRAINTS];
};

/* Parse a variable 'spec' for vehicle 'v' into 'var': "mrN" (stage N's mass fraction,
 * default box [mr_max / 2, mr_max], as the sweep's 'half' to 'max'; "mrN=LO:HI" with
 * 1 < LO < HI <= mr_max), or "NAME=LO:HI" with NAME an input of inputs.h or a steering
 * key of ap_vehicle_set_param (pitch_kick_deg ...), LO < HI, both accepted by the
 * vehicle. AP_EINVAL naming the spec and what is valid. */
enum ap_status ap_opt_var_parse(struct ap_opt_var *var, const char *spec, const struct ap_vehicle *v,
                                struct ap_diag *diag);

/* Parse "KEY >= VALUE" or "KEY <= VALUE" (blanks optional; KEY an output of trade.h).
 * AP_EINVAL naming the text and the valid form. */
enum ap_status ap_opt_constraint_parse(struct ap_opt_constraint *c, const char *text, struct ap_diag *diag);

/* Set 'x' (one value per variable) on 'w' (a copy of the vehicle) and 'o'. */
enum ap_status ap_opt_apply(const struct ap_opt_problem *p, const double *x, struct ap_vehicle *w,
                            struct ap_flight_opts *o, struct ap_diag *diag);

struct ap_opt_result {
	double x[AP_NM_MAX_DIM];      /* the optimum's inputs */
	double out[AP_OUT_N];         /* every output there */
	double objective;             /* the objective's output there */
	int feasible;                 /* every constraint holds (within 1e-6 relative) */
	int active[AP_OPT_MAX_CONSTRAINTS]; /* constraint i within 1e-3 (relative to its
	                                       scale) of its bound, or violated */
	struct ap_nm_result nm;
};

/* Maximise p->objective over p's variables from the middle of their box, flying 'v' with
 * 'o' (to the apogee only when no output needs the descent). A flight that fails (no
 * lift-off, a non-finite state) counts as a point to avoid; a cancel (AP_ECANCEL) stops
 * the run with that status. */
enum ap_status ap_opt_run(const struct ap_opt_problem *p, const struct ap_vehicle *v, const struct ap_atmos *atm,
                          const struct ap_aero *aero, const struct ap_flight_opts *o, const struct ap_nm_opts *nmo,
                          struct ap_opt_result *r, struct ap_diag *diag);

#endif
