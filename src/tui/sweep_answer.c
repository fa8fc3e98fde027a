/* The sweep's answer in the explorer (sweep_answer.h, docs/model.md M-9.9). */
#include "sweep_answer.h"

#include "criteria.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *outcome_of(enum mg_status s)
{
	return s == MG_ERR_CONTACT ? "contact" : s == MG_ERR_LOST ? "lost levitation" : "diverged";
}

/* the job of point i of line i2, or NULL (not a valid scene) */
static const struct mg_job *point_job(const struct sweep *sw, int i, int i2)
{
	if (!sw->key2)
		return &sw->jobs[i];
	int j = sw->cell[i + sw->n1 * i2];
	return j >= 0 ? &sw->jobs[j] : NULL;
}

bool sweep_answer_find(const struct sweep *sw, int i2, struct sweep_answer *out)
{
	int n = sw->key2 ? sw->n1 : sw->n;
	if (n < 1 || n > SWEEP_ANSWER_MAX)
		return false;
	static double x[SWEEP_ANSWER_MAX], use[SWEEP_ANSWER_MAX * MG_CRIT_COUNT];
	static bool completed[SWEEP_ANSWER_MAX];
	static const char *outcome[SWEEP_ANSWER_MAX];
	bool judged = false, cut = false;
	for (int i = 0; i < n; i++) {
		const struct mg_job *j = point_job(sw, i, i2);
		if (j && !atomic_load(&j->done))
			return false;
		x[i] = sw->from + i * sw->step; /* the key's shown unit, as the axis */
		completed[i] = j && j->sum.event.status == MG_OK;
		outcome[i] = j ? outcome_of(j->sum.event.status) : "not a valid scene";
		cut |= !completed[i];
		struct mg_judgement v;
		if (j)
			mg_criteria_judge(&j->scene, &j->sum, &v);
		for (int k = 0; k < MG_CRIT_COUNT; k++) {
			double u = j && v.judged && v.v[k].present ? v.v[k].use : NAN;
			use[i * MG_CRIT_COUNT + k] = u;
			judged |= !isnan(u);
		}
	}
	if (!judged && !cut)
		return false;
	if (n > 1 && x[n - 1] < x[0])
		return false; /* a range that runs down: the axis is drawn as given, say nothing */
	struct mg_allowed_points p = {n, x, MG_CRIT_COUNT, use, completed, outcome};
	mg_allowed_find(&p, &out->a);
	out->n = n;
	for (int i = 0; i < n; i++) {
		bool bad = !completed[i];
		for (int k = 0; k < MG_CRIT_COUNT && !bad; k++)
			bad = use[i * MG_CRIT_COUNT + k] > 1.0;
		out->fails[i] = bad;
	}
	return true;
}

const char *sweep_answer_who(const struct mg_allowed *a)
{
	if (a->governing == MG_ALLOWED_OUTCOME)
		return a->outcome ? a->outcome : "a cut run";
	if (a->governing < 0)
		return "none";
	const char *key = mg_criteria[a->governing].key, *dot = strchr(key, '.');
	return dot ? dot + 1 : key;
}

void sweep_answer_text(const struct mg_allowed *a, const char *key, const char *unit, char *buf,
                       size_t len)
{
	const char *who = sweep_answer_who(a);
	if (a->what == MG_ALLOWED_PASSES)
		snprintf(buf, len, "allowed %s >= %.4g %s: every point passes", key, a->value,
		         unit);
	else if (a->what == MG_ALLOWED_PASSES_FROM)
		snprintf(buf, len, "allowed %s >= %.4g %s: %s passes from there, fails below", key,
		         a->value, unit, who);
	else if (a->what == MG_ALLOWED_FIRST_FAILS)
		snprintf(buf, len, "allowed %s < %.4g %s: %s fails at the first point", key,
		         a->value, unit, who);
	else if (a->interpolated)
		snprintf(buf, len, "allowed %s %.4g %s: %s reaches 100 %%", key, a->value, unit,
		         who);
	else
		snprintf(buf, len, "allowed %s < %.4g %s: %s there", key, a->value, unit, who);
}
