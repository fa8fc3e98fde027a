/*
 * The renderer as a module loaded on first use (docs/architecture.md): the
 * GL side (libOSMesa or libEGL, and through them libLLVM) costs every
 * process ~55 ms and ~45 MiB to map, so only `maglev render` (and the
 * explorer's R) opens it.  The module (maglev-render.so: cmd_render.c and
 * what it uses, linked with the render layer) exports one table,
 * mg_render_module; the program finds it beside itself (a build folder) or
 * in MG_MODULE_DIR (installed), as it finds the figure module
 * (figure_module.h).
 */
#ifndef MG_RENDER_MODULE_H
#define MG_RENDER_MODULE_H

#include "render_cli.h"

#define MG_RENDER_ABI 2 /* raised whenever the table changes */

struct mg_render_module {
	int abi;             /* MG_RENDER_ABI of the module's build */
	const char *version; /* MG_VERSION of the module's build */
	int (*render)(int argc, char **argv);
};

/**
 * The module, opened on the first call; NULL after printing "maglev CMD:"
 * and why (the file that is missing, the package that would bring its
 * libraries, a module of another build).
 */
const struct mg_render_module *mg_render_open(const char *cmd);

/* The command through the module (render_load.c). */
int mg_cmd_render_lazy(int argc, char **argv);

#endif
