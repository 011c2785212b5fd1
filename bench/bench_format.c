/* bench_format.c: `make bench`: what writing the 3-D sweep at step 0.1 (188,328 flights,
 * six numbers each) costs. In one run, interleaved, in CPU time: the shortest formatter
 * (dtoa.c) per number against glibc's printf("%.17g") and the formatter it replaced
 * (%.15g, %.16g, %.17g until strtod reads the value back); the sweep's JSON and CSV
 * written by the real export functions to /dev/null, against the same text written the
 * way export.c wrote it before (fputs per piece, the old formatter); and the share of
 * `apogee sweep --json` and `--csv` in the real program, as the difference from a run
 * without output. The target: the JSON of 188,328 flights in <= 0.3 s. A
 * benchmark, not a test: it prints figures and never fails on speed. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench.h"
#include "dtoa.h"
#include "export.h"
#include "study.h"
#include "vehicle.h"

#define ROUNDS 5
#define NSTAGES 3

/* The grid of `--mr1 half:max:0.1 --mr2 half:max:0.1 --mr3 half:max:0.1` on the paper's
 * vehicle: 76 x 59 x 42 points from these halves to their doubles (max), as
 * ap_range_value gives them. The apogees and times are smooth functions of the grid with
 * all their digits, like the flights' (852357.2239315454 m), the times on the 0.01 s
 * Euler grid (552.37 s). */
static struct ap_sweep_point *make_points(size_t *n)
{
	static const double half[NSTAGES] = { 7.403654485049834, 5.776699029126214, 4.045267489711935 };
	struct ap_range r[NSTAGES];
	struct ap_sweep_point *p;
	size_t c[NSTAGES], i, a, b, k, m = 1;

	for (k = 0; k < NSTAGES; k++) {
		r[k] = (struct ap_range){ half[k], 2 * half[k], 0.1 };
		c[k] = ap_range_count(&r[k]);
		m *= c[k];
	}
	if (!(p = calloc(m, sizeof *p))) {
		perror("bench_format");
		exit(1);
	}
	for (i = 0, a = 0; a < c[0]; a++)
		for (b = 0; b < c[1]; b++)
			for (k = 0; k < c[2]; k++, i++) {
				double x = ap_range_value(&r[0], a), y = ap_range_value(&r[1], b);
				double z = ap_range_value(&r[2], k);

				p[i].mr[0] = x;
				p[i].mr[1] = y;
				p[i].mr[2] = z;
				p[i].mr_overall = cbrt(x * y * z) * 1.4 / (1 + 0.01 * z);
				p[i].apogee = 3.1e5 * log(x * y * z) - 6.2e5 + 1e3 * sin(x + y);
				p[i].t_apogee = (double)(long)(40000 + 30 * p[i].apogee / 1e3) * 0.01;
			}
	*n = m;
	return p;
}

/* The formatter export.c had before dtoa.c. */
static void old_format(char *buf, size_t size, double x)
{
	int prec;

	for (prec = 15; prec <= 17; prec++) {
		snprintf(buf, size, "%.*g", prec, x);
		if (strtod(buf, NULL) == x)
			return;
	}
}

/* --- the sweep's JSON and CSV as export.c wrote them before: a stdio call per piece */

struct old_json {
	FILE *f;
	int depth;
	int count[32];
};

static void old_member(struct old_json *j, const char *key)
{
	int i;

	if (j->depth > 0) {
		fputs(j->count[j->depth] ? ",\n" : "\n", j->f);
		for (i = 0; i < j->depth; i++)
			fputs("  ", j->f);
	}
	j->count[j->depth]++;
	if (key) {
		fputc('"', j->f);
		fputs(key, j->f); /* the keys here need no escapes */
		fputc('"', j->f);
		fputs(": ", j->f);
	}
}

static void old_open(struct old_json *j, const char *key, char c)
{
	old_member(j, key);
	fputc(c, j->f);
	j->depth++;
	j->count[j->depth] = 0;
}

static void old_end(struct old_json *j, char close)
{
	int i, had = j->count[j->depth];

	j->depth--;
	if (had) {
		fputc('\n', j->f);
		for (i = 0; i < j->depth; i++)
			fputs("  ", j->f);
	}
	fputc(close, j->f);
	if (j->depth == 0)
		fputc('\n', j->f);
}

static void old_number(struct old_json *j, const char *key, double x)
{
	char buf[32];

	old_member(j, key);
	old_format(buf, sizeof buf, x);
	fputs(buf, j->f);
}

static void old_sweep_json(FILE *f, const struct ap_sweep_point *p, size_t n)
{
	struct old_json j = { f, 0, { 0 } };
	size_t i, k;

	old_open(&j, NULL, '{');
	old_open(&j, "flights", '[');
	for (i = 0; i < n; i++) {
		old_open(&j, NULL, '{');
		old_open(&j, "stage_mr", '[');
		for (k = 0; k < NSTAGES; k++)
			old_number(&j, NULL, p[i].mr[k]);
		old_end(&j, ']');
		old_number(&j, "mr_overall", p[i].mr_overall);
		old_number(&j, "apogee_m", p[i].apogee);
		old_number(&j, "t_apogee_s", p[i].t_apogee);
		old_end(&j, '}');
	}
	old_end(&j, ']');
	old_end(&j, '}');
}

static void old_csv_number(FILE *f, double x, char sep)
{
	char buf[32];

	old_format(buf, sizeof buf, x);
	fputs(buf, f);
	fputc(sep, f);
}

static void old_sweep_csv(FILE *f, const struct ap_sweep_point *p, size_t n)
{
	size_t i, k;

	ap_export_sweep_csv_header(f, NSTAGES);
	for (i = 0; i < n; i++) {
		for (k = 0; k < NSTAGES; k++)
			old_csv_number(f, p[i].mr[k], ',');
		old_csv_number(f, p[i].mr_overall, ',');
		old_csv_number(f, p[i].apogee, ',');
		old_csv_number(f, p[i].t_apogee, '\n');
	}
}

/* --- the same text by the real writers */

static void new_sweep_json(FILE *f, const struct ap_sweep_point *p, size_t n)
{
	struct ap_json j;
	size_t i;

	ap_json_init(&j, f);
	ap_json_object(&j, NULL);
	ap_json_array(&j, "flights");
	for (i = 0; i < n; i++)
		ap_export_sweep_point_json(&j, &p[i], NSTAGES);
	ap_json_end(&j, ']');
	ap_json_end(&j, '}');
}

static void new_sweep_csv(FILE *f, const struct ap_sweep_point *p, size_t n)
{
	size_t i;

	ap_export_sweep_csv_header(f, NSTAGES);
	for (i = 0; i < n; i++)
		ap_export_sweep_csv_row(f, &p[i], NSTAGES);
}

typedef void writer_fn(FILE *f, const struct ap_sweep_point *p, size_t n);

/* The old and the new writer give the same bytes (else the comparison is void). */
static void check_same(writer_fn *a, writer_fn *b, const struct ap_sweep_point *p, size_t n, const char *what)
{
	char *ta = NULL, *tb = NULL;
	size_t na = 0, nb = 0;
	FILE *fa = open_memstream(&ta, &na), *fb = open_memstream(&tb, &nb);

	if (!fa || !fb) {
		perror("bench_format: open_memstream");
		exit(1);
	}
	a(fa, p, n);
	b(fb, p, n);
	fclose(fa);
	fclose(fb);
	if (na != nb || memcmp(ta, tb, na) != 0) {
		fprintf(stderr, "bench_format: the old and the new %s differ\n", what);
		exit(1);
	}
	printf("  %s: %zu bytes, the same from the old and the new writer\n", what, na);
	free(ta);
	free(tb);
}

static double time_writer(writer_fn *w, FILE *devnull, const struct ap_sweep_point *p, size_t n)
{
	double t0 = bench_cpu();

	w(devnull, p, n);
	fflush(devnull);
	return bench_cpu() - t0;
}

/* Formatting only, every number of the sweep into one buffer: 0 new, 1 %.17g, 2 old. */
static double time_numbers(int which, const double *x, size_t n, size_t *bytes)
{
	char buf[64];
	size_t i, sum = 0;
	double t0 = bench_cpu();

	for (i = 0; i < n; i++) {
		if (which == 0) {
			sum += ap_dtoa_format(buf, x[i]);
		} else {
			if (which == 1)
				snprintf(buf, sizeof buf, "%.17g", x[i]);
			else
				old_format(buf, sizeof buf, x[i]);
			sum += strlen(buf);
		}
	}
	*bytes = sum;
	return bench_cpu() - t0;
}

static double median(double *t, int n)
{
	qsort(t, (size_t)n, sizeof t[0], bench_cmp_double);
	return t[n / 2];
}

/* One `apogee sweep` of the 3-D grid with 'out' ("" for none): the child's CPU time
 * (user + system, both threads) and wall time. Returns -1 when it fails. */
static int run_sweep(const char *exe, const char *out, const char *csv, double *cpu, double *wall)
{
	struct rusage ru;
	double t0 = bench_wall();
	int status;
	pid_t pid;

	fflush(stdout);
	if ((pid = fork()) < 0)
		return -1;
	if (pid == 0) {
		if (!freopen("/dev/null", "w", stdout))
			_exit(127);
		/* 'out' and its FILE last, so that an empty 'out' ends the list */
		execl(exe, exe, "sweep", "--yes", "--quiet", "--threads", "2", "--method", "euler", "--t-max",
		      "0.02", "--mr1", "half:max:0.1", "--mr2", "half:max:0.1", "--mr3", "half:max:0.1",
		      out[0] ? out : (char *)NULL, strcmp(out, "--csv") == 0 ? csv : (char *)NULL, (char *)NULL);
		_exit(127);
	}
	if (wait4(pid, &status, 0, &ru) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
		return -1;
	*wall = bench_wall() - t0;
	*cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
	       1e-6 * (double)ru.ru_stime.tv_usec;
	return 0;
}

/* The real program: no output, --json to /dev/null, --csv to a file, interleaved. */
static void bench_program(void)
{
	const char *build = getenv("top_builddir") ? getenv("top_builddir") : AP_BUILDDIR;
	static const char *const out[3] = { "", "--json", "--csv" };
	char exe[4096], csv[4200];
	double cpu[3][ROUNDS], wall[3][ROUNDS], c, w;
	int r, k;

	snprintf(exe, sizeof exe, "%s/src/apogee", build);
	snprintf(csv, sizeof csv, "%s/bench/sweep-format.csv.tmp", build);
	for (r = 0; r < ROUNDS; r++)
		for (k = 0; k < 3; k++)
			if (run_sweep(exe, out[k], csv, &cpu[k][r], &wall[k][r]) != 0) {
				printf("apogee sweep %s: %s failed\n", out[k], exe);
				return;
			}
	remove(csv);
	c = median(cpu[0], ROUNDS);
	w = median(wall[0], ROUNDS);
	printf("apogee sweep --mr1 half:max:0.1 --mr2 half:max:0.1 --mr3 half:max:0.1 --method euler --t-max 0.02 "
	       "--threads 2 --quiet --yes (median of %d, interleaved):\n", ROUNDS);
	printf("  no output:          %.3f s CPU, %.3f s wall\n", c, w);
	for (k = 1; k < 3; k++) {
		double ck = median(cpu[k], ROUNDS), wk = median(wall[k], ROUNDS);

		printf("  %-19s %.3f s CPU, %.3f s wall: the output adds %.3f s CPU, %.3f s wall (target <= 0.3 s)\n",
		       k == 1 ? "--json >/dev/null:" : "--csv FILE:", ck, wk, ck - c, wk - w);
	}
}

int main(void)
{
	size_t n, nx, i, k, bytes[3];
	struct ap_sweep_point *p = make_points(&n);
	double *x, tn[3][ROUNDS], tj[2][ROUNDS], tc[2][ROUNDS], fmt[3], json[2], csv[2];
	FILE *devnull = fopen("/dev/null", "w");
	int r;

	nx = n * (NSTAGES + 3);
	if (!devnull || !(x = malloc(nx * sizeof *x))) {
		perror("bench_format");
		return 1;
	}
	for (i = 0; i < n; i++) {
		for (k = 0; k < NSTAGES; k++)
			x[i * (NSTAGES + 3) + k] = p[i].mr[k];
		x[i * (NSTAGES + 3) + NSTAGES] = p[i].mr_overall;
		x[i * (NSTAGES + 3) + NSTAGES + 1] = p[i].apogee;
		x[i * (NSTAGES + 3) + NSTAGES + 2] = p[i].t_apogee;
	}
	printf("the 3-D sweep's output, %zu flights, %zu numbers (CPU time, median of %d rounds, interleaved):\n", n,
	       nx, ROUNDS);
	check_same(old_sweep_json, new_sweep_json, p, n, "JSON");
	check_same(old_sweep_csv, new_sweep_csv, p, n, "CSV");
	for (r = 0; r < ROUNDS; r++) {
		for (k = 0; k < 3; k++)
			tn[k][r] = time_numbers((int)k, x, nx, &bytes[k]);
		tj[0][r] = time_writer(new_sweep_json, devnull, p, n);
		tj[1][r] = time_writer(old_sweep_json, devnull, p, n);
		tc[0][r] = time_writer(new_sweep_csv, devnull, p, n);
		tc[1][r] = time_writer(old_sweep_csv, devnull, p, n);
	}
	for (k = 0; k < 3; k++)
		fmt[k] = median(tn[k], ROUNDS);
	for (k = 0; k < 2; k++) {
		json[k] = median(tj[k], ROUNDS);
		csv[k] = median(tc[k], ROUNDS);
	}
	printf("  format a number: dtoa %.1f ns, printf(\"%%.17g\") %.1f ns (%.1fx dtoa), old %%.15g/16g/17g + strtod "
	       "%.1f ns (%.1fx dtoa); %zu, %zu and %zu bytes\n", fmt[0] / (double)nx * 1e9, fmt[1] / (double)nx * 1e9,
	       fmt[1] / fmt[0], fmt[2] / (double)nx * 1e9, fmt[2] / fmt[0], bytes[0], bytes[1], bytes[2]);
	printf("  JSON to /dev/null: %.3f s (%.1f ns a number), before %.3f s (%.1fx)\n", json[0],
	       json[0] / (double)nx * 1e9, json[1], json[1] / json[0]);
	printf("  CSV to /dev/null:  %.3f s (%.1f ns a number), before %.3f s (%.1fx)\n", csv[0],
	       csv[0] / (double)nx * 1e9, csv[1], csv[1] / csv[0]);
	printf("  JSON of %zu flights <= 0.3 s: %s (%.3f s)\n", n, json[0] <= 0.3 ? "met" : "NOT met", json[0]);
	fclose(devnull);
	free(x);
	free(p);
	bench_program();
	return 0;
}
