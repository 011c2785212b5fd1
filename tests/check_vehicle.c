/* check_vehicle.c: catalog units, the paper's mass model, vehicle definitions, motor
 * names and specific impulse (Isp = I / (mp g0), g0 = 9.80665 m/s^2 by definition).
 * Expected numbers are hand calculations from MODEL.md's formulas and catalog figures:
 * mp = propellant_lbm * 0.453592, MR_max = loaded / burnout,
 * m0 = MR/(MR - 1) mp, mf = mp/(MR - 1). The launch, planet, body and steering keys'
 * expected values are those written in the fixtures and in the files the tests write
 * (check_vehicle.tmp/ in the build tree). */
#include <config.h>

#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "vehicle.h"
#include "testutil.h"

static void load(struct ap_vehicle *v, const char *rel)
{
	struct ap_diag d = { "" };

	ck_assert_msg(ap_vehicle_load(v, tu_path(rel), tu_path("data/motors"), &d) == AP_OK, "%s", d.msg);
}

START_TEST(test_catalog_in_si)
{
	struct ap_vehicle v;

	load(&v, "data/vehicles/pegasus-xl.ini");
	ck_assert_uint_eq(v.nstages, 3);
	/* 140,802 lbf * 4.44822 N/lbf; 33,121 lbm * 0.453592 kg/lbm; 50 in * 0.0254 m/in */
	tu_assert_rel(v.stage[0].motor.thrust, 626318.27244, 1e-12);
	tu_assert_rel(v.stage[0].motor.m_prop, 15023.420632, 1e-12);
	tu_assert_rel(v.stage[0].motor.diameter, 1.27, 1e-12);
	tu_assert_rel(v.stage[0].motor.burn_time, 69.1, 1e-12);
	/* mass flow: 15023.420632 kg / 69.1 s */
	tu_assert_rel(v.stage[0].mdot, 217.415638668596, 1e-12);
	/* 9,737,000 lbf s in N s */
	tu_assert_rel(v.stage[0].motor.total_impulse, 9737000 * 4.44822, 1e-12);
	/* reference area: pi (1.27 m / 2)^2, the largest diameter */
	tu_assert_rel(v.ref_area, 1.2667686977437442, 1e-12);
	tu_assert_rel(v.payload, 3000, 0);
	ap_vehicle_free(&v);
}
END_TEST

START_TEST(test_mass_model_at_maxima)
{
	struct ap_vehicle v;

	load(&v, "data/vehicles/pegasus-xl.ini");
	/* MODEL.md: the maxima 14.8073, 11.5534, 8.0905 */
	tu_assert_abs(v.stage[0].mr_max, 14.8073, 5e-5);
	tu_assert_abs(v.stage[1].mr_max, 11.5534, 5e-5);
	tu_assert_abs(v.stage[2].mr_max, 8.0905, 5e-5);
	/* The default vehicle is at the maxima. */
	tu_assert_rel(v.stage[0].mr, 35656.0 / 2408.0, 1e-15);
	/* m0_1 = 14.80731/13.80731 * 15023.42 kg, mf_1 = 15023.42/13.80731 kg, by hand */
	tu_assert_rel(v.stage[0].m0, 16111.498016560154, 1e-12);
	tu_assert_rel(v.stage[0].mf, 1088.077384560154, 1e-12);
	tu_assert_rel(v.stage[1].m0, 4295.353497700092, 1e-12);
	tu_assert_rel(v.stage[1].mf, 371.782697700092, 1e-12);
	tu_assert_rel(v.stage[2].m0, 879.3403485362738, 1e-12);
	tu_assert_rel(v.stage[2].mf, 108.68754053627393, 1e-12);
	/* m0 - mf = mp for every stage */
	tu_assert_rel(v.stage[1].m0 - v.stage[1].mf, 8650 * 0.453592, 1e-12);
	/* overall MR 8.0954 (MODEL.md), lift-off mass 24,286.19 kg */
	tu_assert_abs(ap_vehicle_mr_overall(&v), 8.0954, 5e-5);
	tu_assert_rel(ap_vehicle_mass0(&v), 24286.191862796517, 1e-12);
	/* staging times: 69.1, 69.1 + 69.7, + 67.7 s */
	tu_assert_abs(v.stage[1].t_ignite, 69.1, 1e-12);
	tu_assert_abs(v.stage[2].t_burnout, 206.5, 1e-12);
	ap_vehicle_free(&v);
}
END_TEST

START_TEST(test_set_mr_half)
{
	struct ap_vehicle v;
	double mr[3];
	size_t i;

	load(&v, "data/vehicles/pegasus-xl.ini");
	for (i = 0; i < 3; i++)
		mr[i] = v.stage[i].mr_max / 2;
	ck_assert_int_eq(ap_vehicle_set_mr(&v, mr, 3, NULL), AP_OK);
	/* The paper's Fig. 5 lowest point: MR = 8.713 at the three halves */
	tu_assert_abs(ap_vehicle_mr_overall(&v), 8.713, 5e-4);
	/* The paper's halves 7.4037, 5.7757 (sic; 5.7767 by the formula) and 4.0453 */
	tu_assert_abs(v.stage[0].mr, 7.4037, 5e-5);
	tu_assert_abs(v.stage[2].mr, 4.0453, 5e-5);
	ap_vehicle_free(&v);
}
END_TEST

START_TEST(test_set_mr_errors)
{
	struct ap_vehicle v;
	struct ap_diag d;
	double too_high[] = { 15.4, 11, 8 }, too_low[] = { 14, 1.0, 8 }, rounded[] = { 14.8073, 11.5534, 8.0905 };
	double nan_mr[] = { NAN, 11, 8 };

	load(&v, "data/vehicles/pegasus-xl.ini");
	ck_assert_int_eq(ap_vehicle_set_mr(&v, too_high, 3, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "stage 1") && strstr(d.msg, "15.4") && strstr(d.msg, "14.8073"), "%s", d.msg);
	ck_assert_int_eq(ap_vehicle_set_mr(&v, too_low, 3, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "stage 2") && strstr(d.msg, "greater than 1"), "%s", d.msg);
	ck_assert_int_eq(ap_vehicle_set_mr(&v, nan_mr, 3, &d), AP_EINVAL);
	ck_assert_int_eq(ap_vehicle_set_mr(&v, rounded, 2, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "3 stages"), "%s", d.msg);
	/* unchanged after the errors */
	tu_assert_rel(v.stage[0].mr, 35656.0 / 2408.0, 1e-15);
	/* the 4-decimal maxima apogee prints are accepted and taken as the maxima */
	ck_assert_int_eq(ap_vehicle_set_mr(&v, rounded, 3, &d), AP_OK);
	ck_assert(v.stage[1].mr <= v.stage[1].mr_max);
	ck_assert_int_eq(ap_vehicle_set_payload(&v, 0, &d), AP_EINVAL);
	ck_assert_int_eq(ap_vehicle_set_payload(&v, -3, &d), AP_EINVAL);
	ck_assert_int_eq(ap_vehicle_set_payload(&v, INFINITY, &d), AP_EINVAL);
	tu_assert_rel(v.payload, 3000, 0);
	ap_vehicle_free(&v);
}
END_TEST

START_TEST(test_any_number_of_stages)
{
	struct ap_vehicle v;

	load(&v, "tests/fixtures/single-stage.ini");
	ck_assert_uint_eq(v.nstages, 1);
	ck_assert_str_eq(v.stage[0].motor.name, "Test Motor");
	tu_assert_rel(v.stage[0].mr, 5, 1e-15);        /* 100 / 20 */
	tu_assert_rel(v.stage[0].m0, 100, 1e-12);      /* 5/4 * 80 */
	tu_assert_rel(v.stage[0].mf, 20, 1e-12);       /* 80/4 */
	tu_assert_rel(ap_vehicle_mr_overall(&v), 6, 1e-12); /* (20 + 100) / 20 */

	ap_vehicle_free(&v);
	load(&v, "tests/fixtures/four-stage.ini");
	ck_assert_uint_eq(v.nstages, 4);
	tu_assert_rel(v.stage[1].mr, 10, 0);
	tu_assert_rel(v.stage[2].mr, 1966.0 / 243.0 / 2, 1e-15);
	tu_assert_rel(v.stage[3].mr, 1966.0 / 243.0, 1e-15);
	tu_assert_abs(v.stage[3].t_burnout, 69.1 + 69.7 + 67.7 + 67.7, 1e-9);
	ap_vehicle_free(&v);
}
END_TEST

START_TEST(test_set_mr_text)
{
	struct ap_vehicle v;
	struct ap_diag d;

	load(&v, "data/vehicles/pegasus-xl.ini");
	/* the catalog's loaded / burnout masses: 35656/2408, 9520/824, 1966/243 */
	ck_assert_int_eq(ap_vehicle_set_mr_text(&v, "max,max,half", &d), AP_OK);
	tu_assert_rel(v.stage[0].mr, 35656.0 / 2408.0, 1e-15);
	tu_assert_rel(v.stage[1].mr, 9520.0 / 824.0, 1e-15);
	tu_assert_rel(v.stage[2].mr, 1966.0 / 243.0 / 2, 1e-15);
	ck_assert_int_eq(ap_vehicle_set_mr_text(&v, " half , 10 ,8", &d), AP_OK);
	tu_assert_rel(v.stage[0].mr, 35656.0 / 2408.0 / 2, 1e-15);
	tu_assert_rel(v.stage[1].mr, 10, 0);
	ck_assert_int_eq(ap_vehicle_set_mr_text(&v, "max,maxi,8", &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "stage 2") && strstr(d.msg, "'maxi'"), "%s", d.msg);
	ck_assert_int_eq(ap_vehicle_set_mr_text(&v, "max,max", &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "2 mass fractions given"), "%s", d.msg);
	ck_assert_int_eq(ap_vehicle_set_mr_text(&v, "max,,8", &d), AP_EINVAL);
	ck_assert_int_eq(ap_vehicle_set_mr_text(&v, "15,max,max", &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "exceeds the motor's maximum 14.8073"), "%s", d.msg);
	/* unchanged after the errors */
	tu_assert_rel(v.stage[1].mr, 10, 0);
	ap_vehicle_free(&v);
}
END_TEST

START_TEST(test_specific_impulse)
{
	struct ap_vehicle v;

	load(&v, "data/vehicles/pegasus-xl.ini");
	/* Isp = I / (mp g0) = 9,737,000 lbf s x 4.44822 / (33,121 lbm x 0.453592 x 9.80665):
	 * 293.98 s, the catalog's lbf s / lbm figure 9,737,000 / 33,121 = 293.98 */
	tu_assert_rel(ap_motor_isp(&v.stage[0].motor), 9737000 * 4.44822 / (33121 * 0.453592 * 9.80665), 1e-12);
	tu_assert_abs(ap_motor_isp(&v.stage[0].motor), 9737000.0 / 33121.0, 0.01);
	tu_assert_abs(ap_motor_isp(&v.stage[1].motor), 2518000.0 / 8650.0, 0.01);
	tu_assert_abs(ap_motor_isp(&v.stage[2].motor), 491000.0 / 1699.0, 0.01);
	ck_assert_int_eq(v.stage[2].motor.impulse_derived, 0);
	/* a motor without a total impulse: 20,000 N x 10 s / (80 kg x 9.80665) */
	ap_vehicle_free(&v);
	load(&v, "tests/fixtures/single-stage.ini");
	tu_assert_rel(v.stage[0].motor.total_impulse, 200000, 1e-15);
	ck_assert_int_eq(v.stage[0].motor.impulse_derived, 1);
	tu_assert_rel(ap_motor_isp(&v.stage[0].motor), 200000 / (80 * 9.80665), 1e-12);
	ck_assert(v.stage[0].motor.length == 0);
	ap_vehicle_free(&v);
}
END_TEST

START_TEST(test_unit_case)
{
	struct ap_vehicle v;
	struct ap_motor m;
	struct ap_diag d;

	load(&v, "tests/fixtures/unit-case.ini");
	tu_assert_rel(v.payload, 100, 0);
	tu_assert_rel(v.stage[0].motor.thrust, 20000, 1e-15);
	tu_assert_rel(v.stage[0].motor.burn_time, 40, 0);
	tu_assert_rel(v.stage[0].motor.m_prop, 350, 0);
	tu_assert_rel(v.stage[0].motor.diameter, 0.6, 0);
	ap_motor_init(&m, "x");
	ck_assert_int_eq(ap_motor_set_key(&m, "propellant_LBM", "1", &d), AP_OK);
	tu_assert_rel(m.m_prop, 0.453592, 1e-15);
	ck_assert_int_eq(ap_motor_set_key(&m, "avg_thrust_kgf", "1", &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "unknown unit 'kgf' (expected avg_thrust_lbf, avg_thrust_n or avg_thrust_kn"), "%s",
	              d.msg);
	ck_assert_int_eq(ap_motor_set_key(&m, "length_ft", "1", &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "(expected length_in or length_m"), "%s", d.msg);
	ap_vehicle_free(&v);
}
END_TEST

START_TEST(test_motor_names)
{
	const char names[][64] = { "orion-38", "orion-50-xl", "orion-50s-xl" };
	char found[8][64];
	struct ap_motor m;
	struct ap_diag d;

	ck_assert_str_eq(ap_motor_nearest("orion-50", names, 3), "orion-50-xl");
	ck_assert_str_eq(ap_motor_nearest("Orion-38", names, 3), "orion-38");
	ck_assert_str_eq(ap_motor_nearest("orion50s", names, 3), "orion-50s-xl");
	ck_assert_ptr_null(ap_motor_nearest("xyz", names, 3));
	ck_assert_ptr_null(ap_motor_nearest("orion-50", names, 0));
	ck_assert_uint_eq(ap_motor_catalog_names(tu_path("data/motors"), found, 8), 3);
	ck_assert_str_eq(found[0], "orion-38");
	ck_assert_str_eq(found[2], "orion-50s-xl");
	ck_assert_int_eq(ap_motor_catalog_load(&m, tu_path("data/motors"), "orion-50", NULL, 0, &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, "orion-50.ini does not exist; did you mean 'orion-50-xl'?") &&
	              strstr(d.msg, "known motors: orion-38, orion-50-xl, orion-50s-xl"), "%s", d.msg);
	ck_assert_int_eq(ap_motor_catalog_load(&m, tu_path("data/motors"), "orion-38", NULL, 0, &d), AP_OK);
	ck_assert_str_eq(m.name, "Orion 38");
	ap_motor_free(&m);
}
END_TEST

static void expect_error(const char *rel, const char *n1, const char *n2)
{
	struct ap_vehicle v;
	struct ap_diag d;

	ck_assert_int_eq(ap_vehicle_load(&v, tu_path(rel), tu_path("data/motors"), &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, n1) && strstr(d.msg, n2), "message '%s' lacks '%s' / '%s'", d.msg, n1, n2);
}

START_TEST(test_file_errors)
{
	expect_error("tests/fixtures/bad-key.ini", "bad-key.ini:5:", "unknown key 'paylod_lbm'");
	expect_error("tests/fixtures/missing-motor.ini", "missing-motor.ini:10:", "orion-99.ini");
	expect_error("tests/fixtures/misspelt-motor.ini", "misspelt-motor.ini:10: stage 2: no motor 'orion-50'",
	             "did you mean 'orion-50-xl'?");
	expect_error("tests/fixtures/bad-unit.ini", "bad-unit.ini:12:", "unknown unit 'kgf'");
	expect_error("tests/fixtures/mr-too-high.ini", "mr-too-high.ini:8:", "exceeds the motor's maximum 8.0905");
	expect_error("tests/fixtures/stage-gap.ini", "stage-gap.ini", "[stage 2] is missing");
	expect_error("tests/fixtures/nothing-here.ini", "nothing-here.ini", "cannot open");
	/* a CSV is not an INI file: inih reports the first malformed line */
	expect_error("data/aero/v2.csv", "v2.csv:6:", "malformed line");
}
END_TEST

/* A motor with every required key, in kg, from 'loaded', 'prop' and 'burnout'. */
static enum ap_status motor_with(struct ap_motor *m, const char *loaded, const char *prop, const char *burnout,
                                 struct ap_diag *d)
{
	ap_motor_init(m, "test");
	ck_assert_int_eq(ap_motor_set_key(m, "burn_time_s", "10", d), AP_OK);
	ck_assert_int_eq(ap_motor_set_key(m, "avg_thrust_n", "1000", d), AP_OK);
	ck_assert_int_eq(ap_motor_set_key(m, "diameter_m", "1", d), AP_OK);
	ck_assert_int_eq(ap_motor_set_key(m, "loaded_kg", loaded, d), AP_OK);
	ck_assert_int_eq(ap_motor_set_key(m, "propellant_kg", prop, d), AP_OK);
	ck_assert_int_eq(ap_motor_set_key(m, "burnout_kg", burnout, d), AP_OK);
	return ap_motor_check(m, d);
}

START_TEST(test_motor_mass_sum)
{
	struct ap_motor m;
	struct ap_diag d;

	/* 80 + 30 = 110 kg > 100 kg */
	ck_assert_int_eq(motor_with(&m, "100", "80", "30", &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "motor 'test': propellant 80 kg plus burnout mass 30 kg is 110 kg, more than the "
	                     "loaded mass 100 kg"), "%s", d.msg);
	/* the allowance is 0.1 % of the loaded mass (100.1 kg): 100.09 kg passes, 100.2 kg does not */
	ck_assert_int_eq(motor_with(&m, "100", "80", "20.09", &d), AP_OK);
	ck_assert_int_eq(motor_with(&m, "100", "80", "20.2", &d), AP_EINVAL);
	ck_assert_int_eq(motor_with(&m, "100", "80", "20", &d), AP_OK);
}
END_TEST

START_TEST(test_motor_quantity_twice_names_lines)
{
	struct ap_motor m;
	struct ap_diag d;

	ap_motor_init(&m, "x");
	ck_assert_int_eq(ap_motor_set_key_at(&m, "avg_thrust_lbf", "1", 7, &d), AP_OK);
	ck_assert_int_eq(ap_motor_set_key_at(&m, "avg_thrust_n", "1", 9, &d), AP_EINVAL);
	ck_assert_str_eq(d.msg, "motor quantity 'avg_thrust' given twice, as 'avg_thrust_n' (first at line 7)");
	ck_assert_int_eq(ap_motor_set_key_at(&m, "name", "a", 3, &d), AP_OK);
	ck_assert_int_eq(ap_motor_set_key_at(&m, "name", "b", 4, &d), AP_EINVAL);
	ck_assert_str_eq(d.msg, "key 'name' given twice (first at line 3)");
}
END_TEST

START_TEST(test_repeats_and_text_errors)
{
	expect_error("tests/fixtures/dup-key.ini", "dup-key.ini:6:", "key 'payload_kg' given twice in [vehicle] (first at line 4)");
	expect_error("tests/fixtures/dup-section.ini", "dup-section.ini:9:", "section [stage 1] given twice (first at line 6)");
	expect_error("tests/fixtures/dup-units.ini", "dup-units.ini:5:", "the payload is given twice, as 'payload_lbm' (first at line 4)");
	expect_error("tests/fixtures/dup-motor-key.ini", "dup-motor-key.ini:14:", "key 'burn_time_S' given twice in [motor m]");
	expect_error("tests/fixtures/indented.ini", "indented.ini:5:", "indented line");
	expect_error("tests/fixtures/long-line.ini", "long-line.ini:3:", "line of 300 bytes is longer than the 198");
	expect_error("tests/fixtures/bad-utf8.ini", "bad-utf8.ini:3:", "invalid UTF-8: byte 0xe9 in column 11");
	expect_error("tests/fixtures/heavy-motor.ini", "heavy-motor.ini:6:", "propellant 80 kg plus burnout mass 30 kg is 110 kg");
	expect_error("tests/fixtures/atmos-escape.ini", "atmos-escape.ini:4:", "leaves the vehicle file's folder");
	expect_error("tests/fixtures/atmos-absolute.ini", "atmos-absolute.ini:4:", "is an absolute path");
	expect_error("tests/fixtures/aero-escape.ini", "aero-escape.ini:4:", "leaves the vehicle file's folder");
	expect_error("tests/fixtures", "fixtures:", "not a regular file (a folder)");
}
END_TEST

START_TEST(test_names_cut_at_characters)
{
	struct ap_vehicle v;

	/* 126 letters and two 3-byte arrows: the first arrow would end at byte 129 > 127 */
	load(&v, "tests/fixtures/long-name.ini");
	ck_assert_uint_eq(strlen(v.name), 126);
	ck_assert(v.name[125] == 'n');
	ap_vehicle_free(&v);
	load(&v, "tests/fixtures/rounded-motor.ini"); /* 80 + 20.05 kg within 0.1 % of 100 kg */
	tu_assert_rel(v.stage[0].motor.m_burnout, 20.05, 0);
	ap_vehicle_free(&v);
}
END_TEST

START_TEST(test_table_paths)
{
	struct ap_vehicle v;
	struct ap_diag d;
	char path[256];

	load(&v, "tests/fixtures/local-tables.ini");
	ck_assert_str_eq(v.atmosphere, "./const-atmos.csv");
	ck_assert_int_eq(ap_vehicle_table_path(path, sizeof path, "dir/v.ini", "DATA", "atmosphere", v.atmosphere, &d),
	                 AP_OK);
	ck_assert_str_eq(path, "dir/./const-atmos.csv");
	ck_assert_int_eq(ap_vehicle_table_path(path, sizeof path, "v.ini", "DATA", "atmosphere", "t/x.csv", &d), AP_OK);
	ck_assert_str_eq(path, "t/x.csv");
	ck_assert_int_eq(ap_vehicle_table_path(path, sizeof path, "dir/v.ini", "DATA", "aero", "v2", &d), AP_OK);
	ck_assert_str_eq(path, "DATA/aero/v2.csv");
	ck_assert_int_eq(ap_vehicle_table_path(path, 8, "dir/v.ini", "DATA", "aero", "v2", &d), AP_EDATA);
	ap_vehicle_free(&v);
}
END_TEST

/* Thrust curves and nozzle exits (tests/fixtures/thrust/): ramp.eng rises linearly from
 * 0 to 40000 N over 10 s, so its impulse is 40000 x 10 / 2 = 200000 N s by hand; with
 * 80 kg of propellant its Isp is 200000 / (80 x 9.80665) = 254.93 s. */
START_TEST(test_thrust_curve_keys)
{
	struct ap_vehicle v;
	struct ap_motor m;
	struct ap_diag d;
	const struct ap_stage *s;

	load(&v, "tests/fixtures/thrust/ramp-vehicle.ini");
	s = &v.stage[0];
	ck_assert_ptr_nonnull(s->motor.curve);
	ck_assert_int_eq(s->motor.curve->constant, 0);
	tu_assert_rel(s->motor.curve->total_impulse, 200000, 1e-15);
	tu_assert_abs(s->t_ignite, 0, 0);
	tu_assert_rel(s->t_burnout, 10, 1e-15);
	tu_assert_rel(s->motor.exit_area, 0.01, 1e-15);
	tu_assert_rel(ap_stage_total_impulse(s), 200000, 1e-15);
	tu_assert_rel(ap_stage_isp(s), 200000 / (80 * 9.80665), 1e-15);
	ap_vehicle_free(&v);
	ck_assert_ptr_null(v.stage[0].motor.curve);
	ap_vehicle_free(&v); /* twice is fine */

	/* a motor file: a bare curve name is in its own folder; burn time and average
	 * thrust come from the curve; a 0.2 m exit diameter is pi 0.1^2 m^2 */
	ck_assert_msg(ap_motor_load(&m, tu_path("tests/fixtures/thrust/ramp-motor.ini"), &d) == AP_OK, "%s", d.msg);
	ck_assert_ptr_nonnull(m.curve);
	tu_assert_rel(m.burn_time, 10, 1e-15);
	tu_assert_rel(m.thrust, 20000, 1e-15);
	tu_assert_rel(m.total_impulse, 200000, 1e-15);
	ck_assert_int_eq(m.impulse_derived, 1);
	tu_assert_rel(m.exit_area, M_PI * 0.01, 1e-15);
	ap_motor_free(&m);
	ck_assert_ptr_null(m.curve);

	/* the stage's curve overrides its motor's constant one */
	load(&v, "tests/fixtures/thrust/stage-override.ini");
	ck_assert_int_eq(v.stage[0].motor.curve->constant, 0);
	tu_assert_rel(v.stage[0].motor.curve->peak, 40000, 1e-15);
	ap_vehicle_free(&v);
}
END_TEST

START_TEST(test_thrust_curve_errors)
{
	struct ap_motor m;
	struct ap_diag d;
	char path[64];

	/* 210000 N s stated against the curve's 200000: 5 % apart */
	expect_error("tests/fixtures/thrust/impulse-off.ini", "impulse-off.ini:12:", "200000 N s");
	expect_error("tests/fixtures/thrust/impulse-off.ini", "210000 N s", "(its file's line 11)");
	/* 12 s stated against the curve's 10 s (9.5 s at 5 % of its peak); 25000 N against
	 * 20000 N (21052.6 N over 9.5 s) */
	expect_error("tests/fixtures/thrust/burn-off.ini", "burns 10 s (9.5 s at 5 % of its peak)", "12 s");
	expect_error("tests/fixtures/thrust/thrust-off.ini", "averages 20000 N", "25000 N");
	expect_error("tests/fixtures/thrust/both-exit.ini", "both-exit.ini:", "not both");
	expect_error("tests/fixtures/thrust/curve-escape.ini", "curve-escape.ini:8:", "'..' is not allowed");
	ck_assert_int_eq(ap_motor_curve_path(path, sizeof path, "v.ini", "M", "/etc/x.eng", &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, "absolute path"), "%s", d.msg);
	ck_assert_int_eq(ap_motor_curve_path(path, sizeof path, "v.ini", "M", ".hidden.eng", &d), AP_EDATA);
	ck_assert_int_eq(ap_motor_curve_path(path, sizeof path, "dir/v.ini", "M", "x.eng:NAME", &d), AP_OK);
	ck_assert_str_eq(path, "M/x.eng:NAME");
	ck_assert_int_eq(ap_motor_curve_path(path, sizeof path, "dir/v.ini", "M", "./c/x.eng", &d), AP_OK);
	ck_assert_str_eq(path, "dir/./c/x.eng");
	ck_assert_int_eq(ap_motor_curve_path(path, 8, "dir/v.ini", "M", "./c/x.eng", &d), AP_EDATA);

	/* the exit keys: one of them, finite and positive */
	ap_motor_init(&m, "t");
	ck_assert_int_eq(ap_motor_set_key(&m, "nozzle_exit_diameter_m", "0.5", &d), AP_OK);
	tu_assert_rel(m.exit_area, M_PI * 0.0625, 1e-15);
	ck_assert_int_eq(ap_motor_set_key(&m, "exit_area_m2", "0.1", &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "exit_area_m2 or nozzle_exit_diameter_m, not both"), "%s", d.msg);
	ap_motor_init(&m, "t");
	ck_assert_int_eq(ap_motor_set_key(&m, "exit_area_m2", "0", &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "not a positive number"), "%s", d.msg);
	ck_assert_int_eq(ap_motor_set_key(&m, "exit_area_m2", "-1", &d), AP_EINVAL);
	ck_assert_int_eq(ap_motor_set_key(&m, "exit_area_m2", "inf", &d), AP_EINVAL);
	ck_assert_int_eq(ap_motor_set_key(&m, "nozzle_exit_diameter_m", "wide", &d), AP_EINVAL);
	ck_assert_double_eq(m.exit_area, 0);
	/* other units are refused with the two SI keys named; the suffix in any case is fine */
	ck_assert_int_eq(ap_motor_set_key(&m, "nozzle_exit_diameter_in", "40", &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "SI units only") && strstr(d.msg, "nozzle_exit_diameter_m (m)"), "%s", d.msg);
	ck_assert_int_eq(ap_motor_set_key(&m, "exit_area_ft2", "1", &d), AP_EINVAL);
	ck_assert_int_eq(ap_motor_set_key(&m, "exit_area_M2", "0.25", &d), AP_OK);
	tu_assert_rel(m.exit_area, 0.25, 1e-15);
	ap_motor_init(&m, "m");
	/* a curve is a file's business, not a key of an in-memory motor */
	ck_assert_int_eq(ap_motor_set_key(&m, "thrust_curve", "x.eng", &d), AP_EINVAL);
}
END_TEST

/* --- issue 11's input side: [launch], [planet], [body], steering, wind ---------------- */

/* The scratch folder in the build tree, tests/check_vehicle.tmp/ (make clean removes it;
 * "check_vehicle.tmp" in the working directory when run by hand without top_builddir). */
static const char *tmp_dir(void)
{
	static char dir[4096];
	const char *b = getenv("top_builddir");

	if (!dir[0])
		snprintf(dir, sizeof dir, "%s%s", b && b[0] ? b : "", b && b[0] ? "/tests/check_vehicle.tmp"
		                                                                   : "check_vehicle.tmp");
	mkdir(dir, 0777);
	return dir;
}

/* Write 'text' to 'name' in tmp_dir() (tests write only in the build tree); returns its
 * path (one of four static buffers). */
static const char *tmp_file(const char *name, const char *text)
{
	static char buf[4][4200];
	static int k;
	FILE *f;

	k = (k + 1) % 4;
	snprintf(buf[k], sizeof buf[k], "%s/%s", tmp_dir(), name);
	f = fopen(buf[k], "w");
	ck_assert_ptr_nonnull(f);
	fputs(text, f);
	ck_assert_int_eq(fclose(f), 0);
	return buf[k];
}

/* A one-stage vehicle (catalog motor) with 'extra' from line 5 on. */
static const char *tmp_vehicle(const char *extra)
{
	char text[2048];

	snprintf(text, sizeof text, "[vehicle]\npayload_kg = 3000\n[stage 1]\nmotor = orion-38\n%s", extra);
	return tmp_file("v.ini", text);
}

/* Loading 'path' fails with AP_EDATA and a message holding 'n1' and 'n2'. */
static void expect_error_path(const char *path, const char *n1, const char *n2)
{
	struct ap_vehicle v;
	struct ap_diag d = { "" };

	ck_assert_int_eq(ap_vehicle_load(&v, path, tu_path("data/motors"), &d), AP_EDATA);
	ck_assert_msg(strstr(d.msg, n1) && strstr(d.msg, n2), "message '%s' lacks '%s' / '%s'", d.msg, n1, n2);
}

static void load_path(struct ap_vehicle *v, const char *path)
{
	struct ap_diag d = { "" };

	ck_assert_msg(ap_vehicle_load(v, path, tu_path("data/motors"), &d) == AP_OK, "%s", d.msg);
}

/* tests/fixtures/launch-pegasus.ini: the values as written in it. */
START_TEST(test_launch_keys)
{
	struct ap_vehicle v;
	const struct ap_table *p;

	load(&v, "tests/fixtures/launch-pegasus.ini");
	ck_assert_int_eq(v.launch.set, 1);
	ck_assert_double_eq(v.launch.latitude_deg, 28.5);
	ck_assert_double_eq(v.launch.longitude_deg, -80.5); /* 279.5 east - 360 */
	ck_assert_double_eq(v.launch.altitude_m, 11900);
	ck_assert_double_eq(v.launch.mach, 0.82);
	ck_assert_double_eq(v.launch.speed_mps, 0);         /* given as a Mach number */
	ck_assert_double_eq(v.launch.flight_path_angle_deg, 0.5);
	ck_assert_double_eq(v.launch.heading_deg, 95);
	ck_assert_double_eq(v.launch.ignition_delay_s, 5);
	ck_assert_int_eq(v.planet.set, 1);
	ck_assert_double_eq(v.planet.radius_m, 6378137);
	ck_assert_double_eq(v.planet.mu_m3_s2, 3.986004418e14);
	ck_assert_double_eq(v.planet.rotation_rad_s, 7.292115e-5);
	ck_assert_double_eq(v.planet.j2, 1.08263e-3);
	ck_assert_str_eq(v.wind, "./wind-shear.csv");
	ck_assert_int_eq(v.body, 0);
	ck_assert(isnan(v.body_cd));
	ck_assert_uint_eq(v.nstages, 3);
	/* stage 1: a gravity turn 10 s after the launch, kicked 2.5 degrees */
	ck_assert_int_eq(v.stage[0].steer.kind, AP_STEER_GRAVITY_TURN);
	ck_assert_double_eq(v.stage[0].steer.turn_start_s, 10);
	ck_assert(isnan(v.stage[0].steer.turn_start_altitude_m));
	ck_assert_double_eq(v.stage[0].steer.pitch_kick_deg, 2.5);
	ck_assert_ptr_null(v.stage[0].steer.pitch);
	/* stage 2: the pitch program of tests/fixtures/pitch-program.csv */
	ck_assert_int_eq(v.stage[1].steer.kind, AP_STEER_PITCH_PROGRAM);
	p = v.stage[1].steer.pitch;
	ck_assert_ptr_nonnull(p);
	ck_assert_uint_eq(p->n, 4);
	ck_assert_double_eq(p->x[1], 80);
	ck_assert_double_eq(p->y[0][1], 60);
	ck_assert_double_eq(p->x[3], 210);
	ck_assert_double_eq(p->y[0][3], 5);
	/* halfway from (80 s, 60 deg) to (140 s, 30 deg): 45 deg */
	ck_assert_double_eq_tol(ap_table_eval(p, 0, 110, NULL), 45, 1e-12);
	/* stage 3: fixed at 3 degrees, the azimuth the launch heading's */
	ck_assert_int_eq(v.stage[2].steer.kind, AP_STEER_FIXED);
	ck_assert_double_eq(v.stage[2].steer.elevation_deg, 3);
	ck_assert(isnan(v.stage[2].steer.azimuth_deg));
	ck_assert_int_eq(ap_vehicle_is_3dof(&v), 1);
	/* the stages' masses are the paper's model, unchanged: 3000 kg -> 443 kg payload */
	tu_assert_rel(v.stage[0].m0, 16111.498016560154, 1e-12);
	ap_vehicle_free(&v);
	ck_assert_ptr_null(v.stage[1].steer.pitch);
	ap_vehicle_free(&v); /* twice is fine */
}
END_TEST

/* Without the new sections: the paper's flight (MODEL.md's constants). */
START_TEST(test_launch_defaults)
{
	struct ap_vehicle v;
	size_t i;

	load(&v, "data/vehicles/pegasus-xl.ini");
	ck_assert_int_eq(v.launch.set, 0);
	ck_assert_double_eq(v.launch.latitude_deg, 0);
	ck_assert_double_eq(v.launch.longitude_deg, 0);
	ck_assert_double_eq(v.launch.altitude_m, 0);
	ck_assert_double_eq(v.launch.speed_mps, 0);
	ck_assert(isnan(v.launch.mach));
	ck_assert_double_eq(v.launch.flight_path_angle_deg, 90);
	ck_assert_double_eq(v.launch.heading_deg, 0);
	ck_assert_double_eq(v.launch.ignition_delay_s, 0);
	ck_assert_int_eq(v.planet.set, 0);
	ck_assert_double_eq(v.planet.radius_m, 6371000);
	/* 9.820 m/s^2 x (6371000 m)^2 = 9.82 x 4.0589641e13 = 3.9859027462e14 m^3/s^2 */
	tu_assert_rel(v.planet.mu_m3_s2, 3.9859027462e14, 1e-15);
	ck_assert_double_eq(v.planet.rotation_rad_s, 0);
	ck_assert_double_eq(v.planet.j2, 0);
	ck_assert_str_eq(v.wind, "");
	ck_assert_int_eq(v.body, 0);
	ck_assert(isnan(v.body_cd));
	for (i = 0; i < v.nstages; i++) {
		ck_assert_int_eq(v.stage[i].steer.kind, AP_STEER_VERTICAL);
		ck_assert_double_eq(v.stage[i].steer.elevation_deg, 90);
		ck_assert(isnan(v.stage[i].steer.azimuth_deg));
		ck_assert(isnan(v.stage[i].steer.turn_start_s));
		ck_assert(isnan(v.stage[i].steer.turn_start_altitude_m));
		ck_assert_double_eq(v.stage[i].steer.pitch_kick_deg, 0);
		ck_assert_ptr_null(v.stage[i].steer.pitch);
	}
	ck_assert_int_eq(ap_vehicle_is_3dof(&v), 0);
	ap_vehicle_free(&v);
}
END_TEST

START_TEST(test_launch_speed_and_longitude)
{
	struct ap_vehicle v;
	struct ap_launch l;
	struct ap_diag d;
	static const double lon[][2] = { { 360, 0 }, { 180, 180 }, { -180, 180 }, { 180.5, -179.5 }, { -179.5, -179.5 },
		                         { 279.5, -80.5 }, { 0, 0 }, { -90, -90 } };
	size_t i;

	for (i = 0; i < sizeof lon / sizeof lon[0]; i++) {
		char text[32];

		ap_launch_default(&l);
		snprintf(text, sizeof text, "%g", lon[i][0]);
		ck_assert_int_eq(ap_launch_set_key(&l, "longitude_deg", text, &d), AP_OK);
		ck_assert_msg(l.longitude_deg == lon[i][1], "longitude %s stored as %g, expected %g", text, l.longitude_deg,
		              lon[i][1]);
		ck_assert_int_eq(l.set, 0); /* the caller sets it */
	}
	/* a speed in m/s leaves the Mach number unset; the ends of the ranges are in them */
	load_path(&v, tmp_vehicle("[launch]\nspeed_mps = 240\nlatitude_deg = -90\nheading_deg = 360\n"
	                          "flight_path_angle_deg = -90\n"));
	ck_assert_int_eq(v.launch.set, 1);
	ck_assert_double_eq(v.launch.speed_mps, 240);
	ck_assert(isnan(v.launch.mach));
	ck_assert_double_eq(v.launch.latitude_deg, -90);
	ck_assert_double_eq(v.launch.heading_deg, 360);
	ck_assert_double_eq(v.launch.flight_path_angle_deg, -90);
	ck_assert_double_eq(v.launch.altitude_m, 0); /* the keys not given keep their defaults */
	ap_vehicle_free(&v);
}
END_TEST

/* Each launch key out of its range: "file:line: key value is outside ..." (line 6). */
START_TEST(test_launch_range_errors)
{
	static const char *const cases[][2] = {
		{ "latitude_deg = 95", "latitude_deg 95 is outside -90..90" },
		{ "latitude_deg = -90.5", "latitude_deg -90.5 is outside -90..90" },
		{ "longitude_deg = 360.5", "longitude_deg 360.5 is outside -180..360" },
		{ "longitude_deg = -181", "longitude_deg -181 is outside -180..360" },
		{ "altitude_m = -1", "altitude_m -1 is outside 0..1e+09" },
		{ "altitude_m = 2e9", "altitude_m 2e9 is outside 0..1e+09" },
		{ "speed_mps = -3", "speed_mps -3 is outside 0..100000" },
		{ "speed_mps = 1e300", "speed_mps 1e300 is outside 0..100000" },
		{ "mach = -0.1", "mach -0.1 is outside 0..300" },
		{ "flight_path_angle_deg = 90.1", "flight_path_angle_deg 90.1 is outside -90..90" },
		{ "heading_deg = 361", "heading_deg 361 is outside 0..360" },
		{ "heading_deg = -1", "heading_deg -1 is outside 0..360" },
		{ "ignition_delay_s = -5", "ignition_delay_s -5 is outside 0..3.2e+07" },
		{ "latitude_deg = north", "latitude_deg: 'north' is not a finite number" },
		{ "altitude_m = nan", "altitude_m: 'nan' is not a finite number" },
		{ "speed_mps = inf", "speed_mps: 'inf' is not a finite number" },
	};
	char extra[128];
	size_t i;

	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		snprintf(extra, sizeof extra, "[launch]\n%s\n", cases[i][0]);
		expect_error_path(tmp_vehicle(extra), "v.ini:6: ", cases[i][1]);
	}
	expect_error_path(tmp_vehicle("[launch]\nspeed_mps = 200\nmach = 0.8\n"), "v.ini:7: ",
	                  "mach and speed_mps (line 6) both give the launch speed");
	expect_error_path(tmp_vehicle("[launch]\nlattitude_deg = 28\n"), "v.ini:6: unknown key 'lattitude_deg' in "
	                  "[launch] (expected latitude_deg, longitude_deg, altitude_m, speed_mps or mach, "
	                  "flight_path_angle_deg, heading_deg or ignition_delay_s)", "");
	expect_error_path(tmp_vehicle("[launch]\nlatitude_deg = 5\n[lunch]\nx = 1\n"), "v.ini:8: unknown section [lunch]",
	                  "[launch], [planet] or [body]");
}
END_TEST

START_TEST(test_planet_keys)
{
	struct ap_vehicle v;

	/* one key sets the section; the others keep the paper's values */
	load_path(&v, tmp_vehicle("[planet]\nrotation_rad_s = -2.99e-7\n"));
	ck_assert_int_eq(v.planet.set, 1);
	ck_assert_double_eq(v.planet.rotation_rad_s, -2.99e-7); /* retrograde, like Venus */
	ck_assert_double_eq(v.planet.radius_m, 6371000);
	ck_assert_int_eq(v.launch.set, 0);
	ck_assert_int_eq(ap_vehicle_is_3dof(&v), 1);
	ap_vehicle_free(&v);
	expect_error_path(tmp_vehicle("[planet]\nradius_m = 0\n"), "v.ini:6: ", "radius_m 0 is not positive");
	expect_error_path(tmp_vehicle("[planet]\nmu_m3_s2 = -4e14\n"), "v.ini:6: ", "mu_m3_s2 -4e14 is not positive");
	expect_error_path(tmp_vehicle("[planet]\nj2 = 1.5\n"), "v.ini:6: ", "j2 1.5 is outside 0..1");
	expect_error_path(tmp_vehicle("[planet]\nj2 = -1e-3\n"), "v.ini:6: ", "j2 -1e-3 is outside 0..1");
	expect_error_path(tmp_vehicle("[planet]\nrotation_rad_s = fast\n"), "v.ini:6: ",
	                  "rotation_rad_s: 'fast' is not a finite number");
	expect_error_path(tmp_vehicle("[planet]\ngm = 4e14\n"), "v.ini:6: unknown key 'gm' in [planet] (expected "
	                  "radius_m, mu_m3_s2, rotation_rad_s or j2)", "");
}
END_TEST

START_TEST(test_body)
{
	struct ap_vehicle v;
	struct ap_aero a;
	struct ap_diag d;
	static const double mach[] = { 0, 0.3, 1, 3.7, 25, 999999.5, 1e6, 2e6, 1e300 };
	size_t i, hint = 0;

	/* tests/fixtures/body-cd.ini: 100 kg, 0.05 m^2, Cd 0.3, from 10 km */
	load(&v, "tests/fixtures/body-cd.ini");
	ck_assert_int_eq(v.body, 1);
	ck_assert_uint_eq(v.nstages, 0);
	ck_assert_double_eq(v.payload, 100);
	ck_assert_double_eq(v.ref_area, 0.05);
	ck_assert_double_eq(v.body_cd, 0.3);
	ck_assert_str_eq(v.aero, "constant Cd 0.3");
	ck_assert_str_eq(v.name, "drop body");
	ck_assert_double_eq(ap_vehicle_mass0(&v), 100);
	ck_assert_int_eq(v.launch.set, 1);
	ck_assert_double_eq(v.launch.altitude_m, 10000);
	ap_vehicle_free(&v);
	/* tests/fixtures/body-aero.ini: 2500 kg, 1.25 m^2, the v2 table */
	load(&v, "tests/fixtures/body-aero.ini");
	ck_assert_int_eq(v.body, 1);
	ck_assert_uint_eq(v.nstages, 0);
	ck_assert_double_eq(v.payload, 2500);
	ck_assert_double_eq(v.ref_area, 1.25);
	ck_assert(isnan(v.body_cd));
	ck_assert_str_eq(v.aero, "v2");
	ck_assert_int_eq(v.launch.set, 0);
	ck_assert_int_eq(ap_vehicle_is_3dof(&v), 0);
	ap_vehicle_free(&v);

	/* the constant drag table gives exactly Cd at any Mach number, hunted or not */
	ck_assert_int_eq(ap_aero_constant(&a, 0.3, &d), AP_OK);
	ck_assert_uint_eq(a.cd.n, 2);
	ck_assert_double_eq(a.cd.x[0], 0); /* a table starts at Mach 0, as ap_aero_load requires */
	ck_assert_str_eq(a.path, "constant Cd 0.3");
	for (i = 0; i < sizeof mach / sizeof mach[0]; i++) {
		ck_assert_msg(ap_table_eval(&a.cd, 0, mach[i], NULL) == 0.3, "Cd at Mach %g", mach[i]);
		ck_assert_msg(ap_table_eval(&a.cd, 0, mach[i], &hint) == 0.3, "Cd at Mach %g (hunted)", mach[i]);
	}
	ap_aero_free(&a);
	ck_assert_int_eq(ap_aero_constant(&a, 0, &d), AP_OK);
	ck_assert(ap_table_eval(&a.cd, 0, 2.5, NULL) == 0);
	ap_aero_free(&a);
	ck_assert_int_eq(ap_aero_constant(&a, -0.1, &d), AP_EINVAL);
	ck_assert_int_eq(ap_aero_constant(&a, NAN, &d), AP_EINVAL);
	ck_assert_int_eq(ap_aero_constant(&a, INFINITY, &d), AP_EINVAL);
	ap_aero_free(&a); /* nothing held */
}
END_TEST

START_TEST(test_body_errors)
{
	const char *body = "[body]\nmass_kg = 10\nreference_area_m2 = 0.1\ncd = 0.5\n";
	char text[512];

	/* stages and a body: the one that comes second is named */
	snprintf(text, sizeof text, "[vehicle]\npayload_kg = 3\n[stage 1]\nmotor = orion-38\n%s", body);
	expect_error_path(tmp_file("both.ini", text), "both.ini:6: ", "a file describes stages or a [body], not both "
	                  "([body] at line 6, [stage N] at line 4)");
	snprintf(text, sizeof text, "%s[stage 1]\nmotor = orion-38\n", body);
	expect_error_path(tmp_file("both2.ini", text), "both2.ini:6: ", "([body] at line 2, [stage N] at line 6)");
	/* the [vehicle] keys a body gives itself */
	snprintf(text, sizeof text, "[vehicle]\npayload_kg = 3\n%s", body);
	expect_error_path(tmp_file("payload.ini", text), "payload.ini:2: ", "[vehicle] payload: a [body] (line 4) gives "
	                  "this as mass_kg");
	snprintf(text, sizeof text, "[vehicle]\nreference_diameter_m = 1\n%s", body);
	expect_error_path(tmp_file("ref.ini", text), "ref.ini:2: ", "as reference_area_m2");
	/* each key needed, once each, in range */
	expect_error_path(tmp_file("b.ini", "[body]\nreference_area_m2 = 0.1\ncd = 0.5\n"), "b.ini:2: ",
	                  "[body] has no mass_kg (it needs mass_kg, reference_area_m2, and cd or aero)");
	expect_error_path(tmp_file("b.ini", "[body]\nmass_kg = 10\ncd = 0.5\n"), "b.ini:2: ",
	                  "[body] has no reference_area_m2");
	expect_error_path(tmp_file("b.ini", "[body]\nmass_kg = 10\nreference_area_m2 = 0.1\n"), "b.ini:2: ",
	                  "[body] has no cd or aero");
	expect_error_path(tmp_file("b.ini", "[body]\nmass_kg = 10\nreference_area_m2 = 0.1\ncd = 0.5\naero = v2\n"),
	                  "b.ini:5: ", "aero and cd (line 4) both give the body's drag");
	expect_error_path(tmp_file("b.ini", "[body]\nmass_kg = 0\n"), "b.ini:2: ", "mass_kg 0 is not positive");
	expect_error_path(tmp_file("b.ini", "[body]\nreference_area_m2 = -1\n"), "b.ini:2: ",
	                  "reference_area_m2 -1 is not positive");
	expect_error_path(tmp_file("b.ini", "[body]\ncd = -0.5\n"), "b.ini:2: ", "cd -0.5 is below 0");
	expect_error_path(tmp_file("b.ini", "[body]\naero = ../v2\n"), "b.ini:2: ", "leaves the vehicle file's folder");
	expect_error_path(tmp_file("b.ini", "[body]\nmass_lbm = 10\n"), "b.ini:2: ", "unknown key 'mass_lbm' in [body] "
	                  "(expected mass_kg, reference_area_m2, cd or aero)");
	/* a file with neither */
	expect_error_path(tmp_file("b.ini", "[vehicle]\npayload_kg = 3\n"), "b.ini: ", "(or, without stages, a [body])");
}
END_TEST

START_TEST(test_steering_keys)
{
	struct ap_vehicle v;

	load_path(&v, tmp_vehicle("steering = fixed\nelevation_deg = -90\nazimuth_deg = 270\n"));
	ck_assert_int_eq(v.stage[0].steer.kind, AP_STEER_FIXED);
	ck_assert_double_eq(v.stage[0].steer.elevation_deg, -90);
	ck_assert_double_eq(v.stage[0].steer.azimuth_deg, 270);
	ck_assert_int_eq(v.launch.set, 0);
	ck_assert_int_eq(ap_vehicle_is_3dof(&v), 1); /* a steered stage alone makes it 3-DOF */
	ap_vehicle_free(&v);
	/* keys may come before 'steering' */
	load_path(&v, tmp_vehicle("turn_start_altitude_m = 500\npitch_kick_deg = 90\nsteering = gravity_turn\n"));
	ck_assert_int_eq(v.stage[0].steer.kind, AP_STEER_GRAVITY_TURN);
	ck_assert(isnan(v.stage[0].steer.turn_start_s));
	ck_assert_double_eq(v.stage[0].steer.turn_start_altitude_m, 500);
	ck_assert_double_eq(v.stage[0].steer.pitch_kick_deg, 90);
	ap_vehicle_free(&v);
	load_path(&v, tmp_vehicle("steering = vertical\n"));
	ck_assert_int_eq(ap_vehicle_is_3dof(&v), 0);
	ap_vehicle_free(&v);

	expect_error_path(tmp_vehicle("steering = spiral\n"), "v.ini:5: ", "steering: 'spiral' is not a steering "
	                  "(expected vertical, fixed, gravity_turn or pitch_program)");
	expect_error_path(tmp_vehicle("steering = fixed\nelevation_deg = 10\npitch_kick_deg = 3\n"), "v.ini:7: ",
	                  "[stage 1]: 'pitch_kick_deg' is a key of steering = gravity_turn, not of steering = fixed "
	                  "(its keys: elevation_deg, azimuth_deg)");
	expect_error_path(tmp_vehicle("elevation_deg = 10\n"), "v.ini:5: ", "'elevation_deg' is a key of steering = "
	                  "fixed, not of steering = vertical, the default (its keys: none)");
	expect_error_path(tmp_vehicle("steering = pitch_program\npitch_program = ./p.csv\nazimuth_deg = 3\n"),
	                  "v.ini:7: ", "not of steering = pitch_program (its keys: pitch_program)");
	expect_error_path(tmp_vehicle("steering = gravity_turn\nturn_start_s = 4\npitch_program = ./p.csv\n"),
	                  "v.ini:7: ", "(its keys: turn_start_s or turn_start_altitude_m, pitch_kick_deg)");
	expect_error_path(tmp_vehicle("steering = fixed\nazimuth_deg = 90\n"), "v.ini:5: ",
	                  "[stage 1]: steering = fixed needs elevation_deg");
	expect_error_path(tmp_vehicle("steering = gravity_turn\npitch_kick_deg = 1\n"), "v.ini:5: ",
	                  "steering = gravity_turn needs turn_start_s or turn_start_altitude_m");
	expect_error_path(tmp_vehicle("steering = gravity_turn\nturn_start_s = 1\n"), "v.ini:5: ",
	                  "steering = gravity_turn needs pitch_kick_deg");
	expect_error_path(tmp_vehicle("steering = gravity_turn\nturn_start_s = 1\nturn_start_altitude_m = 9\n"
	                              "pitch_kick_deg = 1\n"), "v.ini:7: ",
	                  "give turn_start_s or turn_start_altitude_m, not both (lines 6 and 7)");
	expect_error_path(tmp_vehicle("steering = pitch_program\n"), "v.ini:5: ", "steering = pitch_program needs "
	                  "pitch_program = FILE");
	/* the ranges, at the key's line */
	expect_error_path(tmp_vehicle("steering = fixed\nelevation_deg = 91\n"), "v.ini:6: ",
	                  "elevation_deg 91 is outside -90..90");
	expect_error_path(tmp_vehicle("azimuth_deg = 360.5\n"), "v.ini:5: ", "azimuth_deg 360.5 is outside 0..360");
	expect_error_path(tmp_vehicle("turn_start_s = -1\n"), "v.ini:5: ", "turn_start_s -1 is below 0");
	expect_error_path(tmp_vehicle("turn_start_altitude_m = -0.5\n"), "v.ini:5: ",
	                  "turn_start_altitude_m -0.5 is below 0");
	expect_error_path(tmp_vehicle("pitch_kick_deg = 95\n"), "v.ini:5: ", "pitch_kick_deg 95 is outside 0..90");
	expect_error_path(tmp_vehicle("pitch_program = /etc/p.csv\n"), "v.ini:5: ", "the data folder's pitch/");
	expect_error_path(tmp_vehicle("steer = fixed\n"), "v.ini:5: ", "unknown key 'steer' in a stage section "
	                  "(expected motor, mass_fraction, thrust_curve, steering, elevation_deg, azimuth_deg, "
	                  "turn_start_s, turn_start_altitude_m, pitch_kick_deg or pitch_program)");
}
END_TEST

START_TEST(test_pitch_program)
{
	struct ap_table t;
	struct ap_diag d;
	const char *prog = "steering = pitch_program\npitch_program = ./p.csv\n";

	ck_assert_msg(ap_stage_pitch_load(&t, tu_path("tests/fixtures/pitch-program.csv"), &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(t.n, 4);
	ck_assert_uint_eq(t.ncol, 1);
	ck_assert_double_eq(t.x[0], 0);
	ck_assert_double_eq(t.y[0][0], 90);
	ck_assert_double_eq(t.x[2], 140);
	ck_assert_double_eq(t.y[0][2], 30);
	ap_table_free(&t);
	/* the stage's errors name the vehicle's line and the table's */
	tmp_file("p.csv", "# a comment\ntime (s),pitch (deg)\n0,90\n10,95\n");
	expect_error_path(tmp_vehicle(prog), "v.ini:6: [stage 1] pitch_program: ", "p.csv: data row 2: pitch 95 deg is "
	                  "outside -90..90");
	tmp_file("p.csv", "time (s),pitch (deg)\n0,90\n10,80\n10,70\n");
	expect_error_path(tmp_vehicle(prog), "p.csv:4: ", "is not greater than the previous row's");
	tmp_file("p.csv", "time (s), pitch (rad)\n0,1.5\n");
	expect_error_path(tmp_vehicle(prog), "p.csv:1: the header is 'time (s), pitch (rad)'; expected 2 columns in the "
	                  "units (s), (deg)", "(e.g. 'time (s),pitch (deg)')");
	tmp_file("p.csv", "time (s),pitch (deg),roll (deg)\n0,90,0\n");
	expect_error_path(tmp_vehicle(prog), "p.csv:1: the header is", "expected 2 columns");
	/* case and blanks are free: "Time (S) , Pitch (DEG)" reads */
	ck_assert_msg(ap_stage_pitch_load(&t, tmp_file("p.csv", "Time (S) , Pitch (DEG)\n0,90\n"), &d) == AP_OK, "%s",
	              d.msg);
	ck_assert_uint_eq(t.n, 1);
	ap_table_free(&t);
	unlink(tmp_file("p.csv", ""));
	expect_error_path(tmp_vehicle(prog), "v.ini:6: [stage 1] pitch_program: ", "p.csv: cannot open");
	/* a bare name is the data folder's pitch/NAME.csv (there is none) */
	expect_error_path(tmp_vehicle("steering = pitch_program\npitch_program = ascent\n"), "v.ini:6: ",
	                  "data/pitch/ascent.csv: cannot open");
}
END_TEST

START_TEST(test_wind_table)
{
	struct ap_table t;
	struct ap_diag d;

	ck_assert_msg(ap_vehicle_wind_load(&t, tu_path("tests/fixtures/wind-shear.csv"), &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(t.n, 3);
	ck_assert_uint_eq(t.ncol, 2);
	ck_assert_double_eq(t.x[1], 10000);
	ck_assert_double_eq(t.y[0][1], 40);  /* east */
	ck_assert_double_eq(t.y[1][1], 10);  /* north */
	ck_assert_double_eq(t.y[1][0], -2);
	/* 5 km: halfway from (5, -2) to (40, 10) m/s */
	ck_assert_double_eq_tol(ap_table_eval(&t, 0, 5000, NULL), 22.5, 1e-12);
	ck_assert_double_eq_tol(ap_table_eval(&t, 1, 5000, NULL), 4, 1e-12);
	ap_table_free(&t);
	ck_assert_int_eq(ap_vehicle_wind_load(&t, tmp_file("w.csv", "altitude (km),east (m/s),north (m/s)\n0,1,1\n"), &d),
	                 AP_EDATA);
	ck_assert_msg(strstr(d.msg, "w.csv:1: the header is 'altitude (km),east (m/s),north (m/s)'; expected 3 columns "
	                     "in the units (m), (m/s), (m/s)"), "%s", d.msg);
	ck_assert_int_eq(ap_vehicle_wind_load(&t, tmp_file("w.csv", "altitude (m),east (km/h),north (m/s)\n0,1,1\n"), &d),
	                 AP_EDATA);
	ck_assert_int_eq(ap_vehicle_wind_load(&t, tmp_file("w.csv", "altitude (m),east (m/s)\n0,1\n"), &d), AP_EDATA);
	ck_assert_int_eq(ap_vehicle_wind_load(&t, tmp_file("w.csv", "altitude (m),east (m/s),north (m/s)\n0,1,x\n"), &d),
	                 AP_EDATA);
	ck_assert_msg(strstr(d.msg, "w.csv:2: column 3: 'x' is not a finite number"), "%s", d.msg);
	ck_assert_uint_eq(t.n, 0);
	/* the vehicle only names it, as the other tables */
	expect_error_path(tmp_file("w.ini", "[vehicle]\npayload_kg = 3\nwind = /etc/w.csv\n[stage 1]\nmotor = orion-38\n"),
	                  "w.ini:3: wind: '/etc/w.csv' is an absolute path", "the data folder's wind/");
}
END_TEST

START_TEST(test_steer_names_and_3dof)
{
	struct ap_vehicle v;
	enum ap_steer_kind k = AP_STEER_FIXED;

	ck_assert_str_eq(ap_steer_name(AP_STEER_VERTICAL), "vertical");
	ck_assert_str_eq(ap_steer_name(AP_STEER_FIXED), "fixed");
	ck_assert_str_eq(ap_steer_name(AP_STEER_GRAVITY_TURN), "gravity_turn");
	ck_assert_str_eq(ap_steer_name(AP_STEER_PITCH_PROGRAM), "pitch_program");
	ck_assert_str_eq(ap_steer_name((enum ap_steer_kind)7), "?");
	ck_assert_int_eq(ap_steer_parse("gravity_turn", &k), 0);
	ck_assert_int_eq(k, AP_STEER_GRAVITY_TURN);
	ck_assert_int_eq(ap_steer_parse("Gravity_turn", &k), -1);
	ck_assert_int_eq(ap_steer_parse("", &k), -1);
	ck_assert_int_eq(k, AP_STEER_GRAVITY_TURN);
	/* each of the three causes alone */
	load(&v, "data/vehicles/pegasus-xl.ini");
	ck_assert_int_eq(ap_vehicle_is_3dof(&v), 0);
	v.launch.set = 1;
	ck_assert_int_eq(ap_vehicle_is_3dof(&v), 1);
	v.launch.set = 0;
	v.planet.set = 1;
	ck_assert_int_eq(ap_vehicle_is_3dof(&v), 1);
	v.planet.set = 0;
	v.stage[2].steer.kind = AP_STEER_FIXED;
	ck_assert_int_eq(ap_vehicle_is_3dof(&v), 1);
	v.stage[2].steer.kind = AP_STEER_VERTICAL;
	ck_assert_int_eq(ap_vehicle_is_3dof(&v), 0);
	/* any [launch] key sets it, even one at its default */
	ap_vehicle_free(&v);
	load_path(&v, tmp_vehicle("[launch]\nflight_path_angle_deg = 90\n"));
	ck_assert_int_eq(v.launch.set, 1);
	ck_assert_int_eq(ap_vehicle_is_3dof(&v), 1);
	ap_vehicle_free(&v);
}
END_TEST

static Suite *vehicle_suite(void)
{
	Suite *s = suite_create("vehicle");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_add_test(core, test_catalog_in_si);
	tcase_add_test(core, test_mass_model_at_maxima);
	tcase_add_test(core, test_set_mr_half);
	tcase_add_test(core, test_any_number_of_stages);
	tcase_add_test(core, test_set_mr_text);
	tcase_add_test(core, test_specific_impulse);
	tcase_add_test(core, test_unit_case);
	tcase_add_test(core, test_motor_names);
	tcase_add_test(limits, test_set_mr_errors);
	tcase_add_test(limits, test_file_errors);
	tcase_add_test(limits, test_motor_mass_sum);
	tcase_add_test(limits, test_motor_quantity_twice_names_lines);
	tcase_add_test(limits, test_repeats_and_text_errors);
	tcase_add_test(limits, test_names_cut_at_characters);
	tcase_add_test(limits, test_table_paths);
	tcase_add_test(core, test_thrust_curve_keys);
	tcase_add_test(limits, test_thrust_curve_errors);
	tcase_add_test(core, test_launch_keys);
	tcase_add_test(core, test_launch_defaults);
	tcase_add_test(core, test_launch_speed_and_longitude);
	tcase_add_test(limits, test_launch_range_errors);
	tcase_add_test(limits, test_planet_keys);
	tcase_add_test(core, test_body);
	tcase_add_test(limits, test_body_errors);
	tcase_add_test(limits, test_steering_keys);
	tcase_add_test(core, test_pitch_program);
	tcase_add_test(core, test_wind_table);
	tcase_add_test(core, test_steer_names_and_3dof);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(vehicle_suite());
}
