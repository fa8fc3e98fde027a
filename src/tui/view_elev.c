/*
 * The elevation view (key 4): the crossing as a braille side view, the
 * girders bent by the run's deflection (static line and modes), the piers
 * lowered by their settlement (an elastic bearing's compression shows as the
 * space between the pier and the girder's end), each car's frame and body
 * heaving and pitching, the magnets marked by their gap.  Two vertical
 * scales, fixed for the run before it starts (docs/model.md sec. 10c): the
 * settled line U (the piers' settlements, the girders at rest), its largest
 * settlement over 30 % of the view; and the motion about it (the girders'
 * u - U, the cars' heave and pitch about U), the girder's static sag under
 * the car's weight (or a quarter of the gap) over a sixth of the view, no finer than
 * the gap over the dots between frame and deck (the car stays on the deck); + and
 * - double and halve the motion's.  Joints (a gap in the deck) only where
 * girders meet; each bearing by its kind under its support.  Lengths along
 * the route are true to the view's scale, the whole route or (W) a window
 * that follows the train.  It plays as the run runs and is scrubbed with ,
 * and . (the run view's cursor) once it has pictures.
 */
#include "app.h"
#include "canvas.h"
#include "frame.h"
#include "lineedit.h"
#include "term.h"
#include "views.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The view's own state (tui_view_state). */
struct elev_state {
	int zoom;    /* the vertical magnification: auto x 2^zoom */
	bool window; /* follow the train, else the whole route */
};

static struct elev_state *state(struct tui *t)
{
	return tui_view_state(t, VIEW_ELEV);
}

/* Dots between the girder and the frame, and the frame and the body's underside. */
enum { GAP_DOTS = 4, BODY_DOTS = 4, BODY_H = 4 }; /* a cell each: apart, the magnets seen */

static int pictures(const struct tui_run *r)
{
	return r ? atomic_load_explicit(&((struct tui_run *)r)->n_pic, memory_order_acquire) : 0;
}

/* The picture shown: the one of the plot cursor's instant, or the latest. */
static int picture_shown(const struct tui *t, const struct tui_run *r)
{
	int n = pictures(r);
	if (n == 0)
		return -1;
	if (t->cursor < 0)
		return n - 1;
	int i = (int)lround((double)t->cursor * r->stride / r->pic_every);
	return i < 0 ? 0 : i >= n ? n - 1 : i;
}

/* The view's geometry: x (m) to dot columns, vertical metres to dots. */
struct elev {
	double x0, x1; /* m at the first and last dot column */
	int px, py;
	double k_settled; /* dots per metre of the settled line U */
	double k;         /* dots per metre of the motion about it */
	int deck;         /* dot row of the level girders (U = 0) */
};

/* Millimetres a dot of the settled line and of the motion about it (+ - zoom), from the scene
 * alone so they stay the run's (docs/model.md sec. 10c): 1, 2 or 5 x 10^n. */
static void scales(const struct mg_scene *sc, int py, int zoom, double *mm_settled,
                   double *mm_motion)
{
	double most = 0.0;
	for (int j = 0; j <= sc->guideway.n_spans; j++)
		most = fmax(most, fabs(mg_support_settlement(sc, j)));
	struct mg_derived d;
	mg_derive(sc, &d);
	double L = 0.0;
	for (int j = 1; j <= sc->guideway.n_spans; j++)
		L = fmax(L, mg_span_length_of(sc, j));
	double q = d.weight / sc->vehicle.length; /* the car's weight a metre, N/m */
	double sag = 5.0 * q * pow(L, 4) / (384.0 * sc->guideway.ei);
	double motion = fmax(fmax(fmax(sag, 0.25 * sc->vehicle.gap), 0.05 * most), 1e-3);
	/* and no finer than the nominal gap h0 over the GAP_DOTS drawn between the frame and
	 * the deck: a gap that closes moves the frame less than that, so the car stays a body
	 * over its magnets on the deck, not a tangle among the piers */
	double fine = tui_round_step(1e3 * motion / (py / 6.0));
	double gap = tui_round_step(1e3 * sc->vehicle.gap / GAP_DOTS);
	*mm_motion = fmax(fine, gap) * pow(2.0, -zoom);
	*mm_settled = most > 0.0 ? tui_round_step(1e3 * most / (0.3 * py)) : *mm_motion;
}

static int col_of(const struct elev *e, double x)
{
	return (int)lround((x - e->x0) / (e->x1 - e->x0) * (e->px - 1));
}

/* The guideway's deflection at x (m, down), from the picture's profile. */
static double u_at(const struct tui_run *r, const struct picture *p, double x)
{
	double f = (x - r->pic_x0) / r->pic_dx;
	int i = (int)floor(f);
	if (i < 0)
		return p->u[0];
	if (i >= PIC_POINTS - 1)
		return p->u[PIC_POINTS - 1];
	return p->u[i] + (f - i) * (p->u[i + 1] - p->u[i]);
}

/* The static line U at x (m, down), from the run's profile of it. */
static double static_at(const struct tui_run *r, double x)
{
	double f = (x - r->pic_x0) / r->pic_dx;
	int i = (int)floor(f);
	if (i < 0)
		return r->u_static[0];
	if (i >= PIC_POINTS - 1)
		return r->u_static[PIC_POINTS - 1];
	return r->u_static[i] + (f - i) * (r->u_static[i + 1] - r->u_static[i]);
}

/* A point of height z (m, up) whose rest is on the static line at x: dot row (y down). */
static int rest_y(const struct elev *e, const struct tui_run *r, double x)
{
	return e->deck + (int)lround(e->k_settled * static_at(r, x));
}

static int deck_y(const struct elev *e, const struct tui_run *r, const struct picture *p, double x)
{
	return rest_y(e, r, x) + (int)lround(e->k * (u_at(r, p, x) - static_at(r, x)));
}

/* A bearing by its kind (mg_support_rotation, mg_support_stiffness): pinned, elastic (a
 * vertical spring), restrained (a rotational spring) or clamped, with the glyph drawn. */
enum bearing { B_PINNED, B_ELASTIC, B_RESTRAINED, B_CLAMPED, B_NONE, B_COUNT };
static const char *const bearing_name[B_COUNT] = {"pinned", "elastic", "restrained", "clamped",
                                                  "no support"};

static enum bearing bearing_of(const struct mg_scene *s, int j)
{
	if (mg_support_stiffness(s, j) == 0.0) /* k_j = 0: no support there, no pier drawn */
		return B_NONE;
	double kr = mg_support_rotation(s, j);
	if (isinf(kr))
		return B_CLAMPED;
	if (kr > 0.0)
		return B_RESTRAINED;
	return isinf(mg_support_stiffness(s, j)) ? B_PINNED : B_ELASTIC;
}

static unsigned bearing_glyph(enum bearing b)
{
	static const unsigned utf8[B_COUNT] = {0x25b2, 0x2240, 0x25c6, 0x2588, 0x00d7}; /* ▲≀◆█× */
	static const unsigned ascii[B_COUNT] = {'^', '~', 'o', 'X', 'x'};
	return term_utf8() ? utf8[b] : ascii[b];
}

/* Girders (a joint, a gap in the deck, only where they meet) and piers down to the ground,
 * layer 1; each pier's top cell is left for its bearing (draw_bearings). */
static void draw_guideway(struct canvas *cv, const struct elev *e, const struct tui_run *r,
                          const struct picture *p)
{
	const struct mg_scene *s = &r->scene;
	int N = s->guideway.n_spans, per = cv->braille ? 4 : 3;
	bool joint[MG_MAX_SPANS + 1] = {false};
	for (int g = 0; g < mg_girder_count(s); g++) {
		int first, count;
		mg_girder_spans(s, g, &first, &count);
		joint[first - 1] = joint[first - 1 + count] = true;
	}
	/* a joint leaves 5 dot columns of deck out: at least one whole cell, braille or not */
	int prev = deck_y(e, r, p, e->x0);
	bool was_gap = true;
	for (int c = 0; c < e->px; c++) { /* the approach, the girders, the departure */
		double x = e->x0 + (e->x1 - e->x0) * c / (e->px - 1);
		int y = deck_y(e, r, p, x);
		bool gap = false;
		for (int j = 1; j < N && !gap; j++)
			gap = joint[j] && abs(col_of(e, mg_support_x(s, j)) - c) <= 2;
		if (!gap)
			canvas_line(cv, 1, was_gap ? c : c - 1, was_gap ? y : prev, c, y);
		prev = y;
		was_gap = gap;
	}
	for (int j = 0; j <= N; j++) {
		int c = col_of(e, mg_support_x(s, j));
		int top = e->deck + (int)lround(e->k_settled * mg_support_settlement(s, j)) + 1;
		int cell = top / per + 1; /* the bearing's, below the girder's end */
		if (bearing_of(s, j) != B_NONE)
			canvas_line(cv, 1, c, (cell + 1) * per, c, e->py - 1);
	}
}

/* Each support's bearing (bearing_glyph) in the cell under the girder at rest, over the curves;
 * which kinds there are, into *seen (a bit each). */
static void draw_bearings(const struct canvas *cv, const struct elev *e, const struct tui_run *r,
                          int y0, int x0, unsigned *seen)
{
	const struct mg_scene *s = &r->scene;
	int per = cv->braille ? 4 : 3;
	*seen = 0;
	for (int j = 0; j <= s->guideway.n_spans; j++) {
		int c = col_of(e, mg_support_x(s, j));
		int top = e->deck + (int)lround(e->k_settled * mg_support_settlement(s, j)) + 1;
		int cx = cv->braille ? c / 2 : c, cy = top / per + 1;
		if (c < 0 || c >= e->px || cy >= cv->h)
			continue;
		enum bearing b = bearing_of(s, j);
		*seen |= 1u << b;
		term_cell(y0 + cy, x0 + cx, R_REF, bearing_glyph(b));
	}
}

/* Where car c is drawn: its end columns, and the dot rows (y down) of its frame and body
 * underside at either end, at rest on the static line there and moved by their heave and
 * pitch about it (z + U: U is down). */
struct car_drawn {
	int c0, c1, fy0, fy1, by0, by1;
	double front; /* m */
};

static struct car_drawn car_at(const struct elev *e, const struct tui_run *r,
                               const struct picture *p, int car)
{
	const struct mg_scene *s = &r->scene;
	double l = s->vehicle.length, front = p->x - mg_car_front(s, car);
	const float *st = p->car[car];
	double xr = front - l, xf = front, ur = static_at(r, xr), uf = static_at(r, xf);
	int rr = rest_y(e, r, xr) - GAP_DOTS, rf = rest_y(e, r, xf) - GAP_DOTS;
	return (struct car_drawn){
	    .c0 = col_of(e, xr),
	    .c1 = col_of(e, xf),
	    .fy0 = rr - (int)lround(e->k * (st[0] - st[1] * 0.5 * l + ur)),
	    .fy1 = rf - (int)lround(e->k * (st[0] + st[1] * 0.5 * l + uf)),
	    .by0 = rr - BODY_DOTS - (int)lround(e->k * (st[2] - st[3] * 0.5 * l + ur)),
	    .by1 = rf - BODY_DOTS - (int)lround(e->k * (st[2] + st[3] * 0.5 * l + uf)),
	    .front = front,
	};
}

/* Car c: its frame (a line) and its body (a box). */
static void draw_car(struct canvas *cv, const struct elev *e, const struct tui_run *r,
                     const struct picture *p, int car)
{
	struct car_drawn d = car_at(e, r, p, car);
	canvas_line(cv, 0, d.c0, d.fy0, d.c1, d.fy1);
	canvas_line(cv, 0, d.c0, d.by0, d.c1, d.by1);
	canvas_line(cv, 0, d.c0, d.by0 - BODY_H, d.c1, d.by1 - BODY_H);
	canvas_line(cv, 0, d.c0, d.by0, d.c0, d.by0 - BODY_H);
	canvas_line(cv, 0, d.c1, d.by1, d.c1, d.by1 - BODY_H);
}

/* Car c's magnets, each marked by its gap in the cell between the frame and the rail, over the
 * curves (all of them show, whatever the deck's line does there). */
static void draw_magnets(const struct canvas *cv, const struct elev *e, const struct tui_run *r,
                         const struct picture *p, int car, int y0, int x0)
{
	struct car_drawn d = car_at(e, r, p, car);
	int K = r->scene.vehicle.n_magnets, per = cv->braille ? 4 : 3;
	for (int k = 0; k < K; k++) {
		int c = col_of(e, d.front - r->derived.offset[k]);
		int fy = d.fy0 + (d.c1 > d.c0 ? (d.fy1 - d.fy0) * (c - d.c0) / (d.c1 - d.c0) : 0);
		double h = p->gap[car * K + k] / 64.0; /* h / h0 */
		enum term_role role = h < 0.5 || h > 1.5   ? R_ERROR
		                      : h < 0.8 || h > 1.2 ? R_WARN
		                                           : R_GOOD;
		int cx = cv->braille ? c / 2 : c, cy = (fy + GAP_DOTS / 2 + 1) / per;
		if (c >= 0 && c < e->px && cy >= 0 && cy < cv->h)
			term_cell(y0 + cy, x0 + cx, role, tui_glyph(G_MARK));
	}
}

/* The readout (t, x, span, keys, the bearings drawn) and the scales' line under it, the
 * longest form that fits. */
static void draw_legend(const struct tui *t, struct rect r, const struct tui_run *run,
                        const struct picture *p, const struct elev *e, double mm_settled,
                        double mm_motion, unsigned seen)
{
	(void)t;
	int N = run->scene.guideway.n_spans;
	int span = mg_span_at(&run->scene, p->x - 0.5 * run->scene.vehicle.length);
	char line[400];
	int n = snprintf(line, sizeof line, "t %.3f s  x %.1f m  span %d  ", p->t, p->x,
	                 span < 1   ? 1
	                 : span > N ? N
	                            : span);
	int names = 0; /* the bearings' names; the keys (in ? help too) give way to them */
	for (int b = 0; b < B_COUNT; b++)
		names += seen & 1u << b ? 3 + (int)strlen(bearing_name[b]) : 0;
	if (n + 15 + names <= r.w)
		n += snprintf(line + n, sizeof line - (size_t)n, "keys + - , . W ");
	int x = r.x + term_put(r.y, r.x, r.w, R_NORMAL, line);
	for (int b = 0; b < B_COUNT; b++) { /* the bearings drawn, each where it fits */
		if (!(seen & 1u << b))
			continue;
		int w = 3 + (int)strlen(bearing_name[b]);
		if (x + w - 1 > r.x + r.w)
			break;
		term_cell(r.y, x, R_REF, bearing_glyph((enum bearing)b));
		x += 3 + term_put(r.y, x + 2, r.w - (x + 2 - r.x), R_DIM, bearing_name[b]);
		n += w;
	}
	double along = (e->x1 - e->x0) / (e->px - 1);
	char g[3][200];
	snprintf(g[0], sizeof g[0],
	         "1 dot: the settled line (piers, girders at rest) %.3g mm; the motion about it "
	         "(girders, cars; + -) %.3g mm; along %.3g m",
	         mm_settled, mm_motion, along);
	snprintf(g[1], sizeof g[1],
	         "1 dot: settled line %.3g mm; motion about it (girders, cars; + -) %.3g mm; "
	         "along %.3g m",
	         mm_settled, mm_motion, along);
	snprintf(g[2], sizeof g[2], "1 dot: settled line %.3g mm, motion about it %.3g mm (+ -)",
	         mm_settled, mm_motion);
	int k = 0;
	while (k < 2 && (int)strlen(g[k]) > r.w)
		k++;
	term_put(r.y + 1, r.x, r.w, R_DIM, g[k]);
}

/* What the drawing's parts are: a car is a box (its body) over a line (its frame) over its
 * magnets, each a mark coloured by its gap, above the deck's line on the piers. */
static void draw_key(int y, struct rect r)
{
	static const char *const forms[] = {
	    "car: body (box) over frame (line) over magnets (%s, by gap); deck; %s pier",
	    "car: body box, frame line, magnets %s; deck; %s pier",
	};
	char line[200];
	const char *mark = term_utf8() ? "\u2502" : "|", *pier = term_utf8() ? "\u25b2" : "^";
	for (size_t f = 0; f < 2; f++) {
		snprintf(line, sizeof line, forms[f], mark, pier);
		if ((int)le_chars(line) <= r.w || f == 1)
			break;
	}
	tui_put_linef(y, r.x, r.w, R_DIM, "%s", line);
}

static void elev_draw(struct tui *t, struct rect r)
{
	const struct elev_state *es = state(t);
	const struct tui_run *run = t->run;
	int n = pictures(run);
	if (!run || n == 0) {
		term_put(r.y, r.x, r.w, R_DIM,
		         run ? "the elevation appears with the run's first picture"
		             : "no run: the scene has a problem (see below)");
		return;
	}
	int at = picture_shown(t, run);
	const struct picture *p = &run->pic[at];
	struct canvas *cv = &t->canvas;
	canvas_init(cv, r.w, r.h - 4, term_utf8());
	struct elev e = {
	    run->pic_x0, run->pic_x0 + run->pic_dx * (PIC_POINTS - 1), cv->px, cv->py, 0.0, 0.0, 0};
	if (es->window) { /* a window that follows the train: 3 trains or 4 spans wide */
		double len = run->derived.train_length, mid = p->x - 0.5 * len;
		double w =
		    fmin(fmax(3.0 * len, 4.0 * mg_span_length_of(&run->scene, 1)), e.x1 - e.x0);
		e.x0 = fmin(fmax(mid - 0.5 * w, e.x0), e.x1 - w);
		e.x1 = e.x0 + w;
	}
	e.deck = (int)lround(0.3 * cv->py);
	double mm_settled, mm_motion;
	scales(&run->scene, cv->py, es->zoom, &mm_settled, &mm_motion);
	e.k_settled = 1e3 / mm_settled;
	e.k = 1e3 / mm_motion;
	draw_guideway(cv, &e, run, p);
	for (int c = 0; c < run->scene.train.cars; c++)
		draw_car(cv, &e, run, p, c);
	canvas_draw(cv, r.y + 3, r.x);
	unsigned seen;
	draw_bearings(cv, &e, run, r.y + 3, r.x, &seen);
	for (int c = 0; c < run->scene.train.cars; c++)
		draw_magnets(cv, &e, run, p, c, r.y + 3, r.x);
	draw_legend(t, r, run, p, &e, mm_settled, mm_motion, seen);
	draw_key(r.y + 2, r);
	char lo[32], hi[32];
	snprintf(lo, sizeof lo, "%.4g m", e.x0);
	snprintf(hi, sizeof hi, "%.4g m", e.x1);
	int y = r.y + r.h - 1;
	term_put(y, r.x, r.w, R_DIM, lo);
	term_put(y, r.x + r.w - (int)strlen(hi), (int)strlen(hi), R_DIM, hi);
	const char *what =
	    at == n - 1 && t->cursor < 0 ? "x along the route (live)" : "x along the route";
	term_put(y, r.x + (r.w - (int)strlen(what)) / 2, (int)strlen(what), R_DIM, what);
}

static bool elev_key(struct tui *t, int key)
{
	struct elev_state *es = state(t);
	switch (key) {
	case '+':
	case '=': es->zoom = es->zoom < 10 ? es->zoom + 1 : 10; return true;
	case '-': es->zoom = es->zoom > -10 ? es->zoom - 1 : -10; return true;
	case 'W': es->window = !es->window; return true;
	}
	return views[VIEW_RUN]->key(t, key); /* , . move the cursor, as in the run view */
}

const struct view_ops view_elev = {
    .name = "elevation",
    .keys = "+ - magnify the motion; W the window following the car or the whole route",
    .state_size = sizeof(struct elev_state),
    .draw = elev_draw,
    .key = elev_key,
};
