/* export.h: machine-readable results: JSON (stable keys, SI units in the key names) and
 * CSV (header "name (unit)"). Everything writes to a caller's FILE; the caller checks
 * ferror (or uses an ap_atomic_file) so a failed write is reported, never silent. */
#ifndef AP_EXPORT_H
#define AP_EXPORT_H

#include <stdio.h>

#include "atmos.h"
#include "errbar.h"
#include "flight.h"
#include "study.h"
#include "vehicle.h"

/* A minimal streaming JSON writer with two-space indentation. */
struct ap_json {
	FILE *f;
	int depth;
	int count[32];  /* members written so far at each depth */
};

void ap_json_init(struct ap_json *j, FILE *f);
/* Open an object or array; 'key' is NULL inside an array or at the top. */
void ap_json_object(struct ap_json *j, const char *key);
void ap_json_array(struct ap_json *j, const char *key);
void ap_json_end(struct ap_json *j, char close); /* '}' or ']' */
/* A number in the shortest form that reads back exactly; NAN and inf become null. */
void ap_json_number(struct ap_json *j, const char *key, double x);
void ap_json_uint(struct ap_json *j, const char *key, unsigned long long x);
void ap_json_string(struct ap_json *j, const char *key, const char *s);
void ap_json_bool(struct ap_json *j, const char *key, int b);

/* Write 'x' to 'buf' ('size' bytes, the text cut short to fit) in the shortest %g form
 * that reads back exactly: ap_dtoa_format (dtoa.h), which says where that differs from
 * the first of %.15g, %.16g and %.17g that reads back (subnormals, a few powers of two). */
void ap_format_double(char *buf, size_t size, double x);

/* The members of a flight (fly --json), without the enclosing braces. Events that did not
 * happen (NAN in 'r': an apogee never reached, a descent never flown...) are null. */
void ap_export_flight_members(struct ap_json *j, const struct ap_vehicle *v,
                              const struct ap_flight_opts *o, const struct ap_flight_result *r);

/* One whole flight object, as `apogee fly --json` prints it; with its model-validity
 * ledger 'l' ("validity") and error bars 'e' ("numerical_error") when not NULL. */
void ap_export_flight_json(FILE *f, const struct ap_vehicle *v, const struct ap_flight_opts *o,
                           const struct ap_flight_result *r, const struct ap_validity *l,
                           const struct ap_errbar *e);

/* "validity": [{"kind", "t_start_s", "t_end_s", "h_min_m", "h_max_m", "text"}, ...], the
 * ledger's spans in time order of their start (empty: the flight stayed in every range);
 * "validity_dropped" too when spans were beyond AP_VALIDITY_MAX. */
void ap_export_validity(struct ap_json *j, const struct ap_validity *l);

/* "numerical_error": {"method", "rerun", "estimate", KEY: error...} for the headline keys
 * (errbar.h), "stage_dv_mps" an array, and "step_rounding" for the keys located to a
 * step; null when 'e' was not estimated. */
void ap_export_errbar(struct ap_json *j, const struct ap_errbar *e);

/* The finer flight of 'e' in words: "dt 0.005 s", "rtol 1e-11, atol 1e-08". */
void ap_errbar_rerun_text(const struct ap_errbar *e, char *buf, size_t size);

/* A sweep, streamed: {"flights": [...], "best": {...}, "apogee_min_m": .., "apogee_max_m": ..}.
 * After ap_json_init, ap_json_object(j, NULL) and ap_json_array(j, "flights"), one
 * ap_export_sweep_point_json per flight in order, then ap_export_sweep_json_tail closes the
 * array and adds the rest. */
void ap_export_sweep_point_json(struct ap_json *j, const struct ap_sweep_point *p, size_t nstages);
void ap_export_sweep_json_tail(struct ap_json *j, const struct ap_sweep *s, const struct ap_flight_opts *o);

/* The convergence points as a JSON array named 'key'. */
void ap_export_converge_points(struct ap_json *j, const char *key, const struct ap_converge_point *p, size_t n);

/* A convergence study: {"points": [{"dt_s", "apogee_m", "t_apogee_s", "steps"}, ...]}. */
void ap_export_converge_json(FILE *f, const struct ap_converge_point *p, size_t n);

/* CSV tables with a "name (unit)" header row. */
void ap_export_trace_csv(FILE *f, const struct ap_trace *t);
void ap_export_sweep_csv(FILE *f, const struct ap_sweep *s, size_t nstages);
/* The same streamed: the header, then one row per flight in order. */
void ap_export_sweep_csv_header(FILE *f, size_t nstages);
void ap_export_sweep_csv_row(FILE *f, const struct ap_sweep_point *p, size_t nstages);
void ap_export_converge_csv(FILE *f, const struct ap_converge_point *p, size_t n);

/* `apogee atmosphere`: 'n' points of ap_atmos_point as {"points": [{"altitude_m",
 * "temperature_k", "pressure_pa", "density_kg_m3", "speed_of_sound_mps"}, ...]}; where a
 * point has number densities (us1976 above 86 km) also "n_n2_m3", "n_o_m3", "n_o2_m3",
 * "n_ar_m3", "n_he_m3" and "n_h_m3" (m^-3; H is 0 below 150 km). */
void ap_export_atmosphere_json(FILE *f, const struct ap_atmos_point *p, size_t n);

/* The same as CSV: altitude, temperature, pressure, density, speed of sound, and the six
 * number densities (empty where a point has none). */
void ap_export_atmosphere_csv(FILE *f, const struct ap_atmos_point *p, size_t n);

#endif
