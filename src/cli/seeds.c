/*
 * maglev run --seeds N (docs/model.md sec. 9.8): the scene on N random rails, seeds
 * s .. s + N - 1, run on the worker pool in blocks of a fixed size and gathered in seed
 * order, so that the numbers are the same to the bit whatever --jobs is.  Each result's
 * governing value of each rail (the worst over its cars, spans, supports) gives its
 * statistics over the rails; each criterion is judged on its characteristic value; the
 * CSV holds per step the ensemble mean and standard deviation of every channel.
 */
#include "seeds.h"

#include "channels.h"
#include "cli.h"
#include "criteria.h"
#include "json.h"
#include "pool.h"
#include "results.h"
#include "run_verdict.h"
#include "scene_io.h"
#include "seeds_out.h"
#include "stats.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Runs handed to the pool at once: fixed, so that the gathering order never depends on
 * --jobs, and small, so that the histories of a block (the CSV's) stay in memory. */
enum { BLOCK = 16 };

bool mg_seeds_parse(const char *cmd, const char *text, int *n)
{
	char *end;
	long v = strtol(text, &end, 10);
	if (*end || end == text || v < MG_SEEDS_MIN || v > MG_SEEDS_MAX) {
		fprintf(stderr,
		        "maglev %s: --seeds: must be a whole number of rails %d..%d (got %s)\n",
		        cmd, MG_SEEDS_MIN, MG_SEEDS_MAX, text);
		return false;
	}
	*n = (int)v;
	return true;
}

bool mg_seeds_random(const char *cmd, const struct mg_scene *sc)
{
	static const char *const names[] = {"psd", "bump", "step", "file"};
	const struct mg_irregularity *irr = &sc->irregularity;
	if (!irr->enabled) {
		fprintf(stderr,
		        "maglev %s: --seeds: the scene has no rail irregularity "
		        "(irregularity.enabled = false): every seed gives the same run; "
		        "statistics need irregularity.profile = psd\n",
		        cmd);
		return false;
	}
	if (irr->profile != MG_IRR_PSD) {
		fprintf(stderr,
		        "maglev %s: --seeds: irregularity.profile = %s is not random: every seed "
		        "gives the same rail; statistics need irregularity.profile = psd (M-4.3)\n",
		        cmd, names[irr->profile]);
		return false;
	}
	return true;
}

void mg_seeds_range(const struct mg_scene *sc, int n, char *buf, size_t len)
{
	uint64_t s = sc->irregularity.seed;
	snprintf(buf, len, "%" PRIu64 " to %" PRIu64, s, s + (uint64_t)(n - 1));
}

/* ---- the CSV's columns and each run's rows ---- */

int mg_seeds_columns(const struct mg_scene *sc, struct mg_seeds_column *cols)
{
	int n = 0;
	for (int g = 0; g < MG_CHANNEL_GROUPS; g++) {
		int count = mg_channel_group_count(sc, mg_channel_groups[g]);
		for (int i = 0; i < count; i++)
			for (int c = 0; c < MG_CH_COUNT; c++) {
				const struct mg_channel *ch = &mg_channels[c];
				if (ch->per != mg_channel_groups[g] || !(ch->flags & MG_CH_CSV) ||
				    !mg_channel_present(ch, sc))
					continue;
				if (cols)
					cols[n] = (struct mg_seeds_column){ch, i};
				n++;
			}
	}
	return n;
}

/* One run's rows, recorded on its worker's thread (struct mg_job step). */
struct history {
	const struct mg_seeds_column *cols;
	int n_cols;
	double *v; /* rows x n_cols, SI */
	int cap, rows;
	int every, step;
};

static bool record(const struct mg_sim *sim, void *user)
{
	struct history *h = user;
	bool last = mg_sim_done(sim) || mg_sim_event(sim)->status != MG_OK;
	if ((h->step % h->every == 0 || last) && h->rows < h->cap) {
		double *row = h->v + (size_t)h->rows * (size_t)h->n_cols;
		for (int c = 0; c < h->n_cols; c++)
			row[c] = mg_channel_value(h->cols[c].ch->id, sim, h->cols[c].i);
		h->rows++;
	}
	h->step++;
	return true;
}

/* ---- each rail's values ---- */

/* A result the statistics leave out: a position along a girder is where, not how much. */
static bool counted(const struct mg_result *r, const struct mg_scene *sc)
{
	size_t n = strlen(r->name);
	return mg_result_present(r, sc) && !(n > 2 && strcmp(r->name + n - 2, "_x") == 0);
}

bool mg_seeds_lower(const struct mg_result *r)
{
	return r->take == MG_TAKE_MIN;
}

/* Result r's governing value in one run: the worst over its instances (the smallest of a
 * lower bound, the largest magnitude of a signed peak, else the largest); NaN for none. */
static double governing(const struct mg_result *r, const struct mg_scene *sc,
                        const struct mg_summary *sum)
{
	double worst = NAN;
	int n = mg_result_count(r, sc);
	for (int i = 0; i < n; i++) {
		double x = mg_result_value(r->id, sc, sum, i, NULL);
		x = r->take == MG_TAKE_ABS ? fabs(x) : x;
		if (!isnan(x) && (isnan(worst) || (mg_seeds_lower(r) ? x < worst : x > worst)))
			worst = x;
	}
	return worst;
}

/* What the ensemble keeps of one rail. */
struct rail {
	enum mg_status status;
	struct mg_event event;
	double result[MG_RES_COUNT];   /* governing values, SI; NaN: absent or none */
	double verdict[MG_CRIT_COUNT]; /* each criterion's governing value in its sense */
};

/* How a rail's run ended: completed, or a physical outcome (contact, lost, diverged). */
static enum mg_status outcome(const struct mg_job *j)
{
	return j->sum.event.status;
}

static void keep_rail(const struct mg_scene *sc, const struct mg_job *j, struct rail *out)
{
	out->status = outcome(j);
	out->event = j->sum.event;
	for (int r = 0; r < MG_RES_COUNT; r++)
		out->result[r] = counted(&mg_results[r], sc) && outcome(j) == MG_OK
		                     ? governing(&mg_results[r], &j->scene, &j->sum)
		                     : NAN;
	mg_criteria_values(&j->scene, &j->sum, out->verdict);
}

/* ---- the ensemble's history: mean and sd per cell, gathered in seed order ---- */

static bool fold(struct mg_seeds_history *e, const struct history *h)
{
	size_t cells = (size_t)h->rows * (size_t)h->n_cols;
	if (e->rows < 0) {
		e->rows = h->rows;
		e->mean = calloc(cells ? cells : 1, sizeof *e->mean);
		e->m2 = calloc(cells ? cells : 1, sizeof *e->m2);
		e->t_x = malloc((cells ? cells : 1) * sizeof *e->t_x);
		if (!e->mean || !e->m2 || !e->t_x)
			return false;
		memcpy(e->t_x, h->v, cells * sizeof *h->v);
	}
	if (h->rows != e->rows) /* a completed run has every step: cannot differ */
		return false;
	e->runs++;
	for (size_t k = 0; k < cells; k++) {
		double x = h->v[k], d = x - e->mean[k];
		e->mean[k] += d / e->runs;
		e->m2[k] += d * (x - e->mean[k]);
	}
	return true;
}

static void history_finish(struct mg_seeds_history *e)
{
	free(e->mean);
	free(e->m2);
	free(e->t_x);
}

/* ---- running the rails ---- */

struct block {
	struct mg_job *jobs;
	struct history hist[BLOCK];
	struct mg_seeds_column *cols;
	int n_cols;
};

static bool block_init(struct block *b, const struct mg_scene *sc, int every, bool csv)
{
	memset(b, 0, sizeof *b);
	b->jobs = calloc(BLOCK, sizeof *b->jobs);
	if (!b->jobs)
		return false;
	if (!csv)
		return true;
	b->n_cols = mg_seeds_columns(sc, NULL);
	b->cols = malloc((size_t)b->n_cols * sizeof *b->cols);
	if (!b->cols)
		return false;
	mg_seeds_columns(sc, b->cols);
	struct mg_derived d;
	mg_derive(sc, &d);
	int cap = d.n_steps / every + 3; /* step 0, every Nth, the last */
	for (int i = 0; i < BLOCK; i++) {
		b->hist[i] = (struct history){
		    .cols = b->cols, .n_cols = b->n_cols, .cap = cap, .every = every};
		b->hist[i].v = malloc((size_t)cap * (size_t)b->n_cols * sizeof(double));
		if (!b->hist[i].v)
			return false;
	}
	return true;
}

static void block_finish(struct block *b)
{
	for (int i = 0; i < BLOCK; i++)
		free(b->hist[i].v);
	free(b->cols);
	free(b->jobs);
}

/* Runs rails first .. first + m - 1 of the ensemble; false if interrupted. */
static bool run_block(struct block *b, const struct mg_scene *sc, int first, int m,
                      const struct mg_seeds_run *o, int *threads)
{
	for (int i = 0; i < m; i++) {
		struct mg_job *j = &b->jobs[i];
		memset(j, 0, sizeof *j);
		j->scene = *sc;
		j->scene.irregularity.seed = sc->irregularity.seed + (uint64_t)(first + i);
		if (b->cols) {
			b->hist[i].rows = b->hist[i].step = 0;
			j->step = record;
			j->step_user = &b->hist[i];
		}
	}
	int used = mg_pool_run(b->jobs, NULL, m, o->jobs, &mg_interrupted, NULL, NULL);
	*threads = used > *threads ? used : *threads;
	return !mg_interrupted;
}

/* Every rail run, kept in seed order; an exit code (MG_EXIT_OK to go on). */
static int run_rails(const struct mg_seeds_run *o, const struct mg_scene *sc, struct rail *rails,
                     struct mg_seeds_history *e, int *threads)
{
	struct block b;
	int rc = MG_EXIT_OK;
	if (!block_init(&b, sc, o->every, o->csv->f != NULL)) {
		fprintf(stderr, "maglev run: --seeds: out of memory\n");
		rc = MG_EXIT_IO;
	}
	for (int first = 0; rc == MG_EXIT_OK && first < o->n; first += BLOCK) {
		int m = o->n - first < BLOCK ? o->n - first : BLOCK;
		if (!run_block(&b, sc, first, m, o, threads)) {
			rc = MG_EXIT_INTERRUPTED;
			break;
		}
		for (int i = 0; i < m && rc == MG_EXIT_OK; i++) {
			const struct mg_job *j = &b.jobs[i];
			if (j->status != MG_OK) { /* not an outcome: the run could not be made */
				fprintf(stderr, "maglev run: seed %" PRIu64 ": %s\n",
				        j->scene.irregularity.seed, mg_status_str(j->status));
				rc = MG_EXIT_IO;
				break;
			}
			keep_rail(sc, j, &rails[first + i]);
			if (b.cols && outcome(j) == MG_OK && !fold(e, &b.hist[i])) {
				fprintf(stderr,
				        "maglev run: --seeds: seed %" PRIu64
				        ": out of memory, or its rows are not the first "
				        "rail's\n",
				        j->scene.irregularity.seed);
				rc = MG_EXIT_IO;
			}
		}
	}
	block_finish(&b);
	return rc;
}

/* ---- the statistics ---- */

static void statistics(const struct mg_seeds_run *o, const struct mg_scene *sc,
                       const struct rail *rails, struct mg_seeds_result *res)
{
	double *x = malloc((size_t)o->n * sizeof *x);
	for (int r = 0; r < MG_RES_COUNT && x; r++) {
		for (int k = 0; k < o->n; k++)
			x[k] = rails[k].result[r];
		res->present[r] = counted(&mg_results[r], sc);
		mg_stat_of(x, o->n, mg_seeds_lower(&mg_results[r]), &res->stat[r]);
	}
	free(x);
	double *values = malloc((size_t)o->n * MG_CRIT_COUNT * sizeof *values);
	for (int k = 0; values && k < o->n; k++)
		for (int c = 0; c < MG_CRIT_COUNT; c++)
			values[(size_t)k * MG_CRIT_COUNT + c] = rails[k].verdict[c];
	res->completed = 0;
	res->first_failed = -1;
	for (int k = 0; k < o->n; k++)
		if (rails[k].status == MG_OK)
			res->completed++;
		else if (res->first_failed < 0)
			res->first_failed = k;
	res->k_n = mg_stats_kn(res->completed);
	if (values)
		mg_criteria_judge_ensemble(sc, values, o->n, res->crit, res->basis,
		                           sizeof res->basis, &res->jd);
	for (int c = 0; values && c < MG_CRIT_COUNT; c++)
		res->failing[c] = mg_criteria_rails_failing(sc, values, o->n, c,
		                                            res->failing_seed[c], MG_SEEDS_LISTED);
	free(values);
	res->jd.judged = res->first_failed < 0; /* a cut rail: its outcome is the result */
}

int mg_run_seeds(const struct mg_seeds_run *o, const struct mg_scene *sc)
{
	struct rail *rails = calloc((size_t)o->n, sizeof *rails);
	struct mg_seeds_result *res = calloc(1, sizeof *res);
	struct mg_seeds_history e = {.rows = -1};
	struct mg_event *events = calloc((size_t)o->n, sizeof *events);
	int threads = 0;
	double t0 = mg_now_s();
	int rc = rails && res && events ? MG_EXIT_OK : MG_EXIT_IO;
	if (rc != MG_EXIT_OK)
		fprintf(stderr, "maglev run: --seeds: out of memory\n");
	else
		rc = run_rails(o, sc, rails, &e, &threads);
	if (rc == MG_EXIT_OK) {
		e.n_cols = mg_seeds_columns(sc, NULL);
		statistics(o, sc, rails, res);
		for (int k = 0; k < o->n; k++)
			events[k] = rails[k].event;
		res->events = events;
		res->wall = mg_now_s() - t0;
		res->threads = threads;
		rc = mg_seeds_report(o, sc, res, &e);
	} else {
		char err[8];
		mg_out_close(o->csv, false, err, sizeof err);
		mg_out_close(o->json, false, err, sizeof err);
		if (rc == MG_EXIT_INTERRUPTED)
			fprintf(stderr, "maglev run: --seeds: interrupted; no file written\n");
	}
	history_finish(&e);
	free(events);
	free(res);
	free(rails);
	return rc;
}
