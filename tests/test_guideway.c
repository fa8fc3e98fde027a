/*
 * The coupled run on continuous, elastically supported girders (docs/model.md
 * sec. 6.5-6.8), against derivations that are not the code:
 *  - the girders' path (exact modes, four-phase modal step) on the paper's
 *    simply supported spans gives the sine path's run to round-off: the two
 *    are independent implementations of one model;
 *  - a quasi-static crossing (2 km/h) of two-span continuous girders: the
 *    mid-span deflections are the static ones under the magnets' forces,
 *    from the three-moment equation (support moment M_B = -P a (L^2 - a^2) /
 *    (4 L^2) for P at a in either span, measured from its far end), within
 *    1 % as the paper's slow test;
 *  - the same on one span on two springs k: the simply supported deflection
 *    plus the mean of the springs' compressions R/k (heavily damped: a load
 *    stepping onto a sprung girder end is applied at once, and rings);
 *  - a settled middle support of a two-span girder: the static line at
 *    mid-span is 11/16 of the settlement (U = 3D x/(2L) - D x^3/(2 L^3));
 *  - the girders' modal step alone, under forces that vary smoothly in time
 *    and cross interior and elastic supports: its error falls as dt^4 (the
 *    force's cubic Hermite history is the only approximation), at least as
 *    fast as dt^2 asserted;
 *  - each table of struct guideway_ops alone (the spans', the girders'),
 *    driven through its calls as sim.c drives it, for a constant force
 *    crossing one undamped simple span: mid-span u_d and acceleration are the
 *    modal series of the moving load (Fryba), per mode
 *    q_n = 2P/(mL) (sin(w t) - (w/omega) sin(omega t)) / (omega^2 - w^2),
 *    w = n pi v / L, within 1e-9 of its size (the step is exact for a
 *    constant force); the static line of two settled supports is straight.
 */
#include "guideway_impl.h"
#include "harness.h"
#include "mg.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void test_same_as_sine(void)
{
	const double kmh[2] = {400.0, 700.0};
	for (int i = 0; i < 2; i++) {
		struct mg_scene s = mg_test_scene("scenes/default.scene");
		s.run.speed = kmh[i] / 3.6;
		enum mg_status st;
		struct mg_sim *a = mg_sim_create(&s, &st), *b = mg_sim_create_girders(&s, &st);
		if (!a || !b) {
			mg_check(false, "sims: %s", mg_status_str(st));
			return;
		}
		double gap = 0.0, acc = 0.0, acc_size = 0.0, u = 0.0, deck = 0.0, deck_size = 0.0;
		enum mg_status sa, sb;
		do {
			sa = mg_sim_step(a);
			sb = mg_sim_step(b);
			const struct mg_frame *fa = mg_sim_frame(a), *fb = mg_sim_frame(b);
			for (int k = 0; k < fa->magnets; k++)
				gap = fmax(gap, fabs(fa->gap[k] - fb->gap[k]));
			acc = fmax(acc, fabs(fa->car[0].body[2] - fb->car[0].body[2]));
			acc_size = fmax(acc_size, fabs(fa->car[0].body[2]));
			for (int j = 1; j <= s.guideway.n_spans; j++) {
				double ua, ub, da, db;
				mg_sim_midspan(a, j, &ua, &da, NULL);
				mg_sim_midspan(b, j, &ub, &db, NULL);
				u = fmax(u, fabs(ua - ub));
				deck = fmax(deck, fabs(da - db));
				deck_size = fmax(deck_size, fabs(da));
			}
		} while (sa == MG_OK && sb == MG_OK);
		mg_check(
		    sa == MG_DONE && sb == MG_DONE && gap < 1e-13 && u < 1e-13 &&
		        acc < 1e-11 * acc_size && deck < 1e-10 * deck_size,
		    "%g km/h: the girders' path = the sine path on Table 1 spans: gaps %.1e m, "
		    "mid-span u %.1e m, body acc %.1e, deck acc %.1e (relative)",
		    kmh[i], gap, u, acc / acc_size, deck / deck_size);
		mg_sim_destroy(a);
		mg_sim_destroy(b);
	}
}

/* Static deflection at x of a simply supported span under a point load P at a. */
static double static_point(double L, double ei, double P, double a, double x)
{
	if (x > a) {
		a = L - a;
		x = L - x;
	}
	double b = L - a;
	return P * b * x * (L * L - b * b - x * x) / (6.0 * ei * L);
}

/*
 * Mid-span deflection of span 1 or 2 of two equal continuous spans (0..2L)
 * under P at x (three-moment equation): the simply supported span's own,
 * plus the support moment's M x (L^2 - x^2)/(6 EI L) on both.
 */
static double two_span_mid(double L, double ei, double P, double x, int span)
{
	double a = x < L ? x : 2 * L - x; /* from the far end of its own span */
	double mb = -P * a * (L * L - a * a) / (4 * L * L);
	bool own = (span == 1) == (x < L);
	double xm = 0.5 * L;
	double w = mb * xm * (L * L - xm * xm) / (6 * ei * L);
	if (own)
		w += static_point(L, ei, P, x < L ? x : x - L, xm);
	return w;
}

static struct mg_scene slow_scene(void)
{
	struct mg_scene s = mg_test_scene("scenes/default.scene");
	s.irregularity.enabled = false;
	s.settlement.profile = MG_SETTLE_NONE;
	s.run.speed = 2.0 / 3.6; /* alpha = 0.0017: quasi-static */
	s.run.dt = 5e-3;
	return s;
}

static void test_slow_two_span(void)
{
	struct mg_scene s = slow_scene();
	s.guideway.n_spans = 2;
	s.guideway.continuous = 2;
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&s, &st);
	double L = s.guideway.span_length, EI = s.guideway.ei, err = 0.0, size = 0.0;
	const struct mg_derived *d = mg_sim_derived(sim);
	while (mg_sim_step(sim) == MG_OK) {
		const struct mg_frame *f = mg_sim_frame(sim);
		for (int j = 1; j <= 2; j++) {
			double want = 0.0, got;
			for (int k = 0; k < f->magnets; k++) {
				double x = f->x_front - d->offset[k];
				if (x > 0.0 && x < 2 * L)
					want += two_span_mid(L, EI, f->force[k], x, j);
			}
			mg_sim_midspan(sim, j, &got, NULL, NULL);
			err = fmax(err, fabs(got - want));
			size = fmax(size, fabs(want));
		}
	}
	mg_check(err < 0.01 * size,
	         "2 km/h over two-span continuous girders: mid-span deflections = the three-moment "
	         "equation's within %.2f %% (of %.3g mm)",
	         100 * err / size, size * 1e3);
	mg_sim_destroy(sim);
}

static void test_slow_springs(void)
{
	struct mg_scene s = slow_scene();
	s.guideway.n_spans = 1;
	/* a load that steps off the rigid approach onto a sprung girder end is applied at
	 * once (the shape is not zero there) and the girder rings: damped hard (zeta 0.7),
	 * it has settled 0.2 s later, when the comparison resumes */
	s.guideway.damping = 2e5;
	double k = 5e8;
	s.guideway.support_stiffness.n = 1;
	s.guideway.support_stiffness.v[0] = k;
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&s, &st);
	double L = s.guideway.span_length, EI = s.guideway.ei, err = 0.0, size = 0.0, springs = 0.0;
	const struct mg_derived *d = mg_sim_derived(sim);
	double last_step = -1.0; /* when a magnet last stepped on or off */
	while (mg_sim_step(sim) == MG_OK) {
		const struct mg_frame *f = mg_sim_frame(sim);
		double want = 0.0, spring = 0.0, got, travel = s.run.speed * s.run.dt;
		for (int k2 = 0; k2 < f->magnets; k2++) {
			double x = f->x_front - d->offset[k2], P = f->force[k2];
			if ((x > 0.0 && x <= travel) || (x > L && x <= L + travel))
				last_step = f->t;
			if (x > 0.0 && x < L) {
				/* reactions P (L - x)/L and P x/L compress the springs by R/k */
				spring += 0.5 * (P * (L - x) / L + P * x / L) / k;
				want += static_point(L, EI, P, x, 0.5 * L);
			}
		}
		want += spring;
		mg_sim_midspan(sim, 1, &got, NULL, NULL);
		if (last_step >= 0.0 && f->t - last_step < 0.2)
			continue;
		err = fmax(err, fabs(got - want));
		size = fmax(size, fabs(want));
		springs = fmax(springs, spring);
	}
	mg_check(err < 0.01 * size && springs > 0.05 * size,
	         "2 km/h over a span on springs of %.1e N/m: mid-span = bending + the springs' "
	         "compression (%.2g of %.3g mm) within %.2f %% (0.2 s after a magnet steps on)",
	         k, springs * 1e3, size * 1e3, 100 * err / size);
	mg_sim_destroy(sim);
}

static void test_settled_continuous(void)
{
	struct mg_scene s = slow_scene();
	s.guideway.n_spans = 2;
	s.guideway.continuous = 2;
	s.settlement.profile = MG_SETTLE_LIST;
	s.settlement.supports.n = 3;
	s.settlement.supports.v[1] = 0.04;
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&s, &st);
	double u1 = mg_sim_midspan_static(sim, 1), u2 = mg_sim_midspan_static(sim, 2);
	mg_check(fabs(u1 - 11.0 / 16.0 * 0.04) < 1e-15 && fabs(u2 - u1) < 1e-15,
	         "settled middle support of a continuous girder: static line at mid-span 11/16 D "
	         "(%.6f m, %.6f m; the paper's rigid-body line would give D/2)",
	         u1, u2);
	mg_sim_destroy(sim);
}

/* Mid-span u_d of span 2 at t_end under 8 smoothly varying forces moving at v over girders. */
static double forced_girder(const struct mg_scene *s, double v, double dt, double t_end)
{
	enum { NL = 8 };
	enum mg_status st;
	struct mg_gway *w = gw_create(s, v, dt, NL, &st);
	if (!w)
		return NAN;
	int steps = (int)lround(t_end / dt), nm = w->nm;
	double *phi = calloc((size_t)(NL * nm), sizeof *phi), *phix = calloc((size_t)(NL * nm), 8);
	int girder[NL];
	double P = 1e5, om = 2 * MG_PI * 3.0;
	for (int i = 0; i < steps; i++) {
		double x0[NL], x1[NL], f0[NL], d0[NL], f1[NL], d1[NL], t0 = i * dt,
		                                                       t1 = (i + 1) * dt;
		for (int k = 0; k < NL; k++) {
			x0[k] = v * t0 - 3.0 * k;
			x1[k] = v * t1 - 3.0 * k;
			f0[k] = P * (1.0 + 0.2 * sin(om * t0 + k));
			d0[k] = P * 0.2 * om * cos(om * t0 + k);
			f1[k] = P * (1.0 + 0.2 * sin(om * t1 + k));
			d1[k] = P * 0.2 * om * cos(om * t1 + k);
		}
		gw_prepare(w, NL, x1, NULL, girder, phi, phix);
		gw_begin(w, NL, x0, f0, d0);
		gw_trial(w, f1, d1);
		gw_commit(w, NL, f1, phi);
	}
	double ud, deck, point;
	gw_midspan(w, s, 2, &ud, &deck, &point);
	free(phi);
	free(phix);
	gw_destroy(w);
	return ud;
}

static void test_forced_order(void)
{
	struct mg_scene s = mg_scene_default();
	s.guideway.n_spans = 3;
	s.guideway.continuous = 3;
	s.guideway.support_stiffness.n = 4;
	const double k[4] = {8e8, INFINITY, 2e9, 8e8};
	memcpy(s.guideway.support_stiffness.v, k, sizeof k);
	s.settlement.profile = MG_SETTLE_NONE;
	double v = 60.0, t_end = 1.0;
	double ref = forced_girder(&s, v, 1.0 / 4096, t_end), e[3];
	for (int i = 0; i < 3; i++)
		e[i] = fabs(forced_girder(&s, v, (4 >> i) / 1024.0, t_end) - ref);
	double order = log2(e[0] / e[2]) / 2.0;
	mg_check(order >= 2.0,
	         "the girders' modal step under smooth moving forces: error at dt 3.9, 2.0, 1.0 ms "
	         "%.2e %.2e %.2e m, order %.2f (>= 2; the Hermite force history makes it 4)",
	         e[0], e[1], e[2], order);
}

/* One table alone, sim.c's calls: a constant force P crossing span 1 of s at speed v. */
static void ops_alone(const struct guideway_ops *ops, const struct mg_scene *s, double P,
                      double t_end, double *err_u, double *err_a, double *err_deck, double *size_u,
                      double *size_a, double *err_static, double *err_read)
{
	enum mg_status st;
	struct mg_derived d;
	mg_derive(s, &d);
	*err_u = *err_a = *err_deck = *err_static = *err_read = INFINITY;
	*size_u = *size_a = 1.0;
	void *gw = ops->create(s, &d, 1, &st);
	if (!gw)
		return;
	int nm = ops->modes(gw);
	double L = s->guideway.span_length, v = s->run.speed, dt = s->run.dt;
	double m = s->guideway.mass, ei = s->guideway.ei, s0 = s->settlement.supports.v[0];
	double s1 = s->settlement.supports.v[1];
	double us, usx, ul[2] = {-1.0, -1.0}, ulx[2] = {-1.0, -1.0}, xq = 0.25 * L,
	                xs[2] = {xq, xq};
	int on[2] = {1, 2}; /* the second is past the spans: left as it was */
	ops->static_line(gw, xq, &us, &usx);
	ops->static_lines_on(gw, 2, on, xs, ul, ulx);
	*err_static = fmax(fabs(ops->midspan_static(gw, 1) - 0.5 * (s0 + s1)),
	                   fmax(fabs(us - (0.75 * s0 + 0.25 * s1)), fabs(ul[0] - us)));
	*err_static = fmax(*err_static, fmax(fabs(usx - (s1 - s0) / L), fabs(ulx[0] - usx)));
	if (ul[1] != -1.0 || ulx[1] != -1.0)
		*err_static = INFINITY;
	double *shape = calloc((size_t)(6 * nm), sizeof *shape);
	double *sh0 = shape, *c0 = shape + nm, *sh1 = shape + 2 * nm, *c1 = shape + 3 * nm;
	double *sx1 = shape + 4 * nm;
	int span0 = -1, span1, steps = (int)lround(t_end / dt);
	double x0 = -0.5 * v * dt, zero = 0.0; /* enters the span half a step in */
	*err_u = *err_a = *err_deck = *size_u = *size_a = 0.0;
	for (int i = 0; i < steps; i++) {
		double x1 = x0 + v * dt, *swap;
		int on1 = x1 < 0.0 ? 0 : x1 <= L ? 1 : 2;
		ops->place(gw, 1, &x1, &on1, &span1, sh1, c1, sx1);
		ops->begin(gw, 1, &x0, &P, &zero, sh0, c0, &span0);
		ops->trial(gw, &P, &zero);
		ops->commit(gw, 1, &x1, &P, sh1, &span1);
		swap = sh0, sh0 = sh1, sh1 = swap;
		swap = c0, c0 = c1, c1 = swap;
		span0 = span1;
		x0 = x1;
		double t = (i + 1) * dt - 0.5 * dt, want_u = 0.0, want_a = 0.0,
		       want_deck = 0.0; /* on the span */
		for (int n = 1; n <= nm; n += 2) {
			double w = n * MG_PI * v / L, om = pow(n * MG_PI / L, 2) * sqrt(ei / m);
			double amp = 2.0 * P / (m * L) / (om * om - w * w),
			       sign = n % 4 == 1 ? 1 : -1;
			want_u += sign * amp * (sin(w * t) - w / om * sin(om * t));
			want_a += sign * amp * (-w * w * sin(w * t) + w * om * sin(om * t));
			if (n <= d.deck_modes) /* the EN 1990 band: modes up to f_deck (M-9.4) */
				want_deck = want_a;
		}
		double ud, deck, point, u, u_x;
		ops->midspan(gw, 1, &ud, &deck, &point);
		ops->deflection(gw, 0.5 * L, &u, &u_x);
		*err_u = fmax(*err_u, fabs(ud - want_u));
		*err_a = fmax(*err_a, fabs(point - want_a));
		*err_deck = fmax(*err_deck, fabs(deck - want_deck));
		*size_u = fmax(*size_u, fabs(want_u));
		*size_a = fmax(*size_a, fabs(want_a));
		*err_read = i ? fmax(*err_read, fabs(u - ud)) : fabs(u - ud);
	}
	free(shape);
	ops->destroy(gw);
}

static void test_ops_alone(void)
{
	struct mg_scene s = mg_test_scene("scenes/default.scene");
	s.guideway.n_spans = 1;
	s.guideway.n_modes = 9;
	s.guideway.damping = 0.0;
	s.settlement.profile = MG_SETTLE_LIST;
	s.settlement.supports.n = 2;
	s.settlement.supports.v[0] = 0.01;
	s.settlement.supports.v[1] = 0.03;
	s.run.speed = 50.0;
	s.run.dt = 1e-3;
	const struct guideway_ops *table[2] = {&mg_guideway_spans, &mg_guideway_girders};
	for (int i = 0; i < 2; i++) {
		double eu, ea, ed, su, sa, es, er;
		ops_alone(table[i], &s, 1e5, 0.4, &eu, &ea, &ed, &su, &sa, &es, &er);
		mg_check(
		    eu < 1e-9 * su && ea < 1e-9 * sa && ed < 1e-9 * sa && es < 1e-15 &&
		        er <= 1e-9 * su,
		    "%s table alone, 1e5 N at 50 m/s over an undamped span: mid-span u_d %.1e, "
		    "acceleration %.1e, deck band's %.1e of the modal series (%.3g mm, %.3g "
		    "m/s^2); static line %.1e m off straight; deflection(L/2) - u_d %.1e m",
		    table[i]->name, eu / su, ea / sa, ed / sa, su * 1e3, sa, es, er);
	}
}

int main(void)
{
	test_ops_alone();
	test_forced_order();
	test_same_as_sine();
	test_slow_two_span();
	test_slow_springs();
	test_settled_continuous();
	return mg_check_done();
}
