/* The heads-up display of a frame: time, speed, position, magnification,
 * the gap colour bar, a distance scale bar, and strip charts of the
 * car-body acceleration and the minimum gap up to the frame's instant. */
#ifndef MG_RENDER_HUD_H
#define MG_RENDER_HUD_H

#include "gfx.h"

/* What the display shows; the histories are per solver step, times ascending. */
struct mg_hud {
	double t, t_end;          /* s */
	double speed;             /* m/s, at t (M-1.2) */
	double x_front;           /* m */
	double x_last;            /* m, the largest x_front of the run (sizes the panel) */
	double x_first;           /* m, the least (negative on an approach, run.approach) */
	const char *where;        /* what the car front is on: mg_span_name() of mg_span_at() */
	double exag;              /* magnification of the drawing */
	double exag_for;          /* m, > 0: exag was chosen to draw this displacement (the
	                             run's largest, said); 0: asked for */
	double h0;                /* m */
	double gap_limit;         /* m, > 0: the gap criterion's limit (mg_gap_limit), the
	                             magnets coloured by its use; 0: by the gap, 0 to 2 h0 */
	const char *view;         /* "side"... */
	const char *status;       /* NULL, or e.g. "CONTACT: magnet 3" */
	const char *status_short; /* the same in fewer words, for a narrow frame; NULL: status */
	const double *hist_t, *hist_body_acc, *hist_gap_min; /* s, m/s^2 up, m */
	int n_hist;                                          /* samples up to t */
	double acc_range;     /* m/s^2, chart half-height: one value for every frame of a video */
	double px_per_m;      /* the scene's scale where the scale bar's note says; 0: no bar */
	const char *scale_at; /* where that scale holds ("at the car"); NULL: everywhere */
	int cars;             /* of the train: > 1 names car 1's chart and the train's gap */
	unsigned bearings;    /* MG_HUD_RESTRAINED | MG_HUD_CLAMPED: the kinds of support the route
	                         has beside pinned ones, named with their collars' colours */
	unsigned lacks; /* the parts (mg.h MG_HAS_*) the vehicle model has not: no magnets, no gap
	                   legend or chart; no car body, no acceleration chart (both said) */
	const char
	    *model; /* vehicle.model's name ("force"), saying whose the lack is; NULL: "model" */
};

/* A rectangle of the display, px from the top left. */
struct mg_hud_box {
	float x, y, w, h;
};

enum mg_hud_panel {
	MG_HUD_INFO,
	MG_HUD_GAP_BAR,
	MG_HUD_CHARTS,
	MG_HUD_SCALE,
	MG_HUD_STATUS,
	MG_HUD_BEARINGS,
	MG_HUD_PANELS
};

enum { MG_HUD_MAX_TEXTS = 24 };
enum { MG_HUD_RESTRAINED = 1u, MG_HUD_CLAMPED = 2u };

/* Where mg_hud_draw() put things, for tests and callers that place more. */
struct mg_hud_layout {
	float fs;                               /* px, the base text size */
	struct mg_hud_box panel[MG_HUD_PANELS]; /* w = 0: not drawn */
	struct mg_hud_box acc_plot, gap_plot;   /* the curves stay inside these */
	struct mg_hud_box acc_labels;           /* the acceleration scale's labels, a box that
	                                           does not depend on the values */
	struct mg_hud_box bar;                  /* the scale bar itself (w = 0: none) */
	struct mg_hud_box gap_bar;              /* the colour bar of the magnets (w = 0: none) */
	double gap_bar_lo, gap_bar_hi;          /* what its ends stand for: the gap criterion's
	                                           use, or h / h0 */
	double bar_m;                           /* its length, m */
	int n_text;
	struct mg_hud_box text[MG_HUD_MAX_TEXTS];       /* each text's extent: advance by the font's
	                                                   ascent and descent */
	enum mg_hud_panel text_panel[MG_HUD_MAX_TEXTS]; /* the panel each text is on */
};

/** The text size (px) of the display in a frame of width x height px. */
float mg_hud_text_size(int width, int height);

/**
 * Draws the display on top of the frame, laid out for the frame's size
 * (no text leaves its panel, no panel the frame, down to 320x180).
 * layout (may be NULL) receives where everything went.
 */
void mg_hud_draw(struct mg_gfx *g, const struct mg_hud *h, struct mg_hud_layout *layout);

/**
 * The acceleration chart's half-height for a run whose largest |body
 * acceleration| is peak (m/s^2): 1.05 peak rounded up to 1, 1.5, 2, 2.5, 3,
 * 4, 5, 6 or 8 times a power of ten, so that the labels are short.
 */
double mg_hud_acc_range(double peak);

#endif
