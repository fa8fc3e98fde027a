/* Figures for reports with cairo (figure.h): drawing what figure.c has laid out. */
#include "figure.h"
#include "figure_impl.h"

#include <cairo.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- drawing ---- */

static void draw_panel_axes(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg,
                            const struct frame *fr, int p)
{
	double L = fr->l.left, R = fr->l.right, T = fr->l.top[p], B = fr->l.bottom[p];
	struct ticks yt, xt; /* as many as there is room for: a label per 2.5 lines, 6 ems */
	int ny = (int)fmin(5, fmax(2, (B - T) / (2.5 * FS)));
	int nx = (int)fmin(7, fmax(2, (R - L) / (6 * FS)));
	axis_ticks(fr->l.y0[p], fr->l.y1[p], false, ny, &yt);
	axis_ticks(fr->l.x0, fr->l.x1, fr->xlog, nx, &xt);
	cairo_set_line_width(cr, 0.5);
	cairo_set_dash(cr, NULL, 0, 0);
	cairo_set_source_rgb(cr, 0.88, 0.88, 0.90);
	for (int i = 0; i < yt.n; i++) {
		cairo_move_to(cr, L, fig_px_y(fr, p, yt.v[i]));
		cairo_line_to(cr, R, fig_px_y(fr, p, yt.v[i]));
	}
	for (int i = 0; i < xt.n; i++) {
		cairo_move_to(cr, fig_px_x(fr, xt.v[i]), T);
		cairo_line_to(cr, fig_px_x(fr, xt.v[i]), B);
	}
	cairo_stroke(cr);
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
	cairo_set_line_width(cr, 0.8);
	cairo_rectangle(cr, L, T, R - L, B - T);
	cairo_stroke(cr);
	font(cr, fo, false, FS);
	for (int i = 0; i < yt.n; i++) {
		double y = fig_px_y(fr, p, yt.v[i]);
		cairo_move_to(cr, L - 3, y);
		cairo_line_to(cr, L, y);
		cairo_stroke(cr);
		text_at(cr, yt.label[i], L - 5, y, 1.0, 0.5);
	}
	bool last = p == fg->n_panels - 1;
	for (int i = 0; i < xt.n; i++) {
		double x = fig_px_x(fr, xt.v[i]);
		cairo_move_to(cr, x, B);
		cairo_line_to(cr, x, B + 3);
		cairo_stroke(cr);
		if (last)
			text_at(cr, xt.label[i], x, B + 5, 0.5, 0.0);
	}
	for (int line = 0; line < 2; line++) { /* rotated, centred on the panel, one size */
		const char *text = line ? fr->ylabel2[p] : fr->ylabel[p];
		if (!text[0])
			continue;
		cairo_save(cr);
		cairo_translate(cr, PAD + FS * 0.8 + line * (FS + 2), (T + B) / 2);
		cairo_rotate(cr, -PI / 2);
		font(cr, fo, false, fr->ylabel_fs);
		text_at(cr, text, 0, 0, 0.5, 1.0);
		cairo_restore(cr);
	}
}

/* style index of series s among its panel's: the colour, then the dash and the marker */
static int rank_in_panel(const struct mg_fig *fg, int s)
{
	int r = 0;
	for (int i = 0; i < s; i++)
		r += fg->series[i].panel == fg->series[s].panel;
	return r;
}

/* Series of more points than this are dense (a time history): their markers would be a
 * smear, so they have none and are told apart by colour alone. */
enum { MARKED_MAX_POINTS = 120 };

/* The dash of series s of rank r: solid while the colours last, dashed in their second
 * round, and one step more for a series that repeats an earlier one (both must show). */
static int dash_of(const struct frame *fr, int s, int r)
{
	return r / 10 + (fr->same[s] ? 1 : 0);
}

/* Whether series s of its panel's in_panel gets markers: it is one of several and sparse. */
static bool marked(const struct mg_fig *fg, int s, int in_panel)
{
	return !fg->colorbar && in_panel > 1 && fg->series[s].n <= MARKED_MAX_POINTS;
}

static int series_in_panel(const struct mg_fig *fg, int p)
{
	int n = 0;
	for (int i = 0; i < fg->n_series; i++)
		n += fg->series[i].panel == p;
	return n;
}

static void draw_series(cairo_t *cr, const struct mg_fig *fg, const struct frame *fr, int s,
                        double vlo, double vhi)
{
	const struct mg_fig_series *se = &fg->series[s];
	int p = se->panel, r = rank_in_panel(fg, s);
	unsigned char rgb[3];
	if (fg->colorbar)
		mg_fig_colormap(vhi > vlo ? (se->value - vlo) / (vhi - vlo) : 0.5, rgb);
	else
		mg_fig_color(r, rgb);
	cairo_save(cr);
	cairo_rectangle(cr, fr->l.left, fr->l.top[p] - 6, fr->l.right - fr->l.left,
	                fr->l.bottom[p] - fr->l.top[p] + 12);
	cairo_clip(cr);
	for (int b = 0; b < fg->n_bands; b++)
		if (fg->bands[b].series == s)
			fig_draw_band(cr, fr, se, &fg->bands[b], rgb);
	fig_set_rgb(cr, rgb);
	cairo_set_line_width(cr, fr->lw);
	cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
	fig_set_dash(cr, fg->colorbar ? 0 : dash_of(fr, s, r), fr->lw);
	bool pen = false;
	for (int i = 0; i < se->n; i++) {
		if (!isfinite(se->y[i]) || !isfinite(se->x[i]) || (fr->xlog && !(se->x[i] > 0))) {
			pen = false; /* a gap; on a log axis x <= 0 is nowhere */
			continue;
		}
		double X = fig_px_x(fr, se->x[i]), Y = fig_px_y(fr, p, se->y[i]);
		if (pen)
			cairo_line_to(cr, X, Y);
		else
			cairo_move_to(cr, X, Y);
		pen = true;
	}
	cairo_stroke(cr);
	/* markers about 12 a curve, each series offset so that coinciding curves show both; a
	 * lone curve needs none to be told apart, nor a dense one */
	int in_panel = series_in_panel(fg, p);
	if (marked(fg, s, in_panel)) {
		cairo_set_dash(cr, NULL, 0, 0);
		int every = se->n > 12 ? se->n / 12 : 1;
		int offset = every > 1 ? r * every / (in_panel > 0 ? in_panel : 1) % every : 0;
		double mr = 1.2 + 1.4 * fr->lw;
		cairo_new_path(cr); /* every marker of the series one path */
		for (int i = offset; i < se->n; i += every)
			if (isfinite(se->y[i]) && isfinite(se->x[i]) &&
			    !(fr->xlog && !(se->x[i] > 0)))
				fig_marker(cr, r, fig_px_x(fr, se->x[i]), fig_px_y(fr, p, se->y[i]),
				           mr);
		cairo_set_source_rgb(cr, 1, 1, 1);
		cairo_fill_preserve(cr);
		fig_set_rgb(cr, rgb);
		cairo_set_line_width(cr, 0.8 * fr->lw);
		cairo_stroke(cr);
	}
	cairo_restore(cr);
}

static void draw_legend(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg,
                        const struct frame *fr, int p)
{
	const struct legend *lg = &fr->legend[p];
	if (lg->n == 0)
		return;
	cairo_set_dash(cr, NULL, 0, 0);
	cairo_rectangle(cr, lg->x, lg->y, lg->w, lg->h);
	cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
	cairo_fill_preserve(cr);
	cairo_set_source_rgb(cr, 0.75, 0.75, 0.78);
	cairo_set_line_width(cr, 0.5);
	cairo_stroke(cr);
	font(cr, fo, false, FS_SMALL + 0.5);
	for (int e = 0; e < lg->n; e++) {
		int s = lg->entry[e], r = rank_in_panel(fg, s);
		double y = lg->y + 3 + (e + 0.5) * (FS_SMALL + 4), x = lg->x + 4;
		unsigned char rgb[3];
		mg_fig_color(r, rgb);
		fig_set_rgb(cr, rgb);
		cairo_set_line_width(cr, fr->lw);
		fig_set_dash(cr, dash_of(fr, s, r), fr->lw);
		cairo_move_to(cr, x, y);
		cairo_line_to(cr, x + 22, y);
		cairo_stroke(cr);
		cairo_set_dash(cr, NULL, 0, 0);
		if (marked(fg, s, series_in_panel(fg, p))) {
			fig_marker(cr, r, x + 11, y, 1.2 + 1.4 * fr->lw);
			cairo_set_source_rgb(cr, 1, 1, 1);
			cairo_fill_preserve(cr);
			fig_set_rgb(cr, rgb);
			cairo_set_line_width(cr, 0.8 * fr->lw);
			cairo_stroke(cr);
		}
		char buf[400], cut[400];
		fig_legend_label(fg, fr, s, buf, sizeof buf);
		text_fit(cr, buf, lg->w - 34, cut, sizeof cut);
		cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
		text_at(cr, cut, x + 26, y, 0.0, 0.5);
	}
}

static void draw_vlines(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg,
                        struct frame *fr, const int *row_of)
{
	font(cr, fo, false, FS_SMALL);
	for (int i = 0; i < fg->n_vlines; i++) {
		double x = fg->vlines[i].x;
		if (!isfinite(x) || x < fr->l.x0 || x > fr->l.x1)
			continue;
		double X = fig_px_x(fr, x);
		cairo_set_source_rgb(cr, 0.45, 0.45, 0.50);
		cairo_set_line_width(cr, 0.6);
		cairo_set_dash(cr, (double[]){3, 2}, 2, 0);
		for (int p = 0; p < fg->n_panels; p++) {
			cairo_move_to(cr, X, fr->l.top[p]);
			cairo_line_to(cr, X, fr->l.bottom[p]);
		}
		cairo_stroke(cr);
		cairo_set_dash(cr, NULL, 0, 0);
		if (row_of[i] >= 0) {
			double y = fr->l.top[0] - 3 - fig_panel_title_h(fg) -
			           (fr->label_rows - 1 - row_of[i]) * (FS_SMALL + 2);
			cairo_set_source_rgb(cr, 0.30, 0.30, 0.35);
			text_at(cr, fg->vlines[i].label, X, y, 0.5, 1.0);
			if (fr->l.n_labels < 64) {
				double w = text_w(cr, fg->vlines[i].label);
				double *b = fr->l.label[fr->l.n_labels++];
				b[0] = X - w / 2;
				b[1] = y - FS_SMALL * 0.75;
				b[2] = w;
				b[3] = FS_SMALL * 0.75;
			}
		}
	}
}

/* Where a criterion fails: its x ranges shaded a light red under the curves. */
static void draw_xbands(cairo_t *cr, const struct mg_fig *fg, const struct frame *fr)
{
	for (int i = 0; i < fg->n_xbands; i++) {
		const struct mg_fig_xband *b = &fg->xbands[i];
		if (b->panel < 0 || b->panel >= fg->n_panels || !(b->x1 >= b->x0))
			continue;
		double x0 = fmax(b->x0, fr->l.x0), x1 = fmin(b->x1, fr->l.x1);
		if (!(x1 >= x0))
			continue;
		double X0 = fig_px_x(fr, x0), X1 = fig_px_x(fr, x1);
		cairo_set_source_rgba(cr, 0.85, 0.15, 0.15, 0.15);
		cairo_rectangle(cr, X0, fr->l.top[b->panel], fmax(X1 - X0, 1.0),
		                fr->l.bottom[b->panel] - fr->l.top[b->panel]);
		cairo_fill(cr);
	}
}

/* A limit: a red line across its panel, its label above the line's right end. */
static void draw_limits(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg,
                        const struct frame *fr)
{
	font(cr, fo, false, FS_SMALL);
	for (int i = 0; i < fg->n_limits; i++) {
		const struct mg_fig_limit *h = &fg->limits[i];
		if (h->panel < 0 || h->panel >= fg->n_panels || !isfinite(h->y))
			continue;
		double Y = fig_px_y(fr, h->panel, h->y);
		cairo_set_source_rgb(cr, 0.80, 0.10, 0.10);
		cairo_set_line_width(cr, 1.0);
		cairo_move_to(cr, fr->l.left, Y);
		cairo_line_to(cr, fr->l.right, Y);
		cairo_stroke(cr);
		if (h->label)
			text_at(cr, h->label, fr->l.right - 4, Y - 2, 1.0, 1.0);
	}
}

static void draw_colorbar(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg,
                          const struct frame *fr, double vlo, double vhi)
{
	double x = fr->l.right + 12, w = 10, T = fr->l.top[0], B = fr->l.bottom[fg->n_panels - 1];
	for (int i = 0; i < 64; i++) {
		unsigned char rgb[3];
		mg_fig_colormap((i + 0.5) / 64, rgb);
		fig_set_rgb(cr, rgb);
		double y0 = B - (i + 1) * (B - T) / 64, y1 = B - i * (B - T) / 64;
		cairo_rectangle(cr, x, y0, w, y1 - y0 + 0.3);
		cairo_fill(cr);
	}
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
	cairo_set_line_width(cr, 0.6);
	cairo_rectangle(cr, x, T, w, B - T);
	cairo_stroke(cr);
	if (!(vhi > vlo))
		vhi = vlo + 1;
	struct ticks t;
	axis_ticks(vlo, vhi, false, 5, &t);
	font(cr, fo, false, FS);
	for (int i = 0; i < t.n; i++) {
		double y = B - (t.v[i] - vlo) / (vhi - vlo) * (B - T);
		cairo_move_to(cr, x + w, y);
		cairo_line_to(cr, x + w + 3, y);
		cairo_stroke(cr);
		text_at(cr, t.label[i], x + w + 5, y, 0.0, 0.5);
	}
	cairo_save(cr);
	cairo_translate(cr, fr->W - PAD - 2, (T + B) / 2);
	cairo_rotate(cr, -PI / 2);
	text_at(cr, fg->colorbar, 0, 0, 0.5, 0.0);
	cairo_restore(cr);
}

void fig_draw(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg, struct frame *fr,
              const int *row_of)
{
	cairo_set_source_rgb(cr, 1, 1, 1);
	cairo_paint(cr);
	double vlo = INFINITY, vhi = -INFINITY;
	for (int s = 0; s < fg->n_series; s++) {
		vlo = fmin(vlo, fg->series[s].value);
		vhi = fmax(vhi, fg->series[s].value);
	}
	for (int p = 0; p < fg->n_panels; p++)
		draw_panel_axes(cr, fo, fg, fr, p);
	draw_xbands(cr, fg, fr);
	draw_vlines(cr, fo, fg, fr, row_of);
	draw_limits(cr, fo, fg, fr);
	for (int s = 0; s < fg->n_series; s++)
		draw_series(cr, fg, fr, s, vlo, vhi);
	fig_draw_marks(cr, fo, fg, fr);
	for (int p = 0; p < fg->n_panels; p++)
		draw_legend(cr, fo, fg, fr, p);
	if (fg->colorbar)
		draw_colorbar(cr, fo, fg, fr, vlo, vhi);
	cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
	double centre = (fr->l.left + fr->l.right) / 2; /* over the axes, inside the figure */
	for (int line = 0; fg->title && line < fr->title_lines; line++) {
		const char *text = line ? fr->title2 : fr->title1;
		font(cr, fo, true, FS_TITLE);
		double w = text_w(cr, text), room = fr->W - 2 * PAD;
		if (w > room)
			font(cr, fo, true, FS_TITLE * room / w);
		w = fmin(w, room);
		text_at(cr, text, fmin(fmax(centre, PAD + w / 2), fr->W - PAD - w / 2),
		        PAD + line * (FS_TITLE + 2), 0.5, 0.0);
	}
	if (fg->subtitle && fr->subtitle) { /* not when it would shrink past reading */
		font(cr, fo, false, FS_SMALL);
		double w = text_w(cr, fg->subtitle), room = fr->W - 2 * PAD;
		if (w > room)
			font(cr, fo, false, FS_SMALL * room / w);
		w = fmin(w, room);
		text_at(cr, fg->subtitle, fmin(fmax(centre, PAD + w / 2), fr->W - PAD - w / 2),
		        PAD + (fg->title ? fr->title_lines * (FS_TITLE + 2) + PAD - 2 : 0), 0.5,
		        0.0);
	}
	font(cr, fo, false, FS);
	double B = fr->l.bottom[fg->n_panels - 1];
	if (fg->xlabel)
		text_at(cr, fg->xlabel, (fr->l.left + fr->l.right) / 2, B + 5 + FS + 4, 0.5, 0.0);
	if (fg->note) {
		font(cr, fo, false, FS_SMALL);
		text_at(cr, fg->note, fr->l.left, fr->H - PAD - FS_SMALL, 0.0, 0.0);
	}
}
