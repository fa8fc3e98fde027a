/* maglev sweep --seeds N: each point's row as statistics over N rails (docs/model.md
 * sec. 9.8), the point's N runs spread over the pool like any others. */
#ifndef MG_SWEEP_SEEDS_H
#define MG_SWEEP_SEEDS_H

#include "pool.h"

#include <stdint.h>
#include <stdio.h>

/** The header's result columns of a sweep --seeds (in place of mg_sweep_result_header):
 * ",rails_completed", then per value column NAME of the plain sweep (mg_sweep_value_columns)
 * NAME_mean, NAME_sd, NAME_max (the smallest for a lower bound) and NAME_char, the
 * characteristic value X_k (M-9.8), each with its SI unit. */
void mg_sweep_seeds_header(FILE *f, const struct mg_scene *sc, int cars);
/** A point's cells of those columns from its n rails' jobs (in seed order; statistics of the
 * rails that completed; a signed peak by its magnitude; an empty cell for none). */
void mg_sweep_seeds_cells(FILE *f, const struct mg_job *jobs, int n, int cars);
/** The job whose outcome the row gives: the first rail that did not complete, else the
 * first. */
const struct mg_job *mg_sweep_seeds_outcome(const struct mg_job *jobs, int n);
/** The sweep's id of a sweep --seeds n from a plain sweep's id (n rails per point make
 * another sweep: --resume and merge refuse to mix them); the same id for n = 0. */
uint64_t mg_sweep_seeds_id(uint64_t id, int n);

#endif
