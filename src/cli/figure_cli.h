/* The figure module's commands (maglev plot) and the request the others draw with. */
#ifndef MG_FIGURE_CLI_H
#define MG_FIGURE_CLI_H

#include <stdbool.h>

int mg_cmd_plot(int argc, char **argv);

/**
 * Draws a figure from the CSV of `maglev run` or `maglev sweep` (or any CSV
 * with a header) into a PNG, SVG or PDF by out's extension.  y:
 * comma-separated column names (NULL: the channels plotted by default); x:
 * a column name (NULL: t, or the first swept key); labels: the legend's
 * names, ';' between them, in the order of y (NULL: from the channel
 * table).  Prints its errors; returns an exit code.  For `maglev study`,
 * `bode`, `modes` and scripts.
 */
struct mg_plot_request {
	const char *csv, *out, *title, *x, *y, *labels;
	const char *ylabel; /* one panel's y label, quantity and unit (NULL: from the columns) */
	int width, height;  /* px (PNG) or pt (SVG, PDF); 0 = from dpi (or 8 x 5 in) */
	double dpi;         /* 0 = unused; with it, the figure is 8 x 5 in */
	bool abs_peaks;     /* the magnitudes of every column */
	bool signed_peaks;  /* every column as signed as the CSV (default: a sweep's peaks taken by
	                       magnitude as magnitudes, the others as they are) */
	bool logx;          /* the x axis in decades */
};
int mg_plot_csv(const struct mg_plot_request *req);

#endif
