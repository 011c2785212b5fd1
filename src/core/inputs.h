/* inputs.h: the model's inputs that studies perturb by name (issue 12): dispersions draw
 * them, trade factors differentiate against them, optimisers vary them. A name is one of
 *   payload_kg                                  the payload (kg)
 *   stageN.thrust_scale                         thrust x s at the same burn time (impulse x s)
 *   stageN.burn_time_scale                      burn time x s at the same impulse (thrust / s)
 *   stageN.propellant_scale                     propellant x s at the same Isp and burn time
 *   stageN.inert_scale                          burnout (inert) mass x s
 *   stageN.thrust_n, stageN.burn_time_s,        the same four as absolute values (N, s, kg,
 *   stageN.propellant_kg, stageN.inert_kg       kg): trade factors per unit
 *   cd_scale, density_scale                     drag coefficient, air density in drag x s
 *   a [launch] key (altitude_m, mach, ...)      the launch conditions (makes the flight 3-DOF)
 * A _scale has the nominal 1; the others the vehicle's own value. A stage flying a thrust
 * curve takes only the inert inputs (its curve is not rescaled). */
#ifndef AP_INPUTS_H
#define AP_INPUTS_H

#include <stddef.h>

#include "flight.h"
#include "status.h"
#include "vehicle.h"

enum ap_input_kind {
	AP_IN_PAYLOAD,
	AP_IN_THRUST_SCALE, AP_IN_BURN_TIME_SCALE, AP_IN_PROPELLANT_SCALE, AP_IN_INERT_SCALE,
	AP_IN_THRUST, AP_IN_BURN_TIME, AP_IN_PROPELLANT, AP_IN_INERT,
	AP_IN_CD_SCALE, AP_IN_DENSITY_SCALE,
	AP_IN_LAUNCH
};

struct ap_input {
	enum ap_input_kind kind;
	size_t stage;      /* 0-based, for the stage inputs */
	char name[48];     /* as written: "stage2.thrust_scale" */
};

/* Parse input 'name' for vehicle 'v' (its stage count). AP_EINVAL naming the valid names
 * on an unknown one, or a stage out of range, or a curve stage's thrust input. */
enum ap_status ap_input_parse(struct ap_input *in, const char *name, const struct ap_vehicle *v,
                              struct ap_diag *diag);

/* 1 for a _scale input (nominal 1, a dispersion's ARGS are deviations from 1). */
int ap_input_is_scale(const struct ap_input *in);

/* The same from the name alone, before it is bound to a vehicle ("cd_scale",
 * "stage2.thrust_scale": 1; "payload_kg", "stage2.thrust_n", an unknown name: 0). */
int ap_input_name_is_scale(const char *name);

/* The input's nominal value on 'v' with 'o' (1 for a scale). */
double ap_input_nominal(const struct ap_input *in, const struct ap_vehicle *v, const struct ap_flight_opts *o);

/* Set the input to 'value' on 'v' (a copy of the nominal vehicle; its stage masses,
 * flows and times recomputed) and 'o' (drag_scale). AP_EINVAL for a value out of range
 * (a mass or scale not above 0, a launch value outside its range); 'v' and 'o' may then be
 * partly changed: apply to a copy. */
enum ap_status ap_input_apply(const struct ap_input *in, double value, struct ap_vehicle *v, struct ap_flight_opts *o,
                              struct ap_diag *diag);

#endif
