/* The figure layer's own parts (figure_text.c, figure_png.c, figure_draw.c), shared by figure.c. */
#ifndef MG_FIGURE_IMPL_H
#define MG_FIGURE_IMPL_H

#include "figure.h"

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

/* ---- the layout (figure.c) and its drawing (figure_draw.c) ---- */

#define PI 3.14159265358979323846
static const double FS = 9.0, FS_TITLE = 11.0, FS_SMALL = 7.0, PAD = 6.0; /* pt */

struct legend {
	int n, entry[MG_FIG_MAX_SERIES]; /* the panel's series with a label */
	double w, h;
	double x, y; /* top left, once placed */
};

struct frame {
	double W, H;                          /* units */
	double lw;                            /* series line width */
	bool xlog;                            /* the x axis logarithmic */
	double ylabel_fs;                     /* one size for every panel's y label */
	int ylabel_lines;                     /* 1, or 2 where a label is longer than its panel */
	char ylabel2[MG_FIG_MAX_PANELS][400]; /* the second lines */
	int title_lines;                      /* 1, or 2 for a title wider than the figure */
	bool subtitle;                        /* drawn: it fits at 70 % of its size or more */
	char title1[400], title2[400];
	char ylabel[MG_FIG_MAX_PANELS][400]; /* each as drawn: cut to its panel if need be */
	struct mg_fig_layout l;
	struct legend legend[MG_FIG_MAX_PANELS];
	int label_rows; /* of the reference lines' labels */
	short same[MG_FIG_MAX_SERIES], near[MG_FIG_MAX_SERIES];
};

void fig_set_rgb(cairo_t *cr, const unsigned char c[3]);
void fig_set_dash(cairo_t *cr, int style, double lw);
void fig_marker(cairo_t *cr, int shape, double x, double y, double r);
double fig_px_x(const struct frame *fr, double x);
double fig_px_y(const struct frame *fr, int p, double y);
/* Band bd of series se in colour rgb at a fifth, behind its line (figure_band.c). */
void fig_draw_band(cairo_t *cr, const struct frame *fr, const struct mg_fig_series *se,
                   const struct mg_fig_band *bd, const unsigned char rgb[3]);
void fig_legend_label(const struct mg_fig *fg, const struct frame *fr, int s, char *buf, size_t n);
/** The room (units) a panel's title takes over it: 0 when no panel has one (figure_marks.c). */
double fig_panel_title_h(const struct mg_fig *fg);
/** Widens [lo, hi] to the horizontal lines and marks of panel p (figure_marks.c). */
void fig_marks_range(const struct mg_fig *fg, int p, double *lo, double *hi);
/** The panels' titles, the horizontal lines and the marks, recorded in fr->l (figure_marks.c). */
void fig_draw_marks(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg, struct frame *fr);
/** Draws the figure fg as laid out in fr (row_of: each reference line's label row). */
void fig_draw(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg, struct frame *fr,
              const int *row_of);

#endif
