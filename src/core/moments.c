/*
 * Bending moments, shears and support reactions of the girders by the
 * mode-acceleration method (docs/model.md M-6.9):
 *
 *   M(x, t) = M_loads(x, t) + M_U(x) - sum_n r_n(x) (q''_n + (c_n/m) q'_n) / omega_n^2,
 *
 * r_n = -EI phi_n'' the moment of mode n per unit q_n (the shear likewise with
 * -EI phi_n'''), M_loads the exact static moment of the girder under the loads
 * now, M_U the moment of the settled girder's static line.  The run only
 * observes them: nothing here changes a step.
 *
 * M_loads is an exact static solve per girder: a beam of cubic elements with
 * nodes at its supports only (springs, rotational restraints and rigid
 * conditions there), factored once; a point load inside an element enters as
 * its consistent nodal loads P N_i(a), and the element's moment is the cubic's
 * plus the clamped-clamped element's own under the load, which together are
 * exact for point loads.
 */
#include "sim_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { BAND = 3 }; /* half-bandwidth of the girder's stiffness, w/theta order */
/* the rows kept per span: moment and shear at xi = 0, the moment at L/2, at L with the shear,
 * and the moments at the eighths i L/8, i = 1..7 (the largest along a girder) */
enum { ROW_M0, ROW_V0, ROW_MM, ROW_ML, ROW_VL, ROW_E1, ROWS = ROW_E1 + 7 };

/* One girder's static solver. */
struct sec_girder {
	int first, count; /* its route spans */
	int n;            /* unknowns 2 (count + 1): w_i, theta_i of each support */
	bool ok;          /* its stiffness is positive definite (a girder that stands) */
	double ei;
	double *chol; /* n x (BAND + 1): L(i, i - d) at [i (BAND + 1) + d] */
	double *rhs;  /* n: the loads' consistent nodal forces, then the solution */
	bool *fixed;  /* n: a rigid condition (w or theta held at 0) */
	bool loaded;  /* a load on it now */
	bool reached; /* a load has been on it: it may still vibrate (observed from then on) */
};

/* A load on a span now. */
struct sec_load {
	int span; /* 1..N, 0 off the girders */
	double a; /* m from the span's left support */
	double p; /* N, down */
	int node; /* -1 inside the span; else the support it sits on (0..N) */
};

struct sim_sections {
	int N, nm, n_girders;
	struct sec_girder *girder;
	int girder_of[MG_MAX_SPANS + 1];  /* span 1..N -> girder */
	double len[MG_MAX_SPANS + 1];     /* span 1..N's length, m */
	bool hinge[MG_MAX_SPANS + 1];     /* support j: a pinned end of the girder it is taken on */
	double line[MG_MAX_SPANS + 1][4]; /* U(0), U'(0), U(L), U'(L) of span 1..N (M-6.6) */
	double *rows;   /* N x ROWS x nm: r_n at xi = 0 (moment, shear), L/2, L (moment, shear) */
	double *g;      /* units x nm: (q'' + c q'/m) / omega^2 now */
	double *q;      /* units x nm: q now (the plain sums) */
	double *inv_w2; /* units x nm: 1 / omega_n^2, s^2 */
	double *c_w2;   /* units x nm: (c_n / m) / omega_n^2, s */
	int *unit_nm;   /* units: modes of each now (0 at rest) */
	unsigned *unit_mark; /* units: the stamp of the call that took its state */
	int solved_step;     /* the step solve_loads() last saw (+1: none yet) */
	unsigned stamp;
	int *unit_of; /* span 1..N -> unit */
	int n_units;
	double *scratch; /* 2 nm */
	int n_loads;
	struct sec_load load[MG_MAX_LOADS];
	/* the loads on span j now lie among lo[j] .. hi[j] (the train's are in order along it),
	 * when mark[j] is this call's stamp */
	int lo[MG_MAX_SPANS + 1], hi[MG_MAX_SPANS + 1];
	unsigned mark[MG_MAX_SPANS + 1], load_stamp;
	double set_m[MG_MAX_SPANS + 1][3]; /* the static line's moment at xi = 0, L/2, L */
	double set_v[MG_MAX_SPANS + 1][2]; /* its shear at xi = 0, L */
	double set_e[MG_MAX_SPANS + 1][7]; /* its moment at the eighths */
};

/* ---- the static solve ---- */

/* Cubic Hermite second and third derivatives at s in [0, h] for w_a, t_a, w_b, t_b. */
static void hermite_d23(double h, double s, double d2[4], double d3[4])
{
	double x = s / h, h2 = h * h, h3 = h2 * h;
	d2[0] = (-6.0 + 12.0 * x) / h2;
	d2[1] = (-4.0 + 6.0 * x) / h;
	d2[2] = (6.0 - 12.0 * x) / h2;
	d2[3] = (-2.0 + 6.0 * x) / h;
	d3[0] = 12.0 / h3;
	d3[1] = 6.0 / h2;
	d3[2] = -12.0 / h3;
	d3[3] = 6.0 / h2;
}

/* Cubic Hermite values at s in [0, h]: the consistent nodal load of a unit point load. */
static void hermite_n(double h, double s, double n[4])
{
	double x = s / h, x2 = x * x, x3 = x2 * x;
	n[0] = 1.0 - 3.0 * x2 + 2.0 * x3;
	n[1] = h * (x - 2.0 * x2 + x3);
	n[2] = 3.0 * x2 - 2.0 * x3;
	n[3] = h * (-x2 + x3);
}

static double *band_at(double *a, int i, int j)
{
	return &a[(size_t)i * (BAND + 1) + (size_t)(i - j)];
}

/* Cholesky of the band (lower, in place); false if not positive definite. */
static bool band_factor(double *a, int n)
{
	for (int j = 0; j < n; j++) {
		double d = *band_at(a, j, j);
		for (int k = j > BAND ? j - BAND : 0; k < j; k++)
			d -= *band_at(a, j, k) * *band_at(a, j, k);
		if (!(d > 0.0))
			return false;
		*band_at(a, j, j) = sqrt(d);
		for (int i = j + 1; i < n && i <= j + BAND; i++) {
			double v = *band_at(a, i, j);
			for (int k = i > BAND ? i - BAND : 0; k < j; k++)
				v -= *band_at(a, i, k) * *band_at(a, j, k);
			*band_at(a, i, j) = v / *band_at(a, j, j);
		}
	}
	return true;
}

static void band_solve(double *a, int n, double *b)
{
	for (int i = 0; i < n; i++) {
		for (int k = i > BAND ? i - BAND : 0; k < i; k++)
			b[i] -= *band_at(a, i, k) * b[k];
		b[i] /= *band_at(a, i, i);
	}
	for (int i = n - 1; i >= 0; i--) {
		for (int k = i + 1; k < n && k <= i + BAND; k++)
			b[i] -= *band_at(a, k, i) * b[k];
		b[i] /= *band_at(a, i, i);
	}
}

/* Girder gi's stiffness with its supports (M-6.5b), factored. */
static bool girder_init(struct sec_girder *g, const struct mg_scene *sc, int gi)
{
	mg_girder_spans(sc, gi, &g->first, &g->count);
	g->n = 2 * (g->count + 1);
	g->ei = sc->guideway.ei;
	g->chol = calloc((size_t)g->n * (BAND + 1), sizeof(double));
	g->rhs = calloc((size_t)g->n, sizeof(double));
	g->fixed = calloc((size_t)g->n, sizeof(bool));
	if (!g->chol || !g->rhs || !g->fixed)
		return false;
	for (int s = 0; s < g->count; s++) {
		double l = mg_span_length_of(sc, g->first + s), e = g->ei / (l * l * l);
		const double k0[4][4] = {{12, 6 * l, -12, 6 * l},
		                         {6 * l, 4 * l * l, -6 * l, 2 * l * l},
		                         {-12, -6 * l, 12, -6 * l},
		                         {6 * l, 2 * l * l, -6 * l, 4 * l * l}};
		for (int i = 0; i < 4; i++)
			for (int j = 0; j <= i; j++)
				*band_at(g->chol, 2 * s + i, 2 * s + j) += e * k0[i][j];
	}
	for (int i = 0; i <= g->count; i++) {
		int j = g->first - 1 + i;
		double k[2] = {mg_support_stiffness(sc, j), mg_support_rotation(sc, j)};
		for (int d = 0; d < 2; d++) {
			int at = 2 * i + d;
			if (!isinf(k[d])) {
				*band_at(g->chol, at, at) += k[d];
				continue;
			}
			g->fixed[at] = true; /* the row and column become the identity's */
			for (int c = at - BAND; c <= at + BAND; c++)
				if (c >= 0 && c < g->n)
					*band_at(g->chol, c > at ? c : at, c > at ? at : c) = 0.0;
			*band_at(g->chol, at, at) = 1.0;
		}
	}
	g->ok = band_factor(g->chol, g->n);
	return true;
}

/* The clamped-clamped element's own moment and shear at s under P at a (0 < a < h). */
static void fixed_element(double h, double a, double p, double s, double *m, double *v)
{
	double b = h - a, ra = p * b * b * (3.0 * a + b) / (h * h * h),
	       ma = -p * a * b * b / (h * h);
	bool past = s > a; /* at the load: its left side */
	*m += ma + ra * s - (past ? p * (s - a) : 0.0);
	*v += ra - (past ? p : 0.0);
}

/* The loads now, each on its span (M-7.6), and every loaded girder solved. */
/* Loads k = 0..n-1 at route x[k] on span[k] (1..N, else off the girders) with forces p[k]
 * (N, down) into x->load, and every loaded girder solved. */
static void solve_given(struct sim_sections *x, const struct mg_sim *s, int n, const double *pos,
                        const double *p, const int *span)
{
	x->solved_step = 0; /* mg_sim_mid_moment's cache: taken again */
	for (int gi = 0; gi < x->n_girders; gi++)
		x->girder[gi].loaded = false;
	x->n_loads = n;
	x->load_stamp++;
	for (int k = 0; k < n; k++) {
		struct sec_load *ld = &x->load[k];
		int j = span[k];
		ld->span = j >= 1 && j <= x->N ? j : 0;
		ld->p = p[k];
		if (!ld->span)
			continue;
		double l = x->len[j], a = pos[k] - s->support_x[j - 1];
		double tol = 1e-9 * l;
		a = a < 0.0 ? 0.0 : a > l ? l : a;
		ld->a = a;
		ld->node = a <= tol ? j - 1 : a >= l - tol ? j : -1;
		if (x->mark[j] != x->load_stamp) {
			x->mark[j] = x->load_stamp;
			x->lo[j] = k;
		}
		x->hi[j] = k;
		struct sec_girder *g = &x->girder[x->girder_of[j]];
		if (!g->loaded)
			memset(g->rhs, 0, sizeof(double) * (size_t)g->n);
		g->loaded = true;
		int seg = j - g->first;
		double nn[4];
		hermite_n(l, ld->node < 0 ? a : ld->node == j ? l : 0.0, nn);
		for (int i = 0; i < 4; i++)
			g->rhs[2 * seg + i] += ld->p * nn[i];
	}
	for (int gi = 0; gi < x->n_girders; gi++) {
		struct sec_girder *g = &x->girder[gi];
		if (!g->loaded || !g->ok)
			continue;
		for (int i = 0; i < g->n; i++)
			if (g->fixed[i])
				g->rhs[i] = 0.0;
		band_solve(g->chol, g->n, g->rhs);
	}
}

/* The sim's loads now, each on the span the step took it on (M-7.6; the same rule before the
 * first step). */
static void solve_loads(const struct mg_sim *s, struct sim_sections *x)
{
	int span[MG_MAX_LOADS];
	for (int k = 0; k < s->K; k++)
		span[k] = s->step > 0 ? s->on1[k] : sim_span_of(s, k, s->t);
	solve_given(x, s, s->K, s->x, s->G, span);
	for (int gi = 0; gi < x->n_girders;
	     gi++) /* the static crossing's loads are not the run's */
		x->girder[gi].reached = x->girder[gi].reached || x->girder[gi].loaded;
}

/* The loads' static moment and shear on span j at xi (M-6.9a). */
static void loads_at(const struct sim_sections *x, int j, double xi, double *m, double *v)
{
	*m = *v = 0.0;
	const struct sec_girder *g = &x->girder[x->girder_of[j]];
	if (!g->loaded)
		return;
	if (!g->ok) {
		*m = *v = NAN;
		return;
	}
	double l = x->len[j], d2[4], d3[4];
	hermite_d23(l, xi, d2, d3);
	const double *d = g->rhs + 2 * (j - g->first);
	for (int i = 0; i < 4; i++) {
		*m -= g->ei * d2[i] * d[i];
		*v -= g->ei * d3[i] * d[i];
	}
	if (x->mark[j] == x->load_stamp)
		for (int k = x->lo[j]; k <= x->hi[j]; k++)
			if (x->load[k].span == j && x->load[k].node < 0)
				fixed_element(l, x->load[k].a, x->load[k].p, xi, m, v);
}

/* The static line's moment and shear on span j at xi: its cubic from the ends (M-6.6). */
static void settlement_at(const struct sim_sections *x, int j, double xi, double *m, double *v)
{
	double d2[4], d3[4];
	hermite_d23(x->len[j], xi, d2, d3);
	*m = *v = 0.0;
	for (int i = 0; i < 4; i++) {
		*m -= x->girder[x->girder_of[j]].ei * d2[i] * x->line[j][i];
		*v -= x->girder[x->girder_of[j]].ei * d3[i] * x->line[j][i];
	}
}

/* ---- the modal parts ---- */

/* Unit u's q and (q'' + c q'/m) / omega^2 now. */
static void modal_unit(const struct mg_sim *s, struct sim_sections *x, int u)
{
	const double *q, *qd, *qdd, *w2, *c;
	int nm = s->ops->modal_state(s->guideway, u, &q, &qd, &qdd, &w2, &c);
	x->unit_nm[u] = nm;
	x->unit_mark[u] = x->stamp;
	double *g = x->g + (size_t)u * (size_t)x->nm, *qq = x->q + (size_t)u * (size_t)x->nm;
	for (int n = 0; n < nm; n++) {
		g[n] = (qdd[n] + c[n] * qd[n]) / w2[n];
		qq[n] = q[n];
	}
}

/* Every unit's. */
static void modal_now(const struct mg_sim *s, struct sim_sections *x)
{
	x->stamp++;
	for (int u = 0; u < x->n_units; u++)
		modal_unit(s, x, u);
}

/* sum r q (plain) and -sum r g (the correction) of span j's unit over a row r. */
static void modal_sums(const struct sim_sections *x, int j, const double *r, double *plain,
                       double *corr)
{
	int u = x->unit_of[j], nm = x->unit_nm[u];
	const double *g = x->g + (size_t)u * (size_t)x->nm, *q = x->q + (size_t)u * (size_t)x->nm;
	double a = 0.0, b = 0.0;
	for (int n = 0; n < nm; n++) {
		a += r[n] * q[n];
		b -= r[n] * g[n];
	}
	*plain = a;
	*corr = b;
}

/* The parts of a moment or shear into the one asked for. */
static double part_of(enum mg_section_part part, double loads, double settle, double plain,
                      double corr)
{
	switch (part) {
	case MG_SECTION_TOTAL: return loads + settle + corr;
	case MG_SECTION_MODAL: return settle + plain;
	case MG_SECTION_LOADS: return loads;
	case MG_SECTION_SETTLEMENT: return settle;
	case MG_SECTION_INERTIA: return corr;
	}
	return NAN;
}

/* ---- set-up ---- */

void sim_sections_destroy(struct sim_sections *x)
{
	if (!x)
		return;
	for (int gi = 0; x->girder && gi < x->n_girders; gi++) {
		free(x->girder[gi].chol);
		free(x->girder[gi].rhs);
		free(x->girder[gi].fixed);
	}
	free(x->girder);
	free(x->rows);
	free(x->g);
	free(x->q);
	free(x->inv_w2);
	free(x->c_w2);
	free(x->unit_nm);
	free(x->unit_mark);
	free(x->unit_of);
	free(x->scratch);
	free(x);
}

/* Span j's rows and its static line's ends. */
static void span_init(const struct mg_sim *s, struct sim_sections *x, int j)
{
	double l = x->len[j], xs[2] = {s->support_x[j - 1], s->support_x[j]}, u[2], ux[2];
	int on[2] = {j, j};
	s->ops->static_lines_on(s->guideway, 2, on, xs, u, ux);
	x->line[j][0] = u[0];
	x->line[j][1] = ux[0];
	x->line[j][2] = u[1];
	x->line[j][3] = ux[1];
	if (x->nm == 0)
		return;
	double *r = x->rows + (size_t)(j - 1) * ROWS * (size_t)x->nm, *junk = x->scratch;
	size_t nm = (size_t)x->nm;
	x->unit_of[j] =
	    s->ops->section_shapes(s->guideway, j, 0.0, r + ROW_M0 * nm, r + ROW_V0 * nm);
	s->ops->section_shapes(s->guideway, j, 0.5 * l, r + ROW_MM * nm, junk);
	s->ops->section_shapes(s->guideway, j, l, r + ROW_ML * nm, r + ROW_VL * nm);
	for (int i = 1; i <= 7; i++)
		s->ops->section_shapes(s->guideway, j, i * l / 8.0,
		                       r + (size_t)(ROW_E1 + i - 1) * nm, junk);
}

struct sim_sections *sim_sections_create(const struct mg_sim *s)
{
	struct sim_sections *x = calloc(1, sizeof *x);
	if (!x)
		return NULL;
	const struct mg_scene *sc = &s->scene;
	x->N = s->N;
	x->nm = s->nm;
	x->n_girders = mg_girder_count(sc);
	/* the units of the modal state: the paper's spans, or the girders */
	x->n_units = x->nm == 0 ? 0 : s->ops == &mg_guideway_spans ? x->N : x->n_girders;
	size_t nm = (size_t)(x->nm > 0 ? x->nm : 1), units = (size_t)(x->n_units + 1);
	x->girder = calloc((size_t)x->n_girders, sizeof *x->girder);
	x->rows = calloc((size_t)x->N * ROWS * nm, sizeof(double));
	x->g = calloc(units * nm, sizeof(double));
	x->q = calloc(units * nm, sizeof(double));
	x->inv_w2 = calloc(units * nm, sizeof(double));
	x->c_w2 = calloc(units * nm, sizeof(double));
	x->unit_nm = calloc(units, sizeof(int));
	x->unit_mark = calloc(units, sizeof(unsigned));
	x->unit_of = calloc((size_t)x->N + 1, sizeof(int));
	x->scratch = calloc(2 * nm, sizeof(double));
	bool ok = x->girder && x->rows && x->g && x->q && x->inv_w2 && x->c_w2 && x->unit_nm &&
	          x->unit_mark && x->unit_of && x->scratch;
	for (int gi = 0; ok && gi < x->n_girders; gi++)
		ok = girder_init(&x->girder[gi], sc, gi);
	if (!ok) {
		sim_sections_destroy(x);
		return NULL;
	}
	for (int j = 1; j <= x->N; j++) {
		x->girder_of[j] = mg_girder_of_span(sc, j);
		x->len[j] = mg_span_length_of(sc, j);
		span_init(s, x, j);
	}
	for (int u = 0; u < x->n_units; u++) { /* every mode's constants */
		const double *q, *qd, *qdd, *w2, *c;
		int un = s->ops->modal_state(s->guideway, u, &q, &qd, &qdd, &w2, &c);
		for (int n = 0; n < un; n++) {
			x->inv_w2[(size_t)u * nm + (size_t)n] = 1.0 / w2[n];
			x->c_w2[(size_t)u * nm + (size_t)n] = c[n] / w2[n];
		}
	}
	for (int j = 1; j <= x->N; j++) {
		double junk;
		settlement_at(x, j, 0.0, &x->set_m[j][0], &x->set_v[j][0]);
		settlement_at(x, j, 0.5 * x->len[j], &x->set_m[j][1], &junk);
		settlement_at(x, j, x->len[j], &x->set_m[j][2], &x->set_v[j][1]);
		for (int i = 1; i <= 7; i++)
			settlement_at(x, j, i * x->len[j] / 8.0, &x->set_e[j][i - 1], &junk);
	}
	for (int j = 0; j <= x->N; j++) { /* a girder's end on the side the moment is taken */
		const struct sec_girder *g = &x->girder[x->girder_of[j < x->N ? j + 1 : j]];
		bool end = j == g->first - 1 || j == g->first - 1 + g->count;
		x->hinge[j] = end && mg_support_rotation(sc, j) == 0.0;
	}
	return x;
}

/* ---- what the faces read ---- */

void mg_sim_section(const struct mg_sim *s, int span, double xi, enum mg_section_part part,
                    double *moment, double *shear)
{
	struct sim_sections *x = s->sections;
	solve_loads(s, x);
	modal_now(s, x);
	double ml, vl, mu, vu, mp = 0.0, mc = 0.0, vp = 0.0, vc = 0.0;
	loads_at(x, span, xi, &ml, &vl);
	settlement_at(x, span, xi, &mu, &vu);
	if (x->nm > 0) {
		double *r = calloc(2 * (size_t)x->nm, sizeof(double));
		if (!r) {
			mp = mc = vp = vc = NAN;
		} else {
			s->ops->section_shapes(s->guideway, span, xi, r, r + x->nm);
			modal_sums(x, span, r, &mp, &mc);
			modal_sums(x, span, r + x->nm, &vp, &vc);
		}
		free(r);
	}
	if (moment)
		*moment = part_of(part, ml, mu, mp, mc);
	if (shear)
		*shear = part_of(part, vl, vu, vp, vc);
}

/* Shear of span j (1..N; 0 or N + 1: none) at its left end (end 0) or right end (1). */
static double end_shear(const struct sim_sections *x, int j, int end, enum mg_section_part part)
{
	if (j < 1 || j > x->N)
		return 0.0;
	double l = x->len[j], ml, vl, vu = x->set_v[j][end], p = 0.0, c = 0.0;
	loads_at(x, j, end ? l : 0.0, &ml, &vl);
	if (x->nm > 0)
		modal_sums(x, j,
		           x->rows +
		               ((size_t)(j - 1) * ROWS + (end ? ROW_VL : ROW_V0)) * (size_t)x->nm,
		           &p, &c);
	return part_of(part, vl, vu, p, c);
}

/* The loads standing on support j (N): its reaction takes them whole. */
static double on_support(const struct sim_sections *x, int j)
{
	double p = 0.0;
	for (int i = j; i <= j + 1; i++)
		if (i >= 1 && i <= x->N && x->mark[i] == x->load_stamp)
			for (int k = x->lo[i]; k <= x->hi[i]; k++)
				if (x->load[k].span == i && x->load[k].node == j)
					p += x->load[k].p;
	return p;
}

/* Support j's reaction, the parts as in part: V(x_j+) - V(x_j-) and the loads on it. */
static double reaction(const struct sim_sections *x, int j, enum mg_section_part part)
{
	double r = end_shear(x, j + 1, 0, part) - end_shear(x, j, 1, part);
	if (part == MG_SECTION_TOTAL || part == MG_SECTION_LOADS)
		r += on_support(x, j);
	return r;
}

double mg_sim_reaction(const struct mg_sim *s, int support, enum mg_section_part part)
{
	struct sim_sections *x = s->sections;
	solve_loads(s, x);
	modal_now(s, x);
	return reaction(x, support, part);
}

/* Span j's moment at a kept row (xi = 0, L/2 or L). */
static double row_moment(const struct sim_sections *x, int j, int row, double xi)
{
	double ml, vl, p = 0.0, c = 0.0;
	double mu = row >= ROW_E1   ? x->set_e[j][row - ROW_E1]
	            : row == ROW_M0 ? x->set_m[j][0]
	            : row == ROW_MM ? x->set_m[j][1]
	                            : x->set_m[j][2];
	loads_at(x, j, xi, &ml, &vl);
	if (x->nm > 0)
		modal_sums(x, j, x->rows + ((size_t)(j - 1) * ROWS + (size_t)row) * (size_t)x->nm,
		           &p, &c);
	return ml + mu + c;
}

/* Which spans a step observes: those of the girders a load has reached, loaded now or in
 * the free vibration the train left (M-6.9); their units' modal state and that of the spans
 * beside them (the supports between) taken. */
static void observed(const struct mg_sim *s, struct sim_sections *x, bool *seen)
{
	x->stamp++;
	seen[0] = seen[x->N + 1] = false;
	for (int j = 1; j <= x->N; j++)
		seen[j] = x->girder[x->girder_of[j]].reached;
	for (int j = 1; j <= x->N; j++) {
		int u = x->unit_of[j];
		if (x->nm > 0 && (seen[j - 1] || seen[j] || seen[j + 1]) &&
		    x->unit_mark[u] != x->stamp)
			modal_unit(s, x, u);
	}
}

/* One section's moment m at route position at, into the girder's extremes. */
static void extreme(struct mg_sections *out, int gi, double m, double at)
{
	if (isnan(out->girder_max[gi]) || m > out->girder_max[gi]) {
		out->girder_max[gi] = m;
		out->girder_max_x[gi] = at;
	}
	if (isnan(out->girder_min[gi]) || m < out->girder_min[gi]) {
		out->girder_min[gi] = m;
		out->girder_min_x[gi] = at;
	}
}

/* Each observed girder's largest and smallest moment over its spans' ends, middles and
 * eighths, and where (M-6.9); out's mid-span and support moments taken first. */
static void girder_extremes(const struct mg_sim *s, const struct sim_sections *x, const bool *seen,
                            struct mg_sections *out)
{
	for (int gi = 0; gi < x->n_girders; gi++)
		out->girder_max[gi] = out->girder_min[gi] = out->girder_max_x[gi] =
		    out->girder_min_x[gi] = NAN;
	for (int j = 1; j <= x->N; j++) {
		if (!seen[j])
			continue;
		int gi = x->girder_of[j];
		double x0 = s->support_x[j - 1], l = x->len[j];
		/* the span's first end is the moment over support j - 1, taken there already; so
		 * is the last span's last end (the same row_moment(), the same bits) */
		extreme(out, gi, out->mid_moment[j - 1], x0 + 0.5 * l);
		extreme(out, gi, out->support_moment[j - 1], x0);
		extreme(out, gi,
		        j == x->N     ? out->support_moment[j]
		        : x->hinge[j] ? 0.0
		                      : row_moment(x, j, ROW_ML, l),
		        x0 + l);
		for (int i = 1; i <= 7; i++)
			if (i != 4)
				extreme(out, gi, row_moment(x, j, ROW_E1 + i - 1, i * l / 8.0),
				        x0 + i * l / 8.0);
	}
}

void mg_sim_sections(const struct mg_sim *s, struct mg_sections *out)
{
	struct sim_sections *x = s->sections;
	bool seen[MG_MAX_SPANS + 2];
	solve_loads(s, x);
	observed(s, x, seen);
	for (int j = 1; j <= x->N; j++)
		out->mid_moment[j - 1] = seen[j] ? row_moment(x, j, ROW_MM, 0.5 * x->len[j]) : NAN;
	for (int j = 0; j <= x->N; j++) {
		if (!seen[j] && !seen[j + 1]) {
			out->support_moment[j] = out->shear_left[j] = out->shear_right[j] =
			    out->reaction[j] = NAN;
			continue;
		}
		/* over a support: on the span it begins, the last on the span it ends */
		out->support_moment[j] = x->hinge[j] ? 0.0 /* M = 0 there, not its round-off */
		                         : j < x->N  ? row_moment(x, j + 1, ROW_M0, 0.0)
		                                     : row_moment(x, j, ROW_ML, x->len[j]);
		out->shear_left[j] = end_shear(x, j, 1, MG_SECTION_TOTAL);
		out->shear_right[j] = end_shear(x, j + 1, 0, MG_SECTION_TOTAL);
		out->reaction[j] = out->shear_right[j] - out->shear_left[j] + on_support(x, j);
	}
	girder_extremes(s, x, seen, out);
}

double mg_sim_mid_moment(const struct mg_sim *s, int span)
{
	struct sim_sections *x = s->sections;
	if (x->solved_step != s->step + 1) { /* the loads once a step, whoever asks first */
		solve_loads(s, x);
		x->stamp++;
		x->solved_step = s->step + 1;
	}
	int u = x->unit_of[span];
	if (x->nm > 0 && x->unit_mark[u] != x->stamp)
		modal_unit(s, x, u);
	return row_moment(x, span, ROW_MM, 0.5 * x->len[span]);
}

/* ---- the static crossing: the influence line's limit v -> 0 (M-6.9b) ---- */

/* The loads' static deflection (m, down) of span j at xi: the cubic's and the clamped span's
 * own under each load inside it. */
static double loads_deflection(const struct sim_sections *x, int j, double xi)
{
	const struct sec_girder *g = &x->girder[x->girder_of[j]];
	if (!g->loaded || !g->ok)
		return g->loaded ? NAN : 0.0;
	double l = x->len[j], n[4], u = 0.0;
	hermite_n(l, xi, n);
	const double *d = g->rhs + 2 * (j - g->first);
	for (int i = 0; i < 4; i++)
		u += n[i] * d[i];
	if (x->mark[j] == x->load_stamp)
		for (int k = x->lo[j]; k <= x->hi[j]; k++) {
			const struct sec_load *ld = &x->load[k];
			if (ld->span != j || ld->node >= 0)
				continue;
			double a = ld->a, b = l - a, y = xi <= a ? xi : l - xi,
			       aa = xi <= a ? a : b;
			double bb =
			    l - aa; /* the clamped span's closed form, mirrored past the load */
			u += ld->p * bb * bb * y * y * (3.0 * aa * l - (3.0 * aa + bb) * y) /
			     (6.0 * g->ei * l * l * l);
		}
	return u;
}

/* The train at rest with its front at xf: positions, forces and spans of its loads. */
static void train_at(const struct mg_sim *s, double xf, const double *g0, double *pos, int *span)
{
	for (int k = 0; k < s->K; k++) {
		pos[k] = xf + (s->x_start[k] - s->x_start[0]);
		span[k] = mg_span_at(&s->scene, pos[k]);
		(void)g0;
	}
}

/* Every span's static mid-span deflection and moment with the train's front at xf into
 * u[], m[], the larger kept in best (and where: at). */
static void static_sample(const struct mg_sim *s, struct sim_sections *x, const double *g0,
                          double xf, struct mg_static_crossing *c)
{
	double pos[MG_MAX_LOADS];
	int span[MG_MAX_LOADS];
	train_at(s, xf, g0, pos, span);
	solve_given(x, s, s->K, pos, g0, span);
	for (int j = 1; j <= x->N; j++) {
		if (!x->girder[x->girder_of[j]].loaded)
			continue;
		double u = loads_deflection(x, j, 0.5 * x->len[j]), m, v;
		loads_at(x, j, 0.5 * x->len[j], &m, &v);
		if (u > c->deflection[j - 1]) {
			c->deflection[j - 1] = u;
			c->deflection_at[j - 1] = xf;
		}
		if (m > c->moment[j - 1]) {
			c->moment[j - 1] = m;
			c->moment_at[j - 1] = xf;
		}
	}
}

void mg_sim_static_crossing(const struct mg_sim *s, struct mg_static_crossing *c)
{
	struct sim_sections *x = s->sections;
	const double *g0 = s->G; /* the loads at rest: the same loads the run starts with */
	double g[MG_MAX_LOADS];
	memcpy(g, g0, sizeof(double) * (size_t)s->K);
	for (int j = 0; j < x->N; j++) {
		c->deflection[j] = c->moment[j] = 0.0;
		c->deflection_at[j] = c->moment_at[j] = NAN;
		c->settlement_moment[j] = x->set_m[j + 1][1];
	}
	double route = s->support_x[x->N], train = s->x_start[0] - s->x_start[s->K - 1];
	double h = mg_shortest_span(&s->scene) / 64.0;
	int n = (int)ceil((route + train) / h);
	for (int i = 0; i <= n; i++) /* a scan of the train's front over the route */
		static_sample(s, x, g, i * h, c);
	/* the moment's influence is linear between a load at a support and one at the middle:
	 * its largest is with a load at the middle of the span (or a support), taken exactly */
	for (int j = 1; j <= x->N; j++)
		for (int k = 0; k < s->K; k++) {
			double mid = s->support_x[j - 1] + 0.5 * x->len[j];
			static_sample(s, x, g, mid - (s->x_start[k] - s->x_start[0]), c);
		}
	/* the deflection's is smooth: golden sections about each span's best sample */
	for (int j = 1; j <= x->N; j++) {
		if (isnan(c->deflection_at[j - 1]))
			continue;
		double a = c->deflection_at[j - 1] - h, b = c->deflection_at[j - 1] + h;
		const double r = 0.5 * (sqrt(5.0) - 1.0);
		for (int it = 0; it < 24; it++) { /* 2h 0.618^24: 4e-5 h */
			double p = b - r * (b - a), q = a + r * (b - a);
			struct mg_static_crossing tp = *c, tq = *c;
			tp.deflection[j - 1] = tq.deflection[j - 1] = -INFINITY;
			static_sample(s, x, g, p, &tp);
			static_sample(s, x, g, q, &tq);
			if (tp.deflection[j - 1] > tq.deflection[j - 1])
				b = q;
			else
				a = p;
		}
		static_sample(s, x, g, 0.5 * (a + b), c);
	}
	x->load_stamp++; /* the sim's own loads are taken again by the next call */
	x->solved_step = 0;
}
