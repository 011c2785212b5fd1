/* us1976.c: the U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562, NASA-TM-X-74335).
 * Below 86 km: the standard's definition. Geopotential altitude H = r0 z / (r0 + z); in
 * each of the seven layers the molecular-scale temperature is linear in H and the pressure
 * follows the hydrostatic equation from the layer's base pressure; density is
 * P M0 / (R* T_M); the kinetic temperature is T_M M/M0 (Table 8 between 80 and 86 km).
 * Above 86 km: the standard's definition too (its sections 1.3 and 1.4). The kinetic
 * temperature is defined piecewise (isothermal to 91 km, an elliptical arc to 110 km,
 * linear to 120 km, then exponential towards 1000 K); the number densities of N2, O, O2,
 * Ar and He follow from the diffusion and eddy-mixing equations (its eqs. 33-37)
 * integrated up from their 86 km values, and H from its 500 km value with a constant
 * upward flux (eqs. 38-40) above 150 km. Density is sum n_i M_i / N_A, pressure
 * sum n_i k T. At load the equations are integrated with RK4 on a fine grid (about
 * 10,000 knots from -5 to 1000 km, 0.35 % of the local density scale height apart), from
 * which ap_us1976_solve() gives their own solution at any altitude (one RK4 step from the
 * knot below). Flights read a coarser table fitted to that solution (a few hundred knots:
 * linear temperature, cubic density and pressure; see build_flight_knots), so a step
 * costs no exp, pow or sqrt, and about what the paper's table costs. */
#include <config.h>

#include "atmos.h"
#include "model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The standard's constants (its Table 2 and section 1.2), in SI with mol, not kmol. */
#define R0 6356.766e3       /* m, the standard's effective Earth radius for H */
#define G0P 9.80665         /* m/s^2, the standard's g0 */
#define M0 28.9644e-3       /* kg/mol, sea-level mean molecular weight */
#define RSTAR 8.31432       /* J/(mol K), the standard's gas constant (8.31432e3 J/(kmol K)) */
#define NA 6.022169e23      /* 1/mol, the standard's Avogadro constant (6.022169e26 /kmol) */
#define KBOLTZ 1.380622e-23 /* J/K, the standard's Boltzmann constant */
#define Z86 86.0e3          /* m */
#define ZTOP 1000.0e3       /* m, the top of the standard */

/* The seven layers: base geopotential altitude (m'), base temperature (K), lapse rate
 * (K/m'), base pressure (Pa). These numbers are the standard's definition (its Table 4),
 * but for the base pressures above the first: the standard defines each as the layer
 * below's pressure at its top, and its table prints them to 7 digits (22632.06 Pa ...);
 * here they are that pressure to double precision, from 101325 Pa up through the layers'
 * formulas (the table's digits are within 1.8e-7 of them). With the table's digits the
 * pressure and density step at every edge by up to 1.8e-7 of themselves: a step a
 * flight's fit turns into a wiggle (its one-sided slopes at the edge straddle it) that
 * adaptive steps straddle unseen. tests/check_atmos.c checks the continuity. */
static const double layer[7][4] = {
	{ 0.0, 288.15, -6.5e-3, 101325.0 },
	{ 11.0e3, 216.65, 0.0, 22632.06397346292 },  /* Table 4: 22632.06 */
	{ 20.0e3, 216.65, 1.0e-3, 5474.888669677777 }, /* 5474.889 */
	{ 32.0e3, 228.65, 2.8e-3, 868.0186847552284 }, /* 868.0187 */
	{ 47.0e3, 270.65, 0.0, 110.9063055549662 },  /* 110.9063 */
	{ 51.0e3, 270.65, -2.8e-3, 66.93887311868745 }, /* 66.93887 */
	{ 71.0e3, 214.65, -2.0e-3, 3.956420428040738 }, /* 3.956420 */
};

/* Molecular-scale temperature and pressure at geometric altitude z < 86 km. */
static void lower(double z, double *tm, double *p)
{
	double hgp = R0 * z / (R0 + z);
	int k = 6;

	while (k > 0 && hgp < layer[k][0])
		k--;
	*tm = layer[k][1] + layer[k][2] * (hgp - layer[k][0]);
	if (layer[k][2] == 0.0)
		*p = layer[k][3] * exp(-G0P * M0 * (hgp - layer[k][0]) / (RSTAR * layer[k][1]));
	else
		*p = layer[k][3] * pow(layer[k][1] / *tm, G0P * M0 / (RSTAR * layer[k][2]));
}

/* --- above 86 km: the defining constants ------------------------------------------------
 * Species in the order N2, O, O2, Ar, He, H (AP_US1976_N2 ...). Molecular weights: the
 * standard's Table 3 (kg/mol). Number densities at 86 km and H at 500 km: section 1.4
 * (the He value is the one consistent with its tables, 7.5817e14 m^-3). Thermal-diffusion
 * factors alpha_i and the molecular-diffusion constants a_i (m^-1 s^-1), b_i: its Table 6.
 * The vertical-transport constants Q_i, U_i, W_i (and q, u, w for O below 97 km), in
 * km^-3, km, km^-3: its Table 7. K7 (m^2/s), the eddy-diffusion coefficient below 95 km,
 * and phi (m^-2 s^-1), the upward flux of H: section 1.4. These values were transcribed
 * from the standard as reproduced by independent implementations (not read off a scan). */
static const double mw[AP_US1976_NSPECIES] = { 28.0134e-3, 15.9994e-3, 31.9988e-3, 39.948e-3, 4.0026e-3,
                                                 1.00797e-3 };
static const double n86[5] = { 1.129794e20, 8.6e16, 3.030898e19, 1.351400e18, 7.5817e14 };
#define NH500 8.0e10  /* m^-3, H at 500 km */
#define PHI_H 7.2e11  /* m^-2 s^-1 */
#define K7 1.2e2      /* m^2/s */
/* indexed by species 1..4 (O, O2, Ar, He) and 5 (H) */
static const double alpha[AP_US1976_NSPECIES] = { 0, 0, 0, 0, -0.40, -0.25 };
static const double da[AP_US1976_NSPECIES] = { 0, 6.986e20, 4.863e20, 4.487e20, 1.700e21, 3.305e21 };
static const double db[AP_US1976_NSPECIES] = { 0, 0.750, 0.750, 0.870, 0.691, 0.500 };
static const double vq[5] = { 0, -5.809644e-4, 1.366212e-4, 9.434079e-5, -2.457369e-4 };
static const double vu[5] = { 0, 56.90311, 86.0, 86.0, 86.0 };
static const double vw[5] = { 0, 2.706240e-5, 8.333333e-5, 8.333333e-5, 6.666667e-4 };
#define O_Q2 -3.416248e-3 /* km^-3, O only, below 97 km */
#define O_U2 97.0         /* km */
#define O_W2 5.008765e-4  /* km^-3 */

/* The standard's kinetic temperature (K) and its gradient (K/m) above 86 km (z in m):
 * isothermal to 91 km, T = Tc + A sqrt(1 - ((z - 91) / a)^2) to 110 km, 12 K/km to
 * 120 km, then T = Tinf - (Tinf - T10) exp(-lambda xi), xi = (z - z10)(r0 + z10)/(r0 + z)
 * (its eqs. 27-32: T7 186.8673 K, Tc 263.1905 K, A -76.3232 K, a -19.9429 km, T10 360 K,
 * Tinf 1000 K, lambda 0.01875 /km). */
static double upper_temperature(double z, double *dtdz)
{
	const double zk = z / 1000.0, r0k = R0 / 1000.0;

	if (zk < 91.0) {
		*dtdz = 0;
		return 186.8673;
	}
	if (zk < 110.0) {
		double u = (zk - 91.0) / -19.9429, s = sqrt(1.0 - u * u);

		*dtdz = -(-76.3232 / -19.9429) * u / s / 1000.0;
		return 263.1905 - 76.3232 * s;
	}
	if (zk < 120.0) {
		*dtdz = 12.0e-3;
		return 240.0 + 12.0 * (zk - 110.0);
	}
	{
		double q = (r0k + 120.0) / (r0k + zk), e = exp(-0.01875 * (zk - 120.0) * q);

		*dtdz = 0.01875 * 640.0 * q * q * e / 1000.0;
		return 1000.0 - 640.0 * e;
	}
}

/* Eddy-diffusion coefficient K (m^2/s) at z (m), its eq. 35. */
static double eddy(double z)
{
	double zk = z / 1000.0;

	if (zk < 95.0)
		return K7;
	if (zk < 115.0)
		return K7 * exp(1.0 - 400.0 / (400.0 - (zk - 95.0) * (zk - 95.0)));
	return 0.0;
}

/* Vertical-transport term v_i (1/m) of species 'i' (1..4) at z (m), its eq. 37; 0 above
 * 150 km. */
static double transport(int i, double z)
{
	double zk = z / 1000.0, d, v;

	if (zk > 150.0)
		return 0.0;
	d = zk - vu[i];
	v = vq[i] * d * d * exp(-vw[i] * d * d * d);
	if (i == AP_US1976_O && zk <= O_U2) {
		d = O_U2 - zk;
		v += O_Q2 * d * d * exp(-O_W2 * d * d * d);
	}
	return v / 1000.0;
}

/* The integrated state: ln n of N2, O, O2, Ar, He; S = int_150^z M_H g / (R* T) dz; and
 * J = int_150^min(z,500) (phi / D_H) (T / T11)^(1 + alpha_H) exp(S) dz (both 0 below
 * 150 km). H follows from S and J (its eqs. 38-40 with tau = S - S(500)). */
enum { ST_S = 5, ST_J = 6, ST_N = 7 };

/* d(state)/dz at z (m). */
static void rhs(double z, const double *y, double *f)
{
	double dtdz, t = upper_temperature(z, &dtdz), g = G0P * (R0 / (R0 + z)) * (R0 / (R0 + z));
	double k = eddy(z), gr = g / (RSTAR * t), n[5], nbg, m; /* m: M of eqs. 33, 36 */
	int i;

	for (i = 0; i < 5; i++)
		n[i] = exp(y[i]);
	/* M in eqs. 33 and 36: M0 up to 100 km (mixed), M(N2) above (its section 1.4) */
	m = z <= 100.0e3 ? M0 : mw[AP_US1976_N2];
	f[0] = -dtdz / t - m * gr;
	for (i = 1; i < 5; i++) {
		double d, fi;

		/* O and O2 diffuse through N2; Ar and He through N2, O and O2 (its eq. 34) */
		nbg = i <= AP_US1976_O2 ? n[0] : n[0] + n[1] + n[2];
		d = da[i] / nbg * pow(t / 273.15, db[i]);
		fi = gr * d / (d + k) * (mw[i] + m * k / d + alpha[i] * RSTAR * dtdz / g);
		f[i] = -dtdz / t - fi - transport(i, z);
	}
	if (z < 150.0e3) {
		f[ST_S] = f[ST_J] = 0;
		return;
	}
	f[ST_S] = mw[AP_US1976_H] * gr;
	if (z > 500.0e3) {
		f[ST_J] = 0;
		return;
	}
	nbg = n[0] + n[1] + n[2] + n[3] + n[4];
	f[ST_J] = PHI_H * nbg / (da[AP_US1976_H] * pow(t / 273.15, db[AP_US1976_H])) *
	          pow(t / 999.2356, 1 + alpha[AP_US1976_H]) * exp(y[ST_S]);
}

/* One classical RK4 step of the state 'y' from z to z + h. */
static void rk4(double z, double h, double *y)
{
	double k1[ST_N], k2[ST_N], k3[ST_N], k4[ST_N], w[ST_N];
	int i;

	rhs(z, y, k1);
	for (i = 0; i < ST_N; i++)
		w[i] = y[i] + 0.5 * h * k1[i];
	rhs(z + 0.5 * h, w, k2);
	for (i = 0; i < ST_N; i++)
		w[i] = y[i] + 0.5 * h * k2[i];
	rhs(z + 0.5 * h, w, k3);
	for (i = 0; i < ST_N; i++)
		w[i] = y[i] + h * k3[i];
	rhs(z + h, w, k4);
	for (i = 0; i < ST_N; i++)
		y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* The point at z (m) from the state 'y' there; 's500' and 'j500' are S and J at 500 km
 * (needed for H at and above 150 km). */
static void point_from_state(double z, const double *y, double s500, double j500, struct ap_atmos_point *pt)
{
	double dtdz, t = upper_temperature(z, &dtdz), ntot = 0, mass = 0;
	int i;

	for (i = 0; i < 5; i++)
		pt->n[i] = exp(y[i]);
	pt->n[AP_US1976_H] = 0;
	if (z >= 150.0e3) /* eq. 39 with tau = S(z) - S(500) */
		pt->n[AP_US1976_H] = (NH500 + exp(-s500) * (j500 - y[ST_J])) * pow(999.2356 / t, 1 + alpha[AP_US1976_H]) *
		                     exp(s500 - y[ST_S]);
	for (i = 0; i < AP_US1976_NSPECIES; i++) {
		ntot += pt->n[i];
		mass += pt->n[i] * mw[i];
	}
	pt->z = z;
	pt->temp = t;
	pt->rho = mass / NA;
	pt->p = ntot * KBOLTZ * t;
	pt->sound = sqrt(AP_GAMMA * AP_R_AIR * t);
}

/* --- the table flights read --------------------------------------------------------------
 * Knots from -5 to 1000 km in bands; within a band the knots are evenly spaced, a small
 * fraction of the band's density scale height apart, so that linear interpolation is
 * within 1e-5 of the equations and a look-up is one division, not a search. The bands
 * end where the standard's functions change form (the layer bases, the M/M0 rows from 80
 * to 86 km, 91, 95, 97, 100, 110, 115, 120, 150 and 500 km), and more often higher up,
 * where the scale height grows. A flight's hint is the band: it changes at those edges
 * only, which is where the atmosphere has kinks. */
#define KNOT_FRAC 0.0035 /* knot spacing / density scale height */

static const double upper_edges_km[] = { 86, 91, 95, 97, 100, 110, 115, 120, 130, 150, 175, 200, 250,
                                         300, 400, 500, 600, 700, 800, 1000 };

/* The band edges (m), ascending, into 'e' (room for AP_US1976_MAXBAND + 1); their count. */
static size_t band_edges(double *e)
{
	size_t n = 0, k;

	e[n++] = -5000.0;
	for (k = 0; k < 7; k++) /* the layer bases at geometric altitude */
		e[n++] = R0 * layer[k][0] / (R0 - layer[k][0]);
	for (k = 0; k < 12; k++) /* 80 to 85.5 km: the rows of Table 8 (M/M0) */
		e[n++] = 80.0e3 + 500.0 * (double)k;
	for (k = 0; k < sizeof upper_edges_km / sizeof upper_edges_km[0]; k++)
		e[n++] = upper_edges_km[k] * 1000.0;
	return n;
}

/* The exact lower atmosphere at z < 86 km: density, kinetic temperature, pressure. */
static void lower_exact(const struct ap_atmos *a, double z, double *rho, double *temp, double *p)
{
	double tm, pr, ratio = 1.0;

	lower(z, &tm, &pr);
	if (z >= a->mw.x[0])
		ratio = ap_table_eval(&a->mw, 0, z, NULL);
	*rho = pr * M0 / (RSTAR * tm);
	*temp = tm * ratio;
	*p = pr;
}

/* The density scale height (m) above 86 km from the state 'y' at z, counting the
 * temperature gradient: 1 / (M g / (R* T) + |dT/dz| / T). */
static double upper_scale_height(double z, const double *y)
{
	double dtdz, t = upper_temperature(z, &dtdz), g = G0P * (R0 / (R0 + z)) * (R0 / (R0 + z));
	double n = 0, mass = 0;
	size_t i;

	for (i = 0; i < 5; i++) {
		n += exp(y[i]);
		mass += exp(y[i]) * mw[i];
	}
	return 1.0 / (mass / n * g / (RSTAR * t) + fabs(dtdz) / t);
}

/* The same below 86 km, from the exact density one metre apart. */
static double lower_scale_height(const struct ap_atmos *a, double z)
{
	double r0, r1, t, p;

	lower_exact(a, z, &r0, &t, &p);
	lower_exact(a, z + 1.0, &r1, &t, &p);
	return 1.0 / fabs(log(r1 / r0));
}

struct build {
	double *z, *col[3], *st; /* knots; density, temperature, pressure; states from 86 km */
	size_t n, cap, nst;
};

/* Room for one more knot (and state). */
static int build_grow(struct build *b)
{
	size_t cap = b->cap ? 2 * b->cap : 8192, c;
	double *p;

	if (b->n < b->cap)
		return 0;
	if (!(p = realloc(b->z, cap * sizeof *p)))
		return -1;
	b->z = p;
	for (c = 0; c < 3; c++) {
		if (!(p = realloc(b->col[c], cap * sizeof *p)))
			return -1;
		b->col[c] = p;
	}
	if (!(p = realloc(b->st, cap * ST_N * sizeof *p)))
		return -1;
	b->st = p;
	b->cap = cap;
	return 0;
}

/* Append the knot z with its values (and, from 86 km, its state 'y'). */
static int build_push(struct build *b, double z, double rho, double temp, double p, const double *y)
{
	if (build_grow(b) != 0)
		return -1;
	b->z[b->n] = z;
	b->col[0][b->n] = rho;
	b->col[1][b->n] = temp;
	b->col[2][b->n] = p;
	if (y)
		memcpy(b->st + ST_N * b->nst++, y, ST_N * sizeof *y);
	b->n++;
	return 0;
}

/* Fill band 'k' of 'a' from edge e0 to e1; the upper atmosphere's state 'y' (at e0) is
 * integrated along. The band's last knot is the next band's first (pushed by it), but
 * for the top band. */
static int build_band(struct ap_atmos *a, struct build *b, size_t k, double e0, double e1, double *y, int top)
{
	const int up = e0 >= Z86;
	double hs = up ? upper_scale_height(e0, y) : lower_scale_height(a, e0), dz, z, rho, t, p;
	size_t n = (size_t)ceil((e1 - e0) / (KNOT_FRAC * hs)), j;
	struct ap_atmos_point pt;

	if (n < 1)
		n = 1;
	dz = (e1 - e0) / (double)n;
	a->band[k].z0 = e0;
	a->band[k].dz = dz;
	a->band[k].inv_dz = 1.0 / dz;
	a->band[k].i0 = b->n;
	a->band[k].n = n;
	for (j = 0; j < n + (size_t)top; j++) {
		z = j == n ? e1 : e0 + dz * (double)j;
		if (up) {
			if (j > 0)
				rk4(z - dz, dz, y);
			if (z == 500.0e3) {
				a->s500 = y[ST_S];
				a->j500 = y[ST_J];
			}
			point_from_state(z, y, 0, 0, &pt); /* H is added once S and J at 500 km are known */
			rho = pt.rho, t = pt.temp, p = pt.p;
		} else {
			lower_exact(a, z, &rho, &t, &p);
		}
		if (build_push(b, z, rho, t, p, up ? y : NULL) != 0)
			return -1;
	}
	if (up && !top)
		rk4(e1 - dz, dz, y); /* on to the next band's first knot */
	return 0;
}

/* Integrate the equations and build 'a->fine' (knots from -5 to 1000 km: density,
 * temperature, pressure), 'a->band', 'a->ustate', and 'a->upper': the band edges alone,
 * the altitudes where the standard's functions change form (kinks), which is what a
 * flight's search for maxima inside a step looks at (flight.c, scan_interval). */
static enum ap_status build_table(struct ap_atmos *a, struct ap_diag *diag)
{
	double e[AP_US1976_MAXBAND + 1], y[ST_N];
	const double *cols[3];
	struct build b;
	struct ap_atmos_point pt;
	size_t ne = band_edges(e), k, i;
	enum ap_status st = AP_ENOMEM;

	memset(&b, 0, sizeof b);
	for (i = 0; i < 5; i++)
		y[i] = log(n86[i]);
	y[ST_S] = y[ST_J] = 0;
	a->nband = ne - 1;
	for (k = 0; k + 1 < ne; k++)
		if (build_band(a, &b, k, e[k], e[k + 1], y, k + 2 == ne) != 0)
			goto out;
	/* now that S and J at 500 km are known: hydrogen, from 150 km */
	for (k = 0; k < a->nband && a->band[k].z0 < Z86; k++)
		;
	a->k86 = a->band[k].i0;
	for (i = a->k86; i < b.n; i++) {
		point_from_state(b.z[i], b.st + (i - a->k86) * ST_N, a->s500, a->j500, &pt);
		b.col[0][i] = pt.rho;
		b.col[2][i] = pt.p;
	}
	for (i = 0; i < 3; i++)
		cols[i] = b.col[i];
	if ((st = ap_table_init(&a->fine, b.z, cols, 3, b.n, diag)) != AP_OK)
		goto out;
	a->ustate = b.st;
	b.st = NULL;
	/* the edges: reuse the first columns of 'b' (the fine table has its copy) */
	for (k = 0; k < a->nband; k++) {
		size_t j = a->band[k].i0;

		b.z[k] = b.z[j];
		for (i = 0; i < 3; i++)
			b.col[i][k] = b.col[i][j];
	}
	b.z[k] = b.z[b.n - 1];
	for (i = 0; i < 3; i++)
		b.col[i][k] = b.col[i][b.n - 1];
	st = ap_table_init(&a->upper, b.z, cols, 3, a->nband + 1, diag);
out:
	if (st == AP_ENOMEM)
		ap_diag_set(diag, AP_ENOMEM, "out of memory integrating the U.S. Standard Atmosphere 1976");
	free(b.z);
	free(b.st);
	for (i = 0; i < 3; i++)
		free(b.col[i]);
	return st;
}

/* The knot of the 1976 standard's fine table at or below 'z' (m, within -5..1000 km),
 * and in '*frac' the fraction of the way to the next (0..1); '*hint' is the band (read
 * and updated). */
static size_t fine_locate(const struct ap_atmos *a, double z, size_t *hint, double *frac)
{
	size_t k = *hint < a->nband ? *hint : 0, i;
	const struct ap_us1976_band *b;
	double u;

	while (k > 0 && z < a->band[k].z0)
		k--;
	while (k + 1 < a->nband && z >= a->band[k + 1].z0)
		k++;
	*hint = k;
	b = &a->band[k];
	u = (z - b->z0) * b->inv_dz;
	u = u > 0 ? u : 0;
	i = (size_t)u;
	if (i >= b->n)
		i = b->n - 1;
	*frac = u - (double)i;
	return i + b->i0;
}

void ap_us1976_solve(const struct ap_atmos *a, double h, struct ap_atmos_point *pt)
{
	double z = h < -5000.0 ? -5000.0 : h > ZTOP ? ZTOP : h, y[ST_N], dx, f;
	size_t i, hint = 0;
	int s;

	if (z < Z86) {
		for (s = 0; s < AP_US1976_NSPECIES; s++)
			pt->n[s] = NAN;
		pt->z = z;
		lower_exact(a, z, &pt->rho, &pt->temp, &pt->p);
		pt->sound = sqrt(AP_GAMMA * AP_R_AIR * pt->temp);
		return;
	}
	/* from the knot at or below z, one RK4 step no longer than those that built the
	 * knots, never across a band's edge */
	i = fine_locate(a, z, &hint, &f);
	memcpy(y, a->ustate + (i - a->k86) * ST_N, sizeof y);
	dx = z - a->fine.x[i];
	if (dx > 0)
		rk4(a->fine.x[i], dx, y);
	point_from_state(z, y, a->s500, a->j500, pt);
}

/* --- the knots flights read ---------------------------------------------------------------
 * The fine table above is what ap_us1976_solve starts from. Flights read a coarser one
 * (a few hundred knots): on each interval the temperature is linear (as in a table, so
 * the Mach number is as quick to get) and density and pressure are cubic Hermite, with
 * the equations' values and one-sided slopes at its ends. Intervals never straddle a
 * band edge (a kink); each is as long as keeps all three within FLIGHT_TOL of the
 * equations at test points inside it (temperature: FLIGHT_TTOL). Few knots mean a
 * flight's hint (the knot) changes rarely: each change costs the flight a search for
 * maxima inside its step. */
#define FLIGHT_TOL 7e-6   /* density and pressure */
#define FLIGHT_TTOL 4e-5  /* temperature: the issue asks 1e-5 of density; Table I's T is 1e-4 */

/* Density, temperature and pressure at z by the equations; at 86 km itself, 'left'
 * takes the lower atmosphere's values (the two definitions meet there to 1e-5). */
static void exact3(const struct ap_atmos *a, double z, double *v, int left)
{
	struct ap_atmos_point pt;

	if (left && z == Z86) {
		lower_exact(a, z, &v[0], &v[1], &v[2]);
		return;
	}
	ap_us1976_solve(a, z, &pt);
	v[0] = pt.rho;
	v[1] = pt.temp;
	v[2] = pt.p;
}

/* The knot at x0 for the interval [x0, x0 + h]: its coefficients; 1 when the interval
 * keeps within FLIGHT_TOL. */
static int fit_interval(const struct ap_atmos *a, double x0, double h, struct ap_us1976_knot *k)
{
	static const double tests[] = { 0.1, 0.25, 0.4, 0.5, 0.6, 0.75, 0.9 };
	const double d = fmin(1.0, h / 8); /* one-sided slopes inside the interval */
	double f0[3], f0a[3], f0b[3], f1[3], f1a[3], f1b[3], c[2][4];
	size_t j, q;

	exact3(a, x0, f0, 0);
	exact3(a, x0 + d, f0a, 0);
	exact3(a, x0 + 2 * d, f0b, 0);
	exact3(a, x0 + h, f1, 1);
	exact3(a, x0 + h - d, f1a, 1);
	exact3(a, x0 + h - 2 * d, f1b, 1);
	for (q = 0; q < 2; q++) { /* density (0) and pressure (2) */
		size_t col = q ? 2 : 0;
		double m0 = (-3 * f0[col] + 4 * f0a[col] - f0b[col]) / (2 * d);
		double m1 = (3 * f1[col] - 4 * f1a[col] + f1b[col]) / (2 * d), s = (f1[col] - f0[col]) / h;

		c[q][0] = f0[col];
		c[q][1] = m0;
		c[q][2] = (3 * s - 2 * m0 - m1) / h;
		c[q][3] = (m0 + m1 - 2 * s) / (h * h);
	}
	k->x = x0;
	k->t = f0[1];
	k->st = (f1[1] - f0[1]) / h;
	memcpy(k->r, c[0], sizeof k->r);
	memcpy(k->p, c[1], sizeof k->p);
	for (j = 0; j < sizeof tests / sizeof tests[0]; j++) {
		double dx = tests[j] * h, v[3], r, p, t;

		exact3(a, x0 + dx, v, 1);
		r = k->r[0] + dx * (k->r[1] + dx * (k->r[2] + dx * k->r[3]));
		p = k->p[0] + dx * (k->p[1] + dx * (k->p[2] + dx * k->p[3]));
		t = k->t + k->st * dx;
		if (fabs(r / v[0] - 1) > FLIGHT_TOL || fabs(p / v[2] - 1) > FLIGHT_TOL || fabs(t / v[1] - 1) > FLIGHT_TTOL)
			return 0;
	}
	return 1;
}

/* Build a->knot (and a->kx, their altitudes) from -5 to 1000 km. */
static enum ap_status build_flight_knots(struct ap_atmos *a, struct ap_diag *diag)
{
	size_t cap = 1024, n = 0, e;
	struct ap_us1976_knot *k = malloc(cap * sizeof *k), *k2;
	double h = 100.0, v[3];

	if (!k)
		goto nomem;
	for (e = 0; e < a->nband; e++) {
		double x0 = a->band[e].z0, x1 = e + 1 < a->nband ? a->band[e + 1].z0 : ZTOP;

		while (x0 < x1) {
			double hh = fmin(h, x1 - x0);

			if (x1 - x0 - hh < 0.3 * hh)
				hh = x1 - x0;
			if (n + 2 > cap) {
				if (!(k2 = realloc(k, 2 * cap * sizeof *k)))
					goto nomem;
				k = k2;
				cap *= 2;
			}
			if (!fit_interval(a, x0, hh, &k[n]) && hh > 1.0) {
				h = 0.6 * hh;
				continue;
			}
			k[n++].band = e;
			x0 += hh;
			if (hh >= h) /* not cut short by the band's end: try longer */
				h = 1.4 * hh;
		}
	}
	/* the top knot: constant above 1000 km */
	exact3(a, ZTOP, v, 0);
	memset(&k[n], 0, sizeof k[n]);
	k[n].x = ZTOP;
	k[n].r[0] = v[0];
	k[n].t = v[1];
	k[n].p[0] = v[2];
	k[n].band = a->nband;
	n++;
	if (!(a->kx = malloc(n * sizeof *a->kx)))
		goto nomem;
	for (e = 0; e < n; e++)
		a->kx[e] = k[e].x;
	a->knot = k;
	a->nknot = n;
	return AP_OK;
nomem:
	free(k);
	return ap_diag_set(diag, AP_ENOMEM, "out of memory building the U.S. Standard Atmosphere 1976");
}

enum ap_status ap_atmos_load_us1976(struct ap_atmos *a, const char *data_dir, struct ap_diag *diag)
{
	static const double scale[] = { 1000.0, 1.0 };
	char path[4200];
	enum ap_status st;

	memset(a, 0, sizeof *a);
	a->kind = AP_ATMOS_US1976;
	snprintf(a->path, sizeof a->path, "us1976");
	snprintf(path, sizeof path, "%s/atmosphere/us1976-molecular-weight.csv", data_dir);
	if ((st = ap_table_load_csv(&a->mw, path, 1, scale, diag)) != AP_OK)
		return st;
	if (a->mw.n != 13 || a->mw.x[0] != 80.0e3 || a->mw.x[12] != Z86)
		st = ap_diag_set(diag, AP_EDATA, "%s: expected the 13 rows of the standard's Table 8, 80 to 86 km by 0.5 km",
		                 path);
	else if ((st = build_table(a, diag)) == AP_OK)
		st = build_flight_knots(a, diag);
	if (st != AP_OK)
		ap_atmos_free(a);
	return st;
}
