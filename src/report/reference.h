/* reference.h: published results to set beside ours (data/reference/NAME.ini): for each
 * quantity apogee computes, a label, the reported value and its unit; and in
 * [conditions] the run they come from (motors, payload_kg, mass_fractions as printed,
 * method, dt_s, drag, gravity, atmosphere, density_interp, aero; grid and stage_sweeps
 * for the studies' rows), so a report compares only a run that is the same. */
#ifndef AP_REFERENCE_H
#define AP_REFERENCE_H

#include "campaign.h"

#define AP_REFERENCE_MAX 64

struct ap_reference_row {
	char quantity[48];  /* apogee, t_apogee, stage_dv_2, grid_apogee_min, ... */
	char label[128];
	double value;       /* as reported, in 'unit' */
	char text[32];      /* the value as written in the file (its precision is the paper's) */
	char unit[16];      /* the quantity's display unit: km, s, km/s or "" */
};

/* One condition of the reference's run: [conditions] key = value (see reference.c). */
struct ap_reference_cond {
	char key[32];
	char value[256];
};

#define AP_REFERENCE_COND_MAX 16

struct ap_reference {
	char title[128];    /* "the paper" */
	struct ap_reference_cond cond[AP_REFERENCE_COND_MAX]; /* the run its values come from */
	size_t ncond;
	struct ap_reference_row row[AP_REFERENCE_MAX];
	size_t n;
};

/* Load 'path'. An unknown quantity, a unit other than the quantity's, or a missing value
 * is AP_EDATA with "path:line: ...". */
enum ap_status ap_reference_load(struct ap_reference *r, const char *path, struct ap_diag *diag);

/* Whether 'c' flew the reference's run (every [conditions] entry holds). If not, 0 with
 * 'why' (size 'size') saying how it differs, e.g. "its run carries 3000 kg, this one
 * 1000 kg; it flies Euler, dt = 0.01 s, this one RK4, dt = 0.05 s". */
int ap_reference_matches(const struct ap_reference *r, const struct ap_campaign *c, char *why, size_t size);

/* Whether 'row' (a row of 'r') compares with 'c': the grid's rows need the grid of
 * [conditions] grid, the stage sweeps' rows the range of [conditions] stage_sweeps. If
 * not, 0 with 'why' saying how the study differs. */
int ap_reference_row_matches(const struct ap_reference *r, const struct ap_reference_row *row,
                             const struct ap_campaign *c, char *why, size_t size);

/* Our value of 'quantity' in its display unit; NAN when the campaign did not compute it
 * (e.g. no grid was flown). */
double ap_reference_ours(const struct ap_campaign *c, const char *quantity);

#endif
