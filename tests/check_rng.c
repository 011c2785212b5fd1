/* check_rng.c: the dispersion's generator: Philox4x32-10 against Random123's known-answer
 * vectors, the uniforms' layout, range and statistics, the normal quantile and
 * distribution function against tables and an independent bisection, and the deviation
 * distributions (parsing, moments of many draws, supports). */
#include <config.h>

#include <string.h>

#include "rng.h"
#include "testutil.h"

/* Random123's known-answer vectors (examples/kat_vectors of Random123 1.x, the
 * "philox4x32 10" lines: name, rounds, CTR[4], KEY[2], EXPECTED[4]). The first three are
 * the file's all-zero, all-ones and pi-digit lines; the last two are from the long form
 * of the same file as mirrored in github.com/girving/random123-manual
 * (examples/kat_vectors). */
static const struct { uint32_t ctr[4], key[2], out[4]; } kat[] = {
	{ { 0x00000000, 0x00000000, 0x00000000, 0x00000000 }, { 0x00000000, 0x00000000 },
	  { 0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8 } },
	{ { 0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff }, { 0xffffffff, 0xffffffff },
	  { 0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd } },
	{ { 0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344 }, { 0xa4093822, 0x299f31d0 },
	  { 0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1 } },
	{ { 0x00000001, 0x00000000, 0x00000000, 0x00000000 }, { 0x00000001, 0x00000000 },
	  { 0xac08141b, 0xdfc5ccbe, 0x79c07a47, 0xa7f66093 } },
	{ { 0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344 }, { 0x00000000, 0xffffffff },
	  { 0x08f7720c, 0x845ee9e0, 0x502ccd3d, 0xa9a00e27 } },
};

START_TEST(test_philox_kat)
{
	for (size_t i = 0; i < sizeof kat / sizeof kat[0]; i++) {
		uint32_t out[4];

		ap_philox4x32_10(kat[i].ctr, kat[i].key, out);
		for (int j = 0; j < 4; j++)
			ck_assert_msg(out[j] == kat[i].out[j], "vector %zu word %d: %08x, expected %08x",
			              i, j, (unsigned)out[j], (unsigned)kat[i].out[j]);
	}
}
END_TEST

START_TEST(test_name_hash)
{
	/* FNV-1a 64 (Fowler, Noll, Vo): the offset basis for "", and the reference values
	 * of "a" and "foobar" (worked out independently in Python). */
	ck_assert(ap_rng_name_hash("") == 0xcbf29ce484222325u);
	ck_assert(ap_rng_name_hash("a") == 0xaf63dc4c8601ec8cu);
	ck_assert(ap_rng_name_hash("foobar") == 0x85944171f73967e8u);
}
END_TEST

static double from_words(uint32_t w0, uint32_t w1)
{
	uint64_t x = (uint64_t)w1 << 32 | w0;

	return ((double)(x >> 12) + 0.5) / 4503599627370496.0; /* 2^52 */
}

/* The uniform's layout, from the KAT blocks: key = the seed's halves (low first), counter
 * = (sample low, sample high, the name hash's halves xored, k), words 0 and 1 the low and
 * high halves of the 64 bits. */
START_TEST(test_uniform_layout)
{
	ck_assert(ap_rng_uniform(0, 0, 0, 0) == from_words(0x6627e8d5, 0xe169c58d));
	ck_assert(ap_rng_uniform(UINT64_MAX, UINT64_MAX, 0xffffffff00000000u, 0xffffffffu)
	          == from_words(0x408f276d, 0x41c83b0e));
	/* A name hash with both halves set that folds to 0x13198a2e: 0x1313131313131313
	 * folds to 0, and 0x13198a2e xored into its low half folds to that. */
	ck_assert(ap_rng_uniform(0x299f31d0a4093822u, 0x85a308d3243f6a88u,
	                         0x1313131313131313u ^ 0x13198a2eu, 0x03707344)
	          == from_words(0xd16cfe09, 0x94fdcceb));
	/* 0.8805201978886142 = ((0xe169c58d6627e8d5 >> 12) + 0.5) 2^-52, worked out in Python. */
	ck_assert(ap_rng_uniform(0, 0, 0, 0) == 0.8805201978886142);
}
END_TEST

START_TEST(test_uniform_range_and_keys)
{
	uint64_t h = ap_rng_name_hash("stage1.thrust_scale");
	double u = ap_rng_uniform(42, 7, h, 0);

	ck_assert(u == ap_rng_uniform(42, 7, h, 0));
	ck_assert(u != ap_rng_uniform(43, 7, h, 0));
	ck_assert(u != ap_rng_uniform(42, 8, h, 0));
	ck_assert(u != ap_rng_uniform(42, 7, ap_rng_name_hash("payload_kg"), 0));
	ck_assert(u != ap_rng_uniform(42, 7, h, 1));
	ck_assert(u != ap_rng_uniform(42, 7 + ((uint64_t)1 << 32), h, 0));
	for (uint64_t i = 0; i < 100000; i++) {
		double v = ap_rng_uniform(1, i, h, 0);

		ck_assert_msg(v > 0 && v < 1, "u(%llu) = %.17g", (unsigned long long)i, v);
	}
	/* The extreme words give the half steps: never 0 or 1. */
	ck_assert(from_words(0, 0) > 0 && from_words(0xffffffff, 0xffffffff) < 1);
}
END_TEST

/* 10^5 draws: the mean within 4 standard errors of 1/2 (se = sqrt(1/12 / N)), the variance
 * within 4 of 1/12 (se = sqrt((mu4 - sigma^4) / N) = sqrt((1/80 - 1/144) / N)), and the
 * chi-square of 100 equal bins within 4 SD of its mean (99 degrees of freedom: mean 99,
 * SD sqrt(198)). */
START_TEST(test_uniform_statistics)
{
	enum { N = 100000, BINS = 100 };
	static unsigned bins[BINS];
	uint64_t h = ap_rng_name_hash("cd_scale");
	double sum = 0, ss = 0, mean, var, chi2 = 0, e = (double)N / BINS;

	memset(bins, 0, sizeof bins);
	for (unsigned i = 0; i < N; i++) {
		double u = ap_rng_uniform(2026, i, h, 3);

		sum += u;
		ss += (u - 0.5) * (u - 0.5);
		bins[(int)(u * BINS)]++;
	}
	mean = sum / N;
	var = ss / N - (mean - 0.5) * (mean - 0.5);
	tu_assert_abs(mean, 0.5, 4 * sqrt(1.0 / 12 / N));
	tu_assert_abs(var, 1.0 / 12, 4 * sqrt((1.0 / 80 - 1.0 / 144) / N));
	for (int b = 0; b < BINS; b++)
		chi2 += (bins[b] - e) * (bins[b] - e) / e;
	tu_assert_abs(chi2, 99, 4 * sqrt(198));
	/* Successive k of one sample are as uniform: the chi-square over k. */
	memset(bins, 0, sizeof bins);
	for (unsigned k = 0; k < N; k++)
		bins[(int)(ap_rng_uniform(5, 11, h, k) * BINS)]++;
	chi2 = 0;
	for (int b = 0; b < BINS; b++)
		chi2 += (bins[b] - e) * (bins[b] - e) / e;
	tu_assert_abs(chi2, 99, 4 * sqrt(198));
}
END_TEST

/* An independent Phi^-1: bisection on 0.5 erfc(-x / sqrt 2) = p (no AS 241). */
static double quantile_bisect(double p)
{
	double lo = -40, hi = 40;

	for (int i = 0; i < 200; i++) {
		double mid = 0.5 * (lo + hi);

		if (0.5 * erfc(-mid / sqrt(2)) < p)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

START_TEST(test_norm_quantile_known)
{
	/* Tables: z(0.975) = 1.959963984540054 (e.g. Abramowitz & Stegun 26.2, to 16 digits
	 * in NIST's handbook); symmetry; 0 at 1/2. */
	tu_assert_rel(ap_norm_quantile(0.975), 1.959963984540054, 1e-15);
	tu_assert_rel(ap_norm_quantile(0.025), -1.959963984540054, 1e-15);
	ck_assert(ap_norm_quantile(0.5) == 0);
	ck_assert(ap_norm_quantile(0) == -INFINITY);
	ck_assert(ap_norm_quantile(1) == INFINITY);
	ck_assert(isnan(ap_norm_quantile(-0.1)) && isnan(ap_norm_quantile(1.5)) && isnan(ap_norm_quantile(NAN)));
	/* Against the bisection in each of AS 241's three regions, and deep in the tail. */
	static const double ps[] = { 0.3, 0.6, 0.9, 0.01, 1e-5, 1e-10, 1e-20, 1e-100, 1e-300 };
	for (size_t i = 0; i < sizeof ps / sizeof ps[0]; i++)
		tu_assert_rel(ap_norm_quantile(ps[i]), quantile_bisect(ps[i]), 2e-15);
	/* Near 1 the bisection has no digits (Phi's spacing there is 1e-16 absolute), so
	 * compare with the mirrored tail: 1 - 0.999999 is exact. */
	tu_assert_rel(ap_norm_quantile(0.999999), -quantile_bisect(1 - 0.999999), 2e-15);
	/* z(1e-10) = -6.3613409024040557 (tables of extreme normal quantiles). */
	tu_assert_rel(ap_norm_quantile(1e-10), -6.3613409024040557, 1e-14);
}
END_TEST

START_TEST(test_norm_cdf_known)
{
	ck_assert(ap_norm_cdf(0) == 0.5);
	/* Phi(1) = 0.8413447460685429; Phi(-1.959963984540054) = 0.025; Phi(-10) =
	 * 7.619853024160527e-24 (tables: Abramowitz & Stegun 26.2.1 and its tail values). */
	tu_assert_rel(ap_norm_cdf(1), 0.8413447460685429, 1e-15);
	tu_assert_rel(ap_norm_cdf(-1.959963984540054), 0.025, 1e-14);
	tu_assert_rel(ap_norm_cdf(-10), 7.619853024160527e-24, 1e-13);
	ck_assert(ap_norm_cdf(-INFINITY) == 0 && ap_norm_cdf(INFINITY) == 1);
}
END_TEST

/* Phi(Phi^-1(p)) = p over a log grid of p from 1e-300 in both tails. The round trip's
 * relative error is the quantile's relative error times x phi(x) / Phi(x), about x^2 in
 * the tail, so the bound is 2e-15 max(1, x^2): 1e-14 in the body (|x| <= 2.2), and there
 * about 9 ulps of x (AS 241 claims about 1 part in 10^16). */
START_TEST(test_norm_round_trip)
{
	for (double e = -300; e <= -0.31; e += 0.1) {
		double p = pow(10, e), x = ap_norm_quantile(p), tol = 2e-15 * fmax(1, x * x);

		tu_assert_rel(ap_norm_cdf(x), p, tol);
		/* The upper tail: 1 - p rounds, so compare with the p it really is. */
		double q = 1 - p, y = ap_norm_quantile(q);

		if (p > 1e-15)
			tu_assert_rel(1 - ap_norm_cdf(y), 1 - q, 2e-15 * fmax(1, y * y) + 1.2e-16 / (1 - q));
	}
}
END_TEST

static struct ap_dist parse_ok(const char *text)
{
	struct ap_dist d;
	struct ap_diag g = { "" };

	ck_assert_msg(ap_dist_parse(&d, text, &g) == AP_OK, "%s: %s", text, g.msg);
	return d;
}

START_TEST(test_dist_parse)
{
	struct ap_dist d = parse_ok("normal 0.01");

	ck_assert(d.kind == AP_DIST_NORMAL && d.sd == 0.01);
	d = parse_ok("  truncnormal 0.01 -0.02\t0.02 ");
	ck_assert(d.kind == AP_DIST_TRUNCNORMAL && d.sd == 0.01 && d.lo == -0.02 && d.hi == 0.02);
	d = parse_ok("uniform -0.1 0.1");
	ck_assert(d.kind == AP_DIST_UNIFORM && d.lo == -0.1 && d.hi == 0.1);
	d = parse_ok("triangular -1 0 2");
	ck_assert(d.kind == AP_DIST_TRIANGULAR && d.lo == -1 && d.mode == 0 && d.hi == 2);
	d = parse_ok("triangular -1 -1 2"); /* the mode at an end */
	ck_assert(d.mode == -1);
}
END_TEST

START_TEST(test_dist_parse_errors)
{
	static const char *bad[] = {
		"", "normal", "normal 0", "normal -1", "normal 0.01 2", "normal x", "normal inf",
		"normal nan", "gauss 1", "truncnormal 1 2 1", "truncnormal 1 -1", "truncnormal 1 40 50",
		"uniform 1 1", "uniform 2 1", "uniform 0 1e999", "triangular 0 3 2", "triangular 0 -1 2",
		"triangular 0 1", "triangular 1 1 1", "uniform 0 1 2 3 4 5 6",
	};

	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		struct ap_dist d = { AP_DIST_UNIFORM, 7, 7, 7, 7 };
		struct ap_diag g = { "" };
		char want[64];

		ck_assert_msg(ap_dist_parse(&d, bad[i], &g) == AP_EINVAL, "'%s' accepted", bad[i]);
		snprintf(want, sizeof want, "'%s'", bad[i]);
		ck_assert_msg(strstr(g.msg, want), "'%s': message '%s' does not name it", bad[i], g.msg);
		ck_assert(d.sd == 7 && d.lo == 7); /* untouched */
		if (strcmp(bad[i], "truncnormal 1 40 50") != 0)
			ck_assert_msg(strstr(g.msg, "normal SD") && strstr(g.msg, "truncnormal SD LO HI")
			              && strstr(g.msg, "uniform LO HI") && strstr(g.msg, "triangular LO MODE HI"),
			              "'%s': message '%s' lacks the forms", bad[i], g.msg);
	}
}
END_TEST

/* 2 x 10^5 draws of 'text': all within its support, the mean within 4 standard errors
 * of ap_dist_mean (se = sd / sqrt N) and the SD within 4 of ap_dist_sd (se of s =
 * sqrt((mu4 - s^4) / (4 s^2 N)), mu4 the sample's fourth central moment). */
static void check_moments(const char *text, double lo, double hi)
{
	enum { N = 200000 };
	static double x[N];
	struct ap_dist d = parse_ok(text);
	uint64_t h = ap_rng_name_hash(text);
	double sum = 0, m2 = 0, m4 = 0, mean, s, mu = ap_dist_mean(&d), sd = ap_dist_sd(&d);

	for (unsigned i = 0; i < N; i++) {
		x[i] = ap_dist_draw(&d, 99, i, h);
		ck_assert_msg(x[i] >= lo && x[i] <= hi, "%s: draw %u = %g", text, i, x[i]);
		sum += x[i];
	}
	mean = sum / N;
	for (unsigned i = 0; i < N; i++) {
		double e = (x[i] - mean) * (x[i] - mean);

		m2 += e;
		m4 += e * e;
	}
	s = sqrt(m2 / (N - 1));
	m4 /= N;
	ck_assert_msg(fabs(mean - mu) <= 4 * sd / sqrt(N), "%s: mean %.8g, expected %.8g", text, mean, mu);
	ck_assert_msg(fabs(s - sd) <= 4 * sqrt((m4 - s * s * s * s) / (4 * s * s * N)),
	              "%s: sd %.8g, expected %.8g", text, s, sd);
}

START_TEST(test_dist_moments)
{
	check_moments("normal 0.01", -INFINITY, INFINITY);
	check_moments("truncnormal 0.01 -0.02 0.02", -0.02, 0.02);
	check_moments("truncnormal 1 -0.5 3", -0.5, 3);
	check_moments("truncnormal 2 6 10", 6, 10);    /* the upper tail: mirrored */
	check_moments("truncnormal 1 -12 -7", -12, -7); /* the lower tail */
	check_moments("uniform -0.1 0.3", -0.1, 0.3);
	check_moments("triangular -1 0 2", -1, 2);
	check_moments("triangular 0 0 1", 0, 1);
}
END_TEST

/* The closed forms by hand: the half-normal (truncnormal SD 0 to far) has mean
 * SD sqrt(2/pi) and SD SD sqrt(1 - 2/pi); uniform (hi - lo) / sqrt 12; triangular -1 0 2:
 * mean 1/3, variance (1 + 0 + 4 - 0 + 2 - 0) / 18 = 7/18. */
START_TEST(test_dist_closed_forms)
{
	struct ap_dist d = parse_ok("truncnormal 2 0 100");

	tu_assert_rel(ap_dist_mean(&d), 2 * sqrt(2 / M_PI), 1e-14);
	tu_assert_rel(ap_dist_sd(&d), 2 * sqrt(1 - 2 / M_PI), 1e-14);
	d = parse_ok("truncnormal 2 -100 0");
	tu_assert_rel(ap_dist_mean(&d), -2 * sqrt(2 / M_PI), 1e-14);
	d = parse_ok("normal 3");
	ck_assert(ap_dist_mean(&d) == 0 && ap_dist_sd(&d) == 3);
	d = parse_ok("uniform 1 4");
	tu_assert_rel(ap_dist_mean(&d), 2.5, 1e-15);
	tu_assert_rel(ap_dist_sd(&d), 3 / sqrt(12), 1e-15);
	d = parse_ok("triangular -1 0 2");
	tu_assert_rel(ap_dist_mean(&d), 1.0 / 3, 1e-15);
	tu_assert_rel(ap_dist_sd(&d), sqrt(7.0 / 18), 1e-15);
}
END_TEST

START_TEST(test_dist_quantiles)
{
	struct ap_dist d = parse_ok("triangular -1 0.5 2");

	ck_assert(ap_dist_quantile(&d, 0) == -1);
	ck_assert(ap_dist_quantile(&d, 1) == 2);
	/* F(mode) = (mode - lo) / (hi - lo) = 0.5: the mode is the median here. */
	tu_assert_abs(ap_dist_quantile(&d, 0.5), 0.5, 1e-15);
	/* Below the mode F(x) = (x - lo)^2 / ((hi - lo)(mode - lo)): x(0.48) = -1 + sqrt(0.48 x
	 * 3 x 1.5) = -1 + sqrt(2.16); above it x(0.9) = 2 - sqrt(0.1 x 3 x 1.5). */
	tu_assert_abs(ap_dist_quantile(&d, 0.48), -1 + sqrt(2.16), 1e-15);
	tu_assert_abs(ap_dist_quantile(&d, 0.9), 2 - sqrt(0.45), 1e-15);
	d = parse_ok("triangular 0 0 1"); /* F(x) = 1 - (1 - x)^2: x(u) = 1 - sqrt(1 - u) */
	tu_assert_abs(ap_dist_quantile(&d, 0.75), 0.5, 1e-15);
	d = parse_ok("uniform -1 3");
	ck_assert(ap_dist_quantile(&d, 0) == -1 && ap_dist_quantile(&d, 1) == 3);
	d = parse_ok("truncnormal 1 -1 2");
	ck_assert(ap_dist_quantile(&d, 0) == -1 && ap_dist_quantile(&d, 1) == 2);
	/* Its median: Phi(x) = (Phi(-1) + Phi(2)) / 2, by the bisection. */
	tu_assert_abs(ap_dist_quantile(&d, 0.5), quantile_bisect(0.5 * (0.5 * erfc(1 / sqrt(2)) + 0.5 * erfc(-2 / sqrt(2)))), 1e-14);
	/* In the upper tail (mirrored inside): increasing, and its median solves Phi(-x) =
	 * (Phi(-3) + Phi(-5)) / 2, where the bisection keeps its digits. */
	d = parse_ok("truncnormal 1 3 5");
	ck_assert(ap_dist_quantile(&d, 0) == 3 && ap_dist_quantile(&d, 1) == 5);
	ck_assert(ap_dist_quantile(&d, 0.25) < ap_dist_quantile(&d, 0.75));
	tu_assert_rel(ap_dist_quantile(&d, 0.5), -quantile_bisect(0.25 * (erfc(3 / sqrt(2)) + erfc(5 / sqrt(2)))), 1e-13);
	d = parse_ok("normal 2");
	tu_assert_rel(ap_dist_quantile(&d, 0.975), 2 * 1.959963984540054, 1e-15);
	/* A draw is the quantile of the (seed, sample, name) uniform with k = 0. */
	ck_assert(ap_dist_draw(&d, 5, 6, 7) == ap_dist_quantile(&d, ap_rng_uniform(5, 6, 7, 0)));
}
END_TEST

static Suite *rng_suite(void)
{
	Suite *s = suite_create("rng");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_set_timeout(core, 60);
	tcase_add_test(core, test_philox_kat);
	tcase_add_test(core, test_name_hash);
	tcase_add_test(core, test_uniform_layout);
	tcase_add_test(core, test_uniform_range_and_keys);
	tcase_add_test(core, test_uniform_statistics);
	tcase_add_test(core, test_norm_quantile_known);
	tcase_add_test(core, test_norm_cdf_known);
	tcase_add_test(core, test_dist_parse);
	tcase_add_test(core, test_dist_moments);
	tcase_add_test(core, test_dist_closed_forms);
	tcase_add_test(core, test_dist_quantiles);
	tcase_add_test(limits, test_norm_round_trip);
	tcase_add_test(limits, test_dist_parse_errors);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(rng_suite());
}
