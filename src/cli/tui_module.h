/*
 * The terminal explorer as a module loaded on first use, as the renderer and
 * the figures are (render_module.h, figure_module.h): libncursesw and
 * libtinfo cost every process ~0.5 ms to map, and only `maglev tui` (and
 * `maglev` alone on a terminal) draws on the terminal.  maglev-tui.so
 * (cmd_tui.c and the tui layer, linked with ncursesw) exports one table,
 * mg_tui_module.
 */
#ifndef MG_TUI_MODULE_H
#define MG_TUI_MODULE_H

#define MG_TUI_ABI 1 /* raised whenever the table changes */

struct mg_tui_module {
	int abi;             /* MG_TUI_ABI of the module's build */
	const char *version; /* MG_VERSION of the module's build */
	int (*tui)(int argc, char **argv);
};

/* `maglev tui` through the module (render_load.c); an exit code. */
int mg_cmd_tui_lazy(int argc, char **argv);

#endif
