/* bench_atmos.c: `make bench`: what --atmosphere us1976 costs. The paper's default flight
 * (Euler, dt = 0.01 s) through the paper's table and through the 1976 standard, timed in
 * the same run, interleaved (so both see the same machine), and the standard's load time
 * (its equations integrated above 86 km), in CPU time. The target: us1976 within
 * 10 % of the table per flight. A benchmark, not a test: it prints figures and never
 * fails on speed. */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "atmos.h"
#include "bench.h"
#include "flight.h"
#include "vehicle.h"

#define RUNS 61

/* One flight through 'atm': its wall time (s); its result in 'r'. */
static double fly(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                  struct ap_flight_result *r)
{
	struct ap_flight_opts o;
	struct ap_diag d;
	double t0;

	ap_flight_opts_default(&o);
	t0 = bench_cpu();
	if (ap_flight_run(v, atm, aero, &o, r, NULL, &d) != AP_OK)
		bench_die("bench_atmos", &d);
	return bench_cpu() - t0;
}

int main(void)
{
	const char *src = bench_srcdir();
	char ddir[4096];
	struct ap_vehicle v;
	struct ap_atmos paper, us;
	struct ap_aero aero;
	struct ap_flight_result rp, ru;
	struct ap_diag d;
	double tp[RUNS], tu[RUNS], tl[RUNS], t0;
	int i;

	snprintf(ddir, sizeof ddir, "%s/data", src);
	bench_load_default("bench_atmos", &v, &paper, &aero);
	for (i = 0; i < RUNS; i++) {
		t0 = bench_cpu();
		if (ap_atmos_load_us1976(&us, ddir, &d) != AP_OK)
			bench_die("bench_atmos", &d);
		tl[i] = bench_cpu() - t0;
		if (i + 1 < RUNS)
			ap_atmos_free(&us);
	}
	for (i = 0; i < RUNS; i++) { /* interleaved: paper, us1976, paper, ... */
		tp[i] = fly(&v, &paper, &aero, &rp);
		tu[i] = fly(&v, &us, &aero, &ru);
	}
	qsort(tp, RUNS, sizeof tp[0], bench_cmp_double);
	qsort(tu, RUNS, sizeof tu[0], bench_cmp_double);
	qsort(tl, RUNS, sizeof tl[0], bench_cmp_double);
	printf("atmospheres, the paper's flight (Euler, dt = 0.01 s), CPU time, %d runs each, interleaved:\n", RUNS);
	printf("  paper table: median %.3f ms, best %.3f ms per flight; apogee %.4f km\n", tp[RUNS / 2] * 1e3,
	       tp[0] * 1e3, rp.apogee / 1e3);
	printf("  us1976:      median %.3f ms, best %.3f ms per flight; apogee %.4f km\n", tu[RUNS / 2] * 1e3,
	       tu[0] * 1e3, ru.apogee / 1e3);
	printf("  us1976 / paper per flight: median %.3f, best %.3f (target <= 1.10)\n", tu[RUNS / 2] / tp[RUNS / 2],
	       tu[0] / tp[0]);
	printf("  us1976 load (equations integrated 86-1000 km on %zu knots; flights read %zu): median %.3f ms\n",
	       us.fine.n, us.nknot, tl[RUNS / 2] * 1e3);
	ap_atmos_free(&us);
	ap_atmos_free(&paper);
	ap_aero_free(&aero);
	return 0;
}
