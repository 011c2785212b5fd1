/* cmd_sweep.c: `apogee sweep`: fly a grid of stage mass fractions and report the best
 * flight and the range of apogees (the paper's Figs. 5 and 8). */
#include <config.h>

#include "cli.h"
#include "atomic.h"
#include "export.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Sweeps estimated above this ask for confirmation (or --yes without a terminal). */
#define CONFIRM_SECONDS 180.0

/* The named options before the --mrN ones: the common ones plus eight of sweep's own. */
#define NFIXED_OPTS (CLI_NCOMMON_OPTS + 8)

static int usage(void)
{
	printf("Usage: apogee sweep [--mr1 R] [--mr2 R] [--mr3 R] [OPTION]...\n"
	       "       apogee sweep --vary KEY=MIN:MAX:STEP [OPTION]...\n"
	       "Fly every combination of the stages' mass fractions and print the best flight and\n"
	       "the range of apogees. R is MIN:MAX:STEP or a single value; MIN, MAX and the value\n"
	       "may be 'half' or 'max' (of the motor's maximum mass fraction). A range includes\n"
	       "both ends: points from MIN by STEP, never past MAX, and MAX itself. A stage without\n"
	       "a range keeps the vehicle's mass fraction (or --mr's).\n\n"
	       "  --mrN R           range of stage N's mass fraction (N = 1 .. number of stages)\n"
	       "  --mr A,B,C        fixed mass fractions for the stages without a range (each a\n"
	       "                    number, 'max' or 'half')\n"
	       "  --vary KEY=R      instead of mass fractions, fly one input over R (MIN:MAX:STEP,\n"
	       "                    MAX included): payload_kg, a [launch] key (latitude_deg,\n"
	       "                    altitude_m, speed_mps, mach, flight_path_angle_deg, heading_deg,\n"
	       "                    ignition_delay_s, ...) or a steering key (pitch_kick_deg,\n"
	       "                    turn_start_s, turn_start_altitude_m, elevation_deg, azimuth_deg)\n"
	       "                    for every stage that steers so, or stageN.KEY for one; prints\n"
	       "                    each flight's apogee, perigee, end and downrange\n"
	       "  --json            print JSON: every flight, the best flight, the apogee range\n"
	       "  --csv FILE        write every flight (mass fractions, apogee) to FILE\n"
	       "  --threads N       flights flown at once (default: the number of processors)\n"
	       "  --quiet           no estimate, progress bar or timing on stderr\n"
	       "  --yes             run a long sweep without asking\n"
	       CLI_HELP_ACCURACY
	       "                    (found once, on the vehicle as given, for every flight)\n\n"
	       "Example, the paper's Fig. 5 grid:\n"
	       "  apogee sweep --mr1 half:max:1 --mr2 half:max:1 --mr3 half:max:1\n"
	       "and the air launch's payload to orbit:\n"
	       "  apogee sweep --vehicle pegasus-xl-air-launch --vary payload_kg=400:900:50\n\n%s",
	       cli_common_help);
	return cli_finish_stdout(EXIT_OK);
}

int cli_confirm(double estimate, int assume_yes, const char *what)
{
	char buf[64], when[64];

	if (!(estimate > CONFIRM_SECONDS) || assume_yes)
		return 1;
	cli_format_duration(when, sizeof when, estimate);
	if (!isatty(STDIN_FILENO) || !isatty(STDERR_FILENO)) {
		cli_usage_error("this %s is estimated to take %s; add --yes to run it without a terminal", what, when);
		return 0;
	}
	fprintf(stderr, "This %s is estimated to take %s. Start it? [y/N]: ", what, when);
	if (!fgets(buf, sizeof buf, stdin) || (buf[0] != 'y' && buf[0] != 'Y')) {
		fprintf(stderr, "apogee: %s not started\n", what);
		return 0;
	}
	return 1;
}

/* cli_flight_estimate, for one flight (sweep 0) or one point of a sweep (1: ap_sweep_pilot,
 * flown to its apogee and batched as the sweep flies it). */
static int estimate_one(const struct cli_model *m, const struct ap_vehicle *v, const struct ap_flight_opts *o,
                        int sweep, double *seconds)
{
	unsigned long long pilot, budget = o->max_steps ? o->max_steps : AP_FLIGHT_MAX_STEPS;
	double steps, t0 = cli_now(), t1, per_step = INFINITY, spent = 0;
	struct ap_diag d;
	enum ap_status st;
	int k;

	/* a sweep's point may take microseconds (dopri5): the first pilot's cold start would
	 * be most of its time, so a short pilot is flown again (up to 5 in all, 2 ms) and the
	 * fastest taken */
	for (k = 0; k < (sweep ? 5 : 1) && spent < 2e-3; k++, t0 = t1) {
		if ((st = sweep ? ap_sweep_pilot(v, &m->atm, &m->aero, o, &steps, &pilot, &d)
		                : ap_flight_estimate(v, &m->atm, &m->aero, o, &steps, &pilot, &d)) != AP_OK) {
			if (st == AP_ECANCEL) /* a signal: the caller says so, and main ends by it */
				return EXIT_FAIL;
			cli_error("%s", d.msg);
			return st == AP_EINVAL ? EXIT_USAGE : EXIT_FAIL;
		}
		t1 = cli_now();
		spent += t1 - t0;
		per_step = fmin(per_step, (t1 - t0) / (double)(pilot ? pilot : 1));
	}
	if (steps >= (double)budget && o->gravity == AP_GRAVITY_NONE && !(o->t_max <= AP_FLIGHT_T_CAP)) {
		cli_error("with --gravity none nothing brings the vehicle down, so the flight would run to the %g s cap "
		          "(about %.3g steps, more than its budget of %llu): give --t-max", AP_FLIGHT_T_CAP, steps, budget);
		return EXIT_USAGE;
	}
	if (steps >= (double)budget) {
		cli_error("this flight would take about %.3g steps, more than its budget of %llu (--max-steps); take a "
		          "longer step%s or raise --max-steps", steps, budget,
		          o->method == AP_METHOD_DOPRI5 ? " (a larger --rtol)" : " (--dt)");
		return EXIT_USAGE;
	}
	*seconds = per_step * steps;
	return EXIT_OK;
}

int cli_flight_estimate(const struct cli_model *m, const struct ap_vehicle *v, const struct ap_flight_opts *o,
                        double *seconds)
{
	return estimate_one(m, v, o, 0, seconds);
}

/* Estimate the whole sweep from a pilot of the grid's first point, flown as the sweep flies it. */
double cli_sweep_estimate(struct cli_model *m, const struct cli_common *c,
                          const struct ap_range *ranges, unsigned threads)
{
	size_t total = ap_sweep_count(ranges, m->vehicle.nstages);
	struct ap_vehicle v = m->vehicle;
	double mr[AP_MAX_STAGES], one;
	size_t i;

	for (i = 0; i < v.nstages; i++)
		mr[i] = ranges[i].min;
	if (ap_vehicle_set_mr(&v, mr, v.nstages, NULL) != AP_OK)
		return NAN;
	if (estimate_one(m, &v, &c->opts, 1, &one) != EXIT_OK)
		return NAN;
	return one * (double)total / (double)(threads < total ? threads : total);
}

/* Where a streamed sweep's points go: the CSV file and the JSON on stdout. */
struct sink {
	FILE *csv;
	struct ap_json *json;
	size_t nstages;
};

static int sink_point(void *user, size_t index, const struct ap_sweep_point *p)
{
	struct sink *k = user;

	(void)index;
	if (k->csv) {
		ap_export_sweep_csv_row(k->csv, p, k->nstages);
		if (ferror(k->csv))
			return -1;
	}
	if (k->json)
		ap_export_sweep_point_json(k->json, p, k->nstages);
	return 0;
}

static void print_summary(const struct ap_sweep *s, const struct ap_range *ranges,
                          const struct ap_flight_opts *o)
{
	const struct ap_sweep_point *lo = &s->worst_point, *hi = &s->best_point;
	size_t i, n = s->best_vehicle.nstages;

	printf("Simulation Data:\n Stage mass fractions: ");
	for (i = 0; i < n; i++) {
		if (ranges[i].max > ranges[i].min)
			printf("%s[%.4f-%.4f step %g]", i ? ", " : "", ranges[i].min, ranges[i].max, ranges[i].step);
		else
			printf("%s%.4f", i ? ", " : "", ranges[i].min);
	}
	printf("\n Flights:              %zu\n", s->n);
	if (isfinite(lo->apogee) && isfinite(hi->apogee))
		printf(" Trajectory Range:     %.3f-%.3f km (lowest at overall MR %.4f, highest at %.4f)\n\n",
		       lo->apogee / 1000, hi->apogee / 1000, lo->mr_overall, hi->mr_overall);
	else /* as the flight data says "not reached" */
		printf(" Trajectory Range:     not reached (no flight of the grid reaches its apogee)\n\n");
	cli_warn_backpressure(&s->best_vehicle, &s->best_result);
	cli_print_flight(stdout, "Best Flight Data", &s->best_vehicle, o, &s->best_result);
}

int cli_run_sweep(struct cli_model *m, const struct cli_common *c, const struct ap_range *ranges,
                  const struct cli_sweep_args *a)
{
	struct cli_progress prog;
	struct ap_atomic_file csv;
	struct ap_json json;
	struct sink k = { NULL, NULL, m->vehicle.nstages };
	struct ap_sweep s;
	struct ap_diag d;
	size_t total;
	enum ap_status ss;
	double estimate;
	char buf[64];

	if (ap_sweep_count_checked(ranges, m->vehicle.nstages, &total, &d) != AP_OK)
		return cli_usage_error("%s", d.msg);
	cli_signals_poll(1); /* the flights check c->opts.cancel */
	estimate = cli_sweep_estimate(m, c, ranges, a->threads);
	cli_signals_poll(0);
	if (isnan(estimate))
		return EXIT_USAGE; /* the flight's estimate said why */
	if (a->preamble) {
		cli_format_duration(buf, sizeof buf, estimate);
		fprintf(stderr, "Number of flights: %zu\nEstimated run time: %s (%u thread%s)\n", total, buf, a->threads,
		        a->threads == 1 ? "" : "s");
	}
	if (!cli_confirm(estimate, a->assume_yes, "sweep"))
		return EXIT_USAGE;
	if (a->csv) {
		if (cli_output_check(a->csv) != EXIT_OK)
			return EXIT_USAGE;
		if (ap_atomic_open(&csv, a->csv, &d) != AP_OK) {
			cli_error("%s", d.msg);
			return EXIT_FAIL;
		}
		k.csv = csv.f;
		ap_export_sweep_csv_header(csv.f, k.nstages);
	}
	if (a->json) { /* streamed: the flights first, the best flight and the range after */
		ap_json_init(&json, stdout);
		ap_json_object(&json, NULL);
		ap_json_array(&json, "flights");
		k.json = &json;
	}
	cli_progress_init(&prog, !a->progress);
	cli_signals_poll(1);
	ss = ap_sweep_stream(&m->vehicle, &m->atm, &m->aero, &c->opts, ranges, a->threads, 0, sink_point, &k,
	                     cli_progress_cb, &prog, &s, &d);
	if (ss != AP_OK) {
		cli_progress_end(&prog);
		if (a->csv)
			ap_atomic_abort(&csv);
		cli_signals_poll(0); /* after a signal: "interrupted", and the program ends by it */
		cli_error("%s", d.msg);
		return EXIT_FAIL;
	}
	cli_signals_poll(0);
	if (a->timing) {
		cli_format_duration(buf, sizeof buf, cli_now() - prog.t_start);
		fprintf(stderr, "Execution time: %s\n", buf);
	}
	if (a->csv && ap_atomic_commit(&csv, &d) != AP_OK) {
		cli_error("%s", d.msg);
		ap_sweep_free(&s);
		return EXIT_FAIL;
	}
	if (a->json)
		ap_export_sweep_json_tail(&json, &s, &c->opts);
	else
		print_summary(&s, ranges, &c->opts);
	ap_sweep_free(&s);
	return EXIT_OK;
}

unsigned cli_default_threads(void)
{
	long n = sysconf(_SC_NPROCESSORS_ONLN);

	return n < 1 ? 1 : n > AP_SWEEP_MAX_THREADS ? AP_SWEEP_MAX_THREADS : (unsigned)n;
}

/* --vary KEY=MIN:MAX:STEP (or KEY=VALUE) into 'key' and 'r'; prints the error and
 * returns -1 if malformed. */
static int parse_vary(const char *text, char *key, size_t size, struct ap_range *r)
{
	const char *eq = strchr(text, '=');
	char buf[256], *p[3], *save = NULL;
	double x[3];
	int n = 0, i;

	if (!eq || eq == text || (size_t)(eq - text) >= size || strlen(eq + 1) >= sizeof buf) {
		cli_usage_error("--vary '%s': write KEY=MIN:MAX:STEP (e.g. pitch_kick_deg=0:10:1)", text);
		return -1;
	}
	memcpy(key, text, (size_t)(eq - text));
	key[eq - text] = '\0';
	strcpy(buf, eq + 1);
	for (char *tok = strtok_r(buf, ":", &save); tok && n < 3; tok = strtok_r(NULL, ":", &save))
		p[n++] = tok;
	if (strtok_r(NULL, ":", &save) || (n != 1 && n != 3) || strstr(eq + 1, "::") || eq[1] == ':' ||
	    eq[strlen(eq) - 1] == ':') {
		cli_usage_error("--vary '%s': write KEY=MIN:MAX:STEP or KEY=VALUE", text);
		return -1;
	}
	for (i = 0; i < n; i++)
		if (cli_number("--vary", p[i], &x[i]) != 0)
			return -1;
	*r = n == 1 ? (struct ap_range){ x[0], x[0], 1 } : (struct ap_range){ x[0], x[1], x[2] };
	if (n == 3 && !(x[1] >= x[0])) {
		cli_usage_error("--vary %s: MIN %g is above MAX %g", key, x[0], x[1]);
		return -1;
	}
	if (n == 3 && !(x[2] > 0)) {
		cli_usage_error("--vary %s: STEP %g must be above 0", key, x[2]);
		return -1;
	}
	if (ap_range_count(r) > 1000000) {
		cli_usage_error("--vary %s: %zu points; at most 1000000", key, ap_range_count(r));
		return -1;
	}
	return 0;
}

/* A number for the text table, '-' where there is none (NAN: not reached). */
static void cell(char *buf, size_t size, double x, int decimals)
{
	if (isfinite(x))
		snprintf(buf, size, "%.*f", decimals, x);
	else
		snprintf(buf, size, "-");
}

/* A CSV cell: the shortest round-trip number, empty where there is none. */
static void csv_cell(char *buf, size_t size, double x)
{
	if (isfinite(x))
		ap_format_double(buf, size, x);
	else
		buf[0] = '\0';
}

struct vary_out {
	const char *key;
	const struct ap_range *range;
	const struct ap_vary_point *pt;
	size_t n, best;
	const struct ap_vehicle *v;
	const struct ap_flight_opts *o;
};

static void vary_csv(FILE *f, const void *arg)
{
	const struct vary_out *w = arg;
	size_t i;

	fprintf(f, "%s,apogee (m),t_apogee (s),h_max (m),perigee (m),orbit apogee (m),downrange (m),t_orbit (s),end\n",
	        w->key);
	for (i = 0; i < w->n; i++) {
		const struct ap_flight_result *r = &w->pt[i].result;
		char b[9][40];

		csv_cell(b[0], sizeof b[0], w->pt[i].value);
		csv_cell(b[1], sizeof b[1], r->apogee);
		csv_cell(b[2], sizeof b[2], r->t_apogee);
		csv_cell(b[3], sizeof b[3], r->h_max);
		csv_cell(b[4], sizeof b[4], r->orbit_final.perigee_alt_m);
		csv_cell(b[5], sizeof b[5], r->orbit_final.apogee_alt_m);
		csv_cell(b[6], sizeof b[6], r->final.downrange_m);
		csv_cell(b[7], sizeof b[7], r->t_orbit);
		fprintf(f, "%s,%s,%s,%s,%s,%s,%s,%s,%s\n", b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7],
		        ap_flight_end_name(r->end));
	}
}

static void vary_json(const struct vary_out *w)
{
	struct ap_json j;
	size_t i;

	ap_json_init(&j, stdout);
	ap_json_object(&j, NULL);
	ap_json_object(&j, "vary");
	ap_json_string(&j, "key", w->key);
	ap_json_number(&j, "min", w->range->min);
	ap_json_number(&j, "max", w->range->max);
	ap_json_number(&j, "step", w->range->max > w->range->min ? w->range->step : NAN);
	ap_json_end(&j, '}');
	ap_json_array(&j, "points");
	for (i = 0; i < w->n; i++) {
		const struct ap_flight_result *r = &w->pt[i].result;

		ap_json_object(&j, NULL);
		ap_json_number(&j, "value", w->pt[i].value);
		ap_json_number(&j, "apogee_m", r->apogee);
		ap_json_number(&j, "t_apogee_s", r->t_apogee);
		ap_json_number(&j, "h_max_m", r->h_max);
		ap_json_number(&j, "perigee_alt_m", r->orbit_final.perigee_alt_m);
		ap_json_number(&j, "orbit_apogee_alt_m", r->orbit_final.apogee_alt_m);
		ap_json_number(&j, "downrange_m", r->final.downrange_m);
		ap_json_number(&j, "t_orbit_s", r->t_orbit);
		ap_json_string(&j, "end", ap_flight_end_name(r->end));
		ap_json_end(&j, '}');
	}
	ap_json_end(&j, ']');
	ap_json_number(&j, "best_value", w->pt[w->best].value);
	ap_json_object(&j, "best");
	ap_export_flight_members(&j, w->v, w->o, &w->pt[w->best].result);
	ap_json_end(&j, '}');
	ap_json_end(&j, '}');
	fputc('\n', stdout);
}

/* sweep --vary: one input over a range, each flight's headline numbers. */
static int run_vary(struct cli_model *m, struct cli_common *c, const char *text, const struct cli_sweep_args *a)
{
	char key[64];
	struct ap_range r;
	struct ap_vary_point *pt = NULL;
	struct ap_vehicle best_v;
	struct ap_diag d = { "" };
	size_t n = 0, i, best = 0;
	enum ap_status st;
	int rc = EXIT_OK;

	if (parse_vary(text, key, sizeof key, &r) != 0)
		return EXIT_USAGE;
	{ /* the estimate from one flight at MIN, and the question for a long study */
		struct ap_vehicle v = m->vehicle;
		double one, est;
		size_t nf = ap_range_count(&r);
		unsigned th = a->threads < nf ? a->threads : (unsigned)nf;
		int e;

		if (ap_vehicle_set_param(&v, key, r.min, &d) != AP_OK) {
			cli_usage_error("--vary: %s", d.msg);
			return EXIT_USAGE;
		}
		if ((e = cli_flight_estimate(m, &v, &c->opts, &one)) != EXIT_OK)
			return cli_signals_exit(e);
		est = one * (double)nf / (double)(th ? th : 1);
		if (a->preamble) {
			char when[64];

			cli_format_duration(when, sizeof when, est);
			fprintf(stderr, "apogee: %zu flights of %s, about %s\n", nf, key, when);
		}
		if (!cli_confirm(est, a->assume_yes, "sweep"))
			return EXIT_USAGE;
	}
	c->opts.cancel = &cli_cancel;
	cli_signals_poll(1);
	st = ap_vary_run(&m->vehicle, &m->atm, &m->aero, &c->opts, key, &r, a->threads, &pt, &n, &d);
	cli_signals_poll(0);
	if (st != AP_OK) {
		cli_error("--vary %s", d.msg);
		return cli_signals_exit(st == AP_EINVAL || st == AP_EDATA ? EXIT_USAGE : EXIT_FAIL);
	}
	for (i = 1; i < n; i++) /* the highest apogee; a flight without one ranks by its highest altitude */
		if ((isnan(pt[best].result.apogee) ? pt[best].result.h_max : pt[best].result.apogee) <
		    (isnan(pt[i].result.apogee) ? pt[i].result.h_max : pt[i].result.apogee))
			best = i;
	best_v = m->vehicle;
	ap_vehicle_set_param(&best_v, key, pt[best].value, &d);
	{
		const struct vary_out w = { key, &r, pt, n, best, &best_v, &c->opts };

		if (a->csv && cli_write_file(a->csv, vary_csv, &w) != EXIT_OK)
			rc = EXIT_FAIL;
		if (a->json) {
			vary_json(&w);
		} else {
			printf("Simulation Data:\n Varied:               %s from %g to %g%s", key, r.min, r.max,
			       r.max > r.min ? "" : "\n");
			if (r.max > r.min)
				printf(" by %g\n", r.step);
			printf(" Flights:              %zu\n\n", n);
			printf(" %16s  %12s  %12s  %12s  %15s  %s\n", key, "apogee (km)", "t_apogee (s)", "perigee (km)",
			       "downrange (km)", "end");
			for (i = 0; i < n; i++) {
				const struct ap_flight_result *q = &pt[i].result;
				char b[4][32];

				cell(b[0], sizeof b[0], q->apogee / 1000, 3);
				cell(b[1], sizeof b[1], q->t_apogee, 2);
				cell(b[2], sizeof b[2], q->orbit_final.perigee_alt_m / 1000, 3);
				cell(b[3], sizeof b[3], q->final.downrange_m / 1000, 3);
				printf(" %16g  %12s  %12s  %12s  %15s  %s\n", pt[i].value, b[0], b[1], b[2], b[3],
				       ap_flight_end_name(q->end));
			}
			printf("\n");
			cli_print_flight(stdout, "Best Flight Data", &best_v, &c->opts, &pt[best].result);
		}
	}
	free(pt);
	return rc;
}

int cmd_sweep(int argc, char **argv)
{
	struct option longopts[] = {
		CLI_COMMON_LONGOPTS,
		{ "mr", required_argument, NULL, OPT_MR },
		{ "json", no_argument, NULL, OPT_JSON },
		{ "csv", required_argument, NULL, OPT_CSV },
		{ "threads", required_argument, NULL, OPT_THREADS },
		{ "quiet", no_argument, NULL, OPT_QUIET },
		{ "yes", no_argument, NULL, OPT_YES },
		{ "accuracy", required_argument, NULL, OPT_ACCURACY },
		{ "vary", required_argument, NULL, OPT_VARY },
		[NFIXED_OPTS + AP_MAX_STAGES] = { NULL, 0, NULL, 0 }
	};
	static char names[AP_MAX_STAGES][8];
	const char *range_text[AP_MAX_STAGES] = { NULL }, *vary = NULL, *mr_opt = NULL;
	struct ap_range ranges[AP_MAX_STAGES];
	struct cli_common c;
	struct cli_model m;
	struct ap_diag d;
	struct cli_sweep_args a = { cli_default_threads(), 1, 1, 1, 0, 0, NULL };
	int opt, st, k;
	size_t i;

	for (k = 0; k < AP_MAX_STAGES; k++) { /* --mr1 .. --mr16 */
		snprintf(names[k], sizeof names[k], "mr%d", k + 1);
		longopts[NFIXED_OPTS + k] = (struct option){ names[k], required_argument, NULL, OPT_MR_N + k };
	}
	cli_common_init(&c);
	while ((opt = cli_getopt(argc, argv, "", longopts)) != -1) {
		if (opt == OPT_HELP)
			return usage();
		if (opt == '?')
			return EXIT_USAGE;
		if (opt >= OPT_MR_N && opt < OPT_MR_N + AP_MAX_STAGES) {
			range_text[opt - OPT_MR_N] = optarg;
		} else if (opt == OPT_JSON) {
			a.json = 1;
		} else if (opt == OPT_CSV) {
			a.csv = optarg;
		} else if (opt == OPT_QUIET) {
			a.preamble = a.progress = a.timing = 0;
		} else if (opt == OPT_YES) {
			a.assume_yes = 1;
		} else if (opt == OPT_THREADS) {
			if (cli_threads(optarg, &a.threads) != 0)
				return EXIT_USAGE;
		} else if (opt == OPT_ACCURACY) {
			if (cli_accuracy(&c, optarg) != 0)
				return EXIT_USAGE;
		} else if (opt == OPT_VARY) {
			vary = optarg;
		} else if (cli_common_option(&c, opt, optarg) != 1) {
			return EXIT_USAGE;
		}
	}
	if (optind < argc)
		return cli_usage_error("sweep: unexpected argument '%s'", argv[optind]);
	(void)mr_opt;
	if (vary)
		for (k = 0; k < AP_MAX_STAGES; k++)
			if (range_text[k])
				return cli_usage_error("--vary and --mr%d: vary one input or sweep the mass fractions, not both",
				                       k + 1);
	if ((st = cli_model_load(&m, &c)) != EXIT_OK)
		return st;
	if ((st = cli_apply_accuracy(&c, &m, !a.preamble)) != EXIT_OK)
		goto out;
	if (vary) {
		st = cli_finish_stdout(run_vary(&m, &c, vary, &a));
		goto out;
	}
	st = EXIT_USAGE;
	for (k = (int)m.vehicle.nstages; k < AP_MAX_STAGES; k++)
		if (range_text[k]) {
			cli_usage_error("--mr%d: the vehicle '%s' has only %zu stages", k + 1, m.vehicle.name,
			                m.vehicle.nstages);
			goto out;
		}
	for (i = 0; i < m.vehicle.nstages; i++) {
		const struct ap_stage *s = &m.vehicle.stage[i];

		if (!range_text[i]) {
			ranges[i] = (struct ap_range){ s->mr, s->mr, 1 };
		} else if (ap_range_parse(&ranges[i], range_text[i], s->mr_max, i + 1, &d) != AP_OK) {
			cli_usage_error("--mr%zu: %s", i + 1, d.msg);
			goto out;
		}
	}
	st = cli_run_sweep(&m, &c, ranges, &a);
	st = cli_finish_stdout(st);
out:
	cli_model_free(&m);
	return st;
}
