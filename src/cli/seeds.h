/* maglev run --seeds N: one scene on N random rails, its results as statistics (M-9.8). */
#ifndef MG_SEEDS_H
#define MG_SEEDS_H

#include "output.h"
#include "scene_find.h" /* struct mg_scene_args */

#include <stdbool.h>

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

#endif
