/*
 * The command line's help: one table of commands (synopsis, meaning,
 * options with their units, examples, exit codes) that drives the general
 * usage (mg_usage, cli.h), `maglev help COMMAND` and `maglev COMMAND
 * --help`.  docs/maglev.1 says the same by hand and assets/maglev.bash
 * completes the same options; tests/test_install.sh checks both against it.
 */
#ifndef MG_HELP_H
#define MG_HELP_H

#include <stdio.h>

struct mg_help;

/** The help of one command, or NULL if there is no such command. */
const struct mg_help *mg_help_find(const char *command);

/** The whole help of one command (from mg_help_find, not NULL) to f. */
void mg_help_print(FILE *f, const struct mg_help *h);

/** maglev help [COMMAND]: the usage, or one command's help; exit 2 for an unknown command. */
int mg_cmd_help(int argc, char **argv);

#endif
