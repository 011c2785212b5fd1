/* verify.h: the verification suite: checks of the program against numbers that come
 * from outside it -- closed forms written out here (a drag-free burn and coast in
 * uniform gravity, Tsiolkovsky, vis-viva), convergence orders measured from runs at
 * h, h/2, h/4 (Euler 1, RK4 4; DOPRI5's error falling with its tolerance), a
 * publication's reported numbers (handed in by the caller: the reference file lives in
 * the report layer) and the published tables of the U.S. Standard Atmosphere 1976.
 * `apogee verify` prints them; the report's verification section shows the same checks.
 * Nothing here prints. */
#ifndef AP_VERIFY_H
#define AP_VERIFY_H

#include "atmos.h"
#include "flight.h"
#include "vehicle.h"

enum ap_verify_group {
	AP_VERIFY_CLOSED_FORM,  /* a flight against a closed form of its equations */
	AP_VERIFY_ORDER,        /* a method's measured order of convergence */
	AP_VERIFY_REFERENCE,    /* a reported number (the paper's) */
	AP_VERIFY_ATMOSPHERE,   /* the 1976 standard against its published tables */
	AP_VERIFY_NGROUPS
};

#define AP_VERIFY_MAX 64

struct ap_verify_check {
	enum ap_verify_group group;
	char id[40];          /* stable: "vacuum-coast-apogee", "euler-order", "us1976-density-11km" */
	char what[96];        /* what is checked, in words */
	char source[96];      /* where the expected value comes from */
	char unit[16];        /* the unit of expected and achieved ("" for a pure number) */
	double expected;      /* from outside the program */
	double achieved;      /* the program's */
	double tol;           /* the tolerance on 'error': in 'unit', or relative when 'rel' */
	int rel;
	double error;         /* achieved - expected, over |expected| when 'rel' */
	int pass;             /* |error| <= tol (NAN never passes) */
};

struct ap_verify_suite {
	struct ap_verify_check check[AP_VERIFY_MAX];
	size_t n;
};

/* "closed-form", "order", "reference", "atmosphere": the names --group takes and the
 * JUnit classname's last part. */
const char *ap_verify_group_name(enum ap_verify_group g);

/* "closed form", "order of convergence", "reference", "atmosphere": for a table. */
const char *ap_verify_group_title(enum ap_verify_group g);

/* The group named 'name' (ap_verify_group_name) into '*g': 0, or -1 if there is none. */
int ap_verify_group_parse(const char *name, enum ap_verify_group *g);

void ap_verify_init(struct ap_verify_suite *s);

/* Append a check and judge it: error and pass from the values and the tolerance. The
 * strings are copied (and cut to their fields). Returns the check, or NULL when the
 * suite is full (AP_VERIFY_MAX; nothing is added). */
struct ap_verify_check *ap_verify_add(struct ap_verify_suite *s, enum ap_verify_group g, const char *id,
                                      const char *what, const char *source, double expected, double achieved,
                                      double tol, int rel, const char *unit);

/* The checks that failed. */
size_t ap_verify_failures(const struct ap_verify_suite *s);

/* Whether the closed forms hold for 'v': every stage a constant thrust (no thrust curve,
 * no nozzle exit area) flown straight up (no [launch]). If not, 0 with 'why' (size
 * 'size') saying what breaks them. */
int ap_verify_closed_form_applies(const struct ap_vehicle *v, char *why, size_t size);

/* The closed-form checks on 'v' (ap_verify_closed_form_applies must hold): DOPRI5 at a
 * tight tolerance without drag in uniform gravity against the stage-by-stage closed
 * form (each stage's delta-v, the burnout speed and altitude, the coast's apogee and
 * its time, the Tsiolkovsky ideal), and in inverse-square gravity against vis-viva from
 * its burnout state. 'base' gives the step budget and cancel flag (its method, model and
 * tolerances are not used). A flight's error as ap_flight_run; AP_EINVAL for a vehicle
 * without stages. */
enum ap_status ap_verify_closed_forms(struct ap_verify_suite *s, const struct ap_vehicle *v,
                                      const struct ap_atmos *atm, const struct ap_aero *aero,
                                      const struct ap_flight_opts *base, struct ap_diag *diag);

/* The orders of convergence on the same drag-free, uniform-gravity flight of 'v', each
 * error measured against the closed form: Euler's (burnout speed at dt 0.04, 0.02,
 * 0.01 s) and RK4's (apogee at dt 2, 1, 0.5 s) from the last halving, and DOPRI5's
 * decades of apogee error per decade of rtol from 1e-6 to 1e-10. Errors as above. */
enum ap_status ap_verify_orders(struct ap_verify_suite *s, const struct ap_vehicle *v, const struct ap_atmos *atm,
                                const struct ap_aero *aero, const struct ap_flight_opts *base, struct ap_diag *diag);

/* The 1976 standard 'us' (a loaded us1976 atmosphere) against its published values:
 * temperature, pressure and density at the layer bases and at geometric altitudes up to
 * 1000 km (U.S. Standard Atmosphere, 1976, NOAA/NASA/USAF, NASA-TM-X-74335). This
 * function can't fail (a full suite keeps what fits). */
void ap_verify_us1976(struct ap_verify_suite *s, const struct ap_atmos *us);

/* A reported number as a check: 'text' is the value as printed (e.g. "1145", "8.155",
 * "1170"), 'achieved' ours in the same unit. The tolerance is one unit in the printed
 * number's last significant digit (an integer's trailing zeros are not significant: the
 * paper's "1200" is a round figure), so a match is agreement to the reported digits,
 * allowing for a last digit truncated rather than rounded. A 'text' that is not a number
 * gives a check that fails. */
struct ap_verify_check *ap_verify_reported(struct ap_verify_suite *s, const char *id, const char *what,
                                           const char *source, const char *text, double achieved,
                                           const char *unit);

/* One unit in the last significant digit of 'text' (see ap_verify_reported); NAN when
 * it is not a number. */
double ap_verify_printed_unit(const char *text);

#endif
