/* maglev sweep --seeds N: a point's row as statistics over its N rails (docs/model.md
 * sec. 9.8): per value column its mean, sample sd, worst and characteristic value. */
#include "seeds.h"

#include "results.h"
#include "stats.h"
#include "sweep.h"
#include "sweep_allowed.h"
#include "sweep_file.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const parts[] = {"mean", "sd", "max", "char"};
enum { N_PARTS = sizeof parts / sizeof parts[0] };

void mg_sweep_seeds_header(FILE *f, const struct mg_scene *sc, int cars)
{
	int n = mg_sweep_value_columns(sc, cars, NULL);
	struct mg_sweep_value *col = malloc((size_t)(n > 0 ? n : 1) * sizeof *col);
	fputs(",rails_completed,rails_failing", f);
	if (!col)
		return; /* out of memory: the rows will not match the header, resume refuses */
	mg_sweep_value_columns(sc, cars, col);
	for (int c = 0; c < n; c++) {
		const char *unit = mg_results[col[c].id].si_unit;
		for (int p = 0; p < N_PARTS; p++)
			fprintf(f, strcmp(unit, "1") ? ",%s_%s [%s]" : ",%s_%s", col[c].name,
			        parts[p], unit);
	}
	free(col);
}

const struct mg_job *mg_sweep_seeds_outcome(const struct mg_job *jobs, int n)
{
	for (int k = 0; k < n; k++)
		if (jobs[k].sum.event.status != MG_OK)
			return &jobs[k];
	return &jobs[0];
}

/* Column col's value on one rail (SI; a signed peak by its magnitude), NaN for none: a
 * rail that did not complete, a span it never reached. */
static double rail_value(const struct mg_sweep_value *col, const struct mg_job *j)
{
	const struct mg_result *r = &mg_results[col->id];
	const struct mg_summary *s = &j->sum;
	if (s->event.status != MG_OK)
		return NAN;
	if (r->where == MG_IN_SPAN && col->i >= 0 && !s->peaks.span_reached[col->i])
		return NAN;
	double v = mg_result_value(r->id, &j->scene, s, col->i, NULL);
	return r->take == MG_TAKE_ABS ? fabs(v) : v;
}

static void cell(FILE *f, double v, int digits)
{
	if (isfinite(v))
		fprintf(f, ",%.*g", digits, v + 0.0);
	else
		fputc(',', f);
}

/* The rails of a point failing any criterion on their own (M-9.8); -1 out of memory. */
static int rails_failing(const struct mg_job *jobs, int n)
{
	double *values = malloc((size_t)n * MG_CRIT_COUNT * sizeof *values);
	if (!values)
		return -1;
	for (int k = 0; k < n; k++)
		mg_criteria_values(&jobs[k].scene, &jobs[k].sum,
		                   values + (size_t)k * MG_CRIT_COUNT);
	int failing = mg_criteria_rails_failing(&jobs[0].scene, values, n, -1, NULL, 0);
	free(values);
	return failing;
}

void mg_sweep_seeds_cells(FILE *f, const struct mg_job *jobs, int n, int cars)
{
	const struct mg_scene *sc = &jobs[0].scene;
	int completed = 0;
	for (int k = 0; k < n; k++)
		completed += jobs[k].sum.event.status == MG_OK;
	fprintf(f, ",%d,%d", completed, rails_failing(jobs, n));
	int n_cols = mg_sweep_value_columns(sc, cars, NULL);
	struct mg_sweep_value *col = malloc((size_t)(n_cols > 0 ? n_cols : 1) * sizeof *col);
	double *x = malloc((size_t)n * sizeof *x);
	if (col)
		mg_sweep_value_columns(sc, cars, col);
	for (int c = 0; col && x && c < n_cols; c++) {
		for (int k = 0; k < n; k++) /* in seed order: the same bytes on any pool */
			x[k] = rail_value(&col[c], &jobs[k]);
		struct mg_stat st;
		mg_stat_of(x, n, mg_results[col[c].id].take == MG_TAKE_MIN, &st);
		cell(f, st.mean, col[c].digits);
		cell(f, st.sd, col[c].digits);
		cell(f, st.worst, col[c].digits);
		cell(f, st.characteristic, col[c].digits);
	}
	free(x);
	free(col);
}

uint64_t mg_sweep_seeds_id(uint64_t id, int n)
{
	if (n == 0)
		return id;
	char text[32];
	int len = snprintf(text, sizeof text, "seeds=%d", n);
	return mg_fnv1a(id, text, (size_t)len);
}

void mg_sweep_seeds_use_cells(FILE *f, const struct mg_job *jobs, int n)
{
	const struct mg_scene *sc = &jobs[0].scene;
	double *values = malloc((size_t)n * MG_CRIT_COUNT * sizeof *values);
	struct mg_judgement j = {.judged = false, .governing = -1};
	char basis[160];
	bool completed = true;
	for (int k = 0; k < n; k++)
		completed = completed && jobs[k].sum.event.status == MG_OK;
	for (int k = 0; values && k < n; k++)
		mg_criteria_values(&jobs[k].scene, &jobs[k].sum,
		                   values + (size_t)k * MG_CRIT_COUNT);
	if (values)
		mg_criteria_judge_ensemble(sc, values, n, NULL, basis, sizeof basis, &j);
	free(values);
	j.judged = j.judged && completed; /* a cut rail: the row's outcome is the result */
	mg_sweep_use_judged(f, sc, &j);
}
