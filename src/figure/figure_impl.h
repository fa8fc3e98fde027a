/* The figure layer's own parts (figure_text.c, figure_png.c), shared by figure.c. */
#ifndef MG_FIGURE_IMPL_H
#define MG_FIGURE_IMPL_H

#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

/* ---- text: DejaVu Sans through FreeType (figure_text.c) ---- */

struct fonts {
	FT_Library ft;
	FT_Face face[2];
	cairo_font_face_t *cairo[2]; /* regular, bold */
};

/** Opens both faces; false with why (the font package to install) in err. */
bool fonts_open(struct fonts *fo, char *err, size_t errlen);
void fonts_close(struct fonts *fo);
void font(cairo_t *cr, const struct fonts *fo, bool bold, double size);
/** The advance of s in the current font. */
double text_w(cairo_t *cr, const char *s);
/** s with its anchor: ax 0 left, 0.5 centre, 1 right; ay 0 top, 0.5 middle, 1 baseline. */
void text_at(cairo_t *cr, const char *s, double x, double y, double ax, double ay);
/** s, or as much of it as fits in w with an ellipsis, into buf (whole UTF-8 characters). */
void text_fit(cairo_t *cr, const char *s, double w, char *buf, size_t n);

/* ---- ticks (figure_text.c) ---- */

enum { MAX_TICKS = 40 };
struct ticks {
	int n;
	double v[MAX_TICKS];
	char label[MAX_TICKS][56]; /* "0.5", "−1", "2.2e5", "100" */
	bool major[MAX_TICKS];     /* log axes: the decades carry labels */
};
/** The ticks of [lo, hi]: about target steps of 1, 2 or 5 x 10^k; on a log axis the decades
 * (and 2, 5 between them over less than three decades). */
void axis_ticks(double lo, double hi, bool log, int target, struct ticks *t);

/* ---- PNG with its resolution (figure_png.c) ---- */

/** Writes the RGB24 image surface to f as a PNG that says dpi; false with why in err. */
bool png_write_surface(cairo_surface_t *sf, double dpi, FILE *f, char *err, size_t errlen);

#endif
