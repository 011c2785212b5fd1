/* check_diff.c: `apogee diff`'s comparison (src/report/diff.c) and the baseline table's
 * cells (src/report/report_baseline.c). Two small documents are written here with
 * changes known by hand: the absolute and relative changes below are worked out from
 * the documents' numbers (chosen exact in binary where a boundary is tested), and each
 * tolerance is set at, just inside and just past the change it judges. */
#include <config.h>

#include <math.h>
#include <string.h>

#include "diff.h"
#include "report_baseline.h"
#include "testutil.h"

static const char old_text[] =
	"{\n"
	"  \"apogee_m\": 1000,\n"
	"  \"t_s\": 10,\n"
	"  \"name\": \"a\",\n"
	"  \"burnout\": [{\"t_s\": 1}, {\"t_s\": 2}],\n"
	"  \"gone\": 5,\n"
	"  \"z\": 0,\n"
	"  \"grid\": {\"apogee_min_m\": 800, \"flights\": 4}\n"
	"}\n";

/* apogee_m +100 (+10 %), name "a" -> "b", burnout[0].t_s +0.5 (+50 %), gone removed,
 * z 0 -> 0.25 (no relative change), grid.apogee_min_m -8 (-1 %), added appears */
static const char new_text[] =
	"{\n"
	"  \"apogee_m\": 1100,\n"
	"  \"t_s\": 10,\n"
	"  \"name\": \"b\",\n"
	"  \"burnout\": [{\"t_s\": 1.5}, {\"t_s\": 2}],\n"
	"  \"z\": 0.25,\n"
	"  \"grid\": {\"apogee_min_m\": 792, \"flights\": 4},\n"
	"  \"added\": true\n"
	"}\n";

static struct ap_jdoc old_doc, new_doc;

static void setup(void)
{
	char err[256];

	ck_assert_msg(ap_json_read(old_text, strlen(old_text), &old_doc, err, sizeof err) == 0, "%s", err);
	ck_assert_msg(ap_json_read(new_text, strlen(new_text), &new_doc, err, sizeof err) == 0, "%s", err);
}

static void teardown(void)
{
	ap_jdoc_free(&old_doc);
	ap_jdoc_free(&new_doc);
}

static const char *path_of(const struct ap_diff_entry *e)
{
	return (e->new ? e->new : e->old)->path;
}

/* The entry for 'path', or NULL. */
static const struct ap_diff_entry *entry(const struct ap_diff *d, const char *path)
{
	size_t i;

	for (i = 0; i < d->n; i++)
		if (strcmp(path_of(&d->e[i]), path) == 0)
			return &d->e[i];
	return NULL;
}

/* Compare under the tolerances 'tol' (NULL-terminated --tol arguments) and say whether
 * 'path' moved past its tolerance. */
static int past(const char *path, const char *const *tol)
{
	struct ap_diff_tols ts;
	struct ap_diff d;
	const struct ap_diff_entry *e;
	char err[256];
	int p;

	ts.n = 0;
	for (; tol && *tol; tol++)
		ck_assert_msg(ap_diff_tol_add(&ts, *tol, err, sizeof err) == 0, "%s: %s", *tol, err);
	ck_assert_int_eq(ap_diff_compare(&old_doc, &new_doc, &ts, &d), 0);
	e = entry(&d, path);
	ck_assert_msg(e != NULL, "no entry for %s", path);
	p = e->past;
	ap_diff_free(&d);
	return p;
}

START_TEST(test_changes)
{
	static const char *const order[] = { "apogee_m", "name", "burnout[0].t_s", "gone", "z", "grid.apogee_min_m",
	                                     "added" };
	struct ap_diff d;
	const struct ap_diff_entry *e;
	size_t i;

	ck_assert_int_eq(ap_diff_compare(&old_doc, &new_doc, NULL, &d), 0);
	ck_assert_uint_eq(d.n, 7);
	/* document order; the removed key where it stood, between burnout[1] and z */
	for (i = 0; i < d.n; i++)
		ck_assert_str_eq(path_of(&d.e[i]), order[i]);
	/* the 9 leaves of the new document, and 'gone' */
	ck_assert_uint_eq(d.compared, 10);
	/* exact by default: every change counts */
	ck_assert_uint_eq(d.npast, 7);
	e = entry(&d, "apogee_m");
	ck_assert_int_eq(e->kind, AP_DIFF_CHANGED);
	ck_assert(e->numeric && e->abs == 100 && fabs(e->rel - 0.1) < 1e-15);
	e = entry(&d, "burnout[0].t_s");
	ck_assert(e->abs == 0.5 && e->rel == 0.5);
	e = entry(&d, "grid.apogee_min_m");
	ck_assert(e->abs == -8 && fabs(e->rel + 0.01) < 1e-15);
	e = entry(&d, "z");
	ck_assert(e->abs == 0.25 && isnan(e->rel));
	e = entry(&d, "name");
	ck_assert(!e->numeric && e->old->type == AP_JSTR && strcmp(e->new->str, "b") == 0);
	ck_assert_int_eq(entry(&d, "gone")->kind, AP_DIFF_REMOVED);
	ck_assert_ptr_null(entry(&d, "gone")->new);
	ck_assert_int_eq(entry(&d, "added")->kind, AP_DIFF_ADDED);
	ck_assert_ptr_null(entry(&d, "added")->old);
	ck_assert_ptr_null(entry(&d, "t_s"));
	ck_assert_ptr_null(entry(&d, "burnout[1].t_s"));
	ap_diff_free(&d);
}
END_TEST

START_TEST(test_identical)
{
	struct ap_diff d;
	char *buf = NULL;
	size_t len = 0;
	FILE *f;

	ck_assert_int_eq(ap_diff_compare(&old_doc, &old_doc, NULL, &d), 0);
	ck_assert_uint_eq(d.n, 0);
	ck_assert_uint_eq(d.npast, 0);
	ck_assert_uint_eq(d.compared, 9);
	f = open_memstream(&buf, &len);
	ap_diff_write_text(f, &d, "a", "b");
	fclose(f);
	ck_assert_msg(strstr(buf, "no changes (9 values compared)") != NULL, "%s", buf);
	free(buf);
	ap_diff_free(&d);
}
END_TEST

START_TEST(test_tolerances)
{
	/* |+100| against 100 (inclusive), 99.99; +10 % against 10 % and 9.99 % */
	ck_assert(!past("apogee_m", (const char *const[]){ "apogee_m=100", NULL }));
	ck_assert(past("apogee_m", (const char *const[]){ "apogee_m=99.99", NULL }));
	ck_assert(!past("apogee_m", (const char *const[]){ "apogee_m=10%", NULL }));
	ck_assert(past("apogee_m", (const char *const[]){ "apogee_m=9.99%", NULL }));
	/* -8 is -1 % of 800 */
	ck_assert(!past("grid.apogee_min_m", (const char *const[]){ "grid.apogee_min_m=1%", NULL }));
	ck_assert(past("grid.apogee_min_m", (const char *const[]){ "grid.apogee_min_m=0.99%", NULL }));
	ck_assert(!past("grid.apogee_min_m", (const char *const[]){ "grid.apogee_min_m=8", NULL }));
	/* a pattern: burnout[*].t_s moved 0.5 */
	ck_assert(!past("burnout[0].t_s", (const char *const[]){ "burnout[*].t_s=0.5", NULL }));
	ck_assert(past("burnout[0].t_s", (const char *const[]){ "burnout[*].t_s=0.49", NULL }));
	ck_assert(!past("grid.apogee_min_m", (const char *const[]){ "grid.*=8", NULL }));
	/* the default, bare or as '*' */
	ck_assert(!past("apogee_m", (const char *const[]){ "100", NULL }));
	ck_assert(past("apogee_m", (const char *const[]){ "*=50", NULL }));
	/* the key itself beats a pattern, whatever the order */
	ck_assert(past("apogee_m", (const char *const[]){ "apogee_m=0", "*=1000", NULL }));
	ck_assert(!past("apogee_m", (const char *const[]){ "*=0", "apogee_m=100", NULL }));
	/* the longer pattern beats the shorter; of equals the later */
	ck_assert(!past("apogee_m", (const char *const[]){ "*_m=100", "*=0", NULL }));
	ck_assert(past("apogee_m", (const char *const[]){ "*=1000", "*_m=1", NULL }));
	ck_assert(!past("apogee_m", (const char *const[]){ "*_m=1", "*_m=100", NULL }));
	/* a value that was 0 may not move under a relative tolerance, however large */
	ck_assert(past("z", (const char *const[]){ "z=1000%", NULL }));
	ck_assert(!past("z", (const char *const[]){ "z=0.25", NULL }));
	/* strings, added and removed keys: no tolerance covers them */
	ck_assert(past("name", (const char *const[]){ "1e9", NULL }));
	ck_assert(past("gone", (const char *const[]){ "gone=1e9", NULL }));
	ck_assert(past("added", (const char *const[]){ "*=1e9", NULL }));
}
END_TEST

START_TEST(test_ignore)
{
	struct ap_diff_tols ts;
	struct ap_diff d;
	char err[256];

	ts.n = 0;
	ck_assert_int_eq(ap_diff_ignore_add(&ts, "name", err, sizeof err), 0);
	ck_assert_int_eq(ap_diff_ignore_add(&ts, "grid.*", err, sizeof err), 0);
	ck_assert_int_eq(ap_diff_tol_add(&ts, "*=1e9", err, sizeof err), 0);
	ck_assert_int_eq(ap_diff_compare(&old_doc, &new_doc, &ts, &d), 0);
	ck_assert_ptr_null(entry(&d, "name"));
	ck_assert_ptr_null(entry(&d, "grid.apogee_min_m"));
	/* 10 less name and the grid's two */
	ck_assert_uint_eq(d.compared, 7);
	/* apogee_m, burnout[0].t_s, z within 1e9; gone and added past */
	ck_assert_uint_eq(d.n, 5);
	ck_assert_uint_eq(d.npast, 2);
	ap_diff_free(&d);
}
END_TEST

START_TEST(test_parse)
{
	struct ap_diff_tols ts;
	char err[256];

	ts.n = 0;
	ck_assert_int_eq(ap_diff_tol_add(&ts, "apogee_m=1.5%", err, sizeof err), 0);
	ck_assert_str_eq(ts.t[0].key, "apogee_m");
	ck_assert(ts.t[0].rel && ts.t[0].value == 1.5 / 100);
	ck_assert_int_eq(ap_diff_tol_add(&ts, "0.25", err, sizeof err), 0);
	ck_assert_str_eq(ts.t[1].key, "*");
	ck_assert(!ts.t[1].rel && ts.t[1].value == 0.25);
	ck_assert_int_eq(ap_diff_tol_add(&ts, "=1", err, sizeof err), -1);
	ck_assert_msg(strstr(err, "empty key") != NULL, "%s", err);
	ck_assert_int_eq(ap_diff_tol_add(&ts, "x=-1", err, sizeof err), -1);
	ck_assert_msg(strstr(err, "'-1' is not a tolerance") != NULL, "%s", err);
	ck_assert_int_eq(ap_diff_tol_add(&ts, "x=abc", err, sizeof err), -1);
	ck_assert_int_eq(ap_diff_tol_add(&ts, "x=1%%", err, sizeof err), -1);
	ck_assert_int_eq(ap_diff_tol_add(&ts, "x=", err, sizeof err), -1);
	ck_assert_int_eq(ap_diff_tol_add(&ts, "x=inf", err, sizeof err), -1);
	ck_assert_uint_eq(ts.n, 2);
}
END_TEST

START_TEST(test_match)
{
	ck_assert(ap_diff_match("*", ""));
	ck_assert(ap_diff_match("*", "burnout[2].t_s"));
	ck_assert(ap_diff_match("burnout[*].t_s", "burnout[12].t_s"));
	ck_assert(!ap_diff_match("burnout[*].t_s", "burnout[1].h_m"));
	ck_assert(ap_diff_match("grid.*", "grid.apogee_min_m"));
	ck_assert(!ap_diff_match("grid.*", "gridx"));
	ck_assert(!ap_diff_match("grid.*", "stage_sweeps[0].grid.x") );
	ck_assert(ap_diff_match("*_m", "grid.apogee_min_m"));
	ck_assert(!ap_diff_match("*_m", "v_mps"));
	ck_assert(ap_diff_match("a*b*c", "aXbYbZc")); /* the first '*' must give back */
	ck_assert(!ap_diff_match("a*b*c", "aXbYbZ"));
	ck_assert(ap_diff_match("apogee_m", "apogee_m"));
	ck_assert(!ap_diff_match("apogee_m", "apogee_m2"));
}
END_TEST

START_TEST(test_json_out)
{
	struct ap_diff d;
	struct ap_jdoc j;
	char *buf = NULL, err[256];
	size_t len = 0;
	double x;
	FILE *f;

	ck_assert_int_eq(ap_diff_compare(&old_doc, &new_doc, NULL, &d), 0);
	f = open_memstream(&buf, &len);
	ap_diff_write_json(f, &d, "old.json", "new.json");
	fclose(f);
	ck_assert_msg(ap_json_read(buf, len, &j, err, sizeof err) == 0, "%s: %s", err, buf);
	ck_assert(ap_jdoc_number(&j, "changes", &x) == 0 && x == 7);
	ck_assert(ap_jdoc_number(&j, "past_tolerance", &x) == 0 && x == 7);
	ck_assert_str_eq(ap_jdoc_string(&j, "entries[0].key"), "apogee_m");
	ck_assert(ap_jdoc_number(&j, "entries[0].abs", &x) == 0 && x == 100);
	ck_assert_str_eq(ap_jdoc_string(&j, "entries[3].kind"), "removed");
	ck_assert_int_eq(ap_jdoc_get(&j, "entries[4].rel")->type, AP_JNULL); /* z was 0 */
	ck_assert_ptr_null(ap_jdoc_get(&j, "entries[6].old"));           /* added */
	ap_jdoc_free(&j);
	free(buf);
	ap_diff_free(&d);
}
END_TEST

/* The report's cells of a change from 'a' to 'b' under key 'key'. */
static void cells(const char *key, const char *a, const char *b, char out[5][AP_REPORT_CELL])
{
	char ta[256], tb[256], err[256];
	struct ap_jdoc da, db;
	struct ap_diff d;

	snprintf(ta, sizeof ta, "{\"%s\": %s}", key, a);
	snprintf(tb, sizeof tb, "{\"%s\": %s}", key, b);
	ck_assert(ap_json_read(ta, strlen(ta), &da, err, sizeof err) == 0);
	ck_assert(ap_json_read(tb, strlen(tb), &db, err, sizeof err) == 0);
	ck_assert_int_eq(ap_diff_compare(&da, &db, NULL, &d), 0);
	ck_assert_uint_eq(d.n, 1);
	ap_baseline_cells(&d.e[0], out[0], out[1], out[2], out[3], out[4]);
	ap_diff_free(&d);
	ap_jdoc_free(&da);
	ap_jdoc_free(&db);
}

START_TEST(test_report_cells)
{
	char c[5][AP_REPORT_CELL];

	/* 3000 -> 2900 kg: -100 kg, -100/3000 = -3.33 % */
	cells("payload_kg", "3000", "2900", c);
	ck_assert_str_eq(c[0], "kg");
	ck_assert_str_eq(c[1], "3000.0");
	ck_assert_str_eq(c[2], "2900.0");
	ck_assert_str_eq(c[3], "-100.0");
	ck_assert_str_eq(c[4], "-3.33 %");
	/* metres in km: 1,000,000 -> 1,000,500 m is +0.500 km, +0.05 % */
	cells("apogee_m", "1000000", "1000500", c);
	ck_assert_str_eq(c[0], "km");
	ck_assert_str_eq(c[1], "1000.000");
	ck_assert_str_eq(c[2], "1000.500");
	ck_assert_str_eq(c[3], "+0.500");
	ck_assert_str_eq(c[4], "+0.05 %");
	/* two values equal at 2 decimals get a third: 0.003 / 10.001 = 0.02999... % */
	cells("burnout[1].t_s", "10.001", "10.004", c);
	ck_assert_str_eq(c[0], "s");
	ck_assert_str_eq(c[1], "10.001");
	ck_assert_str_eq(c[2], "10.004");
	ck_assert_str_eq(c[3], "+0.003");
	ck_assert_str_eq(c[4], "+0.03 %");
	/* an array's unit from its key: stage_dv_mps[2] in m/s */
	cells("stage_dv_mps[2]", "28.2", "47.7", c);
	ck_assert_str_eq(c[0], "m/s");
	ck_assert_str_eq(c[3], "+19.5");
	/* a count without a unit, a string */
	cells("steps", "119828", "123456", c);
	ck_assert_str_eq(c[0], "");
	ck_assert_str_eq(c[3], "+3628");
	cells("method", "\"euler\"", "\"rk4\"", c);
	ck_assert_str_eq(c[1], "\"euler\"");
	ck_assert_str_eq(c[3], "changed");
}
END_TEST

START_TEST(test_summary_md)
{
	static struct ap_baseline b;
	static const char a[] = "{\"payload_kg\": 3000, \"apogee_m\": 1000000, \"burnout\": [{\"t_s\": 1}], "
	                        "\"method\": \"euler\", \"dt_s\": 0.01}";
	static const char n[] = "{\"payload_kg\": 2900, \"apogee_m\": 1000500, \"burnout\": [{\"t_s\": 2}], "
	                        "\"method\": \"rk4\", \"dt_s\": 0.01}";
	char err[256], *buf = NULL;
	size_t len = 0;
	FILE *f;

	memset(&b, 0, sizeof b);
	snprintf(b.dir, sizeof b.dir, "old-report");
	ck_assert(ap_json_read(a, strlen(a), &b.old, err, sizeof err) == 0);
	ck_assert(ap_json_read(n, strlen(n), &b.run, err, sizeof err) == 0);
	ck_assert_int_eq(ap_diff_compare(&b.old, &b.run, NULL, &b.diff), 0);
	b.compared = 1;
	f = open_memstream(&buf, &len);
	ap_baseline_write_md(f, &b);
	fclose(f);
	/* the two top-level numbers that changed; the array's and the string's change counted */
	ck_assert_str_eq(buf, "Changes since the baseline (`old-report`):\n\n"
	                 "| key | baseline | this run | change | relative |\n|---|---:|---:|---:|---:|\n"
	                 "| `payload_kg` | 3000.0 kg | 2900.0 kg | -100.0 | -3.33 % |\n"
	                 "| `apogee_m` | 1000.000 km | 1000.500 km | +0.500 | +0.05 % |\n"
	                 "\n2 more changes (arrays, strings and the studies): see the report's \"Changes since the "
	                 "baseline\".\n");
	free(buf);
	ap_baseline_free(&b);
}
END_TEST

int main(void)
{
	Suite *s = suite_create("diff");
	TCase *tc = tcase_create("core");

	tcase_add_checked_fixture(tc, setup, teardown);
	tcase_add_test(tc, test_changes);
	tcase_add_test(tc, test_identical);
	tcase_add_test(tc, test_tolerances);
	tcase_add_test(tc, test_ignore);
	tcase_add_test(tc, test_parse);
	tcase_add_test(tc, test_match);
	tcase_add_test(tc, test_json_out);
	tcase_add_test(tc, test_report_cells);
	tcase_add_test(tc, test_summary_md);
	suite_add_tcase(s, tc);
	return tu_run(s);
}
