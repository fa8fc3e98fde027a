/*
 * The explorer's shared state (struct tui) and the types of its view table.
 * Only what several files use lives here: a view's own state is a struct in
 * its view_*.c (view_ops.state_size, tui_view_state in views.h), and each
 * file's functions are in its own header.  The UI thread owns all of it;
 * jobs.h says what the worker threads fill.
 */
#ifndef MG_TUI_APP_H
#define MG_TUI_APP_H

#include "canvas.h"
#include "jobs.h"
#include "lineedit.h"
#include "mg.h"
#include "params.h"
#include "results.h"
#include "sweep_channels.h"
#include "term.h"

#include <stdbool.h>

enum { MAX_UNDO = 200, MAX_ROWS = 96 };
/* every parameter and its section's header fit the rows (build_rows), or keys would vanish */
_Static_assert(MG_N_PARAMS + 16 <= MAX_ROWS, "MAX_ROWS is too small for params.def");
/*
 * The smallest screen the layout fits: 80 columns for the widest fixed line
 * (the span table with a pinned run, 78) and 19 rows for the channel menu
 * (12 channels, its box 15 rows in the body).  Smaller: only a message.
 */
enum { MIN_COLS = 80, MIN_ROWS = 19 };
#define SWEEP_DEBOUNCE 0.15 /* s */

struct rect {
	int y, x, h, w;
};

/*
 * A view: one screen of the body, as a small table of functions (tig's
 * view_ops).  Its own state (a struct in its .c file) is state_size bytes
 * that the app allocates zeroed and keeps for the session: only the view's
 * file reaches it, through tui_view_state() (views.h).
 */
struct tui;
struct view_ops {
	const char *name;                           /* its tab in the title bar */
	size_t state_size;                          /* its own state, 0 = none */
	void (*draw)(struct tui *t, struct rect r); /* the body area */
	bool (*key)(struct tui *t, int key);        /* its own keys; false: not one of them */
	void (*enter)(struct tui *t);               /* on becoming the active view, may be NULL */
	bool (*poll)(struct tui *t); /* takes in its job's work: true while it runs; may be NULL */
	void (*finish)(struct tui *t); /* lets go of what its state holds; may be NULL */
	bool params_beside;            /* the parameter panel shares the screen */
	const char *keys;              /* its own keys, for the help view: "K what; K what" */
};

enum view_id {
	VIEW_RUN,
	VIEW_PEAKS,
	VIEW_SWEEP,
	VIEW_ELEV,
	VIEW_LOOP,
	VIEW_MODES,
	VIEW_HELP,
	VIEW_COUNT
};

enum mode {
	MODE_NORMAL,
	MODE_EDIT,    /* a parameter's value is being typed in its row */
	MODE_PROMPT,  /* a line at the bottom: file names, the sweep range, the render folder */
	MODE_MENU,    /* the channel menu */
	MODE_DIALOG,  /* the tuning result */
	MODE_CONFIRM, /* a question at the bottom: y does it, any other key does not */
};

struct undo_entry {
	struct mg_scene scene;
	char what[200];
};

struct tui {
	struct mg_scene scene;    /* the accepted scene: every edit is checked first */
	struct mg_scene baseline; /* as loaded or saved: rows that differ are marked */
	char path[1024];          /* its file, "" if none */
	bool installed;           /* found in a scene folder (whose folder is not the user's) */
	bool modified;
	char autosave[1100]; /* the autosave offered at the start, "" if none: o opens it */
	int quit_sig;        /* the signal that ended the session (its exit status is 128 + it) */

	/* the parameter panel: rows in table order, a header before each section */
	int row_param[MAX_ROWS]; /* index into mg_params, or -1 for a section header */
	const char *row_section[MAX_ROWS];
	int n_rows, sel, top;

	struct undo_entry *undo, *redo;
	int n_undo, n_redo;

	/* the stability line: poles of the accepted scene */
	char stability[240];
	bool unstable;

	struct runner runner;
	struct tui_run *run;    /* the latest run */
	struct tui_run *pinned; /* compare: the pinned run, may equal run */
	int run_seq;
	int cursor; /* sample under the plot cursor, -1 = follow the vehicle */

	bool chan_on[CH_COUNT];
	int car;         /* the car whose channels and peaks are shown (0-based; a train) */
	bool car_picked; /* by [ or ]: a run's end no longer shows its worst car */

	struct sweep sweep;
	bool sweep_on[SW_COUNT];
	bool sweep_stale; /* the scene changed since the sweep started */
	double sweep_due; /* monotonic s when a sweep of the edited scene starts, 0 = none */

	struct tune_job tune;
	bool tuning;

	struct render_job render;
	const char *exe;

	enum view_id view;
	void *view_state[VIEW_COUNT]; /* each view's own, by its state_size (views.c) */
	bool zoom;                    /* hide the parameter panel */
	enum mode mode;
	struct line_edit edit;
	const struct mg_param *edit_param;
	char prompt[1200]; /* the prompt's label, or MODE_CONFIRM's question */
	void (*prompt_done)(struct tui *t, const char *text);
	char confirm_text[1024]; /* what a y in MODE_CONFIRM passes to prompt_done */
	int menu_sel;

	char msg[400];
	enum term_role msg_role;
	bool quit_armed;      /* q said "q again quits" once */
	bool interrupt_armed; /* Ctrl-C with edits asked once */
	bool pin_pending;     /* c: pin the run when it finishes */
	struct canvas canvas; /* the plots' braille canvas (big: one, in the session) */
	const struct mg_param *refused_param; /* Enter on it offers the refused text again */
	char refused_text[PARAM_TEXT];

	bool quit;
	bool headless;

	/* speed: an accepted edit to the first plot with the new run, a key to its redraw */
	double edit_at; /* monotonic s, 0 = none pending */
	int edit_run;   /* the run that edit started */
	double lat_edit_max, lat_edit_sum;
	int lat_edit_n;
	double lat_key_max, lat_key_sum;
	int lat_key_n;
};

#endif
