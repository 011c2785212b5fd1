/* study.h: the paper's studies built on single flights: mass-fraction ranges, sweeps
 * over a grid of stage mass fractions (never storing traces), and time-step convergence. */
#ifndef AP_STUDY_H
#define AP_STUDY_H

#include <stddef.h>

#include "flight.h"

/* A range of one stage's mass fraction: from 'min' by 'step', never past 'max', with
 * 'max' always included. A single value has min == max (and step unused). */
struct ap_range {
	double min, max, step;
};

/* Parse "MIN:MAX:STEP" or "VALUE"; MIN, MAX and VALUE may be "half" or "max" of
 * 'mr_max'. Every value must be > 1 and <= mr_max (+AP_MR_ROUNDING), MIN <= MAX and
 * STEP > 0. 'stage' (1-based) only names the stage in messages. */
enum ap_status ap_range_parse(struct ap_range *r, const char *text, double mr_max, size_t stage,
                              struct ap_diag *diag);

/* Number of points in 'r'. */
size_t ap_range_count(const struct ap_range *r);

/* Point 'i' (0-based, i < ap_range_count) of 'r'. */
double ap_range_value(const struct ap_range *r, size_t i);

struct ap_sweep_point {
	double mr[AP_MAX_STAGES];
	double mr_overall;
	double apogee;    /* m */
	double t_apogee;  /* s */
};

struct ap_sweep {
	size_t n;                     /* flights flown */
	struct ap_sweep_point *point; /* n points, grid order (stage 1 slowest); owned */
	size_t best;                  /* index of the highest apogee */
	size_t worst;                 /* index of the lowest apogee */
	struct ap_flight_result best_result;
	struct ap_vehicle best_vehicle; /* the vehicle of the best flight, masses set */
};

/* Called after each flight with the count done and the total; may be NULL. */
typedef void (*ap_progress_fn)(void *user, size_t done, size_t total);

/* Total flights in the grid of 'ranges' (one per stage of 'v'). */
size_t ap_sweep_count(const struct ap_range *ranges, size_t nstages);

/* Fly every combination of 'ranges' (v->nstages of them) with 'opts' and fill 'out';
 * 'v' is not modified. 'threads' (>= 1) flights run at once. Free 'out' with
 * ap_sweep_free. */
enum ap_status ap_sweep_run(const struct ap_vehicle *v, const struct ap_atmos *atm,
                            const struct ap_aero *aero, const struct ap_flight_opts *opts,
                            const struct ap_range *ranges, unsigned threads,
                            ap_progress_fn progress, void *user, struct ap_sweep *out,
                            struct ap_diag *diag);

void ap_sweep_free(struct ap_sweep *s);

struct ap_converge_point {
	double dt;        /* s (euler, rk4); NAN for dopri5 */
	double rtol;      /* dopri5's relative tolerance (atol = rtol x 1e-3 m, m/s); NAN otherwise */
	double apogee;    /* m */
	double t_apogee;  /* s */
	unsigned long long steps;
	unsigned long long rhs_evals;
};

/* Fly 'v' once per value in 'dts' ('n' of them) and fill 'out' (n points): time steps for
 * the fixed-step methods, relative tolerances for dopri5 (with atol = rtol x 1e-3). */
enum ap_status ap_converge_run(const struct ap_vehicle *v, const struct ap_atmos *atm,
                               const struct ap_aero *aero, const struct ap_flight_opts *opts,
                               const double *dts, size_t n, struct ap_converge_point *out,
                               struct ap_diag *diag);

#endif
