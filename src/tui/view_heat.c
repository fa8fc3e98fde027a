/*
 * A sweep of two keys as a heat map: the first key across, the second up,
 * each run a cell whose glyph and colour say which fifth of the range its
 * value lies in, and the values under a cursor (, . along the first key,
 * < > along the second) written out in full below.
 */
#include "app.h"
#include "frame.h"
#include "lineedit.h"
#include "sweep_answer.h"
#include "term.h"
#include "view_sweep.h"
#include "views.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

enum { LEVELS = 5 };

static const char *level_glyph(int k)
{
	static const char *utf8[LEVELS] = {"·", "░", "▒", "▓", "█"};
	static const char *ascii[LEVELS] = {".", ":", "+", "#", "@"};
	return term_utf8() ? utf8[k] : ascii[k];
}

/* the key as the heat map names it: the default sweep key's symbol ("v"), else its name in
 * its section */
static const char *key_name(const struct mg_param *p)
{
	const struct mg_param *k = p ? p : mg_param_sweep_key(); /* params.def MG_P_SWEEP */
	return mg_param_symbol(k, k->key);
}

static const char *key_unit(const struct mg_param *p)
{
	if (!p)
		return "km/h";
	return strcmp(p->show_unit, "1") ? p->show_unit : "";
}

/* the job of cell (i1, i2) if it ran, else -1 */
static int cell_job(const struct sweep *sw, int i1, int i2)
{
	int j = sw->cell[i1 + sw->n1 * i2];
	return j >= 0 && atomic_load(&sw->jobs[j].done) ? j : -1;
}

static bool failed(const struct mg_job *j)
{
	return j->sum.event.status == MG_ERR_CONTACT || j->sum.event.status == MG_ERR_LOST;
}

/* the plotted channel: the first one on */
static enum sweep_channel heat_channel(const struct tui *t)
{
	for (int c = 0; c < SW_COUNT; c++) /* one the scene's runs have */
		if (t->sweep_on[c] && sweep_channel_present((enum sweep_channel)c, &t->scene))
			return (enum sweep_channel)c;
	return SW_SPAN_ACC; /* every model has it */
}

static void value_range(const struct sweep *sw, enum sweep_channel c, double *lo, double *hi)
{
	*lo = INFINITY;
	*hi = -INFINITY;
	for (int i = 0; i < sw->n; i++)
		if (atomic_load(&sw->jobs[i].done) && !failed(&sw->jobs[i])) {
			double v = sweep_value(&sw->jobs[i], c);
			*lo = fmin(*lo, v);
			*hi = fmax(*hi, v);
		}
	if (!(*hi > *lo)) {
		*hi = isfinite(*lo) ? *lo + 1.0 : 1.0;
		*lo = isfinite(*lo) ? *lo : 0.0;
	}
}

static int level_of(double v, double lo, double hi)
{
	int k = (int)floor((v - lo) / (hi - lo) * LEVELS);
	return k < 0 ? 0 : k >= LEVELS ? LEVELS - 1 : k;
}

/* The map's cells: column col of pw shows value i1 = col n1 / pw (each value as wide as it
 * can be), row row of ph shows i2 from the top. */
static int col_value(const struct sweep *sw, int col, int pw)
{
	return (int)((long)col * sw->n1 / pw);
}

static int row_value(const struct sweep *sw, int row, int ph)
{
	return sw->n2 - 1 - (int)((long)row * sw->n2 / ph);
}

/* The column that marks a row's allowed value (M-9.9) inside the range: the last of the
 * last passing value's cells, just before the first failing one; -1 if none. */
static int allowed_col(const struct sweep *sw, const struct sweep_answer *ans, int pw)
{
	if (ans->a.what != MG_ALLOWED_CROSSED || ans->a.point < 1)
		return -1;
	int mark = -1;
	for (int col = 0; col < pw; col++)
		if (col_value(sw, col, pw) == ans->a.point - 1)
			mark = col;
	return mark;
}

static void draw_cells(const struct tui *t, struct rect m, double lo, double hi)
{
	const struct sweep *sw = &t->sweep;
	enum sweep_channel c = heat_channel(t);
	static struct sweep_answer ans;
	for (int row = 0; row < m.h; row++) {
		int i2 = row_value(sw, row, m.h);
		bool answered = sweep_answer_find(sw, i2, &ans);
		int mark = answered ? allowed_col(sw, &ans, m.w) : -1;
		for (int col = 0; col < m.w; col++) {
			int i1 = col_value(sw, col, m.w), j = cell_job(sw, i1, i2);
			bool cursor = i1 == sw->cur1 && i2 == sw->cur2;
			bool fails = answered && j >= 0 && !failed(&sw->jobs[j]) && ans.fails[i1];
			if (j >= 0 && !failed(&sw->jobs[j]) && (fails || col == mark)) {
				/* the allowed value's column, a cell failing a criterion: their own
				 */
				char glyph[8];
				unsigned g = tui_glyph(G_VLINE);
				snprintf(glyph, sizeof glyph, "%s",
				         fails      ? "!"
				         : g == '|' ? "|"
				                    : "\u2502");
				term_put(m.y + row, m.x + col, 1, cursor ? R_SELECT : R_WARN,
				         glyph);
			} else if (sw->cell[i1 + sw->n1 * i2] < 0) {
				term_cell(m.y + row, m.x + col, cursor ? R_SELECT : R_DIM, ' ');
			} else if (j < 0) {
				term_put(m.y + row, m.x + col, 1, cursor ? R_SELECT : R_DIM, " ");
			} else if (failed(&sw->jobs[j])) {
				term_put(m.y + row, m.x + col, 1, cursor ? R_SELECT : R_ERROR, "x");
			} else {
				int k = level_of(sweep_value(&sw->jobs[j], c), lo, hi);
				term_put(m.y + row, m.x + col, 1, cursor ? R_SELECT : R_HEAT0 + k,
				         level_glyph(k));
			}
		}
	}
}

/* the second key's values down the left, as many as fit a row apart */
static void draw_axes(const struct tui *t, struct rect m)
{
	const struct sweep *sw = &t->sweep;
	int last = -1;
	for (int row = 0; row < m.h; row++) {
		int i2 = row_value(sw, row, m.h);
		if (i2 == last)
			continue;
		last = i2;
		if (row == 0 || row == m.h - 1 || row % 2 == 0)
			term_putf(m.y + row, m.x - LABEL_W, LABEL_W - 1, R_DIM, "%7.4g",
			          sw->from2 + i2 * sw->step2);
	}
	char a[32], b[32], what[120];
	snprintf(a, sizeof a, "%g", sw->from);
	snprintf(b, sizeof b, "%g", sw->from + (sw->n1 - 1) * sw->step);
	int y = m.y + m.h;
	term_put(y, m.x, m.w, R_DIM, a);
	term_put(y, m.x + m.w - (int)strlen(b), (int)strlen(b), R_DIM, b);
	snprintf(what, sizeof what, "%s [%s]", key_name(sw->key), key_unit(sw->key));
	int wl = (int)strlen(what);
	if (wl < m.w - (int)strlen(a) - (int)strlen(b) - 2)
		term_put(y, m.x + (m.w - wl) / 2, wl, R_DIM, what);
}

/* the levels' glyphs with their lower bounds, then the top: as many digits as fit */
static int draw_scale(const struct tui *t, int y, struct rect r, double lo, double hi, int *extra)
{
	const struct mg_result *ci = &mg_results[sweep_channel_info[heat_channel(t)].id];
	static const char *const formats[] = {"%s%.3g ", "%s%.2g "};
	char text[400];
	for (size_t f = 0; f < 2; f++) {
		int n = 0;
		for (int k = 0; k < LEVELS; k++)
			n += snprintf(text + n, sizeof text - (size_t)n, formats[f], level_glyph(k),
			              lo + (hi - lo) * k / LEVELS);
		snprintf(text + n, sizeof text - (size_t)n, "to %.3g %s, x contact", hi,
		         ci->show_unit);
		if (n + 20 <= r.w)
			break;
	}
	/* drawn level by level, each glyph in its colour; the top and unit on the next line
	 * when they do not fit on this one */
	int x = r.x;
	const char *p = text;
	int lines = 1;
	for (int k = 0; k < LEVELS && x < r.x + r.w; k++) {
		const char *g = level_glyph(k);
		size_t gl = strlen(g), run = strcspn(p + gl, " ") + 1;
		x += term_put(y, x, r.x + r.w - x, R_HEAT0 + k, g);
		char part[64];
		snprintf(part, sizeof part, "%.*s", (int)run, p + gl);
		x += term_put(y, x, r.x + r.w - x, R_DIM, part);
		p += gl + run;
	}
	if ((int)strlen(p) > r.x + r.w - x && *extra > 0) { /* "to 0.73 m/s^2," and below it
		                                            "x contact", or all of it below */
		const char *comma = strstr(p, ", ");
		if (comma && (int)(comma - p) + 1 <= r.x + r.w - x) {
			term_putf(y, x, r.x + r.w - x, R_DIM, "%.*s", (int)(comma - p) + 1, p);
			p = comma + 2;
		}
		x = r.x;
		y++;
		lines++;
		--*extra;
	}
	tui_put_wrapped((struct rect){y, x, 1, r.x + r.w - x}, R_DIM, p);
	return lines;
}

/* what '!' and the line mean, and the cursor's row's allowed value */
static int draw_answer_legend(const struct tui *t, int y, struct rect r, int *extra)
{
	const struct sweep *sw = &t->sweep;
	static struct sweep_answer ans;
	char text[300], allowed[200] = "not all run";
	if (sweep_answer_find(sw, sw->cur2, &ans)) {
		const struct mg_allowed *a = &ans.a;
		snprintf(allowed, sizeof allowed, "%s %s %.4g %s (%s)", key_name(sw->key),
		         a->what == MG_ALLOWED_PASSES || a->what == MG_ALLOWED_PASSES_FROM ? ">="
		         : a->interpolated                                                 ? "="
		                                                                           : "<",
		         a->value, key_unit(sw->key),
		         a->what == MG_ALLOWED_PASSES        ? "passes"
		         : a->what == MG_ALLOWED_PASSES_FROM ? "passes from"
		                                             : sweep_answer_who(a));
	}
	snprintf(text, sizeof text, "! fails, %s allowed: at %s %g, %s",
	         term_utf8() ? "\u2502" : "|", key_name(sw->key2), sw->from2 + sw->cur2 * sw->step2,
	         allowed);
	int lines = tui_put_wrapped((struct rect){y, r.x, *extra > 0 ? 2 : 1, r.w}, R_DIM, text);
	*extra -= lines - 1;
	return lines;
}

/* the values under the cursor, in full */
static void draw_readout(const struct tui *t, int y, struct rect r, int extra)
{
	const struct sweep *sw = &t->sweep;
	enum sweep_channel c = heat_channel(t);
	const struct mg_result *ci = &mg_results[sweep_channel_info[c].id];
	double v1 = sw->from + sw->cur1 * sw->step, v2 = sw->from2 + sw->cur2 * sw->step2;
	char where[200], what[200];
	snprintf(where, sizeof where, "%s %g %s, %s %g %s: ", key_name(sw->key), v1,
	         key_unit(sw->key), key_name(sw->key2), v2, key_unit(sw->key2));
	int j = cell_job(sw, sw->cur1, sw->cur2);
	if (sw->cell[sw->cur1 + sw->n1 * sw->cur2] < 0)
		snprintf(what, sizeof what, "not a valid scene");
	else if (j < 0)
		snprintf(what, sizeof what, "not run yet");
	else if (failed(&sw->jobs[j]))
		snprintf(what, sizeof what, "%s at %.3f s",
		         mg_status_str(sw->jobs[j].sum.event.status), sw->jobs[j].sum.event.t);
	else
		snprintf(what, sizeof what, "%s %.4g %s", ci->symbol, sweep_value(&sw->jobs[j], c),
		         ci->show_unit);
	const char *keys = "  (, . < > move)";
	int x = r.x + term_put(y, r.x, r.w, R_DIM, where);
	if ((int)strlen(what) > r.x + r.w - x && extra-- > 0) { /* the value whole, below */
		x = r.x;
		y++;
	}
	x += term_put(y, x, r.x + r.w - x, R_MARKER, what);
	if ((int)strlen(keys) > r.x + r.w - x) { /* below, or left to ? help */
		if (extra-- <= 0)
			return;
		x = r.x + 2;
		y++;
	}
	term_put(y, x, r.x + r.w - x, R_DIM, keys);
}

void sweep_heat_draw(struct tui *t, int y, struct rect r)
{
	const struct sweep *sw = &t->sweep;
	enum sweep_channel c = heat_channel(t);
	const struct mg_result *ci = &mg_results[sweep_channel_info[c].id];
	int bottom = r.y + r.h;
	/* the header on one line where its shorter form fits (the map keeps its rows) */
	char head[300];
	snprintf(head, sizeof head, "%s [%s] by %s and, up, %s [%s] (p: channel)", ci->symbol,
	         ci->show_unit, key_name(sw->key), key_name(sw->key2), key_unit(sw->key2));
	if ((int)le_chars(head) > r.w)
		snprintf(head, sizeof head, "%s [%s] by %s, up %s [%s]; p: channel", ci->symbol,
		         ci->show_unit, key_name(sw->key), key_name(sw->key2), key_unit(sw->key2));
	y += tui_put_wrapped((struct rect){y, r.x, 2, r.w}, R_HEADER, head);
	double lo, hi;
	value_range(sw, c, &lo, &hi);
	/* axis, scale, allowed, readout below; the last three wrapped onto the rows the map
	 * leaves */
	int ph = bottom - y - 4, pw = r.w - LABEL_W;
	if (ph < 1 || pw < 2)
		return;
	/* every value as many cells as the others (at most two rows: cells near square) */
	if (sw->n1 <= pw)
		pw = sw->n1 * (pw / sw->n1);
	if (sw->n2 <= ph)
		ph = sw->n2 * (ph / sw->n2 < 2 ? ph / sw->n2 : 2);
	struct rect m = {y, r.x + LABEL_W, ph, pw};
	draw_cells(t, m, lo, hi);
	draw_axes(t, m);
	y += ph + 1;
	int extra = bottom - y - 3; /* rows for the texts' second lines */
	y += draw_scale(t, y, r, lo, hi, &extra);
	y += draw_answer_legend(t, y, r, &extra);
	draw_readout(t, y, r, extra);
}

bool sweep_heat_key(struct tui *t, int key)
{
	struct sweep *sw = &t->sweep;
	switch (key) {
	case ',': sw->cur1 = sw->cur1 > 0 ? sw->cur1 - 1 : 0; return true;
	case '.': sw->cur1 = sw->cur1 + 1 < sw->n1 ? sw->cur1 + 1 : sw->n1 - 1; return true;
	case '<': sw->cur2 = sw->cur2 > 0 ? sw->cur2 - 1 : 0; return true;
	case '>': sw->cur2 = sw->cur2 + 1 < sw->n2 ? sw->cur2 + 1 : sw->n2 - 1; return true;
	}
	return false;
}
