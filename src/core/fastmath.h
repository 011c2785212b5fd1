/* fastmath.h: small numerical kernels for the integrators' hot paths, where a libm call
 * costs more than the work it serves. */
#ifndef AP_FASTMATH_H
#define AP_FASTMATH_H

#include <stdint.h>
#include <string.h>

/* x^(-1/5) for a positive normal x, to a relative 1e-11 (a step-size controller's factor
 * err^(-1/5), where exp(-0.2 log(err)) would cost two libm calls a step). x = m 2^e with
 * m in [1, 2) and e = 5q + r: x^(-1/5) = m^(-1/5) 2^(-r/5) 2^(-q); m^(-1/5) from the chord
 * through its ends (within 1.5 %) and three Newton steps on y^-5 = m (each takes a
 * relative error e to about 3 e^2: 1.5e-2, 6e-4, 1e-6, 4e-12). */
static inline double ap_pow_m02(double x)
{
	static const double two_r[5] = { 1.0, 0.8705505632961241, 0.7578582832551990, 0.6597539553864471,
		                         0.5743491774985175 };
	uint64_t b, bs;
	double m, y, scale;
	int e, q, r;

	memcpy(&b, &x, sizeof b);
	e = (int)((b >> 52) & 0x7ff) - 1023;
	b = (b & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;
	memcpy(&m, &b, sizeof m);
	q = e >= 0 ? e / 5 : -((4 - e) / 5);
	r = e - 5 * q;
	y = 1.0 - 0.12944943670387588 * (m - 1.0);
	y = y * (6.0 - m * (y * y) * (y * y) * y) * 0.2;
	y = y * (6.0 - m * (y * y) * (y * y) * y) * 0.2;
	y = y * (6.0 - m * (y * y) * (y * y) * y) * 0.2;
	bs = (uint64_t)(1023 - q) << 52;
	memcpy(&scale, &bs, sizeof scale);
	return y * two_r[r] * scale;
}

#endif
