/*
 * The elevation view (key 4): the crossing as a braille side view, the
 * girders bent by the run's deflection (static line and modes), the piers
 * lowered by their settlement (an elastic bearing's compression shows as the
 * space between the pier and the girder's end), each car's frame and body
 * heaving and pitching, the magnets marked by their gap.  Every vertical
 * motion is magnified by one factor (auto: the largest motion of the run
 * fills a third of the view; + and - double and halve it); lengths along
 * the route are true to the view's scale, the whole route or (W) a window
 * that follows the train.  It plays as the run runs and is
 * scrubbed with , and . (the run view's cursor) once it has pictures.
 */
#include "app.h"
#include "canvas.h"
#include "term.h"
#include "views.h"

#include <math.h>
#include <stdio.h>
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
enum { GAP_DOTS = 2, BODY_DOTS = 2, BODY_H = 3 };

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

/* The largest vertical motion of the pictures so far (m): the guideway's and the cars'. */
static double largest_motion(const struct tui_run *r, int n)
{
	double big = 0.0;
	int cars = r->scene.train.cars;
	for (int p = 0; p < n; p++) {
		const struct picture *pc = &r->pic[p];
		for (int i = 0; i < PIC_POINTS; i++)
			big = fmax(big, fabs(pc->u[i]));
		for (int c = 0; c < cars; c++) {
			double half = 0.5 * r->scene.vehicle.length;
			big = fmax(big, fabs(pc->car[c][0]) + fabs(pc->car[c][1]) * half);
			big = fmax(big, fabs(pc->car[c][2]) + fabs(pc->car[c][3]) * half);
		}
	}
	return big;
}

/* The view's geometry: x (m) to dot columns, vertical metres to dots. */
struct elev {
	double x0, x1; /* m at the first and last dot column */
	int px, py;
	double k;    /* dots per metre of vertical motion */
	double exag; /* k over the horizontal dots per metre */
	int deck;    /* dot row of the girders at rest */
};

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

static int deck_y(const struct elev *e, const struct tui_run *r, const struct picture *p, double x)
{
	return e->deck + (int)lround(e->k * u_at(r, p, x));
}

/* Girders (a joint where they meet) and piers down to the ground, layer 1. */
static void draw_guideway(struct canvas *cv, const struct elev *e, const struct tui_run *r,
                          const struct picture *p)
{
	const struct mg_scene *s = &r->scene;
	int N = s->guideway.n_spans;
	bool joint[MG_MAX_SPANS + 1] = {false};
	for (int g = 0; g < mg_girder_count(s); g++) {
		int first, count;
		mg_girder_spans(s, g, &first, &count);
		joint[first - 1] = joint[first - 1 + count] = true;
	}
	int prev = deck_y(e, r, p, e->x0);
	for (int c = 0; c < e->px; c++) { /* the approach, the girders, the departure */
		double x = e->x0 + (e->x1 - e->x0) * c / (e->px - 1);
		int y = deck_y(e, r, p, x);
		bool gap = false;
		for (int j = 1; j < N && !gap; j++)
			gap = joint[j] && col_of(e, mg_support_x(s, j)) == c;
		if (!gap)
			canvas_line(cv, 1, c > 0 ? c - 1 : c, prev, c, y);
		prev = y;
	}
	for (int j = 0; j <= N; j++) {
		int c = col_of(e, mg_support_x(s, j));
		int top = e->deck + (int)lround(e->k * mg_support_settlement(s, j)) + 1;
		bool elastic = !isinf(mg_support_stiffness(s, j));
		canvas_line(cv, 1, c, top + (elastic ? 1 : 0), c, e->py - 1);
	}
}

/* Car c: its frame (a line, the magnets marked below by their gap) and its body (a box). */
static void draw_car(struct canvas *cv, const struct elev *e, const struct tui_run *r,
                     const struct picture *p, int car)
{
	const struct mg_scene *s = &r->scene;
	double l = s->vehicle.length, front = p->x - mg_car_front(s, car);
	const float *st = p->car[car];
	int c0 = col_of(e, front - l), c1 = col_of(e, front);
	int frame_rest = e->deck - GAP_DOTS, body_rest = frame_rest - BODY_DOTS;
	/* heights (dots, y down) of the frame and the body's underside at either end */
	int fy0 = frame_rest - (int)lround(e->k * (st[0] - st[1] * 0.5 * l));
	int fy1 = frame_rest - (int)lround(e->k * (st[0] + st[1] * 0.5 * l));
	int by0 = body_rest - (int)lround(e->k * (st[2] - st[3] * 0.5 * l));
	int by1 = body_rest - (int)lround(e->k * (st[2] + st[3] * 0.5 * l));
	canvas_line(cv, 0, c0, fy0, c1, fy1);
	canvas_line(cv, 0, c0, by0, c1, by1);
	canvas_line(cv, 0, c0, by0 - BODY_H, c1, by1 - BODY_H);
	canvas_line(cv, 0, c0, by0, c0, by0 - BODY_H);
	canvas_line(cv, 0, c1, by1, c1, by1 - BODY_H);
	struct mg_derived d = r->derived;
	int K = s->vehicle.n_magnets;
	for (int k = 0; k < K; k++) {
		double xm = front - d.offset[k];
		int c = col_of(e, xm);
		int fy = fy0 + (c1 > c0 ? (fy1 - fy0) * (c - c0) / (c1 - c0) : 0);
		double h = p->gap[car * K + k] / 64.0; /* h / h0 */
		enum term_role role = h < 0.5 || h > 1.5   ? R_ERROR
		                      : h < 0.8 || h > 1.2 ? R_WARN
		                                           : R_GOOD;
		int cx = cv->braille ? c / 2 : c,
		    cy = (fy + (cv->braille ? 4 : 3)) / (cv->braille ? 4 : 3);
		canvas_deco(cv, cx, cy, tui_glyph(G_MARK), role);
	}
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
	canvas_init(cv, r.w, r.h - 2, term_utf8());
	struct elev e = {
	    run->pic_x0, run->pic_x0 + run->pic_dx * (PIC_POINTS - 1), cv->px, cv->py, 0.0, 0.0, 0};
	if (es->window) { /* a window that follows the train: 3 trains or 4 spans wide */
		double len = run->derived.train_length, mid = p->x - 0.5 * len;
		double w =
		    fmin(fmax(3.0 * len, 4.0 * mg_span_length_of(&run->scene, 1)), e.x1 - e.x0);
		e.x0 = fmin(fmax(mid - 0.5 * w, e.x0), e.x1 - w);
		e.x1 = e.x0 + w;
	}
	e.deck = (int)lround(0.45 * cv->py);
	double big = largest_motion(run, n);
	/* auto: the largest motion fills a third of the view, at least 1 mm */
	e.k = (cv->py / 3.0) / fmax(big, 1e-3) * pow(2.0, es->zoom);
	e.exag = e.k / (e.px / (e.x1 - e.x0));
	draw_guideway(cv, &e, run, p);
	for (int c = 0; c < run->scene.train.cars; c++)
		draw_car(cv, &e, run, p, c);
	canvas_draw(cv, r.y + 1, r.x);
	int N = run->scene.guideway.n_spans;
	int span = mg_span_at(&run->scene, p->x - 0.5 * run->scene.vehicle.length);
	term_putf(r.y, r.x, r.w, R_NORMAL,
	          "t %.3f s  x %.1f m  span %d  vertical x%.3g (1 dot %.3g mm)  keys + - , . W",
	          p->t, p->x,
	          span < 1   ? 1
	          : span > N ? N
	                     : span,
	          e.exag, 1e3 / e.k);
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
