/*
 * The terminal explorer as a library: given a scene (read and checked by the
 * caller) and its options, it runs the session on the terminal, or headless
 * from a key script, and says how it ended.  The command line's `maglev tui`
 * (src/cli/cmd_tui.c) reads argv and maps the result to an exit code.
 */
#ifndef MG_TUI_H
#define MG_TUI_H

#include "mg.h"

#include <stdbool.h>

struct mg_tui_options {
	struct mg_scene scene;   /* the scene to open, checked */
	const char *scene_path;  /* its file, NULL for the built-in defaults */
	bool installed;          /* found in a scene folder: saving goes elsewhere */
	bool modified;           /* overrides were applied: it differs from its file */
	const char *script_path; /* a key script (headless), or NULL for the terminal */
	const char *dump;        /* headless: the screen as text when the script ends, or NULL */
	int rows, cols;          /* the headless screen */
	bool timing;             /* print the latencies at the end */
	const char *exe;         /* this program, for the background render */
};

enum mg_tui_end {
	MG_TUI_DONE,      /* the person quit, or the script ended */
	MG_TUI_FAILED,    /* an output could not be written, or no memory */
	MG_TUI_REFUSED,   /* bad script, an output naming an input, an unsuitable terminal */
	MG_TUI_SIGNALLED, /* ended by a signal (*signal says which), edits autosaved */
};

/** Runs the explorer; messages on stderr, "maglev tui: ...". */
enum mg_tui_end mg_tui_run(const struct mg_tui_options *o, int *signal);

#endif
