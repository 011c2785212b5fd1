/* cmd_optimize.c: `apogee optimize`: maximise one output of a flight over chosen inputs
 * (mass fractions, inputs.h names, steering keys) within bounds and under constraints,
 * by the core's Nelder-Mead with restarts (optimize.h); the optimum as text or JSON. */
#include <config.h>

#include "cli.h"
#include "export.h"
#include "optimize.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int usage(void)
{
	printf("Usage: apogee optimize --maximize KEY --vary VAR[,VAR...] [--constraint 'KEY >= VALUE']...\n"
	       "                       [OPTION]...\n"
	       "Maximise a flight's output KEY over the inputs VAR within their bounds and under\n"
	       "the constraints, by Nelder-Mead with restarts from the middle of the box; a\n"
	       "constraint is an exact (L1) penalty, so the start need not satisfy it.\n\n"
	       "  --maximize KEY    the output: apogee_m, payload_kg, perigee_alt_m (3-DOF), ...\n"
	       "  --vary VAR,...    the inputs (the option may be repeated):\n"
	       "                      mrN            stage N's mass fraction in [max/2, max]\n"
	       "                      mrN=LO:HI      in [LO, HI], 1 < LO < HI <= its maximum\n"
	       "                      NAME=LO:HI     an input (payload_kg, stageN.inert_kg,\n"
	       "                                     stageN.thrust_scale, cd_scale, a launch key\n"
	       "                                     ...) or a steering key (pitch_kick_deg ...)\n"
	       "  --constraint C    'KEY >= VALUE' or 'KEY <= VALUE' (repeatable, up to 8); KEY:\n"
	       "                    %s\n"
	       "  --mr A,B,C        the mass fractions of the stages not varied\n"
	       "  --max-evals N     flights at most (default 5000)\n"
	       "  --json            one JSON object: inputs, outputs, evaluations, iterations,\n"
	       "                    active (the constraints active at the optimum) ...\n\n"
	       "Flights are dopri5 at rtol 1e-10, atol 1e-7 unless --method, --rtol, --atol say\n"
	       "otherwise. Exit status 1 when no point found satisfies the constraints.\n\n"
	       "Example (the paper's best vehicle):\n"
	       "  apogee optimize --maximize apogee_m --vary mr1,mr2,mr3\n\n%s",
	       ap_output_names, cli_common_help);
	return cli_finish_stdout(EXIT_OK);
}

/* Add each comma-separated variable of 'list' to 'p'; prints the error and returns -1. */
static int add_vars(struct ap_opt_problem *p, const char *list, const struct ap_vehicle *v)
{
	char buf[1024], *item, *save;
	struct ap_diag d = { "" };

	if (strlen(list) >= sizeof buf || !list[0]) {
		cli_usage_error("--vary '%.40s': expected a list of mrN or NAME=LO:HI", list);
		return -1;
	}
	strcpy(buf, list);
	for (item = strtok_r(buf, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
		size_t i;

		if (p->nvars == AP_NM_MAX_DIM) {
			cli_usage_error("--vary: at most %d inputs", AP_NM_MAX_DIM);
			return -1;
		}
		if (ap_opt_var_parse(&p->var[p->nvars], item, v, &d) != AP_OK) {
			cli_usage_error("%s", d.msg);
			return -1;
		}
		for (i = 0; i < p->nvars; i++)
			if (strcmp(p->var[i].name, p->var[p->nvars].name) == 0) {
				cli_usage_error("--vary: '%s' is given twice", p->var[i].name);
				return -1;
			}
		p->nvars++;
	}
	return 0;
}

static void print_json(const struct ap_opt_problem *p, const struct ap_opt_result *r, const struct ap_flight_opts *o)
{
	struct ap_json j;
	size_t i;
	int k;

	ap_json_init(&j, stdout);
	ap_json_object(&j, NULL);
	ap_json_string(&j, "maximize", ap_output_name(p->objective));
	ap_json_number(&j, "objective", r->objective);
	ap_json_object(&j, "inputs");
	for (i = 0; i < p->nvars; i++)
		ap_json_number(&j, p->var[i].name, r->x[i]);
	ap_json_end(&j, '}');
	ap_json_object(&j, "bounds");
	for (i = 0; i < p->nvars; i++) {
		ap_json_array(&j, p->var[i].name);
		ap_json_number(&j, NULL, p->var[i].lo);
		ap_json_number(&j, NULL, p->var[i].hi);
		ap_json_end(&j, ']');
	}
	ap_json_end(&j, '}');
	ap_json_object(&j, "outputs");
	for (k = 0; k < AP_OUT_N; k++)
		ap_json_number(&j, ap_output_name((enum ap_output)k), r->out[k]);
	ap_json_end(&j, '}');
	ap_json_array(&j, "constraints");
	for (i = 0; i < p->ncons; i++)
		ap_json_string(&j, NULL, p->con[i].text);
	ap_json_end(&j, ']');
	ap_json_array(&j, "active");
	for (i = 0; i < p->ncons; i++)
		if (r->active[i])
			ap_json_string(&j, NULL, p->con[i].text);
	ap_json_end(&j, ']');
	ap_json_bool(&j, "feasible", r->feasible);
	ap_json_uint(&j, "evaluations", r->nm.evaluations);
	ap_json_uint(&j, "iterations", r->nm.iterations);
	ap_json_uint(&j, "restarts", r->nm.restarts);
	ap_json_bool(&j, "converged", r->nm.converged);
	ap_json_string(&j, "method", ap_method_name(o->method));
	ap_json_number(&j, "rtol", o->rtol);
	ap_json_end(&j, '}');
	fputc('\n', stdout);
}

static void print_text(const struct ap_opt_problem *p, const struct ap_opt_result *r, const struct ap_vehicle *v)
{
	size_t i;

	printf("Maximise %s of %s (Nelder-Mead with restarts; constraints as an exact penalty)\n\n",
	       ap_output_name(p->objective), v->name);
	printf("%-22s %16s %16s %16s\n", "input", "optimum", "low", "high");
	for (i = 0; i < p->nvars; i++) {
		const struct ap_opt_var *x = &p->var[i];
		const char *at = r->x[i] >= x->hi - 1e-6 * (x->hi - x->lo) ? " (at high)"
		                 : r->x[i] <= x->lo + 1e-6 * (x->hi - x->lo) ? " (at low)" : "";

		printf("%-22s %16.10g %16.10g %16.10g%s\n", x->name, r->x[i], x->lo, x->hi, at);
	}
	printf("\n%s: %.10g\n", ap_output_name(p->objective), r->objective);
	for (i = 0; i < p->ncons; i++)
		printf("constraint %s: %.10g%s\n", p->con[i].text, r->out[p->con[i].output],
		       r->active[i] ? " (active)" : "");
	printf("liftoff_mass_kg: %.10g\n", r->out[AP_OUT_LIFTOFF_MASS]);
	printf("Evaluations: %u, iterations: %u, restarts: %u, %s\n", r->nm.evaluations, r->nm.iterations,
	       r->nm.restarts, r->nm.converged ? "converged" : "stopped at --max-evals");
}

/* Parse the command's own options into 'p' (once the vehicle is known) */
struct opt_args {
	const char *maximize;
	const char *vary[AP_NM_MAX_DIM];
	size_t nvary;
	int json;
	unsigned max_evals;
};

static int setup(struct ap_opt_problem *p, const struct opt_args *a, const struct ap_vehicle *v)
{
	int k;
	size_t i;

	if (!a->maximize)
		return cli_usage_error("optimize: --maximize KEY is required (KEY: %s)", ap_output_names);
	if ((k = ap_output_find(a->maximize)) < 0)
		return cli_usage_error("--maximize '%s': unknown output (expected %s)", a->maximize, ap_output_names);
	p->objective = (enum ap_output)k;
	if (a->nvary == 0)
		return cli_usage_error("optimize: --vary is required (e.g. --vary mr1,mr2,mr3)");
	for (i = 0; i < a->nvary; i++)
		if (add_vars(p, a->vary[i], v) != 0)
			return EXIT_USAGE;
	return EXIT_OK;
}

int cmd_optimize(int argc, char **argv)
{
	static const struct option longopts[] = {
		CLI_COMMON_LONGOPTS,
		{ "mr", required_argument, NULL, OPT_MR },
		{ "json", no_argument, NULL, OPT_JSON },
		{ "maximize", required_argument, NULL, OPT_MAXIMIZE },
		{ "vary", required_argument, NULL, OPT_VARY },
		{ "constraint", required_argument, NULL, OPT_CONSTRAINT },
		{ "max-evals", required_argument, NULL, OPT_MAX_EVALS },
		{ NULL, 0, NULL, 0 }
	};
	struct cli_common c;
	struct cli_model m;
	struct ap_opt_problem p;
	struct ap_opt_result r;
	struct ap_nm_opts nmo;
	struct opt_args a = { NULL, { NULL }, 0, 0, 5000 };
	struct ap_diag d = { "" };
	enum ap_status s;
	double x;
	int opt, st;

	cli_common_init(&c);
	memset(&p, 0, sizeof p);
	while ((opt = cli_getopt(argc, argv, "", longopts)) != -1) {
		if (opt == OPT_HELP)
			return usage();
		if (opt == '?')
			return EXIT_USAGE;
		if (opt == OPT_JSON) {
			a.json = 1;
		} else if (opt == OPT_MAXIMIZE) {
			a.maximize = optarg;
		} else if (opt == OPT_VARY) {
			if (a.nvary == AP_NM_MAX_DIM)
				return cli_usage_error("--vary: at most %d inputs", AP_NM_MAX_DIM);
			a.vary[a.nvary++] = optarg;
		} else if (opt == OPT_CONSTRAINT) {
			if (p.ncons == AP_OPT_MAX_CONSTRAINTS)
				return cli_usage_error("--constraint: at most %d", AP_OPT_MAX_CONSTRAINTS);
			if (ap_opt_constraint_parse(&p.con[p.ncons], optarg, &d) != AP_OK)
				return cli_usage_error("%s", d.msg);
			p.ncons++;
		} else if (opt == OPT_MAX_EVALS) {
			if (cli_number("--max-evals", optarg, &x) != 0)
				return EXIT_USAGE;
			if (!(x >= 10 && x <= 1e7 && x == floor(x)))
				return cli_usage_error("--max-evals %s: write a whole number from 10 to 10000000", optarg);
			a.max_evals = (unsigned)x;
		} else if (cli_common_option(&c, opt, optarg) != 1) {
			return EXIT_USAGE;
		}
	}
	if (optind < argc)
		return cli_usage_error("optimize: unexpected argument '%s'", argv[optind]);
	if (!a.maximize)
		return cli_usage_error("optimize: --maximize KEY is required (KEY: %s)", ap_output_names);
	if (!c.method_given)
		c.opts.method = AP_METHOD_DOPRI5;
	if (!c.tol_given)
		c.opts.rtol = 1e-10, c.opts.atol = 1e-7;
	if ((st = cli_model_load(&m, &c)) != EXIT_OK)
		return st;
	if ((st = setup(&p, &a, &m.vehicle)) != EXIT_OK)
		goto out;
	ap_nm_opts_default(&nmo);
	nmo.max_evals = a.max_evals;
	c.opts.cancel = &cli_cancel;
	cli_signals_poll(1);
	s = ap_opt_run(&p, &m.vehicle, &m.atm, &m.aero, &c.opts, &nmo, &r, &d);
	cli_signals_poll(0);
	if (s != AP_OK) {
		cli_error("optimize: %s", d.msg);
		st = s == AP_EINVAL ? EXIT_USAGE : EXIT_FAIL;
		goto out;
	}
	if (a.json)
		print_json(&p, &r, &c.opts);
	else
		print_text(&p, &r, &m.vehicle);
	st = cli_finish_stdout(EXIT_OK);
	if (st == EXIT_OK && !r.feasible) {
		cli_error("optimize: no point found satisfies the constraints");
		st = EXIT_FAIL;
	}
out:
	cli_model_free(&m);
	return st;
}
