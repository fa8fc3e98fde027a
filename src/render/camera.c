/* The cameras of the world's views (world.h): where each looks from, and the
 * projection that tests and the scale bar read. */
#include "world_impl.h"

#include <math.h>
#include <string.h>

const char *mg_view_name(enum mg_view view)
{
	switch (view) {
	case MG_VIEW_FOLLOW: return "follow";
	case MG_VIEW_SPAN: return "span";
	case MG_VIEW_OVERVIEW: return "overview";
	case MG_VIEW_SIDE: break;
	}
	return "side";
}

bool mg_view_parse(const char *name, enum mg_view *out)
{
	static const enum mg_view all[] = {MG_VIEW_SIDE, MG_VIEW_FOLLOW, MG_VIEW_SPAN,
	                                   MG_VIEW_OVERVIEW};
	for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
		if (strcmp(name, mg_view_name(all[i])) == 0) {
			*out = all[i];
			return true;
		}
	return false;
}

static double car_middle(const struct mg_world *w, const struct mg_view_state *s)
{
	return s->x_front - w->car_len / 2.0; /* the first car's */
}

static double train_length(const struct mg_world *w)
{
	return (w->cars - 1) * w->car_pitch + w->car_len;
}

/* Span j's extent [a, b] along the route; off the route, the approach's and the
 * departure's girders of span_len (j <= 0, j > n_spans), as world.c lays them. */
static void span_bounds(const struct mg_world *w, int j, double *a, double *b)
{
	double L = w->span_len, route = w->sx[w->n_spans];
	if (j <= 0) {
		*a = (j - 1) * L;
		*b = j * L;
	} else if (j > w->n_spans) {
		*a = route + (j - w->n_spans - 1) * L;
		*b = *a + L;
	} else {
		*a = w->sx[j - 1];
		*b = w->sx[j];
	}
}

int mg_world_span_framed(const struct mg_world *w, const struct mg_view_state *s)
{
	if (s->span >= 1 && s->span <= w->n_spans)
		return s->span;
	/* as mg_span_at(): span j holds (x_{j-1}, x_j] */
	double x = car_middle(w, s), L = w->span_len, route = w->sx[w->n_spans];
	if (x <= 0.0)
		return (int)ceil(x / L);
	if (x > route)
		return w->n_spans + (int)ceil((x - route) / L);
	int j = 1;
	while (j < w->n_spans && x > w->sx[j])
		j++;
	return j;
}

/* ---- fitting a perspective camera to a box ---- */

/* A box to show, the side it is seen from, and the part of the frame it fills. */
struct framing {
	double x0, x1, y0, y1, z; /* m: [x0, x1] x [y0, y1] x [-z, z] */
	double dir[3];            /* from the box's centre towards the eye */
	float fovy;               /* rad */
	double kx, ky;            /* half-extents of the box's part of the frame, in NDC */
	double shift;             /* that part's centre above the frame's, in NDC */
};

/* The box's centre at, and the view's axes looking along f->dir: fwd into the picture,
 * right across it and upv up it (the world's y kept up). */
static void view_basis(const struct framing *f, vec3 at, vec3 fwd, vec3 right, vec3 upv)
{
	at[0] = (float)(0.5 * (f->x0 + f->x1));
	at[1] = (float)(0.5 * (f->y0 + f->y1));
	at[2] = 0.0f;
	vec3 d = {(float)f->dir[0], (float)f->dir[1], (float)f->dir[2]}, up = {0, 1, 0};
	glm_vec3_normalize(d);
	glm_vec3_negate_to(d, fwd);
	glm_vec3_crossn(fwd, up, right);
	glm_vec3_cross(right, fwd, upv);
}

/* The nearest eye on the line from the box's centre along dir from which every corner
 * is inside the frame's part: per corner, D >= |offset across| / tan - offset along. */
static void fit(const struct mg_world *w, const struct framing *f, struct camera *cam)
{
	double aspect = (double)mg_gfx_width(w->g) / (double)mg_gfx_height(w->g);
	vec3 at, fwd, right, upv;
	view_basis(f, at, fwd, right, upv);
	double tx = tan(f->fovy / 2.0) * aspect * f->kx, ty = tan(f->fovy / 2.0) * f->ky;
	double D = 1.0, nearest = INFINITY;
	for (int c = 0; c < 8; c++) {
		vec3 q = {(float)((c & 1 ? f->x1 : f->x0) - at[0]),
		          (float)((c & 2 ? f->y1 : f->y0) - at[1]), (float)(c & 4 ? f->z : -f->z)};
		double across = glm_vec3_dot(q, right), upward = glm_vec3_dot(q, upv);
		double along = glm_vec3_dot(q, fwd);
		D = fmax(D, fmax(fabs(across) / tx, fabs(upward) / ty) - along);
		nearest = fmin(nearest, along);
	}
	vec3 eye, up = {0, 1, 0}; /* the eye at D back along dir: -fwd */
	glm_vec3_scale(fwd, -(float)D, eye);
	glm_vec3_add(at, eye, eye);
	mat4 look, proj, lens;
	glm_lookat(eye, at, up, look);
	float near = (float)fmax(0.5, 0.5 * (D + nearest)), far = (float)fmax(3000.0, 6.0 * D);
	glm_perspective(f->fovy, (float)aspect, near, far, proj);
	glm_mat4_identity(lens); /* shift the picture up: y_clip += shift w_clip */
	lens[3][1] = (float)f->shift;
	glm_mat4_mul(lens, proj, proj);
	glm_mat4_mul(proj, look, cam->viewproj);
	glm_vec3_copy(eye, cam->eye);
	cam->ortho = false;
	cam->elevation = false;
	cam->ground_back = -3000.0f;
	cam->haze = (float)fmax(700.0, 5.0 * D); /* what is framed stays clear of it */
}

/* The drawn heights of the settled deck over [x0, x1], m: its highest and lowest. */
static void deck_levels(const struct mg_world *w, double x0, double x1, double *hi, double *lo)
{
	*hi = -INFINITY;
	*lo = INFINITY;
	for (int i = 0; i <= 16; i++) {
		double y = -w->exag * mg_world_settlement_at(w, x0 + (x1 - x0) * i / 16);
		*hi = fmax(*hi, y);
		*lo = fmin(*lo, y);
	}
}

/* The span view: span j from the front and a little above, with the car on it in every
 * frame: its middle anywhere on the span (following), or any part of it (a fixed span). */
static void span_camera(const struct mg_world *w, const struct mg_view_state *s, struct camera *cam)
{
	double a, b;
	span_bounds(w, mg_world_span_framed(w, s), &a, &b);
	double reach = (s->span >= 1 && s->span <= w->n_spans ? 1.0 : 0.5) * w->car_len + 1.0;
	struct framing f = {.x0 = a - reach, .x1 = b + reach, .z = BODY_HALF};
	double hi, lo;
	deck_levels(w, f.x0, f.x1, &hi, &lo);
	/* the roof with a magnified heave's margin; the pier caps under the girders */
	f.y1 = hi + BODY_BOTTOM + BODY_HEIGHT + 1.0;
	f.y0 = lo - GIRDER_DEPTH - BEARING - CAP_DEPTH;
	f.dir[0] = -0.28, f.dir[1] = 0.30, f.dir[2] = 1.0;
	f.fovy = glm_rad(40.0f);
	/* between the top panels and the charts of the display (hud.c) */
	f.kx = 0.94, f.ky = 0.36, f.shift = 0.12;
	fit(w, &f, cam);
}

/* The orthographic camera that holds the box f in its part of the frame, seen along
 * f->dir: the box's corners across and up the picture give its half-extents. */
static void fit_ortho(const struct mg_world *w, const struct framing *f, struct camera *cam)
{
	double aspect = (double)mg_gfx_width(w->g) / (double)mg_gfx_height(w->g);
	vec3 at, fwd, right, upv;
	view_basis(f, at, fwd, right, upv);
	double across = 0.0, upward = 0.0, reach = 0.0;
	for (int c = 0; c < 8; c++) {
		vec3 q = {(float)((c & 1 ? f->x1 : f->x0) - at[0]),
		          (float)((c & 2 ? f->y1 : f->y0) - at[1]), (float)(c & 4 ? f->z : -f->z)};
		across = fmax(across, fabs(glm_vec3_dot(q, right)));
		upward = fmax(upward, fabs(glm_vec3_dot(q, upv)));
		reach = fmax(reach, glm_vec3_norm(q));
	}
	double hh = fmax(upward / f->ky, across / (f->kx * aspect)), hw = hh * aspect;
	double D = reach + 50.0;  /* the eye outside the box: all of it between near and far */
	vec3 eye, up = {0, 1, 0}; /* the eye at D back along dir: -fwd */
	glm_vec3_scale(fwd, -(float)D, eye);
	glm_vec3_add(at, eye, eye);
	mat4 look, proj, lens;
	glm_lookat(eye, at, up, look);
	/* near behind the eye: the ground reaches past it towards the viewer */
	glm_ortho((float)-hw, (float)hw, (float)-hh, (float)hh, (float)(-D - 6000.0),
	          (float)(D + 6000.0), proj);
	glm_mat4_identity(lens); /* shift the picture up: y_clip += shift (w_clip is 1) */
	lens[3][1] = (float)f->shift;
	glm_mat4_mul(lens, proj, proj);
	glm_mat4_mul(proj, look, cam->viewproj);
	/* the shading's eye (mesh.frag): far along the view, so that every point is seen
	 * along the same direction, as in the picture (no highlight on the ground) */
	glm_vec3_scale(fwd, -1e4f, eye);
	glm_vec3_add(at, eye, cam->eye);
	cam->ortho = true;
	cam->elevation = false;
	cam->haze = 0.0f;
	/* the ground's far edge where it meets the top of the box in the picture, so that
	 * sky shows above the roof: a point (x, y, z) is up the picture by y upv_y + z upv_z */
	double top = (f->y1 - at[1]) * upv[1]; /* the box's top edge, m up the picture */
	cam->ground_back =
	    upv[2] < 0.0f ? (float)((top - (w->ground_y - at[1]) * upv[1]) / upv[2]) : -3000.0f;
}

/* The overview: the whole route and a car's length before and after it, ground to roof,
 * orthographic from a little above in front, so that a level deck is a level line and
 * every pier is upright in the picture: the dip that shows is the bowl. */
static void overview_camera(const struct mg_world *w, struct camera *cam)
{
	double route = w->sx[w->n_spans];
	struct framing f = {.x0 = -w->car_len, .x1 = route + w->car_len, .z = BODY_HALF};
	double hi, lo;
	deck_levels(w, f.x0, f.x1, &hi, &lo);
	(void)lo;
	f.y1 = hi + BODY_BOTTOM + BODY_HEIGHT + 1.0;
	f.y0 = w->ground_y;
	f.dir[0] = 0.0, f.dir[1] = 0.30, f.dir[2] = 1.0;
	f.kx = 0.96, f.ky = 0.36, f.shift = 0.10;
	fit_ortho(w, &f, cam);
}

/* 1, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 x 10^n, at most v (> 0) */
static double round_down(double v)
{
	static const double steps[] = {8, 6, 5, 4, 3, 2.5, 2, 1.5, 1};
	double decade = pow(10.0, floor(log10(v)));
	for (size_t i = 0; i < sizeof steps / sizeof steps[0]; i++)
		if (steps[i] * decade <= v * (1.0 + 1e-12))
			return steps[i] * decade;
	return decade;
}

double mg_world_overview_exag(const struct mg_scene *scene, double disp, int width, int height)
{
	if (!(disp > 1e-9) || !isfinite(disp) || width < 1 || height < 1)
		return MG_WORLD_EXAG;
	/* overview_camera's scale: the route and a car's length each side across kx of the
	 * frame's width (the frame's height holds the rest at these magnifications) */
	double framed = mg_route_length(scene) + 2.0 * scene->vehicle.length;
	double px_per_m = 0.96 * width / framed;
	double want = MG_WORLD_OVERVIEW_SHARE * height / px_per_m; /* m, drawn */
	return fmin(fmax(round_down(want / disp), 1.0), 1e5);
}

/* The side view: an elevation tracking the train, ground to roof in the lower 72 %. */
static void side_camera(const struct mg_world *w, const struct mg_view_state *s, struct camera *cam)
{
	float aspect = (float)mg_gfx_width(w->g) / (float)mg_gfx_height(w->g);
	double train = train_length(w);
	double top = BODY_BOTTOM + BODY_HEIGHT + 2.0, bottom = w->ground_y - 2.5;
	double width = fmax(fmax(2.4 * w->span_len, 2.0 * w->car_len), 1.15 * train);
	double height = width / aspect;
	if (top - bottom > 0.72 * height) {
		height = (top - bottom) / 0.72;
		width = height * aspect;
	}
	double lo = w->x_min + width / 2.0, hi = w->x_max - width / 2.0;
	double focus = s->fix_look ? s->look_x : s->x_front - train / 2.0; /* the train's middle */
	double cx = lo > hi ? 0.5 * (w->x_min + w->x_max) : fmin(fmax(focus, lo), hi);
	double cy = top + 0.28 * height - height / 2.0;
	vec3 eye = {(float)cx, (float)cy, 300.0f}, at = {(float)cx, (float)cy, 0.0f};
	vec3 up = {0, 1, 0};
	mat4 proj, look;
	glm_lookat(eye, at, up, look);
	glm_ortho(-(float)width / 2, (float)width / 2, -(float)height / 2, (float)height / 2, 1.0f,
	          1000.0f, proj);
	glm_mat4_mul(proj, look, cam->viewproj);
	glm_vec3_copy(eye, cam->eye);
	cam->ortho = true;
	cam->elevation = true;
	cam->ground_back = -2900.0f;
	cam->haze = 0.0f;
}

/* The follow view: three-quarter perspective just ahead of the first car; a train is seen
 * whole, from as much further back as it is longer than a car. */
static void follow_camera(const struct mg_world *w, const struct mg_view_state *s,
                          struct camera *cam)
{
	float aspect = (float)mg_gfx_width(w->g) / (float)mg_gfx_height(w->g);
	double xc = car_middle(w, s);
	float k = 1.0f;
	if (w->cars > 1) {
		k = (float)(train_length(w) / w->car_len);
		xc = s->x_front - train_length(w) / 2.0;
	}
	float y = (float)(-w->exag * mg_world_settlement_at(w, xc));
	vec3 at = {(float)xc + 2.0f * k, y + 0.3f, 0.0f},
	     eye = {(float)xc + 15.0f * k, y + 7.5f * k, 27.0f * k};
	vec3 up = {0, 1, 0};
	mat4 proj, look;
	glm_lookat(eye, at, up, look);
	glm_perspective(glm_rad(38.0f), aspect, 0.5f, 3000.0f, proj);
	glm_mat4_mul(proj, look, cam->viewproj);
	glm_vec3_copy(eye, cam->eye);
	cam->ortho = false;
	cam->elevation = false;
	cam->ground_back = -3000.0f;
	cam->haze = 700.0f;
}

void mg_world_camera(const struct mg_world *w, enum mg_view view, const struct mg_view_state *s,
                     struct camera *cam)
{
	switch (view) {
	case MG_VIEW_FOLLOW: follow_camera(w, s, cam); return;
	case MG_VIEW_SPAN: span_camera(w, s, cam); return;
	case MG_VIEW_OVERVIEW: overview_camera(w, cam); return;
	case MG_VIEW_SIDE: break;
	}
	side_camera(w, s, cam);
}

bool mg_world_project(const struct mg_world *w, enum mg_view view, const struct mg_view_state *s,
                      const double p[3], double px[2])
{
	struct camera cam;
	mg_world_camera(w, view, s, &cam);
	vec4 v = {(float)p[0], (float)p[1], (float)p[2], 1.0f}, c;
	glm_mat4_mulv(cam.viewproj, v, c);
	if (c[3] <= 0.0f)
		return false;
	px[0] = (c[0] / c[3] * 0.5 + 0.5) * mg_gfx_width(w->g);
	px[1] = (0.5 - c[1] / c[3] * 0.5) * mg_gfx_height(w->g);
	return true;
}

double mg_world_scale(const struct mg_world *w, enum mg_view view, const struct mg_view_state *s,
                      const char **where)
{
	double x = s->x_front, a, b;
	*where = NULL; /* an elevation: one scale everywhere */
	switch (view) {
	case MG_VIEW_FOLLOW:
		x = car_middle(w, s);
		*where = "at the car";
		break;
	case MG_VIEW_SPAN:
		span_bounds(w, mg_world_span_framed(w, s), &a, &b);
		x = 0.5 * (a + b);
		*where = "at the span";
		break;
	case MG_VIEW_OVERVIEW: /* orthographic: one scale along the whole route */
		x = 0.5 * w->sx[w->n_spans];
		break;
	case MG_VIEW_SIDE: break;
	}
	double y = -w->exag * mg_world_settlement_at(w, x), half = 5.0;
	double p0[3] = {x - half, y, 0.0}, p1[3] = {x + half, y, 0.0}, q0[2], q1[2];
	if (!mg_world_project(w, view, s, p0, q0) || !mg_world_project(w, view, s, p1, q1))
		return 0.0;
	return hypot(q1[0] - q0[0], q1[1] - q0[1]) / (2.0 * half);
}
