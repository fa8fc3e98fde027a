/* The renderer's command (maglev render) and what it shares with the others. */
#ifndef MG_RENDER_CLI_H
#define MG_RENDER_CLI_H

#include <stdbool.h>

int mg_cmd_render(int argc, char **argv);

/** Prints why, and returns false, if dir is not an existing folder we may write into. */
bool mg_check_out_dir(const char *cmd, const char *dir);

#endif
