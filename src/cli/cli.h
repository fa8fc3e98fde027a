/* The command line's subcommands. */
#ifndef MG_CLI_H
#define MG_CLI_H

#include "mg.h"
#include "scene_find.h" /* struct mg_scene_args */

#include <stdbool.h>
#include <stdio.h>

/**
 * Consumes "--set k=v" / "--set=k=v" at argv[*i] into args; returns 1 if it
 * took the argument, 0 if not, -1 on a usage error (message printed).
 */
int mg_take_set(struct mg_scene_args *args, int argc, char **argv, int *i);
/**
 * Consumes option NAME at argv[*i] with its value ("NAME VALUE" or
 * "NAME=VALUE") into *slot: 1 if it took it, 0 if argv[*i] is another
 * argument, -1 with a message ("maglev CMD: --csv needs a file name") if the
 * value is missing or NAME was given before (*slot already set).  what names
 * the value in that message: "a file name", "a number".
 */
int mg_take_value(const char *cmd, const char *name, const char *what, int argc, char **argv,
                  int *i, const char **slot);
/*
 * One option of a command, for mg_scan(): "NAME VALUE" / "NAME=VALUE" into
 * *value (what names the value in messages), a flag (what NULL) into *flag,
 * or, with list, a repeatable one (up to max values, counted in *count).
 */
struct mg_opt {
	const char *name, *what;
	const char **value;
	bool *flag;
	const char **list;
	int *count, max;
	const char *alias; /* "-q" for --quiet, or NULL */
	char *tags, tag;   /* a list shared by two options: tags[k] says whose value k is */
};
#define MG_OPT_END                                                                                 \
	{                                                                                          \
		NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL, NULL, 0                               \
	}

/**
 * The option scanner every command uses: argv[1..] taken as --set k=v (into
 * args, if not NULL), the options of opts (ended by MG_OPT_END), and plain
 * arguments: with rest NULL the first is the scene (args->path), else up to
 * max_rest of them go to rest (*n_rest counts them).  An unknown option, a
 * value missing or given twice, or an argument too many is said
 * ("maglev CMD: ...") and gives MG_EXIT_USAGE; else MG_EXIT_OK.
 */
int mg_scan(const char *cmd, int argc, char **argv, struct mg_scene_args *args,
            const struct mg_opt *opts, const char **rest, int max_rest, int *n_rest);

/** "WIDTHxHEIGHT" in px (not range-checked beyond 0..1e6). */
bool mg_parse_size(const char *s, int *w, int *h);
/** A finite decimal number, the whole string, read strictly (no hex, nan or inf). */
bool mg_parse_real(const char *s, double *out);
/**
 * Reads --jobs N (a whole number 1..MG_POOL_MAX_THREADS) into *threads.  On a
 * bad value says so on stderr, "maglev CMD: --jobs: ...", and returns false.
 */
bool mg_parse_jobs(const char *cmd, const char *text, int *threads);
/**
 * Reads the scene and applies the overrides; prints every error; returns an
 * exit code.  A path that names no file and has no '/' is looked for in the
 * scene folders, as given and with ".scene" added: $MAGLEV_DATA/scenes, then
 * MG_DATADIR/scenes (where meson installs them).  If found there, args->path
 * is set to args->found and args->installed to true; if not, the message
 * names every file tried.
 */
int mg_load_scene(struct mg_scene_args *args, struct mg_scene *scene);

int mg_cmd_run(int argc, char **argv);
int mg_cmd_params(int argc, char **argv);
int mg_cmd_check(int argc, char **argv);
int mg_cmd_poles(int argc, char **argv);
int mg_cmd_modes(int argc, char **argv);
int mg_cmd_bode(int argc, char **argv);
int mg_cmd_sweep(int argc, char **argv);
int mg_cmd_merge(int argc, char **argv);
int mg_cmd_tune(int argc, char **argv);
int mg_cmd_study(int argc, char **argv);
int mg_cmd_scenes(int argc, char **argv);
int mg_cmd_tui(int argc, char **argv); /* cmd_tui.c, in maglev-tui.so (tui_module.h) */

void mg_usage(FILE *f);

#endif
