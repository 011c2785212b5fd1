/* cmd_fly.c: `apogee fly`: one flight, summarised as the paper's flight data block, as
 * JSON (--json), and optionally its sampled trace as CSV (--csv FILE). */
#include <config.h>

#include "cli.h"
#include "export.h"

#include <math.h>
#include <stdlib.h>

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
	       CLI_HELP_ACCURACY "\n%s",
	       cli_common_help);
	return cli_finish_stdout(EXIT_OK);
}

static void write_trace(FILE *f, const void *arg)
{
	ap_export_trace_csv(f, arg);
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
		{ "accuracy", required_argument, NULL, OPT_ACCURACY },
		{ NULL, 0, NULL, 0 }
	};
	struct cli_common c;
	struct cli_model m;
	struct ap_flight_result r;
	struct ap_trace trace;
	struct ap_diag d;
	const char *csv = NULL;
	double sample = 0.1, estimate;
	enum ap_status fs;
	int opt, json = 0, st, handled, yes = 0;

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
	cli_signals_poll(1);
	fs = ap_flight_run(&m.vehicle, &m.atm, &m.aero, &c.opts, &r, csv ? &trace : NULL, &d);
	cli_signals_poll(0); /* after a signal: "interrupted", and the program ends by it */
	if (fs != AP_OK) {
		cli_error("%s", d.msg);
		st = EXIT_FAIL;
		goto out;
	}
	cli_warn_backpressure(&m.vehicle, &r);
	if (csv && (st = cli_write_file(csv, write_trace, &trace)) != EXIT_OK)
		goto out;
	if (json)
		ap_export_flight_json(stdout, &m.vehicle, &c.opts, &r);
	else
		cli_print_flight(stdout, "Flight Data", &m.vehicle, &c.opts, &r);
	st = cli_finish_stdout(EXIT_OK);
out:
	ap_trace_free(&trace);
	cli_model_free(&m);
	return st;
}
