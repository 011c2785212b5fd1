/* dispersion.h: Monte Carlo dispersions (issue 12): a definition (INI: the uncertain
 * inputs and their distributions, the sample count, the seed, thresholds), each sample's
 * inputs drawn by a counter-based generator keyed by (seed, sample, input name), the
 * samples flown on threads and handed on in index order, and the summary statistics.
 * Sample i's inputs are a pure function of the definition and i, so one run, N threads,
 * shards and a resumed run all fly the same flights. No I/O beyond reading the
 * definition. */
#ifndef AP_DISPERSION_H
#define AP_DISPERSION_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "flight.h"
#include "inputs.h"
#include "rng.h"
#include "stats.h"
#include "status.h"
#include "vehicle.h"

#define AP_DISP_MAX_INPUTS 64
#define AP_DISP_MAX_THRESHOLDS 16
#define AP_DISP_MAX_REASONS 16
/* The most samples a definition may ask for (10^9: about 72 GB of summary doubles). */
#define AP_DISP_MAX_SAMPLES 1000000000ULL

/* The outputs of one sample, in this order; the last four only for a 3-DOF flight. */
enum ap_disp_output {
	AP_DISP_APOGEE, AP_DISP_T_APOGEE, AP_DISP_Q_MAX, AP_DISP_ACCEL_MAX, AP_DISP_T_IMPACT,
	AP_DISP_DOWNRANGE, AP_DISP_LATITUDE, AP_DISP_LONGITUDE, AP_DISP_PERIGEE,
	AP_DISP_NOUT
};
#define AP_DISP_NOUT_1D 5

/* "apogee_m", "t_apogee_s", "q_max_ascent_pa", "accel_max_ascent_g0", "t_impact_s",
 * "impact_downrange_m", "impact_latitude_deg", "impact_longitude_deg", "perigee_alt_m". */
const char *ap_disp_output_name(size_t k);
/* The output named 'name', or -1. */
int ap_disp_output_parse(const char *name);

struct ap_disp_input {
	char name[48];         /* as written, e.g. "stage1.thrust_scale" */
	char dist_text[160];   /* the distribution as written, e.g. "normal 0.01" */
	struct ap_dist dist;
	int line;              /* its line in the definition */
	uint64_t hash;         /* ap_rng_name_hash(name) */
	/* set by ap_disp_bind: */
	struct ap_input in;
	int scale;             /* a _scale: the value is 1 + draw */
	double nominal;        /* the value at no deviation */
};

enum ap_disp_op { AP_DISP_GE, AP_DISP_GT, AP_DISP_LE, AP_DISP_LT };

/* threshold.NAME = OUTPUT OP VALUE, e.g. threshold.apogee = apogee_m >= 1.1e6 */
struct ap_disp_threshold {
	char name[48];         /* NAME (after "threshold.") */
	int output;            /* enum ap_disp_output */
	enum ap_disp_op op;
	double value;
	int line;
};

/* Parse threshold 'name''s test "OUTPUT OP VALUE" (OP >=, >, <= or <) into 't'; AP_EDATA
 * naming what is valid. */
enum ap_status ap_disp_threshold_parse(struct ap_disp_threshold *t, const char *name, const char *value,
                                       struct ap_diag *diag);

struct ap_disp_def {
	char path[4096];
	size_t samples;        /* samples = N (1 .. AP_DISP_MAX_SAMPLES) */
	uint64_t seed;         /* seed = S (0 .. 2^64 - 1) */
	int have_seed;
	/* stop = PNN OUTPUT WIDTH (optional): stop at the first check count (ap_disp_is_check)
	 * at which that percentile's 95 % interval over the samples so far is narrower than
	 * WIDTH (the output's units); a whole run only */
	int have_stop, stop_line;
	size_t stop_p;         /* its index in ap_stats_p */
	int stop_output;
	double stop_width;
	char stop_text[96];    /* "P5 apogee_m 500" */
	size_t ninputs;
	struct ap_disp_input input[AP_DISP_MAX_INPUTS];
	size_t nthresholds;
	struct ap_disp_threshold threshold[AP_DISP_MAX_THRESHOLDS];
	/* [report] (optional): the model, as a report definition names it */
	char vehicle[4096];    /* "" : not given */
	double payload;        /* kg; NAN: not given */
	struct ap_flight_opts opts; /* method (default dopri5 at its defaults), dt, rtol, atol */
	int method_given, dt_given, rtol_given, atol_given;
	/* set by ap_disp_bind: */
	size_t nout;           /* AP_DISP_NOUT_1D, or AP_DISP_NOUT for a 3-DOF flight */
};

/* Load definition 'path' into 'd' (overwritten). Errors (AP_EDATA) read "path:line: ..."
 * naming the value and what is valid: a missing [dispersion], samples or seed, an
 * unknown section or key, a bad distribution, a threshold that is not OUTPUT OP VALUE. */
enum ap_status ap_disp_def_load(struct ap_disp_def *d, const char *path, struct ap_diag *diag);

/* The same a key at a time, for a [dispersion] section inside another file (a report
 * definition, whose parser calls these): 'd' ready for the keys of file 'path', one
 * [dispersion] key (its error without the "path:line: " the caller's parser adds), and
 * the check that samples and seed were given (an error naming 'path'). */
void ap_disp_def_init(struct ap_disp_def *d, const char *path);
enum ap_status ap_disp_def_key(struct ap_disp_def *d, const char *key, const char *value, int line,
                               struct ap_diag *diag);
enum ap_status ap_disp_def_finish(struct ap_disp_def *d, struct ap_diag *diag);

/* Does input 'in' look like a factor written where its deviation belongs? A NAME ending
 * in _scale takes deviations from 1, so every draw of a distribution whose lower end is at
 * or above +0.5 makes a factor of 1.5 or more: "cd_scale = uniform 0.9 1.1" is Cd x 1.9
 * to 2.1 (x 0.9 to 1.1 is "uniform -0.1 0.1"). Writes a warning's text (no "path:line: ")
 * into 'buf' and returns 1 if so; 0 else. A deliberate bias of that size stays possible:
 * this is a warning, not an error. */
int ap_disp_input_suspect(const struct ap_disp_input *in, char *buf, size_t size);

/* Resolve the inputs' names on the nominal vehicle 'v' with options 'o' (their nominal
 * values, which outputs the flight has). AP_EDATA naming the file and line of an unknown
 * input, or of a threshold on a 3-DOF output of a vertical flight. */
enum ap_status ap_disp_bind(struct ap_disp_def *d, const struct ap_vehicle *v, const struct ap_flight_opts *o,
                            struct ap_diag *diag);

/* A 64-bit digest of what decides the samples and the summary: samples, seed, every
 * input (name, distribution, nominal), every threshold, the vehicle's name and mass, and
 * the flight options 'o'. Shards of one definition share it. After ap_disp_bind. */
uint64_t ap_disp_def_hash(const struct ap_disp_def *d, const struct ap_vehicle *v, const struct ap_flight_opts *o);

/* Sample 'i''s input values: nominal + draw (1 + draw for a scale), d->ninputs of them. */
void ap_disp_sample_values(const struct ap_disp_def *d, uint64_t i, double *values);

/* One sample flown. */
struct ap_disp_sample {
	uint64_t index;
	double value[AP_DISP_MAX_INPUTS];  /* the inputs' values */
	double out[AP_DISP_NOUT];          /* the outputs (NAN: not reached, or a failure) */
	int failed;                        /* the inputs were refused or the flight failed */
	char reason[64];                   /* failed: a short class ("input out of range: NAME",
	                                      "flight: simulation failed") */
	char error[AP_DIAG_MAX];           /* failed: the message */
};

/* Fly sample 'i' of 'd' on 'v' (the nominal vehicle, not modified) with 'o'. A refused
 * input or a failed flight is recorded in 's' (failed 1), not returned: the return is
 * AP_OK, or AP_ECANCEL when the flight was cancelled. */
enum ap_status ap_disp_fly(const struct ap_disp_def *d, const struct ap_vehicle *v, const struct ap_atmos *atm,
                           const struct ap_aero *aero, const struct ap_flight_opts *o, uint64_t i,
                           struct ap_disp_sample *s);

/* Called with each sample in index order from whichever thread completes the order; a
 * negative return stops the run with AP_EIO (the function keeps its own message), a
 * positive one stops it there with AP_OK (no later sample is handed on). */
typedef int (*ap_disp_sample_fn)(void *user, const struct ap_disp_sample *s);

/* Fly the samples first, first + stride, ... ('count' of them) on 'threads' threads,
 * handing each to 'fn' in that order through a bounded reorder window. 'progress' (may
 * be NULL) is called from the caller's thread. AP_ECANCEL soon after *o->cancel is set. */
enum ap_status ap_disp_run(const struct ap_disp_def *d, const struct ap_vehicle *v, const struct ap_atmos *atm,
                           const struct ap_aero *aero, const struct ap_flight_opts *o, uint64_t first,
                           uint64_t stride, size_t count, unsigned threads, ap_disp_sample_fn fn, void *fn_user,
                           void (*progress)(void *user, size_t done, size_t total), void *progress_user,
                           struct ap_diag *diag);

/* The samples whose outputs a summary keeps in memory. A run of more spills every
 * output to a temporary file (one per output, 8 bytes a sample, in the folder the
 * accumulator is given, unlinked at once so that nothing is left behind), and its
 * statistics come from passes over those files: the memory stays bounded whatever the
 * sample count. */
#define AP_DISP_MEM_SAMPLES 65536
/* A spilled run keeps the first this many in memory too: what its figures draw. */
#define AP_DISP_DRAW_SAMPLES 20000

/* The sample counts at which a stopping rule is checked: 100, 200, 500, 1000, 2000,
 * 5000, ... (fixed, so a stopped run is the same run on any number of threads). */
int ap_disp_is_check(size_t n);

/* The summary, accumulated sample by sample. */
struct ap_disp_acc {
	size_t nout, nthresholds, n, cap;
	double *x[AP_DISP_NOUT];               /* owned: the outputs of the first 'mem' samples (all
	                                          of them unless 'spilled'; spilled, at most
	                                          AP_DISP_DRAW_SAMPLES), in index order */
	size_t mem;
	int spilled;                           /* cap > mem: every output is in col[] too */
	FILE *col[AP_DISP_NOUT];               /* spilled: the outputs, one double a sample */
	int io_error;                          /* spilled: a write to col[] failed */
	const struct ap_disp_def *def;         /* borrowed */
	double *sums;                          /* spilled, a whole run with inputs: the streamed sums
	                                          of the regression coefficients (ap_disp_acc_src) */
	const struct ap_disp_threshold *thr;   /* borrowed */
	size_t meet[AP_DISP_MAX_THRESHOLDS];
	size_t failed;
	size_t nreasons;
	char reason[AP_DISP_MAX_REASONS][64];  /* in order of first appearance; the last
	                                          collects the rest as "other" */
	size_t reason_count[AP_DISP_MAX_REASONS];
};

/* Ready 'a' for 'cap' samples of 'd' (the memory allocated at once: AP_ENOMEM if it
 * cannot), keeping at most AP_DISP_MEM_SAMPLES in memory and spilling to folder 'dir'
 * beyond (NULL: the system's temporary folder; AP_EIO naming it when it cannot). */
enum ap_status ap_disp_acc_init(struct ap_disp_acc *a, const struct ap_disp_def *d, size_t cap, const char *dir,
                                struct ap_diag *diag);
/* The same keeping at most 'mem' (>= 1) samples in memory: for the tests of the spill. */
enum ap_status ap_disp_acc_init_mem(struct ap_disp_acc *a, const struct ap_disp_def *d, size_t cap, size_t mem,
                                    const char *dir, struct ap_diag *diag);
/* Add a sample: its outputs (NAN skipped in the statistics; a failed sample's all NAN),
 * whether it failed and why. A sample meets a threshold only with its output finite and
 * on the right side; failed samples count in the denominator. Sample i of a whole run
 * (cap = d->samples) is the i-th added. */
void ap_disp_acc_add(struct ap_disp_acc *a, const double *out, int failed, const char *reason);
void ap_disp_acc_free(struct ap_disp_acc *a);

/* The p-quantiles (type 7, ap_quantile_sorted; 'np' of them into 'q') of output 'k' over
 * the first 'count' samples added, their NANs left out (NAN when none has a value): in
 * memory or, spilled, by selection over the spill. AP_ENOMEM, AP_EIO. */
enum ap_status ap_disp_acc_quantiles(const struct ap_disp_acc *a, size_t k, size_t count, const double *p,
                                     size_t np, double *q, struct ap_diag *diag);

struct ap_disp_stat {
	struct ap_summary s;
	/* one-sided 95 % Wilks bounds from order statistics (NAN when n is too small): below
	 * P1 and P5, above P95 and P99, and the 1-based ranks used (0: none) */
	double wilks_p1_lo, wilks_p5_lo, wilks_p95_hi, wilks_p99_hi;
	size_t rank_p1, rank_p5;
};

struct ap_disp_thr_stat {
	size_t meet, n;
	double p, wilson_lo, wilson_hi, cp_lo, cp_hi; /* 95 % intervals */
};

/* The bootstrap resamples for 'n' values: 1000 up to 20,000 values, then 2e7 / n (at
 * least 100), so that a resample costs O(n) and the summary of 10^6 samples stays within
 * a minute (the intervals are then narrow anyway). */
size_t ap_disp_boot_count(size_t n);

/* The bootstrap's seed for output 'k': derived from the definition's seed. */
uint64_t ap_disp_boot_seed(uint64_t seed, size_t k);

/* Compute every output's statistics ('st', a->nout of them) and the thresholds' ('ts').
 * 'a' is left as it was (the samples in index order, for the figures). Up to
 * AP_DISP_MEM_SAMPLES samples (not spilled): sorted in memory, the mean and sd summed
 * in sorted order, percentile bootstrap intervals from ap_disp_boot_count resamples.
 * Spilled: the same order statistics exactly, by selection over the spill
 * (ap_select_ranks), the mean and sd summed in index order, and the intervals from the
 * exact bootstrap distribution of the order statistic nearest each percentile
 * (ap_boot_os_index: no resampling). AP_ENOMEM, AP_EIO. */
enum ap_status ap_disp_acc_summary(const struct ap_disp_acc *a, uint64_t seed, struct ap_disp_stat *st,
                                   struct ap_disp_thr_stat *ts, struct ap_diag *diag);

/* The stopping rule of a's definition at the samples added so far: '*stop' 1 when their
 * count is a check count below the definition's samples and the rule's percentile's 95 %
 * interval over them (as ap_disp_acc_summary would give it) is narrower than the rule's
 * width, its width into '*width'; else 0. AP_ENOMEM, AP_EIO. */
enum ap_status ap_disp_acc_stop(const struct ap_disp_acc *a, uint64_t seed, int *stop, double *width,
                                struct ap_diag *diag);

/* The standardized regression coefficients of every output on the inputs (ap_src). */
struct ap_disp_src {
	size_t nout, nin;
	double src[AP_DISP_NOUT][AP_DISP_MAX_INPUTS]; /* NAN where there are none */
	double r2[AP_DISP_NOUT];
};

/* Fill 's' from the samples of 'a', sample i being sample i of 'd' (a whole run or a
 * merge: its inputs are drawn again). AP_ENOMEM when the scratch cannot be had. */
enum ap_status ap_disp_acc_src(const struct ap_disp_acc *a, const struct ap_disp_def *d, struct ap_disp_src *s,
                               struct ap_diag *diag);

/* "normal", "truncnormal", "uniform", "triangular". */
const char *ap_dist_kind_name(enum ap_dist_kind k);
/* ">=", ">", "<=", "<". */
const char *ap_disp_op_name(enum ap_disp_op op);

#endif
