/*
 * The open loop of the levitation control (docs/model.md sec. 8.3): the
 * linear model of sec. 8 with the loop broken at one magnet's coil voltage
 * (or at every magnet's at once), optionally with the flexible modes of the
 * girder under the car.  With the loop broken at magnet k the coil's
 * voltage is an input v_k instead of the controller's u_k = Kp e_k + Ki z_k,
 * the controller's output is measured, and
 *   L(s) = -C (s I - A) ^-1 B,   the closed loop's characteristic 1 + L(s),
 * so that v_k = u_k closes it again (A + B C is the closed loop's matrix).
 */
#include "bode_impl.h"
#include "control.h"
#include "lapack.h"
#include "mg.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The loop's car, 0-based (mg_loop.car 0: the first). */
static int loop_car(const struct mg_scene *scene, const struct mg_loop *loop)
{
	return loop->car >= 1 && loop->car <= mg_train_cars(scene) ? loop->car - 1 : 0;
}

/* Where the train stands for the flexible plant: car `car`'s (0-based) middle over the middle
 * span's middle; the x of the first car's front. */
static double train_front_x(const struct mg_scene *scene, int car)
{
	int j = (scene->guideway.n_spans + 1) / 2; /* 1-based */
	double mid = 0.5 * (mg_support_x(scene, j - 1) + mg_support_x(scene, j));
	return mid + 0.5 * scene->vehicle.length + mg_car_front(scene, car);
}

/* The girder under the car's middle, NULL for a rigid plant (or no modes). */
static struct mg_girder *plant_girder(const struct mg_scene *scene, const struct mg_loop *loop,
                                      enum mg_status *st)
{
	*st = MG_OK;
	if (!loop->flexible || scene->guideway.n_modes == 0)
		return NULL;
	int j = (scene->guideway.n_spans + 1) / 2;
	return mg_girder_create(scene, mg_girder_of_span(scene, j), st);
}

int mg_loop_size(const struct mg_scene *scene, const struct mg_loop *loop)
{
	enum mg_status st;
	struct mg_girder *g = plant_girder(scene, loop, &st);
	int n = mg_linear_size(scene) + (g ? 2 * mg_girder_mode_count(g) : 0);
	mg_girder_destroy(g);
	return n;
}

/* Each of the train's C K magnets' mode shapes at its x, car `car` (0-based) over the middle
 * span: phi (C K x nm), 0 off the girder. */
static void magnet_shapes(const struct mg_scene *scene, const struct mg_derived *d,
                          const struct mg_girder *g, int car, double *phi)
{
	int K = scene->vehicle.n_magnets, KT = mg_train_cars(scene) * K;
	int nm = mg_girder_mode_count(g);
	double x0, len, front = train_front_x(scene, car);
	mg_girder_extent(g, &x0, &len, NULL, NULL);
	for (int m = 0; m < KT; m++) {
		double x = front - mg_car_front(scene, m / K) - d->offset[m % K];
		for (int i = 0; i < nm; i++) {
			double out[3] = {0.0, 0.0, 0.0};
			if (x > x0 && x < x0 + len) /* off the girder: on rigid ground */
				mg_girder_shape(g, i, x, out);
			phi[(size_t)m * nm + i] = out[0];
		}
	}
}

/*
 * The girder's nm modal states [q, q'] in the n x n a (after the rigid
 * model's n - 2 nm states): mode i's w_i (rad/s) and c_i (1/s), driven by
 * the magnets' force changes gd gamma'_m at x_m (shapes phi, C K x nm) and
 * entering each gap as -u(x_m) (M-8.3).  Linear in phi: with phi the C K x
 * C K identity (and w = c = 0) it gives the coupling's coefficients per
 * magnet, the probe of mg_bode_probe_make().
 */
static void couple(const struct mg_scene *scene, const struct mg_derived *d, const double *phi,
                   int nm, const double *omega, const double *damp, int n, double *a)
{
	int K = scene->vehicle.n_magnets, n_lin = n - 2 * nm, ns = mg_linear_car_size(scene);
	int KT = mg_train_cars(scene) * K;
	bool with_z = ns == 8 + 2 * K;
	double R0 = scene->vehicle.resistance, G0 = d->inductance, g0 = d->gamma0;
	double gd = d->inductance * d->gamma0; /* dG/dgamma at rest */
	for (int i = 0; i < nm; i++) {
		int q = n_lin + i, qd = n_lin + nm + i;
		a[(size_t)q * n + qd] = 1.0;
		a[(size_t)qd * n + q] = -omega[i] * omega[i];
		a[(size_t)qd * n + qd] = -damp[i];
		for (int m = 0; m < KT;
		     m++) /* the magnet's force gd gamma' pulls the girder down */
			a[(size_t)qd * n + (m / K) * ns + 8 + m % K] +=
			    phi[(size_t)m * nm + i] * gd;
	}
	for (int m = 0; m < KT; m++) { /* the girder's u in the coil's R0 gamma0 h' and the error */
		const double *pm = phi + (size_t)m * nm;
		int gi = (m / K) * ns + 8 + m % K, zi = gi + K;
		for (int i = 0; i < nm; i++) {
			int q = n_lin + i, qd = n_lin + nm + i;
			a[(size_t)gi * n + q] += (-d->kp * g0 * d->gap_gain + R0 * g0) * pm[i] / G0;
			a[(size_t)gi * n + qd] += -d->kp * g0 * d->rate_gain * pm[i] / G0;
			if (with_z) {
				a[(size_t)zi * n + q] += -g0 * d->gap_gain * pm[i];
				a[(size_t)zi * n + qd] += -g0 * d->rate_gain * pm[i];
			}
		}
	}
}

/* Mode i's w_i (rad/s) and modal damping c_i (1/s) of girder g into omega, damp. */
static void mode_rates(const struct mg_scene *scene, const struct mg_girder *g, double *omega,
                       double *damp)
{
	for (int i = 0; i < mg_girder_mode_count(g); i++) {
		omega[i] = 2.0 * MG_PI * mg_girder_frequency(g, i);
		damp[i] = mg_modal_damping(&scene->guideway, omega[i]);
	}
}

/* The loop's plant: its girder (NULL: rigid) and the magnets' mode shapes (C K x modes). */
struct plant {
	struct mg_girder *g;  /* NULL: rigid */
	int nm, n;            /* the girder's modes, the states */
	int car;              /* 0-based: the car over the middle span */
	double *phi, *lin;    /* C K x nm mode shapes at the magnets; room for the rigid model */
	double *omega, *damp; /* nm: each mode's w_i (rad/s) and modal damping c_i (1/s) */
	struct mg_derived d;
};

static void plant_free(struct plant *p)
{
	mg_girder_destroy(p->g);
	free(p->phi);
	free(p->lin);
	free(p->omega);
	memset(p, 0, sizeof *p);
}

static enum mg_status plant_of(const struct mg_scene *scene, const struct mg_loop *loop,
                               struct plant *p)
{
	memset(p, 0, sizeof *p);
	enum mg_status st;
	p->car = loop_car(scene, loop);
	p->g = plant_girder(scene, loop, &st);
	if (st != MG_OK)
		return st;
	mg_derive(scene, &p->d);
	int n_lin = mg_linear_size(scene);
	p->nm = p->g ? mg_girder_mode_count(p->g) : 0;
	p->n = n_lin + 2 * p->nm;
	p->phi = calloc((size_t)(mg_train_cars(scene) * scene->vehicle.n_magnets) *
	                    (size_t)(p->nm > 0 ? p->nm : 1),
	                sizeof *p->phi);
	p->lin = malloc(sizeof(double) * (size_t)n_lin * (size_t)n_lin);
	p->omega = malloc(sizeof(double) * 2 * (size_t)(p->nm > 0 ? p->nm : 1));
	if (!p->phi || !p->lin || !p->omega) {
		plant_free(p);
		return MG_ERR_NOMEM;
	}
	p->damp = p->omega + p->nm;
	if (p->g) {
		magnet_shapes(scene, &p->d, p->g, p->car, p->phi);
		mode_rates(scene, p->g, p->omega, p->damp);
	}
	return MG_OK;
}

/*
 * The closed loop of plant p into a (p->n x p->n): mg_linear_system() (the
 * whole train) and, for a flexible plant, the girder's modal states
 * (couple()), the train standing with car p->car (0-based) over the middle
 * span.
 */
static void closed_loop(const struct mg_scene *scene, const struct plant *p, double *a)
{
	int n_lin = mg_linear_size(scene), n = p->n;
	memset(a, 0, sizeof(double) * (size_t)n * (size_t)n);
	mg_linear_system(scene, p->lin);
	for (int i = 0; i < n_lin; i++)
		memcpy(a + (size_t)i * n, p->lin + (size_t)i * n_lin,
		       sizeof(double) * (size_t)n_lin);
	if (p->g)
		couple(scene, &p->d, p->phi, p->nm, p->omega, p->damp, n, a);
}

/*
 * The break at magnet m (0-based) of car `car` (0-based), where the tuned
 * gain acts (M-5.6): flux-pi at the coil voltage, u_m = Kp e_m + Ki z_m;
 * flux-gap at the outer loop's flux reference, r_m = gamma0 (a_p h'_m + a_d
 * h'_m').  b is where the broken signal enters, c what it is made of: the
 * closed loop is A_open + b c^T.
 */
static void break_at(const struct mg_scene *scene, const struct mg_derived *d, const double *phi,
                     int nm, int car, int m, int n, double *b, double *c)
{
	int K = scene->vehicle.n_magnets, n_lin = n - 2 * nm, ns = mg_linear_car_size(scene);
	bool with_z = ns == 8 + 2 * K;
	double sy = scene->controller.gap_sign == MG_GAP_PHYSICAL ? -1.0 : 1.0;
	double g0 = d->gamma0, chi = d->chi[m], G0 = d->inductance;
	int o = car * ns, gi = o + 8 + m, zi = o + 8 + K + m;
	const double *pm = phi + (size_t)(car * K + m) * nm;
	memset(b, 0, sizeof(double) * (size_t)n);
	memset(c, 0, sizeof(double) * (size_t)n);
	/* r_m: the gap h'_m = s (u_b + chi theta_b) - u(x_m) and its rate, weighted */
	double ap = g0 * d->gap_gain, ad = g0 * d->rate_gain;
	c[o + 0] = ap * sy;
	c[o + 1] = ap * sy * chi;
	c[o + 4] = ad * sy;
	c[o + 5] = ad * sy * chi;
	for (int i = 0; i < nm; i++) {
		c[n_lin + i] = -ap * pm[i];
		c[n_lin + nm + i] = -ad * pm[i];
	}
	if (scene->controller.law == MG_LAW_FLUX_PI) {
		/* u_m = Kp (r_m - gamma'_m) + Ki z_m, into the coil's voltage */
		for (int j = 0; j < n; j++)
			c[j] *= d->kp;
		c[gi] = -d->kp;
		if (with_z)
			c[zi] = d->ki;
		b[gi] = 1.0 / G0;
	} else {
		/* r_m, into the error: Kp r_m / Gamma0 into the coil, r_m into the integrator */
		b[gi] = d->kp / G0;
		if (with_z)
			b[zi] = 1.0;
	}
}

void mg_bode_probe_free(struct mg_bode_probe *pr)
{
	free(pr->a);
	free(pr->b);
	free(pr->c);
	free(pr->omega);
	free(pr->phi);
	memset(pr, 0, sizeof *pr);
}

/* The probe's matrices from plant p (its shapes and rates copied), eye the kt x kt identity. */
static void probe_fill(const struct mg_scene *scene, const struct plant *p, const double *eye,
                       const double *zero, struct mg_bode_probe *pr)
{
	int nv = pr->nv, np = pr->np, kt = pr->kt, K = scene->vehicle.n_magnets;
	memset(pr->a, 0, sizeof(double) * (size_t)np * (size_t)np);
	mg_linear_system(scene, p->lin);
	for (int i = 0; i < nv; i++)
		memcpy(pr->a + (size_t)i * np, p->lin + (size_t)i * nv,
		       sizeof(double) * (size_t)nv);
	if (p->g)
		couple(scene, &p->d, eye, kt, zero, zero, np, pr->a);
	for (int m = 0; m < kt; m++)
		break_at(scene, &p->d, eye, kt, m / K, m % K, np, pr->b + (size_t)m * np,
		         pr->c + (size_t)m * np);
	memcpy(pr->omega, p->omega, sizeof(double) * (size_t)pr->nm);
	memcpy(pr->damp, p->damp, sizeof(double) * (size_t)pr->nm);
	memcpy(pr->phi, p->phi, sizeof(double) * (size_t)kt * (size_t)pr->nm);
}

enum mg_status mg_bode_probe_make(const struct mg_scene *scene, const struct mg_loop *loop,
                                  struct mg_bode_probe *pr)
{
	memset(pr, 0, sizeof *pr);
	struct plant p;
	enum mg_status st = plant_of(scene, loop, &p);
	if (st != MG_OK)
		return st;
	int K = scene->vehicle.n_magnets, kt = mg_train_cars(scene) * K, nv = mg_linear_size(scene);
	int magnet = loop->magnet >= 1 && loop->magnet <= K ? loop->magnet : 1;
	*pr = (struct mg_bode_probe){
	    .nv = nv, .kt = kt, .np = nv + 2 * kt, .nm = p.nm, .broken = p.car * K + magnet - 1};
	size_t np = (size_t)pr->np, nm = (size_t)(p.nm > 0 ? p.nm : 1);
	pr->a = malloc(sizeof(double) * np * np);
	pr->b = malloc(sizeof(double) * np * (size_t)kt);
	pr->c = malloc(sizeof(double) * np * (size_t)kt);
	pr->omega = malloc(sizeof(double) * 2 * nm);
	pr->phi = malloc(sizeof(double) * nm * (size_t)kt);
	double *eye = calloc((size_t)kt * (size_t)kt + (size_t)kt, sizeof(double));
	if (!pr->a || !pr->b || !pr->c || !pr->omega || !pr->phi || !eye) {
		free(eye);
		mg_bode_probe_free(pr);
		plant_free(&p);
		return MG_ERR_NOMEM;
	}
	pr->damp = pr->omega + nm;
	for (int m = 0; m < kt; m++)
		eye[(size_t)m * kt + m] = 1.0;
	probe_fill(scene, &p, eye, eye + (size_t)kt * kt, pr);
	free(eye);
	plant_free(&p);
	return MG_OK;
}

/* The broken loop of plant p (p->n states) into a, b, c. */
static void loop_of(const struct mg_scene *scene, const struct mg_loop *loop, const struct plant *p,
                    double *a, double *b, double *c)
{
	int n = p->n, K = scene->vehicle.n_magnets;
	closed_loop(scene, p, a);
	int m = (loop->magnet >= 1 && loop->magnet <= K ? loop->magnet : 1) - 1;
	break_at(scene, &p->d, p->phi, p->nm, p->car, m, n, b, c);
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			a[(size_t)i * n + j] -= b[i] * c[j];
}

enum mg_status mg_loop_system(const struct mg_scene *scene, const struct mg_loop *loop, double *a,
                              double *b, double *c)
{
	struct plant p;
	enum mg_status st = plant_of(scene, loop, &p);
	if (st != MG_OK)
		return st;
	loop_of(scene, loop, &p, a, b, c);
	plant_free(&p);
	return MG_OK;
}

/* L(j w) by the Schur complement on the vehicle's states (bode_modal.c); false if singular. */
static bool sys_eval(struct mg_bode_eval *s, double w, double complex *out)
{
	if (!mg_bode_eval_loop(s, w, out)) {
		*out = NAN;
		return false;
	}
	return true;
}

enum mg_status mg_open_loop(const struct mg_scene *scene, const struct mg_loop *loop,
                            const double *freq, int count, double *re, double *im)
{
	if (loop->magnet == MG_LOOP_ALL)
		return MG_ERR_INPUT; /* many loops at once have no one L(s) */
	struct mg_bode_eval *s;
	enum mg_status st = mg_bode_eval_create(scene, loop, &s);
	if (st != MG_OK)
		return st;
	for (int i = 0; i < count; i++) {
		double complex l;
		if (!sys_eval(s, 2.0 * MG_PI * freq[i], &l))
			l = NAN;
		re[i] = creal(l);
		im[i] = cimag(l);
	}
	mg_bode_eval_destroy(s);
	return MG_OK;
}

void mg_unwrap_phase(const double *re, const double *im, int count, double *deg)
{
	double turns = 0.0, prev = NAN;
	for (int i = 0; i < count; i++) {
		double ph = atan2(im[i], re[i]) * 180.0 / MG_PI;
		while (isfinite(prev) && ph + turns - prev > 180.0)
			turns -= 360.0;
		while (isfinite(prev) && ph + turns - prev < -180.0)
			turns += 360.0;
		deg[i] = prev = ph + turns;
	}
}

/* Bisection on a sign change of f(w) = Im L (phase crossings) or |L| - 1 (gain crossings). */
static double refine(struct mg_bode_eval *s, double lo, double hi, bool gain)
{
	double complex a;
	sys_eval(s, lo, &a);
	double flo = gain ? cabs(a) - 1.0 : cimag(a); /* kept: lo moves only to a mid */
	for (int it = 0; it < 60; it++) {
		double mid = 0.5 * (lo + hi);
		double complex m;
		sys_eval(s, mid, &m);
		double fmid = gain ? cabs(m) - 1.0 : cimag(m);
		if ((flo <= 0.0) == (fmid <= 0.0))
			lo = mid, flo = fmid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

/*
 * The margins from L on a fine logarithmic grid of w, each crossing refined
 * by bisection: where L crosses the negative real axis (phase -180 deg) the
 * closed loop with the broken loop's gain scaled by 1/|L| has a pole pair at
 * +-j w; where |L| = 1 the phase margin is 180 + arg L.  An open loop that is
 * unstable (the others' loops closed or not, magnetic levitation is) makes
 * the stable gains an interval: its ends are the nearest crossing gains
 * below and above 1 (M-8.3).
 */
/* Every loop's gain scaled by g: stable (no pole in the right half-plane), the crossing. */
static bool all_stable(struct mg_bode_eval *e, double g, double *w, bool *origin, bool *fail)
{
	int z = mg_bode_eval_unstable(e, g, w, origin);
	*fail = *fail || z < 0;
	return z == 0;
}

/* Bisection on the closed loop's stability between gains lo and hi (geometric). */
static double all_refine(struct mg_bode_eval *e, double lo, double hi, double *w, bool *fail)
{
	double w_lo;
	bool o_lo, o_hi, o;
	bool lo_stable = all_stable(e, lo, &w_lo, &o_lo, fail);
	all_stable(e, hi, w, &o_hi, fail);
	for (int it = 0; it < 50 && hi / lo > 1.0 + 1e-10; it++) { /* printed to 4 digits */
		double mid = sqrt(lo * hi);
		if (all_stable(e, mid, w, &o, fail) == lo_stable)
			lo = mid;
		else
			hi = mid;
	}
	double g = sqrt(lo * hi);
	all_stable(e, lo, &w_lo, &o_lo, fail);
	all_stable(e, hi, w, &o_hi, fail);
	if (o_lo != o_hi) /* a real pole through the origin */
		*w = 0.0;
	return g;
}

/*
 * Every magnet's loop gain scaled together (the tuned gain of M-5.6 in all
 * controllers, as `maglev tune` raises it): the gains at which a closed-loop
 * pole crosses the imaginary axis, nearest below and above 1, from the
 * count of right half-plane poles (M-8.3.1) on a logarithmic grid of gains
 * refined by bisection.
 */
static enum mg_status all_margins(struct mg_bode_eval *e, struct mg_margins *out)
{
	*out = (struct mg_margins){.gain_up = INFINITY, .phase = NAN, .f_phase = NAN};
	double w;
	bool origin, fail = false;
	out->stable = all_stable(e, 1.0, &w, &origin, &fail);
	enum { STEPS = 60 }; /* gains 1e-3 .. 1e3 each way, 20 a decade */
	for (int dir = 1; dir >= -1 && !fail; dir -= 2) {
		bool prev = out->stable;
		for (int i = 1; i <= STEPS; i++) {
			double g = pow(10.0, dir * 3.0 * i / STEPS);
			double gp = pow(10.0, dir * 3.0 * (i - 1) / STEPS);
			bool now = all_stable(e, g, &w, &origin, &fail);
			if (now == prev)
				continue;
			double gc = dir > 0 ? all_refine(e, gp, g, &w, &fail)
			                    : all_refine(e, g, gp, &w, &fail);
			if (dir > 0)
				out->gain_up = gc, out->f_up = w / (2.0 * MG_PI);
			else
				out->gain_down = gc, out->f_down = w / (2.0 * MG_PI);
			break;
		}
	}
	return fail ? MG_ERR_LAPACK : MG_OK;
}

/* Every loop's gain scaled by g: A_open + g sum_m b_m c_m^T (the explorer's root locus). */
struct all_loops {
	int n;
	double *open, *bc, *work, *wr, *wi;
};

/* The all-loops matrices of scene: l.open and l.bc (sum b_m c_m^T); false out of memory. */
static enum mg_status all_loops_make(const struct mg_scene *scene, const struct mg_loop *loop,
                                     struct all_loops *l, struct plant *p)
{
	*l = (struct all_loops){0};
	enum mg_status st = plant_of(scene, loop, p);
	if (st != MG_OK)
		return st;
	int n = p->n, K = scene->vehicle.n_magnets;
	size_t nn = (size_t)n * (size_t)n;
	*l = (struct all_loops){n,
	                        malloc(sizeof(double) * nn),
	                        calloc(nn, sizeof(double)),
	                        malloc(sizeof(double) * nn),
	                        malloc(sizeof(double) * (size_t)n),
	                        malloc(sizeof(double) * (size_t)n)};
	double *b = malloc(sizeof(double) * (size_t)n), *c = malloc(sizeof(double) * (size_t)n);
	st = MG_ERR_NOMEM;
	if (l->open && l->bc && l->work && l->wr && l->wi && b && c) {
		closed_loop(scene, p, l->open);
		for (int m = 0; m < mg_train_cars(scene) * K; m++) {
			break_at(scene, &p->d, p->phi, p->nm, m / K, m % K, n, b, c);
			for (int i = 0; i < n; i++)
				for (int j = 0; j < n; j++) {
					l->bc[(size_t)i * n + j] += b[i] * c[j];
					l->open[(size_t)i * n + j] -= b[i] * c[j];
				}
		}
		st = MG_OK;
	}
	free(b);
	free(c);
	return st;
}

static void all_loops_free(struct all_loops *l)
{
	free(l->open);
	free(l->bc);
	free(l->work);
	free(l->wr);
	free(l->wi);
}

enum mg_status mg_loop_locus(const struct mg_scene *scene, bool flexible, const double *gains,
                             int count, double *re, double *im)
{
	if (!mg_lapack()) /* the eigenvalues below are LAPACK's */
		return MG_ERR_NO_LAPACK;
	struct plant p;
	struct all_loops l;
	struct mg_loop every = {MG_LOOP_ALL, flexible, 1};
	enum mg_status st = all_loops_make(scene, &every, &l, &p);
	if (st == MG_OK) {
		size_t nn = (size_t)l.n * (size_t)l.n;
		for (int g = 0; g < count && st == MG_OK; g++) {
			for (size_t i = 0; i < nn; i++)
				l.work[i] = l.open[i] + gains[g] * l.bc[i];
			if (mg_lapack()->dgeev(LAPACK_ROW_MAJOR, 'N', 'N', l.n, l.work, l.n,
			                       re + (size_t)g * l.n, im + (size_t)g * l.n, NULL,
			                       l.n, NULL, l.n) != 0)
				st = MG_ERR_LAPACK;
		}
	}
	all_loops_free(&l);
	plant_free(&p);
	return st;
}

/* The single loop's margins (gain and phase crossings on a grid, refined) and its stability. */
static enum mg_status one_margins(struct mg_bode_eval *s, struct mg_margins *out)
{
	*out = (struct mg_margins){.gain_up = INFINITY, .gain_down = 0.0, .phase = INFINITY};
	enum {
		POINTS = 1000
	}; /* 143 a decade: finer than any crossing's width; refined by bisection */
	double w_lo = 2.0 * MG_PI * 1e-3, w_hi = 2.0 * MG_PI * 1e4;
	double complex l0;
	if (sys_eval(s, 0.0, &l0) && creal(l0) < 0.0) { /* a real pole through the origin */
		double g = 1.0 / fabs(creal(l0));
		if (g > 1.0 && g < out->gain_up)
			out->gain_up = g, out->f_up = 0.0;
		if (g < 1.0 && g > out->gain_down)
			out->gain_down = g, out->f_down = 0.0;
	}
	double complex prev = 0.0;
	double w_prev = 0.0;
	for (int i = 0; i <= POINTS; i++) {
		double w = w_lo * pow(w_hi / w_lo, (double)i / POINTS);
		double complex l;
		if (!sys_eval(s, w, &l))
			continue;
		if (i > 0) {
			if ((cimag(prev) <= 0.0) != (cimag(l) <= 0.0)) {
				double wc = refine(s, w_prev, w, false);
				double complex lc;
				sys_eval(s, wc, &lc);
				if (creal(lc) < 0.0) {
					double g = 1.0 / cabs(lc);
					if (g >= 1.0 && g < out->gain_up)
						out->gain_up = g, out->f_up = wc / (2.0 * MG_PI);
					if (g < 1.0 && g > out->gain_down)
						out->gain_down = g,
						out->f_down = wc / (2.0 * MG_PI);
				}
			}
			if ((cabs(prev) <= 1.0) != (cabs(l) <= 1.0)) {
				double wc = refine(s, w_prev, w, true);
				double complex lc;
				sys_eval(s, wc, &lc);
				double pm = 180.0 + carg(lc) * 180.0 / MG_PI;
				pm = pm > 180.0 ? pm - 360.0 : pm;
				if (fabs(pm) < fabs(out->phase))
					out->phase = pm, out->f_phase = wc / (2.0 * MG_PI);
			}
		}
		prev = l;
		w_prev = w;
	}
	/* the closed loop at the nominal gain: its right half-plane poles counted (M-8.3.1) */
	double w;
	bool origin;
	int z = mg_bode_eval_unstable(s, 1.0, &w, &origin);
	out->stable = z == 0;
	return z < 0 ? MG_ERR_LAPACK : MG_OK;
}

enum mg_status mg_loop_margins(const struct mg_scene *scene, const struct mg_loop *loop,
                               struct mg_margins *out)
{
	struct mg_bode_eval *e;
	enum mg_status st = mg_bode_eval_create(scene, loop, &e);
	if (st == MG_OK)
		st = loop->magnet == MG_LOOP_ALL ? all_margins(e, out) : one_margins(e, out);
	mg_bode_eval_destroy(e);
	return st;
}

enum mg_status mg_loop_bode(const struct mg_scene *scene, const struct mg_loop *loop,
                            const double *freq, int count, double *re, double *im,
                            struct mg_margins *one, struct mg_margins *all)
{
	if (loop->magnet == MG_LOOP_ALL)
		return MG_ERR_INPUT;
	struct mg_bode_eval *e;
	enum mg_status st = mg_bode_eval_create(scene, loop, &e);
	if (st == MG_OK)
		st = one_margins(e, one);
	if (st == MG_OK)
		st = all_margins(e, all);
	for (int i = 0; st == MG_OK && i < count; i++) {
		double complex l;
		sys_eval(e, 2.0 * MG_PI * freq[i], &l);
		re[i] = creal(l);
		im[i] = cimag(l);
	}
	mg_bode_eval_destroy(e);
	return st;
}
