/* check_validity.c: the model-validity ledger against closed forms.
 *
 * The single-stage fixture (testutil.h: v_e 2500 m/s, R = 3, t_b 10 s, m0 120 kg,
 * mdot 8 kg/s) flies through tests/fixtures/validity-atmos.csv: zero density (so drag,
 * though on, is exactly 0) at a constant 288.15 K (sound speed c = sqrt(1.4 x 287.05 x
 * 288.15) m/s) from 0 to 100 km; and tests/fixtures/validity-cd.csv, a drag table to
 * Mach 2. In uniform gravity g0 the flight is then drag-free in closed form:
 *   burn:  v(t) = v_e ln(m0 / m(t)) - g t,  h(t) = v_e [t - (m(t)/mdot) ln(m0/m(t))] - g t^2/2
 *   coast: v = v_b - g tau,  h = h_b + v_b tau - g tau^2 / 2   (tau = t - t_b)
 * so Mach 2 is passed at v = 2c during the burn (found here by bisection), again at
 * v = 2c and at v = -2c on the coast, 100 km at the coast's two roots of h = 1e5, and
 * the ground at its positive root of h = 0. */
#include <config.h>

#include <string.h>

#include "curve.h"
#include "errbar.h"
#include "flight.h"
#include "testutil.h"
#include "validity.h"

#define MDOT 8.0
#define M0 120.0

static double sound(void)
{
	return sqrt(1.4 * 287.05 * 288.15);
}

static double v_burn(double t)
{
	return TU_VE * log(M0 / (M0 - MDOT * t)) - AP_G0 * t;
}

static double h_burn(double t)
{
	double m = M0 - MDOT * t;

	return TU_VE * (t - (m / MDOT) * log(M0 / m)) - AP_G0 * t * t / 2;
}

static double h_coast(double t)
{
	double tau = t - TU_TB;

	return tu_h_burnout() + tu_v_burnout() * tau - AP_G0 * tau * tau / 2;
}

/* The coast's times at altitude 'h': the earlier ('up' 1) or the later root. */
static double t_coast_at(double h, int up)
{
	double vb = tu_v_burnout(), disc = sqrt(vb * vb - 2 * AP_G0 * (h - tu_h_burnout()));

	return TU_TB + (up ? vb - disc : vb + disc) / AP_G0;
}

static void load(struct tu_model *m, const char *atm, const char *cd)
{
	struct ap_diag d = { "" };

	ck_assert_msg(ap_vehicle_load(&m->v, tu_path("tests/fixtures/single-stage.ini"), tu_path("data/motors"), &d) ==
	              AP_OK, "%s", d.msg);
	ck_assert_msg(ap_atmos_load(&m->atm, tu_path(atm), &d) == AP_OK, "%s", d.msg);
	ck_assert_msg(ap_aero_load(&m->aero, tu_path(cd), &d) == AP_OK, "%s", d.msg);
}

static void opts_tight(struct ap_flight_opts *o)
{
	ap_flight_opts_default(o);
	o->method = AP_METHOD_DOPRI5;
	o->rtol = 1e-11;
	o->atol = 1e-8;
	o->gravity = AP_GRAVITY_UNIFORM;
}

START_TEST(test_crossings_closed_form)
{
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_flight_result r;
	struct ap_validity l;
	struct ap_diag d;
	const double c2 = 2 * sound(), vb = tu_v_burnout();
	double lo = 0, hi = TU_TB, t_m1, t_m2, t_m3, t_up, t_down, t_imp, apogee;
	int i;

	load(&m, "tests/fixtures/validity-atmos.csv", "tests/fixtures/validity-cd.csv");
	opts_tight(&o);
	ck_assert_msg(ap_flight_run_ledger(&m.v, &m.atm, &m.aero, &o, &r, NULL, &l, &d) == AP_OK, "%s", d.msg);
	for (i = 0; i < 200; i++) { /* v_burn rises through 2c within the burn */
		double mid = 0.5 * (lo + hi);

		if (v_burn(mid) < c2)
			lo = mid;
		else
			hi = mid;
	}
	t_m1 = 0.5 * (lo + hi);
	t_m2 = TU_TB + (vb - c2) / AP_G0;
	t_m3 = TU_TB + (vb + c2) / AP_G0;
	t_up = t_coast_at(1e5, 1);
	t_down = t_coast_at(1e5, 0);
	t_imp = t_coast_at(0, 0);
	apogee = tu_h_burnout() + vb * vb / (2 * AP_G0);
	/* in order of opening: Mach 2 in the burn, 100 km, Mach 2 falling (to the impact) */
	ck_assert_uint_eq(l.n, 3);
	ck_assert_int_eq(l.span[0].kind, AP_VALID_MACH_ABOVE_CD);
	tu_assert_abs(l.span[0].t_start, t_m1, 1e-5);
	tu_assert_abs(l.span[0].t_end, t_m2, 1e-5);
	tu_assert_abs(l.span[0].h_min, h_burn(t_m1), 1e-3);
	tu_assert_abs(l.span[0].h_max, h_coast(t_m2), 1e-3);
	tu_assert_abs(l.span[0].limit, 2, 0);
	tu_assert_abs(l.span[0].extreme, vb / sound(), 1e-6);
	ck_assert_int_eq(l.span[1].kind, AP_VALID_ALT_ABOVE_ATM);
	tu_assert_abs(l.span[1].t_start, t_up, 1e-5);
	tu_assert_abs(l.span[1].t_end, t_down, 1e-5);
	tu_assert_abs(l.span[1].h_min, 1e5, 1e-3);
	tu_assert_abs(l.span[1].h_max, apogee, 1e-3);
	tu_assert_abs(l.span[1].extreme, apogee, 1e-3);
	ck_assert_int_eq(l.span[2].kind, AP_VALID_MACH_ABOVE_CD);
	tu_assert_abs(l.span[2].t_start, t_m3, 1e-5);
	tu_assert_abs(l.span[2].t_end, t_imp, 1e-5);
	tu_assert_abs(l.span[2].h_min, 0, 1e-3);
	tu_assert_abs(l.span[2].h_max, h_coast(t_m3), 1e-3);
	tu_assert_abs(l.span[2].extreme, fabs(vb - AP_G0 * (t_imp - TU_TB)) / sound(), 1e-5);
	ck_assert_uint_eq(l.dropped, 0);
	/* the ledger changes no number of the flight */
	{
		struct ap_flight_result r2;

		ck_assert(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r2, NULL, &d) == AP_OK);
		ck_assert(r2.apogee == r.apogee && r2.t_impact == r.t_impact && r2.steps == r.steps);
	}
	tu_model_free(&m);
}
END_TEST

/* Euler locates the same spans on its linear dense output, first order: the error of
 * each end against the closed form halves with the step; and the flight's numbers are
 * those without a ledger (its fast loop) to the bit. */
START_TEST(test_euler_same_flight)
{
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_flight_result r, r2;
	struct ap_validity l;
	struct ap_diag d;
	double e_up[2], e_down[2];
	int i;

	load(&m, "tests/fixtures/validity-atmos.csv", "tests/fixtures/validity-cd.csv");
	ap_flight_opts_default(&o);
	o.gravity = AP_GRAVITY_UNIFORM;
	for (i = 0; i < 2; i++) {
		o.dt = 1.0 / (256 << i);
		ck_assert_msg(ap_flight_run_ledger(&m.v, &m.atm, &m.aero, &o, &r, NULL, &l, &d) == AP_OK, "%s", d.msg);
		ck_assert(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r2, NULL, &d) == AP_OK);
		ck_assert(r2.apogee == r.apogee && r2.t_apogee == r.t_apogee && r2.t_impact == r.t_impact &&
		          r2.steps == r.steps && r2.mach_max_down == r.mach_max_down && r2.q_max_ascent == r.q_max_ascent);
		ck_assert_uint_eq(l.n, 3);
		ck_assert_int_eq(l.span[1].kind, AP_VALID_ALT_ABOVE_ATM);
		e_up[i] = fabs(l.span[1].t_start - t_coast_at(1e5, 1));
		e_down[i] = fabs(l.span[1].t_end - t_coast_at(1e5, 0));
		ck_assert_msg(e_down[i] < 0.5, "100 km going down %g s off", e_down[i]);
	}
	ck_assert_msg(e_up[0] / e_up[1] > 1.6 && e_up[0] / e_up[1] < 2.4, "order ratio %g", e_up[0] / e_up[1]);
	ck_assert_msg(e_down[0] / e_down[1] > 1.6 && e_down[0] / e_down[1] < 2.4, "order ratio %g",
	              e_down[0] / e_down[1]);
	tu_model_free(&m);
}
END_TEST

/* A flight that stays inside every table: the Cd table to Mach 30, the paper's atmosphere
 * to 1000 km; the single stage with drag peaks some 300 km up at about Mach 9. */
START_TEST(test_inside_empty)
{
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_flight_result r;
	struct ap_validity l;
	struct ap_diag d;
	char text[512];

	load(&m, "data/atmosphere/paper.csv", "tests/fixtures/const-cd.csv");
	ap_flight_opts_default(&o);
	ck_assert_msg(ap_flight_run_ledger(&m.v, &m.atm, &m.aero, &o, &r, NULL, &l, &d) == AP_OK, "%s", d.msg);
	ck_assert_msg(r.h_max < 1e6 && r.mach_max_up < 30 && r.mach_max_down < 30, "left the tables: %g m, Mach %g",
	              r.h_max, r.mach_max_up);
	ck_assert_msg(l.n == 0, "%zu spans, the first: %s", l.n, ap_validity_span_text(&l.span[0], text, sizeof text));
	tu_model_free(&m);
}
END_TEST

/* The step budget: 1000 Euler steps of 0.01 s run out at t = 10 s, in stage 1's burn. */
START_TEST(test_step_budget)
{
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_flight_result r;
	struct ap_validity l;
	struct ap_diag d;
	size_t i, k = 0;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	o.max_steps = 1000;
	ck_assert(ap_flight_run_ledger(&m.v, &m.atm, &m.aero, &o, &r, NULL, &l, &d) == AP_ESIM);
	for (i = 0; i < l.n; i++)
		if (l.span[i].kind == AP_VALID_STEP_BUDGET)
			k = i + 1;
	ck_assert_msg(k > 0, "no step_budget span among %zu", l.n);
	tu_assert_abs(l.span[k - 1].t_start, 1000 * 0.01, 1e-9);
	tu_assert_abs(l.span[k - 1].t_end, 1000 * 0.01, 1e-9);
	tu_assert_abs(l.span[k - 1].limit, 1000, 0);
	ck_assert(l.span[k - 1].h_min > 0 && l.span[k - 1].h_min < 10e3); /* 10 s into a 69 s burn */
	ck_assert_str_eq(ap_validity_kind_name(AP_VALID_STEP_BUDGET), "step_budget");
	tu_model_free(&m);
}
END_TEST

/* The paper's flight: every span the report lists is true of the tables. Its Cd table
 * ends at Mach 5.4967 and its atmosphere at 1000 km; the flight peaks at 1,145 km and
 * falls back at Mach 14.78: so one altitude span around the apogee, from above 1000 km
 * to below, and Mach spans whose extremes are the flight's maxima of Mach. */
START_TEST(test_paper_flight)
{
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_flight_result r;
	struct ap_validity l;
	struct ap_diag d;
	size_t i, nalt = 0;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	ck_assert_msg(ap_flight_run_ledger(&m.v, &m.atm, &m.aero, &o, &r, NULL, &l, &d) == AP_OK, "%s", d.msg);
	ck_assert(r.apogee == 1145137.7725705598 && r.steps == 119828);
	for (i = 0; i < l.n; i++) {
		const struct ap_validity_span *s = &l.span[i];

		ck_assert(s->t_end >= s->t_start && s->h_max >= s->h_min);
		if (s->kind == AP_VALID_ALT_ABOVE_ATM) {
			nalt++;
			tu_assert_abs(s->limit, 1000e3, 0);
			tu_assert_abs(s->h_min, 1000e3, 1e-3);
			ck_assert(s->t_start < r.t_apogee && r.t_apogee < s->t_end);
			tu_assert_abs(s->extreme, r.apogee, 1e-6);
		} else {
			ck_assert_int_eq(s->kind, AP_VALID_MACH_ABOVE_CD);
			tu_assert_abs(s->limit, 5.496710526, 1e-9);
			ck_assert(s->extreme > 5.496710526);
		}
	}
	ck_assert_uint_eq(nalt, 1);
	tu_model_free(&m);
}
END_TEST

/* The error bar of the paper's flight against its converged value (DOPRI5 at rtol
 * 1e-12, an independent integrator): Euler's apogee error, 2 (x(dt) - x(dt/2)), within
 * 1 % of the true error, as are the Karman crossings'. */
START_TEST(test_errbar_paper)
{
	struct tu_model m;
	struct ap_flight_opts o, oc;
	struct ap_flight_result r, conv;
	struct ap_errbar e;
	struct ap_diag d;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ap_flight_opts_default(&o);
	ck_assert(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &d) == AP_OK);
	ck_assert_msg(ap_errbar_run(&e, &m.v, &m.atm, &m.aero, &o, &r, &d) == AP_OK, "%s", d.msg);
	oc = o;
	oc.method = AP_METHOD_DOPRI5;
	oc.rtol = 1e-12;
	oc.atol = 1e-9;
	ck_assert(ap_flight_run(&m.v, &m.atm, &m.aero, &oc, &conv, NULL, &d) == AP_OK);
	ck_assert(e.done && e.order == 1 && e.factor == 2 && e.rerun_opts.dt == 0.005);
	tu_assert_rel(e.err[AP_EB_APOGEE], r.apogee - conv.apogee, 0.01);
	tu_assert_rel(e.err[AP_EB_T_KARMAN_UP], r.t_karman_up - conv.t_karman_up, 0.01);
	tu_assert_rel(e.err[AP_EB_T_KARMAN_DOWN], r.t_karman_down - conv.t_karman_down, 0.01);
	tu_assert_rel(e.err[AP_EB_T_IMPACT], r.t_impact - conv.t_impact, 0.01);
	tu_assert_rel(e.stage_dv[0], r.stage_dv[0] - conv.stage_dv[0], 0.01);
	/* the apogee time is a step time: the estimate holds to its step rounding */
	ck_assert(fabs(e.err[AP_EB_T_APOGEE] - (r.t_apogee - conv.t_apogee)) <= e.step_rounding[AP_EB_T_APOGEE]);
	tu_model_free(&m);
}
END_TEST

/* The estimate's arithmetic, by hand: Richardson's factors 2 (Euler) and 16/15 (RK4),
 * 100/99 for dopri5's rtol / 100; a number one flight lacks is NAN. */
START_TEST(test_errbar_fill)
{
	struct ap_errbar e;
	struct ap_flight_result a, b;

	memset(&a, 0, sizeof a);
	memset(&b, 0, sizeof b);
	a.apogee = 1000, b.apogee = 1003;
	a.t_impact = NAN, b.t_impact = 5;
	a.nstages = b.nstages = 1;
	a.stage_dv[0] = 10, b.stage_dv[0] = 11;
	memset(&e, 0, sizeof e);
	ap_flight_opts_default(&e.opts);
	ap_errbar_rerun_opts(&e.opts, &e.rerun_opts);
	ck_assert(e.rerun_opts.dt == 0.005);
	ap_errbar_fill(&e, &a, &b);
	tu_assert_abs(e.err[AP_EB_APOGEE], -6, 0);
	tu_assert_abs(e.stage_dv[0], -2, 0);
	ck_assert(isnan(e.err[AP_EB_T_IMPACT]));
	e.opts.method = AP_METHOD_RK4;
	ap_errbar_fill(&e, &a, &b);
	tu_assert_abs(e.err[AP_EB_APOGEE], -3 * 16.0 / 15, 1e-12);
	ck_assert(e.step_rounding[AP_EB_T_APOGEE] == 0);
	e.opts.method = AP_METHOD_DOPRI5;
	ap_errbar_rerun_opts(&e.opts, &e.rerun_opts);
	tu_assert_rel(e.rerun_opts.rtol, 1e-11, 1e-12);
	tu_assert_rel(e.rerun_opts.atol, 1e-8, 1e-12);
	ap_errbar_fill(&e, &a, &b);
	tu_assert_abs(e.err[AP_EB_APOGEE], -3 * 100.0 / 99, 1e-9);
}
END_TEST

/* Back-pressure clamping the net thrust at 0 (check_flight's dip, by hand): an
 * atmosphere of one row (1 kg/m^3, 300 K: 287.05 x 300 = 86115 Pa everywhere) on a
 * 0.1 m^2 exit is 8611.5 N against a curve rising to 40000 N at 1 s, falling to 1000 N
 * at 5 s, rising to 40000 N at 9 s, to 0 at 10 s: clamped from the ignition to
 * 40000 t = 8611.5, and from 40000 - 9750 (t - 1) = 8611.5 to 1000 + 9750 (t - 5) =
 * 8611.5. */
START_TEST(test_thrust_clamped)
{
	static const double t[] = { 0, 1, 5, 9, 10 }, f[] = { 0, 40000, 1000, 40000, 0 };
	static const double x[] = { 0 }, rho[] = { 1.0 }, temp[] = { 300.0 }, ln_rho[] = { 0.0 };
	const double *cols[] = { rho, temp, ln_rho };
	const enum ap_method methods[] = { AP_METHOD_EULER, AP_METHOD_RK4, AP_METHOD_DOPRI5 };
	struct ap_atmos one, saved;
	struct ap_curve *c = calloc(1, sizeof *c);
	struct ap_flight_opts o;
	struct ap_flight_result r;
	struct ap_validity l;
	struct tu_model m;
	struct ap_diag d;
	double mr;
	size_t k, i, n;

	tu_model_load(&m, "tests/fixtures/single-stage.ini");
	memset(&one, 0, sizeof one);
	one.kind = AP_ATMOS_TABLE;
	ck_assert_msg(ap_table_init(&one.t, x, cols, 3, 1, &d) == AP_OK, "%s", d.msg);
	saved = m.atm, m.atm = one;
	ck_assert_ptr_nonnull(c);
	ap_curve_init(c);
	ck_assert_msg(ap_curve_set_points(c, t, f, NULL, 5, &d) == AP_OK, "%s", d.msg);
	mr = m.v.stage[0].mr;
	ap_motor_free(&m.v.stage[0].motor);
	m.v.stage[0].motor.curve = c;
	ck_assert_msg(ap_vehicle_set_mr(&m.v, &mr, 1, &d) == AP_OK, "%s", d.msg);
	m.v.stage[0].motor.exit_area = 0.1;
	for (k = 0; k < 3; k++) {
		const double tol = methods[k] == AP_METHOD_EULER ? 2e-3 : 1e-7;
		double ts[2], te[2];

		ap_flight_opts_default(&o);
		o.method = methods[k];
		o.dt = 1.0 / (methods[k] == AP_METHOD_EULER ? 1024 : 64);
		o.rtol = 1e-12, o.atol = 1e-9;
		o.drag = 0, o.gravity = AP_GRAVITY_NONE, o.t_max = 12;
		ck_assert_msg(ap_flight_run_ledger(&m.v, &m.atm, &m.aero, &o, &r, NULL, &l, &d) == AP_OK, "%s", d.msg);
		for (i = 0, n = 0; i < l.n; i++)
			if (l.span[i].kind == AP_VALID_THRUST_CLAMPED && n < 2) {
				ck_assert_int_eq(l.span[i].stage, 1);
				ts[n] = l.span[i].t_start, te[n++] = l.span[i].t_end;
			}
		ck_assert_uint_eq(n, 2);
		tu_assert_abs(ts[0], 0, 0);
		tu_assert_abs(te[0], 8611.5 / 40000, tol);
		tu_assert_abs(ts[1], 1 + (40000 - 8611.5) / 9750, tol);
		tu_assert_abs(te[1], 5 + (8611.5 - 1000) / 9750, tol);
	}
	ap_atmos_free(&m.atm);
	m.atm = saved;
	tu_model_free(&m);
}
END_TEST

static Suite *validity_suite(void)
{
	Suite *s = suite_create("validity");
	TCase *core = tcase_create("Core");

	tcase_set_timeout(core, 60);
	tcase_add_test(core, test_crossings_closed_form);
	tcase_add_test(core, test_euler_same_flight);
	tcase_add_test(core, test_inside_empty);
	tcase_add_test(core, test_step_budget);
	tcase_add_test(core, test_paper_flight);
	tcase_add_test(core, test_errbar_paper);
	tcase_add_test(core, test_errbar_fill);
	tcase_add_test(core, test_thrust_clamped);
	suite_add_tcase(s, core);
	return s;
}

int main(void)
{
	return tu_run(validity_suite());
}
