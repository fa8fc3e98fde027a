/*
 * The modes view (key 6): the guideway's modes and the vehicle's.  Left, the
 * first mode shapes of the girder under the car's middle (`maglev modes`:
 * exact for a Bernoulli-Euler girder on its supports, each scaled to 1) with
 * their frequencies and names; right, the closed-loop poles of the linear
 * model (`maglev poles`), of the whole train and its couplers: each
 * oscillation's natural frequency, damping ratio and what it moves most
 * (for a train: which car, or which coupler), each real pole's rate.
 * Recomputed when the accepted scene changes.
 */
#include "app.h"
#include "canvas.h"
#include "control.h"
#include "frame.h"
#include "term.h"
#include "views.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { SHAPES = 4, MAX_POLES = MG_MAX_POLES };

/* The view's own state (tui_view_state): what it shows, for the scene it was made of. */
struct modes_state {
	bool valid;
	struct mg_scene scene;
	struct mg_girder *g;
	int gi;
	struct mg_pole poles[MAX_POLES];
	int n_poles;
	enum mg_status st;
	int scroll; /* lines of the pole list scrolled away */
};

static struct modes_state *state(struct tui *t)
{
	return tui_view_state(t, VIEW_MODES);
}

static void refresh(struct tui *t)
{
	struct modes_state *cache = state(t);
	if (cache->valid && memcmp(&cache->scene, &t->scene, sizeof t->scene) == 0)
		return;
	mg_girder_destroy(cache->g);
	cache->g = NULL;
	cache->scene = t->scene;
	cache->valid = true;
	int j = (t->scene.guideway.n_spans + 1) / 2;
	cache->gi = mg_girder_of_span(&t->scene, j);
	cache->st = MG_OK;
	if (t->scene.guideway.n_modes > 0)
		cache->g = mg_girder_create(&t->scene, cache->gi, &cache->st);
	cache->n_poles = mg_linear_size(&t->scene);
	if (cache->n_poles > MAX_POLES || mg_poles(&t->scene, cache->poles) != MG_OK)
		cache->n_poles = 0;
}

/* Girder gi's first shapes, one strip each, scaled to 1, with f_n and the shape's name. */
static void draw_shapes(struct tui *t, struct rect r)
{
	const struct modes_state *cache = state(t);
	if (!cache->g &&
	    cache->st != MG_OK) { /* in its own column, wrapped: the poles are beside */
		char why[300];
		snprintf(why, sizeof why, "the girder's modes: not computed: %s",
		         mg_status_str(cache->st));
		tui_put_wrapped(r, R_ERROR, why);
		return;
	}
	if (!cache->g) {
		term_put(r.y, r.x, r.w, R_DIM,
		         t->scene.guideway.n_modes ? "the girder's modes: not computed"
		                                   : "a rigid guideway (guideway.modes = 0)");
		return;
	}
	double x0, len;
	int first, count;
	mg_girder_extent(cache->g, &x0, &len, &first, &count);
	char spans[32];
	if (count > 1)
		snprintf(spans, sizeof spans, "spans %d-%d", first, first + count - 1);
	else
		snprintf(spans, sizeof spans, "span %d", first);
	tui_put_linef(r.y, r.x, r.w, R_HEADER, "girder %d (%s) modes, scaled to 1", cache->gi + 1,
	              spans);
	int n = mg_girder_mode_count(cache->g) < SHAPES ? mg_girder_mode_count(cache->g) : SHAPES;
	int h = (r.h - 1) / (n > 0 ? n : 1);
	for (int m = 0; m < n && h >= 2; m++) {
		struct rect s = {r.y + 1 + m * h, r.x, h, r.w};
		int p = mg_girder_parity(cache->g, m);
		term_putf(s.y, s.x, s.w, R_NORMAL, "mode %d  %.4g Hz%s", m + 1,
		          mg_girder_frequency(cache->g, m),
		          p > 0   ? "  symmetric"
		          : p < 0 ? "  antisymmetric"
		                  : "");
		struct canvas *cv = &t->canvas;
		canvas_init(cv, s.w, s.h - 1, term_utf8());
		double big = 0.0, out[3];
		for (int i = 0; i < cv->px; i++) {
			mg_girder_shape(cache->g, m, x0 + len * i / (cv->px - 1), out);
			big = fmax(big, fabs(out[0]));
		}
		int zy = (cv->py - 1) / 2;
		for (int c = 0; c < cv->w; c += 2)
			canvas_deco(cv, c, zy / (cv->braille ? 4 : 3), tui_glyph(G_ZERO), R_DIM);
		for (int j = 0; j <= count; j++) { /* the supports */
			int c = (int)lround((mg_support_x(&t->scene, first - 1 + j) - x0) / len *
			                    (cv->w - 1));
			canvas_deco(cv, c, cv->h - 1, tui_glyph(G_SUPPORT), R_REF);
		}
		int px = -1, py = 0;
		for (int i = 0; i < cv->px; i++) {
			mg_girder_shape(cache->g, m, x0 + len * i / (cv->px - 1), out);
			int y = (int)lround(zy - out[0] / (big > 0 ? big : 1) * zy);
			if (px >= 0)
				canvas_line(cv, 0, px, py, i, y);
			px = i;
			py = y;
		}
		canvas_draw(cv, s.y + 1, s.x);
	}
}

/* A train's pole in two short columns (the view is narrow): its cars ("2", "1-3") and what it
 * moves ("frame heave", "coupler 1"), the words of mg_pole_name(). */
static void train_columns(const struct mg_pole *p, char *cars, size_t nc, char *what, size_t nw)
{
	bool coupler = p->kind == MG_POLE_COUPLER;
	int first = p->first, last = coupler ? p->last + 1 : p->last; /* a coupler joins two */
	if (first == last)
		snprintf(cars, nc, "%d", first);
	else
		snprintf(cars, nc, "%d-%d", first, last);
	if (coupler && p->first == p->last)
		snprintf(what, nw, "coupler %d", p->first);
	else if (coupler)
		snprintf(what, nw, "couplers %d-%d", p->first, p->last);
	else
		snprintf(what, nw, "%s", mg_pole_kind_str(p->kind));
}

/* One pole's line: f_n and zeta of an oscillation, or a real pole's rate. */
static void pole_line(const struct mg_scene *sc, const struct mg_pole *p, int y, struct rect r)
{
	enum term_role role = p->re > 0.0 ? R_ERROR : R_NORMAL;
	bool real = p->im == 0.0;
	if (sc->train.cars > 1) {
		char cars[16], what[40];
		train_columns(p, cars, sizeof cars, what, sizeof what);
		if (real)
			term_putf(y, r.x, r.w, role, "%7.4g %5s %-5s %s", p->re,
			          p->re > 0.0 ? "GROWS" : "", cars, what);
		else
			term_putf(y, r.x, r.w, role, "%7.4g %5.2f %-5s %s", p->natural, p->damping,
			          cars, what);
	} else if (real) {
		term_putf(y, r.x, r.w, role, "%8.4g %6s  %s", p->re, p->re > 0.0 ? "GROWS" : "",
		          mg_pole_kind_str(p->kind));
	} else {
		term_putf(y, r.x, r.w, role, "%8.4g %6.3f  %s", p->natural, p->damping,
		          mg_pole_kind_str(p->kind));
	}
}

/* The pole list's lines: each oscillation (one line a pair), the real poles' heading (-1),
 * each real pole; their count. */
static int pole_lines(const struct modes_state *cache, int *line)
{
	int n = 0;
	for (int i = 0; i < cache->n_poles; i++)
		if (cache->poles[i].im > 0.0)
			line[n++] = i;
	line[n++] = -1;
	for (int i = 0; i < cache->n_poles; i++)
		if (cache->poles[i].im == 0.0)
			line[n++] = i;
	return n;
}

/* The closed-loop poles: the oscillations (f_n, zeta), then the real poles (their rates); for a
 * train, the whole train's with each pole's cars.  A list longer than the rows scrolls (j k). */
static void draw_poles(struct modes_state *cache, struct rect r)
{
	const struct mg_scene *sc = &cache->scene;
	bool train = sc->train.cars > 1;
	if (train) {
		bool coupled = sc->train.coupler_stiffness > 0.0 || sc->train.coupler_damping > 0.0;
		tui_put_linef(r.y, r.x, r.w, R_HEADER, "poles of %d %s cars", sc->train.cars,
		              coupled ? "coupled" : "uncoupled");
		term_putf(r.y + 1, r.x, r.w, R_DIM, "%7s %5s %-5s %s", "f_n Hz", "zeta", "cars",
		          "moves most");
	} else {
		term_put(r.y, r.x, r.w, R_HEADER, "vehicle and loop: closed-loop poles");
		term_putf(r.y + 1, r.x, r.w, R_DIM, "%8s %6s  %s", "f_n [Hz]", "zeta",
		          "moves most");
	}
	static int line[MAX_POLES + 1];
	int total = pole_lines(cache, line);
	struct rect list = {r.y + 2, r.x, r.h - 2, r.w};
	struct tui_list l = tui_list_fit(list, total, &cache->scroll);
	tui_list_marks(list, l, total, "line", "lines");
	for (int k = 0; k < l.shown; k++) {
		int i = line[l.first + k], y = l.y + k;
		if (i >= 0)
			pole_line(sc, &cache->poles[i], y, r);
		else if (train)
			term_putf(y, r.x, r.w, R_DIM, "%7s %5s %-5s %s", "Re 1/s", "", "",
			          "real poles");
		else
			term_putf(y, r.x, r.w, R_DIM, "%8s %6s  %s", "Re [1/s]", "", "real poles");
	}
}

static void modes_draw(struct tui *t, struct rect r)
{
	refresh(t);
	int lw = r.w * 11 / 20;
	draw_shapes(t, (struct rect){r.y, r.x, r.h, lw - 1});
	draw_poles(state(t), (struct rect){r.y, r.x + lw + 1, r.h, r.w - lw - 1});
}

static bool modes_key(struct tui *t, int key)
{
	return tui_scroll_key(&state(t)->scroll, key, 10);
}

static void modes_finish(struct tui *t)
{
	mg_girder_destroy(state(t)->g);
}

const struct view_ops view_modes = {
    .name = "modes",
    .state_size = sizeof(struct modes_state),
    .keys = "j k Up Down scroll the poles; PgUp PgDn a page",
    .draw = modes_draw,
    .key = modes_key,
    .finish = modes_finish,
};
