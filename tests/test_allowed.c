/*
 * The sweep's answer (src/core/allowed.c, docs/model.md M-9.9) on synthetic uses whose
 * crossings are worked by hand in each comment:
 *  - a range that passes throughout: allowed = the top, no band;
 *  - a range that fails at its first point and passes later: allowed >= where it passes
 *    from (the band's interpolated upper edge); failing at every point: allowed < the bottom;
 *  - the passing windows: the range less every band (an outcome's to its neighbours);
 *  - two criteria crossing between the same two points: the one of the lower edge governs,
 *    each edge linear in its own use;
 *  - a resonance band that fails and passes again above it: the allowed value is its lower
 *    edge, the band's upper edge is interpolated, a later band runs to the last point;
 *  - a run that did not complete fails as its outcome at the point, never interpolated;
 *  - a column of no limit (NaN) is never judged; an infinite use puts the edge at the
 *    passing point; a use of exactly 1 passes.
 */
#include "allowed.h"
#include "harness.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const bool all_done[16] = {true, true, true, true, true, true, true, true,
                                  true, true, true, true, true, true, true, true};

static void check_passes(void)
{
	double x[] = {1, 2, 3}, use[] = {0.2, 0.5, 1.0};
	struct mg_allowed_points p = {3, x, 1, use, all_done, NULL};
	static struct mg_allowed a;
	mg_allowed_find(&p, &a);
	mg_check(a.what == MG_ALLOWED_PASSES && a.value == 3 && a.governing == MG_ALLOWED_NO_ONE &&
	             a.n_bands == 0 && a.point == -1,
	         "every point passes (a use of exactly 100 %% too): allowed >= the top, 3 (got "
	         "case %d, %g, %d bands)",
	         a.what, a.value, a.n_bands);
	mg_check_abs(a.use_max, 1.0, 0.0, "the largest use, 1");
}

static void check_first_fails(void)
{
	/* use 1.2 at x = 1, 0.8 at x = 2: the band's upper edge 1 + (1.2 - 1) / 0.4 = 1.5, and
	 * the range passes from there (a key whose failures are at its low end: a gap) */
	double x[] = {1, 2, 3}, use[] = {1.2, 0.8, 0.5};
	struct mg_allowed_points p = {3, x, 1, use, all_done, NULL};
	static struct mg_allowed a;
	mg_allowed_find(&p, &a);
	mg_check(a.what == MG_ALLOWED_PASSES_FROM && fabs(a.value - 1.5) < 1e-12 &&
	             a.governing == 0 && a.point == 1 && a.interpolated,
	         "fails at the first point, passes later: allowed >= 1.5, where criterion 0 "
	         "passes from (got case %d, %g, %d, point %d)",
	         a.what, a.value, a.governing, a.point);
	mg_check(a.n_bands == 1 && a.band[0].from_first && !a.band[0].to_last &&
	             a.band[0].lo == 1 && fabs(a.band[0].hi - 1.5) < 1e-12,
	         "its band runs from the range's first point to 1.5 (got %d bands, %g to %g)",
	         a.n_bands, a.band[0].lo, a.band[0].hi);
	mg_check(a.n_windows == 1 && fabs(a.window_lo[0] - 1.5) < 1e-12 && a.window_hi[0] == 3,
	         "one passing window, 1.5 to 3 (got %d, %g to %g)", a.n_windows, a.window_lo[0],
	         a.window_hi[0]);
	/* every point fails: allowed < the bottom, no window */
	double all_bad[] = {1.2, 1.1, 1.3};
	p.use = all_bad;
	mg_allowed_find(&p, &a);
	mg_check(a.what == MG_ALLOWED_FIRST_FAILS && a.value == 1 && a.governing == 0 &&
	             a.point == 0 && !a.interpolated && a.n_windows == 0,
	         "every point fails: allowed < the bottom, 1, no passing window (got case %d, "
	         "%g, %d windows)",
	         a.what, a.value, a.n_windows);
}

static void check_two_criteria(void)
{
	/* between 110 and 120: A from 0.8 to 1.1 crosses at 110 + 10 (0.2 / 0.3) = 116.667;
	 * B from 0.9 to 1.3 at 110 + 10 (0.1 / 0.4) = 112.5: B governs; column 2 has no limit */
	double x[] = {100, 110, 120, 130};
	double use[] = {0.5, 0.6, NAN, 0.8, 0.9, NAN, 1.1, 1.3, NAN, 1.4, 1.6, NAN};
	struct mg_allowed_points p = {4, x, 3, use, all_done, NULL};
	static struct mg_allowed a;
	mg_allowed_find(&p, &a);
	mg_check(a.what == MG_ALLOWED_CROSSED && a.governing == 1 && a.point == 2 && a.interpolated,
	         "two criteria crossing between 110 and 120: the lower edge's, criterion 1, "
	         "governs (got %d at point %d)",
	         a.governing, a.point);
	mg_check_abs(a.value, 112.5, 1e-12, "allowed = 110 + 10 (1 - 0.9) / (1.3 - 0.9) = 112.5");
	mg_check(a.n_bands == 2 && a.band[0].crit == 1 && a.band[1].crit == 0 &&
	             a.band[0].to_last && a.band[1].to_last &&
	             fabs(a.band[1].lo - (110 + 10 * 0.2 / 0.3)) < 1e-12,
	         "two bands to the last point, by their edge: 1 from 112.5, 0 from 116.667 (got "
	         "%d: %d from %.6g, %d from %.6g)",
	         a.n_bands, a.band[0].crit, a.band[0].lo, a.band[1].crit, a.band[1].lo);
}

static void check_resonance(void)
{
	/* criterion 0: 0.5, 1.5, 0.5 about 20: a band 10 + 10 (0.5 / 1) = 15 to
	 * 20 + 10 (0.5 / 1) = 25, then passes; criterion 1: 0.5 at 40, 2 at 50: a band from
	 * 40 + 10 (0.5 / 1.5) = 43.333 to the last point */
	double x[] = {10, 20, 30, 40, 50};
	double use[] = {0.5, 0, 1.5, 0, 0.5, 0, 0.25, 0.5, 0.75, 2.0};
	struct mg_allowed_points p = {5, x, 2, use, all_done, NULL};
	static struct mg_allowed a;
	mg_allowed_find(&p, &a);
	mg_check(a.what == MG_ALLOWED_CROSSED && a.governing == 0 && fabs(a.value - 15) < 1e-12,
	         "a resonance band: allowed = its lower edge, 15 (got %.15g, criterion %d)",
	         a.value, a.governing);
	const struct mg_fail_band *b = a.band;
	mg_check(a.n_bands == 2 && b[0].crit == 0 && fabs(b[0].lo - 15) < 1e-12 &&
	             fabs(b[0].hi - 25) < 1e-12 && !b[0].from_first && !b[0].to_last &&
	             b[0].first == 1 && b[0].last == 1,
	         "the resonance band 15 to 25 (point 1 alone), passing above it (got %.15g to "
	         "%.15g)",
	         b[0].lo, b[0].hi);
	mg_check(a.n_bands == 2 && b[1].crit == 1 && fabs(b[1].lo - (40 + 10 / 3.0)) < 1e-12 &&
	             b[1].hi == 50 && b[1].to_last,
	         "then criterion 1 from 43.333 to the range's last point (got %.15g to %.15g)",
	         b[1].lo, b[1].hi);
	mg_check(a.n_windows == 2 && a.window_lo[0] == 10 && fabs(a.window_hi[0] - 15) < 1e-12 &&
	             fabs(a.window_lo[1] - 25) < 1e-12 &&
	             fabs(a.window_hi[1] - (40 + 10 / 3.0)) < 1e-12,
	         "passing windows 10 to 15 and 25 to 43.333 (got %d: %g-%g, %g-%g)", a.n_windows,
	         a.window_lo[0], a.window_hi[0], a.window_lo[1], a.window_hi[1]);
}

static void check_outcome(void)
{
	/* a contact at 3 and 4: fails at the point 3, not between 2 and 3 */
	double x[] = {1, 2, 3, 4, 5}, use[] = {0.5, 0.9, NAN, NAN, 0.7};
	bool done[] = {true, true, false, false, true};
	const char *what[] = {NULL, NULL, "contact", "contact", NULL};
	struct mg_allowed_points p = {5, x, 1, use, done, what};
	static struct mg_allowed a;
	mg_allowed_find(&p, &a);
	mg_check(a.what == MG_ALLOWED_CROSSED && a.governing == MG_ALLOWED_OUTCOME && a.outcome &&
	             !strcmp(a.outcome, "contact") && a.value == 3 && !a.interpolated &&
	             a.point == 2,
	         "a run that did not complete fails as its outcome, at the point: contact at 3 "
	         "(got %g, %s)",
	         a.value, a.outcome ? a.outcome : "(none)");
	mg_check(a.n_bands == 1 && a.band[0].crit == MG_ALLOWED_OUTCOME && a.band[0].lo == 3 &&
	             a.band[0].hi == 4 && !a.band[0].to_last,
	         "its band is the points 3 to 4 (got %d bands, %g to %g)", a.n_bands, a.band[0].lo,
	         a.band[0].hi);
	mg_check(a.n_windows == 1 && a.window_lo[0] == 1 && a.window_hi[0] == 2,
	         "nothing known between a cut run and its passing neighbours: one window, 1 to 2 "
	         "(got %d, %g to %g)",
	         a.n_windows, a.window_lo[0], a.window_hi[0]);
	/* a criterion failing before the contact governs: 0.5, 1.5 crosses at 1.5 */
	double use2[] = {0.5, 1.5, NAN, NAN, 0.7};
	p.use = use2;
	mg_allowed_find(&p, &a);
	mg_check(a.governing == 0 && fabs(a.value - 1.5) < 1e-12 && a.n_bands == 2 &&
	             a.band[0].crit == 0 && a.band[0].hi == 2 &&
	             a.band[1].crit == MG_ALLOWED_OUTCOME,
	         "a criterion failing before the contact governs at 1.5; its band ends at the "
	         "point 2, the next having no use (got %g, hi %g)",
	         a.value, a.band[0].hi);
}

static void check_infinite(void)
{
	/* a lower bound against a value <= 0 has an infinite use: the edge at the passing point */
	double x[] = {1, 2, 3}, use[] = {0.5, INFINITY, 0.5};
	struct mg_allowed_points p = {3, x, 1, use, all_done, NULL};
	static struct mg_allowed a;
	mg_allowed_find(&p, &a);
	mg_check(a.value == 1 && a.n_bands == 1 && a.band[0].lo == 1 && a.band[0].hi == 3,
	         "an infinite use: the edges at the passing points, 1 and 3 (got %g, %g to %g)",
	         a.value, a.band[0].lo, a.band[0].hi);
	mg_check_abs(mg_allowed_edge(0, 0.0, 4, 2.0), 2.0, 1e-15,
	             "the edge of 0 -> 2 between 0 and 4: 2");
}

int main(void)
{
	check_passes();
	check_first_fails();
	check_two_criteria();
	check_resonance();
	check_outcome();
	check_infinite();
	return mg_check_done();
}
