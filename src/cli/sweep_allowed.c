/*
 * The sweep's answer in its file (sweep_allowed.h, docs/model.md sec. 9.9): the use columns
 * from each run's verdict (mg_criteria_judge), the '# criteria:' lines, and the '# allowed:'
 * and '# fails:' lines from the rows as written (or read back by --resume and merge).
 */
#include "sweep_allowed.h"

#include "allowed.h"
#include "json.h"
#include "output.h"
#include "results.h"
#include "sweep_file.h"
#include "units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const mg_sweep_outcomes[4] = {"completed", "contact", "lost", "diverged"};

/* A criterion's short name: its key without "criteria." ("deck_acc"). */
static const char *short_name(enum mg_criterion_id id)
{
	const char *key = mg_criteria[id].key;
	const char *dot = strchr(key, '.');
	return dot ? dot + 1 : key;
}

/* A use column for criterion id in a run of sc: a limit set, a result the model has. */
static bool has_column(enum mg_criterion_id id, const struct mg_scene *sc)
{
	return !isnan(mg_criterion_limit(id, sc)) &&
	       mg_result_id_present(mg_criteria[id].result, sc);
}

static void point_scene(const struct mg_scene *base, const struct mg_axis *ax, int n_axes, int last,
                        struct mg_scene *out);

void mg_sweep_use_header(FILE *f, const struct mg_scene *base, const struct mg_axis *ax, int n_axes)
{
	static _Thread_local struct mg_scene first; /* big: not on the stack */
	const struct mg_scene *sc = &first;
	point_scene(base, ax, n_axes, 0, &first);
	int n = 0;
	for (int k = 0; k < MG_CRIT_COUNT; k++)
		if (has_column((enum mg_criterion_id)k, sc)) {
			fprintf(f, ",use_%s [%%]", short_name((enum mg_criterion_id)k));
			n++;
		}
	if (n > 0)
		fputs(",use_governing [%]", f);
}

static void use_cell(FILE *f, double use)
{
	if (isnan(use))
		fputc(',', f);
	else /* an infinite use (a lower bound against a value <= 0): a number merge reads */
		fprintf(f, ",%.9g", isinf(use) ? 1e9 : 100.0 * use);
}

void mg_sweep_use_judged(FILE *f, const struct mg_scene *sc, const struct mg_judgement *j)
{
	int n = 0;
	for (int k = 0; k < MG_CRIT_COUNT; k++)
		if (has_column((enum mg_criterion_id)k, sc)) {
			use_cell(f, j->judged ? j->v[k].use : NAN);
			n++;
		}
	if (n > 0)
		use_cell(f, j->judged && j->governing >= 0 ? j->v[j->governing].use : NAN);
}

void mg_sweep_use_cells(FILE *f, const struct mg_scene *sc, const struct mg_summary *s)
{
	struct mg_judgement j;
	mg_criteria_judge(sc, s, &j);
	mg_sweep_use_judged(f, sc, &j);
}

static const char *sense_name(enum mg_crit_sense s)
{
	return s == MG_CRIT_ABS_BELOW ? "abs-below" : s == MG_CRIT_BELOW ? "below" : "above";
}

/* The scene of the sweep's point along axis k's value i (the others at their first). */
static void point_scene(const struct mg_scene *base, const struct mg_axis *ax, int n_axes, int last,
                        struct mg_scene *out)
{
	*out = *base;
	char why[256];
	for (int k = 0; k < n_axes; k++)
		mg_axis_set(out, &ax[k], mg_axis_value(&ax[k], last ? ax[k].n - 1 : 0), why,
		            sizeof why);
}

void mg_sweep_criteria_lines(FILE *f, const struct mg_scene *base, const struct mg_axis *ax,
                             int n_axes)
{
	static struct mg_scene first, last; /* big: not on the stack */
	point_scene(base, ax, n_axes, 0, &first);
	point_scene(base, ax, n_axes, 1, &last);
	for (int k = 0; k < MG_CRIT_COUNT; k++) {
		enum mg_criterion_id id = (enum mg_criterion_id)k;
		if (!has_column(id, &first))
			continue;
		const struct mg_result *r = &mg_results[mg_criteria[k].result];
		struct mg_sweep_column_info info;
		double limit = mg_criterion_limit(id, &first);
		fprintf(f, "# criteria: %s limit=%.10g [%s] %s column=%s use=use_%s",
		        short_name(id), limit, r->si_unit, sense_name(mg_criteria[k].sense),
		        mg_sweep_result_column(r->name, &info) ? r->name : "none", short_name(id));
		if (mg_criterion_limit(id, &last) != limit)
			fputs(" per-point (the limit changes with the swept key: each point's own)",
			      f);
		fputs(" (SI; M-9.7)\n", f);
	}
}

/* ---- the rows read back ---- */

/* The name of a header field, up to its first space: "use_deck_acc". */
static bool field_is(const char *p, size_t n, const char *name)
{
	size_t w = strcspn(p, " ,");
	w = w < n ? w : n;
	return strlen(name) == w && strncmp(p, name, w) == 0;
}

bool mg_sweep_answer_init(struct mg_sweep_answer *a, const char *header, int n_axes, int n_runs)
{
	memset(a, 0, sizeof *a);
	a->n_runs = n_runs;
	a->n_axes = n_axes;
	a->outcome_field = -1;
	if (!header)
		return false;
	int field = 0;
	for (const char *p = header; *p; field++) {
		size_t n = strcspn(p, ",");
		if (field >= 1 && field <= n_axes)
			a->axis_field[field - 1] = field;
		if (field_is(p, n, "outcome"))
			a->outcome_field = field;
		/* a header read from a shard may repeat a column: never more than the table's */
		for (int k = 0; k < MG_CRIT_COUNT && a->n_crit < MG_CRIT_COUNT && n >= 4 &&
		                strncmp(p, "use_", 4) == 0;
		     k++)
			if (field_is(p + 4, n - 4, short_name((enum mg_criterion_id)k))) {
				a->crit[a->n_crit] = (enum mg_criterion_id)k;
				a->use_field[a->n_crit++] = field;
			}
		p += n;
		if (*p == ',')
			p++;
	}
	size_t runs = (size_t)(n_runs > 0 ? n_runs : 1);
	a->x = malloc(sizeof *a->x * runs * (size_t)(n_axes > 0 ? n_axes : 1));
	a->use = malloc(sizeof *a->use * runs * (size_t)(a->n_crit > 0 ? a->n_crit : 1));
	a->state = malloc(sizeof *a->state * runs);
	if (!a->x || !a->use || !a->state || a->outcome_field < 0) {
		mg_sweep_answer_free(a);
		return false;
	}
	for (size_t i = 0; i < runs; i++)
		a->state[i] = -1;
	return true;
}

/* The number in p[0..n), or NaN if empty or not one. */
static double cell_number(const char *p, size_t n)
{
	char cell[64];
	if (n == 0 || n >= sizeof cell)
		return NAN;
	memcpy(cell, p, n);
	cell[n] = '\0';
	const char *end;
	double x;
	return mg_number_parse(cell, &end, &x) == 0 && *end == '\0' ? x : NAN;
}

void mg_sweep_answer_row(struct mg_sweep_answer *a, const char *text, size_t len)
{
	if (!a->state)
		return;
	const char *p = text, *stop = text + len;
	while (stop > p && (stop[-1] == '\n' || stop[-1] == '\r'))
		stop--;
	long run = -1;
	int state = -1;
	double x[2] = {NAN, NAN}, use[MG_CRIT_COUNT];
	for (int k = 0; k < a->n_crit; k++)
		use[k] = NAN;
	for (int field = 0; p <= stop; field++) {
		const char *comma = memchr(p, ',', (size_t)(stop - p));
		size_t n = comma ? (size_t)(comma - p) : (size_t)(stop - p);
		if (field == 0) {
			double r = cell_number(p, n);
			run = isnan(r) ? -1 : (long)r;
		}
		for (int k = 0; k < a->n_axes; k++)
			if (field == a->axis_field[k])
				x[k] = cell_number(p, n);
		for (int o = 0; o < 4 && field == a->outcome_field; o++)
			if (strlen(mg_sweep_outcomes[o]) == n &&
			    !strncmp(p, mg_sweep_outcomes[o], n))
				state = o;
		for (int k = 0; k < a->n_crit; k++)
			if (field == a->use_field[k])
				use[k] = cell_number(p, n) / 100.0;
		if (!comma)
			break;
		p = comma + 1;
	}
	if (run < 0 || run >= a->n_runs || state < 0)
		return;
	a->state[run] = state;
	for (int k = 0; k < a->n_axes; k++)
		a->x[(size_t)run * (size_t)a->n_axes + (size_t)k] = x[k];
	for (int k = 0; k < a->n_crit; k++)
		a->use[(size_t)run * (size_t)a->n_crit + (size_t)k] = use[k];
}

bool mg_sweep_answer_whole(const struct mg_sweep_answer *a)
{
	for (int i = 0; a->state && i < a->n_runs; i++)
		if (a->state[i] < 0)
			return false;
	return a->state != NULL;
}

void mg_sweep_answer_free(struct mg_sweep_answer *a)
{
	free(a->x);
	free(a->use);
	free(a->state);
	a->x = a->use = NULL;
	a->state = NULL;
}

/* ---- one line of the allowed axis ---- */

/* The axis the allowed value is of: the speed's, else the last (fast) one. */
static int allowed_axis(const struct mg_axis *ax, int n_axes)
{
	const struct mg_param *speed = mg_param_sweep_key();
	for (int k = 0; k < n_axes; k++)
		if (ax[k].p == speed)
			return k;
	return n_axes - 1;
}

/* The points of line j (the other axis's value j) along axis al, ascending, for the core. */
struct line_points {
	int n;
	int *run; /* n: the run of each point, ascending in x */
	double *x, *use;
	bool *completed;
	const char **outcome;
};

static void line_free(struct line_points *l)
{
	free(l->run);
	free(l->x);
	free(l->use);
	free(l->completed);
	free(l->outcome);
}

static bool line_make(const struct mg_sweep_answer *a, const struct mg_axis *ax, int al, int j,
                      struct line_points *l)
{
	int n = ax[al].n, n1 = a->n_axes > 1 ? ax[1].n : 1, nc = a->n_crit > 0 ? a->n_crit : 1;
	l->n = n;
	l->run = malloc(sizeof *l->run * (size_t)n);
	l->x = malloc(sizeof *l->x * (size_t)n);
	l->use = malloc(sizeof *l->use * (size_t)n * (size_t)nc);
	l->completed = malloc(sizeof *l->completed * (size_t)n);
	l->outcome = malloc(sizeof *l->outcome * (size_t)n);
	if (!l->run || !l->x || !l->use || !l->completed || !l->outcome)
		return false;
	for (int i = 0; i < n; i++) {
		int r = a->n_axes == 1 ? i : al == 0 ? i * n1 + j : j * n1 + i;
		l->run[i] = r;
	}
	/* a STEP < 0 runs down: the core wants them ascending */
	double x0 = a->x[(size_t)l->run[0] * (size_t)a->n_axes + (size_t)al],
	       xn = a->x[(size_t)l->run[n - 1] * (size_t)a->n_axes + (size_t)al];
	if (xn < x0)
		for (int i = 0; i < n / 2; i++) {
			int t = l->run[i];
			l->run[i] = l->run[n - 1 - i];
			l->run[n - 1 - i] = t;
		}
	for (int i = 0; i < n; i++) {
		int r = l->run[i];
		l->x[i] = a->x[(size_t)r * (size_t)a->n_axes + (size_t)al];
		l->completed[i] = a->state[r] == 0;
		l->outcome[i] = a->state[r] > 0 ? mg_sweep_outcomes[a->state[r]] : NULL;
		for (int k = 0; k < a->n_crit; k++)
			l->use[(size_t)i * (size_t)a->n_crit + (size_t)k] =
			    a->use[(size_t)r * (size_t)a->n_crit + (size_t)k];
	}
	return true;
}

/* The allowed value and bands of line j into *out (static storage of the caller). */
static bool line_answer(const struct mg_sweep_answer *a, const struct mg_axis *ax, int al, int j,
                        struct mg_allowed *out, struct line_points *l)
{
	memset(l, 0, sizeof *l);
	if (!line_make(a, ax, al, j, l))
		return false;
	struct mg_allowed_points p = {l->n, l->x, a->n_crit, l->use, l->completed, l->outcome};
	mg_allowed_find(&p, out);
	return true;
}

/* SI to the axis's own unit: the factor (1 for a plain number). */
static double shown_per_si(const struct mg_axis *ax)
{
	struct mg_unit u;
	if (strcmp(ax->unit, "1") == 0 || mg_unit_parse(ax->unit, &u, NULL, 0) != 0)
		return 1.0;
	return u.den / u.num;
}

/* "152.345 m/s (548.442 km/h)": SI, then the axis's unit if it is another. */
static void say_value(FILE *f, const struct mg_axis *ax, double si)
{
	fprintf(f, "%.6g %s", si + 0.0, ax->p->si_unit);
	if (strcmp(ax->unit, ax->p->si_unit) != 0 && strcmp(ax->unit, "1") != 0)
		fprintf(f, " (%.6g %s)", si * shown_per_si(ax) + 0.0, ax->unit);
}

static const char *who(const struct mg_sweep_answer *a, int governing, const char *outcome)
{
	if (governing == MG_ALLOWED_OUTCOME)
		return outcome ? outcome : "a cut run";
	return governing >= 0 ? short_name(a->crit[governing]) : "none";
}

/* "at vehicle.gap = 0.015 m (15 mm): " for line j of a two-key sweep */
static void say_at(FILE *f, const struct mg_sweep_answer *a, const struct mg_axis *ax, int al,
                   int run)
{
	if (a->n_axes < 2)
		return;
	int other = 1 - al;
	fprintf(f, "at %s = ", ax[other].p->name);
	say_value(f, &ax[other], a->x[(size_t)run * (size_t)a->n_axes + (size_t)other]);
	fputs(": ", f);
}

static void write_allowed(FILE *f, const struct mg_sweep_answer *a, const struct mg_axis *ax,
                          int al, const struct mg_allowed *w, const struct line_points *l)
{
	const struct mg_axis *x = &ax[al];
	const char *g = who(a, w->governing, w->outcome);
	fputs("# allowed: ", f);
	say_at(f, a, ax, al, l->run[0]);
	fprintf(f, "%s %s ", x->p->name,
	        w->what == MG_ALLOWED_PASSES || w->what == MG_ALLOWED_PASSES_FROM ? ">="
	        : w->what == MG_ALLOWED_FIRST_FAILS                               ? "<"
	                                            : "first fails at");
	say_value(f, x, w->value);
	if (w->what == MG_ALLOWED_PASSES) {
		fputs(", the range's top: every point passes", f);
		if (!isnan(w->use_max))
			fprintf(f, " (largest use %.4g %%)", 100.0 * w->use_max);
	} else if (w->what == MG_ALLOWED_PASSES_FROM) {
		fprintf(f, ": %s passes from there; below it fails, from the range's bottom", g);
	} else if (w->what == MG_ALLOWED_FIRST_FAILS) {
		fprintf(f, ", the range's bottom: %s %s the first point and no point passes", g,
		        w->governing == MG_ALLOWED_OUTCOME ? "at" : "fails at");
	} else if (w->interpolated) {
		fprintf(f, ": %s reaches 100 %% between ", g);
		say_value(f, x, l->x[w->point - 1]);
		fputs(" and ", f);
		say_value(f, x, l->x[w->point]);
	} else {
		fprintf(f, ": %s %s that point, the last point passing ", g,
		        w->governing == MG_ALLOWED_OUTCOME ? "at" : "fails at");
		say_value(f, x, l->x[w->point - 1]);
	}
	fputs(" (M-9.9)\n", f);
}

/* "# passes: run.speed 100-366.959 km/h, 386.932-600 km/h (27.7778-101.933 m/s, ...)": the
 * passing windows, in the axis's own unit first, SI in brackets. */
static void write_passes(FILE *f, const struct mg_sweep_answer *a, const struct mg_axis *ax, int al,
                         const struct mg_allowed *w, const struct line_points *l)
{
	const struct mg_axis *x = &ax[al];
	bool other = strcmp(x->unit, x->p->si_unit) != 0 && strcmp(x->unit, "1") != 0;
	double k = other ? shown_per_si(x) : 1.0;
	fputs("# passes: ", f);
	say_at(f, a, ax, al, l->run[0]);
	if (w->n_windows == 0) {
		fprintf(f, "none over %s\n", x->p->name);
		return;
	}
	fprintf(f, "%s ", x->p->name);
	for (int i = 0; i < w->n_windows; i++)
		fprintf(f, "%s%.6g-%.6g %s", i ? ", " : "", w->window_lo[i] * k + 0.0,
		        w->window_hi[i] * k + 0.0, other ? x->unit : x->p->si_unit);
	if (other) {
		fputs(" (", f);
		for (int i = 0; i < w->n_windows; i++)
			fprintf(f, "%s%.6g-%.6g %s", i ? ", " : "", w->window_lo[i] + 0.0,
			        w->window_hi[i] + 0.0, x->p->si_unit);
		fputc(')', f);
	}
	fputc('\n', f);
}

static void write_bands(FILE *f, const struct mg_sweep_answer *a, const struct mg_axis *ax, int al,
                        const struct mg_allowed *w, const struct line_points *l)
{
	const struct mg_axis *x = &ax[al];
	for (int b = 0; b < w->n_bands; b++) {
		const struct mg_fail_band *d = &w->band[b];
		fputs("# fails: ", f);
		say_at(f, a, ax, al, l->run[0]);
		fprintf(f, "%s over %s from %.6g to %.6g %s", who(a, d->crit, d->outcome),
		        x->p->name, d->lo + 0.0, d->hi + 0.0, x->p->si_unit);
		if (strcmp(x->unit, x->p->si_unit) != 0 && strcmp(x->unit, "1") != 0)
			fprintf(f, " (%.6g to %.6g %s)", d->lo * shown_per_si(x) + 0.0,
			        d->hi * shown_per_si(x) + 0.0, x->unit);
		if (d->crit == MG_ALLOWED_OUTCOME)
			fputs(", at the points", f);
		if (d->from_first)
			fputs(", from the range's first point", f);
		if (d->to_last)
			fputs(", to the range's last point", f);
		fputc('\n', f);
	}
	if (w->n_bands == 0) {
		fputs("# fails: ", f);
		say_at(f, a, ax, al, l->run[0]);
		fprintf(f, "none over %s\n", x->p->name);
	}
	if (w->bands_left_off)
		fprintf(f, "# fails: and %d more bands\n", w->bands_left_off);
}

void mg_sweep_answer_write(FILE *f, const struct mg_sweep_answer *a, const struct mg_axis *ax,
                           int n_axes)
{
	if (a->n_crit == 0 || !mg_sweep_answer_whole(a))
		return; /* no criterion set (or a file of before the use columns): no answer */
	int al = allowed_axis(ax, n_axes), lines = n_axes > 1 ? ax[1 - al].n : 1;
	static struct mg_allowed w; /* its bands: not on the stack */
	for (int j = 0; j < lines; j++) {
		struct line_points l;
		if (line_answer(a, ax, al, j, &w, &l))
			write_allowed(f, a, ax, al, &w, &l);
		line_free(&l);
	}
	for (int j = 0; j < lines; j++) {
		struct line_points l;
		if (line_answer(a, ax, al, j, &w, &l))
			write_passes(f, a, ax, al, &w, &l);
		line_free(&l);
	}
	for (int j = 0; j < lines; j++) {
		struct line_points l;
		if (line_answer(a, ax, al, j, &w, &l))
			write_bands(f, a, ax, al, &w, &l);
		line_free(&l);
	}
}

/* ---- sweep --json ---- */

static void json_band(FILE *f, const struct mg_sweep_answer *a, const struct mg_fail_band *d,
                      bool first)
{
	fprintf(f, "%s{\"criterion\": ", first ? "" : ", ");
	mg_json_string(f, who(a, d->crit, d->outcome));
	fprintf(f, ", \"outcome\": %s", d->crit == MG_ALLOWED_OUTCOME ? "true" : "false");
	mg_json_field(f, "lo", d->lo, false);
	mg_json_field(f, "hi", d->hi, false);
	fprintf(f, ", \"from_first\": %s, \"to_last\": %s}", d->from_first ? "true" : "false",
	        d->to_last ? "true" : "false");
}

static void json_allowed(FILE *f, const struct mg_sweep_answer *a, const struct mg_axis *ax, int al)
{
	static const char *const what[] = {"passes", "fails at the first point", "crossed",
	                                   "passes from"};
	static struct mg_allowed w;
	int lines = a->n_axes > 1 ? ax[1 - al].n : 1;
	fputs("  \"allowed\": [\n", f);
	for (int j = 0; j < lines; j++) {
		struct line_points l;
		if (!line_answer(a, ax, al, j, &w, &l)) {
			line_free(&l);
			continue;
		}
		fprintf(f, "    {\"key\": ");
		mg_json_string(f, ax[al].p->name);
		if (a->n_axes > 1) {
			fputs(", \"at_key\": ", f);
			mg_json_string(f, ax[1 - al].p->name);
			mg_json_field(f, "at",
			              a->x[(size_t)l.run[0] * (size_t)a->n_axes + (size_t)(1 - al)],
			              false);
		}
		fputs(", \"case\": ", f);
		mg_json_string(f, what[w.what]);
		mg_json_field(f, "value", w.value, false);
		fputs(", \"governing\": ", f);
		if (w.governing == MG_ALLOWED_NO_ONE)
			fputs("null", f);
		else
			mg_json_string(f, who(a, w.governing, w.outcome));
		fprintf(f, ", \"interpolated\": %s", w.interpolated ? "true" : "false");
		mg_json_int(f, "run", w.point >= 0 ? l.run[w.point] : -1, false);
		mg_json_field(f, "use_max", 100.0 * w.use_max, false);
		fputs(", \"passes\": [", f);
		for (int i = 0; i < w.n_windows; i++) {
			fputs(i ? ", {" : "{", f);
			mg_json_field(f, "lo", w.window_lo[i], true);
			mg_json_field(f, "hi", w.window_hi[i], false);
			fputc('}', f);
		}
		fputs("], \"bands\": [", f);
		for (int b = 0; b < w.n_bands; b++)
			json_band(f, a, &w.band[b], b == 0);
		fprintf(f, "]}%s\n", j + 1 < lines ? "," : "");
		line_free(&l);
	}
	fputs("  ],\n", f);
}

static void json_points(FILE *f, const struct mg_sweep_answer *a)
{
	fputs("  \"points\": [\n", f);
	for (int i = 0; i < a->n_runs; i++) {
		fprintf(f, "    {\"run\": %d, \"values\": [", i);
		for (int k = 0; k < a->n_axes; k++) {
			if (k)
				fputs(", ", f);
			mg_json_number(f, a->x[(size_t)i * (size_t)a->n_axes + (size_t)k]);
		}
		fputs("], \"outcome\": ", f);
		mg_json_string(f, mg_sweep_outcomes[a->state[i] > 0 ? a->state[i] : 0]);
		fputs(", \"use\": {", f);
		for (int k = 0; k < a->n_crit; k++) {
			fprintf(f, "%s\"%s\": ", k ? ", " : "", short_name(a->crit[k]));
			mg_json_number(f,
			               100.0 * a->use[(size_t)i * (size_t)a->n_crit + (size_t)k]);
		}
		fprintf(f, "}}%s\n", i + 1 < a->n_runs ? "," : "");
	}
	fputs("  ]\n", f);
}

bool mg_sweep_answer_json(const char *path, const struct mg_sweep_answer *a,
                          const struct mg_axis *ax, int n_axes, const struct mg_scene *base,
                          char *err, size_t errlen)
{
	struct mg_out out;
	if (!mg_out_open(&out, path, err, errlen))
		return false;
	FILE *f = out.f;
	static struct mg_scene first;
	point_scene(base, ax, n_axes, 0, &first);
	fputs("{\n  \"axes\": [", f);
	for (int k = 0; k < n_axes; k++) {
		fprintf(f, "%s{\"key\": ", k ? ", " : "");
		mg_json_string(f, ax[k].p->name);
		fputs(", \"unit\": ", f);
		mg_json_string(f, ax[k].p->si_unit);
		mg_json_int(f, "n", ax[k].n, false);
		double lo = a->x[(size_t)0 * (size_t)n_axes + (size_t)k];
		int last = n_axes > 1 && k == 0 ? (ax[0].n - 1) * ax[1].n : a->n_runs - 1;
		mg_json_field(f, "from", lo, false);
		mg_json_field(f, "to", a->x[(size_t)last * (size_t)n_axes + (size_t)k], false);
		fputc('}', f);
	}
	fputs("],\n  \"criteria\": [", f);
	for (int k = 0; k < a->n_crit; k++) {
		enum mg_criterion_id id = a->crit[k];
		fprintf(f, "%s{\"criterion\": ", k ? ", " : "");
		mg_json_string(f, short_name(id));
		fputs(", \"result\": ", f);
		mg_json_string(f, mg_results[mg_criteria[id].result].name);
		mg_json_field(f, "limit", mg_criterion_limit(id, &first), false);
		fputs(", \"unit\": ", f);
		mg_json_string(f, mg_results[mg_criteria[id].result].si_unit);
		fputs(", \"sense\": ", f);
		mg_json_string(f, sense_name(mg_criteria[id].sense));
		fputc('}', f);
	}
	fputs("],\n", f);
	json_allowed(f, a, ax, allowed_axis(ax, n_axes));
	json_points(f, a);
	fputs("}\n", f);
	return mg_out_close(&out, true, err, errlen);
}
