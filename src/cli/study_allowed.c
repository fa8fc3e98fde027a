/*
 * maglev study yau2009: each case's allowed speed in report.md (docs/model.md M-9.9), by
 * the core (allowed.c) from each speed's verdict (mg_criteria_judge) under its scene's
 * [criteria].
 */
#include "allowed.h"
#include "criteria.h"
#include "study.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *short_name(int k)
{
	const char *dot = strchr(mg_criteria[k].key, '.');
	return dot ? dot + 1 : mg_criteria[k].key;
}

static const char *outcome_of(enum mg_status s)
{
	return s == MG_ERR_CONTACT ? "contact" : s == MG_ERR_LOST ? "lost levitation" : "diverged";
}

/* One case's allowed speed as a sentence (km/h), into buf. */
static void case_allowed(struct study *st, int v, int l, int set, char *buf, size_t len)
{
	static double x[N_SPEEDS], use[N_SPEEDS * MG_CRIT_COUNT];
	static bool completed[N_SPEEDS];
	static const char *outcome[N_SPEEDS];
	static struct mg_allowed a;
	for (int i = 0; i < N_SPEEDS; i++) {
		const struct mg_job *j = job(st, v, l, set, i);
		struct mg_judgement jd;
		mg_criteria_judge(&j->scene, &j->sum, &jd);
		x[i] = V_MIN + i * V_STEP;
		completed[i] = atomic_load(&j->done) && j->sum.event.status == MG_OK;
		outcome[i] = outcome_of(j->sum.event.status);
		for (int k = 0; k < MG_CRIT_COUNT; k++)
			use[i * MG_CRIT_COUNT + k] =
			    completed[i] && jd.v[k].present ? jd.v[k].use : NAN;
	}
	struct mg_allowed_points p = {N_SPEEDS, x, MG_CRIT_COUNT, use, completed, outcome};
	mg_allowed_find(&p, &a);
	const char *who = a.governing == MG_ALLOWED_OUTCOME ? a.outcome
	                  : a.governing >= 0                ? short_name(a.governing)
	                                                    : "none";
	int bands = 0;
	for (int b = 0; b < a.n_bands; b++)
		bands += a.band[b].crit != MG_ALLOWED_OUTCOME;
	if (a.what == MG_ALLOWED_PASSES)
		snprintf(buf, len, ">= %d km/h: every speed passes (largest use %.1f %%)", V_MAX,
		         100.0 * a.use_max);
	else if (a.what == MG_ALLOWED_PASSES_FROM)
		snprintf(buf, len, ">= %.1f km/h: %s fails below it, from the first speed", a.value,
		         who);
	else if (a.what == MG_ALLOWED_FIRST_FAILS)
		snprintf(buf, len, "< %d km/h: %s %s the first speed", V_MIN, who,
		         a.governing == MG_ALLOWED_OUTCOME ? "at" : "fails at");
	else if (a.interpolated)
		snprintf(buf, len, "%.1f km/h: %s reaches 100 %% (%d failing band%s)", a.value, who,
		         bands, bands == 1 ? "" : "s");
	else
		snprintf(buf, len, "< %.0f km/h: %s there", a.value, who);
}

void mg_study_allowed(struct study *st, FILE *rep, int set)
{
	fprintf(rep, "Allowed speed of each case (docs/model.md M-9.9: where the first criterion "
	             "of its scene's [criteria] first fails, interpolated on its use between the "
	             "speeds, or where a run first does not complete):\n\n");
	for (int v = 0; v < N_VEH; v++)
		for (int l = 0; l < N_LAW; l++) {
			char text[200];
			case_allowed(st, v, l, set, text, sizeof text);
			fprintf(rep, "- allowed speed, %s, %s: %s\n", mg_study_veh_name[v],
			        mg_study_laws[l].name, text);
		}
	fputc('\n', rep);
}
