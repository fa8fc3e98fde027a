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

#include "figure.h"
#include "figure_cli.h"

#define MG_FIGURE_ABI                                                                              \
	2 /* raised whenever the table, mg_plot_request, mg_figure_request or                      \
	     struct mg_fig changes */

/* A figure the command built (bode, modes), to write to out and describe. */
struct mg_figure_request {
	const char *cmd;            /* "bode": whose messages */
	const char *out;            /* .png, .svg or .pdf */
	const struct mg_fig *fig;   /* the caller's */
	double width_in, height_in; /* inches: 200 px each for a PNG, 72 pt for SVG and PDF */
};

/** Writes rq's figure whole, then says what is in it (figure_direct.c); an exit code. */
int mg_figure_write_file(const struct mg_figure_request *rq);

struct mg_figure_module {
	int abi;             /* MG_FIGURE_ABI of the module's build */
	const char *version; /* MG_VERSION of the module's build */
	int (*plot)(int argc, char **argv);
	int (*plot_csv)(const struct mg_plot_request *req);
	int (*figure)(const struct mg_figure_request *req);
};

/* The command and mg_plot_csv through the module (render_load.c). */
int mg_cmd_plot_lazy(int argc, char **argv);
int mg_plot_csv_lazy(const struct mg_plot_request *req);
int mg_figure_write_lazy(const struct mg_figure_request *req);

#endif
