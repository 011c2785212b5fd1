/* check_batch.c: the batched Euler of sweeps (flight_batch.h) against single flights
 * (ap_flight_run), bit for bit: each grid is flown both ways and every flight's apogee and
 * apogee time compared with memcmp. The grids are the paper's Fig. 5 (378 flights, not a
 * multiple of the batch width), one with flights that never lift off, one with escapes
 * and flights cut by t_max, no drag and uniform gravity, every instruction set the CPU
 * has, step budgets that run out, and a whole sweep (ap_sweep_run on two threads). And a
 * single flight's fast Euler path against its generic one, every field to the bit. */
#include <config.h>

#include <string.h>

#include "flight_batch.h"
#include "study.h"
#include "testutil.h"

static struct tu_model m;

static void setup(void)
{
	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
}

static void teardown(void)
{
	tu_model_free(&m);
}

/* Counts of the single flights' ends, for the grids' coverage. */
struct ends {
	size_t n[AP_END_NO_LIFTOFF + 1];
};

/* Grid point 'index' of 'spec' ranges (the last stage fastest, as sweeps order them). */
static void point(const struct ap_range *r, size_t index, double *mr)
{
	size_t i = 3;

	while (i-- > 0) {
		size_t c = ap_range_count(&r[i]);

		mr[i] = ap_range_value(&r[i], index % c);
		index /= c;
	}
}

/* Fly the grid 'spec' (one MIN:MAX:STEP for all three stages, or three) of vehicle 'v'
 * with 'o' in batches and singly; every apogee and apogee time identical to the bit.
 * Returns how the single flights ended. */
static struct ends both_ways(const struct ap_vehicle *v, const struct ap_flight_opts *o, const char *s1,
                             const char *s2, const char *s3)
{
	const char *spec[3] = { s1, s2 ? s2 : s1, s3 ? s3 : s1 };
	struct ap_range r[3];
	struct ends e;
	struct ap_diag d;
	size_t i, k, n, total;

	memset(&e, 0, sizeof e);
	ck_assert(ap_batch_supported(v, &m.atm, o));
	for (k = 0; k < 3; k++)
		ck_assert_msg(ap_range_parse(&r[k], spec[k], v->stage[k].mr_max, k + 1, &d) == AP_OK, "%s", d.msg);
	total = ap_sweep_count(r, 3);
	for (i = 0; i < total; i += n) {
		double mr[AP_BATCH_WIDTH][AP_MAX_STAGES];
		struct ap_batch_out out[AP_BATCH_WIDTH];
		size_t ok;

		n = total - i < AP_BATCH_WIDTH ? total - i : AP_BATCH_WIDTH;
		for (k = 0; k < n; k++)
			point(r, i + k, mr[k]);
		ck_assert_msg(ap_batch_fly(v, (const double (*)[AP_MAX_STAGES])mr, n, &m.atm, &m.aero, o, out, &ok, &d) ==
		              AP_OK, "%s", d.msg);
		ck_assert_uint_eq(ok, n);
		for (k = 0; k < n; k++) {
			struct ap_vehicle vl = *v;
			struct ap_flight_result res;

			ck_assert_int_eq(ap_vehicle_set_mr(&vl, mr[k], 3, &d), AP_OK);
			ck_assert_msg(ap_flight_run(&vl, &m.atm, &m.aero, o, &res, NULL, &d) == AP_OK, "%s", d.msg);
			ck_assert_msg(memcmp(&res.apogee, &out[k].apogee, sizeof res.apogee) == 0 &&
			              memcmp(&res.t_apogee, &out[k].t_apogee, sizeof res.t_apogee) == 0,
			              "flight %zu (MR %.4f %.4f %.4f, %s): single %.17g m at %.17g s, batched %.17g m at %.17g s",
			              i + k, mr[k][0], mr[k][1], mr[k][2], ap_flight_end_name(res.end), res.apogee, res.t_apogee,
			              out[k].apogee, out[k].t_apogee);
			e.n[res.end]++;
		}
	}
	return e;
}

/* The paper's Fig. 5 grid: 378 flights, 23 full batches and one of 10, every instruction
 * set this CPU has. */
START_TEST(test_batch_fig5)
{
	static const enum ap_batch_isa isa[] = { AP_BATCH_ISA_PORTABLE, AP_BATCH_ISA_AVX2, AP_BATCH_ISA_AVX512 };
	struct ap_flight_opts o;
	struct ends e;
	size_t k;

	ap_flight_opts_default(&o);
	for (k = 0; k < sizeof isa / sizeof isa[0]; k++) {
		if (ap_batch_set_isa(isa[k]) != 0)
			continue;
		e = both_ways(&m.v, &o, "half:max:1", NULL, NULL);
		ck_assert_uint_eq(e.n[AP_END_IMPACT], 378);
	}
	ck_assert_int_eq(ap_batch_set_isa(AP_BATCH_ISA_AUTO), 0);
}
END_TEST

/* Stages far heavier than their motors: flights that never lift off, some that lift off
 * only on a later stage, and ordinary ones (a grid of 4 x 4 x 3 = 48 flights, mixed within
 * batches). */
START_TEST(test_batch_no_liftoff)
{
	struct ap_flight_opts o;
	struct ends e;

	ap_flight_opts_default(&o);
	e = both_ways(&m.v, &o, "1.01:max:4.5", "1.01:max:3.5", "1.01:max:3.5");
	ck_assert_uint_gt(e.n[AP_END_NO_LIFTOFF], 0);
	ck_assert_uint_gt(e.n[AP_END_IMPACT], 0);
}
END_TEST

/* A 50 kg payload and t_max 3000 s: flights that escape and flights cut by t_max, mixed
 * in batches (80 flights); then the paper's payload cut at 600 s, some flights past their
 * apogee by then and some not (the Fig. 5 grid). */
START_TEST(test_batch_escape_t_max)
{
	struct ap_vehicle v = m.v;
	struct ap_flight_opts o;
	struct ends e;

	ap_flight_opts_default(&o);
	o.t_max = 3000;
	v.payload = 50;
	e = both_ways(&v, &o, "half:max:2", NULL, NULL);
	ck_assert_uint_gt(e.n[AP_END_ESCAPE], 0);
	ck_assert_uint_gt(e.n[AP_END_T_MAX], 0);
	o.t_max = 600; /* the paper's payload: some apogees before 600 s, some after */
	e = both_ways(&m.v, &o, "half:max:1", NULL, NULL);
	ck_assert_uint_eq(e.n[AP_END_T_MAX], 378);
}
END_TEST

/* No drag (dt 0.1 s), uniform gravity, and batches of every size from 1 to the width. */
START_TEST(test_batch_options)
{
	struct ap_flight_opts o;

	ap_flight_opts_default(&o);
	o.drag = 0;
	o.dt = 0.1;
	both_ways(&m.v, &o, "half:max:1", NULL, NULL);
	ap_flight_opts_default(&o);
	o.gravity = AP_GRAVITY_UNIFORM;
	both_ways(&m.v, &o, "half:max:1", NULL, NULL);
	ap_flight_opts_default(&o);
	both_ways(&m.v, &o, "max", "max", "half:max:0.2"); /* 21 flights: a batch and 5 */
	both_ways(&m.v, &o, "max", "max", "max");          /* 1 flight */
}
END_TEST

/* A step budget the flight runs out of: the batch fails as ap_flight_run does, with its
 * message; one step more and every flight lands, identical (the batch flies the fall). */
START_TEST(test_batch_budget)
{
	double mr[2][AP_MAX_STAGES] = { { 0 } };
	struct ap_batch_out out[2];
	struct ap_flight_opts o;
	struct ap_flight_result r;
	struct ap_diag d, ds;
	size_t k, ok;

	for (k = 0; k < 3; k++)
		mr[0][k] = mr[1][k] = m.v.stage[k].mr_max;
	mr[0][2] = 0.5 * m.v.stage[2].mr_max; /* a shorter flight first: it lands in budget */
	ap_flight_opts_default(&o);
	o.max_steps = 119828; /* the paper's flight takes 119,828 steps: the last one is over */
	ck_assert_int_eq(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &ds), AP_ESIM);
	ck_assert_int_eq(ap_batch_fly(&m.v, (const double (*)[AP_MAX_STAGES])mr, 2, &m.atm, &m.aero, &o, out, &ok, &d),
	                 AP_ESIM);
	ck_assert_str_eq(d.msg, ds.msg);
	ck_assert_uint_eq(ok, 1);
	o.max_steps = 119829;
	both_ways(&m.v, &o, "max", "max", "half:max:1");
}
END_TEST

/* A whole sweep on two threads (batched) against single flights of its points. */
START_TEST(test_batch_sweep)
{
	struct ap_flight_opts o;
	struct ap_range r[3];
	struct ap_sweep s;
	struct ap_diag d;
	size_t i, k;

	ap_flight_opts_default(&o);
	for (k = 0; k < 3; k++)
		ck_assert_int_eq(ap_range_parse(&r[k], "half:max:1", m.v.stage[k].mr_max, k + 1, &d), AP_OK);
	ck_assert_msg(ap_sweep_run(&m.v, &m.atm, &m.aero, &o, r, 2, NULL, NULL, &s, &d) == AP_OK, "%s", d.msg);
	ck_assert_uint_eq(s.n, 378);
	for (i = 0; i < s.n; i++) {
		struct ap_vehicle vl = m.v;
		struct ap_flight_result res;

		ck_assert_int_eq(ap_vehicle_set_mr(&vl, s.point[i].mr, 3, &d), AP_OK);
		ck_assert_int_eq(ap_flight_run(&vl, &m.atm, &m.aero, &o, &res, NULL, &d), AP_OK);
		ck_assert(memcmp(&res.apogee, &s.point[i].apogee, sizeof res.apogee) == 0);
		ck_assert(memcmp(&res.t_apogee, &s.point[i].t_apogee, sizeof res.t_apogee) == 0);
		ck_assert(memcmp(&s.point[i].mr_overall, &(double){ ap_vehicle_mr_overall(&vl) }, sizeof(double)) == 0);
	}
	ap_sweep_free(&s);
}
END_TEST

/* The single flight's two Euler paths: the fast one (no trace: held table segments, state
 * in registers) and the generic one (a trace: run_phase, hunting the tables) give the
 * same result to the bit, every field of it but the count of right-hand-side evaluations
 * (memcmp of the whole struct), over grid
 * corners, no drag, uniform gravity, a t_max, and the atmospheres the fast path hunts
 * (log density) or holds (the paper's table, and the 1976 standard's knots). */
START_TEST(test_fast_generic_agree)
{
	static const char *const mrs[] = { "max", "half" };
	struct ap_flight_opts o;
	struct ap_flight_result r, rt;
	struct ap_trace tr;
	struct ap_atmos us;
	struct ap_diag d;
	int k, c;

	ap_trace_init(&tr);
	ck_assert_msg(ap_atmos_load_us1976(&us, tu_path("data"), &d) == AP_OK, "%s", d.msg);
	for (c = 0; c < 6; c++)
		for (k = 0; k < 4; k++) {
			struct ap_vehicle vl = m.v;
			double mr[3];
			int i;

			for (i = 0; i < 3; i++)
				ck_assert_int_eq(ap_stage_mr_parse(mrs[(k >> (i % 2)) & 1], vl.stage[i].mr_max, &mr[i]), 0);
			ck_assert_int_eq(ap_vehicle_set_mr(&vl, mr, 3, &d), AP_OK);
			ap_flight_opts_default(&o);
			o.drag = c != 1;
			o.gravity = c == 2 ? AP_GRAVITY_UNIFORM : AP_GRAVITY_INVERSE_SQUARE;
			o.t_max = c == 3 ? 600 : INFINITY;
			ck_assert_int_eq(ap_atmos_set_log_density(&m.atm, c == 4, &d), AP_OK);
			ck_assert_int_eq(ap_flight_run(&vl, c == 5 ? &us : &m.atm, &m.aero, &o, &r, NULL, &d), AP_OK);
			o.trace_interval = 10.0;
			ck_assert_int_eq(ap_flight_run(&vl, c == 5 ? &us : &m.atm, &m.aero, &o, &rt, &tr, &d), AP_OK);
			rt.rhs_evals = r.rhs_evals; /* the event searches' evaluations differ (as before the held
			                               segments: 120,837 against 120,591 on the paper's flight) */
			ck_assert_msg(memcmp(&r, &rt, sizeof r) == 0, "case %d, corner %d: apogee %.17g / %.17g, steps %llu / %llu",
			              c, k, r.apogee, rt.apogee, r.steps, rt.steps);
		}
	ck_assert_int_eq(ap_atmos_set_log_density(&m.atm, 0, &d), AP_OK);
	ap_atmos_free(&us);
	ap_trace_free(&tr);
}
END_TEST

static Suite *batch_suite(void)
{
	Suite *s = suite_create("batch");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_add_unchecked_fixture(core, setup, teardown);
	tcase_add_unchecked_fixture(limits, setup, teardown);
	tcase_set_timeout(core, 300);
	tcase_set_timeout(limits, 300);
	tcase_add_test(core, test_batch_fig5);
	tcase_add_test(core, test_batch_sweep);
	tcase_add_test(core, test_batch_options);
	tcase_add_test(core, test_fast_generic_agree);
	tcase_add_test(limits, test_batch_no_liftoff);
	tcase_add_test(limits, test_batch_escape_t_max);
	tcase_add_test(limits, test_batch_budget);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(batch_suite());
}
