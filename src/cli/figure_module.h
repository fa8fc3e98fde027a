/*
 * The figures as a module loaded on first use, as the renderer is
 * (render_module.h): cairo and its libraries (pixman, fontconfig, X11's
 * client libraries) cost a process ~3.5 ms to map, which every `maglev run`
 * of a sweep script would pay.  maglev-figure.so (cmd_plot.c, plot_table.c
 * and the figure layer, linked with cairo) exports one table,
 * mg_figure_module; `maglev plot` and the figures of `study`, `bode` and
 * `modes` open it.
 */
#ifndef MG_FIGURE_MODULE_H
#define MG_FIGURE_MODULE_H

#include "figure_cli.h"

#define MG_FIGURE_ABI 1 /* raised whenever the table or mg_plot_request changes */

struct mg_figure_module {
	int abi;             /* MG_FIGURE_ABI of the module's build */
	const char *version; /* MG_VERSION of the module's build */
	int (*plot)(int argc, char **argv);
	int (*plot_csv)(const struct mg_plot_request *req);
};

/* The command and mg_plot_csv through the module (render_load.c). */
int mg_cmd_plot_lazy(int argc, char **argv);
int mg_plot_csv_lazy(const struct mg_plot_request *req);

#endif
