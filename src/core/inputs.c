/* inputs.c: the named inputs of inputs.h. */
#include <config.h>

#include "inputs.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const struct {
	const char *name;
	enum ap_input_kind kind;
} stage_inputs[] = {
	{ "thrust_scale", AP_IN_THRUST_SCALE },     { "burn_time_scale", AP_IN_BURN_TIME_SCALE },
	{ "propellant_scale", AP_IN_PROPELLANT_SCALE }, { "inert_scale", AP_IN_INERT_SCALE },
	{ "thrust_n", AP_IN_THRUST },               { "burn_time_s", AP_IN_BURN_TIME },
	{ "propellant_kg", AP_IN_PROPELLANT },      { "inert_kg", AP_IN_INERT },
};
#define NSTAGE_INPUTS (sizeof stage_inputs / sizeof stage_inputs[0])

#define VALID "payload_kg, stageN.thrust_scale, stageN.burn_time_scale, stageN.propellant_scale, " \
	"stageN.inert_scale, stageN.thrust_n, stageN.burn_time_s, stageN.propellant_kg, stageN.inert_kg, " \
	"cd_scale, density_scale, or a [launch] key (latitude_deg, longitude_deg, altitude_m, speed_mps, mach, " \
	"flight_path_angle_deg, heading_deg, ignition_delay_s)"

/* What an input's name names (name_kind). */
enum name_what {
	NAME_UNKNOWN,      /* nothing */
	NAME_VEHICLE,      /* an input of the whole vehicle */
	NAME_STAGE,        /* a stage's input */
	NAME_STAGE_UNKNOWN /* "stageN." with no such input after it */
};

/* What input 'name' names; its kind in '*kind' (NAME_VEHICLE, NAME_STAGE) and the stage
 * number as written, 1-based and not checked against a vehicle, in '*stage' (NAME_STAGE,
 * NAME_STAGE_UNKNOWN). */
static enum name_what name_kind(const char *name, enum ap_input_kind *kind, unsigned long *stage)
{
	size_t k;

	if (strcmp(name, "payload_kg") == 0)
		return *kind = AP_IN_PAYLOAD, NAME_VEHICLE;
	if (strcmp(name, "cd_scale") == 0)
		return *kind = AP_IN_CD_SCALE, NAME_VEHICLE;
	if (strcmp(name, "density_scale") == 0)
		return *kind = AP_IN_DENSITY_SCALE, NAME_VEHICLE;
	for (k = 0; k < AP_LAUNCH_NKEYS; k++)
		if (strcmp(name, ap_launch_keys[k]) == 0)
			return *kind = AP_IN_LAUNCH, NAME_VEHICLE;
	if (strncmp(name, "stage", 5) == 0 && isdigit((unsigned char)name[5])) {
		char *end;

		*stage = strtoul(name + 5, &end, 10);
		if (*end == '.') {
			for (k = 0; k < NSTAGE_INPUTS; k++)
				if (strcmp(end + 1, stage_inputs[k].name) == 0)
					return *kind = stage_inputs[k].kind, NAME_STAGE;
			return NAME_STAGE_UNKNOWN;
		}
	}
	return NAME_UNKNOWN;
}

enum ap_status ap_input_parse(struct ap_input *in, const char *name, const struct ap_vehicle *v,
                              struct ap_diag *diag)
{
	unsigned long n = 0;
	enum name_what what;

	memset(in, 0, sizeof *in);
	if (strlen(name) >= sizeof in->name)
		return ap_diag_set(diag, AP_EINVAL, "input name '%.40s...' is too long (expected %s)", name, VALID);
	strcpy(in->name, name);
	if ((what = name_kind(name, &in->kind, &n)) == NAME_VEHICLE)
		return AP_OK;
	if ((what == NAME_STAGE || what == NAME_STAGE_UNKNOWN) && (n < 1 || n > v->nstages))
		return ap_diag_set(diag, AP_EINVAL, "input '%s': the vehicle '%s' has stages 1 to %zu", name, v->name,
		                   v->nstages);
	if (what != NAME_STAGE)
		return ap_diag_set(diag, AP_EINVAL, "unknown input '%s' (expected %s)", name, VALID);
	in->stage = n - 1;
	if (v->stage[n - 1].motor.curve && in->kind != AP_IN_INERT_SCALE && in->kind != AP_IN_INERT)
		return ap_diag_set(diag, AP_EINVAL, "input '%s': stage %lu flies a thrust curve, which "
		                   "takes only inert_scale and inert_kg", name, n);
	return AP_OK;
}

int ap_input_is_scale(const struct ap_input *in)
{
	switch (in->kind) {
	case AP_IN_THRUST_SCALE: case AP_IN_BURN_TIME_SCALE: case AP_IN_PROPELLANT_SCALE: case AP_IN_INERT_SCALE:
	case AP_IN_CD_SCALE: case AP_IN_DENSITY_SCALE:
		return 1;
	default:
		return 0;
	}
}

int ap_input_name_is_scale(const char *name)
{
	struct ap_input in = { 0 };
	unsigned long n;
	const enum name_what what = name_kind(name, &in.kind, &n);

	return (what == NAME_VEHICLE || what == NAME_STAGE) && ap_input_is_scale(&in);
}

static double launch_value(const struct ap_launch *l, const char *key)
{
	const double *f[AP_LAUNCH_NKEYS] = { &l->latitude_deg, &l->longitude_deg, &l->altitude_m, &l->speed_mps,
		                             &l->mach, &l->flight_path_angle_deg, &l->heading_deg,
		                             &l->ignition_delay_s };
	size_t k;

	for (k = 0; k < AP_LAUNCH_NKEYS; k++)
		if (strcmp(key, ap_launch_keys[k]) == 0)
			return *f[k];
	return NAN;
}

double ap_input_nominal(const struct ap_input *in, const struct ap_vehicle *v, const struct ap_flight_opts *o)
{
	const struct ap_stage *s = &v->stage[in->stage];

	(void)o;
	switch (in->kind) {
	case AP_IN_PAYLOAD: return v->payload;
	case AP_IN_THRUST: return s->motor.thrust;
	case AP_IN_BURN_TIME: return ap_stage_burn_time(s);
	case AP_IN_PROPELLANT: return s->motor.m_prop;
	case AP_IN_INERT: return s->mf;
	case AP_IN_LAUNCH: {
		double x = launch_value(&v->launch, in->name);

		return strcmp(in->name, "mach") == 0 && isnan(x) ? 0 : x;
	}
	default: return 1;
	}
}

/* Recompute the stages' masses, flows and times from their motors' propellant and burn
 * time and their burnout masses 'mf', as ap_vehicle_set_mr does from mass fractions. */
static void restage(struct ap_vehicle *v)
{
	double t = 0;
	size_t i;

	for (i = 0; i < v->nstages; i++) {
		struct ap_stage *s = &v->stage[i];
		double mp = s->motor.m_prop;

		s->m0 = s->mf + mp;
		s->mr = s->m0 / s->mf;
		s->mdot = mp / ap_stage_burn_time(s);
		s->t_ignite = t;
		t += ap_stage_burn_time(s);
		s->t_burnout = t;
	}
}

enum ap_status ap_input_apply(const struct ap_input *in, double value, struct ap_vehicle *v, struct ap_flight_opts *o,
                              struct ap_diag *diag)
{
	struct ap_stage *s = &v->stage[in->stage];
	struct ap_motor *m = &s->motor;
	double x;

	if (!isfinite(value))
		return ap_diag_set(diag, AP_EINVAL, "%s: %g is not a finite number", in->name, value);
	if (in->kind == AP_IN_LAUNCH)
		return ap_vehicle_set_param(v, in->name, value, diag);
	if (in->kind == AP_IN_PAYLOAD)
		return ap_vehicle_set_payload(v, value, diag);
	if (!(value > 0))
		return ap_diag_set(diag, AP_EINVAL, "%s = %g: it must be above 0", in->name, value);
	if (value == ap_input_nominal(in, v, o))
		return AP_OK; /* the nominal vehicle to the bit (its masses are not recomputed) */
	switch (in->kind) {
	case AP_IN_CD_SCALE:
	case AP_IN_DENSITY_SCALE:
		o->drag_scale *= value;
		return AP_OK;
	case AP_IN_THRUST_SCALE: /* the same burn: thrust and impulse scale */
	case AP_IN_THRUST:
		x = in->kind == AP_IN_THRUST ? value / m->thrust : value;
		m->thrust *= x;
		m->total_impulse *= x;
		break;
	case AP_IN_BURN_TIME_SCALE: /* the same impulse, burnt faster or slower */
	case AP_IN_BURN_TIME:
		x = in->kind == AP_IN_BURN_TIME ? value / m->burn_time : value;
		m->burn_time *= x;
		m->thrust /= x; /* the catalog's impulse stays */
		break;
	case AP_IN_PROPELLANT_SCALE: /* more propellant at the same Isp, in the same time */
	case AP_IN_PROPELLANT:
		x = in->kind == AP_IN_PROPELLANT ? value / m->m_prop : value;
		m->m_prop *= x;
		m->thrust *= x;
		m->total_impulse *= x;
		break;
	case AP_IN_INERT_SCALE:
	case AP_IN_INERT:
		s->mf = in->kind == AP_IN_INERT ? value : s->mf * value;
		break;
	default:
		return ap_diag_set(diag, AP_EINVAL, "%s: not an input", in->name);
	}
	restage(v);
	return AP_OK;
}
