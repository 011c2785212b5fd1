/* fuzz_vehicle.c: libFuzzer harness for the vehicle loader (ap_vehicle_load, with the
 * source tree's motor catalog): a vehicle that loads has 1..AP_MAX_STAGES stages with
 * finite masses, and its mass fractions can be set back from text. */
#include <config.h>

#include "fuzz.h"
#include "vehicle.h"

#include <math.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = ap_fuzz_file(data, size, ".ini");
	struct ap_diag diag = { "" };
	struct ap_vehicle v;
	size_t i;

	if (ap_vehicle_load(&v, path, AP_SRCDIR "/data/motors", &diag) != AP_OK)
		return 0;
	if ((v.body ? v.nstages != 0 : v.nstages < 1 || v.nstages > AP_MAX_STAGES) || !(v.payload > 0))
		abort();
	for (i = 0; i < v.nstages; i++)
		if (!isfinite(v.stage[i].m0) || !isfinite(v.stage[i].mf) || !(v.stage[i].t_burnout > v.stage[i].t_ignite))
			abort();
	(void)ap_vehicle_mass0(&v);
	(void)ap_vehicle_set_mr_text(&v, "half,max,half,max", &diag);
	ap_vehicle_free(&v);
	return 0;
}
