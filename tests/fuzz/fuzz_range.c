/* fuzz_range.c: libFuzzer harness for ranges and lists: each input line is one stage's
 * "MIN:MAX:STEP" for ap_range_parse, a mass fraction for ap_stage_mr_parse and a number
 * list for ap_parse_list; the parsed ranges are counted as a sweep would count them. */
#include <config.h>

#include "fuzz.h"
#include "study.h"
#include "vehicle.h"

#include <stdlib.h>
#include <string.h>

/* the paper's Orion 50S XL maximum: an ordinary motor */
#define FUZZ_MR_MAX 11.5534

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *text = ap_fuzz_text(data, size), *line, *save = NULL;
	struct ap_range r[AP_MAX_STAGES];
	struct ap_diag diag;
	double list[16], mr;
	size_t n = 0, count, k;

	for (line = strtok_r(text, "\n", &save); line && n < AP_MAX_STAGES; line = strtok_r(NULL, "\n", &save)) {
		(void)ap_parse_list(line, list, sizeof list / sizeof list[0], &k, &diag);
		(void)ap_stage_mr_parse(line, FUZZ_MR_MAX, &mr);
		if (ap_range_parse(&r[n], line, FUZZ_MR_MAX, n + 1, &diag) != AP_OK)
			continue;
		/* every range starts at MIN and ends at MAX */
		count = ap_range_count(&r[n]);
		if (count < 1 || ap_range_value(&r[n], count - 1) != r[n].max || ap_range_value(&r[n], 0) != r[n].min)
			abort();
		n++;
	}
	if (n > 0)
		(void)ap_sweep_count(r, n);
	free(text);
	return 0;
}
