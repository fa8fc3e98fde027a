/*
 * The speed sweep: peaks against speed as a parallel sweep fills them in, with
 * the reference speeds.
 */
#include "view_sweep.h"
#include "app.h"
#include "canvas.h"
#include "frame.h"
#include "scene_io.h"
#include "session.h"
#include "sweep_answer.h"
#include "term.h"
#include "views.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the speed sweep ---- */

/* The swept key as the view names it (the default sweep key by its symbol, "v"), and its
 * shown unit. */
static const char *sweep_name(const struct sweep *sw)
{
	const struct mg_param *p = sw->key ? sw->key : mg_param_sweep_key();
	return mg_param_symbol(p, p->name);
}

static const char *sweep_unit(const struct sweep *sw)
{
	if (!sw->key)
		return "km/h";
	return strcmp(sw->key->show_unit, "1") ? sw->key->show_unit : "1";
}

/*
 * A family's code, the same as maglev plot's in every figure (plot_table.c): D the
 * magnets at the span's f3 (the deck), M the magnets at f1, S the span at f1, else the
 * initials of what the span passing meets: FH frame heave, FP frame pitch, BH body heave.
 */
static void family_code(const char *kind, char code[4])
{
	const char *k = strstr(kind, "= ");
	k = k ? k + 2 : kind;
	if (strncmp(kind, "magnet passing", 14) == 0) {
		snprintf(code, 4, "%s", strncmp(k, "span f3", 7) == 0 ? "D" : "M");
		return;
	}
	if (strncmp(k, "span f1", 7) == 0) {
		snprintf(code, 4, "S");
		return;
	}
	int c = 0;
	for (const char *w = k; *w && *w != '(' && c < 3; w++)
		if (w == k || w[-1] == ' ')
			code[c++] = (char)(*w >= 'a' && *w <= 'z' ? *w - 32 : *w);
	code[c] = '\0';
}

/* The families of reference speeds, in their order of appearance. */
static int family_of(const struct mg_resonance *ref, const char **kinds, int *n_kinds)
{
	for (int j = 0; j < *n_kinds; j++)
		if (!strcmp(kinds[j], ref->kind))
			return j;
	if (*n_kinds == 8)
		return 7;
	kinds[*n_kinds] = ref->kind;
	return (*n_kinds)++;
}

/* The sweep's answer on a strip: the allowed value a line of its own glyph, each failing
 * point a '!' on the bottom row (sweep_answer.c, M-9.9). */
static void answer_marks(struct canvas *cv, const struct sweep *sw, const struct sweep_answer *ans,
                         double x0, double x1, int ph)
{
	int per = cv->braille ? 2 : 1;
	if (ans->a.what == MG_ALLOWED_CROSSED || ans->a.what == MG_ALLOWED_PASSES_FROM) {
		int col = (int)lround((ans->a.value - x0) / (x1 - x0) * (cv->px - 1)) / per;
		for (int i = 1; i < ph && col >= 0 && col < cv->w; i++)
			canvas_deco(cv, col, i, tui_glyph(G_VLINE), R_WARN);
	}
	for (int i = 0; i < sw->n && i < ans->n; i++) {
		int col = (int)lround((sw->speed[i] - x0) / (x1 - x0) * (cv->px - 1)) / per;
		if (ans->fails[i] && col >= 0 && col < cv->w && ph > 1)
			canvas_deco(cv, col, ph - 1, '!', R_ERROR);
	}
}

static void sweep_strip(struct tui *t, enum sweep_channel c, struct rect r,
                        const struct sweep_answer *ans)
{
	const struct sweep *sw = &t->sweep;
	const struct sweep_channel_info *ci = &sweep_channel_info[c];
	const struct mg_result *res = &mg_results[ci->id];
	bool least = res->take == MG_TAKE_MIN;
	/* the largest value (the least of a minimum) and its speed */
	double lo = INFINITY, hi = -INFINITY, best = NAN, best_v = NAN;
	for (int i = 0; i < sw->n; i++) {
		if (!atomic_load(&sw->jobs[i].done))
			continue;
		double v = sweep_value(&sw->jobs[i], c);
		lo = fmin(lo, v);
		hi = fmax(hi, v);
		bool better = least ? !(v >= best) : !(v <= best);
		if (better) {
			best = v;
			best_v = sw->speed[i];
		}
	}
	char title[160], peak[100] = "";
	snprintf(title, sizeof title, "%s [%s] %s", res->symbol, res->show_unit, ci->label);
	if (isfinite(best))
		snprintf(peak, sizeof peak, "%s %.4g at %g %s", least ? "min" : "max", best, best_v,
		         sweep_unit(sw));
	tui_plot_header(r, title, sizeof title, res->symbol, res->show_unit, peak);
	int ph = r.h - 1, pw = r.w - LABEL_W;
	if (ph < 1 || pw < 2)
		return;
	tui_pad_range(&lo, &hi, 0.0);
	struct canvas *cv = &t->canvas;
	canvas_init(cv, pw, ph, term_utf8());
	double x0 = sw->from, x1 = sw->speed[sw->n - 1];
	if (!(x1 > x0))
		x1 = x0 + 1;
	/* each reference speed a dotted line, its family's letter on top; where two fall in one
	 * column one line stands for both, lettered '*' if their families differ */
	const char *kinds[8];
	int n_kinds = 0;
	signed char top[CANVAS_MAX_CELLS / 8]; /* the family a column's line is, -2 two */
	memset(top, -1, sizeof top);
	for (int k = 0; k < sw->n_refs; k++) {
		int col =
		    (int)lround((mg_param_shown(mg_param_sweep_key(), sw->refs[k].speed) - x0) /
		                (x1 - x0) * (cv->px - 1)) /
		    (cv->braille ? 2 : 1);
		int fam = family_of(&sw->refs[k], kinds, &n_kinds);
		if (col < 0 || col >= cv->w || col >= (int)sizeof top)
			continue;
		top[col] = top[col] != -1 && top[col] != fam ? -2 : (signed char)fam;
		for (int i = 1; i < ph; i++)
			canvas_deco(cv, col, i, tui_glyph(G_REF), R_REF);
	}
	/* each line's code on top, whole with a blank before the next line or else '*' (as two
	 * families in one column): a code cut to "F" would name another family */
	int lim = cv->w < (int)sizeof top ? cv->w : (int)sizeof top;
	for (int col = 0; col < lim; col++) {
		if (top[col] == -1)
			continue;
		char code[4] = "*";
		if (top[col] >= 0)
			family_code(kinds[top[col]], code);
		int len = (int)strlen(code);
		for (int i = 1; i <= len && len > 1;
		     i++) /* and a blank after it: "FHFP" reads ill */
			if (col + i >= lim ? i < len : top[col + i] != -1)
				snprintf(code, sizeof code, "*");
		for (int i = 0; code[i]; i++)
			canvas_deco(cv, col + i, 0, (unsigned char)code[i], R_REF);
	}
	if (ans)
		answer_marks(cv, sw, ans, x0, x1, ph);
	int px = -1, py = -1;
	for (int i = 0; i < sw->n; i++) {
		if (!atomic_load(&sw->jobs[i].done)) {
			px = -1;
			continue;
		}
		double v = sweep_value(&sw->jobs[i], c);
		int X = (int)lround((sw->speed[i] - x0) / (x1 - x0) * (cv->px - 1));
		int Y = (int)lround((hi - v) / (hi - lo) * (cv->py - 1));
		if (px < 0)
			canvas_dot(cv, 0, X, Y);
		else
			canvas_line(cv, 0, px, py, X, Y);
		px = X;
		py = Y;
		if (sw->jobs[i].sum.event.status == MG_ERR_CONTACT ||
		    sw->jobs[i].sum.event.status == MG_ERR_LOST)
			canvas_dot(cv, 1, X, Y); /* contact or lost: shown in the pinned colour */
	}
	canvas_draw(cv, r.y + 1, r.x + LABEL_W);
	term_putf(r.y + 1, r.x, LABEL_W - 1, R_DIM, "%7.3g", hi);
	if (ph > 1)
		term_putf(r.y + ph, r.x, LABEL_W - 1, R_DIM, "%7.3g", lo);
}

/* A legend line "A span f1 6.48 Hz (f L/i): 583 292 194 146 117" cut to w columns at a
 * whole speed, the speeds left out counted at its end ("... 146 +1"). */
static void fit_speeds(char *line, int w)
{
	int n = (int)strlen(line);
	if (n <= w)
		return;
	const char *colon = strchr(line, ':');
	int first = colon ? (int)(colon - line) + 1 : 0, total = 0;
	for (int i = first; i < n; i++)
		total += line[i] == ' ';
	for (int cut = n; cut > first; cut--) {
		if (line[cut] != ' ' && line[cut] != '\0')
			continue;
		int kept = 0;
		for (int i = first; i < cut; i++)
			kept += line[i] == ' ';
		char tail[16];
		int t = snprintf(tail, sizeof tail, " +%d", total - kept);
		if (cut + t <= w) {
			memcpy(line + cut, tail, (size_t)t + 1);
			return;
		}
	}
}

/* A family's short name: "span f1" for "span passing = span f1", "magnets f1" for the magnets'. */
static const char *family_short(const char *kind)
{
	if (strncmp(kind, "span passing = ", 15) == 0)
		return kind + 15;
	if (strncmp(kind, "magnet passing = span ", 22) == 0)
		return strcmp(kind + 22, "f3") == 0 ? "magnets f3" : "magnets f1";
	return kind;
}

/*
 * When the first plotted response is largest at the range's end (a rise with
 * no peak inside), the text says where each family's first order lies (by
 * its letter when it is inside the range) and, for the span's families, how
 * much of it the layout leaves (M-9.2b): a resonance inside the range with
 * no peak is one the layout cancels.  0 when there is nothing to say.
 */
static int no_peak_text(const struct tui *t, char *line, size_t size)
{
	const struct sweep *sw = &t->sweep;
	int c = 0;
	while (c < SW_COUNT &&
	       !(t->sweep_on[c] && sweep_channel_present((enum sweep_channel)c, &t->scene)))
		c++;
	if (c == SW_COUNT || sweep_done_count(sw) < sw->n || sw->n < 3 || c == SW_GAP_MIN ||
	    sw->n_first == 0 || sw->key2)
		return 0; /* n_first 0: a sweep of another key than the speed, no resonance speeds
		           */
	int best = 0;
	for (int i = 1; i < sw->n; i++)
		if (sweep_value(&sw->jobs[i], c) > sweep_value(&sw->jobs[best], c))
			best = i;
	if (best != sw->n - 1)
		return 0;
	const char *kinds[8];
	int n_kinds = 0;
	for (int k = 0; k < sw->n_refs; k++)
		family_of(&sw->refs[k], kinds, &n_kinds);
	double top = sw->speed[sw->n - 1], bottom = sw->speed[0];
	int n = snprintf(line, size, "%s rises to %g km/h, no peak inside; i = 1:",
	                 mg_results[sweep_channel_info[c].id].symbol, top);
	int shown = 0, above = 0, below = 0;
	for (int k = 0; k < sw->n_first && n < (int)size - 60; k++) {
		const struct mg_resonance *f = &sw->first[k];
		double kmh = mg_param_shown(mg_param_sweep_key(), f->speed);
		if (kmh < bottom) { /* every order of it below the range: not what the rise meets */
			below++;
			continue;
		}
		above += kmh > top;
		int letter = -1;
		for (int j = 0; j < n_kinds; j++)
			if (!strcmp(kinds[j], f->kind))
				letter = j;
		char code[4];
		family_code(f->kind, code);
		if (letter >= 0)
			n += snprintf(line + n, size - (size_t)n, "%s %s %.0f", shown ? "," : "",
			              code, kmh);
		else
			n += snprintf(line + n, size - (size_t)n, "%s %s %.0f", shown ? "," : "",
			              family_short(f->kind), kmh);
		shown++;
		if (isfinite(f->layout) && f->layout < 0.05)
			n += snprintf(line + n, size - (size_t)n, " (the layout cancels it)");
		else if (isfinite(f->layout))
			n += snprintf(line + n, size - (size_t)n, " (layout leaves %.0f %%)",
			              100 * f->layout);
	}
	if (!shown)
		n += snprintf(line + n, size - (size_t)n, " every family's below %g", bottom);
	if (!above && n < (int)size - 40)
		n += snprintf(line + n, size - (size_t)n, "; none above %g", top);
	else if (below && n < (int)size - 40)
		n += snprintf(line + n, size - (size_t)n, "; %d below %g", below, bottom);
	return n;
}

/* Word-wraps text into rows of w cells from y, at most rows; returns the rows used. */
static int put_wrapped(int y, int x, int w, int rows, enum term_role role, const char *text)
{
	int used = 0;
	while (*text && used < rows && w > 0) {
		int len = (int)strlen(text), cut = len;
		if (len > w) {
			cut = w;
			while (cut > 0 && text[cut] != ' ')
				cut--;
			if (cut == 0)
				cut = w;
		}
		char row[400];
		snprintf(row, sizeof row, "%.*s", cut, text);
		term_put(y + used++, x, w, role, row);
		text += cut;
		while (*text == ' ')
			text++;
	}
	return used;
}

static void sweep_draw(struct tui *t, struct rect r)
{
	struct sweep *sw = &t->sweep;
	int y = r.y, bottom = r.y + r.h;
	if (sw->n == 0) {
		term_put(y, r.x, r.w, R_DIM, "no sweep yet: r starts one");
		return;
	}
	int done = sweep_done_count(sw), contact = 0;
	for (int i = 0; i < sw->n; i++)
		contact += atomic_load(&sw->jobs[i].done) &&
		           (sw->jobs[i].sum.event.status == MG_ERR_CONTACT ||
		            sw->jobs[i].sum.event.status == MG_ERR_LOST);
	char state[160];
	if (sweep_busy(sw))
		snprintf(state, sizeof state, "%d/%d runs, %.1f s", done, sw->n, sweep_wall(sw));
	else
		snprintf(state, sizeof state, "%d/%d runs in %.2f s%s", done, sw->n, sweep_wall(sw),
		         t->sweep_stale ? " (scene changed since: r)" : "");
	if (sw->key2)
		/* the ranges are the map's axes; the header names the keys */
		tui_put_linef(y++, r.x, r.w, R_HEADER, "%s x %s (%d x %d)%s: %s", sweep_name(sw),
		              sw->key2->key, sw->n1, sw->n2, sw->hold ? ", gains held" : "", state);
	else
		tui_put_linef(y++, r.x, r.w, R_HEADER, "%s %g:%g:%g %s%s: %s", sweep_name(sw),
		              sw->from, sw->to, sw->step, sweep_unit(sw),
		              sw->hold ? ", gains held" : "", state);
	if (contact)
		term_putf(y++, r.x, r.w, R_ERROR,
		          "%d runs ended in contact or lost levitation (marked)", contact);
	sweep_note(sw); /* once every run is done: a key that changes nothing, and why */
	for (int k = 0; k < sw->n_notes && y < bottom - 4; k++) {
		/* the reason first (the panel is narrow), then what it is about */
		const struct mg_note_line *o = &sw->notes[k];
		char text[520];
		snprintf(text, sizeof text,
		         "note: %s%s: no acceleration, comfort or deck result changes by more "
		         "than %.1f %% (at most %.3g %%, %s)",
		         o->key,
		         o->retunes ? ": auto gains retune with it; --hold-gains keeps the base "
		                      "scene's (w: add hold)"
		         : o->held  ? ": the auto gains it tunes are held"
		                    : "",
		         100.0 * MG_NOTE_SHARE, 100.0 * o->change, o->column);
		y += put_wrapped(y, r.x, r.w, 4, R_WARN, text);
	}
	if (sw->key2) {
		sweep_heat_draw(t, y, r);
		return;
	}
	/* the allowed value once every run is done: its line, and the marks' legend */
	static struct sweep_answer ans;
	bool answered = sweep_answer_find(sw, 0, &ans);
	if (answered && y < bottom - 4) {
		char text[240];
		sweep_answer_text(&ans.a, sweep_name(sw), sweep_unit(sw), text, sizeof text);
		size_t n = strlen(text);
		snprintf(text + n, sizeof text - n, " (%s marks it, ! a failing point)",
		         term_utf8() ? "\u2502" : "|");
		y += put_wrapped(y, r.x, r.w, 2,
		                 ans.a.what == MG_ALLOWED_PASSES ? R_NORMAL : R_WARN, text);
	}
	/* legend of the reference speeds below the strips: a family a line, its letter first */
	int legend = 0;
	char lines[8][300];
	const char *kinds[8];
	for (int k = 0; k < sw->n_refs; k++) {
		int before = legend;
		int j = family_of(&sw->refs[k], kinds, &legend);
		if (legend > before) {
			const char *kind =
			    family_short(sw->refs[k].kind); /* the rule says what passes */
			const char *rule = strchr(sw->refs[k].rule, ' '); /* "f1 L/i": v = f L/i */
			char code[4];
			family_code(sw->refs[k].kind, code);
			snprintf(lines[j], sizeof lines[0], "%s %s %.3g Hz (f %s):", code, kind,
			         sw->refs[k].freq, rule ? rule + 1 : sw->refs[k].rule);
		}
		size_t len = strlen(lines[j]);
		snprintf(lines[j] + len, sizeof lines[0] - len, " %.0f",
		         mg_param_shown(mg_param_sweep_key(), sw->refs[k].speed));
	}
	char nopeak[400];
	int nopeak_len = no_peak_text(t, nopeak, sizeof nopeak);
	int nopeak_rows = nopeak_len == 0 ? 1 : (nopeak_len + r.w - 12) / (r.w - 10);
	nopeak_rows = nopeak_rows < 1 ? 1 : nopeak_rows > 3 ? 3 : nopeak_rows;
	int room = bottom - y - nopeak_rows - (legend > 0); /* and the no-peak line's rows */
	int show_legend = legend < room / 3 ? legend : room / 3;
	int list[SW_COUNT], n = 0; /* the chosen channels the scene's runs have */
	for (int c = 0; c < SW_COUNT; c++)
		if (t->sweep_on[c] && sweep_channel_present((enum sweep_channel)c, &t->scene))
			list[n++] = c;
	int body = room - show_legend - 1;
	while (n > 1 && body / n < 4)
		n--;
	for (int i = 0; i < n && body > 1; i++) {
		int h = body / n + (i < body % n);
		sweep_strip(t, list[i], (struct rect){y, r.x, h, r.w}, answered ? &ans : NULL);
		y += h;
	}
	int pw = r.w - LABEL_W;
	char a[32], b[32];
	snprintf(a, sizeof a, "%g", sw->from);
	snprintf(b, sizeof b, "%g", sw->speed[sw->n - 1]);
	term_put(y, r.x + LABEL_W, pw, R_DIM, a);
	term_put(y, r.x + r.w - (int)strlen(b), (int)strlen(b), R_DIM, b);
	char what[80];
	snprintf(what, sizeof what, "%s [%s]", sweep_name(sw), sweep_unit(sw));
	term_put(y, r.x + LABEL_W + (pw - (int)strlen(what)) / 2, (int)strlen(what), R_DIM, what);
	y++;
	if (show_legend)
		term_put(y++, r.x, r.w, R_REF, "reference speeds [km/h], i = 1, 2, ...:");
	for (int j = 0; j < show_legend && y < bottom; j++) {
		fit_speeds(lines[j], r.w);
		term_put(y++, r.x, r.w, R_NORMAL, lines[j]);
	}
	if (show_legend < legend && y < bottom) {
		char more[96];
		snprintf(more, sizeof more, "-- %d more famil%s: a taller terminal shows %s --",
		         legend - show_legend, legend - show_legend == 1 ? "y" : "ies",
		         legend - show_legend == 1 ? "it" : "them");
		term_put(y++, r.x, r.w, R_WARN, more);
	}
	if (nopeak_len && y < bottom)
		put_wrapped(y, r.x, r.w, bottom - y, R_DIM, nopeak);
}

static void sweep_enter(struct tui *t)
{
	if (t->sweep.n == 0 || t->sweep_stale)
		tui_start_sweep(t);
}

static bool sweep_key(struct tui *t, int key)
{
	if (t->sweep.key2 && t->sweep.n > 0 && sweep_heat_key(t, key))
		return true;
	if (key == 'r') {
		tui_start_sweep(t);
		return true;
	}
	return false;
}

const struct view_ops view_sweep = {
    .name = "sweep",
    .keys = ", . < > move the heat map's cursor (two keys swept)",
    .draw = sweep_draw,
    .key = sweep_key,
    .enter = sweep_enter,
    .params_beside = true,
};
