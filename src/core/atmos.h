/* atmos.h: the atmosphere and drag a flight flies through.
 * An atmosphere is either a table (density, temperature and optionally pressure against
 * altitude, like the paper's), interpolated linearly or, with log interpolation, linearly
 * in log(density) and log(pressure); or the U.S. Standard Atmosphere 1976 from 0 to
 * 1000 km, entirely from the standard's definition: the seven layers below 86 km
 * (geopotential altitude, lapse rates, base pressures), above 86 km its temperature
 * profile and the diffusion equations of N2, O, O2, Ar, He and H, integrated once at load
 * into a fine table (see us1976.c). Above the top both give the top's values.
 * The drag table gives Cd against Mach number, linear and clamped. */
#ifndef AP_ATMOS_H
#define AP_ATMOS_H

#include <math.h>

#include "table.h"

/* Columns of a table atmosphere ('t'); AP_ATMOS_P only when the file has a pressure. */
enum { AP_ATMOS_RHO = 0, AP_ATMOS_TEMP = 1, AP_ATMOS_LNRHO = 2, AP_ATMOS_P = 3 };

/* The species of the 1976 standard above 86 km, in the order of ap_us1976_point.n. */
enum { AP_US1976_N2, AP_US1976_O, AP_US1976_O2, AP_US1976_AR, AP_US1976_HE, AP_US1976_H, AP_US1976_NSPECIES };

/* An atmosphere at one altitude, as `apogee atmosphere` and the report show it
 * (ap_atmos_point, ap_us1976_solve). */
struct ap_atmos_point {
	double z;                      /* geometric altitude (m) */
	double temp;                   /* temperature (K); kinetic above 86 km in the standard */
	double p;                      /* pressure (Pa) */
	double rho;                    /* density (kg/m^3) */
	double sound;                  /* speed of sound sqrt(AP_GAMMA AP_R_AIR temp) (m/s), as flights use it */
	double n[AP_US1976_NSPECIES];  /* us1976 above 86 km: number densities (m^-3); else NAN */
};

enum ap_atmos_kind { AP_ATMOS_TABLE, AP_ATMOS_US1976 };

/* A run of evenly spaced knots of the 1976 standard's table: knots i0 .. i0 + n, from
 * z0 by dz (m). */
#define AP_US1976_MAXBAND 48
struct ap_us1976_band {
	double z0, dz, inv_dz;
	size_t i0, n;
};

/* A knot of the table flights read: from x (m) to the next knot the temperature is
 * t + st dx, density and pressure cubic in dx = z - x (r[0] + r[1] dx + ...). */
struct ap_us1976_knot {
	double x, t, st, r[4], p[4];
	size_t band;   /* the band it lies in (a->band); the top knot's is a->nband */
};

struct ap_atmos {
	enum ap_atmos_kind kind;
	int log_density;     /* TABLE: interpolate log(density) (and log(pressure)) */
	int has_p;           /* TABLE: the file has a pressure column (AP_ATMOS_P) */
	struct ap_table t;   /* TABLE: x altitude (m); density, temperature, ln density[, pressure] */
	struct ap_table lnp; /* TABLE with pressure: same knots as 't'; ln pressure */
	struct ap_table fine;  /* US1976: fine knots -5..1000 km (m): density, temperature, pressure */
	struct ap_us1976_knot *knot; /* US1976: the knots flights read (us1976.c) */
	double *kx;          /* US1976: their altitudes (m), for the hunt */
	size_t nknot;
	struct ap_table upper; /* US1976: the bands' edges (the standard's kinks); the same columns */
	struct ap_us1976_band band[AP_US1976_MAXBAND]; /* US1976: evenly spaced runs of knots */
	size_t nband;
	size_t k86;          /* US1976: the knot at 86 km */
	double *ustate;      /* US1976: the integrated state at each knot from 86 km (us1976.c) */
	double s500, j500;   /* US1976: that state's hydrogen integrals at 500 km */
	struct ap_table mw;  /* US1976: M/M0 between 80 and 86 km */
	char path[4096];     /* the table's file, or the model's name */
};

struct ap_aero {
	struct ap_table cd;  /* x: Mach number; column 0: drag coefficient */
	char path[4096];
};

/* Load a table atmosphere from 'path' (CSV: altitude in km, density in kg/m^3,
 * temperature in K, and optionally a fourth column, pressure in Pa). Density must be
 * non-negative, temperature and pressure positive. */
enum ap_status ap_atmos_load(struct ap_atmos *a, const char *path, struct ap_diag *diag);

/* Load the U.S. Standard Atmosphere 1976: its M/M0 table (80-86 km) is read from
 * 'data_dir'/atmosphere/; above 86 km its equations are integrated (about a millisecond). */
enum ap_status ap_atmos_load_us1976(struct ap_atmos *a, const char *data_dir, struct ap_diag *diag);

/* Interpolate log(density) ('log' 1) or density (0) in a table atmosphere. Log needs
 * every density positive (AP_EINVAL names the row otherwise). No effect on US1976. */
enum ap_status ap_atmos_set_log_density(struct ap_atmos *a, int log, struct ap_diag *diag);

void ap_atmos_free(struct ap_atmos *a);

/* The 1976 standard at geometric altitude 'h' (m): density (kg/m^3) and kinetic
 * temperature (K); 'hint' as for tables (here: one of a few hundred knots). Pressure (Pa)
 * too when 'p' is not NULL. Between knots the temperature is linear, so the Mach number
 * costs what a table's does (within 4e-5 of the equations), and density and pressure
 * cubic (within 1e-5). Below -5 km the -5 km values, above 1000 km the 1000 km values. This
 * function can't fail. */
/* The 1976 standard 'dx' m above knot 'k' (0 below it and at the top knot): density,
 * temperature and (when 'p' is not NULL) pressure from the knot's polynomials. The one
 * arithmetic of ap_us1976_eval and of the flights' held knot (flight_model.h). */
static inline void ap_us1976_at_knot(const struct ap_us1976_knot *k, double dx, double *rho, double *temp,
                                     double *p)
{
	*temp = k->t + k->st * dx;
	*rho = k->r[0] + dx * (k->r[1] + dx * (k->r[2] + dx * k->r[3]));
	if (p)
		*p = k->p[0] + dx * (k->p[1] + dx * (k->p[2] + dx * k->p[3]));
}

static inline void ap_us1976_eval(const struct ap_atmos *a, double h, size_t *hint, double *rho, double *temp,
                                  double *p)
{
	const double *xs = a->kx;
	size_t i = *hint < a->nknot ? *hint : 0;
	const struct ap_us1976_knot *k;
	double dx;

	if (h < xs[i]) {
		while (i > 0 && h < xs[i])
			i--;
	} else {
		while (i + 1 < a->nknot && h >= xs[i + 1])
			i++;
	}
	*hint = i;
	k = &a->knot[i];
	dx = h - k->x;
	dx = dx > 0 ? (i + 1 < a->nknot ? dx : 0) : 0;
	ap_us1976_at_knot(k, dx, rho, temp, p);
}

/* The 1976 standard at 'h' (m, clamped to -5..1000 km) from its equations, with the
 * species' number densities above 86 km: one integration step from the knot below 'h'.
 * For output and tests, not for flights (ap_us1976_eval is the fast one). 'a' must be a
 * loaded us1976 atmosphere. This function can't fail. */
void ap_us1976_solve(const struct ap_atmos *a, double h, struct ap_atmos_point *pt);

/* 'a' at altitude 'h' (m) for output: a table as flights interpolate it (pressure from
 * its column, else rho R T), the 1976 standard from its equations (ap_us1976_solve);
 * 'hint' as for ap_atmos_eval. This function can't fail. */
void ap_atmos_point(const struct ap_atmos *a, double h, size_t *hint, struct ap_atmos_point *pt);

/* Does the atmosphere's slope jump between the places of hints 'i' and 'j' (from
 * ap_atmos_eval)? A table's does at every knot; the 1976 standard's only at its bands'
 * edges (its knots in between join smoothly: within the 1e-5 of its fit). */
static inline int ap_atmos_kinked(const struct ap_atmos *a, size_t i, size_t j)
{
	return a->kind == AP_ATMOS_US1976 ? a->knot[i].band != a->knot[j].band : i != j;
}

/* Density (kg/m^3) and temperature (K) at altitude 'h' (m). */
static inline void ap_atmos_eval(const struct ap_atmos *a, double h, size_t *hint, double *rho, double *temp)
{
	size_t i;
	double dx;

	if (a->kind == AP_ATMOS_US1976) {
		ap_us1976_eval(a, h, hint, rho, temp, NULL);
		return;
	}
	i = ap_table_locate(&a->t, h, hint, &dx);
	*temp = ap_table_at(&a->t, AP_ATMOS_TEMP, i, dx);
	*rho = a->log_density ? exp(ap_table_at(&a->t, AP_ATMOS_LNRHO, i, dx))
	                      : ap_table_at(&a->t, AP_ATMOS_RHO, i, dx);
}

/* Density (kg/m^3), temperature (K) and pressure (Pa) at altitude 'h' (m). A table's
 * pressure is its pressure column when it has one, else rho R T (AP_R_AIR). */
void ap_atmos_eval_p(const struct ap_atmos *a, double h, size_t *hint, double *rho, double *temp, double *p);

/* ap_atmos_eval_p from row (a table's) or knot (the 1976 standard's) 'i' at 'h', without
 * locating 'h': below the row's start its values there, past its end the row's
 * polynomials extended (the last row constant). A flight's step that ends on a knot
 * flies the segment it comes from this way throughout (flight.c, holds_pin). */
void ap_atmos_eval_p_at(const struct ap_atmos *a, double h, size_t i, double *rho, double *temp, double *p);

/* Load 'path' (CSV: Mach number, Cd); the first Mach must be 0 and Cd non-negative. */
enum ap_status ap_aero_load(struct ap_aero *a, const char *path, struct ap_diag *diag);

/* A drag table with the constant drag coefficient 'cd' (finite, >= 0) at every Mach
 * number (a [body]'s cd), for flights that read any table: two rows, Mach 0 and 1e6, both
 * 'cd', so the slope is exactly 0 and an interpolated or clamped look-up gives exactly
 * 'cd'. Its path is "constant Cd <cd>". AP_EINVAL for a bad 'cd', AP_ENOMEM; on error 'a'
 * holds nothing (safe to free). Free it with ap_aero_free. */
enum ap_status ap_aero_constant(struct ap_aero *a, double cd, struct ap_diag *diag);
void ap_aero_free(struct ap_aero *a);

#endif
