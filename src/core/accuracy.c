/* accuracy.c: DOPRI5's tolerances for a target apogee accuracy (see accuracy.h). */
#include <config.h>

#include "accuracy.h"

#include <math.h>

/* The apogee of 'v' with dopri5 at 'rtol' (or the highest altitude, in a flight that
 * stops at t_max before its apogee or never lifts off); AP_EINVAL for one that escapes. */
static enum ap_status apogee_at(const struct ap_vehicle *v, const struct ap_atmos *atm,
                                const struct ap_aero *aero, const struct ap_flight_opts *opts, double rtol,
                                double *apogee, struct ap_diag *diag)
{
	struct ap_flight_opts o = *opts;
	struct ap_flight_result r;
	enum ap_status st;

	o.method = AP_METHOD_DOPRI5;
	o.rtol = o.atol = rtol;
	o.until = AP_UNTIL_APOGEE;
	if ((st = ap_flight_run(v, atm, aero, &o, &r, NULL, diag)) != AP_OK)
		return st;
	if (r.end == AP_END_ESCAPE) /* where it stops climbing is where the steps notice it escapes */
		return ap_diag_set(diag, AP_EINVAL, "the vehicle escapes (faster than the escape speed at %.0f km, "
		                   "t = %.1f s): it has no apogee to aim at; give --rtol and --atol instead",
		                   r.h_max / 1000, r.t_end);
	if (r.end == AP_END_T_CAP) /* no gravity, say: the highest altitude is wherever the cap falls */
		return ap_diag_set(diag, AP_EINVAL, "the flight reaches no apogee before the %.0f s cap (gravity: %s): "
		                   "it has no apogee to aim at; give --t-max, or --rtol and --atol",
		                   AP_FLIGHT_T_CAP, ap_gravity_name(o.gravity));
	*apogee = isfinite(r.apogee) ? r.apogee : r.h_max;
	return AP_OK;
}

enum ap_status ap_flight_tolerances_for(const struct ap_vehicle *v, const struct ap_atmos *atm,
                                        const struct ap_aero *aero, const struct ap_flight_opts *opts,
                                        double metres, struct ap_accuracy *out, struct ap_diag *diag)
{
	double rtol, a, a10, diff = NAN;
	enum ap_status st;

	if (!isfinite(metres) || !(metres > 0))
		return ap_diag_set(diag, AP_EINVAL, "accuracy %g m must be a positive number of metres", metres);
	rtol = fmin(1e-3, AP_ACCURACY_RTOL_PER_M * metres);
	out->flights = 0;
	if (rtol < 10 * AP_FLIGHT_RTOL_MIN)
		rtol = 10 * AP_FLIGHT_RTOL_MIN;
	if ((st = apogee_at(v, atm, aero, opts, rtol, &a, diag)) != AP_OK)
		return st;
	out->flights++;
	for (;;) {
		if ((st = apogee_at(v, atm, aero, opts, rtol / 10, &a10, diag)) != AP_OK)
			return st;
		out->flights++;
		diff = fabs(a - a10);
		if (diff <= metres / AP_ACCURACY_MARGIN)
			break;
		if (rtol / 10 < 10 * AP_FLIGHT_RTOL_MIN * (1 - 1e-9))
			return ap_diag_set(diag, AP_EINVAL, "no tolerance puts the apogee within %g m: the finest, rtol %g "
			                   "and %g, still differ by %g m, about as fine as this flight resolves (ask for "
			                   "%.1g m or more)", metres, rtol, rtol / 10, diff, diff * AP_ACCURACY_MARGIN);
		rtol /= 10, a = a10;
	}
	out->rtol = out->atol = rtol;
	out->apogee = a;
	out->estimate = diff;
	return AP_OK;
}
