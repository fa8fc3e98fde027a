/*
 * The terminal: the one module of the explorer that talks to curses.
 *
 * It starts and stops the screen, reads keys, owns the colours, follows
 * resizes, restores the terminal on every exit (normal, Ctrl-C, SIGTERM,
 * SIGHUP, and fatal signals) and dumps the screen as text.  Everything
 * else draws through the functions below in cells of the current screen,
 * with UTF-8 strings, so no other file includes curses.h.
 *
 * Headless mode (key scripts and tests) draws on a virtual screen of a
 * fixed size: curses writes to /dev/null and reads nothing; keys come from
 * the script.
 *
 * Giving the terminal back: term_stop() on the way out; Ctrl-C, SIGQUIT,
 * SIGTERM, SIGHUP and a hang-up of the terminal make term_wait() return
 * TK_QUIT, so the caller leaves by that way (Ctrl-C or SIGQUIT a second
 * time before the loop took the first ends the process from the handler;
 * a Ctrl-C the loop took and set aside, term_quit_dismiss, does not count).
 * A crash (SIGSEGV, SIGBUS,
 * SIGFPE, SIGILL, SIGABRT) or another signal whose default ends the
 * process gives the terminal back from its handler with async-signal-safe
 * calls only (terminfo strings saved at start, the saved termios), writes
 * one line naming the signal on stderr and dies of the same signal, core
 * dump included.  exit() while the screen is ours restores it too.  Only
 * SIGKILL leaves it as it was (`reset` mends it).  Ctrl-Z gives it to the
 * shell until fg (done in term_wait(), not in the handler).  While the
 * screen is ours, a stderr that is the terminal goes to a file instead,
 * copied to the terminal when it is given back.
 */
#ifndef MG_TUI_TERM_H
#define MG_TUI_TERM_H

#include <stdbool.h>
#include <stddef.h>

/* What a cell is; mapped to a colour pair, or to an attribute without colour. */
enum term_role {
	R_NORMAL,
	R_TITLE,  /* title bar */
	R_TAB,    /* the active view's tab in the title bar */
	R_HEADER, /* section headers, table heads */
	R_DIM,    /* units, hints */
	R_SELECT, /* the selected row */
	R_EDIT,   /* the field being edited */
	R_ERROR,  /* refusals, instability, contact */
	R_GOOD,   /* stable, completed */
	R_WARN,   /* changed values, running */
	R_CURVE,  /* the current run */
	R_PINNED, /* the pinned run */
	R_MARKER, /* where the vehicle is */
	R_REF,    /* reference speeds, axes */
	R_HEAT0,  /* a heat map's five levels, low to high (R_HEAT0 + k) */
	R_HEAT1,
	R_HEAT2,
	R_HEAT3,
	R_HEAT4,
	R_ROLES
};

/*
 * Keys: a typed character as its Unicode code point (ASCII as itself, µ as
 * 0xb5, whatever the locale: see term_wait), Ctrl-A..Ctrl-Z as 1..26, and
 * the others below, past the last code point so that no character is
 * taken for one.
 */
enum {
	TK_NONE = -1,  /* nothing happened (timeout, or a job woke the loop) */
	TK_ENTER = 13, /* Enter and Ctrl-M; Ctrl-J too */
	TK_ESC = 27,
	TK_TAB = 9,
	TK_BACKSPACE = 127,
	TK_MAX_CHAR = 0x10ffff, /* the last code point */
	TK_UP = 0x110000,
	TK_DOWN,
	TK_LEFT,
	TK_RIGHT,
	TK_HOME,
	TK_END,
	TK_PGUP,
	TK_PGDN,
	TK_DEL,
	TK_BTAB,
	TK_F1,                /* TK_F1 + n - 1 for Fn */
	TK_RESIZE = 0x110100, /* the screen has a new size */
	TK_QUIT,              /* Ctrl-C, SIGQUIT, SIGTERM, SIGHUP or a hang-up: leave now */
};
#define TK_CTRL(c) ((c)&0x1f)

struct term_opts {
	bool headless;  /* virtual screen of rows x cols, no terminal needed */
	int rows, cols; /* headless size */
	bool no_color;  /* NO_COLOR is set */
};

enum {
	TERM_FAILED = -1,     /* no pipe, no /dev/null, newterm() failed */
	TERM_UNSUITABLE = -2, /* TERM unset, unknown, or no cursor addressing: nothing written */
};
/** Starts the screen.  Returns 0, or TERM_FAILED or TERM_UNSUITABLE with a message in err. */
int term_start(const struct term_opts *opts, char *err, size_t errlen);
/** Restores the terminal.  Safe to call twice and before term_start. */
void term_stop(void);

/** True when the locale is UTF-8: braille plots and box glyphs; false: ASCII. */
bool term_utf8(void);
void term_size(int *rows, int *cols);
/** Headless: gives the virtual screen a new size (a resize as a user makes one). */
void term_resize(int rows, int cols);

/**
 * Waits up to timeout_ms (-1: for ever) for a key, a resize, a quit signal,
 * a term_wake() or input on one of fds.  Returns the key, TK_RESIZE,
 * TK_QUIT, or TK_NONE.  Blocks in poll(): idle is 0 % CPU.
 */
int term_wait(int timeout_ms, const int *fds, int n_fds);
/** Wakes term_wait() from another thread (async-signal-safe). */
void term_wake(void);
/** The signal that made term_wait() return TK_QUIT (SIGHUP for a hang-up), or 0. */
int term_quit_signal(void);
/**
 * The loop took a Ctrl-C and goes on (it asks first when edits would be
 * lost): term_wait() no longer returns TK_QUIT for it, and the next Ctrl-C
 * is a TK_QUIT again instead of the death that ends a loop that is stuck.
 */
void term_quit_dismiss(void);

/* ---- drawing: cells of the current screen, clipped ---- */

void term_clear(void);
/** Writes UTF-8 text at (y, x) in at most w cells (w < 0: to the right edge). Returns cells used.
 */
int term_put(int y, int x, int w, enum term_role role, const char *text);
int term_putf(int y, int x, int w, enum term_role role, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
/** Fills w cells with the character c (ASCII). */
void term_fill(int y, int x, int w, enum term_role role, char c);
/** One cell holding the Unicode code point cp (ASCII only when !term_utf8()). */
void term_cell(int y, int x, enum term_role role, unsigned cp);
/** Shows the cursor at (y, x), or hides it when y < 0. */
void term_cursor(int y, int x);
/** Sends the drawn screen to the terminal. */
void term_flush(void);

/** Writes the screen as UTF-8 text, one line per row, trailing blanks cut. 0 or -1 (errno). */
int term_dump(const char *path);

#endif
