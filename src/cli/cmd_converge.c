/* cmd_converge.c: `apogee converge`: apogee and apogee time against the time step for
 * one vehicle (the paper's Fig. 3 study), with the change from the previous step. */
#include <config.h>

#include "cli.h"
#include "export.h"

#include <math.h>
#include <stdlib.h>

#define MAX_DTS 64

static const double default_dts[] = { 1, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005 };
static const double default_rtols[] = { 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12 };

static int usage(void)
{
	printf("Usage: apogee converge [OPTION]...\n"
	       "Fly one vehicle with each time step of a list (euler, rk4) or each tolerance (dopri5)\n"
	       "and print apogee and apogee time against it, with the change from the previous\n"
	       "point (the paper's Fig. 3).\n\n"
	       "  --dt LIST         euler and rk4: comma-separated time steps in seconds\n"
	       "                    (default 1,0.5,0.2,0.1,0.05,0.02,0.01,0.005)\n"
	       "  --rtol LIST       dopri5: comma-separated relative tolerances, each flown with\n"
	       "                    atol = rtol x 1e-3 (default 1e-4,1e-5,...,1e-12)\n"
	       "  --mr A,B,C        stage mass fractions, each a number, 'max' or 'half'\n"
	       "                    (default: the vehicle's)\n"
	       "  --json            print {\"points\": [{\"dt_s\" (or \"rtol\"), \"apogee_m\",\n"
	       "                    \"t_apogee_s\", \"steps\", \"rhs_evals\"}]}\n"
	       "  --csv FILE        also write the points to FILE\n"
	       "  --yes             run a study estimated to take over three minutes without asking\n\n%s",
	       CLI_HELP_HEAD CLI_HELP_VEHICLE CLI_HELP_T_MAX CLI_HELP_MODEL CLI_HELP_METHOD CLI_HELP_ATMOSPHERE
	       CLI_HELP_MAX_STEPS CLI_HELP_LAUNCH CLI_HELP_HELP);
	return cli_finish_stdout(EXIT_OK);
}

static void print_table(const struct ap_converge_point *p, size_t n)
{
	size_t i;

	int tol = n && !isnan(p[0].rtol);

	printf("%10s %14s %12s %10s %12s %10s %10s %10s\n", tol ? "rtol" : "dt", "apogee", "change", "change",
	       "apogee time", "change", "steps", "rhs evals");
	printf("%10s %14s %12s %10s %12s %10s %10s %10s\n", tol ? "" : "s", "km", "km", "%", "s", "s", "", "");
	for (i = 0; i < n; i++) {
		printf("%10g %14.4f ", tol ? p[i].rtol : p[i].dt, p[i].apogee / 1000);
		if (i == 0 || isnan(p[i].apogee) || isnan(p[i - 1].apogee))
			printf("%12s %10s %12.2f %10s", "", "", p[i].t_apogee, "");
		else
			printf("%+12.4f %+10.4f %12.2f %+10.2f", (p[i].apogee - p[i - 1].apogee) / 1000,
			       100 * (p[i].apogee - p[i - 1].apogee) / p[i - 1].apogee, p[i].t_apogee,
			       p[i].t_apogee - p[i - 1].t_apogee);
		printf(" %10llu %10llu\n", p[i].steps, p[i].rhs_evals);
	}
}

/* Estimate every flight of the study before flying any: one beyond its step budget is an
 * error at once, and a study over three minutes asks (or needs --yes). */
static int estimate(const struct cli_model *m, const struct ap_flight_opts *opts, const double *dts, size_t n,
                    int yes)
{
	struct ap_flight_opts o = *opts;
	double total = 0, one;
	size_t i;
	int st;

	for (i = 0; i < n; i++) {
		if (o.method == AP_METHOD_DOPRI5)
			o.rtol = dts[i], o.atol = dts[i] * 1e-3;
		else
			o.dt = dts[i];
		if ((st = cli_flight_estimate(m, &m->vehicle, &o, &one)) != EXIT_OK)
			return st;
		total += one;
	}
	return cli_confirm(total, yes, "convergence study") ? EXIT_OK : EXIT_USAGE;
}

struct csv_arg {
	const struct ap_converge_point *p;
	size_t n;
};

static void write_csv(FILE *f, const void *arg)
{
	const struct csv_arg *a = arg;

	ap_export_converge_csv(f, a->p, a->n);
}

int cmd_converge(int argc, char **argv)
{
	static const struct option longopts[] = {
		CLI_COMMON_LONGOPTS,
		{ "mr", required_argument, NULL, OPT_MR },
		{ "json", no_argument, NULL, OPT_JSON },
		{ "csv", required_argument, NULL, OPT_CSV },
		{ "yes", no_argument, NULL, OPT_YES },
		{ NULL, 0, NULL, 0 }
	};
	struct ap_converge_point pts[MAX_DTS];
	double dts[MAX_DTS];
	struct cli_common c;
	struct cli_model m;
	struct ap_diag d;
	const char *csv = NULL;
	size_t n = 0, i;
	enum ap_status cs;
	int opt, json = 0, st, k, have_list = 0, yes = 0;

	cli_common_init(&c);
	while ((opt = cli_getopt(argc, argv, "", longopts)) != -1) {
		if (opt == OPT_HELP)
			return usage();
		if (opt == '?')
			return EXIT_USAGE;
		if (opt == OPT_DT || opt == OPT_RTOL) { /* lists here, not the common single values */
			const char *name = opt == OPT_DT ? "--dt" : "--rtol";

			if ((k = cli_number_list(name, optarg, dts, MAX_DTS)) < 0)
				return EXIT_USAGE;
			n = (size_t)k;
			have_list = opt;
			for (i = 0; i < n; i++)
				if (!(dts[i] > 0) || (opt == OPT_RTOL && dts[i] >= 1))
					return cli_usage_error("%s: %g must be positive%s", name, dts[i],
					                       opt == OPT_RTOL ? " and below 1" : " (a time step in s)");
				else if (opt == OPT_RTOL && dts[i] < AP_FLIGHT_RTOL_MIN)
					return cli_usage_error("--rtol: %g is below %g, the tightest double precision can "
					                       "deliver", dts[i], AP_FLIGHT_RTOL_MIN);
		} else if (opt == OPT_ATOL) {
			return cli_usage_error("converge: --atol is not an option here: each rtol is flown with atol = rtol x 1e-3");
		} else if (opt == OPT_JSON) {
			json = 1;
		} else if (opt == OPT_YES) {
			yes = 1;
		} else if (opt == OPT_CSV) {
			csv = optarg;
		} else if (cli_common_option(&c, opt, optarg) != 1) {
			return EXIT_USAGE;
		}
	}
	if (optind < argc)
		return cli_usage_error("converge: unexpected argument '%s'", argv[optind]);
	if (have_list == OPT_RTOL && c.opts.method != AP_METHOD_DOPRI5)
		return cli_usage_error("converge: --rtol takes a list with --method dopri5 only (fixed-step methods use --dt)");
	if (have_list == OPT_DT && c.opts.method == AP_METHOD_DOPRI5)
		return cli_usage_error("converge: dopri5 has no time step; give --rtol LIST");
	if (!have_list) {
		const double *def = c.opts.method == AP_METHOD_DOPRI5 ? default_rtols : default_dts;

		n = c.opts.method == AP_METHOD_DOPRI5 ? sizeof default_rtols / sizeof default_rtols[0]
		                                      : sizeof default_dts / sizeof default_dts[0];
		for (i = 0; i < n; i++)
			dts[i] = def[i];
	}
	if ((st = cli_model_load(&m, &c)) != EXIT_OK)
		return st;
	if ((st = estimate(&m, &c.opts, dts, n, yes)) != EXIT_OK) {
		cli_model_free(&m);
		return st;
	}
	cli_signals_poll(1);
	cs = ap_converge_run(&m.vehicle, &m.atm, &m.aero, &c.opts, dts, n, pts, &d);
	cli_signals_poll(0); /* after a signal: "interrupted", and the program ends by it */
	if (cs != AP_OK) {
		cli_error("%s", d.msg);
		st = EXIT_FAIL;
	} else {
		struct csv_arg a = { pts, n };

		st = csv ? cli_write_file(csv, write_csv, &a) : EXIT_OK;
		if (st == EXIT_OK && json)
			ap_export_converge_json(stdout, pts, n);
		else if (st == EXIT_OK)
			print_table(pts, n);
		st = cli_finish_stdout(st);
	}
	cli_model_free(&m);
	return st;
}
