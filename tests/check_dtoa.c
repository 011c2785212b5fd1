/* check_dtoa.c: the shortest-round-trip formatter (src/report/dtoa.c) against glibc: every
 * string reads back through strtod to the same bits, none with a digit fewer would, the
 * text is what the old %.15g/%.16g/%.17g + strtod loop printed (with the two differences
 * explained below), and the power-of-five tables satisfy their defining inequalities
 * checked here with a separate multiplication. The random streams have fixed seeds, so a
 * failure repeats. */
#include <config.h>

#include <float.h>
#include <inttypes.h>
#include <pthread.h>
#include <string.h>

#include "dtoa.h"
#include "export.h"
#include "testutil.h"

/* ck_assert_msg without its cost when it holds: Check's asserts record their place on
 * every pass (a write to the runner's pipe), which would be most of these tests' time. */
#define expect(cond, ...) do { \
	if (!(cond)) \
		ck_abort_msg(__VA_ARGS__); \
} while (0)

/* The formatter apogee used before dtoa.c, kept as the reference for the byte format. */
static void old_format(char *buf, size_t size, double x)
{
	int prec;

	for (prec = 15; prec <= 17; prec++) {
		snprintf(buf, size, "%.*g", prec, x);
		if (strtod(buf, NULL) == x)
			return;
	}
}

/* splitmix64 (Steele, Lea and Flood 2014): a fixed, fast, well-mixed stream. */
static uint64_t rng_next(uint64_t *s)
{
	uint64_t z = (*s += UINT64_C(0x9e3779b97f4a7c15));

	z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
	z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
	return z ^ (z >> 31);
}

static double from_bits(uint64_t u)
{
	double x;

	memcpy(&x, &u, sizeof x);
	return x;
}

static uint64_t to_bits(double x)
{
	uint64_t u;

	memcpy(&u, &x, sizeof u);
	return u;
}

/* uniform in [0, 1) */
static double rng_unit(uint64_t *s) { return (double)(rng_next(s) >> 11) * 0x1p-53; }

/* strtod reads 'x''s text back to the same bits (-0 stays -0); returns the text's length. */
static size_t assert_round_trip(double x)
{
	char buf[AP_DTOA_SIZE];
	size_t n = ap_dtoa_format(buf, x);
	double y = strtod(buf, NULL);

	expect(to_bits(y) == to_bits(x), "%.17g (bits %016" PRIx64 ") printed as '%s', which reads %.17g", x,
	              to_bits(x), buf, y);
	expect(n == strlen(buf), "%s: length %zu", buf, n);
	return n;
}

/* No decimal with one digit fewer than the formatter's reads back as 'x': the (n-1)-digit
 * decimals next to x are printf's nearest one, M x 10^k, and M - 1 and M + 1 beside it. */
static void assert_shortest(double x)
{
	struct ap_dtoa_decimal d;
	char buf[64], *end;
	long long m;
	int k, delta;

	expect(ap_dtoa_decimal(x, &d) == 0, "%a is not finite", x);
	if (d.ndigits == 1)
		return;
	snprintf(buf, sizeof buf, "%.*e", d.ndigits - 2, fabs(x)); /* n - 1 significant digits */
	end = strchr(buf, 'e');
	expect(end != NULL, "%s", buf);
	k = atoi(end + 1) - (d.ndigits - 2);
	*end = '\0';
	if ((end = strchr(buf, '.')) != NULL)
		memmove(end, end + 1, strlen(end));
	m = atoll(buf);
	for (delta = -1; delta <= 1; delta++) {
		snprintf(buf, sizeof buf, "%llde%d", m + delta, k);
		expect(strtod(buf, NULL) != fabs(x), "%.17g: %d digits printed but %s (%d digits) reads back",
		              x, d.ndigits, buf, d.ndigits - 1);
	}
}

/* The new text is the old one, or the difference is one of the two expected: a subnormal
 * (the old loop printed 15 digits where fewer read back) or an exact power of two whose
 * lower rounding bound is half as near, where %.16g rounds to the outside of it and the
 * old loop went to 17 digits while a 16-digit decimal inside reads back. */
static int classify_old(double x, char *now, char *before)
{
	struct ap_dtoa_decimal d;

	ap_dtoa_format(now, x);
	old_format(before, 64, x);
	if (strcmp(now, before) == 0)
		return 0;
	ap_dtoa_decimal(x, &d);
	if (fabs(x) < DBL_MIN && strlen(now) < strlen(before))
		return 1;
	if ((to_bits(x) & ((UINT64_C(1) << 52) - 1)) == 0 && d.ndigits == 16 && strlen(now) < strlen(before))
		return 1;
	return 2;
}

/* classify_old's 0 (the same) or 1 (explained); fails on anything else. */
static int compare_old(double x)
{
	char now[64], before[64];
	int r = classify_old(x, now, before);

	expect(r < 2, "%a: '%s', before '%s'", x, now, before);
	return r;
}

/* The k-th kind (k < 6) of what apogee prints, at random: mass fractions, apogees, times
 * on a 0.01 s grid, thrusts, densities down to 1e-15, and numbers of either sign
 * log-uniform over 24 decades (dynamic pressures, accelerations, number densities...). */
static double apogee_value(uint64_t *s, int k)
{
	switch (k) {
	case 0: return 1 + 19 * rng_unit(s);                       /* a mass fraction */
	case 1: return 2e6 * rng_unit(s);                          /* an apogee, m */
	case 2: return (double)(rng_next(s) % 200000) * 0.01;      /* a time on a dt grid, s */
	case 3: return 1e7 * rng_unit(s);                          /* a thrust, N */
	case 4: return exp(log(1e-15) + (log(1.3) - log(1e-15)) * rng_unit(s)); /* a density */
	default: return (rng_next(s) & 1 ? -1 : 1) * exp(log(1e-12) + log(1e24) * rng_unit(s));
	}
}

/* --- random doubles on two threads (the machine has two cores, and strtod and
 * printf at exponents up to 308 are most of the time). A worker only counts; the first
 * failure's bits go back to the test, which reruns that double through the asserts. */
struct span {
	uint64_t seed;
	long n;          /* patterns to draw */
	int kind;        /* 0: the round trip; 1: compare with old_format; 2: that on apogee_value */
	long finite;     /* out: patterns that were finite numbers */
	long explained;  /* out: with 'old', the explained differences */
	int failed;      /* out: 'bad' holds the first failure */
	uint64_t bad;
};

static void *span_run(void *arg)
{
	struct span *sp = arg;
	char now[64], before[64];
	long i;

	for (i = 0; i < sp->n && !sp->failed; i++) {
		uint64_t u = sp->kind == 2 ? to_bits(apogee_value(&sp->seed, (int)(i % 6))) : rng_next(&sp->seed);
		double x = from_bits(u), y;
		int r;

		if (!isfinite(x))
			continue;
		sp->finite++;
		if (sp->kind == 2) {
			r = classify_old(x, now, before) ? 2 : 0; /* not even the explained kinds */
		} else if (sp->kind == 1) {
			r = classify_old(x, now, before);
			sp->explained += r == 1;
		} else {
			ap_dtoa_format(now, x);
			y = strtod(now, NULL);
			r = to_bits(y) != u ? 2 : 0;
		}
		if (r == 2) {
			sp->failed = 1;
			sp->bad = u;
		}
	}
	return NULL;
}

/* 'n' doubles of 'kind' from 'seed', half on a second thread; returns the finite ones. */
static long spans_run(uint64_t seed, long n, int kind, long *explained)
{
	struct span sp[2] = { { seed, n / 2, kind, 0, 0, 0, 0 },
		              { seed ^ UINT64_C(0x5851f42d4c957f2d), n - n / 2, kind, 0, 0, 0, 0 } };
	pthread_t th;
	int k, threaded = pthread_create(&th, NULL, span_run, &sp[1]) == 0;

	span_run(&sp[0]);
	if (threaded)
		pthread_join(th, NULL);
	else
		span_run(&sp[1]);
	for (k = 0; k < 2; k++)
		if (sp[k].failed) {
			char now[64], before[64];
			double x = from_bits(sp[k].bad);

			if (kind == 0)
				assert_round_trip(x);
			else if (kind == 1)
				compare_old(x);
			else
				expect(classify_old(x, now, before) == 0, "%a: '%s', before '%s'", x, now, before);
			ck_abort_msg("%016" PRIx64 " failed on a worker but not again", sp[k].bad);
		}
	if (explained)
		*explained = sp[0].explained + sp[1].explained;
	return sp[0].finite + sp[1].finite;
}

/* Expected texts written by hand from printf's %g rules (C11 7.21.6.1), the decimal
 * expansions of the doubles, and round-half-even. */
START_TEST(test_hand_cases)
{
	static const struct {
		double x;
		const char *text;
	} c[] = {
		{ 0.1, "0.1" },
		{ 1e21, "1e+21" },
		{ 123456789012345680.0, "1.2345678901234568e+17" }, /* 17 digits, exponent 17 >= P */
		{ 1e22, "1e+22" },
		{ 1e23, "1e+23" },           /* the double is 9.999999999999999161e22 */
		{ 9007199254740993.0, "9007199254740992" }, /* 2^53 + 1 is not a double: 2^53 */
		{ 9007199254740994.0, "9007199254740994" },
		{ 9007199254740991.0, "9007199254740991" },
		{ DBL_MAX, "1.7976931348623157e+308" },
		{ DBL_MIN, "2.2250738585072014e-308" },
		{ 5e-324, "5e-324" },        /* DBL_TRUE_MIN; the old loop said 4.94065645841247e-324 */
		{ 0.0, "0" },
		{ -0.0, "-0" },
		{ 1.0, "1" },
		{ -1.5, "-1.5" },
		{ 0.0001, "0.0001" },         /* exponent -4: still decimal point form */
		{ 0.00001, "1e-05" },         /* -5: exponent form, two exponent digits */
		{ 1.5e-300, "1.5e-300" },
		{ 1e100, "1e+100" },
		{ 100000000000000.0, "100000000000000" }, /* 1e14: exponent 14 < 15 */
		{ 1e15, "1e+15" },            /* 1 digit, so P = 15 <= 15 */
		{ 1234567890123456.0, "1234567890123456" }, /* 16 digits, P = 16 > 15 */
		{ 123456789012345.6, "123456789012345.6" },
		{ 1234567890123456.25, "1234567890123456.2" }, /* exactly halfway: to the even 2 */
		{ 0x1p-24, "5.960464477539063e-08" }, /* 2^-24 = 5.9604644775390625e-08: see compare_old */
		{ 852357.2239315454, "852357.2239315454" },
		{ 7.403654485049834, "7.403654485049834" },
		{ 552.37, "552.37" },
		{ 0.3, "0.3" },
		{ 2.0 / 3.0, "0.6666666666666666" },
		{ 1.0 / 3.0, "0.3333333333333333" },
		{ 5e-5, "5e-05" },
		{ 0.1 + 0.2, "0.30000000000000004" },
		{ INFINITY, "inf" },
		{ -INFINITY, "-inf" },
		{ NAN, "nan" },
	};
	char buf[AP_DTOA_SIZE];
	size_t i;

	for (i = 0; i < sizeof c / sizeof c[0]; i++) {
		ap_dtoa_format(buf, c[i].x);
		ck_assert_msg(strcmp(buf, c[i].text) == 0, "%a: '%s', expected '%s'", c[i].x, buf, c[i].text);
	}
}
END_TEST

START_TEST(test_decimal)
{
	struct ap_dtoa_decimal d;

	ck_assert_int_eq(ap_dtoa_decimal(0.1, &d), 0);
	ck_assert(d.digits == 1 && d.exponent == -1 && d.ndigits == 1 && !d.negative);
	ck_assert_int_eq(ap_dtoa_decimal(-1200.0, &d), 0);
	ck_assert(d.digits == 12 && d.exponent == 2 && d.ndigits == 2 && d.negative);
	ck_assert_int_eq(ap_dtoa_decimal(DBL_MAX, &d), 0);
	ck_assert(d.digits == UINT64_C(17976931348623157) && d.exponent == 292 && d.ndigits == 17);
	ck_assert_int_eq(ap_dtoa_decimal(-0.0, &d), 0);
	ck_assert(d.digits == 0 && d.ndigits == 1 && d.negative);
	ck_assert_int_eq(ap_dtoa_decimal(INFINITY, &d), -1);
	ck_assert_int_eq(ap_dtoa_decimal(NAN, &d), -1);
}
END_TEST

/* ap_format_double keeps its contract: the same text, cut to 'size', and non-finite
 * values as printf's %g writes them. */
START_TEST(test_format_double)
{
	char buf[64], want[AP_DTOA_SIZE];

	ap_format_double(buf, sizeof buf, 852357.2239315454);
	ck_assert_str_eq(buf, "852357.2239315454");
	ap_format_double(buf, 5, 852357.2239315454);
	ck_assert_str_eq(buf, "8523");
	ap_format_double(buf, sizeof buf, -INFINITY);
	ck_assert_str_eq(buf, "-inf");
	ap_format_double(buf, sizeof buf, NAN);
	snprintf(want, sizeof want, "%g", NAN);
	ck_assert_str_eq(buf, want);
}
END_TEST

/* --- the tables, checked by multiplying back: a big integer is 32-bit limbs, low first */

#define TB 32 /* 1024 bits: 5^325 x 2^126 (881 bits) fits */

static void tb_set_u128(uint32_t *b, const uint64_t v[2])
{
	memset(b, 0, TB * sizeof b[0]);
	b[0] = (uint32_t)v[0];
	b[1] = (uint32_t)(v[0] >> 32);
	b[2] = (uint32_t)v[1];
	b[3] = (uint32_t)(v[1] >> 32);
}

/* r = a x b (r distinct from both; the product must fit) */
static void tb_mul(uint32_t *r, const uint32_t *a, const uint32_t *b)
{
	int i, j;

	memset(r, 0, TB * sizeof r[0]);
	for (i = 0; i < TB; i++) {
		uint64_t carry = 0;

		if (a[i] == 0)
			continue;
		for (j = 0; i + j < TB; j++) {
			carry += (uint64_t)a[i] * b[j] + r[i + j];
			r[i + j] = (uint32_t)carry;
			carry >>= 32;
		}
	}
}

static void tb_add(uint32_t *r, const uint32_t *a)
{
	uint64_t carry = 0;
	int i;

	for (i = 0; i < TB; i++) {
		carry += (uint64_t)r[i] + a[i];
		r[i] = (uint32_t)carry;
		carry >>= 32;
	}
}

static int tb_cmp(const uint32_t *a, const uint32_t *b)
{
	int i;

	for (i = TB - 1; i >= 0; i--)
		if (a[i] != b[i])
			return a[i] < b[i] ? -1 : 1;
	return 0;
}

static void tb_pow2(uint32_t *b, int e)
{
	memset(b, 0, TB * sizeof b[0]);
	b[e / 32] = UINT32_C(1) << (e % 32);
}

static int tb_bitlen(const uint32_t *b)
{
	int i, n;

	for (i = TB - 1; i > 0 && b[i] == 0; i--)
		;
	for (n = 0; n < 32 && b[i] >> n; n++)
		;
	return 32 * i + n;
}

/* Entry i of the 5^i table, E, with b the bit length of 5^i: E 2^(b-125) <= 5^i <
 * (E + 1) 2^(b-125), or E = 5^i 2^(125-b) exactly when b < 125. The inverse table, I:
 * (I - 1) 5^i <= 2^(b-1+125) < I 5^i. Also two entries of Ryu's published table. */
START_TEST(test_tables)
{
	uint32_t p5[TB] = { 1 }, five[TB] = { 5 }, e[TB], prod[TB], lim[TB], t[TB];
	uint64_t v[2];
	int i, len;

	ck_assert_int_eq(ap_dtoa_table_entry(1, 1, v), 0); /* ryu/d2s_full_table.h DOUBLE_POW5_INV_SPLIT[1] */
	ck_assert(v[0] == UINT64_C(11068046444225730970) && v[1] == UINT64_C(1844674407370955161));
	ck_assert_int_eq(ap_dtoa_table_entry(1, 0, v), 0); /* DOUBLE_POW5_SPLIT[1] */
	ck_assert(v[0] == 0 && v[1] == UINT64_C(1441151880758558720));
	ck_assert_int_eq(ap_dtoa_table_entry(326, 0, v), -1);
	ck_assert_int_eq(ap_dtoa_table_entry(292, 1, v), -1);
	for (i = 0; i < 326; i++) {
		len = tb_bitlen(p5);
		ck_assert_int_eq(ap_dtoa_table_entry(i, 0, v), 0);
		ck_assert_msg(v[1] >> 61 == 0 && v[1] >> 60 == 1, "5^%d: entry is not 125 bits", i);
		tb_set_u128(e, v);
		if (len <= 125) {
			tb_pow2(t, 125 - len);
			tb_mul(prod, p5, t);
			ck_assert_msg(tb_cmp(prod, e) == 0, "5^%d: entry is not 5^i shifted", i);
		} else {
			tb_pow2(t, len - 125);
			tb_mul(prod, e, t);
			ck_assert_msg(tb_cmp(prod, p5) <= 0, "5^%d: entry too large", i);
			tb_add(prod, t);
			ck_assert_msg(tb_cmp(prod, p5) > 0, "5^%d: entry too small", i);
		}
		if (i < 292) {
			ck_assert_int_eq(ap_dtoa_table_entry(i, 1, v), 0);
			tb_set_u128(e, v);
			tb_mul(prod, e, p5);               /* I 5^i */
			tb_pow2(lim, len - 1 + 125);
			ck_assert_msg(tb_cmp(lim, prod) < 0, "2^k / 5^%d: entry too small", i);
			memcpy(t, e, sizeof t);             /* (I - 1) 5^i = I 5^i - 5^i */
			ck_assert(t[0] != 0);
			t[0]--;
			tb_mul(prod, t, p5);
			ck_assert_msg(tb_cmp(prod, lim) <= 0, "2^k / 5^%d: entry too large", i);
		}
		tb_mul(t, p5, five);
		memcpy(p5, t, sizeof p5);
	}
}
END_TEST

/* Edge cases and their neighbours: powers of two and ten over the whole range, the
 * limits, 2^53 and around, subnormals. */
START_TEST(test_edges)
{
	static const double edge[] = { DBL_MAX, DBL_MIN, DBL_TRUE_MIN, 0x1p53, 0x1p53 - 1, 0x1p53 + 2, 0x1p52,
		                       0x1p-1022 - 0x1p-1074, 1e22, 1e23, 5e-324, 1e-323, 9007199254740993.0,
		                       0.1, 0.2, 0.3, 1.0, 2.0 / 3.0, 1e-5, 1e-4, 1e15, 1e16, 1e17, 1e21 };
	char buf[64];
	size_t i;
	int e, k;

	for (i = 0; i < sizeof edge / sizeof edge[0]; i++) {
		double x = edge[i], nb[] = { x, nextafter(x, 0), nextafter(x, INFINITY), -x };

		for (k = 0; k < 4 && isfinite(nb[k]); k++) { /* DBL_MAX's next is inf */
			assert_round_trip(nb[k]);
			assert_shortest(nb[k]);
			compare_old(nb[k]);
		}
	}
	for (e = -1074; e <= 1023; e++) {
		double x = ldexp(1, e), nb[] = { x, nextafter(x, 0), nextafter(x, INFINITY) };

		for (k = 0; k < 3; k++) {
			assert_round_trip(nb[k]);
			assert_shortest(nb[k]);
			compare_old(nb[k]);
		}
	}
	for (e = -323; e <= 308; e++) {
		double x, nb[3];

		snprintf(buf, sizeof buf, "1e%d", e);
		x = strtod(buf, NULL);
		nb[0] = x, nb[1] = nextafter(x, 0), nb[2] = nextafter(x, INFINITY);
		for (k = 0; k < 3; k++) {
			assert_round_trip(nb[k]);
			assert_shortest(nb[k]);
			compare_old(nb[k]);
		}
		if (e >= -307) { /* a normal power of ten is its own shortest decimal */
			struct ap_dtoa_decimal d;

			ap_dtoa_decimal(x, &d);
			expect(d.digits == 1 && d.exponent == e, "1e%d: %" PRIu64 "e%d", e, d.digits, d.exponent);
		}
	}
}
END_TEST

/* Decimals of exactly 15, 16 and 17 significant digits at random exponents: 15 digits
 * always come back as themselves (a double holds 15), 16 and 17 at most as long. */
START_TEST(test_digit_counts)
{
	uint64_t s = 15;
	char in[64], out[AP_DTOA_SIZE], want[64];
	int i, nd;

	for (i = 0; i < 300000; i++) {
		uint64_t lo = 1, m;
		int e = (int)(rng_next(&s) % 580) - 300, n; /* normal, finite */
		double x;

		nd = 15 + i % 3;
		for (n = 1; n < nd; n++)
			lo *= 10;
		m = lo + rng_next(&s) % (9 * lo);
		if (m % 10 == 0)
			m++;
		snprintf(in, sizeof in, "%" PRIu64 "e%d", m, e);
		x = strtod(in, NULL);
		assert_round_trip(x);
		ap_dtoa_format(out, x);
		if (nd == 15) { /* the input's digits, and printf's %.15g text */
			struct ap_dtoa_decimal d;

			ap_dtoa_decimal(x, &d);
			expect(d.digits == m && d.exponent == e, "%s: %" PRIu64 "e%d", in, d.digits, d.exponent);
			snprintf(want, sizeof want, "%.15g", x);
			expect(strcmp(out, want) == 0, "%s: '%s', expected '%s'", in, out, want);
		} else {
			struct ap_dtoa_decimal d;

			ap_dtoa_decimal(x, &d);
			expect(d.ndigits <= nd, "%s: %d digits", in, d.ndigits);
		}
	}
}
END_TEST

/* Random bit patterns: every exponent, both signs, subnormals one time in 2048; each
 * prints to text that reads back to the same bits. */
START_TEST(test_round_trip_random_bits)
{
	ck_assert(spans_run(1, 10000000, 0, NULL) > 9990000);
}
END_TEST

/* Random subnormals (the bit patterns above hit few): round trip and shortest. */
START_TEST(test_subnormals)
{
	uint64_t s = 2;
	int i;

	for (i = 0; i < 100000; i++) {
		uint64_t bits = rng_next(&s), mask = ((UINT64_C(1) << 52) - 1) >> (rng_next(&s) % 52);
		double x = from_bits(bits & mask); /* any magnitude of subnormal */

		assert_round_trip(x);
		assert_shortest(x);
		compare_old(x);
	}
}
END_TEST

/* No digit fewer reads back, on random bit patterns. */
START_TEST(test_shortest_random)
{
	uint64_t s = 3;
	int i;

	for (i = 0; i < 200000; i++) {
		double x = from_bits(rng_next(&s));

		if (isfinite(x))
			assert_shortest(x);
	}
}
END_TEST

/* The old loop's text on random bit patterns: the same, but for the two explained kinds. */
START_TEST(test_old_random_bits)
{
	long explained;

	ck_assert(spans_run(4, 600000, 1, &explained) > 599000);
	/* one in 2048 is subnormal, and most of those print as before (near DBL_MIN 15
	 * digits are still needed); exact powers of two are one in 2^52 */
	ck_assert_msg(explained < 600, "%ld differences", explained);
}
END_TEST

/* The old loop's text, byte for byte, on 1.2 million numbers like apogee's: not one
 * may differ, not even in the explained ways. */
START_TEST(test_old_apogee_ranges)
{
	ck_assert(spans_run(5, 1200000, 2, NULL) == 1200000);
}
END_TEST

static Suite *dtoa_suite(void)
{
	Suite *s = suite_create("dtoa");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_add_test(core, test_hand_cases);
	tcase_add_test(core, test_decimal);
	tcase_add_test(core, test_format_double);
	tcase_add_test(core, test_tables);
	tcase_add_test(core, test_round_trip_random_bits);
	tcase_add_test(core, test_shortest_random);
	tcase_add_test(core, test_old_random_bits);
	tcase_add_test(core, test_old_apogee_ranges);
	tcase_add_test(limits, test_edges);
	tcase_add_test(limits, test_digit_counts);
	tcase_add_test(limits, test_subnormals);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(dtoa_suite());
}
