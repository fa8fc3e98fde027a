/*
 * What the explorer's views share (glyphs, number formats, plot frames), the
 * table of views and the states they own.  A view is a file view_NAME.c with
 * its struct view_ops (state_size: its own struct, defined in that file) and
 * a row here; the parameter panel is panel.c.
 */
#include "views.h"
#include "frame.h"
#include "term.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

extern const struct view_ops view_help, view_run, view_peaks, view_sweep, view_elev, view_loop,
    view_modes;

void fmt_value(char *buf, size_t len, double v, const char *unit)
{
	if (!isfinite(v))
		snprintf(buf, len, "-");
	else
		snprintf(buf, len, "%.4g %s", v, unit);
}

double tui_round_step(double raw)
{
	if (!(raw > 0.0))
		return 1.0;
	double p = pow(10.0, floor(log10(raw))), m = raw / p;
	return (m <= 1.0 ? 1.0 : m <= 2.0 ? 2.0 : m <= 5.0 ? 5.0 : 10.0) * p;
}

void fmt_wall(char *buf, size_t len, double seconds)
{
	if (seconds < 1.0)
		snprintf(buf, len, "%.3g ms", seconds * 1e3);
	else
		snprintf(buf, len, "%.3g s", seconds);
}

void fmt_diff(char *buf, size_t len, double a, double b)
{
	double d = b != 0.0 ? 100.0 * (a / b - 1.0) : 0.0;
	if (fabs(d) < 0.05) /* no "-0.0 %": a difference below the digit shown is none */
		snprintf(buf, len, "%6s %%", "0.0");
	else
		snprintf(buf, len, "%+6.1f %%", d);
}

/* ---- glyphs: Unicode when the locale is UTF-8, ASCII otherwise ---- */

unsigned tui_glyph(enum glyph g)
{
	static const unsigned utf8[G_COUNT] = {0x2500, 0x2502, 0x252c, 0x2584,
	                                       0x2502, 0x00b7, 0x250a, 0x2534};
	static const unsigned ascii[G_COUNT] = {'-', '|', '+', '=', '|', '.', ':', '+'};
	return term_utf8() ? utf8[g] : ascii[g];
}

/* A plot's value range with 5 % margins; with no data, [empty_lo, empty_lo + 2] or [0, 1]. */
void tui_pad_range(double *lo, double *hi, double empty_lo)
{
	if (!(*hi >= *lo)) {
		*lo = empty_lo;
		*hi = empty_lo < 0.0 ? -empty_lo : 1.0;
	}
	double pad = 0.05 * (*hi - *lo);
	if (pad == 0.0)
		pad = fabs(*hi) > 0 ? 0.1 * fabs(*hi) : 1.0;
	*lo -= pad;
	*hi += pad;
}

/* A plot's top line: its title on the left, the peak on the right; where
 * both do not fit, the title drops its label and keeps name and unit. */
void tui_plot_header(struct rect r, char *title, size_t len, const char *key, const char *unit,
                     const char *peak)
{
	int pl = (int)strlen(peak);
	if ((int)strlen(title) + pl + 1 > r.w)
		snprintf(title, len, "%s [%s]", key, unit);
	tui_put_linef(r.y, r.x, r.w - pl - 1, R_HEADER, "%s", title);
	term_put(r.y, r.x + r.w - pl, pl, R_NORMAL, peak);
}

/* ---- a list taller than its rows: the rows shown and what is not ---- */

struct tui_list tui_list_fit(struct rect r, int total, int *scroll)
{
	struct tui_list l = {0, total, r.y};
	if (total <= r.h || r.h < 3) {
		*scroll = 0;
		l.shown = total < r.h ? total : r.h;
		return l;
	}
	/* the last scroll shows the last item on the last row, a marker on the first */
	int most = total - r.h + 1;
	if (*scroll > most)
		*scroll = most;
	if (*scroll < 0)
		*scroll = 0;
	l.first = *scroll;
	int rows = r.h - (l.first > 0);
	l.y = r.y + (l.first > 0);
	l.shown = total - l.first > rows ? rows - 1 : total - l.first;
	return l;
}

void tui_list_marks(struct rect r, struct tui_list l, int total, const char *one, const char *many)
{
	char line[160];
	int below = total - l.first - l.shown;
	if (l.first > 0) {
		snprintf(line, sizeof line, "-- %d %s above: k or PgUp --", l.first,
		         l.first == 1 ? one : many);
		term_put(r.y, r.x, r.w, R_WARN, line);
	}
	if (below > 0) {
		snprintf(line, sizeof line, "-- %d more %s: j or PgDn --", below,
		         below == 1 ? one : many);
		term_put(l.y + l.shown, r.x, r.w, R_WARN, line);
	}
}

const struct view_ops *const views[VIEW_COUNT] = {
    [VIEW_RUN] = &view_run,   [VIEW_PEAKS] = &view_peaks, [VIEW_SWEEP] = &view_sweep,
    [VIEW_ELEV] = &view_elev, [VIEW_LOOP] = &view_loop,   [VIEW_MODES] = &view_modes,
    [VIEW_HELP] = &view_help,
};

/* ---- each view's own state, kept here for the session ---- */

void *tui_view_state(struct tui *t, enum view_id v)
{
	return t->view_state[v];
}

bool views_init(struct tui *t)
{
	for (int v = 0; v < VIEW_COUNT; v++) {
		if (views[v]->state_size == 0)
			continue;
		t->view_state[v] = calloc(1, views[v]->state_size);
		if (!t->view_state[v]) {
			views_finish(t);
			return false;
		}
	}
	return true;
}

bool views_poll(struct tui *t)
{
	bool busy = false;
	for (int v = 0; v < VIEW_COUNT; v++)
		if (views[v]->poll && views[v]->poll(t))
			busy = true;
	return busy;
}

void views_finish(struct tui *t)
{
	for (int v = 0; v < VIEW_COUNT; v++) {
		bool kept = views[v]->state_size == 0 || t->view_state[v];
		if (kept && views[v]->finish)
			views[v]->finish(t);
		free(t->view_state[v]);
		t->view_state[v] = NULL;
	}
}

bool tui_scroll_key(int *scroll, int key, int page)
{
	switch (key) {
	case TK_UP:
	case 'k': --*scroll; return true;
	case TK_DOWN:
	case 'j': ++*scroll; return true;
	case TK_PGUP: *scroll -= page; return true;
	case TK_PGDN: *scroll += page; return true;
	}
	return false;
}
