/*
 * The run view: the route with the car, and the chosen channels against time
 * or position as the run grows, each with its peak.
 */
#include "view_run.h"
#include "app.h"
#include "canvas.h"
#include "scene_io.h"
#include "term.h"
#include "views.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the run view: route, channels against time or position ---- */

/* The view's own state (tui_view_state). */
struct run_view {
	bool by_position; /* plot against the car's position, else time */
};

static const struct run_view *state_c(const struct tui *t)
{
	return tui_view_state((struct tui *)t, VIEW_RUN);
}

void run_view_flip_axis(struct tui *t)
{
	struct run_view *rs = tui_view_state(t, VIEW_RUN);
	rs->by_position = !rs->by_position;
}

int tui_samples(const struct tui_run *r)
{
	return r ? atomic_load_explicit(&((struct tui_run *)r)->n, memory_order_acquire) : 0;
}

/* x of a sample on the plot's axis (time or position). */
static double axis_of(const struct tui *t, const struct sample *s)
{
	return state_c(t)->by_position ? s->x : s->t;
}

/* Where the train's front is over a run, m: from -run.approach to s(t_end) - run.approach. */
static void front_range(const struct tui_run *r, double *lo, double *hi)
{
	double a = r->scene.run.approach;
	*lo = 0.0 - a; /* +0 without an approach: the axis reads 0, not -0 */
	*hi = mg_run_travel(&r->scene.run, r->derived.t_end) - a; /* M-1.2 */
	if (!(*hi > *lo))
		*hi = r->derived.route + r->derived.train_length;
}

/* The axis spans the run and, when one is pinned, the pinned run too (runs of other lengths). */
static void axis_range(const struct tui *t, const struct tui_run *r, double *x0, double *x1)
{
	*x0 = 0.0;
	*x1 = 0.0;
	const struct tui_run *both[2] = {r, t->pinned};
	for (int i = 0; i < 2; i++) {
		if (!both[i])
			continue;
		double t_end = both[i]->derived.t_end, lo, hi;
		front_range(both[i], &lo, &hi);
		*x0 = fmin(*x0, state_c(t)->by_position ? lo : 0.0);
		*x1 = fmax(*x1, state_c(t)->by_position ? hi : t_end);
	}
	if (!(*x1 > *x0))
		*x1 = *x0 + 1.0;
}

/* The sample the marker stands on: the plot cursor, or the vehicle now. */
static int marker_sample(const struct tui *t, const struct tui_run *r)
{
	int n = tui_samples(r);
	if (n == 0)
		return -1;
	if (t->cursor >= 0)
		return t->cursor < n ? t->cursor : n - 1;
	return n - 1;
}

/* The route: spans, supports, and the car where it is now. */
static void draw_route(struct tui *t, int y, int x, int w, const struct tui_run *r)
{
	const struct mg_scene *s = &r->scene;
	double start, end;
	front_range(r, &start, &end);
	term_put(y, x, LABEL_W, R_DIM, "route");
	int px = x + LABEL_W, pw = w - LABEL_W;
	if (pw < 4)
		return;
	for (int i = 0; i < pw; i++)
		term_cell(y, px + i, R_REF, tui_glyph(G_HLINE));
	/* a joint (girders meet, or the route ends) as ever; a support a girder runs on over
	 * (guideway.continuous > 1) crossed by it */
	bool joint[MG_MAX_SPANS + 1] = {false};
	for (int g = 0; g < mg_girder_count(s); g++) {
		int first, count;
		mg_girder_spans(s, g, &first, &count);
		joint[first - 1] = joint[first - 1 + count] = true;
	}
	for (int j = 0; j <= s->guideway.n_spans; j++) {
		int c = (int)lround((mg_support_x(s, j) - start) / (end - start) * (pw - 1));
		unsigned over = term_utf8() ? 0x253c : '#'; /* ┼ */
		if (c >= 0 && c < pw)
			term_cell(y, px + c, R_REF, joint[j] ? tui_glyph(G_SUPPORT) : over);
	}
	int m = marker_sample(t, r);
	if (m < 0)
		return;
	double front = r->s[m].x;
	double l = r->derived.train_length; /* the whole train */
	int c0 = (int)floor((front - l - start) / (end - start) * (pw - 1)),
	    c1 = (int)floor((front - start) / (end - start) * (pw - 1));
	for (int c = c0 < 0 ? 0 : c0; c <= c1 && c < pw; c++)
		term_cell(y, px + c, R_MARKER, tui_glyph(G_CAR));
}

/* The extreme values of channel c over a run's samples, shown units. */
static void value_range(const struct tui_run *r, int c, double *lo, double *hi)
{
	int n = tui_samples(r);
	double k = channel_info[c].scale;
	for (int i = 0; i < n; i++) {
		double v = r->s[i].v[c] * k;
		if (v < *lo)
			*lo = v;
		if (v > *hi)
			*hi = v;
	}
}

/* what a strip draws its runs against: the channel, the x axis' range and the values' */
struct strip_axes {
	const struct tui *t; /* the x axis' quantity (axis_of) */
	int c;               /* the channel */
	double x0, x1;       /* the x axis' ends, in its quantity's unit */
	double lo, hi;       /* the values' at the bottom and top, display unit */
};

/* run r's samples of the strip's channel as a line on canvas layer */
static void plot_run(struct canvas *cv, int layer, const struct strip_axes *a,
                     const struct tui_run *r)
{
	const struct tui *t = a->t;
	int c = a->c;
	double x0 = a->x0, x1 = a->x1, lo = a->lo, hi = a->hi;
	int n = tui_samples(r);
	double k = channel_info[c].scale;
	int px = -1, py = -1;
	for (int i = 0; i < n; i++) {
		double ax = axis_of(t, &r->s[i]);
		int X = (int)lround((ax - x0) / (x1 - x0) * (cv->px - 1));
		int Y = (int)lround((hi - r->s[i].v[c] * k) / (hi - lo) * (cv->py - 1));
		if (px < 0)
			canvas_dot(cv, layer, X, Y);
		else if (X != px || Y != py)
			canvas_line(cv, layer, px, py, X, Y);
		px = X;
		py = Y;
	}
}

/*
 * A channel's peak: its own over the steps, but a span channel's is the run's
 * (mg_peaks, as `maglev run` and the peaks view give it): the largest over
 * the spans, the deck acceleration's taken at its crest between steps (M-9.4),
 * not the steps' of the span under the car.
 */
static const struct mg_peak *span_peaks(const struct mg_peaks *p, int c)
{
	return c == CH_SPAN_U     ? p->span_deflection
	       : c == CH_SPAN_UD  ? p->span_elastic
	       : c == CH_SPAN_ACC ? p->span_deck_acc
	                          : NULL;
}

static struct ch_peak channel_peak(const struct run_live *live, int c)
{
	const struct mg_peaks *p = &live->peaks;
	const struct mg_peak *span = span_peaks(p, c);
	int j = span ? mg_peaks_worst_span(p, span) : -1;
	if (j < 0)
		return live->ch[c];
	const struct mg_peak *k = &span[j];
	return (struct ch_peak){
	    .v = k->value, .t = k->at.t, .x = k->at.x_front, .span = j + 1, .set = true};
}

/* A train's strip says whose it is in its title: "a_v [m/s^2] car 2 of 3: car body
 * acceleration", where that does not fit "a_v [m/s^2] car 2", then a span channel's peak
 * without its instant ("peak -3.836, span 1"); the speed, the train's, says none. */
static void car_title(const struct tui_run *run, int c, bool span, int w, char *title, size_t tl,
                      char *peak, size_t pl)
{
	const struct channel_info *ci = &channel_info[c];
	if (run->cars < 2 || mg_channels[ci->id].per != MG_PER_CAR)
		return;
	if (span) { /* the span under the car shown; its peak the train's over every span */
		snprintf(title, tl, "%s [%s] span under car %d", ci->key, ci->unit, run->car + 1);
		if ((int)(strlen(title) + strlen(peak)) + 1 <= w)
			return;
		snprintf(title, tl, "%s [%s]", ci->key, ci->unit);
		if ((int)(strlen(title) + strlen(peak)) + 1 <= w)
			return;
		char *comma = strstr(peak, ", span"); /* "peak -5.137 at 2.345 s span 1" */
		if (comma)
			memmove(comma, comma + 1, strlen(comma + 1) + 1);
	} else {
		snprintf(title, tl, "%s [%s] car %d of %d: %s", ci->key, ci->unit, run->car + 1,
		         run->cars, ci->label);
		if ((int)(strlen(title) + strlen(peak)) + 1 <= w)
			return;
		snprintf(title, tl, "%s [%s] car %d", ci->key, ci->unit, run->car + 1);
	}
	if ((int)(strlen(title) + strlen(peak)) + 1 <= w)
		return;
	/* then the peak without its instant: "peak -1.851, span 11" (the cursor's keeps it) */
	char *at = strstr(peak, " at "), *end = at ? strstr(at, " s") : NULL;
	if (at && end && strstr(peak, ", span"))
		memmove(at, end + 2, strlen(end + 2) + 1);
	(void)pl;
}

static void draw_strip(struct tui *t, int c, struct rect r, const struct run_live *live,
                       const struct run_live *pin_live)
{
	const struct channel_info *ci = &channel_info[c];
	const struct tui_run *run = t->run, *pin = t->pinned != t->run ? t->pinned : NULL;
	if (pin && !channel_present(c, &pin->scene)) /* a pinned run of a model without it */
		pin = NULL;
	/* title: what, unit, peak with its instant */
	char title[200], peak[200] = "";
	snprintf(title, sizeof title, "%s [%s] %s", ci->key, ci->unit, ci->label);
	struct ch_peak own = channel_peak(live, c), pinned = {0};
	const struct ch_peak *pk = &own;
	if (pin)
		pinned = channel_peak(pin_live, c);
	int m = marker_sample(t, run);
	if (t->cursor >= 0 && m >= 0)
		snprintf(peak, sizeof peak, "%.4g at %.3f s", run->s[m].v[c] * ci->scale,
		         run->s[m].t);
	else if (pk->set && span_peaks(&live->peaks, c) && pk->span > 0) /* the run's, named */
		snprintf(peak, sizeof peak, "peak %.4g at %.3f s, span %d", pk->v * ci->scale,
		         pk->t, pk->span);
	else if (pk->set)
		snprintf(peak, sizeof peak, "%s %.4g at %.3f s", ci->minimum ? "min" : "peak",
		         pk->v * ci->scale, pk->t);
	if (pin && pinned.set && pk->set && t->cursor < 0) {
		double a = pk->v, b = pinned.v;
		char d[64], df[24];
		fmt_diff(df, sizeof df, a, b);
		snprintf(d, sizeof d, "  pin %.4g %s", b * ci->scale, df);
		if ((int)(strlen(title) + strlen(peak) + strlen(d)) + 2 <= r.w)
			strcat(peak, d);
	}
	car_title(run, c, span_peaks(&live->peaks, c) != NULL, r.w, title, sizeof title, peak,
	          sizeof peak);
	tui_plot_header(r, title, sizeof title, ci->key, ci->unit, peak);
	int ph = r.h - 1, pw = r.w - LABEL_W;
	if (ph < 1 || pw < 2)
		return;
	double x0, x1;
	axis_range(t, run, &x0, &x1);
	double lo = INFINITY, hi = -INFINITY;
	value_range(run, c, &lo, &hi);
	if (pin)
		value_range(pin, c, &lo, &hi);
	tui_pad_range(&lo, &hi, -1.0);
	struct canvas *cv = &t->canvas;
	canvas_init(cv, pw, ph, term_utf8());
	if (lo < 0 && hi > 0) {
		int zy = (int)lround(hi / (hi - lo) * (ph - 1));
		for (int i = 0; i < pw; i += 2)
			canvas_deco(cv, i, zy, tui_glyph(G_ZERO), R_DIM);
		term_put(r.y + 1 + zy, r.x, LABEL_W - 1, R_DIM, "      0");
	}
	/* the vehicle's line while it runs, or the cursor's: a run's end at the right edge would
	 * read as a border the traces cross */
	int st = atomic_load(&run->state);
	if (m >= 0 && (t->cursor >= 0 || st == RUN_RUNNING || st == RUN_PAUSED)) {
		double ax = axis_of(t, &run->s[m]);
		int mc = (int)lround((ax - x0) / (x1 - x0) * (cv->px - 1)) / (cv->braille ? 2 : 1);
		for (int i = 0; i < ph; i++)
			canvas_deco(cv, mc, i, tui_glyph(G_MARK), R_MARKER);
	}
	struct strip_axes axes = {.t = t, .c = c, .x0 = x0, .x1 = x1, .lo = lo, .hi = hi};
	if (pin)
		plot_run(cv, 1, &axes, pin);
	plot_run(cv, 0, &axes, run);
	canvas_draw(cv, r.y + 1, r.x + LABEL_W);
	term_putf(r.y + 1, r.x, LABEL_W - 1, R_DIM, "%7.3g", hi);
	if (ph > 1)
		term_putf(r.y + ph, r.x, LABEL_W - 1, R_DIM, "%7.3g", lo);
}

static void draw_axis(struct tui *t, int y, int x, int w, const struct tui_run *r)
{
	double x0, x1;
	axis_range(t, r, &x0, &x1);
	int px = x + LABEL_W, pw = w - LABEL_W;
	if (pw < 10)
		return;
	if (state_c(t)->by_position) {
		const struct mg_scene *s = &r->scene;
		for (int j = 0; j <= s->guideway.n_spans; j++) {
			int c = (int)lround((mg_support_x(s, j) - x0) / (x1 - x0) * (pw - 1));
			if (c >= 0 && c < pw)
				term_cell(y, px + c, R_REF, tui_glyph(G_TICK));
		}
	}
	/* the axis's name in the label column, its ends, and ticks at a round step between */
	term_put(y, x, LABEL_W - 1, R_DIM, state_c(t)->by_position ? "x [m]" : "t [s]");
	char a[32], b[32];
	snprintf(a, sizeof a, "%.4g", x0);
	snprintf(b, sizeof b, "%.4g", x1);
	int left = (int)strlen(a) + 1, right = pw - (int)strlen(b) - 1;
	term_put(y, px, pw, R_DIM, a);
	term_put(y, px + pw - (int)strlen(b), (int)strlen(b), R_DIM, b);
	double step = tui_round_step((x1 - x0) / fmax(1.0, pw / 9.0));
	for (double v = ceil(x0 / step) * step; v < x1; v += step) {
		char lab[32];
		snprintf(lab, sizeof lab, "%.4g", fabs(v) < 1e-9 * step ? 0.0 : v);
		int c = (int)lround((v - x0) / (x1 - x0) * (pw - 1)), lw = (int)strlen(lab);
		int from = c - lw / 2;
		if (from <= left || from + lw >= right)
			continue;
		term_put(y, px + from, lw, R_DIM, lab);
		left = from + lw + 1;
	}
}

/* The channels chosen that the run has (list, their count), and the names of those it has
 * not (its vehicle model lacks them: channel_present) into absent. */
static int channels_on(const struct tui *t, int *list, char *absent, size_t len)
{
	int n = 0;
	absent[0] = '\0';
	for (int c = 0; c < CH_COUNT; c++)
		if (t->chan_on[c] && channel_present(c, &t->run->scene))
			list[n++] = c;
		else if (t->chan_on[c] && strlen(absent) + 16 < len)
			snprintf(absent + strlen(absent), len - strlen(absent), "%s%s",
			         absent[0] ? ", " : "", channel_info[c].key);
	return n;
}

/* The line that says which chosen channels the run has not, in place of their strips. */
static void absent_line(const struct tui *t, int y, struct rect r, const char *absent)
{
	char model[32];
	mg_param_get_text(&t->run->scene, mg_param_find("vehicle.model"), model, sizeof model);
	term_putf(y, r.x, r.w, R_DIM, "%s: none for vehicle.model = %s", absent, model);
}

static void run_draw(struct tui *t, struct rect r)
{
	if (!t->run) {
		term_put(r.y, r.x, r.w, R_DIM, "no run: the scene has a problem (see below)");
		return;
	}
	struct run_live live, pin_live;
	run_read_live(t->run, &live);
	if (t->pinned && t->pinned != t->run)
		run_read_live(t->pinned, &pin_live);
	draw_route(t, r.y, r.x, r.w, t->run);
	char absent[160];
	int list[CH_COUNT], n = channels_on(t, list, absent, sizeof absent);
	int body = r.h - 2;                                 /* route above, axis below */
	if (t->pinned && t->pinned != t->run && body > 4) { /* the legend: which colour is which */
		int x = r.x + LABEL_W;
		const char *line = term_utf8() ? "\u2500\u2500" : "--";
		x += term_putf(r.y + 1, x, r.w - LABEL_W, R_CURVE, "%s run %d (now)", line,
		               t->run->id);
		term_putf(r.y + 1, x + 3, r.w - (x + 3 - r.x), R_PINNED, "%s run %d (pinned)", line,
		          t->pinned->id);
		r.y++;
		r.h--;
		body--;
	}
	if (absent[0] && body > 2) {
		absent_line(t, r.y + 1, r, absent);
		r.y++;
		r.h--;
		body--;
	}
	if (n == 0) {
		term_put(r.y + 2, r.x, r.w, R_DIM, "no channels: p picks them");
		return;
	}
	/* as many strips as have at least a title and three rows */
	while (n > 1 && body / n < 4)
		n--;
	int y = r.y + 1;
	for (int i = 0; i < n; i++) {
		int h = body / n + (i < body % n);
		draw_strip(t, list[i], (struct rect){y, r.x, h, r.w}, &live, &pin_live);
		y += h;
	}
	draw_axis(t, r.y + r.h - 1, r.x, r.w, t->run);
}

static bool run_key(struct tui *t, int key)
{
	int n = tui_samples(t->run);
	int step = n / 60 > 0 ? n / 60 : 1;
	switch (key) {
	case ',':
	case '.':
		if (n == 0)
			return true;
		if (t->cursor < 0)
			t->cursor = n - 1;
		t->cursor += key == '.' ? step : -step;
		if (t->cursor < 0)
			t->cursor = 0;
		if (t->cursor >= n)
			t->cursor = n - 1;
		return true;
	}
	return false;
}

const struct view_ops view_run = {
    .name = "run",
    .keys = ", . move the cursor along the run",
    .state_size = sizeof(struct run_view),
    .draw = run_draw,
    .key = run_key,
    .params_beside = true,
};
