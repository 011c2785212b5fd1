/* table.c: building, evaluating and loading tabulated functions (see table.h). */
#include <config.h>

#include "table.h"
#include "text.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ap_table_free(struct ap_table *t)
{
	size_t c;

	if (!t)
		return;
	free(t->x);
	for (c = 0; c < AP_TABLE_MAXCOL; c++) {
		free(t->y[c]);
		free(t->slope[c]);
	}
	memset(t, 0, sizeof *t);
}

enum ap_status ap_table_init(struct ap_table *t, const double *x,
                             const double *const *y, size_t ncol, size_t n,
                             struct ap_diag *diag)
{
	size_t i, c;

	memset(t, 0, sizeof *t);
	if (n < 1 || ncol < 1 || ncol > AP_TABLE_MAXCOL)
		return ap_diag_set(diag, AP_EINVAL, "a table needs at least one row and 1 to %d value columns",
		                   AP_TABLE_MAXCOL);
	for (i = 1; i < n; i++)
		if (!(x[i] > x[i - 1]))
			return ap_diag_set(diag, AP_EINVAL,
			                   "row %zu: x = %g is not greater than the previous row's %g",
			                   i + 1, x[i], x[i - 1]);
	t->x = malloc(n * sizeof *t->x);
	if (!t->x)
		goto nomem;
	memcpy(t->x, x, n * sizeof *x);
	for (c = 0; c < ncol; c++) {
		t->y[c] = malloc(n * sizeof(double));
		t->slope[c] = malloc(n * sizeof(double));
		if (!t->y[c] || !t->slope[c])
			goto nomem;
		memcpy(t->y[c], y[c], n * sizeof(double));
		for (i = 0; i + 1 < n; i++)
			t->slope[c][i] = (y[c][i + 1] - y[c][i]) / (x[i + 1] - x[i]);
		t->slope[c][n - 1] = 0.0;
	}
	t->n = n;
	t->ncol = ncol;
	return AP_OK;
nomem:
	ap_table_free(t);
	return ap_diag_set(diag, AP_ENOMEM, "out of memory building a table");
}

double ap_table_eval(const struct ap_table *t, size_t col, double x, size_t *hint)
{
	size_t local = 0, i;
	double dx;

	i = ap_table_locate(t, x, hint ? hint : &local, &dx);
	return ap_table_at(t, col, i, dx);
}

/* Split 'line' at commas into at most 'max' trimmed fields; returns the count. */
static size_t split_fields(char *line, char **field, size_t max)
{
	size_t n = 0;
	char *p = line;

	for (;;) {
		char *comma = strchr(p, ',');
		char *end;

		if (comma)
			*comma = '\0';
		while (*p == ' ' || *p == '\t')
			p++;
		end = p + strlen(p);
		while (end > p && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r' || end[-1] == '\n'))
			*--end = '\0';
		if (n < max)
			field[n] = p;
		n++;
		if (!comma)
			return n;
		p = comma + 1;
	}
}

struct csv_rows {
	size_t n, cap, ncol;
	double *v; /* row-major, (ncol + 1) per row */
};

static int rows_push(struct csv_rows *r, const double *row)
{
	size_t w = r->ncol + 1;

	if (r->n == r->cap) {
		size_t cap = r->cap ? 2 * r->cap : 32;
		double *v = realloc(r->v, cap * w * sizeof *v);

		if (!v)
			return -1;
		r->v = v;
		r->cap = cap;
	}
	memcpy(r->v + r->n * w, row, w * sizeof *row);
	r->n++;
	return 0;
}

static int is_blank_or_comment(const char *line)
{
	while (*line == ' ' || *line == '\t')
		line++;
	return *line == '#' || *line == '\0' || *line == '\n' || *line == '\r';
}

/* Read all data rows of a CSV file's text 'data' (NUL-terminated, changed in place) into
 * 'rows'; the header is checked for width. */
static enum ap_status read_rows(char *data, const char *path, struct csv_rows *rows,
                                const double *scale, struct ap_diag *diag)
{
	char *field[AP_TABLE_MAXCOL + 2], *line, *nl;
	double row[AP_TABLE_MAXCOL + 1];
	size_t want = rows->ncol + 1, nf, c;
	int lineno = 0, have_header = 0;

	for (line = data; *line; line = nl ? nl + 1 : line + strlen(line)) {
		lineno++;
		if ((nl = strchr(line, '\n')) != NULL)
			*nl = '\0';
		if (is_blank_or_comment(line))
			continue;
		nf = split_fields(line, field, want + 1);
		if (nf != want)
			return ap_diag_set_at(diag, AP_EDATA, path, lineno, "expected %zu comma-separated %s, found %zu",
			                      want, have_header ? "numbers" : "column names", nf);
		if (!have_header) {
			have_header = 1;
			continue;
		}
		for (c = 0; c < want; c++) {
			if (ap_parse_double(field[c], &row[c]) != 0)
				return ap_diag_set_at(diag, AP_EDATA, path, lineno,
				                      "column %zu: '%s' is not a finite number", c + 1, field[c]);
			if (scale)
				row[c] *= scale[c];
		}
		if (rows->n > 0 && !(row[0] > rows->v[(rows->n - 1) * want]))
			return ap_diag_set_at(diag, AP_EDATA, path, lineno,
			                      "first column %s is not greater than the previous row's; the x column must increase",
			                      field[0]);
		if (rows_push(rows, row) != 0)
			return ap_diag_set(diag, AP_ENOMEM, "out of memory reading %s", path);
	}
	if (rows->n == 0)
		return ap_diag_set_at(diag, AP_EDATA, path, lineno,
		                      "no data rows (expected a header line and then rows of %zu numbers)", want);
	return AP_OK;
}

enum ap_status ap_table_load_csv(struct ap_table *t, const char *path, size_t ncol,
                                 const double *scale, struct ap_diag *diag)
{
	struct csv_rows rows = { 0, 0, ncol, NULL };
	double *cols[AP_TABLE_MAXCOL + 1] = { NULL };
	enum ap_status st;
	char *data;
	size_t i, c, len;

	memset(t, 0, sizeof *t);
	if (ncol < 1 || ncol > AP_TABLE_MAXCOL)
		return ap_diag_set(diag, AP_EINVAL, "bad column count %zu", ncol);
	if ((st = ap_text_read_file(path, AP_TEXT_MAX_FILE, &data, &len, diag)) != AP_OK)
		return st;
	st = ap_text_check(path, data, len, diag);
	if (st == AP_OK)
		st = read_rows(data, path, &rows, scale, diag);
	free(data);
	if (st != AP_OK)
		goto out;
	for (c = 0; c <= ncol; c++) {
		cols[c] = malloc(rows.n * sizeof(double));
		if (!cols[c]) {
			st = ap_diag_set(diag, AP_ENOMEM, "out of memory reading %s", path);
			goto out;
		}
		for (i = 0; i < rows.n; i++)
			cols[c][i] = rows.v[i * (ncol + 1) + c];
	}
	st = ap_table_init(t, cols[0], (const double *const *)(cols + 1), ncol, rows.n, diag);
	if (st != AP_OK) {
		char prefix[AP_DIAG_MAX / 2];

		snprintf(prefix, sizeof prefix, "%s: ", path);
		ap_diag_prefix(diag, prefix);
	}
out:
	for (c = 0; c <= ncol; c++)
		free(cols[c]);
	free(rows.v);
	return st;
}
