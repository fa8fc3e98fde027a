/*
 * What `maglev sweep` and `maglev merge` share: the swept axes, the sweep's
 * identity, and the checksum of its rows (docs/model.md sec. 9.2: the '#'
 * line after the rows).
 */
#ifndef MG_SWEEP_H
#define MG_SWEEP_H

#include "params.h"
#include "results.h"

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#define MG_SWEEP_MAX_RUNS 100000

/* One swept parameter: FROM:TO:STEP in `unit`. */
struct mg_axis {
	const struct mg_param *p;
	double from, to, step; /* in unit */
	char unit[32];
	int n;
};

/**
 * Reads "section.key=FROM:TO:STEP[UNIT]" (UNIT: the key's show unit if
 * left out; it must be a unit of the key's kind).  False with a message on
 * stderr prefixed "maglev CMD:".
 */
bool mg_axis_parse(const char *cmd, const char *spec, struct mg_axis *ax);
/** The i-th value of the axis, in its unit. */
double mg_axis_value(const struct mg_axis *ax, int i);
/** Sets the axis's key in *s to v (in the axis's unit); false with the reason in why. */
bool mg_axis_set(struct mg_scene *s, const struct mg_axis *ax, double v, char *why, size_t len);
/** The spec as the '#' line writes it: "run.speed=100:700:10_km/h". */
void mg_axis_spec(const struct mg_axis *ax, char *buf, size_t len);

/** The analytic resonance speeds of scene s inside [lo, hi] m/s as "# reference" lines
 * (docs/model.md sec. 9.2), which plot draws: a sweep's after its rows, the study's too. */
void mg_sweep_reference_lines(FILE *f, const struct mg_scene *s, double lo, double hi);
/** The reference speeds of a guideway mode (sec. 9.2) that lie between two of the swept
 * speed axis's points farther apart than the mode's half-power width 2 zeta v (M-9.9), as
 * text in buf ("374.95 km/h (magnet passing = span f3, i = 2; ...)"): how many (0: none,
 * no speed axis, or a run.accel that sweeps the speed within each run). */
int mg_sweep_coarse_refs(const struct mg_scene *s, const struct mg_axis *ax, int n_axes, char *buf,
                         size_t len);

/** FNV-1a 64 of n bytes, continuing from h (start: MG_FNV_START). */
#define MG_FNV_START 0xcbf29ce484222325ull
uint64_t mg_fnv1a(uint64_t h, const void *data, size_t n);

/**
 * The sweep's identity: a hash of the resolved base scene (every key, after
 * the overrides), the axes and the number of runs.  Two shards of one sweep
 * have it equal whatever path named the scene; an edited scene changes it.
 */
uint64_t mg_sweep_id(const struct mg_scene *base, const struct mg_axis *ax, int n_axes);
/** A hash of the resolved base scene alone (every key, after the overrides): params=. */
uint64_t mg_sweep_params(const struct mg_scene *base);

/*
 * The note after a sweep (docs/model.md sec. 9.2): a swept key that changes none of the
 * accelerations, comfort and deck results (mg_result_is_response) by more than
 * MG_NOTE_SHARE relative across its points, and whether it retunes the auto gains.
 */
#define MG_NOTE_MAX_COLS 512
struct mg_sweep_note {
	int n_cols, n_runs;
	int field[MG_NOTE_MAX_COLS];     /* the watched columns' fields in a row */
	char name[MG_NOTE_MAX_COLS][96]; /* and names */
	double *v;                       /* n_runs x n_cols; NaN: no row (yet) */
};
/** The watched columns of header (the CSV's first line); false if none or no memory. */
bool mg_sweep_note_init(struct mg_sweep_note *n, const char *header, int n_runs);
/** A row of the sweep, len bytes of text (its first field the run's index; no NUL needed
 * after it: a kept row is a slice of the file read) into the note's values. */
void mg_sweep_note_row(struct mg_sweep_note *n, const char *text, size_t len);
/** The flat axes into out[0..n_axes): how many.  base: the sweep's (its gains held if
 * --hold-gains); held: the scene before they were held, or NULL. */
int mg_sweep_note_find(const struct mg_sweep_note *n, const struct mg_axis *ax, int n_axes,
                       const struct mg_scene *base, const struct mg_scene *held,
                       struct mg_note_line *out);
void mg_sweep_note_free(struct mg_sweep_note *n);

#endif
