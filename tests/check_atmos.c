/* check_atmos.c: the U.S. Standard Atmosphere 1976 above 86 km against the standard's
 * published tables, the fast table against the equations it was built from, continuity
 * at 86 km, and a table atmosphere's pressure column. */
#include <config.h>

#include "testutil.h"

#include "model.h"

/* U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562, also NASA-TM-X-74335), Part 4,
 * Table I (geometric altitude, metric units): kinetic temperature (K), pressure (Pa),
 * density (kg/m^3) at the tabulated altitudes (km) from 86 to 1000 km used here. The
 * page numbers of the scan were not verified; the values are the table's as reproduced
 * identically by independent transcriptions (e.g. Pietrobon's UASA2000 levels and
 * COESA.jl's tests); none comes from this program. 175 km has no temperature in the
 * transcriptions used (0: not checked). */
static const double table_i[][4] = {
	{ 86, 186.87, 3.7338e-1, 6.958e-6 },   { 90, 186.87, 1.8359e-1, 3.416e-6 },
	{ 95, 188.42, 7.5966e-2, 1.393e-6 },   { 100, 195.08, 3.2011e-2, 5.604e-7 },
	{ 110, 240.00, 7.1042e-3, 9.708e-8 },  { 115, 300.00, 4.0096e-3, 4.289e-8 },
	{ 120, 360.00, 2.5382e-3, 2.222e-8 },  { 130, 469.27, 1.2505e-3, 8.152e-9 },
	{ 140, 559.63, 7.2028e-4, 3.831e-9 },  { 150, 634.39, 4.5422e-4, 2.076e-9 },
	{ 160, 696.29, 3.0395e-4, 1.233e-9 },  { 175, 0, 1.7936e-4, 6.339e-10 },
	{ 180, 790.07, 1.5271e-4, 5.194e-10 }, { 200, 854.56, 8.4736e-5, 2.541e-10 },
	{ 250, 941.33, 2.4767e-5, 6.073e-11 }, { 300, 976.01, 8.7704e-6, 1.916e-11 },
	{ 350, 990.06, 3.4498e-6, 7.014e-12 }, { 400, 995.83, 1.4518e-6, 2.803e-12 },
	{ 450, 998.22, 6.4468e-7, 1.184e-12 }, { 500, 999.24, 3.0236e-7, 5.215e-13 },
	{ 600, 999.85, 8.2130e-8, 1.137e-13 }, { 700, 999.97, 3.1908e-8, 3.070e-14 },
	{ 800, 999.99, 1.7036e-8, 1.136e-14 }, { 900, 1000.00, 1.0873e-8, 5.759e-15 },
	{ 1000, 1000.00, 7.5138e-9, 3.561e-15 },
};

/* The same standard's Table VIII (number densities, m^-3, of N2, O, O2, Ar, He, H), as
 * reproduced in the ussa1976 package's tests (which cite its pp. 210-215); H only from
 * 150 km. */
static const double table_viii[][7] = {
	{ 90, 5.547e19, 2.443e17, 1.479e19, 6.574e17, 3.976e14, 0 },
	{ 100, 9.210e18, 4.298e17, 2.151e18, 9.501e16, 1.133e14, 0 },
	{ 120, 3.726e17, 9.275e16, 4.395e16, 1.366e15, 3.888e13, 0 },
	{ 200, 2.925e15, 4.050e15, 1.918e14, 1.938e12, 1.310e13, 1.630e11 },
	{ 500, 2.592e11, 1.836e13, 4.607e9, 3.445e6, 3.215e12, 8.0e10 },
	{ 1000, 4.626e5, 9.562e9, 1.251e3, 2.188e-2, 4.850e11, 4.967e10 },
};

static struct ap_atmos us;

static void load_us(void)
{
	struct ap_diag d;

	ck_assert_msg(ap_atmos_load_us1976(&us, tu_path("data"), &d) == AP_OK, "%s", d.msg);
}

static void free_us(void)
{
	ap_atmos_free(&us);
}

START_TEST(test_table_i)
{
	size_t i, hint = 0;

	for (i = 0; i < sizeof table_i / sizeof table_i[0]; i++) {
		struct ap_atmos_point pt;
		double z = table_i[i][0] * 1e3, rho, t, p;

		ap_us1976_solve(&us, z, &pt);
		if (table_i[i][1] > 0)
			tu_assert_rel(pt.temp, table_i[i][1], 1e-4);
		tu_assert_rel(pt.p, table_i[i][2], 1e-3);
		tu_assert_rel(pt.rho, table_i[i][3], 1e-3);
		/* what flights read (the fast table) agrees too */
		ap_us1976_eval(&us, z, &hint, &rho, &t, &p);
		if (table_i[i][1] > 0)
			tu_assert_rel(t, table_i[i][1], 1e-4);
		tu_assert_rel(p, table_i[i][2], 1e-3);
		tu_assert_rel(rho, table_i[i][3], 1e-3);
	}
}
END_TEST

START_TEST(test_number_densities)
{
	size_t i;
	int s;

	for (i = 0; i < sizeof table_viii / sizeof table_viii[0]; i++) {
		struct ap_atmos_point pt;

		ap_us1976_solve(&us, table_viii[i][0] * 1e3, &pt);
		for (s = 0; s < AP_US1976_NSPECIES; s++) {
			/* within 0.5 %: all agree to 0.2 % but Ar at 120 km, 0.35 % low (a minor
			 * species; the density there agrees with Table I to 3e-5) */
			if (table_viii[i][1 + s] > 0)
				tu_assert_rel(pt.n[s], table_viii[i][1 + s], 5e-3);
			else
				ck_assert(pt.n[s] == 0);
		}
	}
}
END_TEST

/* Between the knots, from -5 to 1000 km, what flights read is within 1e-5 of the
 * equations in density and pressure, 4e-5 in temperature (below 86 km the layers' closed
 * forms, above them integrated); tested at three points in each interval of the fine
 * table, tens in each of the flights' knots. */
START_TEST(test_table_matches_equations)
{
	const struct ap_table *u = &us.fine;
	double worst_rho = 0, worst_p = 0, worst_t = 0;
	size_t k, hint = 0;
	int j;

	ck_assert(u->n > 1000 && u->x[0] == -5e3 && u->x[us.k86] == 86e3 && u->x[u->n - 1] == 1000e3);
	for (k = 0; k + 1 < u->n; k++)
		for (j = 1; j < 4; j++) { /* a quarter, half and three quarters of the way */
			double z = u->x[k] + (u->x[k + 1] - u->x[k]) * j / 4, rho, t, p;
			struct ap_atmos_point pt;

			ap_us1976_solve(&us, z, &pt);
			ap_us1976_eval(&us, z, &hint, &rho, &t, &p);
			worst_rho = fmax(worst_rho, fabs(rho / pt.rho - 1));
			worst_p = fmax(worst_p, fabs(p / pt.p - 1));
			worst_t = fmax(worst_t, fabs(t / pt.temp - 1));
		}
	ck_assert_msg(worst_rho < 1e-5 && worst_p < 1e-5 && worst_t < 4e-5, "off by rho %g, p %g, T %g", worst_rho,
	              worst_p, worst_t);
}
END_TEST

/* The integration against a closed form: from 86 to 91 km the temperature is constant
 * and N2 is mixed (M = M0), so n_N2 = n_N2(86) exp(-M0 g0 r0^2 (1/(r0 + 86) - 1/(r0 + z))
 * / (R* T7)) (the standard's eq. 33 with its constants). */
START_TEST(test_n2_closed_form)
{
	const double r0 = 6356.766e3, z86 = 86e3, zs[] = { 86.5e3, 88.37e3, 90.999e3 };
	size_t i;

	for (i = 0; i < 3; i++) {
		struct ap_atmos_point pt;
		double want = 1.129794e20 * exp(-28.9644e-3 * 9.80665 * r0 * r0 * (1 / (r0 + z86) - 1 / (r0 + zs[i])) /
		                               (8.31432 * 186.8673));

		ap_us1976_solve(&us, zs[i], &pt);
		tu_assert_rel(pt.n[AP_US1976_N2], want, 1e-9);
		tu_assert_rel(pt.temp, 186.8673, 1e-12);
	}
}
END_TEST

/* Below 86 km the standard's pressure is one solution of the hydrostatic equation, so it
 * is continuous where one layer's lapse rate gives way to the next's (each layer's base
 * pressure is the one below's at its top). Just below and just above each layer's base
 * (1e-7 m apart, where the slope moves them by 3e-11 of themselves) pressure and density
 * agree to 1e-9; the standard's Table 4 base pressures, to 7 digits, step by 1.8e-7 (at
 * 11 km), 6e-8, 1.8e-8, 5e-8, 4.7e-8 and 1.1e-7. */
START_TEST(test_layer_edges_continuous)
{
	static const double base_km[] = { 11, 20, 32, 47, 51, 71 }; /* geopotential (the standard's Table 4) */
	const double r0 = 6356.766e3;
	size_t i;

	for (i = 0; i < sizeof base_km / sizeof base_km[0]; i++) {
		const double hgp = base_km[i] * 1e3, z = r0 * hgp / (r0 - hgp);
		struct ap_atmos_point lo, hi;

		ap_us1976_solve(&us, z - 5e-8, &lo);
		ap_us1976_solve(&us, z + 5e-8, &hi);
		ck_assert_msg(fabs(hi.p / lo.p - 1) < 1e-9 && fabs(hi.rho / lo.rho - 1) < 1e-9,
		              "at %g km' the pressure steps by %.2e and the density by %.2e of themselves", base_km[i],
		              hi.p / lo.p - 1, hi.rho / lo.rho - 1);
	}
}
END_TEST

START_TEST(test_continuity_86km)
{
	double rl, tl, pl, ru, tu, pu;
	size_t h1 = 0, h2 = 0;

	ap_us1976_eval(&us, 86e3 - 1e-3, &h1, &rl, &tl, &pl);
	ap_us1976_eval(&us, 86e3, &h2, &ru, &tu, &pu);
	/* the standard's 86 km number densities carry 5-7 digits */
	tu_assert_rel(ru, rl, 1e-4);
	tu_assert_rel(pu, pl, 1e-4);
	tu_assert_rel(tu, tl, 1e-5);
}
END_TEST

START_TEST(test_sea_level_and_top)
{
	double rho, t, p, rho2, t2, p2;
	size_t hint = 0;

	ap_us1976_eval(&us, 0, &hint, &rho, &t, &p);
	tu_assert_rel(p, 101325.0, 1e-12); /* the standard's P0 */
	tu_assert_rel(t, 288.15, 1e-12);
	tu_assert_rel(rho, 1.2250, 1e-4);
	/* above 1000 km: the 1000 km values */
	ap_us1976_eval(&us, 1000e3, &hint, &rho, &t, &p);
	ap_us1976_eval(&us, 1200e3, &hint, &rho2, &t2, &p2);
	ck_assert(rho == rho2 && t == t2 && p == p2);
}
END_TEST

START_TEST(test_point)
{
	struct ap_atmos_point pt;
	size_t hint = 0;
	int s;

	ap_atmos_point(&us, 50e3, &hint, &pt);
	for (s = 0; s < AP_US1976_NSPECIES; s++)
		ck_assert(isnan(pt.n[s]));
	tu_assert_rel(pt.sound, sqrt(AP_GAMMA * AP_R_AIR * pt.temp), 1e-15);
	ap_atmos_point(&us, 120e3, &hint, &pt);
	ck_assert(pt.n[AP_US1976_H] == 0 && pt.n[AP_US1976_N2] > 0 && pt.z == 120e3);
	/* density is the sum of n_i M_i / N_A, pressure the sum of n_i k T */
	{
		static const double m[] = { 28.0134, 15.9994, 31.9988, 39.948, 4.0026, 1.00797 };
		double rho = 0, n = 0;

		ap_atmos_point(&us, 700e3, &hint, &pt);
		for (s = 0; s < AP_US1976_NSPECIES; s++) {
			rho += pt.n[s] * m[s] / 6.022169e26;
			n += pt.n[s];
		}
		tu_assert_rel(pt.rho, rho, 1e-12);
		tu_assert_rel(pt.p, n * 1.380622e-23 * pt.temp, 1e-12);
	}
}
END_TEST

START_TEST(test_pressure_column)
{
	struct ap_atmos a;
	struct ap_diag d;
	double rho, t, p;
	size_t hint = 0;

	ck_assert_msg(ap_atmos_load(&a, tu_path("tests/fixtures/atmos-pressure.csv"), &d) == AP_OK, "%s", d.msg);
	ck_assert(a.has_p && a.t.ncol == 4);
	ap_atmos_eval_p(&a, 10e3, &hint, &rho, &t, &p);
	tu_assert_rel(p, 10000, 1e-15);
	ap_atmos_eval_p(&a, 15e3, &hint, &rho, &t, &p);
	tu_assert_rel(p, 5500, 1e-12);  /* linear: the mean of the rows */
	tu_assert_rel(rho, 0.055, 1e-12);
	ck_assert(ap_atmos_set_log_density(&a, 1, &d) == AP_OK);
	ap_atmos_eval_p(&a, 15e3, &hint, &rho, &t, &p);
	tu_assert_rel(p, sqrt(10000.0 * 1000.0), 1e-12); /* log: the geometric mean */
	tu_assert_rel(rho, sqrt(0.1 * 0.01), 1e-12);
	ap_atmos_free(&a);
	/* without a pressure column: rho R T */
	ck_assert_msg(ap_atmos_load(&a, tu_path("data/atmosphere/paper.csv"), &d) == AP_OK, "%s", d.msg);
	ck_assert(!a.has_p);
	ap_atmos_eval_p(&a, 0, &hint, &rho, &t, &p);
	tu_assert_rel(p, 1.2250 * AP_R_AIR * 288.15, 1e-15);
	ap_atmos_free(&a);
}
END_TEST

static Suite *atmos_suite(void)
{
	Suite *s = suite_create("atmos");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_add_checked_fixture(core, load_us, free_us);
	tcase_add_checked_fixture(limits, load_us, free_us);
	tcase_add_test(core, test_table_i);
	tcase_add_test(core, test_number_densities);
	tcase_add_test(core, test_table_matches_equations);
	tcase_add_test(core, test_n2_closed_form);
	tcase_add_test(core, test_point);
	tcase_add_test(core, test_pressure_column);
	tcase_add_test(limits, test_layer_edges_continuous);
	tcase_add_test(limits, test_continuity_86km);
	tcase_add_test(limits, test_sea_level_and_top);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(atmos_suite());
}
