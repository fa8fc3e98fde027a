/* Reading maglev plot's CSV and naming its columns (plot_table.h). */
#include "plot_table.h"

#include "channels.h"
#include "cli.h"
#include "csv_in.h"
#include "params.h"
#include "results.h"
#include "sweep_file.h"
#include "units.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void table_free(struct table *t)
{
	for (int i = 0; i < t->n_cols; i++)
		free(t->names[i]);
	free(t->cells);
	free(t->completed);
}

/* Splits line at commas in place; returns the number of fields. */
static int split(char *line, char **field, int max)
{
	int n = 0;
	char *p = line;
	for (;;) {
		if (n < max)
			field[n] = p;
		n++;
		char *c = strchr(p, ',');
		if (!c)
			break;
		*c = '\0';
		p = c + 1;
	}
	return n;
}

static void reference_line(struct table *t, char *line)
{
	/* "# reference,KIND,i,freq [Hz],speed [m/s],speed [km/h][,layout leaves]" */
	char *f[8];
	int nf = t->n_refs < MAX_REFS ? split(line, f, 8) : 0;
	if (nf != 6 && nf != 7)
		return;
	char kind[64];
	const char *k = strstr(f[1], "= ");
	k = k ? k + 2 : f[1];
	size_t n = strcspn(k, "(");
	while (n > 0 && k[n - 1] == ' ')
		n--;
	snprintf(kind, sizeof kind, "%.*s", (int)n, k);
	bool third = strncmp(f[1], "magnet passing = span f3", 24) == 0;
	if (strncmp(f[1], "magnet passing", 14) == 0) /* not the span-passing family */
		snprintf(kind, sizeof kind, "%s", third ? "magnets f3 (deck)" : "magnets f1");
	int r = t->n_refs++;
	/* a code that is the family's in every figure: M magnets, D magnets at the deck's f3,
	 * S span, FH frame heave... */
	if (third) {
		snprintf(t->ref_code[r], sizeof t->ref_code[r], "D");
	} else if (strcmp(kind, "magnets f1") == 0 || strcmp(kind, "span f1") == 0) {
		snprintf(t->ref_code[r], sizeof t->ref_code[r], "%c", kind[0] == 'm' ? 'M' : 'S');
	} else {
		int c = 0;
		for (const char *w = kind; *w && c < 3; w++)
			if (w == kind || w[-1] == ' ')
				t->ref_code[r][c++] = (char)(*w >= 'a' && *w <= 'z' ? *w - 32 : *w);
		t->ref_code[r][c] = '\0';
	}
	snprintf(t->ref_kind[r], sizeof t->ref_kind[r], "%s", kind);
	t->ref_order[r] = atoi(f[2]);
	t->ref_hz[r] = strtod(f[3], NULL);
	t->ref_ms[r] = strtod(f[4], NULL);
}

/* "# maglev VERSION run scene=PATH set=K=V set=K=V" (a sweep's: "... scene=PATH" last): the
 * scene's name and the overrides, for the figure's title. */
static void origin_line(struct table *t, const char *line)
{
	for (const char *p = line; *p;) {
		p += strspn(p, " ");
		size_t n = strcspn(p, " ");
		if (n > 6 && strncmp(p, "scene=", 6) == 0) {
			const char *name = p + 6, *end = p + n;
			for (const char *c = name; c < end; c++)
				if (*c == '/')
					name = c + 1;
			if (end - name > 6 && strncmp(end - 6, ".scene", 6) == 0)
				end -= 6;
			snprintf(t->scene, sizeof t->scene, "%.*s", (int)(end - name), name);
		} else if (n > 4 && strncmp(p, "set=", 4) == 0) {
			size_t k = strlen(t->sets);
			snprintf(t->sets + k, sizeof t->sets - k, "%s%.*s", k ? ", " : "",
			         (int)(n - 4), p + 4);
		}
		p += n;
	}
}

/* "# outcome: CONTACT: magnet 1 touched the rail at t = 0.3854 s, ...": kept unless the
 * run completed */
static void outcome_line(struct table *t, const char *text)
{
	if (strncmp(text, "completed", 9) == 0)
		return;
	snprintf(t->outcome, sizeof t->outcome, "%s", text);
	const char *at = strstr(text, "at t = ");
	t->outcome_t = at ? strtod(at + 7, NULL) : NAN;
}

bool table_read(const char *path, struct table *t)
{
	memset(t, 0, sizeof *t);
	t->outcome_t = NAN;
	struct mg_csv_in in;
	if (!mg_csv_open(&in, "plot", path)) /* a folder, a missing file: said */
		return false;
	long len;
	int cap_rows = 0;
	bool ok = true;
	char *field[MAX_COLS];
	while ((len = mg_csv_next(&in)) >= 0) {
		char *line = in.line;
		long lineno = in.lineno;
		if (line[0] == '#') { /* a sweep's are after its rows */
			if (strncmp(line, "# reference,", 12) == 0)
				reference_line(t, line + 2);
			else if (strncmp(line, "# outcome: ", 11) == 0)
				outcome_line(t, line + 11);
			else if (strncmp(line, "# maglev ", 9) == 0)
				origin_line(t, line + 9);
			else if ((!strncmp(line, "# criteria: ", 12) ||
			          !strncmp(line, "# fails: ", 9)) &&
			         t->n_answer < MAX_REFS)
				snprintf(t->answer[t->n_answer++], sizeof t->answer[0], "%s", line);
			continue;
		}
		if (!len)
			continue;
		int n = split(line, field, MAX_COLS);
		if (!t->n_cols) {
			if (n > MAX_COLS) {
				fprintf(stderr, "maglev plot: %s:%ld: more than %d columns\n", path,
				        lineno, MAX_COLS);
				ok = false;
				break;
			}
			t->n_cols = n;
			for (int i = 0; i < n; i++) {
				t->names[i] = strdup(field[i]);
				/* a sweep's header: run, the swept keys, outcome, ... */
				t->sweep |= i > 0 && strcmp(field[0], "run") == 0 &&
				            strcmp(field[i], "outcome") == 0;
			}
			if (t->sweep)
				for (int i = 1; i < n && strcmp(field[i], "outcome") != 0; i++)
					t->n_swept++;
			continue;
		}
		if (n != t->n_cols) {
			fprintf(stderr, "maglev plot: %s:%ld: %d fields, the header has %d\n", path,
			        lineno, n, t->n_cols);
			ok = false;
			break;
		}
		if (t->n_rows == cap_rows) {
			cap_rows = cap_rows ? 2 * cap_rows : 1024;
			double *c =
			    realloc(t->cells, (size_t)cap_rows * (size_t)t->n_cols * sizeof *c);
			if (!c) {
				fprintf(stderr, "maglev plot: %s: out of memory\n", path);
				ok = false;
				break;
			}
			t->cells = c;
			bool *done = realloc(t->completed, (size_t)cap_rows * sizeof *done);
			if (!done) {
				fprintf(stderr, "maglev plot: %s: out of memory\n", path);
				ok = false;
				break;
			}
			t->completed = done;
		}
		/* a sweep's peaks of a run that ended in contact or diverged are not
		 * the response over the route: such rows are left out of the curves */
		bool complete = !t->sweep || strcmp(field[t->n_swept + 1], "completed") == 0;
		t->completed[t->n_rows] = complete;
		t->n_early += !complete;
		double *row = t->cells + (size_t)t->n_rows * (size_t)t->n_cols;
		for (int i = 0; i < n; i++) {
			const char *end;
			double v;
			row[i] = mg_number_parse(field[i], &end, &v) == 0 && *end == '\0' ? v : NAN;
		}
		t->n_rows++;
	}
	if (len == -2)
		ok = false; /* said why */
	mg_csv_close(&in);
	if (ok && (!t->n_cols || !t->n_rows)) {
		fprintf(stderr,
		        "maglev plot: %s: no data rows (is it a CSV of maglev run or sweep?)\n",
		        path);
		ok = false;
	}
	if (!ok)
		table_free(t);
	return ok;
}

int table_column(const struct table *t, const char *name)
{
	size_t n = strlen(name);
	for (int i = 0; i < t->n_cols; i++) {
		const char *h = t->names[i];
		if (strcmp(h, name) == 0 ||
		    (strncmp(h, name, n) == 0 && strncmp(h + n, " [", 2) == 0))
			return i;
	}
	return -1;
}

/* The sweep's peak columns (cmd_sweep.c) and bode's: their names for a reader; any: in
 * every CSV, not only a sweep's; magnitude: a peak taken by magnitude (MG_PEAK_ABS), whose
 * sign only says which way the largest excursion went. */
static const struct {
	const char *name, *quantity;
	bool any, magnitude;
} sweep_columns[] = {
    /* the results' columns are the sweep's own (sweep_file.c: mg_sweep_result_column) */
    {"t_stop", "time the run ended", false, false},
    {"f", "frequency", true, false},
    {"log10_f", "frequency, log10 (f / 1 Hz)", true, false},
    {"gain_db", "gain 20 log10 |L|", true, false},
    {"phase", "phase of L", true, false},
};

/* What a peak's companion column says about it ("body_acc_x": where it was). */
static const struct {
	const char *suffix, *what, *unit;
} companions[] = {
    {"_t", "time of the %s", "s"},
    {"_x", "train front at the %s", "m"},
    {"_gap_min", "smallest gap at the %s", "mm"},
    {"_current_max", "largest current at the %s", "A"},
    {"_span", "span of the %s", ""},
    {"_magnet", "magnet of the %s", ""},
};

/* SI unit -> display unit, the explorer's (units.c parses both) */
static void show_unit(const char *si, const char *show, struct column_info *c)
{
	struct mg_unit u;
	snprintf(c->unit, sizeof c->unit, "%s", si);
	c->scale = 1.0;
	if (!show || strcmp(show, si) == 0 || mg_unit_parse(show, &u, NULL, 0) != 0)
		return;
	c->scale = u.den / u.num;
	snprintf(c->unit, sizeof c->unit, "%s", show);
}

/* "gap_3" of the channel "gap_%d": the channel and 3; "car2_body_acc": body_acc, car 2 */
static const struct mg_channel *channel_of(const char *name, int *index, int *car)
{
	*index = 0;
	*car = 0;
	if (strncmp(name, "car", 3) == 0) {
		char *end;
		long c = strtol(name + 3, &end, 10);
		if (end != name + 3 && *end == '_' && c > 0 && c < 1000) {
			*car = (int)c;
			name = end + 1;
		}
	}
	for (int i = 0; i < MG_CH_COUNT; i++) {
		const char *cn = mg_channels[i].name, *pct = strstr(cn, "%d");
		if (!pct && strcmp(cn, name) == 0)
			return &mg_channels[i];
		if (pct && strncmp(cn, name, (size_t)(pct - cn)) == 0) {
			char *end;
			long k = strtol(name + (pct - cn), &end, 10);
			if (end != name + (pct - cn) && strcmp(end, pct + 2) == 0 && k > 0) {
				*index = (int)k;
				return &mg_channels[i];
			}
		}
	}
	return NULL;
}

static const char *per_word(enum mg_per per)
{
	switch (per) {
	case MG_PER_MAGNET: return "magnet";
	case MG_PER_SPAN: return "span";
	case MG_PER_COUPLER: return "coupler";
	default: return "";
	}
}

/* the channel's label without which magnet, span or car: "gap", "mid-span deflection" */
static void family_of(const char *label, char *out, size_t n)
{
	const char *of = strstr(label, " of ");
	snprintf(out, n, "%.*s", of ? (int)(of - label) : (int)strlen(label), label);
}

/* a sweep's own columns: the peaks, their companions, the per-span ones */
static bool sweep_column(struct column_info *c, const char *si, bool sweep)
{
	struct mg_sweep_column_info rc;
	if (sweep && mg_sweep_result_column(c->name, &rc)) {
		snprintf(c->quantity, sizeof c->quantity, "%s", rc.quantity);
		c->by_magnitude = rc.by_magnitude;
		if (strcmp(si, rc.result->si_unit) == 0)
			show_unit(si, rc.result->show_unit, c);
		return true;
	}
	for (size_t i = 0; i < sizeof sweep_columns / sizeof sweep_columns[0]; i++)
		if (strcmp(c->name, sweep_columns[i].name) == 0 &&
		    (sweep || sweep_columns[i].any)) {
			snprintf(c->quantity, sizeof c->quantity, "%s", sweep_columns[i].quantity);
			c->by_magnitude = sweep && sweep_columns[i].magnitude;
			return true;
		}
	if (!sweep)
		return false;
	for (size_t k = 0; k < sizeof companions / sizeof companions[0]; k++) {
		size_t nl = strlen(c->name), sl = strlen(companions[k].suffix);
		if (nl <= sl || strcmp(c->name + nl - sl, companions[k].suffix) != 0)
			continue;
		char base[96];
		snprintf(base, sizeof base, "%.*s", (int)(nl - sl), c->name);
		const char *of = mg_sweep_result_column(base, &rc) ? rc.quantity : NULL;
		for (size_t i = 0; !of && i < sizeof sweep_columns / sizeof sweep_columns[0]; i++)
			if (strcmp(base, sweep_columns[i].name) == 0)
				of = sweep_columns[i].quantity;
		if (of) {
			snprintf(c->quantity, sizeof c->quantity, companions[k].what, of);
			show_unit(si, companions[k].unit[0] ? companions[k].unit : NULL, c);
			return true;
		}
	}
	return false;
}

int table_band(const struct table *t, int c)
{
	const char *h = t->names[c];
	size_t n = strcspn(h, " ");
	if (n <= 5 || strncmp(h + n - 5, "_mean", 5) != 0)
		return -1;
	char sd[160];
	snprintf(sd, sizeof sd, "%.*s_sd", (int)(n - 5), h);
	return table_column(t, sd);
}

void column_describe(const char *h, bool sweep, struct column_info *c)
{
	memset(c, 0, sizeof *c);
	const char *b = strstr(h, " [");
	size_t n = b ? (size_t)(b - h) : strlen(h);
	/* an ensemble's statistic (M-9.8): NAME's unit, display scale and quantity */
	static const struct {
		const char *suffix, *said;
	} stat[] = {{"_mean", ", mean over the rails"},
	            {"_char", ", characteristic value X_k over the rails"}}; /* not _max:
	                                                current_max is a result's own name */
	for (size_t k = 0; k < sizeof stat / sizeof stat[0]; k++) {
		size_t m = strlen(stat[k].suffix);
		if (n <= m || strncmp(h + n - m, stat[k].suffix, m) != 0)
			continue;
		char base[256];
		snprintf(base, sizeof base, "%.*s%s", (int)(n - m), h, b ? b : "");
		column_describe(base, sweep, c);
		snprintf(c->name, sizeof c->name, "%.*s", (int)n, h);
		size_t q = strlen(c->quantity);
		snprintf(c->quantity + q, sizeof c->quantity - q, "%s", stat[k].said);
		return;
	}
	snprintf(c->name, sizeof c->name, "%.*s", b ? (int)(b - h) : (int)strlen(h), h);
	char si[32] = "";
	if (b) {
		snprintf(si, sizeof si, "%s", b + 2);
		char *e = strchr(si, ']');
		if (e)
			*e = '\0';
	}
	snprintf(c->quantity, sizeof c->quantity, "%s", c->name);
	if (strcmp(si, "1") == 0)
		si[0] = '\0'; /* a pure number */
	show_unit(si, NULL, c);
	int index, car;
	const struct mg_channel *ch = channel_of(c->name, &index, &car);
	const struct mg_param *p = mg_param_find(c->name);
	if (sweep_column(c, si, sweep)) {
		/* named */
	} else if (ch) {
		const char *pct = strstr(ch->label, "%d"); /* "gap of magnet %d" */
		if (index && pct)
			snprintf(c->quantity, sizeof c->quantity, "%.*s%d%s",
			         (int)(pct - ch->label), ch->label, index, pct + 2);
		else if (index)
			snprintf(c->quantity, sizeof c->quantity, "%s, %s %d", ch->label,
			         per_word(ch->per), index);
		else if (car)
			snprintf(c->quantity, sizeof c->quantity, "%s, car %d", ch->label, car);
		else
			snprintf(c->quantity, sizeof c->quantity, "%s", ch->label);
		family_of(ch->label, c->family, sizeof c->family);
		show_unit(si, ch->show_unit, c);
	} else if (p) {
		snprintf(c->quantity, sizeof c->quantity, "%s",
		         p->flags & MG_P_SWEEP ? p->key : p->name);
		show_unit(si, p->show_unit, c);
	} else if (strcmp(si, "m") == 0 &&
	           (strstr(c->name, "deflection") || strstr(c->name, "heave"))) {
		show_unit(si, "mm", c); /* as the explorer shows them */
	}
	if (!c->family[0])
		snprintf(c->family, sizeof c->family, "%s", c->quantity);
}

const char *unit_quantity(const char *unit)
{
	static const struct {
		const char *unit, *what;
	} q[] = {{"m/s^2", "acceleration"},
	         {"mm", "displacement"},
	         {"m", "length"},
	         {"A", "current"},
	         {"V", "voltage"},
	         {"N", "force"},
	         {"kN", "force"},
	         {"mrad", "rotation"},
	         {"rad", "rotation"},
	         {"rad/s^2", "angular acceleration"},
	         {"A/m", "control error"},
	         {"s", "time"},
	         {"km/h", "speed"},
	         {"Hz", "frequency"},
	         {"dB", "gain"},
	         {"deg", "phase"}};
	for (size_t i = 0; i < sizeof q / sizeof q[0]; i++)
		if (strcmp(q[i].unit, unit) == 0)
			return q[i].what;
	return "value";
}
