/* report.c: writing a campaign's whole report (see report.h): the figures, report.pdf
 * (report_pdf.c), the data files and index.html (report_html.c) into a temporary folder
 * beside the target, then one rename (an atomic exchange where the file system allows)
 * puts the new report where the old one was. */
#include <config.h>

#include "report.h"
#include "atomic.h"
#include "export.h"
#include "figures.h"
#include "manifest.h"
#include "report_html.h"
#include "report_io.h"
#include "report_disp.h"
#include "report_pdf.h"
#include "report_req.h"
#include "report_sections.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* The most threads the writer starts (the report has a few dozen files). */
#define AP_REPORT_MAX_THREADS 64

static int cancelled(const struct ap_report_opts *o)
{
	return o->cancel && *o->cancel;
}

/* --- data files ------------------------------------------------------------------------ */

static void put_trace(FILE *f, const void *arg) { ap_export_trace_csv(f, arg); }

static void put_sweep(FILE *f, const void *arg)
{
	const struct ap_sweep *s = arg;

	ap_export_sweep_csv(f, s, s->best_vehicle.nstages);
}

static void put_converge(FILE *f, const void *arg)
{
	const struct ap_campaign *c = arg;

	ap_export_converge_csv(f, c->conv, c->nconv);
}

/* The atmosphere the flights flew, as `apogee atmosphere` prints it (ap_atmos_point, the
 * atmosphere figure's code): from the ground to the top of its table (or of the standard,
 * 1000 km), or to the apogee when that is higher, every kilometre (at most 2001 rows).
 * Returns the malloc'd points and their count in '*n', or NULL. */
static struct ap_atmos_point *atmosphere_points(const struct ap_campaign *c, size_t *n)
{
	const struct ap_atmos *a = c->atm;
	double top = a->kind == AP_ATMOS_US1976 ? 1000.0e3 : a->t.x[a->t.n - 1], step;
	struct ap_atmos_point *p;
	size_t i, hint = 0;

	if (isfinite(c->flight.apogee) && c->flight.apogee > top)
		top = c->flight.apogee;
	step = fmax(1000.0, ceil(top / 2000.0 / 1000.0) * 1000.0);
	*n = (size_t)ceil(top / step) + 1;
	if (!(p = malloc(*n * sizeof *p)))
		return NULL;
	for (i = 0; i < *n; i++)
		ap_atmos_point(a, step * (double)i, &hint, &p[i]);
	return p;
}

struct points {
	const struct ap_atmos_point *p;
	size_t n;
};

static void put_atmosphere(FILE *f, const void *arg)
{
	const struct points *pts = arg;

	ap_export_atmosphere_csv(f, pts->p, pts->n);
}

static void json_sweep_range(struct ap_json *j, const struct ap_sweep *s)
{
	ap_json_uint(j, "flights", s->n);
	ap_json_number(j, "apogee_min_m", s->point[s->worst].apogee);
	ap_json_number(j, "mr_overall_at_min", s->point[s->worst].mr_overall);
	ap_json_number(j, "apogee_max_m", s->point[s->best].apogee);
	ap_json_number(j, "mr_overall_at_max", s->point[s->best].mr_overall);
}

void ap_report_summary_json(FILE *f, const struct ap_campaign *c, const struct ap_campaign_def *def,
                            const struct ap_req_eval *req, const struct ap_report_opts *o)
{
	struct ap_json j;
	size_t i;

	ap_json_init(&j, f);
	ap_json_object(&j, NULL);
	ap_export_flight_members(&j, &c->vehicle, &c->opts, &c->flight);
	ap_export_validity(&j, &c->validity);
	ap_export_errbar(&j, &c->errbar);
	if (c->grid.n) {
		ap_json_object(&j, "grid");
		json_sweep_range(&j, &c->grid);
		ap_json_end(&j, '}');
	}
	ap_json_array(&j, "stage_sweeps");
	for (i = 0; i < c->vehicle.nstages && c->stage[i].n; i++) {
		ap_json_object(&j, NULL);
		ap_json_uint(&j, "stage", i + 1);
		json_sweep_range(&j, &c->stage[i]);
		ap_json_end(&j, '}');
	}
	ap_json_end(&j, ']');
	if (c->verified) {
		ap_json_object(&j, "verification");
		ap_json_string(&j, "method", "dopri5");
		ap_json_number(&j, "rtol", c->verify_opts.rtol);
		ap_json_number(&j, "atol", c->verify_opts.atol);
		ap_json_number(&j, "converged_apogee_m", c->converged.apogee);
		ap_json_number(&j, "converged_t_apogee_s", c->converged.t_apogee);
		ap_json_uint(&j, "converged_rhs_evals", c->converged.rhs_evals);
		ap_json_number(&j, "apogee_minus_converged_m", c->flight.apogee - c->converged.apogee);
		ap_json_number(&j, "table_linear_apogee_m", c->atm_linear.apogee);
		ap_json_number(&j, "table_log_apogee_m", c->atm_log.apogee);
		ap_json_number(&j, "us1976_apogee_m", c->atm_us1976.apogee);
		ap_json_end(&j, '}');
	}
	ap_export_converge_points(&j, "convergence", c->conv, c->nconv);
	if (c->nconv) { /* the converged value the convergence errors are measured against */
		ap_json_object(&j, "convergence_reference");
		ap_json_string(&j, "method", "dopri5");
		ap_json_number(&j, "rtol", c->conv_ref_opts.rtol);
		ap_json_number(&j, "atol", c->conv_ref_opts.atol);
		ap_json_number(&j, "apogee_m", c->conv_ref.apogee);
		ap_json_number(&j, "t_apogee_s", c->conv_ref.t_apogee);
		ap_json_uint(&j, "rhs_evals", c->conv_ref.rhs_evals);
		ap_json_end(&j, '}');
	}
	if (req && def && def->requirements.n)
		ap_report_req_json(&j, def, req);
	if (o && o->manifest)
		ap_manifest_json(&j, o->manifest, c, o);
	ap_json_end(&j, '}');
}

struct summary_arg {
	const struct ap_campaign *c;
	const struct ap_report_opts *o;
};

static void put_summary(FILE *f, const void *arg)
{
	const struct summary_arg *a = arg;

	ap_report_summary_json(f, a->c, a->o->def, a->o->requirements, a->o);
}

static enum ap_status write_data(const struct ap_campaign *c, const struct ap_report_opts *o, const char *tmp,
                                 struct ap_diag *diag)
{
	struct summary_arg sa = { c, o };
	char dir[4200], name[64];
	enum ap_status st;
	size_t k;

	snprintf(dir, sizeof dir, "%s/data", tmp);
	if ((st = ap_report_mkdir_p(dir, diag)) != AP_OK ||
	    (st = ap_report_write_file(dir, "summary.json", put_summary, &sa, diag)) != AP_OK ||
	    (st = ap_report_write_file(dir, "trajectory.csv", put_trace, &c->trace, diag)) != AP_OK)
		return st;
	if (c->atm) {
		struct points pts;
		struct ap_atmos_point *p = atmosphere_points(c, &pts.n);

		if (!p)
			return ap_diag_set(diag, AP_ENOMEM, "out of memory for the atmosphere's table");
		pts.p = p;
		st = ap_report_write_file(dir, "atmosphere.csv", put_atmosphere, &pts, diag);
		free(p);
		if (st != AP_OK)
			return st;
	}
	if (c->nconv && (st = ap_report_write_file(dir, "convergence.csv", put_converge, c, diag)) != AP_OK)
		return st;
	if (c->grid.n && (st = ap_report_write_file(dir, "sweep.csv", put_sweep, &c->grid, diag)) != AP_OK)
		return st;
	for (k = 0; k < c->vehicle.nstages && c->stage[k].n; k++) {
		snprintf(name, sizeof name, "stage-sweep-%zu.csv", k + 1);
		if ((st = ap_report_write_file(dir, name, put_sweep, &c->stage[k], diag)) != AP_OK)
			return st;
	}
	return ap_report_disp_write_data(c, tmp, diag);
}

/* --- the files, written on several threads ----------------------------------------------- */

/* Every file but index.html is one job, made by one thread from the campaign and the
 * figures alone, so the bytes are the same whatever thread runs it and whenever. */
enum job_kind { JOB_REPORT_PDF, JOB_DATA, JOB_PNG, JOB_PNG_NARROW, JOB_FIG_PDF, JOB_FIG_SVG };

struct job {
	enum job_kind kind;
	size_t fig;                  /* the figure of a figure's file */
	enum ap_status st;
	struct ap_diag diag;
	struct ap_figure_times t;    /* a PNG's drawing and encoding, CPU s */
	double cpu;                  /* the whole job, CPU s */
};

struct pool {
	const struct ap_campaign *c;
	const struct ap_report_opts *o;
	const struct ap_report_summary *s;
	const struct ap_figure *fig;
	size_t nfig;
	const char *tmp;
	size_t nfig_main;            /* fig[nfig_main..] are the Dispersion section's */
	const char *create_date;     /* ap_writer_create_date, read once */
	struct job *job;
	size_t njobs;
	atomic_size_t next;          /* the next job to take */
	atomic_int stop;             /* a job failed: take no more */
};

static double thread_cpu(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static enum ap_status run_job(struct pool *p, struct job *j)
{
	const struct ap_figure *f = &p->fig[j->fig];
	struct ap_writer_meta meta = { p->o->software, f->caption, p->create_date };
	const char *sub = j->fig < p->nfig_main ? "figures" : AP_REPORT_DISP_FIG_DIR;
	char path[4300];

	switch (j->kind) {
	case JOB_REPORT_PDF:
		snprintf(path, sizeof path, "%s/report.pdf", p->tmp);
		return ap_report_pdf_write(path, p->c, p->o, p->s, p->fig, p->nfig, &j->diag);
	case JOB_DATA:
		return write_data(p->c, p->o, p->tmp, &j->diag);
	case JOB_PNG:
		snprintf(path, sizeof path, "%s/%s/%s.png", p->tmp, sub, f->id);
		return ap_figure_write_png_timed(f, path, p->o->png_scale, 0, &meta, &j->t, &j->diag);
	case JOB_PNG_NARROW:
		/* the phone-sized variant the page offers below 40rem: one panel a row, the same type
		 * size at 360 pt */
		snprintf(path, sizeof path, "%s/%s/%s-narrow.png", p->tmp, sub, f->id);
		return ap_figure_write_png_timed(f, path, p->o->png_scale, AP_PNG_NARROW, &meta, &j->t, &j->diag);
	case JOB_FIG_PDF:
		snprintf(path, sizeof path, "%s/%s/%s.pdf", p->tmp, sub, f->id);
		return ap_figure_write_pdf(f, path, &meta, &j->diag);
	case JOB_FIG_SVG:
		snprintf(path, sizeof path, "%s/%s/%s.svg", p->tmp, sub, f->id);
		return ap_figure_write_svg(f, path, &meta, &j->diag);
	}
	return AP_OK;
}

/* A thread's loop: take the next job until none is left, one failed or the run is
 * cancelled (checked between jobs: a figure's file takes a few tens of milliseconds). */
static void *worker(void *arg)
{
	struct pool *p = arg;
	size_t i;

	while (!atomic_load(&p->stop) && !cancelled(p->o) && (i = atomic_fetch_add(&p->next, 1)) < p->njobs) {
		struct job *j = &p->job[i];
		double t0 = thread_cpu();

		j->st = run_job(p, j);
		j->cpu = thread_cpu() - t0;
		if (j->st != AP_OK)
			atomic_store(&p->stop, 1);
	}
	return NULL;
}

/* Run the pool's jobs on 'threads' threads, this one among them. Helper threads that
 * cannot be started are done without. They block every signal, so that a signal reaches
 * the thread that handles it as before (the jobs check the cancel flag it sets). */
static void run_pool(struct pool *p, unsigned threads)
{
	pthread_t tid[AP_REPORT_MAX_THREADS];
	sigset_t all, old;
	unsigned n = 0, k;

	if (threads > p->njobs)
		threads = (unsigned)p->njobs;
	if (threads > AP_REPORT_MAX_THREADS)
		threads = AP_REPORT_MAX_THREADS;
	sigfillset(&all);
	pthread_sigmask(SIG_BLOCK, &all, &old);
	for (k = 1; k < threads; k++)
		if (pthread_create(&tid[n], NULL, worker, p) == 0)
			n++;
	pthread_sigmask(SIG_SETMASK, &old, NULL);
	worker(p);
	for (k = 0; k < n; k++)
		pthread_join(tid[k], NULL);
}

static void add_job(struct job *job, size_t *n, enum job_kind kind, size_t fig)
{
	job[*n].kind = kind;
	job[(*n)++].fig = fig;
}

/* The jobs of a report, in the order they are taken (at most 2 + 4 x nfig): roughly the
 * longest first, so the threads end together: report.pdf (every figure drawn again,
 * and the tables), the full-width PNGs, the data files, the narrow PNGs, then the
 * figures' PDF and SVG. Returns their count. */
static size_t list_jobs(const struct ap_report_opts *o, size_t nfig, struct job *job)
{
	size_t n = 0, i;

	if (!o->self_contained) /* a self-contained page is one file: no report.pdf beside it */
		add_job(job, &n, JOB_REPORT_PDF, 0);
	for (i = 0; i < nfig; i++)
		add_job(job, &n, JOB_PNG, i);
	add_job(job, &n, JOB_DATA, 0);
	for (i = 0; i < nfig; i++)
		add_job(job, &n, JOB_PNG_NARROW, i);
	for (i = 0; i < nfig; i++) {
		if (o->pdf)
			add_job(job, &n, JOB_FIG_PDF, i);
		if (o->svg)
			add_job(job, &n, JOB_FIG_SVG, i);
	}
	return n;
}

/* Add the jobs' CPU times to 't'. */
static void add_times(const struct job *job, size_t n, struct ap_report_times *t)
{
	size_t i;

	for (i = 0; i < n; i++) {
		const struct job *j = &job[i];

		if (j->kind == JOB_PNG || j->kind == JOB_PNG_NARROW) {
			t->draw += j->t.draw;
			t->encode += j->cpu - j->t.draw;
		} else if (j->kind == JOB_DATA) {
			t->files += j->cpu;
		} else {
			t->vector += j->cpu;
		}
	}
}

/* Every file of the report but index.html, into 'tmp', on o->threads threads. The first
 * failed job in the list (if any) is the error; AP_OK when cancelled (the caller checks). */
static enum ap_status write_files(const struct ap_campaign *c, const struct ap_report_opts *o,
                                  const struct ap_report_summary *s, const struct ap_figure *fig, size_t nfig,
                                  const char *tmp, struct ap_diag *diag)
{
	size_t ndisp = s->disp ? s->disp->nfig : 0;
	struct pool p = { c, o, s, fig, nfig, tmp, nfig - ndisp, ap_writer_create_date(), NULL, 0, 0, 0 };
	struct ap_figure_fonts fonts = { { NULL, NULL } };
	char path[4300];
	enum ap_status st;
	size_t i;

	/* the folders first: no thread creates one while another may create a file */
	snprintf(path, sizeof path, "%s/figures", tmp);
	if ((st = ap_report_mkdir_p(path, diag)) != AP_OK)
		return st;
	snprintf(path, sizeof path, "%s/data", tmp);
	if ((st = ap_report_mkdir_p(path, diag)) != AP_OK)
		return st;
	snprintf(path, sizeof path, "%s/" AP_REPORT_DISP_FIG_DIR, tmp);
	if (s->disp && (st = ap_report_mkdir_p(path, diag)) != AP_OK)
		return st;
	if (!(p.job = calloc(2 + 4 * nfig, sizeof *p.job)))
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	p.njobs = list_jobs(o, nfig, p.job);
	atomic_init(&p.next, 0);
	atomic_init(&p.stop, 0);
	ap_figure_fonts_hold(&fonts, o->png_scale); /* how the text renders: not a race */
	run_pool(&p, o->threads ? o->threads : 1);
	ap_figure_fonts_release(&fonts);
	for (i = 0; i < p.njobs && p.job[i].st == AP_OK; i++)
		;
	if (i < p.njobs) {
		*diag = p.job[i].diag;
		st = p.job[i].st;
	}
	if (o->times)
		add_times(p.job, p.njobs, o->times);
	free(p.job);
	return st;
}

/* Put 'tmp' where 'dir' is: an atomic exchange when 'dir' exists (the old report ends up
 * in 'tmp', to be removed), a rename otherwise. */
/* The names a report writes at the top of its folder (the dispersion's files and
 * figures sit in dispersion/). */
static int report_entry(const char *name)
{
	static const char *const names[] = { "index.html", "report.css", "report.pdf", "summary.md",
	                                     "data",       "figures",    "dispersion" };
	size_t i;

	for (i = 0; i < sizeof names / sizeof names[0]; i++)
		if (strcmp(name, names[i]) == 0)
			return 1;
	return 0;
}

enum ap_status ap_report_dir_check(const char *out_dir, struct ap_diag *diag)
{
	static const char mark[] = "<meta name=\"generator\" content=\"apogee";
	char dir[4096], path[4200], head[4096];
	struct dirent *e;
	struct stat st;
	enum ap_status s;
	int entries = 0, index = 0;
	size_t n = 0;
	FILE *f;
	DIR *dp;

	if ((s = ap_atomic_resolve(out_dir, dir, sizeof dir, diag)) != AP_OK)
		return s;
	if (stat(dir, &st) != 0)
		return AP_OK; /* a new folder (or one the writing will name the trouble with) */
	if (!S_ISDIR(st.st_mode))
		return ap_diag_set(diag, AP_EINVAL, "%s: exists and is not a folder (the report is a folder: give -o one)",
		                   out_dir);
	if (!(dp = opendir(dir)))
		return ap_diag_set(diag, AP_EIO, "%s: cannot read the folder: %s", out_dir, strerror(errno));
	while ((e = readdir(dp)) != NULL) {
		if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
			continue;
		if (!report_entry(e->d_name)) {
			s = ap_diag_set(diag, AP_EINVAL,
			                "%s: a folder that is not an apogee report (it holds '%s', which a report does not "
			                "write); the report replaces its folder whole, so give -o a new folder or an earlier "
			                "report's", out_dir, e->d_name);
			closedir(dp);
			return s;
		}
		entries++;
		index |= strcmp(e->d_name, "index.html") == 0;
	}
	closedir(dp);
	if (entries == 0)
		return AP_OK;
	snprintf(path, sizeof path, "%s/index.html", dir);
	if (index && (f = fopen(path, "rb")) != NULL) {
		n = fread(head, 1, sizeof head - 1, f);
		fclose(f);
	}
	head[n] = '\0';
	if (!strstr(head, mark))
		return ap_diag_set(diag, AP_EINVAL,
		                   "%s: a folder that is not an apogee report (%s); the report replaces its folder "
		                   "whole, so give -o a new folder or an earlier report's", out_dir,
		                   index ? "its index.html is not one apogee wrote" : "it has no index.html");
	return AP_OK;
}

static enum ap_status move_into_place(const char *tmp, const char *dir, struct ap_diag *diag)
{
	struct stat st;

	if (stat(dir, &st) == 0) {
		if (!S_ISDIR(st.st_mode))
			return ap_diag_set(diag, AP_EIO, "%s: exists and is not a folder", dir);
#ifdef RENAME_EXCHANGE
		if (renameat2(AT_FDCWD, tmp, AT_FDCWD, dir, RENAME_EXCHANGE) == 0)
			return AP_OK;
#endif
		{
			char old[4200];

			/* no exchange here: move the old report aside, then the new one in */
			snprintf(old, sizeof old, "%s.old", tmp);
			if (rename(dir, old) != 0)
				return ap_diag_set(diag, AP_EIO, "%s: cannot replace: %s", dir, strerror(errno));
			if (rename(tmp, dir) != 0) {
				int err = errno;

				rename(old, dir);
				return ap_diag_set(diag, AP_EIO, "%s: cannot replace: %s", dir, strerror(err));
			}
			rename(old, tmp); /* so the caller's clean-up removes it */
			return AP_OK;
		}
	}
	if (rename(tmp, dir) != 0)
		return ap_diag_set(diag, AP_EIO, "%s: cannot create: %s", dir, strerror(errno));
	return AP_OK; /* the folder is new: nothing to clean up */
}

/* A temporary folder beside 'dir' named .NAME.tmp-PID-XXXXXX, after removing the ones a
 * killed run left (their PID is gone). It gets the mode of the report it replaces. */
static enum ap_status make_tmp(const char *dir, char *tmp, size_t size, struct ap_diag *diag)
{
	char parent[4096], prefix[4096];
	const char *slash = strrchr(dir, '/');
	const char *base = slash ? slash + 1 : dir;
	struct stat old;
	enum ap_status st;

	if (!*base || strcmp(base, ".") == 0 || strcmp(base, "..") == 0)
		return ap_diag_set(diag, AP_EIO, "%s: not a folder name for a report", dir);
	snprintf(parent, sizeof parent, "%.*s", slash ? (int)(slash - dir) : 1, slash ? dir : ".");
	if (!parent[0])
		snprintf(parent, sizeof parent, "/");
	if ((st = ap_report_mkdir_p(parent, diag)) != AP_OK)
		return st;
	snprintf(prefix, sizeof prefix, ".%s", base);
	ap_atomic_remove_stale(parent, prefix);
	snprintf(tmp, size, "%s/.%s.tmp-%ld-XXXXXX", parent, base, (long)getpid());
	if (!mkdtemp(tmp)) {
		int err = errno;

		tmp[0] = '\0';
		return ap_diag_set(diag, AP_EIO, "%s: cannot create a folder there: %s", parent, strerror(err));
	}
	chmod(tmp, stat(dir, &old) == 0 && S_ISDIR(old.st_mode) ? old.st_mode & 07777 : 0755);
	return AP_OK;
}

/* A self-contained page holds the PNGs, summary.md and the data files: remove them from
 * 'tmp' (the figures' PDF and SVG files stay when asked for). */
static enum ap_status drop_embedded(const struct ap_figure *fig, size_t nfig, size_t ndisp,
                                    const struct ap_report_opts *o, const char *tmp, struct ap_diag *diag)
{
	char path[4300];
	size_t i;

	for (i = 0; i < 2 * nfig; i++) {
		snprintf(path, sizeof path, "%s/%s/%s%s.png", tmp, i / 2 < nfig - ndisp ? "figures" : AP_REPORT_DISP_FIG_DIR,
		         fig[i / 2].id, i % 2 ? "-narrow" : "");
		if (remove(path) != 0)
			return ap_diag_set(diag, AP_EIO, "%s: cannot remove: %s", path, strerror(errno));
	}
	snprintf(path, sizeof path, "%s/figures", tmp);
	if (!o->pdf && !o->svg && rmdir(path) != 0)
		return ap_diag_set(diag, AP_EIO, "%s: cannot remove: %s", path, strerror(errno));
	snprintf(path, sizeof path, "%s/summary.md", tmp); /* embedded too: the page is the one file */
	if (remove(path) != 0)
		return ap_diag_set(diag, AP_EIO, "%s: cannot remove: %s", path, strerror(errno));
	snprintf(path, sizeof path, "%s/data", tmp);
	ap_report_rm_rf(path);
	for (i = 0; i < 4 && ndisp; i++) { /* the dispersion's data too; its figures' PDF and SVG stay */
		static const char *const name[] = { "definition.json", "samples.jsonl", "summary.json", "sensitivity.json" };

		snprintf(path, sizeof path, "%s/dispersion/%s", tmp, name[i]);
		remove(path);
	}
	snprintf(path, sizeof path, "%s/dispersion", tmp);
	if (ndisp && !o->pdf && !o->svg)
		ap_report_rm_rf(path);
	return AP_OK;
}

static enum ap_status write_all(const struct ap_campaign *c, const struct ap_report_opts *o, const char *tmp,
                                struct ap_figure *fig, size_t nfig, size_t ndisp, struct ap_diag *diag)
{
	struct ap_report_summary *s = malloc(sizeof *s);
	struct ap_report_disp *disp = c->disp ? malloc(sizeof *disp) : NULL;
	struct ap_report_md md;
	enum ap_status st;
	double t0;

	if (!s || (c->disp && !disp)) {
		free(s);
		free(disp);
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	}
	ap_report_summary_build(c, o->def, o->reference, s);
	if (disp) {
		ap_report_disp_build(c, disp);
		disp->nfig = ndisp;
		s->disp = disp;
	}
	ap_report_req_table(o->def, o->requirements, &s->req);
	if ((st = write_files(c, o, s, fig, nfig, tmp, diag)) != AP_OK || cancelled(o))
		goto out;
	t0 = thread_cpu();
	md = (struct ap_report_md){ c, o->def, &s->req, o->baseline };
	/* summary.md before index.html, which embeds it in a self-contained page */
	if ((st = ap_report_write_file(tmp, "summary.md", ap_report_req_put_md, &md, diag)) == AP_OK &&
	    (st = ap_report_html_write(c, o, s, fig, nfig, tmp, diag)) == AP_OK && o->self_contained)
		st = drop_embedded(fig, nfig, ndisp, o, tmp, diag);
	if (o->times)
		o->times->files += thread_cpu() - t0;
out:
	free(s);
	free(disp);
	return st;
}

enum ap_status ap_report_write(const struct ap_campaign *c, const struct ap_report_opts *opts, char *index,
                               size_t isize, struct ap_diag *diag)
{
	struct ap_manifest *man = malloc(sizeof *man);
	struct ap_report_opts with = *opts, *o = &with; /* the writers see the manifest */
	struct ap_figure *fig = calloc(AP_FIGURES_MAX + AP_BASELINE_FIGURES + AP_REPORT_DISP_FIGS, sizeof *fig);
	char tmp[4200] = "", target[4096];
	size_t nfig = 0, ndisp = 0, i;
	enum ap_status st;
	struct timespec w0, w1;
	double t0 = thread_cpu();

	clock_gettime(CLOCK_MONOTONIC, &w0);
	if (!fig || !man) {
		free(fig);
		free(man);
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	}
	if ((st = ap_manifest_build(man, c, o, diag)) != AP_OK)
		goto out;
	with.manifest = man;
	nfig = ap_figures_build(c, fig, diag);
	if (nfig == 0) {
		st = AP_ENOMEM;
		goto out;
	}
	if (o->baseline) { /* the changes since the baseline, and its trajectory under this run's:
	                      in figures/ after the report's own, so their numbers do not move */
		struct summary_arg sa = { c, o }; /* summary.json as written, requirements too */
		size_t nb = 0;

		if ((st = ap_baseline_compare(o->baseline, put_summary, &sa, diag)) != AP_OK ||
		    (st = ap_baseline_figures(o->baseline, c, fig + nfig, &nb, diag)) != AP_OK)
			goto out;
		nfig += nb;
	}
	/* the dispersion's figures come last (dispersion/figures/, numbered D1, ...) */
	if ((ndisp = ap_report_disp_figures(c, fig + nfig, diag)) == (size_t)-1) {
		ndisp = 0, st = AP_ENOMEM;
		goto out;
	}
	nfig += ndisp;
	if (o->times)
		o->times->build += thread_cpu() - t0;
	/* -o through a symbolic link replaces the folder it leads to; the link stays */
	if ((st = ap_report_dir_check(o->out_dir, diag)) != AP_OK ||
	    (st = ap_atomic_resolve(o->out_dir, target, sizeof target, diag)) != AP_OK ||
	    (st = make_tmp(target, tmp, sizeof tmp, diag)) != AP_OK)
		goto out;
	st = write_all(c, o, tmp, fig, nfig, ndisp, diag);
	if (st == AP_OK && cancelled(o))
		st = ap_diag_set(diag, AP_ECANCEL, "interrupted: %s left as it was", o->out_dir);
	if (st == AP_OK)
		st = move_into_place(tmp, target, diag);
	if (st == AP_OK)
		snprintf(index, isize, "%s/index.html", o->out_dir);
out:
	ap_report_rm_rf(tmp);
	for (i = 0; i < nfig; i++)
		ap_figure_free(&fig[i]);
	free(fig);
	free(man);
	clock_gettime(CLOCK_MONOTONIC, &w1);
	if (o->times)
		o->times->wall += (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec);
	return st;
}
