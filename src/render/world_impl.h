/*
 * What the world's files share (world.c draws, camera.c looks): the
 * drawn dimensions and the world's state.  Private to src/render.
 */
#ifndef MG_RENDER_WORLD_IMPL_H
#define MG_RENDER_WORLD_IMPL_H

#include "world.h"

#include <cglm/cglm.h>

/* Cross-section and vehicle dimensions (m), a Transrapid-like stand-in:
 * the model has no cross-section, only the vertical line of the rail. */
#define DECK_HALF 1.40f /* half width of the deck and its lips */
#define LIP_DEPTH 0.45f /* lip (stator) depth below the deck top */
#define WEB_TOP_HALF 0.90f
#define WEB_BOT_HALF 0.70f
#define GIRDER_DEPTH 2.20f
#define JOINT 0.06f /* half the gap between girders at a pier */
#define BEARING 0.15f
#define CAP_DEPTH 0.80f
#define MAGNET_H 0.42f
#define MAGNET_Z 1.19f /* across, centre of the magnets under the lips */
#define MAGNET_W 0.38f
#define BAR_H 0.25f
#define ARM_Z 1.60f
#define ARM_TOP 0.28f
#define BODY_BOTTOM 0.48f
#define BODY_HEIGHT 3.30f
#define BODY_HALF 1.72f
#define NX MG_WORLD_NX         /* girder segments along a span */
#define PROFILE (2 * (NX + 1)) /* floats of a span's profile */

/* How a support holds the girder's end against rotation (guideway.support_rotation). */
enum mg_bearing_kind {
	MG_BEARING_PINNED,     /* k_r = 0: a pad, free to rotate */
	MG_BEARING_RESTRAINED, /* 0 < k_r < inf: a spring-coloured collar on the lower web */
	MG_BEARING_CLAMPED,    /* k_r = inf: a purple collar over the web's whole depth */
};

struct mesh {
	unsigned vao, vbo;
	int n;
};

struct builder {
	float *v;
	int n, cap; /* vertices */
};

struct mg_world {
	struct mg_gfx *g;
	const struct mg_gl *gl;
	const struct mg_mesh_program *prog;
	int n_spans, n_magnets, cars; /* magnets of a car */
	double span_len;              /* of the approach and departure girders, m */
	double car_len, car_pitch, h0, exag;
	double gap_limit;            /* m, the gap criterion's limit (mg_gap_limit); NAN: none */
	double sx[MG_MAX_SPANS + 1]; /* support positions x_j, m */
	double settle[MG_MAX_SPANS + 1];                 /* s_j, m down (a bearing's foot) */
	bool elastic[MG_MAX_SPANS + 1];                  /* support j is a spring */
	bool joint[MG_MAX_SPANS + 1];                    /* girders end and begin at support j */
	enum mg_bearing_kind rotation[MG_MAX_SPANS + 1]; /* support j's rotational restraint */
	float *static_profile; /* n_spans x PROFILE: the static line alone */
	double chi[MG_MAX_MAGNETS];
	double gap_drawn; /* exag h0, m */
	bool magnets;     /* the vehicle model has magnets (MG_HAS_MAGNETS): else the boxes
	                     are its load points, in the frame's colour, not a gap's */
	double pier_height, ground_y;
	double x_min, x_max; /* the drawn route, approach and departure included */
	double approach;     /* run.approach, m: the train starts with its front at -approach */
	struct mesh girder, box, body;
	float level[PROFILE]; /* a rigid girder's profile, beyond the route */
};

/* A camera: where it is and what it shows. */
struct camera {
	mat4 viewproj;
	vec3 eye;
	bool ortho;
	bool elevation;    /* the side view: square on, the ground a slab whose face shows */
	float ground_back; /* m, z of the ground's far edge (it reaches past the camera) */
	float haze;        /* m, the haze's distance; 0: none */
};

/** The camera of view at s. */
void mg_world_camera(const struct mg_world *w, enum mg_view view, const struct mg_view_state *s,
                     struct camera *cam);
/** Static line of the settled supports at x (m down); level s_0 / s_N off the route
 * (world_line.c). */
double mg_world_settlement_at(const struct mg_world *w, double x);
/** Span j's girder as drawn: from x0 (m), length len (m), short of the joints at its ends
 * (world_line.c). */
void mg_world_span_extent(const struct mg_world *w, int j, double *x0, double *len);

#endif
