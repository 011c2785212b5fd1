/* validity.h: the model-validity ledger of one flight: where it left a model's valid
 * range (a Mach number beyond the drag table, an altitude beyond the atmosphere table,
 * a net thrust clamped at 0 by back-pressure, the step budget spent), as spans of time
 * with the altitudes flown in them. A flight fills it only when asked
 * (ap_flight_run_ledger): sweeps and dispersions never pay for it. */
#ifndef AP_VALIDITY_H
#define AP_VALIDITY_H

#include <stddef.h>

#include "atmos.h"

enum ap_validity_kind {
	AP_VALID_MACH_ABOVE_CD,  /* Mach above the drag table's last point: Cd held at its last value */
	AP_VALID_MACH_BELOW_CD,  /* Mach below its first point: Cd held at its first value */
	AP_VALID_ALT_ABOVE_ATM,  /* altitude above the atmosphere's top: the top's air held */
	AP_VALID_ALT_BELOW_ATM,  /* altitude below its bottom: the bottom's air held */
	AP_VALID_THRUST_CLAMPED, /* back-pressure: the net thrust T_vac - p_a A_e clamped at 0 */
	AP_VALID_STEP_BUDGET,    /* the step budget ran out: the flight stopped there */
	AP_VALID_NKINDS
};

/* The most spans a ledger keeps; more (a flight dithering about a limit) are counted in
 * 'dropped'. */
#define AP_VALIDITY_MAX 24

struct ap_validity_span {
	enum ap_validity_kind kind;
	double t_start, t_end;  /* s, located on the steps' dense output (see ap_flight_run_ledger) */
	double h_min, h_max;    /* m, the altitudes over the span (its ends and the step ends inside) */
	double limit;           /* the limit passed: a Mach number, an altitude (m); the budget (steps) */
	double extreme;         /* the farthest beyond it: the highest (lowest) Mach or altitude; NAN
	                           for the clamp and the budget */
	int stage;              /* thrust_clamped: the stage, from 1; else 0 */
};

struct ap_validity {
	size_t n;
	size_t dropped;
	struct ap_validity_span span[AP_VALIDITY_MAX];
	int open[AP_VALID_NKINDS]; /* while flying: 1 + the index of each kind's open span, 0 none */
};

/* The limits of the tables a flight reads: the atmosphere's altitudes (m) and the drag
 * table's Mach numbers; 'drag' 0 leaves the Mach limits out (-inf, inf: Cd is unused). */
struct ap_validity_limits {
	double h_lo, h_hi, mach_lo, mach_hi;
};

void ap_validity_limits_get(struct ap_validity_limits *lim, const struct ap_atmos *atm, const struct ap_aero *aero,
                            int drag);

/* Empty 'l'. */
void ap_validity_init(struct ap_validity *l);

/* Open a span of 'kind' at (t, h): 'limit' the limit passed, 'value' the quantity there,
 * 'stage' (thrust_clamped) the stage from 1. A kind already open is left as it is. */
void ap_validity_open(struct ap_validity *l, enum ap_validity_kind kind, double t, double h, double limit,
                      double value, int stage);

/* Extend the open span of 'kind' (if any) to (t, h) with the quantity 'value' there. */
void ap_validity_extend(struct ap_validity *l, enum ap_validity_kind kind, double t, double h, double value);

/* Close the open span of 'kind' (if any) at (t, h). */
void ap_validity_close(struct ap_validity *l, enum ap_validity_kind kind, double t, double h);

/* Close every open span at the flight's end (t, h). */
void ap_validity_close_all(struct ap_validity *l, double t, double h);

/* The ledger's JSON name of 'kind': "mach_above_cd_table", "altitude_above_atmosphere" ... */
const char *ap_validity_kind_name(enum ap_validity_kind kind);

/* Span 's' in words into 'buf' (returned): "Mach up to 14.78, beyond the drag table's last
 * point, Mach 5.497 (Cd held at its last value), from 1100.6 s to 1198.3 s, at 0.0 to
 * 378.9 km". */
const char *ap_validity_span_text(const struct ap_validity_span *s, char *buf, size_t size);

/* The same without the times and altitudes (for a table that shows them apart). */
const char *ap_validity_span_what(const struct ap_validity_span *s, char *buf, size_t size);

#endif
