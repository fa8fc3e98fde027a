/*
 * The Wittrick-Williams count of a girder's natural frequencies below a
 * trial one (docs/model.md sec. 6.5): J = J0 + s{K}, J0 the clamped-clamped
 * frequencies of the elements below it (closed form), s{K} the negative
 * eigenvalues of the girder's exact dynamic stiffness matrix, read off a
 * block LDL^T over the nodes or, where a part of the girder is near a
 * frequency of its own, the pivoted dense factorization (LAPACK
 * dsytrf_rook).  Spans near one of their own clamped frequencies are cut
 * into two elements so that no element sits on a pole of its K.
 */
#include "girder_count.h"
#include "lapack.h"
#include "mg.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* ---- the four basis functions of a segment ---- */

void girder_basis(double beta, double l, double xi, double D[4][4])
{
	double u = beta * xi, c = cos(u), s = sin(u), em = exp(-u), ep = exp(-beta * (l - xi));
	const double row[4][4] = {
	    {c, s, em, ep}, {-s, c, -em, ep}, {-c, -s, em, ep}, {s, -c, -em, ep}};
	memcpy(D, row, sizeof row);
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
	girder_basis(beta, l, 0.0, D0);
	girder_basis(beta, l, l, Dl);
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
	bool has_t[2 * MG_MAX_SPANS + 1]; /* false at a clamped support (M-6.5b) */
	double k[2 * MG_MAX_SPANS + 1];   /* spring under the node, N/m (0 at a cut) */
	double kr[2 * MG_MAX_SPANS + 1];  /* rotational spring, N m/rad (0 at a cut) */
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

static void make_nodes(const struct girder_supports *g, double beta, int rank, struct nodes *d)
{
	d->n = 0;
	for (int i = 0; i <= g->n_seg; i++) {
		int v = d->n++;
		d->k[v] = g->k[i];
		d->has_w[v] = !isinf(g->k[i]);
		d->kr[v] = g->kr[i];
		d->has_t[v] = !isinf(g->kr[i]);
		if (i == g->n_seg)
			break;
		double l = g->len[i], f = cut_fraction(beta * l, rank);
		d->len[v] = f * l;
		if (f < 1.0) {
			int h = d->n++;
			d->k[h] = d->kr[h] = 0.0;
			d->has_w[h] = d->has_t[h] = true;
			d->len[h] = (1.0 - f) * l;
		}
	}
}

/* A node's block (0 x 0, 1 x 1: theta or w; 2 x 2: w, theta), row-major in a[4]. */
struct block {
	int n;
	double a[4];
};

/* Negative eigenvalues of a symmetric block; -1 if it is singular or not finite. */
static int block_negatives(const struct block *b)
{
	if (b->n == 0)
		return 0;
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
	if (b->n == 0)
		return false;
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

/* The unknowns of node v: its w (or -1 at a rigid support) and its theta (or -1 clamped). */
static void node_unknowns(const struct nodes *d, int v, int *w, int *t)
{
	int at = 0;
	for (int u = 0; u < v; u++)
		at += d->has_w[u] + d->has_t[u];
	*w = d->has_w[v] ? at : -1;
	*t = d->has_t[v] ? at + d->has_w[v] : -1;
}

/*
 * The negative eigenvalues of the whole dynamic stiffness, assembled dense
 * and factored by LDL^T with rook pivoting (LAPACK dsytrf_rook, backward
 * stable: the inertia is exact for a matrix within rounding of this one);
 * -1 if D is exactly singular, -2 if out of memory.
 */
static int dense_negatives(const struct girder_supports *g, const struct nodes *d, double beta,
                           double r)
{
	int n = 0;
	for (int v = 0; v < d->n; v++)
		n += d->has_w[v] + d->has_t[v];
	if (n == 0) /* every node held: the elements' clamped frequencies are all */
		return 0;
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
		if (t >= 0) /* a moment k_r theta, in the scaled r theta and moment r^2/EI */
			a[(size_t)t * (size_t)n + (size_t)t] += d->kr[v] * r / g->ei;
	}
	neg = -1;
	if (mg_lapack()->dsytrf_rook(LAPACK_ROW_MAJOR, 'L', n, a, n, ipiv) != 0)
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
static int block_count(const struct girder_supports *g, const struct nodes *d, double beta,
                       double r, bool *unreliable)
{
	int neg = 0;
	struct block prev = {0}, cur = {0};
	int prev_dof[2] = {0, 1};
	double coupling[4] = {0};
	double K[4][4], k_len = -1.0; /* the last element's stiffness and its length */
	*unreliable = false;
	for (int v = 0; v < d->n && neg >= 0; v++) {
		/* node v's block: the element before it (its right end), the one after (left);
		 * dof[i] says which of (w, theta) its row i is */
		int dof[2] = {0, 0}, nd = 0;
		if (d->has_w[v])
			dof[nd++] = 0;
		if (d->has_t[v])
			dof[nd++] = 1;
		cur.n = nd;
		memset(cur.a, 0, sizeof cur.a);
		double before[4] = {0};
		for (int i = 0; i < nd; i++) /* the springs under the node */
			cur.a[i * nd + i] +=
			    dof[i] == 0 ? d->k[v] * r * r * r / g->ei : d->kr[v] * r / g->ei;
		if (v > 0) { /* K is element v - 1's */
			for (int i = 0; i < nd; i++)
				for (int j = 0; j < nd; j++)
					cur.a[i * nd + j] += K[2 + dof[i]][2 + dof[j]];
			for (int i = 0; i < prev.n; i++)
				for (int j = 0; j < nd; j++)
					coupling[i * nd + j] = K[prev_dof[i]][2 + dof[j]];
		}
		if (v + 1 < d->n) {
			if (d->len[v] != k_len) { /* alike spans share it */
				span_stiffness(beta, d->len[v], r, K);
				k_len = d->len[v];
			}
			for (int i = 0; i < nd; i++)
				for (int j = 0; j < nd; j++)
					cur.a[i * nd + j] += K[dof[i]][dof[j]];
		}
		memcpy(before, cur.a, sizeof before);
		if (v > 0 && prev.n > 0 && nd > 0) /* a node held in w and theta couples nothing */
			eliminate(&prev, coupling, &cur);
		struct block unreduced = {cur.n, {before[0], before[1], before[2], before[3]}};
		if (v + 1 < d->n && block_nearly_singular(&cur, &unreduced))
			*unreliable = true;
		int nb = block_negatives(&cur);
		neg = nb < 0 ? -1 : neg + nb;
		prev = cur;
		prev_dof[0] = dof[0];
		prev_dof[1] = nd > 1 ? dof[1] : 0;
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

int girder_count_below(const struct girder_supports *g, double beta, double r)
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
