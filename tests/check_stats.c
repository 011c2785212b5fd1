/* check_stats.c: the dispersion's statistics against hand calculations and closed forms:
 * type-7 quantiles, the summary (moments, percentiles, bootstrap intervals, Wilks bounds),
 * the Wilks sample sizes and ranks, the incomplete beta function and its inverse, the
 * Wilson and Clopper-Pearson intervals and the proportion planner. */
#include <config.h>

#include <string.h>

#include "rng.h"
#include "stats.h"
#include "testutil.h"

START_TEST(test_quantile_type7)
{
	static const double x[] = { 1, 2, 3, 4 }, y[] = { 10, 20, 30, 40, 50 };

	/* h = (n - 1) p; x[floor h] + frac(h) (x[floor h + 1] - x[floor h]), by hand: */
	tu_assert_abs(ap_quantile_sorted(x, 4, 0.25), 1.75, 1e-15); /* h = 0.75 */
	tu_assert_abs(ap_quantile_sorted(x, 4, 0.5), 2.5, 1e-15);   /* h = 1.5 */
	tu_assert_abs(ap_quantile_sorted(x, 4, 0.9), 3.7, 1e-15);   /* h = 2.7 */
	ck_assert(ap_quantile_sorted(x, 4, 0) == 1 && ap_quantile_sorted(x, 4, 1) == 4);
	tu_assert_abs(ap_quantile_sorted(y, 5, 0.1), 14, 1e-14);    /* h = 0.4 */
	ck_assert(ap_quantile_sorted(y, 5, 0.75) == 40);            /* h = 3 exactly */
	ck_assert(ap_quantile_sorted(y, 1, 0.3) == 10);
	ck_assert(isnan(ap_quantile_sorted(y, 0, 0.5)));
	ck_assert(isnan(ap_quantile_sorted(y, 5, 1.5)) && isnan(ap_quantile_sorted(y, 5, NAN)));
}
END_TEST

START_TEST(test_summary_small)
{
	static const double x[] = { 3, 1, NAN, 2, 4 };
	double work[5];
	struct ap_summary s, t;

	ck_assert_int_eq(ap_summary_compute(x, 5, 0, 1, NULL, &s), 0);
	ck_assert_int_eq(s.n, 4);
	/* mean 2.5; sd = sqrt((2.25 + 0.25 + 0.25 + 2.25) / 3) = sqrt(5/3) */
	tu_assert_abs(s.mean, 2.5, 1e-15);
	tu_assert_rel(s.sd, sqrt(5.0 / 3), 1e-15);
	ck_assert(s.min == 1 && s.max == 4);
	tu_assert_abs(s.q[0], 1.03, 1e-15); /* P1: h = 3 x 0.01 */
	tu_assert_abs(s.q[2], 2.5, 1e-15);
	tu_assert_abs(s.q[4], 3.97, 1e-15);
	ck_assert(isnan(s.wilks_lo5) && isnan(s.wilks_hi95) && s.wilks_lo5_rank == 0);
	for (int k = 0; k < AP_STATS_NP; k++)
		ck_assert(isnan(s.q_lo[k]) && isnan(s.q_hi[k]));
	/* The caller's scratch gives the same; the input is not touched. */
	ck_assert_int_eq(ap_summary_compute(x, 5, 0, 1, work, &t), 0);
	ck_assert(t.mean == s.mean && t.sd == s.sd && t.q[1] == s.q[1]);
	ck_assert(x[0] == 3 && isnan(x[2]));
	/* Nothing finite: n = 0 and NANs. */
	double none[2] = { NAN, NAN };
	ck_assert_int_eq(ap_summary_compute(none, 2, 100, 1, NULL, &s), 0);
	ck_assert(s.n == 0 && isnan(s.mean) && isnan(s.q[2]) && isnan(s.q_lo[2]));
	/* One value: no SD; its bootstrap intervals are that value. */
	ck_assert_int_eq(ap_summary_compute(x, 1, 50, 1, NULL, &s), 0);
	ck_assert(s.n == 1 && s.mean == 3 && isnan(s.sd) && s.q_lo[0] == 3 && s.q_hi[4] == 3);
}
END_TEST

/* P(Binomial(n, q) >= r), summed term by term (no beta function). */
static double binom_tail_sum(unsigned n, double q, unsigned r)
{
	double pmf = pow(1 - q, n), below = 0;

	for (unsigned i = 0; i < r; i++) {
		below += pmf;
		pmf *= (double)(n - i) / (i + 1) * q / (1 - q);
	}
	return 1 - below;
}

START_TEST(test_wilks_n)
{
	/* r = 1: n >= log(1 - conf) / log(1 - q), rounded up. */
	ck_assert_int_eq(ap_wilks_n(0.05, 0.95, 1), (size_t)ceil(log(0.05) / log(0.95)));
	ck_assert_int_eq(ap_wilks_n(0.05, 0.95, 1), 59);
	ck_assert_int_eq(ap_wilks_n(0.01, 0.95, 1), (size_t)ceil(log(0.05) / log(0.99)));
	ck_assert_int_eq(ap_wilks_n(0.01, 0.95, 1), 299);
	/* r = 2: 1 - (1 - q)^n - n q (1 - q)^(n - 1) >= conf first at n = 93 (92 gives 0.9479). */
	ck_assert_int_eq(ap_wilks_n(0.05, 0.95, 2), 93);
	ck_assert(1 - pow(0.95, 93) - 93 * 0.05 * pow(0.95, 92) >= 0.95);
	ck_assert(1 - pow(0.95, 92) - 92 * 0.05 * pow(0.95, 91) < 0.95);
	/* Any r, against the term-by-term tail: the smallest n that holds. */
	for (unsigned r = 1; r <= 6; r++) {
		size_t n = ap_wilks_n(0.05, 0.99, r);

		ck_assert_msg(binom_tail_sum((unsigned)n, 0.05, r) >= 0.99, "r %u: n %zu fails", r, n);
		ck_assert_msg(binom_tail_sum((unsigned)n - 1, 0.05, r) < 0.99, "r %u: n %zu not the least", r, n);
	}
	ck_assert_int_eq(ap_wilks_n(0.05, 0.95, 0), 0);
	ck_assert_int_eq(ap_wilks_n(0, 0.95, 1), 0);
	ck_assert_int_eq(ap_wilks_n(0.05, 1, 1), 0);
	ck_assert_int_eq(ap_wilks_n(1e-12, 0.95, 1), 0); /* about 3e12: none below 10^9 */
}
END_TEST

START_TEST(test_wilks_rank)
{
	ck_assert_int_eq(ap_wilks_rank(58, 0.05, 0.95), 0);
	ck_assert_int_eq(ap_wilks_rank(59, 0.05, 0.95), 1);
	ck_assert_int_eq(ap_wilks_rank(92, 0.05, 0.95), 1);
	ck_assert_int_eq(ap_wilks_rank(93, 0.05, 0.95), 2);
	/* n = 1000: the largest r whose term-by-term tail holds. */
	size_t r = ap_wilks_rank(1000, 0.05, 0.95);

	ck_assert(r > 0 && binom_tail_sum(1000, 0.05, (unsigned)r) >= 0.95);
	ck_assert(binom_tail_sum(1000, 0.05, (unsigned)r + 1) < 0.95);
	ck_assert_int_eq(ap_wilks_rank(0, 0.05, 0.95), 0);
}
END_TEST

START_TEST(test_summary_wilks)
{
	double x[93];
	struct ap_summary s;

	for (int i = 0; i < 93; i++)
		x[i] = (i * 37) % 93; /* a permutation of 0..92 */
	ck_assert_int_eq(ap_summary_compute(x, 59, 0, 1, NULL, &s), 0);
	ck_assert_int_eq(s.wilks_lo5_rank, 1);
	ck_assert(s.wilks_lo5 == s.min && s.wilks_hi95 == s.max);
	ck_assert_int_eq(ap_summary_compute(x, 93, 0, 1, NULL, &s), 0);
	ck_assert_int_eq(s.wilks_lo5_rank, 2);
	ck_assert(s.wilks_lo5 == 1 && s.wilks_hi95 == 91); /* the 2nd smallest and largest */
	ck_assert_int_eq(ap_summary_compute(x, 58, 0, 1, NULL, &s), 0);
	ck_assert(isnan(s.wilks_lo5) && isnan(s.wilks_hi95) && s.wilks_lo5_rank == 0);
}
END_TEST

/* n evenly spread uniform values (i + 1/2) / n, shuffled: the true p-quantile is p, and
 * the percentile bootstrap's 95 % interval for it is about 2 x 1.96 sqrt(p (1 - p) / n)
 * wide (the asymptotic SE of a sample quantile of U(0, 1)). */
static void spread(double *x, size_t n)
{
	for (size_t i = 0; i < n; i++)
		x[(i * 7919) % n] = (i + 0.5) / (double)n; /* 7919 is prime, coprime with n */
}

START_TEST(test_bootstrap)
{
	enum { BIG = 6400, SMALL = 400, BOOT = 1000 };
	static double x[BIG], y[SMALL];
	struct ap_summary s, t, u;

	spread(x, BIG);
	spread(y, SMALL);
	ck_assert_int_eq(ap_summary_compute(x, BIG, BOOT, 7, NULL, &s), 0);
	ck_assert_int_eq(ap_summary_compute(y, SMALL, BOOT, 7, NULL, &u), 0);
	for (int k = 0; k < AP_STATS_NP; k++) {
		double p = ap_stats_p[k], w = s.q_hi[k] - s.q_lo[k], theory = 2 * 1.959963984540054 * sqrt(p * (1 - p) / BIG);

		ck_assert_msg(s.q_lo[k] <= p && p <= s.q_hi[k], "P%g: [%g, %g]", 100 * p, s.q_lo[k], s.q_hi[k]);
		ck_assert_msg(w > 0.6 * theory && w < 1.5 * theory, "P%g: width %g, theory %g", 100 * p, w, theory);
		/* 16 times the samples: about a quarter of the width. */
		ck_assert_msg(w < 0.5 * (u.q_hi[k] - u.q_lo[k]), "P%g: %g at n = %d, %g at n = %d",
		              100 * p, w, BIG, u.q_hi[k] - u.q_lo[k], SMALL);
	}
	/* The median, where the normal approximation is best: each half of its interval is
	 * 1.96 SE (SE = sqrt(0.25 / n)) within 10 %, so a 90 % interval (1.64 SE) fails. */
	double se = sqrt(0.25 / BIG);
	tu_assert_rel(0.5 - s.q_lo[2], 1.959963984540054 * se, 0.1);
	tu_assert_rel(s.q_hi[2] - 0.5, 1.959963984540054 * se, 0.1);
	/* Reproducible: the same seed gives the same intervals, another seed others. */
	ck_assert_int_eq(ap_summary_compute(x, BIG, BOOT, 7, NULL, &t), 0);
	ck_assert(memcmp(s.q_lo, t.q_lo, sizeof s.q_lo) == 0 && memcmp(s.q_hi, t.q_hi, sizeof s.q_hi) == 0);
	ck_assert_int_eq(ap_summary_compute(x, BIG, BOOT, 8, NULL, &t), 0);
	ck_assert(memcmp(s.q_lo, t.q_lo, sizeof s.q_lo) != 0);
}
END_TEST

START_TEST(test_beta_inc)
{
	/* Closed forms: I_x(1, b) = 1 - (1 - x)^b; I_x(a, 1) = x^a; I_x(2, 2) = 3x^2 - 2x^3;
	 * I_1/2(a, a) = 1/2. */
	static const double xs[] = { 1e-6, 0.01, 0.2, 0.5, 0.7, 0.99 };
	for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
		double x = xs[i];

		tu_assert_rel(ap_beta_inc(1, 10, x), -expm1(10 * log1p(-x)), 1e-13);
		tu_assert_rel(ap_beta_inc(1, 250.5, x), -expm1(250.5 * log1p(-x)), 1e-12);
		tu_assert_rel(ap_beta_inc(3.5, 1, x), pow(x, 3.5), 1e-13);
		tu_assert_rel(ap_beta_inc(2, 2, x), 3 * x * x - 2 * x * x * x, 1e-13);
	}
	tu_assert_abs(ap_beta_inc(7.3, 7.3, 0.5), 0.5, 1e-14);
	tu_assert_abs(ap_beta_inc(400, 400, 0.5), 0.5, 1e-12);
	/* The binomial tail: P(Binomial(20, 0.3) >= 6) = I_0.3(6, 15), term by term. */
	tu_assert_rel(ap_beta_inc(6, 15, 0.3), binom_tail_sum(20, 0.3, 6), 1e-13);
	ck_assert(ap_beta_inc(2, 3, 0) == 0 && ap_beta_inc(2, 3, 1) == 1);
	ck_assert(isnan(ap_beta_inc(0, 3, 0.5)) && isnan(ap_beta_inc(2, 3, 1.5)));
}
END_TEST

START_TEST(test_beta_inc_inv)
{
	/* Inverses of the closed forms: I_x(1, b) = p at x = 1 - (1 - p)^(1/b); I_x(a, 1) = p
	 * at x = p^(1/a). */
	static const double ps[] = { 1e-10, 0.025, 0.3, 0.5, 0.975, 0.999999 };
	for (size_t i = 0; i < sizeof ps / sizeof ps[0]; i++) {
		double p = ps[i];

		tu_assert_rel(ap_beta_inc_inv(1, 10, p), -expm1(log1p(-p) / 10), 1e-12);
		tu_assert_rel(ap_beta_inc_inv(4, 1, p), pow(p, 0.25), 1e-12);
		tu_assert_rel(ap_beta_inc(30, 12, ap_beta_inc_inv(30, 12, p)), p, 1e-11);
	}
	ck_assert(ap_beta_inc_inv(2, 3, 0) == 0 && ap_beta_inc_inv(2, 3, 1) == 1);
	ck_assert(isnan(ap_beta_inc_inv(2, 3, -0.5)));
}
END_TEST

START_TEST(test_clopper_pearson)
{
	double lo, hi;

	/* k = 0, n = 10: [0, 1 - 0.025^(1/10)] = [0, 0.30850]; k = n: the mirror. */
	ap_clopper_pearson(0, 10, 0.95, &lo, &hi);
	ck_assert(lo == 0);
	tu_assert_rel(hi, 1 - pow(0.025, 0.1), 1e-12);
	tu_assert_abs(hi, 0.30850, 5e-6);
	ap_clopper_pearson(10, 10, 0.95, &lo, &hi);
	tu_assert_rel(lo, pow(0.025, 0.1), 1e-12);
	ck_assert(hi == 1);
	/* k = 5, n = 10: the tables' exact interval [0.18709, 0.81291]. */
	ap_clopper_pearson(5, 10, 0.95, &lo, &hi);
	tu_assert_abs(lo, 0.18709, 5e-6);
	tu_assert_abs(hi, 0.81291, 5e-6);
	/* k = 3, n = 20, 90 %: the defining tails, term by term: P(B(n, lo) >= k) = 0.05 and
	 * P(B(n, hi) <= k) = 0.05. */
	ap_clopper_pearson(3, 20, 0.90, &lo, &hi);
	tu_assert_rel(binom_tail_sum(20, lo, 3), 0.05, 1e-10);
	tu_assert_rel(1 - binom_tail_sum(20, hi, 4), 0.05, 1e-10);
	ap_clopper_pearson(0, 0, 0.95, &lo, &hi);
	ck_assert(lo == 0 && hi == 1);
}
END_TEST

START_TEST(test_wilson)
{
	double lo, hi, z = 1.959963984540054, z2 = z * z, n = 10;

	/* k = 5, n = 10: centre (0.5 + z^2/20) / (1 + z^2/10) = 0.5, half-width
	 * z sqrt(0.25/10 + z^2/400) / (1 + z^2/10) = 0.26340 (tables: [0.2366, 0.7634]). */
	ap_wilson(5, 10, 0.95, &lo, &hi);
	double half = z * sqrt(0.25 / n + z2 / (4 * n * n)) / (1 + z2 / n);
	tu_assert_abs(lo, 0.5 - half, 1e-14);
	tu_assert_abs(hi, 0.5 + half, 1e-14);
	tu_assert_abs(lo, 0.2366, 5e-5);
	tu_assert_abs(hi, 0.7634, 5e-5);
	/* k = 0: [0, (z^2/n) / (1 + z^2/n)]. */
	ap_wilson(0, 10, 0.95, &lo, &hi);
	tu_assert_abs(lo, 0, 1e-15);
	tu_assert_rel(hi, (z2 / n) / (1 + z2 / n), 1e-14);
	ap_wilson(0, 0, 0.95, &lo, &hi);
	ck_assert(lo == 0 && hi == 1);
}
END_TEST

START_TEST(test_plan_proportion)
{
	/* The classic 1.96^2 x 0.25 / 0.01^2 = 9603.6 -> 9604; 1.96^2 x 0.09 / 0.05^2 =
	 * 138.3 -> 139 (z = 1.959963984540054). */
	ck_assert_int_eq(ap_plan_proportion(0.5, 0.01, 0.95), 9604);
	ck_assert_int_eq(ap_plan_proportion(0.1, 0.05, 0.95), 139);
	ck_assert_int_eq(ap_plan_proportion(0.5, 0, 0.95), 0);
}
END_TEST

/* A column over an array, read in pieces of at most 7 values (so the passes cross many
 * reads). */
static size_t array_read(void *user, size_t pos, double *buf, size_t max)
{
	const double *v = user;
	size_t n = max < 7 ? max : 7;

	memcpy(buf, v + pos, n * sizeof *buf);
	return n;
}

START_TEST(test_select_ranks)
{
	enum { N = 100003 };
	static double v[N];
	struct ap_column c = { N, array_read, v };
	size_t rank[8], i, m = 0;
	double out[8];

	/* v[i] = (i * 7919) mod N, a permutation of 0..N-1 (7919 and N = 100003 are prime),
	 * with every 1000th replaced by NAN: the r-th smallest (0-based) of the rest is found
	 * here by counting the values not removed. */
	for (i = 0; i < N; i++)
		v[i] = (double)((i * 7919ULL) % N);
	for (i = 0; i < N; i += 1000)
		v[i] = NAN;
	for (i = 0; i < N; i++)
		m += !isnan(v[i]);
	rank[0] = 0, rank[1] = m - 1, rank[2] = 12345, rank[3] = m / 2, rank[4] = 99000, rank[5] = 1;
	ck_assert_int_eq(ap_select_ranks(&c, rank, 6, out), 0);
	{
		/* the sorted non-NAN values: 0..N-1 without those at i = 0, 1000, ... : which values
		 * are missing is known: (i * 7919) mod N for i multiple of 1000 */
		static unsigned char gone[N];
		size_t r, val, k;

		memset(gone, 0, sizeof gone);
		for (i = 0; i < N; i += 1000)
			gone[(i * 7919ULL) % N] = 1;
		for (k = 0; k < 6; k++) {
			for (val = 0, r = 0;; val++)
				if (!gone[val] && r++ == rank[k])
					break;
			ck_assert_msg(out[k] == (double)val, "rank %zu: %g, not %zu", rank[k], out[k], val);
		}
	}
	/* ties and an outlier (they stretch the histogram's windows): v = -3 for 90,000
	 * values, then 1e300, and 0.5 i for the rest */
	for (i = 0; i < N; i++)
		v[i] = i < 90000 ? -3 : i == 90000 ? 1e300 : 0.5 * (double)i;
	rank[0] = 0, rank[1] = 89999, rank[2] = 90000, rank[3] = N - 1, rank[4] = N - 2;
	ck_assert_int_eq(ap_select_ranks(&c, rank, 5, out), 0);
	ck_assert(out[0] == -3 && out[1] == -3);
	ck_assert(out[2] == 0.5 * 90001); /* the smallest above the cluster */
	ck_assert(out[3] == 1e300 && out[4] == 0.5 * (N - 1));
	/* a rank beyond the values is refused */
	rank[0] = N;
	ck_assert_int_eq(ap_select_ranks(&c, rank, 1, out), -1);
}
END_TEST

/* P(Binomial(n, p) >= r) by direct summation of the probabilities (in logs). */
static double binom_ge(size_t n, double p, size_t r)
{
	double s = 0;

	for (size_t k = r; k <= n; k++)
		s += exp(lgamma((double)n + 1) - lgamma((double)k + 1) - lgamma((double)(n - k) + 1) +
		         (double)k * log(p) + (double)(n - k) * log1p(-p));
	return s;
}

START_TEST(test_boot_os_index)
{
	/* the exact bootstrap distribution of the r-th smallest of n: the smallest i with
	 * P(Binomial(n, i/n) >= r) >= prob, found here by scanning i */
	static const size_t ns[] = { 1, 5, 20, 59, 200 };

	for (size_t a = 0; a < sizeof ns / sizeof ns[0]; a++) {
		size_t n = ns[a];

		for (size_t r = 1; r <= n; r += n > 20 ? 7 : 1)
			for (int b = 0; b < 2; b++) {
				double prob = b ? 0.975 : 0.025;
				size_t want = 0;

				for (size_t i = 1; i <= n && !want; i++)
					if (i == n || binom_ge(n, (double)i / (double)n, r) >= prob)
						want = i;
				ck_assert_msg(ap_boot_os_index(n, r, prob) == want, "n %zu r %zu prob %g: %zu, not %zu", n, r,
				              prob, ap_boot_os_index(n, r, prob), want);
			}
	}
	/* by hand, n = 2, r = 1 (the minimum of a resample of two): P(X*_(1) <= x_(1)) = 1 -
	 * (1/2)^2 = 0.75: at least 0.025, so the 2.5 % point is x_(1); below 0.975, so the
	 * 97.5 % point is x_(2) */
	ck_assert_uint_eq(ap_boot_os_index(2, 1, 0.025), 1);
	ck_assert_uint_eq(ap_boot_os_index(2, 1, 0.975), 2);
	ck_assert_uint_eq(ap_boot_os_index(0, 1, 0.5), 0);
	ck_assert_uint_eq(ap_boot_os_index(3, 4, 0.5), 0);
}
END_TEST

START_TEST(test_src_of_a_linear_model)
{
	/* y = 2 x1 - x2 + 5 exactly: the regression recovers the slopes, so SRC_k = b_k
	 * sd(x_k) / sd(y) with the samples' own standard deviations, and R^2 = 1 */
	enum { N = 500 };
	static double x1[N], x2[N], y[N];
	const double *x[2] = { x1, x2 };
	double src[2], r2, m1 = 0, m2 = 0, my = 0, s1 = 0, s2 = 0, sy = 0;
	int i;

	for (i = 0; i < N; i++) {
		x1[i] = (double)(i % 37) / 37.0;          /* two patterns that do not move together */
		x2[i] = (double)((i * 7919) % 101) / 10.0;
		y[i] = 2 * x1[i] - x2[i] + 5;
		m1 += x1[i], m2 += x2[i], my += y[i];
	}
	m1 /= N, m2 /= N, my /= N;
	for (i = 0; i < N; i++)
		s1 += (x1[i] - m1) * (x1[i] - m1), s2 += (x2[i] - m2) * (x2[i] - m2), sy += (y[i] - my) * (y[i] - my);
	ck_assert_int_eq(ap_src(x, 2, y, N, src, &r2), 0);
	tu_assert_rel(src[0], 2 * sqrt(s1 / sy), 1e-9);
	tu_assert_rel(src[1], -1 * sqrt(s2 / sy), 1e-9);
	tu_assert_abs(r2, 1, 1e-9);
	/* a NAN sample is left out; a constant input has no coefficient */
	y[3] = NAN;
	ck_assert_int_eq(ap_src(x, 2, y, N, src, &r2), 0);
	for (i = 0; i < N; i++)
		x2[i] = 1;
	ck_assert_int_eq(ap_src(x, 2, y, N, src, &r2), -1);
	ck_assert(isnan(src[0]) && isnan(r2));
}
END_TEST

static Suite *stats_suite(void)
{
	Suite *s = suite_create("stats");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_set_timeout(core, 60);
	tcase_add_test(core, test_quantile_type7);
	tcase_add_test(core, test_src_of_a_linear_model);
	tcase_add_test(core, test_select_ranks);
	tcase_add_test(core, test_boot_os_index);
	tcase_add_test(core, test_summary_small);
	tcase_add_test(core, test_wilks_n);
	tcase_add_test(core, test_wilks_rank);
	tcase_add_test(core, test_summary_wilks);
	tcase_add_test(core, test_bootstrap);
	tcase_add_test(core, test_beta_inc);
	tcase_add_test(core, test_beta_inc_inv);
	tcase_add_test(core, test_clopper_pearson);
	tcase_add_test(core, test_wilson);
	tcase_add_test(limits, test_plan_proportion);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(stats_suite());
}
