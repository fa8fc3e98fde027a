/*
 * The open loop of bode.c with its girder's modes reached only through the
 * magnets (docs/model.md sec. 8.3.1): at each frequency the C K x C K
 * receptance G(j w) = sum_i phi_i phi_i^T / (w_i^2 - w^2 + j w c_i), the
 * vehicle's Schur complement S(j w) = j w I - A_vv - (P + j w Q) G F, and
 * L(j w) from an nv x nv solve; the closed loop's right half-plane poles by
 * the argument principle on det S / det(j w I - A_vv) and on det(I + g
 * L_all) / det(I + L_all), never the eigenvalues of the whole matrix.
 */
#include "bode_impl.h"
#include "control.h"
#include "lapack.h"
#include "mg.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The base frequency grid of the counts: log-spaced, per decade, from F_LO Hz. */
#define PER_DECADE 100
#define F_LO 1e-4
#define TURN_MAX (MG_PI / 2.0) /* a step's largest trusted phase change, rad */
#define MAX_DEPTH 48           /* halvings of a grid step where the phase turns fast */

struct mg_bode_eval {
	struct mg_bode_probe p;
	int non, npair;
	int *on;             /* non: the magnets on the girder (train index) */
	int *pair;           /* npair x 2: their pairs m <= n */
	double *prod;        /* npair x nm: phi_mi phi_ni */
	double *dr, *di;     /* nm: 1 / (w_i^2 - w^2 + j w c_i) */
	double *a1, *aall;   /* np x np: the single loop broken, every loop broken */
	double complex *G;   /* kt x kt */
	double complex *H;   /* kt x nv: G F */
	double complex *S;   /* nv x nv */
	double complex *X;   /* nv x kt */
	double complex *Lm;  /* kt x kt: every loop's L */
	double complex *U;   /* kt x kt: the girder's u per broken input */
	int nb;              /* base grid points */
	double *wb;          /* nb: rad/s */
	double complex *rho; /* nb: det S_cl / det(j w I - A_vv) / |.| */
	double complex *lam; /* nb x kt: eigenvalues of every loop's L */
	int z_nominal;       /* right half-plane poles at the nominal gains; -2 not yet */
	int z_vv1;           /* the vehicle block's, there */
	double complex *mu1; /* 2 nv: the vehicle block's eigenvalues there, room for another g */
};

/* G(j w) into e->G (the on-girder magnets' entries; the others stay 0). */
static void receptance(struct mg_bode_eval *e, double w)
{
	int nm = e->p.nm, kt = e->p.kt;
	for (int i = 0; i < nm; i++) {
		double re = e->p.omega[i] * e->p.omega[i] - w * w, im = w * e->p.damp[i];
		double r2 = re * re + im * im; /* 1 / (re + j im) without a complex division */
		e->dr[i] = re / r2;
		e->di[i] = -im / r2;
	}
	for (int p = 0; p < e->npair; p++) {
		const double *pr = e->prod + (size_t)p * nm;
		double sr = 0.0, si = 0.0;
		for (int i = 0; i < nm; i++) {
			sr += pr[i] * e->dr[i];
			si += pr[i] * e->di[i];
		}
		int m = e->pair[2 * p], n = e->pair[2 * p + 1];
		e->G[(size_t)m * kt + n] = e->G[(size_t)n * kt + m] = sr + I * si;
	}
}

/* H = G F and S = j w I - A_vv - (P + j w Q) H of the probe-form a (receptance() first). */
static void schur(struct mg_bode_eval *e, const double *a, double w)
{
	int nv = e->p.nv, kt = e->p.kt, np = e->p.np;
	const double *F = a + (size_t)(nv + kt) * np; /* row u'_m: F[m * np + c] */
	for (int x = 0; x < e->non; x++) {
		int m = e->on[x];
		double complex *h = e->H + (size_t)m * nv;
		for (int c = 0; c < nv; c++)
			h[c] = 0.0;
		for (int y = 0; y < e->non; y++) {
			int n = e->on[y];
			double complex gmn = e->G[(size_t)m * kt + n];
			const double *f = F + (size_t)n * np;
			for (int c = 0; c < nv; c++)
				h[c] += gmn * f[c];
		}
	}
	for (int r = 0; r < nv; r++) {
		const double *ar = a + (size_t)r * np;
		double complex *s = e->S + (size_t)r * nv;
		for (int c = 0; c < nv; c++)
			s[c] = -ar[c];
		s[r] += I * w;
		for (int x = 0; x < e->non; x++) {
			int m = e->on[x];
			double complex pq = ar[nv + m] + I * w * ar[nv + kt + m];
			if (pq == 0.0)
				continue;
			const double complex *h = e->H + (size_t)m * nv;
			for (int c = 0; c < nv; c++)
				s[c] -= pq * h[c];
		}
	}
}

/* c^T x of a probe-form c for the vehicle's x (H x gives the girder's u, u' = j w u). */
static double complex output(const struct mg_bode_eval *e, const double *c, double w,
                             const double complex *x, int stride)
{
	int nv = e->p.nv, kt = e->p.kt;
	double complex acc = 0.0;
	for (int r = 0; r < nv; r++)
		acc += c[r] * x[(size_t)r * stride];
	for (int k = 0; k < e->non; k++) {
		int m = e->on[k];
		double complex cu = c[nv + m] + I * w * c[nv + kt + m];
		if (cu == 0.0)
			continue;
		const double complex *h = e->H + (size_t)m * nv;
		double complex u = 0.0;
		for (int r = 0; r < nv; r++)
			u += h[r] * x[(size_t)r * stride];
		acc += cu * u;
	}
	return acc;
}

/* |re| + |im|: the pivot's size (no hypot). */
static double size1(double complex z)
{
	return fabs(creal(z)) + fabs(cimag(z));
}

/*
 * LU of the n x n row-major m in place with partial pivoting (n is the
 * vehicle's states: LAPACK's blocked code costs more than the arithmetic),
 * then nr right-hand sides x (n x nr) solved if x; false if singular.  *ph
 * the phase of det m as a unit number.
 */
static bool lu_solve(double complex *m, int n, double complex *x, int nr, double complex *ph)
{
	double complex d = 1.0;
	for (int k = 0; k < n; k++) {
		int p = k;
		for (int i = k + 1; i < n; i++)
			if (size1(m[(size_t)i * n + k]) > size1(m[(size_t)p * n + k]))
				p = i;
		if (m[(size_t)p * n + k] == 0.0)
			return false;
		if (p != k) {
			for (int j = 0; j < n; j++) {
				double complex t = m[(size_t)k * n + j];
				m[(size_t)k * n + j] = m[(size_t)p * n + j];
				m[(size_t)p * n + j] = t;
			}
			for (int j = 0; x && j < nr; j++) {
				double complex t = x[(size_t)k * nr + j];
				x[(size_t)k * nr + j] = x[(size_t)p * nr + j];
				x[(size_t)p * nr + j] = t;
			}
			d = -d;
		}
		double complex piv = m[(size_t)k * n + k], inv = 1.0 / piv;
		d *= piv / size1(piv);
		d /= size1(d);
		for (int i = k + 1; i < n; i++) {
			double complex f = m[(size_t)i * n + k] * inv;
			if (f == 0.0)
				continue;
			for (int j = k + 1; j < n; j++)
				m[(size_t)i * n + j] -= f * m[(size_t)k * n + j];
			for (int j = 0; x && j < nr; j++)
				x[(size_t)i * nr + j] -= f * x[(size_t)k * nr + j];
		}
	}
	for (int k = n - 1; x && k >= 0; k--) {
		double complex inv = 1.0 / m[(size_t)k * n + k];
		for (int j = 0; j < nr; j++) {
			double complex acc = x[(size_t)k * nr + j];
			for (int i = k + 1; i < n; i++)
				acc -= m[(size_t)k * n + i] * x[(size_t)i * nr + j];
			x[(size_t)k * nr + j] = acc * inv;
		}
	}
	if (ph)
		*ph = d / cabs(d);
	return true;
}

bool mg_bode_eval_loop(struct mg_bode_eval *e, double w, double complex *l)
{
	int nv = e->p.nv;
	const double *b = e->p.b + (size_t)e->p.broken * e->p.np;
	const double *c = e->p.c + (size_t)e->p.broken * e->p.np;
	receptance(e, w);
	schur(e, e->a1, w);
	for (int r = 0; r < nv; r++)
		e->X[r] = b[r];
	if (!lu_solve(e->S, nv, e->X, 1, NULL))
		return false;
	*l = -output(e, c, w, e->X, 1);
	return isfinite(creal(*l)) && isfinite(cimag(*l));
}

/* The phase of det m (n x n, destroyed) as a unit number; 0 if singular. */
static double complex det_phase(double complex *m, int n)
{
	double complex ph;
	return lu_solve(m, n, NULL, 0, &ph) ? ph : 0.0;
}

/* rho(w) = det S_cl(j w) / det(j w I - A_vv) as a unit number: the nominal closed loop. */
static double complex rho_at(struct mg_bode_eval *e, double w)
{
	int nv = e->p.nv, np = e->p.np;
	receptance(e, w);
	schur(e, e->p.a, w);
	double complex top = det_phase(e->S, nv);
	for (int r = 0; r < nv; r++)
		for (int c = 0; c < nv; c++)
			e->S[(size_t)r * nv + c] =
			    (r == c ? I * w : 0.0) - e->p.a[(size_t)r * np + c];
	return top * conj(det_phase(e->S, nv));
}

/* The eigenvalues of every loop's L_all(j w) = -C^T (j w I - A_all)^-1 B into lam (kt). */
static bool loci_at(struct mg_bode_eval *e, double w, double complex *lam)
{
	int nv = e->p.nv, kt = e->p.kt, np = e->p.np;
	receptance(e, w);
	schur(e, e->aall, w);
	for (int r = 0; r < nv; r++)
		for (int m = 0; m < kt; m++)
			e->X[(size_t)r * kt + m] = e->p.b[(size_t)m * np + r];
	if (!lu_solve(e->S, nv, e->X, kt, NULL))
		return false;
	/* U = H X: each on-girder magnet's u per unit of each broken loop's input */
	double complex *U = e->U;
	for (int x = 0; x < e->non; x++) {
		const double complex *h = e->H + (size_t)e->on[x] * nv;
		for (int m = 0; m < kt; m++)
			U[(size_t)x * kt + m] = 0.0;
		for (int r = 0; r < nv; r++)
			for (int m = 0; m < kt; m++)
				U[(size_t)x * kt + m] += h[r] * e->X[(size_t)r * kt + m];
	}
	for (int k = 0; k < kt; k++) {
		const double *c = e->p.c + (size_t)k * np;
		double complex *l = e->Lm + (size_t)k * kt;
		for (int m = 0; m < kt; m++)
			l[m] = 0.0;
		for (int r = 0; r < nv; r++)
			if (c[r] != 0.0)
				for (int m = 0; m < kt; m++)
					l[m] -= c[r] * e->X[(size_t)r * kt + m];
		for (int x = 0; x < e->non; x++) {
			int j = e->on[x];
			double complex cu = c[nv + j] + I * w * c[nv + kt + j];
			if (cu != 0.0)
				for (int m = 0; m < kt; m++)
					l[m] -= cu * U[(size_t)x * kt + m];
		}
	}
	return mg_lapack()->zgeev(LAPACK_ROW_MAJOR, 'N', 'N', kt, e->Lm, kt, lam, NULL, kt, NULL,
	                          kt) == 0;
}

/* r_g = det(I + g L_all) / det(I + L_all) = prod_k (1 + g lam_k) / (1 + lam_k), unit. */
static double complex ratio_of(const double complex *lam, int kt, double g)
{
	double complex r = 1.0;
	for (int k = 0; k < kt; k++) {
		r *= (1.0 + g * lam[k]) / (1.0 + lam[k]);
		r /= size1(r);
	}
	return r / cabs(r);
}

/* One count's phase function: rho (g < 0) or r_g, where its phase turned fastest. */
struct track {
	struct mg_bode_eval *e;
	double g;
	bool ok;
	int deep;      /* the deepest halving seen */
	double w_deep; /* rad/s, there */
	double complex *lam;
	const double complex *mu, *mu1; /* nv: the vehicle block's eigenvalues at g and at 1 */
};

/*
 * Whether a pole of the vehicle blocks (mu at g, mu1 at 1: poles and zeros
 * of the ratios the counts follow) lies within a step of [wa, wb] and
 * nearer the axis than the step is long: the step is halved there whatever
 * the phase did, so that poles close together (the cars of a train) cannot
 * hide each other's half turns.
 */
static bool near_pole(const struct track *t, double wa, double wb)
{
	double h = wb - wa;
	for (int s = 0; s < 2; s++) {
		const double complex *mu = s ? t->mu1 : t->mu;
		for (int k = 0; mu && k < t->e->p.nv; k++) {
			double im = fabs(cimag(mu[k]));
			if (fabs(creal(mu[k])) < h && im > wa - h && im < wb + h)
				return true;
		}
	}
	return false;
}

static double complex value_at(struct track *t, double w)
{
	if (t->g < 0.0)
		return rho_at(t->e, w);
	if (!loci_at(t->e, w, t->lam)) {
		t->ok = false;
		return 1.0;
	}
	return ratio_of(t->lam, t->e->p.kt, t->g);
}

/* The phase's change from wa to wb (values va, vb), steps halved until each turns < 60 deg. */
static double span_arg(struct track *t, double wa, double complex va, double wb, double complex vb,
                       int depth)
{
	double inc = carg(vb * conj(va));
	if ((fabs(inc) <= TURN_MAX && !near_pole(t, wa, wb)) || depth >= MAX_DEPTH) {
		if (depth > t->deep)
			t->deep = depth, t->w_deep = 0.5 * (wa + wb);
		return inc;
	}
	double wm = 0.5 * (wa + wb);
	double complex vm = value_at(t, wm);
	return span_arg(t, wa, va, wm, vm, depth + 1) + span_arg(t, wm, vm, wb, vb, depth + 1);
}

/*
 * The change of the phase from w = 0 to infinity over the base grid, in half
 * turns: at w -> 0 the function is real (its phase a multiple of pi), at w
 * -> infinity it is 1 (a multiple of 2 pi).  *start: the half turns at w = 0.
 */
static int half_turns(struct track *t, const double complex *vals, int *start)
{
	struct mg_bode_eval *e = t->e;
	double phi0 = round(carg(vals[0]) / MG_PI) * MG_PI;
	double u = carg(vals[0]);
	for (int k = 1; k < e->nb; k++)
		u += span_arg(t, e->wb[k - 1], vals[k - 1], e->wb[k], vals[k], 0);
	double end = round(u / (2.0 * MG_PI)) * 2.0 * MG_PI;
	*start = (int)lround(phi0 / MG_PI);
	return (int)lround((end - phi0) / MG_PI);
}

/*
 * The eigenvalues mu (nv) of the vehicle block of aall + g (a - aall), every
 * loop's gain scaled by g (dgeev: nv is small), and how many lie in the
 * right half-plane; -1 on a failure.
 */
static int vehicle_unstable(const struct mg_bode_eval *e, double g, double complex *mu)
{
	int nv = e->p.nv, np = e->p.np, z = 0;
	double *m = malloc(sizeof(double) * (size_t)nv * (size_t)(nv + 2));
	if (!m)
		return -1;
	double *wr = m + (size_t)nv * nv, *wi = wr + nv;
	for (int r = 0; r < nv; r++)
		for (int c = 0; c < nv; c++) {
			size_t i = (size_t)r * np + c;
			m[(size_t)r * nv + c] =
			    g == 1.0 ? e->p.a[i] : e->aall[i] + g * (e->p.a[i] - e->aall[i]);
		}
	if (mg_lapack()->dgeev(LAPACK_ROW_MAJOR, 'N', 'N', nv, m, nv, wr, wi, NULL, nv, NULL, nv) !=
	    0)
		z = -1;
	for (int i = 0; z >= 0 && i < nv; i++) {
		z += wr[i] > 0.0;
		mu[i] = wr[i] + I * wi[i];
	}
	free(m);
	return z;
}

/* The base grid; rho on it (loci false) or every loop's eigenvalues (loci true), once each. */
static enum mg_status base_grid(struct mg_bode_eval *e, bool loci)
{
	if (!e->wb) {
		double f_hi = 1e5;
		for (int i = 0; i < e->p.nm; i++)
			f_hi = fmax(f_hi, 10.0 * e->p.omega[i] / (2.0 * MG_PI));
		e->nb = (int)ceil(PER_DECADE * log10(f_hi / F_LO)) + 1;
		e->wb = malloc(sizeof(double) * (size_t)e->nb);
		if (!e->wb)
			return MG_ERR_NOMEM;
		for (int k = 0; k < e->nb; k++)
			e->wb[k] = 2.0 * MG_PI * F_LO * pow(f_hi / F_LO, (double)k / (e->nb - 1));
	}
	if (!loci && !e->rho) {
		if (!(e->rho = malloc(sizeof *e->rho * (size_t)e->nb)))
			return MG_ERR_NOMEM;
		for (int k = 0; k < e->nb; k++)
			e->rho[k] = rho_at(e, e->wb[k]);
	}
	if (loci && !e->lam) {
		if (!(e->lam = malloc(sizeof *e->lam * (size_t)e->nb * (size_t)e->p.kt)))
			return MG_ERR_NOMEM;
		for (int k = 0; k < e->nb; k++)
			if (!loci_at(e, e->wb[k], e->lam + (size_t)k * e->p.kt))
				return MG_ERR_LAPACK;
	}
	return MG_OK;
}

/* Z at the nominal gains: the vehicle block's own, less rho's half turns (M-8.3.1). */
static int nominal_unstable(struct mg_bode_eval *e)
{
	if (e->z_nominal != -2)
		return e->z_nominal;
	int z_ref = e->z_vv1 = vehicle_unstable(e, 1.0, e->mu1), start;
	struct track t = {.e = e, .g = -1.0, .ok = true, .mu1 = e->mu1};
	int turns = half_turns(&t, e->rho, &start);
	e->z_nominal = z_ref < 0 ? -1 : z_ref - turns;
	return e->z_nominal;
}

int mg_bode_eval_unstable(struct mg_bode_eval *e, double g, double *w_cross, bool *origin)
{
	if (base_grid(e, false) != MG_OK)
		return -1;
	int z1 = nominal_unstable(e);
	*w_cross = 0.0;
	*origin = false;
	if (z1 < 0 || g == 1.0)
		return z1;
	if (base_grid(e, true) != MG_OK)
		return -1;
	int kt = e->p.kt, start, z_vv = vehicle_unstable(e, g, e->mu1 + e->p.nv);
	double complex *vals = malloc(sizeof *vals * (size_t)(e->nb + kt));
	if (!vals || z_vv < 0) {
		free(vals);
		return -1;
	}
	struct track t = {
	    .e = e, .g = g, .ok = true, .lam = vals + e->nb, .mu = e->mu1 + e->p.nv, .mu1 = e->mu1};
	for (int k = 0; k < e->nb; k++)
		vals[k] = ratio_of(e->lam + (size_t)k * kt, kt, g);
	int turns = half_turns(&t, vals, &start);
	free(vals);
	*w_cross = t.w_deep;
	*origin = start % 2 != 0;
	return t.ok ? z1 - turns : -1;
}

void mg_bode_eval_destroy(struct mg_bode_eval *e)
{
	if (!e)
		return;
	mg_bode_probe_free(&e->p);
	free(e->on);
	free(e->pair);
	free(e->prod);
	free(e->dr);
	free(e->a1);
	free(e->G);
	free(e->H);
	free(e->S);
	free(e->X);
	free(e->Lm);
	free(e->mu1);
	free(e->U);
	free(e->wb);
	free(e->rho);
	free(e->lam);
	free(e);
}

/* The magnets on the girder, their pairs and the pairs' shape products. */
static enum mg_status pairs_of(struct mg_bode_eval *e)
{
	int kt = e->p.kt, nm = e->p.nm;
	e->on = malloc(sizeof(int) * (size_t)kt);
	e->pair = malloc(sizeof(int) * (size_t)kt * (size_t)(kt + 1));
	e->prod =
	    malloc(sizeof(double) * (size_t)kt * (size_t)(kt + 1) / 2 * (size_t)(nm > 0 ? nm : 1));
	e->dr = malloc(sizeof(double) * 2 * (size_t)(nm > 0 ? nm : 1));
	if (!e->on || !e->pair || !e->prod || !e->dr)
		return MG_ERR_NOMEM;
	e->di = e->dr + nm;
	for (int m = 0; m < kt; m++) {
		bool any = false;
		for (int i = 0; i < nm; i++)
			any = any || e->p.phi[(size_t)m * nm + i] != 0.0;
		if (any)
			e->on[e->non++] = m;
	}
	for (int x = 0; x < e->non; x++)
		for (int y = x; y < e->non; y++) {
			int m = e->on[x], n = e->on[y];
			e->pair[2 * e->npair] = m;
			e->pair[2 * e->npair + 1] = n;
			for (int i = 0; i < nm; i++)
				e->prod[(size_t)e->npair * nm + i] =
				    e->p.phi[(size_t)m * nm + i] * e->p.phi[(size_t)n * nm + i];
			e->npair++;
		}
	return MG_OK;
}

/* a1 = a - b_broken c_broken^T, aall = a - sum_m b_m c_m^T (the probe's rows are sparse). */
static void open_loops(struct mg_bode_eval *e)
{
	size_t np = (size_t)e->p.np;
	memcpy(e->a1, e->p.a, sizeof(double) * np * np);
	memcpy(e->aall, e->p.a, sizeof(double) * np * np);
	for (int m = 0; m < e->p.kt; m++) {
		const double *b = e->p.b + (size_t)m * np, *c = e->p.c + (size_t)m * np;
		for (size_t i = 0; i < np; i++) {
			if (b[i] == 0.0)
				continue;
			for (size_t j = 0; j < np; j++) {
				e->aall[i * np + j] -= b[i] * c[j];
				if (m == e->p.broken)
					e->a1[i * np + j] -= b[i] * c[j];
			}
		}
	}
}

enum mg_status mg_bode_eval_create(const struct mg_scene *scene, const struct mg_loop *loop,
                                   struct mg_bode_eval **out)
{
	*out = NULL;
	if (!mg_lapack()) /* the vehicle block's and the return difference's eigenvalues */
		return MG_ERR_NO_LAPACK;
	struct mg_bode_eval *e = calloc(1, sizeof *e);
	if (!e)
		return MG_ERR_NOMEM;
	enum mg_status st = mg_bode_probe_make(scene, loop, &e->p);
	if (st != MG_OK) {
		free(e);
		return st;
	}
	e->z_nominal = -2;
	size_t np = (size_t)e->p.np, nv = (size_t)e->p.nv, kt = (size_t)e->p.kt;
	e->a1 = malloc(sizeof(double) * 2 * np * np);
	e->G = calloc(kt * kt, sizeof *e->G);
	e->H = calloc(kt * nv, sizeof *e->H);
	e->S = malloc(sizeof *e->S * nv * nv);
	e->X = malloc(sizeof *e->X * nv * kt);
	e->Lm = malloc(sizeof *e->Lm * kt * kt);
	e->mu1 = malloc(sizeof *e->mu1 * 2 * nv);
	e->U = malloc(sizeof *e->U * kt * kt);
	if (!e->a1 || !e->G || !e->H || !e->S || !e->X || !e->Lm || !e->U || !e->mu1 ||
	    pairs_of(e) != MG_OK) {
		mg_bode_eval_destroy(e);
		return MG_ERR_NOMEM;
	}
	e->aall = e->a1 + np * np;
	open_loops(e);
	*out = e;
	return MG_OK;
}
