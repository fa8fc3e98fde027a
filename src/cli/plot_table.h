/*
 * The CSV that maglev plot reads: `maglev run --csv` (time histories) or
 * `maglev sweep` (a row a run, the swept keys first, the reference speeds
 * in `# reference` lines), and what each column is for a reader: the
 * quantity's name, its display unit (the explorer's: gaps in mm, speeds in
 * km/h) and the factor from the CSV's SI value to it.
 */
#ifndef MG_PLOT_TABLE_H
#define MG_PLOT_TABLE_H

#include <stdbool.h>
#include <stddef.h>

#define MAX_COLS 4096
#define MAX_REFS 64

struct table {
	int n_cols, n_rows;
	char *names[MAX_COLS]; /* header cells, "t [s]" */
	double *cells;         /* n_rows x n_cols, NAN where not a number */
	bool sweep;
	int n_swept;                 /* sweep: swept columns after "run" */
	bool *completed;             /* sweep: per row, the run reached its end (outcome) */
	int n_early;                 /* sweep: rows whose run ended early (contact, lost, ...) */
	char ref_kind[MAX_REFS][64]; /* "span f1", "magnets f1", "frame heave" */
	char ref_code[MAX_REFS][4];  /* "S", "M", "FH": the same family the same in every figure */
	int ref_order[MAX_REFS];     /* i */
	double ref_hz[MAX_REFS], ref_ms[MAX_REFS];
	int n_refs;
	char scene[128];   /* the scene's name from "# maglev ... scene=PATH" (no folder, no
	                      .scene), "" if the file has none */
	char sets[256];    /* its run's --set overrides, "run.speed=300km/h, ...", or "" */
	char outcome[300]; /* a run's "# outcome: " line when it did not complete, else "" */
	char answer[MAX_REFS][320]; /* a sweep's '# criteria:' and '# fails:' lines (M-9.9) */
	int n_answer;
	double outcome_t; /* its "at t = T s", NAN if none */
};

/** Reads path whole; false after saying why ("maglev plot: PATH:LINE: ..."). */
bool table_read(const char *path, struct table *t);
void table_free(struct table *t);

/** Column index by name: the whole header cell, or its name before " [unit]"; -1 if none. */
int table_column(const struct table *t, const char *name);

/** The NAME_sd column beside column c when c is a NAME_mean (maglev run or sweep --seeds:
 * an ensemble's mean and standard deviation, docs/model.md sec. 9.8); -1 if none. */
int table_band(const struct table *t, int c);

/* What a column is, for an axis or a legend. */
struct column_info {
	char name[96];      /* the CSV's name without the unit: "gap_3" */
	char quantity[160]; /* for a reader: "gap of magnet 3", "car body acceleration, peak" */
	char family[160];   /* the same without which one: "gap" (a panel of all gaps) */
	bool by_magnitude;  /* a sweep's peak taken by magnitude: shown as one by default */
	char unit[32];      /* display unit, "" for a pure number */
	double scale;       /* display value = CSV value * scale */
};
/**
 * Describes header cell h ("gap_3 [m]") from the channel and parameter
 * tables, and with sweep, a sweep's peak columns ("body_acc" is then the
 * run's peak, not the channel).
 */
void column_describe(const char *h, bool sweep, struct column_info *out);

/** What a unit measures, for an axis shared by several quantities ("acceleration"). */
const char *unit_quantity(const char *unit);

#endif
