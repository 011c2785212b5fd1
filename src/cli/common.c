/* common.c: option handling, model loading, summaries and output helpers shared by the
 * apogee commands (see cli.h). */
#include <config.h>

#include "cli.h"
#include "accuracy.h"
#include "atomic.h"
#include "dispersion.h"
#include "text.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

const char *cli_command = NULL;

const char cli_common_help[] = CLI_HELP_HEAD CLI_HELP_VEHICLE CLI_HELP_DT CLI_HELP_T_MAX CLI_HELP_MODEL
	CLI_HELP_METHOD CLI_HELP_TOL CLI_HELP_ATMOSPHERE CLI_HELP_MAX_STEPS CLI_HELP_LAUNCH CLI_HELP_HELP;

void cli_error(const char *fmt, ...)
{
	va_list ap;

	fflush(stdout);
	fputs("apogee: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
}

int cli_usage_error(const char *fmt, ...)
{
	va_list ap;

	fputs("apogee: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	if (cli_command)
		fprintf(stderr, "Try 'apogee %s --help' for more information.\n", cli_command);
	else
		fputs("Try 'apogee --help' for more information.\n", stderr);
	return EXIT_USAGE;
}

int cli_getopt(int argc, char **argv, const char *shortopts, const struct option *longopts)
{
	char so[64];
	int c;

	/* A leading ':' makes getopt tell a missing argument (':') from an unknown option. */
	snprintf(so, sizeof so, ":%s", shortopts);
	opterr = 0;
	c = getopt_long(argc, argv, so, longopts, NULL);
	if (c == '?') {
		if (optopt >= 256)
			cli_usage_error("option '%s' doesn't allow an argument", argv[optind - 1]);
		else if (optopt)
			cli_usage_error("invalid option -- '%c'", optopt);
		else
			cli_usage_error("unrecognized option '%s'", argv[optind - 1]);
	} else if (c == ':') {
		cli_usage_error("option '%s' requires an argument", argv[optind - 1]);
		c = '?';
	}
	return c;
}

int cli_number(const char *name, const char *arg, double *out)
{
	if (ap_parse_double(arg, out) != 0) {
		cli_usage_error("%s: '%s' is not a finite number", name, arg);
		return -1;
	}
	return 0;
}

int cli_threads(const char *arg, unsigned *out)
{
	double x;

	if (cli_number("--threads", arg, &x) != 0)
		return -1;
	if (!(x >= 1 && x <= AP_SWEEP_MAX_THREADS && x == floor(x))) {
		cli_usage_error("--threads: '%s' is not a whole number from 1 to %d", arg, AP_SWEEP_MAX_THREADS);
		return -1;
	}
	*out = (unsigned)x;
	return 0;
}

int cli_sample(const char *arg, double *out)
{
	double x;

	if (cli_number("--sample", arg, &x) != 0)
		return -1;
	if (!(x > 0)) {
		cli_usage_error("--sample: %s s must be positive", arg);
		return -1;
	}
	if (!(x >= AP_TRACE_INTERVAL_MIN)) {
		cli_usage_error("--sample: %s s is below the shortest interval, %g s", arg, AP_TRACE_INTERVAL_MIN);
		return -1;
	}
	*out = x;
	return 0;
}

int cli_number_list(const char *name, const char *arg, double *out, int max)
{
	struct ap_diag d;
	size_t n;

	if (ap_parse_list(arg, out, (size_t)max, &n, &d) != AP_OK) {
		cli_usage_error("%s: %s", name, d.msg);
		return -1;
	}
	return (int)n;
}

void cli_common_init(struct cli_common *c)
{
	memset(c, 0, sizeof *c);
	c->payload = NAN;
	c->accuracy = NAN;
	ap_flight_opts_default(&c->opts);
	c->opts.cancel = &cli_cancel;
}

/* A launch option (OPT_LAUNCH + k): checked now, applied when the model loads. */
static int launch_option(struct cli_common *c, int k, const char *arg)
{
	const int other = k == OPT_SPEED_MPS - OPT_LAUNCH ? OPT_MACH - OPT_LAUNCH : OPT_SPEED_MPS - OPT_LAUNCH;
	struct ap_launch scratch;
	struct ap_diag d;

	ap_launch_default(&scratch);
	if (ap_launch_set_key(&scratch, ap_launch_keys[k], arg, &d) != AP_OK) {
		cli_usage_error("--%s", d.msg);
		return -1;
	}
	if ((k == OPT_SPEED_MPS - OPT_LAUNCH || k == OPT_MACH - OPT_LAUNCH) && c->launch[other]) {
		cli_usage_error("--%s and --%s both give the launch speed: give one of them", ap_launch_keys[k],
		                ap_launch_keys[other]);
		return -1;
	}
	c->launch[k] = arg;
	return 1;
}

int cli_common_option(struct cli_common *c, int opt, const char *arg)
{
	double x;

	if (opt >= OPT_LAUNCH && opt < OPT_LAUNCH + AP_LAUNCH_NKEYS)
		return launch_option(c, opt - OPT_LAUNCH, arg);
	switch (opt) {
	case OPT_WIND:
		if (!arg[0]) {
			cli_usage_error("--wind: no file named");
			return -1;
		}
		c->wind = arg;
		return 1;
	case OPT_ORBIT_ALTITUDE:
		if (cli_number("--orbit-altitude", arg, &x) != 0)
			return -1;
		if (!(x >= 0 && x <= 1e12)) {
			cli_usage_error("--orbit-altitude %s: write an altitude in metres, 0 to 1e12", arg);
			return -1;
		}
		c->opts.orbit_altitude = x;
		return 1;
	case OPT_VEHICLE: c->vehicle = arg; return 1;
	case OPT_DATA_DIR: c->data_dir = arg; return 1;
	case OPT_MR: c->mr = arg; return 1;
	case OPT_NO_DRAG: c->opts.drag = 0; return 1;
	case OPT_PAYLOAD:
		if (cli_number("--payload", arg, &x) != 0)
			return -1;
		if (!(x > 0)) {
			cli_usage_error("--payload: %s kg must be a positive mass", arg);
			return -1;
		}
		c->payload = x;
		return 1;
	case OPT_DT:
		if (cli_number("--dt", arg, &x) != 0)
			return -1;
		if (!(x > 0)) {
			cli_usage_error("--dt: time step %s s must be positive", arg);
			return -1;
		}
		c->opts.dt = x;
		return 1;
	case OPT_T_MAX:
		if (cli_number("--t-max", arg, &x) != 0)
			return -1;
		if (!(x > 0)) {
			cli_usage_error("--t-max: %s s must be positive", arg);
			return -1;
		}
		c->opts.t_max = x;
		return 1;
	case OPT_METHOD:
		if (ap_method_parse(arg, &c->opts.method) != 0) {
			cli_usage_error("--method: '%s' is not a method (expected euler, rk4 or dopri5)", arg);
			return -1;
		}
		c->method_given = 1;
		return 1;
	case OPT_MAX_STEPS:
		if (cli_number("--max-steps", arg, &x) != 0)
			return -1;
		if (!(x >= 1 && x <= 1e15 && x == floor(x))) {
			cli_usage_error("--max-steps: '%s' is not a whole number from 1 to 1e15", arg);
			return -1;
		}
		c->opts.max_steps = (unsigned long long)x;
		return 1;
	case OPT_RTOL:
	case OPT_ATOL:
		if (cli_number(opt == OPT_RTOL ? "--rtol" : "--atol", arg, &x) != 0)
			return -1;
		if (!(x > 0) || (opt == OPT_RTOL && x >= 1)) {
			cli_usage_error("%s: %s must be positive%s", opt == OPT_RTOL ? "--rtol" : "--atol", arg,
			                opt == OPT_RTOL ? " and below 1" : "");
			return -1;
		}
		if (opt == OPT_RTOL && x < AP_FLIGHT_RTOL_MIN) {
			cli_usage_error("--rtol: %s is below %g, the tightest double precision can deliver", arg,
			                AP_FLIGHT_RTOL_MIN);
			return -1;
		}
		*(opt == OPT_RTOL ? &c->opts.rtol : &c->opts.atol) = x;
		c->tol_given = 1;
		return 1;
	case OPT_ATMOSPHERE:
		if (!arg[0] || strchr(arg, '/') || arg[0] == '.') {
			cli_usage_error("--atmosphere: '%s' is not an atmosphere (expected paper, us1976 or a table's name "
			                "in the data folder's atmosphere/)", arg);
			return -1;
		}
		c->atmosphere = arg;
		return 1;
	case OPT_DENSITY_INTERP:
		if (strcmp(arg, "linear") != 0 && strcmp(arg, "log") != 0) {
			cli_usage_error("--density-interp: '%s' (expected linear or log)", arg);
			return -1;
		}
		c->log_density = strcmp(arg, "log") == 0;
		return 1;
	case OPT_GRAVITY:
		if (strcmp(arg, "inverse-square") == 0) {
			c->opts.gravity = AP_GRAVITY_INVERSE_SQUARE;
		} else if (strcmp(arg, "uniform") == 0) {
			c->opts.gravity = AP_GRAVITY_UNIFORM;
		} else if (strcmp(arg, "none") == 0) {
			c->opts.gravity = AP_GRAVITY_NONE;
		} else {
			cli_usage_error("--gravity: '%s' is not a gravity model (expected inverse-square, uniform or none)",
			                arg);
			return -1;
		}
		return 1;
	}
	return 0;
}

static int is_dir(const char *path)
{
	struct stat st;

	return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

const char *cli_share_dir(void)
{
	static char share[PATH_MAX];
	char exe[PATH_MAX], *slash;
	ssize_t n;

	if (share[0])
		return share;
	/* A binary run from the build tree uses the source tree's files, so `src/apogee`
	 * works right after `make`, before (or without) `make install`. */
	n = readlink("/proc/self/exe", exe, sizeof exe - 1);
	if (n > 0) {
		exe[n] = '\0';
		slash = strrchr(exe, '/');
		if (slash)
			*slash = '\0';
		if (strcmp(exe, AP_BUILDDIR "/src") == 0 || strcmp(exe, AP_BUILDDIR "/src/.libs") == 0) {
			snprintf(share, sizeof share, "%s", AP_SRCDIR);
			return share;
		}
	}
	snprintf(share, sizeof share, "%s", AP_PKGDATADIR);
	return share;
}

int cli_data_dir(char *out, size_t size, const struct cli_common *c)
{
	const char *env = getenv("APOGEE_DATA_DIR");

	if (c->data_dir)
		snprintf(out, size, "%s", c->data_dir);
	else if (env && env[0])
		snprintf(out, size, "%s", env);
	else
		snprintf(out, size, "%s/data", cli_share_dir());
	if (!is_dir(out)) {
		cli_error("data folder '%s' does not exist%s", out,
		          c->data_dir ? "" : " (set --data-dir or APOGEE_DATA_DIR)");
		return -1;
	}
	return 0;
}

void cli_named_file(char *out, size_t size, const char *dir, const char *name)
{
	size_t len = strlen(name);
	struct stat st;

	/* a folder of the same name in the working directory does not hide the data's file */
	if (strchr(name, '/') || (stat(name, &st) == 0 && !S_ISDIR(st.st_mode)))
		snprintf(out, size, "%s", name);
	else
		snprintf(out, size, "%s/%s%s", dir, name, len > 4 && strcmp(name + len - 4, ".ini") == 0 ? "" : ".ini");
}

/* The wind table: --wind FILE (a path as it is when it has a '/' or names a file, else
 * DATA/wind/FILE.csv), else the vehicle's 'wind' (ap_vehicle_table_path), else none. */
static enum ap_status load_wind(struct cli_model *m, const struct cli_common *c, struct ap_diag *d)
{
	struct stat st;

	if (c->wind && (strchr(c->wind, '/') || stat(c->wind, &st) == 0))
		snprintf(m->wind_path, sizeof m->wind_path, "%s", c->wind);
	else if (c->wind)
		snprintf(m->wind_path, sizeof m->wind_path, "%s/wind/%s.csv", m->data_dir, c->wind);
	else if (!m->vehicle.wind[0])
		return AP_OK;
	else if (ap_vehicle_table_path(m->wind_path, sizeof m->wind_path, m->vehicle_path, m->data_dir, "wind",
	                               m->vehicle.wind, d) != AP_OK)
		return AP_EDATA;
	return ap_vehicle_wind_load(&m->wind, m->wind_path, d);
}

/* The launch options over the vehicle file's [launch]: each given one, and launch.set. */
static void apply_launch(struct ap_launch *l, const struct cli_common *c)
{
	size_t k;

	for (k = 0; k < AP_LAUNCH_NKEYS; k++) {
		if (!c->launch[k])
			continue;
		(void)ap_launch_set_key(l, ap_launch_keys[k], c->launch[k], NULL); /* checked when parsed */
		l->set = 1;
		if (k == OPT_MACH - OPT_LAUNCH)
			l->speed_mps = 0;
		else if (k == OPT_SPEED_MPS - OPT_LAUNCH)
			l->mach = NAN;
	}
}

/* The files this run has read (cli_input_add), which no output may replace. */
#define CLI_MAX_INPUTS 48
static struct cli_input {
	const char *role;
	char path[4200];
	dev_t dev;
	ino_t ino;
} inputs[CLI_MAX_INPUTS];
static size_t ninputs;

void cli_input_add(const char *role, const char *path)
{
	char file[4200];
	const char *colon;
	struct stat st;

	if (!path || !path[0] || ninputs >= CLI_MAX_INPUTS)
		return;
	/* a thrust curve's "FILE:NAME": the file */
	colon = strrchr(path, ':');
	snprintf(file, sizeof file, "%.*s", colon && colon != path && access(path, F_OK) != 0 ? (int)(colon - path)
	                                                                                      : (int)strlen(path), path);
	if (stat(file, &st) != 0 || !S_ISREG(st.st_mode))
		return;
	inputs[ninputs].role = role;
	snprintf(inputs[ninputs].path, sizeof inputs[ninputs].path, "%s", file);
	inputs[ninputs].dev = st.st_dev, inputs[ninputs].ino = st.st_ino;
	ninputs++;
}

int cli_output_check(const char *out)
{
	struct stat st;
	size_t i;

	if (!out || stat(out, &st) != 0 || !S_ISREG(st.st_mode))
		return EXIT_OK; /* new, or a device, FIFO or descriptor: written directly, nothing read there */
	for (i = 0; i < ninputs; i++) {
		char as[4300] = ""; /* the input's own name, when the output reaches it by another */

		if (inputs[i].dev != st.st_dev || inputs[i].ino != st.st_ino)
			continue;
		if (strcmp(inputs[i].path, out) != 0)
			snprintf(as, sizeof as, " (%s)", inputs[i].path);
		return cli_usage_error("%s: is the %s this run reads%s: writing there would replace it; give another file",
		                       out, inputs[i].role, as);
	}
	return EXIT_OK;
}

int cli_model_load(struct cli_model *m, struct cli_common *c)
{
	char motors[4200], path[4200], vehicles[4200], aero_path[4200] = "";
	struct ap_diag d;

	memset(m, 0, sizeof *m);
	if (cli_data_dir(m->data_dir, sizeof m->data_dir, c) != 0)
		return EXIT_USAGE;
	snprintf(vehicles, sizeof vehicles, "%s/vehicles", m->data_dir);
	cli_named_file(m->vehicle_path, sizeof m->vehicle_path, vehicles, c->vehicle ? c->vehicle : "pegasus-xl");
	snprintf(motors, sizeof motors, "%s/motors", m->data_dir);
	if (ap_vehicle_load(&m->vehicle, m->vehicle_path, motors, &d) != AP_OK)
		goto fail;
	if (c->atmosphere && strcmp(c->atmosphere, "us1976") == 0) {
		if (ap_atmos_load_us1976(&m->atm, m->data_dir, &d) != AP_OK)
			goto fail;
	} else {
		/* --atmosphere NAME is a bare name (checked when parsed); the vehicle's own may be a path */
		if (ap_vehicle_table_path(path, sizeof path, m->vehicle_path, m->data_dir, "atmosphere",
		                          c->atmosphere && strcmp(c->atmosphere, "paper") != 0 ? c->atmosphere
		                                                                               : m->vehicle.atmosphere,
		                          &d) != AP_OK ||
		    ap_atmos_load(&m->atm, path, &d) != AP_OK)
			goto fail;
	}
	if (ap_atmos_set_log_density(&m->atm, c->log_density, &d) != AP_OK)
		goto fail;
	if (m->vehicle.body && !isnan(m->vehicle.body_cd)) {
		if (ap_aero_constant(&m->aero, m->vehicle.body_cd, &d) != AP_OK)
			goto fail;
	} else if (ap_vehicle_table_path(path, sizeof path, m->vehicle_path, m->data_dir, "aero", m->vehicle.aero,
	                                 &d) != AP_OK ||
	           ap_aero_load(&m->aero, path, &d) != AP_OK) {
		goto fail;
	} else {
		snprintf(aero_path, sizeof aero_path, "%s", path);
	}
	if (!isnan(c->payload) && ap_vehicle_set_payload(&m->vehicle, c->payload, &d) != AP_OK)
		goto fail;
	if (c->mr && ap_vehicle_set_mr_text(&m->vehicle, c->mr, &d) != AP_OK) {
		cli_usage_error("--mr: %s", d.msg);
		cli_model_free(m);
		return EXIT_USAGE;
	}
	if (load_wind(m, c, &d) != AP_OK)
		goto fail;
	apply_launch(&m->vehicle.launch, c);
	{ /* what the model was read from: no output may replace it */
		size_t i;

		cli_input_add("vehicle file", m->vehicle_path);
		for (i = 0; i < m->vehicle.nstages; i++) {
			cli_input_add("motor file", m->vehicle.stage[i].motor.path);
			if (m->vehicle.stage[i].motor.curve)
				cli_input_add("thrust curve", m->vehicle.stage[i].motor.curve->path);
			cli_input_add("pitch program", m->vehicle.stage[i].steer.pitch_path);
		}
		cli_input_add("atmosphere table", m->atm.path);
		cli_input_add("drag table", aero_path);
		cli_input_add("wind table", m->wind_path);
	}
	if (m->wind.n > 0) { /* a wind blows sideways: the flight is a 3-DOF one */
		c->opts.wind = &m->wind;
		m->vehicle.launch.set = 1;
	}
	return EXIT_OK;
fail:
	cli_error("%s", d.msg);
	cli_model_free(m);
	return EXIT_USAGE;
}

int cli_accuracy(struct cli_common *c, const char *arg)
{
	double x;

	if (ap_parse_double(arg, &x) != 0 || !(x > 0)) {
		cli_usage_error("--accuracy: '%s' is not a distance in metres (a positive number without a unit: 1, "
		                "0.001, 1e-3)", arg);
		return -1;
	}
	c->accuracy = x;
	return 0;
}

int cli_apply_accuracy(struct cli_common *c, const struct cli_model *m, int quiet)
{
	struct ap_accuracy a;
	struct ap_diag d;
	enum ap_status st;

	if (isnan(c->accuracy))
		return EXIT_OK;
	if (c->method_given && c->opts.method != AP_METHOD_DOPRI5)
		return cli_usage_error("--accuracy picks dopri5's tolerances; %s steps at a fixed --dt (drop --method "
		                       "%s, or give --method dopri5)", ap_method_name(c->opts.method),
		                       ap_method_name(c->opts.method));
	if (c->tol_given)
		return cli_usage_error("--accuracy and --rtol/--atol both set dopri5's tolerances: give one or the "
		                       "other");
	st = ap_flight_tolerances_for(&m->vehicle, &m->atm, &m->aero, &c->opts, c->accuracy, &a, &d);
	if (st != AP_OK) {
		cli_error("--accuracy %g m: %s", c->accuracy, d.msg);
		return st == AP_EINVAL ? EXIT_USAGE : EXIT_FAIL;
	}
	c->opts.method = AP_METHOD_DOPRI5;
	c->opts.rtol = a.rtol, c->opts.atol = a.atol;
	if (!quiet)
		fprintf(stderr, "apogee: --accuracy %g m: dopri5 rtol %g, atol %g (the apogee at rtol/10 differs by "
		        "%.2g m; %d flights to find them)\n", c->accuracy, a.rtol, a.atol, a.estimate, a.flights);
	return EXIT_OK;
}

void cli_model_free(struct cli_model *m)
{
	ap_vehicle_free(&m->vehicle);
	ap_atmos_free(&m->atm);
	ap_aero_free(&m->aero);
	ap_table_free(&m->wind);
}

static void print_time(FILE *f, double t)
{
	if (isnan(t))
		fputs("never", f);
	else
		fprintf(f, "%.2f s", t);
}

/* A pressure in the unit that fits: Pa below 1 kPa, kPa below 1 MPa, MPa above. */
static void print_pressure(FILE *f, double pa)
{
	if (fabs(pa) < 1e3)
		fprintf(f, "%.1f Pa", pa);
	else if (fabs(pa) < 1e6)
		fprintf(f, "%.1f kPa", pa / 1e3);
	else
		fprintf(f, "%.3f MPa", pa / 1e6);
}

/* One design-load line: "<what>, <side>: <value> at <t> s, <h> km", or "not reached". */
static void print_load(FILE *f, const char *what, const char *side, double x, double t, double h, int pressure)
{
	char label[64];

	snprintf(label, sizeof label, "%s, %s:", what, side);
	fprintf(f, " %-35s ", label);
	if (isnan(x)) {
		fputs("not reached\n", f);
		return;
	}
	if (pressure)
		print_pressure(f, x);
	else
		fprintf(f, "%.2f g0", x);
	fprintf(f, " at %.2f s, %.3f km\n", t, h / 1000);
}

static void print_mach(FILE *f, double m)
{
	if (isnan(m))
		fputs("not reached", f);
	else
		fprintf(f, "%.3f", m);
}

/* ", uniform gravity", ", no gravity" or "" for the run's gravity model. */
static const char *gravity_note(enum ap_gravity g)
{
	return g == AP_GRAVITY_UNIFORM ? ", uniform gravity" : g == AP_GRAVITY_NONE ? ", no gravity" : "";
}

void cli_warn_dispersion(const struct ap_disp_def *d)
{
	char msg[512];
	size_t i;

	for (i = 0; i < d->ninputs; i++)
		if (ap_disp_input_suspect(&d->input[i], msg, sizeof msg))
			fprintf(stderr, "apogee: %s:%d: warning: %s\n", d->path, d->input[i].line, msg);
}

void cli_warn_backpressure(const struct ap_vehicle *v, const struct ap_flight_result *r)
{
	size_t i;

	for (i = 0; i < v->nstages && i < r->nstages; i++) {
		const struct ap_backpressure *b = &r->backpressure[i];

		if (!b->clamped)
			continue;
		if (b->at_ignition)
			fprintf(stderr, "apogee: warning: stage %zu's net thrust is negative at ignition (vacuum thrust %.4g kN, "
			        "ambient pressure %.4g kPa on the %.4g m^2 nozzle exit: %.4g kN)", i + 1, b->vac_ignition / 1000,
			        b->p_ignition / 1000, v->stage[i].motor.exit_area, b->back_ignition / 1000);
		else
			fprintf(stderr, "apogee: warning: stage %zu's net thrust falls to 0 during its burn (the ambient "
			        "pressure on its %.4g m^2 nozzle exit outweighs its vacuum thrust)", i + 1,
			        v->stage[i].motor.exit_area);
		if (isnan(b->t_positive))
			fputs("; it does not turn positive again before burnout", stderr);
		else
			fprintf(stderr, "; it turns positive at %.3f km (t = %.2f s)", b->h_positive / 1000, b->t_positive);
		if (b->later)
			fprintf(stderr, "; it falls to 0 again at %.3f km (t = %.2f s)%s", b->h_later / 1000, b->t_later,
			        isnan(b->t_later_end) ? " and stays there until burnout" : "");
		if (b->later && !isnan(b->t_later_end))
			fprintf(stderr, ", positive again from t = %.2f s", b->t_later_end);
		fputc('\n', stderr);
	}
}

static void print_orbit(FILE *f, const char *what, const struct ap_orbit_elems *e)
{
	if (isnan(e->eccentricity))
		return;
	if (isfinite(e->apogee_alt_m))
		fprintf(f, " %-22s perigee %.1f km, apogee %.1f km, e %.5f, a %.1f km, inclination %.3f deg\n", what,
		        e->perigee_alt_m / 1000, e->apogee_alt_m / 1000, e->eccentricity, e->sma_m / 1000,
		        e->inclination_deg);
	else
		fprintf(f, " %-22s open (e %.5f): perigee %.1f km, inclination %.3f deg\n", what, e->eccentricity,
		        e->perigee_alt_m / 1000, e->inclination_deg);
}

/* A 3-DOF flight's launch, orbits and impact point. */
static void print_flight3(FILE *f, const struct ap_vehicle *v, const struct ap_flight_opts *o,
                          const struct ap_flight_result *r)
{
	const struct ap_launch *L = &v->launch;
	char what[32];
	size_t i;

	fputs("\nTrajectory (3-DOF):\n", f);
	fprintf(f, " Launch:                %.4f deg, %.4f deg, %.3f km, ", L->latitude_deg, L->longitude_deg,
	        L->altitude_m / 1000);
	if (!isnan(L->mach))
		fprintf(f, "Mach %.3g", L->mach);
	else
		fprintf(f, "%.1f m/s", L->speed_mps);
	fprintf(f, ", flight path %.1f deg, heading %.1f deg", L->flight_path_angle_deg, L->heading_deg);
	if (L->ignition_delay_s > 0 && v->nstages > 0)
		fprintf(f, ", stage 1 lit after %.2f s", L->ignition_delay_s);
	fputc('\n', f);
	for (i = 0; i < v->nstages; i++) {
		snprintf(what, sizeof what, "Orbit at burnout %zu:", i + 1);
		print_orbit(f, what, &r->orbit_burnout[i]);
	}
	if (isnan(r->t_orbit))
		fprintf(f, " Orbit:                 not reached (never a perigee at or above %.1f km)\n",
		        o->orbit_altitude / 1000);
	else
		fprintf(f, " Orbit:                 reached at %.2f s (the perigee at %.1f km)\n", r->t_orbit,
		        o->orbit_altitude / 1000);
	print_orbit(f, "Final orbit:", &r->orbit_final);
	if (!isnan(r->impact_downrange_m))
		fprintf(f, " Impact point:          %.4f deg, %.4f deg, %.3f km downrange\n", r->impact_latitude_deg,
		        r->impact_longitude_deg, r->impact_downrange_m / 1000);
	else
		fprintf(f, " Downrange at the end:  %.3f km (%.4f deg, %.4f deg)\n", r->final.downrange_m / 1000,
		        r->final.latitude_deg, r->final.longitude_deg);
}

void cli_print_flight(FILE *f, const char *title, const struct ap_vehicle *v,
                      const struct ap_flight_opts *o, const struct ap_flight_result *r)
{
	size_t i;
	int pressure = 0;

	fprintf(f, "%s:\n", title);
	fputs(" Stage mass fractions: ", f);
	for (i = 0; i < v->nstages; i++)
		fprintf(f, "%s%.4f", i ? ", " : "", v->stage[i].mr);
	fprintf(f, " (overall %.4f)\n", ap_vehicle_mr_overall(v));
	if (r->end == AP_END_ESCAPE)
		fputs(" Maximum altitude:     none: the vehicle escapes Earth's gravity\n", f);
	else if (isnan(r->apogee))
		fprintf(f, " Maximum altitude:     not reached (the flight ended at %.2f s: %s)\n", r->t_end,
		        ap_flight_end_name(r->end));
	else
		fprintf(f, " Maximum altitude:     %.3f km\n Apogee time:          %.2f s\n",
		        r->apogee / 1000, r->t_apogee);
	if (isnan(r->apogee))
		fprintf(f, " Highest altitude:     %.3f km at %.2f s\n", r->h_max / 1000, r->t_h_max);
	fputs(" Mach:                 ", f);
	print_mach(f, r->mach_max_up);
	fputs(" (", f);
	print_mach(f, r->mach_max_down);
	fputs(")\n", f);
	fputs(" Space flight:         ", f);
	if (isnan(r->t_karman_up)) {
		fputs("never above 100 km\n", f);
	} else {
		print_time(f, r->t_karman_up);
		fputs(" - ", f);
		if (isnan(r->t_karman_down))
			fputs("not reached", f);
		else
			fprintf(f, "%.2f s (%.2f s above 100 km)", r->t_karman_down, r->t_karman_down - r->t_karman_up);
		fputc('\n', f);
	}
	fputs(" Crash time:           ", f);
	if (isnan(r->t_impact))
		fprintf(f, "not reached (the flight ended at %.2f s: %s)\n", r->t_end, ap_flight_end_name(r->end));
	else
		fprintf(f, "%.2f s at %.1f m/s\n", r->t_impact, r->v_impact);
	if (r->end == AP_END_T_MAX || r->end == AP_END_T_CAP)
		fprintf(f, " Final state (%s):%*s%.2f s, %.3f km, %.1f m/s (vertical %.1f m/s), %.4f deg, %.4f deg, "
		        "%.3f km downrange\n", ap_flight_end_name(r->end), (int)(8 - strlen(ap_flight_end_name(r->end))), "",
		        r->final.t_s, r->final.altitude_m / 1000,
		        r->final.speed_mps, r->final.vertical_speed_mps, r->final.latitude_deg, r->final.longitude_deg,
		        r->final.downrange_m / 1000);
	if (r->three_dof)
		print_flight3(f, v, o, r);
	fputs("\nVehicle Dynamics:\n", f);
	for (i = 0; i < v->nstages; i++) {
		if (isnan(r->stage_dv[i])) {
			fprintf(f, " Stage %zu delta-V: not reached (the flight ended first)\n", i + 1);
			continue;
		}
		fprintf(f, " Stage %zu delta-V: %.3f km/s  (burnout at %.2f s, %.3f km, %.3f km/s)\n", i + 1,
		        r->stage_dv[i] / 1000, r->burnout[i].t, r->burnout[i].h / 1000, r->burnout[i].v / 1000);
	}
	for (i = 0; i < v->nstages && !pressure; i++)
		pressure = v->stage[i].motor.exit_area > 0;
	if (r->three_dof) { /* inertial speeds, and the steering loss */
		fprintf(f, "\nDelta-v budget (km/s):  ideal   gravity loss  drag loss  pressure loss  steering loss  "
		        "achieved\n");
		for (i = 0; i < v->nstages && !isnan(r->budget[i].ideal); i++)
			fprintf(f, " Stage %zu %20.3f %14.3f %10.3f %14.3f %14.3f %9.3f\n", i + 1, r->budget[i].ideal / 1000,
			        r->budget[i].gravity_loss / 1000, r->budget[i].drag_loss / 1000,
			        r->budget[i].pressure_loss / 1000, r->steering_loss[i] / 1000, r->budget[i].achieved / 1000);
	} else if (pressure) {
		fprintf(f, "\nDelta-v budget (km/s):  ideal   gravity loss  drag loss  pressure loss  achieved\n");
		for (i = 0; i < v->nstages && !isnan(r->budget[i].ideal); i++)
			fprintf(f, " Stage %zu %20.3f %14.3f %10.3f %14.3f %9.3f\n", i + 1, r->budget[i].ideal / 1000,
			        r->budget[i].gravity_loss / 1000, r->budget[i].drag_loss / 1000,
			        r->budget[i].pressure_loss / 1000, r->budget[i].achieved / 1000);
	} else {
		fprintf(f, "\nDelta-v budget (km/s):  ideal   gravity loss  drag loss  achieved\n");
		for (i = 0; i < v->nstages && !isnan(r->budget[i].ideal); i++)
			fprintf(f, " Stage %zu %20.3f %14.3f %10.3f %9.3f\n", i + 1, r->budget[i].ideal / 1000,
			        r->budget[i].gravity_loss / 1000, r->budget[i].drag_loss / 1000, r->budget[i].achieved / 1000);
	}
	fputs("\nDesign loads:\n", f);
	print_load(f, "Maximum dynamic pressure", "ascent", r->q_max_ascent, r->t_q_max_ascent, r->h_q_max_ascent, 1);
	print_load(f, "Maximum dynamic pressure", "descent", r->q_max_descent, r->t_q_max_descent, r->h_q_max_descent, 1);
	print_load(f, "Maximum acceleration", "ascent", r->accel_max_ascent_g0, r->t_accel_max_ascent,
	           r->h_accel_max_ascent, 0);
	print_load(f, "Maximum acceleration", "descent", r->accel_max_descent_g0, r->t_accel_max_descent,
	           r->h_accel_max_descent, 0);
	if (o->method == AP_METHOD_DOPRI5)
		fprintf(f, " Payload %.1f kg, lift-off mass %.1f kg; dopri5, rtol %g, atol %g: %llu steps (%llu rejected), "
		        "%llu right-hand-side evaluations%s%s\n", v->payload, ap_vehicle_mass0(v), o->rtol, o->atol, r->steps,
		        r->rejected, r->rhs_evals, o->drag ? "" : ", no drag",
		        gravity_note(o->gravity));
	else
		fprintf(f, " Payload %.1f kg, lift-off mass %.1f kg; %s, dt = %g s, %llu steps, %llu right-hand-side "
		        "evaluations%s%s\n", v->payload, ap_vehicle_mass0(v), o->method == AP_METHOD_RK4 ? "RK4" : "Euler",
		        o->dt, r->steps, r->rhs_evals, o->drag ? "" : ", no drag",
		        gravity_note(o->gravity));
}

/* --- signals ------------------------------------------------------------------------ */

static const int stop_signals[] = { SIGINT, SIGTERM, SIGHUP };
volatile sig_atomic_t cli_cancel;
static volatile sig_atomic_t polling;     /* the running code checks cli_cancel */
static volatile sig_atomic_t guard_armed; /* guard_path is a temporary file to remove */
static char guard_path[4096];

/* End the process by 'sig' (so a calling shell sees it, and stops its loop too), after
 * removing the guarded temporary file. Async-signal-safe. */
static void die_by(int sig)
{
	struct sigaction sa;
	sigset_t set;

	if (guard_armed)
		unlink(guard_path);
	sa.sa_handler = SIG_DFL;
	sa.sa_flags = 0;
	sigemptyset(&sa.sa_mask);
	sigaction(sig, &sa, NULL);
	sigemptyset(&set);
	sigaddset(&set, sig);
	sigprocmask(SIG_UNBLOCK, &set, NULL);
	raise(sig);
	_exit(128 + sig);
}

static void on_signal(int sig)
{
	if (!polling || cli_cancel)
		die_by(sig); /* nothing checks the flag now, or a second signal: stop at once */
	cli_cancel = sig;
}

void cli_signals_install(void)
{
	struct sigaction sa, old;
	size_t i;

	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	for (i = 0; i < sizeof stop_signals / sizeof stop_signals[0]; i++)
		sigaddset(&sa.sa_mask, stop_signals[i]);
	for (i = 0; i < sizeof stop_signals / sizeof stop_signals[0]; i++)
		if (sigaction(stop_signals[i], NULL, &old) == 0 && old.sa_handler != SIG_IGN)
			sigaction(stop_signals[i], &sa, NULL);
}

void cli_signals_poll(int on)
{
	polling = on;
	if (!on && cli_cancel) {
		fputs("apogee: interrupted\n", stderr);
		die_by(cli_cancel);
	}
}

int cli_signals_exit(int status)
{
	if (cli_cancel)
		die_by(cli_cancel);
	return status;
}

/* Block (or with 'old', restore) the stop signals around a step that must not be cut. */
static void block_signals(sigset_t *old)
{
	sigset_t set;
	size_t i;

	sigemptyset(&set);
	for (i = 0; i < sizeof stop_signals / sizeof stop_signals[0]; i++)
		sigaddset(&set, stop_signals[i]);
	sigprocmask(SIG_BLOCK, &set, old);
}

int cli_write_file(const char *path, cli_writer fn, const void *arg)
{
	struct ap_atomic_file a;
	struct ap_diag d;
	sigset_t old;
	int was_polling = polling, st = EXIT_OK;

	if (cli_output_check(path) != EXIT_OK)
		return EXIT_USAGE;
	cli_signals_poll(0); /* a signal while writing removes the temporary file and stops */
	block_signals(&old);
	if (ap_atomic_open(&a, path, &d) != AP_OK) {
		sigprocmask(SIG_SETMASK, &old, NULL);
		cli_error("%s", d.msg);
		return EXIT_FAIL;
	}
	if (a.tmp[0]) {
		snprintf(guard_path, sizeof guard_path, "%s", a.tmp);
		guard_armed = 1;
	}
	sigprocmask(SIG_SETMASK, &old, NULL);
	fn(a.f, arg);
	/* the rename, or the copy into a hard-linked file, is not cut short */
	block_signals(&old);
	if (ap_atomic_commit(&a, &d) != AP_OK)
		st = EXIT_FAIL;
	guard_armed = 0;
	sigprocmask(SIG_SETMASK, &old, NULL);
	if (st != EXIT_OK)
		cli_error("%s", d.msg);
	polling = was_polling;
	return st;
}

int cli_finish_stdout(int status)
{
	int err = 0;

	if (fflush(stdout) != 0 || ferror(stdout))
		err = errno ? errno : EIO;
	if (fclose(stdout) != 0 && !err)
		err = errno ? errno : EIO;
	if (err) {
		fprintf(stderr, "apogee: write error on standard output: %s\n", strerror(err));
		return EXIT_FAIL;
	}
	return status;
}

double cli_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_format_duration(char *buf, size_t size, double s)
{
	ap_text_duration(buf, size, s);
}

void cli_progress_init(struct cli_progress *p, int quiet)
{
	p->enabled = !quiet && isatty(STDERR_FILENO);
	p->last_shown = -1;
	p->t_start = cli_now();
}

void cli_progress_cb(void *user, size_t done, size_t total)
{
	struct cli_progress *p = user;
	int permille, i, width = 40, fill;

	if (!p->enabled || total == 0)
		return;
	permille = (int)(1000.0 * (double)done / (double)total);
	if (permille == p->last_shown)
		return;
	p->last_shown = permille;
	fill = permille * width / 1000;
	fputs("\r[", stderr);
	for (i = 0; i < width; i++)
		fputc(i < fill ? '#' : '.', stderr);
	fprintf(stderr, "] %5.1f%%  %zu/%zu", permille / 10.0, done, total);
	fflush(stderr);
}

void cli_progress_end(struct cli_progress *p)
{
	if (p->enabled && p->last_shown >= 0)
		fputc('\n', stderr);
}
