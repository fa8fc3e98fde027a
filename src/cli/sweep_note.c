/*
 * The note a sweep ends with when a swept key changes none of the accelerations, comfort
 * and deck results (docs/model.md sec. 9.2): which key, by how much at most, and why when
 * the reason is the auto gains retuning with it (M-5.3).
 */
#include "results.h"
#include "sweep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* the header's watched columns: their field and name */
static bool take_columns(struct mg_sweep_note *n, const char *header)
{
	int field = 0;
	for (const char *p = header; *p; field++) {
		size_t len = strcspn(p, ",");
		size_t name = strcspn(p, " ,");
		char buf[96];
		if (name < sizeof buf) {
			memcpy(buf, p, name);
			buf[name] = '\0';
			/* a sweep --seeds watches each result's mean over the rails (M-9.8) */
			char base[96];
			size_t stem =
			    name > 5 && strcmp(buf + name - 5, "_mean") == 0 ? name - 5 : name;
			snprintf(base, sizeof base, "%.*s", (int)stem, buf);
			if (mg_result_is_response(base) && n->n_cols < MG_NOTE_MAX_COLS) {
				n->field[n->n_cols] = field;
				memcpy(n->name[n->n_cols++], buf, name + 1);
			}
		}
		p += len;
		if (*p == ',')
			p++;
	}
	return n->n_cols > 0;
}

bool mg_sweep_note_init(struct mg_sweep_note *n, const char *header, int n_runs)
{
	memset(n, 0, sizeof *n);
	n->n_runs = n_runs;
	if (!header || !take_columns(n, header))
		return false;
	n->v = malloc(sizeof *n->v * (size_t)n_runs * (size_t)n->n_cols);
	if (!n->v)
		return false;
	for (size_t k = 0; k < (size_t)n_runs * (size_t)n->n_cols; k++)
		n->v[k] = NAN;
	return true;
}

/* The row's values of the watched columns, from line (NUL-terminated). */
static void note_line(struct mg_sweep_note *n, const char *line)
{
	char *end;
	long run = strtol(line, &end, 10);
	if (end == line || run < 0 || run >= n->n_runs)
		return;
	const char *p = line;
	int field = 0;
	for (int c = 0; c < n->n_cols && *p; c++) {
		for (; field < n->field[c] && *p; field++) {
			p += strcspn(p, ",");
			if (*p == ',')
				p++;
		}
		if (field == n->field[c] && *p && *p != ',') {
			double x = strtod(p, &end);
			n->v[(size_t)run * (size_t)n->n_cols + (size_t)c] = end != p ? x : NAN;
		}
	}
}

void mg_sweep_note_row(struct mg_sweep_note *n, const char *text, size_t len)
{
	if (!n->v)
		return;
	char *line = malloc(len + 1); /* a kept row is a slice of the file read, no NUL after it */
	if (!line)
		return;
	memcpy(line, text, len);
	line[len] = '\0';
	note_line(n, line);
	free(line);
}

void mg_sweep_note_free(struct mg_sweep_note *n)
{
	free(n->v);
	n->v = NULL;
}

/* the base scene with axis k at its first and at its last value */
static bool ends_of(const struct mg_scene *base, const struct mg_axis *ax, struct mg_scene *a,
                    struct mg_scene *b)
{
	char why[256];
	*a = *base;
	*b = *base;
	return mg_axis_set(a, ax, mg_axis_value(ax, 0), why, sizeof why) &&
	       mg_axis_set(b, ax, mg_axis_value(ax, ax->n - 1), why, sizeof why);
}

int mg_sweep_note_find(const struct mg_sweep_note *n, const struct mg_axis *ax, int n_axes,
                       const struct mg_scene *base, const struct mg_scene *held,
                       struct mg_note_line *out)
{
	int found = 0;
	if (!n->v)
		return 0;
	int n0 = ax[0].n, n1 = n_axes > 1 ? ax[1].n : 1;
	for (int k = 0; k < n_axes; k++) {
		if (ax[k].n < 2)
			continue;
		int col;
		double most = mg_flat_change(n->v, n0, n1, n->n_cols, k, &col);
		if (most < 0.0 || most > MG_NOTE_SHARE)
			continue;
		struct mg_note_line *o = &out[found++];
		struct mg_scene a, b;
		o->key = ax[k].p->name;
		o->change = most;
		snprintf(o->column, sizeof o->column, "%s", n->name[col]);
		o->retunes = ends_of(base, &ax[k], &a, &b) && mg_gains_retune(&a, &b);
		o->held =
		    held && !o->retunes && ends_of(held, &ax[k], &a, &b) && mg_gains_retune(&a, &b);
	}
	return found;
}
