/* rng.h: reproducible random numbers for dispersions (issue 12): Philox4x32-10, the
 * counter-based generator of Salmon, Moraes, Dror and Shaw ("Parallel random numbers: as
 * easy as 1, 2, 3", SC'11; Random123), checked against its published known-answer
 * vectors. A sample's numbers are a pure function of (seed, sample index, input name), so
 * any thread, shard, rank or resumed run draws the same ones. */
#ifndef AP_RNG_H
#define AP_RNG_H

#include <stdint.h>

#include "status.h"

/* One Philox4x32 block of 10 rounds: out = philox(ctr, key). */
void ap_philox4x32_10(const uint32_t ctr[4], const uint32_t key[2], uint32_t out[4]);

/* 64-bit FNV-1a of 's': an input name's part of the key. */
uint64_t ap_rng_name_hash(const char *s);

/* The k-th uniform double in (0, 1) (never 0 or 1: 52 bits of one
 * Philox block's words 0 and 1, offset by half a step: (m + 1/2) 2^-52) of the
 * stream keyed by 'seed' (the key) and counted by (sample, name_hash, k). */
double ap_rng_uniform(uint64_t seed, uint64_t sample, uint64_t name_hash, uint32_t k);

/* The standard normal quantile Phi^-1(p) for p in (0, 1), to full double precision
 * (Wichura's AS 241, PPND16); -INFINITY/INFINITY at 0/1, NAN outside. */
double ap_norm_quantile(double p);

/* Phi(x), the standard normal distribution function (erfc-based, accurate in the tails). */
double ap_norm_cdf(double x);

enum ap_dist_kind { AP_DIST_NORMAL, AP_DIST_TRUNCNORMAL, AP_DIST_UNIFORM, AP_DIST_TRIANGULAR };

/* A distribution of a deviation around a nominal value: normal SD; truncnormal SD LO HI
 * (LO < HI, the normal cut to [LO, HI]); uniform LO HI; triangular LO MODE HI. */
struct ap_dist {
	enum ap_dist_kind kind;
	double sd, lo, hi, mode;
};

/* Parse "normal 0.01", "truncnormal 0.01 -0.02 0.02", "uniform -0.1 0.1",
 * "triangular -1 0 2": AP_EINVAL naming the text and the valid forms (SD > 0, LO < HI,
 * LO <= MODE <= HI, finite numbers, the right count). */
enum ap_status ap_dist_parse(struct ap_dist *d, const char *text, struct ap_diag *diag);

/* The 'u'-quantile of 'd' (u in [0, 1]; 0 and 1 give the support's ends, infinite for the
 * normal): the inverse distribution function every draw goes through. */
double ap_dist_quantile(const struct ap_dist *d, double u);

/* A draw from 'd' by inversion of the uniform ap_rng_uniform(seed, sample, name_hash, 0)
 * (one uniform per draw: the truncated normal inverts within [Phi(LO/SD), Phi(HI/SD)]). */
double ap_dist_draw(const struct ap_dist *d, uint64_t seed, uint64_t sample, uint64_t name_hash);

/* The distribution's mean and standard deviation (closed forms). */
double ap_dist_mean(const struct ap_dist *d);
double ap_dist_sd(const struct ap_dist *d);

#endif
