/*
 * The open loop with the girder's modes reached through the magnets
 * (docs/model.md sec. 8.3.1) against the dense answer written here:
 *  - L(j w) = -c^T (j w I - A)^-1 b with A, b, c from mg_loop_system() and
 *    a complex Gaussian elimination of this file, over a frequency grid, for
 *    a simple span, 2- and 3-span continuous girders and a 3-car train;
 *  - the closed loop's stability: the eigenvalues of A + b c^T (dgeev);
 *  - every loop's margins: the gains where the rightmost eigenvalue of the
 *    whole matrix (mg_loop_locus, still dense) crosses the imaginary axis,
 *    found as bode.c used to (20 gains a decade, bisection), on those cases
 *    and on a grid of support stiffness, modal damping and loop gains;
 *  - mg_loop_bode() gives what mg_loop_margins() and mg_open_loop() give.
 */
#include "control.h"
#include "harness.h"
#include "mg.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Solve the n x n complex m x = r in place (r becomes x), partial pivoting, in long double
 * (the reference: its rounding well below the 1e-9 asked of L). */
static void solve(long double complex *m, long double complex *r, int n)
{
	for (int k = 0; k < n; k++) {
		int p = k;
		for (int i = k + 1; i < n; i++)
			if (cabsl(m[i * n + k]) > cabsl(m[p * n + k]))
				p = i;
		for (int j = 0; j < n; j++) {
			long double complex t = m[k * n + j];
			m[k * n + j] = m[p * n + j];
			m[p * n + j] = t;
		}
		long double complex t = r[k];
		r[k] = r[p];
		r[p] = t;
		for (int i = k + 1; i < n; i++) {
			long double complex f = m[i * n + k] / m[k * n + k];
			for (int j = k; j < n; j++)
				m[i * n + j] -= f * m[k * n + j];
			r[i] -= f * r[k];
		}
	}
	for (int k = n - 1; k >= 0; k--) {
		for (int j = k + 1; j < n; j++)
			r[k] -= m[k * n + j] * r[j];
		r[k] /= m[k * n + k];
	}
}

/* The dense L at f Hz from the loop's own matrices. */
static double complex dense_l(const double *a, const double *b, const double *c, int n, double f)
{
	long double complex *m = malloc(sizeof *m * (size_t)(n * n + n)), *x = m + n * n;
	long double w = 2.0L * (long double)MG_PI * f;
	for (int i = 0; i < n; i++) {
		for (int j = 0; j < n; j++)
			m[i * n + j] = (i == j ? I * w : 0.0L) - a[i * n + j];
		x[i] = b[i];
	}
	solve(m, x, n);
	long double complex l = 0.0L;
	for (int i = 0; i < n; i++)
		l -= c[i] * x[i];
	free(m);
	return (double complex)l;
}

/* The closed loop A + b c^T stable by dgeev (the whole matrix). */
static bool dense_stable(const double *a, const double *b, const double *c, int n)
{
	double *m = malloc(sizeof(double) * (size_t)(n * n + 2 * n)), *wr = m + n * n, *wi = wr + n;
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			m[i * n + j] = a[i * n + j] + b[i] * c[j];
	bool ok = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n, m, n, wr, wi, NULL, n, NULL, n) == 0;
	for (int i = 0; ok && i < n; i++)
		ok = wr[i] < 0.0;
	free(m);
	return ok;
}

/* L over 41 frequencies 0.01..1000 Hz against the dense solve in long double: the largest
 * relative error (a tenth of it above 300 Hz). */
static double l_error(const struct mg_scene *sc, struct mg_loop lp, bool *stable_ok)
{
	int n = mg_loop_size(sc, &lp), count = 41;
	double *a = malloc(sizeof(double) * (size_t)(n * n + 2 * n)), *b = a + n * n, *c = b + n;
	double f[41], re[41], im[41], worst = 0.0;
	mg_loop_system(sc, &lp, a, b, c);
	for (int i = 0; i < count; i++)
		f[i] = 0.01 * pow(1e5, i / 40.0);
	mg_open_loop(sc, &lp, f, count, re, im);
	for (int i = 0; i < count; i++) {
		double complex d = dense_l(a, b, c, n, f[i]);
		/* above 300 Hz |L| < 2e-3 is the difference of terms 10^6 times larger: there
		 * double precision itself (dense or not) is good to about 1e-9 only */
		double e = cabs(re[i] + I * im[i] - d) / cabs(d) * (f[i] > 300.0 ? 0.1 : 1.0);
		worst = fmax(worst, e);
	}
	struct mg_margins m;
	mg_loop_margins(sc, &lp, &m);
	*stable_ok = m.stable == dense_stable(a, b, c, n);
	free(a);
	return worst;
}

/* The rightmost closed-loop pole at every loop's gain g by the whole matrix's eigenvalues. */
static double dense_rightmost(const struct mg_scene *sc, double g, int n, double *re, double *im,
                              double *w)
{
	mg_loop_locus(sc, true, &g, 1, re, im);
	int best = 0;
	for (int i = 1; i < n; i++)
		if (re[i] > re[best])
			best = i;
	*w = fabs(im[best]);
	return re[best];
}

/* Every loop's margins as bode.c found them before M-8.3.1: gain grid, then bisection. */
static struct mg_margins dense_all(const struct mg_scene *sc)
{
	int n = mg_loop_size(sc, &(struct mg_loop){MG_LOOP_ALL, true, 1});
	double *re = malloc(sizeof(double) * 2 * (size_t)n), *im = re + n, w;
	struct mg_margins out = {.gain_up = INFINITY};
	out.stable = dense_rightmost(sc, 1.0, n, re, im, &w) < 0.0;
	for (int dir = 1; dir >= -1; dir -= 2) {
		for (int i = 1; i <= 60; i++) {
			double g = pow(10.0, dir * 3.0 * i / 60),
			       gp = pow(10.0, dir * 3.0 * (i - 1) / 60);
			if ((dense_rightmost(sc, g, n, re, im, &w) < 0.0) == out.stable)
				continue;
			double lo = fmin(g, gp), hi = fmax(g, gp);
			bool lo_stable = dense_rightmost(sc, lo, n, re, im, &w) < 0.0;
			for (int it = 0; it < 50; it++) {
				double mid = sqrt(lo * hi);
				if ((dense_rightmost(sc, mid, n, re, im, &w) < 0.0) == lo_stable)
					lo = mid;
				else
					hi = mid;
			}
			double gc = sqrt(lo * hi);
			dense_rightmost(sc, gc, n, re, im, &w);
			if (dir > 0)
				out.gain_up = gc, out.f_up = w / (2.0 * MG_PI);
			else
				out.gain_down = gc, out.f_down = w / (2.0 * MG_PI);
			break;
		}
	}
	free(re);
	return out;
}

/* |x/y - 1|, 0 when both are the same infinity or zero. */
static double rel(double x, double y)
{
	if (x == y)
		return 0.0;
	return fabs(x / y - 1.0);
}

static double worst_all = 0.0, worst_f = 0.0;

/* Every loop's margins against dense_all(): gains to 1e-7, frequencies to 1e-4 (printed 4). */
static bool check_all(const struct mg_scene *sc, const char *what)
{
	struct mg_margins m, d = dense_all(sc);
	mg_loop_margins(sc, &(struct mg_loop){MG_LOOP_ALL, true, 1}, &m);
	double eg = fmax(rel(m.gain_up, d.gain_up), rel(m.gain_down, d.gain_down));
	double ef = fmax(isinf(d.gain_up) ? 0.0 : rel(m.f_up, d.f_up),
	                 d.gain_down == 0.0 ? 0.0 : rel(m.f_down, d.f_down));
	worst_all = fmax(worst_all, eg);
	worst_f = fmax(worst_f, ef);
	bool ok = m.stable == d.stable && eg < 1e-7 && ef < 1e-4;
	if (!ok)
		mg_check(
		    false,
		    "%s: every loop: stable %d (dense %d), up x%.8g at %.6g Hz (dense x%.8g at "
		    "%.6g), down x%.8g at %.6g Hz (dense x%.8g at %.6g)",
		    what, m.stable, d.stable, m.gain_up, m.f_up, d.gain_up, d.f_up, m.gain_down,
		    m.f_down, d.gain_down, d.f_down);
	return ok;
}

/* mg_loop_bode() is mg_loop_margins() twice and mg_open_loop(), to the bit. */
static void check_bode_call(const struct mg_scene *sc, const char *what)
{
	struct mg_loop lp = {1, true, 1}, every = {MG_LOOP_ALL, true, 1};
	double f[5] = {0.01, 0.3, 5.0, 40.0, 900.0}, re[5], im[5], re2[5], im2[5];
	struct mg_margins one, all, one2, all2;
	enum mg_status st = mg_loop_bode(sc, &lp, f, 5, re, im, &one, &all);
	mg_loop_margins(sc, &lp, &one2);
	mg_loop_margins(sc, &every, &all2);
	mg_open_loop(sc, &lp, f, 5, re2, im2);
	mg_check(
	    st == MG_OK && memcmp(re, re2, sizeof re) == 0 && memcmp(im, im2, sizeof im) == 0 &&
	        one.gain_up == one2.gain_up && one.phase == one2.phase &&
	        one.stable == one2.stable && all.gain_down == all2.gain_down &&
	        all.gain_up == all2.gain_up && all.stable == all2.stable,
	    "%s: mg_loop_bode = mg_loop_margins (one loop, every loop) and mg_open_loop", what);
}

static struct mg_scene girder(struct mg_scene sc, int continuous, int modes)
{
	sc.guideway.continuous = continuous;
	sc.guideway.n_modes = modes;
	return sc;
}

int main(void)
{
	struct mg_scene base = mg_test_scene("scenes/default.scene");
	struct {
		const char *what;
		struct mg_scene sc;
		int car;
	} cases[4] = {{"simple span, 10 modes", girder(base, 1, 10), 1},
	              {"2-span girder, 16 modes", girder(base, 2, 8), 1},
	              {"3-span girder, 24 modes", girder(base, 3, 8), 1},
	              {"3 coupled cars, 3-span girder, 18 modes", girder(base, 3, 6), 2}};
	cases[3].sc.train.cars = 3;
	cases[3].sc.train.coupler_stiffness = 5e5;
	cases[3].sc.train.coupler_damping = 2e4;
	for (int k = 0; k < 4; k++) {
		for (int m = 1; m <= base.vehicle.n_magnets; m += base.vehicle.n_magnets - 1) {
			bool st_ok;
			double e =
			    l_error(&cases[k].sc, (struct mg_loop){m, true, cases[k].car}, &st_ok);
			mg_check(e < 1e-9 && st_ok,
			         "%s, magnet %d of car %d: L(jw) = the dense solve to %.1e (41 "
			         "frequencies 0.01..1000 Hz, 1e-8 above 300 Hz); stable as the "
			         "eigenvalues of A + b c^T",
			         cases[k].what, m, cases[k].car, e);
		}
		mg_check(check_all(&cases[k].sc, cases[k].what),
		         "%s: every loop's margins and stability = the whole matrix's eigenvalues",
		         cases[k].what);
	}
	check_bode_call(&cases[1].sc, "2-span girder");

	/* a grid: support stiffness (3.981e9 N/m once failed the eigen solver), damping, gains */
	const double ks[4] = {1e8, 3.981e9, 1e11, INFINITY}, zs[3] = {0.002, 0.02, 0.1};
	const double gs[3] = {0.3, 1.0, 3.0};
	int cases_ok = 0, total = 0;
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 3; j++)
			for (int k = 0; k < 3; k++) {
				struct mg_scene sc = girder(base, 2, 6);
				sc.guideway.support_stiffness.n = 1;
				sc.guideway.support_stiffness.v[0] = ks[i];
				sc.guideway.damping_model = MG_DAMP_RATIO;
				sc.guideway.damping_ratio = zs[j];
				sc.controller.gap_gain *= gs[k];
				sc.controller.rate_gain *= gs[k];
				char what[160];
				snprintf(what, sizeof what, "k = %.4g N/m, zeta = %g, gains x%g",
				         ks[i], zs[j], gs[k]);
				bool st_ok;
				double e = l_error(&sc, (struct mg_loop){1, true, 1}, &st_ok);
				bool ok = e < 1e-9 && st_ok;
				if (!ok)
					mg_check(false, "%s: L to %.1e, stability %s", what, e,
					         st_ok ? "as dense" : "NOT as dense");
				cases_ok += check_all(&sc, what) && ok;
				total++;
			}
	mg_check(cases_ok == total,
	         "grid of %d scenes (support stiffness 1e8..1e11 N/m and rigid, zeta 0.002..0.1, "
	         "gains x0.3..3): L, stability and every loop's margins as the dense answer in "
	         "%d; largest gain difference %.1e, frequency %.1e",
	         total, cases_ok, worst_all, worst_f);
	return mg_check_done();
}
