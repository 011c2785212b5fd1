/* fuzz_table.c: libFuzzer harness for CSV tables (ap_table_load_csv, 1..4 value columns):
 * a table that loads has strictly increasing knots and evaluates anywhere. */
#include <config.h>

#include "fuzz.h"
#include "table.h"

#include <math.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = ap_fuzz_file(data, size, ".csv");
	struct ap_diag diag = { "" };
	struct ap_table t;
	size_t ncol, i, hint = 0;

	/* the column count is the file's to choose: try each, as atmosphere (3) and drag (1)
	 * tables differ */
	for (ncol = 1; ncol <= AP_TABLE_MAXCOL; ncol++) {
		if (ap_table_load_csv(&t, path, ncol, NULL, &diag) != AP_OK)
			continue;
		for (i = 1; i < t.n; i++)
			if (!(t.x[i] > t.x[i - 1]))
				abort();
		(void)ap_table_eval(&t, ncol - 1, t.x[0] - 1, &hint);
		(void)ap_table_eval(&t, 0, t.x[t.n / 2], &hint);
		(void)ap_table_eval(&t, 0, t.x[t.n - 1] + 1, &hint);
		(void)ap_table_eval(&t, 0, NAN, NULL);
		ap_table_free(&t);
	}
	return 0;
}
