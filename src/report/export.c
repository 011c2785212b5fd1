/* export.c: JSON and CSV writers for flights, sweeps and convergence studies. Numbers are
 * formatted by dtoa.c into a buffer and written with fwrite, not printf: a 3-D sweep
 * writes over a million of them. */
#include <config.h>

#include "export.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dtoa.h"

/* The text used to be the first of %.15g, %.16g and %.17g that strtod read back as 'x';
 * dtoa.h says where the shortest digits differ from that (subnormals, a few powers of
 * two) and the tests check that nothing else does. */
void ap_format_double(char *buf, size_t size, double x)
{
	char tmp[AP_DTOA_SIZE];
	size_t n;

	if (size == 0)
		return;
	n = ap_dtoa_format(tmp, x);
	if (n >= size)
		n = size - 1;
	memcpy(buf, tmp, n);
	buf[n] = '\0';
}

/* 'x' at 'p' as JSON (null where not finite); returns the end. */
static char *number_text(char *p, double x)
{
	if (!isfinite(x)) {
		memcpy(p, "null", 4);
		return p + 4;
	}
	return p + ap_dtoa_format(p, x);
}

void ap_json_init(struct ap_json *j, FILE *f)
{
	memset(j, 0, sizeof *j);
	j->f = f;
}

static void put_string(FILE *f, const char *s)
{
	const unsigned char *p;

	fputc('"', f);
	for (p = (const unsigned char *)s; *p; p++) {
		switch (*p) {
		case '"': fputs("\\\"", f); break;
		case '\\': fputs("\\\\", f); break;
		case '\n': fputs("\\n", f); break;
		case '\t': fputs("\\t", f); break;
		case '\r': fputs("\\r", f); break;
		default:
			if (*p < 0x20)
				fprintf(f, "\\u%04x", *p);
			else
				fputc(*p, f);
		}
	}
	fputc('"', f);
}

/* The longest member_prefix: ",\n" and two spaces for each of 31 levels. */
#define PREFIX_MAX (2 + 2 * 31)

/* Separator, newline and indentation before a member, at 'p' (PREFIX_MAX bytes at most),
 * and the member counted; returns the end. */
static char *member_prefix(struct ap_json *j, char *p)
{
	int i;

	if (j->depth > 0) {
		if (j->count[j->depth])
			*p++ = ',';
		*p++ = '\n';
		for (i = 0; i < j->depth; i++, p += 2)
			memcpy(p, "  ", 2);
	}
	j->count[j->depth]++;
	return p;
}

/* Separator, newline and indentation before a member, then its key. */
static void member(struct ap_json *j, const char *key)
{
	char buf[PREFIX_MAX];

	fwrite(buf, 1, (size_t)(member_prefix(j, buf) - buf), j->f);
	if (key) {
		put_string(j->f, key);
		fputs(": ", j->f);
	}
}

static void open_container(struct ap_json *j, const char *key, char c)
{
	member(j, key);
	fputc(c, j->f);
	if (j->depth < 31)
		j->depth++;
	j->count[j->depth] = 0;
}

void ap_json_object(struct ap_json *j, const char *key) { open_container(j, key, '{'); }
void ap_json_array(struct ap_json *j, const char *key) { open_container(j, key, '['); }

void ap_json_end(struct ap_json *j, char close)
{
	int i, had = j->count[j->depth];

	if (j->depth > 0)
		j->depth--;
	if (had) {
		fputc('\n', j->f);
		for (i = 0; i < j->depth; i++)
			fputs("  ", j->f);
	}
	fputc(close, j->f);
	if (j->depth == 0)
		fputc('\n', j->f);
}

void ap_json_number(struct ap_json *j, const char *key, double x)
{
	char buf[AP_DTOA_SIZE];

	member(j, key);
	fwrite(buf, 1, (size_t)(number_text(buf, x) - buf), j->f);
}

void ap_json_uint(struct ap_json *j, const char *key, unsigned long long x)
{
	member(j, key);
	fprintf(j->f, "%llu", x);
}

void ap_json_bool(struct ap_json *j, const char *key, int b)
{
	member(j, key);
	fputs(b ? "true" : "false", j->f);
}

void ap_json_string(struct ap_json *j, const char *key, const char *s)
{
	member(j, key);
	put_string(j->f, s);
}

static void number_array(struct ap_json *j, const char *key, const double *x, size_t n)
{
	size_t i;

	ap_json_array(j, key);
	for (i = 0; i < n; i++)
		ap_json_number(j, NULL, x[i]);
	ap_json_end(j, ']');
}

static void orbit_object(struct ap_json *j, const char *key, const struct ap_orbit_elems *e)
{
	ap_json_object(j, key);
	ap_json_number(j, "sma_m", e->sma_m);
	ap_json_number(j, "eccentricity", e->eccentricity);
	ap_json_number(j, "perigee_alt_m", e->perigee_alt_m);
	ap_json_number(j, "apogee_alt_m", e->apogee_alt_m); /* null for an open orbit too */
	ap_json_number(j, "inclination_deg", e->inclination_deg);
	ap_json_end(j, '}');
}

/* The 3-DOF flight's own members: the launch, the orbits, the impact point. */
static void flight3_members(struct ap_json *j, const struct ap_vehicle *v, const struct ap_flight_opts *o,
                            const struct ap_flight_result *r)
{
	const struct ap_launch *L = &v->launch;
	size_t i;

	ap_json_object(j, "launch");
	ap_json_number(j, "latitude_deg", L->latitude_deg);
	ap_json_number(j, "longitude_deg", L->longitude_deg);
	ap_json_number(j, "altitude_m", L->altitude_m);
	ap_json_number(j, "speed_mps", L->speed_mps);
	ap_json_number(j, "mach", L->mach);
	ap_json_number(j, "flight_path_angle_deg", L->flight_path_angle_deg);
	ap_json_number(j, "heading_deg", L->heading_deg);
	ap_json_number(j, "ignition_delay_s", L->ignition_delay_s);
	ap_json_end(j, '}');
	ap_json_number(j, "orbit_altitude_m", o->orbit_altitude);
	ap_json_number(j, "t_orbit_s", r->t_orbit);
	orbit_object(j, "orbit_reached", &r->orbit_reached);
	ap_json_array(j, "orbit_burnout");
	for (i = 0; i < r->nstages; i++)
		orbit_object(j, NULL, &r->orbit_burnout[i]);
	ap_json_end(j, ']');
	orbit_object(j, "orbit_final", &r->orbit_final);
	number_array(j, "steering_loss_mps", r->steering_loss, r->nstages);
	ap_json_number(j, "impact_latitude_deg", r->impact_latitude_deg);
	ap_json_number(j, "impact_longitude_deg", r->impact_longitude_deg);
	ap_json_number(j, "impact_downrange_m", r->impact_downrange_m);
}

void ap_export_flight_members(struct ap_json *j, const struct ap_vehicle *v,
                              const struct ap_flight_opts *o, const struct ap_flight_result *r)
{
	double mr[AP_MAX_STAGES], impulse[AP_MAX_STAGES], isp[AP_MAX_STAGES];
	size_t i;

	for (i = 0; i < v->nstages; i++) {
		mr[i] = v->stage[i].mr;
		impulse[i] = ap_stage_total_impulse(&v->stage[i]);
		isp[i] = ap_stage_isp(&v->stage[i]);
	}
	ap_json_string(j, "vehicle", v->name);
	number_array(j, "stage_mr", mr, v->nstages);
	number_array(j, "stage_total_impulse_ns", impulse, v->nstages);
	number_array(j, "stage_isp_s", isp, v->nstages);
	ap_json_number(j, "mr_overall", ap_vehicle_mr_overall(v));
	ap_json_number(j, "payload_kg", v->payload);
	ap_json_number(j, "liftoff_mass_kg", ap_vehicle_mass0(v));
	ap_json_string(j, "method", ap_method_name(o->method));
	ap_json_number(j, "dt_s", o->method == AP_METHOD_DOPRI5 ? NAN : o->dt);
	if (o->method == AP_METHOD_DOPRI5) {
		ap_json_number(j, "rtol", o->rtol);
		ap_json_number(j, "atol", o->atol);
	}
	ap_json_number(j, "t_max_s", o->t_max);
	ap_json_bool(j, "drag", o->drag);
	ap_json_string(j, "gravity", ap_gravity_name(o->gravity));
	ap_json_number(j, "apogee_m", r->apogee);
	ap_json_number(j, "t_apogee_s", r->t_apogee);
	ap_json_number(j, "h_max_m", r->h_max);
	ap_json_number(j, "t_h_max_s", r->t_h_max);
	ap_json_number(j, "t_karman_up_s", r->t_karman_up);
	ap_json_number(j, "t_karman_down_s", r->t_karman_down);
	ap_json_number(j, "t_impact_s", r->t_impact);
	ap_json_number(j, "v_impact_mps", r->v_impact);
	ap_json_number(j, "mach_max_ascent", r->mach_max_up);
	ap_json_number(j, "mach_max_descent", r->mach_max_down);
	number_array(j, "stage_dv_mps", r->stage_dv, r->nstages);
	ap_json_array(j, "burnout");
	for (i = 0; i < r->nstages; i++) {
		ap_json_object(j, NULL);
		ap_json_number(j, "t_s", r->burnout[i].t);
		ap_json_number(j, "h_m", r->burnout[i].h);
		ap_json_number(j, "v_mps", r->burnout[i].v);
		ap_json_end(j, '}');
	}
	ap_json_end(j, ']');
	ap_json_array(j, "dv_budget");
	for (i = 0; i < r->nstages; i++) {
		ap_json_object(j, NULL);
		ap_json_number(j, "ideal_mps", r->budget[i].ideal);
		ap_json_number(j, "gravity_loss_mps", r->budget[i].gravity_loss);
		ap_json_number(j, "drag_loss_mps", r->budget[i].drag_loss);
		ap_json_number(j, "pressure_loss_mps", r->budget[i].pressure_loss);
		ap_json_number(j, "achieved_mps", r->budget[i].achieved);
		ap_json_end(j, '}');
	}
	ap_json_end(j, ']');
	ap_json_number(j, "t_mach_max_ascent_s", r->t_mach_max_up);
	ap_json_number(j, "t_mach_max_descent_s", r->t_mach_max_down);
	ap_json_number(j, "h_mach_max_ascent_m", r->h_mach_max_up);
	ap_json_number(j, "h_mach_max_descent_m", r->h_mach_max_down);
	ap_json_number(j, "q_max_ascent_pa", r->q_max_ascent);
	ap_json_number(j, "t_q_max_ascent_s", r->t_q_max_ascent);
	ap_json_number(j, "h_q_max_ascent_m", r->h_q_max_ascent);
	ap_json_number(j, "q_max_descent_pa", r->q_max_descent);
	ap_json_number(j, "t_q_max_descent_s", r->t_q_max_descent);
	ap_json_number(j, "h_q_max_descent_m", r->h_q_max_descent);
	ap_json_number(j, "accel_max_ascent_g0", r->accel_max_ascent_g0);
	ap_json_number(j, "t_accel_max_ascent_s", r->t_accel_max_ascent);
	ap_json_number(j, "h_accel_max_ascent_m", r->h_accel_max_ascent);
	ap_json_number(j, "accel_max_descent_g0", r->accel_max_descent_g0);
	ap_json_number(j, "t_accel_max_descent_s", r->t_accel_max_descent);
	ap_json_number(j, "h_accel_max_descent_m", r->h_accel_max_descent);
	ap_json_string(j, "end", ap_flight_end_name(r->end));
	ap_json_number(j, "t_end_s", r->t_end);
	ap_json_object(j, "final");
	ap_json_number(j, "t_s", r->final.t_s);
	ap_json_number(j, "altitude_m", r->final.altitude_m);
	ap_json_number(j, "speed_mps", r->final.speed_mps);
	ap_json_number(j, "vertical_speed_mps", r->final.vertical_speed_mps);
	ap_json_number(j, "latitude_deg", r->final.latitude_deg);
	ap_json_number(j, "longitude_deg", r->final.longitude_deg);
	ap_json_number(j, "downrange_m", r->final.downrange_m);
	ap_json_end(j, '}');
	if (r->three_dof)
		flight3_members(j, v, o, r);
	ap_json_uint(j, "steps", r->steps);
	ap_json_uint(j, "rejected_steps", r->rejected);
	ap_json_uint(j, "rhs_evals", r->rhs_evals);
}

void ap_export_validity(struct ap_json *j, const struct ap_validity *l)
{
	char text[512];
	size_t i;

	ap_json_array(j, "validity");
	for (i = 0; i < l->n; i++) {
		const struct ap_validity_span *s = &l->span[i];

		ap_json_object(j, NULL);
		ap_json_string(j, "kind", ap_validity_kind_name(s->kind));
		ap_json_number(j, "t_start_s", s->t_start);
		ap_json_number(j, "t_end_s", s->t_end);
		ap_json_number(j, "h_min_m", s->h_min);
		ap_json_number(j, "h_max_m", s->h_max);
		ap_json_string(j, "text", ap_validity_span_text(s, text, sizeof text));
		ap_json_end(j, '}');
	}
	ap_json_end(j, ']');
	if (l->dropped)
		ap_json_uint(j, "validity_dropped", l->dropped);
}

void ap_errbar_rerun_text(const struct ap_errbar *e, char *buf, size_t size)
{
	if (e->rerun_opts.method == AP_METHOD_DOPRI5)
		snprintf(buf, size, "rtol %g, atol %g", e->rerun_opts.rtol, e->rerun_opts.atol);
	else
		snprintf(buf, size, "dt %g s", e->rerun_opts.dt);
}

void ap_export_errbar(struct ap_json *j, const struct ap_errbar *e)
{
	char b[160];
	size_t k;

	if (!e->done) {
		ap_json_number(j, "numerical_error", NAN);
		return;
	}
	ap_json_object(j, "numerical_error");
	ap_json_string(j, "method", ap_method_name(e->method));
	ap_errbar_rerun_text(e, b, sizeof b);
	ap_json_string(j, "rerun", b);
	if (e->method == AP_METHOD_DOPRI5)
		snprintf(b, sizeof b, "value minus a better value: (x(rtol) - x(rtol/%g)) x %.6g",
		         e->opts.rtol / e->rerun_opts.rtol, e->factor);
	else
		snprintf(b, sizeof b, "value minus a better value: Richardson, (x(dt) - x(dt/2)) x 2^p/(2^p - 1) = %.6g, "
		         "p = %d", e->factor, e->order);
	ap_json_string(j, "estimate", b);
	for (k = 0; k < AP_EB_NKEYS; k++)
		if (k < AP_EB_PERIGEE_FINAL || e->rerun.three_dof)
			ap_json_number(j, ap_errbar_key_name((enum ap_errbar_key)k), e->err[k]);
	number_array(j, "stage_dv_mps", e->stage_dv, e->nstages);
	ap_json_object(j, "step_rounding");
	for (k = 0; k < AP_EB_NKEYS; k++)
		if (e->step_rounding[k] > 0)
			ap_json_number(j, ap_errbar_key_name((enum ap_errbar_key)k), e->step_rounding[k]);
	ap_json_end(j, '}');
	ap_json_end(j, '}');
}

void ap_export_flight_json(FILE *f, const struct ap_vehicle *v, const struct ap_flight_opts *o,
                           const struct ap_flight_result *r, const struct ap_validity *l,
                           const struct ap_errbar *e)
{
	struct ap_json j;

	ap_json_init(&j, f);
	ap_json_object(&j, NULL);
	ap_export_flight_members(&j, v, o, r);
	if (l)
		ap_export_validity(&j, l);
	if (e)
		ap_export_errbar(&j, e);
	ap_json_end(&j, '}');
}

/* The buffer versions of member, open_container and ap_json_end, for the sweep's points:
 * the same bytes and counts. 'key' is written as it is, so it must need no escapes. */
static char *plain_key(char *p, const char *key)
{
	size_t n = strlen(key);

	*p++ = '"';
	memcpy(p, key, n);
	p += n;
	memcpy(p, "\": ", 3);
	return p + 3;
}

static char *open_text(struct ap_json *j, char *p, const char *key, char c)
{
	p = member_prefix(j, p);
	if (key)
		p = plain_key(p, key);
	*p++ = c;
	if (j->depth < 31)
		j->depth++;
	j->count[j->depth] = 0;
	return p;
}

static char *number_member_text(struct ap_json *j, char *p, const char *key, double x)
{
	p = member_prefix(j, p);
	if (key)
		p = plain_key(p, key);
	return number_text(p, x);
}

static char *end_text(struct ap_json *j, char *p, char close)
{
	int i, had = j->count[j->depth];

	if (j->depth > 0)
		j->depth--;
	if (had) {
		*p++ = '\n';
		for (i = 0; i < j->depth; i++, p += 2)
			memcpy(p, "  ", 2);
	}
	*p++ = close;
	if (j->depth == 0)
		*p++ = '\n';
	return p;
}

/* One flight of a sweep: the object is built in a buffer and written with one fwrite.
 * A line is at most PREFIX_MAX + 16 (the longest key) + AP_DTOA_SIZE bytes, and there
 * are nstages + 7 of them. */
void ap_export_sweep_point_json(struct ap_json *j, const struct ap_sweep_point *p, size_t nstages)
{
	char buf[(AP_MAX_STAGES + 7) * (PREFIX_MAX + 16 + AP_DTOA_SIZE)], *q = buf;
	size_t k;

	if (nstages > AP_MAX_STAGES)
		nstages = AP_MAX_STAGES;
	q = open_text(j, q, NULL, '{');
	q = open_text(j, q, "stage_mr", '[');
	for (k = 0; k < nstages; k++)
		q = number_member_text(j, q, NULL, p->mr[k]);
	q = end_text(j, q, ']');
	q = number_member_text(j, q, "mr_overall", p->mr_overall);
	q = number_member_text(j, q, "apogee_m", p->apogee);
	q = number_member_text(j, q, "t_apogee_s", p->t_apogee);
	q = end_text(j, q, '}');
	fwrite(buf, 1, (size_t)(q - buf), j->f);
}

void ap_export_sweep_json_tail(struct ap_json *j, const struct ap_sweep *s, const struct ap_flight_opts *o)
{
	ap_json_end(j, ']');
	ap_json_object(j, "best");
	ap_export_flight_members(j, &s->best_vehicle, o, &s->best_result);
	ap_json_end(j, '}');
	ap_json_number(j, "apogee_min_m", s->worst_point.apogee);
	ap_json_number(j, "apogee_max_m", s->best_point.apogee);
	ap_json_end(j, '}');
}

void ap_export_converge_points(struct ap_json *j, const char *key, const struct ap_converge_point *p, size_t n)
{
	size_t i;

	ap_json_array(j, key);
	for (i = 0; i < n; i++) {
		ap_json_object(j, NULL);
		if (isnan(p[i].rtol))
			ap_json_number(j, "dt_s", p[i].dt);
		else
			ap_json_number(j, "rtol", p[i].rtol);
		ap_json_number(j, "apogee_m", p[i].apogee);
		ap_json_number(j, "t_apogee_s", p[i].t_apogee);
		ap_json_uint(j, "steps", p[i].steps);
		ap_json_uint(j, "rhs_evals", p[i].rhs_evals);
		ap_json_end(j, '}');
	}
	ap_json_end(j, ']');
}

void ap_export_converge_json(FILE *f, const struct ap_converge_point *p, size_t n)
{
	struct ap_json j;

	ap_json_init(&j, f);
	ap_json_object(&j, NULL);
	ap_export_converge_points(&j, "points", p, n);
	ap_json_end(&j, '}');
}

/* 'x' (nothing where not finite) and 'sep' at 'p' (AP_DTOA_SIZE + 1 bytes at most);
 * returns the end. */
static char *csv_number_text(char *p, double x, char sep)
{
	if (isfinite(x))
		p += ap_dtoa_format(p, x);
	*p++ = sep;
	return p;
}

static void csv_number(FILE *f, double x, char sep)
{
	char buf[AP_DTOA_SIZE + 1];

	fwrite(buf, 1, (size_t)(csv_number_text(buf, x, sep) - buf), f);
}

void ap_export_trace_csv(FILE *f, const struct ap_trace *t)
{
	size_t i;

	/* the columns of the paper's quantities first, as before the forces were added, so a
	 * reader by position keeps working */
	fputs("time (s),altitude (m),velocity (m/s),acceleration (g0),mach (1),mass (kg),stage (1),thrust (N),drag (N),"
	      "dynamic pressure (Pa),density (kg/m^3),cd (1)", f);
	/* a 3-DOF flight's columns after them ('velocity' is then the vertical speed) */
	fputs(t->three_dof ? ",speed (m/s),inertial speed (m/s),latitude (deg),longitude (deg),downrange (m),"
	                     "flight path angle (deg),heading (deg)\n" : "\n", f);
	for (i = 0; i < t->n; i++) {
		const struct ap_trace_point *p = &t->p[i];

		csv_number(f, p->t, ',');
		csv_number(f, p->h, ',');
		csv_number(f, p->v, ',');
		csv_number(f, p->a_g0, ',');
		csv_number(f, p->mach, ',');
		csv_number(f, p->m, ',');
		fprintf(f, "%d,", p->stage);
		csv_number(f, p->thrust, ',');
		csv_number(f, p->drag, ',');
		csv_number(f, p->q, ',');
		csv_number(f, p->rho, ',');
		csv_number(f, p->cd, t->three_dof ? ',' : '\n');
		if (t->three_dof) {
			csv_number(f, p->speed, ',');
			csv_number(f, p->v_inertial, ',');
			csv_number(f, p->latitude_deg, ',');
			csv_number(f, p->longitude_deg, ',');
			csv_number(f, p->downrange, ',');
			csv_number(f, p->flight_path_angle_deg, ',');
			csv_number(f, p->heading_deg, '\n');
		}
	}
}

void ap_export_sweep_csv_header(FILE *f, size_t nstages)
{
	size_t k;

	for (k = 0; k < nstages; k++)
		fprintf(f, "stage %zu mass fraction (1),", k + 1);
	fputs("overall mass fraction (1),apogee (m),apogee time (s)\n", f);
}

/* One row in a buffer, one fwrite. */
void ap_export_sweep_csv_row(FILE *f, const struct ap_sweep_point *p, size_t nstages)
{
	char buf[(AP_MAX_STAGES + 3) * (AP_DTOA_SIZE + 1)], *q = buf;
	size_t k;

	if (nstages > AP_MAX_STAGES)
		nstages = AP_MAX_STAGES;
	for (k = 0; k < nstages; k++)
		q = csv_number_text(q, p->mr[k], ',');
	q = csv_number_text(q, p->mr_overall, ',');
	q = csv_number_text(q, p->apogee, ',');
	q = csv_number_text(q, p->t_apogee, '\n');
	fwrite(buf, 1, (size_t)(q - buf), f);
}

void ap_export_sweep_csv(FILE *f, const struct ap_sweep *s, size_t nstages)
{
	size_t i;

	ap_export_sweep_csv_header(f, nstages);
	for (i = 0; s->point && i < s->n; i++)
		ap_export_sweep_csv_row(f, &s->point[i], nstages);
}

void ap_export_converge_csv(FILE *f, const struct ap_converge_point *p, size_t n)
{
	size_t i;

	fputs(n && !isnan(p[0].rtol) ? "relative tolerance (1)" : "time step (s)", f);
	fputs(",apogee (m),apogee time (s),steps (1),rhs evaluations (1)\n", f);
	for (i = 0; i < n; i++) {
		csv_number(f, isnan(p[i].rtol) ? p[i].dt : p[i].rtol, ',');
		csv_number(f, p[i].apogee, ',');
		csv_number(f, p[i].t_apogee, ',');
		fprintf(f, "%llu,%llu\n", p[i].steps, p[i].rhs_evals);
	}
}

/* The JSON keys and CSV columns of the number densities, in species order (atmos.h). */
static const char *const species_key[AP_US1976_NSPECIES] = { "n_n2_m3", "n_o_m3", "n_o2_m3",
                                                              "n_ar_m3", "n_he_m3", "n_h_m3" };
static const char *const species_col[AP_US1976_NSPECIES] = { "N2", "O", "O2", "Ar", "He", "H" };

void ap_export_atmosphere_json(FILE *f, const struct ap_atmos_point *p, size_t n)
{
	struct ap_json j;
	size_t i;
	int s;

	ap_json_init(&j, f);
	ap_json_object(&j, NULL);
	ap_json_array(&j, "points");
	for (i = 0; i < n; i++) {
		ap_json_object(&j, NULL);
		ap_json_number(&j, "altitude_m", p[i].z);
		ap_json_number(&j, "temperature_k", p[i].temp);
		ap_json_number(&j, "pressure_pa", p[i].p);
		ap_json_number(&j, "density_kg_m3", p[i].rho);
		ap_json_number(&j, "speed_of_sound_mps", p[i].sound);
		if (!isnan(p[i].n[0]))
			for (s = 0; s < AP_US1976_NSPECIES; s++)
				ap_json_number(&j, species_key[s], p[i].n[s]);
		ap_json_end(&j, '}');
	}
	ap_json_end(&j, ']');
	ap_json_end(&j, '}');
}

void ap_export_atmosphere_csv(FILE *f, const struct ap_atmos_point *p, size_t n)
{
	size_t i;
	int s;

	fputs("altitude (m),temperature (K),pressure (Pa),density (kg/m^3),speed of sound (m/s)", f);
	for (s = 0; s < AP_US1976_NSPECIES; s++)
		fprintf(f, ",n %s (m^-3)", species_col[s]);
	fputc('\n', f);
	for (i = 0; i < n; i++) {
		csv_number(f, p[i].z, ',');
		csv_number(f, p[i].temp, ',');
		csv_number(f, p[i].p, ',');
		csv_number(f, p[i].rho, ',');
		csv_number(f, p[i].sound, ',');
		for (s = 0; s < AP_US1976_NSPECIES; s++) /* empty where NAN */
			csv_number(f, p[i].n[s], s + 1 < AP_US1976_NSPECIES ? ',' : '\n');
	}
}
