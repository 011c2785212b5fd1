/* figures.h: the report's figures (all of the paper's, then each stage's thrust from
 * fig_thrust.h; for a flight that is not vertical, a 3-DOF flight, also its path, its
 * ground track and its flight-path angle and speeds), built from a campaign's results. Each figure gets its title, caption
 * and alt text from the inputs that made it. */
#ifndef AP_FIGURES_H
#define AP_FIGURES_H

#include "campaign.h"
#include "figure.h"

#define AP_FIGURES_MAX 13

/* Build every figure the campaign has results for into 'out' (AP_FIGURES_MAX of them);
 * returns how many, or 0 with 'diag' set when out of memory. Free each with
 * ap_figure_free. */
size_t ap_figures_build(const struct ap_campaign *c, struct ap_figure *out, struct ap_diag *diag);

/* A sweep's points as the charts plot them: overall mass fraction into 'x' and apogee
 * in km into 'y' (s->n each). */
void ap_figures_sweep_xy(const struct ap_sweep *s, double *x, double *y);

/* The least-squares slope of apogee (km) against overall mass fraction; NAN if the sweep
 * has no line (fewer than two distinct mass fractions, or out of memory). */
double ap_figures_sweep_slope(const struct ap_sweep *s);

/* The method and its step as the captions name them: "Euler, dt = 0.01 s",
 * "RK4, dt = 0.05 s", "DOPRI5, rtol 1e-09, atol 1e-06". */
void ap_figures_method_text(const struct ap_flight_opts *o, char *buf, size_t size);

/* The mass fractions of 'v' as "14.8073, 11.5534, 8.0905". */
void ap_figures_mr_text(const struct ap_vehicle *v, char *buf, size_t size);

#endif
