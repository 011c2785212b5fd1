/* dispersion.c: Monte Carlo dispersions (see dispersion.h): the definition, the samples'
 * inputs, the threaded run in index order and the summary's statistics. */
#include <config.h>

#include "dispersion.h"
#include "inifile.h"
#include "study.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *const output_names[AP_DISP_NOUT] = {
	"apogee_m", "t_apogee_s", "q_max_ascent_pa", "accel_max_ascent_g0", "t_impact_s",
	"impact_downrange_m", "impact_latitude_deg", "impact_longitude_deg", "perigee_alt_m"
};

const char *ap_disp_output_name(size_t k)
{
	return k < AP_DISP_NOUT ? output_names[k] : "?";
}

int ap_disp_output_parse(const char *name)
{
	int k;

	for (k = 0; k < AP_DISP_NOUT; k++)
		if (strcmp(name, output_names[k]) == 0)
			return k;
	return -1;
}

const char *ap_dist_kind_name(enum ap_dist_kind k)
{
	switch (k) {
	case AP_DIST_NORMAL: return "normal";
	case AP_DIST_TRUNCNORMAL: return "truncnormal";
	case AP_DIST_UNIFORM: return "uniform";
	case AP_DIST_TRIANGULAR: return "triangular";
	}
	return "?";
}

const char *ap_disp_op_name(enum ap_disp_op op)
{
	static const char *const names[] = { ">=", ">", "<=", "<" };

	return names[op];
}

/* --- the definition ------------------------------------------------------------------- */

#define OUTPUTS_VALID "apogee_m, t_apogee_s, q_max_ascent_pa, accel_max_ascent_g0, t_impact_s, " \
	"impact_downrange_m, impact_latitude_deg, impact_longitude_deg or perigee_alt_m"

enum ap_status ap_disp_threshold_parse(struct ap_disp_threshold *t, const char *name, const char *value,
                                      struct ap_diag *diag)
{
	static const char *const ops[] = { ">=", ">", "<=", "<" };
	char out[64], op[8], num[64], extra[2], key[64];
	int k;

	snprintf(key, sizeof key, "threshold.%.40s", name);
	if (strlen(name) >= sizeof t->name || !name[0] || strpbrk(name, "\"\\ "))
		return ap_diag_set(diag, AP_EDATA, "'%s': write threshold.NAME with a NAME of 1 to %zu characters, no "
		                   "quotes, backslashes or blanks", key, sizeof t->name - 1);
	snprintf(t->name, sizeof t->name, "%s", name);
	if (sscanf(value, "%63s %7s %63s %1s", out, op, num, extra) != 3)
		return ap_diag_set(diag, AP_EDATA, "%s = '%s': expected OUTPUT OP VALUE, e.g. apogee_m >= 1.1e6", key, value);
	if ((t->output = ap_disp_output_parse(out)) < 0)
		return ap_diag_set(diag, AP_EDATA, "%s: unknown output '%s' (expected %s)", key, out, OUTPUTS_VALID);
	for (k = 0; k < 4; k++)
		if (strcmp(op, ops[k]) == 0)
			break;
	if (k == 4)
		return ap_diag_set(diag, AP_EDATA, "%s: '%s' is not a comparison (expected >=, >, <= or <)", key, op);
	t->op = (enum ap_disp_op)k;
	if (ap_parse_double(num, &t->value) != 0)
		return ap_diag_set(diag, AP_EDATA, "%s: '%s' is not a finite number", key, num);
	return AP_OK;
}

/* A whole number written in decimal digits only, at most 'max'. */
static int parse_whole(const char *text, unsigned long long max, unsigned long long *out)
{
	const char *p = text;
	char *end;

	while (isspace((unsigned char)*p))
		p++;
	if (!isdigit((unsigned char)*p))
		return -1;
	errno = 0;
	*out = strtoull(p, &end, 10);
	while (isspace((unsigned char)*end))
		end++;
	return errno == ERANGE || *end || *out > max ? -1 : 0;
}

/* stop = PNN OUTPUT WIDTH */
static enum ap_status stop_key(struct ap_disp_def *d, const char *value, int line, struct ap_diag *diag)
{
	static const char *const pn[AP_STATS_NP] = { "P1", "P5", "P50", "P95", "P99" };
	char p[16], out[64], w[64], extra[8];
	size_t k;

	if (sscanf(value, "%15s %63s %63s %7s", p, out, w, extra) == 3) {
		for (k = 0; k < AP_STATS_NP && strcmp(p, pn[k]) != 0; k++)
			;
		if (k < AP_STATS_NP && ap_disp_output_parse(out) >= 0 && ap_parse_double(w, &d->stop_width) == 0 &&
		    d->stop_width > 0 && isfinite(d->stop_width)) {
			d->have_stop = 1, d->stop_line = line, d->stop_p = k, d->stop_output = ap_disp_output_parse(out);
			snprintf(d->stop_text, sizeof d->stop_text, "%s %s %s", pn[k], out, w);
			return AP_OK;
		}
	}
	return ap_diag_set(diag, AP_EDATA, "stop: '%s' is not PERCENTILE OUTPUT WIDTH (PERCENTILE one of P1, P5, P50, "
	                   "P95, P99; OUTPUT e.g. apogee_m; WIDTH a positive number in its units)", value);
}

static enum ap_status dispersion_key(struct ap_disp_def *d, const char *key, const char *value, int line,
                                     struct ap_diag *diag)
{
	unsigned long long n;
	struct ap_disp_input *in;
	struct ap_diag dd;

	if (strcmp(key, "samples") == 0) {
		if (parse_whole(value, AP_DISP_MAX_SAMPLES, &n) != 0 || n == 0)
			return ap_diag_set(diag, AP_EDATA, "samples: '%s' is not a whole number from 1 to %.0e", value,
			                   (double)AP_DISP_MAX_SAMPLES);
		d->samples = (size_t)n;
		return AP_OK;
	}
	if (strcmp(key, "seed") == 0) {
		if (parse_whole(value, UINT64_MAX, &n) != 0)
			return ap_diag_set(diag, AP_EDATA, "seed: '%s' is not a whole number from 0 to 18446744073709551615",
			                   value);
		d->seed = (uint64_t)n;
		d->have_seed = 1;
		return AP_OK;
	}
	if (strncmp(key, "threshold.", 10) == 0) {
		if (d->nthresholds == AP_DISP_MAX_THRESHOLDS)
			return ap_diag_set(diag, AP_EDATA, "%s: more than %d thresholds", key, AP_DISP_MAX_THRESHOLDS);
		d->threshold[d->nthresholds].line = line;
		if (ap_disp_threshold_parse(&d->threshold[d->nthresholds], key + 10, value, diag) != AP_OK)
			return AP_EDATA;
		d->nthresholds++;
		return AP_OK;
	}
	if (strcmp(key, "stop") == 0)
		return stop_key(d, value, line, diag);
	if (d->ninputs == AP_DISP_MAX_INPUTS)
		return ap_diag_set(diag, AP_EDATA, "%s: more than %d uncertain inputs", key, AP_DISP_MAX_INPUTS);
	in = &d->input[d->ninputs];
	memset(in, 0, sizeof *in);
	if (strlen(key) >= sizeof in->name)
		return ap_diag_set(diag, AP_EDATA, "input name '%.40s...' is too long", key);
	if (strlen(value) >= sizeof in->dist_text)
		return ap_diag_set(diag, AP_EDATA, "%s: the distribution '%.40s...' is too long", key, value);
	if (ap_dist_parse(&in->dist, value, &dd) != AP_OK)
		return ap_diag_set(diag, AP_EDATA, "%s: %s", key, dd.msg);
	snprintf(in->name, sizeof in->name, "%s", key);
	snprintf(in->dist_text, sizeof in->dist_text, "%s", value);
	in->line = line;
	in->hash = ap_rng_name_hash(key);
	d->ninputs++;
	return AP_OK;
}

static enum ap_status positive(const char *key, const char *value, double *out, struct ap_diag *diag)
{
	if (ap_parse_double(value, out) != 0 || !(*out > 0))
		return ap_diag_set(diag, AP_EDATA, "%s: '%s' is not a positive number", key, value);
	return AP_OK;
}

static enum ap_status report_key(struct ap_disp_def *d, const char *key, const char *value, struct ap_diag *diag)
{
	if (strcmp(key, "vehicle") == 0) {
		if (!value[0])
			return ap_diag_set(diag, AP_EDATA, "vehicle: no vehicle named");
		snprintf(d->vehicle, sizeof d->vehicle, "%s", value);
		return AP_OK;
	}
	if (strcmp(key, "payload_kg") == 0)
		return positive(key, value, &d->payload, diag);
	if (strcmp(key, "method") == 0) {
		if (ap_method_parse(value, &d->opts.method) != 0)
			return ap_diag_set(diag, AP_EDATA, "method: '%s' is not a method (expected euler, rk4 or dopri5)", value);
		d->method_given = 1;
		return AP_OK;
	}
	if (strcmp(key, "dt_s") == 0)
		return d->dt_given = 1, positive(key, value, &d->opts.dt, diag);
	if (strcmp(key, "rtol") == 0) {
		if (positive(key, value, &d->opts.rtol, diag) != AP_OK || d->opts.rtol >= 1 ||
		    d->opts.rtol < AP_FLIGHT_RTOL_MIN)
			return ap_diag_set(diag, AP_EDATA, "rtol: '%s' is not a tolerance from %g to below 1", value,
			                   AP_FLIGHT_RTOL_MIN);
		return d->rtol_given = 1, AP_OK;
	}
	if (strcmp(key, "atol") == 0)
		return d->atol_given = 1, positive(key, value, &d->opts.atol, diag);
	return ap_diag_set(diag, AP_EDATA, "unknown key '%s' in [report] (expected vehicle, payload_kg, method, dt_s, "
	                   "rtol or atol)", key);
}

static enum ap_status def_handler(void *user, const char *section, const char *key, const char *value, int line,
                                  struct ap_diag *diag)
{
	struct ap_disp_def *d = user;

	if (strcmp(section, "dispersion") == 0)
		return dispersion_key(d, key, value, line, diag);
	if (strcmp(section, "report") == 0)
		return report_key(d, key, value, diag);
	return ap_diag_set(diag, AP_EDATA, "unknown section [%s] (expected [dispersion] and, optionally, [report])",
	                   section);
}

void ap_disp_def_init(struct ap_disp_def *d, const char *path)
{
	memset(d, 0, sizeof *d);
	snprintf(d->path, sizeof d->path, "%s", path);
	d->payload = NAN;
	ap_flight_opts_default(&d->opts);
	d->opts.method = AP_METHOD_DOPRI5;
}

enum ap_status ap_disp_def_key(struct ap_disp_def *d, const char *key, const char *value, int line,
                               struct ap_diag *diag)
{
	return dispersion_key(d, key, value, line, diag);
}

enum ap_status ap_disp_def_finish(struct ap_disp_def *d, struct ap_diag *diag)
{
	if (d->samples == 0)
		return ap_diag_set_at(diag, AP_EDATA, d->path, 0,
		                      "no 'samples = N' in a [dispersion] section (N from 1 to %.0e)",
		                      (double)AP_DISP_MAX_SAMPLES);
	if (!d->have_seed)
		return ap_diag_set_at(diag, AP_EDATA, d->path, 0,
		                      "no 'seed = S' in a [dispersion] section (S a whole number from 0 to 2^64 - 1)");
	return AP_OK;
}

enum ap_status ap_disp_def_load(struct ap_disp_def *d, const char *path, struct ap_diag *diag)
{
	enum ap_status st;

	ap_disp_def_init(d, path);
	if ((st = ap_ini_parse(path, def_handler, d, diag)) != AP_OK)
		return st;
	return ap_disp_def_finish(d, diag);
}

int ap_disp_input_suspect(const struct ap_disp_input *in, char *buf, size_t size)
{
	const double lo = ap_dist_quantile(&in->dist, 0);

	if (!(lo >= 0.5) || !ap_input_name_is_scale(in->name))
		return 0;
	snprintf(buf, size,
	         "%s = %s draws factors %.4g to %.4g: a _scale's arguments are deviations from 1 (x 0.9 to 1.1 is "
	         "'uniform -0.1 0.1')",
	         in->name, in->dist_text, 1 + lo, 1 + ap_dist_quantile(&in->dist, 1));
	return 1;
}

enum ap_status ap_disp_bind(struct ap_disp_def *d, const struct ap_vehicle *v, const struct ap_flight_opts *o,
                            struct ap_diag *diag)
{
	struct ap_diag dd;
	size_t i;
	int three = ap_vehicle_is_3dof(v) || v->body || v->nstages == 0;

	for (i = 0; i < d->ninputs; i++) {
		struct ap_disp_input *in = &d->input[i];

		if (ap_input_parse(&in->in, in->name, v, &dd) != AP_OK)
			return ap_diag_set_at(diag, AP_EDATA, d->path, in->line, "%s", dd.msg);
		in->scale = ap_input_is_scale(&in->in);
		in->nominal = ap_input_nominal(&in->in, v, o);
		if (in->in.kind == AP_IN_LAUNCH)
			three = 1;
	}
	d->nout = three ? AP_DISP_NOUT : AP_DISP_NOUT_1D;
	for (i = 0; i < d->nthresholds; i++)
		if ((size_t)d->threshold[i].output >= d->nout)
			return ap_diag_set_at(diag, AP_EDATA, d->path, d->threshold[i].line,
			                      "threshold.%s: %s is an output of a 3-DOF flight only (this one is vertical)",
			                      d->threshold[i].name, ap_disp_output_name((size_t)d->threshold[i].output));
	if (d->have_stop && (size_t)d->stop_output >= d->nout)
		return ap_diag_set_at(diag, AP_EDATA, d->path, d->stop_line,
		                      "stop: %s is an output of a 3-DOF flight only (this one is vertical)",
		                      ap_disp_output_name((size_t)d->stop_output));
	return AP_OK;
}

/* --- the digest --------------------------------------------------------------------- */

static uint64_t fnv_add(uint64_t h, const char *s)
{
	for (; *s; s++) {
		h ^= (unsigned char)*s;
		h *= 0x100000001b3ULL;
	}
	return h;
}

static uint64_t fnv_addf(uint64_t h, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static uint64_t fnv_addf(uint64_t h, const char *fmt, ...)
{
	char buf[512];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	return fnv_add(h, buf);
}

uint64_t ap_disp_def_hash(const struct ap_disp_def *d, const struct ap_vehicle *v, const struct ap_flight_opts *o)
{
	uint64_t h = 0xcbf29ce484222325ULL;
	size_t i;

	h = fnv_addf(h, "samples %zu seed %llu nout %zu;", d->samples, (unsigned long long)d->seed, d->nout);
	for (i = 0; i < d->ninputs; i++) {
		const struct ap_disp_input *in = &d->input[i];

		h = fnv_addf(h, "in %s %d %a %a %a %a %a;", in->name, (int)in->dist.kind, in->dist.sd, in->dist.lo,
		             in->dist.hi, in->dist.mode, in->nominal);
	}
	for (i = 0; i < d->nthresholds; i++)
		h = fnv_addf(h, "thr %s %d %d %a;", d->threshold[i].name, d->threshold[i].output, (int)d->threshold[i].op,
		             d->threshold[i].value);
	if (d->have_stop)
		h = fnv_addf(h, "stop %zu %d %a;", d->stop_p, d->stop_output, d->stop_width);
	h = fnv_addf(h, "veh %s %zu %a %a;", v->name, v->nstages, v->payload, v->ref_area);
	for (i = 0; i < v->nstages; i++)
		h = fnv_addf(h, "st %a %a %a %a;", v->stage[i].m0, v->stage[i].mf, v->stage[i].motor.thrust,
		             v->stage[i].motor.burn_time);
	h = fnv_addf(h, "opts %d %a %a %a %a %d %d %llu %a %a;", (int)o->method, o->dt, o->rtol, o->atol, o->t_max,
	             o->drag, (int)o->gravity, o->max_steps, o->drag_scale, o->orbit_altitude);
	return h;
}

/* --- the samples -------------------------------------------------------------------- */

void ap_disp_sample_values(const struct ap_disp_def *d, uint64_t i, double *values)
{
	size_t k;

	for (k = 0; k < d->ninputs; k++) {
		const struct ap_disp_input *in = &d->input[k];
		double x = ap_dist_draw(&in->dist, d->seed, i, in->hash);

		values[k] = (in->scale ? 1 : in->nominal) + x;
	}
}

static void fill_outputs(const struct ap_flight_result *r, double *out)
{
	out[AP_DISP_APOGEE] = r->apogee;
	out[AP_DISP_T_APOGEE] = r->t_apogee;
	out[AP_DISP_Q_MAX] = r->q_max_ascent;
	out[AP_DISP_ACCEL_MAX] = r->accel_max_ascent_g0;
	out[AP_DISP_T_IMPACT] = r->t_impact;
	out[AP_DISP_DOWNRANGE] = r->impact_downrange_m;
	out[AP_DISP_LATITUDE] = r->impact_latitude_deg;
	out[AP_DISP_LONGITUDE] = r->impact_longitude_deg;
	out[AP_DISP_PERIGEE] = r->orbit_final.perigee_alt_m;
}

enum ap_status ap_disp_fly(const struct ap_disp_def *d, const struct ap_vehicle *v, const struct ap_atmos *atm,
                           const struct ap_aero *aero, const struct ap_flight_opts *o, uint64_t i,
                           struct ap_disp_sample *s)
{
	struct ap_vehicle vv = *v; /* borrows the curves, changes only numbers */
	struct ap_flight_opts oo = *o;
	struct ap_flight_result r;
	struct ap_diag dd;
	enum ap_status st;
	size_t k;

	s->index = i;
	s->failed = 0;
	s->reason[0] = s->error[0] = '\0';
	for (k = 0; k < AP_DISP_NOUT; k++)
		s->out[k] = NAN;
	ap_disp_sample_values(d, i, s->value);
	for (k = 0; k < d->ninputs; k++)
		if (ap_input_apply(&d->input[k].in, s->value[k], &vv, &oo, &dd) != AP_OK) {
			s->failed = 1;
			snprintf(s->reason, sizeof s->reason, "input out of range: %s", d->input[k].name);
			snprintf(s->error, sizeof s->error, "%s", dd.msg);
			return AP_OK;
		}
	st = ap_flight_run(&vv, atm, aero, &oo, &r, NULL, &dd);
	if (st == AP_ECANCEL)
		return AP_ECANCEL;
	if (st != AP_OK) {
		s->failed = 1;
		snprintf(s->reason, sizeof s->reason, "flight: %s", ap_strerror(st));
		snprintf(s->error, sizeof s->error, "%s", dd.msg);
		return AP_OK;
	}
	fill_outputs(&r, s->out);
	for (k = d->nout; k < AP_DISP_NOUT; k++)
		s->out[k] = NAN;
	return AP_OK;
}

/* --- the threaded run, in index order ----------------------------------------------- */

/* Samples finished out of order wait in a ring of this many slots (about 1.2 kB each)
 * until every sample before them is done; no sample starts further ahead than that. */
#define WINDOW 1024

struct disp_job {
	const struct ap_disp_def *d;
	const struct ap_vehicle *v;
	const struct ap_atmos *atm;
	const struct ap_aero *aero;
	const struct ap_flight_opts *o;
	uint64_t first, stride;
	size_t total;
	ap_disp_sample_fn fn;
	void *fn_user;
	atomic_size_t next, done;
	atomic_int failed;
	enum ap_status status;
	struct ap_diag diag;
	pthread_mutex_t lock;
	pthread_cond_t moved;
	struct ap_disp_sample ring[WINDOW];
	unsigned char ready[WINDOW];
	size_t emitted;
};

static void job_fail_locked(struct disp_job *j, enum ap_status st, const char *msg)
{
	if (!atomic_load(&j->failed)) {
		j->status = st;
		snprintf(j->diag.msg, sizeof j->diag.msg, "%s", msg);
	}
	atomic_store(&j->failed, 1);
	pthread_cond_broadcast(&j->moved);
}

static void job_fail(struct disp_job *j, enum ap_status st, const char *msg)
{
	pthread_mutex_lock(&j->lock);
	job_fail_locked(j, st, msg);
	pthread_mutex_unlock(&j->lock);
}

/* Put finished sample 'n' (the n-th of the job) in the window; hand on all now in order. */
static void finish_sample(struct disp_job *j, size_t n, const struct ap_disp_sample *s)
{
	pthread_mutex_lock(&j->lock);
	j->ring[n % WINDOW] = *s;
	j->ready[n % WINDOW] = 1;
	while (j->emitted < j->total && j->ready[j->emitted % WINDOW] && !atomic_load(&j->failed)) {
		size_t k = j->emitted % WINDOW;

		j->ready[k] = 0;
		int rc = j->fn ? j->fn(j->fn_user, &j->ring[k]) : 0;

		if (rc < 0) {
			job_fail_locked(j, AP_EIO, "writing a sample failed");
			break;
		}
		j->emitted++;
		if (rc > 0) { /* stopped: the workers end as on a failure, the status stays AP_OK */
			job_fail_locked(j, AP_OK, "stopped");
			break;
		}
	}
	pthread_cond_broadcast(&j->moved);
	pthread_mutex_unlock(&j->lock);
}

static int wait_window(struct disp_job *j, size_t n)
{
	int ok;

	pthread_mutex_lock(&j->lock);
	while (n >= j->emitted + WINDOW && !atomic_load(&j->failed))
		pthread_cond_wait(&j->moved, &j->lock);
	ok = !atomic_load(&j->failed);
	pthread_mutex_unlock(&j->lock);
	return ok ? 0 : -1;
}

struct disp_thread {
	struct disp_job *j;
	void (*progress)(void *user, size_t done, size_t total);
	void *progress_user;
};

static void disp_work(struct disp_thread *t)
{
	struct disp_job *j = t->j;
	struct ap_disp_sample s;
	char msg[128];
	size_t n;

	while (!atomic_load(&j->failed) && (n = atomic_fetch_add(&j->next, 1)) < j->total) {
		if (wait_window(j, n) != 0)
			return;
		if ((j->o->cancel && *j->o->cancel) ||
		    ap_disp_fly(j->d, j->v, j->atm, j->aero, j->o, j->first + (uint64_t)n * j->stride, &s) == AP_ECANCEL) {
			snprintf(msg, sizeof msg, "cancelled after %zu of %zu samples", atomic_load(&j->done), j->total);
			job_fail(j, AP_ECANCEL, msg);
			return;
		}
		finish_sample(j, n, &s);
		atomic_fetch_add(&j->done, 1);
		if (t->progress)
			t->progress(t->progress_user, atomic_load(&j->done), j->total);
	}
}

static void *disp_thread_main(void *arg)
{
	disp_work(arg);
	return NULL;
}

enum ap_status ap_disp_run(const struct ap_disp_def *d, const struct ap_vehicle *v, const struct ap_atmos *atm,
                           const struct ap_aero *aero, const struct ap_flight_opts *o, uint64_t first,
                           uint64_t stride, size_t count, unsigned threads, ap_disp_sample_fn fn, void *fn_user,
                           void (*progress)(void *user, size_t done, size_t total), void *progress_user,
                           struct ap_diag *diag)
{
	struct disp_thread worker = { NULL, NULL, NULL }, caller;
	struct disp_job *j;
	pthread_t *tid = NULL;
	enum ap_status st;
	unsigned i, started = 0;

	if ((st = ap_flight_opts_check(o, diag)) != AP_OK)
		return st;
	if (count == 0)
		return AP_OK;
	if (!(j = calloc(1, sizeof *j)))
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for a dispersion");
	j->d = d, j->v = v, j->atm = atm, j->aero = aero, j->o = o;
	j->first = first, j->stride = stride ? stride : 1, j->total = count, j->fn = fn, j->fn_user = fn_user;
	pthread_mutex_init(&j->lock, NULL);
	pthread_cond_init(&j->moved, NULL);
	atomic_init(&j->next, 0);
	atomic_init(&j->done, 0);
	atomic_init(&j->failed, 0);
	if (threads > AP_SWEEP_MAX_THREADS)
		threads = AP_SWEEP_MAX_THREADS;
	if ((size_t)threads > count)
		threads = (unsigned)count;
	worker.j = j;
	caller = (struct disp_thread){ j, progress, progress_user };
	if (threads > 1)
		tid = calloc(threads - 1, sizeof *tid);
	for (i = 1; tid && i < threads; i++)
		if (pthread_create(&tid[started], NULL, disp_thread_main, &worker) == 0)
			started++;
	disp_work(&caller);
	for (i = 0; i < started; i++)
		pthread_join(tid[i], NULL);
	free(tid);
	if (progress)
		progress(progress_user, atomic_load(&j->done), count);
	st = atomic_load(&j->failed) ? j->status : AP_OK;
	if (st != AP_OK)
		ap_diag_set(diag, st, "%s", j->diag.msg);
	pthread_cond_destroy(&j->moved);
	pthread_mutex_destroy(&j->lock);
	free(j);
	return st;
}

/* The doubles of one output's regression sums (sums_add). */
#define SUMS_PER_OUTPUT(p) (1 + ((p) + 1) + (p) * ((p) + 1) + (p) + 2)

/* --- the summary -------------------------------------------------------------------- */

enum ap_status ap_disp_acc_init_mem(struct ap_disp_acc *a, const struct ap_disp_def *d, size_t cap, size_t mem,
                                    const char *dir, struct ap_diag *diag)
{
	size_t k, p = d->ninputs;

	memset(a, 0, sizeof *a);
	a->nout = d->nout;
	a->nthresholds = d->nthresholds;
	a->thr = d->threshold;
	a->def = d;
	a->cap = cap;
	a->spilled = cap > mem;
	a->mem = !a->spilled ? cap : mem < AP_DISP_DRAW_SAMPLES ? mem : AP_DISP_DRAW_SAMPLES;
	for (k = 0; k < a->nout; k++)
		if (!(a->x[k] = malloc((a->mem ? a->mem : 1) * sizeof *a->x[k]))) {
			ap_disp_acc_free(a);
			return ap_diag_set(diag, AP_ENOMEM, "out of memory for the summary of %zu samples", cap);
		}
	if (!a->spilled)
		return AP_OK;
	if (p > 0 && cap == d->samples &&
	    !(a->sums = calloc(a->nout * SUMS_PER_OUTPUT(p), sizeof *a->sums))) {
		ap_disp_acc_free(a);
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for the summary of %zu samples", cap);
	}
	if (!dir)
		dir = getenv("TMPDIR") && *getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
	for (k = 0; k < a->nout; k++) {
		char path[4200];
		int fd;

		snprintf(path, sizeof path, "%s/.spill-%s-XXXXXX", dir, ap_disp_output_name(k));
		if ((fd = mkstemp(path)) < 0 || !(a->col[k] = fdopen(fd, "w+b"))) {
			int e = errno;

			if (fd >= 0) {
				close(fd);
				unlink(path);
			}
			ap_disp_acc_free(a);
			return ap_diag_set(diag, AP_EIO, "%s: cannot make the summary's temporary file: %s", dir, strerror(e));
		}
		unlink(path); /* gone when closed, or when the process ends however it ends */
	}
	return AP_OK;
}

enum ap_status ap_disp_acc_init(struct ap_disp_acc *a, const struct ap_disp_def *d, size_t cap, const char *dir,
                                struct ap_diag *diag)
{
	return ap_disp_acc_init_mem(a, d, cap, AP_DISP_MEM_SAMPLES, dir, diag);
}

/* A whole spilled run's regression sums for output k: used, then the shifts (the first
 * used sample's inputs and output), then p rows of p + 1 (the products of the shifted
 * inputs, k <= j, and with the shifted output), the shifted inputs' sums, the shifted
 * output's sum and sum of squares. */
static void sums_add(struct ap_disp_acc *a, const double *out)
{
	const struct ap_disp_def *d = a->def;
	size_t p = d->ninputs, q = p + 1, k, j, i;
	double x[AP_DISP_MAX_INPUTS], dx[AP_DISP_MAX_INPUTS];
	int ok = 1;

	ap_disp_sample_values(d, a->n, x);
	for (j = 0; j < p && ok; j++)
		ok = isfinite(x[j]);
	for (k = 0; ok && k < a->nout; k++) {
		double *s = a->sums + k * SUMS_PER_OUTPUT(p), *shift = s + 1, *cross = shift + q, *sx = cross + p * q;
		double dy;

		if (!isfinite(out[k]))
			continue;
		if (s[0] == 0) {
			for (j = 0; j < p; j++)
				shift[j] = x[j];
			shift[p] = out[k];
		}
		s[0]++;
		dy = out[k] - shift[p];
		for (j = 0; j < p; j++)
			dx[j] = x[j] - shift[j];
		for (j = 0; j < p; j++) {
			for (i = 0; i <= j; i++)
				cross[j * q + i] += dx[j] * dx[i];
			cross[j * q + p] += dx[j] * dy;
			sx[j] += dx[j];
		}
		sx[p] += dy;
		sx[p + 1] += dy * dy;
	}
}

static int meets(const struct ap_disp_threshold *t, double x)
{
	if (!isfinite(x))
		return 0;
	switch (t->op) {
	case AP_DISP_GE: return x >= t->value;
	case AP_DISP_GT: return x > t->value;
	case AP_DISP_LE: return x <= t->value;
	case AP_DISP_LT: return x < t->value;
	}
	return 0;
}

void ap_disp_acc_add(struct ap_disp_acc *a, const double *out, int failed, const char *reason)
{
	size_t k;

	if (a->n == a->cap)
		return; /* more than announced: the caller's error, never an overrun */
	for (k = 0; k < a->nout; k++) {
		double v = failed ? NAN : out[k];

		if (a->n < a->mem)
			a->x[k][a->n] = v;
		if (a->spilled && fwrite(&v, sizeof v, 1, a->col[k]) != 1)
			a->io_error = 1;
	}
	if (a->sums && !failed)
		sums_add(a, out);
	for (k = 0; k < a->nthresholds; k++)
		if (!failed && meets(&a->thr[k], out[a->thr[k].output]))
			a->meet[k]++;
	a->n++;
	if (!failed)
		return;
	a->failed++;
	for (k = 0; k < a->nreasons; k++)
		if (strcmp(a->reason[k], reason) == 0)
			break;
	if (k == a->nreasons) {
		if (a->nreasons == AP_DISP_MAX_REASONS) {
			k = AP_DISP_MAX_REASONS - 1;
			snprintf(a->reason[k], sizeof a->reason[k], "other");
		} else {
			snprintf(a->reason[k], sizeof a->reason[k], "%s", reason);
			a->nreasons++;
		}
	}
	a->reason_count[k]++;
}

void ap_disp_acc_free(struct ap_disp_acc *a)
{
	size_t k;

	for (k = 0; k < AP_DISP_NOUT; k++) {
		free(a->x[k]);
		a->x[k] = NULL;
		if (a->col[k])
			fclose(a->col[k]);
		a->col[k] = NULL;
	}
	free(a->sums);
	a->sums = NULL;
}

size_t ap_disp_boot_count(size_t n)
{
	double b = n ? 2e7 / (double)n : 1000;

	return b >= 1000 ? 1000 : b <= 100 ? 100 : (size_t)b;
}

uint64_t ap_disp_boot_seed(uint64_t seed, size_t k)
{
	return seed ^ ap_rng_name_hash(ap_disp_output_name(k)) ^ 0x626f6f7473747261ULL; /* "bootstra" */
}

static void thresholds_summary(const struct ap_disp_acc *a, struct ap_disp_thr_stat *ts);

/* --- the spilled summary ---------------------------------------------------------------- */

#define PASS_CHUNK 8192

static size_t col_read(void *user, size_t pos, double *buf, size_t max)
{
	FILE *f = user;
	ssize_t got = pread(fileno(f), buf, max * sizeof *buf, (off_t)(pos * sizeof *buf));

	return got > 0 ? (size_t)got / sizeof *buf : 0;
}

/* Ready the spill of output 'k' for reading as a column of its first 'count' samples. */
static int spill_column(const struct ap_disp_acc *a, size_t k, size_t count, struct ap_column *c)
{
	*c = (struct ap_column){ count, col_read, a->col[k] };
	return a->io_error || fflush(a->col[k]) != 0 ? -1 : 0;
}

/* Over the column: the values that are not NAN ('*m'), the infinities below and above
 * ('*nlo', '*nhi'), their mean in index order ('*mean') and the sum of the squared
 * deviations from it ('*ss'; two passes). Returns 0, -1 on a read error. */
static int column_moments(const struct ap_column *c, double *buf, size_t *m, size_t *nlo, size_t *nhi, double *mean,
                          double *ss)
{
	double sum = 0, x0 = NAN; /* summed from the first finite value, as stats.c's moments */
	size_t pos, got, i;
	int pass;

	*m = *nlo = *nhi = 0;
	*ss = 0;
	for (pass = 0; pass < 2; pass++) {
		for (pos = 0; pos < c->n; pos += got) {
			if ((got = c->read(c->user, pos, buf, c->n - pos < PASS_CHUNK ? c->n - pos : PASS_CHUNK)) == 0)
				return -1;
			for (i = 0; i < got; i++) {
				double x = buf[i];

				if (isnan(x))
					continue;
				if (pass) {
					*ss += (x - *mean) * (x - *mean);
					continue;
				}
				if (isnan(x0) && isfinite(x))
					x0 = x;
				sum += x - (isnan(x0) ? 0 : x0);
				(*m)++;
				*nlo += x == -INFINITY;
				*nhi += x == INFINITY;
			}
		}
		*mean = (isnan(x0) ? 0 : x0) + sum / (double)*m;
	}
	return 0;
}

/* Type 7 at 'p' from the order statistics at the 0-based ranks j and j + 1 (clamped):
 * ap_quantile_sorted's arithmetic. */
static void type7_ranks(size_t m, double p, size_t *j0, size_t *j1, double *f)
{
	double h = (double)(m - 1) * p;

	*j0 = (size_t)h;
	if (*j0 >= m - 1)
		*j0 = m - 1;
	*j1 = *j0 + 1 < m ? *j0 + 1 : m - 1;
	*f = h - (double)*j0;
}

static double type7_value(double lo, double hi, size_t j0, size_t j1, double f)
{
	return j0 == j1 ? lo : lo + f * (hi - lo);
}

/* The statistics of one spilled output ('c', its column) into 'st'. */
static enum ap_status spilled_output(const struct ap_column *c, double *buf, struct ap_disp_stat *st,
                                     struct ap_diag *diag)
{
	struct ap_summary *s = &st->s;
	size_t rank[4 + 4 * AP_STATS_NP + 6], m, nlo, nhi, mf, nr = 0, r, i, jq[AP_STATS_NP][2];
	double v[sizeof rank / sizeof rank[0]], mean, ss, fq[AP_STATS_NP];
	int k;

	memset(st, 0, sizeof *st);
	s->mean = s->sd = s->min = s->max = s->wilks_lo5 = s->wilks_hi95 = NAN;
	for (k = 0; k < AP_STATS_NP; k++)
		s->q[k] = s->q_lo[k] = s->q_hi[k] = NAN;
	st->wilks_p1_lo = st->wilks_p5_lo = st->wilks_p95_hi = st->wilks_p99_hi = NAN;
	if (column_moments(c, buf, &m, &nlo, &nhi, &mean, &ss) != 0)
		return ap_diag_set(diag, AP_EIO, "reading the summary's temporary file: %s", strerror(errno ? errno : EIO));
	s->n = m;
	if (m == 0)
		return AP_OK;
	s->mean = mean;
	s->sd = m > 1 ? sqrt(ss / (double)(m - 1)) : NAN;
	rank[nr++] = 0;
	rank[nr++] = m - 1;
	for (k = 0; k < AP_STATS_NP; k++) {
		size_t near;

		type7_ranks(m, ap_stats_p[k], &jq[k][0], &jq[k][1], &fq[k]);
		rank[nr++] = jq[k][0];
		rank[nr++] = jq[k][1];
		/* the interval: the exact bootstrap distribution of the order statistic nearest
		 * the percentile (1-based 'near'), its 2.5 % and 97.5 % points */
		near = (fq[k] >= 0.5 ? jq[k][0] + 2 : jq[k][0] + 1);
		near = near > m ? m : near;
		rank[nr++] = ap_boot_os_index(m, near, 0.025) - 1;
		rank[nr++] = ap_boot_os_index(m, near, 0.975) - 1;
	}
	if ((r = ap_wilks_rank(m, 0.05, 0.95)) > 0) {
		rank[nr++] = r - 1;
		rank[nr++] = m - r;
		s->wilks_lo5_rank = r;
	}
	mf = m - nlo - nhi; /* the Wilks bounds of the dispersion: of the finite values */
	st->rank_p1 = mf ? ap_wilks_rank(mf, 0.01, 0.95) : 0;
	st->rank_p5 = mf ? ap_wilks_rank(mf, 0.05, 0.95) : 0;
	if (st->rank_p1) {
		rank[nr++] = nlo + st->rank_p1 - 1;
		rank[nr++] = nlo + mf - st->rank_p1;
	}
	if (st->rank_p5) {
		rank[nr++] = nlo + st->rank_p5 - 1;
		rank[nr++] = nlo + mf - st->rank_p5;
	}
	if (ap_select_ranks(c, rank, nr, v) != 0)
		return ap_diag_set(diag, AP_EIO, "reading the summary's temporary file (or out of memory)");
	i = 0;
	s->min = v[i++];
	s->max = v[i++];
	for (k = 0; k < AP_STATS_NP; k++, i += 4) {
		s->q[k] = type7_value(v[i], v[i + 1], jq[k][0], jq[k][1], fq[k]);
		s->q_lo[k] = v[i + 2];
		s->q_hi[k] = v[i + 3];
	}
	if (s->wilks_lo5_rank) {
		s->wilks_lo5 = v[i++];
		s->wilks_hi95 = v[i++];
	}
	if (st->rank_p1) {
		st->wilks_p1_lo = v[i++];
		st->wilks_p99_hi = v[i++];
	}
	if (st->rank_p5) {
		st->wilks_p5_lo = v[i++];
		st->wilks_p95_hi = v[i++];
	}
	return AP_OK;
}

static enum ap_status spilled_summary(const struct ap_disp_acc *a, struct ap_disp_stat *st,
                                      struct ap_disp_thr_stat *ts, struct ap_diag *diag)
{
	double *buf = malloc(PASS_CHUNK * sizeof *buf);
	enum ap_status rc = AP_OK;
	struct ap_column c;
	size_t k;

	if (!buf)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for the summary");
	for (k = 0; k < a->nout && rc == AP_OK; k++)
		rc = spill_column(a, k, a->n, &c) != 0
		             ? ap_diag_set(diag, AP_EIO, "writing the summary's temporary file: %s", strerror(errno ? errno : EIO))
		             : spilled_output(&c, buf, &st[k], diag);
	free(buf);
	if (rc == AP_OK)
		thresholds_summary(a, ts);
	return rc;
}

static int cmp_double(const void *pa, const void *pb)
{
	double x = *(const double *)pa, y = *(const double *)pb;

	return (x > y) - (x < y);
}

int ap_disp_is_check(size_t n)
{
	size_t m = 100;

	for (; m <= n / 10 * 10 && m <= SIZE_MAX / 10; m *= 10)
		if (n == m || n == 2 * m || n == 5 * m)
			return 1;
	return 0;
}

enum ap_status ap_disp_acc_stop(const struct ap_disp_acc *a, uint64_t seed, int *stop, double *width,
                                struct ap_diag *diag)
{
	const struct ap_disp_def *d = a->def;
	struct ap_disp_stat st;
	size_t k;

	*stop = 0;
	*width = NAN;
	if (!d || !d->have_stop || a->n >= d->samples || !ap_disp_is_check(a->n))
		return AP_OK;
	k = (size_t)d->stop_output;
	if (a->spilled) { /* the spilled summary's way, over the samples so far */
		double *buf = malloc(PASS_CHUNK * sizeof *buf);
		struct ap_column c;
		enum ap_status rc;

		if (!buf)
			return ap_diag_set(diag, AP_ENOMEM, "out of memory for the stopping rule");
		rc = spill_column(a, k, a->n, &c) != 0 ? ap_diag_set(diag, AP_EIO, "writing the summary's temporary file")
		                                       : spilled_output(&c, buf, &st, diag);
		free(buf);
		if (rc != AP_OK)
			return rc;
	} else if (ap_summary_compute(a->x[k], a->n, ap_disp_boot_count(a->n), ap_disp_boot_seed(seed, k), NULL,
	                              &st.s) != 0) {
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for the stopping rule");
	}
	*width = st.s.q_hi[d->stop_p] - st.s.q_lo[d->stop_p];
	*stop = *width < d->stop_width;
	return AP_OK;
}

enum ap_status ap_disp_acc_quantiles(const struct ap_disp_acc *a, size_t k, size_t count, const double *p,
                                     size_t np, double *q, struct ap_diag *diag)
{
	size_t i, m = 0;

	if (count > a->n)
		count = a->n;
	for (i = 0; i < np; i++)
		q[i] = NAN;
	if (k >= a->nout || count == 0)
		return AP_OK;
	if (count <= a->mem) {
		double *v = malloc(count * sizeof *v);

		if (!v)
			return ap_diag_set(diag, AP_ENOMEM, "out of memory for the percentiles of %zu samples", count);
		for (i = 0; i < count; i++)
			if (!isnan(a->x[k][i]))
				v[m++] = a->x[k][i];
		qsort(v, m, sizeof *v, cmp_double);
		for (i = 0; i < np; i++)
			q[i] = ap_quantile_sorted(v, m, p[i]);
		free(v);
		return AP_OK;
	} else {
		struct ap_column c;
		double *buf = malloc(PASS_CHUNK * sizeof *buf), mean, ss, v[2 * 16], f[16];
		size_t nlo, nhi, rank[2 * 16], j0[16], j1[16];
		enum ap_status rc = AP_OK;

		if (!buf)
			return ap_diag_set(diag, AP_ENOMEM, "out of memory for the percentiles");
		if (np > 16 || spill_column(a, k, count, &c) != 0 || column_moments(&c, buf, &m, &nlo, &nhi, &mean, &ss) != 0)
			rc = ap_diag_set(diag, AP_EIO, "reading the summary's temporary file");
		for (i = 0; rc == AP_OK && m > 0 && i < np; i++) {
			type7_ranks(m, p[i], &j0[i], &j1[i], &f[i]);
			rank[2 * i] = j0[i], rank[2 * i + 1] = j1[i];
		}
		if (rc == AP_OK && m > 0 && ap_select_ranks(&c, rank, 2 * np, v) != 0)
			rc = ap_diag_set(diag, AP_EIO, "reading the summary's temporary file (or out of memory)");
		for (i = 0; rc == AP_OK && m > 0 && i < np; i++)
			q[i] = type7_value(v[2 * i], v[2 * i + 1], j0[i], j1[i], f[i]);
		free(buf);
		return rc;
	}
}

/* The Wilks bounds of 'st' from the 'm' sorted values of 'x' without their NANs (the
 * infinities at either end are left out here). */
static void wilks_bounds(const double *x, size_t m, struct ap_disp_stat *st)
{
	while (m > 0 && isinf(x[m - 1]))
		m--;
	while (m > 0 && isinf(x[0]))
		x++, m--;
	st->rank_p1 = m ? ap_wilks_rank(m, 0.01, 0.95) : 0;
	st->rank_p5 = m ? ap_wilks_rank(m, 0.05, 0.95) : 0;
	st->wilks_p1_lo = st->rank_p1 ? x[st->rank_p1 - 1] : NAN;
	st->wilks_p99_hi = st->rank_p1 ? x[m - st->rank_p1] : NAN;
	st->wilks_p5_lo = st->rank_p5 ? x[st->rank_p5 - 1] : NAN;
	st->wilks_p95_hi = st->rank_p5 ? x[m - st->rank_p5] : NAN;
}

enum ap_status ap_disp_acc_summary(const struct ap_disp_acc *a, uint64_t seed, struct ap_disp_stat *st,
                                   struct ap_disp_thr_stat *ts, struct ap_diag *diag)
{
	double *work = malloc((a->n ? a->n : 1) * sizeof *work);
	size_t k;

	if (!work)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for the summary of %zu samples", a->n);
	if (a->spilled) {
		free(work);
		return spilled_summary(a, st, ts, diag);
	}
	for (k = 0; k < a->nout; k++) {
		memset(&st[k], 0, sizeof st[k]);
		/* 'work' receives the sorted values without their NANs */
		if (ap_summary_compute(a->x[k], a->n, ap_disp_boot_count(a->n), ap_disp_boot_seed(seed, k), work,
		                       &st[k].s) != 0) {
			free(work);
			return ap_diag_set(diag, AP_ENOMEM, "out of memory for the summary of %zu samples", a->n);
		}
		wilks_bounds(work, st[k].s.n, &st[k]);
	}
	free(work);
	thresholds_summary(a, ts);
	return AP_OK;
}

static void thresholds_summary(const struct ap_disp_acc *a, struct ap_disp_thr_stat *ts)
{
	size_t k;

	for (k = 0; k < a->nthresholds; k++) {
		struct ap_disp_thr_stat *t = &ts[k];

		t->meet = a->meet[k];
		t->n = a->n;
		t->p = a->n ? (double)a->meet[k] / (double)a->n : NAN;
		ap_wilson(t->meet, t->n, 0.95, &t->wilson_lo, &t->wilson_hi);
		ap_clopper_pearson(t->meet, t->n, 0.95, &t->cp_lo, &t->cp_hi);
	}
}

/* The regression coefficients of a spilled run from its streamed sums (sums_add): the
 * cross products about the shifts, centred by the sums. */
static enum ap_status spilled_src(const struct ap_disp_acc *a, struct ap_disp_src *out)
{
	size_t p = out->nin, q = p + 1, k, j, i;
	double m[AP_DISP_MAX_INPUTS * (AP_DISP_MAX_INPUTS + 1)];

	for (k = 0; k < a->nout; k++) {
		const double *s = a->sums ? a->sums + k * SUMS_PER_OUTPUT(p) : NULL, *cross, *sx;
		double used = s ? s[0] : 0, syy;

		for (j = 0; j < p; j++)
			out->src[k][j] = NAN;
		out->r2[k] = NAN;
		if (!s || used < (double)(p + 2))
			continue;
		cross = s + 1 + q;
		sx = cross + p * q;
		for (j = 0; j < p; j++) {
			for (i = 0; i <= j; i++)
				m[j * q + i] = cross[j * q + i] - sx[j] * sx[i] / used;
			m[j * q + p] = cross[j * q + p] - sx[j] * sx[p] / used;
		}
		syy = sx[p + 1] - sx[p] * sx[p] / used;
		ap_src_solve(p, m, syy, out->src[k], &out->r2[k]);
	}
	return AP_OK;
}

enum ap_status ap_disp_acc_src(const struct ap_disp_acc *a, const struct ap_disp_def *d, struct ap_disp_src *s,
                               struct ap_diag *diag)
{
	const double *xs[AP_DISP_MAX_INPUTS];
	double *iv, values[AP_DISP_MAX_INPUTS];
	size_t i, k, n = a->n, nin = d->ninputs;

	memset(s, 0, sizeof *s);
	s->nout = a->nout, s->nin = nin;
	if (a->spilled)
		return spilled_src(a, s);
	if (!(iv = malloc((nin ? nin : 1) * (n ? n : 1) * sizeof *iv)))
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for the regression of %zu samples", n);
	for (i = 0; i < n; i++) {
		ap_disp_sample_values(d, i, values);
		for (k = 0; k < nin; k++)
			iv[k * n + i] = values[k];
	}
	for (k = 0; k < nin; k++)
		xs[k] = iv + k * n;
	for (k = 0; k < a->nout; k++)
		ap_src(xs, nin, a->x[k], n, s->src[k], &s->r2[k]);
	free(iv);
	return AP_OK;
}
