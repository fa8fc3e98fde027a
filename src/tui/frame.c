/*
 * The explorer's frame around the views: the title, the stability line, the message and
 * status lines, the too-small notice, and drawing a whole screen.
 */
#include "frame.h"
#include "app.h"
#include "lineedit.h"
#include "overlays.h"
#include "panel.h"
#include "term.h"
#include "view_run.h"
#include "views.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ---- the frame: title, stability line, message and status lines ---- */

static void draw_title(struct tui *t, int cols)
{
	term_fill(0, 0, cols, R_TITLE, ' ');
	int x = term_putf(0, 0, cols, R_TITLE, " maglev %s%s ", *t->path ? t->path : "(defaults)",
	                  t->modified ? " [modified]" : "");
	static const char *const label[VIEW_COUNT] = {
	    [VIEW_RUN] = "1 run",   [VIEW_PEAKS] = "2 peaks", [VIEW_SWEEP] = "3 sweep",
	    [VIEW_ELEV] = "4 elev", [VIEW_LOOP] = "5 loop",   [VIEW_MODES] = "6 modes",
	    [VIEW_HELP] = "? help"};
	/* where the scene's name leaves no room for every tab, the others keep their key (help
	 * and the active view their name) */
	int need = 0, short_need = 0;
	for (int v = 0; v < VIEW_COUNT; v++) {
		need += (int)strlen(label[v]) + 1;
		short_need += (v == (int)t->view || v == VIEW_HELP ? (int)strlen(label[v]) : 1) + 1;
	}
	bool brief = x + need > cols;
	if (brief)
		need = short_need;
	int tx = cols - need >= x ? cols - need : x + 1;
	for (int v = 0; v < VIEW_COUNT; v++) {
		char tab[16] = " ";
		bool whole = !brief || v == (int)t->view || v == VIEW_HELP;
		strncat(tab, label[v], whole ? sizeof tab - 2 : 1);
		tx += term_put(0, tx, cols - tx, v == (int)t->view ? R_TAB : R_TITLE, tab);
	}
}

static void draw_status(struct tui *t, int y, int cols)
{
	char run[240] = "", extra[300] = "";
	struct tui_run *r = t->run;
	if (r) {
		int st = atomic_load(&r->state);
		struct run_live live;
		run_read_live(r, &live);
		const struct mg_event *e = &r->sum.event;
		switch (st) {
		case RUN_RUNNING:
		case RUN_PAUSED:
			/* a rich rail: seconds before the first step */
			if (atomic_load(&r->preparing)) {
				double made = rail_store_progress(&t->runner.rails);
				if (made < 0)
					snprintf(run, sizeof run, "run %d: setting up", r->id);
				else
					snprintf(run, sizeof run,
					         "run %d: making the rail table, %.0f%%", r->id,
					         100.0 * made);
				break;
			}
			{
				char where[16];
				snprintf(run, sizeof run,
				         "run %d %s %.0f%%: t %.3f s, front x %.1f m, %s", r->id,
				         st == RUN_PAUSED ? "PAUSED" : "running",
				         100.0 * live.steps /
				             (r->derived.n_steps > 0 ? r->derived.n_steps : 1),
				         live.t, live.x,
				         mg_span_name(&r->scene, mg_span_at(&r->scene, live.x),
				                      where, sizeof where));
			}
			break;
		case RUN_CANCELLED:
			snprintf(run, sizeof run, "run %d cancelled at t = %.3f s", r->id, live.t);
			break;
		case RUN_FAILED:
			snprintf(run, sizeof run, "run %d failed: %s", r->id,
			         mg_status_str(r->status));
			break;
		default:
			if (e->status == MG_OK) {
				char w[32];
				fmt_wall(w, sizeof w, r->wall);
				snprintf(run, sizeof run, "run %d completed: %d steps in %s", r->id,
				         r->sum.steps, w);
			} else if (e->status == MG_ERR_CONTACT)
				snprintf(
				    run, sizeof run,
				    "run %d CONTACT: magnet %d at t = %.4f s, x = %.2f m, span %d",
				    r->id, e->magnet, e->t, e->x, e->span);
			else if (e->status == MG_ERR_LOST)
				snprintf(
				    run, sizeof run,
				    "run %d LEVITATION LOST: magnet %d at t = %.4f s, x = %.2f m",
				    r->id, e->magnet, e->t, e->x);
			else
				snprintf(run, sizeof run, "run %d DIVERGED at t = %.4f s", r->id,
				         e->t);
		}
	}
	size_t n = 0;
	if (atomic_load(&t->runner.pace) != PACE_FULL)
		n += (size_t)snprintf(extra + n, sizeof extra - n, " | %s",
		                      atomic_load(&t->runner.pace) == PACE_REAL ? "real time"
		                                                                : "1/10 speed");
	if (t->pinned)
		n += (size_t)snprintf(extra + n, sizeof extra - n, " | pin: run %d", t->pinned->id);
	if (t->tuning)
		n += (size_t)snprintf(extra + n, sizeof extra - n, " | tuning");
	if (t->view != VIEW_SWEEP && sweep_busy(&t->sweep))
		n += (size_t)snprintf(extra + n, sizeof extra - n, " | sweep %d/%d",
		                      sweep_done_count(&t->sweep), t->sweep.n);
	struct render_job *rj = &t->render;
	if (render_job_busy(rj))
		n +=
		    (size_t)snprintf(extra + n, sizeof extra - n, " | render %d/~%d frames, %.0f s",
		                     rj->frames, rj->frames_due, mg_now_s() - rj->started);
	else if (rj->ended && rj->saw_unknown)
		n += (size_t)snprintf(extra + n, sizeof extra - n,
		                      " | render: this maglev was built without the renderer");
	else if (rj->ended && rj->exit_code == 0)
		n += (size_t)snprintf(extra + n, sizeof extra - n,
		                      " | render done in %.0f s: %.100s", rj->wall, rj->out_dir);
	else if (rj->ended)
		n += (size_t)snprintf(extra + n, sizeof extra - n, " | render failed (exit %d): %s",
		                      rj->exit_code, rj->line);
	(void)n;
	enum term_role role = R_DIM;
	if (r && atomic_load(&r->state) == RUN_DONE && r->sum.event.status != MG_OK)
		role = R_ERROR;
	else if (r &&
	         (atomic_load(&r->state) == RUN_RUNNING || atomic_load(&r->state) == RUN_PAUSED))
		role = R_WARN;
	term_fill(y, 0, cols, R_NORMAL, ' ');
	const char *hint = "  ? help";
	int hw = (int)strlen(hint);
	int x = term_put(y, 0, cols - hw, role, run);
	term_put(y, x, cols - hw - x, R_NORMAL, extra);
	term_put(y, cols - hw, hw, R_DIM, hint);
}

/* A parameter's help as the explorer shows it: the unit it displays and reads a bare
 * number in (km/h for run.speed), not only the SI one. */
static void param_help(const struct mg_param *p, char *out, size_t n)
{
	if (!strcmp(p->si_unit, "1"))
		snprintf(out, n, "%s: %s", p->name, p->help);
	else if (strcmp(p->show_unit, p->si_unit))
		snprintf(out, n, "%s: %s (shown and typed in %s; SI unit %s)", p->name, p->help,
		         p->show_unit, p->si_unit);
	else
		snprintf(out, n, "%s: %s (SI unit %s)", p->name, p->help, p->si_unit);
}

/* What the message line says outside a prompt: the message, else the selected parameter's
 * help; "" for nothing.  *role its role. */
static const char *message_text(const struct tui *t, char *buf, size_t n, enum term_role *role)
{
	buf[0] = '\0';
	if (t->mode == MODE_CONFIRM || t->mode == MODE_PROMPT)
		return buf;
	if (t->msg[0]) {
		*role = t->msg_role;
		return t->msg;
	}
	if (t->view == VIEW_RUN || t->view == VIEW_SWEEP) {
		int i = t->row_param[t->sel];
		if (i >= 0) {
			param_help(&mg_params[i], buf, n);
			*role = R_DIM;
		}
	}
	return buf;
}

/* The rows the message takes: 2 where it is wider than the screen (the body one shorter, so
 * that nothing of it, the selected parameter's row, is under the message). */
static int message_rows(const struct tui *t, int cols)
{
	char buf[600];
	enum term_role role = R_NORMAL;
	return (int)le_chars(message_text(t, buf, sizeof buf, &role)) > cols ? 2 : 1;
}

static void draw_message(struct tui *t, int y, int cols)
{
	term_fill(y, 0, cols, R_NORMAL, ' ');
	if (t->mode == MODE_CONFIRM) {
		int x = term_put(y, 0, cols, R_WARN, t->prompt);
		term_cursor(y, x < cols ? x : cols - 1);
		return;
	}
	if (t->mode == MODE_PROMPT) {
		int x = term_put(y, 0, cols, R_HEADER, t->prompt);
		le_draw(&t->edit, y, x, cols - x);
		return;
	}
	char buf[600];
	enum term_role role = R_NORMAL;
	const char *text = message_text(t, buf, sizeof buf, &role);
	if ((int)le_chars(text) <= cols) {
		term_put(y, 0, cols, role, text);
		return;
	}
	term_fill(y - 1, 0, cols, R_NORMAL, ' '); /* over the line above, the body kept off it */
	tui_put_wrapped((struct rect){y - 1, 0, 2, cols}, role, text);
}

/* The bytes of text's first n characters (UTF-8), or all of it. */
static int chars_bytes(const char *text, int n)
{
	int b = 0;
	for (int c = 0; text[b] && c < n; c++)
		do
			b++;
		while ((text[b] & 0xC0) == 0x80);
	return b;
}

static int wrap(struct rect r, enum term_role role, const char *text, bool draw);

int tui_put_wrapped(struct rect r, enum term_role role, const char *text)
{
	return wrap(r, role, text, true);
}

int tui_wrapped_lines(const char *text, int w, int max)
{
	return wrap((struct rect){0, 0, max, w}, R_NORMAL, text, false);
}

int tui_put_linef(int y, int x, int w, enum term_role role, const char *fmt, ...)
{
	char buf[1024];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	return wrap((struct rect){y, x, 1, w}, role, buf, true) ? (int)le_chars(buf) : 0;
}

/* Words of text over r's lines; draw false: only counts them. */
static int wrap(struct rect r, enum term_role role, const char *text, bool draw)
{
	const char *mark = term_utf8() ? "\u2026" : "...";
	int mark_w = term_utf8() ? 1 : 3, lines = 0;
	const char *p = text;
	while (*p && lines < r.h && r.w > mark_w) {
		p += strspn(p, " ");
		if (!*p)
			break;
		int fit = chars_bytes(p, r.w), cut = fit;
		if (p[fit] && p[fit] != ' ') { /* break at the last blank that fits */
			while (cut > 0 && p[cut] != ' ')
				cut--;
			if (cut == 0)
				cut = fit;
		}
		char line[1024];
		bool last = lines == r.h - 1 && p[cut + strspn(p + cut, " ")];
		if (last) /* more than fits: the marker says so */
			cut = chars_bytes(p, r.w - mark_w);
		snprintf(line, sizeof line, "%.*s%s", cut, p, last ? mark : "");
		if (draw)
			term_put(r.y + lines, r.x, r.w, role, line);
		lines++;
		p += cut;
		if (last)
			break;
	}
	return lines;
}

bool tui_too_small(void)
{
	int rows, cols;
	term_size(&rows, &cols);
	return rows < MIN_ROWS || cols < MIN_COLS;
}

/* The screen is smaller than the layout: only what it needs, centred, words wrapped to fit. */
static void draw_too_small(const struct tui *t, int rows, int cols)
{
	char need[64], have[64];
	snprintf(need, sizeof need, "maglev needs at least %dx%d", MIN_COLS, MIN_ROWS);
	snprintf(have, sizeof have, "(this is %dx%d)", cols, rows);
	const char *text[3] = {need, have, t->quit_armed ? "q again quits" : "q quits"};
	const enum term_role role[3] = {R_WARN, R_NORMAL, R_DIM};
	char line[16][64];
	enum term_role line_role[16];
	int n = 0;
	for (int k = 0; k < 3; k++) {
		const char *w = text[k];
		while (n < 16) {
			while (*w == ' ')
				w++;
			if (!*w)
				break;
			/* as many whole words as fit in cols; a word longer than that is cut */
			int len = 0;
			for (const char *p = w;;) {
				const char *e = p;
				while (*e && *e != ' ')
					e++;
				if ((int)(e - w) > cols) {
					if (len == 0)
						len = cols;
					break;
				}
				len = (int)(e - w);
				if (!*e)
					break;
				p = e + 1;
			}
			snprintf(line[n], sizeof line[n], "%.*s", len, w);
			line_role[n++] = role[k];
			w += len;
		}
	}
	int y0 = rows > n ? (rows - n) / 2 : 0;
	for (int i = 0; i < n && y0 + i < rows; i++) {
		int len = (int)strlen(line[i]);
		term_put(y0 + i, (cols - len) / 2, len, line_role[i], line[i]);
	}
}

void tui_draw(struct tui *t)
{
	int rows, cols;
	term_size(&rows, &cols);
	term_cursor(-1, 0);
	term_clear();
	if (tui_too_small()) {
		draw_too_small(t, rows, cols);
		term_flush();
		return;
	}
	draw_title(t, cols);
	term_fill(1, 0, cols, R_NORMAL, ' ');
	term_put(1, 0, cols, t->unstable ? R_ERROR : R_GOOD, t->stability);
	struct rect body = {2, 0, rows - 3 - message_rows(t, cols), cols};
	const struct view_ops *v = views[t->view];
	if (v->params_beside && !t->zoom) {
		int pw = cols >= 120 ? 44 : cols >= 100 ? 40 : 34;
		struct rect left = {body.y, 0, body.h, pw};
		struct rect right = {body.y, pw + 1, body.h, cols - pw - 1};
		for (int i = 0; i < body.h; i++)
			term_cell(body.y + i, pw, R_REF, term_utf8() ? 0x2502 : '|');
		v->draw(t, right);
		params_draw(t, left); /* last: its editor places the cursor */
	} else {
		v->draw(t, body);
	}
	if (t->mode == MODE_MENU)
		tui_menu_draw(t, body);
	if (t->mode == MODE_DIALOG)
		tui_dialog_draw(t, body);
	draw_status(t, rows - 1, cols);
	draw_message(t, rows - 2, cols);
	if (t->mode != MODE_EDIT && t->mode != MODE_PROMPT && t->mode != MODE_CONFIRM)
		term_cursor(-1, 0);
	term_flush();
	/* speed: the first plot of the run an edit started */
	if (t->edit_at > 0 && t->run && t->run->id == t->edit_run && tui_samples(t->run) >= 2) {
		double lat = mg_now_s() - t->edit_at;
		t->lat_edit_max = fmax(t->lat_edit_max, lat);
		t->lat_edit_sum += lat;
		t->lat_edit_n++;
		t->edit_at = 0;
	}
}
