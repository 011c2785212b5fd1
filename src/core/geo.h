/* geo.h: the geometry of a flight over a spherical, rotating planet: launch states, the
 * local frame and the ground-relative quantities of an inertial state, great-circle
 * distance, the osculating two-body orbit, gravity (inverse square plus J2) and thrust
 * directions. Pure math: no I/O, no allocation, no knowledge of rockets.
 *
 * Frames. ECI (Earth-centred inertial) and ECEF (Earth-fixed: x through latitude 0
 * longitude 0, z through the north pole) coincide at t = 0; the planet turns about +z at
 * 'rotation_rad_s', so at time t an ECEF vector is the ECI one turned back by omega t
 * about z, and the Earth-fixed longitude of a point is its inertial longitude minus
 * omega t. Latitudes are geocentric (the planet is a sphere). All vectors here are ECI
 * components, all units SI, all angles radians unless a name says _deg. */
#ifndef AP_GEO_H
#define AP_GEO_H

#include <math.h>

struct ap_planet {
	double radius_m;        /* mean radius of the sphere (m) */
	double mu_m3_s2;        /* gravitational parameter G M (m^3/s^2) */
	double rotation_rad_s;  /* rotation rate about +z (rad/s); 0 = not turning */
	double j2;              /* second zonal harmonic (dimensionless); 0 = off */
};

/* The paper's planet: radius AP_RE = 6371.00e3 m, mu = AP_G0 R^2 with AP_G0 = 9.820 m/s^2
 * (so gravity at the surface is the paper's g), not rotating, no J2. */
void ap_planet_default(struct ap_planet *p);

/* The state at launch. From a latitude 'lat' and Earth-fixed longitude 'lon' (rad), an
 * altitude 'alt' above the sphere (m), a ground-relative 'speed' (m/s), a flight-path
 * angle 'fpa' (rad above the local horizontal; pi/2 is straight up) and a 'heading' (rad
 * from north, clockwise; pi/2 is east), the ECI position 'r' (m) and inertial velocity
 * 'v' (m/s) at time 't' (s): the Earth-fixed point turned by omega t, and the velocity
 * the ground-relative one plus omega x r. At a pole (lat = +-pi/2) 'lon' still names the
 * meridian that 'heading' is measured from (north is the direction along that meridian
 * over the pole). This function can't fail. */
void ap_geo_launch_state(const struct ap_planet *p, double t, double lat, double lon, double alt,
                         double speed, double fpa, double heading, double r[3], double v[3]);

/* What an ECI state means over the turning planet (ap_geo_state). */
struct ap_geo_state {
	double r_m, altitude_m;       /* distance from the centre; above the sphere (m) */
	double latitude, longitude;   /* geocentric (rad); longitude Earth-fixed, in (-pi, pi] */
	double v_inertial_mps;        /* |v| (m/s) */
	double v_ground[3];           /* ground-relative velocity v - omega x r, ECI components (m/s) */
	double v_ground_mps;          /* its magnitude (m/s) */
	double v_air[3], v_air_mps;   /* air-relative velocity: ground-relative minus the wind (m/s) */
	double vertical_speed_mps;    /* radial component of v_ground (equal to that of v) */
	double flight_path_angle;     /* of v_ground: elevation above the local horizontal, [-pi/2, pi/2] */
	double heading;               /* of v_ground: from north clockwise, in [0, 2 pi) */
	double up[3], east[3], north[3]; /* local unit vectors, ECI components */
};

/* Fill 's' from the ECI position 'r' (m, nonzero) and velocity 'v' (m/s) at time 't' (s)
 * with a horizontal wind of 'wind_e' east and 'wind_n' north (m/s, the air's motion over
 * the ground; 0, 0 for still air). Conventions where an angle is undefined, so nothing is
 * NaN: at a pole (r on the z axis) the longitude is 0 and east and north are those of the
 * meridian 0 (at the north pole north points along ECEF -x, at the south pole along +x;
 * east along ECEF +y at both). With no horizontal ground speed the heading is 0, and the
 * flight-path angle is +pi/2 climbing, -pi/2 sinking and 0 at rest. At r = 0 the frame
 * is that of the north pole. This function can't fail. */
void ap_geo_state(const struct ap_planet *p, double t, const double r[3], const double v[3],
                  double wind_e, double wind_n, struct ap_geo_state *s);

/* Great-circle distance along the sphere of radius p->radius_m (m) between the points
 * ('lat0', 'lon0') and ('lat1', 'lon1') (rad). The haversine formula, with the cosine
 * half of its atan2 computed from the antipode's haversine instead of 1 - a, so that it is
 * accurate to rounding from coincident points to antipodal ones. */
double ap_geo_downrange(const struct ap_planet *p, double lat0, double lon0, double lat1, double lon1);

/* The osculating two-body orbit of an ECI state (ap_orbit_from_state). */
struct ap_orbit {
	double sma_m;            /* semi-major axis (m); INFINITY parabolic, negative hyperbolic */
	double eccentricity;     /* 0 circular, 1 parabolic or radial, > 1 hyperbolic */
	double inclination_rad;  /* angle of r x v from +z, [0, pi]; 0 when r x v = 0 */
	double perigee_alt_m;    /* closest radius minus the planet's radius (m) */
	double apogee_alt_m;     /* farthest radius minus the planet's radius (m); INFINITY unbound */
	double energy_j_kg;      /* specific orbital energy v^2/2 - mu/r (J/kg) */
	double h_m2_s;           /* specific angular momentum |r x v| (m^2/s) */
};

/* The orbit through ECI 'r' (m, nonzero) with inertial velocity 'v' (m/s) under mu.
 * An orbit whose energy is within 1e-12 mu/r of zero is taken as parabolic (e = 1, sma
 * and apogee INFINITY): its apogee would be beyond 1e12 radii, and the energy's own
 * rounding is of that order. A radial (h = 0) bound state has e = 1, perigee at the centre
 * (altitude -radius) and its finite apogee 2 sma, where it stops and falls back; the
 * apogee is INFINITY exactly when the energy is not negative. This function can't fail. */
void ap_orbit_from_state(const struct ap_planet *p, const double r[3], const double v[3], struct ap_orbit *o);

/* Gravitational acceleration 'g' (m/s^2) at ECI 'r' (m, nonzero): -mu r/|r|^3, plus, when
 * p->j2 != 0, the J2 term of the potential -mu/r [1 - J2 (R/r)^2 P2(z/r)] with z along
 * the rotation axis. */
void ap_geo_gravity(const struct ap_planet *p, const double r[3], double g[3]);

/* The unit vector 'd' at 'elevation' above the local horizontal (rad) and 'azimuth' from
 * north, clockwise (rad), in the local frame of 's' (ECI components). */
void ap_geo_direction(const struct ap_geo_state *s, double elevation, double azimuth, double d[3]);

/* Small vector helpers (3 components). */
static inline double ap_vec_dot(const double a[3], const double b[3])
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline double ap_vec_norm(const double a[3])
{
	return sqrt(ap_vec_dot(a, a));
}

/* 'c' = 'a' x 'b'; 'c' may not alias 'a' or 'b'. */
static inline void ap_vec_cross(const double a[3], const double b[3], double c[3])
{
	c[0] = a[1] * b[2] - a[2] * b[1];
	c[1] = a[2] * b[0] - a[0] * b[2];
	c[2] = a[0] * b[1] - a[1] * b[0];
}

#endif
