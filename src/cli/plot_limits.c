/* A sweep's limits and failing bands on the panels of maglev plot (plot_limits.h, M-9.9). */
#include "plot_limits.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* One '# criteria:' line as read. */
struct crit_line {
	char key[64], unit[32], sense[16], column[96], use[96];
	double limit; /* SI */
	bool per_point;
};

static bool read_criteria(const char *line, struct crit_line *c)
{
	memset(c, 0, sizeof *c);
	if (sscanf(line, "# criteria: %63s limit=%lf [%31[^]]] %15s column=%95s use=%95s", c->key,
	           &c->limit, c->unit, c->sense, c->column, c->use) != 6)
		return false;
	c->per_point = strstr(line, " per-point ") != NULL;
	return isfinite(c->limit);
}

/* "# fails: CRIT over KEY from LO to HI UNIT...": a one-key sweep's band (no "at ...: ") */
static bool read_band(const char *line, char *crit, char *key, double *lo, double *hi)
{
	return sscanf(line, "# fails: %63s over %95s from %lf to %lf", crit, key, lo, hi) == 4 &&
	       strcmp(crit, "at") != 0;
}

/* Whether a column's name is criterion c's value column, or its statistic over the rails
 * of a sweep --seeds (NAME_mean, NAME_max, NAME_char: in NAME's unit, M-9.8). */
static bool value_column(const struct crit_line *c, const char *name)
{
	static const char *const stat[] = {"", "_mean", "_max", "_char"};
	size_t n = strlen(c->column);
	if (strncmp(name, c->column, n) != 0)
		return false;
	for (size_t k = 0; k < sizeof stat / sizeof stat[0]; k++)
		if (strcmp(name + n, stat[k]) == 0)
			return true;
	return false;
}

/* The y columns criterion c judges: their index in yc[], one at a time from *from. */
static int judged(const struct crit_line *c, int n_y, const struct column_info *yi, int from,
                  bool *use)
{
	for (int k = from; k < n_y; k++) {
		*use = strcmp(yi[k].name, c->use) == 0;
		if (*use || value_column(c, yi[k].name))
			return k;
	}
	return -1;
}

bool plot_limits_judged(const struct table *t, const char *name)
{
	struct crit_line c;
	for (int i = 0; i < t->n_answer; i++)
		if (read_criteria(t->answer[i], &c) &&
		    (value_column(&c, name) || strcmp(c.use, name) == 0))
			return true;
	return false;
}

int plot_limits_columns(const struct table *t, char names[][96], int max)
{
	struct crit_line c;
	int n = 0;
	for (int i = 0; i < t->n_answer && n < max; i++)
		if (read_criteria(t->answer[i], &c) && strcmp(c.column, "none") != 0)
			snprintf(names[n++], sizeof names[0], "%s", c.column);
	return n;
}

/* A limit line on the panel of column col, its label naming the column; one line a value a
 * panel: another column's limit there at the same value (the use columns' 100 %) joins
 * its label. */
static void add_line(struct plot_limits *o, const struct crit_line *c,
                     const struct column_info *col, int panel, bool use)
{
	double y = use ? 100.0 : c->limit * col->scale;
	for (int h = 0; h < o->n_hl; h++) {
		if (o->hl[h].panel != panel || o->hl[h].y != y)
			continue;
		size_t n = strlen(o->hl_text[h]);
		size_t room = sizeof o->hl_text[h] - n, len = strlen(col->name);
		if (!strstr(o->hl_text[h], col->name) && len + 3 < room)
			snprintf(o->hl_text[h] + n, room, ", %.*s", (int)len, col->name);
		return;
	}
	if (o->n_hl == MAX_LIMITS)
		return;
	int h = o->n_hl++;
	snprintf(o->hl_text[h], sizeof o->hl_text[h], "limit %.4g%s%.16s: %.40s", y,
	         col->unit[0] ? " " : "", col->unit, col->name);
	o->hl[h] = (struct mg_fig_limit){panel, y, o->hl_text[h]};
}

void plot_limits_find(const struct table *t, const char *x_name, double x_scale, int n_y,
                      const int *yc, const struct column_info *yi, const int *panel,
                      struct plot_limits *out)
{
	(void)yc;
	memset(out, 0, sizeof *out);
	struct crit_line c[MAX_LIMITS];
	int n_c = 0;
	for (int i = 0; i < t->n_answer && n_c < MAX_LIMITS; i++)
		n_c += read_criteria(t->answer[i], &c[n_c]);
	for (int k = 0; k < n_c; k++) {
		bool use;
		if (c[k].per_point) /* each point's own limit: no one line, its bands shaded */
			continue;
		for (int y = judged(&c[k], n_y, yi, 0, &use); y >= 0;
		     y = judged(&c[k], n_y, yi, y + 1, &use))
			add_line(out, &c[k], &yi[y], panel[y], use);
	}
	for (int i = 0; i < t->n_answer; i++) {
		char crit[64], key[96];
		double lo, hi;
		if (!read_band(t->answer[i], crit, key, &lo, &hi) || strcmp(key, x_name) != 0)
			continue;
		for (int k = 0; k < n_c; k++) {
			if (strcmp(c[k].key, crit) != 0)
				continue;
			bool use;
			for (int y = judged(&c[k], n_y, yi, 0, &use);
			     y >= 0 && out->n_xb < MAX_FAIL_BANDS;
			     y = judged(&c[k], n_y, yi, y + 1, &use))
				out->xb[out->n_xb++] =
				    (struct mg_fig_xband){panel[y], lo * x_scale, hi * x_scale};
		}
	}
	int n = 0;
	for (int h = 0; h < out->n_hl && n < (int)sizeof out->said - 120; h++)
		n += snprintf(out->said + n, sizeof out->said - (size_t)n, "%s%s (panel %d)",
		              h ? "; " : "limits: ", out->hl_text[h], out->hl[h].panel + 1);
	if (out->n_hl && n < (int)sizeof out->said)
		snprintf(out->said + n, sizeof out->said - (size_t)n, "; failing bands shaded: %d",
		         out->n_xb);
}
