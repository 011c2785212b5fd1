/* ticks.h: "nice" axis ticks (Heckbert's 1-2-5 rule) and least-squares lines: the
 * arithmetic behind the charts, free of Cairo so it can be tested on its own. */
#ifndef AP_TICKS_H
#define AP_TICKS_H

#include <stddef.h>

#define AP_TICKS_MAX 12

struct ap_ticks {
	double lo, hi;      /* the axis span: lo <= data min, hi >= data max */
	double step;        /* m x 10^k with m in {1, 2, 5}; for log axes, decades per tick */
	size_t n;           /* ticks from lo to hi inclusive, 4..10 on a linear axis */
	int decimals;       /* digits after the point for labels on a linear axis */
	int log;            /* a logarithmic axis: lo, hi are powers of ten (until trimmed) */
	double first;       /* the first tick's value: lo, until ap_ticks_fit moves lo inwards */
};

/* Ticks covering [min, max] (finite, min < max) with about 'target' (4..10) ticks.
 * Returns 0, or -1 for a range it cannot label (non-finite or zero width). */
int ap_ticks_linear(double min, double max, int target, struct ap_ticks *t);

/* Decade ticks covering [min, max] (finite, 0 < min < max). Returns 0 or -1. */
int ap_ticks_log(double min, double max, struct ap_ticks *t);

/* Move the ends of 't' (from ap_ticks_linear or ap_ticks_log over a range covering
 * [min, max]) in to 'min' and 'max' where the end tick lies further out than 'slack_lo' /
 * 'slack_hi' times the span max - min (in decades on a log axis), so no axis carries more
 * than that much empty room past its data (nor, on a log axis, a whole decade); 0 puts
 * that end exactly at min (max). The ticks stay on the same grid: 'first' and 'n' count those left inside; a linear axis left
 * with fewer than 5 takes the next finer 1-2-5 step if that gives no more than 8, and a
 * log axis keeps its decade ends rather than fewer than two ticks. */
void ap_ticks_fit(struct ap_ticks *t, double min, double max, double slack_lo, double slack_hi);

/* The next coarser step for 't' (1 -> 2 -> 5 -> 10 x 10^k; on a log axis one more decade
 * per tick), keeping lo and hi and the ticks on the new grid inside them. Returns 0, or
 * -1 (and 't' unchanged) when fewer than two ticks would be left. */
int ap_ticks_coarsen(struct ap_ticks *t);

/* The value of tick 'i' (0-based). */
double ap_ticks_value(const struct ap_ticks *t, size_t i);

/* Label tick value 'x' into 'buf' ("1.5", "−20" with the minus sign U+2212, "10^-12"
 * written with superscripts), UTF-8. */
void ap_ticks_label(const struct ap_ticks *t, double x, char *buf, size_t size);

/* Least-squares line y = a + b x through the finite points; returns 0, or -1 with fewer
 * than two distinct x values. 'r2' (may be NULL) receives the coefficient of
 * determination. */
int ap_fit_line(const double *x, const double *y, size_t n, double *a, double *b, double *r2);

#endif
