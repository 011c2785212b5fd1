/* check_geo.c: the spherical rotating planet (geo.h): launch states and their inverse,
 * the local frame at the poles and at rest, great-circle distances, osculating orbits,
 * gravity with J2 and thrust directions. Expected values are closed forms worked out in
 * the comments, or a haversine done by hand (to 40 digits, outside the program). */
#include <config.h>

#include <math.h>

#include "geo.h"
#include "testutil.h"

#define R_M      6371.00e3       /* the paper's radius (m) */
#define MU       (9.820 * R_M * R_M) /* the paper's mu = g R^2 (m^3/s^2) */
#define OMEGA    7.2921150e-5    /* the Earth's sidereal rotation rate (rad/s, IERS) */
#define J2_EARTH 1.08262668e-3   /* the Earth's J2 (EGM96) */

static struct ap_planet still(void)
{
	struct ap_planet p = { R_M, MU, 0, 0 };

	return p;
}

static struct ap_planet turning(void)
{
	struct ap_planet p = { R_M, MU, OMEGA, 0 };

	return p;
}

/* A reproducible uniform number in [lo, hi) (xorshift64*). */
static double urand(unsigned long long *s, double lo, double hi)
{
	*s ^= *s >> 12;
	*s ^= *s << 25;
	*s ^= *s >> 27;
	return lo + (hi - lo) * (double)((*s * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
}

/* 'a' - 'b' as an angle, in [-pi, pi]. */
static double angle_diff(double a, double b)
{
	return remainder(a - b, 2 * M_PI);
}

#define assert_vec(got, x, y, z, tol) do { \
	tu_assert_abs((got)[0], (x), (tol)); \
	tu_assert_abs((got)[1], (y), (tol)); \
	tu_assert_abs((got)[2], (z), (tol)); \
} while (0)

/* Every field of 's' is a number (not NaN, not infinite). */
static int state_finite(const struct ap_geo_state *s)
{
	const double v[] = { s->r_m, s->altitude_m, s->latitude, s->longitude, s->v_inertial_mps,
		             s->v_ground_mps, s->v_air_mps, s->vertical_speed_mps, s->flight_path_angle,
		             s->heading };
	const double *vec[] = { s->v_ground, s->v_air, s->up, s->east, s->north };
	size_t i, j;

	for (i = 0; i < sizeof v / sizeof v[0]; i++)
		if (!isfinite(v[i]))
			return 0;
	for (i = 0; i < sizeof vec / sizeof vec[0]; i++)
		for (j = 0; j < 3; j++)
			if (!isfinite(vec[i][j]))
				return 0;
	return 1;
}

/* up, east, north: unit, orthogonal, and east x north = up (a right-handed frame). */
static void assert_frame(const struct ap_geo_state *s)
{
	double c[3];

	tu_assert_abs(ap_vec_norm(s->up), 1, 1e-15);
	tu_assert_abs(ap_vec_norm(s->east), 1, 1e-15);
	tu_assert_abs(ap_vec_norm(s->north), 1, 1e-15);
	tu_assert_abs(ap_vec_dot(s->up, s->east), 0, 1e-15);
	tu_assert_abs(ap_vec_dot(s->up, s->north), 0, 1e-15);
	tu_assert_abs(ap_vec_dot(s->east, s->north), 0, 1e-15);
	ap_vec_cross(s->east, s->north, c);
	assert_vec(c, s->up[0], s->up[1], s->up[2], 1e-15);
}

START_TEST(test_planet_default)
{
	struct ap_planet p;

	ap_planet_default(&p);
	ck_assert(p.radius_m == 6371.00e3);
	/* 9.820 x 6371000^2 = 9.820 x 4.0589641e13 = 3.9859027462e14 */
	tu_assert_rel(p.mu_m3_s2, 3.9859027462e14, 1e-15);
	tu_assert_rel(p.mu_m3_s2 / (p.radius_m * p.radius_m), 9.820, 1e-15);
	ck_assert(p.rotation_rad_s == 0);
	ck_assert(p.j2 == 0);
}
END_TEST

/* At rest on the ground at the equator the inertial velocity is omega x r: omega R
 * (= 464.58 m/s) due east; at latitude phi omega R cos(phi). */
START_TEST(test_launch_at_rest)
{
	struct ap_planet p = turning();
	double r[3], v[3], th;

	ap_geo_launch_state(&p, 0, 0, 0, 0, 0, 0, 0, r, v);
	assert_vec(r, R_M, 0, 0, 1e-9);
	assert_vec(v, 0, OMEGA * R_M, 0, 1e-12);
	tu_assert_rel(ap_vec_norm(v), 464.58064665, 1e-10);

	/* Six hours on, the meridian 0 is at inertial longitude omega t: the point and east
	 * there are (cos, sin, 0) R and (-sin, cos, 0). */
	th = OMEGA * 21600;
	ap_geo_launch_state(&p, 21600, 0, 0, 0, 0, 0, 0, r, v);
	assert_vec(r, R_M * cos(th), R_M * sin(th), 0, 1e-8);
	assert_vec(v, -OMEGA * R_M * sin(th), OMEGA * R_M * cos(th), 0, 1e-11);

	/* Latitude 60 degrees, 1 km up: (R + 1000) omega cos 60 = (R + 1000) omega / 2. */
	ap_geo_launch_state(&p, 0, M_PI / 3, 0, 1000, 0, 0, 0, r, v);
	assert_vec(v, 0, (R_M + 1000) * OMEGA / 2, 0, 1e-11);
}
END_TEST

/* On a still planet at (0, 0): up is +x, east +y, north +z, so each direction of flight
 * lands on one axis. */
START_TEST(test_launch_directions)
{
	struct ap_planet p = still();
	double r[3], v[3];

	ap_geo_launch_state(&p, 0, 0, 0, 500, 100, M_PI / 2, 0, r, v);
	assert_vec(r, R_M + 500, 0, 0, 1e-9);
	assert_vec(v, 100, 0, 0, 1e-12);
	ap_geo_launch_state(&p, 0, 0, 0, 0, 100, 0, 0, r, v);
	assert_vec(v, 0, 0, 100, 1e-12);
	ap_geo_launch_state(&p, 0, 0, 0, 0, 100, 0, M_PI / 2, r, v);
	assert_vec(v, 0, 100, 0, 1e-12);
	/* 30 degrees up, heading south-west (225 degrees): up 50, horizontal 50 sqrt 3
	 * split evenly into -east and -north. */
	ap_geo_launch_state(&p, 0, 0, 0, 0, 100, M_PI / 6, 5 * M_PI / 4, r, v);
	assert_vec(v, 50, -50 * sqrt(3) / sqrt(2), -50 * sqrt(3) / sqrt(2), 1e-12);
	/* At longitude 90 degrees up is +y and east -x. */
	ap_geo_launch_state(&p, 0, 0, M_PI / 2, 0, 100, 0, M_PI / 2, r, v);
	assert_vec(r, 0, R_M, 0, 1e-9);
	assert_vec(v, -100, 0, 0, 1e-12);
}
END_TEST

/* launch_state then geo_state gives back what went in, on a turning planet at many
 * times: latitude, longitude, altitude, ground speed, flight-path angle, heading. */
START_TEST(test_round_trip)
{
	struct ap_planet p = turning();
	unsigned long long seed = 0x9e3779b97f4a7c15ULL;
	int k;

	for (k = 0; k < 5000; k++) {
		double t = k % 5 == 0 ? 0 : urand(&seed, 0, 2e5);
		double lat = urand(&seed, -1.55, 1.55), lon = urand(&seed, -M_PI, M_PI);
		double alt = urand(&seed, -400, 800e3), speed = urand(&seed, 1, 11000);
		double fpa = urand(&seed, -1.45, 1.45), heading = urand(&seed, 0, 2 * M_PI);
		double r[3], v[3];
		struct ap_geo_state s;

		ap_geo_launch_state(&p, t, lat, lon, alt, speed, fpa, heading, r, v);
		ap_geo_state(&p, t, r, v, 0, 0, &s);
		tu_assert_abs(s.latitude, lat, 1e-14);
		tu_assert_abs(angle_diff(s.longitude, lon), 0, 1e-12);
		ck_assert(s.longitude > -M_PI && s.longitude <= M_PI);
		tu_assert_abs(s.altitude_m, alt, 1e-7);
		tu_assert_abs(s.r_m, R_M + alt, 1e-7);
		tu_assert_rel(s.v_ground_mps, speed, 1e-12);
		tu_assert_abs(s.flight_path_angle, fpa, 1e-11);
		tu_assert_abs(angle_diff(s.heading, heading), 0, 1e-10);
		ck_assert(s.heading >= 0 && s.heading < 2 * M_PI);
		/* the radial part of v is that of the ground-relative velocity */
		tu_assert_abs(s.vertical_speed_mps, speed * sin(fpa), 1e-9);
		tu_assert_abs(ap_vec_dot(v, s.up), speed * sin(fpa), 1e-9);
		tu_assert_rel(s.v_inertial_mps, ap_vec_norm(v), 1e-15);
		/* no wind: the air moves with the ground */
		assert_vec(s.v_air, s.v_ground[0], s.v_ground[1], s.v_ground[2], 0);
		assert_frame(&s);
	}
}
END_TEST

/* A point still in inertial space at the equator: the ground runs east under it, so
 * relative to the ground it moves west (heading 3 pi/2) at omega R, level. */
START_TEST(test_state_inertially_still)
{
	struct ap_planet p = turning();
	double r[3] = { R_M, 0, 0 }, v[3] = { 0, 0, 0 };
	struct ap_geo_state s;

	ap_geo_state(&p, 0, r, v, 0, 0, &s);
	tu_assert_rel(s.v_ground_mps, OMEGA * R_M, 1e-15);
	tu_assert_abs(s.heading, 3 * M_PI / 2, 1e-15);
	tu_assert_abs(s.flight_path_angle, 0, 1e-15);
	ck_assert(s.v_inertial_mps == 0);
	assert_vec(s.up, 1, 0, 0, 0);
	assert_vec(s.east, 0, 1, 0, 0);
	assert_vec(s.north, 0, 0, 1, 0);
}
END_TEST

/* Longitudes: a quarter turn after t = 0 the point at inertial longitude 90 degrees is
 * over the meridian 0; inertial longitude 180 is Earth-fixed 180 at t = 0 (never -180,
 * even from y = -0), and at a quarter turn it is 90. */
START_TEST(test_state_longitude)
{
	struct ap_planet p = turning();
	double quarter = M_PI / 2 / OMEGA, v[3] = { 0, 0, 0 };
	double r1[3] = { 0, R_M, 0 }, r2[3] = { -R_M, -0.0, 0 }, r3[3] = { -R_M, 0, 0 };
	struct ap_geo_state s;

	ap_geo_state(&p, quarter, r1, v, 0, 0, &s);
	tu_assert_abs(s.longitude, 0, 1e-15);
	ap_geo_state(&p, 0, r2, v, 0, 0, &s);
	ck_assert(s.longitude == M_PI);
	ap_geo_state(&p, 0, r3, v, 0, 0, &s);
	ck_assert(s.longitude == M_PI);
	ap_geo_state(&p, quarter, r3, v, 0, 0, &s);
	tu_assert_abs(s.longitude, M_PI / 2, 1e-15);
	/* three quarters: 180 - 270 = -90 */
	ap_geo_state(&p, 3 * quarter, r3, v, 0, 0, &s);
	tu_assert_abs(s.longitude, -M_PI / 2, 1e-15);
}
END_TEST

/* At rest on the ground: heading 0, flight-path angle 0, and the air-relative
 * velocity is minus the wind. Straight up and down: +-pi/2, heading 0. */
START_TEST(test_state_at_rest_and_vertical)
{
	struct ap_planet p = turning();
	double r[3], v[3];
	struct ap_geo_state s;

	ap_geo_launch_state(&p, 100, 0.6, -1.2, 0, 0, 0, 0, r, v);
	ap_geo_state(&p, 100, r, v, 10, -5, &s);
	ck_assert(s.v_ground_mps == 0);
	ck_assert(s.heading == 0);
	ck_assert(s.flight_path_angle == 0);
	ck_assert(s.vertical_speed_mps == 0);
	/* 10 m/s east and 5 m/s south of wind: the air goes past at sqrt(125) m/s */
	tu_assert_rel(s.v_air_mps, sqrt(125), 1e-15);
	tu_assert_abs(ap_vec_dot(s.v_air, s.east), -10, 1e-14);
	tu_assert_abs(ap_vec_dot(s.v_air, s.north), 5, 1e-14);
	tu_assert_abs(ap_vec_dot(s.v_air, s.up), 0, 1e-14);

	/* Still planet, on the x axis: v along +x is straight up, along -x straight down. */
	{
		struct ap_planet q = still();
		double r0[3] = { R_M, 0, 0 }, up[3] = { 30, 0, 0 }, down[3] = { -30, 0, 0 };

		ap_geo_state(&q, 0, r0, up, 0, 0, &s);
		ck_assert(s.flight_path_angle == M_PI / 2);
		ck_assert(s.heading == 0);
		tu_assert_abs(s.vertical_speed_mps, 30, 0);
		ap_geo_state(&q, 0, r0, down, 0, 0, &s);
		ck_assert(s.flight_path_angle == -M_PI / 2);
		ck_assert(s.heading == 0);
		tu_assert_abs(s.vertical_speed_mps, -30, 0);
	}
}
END_TEST

/* On the axis: latitude +-pi/2, longitude 0, the frame of the meridian 0 (which is at
 * inertial longitude omega t): north pole north = -(cos, sin, 0) of omega t, south pole
 * +(cos, sin, 0); east (-sin, cos, 0) at both. Nothing NaN, frame orthonormal. */
START_TEST(test_state_poles)
{
	struct ap_planet p = turning();
	double t = 1000, th = OMEGA * t, c = cos(th), sn = sin(th);
	double rn[3] = { 0, 0, R_M + 1000 }, rs[3] = { 0, 0, -R_M }, v[3] = { 1, 2, 3 };
	struct ap_geo_state s;

	ap_geo_state(&p, t, rn, v, 3, 4, &s);
	ck_assert(state_finite(&s));
	ck_assert(s.latitude == M_PI / 2);
	ck_assert(s.longitude == 0);
	tu_assert_abs(s.altitude_m, 1000, 1e-9);
	assert_vec(s.up, 0, 0, 1, 1e-15);
	assert_vec(s.north, -c, -sn, 0, 1e-15);
	assert_vec(s.east, -sn, c, 0, 1e-15);
	assert_frame(&s);
	/* on the axis omega x r = 0: the ground-relative velocity is v, climbing at 3 m/s */
	assert_vec(s.v_ground, 1, 2, 3, 0);
	tu_assert_abs(s.vertical_speed_mps, 3, 1e-15);

	ap_geo_state(&p, t, rs, v, 0, 0, &s);
	ck_assert(state_finite(&s));
	ck_assert(s.latitude == -M_PI / 2);
	assert_vec(s.up, 0, 0, -1, 1e-15);
	assert_vec(s.north, c, sn, 0, 1e-15);
	assert_vec(s.east, -sn, c, 0, 1e-15);
	assert_frame(&s);

	/* The centre: no NaN either, the north pole's frame. */
	{
		double r0[3] = { 0, 0, 0 };

		ap_geo_state(&p, t, r0, v, 0, 0, &s);
		ck_assert(state_finite(&s));
		ck_assert(s.latitude == M_PI / 2);
		assert_vec(s.up, 0, 0, 1, 0);
	}
}
END_TEST

/* Launched from the pole along a meridian: geo_state finds the latitude and the
 * heading (measured from that meridian's north) again. */
START_TEST(test_launch_from_pole)
{
	struct ap_planet p = turning();
	double r[3], v[3];
	struct ap_geo_state s;

	ap_geo_launch_state(&p, 50, M_PI / 2, 0.3, 0, 100, 0.2, 1.0, r, v);
	ap_geo_state(&p, 50, r, v, 0, 0, &s);
	ck_assert(state_finite(&s));
	tu_assert_abs(s.latitude, M_PI / 2, 1e-15);
	tu_assert_rel(s.v_ground_mps, 100, 1e-14);
	tu_assert_abs(s.flight_path_angle, 0.2, 1e-12);
	tu_assert_abs(s.heading, 1.0, 1e-12);
	assert_frame(&s);

	/* 10 cm from the pole (pi/2 - 1.6e-8 rad): the latitude to rounding, where
	 * asin(z/r) would be off by about 1e-8 (z/r is 1 - 1.2e-16). */
	ap_geo_launch_state(&p, 50, M_PI / 2 - 0.1 / R_M, 0.3, 0, 100, 0.2, 1.0, r, v);
	ap_geo_state(&p, 50, r, v, 0, 0, &s);
	tu_assert_abs(s.latitude, M_PI / 2 - 0.1 / R_M, 1e-15);
	tu_assert_abs(s.heading, 1.0, 1e-9);
}
END_TEST

/* The heading stays in [0, 2 pi): due north with a hair of west (which atan2 puts at
 * -1e-300, and + 2 pi rounds to 2 pi) is 0. Straight up with a north component of -0
 * (atan2(+0, -0) is pi) and at rest from negative zeros: 0, as geo.h says. */
START_TEST(test_state_heading_range)
{
	struct ap_planet p = still();
	double r[3] = { R_M, 0, 0 }, west[3] = { 0, -1e-298, 100 }, up[3] = { 30, 0, -0.0 };
	double still0[3] = { -0.0, -0.0, -0.0 };
	struct ap_geo_state s;

	ap_geo_state(&p, 0, r, west, 0, 0, &s);
	ck_assert(s.heading >= 0 && s.heading < 2 * M_PI);
	tu_assert_abs(angle_diff(s.heading, 0), 0, 1e-15);
	ap_geo_state(&p, 0, r, up, 0, 0, &s);
	ck_assert(s.heading == 0);
	ck_assert(s.flight_path_angle == M_PI / 2);
	ap_geo_state(&p, 0, r, still0, 0, 0, &s);
	ck_assert(s.heading == 0 && s.flight_path_angle == 0);
}
END_TEST

START_TEST(test_downrange_closed_forms)
{
	struct ap_planet p = still();

	/* a quarter of a meridian, a quarter of the equator, pole to any equator point: pi R / 2 */
	tu_assert_rel(ap_geo_downrange(&p, 0, 0, M_PI / 2, 0), M_PI * R_M / 2, 1e-15);
	tu_assert_rel(ap_geo_downrange(&p, 0, 0, 0, M_PI / 2), M_PI * R_M / 2, 1e-15);
	tu_assert_rel(ap_geo_downrange(&p, -M_PI / 2, 2.0, 0, -0.7), M_PI * R_M / 2, 1e-15);
	/* antipodes (lat, lon) and (-lat, lon + pi): pi R */
	tu_assert_rel(ap_geo_downrange(&p, 0, 0, 0, M_PI), M_PI * R_M, 1e-15);
	tu_assert_rel(ap_geo_downrange(&p, 0.3, 0.2, -0.3, 0.2 + M_PI), M_PI * R_M, 1e-15);
	tu_assert_rel(ap_geo_downrange(&p, -1.1, -2.5, 1.1, -2.5 + M_PI), M_PI * R_M, 1e-15);
	tu_assert_rel(ap_geo_downrange(&p, M_PI / 2, 0, -M_PI / 2, 0), M_PI * R_M, 1e-15);
	/* across the antimeridian: 3.1 E to 3.1 W along the equator is 2 pi - 6.2 rad */
	tu_assert_rel(ap_geo_downrange(&p, 0, 3.1, 0, -3.1), (2 * M_PI - 6.2) * R_M, 1e-12);
	/* along a parallel at latitude phi: the great circle, 2 R asin(cos phi sin(dlon/2)) */
	tu_assert_rel(ap_geo_downrange(&p, 0.9, -0.4, 0.9, 0.6), 2 * R_M * asin(cos(0.9) * sin(0.5)), 1e-14);
	/* a point to itself: 0 */
	ck_assert(ap_geo_downrange(&p, 0.3, 0.4, 0.3, 0.4) == 0);
}
END_TEST

/* 1 m apart along a meridian and along the equator: R times the (exact) difference of
 * the angles; 1 m short of the antipode: pi R - 1 m to a micrometre (1 - a would lose
 * about a centimetre there). */
START_TEST(test_downrange_tiny_and_antipodal)
{
	struct ap_planet p = still();
	double lat0 = 0.7, lat1 = lat0 + 1 / R_M, lon1 = 1 / R_M;
	double d = 1 / R_M;

	tu_assert_rel(ap_geo_downrange(&p, lat0, 0.2, lat1, 0.2), R_M * (lat1 - lat0), 1e-12);
	tu_assert_abs(ap_geo_downrange(&p, lat0, 0.2, lat1, 0.2), 1, 1e-9);
	tu_assert_rel(ap_geo_downrange(&p, 0, 0, 0, lon1), 1, 1e-12);
	tu_assert_abs(ap_geo_downrange(&p, 0, 0, 0, M_PI - d), M_PI * R_M - 1, 1e-6);
	tu_assert_abs(ap_geo_downrange(&p, 0, 0, -d, M_PI), M_PI * R_M - 1, 1e-6);
	tu_assert_abs(ap_geo_downrange(&p, 0.5, 0, -0.5 + d, M_PI), M_PI * R_M - 1, 1e-6);
}
END_TEST

/* Two city pairs, the haversine worked out by hand to 40 digits (mpmath), R = 6371 km:
 * London (51.5074 N, 0.1278 W) to Paris (48.8566 N, 2.3522 E):
 *   dphi = -0.0462651878 rad, dlambda = 0.0432841654 rad,
 *   a = sin^2(dphi/2) + cos(phi1) cos(phi2) sin^2(dlambda/2) = 7.267997734172e-4,
 *   c = 2 asin(sqrt a) = 0.05392498200299, d = R c = 343556.06034 m;
 * New York (40.7128 N, 74.0060 W) to London:
 *   a = 0.1792364335266, c = 0.8743089279137, d = 5570222.1797 m. */
START_TEST(test_downrange_cities)
{
	struct ap_planet p = still();
	double deg = M_PI / 180;

	tu_assert_abs(ap_geo_downrange(&p, 51.5074 * deg, -0.1278 * deg, 48.8566 * deg, 2.3522 * deg),
	              343556.06034, 1e-4);
	tu_assert_abs(ap_geo_downrange(&p, 40.7128 * deg, -74.0060 * deg, 51.5074 * deg, -0.1278 * deg),
	              5570222.1797, 1e-3);
	/* and the way back is as long */
	tu_assert_abs(ap_geo_downrange(&p, 51.5074 * deg, -0.1278 * deg, 40.7128 * deg, -74.0060 * deg),
	              5570222.1797, 1e-3);
}
END_TEST

/* Circular: v = sqrt(mu/r) level gives e = 0, a = r, perigee = apogee, E = -mu/(2r),
 * h = r v; in the equatorial plane and in a tilted one. */
START_TEST(test_orbit_circular)
{
	struct ap_planet p = still();
	double rc = R_M + 400e3, vc = sqrt(MU / rc);
	double r[3] = { rc, 0, 0 }, v[3] = { 0, vc, 0 };
	struct ap_orbit o;

	ap_orbit_from_state(&p, r, v, &o);
	tu_assert_abs(o.eccentricity, 0, 1e-14);
	tu_assert_rel(o.sma_m, rc, 1e-14);
	tu_assert_abs(o.perigee_alt_m, 400e3, 1e-6);
	tu_assert_abs(o.apogee_alt_m, 400e3, 1e-6);
	tu_assert_rel(o.energy_j_kg, -MU / (2 * rc), 1e-14);
	tu_assert_rel(o.h_m2_s, rc * vc, 1e-15);

	ap_geo_launch_state(&p, 0, 0.4, 1.3, 400e3, vc, 0, 1.0, r, v);
	ap_orbit_from_state(&p, r, v, &o);
	tu_assert_abs(o.eccentricity, 0, 1e-13);
	tu_assert_abs(o.perigee_alt_m, 400e3, 1e-5);
	tu_assert_abs(o.apogee_alt_m, 400e3, 1e-5);
}
END_TEST

/* Vis-viva. Level at perigee r_p with v_p: r_a = r_p / (2 mu/(r_p v_p^2) - 1),
 * a = (r_a + r_p)/2, e = (r_a - r_p)/(r_a + r_p). Off perigee, at r with v and a
 * flight-path angle gamma: a = 1/(2/r - v^2/mu), h = r v cos gamma,
 * e = sqrt(1 - h^2/(mu a)). */
START_TEST(test_orbit_vis_viva)
{
	struct ap_planet p = still();
	double rp = R_M + 200e3, vp = 1.1 * sqrt(MU / rp);
	double ra = rp / (2 * MU / (rp * vp * vp) - 1);
	double r[3] = { rp, 0, 0 }, v[3] = { 0, 0, vp };
	double rr = R_M + 300e3, vv = 7500, gam = 0.1, a, h;
	struct ap_orbit o;

	ap_orbit_from_state(&p, r, v, &o);
	tu_assert_rel(o.apogee_alt_m + R_M, ra, 1e-12);
	tu_assert_abs(o.perigee_alt_m, 200e3, 1e-6);
	tu_assert_rel(o.sma_m, (ra + rp) / 2, 1e-13);
	tu_assert_rel(o.eccentricity, (ra - rp) / (ra + rp), 1e-12);

	ap_geo_launch_state(&p, 0, -0.3, 2.0, 300e3, vv, gam, 2.5, r, v);
	ap_orbit_from_state(&p, r, v, &o);
	a = 1 / (2 / rr - vv * vv / MU);
	h = rr * vv * cos(gam);
	tu_assert_rel(o.sma_m, a, 1e-12);
	tu_assert_rel(o.h_m2_s, h, 1e-13);
	tu_assert_rel(o.eccentricity, sqrt(1 - h * h / (MU * a)), 1e-11);
	tu_assert_rel(o.perigee_alt_m + R_M, a * (1 - sqrt(1 - h * h / (MU * a))), 1e-11);
	tu_assert_rel(o.apogee_alt_m + R_M, a * (1 + sqrt(1 - h * h / (MU * a))), 1e-11);
}
END_TEST

/* Inclination: polar pi/2, equatorial eastward 0, westward (retrograde) pi; a level
 * launch at latitude phi with heading A on a still planet: cos i = cos phi sin A. */
START_TEST(test_orbit_inclination)
{
	struct ap_planet p = still();
	double rc = R_M + 300e3, vc = sqrt(MU / rc);
	double r[3] = { rc, 0, 0 }, vpol[3] = { 0, 0, vc }, ve[3] = { 0, vc, 0 }, vw[3] = { 0, -vc, 0 };
	double phi = 28.5 * M_PI / 180, rl[3], vl[3];
	struct ap_orbit o;

	ap_orbit_from_state(&p, r, vpol, &o);
	tu_assert_abs(o.inclination_rad, M_PI / 2, 1e-15);
	ap_orbit_from_state(&p, r, ve, &o);
	tu_assert_abs(o.inclination_rad, 0, 1e-15);
	ap_orbit_from_state(&p, r, vw, &o);
	tu_assert_abs(o.inclination_rad, M_PI, 1e-15);

	ap_geo_launch_state(&p, 0, phi, 0.5, 200e3, 7800, 0, M_PI / 2, rl, vl);
	ap_orbit_from_state(&p, rl, vl, &o);
	tu_assert_abs(o.inclination_rad, phi, 1e-14);
	ap_geo_launch_state(&p, 0, phi, 0.5, 200e3, 7800, 0, M_PI / 4, rl, vl);
	ap_orbit_from_state(&p, rl, vl, &o);
	tu_assert_abs(o.inclination_rad, acos(cos(phi) * sin(M_PI / 4)), 1e-14);
	/* heading 135 degrees: same cos i (sin 135 = sin 45), so the same inclination */
	ap_geo_launch_state(&p, 0, phi, 0.5, 200e3, 7800, 0, 3 * M_PI / 4, rl, vl);
	ap_orbit_from_state(&p, rl, vl, &o);
	tu_assert_abs(o.inclination_rad, acos(cos(phi) * sin(M_PI / 4)), 1e-14);
}
END_TEST

/* Escape speed sqrt(2 mu/r): e = 1, a and apogee infinite, E = 0, perigee where it is
 * (level: r_p = h^2/(2 mu) = r). 1.5 times it, level: E = 2.25 mu/r - mu/r = 1.25 mu/r,
 * a = -mu/(2E) = -0.4 r, e = r v^2/mu - 1 = 3.5. Just below it: bound, apogee from
 * vis-viva. */
START_TEST(test_orbit_escape)
{
	struct ap_planet p = still();
	double rr = R_M + 100e3, vesc = sqrt(2 * MU / rr), vb = 0.999 * vesc, ra;
	double r[3] = { rr, 0, 0 }, v[3] = { 0, vesc, 0 }, vh[3] = { 0, 1.5 * vesc, 0 }, vu[3] = { vesc, 0, 0 };
	double vbnd[3] = { 0, vb, 0 };
	struct ap_orbit o;

	ap_orbit_from_state(&p, r, v, &o);
	tu_assert_abs(o.eccentricity, 1, 1e-15);
	ck_assert(isinf(o.sma_m) && o.sma_m > 0);
	ck_assert(isinf(o.apogee_alt_m) && o.apogee_alt_m > 0);
	tu_assert_abs(o.energy_j_kg, 0, 1e-12 * MU / rr);
	tu_assert_abs(o.perigee_alt_m, 100e3, 1e-6);

	/* straight up at escape speed: unbound too */
	ap_orbit_from_state(&p, r, vu, &o);
	tu_assert_abs(o.eccentricity, 1, 1e-15);
	ck_assert(isinf(o.apogee_alt_m));

	ap_orbit_from_state(&p, r, vh, &o);
	tu_assert_rel(o.energy_j_kg, 1.25 * MU / rr, 1e-14);
	tu_assert_rel(o.sma_m, -0.4 * rr, 1e-14);
	tu_assert_rel(o.eccentricity, 3.5, 1e-14);
	tu_assert_abs(o.perigee_alt_m, 100e3, 1e-6);
	ck_assert(isinf(o.apogee_alt_m));

	/* level at perigee, r_a = r / (2 mu/(r v^2) - 1) = r / (1/0.999^2 - 1) */
	ra = rr / (2 * MU / (rr * vb * vb) - 1);
	ap_orbit_from_state(&p, r, vbnd, &o);
	ck_assert(o.eccentricity < 1);
	tu_assert_rel(o.apogee_alt_m + R_M, ra, 1e-11);
	tu_assert_rel(o.eccentricity, (ra - rr) / (ra + rr), 1e-12);
}
END_TEST

/* Straight up below escape speed: h = 0, e = 1, perigee at the centre, and the apogee
 * where the speed runs out: mu/r_a = mu/r - v^2/2. No plane: inclination 0. */
START_TEST(test_orbit_radial)
{
	struct ap_planet p = still();
	double r[3] = { 0, R_M, 0 }, v[3] = { 0, 5000, 0 };
	double ra = 1 / (1 / R_M - 5000.0 * 5000.0 / (2 * MU));
	struct ap_orbit o;

	ap_orbit_from_state(&p, r, v, &o);
	ck_assert(o.h_m2_s == 0);
	tu_assert_abs(o.eccentricity, 1, 1e-15);
	tu_assert_abs(o.perigee_alt_m, -R_M, 1e-6);
	tu_assert_rel(o.apogee_alt_m + R_M, ra, 1e-13);
	ck_assert(o.inclination_rad == 0);
}
END_TEST

/* Inverse square: |g| = mu/r^2 along -r, anywhere. */
START_TEST(test_gravity_inverse_square)
{
	struct ap_planet p = still();
	unsigned long long seed = 42;
	int k;

	for (k = 0; k < 200; k++) {
		double r[3] = { urand(&seed, -1, 1), urand(&seed, -1, 1), urand(&seed, -1, 1) }, g[3], rn, s;

		s = urand(&seed, R_M, 3 * R_M) / ap_vec_norm(r);
		r[0] *= s, r[1] *= s, r[2] *= s;
		rn = ap_vec_norm(r);
		ap_geo_gravity(&p, r, g);
		tu_assert_rel(ap_vec_norm(g), MU / (rn * rn), 1e-14);
		tu_assert_rel(ap_vec_dot(g, r), -MU / rn, 1e-14);
	}
	{
		double r[3] = { 0, 0, R_M }, g[3];

		ap_geo_gravity(&p, r, g);
		assert_vec(g, 0, 0, -9.820, 1e-14);
	}
}
END_TEST

/* The J2 potential U = -mu/r [1 - J2 (R/r)^2 P2(sin phi)], P2(x) = (3 x^2 - 1)/2.
 * At a pole (P2 = 1): U = -mu/r + mu J2 R^2/r^3, so g = -dU/dr = -(mu/r^2)(1 - 3 J2 (R/r)^2).
 * At the equator (P2 = -1/2): U = -mu/r - mu J2 R^2/(2 r^3), g = -(mu/r^2)(1 + 1.5 J2 (R/r)^2),
 * and no pull along z. */
START_TEST(test_gravity_j2_pole_equator)
{
	struct ap_planet p = { R_M, MU, OMEGA, J2_EARTH };
	double radii[] = { R_M, R_M + 400e3, 2 * R_M };
	size_t i;

	for (i = 0; i < sizeof radii / sizeof radii[0]; i++) {
		double rr = radii[i], q = J2_EARTH * (R_M / rr) * (R_M / rr), g0 = MU / (rr * rr), g[3];
		double rn[3] = { 0, 0, rr }, rsth[3] = { 0, 0, -rr }, req[3] = { rr / sqrt(2), -rr / sqrt(2), 0 };

		ap_geo_gravity(&p, rn, g);
		assert_vec(g, 0, 0, -g0 * (1 - 3 * q), 1e-13);
		ap_geo_gravity(&p, rsth, g);
		assert_vec(g, 0, 0, g0 * (1 - 3 * q), 1e-13);
		ap_geo_gravity(&p, req, g);
		assert_vec(g, -g0 * (1 + 1.5 * q) / sqrt(2), g0 * (1 + 1.5 * q) / sqrt(2), 0, 1e-13);
	}
}
END_TEST

static double j2_potential(const double r[3])
{
	double rn = ap_vec_norm(r), sphi = r[2] / rn;

	return -MU / rn * (1 - J2_EARTH * (R_M / rn) * (R_M / rn) * (3 * sphi * sphi - 1) / 2);
}

/* Elsewhere: g = -grad U by central differences of the potential above (10 m steps;
 * the J2 part is about 1e-2 m/s^2, the difference's error below 1e-8). */
START_TEST(test_gravity_j2_gradient)
{
	struct ap_planet p = { R_M, MU, 0, J2_EARTH };
	double lats[] = { -1.2, -0.5, 0.3, 0.8, 1.4 };
	size_t i;
	int j;

	for (i = 0; i < sizeof lats / sizeof lats[0]; i++) {
		double rr = R_M + 250e3, r[3] = { rr * cos(lats[i]) * cos(0.7), rr * cos(lats[i]) * sin(0.7),
		                                  rr * sin(lats[i]) };
		double g[3], h = 10;

		ap_geo_gravity(&p, r, g);
		for (j = 0; j < 3; j++) {
			double rp[3] = { r[0], r[1], r[2] }, rm[3] = { r[0], r[1], r[2] };

			rp[j] += h;
			rm[j] -= h;
			tu_assert_abs(g[j], -(j2_potential(rp) - j2_potential(rm)) / (2 * h), 1e-8);
		}
	}
}
END_TEST

/* Directions in the local frame: elevation pi/2 is up; level at azimuth 0 north, pi/2
 * east; at (0, 0), t = 0 those are +x, +z, +y. Elevation 45 degrees at azimuth 180 is
 * (up - north)/sqrt 2; every direction is a unit vector. */
START_TEST(test_direction)
{
	struct ap_planet p = turning();
	double r[3], v[3], d[3];
	struct ap_geo_state s;
	unsigned long long seed = 7;
	int k;

	ap_geo_launch_state(&p, 0, 0, 0, 0, 0, 0, 0, r, v);
	ap_geo_state(&p, 0, r, v, 0, 0, &s);
	ap_geo_direction(&s, M_PI / 2, 0.3, d);
	assert_vec(d, 1, 0, 0, 1e-15);
	ap_geo_direction(&s, 0, M_PI / 2, d);
	assert_vec(d, 0, 1, 0, 1e-15);
	ap_geo_direction(&s, 0, 0, d);
	assert_vec(d, 0, 0, 1, 1e-15);
	ap_geo_direction(&s, M_PI / 4, M_PI, d);
	assert_vec(d, 1 / sqrt(2), 0, -1 / sqrt(2), 1e-15);

	ap_geo_launch_state(&p, 3000, 0.5, 1.0, 1000, 200, 0.4, 2.0, r, v);
	ap_geo_state(&p, 3000, r, v, 0, 0, &s);
	ap_geo_direction(&s, M_PI / 2, 1.0, d);
	assert_vec(d, s.up[0], s.up[1], s.up[2], 1e-15);
	ap_geo_direction(&s, 0, M_PI / 2, d);
	assert_vec(d, s.east[0], s.east[1], s.east[2], 1e-15);
	/* the direction of flight itself, from its own angles */
	ap_geo_direction(&s, s.flight_path_angle, s.heading, d);
	assert_vec(d, s.v_ground[0] / 200, s.v_ground[1] / 200, s.v_ground[2] / 200, 1e-12);
	for (k = 0; k < 100; k++) {
		ap_geo_direction(&s, urand(&seed, -M_PI / 2, M_PI / 2), urand(&seed, 0, 2 * M_PI), d);
		tu_assert_abs(ap_vec_norm(d), 1, 1e-15);
	}
}
END_TEST

static Suite *geo_suite(void)
{
	Suite *s = suite_create("geo");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_add_test(core, test_planet_default);
	tcase_add_test(core, test_launch_at_rest);
	tcase_add_test(core, test_launch_directions);
	tcase_add_test(core, test_round_trip);
	tcase_add_test(core, test_state_inertially_still);
	tcase_add_test(core, test_state_longitude);
	tcase_add_test(core, test_downrange_closed_forms);
	tcase_add_test(core, test_downrange_cities);
	tcase_add_test(core, test_orbit_circular);
	tcase_add_test(core, test_orbit_vis_viva);
	tcase_add_test(core, test_orbit_inclination);
	tcase_add_test(core, test_gravity_inverse_square);
	tcase_add_test(core, test_gravity_j2_pole_equator);
	tcase_add_test(core, test_gravity_j2_gradient);
	tcase_add_test(core, test_direction);
	tcase_add_test(limits, test_state_at_rest_and_vertical);
	tcase_add_test(limits, test_state_poles);
	tcase_add_test(limits, test_launch_from_pole);
	tcase_add_test(limits, test_state_heading_range);
	tcase_add_test(limits, test_downrange_tiny_and_antipodal);
	tcase_add_test(limits, test_orbit_escape);
	tcase_add_test(limits, test_orbit_radial);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(geo_suite());
}
