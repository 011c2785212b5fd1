/* check_curve.c: thrust curves: the math (impulse, cumulative impulse, the 5 %-of-peak
 * burn time, constant curves) against hand calculations, and the three readers (.eng,
 * CSV, .rse) and the writer: every malformed case an AP_EDATA at its line, every quirk
 * read as meant, multi-motor files, and round trips between the formats. */
#include <config.h>

#include <stdlib.h>
#include <string.h>

#include "curve.h"
#include "testutil.h"
#include "text.h"

/* Parse 'text' as format 'fmt' (path "t.eng" etc. in messages). */
static enum ap_status parse(enum ap_curve_format fmt, const char *text, const char *name, struct ap_curve *c,
                            struct ap_curve_problems *ps, struct ap_diag *d)
{
	static const char *paths[] = { "t.eng", "t.rse", "t.csv" };

	d->msg[0] = '\0';
	return ap_curve_parse(c, fmt, text, strlen(text), paths[fmt], name, ps, d);
}

/* 'text' must fail with AP_EDATA, the message starting "PATH:LINE: " and holding 'what'. */
static void expect_error(enum ap_curve_format fmt, const char *text, int line, const char *what)
{
	static const char *paths[] = { "t.eng", "t.rse", "t.csv" };
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d;
	char prefix[64];
	size_t i;
	int found = 0;

	ck_assert_int_eq(parse(fmt, text, NULL, &c, &ps, &d), AP_EDATA);
	if (line > 0)
		snprintf(prefix, sizeof prefix, "%s:%d: ", paths[fmt], line);
	else
		snprintf(prefix, sizeof prefix, "%s: ", paths[fmt]);
	ck_assert_msg(strncmp(d.msg, prefix, strlen(prefix)) == 0, "'%s' should start with '%s'", d.msg, prefix);
	ck_assert_msg(strstr(d.msg, what) != NULL, "'%s' should say '%s'", d.msg, what);
	for (i = 0; i < ps.n; i++)
		if (!ps.p[i].warning && ps.p[i].line == line)
			found = 1;
	ck_assert_msg(found, "no error at line %d among the %zu problems", line, ps.n);
	ck_assert_uint_eq(c.n, 0);
	ap_curve_free(&c);
}

/* The one warning of a reading, at 'line', holding 'what'. */
static void expect_one_warning(const struct ap_curve_problems *ps, int line, const char *what)
{
	ck_assert_uint_eq(ps->n, 1);
	ck_assert_int_eq(ps->p[0].warning, 1);
	ck_assert_int_eq(ps->p[0].line, line);
	ck_assert_msg(strstr(ps->p[0].msg, what) != NULL, "'%s' should say '%s'", ps->p[0].msg, what);
}

/* --- the math, by hand --- */

START_TEST(test_ramp_impulse)
{
	/* 0 -> 100 N linearly over 2 s, then off: F(t) = 50 t, I(t) = 25 t^2, I = 100 N s */
	static const double t[] = { 0, 2, 2 }, f[] = { 0, 100, 0 };
	struct ap_curve c;
	struct ap_diag d;
	size_t hint = 0;

	ap_curve_init(&c);
	ck_assert_int_eq(ap_curve_set_points(&c, t, f, NULL, 3, &d), AP_OK);
	tu_assert_abs(c.total_impulse, 100, 1e-12);
	tu_assert_abs(ap_curve_impulse(&c, 0.5, &hint), 6.25, 1e-12);
	tu_assert_abs(ap_curve_impulse(&c, 1, &hint), 25, 1e-12);
	tu_assert_abs(ap_curve_impulse(&c, 1.5, &hint), 56.25, 1e-12);
	tu_assert_abs(ap_curve_impulse(&c, 2, &hint), 100, 1e-12);
	tu_assert_abs(ap_curve_impulse(&c, 7, &hint), 100, 1e-12);
	ck_assert(ap_curve_impulse(&c, -1, &hint) == 0);
	tu_assert_abs(ap_curve_thrust(&c, 0.5, &hint), 25, 1e-12);
	tu_assert_abs(ap_curve_average(&c), 50, 1e-12);
	ck_assert(ap_curve_thrust(&c, 2, &hint) == 0);
	ck_assert_int_eq(c.constant, 0);
	ap_curve_free(&c);
}
END_TEST

START_TEST(test_two_level_step)
{
	/* 200 N for 1 s, then 100 N for 2 s: 200 + 200 = 400 N s */
	static const double t[] = { 0, 1, 1, 3, 3 }, f[] = { 200, 200, 100, 100, 0 };
	struct ap_curve c;
	size_t hint = 0;

	ap_curve_init(&c);
	ck_assert_int_eq(ap_curve_set_points(&c, t, f, NULL, 5, NULL), AP_OK);
	tu_assert_abs(c.total_impulse, 400, 1e-12);
	tu_assert_abs(ap_curve_impulse(&c, 0.5, &hint), 100, 1e-12);
	tu_assert_abs(ap_curve_impulse(&c, 1, &hint), 200, 1e-12);
	tu_assert_abs(ap_curve_impulse(&c, 2, &hint), 300, 1e-12);
	ck_assert(ap_curve_thrust(&c, 0.999, &hint) == 200);
	ck_assert(ap_curve_thrust(&c, 1, &hint) == 100); /* the value after the jump */
	ck_assert(ap_curve_thrust(&c, 0, &hint) == 200);
	ck_assert(c.peak == 200);
	ck_assert(c.burn_time == 3);
	ck_assert_int_eq(c.constant, 0);
	ap_curve_free(&c);
}
END_TEST

START_TEST(test_burn_time_5pct)
{
	/* a triangle: 0 -> 100 N at 1 s -> 0 at 3 s. 5 N is reached at 0.05 s on the way
	 * up and left at 3 - 2 * 0.05 = 2.9 s on the way down: 2.85 s. */
	static const double t[] = { 0, 1, 3 }, f[] = { 0, 100, 0 };
	struct ap_curve c;

	ap_curve_init(&c);
	ck_assert_int_eq(ap_curve_set_points(&c, t, f, NULL, 3, NULL), AP_OK);
	tu_assert_abs(ap_curve_burn_time_5pct(&c), 2.85, 1e-12);
	tu_assert_abs(c.total_impulse, 150, 1e-12);
	ap_curve_free(&c);
}
END_TEST

START_TEST(test_constant_detection)
{
	static const double t[] = { 0, 2, 2 }, f[] = { 10, 10, 0 }, t2[] = { 0, 1, 2, 2 }, f2[] = { 10, 10, 10, 0 };
	struct ap_curve c;

	ap_curve_init(&c);
	ck_assert_int_eq(ap_curve_set_constant(&c, 50, 4, NULL), AP_OK);
	ck_assert_int_eq(c.constant, 1);
	tu_assert_abs(c.total_impulse, 200, 1e-12);
	ck_assert_int_eq(ap_curve_set_points(&c, t, f, NULL, 3, NULL), AP_OK);
	ck_assert_int_eq(c.constant, 1);
	/* the same thrust with a point in between is a shaped curve as far as the flag goes */
	ck_assert_int_eq(ap_curve_set_points(&c, t2, f2, NULL, 4, NULL), AP_OK);
	ck_assert_int_eq(c.constant, 0);
	ap_curve_free(&c);
}
END_TEST

/* --- .eng --- */

START_TEST(test_eng_ramp_file)
{
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d = { "" };

	ck_assert_msg(ap_curve_load(&c, tu_path("tests/fixtures/curves/ramp.eng"), NULL, &ps, &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(ps.n, 0);
	ck_assert_str_eq(c.name, "TEST-RAMP");
	ck_assert_str_eq(c.manufacturer, "Apogee-Tests");
	ck_assert_str_eq(c.delays, "P");
	ck_assert(c.diameter == 0.029);
	ck_assert(c.length == 0.124);
	ck_assert(c.m_prop == 0.05);
	ck_assert(c.m_total == 0.12);
	ck_assert_uint_eq(c.n, 4); /* (0, 0) implicit, (1, 50), (2, 100), (2, 0) */
	tu_assert_abs(c.total_impulse, 100, 1e-12);
	tu_assert_abs(ap_curve_impulse(&c, 1, NULL), 25, 1e-12);
	ck_assert(c.burn_time == 2);
	ck_assert(c.peak == 100);
	ck_assert(c.mass == NULL);
	ck_assert_str_eq(c.path, tu_path("tests/fixtures/curves/ramp.eng"));
	ap_curve_free(&c);
}
END_TEST

START_TEST(test_eng_quirks)
{
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d = { "" };

	/* CRLF, tabs, trailing blanks, ';' after numbers, an explicit (0, 0): no problem at all */
	ck_assert_msg(ap_curve_load(&c, tu_path("tests/fixtures/curves/quirks.eng"), NULL, &ps, &d) == AP_OK, "%s",
	              d.msg);
	ck_assert_uint_eq(ps.n, 0);
	ck_assert_str_eq(c.name, "QUIRK-1");
	ck_assert_str_eq(c.manufacturer, "TestWorks");
	ck_assert_str_eq(c.delays, "5-7-10");
	ck_assert(c.diameter == 0.038 && c.length == 0.25 && c.m_prop == 0.2 && c.m_total == 0.45);
	ck_assert_uint_eq(c.n, 4);
	/* 10 (ramp to 40 N in 0.5 s) + 40 (1 s at 40 N) + 20 (down in 1 s) */
	tu_assert_abs(c.total_impulse, 70, 1e-12);
	ck_assert(c.burn_time == 2.5);
	ap_curve_free(&c);
}
END_TEST

START_TEST(test_eng_warnings)
{
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d = { "" };

	ck_assert_msg(ap_curve_load(&c, tu_path("tests/fixtures/curves/nozero.eng"), NULL, &ps, &d) == AP_OK, "%s",
	              d.msg);
	expect_one_warning(&ps, 4, "does not end with thrust 0");
	ck_assert_uint_eq(c.n, 4);
	ck_assert(c.t[3] == 2 && c.f[3] == 0 && c.t[2] == 2 && c.f[2] == 30);
	tu_assert_abs(c.total_impulse, 45, 1e-12); /* 15 + 30 */
	ap_curve_free(&c);

	ck_assert_msg(ap_curve_load(&c, tu_path("tests/fixtures/curves/dup.eng"), NULL, &ps, &d) == AP_OK, "%s",
	              d.msg);
	expect_one_warning(&ps, 4, "duplicate is dropped");
	ck_assert_uint_eq(c.n, 3);
	tu_assert_abs(c.total_impulse, 30, 1e-12);
	ap_curve_free(&c);
}
END_TEST

START_TEST(test_eng_steps)
{
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d;

	/* "0 F" steps up at ignition; a time twice with another thrust is a step, silently */
	ck_assert_int_eq(parse(AP_CURVE_ENG, "S 10 10 0 1 2 M\n0 100\n1 100\n1 50\n2 50\n2 0\n", NULL, &c, &ps, &d), AP_OK);
	ck_assert_uint_eq(ps.n, 0);
	ck_assert_uint_eq(c.n, 5);
	ck_assert(c.t[0] == 0 && c.f[0] == 100);
	tu_assert_abs(c.total_impulse, 150, 1e-12);
	ck_assert(ap_curve_thrust(&c, 0, NULL) == 100);
	ck_assert(ap_curve_thrust(&c, 1, NULL) == 50);
	ap_curve_free(&c);
	/* a constant curve written the RASP way is the paper's constant model */
	ck_assert_int_eq(parse(AP_CURVE_ENG, "K 10 10 P 1 2 M\n0 10\n4 10\n4 0\n", NULL, &c, &ps, &d), AP_OK);
	ck_assert_int_eq(c.constant, 1);
	ap_curve_free(&c);
	/* a UTF-8 byte-order mark before the first line is not part of it */
	ck_assert_int_eq(parse(AP_CURVE_ENG, "\xEF\xBB\xBF; c\nK 10 10 P 1 2 M\n1 10\n2 0\n", NULL, &c, &ps, &d), AP_OK);
	ck_assert_str_eq(c.name, "K");
	ap_curve_free(&c);
	/* "0 0" twice: the second is a duplicate */
	ck_assert_int_eq(parse(AP_CURVE_ENG, "K 10 10 P 1 2 M\n0 0\n0 0\n1 10\n2 0\n", NULL, &c, &ps, &d), AP_OK);
	expect_one_warning(&ps, 3, "duplicate");
	ap_curve_free(&c);
}
END_TEST

START_TEST(test_eng_malformed)
{
	expect_error(AP_CURVE_ENG, "; c\nA 10 10 P 1 2\n1 1\n2 0\n", 2, "has 6 fields");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M X\n1 1\n2 0\n", 1, "has 8 fields");
	expect_error(AP_CURVE_ENG, "A ten 10 P 1 2 M\n1 1\n2 0\n", 1, "diameter (mm) 'ten'");
	expect_error(AP_CURVE_ENG, "A 10 -10 P 1 2 M\n1 1\n2 0\n", 1, "length (mm) '-10'");
	expect_error(AP_CURVE_ENG, "A 10 10 P 0 2 M\n1 1\n2 0\n", 1, "propellant mass");
	expect_error(AP_CURVE_ENG, "A 10 10 P 2 2 M\n1 1\n2 0\n", 1, "not less than the total");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 inf M\n1 1\n2 0\n", 1, "total mass");
	expect_error(AP_CURVE_ENG, "A 10 10 5-x 1 2 M\n1 1\n2 0\n", 1, "delays '5-x'");
	expect_error(AP_CURVE_ENG, "A 10 10 5--7 1 2 M\n1 1\n2 0\n", 1, "delays");
	expect_error(AP_CURVE_ENG, "A 10 10 -5 1 2 M\n1 1\n2 0\n", 1, "delays");
	expect_error(AP_CURVE_ENG, "A 10 10 1.5 1 2 M\n1 1\n2 0\n", 1, "delays");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n1 1 1\n2 0\n", 2, "has 3 fields");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n1\n2 0\n", 2, "has 1 field;");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n1 x\n2 0\n", 2, "not a point of two numbers");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n1 0x10\n2 0\n", 2, "not a point");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n1 5\n0.5 5\n2 0\n", 3, "before the previous point's 1 s");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n1 5\n1 6\n1 7\n2 0\n", 4, "third time");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n1 5\n1.5 -2\n2 0\n", 3, "negative");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n-1 5\n2 0\n", 2, "negative");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n1 5\n2 0\n\n; ok\n3 4\n", 6, "after the final zero (line 3)");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n1 5\n2 0\nB 10 10\n", 4, "has 3 fields");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n; nothing\n", 1, "no thrust points");
	expect_error(AP_CURVE_ENG, "; only comments\n\n", 2, "no motor");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n1 0\n", 1, "no impulse");
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\n1 5\n2 0\x01\n", 3, "control");
}
END_TEST

START_TEST(test_impulse_overflow)
{
	/* 1e308 N from 1 s to 1e300 s: (1e308 + 1e308) / 2 alone exceeds DBL_MAX (about
	 * 1.8e308), so the impulse is infinite from the third line on: an error there, in
	 * every format, and nothing about a missing final zero (the zero was refused) */
	static const double t[] = { 0, 1, 1e300, 1e300 }, f[] = { 0, 1e308, 1e308, 0 };
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d;

	expect_error(AP_CURVE_ENG, "X 54 400 P 0.5 1.2 T\n1 1e308\n1e300 1e308\n1e300 0\n", 3, "overflows");
	ck_assert_int_eq(parse(AP_CURVE_ENG, "X 54 400 P 0.5 1.2 T\n1 1e308\n1e300 1e308\n1e300 0\n", NULL, &c, &ps, &d),
	                 AP_EDATA);
	ck_assert_uint_eq(ps.n, 1);
	expect_error(AP_CURVE_CSV, "time (s),thrust (N)\n1,1e308\n1e300,1e308\n1e300,0\n", 3, "overflows");
	expect_error(AP_CURVE_RSE, "<engine-database>\n<engine-list>\n<engine code=\"A\">\n<data>\n"
	             "<eng-data t=\"1\" f=\"1e308\"/>\n<eng-data t=\"1e300\" f=\"1e308\"/>\n"
	             "<eng-data t=\"1e300\" f=\"0\"/>\n</data>\n</engine>\n</engine-list>\n</engine-database>\n", 6,
	             "overflows");
	/* 1e308 N for 1e10 s: each point is fine, the impulse 1e318 N s is not */
	expect_error(AP_CURVE_ENG, "X 54 400 P 0.5 1.2 T\n0 1e308\n1e10 1e308\n1e10 0\n", 3, "overflows");
	/* the library refuses a non-finite total impulse too */
	ap_curve_init(&c);
	ck_assert_int_eq(ap_curve_set_points(&c, t, f, NULL, 4, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "overflows") != NULL, "%s", d.msg);
	ck_assert_uint_eq(c.n, 0);
}
END_TEST

START_TEST(test_too_many_points)
{
	/* a header, then the points (i s, 1 N) for i = 1..N+9 and a final zero: with the
	 * implicit (0, 0) the file's point at i is point i + 1, so point N + 1 (the limit
	 * passed) is i = N, on line N + 1: one error there, naming the limit, and no other */
	enum { N = AP_CURVE_MAX_POINTS };
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d;
	char *text = malloc((size_t)(N + 20) * 24), *p = text, num[32];
	int i;

	ck_assert_ptr_nonnull(text);
	p += sprintf(p, "X 54 400 P 0.5 1.2 T\n");
	for (i = 1; i <= N + 9; i++)
		p += sprintf(p, "%d 1\n", i);
	p += sprintf(p, "%d 0\n", N + 10);
	ck_assert_int_eq(ap_curve_parse(&c, AP_CURVE_ENG, text, (size_t)(p - text), "t.eng", NULL, &ps, &d), AP_EDATA);
	ck_assert_uint_eq(ps.n, 1);
	ck_assert_uint_eq(ps.more, 0);
	ck_assert_int_eq(ps.p[0].line, N + 1);
	snprintf(num, sizeof num, "at most %d", N);
	ck_assert_msg(strstr(ps.p[0].msg, num) != NULL, "%s", ps.p[0].msg);
	snprintf(num, sizeof num, "t.eng:%d: ", N + 1);
	ck_assert_msg(strncmp(d.msg, num, strlen(num)) == 0, "%s", d.msg);
	/* one point fewer (the final zero as point N) is fine */
	p = text;
	p += sprintf(p, "X 54 400 P 0.5 1.2 T\n");
	for (i = 1; i <= N - 2; i++)
		p += sprintf(p, "%d 1\n", i);
	p += sprintf(p, "%d 0\n", N - 1);
	ck_assert_int_eq(ap_curve_parse(&c, AP_CURVE_ENG, text, (size_t)(p - text), "t.eng", NULL, &ps, &d), AP_OK);
	ck_assert_uint_eq(c.n, N);
	ap_curve_free(&c);
	free(text);
}
END_TEST

START_TEST(test_messages)
{
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d;
	char spec[4200];

	/* one field: "1 field", in a header and in a point */
	expect_error(AP_CURVE_ENG, "A\n1 1\n2 0\n", 1, "the header has 1 field;");
	/* CR-only line ends (classic Mac OS) read as line ends: the ramp of 0.5 x 5 N x 1 s + 5 N x
	 * ... here (0, 0), (1, 5), (2, 0): 2.5 + 2.5 = 5 N s; a problem names its CR-ended line */
	ck_assert_int_eq(parse(AP_CURVE_ENG, "A 10 10 P 1 2 M\r1 5\r2 0\r", NULL, &c, &ps, &d), AP_OK);
	ck_assert_uint_eq(ps.n, 0);
	ck_assert_uint_eq(c.n, 3);
	tu_assert_abs(c.total_impulse, 5, 1e-12);
	ap_curve_free(&c);
	ck_assert_int_eq(parse(AP_CURVE_CSV, "# motor: M\rtime (s),thrust (N)\r1,5\r2,0\r", NULL, &c, &ps, &d), AP_OK);
	ck_assert_str_eq(c.name, "M");
	tu_assert_abs(c.total_impulse, 5, 1e-12);
	ap_curve_free(&c);
	expect_error(AP_CURVE_ENG, "A 10 10 P 1 2 M\r1 5\r0.5 5\r2 0\r", 3, "before the previous");
	/* a CSV without its header: one error, not a second about no impulse */
	ck_assert_int_eq(parse(AP_CURVE_CSV, "1,5\n2,0\n", NULL, &c, &ps, &d), AP_EDATA);
	ck_assert_uint_eq(ps.n, 1);
	ck_assert_int_eq(ps.p[0].line, 1);
	ck_assert_msg(strstr(ps.p[0].msg, "the header is missing") != NULL, "%s", ps.p[0].msg);
	/* FILE: with an empty NAME */
	snprintf(spec, sizeof spec, "%s:", tu_path("tests/fixtures/curves/ramp.eng"));
	ck_assert_int_eq(ap_curve_load(&c, spec, NULL, &ps, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, "the motor name after ':' is empty") != NULL, "%s", d.msg);
	ck_assert_uint_eq(c.n, 0);
}
END_TEST

START_TEST(test_eng_all_problems)
{
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d;

	/* one pass finds every problem: a bad point, a duplicate, a decrease, a missing zero */
	ck_assert_int_eq(parse(AP_CURVE_ENG, "A 10 10 P 1 2 M\n1 x\n1 5\n1 5\n0.5 1\n2 4\n", NULL, &c, &ps, &d),
	                 AP_EDATA);
	ck_assert_uint_eq(ps.n, 4);
	ck_assert(ps.p[0].line == 2 && !ps.p[0].warning);
	ck_assert(ps.p[1].line == 4 && ps.p[1].warning);
	ck_assert(ps.p[2].line == 5 && !ps.p[2].warning);
	ck_assert(ps.p[3].line == 6 && ps.p[3].warning); /* no final zero after 2 s */
	ck_assert_msg(strstr(ps.p[3].msg, "does not end with thrust 0") != NULL, "%s", ps.p[3].msg);
	ck_assert_msg(strncmp(d.msg, "t.eng:2: ", 9) == 0, "%s", d.msg);
}
END_TEST

START_TEST(test_eng_multi)
{
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d = { "" };
	char spec[4200], names[4][64], *text;
	size_t len;

	/* several motors and no name: an error listing them, not the first silently */
	ck_assert_int_eq(ap_curve_load(&c, tu_path("tests/fixtures/curves/multi.eng"), NULL, &ps, &d), AP_EDATA);
	snprintf(spec, sizeof spec, "%s holds 2 motors (ALPHA, BETA): name one as %s:NAME",
	         tu_path("tests/fixtures/curves/multi.eng"), tu_path("tests/fixtures/curves/multi.eng"));
	ck_assert_str_eq(d.msg, spec);
	ck_assert_uint_eq(ps.n, 1);
	ck_assert(ps.p[0].line == 0 && !ps.p[0].warning);
	ck_assert_uint_eq(c.n, 0);
	ck_assert_msg(ap_curve_load(&c, tu_path("tests/fixtures/curves/multi.eng"), "ALPHA", &ps, &d) == AP_OK, "%s",
	              d.msg);
	ck_assert_str_eq(c.name, "ALPHA");
	ck_assert_str_eq(c.delays, "3-5");
	tu_assert_abs(c.total_impulse, 10, 1e-12);
	ap_curve_free(&c);
	ck_assert_msg(ap_curve_load(&c, tu_path("tests/fixtures/curves/multi.eng"), "BETA", &ps, &d) == AP_OK, "%s",
	              d.msg);
	ck_assert_str_eq(c.name, "BETA");
	ck_assert_int_eq(c.constant, 1);
	tu_assert_abs(c.total_impulse, 20, 1e-12);
	ap_curve_free(&c);
	snprintf(spec, sizeof spec, "%s:BETA", tu_path("tests/fixtures/curves/multi.eng"));
	ck_assert_msg(ap_curve_load(&c, spec, NULL, &ps, &d) == AP_OK, "%s", d.msg);
	ck_assert_str_eq(c.name, "BETA");
	ck_assert_str_eq(c.path, spec);
	ap_curve_free(&c);
	snprintf(spec, sizeof spec, "%s:GAMMA", tu_path("tests/fixtures/curves/multi.eng"));
	ck_assert_int_eq(ap_curve_load(&c, spec, NULL, &ps, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, "no motor named 'GAMMA'; the file has 'ALPHA', 'BETA'") != NULL, "%s", d.msg);
	ck_assert_uint_eq(c.n, 0);
	/* a motor cut short by the next header: a missing final zero (warning), then the next */
	ck_assert_int_eq(parse(AP_CURVE_ENG, "A 1 1 P 1 2 M\n1 5\nB 1 1 P 1 2 M\n1 5\n2 0\n", "B", &c, &ps, &d), AP_OK);
	expect_one_warning(&ps, 2, "does not end with thrust 0");
	ck_assert_str_eq(c.name, "B");
	tu_assert_abs(c.total_impulse, 5, 1e-12); /* up to 5 N in 1 s, down in 1 s: 2.5 + 2.5 */
	ap_curve_free(&c);
	/* a missing name is reported with the file's other errors */
	ck_assert_int_eq(parse(AP_CURVE_ENG, "A 1 1 P 1 2 M\n1 x\n2 0\n", "B", &c, &ps, &d), AP_EDATA);
	ck_assert_uint_eq(ps.n, 2);
	ck_assert_int_eq(ps.p[1].line, 0);
	ck_assert_msg(strstr(ps.p[1].msg, "no motor named 'B'; the file has 'A'") != NULL, "%s", ps.p[1].msg);

	/* two motors of one name: an error at the second, naming the first's line */
	ck_assert_int_eq(parse(AP_CURVE_ENG, "A 1 1 P 1 2 M\n1 5\n2 0\nB 1 1 P 1 2 M\n1 5\n2 0\n"
	                       "A 1 1 P 1 2 M\n1 5\n2 0\n", "B", &c, &ps, &d), AP_EDATA);
	ck_assert_str_eq(d.msg, "t.eng:7: a second motor named 'A' (the first is at line 1); each motor of a file "
	                 "needs a name of its own");
	ck_assert_uint_eq(c.n, 0);
	expect_error(AP_CURVE_RSE, "<engine-database>\n<engine-list>\n<engine code=\"A\">\n<data>\n"
	             "<eng-data t=\"1\" f=\"10\"/>\n<eng-data t=\"2\" f=\"0\"/>\n</data>\n</engine>\n"
	             "<engine code=\"A\">\n<data>\n<eng-data t=\"1\" f=\"10\"/>\n<eng-data t=\"2\" f=\"0\"/>\n</data>\n"
	             "</engine>\n</engine-list>\n</engine-database>\n", 9, "the first is at line 3");

	ck_assert_int_eq(ap_text_read_file(tu_path("tests/fixtures/curves/multi.eng"), 1 << 20, &text, &len, &d), AP_OK);
	ck_assert_uint_eq(ap_curve_names(AP_CURVE_ENG, text, len, names, 4), 2);
	ck_assert_str_eq(names[0], "ALPHA");
	ck_assert_str_eq(names[1], "BETA");
	ck_assert_uint_eq(ap_curve_names(AP_CURVE_ENG, text, len, names, 1), 1);
	free(text);
}
END_TEST

START_TEST(test_load_errors)
{
	struct ap_curve c;
	struct ap_diag d = { "" };

	ck_assert_int_eq(ap_curve_load(&c, tu_path("tests/fixtures/curves/ramp.txt"), NULL, NULL, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, ".eng (RASP), .rse (RockSim) or .csv") != NULL, "%s", d.msg);
	ck_assert_int_eq(ap_curve_load(&c, tu_path("tests/fixtures/curves/none.eng"), NULL, NULL, &d), AP_EDATA);
	ck_assert_int_eq(ap_curve_load(&c, tu_path("tests/fixtures/curves"), NULL, NULL, &d), AP_EDATA);
}
END_TEST

/* --- CSV --- */

START_TEST(test_csv_metadata)
{
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d = { "" };

	ck_assert_msg(ap_curve_load(&c, tu_path("tests/fixtures/curves/meta.csv"), NULL, &ps, &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(ps.n, 0);
	ck_assert_str_eq(c.name, "TRI-600");
	ck_assert_str_eq(c.manufacturer, "Apogee Tests");
	ck_assert_str_eq(c.delays, "6-10");
	ck_assert(c.diameter == 0.054 && c.length == 0.4025);
	ck_assert(c.m_prop == 0.31 && c.m_total == 0.705);
	ck_assert(c.throat_diameter == 0.0082 && c.exit_diameter == 0.021);
	ck_assert_uint_eq(c.n, 3);
	tu_assert_abs(c.total_impulse, 600, 1e-12); /* 300 N x 4 s / 2 */
	ck_assert(c.peak == 300 && c.burn_time == 4);
	ap_curve_free(&c);
}
END_TEST

START_TEST(test_csv_points)
{
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d;

	/* no metadata at all is fine (the header fields stay 0 or ""); the same point rules */
	ck_assert_int_eq(parse(AP_CURVE_CSV, "time (s),thrust (N)\n0,20\n1,20\n1,10\n2,10\n", NULL, &c, &ps, &d), AP_OK);
	expect_one_warning(&ps, 5, "does not end with thrust 0");
	ck_assert_uint_eq(c.n, 5); /* (0, 20) (1, 20) (1, 10) (2, 10) (2, 0) */
	tu_assert_abs(c.total_impulse, 30, 1e-12);
	ck_assert(c.name[0] == '\0' && c.m_prop == 0 && c.diameter == 0);
	ap_curve_free(&c);
	ck_assert_int_eq(parse(AP_CURVE_CSV, "# motor: X\ntime (s),thrust (N)\n1,5\n1,5\n2,0\n", "X", &c, &ps, &d), AP_OK);
	expect_one_warning(&ps, 4, "duplicate");
	ck_assert_str_eq(c.path, "t.csv:X");
	ap_curve_free(&c);
}
END_TEST

START_TEST(test_csv_malformed)
{
	expect_error(AP_CURVE_CSV, "# c\ntime,thrust\n1,5\n2,0\n", 2, "header must be 'time (s),thrust (N)'");
	expect_error(AP_CURVE_CSV, "time (s),thrust (N),mass (kg)\n1,5\n2,0\n", 1, "header");
	expect_error(AP_CURVE_CSV, "time (s),thrust (N)\n1,5,3\n2,0\n", 2, "two comma-separated numbers");
	expect_error(AP_CURVE_CSV, "time (s),thrust (N)\n1\n2,0\n", 2, "two comma-separated numbers");
	expect_error(AP_CURVE_CSV, "time (s),thrust (N)\n1,five\n2,0\n", 2, "not two numbers");
	expect_error(AP_CURVE_CSV, "time (s),thrust (N)\n1,5\n0.5,5\n2,0\n", 3, "before the previous point's 1 s");
	expect_error(AP_CURVE_CSV, "time (s),thrust (N)\n1,5\n1,4\n1,3\n2,0\n", 4, "third time");
	expect_error(AP_CURVE_CSV, "time (s),thrust (N)\n1,-5\n2,0\n", 2, "negative");
	expect_error(AP_CURVE_CSV, "time (s),thrust (N)\n1,5\n2,0\n3,1\n", 4, "after the final zero (line 3)");
	expect_error(AP_CURVE_CSV, "# diameter (mm): wide\ntime (s),thrust (N)\n1,5\n2,0\n", 1,
	             "'diameter (mm)' is 'wide'");
	expect_error(AP_CURVE_CSV, "# total (kg): -1\ntime (s),thrust (N)\n1,5\n2,0\n", 1, "not a positive number");
	expect_error(AP_CURVE_CSV, "# delays: 3,5\ntime (s),thrust (N)\n1,5\n2,0\n", 1, "delays '3,5'");
	expect_error(AP_CURVE_CSV, "# motor: A\n# motor: B\ntime (s),thrust (N)\n1,5\n2,0\n", 2,
	             "second time (first at line 1)");
	expect_error(AP_CURVE_CSV, "# motor:\ntime (s),thrust (N)\n1,5\n2,0\n", 1, "no value");
	expect_error(AP_CURVE_CSV, "# propellant (kg): 2\n# total (kg): 1\ntime (s),thrust (N)\n1,5\n2,0\n", 2,
	             "not less than the total");
	expect_error(AP_CURVE_CSV, "# only comments\n", 1, "no header");
	expect_error(AP_CURVE_CSV, "time (s),thrust (N)\n", 1, "no thrust points");
}
END_TEST

/* --- .rse --- */

START_TEST(test_rse_engines)
{
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d = { "" };
	char names[4][64], *text;
	size_t len;

	ck_assert_int_eq(ap_curve_load(&c, tu_path("tests/fixtures/curves/two.rse"), NULL, &ps, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, "two.rse holds 2 motors (T-100, T-200): name one as ") != NULL, "%s", d.msg);
	ck_assert_msg(ap_curve_load(&c, tu_path("tests/fixtures/curves/two.rse"), "T-100", &ps, &d) == AP_OK, "%s",
	              d.msg);
	ck_assert_uint_eq(ps.n, 0);
	ck_assert_str_eq(c.name, "T-100");
	ck_assert_str_eq(c.manufacturer, "Apogee Tests");
	ck_assert_str_eq(c.delays, "4-8");
	ck_assert(c.diameter == 0.029 && c.length == 0.124);
	ck_assert(c.m_total == 0.12 && c.m_prop == 0.05);          /* grams in the file */
	ck_assert(c.throat_diameter == 0.005 && c.exit_diameter == 0.0125);
	ck_assert_uint_eq(c.n, 4);
	tu_assert_abs(c.total_impulse, 100, 1e-12);
	ck_assert(c.mass != NULL);
	ck_assert(c.mass[0] == 0.12 && c.mass[1] == 0.1075 && c.mass[2] == 0.07 && c.mass[3] == 0.07);
	ap_curve_free(&c);

	ck_assert_msg(ap_curve_load(&c, tu_path("tests/fixtures/curves/two.rse"), "T-200", &ps, &d) == AP_OK, "%s",
	              d.msg);
	ck_assert_str_eq(c.name, "T-200");
	ck_assert_str_eq(c.delays, "P");
	ck_assert_int_eq(c.constant, 1);
	ck_assert(c.mass == NULL);
	tu_assert_abs(c.total_impulse, 200, 1e-12);
	ap_curve_free(&c);

	ck_assert_int_eq(ap_curve_load(&c, tu_path("tests/fixtures/curves/two.rse"), "T-300", &ps, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, "no motor named 'T-300'; the file has 'T-100', 'T-200'") != NULL, "%s", d.msg);

	ck_assert_int_eq(ap_text_read_file(tu_path("tests/fixtures/curves/two.rse"), 1 << 20, &text, &len, &d), AP_OK);
	ck_assert_uint_eq(ap_curve_names(AP_CURVE_RSE, text, len, names, 4), 2);
	ck_assert_str_eq(names[1], "T-200");
	free(text);
}
END_TEST

#define RSE_HEAD "<engine-database>\n<engine-list>\n"
#define RSE_TAIL "</engine-list>\n</engine-database>\n"
#define RSE_DATA "<data>\n<eng-data t=\"1\" f=\"10\"/>\n<eng-data t=\"2\" f=\"0\"/>\n</data>\n"

START_TEST(test_rse_malformed)
{
	struct ap_curve_problems ps;
	struct ap_curve c;
	struct ap_diag d;

	expect_error(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\">\n" RSE_DATA "</engine>\n</engine-lis>\n", 9,
	             "malformed XML: mismatched tag");
	expect_error(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\" dia=\"1\" dia=\"2\">\n", 3, "malformed XML");
	expect_error(AP_CURVE_RSE, "<motors/>\n", 1, "root element is <motors>");
	expect_error(AP_CURVE_RSE, "<?xml version=\"1.0\"?>\n<!DOCTYPE e [<!ENTITY x \"y\">]>\n<engine-database/>\n", 2,
	             "DOCTYPE");
	expect_error(AP_CURVE_RSE, RSE_HEAD "<engine dia=\"1\">\n" RSE_DATA "</engine>\n" RSE_TAIL, 3, "needs a code");
	/* a character reference XML allows (U+FDD0, a noncharacter) that text may not hold */
	expect_error(AP_CURVE_RSE, RSE_HEAD "<engine code=\"M&#xFDD0;\">\n" RSE_DATA "</engine>\n" RSE_TAIL, 3,
	             "code=\"...\" holds a noncharacter U+FDD0 in column 2");
	expect_error(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\" len=\"long\">\n" RSE_DATA "</engine>\n" RSE_TAIL, 3,
	             "len=\"long\"");
	expect_error(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\" initWt=\"10\" propWt=\"10\">\n" RSE_DATA "</engine>\n"
	             RSE_TAIL, 3, "not less than initWt");
	expect_error(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\" delays=\"4;8\">\n" RSE_DATA "</engine>\n" RSE_TAIL, 3,
	             "delays=\"4;8\"");
	expect_error(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\">\n<data>\n<eng-data t=\"1\"/>\n</data>\n</engine>\n"
	             RSE_TAIL, 5, "needs t=");
	expect_error(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\">\n<data>\n<eng-data t=\"1\" f=\"5\"/>\n"
	             "<eng-data t=\"0.5\" f=\"5\"/>\n<eng-data t=\"2\" f=\"0\"/>\n</data>\n</engine>\n" RSE_TAIL, 6,
	             "before the previous");
	expect_error(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\">\n" RSE_DATA RSE_DATA "</engine>\n" RSE_TAIL, 8,
	             "second <data>");
	expect_error(AP_CURVE_RSE, RSE_HEAD RSE_TAIL, 0, "no <engine>");
	expect_error(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\">\n</engine>\n" RSE_TAIL, 3, "no thrust points");

	/* an Itot more than 1 % from the points' 10 N s names both numbers */
	expect_error(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\" Itot=\"10.2\">\n" RSE_DATA "</engine>\n" RSE_TAIL, 3,
	             "Itot is 10.2 N s but the points give 10 N s");
	/* ... and within 1 % is fine */
	ck_assert_int_eq(parse(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\" Itot=\"10.09\">\n" RSE_DATA "</engine>\n"
	                 RSE_TAIL, NULL, &c, &ps, &d), AP_OK);
	ck_assert_uint_eq(ps.n, 0);
	ap_curve_free(&c);

	/* warnings: an unknown element, and masses on only some points */
	ck_assert_int_eq(parse(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\">\n<extra/>\n" RSE_DATA "</engine>\n" RSE_TAIL,
	                 NULL, &c, &ps, &d), AP_OK);
	expect_one_warning(&ps, 4, "unknown element <extra>");
	ap_curve_free(&c);
	ck_assert_int_eq(parse(AP_CURVE_RSE, RSE_HEAD "<engine code=\"A\">\n<data>\n<eng-data t=\"1\" f=\"10\" m=\"5\"/>\n"
	                 "<eng-data t=\"2\" f=\"0\"/>\n</data>\n</engine>\n" RSE_TAIL, NULL, &c, &ps, &d), AP_OK);
	expect_one_warning(&ps, 3, "have no mass");
	ck_assert(c.mass == NULL);
	ap_curve_free(&c);
}
END_TEST

/* --- the writer and round trips --- */

/* Every field and point of 'a' and 'b' the same, exactly; 'skip' may leave out the masses
 * (SKIP_MASS: CSV and .eng have none) and the nozzle (SKIP_NOZZLE: .eng has none). */
#define SKIP_MASS 1
#define SKIP_NOZZLE 2
static void assert_same(const struct ap_curve *a, const struct ap_curve *b, int skip)
{
	size_t i;

	ck_assert_str_eq(a->name, b->name);
	ck_assert_str_eq(a->manufacturer, b->manufacturer);
	ck_assert_str_eq(a->delays, b->delays);
	ck_assert_msg(a->diameter == b->diameter, "diameter %.17g != %.17g", a->diameter, b->diameter);
	ck_assert_msg(a->length == b->length, "length %.17g != %.17g", a->length, b->length);
	ck_assert_msg(a->m_prop == b->m_prop, "m_prop %.17g != %.17g", a->m_prop, b->m_prop);
	ck_assert_msg(a->m_total == b->m_total, "m_total %.17g != %.17g", a->m_total, b->m_total);
	ck_assert_msg((skip & SKIP_NOZZLE) || a->throat_diameter == b->throat_diameter, "throat %.17g != %.17g",
	              a->throat_diameter, b->throat_diameter);
	ck_assert_msg((skip & SKIP_NOZZLE) || a->exit_diameter == b->exit_diameter, "exit %.17g != %.17g",
	              a->exit_diameter, b->exit_diameter);
	ck_assert_uint_eq(a->n, b->n);
	for (i = 0; i < a->n; i++) {
		ck_assert_msg(a->t[i] == b->t[i], "t[%zu] %.17g != %.17g", i, a->t[i], b->t[i]);
		ck_assert_msg(a->f[i] == b->f[i], "f[%zu] %.17g != %.17g", i, a->f[i], b->f[i]);
	}
	ck_assert(a->total_impulse == b->total_impulse);
	ck_assert_int_eq(a->constant, b->constant);
	if (skip & SKIP_MASS)
		return;
	ck_assert((a->mass == NULL) == (b->mass == NULL));
	for (i = 0; a->mass && i < a->n; i++)
		ck_assert_msg(a->mass[i] == b->mass[i], "mass[%zu] %.17g != %.17g", i, a->mass[i], b->mass[i]);
}

/* Write 'c' as 'fmt', read it back into 'back', and check that writing that again gives
 * the same bytes. */
static void round_trip(const struct ap_curve *c, enum ap_curve_format fmt, struct ap_curve *back)
{
	struct ap_curve_problems ps;
	struct ap_diag d = { "" };
	char *out, *out2;
	size_t len, len2;

	ck_assert_msg(ap_curve_write(c, fmt, &out, &len, &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(strlen(out), len);
	ck_assert_msg(ap_curve_parse(back, fmt, out, len, "w", NULL, &ps, &d) == AP_OK, "%s\n%s", d.msg, out);
	ck_assert_msg(ps.n == 0, "%s\n%s", ps.p[0].msg, out);
	ck_assert_int_eq(ap_curve_write(back, fmt, &out2, &len2, &d), AP_OK);
	ck_assert_msg(len == len2 && memcmp(out, out2, len) == 0, "not byte-stable:\n%s\n---\n%s", out, out2);
	free(out);
	free(out2);
}

START_TEST(test_round_trip_formats)
{
	static const char *files[] = { "tests/fixtures/curves/ramp.eng", "tests/fixtures/curves/quirks.eng",
	                               "tests/fixtures/curves/multi.eng:BETA", "tests/fixtures/curves/dup.eng" };
	struct ap_curve c, r, s2, e;
	struct ap_diag d = { "" };
	size_t i;

	for (i = 0; i < sizeof files / sizeof files[0]; i++) {
		ck_assert_msg(ap_curve_load(&c, tu_path(files[i]), NULL, NULL, &d) == AP_OK, "%s", d.msg);
		round_trip(&c, AP_CURVE_RSE, &r);
		assert_same(&c, &r, 0);
		round_trip(&r, AP_CURVE_CSV, &s2);
		assert_same(&c, &s2, 0);
		round_trip(&s2, AP_CURVE_ENG, &e);
		assert_same(&c, &e, 0);
		ap_curve_free(&c), ap_curve_free(&r), ap_curve_free(&s2), ap_curve_free(&e);
	}
	/* .rse keeps the masses and the nozzle; CSV keeps the nozzle */
	ck_assert_msg(ap_curve_load(&c, tu_path("tests/fixtures/curves/two.rse"), "T-100", NULL, &d) == AP_OK, "%s",
	              d.msg);
	round_trip(&c, AP_CURVE_RSE, &r);
	assert_same(&c, &r, 0);
	round_trip(&c, AP_CURVE_CSV, &s2);
	assert_same(&c, &s2, SKIP_MASS);
	ck_assert(s2.mass == NULL);
	/* .eng: the blank in the manufacturer becomes '-' */
	round_trip(&c, AP_CURVE_ENG, &e);
	ck_assert_str_eq(e.manufacturer, "Apogee-Tests");
	ck_assert(e.throat_diameter == 0 && e.exit_diameter == 0 && e.mass == NULL);
	ap_curve_free(&c), ap_curve_free(&r), ap_curve_free(&s2), ap_curve_free(&e);
	ck_assert_msg(ap_curve_load(&c, tu_path("tests/fixtures/curves/meta.csv"), NULL, NULL, &d) == AP_OK, "%s", d.msg);
	round_trip(&c, AP_CURVE_RSE, &r);
	assert_same(&c, &r, 0);
	round_trip(&r, AP_CURVE_CSV, &s2);
	assert_same(&c, &s2, 0);
	ap_curve_free(&c), ap_curve_free(&r), ap_curve_free(&s2);
}
END_TEST

/* A uniform double in [0, 1) from a small LCG, so the test is the same on every run. */
static double lcg(unsigned long long *s)
{
	*s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
	return (double)(*s >> 11) / 9007199254740992.0;
}

START_TEST(test_round_trip_random)
{
	/* numbers with all 17 digits, over many decades: each must read back exactly */
	static const enum ap_curve_format fmts[] = { AP_CURVE_ENG, AP_CURVE_RSE, AP_CURVE_CSV };
	unsigned long long seed = 42;
	double t[40], f[40], m[40];
	struct ap_curve c, back;
	size_t k, i, j;

	for (k = 0; k < 60; k++) {
		double scale = pow(10, floor(lcg(&seed) * 16) - 8);

		ap_curve_init(&c);
		snprintf(c.name, sizeof c.name, "R-%zu", k);
		snprintf(c.manufacturer, sizeof c.manufacturer, "Rand");
		snprintf(c.delays, sizeof c.delays, "%zu-%zu", k, k + 3);
		c.diameter = lcg(&seed) * scale;
		c.length = lcg(&seed) * 1e3 * scale + 1e-300;
		c.m_prop = lcg(&seed) * scale + 1e-200;
		c.m_total = c.m_prop * (1 + lcg(&seed)) + 1e-200;
		c.throat_diameter = k % 2 ? lcg(&seed) * 1e-2 : 0;
		c.exit_diameter = k % 3 ? lcg(&seed) * 7e-2 : 0;
		t[0] = 0;
		f[0] = k % 4 ? 0 : lcg(&seed) * 1e6;
		m[0] = c.m_total;
		for (i = 1; i < 39; i++) {
			t[i] = t[i - 1] + (i % 7 == 3 ? 0 : lcg(&seed) * scale);
			f[i] = lcg(&seed) * 1e5 / scale + 1;
			m[i] = m[i - 1] * lcg(&seed);
		}
		t[39] = t[38] + lcg(&seed) + 1e-3;
		f[39] = 0;
		m[39] = m[38];
		ck_assert_int_eq(ap_curve_set_points(&c, t, f, m, 40, NULL), AP_OK);
		for (j = 0; j < 3; j++) {
			round_trip(&c, fmts[j], &back);
			assert_same(&c, &back, fmts[j] == AP_CURVE_RSE ? 0 : fmts[j] == AP_CURVE_CSV ? SKIP_MASS
			            : SKIP_MASS | SKIP_NOZZLE);
			ap_curve_free(&back);
		}
		ap_curve_free(&c);
	}
}
END_TEST

/* U+FFFE and U+FFFF (noncharacters) have no place in XML 1.0 (found by fuzz_curve_csv):
 * the readers refuse them, naming the line; a curve that holds them all the same (built,
 * not read) is written with U+FFFD (EF BF BD) there, so the file reads back */
START_TEST(test_write_rse_xml_chars)
{
	struct ap_curve c, back;
	struct ap_curve_problems ps;
	struct ap_diag d = { "" };
	char *out;
	size_t len;

	ck_assert_int_eq(parse(AP_CURVE_CSV, "# motor: M\xEF\xBF\xBF\n# manufacturer: a\xEF\xBF\xBE" "b\n"
	                       "time (s),thrust (N)\n1,5\n2,0\n", NULL, &c, &ps, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, ":1: noncharacter U+FFFF in column 11"), "%s", d.msg);
	ck_assert_int_eq(parse(AP_CURVE_CSV, "# motor: M\n# manufacturer: ab\ntime (s),thrust (N)\n1,5\n2,0\n", NULL,
	                       &c, &ps, &d), AP_OK);
	snprintf(c.name, sizeof c.name, "M\xEF\xBF\xBF");
	snprintf(c.manufacturer, sizeof c.manufacturer, "a\xEF\xBF\xBE" "b");
	ck_assert_msg(ap_curve_write(&c, AP_CURVE_RSE, &out, &len, &d) == AP_OK, "%s", d.msg);
	ck_assert_msg(strstr(out, "code=\"M\xEF\xBF\xBD\"") && strstr(out, "mfg=\"a\xEF\xBF\xBD" "b\""), "%s", out);
	ck_assert_msg(!strstr(out, "\xEF\xBF\xBF") && !strstr(out, "\xEF\xBF\xBE"), "%s", out);
	ck_assert_msg(ap_curve_parse(&back, AP_CURVE_RSE, out, len, "w.rse", NULL, NULL, &d) == AP_OK, "%s", d.msg);
	ck_assert_str_eq(back.name, "M\xEF\xBF\xBD");
	ck_assert_str_eq(back.manufacturer, "a\xEF\xBF\xBD" "b");
	free(out);
	ap_curve_free(&back);
	ap_curve_free(&c);
}
END_TEST

START_TEST(test_write_eng)
{
	struct ap_curve c;
	struct ap_diag d = { "" };
	char *out;
	size_t len;

	/* a constant curve (the catalog's model) written as .eng: "0 F" at ignition */
	ap_curve_init(&c);
	ck_assert_int_eq(ap_curve_set_constant(&c, 2500, 12.5, NULL), AP_OK);
	ck_assert_int_eq(ap_curve_write(&c, AP_CURVE_ENG, &out, &len, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "no name, diameter, length, delays, propellant mass, total mass, manufacturer"), "%s",
	              d.msg);
	snprintf(c.name, sizeof c.name, "My Motor");
	snprintf(c.manufacturer, sizeof c.manufacturer, "Home Made");
	snprintf(c.delays, sizeof c.delays, "P");
	c.diameter = 0.5;
	c.length = 2;
	ck_assert_int_eq(ap_curve_write(&c, AP_CURVE_ENG, &out, &len, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "no propellant mass, total mass") != NULL, "%s", d.msg);
	c.m_prop = 300;
	c.m_total = 410.5;
	ck_assert_msg(ap_curve_write(&c, AP_CURVE_ENG, &out, &len, &d) == AP_OK, "%s", d.msg);
	ck_assert_str_eq(out, "; thrust curve written by apogee\nMy-Motor 500 2000 P 300 410.5 Home-Made\n"
	                 "0 2500\n12.5 2500\n12.5 0\n");
	free(out);
	ck_assert_msg(ap_curve_write(&c, AP_CURVE_CSV, &out, &len, &d) == AP_OK, "%s", d.msg);
	ck_assert_str_eq(out, "# thrust curve written by apogee\n# motor: My Motor\n# manufacturer: Home Made\n"
	                 "# delays: P\n# diameter (mm): 500\n# length (mm): 2000\n# propellant (kg): 300\n"
	                 "# total (kg): 410.5\ntime (s),thrust (N)\n0,2500\n12.5,2500\n12.5,0\n");
	free(out);
	ap_curve_free(&c);
	ap_curve_init(&c);
	ck_assert_int_eq(ap_curve_write(&c, AP_CURVE_CSV, &out, &len, &d), AP_EINVAL);
}
END_TEST

static Suite *curve_suite(void)
{
	Suite *s = suite_create("curve");
	TCase *core = tcase_create("Core"), *eng = tcase_create("Eng"),
	      *other = tcase_create("Formats");

	tcase_add_test(core, test_ramp_impulse);
	tcase_add_test(core, test_two_level_step);
	tcase_add_test(core, test_burn_time_5pct);
	tcase_add_test(core, test_constant_detection);
	tcase_add_test(eng, test_eng_ramp_file);
	tcase_add_test(eng, test_eng_quirks);
	tcase_add_test(eng, test_eng_warnings);
	tcase_add_test(eng, test_eng_steps);
	tcase_add_test(eng, test_eng_malformed);
	tcase_add_test(eng, test_eng_all_problems);
	tcase_add_test(eng, test_impulse_overflow);
	tcase_add_test(eng, test_too_many_points);
	tcase_add_test(eng, test_messages);
	tcase_add_test(eng, test_eng_multi);
	tcase_add_test(eng, test_load_errors);
	tcase_add_test(other, test_csv_metadata);
	tcase_add_test(other, test_csv_points);
	tcase_add_test(other, test_csv_malformed);
	tcase_add_test(other, test_rse_engines);
	tcase_add_test(other, test_rse_malformed);
	tcase_add_test(other, test_round_trip_formats);
	tcase_add_test(other, test_round_trip_random);
	tcase_add_test(other, test_write_eng);
	tcase_add_test(other, test_write_rse_xml_chars);
	suite_add_tcase(s, core);
	suite_add_tcase(s, eng);
	suite_add_tcase(s, other);
	return s;
}

int main(void)
{
	return tu_run(curve_suite());
}
