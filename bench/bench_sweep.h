/* bench_sweep.h: what bench_peers and bench_flight share to time Euler sweeps: a grid's
 * flights (mass fractions and plain-C models), flown by apogee's batches (ap_batch_fly),
 * by the plain-C batched floor (peer_model.h) and singly (ap_flight_run), in CPU time. */
#ifndef AP_BENCH_SWEEP_H
#define AP_BENCH_SWEEP_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "flight.h"
#include "flight_batch.h"
#include "peer_model.h"
#include "study.h"

#ifndef T_CAP
#define T_CAP 1e5 /* s, a flight that has not come down by then is a bug */
#endif

#define SWEEP_TARGET_NS 6.0 /* issue 10: <= 6 ns per flight-step in sweeps */

/* A grid's flights: their mass fractions and plain-C models. */
struct grid {
	size_t n;
	double (*mr)[AP_MAX_STAGES];
	struct peer_model *pm;
	const struct peer_model **pp;
};

static inline void grid_make(struct grid *g, const struct ap_vehicle *v, const struct ap_atmos *atm,
                      const struct ap_aero *aero, const char *spec)
{
	struct ap_range r[3];
	struct ap_vehicle vl = *v;
	struct ap_diag d;
	size_t i, k;

	for (k = 0; k < 3; k++)
		if (ap_range_parse(&r[k], spec, v->stage[k].mr_max, k + 1, &d) != AP_OK)
			bench_die("bench", &d);
	g->n = ap_sweep_count(r, 3);
	g->mr = calloc(g->n, sizeof *g->mr);
	g->pm = calloc(g->n, sizeof *g->pm);
	g->pp = calloc(g->n, sizeof *g->pp);
	if (!g->mr || !g->pm || !g->pp) {
		fprintf(stderr, "bench: out of memory\n");
		exit(1);
	}
	for (i = 0; i < g->n; i++) {
		size_t idx = i;

		for (k = 3; k-- > 0; idx /= ap_range_count(&r[k]))
			g->mr[i][k] = ap_range_value(&r[k], idx % ap_range_count(&r[k]));
		if (ap_vehicle_set_mr(&vl, g->mr[i], 3, &d) != AP_OK)
			bench_die("bench", &d);
		peer_model_init(&g->pm[i], &vl, atm, aero);
		g->pp[i] = &g->pm[i];
	}
}

static inline void grid_free(struct grid *g)
{
	free(g->mr);
	free(g->pm);
	free(g->pp);
}

/* apogee's batches over grid 'g': CPU seconds; lane-steps into '*steps', the highest
 * apogee into '*top'. */
static inline double time_batched(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                           const struct ap_flight_opts *o, const struct grid *g, unsigned long long *steps,
                           double *top)
{
	double t0 = bench_cpu();
	struct ap_batch_out out[AP_BATCH_WIDTH];
	struct ap_diag d;
	size_t i, k, n;

	*steps = 0, *top = 0;
	for (i = 0; i < g->n; i += n) {
		n = g->n - i < AP_BATCH_WIDTH ? g->n - i : AP_BATCH_WIDTH;
		if (ap_batch_fly(v, (const double (*)[AP_MAX_STAGES])g->mr + i, n, atm, aero, o, out, NULL, &d) != AP_OK)
			bench_die("bench", &d);
		for (k = 0; k < n; k++)
			*steps += out[k].steps, *top = fmax(*top, out[k].apogee);
	}
	return bench_cpu() - t0;
}

/* The plain-C batched floor over 'g' (PEER_LANES at a time), as time_batched. */
static inline double time_floor_batched(const struct grid *g, double dt, unsigned long long *steps, double *top)
{
	double t0 = bench_cpu();
	struct peer_euler_result r[PEER_LANES];
	unsigned long long s;
	size_t i, k, n;

	*steps = 0, *top = 0;
	for (i = 0; i < g->n; i += n) {
		n = g->n - i < PEER_LANES ? g->n - i : PEER_LANES;
		peer_euler_batch(g->pp + i, n, dt, T_CAP, r, &s);
		*steps += s;
		for (k = 0; k < n; k++)
			*top = fmax(*top, r[k].apogee);
	}
	return bench_cpu() - t0;
}

/* Single flights (ap_flight_run) over 'g', as time_batched (whole flights' steps). */
static inline double time_singles(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                           const struct ap_flight_opts *o, const struct grid *g, unsigned long long *steps,
                           double *top)
{
	double t0 = bench_cpu();
	struct ap_vehicle vl = *v;
	struct ap_flight_result r;
	struct ap_diag d;
	size_t i;

	*steps = 0, *top = 0;
	for (i = 0; i < g->n; i++) {
		if (ap_vehicle_set_mr(&vl, g->mr[i], 3, &d) != AP_OK || ap_flight_run(&vl, atm, aero, o, &r, NULL, &d) != AP_OK)
			bench_die("bench", &d);
		*steps += r.steps, *top = fmax(*top, r.apogee);
	}
	return bench_cpu() - t0;
}

#endif
