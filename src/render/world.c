/* The 3D picture of a run (world.h). */
#include "world_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
struct mg_rgba mg_gap_color(double r)
{
	/* contact, half, h0, 1.5 h0, 2 h0 */
	static const float stops[5][3] = {{0.86f, 0.08f, 0.08f},
	                                  {0.97f, 0.70f, 0.10f},
	                                  {0.20f, 0.78f, 0.32f},
	                                  {0.15f, 0.62f, 0.85f},
	                                  {0.18f, 0.30f, 0.92f}};
	double t = fmin(fmax(r, 0.0), 2.0) * 2.0;
	int i = (int)t;
	if (i >= 4)
		i = 3;
	float f = (float)(t - i);
	struct mg_rgba c;
	c.r = stops[i][0] + f * (stops[i + 1][0] - stops[i][0]);
	c.g = stops[i][1] + f * (stops[i + 1][1] - stops[i][1]);
	c.b = stops[i][2] + f * (stops[i + 1][2] - stops[i][2]);
	c.a = 1.0f;
	return c;
}

struct mg_rgba mg_gap_use_color(double use)
{
	/* the criterion's use (M-9.7): 25 % and below (a gap of 2 h0 on the default's 0.5 h0
	 * limit), 50 % (h0 there), 60 %, 80 %, and 100 %, the limit, and over: the colour
	 * changes most between h0 and the limit, where a run uses its margin */
	static const double at[5] = {0.25, 0.50, 0.60, 0.80, 1.00};
	static const float stops[5][3] = {{0.18f, 0.30f, 0.92f},
	                                  {0.20f, 0.78f, 0.32f},
	                                  {0.93f, 0.84f, 0.12f},
	                                  {0.97f, 0.52f, 0.08f},
	                                  {0.86f, 0.08f, 0.08f}};
	double u = isnan(use) ? 1.0 : fmin(fmax(use, at[0]), at[4]);
	int i = 0;
	while (i < 3 && u > at[i + 1])
		i++;
	float f = (float)((u - at[i]) / (at[i + 1] - at[i]));
	struct mg_rgba c;
	c.r = stops[i][0] + f * (stops[i + 1][0] - stops[i][0]);
	c.g = stops[i][1] + f * (stops[i + 1][1] - stops[i][1]);
	c.b = stops[i][2] + f * (stops[i + 1][2] - stops[i][2]);
	c.a = 1.0f;
	return c;
}

struct mg_rgba mg_collar_color(bool clamped)
{
	return clamped ? (struct mg_rgba){0.40f, 0.18f, 0.45f, 1}  /* purple */
	               : (struct mg_rgba){0.90f, 0.58f, 0.12f, 1}; /* the springs' orange */
}

double mg_gap_limit(const struct mg_scene *scene)
{
	double share = scene->criteria.gap_min; /* of h0; NAN: none (params.def) */
	return share > 0.0 && isfinite(share) ? share * scene->vehicle.gap : NAN;
}

/* Magnet k's colour at gap h (m): by the gap criterion's use, or by h / h0 without one. */
static struct mg_rgba magnet_color(const struct mg_world *w, double h)
{
	if (!w->magnets)
		return (struct mg_rgba){0.55f, 0.57f, 0.60f, 1};
	if (!isfinite(w->gap_limit))
		return mg_gap_color(h / w->h0);
	return mg_gap_use_color(h > 0.0 ? w->gap_limit / h : INFINITY);
}

/* ---- mesh building (set-up only) ---- */

static bool push(struct builder *b, const float p[3], const float n[3], const float c[3])
{
	if (b->n == b->cap) {
		int cap = b->cap ? 2 * b->cap : 1024;
		float *v = realloc(b->v, (size_t)cap * 9 * sizeof *v);
		if (!v)
			return false;
		b->v = v;
		b->cap = cap;
	}
	float *v = b->v + (size_t)b->n * 9;
	memcpy(v, p, 3 * sizeof *v);
	memcpy(v + 3, n, 3 * sizeof *v);
	memcpy(v + 6, c, 3 * sizeof *v);
	b->n++;
	return true;
}

/* A triangle facing n (its winding is made counter-clockwise seen from n). */
static bool tri(struct builder *b, const float *p0, const float *p1, const float *p2,
                const float n[3], const float c[3])
{
	float e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
	float e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
	float x[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
	              e1[0] * e2[1] - e1[1] * e2[0]};
	if (x[0] * n[0] + x[1] * n[1] + x[2] * n[2] < 0.0f) {
		const float *t = p1;
		p1 = p2;
		p2 = t;
	}
	return push(b, p0, n, c) && push(b, p1, n, c) && push(b, p2, n, c);
}

static bool quad4(struct builder *b, const float *a, const float *p, const float *c, const float *d,
                  const float n[3], const float col[3])
{
	return tri(b, a, p, c, n, col) && tri(b, a, c, d, n, col);
}

static bool upload(struct mg_world *w, struct builder *b, struct mesh *m)
{
	const struct mg_gl *gl = w->gl;
	gl->GenVertexArrays(1, &m->vao);
	gl->GenBuffers(1, &m->vbo);
	gl->BindVertexArray(m->vao);
	gl->BindBuffer(GL_ARRAY_BUFFER, m->vbo);
	gl->BufferData(GL_ARRAY_BUFFER, (long)((size_t)b->n * 9 * sizeof(float)), b->v,
	               GL_STATIC_DRAW);
	for (int i = 0; i < 3; i++) {
		gl->VertexAttribPointer((unsigned)i, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float),
		                        (void *)(i * 3 * sizeof(float)));
		gl->EnableVertexAttribArray((unsigned)i);
	}
	gl->BindVertexArray(0);
	m->n = b->n;
	free(b->v);
	*b = (struct builder){0};
	return gl->GetError() == GL_NO_ERROR;
}

/* A span's girder from 0 to 1 in NX segments (the shader places it and bends it). */
static bool build_girder(struct builder *b)
{
	/* the cross-section, counter-clockwise in (z, y), deck top at y = 0 */
	const float sec[8][2] = {{-DECK_HALF, 0.0f},
	                         {-DECK_HALF, -LIP_DEPTH},
	                         {-WEB_TOP_HALF, -0.55f},
	                         {-WEB_BOT_HALF, -GIRDER_DEPTH},
	                         {WEB_BOT_HALF, -GIRDER_DEPTH},
	                         {WEB_TOP_HALF, -0.55f},
	                         {DECK_HALF, -LIP_DEPTH},
	                         {DECK_HALF, 0.0f}};
	const float concrete[3] = {0.80f, 0.79f, 0.76f}, stator[3] = {0.30f, 0.32f, 0.37f},
	            deck[3] = {0.64f, 0.64f, 0.63f};
	float x0 = 0.0f, x1 = 1.0f;
	for (int e = 0; e < 8; e++) {
		const float *a = sec[e], *c = sec[(e + 1) % 8];
		float dz = c[0] - a[0], dy = c[1] - a[1], len = sqrtf(dz * dz + dy * dy);
		float n[3] = {0.0f, -dz / len, dy / len};
		const float *col = e == 7                                   ? deck
		                   : (e == 0 || e == 1 || e == 5 || e == 6) ? stator
		                                                            : concrete;
		for (int i = 0; i < NX; i++) {
			float xa = x0 + (x1 - x0) * (float)i / NX,
			      xb = x0 + (x1 - x0) * (float)(i + 1) / NX;
			float p0[3] = {xa, a[1], a[0]}, p1[3] = {xb, a[1], a[0]};
			float p2[3] = {xb, c[1], c[0]}, p3[3] = {xa, c[1], c[0]};
			if (!quad4(b, p0, p1, p2, p3, n, col))
				return false;
		}
	}
	/* end caps: a convex hexagon (deck and lips) and a trapezoid (webs) */
	const int top[6] = {0, 1, 2, 5, 6, 7}, web[4] = {2, 3, 4, 5};
	for (int end = 0; end < 2; end++) {
		float x = end ? x1 : x0;
		float n[3] = {end ? 1.0f : -1.0f, 0.0f, 0.0f};
		for (int i = 1; i + 1 < 6; i++) {
			float p0[3] = {x, sec[top[0]][1], sec[top[0]][0]};
			float p1[3] = {x, sec[top[i]][1], sec[top[i]][0]};
			float p2[3] = {x, sec[top[i + 1]][1], sec[top[i + 1]][0]};
			if (!tri(b, p0, p1, p2, n, concrete))
				return false;
		}
		for (int i = 1; i + 1 < 4; i++) {
			float p0[3] = {x, sec[web[0]][1], sec[web[0]][0]};
			float p1[3] = {x, sec[web[i]][1], sec[web[i]][0]};
			float p2[3] = {x, sec[web[i + 1]][1], sec[web[i + 1]][0]};
			if (!tri(b, p0, p1, p2, n, concrete))
				return false;
		}
	}
	return true;
}

/* The unit cube [-0.5, 0.5]^3, white. */
static bool build_box(struct builder *b)
{
	const float white[3] = {1, 1, 1};
	for (int axis = 0; axis < 3; axis++)
		for (int sgn = -1; sgn <= 1; sgn += 2) {
			float n[3] = {0, 0, 0};
			n[axis] = (float)sgn;
			int u = (axis + 1) % 3, v = (axis + 2) % 3;
			float p[4][3];
			const float cu[4] = {-0.5f, 0.5f, 0.5f, -0.5f},
			            cv[4] = {-0.5f, -0.5f, 0.5f, 0.5f};
			for (int i = 0; i < 4; i++) {
				p[i][axis] = 0.5f * (float)sgn;
				p[i][u] = cu[i];
				p[i][v] = cv[i];
			}
			if (!quad4(b, p[0], p[1], p[2], p[3], n, white))
				return false;
		}
	return true;
}

/* The car body: a side profile with rounded noses, extruded across. */
static bool build_body(struct builder *b, double length)
{
	float h = (float)length / 2.0f, y0 = BODY_BOTTOM, y1 = BODY_BOTTOM + BODY_HEIGHT;
	const float prof[][2] = {{-h + 1.6f, y0},         {h - 1.6f, y0},
	                         {h - 0.15f, y0 + 0.55f}, {h, y0 + 1.1f},
	                         {h - 0.6f, y0 + 2.3f},   {h - 2.6f, y1},
	                         {-h + 2.6f, y1},         {-h + 0.6f, y0 + 2.3f},
	                         {-h, y0 + 1.1f},         {-h + 0.15f, y0 + 0.55f}};
	const int np = (int)(sizeof prof / sizeof prof[0]);
	const float white[3] = {0.93f, 0.94f, 0.96f};
	for (int s = -1; s <= 1; s += 2) {
		float n[3] = {0, 0, (float)s};
		for (int i = 1; i + 1 < np; i++) {
			float p0[3] = {prof[0][0], prof[0][1], s * BODY_HALF};
			float p1[3] = {prof[i][0], prof[i][1], s * BODY_HALF};
			float p2[3] = {prof[i + 1][0], prof[i + 1][1], s * BODY_HALF};
			if (!tri(b, p0, p1, p2, n, white))
				return false;
		}
	}
	for (int i = 0; i < np; i++) {
		const float *a = prof[i], *c = prof[(i + 1) % np];
		float dx = c[0] - a[0], dy = c[1] - a[1], len = sqrtf(dx * dx + dy * dy);
		float n[3] = {dy / len, -dx / len, 0};
		float p0[3] = {a[0], a[1], -BODY_HALF}, p1[3] = {c[0], c[1], -BODY_HALF};
		float p2[3] = {c[0], c[1], BODY_HALF}, p3[3] = {a[0], a[1], BODY_HALF};
		if (!quad4(b, p0, p1, p2, p3, n, white))
			return false;
	}
	return true;
}

/* The drawn extent of span j (0-based): from x0 over len, joints left open at girder ends. */
void mg_world_sample_x(const struct mg_world *w, int j, double *x)
{
	double x0, len;
	mg_world_span_extent(w, j, &x0, &len);
	for (int i = 0; i <= NX; i++)
		x[i] = x0 + len * i / NX;
}

size_t mg_world_profile_size(const struct mg_world *w)
{
	return (size_t)w->n_spans * PROFILE;
}

void mg_world_profile(const struct mg_world *w, const struct mg_sim *sim, float *profile)
{
	double x[NX + 1];
	for (int j = 0; j < w->n_spans; j++) {
		mg_world_sample_x(w, j, x);
		float *p = profile + (size_t)j * PROFILE;
		for (int i = 0; i <= NX; i++) {
			double u, ux;
			mg_sim_deflection(sim, x[i], &u, &ux);
			p[2 * i] = (float)u;
			p[2 * i + 1] = (float)ux;
		}
	}
}

/* The static line of the settled supports along every span (the girders' own, M-6.6). */
static bool static_profiles(struct mg_world *w, const struct mg_scene *scene)
{
	struct mg_scene flat = *scene;
	flat.guideway.n_modes = 0; /* the static line alone: no modes to find */
	w->static_profile = calloc(mg_world_profile_size(w), sizeof(float));
	if (!w->static_profile)
		return false;
	double x[NX + 1];
	for (int gi = 0; gi < mg_girder_count(scene); gi++) {
		enum mg_status st;
		struct mg_girder *g = mg_girder_create(&flat, gi, &st);
		if (!g)
			return false;
		int first, count;
		mg_girder_extent(g, NULL, NULL, &first, &count);
		for (int j = first - 1; j < first - 1 + count; j++) {
			mg_world_sample_x(w, j, x);
			float *p = w->static_profile + (size_t)j * PROFILE;
			for (int i = 0; i <= NX; i++) {
				double out[3];
				mg_girder_static(g, x[i], out);
				p[2 * i] = (float)out[0];
				p[2 * i + 1] = (float)out[1];
			}
		}
		mg_girder_destroy(g);
	}
	return true;
}

/* The route: supports, their settlements and springs, where the girders meet. */
static void route_of(struct mg_world *w, const struct mg_scene *scene)
{
	int first, count;
	for (int j = 0; j <= w->n_spans; j++) {
		w->sx[j] = mg_support_x(scene, j);
		w->settle[j] = mg_support_settlement(scene, j);
		w->elastic[j] = !isinf(mg_support_stiffness(scene, j));
		w->joint[j] = false;
		double kr = mg_support_rotation(scene, j); /* M-6.5b */
		w->rotation[j] = isinf(kr)  ? MG_BEARING_CLAMPED
		                 : kr > 0.0 ? MG_BEARING_RESTRAINED
		                            : MG_BEARING_PINNED;
	}
	for (int gi = 0; gi < mg_girder_count(scene); gi++) {
		mg_girder_spans(scene, gi, &first, &count);
		w->joint[first - 1] = w->joint[first - 1 + count] = true;
	}
}

struct mg_world *mg_world_create(struct mg_gfx *g, const struct mg_scene *scene, double exag,
                                 char *err, size_t errlen)
{
	struct mg_world *w = calloc(1, sizeof *w);
	struct builder b = {0};
	if (!w)
		goto nomem;
	w->g = g;
	w->gl = mg_gfx_gl(g);
	w->prog = mg_gfx_mesh_program(g);
	w->n_spans = scene->guideway.n_spans;
	w->n_magnets = scene->vehicle.n_magnets;
	w->span_len = mg_span_length_of(scene, 1);
	w->car_len = scene->vehicle.length;
	w->car_pitch = scene->vehicle.length + scene->train.car_gap;
	w->h0 = scene->vehicle.gap;
	w->gap_limit = mg_gap_limit(scene);
	w->magnets = (mg_model_has(scene) & MG_HAS_MAGNETS) != 0;
	w->exag = exag;
	w->gap_drawn = exag * w->h0;
	route_of(w, scene);
	double s_max = 0.0;
	for (int j = 0; j <= w->n_spans; j++)
		s_max = fmax(s_max, w->settle[j]);
	struct mg_derived d;
	mg_derive(scene, &d);
	w->cars = d.cars; /* C >= 1 */
	for (int k = 0; k < w->n_magnets; k++)
		w->chi[k] = d.chi[k];
	w->pier_height = fmax(8.0, exag * s_max + 4.0);
	w->ground_y = -(GIRDER_DEPTH + BEARING) - w->pier_height;
	w->approach = scene->run.approach;
	w->x_min = -w->approach - d.train_length - 0.3 * w->span_len;
	w->x_max = d.route + d.train_length + 0.3 * w->span_len;
	if (!static_profiles(w, scene))
		goto nomem;
	if (!build_girder(&b) || !upload(w, &b, &w->girder))
		goto nomem;
	if (!build_box(&b) || !upload(w, &b, &w->box))
		goto nomem;
	if (!build_body(&b, w->car_len) || !upload(w, &b, &w->body))
		goto nomem;
	return w;
nomem:
	free(b.v);
	snprintf(err, errlen, "cannot build the scene's meshes (out of memory or OpenGL error)");
	mg_world_destroy(w);
	return NULL;
}

void mg_world_destroy(struct mg_world *w)
{
	if (!w)
		return;
	struct mesh *m[] = {&w->girder, &w->box, &w->body};
	for (size_t i = 0; i < sizeof m / sizeof m[0]; i++) {
		if (m[i]->vbo)
			w->gl->DeleteBuffers(1, &m[i]->vbo);
		if (m[i]->vao)
			w->gl->DeleteVertexArrays(1, &m[i]->vao);
	}
	free(w->static_profile);
	free(w);
}

double mg_world_deck_y(const struct mg_world *w, double x)
{
	return -w->exag * mg_world_settlement_at(w, x);
}

double mg_world_girder_bottom(const struct mg_world *w, double x)
{
	return -w->exag * mg_world_settlement_at(w, x) - GIRDER_DEPTH;
}

double mg_world_ground_y(const struct mg_world *w)
{
	return w->ground_y;
}

/* ---- drawing ---- */

static void draw_mesh(struct mg_world *w, const struct mesh *m, mat4 model, const float tint[3])
{
	const struct mg_gl *gl = w->gl;
	gl->UniformMatrix4fv(w->prog->model, 1, GL_FALSE, (const float *)model);
	gl->Uniform3f(w->prog->tint, tint[0], tint[1], tint[2]);
	gl->BindVertexArray(m->vao);
	gl->DrawArrays(GL_TRIANGLES, 0, m->n);
}

/* A box of size (sx, sy, sz) centred at c in the frame `base`. */
static void draw_box(struct mg_world *w, mat4 base, const float c[3], const float size[3],
                     const float tint[3])
{
	mat4 m;
	glm_mat4_copy(base, m);
	glm_translate(m, (float *)c);
	glm_scale(m, (float *)size);
	draw_mesh(w, &w->box, m, tint);
}

/* Car c's levitation frame and body as model matrices. */
static void vehicle_frames(const struct mg_world *w, const struct mg_view_state *s, int c,
                           mat4 frame, mat4 body)
{
	const struct mg_view_car *car = &s->car[c];
	float xc = (float)(s->x_front - c * w->car_pitch - w->car_len / 2.0);
	vec3 axis = {0, 0, 1};
	glm_mat4_identity(frame);
	glm_translate(frame, (vec3){xc, (float)(w->exag * car->frame_heave), 0.0f});
	glm_rotate(frame, (float)(w->exag * car->frame_pitch), axis);
	glm_mat4_identity(body);
	glm_translate(body, (vec3){xc, (float)(w->exag * car->body_heave), 0.0f});
	glm_rotate(body, (float)(w->exag * car->body_pitch), axis);
}

void mg_world_car_box(const struct mg_world *w, const struct mg_view_state *s, int c, double lo[3],
                      double hi[3])
{
	mat4 frame, body;
	vehicle_frames(w, s, c, frame, body);
	float h = (float)w->car_len / 2.0f;
	for (int i = 0; i < 3; i++) {
		lo[i] = INFINITY;
		hi[i] = -INFINITY;
	}
	for (int k = 0; k < 8; k++) { /* the body's bounding box in its own frame, moved */
		vec4 p = {k & 1 ? h : -h, k & 2 ? BODY_BOTTOM + BODY_HEIGHT : BODY_BOTTOM,
		          k & 4 ? BODY_HALF : -BODY_HALF, 1.0f},
		     q;
		glm_mat4_mulv(body, p, q);
		for (int i = 0; i < 3; i++) {
			lo[i] = fmin(lo[i], q[i]);
			hi[i] = fmax(hi[i], q[i]);
		}
	}
}

static float magnet_length(const struct mg_world *w)
{
	return (float)fmin(0.8 * w->car_len / (w->n_magnets - 1), 3.0);
}

static float magnet_centre_y(const struct mg_world *w)
{
	return (float)(-LIP_DEPTH - w->gap_drawn - MAGNET_H / 2.0);
}

void mg_world_magnet_point(const struct mg_world *w, const struct mg_view_state *s, int k,
                           double p[3])
{
	mat4 frame, body;
	vehicle_frames(w, s, k / w->n_magnets, frame, body);
	vec4 local = {(float)w->chi[k % w->n_magnets], magnet_centre_y(w),
	              MAGNET_Z + MAGNET_W / 2.0f, 1.0f},
	     out;
	glm_mat4_mulv(frame, local, out);
	p[0] = out[0], p[1] = out[1], p[2] = out[2];
}

/* A girder from x0 over len, bent by profile (PROFILE floats). */
static void draw_girder(struct mg_world *w, double x0, double len, const float *profile)
{
	const struct mg_gl *gl = w->gl;
	const struct mg_mesh_program *pr = w->prog;
	const float white[3] = {1, 1, 1};
	gl->Uniform1f(pr->x0, 0.0f);
	gl->Uniform1f(pr->len, (float)len);
	gl->Uniform1fv(pr->profile, PROFILE, profile);
	mat4 m;
	glm_translate_make(m, (vec3){(float)x0, 0.0f, 0.0f});
	draw_mesh(w, &w->girder, m, white);
}

/* The girders: the route's spans by the profile, rigid ones beyond it at the end levels,
 * n_app[0] before the route and n_app[1] after it. */
static void draw_girders(struct mg_world *w, const struct mg_view_state *s, const int n_app[2])
{
	w->gl->Uniform1f(w->prog->exag, (float)w->exag);
	w->gl->Uniform1i(w->prog->deflect, 1);
	for (int j = 0; j < w->n_spans; j++) {
		double x0, len;
		mg_world_span_extent(w, j, &x0, &len);
		const float *p =
		    (s->profile ? s->profile : w->static_profile) + (size_t)j * PROFILE;
		draw_girder(w, x0, len, p);
	}
	double L = w->span_len, route = w->sx[w->n_spans];
	for (int side = 0; side < 2; side++) {
		float level = (float)w->settle[side ? w->n_spans : 0];
		for (int i = 0; i <= NX; i++) {
			w->level[2 * i] = level;
			w->level[2 * i + 1] = 0.0f;
		}
		for (int k = 0; k < n_app[side]; k++) {
			double x0 = side ? route + k * L : -(k + 1) * L;
			draw_girder(w, x0 + JOINT, L - 2 * JOINT, w->level);
		}
	}
	w->gl->Uniform1i(w->prog->deflect, 0);
}

/*
 * A bearing at x under a girder end (or middle) whose deflection there is u, on a
 * pier cap settled by s: rigid, a pad; elastic, a spring that the girder compresses
 * (drawn length BEARING + exag (s - u)).
 */
static void draw_bearing(struct mg_world *w, float x, double s, double u, bool elastic)
{
	mat4 id;
	glm_mat4_identity(id);
	const float pad[3] = {0.25f, 0.25f, 0.27f}, spring[3] = {0.90f, 0.58f, 0.12f};
	float cap_top = (float)(-w->exag * s) - GIRDER_DEPTH - BEARING;
	float h = elastic ? fmaxf((float)(BEARING + w->exag * (s - u)), 0.03f) : BEARING;
	float c[3] = {x, cap_top + h / 2, 0}, size[3] = {elastic ? 0.35f : 0.5f, h, 1.4f};
	draw_box(w, id, c, size, elastic ? spring : pad);
}

/* The girder's deflection (m, down) at its end (end = 1) or start (end = 0) of span j. */
static double span_end_u(const struct mg_world *w, const struct mg_view_state *s, int j, int end)
{
	const float *p = (s->profile ? s->profile : w->static_profile) + (size_t)j * PROFILE;
	return p[end ? 2 * NX : 0];
}

/*
 * The joint at a pier x where two girders end, their decks drawn at y_left and y_right:
 * a dark expansion joint in the gap between them, as deep as the girders, so that the
 * gap reads as a joint and not as a slit of sky.  It reaches a little into both girder
 * ends (hidden there), so no hairline is left at its edges.
 */
static void draw_joint(struct mg_world *w, float x, double y_left, double y_right)
{
	mat4 id;
	glm_mat4_identity(id);
	const float tint[3] = {0.20f, 0.21f, 0.23f};
	float top = (float)fmin(y_left, y_right) - 0.02f;
	float bottom = (float)fmax(y_left, y_right) - GIRDER_DEPTH + 0.02f;
	float wx = 2.0f * JOINT + 0.04f;
	float deck_c[3] = {x, top - LIP_DEPTH / 2, 0},
	      deck_s[3] = {wx, LIP_DEPTH, 2 * DECK_HALF - 0.04f};
	draw_box(w, id, deck_c, deck_s, tint);
	float web_h = top - LIP_DEPTH - bottom;
	if (web_h > 0.0f) {
		float web_c[3] = {x, bottom + web_h / 2, 0},
		      web_s[3] = {wx, web_h, 2 * WEB_BOT_HALF};
		draw_box(w, id, web_c, web_s, tint);
	}
}

/*
 * A girder end held against rotation at a support: a collar round its webs below the
 * lips, from x0 to x1 along the route, moving with the end's deck at y_deck: over the
 * whole web's depth in purple for a clamped end, over its lower half in the springs'
 * colour for a restrained one (a pinned end has the pad alone).
 */
static void draw_collar(struct mg_world *w, enum mg_bearing_kind kind, float x0, float x1,
                        double y_deck)
{
	if (kind == MG_BEARING_PINNED)
		return;
	mat4 id;
	glm_mat4_identity(id);
	struct mg_rgba c4 = mg_collar_color(kind == MG_BEARING_CLAMPED);
	const float tint[3] = {c4.r, c4.g, c4.b};
	float bottom = (float)y_deck - GIRDER_DEPTH - 0.05f, top = (float)y_deck - 0.55f;
	if (kind == MG_BEARING_RESTRAINED)
		top = (float)y_deck - 0.5f * (0.55f + GIRDER_DEPTH);
	float c[3] = {0.5f * (x0 + x1), 0.5f * (bottom + top), 0.0f},
	      size[3] = {x1 - x0, top - bottom, 2.0f * (WEB_TOP_HALF + 0.05f)};
	draw_box(w, id, c, size, tint);
}

/* The collars of the girder ends on support j at x (none beyond the route): one for each
 * end that meets the joint there, one over a continuous girder's inner support. */
static void draw_collars(struct mg_world *w, int j, float x, double u_left, double u_right)
{
	int N = w->n_spans;
	if (j < 0 || j > N || w->rotation[j] == MG_BEARING_PINNED)
		return;
	enum mg_bearing_kind kind = w->rotation[j];
	const float reach = 0.9f; /* m, along the girder from its end */
	if (!w->joint[j]) {
		draw_collar(w, kind, x - reach, x + reach, -w->exag * u_right);
		return;
	}
	if (j > 0)
		draw_collar(w, kind, x - JOINT - reach, x - JOINT, -w->exag * u_left);
	if (j < N)
		draw_collar(w, kind, x + JOINT, x + JOINT + reach, -w->exag * u_right);
}

/* Pier j (0..n_spans on the route, beyond it the approach's and departure's): its cap,
 * the bearings under the girder ends on it, the joint between them, and its column down
 * to the ground. */
static void draw_pier(struct mg_world *w, const struct mg_view_state *s, int j)
{
	mat4 id;
	glm_mat4_identity(id);
	const float pier_tint[3] = {0.70f, 0.68f, 0.64f}, cap_tint[3] = {0.74f, 0.72f, 0.68f};
	double L = w->span_len, route = w->sx[w->n_spans];
	int N = w->n_spans;
	bool on = j >= 0 && j <= N;
	double sj = j < 0 ? w->settle[0] : j > N ? w->settle[N] : w->settle[j];
	float x = (float)(j < 0 ? j * L : j > N ? route + (j - N) * L : w->sx[j]);
	float top = (float)(-w->exag * sj) - GIRDER_DEPTH - BEARING;
	float cap_c[3] = {x, top - CAP_DEPTH / 2, 0}, cap_s[3] = {2.0f, CAP_DEPTH, 3.4f};
	draw_box(w, id, cap_c, cap_s, cap_tint);
	/* the deflections (m, down) of the girder ends left and right of the pier */
	double u_left = on && j > 0 ? span_end_u(w, s, j - 1, 1) : sj;
	double u_right = on && j < N ? span_end_u(w, s, j, 0) : sj;
	if (!on) {
		draw_bearing(w, x, sj, sj, false);
	} else if (w->joint[j] && j > 0 && j < N) { /* two girder ends */
		draw_bearing(w, x - 0.35f, sj, u_left, w->elastic[j]);
		draw_bearing(w, x + 0.35f, sj, u_right, w->elastic[j]);
	} else {
		draw_bearing(w, x, sj, j < N ? u_right : u_left, w->elastic[j]);
	}
	if (!on || w->joint[j])
		draw_joint(w, x, -w->exag * u_left, -w->exag * u_right);
	draw_collars(w, j, x, u_left, u_right);
	float col_top = top - CAP_DEPTH, col_h = col_top - (float)w->ground_y;
	if (col_h > 0.0f) {
		float c[3] = {x, (float)w->ground_y + col_h / 2, 0}, sz[3] = {1.5f, col_h, 1.8f};
		draw_box(w, id, c, sz, pier_tint);
	}
}

static void draw_guideway(struct mg_world *w, const struct mg_view_state *s,
                          const struct camera *cam)
{
	bool elevation = cam->elevation;
	/* the train's length beyond each end, and the approach it starts on (run.approach) */
	double reach = (w->cars - 1) * w->car_pitch + w->car_len + 0.3 * w->span_len;
	int n_app[2] = {(int)ceil((w->approach + reach) / w->span_len),
	                (int)ceil(reach / w->span_len)};
	draw_girders(w, s, n_app);
	for (int j = -n_app[0]; j <= w->n_spans + n_app[1]; j++)
		draw_pier(w, s, j);
	/* ground: in the elevation a slab whose front face is the earth band; seen in
	 * perspective, a plain that reaches past the camera, so no edge of it shows */
	mat4 id;
	glm_mat4_identity(id);
	const float ground_tint[3] = {0.56f, 0.66f, 0.42f};
	float gx = (float)(0.5 * (w->x_min + w->x_max)),
	      gw = (float)(w->x_max - w->x_min) + 4000.0f;
	float front = elevation ? 100.0f : 3000.0f, back = cam->ground_back;
	float gz = 0.5f * (front + back), gd = front - back;
	float gc[3] = {gx, (float)w->ground_y - 30.0f, gz}, gs[3] = {gw, 60.0f, gd};
	draw_box(w, id, gc, gs, ground_tint);
	if (!elevation) {
		/* a gravel strip along the route that the piers stand on: in perspective a
		 * plain of one colour gives no clue where a pier meets it */
		const float strip_tint[3] = {0.50f, 0.46f, 0.38f};
		float sc[3] = {gx, (float)w->ground_y + 0.01f, 0}, ss[3] = {gw, 0.04f, 6.0f};
		draw_box(w, id, sc, ss, strip_tint);
	}
}

/* Car c: its frame with the magnets (coloured by their gaps), suspension and body. */
static void draw_car(struct mg_world *w, const struct mg_view_state *s, int c)
{
	mat4 frame, body;
	vehicle_frames(w, s, c, frame, body);
	const double *gap = s->gap + (size_t)c * w->n_magnets;
	const float frame_tint[3] = {0.28f, 0.33f, 0.42f}, spring_tint[3] = {0.90f, 0.58f, 0.12f};
	const float window_tint[3] = {0.13f, 0.18f, 0.27f}, stripe_tint[3] = {0.10f, 0.36f, 0.72f};
	float half = (float)w->car_len / 2.0f, ml = magnet_length(w);
	float mag_y = magnet_centre_y(w), bar_y = mag_y - MAGNET_H / 2 - BAR_H / 2;
	float bar_bottom = bar_y - BAR_H / 2;
	for (int side = -1; side <= 1; side += 2) {
		float z = side * MAGNET_Z;
		for (int k = 0; k < w->n_magnets; k++) {
			struct mg_rgba col = magnet_color(w, gap[k]);
			const float tint[3] = {col.r, col.g, col.b};
			float mc[3] = {(float)w->chi[k], mag_y, z},
			      ms[3] = {ml, MAGNET_H, MAGNET_W};
			draw_box(w, frame, mc, ms, tint);
		}
		float bc[3] = {0, bar_y, z}, bs[3] = {2 * half + ml, BAR_H, MAGNET_W + 0.1f};
		draw_box(w, frame, bc, bs, frame_tint);
		for (int k = 0; k + 1 < w->n_magnets; k++) {
			float xa = (float)(0.5 * (w->chi[k] + w->chi[k + 1]));
			float ac[3] = {xa, 0.5f * (ARM_TOP + bar_bottom), side * ARM_Z};
			float as[3] = {0.45f, ARM_TOP - bar_bottom, 0.16f};
			draw_box(w, frame, ac, as, frame_tint);
			/* the secondary suspension, stretched between the two bodies */
			vec4 lo_l = {xa, ARM_TOP, side * ARM_Z, 1},
			     hi_l = {xa, BODY_BOTTOM, side * ARM_Z, 1};
			vec4 lo, hi;
			glm_mat4_mulv(frame, lo_l, lo);
			glm_mat4_mulv(body, hi_l, hi);
			mat4 id;
			glm_mat4_identity(id);
			float len = fmaxf(hi[1] - lo[1], 0.02f);
			float sc[3] = {0.5f * (lo[0] + hi[0]), 0.5f * (lo[1] + hi[1]), lo[2]};
			float ss[3] = {0.22f, len, 0.22f};
			draw_box(w, id, sc, ss, spring_tint);
		}
	}
	const float white[3] = {1, 1, 1};
	draw_mesh(w, &w->body, body, white);
	for (int side = -1; side <= 1; side += 2) {
		float z = side * (BODY_HALF + 0.02f);
		float wc[3] = {0, BODY_BOTTOM + 2.05f, z}, ws[3] = {2 * half - 5.0f, 0.75f, 0.04f};
		draw_box(w, body, wc, ws, window_tint);
		float sc[3] = {0, BODY_BOTTOM + 0.75f, z}, ss[3] = {2 * half - 2.6f, 0.22f, 0.04f};
		draw_box(w, body, sc, ss, stripe_tint);
	}
}

void mg_world_draw(struct mg_world *w, enum mg_view view, const struct mg_view_state *s)
{
	struct mg_gfx *g = w->g;
	const struct mg_gl *gl = w->gl;
	float wpx = (float)mg_gfx_width(g), hpx = (float)mg_gfx_height(g);
	const struct mg_rgba zenith = {0.36f, 0.56f, 0.82f, 1}, horizon = {0.80f, 0.87f, 0.93f, 1};
	mg_ui_gradient(g, 0, 0, wpx, hpx, zenith, horizon, false);
	mg_ui_flush(g);

	struct camera cam;
	mg_world_camera(w, view, s, &cam);
	const struct mg_mesh_program *pr = w->prog;
	gl->Enable(GL_DEPTH_TEST);
	gl->DepthFunc(GL_LESS);
	gl->Enable(GL_CULL_FACE);
	gl->CullFace(GL_BACK);
	gl->FrontFace(GL_CCW);
	gl->UseProgram(pr->id);
	gl->UniformMatrix4fv(pr->viewproj, 1, GL_FALSE, (const float *)cam.viewproj);
	gl->Uniform3f(pr->eye, cam.eye[0], cam.eye[1], cam.eye[2]);
	vec3 sun = {-0.30f, 0.70f, 0.65f};
	glm_vec3_normalize(sun);
	gl->Uniform3f(pr->sun, sun[0], sun[1], sun[2]);
	gl->Uniform3f(pr->haze_color, horizon.r, horizon.g, horizon.b);
	gl->Uniform1f(pr->haze_dist, cam.haze);
	gl->Uniform1i(pr->deflect, 0);
	draw_guideway(w, s, &cam);
	for (int c = 0; c < (s->cars > 0 ? s->cars : 1) && c < w->cars; c++)
		draw_car(w, s, c);
	gl->BindVertexArray(0);
	gl->Disable(GL_DEPTH_TEST);
	gl->Disable(GL_CULL_FACE);
}
