/* flight3.h: the point-mass flight in three dimensions over a spherical, optionally
 * rotating planet (issue 11), of which the paper's vertical flight is one case. The
 * state is the position and velocity in an Earth-centred inertial frame (ECI = the
 * Earth-fixed frame at t = 0) with four loss integrals; the atmosphere turns with the
 * planet, a wind table adds to it, and each stage steers as its vehicle file says. It
 * flies on the generic integrators of ode.h (the same Euler, RK4 and DOPRI5) and fills
 * the same struct ap_flight_result as the 1-D flight, plus its 3-DOF fields.
 * ap_flight_run calls it for a vehicle with a [launch] or [planet] section, steering,
 * or a [body]; call it directly to fly any vehicle so (a vertical launch reproduces the
 * 1-D numbers: check_flight3). */
#ifndef AP_FLIGHT3_H
#define AP_FLIGHT3_H

#include "flight.h"

enum ap_status ap_flight3_run(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                              const struct ap_flight_opts *opts, struct ap_flight_result *r,
                              struct ap_trace *trace, struct ap_diag *diag);

/* ap_flight3_run with the model-validity ledger (see ap_flight_run_ledger; NULL: none). */
enum ap_status ap_flight3_run_ledger(const struct ap_vehicle *v, const struct ap_atmos *atm,
                                     const struct ap_aero *aero, const struct ap_flight_opts *opts,
                                     struct ap_flight_result *r, struct ap_trace *trace,
                                     struct ap_validity *ledger, struct ap_diag *diag);

#endif
