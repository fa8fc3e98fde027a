/*
 * Scene files: reading (libinih), `--set` overrides, writing, and the
 * parameter table as text.  Everything is driven by params.def.
 *
 * A scene file is INI:
 *
 *     [vehicle]
 *     gap = 15 mm          ; or '#': comments, also after a value
 *     [settlement]
 *     supports = 0 mm, 5 mm, 12 mm,
 *         14 mm, 5 mm       ; a list continues on indented lines after a ','
 *
 * Values may carry any unit of the key's dimension (units.h); a bare number
 * is in the key's SI unit.  Indentation is otherwise ignored.  Lines are at
 * most MG_SCENE_MAX_LINE characters (libinih's buffer); a longer line is an
 * error, except a comment, which is just cut.
 *
 * Input errors read like a compiler's and are all collected:
 *     scenes/x.scene:12: vehicle.gap: must be > 0 mm (got -0.01 m)
 */
#ifndef MG_SCENE_IO_H
#define MG_SCENE_IO_H

#include "mg.h"
#include "params.h"

#include <stddef.h>
#include <stdio.h>

/* Longest line libinih reads whole (its 200-byte buffer, less newline and NUL). */
#define MG_SCENE_MAX_LINE 198
/* Longest scene read (a full scene file is about 6 kB): reading /dev/zero stops. */
#define MG_SCENE_MAX_BYTES (1 << 20)

enum { MG_DIAGS_MAX = 64, MG_DIAG_LEN = 640 };

/* Messages for people, kept in order; caller-owned, no heap. */
struct mg_diags {
	int n;       /* messages kept in text[] */
	int dropped; /* messages that did not fit (n == MG_DIAGS_MAX) */
	char text[MG_DIAGS_MAX][MG_DIAG_LEN];
};

/** Empties *d. */
void mg_diags_init(struct mg_diags *d);

/**
 * Reads the scene file PATH over *scene, which the caller initialised
 * (normally with mg_scene_default()): keys in the file replace fields, the
 * rest is kept.  A key whose value is wrong keeps its previous value, so the
 * scene stays usable.  Then runs mg_scene_check() and reports its problems
 * at the line that set the key ("PATH: key: ..." if the file did not).
 * Every message is appended to *diags.  Returns the number of errors
 * (0 = the scene is good), counting those dropped from *diags.
 */
int mg_scene_read(const char *path, struct mg_scene *scene, struct mg_diags *diags);

/**
 * What the command line does: reads PATH (NULL: none) over *scene, applies
 * the "section.key=value" overrides in order, then cross-checks the result
 * once (mg_scene_check), so an override can mend what the file left
 * inconsistent.  Problems of keys from the file carry its line; of keys
 * last set by an override, "--set".  Returns the number of errors.
 */
int mg_scene_load(const char *path, const char *const *sets, int n_sets, struct mg_scene *scene,
                  struct mg_diags *diags);

/**
 * What a good scene holds that will not be used (a list of supports with a
 * profile that ignores it), as "WHERE: key: note" messages appended to
 * *diags.  Returns how many.  Not errors: the scene runs.
 */
int mg_scene_notes(const struct mg_scene *scene, const char *where, struct mg_diags *diags);

/**
 * With irregularity.profile = file, (re)reads irregularity.file (relative to
 * scene_path's folder, if scene_path has a '/') into the process-lifetime
 * samples the core interpolates (docs/model.md M-4.6), keeping those read
 * already for the same key; otherwise clears them.  Every reader above does
 * it; an editor that sets keys by mg_param_set_text calls it before
 * mg_scene_check.  Problems go to *diags as "FILE:LINE: what"; returns
 * their number (the samples are then NULL and the check refuses the key).
 */
int mg_scene_read_rail_file(struct mg_scene *scene, const char *scene_path, struct mg_diags *diags);

/** The parameter's name nearest to name ("section.key" or a bare key, as typed), for "did you
 * mean": the one `--set` and scene files suggest; NULL if none is near. */
const char *mg_param_nearest(const char *name);

/** mg_scene_read() from the NUL-terminated text; name stands for PATH in messages. */
int mg_scene_read_string(const char *text, const char *name, struct mg_scene *scene,
                         struct mg_diags *diags);

/**
 * Applies one "section.key=value" (white space around either part allowed),
 * then runs mg_scene_check() on the result.  Messages are prefixed with
 * where, e.g. "--set: vehicle.gap: must be > 0 mm (got -1 mm)".  Note that
 * the check sees the scene after this one assignment, so a profile = list
 * set before its supports is reported.  Returns the number of errors.
 */
int mg_scene_set(struct mg_scene *scene, const char *assignment, const char *where,
                 struct mg_diags *diags);

/**
 * Sets parameter p of *scene from text (as in a scene file, without
 * continuation lines; a list is the whole comma-separated list).  No cross
 * check.  Returns 0, or non-zero with *scene unchanged and the reason in
 * why, without a prefix: "must be > 0 mm (got -0.01 m)".
 */
int mg_param_set_text(struct mg_scene *scene, const struct mg_param *p, const char *text, char *why,
                      size_t whylen);
/**
 * mg_param_set_text() as a person types it into the explorer: a bare
 * number is in p's show unit, the unit on screen ("100" for run.speed is
 * 100 km/h, "20" for vehicle.gap 20 mm).  A number with a unit is read as
 * written.
 */
int mg_param_set_shown(struct mg_scene *scene, const struct mg_param *p, const char *text,
                       char *why, size_t whylen);
/** The two above: a bare number in bare_unit, or in SI when bare_unit is NULL. */
int mg_param_set_text_in(struct mg_scene *scene, const struct mg_param *p, const char *text,
                         const char *bare_unit, char *why, size_t whylen);

/** The SI value si of parameter p as people are shown it, in p's show_unit (params.def:
 * run.speed in km/h, run.dt in ms); si itself for a show_unit that is the SI one. */
double mg_param_shown(const struct mg_param *p, double si);
/**
 * The value of p in *scene as text in p's show unit, as a scene file would
 * say it: "400 km/h", "auto", "bowl", "yes", "0 mm, 5 mm".  Reads back
 * exactly through mg_param_set_text().  Truncated (and terminated) if len
 * is too small.
 */
void mg_param_get_text(const struct mg_scene *scene, const struct mg_param *p, char *buf,
                       size_t len);

/**
 * Writes *scene to PATH: every key, by section, each after a comment with
 * its help and SI unit, through mg_file_open() (atomic_file.h): PATH is
 * never half written, a symlink is written through to its target, a device
 * is written in place; on failure nothing is left behind.  PATH may be the
 * scene just read.  mg_scene_read() of the result gives back *scene
 * exactly.  Returns 0, or -1 with "PATH: REASON" in err.
 */
int mg_scene_write(const char *path, const struct mg_scene *scene, char *err, size_t errlen);

/**
 * The scene file text (named name in messages) edited as a person would edit
 * it to say *scene: only the keys whose value differs from what the text
 * says are touched.  A key the text sets gets its new value on its own line
 * (what leads to the value and a trailing comment kept; a list's old
 * continuation lines dropped, comments among them kept); a key it does not
 * set goes after the last key of its [section] (or after the header of an
 * empty one), or into a new [section] at the end.  Every other line, and
 * each line's end (LF, CRLF), is kept byte for byte; added lines take the
 * file's usual line end.  The result is read back and must give *scene.
 * Returns the new text (malloc'd, the caller frees it) with the number of
 * keys edited in *changed (may be NULL), or NULL with the reason in err
 * (the text does not read as a scene, out of memory).
 */
char *mg_scene_edit_text(const char *text, const char *name, const struct mg_scene *scene,
                         int *changed, char *err, size_t errlen);

/**
 * Writes *scene to the file to as the file from edited in place
 * (mg_scene_edit_text; from may be to), through mg_file_open() as
 * mg_scene_write() does: to is whole or as it was.  from NULL or "": no file
 * to keep, mg_scene_write().  Returns 0, or -1 with "PATH: REASON" in err.
 */
int mg_scene_save(const char *from, const char *to, const struct mg_scene *scene, int *changed,
                  char *err, size_t errlen);

/** The text of mg_scene_write() to an open stream, flushed.  Returns 0, or -1 if a write failed. */
int mg_scene_write_stream(FILE *f, const struct mg_scene *scene);

/**
 * The scene as compact comment lines for the end of a CSV: "PREFIX[section]"
 * and "PREFIX key = value", every key, no help (prefix "# ": stripping it
 * gives a scene file that reads back to *scene exactly).
 */
void mg_scene_write_listing(FILE *f, const struct mg_scene *scene, const char *prefix);

/** The parameter table for `maglev params`: name, default (show unit), range, help. */
void mg_params_print(FILE *f);

#endif
