/* The criteria a run is judged by (criteria.def) and the verdict on its summary (M-9.7). */
#include "criteria.h"

#include "params.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const struct mg_criterion mg_criteria[MG_CRIT_COUNT] = {
#define MG_CRITERION(id, key, result, sense, per, source)                                          \
	{MG_CRIT_##id, key, result, sense, source},
#include "criteria.def"
#undef MG_CRITERION
};

/* The SI limit of criterion id in scene sc: its key's value times its per; NaN for none. */
double mg_criterion_limit(enum mg_criterion_id id, const struct mg_scene *sc)
{
	const struct mg_param *p = mg_param_find(mg_criteria[id].key);
	double v = p ? mg_param_number(sc, p) : NAN;
	switch (id) {
#define MG_CRITERION(cid, key, result, sense, per, source)                                         \
	case MG_CRIT_##cid:                                                                        \
		return v * (per);
#include "criteria.def"
#undef MG_CRITERION
	case MG_CRIT_COUNT: break;
	}
	return NAN;
}

/* How bad a value is in a sense: larger is worse (a lower bound: the smaller value). */
static double badness(enum mg_crit_sense sense, double v)
{
	return sense == MG_CRIT_ABS_BELOW ? fabs(v) : sense == MG_CRIT_BELOW ? v : -v;
}

/* The use of value against limit (M-9.7): > 1 fails; NaN without a limit. */
static double use_of(enum mg_crit_sense sense, double value, double limit)
{
	if (isnan(limit) || isnan(value))
		return NAN;
	if (sense == MG_CRIT_ABOVE)
		return value > 0.0 ? limit / value : INFINITY;
	return (sense == MG_CRIT_ABS_BELOW ? fabs(value) : value) / limit;
}

double mg_criterion_use(enum mg_criterion_id id, const struct mg_scene *sc, double value)
{
	return use_of(mg_criteria[id].sense, value, mg_criterion_limit(id, sc));
}

/* Criterion c not judged (yet): no value, no instance, passing. */
static struct mg_verdict unjudged(const struct mg_criterion *c)
{
	return (struct mg_verdict){.c = c,
	                           .value = NAN,
	                           .limit = NAN,
	                           .use = NAN,
	                           .pass = true,
	                           .where = -1,
	                           .t = NAN,
	                           .x_front = NAN};
}

/* One criterion: its worst instance, the limit, the use, where and when. */
static void judge_one(const struct mg_scene *sc, const struct mg_summary *sum,
                      const struct mg_criterion *c, struct mg_verdict *v)
{
	const struct mg_result *r = &mg_results[c->result];
	*v = unjudged(c);
	v->present = mg_result_present(r, sc);
	if (!v->present)
		return;
	v->limit = mg_criterion_limit(c->id, sc);
	const struct mg_peak *worst = NULL;
	int n = mg_result_count(r, sc);
	for (int i = 0; i < n; i++) {
		const struct mg_peak *at = NULL;
		double x = mg_result_value(c->result, sc, sum, i, &at);
		if (isnan(x) ||
		    (v->where >= 0 && !(badness(c->sense, x) > badness(c->sense, v->value))))
			continue;
		v->value = x;
		v->where = i;
		worst = at;
	}
	v->use = use_of(c->sense, v->value, v->limit);
	v->pass = isnan(v->use) || v->use <= 1.0;
	if (worst) {
		v->has_when = true;
		v->t = worst->at.t;
		v->x_front = worst->at.x_front;
	}
}

void mg_criteria_judge(const struct mg_scene *sc, const struct mg_summary *sum,
                       struct mg_judgement *out)
{
	out->governing = -1;
	out->failed = false;
	out->basis = NULL;
	out->judged = sum->event.status == MG_OK;
	for (int k = 0; k < MG_CRIT_COUNT; k++) {
		struct mg_verdict *v = &out->v[k];
		judge_one(sc, sum, &mg_criteria[k], v);
		if (!out->judged) { /* the peaks of a cut run are not the run's: nothing judged */
			bool present = v->present;
			*v = unjudged(v->c);
			v->present = present;
			continue;
		}
		if (!v->present || isnan(v->use))
			continue;
		out->failed |= !v->pass;
		if (out->governing < 0 || v->use > out->v[out->governing].use)
			out->governing = k;
	}
}

void mg_criteria_judge_values(const struct mg_scene *sc, const double *value, const char *basis,
                              struct mg_judgement *out)
{
	out->governing = -1;
	out->failed = false;
	out->judged = true;
	out->basis = basis;
	for (int k = 0; k < MG_CRIT_COUNT; k++) {
		struct mg_verdict *v = &out->v[k];
		*v = unjudged(&mg_criteria[k]);
		v->present = mg_result_present(&mg_results[v->c->result], sc);
		if (!v->present)
			continue;
		v->limit = mg_criterion_limit(v->c->id, sc);
		v->value = value[k];
		v->use = use_of(v->c->sense, v->value, v->limit);
		v->pass = isnan(v->use) || v->use <= 1.0;
		if (isnan(v->use))
			continue;
		out->failed |= !v->pass;
		if (out->governing < 0 || v->use > out->v[out->governing].use)
			out->governing = k;
	}
}

/* ISO 2631-1 Annex C's reactions to a weighted r.m.s. (m/s^2): overlapping bands */
static const struct {
	double lo, hi;
	const char *name;
} iso_bands[] = {
    {0.0, 0.315, "not uncomfortable"},  {0.315, 0.63, "a little uncomfortable"},
    {0.5, 1.0, "fairly uncomfortable"}, {0.8, 1.6, "uncomfortable"},
    {1.25, 2.5, "very uncomfortable"},  {2.0, INFINITY, "extremely uncomfortable"},
};

void mg_criteria_band(enum mg_criterion_id id, double value, char *buf, size_t len)
{
	buf[0] = '\0';
	if (isnan(value))
		return;
	double a = fabs(value);
	if (id == MG_CRIT_BODY_ACC) /* EN 1990 A2.4.4.3: b_v 1.0 / 1.3 / 2.0 m/s^2 */
		snprintf(buf, len, "%s",
		         a <= 1.0   ? "very good comfort"
		         : a <= 1.3 ? "good comfort"
		         : a <= 2.0 ? "acceptable comfort"
		                    : "beyond acceptable comfort");
	if (id != MG_CRIT_WK_RMS)
		return;
	size_t used = 0;
	for (size_t b = 0; b < sizeof iso_bands / sizeof iso_bands[0] && used < len; b++)
		if (a >= iso_bands[b].lo && a < iso_bands[b].hi)
			used += (size_t)snprintf(buf + used, len - used, "%s%s", used ? " / " : "",
			                         iso_bands[b].name);
}
