/*
 * The parameter panel: every scene key by section with its unit, edited in
 * place, stepped with Left/Right.
 */
#include "panel.h"
#include "app.h"
#include "scene_io.h"
#include "session.h"
#include "term.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- parameter panel ---- */

static bool is_auto(const struct tui *t, const struct mg_param *p)
{
	return p->kind == MG_KIND_REAL && (p->flags & MG_P_AUTO) &&
	       isnan(*(const double *)((const char *)&t->scene + p->offset));
}

/* The value "auto" stands for, from mg_derive() (docs/model.md sec. 5.3, sec. 1). */
static bool auto_value(const struct tui *t, const struct mg_param *p, double *v)
{
	struct mg_derived d;
	mg_derive(&t->scene, &d);
	if (strcmp(p->name, "controller.kp") == 0)
		*v = d.kp;
	else if (strcmp(p->name, "controller.ki") == 0)
		*v = d.ki;
	else if (strcmp(p->name, "controller.gap_gain") == 0)
		*v = d.gap_gain;
	else if (strcmp(p->name, "controller.rate_gain") == 0)
		*v = d.rate_gain;
	else if (strcmp(p->name, "run.t_end") == 0)
		*v = d.t_end;
	else
		return false;
	return true;
}

static void param_show(const struct tui *t, const struct mg_param *p, char *buf, size_t len)
{
	mg_param_get_text(&t->scene, p, buf, len);
	double v;
	if (is_auto(t, p) && auto_value(t, p, &v))
		snprintf(buf, len, "auto = %.4g %s", v, p->si_unit);
}

/* What of p's value fits in w columns: all of it (true), else what auto stands for, shortened
 * ("= 5.655 V*m/(A*s)", "auto = 5.655"), else "auto", else cut with a sign of it. */

/* What the value editor asks, on one line (the editor's row is never under the message
 * line's second): the key's name first where the line has room for it. */
static void edit_message(struct tui *t, const struct mg_param *p)
{
	int rows, cols;
	term_size(&rows, &cols);
	const char *eg = p->flags & MG_P_AUTO     ? "auto"
	                 : p->show_unit[0] != '1' ? p->show_unit
	                                          : "2";
	tui_message(t, R_DIM,
	            "%s: a value with its unit (e.g. %s): Enter sets it, Esc keeps the old one",
	            p->name, eg);
	if ((int)strlen(t->msg) > cols)
		tui_message(t, R_DIM,
		            "a value with its unit (e.g. %s): Enter sets it, Esc keeps the old one",
		            eg);
}

static bool fit_value(const struct tui *t, const struct mg_param *p, char *shown, size_t len, int w)
{
	char value[PARAM_TEXT];
	mg_param_get_text(&t->scene, p, value, sizeof value);
	param_show(t, p, shown, len);
	if ((int)strlen(shown) <= w)
		return true;
	double av;
	if (is_auto(t, p) && auto_value(t, p, &av)) {
		snprintf(shown, len, "= %.4g %s", av, p->si_unit);
		if ((int)strlen(shown) > w)
			snprintf(shown, len, "auto = %.4g", av);
	}
	if ((int)strlen(shown) > w)
		snprintf(shown, len, "%s", value); /* "auto" alone */
	if ((int)strlen(shown) > w && w > 1) {
		shown[w - 1] = '\0';
		strcat(shown, term_utf8() ? "\u2026" : ">");
	}
	return false;
}

static void keep_visible(struct tui *t, int h)
{
	if (h < 1)
		return;
	if (t->sel < t->top + 1)
		t->top = t->sel - 1; /* show the section header above a first row */
	if (t->sel >= t->top + h)
		t->top = t->sel - h + 1;
	if (t->top > t->n_rows - h)
		t->top = t->n_rows - h;
	if (t->top < 0)
		t->top = 0;
}

/* The name column: as wide as the longest name of the rows shown, so no name is cut; only a
 * panel too narrow to keep 8 columns of value beside it cuts them (and says so). */
static int name_width(const struct tui *t, struct rect r)
{
	int w = 1;
	for (int row = t->top; row < t->top + r.h && row < t->n_rows; row++)
		if (t->row_param[row] >= 0) {
			int n = (int)strlen(mg_params[t->row_param[row]].key);
			w = n > w ? n : w;
		}
	int most = r.w - 2 - 8;
	return w < most ? w : most > 1 ? most : 1;
}

void params_draw(struct tui *t, struct rect r)
{
	keep_visible(t, r.h);
	int keyw = name_width(t, r);
	for (int i = 0; i < r.h && t->top + i < t->n_rows; i++) {
		int row = t->top + i, y = r.y + i;
		if (t->row_param[row] < 0) {
			term_putf(y, r.x, r.w, R_HEADER, "[%s]", t->row_section[row]);
			continue;
		}
		const struct mg_param *p = &mg_params[t->row_param[row]];
		char value[PARAM_TEXT], base[PARAM_TEXT];
		bool selected = row == t->sel;
		enum term_role role = selected ? R_SELECT : R_NORMAL;
		term_fill(y, r.x, r.w, role, ' ');
		mg_param_get_text(&t->scene, p, value, sizeof value);
		mg_param_get_text(&t->baseline, p, base, sizeof base);
		bool changed = strcmp(value, base) != 0;
		/* '>' marks the selected row in text too (dumps, monochrome) */
		term_put(y, r.x, 1, selected ? R_SELECT : R_WARN,
		         selected  ? ">"
		         : changed ? "*"
		                   : " ");
		if ((int)strlen(p->key) > keyw && keyw > 1) { /* cut, and said */
			term_put(y, r.x + 1, keyw - 1, role, p->key);
			term_put(y, r.x + keyw, 1, role, term_utf8() ? "\u2026" : ">");
		} else {
			term_put(y, r.x + 1, keyw, role, p->key);
		}
		int vx = r.x + 2 + keyw, vw = r.w - 2 - keyw;
		if (selected && t->mode == MODE_EDIT) {
			le_draw(&t->edit, y, vx, vw);
			continue;
		}
		char shown[PARAM_TEXT];
		/* a value cut at the column fits whole where its own name is shorter: it moves left
		 */
		int own = r.w - 3 - (int)strlen(p->key);
		if (!fit_value(t, p, shown, sizeof shown, vw) && own > vw) {
			fit_value(t, p, shown, sizeof shown, own);
			int n = (int)strlen(shown) < own ? (int)strlen(shown)
			                                 : own; /* "…" is 3 bytes */
			if (n > vw) {
				vw = n;
				vx = r.x + r.w - n;
			}
		}
		term_put(y, vx, vw, selected ? R_SELECT : changed ? R_WARN : R_NORMAL, shown);
	}
}

/* The step of a nudge: one unit in the second significant digit of v. */
static double nudge_step(double v)
{
	if (v == 0.0 || !isfinite(v))
		return 1.0;
	return pow(10.0, floor(log10(fabs(v))) - 1.0);
}

/* Left/Right: the previous or next choice, or a small step of a number. */
static void nudge(struct tui *t, const struct mg_param *p, int dir)
{
	char text[300], next[320];
	mg_param_get_text(&t->scene, p, text, sizeof text);
	switch (p->kind) {
	case MG_KIND_ENUM: {
		int n = 1, cur = *(const int *)((const char *)&t->scene + p->offset);
		for (const char *c = p->choices; *c; c++)
			n += *c == '|';
		int want = ((cur + dir) % n + n) % n;
		const char *c = p->choices;
		for (int i = 0; i < want; i++)
			c = strchr(c, '|') + 1;
		snprintf(next, sizeof next, "%.*s", (int)strcspn(c, "|"), c);
		break;
	}
	case MG_KIND_BOOL:
		snprintf(next, sizeof next, "%s", strcmp(text, "yes") ? "yes" : "no");
		break;
	case MG_KIND_INT:
	case MG_KIND_SEED: {
		long long v = strtoll(text, NULL, 10) + dir;
		snprintf(next, sizeof next, "%lld", v < 0 ? 0 : v);
		break;
	}
	case MG_KIND_REAL: {
		if (is_auto(t, p)) {
			tui_message(t, R_WARN,
			            "%s is auto: Enter types a value (Left/Right then step it)",
			            p->name);
			return;
		}
		char *unit;
		double v = strtod(text, &unit);
		while (*unit == ' ')
			unit++;
		double step = nudge_step(v);
		/* stepping down from a power of ten: the finer step below it */
		if (dir < 0 && fabs(v) > 0 && nudge_step(v - step * 1e-9) < step && v > 0)
			step = nudge_step(v - step * 1e-9);
		double w = round((v + dir * step) / step) * step;
		snprintf(next, sizeof next, "%.10g %s", w, unit);
		break;
	}
	case MG_KIND_LIST: tui_message(t, R_WARN, "%s is a list: Enter edits it", p->name); return;
	case MG_KIND_PATH:
		tui_message(t, R_WARN, "%s is a file name: Enter edits it", p->name);
		return;
	}
	tui_set_param(t, p, next);
}

static void move_sel(struct tui *t, int dir, int count)
{
	for (int k = 0; k < count; k++) {
		int s = t->sel;
		do
			s += dir;
		while (s >= 0 && s < t->n_rows && t->row_param[s] < 0);
		if (s < 0 || s >= t->n_rows)
			break;
		t->sel = s;
	}
	t->refused_param = NULL;
}

bool params_key(struct tui *t, int key)
{
	const struct mg_param *p =
	    t->row_param[t->sel] >= 0 ? &mg_params[t->row_param[t->sel]] : NULL;
	switch (key) {
	case TK_UP:
	case 'k': move_sel(t, -1, 1); return true;
	case TK_DOWN:
	case 'j': move_sel(t, 1, 1); return true;
	case TK_PGUP: move_sel(t, -1, 10); return true;
	case TK_PGDN: move_sel(t, 1, 10); return true;
	case TK_HOME: move_sel(t, -1, MAX_ROWS); return true;
	case TK_END: move_sel(t, 1, MAX_ROWS); return true;
	case TK_LEFT:
	case 'h':
		if (p)
			nudge(t, p, -1);
		return true;
	case TK_RIGHT:
	case 'l':
		if (p)
			nudge(t, p, 1);
		return true;
	case TK_ENTER:
	case 'e':
		if (!p)
			return true;
		if (t->refused_param == p) {
			le_start(&t->edit, t->refused_text, false);
		} else {
			char text[PARAM_TEXT];
			mg_param_get_text(&t->scene, p, text, sizeof text);
			le_start(&t->edit, text, true);
		}
		t->edit_param = p;
		t->mode = MODE_EDIT;
		edit_message(t, p);
		return true;
	case 'd': {
		if (!p)
			return true;
		struct mg_scene def = mg_scene_default();
		char text[PARAM_TEXT];
		mg_param_get_text(&def, p, text, sizeof text);
		tui_set_param(t, p, text);
		return true;
	}
	}
	return false;
}
