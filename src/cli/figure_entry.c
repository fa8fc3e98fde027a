/* The one symbol the figure module exports (figure_module.h). */
#include "figure_module.h"

#ifndef MG_VERSION
#define MG_VERSION "unknown"
#endif

__attribute__((visibility("default"))) const struct mg_figure_module mg_figure_module = {
    MG_FIGURE_ABI, MG_VERSION, mg_cmd_plot, mg_plot_csv, mg_figure_write_file,
};
