/* errbar.c: numerical error bars from a finer second flight (see errbar.h). */
#include <config.h>

#include "errbar.h"

#include <math.h>
#include <string.h>

void ap_errbar_rerun_opts(const struct ap_flight_opts *o, struct ap_flight_opts *fine)
{
	*fine = *o;
	fine->trace_interval = 0;
	if (o->method == AP_METHOD_DOPRI5) {
		fine->rtol = fmax(o->rtol / 100, AP_FLIGHT_RTOL_MIN);
		fine->atol = o->atol * (fine->rtol / o->rtol);
	} else {
		fine->dt = o->dt / 2;
		/* twice the steps: the same budget per unit of flight time */
		if (o->max_steps && o->max_steps <= AP_FLIGHT_MAX_STEPS / 2)
			fine->max_steps = 2 * o->max_steps;
	}
}

const char *ap_errbar_key_name(enum ap_errbar_key k)
{
	static const char *const names[AP_EB_NKEYS] = {
		"apogee_m", "t_apogee_s", "t_karman_up_s", "t_karman_down_s", "t_impact_s", "q_max_ascent_pa",
		"accel_max_ascent_g0", "mach_max_ascent", "mach_max_descent", "orbit_final_perigee_alt_m",
		"orbit_final_apogee_alt_m"
	};

	return (unsigned)k < AP_EB_NKEYS ? names[k] : "unknown";
}

/* The headline numbers of 'r', in the order of enum ap_errbar_key. */
static void headline(const struct ap_flight_result *r, double *x)
{
	x[AP_EB_APOGEE] = r->apogee;
	x[AP_EB_T_APOGEE] = r->t_apogee;
	x[AP_EB_T_KARMAN_UP] = r->t_karman_up;
	x[AP_EB_T_KARMAN_DOWN] = r->t_karman_down;
	x[AP_EB_T_IMPACT] = r->t_impact;
	x[AP_EB_Q_MAX_ASCENT] = r->q_max_ascent;
	x[AP_EB_ACCEL_MAX_ASCENT] = r->accel_max_ascent_g0;
	x[AP_EB_MACH_MAX_ASCENT] = r->mach_max_up;
	x[AP_EB_MACH_MAX_DESCENT] = r->mach_max_down;
	x[AP_EB_PERIGEE_FINAL] = r->three_dof ? r->orbit_final.perigee_alt_m : NAN;
	x[AP_EB_APOGEE_FINAL] = r->three_dof ? r->orbit_final.apogee_alt_m : NAN;
}

/* factor (a - b), NAN unless both are finite (an unbound orbit's apogee is INFINITY). */
static double diff(double factor, double a, double b)
{
	return isfinite(a) && isfinite(b) ? factor * (a - b) : NAN;
}

void ap_errbar_fill(struct ap_errbar *e, const struct ap_flight_result *r, const struct ap_flight_result *fine)
{
	const struct ap_flight_opts *o = &e->opts;
	double x[AP_EB_NKEYS], xf[AP_EB_NKEYS];
	size_t k;

	e->method = o->method;
	e->order = o->method == AP_METHOD_EULER ? 1 : o->method == AP_METHOD_RK4 ? 4 : 5;
	/* dopri5: the tolerance ratio flown is 100, or less at AP_FLIGHT_RTOL_MIN; the finer
	 * flight's error is the ratio's inverse of the coarser's, so err = d r / (r - 1) */
	if (o->method == AP_METHOD_DOPRI5) {
		double ratio = o->rtol / e->rerun_opts.rtol;

		e->factor = ratio > 1 ? ratio / (ratio - 1) : NAN;
	} else {
		e->factor = ldexp(1, e->order) / (ldexp(1, e->order) - 1);
	}
	headline(r, x);
	headline(fine, xf);
	for (k = 0; k < AP_EB_NKEYS; k++) {
		e->err[k] = diff(e->factor, x[k], xf[k]);
		e->step_rounding[k] = 0;
	}
	/* Euler's apogee is its highest step end (a line between step ends peaks at one):
	 * its time is a step time, rounded by up to dt/2 here and dt/4 in the finer flight,
	 * and its altitude below the curve's top by up to g (dt/2)^2 / 2 */
	if (o->method == AP_METHOD_EULER && isfinite(e->err[AP_EB_APOGEE])) {
		e->step_rounding[AP_EB_T_APOGEE] = e->factor * (0.5 + 0.25) * o->dt;
		e->step_rounding[AP_EB_APOGEE] = e->factor * 0.5 * AP_G0 * (0.25 + 0.0625) * o->dt * o->dt;
	}
	e->nstages = r->nstages;
	for (k = 0; k < AP_MAX_STAGES; k++)
		e->stage_dv[k] = k < r->nstages ? diff(e->factor, r->stage_dv[k], fine->stage_dv[k]) : NAN;
}

enum ap_status ap_errbar_run(struct ap_errbar *e, const struct ap_vehicle *v, const struct ap_atmos *atm,
                             const struct ap_aero *aero, const struct ap_flight_opts *o,
                             const struct ap_flight_result *r, struct ap_diag *diag)
{
	enum ap_status st;

	memset(e, 0, sizeof *e);
	e->opts = *o;
	ap_errbar_rerun_opts(o, &e->rerun_opts);
	if ((st = ap_flight_run(v, atm, aero, &e->rerun_opts, &e->rerun, NULL, diag)) != AP_OK)
		return st;
	ap_errbar_fill(e, r, &e->rerun);
	e->done = 1;
	return AP_OK;
}
