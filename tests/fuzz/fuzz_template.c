/* fuzz_template.c: libFuzzer harness for the report's template engine (ap_tpl_render).
 * The data holds every name the shipped template (templates/report.html) uses, so fuzzed
 * variants of it render deep instead of stopping at the first undefined name: a name
 * opened as a section and never printed is a one-item list, every other name a string
 * with markup in it (which must come out escaped). */
#include <config.h>

#include "fuzz.h"
#include "template.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static struct ap_tpl *fuzz_data;

/* The names the template 'text' uses, printed ones and sections, at most 'max' each. */
struct names {
	char key[256][64];
	char kind[256];
	size_t n;
};

static void scan_names(const char *text, struct names *nm)
{
	const char *p = text;

	nm->n = 0;
	while ((p = strstr(p, "{{")) != NULL && nm->n < sizeof nm->kind) {
		size_t n = 0;
		char kind;

		p += 2;
		kind = (*p == '#' || *p == '^' || *p == '{' || *p == '/' || *p == '!') ? *p++ : 0;
		while (*p == ' ')
			p++;
		while ((isalnum((unsigned char)*p) || *p == '_') && n + 1 < sizeof nm->key[0])
			nm->key[nm->n][n++] = *p++;
		nm->key[nm->n][n] = '\0';
		if (n && kind != '/' && kind != '!')
			nm->kind[nm->n++] = kind == '{' ? 0 : kind;
	}
}

/* Whether 'key' is printed anywhere, or opened as a section before entry 'before'. */
static int printed_or_seen(const struct names *nm, const char *key, size_t before)
{
	size_t i;

	for (i = 0; i < nm->n; i++)
		if ((nm->kind[i] == 0 || i < before) && strcmp(nm->key[i], key) == 0)
			return 1;
	return 0;
}

/* Printed names become strings with markup; names only ever opened as sections become
 * one-item lists (one item, not two: nested sections of the same list would otherwise
 * multiply the output by two per level). */
static void add_names(struct ap_tpl *out, const struct names *nm)
{
	size_t i;

	for (i = 0; i < nm->n; i++) {
		if (nm->kind[i] == 0)
			ap_tpl_set(out, nm->key[i], "<%s> & \"'", nm->key[i]);
		else if (!printed_or_seen(nm, nm->key[i], i))
			ap_tpl_add(out, nm->key[i]);
	}
}

static char *read_template(void)
{
	FILE *f = fopen(AP_SRCDIR "/templates/report.html", "rb");
	char *s;
	long n;

	if (!f)
		return NULL;
	fseek(f, 0, SEEK_END);
	n = ftell(f);
	rewind(f);
	s = malloc((size_t)n + 1);
	if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
		free(s);
		s = NULL;
	}
	if (s)
		s[n] = '\0';
	fclose(f);
	return s;
}

int LLVMFuzzerInitialize(int *argc, char ***argv);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
	char *text = read_template();

	(void)argc, (void)argv;
	fuzz_data = ap_tpl_new();
	if (!fuzz_data)
		abort();
	if (text) {
		static struct names nm;

		scan_names(text, &nm);
		add_names(fuzz_data, &nm);
		free(text);
	}
	return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *text = ap_fuzz_text(data, size);
	struct ap_diag diag = { "" };
	struct ap_buf out;

	ap_buf_init(&out);
	(void)ap_tpl_render(text, "fuzz.html", fuzz_data, &out, &diag);
	ap_buf_free(&out);
	free(text);
	return 0;
}
