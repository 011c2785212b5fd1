/* accuracy.h: DOPRI5's tolerances for a target accuracy of the apogee, in metres: the
 * tolerance is tightened by decades until a flight and one at a tenth of its tolerance
 * agree to half the target (the difference estimates the looser one's error). */
#ifndef AP_ACCURACY_H
#define AP_ACCURACY_H

#include "flight.h"

/* The first relative tolerance tried for a target of 1 m (scaled with the target): the
 * paper's vehicle's apogee is within about 1 m there; the search tightens it. */
#define AP_ACCURACY_RTOL_PER_M 1e-5

struct ap_accuracy {
	double rtol, atol;  /* the tolerances chosen (atol = rtol, in m and m/s) */
	double apogee;      /* m, the apogee at them (the highest altitude in a flight that stops
	                       at t_max before it, or never lifts off) */
	double estimate;    /* m, |apogee(rtol) - apogee(rtol / 10)|: the chosen rtol's error,
	                       estimated; at most half the target */
	int flights;        /* flights flown to find them (each to the apogee only) */
};

/* Tolerances for dopri5 that put the apogee of 'v' within 'metres' (> 0): rtol from
 * AP_ACCURACY_RTOL_PER_M x metres (at most 1e-3) down by factors of 10, until the apogee
 * at rtol and at rtol / 10 differ by at most metres / 2. 'opts' gives everything else
 * (drag, gravity, t_max, the step budget, cancel); its method and tolerances are not
 * used. AP_EINVAL for a bad target or a vehicle that escapes (no apogee to aim at);
 * AP_ESIM naming the difference if even
 * AP_FLIGHT_RTOL_MIN x 10 does not reach it; a flight's own errors as ap_flight_run. */
enum ap_status ap_flight_tolerances_for(const struct ap_vehicle *v, const struct ap_atmos *atm,
                                        const struct ap_aero *aero, const struct ap_flight_opts *opts,
                                        double metres, struct ap_accuracy *out, struct ap_diag *diag);

#endif
