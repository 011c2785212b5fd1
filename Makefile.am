# Makefile.am for apogee: one non-recursive makefile for the libraries, the CLI, the
# data it installs, the tests (make check) and the benchmarks (make bench).
ACLOCAL_AMFLAGS = -I m4
AM_CFLAGS = -std=c11 $(WARN_CFLAGS)
AM_CPPFLAGS = -I$(top_srcdir)/src/core -I$(top_srcdir)/src/report

# --- the core library: physics, integrators, studies, data loading (no drawing, no printing)
noinst_LTLIBRARIES = src/core/libapcore.la src/report/libapreport.la
src_core_libapcore_la_SOURCES = \
	src/core/status.c src/core/status.h \
	src/core/text.c src/core/text.h \
	src/core/model.h \
	src/core/table.c src/core/table.h \
	src/core/inifile.c src/core/inifile.h \
	src/core/motor.c src/core/motor.h \
	src/core/vehicle.c src/core/vehicle.h \
	src/core/atmos.c src/core/atmos.h \
	src/core/us1976.c \
	src/core/flight.c src/core/flight.h \
	src/core/study.c src/core/study.h \
	src/core/campaign.c src/core/campaign.h
# The core never reads errno after a math function, so sqrt and friends need not set it.
src_core_libapcore_la_CFLAGS = $(AM_CFLAGS) $(INIH_CFLAGS) -fno-math-errno -fno-trapping-math
src_core_libapcore_la_LIBADD = $(INIH_LIBS)

# --- the report library: machine-readable writers now, charts and the HTML report later
src_report_libapreport_la_SOURCES = \
	src/report/export.c src/report/export.h \
	src/report/atomic.c src/report/atomic.h \
	src/report/ticks.c src/report/ticks.h \
	src/report/chart.c src/report/chart.h \
	src/report/figure.c src/report/figure.h \
	src/report/figures.c src/report/figures.h \
	src/report/reference.c src/report/reference.h \
	src/report/template.c src/report/template.h \
	src/report/report.c src/report/report.h \
	src/report/report_io.c src/report/report_io.h \
	src/report/report_sections.c src/report/report_sections.h \
	src/report/report_html.c src/report/report_html.h \
	src/report/report_pdf.c src/report/report_pdf.h
src_report_libapreport_la_CFLAGS = $(AM_CFLAGS) $(CAIRO_CFLAGS) $(PNG_CFLAGS)
src_report_libapreport_la_LIBADD = src/core/libapcore.la $(CAIRO_LIBS) $(PNG_LIBS) -lm

# --- the CLI: parses, wires, prints
bin_PROGRAMS = src/apogee
src_apogee_SOURCES = \
	src/cli/apogee.c src/cli/cli.h \
	src/cli/common.c \
	src/cli/cmd_motors.c \
	src/cli/cmd_fly.c \
	src/cli/cmd_sweep.c \
	src/cli/cmd_converge.c \
	src/cli/cmd_interactive.c \
	src/cli/cmd_report.c
src_apogee_CPPFLAGS = $(AM_CPPFLAGS) \
	-DAP_SRCDIR='"$(abs_top_srcdir)"' -DAP_BUILDDIR='"$(abs_top_builddir)"' \
	-DAP_PKGDATADIR='"$(pkgdatadir)"'
src_apogee_LDADD = src/report/libapreport.la src/core/libapcore.la

# --- installed data: $(pkgdatadir)/data/...
nobase_dist_pkgdata_DATA = \
	data/motors/orion-50s-xl.ini \
	data/motors/orion-50-xl.ini \
	data/motors/orion-38.ini \
	data/vehicles/pegasus-xl.ini \
	data/atmosphere/paper.csv \
	data/atmosphere/us1976-upper.csv \
	data/atmosphere/us1976-molecular-weight.csv \
	data/aero/v2.csv \
	data/reference/paper.ini \
	reports/paper.ini \
	templates/report.html \
	templates/report.css

EXTRA_DIST = bootstrap README.md .ci/run

# --- tests
TEST_LIBS = src/report/libapreport.la src/core/libapcore.la $(CHECK_LIBS)
check_PROGRAMS = \
	tests/check_table \
	tests/check_vehicle \
	tests/check_flight \
	tests/check_paper \
	tests/check_study \
	tests/check_ticks \
	tests/check_chart \
	tests/check_figures \
	tests/check_template \
	tests/check_verify
tests_check_table_SOURCES = tests/check_table.c tests/testutil.h
tests_check_table_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_table_LDADD = $(TEST_LIBS)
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
tests_check_template_SOURCES = tests/check_template.c tests/testutil.h
tests_check_template_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_template_LDADD = $(TEST_LIBS)
tests_check_verify_SOURCES = tests/check_verify.c tests/testutil.h
tests_check_verify_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
tests_check_verify_LDADD = $(TEST_LIBS)

SHELL_TESTS = \
	tests/cli-commands.sh \
	tests/cli-errors.sh \
	tests/cli-options.sh \
	tests/cli-outputs.sh \
	tests/cli-limits.sh \
	tests/report.sh \
	tests/report-methods.sh \
	tests/report-layout.sh \
	tests/report-css.sh
TESTS = $(check_PROGRAMS) $(SHELL_TESTS)
AM_TESTS_ENVIRONMENT = \
	top_srcdir='$(abs_top_srcdir)'; top_builddir='$(abs_top_builddir)'; \
	export top_srcdir top_builddir; \
	CK_DEFAULT_TIMEOUT=600; export CK_DEFAULT_TIMEOUT;
EXTRA_DIST += $(SHELL_TESTS) tests/lib.sh tests/report-layout.js tests/fixtures

# --- benchmarks (never part of make check)
EXTRA_PROGRAMS = bench/bench_flight
bench_bench_flight_SOURCES = bench/bench_flight.c
bench_bench_flight_LDADD = src/report/libapreport.la src/core/libapcore.la
bench_bench_flight_CPPFLAGS = $(AM_CPPFLAGS) -DAP_SRCDIR='"$(abs_top_srcdir)"' -DAP_BUILDDIR='"$(abs_top_builddir)"'
CLEANFILES = $(EXTRA_PROGRAMS)
clean-local:
	rm -rf bench/report-out tests/*.tmp

bench: bench/bench_flight$(EXEEXT) src/apogee$(EXEEXT)
	bench/bench_flight$(EXEEXT)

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
