/* campaign.h: a report definition (INI, e.g. reports/paper.ini) and the results of every
 * study it names: the reference flight with its trace, the time-step convergence, the
 * mass-fraction grid and the one-stage-at-a-time sweeps. The report layer draws these
 * results; it never integrates. */
#ifndef AP_CAMPAIGN_H
#define AP_CAMPAIGN_H

#include "requirements.h"
#include "errbar.h"
#include "dispersion.h"
#include "study.h"
#include "verify.h"

#define AP_CAMPAIGN_MAX_DT 32
/* the most keys a [dispersion] section holds besides the model options: samples, seed,
 * every input and every threshold */
/* dopri5's convergence tolerances when a definition gives none: 1e-4 down to 1e-11 */
#define AP_CAMPAIGN_DEFAULT_RTOLS { 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11 }
/* The converged value a convergence study's errors are measured against: DOPRI5 at this
 * relative tolerance (atol = rtol x 1e-3), or a decade below the study's tightest
 * tolerance when that is tighter, but never below AP_CAMPAIGN_CONV_REF_RTOL_MIN. */
#define AP_CAMPAIGN_CONV_REF_RTOL 1e-12
#define AP_CAMPAIGN_CONV_REF_RTOL_MIN 1e-14

struct ap_campaign_def {
	char path[4096];
	char name[64];          /* the output folder's name: reports/out/<name>/ */
	char title[256];
	char vehicle[4096];     /* a vehicle name (data/vehicles/) or a path */
	double payload;         /* kg; NAN: the vehicle's */
	char mr[512];           /* the reference flight's mass fractions ("" = the vehicle's) */
	struct ap_flight_opts opts;  /* dt, drag, gravity, trace interval */
	/* [convergence]: the time steps the fixed-step methods fly (dt_s) and the tolerances
	 * dopri5 flies (rtol; atol = rtol x 1e-3), so one definition serves every method;
	 * dopri5 without an rtol list flies AP_CAMPAIGN_DEFAULT_RTOLS */
	int have_convergence;
	double conv_dt[AP_CAMPAIGN_MAX_DT];
	size_t nconv_dt;
	double conv_rtol[AP_CAMPAIGN_MAX_DT];
	size_t nconv_rtol;
	char grid[AP_MAX_STAGES][64];  /* per-stage ranges of the grid ("" = not swept) */
	int have_grid;
	char stage_sweep[64];   /* range every stage runs alone, e.g. "half:max:0.1"; "" = none */
	char reference[64];     /* reported results to compare with, data/reference/<name>.ini */
	char atmosphere[64];    /* "" (the vehicle's table), "us1976" or a table's name */
	int log_density;        /* interpolate log(density) in the table */
	int verify;             /* run the [verification] studies */
	double verify_rtol;     /* their DOPRI5 tolerance (atol = rtol x 1e-3) */
	/* [dispersion]: a Monte Carlo dispersion of the reference vehicle (the keys of
	 * `apogee dispersion`, read by its parser, ap_disp_def_load), flown with the report's
	 * options; 'method', 'dt_s', 'rtol' and 'atol' in the section override those */
	int have_dispersion;
	struct ap_disp_def disp;
	struct ap_flight_opts disp_opts;  /* the overrides (given: the flags below) */
	int disp_method_given, disp_dt_given, disp_rtol_given, disp_atol_given;
	int disp_started;                 /* 'disp' is being read (ap_disp_def_init done) */
	struct ap_req_set requirements; /* [requirements] (requirements.h); n = 0: none */
};

/* Load a report definition. Errors (AP_EDATA) read "path:line: ...". */
enum ap_status ap_campaign_def_load(struct ap_campaign_def *d, const char *path, struct ap_diag *diag);

struct ap_campaign {
	struct ap_vehicle vehicle;        /* the reference vehicle, masses set */
	struct ap_flight_opts opts;
	struct ap_flight_result flight;   /* the reference flight */
	struct ap_trace trace;            /* its trace */
	struct ap_converge_point conv[AP_CAMPAIGN_MAX_DT]; /* dt for euler and rk4, rtol for dopri5 */
	size_t nconv;
	struct ap_flight_opts conv_ref_opts;  /* the converged run: DOPRI5, see AP_CAMPAIGN_CONV_REF_RTOL */
	struct ap_flight_result conv_ref;     /* its result (when nconv > 0) */
	struct ap_range grid_range[AP_MAX_STAGES];
	struct ap_sweep grid;             /* n = 0 when not run */
	struct ap_range stage_range[AP_MAX_STAGES][AP_MAX_STAGES]; /* [swept stage][stage] */
	struct ap_sweep stage[AP_MAX_STAGES]; /* stage sweeps; n = 0 when not run */
	const struct ap_atmos *atm;       /* borrowed, for the atmosphere figure */
	/* verification (def->verify): the flight converged with DOPRI5, and the same under
	 * each atmosphere: the table interpolated linearly and in log(density), and US 1976 */
	int verified;
	struct ap_flight_opts verify_opts;
	struct ap_flight_result converged;
	struct ap_flight_result atm_linear, atm_log, atm_us1976;
	/* the verification suite's checks (verify.h) that need no reference: closed forms and
	 * orders on the reference vehicle (when they apply; 'checks_note' says why not),
	 * and the 1976 standard's tables (when US 1976 is compared) */
	struct ap_verify_suite checks;
	char checks_note[160];
	/* issue 13: the reference flight's model-validity ledger, and its numerical error
	 * bars from a rerun at dt/2 (rtol/100 for dopri5; errbar.h) */
	struct ap_validity validity;
	struct ap_errbar errbar;
	struct ap_campaign_disp *disp;    /* the [dispersion] run; NULL without one */
};

/* A report's dispersion (def->have_dispersion): every sample's inputs and outputs in
 * index order, the summary, the nominal flight, the tornado and the regression
 * coefficients, for the report to draw and write. */
struct ap_campaign_disp_fail {
	uint64_t index;
	char reason[64];
	char error[AP_DIAG_MAX];
};

struct ap_campaign_disp {
	struct ap_disp_def def;           /* bound on the reference vehicle */
	struct ap_flight_opts opts;       /* the options the samples flew (cancel: NULL) */
	uint64_t hash;                    /* ap_disp_def_hash */
	size_t n, nout, nin;              /* samples, outputs, sampled inputs */
	double *value;                    /* nin x n: input k of sample i at [k * n + i] */
	unsigned char *failed;            /* n */
	struct ap_campaign_disp_fail *fail; /* the failed samples, in index order */
	size_t nfail;
	struct ap_disp_acc acc;           /* the samples' outputs in index order: output k of
	                                     sample i is acc.x[k][i] (NAN for a failed sample or
	                                     an event not reached) */
	struct ap_disp_stat st[AP_DISP_NOUT];
	struct ap_disp_thr_stat ts[AP_DISP_MAX_THRESHOLDS];
	double nominal[AP_DISP_NOUT];     /* the nominal flight's outputs (NAN: it failed) */
	/* the tornado: the apogee's change (m) with each input alone at its distribution's
	 * mean -1 and +1 standard deviation; 'tornado_input' the input of each item */
	size_t ntornado;
	size_t tornado_input[AP_DISP_MAX_INPUTS];
	double tornado_lo[AP_DISP_MAX_INPUTS], tornado_hi[AP_DISP_MAX_INPUTS];
	struct ap_disp_src src;           /* the regression coefficients (ap_disp_acc_src) */
};

/* The atmospheres the verification compares; us1976 may be NULL (not compared). */
struct ap_campaign_atmospheres {
	const struct ap_atmos *table;   /* the definition's table */
	const struct ap_atmos *us1976;
};

/* Run every study of 'def' on 'v' (loaded by the caller, payload and mass fractions not
 * yet applied). 'progress' sees the flights done over the campaign's total. Free the
 * results with ap_campaign_free, also after an error. */
enum ap_status ap_campaign_run(struct ap_campaign *c, const struct ap_campaign_def *def,
                               const struct ap_vehicle *v, const struct ap_atmos *atm,
                               const struct ap_aero *aero, unsigned threads, ap_progress_fn progress,
                               void *user, struct ap_diag *diag);

/* The verification studies of 'c' (after ap_campaign_run): 'atms->table' must be a table
 * atmosphere (it is flown linear and log); the flights use DOPRI5 at def->verify_rtol.
 * Then the verification suite's checks into c->checks: ap_verify_closed_forms and
 * ap_verify_orders on the reference vehicle, ap_verify_us1976 on atms->us1976. */
enum ap_status ap_campaign_verify(struct ap_campaign *c, const struct ap_campaign_def *def,
                                  const struct ap_campaign_atmospheres *atms, const struct ap_atmos *atm,
                                  const struct ap_aero *aero, struct ap_diag *diag);

/* The flights of the grid and the stage sweeps of 'def' on 'v' (as ap_campaign_run
 * would fly them) into '*flights'; '*first' (may be NULL) receives the grid's first
 * vehicle (the reference vehicle without a grid), to time one flight by. AP_EINVAL for a
 * grid beyond AP_SWEEP_MAX_FLIGHTS, as a sweep. */
enum ap_status ap_campaign_count(const struct ap_campaign_def *def, const struct ap_vehicle *v, size_t *flights,
                                 struct ap_vehicle *first, struct ap_diag *diag);

void ap_campaign_free(struct ap_campaign *c);

/* The statistic 'stat' of dispersion output 'key' over the report's [dispersion] run:
 * 'key' an output name of dispersion.h (ap_disp_output_name: "apogee_m",
 * "q_max_ascent_pa", ...), 'stat' one of "mean", "sd", "min", "max", "P1", "P5", "P50",
 * "P95", "P99" (case-insensitive). Returns 0 with '*v' set, -1 when the campaign ran no
 * dispersion or the key or statistic is unknown. (Requirements "KEY OP VALUE at P5" read
 * their achieved value through it.) */
int ap_campaign_disp_value(const struct ap_campaign *c, const char *key, const char *stat, double *v);

#endif
