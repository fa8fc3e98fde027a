/*
 * The renderer, asserted on pixels of tiny frames: GL really came up, the
 * vehicle moves the right way, a loaded girder sags at mid-span, a settled
 * pier is drawn lower, a magnet near contact is coloured apart from one at
 * h0, PNGs read back through libpng whole and byte-identical.
 */
#include "gfx.h"
#include "harness.h"
#include "movie.h"
#include "png_ring.h"
#include "render_util.h"
#include "scene_io.h"
#include "world.h"

#include <dirent.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define err render_err

static void test_startup(void)
{
	struct image im;
	struct mg_gfx *g = gfx(160, 90, &im);
	if (!g)
		return;
	const char *v = mg_gfx_version(g);
	int major = 0, minor = 0;
	mg_check(sscanf(v, "%d.%d", &major, &minor) == 2 && major * 10 + minor >= 33,
	         "GL_VERSION is 3.3 or newer: %s (%s)", v, mg_gfx_renderer(g));
	/* a cleared frame must come back as that colour: a dead context reads zeros */
	const float red[3] = {1, 0, 0};
	mg_gfx_begin(g, red);
	mg_gfx_read(g, im.px, err, sizeof err);
	const unsigned char *p = at(&im, 80, 45);
	mg_check(p[0] == 255 && p[1] == 0 && p[2] == 0, "a red clear reads back red (%d,%d,%d)",
	         p[0], p[1], p[2]);
	free(im.px);
	mg_gfx_destroy(g);
	struct mg_gfx_config bad = {mg_backend_default(), 0, 0, 4, NULL};
	mg_check(mg_gfx_create(&bad, err, sizeof err) == NULL && strstr(err, "0x0"),
	         "0x0 is refused: %s", err);
	struct mg_gfx_config huge = {mg_backend_default(), 100000, 100000, 4, NULL};
	mg_check(mg_gfx_create(&huge, err, sizeof err) == NULL && strstr(err, "100000x100000"),
	         "100000x100000 is refused: %s", err);
	struct mg_gfx_config nofont = {mg_backend_default(), 64, 64, 4, "/nonexistent/font.ttf"};
	mg_check(mg_gfx_create(&nofont, err, sizeof err) == NULL &&
	             strstr(err, "fonts-dejavu-core"),
	         "a missing font says which package: %s", err);
}

/* Vehicle pixels (the white car body) move forward (right) in the fixed span view. */
static void test_vehicle_moves(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene");
	struct image im;
	struct mg_gfx *g = gfx(160, 90, &im);
	if (!g)
		return;
	struct mg_world *w = mg_world_create(g, &sc, 50.0, err, sizeof err);
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&sc, &st);
	double cx[2];
	int j = (sc.guideway.n_spans + 1) / 2;
	for (int i = 0; i < 2; i++) {
		run_to(sim, (j - 0.6 + 0.5 * i) * sc.guideway.span_length + sc.vehicle.length / 2);
		struct mg_view_state vs;
		state_of(w, sim, &vs);
		draw(g, w, MG_VIEW_SPAN, &vs, &im);
		double sum = 0;
		int n = 0;
		for (int y = 0; y < im.h; y++)
			for (int x = 0; x < im.w; x++)
				if (is_body(at(&im, x, y)))
					sum += x, n++;
		cx[i] = n ? sum / n : NAN;
		mg_check(n > 20, "frame %d shows the car body (%d pixels)", i, n);
	}
	mg_check(cx[1] > cx[0] + 5, "the car body moves right: centroid x %.1f -> %.1f px", cx[0],
	         cx[1]);
	mg_sim_destroy(sim);
	mg_world_destroy(w);
	free(im.px);
	mg_gfx_destroy(g);
}

/* Scanning up from the ground, the first row that is neither ground nor sky. */
static int lowest_solid(const struct image *im, int x)
{
	int y = im->h - 1;
	while (y > 0 && is_ground(at(im, x, y)))
		y--;
	while (y > 0 && is_sky(at(im, x, y)))
		y--;
	return y;
}

/* The first row from the top in column x that is not sky. */
static int first_below_sky(const struct image *im, int x)
{
	int y = 0;
	while (y < im->h - 1 && is_sky(at(im, x, y)))
		y++;
	return y;
}

/* With magnification the girder under the vehicle sags: its mid-span bottom is lower. */
static void test_girder_sags(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene");
	sc.settlement.profile = MG_SETTLE_NONE;
	sc.irregularity.enabled = false;
	double exag = 400.0;
	struct image im;
	struct mg_gfx *g = gfx(160, 90, &im);
	if (!g)
		return;
	struct mg_world *w = mg_world_create(g, &sc, exag, err, sizeof err);
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&sc, &st);
	double L = sc.guideway.span_length;
	int j = 3; /* the car's middle over the middle of span 3 */
	run_to(sim, (j - 0.5) * L + sc.vehicle.length / 2);
	struct mg_view_state vs;
	state_of(w, sim, &vs);
	double u_mid;
	mg_sim_midspan(sim, j, &u_mid, NULL, NULL);
	/* the modes are the run's; the car is drawn away so it hides nothing */
	vs.x_front = -200.0;
	vs.fix_look = true;
	vs.look_x = (j - 0.5) * L;
	draw(g, w, MG_VIEW_SIDE, &vs, &im);
	double p[3] = {(j - 0.5) * L, 0, 0}, px_mid[2], px_sup[2];
	mg_world_project(w, MG_VIEW_SIDE, &vs, p, px_mid);
	p[0] = (j - 1) * L + 0.12 * L; /* just clear of the pier cap */
	mg_world_project(w, MG_VIEW_SIDE, &vs, p, px_sup);
	double p1[3] = {0, 0, 0}, p2[3] = {0, 1, 0}, a1[2], a2[2];
	mg_world_project(w, MG_VIEW_SIDE, &vs, p1, a1);
	mg_world_project(w, MG_VIEW_SIDE, &vs, p2, a2);
	double px_per_m = a1[1] - a2[1];
	int y_mid = lowest_solid(&im, (int)px_mid[0]), y_sup = lowest_solid(&im, (int)px_sup[0]);
	double shape = sin(MG_PI * 0.12); /* the first mode's shape there */
	double want = exag * u_mid * (1.0 - shape) * px_per_m;
	mg_check(u_mid > 1e-3, "the loaded span deflects: u_mid = %.2f mm", 1e3 * u_mid);
	mg_check(
	    y_mid > y_sup && fabs((y_mid - y_sup) - want) < 2.5,
	    "girder bottom at mid-span is %d px lower than near its support (want %.1f +- 2.5: "
	    "x%g times %.2f mm at %.2f px/m)",
	    y_mid - y_sup, want, exag, 1e3 * u_mid, px_per_m);
	mg_sim_destroy(sim);
	mg_world_destroy(w);
	free(im.px);
	mg_gfx_destroy(g);
}

/* A train is drawn as its cars: in the side view the body's columns fall into C runs. */
static void test_train_drawn(void)
{
	struct mg_scene sc = mg_test_scene("scenes/transrapid-train.scene");
	struct image im;
	struct mg_gfx *g = gfx(640, 360, &im);
	if (!g)
		return;
	struct mg_world *w = mg_world_create(g, &sc, 50.0, err, sizeof err);
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&sc, &st);
	run_to(sim, 4.0 * sc.guideway.span_length + mg_train_length(&sc));
	struct mg_view_state vs;
	state_of(w, sim, &vs);
	draw(g, w, MG_VIEW_SIDE, &vs, &im);
	int runs = 0, n = 0;
	bool was = false;
	for (int x = 0; x < im.w; x++) {
		bool has = false;
		for (int y = 0; y < im.h && !has; y++)
			has = is_body(at(&im, x, y));
		runs += has && !was;
		n += has;
		was = has;
	}
	mg_check(runs == sc.train.cars && n > im.w / 3,
	         "%d cars are drawn as %d separate bodies (%d columns of %d)", sc.train.cars, runs,
	         n, im.w);
	mg_sim_destroy(sim);
	mg_world_destroy(w);
	free(im.px);
	mg_gfx_destroy(g);
}

/* One support settled: its pier and the girder ends on it are drawn lower than its neighbours. */
static void test_settled_pier(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene");
	sc.settlement.profile = MG_SETTLE_LIST;
	sc.settlement.supports.n = sc.guideway.n_spans + 1;
	for (int i = 0; i <= sc.guideway.n_spans; i++)
		sc.settlement.supports.v[i] = i == 6 ? 0.1 : 0.0;
	double exag = 50.0;
	struct image im;
	struct mg_gfx *g = gfx(320, 180, &im);
	if (!g)
		return;
	struct mg_world *w = mg_world_create(g, &sc, exag, err, sizeof err);
	struct mg_view_state vs = {.x_front = -200.0, .fix_look = true};
	for (int k = 0; k < MG_MAX_MAGNETS; k++)
		vs.gap[k] = sc.vehicle.gap;
	double L = sc.guideway.span_length;
	vs.look_x = 6 * L;
	draw(g, w, MG_VIEW_SIDE, &vs, &im);
	int top[3];
	for (int i = 0; i < 3; i++) {
		double p[3] = {(5 + i) * L + 0.35, 0, 0},
		       px[2]; /* on the bearing under the next girder's end, clear of the joint */
		mg_world_project(w, MG_VIEW_SIDE, &vs, p, px);
		top[i] = first_below_sky(&im, (int)lround(px[0])); /* the girder's top there */
		printf("#  pier %d: column %.1f, girder top row %d\n", 5 + i, px[0], top[i]);
	}
	double p1[3] = {0, 0, 0}, p2[3] = {0, 1, 0}, a1[2], a2[2];
	mg_world_project(w, MG_VIEW_SIDE, &vs, p1, a1);
	mg_world_project(w, MG_VIEW_SIDE, &vs, p2, a2);
	double want = exag * 0.1 * (a1[1] - a2[1]);
	mg_check(fabs((top[1] - top[0]) - want) < 2.5 && fabs((top[1] - top[2]) - want) < 2.5,
	         "the girder on the pier settled 0.1 m is drawn %d and %d px lower than on its "
	         "neighbours (want %.1f)",
	         top[1] - top[0], top[1] - top[2], want);
	mg_world_destroy(w);
	free(im.px);
	mg_gfx_destroy(g);
}

/* A magnet near contact is drawn in another colour than one at h0. */
static void test_gap_colour(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene");
	sc.settlement.profile = MG_SETTLE_NONE; /* the car at rest height is then on the rail */
	struct image im;
	struct mg_gfx *g = gfx(640, 360, &im);
	if (!g)
		return;
	struct mg_world *w = mg_world_create(g, &sc, 50.0, err, sizeof err);
	struct mg_view_state vs = {.x_front = 60.0};
	for (int k = 0; k < MG_MAX_MAGNETS; k++)
		vs.gap[k] = sc.vehicle.gap;
	vs.gap[0] = 0.1 * sc.vehicle.gap;
	draw(g, w, MG_VIEW_SIDE, &vs, &im);
	unsigned char c[2][3];
	for (int i = 0; i < 2; i++) {
		double p[3], px[2];
		mg_world_magnet_point(w, &vs, i == 0 ? 0 : 3, p);
		mg_world_project(w, MG_VIEW_SIDE, &vs, p, px);
		memcpy(c[i], at(&im, (int)px[0] - (i == 0 ? 3 : 0), (int)px[1]), 3);
	}
	mg_check(c[0][0] > c[0][1] + 60 && c[0][0] > c[0][2] + 60,
	         "magnet 1 at 0.1 h0 is red: (%d,%d,%d)", c[0][0], c[0][1], c[0][2]);
	mg_check(c[1][1] > c[1][0] + 40 && c[1][1] > c[1][2] + 20,
	         "magnet 4 at h0 is green: (%d,%d,%d)", c[1][0], c[1][1], c[1][2]);
	mg_world_destroy(w);
	free(im.px);
	mg_gfx_destroy(g);
}

static unsigned char *slurp(const char *path, long *n)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return NULL;
	fseek(f, 0, SEEK_END);
	*n = ftell(f);
	rewind(f);
	unsigned char *b = malloc((size_t)*n);
	if (fread(b, 1, (size_t)*n, f) != (size_t)*n)
		*n = -1;
	fclose(f);
	return b;
}

/* Frames through the whole pipeline: files whole, right size, same bytes twice. */
static void test_movie_png(void)
{
	struct mg_scene sc = mg_test_scene("scenes/default.scene");
	char dirs[2][64];
	for (int r = 0; r < 2; r++) {
		snprintf(dirs[r], sizeof dirs[r], "/tmp/mg_test_render_XXXXXX");
		if (!mkdtemp(dirs[r])) {
			mg_check(false, "temporary folder");
			return;
		}
		struct mg_movie_config cfg = mg_movie_config_default();
		cfg.out_dir = dirs[r];
		cfg.width = 160;
		cfg.height = 90;
		cfg.first = 10;
		cfg.last = 13;
		struct mg_movie_result res;
		enum mg_movie_status st =
		    mg_movie_render(&sc, &cfg, NULL, NULL, &res, err, sizeof err);
		mg_check(st == MG_MOVIE_OK && res.written == 4, "4 frames rendered (%d): %s",
		         res.written, st == MG_MOVIE_OK ? "ok" : err);
	}
	char path[2][128];
	for (int f = 10; f <= 13; f++) {
		long n[2];
		unsigned char *b[2];
		for (int r = 0; r < 2; r++) {
			snprintf(path[r], sizeof path[r], "%s/frame_%05d.png", dirs[r], f);
			b[r] = slurp(path[r], &n[r]);
		}
		mg_check(b[0] && b[1] && n[0] == n[1] && n[0] > 0 &&
		             memcmp(b[0], b[1], (size_t)n[0]) == 0,
		         "frame %d is byte-identical in two runs (%ld bytes)", f, b[0] ? n[0] : -1);
		free(b[0]);
		free(b[1]);
	}
	int w, h, type;
	unsigned char *rgb = NULL;
	mg_check(read_png(path[0], &w, &h, &type, &rgb) && w == 160 && h == 90 &&
	             type == PNG_COLOR_TYPE_RGB,
	         "frame_00013.png reads back through libpng as 160x90 RGB");
	free(rgb);
	for (int r = 0; r < 2; r++) {
		DIR *d = opendir(dirs[r]);
		int n = 0, tmp = 0;
		for (struct dirent *e; d && (e = readdir(d));) {
			if (e->d_name[0] == '.')
				continue;
			n++;
			tmp += strstr(e->d_name, ".tmp") != NULL;
			char p[512];
			snprintf(p, sizeof p, "%s/%s", dirs[r], e->d_name);
			unlink(p);
		}
		if (d)
			closedir(d);
		rmdir(dirs[r]);
		mg_check(n == 4 && tmp == 0, "run %d left exactly its 4 frames, no temporary file",
		         r);
	}
	/* a PNG written and read back is the same pixels */
	unsigned char px[32 * 16 * 3];
	for (size_t i = 0; i < sizeof px; i++)
		px[i] = (unsigned char)(i * 7);
	char p[] = "/tmp/mg_test_png_XXXXXX";
	int fd = mkstemp(p);
	close(fd);
	mg_check(mg_png_write(p, px, 32, 16, false, err, sizeof err), "a 32x16 PNG writes");
	mg_check(read_png(p, &w, &h, &type, &rgb) && w == 32 && h == 16 &&
	             memcmp(rgb, px, sizeof px) == 0,
	         "and reads back with the same pixels");
	free(rgb);
	unlink(p);
	mg_check(!mg_png_write("/nonexistent/dir/x.png", px, 32, 16, false, err, sizeof err) &&
	             strstr(err, "/nonexistent/dir/x.png"),
	         "an unwritable path is reported: %s", err);
}

int main(void)
{
	test_startup();
	test_vehicle_moves();
	test_girder_sags();
	test_settled_pier();
	test_train_drawn();
	test_gap_colour();
	test_movie_png();
	return mg_check_done();
}
