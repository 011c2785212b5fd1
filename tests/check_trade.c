/* check_trade.c: trade factors: each against a central difference of two flights
 * perturbed by hand here (not through inputs.h), the paper's Fig. 8 finding (a kilogram
 * of stage 3 costs about 3.5 of stage 1), the physics' own identity (the last stage's
 * burnout mass rides to the apogee like the payload: equal factors), the step's
 * convergence, and the 3-DOF vehicle's perigee and launch altitude. */
#include <config.h>

#include <string.h>

#include "testutil.h"
#include "trade.h"

static void tight_opts(struct ap_flight_opts *o)
{
	ap_flight_opts_default(o);
	o->method = AP_METHOD_DOPRI5;
	o->rtol = 1e-12, o->atol = 1e-9;
}

static double fly(const struct tu_model *m, const struct ap_vehicle *v, const struct ap_flight_opts *o, int perigee)
{
	struct ap_flight_result r;
	struct ap_diag d = { "" };

	ck_assert_msg(ap_flight_run(v, &m->atm, &m->aero, o, &r, NULL, &d) == AP_OK, "%s", d.msg);
	return perigee ? r.orbit_final.perigee_alt_m : r.apogee;
}

/* Stage i's burnout mass + dm, its initial mass with it (the propellant unchanged). */
static void add_inert(struct ap_vehicle *v, size_t i, double dm)
{
	struct ap_stage *s = &v->stage[i];

	s->mf += dm;
	s->m0 = s->mf + s->motor.m_prop;
	s->mr = s->m0 / s->mf;
}

/* The central difference of the apogee over +-h of payload (which 0) or of stage i's inert mass. */
static double by_hand(const struct tu_model *m, const struct ap_flight_opts *o, int which, size_t i, double h,
                      int perigee)
{
	struct ap_vehicle a = m->v, b = m->v;

	if (which == 0)
		a.payload += h, b.payload -= h;
	else
		add_inert(&a, i, h), add_inert(&b, i, -h);
	return (fly(m, &a, o, perigee) - fly(m, &b, o, perigee)) / (2 * h);
}

START_TEST(test_factors_against_two_flights)
{
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_trade_opts t;
	struct ap_trade *res = malloc(sizeof *res);
	struct ap_diag d = { "" };
	size_t i;

	ck_assert(res != NULL);
	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	tight_opts(&o);
	ap_trade_opts_default(&t);
	ck_assert_msg(ap_trade_run(&m.v, &m.atm, &m.aero, &o, &t, res, &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(res->noutputs, 1);
	ck_assert_uint_eq(res->n, 1 + 4 * 3 + 1); /* payload, 4 per stage, cd_scale; no altitude (1-D) */
	/* the converged model's apogee (MODEL.md: 1,145.3205 km) */
	tu_assert_abs(res->nominal[0], 1145320.5, 1);
	/* a kilogram each way: the second-order difference error is far below 1e-4 */
	tu_assert_rel(ap_trade_get(res, "payload_kg", 0), by_hand(&m, &o, 0, 0, 1.0, 0), 1e-4);
	for (i = 0; i < 3; i++) {
		char name[32];

		snprintf(name, sizeof name, "stage%zu.inert_kg", i + 1);
		tu_assert_rel(ap_trade_get(res, name, 0), by_hand(&m, &o, 1, i, 0.5, 0), 1e-4);
	}
	/* every factor converged within the step's rule, its key in designer's units */
	for (i = 0; i < res->n; i++) {
		ck_assert_msg(res->f[i].converged, "%s: agreement %g", res->f[i].input.name, res->f[i].agreement);
		ck_assert(res->f[i].agreement <= 1e-4);
		ck_assert(res->f[i].h <= 1e-3 * fabs(res->f[i].nominal) * (1 + 1e-12));
		ck_assert(!res->f[i].one_sided);
	}
	ck_assert_str_eq(res->f[0].key, "payload_m_per_kg");
	ck_assert_str_eq(res->f[1].key, "stage1_inert_m_per_kg");
	ck_assert_str_eq(res->f[2].key, "stage1_propellant_m_per_kg");
	ck_assert_str_eq(res->f[3].key, "stage1_thrust_m_per_n");
	ck_assert_str_eq(res->f[4].key, "stage1_burn_time_m_per_s");
	ck_assert_str_eq(res->f[res->n - 1].key, "cd_scale_m_per_unit");
	/* signs a designer expects: mass and drag cost height, propellant and thrust buy it */
	ck_assert(ap_trade_get(res, "payload_kg", 0) < 0);
	ck_assert(ap_trade_get(res, "stage2.propellant_kg", 0) > 0);
	ck_assert(ap_trade_get(res, "stage1.thrust_n", 0) > 0);
	ck_assert(ap_trade_get(res, "cd_scale", 0) < 0);
	free(res);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_fig8_ratio)
{
	/* The paper's Fig. 8: stage 3's mass costs about 3.5 times stage 1's. Its own numbers
	 * (MODEL.md, each stage from half its maximum MR to its maximum): stage 1 loses 142 km
	 * (1,146 to 1,004) for mf 15,023.4 / (14.807/2 - 1) - 15,023.4 / 13.807 = 1,258 kg more,
	 * stage 3 56 km (1,145 to 1,089) for 770.65 / (8.0905/2 - 1) - 770.65 / 7.0905 = 144 kg:
	 * 113 and 388 m/kg, a ratio of 3.4 over those spans. The local derivative at the best
	 * vehicle must say the same to within the paper's 'about': 3 to 4, both negative. */
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_trade_opts t;
	struct ap_trade *res = malloc(sizeof *res);
	struct ap_diag d = { "" };
	double d1, d3;

	ck_assert(res != NULL);
	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	tight_opts(&o);
	ap_trade_opts_default(&t);
	ck_assert_msg(ap_trade_run(&m.v, &m.atm, &m.aero, &o, &t, res, &d) == AP_OK, "%s", d.msg);
	d1 = ap_trade_get(res, "stage1.inert_kg", 0);
	d3 = ap_trade_get(res, "stage3.inert_kg", 0);
	ck_assert_msg(d1 < 0 && d3 < 0, "%g %g", d1, d3);
	ck_assert_msg(d3 / d1 >= 3 && d3 / d1 <= 4, "stage 3 over stage 1: %g", d3 / d1);
	/* the last stage's burnout mass is carried to the apogee as the payload is: the same
	 * derivative (the flight cannot tell them apart) */
	tu_assert_rel(d3, ap_trade_get(res, "payload_kg", 0), 1e-4);
	/* stage 2 lies between */
	ck_assert(ap_trade_get(res, "stage2.inert_kg", 0) < d1 && ap_trade_get(res, "stage2.inert_kg", 0) > d3);
	free(res);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_three_dof)
{
	/* the air launch: apogee and perigee, and the launch altitude against two flights
	 * dropped 10 m higher and lower */
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_trade_opts t;
	struct ap_trade *res = malloc(sizeof *res);
	struct ap_diag d = { "" };
	struct ap_vehicle a, b;
	size_t k;

	ck_assert(res != NULL);
	tu_model_load(&m, "data/vehicles/pegasus-xl-air-launch.ini");
	tight_opts(&o);
	ap_trade_opts_default(&t);
	ck_assert_msg(ap_trade_run(&m.v, &m.atm, &m.aero, &o, &t, res, &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(res->noutputs, 2);
	ck_assert_int_eq(res->output[1], AP_OUT_PERIGEE);
	ck_assert_str_eq(res->f[res->n - 1].key, "altitude_m_per_m");
	for (k = 0; k < 2; k++) {
		double h = 10;

		a = m.v, b = m.v;
		a.launch.altitude_m += h, b.launch.altitude_m -= h;
		tu_assert_rel(ap_trade_get(res, "altitude_m", k), (fly(&m, &a, &o, (int)k) - fly(&m, &b, &o, (int)k)) / (2 * h),
		              2e-3);
		tu_assert_rel(ap_trade_get(res, "payload_kg", k), by_hand(&m, &o, 0, 0, 0.1, (int)k), 2e-3);
	}
	free(res);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_outputs_by_name)
{
	ck_assert_int_eq(ap_output_find("apogee_m"), AP_OUT_APOGEE);
	ck_assert_int_eq(ap_output_find("perigee_alt_m"), AP_OUT_PERIGEE);
	ck_assert_int_eq(ap_output_find("liftoff_mass_kg"), AP_OUT_LIFTOFF_MASS);
	ck_assert_int_eq(ap_output_find("apogee"), -1);
	ck_assert_str_eq(ap_output_name(AP_OUT_Q_MAX), "q_max_ascent_pa");
	ck_assert(strstr(ap_output_names, "accel_max_ascent_g0") != NULL);
}
END_TEST

static Suite *trade_suite(void)
{
	Suite *s = suite_create("trade");
	TCase *c = tcase_create("Core");
	TCase *l = tcase_create("Limits");

	tcase_set_timeout(c, 120);
	tcase_add_test(c, test_factors_against_two_flights);
	tcase_add_test(c, test_fig8_ratio);
	tcase_add_test(c, test_three_dof);
	tcase_add_test(l, test_outputs_by_name);
	suite_add_tcase(s, c);
	suite_add_tcase(s, l);
	return s;
}

int main(void)
{
	return tu_run(trade_suite());
}
