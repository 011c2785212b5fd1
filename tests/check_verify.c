/* check_verify.c: verification of the integrators and the atmospheres against closed forms
 * and the published U.S. Standard Atmosphere 1976: measured convergence orders (Euler 1,
 * RK4 4), DOPRI5 against closed forms within 1e-6, the default vehicle converged two
 * independent ways, and the standard's temperature, pressure and density.
 *
 * The single-stage fixture (tests/fixtures/single-stage.ini): payload 20 kg, stage m0
 * 100 kg and mf 20 kg, so R = 120/40 = 3; v_e = 20000 N / 8 kg/s = 2500 m/s; t_b = 10 s. */
#include <config.h>

#include <string.h>

#include "flight.h"
#include "testutil.h"
#include "verify_report.h"


static void fly(struct tu_model *m, enum ap_method method, double dt, double rtol, int drag,
                enum ap_gravity g, struct ap_flight_result *r)
{
	struct ap_flight_opts o;
	struct ap_diag d;

	ap_flight_opts_default(&o);
	o.method = method;
	o.dt = dt;
	o.rtol = rtol;
	o.atol = rtol * 1e-3;
	o.drag = drag;
	o.gravity = g;
	ck_assert_msg(ap_flight_run(&m->v, &m->atm, &m->aero, &o, r, NULL, &d) == AP_OK, "%s", d.msg);
}

/* The error ratio between successive halvings of the step lies within 'lo'..'hi'. */
static void assert_order(const double *err, int n, double lo, double hi, const char *what)
{
	int i;

	for (i = 0; i + 1 < n; i++)
		ck_assert_msg(err[i] / err[i + 1] > lo && err[i] / err[i + 1] < hi, "%s: error ratio %g (errors %g, %g)",
		              what, err[i] / err[i + 1], err[i], err[i + 1]);
}

START_TEST(test_convergence_orders)
{
	struct tu_model m;
	struct ap_flight_result r;
	double ee[3], er[3], ed[3];
	int i;

	double ref_v, ref_h;

	tu_model_load(&m, "tests/fixtures/single-stage.ini");
	/* a smooth problem whose right-hand side depends on the state: the drag-free burn and
	 * coast in inverse-square gravity, measured at the apogee; the reference is DOPRI5 at a
	 * tolerance far below the errors measured */
	fly(&m, AP_METHOD_DOPRI5, 0.01, 1e-13, 0, AP_GRAVITY_INVERSE_SQUARE, &r);
	ref_v = r.burnout[0].v;
	ref_h = r.apogee;
	for (i = 0; i < 3; i++) {
		fly(&m, AP_METHOD_EULER, 0.04 / (1 << i), 1e-9, 0, AP_GRAVITY_INVERSE_SQUARE, &r);
		ee[i] = fabs(r.burnout[0].v - ref_v);
		fly(&m, AP_METHOD_RK4, 0.5 / (1 << i), 1e-9, 0, AP_GRAVITY_INVERSE_SQUARE, &r);
		er[i] = fabs(r.apogee - ref_h);
	}
	assert_order(ee, 3, 1.8, 2.2, "euler");   /* halving the step halves the error */
	assert_order(er, 3, 14.0, 18.0, "rk4");   /* ... and cuts RK4's 16-fold */
	/* DOPRI5's error falls with the tolerance */
	for (i = 0; i < 3; i++) {
		fly(&m, AP_METHOD_DOPRI5, 0.01, pow(10, -5 - 2 * i), 0, AP_GRAVITY_UNIFORM, &r);
		ed[i] = fabs(r.burnout[0].v - tu_v_burnout()) + fabs(r.burnout[0].h - tu_h_burnout()) * 1e-3;
	}
	ck_assert_msg(ed[0] > ed[1] && ed[1] > ed[2], "dopri5 errors %g %g %g", ed[0], ed[1], ed[2]);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_closed_forms_dopri5)
{
	const double mu = AP_G0 * AP_RE * AP_RE;
	struct tu_model m;
	struct ap_flight_result r;
	double rb, vb;

	tu_model_load(&m, "tests/fixtures/single-stage.ini");
	/* powered flight, no drag, uniform gravity */
	fly(&m, AP_METHOD_DOPRI5, 0.01, 1e-12, 0, AP_GRAVITY_UNIFORM, &r);
	tu_assert_abs(r.burnout[0].t, TU_TB, 0);
	tu_assert_rel(r.burnout[0].v, tu_v_burnout(), 1e-6);
	tu_assert_rel(r.burnout[0].h, tu_h_burnout(), 1e-6);
	tu_assert_rel(r.apogee, tu_h_burnout() + tu_v_burnout() * tu_v_burnout() / (2 * AP_G0), 1e-6);
	tu_assert_rel(r.t_apogee, TU_TB + tu_v_burnout() / AP_G0, 1e-6);
	/* the budget: ideal 2500 ln 3, gravity loss g t_b, no drag loss; they add up */
	tu_assert_rel(r.budget[0].ideal, TU_VE * log(TU_RATIO), 1e-12);
	tu_assert_rel(r.budget[0].gravity_loss, AP_G0 * TU_TB, 1e-9);
	tu_assert_abs(r.budget[0].drag_loss, 0, 1e-12);
	tu_assert_rel(r.budget[0].ideal - r.budget[0].gravity_loss - r.budget[0].drag_loss, r.budget[0].achieved, 1e-9);

	/* the drag-free coast in inverse-square gravity, from energy */
	fly(&m, AP_METHOD_DOPRI5, 0.01, 1e-12, 0, AP_GRAVITY_INVERSE_SQUARE, &r);
	rb = AP_RE + r.burnout[0].h;
	vb = r.burnout[0].v;
	tu_assert_rel(r.apogee, rb / (1 - rb * vb * vb / (2 * mu)) - AP_RE, 1e-6);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_constant_density_drag_coast)
{
	struct tu_model m;
	struct ap_flight_result r;
	struct ap_diag d;
	double mass, vt2, want;

	tu_model_load(&m, "tests/fixtures/single-stage.ini");
	tu_model_free(&m);
	ck_assert_msg(ap_atmos_load(&m.atm, tu_path("tests/fixtures/const-atmos.csv"), &d) == AP_OK, "%s", d.msg);
	ck_assert_msg(ap_aero_load(&m.aero, tu_path("tests/fixtures/const-cd.csv"), &d) == AP_OK, "%s", d.msg);
	fly(&m, AP_METHOD_DOPRI5, 0.01, 1e-12, 1, AP_GRAVITY_UNIFORM, &r);
	/* after burnout: m = 40 kg, rho = 1, Cd = 0.3, A = pi 0.15^2;
	 * h_max = h_b + v_t^2 / (2 g) ln(1 + v_b^2 / v_t^2), v_t^2 = 2 m g / (rho Cd A) */
	mass = m.v.payload + m.v.stage[0].mf;
	tu_assert_rel(mass, 40, 1e-12);
	vt2 = 2 * mass * AP_G0 / (1.0 * 0.3 * M_PI * 0.15 * 0.15);
	want = r.burnout[0].h + vt2 / (2 * AP_G0) * log(1 + r.burnout[0].v * r.burnout[0].v / vt2);
	ck_assert(r.burnout[0].v > 500 && want - r.burnout[0].h > 1000); /* a real coast, not a hop */
	tu_assert_rel(r.apogee, want, 1e-6);
	/* drag took something: the budget's drag loss is positive and it adds up */
	ck_assert(r.budget[0].drag_loss > 100);
	tu_assert_rel(r.budget[0].ideal - r.budget[0].gravity_loss - r.budget[0].drag_loss, r.budget[0].achieved, 1e-9);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_default_vehicle_converged)
{
	struct tu_model m;
	struct ap_flight_result dp, rk, e[3];
	int i;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	fly(&m, AP_METHOD_DOPRI5, 0.01, 1e-10, 1, AP_GRAVITY_INVERSE_SQUARE, &dp);
	fly(&m, AP_METHOD_RK4, 0.001, 1e-9, 1, AP_GRAVITY_INVERSE_SQUARE, &rk);
	/* two independent integrators agree on the apogee within 1 m */
	tu_assert_abs(dp.apogee, rk.apogee, 1.0);
	tu_assert_abs(dp.t_apogee, rk.t_apogee, 1e-3);
	/* exact burnouts: the catalog's burn times */
	tu_assert_abs(rk.burnout[0].t, 69.1, 1e-9);
	tu_assert_abs(rk.burnout[2].t, 69.1 + 69.7 + 67.7, 1e-9);
	/* the paper's Euler converges towards it, first order (Fig. 3 with its limit known) */
	for (i = 0; i < 3; i++)
		fly(&m, AP_METHOD_EULER, 0.01 / (1 << i), 1e-9, 1, AP_GRAVITY_INVERSE_SQUARE, &e[i]);
	for (i = 0; i < 3; i++)
		ck_assert(fabs(e[i].apogee - rk.apogee) < (i ? fabs(e[i - 1].apogee - rk.apogee) : 1e9));
	{
		double ratio = fabs(e[0].apogee - rk.apogee) / fabs(e[1].apogee - rk.apogee);

		ck_assert_msg(ratio > 1.7 && ratio < 2.3, "euler ratio %g", ratio);
	}
	/* RK4's budget closes to rounding; the events are all there */
	for (i = 0; i < 3; i++)
		tu_assert_abs(rk.budget[i].ideal - rk.budget[i].gravity_loss - rk.budget[i].drag_loss, rk.budget[i].achieved,
		              1e-6);
	ck_assert(rk.q_max_ascent > 0 && rk.h_q_max_ascent >= 0 && rk.accel_max_ascent_g0 > 5 && rk.rhs_evals > 4 * rk.steps);
	/* the extrema and loads agree between the two integrators (located inside steps, so
	 * DOPRI5's long steps find what RK4's short ones do) */
	tu_assert_rel(dp.mach_max_up, rk.mach_max_up, 1e-6);
	tu_assert_rel(dp.mach_max_down, rk.mach_max_down, 1e-6);
	tu_assert_rel(dp.q_max_ascent, rk.q_max_ascent, 1e-6);
	tu_assert_abs(dp.t_q_max_ascent, rk.t_q_max_ascent, 1e-3);
	tu_assert_rel(dp.q_max_descent, rk.q_max_descent, 1e-6);
	tu_assert_rel(dp.accel_max_ascent_g0, rk.accel_max_ascent_g0, 1e-6);
	tu_assert_rel(dp.accel_max_descent_g0, rk.accel_max_descent_g0, 1e-6);
	tu_model_free(&m);
}
END_TEST

/* The 1976 standard at geometric altitude z (m). */
static void us76(const struct ap_atmos *a, double z, double *rho, double *t, double *p)
{
	size_t hint = 0;

	ap_us1976_eval(a, z, &hint, rho, t, p);
}

/* geometric altitude of geopotential altitude H (m'), r0 = 6356.766 km */
static double geometric(double hgp) { return 6356.766e3 * hgp / (6356.766e3 - hgp); }

START_TEST(test_us1976)
{
	/* geopotential layer bases: T_b (K), P_b (Pa), rho_b (kg/m^3) as the standard tabulates them */
	static const double base[][4] = {
		{ 0, 288.15, 101325.0, 1.2250 },      { 11e3, 216.65, 22632.06, 0.36392 },
		{ 20e3, 216.65, 5474.889, 0.088035 }, { 32e3, 228.65, 868.0187, 0.013225 },
		{ 47e3, 270.65, 110.9063, 1.4275e-3 }, { 51e3, 270.65, 66.93887, 8.6160e-4 },
		{ 71e3, 214.65, 3.956420, 6.4211e-5 },
	};
	/* geometric altitudes (km) from the standard's Table I: T, P, rho */
	static const double geo[][4] = {
		{ 1, 281.651, 89876, 1.1117 }, { 3, 268.659, 70121, 0.90925 }, { 5, 255.676, 54048, 0.73643 },
	};
	/* above 86 km: the standard's kinetic temperature and density */
	static const double upper[][3] = {
		{ 100, 195.08, 5.604e-7 }, { 150, 634.39, 2.076e-9 }, { 200, 854.56, 2.541e-10 },
		{ 300, 976.01, 1.916e-11 }, { 500, 999.24, 5.215e-13 }, { 600, 999.85, 1.137e-13 },
		{ 800, 999.99, 1.136e-14 }, { 1000, 1000.0, 3.561e-15 },
	};
	struct ap_atmos a;
	struct ap_diag d;
	double rho, t, p;
	size_t i;

	ck_assert_msg(ap_atmos_load_us1976(&a, tu_path("data"), &d) == AP_OK, "%s", d.msg);
	for (i = 0; i < sizeof base / sizeof base[0]; i++) {
		us76(&a, geometric(base[i][0]), &rho, &t, &p);
		tu_assert_rel(t, base[i][1], 1e-3);
		tu_assert_rel(p, base[i][2], 1e-3);
		tu_assert_rel(rho, base[i][3], 1e-3);
	}
	for (i = 0; i < sizeof geo / sizeof geo[0]; i++) {
		us76(&a, geo[i][0] * 1e3, &rho, &t, &p);
		tu_assert_rel(t, geo[i][1], 1e-3);
		tu_assert_rel(p, geo[i][2], 1e-3);
		tu_assert_rel(rho, geo[i][3], 1e-3);
	}
	/* the top of the lower atmosphere, 84.852 km': 186.87 K kinetic, 0.3734 Pa, 6.958e-6 */
	us76(&a, geometric(84.852e3), &rho, &t, &p);
	tu_assert_rel(t, 186.87, 1e-3);
	tu_assert_rel(p, 0.37338, 1e-3);
	tu_assert_rel(rho, 6.958e-6, 1e-3);
	for (i = 0; i < sizeof upper / sizeof upper[0]; i++) {
		us76(&a, upper[i][0] * 1e3, &rho, &t, &p);
		tu_assert_rel(t, upper[i][1], 1e-2);
		tu_assert_rel(rho, upper[i][2], 1e-2);
	}
	/* the paper's table misprints 600 km as 2.137e-13; the standard has 1.137e-13 */
	us76(&a, 600e3, &rho, &t, &p);
	ck_assert(fabs(rho / 2.137e-13 - 1) > 0.4);
	/* density falls all the way up, also between the tabulated altitudes */
	{
		double prev = INFINITY, z;

		for (z = 0; z <= 1000e3; z += 1e3) {
			us76(&a, z, &rho, &t, &p);
			ck_assert_msg(rho < prev && t > 150 && t <= 1000.0001, "at %g m: rho %g, T %g", z, rho, t);
			prev = rho;
		}
	}
	ap_atmos_free(&a);
}
END_TEST

START_TEST(test_log_density_interpolation)
{
	struct ap_atmos a;
	struct ap_diag d;
	double rho, t;
	size_t hint = 0;

	ck_assert_msg(ap_atmos_load(&a, tu_path("tests/fixtures/two-row-atmos.csv"), &d) == AP_OK, "%s", d.msg);
	ap_atmos_eval(&a, 5e3, &hint, &rho, &t);
	tu_assert_rel(rho, (1.0 + 0.01) / 2, 1e-12);     /* linear: the mean */
	ck_assert_int_eq(ap_atmos_set_log_density(&a, 1, &d), AP_OK);
	ap_atmos_eval(&a, 5e3, &hint, &rho, &t);
	tu_assert_rel(rho, 0.1, 1e-12);                  /* log: the geometric mean */
	ap_atmos_eval(&a, 2.5e3, &hint, &rho, &t);
	tu_assert_rel(rho, pow(10, -0.5), 1e-12);
	ap_atmos_eval(&a, 0, &hint, &rho, &t);
	tu_assert_rel(rho, 1.0, 1e-12);                  /* the knots stay */
	ap_atmos_free(&a);
	/* a zero density cannot be interpolated in log */
	ck_assert_int_eq(ap_atmos_load(&a, tu_path("tests/fixtures/zero-density-atmos.csv"), &d), AP_OK);
	ck_assert_int_eq(ap_atmos_set_log_density(&a, 1, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "not positive"), "%s", d.msg);
	ap_atmos_free(&a);
}
END_TEST


/* --- the verification suite (verify.h): its checks carry expectations from outside, so
 * each test here holds them against its own: the closed forms written out in testutil.h,
 * the standard's values typed in again, the printed digits counted by hand. */

static const struct ap_verify_check *find(const struct ap_verify_suite *s, const char *id)
{
	size_t i;

	for (i = 0; i < s->n; i++)
		if (strcmp(s->check[i].id, id) == 0)
			return &s->check[i];
	ck_abort_msg("no check '%s'", id);
	return NULL;
}

START_TEST(test_suite_judging)
{
	struct ap_verify_suite s;
	const struct ap_verify_check *k;
	enum ap_verify_group g;

	ap_verify_init(&s);
	/* absolute: |1.05 - 1| <= 0.1 passes, |1.2 - 1| does not, NAN never */
	k = ap_verify_add(&s, AP_VERIFY_ORDER, "a", "w", "src", 1, 1.05, 0.1, 0, "");
	ck_assert(k->pass);
	tu_assert_abs(k->error, 0.05, 1e-15);
	ck_assert(!ap_verify_add(&s, AP_VERIFY_ORDER, "b", "w", "src", 1, 1.2, 0.1, 0, "")->pass);
	ck_assert(!ap_verify_add(&s, AP_VERIFY_ORDER, "c", "w", "src", 1, NAN, 0.1, 0, "")->pass);
	/* relative: 2000 against 1000 is +1 */
	k = ap_verify_add(&s, AP_VERIFY_ORDER, "d", "w", "src", -1000, -2000, 0.5, 1, "m");
	tu_assert_abs(k->error, -1, 1e-15);
	ck_assert(!k->pass);
	ck_assert_uint_eq(ap_verify_failures(&s), 3);
	while (s.n < AP_VERIFY_MAX)
		ap_verify_add(&s, AP_VERIFY_ORDER, "x", "w", "src", 0, 0, 0, 0, "");
	ck_assert_ptr_null(ap_verify_add(&s, AP_VERIFY_ORDER, "full", "w", "src", 0, 0, 0, 0, ""));
	ck_assert_uint_eq(s.n, AP_VERIFY_MAX);
	ck_assert_int_eq(ap_verify_group_parse("atmosphere", &g), 0);
	ck_assert_int_eq(g, AP_VERIFY_ATMOSPHERE);
	ck_assert_int_eq(ap_verify_group_parse("closed form", &g), -1);
	ck_assert_str_eq(ap_verify_group_name(AP_VERIFY_CLOSED_FORM), "closed-form");
}
END_TEST

START_TEST(test_suite_printed_digits)
{
	struct ap_verify_suite s;

	/* one unit in the last significant digit, counted by hand */
	tu_assert_rel(ap_verify_printed_unit("1145"), 1, 1e-12);
	tu_assert_rel(ap_verify_printed_unit("1170"), 10, 1e-12);
	tu_assert_rel(ap_verify_printed_unit("1200"), 100, 1e-12);
	tu_assert_rel(ap_verify_printed_unit("8.155"), 1e-3, 1e-12);
	tu_assert_rel(ap_verify_printed_unit("0.028"), 1e-3, 1e-12);
	tu_assert_rel(ap_verify_printed_unit("5.604e-7"), 1e-10, 1e-12);
	ck_assert(isnan(ap_verify_printed_unit("about")));
	ap_verify_init(&s);
	/* the paper's figures against values a flight could give */
	ck_assert(ap_verify_reported(&s, "r1", "apogee", "paper", "1145", 1145.138, "km")->pass);
	ck_assert(ap_verify_reported(&s, "r2", "apogee time", "paper", "642", 642.6, "s")->pass);
	ck_assert(!ap_verify_reported(&s, "r3", "apogee time", "paper", "642", 643.2, "s")->pass);
	ck_assert(ap_verify_reported(&s, "r4", "crash", "paper", "1200", 1198.27, "s")->pass);
	ck_assert(!ap_verify_reported(&s, "r5", "Mach", "paper", "14.781", 14.7825, "")->pass);
	ck_assert(!ap_verify_reported(&s, "r6", "bad", "paper", "n/a", 1, "")->pass);
}
END_TEST

START_TEST(test_suite_closed_forms)
{
	const double mu = AP_G0 * AP_RE * AP_RE;
	struct ap_verify_suite s;
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_diag d;
	double hb = tu_h_burnout(), vb = tu_v_burnout(), rb, want;
	char why[160];

	tu_model_load(&m, "tests/fixtures/single-stage.ini");
	ap_flight_opts_default(&o);
	ck_assert(ap_verify_closed_form_applies(&m.v, why, sizeof why));
	ap_verify_init(&s);
	ck_assert_msg(ap_verify_closed_forms(&s, &m.v, &m.atm, &m.aero, &o, &d) == AP_OK, "%s", d.msg);
	/* the suite's expectations are the closed forms written out in testutil.h */
	tu_assert_rel(find(&s, "burnout-speed")->expected, vb, 1e-12);
	tu_assert_rel(find(&s, "stage-dv-1")->expected, vb, 1e-12);
	tu_assert_rel(find(&s, "tsiolkovsky-dv-1")->expected, TU_VE * log(TU_RATIO), 1e-12);
	tu_assert_rel(find(&s, "burnout-altitude")->expected, hb, 1e-12);
	tu_assert_rel(find(&s, "vacuum-coast-apogee")->expected, hb + vb * vb / (2 * AP_G0), 1e-12);
	tu_assert_rel(find(&s, "vacuum-coast-apogee-time")->expected, TU_TB + vb / AP_G0, 1e-12);
	/* ... and the flights meet them */
	tu_assert_rel(find(&s, "vacuum-coast-apogee")->achieved, hb + vb * vb / (2 * AP_G0), 1e-8);
	tu_assert_rel(find(&s, "burnout-speed")->achieved, vb, 1e-8);
	/* vis-viva from the inverse-square flight's burnout state, here from its own flight */
	{
		struct ap_flight_result r;

		fly(&m, AP_METHOD_DOPRI5, 0.01, 1e-12, 0, AP_GRAVITY_INVERSE_SQUARE, &r);
		rb = AP_RE + r.burnout[0].h;
		want = rb / (1 - rb * r.burnout[0].v * r.burnout[0].v / (2 * mu)) - AP_RE;
	}
	tu_assert_rel(find(&s, "vis-viva-apogee")->expected, want, 1e-9);
	tu_assert_rel(find(&s, "vis-viva-apogee")->achieved, want, 1e-8);
	ck_assert_uint_eq(s.n, 7);
	ck_assert_uint_eq(ap_verify_failures(&s), 0);
	tu_model_free(&m);
	/* where the closed forms do not hold, the suite says why */
	tu_model_load(&m, "data/vehicles/pegasus-xl-nozzles.ini");
	ck_assert(!ap_verify_closed_form_applies(&m.v, why, sizeof why));
	ck_assert_msg(strstr(why, "thrust is not constant"), "%s", why);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_suite_orders)
{
	static const double dts[3] = { 0.04, 0.02, 0.01 };
	struct ap_verify_suite s;
	struct ap_flight_result r;
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_diag d;
	double e[3];
	int i;

	tu_model_load(&m, "tests/fixtures/single-stage.ini");
	ap_flight_opts_default(&o);
	ap_verify_init(&s);
	ck_assert_msg(ap_verify_orders(&s, &m.v, &m.atm, &m.aero, &o, &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(s.n, 3);
	ck_assert(find(&s, "euler-order")->expected == 1 && find(&s, "rk4-order")->expected == 4 &&
	          find(&s, "dopri5-order")->expected == 1);
	/* Euler's order measured here, on the same steps, against the closed form */
	for (i = 0; i < 3; i++) {
		fly(&m, AP_METHOD_EULER, dts[i], 1e-9, 0, AP_GRAVITY_UNIFORM, &r);
		e[i] = fabs(r.burnout[0].v - tu_v_burnout());
	}
	ck_assert(log2(e[1] / e[2]) > 0.9 && log2(e[1] / e[2]) < 1.1);
	tu_assert_rel(find(&s, "euler-order")->achieved, log2(e[1] / e[2]), 1e-9);
	ck_assert_msg(find(&s, "rk4-order")->achieved > 3.7 && find(&s, "rk4-order")->achieved < 4.3, "rk4 %g",
	              find(&s, "rk4-order")->achieved);
	ck_assert_uint_eq(ap_verify_failures(&s), 0);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_suite_us1976)
{
	/* the standard's values, typed in again: id, value */
	static const struct { const char *id; double v; } want[] = {
		{ "us1976-temperature-0km", 288.15 }, { "us1976-pressure-0km", 101325 }, { "us1976-density-0km", 1.2250 },
		{ "us1976-temperature-11km", 216.65 }, { "us1976-pressure-11km", 22632.06 },
		{ "us1976-density-11km", 0.36392 }, { "us1976-pressure-47km", 110.9063 },
		{ "us1976-density-86km", 6.958e-6 }, { "us1976-temperature-100km", 195.08 },
		{ "us1976-density-600km", 1.137e-13 }, { "us1976-density-1000km", 3.561e-15 },
	};
	struct ap_verify_suite s;
	struct ap_atmos a;
	struct ap_diag d;
	size_t i;

	ck_assert_msg(ap_atmos_load_us1976(&a, tu_path("data"), &d) == AP_OK, "%s", d.msg);
	ap_verify_init(&s);
	ap_verify_us1976(&s, &a);
	for (i = 0; i < sizeof want / sizeof want[0]; i++) {
		const struct ap_verify_check *k = find(&s, want[i].id);

		ck_assert_msg(k->expected == want[i].v, "%s: %g", k->id, k->expected);
		ck_assert(k->group == AP_VERIFY_ATMOSPHERE && k->rel);
		tu_assert_rel(k->achieved, want[i].v, 1e-3);
	}
	ck_assert_uint_eq(ap_verify_failures(&s), 0);
	ap_atmos_free(&a);
}
END_TEST

START_TEST(test_suite_junit_cases)
{
	static struct ap_verify_junit j;
	struct ap_verify_suite s;
	char *buf = NULL;
	size_t len = 0;
	FILE *f;

	ap_verify_init(&s);
	ap_verify_reported(&s, "paper-apogee", "Maximum altitude", "the paper", "1145", 1145.138, "km");
	ap_verify_reported(&s, "paper-t-apogee", "Apogee time", "the paper", "642", 643.25, "s");
	ap_verify_add(&s, AP_VERIFY_ORDER, "euler-order", "Euler", "theory", 1, 1.01, 0.1, 0, "");
	ap_verify_junit_cases(&s, &j);
	ck_assert_uint_eq(j.suite.n, 3);
	ck_assert_str_eq(j.suite.name, "verification");
	ck_assert_str_eq(j.cases[0].classname, "apogee.verify.reference");
	ck_assert_str_eq(j.cases[2].classname, "apogee.verify.order");
	ck_assert(!j.cases[0].failed && j.cases[1].failed && !j.cases[2].failed);
	ck_assert_ptr_null(j.cases[0].message);
	ck_assert_str_eq(j.cases[1].message, "expected 642 s, achieved 643.25 (error +1.25, tolerance 1 s)");
	f = open_memstream(&buf, &len);
	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(ap_junit_write(f, "apogee verify", &j.suite, 1), 0);
	fclose(f);
	ck_assert_msg(strstr(buf, "<testsuite name=\"verification\" tests=\"3\" failures=\"1\""), "%s", buf);
	ck_assert_msg(strstr(buf, "<testcase name=\"paper-t-apogee\" classname=\"apogee.verify.reference\""), "%s", buf);
	free(buf);
}
END_TEST

static Suite *verify_suite(void)
{
	Suite *s = suite_create("verify");
	TCase *core = tcase_create("Core"), *atm = tcase_create("Atmosphere"), *checks = tcase_create("Suite");

	tcase_set_timeout(core, 300);
	tcase_add_test(core, test_convergence_orders);
	tcase_add_test(core, test_closed_forms_dopri5);
	tcase_add_test(core, test_constant_density_drag_coast);
	tcase_add_test(core, test_default_vehicle_converged);
	tcase_add_test(atm, test_us1976);
	tcase_add_test(atm, test_log_density_interpolation);
	tcase_add_test(checks, test_suite_judging);
	tcase_add_test(checks, test_suite_printed_digits);
	tcase_add_test(checks, test_suite_closed_forms);
	tcase_add_test(checks, test_suite_orders);
	tcase_add_test(checks, test_suite_us1976);
	tcase_add_test(checks, test_suite_junit_cases);
	suite_add_tcase(s, checks);
	suite_add_tcase(s, core);
	suite_add_tcase(s, atm);
	return s;
}

int main(void)
{
	return tu_run(verify_suite());
}
