/* geo.c: the spherical rotating planet's geometry (geo.h): frames, ground-relative
 * quantities, great-circle distance, osculating orbits and gravity. */
#include <config.h>

#include <math.h>

#include "geo.h"
#include "model.h"

void ap_planet_default(struct ap_planet *p)
{
	p->radius_m = AP_RE;
	p->mu_m3_s2 = AP_G0 * AP_RE * AP_RE;
	p->rotation_rad_s = 0;
	p->j2 = 0;
}

/* The local frame at geocentric latitude phi and inertial longitude lam, from their sines
 * and cosines: up radial, east along +z x up, north = up x east. Written from the
 * sines and cosines so that a pole (cphi = 0) needs no special case once lam is chosen. */
static void local_frame(double sphi, double cphi, double slam, double clam,
                        double up[3], double east[3], double north[3])
{
	up[0] = cphi * clam;
	up[1] = cphi * slam;
	up[2] = sphi;
	east[0] = -slam;
	east[1] = clam;
	east[2] = 0;
	north[0] = -sphi * clam;
	north[1] = -sphi * slam;
	north[2] = cphi;
}

/* 'w' = omega x 'r' for the rotation omega about +z (m/s). */
static void spin(const struct ap_planet *p, const double r[3], double w[3])
{
	w[0] = -p->rotation_rad_s * r[1];
	w[1] = p->rotation_rad_s * r[0];
	w[2] = 0;
}

void ap_geo_launch_state(const struct ap_planet *p, double t, double lat, double lon, double alt,
                         double speed, double fpa, double heading, double r[3], double v[3])
{
	double up[3], east[3], north[3], w[3];
	double lam = lon + p->rotation_rad_s * t;  /* inertial longitude */
	double rad = p->radius_m + alt;
	double vh = speed * cos(fpa), vu = speed * sin(fpa);
	double ve = vh * sin(heading), vn = vh * cos(heading);
	int i;

	local_frame(sin(lat), cos(lat), sin(lam), cos(lam), up, east, north);
	for (i = 0; i < 3; i++)
		r[i] = rad * up[i];
	spin(p, r, w);
	for (i = 0; i < 3; i++)
		v[i] = ve * east[i] + vn * north[i] + vu * up[i] + w[i];
}

/* (-pi, pi]: atan2 gives -pi for y = -0, and subtracting omega t can leave the range. */
static double wrap_pi(double a)
{
	a = remainder(a, 2 * M_PI);  /* [-pi, pi] */
	return a <= -M_PI ? a + 2 * M_PI : a;
}

/* The latitude, Earth-fixed longitude and local frame of the nonzero position 'r' at
 * time 't'; the pole and centre conventions are geo.h's. */
static void locate(const struct ap_planet *p, double t, const double r[3], struct ap_geo_state *s)
{
	double rho = hypot(r[0], r[1]);  /* distance from the axis */
	double theta = p->rotation_rad_s * t;
	double sphi, cphi, slam, clam;

	s->r_m = ap_vec_norm(r);
	s->altitude_m = s->r_m - p->radius_m;
	s->latitude = atan2(r[2], rho);
	if (rho > 0) {
		slam = r[1] / rho;
		clam = r[0] / rho;
		s->longitude = wrap_pi(atan2(r[1], r[0]) - theta);
	} else {
		/* On the axis: the meridian 0, which is at inertial longitude omega t. */
		slam = sin(theta);
		clam = cos(theta);
		s->longitude = 0;
	}
	if (s->r_m > 0) {
		sphi = r[2] / s->r_m;
		cphi = rho / s->r_m;
	} else {
		sphi = 1;
		cphi = 0;
		s->latitude = M_PI / 2;
	}
	local_frame(sphi, cphi, slam, clam, s->up, s->east, s->north);
}

void ap_geo_state(const struct ap_planet *p, double t, const double r[3], const double v[3],
                  double wind_e, double wind_n, struct ap_geo_state *s)
{
	double w[3], ve, vn, vh;
	int i;

	locate(p, t, r, s);
	spin(p, r, w);
	for (i = 0; i < 3; i++) {
		s->v_ground[i] = v[i] - w[i];
		s->v_air[i] = s->v_ground[i] - wind_e * s->east[i] - wind_n * s->north[i];
	}
	s->v_inertial_mps = ap_vec_norm(v);
	s->v_ground_mps = ap_vec_norm(s->v_ground);
	s->v_air_mps = ap_vec_norm(s->v_air);

	ve = ap_vec_dot(s->v_ground, s->east);
	vn = ap_vec_dot(s->v_ground, s->north);
	vh = hypot(ve, vn);
	s->vertical_speed_mps = ap_vec_dot(s->v_ground, s->up);
	/* atan2(+-0, 0) is +-0: at rest the angle is 0, straight up or down +-pi/2. */
	s->flight_path_angle = atan2(s->vertical_speed_mps, vh);
	/* With no horizontal speed atan2 would give 0, -0 or pi by the signs of the zeros. */
	s->heading = vh > 0 ? atan2(ve, vn) : 0;
	if (s->heading < 0)
		s->heading += 2 * M_PI;
	if (s->heading >= 2 * M_PI)  /* -tiny + 2 pi rounds to 2 pi */
		s->heading = 0;
}

double ap_geo_downrange(const struct ap_planet *p, double lat0, double lon0, double lat1, double lon1)
{
	double dlon = lon1 - lon0;
	double c01 = cos(lat0) * cos(lat1);
	double sd = sin((lat1 - lat0) / 2), ss = sin((lat1 + lat0) / 2);
	double sl = sin(dlon / 2), cl = cos(dlon / 2);
	/* hav(d) and hav(pi - d), each without cancellation: the second is the haversine to
	 * the antipode of point 1, so the two add up to 1 and atan2 takes whichever is small
	 * at full precision. */
	double a = sd * sd + c01 * sl * sl;
	double b = ss * ss + c01 * cl * cl;

	return p->radius_m * 2 * atan2(sqrt(a), sqrt(b));
}

/* The eccentricity vector ((v^2 - mu/r) r - (r.v) v)/mu: its length, which stays
 * accurate near a circle where sqrt(1 + 2 E h^2/mu^2) would cancel. */
static double eccentricity(double mu, const double r[3], const double v[3], double rn)
{
	double k = ap_vec_dot(v, v) - mu / rn, rv = ap_vec_dot(r, v), e[3];
	int i;

	for (i = 0; i < 3; i++)
		e[i] = (k * r[i] - rv * v[i]) / mu;
	return ap_vec_norm(e);
}

void ap_orbit_from_state(const struct ap_planet *p, const double r[3], const double v[3], struct ap_orbit *o)
{
	double mu = p->mu_m3_s2, rn = ap_vec_norm(r), hv[3], slr, rp;

	ap_vec_cross(r, v, hv);
	o->h_m2_s = ap_vec_norm(hv);
	o->energy_j_kg = ap_vec_dot(v, v) / 2 - mu / rn;
	o->eccentricity = eccentricity(mu, r, v, rn);
	/* atan2 rather than acos(hz/h): accurate near 0 and pi, and 0 for h = 0. */
	o->inclination_rad = atan2(hypot(hv[0], hv[1]), hv[2]);

	slr = o->h_m2_s * o->h_m2_s / mu;  /* semi-latus rectum p = h^2/mu, fine for every conic */
	if (fabs(o->energy_j_kg) <= 1e-12 * mu / rn) {
		o->eccentricity = 1;
		o->sma_m = INFINITY;
	} else {
		o->sma_m = -mu / (2 * o->energy_j_kg);
	}
	rp = slr / (1 + o->eccentricity);
	o->perigee_alt_m = rp - p->radius_m;
	/* a (1 + e) = 2 a - r_p: the far end of a bound conic, the radial one's included. */
	if (o->energy_j_kg < 0 && isfinite(o->sma_m))
		o->apogee_alt_m = 2 * o->sma_m - rp - p->radius_m;
	else
		o->apogee_alt_m = INFINITY;
}

void ap_geo_gravity(const struct ap_planet *p, const double r[3], double g[3])
{
	double r2 = ap_vec_dot(r, r), rn = sqrt(r2);
	double k = -p->mu_m3_s2 / (r2 * rn);  /* -mu / r^3 */
	double fxy = 1, fz = 1;

	if (p->j2 != 0) {
		/* Minus the gradient of the J2 part of the potential, mu J2 R^2 (3 z^2/r^2 - 1)
		 * / (2 r^3): at the equator it pulls harder, at the poles less. */
		double q = 1.5 * p->j2 * p->radius_m * p->radius_m / r2, z2 = r[2] * r[2] / r2;

		fxy = 1 + q * (1 - 5 * z2);
		fz = 1 + q * (3 - 5 * z2);
	}
	g[0] = k * fxy * r[0];
	g[1] = k * fxy * r[1];
	g[2] = k * fz * r[2];
}

void ap_geo_direction(const struct ap_geo_state *s, double elevation, double azimuth, double d[3])
{
	double ch = cos(elevation), se = sin(elevation);
	double ce = ch * sin(azimuth), cn = ch * cos(azimuth);
	int i;

	for (i = 0; i < 3; i++)
		d[i] = ce * s->east[i] + cn * s->north[i] + se * s->up[i];
}
