/*
 * Key scripts: the explorer driven without a person, for tests and demos
 * (tig's TIG_SCRIPT).  One command a line; '#' starts a comment:
 *
 *     key Down Down Enter     named keys or single characters
 *     type 30 mm              the rest of the line, typed character by character
 *     wait                    until the run, sweep and tuning in progress have finished
 *     wait render             ... and the render
 *     dump FILE               the screen as text
 *     resize COLS ROWS        the terminal changes size (1x1 to 1000x500)
 *     sleep MS
 *
 * Key names: Up Down Left Right Home End PgUp PgDn Enter Esc Tab BTab
 * Space BS Del F1..F12, C-x for Ctrl-x, or one printable character (µ too).
 *
 * A script is UTF-8 text (type sends each character, µ as one key), a
 * regular file of at most 1 MiB with lines of at most 2047 bytes, as scene
 * files are bounded: /dev/zero, a FIFO or a folder is refused, a longer
 * line is an error at its own line.
 */
#ifndef MG_TUI_SCRIPT_H
#define MG_TUI_SCRIPT_H

#include <stddef.h>

enum script_op { SC_KEYS, SC_WAIT, SC_WAIT_RENDER, SC_DUMP, SC_RESIZE, SC_SLEEP };

struct script_cmd {
	enum script_op op;
	int line;
	int n_keys;
	int *keys; /* SC_KEYS */
	char *arg; /* SC_DUMP: the file */
	int a, b;  /* SC_RESIZE: cols, rows; SC_SLEEP: ms */
};

struct script {
	struct script_cmd *cmd;
	int n;
};

/** Reads PATH.  0, or -1 with "PATH:LINE: why" (or "PATH: why") in err. */
int script_load(const char *path, struct script *s, char *err, size_t errlen);
void script_free(struct script *s);

#endif
