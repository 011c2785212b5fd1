/* campaign.c: report definitions and running their studies (see campaign.h). */
#include <config.h>

#include "campaign.h"
#include "campaign_disp.h"
#include "inifile.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* A list of positive time steps ('tol' = 0) or of tolerances between 0 and 1. */
static enum ap_status parse_steps(const char *value, double *out, size_t max, size_t *n, int tol,
                                  struct ap_diag *diag)
{
	size_t i;

	if (ap_parse_list(value, out, max, n, diag) != AP_OK)
		return AP_EDATA;
	for (i = 0; i < *n; i++) {
		if (!tol && !(out[i] > 0))
			return ap_diag_set(diag, AP_EDATA, "%g is not a positive time step", out[i]);
		if (tol && !(out[i] > 0 && out[i] < 1))
			return ap_diag_set(diag, AP_EDATA, "rtol: %g is not a tolerance between 0 and 1", out[i]);
	}
	return AP_OK;
}

static enum ap_status positive(const char *key, const char *value, double *out, struct ap_diag *diag)
{
	if (ap_parse_double(value, out) != 0 || !(*out > 0))
		return ap_diag_set(diag, AP_EDATA, "%s: '%s' is not a positive number", key, value);
	return AP_OK;
}

static enum ap_status report_key(struct ap_campaign_def *d, const char *key, const char *value,
                                 struct ap_diag *diag)
{
	if (strcmp(key, "name") == 0) {
		const char *p;

		for (p = value; *p; p++)
			if (!isalnum((unsigned char)*p) && *p != '-' && *p != '_' && *p != '.')
				return ap_diag_set(diag, AP_EDATA, "name: '%s' may hold only letters, digits, '-', '_' and '.'",
				                   value);
		if (!value[0] || value[0] == '.')
			return ap_diag_set(diag, AP_EDATA, "name: '%s' is not a folder name", value);
		snprintf(d->name, sizeof d->name, "%s", value);
	} else if (strcmp(key, "title") == 0) {
		snprintf(d->title, sizeof d->title, "%s", value);
	} else if (strcmp(key, "vehicle") == 0) {
		snprintf(d->vehicle, sizeof d->vehicle, "%s", value);
	} else if (strcmp(key, "payload_kg") == 0) {
		return positive(key, value, &d->payload, diag);
	} else if (strcmp(key, "reference") == 0) {
		if (strchr(value, '/') || value[0] == '.')
			return ap_diag_set(diag, AP_EDATA, "reference: '%s' is not a name in data/reference/", value);
		snprintf(d->reference, sizeof d->reference, "%s", value);
	} else if (strcmp(key, "mass_fractions") == 0) {
		snprintf(d->mr, sizeof d->mr, "%s", value);
	} else if (strcmp(key, "method") == 0) {
		if (ap_method_parse(value, &d->opts.method) != 0)
			return ap_diag_set(diag, AP_EDATA, "method: '%s' is not a method (expected euler, rk4 or dopri5)", value);
	} else if (strcmp(key, "rtol") == 0) {
		return positive(key, value, &d->opts.rtol, diag);
	} else if (strcmp(key, "atol") == 0) {
		return positive(key, value, &d->opts.atol, diag);
	} else if (strcmp(key, "atmosphere") == 0) {
		if (!value[0] || strchr(value, '/') || value[0] == '.')
			return ap_diag_set(diag, AP_EDATA, "atmosphere: '%s' (expected paper, us1976 or a table's name)", value);
		snprintf(d->atmosphere, sizeof d->atmosphere, "%s", value);
	} else if (strcmp(key, "density_interp") == 0) {
		if (strcmp(value, "linear") != 0 && strcmp(value, "log") != 0)
			return ap_diag_set(diag, AP_EDATA, "density_interp: '%s' (expected linear or log)", value);
		d->log_density = strcmp(value, "log") == 0;
	} else if (strcmp(key, "dt_s") == 0) {
		return positive(key, value, &d->opts.dt, diag);
	} else if (strcmp(key, "trace_interval_s") == 0) {
		if (positive(key, value, &d->opts.trace_interval, diag) != AP_OK)
			return AP_EDATA;
		if (d->opts.trace_interval < AP_TRACE_INTERVAL_MIN)
			return ap_diag_set(diag, AP_EDATA, "%s: %s s is below the shortest trace interval, %g s", key, value,
			                   AP_TRACE_INTERVAL_MIN);
		return AP_OK;
	} else if (strcmp(key, "drag") == 0) {
		if (strcmp(value, "on") != 0 && strcmp(value, "off") != 0)
			return ap_diag_set(diag, AP_EDATA, "drag: '%s' (expected on or off)", value);
		d->opts.drag = strcmp(value, "on") == 0;
	} else if (strcmp(key, "gravity") == 0) {
		if (strcmp(value, "inverse-square") == 0)
			d->opts.gravity = AP_GRAVITY_INVERSE_SQUARE;
		else if (strcmp(value, "uniform") == 0)
			d->opts.gravity = AP_GRAVITY_UNIFORM;
		else if (strcmp(value, "none") == 0)
			d->opts.gravity = AP_GRAVITY_NONE;
		else
			return ap_diag_set(diag, AP_EDATA, "gravity: '%s' (expected inverse-square, uniform or none)", value);
	} else {
		return ap_diag_set(diag, AP_EDATA,
		                   "unknown key '%s' in [report] (expected name, title, vehicle, payload_kg, "
		                   "mass_fractions, reference, method, dt_s, rtol, atol, atmosphere, density_interp, trace_interval_s, "
		                   "drag or gravity)", key);
	}
	return AP_OK;
}

static enum ap_status def_handler(void *user, const char *section, const char *key, const char *value,
                                  int line, struct ap_diag *diag)
{
	struct ap_campaign_def *d = user;
	char *end;
	long n;

	if (strcmp(section, "report") == 0)
		return report_key(d, key, value, diag);
	if (strcmp(section, "convergence") == 0) {
		d->have_convergence = 1;
		if (strcmp(key, "dt_s") == 0)
			return parse_steps(value, d->conv_dt, AP_CAMPAIGN_MAX_DT, &d->nconv_dt, 0, diag);
		if (strcmp(key, "rtol") == 0)
			return parse_steps(value, d->conv_rtol, AP_CAMPAIGN_MAX_DT, &d->nconv_rtol, 1, diag);
		return ap_diag_set(diag, AP_EDATA, "unknown key '%s' in [convergence] (expected dt_s or rtol)", key);
	}
	if (strcmp(section, "grid") == 0) {
		n = strncmp(key, "mr", 2) == 0 ? strtol(key + 2, &end, 10) : 0;
		if (n < 1 || n > AP_MAX_STAGES || *end)
			return ap_diag_set(diag, AP_EDATA, "unknown key '%s' in [grid] (expected mr1, mr2, ...)", key);
		snprintf(d->grid[n - 1], sizeof d->grid[0], "%s", value);
		d->have_grid = 1;
		return AP_OK;
	}
	if (strcmp(section, "verification") == 0) {
		d->verify = 1;
		if (strcmp(key, "rtol") != 0)
			return ap_diag_set(diag, AP_EDATA, "unknown key '%s' in [verification] (expected rtol)", key);
		if (positive(key, value, &d->verify_rtol, diag) != AP_OK || d->verify_rtol >= 1)
			return ap_diag_set(diag, AP_EDATA, "rtol: '%s' is not a tolerance between 0 and 1", value);
		return AP_OK;
	}
	if (strcmp(section, "dispersion") == 0)
		return ap_campaign_disp_key(d, key, value, line, report_key, diag);
	if (strcmp(section, "stage sweeps") == 0) {
		if (strcmp(key, "range") != 0)
			return ap_diag_set(diag, AP_EDATA, "unknown key '%s' in [stage sweeps] (expected range)", key);
		snprintf(d->stage_sweep, sizeof d->stage_sweep, "%s", value);
		return AP_OK;
	}
	if (strcmp(section, "requirements") == 0)
		return ap_req_parse_line(&d->requirements, key, value, line, diag);
	return ap_diag_set(diag, AP_EDATA,
	                   "unknown section [%s] (expected [report], [convergence], [grid], [stage sweeps], [verification], "
	                   "[dispersion] or [requirements])", section);
}

enum ap_status ap_campaign_def_load(struct ap_campaign_def *d, const char *path, struct ap_diag *diag)
{
	enum ap_status st;
	const char *base = strrchr(path, '/');
	char *dot;

	memset(d, 0, sizeof *d);
	snprintf(d->path, sizeof d->path, "%s", path);
	snprintf(d->name, sizeof d->name, "%s", base ? base + 1 : path); /* default: the file's stem */
	if ((dot = strrchr(d->name, '.')) != NULL && dot != d->name)
		*dot = '\0';
	snprintf(d->vehicle, sizeof d->vehicle, "pegasus-xl");
	d->payload = NAN;
	ap_flight_opts_default(&d->opts);
	d->opts.trace_interval = 0.1;
	d->verify_rtol = 1e-10;
	d->disp_opts = d->opts;
	st = ap_ini_parse(path, def_handler, d, diag);
	if (st == AP_OK && d->have_dispersion)
		st = ap_campaign_disp_load(d, diag);
	if (st == AP_OK)
		st = ap_req_set_finish(&d->requirements, path, diag);
	if (st == AP_OK && !d->title[0])
		snprintf(d->title, sizeof d->title, "apogee report: %s", d->name);
	return st;
}

/* Progress across the campaign's studies: each study's own count offset by the flights
 * of the studies before it. */
struct progress_ctx {
	ap_progress_fn fn;
	void *user;
	size_t offset, total;
};

static void forward_progress(void *user, size_t done, size_t total)
{
	struct progress_ctx *p = user;

	(void)total;
	if (p->fn)
		p->fn(p->user, p->offset + done, p->total);
}

static enum ap_status parse_ranges(struct ap_range *r, const struct ap_vehicle *v,
                                   const char (*text)[64], const char *what, struct ap_diag *diag)
{
	struct ap_diag local;
	size_t i;

	for (i = 0; i < v->nstages; i++) {
		if (!text[i][0]) {
			r[i] = (struct ap_range){ v->stage[i].mr, v->stage[i].mr, 1 };
		} else if (ap_range_parse(&r[i], text[i], v->stage[i].mr_max, i + 1, &local) != AP_OK) {
			return ap_diag_set(diag, AP_EINVAL, "%s: %s", what, local.msg);
		}
	}
	return AP_OK;
}

/* The ranges of each stage's own sweep: that stage over def->stage_sweep, the others
 * fixed at the reference vehicle's mass fractions. */
static enum ap_status stage_ranges(struct ap_campaign *c, const struct ap_campaign_def *def,
                                   struct ap_diag *diag)
{
	char text[AP_MAX_STAGES][64];
	enum ap_status st;
	size_t k;

	for (k = 0; k < c->vehicle.nstages; k++) {
		memset(text, 0, sizeof text);
		snprintf(text[k], sizeof text[k], "%s", def->stage_sweep);
		st = parse_ranges(c->stage_range[k], &c->vehicle, (const char (*)[64])text, "[stage sweeps]", diag);
		if (st != AP_OK)
			return st;
	}
	return AP_OK;
}

static enum ap_status run_stage_sweeps(struct ap_campaign *c, const struct ap_atmos *atm,
                                       const struct ap_aero *aero, unsigned threads,
                                       struct progress_ctx *pc, struct ap_diag *diag)
{
	enum ap_status st;
	size_t k;

	for (k = 0; k < c->vehicle.nstages; k++) {
		st = ap_sweep_run(&c->vehicle, atm, aero, &c->opts, c->stage_range[k], threads, forward_progress, pc,
		                  &c->stage[k], diag);
		if (st != AP_OK)
			return st;
		pc->offset += c->stage[k].n;
	}
	return AP_OK;
}

static enum ap_status apply_vehicle(struct ap_campaign *c, const struct ap_campaign_def *def,
                                    struct ap_diag *diag)
{
	struct ap_diag local;

	if (!isnan(def->payload) && ap_vehicle_set_payload(&c->vehicle, def->payload, diag) != AP_OK)
		return AP_EINVAL;
	if (!def->mr[0])
		return AP_OK;
	/* numbers, 'max' or 'half', as everywhere a mass fraction is given */
	if (ap_vehicle_set_mr_text(&c->vehicle, def->mr, &local) != AP_OK)
		return ap_diag_set(diag, AP_EINVAL, "mass_fractions: %s", local.msg);
	return AP_OK;
}

static const double default_rtols[] = AP_CAMPAIGN_DEFAULT_RTOLS;

/* The values the convergence study of 'def' varies under 'o': the time steps, or for
 * dopri5 its tolerances (the default list when it gives none). */
static void conv_list(const struct ap_campaign_def *def, const struct ap_flight_opts *o, const double **v,
                      size_t *n)
{
	*v = def->conv_dt;
	*n = def->have_convergence ? def->nconv_dt : 0;
	if (o->method != AP_METHOD_DOPRI5)
		return;
	*v = def->nconv_rtol ? def->conv_rtol : default_rtols;
	*n = def->nconv_rtol ? def->nconv_rtol : sizeof default_rtols / sizeof default_rtols[0];
	if (!def->have_convergence)
		*n = 0;
}

/* The convergence study and the converged run its errors are measured against: DOPRI5
 * at AP_CAMPAIGN_CONV_REF_RTOL or a decade below the tightest tolerance flown. */
static enum ap_status run_convergence(struct ap_campaign *c, const double *v, size_t n, const struct ap_atmos *atm,
                                      const struct ap_aero *aero, struct ap_diag *diag)
{
	struct ap_flight_opts o = c->opts;
	enum ap_status st;
	size_t i;

	c->nconv = n;
	if (n == 0)
		return AP_OK;
	if ((st = ap_converge_run(&c->vehicle, atm, aero, &c->opts, v, n, c->conv, diag)) != AP_OK)
		return st;
	o.method = AP_METHOD_DOPRI5;
	o.rtol = AP_CAMPAIGN_CONV_REF_RTOL;
	for (i = 0; c->opts.method == AP_METHOD_DOPRI5 && i < n; i++)
		o.rtol = fmin(o.rtol, v[i] / 10);
	o.rtol = fmax(o.rtol, AP_CAMPAIGN_CONV_REF_RTOL_MIN);
	o.atol = o.rtol * 1e-3;
	c->conv_ref_opts = o;
	return ap_flight_run(&c->vehicle, atm, aero, &o, &c->conv_ref, NULL, diag);
}

/* The flights of the grid and the stage sweeps of 'c' (ranges parsed): checked, as a
 * sweep's count. */
static enum ap_status sweep_flights(const struct ap_campaign *c, const struct ap_campaign_def *def, size_t *total,
                                    struct ap_diag *diag)
{
	enum ap_status st;
	size_t k, n;

	*total = 0;
	if (def->have_grid &&
	    (st = ap_sweep_count_checked(c->grid_range, c->vehicle.nstages, total, diag)) != AP_OK) {
		ap_diag_prefix(diag, "[grid]: ");
		return st;
	}
	for (k = 0; def->stage_sweep[0] && k < c->vehicle.nstages; k++) {
		if ((st = ap_sweep_count_checked(c->stage_range[k], c->vehicle.nstages, &n, diag)) != AP_OK)
			return st;
		*total += n; /* at most 17 x 10^12: no wrap */
	}
	return AP_OK;
}

enum ap_status ap_campaign_count(const struct ap_campaign_def *def, const struct ap_vehicle *v, size_t *flights,
                                 struct ap_vehicle *first, struct ap_diag *diag)
{
	struct ap_campaign *c = calloc(1, sizeof *c); /* large; only the vehicle and ranges are used */
	double mr[AP_MAX_STAGES];
	enum ap_status st;
	size_t i;

	if (!c)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	c->vehicle = *v;
	if ((st = apply_vehicle(c, def, diag)) != AP_OK ||
	    (def->have_grid && (st = parse_ranges(c->grid_range, &c->vehicle, def->grid, "[grid]", diag)) != AP_OK) ||
	    (def->stage_sweep[0] && (st = stage_ranges(c, def, diag)) != AP_OK) ||
	    (st = sweep_flights(c, def, flights, diag)) != AP_OK)
		goto out;
	if (def->have_dispersion) { /* its inputs named on the vehicle before anything flies */
		struct ap_disp_def *dd = malloc(sizeof *dd);

		st = dd ? ap_campaign_disp_bind(def, &c->vehicle, &def->opts, dd, diag)
		        : ap_diag_set(diag, AP_ENOMEM, "out of memory");
		free(dd);
		if (st != AP_OK)
			goto out;
		*flights += ap_campaign_disp_flights(def);
	}
	if (first) {
		*first = c->vehicle;
		for (i = 0; def->have_grid && i < c->vehicle.nstages; i++)
			mr[i] = c->grid_range[i].min;
		if (def->have_grid)
			st = ap_vehicle_set_mr(first, mr, c->vehicle.nstages, diag);
	}
out:
	free(c);
	return st;
}

enum ap_status ap_campaign_run(struct ap_campaign *c, const struct ap_campaign_def *def,
                               const struct ap_vehicle *v, const struct ap_atmos *atm,
                               const struct ap_aero *aero, unsigned threads, ap_progress_fn progress,
                               void *user, struct ap_diag *diag)
{
	struct progress_ctx pc = { progress, user, 0, 0 };
	const double *conv;
	enum ap_status st;
	size_t nconv;

	memset(c, 0, sizeof *c);
	ap_trace_init(&c->trace);
	c->vehicle = *v;
	c->opts = def->opts;
	c->atm = atm;
	if ((st = apply_vehicle(c, def, diag)) != AP_OK)
		return st;
	if (def->have_grid &&
	    (st = parse_ranges(c->grid_range, &c->vehicle, def->grid, "[grid]", diag)) != AP_OK)
		return st;
	if (def->stage_sweep[0] && (st = stage_ranges(c, def, diag)) != AP_OK)
		return st;
	conv_list(def, &c->opts, &conv, &nconv);
	if ((st = sweep_flights(c, def, &pc.total, diag)) != AP_OK)
		return st;
	pc.total += 1 + nconv + (nconv > 0) + ap_campaign_disp_flights(def);
	if ((st = ap_flight_run_ledger(&c->vehicle, atm, aero, &c->opts, &c->flight, &c->trace, &c->validity, diag)) !=
	        AP_OK ||
	    (st = ap_errbar_run(&c->errbar, &c->vehicle, atm, aero, &c->opts, &c->flight, diag)) != AP_OK)
		return st;
	pc.offset = 1;
	if ((st = run_convergence(c, conv, nconv, atm, aero, diag)) != AP_OK)
		return st;
	pc.offset += nconv + (nconv > 0);
	if (def->have_grid) {
		st = ap_sweep_run(&c->vehicle, atm, aero, &c->opts, c->grid_range, threads, forward_progress, &pc,
		                  &c->grid, diag);
		if (st != AP_OK)
			return st;
		pc.offset += c->grid.n;
	}
	if (def->stage_sweep[0] && (st = run_stage_sweeps(c, atm, aero, threads, &pc, diag)) != AP_OK)
		return st;
	if (def->have_dispersion) {
		if ((st = ap_campaign_disp_run(c, def, atm, aero, threads, forward_progress, &pc, diag)) != AP_OK)
			return st;
		pc.offset += ap_campaign_disp_flights(def);
	}
	if (progress)
		progress(user, pc.offset, pc.total);
	return AP_OK;
}

void ap_campaign_free(struct ap_campaign *c)
{
	size_t k;

	if (!c)
		return;
	ap_trace_free(&c->trace);
	ap_sweep_free(&c->grid);
	for (k = 0; k < AP_MAX_STAGES; k++)
		ap_sweep_free(&c->stage[k]);
	ap_campaign_disp_free(c->disp);
	c->disp = NULL;
}

enum ap_status ap_campaign_verify(struct ap_campaign *c, const struct ap_campaign_def *def,
                                  const struct ap_campaign_atmospheres *atms, const struct ap_atmos *atm,
                                  const struct ap_aero *aero, struct ap_diag *diag)
{
	struct ap_flight_opts o = c->opts;
	struct ap_atmos lin, lg;
	enum ap_status st;

	o.method = AP_METHOD_DOPRI5;
	o.rtol = def->verify_rtol;
	o.atol = def->verify_rtol * 1e-3;
	c->verify_opts = o;
	if ((st = ap_flight_run(&c->vehicle, atm, aero, &o, &c->converged, NULL, diag)) != AP_OK)
		return st;
	/* the same table both ways: shallow copies share its (read-only) arrays */
	lin = *atms->table;
	lg = *atms->table;
	if ((st = ap_atmos_set_log_density(&lin, 0, diag)) != AP_OK || (st = ap_atmos_set_log_density(&lg, 1, diag)) != AP_OK)
		return st;
	if ((st = ap_flight_run(&c->vehicle, &lin, aero, &o, &c->atm_linear, NULL, diag)) != AP_OK ||
	    (st = ap_flight_run(&c->vehicle, &lg, aero, &o, &c->atm_log, NULL, diag)) != AP_OK)
		return st;
	if (atms->us1976 &&
	    (st = ap_flight_run(&c->vehicle, atms->us1976, aero, &o, &c->atm_us1976, NULL, diag)) != AP_OK)
		return st;
	if (!atms->us1976)
		c->atm_us1976.apogee = NAN;
	ap_verify_init(&c->checks);
	if (ap_verify_closed_form_applies(&c->vehicle, c->checks_note, sizeof c->checks_note) &&
	    ((st = ap_verify_closed_forms(&c->checks, &c->vehicle, atm, aero, &o, diag)) != AP_OK ||
	     (st = ap_verify_orders(&c->checks, &c->vehicle, atm, aero, &o, diag)) != AP_OK))
		return st;
	if (atms->us1976)
		ap_verify_us1976(&c->checks, atms->us1976);
	c->verified = 1;
	return AP_OK;
}

int ap_campaign_disp_value(const struct ap_campaign *c, const char *key, const char *stat, double *v)
{
	static const char *const pname[AP_STATS_NP] = { "P1", "P5", "P50", "P95", "P99" };
	const struct ap_summary *s;
	int k = c && c->disp ? ap_disp_output_parse(key) : -1;
	size_t i;

	if (k < 0 || (size_t)k >= c->disp->nout || !stat)
		return -1;
	s = &c->disp->st[k].s;
	if (strcasecmp(stat, "mean") == 0)
		*v = s->mean;
	else if (strcasecmp(stat, "sd") == 0)
		*v = s->sd;
	else if (strcasecmp(stat, "min") == 0)
		*v = s->min;
	else if (strcasecmp(stat, "max") == 0)
		*v = s->max;
	else {
		for (i = 0; i < AP_STATS_NP && strcasecmp(stat, pname[i]) != 0; i++)
			;
		if (i == AP_STATS_NP)
			return -1;
		*v = s->q[i];
	}
	return 0;
}
