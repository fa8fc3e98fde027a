/* The one symbol the renderer module exports (render_module.h). */
#include "render_module.h"

#ifndef MG_VERSION
#define MG_VERSION "unknown"
#endif

__attribute__((visibility("default"))) const struct mg_render_module mg_render_module = {
    MG_RENDER_ABI,
    MG_VERSION,
    mg_cmd_render,
};
