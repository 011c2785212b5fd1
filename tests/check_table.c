/* check_table.c: tabulated functions: interpolation at and between knots, clamping, the
 * hunt against a plain scan, and the CSV loader's errors. */
#include <config.h>

#include <string.h>

#include "table.h"
#include "atmos.h"
#include "testutil.h"
#include "text.h"

static struct ap_table make3(void)
{
	static const double x[] = { 0, 1, 3 }, y0[] = { 10, 20, 0 }, y1[] = { -1, 1, 5 };
	const double *ys[] = { y0, y1 };
	struct ap_table t;
	struct ap_diag d;

	ck_assert_int_eq(ap_table_init(&t, x, ys, 2, 3, &d), AP_OK);
	return t;
}

START_TEST(test_knots_and_between)
{
	struct ap_table t = make3();

	/* At the knots the table's own values, exactly. */
	ck_assert(ap_table_eval(&t, 0, 0, NULL) == 10);
	ck_assert(ap_table_eval(&t, 0, 1, NULL) == 20);
	ck_assert(ap_table_eval(&t, 0, 3, NULL) == 0);
	ck_assert(ap_table_eval(&t, 1, 1, NULL) == 1);
	/* Between knots, the straight line: by hand, 10 + 10 * 0.5 and 20 - 10 * 1. */
	tu_assert_abs(ap_table_eval(&t, 0, 0.5, NULL), 15, 1e-12);
	tu_assert_abs(ap_table_eval(&t, 0, 2, NULL), 10, 1e-12);
	tu_assert_abs(ap_table_eval(&t, 1, 2.5, NULL), 4, 1e-12);
	ap_table_free(&t);
}
END_TEST

START_TEST(test_clamping)
{
	struct ap_table t = make3();

	ck_assert(ap_table_eval(&t, 0, -5, NULL) == 10);
	ck_assert(ap_table_eval(&t, 0, 3.0001, NULL) == 0);
	ck_assert(ap_table_eval(&t, 1, 1e9, NULL) == 5);
	ck_assert(ap_table_eval(&t, 1, -1e9, NULL) == -1);
	ap_table_free(&t);
}
END_TEST

/* An independent reference: scan from zero, interpolate with the two-point formula. */
static double scan_eval(const double *x, const double *y, size_t n, double q)
{
	size_t i;

	if (q <= x[0])
		return y[0];
	if (q >= x[n - 1])
		return y[n - 1];
	for (i = 0; i + 1 < n; i++)
		if (q >= x[i] && q < x[i + 1])
			break;
	return y[i] + (y[i + 1] - y[i]) * (q - x[i]) / (x[i + 1] - x[i]);
}

START_TEST(test_hunt_matches_scan)
{
	double x[50], y[50], q;
	const double *ys[] = { y };
	struct ap_table t;
	size_t i, hint = 0, k;
	unsigned seed = 12345;

	for (i = 0; i < 50; i++) {
		x[i] = (double)i * i * 0.37 + (double)i; /* uneven spacing */
		y[i] = sin((double)i) * 100;
	}
	ck_assert_int_eq(ap_table_init(&t, x, ys, 1, 50, NULL), AP_OK);
	for (k = 0; k < 20000; k++) {
		/* a smooth walk most of the time, a random jump now and then */
		seed = seed * 1103515245u + 12345u;
		if (k % 97 == 0)
			q = (double)(seed % 100000) / 100000.0 * (x[49] + 40) - 20;
		else
			q = x[(k / 7) % 50] + (double)(seed % 1000) / 1000.0;
		tu_assert_abs(ap_table_eval(&t, 0, q, &hint), scan_eval(x, y, 50, q), 1e-9);
		/* the hunt left the index of the interval that holds q */
		if (q > x[0] && q < x[49])
			ck_assert(x[hint] <= q && q < x[hint + 1]);
	}
	ap_table_free(&t);
}
END_TEST

START_TEST(test_rejects_non_increasing)
{
	static const double x[] = { 0, 2, 2, 5 }, y[] = { 1, 2, 3, 4 };
	const double *ys[] = { y };
	struct ap_table t;
	struct ap_diag d;

	ck_assert_int_eq(ap_table_init(&t, x, ys, 1, 4, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "row 3") != NULL, "%s", d.msg);
	ap_table_free(&t); /* safe on a failed init */
}
END_TEST

START_TEST(test_paper_atmosphere)
{
	struct ap_atmos a;
	struct ap_diag d;

	ck_assert_msg(ap_atmos_load(&a, tu_path("data/atmosphere/paper.csv"), &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(a.t.n, 16); /* MODEL.md's 16 rows */
	/* km -> m on load: 100 km is the knot with MODEL.md's 5.604e-7 kg/m^3 and 195.08 K. */
	tu_assert_rel(ap_table_eval(&a.t, AP_ATMOS_RHO, 100e3, NULL), 5.604e-7, 1e-12);
	tu_assert_rel(ap_table_eval(&a.t, AP_ATMOS_TEMP, 100e3, NULL), 195.08, 1e-12);
	/* Halfway between 400 and 600 km: the mean of the two rows, by hand. */
	tu_assert_rel(ap_table_eval(&a.t, AP_ATMOS_RHO, 500e3, NULL), (2.803e-12 + 2.137e-13) / 2, 1e-12);
	tu_assert_rel(ap_table_eval(&a.t, AP_ATMOS_TEMP, 500e3, NULL), (995.83 + 999.85) / 2, 1e-12);
	/* Above 1000 km, the 1000 km values. */
	tu_assert_rel(ap_table_eval(&a.t, AP_ATMOS_RHO, 5000e3, NULL), 3.561e-15, 1e-12);
	tu_assert_rel(ap_table_eval(&a.t, AP_ATMOS_TEMP, 5000e3, NULL), 1000.0, 1e-12);
	ap_atmos_free(&a);
}
END_TEST

START_TEST(test_v2_drag_table)
{
	struct ap_aero a;
	struct ap_diag d;

	ck_assert_msg(ap_aero_load(&a, tu_path("data/aero/v2.csv"), &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(a.cd.n, 30);
	/* The curve's stated maximum 0.416199377 at M = 1.144736842 and its last value. */
	tu_assert_rel(ap_table_eval(&a.cd, 0, 1.144736842, NULL), 0.416199377, 1e-12);
	tu_assert_rel(ap_table_eval(&a.cd, 0, 25.0, NULL), 0.144548287, 1e-12);
	tu_assert_rel(ap_table_eval(&a.cd, 0, 0.0, NULL), 0.147, 1e-12);
	ap_aero_free(&a);
}
END_TEST

static void expect_load_error(const char *fixture, const char *needle1, const char *needle2)
{
	struct ap_atmos a;
	struct ap_diag d;

	ck_assert_int_eq(ap_atmos_load(&a, tu_path(fixture), &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, needle1) && strstr(d.msg, needle2), "message '%s' lacks '%s' / '%s'", d.msg,
	              needle1, needle2);
}

START_TEST(test_csv_errors)
{
	expect_load_error("tests/fixtures/atmos-bad-number.csv", "atmos-bad-number.csv:5:", "'abc' is not");
	expect_load_error("tests/fixtures/atmos-not-increasing.csv", "atmos-not-increasing.csv:6:", "increase");
	expect_load_error("tests/fixtures/atmos-short-row.csv", "atmos-short-row.csv:4:", "expected 3");
	expect_load_error("tests/fixtures/no-such-file.csv", "no-such-file.csv", "cannot open");
}
END_TEST

/* --- text inputs (text.h): bounded regular files, UTF-8, cuts at characters, durations */

START_TEST(test_text_read_refuses_non_files)
{
	struct ap_diag d;
	char *data;
	size_t len;

	ck_assert_int_eq(ap_text_read_file("/dev/zero", AP_TEXT_MAX_FILE, &data, &len, &d), AP_EDATA);
	ck_assert_ptr_null(data);
	ck_assert_str_eq(d.msg, "/dev/zero: not a regular file (a character device)");
	ck_assert_int_eq(ap_text_read_file(tu_path("tests/fixtures"), AP_TEXT_MAX_FILE, &data, &len, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, "fixtures: not a regular file (a folder)"), "%s", d.msg);
	/* const-cd.csv is 75 bytes (wc -c): a limit of 74 refuses it, 75 reads it whole */
	ck_assert_int_eq(ap_text_read_file(tu_path("tests/fixtures/const-cd.csv"), 74, &data, &len, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, "const-cd.csv: 75 bytes is more than an input file may hold (74 bytes)"), "%s", d.msg);
	ck_assert_int_eq(ap_text_read_file(tu_path("tests/fixtures/const-cd.csv"), 75, &data, &len, &d), AP_OK);
	ck_assert_uint_eq(len, 75);
	ck_assert_int_eq(data[len], '\0');
	ck_assert(strncmp(data, "# a test fixture", 16) == 0);
	free(data);
}
END_TEST

START_TEST(test_text_utf8)
{
	/* U+00E9, U+20AC, U+1F680 and U+10FFFD (the last character: U+10FFFF is a
	 * noncharacter, below) are fine; each broken form is named */
	struct ap_diag d;
	static const char good[] = "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x80 \xf4\x8f\xbf\xbd\n\tx\r\n";

	ck_assert_int_eq(ap_text_check("f", good, sizeof good - 1, &d), AP_OK);
	ck_assert_int_eq(ap_text_check("f", "ok\nab\xff", 6, &d), AP_EDATA);
	ck_assert_str_eq(d.msg, "f:2: invalid UTF-8: byte 0xff in column 3");
	ck_assert_int_eq(ap_text_check("f", "\xc3", 1, &d), AP_EDATA);             /* cut short */
	ck_assert_int_eq(ap_text_check("f", "\xc0\xaf", 2, &d), AP_EDATA);         /* overlong '/' */
	ck_assert_int_eq(ap_text_check("f", "\xe0\x80\xaf", 3, &d), AP_EDATA);     /* overlong '/' */
	ck_assert_int_eq(ap_text_check("f", "\xed\xa0\x80", 3, &d), AP_EDATA);     /* surrogate U+D800 */
	ck_assert_int_eq(ap_text_check("f", "\xf4\x90\x80\x80", 4, &d), AP_EDATA); /* U+110000 */
	ck_assert_int_eq(ap_text_check("f", "a\0b", 3, &d), AP_EDATA);
	ck_assert_str_eq(d.msg, "f:1: NUL byte in column 2 (this is not a text file)");
	ck_assert_int_eq(ap_text_check("f", "\n\n\x1b[1m", 5, &d), AP_EDATA);
	ck_assert_str_eq(d.msg, "f:3: control character 0x1b in column 1");
	ck_assert_uint_eq(ap_text_utf8_prefix("ab\xc3\xa9\xc3", 5), 4);
	/* the noncharacters (Unicode 15, section 23.7): U+FDD0..U+FDEF and the last two code
	 * points of every plane; their neighbours are characters */
	ck_assert_int_eq(ap_text_check("f", "A \xef\xbf\xbf", 5, &d), AP_EDATA); /* U+FFFF */
	ck_assert_str_eq(d.msg, "f:1: noncharacter U+FFFF in column 3 (Unicode reserves it; PDF, SVG and XML "
	                        "cannot hold it)");
	ck_assert_int_eq(ap_text_check("f", "\xef\xbf\xbe", 3, &d), AP_EDATA);     /* U+FFFE */
	ck_assert_int_eq(ap_text_check("f", "\xef\xb7\x90", 3, &d), AP_EDATA);     /* U+FDD0 */
	ck_assert_int_eq(ap_text_check("f", "\xef\xb7\xaf", 3, &d), AP_EDATA);     /* U+FDEF */
	ck_assert_int_eq(ap_text_check("f", "\xf0\x9f\xbf\xbe", 4, &d), AP_EDATA); /* U+1FFFE */
	ck_assert_int_eq(ap_text_check("f", "\xf4\x8f\xbf\xbf", 4, &d), AP_EDATA); /* U+10FFFF */
	ck_assert_int_eq(ap_text_check("f", "\xef\xb7\x8f\xef\xb7\xb0\xef\xbf\xbd", 9, &d), AP_OK); /* U+FDCF U+FDF0 U+FFFD */
	ck_assert_int_eq(ap_text_check("f", "\xf0\x9f\xbf\xbd\xf4\x8f\xbf\xbd", 8, &d), AP_OK); /* U+1FFFD U+10FFFD */
}
END_TEST

START_TEST(test_text_copy_cuts_at_characters)
{
	char buf[6];

	/* "ab" + U+20AC (3 bytes) + U+00E9 (2 bytes) = 7 bytes; 5 fit: the 2-byte one goes whole */
	ck_assert_uint_eq(ap_text_copy(buf, sizeof buf, "ab\xe2\x82\xac\xc3\xa9"), 7);
	ck_assert_str_eq(buf, "ab\xe2\x82\xac");
	/* 4 fit: the 3-byte character would be cut, so it goes whole */
	ck_assert_uint_eq(ap_text_copy(buf, 5, "ab\xe2\x82\xac"), 5);
	ck_assert_str_eq(buf, "ab");
	ck_assert_uint_eq(ap_text_copy(buf, sizeof buf, "plain"), 5);
	ck_assert_str_eq(buf, "plain");
	ck_assert_uint_eq(ap_text_copy(buf, 1, "x"), 1);
	ck_assert_str_eq(buf, "");
}
END_TEST

/* ap_text_xml's sink for the test: the bytes, and how many runs they came in */
struct xml_out {
	char s[256];
	size_t n;
	int calls;
};

static void xml_put(void *u, const char *p, size_t n)
{
	struct xml_out *o = u;

	ck_assert_uint_lt(o->n + n, sizeof o->s);
	memcpy(o->s + o->n, p, n);
	o->n += n;
	o->s[o->n] = 0;
	o->calls++;
}

static const char *xml_of(const char *s, enum ap_xml_mode mode, struct xml_out *o)
{
	memset(o, 0, sizeof *o);
	ap_text_xml(s, mode, xml_put, o);
	return o->s;
}

#define FFFD "\xef\xbf\xbd"

START_TEST(test_text_xml)
{
	struct xml_out o;

	/* the five references, by hand from XML 1.0 section 2.4 */
	ck_assert_str_eq(xml_of("a&b<c>d\"e'f", AP_XML_TEXT, &o), "a&amp;b&lt;c&gt;d&quot;e&#39;f");
	/* character data keeps tab and line feed; an attribute would normalise them to blanks */
	ck_assert_str_eq(xml_of("x\ty\nz\rw", AP_XML_TEXT, &o), "x\ty\nz&#13;w");
	ck_assert_str_eq(xml_of("x\ty\nz\rw", AP_XML_ATTR, &o), "x&#9;y&#10;z&#13;w");
	/* a plain run is passed whole; NULL is the empty string */
	ck_assert_str_eq(xml_of("plain \xc3\xa9\xe2\x82\xac \xf0\x9f\x9a\x80", AP_XML_TEXT, &o),
	                 "plain \xc3\xa9\xe2\x82\xac \xf0\x9f\x9a\x80");
	ck_assert_int_eq(o.calls, 1);
	ck_assert_str_eq(xml_of(NULL, AP_XML_ATTR, &o), "");
	ck_assert_int_eq(o.calls, 0);
	/* what XML 1.0's Char excludes: C0 controls, and DEL (HTML's parse error) */
	ck_assert_str_eq(xml_of("a\x01" "b\x1b\x7f", AP_XML_TEXT, &o), "a" FFFD "b" FFFD FFFD);
	/* U+FFFD itself passes; U+FFFE and U+FFFF do not */
	ck_assert_str_eq(xml_of("\xef\xbf\xbd\xef\xbf\xbe\xef\xbf\xbf.", AP_XML_TEXT, &o), FFFD FFFD FFFD ".");
	/* malformed UTF-8: one U+FFFD for the bad lead byte and the continuation bytes after it */
	ck_assert_str_eq(xml_of("\xc3(", AP_XML_TEXT, &o), FFFD "(");           /* cut short */
	ck_assert_str_eq(xml_of("\xed\xa0\x80x", AP_XML_TEXT, &o), FFFD "x");   /* surrogate U+D800 */
	ck_assert_str_eq(xml_of("\xe0\x80\xaf", AP_XML_TEXT, &o), FFFD);        /* overlong '/' */
	ck_assert_str_eq(xml_of("\xf4\x90\x80\x80", AP_XML_TEXT, &o), FFFD);    /* U+110000 */
	ck_assert_str_eq(xml_of("\x80\x80" "a\xff", AP_XML_TEXT, &o), FFFD "a" FFFD); /* stray bytes */
	ck_assert_str_eq(xml_of("ab\xe2\x82", AP_XML_TEXT, &o), "ab" FFFD);      /* cut at the end */
}
END_TEST

START_TEST(test_text_duration)
{
	char buf[64];

	ap_text_duration(buf, sizeof buf, NAN);
	ck_assert_str_eq(buf, "unknown");
	ap_text_duration(buf, sizeof buf, INFINITY);
	ck_assert_str_eq(buf, "more than 10 years");
	ap_text_duration(buf, sizeof buf, 1e300);
	ck_assert_str_eq(buf, "more than 10 years");
	ap_text_duration(buf, sizeof buf, 3.2e8); /* 10.1 years */
	ck_assert_str_eq(buf, "more than 10 years");
	ap_text_duration(buf, sizeof buf, -INFINITY);
	ck_assert_str_eq(buf, "0 ms");
	ap_text_duration(buf, sizeof buf, 0.84);
	ck_assert_str_eq(buf, "840 ms");
	ap_text_duration(buf, sizeof buf, 125);
	ck_assert_str_eq(buf, "2 min 5 s");
	ap_text_duration(buf, sizeof buf, 3.1e8); /* 86111 h 6 min 40 s: below 10 years */
	ck_assert_str_eq(buf, "86111 h 6 min");
}
END_TEST

START_TEST(test_csv_text_errors)
{
	expect_load_error("tests/fixtures/bad-utf8.csv", "bad-utf8.csv:2:", "invalid UTF-8: byte 0xb3 in column 28");
	expect_load_error("tests/fixtures/nul.csv", "nul.csv:3:", "NUL byte in column 6");
	expect_load_error("tests/fixtures", "fixtures:", "not a regular file (a folder)");
}
END_TEST

static Suite *table_suite(void)
{
	Suite *s = suite_create("table");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_add_test(core, test_knots_and_between);
	tcase_add_test(core, test_hunt_matches_scan);
	tcase_add_test(core, test_paper_atmosphere);
	tcase_add_test(core, test_v2_drag_table);
	tcase_add_test(limits, test_clamping);
	tcase_add_test(limits, test_rejects_non_increasing);
	tcase_add_test(limits, test_csv_errors);
	tcase_add_test(limits, test_csv_text_errors);
	tcase_add_test(limits, test_text_read_refuses_non_files);
	tcase_add_test(limits, test_text_utf8);
	tcase_add_test(limits, test_text_copy_cuts_at_characters);
	tcase_add_test(limits, test_text_xml);
	tcase_add_test(limits, test_text_duration);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(table_suite());
}
