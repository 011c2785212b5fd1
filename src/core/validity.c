/* validity.c: the model-validity ledger (see validity.h). */
#include <config.h>

#include "validity.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void ap_validity_limits_get(struct ap_validity_limits *lim, const struct ap_atmos *atm, const struct ap_aero *aero,
                            int drag)
{
	if (atm->kind == AP_ATMOS_US1976) { /* ap_us1976_eval: -5 to 1000 km */
		lim->h_lo = atm->kx[0];
		lim->h_hi = atm->kx[atm->nknot - 1];
	} else {
		lim->h_lo = atm->t.x[0];
		lim->h_hi = atm->t.x[atm->t.n - 1];
	}
	lim->mach_lo = drag && aero->cd.n ? aero->cd.x[0] : -INFINITY;
	lim->mach_hi = drag && aero->cd.n ? aero->cd.x[aero->cd.n - 1] : INFINITY;
}

void ap_validity_init(struct ap_validity *l)
{
	memset(l, 0, sizeof *l);
}

/* Is a larger value farther beyond the limit of 'kind'? */
static int upward(enum ap_validity_kind kind)
{
	return kind == AP_VALID_MACH_ABOVE_CD || kind == AP_VALID_ALT_ABOVE_ATM;
}

void ap_validity_open(struct ap_validity *l, enum ap_validity_kind kind, double t, double h, double limit,
                      double value, int stage)
{
	struct ap_validity_span *s;

	if (l->open[kind])
		return;
	if (l->n == AP_VALIDITY_MAX) {
		l->dropped++;
		return;
	}
	s = &l->span[l->n++];
	*s = (struct ap_validity_span){ kind, t, t, h, h, limit, value, stage };
	l->open[kind] = (int)l->n;
}

void ap_validity_extend(struct ap_validity *l, enum ap_validity_kind kind, double t, double h, double value)
{
	struct ap_validity_span *s;

	if (!l->open[kind])
		return;
	s = &l->span[l->open[kind] - 1];
	s->t_end = t;
	s->h_min = fmin(s->h_min, h);
	s->h_max = fmax(s->h_max, h);
	if (!isnan(s->extreme) && !isnan(value))
		s->extreme = upward(kind) ? fmax(s->extreme, value) : fmin(s->extreme, value);
}

void ap_validity_close(struct ap_validity *l, enum ap_validity_kind kind, double t, double h)
{
	if (!l->open[kind])
		return;
	ap_validity_extend(l, kind, t, h, NAN);
	l->open[kind] = 0;
}

void ap_validity_close_all(struct ap_validity *l, double t, double h)
{
	int k;

	for (k = 0; k < AP_VALID_NKINDS; k++)
		ap_validity_close(l, (enum ap_validity_kind)k, t, h);
}

const char *ap_validity_kind_name(enum ap_validity_kind kind)
{
	switch (kind) {
	case AP_VALID_MACH_ABOVE_CD: return "mach_above_cd_table";
	case AP_VALID_MACH_BELOW_CD: return "mach_below_cd_table";
	case AP_VALID_ALT_ABOVE_ATM: return "altitude_above_atmosphere";
	case AP_VALID_ALT_BELOW_ATM: return "altitude_below_atmosphere";
	case AP_VALID_THRUST_CLAMPED: return "thrust_clamped";
	case AP_VALID_STEP_BUDGET: return "step_budget";
	case AP_VALID_NKINDS: break;
	}
	return "unknown";
}

/* What span 's' is, in words, without its when and where. */
static void span_what(const struct ap_validity_span *s, char *buf, size_t size)
{
	switch (s->kind) {
	case AP_VALID_MACH_ABOVE_CD:
	case AP_VALID_MACH_BELOW_CD:
		snprintf(buf, size, "Mach %s %.2f, %s the drag table's %s point, Mach %.4g (Cd held at its %s value)",
		         s->kind == AP_VALID_MACH_ABOVE_CD ? "up to" : "down to", s->extreme,
		         s->kind == AP_VALID_MACH_ABOVE_CD ? "beyond" : "below",
		         s->kind == AP_VALID_MACH_ABOVE_CD ? "last" : "first", s->limit,
		         s->kind == AP_VALID_MACH_ABOVE_CD ? "last" : "first");
		break;
	case AP_VALID_ALT_ABOVE_ATM:
	case AP_VALID_ALT_BELOW_ATM:
		snprintf(buf, size, "Altitude %s %.1f km, %s the atmosphere table's %s, %.1f km (the %s's air held)",
		         s->kind == AP_VALID_ALT_ABOVE_ATM ? "up to" : "down to", s->extreme / 1000,
		         s->kind == AP_VALID_ALT_ABOVE_ATM ? "above" : "below",
		         s->kind == AP_VALID_ALT_ABOVE_ATM ? "top" : "bottom", s->limit / 1000,
		         s->kind == AP_VALID_ALT_ABOVE_ATM ? "top" : "bottom");
		break;
	case AP_VALID_THRUST_CLAMPED:
		snprintf(buf, size, "Stage %d's net thrust clamped at 0 (the ambient pressure on the nozzle exit at "
		         "least its vacuum thrust)", s->stage);
		break;
	case AP_VALID_STEP_BUDGET:
		snprintf(buf, size, "The step budget of %.0f steps ran out: the flight stopped there", s->limit);
		break;
	default:
		snprintf(buf, size, "unknown");
	}
}

const char *ap_validity_span_what(const struct ap_validity_span *s, char *buf, size_t size)
{
	span_what(s, buf, size);
	return buf;
}

const char *ap_validity_span_text(const struct ap_validity_span *s, char *buf, size_t size)
{
	char what[320];

	span_what(s, what, sizeof what);
	if (s->t_end > s->t_start)
		snprintf(buf, size, "%s, from %.1f s to %.1f s, at %.1f to %.1f km", what, s->t_start, s->t_end,
		         s->h_min / 1000, s->h_max / 1000);
	else
		snprintf(buf, size, "%s, at %.1f s, %.1f km", what, s->t_start, s->h_min / 1000);
	return buf;
}
