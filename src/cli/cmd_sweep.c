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

/* The named options before the --mrN ones: the common ones plus seven of sweep's own. */
#define NFIXED_OPTS (CLI_NCOMMON_OPTS + 7)

static int usage(void)
{
	printf("Usage: apogee sweep [--mr1 R] [--mr2 R] [--mr3 R] [OPTION]...\n"
	       "Fly every combination of the stages' mass fractions and print the best flight and\n"
	       "the range of apogees. R is MIN:MAX:STEP or a single value; MIN, MAX and the value\n"
	       "may be 'half' or 'max' (of the motor's maximum mass fraction). A range includes\n"
	       "both ends: points from MIN by STEP, never past MAX, and MAX itself. A stage without\n"
	       "a range keeps the vehicle's mass fraction (or --mr's).\n\n"
	       "  --mrN R           range of stage N's mass fraction (N = 1 .. number of stages)\n"
	       "  --mr A,B,C        fixed mass fractions for the stages without a range (each a\n"
	       "                    number, 'max' or 'half')\n"
	       "  --json            print JSON: every flight, the best flight, the apogee range\n"
	       "  --csv FILE        write every flight (mass fractions, apogee) to FILE\n"
	       "  --threads N       flights flown at once (default: the number of processors)\n"
	       "  --quiet           no estimate, progress bar or timing on stderr\n"
	       "  --yes             run a long sweep without asking\n"
	       CLI_HELP_ACCURACY
	       "                    (found once, on the vehicle as given, for every flight)\n\n"
	       "Example, the paper's Fig. 5 grid:\n"
	       "  apogee sweep --mr1 half:max:1 --mr2 half:max:1 --mr3 half:max:1\n\n%s",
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

int cli_flight_estimate(const struct cli_model *m, const struct ap_vehicle *v, const struct ap_flight_opts *o,
                        double *seconds)
{
	unsigned long long pilot, budget = o->max_steps ? o->max_steps : AP_FLIGHT_MAX_STEPS;
	double steps, t0 = cli_now();
	struct ap_diag d;

	enum ap_status st;

	if ((st = ap_flight_estimate(v, &m->atm, &m->aero, o, &steps, &pilot, &d)) != AP_OK) {
		if (st == AP_ECANCEL) /* a signal: the caller says so, and main ends by it */
			return EXIT_FAIL;
		cli_error("%s", d.msg);
		return st == AP_EINVAL ? EXIT_USAGE : EXIT_FAIL;
	}
	if (steps >= (double)budget) {
		cli_error("this flight would take about %.3g steps, more than its budget of %llu (--max-steps); take a "
		          "longer step%s or raise --max-steps", steps, budget,
		          o->method == AP_METHOD_DOPRI5 ? " (a larger --rtol)" : " (--dt)");
		return EXIT_USAGE;
	}
	*seconds = (cli_now() - t0) / (double)(pilot ? pilot : 1) * steps;
	return EXIT_OK;
}

/* Estimate the whole sweep from one flight of the grid's first point. */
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
	if (cli_flight_estimate(m, &v, &c->opts, &one) != EXIT_OK)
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
	printf(" Trajectory Range:     %.3f-%.3f km (lowest at overall MR %.4f, highest at %.4f)\n\n",
	       lo->apogee / 1000, hi->apogee / 1000, lo->mr_overall, hi->mr_overall);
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
		[NFIXED_OPTS + AP_MAX_STAGES] = { NULL, 0, NULL, 0 }
	};
	static char names[AP_MAX_STAGES][8];
	const char *range_text[AP_MAX_STAGES] = { NULL };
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
		} else if (cli_common_option(&c, opt, optarg) != 1) {
			return EXIT_USAGE;
		}
	}
	if (optind < argc)
		return cli_usage_error("sweep: unexpected argument '%s'", argv[optind]);
	if ((st = cli_model_load(&m, &c)) != EXIT_OK)
		return st;
	if ((st = cli_apply_accuracy(&c, &m, !a.preamble)) != EXIT_OK)
		goto out;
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
