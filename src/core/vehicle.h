/* vehicle.h: a stack of 1..AP_MAX_STAGES solid-motor stages under a payload, and the
 * paper's mass model: a stage's mass fraction MR_n = m0_n / mf_n fixes its initial and
 * burnout masses from the motor's propellant, m0_n = MR_n/(MR_n - 1) mp_n and
 * mf_n = mp_n/(MR_n - 1). Stage n+1 ignites when stage n burns out.
 * Or a body without stages (drop tests, verification). With it, what a 3-DOF flight over
 * a rotating planet needs: where and how it starts ([launch]), the planet ([planet]),
 * each stage's steering and the wind. */
#ifndef AP_VEHICLE_H
#define AP_VEHICLE_H

#include <stddef.h>

#include "model.h"
#include "motor.h"
#include "status.h"
#include "table.h"

/* A mass fraction within this of a motor's maximum is taken as the maximum, so the
 * 4-decimal maxima apogee prints (11.5534 for 11.55339...) are accepted back. */
#define AP_MR_ROUNDING 5e-5

/* Where and how the flight starts: the [launch] section, or the launch options. Without
 * either ('set' 0) the flight is the paper's: vertical, from the ground, at rest. */
struct ap_launch {
	int set;                      /* the section (with a key) or a launch option was given */
	double latitude_deg;          /* deg, -90..90 (default 0) */
	double longitude_deg;         /* deg east, normalised to (-180, 180] (default 0) */
	double altitude_m;            /* m above the surface, >= 0 (default 0) */
	double speed_mps;             /* m/s relative to the ground, >= 0 (default 0; 0 with mach) */
	double mach;                  /* the speed as a Mach number at the launch altitude, >= 0;
	                                 NAN unless given (then speed_mps is the speed) */
	double flight_path_angle_deg; /* deg above the local horizontal, -90..90 (default 90:
	                                 straight up, the paper's flight) */
	double heading_deg;           /* deg from north, clockwise, 0..360 (default 0: north) */
	double ignition_delay_s;      /* s, >= 0: free fall or carried flight from the launch
	                                 (t = 0) until stage 1 lights (default 0) */
};

/* The launch keys, in the order of the fields above; AP_LAUNCH_NKEYS of them. */
#define AP_LAUNCH_NKEYS 8
extern const char *const ap_launch_keys[AP_LAUNCH_NKEYS];

/* The planet the vehicle flies over: the [planet] section. The defaults are the paper's
 * model: radius AP_RE, mu = AP_G0 AP_RE^2 (so the surface gravity is AP_G0), no rotation
 * (7.292115e-5 rad/s is the rotating Earth), no J2. */
struct ap_planet_def {
	int set;               /* the section was given (with a key) */
	double radius_m;       /* m, > 0 (default AP_RE) */
	double mu_m3_s2;       /* m^3/s^2, gravitational parameter G M, > 0 (default AP_G0 AP_RE^2) */
	double rotation_rad_s; /* rad/s about the polar axis, any finite value (negative:
	                          retrograde; default 0) */
	double j2;             /* 1, the second zonal harmonic, 0..1 (default 0; Earth 1.08263e-3) */
};

/* How a stage points its thrust. */
enum ap_steer_kind {
	AP_STEER_VERTICAL,      /* along the local vertical (the paper's; the default) */
	AP_STEER_FIXED,         /* a fixed elevation and azimuth */
	AP_STEER_GRAVITY_TURN,  /* vertical, a pitch kick, then along the air-relative velocity */
	AP_STEER_PITCH_PROGRAM  /* pitch from a table of time, in the launch heading's plane */
};

/* A stage's steering: the keys of its [stage N] section. The loader checks the values;
 * the flight code flies them. Times are since the launch (t = 0, before any ignition
 * delay). */
struct ap_steering {
	enum ap_steer_kind kind;
	double elevation_deg;         /* FIXED: deg above the local horizontal, -90..90 (required);
	                                 90 otherwise */
	double azimuth_deg;           /* FIXED: deg from north, clockwise, 0..360; NAN: the launch
	                                 heading */
	double turn_start_s;          /* GRAVITY_TURN: s since launch, >= 0, when the kick comes;
	                                 NAN unless given */
	double turn_start_altitude_m; /* GRAVITY_TURN: m above the surface, >= 0, where the kick
	                                 comes; NAN unless given (exactly one of the two is) */
	double pitch_kick_deg;        /* GRAVITY_TURN: deg from the vertical towards the launch
	                                 heading, 0..90 (required); 0 otherwise */
	struct ap_table *pitch;       /* PITCH_PROGRAM: x time since launch (s), column 0 pitch
	                                 (deg above the local horizontal, -90..90); owned by the
	                                 stage; NULL otherwise */
	char *pitch_path;             /* PITCH_PROGRAM: the file 'pitch' was read from
	                                 (malloc'd, owned with 'pitch'); NULL otherwise */
};

/* "vertical", "fixed", "gravity_turn" or "pitch_program"; "?" for another value. */
const char *ap_steer_name(enum ap_steer_kind k);

/* The steering named 'text' (as ap_steer_name writes it) into '*out': 0, or -1 if 'text'
 * names none ('*out' unchanged). */
int ap_steer_parse(const char *text, enum ap_steer_kind *out);

struct ap_stage {
	struct ap_motor motor;
	double mr;      /* stage mass fraction m0/mf */
	double mr_max;  /* the motor's loaded/burnout mass: the lightest possible stage */
	double m0;      /* kg, initial stage mass */
	double mf;      /* kg, burnout stage mass (dropped at burnout; the last is kept) */
	double mdot;    /* kg/s, average propellant flow, mp / burn time (the constant flow of
	                   a constant burn; with a curve the flow follows the thrust) */
	double t_ignite;  /* s, ignition time (sum of the earlier burn times) */
	double t_burnout; /* s, burnout time: t_ignite + ap_stage_burn_time */
	struct ap_steering steer; /* how it points its thrust (its pitch table is the stage's) */
};

struct ap_vehicle {
	char path[4096];     /* the file it was loaded from (ap_vehicle_load) */
	char name[128];
	char atmosphere[64]; /* atmosphere table: a name (data/atmosphere/<name>.csv) or a
	                        path relative to the vehicle file's folder (ap_vehicle_table_path) */
	char aero[64];       /* drag table, the same way (data/aero/<name>.csv); for a body
	                        with a constant cd, "constant Cd <cd>" (no table) */
	char wind[64];       /* wind table, the same way (data/wind/<name>.csv); "" for none */
	double payload;      /* kg; a body's mass_kg */
	double ref_area;     /* m^2, drag reference area: the largest motor's cross-section
	                        unless the file sets reference_diameter_*; a body's
	                        reference_area_m2 */
	size_t nstages;      /* 1..AP_MAX_STAGES; 0 for a body */
	struct ap_stage stage[AP_MAX_STAGES];
	struct ap_launch launch;
	struct ap_planet_def planet;
	int body;            /* a [body] section: no stages */
	double body_cd;      /* 1, a body's constant drag coefficient; NAN when it names an
	                        aero table (and for a vehicle with stages) */
};

/* Load a vehicle definition from 'path' into 'v' (overwritten: free a loaded one first).
 * Motors named in 'motor = NAME' are looked up first in the file's own [motor NAME]
 * sections, then as 'motor_dir'/NAME.ini. A [motor NAME] section may name a
 * thrust_curve, and so may a [stage N] section, whose curve overrides its motor's for
 * that stage (paths as in motor.h: bare names in 'motor_dir', others relative to the
 * vehicle file's folder). A [stage N] with steering = pitch_program reads its table
 * (ap_stage_pitch_load) by ap_vehicle_table_path's rules, folder "pitch", in the data
 * folder that holds 'motor_dir' (its parent: callers pass DATA/motors). Each stage owns
 * its curve and pitch table: release them with ap_vehicle_free; a struct copy of 'v'
 * borrows them. The wind table is only named (v->wind): the caller loads it
 * (ap_vehicle_wind_load). Without [launch] and [planet] sections 'v->launch' and
 * 'v->planet' hold the defaults with 'set' 0. Errors are AP_EDATA with "path:line: ...";
 * on error 'v' owns nothing. */
enum ap_status ap_vehicle_load(struct ap_vehicle *v, const char *path, const char *motor_dir,
                               struct ap_diag *diag);

/* Release every stage's thrust curve and pitch table (a vehicle from ap_vehicle_load).
 * NULL, a vehicle without them, and a second call are fine; never call it on a copy that
 * borrows them. */
void ap_vehicle_free(struct ap_vehicle *v);

/* Does 'v' need the 3-DOF flight: a launch or planet given (launch.set, planet.set) or a
 * stage steered other than vertically? 0: the paper's vertical flight. */
int ap_vehicle_is_3dof(const struct ap_vehicle *v);

/* The defaults: 'set' 0 and the values documented in the structs. */
void ap_launch_default(struct ap_launch *l);
void ap_planet_def_default(struct ap_planet_def *p);

/* Set launch key 'key' (one of ap_launch_keys) from the text 'value', checked against the
 * key's range (longitude_deg normalised to (-180, 180]); 'l->set' is not touched, nor is
 * the other of speed_mps and mach (the caller decides which one wins). Errors are
 * AP_EINVAL: "KEY: 'VALUE' is not a finite number", "KEY VALUE is outside LO..HI" or
 * "KEY VALUE is below 0", or an unknown key (the message lists the keys); 'l' is then
 * unchanged. */
enum ap_status ap_launch_set_key(struct ap_launch *l, const char *key, const char *value, struct ap_diag *diag);

/* Load a pitch program from 'path' into 't' (CSV: a header naming two columns whose units
 * are "(s)" and "(deg)", time since launch and pitch above the local horizontal; times
 * strictly increasing, pitches -90..90). AP_EDATA naming the file and line or data row
 * on error, 't' then empty. */
enum ap_status ap_stage_pitch_load(struct ap_table *t, const char *path, struct ap_diag *diag);

/* Load a wind table from 'path' into 't' (CSV: a header naming three columns whose units
 * are "(m)", "(m/s)" and "(m/s)": altitude above the surface, the wind's east and north
 * components; altitudes strictly increasing). AP_EDATA naming the file and line on
 * error, 't' then empty. */
enum ap_status ap_vehicle_wind_load(struct ap_table *t, const char *path, struct ap_diag *diag);

/* A stage's burn time (s): its curve's when it has one, else its motor's. */
double ap_stage_burn_time(const struct ap_stage *s);

/* A stage's total impulse (N s) as flown: its curve's, else its motor's (thrust x burn
 * time when the catalog gives none). */
double ap_stage_total_impulse(const struct ap_stage *s);

/* A stage's specific impulse (s): ap_stage_total_impulse / (m_prop AP_MOTOR_ISP_G0). */
double ap_stage_isp(const struct ap_stage *s);

/* Where the table 'spec' (a vehicle's 'atmosphere', 'aero', 'wind' or a stage's
 * 'pitch_program' value, checked when loaded)
 * is: a bare name (no '/') is 'data_dir'/'folder'/NAME.csv; a value with a '/' is a path
 * relative to the folder of the vehicle file 'vehicle_path' ("./mars.csv",
 * "tables/mars.csv"). A vehicle file may not name an absolute path or a path with a '..'
 * component: it can read tables in its own folder and below it, or the data folder's.
 * (Symbolic links are followed: the folder is its author's.) AP_EDATA if 'out' ('size'
 * bytes) is too small. */
enum ap_status ap_vehicle_table_path(char *out, size_t size, const char *vehicle_path, const char *data_dir,
                                     const char *folder, const char *spec, struct ap_diag *diag);

/* Set every stage's mass fraction from 'mr' ('n' values, n = v->nstages) and recompute
 * the masses. Each value must be finite, > 1 and at most the motor's maximum
 * (AP_MR_ROUNDING allowed). On error (AP_EINVAL) 'v' is unchanged. */
enum ap_status ap_vehicle_set_mr(struct ap_vehicle *v, const double *mr, size_t n,
                                 struct ap_diag *diag);

/* One mass fraction as a user writes it: a number, 'max' (the motor's maximum 'mr_max')
 * or 'half' (half of it). Returns 0 and sets '*out', or -1 if 'text' is none of these.
 * The value is not range-checked (ap_vehicle_set_mr does that). */
int ap_stage_mr_parse(const char *text, double mr_max, double *out);

/* Set every stage's mass fraction from 'text', a comma-separated list with one item per
 * stage, each as ap_stage_mr_parse reads it ("14.5,max,half"). Errors are AP_EINVAL
 * naming the item (a malformed list, a wrong count, a value out of range); on error 'v'
 * is unchanged. */
enum ap_status ap_vehicle_set_mr_text(struct ap_vehicle *v, const char *text, struct ap_diag *diag);

/* Set the payload mass; it must be finite and > 0. On error 'v' is unchanged. */
enum ap_status ap_vehicle_set_payload(struct ap_vehicle *v, double kg, struct ap_diag *diag);

/* Lift-off mass: payload plus every stage's m0 (kg). */
double ap_vehicle_mass0(const struct ap_vehicle *v);

/* Overall vehicle mass fraction: lift-off mass over payload mass. */
double ap_vehicle_mr_overall(const struct ap_vehicle *v);

/* The stage masses for mass fraction 'mr' and propellant 'mp' (kg). */
static inline double ap_stage_m0(double mr, double mp) { return mr / (mr - 1.0) * mp; }
static inline double ap_stage_mf(double mr, double mp) { return mp / (mr - 1.0); }

/* Set the input named 'key' to 'value', as a study that varies it does: payload_kg, a
 * [launch] key (ap_launch_keys; launch.set becomes 1; speed_mps drops a mach and the
 * other way round), or a steering key (elevation_deg, azimuth_deg, turn_start_s,
 * turn_start_altitude_m, pitch_kick_deg) for every stage steering that way, or for stage
 * N alone as "stageN.KEY". Range errors as in the vehicle file; AP_EINVAL for an unknown
 * key (the message lists them) or one no stage uses; 'v' is then unchanged. */
enum ap_status ap_vehicle_set_param(struct ap_vehicle *v, const char *key, double value, struct ap_diag *diag);

#endif
