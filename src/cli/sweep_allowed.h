/*
 * The sweep's answer in its file (docs/model.md sec. 9.9): per-criterion use columns, the
 * '# criteria:' lines (each limit, SI, with the column it judges), and the '# allowed:' and
 * '# fails:' lines after the rows, found from the rows' text by the core (allowed.c) so that
 * `maglev sweep`, its --resume and `maglev merge` write the same bytes; `sweep --json`.
 */
#ifndef MG_SWEEP_ALLOWED_H
#define MG_SWEEP_ALLOWED_H

#include "criteria.h"
#include "sweep.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

/** The use columns of a sweep of base over ax (each criterion with a limit at its first
 * point whose result the model has, then the governing use): ",use_deck_acc [%],...". */
void mg_sweep_use_header(FILE *f, const struct mg_scene *base, const struct mg_axis *ax,
                         int n_axes);
/** A run's cells of those columns: its use of each in % (%.9g), empty if not judged (a run
 * that did not complete, a criterion with no value); an infinite use is written 1e+09. */
void mg_sweep_use_cells(FILE *f, const struct mg_scene *sc, const struct mg_summary *s);
/** The same cells from a judgement j of a point of sc (a sweep --seeds point's, on its
 * characteristic values: sweep_seeds.c). */
void mg_sweep_use_judged(FILE *f, const struct mg_scene *sc, const struct mg_judgement *j);
/** The '# criteria:' lines of a sweep of base over ax (the limits of its first point, SI). */
void mg_sweep_criteria_lines(FILE *f, const struct mg_scene *base, const struct mg_axis *ax,
                             int n_axes);

/* The rows as read: each run's swept values, outcome and uses (fractions, 1 = 100 %). */
struct mg_sweep_answer {
	int n_runs, n_axes, n_crit;
	int axis_field[2], outcome_field;
	int use_field[MG_CRIT_COUNT];
	enum mg_criterion_id crit[MG_CRIT_COUNT];
	double *x;   /* n_runs x n_axes, SI */
	double *use; /* n_runs x n_crit; NaN: no cell */
	int *state;  /* n_runs: -1 no row yet, else an index of mg_sweep_outcomes (0: completed) */
};
extern const char *const mg_sweep_outcomes[4];

/** The columns of header (the CSV's first line) for a sweep of n_axes axes and n_runs runs;
 * false if no memory. */
bool mg_sweep_answer_init(struct mg_sweep_answer *a, const char *header, int n_axes, int n_runs);
/** One row's text, len bytes (no NUL needed), into a. */
void mg_sweep_answer_row(struct mg_sweep_answer *a, const char *text, size_t len);
/** Every run has its row. */
bool mg_sweep_answer_whole(const struct mg_sweep_answer *a);
/** The '# allowed:' and '# fails:' lines (M-9.9), of a whole sweep with a use column: one
 * allowed line per value of the other key of a two-key sweep; the allowed is of the speed if one
 * key is run.speed, else of the last (fast) key. */
void mg_sweep_answer_write(FILE *f, const struct mg_sweep_answer *a, const struct mg_axis *ax,
                           int n_axes);
/** `sweep --json FILE`: the axes, limits, allowed values, bands and each point's uses;
 * false with the reason in err. */
bool mg_sweep_answer_json(const char *path, const struct mg_sweep_answer *a,
                          const struct mg_axis *ax, int n_axes, const struct mg_scene *base,
                          char *err, size_t errlen);
void mg_sweep_answer_free(struct mg_sweep_answer *a);

#endif
