/* Figures for reports with cairo (figure.h). */
#include "figure.h"
#include "figure_impl.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* The drawing is 576 units wide (8 in at 72 pt), whatever the surface: text keeps its
 * proportion to the figure. */
enum { UNITS_W = 576 };

bool mg_fig_format_of(const char *path, enum mg_fig_format *out)
{
	const char *dot = strrchr(path, '.');
	if (!dot || strchr(dot, '/'))
		return false;
	static const struct {
		const char *ext;
		enum mg_fig_format f;
	} ext[] = {{".png", MG_FIG_PNG}, {".svg", MG_FIG_SVG}, {".pdf", MG_FIG_PDF}};
	for (size_t i = 0; i < sizeof ext / sizeof ext[0]; i++)
		if (strcasecmp(dot, ext[i].ext) == 0) {
			*out = ext[i].f;
			return true;
		}
	return false;
}

/* ---- axes ---- */

static void data_range(const struct mg_fig *fg, int panel, bool xaxis, double *lo, double *hi)
{
	*lo = INFINITY;
	*hi = -INFINITY;
	for (int s = 0; s < fg->n_series; s++) {
		const struct mg_fig_series *se = &fg->series[s];
		if (!xaxis && se->panel != panel)
			continue;
		for (int i = 0; i < se->n; i++) {
			double v = xaxis ? se->x[i] : se->y[i];
			if (isfinite(v) && isfinite(se->x[i]) && isfinite(se->y[i]) &&
			    !(fg->xlog && !(se->x[i] > 0))) {
				*lo = fmin(*lo, v);
				*hi = fmax(*hi, v);
				for (int b = 0; !xaxis && b < fg->n_bands; b++) {
					const struct mg_fig_band *bd =
					    &fg->bands[b]; /* the band too */
					if (bd->series != s)
						continue;
					if (isfinite(bd->lo[i]))
						*lo = fmin(*lo, bd->lo[i]);
					if (isfinite(bd->hi[i]))
						*hi = fmax(*hi, bd->hi[i]);
				}
			}
		}
	}
	for (int h = 0; !xaxis && h < fg->n_limits; h++) /* a limit is in its panel's range */
		if (fg->limits[h].panel == panel && isfinite(fg->limits[h].y) && isfinite(*lo)) {
			*lo = fmin(*lo, fg->limits[h].y);
			*hi = fmax(*hi, fg->limits[h].y);
		}
	if (!isfinite(*lo)) {
		*lo = 0.0;
		*hi = 1.0;
	}
	if (*hi - *lo < 1e-12 * fmax(1.0, fabs(*hi))) {
		double d = fabs(*hi) > 0 ? 0.1 * fabs(*hi) : 1.0;
		*lo -= d;
		*hi += d;
	}
}

/* ---- the layout ---- */

/* series i repeats an earlier one of its panel, point for point: same[i] = j + 1 */
/* the largest gap between two series of the same points over their range; INFINITY if they
 * are not on the same x */
static double series_gap(const struct mg_fig_series *a, const struct mg_fig_series *b)
{
	if (a->panel != b->panel || a->n != b->n || a->n == 0)
		return INFINITY;
	double lo = INFINITY, hi = -INFINITY, gap = 0.0;
	for (int k = 0; k < a->n; k++) {
		if (a->x[k] != b->x[k] || isfinite(a->y[k]) != isfinite(b->y[k]))
			return INFINITY;
		if (!isfinite(a->y[k]))
			continue;
		lo = fmin(lo, fmin(a->y[k], b->y[k]));
		hi = fmax(hi, fmax(a->y[k], b->y[k]));
		gap = fmax(gap, fabs(a->y[k] - b->y[k]));
	}
	double range = hi > lo ? hi - lo : fmax(fabs(hi), 1e-300);
	return gap / range;
}

/*
 * Series i repeats an earlier one of its panel: same[i] = j + 1 when within 1e-6 of their
 * range (a CSV's six digits: identical), near[i] = j + 1 when within 1e-3 (a tenth of a
 * percent: one curve at any size a figure is printed), j the first such.
 */
static void find_identical(const struct mg_fig *fg, short *same, short *near)
{
	for (int i = 0; i < fg->n_series && i < MG_FIG_MAX_SERIES; i++) {
		same[i] = near[i] = 0;
		for (int j = 0; j < i && !same[i]; j++) {
			double g = series_gap(&fg->series[i], &fg->series[j]);
			if (g <= 1e-6)
				same[i] = (short)(j + 1);
			else if (g <= 1e-3 && !near[i])
				near[i] = (short)(j + 1);
		}
		if (same[i])
			near[i] = 0;
	}
}

static void measure_legends(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg,
                            struct frame *fr)
{
	font(cr, fo, false, FS_SMALL + 0.5);
	for (int p = 0; p < fg->n_panels; p++) {
		struct legend *lg = &fr->legend[p];
		lg->n = 0;
		lg->w = 0;
		if (fg->colorbar)
			continue;
		for (int s = 0; s < fg->n_series; s++)
			if (fg->series[s].panel == p && fg->series[s].label) {
				char buf[400];
				fig_legend_label(fg, fr, s, buf, sizeof buf);
				lg->w = fmax(lg->w, text_w(cr, buf));
				lg->entry[lg->n++] = s;
			}
		lg->w = fmin(lg->w, 0.6 * fr->W - 34) + 34; /* longer labels are cut */
		lg->h = lg->n * (FS_SMALL + 4) + 6;
		const char *yl = fg->panels[p].ylabel;
		if (lg->n == 1 && (fg->n_panels > 1 ||
		                   (yl && strncmp(yl, fg->series[lg->entry[0]].label,
		                                  strlen(fg->series[lg->entry[0]].label)) == 0)))
			lg->n = 0; /* one curve, named by its axis: no legend */
	}
}

/* data points of panel p inside the box: what a legend there would hide */
static int hidden_points(const struct mg_fig *fg, const struct frame *fr, int p, double x, double y,
                         double w, double h)
{
	int n = 0;
	for (int s = 0; s < fg->n_series; s++) {
		const struct mg_fig_series *se = &fg->series[s];
		if (se->panel != p)
			continue;
		int step = se->n > 2000 ? se->n / 2000 : 1;
		for (int i = 0; i < se->n; i += step) {
			double X = fig_px_x(fr, se->x[i]), Y = fig_px_y(fr, p, se->y[i]);
			n += X >= x - 2 && X <= x + w + 2 && Y >= y - 2 && Y <= y + h + 2;
		}
	}
	return n;
}

/* a corner free of data for each legend; false if some panel has none */
static bool place_legends_inside(const struct mg_fig *fg, struct frame *fr)
{
	for (int p = 0; p < fg->n_panels; p++) {
		struct legend *lg = &fr->legend[p];
		if (lg->n == 0)
			continue;
		double in = 4;
		double cx[4] = {fr->l.right - in - lg->w, fr->l.left + in, fr->l.right - in - lg->w,
		                fr->l.left + in};
		double cy[4] = {fr->l.top[p] + in, fr->l.top[p] + in, fr->l.bottom[p] - in - lg->h,
		                fr->l.bottom[p] - in - lg->h};
		int best = -1, best_n = 0;
		for (int c = 0; c < 4; c++) {
			if (lg->w > fr->l.right - fr->l.left - 2 * in ||
			    lg->h > fr->l.bottom[p] - fr->l.top[p] - 2 * in)
				break;
			int n = hidden_points(fg, fr, p, cx[c], cy[c], lg->w, lg->h);
			if (best < 0 || n < best_n) {
				best = c;
				best_n = n;
			}
		}
		if (best < 0 || best_n > 0)
			return false;
		lg->x = cx[best];
		lg->y = cy[best];
	}
	return true;
}

static double tick_label_width(cairo_t *cr, const struct fonts *fo, double lo, double hi)
{
	font(cr, fo, false, FS);
	struct ticks t;
	axis_ticks(lo, hi, false, 5, &t);
	double w = 0;
	for (int i = 0; i < t.n; i++)
		w = fmax(w, text_w(cr, t.label[i]));
	return w;
}

/* the reference lines' labels in rows, none over another: left to right, each label takes
 * the first row where it clears the one before */
static int label_rows(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg,
                      const struct frame *fr, int *row_of)
{
	font(cr, fo, false, FS_SMALL);
	double right[8];
	int rows = 0;
	for (int i = 0; i < fg->n_vlines; i++)
		row_of[i] = -1;
	for (;;) { /* the leftmost line not yet placed, then the next */
		int next = -1;
		for (int i = 0; i < fg->n_vlines; i++) {
			double x = fg->vlines[i].x;
			if (row_of[i] != -1 || !isfinite(x) || x < fr->l.x0 || x > fr->l.x1 ||
			    !fg->vlines[i].label)
				continue;
			if (next < 0 || x < fg->vlines[next].x)
				next = i;
		}
		if (next < 0)
			break;
		double X = fig_px_x(fr, fg->vlines[next].x), w = text_w(cr, fg->vlines[next].label);
		row_of[next] = -2; /* not placed: more than eight rows */
		int max_rows = (int)fmax(1, fmin(8, 0.15 * fr->H / (FS_SMALL + 2)));
		for (int r = 0; r < max_rows; r++) {
			if (r == rows)
				right[rows++] = -1e9;
			if (X - w / 2 > right[r] + 2) {
				row_of[next] = r;
				right[r] = X + w / 2;
				break;
			}
		}
	}
	return rows;
}

/* the axes' box from the margins the text needs; panels stacked with a gap */
static void layout(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg, struct frame *fr,
                   double right_extra, int rows)
{
	double tick_w = 0;
	for (int p = 0; p < fg->n_panels; p++)
		tick_w = fmax(tick_w, tick_label_width(cr, fo, fr->l.y0[p], fr->l.y1[p]));
	double titles = fig_panel_title_h(fg); /* each panel's own, over it */
	double top = PAD + (fg->title ? fr->title_lines * (FS_TITLE + 2) + PAD - 2 : 0) +
	             (fr->subtitle ? FS_SMALL + 5 : 0) + rows * (FS_SMALL + 2) + (rows ? 3 : 0) +
	             titles;
	double bottom = fr->H - PAD - FS - 4 - FS - 3 - (fg->note ? FS_SMALL + 4 : 0);
	fr->l.left = PAD + fr->ylabel_lines * (FS + 2) + 2 + tick_w + 5;
	fr->l.right = fr->W - PAD - right_extra - 4;
	double gap = FS * 0.9 + titles,
	       h = (bottom - top - gap * (fg->n_panels - 1)) / fg->n_panels;
	for (int p = 0; p < fg->n_panels; p++) {
		fr->l.top[p] = top + p * (h + gap);
		fr->l.bottom[p] = fr->l.top[p] + h;
	}
}

/* a label as one line, or two broken at its unit or at the last space that lets the first fit
 * room; false if even two lines do not fit */
static bool split_label(cairo_t *cr, const char *yl, double room, char *l1, char *l2, size_t n)
{
	snprintf(l1, n, "%s", yl);
	l2[0] = '\0';
	if (text_w(cr, yl) <= room)
		return true;
	const char *unit = strrchr(yl, '[');
	size_t cut = 0;
	for (size_t i = 1; yl[i]; i++) { /* the last space whose head fits */
		if (yl[i] != ' ')
			continue;
		char head[400];
		snprintf(head, sizeof head, "%.*s", (int)i, yl);
		if (text_w(cr, head) <= room)
			cut = i;
		else
			break;
	}
	if (unit && unit > yl && unit[-1] == ' ') { /* the unit alone on line 2 if that fits */
		char head[400];
		snprintf(head, sizeof head, "%.*s", (int)(unit - 1 - yl), yl);
		if (text_w(cr, head) <= room)
			cut = (size_t)(unit - 1 - yl);
	}
	if (cut == 0)
		return false;
	snprintf(l1, n, "%.*s", (int)cut, yl);
	snprintf(l2, n, "%s", yl + cut + 1);
	return text_w(cr, l2) <= room;
}

/* every panel's y label at 9 pt on one line, or two where a panel is shorter than its label,
 * or smaller (down to 7 pt) where two are not enough; what still does not fit is cut */
static void fit_ylabels(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg,
                        struct frame *fr)
{
	for (double fs = FS; fs >= 7.0 - 1e-9; fs -= 0.5) {
		font(cr, fo, false, fs);
		bool ok = true;
		for (int p = 0; p < fg->n_panels && ok; p++) {
			const char *yl = fg->panels[p].ylabel ? fg->panels[p].ylabel : "";
			double room = fr->l.bottom[p] - fr->l.top[p] + 4;
			ok = split_label(cr, yl, room, fr->ylabel[p], fr->ylabel2[p],
			                 sizeof fr->ylabel[p]);
			if (fr->ylabel2[p][0] && fr->ylabel_lines < 2)
				ok = false; /* needs the second line's room: laid out again */
		}
		fr->ylabel_fs = fs;
		if (ok)
			return;
		if (fr->ylabel_lines < 2 && fs == FS) {
			fr->ylabel_lines = 2; /* asked for; the caller lays out again */
			return;
		}
	}
	for (int p = 0; p < fg->n_panels; p++) { /* 7 pt and still too long: cut, keep the unit */
		double room = fr->l.bottom[p] - fr->l.top[p] + 4;
		const char *whole = fg->panels[p].ylabel ? fg->panels[p].ylabel : "";
		char l1[400], l2[400];
		split_label(cr, whole, room, l1, l2, sizeof l1);
		text_fit(cr, l1, room, fr->ylabel[p], sizeof fr->ylabel[p]);
		text_fit(cr, l2, room, fr->ylabel2[p], sizeof fr->ylabel2[p]);
		const char *unit = strrchr(whole, '[');
		if (unit && !strchr(fr->ylabel[p], '[') && !strchr(fr->ylabel2[p], '[')) {
			snprintf(fr->ylabel[p], sizeof fr->ylabel[p], "%s",
			         unit); /* the unit, always */
			fr->ylabel2[p][0] = '\0';
		}
	}
}

/* the title on one line with a margin to spare, or two broken at the space nearest its
 * middle: a title drawn from edge to edge reads as cramped */
static void fit_title(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg,
                      struct frame *fr)
{
	fr->title_lines = 1;
	fr->subtitle = false;
	if (fg->subtitle) {
		font(cr, fo, false, FS_SMALL);
		fr->subtitle = text_w(cr, fg->subtitle) * 0.7 <= fr->W - 2 * PAD;
	}
	if (!fg->title)
		return;
	font(cr, fo, true, FS_TITLE);
	snprintf(fr->title1, sizeof fr->title1, "%s", fg->title);
	fr->title2[0] = '\0';
	double room = fr->W - 2 * PAD;
	if (text_w(cr, fg->title) <= 0.9 * room)
		return;
	size_t len = strlen(fg->title), best = 0;
	for (size_t i = 1; i < len; i++)
		if (fg->title[i] == ' ' &&
		    (best == 0 || fabs((double)i - len / 2.0) < fabs((double)best - len / 2.0)))
			best = i;
	if (best == 0)
		return;
	snprintf(fr->title1, sizeof fr->title1, "%.*s", (int)best, fg->title);
	snprintf(fr->title2, sizeof fr->title2, "%s", fg->title + best + 1);
	fr->title_lines = 2;
}

static void plan(cairo_t *cr, const struct fonts *fo, const struct mg_fig *fg, struct frame *fr,
                 int *row_of)
{
	data_range(fg, 0, true, &fr->l.x0, &fr->l.x1);
	if (fr->xlog) { /* room for the markers at the ends, in decades */
		double d = log10(fr->l.x1 / fr->l.x0);
		fr->l.x0 /= pow(10.0, 0.02 * d);
		fr->l.x1 *= pow(10.0, 0.02 * d);
	} else {
		double dx = fr->l.x1 - fr->l.x0;
		fr->l.x0 -= 0.02 * dx;
		fr->l.x1 += 0.02 * dx;
	}
	for (int p = 0; p < fg->n_panels; p++) {
		data_range(fg, p, false, &fr->l.y0[p], &fr->l.y1[p]);
		fig_marks_range(fg, p, &fr->l.y0[p], &fr->l.y1[p]);
		double dy = fr->l.y1[p] - fr->l.y0[p];
		fr->l.y0[p] -= 0.06 * dy;
		fr->l.y1[p] += 0.06 * dy;
	}
	find_identical(fg, fr->same, fr->near);
	memcpy(fr->l.same, fr->same, sizeof fr->same);
	memcpy(fr->l.near, fr->near, sizeof fr->near);
	measure_legends(cr, fo, fg, fr);
	fr->ylabel_lines = 1;
	fit_title(cr, fo, fg, fr);
	double bar = fg->colorbar ? 12 + 6 + tick_label_width(cr, fo, 0, 1) + FS + 16 : 0;
	layout(cr, fo, fg, fr, bar, 0);
	fr->label_rows = label_rows(cr, fo, fg, fr, row_of);
	layout(cr, fo, fg, fr, bar, fr->label_rows);
	fr->l.legend_outside = !place_legends_inside(fg, fr);
	if (fr->l.legend_outside) {
		double w = 0;
		for (int p = 0; p < fg->n_panels; p++)
			w = fmax(w, fr->legend[p].n ? fr->legend[p].w : 0);
		layout(cr, fo, fg, fr, w + 4, 0);
		fr->label_rows = label_rows(cr, fo, fg, fr, row_of);
		layout(cr, fo, fg, fr, w + 4, fr->label_rows);
		for (int p = 0; p < fg->n_panels; p++) {
			fr->legend[p].x = fr->l.right + 6;
			fr->legend[p].y = fr->l.top[p];
		}
	}
	fit_ylabels(cr, fo, fg, fr);
	if (fr->ylabel_lines == 2) { /* the labels' second line takes room at the left */
		double right = fr->W - PAD - 4 - fr->l.right;
		layout(cr, fo, fg, fr, right, fr->label_rows);
		for (int p = 0; p < fg->n_panels && fr->l.legend_outside; p++)
			fr->legend[p].y = fr->l.top[p];
		if (!fr->l.legend_outside)
			place_legends_inside(fg, fr);
		fit_ylabels(cr, fo, fg, fr);
	}
}

static cairo_status_t to_file(void *closure, const unsigned char *data, unsigned int length)
{
	return fwrite(data, 1, length, closure) == length ? CAIRO_STATUS_SUCCESS
	                                                  : CAIRO_STATUS_WRITE_ERROR;
}

static bool check(const struct mg_fig *fg, char *err, size_t errlen)
{
	if (fg->n_panels < 1 || fg->n_panels > MG_FIG_MAX_PANELS) {
		snprintf(err, errlen, "%d panels: 1 to %d", fg->n_panels, MG_FIG_MAX_PANELS);
		return false;
	}
	if (fg->n_series > MG_FIG_MAX_SERIES) {
		snprintf(err, errlen, "%d series: at most %d", fg->n_series, MG_FIG_MAX_SERIES);
		return false;
	}
	if (fg->n_marks > MG_FIG_MAX_MARKS || fg->n_hlines > MG_FIG_MAX_HLINES) {
		snprintf(err, errlen, "%d marks and %d horizontal lines: at most %d and %d",
		         fg->n_marks, fg->n_hlines, MG_FIG_MAX_MARKS, MG_FIG_MAX_HLINES);
		return false;
	}
	for (int s = 0; s < fg->n_series; s++)
		if (fg->series[s].panel < 0 || fg->series[s].panel >= fg->n_panels) {
			snprintf(err, errlen, "series %d: panel %d of %d", s, fg->series[s].panel,
			         fg->n_panels);
			return false;
		}
	return true;
}

/* px (PNG) or pt (SVG, PDF) of the surface over the drawing's units */
static void scale_of(struct mg_fig_layout *l, double k)
{
	l->left *= k;
	l->right *= k;
	l->lw *= k;
	for (int p = 0; p < MG_FIG_MAX_PANELS; p++) {
		l->top[p] *= k;
		l->bottom[p] *= k;
		for (int c = 0; c < 4; c++)
			l->legend[p][c] *= k;
	}
	for (int i = 0; i < l->n_labels; i++)
		for (int c = 0; c < 4; c++)
			l->label[i][c] *= k;
	for (int i = 0; i < 4 * MG_FIG_MAX_PANELS; i++)
		(&l->panel_title[0][0])[i] *= k;
	for (int i = 0; i < MG_FIG_MAX_HLINES; i++) {
		l->hline_y[i] *= k;
		for (int c = 0; c < 4; c++)
			l->hline_label[i][c] *= k;
	}
	for (int i = 0; i < MG_FIG_MAX_MARKS; i++)
		for (int c = 0; c < 4; c++) {
			if (c < 2)
				l->mark_at[i][c] *= k;
			l->mark_label[i][c] *= k;
		}
}

bool mg_fig_write(const struct mg_fig *fg, const struct mg_fig_page *page,
                  struct mg_fig_layout *out, char *err, size_t errlen)
{
	enum mg_fig_format format = page->format;
	FILE *f = page->file;
	int width = page->width, height = page->height;
	double dpi = page->dpi;
	if (!check(fg, err, errlen))
		return false;
	struct fonts fo;
	if (!fonts_open(&fo, err, errlen)) {
		fonts_close(&fo);
		return false;
	}
	cairo_surface_t *sf =
	    format == MG_FIG_PNG   ? cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)
	    : format == MG_FIG_SVG ? cairo_svg_surface_create_for_stream(to_file, f, width, height)
	                           : cairo_pdf_surface_create_for_stream(to_file, f, width, height);
	cairo_t *cr = cairo_create(sf);
	/* glyph advances unhinted: the layout the same at any resolution (a label that fits at
	 * 200 dpi fits at 300) */
	cairo_font_options_t *fopt = cairo_font_options_create();
	cairo_font_options_set_hint_metrics(fopt, CAIRO_HINT_METRICS_OFF);
	cairo_set_font_options(cr, fopt);
	cairo_font_options_destroy(fopt);
	/* drawn in pt: a PNG's px are dpi / 72 of them, SVG's and PDF's are pt */
	double k = format == MG_FIG_PNG ? (dpi > 0 ? dpi : 100.0) / 72.0 : 1.0;
	cairo_scale(cr, k, k);
	struct frame fr;
	memset(&fr, 0, sizeof fr);
	fr.W = width / k;
	fr.H = height / k;
	fr.xlog = fg->xlog;
	fr.lw = fmax(0.5, 1.4 - 0.07 * (fg->n_series - 1)); /* thinner as curves crowd */
	int row_of[256];
	int *rows = fg->n_vlines <= 256 ? row_of : calloc((size_t)fg->n_vlines, sizeof *rows);
	bool ok = rows != NULL;
	if (ok) {
		plan(cr, &fo, fg, &fr, rows);
		fig_draw(cr, &fo, fg, &fr, rows);
	}
	cairo_show_page(cr);
	cairo_status_t st = cairo_status(cr);
	cairo_destroy(cr);
	bool written = true;
	if (ok && st == CAIRO_STATUS_SUCCESS && format == MG_FIG_PNG)
		written = png_write_surface(sf, dpi > 0 ? dpi : 100.0, f, err, errlen);
	cairo_surface_finish(sf);
	if (st == CAIRO_STATUS_SUCCESS)
		st = cairo_surface_status(sf);
	cairo_surface_destroy(sf);
	fonts_close(&fo);
	if (rows != row_of)
		free(rows);
	if (!ok) {
		snprintf(err, errlen, "out of memory");
		return false;
	}
	if (!written)
		return false;
	if (st != CAIRO_STATUS_SUCCESS) {
		snprintf(err, errlen, "cairo: %s", cairo_status_to_string(st));
		return false;
	}
	if (out) {
		fr.l.lw = fr.lw;
		for (int p = 0; p < fg->n_panels; p++) {
			const struct legend *lg = &fr.legend[p];
			double box[4] = {lg->x, lg->y, lg->n ? lg->w : 0, lg->h};
			memcpy(fr.l.legend[p], box, sizeof box);
		}
		*out = fr.l;
		scale_of(out, k);
	}
	return true;
}
