/* ode.c: the generic integrators of ode.h. */
#include <config.h>

#include <math.h>
#include <string.h>

#include "dopri5.h"
#include "fastmath.h"
#include "ode.h"

const struct ap_ode_step_type ap_ode_euler = { "euler", 1, 0, 1 };
const struct ap_ode_step_type ap_ode_rk4 = { "rk4", 4, 0, 4 };
const struct ap_ode_step_type ap_ode_dopri5 = { "dopri5", 5, 1, 6 };

/* The tableau: dopri5.h's, as flight.c steps with. */
#define C DP_C
#define A DP_A
#define E DP_E
#define D DP_D

static void eval(struct ap_ode *e, double t, const double *y, double *f)
{
	e->evals++;
	e->sys->rhs(t, y, f, e->sys->ctx);
}

static size_t nerr(const struct ap_ode *e)
{
	return e->sys->nerr ? e->sys->nerr : e->sys->dim;
}

int ap_ode_init(struct ap_ode *e, const struct ap_ode_step_type *type, const struct ap_ode_system *sys,
                double rtol, double atol)
{
	memset(e, 0, sizeof *e);
	if (sys->dim == 0 || sys->dim > AP_ODE_MAX_DIM || 2 * sys->npos > sys->dim || sys->nerr > sys->dim)
		return -1;
	e->type = type;
	e->sys = sys;
	e->rtol = rtol;
	e->atol = atol;
	return 0;
}

/* Hairer's starting step from (t0, y0, f0). */
static double initial_step(struct ap_ode *e)
{
	const size_t n = nerr(e), dim = e->sys->dim;
	double d0 = 0, d1 = 0, d2 = 0, h0, h1, yt[AP_ODE_MAX_DIM], ft[AP_ODE_MAX_DIM];
	size_t c;

	for (c = 0; c < n; c++) {
		double sc = e->atol + e->rtol * fabs(e->y0[c]);

		d0 += (e->y0[c] / sc) * (e->y0[c] / sc);
		d1 += (e->f0[c] / sc) * (e->f0[c] / sc);
	}
	d0 = sqrt(d0 / (double)n);
	d1 = sqrt(d1 / (double)n);
	h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
	for (c = 0; c < dim; c++)
		yt[c] = e->y0[c] + h0 * e->f0[c];
	eval(e, e->t0 + h0, yt, ft);
	for (c = 0; c < n; c++) {
		double sc = e->atol + e->rtol * fabs(e->y0[c]);

		d2 += ((ft[c] - e->f0[c]) / sc) * ((ft[c] - e->f0[c]) / sc);
	}
	d2 = sqrt(d2 / (double)n) / h0;
	h1 = fmax(d1, d2) <= 1e-15 ? fmax(1e-6, h0 * 1e-3) : ap_pow_m02(fmax(d1, d2) / 0.01);
	return d0 < 1e-5 ? h1 : fmin(100 * h0, h1);
}

void ap_ode_reset(struct ap_ode *e, double t, const double *y, int fresh_h)
{
	const size_t dim = e->sys->dim;

	e->t0 = e->t1 = t;
	memcpy(e->y0, y, dim * sizeof *y);
	eval(e, t, e->y0, e->f0);
	memcpy(e->y1, e->y0, dim * sizeof *y);
	memcpy(e->f1, e->f0, dim * sizeof *y);
	memset(e->rc, 0, sizeof e->rc);
	for (size_t c = 0; c < dim; c++)
		e->rc[0][c] = e->y0[c];
	e->rejected_last = 0;
	if (e->type->adaptive && (fresh_h || !(e->h > 0)))
		e->h = initial_step(e);
}

/* One step of the method from (t0, y0, f0) over 'h' into (y1, f1) and the dense output;
 * returns DOPRI5's scaled error norm (0 for the fixed-step methods). */
static double attempt(struct ap_ode *e, double h)
{
	const size_t dim = e->sys->dim, np = e->sys->npos;
	const double t = e->t0;
	double yt[AP_ODE_MAX_DIM] = { 0 };
	size_t c;

	if (e->type == &ap_ode_euler) {
		for (c = 0; c < dim; c++)
			e->y1[c] = e->y0[c] + h * e->f0[c];
		for (c = 0; c < np; c++) /* positions with the new rates */
			e->y1[c] = e->y0[c] + h * e->y1[np + c];
		eval(e, t + h, e->y1, e->f1);
		return 0;
	}
	if (e->type == &ap_ode_rk4) {
		double k2[AP_ODE_MAX_DIM], k3[AP_ODE_MAX_DIM], k4[AP_ODE_MAX_DIM];

		for (c = 0; c < dim; c++)
			yt[c] = e->y0[c] + 0.5 * h * e->f0[c];
		eval(e, t + 0.5 * h, yt, k2);
		for (c = 0; c < dim; c++)
			yt[c] = e->y0[c] + 0.5 * h * k2[c];
		eval(e, t + 0.5 * h, yt, k3);
		for (c = 0; c < dim; c++)
			yt[c] = e->y0[c] + h * k3[c];
		eval(e, t + h, yt, k4);
		for (c = 0; c < dim; c++)
			e->y1[c] = e->y0[c] + h / 6 * (e->f0[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
		eval(e, t + h, e->y1, e->f1);
		return 0;
	}
	{
		const size_t n = nerr(e);
		double err = 0;
		int s, j;

		memcpy(e->k[0], e->f0, dim * sizeof *yt);
		for (s = 1; s < 7; s++) {
			for (c = 0; c < dim; c++) {
				double acc = 0;

				for (j = 0; j < s; j++)
					acc += A[s][j] * e->k[j][c];
				yt[c] = e->y0[c] + h * acc;
			}
			eval(e, t + C[s] * h, yt, e->k[s]);
		}
		memcpy(e->y1, yt, dim * sizeof *yt); /* stage 7 is the 5th-order solution (FSAL) */
		memcpy(e->f1, e->k[6], dim * sizeof *yt);
		for (c = 0; c < dim; c++) {
			double er = 0, d = 0;

			for (j = 0; j < 7; j++) {
				er += E[j] * e->k[j][c];
				d += D[j] * e->k[j][c];
			}
			if (c < n) {
				double sc = e->atol + e->rtol * fmax(fabs(e->y0[c]), fabs(e->y1[c]));

				err += (h * er / sc) * (h * er / sc);
			}
			e->rc[0][c] = e->y0[c];
			e->rc[1][c] = e->y1[c] - e->y0[c];
			e->rc[2][c] = h * e->k[0][c] - e->rc[1][c];
			e->rc[3][c] = e->rc[1][c] - h * e->k[6][c] - e->rc[2][c];
			e->rc[4][c] = h * d;
		}
		return sqrt(err / (double)n);
	}
}

static int finite_state(const struct ap_ode *e)
{
	for (size_t c = 0; c < e->sys->dim; c++)
		if (!isfinite(e->y1[c]))
			return 0;
	return 1;
}

/* The step just attempted is accepted: let the cut hook end it earlier on a boundary,
 * then count it. */
static int accept(struct ap_ode *e)
{
	int i;

	for (i = 0; i < 4 && e->cut; i++) {
		double w = e->t1 - e->t0, tc = e->cut(e, e->cut_ctx);

		if (!(tc > e->t0 + 1e-9 * w && tc < e->t1 - 1e-9 * w))
			break;
		e->cuts++;
		attempt(e, tc - e->t0);
		e->t1 = tc;
		if (!finite_state(e))
			return -1;
	}
	e->steps++;
	return 0;
}

/* Make the end of the last step the start of the next. */
static void advance(struct ap_ode *e)
{
	const size_t dim = e->sys->dim;

	e->t0 = e->t1;
	memcpy(e->y0, e->y1, dim * sizeof *e->y0);
	memcpy(e->f0, e->f1, dim * sizeof *e->f0);
}

int ap_ode_step_to(struct ap_ode *e, double t_end)
{
	advance(e);
	attempt(e, t_end - e->t0);
	e->t1 = t_end;
	if (!finite_state(e))
		return -1;
	return accept(e);
}

int ap_ode_step(struct ap_ode *e, double t_lim)
{
	if (!e->type->adaptive)
		return -2;
	advance(e);
	for (;;) {
		double h_try = e->h, hh = fmin(e->h, t_lim - e->t0), err, fac;

		if (t_lim - (e->t0 + hh) < 1e-9 * hh) /* no sliver before the boundary */
			hh = t_lim - e->t0;
		err = attempt(e, hh);
		if (!isfinite(err))
			return -1;
		/* 0.9 err^-0.2 within [0.2, 5] */
		fac = err < 1.9e-4 ? 5 : err > 1845 ? 0.2 : fmin(5.0, fmax(0.2, 0.9 * ap_pow_m02(err)));
		if (err <= 1) {
			e->h = hh * (e->rejected_last ? fmin(fac, 1.0) : fac);
			if (hh < h_try && fac >= 1 && e->h < h_try)
				e->h = h_try; /* cut short by the boundary: keep the step it had earned */
			e->rejected_last = 0;
			e->t1 = hh == t_lim - e->t0 ? t_lim : e->t0 + hh;
			break;
		}
		e->rejected++;
		e->rejected_last = 1;
		e->h = hh * fmin(fac, 1.0);
		if (e->h < 1e-12 * fmax(1.0, fabs(e->t0)))
			return -2;
	}
	if (!finite_state(e))
		return -1;
	return accept(e);
}

double ap_ode_dense1(const struct ap_ode *e, double t, size_t c)
{
	const double dt = e->t1 - e->t0, th = dt > 0 ? (t - e->t0) / dt : 1;

	if (e->type == &ap_ode_euler)
		return e->y0[c] + th * (e->y1[c] - e->y0[c]);
	if (e->type == &ap_ode_rk4) {
		double t2 = th * th, t3 = t2 * th;

		return (2 * t3 - 3 * t2 + 1) * e->y0[c] + (t3 - 2 * t2 + th) * dt * e->f0[c] +
		       (-2 * t3 + 3 * t2) * e->y1[c] + (t3 - t2) * dt * e->f1[c];
	}
	{
		double th1 = 1 - th;

		return e->rc[0][c] + th * (e->rc[1][c] + th1 * (e->rc[2][c] + th * (e->rc[3][c] + th1 * e->rc[4][c])));
	}
}

void ap_ode_dense(const struct ap_ode *e, double t, double *y)
{
	if (t >= e->t1) {
		memcpy(y, e->y1, e->sys->dim * sizeof *y);
		return;
	}
	for (size_t c = 0; c < e->sys->dim; c++)
		y[c] = ap_ode_dense1(e, t, c);
}

double ap_ode_root(const struct ap_ode *e, double (*g)(double t, const double *y, void *ctx), void *ctx,
                   double a, double ga, double b, double gb)
{
	const double tol = 1e-12 * fmax(e->t1 - e->t0, 1e-300);
	double y[AP_ODE_MAX_DIM];
	int side = 0, it;

	if (ga == 0)
		return a;
	if (gb == 0)
		return b;
	for (it = 0; it < 100 && b - a > tol; it++) {
		double m = (a * gb - b * ga) / (gb - ga), gm;

		if (!(m > a && m < b))
			m = 0.5 * (a + b);
		ap_ode_dense(e, m, y);
		gm = g(m, y, ctx);
		if (gm == 0)
			return m;
		if ((gm > 0) == (ga > 0)) {
			a = m, ga = gm;
			if (side == -1)
				gb *= 0.5; /* Illinois: halve the stale end */
			side = -1;
		} else {
			b = m, gb = gm;
			if (side == 1)
				ga *= 0.5;
			side = 1;
		}
	}
	return ga == gb ? 0.5 * (a + b) : (a * gb - b * ga) / (gb - ga);
}
