/* maglev run's verdict: criteria.def judged on the summary (M-9.7), as text and as JSON. */
#include "run_verdict.h"

#include "json.h"

#include <math.h>
#include <string.h>

/* A criterion's short name: its key after "criteria." */
static const char *short_name(const struct mg_criterion *c)
{
	const char *dot = strchr(c->key, '.');
	return dot ? dot + 1 : c->key;
}

/* "car 2", "span 3" of the governing instance; "" for none. */
static void where_text(const struct mg_verdict *v, char *buf, size_t len)
{
	const struct mg_result *r = &mg_results[v->c->result];
	buf[0] = '\0';
	if (v->where >= 0)
		snprintf(buf, len, "%s %d", r->where == MG_IN_CAR ? "car" : "span", v->where + 1);
}

/* A value of the criterion's result in its show unit, "-" for none. */
static void shown(const struct mg_result *r, double si, char *buf, size_t len)
{
	if (!isfinite(si)) /* none, or L/u_d of a span that did not move */
		snprintf(buf, len, "-");
	else
		snprintf(buf, len, "%.*f %s", r->digits, si * r->scale,
		         strcmp(r->show_unit, "1") ? r->show_unit : "");
}

static void print_row(const struct mg_verdict *v)
{
	const struct mg_result *r = &mg_results[v->c->result];
	char value[48], limit[48], use[16], where[16], when[64] = "", band[96];
	shown(r, v->value, value, sizeof value);
	if (isnan(v->limit))
		snprintf(limit, sizeof limit, "no limit set");
	else
		shown(r, v->limit, limit, sizeof limit);
	if (isnan(v->use))
		snprintf(use, sizeof use, "-");
	else if (isinf(v->use)) /* a lower bound against a value <= 0 */
		snprintf(use, sizeof use, "> 1e6");
	else
		snprintf(use, sizeof use, "%.1f", 100.0 * v->use);
	where_text(v, where, sizeof where);
	if (v->has_when)
		snprintf(when, sizeof when, "t %.3f s, x %.1f m", v->t, v->x_front);
	mg_criteria_band(v->c->id, v->value, band, sizeof band);
	char line[320];
	int n = snprintf(line, sizeof line, "  %-17s %14s %14s %7s  %-5s %-7s %-22s %s",
	                 short_name(v->c), value, limit, use,
	                 isnan(v->use) ? "-"
	                 : v->pass     ? "pass"
	                               : "FAIL",
	                 where, when, band);
	while (n > 0 && n < (int)sizeof line && line[n - 1] == ' ')
		line[--n] = '\0'; /* no trailing blanks where there is no level */
	puts(line);
}

/* Each limit's source (criteria.def), a criterion a line, under the table. */
static void print_sources(const struct mg_judgement *j)
{
	bool any = false;
	for (int k = 0; k < MG_CRIT_COUNT; k++) {
		const struct mg_verdict *v = &j->v[k];
		if (!v->present || isnan(v->limit))
			continue;
		if (!any)
			printf(
			    "  limits' sources (defaults of maglev params, unless the scene sets "
			    "them):\n");
		any = true;
		printf("    %-17s %s\n", short_name(v->c), v->c->source);
	}
}

/* One run on a random rail (irregularity.profile = psd) is one sample of the rails. */
static void print_one_sample(const struct mg_scene *sc, const struct mg_judgement *j)
{
	if (j->basis || !sc->irregularity.enabled || sc->irregularity.profile != MG_IRR_PSD)
		return;
	printf("  one rail (irregularity.seed %llu) is one sample of the random rails: maglev run "
	       "--seeds N judges X_k over N rails (M-9.8)\n",
	       (unsigned long long)sc->irregularity.seed);
}

void mg_run_print_verdict(const struct mg_scene *sc, const struct mg_judgement *j)
{
	if (!j->judged) {
		printf("\nverdict: none, the run did not complete (its outcome is the result)\n");
		return;
	}
	if (j->basis) /* an ensemble's (M-9.8): of no one rail, no where or when */
		printf("\nverdict on %s ([criteria], docs/model.md secs. 9.7, 9.8; use > 100 %% "
		       "fails):\n",
		       j->basis);
	else
		printf("\nverdict ([criteria], docs/model.md sec. 9.7; use > 100 %% fails):\n");
	printf("  %-17s %14s %14s %7s  %-5s %-7s %-22s %s\n", "criterion", "value", "limit",
	       "use %", "", "where", "when (train front)", "level");
	for (int k = 0; k < MG_CRIT_COUNT; k++)
		if (j->v[k].present)
			print_row(&j->v[k]);
	print_sources(j);
	if (j->governing < 0) {
		printf("  governing: none (no limit set)\n");
		return;
	}
	const struct mg_verdict *g = &j->v[j->governing];
	printf("  governing: %s at %.1f %% of its limit (%s): %s\n", short_name(g->c),
	       100.0 * g->use, g->c->source, j->failed ? "FAIL" : "pass");
	print_one_sample(sc, j);
}

void mg_run_say_failed(FILE *f, const struct mg_judgement *j)
{
	for (int k = 0; k < MG_CRIT_COUNT; k++) {
		const struct mg_verdict *v = &j->v[k];
		char where[16];
		where_text(v, where, sizeof where);
		if (v->present && !v->pass)
			fprintf(
			    f, "maglev run: --strict: %s failed, %.1f %% of its limit%s%s\n",
			    short_name(v->c), 100.0 * v->use, where[0] ? ", " : "",
			    where); /* an ensemble's X_k, or a result of no car or span: no where */
	}
}

static void json_row(FILE *f, const struct mg_verdict *v, bool first)
{
	char where[16], band[96];
	where_text(v, where, sizeof where);
	mg_criteria_band(v->c->id, v->value, band, sizeof band);
	fprintf(f, "%s    {\"criterion\": ", first ? "" : ",\n");
	mg_json_string(f, short_name(v->c));
	fputs(", \"result\": ", f);
	mg_json_string(f, mg_results[v->c->result].name);
	mg_json_field(f, "value", v->value, false);
	mg_json_field(f, "limit", v->limit, false);
	mg_json_field(f, "use", 100.0 * v->use, false);
	fprintf(f, ", \"pass\": %s", isnan(v->use) ? "null" : v->pass ? "true" : "false");
	fputs(", \"where\": ", f);
	mg_json_string(f, where);
	mg_json_field(f, "t", v->t, false);
	mg_json_field(f, "x_front", v->x_front, false);
	fputs(", \"level\": ", f);
	mg_json_string(f, band);
	fputs(", \"source\": ", f);
	mg_json_string(f, v->c->source);
	fputc('}', f);
}

void mg_run_json_verdict(FILE *f, const struct mg_scene *sc, const struct mg_judgement *j)
{
	(void)sc;
	fputs("  \"criteria\": [\n", f);
	bool first = true;
	for (int k = 0; k < MG_CRIT_COUNT && j->judged; k++)
		if (j->v[k].present) {
			json_row(f, &j->v[k], first);
			first = false;
		}
	fputs("\n  ],\n  \"verdict\": {\"governing\": ", f);
	if (j->governing < 0)
		fputs("null", f);
	else
		mg_json_string(f, short_name(j->v[j->governing].c));
	mg_json_field(f, "use", j->governing < 0 ? NAN : 100.0 * j->v[j->governing].use, false);
	fprintf(f, ", \"pass\": %s", !j->judged ? "null" : j->failed ? "false" : "true");
	if (j->basis) {
		fputs(", \"basis\": ", f);
		mg_json_string(f, j->basis);
	}
	fputs("},\n", f);
}
