/* Finding and opening scenes as people name them (scene_find.h). */
#define _XOPEN_SOURCE 700 /* realpath */
#include "scene_find.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef MG_DATADIR
#define MG_DATADIR "" /* no installed scenes: only $MAGLEV_DATA */
#endif
#ifndef MG_SOURCE_ROOT
#define MG_SOURCE_ROOT "" /* the source tree, for a binary run from its build folder */
#endif

void mg_self_exe(char *buf, size_t len, const char *fallback)
{
	ssize_t n = len > 1 ? readlink("/proc/self/exe", buf, len - 1) : -1;
	if (n > 0)
		buf[n] = '\0';
	else
		snprintf(buf, len, "%s", fallback ? fallback : "");
}

int mg_scene_dirs(char dirs[MG_SCENE_DIRS][MG_PATH_MAX])
{
	int n = 0;
	const char *data = getenv("MAGLEV_DATA");
	if (data && *data)
		snprintf(dirs[n++], MG_PATH_MAX, "%s/scenes", data);
	if (*MG_DATADIR)
		snprintf(dirs[n++], MG_PATH_MAX, "%s/scenes", MG_DATADIR);
	/* uninstalled, run from its build folder: the source tree's scenes */
	char exe[MG_PATH_MAX];
	mg_self_exe(exe, sizeof exe, "");
	char *slash = strrchr(exe, '/');
	if (*MG_SOURCE_ROOT && slash &&
	    (size_t)(slash - exe) + sizeof "/build.ninja" <= sizeof exe) {
		strcpy(slash, "/build.ninja");
		if (access(exe, F_OK) == 0)
			snprintf(dirs[n++], MG_PATH_MAX, "%s/scenes", MG_SOURCE_ROOT);
	}
	return n;
}

bool mg_scene_in_scene_dirs(const char *path)
{
	char folder[MG_PATH_MAX], real[MG_PATH_MAX], dirs[MG_SCENE_DIRS][MG_PATH_MAX];
	const char *slash = strrchr(path, '/');
	if (!slash)
		snprintf(folder, sizeof folder, ".");
	else
		snprintf(folder, sizeof folder, "%.*s", slash == path ? 1 : (int)(slash - path),
		         path);
	if (!realpath(folder, real))
		return false;
	int n = mg_scene_dirs(dirs);
	for (int d = 0; d < n; d++) {
		char shipped[MG_PATH_MAX];
		if (realpath(dirs[d], shipped) && strcmp(shipped, real) == 0)
			return true;
	}
	return false;
}

static bool is_file(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/*
 * NAME (no '/', no file here) in the scene folders, as given, then with
 * ".scene" added: the first that is a file goes to found.  Else false, with
 * every file tried listed in tried.
 */
static bool find_scene(const char *name, char *found, size_t found_len, char *tried,
                       size_t tried_len)
{
	char dirs[MG_SCENE_DIRS][MG_PATH_MAX];
	int n = mg_scene_dirs(dirs);
	bool has_ext = strlen(name) > 6 && strcmp(name + strlen(name) - 6, ".scene") == 0;
	size_t used = 0;
	tried[0] = '\0';
	for (int d = 0; d < n; d++)
		for (int ext = 0; ext < (has_ext ? 1 : 2); ext++) {
			int w = snprintf(found, found_len, "%s/%s%s", dirs[d], name,
			                 ext ? ".scene" : "");
			if (w > 0 && (size_t)w < found_len && is_file(found))
				return true;
			if (used < tried_len)
				used += (size_t)snprintf(tried + used, tried_len - used, "%s%s",
				                         used ? ", " : "", found);
		}
	found[0] = '\0';
	return false;
}

/* A message of our own into diags (the reader's are added by mg_scene_load). */
static void say(struct mg_diags *d, const char *text)
{
	if (d->n >= MG_DIAGS_MAX) {
		d->dropped++;
		return;
	}
	size_t n = strlen(text);
	if (n >= MG_DIAG_LEN)
		n = MG_DIAG_LEN - 1; /* a long path: the message's start */
	memcpy(d->text[d->n], text, n);
	d->text[d->n++][n] = '\0';
}

int mg_scene_open(struct mg_scene_args *args, struct mg_scene *scene, struct mg_diags *diags)
{
	char tried[2048] = "", text[MG_PATH_MAX * 2 + 2200];
	const char *asked = args->path;
	struct stat st;
	if (asked && stat(asked, &st) == 0 && S_ISDIR(st.st_mode)) {
		/* "maglev check dir" beside dir.scene: the scene, not the folder */
		int w = snprintf(args->found, sizeof args->found, "%s.scene", asked);
		if (w <= 0 || (size_t)w >= sizeof args->found || !is_file(args->found)) {
			snprintf(
			    text, sizeof text,
			    "maglev: %s: is a folder, not a scene file (and there is no %s.scene)",
			    asked, asked);
			say(diags, text);
			return 1;
		}
		args->path = args->found;
	}
	if (asked && !strchr(asked, '/') && access(asked, F_OK) != 0 && errno == ENOENT &&
	    find_scene(asked, args->found, sizeof args->found, tried, sizeof tried)) {
		args->path = args->found;
		args->installed = true;
	}
	*scene = mg_scene_default();
	int errors = mg_scene_load(args->path, args->sets, args->n_sets, scene, diags);
	if (errors && !args->installed && tried[0]) {
		snprintf(
		    text, sizeof text,
		    "maglev: no scene '%s' in the current folder, nor %s (maglev scenes lists the "
		    "installed ones)",
		    asked, tried);
		say(diags, text);
	}
	if (!errors)
		mg_scene_notes(scene, args->path ? args->path : "(defaults)", diags);
	return errors;
}
