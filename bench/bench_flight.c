/* bench_flight.c: `make bench`: the cost of the paper's default flight (Euler, dt = 0.01 s)
 * per integration step, and the paper's Fig. 5 grid on one and on all cores.
 * A benchmark, not a test: it prints figures and never fails on speed. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "atmos.h"
#include "campaign.h"
#include "bench.h"
#include "bench_sweep.h"
#include "flight.h"
#include "peer_model.h"
#include "report.h"
#include "study.h"
#include "vehicle.h"

/* Median and best wall time (s) of 'runs' flights with 'o', interleaved with nothing
 * else; the last result in 'r'. */
static void time_flights2(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                          const struct ap_flight_opts *o, int runs, struct ap_flight_result *r, double *med,
                          double *best)
{
	double t[64], t0;
	struct ap_diag d;
	int i;

	if (runs > 64)
		runs = 64;
	for (i = 0; i < runs; i++) {
		t0 = bench_wall();
		if (ap_flight_run(v, atm, aero, o, r, NULL, &d) != AP_OK)
			bench_die("bench", &d);
		t[i] = bench_wall() - t0;
	}
	qsort(t, (size_t)runs, sizeof t[0], bench_cmp_double);
	*med = t[runs / 2];
	*best = t[0];
}

/* Median wall time of 'runs' flights with 'o'; the last result in 'r'. */
static double time_flights(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero,
                           const struct ap_flight_opts *o, int runs, struct ap_flight_result *r)
{
	double med, best;

	time_flights2(v, atm, aero, o, runs, r, &med, &best);
	return med;
}

/* DOPRI5 over rtol 1e-5..1e-12, atol = rtol * 1e-3 and the default 1e-6: apogee error
 * against 'ref', work, rejections and time per flight (issue 10: the error should fall
 * with the tolerance, 1 m in <= 25 us, 1 mm in <= 60 us). */
static void bench_dopri5_tolerances(const struct ap_vehicle *v, const struct ap_atmos *atm,
                                    const struct ap_aero *aero, double ref)
{
	struct ap_flight_opts o;
	struct ap_flight_result r;
	double rtol, med, best;
	int scaled;

	printf("  dopri5 by tolerance (error against RK4 dt = 0.001 s; median/best of 41 flights):\n");
	for (scaled = 1; scaled >= 0; scaled--)
		for (rtol = 1e-5; rtol > 0.5e-12; rtol /= 10) {
			ap_flight_opts_default(&o);
			o.method = AP_METHOD_DOPRI5;
			o.rtol = rtol;
			if (scaled)
				o.atol = rtol * 1e-3;
			time_flights2(v, atm, aero, &o, 41, &r, &med, &best);
			printf("    rtol %5.0e atol %5.0e: apogee off by %+11.6f m, %5llu rhs, %4llu steps, %4llu rejected, "
			       "%6.1f us median, %6.1f us best\n", o.rtol, o.atol, r.apogee - ref, r.rhs_evals, r.steps,
			       r.rejected, med * 1e6, best * 1e6);
		}
}

/* The integrators against the converged apogee (RK4 at dt = 0.001 s). */
static void bench_methods(const struct ap_vehicle *v, const struct ap_atmos *atm, const struct ap_aero *aero)
{
	struct ap_flight_opts o;
	struct ap_flight_result ref, r;
	double t;

	ap_flight_opts_default(&o);
	o.method = AP_METHOD_RK4;
	o.dt = 0.001;
	time_flights(v, atm, aero, &o, 1, &ref);
	printf("converged apogee (RK4, dt = 0.001 s): %.3f m\n", ref.apogee);
	ap_flight_opts_default(&o);
	t = time_flights(v, atm, aero, &o, 21, &r);
	printf("  euler  dt = 0.01 s:   %8llu rhs evaluations, apogee off by %8.3f m, %7.0f flights/s\n", r.rhs_evals,
	       r.apogee - ref.apogee, 1 / t);
	o.method = AP_METHOD_RK4;
	o.dt = 0.05;
	t = time_flights(v, atm, aero, &o, 21, &r);
	printf("  rk4    dt = 0.05 s:   %8llu rhs evaluations, apogee off by %8.3f m, %7.0f flights/s\n", r.rhs_evals,
	       r.apogee - ref.apogee, 1 / t);
	ap_flight_opts_default(&o);
	o.method = AP_METHOD_DOPRI5;
	t = time_flights(v, atm, aero, &o, 41, &r);
	printf("  dopri5 rtol %g atol %g: %5llu rhs evaluations, apogee off by %8.3f m, %7.0f flights/s "
	       "(target: within 1 m with at most 3000)\n", o.rtol, o.atol, r.rhs_evals, r.apogee - ref.apogee, 1 / t);
	bench_dopri5_tolerances(v, atm, aero, ref.apogee);
}

/* The whole default report: the studies (simulation only), then the figures and files. */
static void bench_report(const char *src, const struct ap_vehicle *v, const struct ap_atmos *atm,
                         const struct ap_aero *aero, unsigned threads)
{
	static struct ap_campaign camp;
	struct ap_campaign_def def;
	struct ap_reference ref;
	struct ap_report_opts o;
	struct ap_diag d;
	char path[4096], tdir[4096], index[4200];
	double t0, t_sim, t_files;

	snprintf(path, sizeof path, "%s/reports/paper.ini", src);
	if (ap_campaign_def_load(&def, path, &d) != AP_OK)
		bench_die("bench", &d);
	snprintf(path, sizeof path, "%s/data/reference/%s.ini", src, def.reference);
	if (ap_reference_load(&ref, path, &d) != AP_OK)
		bench_die("bench", &d);
	t0 = bench_wall();
	if (ap_campaign_run(&camp, &def, v, atm, aero, threads, NULL, NULL, &d) != AP_OK)
		bench_die("bench", &d);
	t_sim = bench_wall() - t0;
	snprintf(tdir, sizeof tdir, "%s/templates", src);
	o = (struct ap_report_opts){ "bench/report-out", tdir, 1, 1, 0, 2.0, "apogee bench", "make bench", &def, &ref,
	                             NULL };
	t0 = bench_wall();
	if (ap_report_write(&camp, &o, index, sizeof index, &d) != AP_OK)
		bench_die("bench", &d);
	t_files = bench_wall() - t0;
	printf("paper report (%u threads): studies %.3f s (simulation only), figures and files %.3f s "
	       "(PNG, PDF, SVG, report.pdf, HTML), total %.3f s (target < 3 s)\n", threads, t_sim, t_files,
	       t_sim + t_files);
	ap_campaign_free(&camp);
}

/* `apogee sweep` over 10^7 flights (1000 x 100 x 100 points), run as a child so its peak
 * RSS is its own (wait4's ru_maxrss): the streamed sweep keeps a bounded window, not a
 * point per flight (the old code held 152 bytes a flight, 1.5 GB here). The flights are
 * cut to two Euler steps (--t-max 0.02) so that 10^7 of them take seconds, not the
 * hours the full flights would (10^7 x 2.8 ms): memory does not grow with a flight. */
static void bench_sweep_rss(void)
{
	const char *build = getenv("top_builddir") ? getenv("top_builddir") : AP_BUILDDIR;
	char exe[4096];
	struct rusage ru;
	double t0 = bench_wall();
	int status;
	pid_t pid;

	snprintf(exe, sizeof exe, "%s/src/apogee", build);
	fflush(stdout);
	if ((pid = fork()) < 0) {
		perror("bench: fork");
		return;
	}
	if (pid == 0) {
		if (!freopen("/dev/null", "w", stdout))
			_exit(127);
		execl(exe, exe, "sweep", "--yes", "--quiet", "--t-max", "0.02", "--mr1", "2:11.99:0.01", "--mr2",
		      "2:2.99:0.01", "--mr3", "2:2.99:0.01", "--json", (char *)NULL);
		_exit(127);
	}
	if (wait4(pid, &status, 0, &ru) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
		printf("sweep of 10^7 flights: %s failed (status %d)\n", exe, status);
		return;
	}
	printf("sweep of 10^7 flights (t_max 0.02 s, --json to /dev/null): peak RSS %.1f MB (target < 20 MB), %.1f s\n",
	       (double)ru.ru_maxrss / 1024, bench_wall() - t0);
}

int main(void)
{
	const char *src = getenv("top_srcdir") ? getenv("top_srcdir") : AP_SRCDIR;
	char vpath[4096], mdir[4096], apath[4096], cpath[4096];
	struct ap_vehicle v;
	struct ap_atmos atm;
	struct ap_aero aero;
	struct ap_flight_opts o;
	struct ap_flight_result r;
	struct ap_range ranges[3];
	struct ap_sweep s;
	struct ap_diag d;
	double t[41], tf[41], tb[5], tfb[5], t0, best_ns, med_ns, floor_ns, top;
	struct peer_model pm;
	struct peer_euler_result e;
	struct grid g5;
	unsigned long long sb, sf;
	unsigned threads, k;
	long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
	int i, n = 41;

	snprintf(vpath, sizeof vpath, "%s/data/vehicles/pegasus-xl.ini", src);
	snprintf(mdir, sizeof mdir, "%s/data/motors", src);
	snprintf(apath, sizeof apath, "%s/data/atmosphere/paper.csv", src);
	snprintf(cpath, sizeof cpath, "%s/data/aero/v2.csv", src);
	if (ap_vehicle_load(&v, vpath, mdir, &d) || ap_atmos_load(&atm, apath, &d) || ap_aero_load(&aero, cpath, &d))
		bench_die("bench", &d);
	ap_flight_opts_default(&o);

	grid_make(&g5, &v, &atm, &aero, "half:max:1");
	if (peer_model_init(&pm, &v, &atm, &aero) != 0) {
		fprintf(stderr, "bench: %s is not a linear table atmosphere\n", apath);
		return 1;
	}
	for (i = 0; i < n; i++) { /* apogee and the plain-C floor in turns, CPU time */
		t0 = bench_cpu();
		if (ap_flight_run(&v, &atm, &aero, &o, &r, NULL, &d) != AP_OK)
			bench_die("bench", &d);
		t[i] = bench_cpu() - t0;
		t0 = bench_cpu();
		peer_euler(&pm, o.dt, T_CAP, &e);
		tf[i] = bench_cpu() - t0;
	}
	qsort(t, (size_t)n, sizeof t[0], bench_cmp_double);
	qsort(tf, (size_t)n, sizeof tf[0], bench_cmp_double);
	best_ns = t[0] / (double)r.steps * 1e9;
	med_ns = t[n / 2] / (double)r.steps * 1e9;
	floor_ns = tf[n / 2] / (double)e.steps * 1e9;
	printf("default flight (Euler, dt = 0.01 s): %llu steps, apogee %.3f km\n", r.steps, r.apogee / 1e3);
	printf("  time per flight: median %.3f ms, best %.3f ms (%d runs, CPU time)\n", t[n / 2] * 1e3, t[0] * 1e3, n);
	printf("  ns per Euler step: median %.2f, best %.2f; plain-C floor (peer_model.h) median %.2f in the same "
	       "run: %.3fx (target <= 1.00x: %s)\n", med_ns, best_ns, floor_ns, med_ns / floor_ns,
	       med_ns <= floor_ns ? "met" : "NOT met");
	printf("  flights per second, one core: %.0f\n", 1.0 / t[n / 2]);
	for (k = 0; k < 5; k++) { /* the Fig. 5 grid's batched flights, one thread, CPU time */
		tb[k] = time_batched(&v, &atm, &aero, &o, &g5, &sb, &top);
		tfb[k] = time_floor_batched(&g5, o.dt, &sf, &top);
	}
	qsort(tb, 5, sizeof tb[0], bench_cmp_double);
	qsort(tfb, 5, sizeof tfb[0], bench_cmp_double);
	printf("Fig. 5 grid batched (ap_batch_fly, %d lanes, %s, one thread, median of 5): %.2f ns per flight-step "
	       "(target <= 6 ns: %s); plain-C batched floor %.2f ns; %.1f us per flight\n", AP_BATCH_WIDTH,
	       ap_batch_isa_name(), tb[2] / (double)sb * 1e9, tb[2] / (double)sb * 1e9 <= 6.0 ? "met" : "NOT met",
	       tfb[2] / (double)sf * 1e9, tb[2] / (double)g5.n * 1e6);

	for (k = 0; k < 3; k++)
		if (ap_range_parse(&ranges[k], "half:max:1", v.stage[k].mr_max, k + 1, &d) != AP_OK)
			bench_die("bench", &d);
	for (threads = 1; threads <= (unsigned)(ncpu > 1 ? ncpu : 1); threads++) {
		t0 = bench_wall();
		if (ap_sweep_run(&v, &atm, &aero, &o, ranges, threads, NULL, NULL, &s, &d) != AP_OK)
			bench_die("bench", &d);
		t0 = bench_wall() - t0;
		printf("Fig. 5 grid (%zu flights, %u thread%s): %.3f s, %.0f flights/s, apogees %.3f-%.3f km\n", s.n,
		       threads, threads == 1 ? "" : "s", t0, (double)s.n / t0, s.point[s.worst].apogee / 1e3,
		       s.point[s.best].apogee / 1e3);
		ap_sweep_free(&s);
	}
	bench_methods(&v, &atm, &aero);
	bench_report(src, &v, &atm, &aero, (unsigned)(ncpu > 1 ? ncpu : 1));
	bench_sweep_rss();
	grid_free(&g5);
	ap_atmos_free(&atm);
	ap_aero_free(&aero);
	ap_vehicle_free(&v);
	return 0;
}
