/* What the renderer's tests share (render_util.h). */
#include "render_util.h"

#include "harness.h"
#include "png_ring.h"

#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

char render_err[1024];
#define err render_err

const unsigned char *at(const struct image *im, int x, int y_top)
{
	if (x < 0)
		x = 0;
	if (x >= im->w)
		x = im->w - 1;
	if (y_top < 0)
		y_top = 0;
	if (y_top >= im->h)
		y_top = im->h - 1;
	return im->px + ((size_t)(im->h - 1 - y_top) * im->w + x) * 3;
}

bool is_sky(const unsigned char *p)
{
	return p[2] > p[0] + 12 && p[2] > 150; /* blue over red: sky only */
}

bool is_ground(const unsigned char *p)
{
	return p[1] > p[2] + 15 && p[1] > p[0]; /* green */
}

bool is_body(const unsigned char *p)
{
	int mn = p[0] < p[1] ? p[0] : p[1], mx = p[0] > p[1] ? p[0] : p[1];
	mn = mn < p[2] ? mn : p[2];
	mx = mx > p[2] ? mx : p[2];
	return mn > 195 && mx - mn < 20;
}

/* A view state of the sim now, its guideway profiled for w. */
void state_of(const struct mg_world *w, const struct mg_sim *sim, struct mg_view_state *vs)
{
	const struct mg_frame *f = mg_sim_frame(sim);
	memset(vs, 0, sizeof *vs);
	vs->t = f->t;
	vs->x_front = f->x_front;
	vs->cars = f->cars;
	for (int c = 0; c < f->cars; c++) {
		vs->car[c].frame_heave = f->car[c].frame[0];
		vs->car[c].frame_pitch = f->car[c].frame_pitch[0];
		vs->car[c].body_heave = f->car[c].body[0];
		vs->car[c].body_pitch = f->car[c].body_pitch[0];
	}
	for (int k = 0; k < mg_sim_magnets(sim); k++)
		vs->gap[k] = f->gap[k];
	static float profile[MG_MAX_SPANS * (MG_WORLD_NX + 1) * 2];
	if (mg_world_profile_size(w) > sizeof profile / sizeof profile[0])
		abort();
	mg_world_profile(w, sim, profile);
	vs->profile = profile;
}

void run_to(struct mg_sim *sim, double x_front)
{
	while (mg_sim_frame(sim)->x_front < x_front && mg_sim_step(sim) == MG_OK)
		;
}

void draw(struct mg_gfx *g, struct mg_world *w, enum mg_view view, const struct mg_view_state *vs,
          struct image *im)
{
	static const float sky[3] = {0.8f, 0.87f, 0.93f};
	mg_gfx_begin(g, sky);
	mg_world_draw(w, view, vs);
	bool read = mg_gfx_read(g, im->px, err, sizeof err); /* before err is printed */
	mg_check(read, "frame reads back%s%s", read ? "" : ": ", read ? "" : err);
	const char *dump = getenv("MG_TEST_DUMP"); /* a folder: look at what the checks see */
	if (dump) {
		static int n;
		char path[512];
		snprintf(path, sizeof path, "%s/test_render_%d.png", dump, n++);
		mg_png_write(path, im->px, im->w, im->h, true, err, sizeof err);
	}
}

struct mg_gfx *gfx(int w, int h, struct image *im)
{
	struct mg_gfx_config cfg = {mg_backend_default(), w, h, 4, NULL};
	struct mg_gfx *g = mg_gfx_create(&cfg, err, sizeof err);
	if (!g) {
		mg_check(false, "OSMesa context %dx%d: %s", w, h, err);
		return NULL;
	}
	im->w = w;
	im->h = h;
	im->px = malloc((size_t)w * h * 3);
	return g;
}

bool read_png(const char *path, int *w, int *h, int *type, unsigned char **rgb)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return false;
	png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
	png_infop info = png_create_info_struct(png);
	if (setjmp(png_jmpbuf(png))) {
		png_destroy_read_struct(&png, &info, NULL);
		fclose(f);
		return false;
	}
	png_init_io(png, f);
	png_read_png(png, info, PNG_TRANSFORM_IDENTITY, NULL);
	*w = (int)png_get_image_width(png, info);
	*h = (int)png_get_image_height(png, info);
	*type = png_get_color_type(png, info);
	png_bytepp rows = png_get_rows(png, info);
	*rgb = malloc((size_t)*w * *h * 3);
	for (int y = 0; y < *h; y++)
		memcpy(*rgb + (size_t)y * *w * 3, rows[y], (size_t)*w * 3);
	png_destroy_read_struct(&png, &info, NULL);
	fclose(f);
	return true;
}
