/* cmd_report.c: `apogee report`: run every study of a report definition (default: the
 * paper's, reports/paper.ini) and write the report folder: index.html, figures, report.pdf
 * and the data. Works without a display. */
#include <config.h>

#include "cli.h"
#include "json_read.h"
#include "manifest.h"
#include "report.h"
#include "report_io.h"
#include "report_req.h"
#include "text.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A requirement of the definition not met (DESIGN.md's status 3): the report is written. */
#define EXIT_NOT_MET 3

enum { OPT_JUNIT = OPT_MR_N + 64 }; /* past the sweep's --mr<k> */

static int usage(void)
{
	printf("Usage: apogee report [REPORT.ini] [OPTION]...\n"
	       "Run every study of a report definition and write the report: DIR/index.html, the\n"
	       "figures (figures/*.png, and .pdf/.svg with --format), report.pdf and data/ (the\n"
	       "trajectory and sweep CSVs, summary.json), and dispersion/ (the samples, their\n"
	       "statistics and figures) for a [dispersion] section. The default definition is the\n"
	       "paper's (reports/paper.ini); a bare name is looked up among the installed\n"
	       "definitions. The report is written into a temporary folder and moved into place at\n"
	       "the end, so a run that fails or is interrupted leaves the previous report as it was.\n\n"
	       "  -o, --output DIR      the report folder (default: reports/out/NAME)\n"
	       "      --format LIST     figure formats: png (always), pdf, svg; e.g. png,pdf,svg\n"
	       "      --self-contained  one index.html with the CSS inline and the PNGs as data URIs\n"
	       "      --junit FILE      also write JUnit XML to FILE: a test case per requirement and per\n"
	       "                        verification check (as apogee verify --junit)\n"
	       "      --baseline DIR    compare with the report in DIR (an earlier run's folder): a\n"
	       "                        \"Changes since the baseline\" section (every value of\n"
	       "                        data/summary.json that changed, as apogee diff lists them) and\n"
	       "                        the baseline's trajectory drawn under this run's in new\n"
	       "                        figures; DIR missing or not a report is an error (exit 2)\n"
	       "      --data-dir DIR    data folder (motors/, vehicles/, atmosphere/, aero/, reference/)\n"
	       "      --threads N       flights flown, and files written, at once (default: the\n"
	       "                        number of processors); the report is the same whatever N\n"
	       "      --quiet           no progress bar or summary on stderr\n"
	       "      --yes             run a report estimated to take over three minutes (a large\n"
	       "                        [grid]) without asking\n"
	       "      --check DIR       rerun the report in DIR from its manifest (data/summary.json:\n"
	       "                        the same definition and options, SOURCE_DATE_EPOCH as then)\n"
	       "                        into a temporary folder and compare every file byte for byte;\n"
	       "                        list the files that differ and the inputs whose SHA-256\n"
	       "                        changed. Exit 0 when identical, 3 when not. DIR is not\n"
	       "                        modified; run it from the folder the report was made in\n"
	       "      --help            show this help and exit\n\n"
	       "Overrides of the definition's [report] keys (every study uses them):\n"
	       "      --vehicle FILE    vehicle (a path, or a name in the data folder's vehicles/)\n"
	       "      --payload KG      payload mass in kg (payload_kg)\n"
	       "      --mr A,B,C        the reference flight's mass fractions, each a number, 'max'\n"
	       "                        or 'half' (mass_fractions)\n"
	       "      --method M        euler, rk4 or dopri5 (method)\n"
	       "      --dt S            time step of euler and rk4 in seconds (dt_s)\n"
	       "      --rtol R, --atol A  dopri5's tolerances (rtol, atol)\n"
	       "      --t-max S         stop each flight at S seconds\n"
	       "      --no-drag         switch drag off (drag = off)\n"
	       "      --gravity MODEL   inverse-square, uniform or none (gravity)\n"
	       "      --atmosphere A    paper (the vehicle's table), us1976 or a table's name (atmosphere)\n"
	       "      --density-interp I  linear or log (density_interp)\n"
	       "      --max-steps N     fail a flight that takes more than N steps (default 1e8)\n\n"
	       "A definition's [requirements] section (R-001 = apogee_m >= 1000 km, ... at P5) opens\n"
	       "the report with a compliance table; DIR/summary.md sums the report up for a pull request.\n"
	       "Exit status: 0 when the report is written and every requirement passes; 3 when one\n"
	       "fails or is not evaluated (a statistic without a dispersion), the report written all\n"
	       "the same; 1 when the run or a file fails; 2 for misuse or a bad definition.\n");
	return cli_finish_stdout(EXIT_OK);
}

static int parse_formats(const char *arg, int *pdf, int *svg)
{
	char buf[128], *tok, *save = NULL;

	if (strlen(arg) >= sizeof buf)
		return cli_usage_error("--format: list too long");
	strcpy(buf, arg);
	*pdf = *svg = 0;
	for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		if (strcmp(tok, "pdf") == 0)
			*pdf = 1;
		else if (strcmp(tok, "svg") == 0)
			*svg = 1;
		else if (strcmp(tok, "png") != 0)
			return cli_usage_error("--format: '%s' is not a format (expected png, pdf or svg)", tok);
	}
	return EXIT_OK;
}

/* The model options given on the command line, in the order given, as "--opt value"
 * pairs for the reproducing command. */
#define MAX_OVERRIDES 16

struct run_args {
	const char *def_arg, *out, *formats, *data_dir, *junit, *baseline;
	const char *out_arg;             /* -o as given, for the reproducing command */
	const char *check_dir;           /* --check DIR */
	int checking;                    /* this run is --check's rerun: stdout stays open */
	int pdf, svg, self_contained, quiet, assume_yes;
	unsigned threads;
	struct cli_common over;          /* the overrides, parsed and checked */
	unsigned given;                  /* bit (opt - OPT_VEHICLE): that option was given */
	const char *arg_name[MAX_OVERRIDES], *arg_value[MAX_OVERRIDES];
	size_t nargs;
};

#define GIVEN(a, opt) (((a)->given >> ((opt) - OPT_VEHICLE)) & 1u)

/* The words of the command that reproduces the report (at most 12 + 2 MAX_OVERRIDES;
 * the option names point into 'names', which has room for MAX_OVERRIDES), in the order
 * they were always written. Returns their count. */
#define MAX_WORDS (12 + 2 * MAX_OVERRIDES)

static size_t command_argv(const struct run_args *a, const char **w, char (*names)[32])
{
	size_t n = 0, i;

	w[n++] = "apogee";
	w[n++] = "report";
	if (a->def_arg)
		w[n++] = a->def_arg;
	if (a->out_arg)
		w[n++] = "-o", w[n++] = a->out_arg;
	if (a->formats)
		w[n++] = "--format", w[n++] = a->formats;
	if (a->self_contained)
		w[n++] = "--self-contained";
	if (a->baseline)
		w[n++] = "--baseline", w[n++] = a->baseline;
	if (a->data_dir)
		w[n++] = "--data-dir", w[n++] = a->data_dir;
	for (i = 0; i < a->nargs; i++) {
		snprintf(names[i], sizeof names[i], "--%s", a->arg_name[i]);
		w[n++] = names[i];
		if (a->arg_value[i])
			w[n++] = a->arg_value[i];
	}
	return n;
}

/* The words joined by spaces, as the page shows the command. */
static void command_text(char *buf, size_t size, const char *const *w, size_t n)
{
	size_t len = 0, i;

	buf[0] = '\0';
	for (i = 0; i < n && len < size; i++)
		len += (size_t)snprintf(buf + len, size - len, "%s%s", i ? " " : "", w[i]);
}

/* The atmospheres the verification compares: the definition's table (or the vehicle's,
 * when the report flies US 1976) and US 1976. Loaded here unless the model has them. */
static int verification_atmospheres(struct cli_model *m, struct ap_atmos *table, struct ap_atmos *us,
                                    struct ap_campaign_atmospheres *out)
{
	char path[4300];
	struct ap_diag d;

	if (m->atm.kind == AP_ATMOS_TABLE) {
		out->table = &m->atm;
	} else {
		if (ap_vehicle_table_path(path, sizeof path, m->vehicle_path, m->data_dir, "atmosphere",
		                          m->vehicle.atmosphere, &d) != AP_OK || ap_atmos_load(table, path, &d) != AP_OK)
			goto fail;
		out->table = table;
	}
	if (m->atm.kind == AP_ATMOS_US1976) {
		out->us1976 = &m->atm;
	} else {
		if (ap_atmos_load_us1976(us, m->data_dir, &d) != AP_OK)
			goto fail;
		out->us1976 = us;
	}
	return EXIT_OK;
fail:
	cli_error("%s", d.msg);
	return EXIT_USAGE;
}

/* Command-line overrides of the definition's [report] keys (checked when parsed). */
static void apply_overrides(const struct run_args *a, struct ap_campaign_def *def)
{
	const struct cli_common *o = &a->over;

	if (GIVEN(a, OPT_VEHICLE))
		snprintf(def->vehicle, sizeof def->vehicle, "%s", o->vehicle);
	if (GIVEN(a, OPT_PAYLOAD))
		def->payload = o->payload;
	if (GIVEN(a, OPT_MR))
		snprintf(def->mr, sizeof def->mr, "%s", o->mr);
	if (GIVEN(a, OPT_METHOD))
		def->opts.method = o->opts.method;
	if (GIVEN(a, OPT_DT))
		def->opts.dt = o->opts.dt;
	if (GIVEN(a, OPT_T_MAX))
		def->opts.t_max = o->opts.t_max;
	if (GIVEN(a, OPT_RTOL))
		def->opts.rtol = o->opts.rtol;
	if (GIVEN(a, OPT_ATOL))
		def->opts.atol = o->opts.atol;
	if (GIVEN(a, OPT_NO_DRAG))
		def->opts.drag = 0;
	if (GIVEN(a, OPT_GRAVITY))
		def->opts.gravity = o->opts.gravity;
	if (GIVEN(a, OPT_ATMOSPHERE))
		snprintf(def->atmosphere, sizeof def->atmosphere, "%s", o->atmosphere);
	if (GIVEN(a, OPT_DENSITY_INTERP))
		def->log_density = o->log_density;
	if (GIVEN(a, OPT_MAX_STEPS))
		def->opts.max_steps = o->opts.max_steps;
	/* the definition's title describes the definition's run: say that this one differs,
	 * and how (a title that names the definition's vehicle is wrong for another one) */
	if (a->given) {
		char list[sizeof def->title + 64] = "";
		size_t len = strlen(def->title), room, i, n = 0;

		for (i = 0; i < a->nargs && n < sizeof list - 1; i++) {
			snprintf(list + n, sizeof list - n, "%s--%s%s%s", i ? ", " : "", a->arg_name[i],
			         a->arg_value[i] ? " " : "", a->arg_value[i] ? a->arg_value[i] : "");
			n += strlen(list + n);
		}
		/* what does not fit is cut at a whole UTF-8 character, and says so */
		room = sizeof def->title - 1 - len - strlen(", with command-line overrides ()");
		if (len + strlen(", with command-line overrides ()") < sizeof def->title && n > room) {
			char cut[sizeof list];

			ap_text_copy(cut, room > 3 ? room - 2 : 1, list); /* at most room - 3 bytes */
			snprintf(list, sizeof list, "%s...", cut);
		}
		snprintf(def->title + len, sizeof def->title - len, ", with command-line overrides (%s)", list);
	}
}

/* The definition's sweeps counted (a grid beyond a sweep's limit is an error) and timed
 * as `sweep` times them, asking over three minutes as `sweep` does (or --yes). */
static int estimate(const struct run_args *a, const struct ap_campaign_def *def, const struct cli_model *m)
{
	struct ap_vehicle first;
	struct ap_diag d;
	size_t flights;
	double one;
	int st;

	if (ap_campaign_count(def, &m->vehicle, &flights, &first, &d) != AP_OK) {
		size_t n = strlen(def->path);

		/* a [dispersion] input's error names its line already ("path:line: ...") */
		if (strncmp(d.msg, def->path, n) == 0 && d.msg[n] == ':')
			cli_error("%s", d.msg);
		else
			cli_error("%s: %s", def->path, d.msg);
		return EXIT_USAGE;
	}
	if ((st = cli_flight_estimate(m, &first, &def->opts, &one)) != EXIT_OK)
		return st;
	one *= (double)(flights + 1) / (double)(a->threads < flights + 1 ? a->threads : flights + 1);
	return cli_confirm(one, a->assume_yes, "report") ? EXIT_OK : EXIT_USAGE;
}

/* The vehicle to load: an override as given; the definition's own relative to its folder. */
static void vehicle_path(char *out, size_t size, const struct run_args *a, const struct ap_campaign_def *def)
{
	const char *slash = strrchr(def->path, '/');
	size_t len = strlen(def->vehicle);

	snprintf(out, size, "%s", def->vehicle);
	if (GIVEN(a, OPT_VEHICLE) || !slash || def->vehicle[0] == '/')
		return;
	if (strchr(def->vehicle, '/')) {
		/* a relative vehicle path is relative to the definition's folder */
		snprintf(out, size, "%.*s/%s", (int)(slash - def->path), def->path, def->vehicle);
	} else if (len > 4 && strcmp(def->vehicle + len - 4, ".ini") == 0) {
		/* so is a file name beside it ("vehicle = my-rocket.ini") */
		snprintf(out, size, "%.*s/%s", (int)(slash - def->path), def->path, def->vehicle);
		if (access(out, F_OK) != 0)
			snprintf(out, size, "%s", def->vehicle);
	}
}

/* The definition's mass fractions ('max' and 'half' allowed) checked on the loaded vehicle
 * now, so a bad one is named before any study runs (the campaign applies them itself). */
static int apply_mr(struct cli_model *m, const struct run_args *a, const struct ap_campaign_def *def)
{
	struct ap_diag d;

	if (!def->mr[0])
		return EXIT_OK;
	if (ap_vehicle_set_mr_text(&m->vehicle, def->mr, &d) != AP_OK) {
		if (GIVEN(a, OPT_MR))
			return cli_usage_error("--mr: %s", d.msg);
		cli_error("%s: mass_fractions: %s", def->path, d.msg);
		return EXIT_USAGE;
	}
	return EXIT_OK;
}

static int load_reference(struct ap_reference *ref, const struct ap_campaign_def *def, const char *data_dir,
                          char *path, size_t size)
{
	struct ap_diag d;

	snprintf(path, size, "%s/reference/%s.ini", data_dir, def->reference);
	if (ap_reference_load(ref, path, &d) != AP_OK) {
		cli_error("%s", d.msg);
		return EXIT_USAGE;
	}
	return EXIT_OK;
}

static int compare_str(const void *a, const void *b)
{
	return strcmp(a, b);
}

/* Count the files of 'dir' (not recursing); 'stems' gets the number of distinct names
 * without their extension, 'exts' the extensions seen, sorted ("pdf/png/svg").
 * Returns -1 if 'dir' cannot be read. */
static int count_files(const char *dir, int *stems, char *exts, size_t esize)
{
	char seen[64][64], ext[8][16];
	struct dirent *e;
	DIR *d = opendir(dir);
	int n = 0, ns = 0, ne = 0, k;
	const char *dot;
	size_t len = 0, stem;

	exts[0] = '\0';
	if (!d)
		return -1;
	while ((e = readdir(d)) != NULL) {
		if (e->d_name[0] == '.')
			continue;
		n++;
		dot = strrchr(e->d_name, '.');
		stem = dot ? (size_t)(dot - e->d_name) : strlen(e->d_name);
		if (stem > 7 && strncmp(e->d_name + stem - 7, "-narrow", 7) == 0)
			stem -= 7; /* a figure's phone-sized variant is the same figure */
		for (k = 0; k < ns && (strlen(seen[k]) != stem || strncmp(seen[k], e->d_name, stem) != 0); k++)
			;
		if (k == ns && ns < 64)
			snprintf(seen[ns++], sizeof seen[0], "%.*s", (int)stem, e->d_name);
		for (k = 0; dot && k < ne && strcmp(ext[k], dot + 1) != 0; k++)
			;
		if (dot && k == ne && ne < 8)
			snprintf(ext[ne++], sizeof ext[0], "%s", dot + 1);
	}
	closedir(d);
	qsort(ext, (size_t)ne, sizeof ext[0], compare_str);
	for (k = 0; k < ne && len < esize; k++)
		len += (size_t)snprintf(exts + len, esize - len, "%s%s", k ? "/" : "", ext[k]);
	*stems = ns;
	return n;
}

/* The closing line: the report folder as an absolute path, what it holds, the time. */
static void print_written(const char *out, double seconds)
{
	char dir[PATH_MAX + 8], cwd[PATH_MAX], sub[PATH_MAX + 16], exts[64], top[256], when[64];
	const char *names[] = { "index.html", "report.css", "report.pdf" };
	int nfig, stems, ndata, dummy;
	size_t i, len = 0, olen;

	while (out[0] == '.' && out[1] == '/') /* "./x": the same folder as "x" */
		out += 2;
	olen = strlen(out);
	if (out[0] != '/' && getcwd(cwd, sizeof cwd))
		snprintf(dir, sizeof dir, "%s/%s", strcmp(cwd, "/") ? cwd : "", out);
	else
		snprintf(dir, sizeof dir, "%s", out);
	if (olen && out[olen - 1] == '/')
		dir[strlen(dir) - 1] = '\0';
	top[0] = '\0';
	for (i = 0; i < sizeof names / sizeof names[0]; i++) {
		snprintf(sub, sizeof sub, "%s/%s", dir, names[i]);
		if (access(sub, F_OK) == 0)
			len += (size_t)snprintf(top + len, sizeof top - len, "%s%s", len ? ", " : "", names[i]);
	}
	snprintf(sub, sizeof sub, "%s/figures", dir);
	nfig = count_files(sub, &stems, exts, sizeof exts);
	if (nfig > 0)
		len += (size_t)snprintf(top + len, sizeof top - len, "%s%d figure%s in %s", len ? ", " : "", stems,
		                        stems == 1 ? "" : "s", exts);
	snprintf(sub, sizeof sub, "%s/data", dir);
	ndata = count_files(sub, &dummy, exts, sizeof exts);
	if (ndata > 0)
		len += (size_t)snprintf(top + len, sizeof top - len, "%s%d data file%s", len ? ", " : "", ndata,
		                        ndata == 1 ? "" : "s");
	snprintf(sub, sizeof sub, "%s/dispersion/figures", dir);
	if (len < sizeof top && count_files(sub, &stems, exts, sizeof exts) > 0) /* a [dispersion]'s folder */
		snprintf(top + len, sizeof top - len, ", the dispersion's samples, statistics and %d figure%s in "
		         "dispersion/", stems, stems == 1 ? "" : "s");
	cli_format_duration(when, sizeof when, seconds);
	fprintf(stderr, "apogee: wrote %s/ (%s) in %s\n", dir, top, when);
}

/* The requirements' verdict on stderr (a failure even with --quiet) and the exit status. */
static int requirements_status(const struct ap_campaign_def *def, const struct ap_req_eval *req, int quiet)
{
	struct ap_req_table *t;
	int pass = ap_req_all_pass(req);

	if (def->requirements.n == 0 || (quiet && pass))
		return EXIT_OK;
	if (!(t = malloc(sizeof *t))) {
		cli_error("out of memory");
		return EXIT_FAIL;
	}
	ap_report_req_table(def, req, t);
	fprintf(stderr, "apogee: requirements: %s\n", t->verdict);
	free(t);
	return pass ? EXIT_OK : EXIT_NOT_MET;
}

/* Read the baseline report 'dir': EXIT_USAGE when it is missing or not a report, EXIT_FAIL
 * when its files cannot be read (the message names the file and line). */
static int load_baseline(struct ap_baseline *b, const char *dir)
{
	struct ap_diag d;
	enum ap_status st = ap_baseline_load(b, dir, &d);

	if (st == AP_OK)
		return EXIT_OK;
	cli_error("%s", d.msg);
	ap_baseline_free(b);
	return st == AP_EINVAL ? EXIT_USAGE : EXIT_FAIL;
}

/* A signal stopped the run: say so (main then ends the program by the signal). */
static int interrupted(const char *out)
{
	cli_error("interrupted: %s left as it was", out);
	return EXIT_FAIL;
}

static int run(const struct run_args *a)
{
	static struct ap_campaign camp;
	static struct ap_reference ref;
	static struct ap_req_eval req;
	static struct ap_atmos vtable, vus;
	static struct ap_baseline base;
	struct ap_campaign_atmospheres atms = { NULL, NULL };
	struct ap_campaign_def def;
	struct ap_report_opts o;
	struct cli_common c;
	struct cli_model m;
	struct cli_progress prog;
	struct ap_diag d;
	char path[4300], reports[4200], out[4300], tdir[4300], cmd[8192], software[64], index[4400], vehicle[8400];
	char refpath[4300] = "", names[MAX_OVERRIDES][32];
	const char *words[MAX_WORDS];
	struct ap_report_sources src;
	int st;

	/* the studies and the writer check the flag: a signal stops them, the temporary folder
	 * is removed, the previous report stays, and main ends the program by the signal */
	cli_signals_poll(1);
	/* the baseline first: a bad one is named before any study runs, and nothing is written */
	if (a->baseline && (st = load_baseline(&base, a->baseline)) != EXIT_OK)
		return st;
	snprintf(reports, sizeof reports, "%s/reports", cli_share_dir());
	cli_named_file(path, sizeof path, reports, a->def_arg ? a->def_arg : "paper");
	if (ap_campaign_def_load(&def, path, &d) != AP_OK) {
		cli_error("%s", d.msg);
		return EXIT_USAGE;
	}
	apply_overrides(a, &def);
	if (def.have_dispersion && !a->quiet)
		cli_warn_dispersion(&def.disp);
	def.opts.cancel = &cli_cancel;
	snprintf(out, sizeof out, "%s", a->out ? a->out : "");
	if (!a->out)
		snprintf(out, sizeof out, "reports/out/%s", def.name);
	cli_common_init(&c);
	vehicle_path(vehicle, sizeof vehicle, a, &def);
	c.vehicle = vehicle;
	c.atmosphere = def.atmosphere[0] ? def.atmosphere : NULL;
	c.log_density = def.log_density;
	c.data_dir = a->data_dir;
	if ((st = cli_model_load(&m, &c)) != EXIT_OK) {
		ap_baseline_free(&base);
		return st;
	}
	{
		enum ap_status ds = ap_report_dir_check(out, &d); /* before the studies, not after them */

		if (ds != AP_OK) {
			cli_error("%s", d.msg);
			st = ds == AP_EINVAL ? EXIT_USAGE : EXIT_FAIL;
			goto out;
		}
	}
	cli_input_add("report definition", def.path);
	if (a->junit && (st = cli_output_check(a->junit)) != EXIT_OK)
		goto out;
	if ((st = apply_mr(&m, a, &def)) != EXIT_OK)
		goto out;
	if (def.reference[0] && (st = load_reference(&ref, &def, m.data_dir, refpath, sizeof refpath)) != EXIT_OK)
		goto out;
	if (def.verify && (st = verification_atmospheres(&m, &vtable, &vus, &atms)) != EXIT_OK)
		goto out;
	if ((st = estimate(a, &def, &m)) != EXIT_OK) {
		if (cli_cancel) /* a signal during the pilot flight */
			st = interrupted(out);
		goto out;
	}
	cli_progress_init(&prog, a->quiet);
	if (ap_campaign_run(&camp, &def, &m.vehicle, &m.atm, &m.aero, a->threads, cli_progress_cb, &prog, &d) != AP_OK) {
		cli_progress_end(&prog);
		st = cli_cancel ? interrupted(out) : (cli_error("%s: %s", def.path, d.msg), EXIT_USAGE);
		goto out;
	}
	cli_progress_end(&prog);
	if (def.verify && ap_campaign_verify(&camp, &def, &atms, &m.atm, &m.aero, &d) != AP_OK) {
		st = cli_cancel ? interrupted(out) : (cli_error("%s: verification: %s", def.path, d.msg), EXIT_FAIL);
		goto out;
	}
	if (cli_cancel) { /* a signal after the studies' last check */
		st = interrupted(out);
		goto out;
	}
	if (ap_report_req_evaluate(&camp, &def, &req, &d) != AP_OK) {
		cli_error("%s", d.msg);
		st = EXIT_USAGE;
		goto out;
	}
	snprintf(tdir, sizeof tdir, "%s/templates", cli_share_dir());
	snprintf(software, sizeof software, "apogee %s", PACKAGE_VERSION);
	src = (struct ap_report_sources){ cli_share_dir(), m.data_dir, &m.aero, { atms.table, atms.us1976 },
	                                  m.wind_path, refpath, words, command_argv(a, words, names) };
	command_text(cmd, sizeof cmd, words, src.argc);
	o = (struct ap_report_opts){ out, tdir, a->pdf, a->svg, a->self_contained, 2.0, software, cmd, &def,
	                             def.reference[0] ? &ref : NULL, &cli_cancel, a->threads, NULL, &req,
	                             a->baseline ? &base : NULL, &src, NULL };
	if (ap_report_write(&camp, &o, index, sizeof index, &d) != AP_OK) {
		cli_error("%s", d.msg);
		st = EXIT_FAIL;
		goto out;
	}
	if (a->junit && ap_report_junit_write(a->junit, &camp, &def, def.reference[0] ? &ref : NULL, &req, NULL, 0, &d) != AP_OK) {
		cli_error("%s", d.msg);
		st = EXIT_FAIL;
		goto out;
	}
	if (!a->quiet)
		print_written(out, cli_now() - prog.t_start);
	/* --check's rerun compares bytes: the requirements' verdict is in them, not its status */
	st = a->checking ? EXIT_OK : cli_finish_stdout(requirements_status(&def, &req, a->quiet));
out:
	ap_baseline_free(&base);
	ap_campaign_free(&camp);
	cli_model_free(&m);
	if (atms.table == &vtable)
		ap_atmos_free(&vtable);
	if (atms.us1976 == &vus)
		ap_atmos_free(&vus);
	return st;
}

/* A model option of the definition's: checked by the common parser, recorded for the
 * reproducing command. Returns EXIT_OK or EXIT_USAGE. */
static int override_option(struct run_args *a, int opt, const char *name, const char *arg)
{
	if (cli_common_option(&a->over, opt, arg) != 1)
		return EXIT_USAGE;
	a->given |= 1u << (opt - OPT_VEHICLE);
	if (a->nargs < MAX_OVERRIDES) {
		a->arg_name[a->nargs] = name;
		a->arg_value[a->nargs++] = arg;
	}
	return EXIT_OK;
}

/* Not one of cli.h's shared codes: report's alone. */
#define OPT_CHECK 1000
#ifndef EXIT_UNMET
#define EXIT_UNMET 3  /* DESIGN.md: a requirement or tolerance not met (--check: not identical) */
#endif

/* Parse report's options into 'a' (zeroed here). Returns EXIT_OK, EXIT_USAGE after the
 * error, or -1 for --help. */
static int parse_args(struct run_args *a, int argc, char **argv)
{
	static const struct option longopts[] = {
		{ "output", required_argument, NULL, 'o' },
		{ "format", required_argument, NULL, OPT_CSV },
		{ "self-contained", no_argument, NULL, OPT_YES },
		{ "junit", required_argument, NULL, OPT_JUNIT },
		{ "baseline", required_argument, NULL, OPT_SAMPLE },
		{ "data-dir", required_argument, NULL, OPT_DATA_DIR },
		{ "threads", required_argument, NULL, OPT_THREADS },
		{ "quiet", no_argument, NULL, OPT_QUIET },
		{ "vehicle", required_argument, NULL, OPT_VEHICLE },
		{ "payload", required_argument, NULL, OPT_PAYLOAD },
		{ "mr", required_argument, NULL, OPT_MR },
		{ "method", required_argument, NULL, OPT_METHOD },
		{ "dt", required_argument, NULL, OPT_DT },
		{ "t-max", required_argument, NULL, OPT_T_MAX },
		{ "rtol", required_argument, NULL, OPT_RTOL },
		{ "atol", required_argument, NULL, OPT_ATOL },
		{ "no-drag", no_argument, NULL, OPT_NO_DRAG },
		{ "gravity", required_argument, NULL, OPT_GRAVITY },
		{ "atmosphere", required_argument, NULL, OPT_ATMOSPHERE },
		{ "density-interp", required_argument, NULL, OPT_DENSITY_INTERP },
		{ "max-steps", required_argument, NULL, OPT_MAX_STEPS },
		{ "yes", no_argument, NULL, OPT_ASSUME_YES },
		{ "check", required_argument, NULL, OPT_CHECK },
		{ "help", no_argument, NULL, OPT_HELP },
		{ NULL, 0, NULL, 0 }
	};
	const struct option *lo;
	int opt;

	memset(a, 0, sizeof *a);
	cli_common_init(&a->over);
	a->threads = cli_default_threads();
	optind = 0; /* glibc: start afresh (--check parses a second command line) */
	while ((opt = cli_getopt(argc, argv, "o:", longopts)) != -1) {
		switch (opt) {
		case OPT_HELP: return -1;
		case 'o':
			if (!optarg[0])
				return cli_usage_error("-o: an empty folder name");
			a->out = a->out_arg = optarg;
			break;
		case OPT_CSV:
			if (parse_formats(optarg, &a->pdf, &a->svg) != EXIT_OK)
				return EXIT_USAGE;
			a->formats = optarg;
			break;
		case OPT_YES: a->self_contained = 1; break;
		case OPT_SAMPLE:
			if (!optarg[0])
				return cli_usage_error("--baseline: an empty folder name");
			a->baseline = optarg;
			break;
		case OPT_DATA_DIR: a->data_dir = optarg; break;
		case OPT_JUNIT:
			if (!optarg[0])
				return cli_usage_error("--junit: an empty file name");
			a->junit = optarg;
			break;
		case OPT_QUIET: a->quiet = 1; break;
		case OPT_ASSUME_YES: a->assume_yes = 1; break;
		case OPT_CHECK: a->check_dir = optarg; break;
		case OPT_THREADS:
			if (cli_threads(optarg, &a->threads) != 0)
				return EXIT_USAGE;
			break;
		case OPT_VEHICLE: case OPT_PAYLOAD: case OPT_MR: case OPT_METHOD: case OPT_DT: case OPT_T_MAX:
		case OPT_RTOL: case OPT_ATOL: case OPT_NO_DRAG: case OPT_GRAVITY: case OPT_ATMOSPHERE:
		case OPT_DENSITY_INTERP: case OPT_MAX_STEPS:
			for (lo = longopts; lo->val != opt; lo++)
				;
			if (override_option(a, opt, lo->name, lo->has_arg ? optarg : NULL) != EXIT_OK)
				return EXIT_USAGE;
			break;
		default: return EXIT_USAGE;
		}
	}
	if (optind < argc)
		a->def_arg = argv[optind++];
	if (optind < argc)
		return cli_usage_error("report: unexpected argument '%s'", argv[optind]);
	return EXIT_OK;
}

/* SOURCE_DATE_EPOCH as the manifest of 'doc' recorded it: set to its value, or unset. */
static void recorded_epoch(const struct ap_jdoc *doc)
{
	const struct ap_jleaf *l = ap_jdoc_get(doc, "manifest.source_date_epoch");
	char v[32];

	if (l && l->type == AP_JNUM) {
		snprintf(v, sizeof v, "%.0f", l->num);
		setenv("SOURCE_DATE_EPOCH", v, 1);
	} else if (l && l->type == AP_JSTR) {
		setenv("SOURCE_DATE_EPOCH", l->str, 1);
	} else {
		unsetenv("SOURCE_DATE_EPOCH");
	}
}

/* The recorded command's words ("apogee", "report", ...) from 'doc' into 'w' (at most
 * 'max'); returns their count, or 0 after the error when there is none. */
static size_t recorded_command(const struct ap_jdoc *doc, const char *file, char **w, size_t max)
{
	char key[64];
	size_t n;

	for (n = 0; n < max; n++) {
		const char *s;

		snprintf(key, sizeof key, "manifest.command[%zu]", n);
		if (!(s = ap_jdoc_string(doc, key)))
			break;
		w[n] = (char *)s;
	}
	if (n < 2 || strcmp(w[0], "apogee") != 0 || strcmp(w[1], "report") != 0) {
		cli_error("%s: no manifest.command of an 'apogee report' (a report made before manifests, or "
		          "not one of apogee's)", file);
		return 0;
	}
	w[n] = NULL;
	return n;
}

/* --check DIR: rerun the report DIR's manifest recorded into a temporary folder, compare. */
static int check_report(const char *dir, unsigned threads)
{
	static struct run_args a;
	struct ap_manifest_diffs diffs = { NULL, 0, 0, 0 };
	struct ap_jdoc doc = { NULL, 0, 0 };
	char file[4300], err[600], tmp[4200], out[4300], *w[MAX_WORDS + 2];
	const char *tdir = getenv("TMPDIR");
	struct ap_diag d;
	size_t n, i;
	int st;

	snprintf(file, sizeof file, "%s/data/summary.json", dir);
	if (ap_json_read_file(file, &doc, err, sizeof err) != 0) {
		cli_error("--check: %s (DIR must be a report folder with its data/)", err);
		return EXIT_USAGE;
	}
	if (!(n = recorded_command(&doc, file, w, MAX_WORDS + 1))) {
		ap_jdoc_free(&doc);
		return EXIT_USAGE;
	}
	/* "report" stands for the program's name as getopt sees it */
	if ((st = parse_args(&a, (int)n - 1, w + 1)) != EXIT_OK) {
		cli_error("%s: the recorded command cannot be rerun", file);
		ap_jdoc_free(&doc);
		return EXIT_USAGE;
	}
	/* the rerun writes its temporary folder and nothing else: a recorded --junit FILE (the
	 * manifest is the report's own text, which anyone may have edited) is not written */
	a.junit = NULL;
	a.check_dir = NULL;
	snprintf(tmp, sizeof tmp, "%s/apogee-check-XXXXXX", tdir && tdir[0] ? tdir : "/tmp");
	if (!mkdtemp(tmp)) {
		cli_error("--check: cannot create a temporary folder %s: %s", tmp, strerror(errno));
		ap_jdoc_free(&doc);
		return EXIT_FAIL;
	}
	snprintf(out, sizeof out, "%s/report", tmp);
	a.out = out;
	a.quiet = a.assume_yes = a.checking = 1;
	a.threads = threads;
	recorded_epoch(&doc);
	st = run(&a);
	if (st == EXIT_OK && ap_manifest_compare(dir, out, &diffs, &d) != AP_OK) {
		cli_error("--check: %s", d.msg);
		st = EXIT_FAIL;
	} else if (st == EXIT_OK) {
		for (i = 0; i < diffs.n; i++)
			printf("%s: %s\n", dir, diffs.line[i]);
		if (diffs.n)
			printf("%s: %zu difference%s from its rerun\n", dir, diffs.n, diffs.n == 1 ? "" : "s");
		else
			printf("%s: byte-identical to its rerun\n", dir);
		st = diffs.n ? EXIT_UNMET : EXIT_OK;
	} else {
		cli_error("--check: the rerun of %s failed", dir);
	}
	ap_report_rm_rf(tmp);
	ap_manifest_diffs_free(&diffs);
	ap_jdoc_free(&doc);
	return cli_finish_stdout(st);
}

int cmd_report(int argc, char **argv)
{
	static struct run_args a;
	int st = parse_args(&a, argc, argv);

	if (st == -1)
		return usage();
	if (st != EXIT_OK)
		return st;
	if (a.check_dir) {
		if (a.def_arg || a.out || a.given || a.formats || a.self_contained || a.data_dir || a.baseline)
			return cli_usage_error("--check DIR reruns the report as DIR's manifest records it: it takes no "
			                       "definition, -o or model options");
		return check_report(a.check_dir, a.threads);
	}
	return run(&a);
}
