/* accuracy.h: DOPRI5's tolerances for a target accuracy of the apogee, in metres: the
 * tolerance is tightened by decades until a flight and one at a tenth of its tolerance
 * agree to a tenth of the target (the difference estimates the looser one's error).
 * A tenth, not a half: with the table knots, DOPRI5's error is not always monotone in
 * the tolerance; over a decade or two it can stay level (a few tenths of a metre on the
 * paper's vehicle with rtol 1e-6 to 1e-7), where neighbouring tolerances agree to less
 * than their common error. Found in review: with a half, --accuracy 0.1 in uniform
 * gravity chose rtol 1e-6, 0.23 m off. */
#ifndef AP_ACCURACY_H
#define AP_ACCURACY_H

#include "flight.h"

/* The first relative tolerance tried for a target of 1 m (scaled with the target): the
 * paper's vehicle's apogee is within about 1 m there; the search tightens it. */
#define AP_ACCURACY_RTOL_PER_M 1e-5

/* The two flights must agree to the target divided by this. */
#define AP_ACCURACY_MARGIN 10

struct ap_accuracy {
	double rtol, atol;  /* the tolerances chosen (atol = rtol, in m and m/s) */
	double apogee;      /* m, the apogee at them (the highest altitude in a flight that stops
	                       at t_max before it, or never lifts off) */
	double estimate;    /* m, |apogee(rtol) - apogee(rtol / 10)|: the chosen rtol's error,
	                       estimated; at most the target / AP_ACCURACY_MARGIN */
	int flights;        /* flights flown to find them (each to the apogee only) */
};

/* Tolerances for dopri5 that put the apogee of 'v' within 'metres' (> 0): rtol from
 * AP_ACCURACY_RTOL_PER_M x metres (at most 1e-3) down by factors of 10, until the apogee
 * at rtol and at rtol / 10 differ by at most metres / AP_ACCURACY_MARGIN. 'opts' gives
 * everything else (drag, gravity, t_max, the step budget, cancel); its method and
 * tolerances are not used. AP_EINVAL for a bad target, a vehicle that escapes or one
 * that reaches no apogee before AP_FLIGHT_T_CAP (no apogee to aim at), and one finer
 * than even AP_FLIGHT_RTOL_MIN x 10 resolves (naming the finest difference); a flight's
 * own errors as ap_flight_run. */
enum ap_status ap_flight_tolerances_for(const struct ap_vehicle *v, const struct ap_atmos *atm,
                                        const struct ap_aero *aero, const struct ap_flight_opts *opts,
                                        double metres, struct ap_accuracy *out, struct ap_diag *diag);

#endif
