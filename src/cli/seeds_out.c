/* maglev run --seeds: the ensemble's text, JSON and CSV (docs/model.md sec. 9.8). */
#include "seeds_out.h"

#include "cli.h"
#include "json.h"
#include "output.h"
#include "run_verdict.h"
#include "scene_io.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define KN_SOURCE                                                                                  \
	"EN 1990:2002 Annex D, D7.2, Table D1 (V_X unknown): k_n = t_0.95,n-1 sqrt(1 + 1/n), "     \
	"the 5 % fractile of a prediction from n samples"

/* How a result's governing value is taken over a run and its instances. */
static const char *taken(const struct mg_result *r)
{
	switch (r->take) {
	case MG_TAKE_MAX: return "max";
	case MG_TAKE_MIN: return "min";
	case MG_TAKE_ABS: return "max |.|";
	case MG_TAKE_RMS: return "rms";
	case MG_TAKE_RATING: return "index";
	}
	return "";
}

/* A value in r's show unit, "-" for none. */
static void cell(const struct mg_result *r, double si, char *buf, size_t len)
{
	if (isfinite(si))
		snprintf(buf, len, "%.*f", r->digits, si * r->scale + 0.0);
	else
		snprintf(buf, len, "-");
}

static void text_outcomes(const struct mg_seeds_run *o, const struct mg_scene *sc,
                          const struct mg_seeds_result *res)
{
	for (int k = 0; k < o->n; k++)
		if (res->events[k].status != MG_OK) {
			printf("  seed %" PRIu64 ": ", sc->irregularity.seed + (uint64_t)k);
			mg_print_outcome(stdout, &res->events[k]);
		}
}

/* Per criterion with a limit, the rails failing it on their own and their seeds (M-9.8). */
static void print_failing(const struct mg_seeds_run *o, const struct mg_scene *sc,
                          const struct mg_seeds_result *res)
{
	bool any = false;
	for (int c = 0; c < MG_CRIT_COUNT; c++) {
		if (!res->jd.v[c].present || isnan(mg_criterion_limit((enum mg_criterion_id)c, sc)))
			continue;
		if (!any)
			printf("  rails failing on their own (each rail's value against the limit; "
			       "the "
			       "verdict above is on X_k):\n");
		any = true;
		const char *key = mg_criteria[c].key, *dot = strchr(key, '.');
		printf("    %-17s %d of %d rails", dot ? dot + 1 : key, res->failing[c], o->n);
		for (int i = 0; i < res->failing[c] && i < MG_SEEDS_LISTED; i++)
			printf("%s%" PRIu64, i ? ", " : ": seeds ",
			       sc->irregularity.seed + (uint64_t)res->failing_seed[c][i]);
		if (res->failing[c] > MG_SEEDS_LISTED)
			printf(" and %d more", res->failing[c] - MG_SEEDS_LISTED);
		putchar('\n');
	}
}

static void print_text(const struct mg_seeds_run *o, const struct mg_scene *sc,
                       const struct mg_seeds_result *res)
{
	char range[64];
	mg_seeds_range(sc, o->n, range, sizeof range);
	printf("scene      %s\n", o->args->path);
	printf("rails      %d: irregularity.seed %s (M-4.3), %d completed\n", o->n, range,
	       res->completed);
	printf("wall       %.2f s on %d thread%s\n", res->wall, res->threads,
	       res->threads == 1 ? "" : "s");
	text_outcomes(o, sc, res);
	printf("\n  statistics over the rails (docs/model.md sec. 9.8): each result's governing\n"
	       "  value on each rail (the worst car, span or support), then over the completed\n"
	       "  rails its mean m, sample standard deviation s (n - 1), the largest (min: the\n"
	       "  smallest, a lower bound) and X_k = m + k_n s (m - k_n s for a lower bound)\n");
	if (res->completed >= MG_STATS_MIN_N)
		printf("  k_n = %.4f for n = %d: %s\n", res->k_n, res->completed, KN_SOURCE);
	else
		printf("  no X_k for n = %d: EN 1990 Table D1 starts at n = %d%s\n", res->completed,
		       MG_STATS_MIN_N, res->first_failed < 0 ? "; judged on the largest" : "");
	printf("  %-48s %-8s %-7s %11s %11s %11s %11s\n", "result", "taken", "unit", "mean", "sd",
	       "largest", "X_k");
	for (int r = 0; r < MG_RES_COUNT; r++) {
		const struct mg_result *x = &mg_results[r];
		const struct mg_stat *s = &res->stat[r];
		if (!res->present[r])
			continue;
		char m[32], sd[32], w[32], ch[32];
		cell(x, s->mean, m, sizeof m);
		cell(x, s->sd, sd, sizeof sd);
		cell(x, s->worst, w, sizeof w);
		cell(x, s->characteristic, ch, sizeof ch);
		printf("  %-48.48s %-8s %-7s %11s %11s %11s %11s\n", x->label, taken(x),
		       strcmp(x->show_unit, "1") ? x->show_unit : "", m, sd, w, ch);
	}
	mg_run_print_verdict(sc, &res->jd);
	print_failing(o, sc, res);
	if (!res->jd.judged) /* mg_run_print_verdict said none */
		printf("  (a rail did not complete: the first such rail's outcome is the exit "
		       "status)\n");
}

/* ---- JSON ---- */

static void json_stat(FILE *f, const struct mg_stat *s)
{
	mg_json_int(f, "n", s->n, true);
	mg_json_field(f, "mean", s->mean, false);
	mg_json_field(f, "sd", s->sd, false);
	mg_json_field(f, "max", s->worst, false);
	mg_json_field(f, "characteristic", s->characteristic, false);
}

/* "rails_failing": per criterion with a limit, how many rails fail it on their own and
 * the seeds of the first MG_SEEDS_LISTED of them. */
static void json_failing(FILE *f, const struct mg_seeds_run *o, const struct mg_scene *sc,
                         const struct mg_seeds_result *res)
{
	fputs("  \"rails_failing\": {", f);
	bool first = true;
	for (int c = 0; c < MG_CRIT_COUNT; c++) {
		if (!res->jd.v[c].present || isnan(mg_criterion_limit((enum mg_criterion_id)c, sc)))
			continue;
		const char *key = mg_criteria[c].key, *dot = strchr(key, '.');
		fprintf(f, "%s\"%s\": {\"count\": %d, \"of\": %d, \"seeds\": [", first ? "" : ", ",
		        dot ? dot + 1 : key, res->failing[c], o->n);
		first = false;
		for (int i = 0; i < res->failing[c] && i < MG_SEEDS_LISTED; i++)
			fprintf(f, "%s%" PRIu64, i ? ", " : "",
			        sc->irregularity.seed + (uint64_t)res->failing_seed[c][i]);
		fputs("]}", f);
	}
	fputs("},\n", f);
}

static void write_json(FILE *f, const struct mg_seeds_run *o, const struct mg_scene *sc,
                       const struct mg_seeds_result *res)
{
	uint64_t s0 = sc->irregularity.seed;
	fputs("{\n  \"scene\": ", f);
	mg_json_string(f, o->args->path);
	fprintf(f,
	        ",\n  \"statistics\": {\"seeds\": {\"first\": %" PRIu64 ", \"last\": %" PRIu64
	        ", \"count\": %d, \"completed\": %d}",
	        s0, s0 + (uint64_t)(o->n - 1), o->n, res->completed);
	mg_json_field(f, "k_n", res->k_n, false);
	fputs(", \"k_n_source\": ", f);
	mg_json_string(f, KN_SOURCE);
	fputs(", \"judged_on\": ", f);
	mg_json_string(f, res->completed >= MG_STATS_MIN_N ? "characteristic" : "max");
	fputs(",\n   \"results\": {\n", f);
	bool first = true;
	for (int r = 0; r < MG_RES_COUNT; r++) {
		const struct mg_result *x = &mg_results[r];
		if (!res->present[r])
			continue;
		fprintf(f, "%s    \"%s\": {", first ? "" : ",\n", x->name);
		json_stat(f, &res->stat[r]);
		fprintf(f, ", \"unit\": \"%s\", \"taken\": \"%s\", \"bound\": \"%s\"}", x->si_unit,
		        taken(x), mg_seeds_lower(x) ? "lower" : "upper");
		first = false;
	}
	fputs("\n   }},\n", f);
	mg_run_json_verdict(f, sc, &res->jd);
	json_failing(f, o, sc, res);
	fputs("  \"rails\": [", f);
	for (int k = 0; k < o->n; k++) {
		fprintf(f, "%s{\"seed\": %" PRIu64 ", \"outcome\": \"%s\"}", k ? ", " : "",
		        s0 + (uint64_t)k, mg_outcome_name(res->events[k].status));
	}
	fputs("]\n}\n", f);
}

/* ---- CSV: per step the ensemble's mean and sd of every channel ---- */

static bool plain(const struct mg_channel *ch)
{
	return ch->format == MG_FMT_TIME || ch->format == MG_FMT_POSITION;
}

static void csv_header(FILE *f, const struct mg_scene *sc, const struct mg_seeds_column *cols,
                       int n)
{
	for (int c = 0; c < n; c++) {
		char name[64];
		mg_channel_name(cols[c].ch, sc, cols[c].i, name, sizeof name);
		const char *u = cols[c].ch->si_unit, *sep = c ? "," : "";
		if (plain(cols[c].ch))
			fprintf(f, "%s%s [%s]", sep, name, u);
		else
			fprintf(f, "%s%s_mean [%s],%s_sd [%s]", sep, name, u, name, u);
	}
	fputc('\n', f);
}

static void csv_rows(FILE *f, const struct mg_scene *sc, const struct mg_seeds_column *cols,
                     const struct mg_seeds_history *h)
{
	int t_digits = mg_decimals(sc->run.dt), x_digits = mg_decimals(sc->run.speed * sc->run.dt);
	for (int r = 0; r < h->rows; r++)
		for (int c = 0; c < h->n_cols; c++) {
			size_t k = (size_t)r * (size_t)h->n_cols + (size_t)c;
			const char *sep = c ? "," : "";
			if (cols[c].ch->format == MG_FMT_TIME)
				fprintf(f, "%s%.*f", sep, t_digits, h->t_x[k]);
			else if (cols[c].ch->format == MG_FMT_POSITION)
				fprintf(f, "%s%.*f", sep, x_digits, h->t_x[k] + 0.0);
			else if (h->runs >= 2)
				fprintf(f, "%s%.9g,%.9g", sep, h->mean[k] + 0.0,
				        sqrt(h->m2[k] / (h->runs - 1)));
			else
				fprintf(f, "%s%.9g,", sep, h->mean[k] + 0.0);
			if (c + 1 == h->n_cols)
				fputc('\n', f);
		}
}

static void csv_footer(FILE *f, const struct mg_seeds_run *o, const struct mg_scene *sc,
                       const struct mg_seeds_result *res, const struct mg_seeds_history *h)
{
	char range[64];
	mg_seeds_range(sc, o->n, range, sizeof range);
	fprintf(f, "# maglev %s run --seeds %d scene=", MG_VERSION, o->n);
	mg_comment_text(f, o->args->path);
	for (int i = 0; i < o->args->n_sets; i++) {
		fputs(" set=", f);
		mg_comment_text(f, o->args->sets[i]);
	}
	fprintf(f,
	        "\n# seeds: irregularity.seed %s, %d rails, %d completed: each NAME_mean, NAME_sd "
	        "the mean and sample sd (n - 1) over the %d completed rails at that step "
	        "(docs/model.md sec. 9.8)\n",
	        range, o->n, res->completed, h->runs > 0 ? h->runs : 0);
	fputs("# outcome: ", f); /* the first cut rail's, else completed */
	mg_print_outcome(f, &res->events[res->first_failed < 0 ? 0 : res->first_failed]);
	fputs("# the scene as run, every key (irregularity.seed: the first rail's):\n", f);
	mg_scene_write_listing(f, sc, "# ");
}

static bool write_csv(FILE *f, const struct mg_seeds_run *o, const struct mg_scene *sc,
                      const struct mg_seeds_result *res, const struct mg_seeds_history *h)
{
	int n = mg_seeds_columns(sc, NULL);
	struct mg_seeds_column *cols = malloc((size_t)n * sizeof *cols);
	if (!cols)
		return false;
	mg_seeds_columns(sc, cols);
	csv_header(f, sc, cols, n);
	if (h->rows > 0)
		csv_rows(f, sc, cols, h);
	csv_footer(f, o, sc, res, h);
	free(cols);
	return true;
}

int mg_seeds_report(const struct mg_seeds_run *o, const struct mg_scene *sc,
                    const struct mg_seeds_result *res, const struct mg_seeds_history *h)
{
	int rc = res->first_failed < 0 ? MG_EXIT_OK
	                               : mg_outcome_exit(res->events[res->first_failed].status);
	if (o->strict && rc == MG_EXIT_OK && res->jd.failed) {
		rc = MG_EXIT_CRITERIA;
		mg_run_say_failed(stderr, &res->jd);
	}
	if (!o->quiet)
		print_text(o, sc, res);
	else if (res->first_failed >= 0) {
		fprintf(stderr, "maglev run: --seeds: seed %" PRIu64 ": ",
		        sc->irregularity.seed + (uint64_t)res->first_failed);
		mg_print_outcome(stderr, &res->events[res->first_failed]);
	}
	char err[512];
	if (o->csv->f && !write_csv(o->csv->f, o, sc, res, h)) {
		fprintf(stderr, "maglev run: --seeds: out of memory; the CSV is not written\n");
		mg_out_close(o->csv, false, err, sizeof err);
		rc = MG_EXIT_IO;
	}
	if (o->csv->f && !mg_out_close(o->csv, true, err, sizeof err)) {
		fprintf(stderr, "maglev run: %s\n", err);
		rc = MG_EXIT_IO;
	}
	if (o->json->f) {
		write_json(o->json->f, o, sc, res);
		if (!mg_out_close(o->json, true, err, sizeof err)) {
			fprintf(stderr, "maglev run: %s\n", err);
			rc = MG_EXIT_IO;
		}
	}
	return rc;
}
