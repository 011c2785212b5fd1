/* fuzz_report_def.c: libFuzzer harness for report definitions (ap_campaign_def_load):
 * any file either loads, with bounded lists and a title, or fails naming the file. */
#include <config.h>

#include "campaign.h"
#include "fuzz.h"

#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = ap_fuzz_file(data, size, ".ini");
	struct ap_diag diag = { "" };
	static struct ap_campaign_def d; /* 13 kB: kept off the stack */

	if (ap_campaign_def_load(&d, path, &diag) == AP_OK) {
		if (d.nconv_dt > AP_CAMPAIGN_MAX_DT || d.nconv_rtol > AP_CAMPAIGN_MAX_DT || !d.title[0])
			abort();
	} else if (strncmp(diag.msg, path, strlen(path)) != 0) {
		abort();
	}
	return 0;
}
