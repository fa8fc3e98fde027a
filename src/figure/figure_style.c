/*
 * The figures' colours, line styles, markers, the mapping of data to the
 * page, and the legend's words (figure.h, figure_impl.h): what the layout
 * (figure.c) and the drawing (figure_draw.c) both use.
 */
#include "figure.h"
#include "figure_impl.h"

#include <cairo.h>

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

/* ---- colours and styles ---- */

/* matplotlib's tab10, which reads in print and for most colour vision */
static const unsigned char palette[10][3] = {
    {31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
    {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};

void mg_fig_color(int i, unsigned char rgb[3])
{
	memcpy(rgb, palette[i % 10], 3);
}

void mg_fig_colormap(double t, unsigned char rgb[3])
{
	/* viridis at nine stops, linear between them */
	static const unsigned char stop[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},
	                                         {44, 113, 142}, {33, 144, 141}, {39, 173, 129},
	                                         {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
	t = !(t > 0) ? 0 : t > 1 ? 1 : t;
	double s = t * 8;
	int k = s >= 8 ? 7 : (int)s;
	double f = s - k;
	for (int c = 0; c < 3; c++)
		rgb[c] = (unsigned char)lround(stop[k][c] + f * (stop[k + 1][c] - stop[k][c]));
}

void fig_set_rgb(cairo_t *cr, const unsigned char c[3])
{
	cairo_set_source_rgb(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
}

/* dash patterns that cycle with the colours' second round (and for identical series) */
void fig_set_dash(cairo_t *cr, int style, double lw)
{
	static const double dashed[] = {5, 2.5}, dotted[] = {1, 2}, dashdot[] = {5, 2, 1, 2};
	switch (style % 4) {
	case 0: cairo_set_dash(cr, NULL, 0, 0); break;
	case 1: cairo_set_dash(cr, (double[]){dashed[0] * lw, dashed[1] * lw}, 2, 0); break;
	case 2: cairo_set_dash(cr, (double[]){dotted[0] * lw, dotted[1] * lw}, 2, 0); break;
	default:
		cairo_set_dash(
		    cr,
		    (double[]){dashdot[0] * lw, dashdot[1] * lw, dashdot[2] * lw, dashdot[3] * lw},
		    4, 0);
	}
}

/* a marker: circle, square, triangle, diamond, inverted triangle; white inside */
void fig_marker(cairo_t *cr, int shape, double x, double y, double r)
{
	cairo_new_sub_path(cr);
	switch (shape % 5) {
	case 0: cairo_arc(cr, x, y, r, 0, 2 * PI); break;
	case 1: cairo_rectangle(cr, x - 0.85 * r, y - 0.85 * r, 1.7 * r, 1.7 * r); break;
	case 2:
		cairo_move_to(cr, x, y - 1.15 * r);
		cairo_line_to(cr, x + r, y + 0.6 * r);
		cairo_line_to(cr, x - r, y + 0.6 * r);
		cairo_close_path(cr);
		break;
	case 3:
		cairo_move_to(cr, x, y - 1.2 * r);
		cairo_line_to(cr, x + r, y);
		cairo_line_to(cr, x, y + 1.2 * r);
		cairo_line_to(cr, x - r, y);
		cairo_close_path(cr);
		break;
	default:
		cairo_move_to(cr, x, y + 1.15 * r);
		cairo_line_to(cr, x + r, y - 0.6 * r);
		cairo_line_to(cr, x - r, y - 0.6 * r);
		cairo_close_path(cr);
	}
}

/* ---- data to the page ---- */

static double axis_x(const struct frame *fr, double x)
{
	return fr->xlog ? log10(x) : x;
}

double fig_px_x(const struct frame *fr, double x)
{
	double a = axis_x(fr, fr->l.x0), b = axis_x(fr, fr->l.x1);
	return fr->l.left + (axis_x(fr, x) - a) / (b - a) * (fr->l.right - fr->l.left);
}

double fig_px_y(const struct frame *fr, int p, double y)
{
	return fr->l.bottom[p] -
	       (y - fr->l.y0[p]) / (fr->l.y1[p] - fr->l.y0[p]) * (fr->l.bottom[p] - fr->l.top[p]);
}

/* The parts of label other (", "-separated) that label mine does not have, into buf: how
 * a reader tells the two apart ("MG-1" of "MG-1, flux-gap, no settlement" beside
 * "MG-2, flux-gap, no settlement"); the whole label when they share none or all. */
static void differing_parts(const char *other, const char *mine, char *buf, size_t n)
{
	size_t k = 0;
	buf[0] = '\0';
	for (const char *p = other; *p;) {
		size_t len = strcspn(p, ",");
		bool shared = false;
		for (const char *q = mine; *q && !shared;) {
			size_t l2 = strcspn(q, ",");
			shared = l2 == len && strncmp(p, q, len) == 0;
			q += l2;
			q += strspn(q, ", ");
		}
		if (!shared && k + len + 3 < n)
			k += (size_t)snprintf(buf + k, n - k, "%s%.*s", k ? ", " : "", (int)len, p);
		p += len;
		p += strspn(p, ", ");
	}
	if (k == 0 || strlen(buf) == strlen(other))
		snprintf(buf, n, "%s", other);
}

void fig_legend_label(const struct mg_fig *fg, const struct frame *fr, int s, char *buf, size_t n)
{
	int j = fr->same[s] ? fr->same[s] - 1 : fr->near[s] ? fr->near[s] - 1 : -1;
	const char *other = j >= 0 && fg->series[j].label ? fg->series[j].label : "another";
	char who[200];
	differing_parts(other, fg->series[s].label ? fg->series[s].label : "", who, sizeof who);
	if (fr->same[s])
		snprintf(buf, n, "%s (identical to %s)", fg->series[s].label, who);
	else if (fr->near[s])
		snprintf(buf, n, "%s (within 0.1 %% of %s)", fg->series[s].label, who);
	else
		snprintf(buf, n, "%s", fg->series[s].label);
}
