/* cmd_dispersion.c: `apogee dispersion DEF -o DIR` (Monte Carlo: every sample's inputs
 * and outputs streamed to DIR/samples.jsonl in index order, the statistics to
 * DIR/summary.json, a table on stdout) and `apogee merge DIR... -o DIR` (shards into the
 * one run they split). The summary is computed from the samples as written, by the same
 * code for a whole run, a resumed one and a merge, so all three give the same bytes. */
#include <config.h>

#include "cli.h"
#include "atomic.h"
#include "disp_export.h"
#include "dispersion.h"
#include "export.h"
#include "fig_dispersion.h"
#include "inputs.h"
#include "stats.h"

#ifdef AP_HAVE_MPI
#include <mpi.h>
#endif

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define LINE_MAX_BYTES (64 * 1024)

/* This command's own options, above the --mrN codes sweep uses. */
enum { OPT_SHARD = OPT_MR_N + 64, OPT_RESUME, OPT_PLAN };

static int usage(void)
{
	printf("Usage: apogee dispersion DEF.ini -o DIR [OPTION]...\n"
	       "Monte Carlo dispersion: fly the definition's samples, each input drawn from its\n"
	       "distribution (reproducibly: sample i's draws depend only on the seed, i and the\n"
	       "input's name), and write DIR/samples.jsonl (one line per sample, in index order),\n"
	       "DIR/summary.json (mean, sd, P1..P99 with bootstrap intervals, Wilks bounds,\n"
	       "thresholds with Wilson and Clopper-Pearson intervals), DIR/definition.json, and\n"
	       "DIR/dispersion.html with its figures and DIR/sensitivity.json. Beyond 65,536\n"
	       "samples the outputs spill to temporary files in DIR (memory stays bounded) and\n"
	       "the intervals come from the exact bootstrap distribution, not resampling. A\n"
	       "definition's 'stop = P5 apogee_m 500' ends the run at the first of 100, 200, 500,\n"
	       "1000, ... samples at which P5's 95 %% interval is narrower than 500 m. A NAME\n"
	       "ending in _scale takes deviations from 1 ('cd_scale = uniform -0.1 0.1' is Cd x\n"
	       "0.9 to 1.1); one whose every draw is a factor of 1.5 or more ('uniform 0.9 1.1':\n"
	       "x 1.9 to 2.1) is flown as written, with a warning on stderr.\n\n"
	       "  -o, --output DIR  the output folder (created if missing)\n"
	       "  --threads N       samples flown at once (default: the number of processors);\n"
	       "                    the files are the same whatever N\n"
	       "  --shard K/N       fly only the samples i with i mod N = K - 1 (K = 1..N), for\n"
	       "                    'apogee merge' to join\n"
	       "  --resume          continue an interrupted run in DIR: keep the samples already\n"
	       "                    completely written (a partial last line is dropped)\n"
	       "  --plan            print the samples the bounds need and fly nothing\n"
	       "  --quiet           no samples per second or warnings on stderr\n"
	       "The model options override the definition's [report] keys (default method: dopri5\n"
	       "at rtol 1e-9, atol 1e-6).\n\n%s",
	       cli_common_help);
	return cli_finish_stdout(EXIT_OK);
}

static int merge_usage(void)
{
	printf("Usage: apogee merge DIR... -o DIR [OPTION]...\n"
	       "Join the shards of one dispersion (apogee dispersion --shard K/N, one folder each)\n"
	       "into the folder the whole run writes, byte for byte: samples.jsonl, summary.json,\n"
	       "definition.json, and the page and sensitivity.json, for which it flies the nominal\n"
	       "flight and the tornado on the vehicle the shards' definition.json names (found in\n"
	       "the data folder by its name, or --vehicle FILE; the model options as the shards\n"
	       "were flown with them). Every shard 1/N .. N/N must be given once, each complete,\n"
	       "all of the same definition.\n\n"
	       "  -o, --output DIR  the output folder (created if missing)\n"
	       "  --quiet           nothing on stderr but errors\n\n%s",
	       cli_common_help);
	return cli_finish_stdout(EXIT_OK);
}

/* --- small helpers ------------------------------------------------------------------ */

static int make_dir(const char *dir)
{
	struct stat sb;

	if (mkdir(dir, 0777) == 0)
		return 0;
	if (errno == EEXIST && stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode))
		return 0;
	cli_error("%s: cannot make the output folder: %s", dir, errno == EEXIST ? "not a folder" : strerror(errno));
	return -1;
}

/* Read all of 'path' (at most 'max' bytes) into a NUL-terminated buffer; NULL if it cannot. */
static char *slurp(const char *path, size_t max)
{
	FILE *f = fopen(path, "rb");
	char *s = NULL, *p;
	size_t n = 0, cap = 0, got;

	if (!f)
		return NULL;
	do {
		if (n + 8192 + 1 > cap) {
			cap = 2 * cap + 8192 + 1;
			if (!(p = realloc(s, cap))) {
				free(s);
				fclose(f);
				return NULL;
			}
			s = p;
		}
		n += got = fread(s + n, 1, 8192, f);
	} while (got > 0 && n <= max);
	if (ferror(f) || n > max) {
		fclose(f);
		free(s);
		return NULL;
	}
	fclose(f);
	s[n] = '\0';
	return s;
}

static void write_text(FILE *f, const void *arg)
{
	fputs(arg, f);
}

/* --- the definition's echo (definition.json) ------------------------------------------ */

struct run {
	struct ap_disp_def def;
	struct ap_flight_opts opts;
	uint64_t hash;
	unsigned shard_k, shard_n;    /* 1/1: no shards */
	char *echo;                   /* definition.json's text */
};

/* --- samples.jsonl ------------------------------------------------------------------ */

/* Read one line of 'f' into 'buf' (without the '\n'). Returns 1 for a complete line, 0
 * at the end of the file, -1 for a last line without its '\n' (a run killed mid-write),
 * -2 for a line too long or a read error. '*len' receives the bytes consumed. */
static int read_line(FILE *f, char *buf, size_t size, size_t *len)
{
	size_t n;

	if (!fgets(buf, (int)size, f))
		return ferror(f) ? -2 : 0;
	n = strlen(buf);
	*len = n;
	if (n && buf[n - 1] == '\n') {
		buf[n - 1] = '\0';
		return 1;
	}
	return feof(f) ? -1 : -2;
}

/* The accumulator for 'cap' samples, spilling into 'dir' beyond AP_DISP_MEM_SAMPLES (or
 * beyond APOGEE_DISP_MEM_SAMPLES, a smaller limit the tests set to exercise the spill). */
static enum ap_status acc_init(struct ap_disp_acc *acc, const struct ap_disp_def *def, size_t cap, const char *dir,
                               struct ap_diag *d)
{
	const char *e = getenv("APOGEE_DISP_MEM_SAMPLES");
	unsigned long long mem = e ? strtoull(e, NULL, 10) : 0;

	if (mem >= 1 && mem < AP_DISP_MEM_SAMPLES)
		return ap_disp_acc_init_mem(acc, def, cap, (size_t)mem, dir, d);
	return ap_disp_acc_init(acc, def, cap, dir, d);
}

/* --- the results --------------------------------------------------------------------- */

static void summary_writer(FILE *f, const void *arg)
{
	ap_disp_export_summary_json(f, arg);
}

static void sensitivity_writer(FILE *f, const void *arg)
{
	ap_disp_export_sensitivity_json(f, arg);
}

/* Summarise 'acc' into 'e' and write DIR/summary.json, and for a whole run or a merge
 * the page and sensitivity.json (disp_export.h); the table on stdout unless 'table' is 0. */
static int finish_summary(const char *dir, struct ap_disp_export *e, const struct ap_disp_acc *acc, int table)
{
	struct ap_disp_stat st[AP_DISP_NOUT];
	struct ap_disp_thr_stat ts[AP_DISP_MAX_THRESHOLDS];
	static struct ap_disp_src src;
	struct ap_diag d;
	char path[4200];
	int rc, sens = 0;

	if (ap_disp_acc_summary(acc, e->def->seed, st, ts, &d) != AP_OK) {
		cli_error("%s", d.msg);
		return EXIT_FAIL;
	}
	e->acc = acc, e->st = st, e->ts = ts, e->src = NULL;
	snprintf(path, sizeof path, "%s/summary.json", dir);
	if ((rc = cli_write_file(path, summary_writer, e)) != EXIT_OK)
		return rc;
	if (e->shard_n == 1 && acc->n > 0) {
		if (ap_disp_export_page(dir, e, "apogee " PACKAGE_VERSION, &d) != AP_OK) {
			cli_error("%s", d.msg);
			return EXIT_FAIL;
		}
		if (e->def->ninputs > 0) {
			if (ap_disp_acc_src(acc, e->def, &src, &d) != AP_OK) {
				cli_error("%s", d.msg);
				return EXIT_FAIL;
			}
			e->src = &src;
			snprintf(path, sizeof path, "%s/sensitivity.json", dir);
			if ((rc = cli_write_file(path, sensitivity_writer, e)) != EXIT_OK)
				return rc;
			sens = 1;
		}
	}
	snprintf(path, sizeof path, "%s/sensitivity.json", dir);
	if (!sens && unlink(path) != 0 && errno != ENOENT) { /* an earlier run's: not this one's */
		cli_error("%s: cannot remove an earlier run's file: %s", path, strerror(errno));
		return EXIT_FAIL;
	}
	if (table)
		ap_disp_export_table(stdout, e);
	return EXIT_OK;
}

/* --- the run -------------------------------------------------------------------------- */

struct sink {
	FILE *f;
	const struct ap_disp_def *def;
	struct ap_disp_acc *acc;
};

/* The definition's stopping rule after the samples added so far: 1 to stop, 0 to go on,
 * -1 on an error (said). */
static int stop_now(const struct ap_disp_acc *acc)
{
	struct ap_diag d;
	double width;
	int stop;

	if (!acc->def->have_stop)
		return 0;
	if (ap_disp_acc_stop(acc, acc->def->seed, &stop, &width, &d) != AP_OK) {
		cli_error("%s", d.msg);
		return -1;
	}
	return stop;
}

static int sink_sample(void *user, const struct ap_disp_sample *s)
{
	struct sink *k = user;

	ap_disp_export_sample_line(k->f, k->def, s);
	if (ferror(k->f))
		return -1;
	ap_disp_acc_add(k->acc, s->out, s->failed, s->reason);
	return stop_now(k->acc);
}

/* The samples of shard K/N of 'n': i = K - 1, K - 1 + N, ... below n. */
static size_t shard_count(size_t n, unsigned k, unsigned nshards)
{
	return (size_t)k - 1 < n ? (n - ((size_t)k - 1) + nshards - 1) / nshards : 0;
}

/* --resume: read the complete lines of 'path' that hold the shard's samples in order
 * (adding them to 'acc'); '*done' receives their count and '*good' the bytes they take
 * (a partial last line after them is to be cut off). */
static int resume_scan(const char *path, const struct run *r, struct ap_disp_acc *acc, size_t *done, off_t *good)
{
	FILE *f = fopen(path, "rb");
	char *buf = malloc(LINE_MAX_BYTES), reason[64];
	double out[AP_DISP_NOUT];
	size_t len, lineno = 0, total = shard_count(r->def.samples, r->shard_k, r->shard_n);
	uint64_t idx;
	int rc, failed, st = EXIT_OK;

	*done = 0;
	*good = 0;
	if (!f || !buf) {
		free(buf);
		if (f)
			fclose(f);
		cli_error("%s: %s", path, f ? "out of memory" : strerror(errno));
		return EXIT_FAIL;
	}
	while ((rc = read_line(f, buf, LINE_MAX_BYTES, &len)) == 1) {
		uint64_t want = (uint64_t)r->shard_k - 1 + (uint64_t)*done * r->shard_n;

		lineno++;
		if (*done == total || ap_disp_export_sample_parse(buf, r->def.nout, &idx, out, &failed, reason, sizeof reason) != 0 ||
		    idx != want) {
			cli_error("%s:%zu: not sample %llu of this definition%s (remove the folder's samples to start "
			          "again)", path, lineno, (unsigned long long)want,
			          r->shard_n > 1 ? " and shard" : "");
			st = EXIT_USAGE;
			break;
		}
		ap_disp_acc_add(acc, out, failed, reason);
		*good += (off_t)len;
		(*done)++;
		if ((rc = stop_now(acc)) != 0) { /* the run had stopped here: what follows goes */
			*done = rc > 0 ? total : *done;
			st = rc > 0 ? EXIT_OK : EXIT_FAIL;
			rc = 0;
			break;
		}
	}
	if (st == EXIT_OK && rc == -2) {
		cli_error("%s:%zu: a line too long, or a read error", path, lineno + 1);
		st = EXIT_FAIL;
	}
	fclose(f);
	free(buf);
	return st;
}

/* --resume: the samples already written (DIR/samples.jsonl.part, else a samples.jsonl
 * being resumed), checked, moved to 'part' and cut after the last complete line. */
static int resume_prepare(const char *part, const char *final, const struct run *r, struct ap_disp_acc *acc,
                          size_t *done)
{
	const char *src = access(part, F_OK) == 0 ? part : access(final, F_OK) == 0 ? final : NULL;
	off_t good;
	int st;

	*done = 0;
	if (!src)
		return EXIT_OK;
	if ((st = resume_scan(src, r, acc, done, &good)) != EXIT_OK)
		return st;
	if (src == final && rename(final, part) != 0) {
		cli_error("%s: %s", final, strerror(errno));
		return EXIT_FAIL;
	}
	if (truncate(part, good) != 0) {
		cli_error("%s: cannot cut the partial last line: %s", part, strerror(errno));
		return EXIT_FAIL;
	}
	return EXIT_OK;
}

static int parse_shard(const char *arg, unsigned *k, unsigned *n)
{
	char *end;
	unsigned long a, b;

	errno = 0;
	a = strtoul(arg, &end, 10);
	if (end != arg && *end == '/') {
		const char *q = end + 1;

		b = strtoul(q, &end, 10);
		if (!errno && end != q && !*end && a >= 1 && b >= 1 && a <= b && b <= 1000000) {
			*k = (unsigned)a, *n = (unsigned)b;
			return 0;
		}
	}
	cli_usage_error("--shard: '%s' is not K/N with 1 <= K <= N <= 1000000", arg);
	return -1;
}

/* The vehicle to load: the command line's as given; the definition's relative to its folder. */
static void vehicle_path(char *out, size_t size, const struct cli_common *c, const struct ap_disp_def *def)
{
	const char *slash = strrchr(def->path, '/');
	size_t len = strlen(def->vehicle);

	if (c->vehicle || !def->vehicle[0]) {
		snprintf(out, size, "%s", c->vehicle ? c->vehicle : "pegasus-xl");
		return;
	}
	snprintf(out, size, "%s", def->vehicle);
	if (!slash || def->vehicle[0] == '/')
		return;
	if (strchr(def->vehicle, '/') || (len > 4 && strcmp(def->vehicle + len - 4, ".ini") == 0)) {
		snprintf(out, size, "%.*s/%s", (int)(slash - def->path), def->path, def->vehicle);
		if (!strchr(def->vehicle, '/') && access(out, F_OK) != 0)
			snprintf(out, size, "%s", def->vehicle);
	}
}

static void print_plan(const struct run *r)
{
	const struct ap_disp_def *d = &r->def;
	size_t i;

	printf("Samples the bounds need (95 %% confidence):\n");
	printf(" one-sided Wilks bound on P5 or P95 (the sample's extreme):  %zu\n", ap_wilks_n(0.05, 0.95, 1));
	printf(" one-sided Wilks bound on P1 or P99 (the sample's extreme):  %zu\n", ap_wilks_n(0.01, 0.95, 1));
	for (i = 0; i < d->nthresholds; i++) {
		char test[160];

		ap_disp_export_threshold_text(test, sizeof test, &d->threshold[i]);
		printf(" threshold %s (%s), its probability to +-1 %%: %zu, to +-0.5 %%: %zu (worst case p = 0.5)\n",
		       d->threshold[i].name, test, ap_plan_proportion(0.5, 0.01, 0.95), ap_plan_proportion(0.5, 0.005, 0.95));
	}
	printf("The definition asks for %zu samples.\n", d->samples);
}

struct disp_args {
	const char *file, *out;
	unsigned threads;
	int resume, plan, quiet;
	int dt_given, rtol_given, atol_given;
	int no_table;                 /* an MPI rank's shard: no table on stdout */
};

/* The definition, the model (the command line over the [report] keys), bound. */
static int setup(struct run *r, struct cli_model *m, struct cli_common *c, const struct disp_args *a)
{
	struct ap_diag d;
	char vehicle[8400];
	int st;

	if (ap_disp_def_load(&r->def, a->file, &d) != AP_OK) {
		cli_error("%s", d.msg);
		return EXIT_USAGE;
	}
	if (!a->quiet && r->shard_k <= 1) /* once, not once per MPI rank */
		cli_warn_dispersion(&r->def);
	vehicle_path(vehicle, sizeof vehicle, c, &r->def);
	c->vehicle = vehicle;
	if (isnan(c->payload))
		c->payload = r->def.payload;
	st = cli_model_load(m, c);
	c->vehicle = NULL;
	if (st != EXIT_OK)
		return st;
	r->opts = c->opts;
	if (!c->method_given)
		r->opts.method = r->def.opts.method;
	if (!a->dt_given)
		r->opts.dt = r->def.opts.dt;
	if (!a->rtol_given)
		r->opts.rtol = r->def.opts.rtol;
	if (!a->atol_given)
		r->opts.atol = r->def.opts.atol;
	r->opts.cancel = &cli_cancel;
	r->opts.wind = m->wind.n ? &m->wind : NULL;
	if (ap_flight_opts_check(&r->opts, &d) != AP_OK) {
		cli_error("%s: %s", a->file, d.msg);
		cli_model_free(m);
		return EXIT_USAGE;
	}
	if (ap_disp_bind(&r->def, &m->vehicle, &r->opts, &d) != AP_OK) {
		cli_error("%s", d.msg);
		cli_model_free(m);
		return EXIT_USAGE;
	}
	r->hash = ap_disp_def_hash(&r->def, &m->vehicle, &r->opts);
	return EXIT_OK;
}

/* definition.json's text for 'r' into r->echo; with --resume, it must match the folder's. */
static int write_echo(struct run *r, const struct ap_vehicle *v, const struct disp_args *a)
{
	char path[4200], *old;
	size_t size = 0;
	FILE *mem = open_memstream(&r->echo, &size);

	if (!mem) {
		cli_error("out of memory");
		return EXIT_FAIL;
	}
	ap_disp_export_definition_json(mem, &r->def, v, &r->opts, r->hash);
	if (fclose(mem) != 0) {
		cli_error("out of memory");
		return EXIT_FAIL;
	}
	snprintf(path, sizeof path, "%s/definition.json", a->out);
	if (a->resume && (old = slurp(path, 1 << 20)) != NULL) {
		int same = strcmp(old, r->echo) == 0;

		free(old);
		if (!same) {
			cli_error("%s: the folder holds a run of another definition (or model options); --resume needs the "
			          "same ones", path);
			return EXIT_USAGE;
		}
	}
	return cli_write_file(path, write_text, r->echo);
}

static int fly_samples(struct run *r, const struct cli_model *m, const struct disp_args *a, struct ap_disp_acc *acc)
{
	char part[4200], final[4200];
	size_t total = shard_count(r->def.samples, r->shard_k, r->shard_n), done = 0, done0;
	struct sink k = { NULL, &r->def, acc };
	struct ap_diag d;
	enum ap_status fs;
	double t0;
	int st;

	snprintf(part, sizeof part, "%s/samples.jsonl.part", a->out);
	snprintf(final, sizeof final, "%s/samples.jsonl", a->out);
	if (a->resume && (st = resume_prepare(part, final, r, acc, &done)) != EXIT_OK)
		return st;
	if (!(k.f = fopen(part, done ? "ab" : "wb"))) {
		cli_error("%s: %s", part, strerror(errno));
		return EXIT_FAIL;
	}
	t0 = cli_now();
	cli_signals_poll(1);
	done0 = acc->n;
	fs = ap_disp_run(&r->def, &m->vehicle, &m->atm, &m->aero, &r->opts,
	                 (uint64_t)r->shard_k - 1 + (uint64_t)done * r->shard_n, r->shard_n, total - done, a->threads,
	                 sink_sample, &k, NULL, NULL, &d);
	st = fclose(k.f) != 0 || fs == AP_EIO;
	cli_signals_poll(0); /* a signal: the complete lines stay for --resume; end by it */
	if (fs != AP_OK || st) {
		cli_error("%s: %s", part, fs == AP_OK || fs == AP_EIO ? strerror(errno ? errno : EIO) : d.msg);
		return EXIT_FAIL;
	}
	if (rename(part, final) != 0) {
		cli_error("%s: %s", final, strerror(errno));
		return EXIT_FAIL;
	}
	if (!a->quiet) {
		double secs = cli_now() - t0;

		fprintf(stderr, "apogee: %zu samples in %.2f s on %u thread%s: %.1f samples/s\n", acc->n - done0, secs,
		        a->threads, a->threads == 1 ? "" : "s", secs > 0 ? (double)(acc->n - done0) / secs : 0.0);
	}
	return EXIT_OK;
}

/* The nominal flight's outputs into 'nominal', and the tornado: the apogee's change (km)
 * with each input alone at its distribution's mean -1 and +1 standard deviation (two
 * flights an input; its trade factor scaled by its dispersion). Returns the items. */
static size_t tornado(const struct run *r, const struct cli_model *m, struct ap_tornado_item *tor, double *nominal)
{
	struct ap_disp_sample s;
	struct ap_disp_def nom = r->def;
	size_t k, j, n = 0;

	for (k = 0; k < AP_DISP_NOUT; k++)
		nominal[k] = NAN;
	nom.ninputs = 0; /* no inputs: sample 0 is the nominal flight */
	if (ap_disp_fly(&nom, &m->vehicle, &m->atm, &m->aero, &r->opts, 0, &s) != AP_OK || s.failed)
		return 0;
	for (k = 0; k < r->def.nout; k++)
		nominal[k] = s.out[k];
	for (k = 0; k < r->def.ninputs; k++) {
		const struct ap_disp_input *in = &r->def.input[k];
		double mean = ap_dist_mean(&in->dist), sd = ap_dist_sd(&in->dist), ap[2];

		for (j = 0; j < 2; j++) {
			struct ap_vehicle v = m->vehicle;
			struct ap_flight_opts o = r->opts;
			struct ap_flight_result res;
			struct ap_diag d;
			double x = in->nominal + mean + (j ? sd : -sd);

			ap[j] = NAN;
			if (ap_input_apply(&in->in, x, &v, &o, &d) == AP_OK &&
			    ap_flight_run(&v, &m->atm, &m->aero, &o, &res, NULL, &d) == AP_OK)
				ap[j] = res.apogee;
		}
		if (isfinite(ap[0]) && isfinite(ap[1]))
			tor[n++] = (struct ap_tornado_item){ in->name, (ap[0] - s.out[0]) / 1e3, (ap[1] - s.out[0]) / 1e3 };
	}
	return n;
}

static int run_dispersion(const struct disp_args *a, struct cli_common *c, unsigned shard_k, unsigned shard_n)
{
	static struct run r; /* large: the definition holds 64 inputs */
	struct cli_model m;
	struct ap_disp_acc acc;
	struct ap_disp_export in;
	struct ap_diag d;
	int st;

	memset(&r, 0, sizeof r);
	r.shard_k = shard_k, r.shard_n = shard_n;
	if ((st = setup(&r, &m, c, a)) != EXIT_OK)
		return st;
	if (r.def.have_stop && shard_n > 1) {
		cli_model_free(&m);
		return cli_usage_error("%s:%d: stop: a stopping rule needs the whole run in one process (not --shard K/N, "
		                       "not mpirun)", r.def.path, r.def.stop_line);
	}
	if (a->plan) {
		print_plan(&r);
		cli_model_free(&m);
		return cli_finish_stdout(EXIT_OK);
	}
	if (make_dir(a->out) != 0) {
		cli_model_free(&m);
		return EXIT_FAIL;
	}
	if ((st = write_echo(&r, &m.vehicle, a)) != EXIT_OK)
		goto out;
	if (acc_init(&acc, &r.def, shard_count(r.def.samples, shard_k, shard_n), a->out, &d) != AP_OK) {
		cli_error("%s", d.msg);
		st = EXIT_FAIL;
		goto out;
	}
	if ((st = fly_samples(&r, &m, a, &acc)) == EXIT_OK) {
		static struct ap_tornado_item tor[AP_DISP_MAX_INPUTS];
		double nominal[AP_DISP_NOUT];
		size_t nt = shard_n == 1 ? tornado(&r, &m, tor, nominal) : 0;

		in = (struct ap_disp_export){ &r.def, r.echo, shard_k, shard_n, NULL, NULL, NULL, NULL,
		                              shard_n == 1 ? nominal : NULL, nt ? tor : NULL, nt };
		st = finish_summary(a->out, &in, &acc, !a->no_table);
	}
	ap_disp_acc_free(&acc);
	if (st == EXIT_OK && !a->no_table)
		st = cli_finish_stdout(EXIT_OK);
out:
	free(r.echo);
	cli_model_free(&m);
	return st;
}

#ifdef AP_HAVE_MPI
static int run_merge(const char **dirs, size_t n, const char *out, int quiet, const double *nominal,
                     const struct ap_tornado_item *tor, size_t ntor, const struct ap_disp_def *page_def);

/* Under mpirun with more than one rank (Open MPI says so in OMPI_COMM_WORLD_SIZE, other
 * launchers in PMI_SIZE): the size, else 1. */
static int mpi_size_env(void)
{
	const char *e = getenv("OMPI_COMM_WORLD_SIZE");

	if (!e)
		e = getenv("PMI_SIZE");
	return e ? atoi(e) : 1;
}

/* The dispersion over MPI ranks: rank K of N flies shard K+1/N into DIR/.rank-K+1-of-N
 * (the samples K, K + N, ...), and when every rank has finished, rank 0 merges them into
 * DIR with the nominal flight and the tornado as a single process would (the same
 * samples.jsonl, summary.json and page, byte for byte) and removes the rank folders. */
static int run_mpi(const struct disp_args *a, struct cli_common *c)
{
	static struct run r;
	struct disp_args ra = *a;
	char dir[4200];
	int rank, size, st, worst, k;

	MPI_Init(NULL, NULL);
	MPI_Comm_rank(MPI_COMM_WORLD, &rank);
	MPI_Comm_size(MPI_COMM_WORLD, &size);
	st = rank == 0 && make_dir(a->out) != 0 ? EXIT_FAIL : EXIT_OK;
	MPI_Allreduce(&st, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
	if (worst == EXIT_OK) {
		snprintf(dir, sizeof dir, "%s/.rank-%d-of-%d", a->out, rank + 1, size);
		ra.out = dir, ra.quiet = 1, ra.no_table = 1;
		st = run_dispersion(&ra, c, (unsigned)rank + 1, (unsigned)size);
		MPI_Allreduce(&st, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
	}
	if (rank == 0 && worst == EXIT_OK) {
		static struct ap_tornado_item tor[AP_DISP_MAX_INPUTS];
		double nominal[AP_DISP_NOUT];
		const char **dirs = calloc((size_t)size, sizeof *dirs);
		char (*names)[4200] = calloc((size_t)size, sizeof *names);
		struct cli_model m;
		size_t nt = 0;

		memset(&r, 0, sizeof r);
		r.shard_k = r.shard_n = 1;
		if (!dirs || !names) {
			cli_error("out of memory");
			worst = EXIT_FAIL;
		} else if ((worst = setup(&r, &m, c, a)) == EXIT_OK) {
			nt = tornado(&r, &m, tor, nominal);
			for (k = 0; k < size; k++) {
				snprintf(names[k], sizeof names[k], "%s/.rank-%d-of-%d", a->out, k + 1, size);
				dirs[k] = names[k];
			}
			worst = run_merge(dirs, (size_t)size, a->out, 0 /* the table, as one process prints it */, nominal,
			                  nt ? tor : NULL, nt, &r.def);
			for (k = 0; worst == EXIT_OK && k < size; k++) {
				static const char *const files[] = { "samples.jsonl", "summary.json", "definition.json" };
				char f[4300];
				size_t i;

				for (i = 0; i < sizeof files / sizeof files[0]; i++) {
					snprintf(f, sizeof f, "%s/%s", names[k], files[i]);
					unlink(f);
				}
				rmdir(names[k]);
			}
			free(r.echo);
			cli_model_free(&m);
		}
		free(dirs), free(names);
	}
	MPI_Bcast(&worst, 1, MPI_INT, 0, MPI_COMM_WORLD);
	MPI_Finalize();
	return worst;
}
#endif

int cmd_dispersion(int argc, char **argv)
{
	static const struct option longopts[] = {
		CLI_COMMON_LONGOPTS,
		{ "output", required_argument, NULL, 'o' },
		{ "threads", required_argument, NULL, OPT_THREADS },
		{ "shard", required_argument, NULL, OPT_SHARD },
		{ "resume", no_argument, NULL, OPT_RESUME },
		{ "plan", no_argument, NULL, OPT_PLAN },
		{ "quiet", no_argument, NULL, OPT_QUIET },
		{ NULL, 0, NULL, 0 }
	};
	struct disp_args a = { NULL, NULL, 0, 0, 0, 0, 0, 0, 0, 0 };
	struct cli_common c;
	unsigned shard_k = 1, shard_n = 1;
	int opt;

	a.threads = cli_default_threads();
	cli_common_init(&c);
	while ((opt = cli_getopt(argc, argv, "o:", longopts)) != -1) {
		if (opt == OPT_HELP)
			return usage();
		if (opt == '?')
			return EXIT_USAGE;
		if (opt == 'o') {
			a.out = optarg;
		} else if (opt == OPT_THREADS) {
			if (cli_threads(optarg, &a.threads) != 0)
				return EXIT_USAGE;
		} else if (opt == OPT_SHARD) {
			if (parse_shard(optarg, &shard_k, &shard_n) != 0)
				return EXIT_USAGE;
		} else if (opt == OPT_RESUME) {
			a.resume = 1;
		} else if (opt == OPT_PLAN) {
			a.plan = 1;
		} else if (opt == OPT_QUIET) {
			a.quiet = 1;
		} else {
			a.dt_given |= opt == OPT_DT;
			a.rtol_given |= opt == OPT_RTOL;
			a.atol_given |= opt == OPT_ATOL;
			if (cli_common_option(&c, opt, optarg) != 1)
				return EXIT_USAGE;
		}
	}
	if (optind >= argc)
		return cli_usage_error("dispersion: no definition file (apogee dispersion DEF.ini -o DIR)");
	if (optind + 1 < argc)
		return cli_usage_error("dispersion: unexpected argument '%s'", argv[optind + 1]);
	a.file = argv[optind];
	if (!a.out && !a.plan)
		return cli_usage_error("dispersion: no output folder (-o DIR)");
#ifdef AP_HAVE_MPI
	if (mpi_size_env() > 1 && !a.plan) {
		if (shard_n > 1 || a.resume)
			return cli_usage_error("dispersion: under mpirun the ranks are the shards: no --shard or --resume");
		return run_mpi(&a, &c);
	}
#endif
	return run_dispersion(&a, &c, shard_k, shard_n);
}

/* --- merge ------------------------------------------------------------------------- */

struct shard {
	const char *dir;
	char *echo;
	unsigned k, n;
	FILE *f;
	size_t lineno;
};

/* A shard's folder: its definition.json and summary.json (its shard K/N, that it is
 * complete), and its samples.jsonl opened. */
static int shard_open(struct shard *s, struct ap_disp_def *def, uint64_t *hash)
{
	char path[4200], *sum, *p;

	snprintf(path, sizeof path, "%s/definition.json", s->dir);
	if (!(s->echo = slurp(path, 1 << 20))) {
		cli_error("%s: %s (not a folder written by apogee dispersion?)", path, strerror(errno ? errno : EIO));
		return EXIT_USAGE;
	}
	if (ap_disp_export_definition_read(s->echo, def, hash) != 0) {
		cli_error("%s: not a definition.json written by apogee dispersion", path);
		return EXIT_USAGE;
	}
	snprintf(path, sizeof path, "%s/summary.json", s->dir);
	if (!(sum = slurp(path, 64 << 20))) {
		cli_error("%s: %s (an unfinished shard? finish it with --resume)", path, strerror(errno ? errno : EIO));
		return EXIT_USAGE;
	}
	s->k = s->n = 1;
	if ((p = strstr(sum, "\n  \"shard\": \"")) != NULL && sscanf(p + 13, "%u/%u", &s->k, &s->n) != 2) {
		free(sum);
		cli_error("%s: a bad \"shard\"", path);
		return EXIT_USAGE;
	}
	free(sum);
	snprintf(path, sizeof path, "%s/samples.jsonl", s->dir);
	if (!(s->f = fopen(path, "rb"))) {
		cli_error("%s: %s", path, strerror(errno));
		return EXIT_USAGE;
	}
	return EXIT_OK;
}

/* Check the shards belong together: one definition, 1/N .. N/N each once. Sorts them by K. */
static int shards_check(struct shard *s, size_t n, const uint64_t *hash)
{
	size_t i, j;

	for (i = 1; i < n; i++)
		if (hash[i] != hash[0] || strcmp(s[i].echo, s[0].echo) != 0) {
			cli_error("%s and %s are runs of different definitions (definition_hash %016llx and %016llx)", s[0].dir,
			          s[i].dir, (unsigned long long)hash[0], (unsigned long long)hash[i]);
			return EXIT_USAGE;
		}
	for (i = 0; i < n; i++) {
		if (s[i].n != s[0].n) {
			cli_error("%s is shard %u/%u but %s is shard %u/%u: shards of one split have the same N", s[i].dir,
			          s[i].k, s[i].n, s[0].dir, s[0].k, s[0].n);
			return EXIT_USAGE;
		}
		for (j = 0; j < i; j++)
			if (s[j].k == s[i].k) {
				cli_error("shard %u/%u given twice: %s and %s", s[i].k, s[i].n, s[j].dir, s[i].dir);
				return EXIT_USAGE;
			}
	}
	if (n != s[0].n) {
		unsigned k;

		for (k = 1; k <= s[0].n; k++) {
			for (i = 0; i < n && s[i].k != k; i++)
				;
			if (i == n)
				break;
		}
		cli_error("shard %u/%u is missing (%zu of %u shards given)", k, s[0].n, n, s[0].n);
		return EXIT_USAGE;
	}
	for (i = 1; i < n; i++) /* insertion sort by K */
		for (j = i; j > 0 && s[j - 1].k > s[j].k; j--) {
			struct shard t = s[j];

			s[j] = s[j - 1], s[j - 1] = t;
		}
	return EXIT_OK;
}

/* Interleave the shards' lines into 'out' in index order, adding each to 'acc'. */
static int merge_lines(struct shard *s, size_t n, const struct ap_disp_def *def, FILE *out, struct ap_disp_acc *acc)
{
	char *buf = malloc(LINE_MAX_BYTES), reason[64];
	double val[AP_DISP_NOUT];
	uint64_t i, idx;
	size_t len;
	int failed, st = EXIT_OK;

	if (!buf) {
		cli_error("out of memory");
		return EXIT_FAIL;
	}
	for (i = 0; i < def->samples && st == EXIT_OK; i++) {
		struct shard *h = &s[i % n];
		int rc = read_line(h->f, buf, LINE_MAX_BYTES, &len);

		h->lineno++;
		if (rc != 1 || ap_disp_export_sample_parse(buf, def->nout, &idx, val, &failed, reason, sizeof reason) != 0 || idx != i) {
			cli_error("%s/samples.jsonl:%zu: %s sample %llu", h->dir, h->lineno, rc == 1 ? "not" : "missing",
			          (unsigned long long)i);
			st = EXIT_USAGE;
			break;
		}
		ap_disp_acc_add(acc, val, failed, reason);
		fputs(buf, out);
		fputc('\n', out);
	}
	for (i = 0; st == EXIT_OK && i < n; i++)
		if (read_line(s[i].f, buf, LINE_MAX_BYTES, &len) != 0) {
			cli_error("%s/samples.jsonl:%zu: more samples than its definition's", s[i].dir, s[i].lineno + 1);
			st = EXIT_USAGE;
		}
	free(buf);
	return st;
}

static int run_merge(const char **dirs, size_t n, const char *out, int quiet, const double *nominal,
                     const struct ap_tornado_item *tor, size_t ntor, const struct ap_disp_def *page_def)
{
	struct shard *s = calloc(n, sizeof *s);
	uint64_t *hash = calloc(n, sizeof *hash);
	static struct ap_disp_def def;
	struct ap_atomic_file af;
	struct ap_disp_acc acc;
	struct ap_disp_export in;
	struct ap_diag d;
	char path[4200];
	size_t i;
	int st = EXIT_OK, have_acc = 0;

	if (!s || !hash) {
		cli_error("out of memory");
		st = EXIT_FAIL;
		goto out;
	}
	for (i = 0; i < n && st == EXIT_OK; i++) {
		s[i].dir = dirs[i];
		st = shard_open(&s[i], &def, &hash[i]);
	}
	if (st != EXIT_OK || (st = shards_check(s, n, hash)) != EXIT_OK || make_dir(out) != 0) {
		st = st ? st : EXIT_FAIL;
		goto out;
	}
	if (acc_init(&acc, page_def ? page_def : &def, def.samples, out, &d) != AP_OK) {
		cli_error("%s", d.msg);
		st = EXIT_FAIL;
		goto out;
	}
	have_acc = 1;
	snprintf(path, sizeof path, "%s/samples.jsonl", out);
	if (ap_atomic_open(&af, path, &d) != AP_OK) {
		cli_error("%s", d.msg);
		st = EXIT_FAIL;
		goto out;
	}
	if ((st = merge_lines(s, n, &def, af.f, &acc)) != EXIT_OK) {
		ap_atomic_abort(&af);
		goto out;
	}
	if (ap_atomic_commit(&af, &d) != AP_OK) {
		cli_error("%s", d.msg);
		st = EXIT_FAIL;
		goto out;
	}
	snprintf(path, sizeof path, "%s/definition.json", out);
	if ((st = cli_write_file(path, write_text, s[0].echo)) != EXIT_OK)
		goto out;
	in = (struct ap_disp_export){ page_def ? page_def : &def, s[0].echo, 1, 1, NULL, NULL, NULL, NULL, nominal, tor,
		                      ntor };
	if ((st = finish_summary(out, &in, &acc, !quiet)) == EXIT_OK)
		st = cli_finish_stdout(EXIT_OK);
out:
	if (have_acc)
		ap_disp_acc_free(&acc);
	for (i = 0; s && i < n; i++) {
		free(s[i].echo);
		if (s[i].f)
			fclose(s[i].f);
	}
	free(s);
	free(hash);
	return st;
}

/* The vehicle file in the data folder whose vehicle is named 'name', into 'out'; -1 if none. */
static int find_vehicle(const struct cli_common *c, const char *name, char *out, size_t size)
{
	char dir[4200], vehicles[4300], motors[4300], file[4600];
	struct dirent *e;
	DIR *dp;
	int found = -1;

	if (cli_data_dir(dir, sizeof dir, c) != 0)
		return -1;
	snprintf(vehicles, sizeof vehicles, "%s/vehicles", dir);
	snprintf(motors, sizeof motors, "%s/motors", dir);
	if (!(dp = opendir(vehicles)))
		return -1;
	while (found != 0 && (e = readdir(dp)) != NULL) {
		static struct ap_vehicle v;
		struct ap_diag d;
		size_t len = strlen(e->d_name);

		if (len < 5 || strcmp(e->d_name + len - 4, ".ini") != 0)
			continue;
		snprintf(file, sizeof file, "%s/%s", vehicles, e->d_name);
		if (ap_vehicle_load(&v, file, motors, &d) != AP_OK)
			continue;
		if (strcmp(v.name, name) == 0 && strlen(file) < size) {
			snprintf(out, size, "%s", file);
			found = 0;
		}
		ap_vehicle_free(&v);
	}
	closedir(dp);
	return found;
}

/* merge: the model the shards were flown with, for the page's inputs, the nominal flight
 * and the tornado: the definition their definition.json (in 'dir') describes, loaded as
 * `apogee dispersion` loads one, on the vehicle it names (found among the data folder's
 * vehicles by its name, unless --vehicle gives the file) with the command line's model
 * options. 0 when it is the shards' own (the definition hashes agree); else -1, having
 * said why (the merge then goes on without them). */
static int merge_model(const char *dir, struct cli_common *c, struct run *r, struct cli_model *m, int quiet)
{
	static struct ap_disp_def echo_def;
	char path[4200], tmp[4200], vname[256] = "", vfile[4200];
	const char *tdir = getenv("TMPDIR") && *getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", *why = NULL;
	struct disp_args a = { NULL, NULL, 1, 0, 0, 1, 0, 0, 0, 1 };
	uint64_t hash = 0;
	char *echo;
	FILE *f = NULL;
	int fd, st = -1;

	snprintf(path, sizeof path, "%s/definition.json", dir);
	if (!(echo = slurp(path, 1 << 20)) || ap_disp_export_definition_read(echo, &echo_def, &hash) != 0) {
		free(echo);
		return -1; /* the merge says what is wrong with it */
	}
	snprintf(tmp, sizeof tmp, "%s/apogee-merge-XXXXXX", tdir);
	if ((fd = mkstemp(tmp)) < 0 || !(f = fdopen(fd, "w"))) {
		why = "no temporary file";
		if (fd >= 0)
			close(fd), unlink(tmp);
		goto out;
	}
	st = ap_disp_export_definition_ini(f, echo, vname, sizeof vname);
	if (fclose(f) != 0 || st != 0) {
		why = "its definition.json could not be read back";
		st = -1;
		goto unlink_out;
	}
	st = -1;
	if (!c->vehicle) {
		if (find_vehicle(c, vname, vfile, sizeof vfile) != 0) {
			why = "no vehicle of that name in the data folder (give --vehicle FILE)";
			goto unlink_out;
		}
		c->vehicle = vfile;
	}
	a.file = tmp;
	r->shard_k = r->shard_n = 1;
	if (setup(r, m, c, &a) != EXIT_OK) {
		why = "its model did not load";
		goto unlink_out;
	}
	if (r->hash != hash) {
		cli_model_free(m);
		why = "the model found is not the one the shards were flown with (give merge the same model options)";
		goto unlink_out;
	}
	st = 0;
unlink_out:
	unlink(tmp);
out:
	if (st != 0 && !quiet)
		fprintf(stderr, "apogee: note: %s (vehicle '%s'): %s; the merged page goes without the inputs' figures, "
		        "the nominal flight and the tornado, and without sensitivity.json\n", path, vname[0] ? vname : "?",
		        why);
	c->vehicle = NULL;
	free(echo);
	return st;
}

int cmd_merge(int argc, char **argv)
{
	static const struct option longopts[] = {
		CLI_COMMON_LONGOPTS,
		{ "output", required_argument, NULL, 'o' },
		{ "quiet", no_argument, NULL, OPT_QUIET },
		{ NULL, 0, NULL, 0 }
	};
	static struct run r; /* large: the definition holds 64 inputs */
	static struct ap_tornado_item tor[AP_DISP_MAX_INPUTS];
	double nominal[AP_DISP_NOUT];
	struct cli_common c;
	struct cli_model m;
	const char *out = NULL;
	int opt, quiet = 0, st;
	size_t nt;

	cli_common_init(&c);

	while ((opt = cli_getopt(argc, argv, "o:", longopts)) != -1) {
		if (opt == OPT_HELP)
			return merge_usage();
		if (opt == '?')
			return EXIT_USAGE;
		if (opt == 'o')
			out = optarg;
		else if (opt == OPT_QUIET)
			quiet = 1;
		else if (cli_common_option(&c, opt, optarg) != 1)
			return EXIT_USAGE;
	}
	if (optind >= argc)
		return cli_usage_error("merge: no shard folders (apogee merge DIR... -o DIR)");
	if (!out)
		return cli_usage_error("merge: no output folder (-o DIR)");
	memset(&r, 0, sizeof r);
	if (merge_model(argv[optind], &c, &r, &m, quiet) != 0)
		return run_merge((const char **)argv + optind, (size_t)(argc - optind), out, quiet, NULL, NULL, 0, NULL);
	nt = tornado(&r, &m, tor, nominal);
	st = run_merge((const char **)argv + optind, (size_t)(argc - optind), out, quiet, nominal, nt ? tor : NULL, nt,
	               &r.def);
	cli_model_free(&m);
	return st;
}
