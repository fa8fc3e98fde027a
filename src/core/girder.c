/*
 * Exact natural modes of a continuous Bernoulli-Euler girder on point
 * supports, rigid or elastic, and its static line under the supports'
 * settlements (docs/model.md sec. 6.5-6.7).
 *
 * Frequencies: bisection on the Wittrick-Williams count (girder_count.c),
 * a simple one then taken to the last bit on the sign of the determinant of
 * the span-by-span coefficient system.  Shapes: the null vector of that
 * system at the frequency, by inverse iteration on A^T A through its band
 * LU (LAPACK dgbtrf/dgbtrs), mass-normalised with the closed-form integrals
 * of the basis products; frequencies within 1e-9 found together.
 */
#include "girder_count.h"
#include "girder_impl.h"
#include "lapack.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- the four basis functions of a segment ---- */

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
	girder_basis(beta, g->len[s], xi, D);
	const double *c = g->coef + ((size_t)n * (size_t)g->n_seg + (size_t)s) * 4;
	double scale = 1.0;
	for (int k = 0; k < 3; k++) {
		out[k] =
		    scale * (c[0] * D[k][0] + c[1] * D[k][1] + c[2] * D[k][2] + c[3] * D[k][3]);
		scale *= beta;
	}
}

/* ---- shapes ---- */

enum { KL = 5, KU = 5, LDAB = 2 * KL + KU + 1 };

/* A(i, j) of the coefficient system in LAPACK's column-major band storage. */
static void band_set(double *ab, int i, int j, double v)
{
	ab[(size_t)j * LDAB + (size_t)(KL + KU + i - j)] = v;
}

/*
 * The weights (a, b) of a support's moment condition a D^2 -+ b D^1 (M-6.5b):
 * a = 1/(1 + rho), b = rho/(1 + rho), rho = k_r / (EI beta); (1, 0) pinned,
 * (0, 1) clamped, every entry at most 1 whatever k_r.
 */
static void moment_weights(double kr, double ei, double beta, double *a, double *b)
{
	double rho = kr / (ei * beta);
	*a = isinf(kr) ? 0.0 : 1.0 / (1.0 + rho);
	*b = isinf(kr) ? 1.0 : rho / (1.0 + rho);
}

/*
 * The 4 S conditions on the coefficients at beta (sec. 6.5): at each end the
 * moment (EI w'' = k_r w' at the left, -k_r w' at the right: zero if pinned,
 * w' = 0 if clamped) and either w = 0 (rigid) or the spring's shear; at each
 * interior support continuity of w', the moment jump EI (w''(left) -
 * w''(right)) = -k_r w', and either w = 0 on both sides (rigid) or continuity
 * of w and the shear jump k w.  In the dimensionless derivatives D^k, with
 * kappa = k / (EI beta^3).
 */
static void build_conditions(const struct mg_girder *g, double beta, double *ab)
{
	int S = g->n_seg;
	memset(ab, 0, sizeof(double) * (size_t)LDAB * (size_t)(4 * S));
	double b3 = beta * beta * beta;
	for (int i = 0; i <= S; i++) {
		bool rigid = isinf(g->k[i]);
		double kappa = rigid ? 0.0 : g->k[i] / (g->ei * b3), ma, mb;
		moment_weights(g->kr[i], g->ei, beta, &ma, &mb);
		double DL[4][4], DR[4][4];
		int L = i - 1, R = i;
		if (L >= 0)
			girder_basis(beta, g->len[L], g->len[L], DL);
		if (R < S)
			girder_basis(beta, g->len[R], 0.0, DR);
		if (i == 0) {
			for (int f = 0; f < 4; f++) {
				double mom = ma * DR[2][f] - mb * DR[1][f];
				band_set(ab, 0, f, rigid ? DR[0][f] : mom);
				band_set(ab, 1, f, rigid ? mom : DR[3][f] + kappa * DR[0][f]);
			}
		} else if (i == S) {
			int r0 = 4 * S - 2, c0 = 4 * L;
			for (int f = 0; f < 4; f++) {
				double mom = ma * DL[2][f] + mb * DL[1][f];
				band_set(ab, r0, c0 + f, rigid ? DL[0][f] : mom);
				band_set(ab, r0 + 1, c0 + f,
				         rigid ? mom : -DL[3][f] + kappa * DL[0][f]);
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
				band_set(ab, r0 + 3, cl + f, ma * DL[2][f] + mb * DL[1][f]);
				band_set(ab, r0 + 3, cr + f, -ma * DR[2][f]);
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

/* Each row of the band matrix scaled to a largest entry of 1 (the null space is unchanged). */
static void equilibrate_rows(double *ab, int n)
{
	for (int i = 0; i < n; i++) {
		int j0 = i - KL > 0 ? i - KL : 0, j1 = i + KU < n - 1 ? i + KU : n - 1;
		double big = 0.0;
		for (int j = j0; j <= j1; j++)
			big = fmax(big, fabs(ab[(size_t)j * LDAB + (size_t)(KL + KU + i - j)]));
		if (big > 0.0)
			for (int j = j0; j <= j1; j++)
				ab[(size_t)j * LDAB + (size_t)(KL + KU + i - j)] /= big;
	}
}

static void scale(double *x, int n, double f)
{
	for (int i = 0; i < n; i++)
		x[i] *= f;
}

static double norm2(const double *x, int n)
{
	double big = 0.0, acc = 0.0;
	for (int i = 0; i < n; i++)
		big = fmax(big, fabs(x[i]));
	if (!(big > 0.0) || !isfinite(big))
		return big;
	for (int i = 0; i < n; i++)
		acc += (x[i] / big) * (x[i] / big);
	return big * sqrt(acc);
}

/*
 * One step of inverse iteration on A^T A: x <- A^-1 A^-T x, made
 * mass-orthogonal to the modes of the same beta found before it (they lie
 * in the same null space) and mass-normalised.  Inverse iteration on A
 * alone converges to A's eigenvector of the eigenvalue nearest zero at the
 * ratio of its two smallest eigenvalues; on a non-normal A such as these
 * conditions that ratio can be near 1 (the antisymmetric modes of two equal
 * spans above the 13th kept up to 97 % of the start vector after three
 * steps), while on A^T A it is (sigma_min / sigma_2)^2, the singular
 * values', whatever A's eigenvectors do.
 */
static bool inverse_step(const struct mg_girder *g, double beta, const double *ab, const int *ipiv,
                         double *x, int n0, int m)
{
	int n = 4 * g->n_seg;
	if (mg_lapack()->dgbtrs(LAPACK_COL_MAJOR, 'T', n, KL, KU, 1, ab, LDAB, ipiv, x, n) != 0)
		return false;
	double y = norm2(x, n);
	if (!(y > 0.0) || !isfinite(y))
		return false;
	scale(x, n, 1.0 / y);
	if (mg_lapack()->dgbtrs(LAPACK_COL_MAJOR, 'N', n, KL, KU, 1, ab, LDAB, ipiv, x, n) != 0)
		return false;
	y = norm2(x, n);
	if (!(y > 0.0) || !isfinite(y))
		return false;
	scale(x, n, 1.0 / y);
	for (int p = 0; p < m; p++) {
		const double *q = g->coef + (size_t)(n0 + p) * (size_t)n;
		double c = mass_dot(g, beta, x, q);
		for (int i = 0; i < n; i++)
			x[i] -= c * q[i];
	}
	double norm = sqrt(mass_dot(g, beta, x, x));
	if (!(norm > 0.0) || !isfinite(norm))
		return false;
	scale(x, n, 1.0 / norm);
	return true;
}

/*
 * The coefficients of the modes n0 .. n0 + mult - 1, all at beta: the null
 * space of the conditions (rows equilibrated) by inverse iteration of
 * A^T A on their band LU, each vector made mass-orthogonal to the ones
 * before it and mass-normalised; iterated until a step changes no
 * coefficient by more than 1e-14 of the largest (at most 12 steps: at the
 * root sigma_min is a few ulp, so two steps usually suffice).
 */
static bool find_shapes(struct mg_girder *g, double beta, int n0, int mult, double *ab, int *ipiv)
{
	int n = 4 * g->n_seg;
	build_conditions(g, beta, ab);
	equilibrate_rows(ab, n);
	if (mg_lapack()->dgbtrf(LAPACK_COL_MAJOR, n, n, KL, KU, ab, LDAB, ipiv) < 0)
		return false;
	/* an exactly zero pivot (the root itself): a rounding-sized one in its place */
	for (int j = 0; j < n; j++) {
		double *u = &ab[(size_t)j * LDAB + (size_t)(KL + KU)];
		if (*u == 0.0)
			*u = 1e-18;
	}
	double *last = malloc(sizeof(double) * (size_t)n);
	if (!last)
		return false;
	bool ok = true;
	for (int m = 0; m < mult && ok; m++) {
		double *x = g->coef + (size_t)(n0 + m) * (size_t)n;
		start_vector(x, n, (unsigned)(n0 + m));
		for (int it = 0; it < 12 && ok; it++) {
			memcpy(last, x, sizeof(double) * (size_t)n);
			ok = inverse_step(g, beta, ab, ipiv, x, n0, m);
			double change = 0.0, big = 0.0, dot = 0.0;
			for (int i = 0; i < n; i++)
				dot += x[i] * last[i];
			double sg = dot < 0.0 ? -1.0 : 1.0;
			for (int i = 0; i < n; i++) {
				change = fmax(change, fabs(x[i] - sg * last[i]));
				big = fmax(big, fabs(x[i]));
			}
			if (it > 0 && change <= 1e-14 * big)
				break;
		}
	}
	free(last);
	return ok;
}

/*
 * The sign of det A(beta), A the conditions at beta (+1, -1; 0 if singular
 * or on failure), from its band LU: the product of U's diagonal and of the
 * row interchanges.
 */
static int det_sign(const struct mg_girder *g, double beta, double *ab, int *ipiv)
{
	int n = 4 * g->n_seg, sign = 1;
	build_conditions(g, beta, ab);
	if (mg_lapack()->dgbtrf(LAPACK_COL_MAJOR, n, n, KL, KU, ab, LDAB, ipiv) < 0)
		return 0;
	for (int j = 0; j < n; j++) {
		double u = ab[(size_t)j * LDAB + (size_t)(KL + KU)];
		if (u == 0.0 || !isfinite(u))
			return 0;
		sign *= (u < 0.0 ? -1 : 1) * (ipiv[j] != j + 1 ? -1 : 1);
	}
	return sign;
}

/*
 * A simple frequency to the last bit: bisection on the sign of det A(beta)
 * within 1e-9 of where the count put it.  The count's LDL^T is exact only
 * to a window that grows with the mode (a few 1e-11 of beta at 50 half
 * waves a span); det A, whose entries are all of order one, changes sign
 * within an ulp or two of the root.  beta is kept when det A does not
 * change sign over that window (a repeated frequency, or two within 1e-9).
 */
static double refine_root(const struct mg_girder *g, double beta, double *ab, int *ipiv)
{
	double lo = beta * (1.0 - 1e-7), hi = beta * (1.0 + 1e-7);
	int s_lo = det_sign(g, lo, ab, ipiv), s_hi = det_sign(g, hi, ab, ipiv);
	if (s_lo == 0 || s_hi == 0 || s_lo == s_hi)
		return beta;
	for (int it = 0; it < 64; it++) {
		double mid = 0.5 * (lo + hi);
		if (mid <= lo || mid >= hi)
			break;
		int s = det_sign(g, mid, ab, ipiv);
		if (s == 0)
			return mid;
		if (s == s_lo)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

/* phi at local xi (m from the girder's start). */
static double shape_value(const struct mg_girder *g, int n, double xi)
{
	double local, out[3];
	int s = girder_segment(g, xi, &local);
	girder_mode_at(g, n, s, local, out);
	return out[0];
}

/*
 * The coefficients on segment s of x -> phi(L - x), for the coefficients x
 * (all segments) of a shape at beta, from those of the mirror segment
 * S - 1 - s: with xi' = l - xi, cos(beta (l - xi)) = C cos(beta xi) +
 * S sin(beta xi), sin(beta (l - xi)) = S cos(beta xi) - C sin(beta xi)
 * (C, S = cos, sin of beta l), and the two exponentials swap.
 */
static void mirrored(const struct mg_girder *g, double beta, const double *x, int s, double out[4])
{
	int t = g->n_seg - 1 - s;
	const double *c = x + (size_t)t * 4;
	double bl = beta * g->len[t], C = cos(bl), Sn = sin(bl);
	out[0] = c[0] * C + c[1] * Sn;
	out[1] = c[0] * Sn - c[1] * C;
	out[2] = c[3];
	out[3] = c[2];
}

/*
 * The count modes first.. of a mirror-symmetric girder at one (repeated)
 * beta made even or odd: the even and odd parts of each, (x +- x mirrored)/2,
 * lie in the same null space, and of these 2 count vectors the count with
 * the largest mass norm left after the ones taken before (mass Gram-Schmidt)
 * replace the shapes, normalised.  Even and odd shapes of a symmetric girder
 * are mass-orthogonal; the shapes are kept as they are if fewer than count
 * parts carry a norm of 1e-3 or more.
 */
static void symmetric_basis(struct mg_girder *g, double beta, int first, int count)
{
	int n = 4 * g->n_seg, cand = 2 * count;
	double *v = malloc(sizeof(double) * (size_t)n * (size_t)(cand + count));
	if (!v)
		return;
	double *out = v + (size_t)n * (size_t)cand;
	for (int i = 0; i < count; i++) {
		const double *x = g->coef + (size_t)(first + i) * (size_t)n;
		double *e = v + (size_t)(2 * i) * (size_t)n, *o = e + n;
		for (int s = 0; s < g->n_seg; s++) {
			double m[4];
			mirrored(g, beta, x, s, m);
			for (int k = 0; k < 4; k++) {
				e[4 * s + k] = 0.5 * (x[4 * s + k] + m[k]);
				o[4 * s + k] = 0.5 * (x[4 * s + k] - m[k]);
			}
		}
	}
	int taken = 0;
	bool used[2 * MG_MAX_SPANS] = {false};
	while (taken < count) {
		int best = -1;
		double best_norm = 0.0;
		for (int c = 0; c < cand && c < 2 * MG_MAX_SPANS; c++) {
			if (used[c])
				continue;
			double *y = v + (size_t)c * (size_t)n;
			for (int p = 0; p < taken; p++) { /* against the ones taken */
				const double *q = out + (size_t)p * (size_t)n;
				double d = mass_dot(g, beta, y, q);
				for (int i = 0; i < n; i++)
					y[i] -= d * q[i];
			}
			double norm = sqrt(fmax(mass_dot(g, beta, y, y), 0.0));
			if (norm > best_norm) {
				best_norm = norm;
				best = c;
			}
		}
		if (best < 0 || best_norm < 1e-3)
			break;
		used[best] = true;
		double *y = v + (size_t)best * (size_t)n, *q = out + (size_t)taken * (size_t)n;
		for (int i = 0; i < n; i++)
			q[i] = y[i] / best_norm;
		taken++;
	}
	if (taken == count)
		memcpy(g->coef + (size_t)first * (size_t)n, out,
		       sizeof(double) * (size_t)n * count);
	free(v);
}

/*
 * +1 if mode n of a mirror-symmetric girder is even about its middle, -1
 * if odd, 0 if neither to 1e-8 of its largest coefficient: exact, from the
 * coefficients (every basis function is at most 1 on its segment).
 */
static int parity_of(const struct mg_girder *g, int n)
{
	double even = 0.0, odd = 0.0, size = 0.0;
	for (int s = 0; s < g->n_seg; s++) {
		const double *c = g->coef + ((size_t)n * (size_t)g->n_seg + (size_t)s) * 4;
		double m[4];
		mirrored(g, g->beta[n], g->coef + (size_t)n * (size_t)g->n_seg * 4, s, m);
		for (int i = 0; i < 4; i++) {
			size = fmax(size, fabs(c[i]));
			even = fmax(even, fabs(c[i] - m[i]));
			odd = fmax(odd, fabs(c[i] + m[i]));
		}
	}
	return even <= 1e-8 * size ? 1 : odd <= 1e-8 * size ? -1 : 0;
}

/*
 * Sign (the first lobe from the girder's start that reaches half the
 * largest |phi| positive: mode n of a span is sin n pi x/L) and parity.
 * |phi| is sampled 8 times a half wave of the mode, so that every lobe is
 * seen at 0.92 of its crest or more.
 */
static void orient(struct mg_girder *g, int n, bool symmetric)
{
	double size = 0.0, first = 0.0;
	for (int pass = 0; pass < 2 && first == 0.0; pass++)
		for (int s = 0; s < g->n_seg && (pass == 0 || first == 0.0); s++) {
			int per = (int)ceil(8.0 * g->beta[n] * g->len[s] / MG_PI) + 8;
			for (int i = 0; i < per; i++) {
				double v =
				    shape_value(g, n, g->seg_x[s] + (i + 0.5) / per * g->len[s]);
				if (pass == 0)
					size = fmax(size, fabs(v));
				else if (fabs(v) >= 0.5 * size) {
					first = v;
					break;
				}
			}
		}
	if (first < 0.0) {
		double *c = g->coef + (size_t)n * (size_t)g->n_seg * 4;
		for (int i = 0; i < 4 * g->n_seg; i++)
			c[i] = -c[i];
	}
	g->parity[n] = symmetric ? (signed char)parity_of(g, n) : 0;
}

/* ---- the static line (sec. 6.6) ---- */

/*
 * The girder's line under its support settlements alone: cubic between
 * supports (no load), w = s_i at a rigid support, the spring k_i (w_i - s_i)
 * at an elastic one, theta = 0 at a clamped one and the moment k_r theta at a
 * restrained one (M-6.6b); the static stiffness assembled and solved (LAPACK
 * dgesv).
 */
static bool static_line(struct mg_girder *g)
{
	int S = g->n_seg;
	int n = 2 * (S + 1); /* w_i at 2 i, theta_i at 2 i + 1; a rigid w fixed below */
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
			int idx[4] = {2 * s, 2 * s + 1, 2 * s + 2, 2 * s + 3};
			for (int i = 0; i < 4; i++)
				for (int j = 0; j < 4; j++)
					a[idx[i] + (size_t)idx[j] * n] +=
					    e * k0[i][j]; /* column-major */
		}
		for (int i = 0; i <= S; i++) {
			int w = 2 * i;
			if (isinf(g->k[i])) { /* w_i = s_i: the row becomes that equation */
				for (int j = 0; j < n; j++)
					a[w + (size_t)j * n] = 0.0;
				a[w + (size_t)w * n] = 1.0;
				b[w] = g->settle[i];
			} else {
				a[w + (size_t)w * n] += g->k[i];
				b[w] += g->k[i] * g->settle[i];
			}
			int t =
			    w + 1; /* the rotational restraint: to the foot, which does not turn */
			if (isinf(g->kr[i])) {
				for (int j = 0; j < n; j++)
					a[t + (size_t)j * n] = 0.0;
				a[t + (size_t)t * n] = 1.0;
			} else {
				a[t + (size_t)t * n] += g->kr[i];
			}
		}
		ok = mg_lapack()->dgesv(LAPACK_COL_MAJOR, n, 1, a, n, ipiv, b, n) == 0;
	}
	if (ok)
		for (int i = 0; i <= S; i++) {
			g->static_w[i] = b[2 * i];
			g->static_t[i] = b[2 * i + 1];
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
	double r = g->length / g->n_seg;
	const struct girder_supports supports = {g->n_seg, g->len, g->k, g->kr, g->ei};
	double *ab = malloc(sizeof(double) * (size_t)LDAB * (size_t)(4 * g->n_seg));
	lapack_int *ipiv = malloc(sizeof(lapack_int) * (size_t)(4 * g->n_seg));
	enum mg_status st = MG_OK;
	if (!ab || !ipiv) {
		st = MG_ERR_NOMEM;
		goto done;
	}
	double shortest = g->len[0];
	for (int s = 1; s < g->n_seg; s++)
		shortest = fmin(shortest, g->len[s]);
	double hi = (want + 2) * MG_PI / shortest;
	int j_hi;
	while ((j_hi = girder_count_below(&supports, hi, r)) >= 0 && j_hi < want)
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
		symmetric =
		    symmetric && g->k[i] == g->k[g->n_seg - i] && g->kr[i] == g->kr[g->n_seg - i];
	g->n_modes = 0;
	while (g->n_modes < want) {
		/* the bracket [a, b] of the next frequency: J(a) <= n_modes < J(b) */
		double a = lo, b = hi;
		int ja = j_lo, jb = j_hi;
		for (int it = 0; it < 200 && b - a > 4e-16 * b; it++) {
			double mid = 0.5 * (a + b);
			int jm = girder_count_below(&supports, mid, r);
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
		if (mult == 1)
			beta = refine_root(g, beta, ab, ipiv);
		if (mult > want - g->n_modes)
			mult = want - g->n_modes;
		/* within 1e-9 of the last frequency: one repeated frequency, its shapes found
		 * together (two separate null vectors of a nearly double root are any two
		 * vectors of its plane, not mass-orthogonal) */
		int first = g->n_modes;
		if (first > 0 && fabs(beta - g->beta[first - 1]) <= 1e-9 * beta) {
			beta = g->beta[first - 1];
			while (first > 0 && g->beta[first - 1] == beta)
				first--;
		}
		for (int m = 0; m < mult; m++) {
			g->beta[g->n_modes + m] = beta;
			g->omega[g->n_modes + m] = beta * beta * sqrt(g->ei / g->mass);
		}
		int count = g->n_modes + mult - first;
		if (!find_shapes(g, beta, first, count, ab, ipiv)) {
			st = MG_ERR_LAPACK;
			goto done;
		}
		if (symmetric && count > 1)
			symmetric_basis(g, beta, first, count);
		for (int m = first; m < first + count; m++)
			orient(g, m, symmetric);
		g->n_modes += mult;
		lo = b; /* J(b) >= n_modes now */
		j_lo = jb;
		if (j_lo > g->n_modes) /* b itself is past a further root: restart from a */
			lo = a, j_lo = g->n_modes;
	}
done:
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
		if (a->k[i] != b->k[i] || a->kr[i] != b->kr[i])
			return false;
	return true;
}

struct mg_girder *girder_create_like(const struct mg_scene *scene, int gi,
                                     const struct mg_girder *like, enum mg_status *status)
{
	/* the modes and the static line are LAPACK's: bound here, the callers below assume it */
	if (!mg_lapack()) {
		*status = MG_ERR_NO_LAPACK;
		return NULL;
	}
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
		g->kr[i] = mg_support_rotation(scene, first - 1 + i);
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
