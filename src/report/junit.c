/* junit.c: JUnit XML (see junit.h). */
#include <config.h>

#include "junit.h"

#include <stdint.h>
#include <string.h>

/* 's' as XML character data or an attribute value: &<>"' escaped, the characters XML 1.0
 * cannot hold (controls other than tab, newline and carriage return, malformed UTF-8)
 * replaced by U+FFFD. */
static void xml_text(FILE *f, const char *s)
{
	const unsigned char *p = (const unsigned char *)(s ? s : "");

	while (*p) {
		unsigned char c = *p;
		size_t len = 0, i;

		if (c < 0x80) {
			switch (c) {
			case '&': fputs("&amp;", f); break;
			case '<': fputs("&lt;", f); break;
			case '>': fputs("&gt;", f); break;
			case '"': fputs("&quot;", f); break;
			case '\'': fputs("&apos;", f); break;
			case '\t': fputs("&#9;", f); break;
			case '\n': fputs("&#10;", f); break;
			case '\r': fputs("&#13;", f); break;
			default:
				if (c < 0x20 || c == 0x7f)
					fputs("\xef\xbf\xbd", f);
				else
					fputc(c, f);
			}
			p++;
			continue;
		}
		if (c >= 0xc2 && c <= 0xdf)
			len = 2;
		else if (c >= 0xe0 && c <= 0xef)
			len = 3;
		else if (c >= 0xf0 && c <= 0xf4)
			len = 4;
		for (i = 1; i < len; i++)
			if ((p[i] & 0xc0) != 0x80)
				break;
		if (len == 0 || i < len ||
		    (len == 3 && c == 0xe0 && p[1] < 0xa0) ||        /* overlong */
		    (len == 3 && c == 0xed && p[1] >= 0xa0) ||       /* a surrogate */
		    (len == 3 && c == 0xef && p[1] == 0xbf && p[2] >= 0xbe) || /* U+FFFE, U+FFFF */
		    (len == 4 && c == 0xf0 && p[1] < 0x90) ||        /* overlong */
		    (len == 4 && c == 0xf4 && p[1] >= 0x90)) {       /* beyond U+10FFFF */
			fputs("\xef\xbf\xbd", f);
			p++;
			while ((*p & 0xc0) == 0x80)
				p++;
			continue;
		}
		fwrite(p, 1, len, f);
		p += len;
	}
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
