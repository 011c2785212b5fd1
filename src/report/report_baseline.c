/* report_baseline.c: the baseline of `apogee report --baseline DIR` (see
 * report_baseline.h): reading the earlier report's files, comparing it with this run,
 * and its tables, figures and Markdown. */
#include <config.h>

#include "report_baseline.h"
#include "figure.h"
#include "text.h"
#include "template.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* The largest trajectory.csv read back: a 4-million-sample trace is about 800 MB. */
#define TRAJECTORY_MAX ((size_t)1 << 30)

/* --- reading the baseline ------------------------------------------------------------- */

static int is_file(const char *path)
{
	struct stat st;

	return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

enum trace_col { TC_T, TC_H, TC_V, TC_X, NTC };

/* The columns of trajectory.csv's header 'line' ('len' bytes) that the figures draw:
 * their positions in 'col' (-1: absent). */
static void header_columns(const char *line, size_t len, int col[NTC])
{
	static const char *const names[NTC] = { "time (s)", "altitude (m)", "velocity (m/s)", "downrange (m)" };
	size_t at = 0, k;
	int i = 0;

	for (k = 0; k < NTC; k++)
		col[k] = -1;
	while (at <= len) {
		size_t n = strcspn(line + at, ",\n\r");

		if (at + n > len)
			n = len - at;
		for (k = 0; k < NTC; k++)
			if (strlen(names[k]) == n && strncmp(line + at, names[k], n) == 0)
				col[k] = i;
		at += n + 1;
		i++;
	}
}

/* One data row: the wanted fields of 'line' into row 'r' of 'b'. -1 when a field is not a
 * number (an empty one is a gap: NAN). */
static int parse_row(struct ap_baseline *b, size_t r, const char *line, const char *end, const int col[NTC])
{
	double *dst[NTC] = { b->t, b->h, b->v, b->x };
	const char *p = line;
	int i = 0;
	size_t k;

	for (k = 0; k < NTC; k++)
		if (dst[k])
			dst[k][r] = NAN;
	while (p <= end) {
		const char *q = p;

		while (q < end && *q != ',')
			q++;
		for (k = 0; k < NTC; k++)
			if (col[k] == i && dst[k] && q > p) {
				char *stop;

				errno = 0;
				dst[k][r] = strtod(p, &stop);
				if (stop != q)
					return -1;
			}
		p = q + 1;
		i++;
	}
	return 0;
}

/* The lines of 'data' after the header: data rows (no comments), for the arrays. */
static size_t count_rows(const char *p)
{
	size_t n = 0;

	for (; *p; p++)
		n += *p == '\n';
	return n + 1;
}

static enum ap_status parse_trajectory(struct ap_baseline *b, char *data, struct ap_diag *diag)
{
	char *p = data, *eol;
	int col[NTC], line = 1, head = 1;
	size_t cap = count_rows(data), k;
	double **dst[NTC] = { &b->t, &b->h, &b->v, &b->x };

	for (; *p; p = *eol ? eol + 1 : eol, line++) {
		size_t len;

		eol = p + strcspn(p, "\n");
		len = (size_t)(eol - p);
		if (len && p[len - 1] == '\r')
			len--;
		if (!len || p[0] == '#')
			continue;
		if (head) {
			header_columns(p, len, col);
			if (col[TC_T] < 0 || col[TC_H] < 0 || col[TC_V] < 0)
				return ap_diag_set_at(diag, AP_EDATA, b->trajectory, line, "not a trajectory: the header lacks "
				                      "'time (s)', 'altitude (m)' or 'velocity (m/s)'");
			b->has_downrange = col[TC_X] >= 0;
			for (k = 0; k < NTC; k++)
				if ((k != TC_X || b->has_downrange) && !(*dst[k] = malloc(cap * sizeof **dst[k])))
					return ap_diag_set(diag, AP_ENOMEM, "out of memory reading %s", b->trajectory);
			head = 0;
			continue;
		}
		if (parse_row(b, b->n, p, p + len, col) != 0)
			return ap_diag_set_at(diag, AP_EDATA, b->trajectory, line, "a field that is not a number");
		b->n++;
	}
	if (head)
		return ap_diag_set(diag, AP_EDATA, "%s: empty (no header row)", b->trajectory);
	return AP_OK;
}

static enum ap_status read_trajectory(struct ap_baseline *b, struct ap_diag *diag)
{
	char *data = NULL;
	size_t len;
	enum ap_status st;

	if ((st = ap_text_read_file(b->trajectory, TRAJECTORY_MAX, &data, &len, diag)) != AP_OK)
		return st;
	st = parse_trajectory(b, data, diag);
	free(data);
	return st;
}

enum ap_status ap_baseline_load(struct ap_baseline *b, const char *dir, struct ap_diag *diag)
{
	char err[4400];
	struct stat st;

	memset(b, 0, sizeof *b);
	snprintf(b->dir, sizeof b->dir, "%s", dir);
	snprintf(b->summary, sizeof b->summary, "%s/data/summary.json", dir);
	snprintf(b->trajectory, sizeof b->trajectory, "%s/data/trajectory.csv", dir);
	if (stat(dir, &st) != 0)
		return ap_diag_set(diag, AP_EINVAL, "--baseline %s: %s", dir, strerror(errno));
	if (!S_ISDIR(st.st_mode))
		return ap_diag_set(diag, AP_EINVAL, "--baseline %s: not a folder (expected a report folder, as "
		                   "apogee report -o writes it)", dir);
	if (!is_file(b->summary) || !is_file(b->trajectory))
		return ap_diag_set(diag, AP_EINVAL, "--baseline %s: not a report folder (it holds no data/%s)", dir,
		                   is_file(b->summary) ? "trajectory.csv" : "summary.json");
	if (ap_json_read_file(b->summary, &b->old, err, sizeof err) != 0)
		return ap_diag_set(diag, AP_EDATA, "%s", err);
	return read_trajectory(b, diag);
}

enum ap_status ap_baseline_compare(struct ap_baseline *b, ap_baseline_summary_fn put_summary, const void *arg,
                                   struct ap_diag *diag)
{
	char *text = NULL, err[512];
	size_t len = 0;
	FILE *f = open_memstream(&text, &len);

	if (!f)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory comparing with the baseline");
	put_summary(f, arg);
	if (fclose(f) != 0 || !text) {
		free(text);
		return ap_diag_set(diag, AP_ENOMEM, "out of memory comparing with the baseline");
	}
	ap_jdoc_free(&b->run);
	ap_diff_free(&b->diff);
	if (ap_json_read(text, len, &b->run, err, sizeof err) != 0) {
		free(text);
		return ap_diag_set(diag, AP_EDATA, "this run's summary.json: %s", err);
	}
	free(text);
	if (ap_diff_compare(&b->old, &b->run, NULL, &b->diff) != 0)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory comparing with the baseline");
	b->compared = 1;
	return AP_OK;
}

void ap_baseline_free(struct ap_baseline *b)
{
	if (!b)
		return;
	ap_diff_free(&b->diff);
	ap_jdoc_free(&b->old);
	ap_jdoc_free(&b->run);
	free(b->t);
	free(b->h);
	free(b->v);
	free(b->x);
	b->t = b->h = b->v = b->x = NULL;
	b->n = 0;
	b->compared = 0;
}

/* --- the table ------------------------------------------------------------------------ */

struct unit {
	const char *suffix, *unit;
	double scale;
	int dec;
};

/* By the key's suffix (an array index dropped: stage_dv_mps[0] is in m/s). */
static const struct unit *unit_of(const char *path)
{
	static const struct unit units[] = {
		{ "_m", "km", 1e-3, 3 }, { "_s", "s", 1, 2 }, { "_mps", "m/s", 1, 1 }, { "_kg", "kg", 1, 1 },
		{ "_pa", "kPa", 1e-3, 3 }, { "_g0", "g\u2080", 1, 3 }, { "_deg", "\u00b0", 1, 3 },
		{ "_ns", "MN\u00b7s", 1e-6, 3 },
	};
	const char *dot = strrchr(path, '.'), *base = dot ? dot + 1 : path;
	size_t len = strcspn(base, "["), i;

	for (i = 0; i < sizeof units / sizeof units[0]; i++) {
		size_t sl = strlen(units[i].suffix);

		if (len > sl && strncmp(base + len - sl, units[i].suffix, sl) == 0)
			return &units[i];
	}
	return NULL;
}

/* 'x' with 'dec' decimals, '+' first when 'sign' (no "-0.000": a value that rounds to
 * zero prints unsigned). */
static void fixed(char *buf, size_t size, double x, int dec, int sign)
{
	if (fabs(x) < 0.5 * pow(10, -dec))
		x = 0;
	snprintf(buf, size, sign && x != 0 ? "%+.*f" : "%.*f", dec, x);
}

/* A number without a unit: a whole number as it is, others with 'sig' significant digits. */
static void plain(char *buf, size_t size, double x, int sig, int sign)
{
	if (x == floor(x) && fabs(x) < 1e15)
		snprintf(buf, size, sign && x != 0 ? "%+.0f" : "%.0f", x);
	else
		snprintf(buf, size, sign ? "%+.*g" : "%.*g", sig, x);
}

static void leaf_text(char *buf, size_t size, const struct ap_jleaf *l, const struct unit *u, int prec)
{
	if (!l)
		snprintf(buf, size, "\u2014");
	else if (l->type != AP_JNUM)
		ap_diff_value_text(buf, size, l);
	else if (u)
		fixed(buf, size, l->num * u->scale, prec, 0);
	else
		plain(buf, size, l->num, prec, 0);
}

/* The change of 'e' at 'prec' (decimals, or significant digits without a unit); one
 * that would print as zero gets two significant digits ("-2.3e-13"). */
static void change_cell(char *buf, const struct ap_diff_entry *e, const struct unit *u, int prec)
{
	double x = u ? e->abs * u->scale : e->abs;

	if (u)
		fixed(buf, AP_REPORT_CELL, x, prec, 1);
	else
		plain(buf, AP_REPORT_CELL, x, prec, 1);
	if (strspn(buf, "+-0.") == strlen(buf) && x != 0)
		snprintf(buf, AP_REPORT_CELL, "%+.2g", x);
}

void ap_baseline_cells(const struct ap_diff_entry *e, char unit[AP_REPORT_CELL], char old[AP_REPORT_CELL],
                       char new[AP_REPORT_CELL], char abs[AP_REPORT_CELL], char rel[AP_REPORT_CELL])
{
	const struct unit *u = unit_of((e->new ? e->new : e->old)->path);
	int base = u ? u->dec : 6, prec;

	snprintf(unit, AP_REPORT_CELL, "%s", e->numeric && u ? u->unit : "");
	/* up to four more digits until the two differ in print; a change smaller than that
	 * shows in the change column alone */
	for (prec = base; prec <= base + 4; prec++) {
		leaf_text(old, AP_REPORT_CELL, e->old, u, prec);
		leaf_text(new, AP_REPORT_CELL, e->new, u, prec);
		if (!e->numeric || strcmp(old, new) != 0)
			break;
	}
	if (prec > base + 4) {
		prec = base;
		leaf_text(old, AP_REPORT_CELL, e->old, u, prec);
		leaf_text(new, AP_REPORT_CELL, e->new, u, prec);
	}
	rel[0] = '\0';
	if (!e->numeric) {
		snprintf(abs, AP_REPORT_CELL, "%s", e->kind == AP_DIFF_ADDED ? "added" : e->kind == AP_DIFF_REMOVED ?
		         "removed" : "changed");
		return;
	}
	change_cell(abs, e, u, prec);
	if (isnan(e->rel))
		snprintf(rel, AP_REPORT_CELL, "\u2014");
	else if (fabs(100 * e->rel) >= 0.005)
		snprintf(rel, AP_REPORT_CELL, "%+.2f %%", 100 * e->rel);
	else
		snprintf(rel, AP_REPORT_CELL, "%+.2g %%", 100 * e->rel);
}

int ap_baseline_is_flight_key(const char *path)
{
	static const char *const studies[] = { "grid.", "stage_sweeps[", "verification.", "convergence[",
	                                       "convergence_reference." };
	size_t i;

	for (i = 0; i < sizeof studies / sizeof studies[0]; i++)
		if (strncmp(path, studies[i], strlen(studies[i])) == 0)
			return 0;
	return 1;
}

static const char *entry_path(const struct ap_diff_entry *e)
{
	return (e->new ? e->new : e->old)->path;
}

size_t ap_baseline_table(const struct ap_baseline *b, int part, size_t first, struct ap_report_table *t)
{
	static const char *const head[] = { "Key", "Unit", "Baseline", "This run", "Change", "Relative" };
	static const char *const cls[] = { "", "unit", "num", "num", "num", "num" };
	size_t i, k, count = 0;

	memset(t, 0, sizeof *t);
	t->ncols = 6;
	for (k = 0; k < t->ncols; k++) {
		snprintf(t->head[k], sizeof t->head[k], "%s", head[k]);
		snprintf(t->cls[k], sizeof t->cls[k], "%s", cls[k]);
	}
	for (i = 0; b->compared && i < b->diff.n; i++) {
		const struct ap_diff_entry *e = &b->diff.e[i];
		char (*c)[AP_REPORT_CELL];

		if (ap_baseline_is_flight_key(entry_path(e)) != (part == 0))
			continue;
		if (count++ < first || t->nrows >= AP_REPORT_ROWS)
			continue;
		c = t->cell[t->nrows++];
		ap_text_copy(c[0], AP_REPORT_CELL, entry_path(e));
		ap_baseline_cells(e, c[1], c[2], c[3], c[4], c[5]);
	}
	return count;
}

void ap_baseline_intro(const struct ap_baseline *b, char *buf, size_t size)
{
	if (!b->diff.n)
		snprintf(buf, size, "Compared with the baseline report in %s (its data/summary.json): none of the %zu "
		         "values changed.", b->dir, b->diff.compared);
	else
		snprintf(buf, size, "Compared with the baseline report in %s (its data/summary.json), %zu of the %zu "
		         "values changed: each with the baseline's value, this run's, the change (this run minus the "
		         "baseline) and the change relative to the baseline, altitudes and distances in km.", b->dir,
		         b->diff.n, b->diff.compared);
}

/* --- summary.md ------------------------------------------------------------------------ */

void ap_baseline_write_md(FILE *f, const struct ap_baseline *b)
{
	char unit[AP_REPORT_CELL], old[AP_REPORT_CELL], new[AP_REPORT_CELL], abs[AP_REPORT_CELL], rel[AP_REPORT_CELL];
	size_t i, shown = 0;

	if (!b || !b->compared)
		return;
	if (!b->diff.n) {
		fprintf(f, "No changes since the baseline (`%s`).\n", b->dir);
		return;
	}
	fprintf(f, "Changes since the baseline (`%s`):\n\n| key | baseline | this run | change | relative |\n"
	        "|---|---:|---:|---:|---:|\n", b->dir);
	for (i = 0; i < b->diff.n && shown < 15; i++) {
		const struct ap_diff_entry *e = &b->diff.e[i];
		const char *p = entry_path(e);

		if (strpbrk(p, ".[") || !e->numeric)
			continue; /* the top-level numbers: the rest is in the report */
		ap_baseline_cells(e, unit, old, new, abs, rel);
		fprintf(f, "| `%s` | %s%s%s | %s%s%s | %s | %s |\n", p, old, unit[0] ? " " : "", unit, new, unit[0] ? " " : "",
		        unit, abs, rel);
		shown++;
	}
	if (b->diff.n > shown)
		fprintf(f, "\n%zu more change%s (arrays, strings and the studies): see the report's \"Changes since the "
		        "baseline\".\n", b->diff.n - shown, b->diff.n - shown == 1 ? "" : "s");
}

/* --- the overlay figures --------------------------------------------------------------- */

#define FIG_H 440.0 /* points: a one-panel figure's height, as figures.c's */

/* The baseline's number at 'path' (NAN when it has none). */
static double old_number(const struct ap_baseline *b, const char *path)
{
	double x;

	return ap_jdoc_number(&b->old, path, &x) == 0 ? x : NAN;
}

/* The sample of 'y' (n of them, NANs skipped) with the largest value; 0 when none is. */
static size_t peak(const double *y, size_t n)
{
	size_t i, best = 0;

	for (i = 0; i < n; i++)
		if (!(y[best] >= y[i]))
			best = isnan(y[i]) ? best : i;
	return best;
}

/* The chart of figure 'f' (started by the caller): the baseline's 'bx', 'by' (nb points) in grey under this run's
 * 'rx', 'ry' (nr points) in blue, with a legend. */
static struct ap_chart *overlay(struct ap_figure *f, const char *title, const char *xl,
                                const char *yl, const double *bx, const double *by, size_t nb, const double *rx,
                                const double *ry, size_t nr)
{
	struct ap_chart *ch = &f->panel[0];

	ap_chart_init(ch, title, xl, yl);
	ch->x.min = 0;
	if (nb)
		ap_chart_add_series(ch, AP_SERIES_LINE, "baseline", bx, by, nb, AP_GREY);
	ap_chart_add_series(ch, AP_SERIES_LINE, "this run", rx, ry, nr, AP_BLUE);
	ch->legend = AP_LEGEND_TOP_RIGHT;
	return ch;
}

/* "1145.138 km at 642.60 s" or "none" */
static const char *apogee_text(char *buf, size_t size, double h, double t)
{
	if (isnan(h))
		snprintf(buf, size, "none");
	else
		snprintf(buf, size, "%.3f km at %.2f s", h / 1000, t);
	return buf;
}

/* "+40.862 km, +3.57 %" */
static void delta_text(char *buf, size_t size, double now, double then, double scale, int dec, const char *unit)
{
	char a[48];

	if (isnan(now) || isnan(then)) {
		snprintf(buf, size, "not comparable (one has none)");
		return;
	}
	fixed(a, sizeof a, (now - then) * scale, dec, 1);
	if (then != 0)
		snprintf(buf, size, "%s %s, %+.2f %%", a, unit, 100 * (now - then) / fabs(then));
	else
		snprintf(buf, size, "%s %s", a, unit);
}

static int fig_altitude(struct ap_figure *f, const struct ap_baseline *b, const struct ap_campaign *c)
{
	const struct ap_trace *tr = &c->trace;
	const struct ap_flight_result *r = &c->flight;
	double *bt, *bh, *rt, *rh, ba = old_number(b, "apogee_m"), bta = old_number(b, "t_apogee_s");
	char now[64], then[64], d[96];
	struct ap_chart *ch;
	size_t i, n = tr->n;

	ap_figure_init(f, "baseline-trajectory", 1, 1, AP_FIGURE_WIDTH, FIG_H);
	if (!(bt = ap_figure_alloc(f, b->n + 1)) || !(bh = ap_figure_alloc(f, b->n + 1)) ||
	    !(rt = ap_figure_alloc(f, n + 1)) || !(rh = ap_figure_alloc(f, n + 1)))
		return -1;
	for (i = 0; i < b->n; i++) {
		bt[i] = b->t[i];
		bh[i] = b->h[i] / 1000;
	}
	for (i = 0; i < n; i++) {
		rt[i] = tr->p[i].t;
		rh[i] = tr->p[i].h / 1000;
	}
	ch = overlay(f, "Trajectory: this run and the baseline", "Time (s)", "Altitude (km)",
	             bt, bh, b->n, rt, rh, n);
	ch->y.min = 0;
	if (!isnan(ba) && !isnan(bta))
		ap_chart_add_marker(ch, AP_MARK_POINT, bta, ba / 1000, ap_figure_label(f, "baseline apogee %.3f km",
		                    ba / 1000), AP_GREY);
	if (!isnan(r->apogee))
		ap_chart_add_marker(ch, AP_MARK_POINT, r->t_apogee, r->apogee / 1000,
		                    ap_figure_label(f, "apogee %.3f km", r->apogee / 1000), AP_VERMILLION);
	apogee_text(now, sizeof now, r->apogee, r->t_apogee);
	apogee_text(then, sizeof then, ba, bta);
	delta_text(d, sizeof d, r->apogee, ba, 1e-3, 3, "km");
	snprintf(f->title, sizeof f->title, "Changes since the baseline: altitude against time");
	snprintf(f->caption, sizeof f->caption, "This run's altitude (blue) drawn over the baseline's (grey, from %s). "
	         "This run's apogee: %s; the baseline's: %s; the change: %s.", b->trajectory, now, then, d);
	snprintf(f->alt, sizeof f->alt, "Altitude against time of this run over the baseline's: apogee %s against %s "
	         "(the change: %s).", now, then, d);
	return 0;
}

static int fig_speed(struct ap_figure *f, const struct ap_baseline *b, const struct ap_campaign *c)
{
	const struct ap_trace *tr = &c->trace;
	double *rt, *rv;
	size_t i, n = tr->n, pb, pr;
	char d[96], then[64] = "none", now[64] = "none";
	const char *what = c->flight.three_dof ? "vertical speed" : "vertical velocity";

	ap_figure_init(f, "baseline-speed", 1, 1, AP_FIGURE_WIDTH, FIG_H);
	if (!(rt = ap_figure_alloc(f, n + 1)) || !(rv = ap_figure_alloc(f, n + 1)))
		return -1;
	for (i = 0; i < n; i++) {
		rt[i] = tr->p[i].t;
		rv[i] = tr->p[i].v;
	}
	overlay(f, "Speed: this run and the baseline", "Time (s)",
	        c->flight.three_dof ? "Vertical speed (m/s)" : "Vertical velocity (m/s)", b->t, b->v, b->n, rt, rv, n);
	pb = peak(b->v, b->n);
	pr = peak(rv, n);
	if (b->n)
		snprintf(then, sizeof then, "%.1f m/s at %.2f s", b->v[pb], b->t[pb]);
	if (n)
		snprintf(now, sizeof now, "%.1f m/s at %.2f s", rv[pr], rt[pr]);
	delta_text(d, sizeof d, n ? rv[pr] : NAN, b->n ? b->v[pb] : NAN, 1, 1, "m/s");
	snprintf(f->title, sizeof f->title, "Changes since the baseline: %s against time", what);
	snprintf(f->caption, sizeof f->caption, "This run's %s, positive up (blue), drawn over the baseline's (grey, "
	         "from %s). The highest: %s in this run, %s in the baseline; the change: %s.", what, b->trajectory, now,
	         then, d);
	snprintf(f->alt, sizeof f->alt, "The %s against time of this run over the baseline's: at most %s against %s.",
	         what, now, then);
	return 0;
}

static int fig_path(struct ap_figure *f, const struct ap_baseline *b, const struct ap_campaign *c)
{
	const struct ap_trace *tr = &c->trace;
	double *bx, *bh, *rx, *rh;
	size_t i, n = tr->n, nb = b->has_downrange ? b->n : 0;
	char then[96] = "", d[96];

	ap_figure_init(f, "baseline-path", 1, 1, AP_FIGURE_WIDTH, FIG_H);
	if (!(bx = ap_figure_alloc(f, nb + 1)) || !(bh = ap_figure_alloc(f, nb + 1)) ||
	    !(rx = ap_figure_alloc(f, n + 1)) || !(rh = ap_figure_alloc(f, n + 1)))
		return -1;
	for (i = 0; i < nb; i++) {
		bx[i] = b->x[i] / 1000;
		bh[i] = b->h[i] / 1000;
	}
	for (i = 0; i < n; i++) {
		rx[i] = tr->p[i].downrange / 1000;
		rh[i] = tr->p[i].h / 1000;
	}
	overlay(f, "Flight path: this run and the baseline", "Downrange (km)", "Altitude (km)", bx, bh,
	        nb, rx, rh, n);
	f->panel[0].y.min = 0;
	snprintf(f->title, sizeof f->title, "Changes since the baseline: altitude against downrange distance");
	if (nb) {
		delta_text(d, sizeof d, n ? rx[n - 1] : NAN, bx[nb - 1], 1, 1, "km");
		snprintf(then, sizeof then, "; the baseline's at %.1f km (%s)", bx[nb - 1], d);
	} else {
		snprintf(then, sizeof then, "; the baseline flew vertically (its trajectory has no downrange), so only "
		         "this run is drawn");
	}
	snprintf(f->caption, sizeof f->caption, "This run's path (blue) drawn over the baseline's (grey, from %s): "
	         "this run ends %.1f km downrange%s.", b->trajectory, n ? rx[n - 1] : 0.0, then);
	snprintf(f->alt, sizeof f->alt, "Altitude against downrange of this run over the baseline's: this run ends "
	         "%.1f km downrange%s.", n ? rx[n - 1] : 0.0, then);
	return 0;
}

enum ap_status ap_baseline_figures(const struct ap_baseline *b, const struct ap_campaign *c, struct ap_figure *out,
                                   size_t *n, struct ap_diag *diag)
{
	int bad;

	*n = 0;
	bad = fig_altitude(&out[(*n)++], b, c) != 0;
	if (!bad)
		bad = fig_speed(&out[(*n)++], b, c) != 0;
	if (!bad && c->flight.three_dof && c->trace.three_dof)
		bad = fig_path(&out[(*n)++], b, c) != 0;
	if (!bad)
		return AP_OK;
	while (*n > 0)
		ap_figure_free(&out[--*n]);
	return ap_diag_set(diag, AP_ENOMEM, "out of memory building the baseline's figures");
}

/* --- the page ----------------------------------------------------------------------- */

/* The changes of 'part' (0 the flight's, 1 the studies') as the rows of 't'. */
static void tpl_rows(struct ap_tpl *t, const struct ap_baseline *b, int part)
{
	char unit[AP_REPORT_CELL], old[AP_REPORT_CELL], new[AP_REPORT_CELL], abs[AP_REPORT_CELL], rel[AP_REPORT_CELL];
	size_t i;

	for (i = 0; i < b->diff.n; i++) {
		const struct ap_diff_entry *e = &b->diff.e[i];
		struct ap_tpl *it;

		if (ap_baseline_is_flight_key(entry_path(e)) != (part == 0))
			continue;
		if (!(it = ap_tpl_add(t, "rows")))
			return;
		ap_baseline_cells(e, unit, old, new, abs, rel);
		ap_tpl_set(it, "key", "%s", entry_path(e));
		ap_tpl_set(it, "unit", "%s", unit);
		ap_tpl_set(it, "old", "%s", old);
		ap_tpl_set(it, "new", "%s", new);
		ap_tpl_set(it, "abs", "%s", abs);
		ap_tpl_set(it, "rel", "%s", rel);
	}
}

void ap_baseline_tpl(struct ap_tpl *t, const struct ap_baseline *b, const struct ap_figure *fig, size_t nfig)
{
	char intro[5000];
	size_t i, nstudies = 0, nfigs = 0;
	struct ap_tpl *part;

	if (!b || !b->compared)
		return;
	ap_baseline_intro(b, intro, sizeof intro);
	ap_tpl_set(t, "have_baseline", "1");
	ap_tpl_set(t, "baseline_intro", "%s", intro);
	for (i = 0; i < b->diff.n; i++)
		nstudies += !ap_baseline_is_flight_key(entry_path(&b->diff.e[i]));
	/* the flight's changes in a table, the studies' folded under a summary line */
	if (b->diff.n > nstudies && (part = ap_tpl_add(t, "baseline_parts"))) {
		ap_tpl_set(part, "title", "The flight");
		tpl_rows(part, b, 0);
	}
	if (nstudies && (part = ap_tpl_add(t, "baseline_parts"))) {
		ap_tpl_set(part, "title", "The studies: %zu change%s (grid, stage sweeps, verification, convergence)",
		           nstudies, nstudies == 1 ? "" : "s");
		ap_tpl_set(part, "fold", "1");
		tpl_rows(part, b, 1);
	}
	for (i = 0; i < nfig; i++)
		nfigs += strncmp(fig[i].id, "baseline-", 9) == 0;
	ap_tpl_set(t, "have_baseline_figures", "%s", nfigs ? "1" : "");
	for (i = 0; i < nfig; i++)
		if (strncmp(fig[i].id, "baseline-", 9) == 0) {
			struct ap_tpl *it = ap_tpl_add(t, "baseline_figures");
			const char *what = strrchr(fig[i].title, ':');

			if (!it)
				return;
			ap_tpl_set(it, "id", "%s", fig[i].id);
			ap_tpl_set(it, "n", "%zu", i + 1);
			ap_tpl_set(it, "title", "%s", fig[i].title);
			/* "altitude against time", from the title after its colon */
			ap_tpl_set(it, "what", "%s", what ? what + 2 : fig[i].title);
			ap_tpl_set(it, "sep", "%s", --nfigs > 1 ? "," : nfigs == 1 ? " and" : "");
		}
}
