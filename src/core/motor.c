/* motor.c: reading a motor's catalog figures from INI keys with unit suffixes. */
#include <config.h>

#include "motor.h"
#include "inifile.h"
#include "model.h"
#include "text.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

enum quantity { Q_TIME, Q_IMPULSE, Q_FORCE, Q_MASS, Q_LENGTH };

struct unit {
	enum quantity q;
	const char *suffix;
	double to_si;
};

static const struct unit units[] = {
	{ Q_TIME, "s", 1.0 },
	{ Q_IMPULSE, "lbf_s", AP_LBF_N }, { Q_IMPULSE, "n_s", 1.0 },
	{ Q_FORCE, "lbf", AP_LBF_N }, { Q_FORCE, "n", 1.0 }, { Q_FORCE, "kn", 1000.0 },
	{ Q_MASS, "lbm", AP_LBM_KG }, { Q_MASS, "kg", 1.0 },
	{ Q_LENGTH, "in", AP_IN_M }, { Q_LENGTH, "m", 1.0 },
};

struct field {
	const char *base;
	enum quantity q;
	size_t offset;
	int required;
};

#define F(base, q, member, req) { base, q, offsetof(struct ap_motor, member), req }
static const struct field fields[] = {
	F("burn_time", Q_TIME, burn_time, 1),
	F("total_impulse", Q_IMPULSE, total_impulse, 0),
	F("avg_thrust", Q_FORCE, thrust, 1),
	F("loaded", Q_MASS, m_loaded, 1),
	F("propellant", Q_MASS, m_prop, 1),
	F("case", Q_MASS, m_case, 0),
	F("nozzle", Q_MASS, m_nozzle, 0),
	F("other", Q_MASS, m_other, 0),
	F("burnout", Q_MASS, m_burnout, 1),
	F("diameter", Q_LENGTH, diameter, 1),
	F("length", Q_LENGTH, length, 0),
};
#undef F
#define NFIELDS (sizeof fields / sizeof fields[0])
#define NUNITS (sizeof units / sizeof units[0])
#define NAME_BIT (1u << NFIELDS)
#define EXIT_BIT (1u << (NFIELDS + 1))  /* exit_area_m2 or nozzle_exit_diameter_m */
#define CURVE_BIT (1u << (NFIELDS + 2)) /* thrust_curve (given to the file loaders) */
#define BURN_TIME_BIT (1u << 0)
#define IMPULSE_BIT (1u << 1)
#define THRUST_BIT (1u << 2)
_Static_assert(NFIELDS + 2 < sizeof ((struct ap_motor *)0)->line / sizeof(int),
               "a line for each key, the name, the exit area and the curve");

/* The keys field 'f' may be written as: "avg_thrust_lbf, avg_thrust_n or avg_thrust_kn". */
static void valid_keys(char *buf, size_t size, const struct field *f)
{
	size_t u, k = 0, n = 0, len = 0;

	for (u = 0; u < NUNITS; u++)
		n += units[u].q == f->q;
	buf[0] = '\0';
	for (u = 0; u < NUNITS && len < size; u++) {
		if (units[u].q != f->q)
			continue;
		len += (size_t)snprintf(buf + len, size - len, "%s%s_%s", k == 0 ? "" : k + 1 == n ? " or " : ", ",
		                        f->base, units[u].suffix);
		k++;
	}
}

static const char *first_at(char *buf, size_t size, int line);

void ap_motor_init(struct ap_motor *m, const char *name)
{
	memset(m, 0, sizeof *m);
	ap_text_copy(m->name, sizeof m->name, name ? name : "");
}

void ap_motor_free(struct ap_motor *m)
{
	if (!m)
		return;
	free(m->path);
	m->path = NULL;
	if (!m->curve)
		return;
	ap_curve_free(m->curve);
	free(m->curve);
	m->curve = NULL;
}

/* The nozzle's exit area from 'key' (exit_area_m2, or nozzle_exit_diameter_m as a
 * circle's diameter), given at 'line'. */
static enum ap_status set_exit_key(struct ap_motor *m, const char *key, const char *value, int line,
                                   struct ap_diag *diag)
{
	char at[32];
	double x;

	if (m->set & EXIT_BIT)
		return ap_diag_set(diag, AP_EINVAL, "the nozzle exit is given twice, as '%s'%s: give exit_area_m2 or "
		                   "nozzle_exit_diameter_m, not both", key, first_at(at, sizeof at, m->line[NFIELDS + 1]));
	if (ap_parse_double(value, &x) != 0 || !isfinite(x) || !(x > 0))
		return ap_diag_set(diag, AP_EINVAL, "key '%s': '%s' is not a positive number", key, value);
	m->exit_area = strcasecmp(key, "exit_area_m2") == 0 ? x : M_PI * x * x / 4;
	m->set |= EXIT_BIT;
	m->line[NFIELDS + 1] = line;
	return AP_OK;
}

/* Find the field and unit of 'key' ("base_suffix", the suffix in any case: avg_thrust_kN);
 * returns the field index, -1 for no field, or -2 - index for a field's unknown unit. */
static int match_key(const char *key, const struct unit **unit)
{
	size_t i, u;

	for (i = 0; i < NFIELDS; i++) {
		size_t len = strlen(fields[i].base);

		if (strncmp(key, fields[i].base, len) != 0 || key[len] != '_')
			continue;
		for (u = 0; u < NUNITS; u++)
			if (units[u].q == fields[i].q && strcasecmp(key + len + 1, units[u].suffix) == 0) {
				*unit = &units[u];
				return (int)i;
			}
		return -2 - (int)i; /* known quantity, unknown unit */
	}
	return -1;
}

enum ap_status ap_motor_set_key(struct ap_motor *m, const char *key, const char *value,
                                struct ap_diag *diag)
{
	return ap_motor_set_key_at(m, key, value, 0, diag);
}

/* " (first at line 7)" for a quantity first given at 'line', "" when lines are unknown. */
static const char *first_at(char *buf, size_t size, int line)
{
	if (line > 0)
		snprintf(buf, size, " (first at line %d)", line);
	else
		buf[0] = '\0';
	return buf;
}

enum ap_status ap_motor_set_key_at(struct ap_motor *m, const char *key, const char *value, int line,
                                   struct ap_diag *diag)
{
	const struct unit *unit = NULL;
	char at[32];
	double x;
	int i;

	if (strcmp(key, "name") == 0) {
		if (m->set & NAME_BIT)
			return ap_diag_set(diag, AP_EINVAL, "key 'name' given twice%s",
			                   first_at(at, sizeof at, m->line[NFIELDS]));
		ap_text_copy(m->name, sizeof m->name, value); /* a display name: cut at a character */
		m->set |= NAME_BIT;
		m->line[NFIELDS] = line;
		return AP_OK;
	}
	if (strcasecmp(key, "exit_area_m2") == 0 || strcasecmp(key, "nozzle_exit_diameter_m") == 0)
		return set_exit_key(m, key, value, line, diag);
	if (strncasecmp(key, "exit_area_", 10) == 0 || strncasecmp(key, "nozzle_exit_diameter_", 21) == 0)
		return ap_diag_set(diag, AP_EINVAL, "key '%s': the nozzle exit is given in SI units only, as exit_area_m2 "
		                   "(m^2) or nozzle_exit_diameter_m (m)", key);
	if (strcmp(key, "thrust_curve") == 0)
		return ap_diag_set(diag, AP_EINVAL, "key 'thrust_curve' names a file: only a motor or vehicle file can "
		                   "give it");
	i = match_key(key, &unit);
	if (i == -1)
		return ap_diag_set(diag, AP_EINVAL,
		                   "unknown motor key '%s' (expected name, burn_time_s, total_impulse_lbf_s, avg_thrust_lbf, "
		                   "loaded_lbm, propellant_lbm, case_lbm, nozzle_lbm, other_lbm, burnout_lbm, diameter_in, "
		                   "length_in, or the same with SI units; thrust_curve, exit_area_m2 or "
		                   "nozzle_exit_diameter_m)", key);
	if (i <= -2) {
		char keys[160];

		valid_keys(keys, sizeof keys, &fields[-2 - i]);
		return ap_diag_set(diag, AP_EINVAL, "key '%s': unknown unit '%s' (expected %s; units in any case)", key,
		                   key + strlen(fields[-2 - i].base) + 1, keys);
	}
	if (m->set & (1u << i))
		return ap_diag_set(diag, AP_EINVAL, "motor quantity '%s' given twice, as '%s'%s", fields[i].base, key,
		                   first_at(at, sizeof at, m->line[i]));
	if (ap_parse_double(value, &x) != 0 || x < 0 || (fields[i].required && x == 0))
		return ap_diag_set(diag, AP_EINVAL, "key '%s': '%s' is not a %s number", key, value,
		                   fields[i].required ? "positive" : "non-negative");
	*(double *)((char *)m + fields[i].offset) = x * unit->to_si;
	m->set |= 1u << i;
	m->line[i] = line;
	return AP_OK;
}

enum ap_status ap_motor_check(const struct ap_motor *m, struct ap_diag *diag)
{
	size_t i;

	char keys[160];

	for (i = 0; i < NFIELDS; i++)
		if (fields[i].required && !(m->set & (1u << i)) &&
		    !(m->curve && ((1u << i) == BURN_TIME_BIT || (1u << i) == THRUST_BIT))) {
			valid_keys(keys, sizeof keys, &fields[i]);
			return ap_diag_set(diag, AP_EINVAL, "motor '%s': missing key %s", m->name, keys);
		}
	if (!(m->m_prop < m->m_loaded))
		return ap_diag_set(diag, AP_EINVAL, "motor '%s': propellant mass %g kg is not below the loaded mass %g kg",
		                   m->name, m->m_prop, m->m_loaded);
	if (!(m->m_burnout < m->m_loaded))
		return ap_diag_set(diag, AP_EINVAL, "motor '%s': burnout mass %g kg is not below the loaded mass %g kg",
		                   m->name, m->m_burnout, m->m_loaded);
	if (m->m_prop + m->m_burnout > m->m_loaded * (1 + AP_MOTOR_MASS_ROUNDING))
		return ap_diag_set(diag, AP_EINVAL, "motor '%s': propellant %g kg plus burnout mass %g kg is %g kg, more "
		                   "than the loaded mass %g kg (%g %% allowed for the catalog's rounding)", m->name,
		                   m->m_prop, m->m_burnout, m->m_prop + m->m_burnout, m->m_loaded,
		                   100 * AP_MOTOR_MASS_ROUNDING);
	return AP_OK;
}

enum ap_status ap_motor_finish(struct ap_motor *m, struct ap_diag *diag)
{
	enum ap_status st = ap_motor_check(m, diag);

	if (st != AP_OK)
		return st;
	if (m->curve && !(m->set & BURN_TIME_BIT))
		m->burn_time = m->curve->burn_time;
	if (m->curve && !(m->set & THRUST_BIT))
		m->thrust = ap_curve_average(m->curve);
	if (!(m->total_impulse > 0)) {
		m->total_impulse = m->curve ? m->curve->total_impulse : m->thrust * m->burn_time;
		m->impulse_derived = 1;
	}
	return AP_OK;
}

enum ap_status ap_motor_curve_path(char *out, size_t size, const char *file_path, const char *motor_dir,
                                   const char *spec, struct ap_diag *diag)
{
	const char *slash = strrchr(file_path, '/'), *p;
	int n;

	if (!spec[0])
		return ap_diag_set(diag, AP_EDATA, "thrust_curve: no file named");
	if (spec[0] == '/')
		return ap_diag_set(diag, AP_EDATA, "thrust_curve: '%s' is an absolute path (expected a file's name in the "
		                   "motors folder or a path relative to this file's folder)", spec);
	if (!strchr(spec, '/') && spec[0] == '.')
		return ap_diag_set(diag, AP_EDATA, "thrust_curve: '%s' is not a file's name (a name may not start with '.')",
		                   spec);
	for (p = spec; *p; p = strchr(p, '/') ? strchr(p, '/') + 1 : p + strlen(p))
		if (strncmp(p, "..", 2) == 0 && (p[2] == '/' || p[2] == '\0' || p[2] == ':'))
			return ap_diag_set(diag, AP_EDATA, "thrust_curve: '%s' leaves this file's folder ('..' is not allowed)",
			                   spec);
	if (!strchr(spec, '/'))
		n = snprintf(out, size, "%s/%s", motor_dir, spec);
	else if (slash)
		n = snprintf(out, size, "%.*s/%s", (int)(slash - file_path), file_path, spec);
	else
		n = snprintf(out, size, "%s", spec);
	if (n < 0 || (size_t)n >= size)
		return ap_diag_set(diag, AP_EDATA, "thrust_curve: the path of '%s' is too long", spec);
	return AP_OK;
}

/* How far 'stated' is from 'curve', in % of the curve's (as the .rse reader measures). */
static double apart(double stated, double curve)
{
	return 100 * fabs(stated - curve) / curve;
}

/* The cross-checks of what the motor states against its curve, each to 1 % of the curve's
 * figure: the total impulse; the burn time against the curve's (its last point) or its
 * 5 %-of-peak burn time, whichever is nearer (catalogs quote either); the average thrust
 * against the impulse over either. Then an exit area from the curve's exit diameter when
 * the motor gives none. 'where' is "path:line" of the thrust_curve key; the stated
 * values' lines are in the motor's own file. */
static enum ap_status curve_agrees(struct ap_motor *m, const struct ap_curve *c, const char *where,
                                   struct ap_diag *diag)
{
	const double tb = c->burn_time, tb5 = ap_curve_burn_time_5pct(c);
	const double t_near = fabs(m->burn_time - tb) <= fabs(m->burn_time - tb5) ? tb : tb5;
	const double f_near = fabs(m->thrust - c->total_impulse / tb) <= fabs(m->thrust - c->total_impulse / tb5)
	                      ? c->total_impulse / tb : c->total_impulse / tb5;

	if ((m->set & IMPULSE_BIT) && !(apart(m->total_impulse, c->total_impulse) <= 1.0))
		return ap_diag_set(diag, AP_EDATA, "%s: motor '%s': the thrust curve %s delivers %.6g N s, but the motor "
		                   "states a total impulse of %.6g N s (its file's line %d): %.2f %% apart, more than the 1 %% "
		                   "allowed", where, m->name, c->path, c->total_impulse, m->total_impulse, m->line[1],
		                   apart(m->total_impulse, c->total_impulse));
	if ((m->set & BURN_TIME_BIT) && !(apart(m->burn_time, t_near) <= 1.0))
		return ap_diag_set(diag, AP_EDATA, "%s: motor '%s': the thrust curve %s burns %.6g s (%.6g s at 5 %% of its "
		                   "peak), but the motor states a burn time of %.6g s (its file's line %d): more than 1 %% "
		                   "apart; remove burn_time or make it agree", where, m->name, c->path, tb, tb5, m->burn_time,
		                   m->line[0]);
	if ((m->set & THRUST_BIT) && !(apart(m->thrust, f_near) <= 1.0))
		return ap_diag_set(diag, AP_EDATA, "%s: motor '%s': the thrust curve %s averages %.6g N over its burn (%.6g N "
		                   "over the 5 %%-of-peak burn time), but the motor states an average thrust of %.6g N (its "
		                   "file's line %d): more than 1 %% apart; remove avg_thrust or make it agree", where, m->name,
		                   c->path, c->total_impulse / tb, c->total_impulse / tb5, m->thrust, m->line[2]);
	if (!(m->set & EXIT_BIT) && c->exit_diameter > 0)
		m->exit_area = M_PI * c->exit_diameter * c->exit_diameter / 4;
	return AP_OK;
}

enum ap_status ap_motor_attach_curve(struct ap_motor *m, const char *file_path, int line, const char *motor_dir,
                                     const char *spec, struct ap_diag *diag)
{
	char path[4200], where[4300];
	struct ap_curve *c;
	struct ap_diag local;
	enum ap_status st;

	snprintf(where, sizeof where, "%s:%d", file_path, line);
	if (ap_motor_curve_path(path, sizeof path, file_path, motor_dir, spec, &local) != AP_OK)
		return ap_diag_set(diag, AP_EDATA, "%s: %s", where, local.msg);
	c = calloc(1, sizeof *c);
	if (!c)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	ap_curve_init(c);
	st = ap_curve_load(c, path, NULL, NULL, &local);
	if (st != AP_OK) {
		free(c);
		return ap_diag_set(diag, st == AP_ENOMEM ? AP_ENOMEM : AP_EDATA, "%s: thrust_curve: %s", where, local.msg);
	}
	st = curve_agrees(m, c, where, diag);
	if (st != AP_OK) {
		ap_curve_free(c);
		free(c);
		return st;
	}
	ap_motor_free(m);
	m->curve = c;
	m->set |= CURVE_BIT;
	m->line[NFIELDS + 2] = line;
	return AP_OK;
}

enum ap_status ap_motor_own_curve(struct ap_motor *m, struct ap_diag *diag)
{
	struct ap_curve *c;

	if (!m->curve)
		return AP_OK;
	c = calloc(1, sizeof *c);
	if (!c || ap_curve_copy(c, m->curve, diag) != AP_OK) {
		free(c);
		m->curve = NULL;
		return ap_diag_set(diag, AP_ENOMEM, "out of memory copying a thrust curve");
	}
	m->curve = c;
	return AP_OK;
}

double ap_motor_mr_max(const struct ap_motor *m)
{
	return m->m_loaded / m->m_burnout;
}

double ap_motor_isp(const struct ap_motor *m)
{
	double impulse = m->total_impulse > 0 ? m->total_impulse : m->thrust * m->burn_time;

	return impulse / (m->m_prop * AP_MOTOR_ISP_G0);
}

/* A motor file being read: the motor, and its thrust_curve value until the keys are in. */
struct motor_ctx {
	struct ap_motor *m;
	char curve[4096];
	int curve_line;
};

static enum ap_status motor_handler(void *user, const char *section, const char *key,
                                    const char *value, int line, struct ap_diag *diag)
{
	struct motor_ctx *c = user;

	if (strcmp(section, "motor") != 0)
		return ap_diag_set(diag, AP_EDATA, "key '%s' outside a [motor] section (found [%s])",
		                   key, section);
	if (strcmp(key, "thrust_curve") == 0) {
		if (c->curve_line)
			return ap_diag_set(diag, AP_EDATA, "key 'thrust_curve' given twice (first at line %d)", c->curve_line);
		if (strlen(value) >= sizeof c->curve)
			return ap_diag_set(diag, AP_EDATA, "thrust_curve: '%.64s...' is longer than %zu bytes", value,
			                   sizeof c->curve - 1);
		ap_text_copy(c->curve, sizeof c->curve, value);
		c->curve_line = line;
		return AP_OK;
	}
	return ap_motor_set_key_at(c->m, key, value, line, diag) == AP_OK ? AP_OK : AP_EDATA;
}

enum ap_status ap_motor_load(struct ap_motor *m, const char *path, struct ap_diag *diag)
{
	struct motor_ctx *c;
	struct ap_diag local;
	enum ap_status st;
	const char *slash = strrchr(path, '/');
	char dir[4096];

	ap_motor_init(m, "");
	c = calloc(1, sizeof *c);
	if (!c)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	c->m = m;
	st = ap_ini_parse(path, motor_handler, c, diag);
	if (st == AP_OK && c->curve_line) {
		/* a motor file's bare curve name is in its own folder */
		snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - path) : 1, slash ? path : ".");
		st = ap_motor_attach_curve(m, path, c->curve_line, dir, c->curve, diag);
	}
	if (st == AP_OK && ap_motor_finish(m, &local) != AP_OK)
		st = ap_diag_set_at(diag, AP_EDATA, path, 0, "%s", local.msg);
	if (st == AP_OK && !(m->path = strdup(path)))
		st = ap_diag_set(diag, AP_ENOMEM, "out of memory");
	if (st != AP_OK)
		ap_motor_free(m);
	free(c);
	return st;
}

static int compare_names(const void *a, const void *b)
{
	return strcmp(a, b);
}

size_t ap_motor_catalog_names(const char *dir, char (*names)[64], size_t max)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	size_t n = 0, len;

	if (!d)
		return 0;
	while ((e = readdir(d)) != NULL && n < max) {
		len = strlen(e->d_name);
		/* a name that is not UTF-8 could not be printed in JSON or HTML: not a motor */
		if (e->d_name[0] == '.' || len <= 4 || len - 4 >= 64 || strcmp(e->d_name + len - 4, ".ini") != 0 ||
		    ap_text_utf8_prefix(e->d_name, len) != len)
			continue;
		snprintf(names[n], 64, "%.*s", (int)(len - 4), e->d_name);
		n++;
	}
	closedir(d);
	qsort(names, n, sizeof names[0], compare_names);
	return n;
}

/* Weighted edit distance from 'typed' to 'want', ignoring case, in the manner of git's
 * "did you mean": a missing letter costs 1 (a name cut short: orion-50 for orion-50-xl),
 * a wrong letter 2, an extra letter 3. */
static unsigned edit_distance(const char *typed, const char *want)
{
	size_t n = strlen(typed), m = strlen(want), i, j;
	unsigned row[65], prev, cur;

	if (n > 64 || m > 64)
		return ~0u;
	for (j = 0; j <= m; j++)
		row[j] = (unsigned)j;
	for (i = 1; i <= n; i++) {
		prev = row[0];
		row[0] = (unsigned)(3 * i);
		for (j = 1; j <= m; j++) {
			int same = tolower((unsigned char)typed[i - 1]) == tolower((unsigned char)want[j - 1]);

			cur = prev + (same ? 0 : 2);             /* keep or replace a letter */
			if (row[j] + 3 < cur)
				cur = row[j] + 3;                    /* drop a letter of 'typed' */
			if (row[j - 1] + 1 < cur)
				cur = row[j - 1] + 1;                /* add a letter of 'want' */
			prev = row[j];
			row[j] = cur;
		}
	}
	return row[m];
}

const char *ap_motor_nearest(const char *name, const char (*names)[64], size_t n)
{
	unsigned best = ~0u, d;
	size_t i, k = 0;

	for (i = 0; i < n; i++)
		if ((d = edit_distance(name, names[i])) < best) {
			best = d;
			k = i;
		}
	/* near: fewer edits than half the name's letters (a wrong letter counts two) */
	return n && best <= strlen(name) ? names[k] : NULL;
}

enum ap_status ap_motor_catalog_load(struct ap_motor *m, const char *dir, const char *name,
                                     const char (*extra)[64], size_t nextra, struct ap_diag *diag)
{
	char path[4200], list[AP_DIAG_MAX], (*names)[64];
	const char *near;
	size_t n, i, len = 0;
	enum ap_status st;

	if (strchr(name, '/') || name[0] == '.' || !name[0])
		return ap_diag_set(diag, AP_EDATA, "motor '%s': a motor name may not be empty, contain '/' or start with '.'",
		                   name);
	snprintf(path, sizeof path, "%s/%s.ini", dir, name);
	if (access(path, F_OK) == 0 || errno != ENOENT)
		return ap_motor_load(m, path, diag);
	names = calloc(64 + nextra, sizeof names[0]);
	if (!names)
		return ap_diag_set(diag, AP_ENOMEM, "out of memory");
	for (i = 0; i < nextra; i++)
		snprintf(names[i], sizeof names[i], "%s", extra[i]);
	n = nextra + ap_motor_catalog_names(dir, names + nextra, 64);
	list[0] = '\0';
	for (i = 0; i < n && len < sizeof list; i++)
		len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", names[i]);
	near = ap_motor_nearest(name, (const char (*)[64])names, n);
	if (n == 0)
		st = ap_diag_set(diag, AP_EDATA, "no motor '%s': %s does not exist, and %s holds no motors", name, path, dir);
	else
		st = ap_diag_set(diag, AP_EDATA, "no motor '%s': %s does not exist%s%s%s (known motors: %s)", name, path,
		                 near ? "; did you mean '" : "", near ? near : "", near ? "'?" : "", list);
	free(names);
	return st;
}
