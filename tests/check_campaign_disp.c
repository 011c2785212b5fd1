/* check_campaign_disp.c: a report definition's [dispersion], run by the campaign, and
 * ap_campaign_disp_value, the statistics requirements read: zero spread gives the
 * reference flight flown here, the percentiles are the type 7 ones computed here from the
 * samples' outputs, the samples do not depend on the threads, the section's method
 * overrides the report's, and bad input names the file and line. */
#include <config.h>

#include <string.h>

#include "campaign.h"
#include "testutil.h"

static struct ap_campaign camp, camp2;
static struct ap_campaign_def def;

static void run(struct ap_campaign *c, const char *fixture, unsigned threads, struct tu_model *m)
{
	struct ap_diag d = { "" };

	ck_assert_msg(ap_campaign_def_load(&def, tu_path(fixture), &d) == AP_OK, "%s", d.msg);
	ck_assert_msg(def.have_dispersion, "%s: no [dispersion] read", fixture);
	tu_model_load(m, "data/vehicles/pegasus-xl.ini");
	ck_assert_msg(ap_campaign_run(c, &def, &m->v, &m->atm, &m->aero, threads, NULL, NULL, &d) == AP_OK, "%s",
	              d.msg);
	ck_assert_ptr_nonnull(c->disp);
}

static int cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* The p-quantile of the finite values of x (n), type 7 (Hyndman & Fan): x sorted,
 * h = (m - 1) p, x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]). */
static double type7(const double *x, size_t n, double p)
{
	double *s = malloc(n * sizeof *s), h, q;
	size_t i, m = 0, lo;

	ck_assert_ptr_nonnull(s);
	for (i = 0; i < n; i++)
		if (isfinite(x[i]))
			s[m++] = x[i];
	qsort(s, m, sizeof *s, cmp);
	h = (double)(m - 1) * p;
	lo = (size_t)floor(h);
	q = lo + 1 < m ? s[lo] + (h - (double)lo) * (s[lo + 1] - s[lo]) : s[lo];
	free(s);
	return q;
}

START_TEST(test_zero_spread)
{
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_flight_result r;
	struct ap_diag d;
	double p5, p50, p95, mean, sd;

	run(&camp, "tests/fixtures/report-disp-none.ini", 2, &m);
	/* the nominal flight, flown here: the paper's vehicle, DOPRI5 at its defaults */
	ap_flight_opts_default(&o);
	o.method = AP_METHOD_DOPRI5;
	ck_assert_msg(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d) == AP_OK, "%s", d.msg);
	ck_assert_int_eq(ap_campaign_disp_value(&camp, "apogee_m", "P5", &p5), 0);
	ck_assert_int_eq(ap_campaign_disp_value(&camp, "apogee_m", "p50", &p50), 0);
	ck_assert_int_eq(ap_campaign_disp_value(&camp, "apogee_m", "P95", &p95), 0);
	ck_assert_int_eq(ap_campaign_disp_value(&camp, "apogee_m", "mean", &mean), 0);
	ck_assert_int_eq(ap_campaign_disp_value(&camp, "apogee_m", "SD", &sd), 0);
	ck_assert_msg(p5 == r.apogee && p50 == r.apogee && p95 == r.apogee, "P5 %.17g, P50 %.17g, P95 %.17g, flown %.17g",
	              p5, p50, p95, r.apogee);
	tu_assert_rel(mean, r.apogee, 1e-14);
	ck_assert_msg(sd == 0, "sd %g", sd);
	ck_assert_uint_eq(camp.disp->n, 8);
	/* unknown outputs and statistics, a campaign without a dispersion */
	ck_assert_int_eq(ap_campaign_disp_value(&camp, "apogee", "P5", &p5), -1);
	ck_assert_int_eq(ap_campaign_disp_value(&camp, "apogee_m", "P6", &p5), -1);
	ck_assert_int_eq(ap_campaign_disp_value(&camp, "impact_downrange_m", "P5", &p5), -1); /* vertical: no such output */
	ap_campaign_free(&camp);
	ck_assert_int_eq(ap_campaign_disp_value(&camp, "apogee_m", "P5", &p5), -1);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_percentiles)
{
	static const char *const stat[] = { "P1", "P5", "P50", "P95", "P99" };
	static const double p[] = { 0.01, 0.05, 0.50, 0.95, 0.99 };
	struct tu_model m;
	size_t n, i, k;
	double v, want, sum = 0;

	run(&camp, "tests/fixtures/report-disp-small.ini", 1, &m);
	n = camp.disp->n;
	ck_assert_uint_eq(n, 200);
	for (k = 0; k < camp.disp->nout; k++)
		for (i = 0; i < 5; i++) {
			want = type7(camp.disp->acc.x[k], n, p[i]);
			ck_assert_int_eq(ap_campaign_disp_value(&camp, ap_disp_output_name(k), stat[i], &v), 0);
			tu_assert_rel(v, want, 1e-14);
		}
	for (i = 0; i < n; i++)
		sum += camp.disp->acc.x[0][i];
	ck_assert_int_eq(ap_campaign_disp_value(&camp, "apogee_m", "mean", &v), 0);
	tu_assert_rel(v, sum / (double)n, 1e-12);
	ck_assert_int_eq(ap_campaign_disp_value(&camp, "apogee_m", "min", &v), 0);
	ck_assert_msg(v == type7(camp.disp->acc.x[0], n, 0), "min %.17g", v);
	/* the same samples on two threads, bit for bit */
	ck_assert_msg(ap_campaign_run(&camp2, &def, &m.v, &m.atm, &m.aero, 2, NULL, NULL, NULL) == AP_OK, "run");
	for (k = 0; k < camp.disp->nout; k++)
		ck_assert_int_eq(memcmp(camp.disp->acc.x[k], camp2.disp->acc.x[k], n * sizeof(double)), 0);
	ck_assert_int_eq(memcmp(camp.disp->value, camp2.disp->value, camp.disp->nin * n * sizeof(double)), 0);
	ck_assert_int_eq(memcmp(camp.disp->st, camp2.disp->st, sizeof camp.disp->st), 0);
	ap_campaign_free(&camp);
	ap_campaign_free(&camp2);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_method_override)
{
	struct tu_model m;

	run(&camp, "tests/fixtures/report-disp-method.ini", 1, &m);
	ck_assert_int_eq(camp.opts.method, AP_METHOD_EULER);
	ck_assert(camp.opts.dt == 0.01);
	ck_assert_int_eq(camp.disp->opts.method, AP_METHOD_RK4);
	ck_assert(camp.disp->opts.dt == 0.05);
	ap_campaign_free(&camp);
	tu_model_free(&m);
	/* without method = the dispersion flies the report's */
	run(&camp, "tests/fixtures/report-disp-none.ini", 1, &m);
	ck_assert_int_eq(camp.disp->opts.method, AP_METHOD_DOPRI5);
	ap_campaign_free(&camp);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_errors)
{
	struct ap_diag d = { "" };
	char want[4200];

	ck_assert_int_eq(ap_campaign_def_load(&def, tu_path("tests/fixtures/report-disp-bad.ini"), &d), AP_EDATA);
	snprintf(want, sizeof want, "%s:8: cd_scale: ", tu_path("tests/fixtures/report-disp-bad.ini"));
	ck_assert_msg(strncmp(d.msg, want, strlen(want)) == 0, "%s", d.msg);
}
END_TEST

int main(void)
{
	Suite *s = suite_create("campaign_disp");
	TCase *tc = tcase_create("core");
	SRunner *sr;
	int failed;

	tcase_set_timeout(tc, 120);
	tcase_add_test(tc, test_zero_spread);
	tcase_add_test(tc, test_percentiles);
	tcase_add_test(tc, test_method_override);
	tcase_add_test(tc, test_errors);
	suite_add_tcase(s, tc);
	sr = srunner_create(s);
	srunner_run_all(sr, CK_NORMAL);
	failed = srunner_ntests_failed(sr);
	srunner_free(sr);
	return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
