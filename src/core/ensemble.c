/*
 * The verdict on an ensemble of runs (docs/model.md sec. 9.8): each criterion's governing
 * value on each rail, their statistics, and the judgement on the characteristic values
 * (the worst below MG_STATS_MIN_N rails), as run --seeds, a sweep --seeds's row and its
 * table take it.  No I/O.
 */
#include "criteria.h"
#include "stats.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

void mg_criteria_values(const struct mg_scene *sc, const struct mg_summary *sum,
                        double out[MG_CRIT_COUNT])
{
	struct mg_judgement jd;
	mg_criteria_judge(sc, sum, &jd);
	for (int k = 0; k < MG_CRIT_COUNT; k++) {
		double v = jd.v[k].value; /* NaN for a cut run: not judged */
		out[k] = mg_criteria[k].sense == MG_CRIT_ABS_BELOW ? fabs(v) : v;
	}
}

void mg_criteria_judge_ensemble(const struct mg_scene *sc, const double *values, int n,
                                struct mg_stat *stat, char *basis, size_t len,
                                struct mg_judgement *out)
{
	double governing[MG_CRIT_COUNT], *x = malloc((size_t)(n > 0 ? n : 1) * sizeof *x);
	int completed = 0;
	for (int k = 0; k < MG_CRIT_COUNT; k++) {
		struct mg_stat s = {0};
		for (int r = 0; x && r < n; r++)
			x[r] = values[(size_t)r * MG_CRIT_COUNT + k];
		if (x)
			mg_stat_of(x, n, mg_criteria[k].sense == MG_CRIT_ABOVE, &s);
		else
			s = (struct mg_stat){0, NAN, NAN, NAN, NAN, NAN};
		governing[k] = s.n >= MG_STATS_MIN_N ? s.characteristic : s.worst;
		completed = s.n > completed ? s.n : completed;
		if (stat)
			stat[k] = s;
	}
	free(x);
	if (completed >= MG_STATS_MIN_N)
		snprintf(basis, len, "the characteristic values X_k of %d rails (k_n = %.4f)",
		         completed, mg_stats_kn(completed));
	else
		snprintf(
		    basis, len,
		    "the largest of %d rails (no X_k below n = %d: EN 1990 Table D1 gives none)",
		    completed, MG_STATS_MIN_N);
	mg_criteria_judge_values(sc, governing, basis, out);
}

/* Whether rail r fails criterion k (k < 0: any) on its own. */
static bool rail_fails(const struct mg_scene *sc, const double *values, int r, int k)
{
	for (int c = k < 0 ? 0 : k; c < (k < 0 ? MG_CRIT_COUNT : k + 1); c++)
		if (mg_criterion_use((enum mg_criterion_id)c, sc,
		                     values[(size_t)r * MG_CRIT_COUNT + (size_t)c]) > 1.0)
			return true;
	return false;
}

int mg_criteria_rails_failing(const struct mg_scene *sc, const double *values, int n, int k,
                              int *idx, int max)
{
	int count = 0;
	for (int r = 0; r < n; r++)
		if (rail_fails(sc, values, r, k)) {
			if (idx && count < max)
				idx[count] = r;
			count++;
		}
	return count;
}
