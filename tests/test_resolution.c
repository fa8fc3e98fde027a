/*
 * M-4.5: a disturbance shorter than a few steps of travel is refused with the
 * dt it needs (docs/model.md sec. 4.5).  Unit checks (default) and, with
 * --convergence (suite 'slow'), the convergence study that sets the thresholds:
 * peaks of whole runs against a run of 128 steps over the feature.
 */
#include "harness.h"
#include "mg.h"
#include "scene_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double positions[] = {150.0, 150.03, 150.06, 150.09}; /* m */

/* The 5 mm x 0.1 m bump at 400 km/h on the default scene. */
static struct mg_scene bump_scene(double pos, double dt)
{
	struct mg_scene s = mg_scene_default();
	s.irregularity.profile = MG_IRR_BUMP;
	s.irregularity.height = 0.005;
	s.irregularity.length = 0.1;
	s.irregularity.position = pos;
	s.run.dt = dt;
	return s;
}

static bool run(const struct mg_scene *s, struct mg_summary *sum)
{
	return mg_run(s, NULL, NULL, sum) == MG_OK && sum->event.status == MG_OK;
}

static void test_refusals(void)
{
	/* 100 mm x 11 mm at 1 ms: 0.099 steps long, needs 0.011/(16 v) = 6.1875 us */
	struct mg_scene s = bump_scene(150.0, 1e-3);
	s.irregularity.height = 0.1;
	s.irregularity.length = 0.011;
	struct mg_problem pr[8];
	int n = mg_scene_check(&s, pr, 8);
	mg_check(n == 1 && strcmp(pr[0].key, "irregularity.length") == 0 &&
	             strstr(pr[0].message, "0.099 steps long") &&
	             strstr(pr[0].message, "needs run.dt <= 0.00618 ms at this speed"),
	         "100 mm x 11 mm bump at dt 1 ms refused: %s: %s", n ? pr[0].key : "-",
	         n ? pr[0].message : "(accepted)");
	s.run.dt = 0.00618e-3;
	n = mg_scene_check(&s, pr, 8);
	mg_check(n == 0, "the dt it asks for (0.00618 ms) is accepted (%d problems)", n);

	struct mg_scene b = bump_scene(150.0, 1e-3);
	n = mg_scene_check(&b, pr, 8);
	mg_check(n == 1 && strstr(pr[0].message, "needs run.dt <= 0.0562 ms"),
	         "5 mm x 0.1 m bump at dt 1 ms refused: %s", n ? pr[0].message : "(accepted)");
	b.irregularity.profile = MG_IRR_STEP; /* a rise needs 8: 0.1/(8 v) = 0.1125 ms */
	n = mg_scene_check(&b, pr, 8);
	mg_check(n == 1 && strstr(pr[0].message, "step's rise") &&
	             strstr(pr[0].message, "needs run.dt <= 0.112 ms"),
	         "a 0.1 m step at dt 1 ms refused: %s", n ? pr[0].message : "(accepted)");
	b.irregularity.height = 0.0;
	mg_check(mg_scene_check(&b, pr, 8) == 0, "a step of height 0 resolves nothing: accepted");

	/* PSD: 1 m at 1080 km/h and 1 ms is 3.33 steps; 1/(5 * 300) s = 0.667 ms */
	struct mg_scene p = mg_scene_default();
	p.run.speed = 300.0;
	n = mg_scene_check(&p, pr, 8);
	mg_check(n == 1 && strcmp(pr[0].key, "irregularity.wavelength_min") == 0 &&
	             strstr(pr[0].message, "needs run.dt <= 0.666 ms"),
	         "PSD down to 1 m at 1080 km/h, 1 ms refused: %s", n ? pr[0].message : "-");
	p.irregularity.enabled = false;
	mg_check(mg_scene_check(&p, pr, 8) == 0, "the same with the irregularity off: accepted");
}

/* The 0.1 m bump at dt 0.05 ms (18 steps): accepted, a_v the same wherever it starts. */
static void test_resolved_bump(void)
{
	double lo = INFINITY, hi = 0.0;
	bool ok = true;
	for (int i = 0; i < 4; i++) {
		struct mg_scene s = bump_scene(positions[i], 0.05e-3);
		struct mg_problem pr[4];
		struct mg_summary sum;
		ok = ok && mg_scene_check(&s, pr, 4) == 0 && run(&s, &sum);
		double a = fabs(sum.peaks.body_acc.value);
		lo = fmin(lo, a), hi = fmax(hi, a);
		printf("#   bump at %.2f m: a_v %.4f m/s^2\n", positions[i], a);
	}
	mg_check(ok && hi / lo - 1.0 < 0.005,
	         "0.1 m bump at dt 0.05 ms: accepted, completed, a_v %.4f..%.4f m/s^2 over the "
	         "four positions (%.2f %%, within 0.5 %%)",
	         lo, hi, 100.0 * (hi / lo - 1.0));
}

/* Every shipped scene at its own dt, 100 to 700 km/h every 5 km/h. */
static void test_shipped_scenes(void)
{
	const char *names[] = {"default", "tr06", "transrapid-train", "yau2009-mg1", "yau2009-mg2"};
	for (int k = 0; k < 5; k++) {
		char path[128];
		snprintf(path, sizeof path, "scenes/%s.scene", names[k]);
		struct mg_scene s = mg_scene_default();
		struct mg_diags d = {0};
		if (mg_scene_load(path, NULL, 0, &s, &d) != 0) {
			mg_check(false, "%s: %s", path, d.n ? d.text[0] : "unreadable");
			continue;
		}
		int bad = 0;
		double first_bad = NAN;
		for (int kmh = 100; kmh <= 700; kmh += 5) {
			struct mg_scene v = s;
			struct mg_problem pr[4];
			v.run.speed = kmh / 3.6;
			if (mg_scene_check(&v, pr, 4) != 0 && bad++ == 0)
				first_bad = kmh;
		}
		mg_check(bad == 0, "%s valid at dt %g ms over 100-700 km/h (%d refused, first %g)",
		         path, 1e3 * s.run.dt, bad, first_bad);
	}
}

/* Relative changes of |a_v|, h_min and i_max of a against ref, each the worst so far. */
struct changes {
	double body_acc, gap, current;
};

static void change(const struct mg_summary *a, const struct mg_summary *ref, struct changes *c)
{
	const struct mg_peaks *p = &a->peaks, *q = &ref->peaks;
	c->body_acc =
	    fmax(c->body_acc, fabs(fabs(p->body_acc.value) / fabs(q->body_acc.value) - 1.0));
	c->gap = fmax(c->gap, fabs(p->gap_min.value / q->gap_min.value - 1.0));
	c->current = fmax(c->current, fabs(p->current_max.value / q->current_max.value - 1.0));
}

/* The 5 mm x 0.1 m feature at 400 km/h, n steps over it, against 128 steps: the worst
 * changes over the four positions (INFINITY if a run failed). */
static struct changes study(enum mg_irr_profile profile, double n)
{
	struct changes c = {0};
	for (int i = 0; i < 4; i++) {
		struct mg_scene s = bump_scene(positions[i], 0.0), r;
		s.settlement.profile = MG_SETTLE_NONE; /* the bump's own peaks */
		s.irregularity.profile = profile;
		r = s;
		s.run.dt = s.irregularity.length / (n * s.run.speed);
		r.run.dt = r.irregularity.length / (128.0 * r.run.speed);
		struct mg_summary a, ref;
		if (!run(&s, &a) || !run(&r, &ref))
			return (struct changes){INFINITY, INFINITY, INFINITY};
		change(&a, &ref, &c);
	}
	return c;
}

/*
 * The thresholds: at MG_STEPS_PER_BUMP (a bump) or MG_STEPS_PER_RISE (a step) steps over b,
 * a_v and h_min within 1 % of the converged run and i_max within 1.5 %; at half as many,
 * a_v is not within 1 % (the threshold is not looser than it must be by a factor 2).
 */
static void test_convergence(void)
{
	const char *name[] = {"bump", "step"};
	double need[] = {MG_STEPS_PER_BUMP, MG_STEPS_PER_RISE};
	for (int k = 0; k < 2; k++) {
		enum mg_irr_profile pf = k ? MG_IRR_STEP : MG_IRR_BUMP;
		struct changes at = study(pf, need[k]), half = study(pf, 0.5 * need[k]);
		mg_check(at.body_acc < 0.01 && at.gap < 0.01 && at.current < 0.015 &&
		             half.body_acc > 0.01,
		         "5 mm x 0.1 m %s at 400 km/h, %g steps over b against 128: a_v %.2f %%, "
		         "h_min %.3f %%, i_max %.2f %%; at %g steps a_v %.2f %% (not within 1 %%)",
		         name[k], need[k], 100.0 * at.body_acc, 100.0 * at.gap, 100.0 * at.current,
		         0.5 * need[k], 100.0 * half.body_acc);
	}
	/* PSD: the default rail at 700 km/h, 5 steps per 1 m wave against 40 */
	struct mg_scene s = mg_scene_default(), r;
	s.settlement.profile = MG_SETTLE_NONE;
	s.run.speed = 700.0 / 3.6;
	r = s;
	s.run.dt = s.irregularity.wavelength_min / (MG_STEPS_PER_WAVELENGTH * s.run.speed);
	r.run.dt = r.irregularity.wavelength_min / (40.0 * r.run.speed);
	struct mg_summary a, ref;
	struct changes c = {INFINITY, INFINITY, INFINITY};
	double f = INFINITY;
	if (run(&s, &a) && run(&r, &ref)) {
		c = (struct changes){0};
		change(&a, &ref, &c);
		f = fabs(a.peaks.frame_acc.value / ref.peaks.frame_acc.value - 1.0);
	}
	mg_check(c.body_acc < 0.01 && c.gap < 0.01 && c.current < 0.01 && f < 0.01,
	         "PSD down to 1 m at 700 km/h, %g steps a wave against 40: a_v %.2f %%, h_min "
	         "%.3f %%, i_max %.2f %%, a_frame %.2f %%",
	         MG_STEPS_PER_WAVELENGTH, 100.0 * c.body_acc, 100.0 * c.gap, 100.0 * c.current,
	         100.0 * f);
}

int main(int argc, char **argv)
{
	if (argc > 1 && strcmp(argv[1], "--convergence") == 0) {
		test_convergence();
		return mg_check_done();
	}
	test_refusals();
	test_resolved_bump();
	test_shipped_scenes();
	return mg_check_done();
}
