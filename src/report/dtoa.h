/* dtoa.h: doubles to text, the shortest digits that read back exactly (Ryu, Ulf Adams,
 * "Ryu: fast float-to-string conversion", PLDI 2018), printed the way printf's %g prints
 * them, so JSON and CSV keep their bytes while skipping printf and strtod. */
#ifndef AP_DTOA_H
#define AP_DTOA_H

#include <stddef.h>
#include <stdint.h>

/* Room for the longest text ap_dtoa_format writes, its NUL included:
 * "-2.2250738585072014e-308" is 24 characters. */
#define AP_DTOA_SIZE 32

/* A finite double as digits x 10^exponent: the fewest decimal digits that strtod reads
 * back as the same double (round-to-nearest-even), and of those the nearest to it (ties
 * to the even digit). 'digits' has no trailing zeros (0 for zero) and at most 17 digits;
 * 'negative' is the sign bit, so -0.0 is negative. */
struct ap_dtoa_decimal {
	uint64_t digits;
	int exponent;
	int ndigits;  /* decimal digits in 'digits', 1 for zero */
	int negative;
};

/* Decompose finite 'x' into 'd'. Infinities and NaNs are not numbers here: 'd' is then
 * set to 0 and -1 is returned; 0 otherwise. Thread-safe; the first call computes the
 * power-of-five tables (under pthread_once, about 0.1 ms) and allocates nothing. */
int ap_dtoa_decimal(double x, struct ap_dtoa_decimal *d);

/* Write 'x' to 'buf' (AP_DTOA_SIZE bytes) as printf's "%.*g" would with the precision
 * P = max(15, number of shortest digits): decimal-point form when the exponent of the
 * first digit is in [-4, P), "d.ddde+XX" (two exponent digits at least) otherwise,
 * trailing zeros dropped. For every normal double this is what trying %.15g, %.16g and
 * %.17g until strtod reads the value back prints, except at a few powers of two where
 * %.16g misses and the shortest has 16 digits (tests/check_dtoa.c); subnormals get
 * their shortest digits, not 15. Infinities and NaNs are written as glibc's printf
 * writes them ("inf", "-inf", "nan", "-nan"). Returns the length, NUL not counted. */
size_t ap_dtoa_format(char *buf, double x);

/* For tests: entry 'i' of the tables the conversion multiplies by, in 'out' (low word
 * first). 'inverse' 0: the top 125 bits of 5^i (i < 326), floor(5^i / 2^(b - 125)) where
 * b is the bit length of 5^i (5^i shifted left when b < 125); 'inverse' 1:
 * floor(2^(b - 1 + 125) / 5^i) + 1 (i < 292). Returns -1 for an 'i' out of range. */
int ap_dtoa_table_entry(int i, int inverse, uint64_t out[2]);

#endif
