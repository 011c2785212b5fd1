/* cmd_fly.c: `apogee fly`: one flight, summarised as the paper's flight data block, as
 * JSON (--json), and optionally its sampled trace as CSV (--csv FILE). */
#include <config.h>

#include "cli.h"
#include "export.h"

#include <math.h>
#include <stdlib.h>

/* fly's own option, past the shared ones (cli.h) */
enum { OPT_ERROR = 0x4000 };

static int usage(void)
{
	printf("Usage: apogee fly [OPTION]...\n"
	       "Fly one vehicle (default: the paper's best, MR = 14.8073, 11.5534, 8.0905) with the\n"
	       "paper's Euler method and print the flight summary.\n\n"
	       "  --mr A,B,C        stage mass fractions, one per stage: each a number, 'max'\n"
	       "                    (the motor's maximum, shown by 'apogee motors') or 'half'\n"
	       "  --json            print one JSON object (SI units) instead of the summary;\n"
	       "                    events the flight did not reach are null\n"
	       "  --csv FILE        also write the trace (t, h, v, a, Mach, mass, stage) to FILE\n"
	       "  --sample S        trace sampling interval in seconds (default 0.1, at least\n"
	       "                    1e-4; a trace of more than 4 million samples is refused)\n"
	       "  --yes             fly a flight estimated to take over three minutes without asking\n"
	       "  --error           also estimate each headline number's integration error from a\n"
	       "                    second flight at dt/2 (euler, rk4; Richardson) or rtol/100 and\n"
	       "                    atol/100 (dopri5): value minus the better value; with --json\n"
	       "                    the object \"numerical_error\"\n"
	       CLI_HELP_ACCURACY "\n"
	       "The summary and --json (\"validity\") list where the flight left a model's valid\n"
	       "range: a Mach number beyond the drag table, an altitude beyond the atmosphere\n"
	       "table, a net thrust clamped at 0 by back-pressure.\n%s",
	       cli_common_help);
	return cli_finish_stdout(EXIT_OK);
}

static void write_trace(FILE *f, const void *arg)
{
	ap_export_trace_csv(f, arg);
}

/* The ledger's spans, one a line ("Model validity: ..."). */
static void print_validity(const struct ap_validity *l)
{
	char text[512];
	size_t i;

	if (l->n == 0)
		printf("Model validity: within every table's range\n");
	for (i = 0; i < l->n; i++)
		printf("Model validity: %s\n", ap_validity_span_text(&l->span[i], text, sizeof text));
	if (l->dropped)
		printf("Model validity: %zu more spans not kept\n", l->dropped);
}

/* The error bars, one headline number a line. */
static void print_errbar(const struct ap_errbar *e, const struct ap_flight_result *r)
{
	static const char *const what[AP_EB_NKEYS] = {
		"apogee (m)", "apogee time (s)", "100 km going up (s)", "100 km going down (s)", "impact (s)",
		"max q, ascent (Pa)", "max acceleration, ascent (g0)", "max Mach, ascent", "max Mach, descent",
		"final perigee (m)", "final apogee (m)"
	};
	char rerun[96];
	size_t k;

	ap_errbar_rerun_text(e, rerun, sizeof rerun);
	printf("Numerical error (value minus a better value, from a rerun at %s; %s):\n", rerun,
	       e->method == AP_METHOD_DOPRI5 ? "the difference x 100/99" : "Richardson");
	for (k = 0; k < AP_EB_NKEYS; k++) {
		if (!isfinite(e->err[k]))
			continue;
		printf("  %-32s %+.3g", what[k], e->err[k]);
		if (e->step_rounding[k] > 0)
			printf(" (+/- %.2g: located to a step)", e->step_rounding[k]);
		printf("\n");
	}
	for (k = 0; k < r->nstages; k++)
		printf("  stage %zu delta-v (m/s)%*s %+.3g\n", k + 1, 12, "", e->stage_dv[k]);
}

int cmd_fly(int argc, char **argv)
{
	static const struct option longopts[] = {
		CLI_COMMON_LONGOPTS,
		{ "mr", required_argument, NULL, OPT_MR },
		{ "json", no_argument, NULL, OPT_JSON },
		{ "csv", required_argument, NULL, OPT_CSV },
		{ "sample", required_argument, NULL, OPT_SAMPLE },
		{ "yes", no_argument, NULL, OPT_YES },
		{ "error", no_argument, NULL, OPT_ERROR },
		{ "accuracy", required_argument, NULL, OPT_ACCURACY },
		{ NULL, 0, NULL, 0 }
	};
	struct cli_common c;
	struct cli_model m;
	struct ap_flight_result r;
	struct ap_validity *ledger = NULL;
	struct ap_errbar *eb = NULL;
	struct ap_trace trace;
	struct ap_diag d;
	const char *csv = NULL;
	double sample = 0.1, estimate;
	enum ap_status fs;
	int opt, json = 0, st, handled, yes = 0, error = 0;

	cli_common_init(&c);
	while ((opt = cli_getopt(argc, argv, "", longopts)) != -1) {
		if (opt == OPT_HELP)
			return usage();
		if (opt == '?')
			return EXIT_USAGE;
		if (opt == OPT_JSON) {
			json = 1;
		} else if (opt == OPT_CSV) {
			csv = optarg;
		} else if (opt == OPT_SAMPLE) {
			if (cli_sample(optarg, &sample) != 0)
				return EXIT_USAGE;
		} else if (opt == OPT_YES) {
			yes = 1;
		} else if (opt == OPT_ERROR) {
			error = 1;
		} else if (opt == OPT_ACCURACY) {
			if (cli_accuracy(&c, optarg) != 0)
				return EXIT_USAGE;
		} else if ((handled = cli_common_option(&c, opt, optarg)) != 1) {
			return EXIT_USAGE;
		}
	}
	if (optind < argc)
		return cli_usage_error("fly: unexpected argument '%s'", argv[optind]);
	if ((st = cli_model_load(&m, &c)) != EXIT_OK)
		return st;
	if ((st = cli_apply_accuracy(&c, &m, 0)) != EXIT_OK) {
		cli_model_free(&m);
		return st;
	}
	c.opts.trace_interval = sample;
	ap_trace_init(&trace);
	if ((st = cli_flight_estimate(&m, &m.vehicle, &c.opts, &estimate)) != EXIT_OK)
		goto out;
	if (!cli_confirm(estimate, yes, "flight")) {
		st = EXIT_USAGE;
		goto out;
	}
	if (!(ledger = malloc(sizeof *ledger)) || (error && !(eb = malloc(sizeof *eb)))) {
		cli_error("out of memory");
		st = EXIT_FAIL;
		goto out;
	}
	cli_signals_poll(1);
	fs = ap_flight_run_ledger(&m.vehicle, &m.atm, &m.aero, &c.opts, &r, csv ? &trace : NULL, ledger, &d);
	if (fs == AP_OK && error)
		fs = ap_errbar_run(eb, &m.vehicle, &m.atm, &m.aero, &c.opts, &r, &d);
	cli_signals_poll(0); /* after a signal: "interrupted", and the program ends by it */
	if (fs != AP_OK) {
		cli_error("%s", d.msg);
		st = EXIT_FAIL;
		goto out;
	}
	cli_warn_backpressure(&m.vehicle, &r);
	if (csv && (st = cli_write_file(csv, write_trace, &trace)) != EXIT_OK)
		goto out;
	if (json) {
		ap_export_flight_json(stdout, &m.vehicle, &c.opts, &r, ledger, eb);
	} else {
		cli_print_flight(stdout, "Flight Data", &m.vehicle, &c.opts, &r);
		print_validity(ledger);
		if (eb)
			print_errbar(eb, &r);
	}
	st = cli_finish_stdout(EXIT_OK);
out:
	free(ledger);
	free(eb);
	ap_trace_free(&trace);
	cli_model_free(&m);
	return st;
}
