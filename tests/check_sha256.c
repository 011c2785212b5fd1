/* check_sha256.c: SHA-256 (src/report/sha256.c) against the examples NIST publishes for
 * FIPS 180-4 (csrc.nist.gov, "Examples with intermediate values": SHA256.pdf, and the
 * one-million-'a' message of FIPS 180-2 appendix B.3), fed whole and in pieces of every
 * size across a block boundary, and through a file. */
#include <config.h>

#include <string.h>
#include <unistd.h>

#include "sha256.h"
#include "testutil.h"

static const char ABC[] = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
static const char EMPTY[] = "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855";
static const char MSG448[] = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
static const char MSG448_HASH[] = "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1";
static const char MSG896[] = "abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopq"
                             "klmnopqrlmnopqrsmnopqrstnopqrstu";
static const char MSG896_HASH[] = "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1";
static const char MILLION_A[] = "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0";

static void hex_of(const struct ap_sha256 *s0, char hex[AP_SHA256_HEX])
{
	struct ap_sha256 s = *s0;
	unsigned char d[AP_SHA256_BYTES];
	size_t i;

	ap_sha256_final(&s, d);
	for (i = 0; i < AP_SHA256_BYTES; i++)
		snprintf(hex + 2 * i, 3, "%02x", d[i]);
}

START_TEST(test_nist_short)
{
	char hex[AP_SHA256_HEX];

	ap_sha256_hex("abc", 3, hex);
	ck_assert_str_eq(hex, ABC);
	ap_sha256_hex(NULL, 0, hex);
	ck_assert_str_eq(hex, EMPTY);
	ap_sha256_hex(MSG448, strlen(MSG448), hex);
	ck_assert_uint_eq(strlen(MSG448) * 8, 448);
	ck_assert_str_eq(hex, MSG448_HASH);
	ap_sha256_hex(MSG896, strlen(MSG896), hex);
	ck_assert_uint_eq(strlen(MSG896) * 8, 896);
	ck_assert_str_eq(hex, MSG896_HASH);
}
END_TEST

/* One million 'a', in uneven pieces (1000 of 1000 would only ever fill whole blocks). */
START_TEST(test_nist_million)
{
	static char a[1000003];
	struct ap_sha256 s;
	char hex[AP_SHA256_HEX];
	size_t done = 0, piece = 1;

	memset(a, 'a', sizeof a);
	ap_sha256_hex(a, 1000000, hex);
	ck_assert_str_eq(hex, MILLION_A);
	ap_sha256_init(&s);
	while (done < 1000000) {
		size_t n = piece < 1000000 - done ? piece : 1000000 - done;

		ap_sha256_update(&s, a, n);
		done += n;
		piece = piece * 7 % 1013 + 1;
	}
	hex_of(&s, hex);
	ck_assert_str_eq(hex, MILLION_A);
}
END_TEST

/* The 896-bit message split at every point (pieces across the 64-byte block boundary and
 * the 56-byte padding boundary) hashes as it does whole. */
START_TEST(test_split)
{
	size_t n = strlen(MSG896), k, j;
	char hex[AP_SHA256_HEX];
	struct ap_sha256 s;

	for (k = 0; k <= n; k++)
		for (j = k; j <= n; j += 5) {
			ap_sha256_init(&s);
			ap_sha256_update(&s, MSG896, k);
			ap_sha256_update(&s, MSG896 + k, j - k);
			ap_sha256_update(&s, NULL, 0);
			ap_sha256_update(&s, MSG896 + j, n - j);
			hex_of(&s, hex);
			ck_assert_msg(strcmp(hex, MSG896_HASH) == 0, "split at %zu and %zu: %s", k, j, hex);
		}
}
END_TEST

START_TEST(test_file)
{
	char path[64], hex[AP_SHA256_HEX];
	struct ap_diag d = { "" };
	FILE *f;

	snprintf(path, sizeof path, "check_sha256-%ld.tmp", (long)getpid());
	f = fopen(path, "wb");
	ck_assert_ptr_nonnull(f);
	fputs(MSG448, f);
	fclose(f);
	ck_assert_int_eq(ap_sha256_file(path, hex, &d), AP_OK);
	ck_assert_str_eq(hex, MSG448_HASH);
	remove(path);
	ck_assert_int_eq(ap_sha256_file(path, hex, &d), AP_EIO);
	ck_assert_str_eq(hex, "");
	ck_assert_msg(strstr(d.msg, path) != NULL, "the error names the file: %s", d.msg);
}
END_TEST

static Suite *sha256_suite(void)
{
	Suite *s = suite_create("sha256");
	TCase *core = tcase_create("Core"), *limits = tcase_create("Limits");

	tcase_add_test(core, test_nist_short);
	tcase_add_test(core, test_nist_million);
	tcase_add_test(limits, test_split);
	tcase_add_test(limits, test_file);
	suite_add_tcase(s, core);
	suite_add_tcase(s, limits);
	return s;
}

int main(void)
{
	return tu_run(sha256_suite());
}
