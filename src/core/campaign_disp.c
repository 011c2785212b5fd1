/* campaign_disp.c: a report definition's [dispersion] (see campaign_disp.h): its keys
 * read by the dispersion's own parser, and the run the report draws. */
#include <config.h>

#include "campaign_disp.h"
#include "text.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum ap_status ap_campaign_disp_key(struct ap_campaign_def *d, const char *key, const char *value, int line,
                                    enum ap_status (*opts_key)(struct ap_campaign_def *, const char *,
                                                               const char *, struct ap_diag *),
                                    struct ap_diag *diag)
{
	static const char *const model[] = { "method", "dt_s", "rtol", "atol" };
	int *given[] = { &d->disp_method_given, &d->disp_dt_given, &d->disp_rtol_given, &d->disp_atol_given };
	size_t k;

	d->have_dispersion = 1;
	for (k = 0; k < 4; k++)
		if (strcmp(key, model[k]) == 0) {
			/* the report's own parser of these keys, on the dispersion's options */
			struct ap_flight_opts keep = d->opts;
			enum ap_status st;

			d->opts = d->disp_opts;
			st = opts_key(d, key, value, diag);
			d->disp_opts = d->opts;
			d->opts = keep;
			*given[k] = 1;
			return st;
		}
	if (!d->disp_started) {
		ap_disp_def_init(&d->disp, d->path);
		d->disp_started = 1;
	}
	return ap_disp_def_key(&d->disp, key, value, line, diag);
}

enum ap_status ap_campaign_disp_load(struct ap_campaign_def *d, struct ap_diag *diag)
{
	if (!d->disp_started) { /* a [dispersion] holding only method, dt_s, rtol or atol */
		ap_disp_def_init(&d->disp, d->path);
		d->disp_started = 1;
	}
	return ap_disp_def_finish(&d->disp, diag);
}

void ap_campaign_disp_opts(const struct ap_campaign_def *def, const struct ap_flight_opts *o,
                           struct ap_flight_opts *out)
{
	*out = *o;
	if (def->disp_method_given)
		out->method = def->disp_opts.method;
	if (def->disp_dt_given)
		out->dt = def->disp_opts.dt;
	if (def->disp_rtol_given)
		out->rtol = def->disp_opts.rtol;
	if (def->disp_atol_given)
		out->atol = def->disp_opts.atol;
}

enum ap_status ap_campaign_disp_bind(const struct ap_campaign_def *def, const struct ap_vehicle *v,
                                     const struct ap_flight_opts *o, struct ap_disp_def *out,
                                     struct ap_diag *diag)
{
	struct ap_flight_opts oo;

	ap_campaign_disp_opts(def, o, &oo);
	*out = def->disp;
	if (ap_flight_opts_check(&oo, diag) != AP_OK) {
		ap_diag_prefix(diag, "[dispersion]: ");
		return AP_EINVAL;
	}
	return ap_disp_bind(out, v, &oo, diag);
}

size_t ap_campaign_disp_flights(const struct ap_campaign_def *def)
{
	return def->have_dispersion ? def->disp.samples + 1 + 2 * def->disp.ninputs : 0;
}

/* Each sample as ap_disp_run hands it on, in index order. */
static int keep_sample(void *user, const struct ap_disp_sample *s)
{
	struct ap_campaign_disp *d = user;
	size_t i = (size_t)s->index, k;

	for (k = 0; k < d->nin; k++)
		d->value[k * d->n + i] = s->value[k];
	d->failed[i] = (unsigned char)s->failed;
	if (s->failed) {
		struct ap_campaign_disp_fail *f = realloc(d->fail, (d->nfail + 1) * sizeof *f);

		if (!f)
			return -1;
		d->fail = f;
		f[d->nfail].index = s->index;
		snprintf(f[d->nfail].reason, sizeof f[d->nfail].reason, "%s", s->reason);
		snprintf(f[d->nfail].error, sizeof f[d->nfail].error, "%s", s->error);
		d->nfail++;
	}
	ap_disp_acc_add(&d->acc, s->out, s->failed, s->reason);
	return 0;
}

/* The nominal flight (no input drawn) and the tornado: the apogee with each input alone
 * at its distribution's mean -1 and +1 standard deviation, the others nominal. */
static enum ap_status nominal_and_tornado(struct ap_campaign_disp *d, const struct ap_vehicle *v,
                                          const struct ap_atmos *atm, const struct ap_aero *aero,
                                          const struct ap_flight_opts *o)
{
	struct ap_disp_def *nom = malloc(sizeof *nom);
	struct ap_disp_sample s;
	enum ap_status st;
	size_t k, j;

	for (k = 0; k < AP_DISP_NOUT; k++)
		d->nominal[k] = NAN;
	if (!nom)
		return AP_ENOMEM;
	*nom = d->def;
	nom->ninputs = 0; /* no inputs: any sample is the nominal flight */
	st = ap_disp_fly(nom, v, atm, aero, o, 0, &s);
	free(nom);
	if (st != AP_OK)
		return st;
	if (s.failed)
		return AP_OK;
	for (k = 0; k < d->nout; k++)
		d->nominal[k] = s.out[k];
	for (k = 0; k < d->nin; k++) {
		const struct ap_disp_input *in = &d->def.input[k];
		double mean = ap_dist_mean(&in->dist), sd = ap_dist_sd(&in->dist), ap[2];

		for (j = 0; j < 2; j++) {
			struct ap_vehicle vv = *v;
			struct ap_flight_opts oo = *o;
			struct ap_flight_result r;
			struct ap_diag dd;

			ap[j] = NAN;
			if (ap_input_apply(&in->in, in->nominal + mean + (j ? sd : -sd), &vv, &oo, &dd) != AP_OK)
				continue;
			if ((st = ap_flight_run(&vv, atm, aero, &oo, &r, NULL, &dd)) == AP_ECANCEL)
				return st;
			if (st == AP_OK)
				ap[j] = r.apogee;
		}
		if (isfinite(ap[0]) && isfinite(ap[1])) {
			d->tornado_input[d->ntornado] = k;
			d->tornado_lo[d->ntornado] = ap[0] - d->nominal[AP_DISP_APOGEE];
			d->tornado_hi[d->ntornado++] = ap[1] - d->nominal[AP_DISP_APOGEE];
		}
	}
	return AP_OK;
}

enum ap_status ap_campaign_disp_run(struct ap_campaign *c, const struct ap_campaign_def *def,
                                    const struct ap_atmos *atm, const struct ap_aero *aero, unsigned threads,
                                    void (*progress)(void *user, size_t done, size_t total), void *user,
                                    struct ap_diag *diag)
{
	struct ap_campaign_disp *d = calloc(1, sizeof *d);
	struct ap_flight_opts o;
	enum ap_status st;

	if (!d)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for the dispersion");
	c->disp = d;
	ap_campaign_disp_opts(def, &c->opts, &o);
	if ((st = ap_campaign_disp_bind(def, &c->vehicle, &c->opts, &d->def, diag)) != AP_OK)
		return st;
	d->opts = o;
	d->opts.cancel = NULL;
	d->hash = ap_disp_def_hash(&d->def, &c->vehicle, &d->opts);
	d->n = d->def.samples;
	d->nout = d->def.nout;
	d->nin = d->def.ninputs;
	d->value = malloc((d->nin ? d->nin : 1) * d->n * sizeof *d->value);
	d->failed = calloc(d->n, 1);
	if (!d->value || !d->failed)
		return ap_diag_set(diag, AP_ENOMEM, "[dispersion]: out of memory for %zu samples", d->n);
	/* the report draws and writes every sample from memory (it holds their inputs too): no
	 * spill, unlike apogee dispersion's bounded-memory runs */
	if ((st = ap_disp_acc_init_mem(&d->acc, &d->def, d->n, d->n, NULL, diag)) != AP_OK)
		return st;
	if ((st = ap_disp_run(&d->def, &c->vehicle, atm, aero, &o, 0, 1, d->n, threads, keep_sample, d, progress, user,
	                      diag)) != AP_OK)
		return st;
	if ((st = nominal_and_tornado(d, &c->vehicle, atm, aero, &o)) != AP_OK)
		return st == AP_ECANCEL ? ap_diag_set(diag, st, "cancelled")
		                        : ap_diag_set(diag, st, "out of memory for the dispersion's nominal flight");
	if (progress)
		progress(user, d->n + 1 + 2 * d->nin, d->n + 1 + 2 * d->nin);
	if ((st = ap_disp_acc_src(&d->acc, &d->def, &d->src, diag)) != AP_OK)
		return st;
	return ap_disp_acc_summary(&d->acc, d->def.seed, d->st, d->ts, diag);
}

void ap_campaign_disp_free(struct ap_campaign_disp *d)
{
	if (!d)
		return;
	ap_disp_acc_free(&d->acc);
	free(d->value);
	free(d->failed);
	free(d->fail);
	free(d);
}
