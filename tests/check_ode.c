/* check_ode.c: the generic integrators against closed forms: exact single steps worked
 * by hand, measured orders, the dense output, root location and the cut hook. */
#include <config.h>

#include <math.h>

#include "ode.h"
#include "testutil.h"

/* y' = -y, y(0) = 1: y = exp(-t). */
static void decay(double t, const double *y, double *f, void *ctx)
{
	(void)t, (void)ctx;
	f[0] = -y[0];
}

/* x'' = -x as (x, v): x = cos t, v = -sin t. */
static void spring(double t, const double *y, double *f, void *ctx)
{
	(void)t, (void)ctx;
	f[0] = y[1];
	f[1] = -y[0];
}

/* Free fall under g = 10 (x, v). */
static void fall(double t, const double *y, double *f, void *ctx)
{
	(void)t, (void)ctx;
	f[0] = y[1];
	f[1] = -10;
}

/* The error at t = 1 of y' = -y with 'n' fixed steps of 'type'. */
static double decay_error(const struct ap_ode_step_type *type, int n)
{
	struct ap_ode_system sys = { 1, 0, 0, decay, NULL };
	struct ap_ode e;
	double y = 1;
	int i;

	ck_assert_int_eq(ap_ode_init(&e, type, &sys, 0, 0), 0);
	ap_ode_reset(&e, 0, &y, 0);
	for (i = 1; i <= n; i++)
		ck_assert_int_eq(ap_ode_step_to(&e, (double)i / n), 0);
	return e.y1[0] - exp(-1.0);
}

START_TEST(test_euler_semi_implicit_by_hand)
{
	struct ap_ode_system sys = { 2, 1, 0, fall, NULL };
	struct ap_ode e;
	double y[2] = { 100, 3 };

	ck_assert_int_eq(ap_ode_init(&e, &ap_ode_euler, &sys, 0, 0), 0);
	ap_ode_reset(&e, 0, y, 0);
	ck_assert_int_eq(ap_ode_step_to(&e, 0.5), 0);
	/* the paper's order: v = 3 - 10 * 0.5 = -2 first, then x = 100 + (-2) * 0.5 = 99 */
	ck_assert(e.y1[1] == -2);
	ck_assert(e.y1[0] == 99);
	ck_assert(e.t1 == 0.5);
	/* plain explicit Euler (npos 0) takes the old rate: x = 100 + 3 * 0.5 */
	sys.npos = 0;
	ap_ode_reset(&e, 0, y, 0);
	ck_assert_int_eq(ap_ode_step_to(&e, 0.5), 0);
	ck_assert(e.y1[0] == 101.5);
	ck_assert_int_eq((int)e.steps, 2);
}
END_TEST

START_TEST(test_rk4_one_step_by_hand)
{
	/* one RK4 step of y' = -y over h: 1 - h + h^2/2 - h^3/6 + h^4/24 */
	struct ap_ode_system sys = { 1, 0, 0, decay, NULL };
	struct ap_ode e;
	double y = 1, h = 0.1;

	ap_ode_init(&e, &ap_ode_rk4, &sys, 0, 0);
	ap_ode_reset(&e, 0, &y, 0);
	ap_ode_step_to(&e, h);
	tu_assert_abs(e.y1[0], 1 - h + h * h / 2 - h * h * h / 6 + h * h * h * h / 24, 2e-16);
	ck_assert_int_eq((int)e.evals, 5); /* the start, four stages (the last is the end's rate) */
}
END_TEST

START_TEST(test_fixed_orders)
{
	/* the error ratio for a halved step: 2 for Euler, 16 for RK4 */
	double e1 = decay_error(&ap_ode_euler, 100), e2 = decay_error(&ap_ode_euler, 200);
	double r1 = decay_error(&ap_ode_rk4, 10), r2 = decay_error(&ap_ode_rk4, 20);

	ck_assert_msg(fabs(log2(e1 / e2) - 1) < 0.02, "euler order %g", log2(e1 / e2));
	ck_assert_msg(fabs(log2(r1 / r2) - 4) < 0.1, "rk4 order %g", log2(r1 / r2));
}
END_TEST

START_TEST(test_dopri5_tolerance_and_steps)
{
	/* the spring over 10 periods: tighter tolerances, smaller errors and more steps */
	struct ap_ode_system sys = { 2, 1, 0, spring, NULL };
	double prev_err = INFINITY;
	unsigned long long prev_steps = 0;
	int i;

	for (i = 0; i < 4; i++) {
		struct ap_ode e;
		double y[2] = { 1, 0 }, tol = pow(10.0, -4 - 2 * i), T = 20 * M_PI, err;

		ap_ode_init(&e, &ap_ode_dopri5, &sys, tol, tol);
		ap_ode_reset(&e, 0, y, 1);
		while (e.t1 < T)
			ck_assert_int_eq(ap_ode_step(&e, T), 0);
		ck_assert(e.t1 == T);
		err = hypot(e.y1[0] - 1, e.y1[1]);
		ck_assert_msg(err < prev_err, "tol %g: error %g after %g", tol, err, prev_err);
		ck_assert_msg(err < 1000 * tol, "tol %g: error %g", tol, err);
		ck_assert(e.steps > prev_steps);
		prev_err = err, prev_steps = e.steps;
	}
}
END_TEST

/* y' = 3 t^2: y = t^3, which contd5 (4th order) reproduces exactly inside a step. */
static void cubic(double t, const double *y, double *f, void *ctx)
{
	(void)y, (void)ctx;
	f[0] = 3 * t * t;
}

START_TEST(test_dense_output)
{
	const struct ap_ode_step_type *types[3] = { &ap_ode_euler, &ap_ode_rk4, &ap_ode_dopri5 };
	struct ap_ode_system sys = { 1, 0, 0, cubic, NULL };
	struct ap_ode e;
	double y = 1;
	int i;

	for (i = 0; i < 3; i++) {
		ap_ode_init(&e, types[i], &sys, 1e-6, 1e-6);
		ap_ode_reset(&e, 1, &y, 0);
		ap_ode_step_to(&e, 2);
		/* the ends are the step's own values */
		ck_assert(ap_ode_dense1(&e, 1, 0) == 1);
		ck_assert(ap_ode_dense1(&e, 2, 0) == e.y1[0]);
		if (i == 0) /* linear between the ends */
			tu_assert_abs(ap_ode_dense1(&e, 1.25, 0), 1 + 0.25 * (e.y1[0] - 1), 1e-15);
		else /* rk4's Hermite and dopri5's contd5 are exact for a cubic: 1 + (t^3 - 1) */
			tu_assert_abs(ap_ode_dense1(&e, 1.25, 0), 1.25 * 1.25 * 1.25, 1e-13);
	}
}
END_TEST

static double below_half(double t, const double *y, void *ctx)
{
	(void)t, (void)ctx;
	return y[0] - 0.5;
}

START_TEST(test_root_on_dense_output)
{
	/* y = exp(-t) falls through 1/2 at ln 2 */
	struct ap_ode_system sys = { 1, 0, 0, decay, NULL };
	struct ap_ode e;
	double y = 1, t;

	ap_ode_init(&e, &ap_ode_dopri5, &sys, 1e-12, 1e-12);
	ap_ode_reset(&e, 0, &y, 1);
	while (!(e.y1[0] < 0.5))
		ck_assert_int_eq(ap_ode_step(&e, 10), 0);
	t = ap_ode_root(&e, below_half, NULL, e.t0, e.y0[0] - 0.5, e.t1, e.y1[0] - 0.5);
	tu_assert_abs(t, log(2.0), 1e-10);
}
END_TEST

/* y' = max(0, t - 0.3): a kink in the rate at 0.3, y = (t - 0.3)^2 / 2 after it, which
 * RK4 integrates exactly on steps that do not straddle it. */
static void ramp(double t, const double *y, double *f, void *ctx)
{
	(void)y, (void)ctx;
	f[0] = t < 0.3 ? 0 : t - 0.3;
}

static double cut_at_03(const struct ap_ode *e, void *ctx)
{
	int *calls = ctx;

	(*calls)++;
	return e->t0 < 0.3 && e->t1 > 0.3 ? 0.3 : NAN;
}

START_TEST(test_cut_hook_lands_on_boundary)
{
	struct ap_ode_system sys = { 1, 0, 0, ramp, NULL };
	struct ap_ode e;
	double y = 0;
	int calls = 0, landed = 0;

	ap_ode_init(&e, &ap_ode_rk4, &sys, 0, 0);
	e.cut = cut_at_03, e.cut_ctx = &calls;
	ap_ode_reset(&e, 0, &y, 0);
	while (e.t1 < 1) {
		ck_assert_int_eq(ap_ode_step_to(&e, fmin(1, e.t1 + 0.25)), 0);
		landed += e.t1 == 0.3;
	}
	/* the step 0.25 .. 0.5 ended on 0.3 instead; from there RK4 is exact: 0.7^2 / 2 */
	ck_assert_int_eq(landed, 1);
	ck_assert_int_eq((int)e.cuts, 1);
	tu_assert_abs(e.y1[0], 0.245, 1e-15);
	ck_assert(calls >= 4);
}
END_TEST

START_TEST(test_init_refuses)
{
	struct ap_ode_system big = { AP_ODE_MAX_DIM + 1, 0, 0, decay, NULL }, empty = { 0, 0, 0, decay, NULL };
	struct ap_ode e;

	ck_assert_int_eq(ap_ode_init(&e, &ap_ode_rk4, &big, 0, 0), -1);
	ck_assert_int_eq(ap_ode_init(&e, &ap_ode_rk4, &empty, 0, 0), -1);
	/* a fixed-step type has no adaptive step */
	big.dim = 1;
	ap_ode_init(&e, &ap_ode_rk4, &big, 0, 0);
	ck_assert_int_eq(ap_ode_step(&e, 1), -2);
}
END_TEST

static Suite *ode_suite(void)
{
	Suite *s = suite_create("ode");
	TCase *c = tcase_create("Core");

	tcase_add_test(c, test_euler_semi_implicit_by_hand);
	tcase_add_test(c, test_rk4_one_step_by_hand);
	tcase_add_test(c, test_fixed_orders);
	tcase_add_test(c, test_dopri5_tolerance_and_steps);
	tcase_add_test(c, test_dense_output);
	tcase_add_test(c, test_root_on_dense_output);
	tcase_add_test(c, test_cut_hook_lands_on_boundary);
	tcase_add_test(c, test_init_refuses);
	suite_add_tcase(s, c);
	return s;
}

int main(void)
{
	return tu_run(ode_suite());
}
