/* atmos.c: loading and checking the atmosphere and drag tables (see atmos.h). */
#include <config.h>

#include "atmos.h"
#include "model.h"
#include "text.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Row of the first value of column 'col' that fails 'ok', or 0. */
static size_t first_bad(const struct ap_table *t, size_t col, int positive)
{
	size_t i;

	for (i = 0; i < t->n; i++)
		if (positive ? !(t->y[col][i] > 0) : !(t->y[col][i] >= 0))
			return i + 1;
	return 0;
}

/* Rebuild 'a->t' with the columns density, temperature, ln(density) and, when the file
 * has one, pressure (AP_TABLE_MAXCOL is 4: they fit); ln(density) is 0 where density is 0
 * (such a table cannot use log interpolation, which ap_atmos_set_log_density checks).
 * With a pressure, 'a->lnp' holds ln(pressure) on the same knots. */
static enum ap_status add_log_column(struct ap_atmos *a, struct ap_diag *diag)
{
	struct ap_table old = a->t;
	const double *cols[4];
	double *ln = malloc(old.n * sizeof *ln), *lnp = malloc(old.n * sizeof *lnp);
	enum ap_status st = AP_OK;
	size_t i;

	if (!ln || !lnp) {
		st = ap_diag_set(diag, AP_ENOMEM, "out of memory");
		goto out;
	}
	for (i = 0; i < old.n; i++) {
		ln[i] = old.y[AP_ATMOS_RHO][i] > 0 ? log(old.y[AP_ATMOS_RHO][i]) : 0;
		lnp[i] = a->has_p ? log(old.y[2][i]) : 0;
	}
	cols[0] = old.y[AP_ATMOS_RHO];
	cols[1] = old.y[AP_ATMOS_TEMP];
	cols[2] = ln;
	cols[3] = a->has_p ? old.y[2] : NULL; /* the file's third value column */
	st = ap_table_init(&a->t, old.x, cols, a->has_p ? 4 : 3, old.n, diag);
	if (st == AP_OK && a->has_p) {
		cols[0] = lnp;
		st = ap_table_init(&a->lnp, old.x, cols, 1, old.n, diag);
	}
out:
	free(ln);
	free(lnp);
	ap_table_free(&old);
	return st;
}

/* Is the header 'line' (up to its end) the fields of 'want', comma-separated, each
 * compared without case and with blanks around the commas ignored? */
static int header_is(const char *line, const char *want)
{
	const char *c = line;

	for (;;) {
		while (*c == ' ' || *c == '\t')
			c++;
		while (*want && *want != ',' && *c && *c != ',' && *c != '\n' && *c != '\r' &&
		       tolower((unsigned char)*c) == tolower((unsigned char)*want))
			c++, want++;
		while (*c == ' ' || *c == '\t')
			c++;
		if (*want == ',' && *c == ',') {
			c++, want++;
			continue;
		}
		return *want == '\0' && (*c == '\0' || *c == '\n' || *c == '\r');
	}
}

/* Check the header of the CSV table 'path' (its first line that is neither blank nor a
 * comment) against the 'nwant' headers 'want' (the units are the file's contract: a
 * pressure in kPa must not be read as Pa); '*which' receives the index of the one it is.
 * A file that cannot be read passes: the table loader then says why. */
static enum ap_status table_header(const char *path, const char *const *want, size_t nwant, size_t *which,
                                   struct ap_diag *diag)
{
	char *data, *line, *nl, *end;
	enum ap_status st = AP_OK;
	size_t len, k;
	int lineno = 1;

	*which = 0;
	if (ap_text_read_file(path, AP_TEXT_MAX_FILE, &data, &len, NULL) != AP_OK)
		return AP_OK;
	if (ap_text_check(path, data, len, NULL) != AP_OK) { /* not text: the loader names the byte */
		free(data);
		return AP_OK;
	}
	for (line = data; *line; line = nl + 1, lineno++) {
		const char *c = line;

		nl = strchr(line, '\n');
		while (*c == ' ' || *c == '\t')
			c++;
		if (*c != '#' && *c != '\n' && *c != '\r' && *c != '\0') {
			for (k = 0; k < nwant && !header_is(c, want[k]); k++)
				;
			if (k < nwant) {
				*which = k;
			} else {
				end = (char *)c + strcspn(c, "\r\n");
				*end = '\0';
				st = ap_diag_set_at(diag, AP_EDATA, path, lineno, "the header is '%.100s'; expected '%s'%s%s%s",
				                    c, want[0], nwant > 1 ? " or '" : "", nwant > 1 ? want[1] : "",
				                    nwant > 1 ? "'" : "");
			}
			break;
		}
		if (!nl)
			break;
	}
	free(data);
	return st;
}

enum ap_status ap_atmos_load(struct ap_atmos *a, const char *path, struct ap_diag *diag)
{
	static const double scale[] = { 1000.0, 1.0, 1.0, 1.0 }; /* km -> m */
	static const char *const want[] = { "altitude (km),density (kg/m^3),temperature (K)",
		                            "altitude (km),density (kg/m^3),temperature (K),pressure (Pa)" };
	enum ap_status st;
	size_t bad, which;

	memset(a, 0, sizeof *a);
	a->kind = AP_ATMOS_TABLE;
	snprintf(a->path, sizeof a->path, "%s", path);
	if ((st = table_header(path, want, 2, &which, diag)) != AP_OK)
		return st;
	a->has_p = which == 1;
	st = ap_table_load_csv(&a->t, path, a->has_p ? 3 : 2, scale, diag);
	if (st != AP_OK)
		return st;
	if ((bad = first_bad(&a->t, AP_ATMOS_RHO, 0)) != 0) {
		st = ap_diag_set(diag, AP_EDATA, "%s: data row %zu: density %g is negative", path, bad,
		                 a->t.y[AP_ATMOS_RHO][bad - 1]);
	} else if ((bad = first_bad(&a->t, AP_ATMOS_TEMP, 1)) != 0) {
		st = ap_diag_set(diag, AP_EDATA, "%s: data row %zu: temperature %g K is not positive", path, bad,
		                 a->t.y[AP_ATMOS_TEMP][bad - 1]);
	} else if (a->has_p && (bad = first_bad(&a->t, 2, 1)) != 0) {
		st = ap_diag_set(diag, AP_EDATA, "%s: data row %zu: pressure %g Pa is not positive", path, bad,
		                 a->t.y[2][bad - 1]);
	}
	if (st == AP_OK)
		st = add_log_column(a, diag);
	if (st != AP_OK)
		ap_atmos_free(a);
	return st;
}

enum ap_status ap_atmos_set_log_density(struct ap_atmos *a, int log_density, struct ap_diag *diag)
{
	size_t bad;

	if (a->kind != AP_ATMOS_TABLE)
		return AP_OK;
	if (log_density && (bad = first_bad(&a->t, AP_ATMOS_RHO, 1)) != 0)
		return ap_diag_set(diag, AP_EINVAL, "%s: data row %zu: density %g is not positive, so log(density) "
		                   "cannot be interpolated", a->path, bad, a->t.y[AP_ATMOS_RHO][bad - 1]);
	a->log_density = log_density;
	return AP_OK;
}

void ap_atmos_free(struct ap_atmos *a)
{
	if (!a)
		return;
	ap_table_free(&a->t);
	ap_table_free(&a->lnp);
	ap_table_free(&a->upper);
	ap_table_free(&a->fine);
	ap_table_free(&a->mw);
	free(a->ustate);
	free(a->knot);
	free(a->kx);
	a->ustate = NULL;
	a->knot = NULL;
	a->kx = NULL;
}

enum ap_status ap_aero_load(struct ap_aero *a, const char *path, struct ap_diag *diag)
{

	static const char *const want[] = { "mach (1),cd (1)" };
	enum ap_status st;
	size_t bad, which;

	memset(a, 0, sizeof *a);
	snprintf(a->path, sizeof a->path, "%s", path);
	if ((st = table_header(path, want, 1, &which, diag)) != AP_OK)
		return st;
	st = ap_table_load_csv(&a->cd, path, 1, NULL, diag);
	if (st != AP_OK)
		return st;
	if (a->cd.x[0] != 0)
		st = ap_diag_set(diag, AP_EDATA, "%s: the first Mach number is %g; the table must start at Mach 0",
		                 path, a->cd.x[0]);
	else if ((bad = first_bad(&a->cd, 0, 0)) != 0)
		st = ap_diag_set(diag, AP_EDATA, "%s: data row %zu: Cd %g is negative", path, bad, a->cd.y[0][bad - 1]);
	if (st != AP_OK)
		ap_aero_free(a);
	return st;
}

enum ap_status ap_aero_constant(struct ap_aero *a, double cd, struct ap_diag *diag)
{
	static const double mach[2] = { 0.0, 1e6 };
	const double col[2] = { cd, cd };
	const double *cols[1] = { col };

	memset(a, 0, sizeof *a);
	if (!isfinite(cd) || !(cd >= 0))
		return ap_diag_set(diag, AP_EINVAL, "drag coefficient %g must be a finite number >= 0", cd);
	snprintf(a->path, sizeof a->path, "constant Cd %g", cd);
	return ap_table_init(&a->cd, mach, cols, 1, 2, diag);
}

void ap_aero_free(struct ap_aero *a)
{
	if (a)
		ap_table_free(&a->cd);
}

void ap_atmos_eval_p(const struct ap_atmos *a, double h, size_t *hint, double *rho, double *temp, double *p)
{
	double dx;

	if (a->kind == AP_ATMOS_US1976) {
		ap_us1976_eval(a, h, hint, rho, temp, p);
		return;
	}
	/* located once; the row's numbers are ap_atmos_eval_p_at's (its dx is the locate's) */
	ap_atmos_eval_p_at(a, h, ap_table_locate(&a->t, h, hint, &dx), rho, temp, p);
}

void ap_atmos_eval_p_at(const struct ap_atmos *a, double h, size_t i, double *rho, double *temp, double *p)
{
	double dx;

	if (a->kind == AP_ATMOS_US1976) {
		const struct ap_us1976_knot *k = &a->knot[i < a->nknot ? i : a->nknot - 1];

		dx = h > k->x && i + 1 < a->nknot ? h - k->x : 0.0;
		ap_us1976_at_knot(k, dx, rho, temp, p);
		return;
	}
	if (i >= a->t.n)
		i = a->t.n - 1;
	dx = h > a->t.x[i] && i + 1 < a->t.n ? h - a->t.x[i] : 0.0;
	*temp = ap_table_at(&a->t, AP_ATMOS_TEMP, i, dx);
	*rho = a->log_density ? exp(ap_table_at(&a->t, AP_ATMOS_LNRHO, i, dx)) : ap_table_at(&a->t, AP_ATMOS_RHO, i, dx);
	if (!a->has_p)
		*p = *rho * AP_R_AIR * *temp;
	else
		*p = a->log_density ? exp(ap_table_at(&a->lnp, 0, i, dx)) : ap_table_at(&a->t, AP_ATMOS_P, i, dx);
}

void ap_atmos_point(const struct ap_atmos *a, double h, size_t *hint, struct ap_atmos_point *pt)
{
	int s;

	if (a->kind == AP_ATMOS_US1976) {
		ap_us1976_solve(a, h, pt);
	} else {
		for (s = 0; s < AP_US1976_NSPECIES; s++)
			pt->n[s] = NAN;
		pt->z = h;
		ap_atmos_eval_p(a, h, hint, &pt->rho, &pt->temp, &pt->p);
	}
	pt->z = h;
	pt->sound = sqrt(AP_GAMMA * AP_R_AIR * pt->temp);
}
