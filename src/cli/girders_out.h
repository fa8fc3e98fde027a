/*
 * The girders' frequencies as `maglev run` reports them: each girder's f1,
 * f3 and deck-acceleration band (mg_girder_bands, docs/model.md sec. 9.4) as
 * summary lines, CSV '#' lines and the JSON's "girders" list, all from one
 * table so that no face says another number.
 */
#ifndef MG_GIRDERS_OUT_H
#define MG_GIRDERS_OUT_H

#include "mg.h"

#include <stdbool.h>
#include <stdio.h>

/**
 * Every girder's band of sc (mg_girder_count(sc) of them, caller frees), or
 * NULL with "maglev CMD: the girders' modes: REASON" on stderr.
 */
struct mg_girder_band *mg_bands_of(const struct mg_scene *sc, const char *cmd);
/**
 * A line per run of alike girders, prefix first: "girder 1   spans 1-3:
 * f1 8.202 Hz, f3 15.41 Hz; a_deck band 30 Hz, 3 of 60 modes".
 */
void mg_print_bands(FILE *f, const char *prefix, const struct mg_scene *sc,
                    const struct mg_girder_band *b, int n);
/** True if every girder has one band: the same f_deck, n_deck and kept modes. */
bool mg_bands_same(const struct mg_girder_band *b, int n);
/**
 * `"girders": [...]` (no comma after): each girder's spans, supports (their
 * numbers 0..N and stiffness in N/m, null for a rigid one), f1, f3,
 * deck_freq [Hz], deck_modes and modes.
 */
void mg_json_bands(FILE *f, const struct mg_scene *sc, const struct mg_girder_band *b, int n);

#endif
