/* The command line's outputs (mg_out, over atomic_file.h), interrupts and exit codes. */
#ifndef MG_OUTPUT_H
#define MG_OUTPUT_H

#include <stdbool.h>
#include <stdio.h>

#include "atomic_file.h"
#include "mg.h"
#include "pool.h"

#include <signal.h>

/* An output file written whole or not at all: struct mg_file under the name the commands use. */
struct mg_out {
	FILE *f; /* write here (file.f) */
	struct mg_file file;
};

/**
 * mg_file_open(): a temporary file beside path (beside its target if path
 * is a symlink); a device, pipe or /dev/stdout is written in place
 * instead.  On failure returns false with "PATH: cannot write: REASON" in err.
 */
bool mg_out_open(struct mg_out *o, const char *path, char *err, size_t errlen);
/**
 * Commits (mg_file_commit: renames the file to its final name) or, if
 * !commit, aborts (removes it; err untouched, returns true).  Returns false
 * with "PATH: write failed: REASON ..." if any write failed: nothing is
 * then left behind.
 */
bool mg_out_close(struct mg_out *o, bool commit, char *err, size_t errlen);

/* One input of a command, for mg_refuse_input(): its path, and what it is ("the scene"). */
struct mg_input {
	const char *path, *what;
};
/**
 * The one check every writer makes before it writes anything: whether its
 * output out (given as option, "--csv") is one of the inputs in[0..n-1]
 * (mg_file_same: one device and inode if both exist, symlinks and hard links
 * followed; else the same name once links and folders are resolved).  If so
 * says "maglev CMD: OPTION OUT: that is WHAT being read; HINT" (HINT NULL:
 * "choose another file") and returns true.  out or an input's path NULL: not
 * compared.
 */
bool mg_refuse_input(const char *cmd, const char *option, const char *out,
                     const struct mg_input *in, int n, const char *hint);
/**
 * The files read for the scene sc loaded from scene_path (NULL or a built-in
 * name that is no file: not compared): the scene, and with
 * irregularity.profile = file the rail profile as opened ("the rail profile
 * (irregularity.file)").  Fills in[0..1]; returns how many (always 2, an
 * absent one with a NULL path).
 */
int mg_scene_inputs(const char *scene_path, const struct mg_scene *sc, struct mg_input in[2]);
/**
 * The two outputs of a command that reads one scene (option_a a, option_b b;
 * either NULL: none) checked as every writer does: neither is one of the
 * scene's files (mg_scene_inputs, mg_refuse_input), nor are they one file
 * ("maglev CMD: --csv and --json both name F; give each its own file").  True
 * (said) if refused.
 */
bool mg_refuse_outputs(const char *cmd, const char *scene_path, const struct mg_scene *sc,
                       const char *option_a, const char *a, const char *option_b, const char *b);
/**
 * What run and sweep check before they run: that out (option, "--csv"; NULL:
 * none), if it exists as a regular file, holds no scene (its name ends in
 * ".scene", or its first line that is not blank or a comment is a
 * "[section]") and, unless sweep_ok, no sweep's rows (its second line is a
 * "# maglev sweep" identity line).  Refused: "maglev CMD: OPTION OUT holds a
 * scene; choose another file" or "... holds N rows of a sweep: HINT" (HINT
 * NULL: "choose another file"), true.  output_held.c.
 */
bool mg_refuse_replacing(const char *cmd, const char *option, const char *out, bool sweep_ok,
                         const char *sweep_hint);
/**
 * Whether path (NULL: nothing to check) can be written, found before a long
 * command runs rather than after: opens it as mg_out_open does and removes
 * the new file.  False with "maglev CMD: PATH: cannot write: REASON" said.
 */
bool mg_out_probe(const char *cmd, const char *path);

/* Set (to the signal) by SIGINT, SIGTERM or SIGHUP once mg_catch_interrupts() ran. */
extern volatile sig_atomic_t mg_interrupted;
/** Long commands call this so that Ctrl-C or a batch system's SIGTERM stops them cleanly. */
void mg_catch_interrupts(void);
/* A second signal also kills process group `group` (> 0; -1: none) and removes temp (NULL:
 * none): a helper such as render's ffmpeg is not left running. */
void mg_end_with_us(long group, const char *temp);

/** Exit codes of the command line (README "Exit codes"). */
enum {
	MG_EXIT_OK = 0,       /* run completed */
	MG_EXIT_IO = 1,       /* an output could not be written, or an internal failure */
	MG_EXIT_USAGE = 2,    /* bad command line or scene */
	MG_EXIT_CONTACT = 3,  /* the run ended because a magnet touched the rail */
	MG_EXIT_DIVERGED = 4, /* the solver diverged */
	MG_EXIT_LOST = 5,     /* the run ended because levitation was lost (a gap ran away) */
	MG_EXIT_CRITERIA = 6, /* run --strict: the run completed and a criterion failed */
	MG_EXIT_INTERRUPTED = 130
};

/**
 * Decimals that write a time or position to a hundredth of its resolution
 * res (the step dt, or the distance v dt covered in one), at least 3, at
 * most 12: a CSV row's t and x_front then tell every step apart however
 * long the route (6 significant digits lose centimetres past 1 km).
 */
int mg_decimals(double resolution);

/** Draws a pool's progress on stderr as a bar, "\r[####   ] 12/61 runs, 1.2 s, 3.4 s left";
 * a newline after the last call. */
void mg_progress_bar(const struct mg_pool_progress *p);
/** A bar left unfinished (an interrupted pool) blanked, the cursor at its line's start, so
 * that the next message is not written over it; nothing if no bar is open. */
void mg_progress_clear(void);
/** "PREFIX TEXT\n" on stderr: broken at blanks into lines of at most 79 columns, the next
 * ones indented by two, when stderr is a terminal; one line otherwise (a log greps it). */
void mg_note_stderr(const char *prefix, const char *text);

/** "completed", "contact", "lost", "diverged", "interrupted". */
const char *mg_outcome_name(enum mg_status status);
/** The exit code of a run that ended so. */
int mg_outcome_exit(enum mg_status status);
/** "magnet 13 (car 2, its magnet 5)" for a train, "magnet 5" for one car; buf (len >= 64). */
const char *mg_magnet_name(const struct mg_event *ev, char *buf, size_t len);
/** One line: how the run ended, with magnet, time, position and span. */
void mg_print_outcome(FILE *f, const struct mg_event *ev);

#endif
