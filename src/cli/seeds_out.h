/* maglev run --seeds: what the ensemble gives (seeds.c) and its text, JSON and CSV. */
#ifndef MG_SEEDS_OUT_H
#define MG_SEEDS_OUT_H

#include "channels.h"
#include "criteria.h"
#include "results.h"
#include "seeds.h"
#include "stats.h"

/* One column of the run CSV: a channel of one instance (car, magnet, span). */
struct mg_seeds_column {
	const struct mg_channel *ch;
	int i;
};

/** The run CSV's columns of scene sc (cmd_run.c's order) into cols (NULL: count only);
 * how many. */
int mg_seeds_columns(const struct mg_scene *sc, struct mg_seeds_column *cols);
/** Whether result r is a lower bound (its worst the smallest: gap_min). */
bool mg_seeds_lower(const struct mg_result *r);

/* The ensemble's statistics over the completed rails. */
#define MG_SEEDS_LISTED 10 /* failing rails named per criterion: the first ten */

struct mg_seeds_result {
	bool present[MG_RES_COUNT];         /* a result of the statistics (present, not a place) */
	struct mg_stat stat[MG_RES_COUNT];  /* of each result's governing value, SI */
	struct mg_stat crit[MG_CRIT_COUNT]; /* of each criterion's governing value, its sense */
	const struct mg_event *events;      /* each rail's outcome, in seed order (o->n) */
	int completed;                      /* rails that ran to their end */
	int first_failed;                   /* the first rail that did not (-1: none) */
	double k_n;                         /* mg_stats_kn(completed) */
	char basis[160];                    /* what the verdict judges */
	struct mg_judgement jd;             /* on the characteristic (or the largest) values */
	int failing[MG_CRIT_COUNT];         /* rails failing each criterion on their own (M-9.8) */
	int failing_seed[MG_CRIT_COUNT][MG_SEEDS_LISTED]; /* the first of them, 0-based rails */
	double wall;                                      /* s */
	int threads;
};

/* The ensemble's history: per CSV row and column the mean and sum of squared deviations
 * over the completed rails (Welford, in seed order). */
struct mg_seeds_history {
	int n_cols, rows; /* rows -1: no run completed (or no CSV asked) */
	int runs;
	double *mean, *m2; /* rows x n_cols, SI */
	double *t_x;       /* the first completed run's cells: its t and x_front columns */
};

/** The text (unless o->quiet), the JSON and the CSV of an ensemble; commits or removes
 * the outputs; the exit code (the first cut rail's outcome's, 6 for --strict's fail). */
int mg_seeds_report(const struct mg_seeds_run *o, const struct mg_scene *sc,
                    const struct mg_seeds_result *res, const struct mg_seeds_history *h);

#endif
