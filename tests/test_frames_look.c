/*
 * What a frame shows, asserted on its pixels (issue 25's Frames): the side and
 * overview views are orthographic, so a pier's edges are upright pixel columns;
 * the overview's magnification is chosen for the run's bowl, which it then draws
 * deep enough to read; the magnets are coloured by the gap criterion's use, the
 * display's colour bar giving the scale; each support is drawn as it holds the
 * girder's end (pinned, restrained, clamped).
 */
#include "harness.h"
#include "hud.h"
#include "render_util.h"
#include "world.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define err render_err

static double project_x(const struct mg_world *w, enum mg_view view, const struct mg_view_state *vs,
                        double x, double y, double z, double *row)
{
	double p[3] = {x, y, z}, q[2];
	mg_world_project(w, view, vs, p, q);
	*row = q[1];
	return q[0];
}

static double dist3(const unsigned char *a, const unsigned char *b)
{
	return sqrt(pow(a[0] - b[0], 2) + pow(a[1] - b[1], 2) + pow(a[2] - b[2], 2));
}

/*
 * The left edge (px from the frame's left, fractional) of the object whose middle is at
 * column c of row y, against what is k px to the left of where it ends: the last column
 * unlike the middle, read as its share of the object's colour (multisampling's coverage).
 * NAN if there is no edge within reach px.
 */
static double left_edge(const struct image *im, int c, int y, int reach)
{
	const unsigned char *inside = at(im, c, y);
	int e = c;
	while (e > c - reach && dist3(at(im, e - 1, y), inside) < 12.0)
		e--;
	if (e <= c - reach)
		return NAN;
	const unsigned char *outside = at(im, e - 3, y), *mixed = at(im, e - 1, y);
	double whole = dist3(inside, outside);
	if (whole < 30.0)
		return NAN; /* no contrast to read an edge by */
	double share = fmin(fmax(dist3(mixed, outside) / whole, 0.0), 1.0);
	return e - share;
}

/* The piers' left edges in view at a row near the top of their column and one near its
 * foot: upright edges are the same column at both. */
static void piers_upright(struct mg_gfx *g, struct image *im, struct mg_world *w,
                          const struct mg_scene *sc, enum mg_view view,
                          const struct mg_view_state *vs)
{
	draw(g, w, view, vs, im);
	double L = sc->guideway.span_length, gy = mg_world_ground_y(w), worst = 0.0, tall = 0.0;
	int seen = 0, upright = 0;
	for (int j = 0; j <= sc->guideway.n_spans; j++) {
		double x = j * L, cap_bottom = mg_world_girder_bottom(w, x) - 0.15 - 0.80;
		double r_top, r_bot;
		double c_top = project_x(w, view, vs, x, cap_bottom - 0.6, 0.9, &r_top);
		double c_bot = project_x(w, view, vs, x, gy + 0.6, 0.9, &r_bot);
		if (c_top < 8 || c_top > im->w - 8 || c_bot < 8 || c_bot > im->w - 8 ||
		    r_bot - r_top < 8 || r_top < 0 || r_bot >= im->h)
			continue;
		double e_top = left_edge(im, (int)c_top, (int)lround(r_top), 40);
		double e_bot = left_edge(im, (int)c_bot, (int)lround(r_bot), 40);
		if (!isfinite(e_top) || !isfinite(e_bot))
			continue;
		seen++;
		tall = r_bot - r_top;
		upright += fabs(e_top - e_bot) <= 0.35;
		worst = fmax(worst, fabs(e_top - e_bot));
		if (j == 0 || j == sc->guideway.n_spans)
			printf("#  %s view, pier %d: left edge at column %.2f (row %.0f) and %.2f "
			       "(row "
			       "%.0f)\n",
			       mg_view_name(view), j, e_top, r_top, e_bot, r_bot);
	}
	mg_check(seen >= 2 && upright == seen,
	         "%s view: %d of %d piers in sight have upright edges, the same column at rows "
	         "%.0f px apart (worst lean %.2f px, want <= 0.35)",
	         mg_view_name(view), upright, seen, tall, worst);
}

/* The side view and the overview are orthographic: a pier's edge is one pixel column from
 * its cap to its foot, at the route's ends as at its middle (in perspective, the outer piers
 * lean outward by some 3 px over their 25 px in the overview at 1280x720). */
static void test_piers_upright(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene");
	struct image im;
	struct mg_gfx *g = gfx(1280, 720, &im);
	if (!g)
		return;
	struct mg_world *w = mg_world_create(g, &sc, 250.0, err, sizeof err);
	struct mg_view_state vs = {.x_front = -200.0};
	for (int k = 0; k < MG_MAX_MAGNETS; k++)
		vs.gap[k] = sc.vehicle.gap;
	piers_upright(g, &im, w, &sc, MG_VIEW_OVERVIEW, &vs);
	/* the side view at the route's start and end, where the piers are off its middle */
	vs.fix_look = true;
	for (int end = 0; end < 2; end++) {
		vs.look_x = end ? mg_route_length(&sc) : 0.0;
		piers_upright(g, &im, w, &sc, MG_VIEW_SIDE, &vs);
	}
	mg_world_destroy(w);
	free(im.px);
	mg_gfx_destroy(g);
}

/* The first row from y down in column x that is neither sky nor ground. */
static int first_solid(const struct image *im, int x, int y)
{
	while (y < im->h - 1 && (is_sky(at(im, x, y)) || is_ground(at(im, x, y))))
		y++;
	return y;
}

/* The overview's magnification for the default run's 100 mm bowl at 1280x720 draws it
 * 10 to 15 % of the frame's height deep (MG_WORLD_OVERVIEW_SHARE rounded down to a short
 * number): measured on the pixels, the deck half a span from the middle against half a
 * span from the ends.  At the old fixed x50 it was 15 px, 2 % of the height. */
static void test_overview_magnification(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene");
	int W = 1280, H = 720;
	double s_max = sc.settlement.max, exag = mg_world_overview_exag(&sc, s_max, W, H);
	/* the rounding: 1, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 x 10^n */
	double mant = exag / pow(10.0, floor(log10(exag)));
	bool short_number = false;
	const double steps[] = {1, 1.5, 2, 2.5, 3, 4, 5, 6, 8};
	for (int i = 0; i < 9; i++)
		short_number |= fabs(mant - steps[i]) < 1e-9;
	mg_check(short_number && mg_world_overview_exag(&sc, 0.0, W, H) == 50.0,
	         "the overview's magnification for a %.0f mm bowl is x%g (a short number); "
	         "for a run that does not move x%g",
	         1e3 * s_max, exag, mg_world_overview_exag(&sc, 0.0, W, H));
	struct image im;
	struct mg_gfx *g = gfx(W, H, &im);
	if (!g)
		return;
	struct mg_world *w = mg_world_create(g, &sc, exag, err, sizeof err);
	struct mg_view_state vs = {.x_front = -200.0};
	for (int k = 0; k < MG_MAX_MAGNETS; k++)
		vs.gap[k] = sc.vehicle.gap;
	draw(g, w, MG_VIEW_OVERVIEW, &vs, &im);
	double L = sc.guideway.span_length, route = mg_route_length(&sc);
	double xs[3] = {0.5 * L, 0.5 * route - 0.5 * L, route - 0.5 * L};
	int rows[3];
	for (int i = 0; i < 3; i++) {
		double r, c = project_x(w, MG_VIEW_OVERVIEW, &vs, xs[i], mg_world_deck_y(w, xs[i]),
		                        0.0, &r);
		rows[i] = first_solid(&im, (int)lround(c), (int)r - 8);
	}
	double dip = rows[1] - 0.5 * (rows[0] + rows[2]);
	/* the bowl's static line at 0.5 route - 0.5 L against the ends' (world_line.c's, the
	 * supports' line): the share of s_max that the measured deck points differ by */
	double share = (mg_world_deck_y(w, xs[0]) - mg_world_deck_y(w, xs[1])) / (exag * s_max);
	printf("#  x%g: the deck dips %.0f px (%.1f %% of %d px), %.2f of the bowl's depth\n", exag,
	       dip, 100.0 * dip / H, H, share);
	mg_check(dip >= 0.10 * H * share && dip <= 0.15 * H,
	         "the overview at x%g draws the %.0f mm bowl %.0f px deep there: want %.0f to "
	         "%.0f px (10 to 15 %% of the height, %.2f of the bowl between those points)",
	         exag, 1e3 * s_max, dip, 0.10 * H * share, 0.15 * H, share);
	mg_world_destroy(w);
	free(im.px);
	mg_gfx_destroy(g);
}

/* The default run at t (s), drawn from the side into im. */
static struct mg_world *default_at(struct mg_scene *sc, double t, struct mg_gfx *g,
                                   struct image *im, struct mg_view_state *vs)
{
	struct mg_world *w = mg_world_create(g, sc, 50.0, err, sizeof err);
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(sc, &st);
	while (mg_sim_frame(sim)->t < t - 1e-9 && mg_sim_step(sim) == MG_OK)
		;
	state_of(w, sim, vs);
	mg_sim_destroy(sim);
	draw(g, w, MG_VIEW_SIDE, vs, im);
	return w;
}

/* Magnet k's pixel (its face towards the side camera), into c. */
static void magnet_pixel(const struct mg_world *w, const struct mg_view_state *vs,
                         const struct image *im, int k, unsigned char c[3])
{
	double p[3], q[2];
	mg_world_magnet_point(w, vs, k, p);
	mg_world_project(w, MG_VIEW_SIDE, vs, p, q);
	memcpy(c, at(im, (int)q[0], (int)q[1]), 3);
}

/*
 * At the default run's smallest gap (magnet 1, 9.308 mm at t = 2.609 s: maglev run), the
 * gap criterion's use is 7.5 / 9.308 = 80.6 %: magnet 1 is orange (red well over green, no
 * blue), where by h / h0 = 0.62 it was a yellow hardly apart from green; a magnet at or
 * above h0 (use <= 50 %) is green or blue; and the magnets' warmth goes with their use.
 * The display's bar has that colour at 80.6 % of its length, and four texts (its title,
 * 0, h0's 50 % and 100 %).  Without a limit (criteria.gap_min = none) the magnets are
 * coloured by h / h0 as before: magnet 1 yellow.
 */
static void test_magnet_colours(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene");
	struct image im;
	struct mg_gfx *g = gfx(1280, 720, &im);
	if (!g)
		return;
	struct mg_view_state vs;
	struct mg_world *w = default_at(&sc, 2.609, g, &im, &vs);
	double lim = sc.criteria.gap_min * sc.vehicle.gap, use0 = lim / vs.gap[0];
	int K = sc.vehicle.n_magnets, order_ok = 0, pairs = 0, cool = 0, cool_ok = 0;
	unsigned char c[MG_MAX_MAGNETS][3];
	for (int k = 0; k < K; k++) {
		magnet_pixel(w, &vs, &im, k, c[k]);
		double use = lim / vs.gap[k];
		printf("#  magnet %d: gap %.3f mm, use %.1f %%, pixel (%d, %d, %d)\n", k + 1,
		       1e3 * vs.gap[k], 100 * use, c[k][0], c[k][1], c[k][2]);
		if (use <= 0.5) {
			cool++;
			cool_ok += c[k][1] > c[k][0] + 40 || c[k][2] > c[k][0] + 40;
		}
	}
	/* warmth r - b rises with the use (blue, green, yellow, orange, red), for magnets whose
	 * uses differ by 5 % or more */
	for (int a = 0; a < K; a++)
		for (int b = 0; b < K; b++) {
			double ua = lim / vs.gap[a], ub = lim / vs.gap[b];
			if (ua < ub + 0.05)
				continue;
			pairs++;
			order_ok += c[a][0] - c[a][2] > c[b][0] - c[b][2];
		}
	mg_check(fabs(1e3 * vs.gap[0] - 9.308) < 0.01 && use0 > 0.80,
	         "t = 2.609 s: magnet 1's gap is %.3f mm, the criterion's use %.1f %%",
	         1e3 * vs.gap[0], 100 * use0);
	mg_check(c[0][0] > 150 && c[0][0] > c[0][1] + 60 && c[0][1] > c[0][2] + 40,
	         "magnet 1 at %.1f %% of the gap limit is orange: (%d, %d, %d)", 100 * use0,
	         c[0][0], c[0][1], c[0][2]);
	mg_check(cool > 0 && cool_ok == cool,
	         "%d of %d magnets at or above h0 (use <= 50 %%) are green or blue", cool_ok, cool);
	mg_check(pairs > 0 && order_ok == pairs,
	         "warmth (red less blue) goes with the use: %d of %d pairs of magnets in order",
	         order_ok, pairs);

	/* the display's bar: at 80.6 % of its length the colour of 80.6 %, unlit */
	struct mg_hud h = {.t = 2.609,
	                   .t_end = 3,
	                   .where = "span 12",
	                   .exag = 50,
	                   .h0 = sc.vehicle.gap,
	                   .gap_limit = lim,
	                   .acc_range = 0.6};
	mg_gfx_begin(g, (const float[3]){0.8f, 0.87f, 0.93f});
	mg_world_draw(w, MG_VIEW_SIDE, &vs);
	struct mg_hud_layout lo;
	mg_hud_draw(g, &h, &lo);
	mg_gfx_read(g, im.px, err, sizeof err);
	struct mg_hud_box bar = lo.gap_bar;
	double along = (use0 - lo.gap_bar_lo) / (lo.gap_bar_hi - lo.gap_bar_lo);
	const unsigned char *bp =
	    at(&im, (int)(bar.x + along * bar.w), (int)(bar.y + 0.5f * bar.h));
	struct mg_rgba want = mg_gap_use_color(use0);
	double off = fmax(fabs(bp[0] - 255 * want.r),
	                  fmax(fabs(bp[1] - 255 * want.g), fabs(bp[2] - 255 * want.b)));
	int texts = 0;
	for (int i = 0; i < lo.n_text; i++)
		texts += lo.text_panel[i] == MG_HUD_GAP_BAR;
	mg_check(bar.w > 0 && lo.gap_bar_lo == 0.0 && lo.gap_bar_hi == 1.0 && off <= 8 &&
	             texts == 4,
	         "the display's bar spans use %g to %g; at %.1f %% it is (%d, %d, %d), the "
	         "magnets' colour there %.0f off; %d texts on it (want 4)",
	         lo.gap_bar_lo, lo.gap_bar_hi, 100 * use0, bp[0], bp[1], bp[2], off, texts);
	mg_world_destroy(w);

	/* no limit: by h / h0, magnet 1 at 0.62 h0 a yellow (red and green alike) */
	sc.criteria.gap_min = NAN;
	w = default_at(&sc, 2.609, g, &im, &vs);
	unsigned char y[3];
	magnet_pixel(w, &vs, &im, 0, y);
	mg_check(abs(y[0] - y[1]) < 40 && y[1] > y[2] + 60,
	         "criteria.gap_min none: magnet 1 at %.2f h0 is coloured by h / h0, yellow: (%d, "
	         "%d, %d)",
	         vs.gap[0] / sc.vehicle.gap, y[0], y[1], y[2]);
	mg_world_destroy(w);
	free(im.px);
	mg_gfx_destroy(g);
}

/* What the pixels down a column of the girder's web are: the support's collar colours. */
struct web_column {
	int rows, purple, orange, concrete; /* of the upper (0) or lower (1) half */
};

static void web_pixels(const struct image *im, int c, int r0, int r1, struct web_column *wc)
{
	memset(wc, 0, sizeof *wc);
	for (int y = r0; y <= r1; y++) {
		const unsigned char *p = at(im, c, y);
		int mx = p[0] > p[1] ? p[0] : p[1], mn = p[0] < p[1] ? p[0] : p[1];
		mx = mx > p[2] ? mx : p[2];
		mn = mn < p[2] ? mn : p[2];
		wc->rows++;
		wc->purple += p[0] > p[1] + 25 && p[2] > p[1] + 25;
		wc->orange += p[0] > p[2] + 80 && p[1] > p[2] + 30;
		wc->concrete += mx - mn < 25 && p[0] + p[1] + p[2] > 420;
	}
}

/*
 * Supports 5, 6 and 7 of a flat route in the side view, clamped, restrained (1e9 N m/rad)
 * and pinned: half a metre either side of each support, down the girder's web below its
 * lips, the clamped one is purple over the whole web, the restrained one orange over its
 * lower half and concrete above, the pinned one concrete all down.  On simple spans each
 * support is a joint (a collar on each girder end), on girders of three spans support 6 is
 * a joint and 5 and 7 inner supports (one collar over the girder that runs through).
 */
static void test_bearings(void)
{
	for (int cont = 1; cont <= 3; cont += 2) {
		struct mg_scene sc = mg_test_scene("scenes/default.scene");
		sc.settlement.profile = MG_SETTLE_NONE;
		sc.guideway.continuous = cont;
		sc.guideway.support_rotation.n = sc.guideway.n_spans + 1;
		for (int j = 0; j <= sc.guideway.n_spans; j++)
			sc.guideway.support_rotation.v[j] = 0.0;
		sc.guideway.support_rotation.v[5] = INFINITY;
		sc.guideway.support_rotation.v[6] = 1e9;
		struct image im;
		struct mg_gfx *g = gfx(1280, 720, &im);
		if (!g)
			return;
		struct mg_world *w = mg_world_create(g, &sc, 50.0, err, sizeof err);
		double L = sc.guideway.span_length;
		struct mg_view_state vs = {.x_front = -200.0, .fix_look = true, .look_x = 6 * L};
		for (int k = 0; k < MG_MAX_MAGNETS; k++)
			vs.gap[k] = sc.vehicle.gap;
		draw(g, w, MG_VIEW_SIDE, &vs, &im);
		const char *kind[3] = {"clamped", "restrained", "pinned"};
		for (int j = 5; j <= 7; j++) {
			double x = j * L, deck = mg_world_deck_y(w, x), r;
			/* the web below the lips (0.55 m) to the bottom flange, a pixel in each end
			 */
			project_x(w, MG_VIEW_SIDE, &vs, x, deck - 0.55, 0.0, &r);
			int top = (int)ceil(r) + 1;
			project_x(w, MG_VIEW_SIDE, &vs, x, mg_world_girder_bottom(w, x), 0.0, &r);
			int bot = (int)floor(r) - 1, mid = (top + bot) / 2;
			int ok_sides = 0;
			for (int side = -1; side <= 1; side += 2) {
				int c = (int)project_x(w, MG_VIEW_SIDE, &vs, x + 0.5 * side, deck,
				                       0.0, &r);
				struct web_column up, low;
				web_pixels(&im, c, top, mid - 2, &up);
				web_pixels(&im, c, mid + 2, bot, &low);
				bool ok = false;
				if (j == 5)
					ok = up.purple == up.rows && low.purple == low.rows;
				else if (j == 6)
					ok = low.orange == low.rows && up.concrete == up.rows;
				else
					ok = up.concrete == up.rows && low.concrete == low.rows;
				ok_sides += ok;
				printf("#  continuous %d, support %d (%s), %s: upper %d rows (%d "
				       "purple, "
				       "%d orange, %d concrete), lower %d rows (%d, %d, %d)\n",
				       cont, j, kind[j - 5], side < 0 ? "left" : "right", up.rows,
				       up.purple, up.orange, up.concrete, low.rows, low.purple,
				       low.orange, low.concrete);
			}
			mg_check(
			    ok_sides == 2 && bot - top > 20,
			    "continuous %d: support %d (%s%s) is drawn %s on both sides (%d of 2)",
			    cont, j, kind[j - 5], j % cont == 0 ? ", a joint" : ", inner",
			    j == 5   ? "purple down the web"
			    : j == 6 ? "orange on the lower web"
			             : "as the bare web",
			    ok_sides);
		}
		if (cont == 3) { /* the display names the collars: a swatch of each, its word */
			struct mg_hud hd = {.t_end = 3,
			                    .where = "span 6",
			                    .exag = 50,
			                    .h0 = sc.vehicle.gap,
			                    .acc_range = 0.6,
			                    .px_per_m = 20,
			                    .bearings = MG_HUD_CLAMPED | MG_HUD_RESTRAINED};
			struct mg_hud_layout lo;
			mg_gfx_begin(g, (const float[3]){0.8f, 0.87f, 0.93f});
			mg_world_draw(w, MG_VIEW_SIDE, &vs);
			mg_hud_draw(g, &hd, &lo);
			mg_gfx_read(g, im.px, err, sizeof err);
			struct mg_hud_box b = lo.panel[MG_HUD_BEARINGS];
			int texts = 0;
			for (int i = 0; i < lo.n_text; i++)
				texts += lo.text_panel[i] == MG_HUD_BEARINGS;
			/* the swatches: down the panel's left, a pad in (clamped first) */
			struct web_column sw;
			web_pixels(&im, (int)(b.x + 0.6f * lo.fs), (int)b.y, (int)(b.y + b.h), &sw);
			mg_check(
			    b.w > 0 && texts == 2 && sw.purple >= 5 && sw.orange >= 5,
			    "the display names both collars: a panel of %d texts, %d purple and %d "
			    "orange swatch rows",
			    texts, sw.purple, sw.orange);
		}
		mg_world_destroy(w);
		free(im.px);
		mg_gfx_destroy(g);
	}
}

int main(void)
{
	test_piers_upright();
	test_overview_magnification();
	test_magnet_colours();
	test_bearings();
	return mg_check_done();
}
