/*
 * The 3D picture of a run: box girders on piers (each pier lowered by its
 * support's settlement; a continuous girder one body over its spans, a
 * joint only between girders), every span deflecting as the run's
 * guideway does (a profile of the core's deflection, static line and
 * modes together, sampled along it), elastic bearings drawn as springs
 * that the girder's end compresses, each car's levitation frame and body
 * heaving and pitching, the magnets coloured by their gap, ground and sky.
 *
 * Vertical displacements (settlement, deflection, heave, pitch, and the
 * gap with them, so that a drawn gap is exag times the true one) are drawn
 * magnified by one factor; lengths along and across the route are true.
 * World axes: x along the route from the first support (m), y up, z across.
 */
#ifndef MG_RENDER_WORLD_H
#define MG_RENDER_WORLD_H

#include "gfx.h"
#include "mg.h"

#include <stdbool.h>

#define MG_WORLD_NX 64     /* segments of a drawn span: its profile has NX + 1 samples */
#define MG_WORLD_EXAG 50.0 /* the magnification of the views but the overview's, unless asked */
#define MG_WORLD_OVERVIEW_SHARE 0.15 /* of the frame's height: the overview's drawn bowl */

enum mg_view {
	MG_VIEW_SIDE,   /* orthographic elevation (the paper's Fig. 2), tracking along the route */
	MG_VIEW_FOLLOW, /* three-quarter perspective that tracks the vehicle */
	MG_VIEW_SPAN,   /* perspective on one span at a time: the one under the first car's
	                   middle (cutting to the next as it crosses), or mg_view_state.span */
	MG_VIEW_OVERVIEW, /* orthographic on the whole route from a little above, the settled
	                     supports' bowl in it */
};

/** "side", "follow", "span", "overview", static storage. */
const char *mg_view_name(enum mg_view view);
bool mg_view_parse(const char *name, enum mg_view *out);

/* One car's bodies, SI, up and nose-up positive. */
struct mg_view_car {
	double frame_heave, frame_pitch; /* m, rad */
	double body_heave, body_pitch;   /* m, rad */
};

/* One instant to draw, SI, signs as docs/model.md sec. 1. */
struct mg_view_state {
	double t;       /* s */
	double x_front; /* the first car's front end, m */
	int cars;       /* 0 counts as 1 */
	struct mg_view_car car[MG_MAX_CARS];
	double gap[MG_MAX_LOADS]; /* h_k of the train's magnets, m */
	/* the guideway: n_spans x (MG_WORLD_NX + 1) pairs (u m down, u'), at the samples of
	 * mg_world_sample_x() (mg_world_profile() fills it); NULL: the static line alone */
	const float *profile;
	bool fix_look; /* side view: centre on look_x instead of the car */
	double look_x; /* m */
	int span;      /* span view: the 1-based span to frame; 0: the one under the first car */
};

struct mg_world;

/**
 * Builds the meshes for a scene that mg_scene_check() accepted, drawn with
 * magnification exag (>= 1).  NULL with a message on failure.
 */
struct mg_world *mg_world_create(struct mg_gfx *g, const struct mg_scene *scene, double exag,
                                 char *err, size_t errlen);
void mg_world_destroy(struct mg_world *w);

/** Draws the sky and the 3D scene of view at s (the overlay comes after). */
void mg_world_draw(struct mg_world *w, enum mg_view view, const struct mg_view_state *s);

/**
 * Pixel position (from the top left, px) of world point p (m) in view at
 * s.  False if it is behind the camera.
 */
bool mg_world_project(const struct mg_world *w, enum mg_view view, const struct mg_view_state *s,
                      const double p[3], double px[2]);
/** World position (m) of the middle of magnet k's face towards the side camera (+z). */
void mg_world_magnet_point(const struct mg_world *w, const struct mg_view_state *s, int k,
                           double p[3]);
/** Drawn height (m) of the deck's top at route position x, static line only. */
double mg_world_deck_y(const struct mg_world *w, double x);
/** The box (m, corners lo and hi) that holds car c's body (0-based) as drawn at s. */
void mg_world_car_box(const struct mg_world *w, const struct mg_view_state *s, int c, double lo[3],
                      double hi[3]);
/** Drawn height (m) of the girder's bottom flange at route position x, static line only. */
double mg_world_girder_bottom(const struct mg_world *w, double x);
/**
 * Span view: the span framed at s, 1-based; 0, -1... are the approach's
 * girders and n_spans + 1... the departure's (where the car's middle is
 * off the route).
 */
int mg_world_span_framed(const struct mg_world *w, const struct mg_view_state *s);
/**
 * The picture's scale (px per m along the route) where view's subject is,
 * for a scale bar; *where says where it holds ("at the car"), or NULL for
 * the side view's elevation, true everywhere.
 */
double mg_world_scale(const struct mg_world *w, enum mg_view view, const struct mg_view_state *s,
                      const char **where);
/** Drawn height (m) of the ground, where every pier stands. */
double mg_world_ground_y(const struct mg_world *w);
/** Floats of a profile (mg_view_state.profile): n_spans x (MG_WORLD_NX + 1) x 2. */
size_t mg_world_profile_size(const struct mg_world *w);
/** The route positions (m) of span j's (0-based) MG_WORLD_NX + 1 samples. */
void mg_world_sample_x(const struct mg_world *w, int j, double *x);
/** The guideway of sim now as a profile (mg_world_profile_size() floats). */
void mg_world_profile(const struct mg_world *w, const struct mg_sim *sim, float *profile);

/**
 * The overview's magnification for a run whose largest vertical displacement (the
 * supports' settlement, or a car's heave on it) is disp (m), in a frame of width x
 * height px: the one that draws disp as MG_WORLD_OVERVIEW_SHARE of the frame's height
 * at the overview's scale along the route, rounded down to 1, 1.5, 2, 2.5, 3, 4, 5, 6
 * or 8 x 10^n (as the display rounds its chart's scale), within [1, 1e5];
 * MG_WORLD_EXAG for a run that does not move.
 */
double mg_world_overview_exag(const struct mg_scene *scene, double disp, int width, int height);

/** Colour of a gap h relative to h0: red at contact, green at h0, blue at 2 h0 and beyond
 * (the magnets' when no gap limit is set). */
struct mg_rgba mg_gap_color(double h_over_h0);
/**
 * Colour of the gap criterion's use h_lim / h (docs/model.md M-9.7, 1 = the limit): blue
 * at 0.25 and below, green at 0.5, yellow at 0.6, orange at 0.8, red at 1 and over,
 * linear between.  The magnets' colour when the scene sets criteria.gap_min.
 */
struct mg_rgba mg_gap_use_color(double use);
/** The collar's colour of a rotationally restrained (clamped false) or clamped support. */
struct mg_rgba mg_collar_color(bool clamped);
/** The gap criterion's limit h_lim = criteria.gap_min h0 (M-9.7), m; NAN when none is set. */
double mg_gap_limit(const struct mg_scene *scene);

#endif
