/* stats.h: the statistics a dispersion reports (issue 12): sample moments, percentiles
 * with bootstrap confidence intervals, distribution-free one-sided tolerance bounds
 * (Wilks), and binomial proportion intervals (Wilson, Clopper-Pearson), with the sample
 * sizes they need. Pure functions; no I/O. */
#ifndef AP_STATS_H
#define AP_STATS_H

#include <stddef.h>
#include <stdint.h>

/* The percentiles a summary gives, in this order. */
#define AP_STATS_NP 5
extern const double ap_stats_p[AP_STATS_NP]; /* 0.01, 0.05, 0.50, 0.95, 0.99 */

/* The p-quantile (p in [0, 1]) of the 'n' sorted values (Hyndman & Fan type 7, R's
 * default: linear between order statistics); NAN for n = 0. */
double ap_quantile_sorted(const double *sorted, size_t n, double p);

struct ap_summary {
	size_t n;                         /* finite values summarised */
	double mean, sd, min, max;        /* sd with n - 1 */
	double q[AP_STATS_NP];            /* the percentiles ap_stats_p */
	double q_lo[AP_STATS_NP], q_hi[AP_STATS_NP]; /* their 95 % bootstrap intervals
	                                     (percentile method, 'boot' resamples drawn with
	                                     Philox keyed by 'seed': reproducible) */
	double wilks_lo5, wilks_hi95;     /* one-sided 95 %-confidence bounds on P5 (below it)
	                                     and P95 (above it) from order statistics; NAN when
	                                     n < 59 (too few samples for any) */
	size_t wilks_lo5_rank;            /* the 1-based order statistic used for wilks_lo5 */
};

/* Summarise 'x' ('n' values; NANs skipped), 'boot' bootstrap resamples (0: no intervals,
 * NAN), keyed by 'seed'. 'work' holds n doubles of scratch (or NULL: allocated); on
 * return its first s->n hold the values without their NANs, sorted. Returns 0, -1 out
 * of memory. */
int ap_summary_compute(const double *x, size_t n, size_t boot, uint64_t seed, double *work, struct ap_summary *s);

/* Wilks: the smallest n whose r-th smallest value bounds the q-quantile from below with
 * confidence 'conf': P(Binomial(n, q) >= r) >= conf (r = 1: n >= log(1 - conf) / log(1 - q):
 * 59 for q = 0.05, conf 0.95; r = 2: 93). 0 if none below 10^9. */
size_t ap_wilks_n(double q, double conf, unsigned r);

/* The largest rank r (1-based) such that the r-th smallest of n values bounds the
 * q-quantile from below with confidence 'conf'; 0 if n is too small for any. */
size_t ap_wilks_rank(size_t n, double q, double conf);

/* The binomial proportion k / n's two-sided interval at confidence 'conf': Wilson's score
 * interval and the exact Clopper-Pearson one (beta quantiles). n = 0: [0, 1]. */
void ap_wilson(size_t k, size_t n, double conf, double *lo, double *hi);
void ap_clopper_pearson(size_t k, size_t n, double conf, double *lo, double *hi);

/* The sample size planner for a proportion near 'p' known to +-'half_width' at 'conf'
 * (the normal approximation, z^2 p (1 - p) / w^2, rounded up; 0 for a bad argument). For
 * the q-quantile's lower Wilks bound at 'conf', ap_wilks_n(q, conf, 1). */
size_t ap_plan_proportion(double p, double half_width, double conf);

/* The regularised incomplete beta function I_x(a, b) (continued fraction, Lentz), and
 * its inverse in x: what Clopper-Pearson needs. */
double ap_beta_inc(double a, double b, double x);
double ap_beta_inc_inv(double a, double b, double p);

/* Standardized regression coefficients of 'y' on the 'p' inputs x[k] ('n' samples each;
 * samples with any NAN left out): the least-squares slopes b_k of y on all inputs at
 * once, scaled by sd(x_k) / sd(y), so each says how many standard deviations y moves per
 * standard deviation of that input, the others held; '*r2' the fit's R^2 (how much of y's
 * variance the linear model explains: near 1, the SRCs' squares share it out). Returns 0,
 * or -1 (everything NAN) for fewer than p + 2 samples, a constant y or input, or inputs
 * that move together. */
int ap_src(const double *const *x, size_t p, const double *y, size_t n, double *src, double *r2);

/* The same from the centred cross products: 'a' holds p rows of p + 1, row j the sums
 * over the samples of (x_j - mean x_j)(x_k - mean x_k) for k <= j (the rest of the row up
 * to column p - 1 is filled here) and, in column p, (x_j - mean x_j)(y - mean y); 'syy'
 * the sum of (y - mean y)^2. 'a' is overwritten. What ap_src solves, for sums streamed
 * sample by sample (no sample count check here: the caller's). */
int ap_src_solve(size_t p, double *a, double syy, double *src, double *r2);

/* A column of 'n' doubles read in passes: 'read' puts the values from 'pos' (at most
 * 'max' of them) into 'buf' and returns how many, 0 on a read error. */
struct ap_column {
	size_t n;
	size_t (*read)(void *user, size_t pos, double *buf, size_t max);
	void *user;
};

/* The order statistics at the 0-based ranks 'rank' ('nr' of them, each below the count
 * of the column's values that are not NAN) of the non-NAN values of 'c', into 'out': the
 * values a sort would put there, exactly, found by passes over the column with a fixed
 * histogram of keys (an order-preserving map of the doubles to 64-bit integers, 1024
 * bins a pass, then the last 4096 candidates sorted): memory O(nr), not O(n); a few
 * passes (each cuts a window's keys by 1024). Returns 0, -1 out of memory, a read error
 * or a rank beyond the values. */
int ap_select_ranks(const struct ap_column *c, const size_t *rank, size_t nr, double *out);

/* The exact bootstrap distribution of the r-th smallest (1-based) of a resample of 'm'
 * sorted values x_(1) <= ... <= x_(m): P*(X*_(r) <= x_(i)) = P(Binomial(m, i/m) >= r)
 * (the resample has r or more values at or below x_(i)). The smallest i (1..m) at which
 * that probability reaches 'prob' (so x_(i) is the distribution's 'prob'-quantile); 0
 * for a bad argument. */
size_t ap_boot_os_index(size_t m, size_t r, double prob);

#endif
