/* errbar.h: the numerical error of a flight's headline numbers, from a second flight with
 * a finer integration: a fixed step method (euler, rk4) flies again at dt / 2, dopri5 at
 * rtol / 100 and atol / 100. The estimate is the value minus a better value:
 *   fixed step of order p: Richardson, err(dt) ~ (x(dt) - x(dt/2)) 2^p / (2^p - 1)
 *                          (Euler, p = 1: 2 (x(dt) - x(dt/2)); RK4, p = 4: 16/15 of it);
 *   dopri5: err(rtol) ~ (x(rtol) - x(rtol/100)) 100/99 (its error scales about with
 *           the tolerance, so the tighter flight's own is 1/100 of it; a ratio r below
 *           100 where rtol/100 would pass AP_FLIGHT_RTOL_MIN: r/(r - 1)).
 * A number the flight locates only to a step (Euler's apogee and its time: the highest
 * step end) also carries a rounding to the step of up to dt/2 that does not shrink as
 * the steps do as fast; 'step_rounding' says how much that may add to the estimate. */
#ifndef AP_ERRBAR_H
#define AP_ERRBAR_H

#include "flight.h"

/* The headline numbers an error bar is estimated for (their summary.json keys). */
enum ap_errbar_key {
	AP_EB_APOGEE,          /* apogee_m */
	AP_EB_T_APOGEE,        /* t_apogee_s */
	AP_EB_T_KARMAN_UP,     /* t_karman_up_s */
	AP_EB_T_KARMAN_DOWN,   /* t_karman_down_s */
	AP_EB_T_IMPACT,        /* t_impact_s */
	AP_EB_Q_MAX_ASCENT,    /* q_max_ascent_pa */
	AP_EB_ACCEL_MAX_ASCENT, /* accel_max_ascent_g0 */
	AP_EB_MACH_MAX_ASCENT, /* mach_max_ascent */
	AP_EB_MACH_MAX_DESCENT, /* mach_max_descent */
	AP_EB_PERIGEE_FINAL,   /* 3-DOF: orbit_final perigee_alt_m */
	AP_EB_APOGEE_FINAL,    /* 3-DOF: orbit_final apogee_alt_m */
	AP_EB_NKEYS
};

struct ap_errbar {
	int done;                       /* 1: estimated (ap_errbar_run succeeded) */
	enum ap_method method;
	int order;                      /* p: 1 euler, 4 rk4, 5 dopri5 */
	double factor;                  /* what the difference is multiplied by: 2^p / (2^p - 1), or 1 */
	struct ap_flight_opts opts;     /* the flight's own settings */
	struct ap_flight_opts rerun_opts; /* the finer flight's */
	struct ap_flight_result rerun;  /* its results */
	double err[AP_EB_NKEYS];        /* value minus the better value, in the key's unit; NAN where
	                                   either flight lacks the number */
	double step_rounding[AP_EB_NKEYS]; /* how much the estimate may be off by a rounding to the
	                                   step (same unit; 0 where the number is located inside steps) */
	double stage_dv[AP_MAX_STAGES]; /* m/s, each stage's delta-v error */
	size_t nstages;
};

/* The finer settings for 'o': dt / 2 for euler and rk4, rtol and atol / 100 for dopri5
 * (no tighter than AP_FLIGHT_RTOL_MIN: the factor is then the ratio flown). */
void ap_errbar_rerun_opts(const struct ap_flight_opts *o, struct ap_flight_opts *fine);

/* Estimate 'e' for flight 'r' of 'v' flown with 'o': flies the finer flight (no trace, no
 * ledger) and fills every error. Returns the finer flight's status (its message in
 * 'diag'); on error e->done is 0. */
enum ap_status ap_errbar_run(struct ap_errbar *e, const struct ap_vehicle *v, const struct ap_atmos *atm,
                             const struct ap_aero *aero, const struct ap_flight_opts *o,
                             const struct ap_flight_result *r, struct ap_diag *diag);

/* The errors of 'r' against the finer 'fine' into 'e' (what ap_errbar_run does after its
 * flight; e->opts, e->rerun_opts set). */
void ap_errbar_fill(struct ap_errbar *e, const struct ap_flight_result *r, const struct ap_flight_result *fine);

/* The summary.json key of 'k' ("apogee_m", ...). */
const char *ap_errbar_key_name(enum ap_errbar_key k);

#endif
