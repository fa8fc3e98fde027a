/*
 * The frame around the views (frame.c): title, stability, message and
 * status lines, and drawing a whole screen.
 */
#ifndef MG_TUI_FRAME_H
#define MG_TUI_FRAME_H

#include "app.h"

#include <stdbool.h>

/** The terminal is below the 80x19 the explorer needs. */
bool tui_too_small(void);
/**
 * text in the box r, wrapped at blanks (a word wider than the box is cut);
 * what does not fit in r.h lines ends the last one with a marker ("…", or
 * "..." in ASCII).  Returns the lines used.
 */
int tui_put_wrapped(struct rect r, enum term_role role, const char *text);
/** One line of text at (y, x) in w cells, ended with the marker if cut (a header). */
int tui_put_linef(int y, int x, int w, enum term_role role, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
/** The lines (at most max) tui_put_wrapped would take for text in w columns. */
int tui_wrapped_lines(const char *text, int w, int max);
/** Draws the whole screen: frame, panel, view, overlay. */
void tui_draw(struct tui *t);

#endif
