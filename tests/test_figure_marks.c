/*
 * The figure layer's lines, marks and panel titles (figure_marks.c), asserted on the
 * PNG's pixels and the layout it reports: a horizontal line is drawn at its value's
 * row, a mark's ring at its point with its margin's bar down to y2, the labels inside
 * their panels and clear of one another, a line's y and a mark's bar taken into the
 * panel's range; panel titles sit over their own panels (small multiples), the panels
 * still apart.
 */
#include "figure.h"
#include "harness.h"

#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned char *read_png(FILE *f, int *w, int *h)
{
	rewind(f);
	png_image im;
	memset(&im, 0, sizeof im);
	im.version = PNG_IMAGE_VERSION;
	if (!png_image_begin_read_from_stdio(&im, f))
		return NULL;
	im.format = PNG_FORMAT_RGB;
	unsigned char *px = malloc(PNG_IMAGE_SIZE(im));
	if (px && !png_image_finish_read(&im, NULL, px, 0, NULL)) {
		free(px);
		return NULL;
	}
	*w = (int)im.width;
	*h = (int)im.height;
	return px;
}

static const unsigned char *pix(const unsigned char *px, int w, double x, double y)
{
	return px + ((size_t)floor(y) * (size_t)w + (size_t)floor(x)) * 3;
}

static bool dark(const unsigned char *p)
{
	return p[0] + p[1] + p[2] < 3 * 130;
}

static double px_x_log(const struct mg_fig_layout *l, double x)
{
	return l->left + log(x / l->x0) / log(l->x1 / l->x0) * (l->right - l->left);
}

static double px_y(const struct mg_fig_layout *l, int p, double y)
{
	return l->bottom[p] - (y - l->y0[p]) / (l->y1[p] - l->y0[p]) * (l->bottom[p] - l->top[p]);
}

static bool inside(const double *b, double x0, double y0, double x1, double y1)
{
	return b[2] > 0 && b[0] >= x0 && b[1] >= y0 && b[0] + b[2] <= x1 && b[1] + b[3] <= y1;
}

static bool apart(const double *a, const double *b)
{
	return !(a[0] < b[0] + b[2] && b[0] < a[0] + a[2] && a[1] < b[1] + b[3] &&
	         b[1] < a[1] + a[3]);
}

/* A Bode-like figure: a gain that crosses 0 dB falling, a phase that stays above -180 deg
 * (the -180 line must still be in range), a phase margin's mark with its bar. */
static void test_lines_and_marks(void)
{
	enum { N = 200 };
	double f[N], gain[N], phase[N];
	for (int i = 0; i < N; i++) {
		f[i] = 0.01 * pow(1e5, (double)i / (N - 1));     /* 0.01 to 1000 Hz */
		gain[i] = 20.0 - 20.0 * log10(1.0 + f[i] / 1.0); /* 0 dB near 9 Hz */
		phase[i] = -90.0 * f[i] / (f[i] + 1.0);          /* -90 at most */
	}
	double fc = pow(10.0, 1.0) - 1.0; /* 20 log10(1 + f) = 20: f = 9 Hz */
	double ph_c = -90.0 * fc / (fc + 1.0);
	struct mg_fig_series s[2] = {{"gain", f, gain, N, 0, 0}, {"phase", f, phase, N, 1, 0}};
	struct mg_fig_hline hl[2] = {{0, 0.0, "0 dB"}, {1, -180.0, "-180 deg"}};
	struct mg_fig_mark mk[2] = {{0, fc, 0.0, NAN, NULL},
	                            {1, fc, ph_c, -180.0, "phase margin 99 deg"}};
	struct mg_fig fig = {.title = "open loop",
	                     .xlabel = "frequency [Hz]",
	                     .panels = {{"gain [dB]", NULL}, {"phase [deg]", NULL}},
	                     .n_panels = 2,
	                     .series = s,
	                     .n_series = 2,
	                     .xlog = true,
	                     .hlines = hl,
	                     .n_hlines = 2,
	                     .marks = mk,
	                     .n_marks = 2};
	char err[512];
	struct mg_fig_layout l;
	FILE *fp = tmpfile();
	bool ok =
	    fp &&
	    mg_fig_write(
	        &fig,
	        &(struct mg_fig_page){
	            .format = MG_FIG_PNG, .file = fp, .width = 1600, .height = 1000, .dpi = 200},
	        &l, err, sizeof err);
	if (!mg_check(ok, "a Bode-like PNG: %s", ok ? "written" : err))
		return;
	int w, h;
	unsigned char *px = read_png(fp, &w, &h);
	fclose(fp);
	if (!mg_check(px != NULL, "the PNG reads back"))
		return;
	/* the -180 deg line is in the phase panel's range though the phase never goes there */
	mg_check(l.y0[1] < -180.0 && l.y1[1] > 0.0,
	         "the phase panel spans %.0f to %.0f deg: the -180 deg line in it", l.y0[1],
	         l.y1[1]);
	/* each line at its value's row, dashed dark along it (4 on, 2 off: 2/3 of the row) */
	for (int i = 0; i < 2; i++) {
		double want = px_y(&l, i, hl[i].y);
		int row = (int)floor(l.hline_y[i]), n = 0, on = 0;
		for (double x = l.left + 4; x < l.right - 4; x++, n++)
			on += dark(pix(px, w, x, row)) || dark(pix(px, w, x, row + 1)) ||
			      dark(pix(px, w, x, row - 1));
		mg_check(fabs(l.hline_y[i] - want) < 0.5 && on > 0.5 * n,
		         "the %s line at row %.1f (want %.1f), dark along %d of %d columns",
		         hl[i].label, l.hline_y[i], want, on, n);
	}
	/* the marks at their points; the margin's bar dark from the ring down to -180 deg */
	double X = px_x_log(&l, fc), Y0 = px_y(&l, 0, 0.0), Y1 = px_y(&l, 1, ph_c),
	       Yb = px_y(&l, 1, -180.0);
	mg_check(fabs(l.mark_at[0][0] - X) < 0.5 && fabs(l.mark_at[0][1] - Y0) < 0.5 &&
	             fabs(l.mark_at[1][0] - X) < 0.5 && fabs(l.mark_at[1][1] - Y1) < 0.5,
	         "the crossover's ring at (%.1f, %.1f), the margin's at (%.1f, %.1f): want (%.1f, "
	         "%.1f) and (%.1f, %.1f)",
	         l.mark_at[0][0], l.mark_at[0][1], l.mark_at[1][0], l.mark_at[1][1], X, Y0, X, Y1);
	int bar = 0, rows = 0;
	for (double y = Y1 + 12; y < Yb - 4; y++, rows++) /* below the ring, above the tick */
		bar += dark(pix(px, w, X, y)) || dark(pix(px, w, X - 1, y));
	mg_check(rows > 100 && bar == rows,
	         "the margin's bar is dark over %d of %d rows to -180 deg", bar, rows);
	/* the ring: dark at its radius (2.6 pt: 7.2 px at 200 dpi) on both sides, white inside */
	double r = 2.6 * 200.0 / 72.0;
	bool ring = dark(pix(px, w, X - r, Y0)) && dark(pix(px, w, X + r - 1, Y0)) &&
	            !dark(pix(px, w, X + 2, Y0 - 3));
	mg_check(ring, "the crossover's ring is drawn: dark at +-%.1f px, light inside", r);
	/* labels: the margin's inside its panel, clear of the lines' labels */
	mg_check(inside(l.mark_label[1], l.left, l.top[1], l.right, l.bottom[1]) &&
	             apart(l.mark_label[1], l.hline_label[1]) &&
	             inside(l.hline_label[0], l.left, l.top[0], l.right, l.bottom[0]) &&
	             inside(l.hline_label[1], l.left, l.top[1], l.right, l.bottom[1]) &&
	             l.mark_label[0][2] == 0,
	         "the labels inside their panels and apart; the unlabelled mark has none");
	free(px);
}

/* Six panels, each titled: the titles over their own panels, between the one above and
 * the panel, and no panel over another. */
static void test_panel_titles(void)
{
	enum { N = 101, P = 6 };
	double x[N], y[P][N];
	struct mg_fig_series s[P];
	char title[P][64];
	struct mg_fig fig = {
	    .title = "shapes", .xlabel = "x [m]", .n_panels = P, .series = s, .n_series = P};
	for (int p = 0; p < P; p++) {
		for (int i = 0; i < N; i++) {
			x[i] = 0.25 * i;
			y[p][i] = sin((p + 1) * 3.14159265358979 * i / (N - 1));
		}
		snprintf(title[p], sizeof title[p], "mode %d: f_n = %.4g Hz", p + 1,
		         6.4806 * (p + 1) * (p + 1));
		fig.panels[p] = (struct mg_fig_panel){"shape [1]", title[p]};
		s[p] = (struct mg_fig_series){title[p], x, y[p], N, p, 0};
	}
	char err[512];
	struct mg_fig_layout l;
	FILE *fp = tmpfile();
	bool ok =
	    fp &&
	    mg_fig_write(
	        &fig,
	        &(struct mg_fig_page){
	            .format = MG_FIG_PNG, .file = fp, .width = 1600, .height = 1480, .dpi = 200},
	        &l, err, sizeof err);
	if (!mg_check(ok, "six titled panels: %s", ok ? "written" : err))
		return;
	int w, h;
	unsigned char *px = read_png(fp, &w, &h);
	fclose(fp);
	int placed = 0, inked = 0;
	for (int p = 0; p < P; p++) {
		const double *b = l.panel_title[p];
		double above = p ? l.bottom[p - 1] : 0.0;
		placed += b[2] > 0 && b[1] >= above && b[1] + b[3] <= l.top[p] &&
		          fabs(b[0] - l.left) < 1.0 && (p == 0 || l.bottom[p - 1] < l.top[p]);
		int n = 0; /* the title's ink: dark pixels in its box */
		for (double yy = b[1]; yy < b[1] + b[3]; yy++)
			for (double xx = b[0]; xx < b[0] + b[2]; xx++)
				n += px && dark(pix(px, w, xx, yy));
		inked += n > 50;
	}
	mg_check(placed == P && inked == P,
	         "%d of %d titles between the panel above and their own, at its left edge; %d of "
	         "them inked",
	         placed, P, inked);
	free(px);
}

int main(void)
{
	test_lines_and_marks();
	test_panel_titles();
	return mg_check_done();
}
