/* motor.h: a solid rocket motor as a catalog describes it, held in SI units.
 * Motors are read from INI sections whose keys carry their unit as a suffix
 * (propellant_lbm or propellant_kg, avg_thrust_lbf or avg_thrust_n, ...): the catalog's
 * own units stay in the data files and are converted once, here.
 *
 * A motor may also carry a thrust curve, 'thrust_curve = FILE[:NAME]' (.eng, .rse or
 * .csv; see curve.h): a bare FILE is in the motors folder (a motor file's own folder), a
 * FILE with a '/' is relative to the folder of the file that names it, never absolute
 * and never through '..'. With a curve, burn_time and avg_thrust may be left out (the
 * curve's burn time and average are used), and a stated total impulse must agree with
 * the curve's within 1 %. The nozzle's exit area, for the back-pressure term, is
 * 'exit_area_m2 = A' or 'nozzle_exit_diameter_m = D' (one of them, finite and positive);
 * without either, an .rse curve's exit diameter gives it; else there is none. */
#ifndef AP_MOTOR_H
#define AP_MOTOR_H

#include "curve.h"
#include "status.h"

struct ap_motor {
	char name[64];
	double burn_time;     /* s */
	double total_impulse; /* N s; after ap_motor_finish, thrust x burn time when not given */
	int impulse_derived;  /* 1: total_impulse is thrust x burn time, not a catalog figure */
	double thrust;        /* N, burn-time average */
	double m_loaded;      /* kg, loaded motor */
	double m_prop;        /* kg, propellant */
	double m_case;        /* kg (0 when not given) */
	double m_nozzle;      /* kg (0 when not given) */
	double m_other;       /* kg (0 when not given) */
	double m_burnout;     /* kg, motor after burnout */
	double diameter;      /* m */
	double length;        /* m (0 when not given: unknown) */
	double exit_area;     /* m^2, nozzle exit area (exit_area_m2 or nozzle_exit_diameter_m);
	                         0: no back-pressure term (the paper's model) */
	struct ap_curve *curve; /* the thrust curve (thrust_curve = FILE[:NAME]), NULL: the
	                           constant average thrust (the paper's). Owned by the vehicle
	                           or motor it was loaded into (ap_vehicle_free, ap_motor_free);
	                           struct copies borrow it. */
	char *path;           /* the motor file read (ap_motor_load, ap_motor_catalog_load):
	                         malloc'd, owned and borrowed as 'curve' is; NULL for a motor
	                         a vehicle file defines itself ([motor NAME]) */
	unsigned set;         /* which keys were given (internal bookkeeping) */
	int line[16];         /* the line each was given at, 0 if unknown (internal) */
};

/* Reset 'm' to an empty motor named 'name'. */
void ap_motor_init(struct ap_motor *m, const char *name);

/* Release the thrust curve and path 'm' owns (a motor loaded by ap_motor_load or
 * ap_motor_catalog_load) and set them to NULL. A motor without a curve, or NULL, is
 * fine. Never call it on a struct copy that borrows its curve. */
void ap_motor_free(struct ap_motor *m);

/* Where the curve 'spec' ("FILE" or "FILE:NAME", a thrust_curve value in the file
 * 'file_path') is, into 'out' ('size' bytes): a bare FILE (no '/') is 'motor_dir'/FILE,
 * one with a '/' is relative to the folder of 'file_path'. An absolute path, a '..'
 * component or a bare name starting with '.' is AP_EDATA, as is a path too long. */
enum ap_status ap_motor_curve_path(char *out, size_t size, const char *file_path, const char *motor_dir,
                                   const char *spec, struct ap_diag *diag);

/* Load the curve 'spec' (the thrust_curve value given at 'line' of 'file_path'; bare
 * names in 'motor_dir') into a new heap curve that 'm' then owns, replacing (and
 * freeing) any it had. Checks a total impulse 'm' states against the curve's (within 1 %,
 * else AP_EDATA "file:line: ..." naming both), and takes an exit area from the curve's
 * exit diameter when 'm' gives none. On error 'm' is unchanged. */
enum ap_status ap_motor_attach_curve(struct ap_motor *m, const char *file_path, int line, const char *motor_dir,
                                     const char *spec, struct ap_diag *diag);

/* Replace the curve 'm' borrows (a struct copy's) by a deep copy it owns. No curve: AP_OK.
 * AP_ENOMEM leaves 'm' without a curve. */
enum ap_status ap_motor_own_curve(struct ap_motor *m, struct ap_diag *diag);

/* Apply one INI key to 'm'. Returns AP_EINVAL with a message naming the key and what
 * would be valid for an unknown key, a repeated key, a bad unit or a value that is not a
 * finite positive number. */
enum ap_status ap_motor_set_key(struct ap_motor *m, const char *key, const char *value,
                                struct ap_diag *diag);

/* ap_motor_set_key for a key read at line 'line' of a file, so that a quantity given
 * twice names the line of the first. */
enum ap_status ap_motor_set_key_at(struct ap_motor *m, const char *key, const char *value, int line,
                                   struct ap_diag *diag);

/* Catalog masses are rounded (to a pound in the ATK catalog), so propellant plus burnout
 * mass may exceed the loaded mass by this fraction of it before a motor is refused. */
#define AP_MOTOR_MASS_ROUNDING 1e-3

/* Check that every required key was given and the masses are consistent: propellant and
 * burnout each below loaded, and propellant plus burnout at most the loaded mass (within
 * AP_MOTOR_MASS_ROUNDING of it). */
enum ap_status ap_motor_check(const struct ap_motor *m, struct ap_diag *diag);

/* ap_motor_check, then fill what the catalog may leave out: a total impulse not given is
 * the curve's, or the average thrust times the burn time (impulse_derived = 1); with a
 * curve, a burn time or average thrust not given is the curve's. */
enum ap_status ap_motor_finish(struct ap_motor *m, struct ap_diag *diag);

/* Load the motor in section [motor] of 'path' (checked and finished), with its thrust
 * curve when it names one ('m' then owns it: ap_motor_free). Errors read
 * "path:line: ..."; on error 'm' owns nothing. */
enum ap_status ap_motor_load(struct ap_motor *m, const char *path, struct ap_diag *diag);

/* The largest physical stage mass fraction: loaded over burnout mass. */
double ap_motor_mr_max(const struct ap_motor *m);

/* Standard gravity, m/s^2: the g0 of a specific impulse in seconds by definition (and the
 * catalog's lbf s/lbm), not the model's surface gravity AP_G0 = 9.820 (0.14 % apart). */
#define AP_MOTOR_ISP_G0 9.80665

/* Specific impulse in s: total impulse / (propellant mass x AP_MOTOR_ISP_G0); thrust x
 * burn time stands in for a total impulse not given. This function can't fail. */
double ap_motor_isp(const struct ap_motor *m);

/* Load catalog motor 'name' from 'dir'/name.ini. A name with no such file is AP_EDATA
 * naming the file, listing the catalog's names and 'nextra' names of 'extra' (e.g. a
 * vehicle file's own [motor NAME] sections; may be NULL) and suggesting the nearest. */
enum ap_status ap_motor_catalog_load(struct ap_motor *m, const char *dir, const char *name,
                                     const char (*extra)[64], size_t nextra, struct ap_diag *diag);

/* The catalog's motor names (the stems of 'dir'/ *.ini), sorted, into 'names' (at most
 * 'max'). Returns how many, 0 when the folder cannot be read. */
size_t ap_motor_catalog_names(const char *dir, char (*names)[64], size_t max);

/* Of 'names' ('n'), the one nearest 'name' (edit distance ignoring case, where letters
 * missing from 'name' cost least), or NULL when none is near. */
const char *ap_motor_nearest(const char *name, const char (*names)[64], size_t n);

#endif
