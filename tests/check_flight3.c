/* check_flight3.c: the 3-DOF flight against outside values: the 1-D model's numbers for
 * a vertical launch, two-body closed forms (energy, angular momentum, a circular orbit,
 * vis-viva's apogee), the rotating Earth (rest on the ground, omega Re at the equator),
 * the terminal speed sqrt(2 m g / (rho Cd A)) and the methods' measured orders. */
#include <config.h>

#include <math.h>
#include <string.h>

#include "flight3.h"
#include "geo.h"
#include "testutil.h"

#define OMEGA_EARTH 7.292115e-5

static struct ap_flight_opts opts_for(enum ap_method m)
{
	struct ap_flight_opts o;

	ap_flight_opts_default(&o);
	o.method = m;
	if (m == AP_METHOD_DOPRI5)
		o.rtol = 1e-12, o.atol = 1e-9;
	return o;
}

/* A vehicle of no stages: an inert body of 'mass' kg and reference area 'area' m^2. */
static void body(struct ap_vehicle *v, double mass, double area)
{
	memset(v, 0, sizeof *v);
	strcpy(v->name, "test body");
	v->payload = mass;
	v->ref_area = area;
	v->nstages = 0;
	v->launch.set = 1;
	v->launch.mach = NAN;
	v->launch.flight_path_angle_deg = 90;
}

START_TEST(test_vertical_launch_is_the_1d_flight)
{
	/* the paper's vehicle flown vertically from the ground of a still planet: the 1-D
	 * model's apogee within 1e-9 of it (relative), for each method */
	const enum ap_method methods[3] = { AP_METHOD_EULER, AP_METHOD_RK4, AP_METHOD_DOPRI5 };
	struct tu_model m;
	int i;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	for (i = 0; i < 3; i++) {
		struct ap_flight_opts o = opts_for(methods[i]);
		struct ap_flight_result r1, r3;
		struct ap_diag d = { "" };

		ck_assert_msg(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r1, NULL, &d) == AP_OK, "%s", d.msg);
		ck_assert_msg(ap_flight3_run(&m.v, &m.atm, &m.aero, &o, &r3, NULL, &d) == AP_OK, "%s", d.msg);
		tu_assert_rel(r3.apogee, r1.apogee, 1e-9);
		/* Euler's 1-D apogee is its step's (the paper's), the 3-DOF one's is between steps */
		tu_assert_abs(r3.t_apogee, r1.t_apogee, methods[i] == AP_METHOD_EULER ? o.dt : 1e-6);
		tu_assert_rel(r3.burnout[2].v, r1.burnout[2].v, 1e-9);
		tu_assert_rel(r3.t_impact, r1.t_impact, 1e-7);
		tu_assert_rel(r3.q_max_ascent, r1.q_max_ascent, 1e-4);
		ck_assert(r3.end == AP_END_IMPACT);
		tu_assert_abs(r3.impact_downrange_m, 0, 1e-3); /* straight up, straight down */
		ck_assert(r3.three_dof && !r1.three_dof);
	}
	tu_model_free(&m);
}
END_TEST

/* Fly body 'v' in vacuum with DOPRI5 at 'tol' until 't_max'. */
static void coast(struct ap_vehicle *v, struct tu_model *m, double t_max, double tol, struct ap_flight_result *r)
{
	struct ap_flight_opts o = opts_for(AP_METHOD_DOPRI5);
	struct ap_diag d = { "" };

	o.drag = 0;
	o.rtol = o.atol = tol;
	o.t_max = t_max;
	o.orbit_altitude = INFINITY; /* fly on: no orbit end */
	ck_assert_msg(ap_flight3_run(v, &m->atm, &m->aero, &o, r, NULL, &d) == AP_OK, "%s", d.msg);
}

START_TEST(test_vacuum_coast_conserves)
{
	/* an inclined coast from 300 km: energy -mu / 2a and angular momentum sqrt(mu a (1 -
	 * e^2)) at the end equal their values at the start, computed here by hand from r, v */
	struct tu_model m;
	struct ap_vehicle v;
	struct ap_flight_result r;
	const double R = AP_RE, mu = AP_G0 * AP_RE * AP_RE, r0 = R + 300e3, v0 = 7000, fpa = 10 * M_PI / 180;
	double e0 = 0.5 * v0 * v0 - mu / r0, h0 = r0 * v0 * cos(fpa), a1, h1;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	body(&v, 1000, 1);
	v.launch.altitude_m = 300e3, v.launch.speed_mps = v0, v.launch.flight_path_angle_deg = 10;
	v.launch.heading_deg = 45, v.launch.latitude_deg = 20;
	coast(&v, &m, 1000, 1e-11, &r);
	ck_assert_msg(r.end == AP_END_T_MAX, "end %s at %g s", ap_flight_end_name(r.end), r.t_end);
	a1 = r.orbit_final.sma_m;
	h1 = sqrt(mu * a1 * (1 - r.orbit_final.eccentricity * r.orbit_final.eccentricity));
	tu_assert_rel(-mu / (2 * a1), e0, 1e-9);
	tu_assert_rel(h1, h0, 1e-9);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_circular_stays_circular)
{
	/* horizontal at sqrt(mu / r) from 400 km: one period 2 pi sqrt(r^3 / mu) later still
	 * at 400 km, eccentricity 0 */
	struct tu_model m;
	struct ap_vehicle v;
	struct ap_flight_result r;
	const double mu = AP_G0 * AP_RE * AP_RE, r0 = AP_RE + 400e3;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	body(&v, 1000, 1);
	v.launch.altitude_m = 400e3, v.launch.speed_mps = sqrt(mu / r0), v.launch.flight_path_angle_deg = 0;
	v.launch.heading_deg = 90;
	coast(&v, &m, 2 * M_PI * sqrt(r0 * r0 * r0 / mu), 1e-12, &r);
	tu_assert_abs(r.final.altitude_m, 400e3, 1e-2);
	tu_assert_abs(r.orbit_final.eccentricity, 0, 1e-9);
	tu_assert_abs(r.orbit_final.perigee_alt_m, 400e3, 1e-2);
	/* one whole orbit east along the equator: back over the launch point */
	tu_assert_abs(r.final.downrange_m, 0, 1);
	tu_assert_abs(r.orbit_final.inclination_deg, 0, 1e-9);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_vis_viva_apogee)
{
	/* horizontal at 1.1 circular speed from 200 km: the apogee radius from vis-viva,
	 * r_a = r_p / (2 mu / (r_p v_p^2) - 1) */
	struct tu_model m;
	struct ap_vehicle v;
	struct ap_flight_result r;
	const double mu = AP_G0 * AP_RE * AP_RE, rp = AP_RE + 200e3, vp = 1.1 * sqrt(mu / rp);
	const double ra = rp / (2 * mu / (rp * vp * vp) - 1);

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	body(&v, 1000, 1);
	v.launch.altitude_m = 200e3, v.launch.speed_mps = vp, v.launch.flight_path_angle_deg = 0;
	v.launch.heading_deg = 30, v.launch.latitude_deg = -10, v.launch.longitude_deg = 100;
	coast(&v, &m, 20000, 1e-12, &r);
	tu_assert_rel(r.apogee + AP_RE, ra, 1e-10);
	tu_assert_rel(r.orbit_final.apogee_alt_m + AP_RE, ra, 1e-10);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_rest_on_rotating_ground)
{
	/* a body at rest on a turning planet's surface stays at rest there, and starts with
	 * the eastward speed omega R at the equator (omega R cos(latitude) elsewhere) */
	const double lats[2] = { 0, 60 };
	struct tu_model m;
	int i;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	for (i = 0; i < 2; i++) {
		struct ap_vehicle v;
		struct ap_flight_result r;
		struct ap_flight_opts o = opts_for(AP_METHOD_DOPRI5);
		struct ap_trace tr;
		struct ap_diag d = { "" };

		body(&v, 100, 1);
		v.planet.set = 1, v.planet.radius_m = AP_RE, v.planet.mu_m3_s2 = AP_G0 * AP_RE * AP_RE;
		v.planet.rotation_rad_s = OMEGA_EARTH;
		v.launch.latitude_deg = lats[i], v.launch.longitude_deg = -75;
		o.t_max = 3600;
		o.trace_interval = 600;
		ap_trace_init(&tr);
		ck_assert_msg(ap_flight3_run(&v, &m.atm, &m.aero, &o, &r, &tr, &d) == AP_OK, "%s", d.msg);
		ck_assert(tr.n >= 2);
		tu_assert_rel(tr.p[0].v_inertial, OMEGA_EARTH * AP_RE * cos(lats[i] * M_PI / 180), 1e-12);
		tu_assert_abs(tr.p[0].speed, 0, 1e-9);
		tu_assert_abs(r.final.altitude_m, 0, 1e-3);
		tu_assert_abs(r.final.speed_mps, 0, 1e-6);
		tu_assert_abs(r.final.latitude_deg, lats[i], 1e-8);
		tu_assert_abs(r.final.longitude_deg, -75, 1e-8);
		tu_assert_abs(r.final.t_s, 3600, 1e-9);
		ap_trace_free(&tr);
	}
	tu_model_free(&m);
}
END_TEST

START_TEST(test_vertical_launch_at_equator_moves_east)
{
	/* the paper's vehicle launched straight up on a rotating Earth at the equator: at
	 * t = 0 the inertial speed is omega Re (the ground's); the Coriolis force then bends
	 * the path west of the launch point */
	struct tu_model m;
	struct ap_flight_result r;
	struct ap_flight_opts o = opts_for(AP_METHOD_DOPRI5);
	struct ap_trace tr;
	struct ap_diag d = { "" };

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	m.v.launch.set = 1, m.v.launch.mach = NAN, m.v.launch.flight_path_angle_deg = 90;
	m.v.planet.set = 1, m.v.planet.radius_m = AP_RE, m.v.planet.mu_m3_s2 = AP_G0 * AP_RE * AP_RE;
	m.v.planet.rotation_rad_s = OMEGA_EARTH;
	o.rtol = 1e-9, o.atol = 1e-6;
	ap_trace_init(&tr);
	ck_assert_msg(ap_flight3_run(&m.v, &m.atm, &m.aero, &o, &r, &tr, &d) == AP_OK, "%s", d.msg);
	tu_assert_rel(tr.p[0].v_inertial, OMEGA_EARTH * AP_RE, 1e-12);
	ck_assert(r.end == AP_END_IMPACT);
	ck_assert_msg(r.impact_longitude_deg < 0, "impact longitude %g: the Coriolis drift is westward",
	              r.impact_longitude_deg);
	ck_assert(r.impact_downrange_m > 1e3);
	ap_trace_free(&tr);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_terminal_speed)
{
	/* an inert body dropped in a constant-density atmosphere (1.0 kg/m^3, Cd 0.3) under
	 * uniform gravity: v_t = sqrt(2 m g / (rho Cd A)) = sqrt(2 10 9.82 / (1 0.3 0.1)) */
	struct ap_vehicle v;
	struct ap_atmos atm;
	struct ap_aero aero;
	struct ap_flight_result r;
	struct ap_flight_opts o = opts_for(AP_METHOD_DOPRI5);
	struct ap_diag d = { "" };
	const double vt = sqrt(2 * 10 * AP_G0 / (1.0 * 0.3 * 0.1));

	ck_assert_msg(ap_atmos_load(&atm, tu_path("tests/fixtures/const-atmos.csv"), &d) == AP_OK, "%s", d.msg);
	ck_assert_msg(ap_aero_load(&aero, tu_path("tests/fixtures/const-cd.csv"), &d) == AP_OK, "%s", d.msg);
	body(&v, 10, 0.1);
	v.launch.altitude_m = 50e3, v.launch.speed_mps = 0, v.launch.flight_path_angle_deg = -90;
	o.gravity = AP_GRAVITY_UNIFORM;
	o.rtol = o.atol = 1e-10;
	o.t_max = 300;
	ck_assert_msg(ap_flight3_run(&v, &atm, &aero, &o, &r, NULL, &d) == AP_OK, "%s", d.msg);
	tu_assert_rel(r.final.speed_mps, vt, 1e-9);
	tu_assert_rel(-r.final.vertical_speed_mps, vt, 1e-9);
	ap_atmos_free(&atm);
	ap_aero_free(&aero);
}
END_TEST

START_TEST(test_drift_with_the_wind)
{
	/* the same drop in a wind of 10 m/s east and 5 m/s south at every altitude: at
	 * terminal speed the body moves with the air sideways, so its ground velocity's
	 * horizontal part is the wind's, sqrt(10^2 + 5^2) m/s towards atan2(10, -5) =
	 * 116.565 degrees, and its air-relative speed is the still air's terminal speed */
	struct ap_vehicle v;
	struct ap_atmos atm;
	struct ap_aero aero;
	struct ap_table wind;
	struct ap_flight_result r;
	struct ap_flight_opts o = opts_for(AP_METHOD_DOPRI5);
	struct ap_trace tr;
	struct ap_diag d = { "" };
	const double vt = sqrt(2 * 10 * AP_G0 / (1.0 * 0.3 * 0.1));
	const struct ap_trace_point *p;
	double vh;

	ck_assert_msg(ap_atmos_load(&atm, tu_path("tests/fixtures/const-atmos.csv"), &d) == AP_OK, "%s", d.msg);
	ck_assert_msg(ap_aero_load(&aero, tu_path("tests/fixtures/const-cd.csv"), &d) == AP_OK, "%s", d.msg);
	ck_assert_msg(ap_vehicle_wind_load(&wind, tu_path("tests/fixtures/wind-const.csv"), &d) == AP_OK, "%s", d.msg);
	body(&v, 10, 0.1);
	v.launch.altitude_m = 50e3, v.launch.flight_path_angle_deg = -90;
	o.gravity = AP_GRAVITY_UNIFORM;
	o.rtol = o.atol = 1e-10;
	o.t_max = 300;
	o.wind = &wind;
	o.trace_interval = 100;
	ap_trace_init(&tr);
	ck_assert_msg(ap_flight3_run(&v, &atm, &aero, &o, &r, &tr, &d) == AP_OK, "%s", d.msg);
	p = &tr.p[tr.n - 1];
	tu_assert_abs(p->t, 300, 1e-9);
	/* within 1e-5, not 1e-9: the drift (3.4 km) turns the local vertical by 5e-4 rad on
	 * the sphere, and the body lags the wind that turns with it */
	tu_assert_rel(p->speed, vt, 1e-5);
	tu_assert_rel(r.final.speed_mps, vt, 1e-5);
	/* the ground speed sideways: the wind's, plus the lag the turning vertical costs, its
	 * rate v_t v_h / R = 1.4e-4 m/s^2 against sideways drag's g / v_t = 0.12 /s: 1.2 mm/s */
	vh = fabs(p->v) / tan(-p->flight_path_angle_deg * M_PI / 180);
	tu_assert_rel(vh, sqrt(125.0), 2e-4);
	tu_assert_abs(p->heading_deg, atan2(10, -5) * 180 / M_PI, 1e-2);
	ap_trace_free(&tr);
	ap_table_free(&wind);
	ap_atmos_free(&atm);
	ap_aero_free(&aero);
}
END_TEST

/* The apogee of a fixed-elevation burn in vacuum (no kinks but the burnouts, on which
 * every method lands) with 'm' at step 'dt'. */
static double inclined_apogee(struct tu_model *m, enum ap_method meth, double dt)
{
	struct ap_flight_opts o = opts_for(meth);
	struct ap_flight_result r;
	struct ap_diag d = { "" };

	o.dt = dt;
	o.drag = 0;
	ck_assert_msg(ap_flight3_run(&m->v, &m->atm, &m->aero, &o, &r, NULL, &d) == AP_OK, "%s", d.msg);
	return r.apogee;
}

START_TEST(test_observed_orders)
{
	/* Euler's error halves with the step (order 1), RK4's falls 16-fold (order 4), against
	 * DOPRI5 at rtol 1e-12 */
	struct tu_model m;
	double ref, e1, e2, r1, r2;
	size_t i;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	m.v.launch.set = 1, m.v.launch.mach = NAN, m.v.launch.flight_path_angle_deg = 90;
	m.v.launch.heading_deg = 90;
	for (i = 0; i < m.v.nstages; i++) {
		m.v.stage[i].steer.kind = AP_STEER_FIXED;
		m.v.stage[i].steer.elevation_deg = 70;
		m.v.stage[i].steer.azimuth_deg = NAN;
	}
	ref = inclined_apogee(&m, AP_METHOD_DOPRI5, 0.01);
	e1 = inclined_apogee(&m, AP_METHOD_EULER, 0.02) - ref;
	e2 = inclined_apogee(&m, AP_METHOD_EULER, 0.01) - ref;
	r1 = inclined_apogee(&m, AP_METHOD_RK4, 0.8) - ref;
	r2 = inclined_apogee(&m, AP_METHOD_RK4, 0.4) - ref;
	ck_assert_msg(fabs(log2(e1 / e2) - 1) < 0.1, "euler: errors %g, %g: order %g", e1, e2, log2(e1 / e2));
	ck_assert_msg(fabs(log2(r1 / r2) - 4) < 0.3, "rk4: errors %g, %g: order %g", r1, r2, log2(r1 / r2));
	{ /* and DOPRI5's error falls as its tolerance tightens, as for the 1-D flight */
		struct ap_flight_opts o = opts_for(AP_METHOD_DOPRI5);
		struct ap_flight_result r;
		struct ap_diag d = { "" };
		double prev = INFINITY, err;

		o.drag = 0;
		for (i = 0; i < 3; i++) {
			o.rtol = o.atol = pow(10.0, -5 - 2 * (double)i);
			ck_assert(ap_flight3_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d) == AP_OK);
			err = fabs(r.apogee - ref);
			ck_assert_msg(err < prev, "dopri5 rtol %g: error %g after %g", o.rtol, err, prev);
			prev = err;
		}
	}
	tu_model_free(&m);
}
END_TEST

static Suite *flight3_suite(void)
{
	Suite *s = suite_create("flight3");
	TCase *c = tcase_create("Core");

	tcase_set_timeout(c, 60);
	tcase_add_test(c, test_vertical_launch_is_the_1d_flight);
	tcase_add_test(c, test_vacuum_coast_conserves);
	tcase_add_test(c, test_circular_stays_circular);
	tcase_add_test(c, test_vis_viva_apogee);
	tcase_add_test(c, test_rest_on_rotating_ground);
	tcase_add_test(c, test_vertical_launch_at_equator_moves_east);
	tcase_add_test(c, test_terminal_speed);
	tcase_add_test(c, test_drift_with_the_wind);
	tcase_add_test(c, test_observed_orders);
	suite_add_tcase(s, c);
	return s;
}

int main(void)
{
	return tu_run(flight3_suite());
}
