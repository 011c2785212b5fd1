/* rng.c: the dispersion's random numbers: the Philox4x32-10 block (Random123's algorithm),
 * uniforms keyed by (seed, sample, input name, k), the normal quantile (AS 241) and
 * distribution, and the deviation distributions drawn by inversion of one uniform. */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rng.h"

#define PHILOX_M0 0xD2511F53u
#define PHILOX_M1 0xCD9E8D57u
#define PHILOX_W0 0x9E3779B9u /* golden ratio */
#define PHILOX_W1 0xBB67AE85u /* sqrt(3) - 1 */

static void philox_round(uint32_t c[4], const uint32_t k[2])
{
	uint64_t p0 = (uint64_t)PHILOX_M0 * c[0], p1 = (uint64_t)PHILOX_M1 * c[2];
	uint32_t hi0 = (uint32_t)(p0 >> 32), lo0 = (uint32_t)p0;
	uint32_t hi1 = (uint32_t)(p1 >> 32), lo1 = (uint32_t)p1;

	c[0] = hi1 ^ c[1] ^ k[0];
	c[1] = lo1;
	c[2] = hi0 ^ c[3] ^ k[1];
	c[3] = lo0;
}

/* Ten rounds, the key bumped by the Weyl constants between rounds (Random123's order: the
 * first round uses the key as given). */
void ap_philox4x32_10(const uint32_t ctr[4], const uint32_t key[2], uint32_t out[4])
{
	uint32_t c[4] = { ctr[0], ctr[1], ctr[2], ctr[3] }, k[2] = { key[0], key[1] };

	for (int r = 0; r < 10; r++) {
		if (r > 0) {
			k[0] += PHILOX_W0;
			k[1] += PHILOX_W1;
		}
		philox_round(c, k);
	}
	memcpy(out, c, sizeof c);
}

uint64_t ap_rng_name_hash(const char *s)
{
	uint64_t h = 0xcbf29ce484222325u; /* the FNV-1a 64-bit offset basis */

	for (; *s; s++) {
		h ^= (unsigned char)*s;
		h *= 0x100000001b3u; /* the FNV 64-bit prime */
	}
	return h;
}

/* The counter is (sample low, sample high, name_hash folded to 32 bits, k); the key is
 * the seed's halves. x's top 52 bits m give (m + 1/2) 2^-52 = (2m + 1) 2^-53, exact in a
 * double and strictly inside (0, 1). Not 53 bits: (m + 1/2) 2^-53 needs 54 significant
 * bits, and the top one, (2^53 - 1/2) 2^-53, rounds to 1. */
double ap_rng_uniform(uint64_t seed, uint64_t sample, uint64_t name_hash, uint32_t k)
{
	uint32_t key[2] = { (uint32_t)seed, (uint32_t)(seed >> 32) };
	uint32_t ctr[4] = { (uint32_t)sample, (uint32_t)(sample >> 32),
	                    (uint32_t)name_hash ^ (uint32_t)(name_hash >> 32), k };
	uint32_t out[4];
	uint64_t x;

	ap_philox4x32_10(ctr, key, out);
	x = (uint64_t)out[0] | (uint64_t)out[1] << 32;
	return ((double)(x >> 12) + 0.5) * 0x1p-52;
}

static double poly7(const double *c, double x)
{
	double s = c[7];

	for (int i = 6; i >= 0; i--)
		s = s * x + c[i];
	return s;
}

/* Wichura, "Algorithm AS 241: The percentage points of the normal distribution", Applied
 * Statistics 37 (1988) 477-484: PPND16, about 1e-16 relative. */
double ap_norm_quantile(double p)
{
	static const double a[8] = {
		3.3871328727963666080e0, 1.3314166789178437745e+2, 1.9715909503065514427e+3,
		1.3731693765509461125e+4, 4.5921953931549871457e+4, 6.7265770927008700853e+4,
		3.3430575583588128105e+4, 2.5090809287301226727e+3 };
	static const double b[8] = {
		1.0, 4.2313330701600911252e+1, 6.8718700749205790830e+2, 5.3941960214247511077e+3,
		2.1213794301586595867e+4, 3.9307895800092710610e+4, 2.8729085735721942674e+4,
		5.2264952788528545610e+3 };
	static const double c[8] = {
		1.42343711074968357734e0, 4.63033784615654529590e0, 5.76949722146069140550e0,
		3.64784832476320460504e0, 1.27045825245236838258e0, 2.41780725177450611770e-1,
		2.27238449892691845833e-2, 7.74545014278341407640e-4 };
	static const double d[8] = {
		1.0, 2.05319162663775882187e0, 1.67638483018380384940e0, 6.89767334985100004550e-1,
		1.48103976427480074590e-1, 1.51986665636164571966e-2, 5.47593808499534494600e-4,
		1.05075007164441684324e-9 };
	static const double e[8] = {
		6.65790464350110377720e0, 5.46378491116411436990e0, 1.78482653991729133580e0,
		2.96560571828504891230e-1, 2.65321895265761230930e-2, 1.24266094738807843860e-3,
		2.71155556874348757815e-5, 2.01033439929228813265e-7 };
	static const double f[8] = {
		1.0, 5.99832206555887937690e-1, 1.36929880922735805310e-1, 1.48753612908506148525e-2,
		7.86869131145613259100e-4, 1.84631831751005468180e-5, 1.42151175831644588870e-7,
		2.04426310338993978564e-15 };
	double q, r, x;

	if (!(p >= 0 && p <= 1))
		return NAN;
	if (p == 0)
		return -INFINITY;
	if (p == 1)
		return INFINITY;
	q = p - 0.5;
	if (fabs(q) <= 0.425) {
		r = 0.180625 - q * q;
		return q * poly7(a, r) / poly7(b, r);
	}
	r = sqrt(-log(q < 0 ? p : 1 - p)); /* 1 - p is exact for p >= 0.5 */
	if (r <= 5) {
		r -= 1.6;
		x = poly7(c, r) / poly7(d, r);
	} else {
		r -= 5;
		x = poly7(e, r) / poly7(f, r);
	}
	return q < 0 ? -x : x;
}

double ap_norm_cdf(double x)
{
	return 0.5 * erfc(-x * M_SQRT1_2);
}

static double norm_pdf(double x)
{
	return exp(-0.5 * x * x) / sqrt(2 * M_PI);
}

/* Z = Phi(b) - Phi(a), from the side whose tail keeps the digits. */
static double norm_mass(double a, double b)
{
	return a > 0 ? ap_norm_cdf(-a) - ap_norm_cdf(-b) : ap_norm_cdf(b) - ap_norm_cdf(a);
}

/* The standard normal cut to [a, b] at 'u': inverted in the lower half, where Phi keeps
 * its digits, so an interval in the upper tail is mirrored. */
static double truncnorm_std(double a, double b, double u)
{
	double pa, pb, z;

	if (a > 0)
		return -truncnorm_std(-b, -a, 1 - u);
	if (u <= 0)
		return a;
	if (u >= 1)
		return b;
	pa = ap_norm_cdf(a);
	pb = ap_norm_cdf(b);
	z = ap_norm_quantile(pa + u * (pb - pa));
	return z < a ? a : z > b ? b : z;
}

double ap_dist_quantile(const struct ap_dist *d, double u)
{
	double w, fc;

	switch (d->kind) {
	case AP_DIST_NORMAL:
		return d->sd * ap_norm_quantile(u);
	case AP_DIST_TRUNCNORMAL:
		return d->sd * truncnorm_std(d->lo / d->sd, d->hi / d->sd, u);
	case AP_DIST_UNIFORM:
		return d->lo + u * (d->hi - d->lo);
	case AP_DIST_TRIANGULAR:
		w = d->hi - d->lo;
		fc = (d->mode - d->lo) / w;
		if (u <= fc)
			return d->lo + sqrt(u * w * (d->mode - d->lo));
		return d->hi - sqrt((1 - u) * w * (d->hi - d->mode));
	}
	return NAN;
}

double ap_dist_draw(const struct ap_dist *d, uint64_t seed, uint64_t sample, uint64_t name_hash)
{
	return ap_dist_quantile(d, ap_rng_uniform(seed, sample, name_hash, 0));
}

double ap_dist_mean(const struct ap_dist *d)
{
	double a, b;

	switch (d->kind) {
	case AP_DIST_NORMAL:
		return 0;
	case AP_DIST_TRUNCNORMAL:
		a = d->lo / d->sd;
		b = d->hi / d->sd;
		return d->sd * (norm_pdf(a) - norm_pdf(b)) / norm_mass(a, b);
	case AP_DIST_UNIFORM:
		return 0.5 * (d->lo + d->hi);
	case AP_DIST_TRIANGULAR:
		return (d->lo + d->mode + d->hi) / 3;
	}
	return NAN;
}

double ap_dist_sd(const struct ap_dist *d)
{
	double a, b, z, m, lo = d->lo, c = d->mode, hi = d->hi;

	switch (d->kind) {
	case AP_DIST_NORMAL:
		return d->sd;
	case AP_DIST_TRUNCNORMAL:
		a = lo / d->sd;
		b = hi / d->sd;
		z = norm_mass(a, b);
		m = (norm_pdf(a) - norm_pdf(b)) / z;
		return d->sd * sqrt(1 + (a * norm_pdf(a) - b * norm_pdf(b)) / z - m * m);
	case AP_DIST_UNIFORM:
		return (hi - lo) / sqrt(12);
	case AP_DIST_TRIANGULAR:
		return sqrt((lo * lo + c * c + hi * hi - lo * c - lo * hi - c * hi) / 18);
	}
	return NAN;
}

static const char dist_forms[] = "'normal SD', 'truncnormal SD LO HI', 'uniform LO HI' or "
                                 "'triangular LO MODE HI' (finite numbers, SD > 0, LO < HI, "
                                 "LO <= MODE <= HI)";

/* Split 'text' into at most 'max' blank-separated words, copied into 'buf' ('size'
 * bytes). Returns the count, or max + 1 if there are more words or 'text' is too long. */
static size_t split_words(const char *text, char *buf, size_t size, char **w, size_t max)
{
	size_t n = 0, len = strlen(text);

	if (len >= size)
		return max + 1;
	memcpy(buf, text, len + 1);
	for (char *p = buf;;) {
		p += strspn(p, " \t\r\n");
		if (*p == '\0')
			return n;
		if (n == max)
			return max + 1;
		w[n++] = p;
		p += strcspn(p, " \t\r\n");
		if (*p)
			*p++ = '\0';
	}
}

enum ap_status ap_dist_parse(struct ap_dist *d, const char *text, struct ap_diag *diag)
{
	static const struct { const char *name; enum ap_dist_kind kind; size_t nargs; } kinds[] = {
		{ "normal", AP_DIST_NORMAL, 1 }, { "truncnormal", AP_DIST_TRUNCNORMAL, 3 },
		{ "uniform", AP_DIST_UNIFORM, 2 }, { "triangular", AP_DIST_TRIANGULAR, 3 },
	};
	char buf[256], *w[5];
	double v[3];
	size_t n = split_words(text ? text : "", buf, sizeof buf, w, 5), i, k;
	struct ap_dist r = { AP_DIST_NORMAL, 0, 0, 0, 0 };

	for (k = 0; n > 0 && n <= 5 && k < sizeof kinds / sizeof kinds[0]; k++)
		if (strcmp(w[0], kinds[k].name) == 0)
			break;
	if (n == 0 || n > 5 || k == sizeof kinds / sizeof kinds[0] || n != kinds[k].nargs + 1)
		goto bad;
	for (i = 1; i < n; i++)
		if (ap_parse_double(w[i], &v[i - 1]) != 0)
			goto bad;
	r.kind = kinds[k].kind;
	switch (r.kind) {
	case AP_DIST_NORMAL:
		r.sd = v[0];
		break;
	case AP_DIST_TRUNCNORMAL:
		r.sd = v[0], r.lo = v[1], r.hi = v[2];
		break;
	case AP_DIST_UNIFORM:
		r.lo = v[0], r.hi = v[1];
		break;
	case AP_DIST_TRIANGULAR:
		r.lo = v[0], r.mode = v[1], r.hi = v[2];
		break;
	}
	if ((r.kind == AP_DIST_NORMAL || r.kind == AP_DIST_TRUNCNORMAL) && !(r.sd > 0))
		goto bad;
	if (r.kind != AP_DIST_NORMAL && !(r.lo < r.hi))
		goto bad;
	if (r.kind == AP_DIST_TRIANGULAR && !(r.lo <= r.mode && r.mode <= r.hi))
		goto bad;
	/* An interval so far in a tail that Phi holds no mass there cannot be drawn from. */
	if (r.kind == AP_DIST_TRUNCNORMAL && !(norm_mass(r.lo / r.sd, r.hi / r.sd) > DBL_MIN))
		return ap_diag_set(diag, AP_EINVAL, "distribution '%.200s': [LO, HI] holds no "
		                   "probability of the normal with SD %g", text, r.sd);
	*d = r;
	return AP_OK;
bad:
	return ap_diag_set(diag, AP_EINVAL, "distribution '%.200s': expected %s", text ? text : "",
	                   dist_forms);
}
