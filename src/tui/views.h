/*
 * What the explorer's views share (views.c): the table of views, each
 * view's own state, glyphs, number formats and plot frames.
 */
#ifndef MG_TUI_VIEWS_H
#define MG_TUI_VIEWS_H

#include "app.h"

#include <stdbool.h>
#include <stddef.h>

extern const struct view_ops *const views[VIEW_COUNT];

/**
 * View v's own state: its ops' state_size bytes, zeroed at the start and
 * kept for the session by the app; NULL for a view with none.  Only v's
 * own file reads it (others ask v's functions).
 */
void *tui_view_state(struct tui *t, enum view_id v);
/** Allocates every view's state; false (nothing kept) when out of memory. */
bool views_init(struct tui *t);
/** Each view takes in what its jobs did (ops.poll); true while one of them works. */
bool views_poll(struct tui *t);
/** Each view lets go of what its state holds (ops.finish), then the states are freed. */
void views_finish(struct tui *t);

enum glyph { G_HLINE, G_VLINE, G_SUPPORT, G_CAR, G_MARK, G_ZERO, G_REF, G_TICK, G_COUNT };
/** A drawing glyph: Unicode when the locale is UTF-8, ASCII otherwise. */
unsigned tui_glyph(enum glyph g);
/** A plotted range widened so a flat line shows, and to empty_lo when empty. */
void tui_pad_range(double *lo, double *hi, double empty_lo);
/** A plot's top line: title left, peak right; the title shortens to "key [unit]" to fit. */
void tui_plot_header(struct rect r, char *title, size_t len, const char *key, const char *unit,
                     const char *peak);
/** What of a list shows in its rows: from item first, shown items, the first on row y. */
struct tui_list {
	int first, shown, y;
};
/**
 * A list of total items in the rows of r, scrolled by *scroll (clamped here):
 * where it does not fit, the first row says how many are above (once
 * scrolled) and the row below the last shown how many more there are.
 */
struct tui_list tui_list_fit(struct rect r, int total, int *scroll);
/** Draws the markers of tui_list_fit's l: "-- 3 more spans: j or PgDn --" (one, many: "span"). */
void tui_list_marks(struct rect r, struct tui_list l, int total, const char *one, const char *many);
/* The width of a plot's left labels (values, names), in columns. */
enum { LABEL_W = 8 };

/* Formats a number as maglev run does (%.4g) with its unit. */
void fmt_value(char *buf, size_t len, double v, const char *unit);
/** The scrolling keys of a view's list (k Up, j Down a line; PgUp, PgDn by page lines) on
 * *scroll; false for another key. */
bool tui_scroll_key(int *scroll, int key, int page);
/** A run's wall time: "54.3 ms", or "3.26 s" from a second on. */
void fmt_wall(char *buf, size_t len, double seconds);
/** a against b as "+53.7 %", " 0.0 %" when below the digit shown (never "-0.0 %"). */
void fmt_diff(char *buf, size_t len, double a, double b);
/** 1, 2 or 5 times a power of ten, at least raw: an axis's tick step. */
double tui_round_step(double raw);

#endif
