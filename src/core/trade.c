/* trade.c: trade factors by converged central differences (trade.h), and the outputs by
 * name that studies read. */
#include <config.h>

#include "trade.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const struct {
	const char *name;
	int descent; /* needs the flight past the apogee */
} outputs[AP_OUT_N] = {
	[AP_OUT_APOGEE] = { "apogee_m", 0 },
	[AP_OUT_T_APOGEE] = { "t_apogee_s", 0 },
	[AP_OUT_H_MAX] = { "h_max_m", 0 },
	[AP_OUT_PERIGEE] = { "perigee_alt_m", 1 },
	[AP_OUT_ORBIT_APOGEE] = { "apogee_alt_m", 1 },
	[AP_OUT_LIFTOFF_MASS] = { "liftoff_mass_kg", 0 },
	[AP_OUT_PAYLOAD] = { "payload_kg", 0 },
	[AP_OUT_Q_MAX] = { "q_max_ascent_pa", 1 },
	[AP_OUT_ACCEL_MAX] = { "accel_max_ascent_g0", 1 },
	[AP_OUT_MACH_MAX] = { "mach_max_ascent", 1 },
};

const char ap_output_names[] = "apogee_m, t_apogee_s, h_max_m, perigee_alt_m, apogee_alt_m, liftoff_mass_kg, "
	"payload_kg, q_max_ascent_pa, accel_max_ascent_g0, mach_max_ascent";

int ap_output_find(const char *name)
{
	int k;

	for (k = 0; k < AP_OUT_N; k++)
		if (strcmp(name, outputs[k].name) == 0)
			return k;
	return -1;
}

const char *ap_output_name(enum ap_output k)
{
	return (unsigned)k < AP_OUT_N ? outputs[k].name : "?";
}

int ap_output_needs_descent(enum ap_output k)
{
	return (unsigned)k < AP_OUT_N && outputs[k].descent;
}

double ap_output_value(enum ap_output k, const struct ap_vehicle *v, const struct ap_flight_result *r)
{
	switch (k) {
	case AP_OUT_APOGEE: return r->apogee;
	case AP_OUT_T_APOGEE: return r->t_apogee;
	case AP_OUT_H_MAX: return r->h_max;
	case AP_OUT_PERIGEE: return r->orbit_final.perigee_alt_m;
	case AP_OUT_ORBIT_APOGEE: return r->orbit_final.apogee_alt_m;
	case AP_OUT_LIFTOFF_MASS: return ap_vehicle_mass0(v);
	case AP_OUT_PAYLOAD: return v->payload;
	case AP_OUT_Q_MAX: return r->q_max_ascent;
	case AP_OUT_ACCEL_MAX: return r->accel_max_ascent_g0;
	case AP_OUT_MACH_MAX: return r->mach_max_up;
	default: return NAN;
	}
}

void ap_trade_opts_default(struct ap_trade_opts *t)
{
	t->rel_step = 1e-3;
	t->agreement = 1e-4;
	t->max_halvings = 12;
}

/* Fly 'v' with input 'in' at 'x' and read the outputs into 'y'. */
static enum ap_status fly_at(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                             const struct ap_flight_opts *o, const struct ap_input *in, double x,
                             const enum ap_output *out, size_t nout, double *y, struct ap_diag *diag)
{
	struct ap_vehicle w = *v; /* borrows the curves and tables; ap_input_apply rescales none */
	struct ap_flight_opts p = *o;
	struct ap_flight_result r;
	enum ap_status st;
	size_t k;

	if ((st = ap_input_apply(in, x, &w, &p, diag)) != AP_OK)
		return st;
	if ((st = ap_flight_run(&w, atm, aero, &p, &r, NULL, diag)) != AP_OK) {
		char what[96];

		snprintf(what, sizeof what, "%s = %.17g: ", in->name, x);
		ap_diag_prefix(diag, what);
		return st;
	}
	for (k = 0; k < nout; k++)
		y[k] = ap_output_value(out[k], &w, &r);
	return AP_OK;
}

/* The lower end of an input's range: masses, scales and times above 0; a launch
 * altitude at 0 or above; the rest unbounded here (ap_input_apply checks). */
static int at_lower_end(const struct ap_input *in, double x, double h)
{
	return in->kind == AP_IN_LAUNCH && strcmp(in->name, "altitude_m") == 0 && x - h < 0;
}

enum ap_status ap_trade_factor_run(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                                   const struct ap_flight_opts *o, const struct ap_trade_opts *t,
                                   const struct ap_input *in, const enum ap_output *out, size_t nout,
                                   const double *f0, struct ap_trade_factor *f, struct ap_diag *diag)
{
	double x = ap_input_nominal(in, v, o), h, prev[AP_TRADE_MAX_OUTPUTS], yp[AP_TRADE_MAX_OUTPUTS],
	       ym[AP_TRADE_MAX_OUTPUTS];
	enum ap_status st;
	unsigned i;
	size_t k;

	f->input = *in;
	f->nominal = x;
	f->flights = 0;
	f->converged = 0;
	f->agreement = INFINITY;
	h = x != 0 ? t->rel_step * fabs(x) : t->rel_step;
	f->one_sided = at_lower_end(in, x, h);
	for (i = 0; i <= t->max_halvings; i++, h /= 2) {
		double worst = 0;

		if ((st = fly_at(v, atm, aero, o, in, x + h, out, nout, yp, diag)) != AP_OK)
			return st;
		if ((st = fly_at(v, atm, aero, o, in, f->one_sided ? x + 2 * h : x - h, out, nout, ym, diag)) != AP_OK)
			return st;
		f->flights += 2;
		for (k = 0; k < nout; k++) {
			f->d[k] = f->one_sided ? (-3 * f0[k] + 4 * yp[k] - ym[k]) / (2 * h) : (yp[k] - ym[k]) / (2 * h);
			if (i > 0) {
				double diff = fabs(f->d[k] - prev[k]);
				double a = diff == 0 ? 0 : diff / fabs(f->d[k]);

				worst = a > worst || isnan(a) ? a : worst;
			}
			prev[k] = f->d[k];
		}
		f->h = h;
		if (i > 0) {
			f->agreement = worst;
			if (worst <= t->agreement) {
				f->converged = 1;
				break;
			}
		}
	}
	return AP_OK;
}

/* "stage2.propellant_kg" -> "stage2_propellant_m_per_kg" ('per' the output's unit). */
static void factor_key(struct ap_trade_factor *f)
{
	static const struct {
		const char *suffix, *key, *unit;
	} k[] = {
		{ "inert_kg", "inert_m_per_kg", "kg" }, { "propellant_kg", "propellant_m_per_kg", "kg" },
		{ "thrust_n", "thrust_m_per_n", "N" },  { "burn_time_s", "burn_time_m_per_s", "s" },
	};
	const char *name = f->input.name;
	size_t i;

	if (strcmp(name, "payload_kg") == 0) {
		snprintf(f->key, sizeof f->key, "payload_m_per_kg"), f->unit = "kg";
		return;
	}
	if (strcmp(name, "cd_scale") == 0) {
		snprintf(f->key, sizeof f->key, "cd_scale_m_per_unit"), f->unit = "unit";
		return;
	}
	if (strcmp(name, "altitude_m") == 0) {
		snprintf(f->key, sizeof f->key, "altitude_m_per_m"), f->unit = "m";
		return;
	}
	for (i = 0; i < sizeof k / sizeof k[0]; i++) {
		const char *dot = strchr(name, '.');

		if (dot && strcmp(dot + 1, k[i].suffix) == 0) {
			snprintf(f->key, sizeof f->key, "%.*s_%s", (int)(dot - name), name, k[i].key);
			f->unit = k[i].unit;
			return;
		}
	}
	snprintf(f->key, sizeof f->key, "%s", name), f->unit = "unit";
}

/* The inputs ap_trade_run differentiates against, in order; returns their count. */
static size_t trade_inputs(const struct ap_vehicle *v, struct ap_input *in)
{
	static const char *const per_stage[] = { "inert_kg", "propellant_kg", "thrust_n", "burn_time_s" };
	char name[48];
	size_t n = 0, i, j;

	if (ap_input_parse(&in[n], "payload_kg", v, NULL) == AP_OK)
		n++;
	for (i = 0; i < v->nstages; i++)
		for (j = 0; j < sizeof per_stage / sizeof per_stage[0]; j++) {
			snprintf(name, sizeof name, "stage%zu.%s", i + 1, per_stage[j]);
			if (ap_input_parse(&in[n], name, v, NULL) == AP_OK) /* a curve stage: inert only */
				n++;
		}
	if (ap_input_parse(&in[n], "cd_scale", v, NULL) == AP_OK)
		n++;
	if (ap_vehicle_is_3dof(v) && ap_input_parse(&in[n], "altitude_m", v, NULL) == AP_OK)
		n++;
	return n;
}

enum ap_status ap_trade_run(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                            const struct ap_flight_opts *o, const struct ap_trade_opts *t, struct ap_trade *res,
                            struct ap_diag *diag)
{
	struct ap_input in[AP_TRADE_MAX_INPUTS];
	struct ap_flight_result r;
	enum ap_status st;
	size_t n, i, k;

	memset(res, 0, sizeof *res);
	res->output[res->noutputs++] = AP_OUT_APOGEE;
	if (ap_vehicle_is_3dof(v))
		res->output[res->noutputs++] = AP_OUT_PERIGEE;
	if ((st = ap_flight_run(v, atm, aero, o, &r, NULL, diag)) != AP_OK)
		return st;
	res->flights = 1;
	for (k = 0; k < res->noutputs; k++)
		res->nominal[k] = ap_output_value(res->output[k], v, &r);
	if (!isfinite(res->nominal[0])) /* no apogee to take differences of (every factor would be nan) */
		return ap_diag_set(diag, AP_EINVAL, "the nominal flight reaches no apogee (it ends: %s), so no trade factor "
		                   "can be taken", ap_flight_end_name(r.end));
	n = trade_inputs(v, in);
	for (i = 0; i < n; i++) {
		struct ap_trade_factor *f = &res->f[i];

		st = ap_trade_factor_run(v, atm, aero, o, t, &in[i], res->output, res->noutputs, res->nominal, f, diag);
		if (st != AP_OK)
			return st;
		factor_key(f);
		res->flights += f->flights;
		res->n = i + 1;
	}
	return AP_OK;
}

double ap_trade_get(const struct ap_trade *res, const char *name, size_t k)
{
	size_t i;

	for (i = 0; i < res->n; i++)
		if (strcmp(res->f[i].input.name, name) == 0 && k < res->noutputs)
			return res->f[i].d[k];
	return NAN;
}
