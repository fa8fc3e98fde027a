/*
 * Convergence of whole 12-span default runs (suite 'slow'), docs/model.md
 * sec. 6.4 and 9.4.  Peaks are over every step, as `maglev run` prints them.
 *  - The deck acceleration (the modes up to max(30 Hz, 1.5 f1, f3) of EN
 *    1990 A2.4.4.2.1, here 3 modes up to 58.3 Hz) converges: from 20 to 160
 *    modes it moves by under 2 % (the higher modes act only through the
 *    vehicle's response to the span's deflection, which they hardly change),
 *    and from dt = 1 ms to 0.25 ms by under 1 % (the 58 Hz mode is sampled 17
 *    times a period at 1 ms: its peak is within 1 - cos(pi/17) = 1.7 % at
 *    worst, and the slow first mode carries most of the peak), at 400 and
 *    700 km/h, on the rough rail and on a smooth one.
 *  - The every-mode point-load value does not, which is why it is not the
 *    headline: printed, not asserted (its caveat is in the docs).
 *  - Car body and frame peaks change by under 2 % from dt 1 to 0.25 ms, and
 *    the peak deflections by under 0.01 % from 20 to 40 modes.
 *  - On two-span continuous girders the coupled run converges at second
 *    order in dt (the gap history against dt = 1/8192 s, the paper's flux-pi
 *    law): the modal step is exact, Newmark and the trapezoidal coil rule
 *    are second order.  Under flux-gap the gap-rate feedback meets the
 *    rail's kinks (the deflected line's slope jumps at girder ends), which
 *    a fixed step resolves to first order: printed, not asserted (M-7.5).
 */
#include "harness.h"
#include "mg.h"
#include "scene_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static struct mg_summary run(struct mg_scene s)
{
	struct mg_summary sum;
	if (mg_run(&s, NULL, NULL, &sum) != MG_OK || sum.event.status != MG_OK) {
		fprintf(stderr, "run failed: %s\n", mg_status_str(sum.event.status));
		exit(1);
	}
	return sum;
}

/* The largest peak over the spans of one of the span arrays. */
static double worst(const struct mg_peaks *p, const struct mg_peak *span)
{
	int j = mg_peaks_worst_span(p, span);
	return j < 0 ? 0.0 : fabs(span[j].value);
}

/* Largest relative change of the span peaks of a against b (deck acceleration or deflection). */
static double worst_span_change(const struct mg_peaks *a, const struct mg_peaks *b, bool acc,
                                int *where)
{
	double w = 0.0;
	for (int j = 0; j < a->n_spans; j++) {
		double va = acc ? a->span_deck_acc[j].value : a->span_deflection[j].value;
		double vb = acc ? b->span_deck_acc[j].value : b->span_deflection[j].value;
		double c = fabs(fabs(va) - fabs(vb)) / fabs(vb);
		if (c > w) {
			w = c;
			*where = j + 1;
		}
	}
	return w;
}

static double rel(double a, double b)
{
	return fabs(fabs(a) - fabs(b)) / fabs(b);
}

static void deck_convergence(struct mg_scene base, double kmh, bool rough)
{
	const int modes[] = {20, 40, 80, 160};
	struct mg_scene s = base;
	s.run.speed = kmh / 3.6;
	s.irregularity.enabled = rough;
	const char *rail = rough ? "rough" : "smooth";
	struct mg_summary ref = run(s);
	double deck20 = worst(&ref.peaks, ref.peaks.span_deck_acc);
	printf("#  %g km/h %s rail, largest span peak by modes: deck / every mode [m/s^2]:", kmh,
	       rail);
	double spread = 0.0;
	for (int i = 0; i < 4; i++) {
		struct mg_scene m = s;
		m.guideway.n_modes = modes[i];
		struct mg_summary r = i == 0 ? ref : run(m);
		double deck = worst(&r.peaks, r.peaks.span_deck_acc);
		printf(" %d: %.4f / %.4f;", modes[i], deck,
		       worst(&r.peaks, r.peaks.span_point_acc));
		spread = fmax(spread, rel(deck, deck20));
	}
	printf("\n");
	mg_check(
	    spread < 0.02,
	    "%g km/h %s rail: deck acceleration, 20 to 160 modes: largest change %.4f %% (< 2 %%)",
	    kmh, rail, 100 * spread);
	struct mg_scene f = s;
	f.run.dt = 0.25e-3;
	struct mg_summary fine = run(f);
	int j = 0;
	double c = worst_span_change(&ref.peaks, &fine.peaks, true, &j);
	mg_check(c < 0.01,
	         "%g km/h %s rail: deck acceleration, dt 1 vs 0.25 ms: worst span change %.3f %% "
	         "(span %d, %.4g vs %.4g m/s^2; < 1 %%)",
	         kmh, rail, 100 * c, j, fabs(ref.peaks.span_deck_acc[j - 1].value),
	         fabs(fine.peaks.span_deck_acc[j - 1].value));
	double pa = worst(&ref.peaks, ref.peaks.span_point_acc);
	double pb = worst(&fine.peaks, fine.peaks.span_point_acc);
	printf("#  (every-mode point-load value, not asserted: dt 1 ms %.4f, 0.25 ms %.4f m/s^2, "
	       "%+.1f %%)\n",
	       pa, pb, 100 * (pb / pa - 1));
	if (!rough)
		return;
	double cb = rel(ref.peaks.body_acc.value, fine.peaks.body_acc.value);
	double cf = rel(ref.peaks.frame_acc.value, fine.peaks.frame_acc.value);
	mg_check(
	    cb < 0.02 && cf < 0.02,
	    "%g km/h: car body and frame peak accelerations, dt 1 vs 0.25 ms: %.3f %%, %.3f %%",
	    kmh, 100 * cb, 100 * cf);
	struct mg_scene m = s;
	m.guideway.n_modes = 40;
	struct mg_summary r40 = run(m);
	c = worst_span_change(&ref.peaks, &r40.peaks, false, &j);
	mg_check(c < 1e-4, "%g km/h: 20 vs 40 modes, peak mid-span deflection: %.4f %% (span %d)",
	         kmh, 100 * c, j);
}

/* Magnet 1's gap every 8/1024 s of a 1.6 s run at step dt. */
static int gap_history(struct mg_scene s, double dt, double *out, int max)
{
	s.run.dt = dt;
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&s, &st);
	int per = (int)lround(8.0 / 1024.0 / dt), n = 0, i = 0;
	while ((st = mg_sim_step(sim)) == MG_OK || st == MG_DONE) {
		if (++i % per == 0 && n < max)
			out[n++] = mg_sim_frame(sim)->gap[0];
		if (st == MG_DONE)
			break;
	}
	mg_sim_destroy(sim);
	return n;
}

/* The order of the gap history's error over dt = 4, 2, 1 / 1024 s on two-span girders. */
static double girder_order(enum mg_law law, double e[3])
{
	struct mg_scene s = mg_test_scene("scenes/default.scene");
	s.guideway.n_spans = 4;
	s.guideway.continuous = 2;
	s.irregularity.enabled = false;
	s.settlement.profile = MG_SETTLE_NONE;
	s.controller.law = law;
	s.run.speed = 100.0;
	s.run.t_end = 1.6;
	enum { MAX = 256 };
	double ref[MAX], got[MAX];
	int n = gap_history(s, 1.0 / 8192, ref, MAX);
	for (int p = 0; p < 3; p++) {
		int m = gap_history(s, (4 >> p) / 1024.0, got, MAX);
		e[p] = 0.0;
		for (int i = 0; i < m && i < n; i++)
			e[p] = fmax(e[p], fabs(got[i] - ref[i]));
	}
	return log2(e[0] / e[2]) / 2.0;
}

int main(void)
{
	double e[3];
	double order = girder_order(MG_LAW_FLUX_PI, e);
	mg_check(order >= 1.8,
	         "two-span continuous girders, flux-pi: gap error at dt 3.9, 2.0, 1.0 ms %.2e %.2e "
	         "%.2e m, order %.2f (>= 2 within 10 %%)",
	         e[0], e[1], e[2], order);
	order = girder_order(MG_LAW_FLUX_GAP, e);
	printf(
	    "#  (flux-gap, the rate feedback meeting the kinks at girder ends: %.2e %.2e %.2e m, "
	    "order %.2f, not asserted)\n",
	    e[0], e[1], e[2], order);

	struct mg_scene base = mg_test_scene("scenes/default.scene");
	const double speeds[2] = {400.0, 700.0};
	for (int i = 0; i < 2; i++) {
		deck_convergence(base, speeds[i], true);
		deck_convergence(base, speeds[i], false);
	}
	return mg_check_done();
}
