/* junit.h: JUnit XML, the test-report schema CI systems read (Jenkins' junit-10.xsd /
 * the Ant JUnit format): <testsuites> holding one <testsuite> per group (requirements,
 * verification checks) and one <testcase> per check, a failing one with a <failure
 * message="..."> whose text says what was required and achieved. Text is XML-escaped;
 * characters XML 1.0 cannot hold are replaced by U+FFFD. No timestamps (the file is
 * byte-reproducible). */
#ifndef AP_JUNIT_H
#define AP_JUNIT_H

#include <stddef.h>
#include <stdio.h>

struct ap_junit_case {
	const char *classname;  /* e.g. "apogee.requirements" */
	const char *name;       /* e.g. "R-001 apogee_m >= 1000e3" */
	double time_s;          /* seconds spent (0 when not measured) */
	int failed;             /* 1: a <failure> */
	int skipped;            /* 1: a <skipped/> (e.g. a statistic without a dispersion) */
	const char *message;    /* the failure's or skip's one-line message (may be NULL) */
	const char *detail;     /* the failure's text (may be NULL) */
};

struct ap_junit_suite {
	const char *name;       /* e.g. "requirements" */
	const struct ap_junit_case *cases;
	size_t n;
};

/* Write the document: <?xml ...?>, <testsuites name=... tests= failures= errors="0" time=...> and each suite. Returns 0, or -1 when writing failed (ferror). */
int ap_junit_write(FILE *f, const char *name, const struct ap_junit_suite *suites, size_t nsuites);

#endif
