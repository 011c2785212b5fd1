/* check_flight.c: the Euler flight against closed forms, its first-order convergence,
 * and the flight's end conditions and trace.
 *
 * The single-stage fixture: payload 20 kg, stage m0 100 kg, mf 20 kg, so the vehicle's
 * mass ratio R = 120/40 = 3; exhaust speed v_e = 20000 N / 8 kg/s = 2500 m/s; t_b = 10 s.
 * Without drag in uniform gravity g:
 *   v_b = v_e ln R - g t_b
 *   h_b = v_e t_b [1 - ln R / (R - 1)] - g t_b^2 / 2
 *   h_apogee = h_b + v_b^2 / (2 g)
 * and in inverse-square gravity the drag-free coast from (r_b, v_b) peaks at
 *   r_a = r_b / (1 - r_b v_b^2 / (2 mu)),  mu = g0 Re^2. */
#include <config.h>

#include <pthread.h>
#include <string.h>
#include <time.h>

#include "accuracy.h"
#include "fastmath.h"
#include "flight.h"
#include "testutil.h"


static void fly(struct tu_model *m, double dt, enum ap_gravity g, struct ap_flight_result *r)
{
	struct ap_flight_opts o;
	struct ap_diag d;

	ap_flight_opts_default(&o);
	o.dt = dt;
	o.drag = 0;
	o.gravity = g;
	ck_assert_msg(ap_flight_run(&m->v, &m->atm, &m->aero, &o, r, NULL, &d) == AP_OK, "%s", d.msg);
}

/* Errors at dt, dt/2, dt/4 must halve with each halving (first order): ratios in
 * [1.8, 2.2]. Steps are powers of two so the burn ends exactly on a step. */
static void assert_first_order(const double err[3])
{
	ck_assert_msg(err[0] > err[1] && err[1] > err[2], "errors do not shrink: %g %g %g", err[0], err[1],
	              err[2]);
	ck_assert_msg(err[0] / err[1] > 1.8 && err[0] / err[1] < 2.2, "order ratio %g", err[0] / err[1]);
	ck_assert_msg(err[1] / err[2] > 1.8 && err[1] / err[2] < 2.2, "order ratio %g", err[1] / err[2]);
}

START_TEST(test_powered_flight_closed_form)
{
	struct tu_model m;
	struct ap_flight_result r;
	double ev[3], eh[3];
	int i;

	tu_model_load(&m, "tests/fixtures/single-stage.ini");
	for (i = 0; i < 3; i++) {
		fly(&m, 1.0 / (64 << i), AP_GRAVITY_UNIFORM, &r);
		tu_assert_abs(r.burnout[0].t, TU_TB, 1e-12);
		ev[i] = fabs(r.burnout[0].v - tu_v_burnout());
		eh[i] = fabs(r.burnout[0].h - tu_h_burnout());
	}
	/* 2500 ln 3 - 98.2 = 2648.33 m/s and 25000 (1 - ln 3 / 2) - 491 = 10,776.35 m by
	 * hand; Euler at dt = 1/256 s is within 0.1 % of both */
	tu_assert_rel(r.burnout[0].v, 2648.3307, 1e-3);
	tu_assert_rel(r.burnout[0].h, 10776.346, 1e-3);
	assert_first_order(ev);
	assert_first_order(eh);
	tu_assert_rel(r.stage_dv[0], r.burnout[0].v, 1e-15);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_uniform_coast_closed_form)
{
	struct tu_model m;
	struct ap_flight_result r;
	double err[3], want = tu_h_burnout() + tu_v_burnout() * tu_v_burnout() / (2 * AP_G0);
	int i;

	tu_model_load(&m, "tests/fixtures/single-stage.ini");
	for (i = 0; i < 3; i++) {
		fly(&m, 1.0 / (64 << i), AP_GRAVITY_UNIFORM, &r);
		err[i] = fabs(r.apogee - want);
	}
	tu_assert_rel(r.apogee, want, 1e-3);
	/* apogee time: t_b + v_b / g */
	tu_assert_rel(r.t_apogee, TU_TB + tu_v_burnout() / AP_G0, 1e-3);
	assert_first_order(err);
	/* without drag nothing stops the fall: it lands, after the apogee */
	ck_assert_int_eq(r.end, AP_END_IMPACT);
	ck_assert(r.t_impact > r.t_apogee);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_inverse_square_coast_energy)
{
	struct tu_model m;
	struct ap_flight_result r;
	const double mu = AP_G0 * AP_RE * AP_RE;
	double err[3], want = 0;
	int i;

	tu_model_load(&m, "tests/fixtures/single-stage.ini");
	for (i = 0; i < 3; i++) {
		double rb, vb;

		fly(&m, 1.0 / (64 << i), AP_GRAVITY_INVERSE_SQUARE, &r);
		rb = AP_RE + r.burnout[0].h;
		vb = r.burnout[0].v;
		want = rb / (1 - rb * vb * vb / (2 * mu)) - AP_RE;
		err[i] = fabs(r.apogee - want);
	}
	tu_assert_rel(r.apogee, want, 1e-4);
	assert_first_order(err);
	/* inverse-square gravity is weaker aloft: higher than the uniform-gravity apogee */
	ck_assert(r.apogee > tu_h_burnout() + tu_v_burnout() * tu_v_burnout() / (2 * AP_G0));
	tu_model_free(&m);
}
END_TEST

START_TEST(test_drag_lowers_apogee)
{
	struct tu_model m;
	struct ap_flight_result with, without;
	struct ap_flight_opts o;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &with, NULL, NULL), AP_OK);
	o.drag = 0;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &without, NULL, NULL), AP_OK);
	ck_assert(without.apogee > with.apogee);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_end_conditions)
{
	struct tu_model m;
	struct ap_flight_result r;
	struct ap_flight_opts o;
	struct ap_diag d;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	o.t_max = 50;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	ck_assert_int_eq(r.end, AP_END_T_MAX);
	tu_assert_abs(r.t_end, 50, 0.011);
	ck_assert(isnan(r.t_impact) && isnan(r.t_karman_down) && isnan(r.burnout[0].t));
	ck_assert(isnan(r.stage_dv[0]));

	/* 1000 t of payload: 627 kN of thrust never lifts 1,024 t */
	ck_assert_int_eq(ap_vehicle_set_payload(&m.v, 1e6, &d), AP_OK);
	o.t_max = INFINITY;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	ck_assert_int_eq(r.end, AP_END_NO_LIFTOFF);
	ck_assert(isnan(r.apogee) && r.h_max == 0); /* no apogee: it never left the pad */

	/* bad options */
	o.dt = 0;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_EINVAL);
	o.dt = NAN;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_EINVAL);
	o.dt = 0.01;
	o.t_max = -1;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_EINVAL);
	tu_model_free(&m);

	tu_model_load(&m, "tests/fixtures/escape.ini");
	o.t_max = INFINITY;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	ck_assert_int_eq(r.end, AP_END_ESCAPE);
	ck_assert(isnan(r.apogee));
	tu_model_free(&m);
}
END_TEST

START_TEST(test_trace)
{
	struct tu_model m;
	struct ap_flight_result r;
	struct ap_flight_opts o;
	struct ap_trace t;
	size_t i, n_coast = 0;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	o.trace_interval = 1.0;
	ap_trace_init(&t);
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, &t, NULL), AP_OK);
	/* one sample a second from t = 0, plus the impact */
	ck_assert_uint_eq(t.n, (size_t)floor(r.t_impact) + 2);
	ck_assert(t.p[0].t == 0 && t.p[0].h == 0 && t.p[0].stage == 1);
	tu_assert_rel(t.p[0].m, ap_vehicle_mass0(&m.v), 1e-12);
	tu_assert_abs(t.p[t.n - 1].t, r.t_impact, 1e-9);
	for (i = 1; i < t.n; i++) {
		ck_assert(t.p[i].t > t.p[i - 1].t);
		ck_assert(t.p[i].m <= t.p[i - 1].m);
		if (t.p[i].stage == 0) {
			/* coasting: payload plus the spent third stage */
			tu_assert_rel(t.p[i].m, m.v.payload + m.v.stage[2].mf, 1e-12);
			n_coast++;
		}
	}
	ck_assert(n_coast > 900);
	/* 10 s into the burn: m0 - mdot_1 * 10 s */
	tu_assert_rel(t.p[10].m, ap_vehicle_mass0(&m.v) - m.v.stage[0].mdot * 10, 1e-9);
	/* the flight with a trace is the flight without one */
	{
		struct ap_flight_result r2;

		ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r2, NULL, NULL), AP_OK);
		ck_assert(r2.apogee == r.apogee && r2.steps == r.steps);
	}
	ap_trace_free(&t);
	ap_trace_free(&t); /* twice is fine */
	tu_model_free(&m);
}
END_TEST

/* Issue 7: a maximum inside a step. Without drag in uniform gravity the descent speed at
 * altitude h is sqrt(2 g0 (H - h)) from the apogee H (closed form from the motor data);
 * Mach = v / sqrt(gamma R T(h)) with T interpolated in the atmosphere table. Its maximum
 * over h (here at the 100 km knot, the coldest point) must be found by every method,
 * also by DOPRI5, whose steps in a drag-free fall are hundreds of seconds long. */
START_TEST(test_interior_mach_max)
{
	static const enum ap_method methods[] = { AP_METHOD_EULER, AP_METHOD_RK4, AP_METHOD_DOPRI5 };
	static const double tol[] = { 2e-4, 1e-7, 1e-7 }; /* Euler's apogee is 200 m low at dt 0.01 s */
	const double mr[3] = { 12, 11, 8 };
	struct tu_model m;
	struct ap_flight_result r;
	struct ap_flight_opts o;
	struct ap_diag d;
	double H, best = 0, h_best = 0, h;
	size_t k;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ck_assert_int_eq(ap_vehicle_set_payload(&m.v, 2000, &d), AP_OK);
	ck_assert_int_eq(ap_vehicle_set_mr(&m.v, mr, 3, &d), AP_OK);
	H = tu_apogee_no_drag_uniform(&m.v);
	/* the maximum of Mach(h): on a 10 m grid and at every knot of the table */
	for (h = 0; h < H; h += 10) {
		double mach = sqrt(2 * AP_G0 * (H - h)) / sqrt(AP_GAMMA * AP_R_AIR * tu_table_lerp(&m.atm.t, AP_ATMOS_TEMP, h));

		if (mach > best)
			best = mach, h_best = h;
	}
	for (k = 0; k < m.atm.t.n && m.atm.t.x[k] < H; k++) {
		h = m.atm.t.x[k];
		if (sqrt(2 * AP_G0 * (H - h)) / sqrt(AP_GAMMA * AP_R_AIR * m.atm.t.y[AP_ATMOS_TEMP][k]) > best)
			best = sqrt(2 * AP_G0 * (H - h)) / sqrt(AP_GAMMA * AP_R_AIR * m.atm.t.y[AP_ATMOS_TEMP][k]), h_best = h;
	}
	tu_assert_abs(h_best, 100e3, 0);
	tu_assert_rel(best, 17.68, 1e-3); /* the figure */
	for (k = 0; k < 3; k++) {
		ap_flight_opts_default(&o);
		o.method = methods[k];
		o.drag = 0;
		o.gravity = AP_GRAVITY_UNIFORM;
		ck_assert_msg(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d) == AP_OK, "%s", d.msg);
		ck_assert_msg(fabs(r.mach_max_down - best) <= tol[k] * best, "%s: descent Mach %.8g, closed form %.8g",
		              ap_method_name(methods[k]), r.mach_max_down, best);
		/* ... at the 100 km knot: when the flight re-enters */
		tu_assert_abs(r.t_mach_max_down, r.t_karman_down, 1e-6);
		tu_assert_abs(r.h_mach_max_down, h_best, 1e-3); /* where the closed form peaks */
		tu_assert_rel(r.apogee, H, tol[k]);
	}
	tu_model_free(&m);
}
END_TEST

/* Issue 7: design loads, ascent and descent apart, for the default flight. */
START_TEST(test_design_loads)
{
	struct tu_model m;
	struct ap_flight_result r;
	struct ap_flight_opts o;
	struct ap_trace tr;
	const struct ap_stage *s1;
	double m_bo, g_bo, hand, rho, v = NAN;
	size_t i;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	o.trace_interval = 0.01;
	ap_trace_init(&tr);
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, &tr, NULL), AP_OK);

	/* the ascent's highest acceleration is at stage 1 burnout, 69.1 s (the catalog): by
	 * hand, thrust over burnout mass less gravity there, less drag (D/m under 0.01 g0 at
	 * 55 km, where q is under 2 kPa) */
	s1 = &m.v.stage[0];
	m_bo = ap_vehicle_mass0(&m.v) - s1->mdot * 69.1;
	g_bo = AP_G0 * pow(AP_RE / (AP_RE + r.burnout[0].h), 2);
	hand = (s1->motor.thrust / m_bo - g_bo) / AP_G0;
	tu_assert_abs(r.t_accel_max_ascent, 69.1, 1e-9);
	ck_assert_msg(r.accel_max_ascent_g0 <= hand && r.accel_max_ascent_g0 > hand - 0.01, "%.6g g0 against %.6g by hand",
	              r.accel_max_ascent_g0, hand);
	tu_assert_abs(r.accel_max_ascent_g0, 5.9, 0.05); /* the "about 5.9 g0" */
	tu_assert_rel(r.h_accel_max_ascent, r.burnout[0].h, 1e-12);

	/* max q on the ascent: 1/2 rho v^2 with rho from the table at the reported altitude
	 * and v from the trace at the reported time; about 100 kPa at about 39 s */
	for (i = 1; i < tr.n; i++)
		if (tr.p[i].t >= r.t_q_max_ascent) {
			double w = (r.t_q_max_ascent - tr.p[i - 1].t) / (tr.p[i].t - tr.p[i - 1].t);

			v = tr.p[i - 1].v + w * (tr.p[i].v - tr.p[i - 1].v);
			break;
		}
	rho = tu_table_lerp(&m.atm.t, AP_ATMOS_RHO, r.h_q_max_ascent);
	tu_assert_rel(r.q_max_ascent, 0.5 * rho * v * v, 1e-5);
	tu_assert_rel(r.q_max_ascent, 100e3, 0.03);
	tu_assert_abs(r.t_q_max_ascent, 39, 1);
	/* no trace point of the ascent has a higher q */
	for (i = 0; i < tr.n && tr.p[i].t < r.t_apogee; i++) {
		double q = 0.5 * tu_table_lerp(&m.atm.t, AP_ATMOS_RHO, tr.p[i].h) * tr.p[i].v * tr.p[i].v;

		ck_assert_msg(q <= r.q_max_ascent * (1 + 1e-9), "q %.8g at %g s above the maximum %.8g", q, tr.p[i].t,
		              r.q_max_ascent);
	}

	/* the descent's are after the apogee, at the ground (no drag table slows it enough):
	 * q = 1/2 rho(0) v_impact^2 with the table's sea-level density */
	ck_assert(r.t_q_max_ascent < r.t_apogee && r.t_accel_max_ascent < r.t_apogee);
	ck_assert(r.t_q_max_descent > r.t_apogee && r.t_accel_max_descent > r.t_apogee);
	tu_assert_rel(r.q_max_descent, 0.5 * m.atm.t.y[AP_ATMOS_RHO][0] * r.v_impact * r.v_impact, 1e-9);
	tu_assert_abs(r.h_q_max_descent, 0, 0);
	ck_assert(r.q_max_descent > r.q_max_ascent && r.accel_max_descent_g0 > r.accel_max_ascent_g0);
	ap_trace_free(&tr);
	tu_model_free(&m);
}
END_TEST

/* Issue 7: an event that did not happen is NAN, not the last state or 0. */
START_TEST(test_not_reached)
{
	struct tu_model m;
	struct ap_flight_result r;
	struct ap_flight_opts o;
	struct ap_diag d;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	o.t_max = 300; /* climbing still: the apogee is at 642 s (the paper) */
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	ck_assert_int_eq(r.end, AP_END_T_MAX);
	ck_assert(isnan(r.apogee) && isnan(r.t_apogee));
	ck_assert(r.h_max > 500e3 && r.t_h_max == r.t_end); /* highest so far: the last state */
	ck_assert(isnan(r.mach_max_down) && isnan(r.t_mach_max_down));
	ck_assert(isnan(r.q_max_descent) && isnan(r.t_q_max_descent) && isnan(r.h_q_max_descent));
	ck_assert(isnan(r.accel_max_descent_g0) && isnan(r.t_accel_max_descent) && isnan(r.h_accel_max_descent));
	ck_assert(isnan(r.t_karman_down) && isnan(r.t_impact) && isnan(r.v_impact));
	ck_assert(!isnan(r.t_karman_up) && !isnan(r.burnout[2].t));
	ck_assert(r.mach_max_up > 8 && r.q_max_ascent > 90e3 && r.accel_max_ascent_g0 > 5);

	o.t_max = 50; /* before the first burnout and the Karman line */
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	ck_assert(isnan(r.apogee) && isnan(r.t_karman_up) && isnan(r.burnout[0].t) && isnan(r.burnout[0].h));
	ck_assert(isnan(r.mach_max_down) && isnan(r.q_max_descent));

	/* never off the pad: no ascent, no apogee; the highest altitude is the pad's */
	o.t_max = INFINITY;
	ck_assert_int_eq(ap_vehicle_set_payload(&m.v, 1e6, &d), AP_OK);
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	ck_assert_int_eq(r.end, AP_END_NO_LIFTOFF);
	ck_assert(isnan(r.apogee) && r.h_max == 0);
	ck_assert(isnan(r.mach_max_up) && isnan(r.q_max_ascent) && isnan(r.accel_max_ascent_g0));
	ck_assert(isnan(r.mach_max_down) && isnan(r.accel_max_descent_g0));
	tu_model_free(&m);
}
END_TEST

/* A flight gets a step budget: the paper's flight needs 119,828 Euler steps (the
 * paper's own count), so a budget of 100,000 stops it by name and one of 119,828 lets it
 * land; a step of 10^-7 s would take 1.2 x 10^10 steps and is estimated so up front. */
START_TEST(test_step_budget)
{
	struct tu_model m;
	struct ap_flight_result r;
	struct ap_flight_opts o;
	struct ap_diag d;
	double steps;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	ck_assert(o.max_steps == AP_FLIGHT_MAX_STEPS && AP_FLIGHT_MAX_STEPS > 100 * 119828ULL);
	o.max_steps = 100000;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_ESIM);
	ck_assert_msg(strstr(d.msg, "budget of 100000 steps (--max-steps)") != NULL, "%s", d.msg);
	o.max_steps = 119829;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	ck_assert(r.steps == 119828 && r.end == AP_END_IMPACT);
	/* the same budget for rk4 and dopri5 (through run_phase) */
	o.method = AP_METHOD_RK4;
	o.max_steps = 1000;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_ESIM);
	o.method = AP_METHOD_DOPRI5;
	o.max_steps = 10;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_ESIM);
	ck_assert_msg(strstr(d.msg, "--max-steps") != NULL, "%s", d.msg);
	/* the estimate: within 1 % of the steps at dt 0.01 s, and 1.2e10 at 1e-7 s */
	ap_flight_opts_default(&o);
	ck_assert_int_eq(ap_flight_estimate(&m.v, &m.atm, &m.aero, &o, &steps, NULL, &d), AP_OK);
	tu_assert_rel(steps, 119828, 1e-2);
	o.dt = 1e-7;
	ck_assert_int_eq(ap_flight_estimate(&m.v, &m.atm, &m.aero, &o, &steps, NULL, &d), AP_OK);
	tu_assert_rel(steps, 1.19828e10, 1e-2);
	tu_model_free(&m);
}
END_TEST

/* Bad numbers that used to fly: a step longer than the flight, a tolerance below what
 * double precision resolves, a trace interval of 1e-300 s, a trace beyond its cap. */
START_TEST(test_flight_limits)
{
	struct tu_model m;
	struct ap_flight_result r;
	struct ap_flight_opts o;
	struct ap_trace t;
	struct ap_diag d;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_trace_init(&t);
	ap_flight_opts_default(&o);
	o.dt = 1e300;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "longer than the flight may last") != NULL, "%s", d.msg);
	o.dt = 1e5; /* shorter than the 10^6 s cap, longer than the flight it makes */
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "longer than the whole flight") != NULL, "%s", d.msg);
	o.dt = 0.5;
	o.t_max = 0.1;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_EINVAL);
	ap_flight_opts_default(&o);
	o.method = AP_METHOD_DOPRI5;
	o.rtol = 1e-300;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "below 1e-14") != NULL, "%s", d.msg);
	o.rtol = AP_FLIGHT_RTOL_MIN; /* the tightest still flies, in a few hundred steps */
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	ck_assert(r.steps < 10000);
	ap_flight_opts_default(&o);
	o.trace_interval = 1e-300;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, &t, &d), AP_EINVAL);
	/* 1e-4 s over a 1,290 s flight is 1.29e7 samples: refused at the cap, not grown */
	o.trace_interval = AP_TRACE_INTERVAL_MIN;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, &t, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "more than 4000000 samples") != NULL, "%s", d.msg);
	ck_assert_uint_le(t.n, AP_TRACE_MAX_POINTS);
	ap_trace_free(&t);
	tu_model_free(&m);
}
END_TEST

/* The cancel flag inside one long flight (dt 1e-6 s: 1.2 x 10^9 steps, a minute of
 * Euler): set by a timer thread 50 ms in, the flight returns AP_ECANCEL within 100 ms. */
static volatile sig_atomic_t cancel_flag;
static double cancel_set_at;

static double mono_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void *cancel_later(void *arg)
{
	struct timespec ts = { 0, 50 * 1000 * 1000 };

	(void)arg;
	nanosleep(&ts, NULL);
	cancel_set_at = mono_now();
	cancel_flag = 1;
	return NULL;
}

START_TEST(test_flight_cancel)
{
	enum ap_method methods[] = { AP_METHOD_EULER, AP_METHOD_RK4 };
	struct tu_model m;
	struct ap_flight_result r;
	struct ap_flight_opts o;
	struct ap_trace t;
	struct ap_diag d;
	pthread_t tid;
	double took;
	size_t i;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_trace_init(&t);
	for (i = 0; i < 3; i++) {
		ap_flight_opts_default(&o);
		o.method = methods[i % 2];
		o.dt = 1e-6;
		o.max_steps = 10000000000ULL;
		o.trace_interval = 0.1;
		o.cancel = &cancel_flag;
		cancel_flag = 0;
		ck_assert_int_eq(pthread_create(&tid, NULL, cancel_later, NULL), 0);
		/* the third run: Euler with a trace, through the general loop */
		ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, i == 2 ? &t : NULL, &d), AP_ECANCEL);
		took = mono_now() - cancel_set_at;
		pthread_join(tid, NULL);
		ck_assert_msg(took < 0.1, "%s took %.3f s to stop", ap_method_name(o.method), took);
		ck_assert_msg(strstr(d.msg, "cancelled at t = ") != NULL, "%s", d.msg);
	}
	ap_trace_free(&t);
	tu_model_free(&m);
}
END_TEST

/* --- thrust curves and back-pressure (issue 9) ---------------------------------------
 *
 * The single-stage fixture with stage 1 given a curve in memory. Every curve below has
 * the constant motor's impulse, 200000 N s, for its 80 kg of propellant: v_e =
 * 200000 / 80 = 2500 m/s, and the mass follows the impulse delivered,
 * m(t) = 120 - 80 I(t) / 200000, from 120 kg at ignition to 40 kg at burnout. */

/* Give stage 1 of 'm' the curve of 'n' points ('t', 'f'), owned by the vehicle (so
 * tu_model_free releases it), and re-time the stage from it. */
static void set_curve(struct tu_model *m, const double *t, const double *f, size_t n)
{
	struct ap_curve *c = calloc(1, sizeof *c);
	double mr = m->v.stage[0].mr;
	struct ap_diag d;

	ck_assert_ptr_nonnull(c);
	ap_curve_init(c);
	ck_assert_msg(ap_curve_set_points(c, t, f, NULL, n, &d) == AP_OK, "%s", d.msg);
	ap_motor_free(&m->v.stage[0].motor);
	m->v.stage[0].motor.curve = c;
	ck_assert_msg(ap_vehicle_set_mr(&m->v, &mr, 1, &d) == AP_OK, "%s", d.msg);
}

/* Fly 'm' without drag with 'method' (dt for euler and rk4; dopri5 at rtol 1e-12) in
 * gravity 'g' until 't_max'; a trace every 0.5 s when 'trace' is not NULL. */
static enum ap_status fly_curve(struct tu_model *m, enum ap_method method, double dt, enum ap_gravity g,
                                double t_max, struct ap_flight_result *r, struct ap_trace *trace,
                                struct ap_diag *d)
{
	struct ap_flight_opts o;

	ap_flight_opts_default(&o);
	o.method = method;
	o.dt = dt;
	o.rtol = 1e-12;
	o.atol = 1e-9;
	o.drag = 0;
	o.gravity = g;
	o.t_max = t_max;
	o.trace_interval = 0.5;
	return ap_flight_run(&m->v, &m->atm, &m->aero, &o, r, trace, d);
}

static const enum ap_method all_methods[] = { AP_METHOD_EULER, AP_METHOD_RK4, AP_METHOD_DOPRI5 };

/* Euler (first order, dt = 1/1024 s) loosely, RK4 and DOPRI5 tightly. */
static double method_tol(enum ap_method m, double loose, double tight)
{
	return m == AP_METHOD_EULER ? loose : tight;
}

/* In vacuum with no gravity every thrust shape gives Tsiolkovsky's burnout speed
 * v_e ln(m0 / mf) = 2500 ln 3: a linear ramp (0 to 40000 N over 10 s), a two-level step
 * (30000 N for 4 s, then 40000/3 N for 6 s) and a triangle (peak 40000 N at 5 s). */
START_TEST(test_tsiolkovsky_any_shape)
{
	static const double ramp_t[] = { 0, 10, 10 }, ramp_f[] = { 0, 40000, 0 };
	static const double step_t[] = { 0, 4, 4, 10, 10 }, step_f[] = { 30000, 30000, 40000.0 / 3, 40000.0 / 3, 0 };
	static const double tri_t[] = { 0, 5, 10 }, tri_f[] = { 0, 40000, 0 };
	const double *ts[] = { ramp_t, step_t, tri_t }, *fs[] = { ramp_f, step_f, tri_f };
	const size_t ns[] = { 3, 5, 3 };
	const double want = 2500 * log(3);
	struct ap_flight_result r;
	struct tu_model m;
	struct ap_diag d;
	size_t shape, k;

	tu_model_load(&m, "tests/fixtures/single-stage.ini");
	for (shape = 0; shape < 3; shape++) {
		set_curve(&m, ts[shape], fs[shape], ns[shape]);
		for (k = 0; k < 3; k++) {
			enum ap_method me = all_methods[k];

			ck_assert_msg(fly_curve(&m, me, 1.0 / (me == AP_METHOD_EULER ? 1024 : 64), AP_GRAVITY_NONE, 12, &r, NULL,
			                        &d) == AP_OK, "%s", d.msg);
			tu_assert_abs(r.burnout[0].t, 10, 1e-12);
			tu_assert_rel(r.burnout[0].v, want, method_tol(me, 1e-3, 1e-10));
			tu_assert_rel(r.budget[0].ideal, want, 1e-14);
			tu_assert_abs(r.budget[0].gravity_loss, 0, 0);
			tu_assert_abs(r.budget[0].pressure_loss, 0, 0);
			tu_assert_rel(r.budget[0].achieved, r.budget[0].ideal, method_tol(me, 1e-3, 1e-10));
		}
		/* a step of 0.3 s does not divide the knots (4 s, 5 s): RK4 steps onto each all the
		 * same, so it keeps its order. A plain RK4 written apart (in Python, a = T/m with
		 * the closed-form mass) gives 5.0e-7 relative for the ramp, which has no knot
		 * inside its burn, and stepping across the knots misses by 4.2e-3 (the step's
		 * jump) and 3.6e-6 (the triangle's peak): 1e-6 tells them apart. */
		ck_assert_msg(fly_curve(&m, AP_METHOD_RK4, 0.3, AP_GRAVITY_NONE, 12, &r, NULL, &d) == AP_OK, "%s", d.msg);
		tu_assert_abs(r.burnout[0].t, 10, 1e-12);
		tu_assert_rel(r.burnout[0].v, want, 1e-6);
	}
	tu_model_free(&m);
}
END_TEST

/* The linear ramp's impulse by hand: I(t) = 4000 t^2 / 2 = 2000 t^2 N s, so the mass is
 * m(t) = 120 - 80 x 2000 t^2 / 200000 = 120 - 0.8 t^2 kg (115 at 2.5 s, 100 at 5 s,
 * 75 at 7.5 s, 40 at 10 s), exactly at any step (closed form), and the thrust 4000 t N. */
START_TEST(test_ramp_impulse_and_mass)
{
	static const double t[] = { 0, 10, 10 }, f[] = { 0, 40000, 0 };
	static const double at[] = { 2.5, 5, 7.5, 10 };
	struct ap_flight_result r;
	struct ap_trace tr;
	struct tu_model m;
	struct ap_diag d;
	size_t i, k, found;

	tu_model_load(&m, "tests/fixtures/single-stage.ini");
	set_curve(&m, t, f, 3);
	for (i = 0; i < 4; i++)
		tu_assert_rel(ap_curve_impulse(m.v.stage[0].motor.curve, at[i], NULL), 2000 * at[i] * at[i], 1e-15);
	for (k = 0; k < 3; k++) {
		ap_trace_init(&tr);
		ck_assert_msg(fly_curve(&m, all_methods[k], 1.0 / 64, AP_GRAVITY_UNIFORM, 11, &r, &tr, &d) == AP_OK, "%s",
		              d.msg);
		for (i = 0, found = 0; i < tr.n; i++) {
			const struct ap_trace_point *p = &tr.p[i];
			size_t j;

			for (j = 0; j < 4; j++)
				if (fabs(p->t - at[j]) < 1e-9 && p->stage == 1) {
					tu_assert_rel(p->m, 120 - 0.8 * at[j] * at[j], 1e-13);
					tu_assert_rel(p->thrust, 4000 * at[j], 1e-12);
					tu_assert_abs(p->drag, 0, 0);
					tu_assert_rel(p->q, 0.5 * p->rho * p->v * p->v, 1e-14);
					found++;
				}
		}
		ck_assert_uint_eq(found, 4);
		ap_trace_free(&tr);
	}
	tu_model_free(&m);
}
END_TEST

/* F(m) = m ln m - m, so that the integral of ln m(t) dt over a piece where the mass falls
 * at the constant rate k from ma to mb is (F(ma) - F(mb)) / k. */
static double m_ln_m(double m)
{
	return m * log(m) - m;
}

/* Uniform gravity, the two-level step curve: v(t) = v_e ln(m0 / m(t)) - g t, and
 * h(t) = v_e [integral of ln(m0 / m) dt] - g t^2 / 2 with the mass falling at 12 kg/s
 * (30000 N x 80 / 200000) from 120 to 72 kg over 4 s, then at 16/3 kg/s to 40 kg over
 * 6 s: two pieces of (t_b - t_a) ln m0 - (F(ma) - F(mb)) / k each. */
START_TEST(test_two_level_step_uniform_gravity)
{
	static const double t[] = { 0, 4, 4, 10, 10 }, f[] = { 30000, 30000, 40000.0 / 3, 40000.0 / 3, 0 };
	const double g = AP_G0, ve = 2500;
	const double vb = ve * log(3) - g * 10;
	const double hb = ve * (4 * log(120.0) - (m_ln_m(120) - m_ln_m(72)) / 12 + 6 * log(120.0) -
	                        (m_ln_m(72) - m_ln_m(40)) / (16.0 / 3)) - g * 100 / 2;
	struct ap_flight_result r;
	struct tu_model m;
	struct ap_diag d;
	size_t k;

	tu_model_load(&m, "tests/fixtures/single-stage.ini");
	set_curve(&m, t, f, 5);
	for (k = 0; k < 3; k++) {
		enum ap_method me = all_methods[k];

		ck_assert_msg(fly_curve(&m, me, 1.0 / (me == AP_METHOD_EULER ? 1024 : 64), AP_GRAVITY_UNIFORM, 20, &r, NULL,
		                        &d) == AP_OK, "%s", d.msg);
		tu_assert_rel(r.burnout[0].v, vb, method_tol(me, 1e-3, 1e-10));
		tu_assert_rel(r.burnout[0].h, hb, method_tol(me, 2e-3, 1e-10));
		tu_assert_rel(r.budget[0].gravity_loss, g * 10, 1e-12);
	}
	tu_model_free(&m);
}
END_TEST

/* An atmosphere of one row in memory: density 1 kg/m^3 and 300 K at every altitude, so
 * the ambient pressure is rho R T = 287.05 x 300 = 86115 Pa everywhere. */
static void one_row_atmosphere(struct ap_atmos *a)
{
	static const double x[] = { 0 }, rho[] = { 1.0 }, temp[] = { 300.0 }, ln_rho[] = { 0.0 };
	const double *cols[] = { rho, temp, ln_rho };
	struct ap_diag d;

	memset(a, 0, sizeof *a);
	a->kind = AP_ATMOS_TABLE;
	ck_assert_msg(ap_table_init(&a->t, x, cols, 3, 1, &d) == AP_OK, "%s", d.msg);
}

/* The single-stage model flying through one_row_atmosphere; its own table is kept in
 * '*saved' for backpressure_model_free. */
static void backpressure_model(struct tu_model *m, struct ap_atmos *saved)
{
	tu_model_load(m, "tests/fixtures/single-stage.ini");
	*saved = m->atm;
	one_row_atmosphere(&m->atm);
}

static void backpressure_model_free(struct tu_model *m, struct ap_atmos *saved)
{
	ap_atmos_free(&m->atm);
	m->atm = *saved;
	tu_model_free(m);
}

/* Back-pressure at a constant 86115 Pa on a 0.05 m^2 exit: 4305.75 N off the constant
 * 20000 N, so the net thrust is 15694.25 N. With the constant mass flow of 8 kg/s the
 * integral of dt / m over the burn is ln(m0 / mf) / mdot = ln 3 / 8, so the pressure
 * loss is 4305.75 ln 3 / 8 m/s and, without gravity and drag, the burnout speed is
 * (20000 - 4305.75) ln 3 / 8. */
START_TEST(test_backpressure_constant_pressure)
{
	const double back = 1.0 * 287.05 * 300 * 0.05, loss = back * log(3) / 8;
	struct ap_flight_result r;
	struct ap_atmos paper;
	struct ap_trace tr;
	struct tu_model m;
	struct ap_diag d;
	size_t k, i;

	backpressure_model(&m, &paper);
	m.v.stage[0].motor.exit_area = 0.05;
	for (k = 0; k < 3; k++) {
		enum ap_method me = all_methods[k];

		ap_trace_init(&tr);
		ck_assert_msg(fly_curve(&m, me, 1.0 / (me == AP_METHOD_EULER ? 1024 : 64), AP_GRAVITY_NONE, 12, &r, &tr,
		                        &d) == AP_OK, "%s", d.msg);
		tu_assert_rel(r.budget[0].pressure_loss, loss, method_tol(me, 1e-3, 1e-10));
		tu_assert_rel(r.budget[0].ideal, 2500 * log(3), 1e-14);
		tu_assert_rel(r.burnout[0].v, (20000 - back) * log(3) / 8, method_tol(me, 1e-3, 1e-10));
		/* the budget closes with the pressure term, to the integrator's accuracy (Euler's
		 * loss integrals are first-order sums) */
		tu_assert_abs(r.budget[0].ideal - r.budget[0].gravity_loss - r.budget[0].drag_loss -
		              r.budget[0].pressure_loss - r.budget[0].achieved, 0, method_tol(me, 0.5, 1e-9));
		tu_assert_rel(r.backpressure[0].p_ignition, 86115, 1e-14);
		tu_assert_rel(r.backpressure[0].back_ignition, back, 1e-14);
		ck_assert_int_eq(r.backpressure[0].clamped, 0);
		for (i = 0; i < tr.n; i++)
			if (tr.p[i].stage == 1)
				tu_assert_rel(tr.p[i].thrust, 20000 - back, 1e-14);
			else
				tu_assert_abs(tr.p[i].thrust, 0, 0);
		ap_trace_free(&tr);
	}
	backpressure_model_free(&m, &paper);
}
END_TEST

/* A curve that dips below the back-pressure mid-burn: 86115 Pa on 0.1 m^2 is 8611.5 N
 * against a thrust rising to 40000 N at 1 s, falling to 1000 N at 5 s and rising to
 * 40000 N at 9 s (to 0 at 10 s). By hand: clamped from ignition until 40000 t = 8611.5,
 * t = 0.2152875 s; clamped again from 40000 - 9750 (t - 1) = 8611.5, t = 4.2193333 s,
 * until 1000 + 9750 (t - 5) = 8611.5, t = 5.7806667 s. */
START_TEST(test_backpressure_dip)
{
	static const double t[] = { 0, 1, 5, 9, 10 }, f[] = { 0, 40000, 1000, 40000, 0 };
	struct ap_flight_result r;
	struct ap_atmos paper;
	struct tu_model m;
	struct ap_diag d;
	size_t k;

	backpressure_model(&m, &paper);
	set_curve(&m, t, f, 5);
	m.v.stage[0].motor.exit_area = 0.1;
	for (k = 0; k < 3; k++) {
		enum ap_method me = all_methods[k];
		const double tol = me == AP_METHOD_EULER ? 2e-3 : 1e-7;

		ck_assert_msg(fly_curve(&m, me, 1.0 / (me == AP_METHOD_EULER ? 1024 : 64), AP_GRAVITY_NONE, 12, &r, NULL,
		                        &d) == AP_OK, "%s", d.msg);
		ck_assert_int_eq(r.backpressure[0].at_ignition, 1);
		tu_assert_abs(r.backpressure[0].t_positive, 8611.5 / 40000, tol);
		ck_assert_int_eq(r.backpressure[0].later, 1);
		tu_assert_abs(r.backpressure[0].t_later, 1 + (40000 - 8611.5) / 9750, tol);
		tu_assert_abs(r.backpressure[0].t_later_end, 5 + (8611.5 - 1000) / 9750, tol);
	}
	backpressure_model_free(&m, &paper);
}
END_TEST

/* A stage whose back-pressure force at ignition is at least its peak vacuum thrust
 * cannot push: 86115 Pa on 0.3 m^2 is 25834.5 N against 20000 N. And a ramp that starts
 * below the back-pressure (4000 t N against 4305.75 N) is clamped at 0 from ignition
 * (past 5 % of its 40000 N peak at 0.5 s) until t = 4305.75 / 4000 = 1.0764375 s, still on
 * the pad (no gravity: it waits there until the thrust wins). */
START_TEST(test_backpressure_ignition)
{
	static const double t[] = { 0, 10, 10 }, f[] = { 0, 40000, 0 };
	struct ap_flight_result r;
	struct ap_atmos paper;
	struct tu_model m;
	struct ap_diag d;
	size_t k;

	backpressure_model(&m, &paper);
	m.v.stage[0].motor.exit_area = 0.3;
	ck_assert_int_eq(fly_curve(&m, AP_METHOD_RK4, 0.01, AP_GRAVITY_NONE, 12, &r, NULL, &d), AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "stage 1 cannot push") && strstr(d.msg, "25834.5 N") && strstr(d.msg, "20000 N") &&
	              strstr(d.msg, "altitude 0.000 km") && strstr(d.msg, "86115 Pa"), "%s", d.msg);
	set_curve(&m, t, f, 3);
	m.v.stage[0].motor.exit_area = 0.05;
	for (k = 0; k < 3; k++) {
		enum ap_method me = all_methods[k];

		ck_assert_msg(fly_curve(&m, me, 1.0 / (me == AP_METHOD_EULER ? 1024 : 64), AP_GRAVITY_NONE, 12, &r, NULL,
		                        &d) == AP_OK, "%s", d.msg);
		ck_assert_int_eq(r.backpressure[0].clamped, 1);
		ck_assert_int_eq(r.backpressure[0].at_ignition, 1);
		tu_assert_abs(r.backpressure[0].vac_ignition, 0, 0);
		tu_assert_abs(r.backpressure[0].t_positive, 4305.75 / 4000, 1e-9);
		tu_assert_abs(r.backpressure[0].h_positive, 0, 1e-9);
		/* the clamp's end is a kink no step lands on: closes to a few 1e-8 m/s */
		tu_assert_abs(r.budget[0].ideal - r.budget[0].pressure_loss - r.budget[0].achieved, 0,
		              method_tol(me, 5.0, 1e-6));
	}
	/* no exit area: nothing recorded */
	m.v.stage[0].motor.exit_area = 0;
	ck_assert_msg(fly_curve(&m, AP_METHOD_RK4, 1.0 / 64, AP_GRAVITY_NONE, 12, &r, NULL, &d) == AP_OK, "%s", d.msg);
	ck_assert_int_eq(r.backpressure[0].clamped, 0);
	ck_assert(isnan(r.backpressure[0].p_ignition) && isnan(r.backpressure[0].t_positive));
	backpressure_model_free(&m, &paper);
}
END_TEST

/* The example vehicle (assumed nozzle exits, illustrative shaped curves) in the paper's
 * atmosphere with drag and inverse-square gravity: each stage's budget closes,
 * ideal - gravity - drag - pressure = achieved, to DOPRI5's accuracy; the ideal is
 * v_e ln(m0 / mf) with v_e = I_total / m_prop from the curve. */
START_TEST(test_budget_closes_with_pressure)
{
	struct ap_flight_opts o;
	struct ap_flight_result r;
	struct tu_model m;
	struct ap_diag d;
	double above = 0;
	size_t i;

	tu_model_load(&m, "data/vehicles/pegasus-xl-nozzles.ini");
	ap_flight_opts_default(&o);
	o.method = AP_METHOD_DOPRI5;
	o.rtol = 1e-11;
	o.atol = 1e-8;
	ck_assert_msg(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d) == AP_OK, "%s", d.msg);
	above = ap_vehicle_mass0(&m.v);
	for (i = 0; i < m.v.nstages; i++) {
		const struct ap_stage *s = &m.v.stage[i];
		const struct ap_dv_budget *b = &r.budget[i];

		tu_assert_rel(b->ideal, s->motor.curve->total_impulse / s->motor.m_prop *
		              log(above / (above - s->motor.m_prop)), 1e-14);
		tu_assert_abs(b->ideal - b->gravity_loss - b->drag_loss - b->pressure_loss - b->achieved, 0, 1e-5);
		ck_assert(b->pressure_loss > 0);
		above -= s->m0;
	}
	ck_assert(r.budget[0].pressure_loss > 50); /* 101 kPa on 0.785 m^2 at lift-off */
	tu_model_free(&m);
}
END_TEST

/* Issue 10: RK4 and DOPRI5 end their steps on the table knots (the right-hand side's
 * kinks), so DOPRI5's apogee error on the paper's vehicle falls with the tolerance. The
 * reference is an independent method, RK4 at dt 0.001 s; DOPRI5 at rtol 1e-12 must
 * agree with it to 0.1 mm (two methods, one answer). rtol 1e-6..1e-11 with atol = rtol
 * 1e-3: each within 1 m and each decade's error below the previous one's; the defaults
 * (rtol 1e-9) within 1 m. (1e-5, a hundred thousand times the apogee's 1 m, is not held
 * to 1 m: there the error is the luck of where the knots put the steps.) The
 * maxima found on the way (Mach and dynamic pressure at kinks and inside steps) agree
 * with the reference's to 1e-5. */
START_TEST(test_dopri5_error_falls_with_tolerance)
{
	struct tu_model m;
	struct ap_flight_result ref, r;
	struct ap_flight_opts o;
	struct ap_diag d;
	double rtol, err, prev = INFINITY;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	o.method = AP_METHOD_RK4;
	o.dt = 0.001;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &ref, NULL, &d), AP_OK);
	tu_assert_rel(ref.apogee, 1145320.5, 1e-6); /* MODEL.md: the converged 1,145.3205 km */
	ap_flight_opts_default(&o);
	o.method = AP_METHOD_DOPRI5;
	o.rtol = 1e-12, o.atol = 1e-15;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	tu_assert_abs(r.apogee, ref.apogee, 1e-4);
	for (rtol = 1e-6; rtol > 0.5e-11; rtol /= 10) {
		o.rtol = rtol, o.atol = rtol * 1e-3;
		ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
		err = fabs(r.apogee - ref.apogee);
		ck_assert_msg(err < 1, "rtol %g: apogee off by %g m", rtol, err);
		ck_assert_msg(err < prev, "rtol %g: apogee off by %g m, not below %g m", rtol, err, prev);
		prev = err;
		tu_assert_rel(r.mach_max_up, ref.mach_max_up, 1e-5);
		tu_assert_rel(r.mach_max_down, ref.mach_max_down, 1e-5);
		tu_assert_rel(r.q_max_ascent, ref.q_max_ascent, 1e-5);
		tu_assert_rel(r.accel_max_ascent_g0, ref.accel_max_ascent_g0, 1e-5);
	}
	/* atol = rtol, the bench's ladder by half decades from 1e-3 to 1e-11: the error falls
	 * decade by decade, is within 1 m from 1e-5, and from 1e-6 on falls at least tenfold
	 * over every two decades: no plateau (a step that lands on a knot flies one side's
	 * segment throughout, holds_pin, and a predicted landing is moved onto the knot,
	 * land_on_knot: without them the error sat at 0.29-0.40 m from rtol 1e-6 to 1e-7 and
	 * at 2 mm from 1e-9 to 3e-11, whatever the tolerance) */
	{
		double e[17];
		int i;

		for (i = 0; i < 17; i++) {
			o.rtol = o.atol = pow(10.0, -3.0 - 0.5 * i);
			o.until = AP_UNTIL_APOGEE;
			ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
			e[i] = fabs(r.apogee - ref.apogee);
			if (i >= 4)
				ck_assert_msg(e[i] < 1, "atol = rtol %g: apogee off by %g m", o.rtol, e[i]);
			if (i >= 2 && i % 2 == 0)
				ck_assert_msg(e[i] < e[i - 2], "atol = rtol %g: apogee off by %g m, a decade looser %g m",
				              o.rtol, e[i], e[i - 2]);
			if (i >= 10)
				ck_assert_msg(e[i] < e[i - 4] / 10, "atol = rtol %g: apogee off by %g m, two decades looser %g m",
				              o.rtol, e[i], e[i - 4]);
		}
	}
	ap_flight_opts_default(&o);
	o.method = AP_METHOD_DOPRI5;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	ck_assert_msg(fabs(r.apogee - ref.apogee) < 1, "defaults: apogee off by %g m", r.apogee - ref.apogee);
	/* RK4 lands on the knots too: at dt 0.05 s it is within 1 mm of the reference */
	ap_flight_opts_default(&o);
	o.method = AP_METHOD_RK4;
	o.dt = 0.05;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	tu_assert_abs(r.apogee, ref.apogee, 1e-3);
	tu_model_free(&m);
}
END_TEST

/* The kinks of a vehicle with nozzles and shaped curves are step boundaries: the clamp of
 * the net thrust at 0 (back-pressure above a curve's tail) and the liftoff off the pad
 * (its thrust starts below its weight). Then RK4 is fourth order there: its apogees at
 * dt 0.001, 0.0008 and 0.0005 s agree to 1e-6 m (with a kink inside a step they differed
 * by up to 2.4e-4 m, and converged to first order), and DOPRI5 at rtol 1e-10 agrees with
 * them to 1e-4 m (it sat 0.5-0.8 m off from rtol 3.2e-6 to 1e-7). Two methods, one answer. */
START_TEST(test_nozzle_kinks_are_boundaries)
{
	static const double dts[3] = { 0.001, 0.0008, 0.0005 };
	struct tu_model m;
	struct ap_flight_result r;
	struct ap_flight_opts o;
	struct ap_diag d;
	double a[3];
	int i;

	tu_model_load(&m, "data/vehicles/pegasus-xl-nozzles.ini");
	for (i = 0; i < 3; i++) {
		ap_flight_opts_default(&o);
		o.method = AP_METHOD_RK4;
		o.dt = dts[i];
		o.until = AP_UNTIL_APOGEE;
		ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
		a[i] = r.apogee;
	}
	tu_assert_abs(a[1], a[0], 1e-6);
	tu_assert_abs(a[2], a[0], 1e-6);
	ap_flight_opts_default(&o);
	o.method = AP_METHOD_DOPRI5;
	o.rtol = o.atol = 1e-10;
	o.until = AP_UNTIL_APOGEE;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	tu_assert_abs(r.apogee, a[0], 1e-4);
	tu_model_free(&m);
}
END_TEST

/* On the 1976 standard a landing on a band edge integrates one smooth piece although the
 * step starts several of its (smoothly joined) knots back: DOPRI5's apogee error against
 * RK4 at dt 0.001 s (its own uncertainty 1e-7 m: dt 0.0005 s) falls every decade of the
 * tolerance from rtol 1e-6 to 1e-12 (atol = rtol). Before, a step landing on a band edge
 * from two knots back held no segment and its last stages saw the next band's slopes
 * (2e-5 m/s at 11 km from rtol 3e-5 to 3e-8), and the table's 7-digit base pressures
 * stepped the density at the edges: 5.3e-4 m at rtol 1e-11 against 1.6e-4 at 1e-10, 5e-4
 * at 1e-12. */
START_TEST(test_us1976_error_falls)
{
	struct tu_model m;
	struct ap_atmos us;
	struct ap_flight_result r;
	struct ap_flight_opts o;
	struct ap_diag d;
	double ref, last = INFINITY, tol;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ck_assert_msg(ap_atmos_load_us1976(&us, tu_path("data"), &d) == AP_OK, "%s", d.msg);
	ap_flight_opts_default(&o);
	o.method = AP_METHOD_RK4;
	o.dt = 0.001;
	o.until = AP_UNTIL_APOGEE;
	ck_assert_int_eq(ap_flight_run(&m.v, &us, &m.aero, &o, &r, NULL, &d), AP_OK);
	ref = r.apogee;
	for (tol = 1e-6; tol > 5e-13; tol *= 0.1) {
		double e;

		ap_flight_opts_default(&o);
		o.method = AP_METHOD_DOPRI5;
		o.rtol = o.atol = tol;
		o.until = AP_UNTIL_APOGEE;
		ck_assert_int_eq(ap_flight_run(&m.v, &us, &m.aero, &o, &r, NULL, &d), AP_OK);
		e = fabs(r.apogee - ref);
		ck_assert_msg(e < last, "rtol %.0e: apogee error %.3g m, not below %.3g m at ten times the tolerance", tol,
		              e, last);
		last = e;
	}
	ap_atmos_free(&us);
	tu_model_free(&m);
}
END_TEST

/* Knot stepping never touches the paper's Euler: its fixed steps land only on the
 * burnouts (MODEL.md: 69.1, 69.7 and 67.7 s of burn), so the step count is the burns'
 * and the coast's step counts at dt 0.01 s and nothing more; the fast path (no trace)
 * and the generic one (a trace) agree to the bit; the apogee is the paper's 1,145.138 km. */
START_TEST(test_euler_steps_only_on_burnouts)
{
	struct tu_model m;
	struct ap_flight_result r, rt;
	struct ap_flight_opts o;
	struct ap_trace tr;
	struct ap_diag d;
	unsigned long long n;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
	n = 6910 + 6970 + 6770 + (unsigned long long)ceil((r.t_impact - (69.1 + 69.7 + 67.7)) / 0.01);
	ck_assert_msg(r.steps == n, "%llu Euler steps, %llu on the burnouts' grid", r.steps, n);
	tu_assert_abs(r.apogee, 1145138, 1); /* MODEL.md: the paper's Euler gives 1,145.138 km */
	ap_trace_init(&tr);
	o.trace_interval = 1.0;
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &rt, &tr, &d), AP_OK);
	ck_assert(rt.steps == r.steps && rt.apogee == r.apogee && rt.t_apogee == r.t_apogee);
	ck_assert(rt.t_impact == r.t_impact);
	ck_assert(rt.mach_max_up == r.mach_max_up && rt.mach_max_down == r.mach_max_down);
	ap_trace_free(&tr);
	tu_model_free(&m);
}
END_TEST

/* Every specialisation of the Euler fast path (no trace: run_phase_euler) against the
 * generic step loop (a trace: run_phase), to the bit in every event and maximum: a held
 * linear table, the 1976 standard's knots and a hunted log-density table; steps that
 * divide the burns and steps that do not (the last one of each piece cut short); the
 * nozzle vehicle's shaped curves; until impact and until the apogee. The evaluation
 * count too: the two paths do the same work (the trace's own evaluations are output and
 * not counted), so a report that shows both (fly and converge) shows one number. */
START_TEST(test_euler_fast_generic_same_bits)
{
	static const struct {
		const char *vehicle;
		int atm; /* 0 the paper's table, 1 the 1976 standard, 2 the table with log density */
		double dt;
		int until_apogee;
	} cases[] = {
		{ "data/vehicles/pegasus-xl.ini", 0, 0.01, 0 },   { "data/vehicles/pegasus-xl.ini", 0, 0.037, 0 },
		{ "data/vehicles/pegasus-xl.ini", 1, 0.02, 0 },   { "data/vehicles/pegasus-xl.ini", 2, 0.05, 0 },
		{ "data/vehicles/pegasus-xl.ini", 0, 0.01, 1 },   { "data/vehicles/pegasus-xl-nozzles.ini", 0, 0.1, 0 },
	};
	struct ap_atmos us;
	struct ap_diag d;
	size_t ci, i;

	ck_assert_msg(ap_atmos_load_us1976(&us, tu_path("data"), &d) == AP_OK, "%s", d.msg);
	for (ci = 0; ci < sizeof cases / sizeof cases[0]; ci++) {
		struct tu_model m;
		struct ap_flight_result r, rt;
		struct ap_flight_opts o;
		struct ap_trace tr;
		const struct ap_atmos *atm;

		tu_model_load(&m, cases[ci].vehicle);
		if (cases[ci].atm == 2)
			ck_assert_int_eq(ap_atmos_set_log_density(&m.atm, 1, &d), AP_OK);
		atm = cases[ci].atm == 1 ? &us : &m.atm;
		ap_flight_opts_default(&o);
		o.dt = cases[ci].dt;
		o.until = cases[ci].until_apogee ? AP_UNTIL_APOGEE : AP_UNTIL_IMPACT;
		ck_assert_int_eq(ap_flight_run(&m.v, atm, &m.aero, &o, &r, NULL, &d), AP_OK);
		ap_trace_init(&tr);
		o.trace_interval = 1.0;
		ck_assert_int_eq(ap_flight_run(&m.v, atm, &m.aero, &o, &rt, &tr, &d), AP_OK);
#define SAME(f) ck_assert_msg(memcmp(&r.f, &rt.f, sizeof r.f) == 0, "case %zu: %s differs", ci, #f)
		SAME(steps), SAME(rhs_evals), SAME(end), SAME(apogee), SAME(t_apogee), SAME(h_max), SAME(t_h_max);
		SAME(t_karman_up), SAME(t_karman_down), SAME(t_impact), SAME(v_impact);
		SAME(mach_max_up), SAME(t_mach_max_up), SAME(h_mach_max_up);
		SAME(mach_max_down), SAME(t_mach_max_down), SAME(h_mach_max_down);
		SAME(q_max_ascent), SAME(t_q_max_ascent), SAME(h_q_max_ascent);
		SAME(q_max_descent), SAME(t_q_max_descent), SAME(h_q_max_descent);
		SAME(accel_max_ascent_g0), SAME(t_accel_max_ascent), SAME(h_accel_max_ascent);
		SAME(accel_max_descent_g0), SAME(t_accel_max_descent), SAME(h_accel_max_descent);
		for (i = 0; i < m.v.nstages; i++)
			SAME(burnout[i]), SAME(budget[i]), SAME(stage_dv[i]);
#undef SAME
		if (cases[ci].until_apogee) /* flight.h: no maxima tracked, on either path */
			ck_assert(isnan(r.mach_max_up) && isnan(r.q_max_ascent) && isnan(r.accel_max_ascent_g0));
		ap_trace_free(&tr);
		tu_model_free(&m);
	}
	ap_atmos_free(&us);
}
END_TEST

/* The sweeps' fast path, AP_UNTIL_APOGEE (h and v alone, no maxima, no losses, stopping
 * at the apogee), is the whole flight's arithmetic for h and v: its apogee, its time and
 * every burnout agree with the whole flight's to the bit, for DOPRI5 at several
 * tolerances and RK4, on the paper's vehicle and on one with shaped thrust curves and
 * back-pressure (pieces of every kind); the events after the apogee and the maxima are
 * NAN, the losses too. */
START_TEST(test_until_apogee_same_bits)
{
	static const char *const vehicles[2] = { "data/vehicles/pegasus-xl.ini", "data/vehicles/pegasus-xl-nozzles.ini" };
	static const double rtols[3] = { 1e-5, 1e-9, 1e-12 };
	struct tu_model m;
	struct ap_flight_result w, a;
	struct ap_flight_opts o;
	struct ap_diag d;
	int vi, k, method;
	size_t i;

	for (vi = 0; vi < 2; vi++) {
		tu_model_load(&m, vehicles[vi]);
		for (method = 0; method < 2; method++)
			for (k = 0; k < (method ? 1 : 3); k++) {
				ap_flight_opts_default(&o);
				o.method = method ? AP_METHOD_RK4 : AP_METHOD_DOPRI5;
				o.dt = 0.1;
				o.rtol = rtols[k], o.atol = rtols[k];
				ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &w, NULL, &d), AP_OK);
				o.until = AP_UNTIL_APOGEE;
				ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &a, NULL, &d), AP_OK);
				ck_assert_msg(a.apogee == w.apogee && a.t_apogee == w.t_apogee,
				              "%s %s rtol %g: apogee %.17g at %.17g s, the whole flight's %.17g at %.17g s",
				              vehicles[vi], ap_method_name(o.method), o.rtol, a.apogee, a.t_apogee, w.apogee,
				              w.t_apogee);
				ck_assert_int_eq(a.end, AP_END_APOGEE);
				ck_assert(a.t_end == a.t_apogee && a.h_max == w.h_max);
				for (i = 0; i < m.v.nstages; i++) {
					ck_assert(a.burnout[i].t == w.burnout[i].t && a.burnout[i].h == w.burnout[i].h &&
					          a.burnout[i].v == w.burnout[i].v);
					ck_assert(a.budget[i].ideal == w.budget[i].ideal && isnan(a.budget[i].drag_loss));
				}
				ck_assert(isnan(a.t_impact) && isnan(a.mach_max_up) && isnan(a.q_max_ascent) &&
				          isnan(a.accel_max_descent_g0));
				ck_assert_msg(a.rhs_evals < w.rhs_evals, "%llu evaluations to the apogee, %llu in all",
				              a.rhs_evals, w.rhs_evals);
			}
		tu_model_free(&m);
	}
}
END_TEST

/* The step-size controller's err^(-1/5) without libm (fastmath.h) against pow: to 1e-10
 * over the range the controller uses it, and exactly where the answer is a power of 2. */
START_TEST(test_pow_m02)
{
	double x, worst = 0;

	for (x = 1.9e-4; x < 1846; x *= 1.0001) {
		double r = fabs(ap_pow_m02(x) / pow(x, -0.2) - 1);

		if (r > worst)
			worst = r;
	}
	ck_assert_msg(worst < 1e-10, "ap_pow_m02 off pow by %g", worst);
	ck_assert(ap_pow_m02(1) == 1 && ap_pow_m02(32) == 0.5 && ap_pow_m02(1.0 / 32) == 2);
	ck_assert(ap_pow_m02(1024) == 0.25);
}
END_TEST

/* ap_flight_tolerances_for: the tolerances it picks put the apogee within the target of
 * an independent converged reference (RK4 at dt 0.001 s, the whole flight): 1 m and 1 mm
 * on the paper's vehicle and with a 1000 kg payload (a 3,365 km apogee, a longer coast);
 * and the cases review found its first rule (stop where two neighbouring tolerances
 * agree to half the target) getting wrong, where the error stays level over a decade:
 * 0.1 m in uniform gravity and at half mass fractions, 1 m and 0.1 m on the vehicle with
 * shaped thrust curves and back-pressure, 1 mm in the 1976 standard. A tighter target
 * never gets a looser tolerance; a target that is not a positive distance is refused. */
START_TEST(test_tolerances_for_accuracy)
{
	static const struct {
		const char *vehicle;
		double payload;            /* kg, 0: the vehicle's */
		const char *mr;            /* NULL: the vehicle's */
		enum ap_gravity gravity;
		int us1976;
		double target[2];          /* m; 0: none */
	} cases[] = {
		{ "data/vehicles/pegasus-xl.ini", 0, NULL, AP_GRAVITY_INVERSE_SQUARE, 0, { 1.0, 1e-3 } },
		{ "data/vehicles/pegasus-xl.ini", 1000, NULL, AP_GRAVITY_INVERSE_SQUARE, 0, { 1.0, 1e-3 } },
		{ "data/vehicles/pegasus-xl.ini", 0, NULL, AP_GRAVITY_UNIFORM, 0, { 0.1, 0 } },
		{ "data/vehicles/pegasus-xl.ini", 0, "half,half,half", AP_GRAVITY_INVERSE_SQUARE, 0, { 0.1, 0 } },
		{ "data/vehicles/pegasus-xl-nozzles.ini", 0, NULL, AP_GRAVITY_INVERSE_SQUARE, 0, { 1.0, 0.1 } },
		{ "data/vehicles/pegasus-xl.ini", 0, NULL, AP_GRAVITY_INVERSE_SQUARE, 1, { 1e-3, 0 } },
	};
	struct tu_model m;
	struct ap_atmos us;
	struct ap_flight_result ref, r;
	struct ap_flight_opts o;
	struct ap_accuracy a[2];
	struct ap_diag d;
	size_t ci;
	int k;

	ck_assert_msg(ap_atmos_load_us1976(&us, tu_path("data"), &d) == AP_OK, "%s", d.msg);
	for (ci = 0; ci < sizeof cases / sizeof cases[0]; ci++) {
		const struct ap_atmos *atm;

		tu_model_load(&m, cases[ci].vehicle);
		atm = cases[ci].us1976 ? &us : &m.atm;
		if (cases[ci].payload > 0)
			ck_assert_int_eq(ap_vehicle_set_payload(&m.v, cases[ci].payload, &d), AP_OK);
		if (cases[ci].mr)
			ck_assert_int_eq(ap_vehicle_set_mr_text(&m.v, cases[ci].mr, &d), AP_OK);
		ap_flight_opts_default(&o);
		o.method = AP_METHOD_RK4;
		o.dt = 0.001;
		o.gravity = cases[ci].gravity;
		ck_assert_int_eq(ap_flight_run(&m.v, atm, &m.aero, &o, &ref, NULL, &d), AP_OK);
		for (k = 0; k < 2 && cases[ci].target[k] > 0; k++) {
			ap_flight_opts_default(&o);
			o.gravity = cases[ci].gravity;
			ck_assert_int_eq(ap_flight_tolerances_for(&m.v, atm, &m.aero, &o, cases[ci].target[k], &a[k], &d),
			                 AP_OK);
			ck_assert(a[k].estimate <= cases[ci].target[k] / AP_ACCURACY_MARGIN && a[k].flights >= 2);
			o.method = AP_METHOD_DOPRI5;
			o.rtol = a[k].rtol, o.atol = a[k].atol;
			ck_assert_int_eq(ap_flight_run(&m.v, atm, &m.aero, &o, &r, NULL, &d), AP_OK);
			ck_assert_msg(fabs(r.apogee - ref.apogee) <= cases[ci].target[k], "case %zu, %g m: rtol %g gives %g m off",
			              ci, cases[ci].target[k], a[k].rtol, r.apogee - ref.apogee);
		}
		if (k == 2)
			ck_assert(a[1].rtol <= a[0].rtol);
		tu_model_free(&m);
	}
	ap_atmos_free(&us);
	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	ck_assert_int_eq(ap_flight_tolerances_for(&m.v, &m.atm, &m.aero, &o, 0, &a[0], &d), AP_EINVAL);
	ck_assert_int_eq(ap_flight_tolerances_for(&m.v, &m.atm, &m.aero, &o, NAN, &a[0], &d), AP_EINVAL);
	o.gravity = AP_GRAVITY_NONE; /* no apogee before the time cap */
	ck_assert_int_eq(ap_flight_tolerances_for(&m.v, &m.atm, &m.aero, &o, 1, &a[0], &d), AP_EINVAL);
	tu_model_free(&m);
}
END_TEST

static Suite *flight_suite(void)
{
	Suite *s = suite_create("flight");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_add_test(core, test_powered_flight_closed_form);
	tcase_add_test(core, test_uniform_coast_closed_form);
	tcase_add_test(core, test_inverse_square_coast_energy);
	tcase_add_test(core, test_drag_lowers_apogee);
	tcase_add_test(core, test_trace);
	tcase_add_test(core, test_interior_mach_max);
	tcase_add_test(core, test_design_loads);
	tcase_add_test(core, test_tsiolkovsky_any_shape);
	tcase_add_test(core, test_ramp_impulse_and_mass);
	tcase_add_test(core, test_two_level_step_uniform_gravity);
	tcase_add_test(core, test_backpressure_constant_pressure);
	tcase_add_test(core, test_backpressure_ignition);
	tcase_add_test(core, test_backpressure_dip);
	tcase_add_test(core, test_budget_closes_with_pressure);
	tcase_add_test(core, test_dopri5_error_falls_with_tolerance);
	tcase_add_test(core, test_nozzle_kinks_are_boundaries);
	tcase_add_test(core, test_euler_steps_only_on_burnouts);
	tcase_add_test(core, test_euler_fast_generic_same_bits);
	tcase_add_test(core, test_until_apogee_same_bits);
	tcase_add_test(core, test_pow_m02);
	tcase_add_test(core, test_tolerances_for_accuracy);
	tcase_add_test(core, test_us1976_error_falls);
	tcase_add_test(limits, test_not_reached);
	tcase_add_test(limits, test_end_conditions);
	tcase_add_test(limits, test_step_budget);
	tcase_add_test(limits, test_flight_limits);
	tcase_add_test(limits, test_flight_cancel);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(flight_suite());
}
