/*
 * The help view (? or F1): every key of the key table (actions.h) in
 * columns, then notes on typing values, the menus and the stability line.
 */
#include "actions.h"
#include "app.h"
#include "term.h"
#include "views.h"

#include <stdio.h>
#include <string.h>

/* The view's own state (tui_view_state). */
struct help_state {
	int scroll; /* lines scrolled away */
};

static struct help_state *state(struct tui *t)
{
	return tui_view_state(t, VIEW_HELP);
}

/* The keys of single views (their ops' keys), one key a line under the view's number and
 * name, from line y on (y < 0: only counted); how many lines. */
static int view_key_lines(struct tui *t, struct rect r, int y)
{
	(void)t;
	int lines = 0;
	if (y >= r.y && y < r.y + r.h)
		term_put(y, r.x, r.w, R_HEADER, "keys of one view");
	lines++;
	for (int v = 0; v < VIEW_COUNT; v++) {
		const char *k = views[v]->keys;
		for (bool first = true; k && *k; first = false) {
			int n = (int)strcspn(k, ";");
			int at = y < 0 ? -1 : y + lines;
			if (at >= r.y && at < r.y + r.h) {
				char head[32] = "";
				if (first && v == VIEW_HELP)
					snprintf(head, sizeof head, "? %s", views[v]->name);
				else if (first)
					snprintf(head, sizeof head, "%d %s", v + 1, views[v]->name);
				char line[160];
				snprintf(line, sizeof line, "%.*s", n, k);
				term_put(at, r.x, 15, R_WARN, head);
				term_put(at, r.x + 15, r.w - 15, R_NORMAL, line);
			}
			lines++;
			k += n;
			k += strspn(k, "; ");
		}
	}
	return lines;
}

/* What is above or below the lines shown: the last line says how many more and which key
 * shows them, the first how many are scrolled away. */
static void say_more(struct rect r, int scroll, int total)
{
	char line[96], wide[512];
	int below = total - scroll - r.h;
	if (below > 0) {
		snprintf(line, sizeof line, "-- %d more line%s: j, Down, PgDn --", below + 1,
		         below + 1 == 1 ? "" : "s");
		snprintf(wide, sizeof wide, "%-*s", r.w < 500 ? r.w : 500, line);
		term_put(r.y + r.h - 1, r.x, r.w, R_WARN, wide);
	}
	if (scroll > 0 && r.h > 1) {
		snprintf(line, sizeof line, "-- %d line%s above: k, Up, PgUp --", scroll,
		         scroll == 1 ? "" : "s");
		snprintf(wide, sizeof wide, "%-*s", r.w < 500 ? r.w : 500, line);
		term_put(r.y, r.x, r.w, R_WARN, wide);
	}
}

static void help_draw(struct tui *t, struct rect r)
{
	static const char *const notes[] = {
	    "While typing a value: the first key replaces it; Left Right Home End",
	    "C-a C-e move, BS Del delete, C-u clears, Enter sets it, Esc keeps the",
	    "old one. A refused value shows why; Enter again offers it to fix.",
	    "In menus: Up Down move, Space Enter toggle, Esc closes. Tune: a applies",
	    "the gains from the poles, m from simulation, Esc keeps yours.",
	    "Stability line: poles of the vehicle linearised at rest on a rigid",
	    "guideway (docs/model.md sec. 8). Quitting stops a render in progress.",
	    "Sweep view: each reference speed is a dotted line coded by its family as in",
	    "maglev plot (S span f1, M magnets f1, D magnets f3, FH frame heave, ...);",
	    "'*' marks lines too close for their codes (the legend below lists them);",
	    "a legend line ending '+3' has 3 more orders than its width shows.",
	};
	int n = 0;
	const struct binding *list[64];
	for (size_t i = 0; i < tui_n_bindings; i++)
		if (tui_bindings[i].keys)
			list[n++] = &tui_bindings[i];
	int cols = r.w >= 120 ? 3 : r.w >= 80 ? 2 : 1, colw = r.w / cols;
	int per = (n + cols - 1) / cols;
	int total =
	    1 + per + 1 + view_key_lines(t, r, -1) + 1 + (int)(sizeof notes / sizeof notes[0]);
	struct help_state *hs = state(t);
	if (hs->scroll > total - r.h)
		hs->scroll = total - r.h;
	if (hs->scroll < 0)
		hs->scroll = 0;
	int y = r.y - hs->scroll;
	if (y >= r.y)
		term_put(y, r.x, r.w, R_HEADER, "keys (q quits, ? goes back)");
	y++;
	for (int i = 0; i < per; i++, y++) {
		if (y < r.y || y >= r.y + r.h)
			continue;
		for (int c = 0; c < cols; c++) {
			int k = c * per + i;
			if (k >= n)
				continue;
			int x = r.x + c * colw;
			term_put(y, x, 15, R_WARN, list[k]->keys);
			term_put(y, x + 15, colw - 16, R_NORMAL, list[k]->what);
		}
	}
	y++;
	y += view_key_lines(t, r, y) + 1;
	for (size_t i = 0; i < sizeof notes / sizeof notes[0]; i++, y++)
		if (y >= r.y && y < r.y + r.h)
			term_put(y, r.x, r.w, R_DIM, notes[i]);
	say_more(r, hs->scroll, total);
}

static bool help_key(struct tui *t, int key)
{
	if (key == TK_ESC) {
		t->view = VIEW_RUN;
		return true;
	}
	int rows, cols; /* a page: the body less a line */
	term_size(&rows, &cols);
	return tui_scroll_key(&state(t)->scroll, key, rows - 4 - 2 > 1 ? rows - 4 - 2 : 1);
}

const struct view_ops view_help = {
    .name = "help",
    .keys = "j k Up Down scroll; PgDn PgUp a page; Esc back",
    .state_size = sizeof(struct help_state),
    .draw = help_draw,
    .key = help_key,
};
