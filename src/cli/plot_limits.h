/*
 * The limits and failing bands a sweep's file gives (its '# criteria:' and '# fails:' lines,
 * docs/model.md sec. 9.9) on the panels of maglev plot: a limit line on each panel showing a
 * column a criterion judges (its value column or its use_ column, at 100 %), and the swept
 * values where that criterion fails shaded there.
 */
#ifndef MG_PLOT_LIMITS_H
#define MG_PLOT_LIMITS_H

#include "figure.h"
#include "plot_table.h"

#define MAX_LIMITS 16
#define MAX_FAIL_BANDS 64

struct plot_limits {
	struct mg_fig_limit hl[MAX_LIMITS];
	char hl_text[MAX_LIMITS][96];
	int n_hl;
	struct mg_fig_xband xb[MAX_FAIL_BANDS];
	int n_xb;
	char said[400]; /* "limits: deck_acc 5 m/s^2 (panel 1); failing bands shaded: 1" or "" */
};

/** The limits and bands of table t for the y columns yc[0..n_y) (yi their descriptions, panel
 * their panels) against the x column named x_name (shown as x_scale times its SI value). */
void plot_limits_find(const struct table *t, const char *x_name, double x_scale, int n_y,
                      const int *yc, const struct column_info *yi, const int *panel,
                      struct plot_limits *out);

/** Whether column name (without its unit) of table t is judged by one of its '# criteria:'
 * lines: the value column, its NAME_mean/_max/_char over the rails, or its use_ column. */
bool plot_limits_judged(const struct table *t, const char *name);
/** The value columns t's '# criteria:' lines judge, in their order, into names: how many. */
int plot_limits_columns(const struct table *t, char names[][96], int max);

#endif
