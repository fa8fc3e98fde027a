/* The figure layer's bands (struct mg_fig_band): an ensemble's mean +- sd shaded behind
 * its series (maglev plot of a --seeds CSV, docs/model.md sec. 9.8). */
#include "figure_impl.h"

#include <math.h>

/* A point of series se that is drawn with its band's bounds bd. */
static bool drawn(const struct frame *fr, const struct mg_fig_series *se,
                  const struct mg_fig_band *bd, int i)
{
	return isfinite(se->y[i]) && isfinite(se->x[i]) && !(fr->xlog && !(se->x[i] > 0)) &&
	       isfinite(bd->lo[i]) && isfinite(bd->hi[i]);
}

/* Band bd of series se, in its colour at a fifth: each unbroken stretch a polygon, along hi
 * and back along lo. */
void fig_draw_band(cairo_t *cr, const struct frame *fr, const struct mg_fig_series *se,
                   const struct mg_fig_band *bd, const unsigned char rgb[3])
{
	int p = se->panel;
	cairo_set_source_rgba(cr, rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0, 0.2);
	for (int i = 0; i < se->n;) {
		int j = i;
		while (j < se->n && drawn(fr, se, bd, j))
			j++;
		if (j - i >= 2) {
			for (int k = i; k < j; k++)
				cairo_line_to(cr, fig_px_x(fr, se->x[k]),
				              fig_px_y(fr, p, bd->hi[k]));
			for (int k = j - 1; k >= i; k--)
				cairo_line_to(cr, fig_px_x(fr, se->x[k]),
				              fig_px_y(fr, p, bd->lo[k]));
			cairo_close_path(cr);
			cairo_fill(cr);
		}
		cairo_new_path(cr);
		i = j + 1;
	}
}
