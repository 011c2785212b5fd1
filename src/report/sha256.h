/* sha256.h: SHA-256 (FIPS 180-4), for the report's manifest of the files it read. No
 * library apogee already links offers it (cairo, libpng, zlib, expat and inih have none),
 * and it is a page of code, so it is written here and tested against NIST's examples. */
#ifndef AP_SHA256_H
#define AP_SHA256_H

#include <stddef.h>
#include <stdint.h>

#include "status.h"

#define AP_SHA256_BYTES 32
#define AP_SHA256_HEX (2 * AP_SHA256_BYTES + 1) /* 64 lower-case hex digits and a NUL */

struct ap_sha256 {
	uint32_t h[8];          /* the hash value so far */
	uint64_t bytes;         /* the message's length so far */
	unsigned char block[64];/* the pending partial block */
	size_t fill;            /* its bytes */
};

void ap_sha256_init(struct ap_sha256 *s);

/* Add 'n' bytes of 'p' (NULL is fine when 'n' is 0) to the message. */
void ap_sha256_update(struct ap_sha256 *s, const void *p, size_t n);

/* The digest of the message into 'out'; 's' must be initialised again for another. */
void ap_sha256_final(struct ap_sha256 *s, unsigned char out[AP_SHA256_BYTES]);

/* The digest of 'n' bytes of 'p' as 64 lower-case hex digits into 'hex'. This function
 * can't fail. */
void ap_sha256_hex(const void *p, size_t n, char hex[AP_SHA256_HEX]);

/* The digest of the file 'path' as hex into 'hex'. AP_EIO naming the file and the
 * reason when it cannot be read ('hex' is then ""). */
enum ap_status ap_sha256_file(const char *path, char hex[AP_SHA256_HEX], struct ap_diag *diag);

#endif
