/*
 * Linearisation of vehicle, magnets and controllers about the hovering rest
 * state on a rigid smooth guideway (docs/model.md sec. 8).  With h' the gap
 * change and gamma' the flux change:
 *
 *   M x'' + C x' + K x = B gamma',   B = Gamma0 gamma0 [1; chi_k; 0; 0]
 *   h'_k = s (u_b + chi_k theta_b)            (s = -1 physical)
 *   e_k  = gamma0 (a_p h'_k + a_d h'_k') - gamma'_k
 *   Gamma0 gamma'_k' = Kp e_k + Ki z_k - R0 (h0 gamma'_k + gamma0 h'_k)
 *   z_k' = e_k
 */
#include "control.h"
#include "lapack.h"
#include "mg.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Without integral action the integrators z_k feed nothing back: they are
 * left out, or each would add a pole at exactly 0 that is not the loop's. */
static bool has_integrators(const struct mg_scene *scene)
{
	struct mg_derived d;
	mg_derive(scene, &d);
	return d.ki != 0.0;
}

/* Couplers that act: a spring or a damper between adjacent bodies (M-3.4). */
static bool coupled(const struct mg_scene *scene)
{
	return mg_train_cars(scene) > 1 &&
	       (scene->train.coupler_stiffness != 0.0 || scene->train.coupler_damping != 0.0);
}

int mg_linear_car_size(const struct mg_scene *scene)
{
	return 8 + (has_integrators(scene) ? 2 : 1) * scene->vehicle.n_magnets;
}

int mg_linear_size(const struct mg_scene *scene)
{
	return mg_train_cars(scene) * mg_linear_car_size(scene);
}

/* One car's block of the state matrix a (n x n), its states from row o on. */
static void car_block(const struct mg_scene *scene, const struct mg_derived *d, double *a, int n,
                      int o)
{
	const struct mg_vehicle *v = &scene->vehicle;
	int K = v->n_magnets;
	bool with_z = mg_linear_car_size(scene) == 8 + 2 * K;
	double l = v->length;
	double sy = scene->controller.gap_sign == MG_GAP_PHYSICAL ? -1.0 : 1.0;
	double mass[4] = {d->frame_mass, d->frame_inertia, d->body_mass, d->body_inertia};
	double c[2] = {v->susp_damping * l, v->susp_damping * l * l * l / 12.0};
	double k[2] = {v->susp_stiffness * l, v->susp_stiffness * l * l * l / 12.0};
#define A(i, j) a[(o + (i)) * n + o + (j)]
	for (int i = 0; i < 4; i++)
		A(i, 4 + i) = 1.0;
	for (int i = 0; i < 2; i++) {
		/* frame row i, body row i + 2, coupled through the suspension */
		int f = i, b = i + 2;
		A(4 + f, f) = -k[i] / mass[f];
		A(4 + f, b) = k[i] / mass[f];
		A(4 + f, 4 + f) = -c[i] / mass[f];
		A(4 + f, 4 + b) = c[i] / mass[f];
		A(4 + b, b) = -k[i] / mass[b];
		A(4 + b, f) = k[i] / mass[b];
		A(4 + b, 4 + b) = -c[i] / mass[b];
		A(4 + b, 4 + f) = c[i] / mass[b];
	}
	double gd = d->inductance * d->gamma0; /* dG/dgamma at rest */
	double R0 = v->resistance, h0 = v->gap, g0 = d->gamma0, G0 = d->inductance;
	double ap = d->gap_gain, ad = d->rate_gain;
	for (int m = 0; m < K; m++) {
		int gi = 8 + m, zi = 8 + K + m;
		double chi = d->chi[m];
		A(4, gi) = gd / mass[0];
		A(5, gi) = chi * gd / mass[1];
		/* e = g0 ap sy (u_b + chi th_b) + g0 ad sy (u_b' + chi th_b') - gamma' */
		double e_ub = g0 * ap * sy, e_tb = e_ub * chi;
		double e_vb = g0 * ad * sy, e_wb = e_vb * chi;
		/* gamma' row: (Kp e + Ki z - R0 h0 gamma' - R0 g0 h') / Gamma0 */
		A(gi, 0) = (d->kp * e_ub - R0 * g0 * sy) / G0;
		A(gi, 1) = (d->kp * e_tb - R0 * g0 * sy * chi) / G0;
		A(gi, 4) = d->kp * e_vb / G0;
		A(gi, 5) = d->kp * e_wb / G0;
		A(gi, gi) = (-d->kp - R0 * h0) / G0;
		if (!with_z)
			continue;
		A(gi, zi) = d->ki / G0;
		A(zi, 0) = e_ub;
		A(zi, 1) = e_tb;
		A(zi, 4) = e_vb;
		A(zi, 5) = e_wb;
		A(zi, gi) = -1.0;
	}
#undef A
}

/*
 * M-3.4 in the state matrix: coupler c adds k_c g g^T to the stiffness and
 * c_c g g^T to the damping of the two bodies it joins, g = (+1, -l/2, -1,
 * -l/2) on (u_v, th_v) of car c and car c + 1; each body's acceleration row
 * gets -(k_c g_i g_j) / m_i on the displacements and -(c_c g_i g_j) / m_i on
 * the rates.
 */
static void couplers(const struct mg_scene *scene, const struct mg_derived *d, double *a, int n)
{
	int C = mg_train_cars(scene), ns = mg_linear_car_size(scene);
	double l = scene->vehicle.length;
	double kc = scene->train.coupler_stiffness, cc = scene->train.coupler_damping;
	for (int c = 0; c + 1 < C; c++) {
		int pos[4] = {c * ns + 2, c * ns + 3, (c + 1) * ns + 2, (c + 1) * ns + 3};
		double g[4] = {1.0, -0.5 * l, -1.0, -0.5 * l};
		double mass[4] = {d->body_mass, d->body_inertia, d->body_mass, d->body_inertia};
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++) {
				a[(pos[i] + 4) * n + pos[j]] -= kc * g[i] * g[j] / mass[i];
				a[(pos[i] + 4) * n + pos[j] + 4] -= cc * g[i] * g[j] / mass[i];
			}
	}
}

void mg_linear_system(const struct mg_scene *scene, double *a)
{
	struct mg_derived d;
	mg_derive(scene, &d);
	int n = mg_linear_size(scene), ns = mg_linear_car_size(scene);
	memset(a, 0, sizeof(double) * (size_t)n * (size_t)n);
	for (int c = 0; c < mg_train_cars(scene); c++)
		car_block(scene, &d, a, n, c * ns);
	couplers(scene, &d, a, n);
}

const char *mg_pole_kind_str(enum mg_pole_kind kind)
{
	switch (kind) {
	case MG_POLE_FRAME_HEAVE: return "frame heave";
	case MG_POLE_FRAME_PITCH: return "frame pitch";
	case MG_POLE_BODY_HEAVE: return "body heave";
	case MG_POLE_BODY_PITCH: return "body pitch";
	case MG_POLE_FLUX: return "flux/integrator";
	case MG_POLE_COUPLER: return "coupler";
	}
	return "?";
}

void mg_pole_name(const struct mg_scene *scene, const struct mg_pole *p, char *buf, size_t size)
{
	const char *kind = mg_pole_kind_str(p->kind);
	if (mg_train_cars(scene) == 1)
		snprintf(buf, size, "%s", kind);
	else if (p->kind == MG_POLE_COUPLER && p->first == p->last)
		snprintf(buf, size, "coupler %d (cars %d-%d)", p->first, p->first, p->first + 1);
	else if (p->kind == MG_POLE_COUPLER)
		snprintf(buf, size, "couplers %d-%d (cars %d-%d)", p->first, p->last, p->first,
		         p->last + 1);
	else if (p->first == p->last)
		snprintf(buf, size, "car %d %s", p->first, kind);
	else
		snprintf(buf, size, "cars %d-%d %s", p->first, p->last, kind);
}

/* What an eigenvector moves, as lengths (M-8.2): each car's share of each kind, each coupler's
 * elongation. */
struct shares {
	double car[MG_MAX_CARS][MG_POLE_FLUX + 1];
	double coupler[MG_MAX_CARS];
};

/* |x_r| of eigenvector column col (col_im >= 0: the imaginary part's column). */
static double magnitude(const double *vr, int n, int r, int col, int col_im)
{
	double re = vr[r * n + col], im = col_im >= 0 ? vr[r * n + col_im] : 0.0;
	return hypot(re, im);
}

/*
 * M-8.2: each state of the eigenvector is expressed as a length, so that
 * they compare: displacements as they are, pitch as theta l/2 (the car
 * end), flux changes as the gap change that would cause them at constant
 * current (gamma' h0 / gamma0), integrator states as z |lambda| h0/gamma0;
 * a coupler's elongation delta_c (M-3.4) as it is.
 */
static void measure(const struct mg_scene *scene, const double *vr, int n, int col, int col_im,
                    double mod, struct shares *sh)
{
	int K = scene->vehicle.n_magnets, C = mg_train_cars(scene), ns = mg_linear_car_size(scene);
	double half = 0.5 * scene->vehicle.length, h0 = scene->vehicle.gap;
	double g0 = scene->vehicle.current / h0;
	memset(sh, 0, sizeof *sh);
	for (int c = 0; c < C; c++) {
		double *share = sh->car[c];
		for (int r = 0; r < ns; r++) {
			double mag = magnitude(vr, n, c * ns + r, col, col_im);
			if (r < 4) {
				double scale = r % 2 ? half : 1.0;
				share[r] = fmax(share[r], mag * scale);
			} else if (r >= 8) {
				double scale = h0 / g0 * (r < 8 + K ? 1.0 : mod);
				share[4] = fmax(share[4], mag * scale);
			}
		}
	}
	for (int c = 0; coupled(scene) && c + 1 < C; c++) {
		double
		    delta[2]; /* re, im: (u_v - l/2 th_v) of car c - (u_v + l/2 th_v) of car c+1 */
		for (int part = 0; part < 2; part++) {
			int at = part == 0 ? col : col_im;
			if (at < 0) {
				delta[part] = 0.0;
				continue;
			}
			const double *x = vr + at;
			int a = c * ns, b = (c + 1) * ns;
			delta[part] = (x[(a + 2) * n] - half * x[(a + 3) * n]) -
			              (x[(b + 2) * n] + half * x[(b + 3) * n]);
		}
		sh->coupler[c] = hypot(delta[0], delta[1]);
	}
}

/*
 * The largest share names the pole (frame heave, ..., flux/integrator, or
 * coupler when a coupler's elongation is larger than any car's motion), the
 * car (or coupler) of that largest share, and the first and last of those
 * with at least a tenth of it (M-8.2).
 */
static void classify(const struct mg_scene *scene, const struct shares *sh, struct mg_pole *p)
{
	int C = mg_train_cars(scene);
	double share[MG_POLE_FLUX + 1] = {0};
	for (int c = 0; c < C; c++)
		for (int i = 0; i <= MG_POLE_FLUX; i++)
			share[i] = fmax(share[i], sh->car[c][i]);
	int best = 0;
	for (int i = 1; i <= MG_POLE_FLUX; i++)
		if (share[i] > share[best])
			best = i;
	double part[MG_MAX_CARS]; /* the named kind's share in each car, or each coupler's */
	int count = C;
	for (int c = 0; c < C; c++)
		part[c] = sh->car[c][best];
	double top = share[best];
	for (int c = 0; c + 1 < C; c++)
		if (sh->coupler[c] > top) {
			top = sh->coupler[c];
			best = MG_POLE_COUPLER;
		}
	if (best == MG_POLE_COUPLER) {
		count = C - 1;
		for (int c = 0; c < count; c++)
			part[c] = sh->coupler[c];
	}
	int where = 0;
	for (int c = 1; c < count; c++)
		if (part[c] > part[where])
			where = c;
	p->kind = (enum mg_pole_kind)best;
	p->car = p->first = p->last = where + 1;
	for (int c = 0; c < count; c++)
		if (part[c] >= 0.1 * part[where]) {
			p->first = p->first < c + 1 ? p->first : c + 1;
			p->last = c + 1;
		}
}

static int by_real_part(const void *pa, const void *pb)
{
	const struct mg_pole *a = pa, *b = pb;
	if (a->re != b->re)
		return a->re < b->re ? 1 : -1;
	if (a->im != b->im)
		return (a->im < b->im) - (a->im > b->im);
	return (a->car > b->car) - (a->car < b->car);
}

/* The eigenvalues and eigenvectors of the whole state matrix, unsorted. */
static enum mg_status whole_poles(const struct mg_scene *scene, struct mg_pole *poles)
{
	if (!mg_lapack())
		return MG_ERR_NO_LAPACK;
	int n = mg_linear_size(scene);
	size_t nn = (size_t)n * (size_t)n;
	double *a = malloc(sizeof(double) * nn), *vr = malloc(sizeof(double) * nn);
	double *wr = malloc(sizeof(double) * (size_t)n), *wi = malloc(sizeof(double) * (size_t)n);
	struct shares *sh = malloc(sizeof *sh);
	enum mg_status status = MG_ERR_NOMEM;
	if (!a || !vr || !wr || !wi || !sh)
		goto out;
	mg_linear_system(scene, a);
	lapack_int info =
	    mg_lapack()->dgeev(LAPACK_ROW_MAJOR, 'N', 'V', n, a, n, wr, wi, NULL, n, vr, n);
	if (info != 0) {
		status = MG_ERR_LAPACK;
		goto out;
	}
	double fastest = 0.0;
	for (int i = 0; i < n; i++)
		fastest = fmax(fastest, hypot(wr[i], wi[i]));
	for (int i = 0; i < n; i++) {
		struct mg_pole *p = &poles[i];
		/* a zero eigenvalue comes back as +-1e-16 of the fastest */
		p->re = fabs(wr[i]) < 1e-12 * fastest ? 0.0 : wr[i];
		/* a repeated real root comes back as a pair split by round-off */
		p->im =
		    fabs(wi[i]) < fmax(1e-9 * hypot(wr[i], wi[i]), 1e-12 * fastest) ? 0.0 : wi[i];
		double mod = hypot(p->re, p->im);
		p->freq = fabs(p->im) / (2.0 * MG_PI);
		p->natural = mod / (2.0 * MG_PI);
		p->damping = mod > 0.0 ? -p->re / mod : 0.0;
		/* eigenvector column i (for complex pairs, columns i and i+1 hold re, im) */
		int col = i, col_im = -1;
		if (wi[i] > 0.0)
			col_im = i + 1;
		else if (wi[i] < 0.0)
			col = i - 1, col_im = i;
		measure(scene, vr, n, col, col_im, mod, sh);
		classify(scene, sh, p);
	}
	status = MG_OK;
out:
	free(a);
	free(vr);
	free(wr);
	free(wi);
	free(sh);
	return status;
}

enum mg_status mg_poles(const struct mg_scene *scene, struct mg_pole *poles)
{
	int n = mg_linear_size(scene), C = mg_train_cars(scene);
	enum mg_status status;
	if (C > 1 && !coupled(scene)) {
		/* independent cars: the matrix is block diagonal, each block one car's, and
		 * each pole is C times repeated; each car's own block names its car */
		struct mg_scene one = *scene;
		one.train.cars = 1;
		int ns = mg_linear_size(&one);
		if ((status = whole_poles(&one, poles)) != MG_OK)
			return status;
		for (int c = C - 1; c >= 0; c--)
			for (int i = 0; i < ns; i++) {
				poles[c * ns + i] = poles[i];
				poles[c * ns + i].car = poles[c * ns + i].first =
				    poles[c * ns + i].last = c + 1;
			}
	} else if ((status = whole_poles(scene, poles)) != MG_OK) {
		return status;
	}
	qsort(poles, (size_t)n, sizeof *poles, by_real_part);
	return MG_OK;
}
