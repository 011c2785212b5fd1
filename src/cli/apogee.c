/* apogee.c: the apogee command line: dispatch to a command, global --help/--version. */
#include <config.h>

#include "cli.h"

#include <string.h>

static const struct command {
	const char *name;
	int (*run)(int argc, char **argv);
	const char *summary;
} commands[] = {
	{ "motors", cmd_motors, "the motors in SI, their specific impulse and maximum mass fractions" },
	{ "motor", cmd_motor, "one motor's thrust curve: show (and chart), check, convert (.eng, .rse, CSV)" },
	{ "fly", cmd_fly, "one flight: the paper's flight summary, --json, --csv trace" },
	{ "sweep", cmd_sweep, "a grid of stage mass fractions: best flight and apogee range" },
	{ "converge", cmd_converge, "apogee and apogee time against the time step (or dopri5's tolerance)" },
	{ "trade", cmd_trade, "trade factors: d apogee / d input by converged central differences" },
	{ "optimize", cmd_optimize, "maximise an output over chosen inputs under constraints (Nelder-Mead)" },
	{ "interactive", cmd_interactive, "the paper's own question-and-answer run" },
	{ "dispersion", cmd_dispersion, "Monte Carlo dispersion of a definition's uncertain inputs (apogee merge: its shards)" },
	{ "merge", cmd_merge, "join the shards of a dispersion into the whole run's files" },
	{ "report", cmd_report, "every study and figure: index.html, report.pdf, data (the main job)" },
	{ "diff", cmd_diff, "compare two reports' summary.json: every change, with tolerances (exit 3 past one)" },
	{ "atmosphere", cmd_atmosphere, "an atmosphere's temperature, pressure, density and speed of sound by altitude" },
	{ "verify", cmd_verify, "the verification suite: closed forms, orders, the paper's numbers, US 1976 (--junit)" },
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

static int usage(int status)
{
	size_t i;

	if (status != EXIT_OK) {
		fputs("Try 'apogee --help' for more information.\n", stderr);
		return status;
	}
	printf("Usage: apogee COMMAND [OPTION]...\n"
	       "Simulate the flight of a multi-stage solid rocket (by default the paper's wingless\n"
	       "Pegasus XL with a 3000 kg payload, straight up; with a [launch] section in three\n"
	       "dimensions over a rotating Earth) and run the paper's studies and beyond.\n\n"
	       "Commands:\n");
	for (i = 0; i < NCOMMANDS; i++)
		printf("  %-12s %s\n", commands[i].name, commands[i].summary);
	printf("\nRun 'apogee COMMAND --help' for a command's options.\n"
	       "Exit status: 0 success, 1 failure (e.g. output not written), 2 misuse or bad input,\n"
	       "3 a check, requirement or tolerance not met (verify, report, diff).\n");
	return cli_finish_stdout(EXIT_OK);
}

/* The command names, for messages: "motors, motor, ... or atmosphere". */
static void list_commands(FILE *f, const char *last_sep)
{
	size_t i;

	for (i = 0; i < NCOMMANDS; i++)
		fprintf(f, "%s%s", i == 0 ? "" : i + 1 == NCOMMANDS ? last_sep : ", ", commands[i].name);
}

int main(int argc, char **argv)
{
	size_t i;

	cli_signals_install(); /* first: a signal in the first milliseconds is handled too */
	if (argc < 2) {
		fputs("apogee: missing command (", stderr);
		list_commands(stderr, ", ");
		fputs(")\n", stderr);
		return usage(EXIT_USAGE);
	}
	if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0)
		return usage(EXIT_OK);
	if (strcmp(argv[1], "--version") == 0) {
		printf("apogee %s\n", PACKAGE_VERSION);
		return cli_finish_stdout(EXIT_OK);
	}
	for (i = 0; i < NCOMMANDS; i++)
		if (strcmp(argv[1], commands[i].name) == 0) {
			cli_command = commands[i].name;
			return cli_signals_exit(commands[i].run(argc - 1, argv + 1));
		}
	fprintf(stderr, "apogee: unknown command '%s' (expected ", argv[1]);
	list_commands(stderr, " or ");
	fputs(")\n", stderr);
	return usage(EXIT_USAGE);
}
