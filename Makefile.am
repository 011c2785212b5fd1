# Makefile.am for apogee: one non-recursive makefile for the libraries, the CLI, the
# data it installs, the tests (make check) and the benchmarks (make bench).
ACLOCAL_AMFLAGS = -I m4
AM_CFLAGS = -std=c11 $(WARN_CFLAGS)
AM_CPPFLAGS = -I$(top_srcdir)/src/core -I$(top_srcdir)/src/report

# --- the core library: physics, integrators, studies, data loading (no drawing, no printing)
noinst_LTLIBRARIES = src/core/libapcore.la src/report/libapreport.la
src_core_libapcore_la_SOURCES = \
	src/core/status.c src/core/status.h \
	src/core/dispersion.c src/core/dispersion.h \
	src/core/text.c src/core/text.h \
	src/core/model.h \
	src/core/table.c src/core/table.h \
	src/core/inifile.c src/core/inifile.h \
	src/core/curve.c src/core/curve.h src/core/curve_io.h \
	src/core/curve_eng.c src/core/curve_csv.c src/core/curve_rse.c src/core/curve_write.c \
	src/core/motor.c src/core/motor.h \
	src/core/vehicle.c src/core/vehicle.h \
	src/core/atmos.c src/core/atmos.h \
	src/core/us1976.c \
	src/core/flight.c src/core/flight.h src/core/flight_model.h src/core/fastmath.h \
	src/core/validity.c src/core/validity.h \
	src/core/errbar.c src/core/errbar.h \
	src/core/flight_batch.c src/core/flight_batch.h \
	src/core/accuracy.c src/core/accuracy.h \
	src/core/verify.c src/core/verify.h \
	src/core/ode.c src/core/ode.h src/core/dopri5.h \
	src/core/study.c src/core/study.h \
	src/core/campaign.c src/core/campaign.h src/core/campaign_disp.c src/core/campaign_disp.h \
	src/core/requirements.c src/core/requirements.h \
	src/core/geo.c src/core/geo.h \
	src/core/trade.c src/core/trade.h src/core/optimize.c src/core/optimize.h \
	src/core/flight3.c src/core/flight3.h \
	src/core/inputs.c src/core/inputs.h \
	src/core/rng.c src/core/rng.h \
	src/core/stats.c src/core/stats.h
# The core never reads errno after a math function, so sqrt and friends need not set it.
src_core_libapcore_la_CFLAGS = $(AM_CFLAGS) $(INIH_CFLAGS) $(EXPAT_CFLAGS) -fno-math-errno -fno-trapping-math
src_core_libapcore_la_LIBADD = $(INIH_LIBS) $(EXPAT_LIBS)

# --- the report library: machine-readable writers now, charts and the HTML report later
src_report_libapreport_la_SOURCES = \
	src/report/export.c src/report/export.h \
	src/report/json_read.c src/report/json_read.h \
	src/report/junit.c src/report/junit.h \
	src/report/diff.c src/report/diff.h \
	src/report/report_baseline.c src/report/report_baseline.h \
	src/report/sha256.c src/report/sha256.h \
	src/report/manifest.c src/report/manifest.h \
	src/report/dtoa.c src/report/dtoa.h \
	src/report/atomic.c src/report/atomic.h \
	src/report/ticks.c src/report/ticks.h \
	src/report/chart.c src/report/chart.h \
	src/report/figure.c src/report/figure.h \
	src/report/figures.c src/report/figures.h \
	src/report/fig_thrust.c src/report/fig_thrust.h \
	src/report/fig_dispersion.c src/report/fig_dispersion.h \
	src/report/disp_export.c src/report/disp_export.h \
	src/report/reference.c src/report/reference.h \
	src/report/verify_report.c src/report/verify_report.h \
	src/report/template.c src/report/template.h \
	src/report/report.c src/report/report.h \
	src/report/report_io.c src/report/report_io.h \
	src/report/report_sections.c src/report/report_sections.h \
	src/report/report_html.c src/report/report_html.h \
	src/report/report_pdf.c src/report/report_pdf.h \
	src/report/report_disp.c src/report/report_disp.h \
	src/report/report_req.c src/report/report_req.h
src_report_libapreport_la_CFLAGS = $(AM_CFLAGS) $(CAIRO_CFLAGS) $(PNG_CFLAGS)
src_report_libapreport_la_LIBADD = src/core/libapcore.la $(CAIRO_LIBS) $(PNG_LIBS) -lm

# The program's git commit, for the report's manifest: `git describe --always --dirty` of
# the source tree when that is the top of a git work tree, else "unknown" (a tarball's
# build, also one unpacked inside another checkout, as make distcheck does). Made on
# every make, but the header is replaced only when its text changes, so an unchanged tree
# recompiles and relinks nothing.
BUILT_SOURCES = apogee-commit.h
nodist_src_report_libapreport_la_SOURCES = apogee-commit.h
# BUILT_SOURCES is made first only by all, check and install: 'make report' (the README's
# quick start) and the other targets that build src/apogee need the header before the
# report library's objects too
$(src_report_libapreport_la_OBJECTS): apogee-commit.h
apogee-commit.h: FORCE
	@commit=unknown; \
	top=`cd $(srcdir) && git rev-parse --show-toplevel 2>/dev/null` && \
	  test "`cd "$$top" && pwd -P`" = "`cd $(srcdir) && pwd -P`" && \
	  c=`cd $(srcdir) && git describe --always --dirty 2>/dev/null` && commit=$$c; \
	echo "#define AP_GIT_COMMIT \"$$commit\"" >$@.tmp; \
	if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv -f $@.tmp $@; echo "  GEN      $@ ($$commit)"; fi
FORCE:
.PHONY: FORCE

# --- the CLI: parses, wires, prints
bin_PROGRAMS = src/apogee
src_apogee_SOURCES = \
	src/cli/apogee.c src/cli/cli.h \
	src/cli/common.c \
	src/cli/cmd_motors.c \
	src/cli/cmd_motor.c \
	src/cli/cmd_fly.c \
	src/cli/cmd_atmosphere.c \
	src/cli/cmd_sweep.c \
	src/cli/cmd_dispersion.c \
	src/cli/cmd_converge.c \
	src/cli/cmd_verify.c \
	src/cli/cmd_trade.c src/cli/cmd_optimize.c \
	src/cli/cmd_interactive.c \
	src/cli/cmd_report.c \
	src/cli/cmd_diff.c
src_apogee_CPPFLAGS = $(AM_CPPFLAGS) \
	-DAP_SRCDIR='"$(abs_top_srcdir)"' -DAP_BUILDDIR='"$(abs_top_builddir)"' \
	-DAP_PKGDATADIR='"$(pkgdatadir)"'
src_apogee_LDADD = src/report/libapreport.la src/core/libapcore.la
if HAVE_MPI
src_apogee_CPPFLAGS += $(MPI_CFLAGS)
src_apogee_LDADD += $(MPI_LIBS)
endif

# --- installed data: $(pkgdatadir)/data/...
nobase_dist_pkgdata_DATA = \
	data/motors/orion-50s-xl.ini \
	data/motors/orion-50-xl.ini \
	data/motors/orion-38.ini \
	data/vehicles/pegasus-xl.ini \
	data/vehicles/pegasus-xl-nozzles.ini \
	data/vehicles/pegasus-xl-air-launch.ini data/pitch/pegasus-xl-air-launch.csv \
	data/motors/orion-shaped.eng \
	data/atmosphere/paper.csv \
	data/atmosphere/us1976-molecular-weight.csv \
	data/aero/v2.csv \
	data/reference/paper.ini \
	reports/paper.ini reports/dispersion.ini \
	reports/design-review.ini \
	templates/report.html \
	templates/report.css

EXTRA_DIST = bootstrap README.md .ci/run bench/bench_disp.sh bench/dispersion.ini

# --- tests
TEST_LIBS = src/report/libapreport.la src/core/libapcore.la $(CHECK_LIBS)
check_PROGRAMS = \
	tests/check_table \
	tests/check_dispersion \
	tests/check_atmos \
	tests/check_vehicle \
	tests/check_flight \
	tests/check_paper \
	tests/check_study \
	tests/check_ticks \
	tests/check_chart \
	tests/check_figures \
	tests/check_template \
	tests/check_verify \
	tests/check_validity \
	tests/check_curve \
	tests/check_dtoa \
	tests/check_json \
	tests/check_diff \
	tests/check_batch \
	tests/check_ode \
	tests/check_geo \
	tests/check_trade tests/check_optimize \
	tests/check_flight3 \
	tests/check_inputs \
	tests/check_campaign_disp \
	tests/check_rng \
	tests/check_stats \
	tests/check_dispfig \
	tests/check_sha256 \
	tests/check_requirements
tests_check_requirements_SOURCES = tests/check_requirements.c tests/testutil.h
tests_check_requirements_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_requirements_LDADD = $(TEST_LIBS)
tests_check_table_SOURCES = tests/check_table.c tests/testutil.h
tests_check_table_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_table_LDADD = $(TEST_LIBS)
tests_check_rng_SOURCES = tests/check_rng.c tests/testutil.h
tests_check_rng_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_rng_LDADD = $(TEST_LIBS)
tests_check_stats_SOURCES = tests/check_stats.c tests/testutil.h
tests_check_stats_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_stats_LDADD = $(TEST_LIBS)
tests_check_atmos_SOURCES = tests/check_atmos.c tests/testutil.h
tests_check_atmos_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_atmos_LDADD = $(TEST_LIBS)
tests_check_vehicle_SOURCES = tests/check_vehicle.c tests/testutil.h
tests_check_vehicle_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_vehicle_LDADD = $(TEST_LIBS)
tests_check_flight_SOURCES = tests/check_flight.c tests/testutil.h
tests_check_flight_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_flight_LDADD = $(TEST_LIBS)
tests_check_paper_SOURCES = tests/check_paper.c tests/testutil.h
tests_check_paper_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_paper_LDADD = $(TEST_LIBS)
tests_check_study_SOURCES = tests/check_study.c tests/testutil.h
tests_check_study_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_study_LDADD = $(TEST_LIBS)
tests_check_ticks_SOURCES = tests/check_ticks.c tests/testutil.h
tests_check_ticks_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_ticks_LDADD = $(TEST_LIBS)
tests_check_chart_SOURCES = tests/check_chart.c tests/testutil.h
tests_check_chart_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS) $(CAIRO_CFLAGS) $(PNG_CFLAGS)
tests_check_chart_LDADD = $(TEST_LIBS) $(CAIRO_LIBS) $(PNG_LIBS)
tests_check_figures_SOURCES = tests/check_figures.c tests/testutil.h
tests_check_figures_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS) $(CAIRO_CFLAGS)
tests_check_figures_LDADD = $(TEST_LIBS) $(CAIRO_LIBS)
tests_check_dispfig_SOURCES = tests/check_dispfig.c tests/testutil.h
tests_check_dispfig_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS) $(CAIRO_CFLAGS)
tests_check_dispfig_LDADD = $(TEST_LIBS) $(CAIRO_LIBS)
tests_check_template_SOURCES = tests/check_template.c tests/testutil.h
tests_check_template_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_template_LDADD = $(TEST_LIBS)
tests_check_verify_SOURCES = tests/check_verify.c tests/testutil.h
tests_check_verify_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_verify_LDADD = $(TEST_LIBS)
tests_check_validity_SOURCES = tests/check_validity.c tests/testutil.h
tests_check_validity_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_validity_LDADD = $(TEST_LIBS)
tests_check_curve_SOURCES = tests/check_curve.c tests/testutil.h
tests_check_curve_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_curve_LDADD = $(TEST_LIBS)
tests_check_diff_SOURCES = tests/check_diff.c tests/testutil.h
tests_check_diff_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_diff_LDADD = $(TEST_LIBS)
tests_check_json_SOURCES = tests/check_json.c tests/testutil.h
tests_check_json_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_json_LDADD = $(TEST_LIBS)
tests_check_dtoa_SOURCES = tests/check_dtoa.c tests/testutil.h
tests_check_dtoa_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_dtoa_LDADD = $(TEST_LIBS)
tests_check_batch_SOURCES = tests/check_batch.c tests/testutil.h
tests_check_batch_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_batch_LDADD = $(TEST_LIBS)
tests_check_ode_SOURCES = tests/check_ode.c tests/testutil.h
tests_check_ode_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_ode_LDADD = $(TEST_LIBS)
tests_check_geo_SOURCES = tests/check_geo.c tests/testutil.h
tests_check_geo_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_geo_LDADD = $(TEST_LIBS)
tests_check_dispersion_SOURCES = tests/check_dispersion.c tests/testutil.h
tests_check_dispersion_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_dispersion_LDADD = $(TEST_LIBS)
tests_check_flight3_SOURCES = tests/check_flight3.c tests/testutil.h
tests_check_flight3_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_flight3_LDADD = $(TEST_LIBS)
tests_check_trade_SOURCES = tests/check_trade.c tests/testutil.h
tests_check_trade_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_trade_LDADD = $(TEST_LIBS)
tests_check_optimize_SOURCES = tests/check_optimize.c tests/testutil.h
tests_check_optimize_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_optimize_LDADD = $(TEST_LIBS)
tests_check_inputs_SOURCES = tests/check_inputs.c tests/testutil.h
tests_check_inputs_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_inputs_LDADD = $(TEST_LIBS)
tests_check_campaign_disp_SOURCES = tests/check_campaign_disp.c tests/testutil.h
tests_check_campaign_disp_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_campaign_disp_LDADD = $(TEST_LIBS)
tests_check_sha256_SOURCES = tests/check_sha256.c tests/testutil.h
tests_check_sha256_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_sha256_LDADD = $(TEST_LIBS)

SHELL_TESTS = \
	tests/cli-commands.sh \
	tests/cli-dispersion.sh \
	tests/cli-mpi.sh \
	tests/cli-atmosphere.sh \
	tests/cli-errors.sh \
	tests/cli-options.sh \
	tests/cli-outputs.sh \
	tests/cli-limits.sh \
	tests/cli-motor.sh \
	tests/cli-trade.sh \
	tests/cli-verify.sh \
	tests/cli-validity.sh \
	tests/report.sh \
	tests/report-methods.sh \
	tests/report-layout.sh \
	tests/report-css.sh \
	tests/report-thrust.sh \
	tests/report-baseline.sh \
	tests/report-dispersion.sh \
	tests/report-check.sh \
	tests/report-requirements.sh
TESTS = $(check_PROGRAMS) $(SHELL_TESTS)
AM_TESTS_ENVIRONMENT = \
	top_srcdir='$(abs_top_srcdir)'; top_builddir='$(abs_top_builddir)'; \
	export top_srcdir top_builddir; \
	CK_DEFAULT_TIMEOUT=600; export CK_DEFAULT_TIMEOUT; \
	AP_HAVE_MPI='$(HAVE_MPI_TEXT)'; MPIRUN='$(MPIRUN)'; export AP_HAVE_MPI MPIRUN;
EXTRA_DIST += $(SHELL_TESTS) tests/lib.sh tests/report-layout.js tests/fixtures


# --- fuzzing (make fuzz): libFuzzer harnesses for every parser, built only when configure
# found clang with -fsanitize=fuzzer. They compile the sources they need with FUZZ_CC and
# ASan/UBSan themselves, not the libtool libraries (which CC, often gcc, builds). Each runs
# for FUZZ_SECONDS (default 30) from a seed corpus of data/, reports/, templates/ and
# tests/fixtures/; new inputs go to tests/fuzz/corpus/NAME/ in the build tree and a crash
# to tests/fuzz/crash-NAME-*, which the harness can replay: tests/fuzz/fuzz_NAME FILE.
FUZZ_NAMES = ini motor vehicle table range template report_def eng rse curve_csv
FUZZ_HARNESS_SRCS = tests/fuzz/fuzz.c tests/fuzz/fuzz.h \
	tests/fuzz/fuzz_ini.c \
	tests/fuzz/fuzz_motor.c \
	tests/fuzz/fuzz_vehicle.c \
	tests/fuzz/fuzz_table.c \
	tests/fuzz/fuzz_range.c \
	tests/fuzz/fuzz_template.c \
	tests/fuzz/fuzz_report_def.c \
	tests/fuzz/curve_fuzz.h tests/fuzz/fuzz_eng.c tests/fuzz/fuzz_rse.c tests/fuzz/fuzz_curve_csv.c
EXTRA_DIST += $(FUZZ_HARNESS_SRCS) tests/fuzz/seeds tests/lsan.supp
# what the harnesses link: the core's parsers and what they call, and the template engine
FUZZ_LIB_SRCS = src/core/status.c src/core/text.c src/core/table.c src/core/inifile.c src/core/motor.c \
	src/core/curve.c src/core/curve_eng.c src/core/curve_rse.c src/core/curve_csv.c src/core/curve_write.c \
	src/core/vehicle.c src/core/atmos.c src/core/us1976.c src/core/flight.c src/core/flight_batch.c src/core/study.c \
	src/core/flight3.c src/core/ode.c src/core/geo.c src/core/validity.c src/core/errbar.c src/core/verify.c \
	src/core/campaign.c src/core/campaign_disp.c src/core/requirements.c src/core/dispersion.c src/core/inputs.c src/core/rng.c \
	src/core/stats.c src/report/template.c tests/fuzz/fuzz.c
FUZZ_CFLAGS = -std=c11 -g -O1 -fno-omit-frame-pointer \
	-fsanitize=address,undefined -fno-sanitize-recover=all $(DEFS) -I$(top_builddir) \
	-I$(top_srcdir)/src/core -I$(top_srcdir)/src/report -I$(top_srcdir)/tests/fuzz \
	$(INIH_CFLAGS) $(EXPAT_CFLAGS) -DAP_SRCDIR='"$(abs_top_srcdir)"'
# the harnesses themselves are held to the build's warnings (clang spells them the same)
FUZZ_WARN = -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wformat=2 -Wvla
FUZZ_LINK = $(FUZZ_CC) $(FUZZ_CFLAGS) $(FUZZ_WARN) -fsanitize=fuzzer
FUZZ_LIBS = tests/fuzz/libfuzzcore.a $(INIH_LIBS) $(EXPAT_LIBS) -lpthread -lm
FUZZ_PROGS = tests/fuzz/fuzz_ini tests/fuzz/fuzz_motor tests/fuzz/fuzz_vehicle tests/fuzz/fuzz_table tests/fuzz/fuzz_range tests/fuzz/fuzz_template tests/fuzz/fuzz_report_def \
	tests/fuzz/fuzz_eng tests/fuzz/fuzz_rse tests/fuzz/fuzz_curve_csv

if HAVE_FUZZ
tests/fuzz/libfuzzcore.a: $(FUZZ_LIB_SRCS) config.h
	@$(MKDIR_P) tests/fuzz/obj
	@rm -f $@ tests/fuzz/obj/*.o
	@for s in $(FUZZ_LIB_SRCS); do \
	  o=tests/fuzz/obj/`echo $$s | tr / _ | sed 's/\.c$$/.o/'`; \
	  echo "  FUZZCC   $$s"; \
	  $(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -c `test -f $$s || echo $(srcdir)/`$$s -o $$o || exit 1; \
	done
	$(AM_V_at)$(AR) rcs $@ tests/fuzz/obj/*.o
tests/fuzz/fuzz_ini: tests/fuzz/fuzz_ini.c tests/fuzz/libfuzzcore.a
	@echo "  FUZZLD   $@"
	$(AM_V_at)$(FUZZ_LINK) `test -f tests/fuzz/fuzz_ini.c || echo $(srcdir)/`tests/fuzz/fuzz_ini.c $(FUZZ_LIBS) -o $@
tests/fuzz/fuzz_motor: tests/fuzz/fuzz_motor.c tests/fuzz/libfuzzcore.a
	@echo "  FUZZLD   $@"
	$(AM_V_at)$(FUZZ_LINK) `test -f tests/fuzz/fuzz_motor.c || echo $(srcdir)/`tests/fuzz/fuzz_motor.c $(FUZZ_LIBS) -o $@
tests/fuzz/fuzz_vehicle: tests/fuzz/fuzz_vehicle.c tests/fuzz/libfuzzcore.a
	@echo "  FUZZLD   $@"
	$(AM_V_at)$(FUZZ_LINK) `test -f tests/fuzz/fuzz_vehicle.c || echo $(srcdir)/`tests/fuzz/fuzz_vehicle.c $(FUZZ_LIBS) -o $@
tests/fuzz/fuzz_table: tests/fuzz/fuzz_table.c tests/fuzz/libfuzzcore.a
	@echo "  FUZZLD   $@"
	$(AM_V_at)$(FUZZ_LINK) `test -f tests/fuzz/fuzz_table.c || echo $(srcdir)/`tests/fuzz/fuzz_table.c $(FUZZ_LIBS) -o $@
tests/fuzz/fuzz_range: tests/fuzz/fuzz_range.c tests/fuzz/libfuzzcore.a
	@echo "  FUZZLD   $@"
	$(AM_V_at)$(FUZZ_LINK) `test -f tests/fuzz/fuzz_range.c || echo $(srcdir)/`tests/fuzz/fuzz_range.c $(FUZZ_LIBS) -o $@
tests/fuzz/fuzz_template: tests/fuzz/fuzz_template.c tests/fuzz/libfuzzcore.a
	@echo "  FUZZLD   $@"
	$(AM_V_at)$(FUZZ_LINK) `test -f tests/fuzz/fuzz_template.c || echo $(srcdir)/`tests/fuzz/fuzz_template.c $(FUZZ_LIBS) -o $@
tests/fuzz/fuzz_report_def: tests/fuzz/fuzz_report_def.c tests/fuzz/libfuzzcore.a
	@echo "  FUZZLD   $@"
	$(AM_V_at)$(FUZZ_LINK) `test -f tests/fuzz/fuzz_report_def.c || echo $(srcdir)/`tests/fuzz/fuzz_report_def.c $(FUZZ_LIBS) -o $@
tests/fuzz/fuzz_eng: tests/fuzz/fuzz_eng.c tests/fuzz/curve_fuzz.h tests/fuzz/libfuzzcore.a
	@echo "  FUZZLD   $@"
	$(AM_V_at)$(FUZZ_LINK) `test -f tests/fuzz/fuzz_eng.c || echo $(srcdir)/`tests/fuzz/fuzz_eng.c $(FUZZ_LIBS) -o $@
tests/fuzz/fuzz_rse: tests/fuzz/fuzz_rse.c tests/fuzz/curve_fuzz.h tests/fuzz/libfuzzcore.a
	@echo "  FUZZLD   $@"
	$(AM_V_at)$(FUZZ_LINK) `test -f tests/fuzz/fuzz_rse.c || echo $(srcdir)/`tests/fuzz/fuzz_rse.c $(FUZZ_LIBS) -o $@
tests/fuzz/fuzz_curve_csv: tests/fuzz/fuzz_curve_csv.c tests/fuzz/curve_fuzz.h tests/fuzz/libfuzzcore.a
	@echo "  FUZZLD   $@"
	$(AM_V_at)$(FUZZ_LINK) `test -f tests/fuzz/fuzz_curve_csv.c || echo $(srcdir)/`tests/fuzz/fuzz_curve_csv.c $(FUZZ_LIBS) -o $@

fuzz-build: $(FUZZ_PROGS)

# One run per harness (all run, then any failure fails the target); the seed folders are
# read recursively and never written.
fuzz: fuzz-build
	@secs='$(FUZZ_SECONDS)'; secs=$${secs:-30}; failed=; \
	for n in $(FUZZ_NAMES); do \
	  case $$n in \
	  ini) seeds="data reports tests/fixtures";; \
	  motor) seeds="data/motors tests/fixtures";; \
	  vehicle) seeds="data/vehicles tests/fixtures";; \
	  table) seeds="data/atmosphere data/aero tests/fixtures";; \
	  range) seeds="tests/fuzz/seeds/range";; \
	  template) seeds="templates";; \
	  report_def) seeds="reports tests/fixtures";; \
	  eng|rse|curve_csv) seeds="tests/fixtures/curves";; \
	  esac; \
	  dirs=; for s in $$seeds; do dirs="$$dirs $(srcdir)/$$s"; done; \
	  $(MKDIR_P) tests/fuzz/corpus/$$n; \
	  echo "fuzz: $$n for $$secs s"; \
	  tests/fuzz/fuzz_$$n -max_total_time=$$secs -timeout=10 -rss_limit_mb=2048 \
	    -artifact_prefix=tests/fuzz/crash-$$n- -print_final_stats=1 \
	    tests/fuzz/corpus/$$n $$dirs 2>tests/fuzz/fuzz_$$n.log || \
	    { tail -n 60 tests/fuzz/fuzz_$$n.log; echo "fuzz: $$n FAILED (log: tests/fuzz/fuzz_$$n.log)"; failed="$$failed $$n"; }; \
	  grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb)' tests/fuzz/fuzz_$$n.log || true; \
	done; \
	test -z "$$failed" || { echo "fuzz: FAILED:$$failed"; exit 1; }
else
fuzz-build fuzz:
	@echo "make fuzz: needs clang with -fsanitize=fuzzer (configure found none; set FUZZ_CC)" >&2; exit 1
endif
.PHONY: fuzz fuzz-build

# --- benchmarks (never part of make check)
EXTRA_PROGRAMS = bench/bench_flight bench/bench_atmos bench/bench_peers bench/bench_format
bench_bench_flight_SOURCES = bench/bench_flight.c bench/bench.h bench/bench_sweep.h bench/peer_model.h
bench_bench_flight_LDADD = src/report/libapreport.la src/core/libapcore.la
bench_bench_flight_CPPFLAGS = $(AM_CPPFLAGS) -DAP_SRCDIR='"$(abs_top_srcdir)"' -DAP_BUILDDIR='"$(abs_top_builddir)"'
bench_bench_atmos_SOURCES = bench/bench_atmos.c bench/bench.h
bench_bench_atmos_LDADD = src/core/libapcore.la
bench_bench_atmos_CPPFLAGS = $(AM_CPPFLAGS) -DAP_SRCDIR='"$(abs_top_srcdir)"'
bench_bench_format_SOURCES = bench/bench_format.c bench/bench.h
bench_bench_format_LDADD = src/report/libapreport.la src/core/libapcore.la
bench_bench_format_CPPFLAGS = $(AM_CPPFLAGS) -DAP_BUILDDIR='"$(abs_top_builddir)"'
# The plain-C floor always; the GSL peer only when configure found GSL (a benchmark
# dependency only: nothing else links it).
bench_bench_peers_SOURCES = bench/bench_peers.c bench/peer_model.h bench/bench.h bench/bench_sweep.h
bench_bench_peers_LDADD = src/core/libapcore.la
bench_bench_peers_CPPFLAGS = $(AM_CPPFLAGS) -DAP_SRCDIR='"$(abs_top_srcdir)"'
if HAVE_GSL
bench_bench_peers_CPPFLAGS += -DAP_HAVE_GSL=1 $(GSL_CFLAGS)
bench_bench_peers_LDADD += $(GSL_LIBS)
endif
CLEANFILES = $(EXTRA_PROGRAMS) apogee-commit.h
clean-local:
	rm -rf bench/report-out tests/*.tmp
	rm -rf tests/fuzz/obj tests/fuzz/corpus tests/fuzz/libfuzzcore.a tests/fuzz/fuzz_*.log $(FUZZ_PROGS)

bench: bench/bench_flight$(EXEEXT) bench/bench_atmos$(EXEEXT) bench/bench_peers$(EXEEXT) bench/bench_format$(EXEEXT) \
	src/apogee$(EXEEXT)
	bench/bench_flight$(EXEEXT)
	bench/bench_flight$(EXEEXT) 3dof
	top_srcdir='$(abs_top_srcdir)' top_builddir='$(abs_top_builddir)' MPIRUN='$(MPIRUN)' $(SHELL) $(srcdir)/bench/bench_disp.sh
	bench/bench_atmos$(EXEEXT)
	bench/bench_peers$(EXEEXT)
	bench/bench_format$(EXEEXT)

# The main job: the paper's report, without a display (reports/out/paper/index.html).
report: src/apogee$(EXEEXT)
	env -u DISPLAY src/apogee$(EXEEXT) report

# The paper's best flight, as a quick look.
run: src/apogee$(EXEEXT)
	src/apogee$(EXEEXT) fly

.PHONY: bench run report

# After `make install`: the installed program finds its installed data (distcheck runs this).
installcheck-local:
	$(DESTDIR)$(bindir)/apogee motors >/dev/null
	$(DESTDIR)$(bindir)/apogee fly --json | grep -q '"apogee_m": 1145'
	$(DESTDIR)$(bindir)/apogee fly --atmosphere us1976 --method dopri5 --json | grep -q '"method": "dopri5"'
	rm -rf installcheck-report
	$(DESTDIR)$(bindir)/apogee report -o installcheck-report --quiet
	test -s installcheck-report/index.html && test -s installcheck-report/report.pdf
	rm -rf installcheck-report
