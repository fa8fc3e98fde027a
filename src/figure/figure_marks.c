/*
 * Figures for reports with cairo (figure.h): what is drawn on the axes besides the
 * series: horizontal reference lines (a Bode plot's 0 dB and -180 deg), marked points
 * with their labels (its crossovers and margins), and the panels' own titles (small
 * multiples, each named).
 */
#include "figure.h"
#include "figure_impl.h"

#include <cairo.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

double fig_panel_title_h(const struct mg_fig *fg)
{
	for (int p = 0; p < fg->n_panels; p++)
		if (fg->panels[p].title)
			return FS_SMALL + 5;
	return 0.0;
}

void fig_marks_range(const struct mg_fig *fg, int p, double *lo, double *hi)
{
	for (int i = 0; i < fg->n_hlines && i < MG_FIG_MAX_HLINES; i++)
		if (fg->hlines[i].panel == p && isfinite(fg->hlines[i].y)) {
			*lo = fmin(*lo, fg->hlines[i].y);
			*hi = fmax(*hi, fg->hlines[i].y);
		}
	for (int i = 0; i < fg->n_marks && i < MG_FIG_MAX_MARKS; i++) {
		const struct mg_fig_mark *m = &fg->marks[i];
		if (m->panel != p || !isfinite(m->y))
			continue;
		*lo = fmin(*lo, m->y);
		*hi = fmax(*hi, m->y);
		if (isfinite(m->y2)) {
			*lo = fmin(*lo, m->y2);
			*hi = fmax(*hi, m->y2);
		}
	}
}

static void box_set(double *b, double x, double y, double w, double h)
{
	b[0] = x, b[1] = y, b[2] = w, b[3] = h;
}

static bool box_hits(const double *a, const double *b)
{
	return a[2] > 0 && b[2] > 0 && a[0] < b[0] + b[2] && b[0] < a[0] + a[2] &&
	       a[1] < b[1] + b[3] && b[1] < a[1] + a[3];
}

/* The series points of panel p inside the box (x, y, w, h): what a label there would hide,
 * the segments between points included (sampled at a quarter of the box's width). */
static int points_in(const struct mg_fig *fg, const struct frame *fr, int p, double x, double y,
                     double w, double h)
{
	int n = 0;
	for (int s = 0; s < fg->n_series; s++) {
		const struct mg_fig_series *se = &fg->series[s];
		if (se->panel != p)
			continue;
		for (int i = 0; i + 1 < se->n; i++) {
			if (!isfinite(se->y[i]) || !isfinite(se->y[i + 1]) ||
			    (fr->xlog && !(se->x[i] > 0 && se->x[i + 1] > 0)))
				continue;
			double X0 = fig_px_x(fr, se->x[i]), Y0 = fig_px_y(fr, p, se->y[i]);
			double X1 = fig_px_x(fr, se->x[i + 1]), Y1 = fig_px_y(fr, p, se->y[i + 1]);
			int steps = 1 + (int)(fabs(X1 - X0) / (0.25 * w + 1e-9));
			for (int k = 0; k <= steps && steps < 1000; k++) {
				double X = X0 + (X1 - X0) * k / steps,
				       Y = Y0 + (Y1 - Y0) * k / steps;
				n += X >= x && X <= x + w && Y >= y && Y <= y + h;
			}
		}
	}
	return n;
}

static void draw_hlines(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg,
                        struct frame *fr)
{
	font(cr, fo, false, FS_SMALL);
	for (int i = 0; i < MG_FIG_MAX_HLINES; i++) {
		fr->l.hline_y[i] = NAN;
		box_set(fr->l.hline_label[i], 0, 0, 0, 0);
	}
	for (int i = 0; i < fg->n_hlines && i < MG_FIG_MAX_HLINES; i++) {
		const struct mg_fig_hline *h = &fg->hlines[i];
		if (h->panel < 0 || h->panel >= fg->n_panels || !isfinite(h->y))
			continue;
		double Y = fig_px_y(fr, h->panel, h->y);
		cairo_set_source_rgb(cr, 0.25, 0.25, 0.30);
		cairo_set_line_width(cr, 0.7);
		cairo_set_dash(cr, (double[]){4, 2}, 2, 0);
		cairo_move_to(cr, fr->l.left, Y);
		cairo_line_to(cr, fr->l.right, Y);
		cairo_stroke(cr);
		cairo_set_dash(cr, NULL, 0, 0);
		fr->l.hline_y[i] = Y;
		if (!h->label)
			continue;
		/* at an end of the line, above it or below, where it hides the fewest points */
		double w = text_w(cr, h->label), th = FS_SMALL * 0.75, x = 0, y = 0;
		int best = -1;
		for (int k = 0; k < 4; k++) {
			double bx = k & 1 ? fr->l.left + 3 : fr->l.right - 3 - w;
			double by = k & 2 ? Y + 2 : Y - 2 - th;
			if (by < fr->l.top[h->panel] || by + th > fr->l.bottom[h->panel])
				continue;
			int n = points_in(fg, fr, h->panel, bx - 1, by - 1, w + 2, th + 2);
			if (best < 0 || n < best) {
				best = n;
				x = bx;
				y = by;
			}
		}
		if (best < 0)
			continue;
		cairo_set_source_rgb(cr, 1, 1,
		                     1); /* a backing, so a curve under it does not hide it */
		cairo_rectangle(cr, x - 1, y - 1, w + 2, th + 2);
		cairo_fill(cr);
		cairo_set_source_rgb(cr, 0.25, 0.25, 0.30);
		text_at(cr, h->label, x, y + th, 0.0, 1.0);
		box_set(fr->l.hline_label[i], x, y, w, FS_SMALL * 0.75);
	}
}

/* Where mark i's label goes: right of and above the ring, else left, else below; the first
 * that stays in the panel and clears the labels placed before. */
static void place_mark_label(const struct frame *fr, int p, int i, double X, double Y, double w,
                             double *out)
{
	double h = FS_SMALL * 0.75 + 2, r = 4.5;
	const double try_x[4] = {X + r, X - r - w, X + r, X - r - w};
	const double try_y[4] = {Y - r - h, Y - r - h, Y + r, Y + r};
	for (int k = 0; k < 4; k++) {
		double b[4] = {try_x[k], try_y[k], w, h};
		bool in = b[0] >= fr->l.left + 1 && b[0] + w <= fr->l.right - 1 &&
		          b[1] >= fr->l.top[p] + 1 && b[1] + h <= fr->l.bottom[p] - 1;
		bool clear = true;
		for (int j = 0; j < i && clear; j++)
			clear = !box_hits(b, fr->l.mark_label[j]);
		for (int j = 0; j < MG_FIG_MAX_HLINES && clear; j++)
			clear = !box_hits(b, fr->l.hline_label[j]);
		if ((in && clear) || k == 3) {
			memcpy(out, b, sizeof b);
			return;
		}
	}
}

static void draw_marks(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg,
                       struct frame *fr)
{
	font(cr, fo, false, FS_SMALL);
	for (int i = 0; i < MG_FIG_MAX_MARKS; i++) {
		fr->l.mark_at[i][0] = fr->l.mark_at[i][1] = NAN;
		box_set(fr->l.mark_label[i], 0, 0, 0, 0);
	}
	for (int i = 0; i < fg->n_marks && i < MG_FIG_MAX_MARKS; i++) {
		const struct mg_fig_mark *m = &fg->marks[i];
		if (m->panel < 0 || m->panel >= fg->n_panels || !isfinite(m->x) ||
		    !isfinite(m->y) || (fr->xlog && !(m->x > 0)))
			continue;
		double X = fig_px_x(fr, m->x), Y = fig_px_y(fr, m->panel, m->y);
		cairo_set_source_rgb(cr, 0.10, 0.10, 0.12);
		if (isfinite(m->y2)) { /* the margin's length, with a tick at its far end */
			double Y2 = fig_px_y(fr, m->panel, m->y2);
			cairo_set_line_width(cr, 1.2);
			cairo_move_to(cr, X, Y);
			cairo_line_to(cr, X, Y2);
			cairo_move_to(cr, X - 3, Y2);
			cairo_line_to(cr, X + 3, Y2);
			cairo_stroke(cr);
		}
		cairo_set_line_width(cr, 1.0);
		cairo_new_sub_path(cr);
		cairo_arc(cr, X, Y, 2.6, 0, 2 * PI);
		cairo_set_source_rgb(cr, 1, 1, 1);
		cairo_fill_preserve(cr);
		cairo_set_source_rgb(cr, 0.10, 0.10, 0.12);
		cairo_stroke(cr);
		fr->l.mark_at[i][0] = X;
		fr->l.mark_at[i][1] = Y;
		if (!m->label)
			continue;
		double b[4];
		place_mark_label(fr, m->panel, i, X, Y, text_w(cr, m->label), b);
		cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
		cairo_rectangle(cr, b[0] - 1, b[1], b[2] + 2, b[3]);
		cairo_fill(cr);
		cairo_set_source_rgb(cr, 0.10, 0.10, 0.12);
		text_at(cr, m->label, b[0], b[1] + b[3] - 1.5, 0.0, 1.0);
		memcpy(fr->l.mark_label[i], b, sizeof b);
	}
}

static void draw_panel_titles(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg,
                              struct frame *fr)
{
	font(cr, fo, true, FS_SMALL + 0.5);
	for (int p = 0; p < fg->n_panels; p++) {
		box_set(fr->l.panel_title[p], 0, 0, 0, 0);
		const char *t = fg->panels[p].title;
		if (!t)
			continue;
		char cut[400];
		text_fit(cr, t, fr->l.right - fr->l.left, cut, sizeof cut);
		double y = fr->l.top[p] - 2.5;
		cairo_set_source_rgb(cr, 0.10, 0.10, 0.12);
		text_at(cr, cut, fr->l.left, y, 0.0, 1.0);
		box_set(fr->l.panel_title[p], fr->l.left, y - (FS_SMALL + 0.5) * 0.75,
		        text_w(cr, cut), (FS_SMALL + 0.5) * 0.75);
	}
}

void fig_draw_marks(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg, struct frame *fr)
{
	draw_panel_titles(cr, fo, fg, fr);
	draw_hlines(cr, fo, fg, fr);
	draw_marks(cr, fo, fg, fr);
}
