/* junit.c: JUnit XML (see junit.h). */
#include <config.h>

#include "junit.h"
#include "text.h"

#include <string.h>

static void file_put(void *f, const char *p, size_t n)
{
	fwrite(p, 1, n, f);
}

/* 's' as XML character data or an attribute value (ap_text_xml: line ends as references,
 * what XML 1.0 cannot hold as U+FFFD). */
static void xml_text(FILE *f, const char *s)
{
	ap_text_xml(s, AP_XML_ATTR, file_put, f);
}

static void counts(const struct ap_junit_case *c, size_t n, size_t *failed, size_t *skipped, double *time)
{
	size_t i;

	for (i = 0; i < n; i++) {
		*failed += c[i].failed && !c[i].skipped;
		*skipped += c[i].skipped != 0;
		*time += c[i].time_s > 0 ? c[i].time_s : 0;
	}
}

int ap_junit_write(FILE *f, const char *name, const struct ap_junit_suite *suites, size_t nsuites)
{
	size_t s, i, tests = 0, failed = 0, skipped = 0;
	double time = 0;

	for (s = 0; s < nsuites; s++) {
		tests += suites[s].n;
		counts(suites[s].cases, suites[s].n, &failed, &skipped, &time);
	}
	fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"", f);
	xml_text(f, name);
	/* junit-10.xsd gives <testsuites> no 'skipped': the suites carry theirs */
	(void)skipped;
	fprintf(f, "\" tests=\"%zu\" failures=\"%zu\" errors=\"0\" time=\"%.3f\">\n", tests, failed, time);
	for (s = 0; s < nsuites; s++) {
		const struct ap_junit_suite *u = &suites[s];
		size_t sf = 0, ss = 0;
		double st = 0;

		counts(u->cases, u->n, &sf, &ss, &st);
		fputs("  <testsuite name=\"", f);
		xml_text(f, u->name);
		fprintf(f, "\" tests=\"%zu\" failures=\"%zu\" errors=\"0\" skipped=\"%zu\" time=\"%.3f\" id=\"%zu\">\n",
		        u->n, sf, ss, st, s);
		for (i = 0; i < u->n; i++) {
			const struct ap_junit_case *c = &u->cases[i];

			fputs("    <testcase name=\"", f);
			xml_text(f, c->name);
			fputs("\" classname=\"", f);
			xml_text(f, c->classname);
			fprintf(f, "\" time=\"%.3f\"", c->time_s > 0 ? c->time_s : 0);
			if (c->skipped) {
				fputs(">\n      <skipped message=\"", f);
				xml_text(f, c->message);
				fputs("\"/>\n    </testcase>\n", f);
			} else if (c->failed) {
				fputs(">\n      <failure message=\"", f);
				xml_text(f, c->message);
				fputs("\" type=\"failure\">", f);
				xml_text(f, c->detail ? c->detail : c->message);
				fputs("</failure>\n    </testcase>\n", f);
			} else {
				fputs("/>\n", f);
			}
		}
		fputs("  </testsuite>\n", f);
	}
	fputs("</testsuites>\n", f);
	return ferror(f) ? -1 : 0;
}
