/* check_optimize.c: the Nelder-Mead core on functions whose minima are known in closed
 * form (Rosenbrock's at (1, 1), quadratics inside and outside the box), its refusals, and
 * the design optimiser: the paper's best vehicle (every stage at its maximum mass
 * fraction) found from the middle of the sweep's grid, and the largest payload for a
 * target apogee bracketed by two flights of our own. */
#include <config.h>

#include <string.h>

#include "optimize.h"
#include "testutil.h"

static enum ap_status rosenbrock(const double *x, double *f, void *user, struct ap_diag *diag)
{
	(void)user, (void)diag;
	*f = 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]) + (1 - x[0]) * (1 - x[0]);
	return AP_OK;
}

/* sum w_i (x_i - c_i)^2 with the centre and weights in 'user' (c then w, n each) */
struct quad {
	size_t n;
	double c[AP_NM_MAX_DIM], w[AP_NM_MAX_DIM];
	unsigned calls;
};

static enum ap_status quadratic(const double *x, double *f, void *user, struct ap_diag *diag)
{
	struct quad *q = user;
	size_t i;

	(void)diag;
	q->calls++;
	*f = 0;
	for (i = 0; i < q->n; i++)
		*f += q->w[i] * (x[i] - q->c[i]) * (x[i] - q->c[i]);
	return AP_OK;
}

static enum ap_status failing(const double *x, double *f, void *user, struct ap_diag *diag)
{
	unsigned *calls = user;

	(void)x;
	*f = 0;
	return ++*calls == 5 ? ap_diag_set(diag, AP_ESIM, "stop here") : AP_OK;
}

START_TEST(test_rosenbrock)
{
	double x0[2] = { -1.2, 1 }, lo[2] = { -2, -2 }, hi[2] = { 2, 2 };
	struct ap_nm_opts o;
	struct ap_nm_result r;
	struct ap_diag d = { "" };

	ap_nm_opts_default(&o);
	ck_assert(ap_nm_minimize(2, x0, lo, hi, rosenbrock, NULL, &o, &r, &d) == AP_OK);
	ck_assert(r.converged);
	tu_assert_abs(r.x[0], 1, 1e-4);
	tu_assert_abs(r.x[1], 1, 2e-4);
	ck_assert(r.f < 1e-8);
	ck_assert(r.evaluations < o.max_evals && r.iterations > 0);
}
END_TEST

START_TEST(test_quadratic_inside_and_on_the_box)
{
	/* 4-D, weights over six decades: the minimum (0.3, -7, 2e3, 5) inside the box */
	struct quad q = { 4, { 0.3, -7, 2e3, 5 }, { 1, 1e3, 1e-3, 10 }, 0 };
	double x0[4] = { 0, 0, 0, 0 }, lo[4] = { -1, -10, -1e4, 0 }, hi[4] = { 1, 10, 1e4, 10 };
	struct ap_nm_opts o;
	struct ap_nm_result r;
	struct ap_diag d = { "" };
	size_t i;

	ap_nm_opts_default(&o);
	ck_assert(ap_nm_minimize(4, x0, lo, hi, quadratic, &q, &o, &r, &d) == AP_OK);
	for (i = 0; i < 4; i++)
		tu_assert_abs(r.x[i], q.c[i], 1e-4 * (hi[i] - lo[i]));
	ck_assert_uint_eq(r.evaluations, q.calls); /* every evaluation counted, none more */
	/* the centre (3, -1) outside [0, 2]^2: the minimum over the box is its corner (2, 0),
	 * f = 1 + 1 = 2; no point outside the box is ever evaluated */
	{
		struct quad q2 = { 2, { 3, -1 }, { 1, 1 }, 0 };
		double a0[2] = { 1, 1 }, alo[2] = { 0, 0 }, ahi[2] = { 2, 2 };

		ck_assert(ap_nm_minimize(2, a0, alo, ahi, quadratic, &q2, &o, &r, &d) == AP_OK);
		tu_assert_abs(r.x[0], 2, 1e-6);
		tu_assert_abs(r.x[1], 0, 1e-6);
		tu_assert_abs(r.f, 2, 1e-9);
	}
}
END_TEST

START_TEST(test_refusals_and_errors)
{
	double x0[2] = { 0, 0 }, lo[2] = { 0, 1 }, hi[2] = { 1, 1 };
	struct ap_nm_opts o;
	struct ap_nm_result r;
	struct ap_diag d = { "" };
	unsigned calls = 0;

	ap_nm_opts_default(&o);
	ck_assert(ap_nm_minimize(2, x0, lo, hi, rosenbrock, NULL, &o, &r, &d) == AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "variable 2") != NULL, "%s", d.msg);
	ck_assert(ap_nm_minimize(0, x0, lo, hi, rosenbrock, NULL, &o, &r, &d) == AP_EINVAL);
	hi[1] = 2;
	ck_assert(ap_nm_minimize(2, x0, lo, hi, failing, &calls, &o, &r, &d) == AP_ESIM);
	ck_assert_str_eq(d.msg, "stop here");
	ck_assert_uint_eq(r.evaluations, 5);
}
END_TEST

static void opts(struct ap_flight_opts *o)
{
	ap_flight_opts_default(o);
	o->method = AP_METHOD_DOPRI5;
	o->rtol = 1e-10, o->atol = 1e-7;
}

START_TEST(test_paper_best_vehicle)
{
	/* maximise the apogee over the three mass fractions, each in [max/2, max] (the sweep's
	 * grid), from its middle: the paper's best vehicle is every stage at its maximum */
	struct tu_model m;
	struct ap_opt_problem p;
	struct ap_opt_result r;
	struct ap_flight_opts o;
	struct ap_nm_opts nmo;
	struct ap_diag d = { "" };
	size_t i;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	opts(&o);
	ap_nm_opts_default(&nmo);
	memset(&p, 0, sizeof p);
	p.objective = AP_OUT_APOGEE;
	ck_assert(ap_opt_var_parse(&p.var[0], "mr1", &m.v, &d) == AP_OK);
	ck_assert(ap_opt_var_parse(&p.var[1], "mr2", &m.v, &d) == AP_OK);
	ck_assert(ap_opt_var_parse(&p.var[2], "mr3", &m.v, &d) == AP_OK);
	p.nvars = 3;
	ck_assert_msg(ap_opt_run(&p, &m.v, &m.atm, &m.aero, &o, &nmo, &r, &d) == AP_OK, "%s", d.msg);
	for (i = 0; i < 3; i++)
		tu_assert_rel(r.x[i], m.v.stage[i].mr_max, 1e-5);
	/* MODEL.md: the converged best flight, 1,145.3205 km */
	tu_assert_abs(r.objective, 1145320.5, 1);
	ck_assert(r.feasible && r.nm.converged && r.nm.evaluations < 1000);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_payload_for_an_apogee)
{
	/* the largest payload that still reaches 1,000 km: a flight of 1 kg less must reach
	 * it and one of 1 kg more must not */
	struct tu_model m;
	struct ap_opt_problem p;
	struct ap_opt_result r;
	struct ap_flight_opts o;
	struct ap_nm_opts nmo;
	struct ap_flight_result fr;
	struct ap_vehicle v;
	struct ap_diag d = { "" };

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	opts(&o);
	ap_nm_opts_default(&nmo);
	memset(&p, 0, sizeof p);
	p.objective = AP_OUT_PAYLOAD;
	ck_assert(ap_opt_var_parse(&p.var[0], "payload_kg=500:6000", &m.v, &d) == AP_OK);
	p.nvars = 1;
	ck_assert(ap_opt_constraint_parse(&p.con[0], "apogee_m>=1e6", &d) == AP_OK);
	p.ncons = 1;
	ck_assert_msg(ap_opt_run(&p, &m.v, &m.atm, &m.aero, &o, &nmo, &r, &d) == AP_OK, "%s", d.msg);
	ck_assert(r.feasible && r.active[0]);
	v = m.v, v.payload = r.x[0] - 1;
	ck_assert(ap_flight_run(&v, &m.atm, &m.aero, &o, &fr, NULL, &d) == AP_OK && fr.apogee > 1e6);
	v = m.v, v.payload = r.x[0] + 1;
	ck_assert(ap_flight_run(&v, &m.atm, &m.aero, &o, &fr, NULL, &d) == AP_OK && fr.apogee < 1e6);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_parse_refusals)
{
	struct tu_model m;
	struct ap_opt_var var;
	struct ap_opt_constraint c;
	struct ap_diag d = { "" };

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	ck_assert(ap_opt_var_parse(&var, "mr4", &m.v, &d) == AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "mr1 to mr3") != NULL, "%s", d.msg);
	ck_assert(ap_opt_var_parse(&var, "mr1=1:20", &m.v, &d) == AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "1 < LO < HI <= 14.8073") != NULL, "%s", d.msg);
	ck_assert(ap_opt_var_parse(&var, "payload_kg=5:4", &m.v, &d) == AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "LO 5 is not below HI 4") != NULL, "%s", d.msg);
	ck_assert(ap_opt_var_parse(&var, "payload_kg=-5:4", &m.v, &d) == AP_EINVAL);
	ck_assert(ap_opt_var_parse(&var, "thrust=1:2", &m.v, &d) == AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "unknown input 'thrust'") != NULL, "%s", d.msg);
	ck_assert(ap_opt_var_parse(&var, "payload_kg", &m.v, &d) == AP_EINVAL);
	ck_assert(ap_opt_var_parse(&var, "stage2.thrust_scale=0.9:1.1", &m.v, &d) == AP_OK);
	ck_assert_int_eq(var.kind, AP_VAR_INPUT);
	ck_assert(ap_opt_var_parse(&var, "pitch_kick_deg=1:5", &m.v, &d) == AP_EINVAL); /* no gravity turn */
	ck_assert(ap_opt_constraint_parse(&c, "apogee_m = 5", &d) == AP_EINVAL);
	ck_assert(ap_opt_constraint_parse(&c, "apogee >= 5", &d) == AP_EINVAL);
	ck_assert_msg(strstr(d.msg, "unknown output 'apogee'") != NULL, "%s", d.msg);
	ck_assert(ap_opt_constraint_parse(&c, "apogee_m >= five", &d) == AP_EINVAL);
	ck_assert(ap_opt_constraint_parse(&c, " q_max_ascent_pa <= 1e5 ", &d) == AP_OK);
	ck_assert(!c.greater && c.value == 1e5 && c.output == AP_OUT_Q_MAX);
	tu_model_free(&m);
}
END_TEST

static Suite *optimize_suite(void)
{
	Suite *s = suite_create("optimize");
	TCase *c = tcase_create("Core");
	TCase *l = tcase_create("Limits");

	tcase_set_timeout(c, 120);
	tcase_add_test(c, test_rosenbrock);
	tcase_add_test(c, test_quadratic_inside_and_on_the_box);
	tcase_add_test(c, test_paper_best_vehicle);
	tcase_add_test(c, test_payload_for_an_apogee);
	tcase_add_test(l, test_refusals_and_errors);
	tcase_add_test(l, test_parse_refusals);
	suite_add_tcase(s, c);
	suite_add_tcase(s, l);
	return s;
}

int main(void)
{
	return tu_run(optimize_suite());
}
