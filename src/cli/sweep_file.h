/*
 * The layout of a sweep's CSV file, shared by `maglev sweep`, its --resume
 * and `maglev merge` (README "Sweep files"):
 *
 *   line 1   the header: the columns by name, the last one "check"
 *   line 2   the identity: "# maglev sweep runs=N shard=K/N id=H params=H
 *            over=SPEC [over=SPEC] scene=PATH [set=K=V ...]"
 *   rows     one a run, in run order, each ending in its check
 *   after    "# maglev sweep end rows=COUNT", then "# reference" lines
 *
 * params= hashes the resolved scene (every key after the overrides), id=
 * that and the grid: two files of one sweep have them equal whatever path
 * named the scene.  A row's check is FNV-1a 64 of the id's 16 hex digits
 * followed by the row's text before its last comma, written as 16 hex
 * digits: a row is verifiable by itself, so a file cut anywhere (SIGKILL,
 * a full disk) keeps every row it holds whole, and columns added later
 * change the header, never the rule.
 */
#ifndef MG_SWEEP_FILE_H
#define MG_SWEEP_FILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define MG_SWEEP_IDENT "# maglev sweep runs="
#define MG_SWEEP_END "# maglev sweep end rows="
/* mg_sweep_coarse_refs's line (its "# reference" start: merge keeps it as the others) */
#define MG_COARSE_TEXT                                                                             \
	"reference speeds between grid points farther apart than their resonance's half-power "    \
	"width 2 zeta v (M-9.9): "

/* The identity line, as read. */
struct mg_sweep_ident {
	long runs;
	int shard_k, shard_n;
	uint64_t id, params;
	const char *rest; /* from " over=" on, within the line */
};

/** Parses an identity line; false if line is not one (or is damaged). */
bool mg_sweep_ident_parse(const char *line, struct mg_sweep_ident *f);

/** The check of a row whose text before its last comma is text[0..len). */
uint64_t mg_sweep_row_check(uint64_t id, const char *text, size_t len);

/**
 * Whether line (without its newline) is a whole row of the sweep id: the
 * header's number of fields, and a last field that is the check of the rest.
 * NULL if so, else what is wrong (in why or a constant).
 */
const char *mg_sweep_row_verify(const char *line, uint64_t id, int fields, char *why, size_t len);

/** Fields of one line (a sweep writes no quoted commas). */
int mg_sweep_fields(const char *line);

struct mg_scene;
struct mg_summary;
/** The result columns of the header (results.def), for sc's spans and a train of up to
 * cars cars, those sc's vehicle model has (mg_result_present): each a leading comma. */
void mg_sweep_result_header(FILE *f, const struct mg_scene *sc, int cars);
/** A run's cells of those columns (SI; times and positions to mg_decimals of dt, v dt). */
void mg_sweep_result_cells(FILE *f, const struct mg_scene *sc, const struct mg_summary *s,
                           int cars);

/* A value column of the header (not its companions: time, position, magnet, span): the
 * result, its instance for mg_result_value (-1: the train's) and its name. */
struct mg_sweep_value {
	int id; /* enum mg_result_id */
	int i;
	int digits; /* significant digits of its cells */
	char name[64];
};
/** The value columns of mg_sweep_result_header(sc, cars), in its order, into out (NULL:
 * count only); how many.  A sweep --seeds writes statistics of each (sweep_seeds.c). */
int mg_sweep_value_columns(const struct mg_scene *sc, int cars, struct mg_sweep_value *out);

struct mg_result;
/* What a result column of a sweep is, for its readers (maglev plot). */
struct mg_sweep_column_info {
	const struct mg_result *result; /* results.def: its units */
	char quantity[96];              /* "deck acceleration, span 3 (EN 1990 band)" */
	bool by_magnitude;              /* a peak by |.| whose sign its cells keep */
};
/** The result column named name ("deck_acc", "departure_deck_acc", "elastic_3"): false if
 * none (a time, position or other companion column is not one). */
bool mg_sweep_result_column(const char *name, struct mg_sweep_column_info *out);

#endif
