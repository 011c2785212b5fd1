/* report_disp.c: the report's Dispersion section (see report_disp.h). */
#include <config.h>

#include "report_disp.h"
#include "disp_export.h"
#include "fig_dispersion.h"
#include "figures.h"
#include "report_io.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* How each output reads in the section: its column header, axis label, display scale
 * and decimals (km, s, kPa, g0, degrees: as the report's other tables). */
static const struct {
	const char *head, *label;
	double scale;
	int dec;
} outputs[AP_DISP_NOUT] = {
	{ "Apogee (km)", "Apogee (km)", 1e-3, 2 },
	{ "Apogee time (s)", "Apogee time (s)", 1, 1 },
	{ "Max q, ascent (kPa)", "Max q, ascent (kPa)", 1e-3, 2 },
	{ "Max accel., ascent (g0)", "Max acceleration, ascent (g0)", 1, 2 },
	{ "Impact time (s)", "Impact time (s)", 1, 1 },
	{ "Impact downrange (km)", "Impact downrange (km)", 1e-3, 2 },
	{ "Impact latitude (\u00b0)", "Impact latitude (deg)", 1, 4 },
	{ "Impact longitude (\u00b0)", "Impact longitude (deg)", 1, 4 },
	{ "Perigee (km)", "Perigee (km)", 1e-3, 2 },
};

static const char *num(char *buf, double x, size_t k)
{
	return ap_report_num(buf, AP_REPORT_CELL, x * outputs[k].scale, outputs[k].dec);
}

/* "lo–hi" in output k's units. */
static const char *interval(char *buf, double lo, double hi, size_t k)
{
	char a[AP_REPORT_CELL], b[AP_REPORT_CELL];

	if (!isfinite(lo) || !isfinite(hi))
		return snprintf(buf, AP_REPORT_CELL, "\u2014"), buf;
	snprintf(buf, AP_REPORT_CELL, "%s\u2013%s", num(a, lo, k), num(b, hi, k));
	return buf;
}

/* A new row of 't' (the last one again when full). */
static char (*row(struct ap_report_table *t))[AP_REPORT_CELL]
{
	if (t->nrows < AP_REPORT_ROWS)
		t->nrows++;
	return t->cell[t->nrows - 1];
}

static void cellf(char *cell, const char *f, ...) __attribute__((format(printf, 2, 3)));
static void cellf(char *cell, const char *f, ...)
{
	va_list ap;

	va_start(ap, f);
	vsnprintf(cell, AP_REPORT_CELL, f, ap);
	va_end(ap);
}

/* "12,345" */
static const char *grouped(char *buf, size_t size, size_t n)
{
	char d[32];
	size_t len, i, o = 0;

	snprintf(d, sizeof d, "%zu", n);
	len = strlen(d);
	for (i = 0; i < len && o + 2 < size; i++) {
		if (i && (len - i) % 3 == 0)
			buf[o++] = ',';
		buf[o++] = d[i];
	}
	buf[o] = '\0';
	return buf;
}

/* "st", "nd", "rd" or "th" after 'n' (1st, 12th, 22nd). */
static const char *ordinal(size_t n)
{
	if (n % 100 >= 11 && n % 100 <= 13)
		return "th";
	return n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
}

static void build_summary(const struct ap_campaign_disp *d, struct ap_report_disp *r)
{
	const char *cols[1 + AP_DISP_NOUT];
	char heads[1 + AP_DISP_NOUT][AP_REPORT_CELL];
	static const char *const pname[] = { "P1", "P5", "P50", "P95", "P99" };
	static const size_t pq[] = { 1, 2, 3 }; /* P5, P50, P95 */
	size_t k, i;
	char (*c)[AP_REPORT_CELL];

	snprintf(heads[0], sizeof heads[0], "name:Statistic");
	for (k = 0; k < d->nout; k++)
		snprintf(heads[k + 1], sizeof heads[0], "num:%s", outputs[k].head);
	for (k = 0; k <= d->nout; k++)
		cols[k] = heads[k];
	ap_report_table_init(&r->summary, d->nout + 1, cols);
	c = row(&r->summary);
	cellf(c[0], "Nominal flight");
	for (k = 0; k < d->nout; k++)
		num(c[k + 1], d->nominal[k], k);
	c = row(&r->summary);
	cellf(c[0], "Mean");
	for (k = 0; k < d->nout; k++)
		num(c[k + 1], d->st[k].s.mean, k);
	c = row(&r->summary);
	cellf(c[0], "Standard deviation");
	for (k = 0; k < d->nout; k++)
		ap_report_num(c[k + 1], AP_REPORT_CELL, d->st[k].s.sd * outputs[k].scale, outputs[k].dec + 1);
	for (i = 0; i < 3; i++) {
		size_t q = pq[i];

		c = row(&r->summary);
		cellf(c[0], "%s", pname[q]);
		for (k = 0; k < d->nout; k++)
			num(c[k + 1], d->st[k].s.q[q], k);
		c = row(&r->summary);
		cellf(c[0], "%s 95 %% interval", pname[q]);
		for (k = 0; k < d->nout; k++)
			interval(c[k + 1], d->st[k].s.q_lo[q], d->st[k].s.q_hi[q], k);
	}
	c = row(&r->summary);
	cellf(c[0], "P5 is above (Wilks 95 %%)");
	for (k = 0; k < d->nout; k++)
		num(c[k + 1], d->st[k].wilks_p5_lo, k);
	c = row(&r->summary);
	cellf(c[0], "P95 is below (Wilks 95 %%)");
	for (k = 0; k < d->nout; k++)
		num(c[k + 1], d->st[k].wilks_p95_hi, k);
	c = row(&r->summary);
	cellf(c[0], "Range");
	for (k = 0; k < d->nout; k++)
		interval(c[k + 1], d->st[k].s.min, d->st[k].s.max, k);
	snprintf(r->summary_note, sizeof r->summary_note,
	         "Percentiles are type 7 (linear between order statistics); their 95 %% intervals are percentile "
	         "bootstraps of %zu resamples. The Wilks rows are one-sided distribution-free bounds at 95 %% "
	         "confidence: P5 lies above the %zu%s smallest sample and P95 below the %zu%s largest. Failed samples are "
	         "left out of every statistic.", ap_disp_boot_count(d->n), d->st[0].rank_p5, ordinal(d->st[0].rank_p5),
	         d->st[0].rank_p5, ordinal(d->st[0].rank_p5));
	if (d->st[0].rank_p5 == 0)
		snprintf(r->summary_note, sizeof r->summary_note,
		         "Percentiles are type 7 (linear between order statistics); their 95 %% intervals are percentile "
		         "bootstraps of %zu resamples. Too few samples for a Wilks bound on P5 or P95 at 95 %% confidence "
		         "(it takes 59). Failed samples are left out of every statistic.", ap_disp_boot_count(d->n));
}

static void build_thresholds(const struct ap_campaign_disp *d, struct ap_report_disp *r)
{
	static const char *const cols[] = { "name:Threshold", ":Test", "num:Met", "num:Probability",
		                            "num:Wilson 95 %", "num:Clopper\u2013Pearson 95 %" };
	char a[32], b[32];
	size_t k;

	ap_report_table_init(&r->thresholds, 6, cols);
	for (k = 0; k < d->def.nthresholds; k++) {
		const struct ap_disp_threshold *t = &d->def.threshold[k];
		const struct ap_disp_thr_stat *s = &d->ts[k];
		char (*c)[AP_REPORT_CELL] = row(&r->thresholds);

		cellf(c[0], "%s", t->name);
		cellf(c[1], "%s %s %.10g", ap_disp_output_name((size_t)t->output), ap_disp_op_name(t->op), t->value);
		cellf(c[2], "%s of %s", grouped(a, sizeof a, s->meet), grouped(b, sizeof b, s->n));
		cellf(c[3], "%.4f", s->p);
		cellf(c[4], "%.4f\u2013%.4f", s->wilson_lo, s->wilson_hi);
		cellf(c[5], "%.4f\u2013%.4f", s->cp_lo, s->cp_hi);
	}
	snprintf(r->thresholds_note, sizeof r->thresholds_note,
	         "The share of all samples (failed ones count as not met) whose output meets each test, with its 95 %% "
	         "Wilson score and exact Clopper\u2013Pearson intervals.");
}

/* The inputs by the size of their apogee SRC, largest first. */
static void src_order(const struct ap_campaign_disp *d, size_t *order)
{
	size_t a, b;

	for (a = 0; a < d->nin; a++)
		order[a] = a;
	for (a = 0; a < d->nin; a++)
		for (b = a + 1; b < d->nin; b++)
			if (fabs(d->src.src[0][order[b]]) > fabs(d->src.src[0][order[a]]) ||
			    (!isfinite(d->src.src[0][order[a]]) && isfinite(d->src.src[0][order[b]]))) {
				size_t t = order[a];

				order[a] = order[b], order[b] = t;
			}
}

static void build_src(const struct ap_campaign_disp *d, struct ap_report_disp *r)
{
	static const char *const cols[] = { "name:Input", ":Distribution", "num:SRC, apogee", "num:SRC, max q",
		                            "num:SRC, max accel.", "num:Apogee change, \u22121 SD (km)",
		                            "num:Apogee change, +1 SD (km)" };
	size_t order[AP_DISP_MAX_INPUTS], i, j;

	ap_report_table_init(&r->src, 7, cols);
	src_order(d, order);
	for (i = 0; i < d->nin; i++) {
		size_t k = order[i];
		char (*c)[AP_REPORT_CELL] = row(&r->src);

		cellf(c[0], "%s", d->def.input[k].name);
		cellf(c[1], "%s", d->def.input[k].dist_text);
		ap_report_signed_num(c[2], AP_REPORT_CELL, d->src.src[0][k], 3);
		ap_report_signed_num(c[3], AP_REPORT_CELL, d->src.src[AP_DISP_Q_MAX][k], 3);
		ap_report_signed_num(c[4], AP_REPORT_CELL, d->src.src[AP_DISP_ACCEL_MAX][k], 3);
		cellf(c[5], "\u2014");
		cellf(c[6], "\u2014");
		for (j = 0; j < d->ntornado; j++)
			if (d->tornado_input[j] == k) {
				ap_report_signed_num(c[5], AP_REPORT_CELL, d->tornado_lo[j] / 1e3, 2);
				ap_report_signed_num(c[6], AP_REPORT_CELL, d->tornado_hi[j] / 1e3, 2);
			}
	}
	snprintf(r->src_note, sizeof r->src_note,
	         "Standardized regression coefficients: the least-squares fit of each output on all the inputs at "
	         "once, each slope times sd(input) / sd(output), so a coefficient is the output's change in its "
	         "standard deviations per standard deviation of the input (R\u00b2 of the fits: apogee %.4f, max q "
	         "%.4f, max acceleration %.4f). The last two columns are the tornado's: the apogee's change from the "
	         "nominal flight with that input alone one standard deviation below and above its mean.",
	         d->src.r2[0], d->src.r2[AP_DISP_Q_MAX], d->src.r2[AP_DISP_ACCEL_MAX]);
}

void ap_report_disp_build(const struct ap_campaign *c, struct ap_report_disp *r)
{
	const struct ap_campaign_disp *d = c->disp;
	char method[128], ns[32], list[1024];
	size_t k, len = 0;

	memset(r, 0, sizeof *r);
	if (!d)
		return;
	r->have = 1;
	ap_figures_method_text(&d->opts, method, sizeof method);
	list[0] = '\0';
	for (k = 0; k < d->nin && len < sizeof list; k++)
		len += (size_t)snprintf(list + len, sizeof list - len, "%s%s %s", k ? (k + 1 == d->nin ? " and " : ", ") : "",
		                        d->def.input[k].name, d->def.input[k].dist_text);
	snprintf(r->intro, sizeof r->intro,
	         "%s Monte Carlo samples of the reference vehicle (seed %llu), flown with %s, each drawing %s%s. A "
	         "_scale is a factor on its nominal value 1 (its arguments are deviations from 1); other inputs are "
	         "drawn around their nominal values. Sample i's draws depend only on the seed, i and the input's "
	         "name (Philox4x32-10), so the samples and every statistic are the same on any number of threads.",
	         grouped(ns, sizeof ns, d->n), (unsigned long long)d->def.seed, method, d->nin ? "" : "nothing",
	         d->nin ? list : "");
	build_summary(d, r);
	if (d->nfail) {
		char nf[32];

		len = (size_t)snprintf(r->failed_note, sizeof r->failed_note, "%s of the samples failed:",
		                       grouped(nf, sizeof nf, d->nfail));
		for (k = 0; k < d->acc.nreasons && len < sizeof r->failed_note; k++)
			len += (size_t)snprintf(r->failed_note + len, sizeof r->failed_note - len, "%s %zu %s", k ? "," : "",
			                        d->acc.reason_count[k], d->acc.reason[k]);
		if (len < sizeof r->failed_note)
			snprintf(r->failed_note + len, sizeof r->failed_note - len, " (dispersion/samples.jsonl gives each).");
	}
	if (d->def.nthresholds)
		build_thresholds(d, r);
	if (d->nin)
		build_src(d, r);
}

/* --- the figures --------------------------------------------------------------------- */

/* An input's short label for the figures' panel titles and axes ("stage 1 thrust" for
 * stage1.thrust_scale: a panel a third of the figure wide holds about 22 characters).
 * The charts borrow their labels, so these are constants (or the input's own name). */
#define STAGE_LABELS(n) { "stage " #n " thrust", "stage " #n " prop.", "stage " #n " inert", "stage " #n " burn time" }
static const char *const stage_labels[][4] = {
	STAGE_LABELS(1), STAGE_LABELS(2), STAGE_LABELS(3), STAGE_LABELS(4), STAGE_LABELS(5), STAGE_LABELS(6),
	STAGE_LABELS(7), STAGE_LABELS(8), STAGE_LABELS(9), STAGE_LABELS(10), STAGE_LABELS(11), STAGE_LABELS(12),
	STAGE_LABELS(13), STAGE_LABELS(14), STAGE_LABELS(15), STAGE_LABELS(16),
};
_Static_assert(sizeof stage_labels / sizeof stage_labels[0] == AP_MAX_STAGES, "a label row per stage");

static const char *input_label(const char *name)
{
	static const char *const suffix[4] = { ".thrust_scale", ".propellant_scale", ".inert_scale", ".burn_time_scale" };
	unsigned stage;
	size_t i, len = strlen(name);
	char dot;

	if (strcmp(name, "cd_scale") == 0)
		return "Cd scale";
	if (strcmp(name, "density_scale") == 0)
		return "density scale";
	if (strcmp(name, "payload_kg") == 0)
		return "payload (kg)";
	if (sscanf(name, "stage%u%c", &stage, &dot) == 2 && dot == '.' && stage >= 1 &&
	    stage <= sizeof stage_labels / sizeof stage_labels[0])
		for (i = 0; i < 4; i++)
			if (len > strlen(suffix[i]) && strcmp(name + len - strlen(suffix[i]), suffix[i]) == 0)
				return stage_labels[stage - 1][i];
	return name;
}

size_t ap_report_disp_figures(const struct ap_campaign *c, struct ap_figure *out, struct ap_diag *diag)
{
	const struct ap_campaign_disp *d = c->disp;
	struct ap_disp_series os[AP_DISP_NOUT], is[AP_DISP_MAX_INPUTS];
	struct ap_tornado_item tor[AP_DISP_MAX_INPUTS];
	struct ap_disp_data dd;
	char title[160], ns[32];
	size_t n = 0, k;
	int rc = 0;

	if (!d)
		return 0;
	for (k = 0; k < d->nout; k++)
		os[k] = (struct ap_disp_series){ ap_disp_output_name(k), outputs[k].label, outputs[k].scale,
			                         d->acc.x[k], d->nominal[k] };
	for (k = 0; k < d->nin; k++) {
		is[k] = (struct ap_disp_series){ d->def.input[k].name, input_label(d->def.input[k].name), 1, d->value + k * d->n,
			                         d->def.input[k].nominal };
	}
	for (k = 0; k < d->ntornado; k++)
		tor[k] = (struct ap_tornado_item){ d->def.input[d->tornado_input[k]].name, d->tornado_lo[k] / 1e3,
			                           d->tornado_hi[k] / 1e3 };
	snprintf(title, sizeof title, "Dispersion of the %s (%s samples)", c->vehicle.name, grouped(ns, sizeof ns, d->n));
	dd = (struct ap_disp_data){ d->n, os, d->nout, is, d->nin,
		                    d->nout > AP_DISP_LATITUDE ? d->acc.x[AP_DISP_LATITUDE] : NULL,
		                    d->nout > AP_DISP_LONGITUDE ? d->acc.x[AP_DISP_LONGITUDE] : NULL, NAN, NAN, title,
		                    0, NULL, 0, NULL };
	rc |= ap_fig_disp_histogram(&out[n++], &dd, AP_DISP_APOGEE);
	rc |= ap_fig_disp_boxes(&out[n++], &dd);
	if (d->nin)
		rc |= ap_fig_disp_scatter(&out[n++], &dd, AP_DISP_APOGEE, ap_disp_strongest_input(&dd, AP_DISP_APOGEE));
	rc |= ap_fig_disp_convergence(&out[n++], &dd, AP_DISP_APOGEE);
	if (dd.impact_lat_deg && dd.impact_lon_deg)
		rc |= ap_fig_disp_impacts(&out[n++], &dd);
	if (d->ntornado)
		rc |= ap_fig_tornado(&out[n++], tor, d->ntornado, outputs[AP_DISP_APOGEE].label);
	if (rc) {
		for (k = 0; k < n; k++)
			ap_figure_free(&out[k]);
		ap_diag_set(diag, AP_ENOMEM, "out of memory drawing the dispersion's figures");
		return (size_t)-1;
	}
	for (k = 0; k < n; k++) { /* which run made it: the report's figures say so too */
		size_t len = strlen(out[k].caption);

		snprintf(out[k].caption + len, sizeof out[k].caption - len, " The report's dispersion: %s samples, seed %llu.",
		         ns, (unsigned long long)d->def.seed);
	}
	return n;
}

/* --- the files ----------------------------------------------------------------------- */

/* What the dispersion's files say, through disp_export.h (the writers of `apogee
 * dispersion`, so the files read as that command's would). */
struct disp_files {
	const struct ap_campaign_disp *d;
	struct ap_disp_export e;
	struct ap_tornado_item tor[AP_DISP_MAX_INPUTS];
};

static void put_samples(FILE *f, const void *arg)
{
	const struct ap_campaign_disp *d = ((const struct disp_files *)arg)->d;
	struct ap_disp_sample one, *s = &one; /* about 1.2 kB */
	size_t i, k, j = 0;

	for (i = 0; i < d->n; i++) {
		memset(s, 0, sizeof *s);
		s->index = i;
		for (k = 0; k < d->nin; k++)
			s->value[k] = d->value[k * d->n + i];
		for (k = 0; k < AP_DISP_NOUT; k++)
			s->out[k] = k < d->nout ? d->acc.x[k][i] : NAN;
		if ((s->failed = d->failed[i]) != 0 && j < d->nfail && d->fail[j].index == i) {
			snprintf(s->reason, sizeof s->reason, "%s", d->fail[j].reason);
			snprintf(s->error, sizeof s->error, "%s", d->fail[j].error);
			j++;
		}
		ap_disp_export_sample_line(f, &d->def, s);
	}
}

static void put_definition(FILE *f, const void *arg)
{
	fputs(((const struct disp_files *)arg)->e.echo, f);
}

static void put_summary(FILE *f, const void *arg)
{
	ap_disp_export_summary_json(f, &((const struct disp_files *)arg)->e);
}

static void put_sensitivity(FILE *f, const void *arg)
{
	ap_disp_export_sensitivity_json(f, &((const struct disp_files *)arg)->e);
}

enum ap_status ap_report_disp_write_data(const struct ap_campaign *c, const char *dir, struct ap_diag *diag)
{
	const struct ap_campaign_disp *d = c->disp;
	struct disp_files *x;
	char path[4200], *echo = NULL;
	size_t size = 0, k;
	enum ap_status st;
	FILE *mem;

	if (!d)
		return AP_OK;
	if (!(x = calloc(1, sizeof *x)) || !(mem = open_memstream(&echo, &size))) {
		free(x);
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for the dispersion's files");
	}
	ap_disp_export_definition_json(mem, &d->def, &c->vehicle, &d->opts, d->hash);
	if (fclose(mem) != 0 || !echo) {
		free(echo);
		free(x);
		return ap_diag_set(diag, AP_ENOMEM, "out of memory for the dispersion's files");
	}
	for (k = 0; k < d->ntornado; k++)
		x->tor[k] = (struct ap_tornado_item){ d->def.input[d->tornado_input[k]].name, d->tornado_lo[k] / 1e3,
			                              d->tornado_hi[k] / 1e3 };
	x->d = d;
	x->e = (struct ap_disp_export){ &d->def, echo, 1, 1, &d->acc, d->st, d->ts, d->nin ? &d->src : NULL,
		                        d->nominal, d->ntornado ? x->tor : NULL, d->ntornado };
	snprintf(path, sizeof path, "%s/dispersion", dir);
	if ((st = ap_report_mkdir_p(path, diag)) == AP_OK &&
	    (st = ap_report_write_file(path, "definition.json", put_definition, x, diag)) == AP_OK &&
	    (st = ap_report_write_file(path, "samples.jsonl", put_samples, x, diag)) == AP_OK &&
	    (st = ap_report_write_file(path, "summary.json", put_summary, x, diag)) == AP_OK && d->nin)
		st = ap_report_write_file(path, "sensitivity.json", put_sensitivity, x, diag);
	free(echo);
	free(x);
	return st;
}
