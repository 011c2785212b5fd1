/* flight_batch.c: AP_BATCH_WIDTH Euler flights of a mass-fraction grid in lockstep (see
 * flight_batch.h).
 *
 * Every flight of the batch has the same pieces at the same times (only the masses
 * differ), so one clock and one step serve them all, and each step is a few loops over
 * the lanes that the compiler turns into vector code: the Euler update, the model's
 * acceleration (flight_model.h's functions, the arithmetic ap_flight_run's Euler flies)
 * and a mask of the lanes with anything to do. Each lane holds its own table segments
 * (struct hold in arrays); a lane that leaves one is moved by the scalar hold_find. The
 * rare per-lane work (a turn of the vertical velocity, lift-off, impact, escape, no
 * lift-off, the end of the flight) is scalar and follows ap_flight_run's events in
 * their order, for the two numbers a sweep keeps: the apogee and its time.
 *
 * Why those match ap_flight_run's to the bit: its apogee is its highest altitude so far
 * when the vertical velocity turns down (turn() in flight.c), the maximum over its step
 * ends and the turning point on the step's linear dense output; that point lies between
 * the step's ends, of which the start (h1 = h0 + v1 dt <= h0, as v1 <= 0) is the higher
 * and already counted, so the apogee is the highest step end so far, which each lane
 * keeps. A flight that has turned down in the final coast stops early when nothing that
 * is left can change its apogee or fail it: drag too weak to turn a fall back up at any
 * speed it can reach (dt k_max V / m <= 1/4, V twice the escape speed, or twice the
 * speed of a fall from its apogee in uniform gravity), and a step budget that leaves
 * ample time for the fall (ten times the flight so far plus 10^4 s). Anything else
 * unusual (a non-finite state, the budget spent) is handed to ap_flight_run, which
 * flies the lane alone and gives its result or its error. */
#include <config.h>

#include "flight_batch.h"
#include "flight_model.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define W AP_BATCH_WIDTH

/* The most pieces a batched flight has: one per constant burn and the coast. */
#define BATCH_PIECES (AP_MAX_STAGES + 1)

/* fly_piece is built for AVX-512 and AVX2 as well, picked at run time from what the CPU
 * has (ap_batch_set_isa), where GCC on x86-64 can; elsewhere the portable build alone. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define BATCH_X86 1
#else
#define BATCH_X86 0
#endif

/* Steps between looks at the cancel flag (as flight.c's POLL_STEPS). */
#define BATCH_POLL 4096

/* The lanes' states, one array per quantity, so each loop over the lanes is a vector
 * loop. Flags are 64-bit like the doubles beside them. */
struct lanes {
	double h[W], v[W], a[W], v0[W];     /* m, m/s, m/s^2; v0: at the step's start */
	double m0[W], mdot[W];              /* the current piece's start mass (kg) and flow (kg/s) */
	double alo[W], ahi[W], ax0[W], at[W], ats[W], ar[W], ars[W]; /* atmosphere holds */
	double clo[W], chi[W], cx0[W], cc[W], ccs[W];                /* drag table holds */
	size_t ai[W], ci[W];
	double h_max[W], t_h_max[W], apogee[W], t_apogee[W];
	long long on_pad[W], active[W], airborne[W], down[W];
	unsigned long long steps[W];
	int single[W];                      /* to be flown by ap_flight_run */
};

/* A batch's fixed parts: the model, the shared pieces, each lane's pieces. */
struct batch {
	struct model md;
	const struct ap_flight_opts *o;
	struct phase ph[W][BATCH_PIECES];
	size_t np, n;                       /* pieces; lanes in use */
	double k_max;                       /* kg/m: the largest half_area rho Cd of the tables */
	double t_stop;
	unsigned long long budget;
};

/* Move lane 'l''s atmosphere hold to the segment holding its altitude. */
static void refix_atmos(struct lanes *L, const struct ap_atmos *atm, int l)
{
	struct hold hd = { L->alo[l], L->ahi[l], L->ax0[l], { L->at[l], L->ar[l] }, { L->ats[l], L->ars[l] }, L->ai[l] };

	hold_find(&hd, &atm->t, L->h[l], AP_ATMOS_TEMP, AP_ATMOS_RHO);
	L->alo[l] = hd.lo, L->ahi[l] = hd.hi, L->ax0[l] = hd.x0, L->ai[l] = hd.i;
	L->at[l] = hd.c[0], L->ats[l] = hd.s[0], L->ar[l] = hd.c[1], L->ars[l] = hd.s[1];
}

/* Move lane 'l''s drag-table hold to the segment holding 'mach'. */
static void refix_cd(struct lanes *L, const struct ap_table *cd, int l, double mach)
{
	struct hold hd = { L->clo[l], L->chi[l], L->cx0[l], { L->cc[l], L->cc[l] }, { L->ccs[l], L->ccs[l] }, L->ci[l] };

	hold_find(&hd, cd, mach, 0, 0);
	L->clo[l] = hd.lo, L->chi[l] = hd.hi, L->cx0[l] = hd.x0, L->ci[l] = hd.i;
	L->cc[l] = hd.c[0], L->ccs[l] = hd.s[0];
}

/* With 'step', one Euler step of 'hh' s for every lane first (the paper's order: v,
 * then h with the new v). Then every active lane's acceleration at 'dtp' s into the
 * current piece (vacuum thrust 'thrust', the same for all): rhs_core's arithmetic
 * (flight_model.h) lane by lane; a lane that is not active keeps still (a = 0). With
 * 'step', each lane's highest altitude is updated (at 't1') and the mask of lanes with
 * rare work returned (see lane_events), else 0. Three loops over the lanes, each a
 * vector loop; a lane leaving a held segment is moved between them. */
static inline __attribute__((always_inline)) long long lanes_step_g(struct lanes *L, const struct batch *b,
                                                                   double thrust, double dtp, double hh, double t1,
                                                                   int coast, const int step, const int uniform)
{
	const struct model *md = &b->md;
	double rho[W], speed[W], mach[W];
	long long out = 0, ev = 0;
	int l;

	for (l = 0; l < W; l++) {
		if (step) {
			L->v0[l] = L->v[l];
			L->v[l] += L->a[l] * hh;
			L->h[l] += L->v[l] * hh;
		}
		out |= !(L->h[l] >= L->alo[l] && L->h[l] < L->ahi[l]);
	}
	if (out)
		for (l = 0; l < W; l++)
			if (!(L->h[l] >= L->alo[l] && L->h[l] < L->ahi[l]))
				refix_atmos(L, md->atm, l);
	out = 0;
	for (l = 0; l < W; l++) {
		double h = L->h[l], dx = h > L->ax0[l] ? h - L->ax0[l] : 0.0, temp;

		temp = L->at[l] + L->ats[l] * dx;
		rho[l] = L->ar[l] + L->ars[l] * dx;
		speed[l] = fabs(L->v[l]);
		mach[l] = model_mach(speed[l], temp);
		out |= !(mach[l] >= L->clo[l] && mach[l] < L->chi[l]);
	}
	if (out)
		for (l = 0; l < W; l++)
			if (!(mach[l] >= L->clo[l] && mach[l] < L->chi[l]))
				refix_cd(L, md->cd_tab, l, mach[l]);
	for (l = 0; l < W; l++) {
		double h = L->h[l], v = L->v[l], dx = mach[l] > L->cx0[l] ? mach[l] - L->cx0[l] : 0.0, cd, m, inv_m, drag,
		       g, a;

		cd = L->cc[l] + L->ccs[l] * dx;
		m = model_mass_const(L->m0[l], L->mdot[l], dtp); /* model_mass of a simple piece */
		inv_m = 1.0 / m;
		drag = model_drag(md->half_area, rho[l], v, speed[l], cd);
		g = uniform ? md->g_uniform : model_gravity_r2(h); /* model_gravity, its test hoisted */
		a = model_accel(thrust, m, inv_m, g, drag);
		if (model_pad_holds(L->on_pad[l] != 0, a, h))
			a = 0;
		L->a[l] = L->active[l] ? a : 0.0;
		if (step) {
			const int up = h > L->h_max[l] && L->active[l];

			L->h_max[l] = up ? h : L->h_max[l];
			L->t_h_max[l] = up ? t1 : L->t_h_max[l];
			ev |= L->active[l] & (((v > 0) == (L->down[l] != 0)) | (h <= 0) | !L->airborne[l] |
			                      !(fabs(h) <= DBL_MAX) | (coast & !uniform & model_escaping(h, v)));
		}
	}
	return ev;
}

/* lanes_step_g for the model's gravity (its test out of the lanes' loops). */
static inline __attribute__((always_inline)) long long lanes_step(struct lanes *L, const struct batch *b,
                                                                 double thrust, double dtp, double hh, double t1,
                                                                 int coast, const int step)
{
	if (b->md.uniform)
		return lanes_step_g(L, b, thrust, dtp, hh, t1, coast, step, 1);
	return lanes_step_g(L, b, thrust, dtp, hh, t1, coast, step, 0);
}

/* Lane 'l' is done: it keeps still from now on. */
static void lane_stop(struct lanes *L, int l, unsigned long long steps)
{
	L->active[l] = 0;
	L->steps[l] = steps;
	L->h[l] = 1.0, L->v[l] = 0, L->a[l] = 0; /* inside the tables' first segments: no re-holds */
}

/* May lane 'l', falling in the final coast after its apogee, stop at 't' after 'steps'
 * steps? (See the file's comment.) */
static int lane_may_stop(const struct batch *b, const struct lanes *L, int l, double t, unsigned long long steps)
{
	const double dt = b->o->dt;
	double speed;

	if (b->md.uniform && !(b->md.g_uniform > 0))
		return 0; /* no gravity: nothing to bound the fall by */
	speed = b->md.uniform ? 2 * sqrt(2 * b->md.g_uniform * fmax(L->h_max[l], 1.0)) : 2 * sqrt(2 * AP_G0 * AP_RE);
	if (!(dt * b->k_max * speed <= 0.25 * L->m0[l]))
		return 0;
	return steps < b->budget && (double)(b->budget - steps) * dt >= 10 * t + 1e4;
}

/* The rare work of lane 'l' after the step to 't1' (its 'steps'-th), in ap_flight_run's
 * order (step_events, then ended_aloft): a turn, lift-off, impact, the coast's ends. */
static void lane_events(const struct batch *b, struct lanes *L, int l, double t1, int coast,
                        unsigned long long steps)
{
	const double h = L->h[l], v = L->v[l];

	if (!isfinite(h)) { /* ap_flight_run fails it: let it say so */
		L->single[l] = 1;
		lane_stop(L, l, 0);
		return;
	}
	if (L->down[l] ? v > 0 : L->v0[l] > 0 && v <= 0) {
		if (!L->down[l])
			L->apogee[l] = L->h_max[l], L->t_apogee[l] = L->t_h_max[l];
		L->down[l] = !L->down[l];
	}
	if (!L->airborne[l] && h > 0)
		L->airborne[l] = 1, L->on_pad[l] = 0;
	if (L->airborne[l] && h <= 0) {
		lane_stop(L, l, steps); /* the impact */
		return;
	}
	if (!coast)
		return;
	if (!L->airborne[l]) {
		lane_stop(L, l, steps); /* no lift-off: the apogee stays NAN */
	} else if (!b->md.uniform && model_escaping(h, v)) {
		L->apogee[l] = L->t_apogee[l] = NAN;
		lane_stop(L, l, steps);
	} else if (L->down[l] && !isnan(L->apogee[l]) && lane_may_stop(b, L, l, t1, steps)) {
		lane_stop(L, l, steps);
	}
}

/* Set the lanes' masses for piece 'k' and their accelerations at its start 't'. */
static void lanes_piece(struct lanes *L, const struct batch *b, size_t k, double t)
{
	size_t l;

	for (l = 0; l < W; l++) {
		const struct phase *p = &b->ph[l < b->n ? l : 0][k];

		L->m0[l] = p->m_start, L->mdot[l] = p->mdot;
	}
	lanes_step(L, b, b->ph[0][k].thrust, t - b->ph[0][k].t_start, 0, t, 0, 0);
}

/* Fly piece 'k' from '*t' (euler_loop's clock: steps from the piece's start, the last cut
 * to its end); '*steps' counts every step. Returns 1 when no lane is left, -1 on a
 * cancel. Inlined into one build per instruction set below. */
static inline __attribute__((always_inline)) int fly_piece_k(struct lanes *L, const struct batch *b, size_t k,
                                                             double *t, unsigned long long *steps)
{
	const struct phase *p = &b->ph[0][k];
	const double t_lim = fmin(p->t_end, b->t_stop), dt = b->o->dt, t_base = *t;
	const double t_last = t_lim - 1e-9 * dt, thrust = p->thrust;
	const int coast = k + 1 == b->np;
	double t0 = *t;
	unsigned long long n = 0, s = *steps;
	int l;

	while (t0 < t_lim) {
		double t1 = t_base + (double)(n + 1) * dt, hh;
		long long ev = 0;

		if (t1 > t_last)
			t1 = t_lim;
		hh = t1 - t0;
		ev = lanes_step(L, b, thrust, t1 - p->t_start, hh, t1, coast, 1);
		n++, s++;
		if (s >= b->budget || (s % BATCH_POLL == 0 && b->o->cancel && *b->o->cancel)) {
			if (s < b->budget)
				return -1;
			for (l = 0; l < W; l++) /* ap_flight_run fails these: let it say so */
				if (L->active[l])
					L->single[l] = 1, lane_stop(L, l, 0);
			return 1;
		}
		t0 = t1;
		if (ev) {
			long long live = 0;

			for (l = 0; l < W; l++)
				if (L->active[l] && (((L->v[l] > 0) == (L->down[l] != 0)) || L->h[l] <= 0 || !L->airborne[l] ||
				                     !isfinite(L->h[l]) || coast))
					lane_events(b, L, l, t1, coast, s);
			for (l = 0; l < W; l++)
				live |= L->active[l];
			if (!live)
				break;
		}
	}
	*t = t0, *steps = s;
	for (l = 0; l < W; l++)
		if (L->active[l])
			return 0;
	return 1;
}

/* fly_piece_k built for each instruction set: the same IEEE operations in every one (no
 * FMA: C11 mode does not contract a * b + c), so the same bits whichever runs. */
typedef int (*fly_piece_fn)(struct lanes *, const struct batch *, size_t, double *, unsigned long long *);

static int fly_piece_portable(struct lanes *L, const struct batch *b, size_t k, double *t, unsigned long long *steps)
{
	return fly_piece_k(L, b, k, t, steps);
}

#if BATCH_X86
__attribute__((target("avx2"))) static int fly_piece_avx2(struct lanes *L, const struct batch *b, size_t k,
                                                          double *t, unsigned long long *steps)
{
	return fly_piece_k(L, b, k, t, steps);
}

__attribute__((target("avx512f"))) static int fly_piece_avx512(struct lanes *L, const struct batch *b, size_t k,
                                                               double *t, unsigned long long *steps)
{
	return fly_piece_k(L, b, k, t, steps);
}
#endif

static _Atomic int forced_isa = AP_BATCH_ISA_AUTO;

/* Does this CPU (and build) have 'isa'? */
static int isa_available(enum ap_batch_isa isa)
{
	switch (isa) {
	case AP_BATCH_ISA_AUTO:
	case AP_BATCH_ISA_PORTABLE:
		return 1;
#if BATCH_X86
	case AP_BATCH_ISA_AVX2:
		return __builtin_cpu_supports("avx2");
	case AP_BATCH_ISA_AVX512:
		return __builtin_cpu_supports("avx512f");
#else
	default:
		return 0;
#endif
	}
	return 0;
}

/* The instruction set the next batch runs with. */
static enum ap_batch_isa isa_in_use(void)
{
	enum ap_batch_isa isa = forced_isa;

	if (isa != AP_BATCH_ISA_AUTO)
		return isa;
	if (isa_available(AP_BATCH_ISA_AVX512))
		return AP_BATCH_ISA_AVX512;
	return isa_available(AP_BATCH_ISA_AVX2) ? AP_BATCH_ISA_AVX2 : AP_BATCH_ISA_PORTABLE;
}

static fly_piece_fn fly_piece_pick(void)
{
	switch (isa_in_use()) {
#if BATCH_X86
	case AP_BATCH_ISA_AVX512:
		return fly_piece_avx512;
	case AP_BATCH_ISA_AVX2:
		return fly_piece_avx2;
#endif
	default:
		return fly_piece_portable;
	}
}

int ap_batch_set_isa(enum ap_batch_isa isa)
{
	if (!isa_available(isa))
		return -1;
	forced_isa = isa;
	return 0;
}

const char *ap_batch_isa_name(void)
{
	switch (isa_in_use()) {
	case AP_BATCH_ISA_AVX512: return "avx512f";
	case AP_BATCH_ISA_AVX2: return "avx2";
	default: return "portable";
	}
}

int ap_batch_supported(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_flight_opts *o)
{
	size_t i;

	if (o->method != AP_METHOD_EULER || !hold_atmos_ok(atm) || v->nstages < 1 || v->nstages > AP_MAX_STAGES ||
	    ap_vehicle_is_3dof(v) || v->body || o->drag_scale != 1)
		return 0; /* a 3-DOF flight (flight3.c) flies one at a time */
	for (i = 0; i < v->nstages; i++) {
		const struct ap_curve *c = v->stage[i].motor.curve;

		if ((c && !c->constant) || v->stage[i].motor.exit_area > 0)
			return 0;
	}
	return 1;
}

/* The largest value of column 'col' of 't'. */
static double table_max(const struct ap_table *t, size_t col)
{
	double m = 0;
	size_t i;

	for (i = 0; i < t->n; i++)
		m = fmax(m, t->y[col][i]);
	return m;
}

/* Build lane 'l''s pieces from 'v' with mass fractions 'mr'; 0, or -1 when they are not
 * lane 0's in everything but the masses (then the batch flies nothing itself). */
static int lane_pieces(struct batch *b, size_t l, struct ap_vehicle *v, const double *mr)
{
	double m_ign[AP_MAX_STAGES], peak[AP_MAX_STAGES];
	struct ap_diag d;
	size_t k, np;

	if (ap_vehicle_set_mr(v, mr, v->nstages, &d) != AP_OK || count_phases(v) > BATCH_PIECES)
		return -1;
	np = build_phases(v, b->ph[l], m_ign, peak);
	if (l == 0)
		b->np = np;
	if (np != b->np)
		return -1;
	for (k = 0; k < np; k++) {
		const struct phase *p = &b->ph[l][k], *q = &b->ph[0][k];

		if (p->thrust != q->thrust || p->slope != 0 || p->mcurve != 0 || p->t_start != q->t_start ||
		    p->t_end != q->t_end || p->exit_area > 0 || p->stage != q->stage)
			return -1;
	}
	return 0;
}

/* Fly lane 'k' alone. */
static enum ap_status fly_single(const struct ap_vehicle *v, const double *mr, const struct ap_atmos *atm,
                                 const struct ap_aero *aero, const struct ap_flight_opts *o,
                                 struct ap_batch_out *out, struct ap_diag *diag)
{
	struct ap_vehicle vl = *v;
	struct ap_flight_result r;
	enum ap_status st;

	if ((st = ap_vehicle_set_mr(&vl, mr, vl.nstages, diag)) != AP_OK ||
	    (st = ap_flight_run(&vl, atm, aero, o, &r, NULL, diag)) != AP_OK)
		return st;
	*out = (struct ap_batch_out){ r.apogee, r.t_apogee, 0, 1 };
	return AP_OK;
}

/* The lanes at the start: on the pad, the holds where the flight starts. */
static void lanes_init(struct lanes *L, const struct batch *b)
{
	struct hold ha, hc;
	int l;

	memset(L, 0, sizeof *L);
	hold_at(&ha, &b->md.atm->t, 0, AP_ATMOS_TEMP, AP_ATMOS_RHO);
	hold_at(&hc, b->md.cd_tab, 0, 0, 0);
	for (l = 0; l < W; l++) {
		L->alo[l] = ha.lo, L->ahi[l] = ha.hi, L->ax0[l] = ha.x0, L->ai[l] = ha.i;
		L->at[l] = ha.c[0], L->ats[l] = ha.s[0], L->ar[l] = ha.c[1], L->ars[l] = ha.s[1];
		L->clo[l] = hc.lo, L->chi[l] = hc.hi, L->cx0[l] = hc.x0, L->ci[l] = hc.i;
		L->cc[l] = hc.c[0], L->ccs[l] = hc.s[0];
		L->apogee[l] = L->t_apogee[l] = NAN;
		L->on_pad[l] = 1;
		L->active[l] = (size_t)l < b->n;
		if (!L->active[l])
			L->h[l] = 1.0; /* an unused lane keeps still */
	}
}

enum ap_status ap_batch_fly(const struct ap_vehicle *v, const double (*mr)[AP_MAX_STAGES], size_t n,
                            const struct ap_atmos *atm, const struct ap_aero *aero,
                            const struct ap_flight_opts *o, struct ap_batch_out *out, size_t *n_ok,
                            struct ap_diag *diag)
{
	struct batch b;
	struct lanes L;
	fly_piece_fn fly;
	struct ap_vehicle vl = *v;
	enum ap_status st;
	unsigned long long steps = 0;
	double t = 0;
	size_t k, l;
	int rc = 0, batched = n >= 1 && n <= W && ap_batch_supported(v, atm, o);

	if (n_ok)
		*n_ok = 0;
	b.n = n, b.o = o;
	for (l = 0; batched && l < n; l++)
		batched = lane_pieces(&b, l, &vl, mr[l]) == 0;
	if (!batched) {
		for (l = 0; l < n; l++) {
			if ((st = fly_single(v, mr[l], atm, aero, o, &out[l], diag)) != AP_OK)
				return st;
			if (n_ok)
				*n_ok = l + 1;
		}
		return AP_OK;
	}
	b.md = (struct model){ atm, aero->cd, o->drag ? 0.5 * v->ref_area : 0.0, o->gravity != AP_GRAVITY_INVERSE_SQUARE,
	                       o->gravity == AP_GRAVITY_NONE ? 0.0 : AP_G0, 1, 0, 0, 0, &aero->cd, 0, 0 };
	b.k_max = b.md.half_area * table_max(&atm->t, AP_ATMOS_RHO) * table_max(&aero->cd, 0);
	b.t_stop = fmin(o->t_max, AP_FLIGHT_T_CAP);
	b.budget = o->max_steps ? o->max_steps : AP_FLIGHT_MAX_STEPS;
	lanes_init(&L, &b);
	fly = fly_piece_pick();
	for (k = 0; k < b.np && rc == 0; k++) {
		lanes_piece(&L, &b, k, t);
		rc = fly(&L, &b, k, &t, &steps);
		if (rc == 0 && t >= b.t_stop)
			break; /* t_max: each lane's apogee is what it is */
	}
	if (rc < 0)
		return ap_diag_set(diag, AP_ECANCEL, "cancelled at t = %g s", t);
	for (l = 0; l < n; l++) {
		if (L.single[l] && (st = fly_single(v, mr[l], atm, aero, o, &out[l], diag)) != AP_OK)
			return st;
		if (!L.single[l])
			out[l] = (struct ap_batch_out){ L.apogee[l], L.t_apogee[l], L.active[l] ? steps : L.steps[l], 0 };
		if (n_ok)
			*n_ok = l + 1;
	}
	return AP_OK;
}
