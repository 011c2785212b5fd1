/* check_dispfig.c: the dispersion's figures and page (fig_dispersion.h). Expected values
 * come from outside the program: the coverage of the chi-square(2) ellipses of a bivariate
 * normal (0.5, 0.9, 0.99, drawn here by Box-Muller on a fixed LCG), the axes of known
 * covariances by hand, R's type 7 quantiles; and the figures must build (and draw) with
 * failed samples, with one sample and with none. */
#include <config.h>

#include "fig_dispersion.h"
#include "figure.h"
#include "report_io.h"
#include "testutil.h"

#include <cairo.h>
#include <string.h>
#include <unistd.h>

/* A 64-bit LCG (Knuth's MMIX constants) and Box-Muller: a fixed, simple generator. */
static unsigned long long lcg = 20261214;

static double u01(void)
{
	lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
	return ((double)(lcg >> 11) + 0.5) / 9007199254740992.0;
}

static double gauss(void)
{
	return sqrt(-2 * log(u01())) * cos(2 * M_PI * u01());
}

START_TEST(test_coverage_of_a_normal_sample)
{
	/* x = 2 z1, y = 0.6 z1 + 0.8 z2: covariance [[4, 1.2], [1.2, 1]] */
	size_t n = 20000, i, k;
	double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
	struct ap_disp_cov c;

	ck_assert_ptr_nonnull(x);
	ck_assert_ptr_nonnull(y);
	for (i = 0; i < n; i++) {
		double z1 = gauss(), z2 = gauss();

		x[i] = 10 + 2 * z1;
		y[i] = -5 + 0.6 * z1 + 0.8 * z2;
	}
	x[7] = NAN; /* a failed sample is left out, not counted */
	ck_assert_int_eq(ap_disp_cov2(x, y, n, &c), 0);
	ck_assert_uint_eq(c.n, n - 1);
	ck_assert_double_eq_tol(c.sxx, 4, 0.15);
	ck_assert_double_eq_tol(c.sxy, 1.2, 0.06);
	ck_assert_double_eq_tol(c.syy, 1, 0.04);
	for (k = 0; k < 3; k++) {
		double p = ap_disp_coverage_p[k], se = sqrt(p * (1 - p) / (double)n);
		double fr = ap_disp_cov2_fraction(&c, x, y, n, ap_disp_chi2_2[k]);

		/* -2 ln(1 - p): the chi-square(2) quantile by hand */
		ck_assert_double_eq_tol(ap_disp_chi2_2[k], -2 * log(1 - p), 1e-5);
		ck_assert_msg(fabs(fr - p) < 4 * se, "the %g ellipse holds %g (se %g)", p, fr, se);
	}
	free(x);
	free(y);
}
END_TEST

START_TEST(test_axes_by_hand)
{
	struct ap_disp_cov d = { 100, 0, 0, 4, 0, 1 }, r = { 100, 0, 0, 2.5, 1.5, 2.5 };
	double a, b, th;

	/* diag(4, 1): semi-axes sqrt(4 c) and sqrt(c) along x and y */
	ap_disp_cov2_axes(&d, 4.605170, &a, &b, &th);
	ck_assert_double_eq_tol(a, 2 * sqrt(4.605170), 1e-9);
	ck_assert_double_eq_tol(b, sqrt(4.605170), 1e-9);
	ck_assert_double_eq_tol(th, 0, 1e-12);
	/* [[2.5 1.5] [1.5 2.5]]: eigenvalues 4 and 1, the major axis at 45 degrees */
	ap_disp_cov2_axes(&r, 1, &a, &b, &th);
	ck_assert_double_eq_tol(a, 2, 1e-9);
	ck_assert_double_eq_tol(b, 1, 1e-9);
	ck_assert_double_eq_tol(th, M_PI / 4, 1e-9);
	/* diag(1, 4): the major axis along y */
	d.sxx = 1;
	d.syy = 4;
	ap_disp_cov2_axes(&d, 1, &a, &b, &th);
	ck_assert_double_eq_tol(a, 2, 1e-9);
	ck_assert_double_eq_tol(fabs(th), M_PI / 2, 1e-9);
}
END_TEST

START_TEST(test_quantile_type7)
{
	/* R: quantile(c(1, 2, 3, 4), c(0, 0.25, 0.5, 0.95, 1)) = 1, 1.75, 2.5, 3.85, 4 */
	const double v[4] = { 1, 2, 3, 4 }, one = 7;

	ck_assert_double_eq_tol(ap_disp_quantile(v, 4, 0), 1, 1e-12);
	ck_assert_double_eq_tol(ap_disp_quantile(v, 4, 0.25), 1.75, 1e-12);
	ck_assert_double_eq_tol(ap_disp_quantile(v, 4, 0.5), 2.5, 1e-12);
	ck_assert_double_eq_tol(ap_disp_quantile(v, 4, 0.95), 3.85, 1e-12);
	ck_assert_double_eq_tol(ap_disp_quantile(v, 4, 1), 4, 1e-12);
	ck_assert_double_eq_tol(ap_disp_quantile(&one, 1, 0.05), 7, 1e-12);
	ck_assert(isnan(ap_disp_quantile(v, 0, 0.5)));
}
END_TEST

START_TEST(test_impact_plane)
{
	/* two points 1/100 degree of latitude either side of 30 N: 2 pi 6371 / 36000 km apart */
	const double lat[3] = { 30.01, 29.99, NAN }, lon[3] = { 179.995, -179.995, 0 };
	struct ap_disp_data d = { 3, NULL, 0, NULL, 0, lat, lon, 30, 179, NULL, 0, NULL, 0, NULL };
	double e[3], n[3], lat0, lon0, km = 2 * M_PI * 6371 / 36000;

	ck_assert_uint_eq(ap_disp_impact_en(&d, e, n, &lat0, &lon0), 2);
	ck_assert_double_eq_tol(lat0, 30, 1e-12);
	/* across the date line the mean is at 180, not at 0 */
	ck_assert_double_eq_tol(fabs(lon0), 180, 1e-9);
	ck_assert_double_eq_tol(n[0], km, 1e-9);
	ck_assert_double_eq_tol(n[1], -km, 1e-9);
	ck_assert_double_eq_tol(e[0], -e[1], 1e-9);
	ck_assert_double_eq_tol(fabs(e[0]), km / 2 * cos(M_PI / 6), 1e-9);
	ck_assert(isnan(e[2]) && isnan(n[2]));
}
END_TEST

/* --- figures and the page --------------------------------------------------------------- */

#define MAXN 500

struct synth {
	double ap[MAXN], mq[MAXN], ts[MAXN], cd[MAXN], lat[MAXN], lon[MAXN];
	struct ap_disp_series out[2], in[2];
	struct ap_disp_data d;
};

/* 'n' samples; every 'nan_every'-th a failed one (0: none); 'impacts' with impact points. */
static void synth_fill(struct synth *s, size_t n, size_t nan_every, int impacts)
{
	size_t i;

	for (i = 0; i < n; i++) {
		s->ts[i] = 1 + 0.02 * gauss();
		s->cd[i] = 1 + 0.05 * gauss();
		s->ap[i] = 500e3 * (1 + 2 * (s->ts[i] - 1)) + 500 * gauss();
		s->mq[i] = 40e3 * (1 + (s->cd[i] - 1)) + 200 * gauss();
		s->lat[i] = 5 + 0.05 * gauss();
		s->lon[i] = -40 + 0.1 * gauss();
		if (nan_every && i % nan_every == 1)
			s->ap[i] = s->mq[i] = s->lat[i] = s->lon[i] = NAN;
	}
	s->out[0] = (struct ap_disp_series){ "apogee_m", "Apogee (km)", 1e-3, s->ap, 500e3 };
	s->out[1] = (struct ap_disp_series){ "max_q_pa", "Max q (kPa)", 1e-3, s->mq, NAN };
	s->in[0] = (struct ap_disp_series){ "stage1.thrust_scale", "Stage 1 thrust scale", 1, s->ts, 1 };
	s->in[1] = (struct ap_disp_series){ "cd_scale", "Cd scale", 1, s->cd, 1 };
	s->d = (struct ap_disp_data){ n, s->out, 2, s->in, 2, impacts ? s->lat : NULL, impacts ? s->lon : NULL, 5.5,
	                              -41, "test dispersion", 0, NULL, 0, NULL };
}

/* Draw 'f' wide and narrow, light and dark, on an image surface: nothing may crash, and
 * Cairo must be left without an error (no NaN reached it). */
static void draw_all(const struct ap_figure *f)
{
	unsigned v;

	for (v = 0; v < 4; v++) {
		struct ap_chart_style st = { (int)(v & 1), NULL, NULL, 0 };
		double w, h;
		cairo_surface_t *s;
		cairo_t *cr;

		ap_figure_size(f, v & 2 ? AP_PNG_NARROW : 0, &w, &h);
		s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)w, (int)h);
		cr = cairo_create(s);
		if (v & 2)
			ap_figure_draw_narrow(cr, f, &st, NULL);
		else
			ap_figure_draw_styled(cr, f, &st, NULL);
		ck_assert_int_eq(cairo_status(cr), CAIRO_STATUS_SUCCESS);
		cairo_destroy(cr);
		cairo_surface_destroy(s);
	}
	ck_assert(strlen(f->title) > 0 && strlen(f->caption) > 0 && strlen(f->alt) > 0);
	ck_assert_msg(!strstr(f->caption, "nan") && !strstr(f->caption, "inf"), "%s", f->caption);
}

static void build_all(const struct ap_disp_data *d)
{
	const struct ap_tornado_item t[3] = { { "a", -1, 1 }, { "b", 3, -2 }, { "c", NAN, 0.5 } };
	struct ap_figure f;

	ck_assert_int_eq(ap_fig_disp_histogram(&f, d, 0), 0);
	draw_all(&f);
	ap_figure_free(&f);
	ck_assert_int_eq(ap_fig_disp_histogram(&f, d, 1), 0);
	draw_all(&f);
	ap_figure_free(&f);
	ck_assert_int_eq(ap_fig_disp_boxes(&f, d), 0);
	draw_all(&f);
	ap_figure_free(&f);
	ck_assert_int_eq(ap_fig_disp_scatter(&f, d, 0, 1), 0);
	draw_all(&f);
	ap_figure_free(&f);
	ck_assert_int_eq(ap_fig_disp_convergence(&f, d, 0), 0);
	draw_all(&f);
	ap_figure_free(&f);
	ck_assert_int_eq(ap_fig_disp_impacts(&f, d), 0);
	draw_all(&f);
	ap_figure_free(&f);
	ck_assert_int_eq(ap_fig_tornado(&f, t, 3, "Apogee (km)"), 0);
	draw_all(&f);
	ap_figure_free(&f);
}

static struct synth syn;

START_TEST(test_figures_with_failed_samples)
{
	synth_fill(&syn, MAXN, 9, 1);
	build_all(&syn.d);
}
END_TEST

START_TEST(test_figures_with_one_sample)
{
	synth_fill(&syn, 1, 0, 1);
	build_all(&syn.d);
}
END_TEST

START_TEST(test_figures_with_no_valid_sample)
{
	synth_fill(&syn, 4, 1, 1);
	syn.ap[0] = syn.ap[2] = syn.ap[3] = NAN;
	syn.lat[0] = syn.lat[2] = syn.lat[3] = NAN;
	build_all(&syn.d);
	syn.d.n = 0;
	build_all(&syn.d);
}
END_TEST

START_TEST(test_impact_caption_states_the_coverage)
{
	struct ap_figure f;

	synth_fill(&syn, MAXN, 0, 1);
	ck_assert_int_eq(ap_fig_disp_impacts(&f, &syn.d), 0);
	ck_assert_msg(strstr(f.caption, "They hold ") && strstr(f.caption, "not a coverage region"), "%s", f.caption);
	ck_assert_uint_eq(f.panel[0].nseries, 4); /* the points and three ellipses */
	ap_figure_free(&f);
	syn.d.impact_lat_deg = NULL;
	ck_assert_int_eq(ap_fig_disp_impacts(&f, &syn.d), 0);
	ck_assert_uint_eq(f.panel[0].nseries, 0);
	ap_figure_free(&f);
}
END_TEST

START_TEST(test_tornado_sorted_by_swing)
{
	/* swings 2, 5, 0.5 (NAN counts as 0), 7: d, b, a, c from the top */
	const struct ap_tornado_item t[4] = { { "a", -1, 1 }, { "b", 3, -2 }, { "c", NAN, 0.5 }, { "d", -3, 4 } };
	struct ap_figure f;

	ck_assert_int_eq(ap_fig_tornado(&f, t, 4, "Apogee (km)"), 0);
	ck_assert_str_eq(f.panel[0].marker[0].label, "d");
	ck_assert_str_eq(f.panel[0].marker[1].label, "b");
	ck_assert_str_eq(f.panel[0].marker[2].label, "a");
	ck_assert_str_eq(f.panel[0].marker[3].label, "c");
	/* the largest swing is drawn highest */
	ck_assert(f.panel[0].marker[0].y > f.panel[0].marker[1].y);
	ap_figure_free(&f);
}
END_TEST

static int file_has(const char *path, const char *text)
{
	struct ap_buf b;
	int found;

	ap_buf_init(&b);
	if (ap_report_read_file(path, &b, NULL) != AP_OK) {
		ap_buf_free(&b);
		return 0;
	}
	found = b.p && strstr(b.p, text) != NULL;
	ap_buf_free(&b);
	return found;
}

START_TEST(test_page)
{
	const char *head[3] = { "Output", "P50", "P95" };
	const char *rows[6] = { "Apogee (km)", "500.1", "516.4", "Max q <kPa>", "40.0", "43.1" };
	const struct ap_tornado_item t[2] = { { "stage1.thrust_scale", -10, 10 }, { "cd_scale", 1, -1 } };
	static const char *const figs[] = { "disp-histogram", "disp-boxes", "disp-scatter", "disp-convergence",
		                                "disp-impacts", "disp-tornado" };
	char dir[] = "check_dispfig.tmp.XXXXXX", path[256];
	struct ap_diag diag = { "" };
	size_t i;

	ck_assert_ptr_nonnull(mkdtemp(dir));
	synth_fill(&syn, MAXN, 13, 1);
	ck_assert_int_eq(ap_disp_page_write(dir, &syn.d, head, rows, 2, 3, t, 2, "apogee test", &diag), AP_OK);
	snprintf(path, sizeof path, "%s/dispersion.html", dir);
	ck_assert(file_has(path, "<td>Apogee (km)</td><td class=\"num\">500.1</td><td class=\"num\">516.4</td>"));
	ck_assert(file_has(path, "<td>Max q &lt;kPa&gt;</td>"));
	ck_assert(file_has(path, "<th scope=\"col\">Output</th>"));
	ck_assert(file_has(path, "prefers-color-scheme: dark"));
	ck_assert(file_has(path, "overflow-x: auto"));
	ck_assert(file_has(path, "<title>test dispersion</title>"));
	for (i = 0; i < sizeof figs / sizeof figs[0]; i++) {
		static const char *const v[4] = { "", "-dark", "-narrow", "-narrow-dark" };
		char key[128];
		size_t k;

		snprintf(key, sizeof key, "id=\"fig-%s\"", figs[i]);
		ck_assert_msg(file_has(path, key), "no %s", key);
		for (k = 0; k < 4; k++) {
			char png[300];

			snprintf(png, sizeof png, "%s/figures/%s%s.png", dir, figs[i], v[k]);
			ck_assert_msg(access(png, R_OK) == 0, "no %s", png);
		}
	}
	/* no tornado given, no impacts: neither figure */
	syn.d.impact_lat_deg = syn.d.impact_lon_deg = NULL;
	ck_assert_int_eq(ap_disp_page_write(dir, &syn.d, head, rows, 2, 3, NULL, 0, "apogee test", &diag), AP_OK);
	ck_assert(!file_has(path, "fig-disp-tornado") && !file_has(path, "fig-disp-impacts"));
	ap_report_rm_rf(dir);
	/* a folder that is a file (or not there): AP_EIO naming it */
	snprintf(path, sizeof path, "%s.file", dir);
	fclose(fopen(path, "w"));
	ck_assert_int_eq(ap_disp_page_write(path, &syn.d, head, rows, 2, 3, NULL, 0, "x", &diag), AP_EIO);
	ck_assert_msg(strstr(diag.msg, path), "%s", diag.msg);
	unlink(path);
	strcat(path, "/sub");
	ck_assert_int_eq(ap_disp_page_write(path, &syn.d, head, rows, 2, 3, NULL, 0, "x", &diag), AP_EIO);
	ck_assert_msg(strstr(diag.msg, path), "%s", diag.msg);
}
END_TEST

static Suite *dispfig_suite(void)
{
	Suite *s = suite_create("dispfig");
	TCase *core = tcase_create("Core"), *lim = tcase_create("Limits");

	tcase_add_test(core, test_coverage_of_a_normal_sample);
	tcase_add_test(core, test_axes_by_hand);
	tcase_add_test(core, test_quantile_type7);
	tcase_add_test(core, test_impact_plane);
	tcase_add_test(core, test_impact_caption_states_the_coverage);
	tcase_add_test(core, test_tornado_sorted_by_swing);
	tcase_add_test(core, test_page);
	tcase_set_timeout(core, 120);
	tcase_add_test(lim, test_figures_with_failed_samples);
	tcase_add_test(lim, test_figures_with_one_sample);
	tcase_add_test(lim, test_figures_with_no_valid_sample);
	tcase_set_timeout(lim, 120);
	suite_add_tcase(s, core);
	suite_add_tcase(s, lim);
	return s;
}

int main(void)
{
	return tu_run(dispfig_suite());
}
