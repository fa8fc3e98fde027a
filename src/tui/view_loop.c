/*
 * The loop view (key 5): the control loop's side of the story, from the
 * linear model about hovering rest (docs/model.md sec. 8.3).  Left, the Bode
 * plot of magnet 1's open loop (of car 1 in a train, the whole train in the
 * plant; gain in dB over phase in degrees against log
 * f, the crossovers marked); right, the root locus of every loop's gain
 * scaled together from x0.01 to x100, or (k) of Kp, Ki, a_p or a_d alone
 * (the closed-loop poles near the imaginary axis, the nominal ones in a glyph
 * of their own, both axes in 1/s with ticks, the imaginary one in Hz too, a legend,
 * the gain where the rightmost crosses the axis named); above, the margins.  It is
 * computed on a worker thread after every edit; g switches the girder's
 * modes in and out of the plant.
 */
#include "app.h"
#include "canvas.h"
#include "frame.h"
#include "scene_io.h"
#include "term.h"
#include "views.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The girder's lowest modes kept in the view's plant: a few tenths of a second to compute, so
 * that an edit is followed at once and quitting never waits long (maglev bode keeps all). */
enum { PLANT_MODES = 20 };

/* The view's own state (tui_view_state): its job and what it is asked for. */
struct loop_state {
	struct loop_job job;
	bool busy, valid;
	bool rigid; /* g: the girder's modes left out of the plant (flexible at the start) */
	int gain;   /* k: the root locus's gain, loop_gain_name() */
};

static struct loop_state *state(struct tui *t)
{
	return tui_view_state(t, VIEW_LOOP);
}

/* The scene as the view computes it: its girders' modes capped at PLANT_MODES. */
static struct mg_scene view_scene(const struct tui *t, bool *capped)
{
	struct mg_scene s = t->scene;
	int c = s.guideway.continuous < 1 ? 1 : s.guideway.continuous;
	*capped = s.guideway.n_modes * c > PLANT_MODES;
	if (*capped)
		s.guideway.n_modes = PLANT_MODES / c > 0 ? PLANT_MODES / c : 1;
	return s;
}

/* (Re)computes when the accepted scene or the plant changed. */
static void refresh(struct tui *t)
{
	struct loop_state *ls = state(t);
	if (ls->busy)
		return;
	bool capped;
	struct mg_scene s = view_scene(t, &capped);
	bool same = ls->valid && ls->job.flexible == !ls->rigid && ls->job.locus_gain == ls->gain &&
	            memcmp(&ls->job.scene, &s, sizeof s) == 0;
	if (same)
		return;
	if (loop_start(&ls->job, &s, !ls->rigid, ls->gain) == 0) {
		ls->busy = true;
		ls->valid = false;
	}
}

/* A gain margin in maglev bode's words (src/cli/cmd_bode.c): "none: stable up to x1000" for
 * every loop (the locus's range), why there is none for one loop, else the factor, in dB,
 * and what happens at it. */
static void say_gain(char *buf, size_t len, const char *what, double g, double f, bool up, bool all,
                     bool brief)
{
	if (up ? isinf(g) : g == 0.0)
		snprintf(buf, len, "%s none: %s", what,
		         all  ? (up ? "stable up to x1000" : "stable down to x0.001")
		         : up ? "the phase never reaches -180 deg where |L| < 1"
		              : "any smaller gain holds");
	else if (brief) /* what happens there left to maglev bode */
		snprintf(buf, len, "%s x%.4g (%+.2f dB) at %.4g Hz", what, g, 20.0 * log10(g), f);
	else
		snprintf(buf, len, "%s x%.4g (%+.2f dB) at %.4g Hz: a pole %s", what, g,
		         20.0 * log10(g), f,
		         f > 0.0 ? "pair oscillates there" : "crosses the origin");
}

/* Phrases on lines from y, as many on a line as fit ("; " between), at most lines lines;
 * the next free row. */
static int put_phrases(int y, struct rect r, enum term_role role, char (*ph)[200], int n, int lines)
{
	char line[400] = "";
	int used = 0;
	for (int i = 0; i < n && used < lines; i++) {
		if (line[0] && (int)(strlen(line) + 2 + strlen(ph[i])) > r.w) {
			term_put(y + used++, r.x, r.w, role, line);
			snprintf(line, sizeof line, "  %s", ph[i]);
		} else if (line[0]) {
			strcat(line, "; ");
			strcat(line, ph[i]);
		} else {
			snprintf(line, sizeof line, "%s", ph[i]);
		}
	}
	if (line[0] && used < lines)
		term_put(y + used++, r.x, r.w, role, line);
	return y + used;
}

/* The margins as maglev bode gives them: magnet 1's loop, then every loop together. */
static int margin_lines(const struct loop_job *lj, int y, struct rect r)
{
	char ph[4][200];
	snprintf(ph[0], sizeof ph[0], "%s", lj->one.stable ? "stable" : "UNSTABLE");
	/* each phrase whole on its line: the brief form where the whole one does not fit */
	for (int brief = 0; brief < 2; brief++) {
		say_gain(ph[1], sizeof ph[1], "gain margin", lj->one.gain_up, lj->one.f_up, true,
		         false, brief);
		say_gain(ph[2], sizeof ph[2], "lower margin", lj->one.gain_down, lj->one.f_down,
		         false, false, brief);
		if ((int)strlen(ph[1]) + 8 <= r.w && (int)strlen(ph[2]) + 2 <= r.w)
			break;
	}
	if (isinf(lj->one.phase))
		snprintf(ph[3], sizeof ph[3], "phase margin none: |L| never crosses 1");
	else
		snprintf(ph[3], sizeof ph[3], "phase margin %.1f deg at %.3g Hz", lj->one.phase,
		         lj->one.f_phase);
	y = put_phrases(y, r, lj->one.stable ? R_NORMAL : R_ERROR, ph, 4, 3);
	for (int brief = 0; brief < 2; brief++) {
		char every[160];
		say_gain(every, sizeof every, "gain margin", lj->all.gain_up, lj->all.f_up, true,
		         true, brief);
		snprintf(ph[0], sizeof ph[0], "every loop together: %s", every);
		say_gain(ph[1], sizeof ph[1], "lower margin", lj->all.gain_down, lj->all.f_down,
		         false, true, brief);
		if ((int)strlen(ph[0]) <= r.w && (int)strlen(ph[1]) + 2 <= r.w)
			break;
	}
	return put_phrases(y, r, lj->all.stable ? R_NORMAL : R_ERROR, ph, 2, 2);
}

/* A frame's axis labels: the value at the top and the bottom, in the label column. */
static void side_labels(struct rect r, double hi, double lo, const char *unit, int ref_row)
{
	term_putf(r.y, r.x, LABEL_W - 1, R_DIM, "%7.4g", hi);
	term_putf(r.y + r.h - 1, r.x, LABEL_W - 1, R_DIM, "%7.4g", lo);
	int at = r.h / 2 == ref_row ? r.h / 2 + (r.h / 2 + 1 < r.h - 1 ? 1 : -1) : r.h / 2;
	if (r.h > 2 && at > 0 && at < r.h - 1 && at != ref_row) /* off the reference's row */
		term_put(r.y + at, r.x, LABEL_W - 1, R_DIM, unit);
}

static int dot_y(double v, double lo, double hi, int py)
{
	return (int)lround((hi - v) / (hi - lo) * (py - 1));
}

/* One Bode curve (gain or phase) against log10 f, with a reference line at ref. */
static void bode_curve(struct tui *t, struct rect r, const double *v, double ref, const char *unit,
                       const double *marks, int n_marks)
{
	const struct loop_job *lj = &state(t)->job;
	double lo = INFINITY, hi = -INFINITY;
	for (int i = 0; i < LOOP_POINTS; i++)
		if (isfinite(v[i]))
			lo = fmin(lo, v[i]), hi = fmax(hi, v[i]);
	lo = fmin(lo, ref);
	hi = fmax(hi, ref);
	tui_pad_range(&lo, &hi, ref);
	struct canvas *cv = &t->canvas;
	canvas_init(cv, r.w - LABEL_W, r.h, term_utf8());
	int zy = dot_y(ref, lo, hi, cv->py) / (cv->braille ? 4 : 3);
	for (int i = 0; i < cv->w; i += 2)
		canvas_deco(cv, i, zy, tui_glyph(G_ZERO), R_DIM);
	double f0 = log10(lj->f[0]), f1 = log10(lj->f[LOOP_POINTS - 1]);
	for (int m = 0; m < n_marks; m++) {
		if (!(marks[m] > 0.0))
			continue;
		int c = (int)lround((log10(marks[m]) - f0) / (f1 - f0) * (cv->w - 1));
		for (int y = 0; y < cv->h; y++)
			canvas_deco(cv, c, y, tui_glyph(G_MARK), R_MARKER);
	}
	int px = -1, py = 0;
	for (int i = 0; i < LOOP_POINTS; i++) {
		if (!isfinite(v[i]))
			continue;
		int x = (int)lround((log10(lj->f[i]) - f0) / (f1 - f0) * (cv->px - 1));
		int y = dot_y(v[i], lo, hi, cv->py);
		if (px >= 0)
			canvas_line(cv, 0, px, py, x, y);
		px = x;
		py = y;
	}
	canvas_draw(cv, r.y, r.x + LABEL_W);
	side_labels(r, hi, lo, unit, zy);
	/* the reference line's value, 0 dB or -180 deg, on its row: in place of the end's
	 * where both fall in the same row */
	if (zy >= 0 && zy < r.h)
		term_putf(r.y + zy, r.x, LABEL_W - 1, R_DIM, "%7.4g", ref);
}

/* The root locus's window: the slow poles (under 30 Hz) of every gain, and both axes. */
static void locus_window(const struct loop_job *lj, double *re_lo, double *re_hi, double *im_hi)
{
	double w_max = 2.0 * MG_PI * 30.0;
	*re_lo = *re_hi = 0.0;
	*im_hi = 1.0;
	for (int g = 0; g < LOCUS_GAINS; g++)
		for (int i = 0; i < lj->n; i++) {
			double a = lj->re[g * lj->n + i], b = lj->im[g * lj->n + i];
			if (hypot(a, b) > w_max)
				continue;
			*re_lo = fmin(*re_lo, a);
			*re_hi = fmax(*re_hi, a);
			*im_hi = fmax(*im_hi, fabs(b));
		}
	tui_pad_range(re_lo, re_hi, -1.0);
	*im_hi *= 1.1;
}

/* The imaginary axis's ticks, in 1/s left of the plot and in Hz (Im / 2 pi, the damped
 * frequency) right of it, its name above them; the plot's rows are r.y .. r.y + rows - 1. */
static void im_ticks(struct canvas *cv, struct rect r, int rows, int zc, double im_hi, int rw)
{
	int per = cv->braille ? 4 : 3;
	term_put(r.y, r.x, LABEL_W - 1, R_DIM, "Im 1/s");
	term_putf(r.y, r.x + r.w - rw, rw, R_DIM, "%.2g Hz", im_hi / (2.0 * MG_PI)); /* the top */
	double step = tui_round_step(2.0 * im_hi / fmax(1.0, rows / 3.0));
	for (double v = -floor(im_hi / step) * step; v <= im_hi; v += step) {
		int cy = (int)lround((im_hi - v) / (2.0 * im_hi) * (cv->py - 1)) / per;
		if (cy < 1 || cy >= rows - 1) /* row 0 holds the names; the last would read as the
		                                 Re axis's under it */
			continue;
		double vv = fabs(v) < 1e-9 * step ? 0.0 : v;
		term_putf(r.y + cy, r.x, LABEL_W - 1, R_DIM, "%6.3g", vv);
		term_putf(r.y + cy, r.x + r.w - rw, rw, R_DIM, "%.2g", vv / (2.0 * MG_PI));
		canvas_deco(cv, zc, cy, term_utf8() ? 0x253c : '+', R_REF);
	}
}

/* The real axis's ticks under the plot, in 1/s, its name in the label column. */
static void re_ticks(struct canvas *cv, int y, int x, double lo, double hi, int zy)
{
	term_put(y, x, LABEL_W - 1, R_DIM, "Re 1/s");
	int px = x + LABEL_W, left = 0;
	double step = tui_round_step((hi - lo) / fmax(1.0, cv->w / 8.0));
	for (double v = ceil(lo / step) * step; v <= hi; v += step) {
		char lab[32];
		snprintf(lab, sizeof lab, "%.3g", fabs(v) < 1e-9 * step ? 0.0 : v);
		int c = (int)lround((v - lo) / (hi - lo) * (cv->w - 1)), lw = (int)strlen(lab);
		int from = c - lw / 2;
		if (from < left || from + lw > cv->w)
			continue;
		term_put(y, px + from, lw, R_DIM, lab);
		canvas_deco(cv, c, zy, term_utf8() ? 0x253c : '+', R_REF);
		left = from + lw + 1;
	}
}

/* The root locus: every gain's poles (dots), the nominal ones (x1) in a glyph of their own
 * over them, both axes in 1/s with ticks (the imaginary one in Hz too), a legend. */
static void locus(struct tui *t, struct rect r)
{
	const struct loop_job *lj = &state(t)->job;
	int n = lj->n, mid = LOCUS_GAINS / 2; /* gains[mid] = 1 */
	double re_lo, re_hi, im_hi;
	locus_window(lj, &re_lo, &re_hi, &im_hi);
	int rw = 6; /* the Hz column: "4.8 Hz" at the top */
	struct rect plot = {r.y, r.x + LABEL_W, r.h - 2, r.w - LABEL_W - rw - 1};
	if (plot.h < 3 || plot.w < 8)
		return;
	struct canvas *cv = &t->canvas;
	canvas_init(cv, plot.w, plot.h, term_utf8());
	int per = cv->braille ? 4 : 3;
	int zc = (int)lround((0.0 - re_lo) / (re_hi - re_lo) * (cv->w - 1));
	int zy = (int)lround(0.5 * (cv->py - 1)) / per;
	for (int y = 0; y < cv->h; y++)
		canvas_deco(cv, zc, y, tui_glyph(G_REF), R_REF);
	for (int c = 0; c < cv->w; c += 2)
		canvas_deco(cv, c, zy, tui_glyph(G_ZERO), R_DIM);
	for (int g = 0; g < LOCUS_GAINS; g++)
		for (int i = 0; i < n; i++) {
			double a = lj->re[g * n + i], b = lj->im[g * n + i];
			int x = (int)lround((a - re_lo) / (re_hi - re_lo) * (cv->px - 1));
			int y = (int)lround((im_hi - b) / (2.0 * im_hi) * (cv->py - 1));
			if (g != mid)
				canvas_dot(cv, 1, x, y);
		}
	im_ticks(cv, r, plot.h, zc, im_hi, rw);
	re_ticks(cv, r.y + plot.h, r.x, re_lo, re_hi, zy);
	canvas_draw(cv, plot.y, plot.x);
	unsigned nominal = term_utf8() ? 0x25cf : 'O'; /* ● */
	for (int i = 0; i < n; i++) {
		double a = lj->re[mid * n + i], b = lj->im[mid * n + i];
		int cx = (int)lround((a - re_lo) / (re_hi - re_lo) * (cv->w - 1));
		int cy = (int)lround((im_hi - b) / (2.0 * im_hi) * (cv->py - 1)) / per;
		if (cx >= 0 && cx < cv->w && cy >= 0 && cy < cv->h)
			term_cell(plot.y + cy, plot.x + cx, R_MARKER, nominal);
	}
	char legend[160];
	snprintf(legend, sizeof legend, "%s nominal (x1)  %s x0.01..100",
	         term_utf8() ? "\u25cf" : "O", term_utf8() ? "\u2802" : ".");
	term_put(r.y + r.h - 1, r.x + r.w - (int)strlen(legend) + (term_utf8() ? 4 : 0),
	         (int)strlen(legend), R_DIM, legend); /* right-aligned: the Bode's axis is left */
}

static void loop_draw(struct tui *t, struct rect r)
{
	if (!(mg_model_has(&t->scene) & MG_HAS_MAGNETS)) { /* nothing levitates: no loop */
		char model[32];
		mg_param_get_text(&t->scene, mg_param_find("vehicle.model"), model, sizeof model);
		term_putf(
		    r.y, r.x, r.w, R_DIM,
		    "no control loop: vehicle.model = %s has no magnets (docs/model.md sec. 3.6)",
		    model);
		return;
	}
	refresh(t);
	const struct loop_state *ls = state(t);
	const struct loop_job *lj = &ls->job;
	bool pi = t->scene.controller.law == MG_LAW_FLUX_PI;
	bool capped;
	struct mg_scene vs = view_scene(t, &capped);
	char whose[48] = "magnet 1's", head[300];
	if (t->scene.train.cars > 1) /* the whole train in the plant, car 1 over the middle span */
		snprintf(whose, sizeof whose, "car 1 of %d: magnet 1's", t->scene.train.cars);
	snprintf(head, sizeof head, "%s loop, broken at %s; %s (g)", whose,
	         pi ? "its coil voltage (Kp Ki)" : "the flux reference (a_p a_d)",
	         ls->rigid ? "rigid guideway"
	         : capped  ? "the girder's lowest modes"
	                   : "the girder's modes");
	int y = r.y + tui_put_wrapped((struct rect){r.y, r.x, 2, r.w}, R_HEADER, head);
	if (!ls->valid || lj->st != MG_OK) {
		if (ls->valid)
			term_putf(y, r.x, r.w, R_ERROR, "the linear model: %s",
			          mg_status_str(lj->st));
		else if (ls->busy && ls->rigid) /* a train on continuous girders: seconds */
			tui_put_linef(y, r.x, r.w, R_WARN,
			              "computing the loop ... (%d car%s, rigid)", vs.train.cars,
			              vs.train.cars == 1 ? "" : "s");
		else if (ls->busy)
			tui_put_linef(y, r.x, r.w, R_WARN,
			              "computing the loop ... (%d car%s, %d modes a girder)",
			              vs.train.cars, vs.train.cars == 1 ? "" : "s",
			              vs.guideway.n_modes);
		return;
	}
	int top = margin_lines(lj, y, r), h = r.y + r.h - 1 - top, lw = r.w * 11 / 20;
	if (h < 4)
		return;
	double marks[3] = {lj->one.f_up, lj->one.f_down, lj->one.f_phase};
	int gh = h / 2;
	term_put(top, r.x, lw, R_DIM, "gain [dB] and phase [deg] of L(j 2 pi f)");
	bode_curve(t, (struct rect){top + 1, r.x, gh - 1, lw - 1}, lj->gain_db, 0.0, "dB", marks,
	           3);
	bode_curve(t, (struct rect){top + gh, r.x, h - gh, lw - 1}, lj->phase, -180.0, "deg", marks,
	           3);
	term_putf(r.y + r.h - 1, r.x + LABEL_W, lw - LABEL_W, R_DIM, "log10 f: %g .. %g Hz",
	          lj->f[0], lj->f[LOOP_POINTS - 1]);
	char lt[80];
	if (isnan(lj->cross))
		snprintf(lt, sizeof lt, "locus of %s x0.01..100 (k)",
		         loop_gain_name(lj->locus_gain));
	else
		snprintf(lt, sizeof lt, "locus of %s (k): axis at x%.3g",
		         loop_gain_name(lj->locus_gain), lj->cross);
	if ((int)strlen(lt) > r.w - lw - 1 && !isnan(lj->cross)) /* shorter, whole */
		snprintf(lt, sizeof lt, "locus, %s (k): axis x%.3g", loop_gain_name(lj->locus_gain),
		         lj->cross);
	term_put(top, r.x + lw + 1, r.w - lw - 1, R_DIM, lt);
	locus(t, (struct rect){top + 1, r.x + lw + 1, h, r.w - lw - 1});
}

static bool loop_key(struct tui *t, int key)
{
	struct loop_state *ls = state(t);
	if (key == 'k') {
		ls->gain = (ls->gain + 1) % 5;
		refresh(t);
		return true;
	}
	if (key == 'g') {
		ls->rigid = !ls->rigid;
		refresh(t);
		return true;
	}
	return false;
}

static void loop_enter(struct tui *t)
{
	refresh(t);
}

/* The job's work, once it has finished, is what the view shows. */
static bool loop_poll(struct tui *t)
{
	struct loop_state *ls = state(t);
	if (ls->busy && atomic_load(&ls->job.finished)) {
		loop_join(&ls->job);
		ls->busy = false;
		ls->valid = true;
	}
	return ls->busy;
}

static void loop_finish(struct tui *t)
{
	loop_free(&state(t)->job);
}

const struct view_ops view_loop = {
    .name = "loop",
    .keys = "k the locus's gain (every loop, Kp, Ki, a_p, a_d); g rigid or flexible guideway",
    .state_size = sizeof(struct loop_state),
    .draw = loop_draw,
    .key = loop_key,
    .enter = loop_enter,
    .poll = loop_poll,
    .finish = loop_finish,
};
