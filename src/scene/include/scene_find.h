/*
 * Finding a scene as a person names it, and reading it with its overrides:
 * a path, a folder beside its .scene, or a bare name looked for in the scene
 * folders ($MAGLEV_DATA/scenes, the installed share/maglev/scenes, and for a
 * maglev run from its build folder the source tree's scenes/).  Every face
 * loads scenes this way; nothing here prints: messages come back in diags.
 */
#ifndef MG_SCENE_FIND_H
#define MG_SCENE_FIND_H

#include "scene_io.h"

#include <stdbool.h>
#include <stddef.h>

enum { MG_SCENE_DIRS = 3, MG_PATH_MAX = 4096, MG_MAX_SETS = 128 };

/* A scene as asked for: SCENE [--set k=v ...]. */
struct mg_scene_args {
	const char *path;
	const char *sets[MG_MAX_SETS];
	int n_sets;
	bool installed;          /* the path was found in a scene folder (then path is found) */
	char found[MG_PATH_MAX]; /* that file */
};

/** The folders a bare scene name is looked for in, in order; returns how many. */
int mg_scene_dirs(char dirs[MG_SCENE_DIRS][MG_PATH_MAX]);

/**
 * Resolves args->path as described above (NULL: the defaults), reads it over
 * mg_scene_default() and applies the overrides (mg_scene_load), then notes
 * what will not be used (mg_scene_notes).  Errors, then notes, are appended
 * to *diags, with which files were tried when a name was not found.
 * Returns the number of errors (0: *scene is good).
 */
int mg_scene_open(struct mg_scene_args *args, struct mg_scene *scene, struct mg_diags *diags);

/**
 * True if path (which need not exist) is in one of the scene folders
 * (mg_scene_dirs: $MAGLEV_DATA/scenes, the installed ones, the source
 * tree's), by the real path of its folder: a shipped scene, not the user's
 * to write over, whatever name reached it.
 */
bool mg_scene_in_scene_dirs(const char *path);

/** This program's own file (/proc/self/exe), or fallback if that cannot be read. */
void mg_self_exe(char *buf, size_t len, const char *fallback);

#endif
