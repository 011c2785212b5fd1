/* vehicle.c: vehicle definitions (INI) and the paper's stage mass model. */
#include <config.h>

#include "vehicle.h"
#include "inifile.h"
#include "text.h"

#include <ctype.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAX_INLINE_MOTORS AP_MAX_STAGES

/* The steering keys of a [stage N] section: which steering each belongs to and its range
 * (hi INFINITY: none above). pitch_program is a table, the others numbers. */
static const struct steer_key {
	const char *key;
	enum ap_steer_kind kind;
	double lo, hi;
	size_t off;  /* offsetof(struct ap_steering, ...) */
} steer_keys[] = {
	{ "elevation_deg", AP_STEER_FIXED, -90, 90, offsetof(struct ap_steering, elevation_deg) },
	{ "azimuth_deg", AP_STEER_FIXED, 0, 360, offsetof(struct ap_steering, azimuth_deg) },
	{ "turn_start_s", AP_STEER_GRAVITY_TURN, 0, INFINITY, offsetof(struct ap_steering, turn_start_s) },
	{ "turn_start_altitude_m", AP_STEER_GRAVITY_TURN, 0, INFINITY,
	  offsetof(struct ap_steering, turn_start_altitude_m) },
	{ "pitch_kick_deg", AP_STEER_GRAVITY_TURN, 0, 90, offsetof(struct ap_steering, pitch_kick_deg) },
	{ "pitch_program", AP_STEER_PITCH_PROGRAM, 0, 0, 0 },
};
enum { K_ELEVATION, K_AZIMUTH, K_TURN_S, K_TURN_ALT, K_KICK, K_PITCH, NSTEER_KEYS };

/* A mass fraction as written in the file: a number, or "max"/"half" of the motor's. */
enum mr_kind { MR_UNSET, MR_VALUE, MR_MAX, MR_HALF };

struct stage_spec {
	char motor[64];
	int motor_line;
	char curve[4096];       /* thrust_curve, overriding the motor's; "" if none */
	int curve_line;
	enum mr_kind mr_kind;
	double mr;
	int mr_line;
	int section_line;
	struct ap_steering steer;  /* the steering keys' values (steer.pitch unused here) */
	int steer_line;            /* the line of 'steering', 0 if not given */
	int steer_key_line[NSTEER_KEYS]; /* the line of each steer_keys[] key, 0 if not given */
	char pitch[256];           /* pitch_program's value */
};

struct load_ctx {
	struct ap_vehicle *v;
	struct stage_spec spec[AP_MAX_STAGES];
	size_t nspec;           /* highest stage number seen */
	struct ap_motor inline_motor[MAX_INLINE_MOTORS];
	char inline_id[MAX_INLINE_MOTORS][64];
	char inline_curve[MAX_INLINE_MOTORS][4096]; /* a [motor NAME]'s thrust_curve, "" if none */
	int inline_curve_line[MAX_INLINE_MOTORS];
	size_t ninline;
	int have_payload;       /* the line of payload_*, 0 until given */
	int ref_line;           /* the line of reference_diameter_*, 0 until given */
	double ref_diameter;    /* m, 0 = from the motors */
	int aero_line;          /* the line of [vehicle] aero, 0 until given */
	int launch_line[AP_LAUNCH_NKEYS]; /* the line of each [launch] key, 0 until given */
	int body_line;          /* the line of [body]'s first key, 0 if none */
	int body_key_line[4];   /* mass_kg, reference_area_m2, cd, aero: their lines */
	double body_mass, body_area, body_cd; /* kg, m^2, 1 */
	char body_aero[64];
	int first_stage_line;   /* the line of the first [stage N] key, 0 if none */
};

static const char *const body_keys[] = { "mass_kg", "reference_area_m2", "cd", "aero" };
enum { B_MASS, B_AREA, B_CD, B_AERO, NBODY_KEYS };

const char *const ap_launch_keys[AP_LAUNCH_NKEYS] = {
	"latitude_deg", "longitude_deg", "altitude_m", "speed_mps", "mach", "flight_path_angle_deg", "heading_deg",
	"ignition_delay_s"
};
enum { L_LAT, L_LON, L_ALT, L_SPEED, L_MACH, L_FPA, L_HEADING, L_DELAY };

/* "stage 3" -> 3; returns 0 when 'section' is not a stage section, -1 when it is one not
 * written as "stage N" (one space, N from 1 with no sign or leading zero), so that no two
 * spellings ("stage 1", "stage 01") can name one stage. */
static long stage_number(const char *section)
{
	char canon[32];
	char *end;
	long n;

	if (strncmp(section, "stage", 5) != 0 || !isspace((unsigned char)section[5]))
		return 0;
	n = strtol(section + 6, &end, 10);
	snprintf(canon, sizeof canon, "stage %ld", n);
	return n > 0 && strcmp(canon, section) == 0 ? n : -1;
}

/* Check a table key's value ('atmosphere', 'aero', 'wind', 'pitch_program'): a bare name
 * of the table in the data folder's 'folder', or a relative path below the vehicle file's
 * folder (see vehicle.h). */
static enum ap_status table_spec(char *out, size_t size, const char *key, const char *folder, const char *value,
                                 struct ap_diag *diag)
{
	const char *p = value;

	if (!value[0])
		return ap_diag_set(diag, AP_EDATA, "%s: no table named", key);
	if (strlen(value) >= size)
		return ap_diag_set(diag, AP_EDATA, "%s: '%s' is longer than %zu bytes", key, value, size - 1);
	if (value[0] == '/')
		return ap_diag_set(diag, AP_EDATA, "%s: '%s' is an absolute path (expected a table's name in the data "
		                   "folder's %s/ or a path relative to the vehicle file's folder)", key, value, folder);
	if (!strchr(value, '/') && value[0] == '.')
		return ap_diag_set(diag, AP_EDATA, "%s: '%s' is not a table's name (a name may not start with '.')",
		                   key, value);
	for (p = value; *p; p = strchr(p, '/') ? strchr(p, '/') + 1 : p + strlen(p))
		if (strncmp(p, "..", 2) == 0 && (p[2] == '/' || p[2] == '\0'))
			return ap_diag_set(diag, AP_EDATA, "%s: '%s' leaves the vehicle file's folder ('..' is not allowed)",
			                   key, value);
	ap_text_copy(out, size, value);
	return AP_OK;
}

/* 'value' of 'key' as a finite number from 'lo' to 'hi' into '*out' ('open': 'lo' itself
 * excluded, then 'lo' is 0; hi INFINITY: no bound above, lo -INFINITY: none below). The
 * message names the key and the value as written. AP_EINVAL on error, '*out' unchanged. */
static enum ap_status number_in(const char *key, const char *value, double lo, int open, double hi,
                                double *out, struct ap_diag *diag)
{
	double x;

	if (ap_parse_double(value, &x) != 0)
		return ap_diag_set(diag, AP_EINVAL, "%s: '%s' is not a finite number", key, value);
	if (isfinite(lo) && isfinite(hi) && !(x >= lo && x <= hi))
		return ap_diag_set(diag, AP_EINVAL, "%s %s is outside %g..%g", key, value, lo, hi);
	if (open && !(x > lo))
		return ap_diag_set(diag, AP_EINVAL, "%s %s is not positive", key, value);
	if (x < lo)
		return ap_diag_set(diag, AP_EINVAL, "%s %s is below %g", key, value, lo);
	*out = x;
	return AP_OK;
}

static enum ap_status vehicle_key(struct load_ctx *c, const char *key, const char *value,
                                  int line, struct ap_diag *diag)
{
	struct ap_vehicle *v = c->v;
	double x;

	if (strcmp(key, "name") == 0) {
		ap_text_copy(v->name, sizeof v->name, value); /* a display name: cut at a character */
	} else if (strcmp(key, "atmosphere") == 0) {
		return table_spec(v->atmosphere, sizeof v->atmosphere, key, key, value, diag);
	} else if (strcmp(key, "aero") == 0) {
		c->aero_line = line;
		return table_spec(v->aero, sizeof v->aero, key, key, value, diag);
	} else if (strcmp(key, "wind") == 0) {
		return table_spec(v->wind, sizeof v->wind, key, key, value, diag);
	} else if (strcasecmp(key, "payload_kg") == 0 || strcasecmp(key, "payload_lbm") == 0) {
		if (strncmp(key, "payload_", 8) != 0)
			return ap_diag_set(diag, AP_EDATA, "unknown key '%s' in [vehicle] (expected payload_kg or payload_lbm)",
			                   key);
		if (c->have_payload)
			return ap_diag_set(diag, AP_EDATA, "the payload is given twice, as '%s' (first at line %d)", key,
			                   c->have_payload);
		if (ap_parse_double(value, &x) != 0 || !(x > 0))
			return ap_diag_set(diag, AP_EDATA, "%s: '%s' is not a positive mass", key, value);
		v->payload = tolower((unsigned char)key[8]) == 'k' ? x : x * AP_LBM_KG;
		c->have_payload = line;
	} else if (strcasecmp(key, "reference_diameter_m") == 0 || strcasecmp(key, "reference_diameter_in") == 0) {
		if (strncmp(key, "reference_diameter_", 19) != 0)
			return ap_diag_set(diag, AP_EDATA, "unknown key '%s' in [vehicle] (expected reference_diameter_in or "
			                   "reference_diameter_m)", key);
		if (c->ref_line)
			return ap_diag_set(diag, AP_EDATA, "the reference diameter is given twice, as '%s' (first at line %d)",
			                   key, c->ref_line);
		c->ref_line = line;
		if (ap_parse_double(value, &x) != 0 || !(x > 0))
			return ap_diag_set(diag, AP_EDATA, "%s: '%s' is not a positive length", key, value);
		c->ref_diameter = tolower((unsigned char)key[19]) == 'm' ? x : x * AP_IN_M;
	} else if (strncmp(key, "payload_", 8) == 0 || strncmp(key, "reference_diameter_", 19) == 0) {
		return ap_diag_set(diag, AP_EDATA, "key '%s': unknown unit '%s' (expected %s; units in any case)", key,
		                   key[0] == 'r' ? key + 19 : key + 8,
		                   key[0] == 'p' ? "payload_kg or payload_lbm" : "reference_diameter_in or reference_diameter_m");
	} else {
		return ap_diag_set(diag, AP_EDATA,
		                   "unknown key '%s' in [vehicle] (expected name, payload_kg, atmosphere, aero, wind, "
		                   "reference_diameter_in or reference_diameter_m)", key);
	}
	return AP_OK;
}

/* A thrust_curve value given at 'line' into 'out' (4096 bytes), '*at' its line: once only. */
static enum ap_status curve_key(char *out, int *at, const char *value, int line, struct ap_diag *diag)
{
	if (*at)
		return ap_diag_set(diag, AP_EDATA, "key 'thrust_curve' given twice (first at line %d)", *at);
	if (strlen(value) >= 4096)
		return ap_diag_set(diag, AP_EDATA, "thrust_curve: '%.64s...' is longer than 4095 bytes", value);
	ap_text_copy(out, 4096, value);
	*at = line;
	return AP_OK;
}

static enum ap_status stage_key(struct stage_spec *s, const char *key, const char *value,
                                int line, struct ap_diag *diag)
{
	size_t k;

	if (strcmp(key, "thrust_curve") == 0)
		return curve_key(s->curve, &s->curve_line, value, line, diag);
	if (strcmp(key, "motor") == 0) {
		if (strlen(value) >= sizeof s->motor)
			return ap_diag_set(diag, AP_EDATA, "motor: '%s' is longer than the %zu bytes a motor's name may have",
			                   value, sizeof s->motor - 1);
		snprintf(s->motor, sizeof s->motor, "%s", value);
		s->motor_line = line;
		return AP_OK;
	}
	if (strcmp(key, "mass_fraction") == 0) {
		s->mr_line = line;
		if (strcmp(value, "max") == 0)
			s->mr_kind = MR_MAX;
		else if (strcmp(value, "half") == 0)
			s->mr_kind = MR_HALF;
		else if (ap_parse_double(value, &s->mr) == 0 && s->mr > 1)
			s->mr_kind = MR_VALUE;
		else
			return ap_diag_set(diag, AP_EDATA,
			                   "mass_fraction: '%s' is not a number above 1, 'max' or 'half'", value);
		return AP_OK;
	}
	if (strcmp(key, "steering") == 0) {
		if (ap_steer_parse(value, &s->steer.kind) != 0)
			return ap_diag_set(diag, AP_EDATA, "steering: '%s' is not a steering (expected vertical, fixed, "
			                   "gravity_turn or pitch_program)", value);
		s->steer_line = line;
		return AP_OK;
	}
	for (k = 0; k < NSTEER_KEYS; k++)
		if (strcmp(key, steer_keys[k].key) == 0)
			break;
	if (k == K_PITCH) {
		s->steer_key_line[k] = line;
		return table_spec(s->pitch, sizeof s->pitch, key, "pitch", value, diag);
	}
	if (k < NSTEER_KEYS) {
		const struct steer_key *sk = &steer_keys[k];

		s->steer_key_line[k] = line;
		return number_in(key, value, sk->lo, 0, sk->hi, (double *)((char *)&s->steer + sk->off), diag) == AP_OK
		       ? AP_OK : AP_EDATA;
	}
	return ap_diag_set(diag, AP_EDATA, "unknown key '%s' in a stage section (expected motor, mass_fraction, "
	                   "thrust_curve, steering, elevation_deg, azimuth_deg, turn_start_s, turn_start_altitude_m, "
	                   "pitch_kick_deg or pitch_program)", key);
}

/* The [launch] section's keys: each once (the INI layer checks), speed_mps or mach. */
static enum ap_status launch_key(struct load_ctx *c, const char *key, const char *value, int line,
                                 struct ap_diag *diag)
{
	size_t k;

	if (ap_launch_set_key(&c->v->launch, key, value, diag) != AP_OK)
		return AP_EDATA;
	for (k = 0; strcmp(ap_launch_keys[k], key) != 0; k++)
		;
	c->launch_line[k] = line;
	if ((k == L_SPEED || k == L_MACH) && c->launch_line[k == L_SPEED ? L_MACH : L_SPEED])
		return ap_diag_set(diag, AP_EDATA, "%s and %s (line %d) both give the launch speed: give one of them",
		                   key, ap_launch_keys[k == L_SPEED ? L_MACH : L_SPEED],
		                   c->launch_line[k == L_SPEED ? L_MACH : L_SPEED]);
	c->v->launch.set = 1;
	return AP_OK;
}

static enum ap_status planet_key(struct ap_planet_def *p, const char *key, const char *value,
                                 struct ap_diag *diag)
{
	enum ap_status st;

	if (strcmp(key, "radius_m") == 0)
		st = number_in(key, value, 0, 1, INFINITY, &p->radius_m, diag);
	else if (strcmp(key, "mu_m3_s2") == 0)
		st = number_in(key, value, 0, 1, INFINITY, &p->mu_m3_s2, diag);
	else if (strcmp(key, "rotation_rad_s") == 0)
		st = number_in(key, value, -0.01, 0, 0.01, &p->rotation_rad_s, diag); /* a day of 10 min at most */
	else if (strcmp(key, "j2") == 0)
		st = number_in(key, value, 0, 0, 1, &p->j2, diag);
	else
		return ap_diag_set(diag, AP_EDATA, "unknown key '%s' in [planet] (expected radius_m, mu_m3_s2, "
		                   "rotation_rad_s or j2)", key);
	if (st != AP_OK)
		return AP_EDATA;
	p->set = 1;
	return AP_OK;
}

static enum ap_status body_key(struct load_ctx *c, const char *key, const char *value, int line,
                               struct ap_diag *diag)
{
	double *out[] = { &c->body_mass, &c->body_area, &c->body_cd };
	size_t k;

	for (k = 0; k < NBODY_KEYS && strcmp(key, body_keys[k]) != 0; k++)
		;
	if (k == NBODY_KEYS)
		return ap_diag_set(diag, AP_EDATA, "unknown key '%s' in [body] (expected mass_kg, reference_area_m2, "
		                   "cd or aero)", key);
	if (!c->body_line)
		c->body_line = line;
	c->body_key_line[k] = line;
	if ((k == B_CD || k == B_AERO) && c->body_key_line[k == B_CD ? B_AERO : B_CD])
		return ap_diag_set(diag, AP_EDATA, "%s and %s (line %d) both give the body's drag: give one of them", key,
		                   body_keys[k == B_CD ? B_AERO : B_CD], c->body_key_line[k == B_CD ? B_AERO : B_CD]);
	if (k == B_AERO)
		return table_spec(c->body_aero, sizeof c->body_aero, key, "aero", value, diag);
	return number_in(key, value, 0, k != B_CD, INFINITY, out[k], diag) == AP_OK ? AP_OK : AP_EDATA;
}

static enum ap_status inline_motor_key(struct load_ctx *c, const char *id, const char *key,
                                       const char *value, int line, struct ap_diag *diag)
{
	size_t i;

	for (i = 0; i < c->ninline; i++)
		if (strcmp(c->inline_id[i], id) == 0)
			break;
	if (i == c->ninline) {
		if (c->ninline == MAX_INLINE_MOTORS)
			return ap_diag_set(diag, AP_EDATA, "more than %d [motor ...] sections", MAX_INLINE_MOTORS);
		snprintf(c->inline_id[i], sizeof c->inline_id[i], "%s", id);
		ap_motor_init(&c->inline_motor[i], id);
		c->ninline++;
	}
	if (strcmp(key, "thrust_curve") == 0)
		return curve_key(c->inline_curve[i], &c->inline_curve_line[i], value, line, diag);
	return ap_motor_set_key_at(&c->inline_motor[i], key, value, line, diag) == AP_OK ? AP_OK : AP_EDATA;
}

static void steer_default(struct ap_steering *s)
{
	*s = (struct ap_steering){ AP_STEER_VERTICAL, 90, NAN, NAN, NAN, 0, NULL, NULL };
}

static enum ap_status vehicle_handler(void *user, const char *section, const char *key,
                                      const char *value, int line, struct ap_diag *diag)
{
	struct load_ctx *c = user;
	long n;

	if (strcmp(section, "vehicle") == 0)
		return vehicle_key(c, key, value, line, diag);
	if (strcmp(section, "launch") == 0)
		return launch_key(c, key, value, line, diag);
	if (strcmp(section, "planet") == 0)
		return planet_key(&c->v->planet, key, value, diag);
	if (strcmp(section, "body") == 0)
		return body_key(c, key, value, line, diag);
	if (strncmp(section, "motor ", 6) == 0 && section[6] != '\0')
		return inline_motor_key(c, section + 6, key, value, line, diag);
	n = stage_number(section);
	if (n < 0)
		return ap_diag_set(diag, AP_EDATA, "[%s]: write a stage section as [stage N], N a whole number from 1",
		                   section);
	if (n > AP_MAX_STAGES)
		return ap_diag_set(diag, AP_EDATA, "[%s]: at most %d stages are supported", section, AP_MAX_STAGES);
	if (n > 0) {
		struct stage_spec *s = &c->spec[n - 1];

		if (!s->section_line) {
			s->section_line = line;
			steer_default(&s->steer);
		}
		if (!c->first_stage_line)
			c->first_stage_line = line;
		if ((size_t)n > c->nspec)
			c->nspec = (size_t)n;
		return stage_key(s, key, value, line, diag);
	}
	return ap_diag_set(diag, AP_EDATA,
	                   "unknown section [%s] (expected [vehicle], [stage N], [motor NAME], [launch], [planet] or "
	                   "[body])", section);
}

enum ap_status ap_vehicle_table_path(char *out, size_t size, const char *vehicle_path, const char *data_dir,
                                     const char *folder, const char *spec, struct ap_diag *diag)
{
	const char *slash = strrchr(vehicle_path, '/');
	int n;

	if (!strchr(spec, '/'))
		n = snprintf(out, size, "%s/%s/%s.csv", data_dir, folder, spec);
	else if (slash)
		n = snprintf(out, size, "%.*s/%s", (int)(slash - vehicle_path), vehicle_path, spec);
	else
		n = snprintf(out, size, "%s", spec);
	if (n < 0 || (size_t)n >= size)
		return ap_diag_set(diag, AP_EDATA, "%s: the path of table '%s' is too long", vehicle_path, spec);
	return AP_OK;
}

/* Find motor 'id' among the file's inline motors, else load 'motor_dir'/id.ini. */
static enum ap_status resolve_motor(const struct load_ctx *c, const char *id, const char *motor_dir,
                                    struct ap_motor *out, struct ap_diag *diag)
{
	size_t i;

	for (i = 0; i < c->ninline; i++)
		if (strcmp(c->inline_id[i], id) == 0) {
			*out = c->inline_motor[i]; /* borrows the curve: each stage owns a copy */
			if (ap_motor_own_curve(out, diag) != AP_OK)
				return AP_ENOMEM;
			return ap_motor_finish(out, diag) == AP_OK ? AP_OK : AP_EDATA;
		}
	return ap_motor_catalog_load(out, motor_dir, id, (const char (*)[64])c->inline_id, c->ninline, diag);
}

/* The keys of steering 'kind', for messages: "elevation_deg, azimuth_deg" or "none". */
static const char *steer_key_list(enum ap_steer_kind kind)
{
	switch (kind) {
	case AP_STEER_FIXED: return "elevation_deg, azimuth_deg";
	case AP_STEER_GRAVITY_TURN: return "turn_start_s or turn_start_altitude_m, pitch_kick_deg";
	case AP_STEER_PITCH_PROGRAM: return "pitch_program";
	case AP_STEER_VERTICAL: break;
	}
	return "none";
}

/* Stage 'n' (1-based) takes the keys of its steering only, and those it needs. */
static enum ap_status check_steering(const struct stage_spec *s, size_t n, const char *path,
                                     struct ap_diag *diag)
{
	const int *kl = s->steer_key_line;
	int at = s->steer_line ? s->steer_line : s->section_line;
	const char *name = ap_steer_name(s->steer.kind);
	size_t k;

	for (k = 0; k < NSTEER_KEYS; k++)
		if (kl[k] && steer_keys[k].kind != s->steer.kind)
			return ap_diag_set_at(diag, AP_EDATA, path, kl[k], "[stage %zu]: '%s' is a key of steering = %s, not "
			                      "of steering = %s%s (its keys: %s)", n, steer_keys[k].key,
			                      ap_steer_name(steer_keys[k].kind), name, s->steer_line ? "" : ", the default",
			                      steer_key_list(s->steer.kind));
	switch (s->steer.kind) {
	case AP_STEER_FIXED:
		if (!kl[K_ELEVATION])
			return ap_diag_set_at(diag, AP_EDATA, path, at, "[stage %zu]: steering = fixed needs elevation_deg "
			                      "(degrees above the local horizontal, -90..90)", n);
		break;
	case AP_STEER_GRAVITY_TURN:
		if (kl[K_TURN_S] && kl[K_TURN_ALT])
			return ap_diag_set_at(diag, AP_EDATA, path, kl[K_TURN_S] > kl[K_TURN_ALT] ? kl[K_TURN_S] : kl[K_TURN_ALT],
			                      "[stage %zu]: give turn_start_s or turn_start_altitude_m, not both (lines %d "
			                      "and %d)", n, kl[K_TURN_S], kl[K_TURN_ALT]);
		if (!kl[K_TURN_S] && !kl[K_TURN_ALT])
			return ap_diag_set_at(diag, AP_EDATA, path, at, "[stage %zu]: steering = gravity_turn needs "
			                      "turn_start_s or turn_start_altitude_m (when the pitch kick comes)", n);
		if (!kl[K_KICK])
			return ap_diag_set_at(diag, AP_EDATA, path, at, "[stage %zu]: steering = gravity_turn needs "
			                      "pitch_kick_deg (degrees from the vertical, 0..90)", n);
		break;
	case AP_STEER_PITCH_PROGRAM:
		if (!kl[K_PITCH])
			return ap_diag_set_at(diag, AP_EDATA, path, at, "[stage %zu]: steering = pitch_program needs "
			                      "pitch_program = FILE (a table of time (s) and pitch (deg))", n);
		break;
	case AP_STEER_VERTICAL:
		break;
	}
	return AP_OK;
}

/* Stage 'i''s steering from its keys, reading its pitch program from 'data_dir'/pitch/ or
 * below the vehicle file's folder. */
static enum ap_status build_steering(struct ap_stage *st, const struct stage_spec *s, size_t i, const char *path,
                                     const char *data_dir, struct ap_diag *diag)
{
	char file[4200];
	struct ap_diag local;

	if (check_steering(s, i + 1, path, diag) != AP_OK)
		return AP_EDATA;
	st->steer = s->steer;
	st->steer.pitch = NULL;
	st->steer.pitch_path = NULL;
	if (s->steer.kind != AP_STEER_PITCH_PROGRAM)
		return AP_OK;
	if (ap_vehicle_table_path(file, sizeof file, path, data_dir, "pitch", s->pitch, &local) != AP_OK)
		return ap_diag_set_at(diag, AP_EDATA, path, s->steer_key_line[K_PITCH], "[stage %zu]: %s", i + 1, local.msg);
	if (!(st->steer.pitch = malloc(sizeof *st->steer.pitch)))
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	if (ap_stage_pitch_load(st->steer.pitch, file, &local) != AP_OK) {
		free(st->steer.pitch);
		st->steer.pitch = NULL;
		return ap_diag_set_at(diag, AP_EDATA, path, s->steer_key_line[K_PITCH], "[stage %zu] pitch_program: %s",
		                      i + 1, local.msg);
	}
	if (!(st->steer.pitch_path = strdup(file)))
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	return AP_OK;
}

static enum ap_status build_stages(struct load_ctx *c, const char *path, const char *motor_dir,
                                   const char *data_dir, struct ap_diag *diag)
{
	struct ap_vehicle *v = c->v;
	double mr[AP_MAX_STAGES];
	struct ap_diag local;
	size_t i;

	if (c->nspec == 0)
		return ap_diag_set_at(diag, AP_EDATA, path, 0, "no [stage 1] section: a vehicle needs at least one stage "
		                      "(or, without stages, a [body])");
	for (i = 0; i < c->nspec; i++) {
		struct stage_spec *s = &c->spec[i];
		struct ap_stage *st = &v->stage[i];

		if (!s->section_line)
			return ap_diag_set_at(diag, AP_EDATA, path, 0, "stages must be numbered 1..%zu: [stage %zu] is missing",
			                      c->nspec, i + 1);
		if (!s->motor[0])
			return ap_diag_set_at(diag, AP_EDATA, path, s->section_line, "[stage %zu] has no 'motor' key", i + 1);
		if (resolve_motor(c, s->motor, motor_dir, &st->motor, &local) != AP_OK) {
			v->nstages = i + 1; /* so ap_vehicle_free releases what the stages hold */
			return ap_diag_set_at(diag, AP_EDATA, path, s->motor_line, "stage %zu: %s", i + 1, local.msg);
		}
		v->nstages = i + 1;
		if (s->curve_line && ap_motor_attach_curve(&st->motor, path, s->curve_line, motor_dir, s->curve, &local) != AP_OK)
			return ap_diag_set(diag, AP_EDATA, "%s (stage %zu)", local.msg, i + 1);
		if (build_steering(st, s, i, path, data_dir, diag) != AP_OK)
			return AP_EDATA;
		st->mr_max = ap_motor_mr_max(&st->motor);
		switch (s->mr_kind) {
		case MR_UNSET:
		case MR_MAX: mr[i] = st->mr_max; break;
		case MR_HALF: mr[i] = st->mr_max / 2; break;
		case MR_VALUE: mr[i] = s->mr; break;
		}
	}
	v->nstages = c->nspec;
	if (ap_vehicle_set_mr(v, mr, v->nstages, &local) != AP_OK) {
		for (i = 0; i < c->nspec && mr[i] > 1 && mr[i] <= v->stage[i].mr_max + AP_MR_ROUNDING; i++)
			;
		return ap_diag_set_at(diag, AP_EDATA, path, i < c->nspec ? c->spec[i].mr_line : 0, "%s", local.msg);
	}
	return AP_OK;
}

/* A [body]: no stages, its mass as the payload, its area and drag. The [vehicle] keys
 * that describe stages' vehicles are refused with it. */
static enum ap_status build_body(struct load_ctx *c, const char *path, struct ap_diag *diag)
{
	struct ap_vehicle *v = c->v;
	const int *kl = c->body_key_line;

	if (c->nspec)
		return ap_diag_set_at(diag, AP_EDATA, path, c->body_line > c->first_stage_line ? c->body_line
		                                                                             : c->first_stage_line,
		                      "a file describes stages or a [body], not both ([body] at line %d, [stage N] at "
		                      "line %d)", c->body_line, c->first_stage_line);
	if (c->have_payload || c->ref_line || c->aero_line) {
		int at = c->have_payload ? c->have_payload : c->ref_line ? c->ref_line : c->aero_line;

		return ap_diag_set_at(diag, AP_EDATA, path, at, "[vehicle] %s: a [body] (line %d) gives this as %s",
		                      c->have_payload ? "payload" : c->ref_line ? "reference diameter" : "aero", c->body_line,
		                      c->have_payload ? "mass_kg" : c->ref_line ? "reference_area_m2" : "cd or aero");
	}
	if (!kl[B_MASS] || !kl[B_AREA] || (!kl[B_CD] && !kl[B_AERO]))
		return ap_diag_set_at(diag, AP_EDATA, path, c->body_line, "[body] has no %s (it needs mass_kg, "
		                      "reference_area_m2, and cd or aero)",
		                      !kl[B_MASS] ? "mass_kg" : !kl[B_AREA] ? "reference_area_m2" : "cd or aero");
	v->body = 1;
	v->nstages = 0;
	v->payload = c->body_mass;
	v->ref_area = c->body_area;
	if (kl[B_CD]) {
		v->body_cd = c->body_cd;
		snprintf(v->aero, sizeof v->aero, "constant Cd %g", c->body_cd);
	} else {
		ap_text_copy(v->aero, sizeof v->aero, c->body_aero);
	}
	return AP_OK;
}

/* The data folder that holds 'motor_dir': its parent ("." for a bare name). */
static void data_dir_of(char *out, size_t size, const char *motor_dir)
{
	size_t n = strlen(motor_dir);

	while (n > 1 && motor_dir[n - 1] == '/')
		n--;
	while (n > 0 && motor_dir[n - 1] != '/')
		n--;
	while (n > 1 && motor_dir[n - 1] == '/')
		n--;
	if (n == 0)
		snprintf(out, size, ".");
	else
		snprintf(out, size, "%.*s", (int)n, motor_dir);
}

enum ap_status ap_vehicle_load(struct ap_vehicle *v, const char *path, const char *motor_dir,
                               struct ap_diag *diag)
{
	char data_dir[4096];
	struct load_ctx *c;
	enum ap_status st;
	size_t i;

	memset(v, 0, sizeof *v);
	c = calloc(1, sizeof *c);
	if (!c)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	c->v = v;
	ap_launch_default(&v->launch);
	ap_planet_def_default(&v->planet);
	v->body_cd = NAN;
	data_dir_of(data_dir, sizeof data_dir, motor_dir);
	ap_text_copy(v->path, sizeof v->path, path);
	snprintf(v->name, sizeof v->name, "unnamed vehicle");
	snprintf(v->atmosphere, sizeof v->atmosphere, "paper");
	snprintf(v->aero, sizeof v->aero, "v2");
	st = ap_ini_parse(path, vehicle_handler, c, diag);
	if (st != AP_OK)
		goto out;
	for (i = 0; i < c->ninline && st == AP_OK; i++)
		if (c->inline_curve_line[i])
			st = ap_motor_attach_curve(&c->inline_motor[i], path, c->inline_curve_line[i], motor_dir,
			                           c->inline_curve[i], diag);
	if (st != AP_OK)
		goto out;
	if (c->body_line) {
		st = build_body(c, path, diag);
		goto out;
	}
	if (!c->have_payload) {
		st = ap_diag_set_at(diag, AP_EDATA, path, 0, "[vehicle] has no payload_kg");
		goto out;
	}
	st = build_stages(c, path, motor_dir, data_dir, diag);
	if (st != AP_OK)
		goto out;
	if (c->ref_diameter > 0) {
		v->ref_area = M_PI * c->ref_diameter * c->ref_diameter / 4;
	} else {
		double d = 0;

		for (i = 0; i < v->nstages; i++)
			d = fmax(d, v->stage[i].motor.diameter);
		v->ref_area = M_PI * d * d / 4;
	}
out:
	for (i = 0; i < c->ninline; i++)
		ap_motor_free(&c->inline_motor[i]);
	free(c);
	if (st != AP_OK)
		ap_vehicle_free(v);
	return st;
}

void ap_vehicle_free(struct ap_vehicle *v)
{
	size_t i;

	if (!v)
		return;
	for (i = 0; i < v->nstages && i < AP_MAX_STAGES; i++) {
		ap_motor_free(&v->stage[i].motor);
		if (v->stage[i].steer.pitch) {
			ap_table_free(v->stage[i].steer.pitch);
			free(v->stage[i].steer.pitch);
			v->stage[i].steer.pitch = NULL;
		}
		free(v->stage[i].steer.pitch_path);
		v->stage[i].steer.pitch_path = NULL;
	}
}

int ap_vehicle_is_3dof(const struct ap_vehicle *v)
{
	size_t i;

	if (v->launch.set || v->planet.set || v->wind[0])
		return 1;
	for (i = 0; i < v->nstages; i++)
		if (v->stage[i].steer.kind != AP_STEER_VERTICAL)
			return 1;
	return 0;
}

static const char *const steer_names[] = { "vertical", "fixed", "gravity_turn", "pitch_program" };

const char *ap_steer_name(enum ap_steer_kind k)
{
	return (unsigned)k < sizeof steer_names / sizeof steer_names[0] ? steer_names[k] : "?";
}

int ap_steer_parse(const char *text, enum ap_steer_kind *out)
{
	size_t i;

	for (i = 0; i < sizeof steer_names / sizeof steer_names[0]; i++)
		if (strcmp(text, steer_names[i]) == 0) {
			*out = (enum ap_steer_kind)i;
			return 0;
		}
	return -1;
}

void ap_launch_default(struct ap_launch *l)
{
	*l = (struct ap_launch){ 0, 0, 0, 0, 0, NAN, 90, 0, 0 };
}

void ap_planet_def_default(struct ap_planet_def *p)
{
	*p = (struct ap_planet_def){ 0, AP_RE, AP_G0 * AP_RE * AP_RE, 0, 0 };
}

enum ap_status ap_launch_set_key(struct ap_launch *l, const char *key, const char *value, struct ap_diag *diag)
{
	static const double lo[AP_LAUNCH_NKEYS] = { -90, -180, 0, 0, 0, -90, 0, 0 };
	/* the open ends bounded where a flight stops making sense: 10^9 m up (the Moon is
	 * 3.8e8 m), 10^5 m/s (13 times the orbital speed), Mach 300, a delay of a year */
	static const double hi[AP_LAUNCH_NKEYS] = { 90, 360, 1e9, 1e5, 300, 90, 360, 3.2e7 };
	double *field[AP_LAUNCH_NKEYS] = { &l->latitude_deg, &l->longitude_deg, &l->altitude_m, &l->speed_mps,
		                           &l->mach, &l->flight_path_angle_deg, &l->heading_deg, &l->ignition_delay_s };
	double x;
	size_t k;

	for (k = 0; k < AP_LAUNCH_NKEYS && strcmp(key, ap_launch_keys[k]) != 0; k++)
		;
	if (k == AP_LAUNCH_NKEYS)
		return ap_diag_set(diag, AP_EINVAL, "unknown key '%s' in [launch] (expected latitude_deg, longitude_deg, "
		                   "altitude_m, speed_mps or mach, flight_path_angle_deg, heading_deg or ignition_delay_s)",
		                   key);
	if (number_in(key, value, lo[k], 0, hi[k], &x, diag) != AP_OK)
		return AP_EINVAL;
	if (k == L_LON && x > 180)
		x -= 360;
	else if (k == L_LON && x <= -180)
		x += 360;
	*field[k] = x;
	return AP_OK;
}

/* Does the header 'h' have 'n' comma-separated fields, field k ending in 'unit[k]'
 * (blanks around the fields ignored, and case)? */
static int units_match(const char *h, const char *const *unit, size_t n)
{
	size_t k;

	for (k = 0; k < n; k++) {
		size_t flen = strcspn(h, ","), ul = strlen(unit[k]);
		const char *fe = h + flen;

		while (fe > h && isspace((unsigned char)fe[-1]))
			fe--;
		if ((size_t)(fe - h) < ul || strncasecmp(fe - ul, unit[k], ul) != 0)
			return 0;
		h += flen;
		if (k + 1 < n && *h++ != ',')
			return 0;
	}
	return *h == '\0';
}

/* Check the header of the CSV table 'path' (its first line that is neither blank nor a
 * comment): 'n' columns (2 or 3) whose names end in the units 'unit', so that a pitch
 * in radians or a wind in km/h is not read as degrees or m/s. 'example' is a header that
 * fits. A file that cannot be read passes: the table loader says why. */
static enum ap_status check_units(const char *path, const char *const *unit, size_t n, const char *example,
                                  struct ap_diag *diag)
{
	char *data, *line, *nl, *p;
	enum ap_status st = AP_OK;
	size_t len;
	int lineno = 1;

	if (ap_text_read_file(path, AP_TEXT_MAX_FILE, &data, &len, NULL) != AP_OK)
		return AP_OK;
	if (ap_text_check(path, data, len, NULL) != AP_OK) { /* not text: the loader names the byte */
		free(data);
		return AP_OK;
	}
	for (line = data; line; line = nl ? nl + 1 : NULL, lineno++) {
		if ((nl = strchr(line, '\n')) != NULL)
			*nl = '\0';
		line[strcspn(line, "\r")] = '\0';
		p = line + strspn(line, " \t");
		if (*p == '\0' || *p == '#')
			continue;
		if (!units_match(p, unit, n))
			st = ap_diag_set_at(diag, AP_EDATA, path, lineno, "the header is '%.100s'; expected %zu columns in "
			                    "the units %s, %s%s%s (e.g. '%s')", p, n, unit[0], unit[1], n > 2 ? ", " : "",
			                    n > 2 ? unit[2] : "", example);
		break;
	}
	free(data);
	return st;
}

enum ap_status ap_stage_pitch_load(struct ap_table *t, const char *path, struct ap_diag *diag)
{
	static const char *const unit[] = { "(s)", "(deg)" };
	enum ap_status st;
	size_t i;

	memset(t, 0, sizeof *t);
	if ((st = check_units(path, unit, 2, "time (s),pitch (deg)", diag)) != AP_OK ||
	    (st = ap_table_load_csv(t, path, 1, NULL, diag)) != AP_OK)
		return st == AP_ENOMEM ? st : AP_EDATA;
	for (i = 0; i < t->n; i++)
		if (!(t->y[0][i] >= -90 && t->y[0][i] <= 90)) {
			st = ap_diag_set(diag, AP_EDATA, "%s: data row %zu: pitch %g deg is outside -90..90", path, i + 1,
			                 t->y[0][i]);
			ap_table_free(t);
			return st;
		}
	return AP_OK;
}

enum ap_status ap_vehicle_wind_load(struct ap_table *t, const char *path, struct ap_diag *diag)
{
	static const char *const unit[] = { "(m)", "(m/s)", "(m/s)" };
	enum ap_status st;

	memset(t, 0, sizeof *t);
	if ((st = check_units(path, unit, 3, "altitude (m),east (m/s),north (m/s)", diag)) != AP_OK ||
	    (st = ap_table_load_csv(t, path, 2, NULL, diag)) != AP_OK)
		return st == AP_ENOMEM ? st : AP_EDATA;
	return AP_OK;
}

double ap_stage_burn_time(const struct ap_stage *s)
{
	return s->motor.curve ? s->motor.curve->burn_time : s->motor.burn_time;
}

double ap_stage_total_impulse(const struct ap_stage *s)
{
	if (s->motor.curve)
		return s->motor.curve->total_impulse;
	return s->motor.total_impulse > 0 ? s->motor.total_impulse : s->motor.thrust * s->motor.burn_time;
}

double ap_stage_isp(const struct ap_stage *s)
{
	return ap_stage_total_impulse(s) / (s->motor.m_prop * AP_MOTOR_ISP_G0);
}

enum ap_status ap_vehicle_set_mr(struct ap_vehicle *v, const double *mr, size_t n,
                                 struct ap_diag *diag)
{
	double t = 0;
	size_t i;

	if (n != v->nstages)
		return ap_diag_set(diag, AP_EINVAL, "%zu mass fractions given; the vehicle '%s' has %zu stage%s",
		                   n, v->name, v->nstages, v->nstages == 1 ? "" : "s");
	for (i = 0; i < n; i++) {
		if (!isfinite(mr[i]) || !(mr[i] > 1))
			return ap_diag_set(diag, AP_EINVAL, "stage %zu mass fraction %g must be greater than 1",
			                   i + 1, mr[i]);
		if (mr[i] > v->stage[i].mr_max + AP_MR_ROUNDING)
			return ap_diag_set(diag, AP_EINVAL,
			                   "stage %zu mass fraction %g exceeds the motor's maximum %.4f (%s loaded/burnout mass)",
			                   i + 1, mr[i], v->stage[i].mr_max, v->stage[i].motor.name);
	}
	for (i = 0; i < n; i++) {
		struct ap_stage *s = &v->stage[i];
		double mp = s->motor.m_prop;

		s->mr = fmin(mr[i], s->mr_max);
		s->m0 = ap_stage_m0(s->mr, mp);
		s->mf = ap_stage_mf(s->mr, mp);
		s->mdot = mp / ap_stage_burn_time(s);
		s->t_ignite = t;
		t += ap_stage_burn_time(s);
		s->t_burnout = t;
	}
	return AP_OK;
}

int ap_stage_mr_parse(const char *text, double mr_max, double *out)
{
	while (isspace((unsigned char)*text))
		text++;
	if (strncmp(text, "max", 3) == 0 || strncmp(text, "half", 4) == 0) {
		const char *p = text + (text[0] == 'm' ? 3 : 4);

		while (isspace((unsigned char)*p))
			p++;
		if (*p)
			return -1;
		*out = text[0] == 'm' ? mr_max : mr_max / 2;
		return 0;
	}
	return ap_parse_double(text, out);
}

enum ap_status ap_vehicle_set_mr_text(struct ap_vehicle *v, const char *text, struct ap_diag *diag)
{
	char buf[1024], *item[AP_MAX_STAGES + 1], *c;
	double mr[AP_MAX_STAGES];
	size_t n = 1, i, len = strlen(text);

	if (len >= sizeof buf)
		return ap_diag_set(diag, AP_EINVAL, "list too long");
	if (len == 0 || text[0] == ',' || text[len - 1] == ',' || strstr(text, ",,"))
		return ap_diag_set(diag, AP_EINVAL, "'%s' is not a comma-separated list of numbers, 'max' or 'half'",
		                   text);
	strcpy(buf, text);
	item[0] = buf;
	for (c = buf; *c; c++)
		if (*c == ',') {
			*c = '\0';
			if (n <= AP_MAX_STAGES)
				item[n] = c + 1;
			n++;
		}
	if (n != v->nstages)
		return ap_diag_set(diag, AP_EINVAL, "%zu mass fractions given; the vehicle '%s' has %zu stage%s",
		                   n, v->name, v->nstages, v->nstages == 1 ? "" : "s");
	for (i = 0; i < n; i++)
		if (ap_stage_mr_parse(item[i], v->stage[i].mr_max, &mr[i]) != 0)
			return ap_diag_set(diag, AP_EINVAL, "stage %zu: '%s' is not a finite number, 'max' or 'half'",
			                   i + 1, item[i]);
	return ap_vehicle_set_mr(v, mr, n, diag);
}

enum ap_status ap_vehicle_set_payload(struct ap_vehicle *v, double kg, struct ap_diag *diag)
{
	if (!isfinite(kg) || !(kg > 0))
		return ap_diag_set(diag, AP_EINVAL, "payload %g kg must be a positive mass", kg);
	v->payload = kg;
	return AP_OK;
}

double ap_vehicle_mass0(const struct ap_vehicle *v)
{
	double m = v->payload;
	size_t i;

	for (i = 0; i < v->nstages; i++)
		m += v->stage[i].m0;
	return m;
}

double ap_vehicle_mr_overall(const struct ap_vehicle *v)
{
	return ap_vehicle_mass0(v) / v->payload;
}

/* --- one input set by name (studies that vary it) ------------------------------------- */

enum ap_status ap_vehicle_set_param(struct ap_vehicle *v, const char *key, double value, struct ap_diag *diag)
{
	const char *name = key;
	size_t i, first = 0, last = v->nstages, hits = 0;
	int k;

	if (!isfinite(value))
		return ap_diag_set(diag, AP_EINVAL, "%s: %g is not a finite number", key, value);
	if (strcmp(key, "payload_kg") == 0)
		return ap_vehicle_set_payload(v, value, diag);
	for (k = 0; k < AP_LAUNCH_NKEYS; k++)
		if (strcmp(key, ap_launch_keys[k]) == 0) {
			char text[40];
			enum ap_status st;

			snprintf(text, sizeof text, "%.17g", value);
			if ((st = ap_launch_set_key(&v->launch, key, text, diag)) != AP_OK)
				return st;
			if (strcmp(key, "speed_mps") == 0)
				v->launch.mach = NAN;
			else if (strcmp(key, "mach") == 0)
				v->launch.speed_mps = 0;
			v->launch.set = 1;
			return AP_OK;
		}
	if (strncmp(key, "stage", 5) == 0 && isdigit((unsigned char)key[5])) { /* stageN.KEY */
		char *end;
		unsigned long n = strtoul(key + 5, &end, 10);

		if (*end != '.' || n < 1 || n > v->nstages)
			return ap_diag_set(diag, AP_EINVAL, "%s: write a stage's key as stageN.KEY with N from 1 to %zu", key,
			                   v->nstages);
		first = n - 1, last = n, name = end + 1;
	}
	for (k = 0; k < K_PITCH; k++) {
		const struct steer_key *sk = &steer_keys[k];

		if (strcmp(name, sk->key) != 0)
			continue;
		if (!(value >= sk->lo && value <= sk->hi))
			return ap_diag_set(diag, AP_EINVAL, "%s %g is outside %g..%g", key, value, sk->lo, sk->hi);
		for (i = first; i < last; i++) {
			struct ap_steering *s = &v->stage[i].steer;

			if (s->kind != sk->kind)
				continue;
			*(double *)((char *)s + sk->off) = value;
			if (k == K_TURN_S) /* one trigger for the turn: the one being set */
				s->turn_start_altitude_m = NAN;
			else if (k == K_TURN_ALT)
				s->turn_start_s = NAN;
			hits++;
		}
		if (!hits)
			return ap_diag_set(diag, AP_EINVAL, "%s: no stage%s steers by %s", key, last - first > 1 ? "" : " there",
			                   ap_steer_name(sk->kind));
		return AP_OK;
	}
	return ap_diag_set(diag, AP_EINVAL, "unknown input '%s' (expected payload_kg, a [launch] key: latitude_deg, "
	                   "longitude_deg, altitude_m, speed_mps, mach, flight_path_angle_deg, heading_deg, "
	                   "ignition_delay_s; or a steering key, for every stage or as stageN.KEY: elevation_deg, "
	                   "azimuth_deg, turn_start_s, turn_start_altitude_m, pitch_kick_deg)", key);
}
