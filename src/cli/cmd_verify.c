/* cmd_verify.c: `apogee verify`: the verification suite (verify.h) as a command: closed
 * forms, measured orders of convergence, the paper's reported numbers and the U.S.
 * Standard Atmosphere 1976's tables, printed as a table, as JSON or as JUnit XML. */
#include <config.h>

#include "cli.h"
#include "export.h"
#include "verify_report.h"

#include <math.h>
#include <string.h>

#define EXIT_CHECK_FAILED 3 /* DESIGN.md: a requirement or tolerance not met */

enum { OPT_JUNIT = OPT_MR_N + 64, OPT_GROUP, OPT_LIST };

static int usage(void)
{
	printf("Usage: apogee verify [OPTION]...\n"
	       "Run the verification suite: each check compares the program with a number from\n"
	       "outside it and passes when the error is within its tolerance.\n"
	       "  closed-form  the default vehicle without drag, DOPRI5 at rtol 1e-12, against\n"
	       "               the stage-by-stage closed form in uniform gravity (Tsiolkovsky less\n"
	       "               g0 t_b, h_bo + v_bo^2 / 2 g0) and vis-viva in inverse-square gravity\n"
	       "  order        measured orders of convergence from runs at h, h/2, h/4: Euler 1,\n"
	       "               RK4 4; DOPRI5's error against its tolerance\n"
	       "  reference    the paper's reported numbers (data/reference/paper.ini) against\n"
	       "               its flight (Euler, dt 0.01 s), to the paper's printed digits\n"
	       "  atmosphere   the U.S. Standard Atmosphere 1976 against its published tables\n\n"
	       "  --group G         run one group: closed-form, order, reference or atmosphere\n"
	       "  --list            print each check's id, group and what it checks against\n"
	       "                    (the suite runs, its results are not shown)\n"
	       "  --json            print {\"checks\": [{\"id\", \"group\", \"what\", \"source\",\n"
	       "                    \"expected\", \"achieved\", \"unit\", \"error\", \"tolerance\",\n"
	       "                    \"relative\", \"pass\"}], \"total\", \"passed\", \"failed\", \"pass\"}\n"
	       "  --junit FILE      also write the checks as JUnit XML (suite \"verification\",\n"
	       "                    classname apogee.verify.GROUP, one testcase per check)\n"
	       "      --data-dir DIR  data folder (motors/, vehicles/, atmosphere/, reference/)\n"
	       CLI_HELP_HELP "\n"
	       "Exit status: 0 every check passed, 3 a check failed (a tolerance not met),\n"
	       "1 the suite could not run or a file could not be written, 2 misuse.\n");
	return cli_finish_stdout(EXIT_OK);
}

/* The paper's flight (the default vehicle as the paper flies it) against its reported
 * numbers. Prints the error and returns an exit code. */
static int reference_checks(struct ap_verify_suite *s, const struct cli_model *m, const struct ap_flight_opts *o)
{
	static struct ap_campaign camp;
	static struct ap_reference ref;
	char path[4300], why[512];
	struct ap_diag d;

	snprintf(path, sizeof path, "%s/reference/paper.ini", m->data_dir);
	if (ap_reference_load(&ref, path, &d) != AP_OK) {
		cli_error("%s", d.msg);
		return EXIT_FAIL;
	}
	memset(&camp, 0, sizeof camp);
	camp.vehicle = m->vehicle; /* borrows its curves: never freed here */
	camp.opts = *o;
	camp.atm = &m->atm;
	if (ap_flight_run(&m->vehicle, &m->atm, &m->aero, o, &camp.flight, NULL, &d) != AP_OK) {
		cli_error("the paper's flight: %s", d.msg);
		return EXIT_FAIL;
	}
	if (ap_verify_add_reference(s, &ref, "paper", &camp, why, sizeof why) == 0) {
		cli_error("%s: no check: %s", path, why[0] ? why : "no reported number compares");
		return EXIT_FAIL;
	}
	return EXIT_OK;
}

/* Run the groups 'want' (a bit per group) into 's'. Returns an exit code. */
static int run_suite(struct ap_verify_suite *s, struct cli_model *m, const struct cli_common *c, unsigned want)
{
	struct ap_atmos us;
	struct ap_diag d;
	char why[160];

	ap_verify_init(s);
	if (want & (1u << AP_VERIFY_CLOSED_FORM | 1u << AP_VERIFY_ORDER) &&
	    !ap_verify_closed_form_applies(&m->vehicle, why, sizeof why)) {
		cli_error("%s: the closed forms do not apply: %s", m->vehicle_path, why);
		return EXIT_FAIL;
	}
	if ((want & 1u << AP_VERIFY_CLOSED_FORM) &&
	    ap_verify_closed_forms(s, &m->vehicle, &m->atm, &m->aero, &c->opts, &d) != AP_OK)
		goto fail;
	if ((want & 1u << AP_VERIFY_ORDER) && ap_verify_orders(s, &m->vehicle, &m->atm, &m->aero, &c->opts, &d) != AP_OK)
		goto fail;
	if ((want & 1u << AP_VERIFY_REFERENCE) && reference_checks(s, m, &c->opts) != EXIT_OK)
		return EXIT_FAIL;
	if (want & 1u << AP_VERIFY_ATMOSPHERE) {
		if (ap_atmos_load_us1976(&us, m->data_dir, &d) != AP_OK)
			goto fail;
		ap_verify_us1976(s, &us);
		ap_atmos_free(&us);
	}
	return EXIT_OK;
fail:
	cli_error("%s", d.msg);
	return EXIT_FAIL;
}

/* What each group's flights are, for its heading. */
static const char *const group_note[AP_VERIFY_NGROUPS] = {
	"the default vehicle without drag, DOPRI5 at rtol 1e-12, uniform gravity g0 unless said",
	"the same drag-free flight, errors against its closed form",
	"the paper's flight (Euler, dt 0.01 s), to one unit in the paper's last printed digit",
	"the U.S. Standard Atmosphere 1976 against its published values",
};

static void print_table(const struct ap_verify_suite *s)
{
	char e[48], a[48], err[48], tol[48];
	int group = -1;
	size_t i;

	printf("%-28s %16s %16s %-7s %9s %10s %-6s %s\n", "id", "expected", "achieved", "unit", "error", "tolerance",
	       "result", "what; from where the expected value comes");
	for (i = 0; i < s->n; i++) {
		const struct ap_verify_check *k = &s->check[i];

		if ((int)k->group != group) {
			group = (int)k->group;
			printf("-- %s: %s\n", ap_verify_group_title(k->group), group_note[group]);
		}
		ap_verify_check_text(k, 10, e, a, err, tol, sizeof e);
		printf("%-28s %16s %16s %-7s %9s %10s %-6s %s; from %s\n", k->id, e, a, k->unit, err, tol,
		       k->pass ? "PASS" : "FAIL", k->what, k->source);
	}
}

static void print_verdict(const struct ap_verify_suite *s)
{
	size_t i, failed = ap_verify_failures(s), shown = 0;

	printf("verify: %zu checks, %zu passed, %zu failed", s->n, s->n - failed, failed);
	for (i = 0; i < s->n && shown < 5; i++)
		if (!s->check[i].pass)
			printf("%s%s", shown++ ? ", " : " (", s->check[i].id);
	printf("%s: %s\n", failed > 5 ? ", ..." : failed ? ")" : "", failed ? "FAIL" : "PASS");
}

static void print_list(const struct ap_verify_suite *s)
{
	size_t i;

	for (i = 0; i < s->n; i++)
		printf("%-28s %-12s %s (%s)\n", s->check[i].id, ap_verify_group_name(s->check[i].group), s->check[i].what,
		       s->check[i].source);
}

static void print_json(const struct ap_verify_suite *s)
{
	size_t i, failed = ap_verify_failures(s);
	struct ap_json j;

	ap_json_init(&j, stdout);
	ap_json_object(&j, NULL);
	ap_json_array(&j, "checks");
	for (i = 0; i < s->n; i++) {
		const struct ap_verify_check *k = &s->check[i];

		ap_json_object(&j, NULL);
		ap_json_string(&j, "id", k->id);
		ap_json_string(&j, "group", ap_verify_group_name(k->group));
		ap_json_string(&j, "what", k->what);
		ap_json_string(&j, "source", k->source);
		ap_json_number(&j, "expected", k->expected);
		ap_json_number(&j, "achieved", k->achieved);
		ap_json_string(&j, "unit", k->unit);
		ap_json_number(&j, "error", k->error);
		ap_json_number(&j, "tolerance", k->tol);
		ap_json_bool(&j, "relative", k->rel);
		ap_json_bool(&j, "pass", k->pass);
		ap_json_end(&j, '}');
	}
	ap_json_end(&j, ']');
	ap_json_uint(&j, "total", s->n);
	ap_json_uint(&j, "passed", s->n - failed);
	ap_json_uint(&j, "failed", failed);
	ap_json_bool(&j, "pass", failed == 0);
	ap_json_end(&j, '}');
	fputc('\n', stdout);
}

static void write_junit(FILE *f, const void *arg)
{
	static struct ap_verify_junit j;

	ap_verify_junit_cases(arg, &j);
	ap_junit_write(f, "apogee verify", &j.suite, 1);
}

int cmd_verify(int argc, char **argv)
{
	static const struct option longopts[] = {
		{ "json", no_argument, NULL, OPT_JSON },
		{ "junit", required_argument, NULL, OPT_JUNIT },
		{ "group", required_argument, NULL, OPT_GROUP },
		{ "list", no_argument, NULL, OPT_LIST },
		{ "data-dir", required_argument, NULL, OPT_DATA_DIR },
		{ "help", no_argument, NULL, OPT_HELP },
		{ NULL, 0, NULL, 0 }
	};
	static struct ap_verify_suite s;
	enum ap_verify_group g;
	struct cli_common c;
	struct cli_model m;
	const char *junit = NULL;
	unsigned want = (1u << AP_VERIFY_NGROUPS) - 1;
	int opt, json = 0, list = 0, st;

	cli_common_init(&c);
	while ((opt = cli_getopt(argc, argv, "", longopts)) != -1) {
		if (opt == OPT_HELP)
			return usage();
		if (opt == '?')
			return EXIT_USAGE;
		if (opt == OPT_JSON) {
			json = 1;
		} else if (opt == OPT_LIST) {
			list = 1;
		} else if (opt == OPT_JUNIT) {
			junit = optarg;
		} else if (opt == OPT_GROUP) {
			if (ap_verify_group_parse(optarg, &g) != 0)
				return cli_usage_error("verify: --group: unknown group '%s' (expected closed-form, order, "
				                       "reference or atmosphere)", optarg);
			want = 1u << g;
		} else if (cli_common_option(&c, opt, optarg) != 1) {
			return EXIT_USAGE;
		}
	}
	if (optind < argc)
		return cli_usage_error("verify: unexpected argument '%s'", argv[optind]);
	if (json && list)
		return cli_usage_error("verify: --json and --list do not go together");
	if ((st = cli_model_load(&m, &c)) != EXIT_OK)
		return st;
	cli_signals_poll(1);
	st = run_suite(&s, &m, &c, want);
	cli_signals_poll(0);
	cli_model_free(&m);
	if (st != EXIT_OK)
		return st;
	if (junit && (st = cli_write_file(junit, write_junit, &s)) != EXIT_OK)
		return st;
	if (list)
		print_list(&s);
	else if (json)
		print_json(&s);
	else {
		print_table(&s);
		print_verdict(&s);
	}
	return cli_finish_stdout(ap_verify_failures(&s) ? EXIT_CHECK_FAILED : EXIT_OK);
}
