/* check_inputs.c: the named inputs studies perturb: each sets what its name says (by hand
 * from the motor catalog's numbers), the nominal value leaves the vehicle to the bit, and
 * bad names and values are refused with the valid ones named. */
#include <config.h>

#include <string.h>

#include "inputs.h"
#include "testutil.h"

static struct ap_input parse_ok(const char *name, const struct ap_vehicle *v)
{
	struct ap_input in;
	struct ap_diag d = { "" };

	ck_assert_msg(ap_input_parse(&in, name, v, &d) == AP_OK, "%s: %s", name, d.msg);
	return in;
}

START_TEST(test_nominal_is_the_vehicle)
{
	/* every input at its nominal value flies the paper's flight to the bit */
	static const char *names[] = { "payload_kg", "stage1.thrust_scale", "stage2.burn_time_scale",
		                       "stage3.propellant_scale", "stage1.inert_scale", "stage2.inert_kg",
		                       "stage3.thrust_n", "cd_scale", "density_scale" };
	struct tu_model m;
	struct ap_flight_opts o0;
	struct ap_flight_result r0;
	struct ap_diag d = { "" };
	size_t i;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o0);
	ck_assert(ap_flight_run(&m.v, &m.atm, &m.aero, &o0, &r0, NULL, &d) == AP_OK);
	for (i = 0; i < sizeof names / sizeof names[0]; i++) {
		struct ap_input in = parse_ok(names[i], &m.v);
		struct ap_vehicle v = m.v;
		struct ap_flight_opts o = o0;
		struct ap_flight_result r;

		ck_assert(ap_input_apply(&in, ap_input_nominal(&in, &m.v, &o), &v, &o, &d) == AP_OK);
		ck_assert(ap_flight_run(&v, &m.atm, &m.aero, &o, &r, NULL, &d) == AP_OK);
		ck_assert_msg(r.apogee == r0.apogee, "%s: %.17g against %.17g", names[i], r.apogee, r0.apogee);
	}
	tu_model_free(&m);
}
END_TEST

START_TEST(test_each_input_sets_its_quantity)
{
	struct tu_model m;
	struct ap_diag d = { "" };
	struct ap_flight_opts o;
	struct ap_vehicle v;
	struct ap_input in;
	double bt, imp, mp, mf;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	/* thrust x 1.01 at the same burn time: impulse x 1.01, flow and masses unchanged */
	v = m.v, in = parse_ok("stage1.thrust_scale", &v);
	ck_assert(ap_input_apply(&in, 1.01, &v, &o, &d) == AP_OK);
	tu_assert_rel(v.stage[0].motor.thrust, 1.01 * m.v.stage[0].motor.thrust, 1e-15);
	tu_assert_rel(ap_stage_total_impulse(&v.stage[0]), 1.01 * ap_stage_total_impulse(&m.v.stage[0]), 1e-14);
	tu_assert_rel(v.stage[0].mdot, m.v.stage[0].mdot, 1e-15);
	tu_assert_rel(v.stage[0].m0, m.v.stage[0].m0, 1e-15);
	/* burn time x 1.1 at the same impulse: thrust / 1.1, the later stages light 10 % of
	 * stage 1's burn later */
	v = m.v, in = parse_ok("stage1.burn_time_scale", &v);
	ck_assert(ap_input_apply(&in, 1.1, &v, &o, &d) == AP_OK);
	bt = m.v.stage[0].motor.burn_time, imp = m.v.stage[0].motor.thrust * bt;
	tu_assert_rel(v.stage[0].t_burnout, 1.1 * bt, 1e-15);
	tu_assert_rel(v.stage[0].motor.thrust * v.stage[0].motor.burn_time, imp, 1e-14);
	tu_assert_rel(ap_stage_total_impulse(&v.stage[0]), ap_stage_total_impulse(&m.v.stage[0]), 0);
	tu_assert_rel(v.stage[1].t_ignite, 1.1 * bt, 1e-15);
	/* propellant x 0.9 at the same Isp and burn time: 10 % less thrust, the same inert mass */
	v = m.v, in = parse_ok("stage2.propellant_scale", &v);
	ck_assert(ap_input_apply(&in, 0.9, &v, &o, &d) == AP_OK);
	mp = m.v.stage[1].motor.m_prop, mf = m.v.stage[1].mf;
	tu_assert_rel(v.stage[1].m0, mf + 0.9 * mp, 1e-15);
	tu_assert_rel(v.stage[1].mf, mf, 1e-15);
	tu_assert_rel(v.stage[1].motor.thrust, 0.9 * m.v.stage[1].motor.thrust, 1e-15);
	tu_assert_rel(ap_stage_isp(&v.stage[1]), ap_stage_isp(&m.v.stage[1]), 1e-14);
	/* inert mass set to 500 kg: the stage weighs its propellant plus 500 kg */
	v = m.v, in = parse_ok("stage3.inert_kg", &v);
	ck_assert(ap_input_apply(&in, 500, &v, &o, &d) == AP_OK);
	tu_assert_rel(v.stage[2].m0, 500 + m.v.stage[2].motor.m_prop, 1e-15);
	tu_assert_rel(v.stage[2].mr, (500 + m.v.stage[2].motor.m_prop) / 500, 1e-15);
	/* Cd and density multiply into the drag scale */
	in = parse_ok("cd_scale", &m.v);
	ck_assert(ap_input_apply(&in, 1.1, &v, &o, &d) == AP_OK);
	in = parse_ok("density_scale", &m.v);
	ck_assert(ap_input_apply(&in, 0.5, &v, &o, &d) == AP_OK);
	tu_assert_rel(o.drag_scale, 0.55, 1e-15);
	/* a launch key makes the flight 3-DOF */
	v = m.v, in = parse_ok("altitude_m", &v);
	ck_assert(ap_input_apply(&in, 11900, &v, &o, &d) == AP_OK);
	ck_assert(v.launch.set && v.launch.altitude_m == 11900);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_drag_scale_scales_drag)
{
	/* drag x 0 (almost) is the drag-free flight; x 2 loses more apogee than x 1 */
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_flight_result r1, r2, rn;
	struct ap_diag d = { "" };

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	o.method = AP_METHOD_DOPRI5;
	ck_assert(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r1, NULL, &d) == AP_OK);
	o.drag_scale = 2;
	ck_assert(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r2, NULL, &d) == AP_OK);
	o.drag_scale = 1, o.drag = 0;
	ck_assert(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &rn, NULL, &d) == AP_OK);
	/* the drag's loss roughly doubles (within 20 %: a flight with more drag flies slower) */
	ck_assert(r2.apogee < r1.apogee && r1.apogee < rn.apogee);
	ck_assert_msg(fabs((rn.apogee - r2.apogee) / (rn.apogee - r1.apogee) - 2) < 0.4, "%g",
	              (rn.apogee - r2.apogee) / (rn.apogee - r1.apogee));
	o.drag = 1, o.drag_scale = 0;
	ck_assert(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r1, NULL, &d) == AP_EINVAL);
	tu_model_free(&m);
}
END_TEST

/* Named alone, before a vehicle: the _scale inputs are the six the documentation lists
 * (cd_scale, density_scale, stageN.thrust_, burn_time_, propellant_, inert_scale); not
 * the payload, the stage's absolute values, the launch keys or an unknown name. */
START_TEST(test_scale_by_name)
{
	static const char *const yes[] = { "cd_scale", "density_scale", "stage1.thrust_scale",
		                           "stage2.burn_time_scale", "stage3.propellant_scale", "stage9.inert_scale" };
	static const char *const no[] = { "payload_kg", "stage1.thrust_n", "stage2.inert_kg", "latitude_deg",
		                          "stage1.foo_scale", "foo_scale", "stage.thrust_scale", "" };
	size_t i;

	for (i = 0; i < sizeof yes / sizeof yes[0]; i++)
		ck_assert_msg(ap_input_name_is_scale(yes[i]), "%s is a _scale", yes[i]);
	for (i = 0; i < sizeof no / sizeof no[0]; i++)
		ck_assert_msg(!ap_input_name_is_scale(no[i]), "'%s' is not a _scale", no[i]);
}
END_TEST

START_TEST(test_refusals)
{
	struct tu_model m;
	struct ap_input in;
	struct ap_vehicle v;
	struct ap_flight_opts o;
	struct ap_diag d = { "" };

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	ck_assert(ap_input_parse(&in, "thrust_scale", &m.v, &d) == AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "stageN.thrust_scale") != NULL, "%s", d.msg);
	ck_assert(ap_input_parse(&in, "stage4.thrust_scale", &m.v, &d) == AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "stages 1 to 3") != NULL, "%s", d.msg);
	ck_assert(ap_input_parse(&in, "stage1.thrust", &m.v, &d) == AP_EINVAL);
	v = m.v, in = parse_ok("stage1.inert_scale", &v);
	ck_assert(ap_input_apply(&in, -0.5, &v, &o, &d) == AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "above 0") != NULL, "%s", d.msg);
	in = parse_ok("latitude_deg", &v);
	ck_assert(ap_input_apply(&in, 95, &v, &o, &d) == AP_EINVAL);
	tu_model_free(&m);
}
END_TEST

static Suite *inputs_suite(void)
{
	Suite *s = suite_create("inputs");
	TCase *c = tcase_create("Core");

	tcase_set_timeout(c, 30);
	tcase_add_test(c, test_nominal_is_the_vehicle);
	tcase_add_test(c, test_each_input_sets_its_quantity);
	tcase_add_test(c, test_drag_scale_scales_drag);
	tcase_add_test(c, test_refusals);
	tcase_add_test(c, test_scale_by_name);
	suite_add_tcase(s, c);
	return s;
}

int main(void)
{
	return tu_run(inputs_suite());
}
