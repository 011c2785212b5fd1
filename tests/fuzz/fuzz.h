/* fuzz.h: what the libFuzzer harnesses share. The loaders read files by path, so a
 * harness writes each input to one temporary file of its own (created once, rewritten per
 * input, removed at exit) and hands the loader that path. */
#ifndef AP_FUZZ_H
#define AP_FUZZ_H

#include <stddef.h>
#include <stdint.h>

/* The libFuzzer entry point every harness defines. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Write 'size' bytes of 'data' to the harness's temporary file (suffix 'suffix', e.g.
 * ".ini", fixed by the first call) and return its path. Aborts on an I/O error: a
 * harness that cannot write its input would otherwise fuzz nothing. */
const char *ap_fuzz_file(const uint8_t *data, size_t size, const char *suffix);

/* A NUL-terminated copy of 'data' (malloc'd; the caller frees it). Aborts when out of
 * memory. */
char *ap_fuzz_text(const uint8_t *data, size_t size);

#endif
