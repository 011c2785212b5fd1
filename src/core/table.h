/* table.h: a tabulated function of one variable with several value columns sharing one
 * increasing x column, evaluated by linear interpolation and clamped at both ends.
 * Look-ups "hunt" from the caller's last index, so a trajectory that moves smoothly
 * through the table costs O(1) per look-up instead of a scan from zero. */
#ifndef AP_TABLE_H
#define AP_TABLE_H

#include <stddef.h>

#include "status.h"

#define AP_TABLE_MAXCOL 4

struct ap_table {
	size_t n;                        /* number of rows (knots), >= 1 */
	size_t ncol;                     /* number of value columns, 1..AP_TABLE_MAXCOL */
	double *x;                       /* n increasing knots */
	double *y[AP_TABLE_MAXCOL];      /* value columns, n each */
	double *slope[AP_TABLE_MAXCOL];  /* dy/dx on [x_i, x_i+1]; 0 in the last row */
};

/* Build a table from 'n' rows: 'x' and 'ncol' columns in 'y' are copied. The x column
 * must be strictly increasing; otherwise AP_EINVAL names the first offending row
 * (1-based, as 'row N') in 'diag'. On error 't' is left empty (safe to free). */
enum ap_status ap_table_init(struct ap_table *t, const double *x,
                             const double *const *y, size_t ncol, size_t n,
                             struct ap_diag *diag);

/* Release what ap_table_init allocated; a zeroed or already freed table is fine. */
void ap_table_free(struct ap_table *t);

/* Locate 'x': returns the row index i with x_i <= x < x_i+1 (clamped to [0, n-1]) and
 * stores in '*dx' the distance x - x_i (0 when x is below the first knot or at/after
 * the last). '*hint' is the caller's last index; it is read and updated. */
static inline size_t ap_table_locate(const struct ap_table *t, double x, size_t *hint,
                                     double *dx)
{
	size_t i = *hint;
	const double *xs = t->x;

	if (i >= t->n)
		i = 0;
	if (x < xs[i]) {
		while (i > 0 && x < xs[i])
			i--;
	} else {
		while (i + 1 < t->n && x >= xs[i + 1])
			i++;
	}
	*hint = i;
	*dx = (x > xs[i] && i + 1 < t->n) ? x - xs[i] : 0.0;
	return i;
}

/* Value of column 'col' at the position found by ap_table_locate. */
static inline double ap_table_at(const struct ap_table *t, size_t col, size_t i, double dx)
{
	return t->y[col][i] + t->slope[col][i] * dx;
}

/* Convenience: locate and evaluate column 'col' at 'x' ('hint' may be NULL). */
double ap_table_eval(const struct ap_table *t, size_t col, double x, size_t *hint);

/* Load a numeric CSV table from 'path': lines starting with '#' are comments, the first
 * other line is the header naming 'ncol' + 1 columns, each further line holds that many
 * numbers. 'scale' (ncol + 1 factors, or NULL for 1) multiplies each column, so a file in
 * km can be kept in m. The file must be a regular file of at most AP_TEXT_MAX_FILE bytes
 * of UTF-8 text (see text.h). Errors (AP_EDATA) read "path:line: what was expected". */
enum ap_status ap_table_load_csv(struct ap_table *t, const char *path, size_t ncol,
                                 const double *scale, struct ap_diag *diag);

#endif
