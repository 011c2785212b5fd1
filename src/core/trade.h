/* trade.h: trade factors: the derivative of a flight's outputs (apogee; for a 3-DOF
 * flight the final orbit's perigee too) with respect to one named input (inputs.h), by
 * central differences whose step is halved until two successive differences agree.
 * Also the outputs that studies read by name (apogee_m, liftoff_mass_kg, ...), which the
 * optimiser (optimize.h) shares. */
#ifndef AP_TRADE_H
#define AP_TRADE_H

#include <stddef.h>

#include "atmos.h"
#include "flight.h"
#include "inputs.h"
#include "status.h"
#include "vehicle.h"

/* --- outputs by name */
enum ap_output {
	AP_OUT_APOGEE,          /* apogee_m */
	AP_OUT_T_APOGEE,        /* t_apogee_s */
	AP_OUT_H_MAX,           /* h_max_m */
	AP_OUT_PERIGEE,         /* perigee_alt_m: the final osculating orbit's (3-DOF) */
	AP_OUT_ORBIT_APOGEE,    /* apogee_alt_m: the final orbit's apogee altitude (3-DOF) */
	AP_OUT_LIFTOFF_MASS,    /* liftoff_mass_kg (the vehicle's, no flight needed) */
	AP_OUT_PAYLOAD,         /* payload_kg (the vehicle's) */
	AP_OUT_Q_MAX,           /* q_max_ascent_pa */
	AP_OUT_ACCEL_MAX,       /* accel_max_ascent_g0 */
	AP_OUT_MACH_MAX,        /* mach_max_ascent */
	AP_OUT_N
};

/* The names above, for messages: "apogee_m, t_apogee_s, ...". */
extern const char ap_output_names[];

/* The output named 'name' (as in the JSON of `apogee fly`), or -1. */
int ap_output_find(const char *name);
const char *ap_output_name(enum ap_output k);

/* 1 if output 'k' needs the flight past its apogee (the ascent's maxima). */
int ap_output_needs_descent(enum ap_output k);

/* Output 'k' of flight 'r' of vehicle 'v' (NAN where the flight did not reach it). */
double ap_output_value(enum ap_output k, const struct ap_vehicle *v, const struct ap_flight_result *r);

/* --- trade factors */
#define AP_TRADE_MAX_OUTPUTS 4
#define AP_TRADE_MAX_INPUTS (2 + 4 * AP_MAX_STAGES + 2)

struct ap_trade_opts {
	double rel_step;     /* the first step h, relative to the nominal (default 1e-3); an
	                        input nominally 0 starts at h = rel_step itself */
	double agreement;    /* two successive differences agree when they differ by at most
	                        this, relative (default 1e-4) */
	unsigned max_halvings; /* at most this many halvings of h (default 12) */
};

void ap_trade_opts_default(struct ap_trade_opts *t);

/* One input's trade factors. */
struct ap_trade_factor {
	struct ap_input input;
	char key[64];          /* the JSON key: "stage1_inert_m_per_kg" */
	const char *unit;      /* the input's unit: "kg", "N", "s", "unit", "m" */
	double nominal;        /* the input's nominal value */
	double h;              /* the step of the difference reported */
	double d[AP_TRADE_MAX_OUTPUTS]; /* d(output k)/d(input), output unit per input unit */
	double agreement;      /* max over the outputs of |D(h) - D(2h)| / |D(h)| */
	int converged;         /* 1 if 'agreement' is within the options' */
	int one_sided;         /* 1: the nominal sits at the input's lower end (an altitude of
	                          0): the second-order one-sided difference (-3f0 + 4f1 - f2)/2h */
	unsigned flights;      /* flights flown for this input */
};

struct ap_trade {
	size_t noutputs;
	enum ap_output output[AP_TRADE_MAX_OUTPUTS]; /* apogee_m; perigee_alt_m for 3-DOF */
	double nominal[AP_TRADE_MAX_OUTPUTS];        /* the outputs of the nominal flight */
	size_t n;
	struct ap_trade_factor f[AP_TRADE_MAX_INPUTS];
	unsigned flights;                            /* all flights, the nominal one included */
};

/* The factors of 'noutputs' outputs 'out' with respect to input 'in' on vehicle 'v' flown
 * with 'o' (a struct copy of 'v' is perturbed; 'v' is not changed), into 'f'. The
 * central difference (f(x+h) - f(x-h)) / 2h starts at h = t->rel_step |x| and is halved
 * until two successive ones agree to t->agreement for every output, or max_halvings is
 * reached ('f->converged' 0; not an error). 'f0' holds the outputs at the nominal (used by
 * the one-sided form). Errors: a flight's (AP_ESIM, AP_ECANCEL ...) or an input value
 * refused (AP_EINVAL), with the input named. */
enum ap_status ap_trade_factor_run(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                                   const struct ap_flight_opts *o, const struct ap_trade_opts *t,
                                   const struct ap_input *in, const enum ap_output *out, size_t noutputs,
                                   const double *f0, struct ap_trade_factor *f, struct ap_diag *diag);

/* Every designer's trade factor of 'v': payload_kg; each stage's inert_kg, propellant_kg,
 * thrust_n and burn_time_s (a stage flying a thrust curve: inert_kg only); cd_scale; and,
 * for a 3-DOF vehicle (ap_vehicle_is_3dof), the launch altitude_m (a 1-D vehicle leaves
 * it out: setting it would make the flight 3-DOF, a different model). The outputs are
 * apogee_m, and perigee_alt_m for a 3-DOF vehicle. */
enum ap_status ap_trade_run(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                            const struct ap_flight_opts *o, const struct ap_trade_opts *t, struct ap_trade *res,
                            struct ap_diag *diag);

/* The factor of output index 'k' for the input named 'name' in 'res', NAN if absent. */
double ap_trade_get(const struct ap_trade *res, const char *name, size_t k);

#endif
