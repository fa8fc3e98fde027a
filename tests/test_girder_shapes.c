/*
 * Every mode shape of a continuous girder, up to 200 modes a span, against
 * facts derived here and not from the code (docs/model.md sec. 6.5):
 *  - two equal rigid spans: the antisymmetric modes are the simple span's,
 *    phi = sin(n pi x/l)/sqrt(m l) on each (odd about the middle support),
 *    the symmetric ones a propped cantilever's, tan(beta l) = tanh(beta l),
 *    phi = C (sin(beta x) - sin(beta l) sinh(beta x)/sinh(beta l)) on the
 *    first span, mirrored, C from the quadrature below;
 *  - a single span on two equal springs: symmetric modes
 *    A (cos(beta u) + cos(h)/cosh(h) cosh(beta u)), antisymmetric
 *    A (sin(beta u) + sin(h)/sinh(h) sinh(beta u)), u from the middle,
 *    h = beta L/2 (zero moment at the ends, the spring's shear fixing beta);
 *  - every girder: mass orthonormality by composite Gauss-Legendre
 *    quadrature (10 points on panels of at most 4/(2 beta_max) radians of
 *    the fastest product, which it integrates to about 1e-13), the
 *    support conditions from the shapes themselves (w = 0 at a rigid
 *    support, w, w', w'' continuous over an interior one, w'' = 0 at the
 *    ends), and each mode of a mirror-symmetric girder even or odd about
 *    its middle to 1e-9 and named so;
 *  - elastic supports on a log grid of 1 N/m to 1e12 N/m: every stiffness
 *    gives its modes (no "eigenvalue solver failed"), and the lowest ones
 *    equal those of an independent Hermite finite-element model written
 *    here (48 elements a girder, consistent mass, LAPACK dsygv).
 */
#include "girder_impl.h"
#include "harness.h"
#include "mg.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static struct mg_scene girder_scene(int spans, int modes)
{
	struct mg_scene s = mg_scene_default();
	s.guideway.n_spans = spans;
	s.guideway.continuous = spans;
	s.guideway.n_modes = modes;
	s.settlement.profile = MG_SETTLE_NONE;
	return s;
}

static void set_lengths(struct mg_scene *s, int n, const double *l)
{
	s->guideway.span_lengths.n = n;
	for (int i = 0; i < n; i++)
		s->guideway.span_lengths.v[i] = l[i];
}

static void set_springs(struct mg_scene *s, int n, const double *k)
{
	s->guideway.support_stiffness.n = n;
	for (int i = 0; i < n; i++)
		s->guideway.support_stiffness.v[i] = k[i];
}

static struct mg_girder *make(const struct mg_scene *s, const char *what)
{
	enum mg_status st;
	struct mg_girder *g = mg_girder_create(s, 0, &st);
	if (!g)
		mg_check(false, "%s: %s", what, mg_status_str(st));
	return g;
}

static double shape(const struct mg_girder *g, int n, double x)
{
	double out[3];
	mg_girder_shape(g, n, g->x0 + x, out);
	return out[0];
}

static double beta_of(const struct mg_girder *g, int n)
{
	double w = 2.0 * MG_PI * mg_girder_frequency(g, n);
	return sqrt(w * sqrt(g->mass / g->ei));
}

/* Quadrature points over the girder fine enough for products of its fastest modes. */
struct quad {
	int n;
	double *x, *w; /* from the girder's start, m; weights times m, kg */
};

static struct quad make_quad(const struct mg_girder *g)
{
	enum { NG = 10 };
	double gx[NG], gw[NG], bmax = beta_of(g, mg_girder_mode_count(g) - 1);
	mg_gauss_legendre(NG, gx, gw);
	int panels = 0, per[MG_MAX_SPANS];
	for (int s = 0; s < g->n_seg; s++) {
		per[s] = (int)ceil(g->len[s] * 2.0 * bmax / 4.0) + 1;
		panels += per[s];
	}
	struct quad q = {panels * NG, malloc(sizeof(double) * (size_t)panels * NG),
	                 malloc(sizeof(double) * (size_t)panels * NG)};
	int k = 0;
	for (int s = 0; s < g->n_seg; s++) {
		double h = g->len[s] / per[s];
		for (int p = 0; p < per[s]; p++)
			for (int i = 0; i < NG; i++, k++) {
				q.x[k] = g->seg_x[s] + (p + 0.5 + 0.5 * gx[i]) * h;
				q.w[k] = 0.5 * gw[i] * h * g->mass;
			}
	}
	return q;
}

/* max |int m phi_i phi_j - delta_ij| over every pair, by the quadrature. */
static double orthonormality_error(const struct mg_girder *g)
{
	struct quad q = make_quad(g);
	int nm = mg_girder_mode_count(g);
	double *phi = malloc(sizeof(double) * (size_t)nm * (size_t)q.n);
	for (int n = 0; n < nm; n++)
		for (int k = 0; k < q.n; k++)
			phi[(size_t)n * q.n + k] = shape(g, n, q.x[k]) * sqrt(q.w[k]);
	double worst = 0.0;
	for (int a = 0; a < nm; a++)
		for (int b = a; b < nm; b++) {
			const double *pa = phi + (size_t)a * q.n, *pb = phi + (size_t)b * q.n;
			double acc = 0.0;
			for (int k = 0; k < q.n; k++)
				acc += pa[k] * pb[k];
			worst = fmax(worst, fabs(acc - (a == b ? 1.0 : 0.0)));
		}
	free(phi);
	free(q.x);
	free(q.w);
	return worst;
}

/* The largest |phi| of mode n, sampled 16 times a half wave. */
static double amplitude(const struct mg_girder *g, int n)
{
	int pts = (int)(16.0 * beta_of(g, n) * g->length / MG_PI) + 64;
	double big = 0.0;
	for (int i = 0; i <= pts; i++)
		big = fmax(big, fabs(shape(g, n, g->length * i / pts)));
	return big;
}

/*
 * The support conditions read off the shapes (relative to each mode's
 * amplitude times beta^k for the k-th derivative): w = 0 at rigid supports,
 * w'' = 0 at the ends, continuity of w, w', w'' over interior supports.
 */
static double support_error(const struct mg_girder *g)
{
	double worst = 0.0;
	for (int n = 0; n < mg_girder_mode_count(g); n++) {
		double b = beta_of(g, n), a = amplitude(g, n), scale[3] = {a, a * b, a * b * b};
		for (int i = 0; i <= g->n_seg; i++) {
			double L[3] = {0}, R[3] = {0};
			if (i > 0)
				girder_mode_at(g, n, i - 1, g->len[i - 1], L);
			if (i < g->n_seg)
				girder_mode_at(g, n, i, 0.0, R);
			if (isinf(g->k[i]))
				worst = fmax(worst, fmax(fabs(L[0]), fabs(R[0])) / scale[0]);
			if (i == 0 || i == g->n_seg)
				worst = fmax(worst, fabs(i == 0 ? R[2] : L[2]) / scale[2]);
			else
				for (int k = 0; k < 3; k++)
					worst = fmax(worst, fabs(L[k] - R[k]) / scale[k]);
		}
	}
	return worst;
}

/* Worst departure from even or odd symmetry about the middle, and whether each is named. */
static double symmetry_error(const struct mg_girder *g, bool *named)
{
	double worst = 0.0;
	*named = true;
	for (int n = 0; n < mg_girder_mode_count(g); n++) {
		int pts = (int)(8.0 * beta_of(g, n) * g->length / MG_PI) + 32;
		double a = amplitude(g, n), even = 0.0, odd = 0.0;
		for (int i = 0; i <= pts; i++) {
			double x = 0.5 * g->length * i / pts;
			double p = shape(g, n, x), q = shape(g, n, g->length - x);
			even = fmax(even, fabs(p - q));
			odd = fmax(odd, fabs(p + q));
		}
		double e = fmin(even, odd) / a;
		worst = fmax(worst, e);
		int want = even < odd ? 1 : -1;
		if (mg_girder_parity(g, n) != want)
			*named = false;
	}
	return worst;
}

/* tan(lam) = tanh(lam), its k-th root (k >= 1), between (k + 1/4) pi +- 0.2. */
static double propped_root(int k)
{
	double a = (k + 0.25) * MG_PI - 0.2, b = (k + 0.25) * MG_PI + 0.2;
	for (int i = 0; i < 200; i++) { /* on sin - cos tanh, the equation times cos */
		double c = 0.5 * (a + b);
		double fa = sin(a) - cos(a) * tanh(a), fc = sin(c) - cos(c) * tanh(c);
		if (fa * fc <= 0)
			b = c;
		else
			a = c;
	}
	return 0.5 * (a + b);
}

/* sin(b x) - sin(b l) sinh(b x)/sinh(b l), the hyperbolic ratio without overflow. */
static double propped_shape(double b, double l, double x)
{
	double r = exp(b * (x - l)) * (1.0 - exp(-2.0 * b * x)) / (1.0 - exp(-2.0 * b * l));
	return sin(b * x) - sin(b * l) * r;
}

static void test_two_equal_spans(void)
{
	enum { MODES = 200 };
	struct mg_scene s = girder_scene(2, MODES);
	struct mg_girder *g = make(&s, "2 x 25 m, 200 modes a span");
	if (!g)
		return;
	double l = s.guideway.span_length, m = s.guideway.mass;
	int nm = mg_girder_mode_count(g), anti = 0, sym = 0;
	double worst_f = 0.0, worst_shape = 0.0;
	for (int n = 0; n < nm; n++) {
		double b = beta_of(g, n), want_b;
		bool odd = mg_girder_parity(g, n) == -1;
		want_b = odd ? (++anti) * MG_PI / l : propped_root(++sym) / l;
		worst_f = fmax(worst_f, fabs(b - want_b) / want_b);
		/* the closed form on span 1, its mass norm 2 int_0^l m f^2 by the same rule */
		int pts = (int)(16.0 * b * l / MG_PI) + 64;
		double norm = 0.0, dot = 0.0;
		for (int i = 0; i < pts;
		     i++) { /* midpoint rule: exact for these trigonometric sums */
			double x = (i + 0.5) * l / pts;
			double f = odd ? sin(want_b * x) : propped_shape(want_b, l, x);
			norm += 2.0 * m * f * f * l / pts;
			dot += 2.0 * m * f * shape(g, n, x) * l / pts;
		}
		double c = (dot < 0 ? -1.0 : 1.0) / sqrt(norm);
		for (int i = 0; i <= pts; i++) {
			double x = i * l / pts;
			double f = c * (odd ? sin(want_b * x) : propped_shape(want_b, l, x));
			double mirror = odd ? -f : f;
			worst_shape = fmax(worst_shape, fabs(shape(g, n, x) - f));
			worst_shape = fmax(worst_shape, fabs(shape(g, n, 2 * l - x) - mirror));
		}
	}
	double amp = 1.0 / sqrt(m * l);
	mg_check(nm == 2 * MODES && anti == MODES && sym == MODES && worst_f < 1e-12,
	         "2 x 25 m: %d modes, %d antisymmetric at n pi/l and %d symmetric at tan = tanh, "
	         "beta worst %.1e",
	         nm, anti, sym, worst_f);
	mg_check(worst_shape < 1e-9 * amp,
	         "2 x 25 m: every shape = its closed form (sin(n pi x/l), or the propped "
	         "cantilever's), worst %.1e of the amplitude 1/sqrt(m l)",
	         worst_shape / amp);
	bool named;
	double e = symmetry_error(g, &named);
	mg_check(e < 1e-9 && named, "2 x 25 m: every mode even or odd to %.1e and named so", e);
	mg_check(support_error(g) < 1e-9, "2 x 25 m: support conditions hold, worst %.1e",
	         support_error(g));
	double o = orthonormality_error(g);
	mg_check(o < 1e-9, "2 x 25 m: %d modes mass-orthonormal by quadrature, worst %.1e", nm, o);
	mg_girder_destroy(g);
}

/* Orthonormality, supports and symmetry of a girder with 200 modes a span. */
static void check_girder(const char *what, const struct mg_scene *s, bool symmetric)
{
	struct mg_girder *g = make(s, what);
	if (!g)
		return;
	double o = orthonormality_error(g), sup = support_error(g);
	mg_check(o < 1e-9, "%s: %d modes mass-orthonormal by quadrature, worst %.1e", what,
	         mg_girder_mode_count(g), o);
	mg_check(sup < 1e-9, "%s: support conditions from the shapes, worst %.1e", what, sup);
	if (symmetric) {
		bool named;
		double e = symmetry_error(g, &named);
		mg_check(e < 1e-9 && named, "%s: every mode even or odd to %.1e and named so", what,
		         e);
	}
	mg_girder_destroy(g);
}

static void test_girders(void)
{
	const double unequal[3] = {20.0, 25.0, 20.0};
	struct mg_scene s = girder_scene(3, 200);
	set_lengths(&s, 3, unequal);
	check_girder("20/25/20 m rigid, 200 modes a span", &s, true);

	const double k_sym[4] = {2e8, INFINITY, INFINITY, 2e8};
	set_springs(&s, 4, k_sym);
	check_girder("20/25/20 m, 2e8 N/m end bearings, 200 modes a span", &s, true);

	const double k_any[4] = {1e8, INFINITY, 5e8, 2e9};
	set_springs(&s, 4, k_any);
	check_girder("20/25/20 m on 1e8/rigid/5e8/2e9 N/m, 200 modes a span", &s, false);
}

/* Two 25 m spans with no middle support (rigid, 0, rigid): one 50 m span, sin(n pi x/50). */
static void test_missing_support(void)
{
	struct mg_scene s = girder_scene(2, 200);
	const double k[3] = {INFINITY, 0.0, INFINITY};
	set_springs(&s, 3, k);
	struct mg_girder *g = make(&s, "rigid,0,rigid");
	if (!g)
		return;
	double L = g->length, m = g->mass, amp = sqrt(2.0 / (m * L)), worst_f = 0.0, worst = 0.0;
	for (int n = 0; n < mg_girder_mode_count(g); n++) {
		double want_b = (n + 1) * MG_PI / L, b = beta_of(g, n);
		worst_f = fmax(worst_f, fabs(b - want_b) / want_b);
		int pts = 16 * (n + 1) + 64;
		for (int i = 0; i <= pts; i++) {
			double x = L * i / pts;
			worst = fmax(worst, fabs(shape(g, n, x) - amp * sin(want_b * x)));
		}
	}
	mg_check(mg_girder_mode_count(g) == 400 && worst_f < 1e-12 && worst < 1e-9 * amp,
	         "25 m + 25 m on rigid,0,rigid = one 50 m span: %d modes at n pi/50, beta worst "
	         "%.1e, shapes sqrt(2/(m L)) sin(n pi x/L) to %.1e of the amplitude",
	         mg_girder_mode_count(g), worst_f, worst / amp);
	mg_girder_destroy(g);
}

/*
 * Three equal spans on equal springs: at these stiffnesses (found by an
 * independent numpy solution, to 15 digits) the lowest symmetric and
 * antisymmetric modes have one frequency, a double root: its two shapes must
 * still be mass-orthonormal, and on this symmetric girder one even and one
 * odd.
 */
static void test_double_frequency(void)
{
	const double k_star[2] = {124559072.854087, 199546774.152307};
	for (int i = 0; i < 2; i++) {
		struct mg_scene s = girder_scene(3, 2);
		set_springs(&s, 1, &k_star[i]);
		struct mg_girder *g = make(&s, "3 x 25 m at a double frequency");
		if (!g)
			return;
		double f1 = mg_girder_frequency(g, 0), f2 = mg_girder_frequency(g, 1);
		double o = orthonormality_error(g);
		bool named = mg_girder_parity(g, 0) * mg_girder_parity(g, 1) == -1;
		mg_check(fabs(f2 - f1) <= 1e-9 * f1 && o < 1e-9 && named,
		         "3 x 25 m on %.15g N/m: f1 = f2 = %.9f Hz (%.1e apart), shapes "
		         "mass-orthonormal "
		         "to %.1e, one even and one odd (%+d, %+d)",
		         k_star[i], f1, (f2 - f1) / f1, o, mg_girder_parity(g, 0),
		         mg_girder_parity(g, 1));
		mg_girder_destroy(g);
	}
}

/* A single span on two springs k: the closed-form shapes (symmetric and antisymmetric). */
static double spring_span_error(double k, int modes)
{
	struct mg_scene s = girder_scene(1, modes);
	set_springs(&s, 1, &k);
	enum mg_status st;
	struct mg_girder *g = mg_girder_create(&s, 0, &st);
	if (!g)
		return INFINITY;
	double L = g->length, worst = 0.0;
	for (int n = 0; n < mg_girder_mode_count(g); n++) {
		double b = beta_of(g, n), h = 0.5 * b * L;
		bool sym = mg_girder_parity(g, n) == 1;
		/* f(u), u from the middle; ratios of hyperbolics written without overflow */
		int pts = (int)(16.0 * b * L / MG_PI) + 64;
		double dot = 0.0, norm = 0.0;
		double *f = malloc(sizeof(double) * (size_t)(pts + 1));
		for (int i = 0; i <= pts; i++) {
			double x = L * i / pts, u = x - 0.5 * L;
			double ch = exp(b * fabs(u) - h) * (1.0 + exp(-2.0 * b * fabs(u))) /
			            (1.0 + exp(-2.0 * h));
			double sh = (u < 0 ? -1.0 : 1.0) * exp(b * fabs(u) - h) *
			            (1.0 - exp(-2.0 * b * fabs(u))) / (1.0 - exp(-2.0 * h));
			f[i] = sym ? cos(b * u) + cos(h) * ch : sin(b * u) + sin(h) * sh;
			double wgt = (i == 0 || i == pts) ? 0.5 : 1.0;
			dot += wgt * f[i] * shape(g, n, x);
			norm += wgt * f[i] * f[i];
		}
		double c = dot / norm; /* least-squares fit of the amplitude */
		for (int i = 0; i <= pts; i++)
			worst = fmax(worst, fabs(shape(g, n, L * i / pts) - c * f[i]));
		free(f);
	}
	double amp = sqrt(2.0 / (g->mass * L));
	mg_girder_destroy(g);
	return worst / amp;
}

static void test_spring_span(void)
{
	double worst = 0.0;
	for (int e = 0; e <= 12; e++) {
		double k = pow(10.0, e);
		worst = fmax(worst, spring_span_error(k, 200));
	}
	mg_check(worst < 1e-9,
	         "a span on two springs, 1..1e12 N/m, 200 modes: every shape = its closed form, "
	         "worst %.1e of sqrt(2/(m L))",
	         worst);
}

/* ---- an independent finite-element model: Hermite beam elements, consistent mass ---- */

/*
 * The lowest `want` frequencies (Hz) of a girder of `spans` equal spans of
 * length l on springs k (one value, N/m; INFINITY rigid) at every support,
 * by `per` cubic Hermite elements a span: K_e = EI/h^3 [12 6h -12 6h; ...],
 * M_e = m h/420 [156 22h 54 -13h; ...], a rigid support's w removed.
 */
static int fe_frequencies(int spans, double l, double EI, double m, double k, int per, int want,
                          double *f, double *lambda_max)
{
	int nodes = spans * per + 1, n = 2 * nodes;
	double *K = calloc((size_t)n * n, sizeof *K), *M = calloc((size_t)n * n, sizeof *M);
	double h = l / per;
	const double k0[4][4] = {{12, 6 * h, -12, 6 * h},
	                         {6 * h, 4 * h * h, -6 * h, 2 * h * h},
	                         {-12, -6 * h, 12, -6 * h},
	                         {6 * h, 2 * h * h, -6 * h, 4 * h * h}};
	const double m0[4][4] = {{156, 22 * h, 54, -13 * h},
	                         {22 * h, 4 * h * h, 13 * h, -3 * h * h},
	                         {54, 13 * h, 156, -22 * h},
	                         {-13 * h, -3 * h * h, -22 * h, 4 * h * h}};
	for (int e = 0; e < nodes - 1; e++)
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++) {
				K[(size_t)(2 * e + i) * n + 2 * e + j] +=
				    EI / (h * h * h) * k0[i][j];
				M[(size_t)(2 * e + i) * n + 2 * e + j] += m * h / 420.0 * m0[i][j];
			}
	/* supports every `per` nodes: a spring, or w removed (kept with a unit row) */
	int keep[2 * (48 + 1)], nk = 0;
	for (int v = 0; v < nodes; v++) {
		bool support = v % per == 0;
		if (support && !isinf(k))
			K[(size_t)(2 * v) * n + 2 * v] += k;
		if (!(support && isinf(k)))
			keep[nk++] = 2 * v;
		keep[nk++] = 2 * v + 1;
	}
	double *Kr = malloc(sizeof(double) * nk * nk), *Mr = malloc(sizeof(double) * nk * nk);
	double *w = malloc(sizeof(double) * nk);
	for (int i = 0; i < nk; i++)
		for (int j = 0; j < nk; j++) {
			Kr[i * nk + j] = K[(size_t)keep[i] * n + keep[j]];
			Mr[i * nk + j] = M[(size_t)keep[i] * n + keep[j]];
		}
	int info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', nk, Kr, nk, Mr, nk, w);
	int got = 0;
	for (int i = 0; info == 0 && i < want && i < nk; i++)
		f[got++] = sqrt(fmax(w[i], 0.0)) / (2 * MG_PI);
	*lambda_max = info == 0 ? w[nk - 1] : NAN;
	free(K);
	free(M);
	free(Kr);
	free(Mr);
	free(w);
	return got;
}

static void test_stiffness_grid(void)
{
	int fails = 0, unnamed = 0, compared = 0;
	double worst = 0.0, worst_k = 0.0;
	int worst_spans = 0;
	for (int spans = 1; spans <= 3; spans++)
		for (int i = 0; i <= 240; i++) { /* 20 a decade, 1 N/m .. 1e12 N/m */
			double k = pow(10.0, i / 20.0);
			struct mg_scene s = girder_scene(spans, spans == 1 ? 8 : 4);
			set_springs(&s, 1, &k);
			enum mg_status st;
			struct mg_girder *g = mg_girder_create(&s, 0, &st);
			if (!g) {
				if (fails++ < 5)
					printf("#  %d span(s) at k = %.4g N/m: %s\n", spans, k,
					       mg_status_str(st));
				continue;
			}
			for (int n = 0; n < mg_girder_mode_count(g); n++)
				unnamed += mg_girder_parity(g, n) == 0;
			if (i % 2 == 0) { /* against the finite elements, 10 a decade */
				double f[8], lmax;
				int nf =
				    fe_frequencies(spans, s.guideway.span_length, s.guideway.ei,
				                   s.guideway.mass, k, 48 / spans, 4, f, &lmax);
				for (int n = 0; n < nf && n < mg_girder_mode_count(g); n++) {
					/* on omega^2, less the FE's own rounding: dsygv's
					 * eigenvalues are exact to about eps lambda_max, which
					 * is all of a rigid-body mode on a 1 N/m spring */
					double w2 = pow(2 * MG_PI * mg_girder_frequency(g, n), 2);
					double w2fe = pow(2 * MG_PI * f[n], 2);
					double rel =
					    fmax(fabs(w2 - w2fe) - 1e3 * DBL_EPSILON * lmax, 0.0) /
					    (2.0 * w2fe);
					compared++;
					if (rel > worst) {
						worst = rel;
						worst_k = k;
						worst_spans = spans;
					}
				}
			}
			mg_girder_destroy(g);
		}
	mg_check(fails == 0,
	         "1, 2 and 3 spans on springs of 1 N/m .. 1e12 N/m (20 a decade): %d "
	         "of 723 without modes",
	         fails);
	mg_check(unnamed == 0, "those symmetric girders: %d modes named neither even nor odd",
	         unnamed);
	/* 48 Hermite elements a girder: the 4th mode has beta h < 0.27; the FE's own error
	 * is about (beta h)^4/300 = 1.8e-5 (measured: 1.6e-5, and 7.6e-7 at 96 elements,
	 * the h^4 rate) */
	mg_check(compared > 1400 && worst < 3e-5,
	         "their lowest 4 frequencies = a 48-element Hermite FE's: %d compared, worst "
	         "%.1e (%d span(s), %.3g N/m)",
	         compared, worst, worst_spans, worst_k);
}

int main(void)
{
	test_two_equal_spans();
	test_girders();
	test_missing_support();
	test_double_frequency();
	test_spring_span();
	test_stiffness_grid();
	return mg_check_done();
}
