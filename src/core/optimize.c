/* optimize.c: box-bounded Nelder-Mead with restarts (optimize.h), and the design
 * optimiser that flies it. The minimiser works in the unit box, each coordinate scaled by
 * its range, with the standard coefficients (reflection 1, expansion 2, contraction and
 * shrink 1/2; Nelder and Mead 1965, Lagarias et al. 1998); a trial point is projected
 * onto the box before it is evaluated. */
#include <config.h>

#include "optimize.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ap_nm_opts_default(struct ap_nm_opts *o)
{
	o->init_step = 0.1;
	o->xtol = 1e-7;
	o->ftol = 1e-10;
	o->max_evals = 5000;
	o->max_restarts = 5;
}

/* The minimiser's state: the problem in unit coordinates, the simplex and the counts. */
struct nm {
	size_t n;
	const double *lo, *hi;
	ap_nm_fn fn;
	void *user;
	struct ap_diag *diag;
	double v[AP_NM_MAX_DIM + 1][AP_NM_MAX_DIM]; /* vertices, unit coordinates */
	double f[AP_NM_MAX_DIM + 1];
	unsigned evals, iters, max_evals;
};

/* Project 'u' into the unit box and evaluate there. */
static enum ap_status nm_eval(struct nm *s, double *u, double *f)
{
	double x[AP_NM_MAX_DIM];
	enum ap_status st;
	size_t j;

	for (j = 0; j < s->n; j++) {
		u[j] = u[j] < 0 ? 0 : u[j] > 1 ? 1 : u[j];
		x[j] = s->lo[j] + u[j] * (s->hi[j] - s->lo[j]);
	}
	s->evals++;
	if ((st = s->fn(x, f, s->user, s->diag)) != AP_OK)
		return st;
	if (!isfinite(*f))
		*f = INFINITY;
	return AP_OK;
}

static void nm_sort(struct nm *s)
{
	size_t i, k;

	for (i = 1; i <= s->n; i++) /* insertion sort, n + 1 vertices */
		for (k = i; k > 0 && s->f[k] < s->f[k - 1]; k--) {
			double t = s->f[k], tv[AP_NM_MAX_DIM];

			memcpy(tv, s->v[k], sizeof tv);
			s->f[k] = s->f[k - 1], s->f[k - 1] = t;
			memcpy(s->v[k], s->v[k - 1], sizeof tv);
			memcpy(s->v[k - 1], tv, sizeof tv);
		}
}

/* A fresh simplex about 'u0' (already evaluated: f0): each edge 'step' along one
 * coordinate, inward where the box ends. */
static enum ap_status nm_simplex(struct nm *s, const double *u0, double f0, double step)
{
	enum ap_status st;
	size_t i, j;

	for (i = 0; i <= s->n; i++)
		for (j = 0; j < s->n; j++)
			s->v[i][j] = u0[j];
	s->f[0] = f0;
	for (i = 1; i <= s->n; i++) {
		double *u = s->v[i];

		u[i - 1] += u0[i - 1] + step <= 1 ? step : -step;
		if ((st = nm_eval(s, u, &s->f[i])) != AP_OK)
			return st;
	}
	return AP_OK;
}

/* The point c + t (p - c) into 'out'. */
static void nm_line(size_t n, const double *c, const double *p, double t, double *out)
{
	size_t j;

	for (j = 0; j < n; j++)
		out[j] = c[j] + t * (p[j] - c[j]);
}

static int nm_done(const struct nm *s, const struct ap_nm_opts *o)
{
	double size = 0;
	size_t i, j;

	for (i = 1; i <= s->n; i++)
		for (j = 0; j < s->n; j++)
			size = fmax(size, fabs(s->v[i][j] - s->v[0][j]));
	return size <= o->xtol || s->f[s->n] - s->f[0] <= o->ftol;
}

/* One Nelder-Mead step on the sorted simplex. */
static enum ap_status nm_step(struct nm *s)
{
	double c[AP_NM_MAX_DIM] = { 0 }, xr[AP_NM_MAX_DIM], xe[AP_NM_MAX_DIM], xc[AP_NM_MAX_DIM], fr, fe, fc;
	size_t n = s->n, i, j;
	enum ap_status st;

	for (i = 0; i < n; i++)
		for (j = 0; j < n; j++)
			c[j] += s->v[i][j] / (double)n;
	nm_line(n, c, s->v[n], -1, xr);
	if ((st = nm_eval(s, xr, &fr)) != AP_OK)
		return st;
	if (fr < s->f[0]) {
		nm_line(n, c, xr, 2, xe);
		if ((st = nm_eval(s, xe, &fe)) != AP_OK)
			return st;
		memcpy(s->v[n], fe < fr ? xe : xr, n * sizeof(double));
		s->f[n] = fe < fr ? fe : fr;
		return AP_OK;
	}
	if (fr < s->f[n - 1]) {
		memcpy(s->v[n], xr, n * sizeof(double)), s->f[n] = fr;
		return AP_OK;
	}
	/* contract: outside towards xr if it beat the worst, else inside */
	nm_line(n, c, fr < s->f[n] ? xr : s->v[n], 0.5, xc);
	if ((st = nm_eval(s, xc, &fc)) != AP_OK)
		return st;
	if (fc < fmin(fr, s->f[n])) {
		memcpy(s->v[n], xc, n * sizeof(double)), s->f[n] = fc;
		return AP_OK;
	}
	for (i = 1; i <= n; i++) { /* shrink towards the best */
		nm_line(n, s->v[0], s->v[i], 0.5, s->v[i]);
		if ((st = nm_eval(s, s->v[i], &s->f[i])) != AP_OK)
			return st;
	}
	return AP_OK;
}

/* Run from the simplex in 's' until done or out of evaluations; 1 if done. */
static enum ap_status nm_run(struct nm *s, const struct ap_nm_opts *o, int *done)
{
	enum ap_status st;

	for (;;) {
		nm_sort(s);
		if ((*done = nm_done(s, o)) || s->evals + s->n + 2 > s->max_evals)
			return AP_OK;
		if ((st = nm_step(s)) != AP_OK)
			return st;
		s->iters++;
	}
}

enum ap_status ap_nm_minimize(size_t n, const double *x0, const double *lo, const double *hi, ap_nm_fn fn,
                              void *user, const struct ap_nm_opts *o, struct ap_nm_result *r,
                              struct ap_diag *diag)
{
	struct nm *s;
	double u0[AP_NM_MAX_DIM], f0, best;
	enum ap_status st;
	int done = 0;
	size_t j;

	memset(r, 0, sizeof *r);
	if (n < 1 || n > AP_NM_MAX_DIM)
		return ap_diag_set(diag, AP_EINVAL, "the minimiser takes 1 to %d variables, not %zu", AP_NM_MAX_DIM, n);
	for (j = 0; j < n; j++)
		if (!(lo[j] < hi[j]) || !isfinite(lo[j]) || !isfinite(hi[j]))
			return ap_diag_set(diag, AP_EINVAL, "variable %zu: the bounds %g:%g are not LO < HI", j + 1, lo[j],
			                   hi[j]);
	if (!(s = calloc(1, sizeof *s)))
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	s->n = n, s->lo = lo, s->hi = hi, s->fn = fn, s->user = user, s->diag = diag;
	s->max_evals = o->max_evals;
	for (j = 0; j < n; j++)
		u0[j] = isfinite(x0[j]) ? (x0[j] - lo[j]) / (hi[j] - lo[j]) : 0.5;
	if ((st = nm_eval(s, u0, &f0)) != AP_OK || (st = nm_simplex(s, u0, f0, o->init_step)) != AP_OK ||
	    (st = nm_run(s, o, &done)) != AP_OK)
		goto out;
	while (done && r->restarts < o->max_restarts && s->evals + 2 * n + 2 <= s->max_evals) {
		best = s->f[0];
		memcpy(u0, s->v[0], sizeof u0);
		r->restarts++;
		if ((st = nm_simplex(s, u0, best, o->init_step)) != AP_OK || (st = nm_run(s, o, &done)) != AP_OK)
			goto out;
		if (best - s->f[0] <= o->ftol)
			break; /* the restart found nothing better: a minimum, not a collapsed simplex */
	}
	r->converged = done;
	r->f = s->f[0];
	for (j = 0; j < n; j++)
		r->x[j] = lo[j] + s->v[0][j] * (hi[j] - lo[j]);
out:
	r->evaluations = s->evals;
	r->iterations = s->iters;
	free(s);
	return st;
}

/* --- the design optimiser */

#define MR_HELP "mrN or mrN=LO:HI (stage N's mass fraction, 1 < LO < HI <= its maximum)"
#define VAR_HELP MR_HELP ", or NAME=LO:HI with NAME an input (payload_kg, stageN.inert_kg, stageN.thrust_scale, " \
	"cd_scale, a [launch] key ...) or a steering key (pitch_kick_deg, turn_start_s, elevation_deg ...)"

static int parse_range(const char *text, double *lo, double *hi)
{
	char buf[128], *colon;

	if (strlen(text) >= sizeof buf)
		return -1;
	strcpy(buf, text);
	if (!(colon = strchr(buf, ':')))
		return -1;
	*colon = '\0';
	return ap_parse_double(buf, lo) == 0 && ap_parse_double(colon + 1, hi) == 0 ? 0 : -1;
}

static enum ap_status mr_var(struct ap_opt_var *var, const char *spec, const char *eq, const struct ap_vehicle *v,
                             struct ap_diag *diag)
{
	char *end;
	unsigned long n = strtoul(spec + 2, &end, 10);
	double mx;

	if (end == spec + 2 || (end != eq && *end) || n < 1 || n > v->nstages)
		return ap_diag_set(diag, AP_EINVAL, "--vary '%s': the vehicle '%s' has mass fractions mr1 to mr%zu", spec,
		                   v->name, v->nstages);
	var->kind = AP_VAR_MR;
	var->stage = n - 1;
	mx = v->stage[n - 1].mr_max;
	var->lo = mx / 2 > 1 ? mx / 2 : (1 + mx) / 2, var->hi = mx;
	if (*end == '=') {
		if (parse_range(end + 1, &var->lo, &var->hi) != 0)
			return ap_diag_set(diag, AP_EINVAL, "--vary '%s': write the bounds as LO:HI (expected %s)", spec,
			                   MR_HELP);
		if (!(var->lo > 1 && var->lo < var->hi && var->hi <= mx + AP_MR_ROUNDING))
			return ap_diag_set(diag, AP_EINVAL, "--vary '%s': the bounds must be 1 < LO < HI <= %.4f (stage %lu's "
			                   "maximum mass fraction)", spec, mx, n);
		var->hi = fmin(var->hi, mx);
	}
	return AP_OK;
}

enum ap_status ap_opt_var_parse(struct ap_opt_var *var, const char *spec, const struct ap_vehicle *v,
                                struct ap_diag *diag)
{
	const char *eq = strchr(spec, '=');
	struct ap_vehicle w;
	struct ap_flight_opts o;
	size_t len = eq ? (size_t)(eq - spec) : strlen(spec);

	memset(var, 0, sizeof *var);
	if (len == 0 || len >= sizeof var->name)
		return ap_diag_set(diag, AP_EINVAL, "--vary '%s': expected %s", spec, VAR_HELP);
	memcpy(var->name, spec, len);
	if (strncmp(spec, "mr", 2) == 0 && isdigit((unsigned char)spec[2]))
		return mr_var(var, spec, eq ? eq : spec + len, v, diag);
	if (!eq)
		return ap_diag_set(diag, AP_EINVAL, "--vary '%s': give the bounds as %s=LO:HI (expected %s)", spec,
		                   var->name, VAR_HELP);
	if (parse_range(eq + 1, &var->lo, &var->hi) != 0)
		return ap_diag_set(diag, AP_EINVAL, "--vary '%s': write the bounds as LO:HI, two numbers", spec);
	if (!(var->lo < var->hi))
		return ap_diag_set(diag, AP_EINVAL, "--vary '%s': LO %g is not below HI %g", spec, var->lo, var->hi);
	ap_flight_opts_default(&o);
	if (ap_input_parse(&var->input, var->name, v, NULL) == AP_OK) {
		var->kind = AP_VAR_INPUT;
		w = *v;
		if (ap_input_apply(&var->input, var->lo, &w, &o, diag) != AP_OK || (w = *v, 0) ||
		    ap_input_apply(&var->input, var->hi, &w, &o, diag) != AP_OK) {
			ap_diag_prefix(diag, "--vary: ");
			return AP_EINVAL;
		}
		return AP_OK;
	}
	var->kind = AP_VAR_PARAM;
	w = *v;
	if (ap_vehicle_set_param(&w, var->name, var->lo, diag) != AP_OK) {
		if (strncmp(diag ? diag->msg : "unknown", "unknown", 7) == 0)
			return ap_diag_set(diag, AP_EINVAL, "--vary '%s': unknown input '%s' (expected %s)", spec, var->name,
			                   VAR_HELP);
		ap_diag_prefix(diag, "--vary: ");
		return AP_EINVAL;
	}
	w = *v;
	if (ap_vehicle_set_param(&w, var->name, var->hi, diag) != AP_OK) {
		ap_diag_prefix(diag, "--vary: ");
		return AP_EINVAL;
	}
	return AP_OK;
}

enum ap_status ap_opt_constraint_parse(struct ap_opt_constraint *c, const char *text, struct ap_diag *diag)
{
	char key[64];
	const char *p = text, *op;
	size_t len;
	int k, greater;

	memset(c, 0, sizeof *c);
	while (isspace((unsigned char)*p))
		p++;
	for (op = p; *op && *op != '>' && *op != '<'; op++)
		;
	len = (size_t)(op - p);
	while (len > 0 && isspace((unsigned char)p[len - 1]))
		len--;
	if (!*op || op[1] != '=' || len == 0 || len >= sizeof key)
		return ap_diag_set(diag, AP_EINVAL, "--constraint '%s': expected 'KEY >= VALUE' or 'KEY <= VALUE' with "
		                   "KEY one of %s", text, ap_output_names);
	memcpy(key, p, len), key[len] = '\0';
	if ((k = ap_output_find(key)) < 0)
		return ap_diag_set(diag, AP_EINVAL, "--constraint '%s': unknown output '%s' (expected %s)", text, key,
		                   ap_output_names);
	greater = *op == '>';
	for (op += 2; isspace((unsigned char)*op); op++)
		;
	if (ap_parse_double(op, &c->value) != 0)
		return ap_diag_set(diag, AP_EINVAL, "--constraint '%s': '%s' is not a finite number", text, op);
	c->output = (enum ap_output)k;
	c->greater = greater;
	snprintf(c->text, sizeof c->text, "%s %s %.10g", key, c->greater ? ">=" : "<=", c->value);
	return AP_OK;
}

enum ap_status ap_opt_apply(const struct ap_opt_problem *p, const double *x, struct ap_vehicle *w,
                            struct ap_flight_opts *o, struct ap_diag *diag)
{
	double mr[AP_MAX_STAGES];
	enum ap_status st;
	size_t i, nmr = 0;

	for (i = 0; i < w->nstages; i++)
		mr[i] = w->stage[i].mr;
	for (i = 0; i < p->nvars; i++)
		if (p->var[i].kind == AP_VAR_MR)
			mr[p->var[i].stage] = x[i], nmr++;
	if (nmr && (st = ap_vehicle_set_mr(w, mr, w->nstages, diag)) != AP_OK)
		return st;
	for (i = 0; i < p->nvars; i++) {
		if (p->var[i].kind == AP_VAR_INPUT)
			st = ap_input_apply(&p->var[i].input, x[i], w, o, diag);
		else if (p->var[i].kind == AP_VAR_PARAM)
			st = ap_vehicle_set_param(w, p->var[i].name, x[i], diag);
		else
			st = AP_OK;
		if (st != AP_OK)
			return st;
	}
	return AP_OK;
}

struct opt_ctx {
	const struct ap_opt_problem *p;
	const struct ap_vehicle *v;
	const struct ap_atmos *atm;
	const struct ap_aero *aero;
	struct ap_flight_opts o;
	double scale;              /* |objective| at the start (1 if that is 0 or not finite) */
};

static double con_scale(const struct ap_opt_constraint *c)
{
	return fmax(fabs(c->value), 1);
}

/* Fly 'x' and fill 'out' (every output); AP_OK also for a flight that failed (out NAN). */
static enum ap_status opt_fly(struct opt_ctx *c, const double *x, double *out, struct ap_diag *diag)
{
	struct ap_vehicle w = *c->v;
	struct ap_flight_opts o = c->o;
	struct ap_flight_result r;
	enum ap_status st;
	int k;

	for (k = 0; k < AP_OUT_N; k++)
		out[k] = NAN;
	if (ap_opt_apply(c->p, x, &w, &o, NULL) != AP_OK)
		return AP_OK;
	st = ap_flight_run(&w, c->atm, c->aero, &o, &r, NULL, diag);
	if (st == AP_ECANCEL)
		return st;
	if (st != AP_OK)
		return AP_OK;
	for (k = 0; k < AP_OUT_N; k++)
		out[k] = ap_output_value((enum ap_output)k, &w, &r);
	return AP_OK;
}

static enum ap_status opt_objective(const double *x, double *f, void *user, struct ap_diag *diag)
{
	struct opt_ctx *c = user;
	double out[AP_OUT_N], pen = 0;
	enum ap_status st;
	size_t i;

	if ((st = opt_fly(c, x, out, diag)) != AP_OK)
		return st;
	for (i = 0; i < c->p->ncons; i++) {
		const struct ap_opt_constraint *k = &c->p->con[i];
		double g = out[k->output], viol = k->greater ? k->value - g : g - k->value;

		if (isnan(g))
			viol = INFINITY;
		pen += viol > 0 ? viol / con_scale(k) : 0;
	}
	*f = -out[c->p->objective] / c->scale + AP_OPT_PENALTY * pen;
	return AP_OK;
}

static int needs_descent(const struct ap_opt_problem *p)
{
	size_t i;

	if (ap_output_needs_descent(p->objective))
		return 1;
	for (i = 0; i < p->ncons; i++)
		if (ap_output_needs_descent(p->con[i].output))
			return 1;
	return 0;
}

enum ap_status ap_opt_run(const struct ap_opt_problem *p, const struct ap_vehicle *v, const struct ap_atmos *atm,
                          const struct ap_aero *aero, const struct ap_flight_opts *o, const struct ap_nm_opts *nmo,
                          struct ap_opt_result *r, struct ap_diag *diag)
{
	struct opt_ctx c = { p, v, atm, aero, *o, 1 };
	double lo[AP_NM_MAX_DIM], hi[AP_NM_MAX_DIM], x0[AP_NM_MAX_DIM], out0[AP_OUT_N];
	enum ap_status st;
	size_t i;

	memset(r, 0, sizeof *r);
	if (!needs_descent(p))
		c.o.until = AP_UNTIL_APOGEE;
	for (i = 0; i < p->nvars; i++) {
		lo[i] = p->var[i].lo, hi[i] = p->var[i].hi;
		x0[i] = (lo[i] + hi[i]) / 2;
	}
	if ((st = opt_fly(&c, x0, out0, diag)) != AP_OK)
		return st;
	if (isfinite(out0[p->objective]) && out0[p->objective] != 0)
		c.scale = fabs(out0[p->objective]);
	if ((st = ap_nm_minimize(p->nvars, x0, lo, hi, opt_objective, &c, nmo, &r->nm, diag)) != AP_OK)
		return st;
	r->nm.evaluations++; /* the start's scale */
	memcpy(r->x, r->nm.x, sizeof r->x);
	/* the optimum flown whole, so every output is filled (the search's flights stop at
	 * the apogee: the same h and v to the bit, test_until_apogee_same_bits) */
	c.o.until = o->until;
	if ((st = opt_fly(&c, r->x, r->out, diag)) != AP_OK)
		return st;
	r->objective = r->out[p->objective];
	r->feasible = isfinite(r->objective);
	for (i = 0; i < p->ncons; i++) {
		const struct ap_opt_constraint *k = &p->con[i];
		double g = r->out[k->output], viol = k->greater ? k->value - g : g - k->value;

		if (!(viol <= 1e-6 * con_scale(k)))
			r->feasible = 0;
		r->active[i] = !(viol < -1e-3 * con_scale(k));
	}
	return AP_OK;
}
