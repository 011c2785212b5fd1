/* check_requirements.c: a definition's [requirements] (src/core/requirements.c) and their
 * evaluation in the report (src/report/report_req.c). The limits come from the paper: its
 * apogee of 1,145 km passes "apogee_m >= 1000 km" with about 145 km to spare and fails
 * "apogee_m >= 1200 km" by about 55 km; the margins themselves are computed here from the
 * flight this test flies, and the unit conversions by hand (1 km = 1000 m, 1 min = 60 s).
 * Every parse error is checked for the value it names and what it says is valid. */
#include <config.h>

#include <string.h>
#include <sys/stat.h>

#include "campaign.h"
#include "report_req.h"
#include "requirements.h"
#include "testutil.h"

/* --- parsing ----------------------------------------------------------------------------- */

static struct ap_req_set set;

static const struct ap_req *parse_ok(const char *id, const char *value)
{
	struct ap_diag d = { "" };

	ck_assert_msg(ap_req_parse_line(&set, id, value, 7, &d) == AP_OK, "%s = %s: %s", id, value, d.msg);
	return &set.req[set.n - 1];
}

/* 'value' is refused with a message holding each of the NULL-terminated needles. */
static void parse_fails(const char *id, const char *value, ...)
{
	struct ap_diag d = { "" };
	const char *want;
	va_list ap;

	ck_assert_msg(ap_req_parse_line(&set, id, value, 7, &d) == AP_EDATA, "accepted: %s = %s", id, value);
	va_start(ap, value);
	while ((want = va_arg(ap, const char *)) != NULL)
		ck_assert_msg(strstr(d.msg, want) != NULL, "%s = %s: '%s' lacks '%s'", id, value, d.msg, want);
	va_end(ap);
}

START_TEST(test_parse_forms)
{
	const struct ap_req *r;

	memset(&set, 0, sizeof set);
	r = parse_ok("R-001", "apogee_m >= 1000e3");
	ck_assert_str_eq(r->key, "apogee_m");
	ck_assert_int_eq(r->op, AP_REQ_GE);
	ck_assert(r->limit == 1000e3);
	ck_assert_str_eq(r->stat, "");
	r = parse_ok("R-002", "q_max_ascent_pa<=60e3"); /* no blanks needed around the comparison */
	ck_assert_int_eq(r->op, AP_REQ_LE);
	ck_assert(r->limit == 60e3);
	r = parse_ok("R-003", "accel_max_ascent_g0 < 12");
	ck_assert_int_eq(r->op, AP_REQ_LT);
	r = parse_ok("R-004", "apogee_m > 1000e3 at p5"); /* statistics in any case, kept as listed */
	ck_assert_int_eq(r->op, AP_REQ_GT);
	ck_assert_str_eq(r->stat, "P5");
	r = parse_ok("R-005", "t_apogee_s <= 11 min at mean");
	ck_assert_str_eq(r->stat, "mean");
	ck_assert(r->limit == 660);
	ck_assert_str_eq(r->limit_text, "11 min");
	ck_assert_int_eq(r->line, 7);
	ck_assert_uint_eq(set.n, 5);
}
END_TEST

/* Each unit by hand: km = 1e3 m, kPa = 1e3 Pa, MPa = 1e6 Pa, min = 60 s, h = 3600 s, km/s =
 * 1e3 m/s, t = 1e3 kg, MNs = 1e6 Ns; and a key's own unit needs no scale. */
START_TEST(test_units)
{
	static const struct {
		const char *value;
		double limit;
	} cases[] = {
		{ "apogee_m >= 1000 km", 1e6 }, { "apogee_m >= 1000 m", 1000 }, { "q_max_ascent_pa <= 60 kPa", 60e3 },
		{ "q_max_descent_pa <= 2.5 MPa", 2.5e6 }, { "q_max_ascent_pa <= 101325 Pa", 101325 },
		{ "t_impact_s <= 20 min", 1200 }, { "t_end_s <= 0.5 h", 1800 }, { "accel_max_ascent_g0 <= 12 g0", 12 },
		{ "v_impact_mps <= 3.2 km/s", 3200 }, { "stage_dv_mps[0] >= 2 km/s", 2000 },
		{ "burnout[1].t_s <= 2 min", 120 }, { "liftoff_mass_kg <= 25 t", 25e3 },
		{ "stage_total_impulse_ns[0] >= 43 MNs", 43e6 }, { "mach_max_ascent <= 9", 9 },
	};
	char id[16];
	size_t i;

	memset(&set, 0, sizeof set);
	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		snprintf(id, sizeof id, "U-%zu", i);
		tu_assert_rel(parse_ok(id, cases[i].value)->limit, cases[i].limit, 1e-15);
	}
	ck_assert_str_eq(ap_req_key_dimension("burnout[0].h_m", NULL), "a length");
	ck_assert_ptr_null(ap_req_key_dimension("mr_overall", NULL));
}
END_TEST

START_TEST(test_parse_errors)
{
	memset(&set, 0, sizeof set);
	/* a wrong dimension: the value, the key, its dimension and its units */
	parse_fails("R-1", "apogee_m >= 1000 kPa", "R-1:", "'kPa' is not a unit of apogee_m", "a length", "m or km", NULL);
	parse_fails("R-1", "t_apogee_s <= 11 km", "'km' is not a unit of t_apogee_s", "s, min or h", NULL);
	parse_fails("R-1", "q_max_ascent_pa <= 60 kpa", "'kpa'", "Pa, kPa or MPa", NULL); /* units keep their case */
	parse_fails("R-1", "mach_max_ascent <= 9 km", "'km'", "mach_max_ascent takes no unit", NULL);
	/* comparisons */
	parse_fails("R-1", "apogee_m => 1000", "'=>' is not a comparison", ">=, <=, > or <", NULL);
	parse_fails("R-1", "apogee_m == 1000", "'==' is not a comparison", NULL);
	parse_fails("R-1", "apogee_m 1000", "'1000' after 'apogee_m' is not a comparison", NULL);
	parse_fails("R-1", "apogee_m", "needs a comparison and a limit", NULL);
	/* limits */
	parse_fails("R-1", "apogee_m >= 1e3x", "'1e3x' is not a number", "e.g. 1000e3", NULL);
	parse_fails("R-1", "apogee_m >= high", "'high' is not a number", NULL);
	parse_fails("R-1", "apogee_m >= inf", "'inf' is not a number", NULL);
	parse_fails("R-1", "apogee_m >=", "needs a limit", NULL);
	parse_fails("R-1", ">= 1000", "does not start with an output key", "KEY OP LIMIT", NULL);
	/* statistics */
	parse_fails("R-1", "apogee_m >= 1000 km at P7", "'P7' is not a statistic", "mean, sd, P1, P5, P50, P95, P99", NULL);
	parse_fails("R-1", "apogee_m >= 1000 km at", "'at' needs a statistic", NULL);
	parse_fails("R-1", "h_max_m >= 1000 km at P5", "the dispersion does not report 'h_max_m'", "apogee_m",
	            "t_apogee_s", NULL);
	parse_fails("R-1", "apogee_m >= 1000 km at P5 please", "unexpected 'please'", NULL);
	/* ids */
	parse_fails("R 1", "apogee_m >= 1", "'R 1' is not a requirement id", "e.g. R-001", NULL);
	parse_fails("R-1.txt", "x", "unknown attribute 'txt'", "R-1.text", NULL);
	parse_fails("R-1.text", "", "an empty text", NULL);
	ck_assert_uint_eq(set.n, 0);
	parse_ok("R-1", "apogee_m >= 1");
	parse_fails("r-1", "apogee_m >= 2", "requirement 'r-1' given twice (first at line 7)", NULL);
}
END_TEST

/* --- definitions ------------------------------------------------------------------------ */

static const char *tmp_dir(void)
{
	static char dir[4096];
	const char *b = getenv("top_builddir");

	if (!dir[0])
		snprintf(dir, sizeof dir, "%s%s", b && b[0] ? b : "", b && b[0] ? "/tests/check_requirements.tmp"
		                                                                   : "check_requirements.tmp");
	mkdir(dir, 0777);
	return dir;
}

static const char *tmp_def(const char *text)
{
	static char path[4200];
	FILE *f;

	snprintf(path, sizeof path, "%s/def.ini", tmp_dir());
	ck_assert_ptr_nonnull(f = fopen(path, "w"));
	fputs(text, f);
	ck_assert_int_eq(fclose(f), 0);
	return path;
}

static struct ap_campaign_def def;

START_TEST(test_definition)
{
	struct ap_diag d = { "" };
	const char *path = tmp_def("[report]\nname = r\n\n[requirements]\nR-002.text = Max q within 60 kPa\n"
	                           "R-001 = apogee_m >= 1000 km\nR-001.text = Apogee above 1000 km\n"
	                           "R-002 = q_max_ascent_pa <= 60 kPa\nR-003 = accel_max_ascent_g0 <= 12\n");

	ck_assert_msg(ap_campaign_def_load(&def, path, &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(def.requirements.n, 3);
	ck_assert_str_eq(def.requirements.req[0].text, "Apogee above 1000 km");
	ck_assert_str_eq(def.requirements.req[1].text, "Max q within 60 kPa"); /* a text before its requirement */
	ck_assert_str_eq(def.requirements.req[2].text, "accel_max_ascent_g0 <= 12"); /* the default: as written */
	ck_assert_int_eq(def.requirements.req[1].line, 8);

	path = tmp_def("[requirements]\nR-001 = apogee_m >= 1000 km\nR-009.text = Nothing\n");
	ck_assert_int_eq(ap_campaign_def_load(&def, path, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, "def.ini:3: R-009.text: no requirement 'R-009'") != NULL, "%s", d.msg);
	path = tmp_def("[requirements]\nR-001 = apogee_m >= 1000 furlongs\n");
	ck_assert_int_eq(ap_campaign_def_load(&def, path, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, "def.ini:2: R-001: 'furlongs' is not a unit of apogee_m") != NULL, "%s", d.msg);
	/* the INI reader refuses a repeated id first, naming both lines */
	path = tmp_def("[requirements]\nR-001 = apogee_m >= 1000 km\n\nR-001 = apogee_m >= 900 km\n");
	ck_assert_int_eq(ap_campaign_def_load(&def, path, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, "def.ini:4:") && strstr(d.msg, "R-001") && strstr(d.msg, "line 2"), "%s", d.msg);
	path = tmp_def("[requirement]\nR-001 = apogee_m >= 1000 km\n");
	ck_assert_int_eq(ap_campaign_def_load(&def, path, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, "[requirements]") != NULL, "%s", d.msg);
}
END_TEST

/* --- evaluation on the paper's flight ---------------------------------------------------- */

static struct tu_model model;
static struct ap_campaign camp;

static void flight_setup(void)
{
	struct ap_diag d = { "" };

	tu_model_load(&model, "data/vehicles/pegasus-xl.ini");
	memset(&camp, 0, sizeof camp);
	camp.vehicle = model.v;
	ap_flight_opts_default(&camp.opts); /* the paper's: Euler, dt = 0.01 s */
	ck_assert_msg(ap_flight_run(&camp.vehicle, &model.atm, &model.aero, &camp.opts, &camp.flight, NULL, &d) == AP_OK,
	              "%s", d.msg);
}

static void flight_teardown(void)
{
	tu_model_free(&model);
}

/* 'def' with the requirements given as "ID = VALUE" lines. */
static void def_with(const char *lines)
{
	char text[4096];
	struct ap_diag d = { "" };

	snprintf(text, sizeof text, "[report]\nname = t\n[requirements]\n%s", lines);
	ck_assert_msg(ap_campaign_def_load(&def, tmp_def(text), &d) == AP_OK, "%s", d.msg);
}

START_TEST(test_paper_margins)
{
	static struct ap_req_eval ev;
	static struct ap_req_table t;
	struct ap_diag d = { "" };
	const struct ap_flight_result *f = &camp.flight;
	char want[64];

	def_with("R-001 = apogee_m >= 1000 km\nR-002 = apogee_m >= 1200 km\nR-003 = q_max_ascent_pa <= 120 kPa\n"
	         "R-004 = t_karman_up_s <= 2 min\nR-005 = stage_dv_mps[0] >= 2 km/s\nR-006 = burnout[2].t_s < 300\n");
	ck_assert_msg(ap_report_req_evaluate(&camp, &def, &ev, &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(ev.n, 6);
	/* the paper's 1,145 km: 145 km above 1000 km (within its 0.1 %), 55 km below 1200 km */
	ck_assert_int_eq(ev.r[0].verdict, AP_REQ_PASS);
	ck_assert(ev.r[0].achieved == f->apogee);
	ck_assert(ev.r[0].margin == f->apogee - 1e6);
	tu_assert_abs(ev.r[0].margin, 145e3, 1.145e3);
	tu_assert_rel(ev.r[0].margin_pct, 100 * (f->apogee - 1e6) / 1e6, 1e-12);
	ck_assert_int_eq(ev.r[1].verdict, AP_REQ_FAIL);
	ck_assert(ev.r[1].margin == f->apogee - 1.2e6);
	tu_assert_abs(ev.r[1].margin, -55e3, 1.145e3);
	/* an upper limit's margin is limit - achieved: positive when below it */
	ck_assert_int_eq(ev.r[2].verdict, f->q_max_ascent <= 120e3 ? AP_REQ_PASS : AP_REQ_FAIL);
	ck_assert(ev.r[2].margin == 120e3 - f->q_max_ascent);
	ck_assert(ev.r[3].margin == 120 - f->t_karman_up); /* the paper: above 100 km at 90 s */
	ck_assert_int_eq(ev.r[3].verdict, AP_REQ_PASS);
	ck_assert(ev.r[4].achieved == f->stage_dv[0]);
	ck_assert(ev.r[5].achieved == f->burnout[2].t);
	ck_assert_uint_eq(ev.npass, 5);
	ck_assert_uint_eq(ev.nfail, 1);
	ck_assert(!ap_req_all_pass(&ev));

	/* the table: km for a length over 10 km, signed margins, a word beside the symbol */
	ap_report_req_table(&def, &ev, &t);
	ck_assert_str_eq(t.row[0].required, "\u2265 1000.000 km");
	snprintf(want, sizeof want, "%.3f km", f->apogee / 1e3);
	ck_assert_str_eq(t.row[0].achieved, want);
	snprintf(want, sizeof want, "%+.3f km", (f->apogee - 1e6) / 1e3);
	ck_assert_str_eq(t.row[0].margin, want);
	snprintf(want, sizeof want, "%+.1f %%", 100 * (f->apogee - 1e6) / 1e6);
	ck_assert_str_eq(t.row[0].margin_pct, want);
	ck_assert_str_eq(t.row[0].verdict, "\u2713 PASS");
	ck_assert_str_eq(t.row[1].verdict, "\u2717 FAIL");
	ck_assert(t.row[1].margin[0] == '-');
	ck_assert_str_eq(t.row[2].required, "\u2264 120.0 kPa");
	ck_assert_str_eq(t.row[3].required, "\u2264 120.00 s");
	ck_assert_str_eq(t.row[4].required, "\u2265 2.000 km/s");
	ck_assert_str_eq(t.verdict, "1 of 6 requirements fails: R-002.");
}
END_TEST

START_TEST(test_statistic_without_dispersion)
{
	static struct ap_req_eval ev;
	static struct ap_req_table t;
	struct ap_diag d = { "" };

	def_with("R-001 = apogee_m >= 1000 km\nR-004 = apogee_m >= 1000 km at P5\n");
	ck_assert_msg(ap_report_req_evaluate(&camp, &def, &ev, &d) == AP_OK, "%s", d.msg);
	ck_assert_int_eq(ev.r[1].verdict, AP_REQ_NOT_EVALUATED);
	ck_assert_str_eq(ev.r[1].note, "not evaluated: the report ran no dispersion");
	ck_assert(isnan(ev.r[1].achieved));
	ck_assert_uint_eq(ev.nnot, 1);
	ck_assert(!ap_req_all_pass(&ev)); /* not a pass: the exit status counts it as a failure */
	ap_report_req_table(&def, &ev, &t);
	ck_assert_str_eq(t.row[1].verdict, "? NOT EVALUATED");
	ck_assert_str_eq(t.verdict, "1 of 2 requirements not evaluated: R-004.");
}
END_TEST

static void eval_fails(const char *lines, const char *want1, const char *want2)
{
	static struct ap_req_eval ev;
	struct ap_diag d = { "" };

	def_with(lines);
	ck_assert_int_eq(ap_report_req_evaluate(&camp, &def, &ev, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, want1) != NULL, "'%s' lacks '%s'", d.msg, want1);
	ck_assert_msg(strstr(d.msg, want2) != NULL, "'%s' lacks '%s'", d.msg, want2);
}

START_TEST(test_unknown_keys)
{
	eval_fails("R-001 = apogee_km >= 1000\n", "def.ini:4: R-001: no output 'apogee_km'", "did you mean apogee_m");
	eval_fails("R-001 = t_apogee >= 600\n", "no output 't_apogee'", "t_apogee_s");
	eval_fails("\nR-001 = zzzzzzzzzzzz >= 1\n", "def.ini:5: R-001: no output 'zzzzzzzzzzzz'",
	           "the keys are those of the report's data/summary.json");
	eval_fails("R-001 = stage_dv_mps[3] >= 1\n", "no output 'stage_dv_mps[3]'", "stage_dv_mps[0]");
	eval_fails("R-001 = vehicle >= 1\n", "'vehicle' is not a number", "summary.json");
	eval_fails("R-001 = drag >= 1\n", "'drag' is not a number", "a requirement compares a number");
}
END_TEST

/* A value that is null in summary.json (an event not reached) fails; the core alone. */
START_TEST(test_null_fails)
{
	static struct ap_req_eval ev;
	struct ap_req_value v[] = { { "t_impact_s", NAN, AP_REQ_NULL }, { "apogee_m", 5e5, AP_REQ_NUMBER } };
	struct ap_diag d = { "" };

	memset(&set, 0, sizeof set);
	parse_ok("R-1", "t_impact_s <= 20 min");
	parse_ok("R-2", "apogee_m < 0.5e6");   /* equal is not below */
	parse_ok("R-3", "apogee_m <= 500 km"); /* but it is at most */
	ck_assert(ap_req_set_finish(&set, "x.ini", &d) == AP_OK);
	ck_assert(ap_req_evaluate(&set, v, 2, NULL, NULL, "x.ini", &ev, &d) == AP_OK);
	ck_assert_int_eq(ev.r[0].verdict, AP_REQ_FAIL);
	ck_assert_str_eq(ev.r[0].note, "not reached (null in summary.json)");
	ck_assert_int_eq(ev.r[1].verdict, AP_REQ_FAIL);
	ck_assert(ev.r[1].margin == 0);
	ck_assert_int_eq(ev.r[2].verdict, AP_REQ_PASS);
}
END_TEST

/* A dispersion that ran, standing in for ap_campaign_disp_value: it knows apogee_m only
 * (a vertical flight's outputs have no impact point), P5 = 1100 km and sd = 20 km. */
static int fake_disp(void *user, const char *key, const char *stat, double *x)
{
	(void)user;
	if (strcmp(key, "apogee_m") != 0)
		return -1;
	if (strcmp(stat, "P5") == 0)
		*x = 1100e3;
	else if (strcmp(stat, "sd") == 0)
		*x = 20e3;
	else if (strcmp(stat, "mean") == 0)
		*x = 1140e3;
	else
		return -1;
	return 0;
}

START_TEST(test_statistics)
{
	static struct ap_req_eval ev;
	struct ap_diag d = { "" };

	memset(&set, 0, sizeof set);
	parse_ok("R-1", "apogee_m >= 1000 km at P5");
	parse_ok("R-2", "apogee_m <= 15 km at sd");
	parse_ok("R-3", "impact_downrange_m <= 100 km at P95");
	ck_assert(ap_req_set_finish(&set, "x.ini", &d) == AP_OK);
	ck_assert(ap_req_evaluate(&set, NULL, 0, fake_disp, NULL, "x.ini", &ev, &d) == AP_OK);
	ck_assert_int_eq(ev.r[0].verdict, AP_REQ_PASS);
	ck_assert(ev.r[0].achieved == 1100e3 && ev.r[0].margin == 100e3);
	tu_assert_rel(ev.r[0].margin_pct, 10, 1e-12);
	ck_assert_int_eq(ev.r[1].verdict, AP_REQ_FAIL);
	ck_assert(ev.r[1].margin == -5e3);
	ck_assert_int_eq(ev.r[2].verdict, AP_REQ_NOT_EVALUATED);
	ck_assert_str_eq(ev.r[2].note, "not evaluated: the dispersion has no impact_downrange_m");
}
END_TEST

/* summary.md stays the size of a pull-request comment: 15 requirements with long texts are
 * listed (texts cut), of 20 only the 5 that fail (1150 to 1190 km, above the paper's 1,145). */
START_TEST(test_summary_md_size)
{
	static struct ap_req_eval ev;
	static struct ap_req_table t;
	struct ap_report_md md = { &camp, &def, &t, NULL };
	struct ap_diag d = { "" };
	char lines[4096], *text = NULL;
	size_t len = 0, i, n = 0, used = 0;
	FILE *f;

	for (i = 0; i < 15; i++)
		used += (size_t)snprintf(lines + used, sizeof lines - used, "R-%03zu = apogee_m >= %zu km\nR-%03zu.text = "
		                         "%s\n", i + 1, 1000 + 10 * i, i + 1, "The apogee of the reference flight stays "
		                         "above the limit the mission analysis sets for the payload's experiment");
	def_with(lines);
	ck_assert_msg(ap_report_req_evaluate(&camp, &def, &ev, &d) == AP_OK, "%s", d.msg);
	ap_report_req_table(&def, &ev, &t);
	ck_assert_ptr_nonnull(f = open_memstream(&text, &len));
	ap_report_req_put_md(f, &md);
	ck_assert_int_eq(fclose(f), 0);
	for (i = 0; i < len; i++)
		n += text[i] == '\n';
	ck_assert_msg(n < 60 && len < 4096, "summary.md: %zu lines, %zu bytes", n, len);
	ck_assert_ptr_nonnull(strstr(text, "| \u2705 PASS | R-001 | The apogee of the reference flight stays above the "
	                                   "limit the mission analysis se\u2026 |")); /* 80 bytes */
	ck_assert_ptr_nonnull(strstr(text, "| \u2705 PASS | R-015 |")); /* 1140 km */
	ck_assert_ptr_nonnull(strstr(text, "| Apogee time |"));
	ck_assert_ptr_nonnull(strstr(text, "| Stage 3 delta-v |"));
	free(text);
	text = NULL;
	for (i = 0, used = 0; i < 20; i++)
		used += (size_t)snprintf(lines + used, sizeof lines - used, "R-%03zu = apogee_m >= %zu km\n", i + 1,
		                         1000 + 10 * i);
	def_with(lines);
	ck_assert_msg(ap_report_req_evaluate(&camp, &def, &ev, &d) == AP_OK, "%s", d.msg);
	ap_report_req_table(&def, &ev, &t);
	ck_assert_ptr_nonnull(f = open_memstream(&text, &len));
	ap_report_req_put_md(f, &md);
	ck_assert_int_eq(fclose(f), 0);
	ck_assert_ptr_null(strstr(text, "R-015 |"));
	ck_assert_ptr_nonnull(strstr(text, "| \u274c FAIL | R-016 |"));
	ck_assert_ptr_nonnull(strstr(text, "| \u274c FAIL | R-020 |"));
	ck_assert_ptr_nonnull(strstr(text, "15 more (passing) in the report's compliance table."));
	free(text);
}
END_TEST

static Suite *requirements_suite(void)
{
	Suite *s = suite_create("requirements");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits"), *flight = tcase_create("Flight");

	tcase_add_test(core, test_parse_forms);
	tcase_add_test(core, test_units);
	tcase_add_test(core, test_definition);
	tcase_add_test(limits, test_parse_errors);
	tcase_add_test(limits, test_null_fails);
	tcase_add_test(limits, test_statistics);
	tcase_add_unchecked_fixture(flight, flight_setup, flight_teardown);
	tcase_add_test(flight, test_paper_margins);
	tcase_add_test(flight, test_statistic_without_dispersion);
	tcase_add_test(flight, test_unknown_keys);
	tcase_add_test(flight, test_summary_md_size);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	suite_add_tcase(s, flight);
	return s;
}

int main(void)
{
	SRunner *sr = srunner_create(requirements_suite());
	int failed;

	srunner_run_all(sr, CK_NORMAL);
	failed = srunner_ntests_failed(sr);
	srunner_free(sr);
	return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
