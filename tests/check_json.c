/* check_json.c: the JSON reader (src/report/json_read.c) and the JUnit writer
 * (src/report/junit.c). The reader's expectations are the documents' own text, read by
 * hand; the round trip writes with apogee's writer (export.c) and must read back every
 * double bit for bit; the JUnit text is compared with the document the format describes,
 * written out here. */
#include <config.h>

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "export.h"
#include "json_read.h"
#include "junit.h"
#include "testutil.h"

static void read_ok(const char *text, struct ap_jdoc *d)
{
	char err[256];

	ck_assert_msg(ap_json_read(text, strlen(text), d, err, sizeof err) == 0, "%s: %s", text, err);
}

static void read_fails(const char *text, const char *want)
{
	struct ap_jdoc d;
	char err[256];

	ck_assert_msg(ap_json_read(text, strlen(text), &d, err, sizeof err) == -1, "accepted: %s", text);
	ck_assert_msg(strstr(err, want) != NULL, "%s: '%s' lacks '%s'", text, err, want);
	ck_assert_uint_eq(d.n, 0);
}

START_TEST(test_paths)
{
	struct ap_jdoc d;
	double x;

	read_ok("{\n \"apogee_m\": 1145137.77,\n \"stage_mr\": [14.8, 11.5],\n"
	        " \"burnout\": [{\"t_s\": 69.1}, {\"t_s\": 138.8, \"ok\": true}],\n"
	        " \"grid\": {\"flights\": 378, \"best\": {\"mr\": null}},\n \"name\": \"a\\\"b\\u00e9\\ud83d\\ude80\",\n"
	        " \"empty\": {}, \"none\": []}", &d);
	ck_assert_uint_eq(d.n, 9);
	ck_assert_str_eq(d.leaf[0].path, "apogee_m");
	ck_assert_int_eq(d.leaf[0].line, 2);
	ck_assert(ap_jdoc_number(&d, "apogee_m", &x) == 0 && x == 1145137.77);
	ck_assert(ap_jdoc_number(&d, "stage_mr[1]", &x) == 0 && x == 11.5);
	ck_assert(ap_jdoc_number(&d, "burnout[1].t_s", &x) == 0 && x == 138.8);
	ck_assert_int_eq(ap_jdoc_get(&d, "burnout[1].ok")->type, AP_JBOOL);
	ck_assert(ap_jdoc_get(&d, "burnout[1].ok")->num == 1);
	ck_assert(ap_jdoc_number(&d, "grid.flights", &x) == 0 && x == 378);
	ck_assert_int_eq(ap_jdoc_get(&d, "grid.best.mr")->type, AP_JNULL);
	ck_assert_int_eq(ap_jdoc_get(&d, "grid.best.mr")->line, 5);
	/* a quote, U+00E9 and U+1F680 (a surrogate pair) in UTF-8 */
	ck_assert_str_eq(ap_jdoc_string(&d, "name"), "a\"b\xc3\xa9\xf0\x9f\x9a\x80");
	ck_assert_ptr_null(ap_jdoc_get(&d, "empty"));
	ck_assert(ap_jdoc_number(&d, "name", &x) == -1);
	ck_assert_ptr_null(ap_jdoc_string(&d, "apogee_m"));
	ap_jdoc_free(&d);
	read_ok(" -0.5e-3 ", &d);
	ck_assert_uint_eq(d.n, 1);
	ck_assert_str_eq(d.leaf[0].path, "");
	ck_assert(d.leaf[0].num == -0.0005);
	ap_jdoc_free(&d);
}
END_TEST

START_TEST(test_errors)
{
	read_fails("{\"a\": 1,}", "line 1: expected a member's name");
	read_fails("{\"a\": 1\n \"b\": 2}", "line 2: expected ',' or '}'");
	read_fails("[1, 2", "expected ',' or ']'");
	read_fails("{\"a\": 01}", "expected ',' or '}'");
	read_fails("{\"a\": 1.}", "no digit after its '.'");
	read_fails("{\"a\": 1e}", "no digit in its exponent");
	/* beyond DBL_MAX (1.797e308): read as inf, it would make 1e400 and 1e401 equal */
	read_fails("{\"a\": 1e400}", "line 1: the number 1e400 is out of range");
	read_fails("{\"a\": -2e308}", "the number -2e308 is out of range");
	read_fails("{\"a\": nul}", "expected a value");
	read_fails("{\"a\": \"x\ny\"}", "control character");
	read_fails("{\"a\": \"\\x\"}", "unknown escape");
	read_fails("{\"a\": \"\\ud800\"}", "lone high surrogate");
	read_fails("{\"a\": \"abc}", "does not end");
	read_fails("{} {}", "expected the end of the text");
	read_fails("", "found the end of the text");
	read_fails("// c\n{}", "expected a value");
	{
		char deep[200];

		memset(deep, '[', 70);
		deep[70] = '\0';
		read_fails(deep, "deeper than 64");
	}
}
END_TEST

/* splitmix64 (Steele, Lea and Flood 2014) */
static uint64_t mix(uint64_t *s)
{
	uint64_t z = (*s += UINT64_C(0x9e3779b97f4a7c15));

	z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
	z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
	return z ^ (z >> 31);
}

/* Doubles apogee writes read back to the same bits. */
START_TEST(test_round_trip)
{
	static const double edge[] = { 0.0, -0.0, 1.0, 0.1, 1145137.7725705598, 5e-324, 2.2250738585072014e-308,
		                       1.7976931348623157e308, -123.456e-7, 9007199254740993.0 };
	char *buf = NULL;
	size_t len = 0, i;
	uint64_t s = 12345;
	struct ap_json j;
	struct ap_jdoc d;
	char err[256], key[32];
	FILE *f = open_memstream(&buf, &len);
	double x[1000];

	ck_assert_ptr_nonnull(f);
	for (i = 0; i < 1000; i++) {
		uint64_t u;

		do {
			u = mix(&s);
			memcpy(&x[i], &u, sizeof u);
		} while (!isfinite(x[i]));
		if (i < sizeof edge / sizeof edge[0])
			x[i] = edge[i];
	}
	ap_json_init(&j, f);
	ap_json_object(&j, NULL);
	for (i = 0; i < 1000; i++) {
		snprintf(key, sizeof key, "k%zu", i);
		ap_json_number(&j, key, x[i]);
	}
	ap_json_end(&j, '}');
	fclose(f);
	ck_assert_msg(ap_json_read(buf, len, &d, err, sizeof err) == 0, "%s", err);
	ck_assert_uint_eq(d.n, 1000);
	for (i = 0; i < 1000; i++) {
		double y;

		snprintf(key, sizeof key, "k%zu", i);
		ck_assert(ap_jdoc_number(&d, key, &y) == 0);
		ck_assert_msg(memcmp(&x[i], &y, sizeof y) == 0, "%s: %.17g read back as %.17g", key, x[i], y);
	}
	ap_jdoc_free(&d);
	free(buf);
}
END_TEST

START_TEST(test_file)
{
	struct ap_jdoc d;
	char err[512];

	ck_assert(ap_json_read_file("/nonexistent/summary.json", &d, err, sizeof err) == -1);
	ck_assert_msg(strstr(err, "/nonexistent/summary.json: No such file") == err, "%s", err);
}
END_TEST

START_TEST(test_junit)
{
	const struct ap_junit_case req[] = {
		{ "apogee.requirements", "R-001 apogee_m >= 1000e3", 0, 0, 0, NULL, NULL },
		{ "apogee.requirements", "R-002 q <\"60\" & more", 0.25, 1, 0, "achieved 100.7 kPa",
		  "required <= 60 kPa\nachieved 100.7 kPa" },
		{ "apogee.requirements", "R-004 \x01 at P5", 0, 0, 1, "no dispersion", NULL },
	};
	const struct ap_junit_suite suites[] = { { "requirements", req, 3 }, { "verification", NULL, 0 } };
	static const char want[] =
		"<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
		"<testsuites name=\"apogee &amp; co\" tests=\"3\" failures=\"1\" errors=\"0\" time=\"0.250\">\n"
		"  <testsuite name=\"requirements\" tests=\"3\" failures=\"1\" errors=\"0\" skipped=\"1\" time=\"0.250\" id=\"0\">\n"
		"    <testcase name=\"R-001 apogee_m &gt;= 1000e3\" classname=\"apogee.requirements\" time=\"0.000\"/>\n"
		"    <testcase name=\"R-002 q &lt;&quot;60&quot; &amp; more\" classname=\"apogee.requirements\" time=\"0.250\">\n"
		"      <failure message=\"achieved 100.7 kPa\" type=\"failure\">required &lt;= 60 kPa&#10;achieved 100.7 kPa</failure>\n"
		"    </testcase>\n"
		"    <testcase name=\"R-004 \xef\xbf\xbd at P5\" classname=\"apogee.requirements\" time=\"0.000\">\n"
		"      <skipped message=\"no dispersion\"/>\n"
		"    </testcase>\n"
		"  </testsuite>\n"
		"  <testsuite name=\"verification\" tests=\"0\" failures=\"0\" errors=\"0\" skipped=\"0\" time=\"0.000\" id=\"1\">\n"
		"  </testsuite>\n"
		"</testsuites>\n";
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);

	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(ap_junit_write(f, "apogee & co", suites, 2), 0);
	fclose(f);
	ck_assert_str_eq(buf, want);
	free(buf);
}
END_TEST

int main(void)
{
	Suite *s = suite_create("json");
	TCase *tc = tcase_create("core");

	tcase_add_test(tc, test_paths);
	tcase_add_test(tc, test_errors);
	tcase_add_test(tc, test_round_trip);
	tcase_add_test(tc, test_file);
	tcase_add_test(tc, test_junit);
	suite_add_tcase(s, tc);
	return tu_run(s);
}
