/*
 * Figures for reports, drawn with cairo: one drawing code for PNG, SVG and
 * PDF.  A figure is a stack of panels sharing one x axis, each panel one
 * quantity (one unit) with its own labelled y axis, the series drawn in
 * colours, line styles and markers that cycle, so coinciding curves stay
 * visible; a legend placed where it hides no data (or outside the axes), or
 * a colour bar when many curves stand for the values of one key; vertical
 * reference lines whose labels are set in rows so that none overlaps
 * another.  Text is DejaVu Sans through FreeType (cairo-ft), embedded in SVG
 * and PDF.  Knows nothing of CSV files or of maglev's channels: the caller
 * says what each series is.
 */
#ifndef MG_FIGURE_H
#define MG_FIGURE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

enum { MG_FIG_MAX_PANELS = 8, MG_FIG_MAX_SERIES = 128 };
enum { MG_FIG_MIN_SIZE = 16, MG_FIG_MAX_SIZE = 8192 }; /* px or pt a side */
enum { MG_FIG_MAX_MARKS = 16, MG_FIG_MAX_HLINES = 16 };

enum mg_fig_format { MG_FIG_PNG, MG_FIG_SVG, MG_FIG_PDF };

struct mg_fig_series {
	const char *label;   /* legend text ("MG-2, flux-gap"); NULL: no legend entry */
	const double *x, *y; /* n points; a non-finite y breaks the line */
	int n;
	int panel;    /* which panel, 0 = the top one */
	double value; /* with a colour bar: the value of the key this curve stands for */
};

/* A band shaded behind series `series` in its colour, from lo[i] to hi[i] at its x[i] (an
 * ensemble's mean +- sd): n of the series' points; a non-finite bound breaks it. */
struct mg_fig_band {
	int series;
	const double *lo, *hi;
};

struct mg_fig_panel {
	const char *ylabel; /* quantity and unit: "car body acceleration [m/s^2]" */
	const char *title;  /* a small title over the panel ("mode 2: f_n = 25.92 Hz"), or NULL;
	                       with titles the panels are small multiples, each named */
};

/* A horizontal reference line across one panel ("0 dB"), its label at its right end. */
struct mg_fig_hline {
	int panel;
	double y;          /* in the panel's unit */
	const char *label; /* short, or NULL */
};

/* A point marked on one panel (a ring), with its label beside it; a bar from y to y2 (a
 * margin's length) when y2 is finite. */
struct mg_fig_mark {
	int panel;
	double x, y, y2;   /* in the axes' units; y2 NAN: the point alone */
	const char *label; /* "phase margin 97.65 deg", or NULL */
};

struct mg_fig_vline {
	double x;          /* in the x axis's unit */
	const char *label; /* short: "span f1, i = 2" */
};

/* A limit across one panel: a red horizontal line at y (the panel's unit), labelled. */
struct mg_fig_limit {
	int panel;
	double y;
	const char *label; /* short: "deck_acc limit 5 m/s^2" */
};

/* A range of x shaded on one panel (where a criterion fails), x0 < x1 in the x axis's unit. */
struct mg_fig_xband {
	int panel;
	double x0, x1;
};

struct mg_fig {
	const char *title, *xlabel;
	const char
	    *subtitle; /* a smaller line under the title (what the line labels mean), or NULL */
	struct mg_fig_panel panels[MG_FIG_MAX_PANELS];
	int n_panels;
	const struct mg_fig_series *series;
	int n_series;
	const struct mg_fig_vline *vlines;
	int n_vlines;
	const struct mg_fig_band *bands; /* at most one a series; may be NULL */
	int n_bands;
	const struct mg_fig_limit *limits; /* in their panel's y range */
	int n_limits;
	const struct mg_fig_xband *xbands; /* shaded under the curves */
	int n_xbands;
	const char *colorbar; /* non-NULL: series coloured by value on a bar with this label */
	bool xlog;            /* the x axis in decades (points at x <= 0 are left out) */
	const struct mg_fig_hline *hlines; /* the panels' axes take their y in */
	int n_hlines;
	const struct mg_fig_mark *marks; /* at most MG_FIG_MAX_MARKS; the axes take them in */
	int n_marks;
	const char *note; /* one line under the axes, or NULL */
};

/* Where things went, in the surface's px (PNG) or pt (SVG, PDF) from the top left: for tests. */
struct mg_fig_layout {
	double x0, x1; /* the x axis's data range */
	double y0[MG_FIG_MAX_PANELS], y1[MG_FIG_MAX_PANELS];
	double left, right; /* the axes' box, shared by every panel */
	double top[MG_FIG_MAX_PANELS], bottom[MG_FIG_MAX_PANELS];
	bool legend_outside;                 /* no corner was free of data */
	short same[MG_FIG_MAX_SERIES];       /* same[i] = j + 1: series i is series j's (1e-6) */
	short near[MG_FIG_MAX_SERIES];       /* near[i] = j + 1: within 1e-3 of series j */
	double lw;                           /* the series' line width */
	double legend[MG_FIG_MAX_PANELS][4]; /* x, y, w, h of each panel's legend (w 0: none) */
	int n_labels;                        /* reference lines' labels drawn */
	double label[64][4];                 /* their boxes: x, y, w, h */
	double panel_title[MG_FIG_MAX_PANELS][4]; /* each panel's title box (w 0: none) */
	double hline_y[MG_FIG_MAX_HLINES];        /* each horizontal line's row (NAN: not drawn) */
	double hline_label[MG_FIG_MAX_HLINES][4]; /* and its label's box (w 0: none) */
	double mark_at[MG_FIG_MAX_MARKS][2];      /* each mark's centre (NAN: not drawn) */
	double mark_label[MG_FIG_MAX_MARKS][4];   /* and its label's box (w 0: none) */
};

/** The format a path's extension names (.png, .svg, .pdf, any case); false if none. */
bool mg_fig_format_of(const char *path, enum mg_fig_format *out);

/*
 * Where and how large mg_fig_write draws a figure, given with designated
 * initialisers: (struct mg_fig_page){.format = MG_FIG_SVG, .file = f,
 * .width = 576, .height = 360}.  A field left out is 0: format MG_FIG_PNG,
 * dpi 100 (any dpi <= 0); file, width and height have no default.
 */
struct mg_fig_page {
	enum mg_fig_format format; /* by the file's extension: mg_fig_format_of */
	FILE *file;                /* written, not closed; the caller's */
	int width, height;         /* px for a PNG, pt for an SVG or PDF page; > 0 */
	double dpi;                /* a PNG's resolution (written into it); <= 0: 100 */
};

/**
 * Draws the figure and writes it to page->file: a PNG of width x height px
 * at dpi (the text's size in pt at that resolution), or an SVG or PDF page
 * of width x height pt.  Text is 9 pt (the title 11) whatever the size, as
 * in matplotlib: a small figure has less room for its data, not smaller
 * letters.  Returns true, or false with why in err (cairo's error, the font
 * missing, the disk).  layout (where things went) may be NULL.
 */
bool mg_fig_write(const struct mg_fig *fig, const struct mg_fig_page *page,
                  struct mg_fig_layout *layout, char *err, size_t errlen);

/** Series i's colour as 8-bit RGB, as drawn (series coloured by value: see mg_fig_colormap). */
void mg_fig_color(int i, unsigned char rgb[3]);
/** The colour bar's colour at t in [0, 1] (viridis), 8-bit RGB. */
void mg_fig_colormap(double t, unsigned char rgb[3]);

#endif
