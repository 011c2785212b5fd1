/* check_study.c: mass-fraction ranges and the paper's sweeps (Figs. 5 and 8), each
 * extreme within 0.1 % of the paper's figures; a report definition's convergence lists
 * and the study each method flies from them. */
#include <config.h>

#include <pthread.h>
#include <stdint.h>
#include <string.h>
#include <time.h>

#include "campaign.h"
#include "study.h"
#include "testutil.h"

START_TEST(test_range_points)
{
	struct ap_range r;
	struct ap_diag d;

	/* half:max:1 of 14.8073: 7.40365, 8.40365, ..., 14.40365, then 14.8073 itself */
	ck_assert_int_eq(ap_range_parse(&r, "half:max:1", 14.8073, 1, &d), AP_OK);
	ck_assert_uint_eq(ap_range_count(&r), 9);
	tu_assert_abs(ap_range_value(&r, 0), 7.40365, 1e-12);
	tu_assert_abs(ap_range_value(&r, 7), 14.40365, 1e-12);
	tu_assert_abs(ap_range_value(&r, 8), 14.8073, 1e-12);
	/* a step longer than the range: MIN, then MAX (the definition: MAX always included) */
	ck_assert_int_eq(ap_range_parse(&r, "2:5:1e10", 14.8073, 1, &d), AP_OK);
	ck_assert_uint_eq(ap_range_count(&r), 2);
	tu_assert_abs(ap_range_value(&r, 0), 2, 0);
	tu_assert_abs(ap_range_value(&r, 1), 5, 0);
	/* a step that lands on MAX: no duplicate end point */
	ck_assert_int_eq(ap_range_parse(&r, "1.5:2.5:0.5", 3, 1, &d), AP_OK);
	ck_assert_uint_eq(ap_range_count(&r), 3);
	tu_assert_abs(ap_range_value(&r, 2), 2.5, 1e-12);
	/* 2, 2.3, 2.6, 2.9, then 3 */
	ck_assert_int_eq(ap_range_parse(&r, "2:3:0.3", 3, 1, &d), AP_OK);
	ck_assert_uint_eq(ap_range_count(&r), 5);
	tu_assert_abs(ap_range_value(&r, 3), 2.9, 1e-12);
	tu_assert_abs(ap_range_value(&r, 4), 3, 0);
	/* 0.1 steps accumulate rounding; 1.0:2.0:0.1 is 11 points, not 12 */
	ck_assert_int_eq(ap_range_parse(&r, "1.1:2.1:0.1", 3, 1, &d), AP_OK);
	ck_assert_uint_eq(ap_range_count(&r), 11);
	/* a single value */
	ck_assert_int_eq(ap_range_parse(&r, "max", 8.0905, 3, &d), AP_OK);
	ck_assert_uint_eq(ap_range_count(&r), 1);
	tu_assert_abs(ap_range_value(&r, 0), 8.0905, 0);
	ck_assert_int_eq(ap_range_parse(&r, "5", 8.0905, 3, &d), AP_OK);
	tu_assert_abs(ap_range_value(&r, 0), 5, 0);
}
END_TEST

static void expect_bad(const char *text, const char *needle)
{
	struct ap_range r;
	struct ap_diag d;

	ck_assert_int_eq(ap_range_parse(&r, text, 14.8073, 1, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, needle) != NULL, "'%s': message '%s' lacks '%s'", text, d.msg, needle);
}

START_TEST(test_range_errors)
{
	expect_bad("10:8:1", "MIN 10 is greater than MAX 8");
	expect_bad("8:10:0", "STEP '0' must be a positive number");
	expect_bad("8:10:-1", "STEP '-1'");
	expect_bad("8:10:nan", "STEP 'nan'");
	expect_bad("8:15.4:1", "exceeds the motor's maximum 14.8073");
	expect_bad("15.4", "exceeds the motor's maximum 14.8073");
	expect_bad("1:2:0.5", "must be greater than 1");
	expect_bad("abc", "'abc' is not a number");
	expect_bad("8:10", "the step is missing");
	expect_bad("8:9:1:2", "expected MIN:MAX:STEP");
	expect_bad("inf", "is not a number");
	expect_bad("", "is not a number");
}
END_TEST

static struct tu_model model;

static void setup(void) { tu_model_load(&model, "data/vehicles/pegasus-xl.ini"); }
static void teardown(void) { tu_model_free(&model); }

/* Sweep with 'text' ranges for each stage (NULL: that stage at its maximum). */
static void sweep(const char *const text[3], struct ap_sweep *s, unsigned threads)
{
	struct ap_range r[3];
	struct ap_flight_opts o;
	struct ap_diag d;
	size_t i;

	for (i = 0; i < 3; i++)
		ck_assert_int_eq(ap_range_parse(&r[i], text[i] ? text[i] : "max", model.v.stage[i].mr_max, i + 1, &d),
		                 AP_OK);
	ap_flight_opts_default(&o);
	ck_assert_msg(ap_sweep_run(&model.v, &model.atm, &model.aero, &o, r, threads, NULL, NULL, s, &d) == AP_OK,
	              "%s", d.msg);
}

static void check_span(const struct ap_sweep *s, double lo_km, double lo_mr, double hi_km)
{
	tu_assert_rel(s->point[s->worst].apogee, lo_km * 1e3, 1e-3);
	tu_assert_rel(s->point[s->worst].mr_overall, lo_mr, 1e-3);
	tu_assert_rel(s->point[s->best].apogee, hi_km * 1e3, 1e-3);
	/* the best flight is the lightest vehicle: every stage at its maximum (MR 8.095) */
	tu_assert_rel(s->point[s->best].mr_overall, 8.095, 1e-3);
	tu_assert_rel(s->best_result.apogee, s->point[s->best].apogee, 0);
}

START_TEST(test_fig8_stage_sweeps)
{
	static const char *const stage1[3] = { "half:max:0.1", NULL, NULL };
	static const char *const stage2[3] = { NULL, "half:max:0.1", NULL };
	static const char *const stage3[3] = { NULL, NULL, "half:max:0.1" };
	struct ap_sweep s;

	sweep(stage1, &s, 2);
	check_span(&s, 1004, 8.514, 1145);  /* paper: 1,004 km (MR 8.514) to 1,145 km */
	ap_sweep_free(&s);
	sweep(stage2, &s, 2);
	check_span(&s, 1016, 8.246, 1145);  /* 1,016 km (MR 8.246) to 1,145 km */
	ap_sweep_free(&s);
	sweep(stage3, &s, 2);
	check_span(&s, 1089, 8.143, 1145);  /* 1,089 km (MR 8.143) to 1,145 km */
	ap_sweep_free(&s);
}
END_TEST

START_TEST(test_fig5_grid)
{
	static const char *const grid[3] = { "half:max:1", "half:max:1", "half:max:1" };
	struct ap_sweep s;
	size_t i;

	sweep(grid, &s, 2);
	/* 9 x 7 x 6 points: from half by 1.0, then the maximum */
	ck_assert_uint_eq(s.n, 9 * 7 * 6);
	check_span(&s, 852, 8.713, 1145);   /* paper: lowest 852 km at MR 8.713 */
	/* no point past a motor's maximum (the paper's grid had one, 1,158 km at MR 8.074) */
	for (i = 0; i < s.n; i++)
		ck_assert(s.point[i].mr_overall >= ap_vehicle_mr_overall(&model.v) - 1e-9);
	/* the heavier the vehicle, the lower on the whole: the first point (all halves) is
	 * the worst */
	ck_assert_uint_eq(s.worst, 0);
	ap_sweep_free(&s);
}
END_TEST

/* A sweep's pilot flies a point as the sweep does, so its step count is the point's own:
 * the steps of the flight to its apogee at the sweep's dt (the batch flies to it, then
 * stops), from a pilot at dt 0.1 s scaled by 10 (within 0.5 %: the pilot's clock lands
 * on each burnout at its own grid); a pilot of the whole flight (to the impact, 1,198 s)
 * would count 1.9 times as many. The pilot's own steps are its batch's, 16 flights. */
START_TEST(test_sweep_pilot_steps)
{
	struct ap_flight_opts o;
	struct ap_flight_result r;
	struct ap_diag d;
	unsigned long long pilot;
	double steps;

	ap_flight_opts_default(&o);
	ck_assert_int_eq(ap_sweep_pilot(&model.v, &model.atm, &model.aero, &o, &steps, &pilot, &d), AP_OK);
	o.until = AP_UNTIL_APOGEE;
	ck_assert_int_eq(ap_flight_run(&model.v, &model.atm, &model.aero, &o, &r, NULL, &d), AP_OK);
	ck_assert_msg(fabs(steps / (double)r.steps - 1) < 5e-3, "pilot %.0f steps, the flight %llu", steps,
	              (unsigned long long)r.steps);
	ck_assert_msg(fabs((double)pilot / 16 * 10 - steps) < 1e-9 * steps, "pilot %llu steps for %.0f", pilot, steps);
}
END_TEST

START_TEST(test_threads_agree)
{
	static const char *const grid[3] = { "half:max:2", "half:max:2", NULL };
	struct ap_sweep one, two;
	size_t i;

	sweep(grid, &one, 1);
	sweep(grid, &two, 2);
	ck_assert_uint_eq(one.n, two.n);
	for (i = 0; i < one.n; i++) {
		ck_assert(one.point[i].apogee == two.point[i].apogee);
		ck_assert(memcmp(one.point[i].mr, two.point[i].mr, sizeof one.point[i].mr) == 0);
	}
	ap_sweep_free(&one);
	ap_sweep_free(&two);
	ap_sweep_free(&two); /* freeing twice is fine */
}
END_TEST

/* Three stages of 2,642,246 + 1 points each: 2642247^3 = 2^64 + 26 wraps a size_t to
 * 26 (the old count flew 26 flights); 10^7 points in each of three stages is 10^21,
 * beyond any size_t. Both are refused by name, and the unchecked count saturates. */
START_TEST(test_sweep_count_overflow)
{
	struct ap_range r[3];
	struct ap_sweep s;
	struct ap_flight_opts o;
	struct ap_diag d;
	size_t total, i;

	for (i = 0; i < 3; i++)
		r[i] = (struct ap_range){ 1.5, 1.5 + 2642246.0, 1.0 }; /* 2642247 points */
	ck_assert_uint_eq(ap_range_count(&r[0]), 2642247);
	ck_assert(ap_sweep_count(r, 3) == SIZE_MAX);
	ck_assert_int_eq(ap_sweep_count_checked(r, 3, &total, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "more than the 1e+12 a sweep may fly") != NULL, "%s", d.msg);
	ap_flight_opts_default(&o);
	ck_assert_int_eq(ap_sweep_run(&model.v, &model.atm, &model.aero, &o, r, 1, NULL, NULL, &s, &d), AP_EINVAL);
	ck_assert(s.point == NULL && s.n == 0);
	for (i = 0; i < 3; i++)
		r[i] = (struct ap_range){ 1.5, 1.5 + 1e7 - 1, 1.0 }; /* 10^7 points */
	ck_assert_int_eq(ap_sweep_count_checked(r, 3, &total, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "1e+21 flights") != NULL, "%s", d.msg);
	/* 10^12 itself is allowed (counted, not flown) */
	r[2] = (struct ap_range){ 1.5, 1.5, 1.0 };
	r[1] = (struct ap_range){ 1.5, 1.5 + 1e5 - 1, 1.0 };
	ck_assert_int_eq(ap_sweep_count_checked(r, 3, &total, &d), AP_OK);
	ck_assert(total == 1000000000000ULL);
}
END_TEST

/* The streamed points arrive in grid order, once each, with the same values as the kept
 * ones, with 1 thread and with more threads than flights; the best and worst copies
 * match the kept points. */
struct order_check {
	size_t next;
	const struct ap_sweep *kept;
	int bad;
};

static int check_order(void *user, size_t index, const struct ap_sweep_point *p)
{
	struct order_check *c = user;

	if (index != c->next++ || p->apogee != c->kept->point[index].apogee ||
	    p->mr_overall != c->kept->point[index].mr_overall)
		c->bad = 1;
	return 0;
}

static int fail_at_3(void *user, size_t index, const struct ap_sweep_point *p)
{
	(void)user, (void)p;
	return index == 3;
}

START_TEST(test_sweep_stream_order)
{
	static const char *const grid[3] = { "half:max:2", "half:max:2", NULL };
	struct ap_range r[3];
	struct ap_flight_opts o;
	struct ap_sweep kept, streamed;
	struct ap_diag d;
	unsigned threads[] = { 1, 3, 64 };
	size_t i, t;

	for (i = 0; i < 3; i++)
		ck_assert_int_eq(ap_range_parse(&r[i], grid[i] ? grid[i] : "max", model.v.stage[i].mr_max, i + 1, &d),
		                 AP_OK);
	ap_flight_opts_default(&o);
	o.dt = 0.05; /* cheap: the order is the point, not the figures */
	ck_assert_int_eq(ap_sweep_run(&model.v, &model.atm, &model.aero, &o, r, 1, NULL, NULL, &kept, &d), AP_OK);
	for (t = 0; t < 3; t++) {
		struct order_check c = { 0, &kept, 0 };

		ck_assert_int_eq(ap_sweep_stream(&model.v, &model.atm, &model.aero, &o, r, threads[t], 0, check_order, &c,
		                                 NULL, NULL, &streamed, &d), AP_OK);
		ck_assert(streamed.point == NULL);
		ck_assert_uint_eq(c.next, kept.n);
		ck_assert_int_eq(c.bad, 0);
		ck_assert_uint_eq(streamed.best, kept.best);
		ck_assert_uint_eq(streamed.worst, kept.worst);
		ck_assert(streamed.best_point.apogee == kept.point[kept.best].apogee);
		ck_assert(streamed.worst_point.apogee == kept.point[kept.worst].apogee);
		ck_assert(streamed.best_result.apogee == kept.best_result.apogee);
		ap_sweep_free(&streamed);
	}
	/* a failing output stops the sweep with AP_EIO */
	ck_assert_int_eq(ap_sweep_stream(&model.v, &model.atm, &model.aero, &o, r, 2, 0, fail_at_3, NULL, NULL, NULL,
	                                 &streamed, &d), AP_EIO);
	ck_assert_msg(strstr(d.msg, "flight 4") != NULL, "%s", d.msg);
	ap_sweep_free(&kept);
}
END_TEST

/* More threads than the old cap of 16 (and than flights) fly the same sweep. */
START_TEST(test_sweep_many_threads)
{
	static const char *const grid[3] = { "half:max:2", NULL, NULL };
	struct ap_sweep one, many;

	sweep(grid, &one, 1);
	sweep(grid, &many, 1024);
	ck_assert_uint_eq(one.n, many.n);
	ck_assert(one.point[one.best].apogee == many.point[many.best].apogee);
	ap_sweep_free(&one);
	ap_sweep_free(&many);
}
END_TEST

/* A cancel flag already set stops every study before its first flight; set from a timer
 * thread during a sweep, the sweep returns AP_ECANCEL within 100 ms of it. */
static volatile sig_atomic_t cancel_flag;

static double mono_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cancel_set_at;

static void *cancel_later(void *arg)
{
	struct timespec ts = { 0, 200 * 1000 * 1000 };

	(void)arg;
	nanosleep(&ts, NULL);
	cancel_set_at = mono_now();
	cancel_flag = 1;
	return NULL;
}

START_TEST(test_study_cancel)
{
	static const char *const grid[3] = { "half:max:0.1", "half:max:0.1", NULL };
	struct ap_range r[3];
	struct ap_flight_opts o;
	struct ap_sweep s;
	struct ap_converge_point pts[2];
	struct ap_flight_result fr;
	double dts[2] = { 0.01, 0.005 }, took;
	struct ap_diag d;
	pthread_t tid;
	size_t i;

	for (i = 0; i < 3; i++)
		ck_assert_int_eq(ap_range_parse(&r[i], grid[i] ? grid[i] : "max", model.v.stage[i].mr_max, i + 1, &d),
		                 AP_OK);
	ap_flight_opts_default(&o);
	o.cancel = &cancel_flag;
	cancel_flag = 1;
	ck_assert_int_eq(ap_flight_run(&model.v, &model.atm, &model.aero, &o, &fr, NULL, &d), AP_ECANCEL);
	ck_assert_int_eq(ap_converge_run(&model.v, &model.atm, &model.aero, &o, dts, 2, pts, &d), AP_ECANCEL);
	ck_assert_int_eq(ap_sweep_run(&model.v, &model.atm, &model.aero, &o, r, 2, NULL, NULL, &s, &d), AP_ECANCEL);
	ck_assert(s.point == NULL);
	/* 75 x 58 flights of some 3 ms: minutes; cancelled 200 ms in */
	cancel_flag = 0;
	ck_assert_int_eq(pthread_create(&tid, NULL, cancel_later, NULL), 0);
	ck_assert_int_eq(ap_sweep_run(&model.v, &model.atm, &model.aero, &o, r, 2, NULL, NULL, &s, &d), AP_ECANCEL);
	took = mono_now() - cancel_set_at;
	pthread_join(tid, NULL);
	ck_assert_msg(took < 0.1, "the sweep took %.3f s to stop", took);
	ck_assert_msg(strstr(d.msg, "cancelled") != NULL, "%s", d.msg);
}
END_TEST

/* [convergence] holds a list for each kind of study: dt_s and rtol. */
START_TEST(test_campaign_lists)
{
	static const double dt[] = { 0.2, 0.1, 0.05, 0.02 }, rtol[] = { 1e-6, 1e-8, 1e-10 };
	struct ap_campaign_def d;
	struct ap_diag diag;
	size_t i;

	ck_assert_int_eq(ap_campaign_def_load(&d, tu_path("tests/fixtures/methods-report.ini"), &diag), AP_OK);
	ck_assert(d.have_convergence);
	ck_assert_uint_eq(d.nconv_dt, 4);
	ck_assert_uint_eq(d.nconv_rtol, 3);
	for (i = 0; i < 4; i++)
		ck_assert(d.conv_dt[i] == dt[i]);
	for (i = 0; i < 3; i++)
		ck_assert(d.conv_rtol[i] == rtol[i]);
}
END_TEST

/* dopri5 varies its tolerance (never the time steps), the fixed-step methods their step;
 * the converged value is DOPRI5 at 1e-12, which an independent integrator, RK4 at dt
 * 0.002 s (fourth order: its error there is far below a metre), must confirm to 1 m.
 * Without an rtol list dopri5 flies 1e-4 ... 1e-11. */
START_TEST(test_campaign_convergence)
{
	struct ap_campaign_def d;
	struct ap_diag diag;
	static struct ap_campaign c;
	size_t i;

	ck_assert_int_eq(ap_campaign_def_load(&d, tu_path("tests/fixtures/methods-report.ini"), &diag), AP_OK);
	d.opts.method = AP_METHOD_DOPRI5;
	ck_assert_int_eq(ap_campaign_run(&c, &d, &model.v, &model.atm, &model.aero, 1, NULL, NULL, &diag), AP_OK);
	ck_assert_uint_eq(c.nconv, 3);
	for (i = 0; i < 3; i++)
		ck_assert(c.conv[i].rtol == d.conv_rtol[i] && isnan(c.conv[i].dt));
	ck_assert(c.conv_ref_opts.method == AP_METHOD_DOPRI5 && c.conv_ref_opts.rtol == 1e-12);
	{
		struct ap_flight_opts o = d.opts;
		struct ap_flight_result rk;

		o.method = AP_METHOD_RK4;
		o.dt = 0.002;
		ck_assert_int_eq(ap_flight_run(&c.vehicle, &model.atm, &model.aero, &o, &rk, NULL, &diag), AP_OK);
		ck_assert_msg(fabs(c.conv_ref.apogee - rk.apogee) < 1, "converged %.4f m, RK4 %.4f m", c.conv_ref.apogee,
		              rk.apogee);
	}
	ap_campaign_free(&c);
	d.nconv_rtol = 0;
	ck_assert_int_eq(ap_campaign_run(&c, &d, &model.v, &model.atm, &model.aero, 1, NULL, NULL, &diag), AP_OK);
	ck_assert_uint_eq(c.nconv, 8);
	ck_assert(c.conv[0].rtol == 1e-4 && c.conv[7].rtol == 1e-11);
	ap_campaign_free(&c);
	d.opts.method = AP_METHOD_RK4;
	ck_assert_int_eq(ap_campaign_run(&c, &d, &model.v, &model.atm, &model.aero, 1, NULL, NULL, &diag), AP_OK);
	ck_assert_uint_eq(c.nconv, 4);
	ck_assert(c.conv[3].dt == 0.02 && isnan(c.conv[3].rtol));
	ap_campaign_free(&c);
}
END_TEST

static Suite *study_suite(void)
{
	Suite *s = suite_create("study");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits"), *paper = tcase_create("Paper");

	tcase_add_test(core, test_range_points);
	tcase_add_test(paper, test_sweep_pilot_steps);
	tcase_add_test(limits, test_range_errors);
	tcase_add_unchecked_fixture(paper, setup, teardown);
	tcase_set_timeout(paper, 300);
	tcase_add_test(paper, test_fig8_stage_sweeps);
	tcase_add_test(paper, test_fig5_grid);
	tcase_add_test(paper, test_threads_agree);
	tcase_add_test(core, test_campaign_lists);
	tcase_add_test(paper, test_campaign_convergence);
	tcase_add_test(paper, test_sweep_count_overflow);
	tcase_add_test(paper, test_sweep_stream_order);
	tcase_add_test(paper, test_sweep_many_threads);
	tcase_add_test(paper, test_study_cancel);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	suite_add_tcase(s, paper);
	return s;
}

int main(void)
{
	return tu_run(study_suite());
}
