/*
 * Exact natural modes of a continuous Bernoulli-Euler girder on point
 * supports, rigid or elastic, and its static line under the supports'
 * settlements (docs/model.md sec. 6.5-6.7).
 *
 * Frequencies: the Wittrick-Williams algorithm counts, for any trial
 * frequency, how many natural frequencies lie below it, J = J0 + s{K}: J0
 * the clamped-clamped frequencies of the spans below it (closed form), s{K}
 * the negative eigenvalues of the girder's exact dynamic stiffness matrix
 * (the signs of its LDL^T pivots).  Bisection on that count brackets every
 * frequency, however close two are, to a few ulp.  Shapes: the null vector
 * of the span-by-span coefficient system at that frequency, by inverse
 * iteration on its band LU (LAPACK dgbtrf/dgbtrs), mass-normalised with the
 * closed-form integrals of the basis products.
 */
#include "girder_impl.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- the four basis functions of a segment ---- */

/*
 * D[k][f] = beta^-k d^k f/dxi^k, k = 0..3, of f = cos(beta xi), sin(beta xi),
 * e^{-beta xi}, e^{-beta (l - xi)} at local xi on a segment of length l.
 */
static void basis(double beta, double l, double xi, double D[4][4])
{
	double u = beta * xi, c = cos(u), s = sin(u), em = exp(-u), ep = exp(-beta * (l - xi));
	const double row[4][4] = {
	    {c, s, em, ep}, {-s, c, -em, ep}, {-c, -s, em, ep}, {s, -c, -em, ep}};
	memcpy(D, row, sizeof row);
}

/* The mass Gram matrix of the basis on a segment: G[f][g] = integral of m f g dxi. */
static void gram(double beta, double l, double m, double G[4][4])
{
	double lam = beta * l, E = exp(-lam), c = cos(lam), s = sin(lam);
	double g11 = 0.5 * lam + 0.25 * sin(2.0 * lam), g22 = 0.5 * lam - 0.25 * sin(2.0 * lam);
	double g12 = 0.5 * s * s, g33 = 0.5 * (1.0 - E * E), g34 = lam * E;
	double g13 = 0.5 * (E * (s - c) + 1.0), g23 = 0.5 * (1.0 - E * (s + c));
	double g14 = 0.5 * ((s + c) - E), g24 = 0.5 * ((s - c) + E);
	const double row[4][4] = {
	    {g11, g12, g13, g14}, {g12, g22, g23, g24}, {g13, g23, g33, g34}, {g14, g24, g34, g33}};
	for (int i = 0; i < 4; i++)
		for (int j = 0; j < 4; j++)
			G[i][j] = m / beta * row[i][j];
}

int girder_segment(const struct mg_girder *g, double xi, double *local)
{
	int s = 0;
	while (s + 1 < g->n_seg && xi > g->seg_x[s + 1])
		s++;
	*local = xi - g->seg_x[s];
	return s;
}

void girder_mode_at(const struct mg_girder *g, int n, int s, double xi, double out[3])
{
	double D[4][4], beta = g->beta[n];
	basis(beta, g->len[s], xi, D);
	const double *c = g->coef + ((size_t)n * (size_t)g->n_seg + (size_t)s) * 4;
	double scale = 1.0;
	for (int k = 0; k < 3; k++) {
		out[k] =
		    scale * (c[0] * D[k][0] + c[1] * D[k][1] + c[2] * D[k][2] + c[3] * D[k][3]);
		scale *= beta;
	}
}

/* ---- counting the frequencies below beta (Wittrick-Williams) ---- */

/* Clamped-clamped frequencies of a span below lambda = beta l (Williams & Wittrick 1970). */
static int clamped_count(double lam)
{
	int j = (int)floor(lam / MG_PI);
	/* sgn(1 - cosh(lam) cos(lam)), times 2 e^-lam > 0 so that it never overflows */
	double e = exp(-lam), sigma = 2.0 * e - (1.0 + e * e) * cos(lam);
	int sg = sigma > 0.0 ? 1 : sigma < 0.0 ? -1 : 0;
	return j - (1 - ((j % 2) ? -sg : sg)) / 2;
}

/* Small n x n solve with partial pivoting: x = A^-1 b (A destroyed); false if singular. */
static bool solve_small(double *a, int n, double *b)
{
	for (int k = 0; k < n; k++) {
		int p = k;
		for (int i = k + 1; i < n; i++)
			if (fabs(a[i * n + k]) > fabs(a[p * n + k]))
				p = i;
		if (a[p * n + k] == 0.0)
			return false;
		for (int j = 0; j < n; j++) {
			double t = a[k * n + j];
			a[k * n + j] = a[p * n + j];
			a[p * n + j] = t;
		}
		double t = b[k];
		b[k] = b[p];
		b[p] = t;
		for (int i = k + 1; i < n; i++) {
			double f = a[i * n + k] / a[k * n + k];
			for (int j = k; j < n; j++)
				a[i * n + j] -= f * a[k * n + j];
			b[i] -= f * b[k];
		}
	}
	for (int i = n - 1; i >= 0; i--) {
		double acc = b[i];
		for (int j = i + 1; j < n; j++)
			acc -= a[i * n + j] * b[j];
		b[i] = acc / a[i * n + i];
	}
	return true;
}

/*
 * The exact dynamic stiffness of a span of length l at beta, in the scaled
 * unknowns (w0, r theta0, wl, r theta_l) and forces times r^3/EI (a positive
 * congruence: its eigenvalues keep their signs).  From the basis: K = F B^-1,
 * B the end displacements and F the end forces (EI w'''(0), -EI w''(0),
 * -EI w'''(l), EI w''(l)) of each basis function; below lambda = 0.01 the
 * basis is nearly dependent and K = K0 - omega^2 M (static and consistent
 * mass matrices) is exact to lambda^8.
 */
static void span_stiffness(double beta, double l, double r, double K[4][4])
{
	double lam = beta * l, p = r * beta;
	if (lam < 0.01) {
		double w2m_ei = pow(beta, 4.0); /* omega^2 m / EI */
		const double k0[4][4] = {{12, 6 * l, -12, 6 * l},
		                         {6 * l, 4 * l * l, -6 * l, 2 * l * l},
		                         {-12, -6 * l, 12, -6 * l},
		                         {6 * l, 2 * l * l, -6 * l, 4 * l * l}};
		const double m0[4][4] = {{156, 22 * l, 54, -13 * l},
		                         {22 * l, 4 * l * l, 13 * l, -3 * l * l},
		                         {54, 13 * l, 156, -22 * l},
		                         {-13 * l, -3 * l * l, -22 * l, 4 * l * l}};
		double sc[4] = {1.0, 1.0 / r, 1.0, 1.0 / r};
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++)
				K[i][j] = sc[i] * sc[j] * r * r * r *
				          (k0[i][j] / (l * l * l) - w2m_ei * l / 420.0 * m0[i][j]);
		return;
	}
	double D0[4][4], Dl[4][4];
	basis(beta, l, 0.0, D0);
	basis(beta, l, l, Dl);
	/* rows of B and F, columns the basis functions */
	double B[4][4], F[4][4];
	for (int f = 0; f < 4; f++) {
		B[0][f] = D0[0][f];
		B[1][f] = p * D0[1][f];
		B[2][f] = Dl[0][f];
		B[3][f] = p * Dl[1][f];
		F[0][f] = p * p * p * D0[3][f];
		F[1][f] = -p * p * D0[2][f];
		F[2][f] = -p * p * p * Dl[3][f];
		F[3][f] = p * p * Dl[2][f];
	}
	/* K B = F, i.e. B^T K^T = F^T: row i of K solves B^T x = (row i of F) */
	for (int i = 0; i < 4; i++) {
		double a[16], x[4];
		for (int j = 0; j < 4; j++) {
			x[j] = F[i][j];
			for (int q = 0; q < 4; q++)
				a[j * 4 + q] = B[q][j];
		}
		if (!solve_small(a, 4, x))
			x[0] = x[1] = x[2] = x[3] = INFINITY; /* at a clamped frequency itself */
		for (int j = 0; j < 4; j++)
			K[i][j] = x[j];
	}
	for (int i = 0; i < 4; i++)
		for (int j = i + 1; j < 4; j++)
			K[i][j] = K[j][i] = 0.5 * (K[i][j] + K[j][i]);
}

/* The girder's unknowns at its supports: w (unless rigid) and theta, in order. */
struct dofs {
	int n;
	int w[MG_MAX_SPANS + 1], t[MG_MAX_SPANS + 1]; /* -1: none (a rigid support's w) */
};

static void number_dofs(const struct mg_girder *g, struct dofs *d)
{
	d->n = 0;
	for (int i = 0; i <= g->n_seg; i++) {
		d->w[i] = isinf(g->k[i]) ? -1 : d->n++;
		d->t[i] = d->n++;
	}
}

/*
 * Negative pivots of the symmetric band matrix a (n x n, row-major, half
 * bandwidth 3) by LDL^T without interchanges, which is its count of negative
 * eigenvalues (Sylvester); -1 if a pivot is exactly zero or not finite.
 */
static int negative_pivots(double *a, int n)
{
	enum { P = 3 };
	int neg = 0;
	for (int k = 0; k < n; k++) {
		double d = a[k * n + k];
		if (d == 0.0 || !isfinite(d))
			return -1;
		neg += d < 0.0;
		int end = k + P < n - 1 ? k + P : n - 1;
		for (int i = k + 1; i <= end; i++) {
			double f = a[i * n + k] / d;
			if (f == 0.0)
				continue;
			for (int j = i; j <= end; j++)
				a[i * n + j] -= f * a[k * n + j];
			for (int j = i; j <= end; j++)
				a[j * n + i] = a[i * n + j];
		}
	}
	return neg;
}

/* J(beta): the girder's natural frequencies below omega(beta); work holds n x n. */
static int count_below(const struct mg_girder *g, const struct dofs *d, double beta, double r,
                       double *work)
{
	for (int attempt = 0; attempt < 4; attempt++) {
		int n = d->n, j0 = 0;
		memset(work, 0, sizeof(double) * (size_t)n * (size_t)n);
		for (int s = 0; s < g->n_seg; s++) {
			double K[4][4];
			span_stiffness(beta, g->len[s], r, K);
			j0 += clamped_count(beta * g->len[s]);
			int idx[4] = {d->w[s], d->t[s], d->w[s + 1], d->t[s + 1]};
			for (int i = 0; i < 4; i++)
				for (int j = 0; j < 4; j++)
					if (idx[i] >= 0 && idx[j] >= 0)
						work[idx[i] * n + idx[j]] += K[i][j];
		}
		for (int i = 0; i <= g->n_seg; i++)
			if (d->w[i] >= 0)
				work[d->w[i] * n + d->w[i]] += g->k[i] * r * r * r / g->ei;
		int neg = negative_pivots(work, n);
		if (neg >= 0)
			return j0 + neg;
		beta *= 1.0 + 1e-13; /* a pivot exactly at zero: look beside it */
	}
	return -1;
}

/* ---- shapes ---- */

enum { KL = 5, KU = 5, LDAB = 2 * KL + KU + 1 };

/* A(i, j) of the coefficient system in LAPACK's column-major band storage. */
static void band_set(double *ab, int i, int j, double v)
{
	ab[(size_t)j * LDAB + (size_t)(KL + KU + i - j)] = v;
}

/*
 * The 4 S conditions on the coefficients at beta (sec. 6.5): at each end the
 * moment and either w = 0 (rigid) or the spring's shear; at each interior
 * support continuity of w', w'' and either w = 0 on both sides (rigid) or
 * continuity of w and the shear jump k w.  In the dimensionless derivatives
 * D^k, with kappa = k / (EI beta^3).
 */
static void build_conditions(const struct mg_girder *g, double beta, double *ab)
{
	int S = g->n_seg;
	memset(ab, 0, sizeof(double) * (size_t)LDAB * (size_t)(4 * S));
	double b3 = beta * beta * beta;
	for (int i = 0; i <= S; i++) {
		bool rigid = isinf(g->k[i]);
		double kappa = rigid ? 0.0 : g->k[i] / (g->ei * b3);
		double DL[4][4], DR[4][4];
		int L = i - 1, R = i;
		if (L >= 0)
			basis(beta, g->len[L], g->len[L], DL);
		if (R < S)
			basis(beta, g->len[R], 0.0, DR);
		if (i == 0) {
			for (int f = 0; f < 4; f++) {
				band_set(ab, 0, f, rigid ? DR[0][f] : DR[2][f]);
				band_set(ab, 1, f, rigid ? DR[2][f] : DR[3][f] + kappa * DR[0][f]);
			}
		} else if (i == S) {
			int r0 = 4 * S - 2, c0 = 4 * L;
			for (int f = 0; f < 4; f++) {
				band_set(ab, r0, c0 + f, rigid ? DL[0][f] : DL[2][f]);
				band_set(ab, r0 + 1, c0 + f,
				         rigid ? DL[2][f] : -DL[3][f] + kappa * DL[0][f]);
			}
		} else {
			int r0 = 2 + 4 * (i - 1), cl = 4 * L, cr = 4 * R;
			for (int f = 0; f < 4; f++) {
				if (rigid) {
					band_set(ab, r0, cl + f, DL[0][f]);
					band_set(ab, r0 + 1, cr + f, DR[0][f]);
				} else {
					band_set(ab, r0, cl + f, DL[0][f]);
					band_set(ab, r0, cr + f, -DR[0][f]);
					band_set(ab, r0 + 1, cl + f, -DL[3][f] + kappa * DL[0][f]);
					band_set(ab, r0 + 1, cr + f, DR[3][f]);
				}
				band_set(ab, r0 + 2, cl + f, DL[1][f]);
				band_set(ab, r0 + 2, cr + f, -DR[1][f]);
				band_set(ab, r0 + 3, cl + f, DL[2][f]);
				band_set(ab, r0 + 3, cr + f, -DR[2][f]);
			}
		}
	}
}

/* The mass inner product of two coefficient vectors at beta. */
static double mass_dot(const struct mg_girder *g, double beta, const double *x, const double *y)
{
	double acc = 0.0;
	for (int s = 0; s < g->n_seg; s++) {
		double G[4][4];
		gram(beta, g->len[s], g->mass, G);
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++)
				acc += x[4 * s + i] * G[i][j] * y[4 * s + j];
	}
	return acc;
}

/* A reproducible start vector for inverse iteration. */
static void start_vector(double *x, int n, unsigned seed)
{
	unsigned long long st = 0x9e3779b97f4a7c15ull * (seed + 1u);
	for (int i = 0; i < n; i++) {
		st = st * 6364136223846793005ull + 1442695040888963407ull;
		x[i] = (double)(st >> 11) * 0x1p-53 - 0.5;
	}
}

/*
 * The coefficients of the modes n0 .. n0 + mult - 1, all at beta: the null
 * space of the conditions by inverse iteration on their band LU, each
 * vector made mass-orthogonal to the ones before it and mass-normalised.
 */
static bool find_shapes(struct mg_girder *g, double beta, int n0, int mult, double *ab, int *ipiv)
{
	int n = 4 * g->n_seg;
	build_conditions(g, beta, ab);
	if (LAPACKE_dgbtrf(LAPACK_COL_MAJOR, n, n, KL, KU, ab, LDAB, ipiv) < 0)
		return false;
	/* an exactly zero pivot (the root itself): replace it by a tiny one */
	for (int j = 0; j < n; j++) {
		double *u = &ab[(size_t)j * LDAB + (size_t)(KL + KU)];
		if (*u == 0.0)
			*u = 1e-300;
	}
	for (int m = 0; m < mult; m++) {
		double *x = g->coef + (size_t)(n0 + m) * (size_t)n;
		start_vector(x, n, (unsigned)(n0 + m));
		for (int it = 0; it < 3; it++) {
			if (LAPACKE_dgbtrs(LAPACK_COL_MAJOR, 'N', n, KL, KU, 1, ab, LDAB, ipiv, x,
			                   n) != 0)
				return false;
			for (int p = 0; p < m; p++) { /* against the modes of the same beta found */
				const double *y = g->coef + (size_t)(n0 + p) * (size_t)n;
				double c = mass_dot(g, beta, x, y);
				for (int i = 0; i < n; i++)
					x[i] -= c * y[i];
			}
			double norm = sqrt(mass_dot(g, beta, x, x));
			if (!(norm > 0.0) || !isfinite(norm))
				return false;
			for (int i = 0; i < n; i++)
				x[i] /= norm;
		}
	}
	return true;
}

/* phi at local xi (m from the girder's start). */
static double shape_value(const struct mg_girder *g, int n, double xi)
{
	double local, out[3];
	int s = girder_segment(g, xi, &local);
	girder_mode_at(g, n, s, local, out);
	return out[0];
}

/* Sign (the first lobe from the girder's start positive: mode n of a span is sin n pi x/L)
 * and parity. */
static void orient(struct mg_girder *g, int n, bool symmetric)
{
	enum { PER = 64 };
	double size = 0.0, first = 0.0;
	for (int s = 0; s < g->n_seg; s++)
		for (int i = 0; i < PER; i++)
			size = fmax(size, fabs(shape_value(
			                      g, n, g->seg_x[s] + (i + 0.5) / PER * g->len[s])));
	for (int s = 0; s < g->n_seg && first == 0.0; s++)
		for (int i = 0; i < PER && first == 0.0; i++) {
			double v = shape_value(g, n, g->seg_x[s] + (i + 0.5) / PER * g->len[s]);
			if (fabs(v) >= 0.5 * size)
				first = v;
		}
	if (first < 0.0) {
		double *c = g->coef + (size_t)n * (size_t)g->n_seg * 4;
		for (int i = 0; i < 4 * g->n_seg; i++)
			c[i] = -c[i];
	}
	g->parity[n] = 0;
	if (!symmetric)
		return;
	double even = 0.0, odd = 0.0;
	for (int i = 0; i < 31; i++) {
		double xi = (i + 0.37) / 31.0 * g->length;
		double a = shape_value(g, n, xi), b = shape_value(g, n, g->length - xi);
		even = fmax(even, fabs(a - b));
		odd = fmax(odd, fabs(a + b));
	}
	g->parity[n] = even < 1e-6 * size ? 1 : odd < 1e-6 * size ? -1 : 0;
}

/* ---- the static line (sec. 6.6) ---- */

/*
 * The girder's line under its support settlements alone: cubic between
 * supports (no load), w = s_i at a rigid support, the spring k_i (w_i - s_i)
 * at an elastic one; the static stiffness assembled and solved (LAPACK dgesv).
 */
static bool static_line(struct mg_girder *g)
{
	struct dofs d;
	d.n = 0;
	int S = g->n_seg;
	for (int i = 0; i <= S; i++) { /* every w and theta; rigid w fixed below */
		d.w[i] = d.n++;
		d.t[i] = d.n++;
	}
	int n = d.n;
	double *a = calloc((size_t)n * (size_t)n, sizeof *a), *b = calloc((size_t)n, sizeof *b);
	lapack_int *ipiv = calloc((size_t)n, sizeof *ipiv);
	bool ok = a && b && ipiv;
	if (ok) {
		for (int s = 0; s < S; s++) {
			double l = g->len[s], e = g->ei / (l * l * l);
			const double k0[4][4] = {{12, 6 * l, -12, 6 * l},
			                         {6 * l, 4 * l * l, -6 * l, 2 * l * l},
			                         {-12, -6 * l, 12, -6 * l},
			                         {6 * l, 2 * l * l, -6 * l, 4 * l * l}};
			int idx[4] = {d.w[s], d.t[s], d.w[s + 1], d.t[s + 1]};
			for (int i = 0; i < 4; i++)
				for (int j = 0; j < 4; j++)
					a[idx[i] + (size_t)idx[j] * n] +=
					    e * k0[i][j]; /* column-major */
		}
		for (int i = 0; i <= S; i++) {
			int w = d.w[i];
			if (isinf(g->k[i])) { /* w_i = s_i: the row becomes that equation */
				for (int j = 0; j < n; j++)
					a[w + (size_t)j * n] = 0.0;
				a[w + (size_t)w * n] = 1.0;
				b[w] = g->settle[i];
			} else {
				a[w + (size_t)w * n] += g->k[i];
				b[w] += g->k[i] * g->settle[i];
			}
		}
		ok = LAPACKE_dgesv(LAPACK_COL_MAJOR, n, 1, a, n, ipiv, b, n) == 0;
	}
	if (ok)
		for (int i = 0; i <= S; i++) {
			g->static_w[i] = b[d.w[i]];
			g->static_t[i] = b[d.t[i]];
		}
	free(a);
	free(b);
	free(ipiv);
	return ok;
}

/* ---- the modes ---- */

/* The n lowest frequencies by bisection on the count, and their shapes. */
static enum mg_status find_modes(struct mg_girder *g, int want)
{
	struct dofs d;
	number_dofs(g, &d);
	double r = g->length / g->n_seg;
	double *work = malloc(sizeof(double) * (size_t)d.n * (size_t)d.n);
	double *ab = malloc(sizeof(double) * (size_t)LDAB * (size_t)(4 * g->n_seg));
	lapack_int *ipiv = malloc(sizeof(lapack_int) * (size_t)(4 * g->n_seg));
	enum mg_status st = MG_OK;
	if (!work || !ab || !ipiv) {
		st = MG_ERR_NOMEM;
		goto done;
	}
	double shortest = g->len[0];
	for (int s = 1; s < g->n_seg; s++)
		shortest = fmin(shortest, g->len[s]);
	double hi = (want + 2) * MG_PI / shortest;
	int j_hi;
	while ((j_hi = count_below(g, &d, hi, r, work)) >= 0 && j_hi < want)
		hi *= 2.0;
	if (j_hi < 0) {
		st = MG_ERR_LAPACK;
		goto done;
	}
	double lo = 0.0;
	int j_lo = 0;
	bool symmetric = true;
	for (int s = 0; s < g->n_seg; s++)
		symmetric = symmetric && g->len[s] == g->len[g->n_seg - 1 - s];
	for (int i = 0; i <= g->n_seg; i++)
		symmetric = symmetric && g->k[i] == g->k[g->n_seg - i];
	g->n_modes = 0;
	while (g->n_modes < want) {
		/* the bracket [a, b] of the next frequency: J(a) <= n_modes < J(b) */
		double a = lo, b = hi;
		int ja = j_lo, jb = j_hi;
		for (int it = 0; it < 200 && b - a > 4e-16 * b; it++) {
			double mid = 0.5 * (a + b);
			int jm = count_below(g, &d, mid, r, work);
			if (jm < 0) {
				st = MG_ERR_LAPACK;
				goto done;
			}
			if (jm > g->n_modes) {
				b = mid;
				jb = jm;
			} else {
				a = mid;
				ja = jm;
			}
		}
		(void)ja;
		double beta = 0.5 * (a + b);
		int mult = jb - g->n_modes;
		if (mult > want - g->n_modes)
			mult = want - g->n_modes;
		for (int m = 0; m < mult; m++) {
			g->beta[g->n_modes + m] = beta;
			g->omega[g->n_modes + m] = beta * beta * sqrt(g->ei / g->mass);
		}
		if (!find_shapes(g, beta, g->n_modes, mult, ab, ipiv)) {
			st = MG_ERR_LAPACK;
			goto done;
		}
		for (int m = 0; m < mult; m++)
			orient(g, g->n_modes + m, symmetric);
		g->n_modes += mult;
		lo = b; /* J(b) >= n_modes now */
		j_lo = jb;
		if (j_lo > g->n_modes) /* b itself is past a further root: restart from a */
			lo = a, j_lo = g->n_modes;
	}
done:
	free(work);
	free(ab);
	free(ipiv);
	return st;
}

bool girder_same_modes(const struct mg_girder *a, const struct mg_girder *b)
{
	if (a->n_seg != b->n_seg || a->ei != b->ei || a->mass != b->mass)
		return false;
	for (int s = 0; s < a->n_seg; s++)
		if (a->len[s] != b->len[s])
			return false;
	for (int i = 0; i <= a->n_seg; i++)
		if (a->k[i] != b->k[i])
			return false;
	return true;
}

struct mg_girder *girder_create_like(const struct mg_scene *scene, int gi,
                                     const struct mg_girder *like, enum mg_status *status)
{
	*status = MG_ERR_NOMEM;
	struct mg_girder *g = calloc(1, sizeof *g);
	if (!g)
		return NULL;
	int first, count;
	mg_girder_spans(scene, gi, &first, &count);
	g->n_seg = count;
	g->first_span = first;
	g->x0 = mg_support_x(scene, first - 1);
	g->ei = scene->guideway.ei;
	g->mass = scene->guideway.mass;
	for (int s = 0; s < count; s++) {
		g->len[s] = mg_span_length_of(scene, first + s);
		g->seg_x[s + 1] = g->seg_x[s] + g->len[s];
	}
	g->length = g->seg_x[count];
	for (int i = 0; i <= count; i++) {
		g->k[i] = mg_support_stiffness(scene, first - 1 + i);
		g->settle[i] = mg_support_settlement(scene, first - 1 + i);
	}
	int want = count * scene->guideway.n_modes;
	size_t m1 = (size_t)(want > 0 ? want : 1);
	g->beta = calloc(m1, sizeof *g->beta);
	g->omega = calloc(m1, sizeof *g->omega);
	g->parity = calloc(m1, sizeof *g->parity);
	g->coef = calloc(m1 * (size_t)count * 4, sizeof *g->coef);
	if (!g->beta || !g->omega || !g->parity || !g->coef) {
		mg_girder_destroy(g);
		return NULL;
	}
	enum mg_status st = MG_OK;
	if (like && want == like->n_modes && girder_same_modes(g, like)) {
		g->n_modes = want;
		memcpy(g->beta, like->beta, m1 * sizeof *g->beta);
		memcpy(g->omega, like->omega, m1 * sizeof *g->omega);
		memcpy(g->parity, like->parity, m1 * sizeof *g->parity);
		memcpy(g->coef, like->coef, m1 * (size_t)count * 4 * sizeof *g->coef);
	} else if (want > 0) {
		st = find_modes(g, want);
	}
	if (st == MG_OK && !static_line(g))
		st = MG_ERR_LAPACK;
	if (st != MG_OK) {
		mg_girder_destroy(g);
		*status = st;
		return NULL;
	}
	*status = MG_OK;
	return g;
}

struct mg_girder *mg_girder_create(const struct mg_scene *scene, int gi, enum mg_status *status)
{
	return girder_create_like(scene, gi, NULL, status);
}

void mg_girder_destroy(struct mg_girder *g)
{
	if (!g)
		return;
	free(g->beta);
	free(g->omega);
	free(g->parity);
	free(g->coef);
	free(g);
}

int mg_girder_mode_count(const struct mg_girder *g)
{
	return g->n_modes;
}

double mg_girder_frequency(const struct mg_girder *g, int n)
{
	return g->omega[n] / (2.0 * MG_PI);
}

int mg_girder_parity(const struct mg_girder *g, int n)
{
	return g->parity[n];
}

void mg_girder_extent(const struct mg_girder *g, double *x0, double *length, int *first_span,
                      int *spans)
{
	if (x0)
		*x0 = g->x0;
	if (length)
		*length = g->length;
	if (first_span)
		*first_span = g->first_span;
	if (spans)
		*spans = g->n_seg;
}

void mg_girder_shape(const struct mg_girder *g, int n, double x, double out[3])
{
	double local;
	int s = girder_segment(g, x - g->x0, &local);
	girder_mode_at(g, n, s, local, out);
}

void mg_girder_static(const struct mg_girder *g, double x, double out[3])
{
	double local;
	int s = girder_segment(g, x - g->x0, &local);
	double l = g->len[s], t = local / l;
	double w0 = g->static_w[s], t0 = g->static_t[s], w1 = g->static_w[s + 1],
	       t1 = g->static_t[s + 1];
	double t2 = t * t, t3 = t2 * t;
	out[0] = (1 - 3 * t2 + 2 * t3) * w0 + l * (t - 2 * t2 + t3) * t0 + (3 * t2 - 2 * t3) * w1 +
	         l * (t3 - t2) * t1;
	out[1] = ((-6 * t + 6 * t2) * w0 + (6 * t - 6 * t2) * w1) / l + (1 - 4 * t + 3 * t2) * t0 +
	         (3 * t2 - 2 * t) * t1;
	out[2] = ((-6 + 12 * t) * w0 + (6 - 12 * t) * w1) / (l * l) +
	         ((-4 + 6 * t) * t0 + (6 * t - 2) * t1) / l;
}
