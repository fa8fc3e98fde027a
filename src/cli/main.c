/* maglev: the command line face over the solver core. */
#include "cli.h"
#include "help.h"
#include "output.h"
#if MG_HAVE_RENDER
#include "render_module.h"
#endif
#if MG_HAVE_FIGURES
#include "figure_module.h"
#endif
#if MG_HAVE_TUI
#include "tui_module.h"
#endif

#include <errno.h>
#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef MG_VERSION
#define MG_VERSION "unknown"
#endif

static int cmd_version(int argc, char **argv)
{
	(void)argv;
	if (argc > 1) {
		fprintf(stderr, "usage: maglev version\n");
		return MG_EXIT_USAGE;
	}
	printf("maglev %s\n", MG_VERSION);
	return MG_EXIT_OK;
}

/* The one table of commands: a new command is a row here, its help a row in help.c. */
static const struct command {
	const char *name;
	int (*run)(int argc, char **argv); /* argv[0] is the command's name; NULL: not built */
	const char *missing;               /* what a build without it lacks */
} commands[] = {
    {"run", mg_cmd_run, NULL},
    {"check", mg_cmd_check, NULL},
    {"sweep", mg_cmd_sweep, NULL},
    {"merge", mg_cmd_merge, NULL},
    {"study", mg_cmd_study, NULL},
    {"tune", mg_cmd_tune, NULL},
    {"poles", mg_cmd_poles, NULL},
    {"modes", mg_cmd_modes, NULL},
    {"bode", mg_cmd_bode, NULL},
#if MG_HAVE_RENDER
    {"render", mg_cmd_render_lazy, NULL},
#else
    {"render", NULL,
     "renderer (needs osmesa or egl, libpng, freetype2, cglm: meson setup "
     "-Drender=enabled)"},
#endif
#if MG_HAVE_FIGURES
    {"plot", mg_cmd_plot_lazy, NULL},
#else
    {"plot", NULL, "figures (needs cairo, libcairo2-dev: meson setup -Dfigures=enabled)"},
#endif
#if MG_HAVE_TUI
    {"tui", mg_cmd_tui_lazy, NULL},
#else
    {"tui", NULL, "terminal explorer (needs ncursesw: meson setup -Dtui=enabled)"},
#endif
    {"params", mg_cmd_params, NULL},
    {"scenes", mg_cmd_scenes, NULL},
    {"version", cmd_version, NULL},
    {"help", mg_cmd_help, NULL},
};

static int dispatch(int argc, char **argv);

int main(int argc, char **argv)
{
	int rc = dispatch(argc, argv);
	/* What went to standard output (a sweep's rows, a summary, a listing)
	 * must have arrived: a full disk or a closed stdout is an output failure. */
	errno = 0;
	if (fflush(stdout) != 0 || ferror(stdout)) {
		fprintf(stderr, "maglev: standard output: write failed%s%s\n", errno ? ": " : "",
		        errno ? strerror(errno) : "");
		if (rc != MG_EXIT_INTERRUPTED)
			rc = MG_EXIT_IO;
	}
	return rc;
}

static int dispatch(int argc, char **argv)
{
	setlocale(LC_ALL, "");
	setlocale(LC_NUMERIC, "C"); /* numbers in files and output are always C-locale */
	if (argc < 2) {
#if MG_HAVE_TUI
		/* in a terminal, no command opens the explorer on the default scene */
		if (isatty(STDIN_FILENO) && isatty(STDOUT_FILENO))
			return mg_cmd_tui_lazy(argc, argv);
#endif
		mg_usage(stderr);
		return MG_EXIT_USAGE;
	}
	const char *cmd = argv[1];
	if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0)
		cmd = "help";
	if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0)
		cmd = "version";
	/* COMMAND --help anywhere: that command's help, not a run */
	for (int i = 2; i < argc; i++)
		if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
			const struct mg_help *h = mg_help_find(cmd);
			if (!h)
				break; /* unknown command: said below */
			mg_help_print(stdout, h);
			return MG_EXIT_OK;
		}
	for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
		const struct command *c = &commands[i];
		if (strcmp(cmd, c->name) != 0)
			continue;
		if (!c->run) {
			fprintf(stderr, "maglev: this build has no %s\n", c->missing);
			return MG_EXIT_USAGE;
		}
		return c->run(argc - 1, argv + 1);
	}
	fprintf(stderr, "maglev: unknown command '%s'\n\n", cmd);
	mg_usage(stderr);
	return MG_EXIT_USAGE;
}
