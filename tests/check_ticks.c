/* check_ticks.c: the tick arithmetic by its invariants over many ranges, and the
 * least-squares line against exact lines. */
#include <config.h>

#include <string.h>

#include "ticks.h"
#include "testutil.h"

/* m x 10^k with m in {1, 2, 5}, up to rounding */
static int is_125(double step)
{
	double e = floor(log10(step)), m = step / pow(10, e);

	return fabs(m - 1) < 1e-9 || fabs(m - 2) < 1e-9 || fabs(m - 5) < 1e-9 || fabs(m - 10) < 1e-9;
}

static void check_linear(double lo, double hi)
{
	struct ap_ticks t;
	size_t i;

	ck_assert_msg(ap_ticks_linear(lo, hi, 6, &t) == 0, "no ticks for [%g, %g]", lo, hi);
	ck_assert_msg(t.lo <= lo && t.hi >= hi, "[%g, %g] does not cover [%g, %g]", t.lo, t.hi, lo, hi);
	ck_assert_msg(t.n >= 4 && t.n <= 10, "%zu ticks for [%g, %g]", t.n, lo, hi);
	ck_assert_msg(is_125(t.step), "step %g for [%g, %g]", t.step, lo, hi);
	/* the span is whole steps and the ticks are multiples of the step */
	tu_assert_abs(ap_ticks_value(&t, t.n - 1), t.hi, 1e-9 * t.step * (double)t.n + 1e-300);
	for (i = 0; i < t.n; i++) {
		double q = ap_ticks_value(&t, i) / t.step;

		ck_assert_msg(fabs(q - floor(q + 0.5)) < 1e-6, "tick %g is not a multiple of %g", ap_ticks_value(&t, i),
		              t.step);
	}
	/* no more than one step of slack on each side */
	ck_assert(lo - t.lo < t.step * (1 + 1e-9) && t.hi - hi < t.step * (1 + 1e-9));
}

START_TEST(test_linear_invariants)
{
	unsigned seed = 7;
	int k;

	check_linear(0, 1);
	check_linear(0, 1145.138);
	check_linear(-6000, 4000);
	check_linear(8.0954, 8.7127);
	check_linear(642.1, 647);
	check_linear(-1e-12, 3e-12);
	check_linear(1e9, 1e9 + 1);
	check_linear(0.1, 0.100001);
	for (k = 0; k < 20000; k++) {
		double a, b, scale;

		seed = seed * 1664525u + 1013904223u;
		scale = pow(10, (double)(seed % 25) - 12);
		seed = seed * 1664525u + 1013904223u;
		a = ((double)(seed % 200001) - 100000) / 1000 * scale;
		seed = seed * 1664525u + 1013904223u;
		b = a + ((double)(seed % 100000) + 1) / 1000 * scale;
		check_linear(a, b);
	}
}
END_TEST

START_TEST(test_linear_rejects)
{
	struct ap_ticks t;

	ck_assert_int_eq(ap_ticks_linear(1, 1, 6, &t), -1);
	ck_assert_int_eq(ap_ticks_linear(2, 1, 6, &t), -1);
	ck_assert_int_eq(ap_ticks_linear(NAN, 1, 6, &t), -1);
	ck_assert_int_eq(ap_ticks_linear(0, INFINITY, 6, &t), -1);
	ck_assert_int_eq(ap_ticks_linear(-1e308, 1e308, 6, &t), -1);
}
END_TEST

START_TEST(test_log_ticks)
{
	struct ap_ticks t;
	char buf[64];
	size_t i;

	/* the paper's densities: 3.561e-15 .. 1.225 kg/m^3 */
	ck_assert_int_eq(ap_ticks_log(3.561e-15, 1.225, &t), 0);
	ck_assert(t.lo <= 3.561e-15 && t.hi >= 1.225);
	ck_assert(t.n >= 2 && t.n <= 10);
	for (i = 0; i < t.n; i++) {
		double e = log10(ap_ticks_value(&t, i));

		ck_assert_msg(fabs(e - floor(e + 0.5)) < 1e-9, "tick %g is not a power of ten", ap_ticks_value(&t, i));
	}
	ck_assert_int_eq(ap_ticks_log(0.005, 1, &t), 0);
	ck_assert(t.lo <= 0.005 && t.hi >= 1 && t.step == 1);
	ap_ticks_label(&t, 0.001, buf, sizeof buf);
	ck_assert_str_eq(buf, "10\u207b\u00b3");
	ap_ticks_label(&t, 100, buf, sizeof buf);
	ck_assert_str_eq(buf, "10\u00b2");
	ck_assert_int_eq(ap_ticks_log(0, 1, &t), -1);
	ck_assert_int_eq(ap_ticks_log(-1, 1, &t), -1);
}
END_TEST

START_TEST(test_labels)
{
	struct ap_ticks t;
	char buf[64];

	ck_assert_int_eq(ap_ticks_linear(0, 1, 6, &t), 0);
	ck_assert_double_eq(t.step, 0.2);
	ap_ticks_label(&t, 0.4, buf, sizeof buf);
	ck_assert_str_eq(buf, "0.4");
	ap_ticks_label(&t, -1e-17, buf, sizeof buf); /* no "-0.0" */
	ck_assert_str_eq(buf, "0.0");
	ck_assert_int_eq(ap_ticks_linear(0, 1200, 6, &t), 0);
	ap_ticks_label(&t, 1000, buf, sizeof buf);
	ck_assert_str_eq(buf, "1000");
}
END_TEST

/* Negative tick labels carry the minus sign U+2212 (UTF-8 e2 88 92), never a hyphen. */
START_TEST(test_minus_sign)
{
	struct ap_ticks t;
	char buf[64];

	ck_assert_int_eq(ap_ticks_linear(-6000, 4000, 6, &t), 0);
	ap_ticks_label(&t, -2000, buf, sizeof buf);
	ck_assert_str_eq(buf, "\xe2\x88\x92" "2000");
	ck_assert_int_eq(ap_ticks_linear(-1, 1, 6, &t), 0);
	ap_ticks_label(&t, -0.5, buf, sizeof buf);
	ck_assert_str_eq(buf, "\xe2\x88\x92" "0.5");
	ck_assert_ptr_null(strchr(buf, '-'));
	ap_ticks_label(&t, 0.5, buf, sizeof buf);
	ck_assert_str_eq(buf, "0.5");
	/* log labels: superscript minus U+207B */
	ck_assert_int_eq(ap_ticks_log(1e-3, 1, &t), 0);
	ap_ticks_label(&t, 1e-2, buf, sizeof buf);
	ck_assert_str_eq(buf, "10\xe2\x81\xbb\xc2\xb2");
}
END_TEST

/* After ap_ticks_fit: the axis still covers the data, carries no more than 'slack' of the
 * span as empty room on each side, its ticks lie inside it on a 1-2-5 grid, and there are
 * at least two. */
static void check_fit_linear(double lo, double hi, double slack)
{
	struct ap_ticks t;
	size_t i;

	ck_assert_int_eq(ap_ticks_linear(lo, hi, 6, &t), 0);
	ap_ticks_fit(&t, lo, hi, slack, slack);
	ck_assert_msg(t.lo <= lo && t.hi >= hi, "[%g, %g] does not cover [%g, %g]", t.lo, t.hi, lo, hi);
	ck_assert_msg(lo - t.lo <= slack * (hi - lo) * (1 + 1e-9) && t.hi - hi <= slack * (hi - lo) * (1 + 1e-9),
	              "[%g, %g] has more than %g of [%g, %g] as room", t.lo, t.hi, slack, lo, hi);
	ck_assert_msg(t.n >= 2 && t.n <= 10, "%zu ticks for [%g, %g]", t.n, lo, hi);
	ck_assert(is_125(t.step));
	for (i = 0; i < t.n; i++) {
		double v = ap_ticks_value(&t, i), q = v / t.step;

		ck_assert_msg(v >= t.lo - 1e-9 * t.step && v <= t.hi + 1e-9 * t.step, "tick %g outside [%g, %g]", v,
		              t.lo, t.hi);
		ck_assert_msg(fabs(q - floor(q + 0.5)) < 1e-6, "tick %g is not a multiple of %g", v, t.step);
	}
	/* no tick of the grid left out: one more step on either side leaves the axis */
	ck_assert(ap_ticks_value(&t, 0) - t.step < t.lo - 1e-9 * t.step);
	ck_assert(ap_ticks_value(&t, t.n - 1) + t.step > t.hi + 1e-9 * t.step);
}

static void check_fit_log(double lo, double hi, double slack)
{
	struct ap_ticks t;
	double span = log10(hi / lo);
	size_t i;

	ck_assert_int_eq(ap_ticks_log(lo, hi, &t), 0);
	ap_ticks_fit(&t, lo, hi, slack, slack);
	ck_assert(t.lo <= lo * (1 + 1e-12) && t.hi >= hi * (1 - 1e-12));
	/* never a decade of room past the data */
	ck_assert_msg(log10(lo / t.lo) < 1 && log10(t.hi / hi) < 1, "[%g, %g] for [%g, %g]", t.lo, t.hi, lo, hi);
	/* and no more than 'slack' of the span where two decade ticks fit inside the data */
	if (span >= 2 + 2 * slack * span)
		ck_assert_msg(log10(lo / t.lo) <= slack * span + 1e-9 && log10(t.hi / hi) <= slack * span + 1e-9,
		              "[%g, %g] for [%g, %g]", t.lo, t.hi, lo, hi);
	ck_assert(t.n >= 2);
	for (i = 0; i < t.n; i++) {
		double v = ap_ticks_value(&t, i), e = log10(v);

		ck_assert(v >= t.lo * (1 - 1e-9) && v <= t.hi * (1 + 1e-9));
		ck_assert(fabs(e - floor(e + 0.5)) < 1e-9);
	}
}

START_TEST(test_coarsen)
{
	struct ap_ticks t;
	double prev;
	int k;

	/* 8.095..8.245 on steps of 0.02: 0.05, then 0.1, then too few */
	ck_assert_int_eq(ap_ticks_linear(8.095, 8.245, 6, &t), 0);
	ap_ticks_fit(&t, 8.095, 8.245, 0, 0);
	tu_assert_abs(t.step, 0.02, 1e-12);
	ck_assert_int_eq(ap_ticks_coarsen(&t), 0);
	tu_assert_abs(t.step, 0.05, 1e-12);
	ck_assert_uint_eq(t.n, 3); /* 8.10, 8.15, 8.20 */
	tu_assert_abs(ap_ticks_value(&t, 0), 8.10, 1e-9);
	ck_assert_int_eq(ap_ticks_coarsen(&t), 0);
	ck_assert_uint_eq(t.n, 2); /* 8.1, 8.2 */
	ck_assert_int_eq(t.decimals, 1);
	ck_assert_int_eq(ap_ticks_coarsen(&t), -1);
	tu_assert_abs(t.step, 0.1, 1e-12);
	/* the 1-2-5 sequence, the span untouched */
	ck_assert_int_eq(ap_ticks_linear(0, 1000, 10, &t), 0);
	for (k = 0, prev = t.step; k < 3 && ap_ticks_coarsen(&t) == 0; k++, prev = t.step) {
		ck_assert(is_125(t.step) && t.step > prev && t.step <= 2.5 * prev + 1e-9);
		ck_assert(t.lo == 0 && t.hi == 1000);
	}
	ck_assert_int_eq(ap_ticks_log(1e-15, 1, &t), 0);
	ck_assert_int_eq(ap_ticks_coarsen(&t), 0);
	ck_assert_double_eq(t.step, 3);
}
END_TEST

START_TEST(test_fit)
{
	struct ap_ticks t;
	unsigned seed = 11;
	int k;

	/* by hand: -4300..3260 on ticks of 2000 is -6000..4000; with 5 % room allowed both
	 * ends come in (1700 and 740 are more than 378), leaving -4000, -2000, 0, 2000, and
	 * four ticks take the finer step 1000: -4000..3000, eight ticks */
	ck_assert_int_eq(ap_ticks_linear(-4300, 3260, 6, &t), 0);
	ck_assert_double_eq(t.lo, -6000);
	ap_ticks_fit(&t, -4300, 3260, 0.05, 0.05);
	ck_assert_double_eq(t.lo, -4300);
	ck_assert_double_eq(t.hi, 3260);
	ck_assert_double_eq(t.step, 1000);
	ck_assert_uint_eq(t.n, 8);
	ck_assert_double_eq(ap_ticks_value(&t, 0), -4000);
	/* 0..1145 on 0..1200: 55 is within 5 % of 1145 (57.25), so the tick end stays */
	ck_assert_int_eq(ap_ticks_linear(0, 1145, 6, &t), 0);
	ap_ticks_fit(&t, 0, 1145, 0.05, 0.05);
	ck_assert_double_eq(t.hi, 1200);
	ck_assert_uint_eq(t.n, 7);
	/* the convergence axis 0.005..1.17 s: 10^-3..10^1, both ends come in, 10^-2..10^0 stay */
	ck_assert_int_eq(ap_ticks_log(0.005, 1.17, &t), 0);
	ap_ticks_fit(&t, 0.005, 1.17, 0.05, 0.05);
	ck_assert(t.lo == 0.005 && t.hi == 1.17 && t.n == 3);
	tu_assert_rel(ap_ticks_value(&t, 0), 0.01, 1e-12);
	/* within one decade a log axis keeps its decades: 2..8 on 1..10 */
	ck_assert_int_eq(ap_ticks_log(2, 8, &t), 0);
	ap_ticks_fit(&t, 2, 8, 0.05, 0.05);
	ck_assert(t.lo == 1 && t.hi == 10 && t.n == 2);
	/* slack 0: the end is the data's */
	ck_assert_int_eq(ap_ticks_linear(0.3, 9.7, 6, &t), 0);
	ap_ticks_fit(&t, 0.3, 9.7, 0, 0);
	ck_assert(t.lo == 0.3 && t.hi == 9.7);
	for (k = 0; k < 5000; k++) {
		double a, b, scale, slack;

		seed = seed * 1664525u + 1013904223u;
		scale = pow(10, (double)(seed % 13) - 6);
		seed = seed * 1664525u + 1013904223u;
		a = ((double)(seed % 200001) - 100000) / 1000 * scale;
		seed = seed * 1664525u + 1013904223u;
		b = a + ((double)(seed % 100000) + 1) / 1000 * scale;
		slack = (double)(k % 4) * 0.04;
		check_fit_linear(a, b, slack);
		seed = seed * 1664525u + 1013904223u;
		a = pow(10, ((double)(seed % 4000) - 2000) / 100);
		seed = seed * 1664525u + 1013904223u;
		check_fit_log(a, a * pow(10, ((double)(seed % 2000) + 1) / 100), slack);
	}
}
END_TEST

START_TEST(test_fit_line)
{
	double x[] = { 1, 2, 3, 4, 5 }, y[5], yn[5], a, b, r2;
	size_t i;

	for (i = 0; i < 5; i++) {
		y[i] = 3 + 2 * x[i];
		yn[i] = y[i] + (i % 2 ? 0.1 : -0.1);
	}
	ck_assert_int_eq(ap_fit_line(x, y, 5, &a, &b, &r2), 0);
	tu_assert_abs(a, 3, 1e-12);
	tu_assert_abs(b, 2, 1e-12);
	tu_assert_abs(r2, 1, 1e-12);
	/* -0.1, +0.1, -0.1, +0.1, -0.1 about the line: the offsets sum against x - 3 to zero,
	 * so by hand the slope stays 2 (the intercept drops by their mean, 0.02) */
	ck_assert_int_eq(ap_fit_line(x, yn, 5, &a, &b, &r2), 0);
	ck_assert(fabs(b - 2) < 0.05 && r2 < 1 && r2 > 0.99);
	/* non-finite points are skipped */
	y[2] = NAN;
	ck_assert_int_eq(ap_fit_line(x, y, 5, &a, &b, NULL), 0);
	tu_assert_abs(b, 2, 1e-12);
	/* one distinct x: no line */
	ck_assert_int_eq(ap_fit_line((double[]){ 1, 1, 1 }, (double[]){ 1, 2, 3 }, 3, &a, &b, NULL), -1);
	ck_assert_int_eq(ap_fit_line(x, y, 1, &a, &b, NULL), -1);
}
END_TEST

static Suite *ticks_suite(void)
{
	Suite *s = suite_create("ticks");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_add_test(core, test_linear_invariants);
	tcase_add_test(core, test_log_ticks);
	tcase_add_test(core, test_labels);
	tcase_add_test(core, test_minus_sign);
	tcase_add_test(core, test_fit);
	tcase_add_test(core, test_coarsen);
	tcase_add_test(core, test_fit_line);
	tcase_add_test(limits, test_linear_rejects);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(ticks_suite());
}
