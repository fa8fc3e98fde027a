/*
 * Opening the renderer and figure modules on first use (render_module.h,
 * figure_module.h).  Each exports one table whose first two members are its
 * ABI and the maglev version it was built for.
 */
#include "cli.h"
#include "figure_module.h"
#include "output.h"
#include "render_module.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef MG_MODULE_DIR
#define MG_MODULE_DIR "" /* not installed: only beside the program */
#endif
#ifndef MG_VERSION
#define MG_VERSION "unknown"
#endif

/* what every module's table starts with */
struct module_head {
	int abi;
	const char *version;
};

struct module_kind {
	const char *file, *symbol, *what; /* "maglev-render.so", "mg_render_module", "renderer" */
	int abi;
	const void *table; /* once opened */
};

/* The places to look: $MAGLEV_MODULE_DIR alone if it is set, else beside the program (a
 * build folder), then MG_MODULE_DIR (installed). */
static int candidates(const char *file, char out[3][MG_PATH_MAX])
{
	int n = 0;
	const char *env = getenv("MAGLEV_MODULE_DIR");
	if (env && *env) {
		snprintf(out[n++], MG_PATH_MAX, "%.*s/%s", MG_PATH_MAX / 2, env, file);
		return n;
	}
	char exe[MG_PATH_MAX];
	mg_self_exe(exe, sizeof exe, "");
	char *slash = strrchr(exe, '/');
	if (slash) {
		*slash = '\0';
		snprintf(out[n++], MG_PATH_MAX, "%.*s/%s", MG_PATH_MAX / 2, exe, file);
	}
	if (*MG_MODULE_DIR)
		snprintf(out[n++], MG_PATH_MAX, "%s/%s", MG_MODULE_DIR, file);
	return n;
}

/* Why dlopen failed, in a user's words: a library the module needs, or the module itself. */
static void explain(const char *cmd, const struct module_kind *k, const char *path, const char *why)
{
	fprintf(stderr, "maglev %s: cannot load the %s %s: %s\n", cmd, k->what, path, why);
	static const struct {
		const char *lib, *package;
	} libs[] = {{"libOSMesa", "libosmesa6"},        {"libEGL", "libegl1"},
	            {"libpng", "libpng16-16"},          {"libfreetype", "libfreetype6"},
	            {"libcairo", "libcairo2"},          {"libpixman", "libpixman-1-0"},
	            {"libfontconfig", "libfontconfig1"}};
	for (size_t i = 0; i < sizeof libs / sizeof libs[0]; i++)
		if (strstr(why, libs[i].lib)) {
			fprintf(stderr, "  install its library: apt-get install %s\n",
			        libs[i].package);
			return;
		}
}

static const void *module_open(struct module_kind *k, const char *cmd)
{
	if (k->table)
		return k->table;
	char path[3][MG_PATH_MAX];
	int n = candidates(k->file, path);
	for (int i = 0; i < n; i++) {
		FILE *f = fopen(path[i], "rb");
		if (!f)
			continue;
		fclose(f);
		void *h = dlopen(path[i], RTLD_NOW | RTLD_LOCAL);
		if (!h) {
			const char *why = dlerror();
			explain(cmd, k, path[i], why ? why : "unknown error");
			return NULL;
		}
		const struct module_head *m = dlsym(h, k->symbol);
		if (!m || m->abi != k->abi || strcmp(m->version, MG_VERSION) != 0) {
			fprintf(stderr,
			        "maglev %s: %s is not the %s of this maglev %s (%s%s): reinstall "
			        "maglev\n",
			        cmd, path[i], k->what, MG_VERSION, m ? "version " : "no ",
			        m ? m->version : k->symbol);
			dlclose(h);
			return NULL;
		}
		k->table = m; /* kept open for the process */
		return m;
	}
	fprintf(stderr, "maglev %s: the %s module %s is missing: looked in", cmd, k->what, k->file);
	for (int i = 0; i < n; i++) {
		char *slash = strrchr(path[i], '/');
		fprintf(stderr, "%s %.*s", i ? "," : "", slash ? (int)(slash - path[i]) : 0,
		        path[i]);
	}
	fprintf(stderr, " (set MAGLEV_MODULE_DIR, or reinstall maglev)\n");
	return NULL;
}

#if MG_HAVE_RENDER
static struct module_kind render_kind = {"maglev-render.so", "mg_render_module", "renderer",
                                         MG_RENDER_ABI, NULL};

const struct mg_render_module *mg_render_open(const char *cmd)
{
	return module_open(&render_kind, cmd);
}

int mg_cmd_render_lazy(int argc, char **argv)
{
	const struct mg_render_module *m = mg_render_open("render");
	return m ? m->render(argc, argv) : MG_EXIT_IO;
}
#endif

#if MG_HAVE_FIGURES
static struct module_kind figure_kind = {"maglev-figure.so", "mg_figure_module", "figures",
                                         MG_FIGURE_ABI, NULL};

int mg_cmd_plot_lazy(int argc, char **argv)
{
	const struct mg_figure_module *m = module_open(&figure_kind, "plot");
	return m ? m->plot(argc, argv) : MG_EXIT_IO;
}

int mg_plot_csv_lazy(const struct mg_plot_request *req)
{
	const struct mg_figure_module *m = module_open(&figure_kind, "plot");
	return m ? m->plot_csv(req) : MG_EXIT_IO;
}
#endif
