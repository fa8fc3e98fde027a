/*
 * The layout factor of docs/model.md M-9.2b against a computation that is not
 * its formula: the first mode of an undamped simple span, q'' + w^2 q =
 * sum_k sin(pi (v t - o_k) / L) while load k is on the span, integrated by
 * RK4 until every load has left; the free vibration's amplitude
 * sqrt(q^2 + (q'/w)^2), divided by n loads times one load's largest,
 * 2 W / (w |w^2 - W^2|) with W = pi v / L (the modal force per unit load).
 */
#include "harness.h"
#include "mg.h"
#include "scene_io.h"

#include <math.h>
#include <stdio.h>

static double force(double t, double v, double L, const double *o, int n)
{
	double f = 0.0;
	for (int k = 0; k < n; k++) {
		double x = v * t - o[k];
		if (x > 0.0 && x < L)
			f += sin(MG_PI * x / L);
	}
	return f;
}

/* the residual amplitude over n loads' largest, by RK4 */
static double residual(const struct mg_scene *s, double v)
{
	struct mg_derived d;
	mg_derive(s, &d);
	double o[MG_MAX_MAGNETS * 8];
	int n = 0;
	for (int c = 0; c < d.cars; c++)
		for (int k = 0; k < s->vehicle.n_magnets; k++)
			o[n++] = c * (s->vehicle.length + s->train.car_gap) + d.offset[k];
	double L = s->guideway.span_length, w = 2.0 * MG_PI * d.f1, W = MG_PI * v / L;
	double t_end = (L + o[n - 1]) / v, h = fmin(1e-5, 2e-3 / d.f1);
	int steps = (int)ceil(t_end / h);
	h = t_end / steps;
	double q = 0.0, p = 0.0; /* p = q' */
	for (int i = 0; i < steps; i++) {
		double t = i * h;
		double k1q = p, k1p = force(t, v, L, o, n) - w * w * q;
		double k2q = p + 0.5 * h * k1p,
		       k2p = force(t + 0.5 * h, v, L, o, n) - w * w * (q + 0.5 * h * k1q);
		double k3q = p + 0.5 * h * k2p,
		       k3p = force(t + 0.5 * h, v, L, o, n) - w * w * (q + 0.5 * h * k2q);
		double k4q = p + h * k3p, k4p = force(t + h, v, L, o, n) - w * w * (q + h * k3q);
		q += h / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
		p += h / 6.0 * (k1p + 2 * k2p + 2 * k3p + k4p);
	}
	double one = 2.0 * W / (w * fabs(w * w - W * W));
	return hypot(q, p / w) / (n * one);
}

static void check_at(const struct mg_scene *s, double v, const char *what)
{
	double got = mg_layout_factor(s, v), want = residual(s, v);
	/* RK4 at <= 1e-5 s resolves the amplitude to ~1e-6; the loads' switching on
	 * between steps costs ~h/T of the force, 1e-4 */
	mg_check(fabs(got - want) <= 2e-3, "%s at %.1f km/h: layout factor %.5f, by RK4 %.5f", what,
	         v * 3.6, got, want);
}

int main(void)
{
	struct mg_scene s = mg_test_scene("scenes/default.scene");
	struct mg_derived d;
	mg_derive(&s, &d);
	double L = s.guideway.span_length;
	/* the default: magnets d apart, L/d = 7, so the magnet-passing resonance adds up whole */
	check_at(&s, d.f1 * d.spacing, "default, magnet passing i = 1");
	mg_check_abs(mg_layout_factor(&s, d.f1 * d.spacing), 1.0, 1e-9,
	             "default: L/d an integer, |cos(pi L/d)| = 1");
	check_at(&s, d.f1 * L, "default, span passing i = 1");
	check_at(&s, d.f1 * L / 2, "default, span passing i = 2");
	check_at(&s, 333 / 3.6, "default");
	/* L/d = 7.5: the first kind of cancellation (Xia et al. 2014), L/d = (2m - 1)/(2 i) */
	struct mg_scene c = s;
	c.guideway.span_length = 7.5 * d.spacing;
	mg_derive(&c, &d);
	mg_check_abs(mg_layout_factor(&c, d.f1 * d.spacing), 0.0, 1e-9,
	             "L/d = 7.5: the magnet-passing resonance cancelled");
	check_at(&c, d.f1 * d.spacing, "L/d = 7.5, magnet passing i = 1");
	/* a train of three cars, uniform magnets, 1.5 m apart */
	struct mg_scene t = s;
	t.train.cars = 3;
	t.train.car_gap = 1.5;
	t.vehicle.layout = MG_LAYOUT_UNIFORM;
	mg_derive(&t, &d);
	check_at(&t, 250 / 3.6, "3 cars, uniform");
	check_at(&t, d.f1 * L / 3, "3 cars, span passing i = 3");
	/* where it is not defined */
	struct mg_scene g = s;
	g.guideway.continuous = 3;
	mg_check(isnan(mg_layout_factor(&g, 100.0)),
	         "continuous girders: not a sine first mode, NAN");
	return mg_check_done();
}
