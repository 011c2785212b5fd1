/* cli.h: what the apogee commands share: exit codes, the common options (vehicle, data
 * folder, model switches), loading the model, and the human-readable summaries.
 * The CLI parses and wires; the physics lives in src/core, the writers in src/report. */
#ifndef AP_CLI_H
#define AP_CLI_H

#include <getopt.h>
#include <signal.h>
#include <stdio.h>

#include "atmos.h"
#include "flight.h"
#include "study.h"
#include "vehicle.h"

#define EXIT_OK 0
#define EXIT_FAIL 1   /* the run failed (e.g. output could not be written) */
#define EXIT_USAGE 2  /* misuse: bad option, bad value, bad input file */

/* Option codes above the character range, shared by every command's option table. */
enum {
	OPT_VEHICLE = 256, OPT_DATA_DIR, OPT_PAYLOAD, OPT_MR, OPT_DT, OPT_T_MAX, OPT_NO_DRAG,
	OPT_GRAVITY, OPT_JSON, OPT_CSV, OPT_QUIET, OPT_YES, OPT_THREADS, OPT_SAMPLE,
	OPT_HELP, OPT_METHOD, OPT_RTOL, OPT_ATOL, OPT_ATMOSPHERE, OPT_DENSITY_INTERP,
	OPT_MAX_STEPS, OPT_ASSUME_YES, OPT_ACCURACY,
	OPT_MAXIMIZE, OPT_CONSTRAINT, OPT_MAX_EVALS, /* optimize */
	/* the launch options, in the order of ap_launch_keys (OPT_LAUNCH + k is key k) */
	OPT_LATITUDE_DEG, OPT_LONGITUDE_DEG, OPT_ALTITUDE_M, OPT_SPEED_MPS, OPT_MACH,
	OPT_FLIGHT_PATH_ANGLE_DEG, OPT_HEADING_DEG, OPT_IGNITION_DELAY_S,
	OPT_WIND, OPT_VARY, OPT_ORBIT_ALTITUDE,
	OPT_MR_N /* OPT_MR_N + k is --mr<k+1> (sweep) */
};
#define OPT_LAUNCH OPT_LATITUDE_DEG

/* The options every simulating command takes, to splice into a longopts table. */
#define CLI_COMMON_LONGOPTS \
	{ "vehicle", required_argument, NULL, OPT_VEHICLE }, \
	{ "data-dir", required_argument, NULL, OPT_DATA_DIR }, \
	{ "payload", required_argument, NULL, OPT_PAYLOAD }, \
	{ "dt", required_argument, NULL, OPT_DT }, \
	{ "t-max", required_argument, NULL, OPT_T_MAX }, \
	{ "no-drag", no_argument, NULL, OPT_NO_DRAG }, \
	{ "gravity", required_argument, NULL, OPT_GRAVITY }, \
	{ "method", required_argument, NULL, OPT_METHOD }, \
	{ "rtol", required_argument, NULL, OPT_RTOL }, \
	{ "atol", required_argument, NULL, OPT_ATOL }, \
	{ "atmosphere", required_argument, NULL, OPT_ATMOSPHERE }, \
	{ "density-interp", required_argument, NULL, OPT_DENSITY_INTERP }, \
	{ "max-steps", required_argument, NULL, OPT_MAX_STEPS }, \
	CLI_LAUNCH_LONGOPTS, \
	{ "help", no_argument, NULL, OPT_HELP }

/* The launch options under the [launch] keys' names, and hyphenated (--latitude-deg). */
#define CLI_LAUNCH_LONGOPTS \
	{ "latitude_deg", required_argument, NULL, OPT_LATITUDE_DEG }, \
	{ "longitude_deg", required_argument, NULL, OPT_LONGITUDE_DEG }, \
	{ "altitude_m", required_argument, NULL, OPT_ALTITUDE_M }, \
	{ "speed_mps", required_argument, NULL, OPT_SPEED_MPS }, \
	{ "mach", required_argument, NULL, OPT_MACH }, \
	{ "flight_path_angle_deg", required_argument, NULL, OPT_FLIGHT_PATH_ANGLE_DEG }, \
	{ "heading_deg", required_argument, NULL, OPT_HEADING_DEG }, \
	{ "ignition_delay_s", required_argument, NULL, OPT_IGNITION_DELAY_S }, \
	{ "latitude-deg", required_argument, NULL, OPT_LATITUDE_DEG }, \
	{ "longitude-deg", required_argument, NULL, OPT_LONGITUDE_DEG }, \
	{ "altitude-m", required_argument, NULL, OPT_ALTITUDE_M }, \
	{ "speed-mps", required_argument, NULL, OPT_SPEED_MPS }, \
	{ "flight-path-angle-deg", required_argument, NULL, OPT_FLIGHT_PATH_ANGLE_DEG }, \
	{ "heading-deg", required_argument, NULL, OPT_HEADING_DEG }, \
	{ "ignition-delay-s", required_argument, NULL, OPT_IGNITION_DELAY_S }, \
	{ "wind", required_argument, NULL, OPT_WIND }, \
	{ "orbit-altitude", required_argument, NULL, OPT_ORBIT_ALTITUDE }

/* The entries of CLI_COMMON_LONGOPTS (14 model options and 17 launch ones). */
#define CLI_NCOMMON_OPTS 31

/* The help text for CLI_COMMON_LONGOPTS, in parts a command may pick from when it takes
 * an option with another meaning (converge's --dt LIST and --rtol LIST). */
#define CLI_HELP_HEAD "Model options:\n"
#define CLI_HELP_VEHICLE \
	"      --vehicle FILE    vehicle definition (default: pegasus-xl, the paper's); a bare\n" \
	"                        name is looked up in the data folder's vehicles/\n" \
	"      --data-dir DIR    data folder (motors/, vehicles/, atmosphere/, aero/)\n" \
	"      --payload KG      payload mass in kg (default: the vehicle's, 3000)\n"
#define CLI_HELP_DT \
	"      --dt S            time step of euler and rk4 in seconds (default 0.01)\n"
#define CLI_HELP_T_MAX \
	"      --t-max S         stop the flight at S seconds (default: run to impact)\n"
#define CLI_HELP_MODEL \
	"      --no-drag         switch drag off\n" \
	"      --gravity MODEL   inverse-square (default), uniform (g0 everywhere) or none\n" \
	"                        (no gravity: nothing brings the vehicle down; give --t-max)\n"
#define CLI_HELP_METHOD \
	"      --method M        euler (default, the paper's), rk4 (fixed step) or dopri5\n" \
	"                        (adaptive Dormand-Prince 5(4))\n"
#define CLI_HELP_TOL \
	"      --rtol R, --atol A  dopri5's relative and absolute (m, m/s) tolerances\n" \
	"                        (default 1e-9 and 1e-6)\n"
#define CLI_HELP_ATOL \
	"      --atol A          dopri5's absolute tolerance (m, m/s; default: rtol x 1e-3)\n"
#define CLI_HELP_ATMOSPHERE \
	"      --atmosphere A    paper (the vehicle's table, default), us1976 (the U.S.\n" \
	"                        Standard Atmosphere 1976, 0-1000 km) or a table's name\n" \
	"      --density-interp I  linear (default) or log: interpolate log(density) in a table\n"
#define CLI_HELP_MAX_STEPS \
	"      --max-steps N     fail a flight that takes more than N steps (default 1e8;\n" \
	"                        the paper's flight takes 119,828)\n"
#define CLI_HELP_LAUNCH \
	"      --latitude_deg D, --longitude_deg D  the launch site (-90..90; -180..360 east;\n" \
	"                        default 0, 0)\n" \
	"      --altitude_m M    launch altitude above the surface in m (>= 0; default 0)\n" \
	"      --speed_mps V     launch speed relative to the ground in m/s (>= 0; default 0)\n" \
	"      --mach M          the launch speed as a Mach number (>= 0; not with --speed_mps)\n" \
	"      --flight_path_angle_deg D  above the local horizontal (-90..90; default 90,\n" \
	"                        straight up)\n" \
	"      --heading_deg D   from north, clockwise (0..360; default 0, north)\n" \
	"      --ignition_delay_s S  seconds from the launch to stage 1's ignition (>= 0)\n" \
	"      --wind FILE       wind table (altitude (m), east (m/s), north (m/s)): a path, or\n" \
	"                        a name in the data folder's wind/\n" \
	"                        The launch options override the vehicle's [launch] (and make\n" \
	"                        the flight 3-DOF); --latitude-deg etc. work too.\n" \
	"      --orbit-altitude M  a 3-DOF flight is in orbit once its perigee is at least M\n" \
	"                        metres up (default 100000); it then stops at that orbit's apogee\n"
#define CLI_HELP_HELP \
	"      --help            show this help and exit\n"
extern const char cli_common_help[];

struct cli_common {
	const char *vehicle;    /* --vehicle, NULL: pegasus-xl */
	const char *data_dir;   /* --data-dir, NULL: found */
	double payload;         /* --payload, NAN: the vehicle's */
	const char *mr;         /* --mr list, NULL: the vehicle's */
	const char *atmosphere; /* --atmosphere: us1976 or a table name; NULL: the vehicle's */
	int log_density;        /* --density-interp log */
	double accuracy;        /* --accuracy, m (fly, sweep); NAN: not given */
	int method_given;       /* --method was given */
	int tol_given;          /* --rtol or --atol was given */
	const char *launch[AP_LAUNCH_NKEYS]; /* --latitude_deg ... as given (checked), in the
	                                        order of ap_launch_keys; NULL: the vehicle's */
	const char *wind;       /* --wind FILE; NULL: the vehicle's wind (or none) */
	struct ap_flight_opts opts;
};

/* The loaded model every command flies. */
struct cli_model {
	char data_dir[4096];
	char vehicle_path[4096];
	struct ap_vehicle vehicle;
	struct ap_atmos atm;
	struct ap_aero aero;     /* the vehicle's table, or a body's constant cd (ap_aero_constant) */
	struct ap_table wind;    /* x altitude (m); east, north (m/s); n = 0: no wind */
	char wind_path[4200];    /* the wind table's file, "" without */
};

extern const char *cli_command; /* "fly", "sweep", ... for messages */

void cli_common_init(struct cli_common *c);

/* Handle option 'opt' if it is a common one: returns 1 if handled, 0 if not common, and
 * -1 after printing an error for a bad value. */
int cli_common_option(struct cli_common *c, int opt, const char *arg);

/* Print "apogee: " + message to stderr. */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* The standard reaction to a bad option: message, hint, EXIT_USAGE. */
int cli_usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* getopt_long with the house error messages. Returns the option, -1 at the end, or '?'
 * after printing the error and hint. */
int cli_getopt(int argc, char **argv, const char *shortopts, const struct option *longopts);

/* Parse a finite number for option 'name'; prints the error and returns -1 if bad. */
int cli_number(const char *name, const char *arg, double *out);

/* Parse --threads: a whole number from 1 to AP_SWEEP_MAX_THREADS (1024); prints the error
 * and returns -1 if bad. */
int cli_threads(const char *arg, unsigned *out);

/* Parse --sample: seconds, 0 < S, at least AP_TRACE_INTERVAL_MIN; prints the error and
 * returns -1 if bad. */
int cli_sample(const char *arg, double *out);

/* Parse a comma-separated list of at most 'max' finite numbers; returns the count or
 * -1 after printing the error. */
int cli_number_list(const char *name, const char *arg, double *out, int max);

/* The data folder: --data-dir, else $APOGEE_DATA_DIR, else the share folder's data/.
 * Prints the error and returns -1 if it is not a folder. */
int cli_data_dir(char *out, size_t size, const struct cli_common *c);

/* Find the data folder, load the vehicle, its tables (atmosphere, drag or a body's
 * constant cd, wind: --wind's, else the vehicle's), and apply --payload, --mr and the
 * launch options (which set launch.set; --mach makes the speed 0, --speed_mps the Mach
 * number NAN). Prints the error and returns EXIT_USAGE on failure, EXIT_OK on success. */
int cli_model_load(struct cli_model *m, struct cli_common *c);

/* The help line of --accuracy (fly, sweep). */
#define CLI_HELP_ACCURACY \
	"  --accuracy M      fly dopri5 with tolerances that put the apogee within M metres\n" \
	"                    (found by tightening rtol by tens until two flights agree to M/10;\n" \
	"                    not with --rtol or --atol, nor another --method)\n"

/* Parse --accuracy M into c->accuracy; prints the error and returns -1 if bad. */
int cli_accuracy(struct cli_common *c, const char *arg);

/* With --accuracy: check it goes with the other options, find dopri5's tolerances for
 * it on the loaded model (ap_flight_tolerances_for), set them in c->opts and say so on
 * stderr (unless 'quiet'). Returns EXIT_OK (also without --accuracy), EXIT_USAGE, or EXIT_FAIL. */
int cli_apply_accuracy(struct cli_common *c, const struct cli_model *m, int quiet);
void cli_model_free(struct cli_model *m);

/* A file named on the command line: a path (it has a '/' or names something other than
 * a folder) as it is, else a bare name looked up as 'dir'/NAME[.ini] (vehicles, report
 * definitions). Whatever it names is checked when read (ap_text_read_file). */
void cli_named_file(char *out, size_t size, const char *dir, const char *name);

/* The folder that holds data/, reports/ and templates/ (build tree or installed). */
const char *cli_share_dir(void);

/* The paper's "Best Flight Data" block for one flight, under 'title'. */
/* For each stage whose net thrust was clamped at 0 by back-pressure (struct
 * ap_backpressure), one "apogee: warning: ..." line on stderr: the forces at ignition
 * and where the net thrust turned positive. Nothing for a flight without. */
void cli_warn_backpressure(const struct ap_vehicle *v, const struct ap_flight_result *r);

struct ap_disp_def;
/* For each input of dispersion 'd' that looks like a factor where a deviation belongs
 * (ap_disp_input_suspect), one "apogee: FILE:LINE: warning: ..." line on stderr. */
void cli_warn_dispersion(const struct ap_disp_def *d);

void cli_print_flight(FILE *f, const char *title, const struct ap_vehicle *v,
                      const struct ap_flight_opts *o, const struct ap_flight_result *r);

/* Write 'fn' output into 'path' atomically (atomic.h: links followed, mode and owner
 * kept, hard links kept, devices, FIFOs and "-" written directly); prints the error and
 * returns EXIT_FAIL if the file cannot be written (the previous file, if any, stays).
 * A signal while it writes removes the temporary file and stops the program. */
typedef void (*cli_writer)(FILE *f, const void *arg);
int cli_write_file(const char *path, cli_writer fn, const void *arg);

/* Record that this run read 'path' (a regular file; a thrust curve's FILE:NAME is its
 * FILE), as its 'role' ("vehicle file", "report definition", ...): cli_model_load records
 * the model's files. cli_output_check(out) is EXIT_OK, or EXIT_USAGE after the usage
 * error naming the input, when 'out' is one of them (the same file by device and inode:
 * through a symbolic or hard link too); cli_write_file checks its path so. */
void cli_input_add(const char *role, const char *path);
int cli_output_check(const char *out);

/* Flush stdout and report a write error (e.g. /dev/full): EXIT_FAIL, else 'status'. */
int cli_finish_stdout(int status);

/* Signals. SIGINT, SIGTERM and SIGHUP either stop the program at once (removing the
 * temporary file cli_write_file is writing) or, while the running code checks the flag
 * (cli_signals_poll(1): flights, studies, the report), set 'cli_cancel' to the signal's
 * number so that the work stops, cleans up, and the program ends by that signal (exit
 * status 128 + N: 130 for SIGINT, 143 for SIGTERM). A second signal always stops at once.
 * Signals ignored when the program started (a background job of a script) stay ignored. */
extern volatile sig_atomic_t cli_cancel;

/* Install the handlers; main calls it before anything else. */
void cli_signals_install(void);

/* 'on': the code about to run checks 'cli_cancel' (give it opts.cancel = &cli_cancel).
 * Off: signals stop the program at once; if one came meanwhile, say so and stop now. */
void cli_signals_poll(int on);

/* What main returns: 'status', unless a signal asked to stop: then end by that signal. */
int cli_signals_exit(int status);

/* A progress bar on stderr when it is a terminal (ap_progress_fn compatible). */
struct cli_progress {
	int enabled;
	int last_shown;   /* per-mille shown last */
	double t_start;
};
void cli_progress_init(struct cli_progress *p, int quiet);
void cli_progress_cb(void *user, size_t done, size_t total);
void cli_progress_end(struct cli_progress *p);

/* Monotonic wall time in seconds. */
double cli_now(void);

/* "840 ms", "2 min 5 s"; "unknown" for NaN, "more than 10 years" from 10 years (and inf)
 * up: ap_text_duration. */
void cli_format_duration(char *buf, size_t size, double seconds);

struct cli_sweep_args {
	unsigned threads;   /* flights at once */
	int preamble;       /* print the flight count and estimate on stderr */
	int progress;       /* a progress bar on stderr (if it is a terminal) */
	int timing;         /* print the wall time on stderr at the end */
	int assume_yes;     /* skip the confirmation of a long sweep */
	int json;           /* JSON on stdout instead of the summary */
	const char *csv;    /* write every flight to this file, or NULL */
};

/* Long runs ask first: 1 to go on; 0 (after the message) when 'estimate' (s) is above
 * three minutes, 'assume_yes' is 0 and the user does not confirm (or there is no
 * terminal to ask). 'what' names the run ("sweep", "flight"). */
int cli_confirm(double estimate, int assume_yes, const char *what);

/* Estimate one flight of 'v' with 'o' from a coarse pilot flight (ap_flight_estimate):
 * its wall time in '*seconds'. A flight that would exceed its step budget, or whose
 * pilot fails, is an error (printed): EXIT_USAGE or EXIT_FAIL; else EXIT_OK. */
int cli_flight_estimate(const struct cli_model *m, const struct ap_vehicle *v, const struct ap_flight_opts *o,
                        double *seconds);

/* Estimated wall time of a sweep over 'ranges' (one flight of it is timed); NAN if that
 * flight fails. */
double cli_sweep_estimate(struct cli_model *m, const struct cli_common *c,
                          const struct ap_range *ranges, unsigned threads);

/* A sweep over 'ranges' with its estimate, confirmation, progress and report; shared by
 * `sweep` and `interactive`. Returns an exit code. */
int cli_run_sweep(struct cli_model *m, const struct cli_common *c, const struct ap_range *ranges,
                  const struct cli_sweep_args *a);

/* The number of processors to use by default (1..AP_SWEEP_MAX_THREADS). */
unsigned cli_default_threads(void);

/* The command entry points. */
int cmd_motors(int argc, char **argv);
int cmd_motor(int argc, char **argv);
int cmd_fly(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_converge(int argc, char **argv);
int cmd_trade(int argc, char **argv), cmd_optimize(int argc, char **argv);
int cmd_interactive(int argc, char **argv);
int cmd_report(int argc, char **argv);
int cmd_atmosphere(int argc, char **argv);
int cmd_dispersion(int argc, char **argv), cmd_merge(int argc, char **argv);
int cmd_verify(int argc, char **argv);
int cmd_diff(int argc, char **argv);

#endif
