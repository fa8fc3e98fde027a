/*
 * The explorer's state, shared by its views.  The UI thread owns all of
 * it; jobs.h says what the worker threads fill.
 */
#ifndef MG_TUI_APP_H
#define MG_TUI_APP_H

#include "canvas.h"
#include "jobs.h"
#include "mg.h"
#include "params.h"
#include "results.h"
#include "sweep_channels.h"
#include "term.h"

#include <stdbool.h>

enum { MAX_UNDO = 200, MAX_ROWS = 96 };
/* every parameter and its section's header fit the rows (build_rows), or keys would vanish */
_Static_assert(MG_N_PARAMS + 16 <= MAX_ROWS, "MAX_ROWS is too small for params.def");
/* Room for any parameter as text: a list of 201 support settlements is some 2.5 kB. */
enum { PARAM_TEXT = 4096 };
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

/* A view: one screen of the body, as a small table of functions (tig's view_ops). */
struct tui;
struct view_ops {
	const char *name;                           /* its tab in the title bar */
	void (*draw)(struct tui *t, struct rect r); /* the body area */
	bool (*key)(struct tui *t, int key);        /* its own keys; false: not one of them */
	void (*enter)(struct tui *t);               /* on becoming the active view, may be NULL */
	bool params_beside;                         /* the parameter panel shares the screen */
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
extern const struct view_ops *const views[VIEW_COUNT];

/* One line of text being typed: a value, a file name, a range. */
struct line_edit {
	char buf[PARAM_TEXT];
	int len, cur;
	bool fresh; /* the first typed character replaces the whole text */
};
enum le_result { LE_GOING, LE_DONE, LE_CANCEL };
/* The editor (lineedit.c) keeps UTF-8 text; keys are code points (term.h). */
void le_start(struct line_edit *e, const char *text, bool fresh);
enum le_result le_key(struct line_edit *e, int key);
/** Draws the text in w cells at (y, x) with the cursor shown, scrolled to keep it in view. */
void le_draw(const struct line_edit *e, int y, int x, int w);
/** Characters (not bytes) of UTF-8 text, as a message counts them. */
size_t le_chars(const char *text);
/** The bytes of text's longest start of at most max_bytes that ends with a whole character. */
int le_cut(const char *text, int max_bytes);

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

/** A sweep of two keys (view_heat.c): the heat map from row y of r down, and its cursor keys. */
void sweep_heat_draw(struct tui *t, int y, struct rect r);
bool sweep_heat_key(struct tui *t, int key);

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
	bool by_position; /* plot against the car's position, else time */
	int car;          /* the car whose channels and peaks are shown (0-based; a train) */
	int elev_zoom;    /* the elevation's magnification: auto x 2^elev_zoom */
	bool elev_window; /* the elevation follows the train, else the whole route */

	struct sweep sweep;
	bool sweep_on[SW_COUNT];
	bool sweep_stale; /* the scene changed since the sweep started */
	double sweep_due; /* monotonic s when a sweep of the edited scene starts, 0 = none */

	struct tune_job tune;
	bool tuning;

	struct loop_job loop; /* view 5 */
	bool loop_busy, loop_valid, loop_flexible;
	int loop_gain; /* the root locus's gain: loop_gain_name() */

	struct render_job render;
	const char *exe;

	enum view_id view;
	bool zoom; /* hide the parameter panel */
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
	int help_scroll;      /* lines of the help screen scrolled away */
	int peaks_scroll;     /* rows of the peak table scrolled away */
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

/* One key of the key table (actions.c): dispatch and the help screen. */
struct binding {
	int key;
	const char *keys; /* as the help shows them */
	const char *what;
	void (*fn)(struct tui *t); /* NULL: handled by a panel or view, listed here for help */
	int view;                  /* -1: everywhere */
};
extern const struct binding tui_bindings[];
extern const size_t tui_n_bindings;

/* ---- between the explorer's files: session.c, actions.c, overlays.c, frame.c ---- */

/** The stability line from the poles of the accepted scene (session.c). */
void tui_update_stability(struct tui *t);
/** A run of the accepted scene, superseding the one in progress (session.c). */
void tui_start_run(struct tui *t);
void tui_act_undo(struct tui *t);
void tui_act_redo(struct tui *t);
/** Opens the prompt line with label and text; done gets what was typed (actions.c). */
void tui_prompt(struct tui *t, const char *label, const char *text,
                void (*done)(struct tui *, const char *));
void tui_act_pin(struct tui *t);
void tui_act_quit(struct tui *t);
/** A signal asked the session to end: Ctrl-C with edits asks once, others end it. */
void tui_take_quit(struct tui *t);
void tui_menu_draw(struct tui *t, struct rect body);
void tui_menu_key(struct tui *t, int key);
void tui_dialog_draw(struct tui *t, struct rect body);
void tui_dialog_key(struct tui *t, int key);
/** The terminal is below the 80x19 the explorer needs (frame.c). */
bool tui_too_small(void);
/**
 * text in the box r, wrapped at blanks (a word wider than the box is cut);
 * what does not fit in r.h lines ends the last one with a marker ("…", or
 * "..." in ASCII).  Returns the lines used (frame.c).
 */
int tui_put_wrapped(struct rect r, enum term_role role, const char *text);
/** Draws the whole screen: frame, panel, view, overlay (frame.c). */
void tui_draw(struct tui *t);

/* ---- actions (session.c, actions.c) ---- */

/** Sets p from text: checked, then accepted (undo entry, new run) or refused with the reason. */
bool tui_set_param(struct tui *t, const struct mg_param *p, const char *text);
/** Replaces the whole scene as one undoable step (tune, load). */
void tui_commit(struct tui *t, const struct mg_scene *next, const char *what);
void tui_message(struct tui *t, enum term_role role, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
void tui_start_sweep(struct tui *t);
/** The run shown, and its samples published so far. */
int tui_samples(const struct tui_run *r);

/* ---- what the views share (views.c) ---- */

enum glyph { G_HLINE, G_VLINE, G_SUPPORT, G_CAR, G_MARK, G_ZERO, G_REF, G_TICK, G_COUNT };
/** A drawing glyph: Unicode when the locale is UTF-8, ASCII otherwise. */
unsigned tui_glyph(enum glyph g);
/** A plotted range widened so a flat line shows, and to empty_lo when empty. */
void tui_pad_range(double *lo, double *hi, double empty_lo);
/** A plot's top line: title left, peak right; the title shortens to "key [unit]" to fit. */
void tui_plot_header(struct rect r, char *title, size_t len, const char *key, const char *unit,
                     const char *peak);
/* The width of a plot's left labels (values, names), in columns. */
enum { LABEL_W = 8 };

/* ---- panels (panel.c) ---- */

void params_draw(struct tui *t, struct rect r);
bool params_key(struct tui *t, int key);
/** A parameter's value as shown: its text, with the resolved value of "auto". */
void param_show(const struct tui *t, const struct mg_param *p, char *buf, size_t len);

/* Formats a number as maglev run does (%.4g) with its unit. */
void fmt_value(char *buf, size_t len, double v, const char *unit);
/** A run's wall time: "54.3 ms", or "3.26 s" from a second on. */
void fmt_wall(char *buf, size_t len, double seconds);
/** a against b as "+53.7 %", " 0.0 %" when below the digit shown (never "-0.0 %"). */
void fmt_diff(char *buf, size_t len, double a, double b);
/** 1, 2 or 5 times a power of ten, at least raw: an axis's tick step. */
double tui_round_step(double raw);

/* ---- edits kept when the session is ended from outside (autosave.c) ---- */

/** Offers, in a message, an autosave newer than the scene (o opens it). */
void autosave_offer(struct tui *t);
/** Ended by signal sig with edits not saved: writes them where it can, says where on stderr. */
void autosave_write(struct tui *t, int sig);
/** o on the offered autosave: its scene s becomes the edited scene, over the file's. */
bool autosave_restore(struct tui *t, const char *path, const struct mg_scene *s);

#endif
