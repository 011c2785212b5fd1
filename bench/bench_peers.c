/* bench_peers.c: `make bench`: apogee beside its peer and its floor, measured in the same
 * run with interleaved rounds (issue 10). The floor: the paper's Euler as a minimal
 * plain-C loop (peer_model.h) against ap_flight_run's Euler. The peer: GSL's odeiv2
 * steppers (only when configure found GSL) on the same model, against apogee's DOPRI5, at
 * the two accuracy levels. A benchmark, not a test: it prints figures and the
 * targets "met" or "NOT met", and never fails on speed. */
#include <config.h>

#include <math.h>
#ifdef __linux__
#include <sched.h>
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "atmos.h"
#include "bench.h"
#include "flight.h"
#include "flight_batch.h"
#include "peer_model.h"
#include "bench_sweep.h"
#include "study.h"
#include "vehicle.h"

#ifdef AP_HAVE_GSL
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#endif

#define EULER_ROUNDS 51
#define METHOD_ROUNDS 11
#define TIMED_FLIGHTS 4   /* flights of a setting timed in a row within a round (after one untimed) */
#define NTOL 19           /* tolerances 1e-3 .. 1e-12 in half decades */
#define NDT 6             /* fixed steps of RK4 */
#define T_CAP 1e5         /* s, a flight that has not come down by then is a bug */

static const double fixed_dt[NDT] = { 1.0, 0.5, 0.2, 0.1, 0.05, 0.02 };
static const double levels[2] = { 1.0, 1e-3 };           /* m: the accuracy levels */
static const double target_us[2] = { 25.0, 60.0 };       /* apogee's time per flight there */
static const double target_ratio[2] = { 2.0, 3.5 };      /* times faster than GSL's best */

/* The median of 'n' values (sorted in place); the smallest into '*best'. */
static double median(double *t, int n, double *best)
{
	qsort(t, (size_t)n, sizeof t[0], bench_cmp_double);
	*best = t[0];
	return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

static const char *verdict(int met)
{
	return met ? "target met" : "target NOT met";
}

/* --- the floor: the paper's Euler, plain C against ap_flight_run -------------------- */

/* One CPU's Euler rounds: the floor and ap_flight_run in turns (which goes first
 * alternating), CPU time; ns per step, median and best, of each into 'ns' (floor median,
 * floor best, apogee median, apogee best), their flights into 'e' and 'r'. */
static void euler_rounds(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                         struct peer_model *pm, double ns[4], struct peer_euler_result *e,
                         struct ap_flight_result *r)
{
	static volatile double sink;
	double tf[EULER_ROUNDS], ta[EULER_ROUNDS], t0;
	struct ap_flight_opts o;
	struct ap_diag d;
	int i, k;

	ap_flight_opts_default(&o);
	for (i = 0; i < EULER_ROUNDS; i++) {
		for (k = 0; k < 2; k++) { /* alternate which goes first */
			if ((i + k) % 2 == 0) {
				t0 = bench_cpu();
				peer_euler(pm, o.dt, T_CAP, e);
				tf[i] = bench_cpu() - t0;
				sink = e->apogee;
			} else {
				t0 = bench_cpu();
				if (ap_flight_run(v, atm, aero, &o, r, NULL, &d) != AP_OK)
					bench_die("bench_peers", &d);
				ta[i] = bench_cpu() - t0;
				sink = r->apogee;
			}
		}
	}
	(void)sink;
	ns[0] = median(tf, EULER_ROUNDS, &ns[1]) / (double)e->steps * 1e9;
	ns[1] = ns[1] / (double)e->steps * 1e9;
	ns[2] = median(ta, EULER_ROUNDS, &ns[3]) / (double)r->steps * 1e9;
	ns[3] = ns[3] / (double)r->steps * 1e9;
}

/* The floor against ap_flight_run's Euler on each CPU this process may run on, pinned to
 * it in turn: this machine's CPUs are virtual, and when the host's other load shares a
 * physical core with one of them, apogee's loop (more instructions per step, run in
 * parallel) slows there by up to a fifth and the floor's (a chain of dependent
 * operations) hardly at all. Without CPU affinity (not Linux), once unpinned. */
static void bench_euler(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                        struct peer_model *pm)
{
	struct ap_flight_opts o;
	struct ap_flight_result r = { 0 };
	struct peer_euler_result e = { 0 };
	double ns[4], worst = 0, fast[2] = { INFINITY, 0 }, slow[2] = { 0, 0 }; /* apogee's, the floor's there */
	int cpu, ncpu = 0, nmet = 0, worst_cpu = -1, pinned_any = 0, fast_cpu = -1, slow_cpu = -1;
#ifdef __linux__
	cpu_set_t all, one;
	const int pin = sched_getaffinity(0, sizeof all, &all) == 0, ncand = pin ? CPU_SETSIZE : 0;
#else
	const int pin = 0, ncand = 0;
#endif

	ap_flight_opts_default(&o);
	printf("Euler, dt = %g s, default vehicle, %d interleaved rounds %s(CPU time; ns per step, median and best):\n",
	       o.dt, EULER_ROUNDS, pin ? "on each CPU in turn, pinned to it where it can be " : "");
	/* the CPUs this process may use, each pinned; then, if none could be, one run unpinned */
	for (cpu = 0; cpu < ncand || (cpu == ncand && ncpu == 0); cpu++) {
		int pinned = 0;

#ifdef __linux__
		if (cpu < ncand) {
			if (!CPU_ISSET(cpu, &all))
				continue;
			CPU_ZERO(&one);
			CPU_SET(cpu, &one);
			if (sched_setaffinity(0, sizeof one, &one) != 0)
				continue;
			pinned = pinned_any = 1;
		}
#endif
		euler_rounds(v, atm, aero, pm, ns, &e, &r);
		ncpu++;
		if (pinned && ns[2] < fast[0])
			fast[0] = ns[2], fast[1] = ns[0], fast_cpu = cpu;
		if (pinned && ns[2] > slow[0])
			slow[0] = ns[2], slow[1] = ns[0], slow_cpu = cpu;
		nmet += ns[2] <= ns[0];
		if (ns[2] / ns[0] > worst)
			worst = ns[2] / ns[0], worst_cpu = pinned ? cpu : -1;
		printf("  %s%d: plain-C floor (peer_model.h) %6.2f (best %6.2f), apogee ap_flight_run %6.2f (best %6.2f): "
		       "%.3fx by the median, %.3fx by the best\n", pinned ? "cpu " : "unpinned run ", pinned ? cpu : 1,
		       ns[0], ns[1], ns[2], ns[3], ns[2] / ns[0], ns[3] / ns[1]);
	}
#ifdef __linux__
	if (pinned_any)
		sched_setaffinity(0, sizeof all, &all);
#endif
	if (pinned_any)
		printf("  apogee / floor, by the median: at most %.3fx (cpu %d); at or below 1x on %d of %d CPUs (target <= 1.00x on "
		       "each: %s)\n", worst, worst_cpu, nmet, ncpu, verdict(nmet == ncpu));
	else
		printf("  apogee / floor, by the median: %.3fx (target <= 1.00x: %s)\n", worst, verdict(nmet == ncpu));
	if (fast_cpu >= 0 && slow_cpu != fast_cpu) {
		/* what the two CPUs' difference says: apogee's loop loses issue slots to a busy
		 * sibling of its virtual CPU on the host, the floor's chain of dependent operations
		 * hardly any (README, Performance) */
		const double ra = slow[0] / fast[0], rf = slow[1] / fast[1];

		printf("  apogee's loop on cpu %d took %.3fx its time on cpu %d, the floor %.3fx%s\n", slow_cpu, ra, fast_cpu, rf,
		       ra > 1.05 && ra - 1 > 2 * (rf - 1) ? ": the host's other load shares that CPU's physical core" : "");
	}
	printf("  %llu steps each; same flight? the floor's highest step end %.4f m at %.2f s; apogee's apogee (located inside its "
	       "step) %.4f m at %.3f s: %+.3e m (%s: within 5 m); impact %.2f s (first step end at h <= 0) / %.3f s\n",
	       e.steps, e.apogee, e.t_apogee, r.apogee, r.t_apogee, r.apogee - e.apogee,
	       fabs(r.apogee - e.apogee) <= 5 ? "agree" : "DISAGREE", e.t_impact, r.t_impact);
}

/* --- sweeps: apogee's batched Euler against single flights and a plain-C batch -------- */

/* Grid 'spec' over 'rounds' interleaved rounds: apogee batched, the plain-C batched
 * floor and (when 'singles') single flights; medians. */
static void bench_sweep_grid(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                             const char *name, const char *spec, int rounds, int singles)
{
	double tb[EULER_ROUNDS], tf[EULER_ROUNDS], ts[EULER_ROUNDS], best, mb, mf, ms = 0, topb, topf, tops = 0;
	unsigned long long sb, sf, ss = 0;
	struct ap_flight_opts o;
	struct grid g;
	int i;

	ap_flight_opts_default(&o);
	grid_make(&g, v, atm, aero, spec);
	for (i = 0; i < rounds; i++) {
		tb[i] = time_batched(v, atm, aero, &o, &g, &sb, &topb);
		tf[i] = time_floor_batched(&g, o.dt, &sf, &topf);
		if (singles)
			ts[i] = time_singles(v, atm, aero, &o, &g, &ss, &tops);
	}
	mb = median(tb, rounds, &best), mf = median(tf, rounds, &best);
	if (singles)
		ms = median(ts, rounds, &best);
	printf("  %s (%s, %zu flights), median of %d rounds:\n", name, spec, g.n, rounds);
	printf("    apogee batched (%d lanes, %s): %6.2f ns per flight-step (%llu steps flown), %7.1f us per flight "
	       "(target <= %.0f ns: %s)\n", AP_BATCH_WIDTH, ap_batch_isa_name(), mb / (double)sb * 1e9, sb,
	       mb / (double)g.n * 1e6, SWEEP_TARGET_NS, mb / (double)sb * 1e9 <= SWEEP_TARGET_NS ? "met" : "NOT met");
	printf("    plain-C batched floor (%d lanes): %6.2f ns per flight-step (%llu steps flown), %7.1f us per flight; "
	       "apogee / floor %.3fx; highest apogee %s\n", PEER_LANES, mf / (double)sf * 1e9, sf, mf / (double)g.n * 1e6,
	       (mb / (double)sb) / (mf / (double)sf), topb == topf ? "the same" : "DIFFERS");
	if (singles)
		printf("    apogee single flights (ap_flight_run): %6.2f ns per step (%llu steps, whole flights), %7.1f us "
		       "per flight; batched is %.1fx faster per flight; highest apogee %s\n", ms / (double)ss * 1e9, ss,
		       ms / (double)g.n * 1e6, ms / mb, tops == topb ? "the same" : "DIFFERS");
	grid_free(&g);
}

static void bench_sweeps(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero)
{
	printf("Euler sweeps (one thread, CPU time; a batched flight stops falling from its apogee):\n");
	bench_sweep_grid(v, atm, aero, "paper's Fig. 5 grid", "half:max:1", 7, 1);
	bench_sweep_grid(v, atm, aero, "a larger grid", "half:max:0.5", 5, 0);
}

/* --- the methods at equal accuracy ----------------------------------------------------- */

enum kind { K_APOGEE, K_GSL };

/* One point on a tolerance ladder: a method and its settings, its apogee error and its
 * times over the rounds. */
struct setting {
	enum kind kind;
	enum ap_method method;    /* K_APOGEE */
	enum ap_until until;      /* K_APOGEE: to the apogee alone (as the GSL peer flies) or the
	                             whole flight with every event */
	int gsl;                  /* K_GSL: index in gsl_types */
	double rtol, atol, dt;    /* dt > 0: a fixed step */
	double err;               /* m, apogee minus the reference */
	unsigned long long evals;
	double t[METHOD_ROUNDS], med, best;
	void *drv, *loc;          /* K_GSL: its driver and apogee locator step */
};

/* A ladder: settings from loose to tight. */
struct ladder {
	char name[48];
	enum kind kind;
	struct setting s[NTOL];
	int n;
	double floor;             /* m, its errors' resolution (resolution()): within it an error counts as 0 */
};

#ifdef AP_HAVE_GSL
static const struct {
	const char *name;
	const gsl_odeiv2_step_type *const *type;
} gsl_types[] = {
	{ "rk4", &gsl_odeiv2_step_rk4 },     { "rkf45", &gsl_odeiv2_step_rkf45 }, { "rkck", &gsl_odeiv2_step_rkck },
	{ "rk8pd", &gsl_odeiv2_step_rk8pd }, { "msadams", &gsl_odeiv2_step_msadams },
};
#define NGSL (sizeof gsl_types / sizeof gsl_types[0])

/* The system's parameters: the model, the phase flying, the tables' last indices. */
struct gsl_ctx {
	const struct peer_model *m;
	const struct peer_phase *p;
	size_t ia, ic;
	unsigned long long evals;
};

static int gsl_rhs(double t, const double y[], double f[], void *params)
{
	struct gsl_ctx *c = params;

	c->evals++;
	f[0] = y[1];
	f[1] = peer_accel(c->m, c->p, t, y[0], y[1], &c->ia, &c->ic);
	return GSL_SUCCESS;
}

/* The apogee inside the step from (t0, y0) of length 'hs' whose end has v1 <= 0 < y0[1]:
 * Newton on v(t0 + tau), each iterate one step of 'loc' from (t0, y0) (dv/dt from its
 * dydt_out). Returns the altitude (m) and sets '*t_ap'; NAN if a step fails. */
static double gsl_apogee(gsl_odeiv2_step *loc, const gsl_odeiv2_system *sys, double t0, const double *y0,
                         double hs, double v1, double *t_ap)
{
	double tau = hs * y0[1] / (y0[1] - v1), y[2], yerr[2], f[2], dtau;
	int it;

	for (it = 0; it < 10; it++) {
		y[0] = y0[0], y[1] = y0[1];
		if (gsl_odeiv2_step_apply(loc, t0, tau, y, yerr, NULL, f, sys) != GSL_SUCCESS)
			return NAN;
		dtau = -y[1] / f[1];
		tau += dtau;
		if (fabs(dtau) < 1e-9)
			break;
	}
	*t_ap = t0 + tau;
	return y[0];
}

/* One flight with GSL: the driver steps to each burnout (gsl_odeiv2_driver_apply, or
 * _apply_fixed_step for a fixed step, the phase cut into equal steps), is reset at each
 * (the right-hand side jumps there) and then steps the coast one evolve step at a time
 * until v turns, where gsl_apogee finds the apogee. 'd' and 'loc' come from the caller,
 * allocated once. Returns the apogee (m), NAN on failure. */
static double gsl_flight(gsl_odeiv2_driver *d, gsl_odeiv2_step *loc, struct gsl_ctx *c, const struct setting *s)
{
	const gsl_odeiv2_system *sys = d->sys;
	double t = 0, y[2] = { 0, 0 }, t_ap;
	size_t k;

	c->ia = c->ic = 0;
	if (gsl_odeiv2_driver_reset_hstart(d, s->dt > 0 ? s->dt : 1e-2) != GSL_SUCCESS)
		return NAN;
	for (k = 0; k + 1 < c->m->nph; k++) {
		const struct peer_phase *p = &c->m->ph[k];
		int st;

		c->p = p;
		gsl_odeiv2_driver_reset(d);
		if (s->dt > 0) {
			unsigned long n = (unsigned long)ceil((p->t_end - t) / s->dt - 1e-9);

			st = gsl_odeiv2_driver_apply_fixed_step(d, &t, (p->t_end - t) / (double)n, n, y);
			t = p->t_end;
		} else {
			st = gsl_odeiv2_driver_apply(d, &t, p->t_end, y);
		}
		if (st != GSL_SUCCESS)
			return NAN;
	}
	c->p = &c->m->ph[k];
	gsl_odeiv2_driver_reset(d);
	while (t < T_CAP) {
		double t0 = t, y0[2] = { y[0], y[1] };
		int st = s->dt > 0 ? gsl_odeiv2_evolve_apply_fixed_step(d->e, d->c, d->s, sys, &t, s->dt, y)
		                   : gsl_odeiv2_evolve_apply(d->e, d->c, d->s, sys, &t, T_CAP, &d->h, y);

		if (st != GSL_SUCCESS)
			return NAN;
		if (y[1] <= 0)
			return gsl_apogee(loc, sys, t0, y0, t - t0, y[1], &t_ap);
	}
	return NAN;
}
#endif

/* Fly setting 's' once: its apogee (m), its evaluations into s->evals. */
static double fly(struct setting *s, const struct ap_vehicle *v, const struct ap_atmos *atm,
                  const struct ap_aero *aero, void *gsl_ctx)
{
	if (s->kind == K_APOGEE) {
		struct ap_flight_opts o;
		struct ap_flight_result r;
		struct ap_diag d;

		ap_flight_opts_default(&o);
		o.method = s->method;
		o.until = s->until;
		if (s->dt > 0)
			o.dt = s->dt;
		else
			o.rtol = s->rtol, o.atol = s->atol;
		if (ap_flight_run(v, atm, aero, &o, &r, NULL, &d) != AP_OK)
			bench_die("bench_peers", &d);
		s->evals = r.rhs_evals;
		return r.apogee;
	}
#ifdef AP_HAVE_GSL
	{
		struct gsl_ctx *c = gsl_ctx;
		double a;

		c->evals = 0;
		a = gsl_flight(s->drv, s->loc, c, s);
		s->evals = c->evals;
		return a;
	}
#else
	(void)gsl_ctx;
	return NAN;
#endif
}

static double ladder_tol(int i)
{
	return pow(10.0, -3.0 - 0.5 * i);
}

static void ladder_add(struct ladder *l, struct setting s)
{
	l->s[l->n++] = s;
}

/* The ladders: apogee's DOPRI5 (flown to the apogee, like the GSL peer, and the whole
 * flight with every event) and GSL's adaptive steppers, with atol = rtol (in m and m/s)
 * and with atol 1e-6; apogee's RK4 and GSL's rk4 at fixed steps. */
static int make_ladders(struct ladder *L, int have_gsl)
{
	const double atols[2] = { 0, 1e-6 }; /* 0: atol = rtol */
	int n = 0, a, i, u;
	unsigned g;

	for (a = 0; a < 2; a++) {
		char an[16];

		snprintf(an, sizeof an, a ? "atol 1e-6" : "atol=rtol");
		for (u = 0; u < 2; u++) { /* to the apogee (the peer's work), then the whole flight */
			L[n] = (struct ladder){ "", K_APOGEE, { { 0 } }, 0, 0 };
			snprintf(L[n].name, sizeof L[n].name, u ? "apogee dopri5 whole flight" : "apogee dopri5 to apogee");
			for (i = 0; i < NTOL; i++)
				ladder_add(&L[n], (struct setting){ .kind = K_APOGEE, .method = AP_METHOD_DOPRI5,
				                                    .until = u ? AP_UNTIL_IMPACT : AP_UNTIL_APOGEE,
				                                    .rtol = ladder_tol(i), .atol = a ? atols[a] : ladder_tol(i) });
			n++;
		}
		for (g = 1; have_gsl && g < 5; g++) {
			L[n] = (struct ladder){ "", K_GSL, { { 0 } }, 0, 0 };
#ifdef AP_HAVE_GSL
			snprintf(L[n].name, sizeof L[n].name, "gsl %s %s", gsl_types[g].name, an);
#endif
			for (i = 0; i < NTOL; i++)
				ladder_add(&L[n], (struct setting){ .kind = K_GSL, .gsl = (int)g, .rtol = ladder_tol(i),
				                                    .atol = a ? atols[a] : ladder_tol(i) });
			n++;
		}
	}
	L[n] = (struct ladder){ "apogee rk4 fixed dt", K_APOGEE, { { 0 } }, 0, 0 };
	for (i = 0; i < NDT; i++)
		ladder_add(&L[n], (struct setting){ .kind = K_APOGEE, .method = AP_METHOD_RK4, .dt = fixed_dt[i] });
	n++;
	if (have_gsl) {
		L[n] = (struct ladder){ "gsl rk4 fixed dt", K_GSL, { { 0 } }, 0, 0 };
		for (i = 0; i < NDT; i++)
			ladder_add(&L[n], (struct setting){ .kind = K_GSL, .gsl = 0, .dt = fixed_dt[i] });
		n++;
	}
	return n;
}

/* A setting's name, for the summary. */
static void setting_name(char *buf, size_t size, const struct ladder *l, const struct setting *s)
{
	if (s->dt > 0)
		snprintf(buf, size, "%s %g s", l->name, s->dt);
	else
		snprintf(buf, size, "%s, rtol %.1e atol %.1e", l->name, s->rtol, s->atol);
}

/* The fastest setting of ladder 'l' that is within 'level' (m) of the reference and from
 * which every tighter setting of the ladder is too (so a lucky cancellation at one
 * tolerance does not count). NULL if none. */
static const struct setting *ladder_reach(const struct ladder *l, double level)
{
	const struct setting *best = NULL;
	int i, first = l->n;

	for (i = l->n - 1; i >= 0 && fabs(l->s[i].err) <= level; i--)
		first = i;
	for (i = first; i < l->n; i++)
		if (!best || l->s[i].med < best->med)
			best = &l->s[i];
	return best;
}

/* The fastest setting of every ladder of kind 'k' reaching 'level' (apogee's: its DOPRI5
 * flown as far as 'until'); its ladder too. */
static const struct setting *kind_reach(const struct ladder *L, int n, enum kind k, enum ap_until until,
                                        double level, const struct ladder **lout)
{
	const struct setting *best = NULL, *s;
	int j;

	for (j = 0; j < n; j++) {
		if (L[j].kind != k ||
		    (k == K_APOGEE && (L[j].s[0].method != AP_METHOD_DOPRI5 || L[j].s[0].until != until)))
			continue;
		s = ladder_reach(&L[j], level);
		if (s && (!best || s->med < best->med))
			best = s, *lout = &L[j];
	}
	return best;
}

static void print_matrix(const struct ladder *L, int from, int n, const char *title)
{
	int i, j;

	printf("%s: |apogee error| (m), median us per flight, rhs evaluations\n", title);
	printf("  %-8s", "tol/dt");
	for (j = from; j < from + n; j++)
		printf(" | %-26.26s", L[j].name);
	printf("\n");
	for (i = 0; i < L[from].n; i++) {
		const struct setting *s0 = &L[from].s[i];

		if (s0->dt > 0)
			printf("  %-8g", s0->dt);
		else
			printf("  %-8.1e", s0->rtol);
		for (j = from; j < from + n; j++) {
			const struct setting *s = &L[j].s[i];

			printf(" | %8.1e %8.1f %8llu", fabs(s->err), s->med * 1e6, s->evals);
		}
		printf("\n");
	}
}

/* The resolution (m) of errors against the reference apogee 'ref', which 'other' (RK4 at
 * another step size) checks: an error at most this cannot be told from 0, so it does not
 * count as growing. The larger of the reference's own uncertainty and what a ladder's
 * tightest tolerance asks of the apogee (rtol 1e-12 of it: a step's relative error there). */
static double resolution(double ref, double other)
{
	return fmax(fabs(other - ref), 1e-12 * fabs(ref));
}

/* The loosest tolerance of ladder 'l' from which its error never grows as the tolerance
 * tightens (each setting's |error| at most the looser one's, or within its floor), to the
 * end of the ladder; comparing settings 'by' apart (1: every half decade,
 * 2: every decade, from the last). */
static double monotone_from_by(const struct ladder *l, int by)
{
	int i = l->n - 1;

	while (i - by >= 0 && (fabs(l->s[i].err) <= fabs(l->s[i - by].err) || fabs(l->s[i].err) <= l->floor))
		i -= by;
	return l->s[i].rtol;
}

static double monotone_from(const struct ladder *l)
{
	return monotone_from_by(l, 1);
}

/* The target line for ladder 'l' (atol = rtol): does its error fall decade by decade over
 * the whole ladder, down to its resolution? */
static void monotone_verdict(const char *indent, const struct ladder *l)
{
	const double from = monotone_from_by(l, 2);

	printf("%starget: the error falls decade by decade from rtol %.0e to %.0e (errors within %.1e m, the "
	       "reference's uncertainty or rtol 1e-12 of the apogee, count as 0): %s",
	       indent, l->s[0].rtol, l->s[l->n - 1].rtol, l->floor, verdict(from == l->s[0].rtol));
	if (from != l->s[0].rtol)
		printf(" (only from rtol %.1e)", from);
	printf("\n");
}

static void summary(const struct ladder *L, int n, int have_gsl)
{
	int k, j;

	for (k = 0; k < 2; k++) {
		const struct ladder *la = NULL, *lw = NULL, *lg = NULL;
		const struct setting *a = kind_reach(L, n, K_APOGEE, AP_UNTIL_APOGEE, levels[k], &la);
		const struct setting *w = kind_reach(L, n, K_APOGEE, AP_UNTIL_IMPACT, levels[k], &lw);
		const struct setting *g = have_gsl ? kind_reach(L, n, K_GSL, AP_UNTIL_IMPACT, levels[k], &lg) : NULL;
		char name[128];

		printf("accuracy %g m (the fastest setting within it from which every tighter one is too):\n", levels[k]);
		if (a) {
			setting_name(name, sizeof name, la, a);
			printf("  apogee: %s: %.1f us median (best %.1f), error %+.2e m, %llu evaluations, %.0f ns each "
			       "(<= %g us: %s)\n", name, a->med * 1e6, a->best * 1e6, a->err, a->evals,
			       a->med / (double)a->evals * 1e9, target_us[k], verdict(a->med * 1e6 <= target_us[k]));
		} else {
			printf("  apogee: no DOPRI5 setting reaches it (target <= %g us: NOT met)\n", target_us[k]);
		}
		if (w) {
			setting_name(name, sizeof name, lw, w);
			printf("  apogee, the whole flight (impact, the maxima, the losses too): %s: %.1f us median, "
			       "error %+.2e m, %llu evaluations\n", name, w->med * 1e6, w->err, w->evals);
		}
		if (g) {
			setting_name(name, sizeof name, lg, g);
			printf("  GSL:    %s: %.1f us median (best %.1f), error %+.2e m, %llu evaluations, %.0f ns each\n",
			       name, g->med * 1e6, g->best * 1e6, g->err, g->evals, g->med / (double)g->evals * 1e9);
		} else if (have_gsl) {
			printf("  GSL:    no setting reaches it\n");
		}
		if (a && g) {
			printf("  apogee's speed-up over GSL's best, both to the apogee (GSL's time / apogee's): median "
			       "%.2fx, best %.2fx (>= %gx: %s)\n", g->med / a->med, g->best / a->best, target_ratio[k],
			       verdict(g->med / a->med >= target_ratio[k]));
			if (k == 0) /* bench_flight flies it: 3 s on 2 threads is the target */
				printf("  the 3-D sweep's 188,328 flights at these times on 2 threads: apogee %.2f s, GSL %.2f s\n",
				       188328 * a->med / 2, 188328 * g->med / 2);
		}
		else
			printf("  ratio to GSL: n/a (%s)\n", have_gsl ? "one side reaches no setting" : "GSL peer skipped");
	}
	for (j = 0; j < n; j++)
		if (L[j].kind == K_APOGEE && L[j].s[0].method == AP_METHOD_DOPRI5) {
			printf("%s, %s: the error falls monotonically from rtol %.1e to %.1e (by decades: from %.1e)%s\n",
			       L[j].name, L[j].s[0].atol == L[j].s[0].rtol ? "atol = rtol" : "atol 1e-6", monotone_from(&L[j]),
			       L[j].s[L[j].n - 1].rtol, monotone_from_by(&L[j], 2),
			       L[j].s[0].atol == L[j].s[0].rtol ? "" : " (atol 1e-6 m/s holds the error near its level: "
			                                               "the tolerance does not tighten there)");
			if (L[j].s[0].atol == L[j].s[0].rtol)
				monotone_verdict("  ", &L[j]);
		}
}

/* The converged apogee: apogee's RK4 at dt = 0.001 s; cross-checked against apogee's
 * DOPRI5 at rtol 1e-12 (atol 1e-9) and, with GSL, rk8pd at 1e-13, which share none of
 * its stepping. Its resolution (RK4 at dt 0.002 s the other) into '*floor'. */
static double reference(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                        void *ctx, int have_gsl, struct setting *gchk, double *floor)
{
	struct setting rk4 = { .kind = K_APOGEE, .method = AP_METHOD_RK4, .dt = 0.001 };
	struct setting rk4b = { .kind = K_APOGEE, .method = AP_METHOD_RK4, .dt = 0.002 };
	struct setting dp = { .kind = K_APOGEE, .method = AP_METHOD_DOPRI5, .rtol = 1e-12, .atol = 1e-9 };
	double ref = fly(&rk4, v, atm, aero, ctx), a2 = fly(&rk4b, v, atm, aero, ctx), ad = fly(&dp, v, atm, aero, ctx);

	*floor = resolution(ref, a2);
	printf("reference apogee: apogee rk4 dt 0.001 s: %.6f m (rk4 dt 0.002 s: %+.2e m; dopri5 rtol 1e-12 atol "
	       "1e-9: %+.2e m", ref, a2 - ref, ad - ref);
	if (have_gsl)
		printf("; gsl rk8pd 1e-13: %+.2e m", fly(gchk, v, atm, aero, ctx) - ref);
	printf(")\n");
	return ref;
}

static void bench_methods(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                          struct peer_model *pm)
{
	static struct ladder L[16];
	struct setting gchk = { .kind = K_GSL, .gsl = 3, .rtol = 1e-13, .atol = 1e-13 };
	void *ctx = NULL;
	int have_gsl = 0, n, i, j, r, k, first, varied = 0;
	unsigned long long cpus = 0; /* bit k: a round ran on CPU k (below 64) */
	double ref, t0, a;
#ifdef AP_HAVE_GSL
	static struct gsl_ctx c;
	static gsl_odeiv2_system sys = { gsl_rhs, NULL, 2, &c };
	gsl_odeiv2_step *loc[NGSL];
	unsigned g;

	gsl_set_error_handler_off();
	c.m = pm, c.p = &pm->ph[0], ctx = &c, have_gsl = 1;
	for (g = 0; g < NGSL; g++)
		loc[g] = gsl_odeiv2_step_alloc(g == 4 ? gsl_odeiv2_step_rk8pd : *gsl_types[g].type, 2);
#else
	(void)pm;
	printf("GSL peer: skipped (configure found no GSL through pkg-config: apt-get install libgsl-dev, "
	       "then re-run ./configure)\n");
#endif
	n = make_ladders(L, have_gsl);
#ifdef AP_HAVE_GSL
	gchk.drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-2, 1e-13, 1e-13);
	gchk.loc = loc[3];
	for (j = 0; j < n; j++)
		for (i = 0; i < L[j].n; i++) {
			struct setting *s = &L[j].s[i];

			if (s->kind != K_GSL)
				continue;
			/* a fixed step's control (tolerance 1, never reached) only lets every step through */
			s->drv = gsl_odeiv2_driver_alloc_y_new(&sys, *gsl_types[s->gsl].type, s->dt > 0 ? s->dt : 1e-2,
			                                       s->dt > 0 ? 1 : s->atol, s->dt > 0 ? 1 : s->rtol);
			s->loc = loc[s->gsl];
		}
#endif
	ref = reference(v, atm, aero, ctx, have_gsl, &gchk, &L[0].floor);
	for (j = 1; j < n; j++)
		L[j].floor = L[0].floor;
	/* every setting once a round, so a slow spell of the machine hits all alike; within a
	 * round a setting flies once untimed (its code and tables back in the caches, as in a
	 * sweep: the first flight after another method's pays for their eviction), then
	 * TIMED_FLIGHTS times in a row between two reads of the CPU clock, which here costs
	 * 1.6 us a read (a system call in this VM), more than a tenth of a fast flight */
	for (r = 0; r < METHOD_ROUNDS; r++)
		for (j = 0; j < n; j++)
			for (i = 0; i < L[j].n; i++) {
				struct setting *s = &L[j].s[i];
				int w;

#ifdef __linux__
				int on = sched_getcpu();

				if (on >= 0 && on < 64)
					cpus |= 1ull << on; /* which CPUs the rounds ran on: see bench_euler */
#endif
				a = fly(s, v, atm, aero, ctx);
				varied += r > 0 && a - ref != s->err;
				s->err = a - ref;
				t0 = bench_cpu();
				for (w = 0; w < TIMED_FLIGHTS; w++) {
					a = fly(s, v, atm, aero, ctx);
					varied += a - ref != s->err;
				}
				s->t[r] = (bench_cpu() - t0) / TIMED_FLIGHTS;
			}
	for (j = 0; j < n; j++)
		for (i = 0; i < L[j].n; i++)
			L[j].s[i].med = median(L[j].s[i].t, METHOD_ROUNDS, &L[j].s[i].best);
	printf("methods on the default vehicle, %d rounds (every setting once a round: one flight untimed, then %d in a "
	       "row timed together, CPU time", METHOD_ROUNDS, TIMED_FLIGHTS);
	for (k = 0, first = 1; k < 64; k++)
		if (cpus >> k & 1u)
			printf("%s%d", first ? "; on cpu " : ", ", k), first = 0;
	printf(")%s:\n", varied ? ", WARNING: some apogees differed between rounds" : "");
	i = have_gsl ? 6 : 2;
	print_matrix(L, 0, i, "atol = rtol");
	print_matrix(L, i, i, "atol = 1e-6");
	print_matrix(L, 2 * i, have_gsl ? 2 : 1,
	             have_gsl ? "fixed steps (gsl rk4 steps twice by half and once whole, for its error estimate)"
	                      : "fixed steps");
	summary(L, n, have_gsl);
#ifdef AP_HAVE_GSL
	for (j = 0; j < n; j++)
		for (i = 0; i < L[j].n; i++)
			if (L[j].s[i].drv)
				gsl_odeiv2_driver_free(L[j].s[i].drv);
	gsl_odeiv2_driver_free(gchk.drv);
	for (g = 0; g < NGSL; g++)
		gsl_odeiv2_step_free(loc[g]);
#endif
}

/* --- three other vehicles: is DOPRI5's error monotone there too, and within 1 m at the
 * defaults? ------------------------------------------------------------------------------ */

#define VEHICLE_ROUNDS 3

/* One other vehicle: its reference, the default options' error, the to-apogee ladder at
 * atol = rtol (its monotone range, and where it reaches 1 m and 1 mm). */
static void bench_vehicle(const char *what, const struct ap_vehicle *v, const struct ap_atmos *atm,
                          const struct ap_aero *aero)
{
	struct setting rk4 = { .kind = K_APOGEE, .method = AP_METHOD_RK4, .dt = 0.001 };
	struct setting dp = { .kind = K_APOGEE, .method = AP_METHOD_DOPRI5, .rtol = 1e-12, .atol = 1e-9 };
	struct setting def = { .kind = K_APOGEE, .method = AP_METHOD_DOPRI5, .rtol = 1e-9, .atol = 1e-6 };
	struct setting rk4q = { .kind = K_APOGEE, .method = AP_METHOD_RK4, .dt = 0.00025 };
	static struct ladder l;
	double ref, ad, a, t0, rq;
	int i, r, k;

	l = (struct ladder){ "apogee dopri5 to apogee", K_APOGEE, { { 0 } }, 0, 0 };
	for (i = 0; i < NTOL; i++)
		ladder_add(&l, (struct setting){ .kind = K_APOGEE, .method = AP_METHOD_DOPRI5, .until = AP_UNTIL_APOGEE,
		                                 .rtol = ladder_tol(i), .atol = ladder_tol(i) });
	ref = fly(&rk4, v, atm, aero, NULL);
	rq = fly(&rk4q, v, atm, aero, NULL);
	l.floor = resolution(ref, rq);
	ad = fly(&dp, v, atm, aero, NULL);
	a = fly(&def, v, atm, aero, NULL);
	for (r = 0; r < VEHICLE_ROUNDS; r++)
		for (i = 0; i < l.n; i++) {
			t0 = bench_cpu();
			l.s[i].err = fly(&l.s[i], v, atm, aero, NULL) - ref;
			l.s[i].t[r] = bench_cpu() - t0;
		}
	for (i = 0; i < l.n; i++)
		l.s[i].med = median(l.s[i].t, VEHICLE_ROUNDS, &l.s[i].best);
	printf("  %s: reference %.3f m (rk4 dt 0.001 s; rk4 dt 0.00025 s: %+.1e m; dopri5 rtol 1e-12: %+.1e m)\n", what,
	       ref, rq - ref, ad - ref);
	printf("    defaults (dopri5 rtol 1e-9, atol 1e-6, whole flight): error %+.2e m (within 1 m: %s)\n", a - ref,
	       fabs(a - ref) <= 1 ? "yes" : "NO");
	printf("    to the apogee, atol = rtol: the error falls monotonically from rtol %.1e to %.1e (by decades: from "
	       "%.1e)", monotone_from(&l), l.s[l.n - 1].rtol, monotone_from_by(&l, 2));
	for (k = 0; k < 2; k++) {
		const struct setting *s = ladder_reach(&l, levels[k]);

		if (s)
			printf("; %g m from rtol %.1e, %.1f us", levels[k], s->rtol, s->med * 1e6);
		else
			printf("; %g m never", levels[k]);
	}
	printf("\n    |error| by rtol 1e-3 .. 1e-12:");
	for (i = 0; i < l.n; i++)
		printf(" %.0e", fabs(l.s[i].err));
	printf("\n");
	monotone_verdict("    ", &l);
}

static void bench_vehicles(const char *src, const struct ap_vehicle *v, const struct ap_atmos *atm,
                           const struct ap_aero *aero)
{
	char path[4096], mdir[4096];
	struct ap_vehicle nz, light = *v;
	struct ap_atmos us;
	struct ap_diag d;

	printf("three other vehicles (dopri5; %d rounds):\n", VEHICLE_ROUNDS);
	snprintf(path, sizeof path, "%s/data/vehicles/pegasus-xl-nozzles.ini", src);
	snprintf(mdir, sizeof mdir, "%s/data/motors", src);
	if (ap_vehicle_load(&nz, path, mdir, &d) != AP_OK)
		bench_die("bench_peers", &d);
	bench_vehicle("pegasus-xl-nozzles (shaped thrust curves, back-pressure)", &nz, atm, aero);
	ap_vehicle_free(&nz);
	snprintf(path, sizeof path, "%s/data", src);
	if (ap_atmos_load_us1976(&us, path, &d) != AP_OK)
		bench_die("bench_peers", &d);
	bench_vehicle("pegasus-xl in the U.S. Standard Atmosphere 1976", v, &us, aero);
	ap_atmos_free(&us);
	if (ap_vehicle_set_payload(&light, 1000, &d) != AP_OK)
		bench_die("bench_peers", &d);
	bench_vehicle("pegasus-xl with a 1000 kg payload (a 3,365 km apogee)", &light, atm, aero);
}

int main(void)
{
	const char *src = bench_srcdir();
	struct ap_vehicle v;
	struct ap_atmos atm;
	struct ap_aero aero;
	struct peer_model pm;
	double load[3] = { NAN, NAN, NAN };

	bench_load_default("bench_peers", &v, &atm, &aero);
	if (peer_model_init(&pm, &v, &atm, &aero) != 0) {
		fprintf(stderr, "bench_peers: %s is not a linear table atmosphere\n", atm.path);
		return 1;
	}
	getloadavg(load, 3);
	printf("peers and floors (load average %.2f %.2f %.2f on %ld cores)\n", load[0], load[1], load[2],
	       sysconf(_SC_NPROCESSORS_ONLN));
	bench_euler(&v, &atm, &aero, &pm);
	bench_sweeps(&v, &atm, &aero);
	bench_methods(&v, &atm, &aero, &pm);
	bench_vehicles(src, &v, &atm, &aero);
	ap_atmos_free(&atm);
	ap_aero_free(&aero);
	ap_vehicle_free(&v);
	return 0;
}
