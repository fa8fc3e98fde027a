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

/*
 * The count's elements.  A span whose beta l lies near one of its own
 * clamped-clamped frequencies (a pole of its dynamic stiffness, where K
 * grows without bound and the elimination loses every digit of the rest of
 * the matrix) is cut into two elements at a fraction f of its length
 * (f = 1/3, 2/5 or 2/7, whichever keeps both pieces furthest from their own
 * poles): the count is exact with any subdivision (Wittrick-Williams), so
 * J(beta) stays a step function of beta even where a girder's frequency sits
 * on a span's clamped one: soft supports (the free-free frequencies are the
 * clamped-clamped ones).  Not at 1/2: a symmetric span's antisymmetric modes
 * have a node there, where the half span's own (free-pinned) frequency
 * coincides with the girder's and two blocks of the elimination are
 * singular at once.  A retry (a block found exactly singular) takes the
 * next best cut.
 */
struct nodes {
	int n;                            /* supports plus the nodes cutting spans */
	bool has_w[2 * MG_MAX_SPANS + 1]; /* false at a rigid support: theta alone */
	double k[2 * MG_MAX_SPANS + 1];   /* spring under the node, N/m (0 at a cut) */
	double len[2 * MG_MAX_SPANS];     /* element e from node e to e + 1, m */
};

/* |1 - cosh(lam) cos(lam)| scaled by 2 e^-lam: about |cos lam| for large lam, 0 at a pole. */
static double pole_distance(double lam)
{
	double e = exp(-lam);
	return fabs(2.0 * e - (1.0 + e * e) * cos(lam));
}

/* The fraction a span of beta l = lam is cut at (1: not cut), the rank-th best. */
static double cut_fraction(double lam, int rank)
{
	enum { C = 4 };
	const double f[C] = {1.0, 1.0 / 3.0, 2.0 / 5.0, 2.0 / 7.0};
	double score[C];
	for (int i = 0; i < C; i++)
		score[i] = i == 0
		               ? pole_distance(lam)
		               : fmin(pole_distance(f[i] * lam), pole_distance((1.0 - f[i]) * lam));
	if (rank == 0 && score[0] >= 0.25)
		return 1.0;
	bool used[C] = {false};
	int pick = 0;
	for (int r = 0; r <= rank % C; r++) {
		pick = -1;
		for (int i = 0; i < C; i++)
			if (!used[i] && (pick < 0 || score[i] > score[pick]))
				pick = i;
		used[pick] = true;
	}
	return f[pick];
}

static void make_nodes(const struct mg_girder *g, double beta, int rank, struct nodes *d)
{
	d->n = 0;
	for (int i = 0; i <= g->n_seg; i++) {
		int v = d->n++;
		d->k[v] = g->k[i];
		d->has_w[v] = !isinf(g->k[i]);
		if (i == g->n_seg)
			break;
		double l = g->len[i], f = cut_fraction(beta * l, rank);
		d->len[v] = f * l;
		if (f < 1.0) {
			int h = d->n++;
			d->k[h] = 0.0;
			d->has_w[h] = true;
			d->len[h] = (1.0 - f) * l;
		}
	}
}

/* A node's block (1 x 1: theta; 2 x 2: w, theta), row-major in a[4]. */
struct block {
	int n;
	double a[4];
};

/* Negative eigenvalues of a symmetric block; -1 if it is singular or not finite. */
static int block_negatives(const struct block *b)
{
	if (b->n == 1)
		return b->a[0] == 0.0 || !isfinite(b->a[0]) ? -1 : b->a[0] < 0.0;
	double det = b->a[0] * b->a[3] - b->a[1] * b->a[2];
	if (det == 0.0 || !isfinite(det))
		return -1;
	return det < 0.0 ? 1 : b->a[0] + b->a[3] < 0.0 ? 2 : 0;
}

/* True if block b is singular to 6 digits against the block it was reduced from. */
static bool block_nearly_singular(const struct block *b, const struct block *unreduced)
{
	if (b->n == 1)
		return fabs(b->a[0]) < 1e-6 * fabs(unreduced->a[0]);
	double det = b->a[0] * b->a[3] - b->a[1] * b->a[2];
	return fabs(det) < 1e-6 * (fabs(b->a[0] * b->a[3]) + fabs(b->a[1] * b->a[2]));
}

/*
 * d <- d - c^T p^-1 c: the Schur complement that carries the elimination of
 * the node before (block p, coupling c: p.n x d.n, row-major) into d.
 */
static void eliminate(const struct block *p, const double c[4], struct block *d)
{
	double inv[4];
	if (p->n == 1) {
		inv[0] = 1.0 / p->a[0];
	} else {
		double det = p->a[0] * p->a[3] - p->a[1] * p->a[2];
		inv[0] = p->a[3] / det;
		inv[1] = -p->a[1] / det;
		inv[2] = -p->a[2] / det;
		inv[3] = p->a[0] / det;
	}
	for (int i = 0; i < d->n; i++)
		for (int j = 0; j < d->n; j++) {
			double acc = 0.0;
			for (int k = 0; k < p->n; k++)
				for (int l = 0; l < p->n; l++)
					acc +=
					    c[k * d->n + i] * inv[k * p->n + l] * c[l * d->n + j];
			d->a[i * d->n + j] -= acc;
		}
}

/* The unknowns of node v: its w (or -1 at a rigid support) and its theta. */
static void node_unknowns(const struct nodes *d, int v, int *w, int *t)
{
	int at = 0;
	for (int u = 0; u < v; u++)
		at += d->has_w[u] ? 2 : 1;
	*w = d->has_w[v] ? at : -1;
	*t = d->has_w[v] ? at + 1 : at;
}

/*
 * The negative eigenvalues of the whole dynamic stiffness, assembled dense
 * and factored by LDL^T with rook pivoting (LAPACK dsytrf_rook, backward
 * stable: the inertia is exact for a matrix within rounding of this one);
 * -1 if D is exactly singular, -2 if out of memory.
 */
static int dense_negatives(const struct mg_girder *g, const struct nodes *d, double beta, double r)
{
	int n = 0;
	for (int v = 0; v < d->n; v++)
		n += d->has_w[v] ? 2 : 1;
	double *a = calloc((size_t)n * (size_t)n, sizeof *a);
	lapack_int *ipiv = malloc(sizeof *ipiv * (size_t)n);
	int neg = -2;
	if (!a || !ipiv)
		goto done;
	for (int e = 0; e + 1 < d->n; e++) {
		double K[4][4];
		span_stiffness(beta, d->len[e], r, K);
		int idx[4];
		node_unknowns(d, e, &idx[0], &idx[1]);
		node_unknowns(d, e + 1, &idx[2], &idx[3]);
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++)
				if (idx[i] >= 0 && idx[j] >= 0)
					a[(size_t)idx[i] * (size_t)n + (size_t)idx[j]] += K[i][j];
	}
	for (int v = 0; v < d->n; v++) {
		int w, t;
		node_unknowns(d, v, &w, &t);
		if (w >= 0)
			a[(size_t)w * (size_t)n + (size_t)w] += d->k[v] * r * r * r / g->ei;
	}
	neg = -1;
	if (LAPACKE_dsytrf_rook(LAPACK_ROW_MAJOR, 'L', n, a, n, ipiv) != 0)
		goto done;
	neg = 0;
	for (int k = 0; k < n; k++) {
		double d11 = a[(size_t)k * (size_t)n + (size_t)k];
		if (ipiv[k] > 0) { /* a 1 x 1 block */
			neg += d11 < 0.0;
			continue;
		}
		/* a 2 x 2 block in rows k, k + 1 */
		double d21 = a[(size_t)(k + 1) * (size_t)n + (size_t)k];
		double d22 = a[(size_t)(k + 1) * (size_t)n + (size_t)(k + 1)];
		double det = d11 * d22 - d21 * d21;
		neg += det < 0.0 ? 1 : d11 + d22 < 0.0 ? 2 : 0;
		k++;
	}
done:
	free(a);
	free(ipiv);
	return neg;
}

/*
 * The negative eigenvalues of the dynamic stiffness over the nodes by block
 * LDL^T: the matrix is block tridiagonal, a node's w and theta one block, so
 * that a small w-w entry beside a large w-theta one (a free end near a
 * frequency of its own) costs no digits, as it does with scalar pivots taken
 * in order.  Without pivoting this is exact only while no block but the
 * last is nearly singular; *unreliable says when one was (a part of the
 * girder near a frequency of its own that the whole is near too: a soft end
 * whose free-free and clamped-free frequencies agree to e^-lambda).
 */
static int block_count(const struct mg_girder *g, const struct nodes *d, double beta, double r,
                       bool *unreliable)
{
	int neg = 0;
	struct block prev = {0}, cur = {0};
	double coupling[4] = {0};
	double K[4][4], k_len = -1.0; /* the last element's stiffness and its length */
	*unreliable = false;
	for (int v = 0; v < d->n && neg >= 0; v++) {
		/* node v's block: the element before it (its right end), the one after (left) */
		cur.n = d->has_w[v] ? 2 : 1;
		memset(cur.a, 0, sizeof cur.a);
		int off = d->has_w[v] ? 0 : 1; /* which of (w, theta) the block starts at */
		double before[4] = {0};
		if (d->has_w[v])
			cur.a[0] += d->k[v] * r * r * r / g->ei;
		if (v > 0) { /* K is element v - 1's */
			for (int i = 0; i < cur.n; i++)
				for (int j = 0; j < cur.n; j++)
					cur.a[i * cur.n + j] += K[2 + off + i][2 + off + j];
			int poff = prev.n == 2 ? 0 : 1;
			for (int i = 0; i < prev.n; i++)
				for (int j = 0; j < cur.n; j++)
					coupling[i * cur.n + j] = K[poff + i][2 + off + j];
		}
		if (v + 1 < d->n) {
			if (d->len[v] != k_len) { /* alike spans share it */
				span_stiffness(beta, d->len[v], r, K);
				k_len = d->len[v];
			}
			for (int i = 0; i < cur.n; i++)
				for (int j = 0; j < cur.n; j++)
					cur.a[i * cur.n + j] += K[off + i][off + j];
		}
		memcpy(before, cur.a, sizeof before);
		if (v > 0)
			eliminate(&prev, coupling, &cur);
		struct block unreduced = {cur.n, {before[0], before[1], before[2], before[3]}};
		if (v + 1 < d->n && block_nearly_singular(&cur, &unreduced))
			*unreliable = true;
		int nb = block_negatives(&cur);
		neg = nb < 0 ? -1 : neg + nb;
		prev = cur;
	}
	return neg;
}

/*
 * J(beta): the girder's natural frequencies below omega(beta), J0 plus the
 * negative eigenvalues of the dynamic stiffness (Sylvester's law of
 * inertia): by block elimination over the nodes (O(spans)), or where that
 * is unreliable the dense pivoted factorization.  -1 if no count could be
 * had (out of memory, or singular at and beside beta).
 */
enum { DENSE_MOST = 96 }; /* unknowns up to which an unreliable count is taken again densely */

static int count_below(const struct mg_girder *g, double beta, double r)
{
	for (int attempt = 0; attempt < 4; attempt++) {
		struct nodes d;
		make_nodes(g, beta, attempt, &d);
		int j0 = 0;
		for (int e = 0; e + 1 < d.n; e++)
			j0 += clamped_count(beta * d.len[e]);
		bool unreliable;
		int neg = block_count(g, &d, beta, r, &unreliable);
		/* or a block singular (a part's frequency, or the whole's); the dense factorization
		 * costs unknowns^3/3, so a long girder keeps the block count and moves beside */
		if ((unreliable || neg < 0) && 2 * d.n <= DENSE_MOST)
			neg = dense_negatives(g, &d, beta, r);
		if (neg == -2)
			return -1;
		if (neg >= 0)
			return j0 + neg;
		beta *= 1.0 + pow(100.0, attempt) * 1e-13; /* singular: look beside it */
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
	if (LAPACKE_dgbtrs(LAPACK_COL_MAJOR, 'T', n, KL, KU, 1, ab, LDAB, ipiv, x, n) != 0)
		return false;
	double y = norm2(x, n);
	if (!(y > 0.0) || !isfinite(y))
		return false;
	scale(x, n, 1.0 / y);
	if (LAPACKE_dgbtrs(LAPACK_COL_MAJOR, 'N', n, KL, KU, 1, ab, LDAB, ipiv, x, n) != 0)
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
	if (LAPACKE_dgbtrf(LAPACK_COL_MAJOR, n, n, KL, KU, ab, LDAB, ipiv) < 0)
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
	if (LAPACKE_dgbtrf(LAPACK_COL_MAJOR, n, n, KL, KU, ab, LDAB, ipiv) < 0)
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
 * at an elastic one; the static stiffness assembled and solved (LAPACK dgesv).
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
		}
		ok = LAPACKE_dgesv(LAPACK_COL_MAJOR, n, 1, a, n, ipiv, b, n) == 0;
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
	while ((j_hi = count_below(g, hi, r)) >= 0 && j_hi < want)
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
			int jm = count_below(g, mid, r);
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
