/* bench.h: what the benchmarks share: clocks, sorting times, and dying on an error. */
#ifndef AP_BENCH_H
#define AP_BENCH_H

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "atmos.h"
#include "status.h"
#include "vehicle.h"

/* Wall time (s), monotonic. */
static inline double bench_wall(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time (s) of this thread: the machine is shared, and time spent descheduled is not
 * the code's. */
static inline double bench_cpu(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* qsort's comparison of two doubles, ascending. */
static inline int bench_cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* Print "NAME: message" and exit 1: a benchmark that cannot run has nothing to say. */
static inline void bench_die(const char *name, const struct ap_diag *d)
{
	fprintf(stderr, "%s: %s\n", name, d->msg);
	exit(1);
}

#ifdef AP_SRCDIR
/* The source tree the benchmarks read their data from: $top_srcdir (make bench sets it)
 * or the one they were built from. */
static inline const char *bench_srcdir(void)
{
	return getenv("top_srcdir") ? getenv("top_srcdir") : AP_SRCDIR;
}

/* Load the paper's default model from bench_srcdir(): the pegasus-xl vehicle, the
 * paper's table atmosphere and the V-2 drag table; dies naming 'who' on an error. */
static inline void bench_load_default(const char *who, struct ap_vehicle *v, struct ap_atmos *atm,
                                      struct ap_aero *aero)
{
	const char *src = bench_srcdir();
	char vpath[4096], mdir[4096], apath[4096], cpath[4096];
	struct ap_diag d;

	snprintf(vpath, sizeof vpath, "%s/data/vehicles/pegasus-xl.ini", src);
	snprintf(mdir, sizeof mdir, "%s/data/motors", src);
	snprintf(apath, sizeof apath, "%s/data/atmosphere/paper.csv", src);
	snprintf(cpath, sizeof cpath, "%s/data/aero/v2.csv", src);
	if (ap_vehicle_load(v, vpath, mdir, &d) || ap_atmos_load(atm, apath, &d) || ap_aero_load(aero, cpath, &d))
		bench_die(who, &d);
}
#endif

#endif
