/*
 * Many whole runs on all cores: the worker pool of the sweep, the study and
 * the explorer's speed sweep.  No I/O: progress goes to a callback, which
 * the command line draws as a bar and the explorer as its sweep view.
 */
#ifndef MG_POOL_H
#define MG_POOL_H

#include "mg.h"

#include <signal.h>
#include <stdatomic.h>
#include <stdbool.h>

struct mg_job {
	struct mg_scene scene; /* in: a checked scene */
	struct mg_summary sum; /* out */
	enum mg_status status; /* out: mg_run()'s */
	atomic_bool done;      /* out: ran to its own end (not interrupted) */
	atomic_bool over;      /* out: the pool is through with it (done, or stopped) */
	mg_step_fn step;       /* in, may be NULL: called after every step, on the worker's
	                          thread, as mg_run's fn (false stops this run) */
	void *step_user;       /* in: step's user */
};

/* How far a pool has got: the runs that ran to their end (a stopped one is not). */
struct mg_pool_progress {
	int done, total;
	double elapsed; /* s since the pool started */
	bool last;      /* the pool is over: this is the final call */
};

/* Called on the calling thread about every MG_POOL_TICK s while the pool runs, and once after. */
typedef void (*mg_pool_tick_fn)(const struct mg_pool_progress *progress, void *user);
#define MG_POOL_TICK 0.1         /* s */
#define MG_POOL_MAX_THREADS 1024 /* as many as --jobs takes */

/**
 * Runs jobs[order[i]] for i < n (order NULL: 0..n-1) on `threads` threads
 * (0: one per core), calling tick (may be NULL) as it goes: a sweep writes
 * its finished rows and draws its bar there.  Stops taking new jobs, and
 * stops running ones (their set-up too), when *stop becomes non-zero (a
 * signal handler's flag, may be NULL).  Runs of the same rail share one
 * table.  Returns the number of threads used.
 */
int mg_pool_run(struct mg_job *jobs, const int *order, int n, int threads,
                const volatile sig_atomic_t *stop, mg_pool_tick_fn tick, void *user);
/** The threads mg_pool_run() uses for n jobs when asked for threads (0: one per core). */
int mg_pool_threads(int threads, int n);

#endif
