/* check_dispersion.c: Monte Carlo dispersions: no spread flies the nominal flight to the
 * bit, a sample's inputs are nominal + the documented draw, threads and strides hand on
 * the same samples in index order, the summary's percentiles, Wilks bounds and proportion
 * intervals of a hand-computed case, and the definition's errors name the file and line. */
#include <config.h>

#include <string.h>

#include "dispersion.h"
#include "testutil.h"

static void def_load_ok(struct ap_disp_def *d, const char *rel, const struct tu_model *m)
{
	struct ap_diag dg = { "" };

	ck_assert_msg(ap_disp_def_load(d, tu_path(rel), &dg) == AP_OK, "%s", dg.msg);
	ck_assert_msg(ap_disp_bind(d, &m->v, &d->opts, &dg) == AP_OK, "%s", dg.msg);
}

START_TEST(test_no_spread_is_the_nominal_flight)
{
	static struct ap_disp_def d;
	struct tu_model m;
	struct ap_flight_opts o;
	struct ap_flight_result r;
	struct ap_disp_sample s;
	struct ap_diag dg = { "" };
	uint64_t i;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	def_load_ok(&d, "tests/fixtures/dispersion-none.ini", &m);
	ck_assert_uint_eq(d.samples, 5);
	ck_assert_uint_eq(d.seed, 1);
	ck_assert_uint_eq(d.nout, AP_DISP_NOUT_1D);
	/* the default method: dopri5 at its defaults, as `fly --method dopri5` flies */
	ap_flight_opts_default(&o);
	o.method = AP_METHOD_DOPRI5;
	ck_assert_int_eq(d.opts.method, AP_METHOD_DOPRI5);
	ck_assert(d.opts.rtol == o.rtol && d.opts.atol == o.atol);
	ck_assert(ap_flight_run(&m.v, &m.atm, &m.aero, &o, &r, NULL, &dg) == AP_OK);
	for (i = 0; i < d.samples; i++) {
		ck_assert(ap_disp_fly(&d, &m.v, &m.atm, &m.aero, &d.opts, i, &s) == AP_OK);
		ck_assert(!s.failed);
		ck_assert_msg(s.out[AP_DISP_APOGEE] == r.apogee, "%.17g against %.17g", s.out[AP_DISP_APOGEE], r.apogee);
		ck_assert(s.out[AP_DISP_T_IMPACT] == r.t_impact && s.out[AP_DISP_Q_MAX] == r.q_max_ascent);
	}
	tu_model_free(&m);
}
END_TEST

START_TEST(test_zero_deviation_inputs_are_nominal)
{
	/* every input kind at a deviation of exactly 0 (a degenerate uniform the parser would
	 * refuse, set here by hand): the nominal flight to the bit, through ap_disp_fly */
	static const char *names[] = { "payload_kg", "stage1.thrust_scale", "stage2.burn_time_scale",
		                       "stage3.propellant_scale", "stage1.inert_scale", "cd_scale", "density_scale" };
	static struct ap_disp_def d;
	struct tu_model m;
	struct ap_flight_result r;
	struct ap_disp_sample s;
	struct ap_diag dg = { "" };
	size_t k;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	def_load_ok(&d, "tests/fixtures/dispersion-none.ini", &m);
	for (k = 0; k < sizeof names / sizeof names[0]; k++) {
		struct ap_disp_input *in = &d.input[k];

		snprintf(in->name, sizeof in->name, "%s", names[k]);
		in->dist = (struct ap_dist){ AP_DIST_UNIFORM, 0, 0, 0, 0 };
		in->hash = ap_rng_name_hash(names[k]);
		in->line = 1;
	}
	d.ninputs = k;
	ck_assert_msg(ap_disp_bind(&d, &m.v, &d.opts, &dg) == AP_OK, "%s", dg.msg);
	ck_assert(ap_flight_run(&m.v, &m.atm, &m.aero, &d.opts, &r, NULL, &dg) == AP_OK);
	ck_assert(ap_disp_fly(&d, &m.v, &m.atm, &m.aero, &d.opts, 3, &s) == AP_OK);
	ck_assert_double_eq(s.value[0], 3000);
	ck_assert_double_eq(s.value[1], 1);
	ck_assert_msg(!s.failed && s.out[AP_DISP_APOGEE] == r.apogee, "%.17g against %.17g", s.out[AP_DISP_APOGEE],
	              r.apogee);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_sample_values_are_nominal_plus_draw)
{
	static struct ap_disp_def d;
	struct tu_model m;
	double v[AP_DISP_MAX_INPUTS];
	size_t k;
	uint64_t i;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	def_load_ok(&d, "tests/fixtures/dispersion-small.ini", &m);
	ck_assert_uint_eq(d.ninputs, 7);
	ck_assert(d.seed == UINT64_MAX); /* 18446744073709551615 read whole */
	ck_assert_str_eq(d.input[6].name, "payload_kg");
	ck_assert(d.input[0].scale && !d.input[6].scale);
	ck_assert_double_eq(d.input[6].nominal, 3000);
	ck_assert(d.opts.rtol == 1e-8);
	for (i = 0; i < 20; i++) {
		ap_disp_sample_values(&d, i, v);
		for (k = 0; k < d.ninputs; k++) {
			double x = ap_dist_draw(&d.input[k].dist, d.seed, i, ap_rng_name_hash(d.input[k].name));

			ck_assert(v[k] == (k < 6 ? 1 + x : 3000 + x));
		}
		ck_assert(v[5] >= 0.8 && v[5] <= 1.2);     /* cd_scale: truncnormal -0.2 0.2 */
		ck_assert(v[4] >= 0.99 && v[4] <= 1.01);   /* stage2.inert_scale: uniform -0.01 0.01 */
		ck_assert(v[6] >= 2950 && v[6] <= 3050);   /* payload: triangular -50 0 50 */
	}
	tu_model_free(&m);
}
END_TEST

struct collect {
	size_t n;
	uint64_t index[64];
	double apogee[64];
};

static int collect_fn(void *user, const struct ap_disp_sample *s)
{
	struct collect *c = user;

	c->index[c->n] = s->index;
	c->apogee[c->n++] = s->out[AP_DISP_APOGEE];
	return 0;
}

START_TEST(test_threads_and_strides_agree)
{
	static struct ap_disp_def d;
	static struct collect one, three, shard;
	struct tu_model m;
	struct ap_diag dg = { "" };
	size_t k;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	def_load_ok(&d, "tests/fixtures/dispersion-small.ini", &m);
	ck_assert(ap_disp_run(&d, &m.v, &m.atm, &m.aero, &d.opts, 0, 1, 40, 1, collect_fn, &one, NULL, NULL, &dg) ==
	          AP_OK);
	ck_assert(ap_disp_run(&d, &m.v, &m.atm, &m.aero, &d.opts, 0, 1, 40, 3, collect_fn, &three, NULL, NULL, &dg) ==
	          AP_OK);
	/* shard 2/3: samples 1, 4, 7, ... */
	ck_assert(ap_disp_run(&d, &m.v, &m.atm, &m.aero, &d.opts, 1, 3, 13, 2, collect_fn, &shard, NULL, NULL, &dg) ==
	          AP_OK);
	ck_assert_uint_eq(one.n, 40);
	ck_assert_uint_eq(three.n, 40);
	ck_assert_uint_eq(shard.n, 13);
	for (k = 0; k < 40; k++) {
		ck_assert_uint_eq(one.index[k], k);
		ck_assert_uint_eq(three.index[k], k);
		ck_assert(one.apogee[k] == three.apogee[k]);
	}
	for (k = 0; k < 13; k++) {
		ck_assert_uint_eq(shard.index[k], 1 + 3 * k);
		ck_assert(shard.apogee[k] == one.apogee[1 + 3 * k]);
	}
	/* the spread is real: 1 % thrust moves the apogee by kilometres */
	ck_assert(one.apogee[0] != one.apogee[1] && fabs(one.apogee[0] - one.apogee[1]) > 1);
	tu_model_free(&m);
}
END_TEST

/* The values 1..100 (37 i mod 100 + 1 for sample i), then two failed samples. */
static void add_hand_case(struct ap_disp_acc *a)
{
	double out[AP_DISP_NOUT];
	size_t i, k;

	for (i = 0; i < 100; i++) {
		for (k = 0; k < AP_DISP_NOUT; k++)
			out[k] = (double)((i * 37) % 100 + 1); /* 1..100, shuffled */
		ap_disp_acc_add(a, out, 0, "");
	}
	ap_disp_acc_add(a, out, 1, "flight: simulation failed");
	ap_disp_acc_add(a, out, 1, "flight: simulation failed");
}

/* The hand case's numbers (see test_summary_hand_case). */
static void assert_hand_case(const struct ap_disp_stat *st)
{
	ck_assert_uint_eq(st->s.n, 100);
	tu_assert_abs(st->s.q[0], 1.99, 1e-12);
	tu_assert_abs(st->s.q[1], 5.95, 1e-12);
	tu_assert_abs(st->s.q[2], 50.5, 1e-12);
	tu_assert_abs(st->s.q[3], 95.05, 1e-12);
	tu_assert_abs(st->s.q[4], 99.01, 1e-12);
	tu_assert_abs(st->s.mean, 50.5, 1e-12);
	tu_assert_abs(st->s.sd, sqrt(100.0 * 101.0 / 12.0), 1e-12);
	ck_assert(st->s.min == 1 && st->s.max == 100);
}

START_TEST(test_summary_hand_case)
{
	/* the values 1, 2, ..., 100 (and two failed samples): type 7 percentiles
	 * 1 + p (n - 1): P1 1.99, P5 5.95, P50 50.5, P95 95.05, P99 99.01; mean 50.5, sd
	 * sqrt(n (n + 1) / 12) = 29.0115; Wilks: P(Bin(100, 0.05) >= 2) = 1 - 0.95^100 -
	 * 100 (0.05) 0.95^99 = 0.9629 >= 0.95 but >= 3 is 0.8817, so rank 2 (value 2, and
	 * 99 above P95); P(Bin(100, 0.01) >= 1) = 1 - 0.99^100 = 0.634: no P1 bound. */
	static struct ap_disp_def d;
	struct ap_disp_acc a;
	struct ap_disp_stat st[AP_DISP_NOUT];
	struct ap_disp_thr_stat ts[AP_DISP_MAX_THRESHOLDS];
	struct ap_diag dg = { "" };
	double z = 1.959963984540054, n = 102, p, c, h;

	memset(&d, 0, sizeof d);
	d.nout = AP_DISP_NOUT_1D;
	d.nthresholds = 1;
	ck_assert(ap_disp_threshold_parse(&d.threshold[0], "top", "apogee_m >= 91", &dg) == AP_OK);
	ck_assert(ap_disp_acc_init(&a, &d, 102, NULL, &dg) == AP_OK);
	add_hand_case(&a);
	ck_assert(ap_disp_acc_summary(&a, 42, st, ts, &dg) == AP_OK);
	assert_hand_case(&st[0]);
	ck_assert(st[0].s.q_lo[2] <= 50.5 && st[0].s.q_hi[2] >= 50.5 && st[0].s.q_hi[2] - st[0].s.q_lo[2] < 30);
	ck_assert_uint_eq(st[0].rank_p5, 2);
	ck_assert(st[0].wilks_p5_lo == 2 && st[0].wilks_p95_hi == 99);
	ck_assert_uint_eq(st[0].rank_p1, 0);
	ck_assert(isnan(st[0].wilks_p1_lo) && isnan(st[0].wilks_p99_hi));
	/* 10 of 102 meet ">= 91" (failed samples count in the denominator); Wilson's interval
	 * (p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n) written out here */
	ck_assert_uint_eq(ts[0].meet, 10);
	ck_assert_uint_eq(ts[0].n, 102);
	p = 10 / n;
	c = (p + z * z / (2 * n)) / (1 + z * z / n);
	h = z * sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
	tu_assert_abs(ts[0].wilson_lo, c - h, 1e-9);
	tu_assert_abs(ts[0].wilson_hi, c + h, 1e-9);
	ck_assert(ts[0].cp_lo < ts[0].wilson_lo && ts[0].cp_hi > ts[0].wilson_hi); /* exact is wider here */
	ck_assert_uint_eq(a.failed, 2);
	ck_assert_uint_eq(a.nreasons, 1);
	ck_assert_str_eq(a.reason[0], "flight: simulation failed");
	ck_assert_uint_eq(a.reason_count[0], 2);
	ap_disp_acc_free(&a);
}
END_TEST

START_TEST(test_spilled_summary_hand_case)
{
	/* the values 1..100 again (two failed samples), kept 10 in memory and the rest spilled:
	 * the same order statistics exactly (P1 1.99 ... P99 99.01, min 1, max 100, the Wilks
	 * bounds 2 and 99), the mean and sd in index order, and the intervals of the exact
	 * bootstrap: the order statistic nearest P5 is x_(6) (h = 4.95: the 6th smallest), and
	 * its 2.5 % point is x_(i) = i for the smallest i with P(Binomial(100, i/100) >= 6) >=
	 * 0.025, summed here term by term. */
	static struct ap_disp_def d;
	struct ap_disp_acc a;
	struct ap_disp_stat st[AP_DISP_NOUT];
	struct ap_disp_thr_stat ts[AP_DISP_MAX_THRESHOLDS];
	struct ap_diag dg = { "" };
	double q[3];
	static const double pq[3] = { 0.05, 0.5, 0.95 };
	size_t i, k, want[2] = { 0, 0 };

	memset(&d, 0, sizeof d);
	d.nout = AP_DISP_NOUT_1D;
	ck_assert(ap_disp_acc_init_mem(&a, &d, 102, 10, NULL, &dg) == AP_OK);
	ck_assert(a.spilled && a.mem == 10);
	add_hand_case(&a);
	ck_assert(ap_disp_acc_summary(&a, 42, st, ts, &dg) == AP_OK);
	assert_hand_case(&st[0]);
	ck_assert(st[0].wilks_p5_lo == 2 && st[0].wilks_p95_hi == 99 && st[0].rank_p5 == 2);
	ck_assert(st[0].s.wilks_lo5 == 2 && st[0].s.wilks_hi95 == 99);
	for (i = 1; i <= 100; i++) {
		double pi = (double)i / 100, tail = 0;

		for (k = 6; k <= 100 && i < 100; k++)
			tail += exp(lgamma(101) - lgamma((double)k + 1) - lgamma((double)(100 - k) + 1) +
			            (double)k * log(pi) + (double)(100 - k) * log1p(-pi));
		if (i == 100)
			tail = 1; /* every resample value is at or below the largest */
		if (!want[0] && tail >= 0.025)
			want[0] = i;
		if (!want[1] && tail >= 0.975)
			want[1] = i;
	}
	ck_assert_msg(st[0].s.q_lo[1] == (double)want[0] && st[0].s.q_hi[1] == (double)want[1],
	              "P5's interval %g to %g, not %zu to %zu", st[0].s.q_lo[1], st[0].s.q_hi[1], want[0], want[1]);
	/* the prefix quantiles: the first 30 samples are (37 i mod 100) + 1 for i < 30 */
	ck_assert(ap_disp_acc_quantiles(&a, 0, 30, pq, 3, q, &dg) == AP_OK);
	{
		double v[30], h;

		for (i = 0; i < 30; i++)
			v[i] = (double)((i * 37) % 100 + 1);
		for (i = 1; i < 30; i++) /* insertion sort */
			for (k = i; k > 0 && v[k - 1] > v[k]; k--) {
				double t = v[k];

				v[k] = v[k - 1], v[k - 1] = t;
			}
		for (i = 0; i < 3; i++) {
			h = 29 * pq[i];
			tu_assert_abs(q[i], v[(size_t)h] + (h - floor(h)) * (v[(size_t)h + 1 < 30 ? (size_t)h + 1 : 29] -
			                                                     v[(size_t)h]), 1e-12);
		}
	}
	ap_disp_acc_free(&a);
}
END_TEST

START_TEST(test_spilled_src_matches_in_memory)
{
	/* the regression coefficients from the streamed sums of a spilled run equal those of
	 * the samples held in memory (stats.c's ap_src), to rounding: the outputs here a
	 * known linear function of the inputs plus a wiggle */
	static struct ap_disp_def d;
	struct ap_disp_acc a, b;
	struct ap_disp_src sa, sb;
	struct tu_model m;
	struct ap_diag dg = { "" };
	double v[AP_DISP_MAX_INPUTS], out[AP_DISP_NOUT];
	size_t i, k, j;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	def_load_ok(&d, "tests/fixtures/dispersion-small.ini", &m);
	d.samples = 3000;
	ck_assert(ap_disp_acc_init_mem(&a, &d, 3000, 3000, NULL, &dg) == AP_OK && !a.spilled);
	ck_assert(ap_disp_acc_init_mem(&b, &d, 3000, 100, NULL, &dg) == AP_OK && b.spilled);
	for (i = 0; i < 3000; i++) {
		ap_disp_sample_values(&d, i, v);
		for (k = 0; k < d.nout; k++) {
			out[k] = 1e6 * (double)(k + 1) + sin((double)i * (double)(k + 1));
			for (j = 0; j < d.ninputs; j++)
				out[k] += (double)(j + 1) * (d.input[j].scale ? 1e5 : 10) * v[j];
		}
		ap_disp_acc_add(&a, out, i % 97 == 5, "flight: simulation failed");
		ap_disp_acc_add(&b, out, i % 97 == 5, "flight: simulation failed");
	}
	ck_assert(ap_disp_acc_src(&a, &d, &sa, &dg) == AP_OK);
	ck_assert(ap_disp_acc_src(&b, &d, &sb, &dg) == AP_OK);
	for (k = 0; k < d.nout; k++) {
		ck_assert(isfinite(sa.r2[k]) && sa.r2[k] > 0.5);
		tu_assert_abs(sb.r2[k], sa.r2[k], 1e-9);
		for (j = 0; j < d.ninputs; j++)
			tu_assert_abs(sb.src[k][j], sa.src[k][j], 1e-9);
	}
	ap_disp_acc_free(&a);
	ap_disp_acc_free(&b);
	tu_model_free(&m);
}
END_TEST

START_TEST(test_stop_check_counts)
{
	/* the stopping rule's counts: 100, 200, 500 times the powers of ten */
	static const size_t yes[] = { 100, 200, 500, 1000, 2000, 5000, 10000, 1000000, 500000000 };
	static const size_t no[] = { 0, 1, 50, 99, 101, 150, 300, 400, 999, 1500, 2500, 20001 };
	size_t i;

	for (i = 0; i < sizeof yes / sizeof yes[0]; i++)
		ck_assert_msg(ap_disp_is_check(yes[i]), "%zu", yes[i]);
	for (i = 0; i < sizeof no / sizeof no[0]; i++)
		ck_assert_msg(!ap_disp_is_check(no[i]), "%zu", no[i]);
}
END_TEST

START_TEST(test_summary_is_reproducible)
{
	/* the bootstrap is keyed by the definition's seed: two summaries of the same values
	 * agree to the bit; another seed moves the intervals */
	static struct ap_disp_def d;
	struct ap_disp_acc a, b;
	struct ap_disp_stat s1[AP_DISP_NOUT], s2[AP_DISP_NOUT], s3[AP_DISP_NOUT];
	struct ap_disp_thr_stat t[AP_DISP_MAX_THRESHOLDS];
	struct ap_diag dg = { "" };
	double out[AP_DISP_NOUT] = { 0 };
	size_t i;

	memset(&d, 0, sizeof d);
	d.nout = 1;
	ck_assert(ap_disp_acc_init(&a, &d, 300, NULL, &dg) == AP_OK);
	ck_assert(ap_disp_acc_init(&b, &d, 300, NULL, &dg) == AP_OK);
	for (i = 0; i < 300; i++) {
		out[0] = sin((double)i) * 100;
		ap_disp_acc_add(&a, out, 0, "");
		ap_disp_acc_add(&b, out, 0, "");
	}
	ck_assert(ap_disp_acc_summary(&a, 9, s1, t, &dg) == AP_OK);
	ck_assert(ap_disp_acc_summary(&b, 9, s2, t, &dg) == AP_OK);
	ck_assert(memcmp(&s1[0].s, &s2[0].s, sizeof s1[0].s) == 0);
	ck_assert(ap_disp_acc_summary(&b, 10, s3, t, &dg) == AP_OK);
	ck_assert(s3[0].s.q[1] == s1[0].s.q[1]);
	ck_assert(s3[0].s.q_lo[1] != s1[0].s.q_lo[1] || s3[0].s.q_hi[1] != s1[0].s.q_hi[1]);
	ck_assert(ap_disp_boot_seed(9, 0) != ap_disp_boot_seed(9, 1));
	ap_disp_acc_free(&a);
	ap_disp_acc_free(&b);
}
END_TEST

static void def_error(const char *rel, const char *needle, int bind)
{
	static struct ap_disp_def d;
	struct tu_model m;
	struct ap_diag dg = { "" };
	enum ap_status st;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	st = ap_disp_def_load(&d, tu_path(rel), &dg);
	if (bind) {
		ck_assert_msg(st == AP_OK, "%s", dg.msg);
		st = ap_disp_bind(&d, &m.v, &d.opts, &dg);
	}
	ck_assert(st == AP_EDATA);
	ck_assert_msg(strstr(dg.msg, needle) != NULL, "'%s' lacks '%s'", dg.msg, needle);
	tu_model_free(&m);
}

START_TEST(test_definition_errors)
{
	def_error("tests/fixtures/dispersion-bad-input.ini", "dispersion-bad-input.ini:5: input 'stage4.thrust_scale'", 1);
	def_error("tests/fixtures/dispersion-bad-dist.ini", "dispersion-bad-dist.ini:5: cd_scale: ", 0);
	def_error("tests/fixtures/dispersion-bad-threshold.ini", "dispersion-bad-threshold.ini:5: threshold.high: '=>'", 0);
	def_error("tests/fixtures/dispersion-no-seed.ini", "no 'seed = S'", 0);
}
END_TEST

START_TEST(test_hash_tells_definitions_apart)
{
	static struct ap_disp_def a, b;
	struct tu_model m;
	struct ap_flight_opts o;

	tu_model_load(&m, "data/vehicles/pegasus-xl.ini");
	def_load_ok(&a, "tests/fixtures/dispersion-small.ini", &m);
	def_load_ok(&b, "tests/fixtures/dispersion-other-seed.ini", &m);
	ck_assert(ap_disp_def_hash(&a, &m.v, &a.opts) == ap_disp_def_hash(&a, &m.v, &a.opts));
	ck_assert(ap_disp_def_hash(&a, &m.v, &a.opts) != ap_disp_def_hash(&b, &m.v, &b.opts));
	o = a.opts;
	o.rtol = 1e-9;
	ck_assert(ap_disp_def_hash(&a, &m.v, &a.opts) != ap_disp_def_hash(&a, &m.v, &o));
	tu_model_free(&m);
}
END_TEST

static Suite *dispersion_suite(void)
{
	Suite *s = suite_create("dispersion");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_add_test(core, test_no_spread_is_the_nominal_flight);
	tcase_add_test(core, test_zero_deviation_inputs_are_nominal);
	tcase_add_test(core, test_sample_values_are_nominal_plus_draw);
	tcase_add_test(core, test_threads_and_strides_agree);
	tcase_add_test(core, test_summary_hand_case);
	tcase_add_test(core, test_stop_check_counts);
	tcase_add_test(core, test_spilled_summary_hand_case);
	tcase_add_test(core, test_spilled_src_matches_in_memory);
	tcase_add_test(core, test_summary_is_reproducible);
	tcase_add_test(limits, test_definition_errors);
	tcase_add_test(limits, test_hash_tells_definitions_apart);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(dispersion_suite());
}
