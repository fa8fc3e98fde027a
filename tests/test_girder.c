/*
 * The modes and static lines of continuous girders on rigid and elastic
 * supports (docs/model.md sec. 6.5-6.7) against closed forms derived here,
 * not from the code:
 *  - a simply supported span: f_n = n^2 f1, f1 = (pi/2L^2) sqrt(EI/m) =
 *    6.481 Hz for Table 1, phi_n = sqrt(2/(m L)) sin(n pi x/L);
 *  - two equal continuous spans: the antisymmetric mode is the simply
 *    supported span's (f1), the symmetric one a propped cantilever's,
 *    tan(lambda) = tanh(lambda), lambda = 3.926602, f = (lambda/pi)^2 f1
 *    = 10.125 Hz;
 *  - mass orthonormality by Gauss-Legendre quadrature of the shapes (not the
 *    code's closed-form integrals) on an unequal, elastically supported girder;
 *  - the static deflection under a uniform load q, from the modes
 *    (sum phi_n(x) q int(phi_n) / omega_n^2), against the two-span beam's
 *    own: each span a propped cantilever, w = q x (L^3 - 3 L x^2 + 2 x^3)/(48 EI),
 *    largest q L^4/(185 EI) at x = 0.4215 L;
 *  - the static line of a two-span girder whose middle support settles D:
 *    its moment there EI U'' = 3 EI D/L^2;
 *  - a single span on two springs k against its characteristic equations,
 *    tan h + tanh h = 2 kappa (symmetric) and 1 - tan h coth h + 2 kappa tan h
 *    = 0 (antisymmetric), h = beta L/2, kappa = k/(EI beta^3); and as k grows
 *    the frequencies tend to the rigid ones at the rate 1/k.
 */
#include "harness.h"
#include "mg.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static struct mg_scene girder_scene(int spans, int continuous, int modes)
{
	struct mg_scene s = mg_scene_default();
	s.guideway.n_spans = spans;
	s.guideway.continuous = continuous;
	s.guideway.n_modes = modes;
	s.settlement.profile = MG_SETTLE_NONE;
	return s;
}

static struct mg_girder *make(const struct mg_scene *s, int g)
{
	enum mg_status st;
	struct mg_girder *gd = mg_girder_create(s, g, &st);
	if (!gd)
		mg_check(false, "girder %d: %s", g, mg_status_str(st));
	return gd;
}

static void test_simply_supported(void)
{
	struct mg_scene s = girder_scene(1, 1, 12);
	struct mg_girder *g = make(&s, 0);
	if (!g)
		return;
	double L = s.guideway.span_length, m = s.guideway.mass;
	double f1 = MG_PI / (2 * L * L) * sqrt(s.guideway.ei / m);
	double worst_f = 0.0, worst_shape = 0.0;
	for (int n = 0; n < mg_girder_mode_count(g); n++) {
		double fn = (n + 1.0) * (n + 1.0) * f1;
		worst_f = fmax(worst_f, fabs(mg_girder_frequency(g, n) - fn) / fn);
		for (int i = 1; i < 40; i++) {
			double x = L * i / 40.0, out[3];
			mg_girder_shape(g, n, x, out);
			double want = sqrt(2.0 / (m * L)) * sin((n + 1) * MG_PI * x / L);
			worst_shape = fmax(worst_shape, fabs(out[0] - want) * sqrt(m * L / 2.0));
		}
	}
	mg_check(mg_girder_mode_count(g) == 12 && worst_f < 1e-12,
	         "simply supported span: f_n = n^2 f1 (f1 = %.4f Hz) for n = 1..12, worst %.1e", f1,
	         worst_f);
	mg_check(worst_shape < 1e-9,
	         "simply supported span: phi_n = sqrt(2/(m L)) sin(n pi x/L), worst %.1e of its "
	         "amplitude",
	         worst_shape);
	mg_girder_destroy(g);
}

/* tan(l) - tanh(l) = 0 by bisection on (3.5, 4.5). */
static double propped_root(void)
{
	double a = 3.5, b = 4.5;
	for (int i = 0; i < 200; i++) {
		double c = 0.5 * (a + b);
		if ((tan(c) - tanh(c)) * (tan(a) - tanh(a)) <= 0)
			b = c;
		else
			a = c;
	}
	return 0.5 * (a + b);
}

static void test_two_span(void)
{
	struct mg_scene s = girder_scene(2, 2, 10);
	struct mg_girder *g = make(&s, 0);
	if (!g)
		return;
	double L = s.guideway.span_length, EI = s.guideway.ei, m = s.guideway.mass;
	double f1 = MG_PI / (2 * L * L) * sqrt(EI / m), lam = propped_root();
	double f2 = (lam / MG_PI) * (lam / MG_PI) * f1;
	mg_check(fabs(lam - 3.926602) < 1e-6, "propped-cantilever root tan = tanh: %.7f", lam);
	mg_check_rel(mg_girder_frequency(g, 0), f1, 1e-12,
	             "two-span girder: f1 = the span's 6.481 Hz");
	mg_check_rel(mg_girder_frequency(g, 1), f2, 1e-12,
	             "two-span girder: f2 = (3.9266/pi)^2 f1 = 10.125 Hz");
	mg_check(fabs(f2 - 10.125) < 2e-3 && fabs(f2 / f1 - 1.5622) < 1e-4,
	         "f2 = %.4f Hz = %.4f f1 (10.125 = 1.5622 x 6.481 rounded)", f2, f2 / f1);
	mg_check(mg_girder_parity(g, 0) == -1 && mg_girder_parity(g, 1) == 1,
	         "mode 1 antisymmetric, mode 2 symmetric");

	/* uniform load q from the modes: u(x) = sum phi_n(x) q int phi_n / omega_n^2 */
	enum { NG = 24 };
	double gx[NG], gw[NG];
	mg_gauss_legendre(NG, gx, gw);
	struct mg_scene s40 = girder_scene(2, 2, 30);
	struct mg_girder *g40 = make(&s40, 0);
	if (!g40) {
		mg_girder_destroy(g);
		return;
	}
	double q = 1e4, worst = 0.0, peak = 0.0, peak_x = 0.0;
	int nm = mg_girder_mode_count(g40);
	double load[64];
	for (int n = 0; n < nm; n++) {
		double acc = 0.0;
		for (int e = 0; e < 40; e++) /* 40 pieces of 1.25 m, 24 points each */
			for (int i = 0; i < NG; i++) {
				double x = (e + 0.5 + 0.5 * gx[i]) * (2 * L / 40.0), out[3];
				mg_girder_shape(g40, n, x, out);
				acc += 0.5 * gw[i] * (2 * L / 40.0) * out[0];
			}
		double w = 2 * MG_PI * mg_girder_frequency(g40, n);
		load[n] = q * acc / (w * w);
	}
	for (int i = 1; i < 200; i++) {
		double x = L * i / 200.0, u = 0.0, out[3];
		for (int n = 0; n < nm; n++) {
			mg_girder_shape(g40, n, x, out);
			u += load[n] * out[0];
		}
		double want = q * x * (L * L * L - 3 * L * x * x + 2 * x * x * x) / (48 * EI);
		worst = fmax(worst, fabs(u - want));
		if (u > peak) {
			peak = u;
			peak_x = x;
		}
	}
	double scale = q * L * L * L * L / EI;
	mg_check(worst < 1e-4 * scale / 185.0,
	         "uniform load from %d modes = the propped cantilever's line, worst %.1e of "
	         "qL^4/185EI",
	         nm, worst / (scale / 185.0));
	mg_check(fabs(peak / scale - 1.0 / 185.0) < 0.003 / 185.0 * 1.0 + 3e-6 &&
	             fabs(peak_x / L - 0.4215) < 0.006,
	         "largest deflection qL^4/(%.1f EI) at x = %.4f L (closed form 184.6, 0.4215)",
	         scale / peak, peak_x / L);

	/* orthonormality of an unequal girder on elastic supports, by quadrature */
	struct mg_scene u = girder_scene(3, 3, 6);
	u.guideway.span_lengths.n = 3;
	u.guideway.span_lengths.v[0] = 20.0;
	u.guideway.span_lengths.v[1] = 31.0;
	u.guideway.span_lengths.v[2] = 24.5;
	u.guideway.support_stiffness.n = 4;
	u.guideway.support_stiffness.v[0] = 2e9;
	u.guideway.support_stiffness.v[1] = INFINITY;
	u.guideway.support_stiffness.v[2] = 5e8;
	u.guideway.support_stiffness.v[3] = 1e9;
	struct mg_girder *gu = make(&u, 0);
	if (gu) {
		int nu = mg_girder_mode_count(gu);
		double err = 0.0, edges[4] = {0, 20, 51, 75.5};
		for (int a = 0; a < nu; a++)
			for (int b = a; b < nu; b++) {
				double acc = 0.0;
				for (int sp = 0; sp < 3; sp++)
					for (int e = 0; e < 40; e++)
						for (int i = 0; i < NG; i++) {
							double h =
							    (edges[sp + 1] - edges[sp]) / 40.0;
							double x =
							    edges[sp] + (e + 0.5 + 0.5 * gx[i]) * h;
							double pa[3], pb[3];
							mg_girder_shape(gu, a, x, pa);
							mg_girder_shape(gu, b, x, pb);
							acc += 0.5 * gw[i] * h * u.guideway.mass *
							       pa[0] * pb[0];
						}
				err = fmax(err, fabs(acc - (a == b ? 1.0 : 0.0)));
			}
		mg_check(
		    nu == 18 && err < 1e-10,
		    "3 unequal spans on springs: %d modes mass-orthonormal by quadrature, worst "
		    "%.1e",
		    nu, err);
		mg_girder_destroy(gu);
	}
	mg_girder_destroy(g40);
	mg_girder_destroy(g);
}

static void test_settled_middle(void)
{
	struct mg_scene s = girder_scene(2, 2, 4);
	s.settlement.profile = MG_SETTLE_LIST;
	s.settlement.supports.n = 3;
	double D = 0.02;
	s.settlement.supports.v[1] = D;
	struct mg_girder *g = make(&s, 0);
	if (!g)
		return;
	double L = s.guideway.span_length, out[3], end[3];
	mg_girder_static(g, L, out);
	mg_girder_static(g, 0.0, end);
	mg_check_rel(s.guideway.ei * out[2], -3.0 * s.guideway.ei * D / (L * L), 1e-12,
	             "settled middle support: moment EI U'' = 3 EI D / L^2 there (hogging)");
	mg_check(fabs(out[0] - D) < 1e-15 && fabs(end[0]) < 1e-15 && fabs(out[1]) < 1e-12,
	         "the static line passes through the settled supports, level at the middle");
	mg_girder_destroy(g);
}

/* The two characteristic functions of a free beam on end springs (h = beta L / 2). */
static double sym_eq(double h, double kap)
{
	return sin(h) + cos(h) * tanh(h) - 2.0 * kap * cos(h);
}
static double anti_eq(double h, double kap)
{
	return cos(h) - sin(h) / tanh(h) + 2.0 * kap * sin(h);
}

/* All roots h in (0, hmax) of both equations, sorted, by scanning and bisection. */
static int spring_roots(double L, double k, double EI, double hmax, double *out, int max)
{
	int n = 0;
	for (int which = 0; which < 2; which++) {
		double step = 1e-4, a = step;
		double kap_a = k / (EI * pow(2 * a / L, 3));
		double fa = which ? anti_eq(a, kap_a) : sym_eq(a, kap_a);
		for (double b = a + step; b < hmax && n < max; b += step) {
			double kap = k / (EI * pow(2 * b / L, 3));
			double fb = which ? anti_eq(b, kap) : sym_eq(b, kap);
			/* a sign change that is a root, not a pole of tan or coth */
			if (fa * fb < 0 && fabs(fa) + fabs(fb) < 10) {
				double lo = a, hi = b;
				for (int i = 0; i < 100; i++) {
					double c = 0.5 * (lo + hi);
					double kc = k / (EI * pow(2 * c / L, 3));
					double fc = which ? anti_eq(c, kc) : sym_eq(c, kc);
					double kl = k / (EI * pow(2 * lo / L, 3));
					double fl = which ? anti_eq(lo, kl) : sym_eq(lo, kl);
					if (fl * fc <= 0)
						hi = c;
					else
						lo = c;
				}
				out[n++] = 0.5 * (lo + hi);
			}
			a = b;
			fa = fb;
		}
	}
	for (int i = 1; i < n; i++)
		for (int j = i; j > 0 && out[j] < out[j - 1]; j--) {
			double t = out[j];
			out[j] = out[j - 1];
			out[j - 1] = t;
		}
	return n;
}

static void test_springs(void)
{
	struct mg_scene s = girder_scene(1, 1, 6);
	double k = 8e8, L = s.guideway.span_length, EI = s.guideway.ei, m = s.guideway.mass;
	s.guideway.support_stiffness.n = 1;
	s.guideway.support_stiffness.v[0] = k;
	struct mg_girder *g = make(&s, 0);
	if (!g)
		return;
	double roots[32];
	int nr = spring_roots(L, k, EI, 12.0, roots, 32);
	double worst = 0.0;
	int n = mg_girder_mode_count(g) < nr ? mg_girder_mode_count(g) : nr;
	for (int i = 0; i < n; i++) {
		double beta = 2 * roots[i] / L, f = beta * beta * sqrt(EI / m) / (2 * MG_PI);
		worst = fmax(worst, fabs(mg_girder_frequency(g, i) - f) / f);
	}
	mg_check(n == 6 && worst < 1e-9,
	         "a span on two springs of %.0e N/m: %d frequencies = the roots of its "
	         "characteristic equations, worst %.1e (f1 %.4f Hz: the girder bouncing)",
	         k, n, worst, mg_girder_frequency(g, 0));
	mg_girder_destroy(g);

	/* stiffer and stiffer springs: f1 -> 6.481 Hz, the gap falling as 1/k */
	struct mg_scene r = girder_scene(2, 2, 2);
	struct mg_girder *rigid = make(&r, 0);
	if (!rigid)
		return;
	double f_rigid = mg_girder_frequency(rigid, 1), gap[4];
	for (int i = 0; i < 4; i++) {
		r.guideway.support_stiffness.n = 1;
		r.guideway.support_stiffness.v[0] = 1e10 * pow(10.0, i);
		struct mg_girder *e = make(&r, 0);
		gap[i] = e ? (f_rigid - mg_girder_frequency(e, 1)) / f_rigid : NAN;
		mg_girder_destroy(e);
	}
	bool rate = true;
	for (int i = 1; i < 4; i++)
		rate = rate && gap[i] > 0 && fabs(gap[i - 1] / gap[i] - 10.0) < 0.5;
	mg_check(rate,
	         "two-span f2 on springs of 1e10..1e13 N/m tends to the rigid one as 1/k: relative "
	         "gaps %.2e %.2e %.2e %.2e",
	         gap[0], gap[1], gap[2], gap[3]);
	mg_girder_destroy(rigid);
}

int main(void)
{
	test_simply_supported();
	test_two_span();
	test_settled_middle();
	test_springs();
	return mg_check_done();
}
