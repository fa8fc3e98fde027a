/*
 * maglev sweep's table on a terminal (sweep_table.h): per run the swept values in the
 * axes' units, how the run ended, the governing criterion's use (mg_criteria_judge,
 * docs/model.md sec. 9.7) and the train's main peaks in their display units
 * (results.def's show_unit and scale: the CSV's SI values times scale).
 */
#include "sweep_table.h"

#include "sweep_allowed.h"

#include "output.h"
#include "params.h"
#include "stats.h"
#include "units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define AXIS_WIDTH 9
#define OUTCOME_WIDTH 11 /* "interrupted" */
#define USE_WIDTH 6

/* The peaks a reader looks at first, in the order shown: those the scene's model has,
 * as many as fit. */
static const enum mg_result_id wanted[] = {
    MG_RES_DECK_ACC,     MG_RES_BODY_ACC,    MG_RES_SPRUNG_ACC, MG_RES_GAP_MIN,
    MG_RES_SPERLING_MID, MG_RES_CONTACT_MAX, MG_RES_FRAME_ACC,
};

bool mg_sweep_table_wanted(const char *csv_path)
{
	return !csv_path && isatty(STDOUT_FILENO);
}

/* A criterion's short name: its key after "criteria." */
static const char *crit_name(const struct mg_criterion *c)
{
	const char *dot = strchr(c->key, '.');
	return dot ? dot + 1 : c->key;
}

/* The axis's key after its section ("speed" of run.speed). */
static const char *axis_name(const struct mg_axis *ax)
{
	const char *dot = strchr(ax->p->name, '.');
	return dot ? dot + 1 : ax->p->name;
}

/* A value of the axis's key (SI) in the axis's unit. */
static double in_axis_unit(const struct mg_axis *ax, double si)
{
	struct mg_unit u;
	if (strcmp(ax->unit, "1") == 0 || mg_unit_parse(ax->unit, &u, NULL, 0) != 0)
		return si;
	return si * u.den / u.num;
}

/* The widest name of a criterion with a limit in the base scene (at least the header's). */
static int governing_width(const struct mg_scene *base)
{
	int w = (int)strlen("governing");
	for (int k = 0; k < MG_CRIT_COUNT; k++) {
		const struct mg_criterion *c = &mg_criteria[k];
		const struct mg_param *p = mg_param_find(c->key);
		if (!p || isnan(mg_param_number(base, p)) || !mg_result_id_present(c->result, base))
			continue;
		int n = (int)strlen(crit_name(c));
		w = n > w ? n : w;
	}
	return w;
}

/* The peak columns that fit beside the fixed ones. */
static void choose_peaks(struct mg_sweep_table *t, const struct mg_scene *base)
{
	int used = t->n_axes * (AXIS_WIDTH + 1) + OUTCOME_WIDTH + 1 + USE_WIDTH + 1 +
	           t->crit_width + (int)strlen(" FAIL");
	t->n_peaks = 0;
	for (size_t k = 0; k < sizeof wanted / sizeof wanted[0]; k++) {
		const struct mg_result *r = &mg_results[wanted[k]];
		if (!mg_result_present(r, base) || t->n_peaks == MG_TABLE_MAX_PEAKS)
			continue;
		int w = 8; /* "-12.3456" */
		int n = (int)strlen(r->symbol), u = (int)strlen(r->show_unit);
		w = n > w ? n : w;
		w = u > w ? u : w;
		if (used + w + 1 > MG_TABLE_WIDTH)
			break;
		used += w + 1;
		t->peak[t->n_peaks] = wanted[k];
		t->width[t->n_peaks++] = w;
	}
}

static void put_wrapped(FILE *f, const char *text, size_t n);

/* "limits: deck_acc 5 m/s^2, ...; sources: maglev params": each criterion's limit in the
 * base scene (its result's display unit, M-9.7), under the header. */
static void limits_line(FILE *f, const struct mg_scene *base)
{
	char text[512];
	size_t at = 0;
	int n = 0;
	for (int k = 0; k < MG_CRIT_COUNT && at < sizeof text - 96; k++) {
		const struct mg_criterion *c = &mg_criteria[k];
		double limit = mg_criterion_limit(c->id, base);
		if (isnan(limit) || !mg_result_id_present(c->result, base))
			continue;
		const struct mg_result *r = &mg_results[c->result];
		int w = snprintf(text + at, sizeof text - at, "%s%s %.4g%s%s",
		                 n++ ? ", " : "limits: ", crit_name(c), limit * r->scale,
		                 strcmp(r->show_unit, "1") ? " " : "",
		                 strcmp(r->show_unit, "1") ? r->show_unit : "");
		at += w > 0 ? (size_t)w : 0;
	}
	if (n == 0)
		return;
	snprintf(text + at, sizeof text - at, "; sources: maglev params");
	put_wrapped(f, text, strlen(text));
}

void mg_sweep_table_start(struct mg_sweep_table *t, FILE *f, const struct mg_axis *ax, int n_axes,
                          const struct mg_scene *base, const char *scene_path, int n_runs,
                          int seeds, bool bar)
{
	memset(t, 0, sizeof *t);
	t->seeds = seeds;
	t->f = f;
	t->ax = ax;
	t->n_axes = n_axes;
	t->bar = bar;
	t->crit_width = governing_width(base);
	choose_peaks(t, base);
	fprintf(f, "maglev sweep %s: %d runs over ", scene_path, n_runs);
	for (int a = 0; a < n_axes; a++)
		fprintf(f, "%s%s", a ? " x " : "", ax[a].p->name);
	if (t->seeds > 0)
		fprintf(f, "; X_k of %d rails (M-9.8)\n", t->seeds);
	else
		fputs("; the train's peaks\n", f);
	/* the names, then their units (the governing criterion's use: value / limit, %) */
	for (int a = 0; a < n_axes; a++) { /* a longer key cut with a '.': "span_len." (the
		                            * first line names it whole) */
		const char *name = axis_name(&ax[a]);
		bool cut = strlen(name) > AXIS_WIDTH;
		fprintf(f, "%*.*s%s ", AXIS_WIDTH - cut, AXIS_WIDTH - cut, name, cut ? "." : "");
	}
	fprintf(f, "%-*s", OUTCOME_WIDTH, "outcome");
	for (int k = 0; k < t->n_peaks; k++)
		fprintf(f, " %*s", t->width[k], mg_results[t->peak[k]].symbol);
	fprintf(f, " %*s %s\n", USE_WIDTH, "use", "governing");
	for (int a = 0; a < n_axes; a++)
		fprintf(f, "%*.*s ", AXIS_WIDTH, AXIS_WIDTH, ax[a].unit);
	fprintf(f, "%-*s", OUTCOME_WIDTH, "");
	for (int k = 0; k < t->n_peaks; k++)
		fprintf(f, " %*s", t->width[k], mg_results[t->peak[k]].show_unit);
	fprintf(f, " %*s\n", USE_WIDTH, "%");
	limits_line(f, base);
	fflush(f);
}

/* The governing criterion's use and name, "-" if the run was not judged. */
static void governing_cells(const struct mg_sweep_table *t, const struct mg_judgement *j)
{
	if (!j->judged) {
		fprintf(t->f, " %*s -", USE_WIDTH, "-");
		return;
	}
	if (j->governing < 0) {
		fprintf(t->f, " %*s none (no limit set)", USE_WIDTH, "-");
		return;
	}
	const struct mg_verdict *v = &j->v[j->governing];
	if (isinf(v->use))
		fprintf(t->f, " %*s", USE_WIDTH, ">1e6");
	else
		fprintf(t->f, " %*.1f", USE_WIDTH, 100.0 * v->use);
	fprintf(t->f, " %s%s", crit_name(v->c), v->pass ? "" : " FAIL");
}

/* A line: the swept values of sc, the outcome, the peaks' values (SI, NaN: none) and the
 * judgement. */
static void put_line(struct mg_sweep_table *t, const struct mg_scene *sc, enum mg_status status,
                     const double *peak, const struct mg_judgement *j)
{
	if (t->bar) /* the bar's line, cleared: it is drawn again on the next tick */
		fprintf(stderr, "\r%*s\r", MG_TABLE_WIDTH - 1, "");
	for (int a = 0; a < t->n_axes; a++)
		fprintf(t->f, "%*.6g ", AXIS_WIDTH,
		        in_axis_unit(&t->ax[a], mg_param_number(sc, t->ax[a].p)));
	fprintf(t->f, "%-*s", OUTCOME_WIDTH, mg_outcome_name(status));
	for (int k = 0; k < t->n_peaks; k++) {
		const struct mg_result *r = &mg_results[t->peak[k]];
		if (isfinite(peak[k]))
			fprintf(t->f, " %*.*f", t->width[k], r->digits, peak[k] * r->scale);
		else /* absent, or none taken */
			fprintf(t->f, " %*s", t->width[k], "-");
	}
	governing_cells(t, j);
	fputc('\n', t->f);
	fflush(t->f);
	t->rows++;
}

/* Peak k's value (SI) in summary s of a run of sc, the train's; NaN if absent. */
static double peak_value(const struct mg_sweep_table *t, int k, const struct mg_scene *sc,
                         const struct mg_summary *s)
{
	const struct mg_result *r = &mg_results[t->peak[k]];
	return mg_result_present(r, sc) ? mg_result_value(r->id, sc, s, -1, NULL) : NAN;
}

void mg_sweep_table_row(struct mg_sweep_table *t, int index, const struct mg_scene *sc,
                        const struct mg_summary *s)
{
	(void)index; /* the rows come in the grid's order: the swept values say which */
	double peak[MG_TABLE_MAX_PEAKS];
	for (int k = 0; k < t->n_peaks; k++)
		peak[k] = peak_value(t, k, sc, s);
	struct mg_judgement j;
	mg_criteria_judge(sc, s, &j);
	put_line(t, sc, s->event.status, peak, &j);
}

void mg_sweep_table_rails(struct mg_sweep_table *t, const struct mg_job *jobs, int n)
{
	const struct mg_scene *sc = &jobs[0].scene;
	double peak[MG_TABLE_MAX_PEAKS], *x = malloc((size_t)n * sizeof *x);
	double *values = malloc((size_t)n * MG_CRIT_COUNT * sizeof *values);
	enum mg_status status = MG_OK;
	for (int r = 0; r < n; r++)
		if (status == MG_OK)
			status =
			    jobs[r].sum.event.status; /* the first rail that did not complete */
	for (int k = 0; k < t->n_peaks; k++) {
		const struct mg_result *r = &mg_results[t->peak[k]];
		struct mg_stat st = {.characteristic = NAN, .worst = NAN};
		for (int i = 0; x && i < n; i++) {
			double v = jobs[i].sum.event.status == MG_OK
			               ? peak_value(t, k, &jobs[i].scene, &jobs[i].sum)
			               : NAN;
			x[i] = r->take == MG_TAKE_ABS ? fabs(v) : v;
		}
		if (x)
			mg_stat_of(x, n, r->take == MG_TAKE_MIN, &st);
		peak[k] = st.n >= MG_STATS_MIN_N ? st.characteristic : st.worst;
	}
	for (int i = 0; values && i < n; i++)
		mg_criteria_values(&jobs[i].scene, &jobs[i].sum,
		                   values + (size_t)i * MG_CRIT_COUNT);
	struct mg_judgement j = {.judged = false};
	char basis[160];
	if (values)
		mg_criteria_judge_ensemble(sc, values, n, NULL, basis, sizeof basis, &j);
	j.judged = j.judged && status == MG_OK; /* a cut rail: its outcome is the row's result */
	put_line(t, sc, status, peak, &j);
	free(values);
	free(x);
}

/* text (one line, no newline) at most MG_TABLE_WIDTH - 1 columns a line, broken at blanks,
 * its next lines indented by two. */
static void put_wrapped(FILE *f, const char *text, size_t n)
{
	int at = 0, room = MG_TABLE_WIDTH - 1;
	for (size_t i = 0; i < n;) {
		while (i < n && text[i] == ' ')
			i++;
		size_t w = 0;
		while (i + w < n && text[i + w] != ' ')
			w++;
		if (w == 0)
			break;
		if (at > 0 && at + 1 + (int)w > room) {
			fputs("\n  ", f);
			at = 2;
		} else if (at > 0) {
			fputc(' ', f);
			at++;
		}
		fprintf(f, "%.*s", (int)w, text + i);
		at += (int)w;
		i += w;
	}
	fputc('\n', f);
}

void mg_sweep_table_end(struct mg_sweep_table *t, int csv_columns,
                        const struct mg_sweep_answer *answer)
{
	/* the sweep's answer (M-9.9), the file's '# allowed:' and '# fails:' lines as text */
	char *text = NULL;
	size_t len = 0;
	FILE *m = answer && mg_sweep_answer_whole(answer) ? open_memstream(&text, &len) : NULL;
	if (m) {
		mg_sweep_answer_write(m, answer, t->ax, t->n_axes);
		fclose(m);
		for (char *line = text; line && *line;) {
			char *end = strchr(line, '\n');
			size_t n = end ? (size_t)(end - line) : strlen(line);
			size_t skip = strncmp(line, "# ", 2) == 0 ? 2 : 0;
			put_wrapped(t->f, line + skip, n - skip);
			line += n + (end ? 1 : 0);
		}
	}
	free(text);
	fprintf(t->f,
	        "%d rows; use: the governing criterion's value against its limit (M-9.7),\n"
	        "over 100 %% fails. The CSV (%d columns, SI): --csv FILE, or --csv - or a pipe.\n",
	        t->rows, csv_columns);
	fflush(t->f);
}
