/* campaign_disp.h: the [dispersion] section of a report definition and its run, for
 * campaign.c (internal to the core; the report reads the results in campaign.h). */
#ifndef AP_CAMPAIGN_DISP_H
#define AP_CAMPAIGN_DISP_H

#include "campaign.h"

/* A key of [dispersion] at 'line': method, dt_s, rtol and atol are the report's options
 * for the dispersion ('opts_key' parses them into d->opts, the caller's swap); every
 * other key is noted for ap_disp_def_load. */
enum ap_status ap_campaign_disp_key(struct ap_campaign_def *d, const char *key, const char *value, int line,
                                    enum ap_status (*opts_key)(struct ap_campaign_def *, const char *,
                                                               const char *, struct ap_diag *),
                                    struct ap_diag *diag);

/* After the whole definition was read: the [dispersion] section's check that samples and
 * seed were given (its keys were read one by one by ap_disp_def_key, the definition's
 * parser prefixing "path:line: " to their errors). */
enum ap_status ap_campaign_disp_load(struct ap_campaign_def *d, struct ap_diag *diag);

/* The options the dispersion flies: 'o' (the report's) with the section's overrides. */
void ap_campaign_disp_opts(const struct ap_campaign_def *def, const struct ap_flight_opts *o,
                           struct ap_flight_opts *out);

/* Bind the dispersion on the reference vehicle 'v' (errors "path:line: ..."). */
enum ap_status ap_campaign_disp_bind(const struct ap_campaign_def *def, const struct ap_vehicle *v,
                                     const struct ap_flight_opts *o, struct ap_disp_def *out,
                                     struct ap_diag *diag);

/* The flights the dispersion takes: samples, the nominal flight and two a tornado input. */
size_t ap_campaign_disp_flights(const struct ap_campaign_def *def);

/* Fly the dispersion of 'def' on c->vehicle with c->opts (and the section's overrides)
 * into c->disp on 'threads' threads; 'progress' (may be NULL) sees the samples done. */
enum ap_status ap_campaign_disp_run(struct ap_campaign *c, const struct ap_campaign_def *def,
                                    const struct ap_atmos *atm, const struct ap_aero *aero, unsigned threads,
                                    void (*progress)(void *user, size_t done, size_t total), void *user,
                                    struct ap_diag *diag);

void ap_campaign_disp_free(struct ap_campaign_disp *d);

#endif
