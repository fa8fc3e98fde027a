/*
 * Frames as a report takes them, asserted on their pixels: the display's
 * acceleration scale is the same pixels in every frame of a run, its
 * layout holds every text inside its panel from 1280x720 down to 320x180
 * with the curves off their labels, the scale bar is the picture's own
 * scale, piers stand on the ground, joints are dark, continuous girders are
 * drawn whole, the span camera keeps the car in the frame, the overview
 * holds the whole route and its bowl, and the position at the route's end
 * is the departure.
 */
#include "harness.h"
#include "hud.h"
#include "movie.h"
#include "render_util.h"
#include "world.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define err render_err

static const float sky_rgb[3] = {0.8f, 0.87f, 0.93f};

/* draw() of render_util.h, its check said only if it fails: the loops draw hundreds */
static void draw_quiet(struct mg_gfx *g, struct mg_world *w, enum mg_view view,
                       const struct mg_view_state *vs, struct image *im)
{
	mg_gfx_begin(g, sky_rgb);
	mg_world_draw(w, view, vs);
	if (!mg_gfx_read(g, im->px, err, sizeof err))
		mg_check(false, "frame reads back: %s", err);
}

static void remove_dir(const char *dir)
{
	DIR *d = opendir(dir);
	for (struct dirent *e; d && (e = readdir(d));) {
		if (e->d_name[0] == '.')
			continue;
		char p[512];
		snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
		unlink(p);
	}
	if (d)
		closedir(d);
	rmdir(dir);
}

/* Pixel (x, y from the top) of a top-down RGB buffer of width w. */
static const unsigned char *px_of(const unsigned char *rgb, int w, int x, int y)
{
	return rgb + ((size_t)y * w + x) * 3;
}

static int sum3(const unsigned char *p)
{
	return p[0] + p[1] + p[2];
}

/* ---- the display ---- */

struct last_frame {
	double x_front;
	char where[32];
};

static bool remember(const struct mg_movie_progress *p, void *user)
{
	struct last_frame *l = user;
	l->x_front = p->x_front;
	snprintf(l->where, sizeof l->where, "%s", p->where);
	return true;
}

/* The acceleration scale's label box of a whole run's frames: the same pixels in every
 * frame (the scale never changes), holding its label; and the run's last position is
 * named as the display names it. */
static void test_scale_constant(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene");
	char dir[] = "/tmp/mg_test_frames_XXXXXX";
	if (!mkdtemp(dir)) {
		mg_check(false, "temporary folder");
		return;
	}
	struct mg_movie_config cfg = mg_movie_config_default();
	cfg.out_dir = dir;
	cfg.width = 640;
	cfg.height = 360;
	struct mg_movie_result res;
	struct last_frame last = {0};
	enum mg_movie_status st =
	    mg_movie_render(&sc, &cfg, remember, &last, &res, err, sizeof err);
	mg_check(st == MG_MOVIE_OK && res.written == res.total && res.total > 80,
	         "the whole run renders: %d of %d frames (%s)", res.written, res.total,
	         st == MG_MOVIE_OK ? "ok" : err);
	/* one scale that holds the whole run: at most the 1.05 margin and the step to the
	 * next of 1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 (1.05 x 1.5) above its peak */
	mg_check(res.acc_range >= res.acc_peak && res.acc_range <= 1.6 * res.acc_peak,
	         "the chart's scale +-%g m/s^2 holds the run's peak %.3f m/s^2", res.acc_range,
	         res.acc_peak);
	double route = mg_route_length(&sc);
	mg_check(strcmp(last.where, "departure") == 0 && last.x_front > route,
	         "the last frame's front x = %.1f m, past the route's %.0f m, is named '%s' "
	         "(departure; no span %d of %d spans)",
	         last.x_front, route, last.where, sc.guideway.n_spans + 1, sc.guideway.n_spans);

	/* where the label box is at this size and scale */
	struct image im;
	struct mg_gfx *g = gfx(640, 360, &im);
	if (!g) {
		remove_dir(dir);
		return;
	}
	struct mg_hud h = {.t_end = 3,
	                   .speed = sc.run.speed,
	                   .where = "span 1",
	                   .exag = 50,
	                   .h0 = sc.vehicle.gap,
	                   .acc_range = res.acc_range};
	struct mg_hud_layout lo;
	mg_gfx_begin(g, sky_rgb);
	mg_hud_draw(g, &h, &lo);
	int x0 = (int)floorf(lo.acc_labels.x), y0 = (int)floorf(lo.acc_labels.y);
	int x1 = (int)ceilf(lo.acc_labels.x + lo.acc_labels.w),
	    y1 = (int)ceilf(lo.acc_labels.y + lo.acc_labels.h);
	unsigned char *first = NULL;
	int same = 0, read = 0, ink_row0 = -1, ink_rows_same = 0, ink0 = 0;
	for (int f = res.first; f <= res.last; f++) {
		char path[128];
		snprintf(path, sizeof path, "%s/frame_%05d.png", dir, f);
		int w, hh, type;
		unsigned char *rgb;
		if (!read_png(path, &w, &hh, &type, &rgb))
			continue;
		read++;
		int ink_row = -1, ink = 0;
		for (int y = y0; y < y1; y++)
			for (int x = x0; x < x1; x++)
				if (sum3(px_of(rgb, w, x, y)) < 3 * 160) {
					ink++;
					if (ink_row < 0)
						ink_row = y;
				}
		bool equal = true;
		if (!first) {
			first = malloc((size_t)(x1 - x0) * (y1 - y0) * 3);
			ink_row0 = ink_row;
			ink0 = ink;
		}
		for (int y = y0; y < y1; y++) {
			unsigned char *row = first + (size_t)(y - y0) * (x1 - x0) * 3;
			if (f == res.first)
				memcpy(row, px_of(rgb, w, x0, y), (size_t)(x1 - x0) * 3);
			else
				equal = equal && memcmp(row, px_of(rgb, w, x0, y),
				                        (size_t)(x1 - x0) * 3) == 0;
		}
		same += equal;
		ink_rows_same += ink_row == ink_row0;
		free(rgb);
	}
	mg_check(read == res.written && ink0 > 20,
	         "the label box [%d, %d) x [%d, %d) holds the scale's labels (%d ink pixels)", x0,
	         x1, y0, y1, ink0);
	mg_check(same == read && ink_rows_same == read,
	         "it is the same pixels in %d of %d frames: the label's top ink row is %d in %d "
	         "of them",
	         same, read, ink_row0, ink_rows_same);
	free(first);
	free(im.px);
	mg_gfx_destroy(g);
	remove_dir(dir);
}

static bool inside(struct mg_hud_box a, struct mg_hud_box b)
{
	const float e = 0.5f; /* px: text boxes are at whole pixels, panels too */
	return a.x >= b.x - e && a.y >= b.y - e && a.x + a.w <= b.x + b.w + e &&
	       a.y + a.h <= b.y + b.h + e;
}

static bool overlap(struct mg_hud_box a, struct mg_hud_box b)
{
	return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

static bool is_curve(const unsigned char *p)
{
	bool blue = p[2] > p[0] + 80 && p[2] > p[1] + 50;    /* the acceleration's */
	bool orange = p[0] > p[2] + 100 && p[0] > p[1] + 60; /* the gap's */
	return blue || orange;
}

/* Every part of the display drawn, every text inside its panel, the panels inside the
 * frame and apart, the text large enough, and no curve pixel off its plot (curves that
 * run far beyond the scale: clamped). */
static void test_layout(void)
{
	enum { N = 400 };
	static double t[N], acc[N], gap[N];
	for (int i = 0; i < N; i++) {
		t[i] = 0.01 * i;
		acc[i] = 5.0 * sin(0.3 * i);                 /* +-8 times the scale */
		gap[i] = 0.015 * (1.0 + 1.6 * sin(0.2 * i)); /* beyond 0 and 2 h0 */
	}
	const int sizes[3][2] = {{1280, 720}, {640, 360}, {320, 180}};
	const float min_fs[3] = {16, 11, 8}; /* px: 11 reads at 640x360 */
	for (int run = 0; run < 6; run++) {  /* each size without and with a gap limit */
		int s = run % 3, W = sizes[s][0], H = sizes[s][1];
		struct image im;
		struct mg_gfx *g = gfx(W, H, &im);
		if (!g)
			return;
		struct mg_hud h = {.t = 3.99,
		                   .t_end = 4.0,
		                   .speed = 111.1,
		                   .x_front = 333.3,
		                   .x_last = 444.4,
		                   .where = "departure",
		                   .exag = 50,
		                   .h0 = 0.015,
		                   .gap_limit = run < 3 ? 0.0 : 0.0075,
		                   .bearings = run < 3 ? 0u : MG_HUD_CLAMPED | MG_HUD_RESTRAINED,
		                   .status = "CONTACT: magnet 16 (car 2) touched the rail at t = "
		                             "0.1234 s",
		                   .status_short = "CONTACT: magnet 16, 0.1234 s",
		                   .hist_t = t,
		                   .hist_body_acc = acc,
		                   .hist_gap_min = gap,
		                   .n_hist = N,
		                   .acc_range = 0.6,
		                   .px_per_m = W / 60.0,
		                   .scale_at = "at the car"};
		const float grey[3] = {0.5f, 0.5f, 0.5f};
		mg_gfx_begin(g, grey);
		struct mg_hud_layout lo;
		mg_hud_draw(g, &h, &lo);
		mg_gfx_read(g, im.px, err, sizeof err);
		int drawn = 0, apart = 1, in_frame = 1, texts_in = 0, off_plots = 0;
		struct mg_hud_box frame = {0, 0, (float)W, (float)H};
		for (int i = 0; i < MG_HUD_PANELS; i++) {
			drawn += lo.panel[i].w > 0;
			in_frame &= inside(lo.panel[i], frame);
			for (int j = 0; j < i; j++)
				apart &= !overlap(lo.panel[i], lo.panel[j]);
		}
		for (int i = 0; i < lo.n_text; i++) {
			texts_in += inside(lo.text[i], lo.panel[lo.text_panel[i]]);
			off_plots +=
			    !overlap(lo.text[i], lo.acc_plot) && !overlap(lo.text[i], lo.gap_plot);
		}
		/* without a limit and supports beside pinned ones, no bearings' panel */
		int panels = MG_HUD_PANELS - (run < 3), texts = run < 3 ? 15 : 17;
		mg_check(drawn == panels && in_frame && apart,
		         "%dx%d: %d of %d panels drawn, inside the frame and apart", W, H, drawn,
		         panels);
		mg_check(lo.n_text == texts && texts_in == lo.n_text && off_plots == lo.n_text,
		         "%dx%d%s: all %d texts drawn, %d inside their panels, %d off the plots", W,
		         H, run < 3 ? "" : " (gap limit)", lo.n_text, texts_in, off_plots);
		mg_check(lo.fs >= min_fs[s], "%dx%d: text of %g px (at least %g)", W, H, lo.fs,
		         min_fs[s]);
		/* the curve pixels of the charts' panel are all on the plots */
		struct mg_hud_box c = lo.panel[MG_HUD_CHARTS];
		int on = 0, off = 0;
		for (int y = (int)c.y; y < (int)(c.y + c.h); y++)
			for (int x = (int)c.x; x < (int)(c.x + c.w); x++) {
				if (!is_curve(at(&im, x, y)))
					continue;
				struct mg_hud_box p = {(float)x + 0.5f, (float)y + 0.5f, 0, 0};
				bool in = inside(p, lo.acc_plot) || inside(p, lo.gap_plot);
				on += in;
				off += !in;
			}
		mg_check(
		    on > 2 * (int)lo.acc_plot.w && off == 0,
		    "%dx%d: curves beyond their scales stay on the plots: %d pixels on, %d off", W,
		    H, on, off);
		free(im.px);
		mg_gfx_destroy(g);
	}
}

/* ---- the side view ---- */

/* A flat route seen from the side, the train away: what joints and girders look like. */
static struct mg_world *flat_side(struct mg_scene *sc, int continuous, int cars, struct mg_gfx **g,
                                  struct image *im, struct mg_view_state *vs)
{
	*sc = mg_test_scene("scenes/default.scene");
	sc->settlement.profile = MG_SETTLE_NONE;
	sc->guideway.continuous = continuous;
	sc->train.cars = cars;
	*g = gfx(1280, 720, im);
	if (!*g)
		return NULL;
	struct mg_world *w = mg_world_create(*g, sc, 50.0, err, sizeof err);
	*vs = (struct mg_view_state){
	    .x_front = -200.0, .fix_look = true, .look_x = 6 * sc->guideway.span_length};
	for (int k = 0; k < MG_MAX_MAGNETS; k++)
		vs->gap[k] = sc->vehicle.gap;
	draw(*g, w, MG_VIEW_SIDE, vs, im);
	return w;
}

static double row_of(const struct mg_world *w, enum mg_view view, const struct mg_view_state *vs,
                     double x, double y, double z)
{
	double p[3] = {x, y, z}, q[2];
	mg_world_project(w, view, vs, p, q);
	return q[1];
}

static double col_of(const struct mg_world *w, enum mg_view view, const struct mg_view_state *vs,
                     double x)
{
	double p[3] = {x, 0, 0}, q[2];
	mg_world_project(w, view, vs, p, q);
	return q[0];
}

/* Down a support's column through the girder (deck top to bottom flange, a pixel in
 * from each): how many pixels are sky, how many dark (the joint's colour), and how many
 * differ from the girder's own column a metre away. */
static void joint_column(const struct mg_world *w, const struct mg_view_state *vs,
                         const struct image *im, double x, int *sky, int *dark, int *unlike,
                         int *rows)
{
	int c = (int)lround(col_of(w, MG_VIEW_SIDE, vs, x) - 0.5);
	int c_away = (int)lround(col_of(w, MG_VIEW_SIDE, vs, x + 1.0) - 0.5);
	int top = (int)ceil(row_of(w, MG_VIEW_SIDE, vs, x, mg_world_deck_y(w, x), 0)) + 1;
	int bot = (int)floor(row_of(w, MG_VIEW_SIDE, vs, x, mg_world_girder_bottom(w, x), 0)) - 1;
	*sky = *dark = *unlike = 0;
	*rows = bot - top + 1;
	for (int y = top; y <= bot; y++) {
		/* the joint is 0.12 m, 2.6 px here: the darkest of the three columns about it */
		int best = 3 * 255;
		for (int dx = -1; dx <= 1; dx++) {
			const unsigned char *p = at(im, c + dx, y);
			*sky += is_sky(p);
			best = sum3(p) < best ? sum3(p) : best;
		}
		/* the joint's 0.2 grey against the stator's 0.3 and the concrete's 0.8, lit */
		*dark += best < 3 * 90;
		*unlike += abs(best - sum3(at(im, c_away, y))) > 45;
	}
}

/* The side view's columns holding car body pixels fall into this many runs. */
static int body_runs(const struct image *im)
{
	int runs = 0;
	bool was = false;
	for (int x = 0; x < im->w; x++) {
		bool has = false;
		for (int y = 0; y < im->h && !has; y++)
			has = is_body(at(im, x, y));
		runs += has && !was;
		was = has;
	}
	return runs;
}

/* Joints are dark from deck to bottom flange, never sky; a continuous girder of 3 spans
 * has them at its ends only and is whole over its inner supports; a train of 3 cars on
 * it is drawn as 3 bodies. */
static void test_joints_and_girders(void)
{
	for (int cont = 1; cont <= 3; cont += 2) {
		struct mg_scene sc;
		struct mg_gfx *g;
		struct image im;
		struct mg_view_state vs;
		struct mg_world *w = flat_side(&sc, cont, cont, &g, &im, &vs);
		if (!w)
			return;
		double L = sc.guideway.span_length;
		int joints = 0, joints_dark = 0, inner = 0, inner_whole = 0, sky_total = 0;
		for (int j = 5; j <= 7; j++) { /* the supports in the frame, 6 L +- 30 m */
			int sky, dark, unlike, rows;
			joint_column(w, &vs, &im, j * L, &sky, &dark, &unlike, &rows);
			sky_total += sky;
			if (j % cont == 0) {
				joints++;
				joints_dark += sky == 0 && dark == rows;
			} else {
				inner++;
				inner_whole += sky == 0 && unlike == 0;
			}
			printf(
			    "#  continuous %d, support %d: %d rows, %d sky, %d dark, %d unlike the "
			    "girder\n",
			    cont, j, rows, sky, dark, unlike);
		}
		mg_check(joints > 0 && joints_dark == joints && sky_total == 0,
		         "continuous = %d: %d of %d joints are dark deck to flange, no sky through "
		         "them",
		         cont, joints_dark, joints);
		if (cont > 1) {
			mg_check(
			    inner > 0 && inner_whole == inner,
			    "continuous = %d: the girder is whole over %d of %d inner supports",
			    cont, inner_whole, inner);
			vs.fix_look = false; /* the train over mid-route */
			vs.cars = sc.train.cars;
			vs.x_front = 6 * L + 0.5 * mg_train_length(&sc);
			draw(g, w, MG_VIEW_SIDE, &vs, &im);
			int runs = body_runs(&im);
			mg_check(runs == sc.train.cars, "%d cars on it are drawn as %d bodies",
			         sc.train.cars, runs);
		}
		mg_world_destroy(w);
		free(im.px);
		mg_gfx_destroy(g);
	}
}

/* The scale bar's length in pixels is its metres at the picture's scale, as measured
 * from the joints one span apart. */
static void test_scale_bar(void)
{
	struct mg_scene sc;
	struct mg_gfx *g;
	struct image im;
	struct mg_view_state vs;
	struct mg_world *w = flat_side(&sc, 1, 1, &g, &im, &vs);
	if (!w)
		return;
	double L = sc.guideway.span_length, x = 6 * L;
	/* the joints' centres along the girder's middle row */
	int y = (int)lround(row_of(w, MG_VIEW_SIDE, &vs, x, 0.5 * mg_world_girder_bottom(w, x), 0));
	double centre[8];
	int n = 0;
	for (int c = 0; c < im.w && n < 8;) {
		/* the joint's lit 0.2 grey is some 130 of 765, the concrete's web 500 */
		if (sum3(at(&im, c, y)) >= 300) {
			c++;
			continue;
		}
		double sum = 0, wsum = 0; /* a dark run, weighted by its darkness */
		for (; c < im.w && sum3(at(&im, c, y)) < 420; c++) {
			double k = 480 - sum3(at(&im, c, y));
			sum += k * c;
			wsum += k;
		}
		centre[n++] = sum / wsum + 0.5;
	}
	double ppm = n >= 2 ? (centre[n - 1] - centre[0]) / ((n - 1) * L) : NAN;
	const char *where;
	struct mg_hud h = {.t_end = 3,
	                   .where = "span 6",
	                   .exag = 50,
	                   .h0 = sc.vehicle.gap,
	                   .acc_range = 0.6,
	                   .px_per_m = mg_world_scale(w, MG_VIEW_SIDE, &vs, &where)};
	mg_gfx_begin(g, sky_rgb);
	mg_world_draw(w, MG_VIEW_SIDE, &vs);
	struct mg_hud_layout lo;
	mg_hud_draw(g, &h, &lo);
	mg_gfx_read(g, im.px, err, sizeof err);
	/* the bar's run of ink along its middle row */
	int by = (int)(lo.bar.y + lo.bar.h) - 1, bx = (int)lo.bar.x, len = 0;
	while (bx + len < im.w && sum3(at(&im, bx + len, by)) < 3 * 100)
		len++;
	double want = lo.bar_m * ppm;
	mg_check(n >= 3 && lo.bar.w > 0 && where == NULL && fabs(len - want) <= 1.5 + 0.01 * want,
	         "the %g m bar is %d px, at %.2f px/m measured from %d joints %g m apart: want "
	         "%.1f +- %.1f",
	         lo.bar_m, len, ppm, n, L, want, 1.5 + 0.01 * want);
	mg_world_destroy(w);
	free(im.px);
	mg_gfx_destroy(g);
}

/* ---- the perspective views ---- */

/* Pier x's column in view: from a point a metre above its foot down, the last row of
 * its own colour; -1 if it is not in the frame.  *ground is the ground line's row there. */
static int pier_bottom(const struct mg_world *w, enum mg_view view, const struct mg_view_state *vs,
                       const struct image *im, double x, double *ground)
{
	double gy = mg_world_ground_y(w), foot[3] = {x, gy, 0.9}, mid[3] = {x, gy + 1.0, 0.9};
	double pf[2], pm[2];
	if (!mg_world_project(w, view, vs, foot, pf) || !mg_world_project(w, view, vs, mid, pm))
		return -1;
	*ground = pf[1];
	int c = (int)lround(pm[0]), y = (int)lround(pm[1]);
	if (c < 2 || c >= im->w - 2 || y < 0 || pf[1] >= im->h - 2)
		return -1;
	const unsigned char *p0 = at(im, c, y);
	for (; y + 1 < im->h; y++) {
		const unsigned char *p = at(im, c, y + 1);
		if (abs(p[0] - p0[0]) + abs(p[1] - p0[1]) + abs(p[2] - p0[2]) > 40)
			break;
	}
	return y;
}

/* Every pier in sight ends on the ground line: its bottom row is the projected row of its
 * foot, in each view. */
static void test_piers_grounded(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene");
	struct image im;
	struct mg_gfx *g = gfx(640, 360, &im);
	if (!g)
		return;
	struct mg_world *w = mg_world_create(g, &sc, 50.0, err, sizeof err);
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&sc, &st);
	double L = sc.guideway.span_length;
	run_to(sim, 6.5 * L);
	struct mg_view_state vs;
	state_of(w, sim, &vs);
	const enum mg_view views[] = {MG_VIEW_SIDE, MG_VIEW_FOLLOW, MG_VIEW_SPAN, MG_VIEW_OVERVIEW};
	for (int v = 0; v < 4; v++) {
		draw(g, w, views[v], &vs, &im);
		int seen = 0, on = 0;
		double worst = 0;
		for (int j = 0; j <= sc.guideway.n_spans; j++) {
			double ground;
			int row = pier_bottom(w, views[v], &vs, &im, j * L, &ground);
			if (row < 0)
				continue;
			seen++;
			/* the foot's row, to the pixel its edge is in (and multisampling's half) */
			double off = row + 0.5 - ground;
			on += fabs(off) <= 1.5;
			worst = fmax(worst, fabs(off));
		}
		mg_check(seen >= 2 && on == seen,
		         "%s view: %d of %d piers in sight end on the ground line (worst %.1f px)",
		         mg_view_name(views[v]), on, seen, worst);
	}
	mg_sim_destroy(sim);
	mg_world_destroy(w);
	free(im.px);
	mg_gfx_destroy(g);
}

/* Car 0's body inside the frame: all the corners of its box, and pixels of it. */
static bool car_in_frame(const struct mg_world *w, enum mg_view view,
                         const struct mg_view_state *vs, const struct image *im)
{
	double lo[3], hi[3];
	mg_world_car_box(w, vs, 0, lo, hi);
	for (int k = 0; k < 8; k++) {
		double p[3] = {k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]};
		double q[2];
		if (!mg_world_project(w, view, vs, p, q) || q[0] < 0 || q[0] > im->w || q[1] < 0 ||
		    q[1] > im->h) {
			return false;
		}
	}
	int body = 0;
	for (int y = 0; y < im->h; y++)
		for (int x = 0; x < im->w; x++)
			body += is_body(at(im, x, y));
	return body > 150; /* a car of 25 m in 80 m of a 320 px frame: some 100 x 10 px */
}

/* The span camera, following or on span 4, has the car inside the frame in every frame
 * of its crossing (30 fps of the default run). */
static void test_span_camera(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene");
	struct image im;
	struct mg_gfx *g = gfx(320, 180, &im);
	if (!g)
		return;
	struct mg_world *w = mg_world_create(g, &sc, 50.0, err, sizeof err);
	double L = sc.guideway.span_length, len = sc.vehicle.length;
	for (int fixed = 0; fixed <= 4; fixed += 4) {
		enum mg_status st;
		struct mg_sim *sim = mg_sim_create(&sc, &st);
		int frames = 0, in = 0, spans_seen = 0, last_span = -100;
		for (int f = 0;; f++) {
			while (mg_sim_frame(sim)->t < f / 30.0 - 1e-9 && mg_sim_step(sim) == MG_OK)
				;
			if (mg_sim_frame(sim)->t < f / 30.0 - 1e-9)
				break;
			struct mg_view_state vs;
			state_of(w, sim, &vs);
			vs.span = fixed;
			/* on span K: any part of the car over it */
			if (fixed &&
			    !(vs.x_front > (fixed - 1) * L && vs.x_front - len < fixed * L))
				continue;
			draw_quiet(g, w, MG_VIEW_SPAN, &vs, &im);
			frames++;
			in += car_in_frame(w, MG_VIEW_SPAN, &vs, &im);
			int j = mg_world_span_framed(w, &vs);
			spans_seen += j != last_span;
			last_span = j;
		}
		if (fixed)
			mg_check(frames > 5 && in == frames && spans_seen == 1,
			         "span %d: the car is in the frame in %d of the %d frames of its "
			         "crossing",
			         fixed, in, frames);
		else
			mg_check(
			    frames > 80 && in == frames && spans_seen >= sc.guideway.n_spans,
			    "following: the car is in the frame in %d of %d frames, over %d spans "
			    "in turn",
			    in, frames, spans_seen);
		mg_sim_destroy(sim);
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

/* The overview holds the whole route and shows its settlement bowl: the deck at mid-route
 * is drawn lower than at the ends by what the static line says. */
static void test_overview(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene"); /* a 0.1 m bowl */
	struct image im;
	struct mg_gfx *g = gfx(1280, 720, &im);
	if (!g)
		return;
	struct mg_world *w = mg_world_create(g, &sc, 50.0, err, sizeof err);
	struct mg_view_state vs = {.x_front = -200.0};
	for (int k = 0; k < MG_MAX_MAGNETS; k++)
		vs.gap[k] = sc.vehicle.gap;
	draw(g, w, MG_VIEW_OVERVIEW, &vs, &im);
	double route = mg_route_length(&sc);
	double c0 = col_of(w, MG_VIEW_OVERVIEW, &vs, 0.0),
	       cN = col_of(w, MG_VIEW_OVERVIEW, &vs, route);
	mg_check(c0 > 0 && cN < im.w,
	         "the route from x = 0 to %.0f m is in the frame: columns %.0f "
	         "to %.0f of %d",
	         route, c0, cN, im.w);
	/* half a span in from each end and from mid-route, clear of piers and joints (seen
	 * from above, a joint's dark top shows where a girder's pale deck does not) */
	double xs[3] = {0.5 * sc.guideway.span_length, 0.5 * route - 0.5 * sc.guideway.span_length,
	                route - 0.5 * sc.guideway.span_length};
	int rows[3];
	double want[3];
	for (int i = 0; i < 3; i++) {
		want[i] = row_of(w, MG_VIEW_OVERVIEW, &vs, xs[i], mg_world_deck_y(w, xs[i]), 0.0);
		/* from 8 px above, over the ground behind the deck (the ground's far edge, where
		 * sky and ground blend, is above the deck by the car's height: 16 px here) */
		rows[i] = first_solid(&im, (int)lround(col_of(w, MG_VIEW_OVERVIEW, &vs, xs[i])),
		                      (int)want[i] - 8);
	}
	double dip = rows[1] - 0.5 * (rows[0] + rows[2]),
	       dip_want = want[1] - 0.5 * (want[0] + want[2]);
	mg_check(dip_want > 10 && fabs(dip - dip_want) <= 2.0,
	         "the deck by mid-route is drawn %.1f px below its ends (the bowl's x50 %.0f mm: "
	         "want %.1f +- 2)",
	         dip, 1e3 * sc.settlement.max, dip_want);
	mg_world_destroy(w);
	free(im.px);
	mg_gfx_destroy(g);
}

/* run.approach: the train starts 300 m before the route, and every view has it in the frame
 * over track (the side view's deck under the car's middle is drawn, not sky). */
static void test_approach(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene");
	sc.run.approach = 300.0;
	struct image im;
	struct mg_gfx *g = gfx(320, 180, &im);
	if (!g)
		return;
	struct mg_world *w = mg_world_create(g, &sc, 50.0, err, sizeof err);
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&sc, &st);
	struct mg_view_state vs;
	state_of(w, sim, &vs);
	const enum mg_view views[] = {MG_VIEW_SIDE, MG_VIEW_FOLLOW, MG_VIEW_SPAN};
	int in = 0;
	for (size_t i = 0; i < sizeof views / sizeof views[0]; i++) {
		draw_quiet(g, w, views[i], &vs, &im);
		in += car_in_frame(w, views[i], &vs, &im);
	}
	draw_quiet(g, w, MG_VIEW_SIDE, &vs, &im);
	double mid = vs.x_front - 0.5 * sc.vehicle.length;
	int c = (int)lround(col_of(w, MG_VIEW_SIDE, &vs, mid));
	int r = (int)lround(row_of(w, MG_VIEW_SIDE, &vs, mid, mg_world_deck_y(w, mid), 0.0)) + 1;
	bool deck = c >= 0 && c < im.w && r >= 0 && r < im.h && !is_sky(at(&im, c, r));
	mg_check(vs.x_front == -300.0 && in == 3 && deck,
	         "approach 300 m: the train at x_front = %.0f m is in the side, follow and span "
	         "frames (%d of 3), over a girder in the side view",
	         vs.x_front, in);
	mg_sim_destroy(sim);
	mg_world_destroy(w);
	free(im.px);
	mg_gfx_destroy(g);
}

int main(void)
{
	test_scale_constant();
	test_layout();
	test_joints_and_girders();
	test_scale_bar();
	test_piers_grounded();
	test_span_camera();
	test_overview();
	test_approach();
	return mg_check_done();
}
