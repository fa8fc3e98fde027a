/* What the renderer's tests share: frames read back, colours told apart,
 * a sim's instant as a view state, and PNG files read through libpng. */
#ifndef MG_TEST_RENDER_UTIL_H
#define MG_TEST_RENDER_UTIL_H

#include "gfx.h"
#include "mg.h"
#include "world.h"

#include <stdbool.h>

extern char render_err[1024];

struct image {
	int w, h;
	unsigned char *px; /* rows bottom-up, as read back */
};

/** Pixel (x, y from the top), clamped to the image. */
const unsigned char *at(const struct image *im, int x, int y_top);
bool is_sky(const unsigned char *p);    /* blue over red: sky only */
bool is_ground(const unsigned char *p); /* green */
bool is_body(const unsigned char *p);   /* the white car body */

/** A context of w x h with 4x multisampling and an image to read it into; NULL (a failed
 * check) if there is none. */
struct mg_gfx *gfx(int w, int h, struct image *im);
/** A view state of the sim now, its guideway profiled for w. */
void state_of(const struct mg_world *w, const struct mg_sim *sim, struct mg_view_state *vs);
/** Steps the sim until its front is at x_front (or it ends). */
void run_to(struct mg_sim *sim, double x_front);
/** Draws view at vs (no display) and reads it into im; with MG_TEST_DUMP=DIR, saves it. */
void draw(struct mg_gfx *g, struct mg_world *w, enum mg_view view, const struct mg_view_state *vs,
          struct image *im);
/** Reads a PNG into rgb (malloc'd, rows top-down); false if it cannot. */
bool read_png(const char *path, int *w, int *h, int *type, unsigned char **rgb);

#endif
