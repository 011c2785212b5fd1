/* dtoa.c: the shortest decimal digits of a double that read back exactly, by Ryu (Ulf
 * Adams, "Ryu: fast float-to-string conversion", PLDI 2018, and its reference code
 * github.com/ulfjack/ryu d2s.c, whose steps and names this follows), and their printing in
 * printf's %g style. Ryu multiplies the binary mantissa by a 125-bit approximation of
 * 5^i or 2^k / 5^i; those two tables are computed here once, exactly, with a few lines
 * of big-integer arithmetic rather than pasted as 600 lines of hexadecimal. */
#include <config.h>

#include "dtoa.h"

#include <pthread.h>
#include <string.h>

#define MANTISSA_BITS 52
#define EXPONENT_BITS 11
#define BIAS 1023
#define POW5_BITCOUNT 125     /* bits kept of 5^i */
#define POW5_INV_BITCOUNT 125 /* bits kept of 2^k / 5^i */
#define POW5_TABLE_SIZE 326     /* 5^i for i <= 325: e2 down to -1076 (subnormals) */
#define POW5_INV_TABLE_SIZE 292 /* 2^k / 5^q for q <= 290: e2 up to 969 */

static uint64_t pow5_split[POW5_TABLE_SIZE][2];         /* low word first */
static uint64_t pow5_inv_split[POW5_INV_TABLE_SIZE][2];
static pthread_once_t tables_once = PTHREAD_ONCE_INIT;

/* --- the tables, from exact integers held as 32-bit limbs, least significant first */

#define BIG_LIMBS 36 /* 1152 bits: 2^1100 and 5^325 (755 bits) fit */

static uint32_t big_limb(const uint32_t *b, int k) { return k >= 0 && k < BIG_LIMBS ? b[k] : 0; }

/* Bits [pos, pos + 32) of 'b'; 'pos' may be negative (zeros come in below bit 0). */
static uint32_t big_get32(const uint32_t *b, int pos)
{
	int k = pos >= 0 ? pos / 32 : -((31 - pos) / 32); /* floor(pos / 32) */
	uint64_t w = (uint64_t)big_limb(b, k) | (uint64_t)big_limb(b, k + 1) << 32;

	return (uint32_t)(w >> (pos - 32 * k));
}

/* floor(b / 2^s) mod 2^128 into out[0] (low) and out[1]; s < 0 shifts left. */
static void big_window(const uint32_t *b, int s, uint64_t out[2])
{
	out[0] = (uint64_t)big_get32(b, s) | (uint64_t)big_get32(b, s + 32) << 32;
	out[1] = (uint64_t)big_get32(b, s + 64) | (uint64_t)big_get32(b, s + 96) << 32;
}

static int big_bitlen(const uint32_t *b)
{
	int k, n = 0;
	uint32_t top;

	for (k = BIG_LIMBS - 1; k > 0 && b[k] == 0; k--)
		;
	for (top = b[k]; top; top >>= 1)
		n++;
	return 32 * k + n;
}

static void big_mul5(uint32_t *b)
{
	uint64_t carry = 0;
	int k;

	for (k = 0; k < BIG_LIMBS; k++) {
		carry += (uint64_t)b[k] * 5;
		b[k] = (uint32_t)carry;
		carry >>= 32;
	}
}

/* b = floor(b / 5). */
static void big_div5(uint32_t *b)
{
	uint64_t rem = 0;
	int k;

	for (k = BIG_LIMBS - 1; k >= 0; k--) {
		uint64_t cur = rem << 32 | b[k];

		b[k] = (uint32_t)(cur / 5);
		rem = cur % 5;
	}
}

/* pow5_split[i] = floor(5^i / 2^(len - 125)) with len the bit length of 5^i, and
 * pow5_inv_split[i] = floor(2^(len - 1 + 125) / 5^i) + 1. The second comes from
 * T_i = floor(2^1100 / 5^i), as floor(T_i / 2^(1100 - len + 1 - 125)): flooring twice is
 * flooring once, and T_{i+1} = floor(T_i / 5) needs only a division by 5. */
static void tables_compute(void)
{
	uint32_t p[BIG_LIMBS] = { 1 }, t[BIG_LIMBS] = { 0 };
	int i, len;

	t[1100 / 32] = UINT32_C(1) << (1100 % 32);
	for (i = 0; i < POW5_TABLE_SIZE; i++) {
		len = big_bitlen(p);
		big_window(p, len - POW5_BITCOUNT, pow5_split[i]);
		if (i < POW5_INV_TABLE_SIZE) {
			big_window(t, 1100 - (len - 1 + POW5_INV_BITCOUNT), pow5_inv_split[i]);
			if (++pow5_inv_split[i][0] == 0) /* the + 1 */
				pow5_inv_split[i][1]++;
			big_div5(t);
		}
		big_mul5(p);
	}
}

static void tables_init(void) { pthread_once(&tables_once, tables_compute); }

int ap_dtoa_table_entry(int i, int inverse, uint64_t out[2])
{
	if (i < 0 || i >= (inverse ? POW5_INV_TABLE_SIZE : POW5_TABLE_SIZE))
		return -1;
	tables_init();
	memcpy(out, inverse ? pow5_inv_split[i] : pow5_split[i], 2 * sizeof out[0]);
	return 0;
}

/* --- Ryu's steps */

/* e == 0 ? 1 : ceil(log2(5^e)), for 0 <= e <= 3528 */
static int32_t pow5bits(int32_t e) { return (int32_t)(((uint32_t)e * 1217359) >> 19) + 1; }
/* floor(log10(2^e)), for 0 <= e <= 1650 */
static uint32_t log10_pow2(int32_t e) { return ((uint32_t)e * 78913) >> 18; }
/* floor(log10(5^e)), for 0 <= e <= 2620 */
static uint32_t log10_pow5(int32_t e) { return ((uint32_t)e * 732923) >> 20; }

static int multiple_of_pow5(uint64_t v, uint32_t p)
{
	uint32_t count = 0;

	while (v % 5 == 0 && v != 0) {
		v /= 5;
		count++;
	}
	return count >= p;
}

static int multiple_of_pow2(uint64_t v, uint32_t p) { return (v & ((UINT64_C(1) << p) - 1)) == 0; }

/* floor(m * mul / 2^j), mul a 128-bit table entry, 64 <= j < 128 here. */
#if defined(__SIZEOF_INT128__) && !defined(AP_DTOA_NO_INT128)
__extension__ typedef unsigned __int128 u128;

static uint64_t mul_shift64(uint64_t m, const uint64_t *mul, int32_t j)
{
	u128 b0 = (u128)m * mul[0], b2 = (u128)m * mul[1];

	return (uint64_t)(((b0 >> 64) + b2) >> (j - 64));
}
#else
/* The product's high and low words by 32-bit halves, where the compiler has no 128 bits. */
static uint64_t umul128(uint64_t a, uint64_t b, uint64_t *hi)
{
	uint64_t alo = (uint32_t)a, ahi = a >> 32, blo = (uint32_t)b, bhi = b >> 32;
	uint64_t b00 = alo * blo, b01 = alo * bhi, b10 = ahi * blo, b11 = ahi * bhi;
	uint64_t mid1 = b10 + (b00 >> 32);        /* no overflow: (2^32-1)^2 + 2^32-1 < 2^64 */
	uint64_t mid2 = b01 + (uint32_t)mid1;

	*hi = b11 + (mid1 >> 32) + (mid2 >> 32);
	return mid2 << 32 | (uint32_t)b00;
}

static uint64_t mul_shift64(uint64_t m, const uint64_t *mul, int32_t j)
{
	uint64_t hi0, hi1, lo1, sum;
	int s = j - 64;

	umul128(m, mul[0], &hi0);
	lo1 = umul128(m, mul[1], &hi1);
	sum = hi0 + lo1;
	hi1 += sum < hi0;
	return s == 0 ? sum : (hi1 << (64 - s)) | (sum >> s);
}
#endif

/* The number of decimal digits of 'v' < 10^17, by comparisons (a chain of divisions by 10
 * costs more than the rest of the conversion). */
static int decimal_length17(uint64_t v)
{
	static const uint64_t pow10[17] = { 1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000,
		                            1000000000, UINT64_C(10000000000), UINT64_C(100000000000),
		                            UINT64_C(1000000000000), UINT64_C(10000000000000),
		                            UINT64_C(100000000000000), UINT64_C(1000000000000000),
		                            UINT64_C(10000000000000000) };
	int n = 17;

	while (n > 1 && v < pow10[n - 1])
		n--;
	return n;
}

/* Ryu's d2d: the shortest digits of m2 x 2^e2 (e2 already lowered by 2 for the bounds).
 * vr, vp, vm: the value and its upper and lower rounding bounds, scaled by 10^-e10. */
static void shortest(uint64_t m2, int32_t e2, uint32_t mm_shift, uint64_t *digits, int *exponent)
{
	int even = (m2 & 1) == 0, accept_bounds = even;
	uint64_t mv = 4 * m2, vr, vp, vm, output;
	int32_t e10, removed = 0;
	int vm_trailing_zeros = 0, vr_trailing_zeros = 0;
	unsigned last_removed = 0;

	if (e2 >= 0) {
		uint32_t q = log10_pow2(e2) - (e2 > 3);
		int32_t k = POW5_INV_BITCOUNT + pow5bits((int32_t)q) - 1;
		int32_t i = -e2 + (int32_t)q + k;

		e10 = (int32_t)q;
		vr = mul_shift64(4 * m2, pow5_inv_split[q], i);
		vp = mul_shift64(4 * m2 + 2, pow5_inv_split[q], i);
		vm = mul_shift64(4 * m2 - 1 - mm_shift, pow5_inv_split[q], i);
		if (q <= 21) {
			/* only one of mp, mv and mm can be a multiple of 5, if any */
			if (mv % 5 == 0)
				vr_trailing_zeros = multiple_of_pow5(mv, q);
			else if (accept_bounds)
				vm_trailing_zeros = multiple_of_pow5(mv - 1 - mm_shift, q);
			else
				vp -= multiple_of_pow5(mv + 2, q);
		}
	} else {
		uint32_t q = log10_pow5(-e2) - (-e2 > 1);
		int32_t i = -e2 - (int32_t)q;
		int32_t k = pow5bits(i) - POW5_BITCOUNT;
		int32_t j = (int32_t)q - k;

		e10 = (int32_t)q + e2;
		vr = mul_shift64(4 * m2, pow5_split[i], j);
		vp = mul_shift64(4 * m2 + 2, pow5_split[i], j);
		vm = mul_shift64(4 * m2 - 1 - mm_shift, pow5_split[i], j);
		if (q <= 1) {
			/* mv = 4 m2 has two trailing zero bits; mm = mv - 1 - mm_shift one iff
			 * mm_shift; mp = mv + 2 at least one */
			vr_trailing_zeros = 1;
			if (accept_bounds)
				vm_trailing_zeros = mm_shift == 1;
			else
				vp--;
		} else if (q < 63) {
			vr_trailing_zeros = multiple_of_pow2(mv, q);
		}
	}

	if (vm_trailing_zeros || vr_trailing_zeros) {
		/* the general case (about 0.7 % of doubles): the bounds or the value are exact */
		while (vp / 10 > vm / 10) {
			vm_trailing_zeros &= vm % 10 == 0;
			vr_trailing_zeros &= last_removed == 0;
			last_removed = (unsigned)(vr % 10);
			vr /= 10;
			vp /= 10;
			vm /= 10;
			removed++;
		}
		if (vm_trailing_zeros) {
			while (vm % 10 == 0) {
				vr_trailing_zeros &= last_removed == 0;
				last_removed = (unsigned)(vr % 10);
				vr /= 10;
				vp /= 10;
				vm /= 10;
				removed++;
			}
		}
		if (vr_trailing_zeros && last_removed == 5 && vr % 2 == 0)
			last_removed = 4; /* exactly ...50...0: round to even */
		output = vr + ((vr == vm && (!accept_bounds || !vm_trailing_zeros)) || last_removed >= 5);
	} else {
		int round_up = 0;

		if (vp / 100 > vm / 100) { /* two digits at a time, the usual case */
			round_up = vr % 100 >= 50;
			vr /= 100;
			vp /= 100;
			vm /= 100;
			removed += 2;
		}
		while (vp / 10 > vm / 10) {
			round_up = vr % 10 >= 5;
			vr /= 10;
			vp /= 10;
			vm /= 10;
			removed++;
		}
		output = vr + (vr == vm || round_up);
	}
	e10 += removed;
	while (output % 10 == 0) { /* 9...9 + 1 */
		output /= 10;
		e10++;
	}
	*digits = output;
	*exponent = e10;
}

int ap_dtoa_decimal(double x, struct ap_dtoa_decimal *d)
{
	uint64_t bits, mantissa;
	uint32_t exponent;

	memcpy(&bits, &x, sizeof bits);
	mantissa = bits & ((UINT64_C(1) << MANTISSA_BITS) - 1);
	exponent = (uint32_t)(bits >> MANTISSA_BITS) & ((1u << EXPONENT_BITS) - 1);
	d->negative = (int)(bits >> 63);
	d->digits = 0;
	d->exponent = 0;
	d->ndigits = 1;
	if (exponent == (1u << EXPONENT_BITS) - 1)
		return -1;
	if (exponent == 0 && mantissa == 0)
		return 0;
	tables_init();
	/* e2 two lower than the double's, so the bounds (half an ulp) are integers too */
	if (exponent == 0)
		shortest(mantissa, 1 - BIAS - MANTISSA_BITS - 2, 1, &d->digits, &d->exponent);
	else
		shortest(UINT64_C(1) << MANTISSA_BITS | mantissa, (int32_t)exponent - BIAS - MANTISSA_BITS - 2,
		         mantissa != 0 || exponent <= 1, &d->digits, &d->exponent);
	d->ndigits = decimal_length17(d->digits);
	return 0;
}

/* --- printing */

static const char digit_pairs[200] =
	"00010203040506070809101112131415161718192021222324252627282930313233343536373839"
	"40414243444546474849505152535455565758596061626364656667686970717273747576777879"
	"8081828384858687888990919293949596979899";

/* The 'n' decimal digits of 'v' into 'out', most significant first. */
static void put_digits(char *out, uint64_t v, int n)
{
	while (n >= 2) {
		memcpy(out + n - 2, digit_pairs + 2 * (v % 100), 2);
		v /= 100;
		n -= 2;
	}
	if (n)
		out[0] = (char)('0' + v);
}

static size_t put_nonfinite(char *buf, double x)
{
	uint64_t bits;
	const char *s;

	memcpy(&bits, &x, sizeof bits);
	if (bits & ((UINT64_C(1) << MANTISSA_BITS) - 1))
		s = bits >> 63 ? "-nan" : "nan";
	else
		s = bits >> 63 ? "-inf" : "inf";
	strcpy(buf, s);
	return strlen(s);
}

size_t ap_dtoa_format(char *buf, double x)
{
	struct ap_dtoa_decimal d;
	char dig[20], *p = buf;
	int n, e, prec;

	if (ap_dtoa_decimal(x, &d) != 0)
		return put_nonfinite(buf, x);
	if (d.negative)
		*p++ = '-';
	n = d.ndigits;
	put_digits(dig, d.digits, n);
	e = d.exponent + n - 1; /* the first digit's */
	prec = n > 15 ? n : 15; /* %.15g unless it takes more */
	if (e < -4 || e >= prec) {
		int ae = e < 0 ? -e : e;

		*p++ = dig[0];
		if (n > 1) {
			*p++ = '.';
			memcpy(p, dig + 1, (size_t)(n - 1));
			p += n - 1;
		}
		*p++ = 'e';
		*p++ = e < 0 ? '-' : '+';
		if (ae >= 100) {
			*p++ = (char)('0' + ae / 100);
			ae %= 100;
		}
		memcpy(p, digit_pairs + 2 * ae, 2);
		p += 2;
	} else if (e < 0) {
		memcpy(p, "0.0000", (size_t)(1 - e));
		p += 1 - e;
		memcpy(p, dig, (size_t)n);
		p += n;
	} else if (n <= e + 1) { /* an integer */
		memcpy(p, dig, (size_t)n);
		p += n;
		memset(p, '0', (size_t)(e + 1 - n));
		p += e + 1 - n;
	} else {
		memcpy(p, dig, (size_t)(e + 1));
		p += e + 1;
		*p++ = '.';
		memcpy(p, dig + e + 1, (size_t)(n - e - 1));
		p += n - e - 1;
	}
	*p = '\0';
	return (size_t)(p - buf);
}
