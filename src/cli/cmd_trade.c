/* cmd_trade.c: `apogee trade`: the designer's trade factors d(apogee)/d(input) (and for
 * a 3-DOF vehicle d(perigee)/d(input)) by converged central differences, as a table or
 * JSON, with the paper's Fig. 8 ratio: what a kilogram of stage 3 costs against one of
 * stage 1. */
#include <config.h>

#include "cli.h"
#include "export.h"
#include "trade.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int usage(void)
{
	printf("Usage: apogee trade [OPTION]...\n"
	       "Trade factors: how much the apogee (and, for a 3-DOF vehicle, the final orbit's\n"
	       "perigee) changes per unit of each design input: the payload; each stage's inert\n"
	       "(burnout) mass, propellant mass, thrust and burn time; the drag coefficient's\n"
	       "scale; and for a 3-DOF vehicle the launch altitude. Each factor is a central\n"
	       "difference of two flights, its step h starting at 1e-3 of the nominal and halved\n"
	       "until two successive differences agree to 1e-4 (relative). Flights are dopri5 at\n"
	       "rtol 1e-12, atol 1e-9 unless --method, --rtol or --atol say otherwise. The last\n"
	       "line is the ratio d apogee / d inert mass of stage 3 over that of stage 1 (the\n"
	       "paper's Fig. 8 finding: about 3.5).\n\n"
	       "  --mr A,B,C        stage mass fractions (numbers, 'max' or 'half')\n"
	       "  --json            one JSON object: 'apogee' (and 'perigee') hold the factors\n"
	       "                    (payload_m_per_kg, stage1_inert_m_per_kg, ...), 'steps' each\n"
	       "                    input's h, agreement and flights\n\n%s",
	       cli_common_help);
	return cli_finish_stdout(EXIT_OK);
}

/* The Fig. 8 ratio: d out / d stage-last inert over d out / d stage-1 inert. */
static double inert_ratio(const struct ap_trade *t, size_t nstages, size_t k)
{
	char last[48];

	snprintf(last, sizeof last, "stage%zu.inert_kg", nstages);
	return ap_trade_get(t, last, k) / ap_trade_get(t, "stage1.inert_kg", k);
}

static void print_json(const struct cli_model *m, const struct ap_flight_opts *o, const struct ap_trade *t)
{
	static const char *const group[] = { "apogee", "perigee" };
	struct ap_json j;
	size_t i, k;

	ap_json_init(&j, stdout);
	ap_json_object(&j, NULL);
	ap_json_string(&j, "vehicle", m->vehicle.name);
	ap_json_string(&j, "method", ap_method_name(o->method));
	ap_json_number(&j, "rtol", o->rtol);
	ap_json_number(&j, "atol", o->atol);
	ap_json_object(&j, "nominal");
	for (k = 0; k < t->noutputs; k++)
		ap_json_number(&j, ap_output_name(t->output[k]), t->nominal[k]);
	ap_json_end(&j, '}');
	for (k = 0; k < t->noutputs; k++) {
		ap_json_object(&j, group[k]);
		for (i = 0; i < t->n; i++)
			ap_json_number(&j, t->f[i].key, t->f[i].d[k]);
		ap_json_end(&j, '}');
	}
	ap_json_object(&j, "steps");
	for (i = 0; i < t->n; i++) {
		ap_json_object(&j, t->f[i].input.name);
		ap_json_number(&j, "nominal", t->f[i].nominal);
		ap_json_number(&j, "h", t->f[i].h);
		ap_json_number(&j, "agreement", t->f[i].agreement);
		ap_json_bool(&j, "converged", t->f[i].converged);
		ap_json_bool(&j, "one_sided", t->f[i].one_sided);
		ap_json_uint(&j, "flights", t->f[i].flights);
		ap_json_end(&j, '}');
	}
	ap_json_end(&j, '}');
	ap_json_number(&j, "inert_ratio_last_over_first", inert_ratio(t, m->vehicle.nstages, 0));
	ap_json_uint(&j, "flights", t->flights);
	ap_json_end(&j, '}');
	fputc('\n', stdout);
}

static void print_table(const struct cli_model *m, const struct ap_flight_opts *o, const struct ap_trade *t)
{
	size_t i, k;

	printf("Trade factors of %s (%s, rtol %g, atol %g)\n", m->vehicle.name, ap_method_name(o->method), o->rtol,
	       o->atol);
	for (k = 0; k < t->noutputs; k++)
		printf("Nominal %s: %.1f\n", ap_output_name(t->output[k]), t->nominal[k]);
	printf("\n%-22s %14s", "input", "nominal");
	for (k = 0; k < t->noutputs; k++)
		printf(" %18s", t->output[k] == AP_OUT_APOGEE ? "d apogee (m/unit)" : "d perigee (m/unit)");
	printf(" %10s %9s %s\n", "h", "agreement", "unit");
	for (i = 0; i < t->n; i++) {
		const struct ap_trade_factor *f = &t->f[i];

		printf("%-22s %14.6g", f->input.name, f->nominal);
		for (k = 0; k < t->noutputs; k++)
			printf(" %18.6g", f->d[k]);
		printf(" %10.3g %9.1e %s%s\n", f->h, f->agreement, f->unit, f->converged ? "" : " (not converged)");
	}
	printf("\nStage %zu inert mass costs %.3f x stage 1 inert mass (d apogee / d inert mass, "
	       "stage %zu over stage 1; the paper's Fig. 8: about 3.5)\n",
	       m->vehicle.nstages, inert_ratio(t, m->vehicle.nstages, 0), m->vehicle.nstages);
	printf("Flights: %u\n", t->flights);
}

int cmd_trade(int argc, char **argv)
{
	static const struct option longopts[] = {
		CLI_COMMON_LONGOPTS,
		{ "mr", required_argument, NULL, OPT_MR },
		{ "json", no_argument, NULL, OPT_JSON },
		{ NULL, 0, NULL, 0 }
	};
	struct cli_common c;
	struct cli_model m;
	struct ap_trade_opts to;
	struct ap_trade *t;
	struct ap_diag d = { "" };
	enum ap_status s;
	int opt, json = 0, st;
	size_t i;

	cli_common_init(&c);
	while ((opt = cli_getopt(argc, argv, "", longopts)) != -1) {
		if (opt == OPT_HELP)
			return usage();
		if (opt == '?')
			return EXIT_USAGE;
		if (opt == OPT_JSON)
			json = 1;
		else if (cli_common_option(&c, opt, optarg) != 1)
			return EXIT_USAGE;
	}
	if (optind < argc)
		return cli_usage_error("trade: unexpected argument '%s'", argv[optind]);
	if (!c.method_given)
		c.opts.method = AP_METHOD_DOPRI5;
	if (!c.tol_given)
		c.opts.rtol = 1e-12, c.opts.atol = 1e-9;
	if ((st = cli_model_load(&m, &c)) != EXIT_OK)
		return st;
	if (m.vehicle.nstages < 1) {
		cli_model_free(&m);
		return cli_usage_error("trade: the vehicle '%s' has no stages", m.vehicle.name);
	}
	if (!(t = malloc(sizeof *t))) {
		cli_model_free(&m);
		cli_error("trade: out of memory");
		return EXIT_FAIL;
	}
	ap_trade_opts_default(&to);
	c.opts.cancel = &cli_cancel;
	cli_signals_poll(1);
	s = ap_trade_run(&m.vehicle, &m.atm, &m.aero, &c.opts, &to, t, &d);
	cli_signals_poll(0);
	if (s != AP_OK) {
		cli_error("trade: %s", d.msg);
		st = s == AP_EINVAL ? EXIT_USAGE : EXIT_FAIL;
		goto out;
	}
	for (i = 0; i < t->n; i++)
		if (!t->f[i].converged)
			fprintf(stderr, "apogee: warning: trade: %s: the differences agree only to %.1e at h = %g\n",
			        t->f[i].input.name, t->f[i].agreement, t->f[i].h);
	if (json)
		print_json(&m, &c.opts, t);
	else
		print_table(&m, &c.opts, t);
	st = cli_finish_stdout(EXIT_OK);
out:
	free(t);
	cli_model_free(&m);
	return st;
}
