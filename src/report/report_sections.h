/* report_sections.h: what index.html and report.pdf both show, as text: the flight
 * summary rows, the method in words, and every table's header and cells (motors, stage
 * delta-v, comparison, sweeps, convergence, verification), so the page and the PDF can
 * never disagree. The writers only lay the text out. */
#ifndef AP_REPORT_SECTIONS_H
#define AP_REPORT_SECTIONS_H

#include <stddef.h>

#include "campaign.h"
#include "reference.h"
#include "report_req.h"

#define AP_REPORT_COLS 13
#define AP_REPORT_ROWS 64
#define AP_REPORT_CELL 80

struct ap_report_row {
	char label[96], value[96], unit[16];
	char err[128];  /* "" or its numerical error: "numerical error -0.18 km, Euler dt 0.01 s" */
};

/* A span of the model-validity ledger, as the report shows it. */
struct ap_report_valid_row {
	char kind[48];   /* "mach_above_cd_table" */
	char from[24], to[24]; /* s */
	char alt[48];    /* "0.0 to 378.9" km */
	char text[320];  /* the span in words (ap_validity_span_text) */
};

struct ap_report_kv {
	char label[64], value[512];
};

/* A table: a header per column, the class of its cells ("num", "name", "unit" or "") and
 * its rows. */
struct ap_report_table {
	size_t ncols, nrows;
	char head[AP_REPORT_COLS][AP_REPORT_CELL];
	char cls[AP_REPORT_COLS][8];
	char cell[AP_REPORT_ROWS][AP_REPORT_COLS][AP_REPORT_CELL];
};

struct ap_report_disp; /* report_disp.h */

struct ap_report_summary {
	char method[128];                 /* "Euler, dt = 0.01 s", "DOPRI5, rtol 1e-09, atol 1e-06" */
	char model[128];                  /* "inverse-square gravity, drag on" */
	char atmosphere[320];             /* "paper.csv table, linear in density; v2 Cd(Mach) table" */
	char thrust[512];                 /* what thrust each stage flew with: "constant catalog ..." */
	struct ap_report_kv ranges[8];    /* the studies' inputs: grid, stage sweeps, convergence */
	size_t nranges;
	struct ap_report_row flight[16];  /* the paper's "Best Flight Data" */
	size_t nflight;
	struct ap_report_table motors;    /* the catalog figures of each stage's motor */
	char motors_note[256];            /* "" or what differs from the catalog (thrust curves) */
	struct ap_report_table stages;    /* each stage's delta-v and burnout */
	/* the comparison with the reference: a table when the run is the reference's run,
	 * otherwise 'compare_note' says why there is none ("" when no reference is named) */
	int compare;
	char compare_note[512];
	struct ap_report_table comparison;
	struct ap_report_table sweeps;
	/* the convergence study: what varied, in the heading, the inputs and the table */
	char conv_title[64];              /* "Time-step convergence" or "Tolerance convergence" */
	char conv_values[512];            /* "1, 0.5, 0.2 s" or "rtol 1e-04, ... (atol = rtol x 1e-3)" */
	char conv_text[768];              /* how it was flown and where the converged value comes from */
	struct ap_report_table convergence;
	struct ap_report_table verify, budget, atmos;
	/* the verification suite's checks (verify.h, as `apogee verify` prints them) and a
	 * sentence on what ran and how many passed */
	struct ap_report_table checks;
	char checks_text[768];
	/* a flight that is not vertical (3-DOF): how it was launched, in words ("flown
	 * straight up" for the paper's), the osculating orbit at each burnout, where the
	 * orbit was reached and at the end, and what became of it (the orbit's time or "not
	 * reached", the impact point) */
	int three_dof;
	char flown[256];
	char orbit_lede[256];             /* "" or "In orbit from 210.34 s: ..." */
	char launch[256];                 /* the launch for the inputs: "11.9 km up at 28.50° N, ..." */
	char orbit_intro[384];            /* what the orbit table shows */
	struct ap_report_table orbit;
	char orbit_note[768];
	/* issue 13: how the flight rows' numerical errors were estimated ("" without), and the
	 * model-validity ledger: one row per span, or 'validity_note' saying there is none */
	char errbar_note[1024];
	char lede_err[128];               /* the lede's apogee error: "numerical error -0.18 km, Euler dt 0.01 s" */
	struct ap_report_valid_row validity[AP_VALIDITY_MAX];
	size_t nvalidity;
	char validity_note[512];
	const struct ap_report_disp *disp; /* the Dispersion section; NULL: none (report.c sets it) */
	struct ap_req_table req;          /* the compliance table (report_req.h); n = 0: no requirements */
};

/* 'x' with 'dec' decimals into 'buf' (returned), or an em dash when it is not a number. */
const char *ap_report_num(char *buf, size_t size, double x, int dec);

/* A signed difference, without a sign when it rounds to zero. */
void ap_report_signed_num(char *buf, size_t size, double x, int dec);


/* Start 't' with its columns, "class:header" each ("num:Apogee (km)", ":Quantity"). */
void ap_report_table_init(struct ap_report_table *t, size_t ncols, const char *const *cols);

/* Fill 's' for 'c'; 'ref' (may be NULL: no comparison) is compared only when 'c' flew
 * its run. 's' is large: allocate it. */
void ap_report_summary_build(const struct ap_campaign *c, const struct ap_campaign_def *def,
                             const struct ap_reference *ref, struct ap_report_summary *s);

#endif
