/*
 * maglev plot: figures from the CSV files of `maglev run` (time histories)
 * and `maglev sweep` (peaks against the swept value, the analytic
 * reference speeds of its `#` lines as labelled vertical lines), drawn by
 * the figure layer (cairo) as PNG, SVG or PDF.  Each quantity goes in the
 * unit the explorer shows it in, and quantities of different units in
 * panels of their own, stacked over one x axis.
 */
#define _GNU_SOURCE /* strcasestr */
#include "atomic_file.h"
#include "channels.h"
#include "cli.h"
#include "figure.h"
#include "figure_cli.h"
#include "output.h"
#include "params.h"
#include "plot_limits.h"
#include "plot_table.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_Y 16

/* what a figure is made of, before it is drawn */
struct build {
	const struct mg_plot_request *rq;
	struct table t;
	int xc, gc;         /* x column; the column whose values group the curves, or -1 */
	int yc[MAX_Y], n_y; /* the plotted columns */
	int band[MAX_Y];    /* each one's NAME_sd column (a --seeds mean: a band), or -1 */
	struct column_info xi, gi, yi[MAX_Y];
	double groups[MG_FIG_MAX_SERIES];
	int n_groups;
	double *xs, *ys; /* n_rows points for each series */
	double *lo, *hi; /* the same for the bands: mean -+ sd (NULL: none) */
	struct mg_fig_band bands[MG_FIG_MAX_SERIES];
	struct mg_fig_series series[MG_FIG_MAX_SERIES];
	char names[MG_FIG_MAX_SERIES][420];
	int n_series;
	struct mg_fig fig;
	char ylabels[MG_FIG_MAX_PANELS][480], units[MG_FIG_MAX_PANELS][32];
	bool owned[MG_FIG_MAX_PANELS]; /* a judged column's panel: no other column joins it */
	struct mg_fig_vline vl[MAX_REFS];
	char vl_text[MAX_REFS][16], subtitle[600];
	char title[400], xlabel[200], colorbar[200], note[200];
	struct plot_limits lim; /* a sweep's limits and failing bands (plot_limits.c) */
};

/* A value an axis can hold: finite and not absurd (a range over +-1e308 overflows). */
static bool drawable(double v)
{
	return isfinite(v) && fabs(v) <= 1e300;
}

static void default_out(const char *csv, char *out, size_t n)
{
	size_t len = strlen(csv);
	const char *dot = strrchr(csv, '.');
	if (dot && strcmp(dot, ".csv") == 0)
		len = (size_t)(dot - csv);
	snprintf(out, n, "%.*s.png", (int)len, csv);
}

/* The column a name in --y means: as written, or for a train's run the first car's
 * ("body_acc" -> "car1_body_acc"); -1 if neither. */
static int y_column(const struct table *t, const char *name)
{
	int c = table_column(t, name);
	if (c < 0) {
		char car[128];
		snprintf(car, sizeof car, "car1_%.100s", name);
		c = table_column(t, car);
	}
	for (int k = 0; c < 0 && k < 2; k++) { /* run or sweep --seeds: its mean (M-9.8) */
		char mean[140];
		snprintf(mean, sizeof mean, "%s%.100s_mean", k ? "car1_" : "", name);
		c = table_column(t, mean);
	}
	return c;
}

/* The header's names that contain what was typed (any case), as a hint; "" if none. */
static void similar_columns(const struct table *t, const char *typed, char *out, size_t n)
{
	out[0] = '\0';
	int found = 0;
	for (int i = 0; i < t->n_cols && found < 4; i++) {
		char name[128];
		snprintf(name, sizeof name, "%.*s", (int)strcspn(t->names[i], " "), t->names[i]);
		if (strcasestr(name, typed) || (strlen(name) > 3 && strcasestr(typed, name))) {
			size_t len = strlen(out);
			snprintf(out + len, n - len, "%s%s", found++ ? ", " : " (did you mean ",
			         name);
		}
	}
	if (found)
		snprintf(out + strlen(out), n - strlen(out), "?)");
}

/* --y's names, spaces around them dropped, each one a column; false after naming every one
 * that is not */
static bool pick_y(struct build *b, char *list)
{
	const struct table *t = &b->t;
	bool ok = true;
	for (char *p = list, *end; p; p = end) {
		end = strchr(p, ',');
		if (end)
			*end++ = '\0';
		while (*p == ' ')
			p++;
		size_t len = strlen(p);
		while (len > 0 && p[len - 1] == ' ')
			p[--len] = '\0';
		if (!*p) {
			fprintf(stderr, "maglev plot: --y: an empty name between commas\n");
			ok = false;
			continue;
		}
		int c = y_column(t, p);
		if (c < 0) {
			char hint[400];
			similar_columns(t, p, hint, sizeof hint);
			fprintf(stderr, "maglev plot: %s: no column '%s'%s\n", b->rq->csv, p,
			        hint[0] ? hint
			                : " (maglev plot lists a CSV's columns with --y '?')");
			ok = false;
			continue;
		}
		if (b->n_y == MAX_Y) {
			fprintf(stderr, "maglev plot: at most %d columns in --y\n", MAX_Y);
			return false;
		}
		column_describe(t->names[c], t->sweep, &b->yi[b->n_y]);
		b->band[b->n_y] = table_band(t, c);
		b->yc[b->n_y++] = c;
	}
	return ok;
}

/* the header's columns, for --y '?' */
static void list_columns(const struct table *t)
{
	printf("the columns of this CSV (--y takes them without the unit):\n");
	for (int i = 0; i < t->n_cols; i++)
		printf("  %s\n", t->names[i]);
}

/* a sweep of two keys: a curve for each value of the key that is not along x; false after
 * saying there are too many */
static bool pick_groups(struct build *b)
{
	const struct mg_plot_request *rq = b->rq;
	const struct table *t = &b->t;
	b->gc = -1;
	if (t->sweep && t->n_swept >= 2)
		b->gc = b->xc == 2 ? 1 : 2;
	if (b->gc == b->xc)
		b->gc = -1;
	b->n_groups = 1;
	if (b->gc >= 0) {
		column_describe(t->names[b->gc], t->sweep, &b->gi);
		b->n_groups = 0;
		for (int r = 0; r < t->n_rows; r++) {
			double v = t->cells[(size_t)r * t->n_cols + b->gc];
			bool seen = false;
			for (int k = 0; k < b->n_groups && !seen; k++)
				seen = b->groups[k] == v;
			if (!seen && b->n_groups == MG_FIG_MAX_SERIES) {
				fprintf(stderr,
				        "maglev plot: %s: more than %d values of %s: plot a part "
				        "of it (a sweep of fewer values)\n",
				        rq->csv, MG_FIG_MAX_SERIES, b->gi.name);
				return false;
			}
			if (!seen)
				b->groups[b->n_groups++] = v;
		}
	}
	if (b->n_y * b->n_groups > MG_FIG_MAX_SERIES) {
		fprintf(stderr,
		        "maglev plot: %d columns x %d values of %s = %d curves: at most %d\n",
		        b->n_y, b->n_groups, b->gi.name, b->n_y * b->n_groups, MG_FIG_MAX_SERIES);
		return false;
	}
	return true;
}

/*
 * The columns plotted without --y: the channels the table plots by default (channels.def:
 * MG_CH_PLOT) that the CSV has; a run of a model without them (vehicle.model = force has no
 * car body or frame: mg_channel_present) plots the first span's mid-span deflection, a
 * sweep of one its largest deck acceleration.
 */
static void default_y(const struct table *t, char *list, size_t len)
{
	char judged[MAX_LIMITS][96];
	int n_j = t->sweep ? plot_limits_columns(t, judged, MAX_LIMITS) : 0;
	for (int k = 0; k < n_j; k++) { /* a sweep's answer: the results judged (M-9.9) */
		char stat[128];
		snprintf(stat, sizeof stat, "%.95s_char",
		         judged[k]); /* sweep --seeds: X_k is judged */
		const char *name = table_column(t, stat) >= 0 ? stat : judged[k];
		if (y_column(t, name) >= 0)
			snprintf(list + strlen(list), len - strlen(list), "%s%.127s",
			         list[0] ? "," : "", name);
	}
	bool answered = list[0] != '\0';
	for (int c = 0; !answered && c < MG_CH_COUNT; c++)
		if ((mg_channels[c].flags & MG_CH_PLOT) && y_column(t, mg_channels[c].name) >= 0)
			snprintf(list + strlen(list), len - strlen(list), "%s%s",
			         list[0] ? "," : "", mg_channels[c].name);
	if (!list[0])
		snprintf(list, len, "%s", t->sweep ? "deck_acc" : "mid_deflection_1");
}

/* --x, --y: the columns; false after saying why */
static bool pick_columns(struct build *b)
{
	const struct mg_plot_request *rq = b->rq;
	const struct table *t = &b->t;
	if (rq->y && strcmp(rq->y, "?") == 0) {
		list_columns(t);
		return false;
	}
	/* x: as asked, else a run's time, a sweep's first key, or any CSV's first column */
	b->xc = rq->x      ? table_column(t, rq->x)
	        : t->sweep ? (t->n_swept ? 1 : -1)
	                   : table_column(t, "t");
	if (!rq->x && !t->sweep && b->xc < 0)
		b->xc = 0;
	if (b->xc < 0) {
		char hint[400];
		similar_columns(t, rq->x ? rq->x : "t", hint, sizeof hint);
		fprintf(stderr, "maglev plot: %s: no column '%s' for x%s\n", rq->csv,
		        rq->x ? rq->x : "t", hint);
		return false;
	}
	char list[1024] = "";
	if (rq->y)
		snprintf(list, sizeof list, "%s", rq->y);
	else
		default_y(t, list, sizeof list);
	if (!pick_y(b, list))
		return false;
	column_describe(t->names[b->xc], t->sweep, &b->xi);
	return pick_groups(b);
}

/* The k-th of the request's ';'-separated labels, or NULL. */
static const char *label_k(const char *labels, int k, int *len)
{
	for (int i = 0; labels && i < k; i++) {
		labels = strchr(labels, ';');
		labels = labels ? labels + 1 : NULL;
	}
	if (!labels || !*labels)
		return NULL;
	*len = (int)strcspn(labels, ";");
	return labels;
}

/* the legend's name of a series: the request's label of its column (with the group's value
 * after it), else the group's value (its panel names the quantity), else the quantity */
static void series_name(struct build *b, int yi, int gi, int s)
{
	int len;
	const char *lab = label_k(b->rq->labels, yi, &len);
	char group[320] = "";
	if (b->gc >= 0)
		snprintf(group, sizeof group, "%s = %g%s%s", b->gi.quantity,
		         b->groups[gi] * b->gi.scale, b->gi.unit[0] ? " " : "", b->gi.unit);
	if (lab)
		snprintf(b->names[s], sizeof b->names[s], "%.*s%s%s", len, lab,
		         group[0] ? ", " : "", group);
	else if (group[0])
		snprintf(b->names[s], sizeof b->names[s], "%s", group);
	else
		snprintf(b->names[s], sizeof b->names[s], "%s", b->yi[yi].quantity);
}

/* --labels: one for each column of --y; false after saying so */
static bool labels_match(const struct build *b)
{
	const char *l = b->rq->labels;
	if (!l)
		return true;
	int n = 1;
	for (const char *p = l; *p; p++)
		n += *p == ';';
	if (n != b->n_y) {
		fprintf(stderr,
		        "maglev plot: --labels: %d name%s for %d column%s of --y (one each, ';' "
		        "between them)\n",
		        n, n == 1 ? "" : "s", b->n_y, b->n_y == 1 ? "" : "s");
		return false;
	}
	return true;
}

/* a sweep's peak taken by magnitude (channels.def MG_PEAK_ABS; sweep_columns): its sign
 * says only which way the largest excursion went, and flips between neighbouring runs */
static bool magnitude_default(const struct build *b, int yi)
{
	return b->t.sweep && b->yi[yi].by_magnitude;
}

static bool take_abs(const struct build *b, int yi)
{
	return b->rq->abs_peaks || (!b->rq->signed_peaks && magnitude_default(b, yi));
}

/* the points of (column yi, group gi) into series s; false if it has none */
static bool fill_series(struct build *b, int yi, int gi, int s)
{
	const struct table *t = &b->t;
	double *sx = b->xs + (size_t)s * t->n_rows, *sy = b->ys + (size_t)s * t->n_rows;
	int n = 0, skipped = 0, breaks = 0, c = b->yc[yi], bc = b->band[yi];
	double *lo = bc >= 0 ? b->lo + (size_t)s * t->n_rows : NULL,
	       *hi = bc >= 0 ? b->hi + (size_t)s * t->n_rows : NULL;
	for (int r = 0; r < t->n_rows; r++) {
		const double *row = t->cells + (size_t)r * t->n_cols;
		if ((b->gc >= 0 && row[b->gc] != b->groups[gi]) || !t->completed[r])
			continue;
		if (!drawable(row[b->xc]) || !drawable(row[c])) {
			skipped++; /* a cell that is not a number, or beyond any axis: a gap */
			if (drawable(row[b->xc]) && n > 0 && isfinite(sy[n - 1])) {
				sx[n] = row[b->xc] * b->xi.scale;
				if (lo)
					lo[n] = hi[n] = NAN;
				sy[n++] = NAN;
				breaks++;
			}
			continue;
		}
		sx[n] = row[b->xc] * b->xi.scale;
		sy[n] = (take_abs(b, yi) ? fabs(row[c]) : row[c]) * b->yi[yi].scale;
		if (lo) { /* the band: the mean -+ one sd over the rails */
			lo[n] = sy[n] - row[bc] * b->yi[yi].scale;
			hi[n] = sy[n] + row[bc] * b->yi[yi].scale;
		}
		n++;
	}
	while (n > 0 && !isfinite(sy[n - 1])) {
		n--; /* no gap at the end */
		breaks--;
	}
	if (n == 0) {
		fprintf(stderr,
		        "maglev plot: %s: column '%s' has no number to draw (%d cells are empty, "
		        "not numbers, or beyond 1e300)\n",
		        b->rq->csv, t->names[c], skipped);
		return false;
	}
	if (skipped)
		fprintf(
		    stderr,
		    "maglev plot: %s: %d of %d cells of '%s' are not numbers (or beyond 1e300): "
		    "left out\n",
		    b->rq->csv, skipped, n - breaks + skipped, t->names[c]);
	if (b->rq->logx && yi == 0 && gi == 0) {
		int off = 0;
		for (int i = 0; i < n; i++)
			off += !(sx[i] > 0);
		if (off)
			fprintf(stderr,
			        "maglev plot: --logx: %d point%s at %s <= 0 left out (a log axis "
			        "has no room for them)\n",
			        off, off == 1 ? "" : "s", b->xi.name);
	}
	series_name(b, yi, gi, s);
	b->series[s] = (struct mg_fig_series){
	    b->names[s], sx, sy, n, 0, b->gc >= 0 ? b->groups[gi] * b->gi.scale : 0};
	if (lo)
		b->bands[b->fig.n_bands++] = (struct mg_fig_band){s, lo, hi};
	return true;
}

/* the panel of column yi: one per display unit (one per column under a colour bar) */
static int panel_of(struct build *b, int yi)
{
	struct mg_fig *f = &b->fig;
	/* a sweep's judged column has a panel of its own: its limit line is its own (M-9.9) */
	bool own = b->t.sweep && plot_limits_judged(&b->t, b->yi[yi].name);
	if (b->gc < 0 && !own) /* with groups, a panel a column: the legend names the groups */
		for (int p = 0; p < f->n_panels; p++)
			if (!b->owned[p] && strcmp(b->units[p], b->yi[yi].unit) == 0)
				return p;
	if (f->n_panels == MG_FIG_MAX_PANELS)
		return -1;
	snprintf(b->units[f->n_panels], sizeof b->units[0], "%s", b->yi[yi].unit);
	b->owned[f->n_panels] = own;
	return f->n_panels++;
}

/* a column with values below zero */
static bool has_negative(const struct build *b, int yi)
{
	for (int r = 0; r < b->t.n_rows; r++)
		if (b->t.cells[(size_t)r * b->t.n_cols + b->yc[yi]] < 0)
			return true;
	return false;
}

/* a column whose values take both signs: its sign is part of what it says */
static bool both_signs(const struct build *b, int yi)
{
	bool neg = false, pos = false;
	for (int r = 0; r < b->t.n_rows; r++) {
		double v = b->t.cells[(size_t)r * b->t.n_cols + b->yc[yi]];
		neg |= v < 0;
		pos |= v > 0;
	}
	return neg && pos;
}

/* each panel's y label: its one quantity, or what its unit measures, and the unit */
static void label_panels(struct build *b, const int *panel)
{
	struct mg_fig *f = &b->fig;
	for (int p = 0; p < f->n_panels; p++) {
		int first = -1, count = 0;
		for (int yi = 0; yi < b->n_y; yi++)
			if (panel[yi] == p) {
				count++;
				first = first < 0 ? yi : first;
			}
		bool signs = false, absd = false, negative = false, by_mag = false;
		for (int yi = 0; yi < b->n_y; yi++)
			if (panel[yi] == p) {
				signs |= both_signs(b, yi);
				absd |= take_abs(b, yi);
				by_mag |= b->yi[yi].by_magnitude;
				negative |= has_negative(b, yi);
			}
		/* said where it changes what is drawn: magnitudes of a column with negative values,
		 * signs of a column that has both */
		const char *how = absd && (negative || by_mag)   ? ", magnitude"
		                  : !absd && signs && b->t.sweep ? ", signed"
		                                                 : "";
		const char *family = count > 1 ? b->yi[first].family : "";
		for (int yi = 0; yi < b->n_y && family[0]; yi++)
			if (panel[yi] == p && strcmp(b->yi[yi].family, family) != 0)
				family = "";
		const char *what = count != 1 && family[0]             ? family
		                   : count != 1                        ? unit_quantity(b->units[p])
		                   : b->rq->labels && b->n_groups == 1 ? b->names[first]
		                                                       : b->yi[first].quantity;
		if (b->units[p][0])
			snprintf(b->ylabels[p], sizeof b->ylabels[p], "%s%s [%s]", what, how,
			         b->units[p]);
		else
			snprintf(b->ylabels[p], sizeof b->ylabels[p], "%s%s", what, how);
		if (b->rq->ylabel && f->n_panels == 1)
			snprintf(b->ylabels[p], sizeof b->ylabels[p], "%s", b->rq->ylabel);
		f->panels[p].ylabel = b->ylabels[p];
	}
}

static void titles(struct build *b)
{
	const struct mg_plot_request *rq = b->rq;
	const struct table *t = &b->t;
	const char *base = strrchr(rq->csv, '/');
	base = base ? base + 1 : rq->csv;
	char named[200]; /* the scene and what was set, when the file says: "default, run.speed=..."
	                  */
	if (t->scene[0]) {
		snprintf(named, sizeof named, "%.60s%s%.130s", t->scene, t->sets[0] ? ", " : "",
		         t->sets);
		base = named;
	}
	if (rq->title) {
		snprintf(b->title, sizeof b->title, "%s", rq->title);
		for (char *c = b->title; *c; c++)
			if ((unsigned char)*c < 0x20)
				*c = ' '; /* a newline is not a glyph */
	} else if (t->sweep)
		snprintf(b->title, sizeof b->title, "%.200s: peaks against %s", base,
		         b->xi.quantity);
	else if (strcmp(b->xi.name, "t") == 0)
		snprintf(b->title, sizeof b->title, "%.200s: time history", base);
	else
		snprintf(b->title, sizeof b->title, "%.200s: against %s", base, b->xi.quantity);
	if (b->xi.unit[0])
		snprintf(b->xlabel, sizeof b->xlabel, "%s [%s]", b->xi.quantity, b->xi.unit);
	else
		snprintf(b->xlabel, sizeof b->xlabel, "%s", b->xi.quantity);
	if (t->n_early)
		snprintf(
		    b->note, sizeof b->note,
		    "%d of %d runs ended early (contact, lost levitation or diverged): left out",
		    t->n_early, t->n_rows);
	else if (t->outcome[0]) /* a run that did not complete: how it ended, under the axes */
		snprintf(b->note, sizeof b->note, "the run ended early: %.*s", 160, t->outcome);
	b->fig.title = b->title[0] ? b->title : NULL;
	b->fig.xlog = b->rq->logx;
	b->fig.xlabel = b->xlabel;
	b->fig.note = b->note[0] ? b->note : NULL;
}

/*
 * The reference speeds (m/s) on an x axis of speed, each labelled by its
 * family's code and its order ("FH2": frame heave, i = 2; the codes are the
 * same in every figure), the families named once in the figure's subtitle.
 */
static void reference_lines(struct build *b)
{
	const struct table *t = &b->t;
	if (!t->sweep && strcmp(b->xi.name, "t") == 0 && isfinite(t->outcome_t)) {
		/* where a run that did not complete ended: "CONTACT" -> "contact" */
		const char *at = strstr(t->outcome, " at ");
		int cut = (int)strcspn(t->outcome, ":");
		if (at && at - t->outcome < cut)
			cut = (int)(at - t->outcome); /* "DIVERGED at t = ..." */
		snprintf(b->vl_text[0], sizeof b->vl_text[0], "%.*s", cut, t->outcome);
		for (char *c = b->vl_text[0]; *c; c++)
			*c = (char)(*c >= 'A' && *c <= 'Z' ? *c + 32 : *c);
		b->vl[0] = (struct mg_fig_vline){t->outcome_t, b->vl_text[0]};
		b->fig.vlines = b->vl;
		b->fig.n_vlines = 1;
		return;
	}
	const struct mg_param *xp = mg_param_find(b->xi.name);  /* the default sweep key's */
	if (!xp || !(xp->flags & MG_P_SWEEP) || t->n_refs == 0) /* a sweep's, or the study's */
		return;
	int n = snprintf(b->subtitle, sizeof b->subtitle, "reference speeds:");
	for (int i = 0; i < t->n_refs; i++) {
		bool named = false;
		for (int j = 0; j < i && !named; j++)
			named = strcmp(t->ref_kind[j], t->ref_kind[i]) == 0;
		if (!named && n < (int)sizeof b->subtitle - 80)
			n += snprintf(b->subtitle + n, sizeof b->subtitle - (size_t)n,
			              "%s %s %s %.3g Hz", i ? "," : "", t->ref_code[i],
			              t->ref_kind[i], t->ref_hz[i]);
		snprintf(b->vl_text[i], sizeof b->vl_text[i], "%s%d", t->ref_code[i],
		         t->ref_order[i]);
		b->vl[i] = (struct mg_fig_vline){t->ref_ms[i] * b->xi.scale, b->vl_text[i]};
	}
	snprintf(b->subtitle + n, sizeof b->subtitle - (size_t)n,
	         "; each at v = f L / i (the magnets': f d / i), i its order");
	b->fig.vlines = b->vl;
	b->fig.n_vlines = t->n_refs;
	b->fig.subtitle = b->subtitle;
}

/* the series, panels and labels; false after saying why */
static bool make_figure(struct build *b)
{
	const struct table *t = &b->t;
	if (!labels_match(b))
		return false;
	if (t->sweep && t->n_early == t->n_rows) {
		fprintf(
		    stderr,
		    "maglev plot: %s: no run completed (all %d ended in contact, lost levitation "
		    "or diverged): no peaks over the route to draw\n",
		    b->rq->csv, t->n_rows);
		return false;
	}
	int n = b->n_y * b->n_groups;
	b->xs = malloc((size_t)t->n_rows * (size_t)n * sizeof *b->xs);
	b->ys = malloc((size_t)t->n_rows * (size_t)n * sizeof *b->ys);
	bool bands = false;
	for (int yi = 0; yi < b->n_y; yi++)
		bands |= b->band[yi] >= 0;
	if (bands) {
		b->lo = malloc((size_t)t->n_rows * (size_t)n * sizeof *b->lo);
		b->hi = malloc((size_t)t->n_rows * (size_t)n * sizeof *b->hi);
		b->fig.bands = b->bands;
		snprintf(b->note, sizeof b->note,
		         "shaded: the mean ± one standard deviation "
		         "over the rails (maglev --seeds, M-9.8)");
		b->fig.note = b->note;
	}
	if (!b->xs || !b->ys || (bands && (!b->lo || !b->hi))) {
		fprintf(stderr, "maglev plot: out of memory\n");
		return false;
	}
	if (b->n_groups > 8) { /* many curves of one key: coloured by its value on a bar */
		snprintf(b->colorbar, sizeof b->colorbar, "%s%s%s%s", b->gi.quantity,
		         b->gi.unit[0] ? " [" : "", b->gi.unit, b->gi.unit[0] ? "]" : "");
		b->fig.colorbar = b->colorbar;
	}
	int panel[MAX_Y];
	for (int yi = 0; yi < b->n_y; yi++)
		if ((panel[yi] = panel_of(b, yi)) < 0) {
			fprintf(
			    stderr,
			    "maglev plot: more than %d units in --y: plot them in two figures\n",
			    MG_FIG_MAX_PANELS);
			return false;
		}
	for (int yi = 0; yi < b->n_y; yi++)
		for (int gi = 0; gi < b->n_groups; gi++) {
			int s = yi * b->n_groups + gi;
			if (!fill_series(b, yi, gi, s))
				return false;
			b->series[s].panel = panel[yi];
		}
	b->n_series = n;
	b->fig.series = b->series;
	b->fig.n_series = n;
	label_panels(b, panel);
	titles(b);
	reference_lines(b);
	plot_limits_find(t, b->xi.name, b->xi.scale, b->n_y, b->yc, b->yi, panel, &b->lim);
	b->fig.limits = b->lim.hl;
	b->fig.n_limits = b->lim.n_hl;
	b->fig.xbands = b->lim.xb;
	b->fig.n_xbands = b->lim.n_xb;
	if (t->n_early)
		fprintf(
		    stderr,
		    "maglev plot: %d of %d runs ended early (contact, lost or diverged) and are "
		    "left out: their peaks are not the response over the route\n",
		    t->n_early, t->n_rows);
	return true;
}

/*
 * The surface's size and resolution: --size as given (px at 100 dpi, as
 * matplotlib saves, or pt for SVG and PDF), --dpi N an 8 x 5 in figure at N
 * dpi, else 8 x 5 in at 200 dpi (1600 x 1000 px, 576 x 360 pt).
 */
static void figure_size(const struct mg_plot_request *rq, enum mg_fig_format fmt, int *w, int *h,
                        double *dpi)
{
	bool png = fmt == MG_FIG_PNG;
	*w = rq->width;
	*h = rq->height;
	*dpi = 100.0;
	if (rq->dpi > 0 || *w <= 0 || *h <= 0) {
		*dpi = rq->dpi > 0 ? rq->dpi : 200.0;
		double k = png ? *dpi : 72.0;
		*w = (int)lround(8.0 * k);
		*h = (int)lround(5.0 * k);
	}
}

/* What went where, for the reader of the terminal and for tests: title, each panel's label
 * and curves (as the legend names them), the colour bar, the reference lines. */
static void describe(const struct build *b, const struct mg_fig_layout *l)
{
	const struct mg_fig *f = &b->fig;
	printf("  title: %s\n  x: %s\n", f->title, f->xlabel);
	for (int p = 0; p < f->n_panels; p++) {
		printf("  panel %d: %s:", p + 1, f->panels[p].ylabel);
		int n = 0;
		for (int s = 0; s < f->n_series && n < 8; s++)
			if (f->series[s].panel == p) {
				printf("%s %s", n++ ? ";" : "", f->series[s].label);
				if (l->same[s])
					printf(" (identical to %s)",
					       f->series[l->same[s] - 1].label);
				else if (l->near[s])
					printf(" (within 0.1 %% of %s)",
					       f->series[l->near[s] - 1].label);
			}
		int more = 0;
		for (int s = 0; s < f->n_series; s++)
			more += f->series[s].panel == p;
		printf("%s\n", more > n ? "; ..." : "");
	}
	if (f->colorbar)
		printf("  colour bar: %s\n", f->colorbar);
	if (b->lim.said[0])
		printf("  %s\n", b->lim.said);
	if (f->n_vlines)
		printf("  reference lines: %d (%d labelled, none over another)%s%s\n", f->n_vlines,
		       l->n_labels, f->subtitle ? "; " : "", f->subtitle ? f->subtitle : "");

	if (f->note)
		printf("  note: %s\n", f->note);
}

static int write_figure(struct build *b, const char *path, enum mg_fig_format fmt)
{
	int w, h;
	double dpi;
	figure_size(b->rq, fmt, &w, &h, &dpi);
	char err[1024];
	struct mg_file o;
	if (!mg_file_open(&o, path, err, sizeof err)) {
		fprintf(stderr, "maglev plot: %s\n", err);
		return MG_EXIT_IO;
	}
	struct mg_fig_layout l;
	if (!mg_fig_write(&b->fig,
	                  &(struct mg_fig_page){
	                      .format = fmt, .file = o.f, .width = w, .height = h, .dpi = dpi},
	                  &l, err, sizeof err)) {
		mg_file_abort(&o);
		fprintf(stderr, "maglev plot: %s: %s\n", path, err);
		return MG_EXIT_IO;
	}
	if (!mg_file_commit(&o, err, sizeof err)) {
		fprintf(stderr, "maglev plot: %s\n", err);
		return MG_EXIT_IO;
	}
	printf("%s: %d series in %d panel%s, %dx%d %s\n", path, b->n_series, b->fig.n_panels,
	       b->fig.n_panels == 1 ? "" : "s", w, h, fmt == MG_FIG_PNG ? "px" : "pt");
	describe(b, &l);
	return MG_EXIT_OK;
}

int mg_plot_csv(const struct mg_plot_request *rq)
{
	char out[4096];
	if (rq->out)
		snprintf(out, sizeof out, "%s", rq->out);
	else
		default_out(rq->csv, out, sizeof out);
	/* the figure would replace its own data */
	if (mg_refuse_input("plot", "--out", out, &(struct mg_input){rq->csv, "the CSV"}, 1, NULL))
		return MG_EXIT_USAGE;
	enum mg_fig_format fmt = MG_FIG_PNG; /* a name without an extension: a PNG */
	const char *base = strrchr(out, '/');
	if (strchr(base ? base : out, '.') && !mg_fig_format_of(out, &fmt)) {
		fprintf(stderr,
		        "maglev plot: --out %s: name it .png, .svg or .pdf (the format "
		        "follows the extension)\n",
		        out);
		return MG_EXIT_USAGE;
	}
	struct build *b = calloc(1, sizeof *b);
	if (!b) {
		fprintf(stderr, "maglev plot: out of memory\n");
		return MG_EXIT_IO;
	}
	b->rq = rq;
	int rc = MG_EXIT_USAGE;
	if (!table_read(rq->csv, &b->t)) {
		free(b);
		return MG_EXIT_USAGE;
	}
	if (pick_columns(b) && make_figure(b))
		rc = write_figure(b, out, fmt);
	free(b->xs);
	free(b->ys);
	free(b->lo);
	free(b->hi);
	table_free(&b->t);
	free(b);
	return rc;
}

static const char usage_text[] =
    "usage: maglev plot CSV [--out FILE.png|.svg|.pdf] [--y COL,COL...] [--x COL]\n"
    "       [--title TEXT] [--labels 'A;B'] [--size WxH | --dpi N] [--abs | --signed]\n"
    "       [--logx]\n"
    "  CSV of maglev run (time histories; x = t) or maglev sweep (peaks against the\n"
    "  swept value, reference speeds marked); columns by name, e.g. --y body_acc,frame_acc\n";

/* a switch of no value (--abs, --signed, --logx) into rq; false if a is none */
static bool plot_switch(const char *a, struct mg_plot_request *rq)
{
	bool *to = strcmp(a, "--abs") == 0      ? &rq->abs_peaks
	           : strcmp(a, "--signed") == 0 ? &rq->signed_peaks
	           : strcmp(a, "--logx") == 0   ? &rq->logx
	                                        : NULL;
	if (to)
		*to = true;
	return to != NULL;
}

/* --size and --dpi: their value into rq; false after saying what is wrong */
static bool plot_size(const char *a, const char *v, struct mg_plot_request *rq)
{
	if (strcmp(a, "--size") == 0) {
		if (!mg_parse_size(v, &rq->width, &rq->height) || rq->width < MG_FIG_MIN_SIZE ||
		    rq->height < MG_FIG_MIN_SIZE || rq->width > MG_FIG_MAX_SIZE ||
		    rq->height > MG_FIG_MAX_SIZE) {
			fprintf(stderr,
			        "maglev plot: --size: must be WIDTHxHEIGHT, %d to %d px a "
			        "side (got %s)\n",
			        MG_FIG_MIN_SIZE, MG_FIG_MAX_SIZE, v);
			return false;
		}
	} else if (!mg_parse_real(v, &rq->dpi) || !(rq->dpi >= 10 && rq->dpi <= 1000)) {
		fprintf(stderr,
		        "maglev plot: --dpi: must be 10 to 1000 (an 8 x 5 in "
		        "figure; got %s)\n",
		        v);
		return false;
	}
	return true;
}

/* an option a with its value v into rq; false after saying what is wrong */
static bool plot_option(const char *a, const char *v, struct mg_plot_request *rq)
{
	const char **to = strcmp(a, "--out") == 0 || strcmp(a, "-o") == 0 ? &rq->out
	                  : strcmp(a, "--y") == 0                         ? &rq->y
	                  : strcmp(a, "--x") == 0                         ? &rq->x
	                  : strcmp(a, "--title") == 0                     ? &rq->title
	                  : strcmp(a, "--labels") == 0                    ? &rq->labels
	                                                                  : NULL;
	if (to) {
		*to = v;
		return true;
	}
	if (strcmp(a, "--size") == 0 || strcmp(a, "--dpi") == 0)
		return plot_size(a, v, rq);
	fprintf(stderr, "maglev plot: unexpected argument '%s'\n%s", a, usage_text);
	return false;
}

/* the command line into rq, as written; MG_EXIT_OK or MG_EXIT_USAGE after saying why */
static int plot_parse(int argc, char **argv, struct mg_plot_request *rq)
{
	for (int i = 1; i < argc; i++) {
		const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
		if (a[0] != '-') {
			if (rq->csv) {
				fprintf(stderr, "maglev plot: one CSV at a time (got '%s')\n%s", a,
				        usage_text);
				return MG_EXIT_USAGE;
			}
			rq->csv = a;
			continue;
		}
		if (plot_switch(a, rq))
			continue;
		if (!v) {
			fprintf(stderr, "maglev plot: %s needs a value\n%s", a, usage_text);
			return MG_EXIT_USAGE;
		}
		i++;
		if (!plot_option(a, v, rq))
			return MG_EXIT_USAGE;
	}
	return MG_EXIT_OK;
}

/* the request as a whole: a CSV, and no two options that contradict each other;
 * MG_EXIT_OK or MG_EXIT_USAGE after saying why */
static int plot_check(const struct mg_plot_request *rq)
{
	const char *why =
	    !rq->csv                            ? NULL
	    : rq->out && !*rq->out              ? "--out needs a file name (.png, .svg or .pdf)"
	    : rq->abs_peaks && rq->signed_peaks ? "--abs and --signed say opposite things: give one"
	    : rq->width && rq->dpi > 0 ? "--size and --dpi both set the figure's size: give one"
	    : rq->y && !*rq->y         ? "--y needs the columns to draw, e.g. --y body_acc"
	                               : "";
	if (!why) {
		fprintf(stderr, "maglev plot: which CSV?\n%s", usage_text);
		return MG_EXIT_USAGE;
	}
	if (why[0]) {
		fprintf(stderr, "maglev plot: %s\n", why);
		return MG_EXIT_USAGE;
	}
	return MG_EXIT_OK;
}

/* parse, check, then read, draw and write (mg_plot_csv) */
int mg_cmd_plot(int argc, char **argv)
{
	struct mg_plot_request rq = {0};
	int rc = plot_parse(argc, argv, &rq);
	if (rc == MG_EXIT_OK)
		rc = plot_check(&rq);
	return rc == MG_EXIT_OK ? mg_plot_csv(&rq) : rc;
}
