/* maglev run --seeds N: one scene on N random rails, its results as statistics (M-9.8). */
#ifndef MG_SEEDS_H
#define MG_SEEDS_H

#include "output.h"
#include "pool.h"
#include "scene_find.h" /* struct mg_scene_args */

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

/* The rails an ensemble may have: two for a standard deviation, and a bound on the time. */
#define MG_SEEDS_MIN 2
#define MG_SEEDS_MAX 100000

/* What run --seeds was asked. */
struct mg_seeds_run {
	const struct mg_scene_args *args; /* the scene's path and overrides (the CSV's footer) */
	int n;                            /* rails: seeds s .. s + n - 1 */
	int jobs;                         /* threads, 0: one per core */
	int every;                        /* the CSV's rows: every Nth step (and the last) */
	bool quiet;                       /* no text on stdout */
	bool strict;                      /* a failed criterion exits MG_EXIT_CRITERIA */
	struct mg_out *csv, *json;        /* open (f non-NULL) or not asked */
};

/** Reads --seeds' value for command cmd into *n: a whole number MG_SEEDS_MIN..MG_SEEDS_MAX;
 * false with "maglev CMD: --seeds: ..." on stderr if it is not. */
bool mg_seeds_parse(const char *cmd, const char *text, int *n);
/** Whether scene sc's rail is one sample of many (irregularity on, profile psd); if not,
 * false with "maglev CMD: --seeds: ..." on stderr saying why. */
bool mg_seeds_random(const char *cmd, const struct mg_scene *sc);
/** The first and last seed of n rails of sc as text: "2009 to 2028". */
void mg_seeds_range(const struct mg_scene *sc, int n, char *buf, size_t len);

/**
 * Runs scene sc (checked, random rail) on o->n rails, irregularity.seed s, s + 1, ...,
 * on the worker pool, and reports each result's statistics (text, JSON, the CSV's
 * ensemble mean and sd per step) and the verdict on the characteristic values.  Closes
 * (commits or removes) o's outputs.  Returns the exit code.
 */
int mg_run_seeds(const struct mg_seeds_run *o, const struct mg_scene *sc);

/* ---- sweep --seeds N (sweep_seeds.c): each point's row as statistics over its N rails,
 * the point's runs spread over the pool like any others ---- */

/** The header's result columns of a sweep --seeds (in place of mg_sweep_result_header):
 * ",rails_completed,rails_failing" (the rails failing any criterion on their own, M-9.8),
 * then per value column NAME of the plain sweep (mg_sweep_value_columns)
 * NAME_mean, NAME_sd, NAME_max (the smallest for a lower bound) and NAME_char, the
 * characteristic value X_k (M-9.8), each with its SI unit. */
void mg_sweep_seeds_header(FILE *f, const struct mg_scene *sc, int cars);
/** A point's cells of those columns from its n rails' jobs (in seed order; statistics of the
 * rails that completed; a signed peak by its magnitude; an empty cell for none). */
void mg_sweep_seeds_cells(FILE *f, const struct mg_job *jobs, int n, int cars);
/** A point's cells of the use columns (mg_sweep_use_header): the verdict on its n rails'
 * characteristic values (mg_criteria_judge_ensemble, M-9.8), empty if a rail was cut. */
void mg_sweep_seeds_use_cells(FILE *f, const struct mg_job *jobs, int n);
/** The job whose outcome the row gives: the first rail that did not complete, else the
 * first. */
const struct mg_job *mg_sweep_seeds_outcome(const struct mg_job *jobs, int n);
/** The sweep's id of a sweep --seeds n from a plain sweep's id (n rails per point make
 * another sweep: --resume and merge refuse to mix them); the same id for n = 0. */
uint64_t mg_sweep_seeds_id(uint64_t id, int n);

#endif
