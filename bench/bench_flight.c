/* bench_flight.c: `make bench`: the cost of the paper's default flight (Euler, dt = 0.01 s)
 * per integration step, the paper's Fig. 5 grid on one and on all cores, and the paper's
 * report end to end on one and two threads.
 * A benchmark, not a test: it prints figures and never fails on speed. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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

/* What every run of the paper's report reads (loaded once). */
struct report_inputs {
	const char *src;
	const struct ap_vehicle *v;
	const struct ap_atmos *atm, *us1976;
	const struct ap_aero *aero;
	struct ap_campaign_def def;
	struct ap_reference ref;
};

/* One end-to-end run of `apogee report` as the CLI does it: the studies and the
 * verification (simulation), then the files on 'threads' threads (PNGs and report.pdf;
 * with 'all', every figure's PDF and SVG too). Phase times in '*t', simulation wall in
 * '*sim'; returns the wall time of the whole. */
static double report_once(const struct report_inputs *in, unsigned threads, int all, double *sim,
                          struct ap_report_times *t)
{
	static struct ap_campaign camp;
	struct ap_campaign_atmospheres atms = { in->atm, in->us1976 };
	struct ap_report_opts o;
	struct ap_diag d;
	char tdir[4096], index[4200];
	double t0 = bench_wall();

	if (ap_campaign_run(&camp, &in->def, in->v, in->atm, in->aero, threads, NULL, NULL, &d) != AP_OK ||
	    (in->def.verify && ap_campaign_verify(&camp, &in->def, &atms, in->atm, in->aero, &d) != AP_OK))
		bench_die("bench", &d);
	*sim = bench_wall() - t0;
	snprintf(tdir, sizeof tdir, "%s/templates", in->src);
	memset(t, 0, sizeof *t);
	o = (struct ap_report_opts){ "bench/report-out", tdir, all, all, 0, 2.0, "apogee bench", "make bench", &in->def,
	                             &in->ref, NULL, threads, t, NULL, NULL, NULL, NULL };
	if (ap_report_write(&camp, &o, index, sizeof index, &d) != AP_OK)
		bench_die("bench", &d);
	ap_campaign_free(&camp);
	return bench_wall() - t0;
}

/* The best of 'runs' end-to-end reports (the machine is shared: the least disturbed
 * run is the code's), printed with its phases. Returns its wall time. */
static double report_best(const struct report_inputs *in, unsigned threads, int all, int runs)
{
	struct ap_report_times t, best_t = { 0 };
	double sim, best = INFINITY, best_sim = 0, w;
	int i;

	for (i = 0; i < runs; i++)
		if ((w = report_once(in, threads, all, &sim, &t)) < best) {
			best = w;
			best_sim = sim;
			best_t = t;
		}
	printf("  %u thread%s%s: %.3f s end to end = simulation %.3f s + files %.3f s (wall); CPU: drawing %.3f s, "
	       "encoding %.3f s, writing %.3f s (report.pdf%s %.3f, data + HTML %.3f, figure specs %.3f)\n", threads,
	       threads == 1 ? "" : "s", all ? " (png,pdf,svg)" : "", best, best_sim, best_t.wall, best_t.draw,
	       best_t.encode, best_t.vector + best_t.files + best_t.build, all ? ", figures' PDF/SVG" : "",
	       best_t.vector, best_t.files, best_t.build);
	return best;
}

/* The paper's report end to end (issue 10: <= 0.5 s) on 2 threads, beside 1 thread as
 * its floor; then with every figure format, for the record. */
static void bench_report(const char *src, const struct ap_vehicle *v, const struct ap_atmos *atm,
                         const struct ap_aero *aero, unsigned threads)
{
	static struct report_inputs in;
	struct ap_atmos us;
	struct ap_diag d;
	char path[4096];
	double t1, tn;

	memset(&in, 0, sizeof in);
	in.src = src;
	in.v = v;
	in.atm = atm;
	in.aero = aero;
	snprintf(path, sizeof path, "%s/reports/paper.ini", src);
	if (ap_campaign_def_load(&in.def, path, &d) != AP_OK)
		bench_die("bench", &d);
	snprintf(path, sizeof path, "%s/data/reference/%s.ini", src, in.def.reference);
	if (ap_reference_load(&in.ref, path, &d) != AP_OK)
		bench_die("bench", &d);
	snprintf(path, sizeof path, "%s/data", src);
	if (ap_atmos_load_us1976(&us, path, &d) != AP_OK)
		bench_die("bench", &d);
	in.us1976 = &us;
	if (threads < 2)
		threads = 2; /* the target is for this machine's two cores */
	printf("paper report (as apogee report: the studies, the verification, PNGs, report.pdf, data, HTML; "
	       "best of 3):\n");
	t1 = report_best(&in, 1, 0, 3);
	tn = report_best(&in, threads, 0, 3);
	printf("  paper report on %u threads: %.3f s end to end (target <= 0.5 s: %s), %.2fx the 1-thread floor "
	       "%.3f s\n", threads, tn, tn <= 0.5 ? "met" : "NOT met", t1 / tn, t1);
	report_best(&in, threads, 1, 1);
	ap_atmos_free(&us);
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

/* `bench_flight report` runs the report's part alone. */
/* The 3-DOF flight's cost against the 1-D one's (issue 11): the default vehicle launched
 * vertically through flight3.c (the same numbers within 1e-9, check_flight3) and the
 * air-launch vehicle to orbit, each method at its default settings. */
static void bench_3dof(const char *src, const struct ap_vehicle *v, const struct ap_atmos *atm,
                       const struct ap_aero *aero)
{
	static const enum ap_method methods[3] = { AP_METHOD_EULER, AP_METHOD_RK4, AP_METHOD_DOPRI5 };
	struct ap_vehicle v3 = *v, air;
	struct ap_flight_opts o;
	struct ap_flight_result r1, r3;
	struct ap_diag d;
	char path[4096], mdir[4096];
	double m1, m3, best;
	int i;

	v3.launch.set = 1; /* vertical from lat 0, lon 0 at rest: the 3-DOF model of the same flight */
	printf("3-DOF against 1-D (the default vehicle launched vertically, median of 9 flights, wall):\n");
	for (i = 0; i < 3; i++) {
		ap_flight_opts_default(&o);
		o.method = methods[i];
		time_flights2(v, atm, aero, &o, 9, &r1, &m1, &best);
		time_flights2(&v3, atm, aero, &o, 9, &r3, &m3, &best);
		printf("  %-6s: 1-D %8.3f ms (%7llu rhs), 3-DOF %8.3f ms (%7llu rhs): %.1fx per flight, %.1fx per rhs "
		       "evaluation; apogees differ by %.1e relative\n", ap_method_name(o.method), m1 * 1e3, r1.rhs_evals,
		       m3 * 1e3, r3.rhs_evals, m3 / m1, (m3 / (double)r3.rhs_evals) / (m1 / (double)r1.rhs_evals),
		       fabs(r3.apogee - r1.apogee) / r1.apogee);
	}
	snprintf(path, sizeof path, "%s/data/vehicles/pegasus-xl-air-launch.ini", src);
	snprintf(mdir, sizeof mdir, "%s/data/motors", src);
	if (ap_vehicle_load(&air, path, mdir, &d) != AP_OK)
		bench_die("bench", &d);
	for (i = 0; i < 3; i += 2) {
		ap_flight_opts_default(&o);
		o.method = methods[i];
		time_flights2(&air, atm, aero, &o, 9, &r3, &m3, &best);
		printf("  air launch to orbit (%s): %.3f ms, %llu steps, end %s, perigee %.1f km, apogee %.1f km\n",
		       ap_method_name(o.method), m3 * 1e3, r3.steps, ap_flight_end_name(r3.end),
		       r3.orbit_final.perigee_alt_m / 1e3, r3.orbit_final.apogee_alt_m / 1e3);
	}
	ap_vehicle_free(&air);
}

int main(int argc, char **argv)
{
	const char *src = bench_srcdir();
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

	bench_load_default("bench", &v, &atm, &aero);
	if (argc > 1 && strcmp(argv[1], "report") == 0) {
		bench_report(src, &v, &atm, &aero, (unsigned)(ncpu > 1 ? ncpu : 1));
		return 0;
	}
	/* first, while this process is small: the forked child's peak RSS counts the pages it
	 * shares with this one until it execs (run last, the report's and the sweeps' memory
	 * made a 5 MB sweep read 32 MB) */
	if (argc > 1 && strcmp(argv[1], "3dof") == 0) {
		bench_3dof(src, &v, &atm, &aero);
		return 0;
	}
	bench_sweep_rss();
	ap_flight_opts_default(&o);

	grid_make(&g5, &v, &atm, &aero, "half:max:1");
	if (peer_model_init(&pm, &v, &atm, &aero) != 0) {
		fprintf(stderr, "bench: %s is not a linear table atmosphere\n", atm.path);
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
	       "run: %.3fx (unpinned; the target's verdict is bench_peers', on each CPU)\n", med_ns, best_ns, floor_ns,
	       med_ns / floor_ns);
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
	{ /* issue 10: the 3-D sweep at step 0.1 with dopri5 at 1 m: rtol = atol = 1e-6, where the
	   * default vehicle's apogee is within 1 m of the converged one and stays so at every
	   * tighter tolerance (bench_peers' ladder); checked here against RK4 at dt 0.001 s */
		struct ap_flight_opts od = o, ork = o;
		struct ap_flight_result rr, rd;
		double t1 = NAN;

		od.method = AP_METHOD_DOPRI5, od.rtol = od.atol = 1e-6;
		ork.method = AP_METHOD_RK4, ork.dt = 0.001;
		if (ap_flight_run(&v, &atm, &aero, &ork, &rr, NULL, &d) != AP_OK ||
		    ap_flight_run(&v, &atm, &aero, &od, &rd, NULL, &d) != AP_OK)
			bench_die("bench", &d);
		printf("dopri5 at rtol = atol = 1e-6 on the default vehicle: apogee %+.3f m from RK4 at dt 0.001 s\n",
		       rd.apogee - rr.apogee);
		for (k = 0; k < 3; k++)
			if (ap_range_parse(&ranges[k], "half:max:0.1", v.stage[k].mr_max, k + 1, &d) != AP_OK)
				bench_die("bench", &d);
		for (threads = 1; threads <= 2; threads++) { /* the target is on 2 threads; 1 beside it */
			t0 = bench_wall();
			if (ap_sweep_stream(&v, &atm, &aero, &od, ranges, threads, 0, NULL, NULL, NULL, NULL, &s, &d) != AP_OK)
				bench_die("bench", &d);
			t0 = bench_wall() - t0;
			if (threads == 1)
				t1 = t0;
			printf("3-D sweep at step 0.1 (%zu flights), dopri5 at 1 m (rtol %g, atol %g), %u thread%s: %.2f s, "
			       "%.1f us per flight%s", s.n, od.rtol, od.atol, threads, threads == 1 ? "" : "s", t0,
			       t0 * threads / (double)s.n * 1e6, threads == 1 ? "\n" : "");
			if (threads > 1)
				printf(" (target <= 3 s on 2 threads: %s; %.2fx the 1-thread run, %.2f s)\n",
				       t0 <= 3.0 ? "met" : "NOT met", t1 / t0, t1);
			ap_sweep_free(&s);
		}
	}
	bench_methods(&v, &atm, &aero);
	bench_report(src, &v, &atm, &aero, (unsigned)(ncpu > 1 ? ncpu : 1));
	grid_free(&g5);
	ap_atmos_free(&atm);
	ap_aero_free(&aero);
	ap_vehicle_free(&v);
	return 0;
}
