/* motor.c: reading a motor's catalog figures from INI keys with unit suffixes. */
#include <config.h>

#include "motor.h"
#include "inifile.h"
#include "model.h"
#include "text.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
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
_Static_assert(NFIELDS < sizeof ((struct ap_motor *)0)->line / sizeof(int), "a line for each key and the name");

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

void ap_motor_init(struct ap_motor *m, const char *name)
{
	memset(m, 0, sizeof *m);
	ap_text_copy(m->name, sizeof m->name, name ? name : "");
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
	i = match_key(key, &unit);
	if (i == -1)
		return ap_diag_set(diag, AP_EINVAL,
		                   "unknown motor key '%s' (expected name, burn_time_s, total_impulse_lbf_s, avg_thrust_lbf, "
		                   "loaded_lbm, propellant_lbm, case_lbm, nozzle_lbm, other_lbm, burnout_lbm, diameter_in, "
		                   "length_in, or the same with SI units)", key);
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
		if (fields[i].required && !(m->set & (1u << i))) {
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
	if (!(m->total_impulse > 0)) {
		m->total_impulse = m->thrust * m->burn_time;
		m->impulse_derived = 1;
	}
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

static enum ap_status motor_handler(void *user, const char *section, const char *key,
                                    const char *value, int line, struct ap_diag *diag)
{
	if (strcmp(section, "motor") != 0)
		return ap_diag_set(diag, AP_EDATA, "key '%s' outside a [motor] section (found [%s])",
		                   key, section);
	return ap_motor_set_key_at(user, key, value, line, diag) == AP_OK ? AP_OK : AP_EDATA;
}

enum ap_status ap_motor_load(struct ap_motor *m, const char *path, struct ap_diag *diag)
{
	struct ap_diag local;
	enum ap_status st;

	ap_motor_init(m, "");
	st = ap_ini_parse(path, motor_handler, m, diag);
	if (st != AP_OK)
		return st;
	if (ap_motor_finish(m, &local) != AP_OK)
		return ap_diag_set_at(diag, AP_EDATA, path, 0, "%s", local.msg);
	return AP_OK;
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
