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
	int check_lines; /* line numbers must rise (the reader names each line) */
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

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = ap_fuzz_file(data, size, ".ini");
	struct seen s = { 0, 0, 1 };
	struct ap_diag diag = { "" };
	enum ap_status st = ap_ini_parse(path, handler, &s, &diag);

	/* every failure names the file */
	if (st != AP_OK && strncmp(diag.msg, path, strlen(path)) != 0)
		abort();
	return 0;
}
