/* flight_batch.h: many Euler flights of one vehicle at once, for sweeps (internal to the
 * core). The flights of a mass-fraction grid stage at the same times (burn times do not
 * depend on the masses), so AP_BATCH_WIDTH of them step in lockstep, their states in
 * arrays the compiler vectorises, through the model of flight_model.h (the arithmetic
 * ap_flight_run flies). Only each flight's apogee and its time come out, identical to the
 * bit to ap_flight_run's: a flight the batch cannot fly exactly so is flown by
 * ap_flight_run itself. */
#ifndef AP_FLIGHT_BATCH_H
#define AP_FLIGHT_BATCH_H

#include <stddef.h>

#include "flight.h"

/* Flights per batch: two AVX-512 vectors of doubles, four AVX2 or eight SSE2 ones
 * (measured on the Fig. 5 grid, AVX-512: 8 lanes 6.9 ns per flight-step, 16 lanes 5.0,
 * 32 lanes 6.0). */
#define AP_BATCH_WIDTH 16

struct ap_batch_out {
	double apogee;    /* m, as ap_flight_result.apogee (NAN when it is) */
	double t_apogee;  /* s, as ap_flight_result.t_apogee */
	unsigned long long steps; /* steps flown in the batch (0 when flown singly): it stops a
	                             flight falling from its apogee in the final coast */
	int single;       /* 1 if the flight was flown by ap_flight_run instead */
};

/* Can flights of 'v' with 'o' in 'atm' be batched: Euler without a trace, a linearly
 * interpolated table atmosphere, constant-thrust stages without nozzle exit areas (the
 * paper's)? Others are flown one at a time (the sweep's old way). */
int ap_batch_supported(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_flight_opts *o);

/* Fly 'v' with each of the 'n' (1..AP_BATCH_WIDTH) sets of stage mass fractions 'mr[k]'
 * (v->nstages each) with 'o', into out[0..n). 'v' is not modified. Returns AP_OK, or the
 * first failing flight's status and message (from ap_flight_run, which flies any flight
 * the batch cannot: a non-finite state, a step budget that runs out, ...; and every
 * flight when !ap_batch_supported); AP_ECANCEL soon after *o->cancel is set. '*n_ok'
 * (may be NULL) receives the number of leading flights whose results are in 'out'. */
enum ap_status ap_batch_fly(const struct ap_vehicle *v, const double (*mr)[AP_MAX_STAGES], size_t n,
                            const struct ap_atmos *atm, const struct ap_aero *aero,
                            const struct ap_flight_opts *o, struct ap_batch_out *out, size_t *n_ok,
                            struct ap_diag *diag);

/* The builds of the batch's step loop: each gives the same bits (tests compare them). */
enum ap_batch_isa {
	AP_BATCH_ISA_AUTO,     /* the best this CPU has (the default) */
	AP_BATCH_ISA_PORTABLE, /* the compiler's baseline (SSE2 on x86-64) */
	AP_BATCH_ISA_AVX2,
	AP_BATCH_ISA_AVX512
};

/* For tests and benchmarks: run later batches with 'isa'. Returns 0, or -1 (nothing
 * changed) when this CPU or build lacks it. Set it while no batch is flying. */
int ap_batch_set_isa(enum ap_batch_isa isa);

/* The name of the build batches run with now: "avx512f", "avx2" or "portable". */
const char *ap_batch_isa_name(void);

#endif
