/* cmd_diff.c: `apogee diff OLD NEW`: compare two reports' summaries (data/summary.json)
 * and print every change (diff.h), exiting 3 when one moved past its tolerance. */
#include <config.h>

#include "cli.h"
#include "diff.h"

#include <string.h>

#define EXIT_TOLERANCE 3 /* a change past its tolerance */

static int usage(void)
{
	printf("Usage: apogee diff OLD NEW [OPTION]...\n"
	       "Compare two reports' results: OLD and NEW are each a report folder (its\n"
	       "data/summary.json is read), its data folder, or a summary.json file. Every value\n"
	       "that changed, appeared or disappeared is printed, in the document's order, under\n"
	       "its key path as summary.json has it (apogee_m, burnout[2].t_s,\n"
	       "grid.apogee_min_m), numbers with their absolute change (NEW - OLD) and relative\n"
	       "change ((NEW - OLD) / |OLD|); the changes past their tolerance come first.\n\n"
	       "      --tol KEY=ABS     KEY may move by at most ABS (in the key's own unit: m for\n"
	       "                        apogee_m, s for t_apogee_s), inclusive\n"
	       "      --tol KEY=REL%%    KEY may move by at most REL percent of |OLD| (a value that\n"
	       "                        was 0 may then not move at all)\n"
	       "      --tol ABS, --tol REL%%  the default for every other key (the same as\n"
	       "                        --tol '*=ABS' or --tol '*=REL%%')\n"
	       "                        KEY is a key path or a pattern in which '*' matches any\n"
	       "                        run of characters: 'burnout[*].t_s', 'grid.*', '*_s'.\n"
	       "                        Where several match, the key itself wins, then the\n"
	       "                        pattern with the most characters other than '*', then the\n"
	       "                        one given last. --tol may be repeated.\n"
	       "      --ignore KEY      leave KEY (a path or pattern, as for --tol) out of the\n"
	       "                        comparison; may be repeated\n"
	       "      --markdown        print a Markdown table (for a pull request comment)\n"
	       "      --json            print JSON: {old, new, compared, changes, past_tolerance,\n"
	       "                        entries: [{key, kind, old, new, abs, rel, tolerance,\n"
	       "                        past_tolerance}]}, in the document's order\n"
	       "      --help            show this help and exit\n\n"
	       "Without --tol the comparison is exact: any change at all counts, down to the last\n"
	       "digit (apogee's outputs are the same byte for byte for the same inputs). A\n"
	       "changed string or boolean, and a key that appeared or disappeared, always counts.\n\n"
	       "Exit status: 0 when nothing moved past its tolerance (\"no changes\" when nothing\n"
	       "changed), 3 when something did, 1 when a file cannot be read or is not valid\n"
	       "JSON (the message names the file and the line), 2 misuse (a bad option or\n"
	       "tolerance, a folder that is not a report).\n");
	return cli_finish_stdout(EXIT_OK);
}

/* Read the summary 'arg' names into 'doc' ('path' gets its file). */
static int load(const char *arg, char *path, size_t size, struct ap_jdoc *doc)
{
	char err[4400];

	if (ap_diff_summary_path(arg, path, size, err, sizeof err) != 0) {
		cli_error("%s", err);
		return EXIT_USAGE;
	}
	if (ap_json_read_file(path, doc, err, sizeof err) != 0) {
		cli_error("%s", err);
		return EXIT_FAIL;
	}
	return EXIT_OK;
}

enum format { TEXT, MARKDOWN, JSON };

static int run(const char *old_arg, const char *new_arg, const struct ap_diff_tols *ts, enum format fmt)
{
	char old_path[4200], new_path[4200];
	struct ap_jdoc old = { NULL, 0, 0 }, new = { NULL, 0, 0 };
	struct ap_diff d;
	int st;

	if ((st = load(old_arg, old_path, sizeof old_path, &old)) != EXIT_OK ||
	    (st = load(new_arg, new_path, sizeof new_path, &new)) != EXIT_OK)
		goto out;
	if (ap_diff_compare(&old, &new, ts, &d) != 0) {
		cli_error("out of memory comparing %s with %s", old_path, new_path);
		st = EXIT_FAIL;
		goto out;
	}
	if (fmt == JSON)
		ap_diff_write_json(stdout, &d, old_path, new_path);
	else if (fmt == MARKDOWN)
		ap_diff_write_markdown(stdout, &d, old_path, new_path);
	else
		ap_diff_write_text(stdout, &d, old_path, new_path);
	st = cli_finish_stdout(d.npast ? EXIT_TOLERANCE : EXIT_OK);
	ap_diff_free(&d);
out:
	ap_jdoc_free(&old);
	ap_jdoc_free(&new);
	return st;
}

int cmd_diff(int argc, char **argv)
{
	static const struct option longopts[] = {
		{ "tol", required_argument, NULL, OPT_VARY },
		{ "ignore", required_argument, NULL, OPT_CONSTRAINT },
		{ "markdown", no_argument, NULL, OPT_CSV },
		{ "json", no_argument, NULL, OPT_JSON },
		{ "help", no_argument, NULL, OPT_HELP },
		{ NULL, 0, NULL, 0 }
	};
	static struct ap_diff_tols ts;
	enum format fmt = TEXT;
	char err[512];
	int opt;

	ts.n = 0;
	while ((opt = cli_getopt(argc, argv, "", longopts)) != -1) {
		switch (opt) {
		case OPT_HELP: return usage();
		case OPT_VARY:
			if (ap_diff_tol_add(&ts, optarg, err, sizeof err) != 0)
				return cli_usage_error("--tol %s: %s", optarg, err);
			break;
		case OPT_CONSTRAINT:
			if (ap_diff_ignore_add(&ts, optarg, err, sizeof err) != 0)
				return cli_usage_error("--ignore %s: %s", optarg, err);
			break;
		case OPT_CSV:
		case OPT_JSON:
			if (fmt != TEXT && fmt != (opt == OPT_JSON ? JSON : MARKDOWN))
				return cli_usage_error("--markdown and --json: choose one");
			fmt = opt == OPT_JSON ? JSON : MARKDOWN;
			break;
		default: return EXIT_USAGE;
		}
	}
	if (argc - optind < 2)
		return cli_usage_error("diff: %s (expected OLD NEW: two report folders or summary.json files)",
		                       argc - optind == 0 ? "missing OLD and NEW" : "missing NEW");
	if (argc - optind > 2)
		return cli_usage_error("diff: unexpected argument '%s'", argv[optind + 2]);
	return run(argv[optind], argv[optind + 1], &ts, fmt);
}
