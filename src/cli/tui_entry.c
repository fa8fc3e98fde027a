/* The one symbol the explorer module exports (tui_module.h). */
#include "cli.h"
#include "tui_module.h"

#ifndef MG_VERSION
#define MG_VERSION "unknown"
#endif

__attribute__((visibility("default"))) const struct mg_tui_module mg_tui_module = {
    MG_TUI_ABI,
    MG_VERSION,
    mg_cmd_tui,
};
