/* study.c: mass-fraction ranges, sweeps and time-step convergence (see study.h). */
#include <config.h>

#include "study.h"

#include "flight_batch.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Two grid points closer than this fraction of the step are the same point, so that
 * 7.4037:14.8073:0.1 does not end with both 14.8037 and a sliver step to 14.8073 that
 * differ only by rounding. */
#define RANGE_EPS 1e-9

static enum ap_status check_bound(double x, const char *what, const char *text, double mr_max,
                                  size_t stage, struct ap_diag *diag)
{
	if (!(x > 1))
		return ap_diag_set(diag, AP_EINVAL, "stage %zu mass fraction %s '%s' must be greater than 1",
		                   stage, what, text);
	if (x > mr_max + AP_MR_ROUNDING)
		return ap_diag_set(diag, AP_EINVAL, "stage %zu mass fraction %s %s exceeds the motor's maximum %.4f",
		                   stage, what, text, mr_max);
	return AP_OK;
}

enum ap_status ap_range_parse(struct ap_range *r, const char *text, double mr_max, size_t stage,
                              struct ap_diag *diag)
{
	char buf[256], *part[3] = { buf, NULL, NULL };
	size_t n = 1;
	char *c;
	enum ap_status st;

	if (strlen(text) >= sizeof buf)
		return ap_diag_set(diag, AP_EINVAL, "stage %zu range is too long", stage);
	strcpy(buf, text);
	for (c = buf; *c; c++)
		if (*c == ':') {
			if (n == 3)
				return ap_diag_set(diag, AP_EINVAL, "stage %zu range '%s': expected MIN:MAX:STEP or one value",
				                   stage, text);
			*c = '\0';
			part[n++] = c + 1;
		}
	if (n == 2)
		return ap_diag_set(diag, AP_EINVAL, "stage %zu range '%s': expected MIN:MAX:STEP (the step is missing)",
		                   stage, text);
	if (ap_stage_mr_parse(part[0], mr_max, &r->min) != 0)
		return ap_diag_set(diag, AP_EINVAL, "stage %zu range '%s': '%s' is not a number, 'half' or 'max'",
		                   stage, text, part[0]);
	if ((st = check_bound(r->min, n == 1 ? "value" : "MIN", part[0], mr_max, stage, diag)) != AP_OK)
		return st;
	r->min = fmin(r->min, mr_max);
	r->max = r->min;
	r->step = 1;
	if (n == 1)
		return AP_OK;
	if (ap_stage_mr_parse(part[1], mr_max, &r->max) != 0)
		return ap_diag_set(diag, AP_EINVAL, "stage %zu range '%s': '%s' is not a number, 'half' or 'max'",
		                   stage, text, part[1]);
	if ((st = check_bound(r->max, "MAX", part[1], mr_max, stage, diag)) != AP_OK)
		return st;
	r->max = fmin(r->max, mr_max);
	if (r->min > r->max)
		return ap_diag_set(diag, AP_EINVAL, "stage %zu range '%s': MIN %g is greater than MAX %g",
		                   stage, text, r->min, r->max);
	if (ap_parse_double(part[2], &r->step) != 0 || !(r->step > 0))
		return ap_diag_set(diag, AP_EINVAL, "stage %zu range '%s': STEP '%s' must be a positive number",
		                   stage, text, part[2]);
	if ((r->max - r->min) / r->step > 1e7)
		return ap_diag_set(diag, AP_EINVAL, "stage %zu range '%s': more than ten million points", stage, text);
	return AP_OK;
}

size_t ap_range_count(const struct ap_range *r)
{
	double span = (r->max - r->min) / r->step;
	size_t k;

	if (!(r->max > r->min))
		return 1;
	if (!(span < 1e15)) /* not from ap_range_parse; a count no sweep accepts */
		return SIZE_MAX / 2;
	k = (size_t)floor(span + RANGE_EPS); /* full steps that stay within MAX */
	if (k == 0) /* a step longer than the range: MIN, then MAX ("2:5:1e10" is 2 and 5) */
		return 2;
	return fabs(span - (double)k) <= RANGE_EPS ? k + 1 : k + 2;
}

double ap_range_value(const struct ap_range *r, size_t i)
{
	size_t n = ap_range_count(r);

	return i + 1 >= n ? r->max : r->min + (double)i * r->step;
}

size_t ap_sweep_count(const struct ap_range *ranges, size_t nstages)
{
	size_t i, total = 1;

	for (i = 0; i < nstages; i++)
		if (__builtin_mul_overflow(total, ap_range_count(&ranges[i]), &total))
			return SIZE_MAX;
	return total;
}

enum ap_status ap_sweep_count_checked(const struct ap_range *ranges, size_t nstages, size_t *total,
                                      struct ap_diag *diag)
{
	double product = 1;
	size_t i;

	*total = ap_sweep_count(ranges, nstages);
	if (*total != SIZE_MAX && *total <= AP_SWEEP_MAX_FLIGHTS)
		return AP_OK;
	for (i = 0; i < nstages; i++) /* for the message only: a double does not wrap */
		product *= (double)ap_range_count(&ranges[i]);
	return ap_diag_set(diag, AP_EINVAL, "the grid has %.4g flights, more than the %.0e a sweep may fly", product,
	                   (double)AP_SWEEP_MAX_FLIGHTS);
}

/* Stage mass fractions of grid point 'index' (the last stage varies fastest). */
static void grid_point(const struct ap_range *ranges, size_t nstages, size_t index, double *mr)
{
	size_t i = nstages;

	while (i-- > 0) {
		size_t c = ap_range_count(&ranges[i]);

		mr[i] = ap_range_value(&ranges[i], index % c);
		index /= c;
	}
}

/* Points finished out of order wait in a ring of this many slots until every point
 * before them is done; a flight never starts more than this far ahead of the first
 * unfinished one, so memory is bounded (152 bytes a slot) whatever the grid's size. */
#define WINDOW 4096

struct sweep_job {
	const struct ap_vehicle *v;
	const struct ap_atmos *atm;
	const struct ap_aero *aero;
	const struct ap_flight_opts *opts;
	const struct ap_range *ranges;
	struct ap_sweep *out;      /* best, worst and (when kept) the points */
	ap_sweep_point_fn fn;
	void *fn_user;
	size_t total;
	atomic_size_t next, done;
	atomic_int failed;
	enum ap_status status;     /* the first failure's */
	struct ap_diag diag;       /* the first failure */
	pthread_mutex_t lock;      /* guards everything below, 'status' and 'diag' */
	pthread_cond_t moved;      /* 'emitted' moved on, or a failure */
	struct ap_sweep_point ring[WINDOW];
	unsigned char ready[WINDOW];
	size_t emitted;            /* points handed on so far, in grid order */
	ap_progress_fn progress;   /* called from the caller's thread only */
	void *user;
};

/* Record the first failure and wake every waiting worker; called with the lock held. */
static void job_fail_locked(struct sweep_job *j, enum ap_status st, const struct ap_diag *d)
{
	if (!atomic_load(&j->failed)) {
		j->status = st;
		j->diag = *d;
	}
	atomic_store(&j->failed, 1);
	pthread_cond_broadcast(&j->moved);
}

static void job_fail(struct sweep_job *j, enum ap_status st, const struct ap_diag *d)
{
	pthread_mutex_lock(&j->lock);
	job_fail_locked(j, st, d);
	pthread_mutex_unlock(&j->lock);
}

/* One point in grid order: best and worst (an escaping flight, NAN apogee, counts as the
 * highest; the first of equals wins, as a scan in grid order would find), the kept copy,
 * the caller's function. Called with the lock held. */
static void emit(struct sweep_job *j, size_t i, const struct ap_sweep_point *p)
{
	struct ap_sweep *s = j->out;
	struct ap_diag d;

	if (i == 0 || (!isnan(s->best_point.apogee) && (isnan(p->apogee) || p->apogee > s->best_point.apogee)))
		s->best = i, s->best_point = *p;
	if (i == 0 || (!isnan(p->apogee) && (isnan(s->worst_point.apogee) || p->apogee < s->worst_point.apogee)))
		s->worst = i, s->worst_point = *p;
	if (s->point)
		s->point[i] = *p;
	if (j->fn && j->fn(j->fn_user, i, p) != 0) {
		ap_diag_set(&d, AP_EIO, "writing the sweep's flight %zu failed", i + 1);
		job_fail_locked(j, AP_EIO, &d);
	}
}

/* Put finished point 'i' in the window and hand on every point now in order. */
static void finish_point(struct sweep_job *j, size_t i, const struct ap_sweep_point *p)
{
	pthread_mutex_lock(&j->lock);
	j->ring[i % WINDOW] = *p;
	j->ready[i % WINDOW] = 1;
	while (j->emitted < j->total && j->ready[j->emitted % WINDOW] && !atomic_load(&j->failed)) {
		size_t k = j->emitted % WINDOW;

		j->ready[k] = 0;
		emit(j, j->emitted, &j->ring[k]);
		j->emitted++;
	}
	pthread_cond_broadcast(&j->moved);
	pthread_mutex_unlock(&j->lock);
}

/* Wait until point 'i' fits in the window; 0 when it does, -1 after a failure. */
static int wait_window(struct sweep_job *j, size_t i)
{
	int ok;

	pthread_mutex_lock(&j->lock);
	while (i >= j->emitted + WINDOW && !atomic_load(&j->failed))
		pthread_cond_wait(&j->moved, &j->lock);
	ok = !atomic_load(&j->failed);
	pthread_mutex_unlock(&j->lock);
	return ok ? 0 : -1;
}

/* Fly grid points until none are left; 'report' marks the caller's thread. */
static void sweep_work(struct sweep_job *j, int report)
{
	struct ap_vehicle v = *j->v;
	struct ap_flight_opts o;
	struct ap_flight_result r;
	struct ap_sweep_point p;
	struct ap_diag d;
	enum ap_status st;
	size_t i;

	o = *j->opts;
	o.until = AP_UNTIL_APOGEE; /* a point needs only its apogee: the best flight is flown whole after */
	while (!atomic_load(&j->failed) && (i = atomic_fetch_add(&j->next, 1)) < j->total) {
		if (wait_window(j, i) != 0)
			return;
		if (j->opts->cancel && *j->opts->cancel) {
			job_fail(j, ap_diag_set(&d, AP_ECANCEL, "cancelled after %zu of %zu flights",
			                        atomic_load(&j->done), j->total), &d);
			return;
		}
		memset(&p, 0, sizeof p);
		grid_point(j->ranges, v.nstages, i, p.mr);
		if ((st = ap_vehicle_set_mr(&v, p.mr, v.nstages, &d)) != AP_OK ||
		    (st = ap_flight_run(&v, j->atm, j->aero, &o, &r, NULL, &d)) != AP_OK) {
			job_fail(j, st == AP_ECANCEL ? AP_ECANCEL : AP_ESIM, &d);
			return;
		}
		p.mr_overall = ap_vehicle_mr_overall(&v);
		p.apogee = r.apogee;
		p.t_apogee = r.t_apogee;
		finish_point(j, i, &p);
		atomic_fetch_add(&j->done, 1);
		if (report && j->progress)
			j->progress(j->user, atomic_load(&j->done), j->total);
	}
}

/* sweep_work for flights that can be batched (ap_batch_supported): AP_BATCH_WIDTH
 * consecutive grid points at a time, flown in lockstep by ap_batch_fly, each point the
 * same to the bit as ap_flight_run's. */
static void sweep_work_batched(struct sweep_job *j, int report)
{
	struct ap_vehicle v = *j->v;
	struct ap_sweep_point p[AP_BATCH_WIDTH];
	struct ap_batch_out out[AP_BATCH_WIDTH];
	double mr[AP_BATCH_WIDTH][AP_MAX_STAGES];
	struct ap_diag d;
	enum ap_status st = AP_OK;
	size_t i, k, n, ok;

	while (!atomic_load(&j->failed) && (i = atomic_fetch_add(&j->next, AP_BATCH_WIDTH)) < j->total) {
		n = j->total - i < AP_BATCH_WIDTH ? j->total - i : AP_BATCH_WIDTH;
		if (wait_window(j, i + n - 1) != 0)
			return;
		if (j->opts->cancel && *j->opts->cancel) {
			job_fail(j, ap_diag_set(&d, AP_ECANCEL, "cancelled after %zu of %zu flights",
			                        atomic_load(&j->done), j->total), &d);
			return;
		}
		for (k = 0; k < n && st == AP_OK; k++) {
			memset(&p[k], 0, sizeof p[k]);
			grid_point(j->ranges, v.nstages, i + k, p[k].mr);
			memcpy(mr[k], p[k].mr, sizeof mr[k]);
			if ((st = ap_vehicle_set_mr(&v, p[k].mr, v.nstages, &d)) == AP_OK)
				p[k].mr_overall = ap_vehicle_mr_overall(&v);
		}
		ok = 0;
		if (st == AP_OK)
			st = ap_batch_fly(j->v, (const double (*)[AP_MAX_STAGES])mr, n, j->atm, j->aero, j->opts, out, &ok, &d);
		for (k = 0; k < ok; k++) {
			p[k].apogee = out[k].apogee;
			p[k].t_apogee = out[k].t_apogee;
			finish_point(j, i + k, &p[k]);
			atomic_fetch_add(&j->done, 1);
			if (report && j->progress)
				j->progress(j->user, atomic_load(&j->done), j->total);
		}
		if (st != AP_OK) {
			job_fail(j, st == AP_ECANCEL ? AP_ECANCEL : AP_ESIM, &d);
			return;
		}
	}
}

static void *sweep_thread(void *arg)
{
	struct sweep_job *j = arg;

	if (ap_batch_supported(j->v, j->atm, j->opts))
		sweep_work_batched(j, 0);
	else
		sweep_work(j, 0);
	return NULL;
}

static enum ap_status sweep_threads(struct sweep_job *j, unsigned threads)
{
	pthread_t *tid;
	unsigned i, started = 0;

	if (threads > AP_SWEEP_MAX_THREADS)
		threads = AP_SWEEP_MAX_THREADS;
	if ((size_t)threads > j->total)
		threads = (unsigned)j->total; /* the rest would only wait */
	tid = threads > 1 ? calloc(threads - 1, sizeof *tid) : NULL;
	for (i = 1; tid && i < threads; i++)
		if (pthread_create(&tid[started], NULL, sweep_thread, j) == 0)
			started++;
	if (ap_batch_supported(j->v, j->atm, j->opts))
		sweep_work_batched(j, 1);
	else
		sweep_work(j, 1);
	for (i = 0; i < started; i++)
		pthread_join(tid[i], NULL);
	free(tid);
	if (j->progress)
		j->progress(j->user, atomic_load(&j->done), j->total);
	return atomic_load(&j->failed) ? j->status : AP_OK;
}

enum ap_status ap_sweep_pilot(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                              const struct ap_flight_opts *opts, double *steps, unsigned long long *pilot_steps,
                              struct ap_diag *diag)
{
	struct ap_flight_opts o = *opts;
	struct ap_batch_out out[AP_BATCH_WIDTH];
	double mr[AP_BATCH_WIDTH][AP_MAX_STAGES];
	unsigned long long sum = 0;
	enum ap_status st;
	size_t k, i;

	o.until = AP_UNTIL_APOGEE; /* as sweep_work flies a point */
	if (!ap_batch_supported(v, atm, &o) || ap_flight_opts_check(&o, diag) != AP_OK)
		return ap_flight_estimate(v, atm, aero, &o, steps, pilot_steps, diag);
	o.dt = ap_flight_pilot_dt(&o);
	for (k = 0; k < AP_BATCH_WIDTH; k++)
		for (i = 0; i < v->nstages; i++)
			mr[k][i] = v->stage[i].mr;
	if ((st = ap_batch_fly(v, (const double (*)[AP_MAX_STAGES])mr, AP_BATCH_WIDTH, atm, aero, &o, out, NULL,
	                       diag)) != AP_OK)
		return st;
	for (k = 0; k < AP_BATCH_WIDTH; k++)
		sum += out[k].steps;
	if (sum == 0) /* flown singly after all (the batch could not fly them exactly) */
		return ap_flight_estimate(v, atm, aero, &o, steps, pilot_steps, diag);
	*steps = (double)out[0].steps * (o.dt / opts->dt);
	if (pilot_steps)
		*pilot_steps = sum;
	return AP_OK;
}

enum ap_status ap_sweep_stream(const struct ap_vehicle *v, const struct ap_atmos *atm,
                               const struct ap_aero *aero, const struct ap_flight_opts *opts,
                               const struct ap_range *ranges, unsigned threads, int keep,
                               ap_sweep_point_fn fn, void *fn_user, ap_progress_fn progress, void *user,
                               struct ap_sweep *out, struct ap_diag *diag)
{
	struct sweep_job *j;
	enum ap_status st;
	size_t total, bytes;

	memset(out, 0, sizeof *out);
	if ((st = ap_flight_opts_check(opts, diag)) != AP_OK ||
	    (st = ap_sweep_count_checked(ranges, v->nstages, &total, diag)) != AP_OK)
		return st;
	if (keep && (__builtin_mul_overflow(total, sizeof *out->point, &bytes) ||
	             !(out->point = malloc(bytes ? bytes : 1))))
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for %zu sweep points", total);
	if (!(j = calloc(1, sizeof *j))) {
		ap_sweep_free(out);
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for a sweep");
	}
	j->v = v, j->atm = atm, j->aero = aero, j->opts = opts, j->ranges = ranges, j->out = out;
	j->fn = fn, j->fn_user = fn_user, j->total = total;
	j->progress = progress, j->user = user;
	pthread_mutex_init(&j->lock, NULL);
	pthread_cond_init(&j->moved, NULL);
	atomic_init(&j->next, 0);
	atomic_init(&j->done, 0);
	atomic_init(&j->failed, 0);
	st = sweep_threads(j, threads ? threads : 1);
	pthread_cond_destroy(&j->moved);
	pthread_mutex_destroy(&j->lock);
	if (st != AP_OK)
		ap_diag_set(diag, st, "%s", j->diag.msg);
	free(j);
	if (st != AP_OK) {
		ap_sweep_free(out);
		return st;
	}
	out->n = total;
	/* The best flight is flown once more for its full result: cheaper than keeping every
	 * flight's result, and the integration is deterministic. */
	out->best_vehicle = *v;
	st = ap_vehicle_set_mr(&out->best_vehicle, out->best_point.mr, v->nstages, diag);
	if (st == AP_OK)
		st = ap_flight_run(&out->best_vehicle, atm, aero, opts, &out->best_result, NULL, diag);
	if (st != AP_OK)
		ap_sweep_free(out);
	return st;
}

enum ap_status ap_sweep_run(const struct ap_vehicle *v, const struct ap_atmos *atm,
                            const struct ap_aero *aero, const struct ap_flight_opts *opts,
                            const struct ap_range *ranges, unsigned threads,
                            ap_progress_fn progress, void *user, struct ap_sweep *out,
                            struct ap_diag *diag)
{
	return ap_sweep_stream(v, atm, aero, opts, ranges, threads, 1, NULL, NULL, progress, user, out, diag);
}

void ap_sweep_free(struct ap_sweep *s)
{
	if (!s)
		return;
	free(s->point);
	memset(s, 0, sizeof *s);
}

enum ap_status ap_converge_run(const struct ap_vehicle *v, const struct ap_atmos *atm,
                               const struct ap_aero *aero, const struct ap_flight_opts *opts,
                               const double *dts, size_t n, struct ap_converge_point *out,
                               struct ap_diag *diag)
{
	struct ap_flight_opts o = *opts;
	struct ap_flight_result r;
	enum ap_status st;
	size_t i;

	for (i = 0; i < n; i++) {
		if (o.method == AP_METHOD_DOPRI5) {
			o.rtol = dts[i];
			o.atol = dts[i] * 1e-3;
		} else {
			o.dt = dts[i];
		}
		if (o.cancel && *o.cancel)
			return ap_diag_set(diag, AP_ECANCEL, "cancelled after %zu of %zu flights", i, n);
		if ((st = ap_flight_run(v, atm, aero, &o, &r, NULL, diag)) != AP_OK)
			return st;
		out[i].dt = o.method == AP_METHOD_DOPRI5 ? NAN : dts[i];
		out[i].rtol = o.method == AP_METHOD_DOPRI5 ? dts[i] : NAN;
		out[i].apogee = r.apogee;
		out[i].t_apogee = r.t_apogee;
		out[i].steps = r.steps;
		out[i].rhs_evals = r.rhs_evals;
	}
	return AP_OK;
}

/* --- one input varied over a range ---------------------------------------------------- */

struct vary_job {
	const struct ap_vehicle *v;
	const struct ap_atmos *atm;
	const struct ap_aero *aero;
	const struct ap_flight_opts *opts;
	const char *key;
	const struct ap_range *range;
	struct ap_vary_point *pt;
	size_t n;
	atomic_size_t next;
	atomic_int failed;
	pthread_mutex_t lock;
	size_t fail_index;       /* the first failing point's index (SIZE_MAX: none) */
	struct ap_diag diag;     /* its message */
	enum ap_status status;
};

static void *vary_work(void *arg)
{
	struct vary_job *j = arg;
	size_t i;

	while (!atomic_load(&j->failed) && (i = atomic_fetch_add(&j->next, 1)) < j->n) {
		struct ap_vehicle v = *j->v; /* borrows the curves and pitch tables */
		struct ap_flight_result r;
		struct ap_diag d = { "" };
		struct ap_vary_point *p = &j->pt[i];
		enum ap_status st;

		p->value = ap_range_value(j->range, i);
		if ((st = ap_vehicle_set_param(&v, j->key, p->value, &d)) == AP_OK)
			st = ap_flight_run(&v, j->atm, j->aero, j->opts, &r, NULL, &d);
		if (st != AP_OK) {
			pthread_mutex_lock(&j->lock);
			if (i < j->fail_index)
				j->fail_index = i, j->diag = d, j->status = st;
			pthread_mutex_unlock(&j->lock);
			atomic_store(&j->failed, 1);
			break;
		}
		p->result = r;
	}
	return NULL;
}

enum ap_status ap_vary_run(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                           const struct ap_flight_opts *opts, const char *key, const struct ap_range *range,
                           unsigned threads, struct ap_vary_point **out, size_t *n_out, struct ap_diag *diag)
{
	struct vary_job j = { v, atm, aero, opts, key, range, NULL, ap_range_count(range), 0, 0,
	                      PTHREAD_MUTEX_INITIALIZER, SIZE_MAX, { "" }, AP_OK };
	pthread_t tid[AP_SWEEP_MAX_THREADS];
	struct ap_vehicle probe = *v;
	unsigned k, started = 0;
	enum ap_status st;

	*out = NULL, *n_out = 0;
	if ((st = ap_vehicle_set_param(&probe, key, range->min, diag)) != AP_OK) /* the key, once, up front */
		return st;
	if (j.n > AP_SWEEP_MAX_FLIGHTS || !(j.pt = calloc(j.n, sizeof *j.pt)))
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for %zu points", j.n);
	if (threads < 1)
		threads = 1;
	if (threads > j.n)
		threads = (unsigned)j.n;
	for (k = 1; k < threads; k++)
		if (pthread_create(&tid[k], NULL, vary_work, &j) == 0)
			started++;
	vary_work(&j);
	for (k = 1; k <= started; k++)
		pthread_join(tid[k], NULL);
	pthread_mutex_destroy(&j.lock);
	if (opts->cancel && *opts->cancel && j.status == AP_OK)
		j.status = ap_diag_set(&j.diag, AP_ECANCEL, "cancelled"), j.fail_index = 0;
	if (j.fail_index != SIZE_MAX) {
		free(j.pt);
		if (j.status == AP_ECANCEL)
			return ap_diag_set(diag, AP_ECANCEL, "%s", j.diag.msg);
		return ap_diag_set(diag, j.status, "%s = %g: %s", key, ap_range_value(range, j.fail_index), j.diag.msg);
	}
	*out = j.pt, *n_out = j.n;
	return AP_OK;
}
