/*
 * The figure layer (src/figure), asserted on what it drew: the pixels of a
 * PNG where the data put them, the layout it reports (panels, legend,
 * reference labels, line width), an SVG read back as XML elsewhere
 * (test_figure_cli.sh) and a PDF's page size; a limit's line (red, across its panel, in
 * its range) and a failing band's shade (light red over x0..x1 only: M-9.9's plot).
 */
#include "figure.h"
#include "harness.h"

#include <math.h>
#include <png.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* the PNG written to f, decoded: RGB rows from the top */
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

/* fig drawn as a W x H px PNG at dpi, its pixels read back (free them; NULL with err set
 * when it could not be drawn or read) and its layout in *l. */
static unsigned char *draw_png(const struct mg_fig *fig, int W, int H, int dpi,
                               struct mg_fig_layout *l, int *w, int *h, char *err, size_t len)
{
	FILE *f = tmpfile();
	snprintf(err, len, "no temporary file");
	bool ok =
	    f &&
	    mg_fig_write(fig,
	                 &(struct mg_fig_page){
	                     .format = MG_FIG_PNG, .file = f, .width = W, .height = H, .dpi = dpi},
	                 l, err, len);
	*w = *h = 0;
	unsigned char *px = ok ? read_png(f, w, h) : NULL;
	if (f)
		fclose(f);
	return px;
}

static const unsigned char *at(const unsigned char *px, int w, double x, double y)
{
	return px + ((size_t)floor(y) * (size_t)w + (size_t)floor(x)) * 3;
}

static bool near(const unsigned char *p, const unsigned char c[3], int tol)
{
	return abs(p[0] - c[0]) <= tol && abs(p[1] - c[1]) <= tol && abs(p[2] - c[2]) <= tol;
}

static double px_x(const struct mg_fig_layout *l, double x)
{
	return l->left + (x - l->x0) / (l->x1 - l->x0) * (l->right - l->left);
}

static double px_y(const struct mg_fig_layout *l, int p, double y)
{
	return l->bottom[p] - (y - l->y0[p]) / (l->y1[p] - l->y0[p]) * (l->bottom[p] - l->top[p]);
}

/* the colour c within r px of (x, y) */
static bool colour_near(const unsigned char *px, int w, int h, double x, double y, int r,
                        const unsigned char c[3])
{
	for (int dy = -r; dy <= r; dy++)
		for (int dx = -r; dx <= r; dx++) {
			double X = x + dx, Y = y + dy;
			if (X >= 0 && Y >= 0 && X < w && Y < h && near(at(px, w, X, Y), c, 40))
				return true;
		}
	return false;
}

static bool boxes_overlap(const double *a, const double *b)
{
	return a[0] < b[0] + b[2] && b[0] < a[0] + a[2] && a[1] < b[1] + b[3] && b[1] < a[1] + a[3];
}

/* A band (struct mg_fig_band): shaded in its series' colour at a fifth between lo and hi,
 * white beyond, the line drawn over it, and the axis range holding it. */
static void band_check(void)
{
	enum { N = 21 };
	double x[N], y[N], lo[N], hi[N];
	for (int i = 0; i < N; i++) {
		x[i] = i;
		y[i] = 1.0;
		lo[i] = 0.5;
		hi[i] = 1.5 + (i == N / 2 ? 1.0 : 0.0); /* its top reaches 2.5 once */
	}
	struct mg_fig_series s = {"mean", x, y, N, 0, 0};
	struct mg_fig_band b = {0, lo, hi};
	struct mg_fig fig = {.panels = {{"a [m/s^2]"}},
	                     .n_panels = 1,
	                     .series = &s,
	                     .n_series = 1,
	                     .bands = &b,
	                     .n_bands = 1};
	char err[512];
	struct mg_fig_layout l;
	int w = 0, h = 0;
	unsigned char *px = draw_png(&fig, 800, 500, 100, &l, &w, &h, err, sizeof err);
	if (!mg_check(px != NULL, "a figure with a band: %s", px ? "written" : err))
		return;
	unsigned char c[3], tint[3], white[3] = {255, 255, 255};
	mg_fig_color(0, c);
	for (int k = 0; k < 3; k++) /* 0.2 of the colour over white */
		tint[k] = (unsigned char)lround(0.2 * c[k] + 0.8 * 255);
	double X = px_x(&l, 5.0);
	const unsigned char *in = at(px, w, X, px_y(&l, 0, 1.25)),
	                    *out = at(px, w, X, px_y(&l, 0, 1.75)),
	                    *line = at(px, w, X, px_y(&l, 0, 1.0));
	mg_check(near(in, tint, 6),
	         "inside the band (y 1.25): the colour at 0.2 over white "
	         "(%d %d %d, want %d %d %d)",
	         in[0], in[1], in[2], tint[0], tint[1], tint[2]);
	mg_check(near(out, white, 6), "above the band (y 1.75): white (%d %d %d)", out[0], out[1],
	         out[2]);
	mg_check(near(line, c, 40), "the mean's line over the band (%d %d %d)", line[0], line[1],
	         line[2]);
	mg_check(l.y1[0] >= 2.5 && l.y0[0] <= 0.5, "the axis holds the band: %.3g..%.3g", l.y0[0],
	         l.y1[0]);
	free(px);
}

/* A limit above the data and a band where it fails: the line red at its y, the range holding
 * it, the band's pixels shaded light red (white under 15 % of (0.85, 0.15, 0.15)), the rest
 * white. */
static void check_limits(void)
{
	enum { N = 61 };
	double x[N], y[N];
	for (int i = 0; i < N; i++) {
		x[i] = 100 + 10 * i; /* km/h */
		y[i] = 2.0 * i / (N - 1);
	}
	struct mg_fig_series s = {NULL, x, y, N, 0, 0};
	struct mg_fig_limit hl = {0, 2.5, "deck_acc limit 2.5 m/s^2"};
	struct mg_fig_xband xb = {0, 300, 400};
	struct mg_fig fig = {.xlabel = "speed [km/h]",
	                     .panels = {{"acceleration [m/s^2]"}},
	                     .n_panels = 1,
	                     .series = &s,
	                     .n_series = 1,
	                     .limits = &hl,
	                     .n_limits = 1,
	                     .xbands = &xb,
	                     .n_xbands = 1};
	char err[512];
	struct mg_fig_layout l;
	int w = 0, h = 0;
	unsigned char *px = draw_png(&fig, 800, 500, 100, &l, &w, &h, err, sizeof err);
	if (!mg_check(px != NULL, "a PNG with a limit and a band: %s", px ? "written" : err))
		return;
	mg_check(l.y1[0] >= 2.5, "the panel's range holds the limit above the data (to %.3g)",
	         l.y1[0]);
	const unsigned char red[3] = {204, 26, 26}, shade[3] = {249, 222, 222},
	                    white[3] = {255, 255, 255};
	int on = 0, shaded = 0, clear = 0, n = 0;
	for (int k = 1; k < 20; k++) { /* along the line; in and beside the band, low in the box */
		double X = l.left + k * (l.right - l.left) / 20;
		on += colour_near(px, w, h, X, px_y(&l, 0, 2.5), 1, red);
		double xi = px_x(&l, 310 + 4.0 * k), xo = px_x(&l, 500 + 8.0 * k);
		double Y = px_y(&l, 0, 0.05 * l.y1[0] + 0.95 * l.y0[0]) - 3;
		shaded += near(at(px, w, xi, Y), shade, 6);
		clear += near(at(px, w, xo, Y), white, 6);
		n++;
	}
	mg_check(on == n, "the limit is a red line across the panel at y = 2.5 (%d of %d)", on, n);
	mg_check(shaded >= n - 2 && clear >= n - 2,
	         "the band 300..400 km/h shaded light red (%d of %d), 500..660 white (%d of %d)",
	         shaded, n, clear, n);
	free(px);
}

/* The legend's width of two curves labelled a and b, b within 0.1 % of a (near) or not. */
static double legend_width(const char *a, const char *b, bool near)
{
	enum { N = 21 };
	double x[N], y1[N], y2[N];
	for (int i = 0; i < N; i++) {
		x[i] = i;
		y1[i] = 1.0 + 0.1 * i;
		y2[i] = near ? y1[i] * (1.0 + 2e-4) : 3.0 - 0.1 * i;
	}
	struct mg_fig_series s[2] = {{a, x, y1, N, 0, 0}, {b, x, y2, N, 0, 0}};
	struct mg_fig fig = {.panels = {{"a [m/s^2]"}}, .n_panels = 1, .series = s, .n_series = 2};
	char err[512];
	struct mg_fig_layout l;
	int w, h;
	unsigned char *px = draw_png(&fig, 1600, 1000, 200, &l, &w, &h, err, sizeof err);
	double width = px ? l.legend[0][2] : NAN;
	free(px);
	return width;
}

/* A curve within 0.1 % of another is said so by what tells their labels apart ("(within
 * 0.1 % of MG-1)"), not the other's whole label, which the study's long labels cut. */
static void check_near_label(void)
{
	const char *a = "MG-1, flux-gap, 0.1 m settlement bowl",
	           *b = "MG-2, flux-gap, 0.1 m settlement bowl";
	double apart = legend_width(a, b, false), near = legend_width(a, b, true);
	mg_check(near > apart && near < 1.8 * apart,
	         "a near curve's legend: its label and the part of the other's that differs "
	         "(%.0f px against %.0f px without the note; the whole other label doubles it)",
	         near, apart);
}

int main(void)
{
	check_limits();
	check_near_label();
	/* two quantities of two units: a rising acceleration and a gap falling, sharing x */
	enum { N = 41 };
	double x[N], acc[N], acc2[N], gap[N];
	for (int i = 0; i < N; i++) {
		x[i] = 100 + 15 * i;              /* km/h */
		acc[i] = 0.1 + 1.0 * i / (N - 1); /* m/s^2, fills the upper left to lower... */
		acc2[i] = acc[i];                 /* identical */
		gap[i] = 15 - 5.0 * i / (N - 1);  /* mm */
	}
	struct mg_fig_series s[3] = {
	    {"MG-1", x, acc, N, 0, 0}, {"MG-2", x, acc2, N, 0, 0}, {"gap", x, gap, N, 1, 0}};
	struct mg_fig_vline vl[6] = {{150, "A3"}, {152, "B3"}, {154, "C3"},
	                             {300, "A2"}, {301, "B2"}, {580, "A1"}};
	struct mg_fig fig = {.title = "test",
	                     .xlabel = "speed [km/h]",
	                     .panels = {{"acceleration [m/s^2]"}, {"gap [mm]"}},
	                     .n_panels = 2,
	                     .series = s,
	                     .n_series = 3,
	                     .vlines = vl,
	                     .n_vlines = 6};
	char err[512];
	struct mg_fig_layout l;
	FILE *f = tmpfile();
	bool ok =
	    f && mg_fig_write(
	             &fig,
	             &(struct mg_fig_page){
	                 .format = MG_FIG_PNG, .file = f, .width = 960, .height = 600, .dpi = 120},
	             &l, err, sizeof err);
	if (!mg_check(ok, "a PNG of two panels: %s", ok ? "written" : err))
		return mg_check_done();
	int w = 0, h = 0;
	unsigned char *px = read_png(f, &w, &h);
	fclose(f);
	mg_check(px && w == 960 && h == 600, "the PNG is 960x600 (%dx%d)", w, h);
	if (!px)
		return mg_check_done();
	if (getenv("MG_TEST_DUMP")) {
		char path[600];
		snprintf(path, sizeof path, "%s/test_figure.png", getenv("MG_TEST_DUMP"));
		FILE *d = fopen(path, "wb");
		if (d && mg_fig_write(&fig,
		                      &(struct mg_fig_page){.format = MG_FIG_PNG,
		                                            .file = d,
		                                            .width = 960,
		                                            .height = 600,
		                                            .dpi = 120},
		                      NULL, err, sizeof err))
			fclose(d);
	}

	/* panels: stacked, apart, each holding its data's range with a margin */
	mg_check(l.bottom[0] < l.top[1], "panel 1 (%.0f-%.0f px) above panel 2 (%.0f-%.0f px)",
	         l.top[0], l.bottom[0], l.top[1], l.bottom[1]);
	mg_check(l.y0[0] < 0.1 && l.y1[0] > 1.1 && l.y0[1] < 10 && l.y1[1] > 15,
	         "each panel's range holds its data: %.3g..%.3g m/s^2, %.3g..%.3g mm", l.y0[0],
	         l.y1[0], l.y0[1], l.y1[1]);
	/* the last marker is not cut: the end point and the marker's radius inside the box */
	double mr = 1.2 * 960.0 / 576 + 1.4 * l.lw; /* figure.c: 1.2 units + 1.4 line widths */
	mg_check(px_x(&l, x[N - 1]) + mr < l.right && px_x(&l, x[0]) - mr > l.left,
	         "the end markers inside the axes (%.1f + %.1f < %.1f px)", px_x(&l, x[N - 1]), mr,
	         l.right);
	/* axis lines: dark along each box's bottom */
	int dark = 0, n = 0;
	for (double xx = l.left + 20; xx < l.right - 20; xx += 9, n++)
		dark += at(px, w, xx, l.bottom[1])[0] < 100;
	mg_check(dark >= n - 1, "panel 2's bottom axis line dark along row %.0f (%d of %d)",
	         l.bottom[1], dark, n);
	/* the data where the data say: each series' colour at its points */
	unsigned char c0[3], c2[3];
	mg_fig_color(1, c0); /* MG-2 drawn over MG-1: the second colour */
	mg_fig_color(0, c2); /* the gap: the first colour of panel 2 */
	int hit = 0, tried = 0;
	for (int i = 2; i < N - 2; i += 3, tried++)
		hit += colour_near(px, w, h, px_x(&l, x[i]), px_y(&l, 0, acc[i]), 2, c0) ||
		       colour_near(px, w, h, px_x(&l, x[i]), px_y(&l, 0, acc[i]), 2, c2);
	mg_check(hit == tried, "panel 1: a series colour at each of %d data points (%d)", tried,
	         hit);
	hit = 0;
	for (int i = 2; i < N - 2; i += 3)
		hit += colour_near(px, w, h, px_x(&l, x[i]), px_y(&l, 1, gap[i]), 2, c2);
	mg_check(hit == tried, "panel 2: the gap's colour at each of %d data points (%d)", tried,
	         hit);
	mg_check(!colour_near(px, w, h, px_x(&l, 160), px_y(&l, 1, 10.5), 3, c2),
	         "panel 2: no series colour away from the data (160 km/h, 10.5 mm)");
	/* identical curves are said so */
	mg_check(l.same[1] == 1 && l.same[0] == 0 && l.same[2] == 0,
	         "MG-2 identical to MG-1 (same = %d %d %d)", l.same[0], l.same[1], l.same[2]);
	/* the legend: in a corner of panel 1 where it hides no point (the data rise from the
	 * lower left to the upper right: upper left or lower right) */
	const double *lg = l.legend[0];
	int hidden = 0;
	for (int i = 0; i < N; i++) {
		double X = px_x(&l, x[i]), Y = px_y(&l, 0, acc[i]);
		hidden += X >= lg[0] && X <= lg[0] + lg[2] && Y >= lg[1] && Y <= lg[1] + lg[3];
	}
	mg_check(lg[2] > 0 && !l.legend_outside && hidden == 0,
	         "panel 1's legend inside the axes at (%.0f, %.0f), over none of the %d points",
	         lg[0], lg[1], N);
	mg_check(l.legend[1][2] == 0, "panel 2 (one curve, named by its axis): no legend");
	/* reference labels: every one drawn, none over another */
	int overlaps = 0;
	for (int i = 0; i < l.n_labels; i++)
		for (int j = 0; j < i; j++)
			overlaps += boxes_overlap(l.label[i], l.label[j]);
	mg_check(l.n_labels == 6 && overlaps == 0,
	         "6 reference labels (three within 4 km/h), %d drawn, %d overlapping", l.n_labels,
	         overlaps);
	free(px);

	/* no corner free: the legend goes outside, right of the axes */
	double full[N], full2[N];
	for (int i = 0; i < N; i++) {
		full[i] = i % 2 ? 1.0 : 0.0; /* a square wave over the whole panel */
		full2[i] = i % 2 ? 0.0 : 1.0;
	}
	struct mg_fig_series fs[2] = {{"up", x, full, N, 0, 0}, {"down", x, full2, N, 0, 0}};
	struct mg_fig crowded = {
	    .xlabel = "x", .panels = {{"y"}}, .n_panels = 1, .series = fs, .n_series = 2};
	f = tmpfile();
	ok = f && mg_fig_write(
	              &crowded,
	              &(struct mg_fig_page){
	                  .format = MG_FIG_PNG, .file = f, .width = 640, .height = 400, .dpi = 80},
	              &l, err, sizeof err);
	mg_check(ok && l.legend_outside && l.legend[0][0] > l.right,
	         "data in every corner: the legend outside, right of the axes (x %.0f > %.0f)",
	         l.legend[0][0], l.right);
	if (f)
		fclose(f);
	/* line width falls as curves crowd */
	double lw2 = l.lw;
	struct mg_fig_series many[12];
	for (int i = 0; i < 12; i++)
		many[i] = (struct mg_fig_series){NULL, x, acc, N, 0, (double)i};
	struct mg_fig lots = {.xlabel = "x",
	                      .panels = {{"y"}},
	                      .n_panels = 1,
	                      .series = many,
	                      .n_series = 12,
	                      .colorbar = "key [1]"};
	f = tmpfile();
	ok = f && mg_fig_write(
	              &lots,
	              &(struct mg_fig_page){
	                  .format = MG_FIG_PNG, .file = f, .width = 640, .height = 400, .dpi = 80},
	              &l, err, sizeof err);
	mg_check(ok && l.lw < lw2, "12 curves are drawn thinner than 2 (%.2f < %.2f px)", l.lw,
	         lw2);
	if (f)
		fclose(f);

	/* a PDF: its header and the page size asked (pt) */
	f = tmpfile();
	ok = f && mg_fig_write(&fig,
	                       &(struct mg_fig_page){
	                           .format = MG_FIG_PDF, .file = f, .width = 576, .height = 360},
	                       NULL, err, sizeof err);
	char buf[1 << 16] = "";
	if (f) {
		rewind(f);
		size_t got = fread(buf, 1, sizeof buf - 1, f);
		buf[got] = '\0';
		for (size_t i = 0; i < got; i++)
			if (!buf[i])
				buf[i] = ' ';
		fclose(f);
	}
	mg_check(ok && strncmp(buf, "%PDF-", 5) == 0, "the PDF starts with %%PDF-");
	mg_check(strstr(buf, "/MediaBox [ 0 0 576 360 ]") != NULL, "the PDF page is 576 x 360 pt");
	/* a page given only its file and size: the defaults, a PNG at 100 dpi, whose pHYs
	 * chunk holds 100 / 0.0254 = 3937 px a metre both ways */
	f = tmpfile();
	ok = f && mg_fig_write(&fig, &(struct mg_fig_page){.file = f, .width = 320, .height = 200},
	                       NULL, err, sizeof err);
	unsigned char png[1 << 16];
	size_t got = 0;
	if (f) {
		rewind(f);
		got = fread(png, 1, sizeof png, f);
		fclose(f);
	}
	const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
	mg_check(ok && got > 8 && memcmp(png, signature, 8) == 0,
	         "a page with no format and no dpi is a PNG (%s)", ok ? "written" : err);
	unsigned long ppm_x = 0, ppm_y = 0;
	for (size_t i = 8; i + 17 <= got; i++)
		if (memcmp(png + i, "pHYs", 4) == 0) {
			const unsigned char *q = png + i + 4;
			ppm_x = (unsigned long)q[0] << 24 | (unsigned long)q[1] << 16 | q[2] << 8 |
			        q[3];
			ppm_y = (unsigned long)q[4] << 24 | (unsigned long)q[5] << 16 | q[6] << 8 |
			        q[7];
			break;
		}
	mg_check(ppm_x == 3937 && ppm_y == 3937, "its resolution is 100 dpi (%lu x %lu px/m)",
	         ppm_x, ppm_y);
	enum mg_fig_format fmt;
	mg_check(mg_fig_format_of("a/b.SVG", &fmt) && fmt == MG_FIG_SVG &&
	             mg_fig_format_of("x.pdf", &fmt) && fmt == MG_FIG_PDF &&
	             !mg_fig_format_of("x.jpg", &fmt) && !mg_fig_format_of("a.png/b", &fmt),
	         "formats by extension: .SVG, .pdf; not .jpg, not a folder's dot");
	band_check();
	return mg_check_done();
}
