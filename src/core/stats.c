/* stats.c: the dispersion's statistics: moments, type-7 percentiles with percentile
 * bootstrap intervals, Wilks order-statistic bounds, binomial proportion intervals and the
 * regularised incomplete beta function they rest on. Pure functions; no I/O. */
#include <config.h>

#include <float.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rng.h"
#include "stats.h"

const double ap_stats_p[AP_STATS_NP] = { 0.01, 0.05, 0.50, 0.95, 0.99 };

double ap_quantile_sorted(const double *sorted, size_t n, double p)
{
	double h, f;
	size_t j;

	if (n == 0 || !(p >= 0 && p <= 1))
		return NAN;
	h = (double)(n - 1) * p;
	j = (size_t)h;
	if (j >= n - 1)
		return sorted[n - 1];
	f = h - (double)j;
	return sorted[j] + f * (sorted[j + 1] - sorted[j]);
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* --- the incomplete beta function -------------------------------------------------- */

/* log of x^a (1 - x)^b / B(a, b) */
static double beta_log_front(double a, double b, double x)
{
	return lgamma(a + b) - lgamma(a) - lgamma(b) + a * log(x) + b * log1p(-x);
}

/* The continued fraction for I_x(a, b) (modified Lentz; converges fast for
 * x < (a + 1) / (a + b + 2)). */
static double beta_cf(double a, double b, double x)
{
	const double tiny = 1e-300;
	double c = 1, d = 1 - (a + b) * x / (a + 1), h, num, delta;

	d = fabs(d) < tiny ? 1 / tiny : 1 / d;
	h = d;
	for (int m = 1; m < 100000; m++) {
		for (int odd = 0; odd < 2; odd++) {
			if (!odd)
				num = m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
			else
				num = -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
			d = 1 + num * d;
			d = fabs(d) < tiny ? 1 / tiny : 1 / d;
			c = 1 + num / c;
			if (fabs(c) < tiny)
				c = tiny;
			delta = c * d;
			h *= delta;
		}
		if (fabs(delta - 1) < 1e-15)
			break;
	}
	return h;
}

double ap_beta_inc(double a, double b, double x)
{
	if (!(a > 0 && b > 0 && x >= 0 && x <= 1))
		return NAN;
	if (x == 0 || x == 1)
		return x;
	if (x < (a + 1) / (a + b + 2))
		return exp(beta_log_front(a, b, x)) * beta_cf(a, b, x) / a;
	return 1 - exp(beta_log_front(b, a, 1 - x)) * beta_cf(b, a, 1 - x) / b;
}

/* Newton on I_x(a, b) = p, kept inside a bracket that shrinks each step (bisection when
 * Newton would leave it), so it cannot diverge; I is increasing in x. */
double ap_beta_inc_inv(double a, double b, double p)
{
	double lo = 0, hi = 1, x, f, dens, nx;

	if (!(a > 0 && b > 0 && p >= 0 && p <= 1))
		return NAN;
	if (p == 0 || p == 1)
		return p;
	x = a / (a + b);
	for (int it = 0; it < 400; it++) {
		f = ap_beta_inc(a, b, x) - p;
		if (f == 0)
			return x;
		if (f < 0)
			lo = x;
		else
			hi = x;
		dens = exp(lgamma(a + b) - lgamma(a) - lgamma(b) + (a - 1) * log(x) + (b - 1) * log1p(-x));
		nx = dens > 0 ? x - f / dens : NAN;
		if (!(nx > lo && nx < hi))
			nx = 0.5 * (lo + hi);
		if (fabs(nx - x) <= 4 * DBL_EPSILON * x || hi - lo <= DBL_MIN)
			return nx;
		x = nx;
	}
	return x;
}

/* --- Wilks ---------------------------------------------------------------------------- */

/* P(Binomial(n, q) >= r) = I_q(r, n - r + 1). */
static double binom_tail(size_t n, double q, size_t r)
{
	if (r == 0)
		return 1;
	if (r > n)
		return 0;
	return ap_beta_inc((double)r, (double)(n - r + 1), q);
}

size_t ap_wilks_n(double q, double conf, unsigned r)
{
	size_t lo, hi = r, mid;

	if (r == 0 || !(q > 0 && q < 1) || !(conf > 0 && conf < 1))
		return 0;
	/* The tail grows with n: double until it holds, then bisect (lo fails, hi holds). */
	while (binom_tail(hi, q, r) < conf) {
		if (hi > 1000000000 / 2)
			return 0;
		hi *= 2;
	}
	lo = hi / 2;
	if (lo < r || binom_tail(lo, q, r) >= conf)
		lo = r - 1;
	while (hi - lo > 1) {
		mid = lo + (hi - lo) / 2;
		if (binom_tail(mid, q, r) >= conf)
			hi = mid;
		else
			lo = mid;
	}
	return hi > 1000000000 ? 0 : hi;
}

size_t ap_wilks_rank(size_t n, double q, double conf)
{
	size_t lo = 0, hi = n + 1, mid; /* the tail holds at lo (rank 0), fails at hi */

	if (!(q > 0 && q < 1) || !(conf > 0 && conf < 1) || n == 0)
		return 0;
	while (hi - lo > 1) {
		mid = lo + (hi - lo) / 2;
		if (binom_tail(n, q, mid) >= conf)
			lo = mid;
		else
			hi = mid;
	}
	return lo;
}

/* --- proportions ---------------------------------------------------------------------- */

static double two_sided_z(double conf)
{
	return ap_norm_quantile(1 - 0.5 * (1 - conf));
}

void ap_wilson(size_t k, size_t n, double conf, double *lo, double *hi)
{
	double z, z2, nn, ph, den, mid, half;

	if (n == 0 || k > n) {
		*lo = 0, *hi = 1;
		return;
	}
	z = two_sided_z(conf);
	z2 = z * z;
	nn = (double)n;
	ph = (double)k / nn;
	den = 1 + z2 / nn;
	mid = (ph + z2 / (2 * nn)) / den;
	half = z * sqrt(ph * (1 - ph) / nn + z2 / (4 * nn * nn)) / den;
	*lo = fmax(0, mid - half);
	*hi = fmin(1, mid + half);
}

void ap_clopper_pearson(size_t k, size_t n, double conf, double *lo, double *hi)
{
	double alpha = 1 - conf, kk = (double)k, nn = (double)n;

	if (n == 0 || k > n) {
		*lo = 0, *hi = 1;
		return;
	}
	*lo = k == 0 ? 0 : ap_beta_inc_inv(kk, nn - kk + 1, 0.5 * alpha);
	*hi = k == n ? 1 : ap_beta_inc_inv(kk + 1, nn - kk, 1 - 0.5 * alpha);
}

size_t ap_plan_proportion(double p, double half_width, double conf)
{
	double z, m;

	if (!(p >= 0 && p <= 1) || !(half_width > 0) || !(conf > 0 && conf < 1))
		return 0;
	z = two_sided_z(conf);
	m = ceil(z * z * p * (1 - p) / (half_width * half_width));
	return m < 1 ? 1 : m > 1e18 ? 0 : (size_t)m;
}

/* --- the summary ---------------------------------------------------------------------- */

/* One bootstrap resample of the 'n' sorted values, as multiplicities 'count' (a resample
 * of sorted values is sorted once its counts are known: no sort per resample), and its
 * AP_STATS_NP percentiles into 'out'. Resample 'b' draws index i with the uniform
 * (seed, b, tag ^ (i >> 32), i mod 2^32). */
static void boot_percentiles(const double *sorted, size_t n, uint32_t *count, uint64_t seed,
                             uint64_t b, uint64_t tag, double *out)
{
	size_t j = 0, cum, lo, t;
	double h;

	memset(count, 0, n * sizeof *count);
	for (size_t i = 0; i < n; i++) {
		t = (size_t)(ap_rng_uniform(seed, b, tag ^ (uint64_t)i >> 32, (uint32_t)i) * (double)n);
		count[t < n ? t : n - 1]++;
	}
	cum = count[0];
	for (int k = 0; k < AP_STATS_NP; k++) {
		double v[2];

		h = (double)(n - 1) * ap_stats_p[k];
		lo = (size_t)h;
		for (int e = 0; e < 2; e++) {
			t = lo + (size_t)e < n ? lo + (size_t)e : n - 1; /* the t-th (0-based) of the resample */
			while (cum <= t)
				cum += count[++j];
			v[e] = sorted[j];
		}
		out[k] = v[0] + (h - (double)lo) * (v[1] - v[0]);
	}
}

/* The percentile intervals from 'boot' resamples; -1 out of memory. */
static int bootstrap(const double *sorted, size_t n, size_t boot, uint64_t seed, struct ap_summary *s)
{
	uint32_t *count = NULL;
	double *v = NULL, row[AP_STATS_NP];
	uint64_t tag = ap_rng_name_hash("stats.bootstrap");
	int rc = -1;

	if (n > UINT32_MAX || boot > SIZE_MAX / AP_STATS_NP / sizeof *v)
		goto out; /* counts are 32-bit; the sizes would overflow */
	count = malloc(n * sizeof *count);
	v = malloc(boot * AP_STATS_NP * sizeof *v);
	if (!count || !v)
		goto out;
	for (size_t b = 0; b < boot; b++) {
		boot_percentiles(sorted, n, count, seed, b, tag, row);
		for (int k = 0; k < AP_STATS_NP; k++)
			v[(size_t)k * boot + b] = row[k];
	}
	for (int k = 0; k < AP_STATS_NP; k++) {
		double *col = v + (size_t)k * boot;

		qsort(col, boot, sizeof *col, cmp_double);
		s->q_lo[k] = ap_quantile_sorted(col, boot, 0.025);
		s->q_hi[k] = ap_quantile_sorted(col, boot, 0.975);
	}
	rc = 0;
out:
	free(count);
	free(v);
	return rc;
}

/* The mean is summed from the first finite value, x0 + sum (x - x0) / n, so that equal
 * values (a dispersion without spread) have exactly their value as mean and 0 as sd, and
 * large equal-ish values lose no digits; column_moments (dispersion.c) does the same. */
static void moments(const double *x, size_t n, struct ap_summary *s)
{
	double sum = 0, ss = 0, x0 = 0;
	size_t i;

	for (i = 0; i < n && !isfinite(x[i]); i++)
		;
	if (i < n)
		x0 = x[i];
	for (i = 0; i < n; i++)
		sum += x[i] - x0;
	s->mean = x0 + sum / (double)n;
	for (i = 0; i < n; i++)
		ss += (x[i] - s->mean) * (x[i] - s->mean);
	s->sd = n > 1 ? sqrt(ss / (double)(n - 1)) : NAN;
}

int ap_summary_compute(const double *x, size_t n, size_t boot, uint64_t seed, double *work, struct ap_summary *s)
{
	double *buf = work ? work : malloc((n ? n : 1) * sizeof *buf);
	size_t m = 0, r;
	int rc = 0;

	if (!buf)
		return -1;
	for (size_t i = 0; i < n; i++)
		if (!isnan(x[i]))
			buf[m++] = x[i];
	qsort(buf, m, sizeof *buf, cmp_double);
	s->n = m;
	s->mean = s->sd = s->min = s->max = s->wilks_lo5 = s->wilks_hi95 = NAN;
	s->wilks_lo5_rank = 0;
	for (int k = 0; k < AP_STATS_NP; k++)
		s->q[k] = s->q_lo[k] = s->q_hi[k] = NAN;
	if (m == 0)
		goto out;
	moments(buf, m, s);
	s->min = buf[0];
	s->max = buf[m - 1];
	for (int k = 0; k < AP_STATS_NP; k++)
		s->q[k] = ap_quantile_sorted(buf, m, ap_stats_p[k]);
	r = ap_wilks_rank(m, 0.05, 0.95);
	if (r > 0) {
		/* The r-th smallest bounds P5 from below; by symmetry the r-th largest bounds P95
		 * from above with the same confidence. */
		s->wilks_lo5 = buf[r - 1];
		s->wilks_hi95 = buf[m - r];
		s->wilks_lo5_rank = r;
	}
	if (boot > 0)
		rc = bootstrap(buf, m, boot, seed, s);
out:
	if (!work)
		free(buf);
	return rc;
}

/* --- standardized regression coefficients ---------------------------------------------- */

int ap_src_solve(size_t p, double *a, double syy, double *src, double *r2)
{
	double *sd = NULL, *r = NULL, sy = sqrt(syy);
	size_t i, j, k, q = p + 1;
	int rc = -1;

	for (k = 0; k < p; k++)
		src[k] = NAN;
	*r2 = NAN;
	if (p == 0 || !(sd = calloc(p, sizeof *sd)) || !(r = calloc(p, sizeof *r)))
		goto out;
	for (j = 0; j < p; j++) {
		for (k = 0; k < j; k++)
			a[k * q + j] = a[j * q + k];
		r[j] = a[j * q + p];
	}
	for (k = 0; k < p; k++)
		sd[k] = sqrt(a[k * q + k]);
	if (!(sy > 0))
		goto out;
	for (k = 0; k < p; k++)
		if (!(sd[k] > 0))
			goto out;
	/* to correlations, then Gaussian elimination with partial pivoting: R beta = r */
	for (j = 0; j < p; j++) {
		for (k = 0; k < p; k++)
			a[j * q + k] /= sd[j] * sd[k];
		a[j * q + p] /= sd[j] * sy;
	}
	for (k = 0; k < p; k++) {
		size_t piv = k;

		for (j = k + 1; j < p; j++)
			if (fabs(a[j * q + k]) > fabs(a[piv * q + k]))
				piv = j;
		if (!(fabs(a[piv * q + k]) > 1e-12))
			goto out; /* two inputs move together: no unique coefficients */
		if (piv != k)
			for (j = 0; j < q; j++) {
				double t = a[k * q + j];

				a[k * q + j] = a[piv * q + j], a[piv * q + j] = t;
			}
		for (j = k + 1; j < p; j++) {
			double f = a[j * q + k] / a[k * q + k];

			for (i = k; i < q; i++)
				a[j * q + i] -= f * a[k * q + i];
		}
	}
	for (k = p; k-- > 0;) {
		double s = a[k * q + p];

		for (j = k + 1; j < p; j++)
			s -= a[k * q + j] * src[j];
		src[k] = s / a[k * q + k];
	}
	rc = 0;
out:
	if (rc == 0) {
		/* R^2 = beta . r, with r the inputs' correlations with y (from the cross products
		 * kept before the reduction) */
		double t = 0;

		for (k = 0; k < p; k++)
			t += src[k] * r[k] / (sd[k] * sy);
		*r2 = t;
	} else {
		for (k = 0; k < p; k++)
			src[k] = NAN;
	}
	free(sd), free(r);
	return rc;
}

/* Sample i has a finite y and finite inputs. */
static int row_ok(const double *const *x, size_t p, const double *y, size_t i)
{
	size_t k;

	if (!isfinite(y[i]))
		return 0;
	for (k = 0; k < p; k++)
		if (!isfinite(x[k][i]))
			return 0;
	return 1;
}

int ap_src(const double *const *x, size_t p, const double *y, size_t n, double *src, double *r2)
{
	double *a = NULL, *m = NULL, my = 0, sy = 0;
	size_t i, j, k, used = 0, q = p + 1;
	int rc = -1;

	for (k = 0; k < p; k++)
		src[k] = NAN;
	*r2 = NAN;
	if (p == 0 || !(a = calloc(p * q, sizeof *a)) || !(m = calloc(p, sizeof *m)))
		goto out;
	/* means over the samples with a finite y and finite inputs */
	for (i = 0; i < n; i++) {
		if (!row_ok(x, p, y, i))
			continue;
		used++;
		my += y[i];
		for (k = 0; k < p; k++)
			m[k] += x[k][i];
	}
	if (used < p + 2)
		goto out;
	my /= (double)used;
	for (k = 0; k < p; k++)
		m[k] /= (double)used;
	/* the centred cross products: [Sxx | Sxy] */
	for (i = 0; i < n; i++) {
		if (!row_ok(x, p, y, i))
			continue;
		sy += (y[i] - my) * (y[i] - my);
		for (j = 0; j < p; j++) {
			double dj = x[j][i] - m[j];

			for (k = 0; k <= j; k++)
				a[j * q + k] += dj * (x[k][i] - m[k]);
			a[j * q + p] += dj * (y[i] - my);
		}
	}
	rc = ap_src_solve(p, a, sy, src, r2);
out:
	free(a), free(m);
	return rc;
}

/* --- order statistics by selection --------------------------------------------------------- */

/* An order-preserving map of the doubles (but NAN) to the unsigned integers, and back. */
static uint64_t dkey(double x)
{
	uint64_t u;

	memcpy(&u, &x, sizeof u);
	return u >> 63 ? ~u : u | 0x8000000000000000ULL;
}

static double dval(uint64_t k)
{
	uint64_t u = k >> 63 ? k ^ 0x8000000000000000ULL : ~k;
	double x;

	memcpy(&x, &u, sizeof x);
	return x;
}

#define SEL_BINS 1024
#define SEL_COLLECT 4096
#define SEL_CHUNK 8192

struct sel_target {
	size_t r, below, count;   /* the rank; the values below the window; in it (SIZE_MAX: unknown) */
	uint64_t lo, hi;          /* the window of keys */
	int done;
	size_t *hist;             /* SEL_BINS counts, then the bins' smallest and largest keys */
	uint64_t *bmin, *bmax;
	double *buf;              /* collect: the window's values */
	size_t nbuf;
};

int ap_select_ranks(const struct ap_column *c, const size_t *rank, size_t nr, double *out)
{
	struct sel_target *t = calloc(nr ? nr : 1, sizeof *t);
	double *chunk = malloc(SEL_CHUNK * sizeof *chunk);
	size_t i, k, left = nr;
	int rc = -1;

	if (!t || !chunk)
		goto out;
	for (k = 0; k < nr; k++) {
		t[k] = (struct sel_target){ rank[k], 0, SIZE_MAX, 0, UINT64_MAX, 0, NULL, NULL, NULL, NULL, 0 };
		out[k] = NAN;
		if (!(t[k].hist = malloc(SEL_BINS * sizeof *t[k].hist)) ||
		    !(t[k].bmin = malloc(2 * SEL_BINS * sizeof *t[k].bmin)) ||
		    !(t[k].buf = malloc(SEL_COLLECT * sizeof *t[k].buf)))
			goto out;
		t[k].bmax = t[k].bmin + SEL_BINS;
	}
	while (left > 0) {
		size_t pos = 0, got;

		for (k = 0; k < nr; k++) { /* ready the pass */
			t[k].nbuf = 0;
			if (!t[k].done && t[k].count > SEL_COLLECT)
				for (i = 0; i < SEL_BINS; i++)
					t[k].hist[i] = 0, t[k].bmin[i] = UINT64_MAX, t[k].bmax[i] = 0;
		}
		while (pos < c->n) {
			if ((got = c->read(c->user, pos, chunk, c->n - pos < SEL_CHUNK ? c->n - pos : SEL_CHUNK)) == 0)
				goto out;
			for (i = 0; i < got; i++) {
				uint64_t key;

				if (isnan(chunk[i]))
					continue;
				key = dkey(chunk[i]);
				for (k = 0; k < nr; k++) {
					struct sel_target *g = &t[k];

					if (g->done || key < g->lo || key > g->hi)
						continue;
					if (g->count <= SEL_COLLECT) {
						g->buf[g->nbuf++] = chunk[i];
					} else {
						size_t b = (size_t)((key - g->lo) / ((g->hi - g->lo) / SEL_BINS + 1));

						g->hist[b]++;
						if (key < g->bmin[b])
							g->bmin[b] = key;
						if (key > g->bmax[b])
							g->bmax[b] = key;
					}
				}
			}
			pos += got;
		}
		for (k = 0; k < nr; k++) {
			struct sel_target *g = &t[k];
			size_t b, cum = g->below;

			if (g->done)
				continue;
			if (g->count <= SEL_COLLECT) {
				if (g->nbuf != g->count || g->r < g->below || g->r - g->below >= g->nbuf)
					goto out; /* the column changed under us */
				qsort(g->buf, g->nbuf, sizeof *g->buf, cmp_double);
				out[k] = g->buf[g->r - g->below];
				g->done = 1, left--;
				continue;
			}
			for (b = 0; b < SEL_BINS && cum + g->hist[b] <= g->r; b++)
				cum += g->hist[b];
			if (b == SEL_BINS)
				goto out; /* a rank beyond the values */
			g->below = cum;
			g->count = g->hist[b];
			g->lo = g->bmin[b];
			g->hi = g->bmax[b];
			if (g->lo == g->hi) {
				out[k] = dval(g->lo);
				g->done = 1, left--;
			}
		}
	}
	rc = 0;
out:
	for (k = 0; t && k < nr; k++)
		free(t[k].hist), free(t[k].bmin), free(t[k].buf);
	free(t);
	free(chunk);
	return rc;
}

size_t ap_boot_os_index(size_t m, size_t r, double prob)
{
	size_t lo = 0, hi = m; /* the probability fails at lo (or lo = 0) and holds at hi */

	if (m == 0 || r == 0 || r > m)
		return 0;
	while (hi - lo > 1) {
		size_t mid = lo + (hi - lo) / 2;

		if (binom_tail(m, (double)mid / (double)m, r) >= prob)
			hi = mid;
		else
			lo = mid;
	}
	return hi;
}
