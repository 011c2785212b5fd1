/* fuzz_ini.c: libFuzzer harness for the INI reader (src/core/inifile.c over inih): every
 * key reaches the handler with a sane line number, and the handler's failure stops the
 * parse with "path:line: " in the message. */
#include <config.h>

#include "fuzz.h"
#include "inifile.h"

#include <stdlib.h>
#include <string.h>

struct seen {
	int keys;
	int last_line;
	int check_lines; /* 0: see lines_checkable */
};

/* Accept every key, but fail on a key named "stop" so the error path is reached too. */
static enum ap_status handler(void *user, const char *section, const char *key, const char *value,
                              int line, struct ap_diag *diag)
{
	struct seen *s = user;

	if (!section || !key || !value)
		abort();
	if (s->check_lines && (line < 1 || line < s->last_line))
		abort();
	s->last_line = line;
	s->keys++;
	if (strcmp(key, "stop") == 0)
		return ap_diag_set(diag, AP_EINVAL, "stopped at '%s'", value);
	return AP_OK;
}

/* Whether the line numbers of 'data' can be checked (yet). Not for an input with a NUL
 * byte: the reader counts a line by the '\n' that strchr finds, and strchr stops at the
 * NUL, so such a line is not counted and every later key is reported a line too early.
 * Nor for a line longer than inih's 200-byte buffer, which inih reads as several lines
 * (keys before the end of it are reported a line early, the first line's as line 0).
 * Both are issue 8 defects in src/core/inifile.c; drop this once they are fixed. */
static int lines_checkable(const uint8_t *data, size_t size)
{
	size_t i, run = 0;

	for (i = 0; i < size; i++) {
		if (data[i] == 0)
			return 0;
		run = data[i] == '\n' ? 0 : run + 1;
		if (run >= 199)
			return 0;
	}
	return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = ap_fuzz_file(data, size, ".ini");
	struct seen s = { 0, 0, lines_checkable(data, size) };
	struct ap_diag diag = { "" };
	enum ap_status st = ap_ini_parse(path, handler, &s, &diag);

	/* every failure names the file */
	if (st != AP_OK && strncmp(diag.msg, path, strlen(path)) != 0)
		abort();
	return 0;
}
