/* ticks.c: nice ticks and least-squares lines (see ticks.h). */
#include <config.h>

#include "ticks.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int ap_ticks_linear(double min, double max, int target, struct ap_ticks *t)
{
	static const double mant[] = { 1, 2, 5 };
	double raw, best_score = INFINITY;
	int e0, e, k;

	memset(t, 0, sizeof *t);
	if (!isfinite(min) || !isfinite(max) || !(max > min) || !isfinite(max - min))
		return -1;
	if (target < 4)
		target = 4;
	if (target > 10)
		target = 10;
	/* Heckbert's rule picks the 1-2-5 step nearest span/(target-1); trying the nearby
	 * steps and scoring them keeps every axis within 4..10 ticks as well. */
	raw = (max - min) / (target - 1);
	e0 = (int)floor(log10(raw));
	for (e = e0 - 1; e <= e0 + 1; e++) {
		for (k = 0; k < 3; k++) {
			double step = mant[k] * pow(10, e);
			double lo = floor(min / step) * step, hi = ceil(max / step) * step;
			double n = floor((hi - lo) / step + 0.5) + 1;
			double score;

			if (n < 4 || n > 10)
				continue;
			/* prefer the tick count asked for, then the tighter span */
			score = fabs(n - target) + (hi - lo - (max - min)) / (max - min);
			if (score < best_score) {
				best_score = score;
				t->lo = lo;
				t->hi = hi;
				t->step = step;
				t->n = (size_t)n;
				t->decimals = e < 0 ? -e : 0;
				t->first = lo;
			}
		}
	}
	return t->n ? 0 : -1;
}

int ap_ticks_log(double min, double max, struct ap_ticks *t)
{
	double d0, d1, per;

	memset(t, 0, sizeof *t);
	if (!isfinite(min) || !isfinite(max) || !(min > 0) || !(max > min))
		return -1;
	d0 = floor(log10(min) + 1e-9);
	d1 = ceil(log10(max) - 1e-9);
	if (d1 <= d0)
		d1 = d0 + 1;
	per = ceil((d1 - d0) / 9); /* at most 10 labelled decades */
	d0 = floor(d0 / per) * per;
	d1 = ceil(d1 / per) * per;
	t->log = 1;
	t->step = per;
	t->lo = pow(10, d0);
	t->hi = pow(10, d1);
	t->n = (size_t)((d1 - d0) / per + 0.5) + 1;
	t->first = t->lo;
	return 0;
}

/* The ticks of 't' inside [lo, hi] on its grid (multiples of the step, in decades on a
 * log axis): the first one and how many. */
static void ticks_inside(const struct ap_ticks *t, double lo, double hi, double *first, size_t *n)
{
	double a = t->log ? log10(lo) : lo, b = t->log ? log10(hi) : hi;
	double k0 = ceil(a / t->step - 1e-9), k1 = floor(b / t->step + 1e-9);

	*first = t->log ? pow(10, k0 * t->step) : k0 * t->step;
	*n = k1 >= k0 ? (size_t)(k1 - k0 + 0.5) + 1 : 0;
}

void ap_ticks_fit(struct ap_ticks *t, double min, double max, double slack_lo, double slack_hi)
{
	double span, lo = t->lo, hi = t->hi, first, step, mant;
	size_t n;

	if (t->n == 0 || !(max > min) || (t->log && !(min > 0)))
		return;
	span = t->log ? log10(max / min) : max - min;
	/* and never a whole decade of room (ticks every few decades can leave more) */
	if ((t->log ? log10(min / t->lo) : min - t->lo) > slack_lo * span || (t->log && log10(min / t->lo) >= 1))
		lo = min;
	if ((t->log ? log10(t->hi / max) : t->hi - max) > slack_hi * span || (t->log && log10(t->hi / max) >= 1))
		hi = max;
	ticks_inside(t, lo, hi, &first, &n);
	if (t->log && n < 2)
		return; /* a decade of room beats an axis with one label */
	t->lo = lo;
	t->hi = hi;
	t->first = first;
	t->n = n;
	if (t->log || n >= 5)
		return;
	/* the next finer step of 1, 2, 5 x 10^k: 5 -> 2, 2 -> 1, 1 -> 0.5 */
	mant = t->step / pow(10, floor(log10(t->step) + 1e-9));
	step = t->step / (fabs(mant - 5) < 1e-6 ? 2.5 : 2);
	{
		struct ap_ticks finer = *t;

		finer.step = step;
		ticks_inside(&finer, lo, hi, &first, &n);
		if (n <= 8) {
			t->step = step;
			t->first = first;
			t->n = n;
			t->decimals = step < 1 ? (int)ceil(-log10(step) - 1e-9) : 0;
		}
	}
}

int ap_ticks_coarsen(struct ap_ticks *t)
{
	struct ap_ticks c = *t;
	double mant;

	if (t->n == 0)
		return -1;
	if (t->log) {
		c.step = t->step + 1;
	} else {
		mant = t->step / pow(10, floor(log10(t->step) + 1e-9));
		c.step = t->step * (fabs(mant - 2) < 1e-6 ? 2.5 : 2);
		c.decimals = c.step < 1 ? (int)ceil(-log10(c.step) - 1e-9) : 0;
	}
	ticks_inside(&c, c.lo, c.hi, &c.first, &c.n);
	if (c.n < 2)
		return -1;
	*t = c;
	return 0;
}

double ap_ticks_value(const struct ap_ticks *t, size_t i)
{
	if (t->log)
		return pow(10, log10(t->first) + (double)i * t->step);
	return t->first + (double)i * t->step;
}

void ap_ticks_label(const struct ap_ticks *t, double x, char *buf, size_t size)
{
	static const char *const sup[] = { "\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
	                                   "\u2075", "\u2076", "\u2077", "\u2078", "\u2079" };
	char digits[16];
	size_t used;
	int e, i;

	if (!t->log) {
		if (fabs(x) < t->step * 1e-9)
			x = 0; /* no "-0" */
		snprintf(buf, size, "%s%.*f", x < 0 ? "\u2212" : "", t->decimals, fabs(x));
		return;
	}
	e = (int)floor(log10(x) + 0.5);
	snprintf(digits, sizeof digits, "%d", e < 0 ? -e : e);
	snprintf(buf, size, "10%s", e < 0 ? "\u207b" : "");
	used = strlen(buf);
	for (i = 0; digits[i] && used + 4 < size; i++) {
		snprintf(buf + used, size - used, "%s", sup[digits[i] - '0']);
		used = strlen(buf);
	}
}

int ap_fit_line(const double *x, const double *y, size_t n, double *a, double *b, double *r2)
{
	double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, m = 0, dx, dy;
	size_t i;

	for (i = 0; i < n; i++)
		if (isfinite(x[i]) && isfinite(y[i])) {
			sx += x[i];
			sy += y[i];
			m++;
		}
	if (m < 2)
		return -1;
	sx /= m;
	sy /= m;
	for (i = 0; i < n; i++)
		if (isfinite(x[i]) && isfinite(y[i])) {
			dx = x[i] - sx;
			dy = y[i] - sy;
			sxx += dx * dx;
			sxy += dx * dy;
			syy += dy * dy;
		}
	if (!(sxx > 0))
		return -1;
	*b = sxy / sxx;
	*a = sy - *b * sx;
	if (r2)
		*r2 = syy > 0 ? sxy * sxy / (sxx * syy) : 1;
	return 0;
}
