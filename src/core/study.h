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

/* The most flights a sweep (or a definition's grid) may hold: 10^12, years of flying,
 * far below where a count in size_t or a byte size in it could wrap. */
#define AP_SWEEP_MAX_FLIGHTS 1000000000000ULL

/* The most threads a sweep starts (more than its flights is fine: the rest stay idle). */
#define AP_SWEEP_MAX_THREADS 1024

struct ap_sweep {
	size_t n;                     /* flights flown */
	struct ap_sweep_point *point; /* n points, grid order (stage 1 slowest); owned; NULL
	                                 when the sweep streamed its points (ap_sweep_stream) */
	size_t best;                  /* index of the highest apogee */
	size_t worst;                 /* index of the lowest apogee */
	struct ap_sweep_point best_point, worst_point; /* copies of those two points */
	struct ap_flight_result best_result;
	struct ap_vehicle best_vehicle; /* the vehicle of the best flight, masses set */
};

/* Called after each flight with the count done and the total; may be NULL. */
typedef void (*ap_progress_fn)(void *user, size_t done, size_t total);

/* Total flights in the grid of 'ranges' (one per stage of 'v'); SIZE_MAX when the
 * product overflows. */
size_t ap_sweep_count(const struct ap_range *ranges, size_t nstages);

/* The same, checked: AP_EINVAL naming the count when it exceeds AP_SWEEP_MAX_FLIGHTS
 * (or overflows). */
enum ap_status ap_sweep_count_checked(const struct ap_range *ranges, size_t nstages, size_t *total,
                                      struct ap_diag *diag);

/* Called with each flight's point in grid order ('index' 0, 1, 2 ...), from whichever
 * thread completes the order; a nonzero return stops the sweep with AP_EIO (the
 * function's own message goes in its 'user' data). */
typedef int (*ap_sweep_point_fn)(void *user, size_t index, const struct ap_sweep_point *p);

/* Like ap_sweep_run, but the points are handed to 'fn' (may be NULL) in grid order as
 * they finish, through a reorder window of a few thousand points, and kept in out->point
 * only if 'keep' is nonzero: memory stays bounded whatever the grid's size. */
/* ap_flight_estimate for one point of a sweep of 'v' with 'opts' ('v' at the point's mass
 * fractions), flown the way the sweep flies it: to its apogee only, and where the sweep
 * batches its flights (Euler on a vehicle ap_batch_supported takes), as a batch of
 * AP_BATCH_WIDTH flights at the pilot's coarse step (0.1 s, or 'opts' own when coarser).
 * '*steps' is the point's expected steps at 'opts', '*pilot_steps' the steps the pilot
 * flew in all (a batch: its flights' summed), so a caller that times this call knows the
 * sweep's time per flight-step. */
enum ap_status ap_sweep_pilot(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                              const struct ap_flight_opts *opts, double *steps, unsigned long long *pilot_steps,
                              struct ap_diag *diag);

enum ap_status ap_sweep_stream(const struct ap_vehicle *v, const struct ap_atmos *atm,
                               const struct ap_aero *aero, const struct ap_flight_opts *opts,
                               const struct ap_range *ranges, unsigned threads, int keep,
                               ap_sweep_point_fn fn, void *fn_user, ap_progress_fn progress, void *user,
                               struct ap_sweep *out, struct ap_diag *diag);

/* Fly every combination of 'ranges' (v->nstages of them) with 'opts' and fill 'out';
 * 'v' is not modified. 'threads' (>= 1) flights run at once. Free 'out' with
 * ap_sweep_free. AP_ECANCEL soon after *opts->cancel is set. */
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

/* One flight of a study that varies one input (ap_vary_run). */
struct ap_vary_point {
	double value;                 /* the input's value */
	struct ap_flight_result result;
};

/* Fly 'v' once for each value of 'range' (ap_range_count points, MIN:MAX:STEP with MAX
 * included) of the input 'key', set by ap_vehicle_set_param (payload_kg, a [launch] key,
 * a steering key such as pitch_kick_deg or stage2.elevation_deg), 'threads' flights at
 * once. '*out' (free() it) receives the points in range order. The first failing point's
 * error names the key and value. */
enum ap_status ap_vary_run(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                           const struct ap_flight_opts *opts, const char *key, const struct ap_range *range,
                           unsigned threads, struct ap_vary_point **out, size_t *n_out, struct ap_diag *diag);

#endif
