/* cmd_interactive.c: `apogee interactive`: the paper's own prompt flow (its Table 1):
 * print the motors' maximum mass fractions, ask each stage's range, the step, dt and
 * t_max, show the flight count and expected time, confirm, run. Answers may come from a
 * terminal (a bad answer is asked again) or a pipe (a bad answer ends the run, status 2). */
#include <config.h>

#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int usage(void)
{
	printf("Usage: apogee interactive [OPTION]...\n"
	       "Ask for the stage mass fraction ranges, the step, the time step and the maximum time,\n"
	       "as the paper's program does, then fly them. Answers are read from standard input, a\n"
	       "terminal or a pipe. A range is 'MIN MAX' or one value; 'half' and 'max' are allowed.\n"
	       "An empty max time runs each flight to impact. The time step and the maximum time are\n"
	       "asked, so there is no --dt or --t-max here.\n\n%s",
	       CLI_HELP_HEAD CLI_HELP_VEHICLE CLI_HELP_MODEL CLI_HELP_METHOD CLI_HELP_TOL CLI_HELP_ATMOSPHERE
	       CLI_HELP_LAUNCH CLI_HELP_HELP);
	return cli_finish_stdout(EXIT_OK);
}

struct prompter {
	int tty;   /* stdin is a terminal: re-ask after a bad answer */
	char line[256];
};

/* Print 'question', read one answer (trimmed) into p->line. Returns 0, or -1 at the end
 * of input after printing an error. */
static int ask(struct prompter *p, const char *question)
{
	size_t n;

	fputs(question, stdout);
	fflush(stdout);
	if (!fgets(p->line, sizeof p->line, stdin)) {
		if (!p->tty)
			fputc('\n', stdout);
		cli_error("interactive: the input ended before an answer to '%s'", question);
		return -1;
	}
	n = strlen(p->line);
	if (n == sizeof p->line - 1 && p->line[n - 1] != '\n' && !feof(stdin)) {
		/* an answer longer than the line: the rest would be read as the next answer */
		int c;

		while ((c = getchar()) != EOF && c != '\n')
			;
		if (!p->tty)
			fputc('\n', stdout);
		cli_error("interactive: the answer to '%s' is longer than %zu characters", question, sizeof p->line - 2);
		return -1;
	}
	if (!p->tty) /* echo piped answers so the transcript reads like a session */
		fputs(p->line, stdout);
	while (n > 0 && (p->line[n - 1] == '\n' || p->line[n - 1] == '\r' || p->line[n - 1] == ' '))
		p->line[--n] = '\0';
	return 0;
}

/* A bad answer: on a terminal say so and return 1 (ask again); else fail with 2. */
static int bad_answer(const struct prompter *p, const char *msg)
{
	if (p->tty) {
		printf("  %s; please try again.\n", msg);
		return 1;
	}
	cli_error("interactive: %s", msg);
	return EXIT_USAGE;
}

/* Ask stage 'i''s range "MIN MAX" or "VALUE" into lo/hi. Returns 0 or an exit code. */
static int ask_range(struct prompter *p, const struct ap_stage *s, size_t i, double *lo, double *hi)
{
	char q[64], a[128], b[128], extra[8], msg[256];
	int n, r;

	snprintf(q, sizeof q, " Stage %zu: ", i + 1);
	for (;;) {
		if (ask(p, q) != 0)
			return EXIT_USAGE;
		n = sscanf(p->line, "%127s %127s %7s", a, b, extra);
		if (n < 1 || n > 2 || ap_stage_mr_parse(a, s->mr_max, lo) != 0 ||
		    (n == 2 && ap_stage_mr_parse(b, s->mr_max, hi) != 0)) {
			snprintf(msg, sizeof msg, "stage %zu: '%s' is not 'MIN MAX' or one value", i + 1, p->line);
		} else {
			if (n == 1)
				*hi = *lo;
			if (!(*lo > 1) || !(*hi > 1))
				snprintf(msg, sizeof msg, "stage %zu mass fraction must be greater than 1", i + 1);
			else if (*hi > s->mr_max + AP_MR_ROUNDING || *lo > s->mr_max + AP_MR_ROUNDING)
				snprintf(msg, sizeof msg, "stage %zu mass fraction %g exceeds the motor's maximum %.4f", i + 1,
				         fmax(*lo, *hi), s->mr_max);
			else if (*lo > *hi)
				snprintf(msg, sizeof msg, "stage %zu: MIN %g is greater than MAX %g", i + 1, *lo, *hi);
			else
				return 0;
		}
		if ((r = bad_answer(p, msg)) != 1)
			return r;
	}
}

/* Ask a number (> 0, or empty if 'allow_empty': *out = INFINITY). */
static int ask_positive(struct prompter *p, const char *q, int allow_empty, double *out)
{
	char msg[300];
	int r;

	for (;;) {
		if (ask(p, q) != 0)
			return EXIT_USAGE;
		if (allow_empty && p->line[0] == '\0') {
			*out = INFINITY;
			return 0;
		}
		if (ap_parse_double(p->line, out) == 0 && *out > 0)
			return 0;
		snprintf(msg, sizeof msg, "'%s' is not a positive number", p->line);
		if ((r = bad_answer(p, msg)) != 1)
			return r;
	}
}

static int ask_yes(struct prompter *p, const char *q, int *yes)
{
	if (ask(p, q) != 0)
		return EXIT_USAGE;
	*yes = p->line[0] == 'y' || p->line[0] == 'Y';
	return 0;
}

static int dialogue(struct prompter *p, struct cli_model *m, struct cli_common *c,
                    struct ap_range *ranges, int *progress)
{
	const struct ap_vehicle *v = &m->vehicle;
	double lo[AP_MAX_STAGES], hi[AP_MAX_STAGES], step = 1;
	int any_range = 0, r;
	size_t i;

	printf("apogee %s: 1-D vehicle launch trajectory (%s, payload %.0f kg)\n\n", PACKAGE_VERSION, v->name,
	       v->payload);
	printf("Rocket motor mass fraction data (theoretical max):\n");
	for (i = 0; i < v->nstages; i++)
		printf(" Stage %zu (MR): %.4f\n", i + 1, v->stage[i].mr_max);
	printf("\n==============================\nEnter stage mass fraction (mo/mf) ranges as: min max\n");
	for (i = 0; i < v->nstages; i++) {
		if ((r = ask_range(p, &v->stage[i], i, &lo[i], &hi[i])) != 0)
			return r;
		any_range |= hi[i] > lo[i];
	}
	if (any_range && (r = ask_positive(p, " Mass fraction step size: ", 0, &step)) != 0)
		return r;
	for (i = 0; i < v->nstages; i++)
		ranges[i] = (struct ap_range){ fmin(lo[i], v->stage[i].mr_max), fmin(hi[i], v->stage[i].mr_max),
		                               step };
	printf("Enter simulation parameters\n");
	if ((r = ask_positive(p, " timestep (s): ", 0, &c->opts.dt)) != 0)
		return r;
	if ((r = ask_positive(p, " max time (s) [empty: until impact]: ", 1, &c->opts.t_max)) != 0)
		return r;
	return ask_yes(p, "Display simulation progress? [Y/N]: ", progress);
}

int cmd_interactive(int argc, char **argv)
{
	static const struct option longopts[] = {
		CLI_COMMON_LONGOPTS,
		{ NULL, 0, NULL, 0 }
	};
	struct ap_range ranges[AP_MAX_STAGES];
	struct prompter p;
	struct cli_common c;
	struct cli_model m;
	struct cli_sweep_args a = { cli_default_threads(), 0, 0, 1, 1, 0, NULL };
	char buf[64];
	double estimate, burn = 0;
	int opt, st, yes = 0;
	size_t i;

	cli_common_init(&c);
	while ((opt = cli_getopt(argc, argv, "", longopts)) != -1) {
		if (opt == OPT_HELP)
			return usage();
		if (opt == OPT_DT || opt == OPT_T_MAX)
			return cli_usage_error("interactive: %s is asked for, not an option here",
			                       opt == OPT_DT ? "the time step" : "the maximum time");
		if (opt == '?' || cli_common_option(&c, opt, optarg) != 1)
			return EXIT_USAGE;
	}
	if (optind < argc)
		return cli_usage_error("interactive: unexpected argument '%s'", argv[optind]);
	if ((st = cli_model_load(&m, &c)) != EXIT_OK)
		return st;
	p.tty = isatty(STDIN_FILENO);
	if ((st = dialogue(&p, &m, &c, ranges, &a.progress)) != 0)
		goto out;
	for (i = 0; i < m.vehicle.nstages; i++)
		burn += m.vehicle.stage[i].motor.burn_time;
	estimate = cli_sweep_estimate(&m, &c, ranges, a.threads);
	cli_format_duration(buf, sizeof buf, estimate);
	printf("\nTotal burn time: %.1f s\nNumber of simulations: %zu\nExpected execution time: %s\n", burn,
	       ap_sweep_count(ranges, m.vehicle.nstages), isnan(estimate) ? "unknown" : buf);
	if ((st = ask_yes(&p, "Start simulation? [Y/N]: ", &yes)) != 0)
		goto out;
	if (!yes) {
		printf("Simulation not started.\n");
		st = cli_finish_stdout(EXIT_OK);
		goto out;
	}
	printf("Running simulation...\n");
	fflush(stdout);
	st = cli_run_sweep(&m, &c, ranges, &a);
	st = cli_finish_stdout(st);
out:
	cli_model_free(&m);
	return st;
}
