/* peer_model.h: the paper's model written out plainly, for the peers and floors of
 * `make bench` (bench_peers.c): the same constants (model.h), the same vehicle, atmosphere
 * and drag tables (loaded by apogee's loaders), but none of apogee's flight code: constant
 * thrust phases, a hunted linear look-up written inline, no events, no trackers. The
 * plain-C Euler loop here is the floor apogee's Euler is measured against; the same
 * right-hand side feeds the GSL peer. */
#ifndef AP_PEER_MODEL_H
#define AP_PEER_MODEL_H

#include <math.h>
#include <stddef.h>

#include "atmos.h"
#include "model.h"
#include "vehicle.h"

/* One constant-thrust phase: a stage's burn, or the final coast (thrust 0, mdot 0). */
struct peer_phase {
	double thrust;  /* N */
	double m_start; /* kg, the vehicle's mass at t_start */
	double mdot;    /* kg/s */
	double t_start; /* s */
	double t_end;   /* s; INFINITY for the coast */
};

struct peer_model {
	const double *ax, *arho, *arho_s, *atemp, *atemp_s; /* atmosphere: knots (m), values, slopes */
	size_t na;
	const double *mx, *cd, *cd_s;                       /* drag: Mach knots, Cd, slopes */
	size_t nm;
	double half_area;                                   /* m^2, A / 2 */
	struct peer_phase ph[AP_MAX_STAGES + 1];
	size_t nph;
};

/* Set up 'm' from a loaded vehicle (constant-thrust stages: a stage with a thrust curve
 * is flown at its average here), a linear table atmosphere and a drag table; 'm'
 * borrows the tables. Returns 0, or -1 if 'atm' is not a linearly interpolated table. */
static inline int peer_model_init(struct peer_model *m, const struct ap_vehicle *v, const struct ap_atmos *atm,
                                  const struct ap_aero *aero)
{
	double above = v->payload;
	size_t i;

	if (atm->kind != AP_ATMOS_TABLE || atm->log_density)
		return -1;
	m->ax = atm->t.x, m->na = atm->t.n;
	m->arho = atm->t.y[AP_ATMOS_RHO], m->arho_s = atm->t.slope[AP_ATMOS_RHO];
	m->atemp = atm->t.y[AP_ATMOS_TEMP], m->atemp_s = atm->t.slope[AP_ATMOS_TEMP];
	m->mx = aero->cd.x, m->nm = aero->cd.n, m->cd = aero->cd.y[0], m->cd_s = aero->cd.slope[0];
	m->half_area = 0.5 * v->ref_area;
	for (i = 0; i < v->nstages; i++)
		above += v->stage[i].m0;
	for (i = 0; i < v->nstages; i++) {
		const struct ap_stage *s = &v->stage[i];

		m->ph[i] = (struct peer_phase){ s->motor.thrust, above, s->mdot, s->t_ignite, s->t_burnout };
		above -= s->m0;
	}
	m->ph[i] = (struct peer_phase){ 0, v->payload + v->stage[i - 1].mf, 0, v->stage[i - 1].t_burnout, INFINITY };
	m->nph = i + 1;
	return 0;
}

/* The knot at or below 'u' in 'x' ('n' knots), hunting from 'i'; 0 below the first. */
static inline __attribute__((always_inline)) size_t peer_hunt(const double *x, size_t n, double u, size_t i)
{
	while (i > 0 && u < x[i])
		i--;
	while (i + 1 < n && u >= x[i + 1])
		i++;
	return i;
}

/* dv/dt (m/s^2) in phase 'p' at time 't', altitude 'h' (m), velocity 'v' (m/s): thrust,
 * inverse-square gravity, drag 1/2 rho v|v| A Cd(M). Tables clamp at both ends (the last
 * row's slope is 0; below the first knot the first value). '*ia' and '*ic' are the
 * atmosphere's and the drag table's last indices (the caller keeps them, in registers).
 * The force is multiplied by 1/m, which depends on t alone and so stays off the chain
 * from one state to the next (and is apogee's arithmetic to the bit). */
static inline __attribute__((always_inline)) double peer_accel(const struct peer_model *m,
                                                              const struct peer_phase *p, double t, double h,
                                                              double v, size_t *ia, size_t *ic)
{
	const double re2 = AP_RE * AP_RE;
	const double mass = p->m_start - p->mdot * (t - p->t_start), inv_m = 1.0 / mass;
	double speed = fabs(v), dx, rho, temp, mach, cd, g;
	size_t i;

	i = *ia = peer_hunt(m->ax, m->na, h, *ia);
	dx = h > m->ax[i] ? h - m->ax[i] : 0;
	rho = m->arho[i] + m->arho_s[i] * dx;
	temp = m->atemp[i] + m->atemp_s[i] * dx;
	mach = speed / sqrt(AP_GAMMA * AP_R_AIR * temp);
	i = *ic = peer_hunt(m->mx, m->nm, mach, *ic);
	cd = m->cd[i] + m->cd_s[i] * (mach - m->mx[i]);
	g = AP_G0 * re2 / ((AP_RE + h) * (AP_RE + h));
	return (p->thrust - mass * g - m->half_area * rho * v * speed * cd) * inv_m;
}

struct peer_euler_result {
	double apogee;    /* m, the highest step end (no interpolation between steps) */
	double t_apogee;  /* s */
	double t_impact;  /* s, the first step end at h <= 0 */
	unsigned long long steps;
};

/* The paper's Euler at step 'dt' (s): a from the state, v += a dt, h += v dt (the new v),
 * steps counted from each phase's start and the last one cut to land on the burnout, as
 * apogee does; until the vehicle is back at h <= 0 (or t_cap). No events, no trackers. */
static inline __attribute__((always_inline)) void peer_euler(const struct peer_model *mp, double dt, double t_cap,
                                                             struct peer_euler_result *r)
{
	const struct peer_model mm = *mp, *m = &mm; /* a local copy: the tables' pointers stay in registers */
	double t = 0, h = 0, v = 0, a, h_max = 0, t_h_max = 0;
	unsigned long long steps = 0;
	size_t k, ia = 0, ic = 0;

	a = peer_accel(m, &m->ph[0], 0, 0, 0, &ia, &ic);
	for (k = 0; k < m->nph; k++) {
		const struct peer_phase *p = &m->ph[k];
		const double t_base = t, t_lim = fmin(p->t_end, t_cap), t_last = t_lim - 1e-9 * dt;
		unsigned long long n = 0;
		int landed = 0;

		if (k > 0)
			a = peer_accel(m, p, t, h, v, &ia, &ic); /* the next stage ignites at once */
		while (t < t_lim) {
			double t1 = t_base + (double)++n * dt;

			if (t1 > t_last)
				t1 = t_lim;
			v += a * (t1 - t);
			h += v * (t1 - t);
			t = t1;
			if (h > h_max)
				h_max = h, t_h_max = t;
			if (h <= 0 && t_h_max > 0) {
				landed = 1;
				break;
			}
			a = peer_accel(m, p, t, h, v, &ia, &ic);
		}
		steps += n;
		if (landed)
			break;
	}
	r->apogee = h_max, r->t_apogee = t_h_max, r->t_impact = h <= 0 ? t : NAN, r->steps = steps;
}

/* The lanes of the plain-C batched floor: as many flights as apogee's batch. */
#define PEER_LANES 16

/* The paper's Euler for 'n' (<= PEER_LANES) flights of one grid in lockstep (models
 * 'mp[0..n)', the same but for their masses: each phase starts and ends at the same
 * times), written out plainly: one clock, the lanes' states in arrays, each lane hunting
 * its own tables (peer_accel). Like apogee's batch it keeps each flight's highest step end
 * and stops a flight once it falls in the final coast, and all when every flight has (or
 * at t_cap). '*steps' receives the lane-steps flown; apogees and times into r[0..n). */
static inline void peer_euler_batch(const struct peer_model *const *mp, size_t n, double dt, double t_cap,
                                    struct peer_euler_result *r, unsigned long long *steps)
{
	double h[PEER_LANES] = { 0 }, v[PEER_LANES] = { 0 }, a[PEER_LANES], h_max[PEER_LANES] = { 0 };
	double t_h_max[PEER_LANES] = { 0 }, t = 0;
	size_t ia[PEER_LANES] = { 0 }, ic[PEER_LANES] = { 0 }, k, l, live = n;
	int done[PEER_LANES] = { 0 };
	unsigned long long flown = 0;

	for (l = 0; l < n; l++)
		a[l] = peer_accel(mp[l], &mp[l]->ph[0], 0, 0, 0, &ia[l], &ic[l]);
	for (k = 0; k < mp[0]->nph && live > 0; k++) {
		const double t_base = t, t_lim = fmin(mp[0]->ph[k].t_end, t_cap), t_last = t_lim - 1e-9 * dt;
		const int coast = k + 1 == mp[0]->nph;
		unsigned long long i = 0;

		if (k > 0)
			for (l = 0; l < n; l++)
				a[l] = peer_accel(mp[l], &mp[l]->ph[k], t, h[l], v[l], &ia[l], &ic[l]);
		while (t < t_lim && live > 0) {
			double t1 = t_base + (double)++i * dt, hh;

			if (t1 > t_last)
				t1 = t_lim;
			hh = t1 - t;
			t = t1;
			for (l = 0; l < n; l++) {
				if (done[l])
					continue;
				v[l] += a[l] * hh;
				h[l] += v[l] * hh;
				flown++;
				if (h[l] > h_max[l])
					h_max[l] = h[l], t_h_max[l] = t;
				if ((coast && v[l] <= 0) || (h[l] <= 0 && t_h_max[l] > 0)) {
					done[l] = 1, live--;
					continue;
				}
				a[l] = peer_accel(mp[l], &mp[l]->ph[k], t, h[l], v[l], &ia[l], &ic[l]);
			}
		}
	}
	for (l = 0; l < n; l++)
		r[l] = (struct peer_euler_result){ h_max[l], t_h_max[l], NAN, 0 };
	*steps = flown;
}

#endif
