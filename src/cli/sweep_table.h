/*
 * maglev sweep on a terminal (no --csv): a table a person reads, row by row as the runs
 * finish, instead of the CSV (sweep_table.c).  Piped, or with --csv, the CSV as ever.
 */
#ifndef MG_SWEEP_TABLE_H
#define MG_SWEEP_TABLE_H

#include "criteria.h"
#include "pool.h"
#include "results.h"
#include "sweep.h"

#include <stdbool.h>
#include <stdio.h>

#define MG_TABLE_WIDTH 80 /* the whole line fits */
#define MG_TABLE_MAX_PEAKS 6

struct mg_sweep_table {
	FILE *f;
	const struct mg_axis *ax;
	int n_axes;
	int n_peaks;
	enum mg_result_id peak[MG_TABLE_MAX_PEAKS]; /* the results shown, in this order */
	int width[MG_TABLE_MAX_PEAKS];              /* their columns */
	int crit_width;                             /* the governing criterion's column */
	bool bar;  /* a progress bar is drawn on the same terminal: clear its line first */
	int seeds; /* --seeds N: a row is a point's N rails, its values their X_k (0: one run) */
	int rows;
};

/** Whether sweep writes the table: no --csv given and standard output a terminal. */
bool mg_sweep_table_wanted(const char *csv_path);
/** Chooses the columns for base scene (the results it has, as many as fit 80 columns) and
 * writes the header: what is swept, the column names and their display units.  scene_path:
 * as given; n_runs of the whole grid; seeds: --seeds N's N (its rows mg_sweep_table_rails),
 * 0 for one run a point. */
void mg_sweep_table_start(struct mg_sweep_table *t, FILE *f, const struct mg_axis *ax, int n_axes,
                          const struct mg_scene *base, const char *scene_path, int n_runs,
                          int seeds, bool bar);
/** One finished run (index in the grid, its scene and summary) as a line. */
void mg_sweep_table_row(struct mg_sweep_table *t, int index, const struct mg_scene *sc,
                        const struct mg_summary *s);
/** One finished point of a sweep --seeds: its n rails' jobs (seed order) as a line, each
 * peak and the verdict on the characteristic values X_k (M-9.8; the worst below 3 rails),
 * the outcome the first cut rail's. */
void mg_sweep_table_rails(struct mg_sweep_table *t, const struct mg_job *jobs, int n);
/** The lines after the rows: how many, what the use is, and how to get the CSV (csv_columns:
 * its width). */
struct mg_sweep_answer;
/** ... and, answer non-NULL and whole, the sweep's answer (M-9.9): the allowed value and
 * the failing bands, the CSV's '# allowed:' and '# fails:' lines without their '# '. */
void mg_sweep_table_end(struct mg_sweep_table *t, int csv_columns,
                        const struct mg_sweep_answer *answer);

#endif
