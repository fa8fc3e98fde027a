/* maglev check, maglev scenes, maglev params: scenes and their keys as text. */
#include "cli.h"
#include "output.h"
#include "scene_io.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int by_name(const struct dirent **a, const struct dirent **b)
{
	return strcmp((*a)->d_name, (*b)->d_name);
}

static int is_scene_entry(const struct dirent *e)
{
	size_t n = strlen(e->d_name);
	return n > 6 && strcmp(e->d_name + n - 6, ".scene") == 0;
}

/* The leading comment's first paragraph, its lines joined, without ';' or '#'. */
static void scene_comment(FILE *f, char *text, size_t len)
{
	size_t k = 0;
	text[0] = '\0';
	char line[512];
	bool begun = false;
	while (fgets(line, sizeof line, f)) {
		const char *p = line + strspn(line, " \t");
		if (!begun && (*p == '\n' || *p == '\r'))
			continue; /* blank lines before the comment */
		if (*p != ';' && *p != '#')
			break;
		p += strspn(p, ";# \t");
		int n = (int)strcspn(p, "\r\n");
		if (n == 0 && begun)
			break; /* the paragraph's end */
		int w = snprintf(text + k, len - k, "%s%.*s", k ? " " : "", n, p);
		if (w < 0 || (size_t)w >= len - k)
			break;
		k += (size_t)w;
		begun = true;
	}
}

/* Whether the '.' at text + i ends a sentence: a blank or the end after it, not after an
 * abbreviation ("Sec. 6.1", "Eq. 27", "e.g. a") nor before a digit or a small letter. */
static bool sentence_end(const char *text, size_t i)
{
	static const char *abbrev[] = {"Sec", "sec", "Eq",  "Eqs", "Fig", "Figs",
	                               "Ref", "No",  "e.g", "i.e", "cf",  "vs"};
	if (text[i + 1] == '\0')
		return true;
	if (text[i + 1] != ' ' || isdigit((unsigned char)text[i + 2]) ||
	    islower((unsigned char)text[i + 2]))
		return false;
	size_t w = i;
	while (w > 0 && text[w - 1] != ' ' && text[w - 1] != '(')
		w--;
	for (size_t a = 0; a < sizeof abbrev / sizeof abbrev[0]; a++)
		if (strlen(abbrev[a]) == i - w && strncmp(text + w, abbrev[a], i - w) == 0)
			return false;
	return true;
}

/* The first sentence of the scene's leading comment; "" if none. */
static void scene_title(const char *path, char *title, size_t len)
{
	title[0] = '\0';
	FILE *f = fopen(path, "r");
	if (!f)
		return;
	scene_comment(f, title, len);
	fclose(f);
	for (size_t i = 0; title[i]; i++)
		if (title[i] == '.' && sentence_end(title, i)) {
			title[i + 1] = '\0';
			break;
		}
}

/* Writes text from column col on, wrapped at width columns, its next lines from col. */
static void print_wrapped(const char *text, int col, int width)
{
	int at = col;
	for (const char *p = text; *p;) {
		p += strspn(p, " ");
		int n = (int)strcspn(p, " ");
		if (n == 0)
			break;
		if (at > col && at + 1 + n > width) {
			printf("\n%*s", col, "");
			at = col;
		} else if (at > col) {
			putchar(' ');
			at++;
		}
		printf("%.*s", n, p);
		at += n;
		p += n;
	}
	putchar('\n');
}

int mg_cmd_scenes(int argc, char **argv)
{
	(void)argv;
	if (argc > 1) {
		fprintf(stderr, "usage: maglev scenes\n");
		return MG_EXIT_USAGE;
	}
	char dirs[MG_SCENE_DIRS][MG_PATH_MAX];
	int n_dirs = mg_scene_dirs(dirs), listed = 0;
	for (int d = 0; d < n_dirs; d++) {
		struct dirent **names;
		int n = scandir(dirs[d], &names, is_scene_entry, by_name);
		if (n < 0)
			continue;
		printf("%s%s:\n", listed ? "\n" : "", dirs[d]);
		for (int i = 0; i < n; i++) {
			char path[8192], title[1024] = "";
			int w = snprintf(path, sizeof path, "%s/%s", dirs[d], names[i]->d_name);
			if (w > 0 && (size_t)w < sizeof path)
				scene_title(path, title, sizeof title);
			int len = (int)strlen(names[i]->d_name) - 6;
			int col = 2 + (len > 16 ? len : 16) + 1;
			printf("  %-*.*s ", len > 16 ? len : 16, len, names[i]->d_name);
			print_wrapped(title, col, col > 60 ? col + 20 : 79);
			free(names[i]);
		}
		free(names);
		listed++;
	}
	if (!listed) {
		fprintf(stderr, "maglev scenes: no installed scenes (looked in");
		for (int d = 0; d < n_dirs; d++)
			fprintf(stderr, " %s", dirs[d]);
		fprintf(stderr, "%s; MAGLEV_DATA=DIR looks in DIR/scenes first)\n",
		        n_dirs ? "" : " nothing");
	}
	return MG_EXIT_OK;
}

int mg_cmd_params(int argc, char **argv)
{
	(void)argv;
	if (argc > 1) {
		fprintf(stderr, "usage: maglev params\n");
		return MG_EXIT_USAGE;
	}
	mg_params_print(stdout);
	return MG_EXIT_OK;
}

/* A file profile's samples as checked (M-4.6): what is read, what the run uses. */
static void print_rail_file(const struct mg_scene *s)
{
	const struct mg_rail_samples *smp = s->irregularity.samples;
	if (!smp || smp->n < 2)
		return;
	double widest = 0.0, from, to;
	for (int i = 1; i < smp->n; i++)
		widest = fmax(widest, smp->x[i] - smp->x[i - 1]);
	mg_rail_range(s, &from, &to);
	printf("  irregularity.file: %s: %d samples, x = %g to %g m, spacing <= %g m "
	       "(limit wavelength_min / %g = %g m), fnv1a64 %016" PRIx64 "\n",
	       smp->path, smp->n, smp->x[0], smp->x[smp->n - 1], widest, MG_SAMPLES_PER_WAVELENGTH,
	       s->irregularity.wavelength_min / MG_SAMPLES_PER_WAVELENGTH, smp->checksum);
	printf("  the run reads it from x = 0 to %g m (cubic Hermite, tapered over %g m); a file "
	       "that ends before that is refused\n",
	       to, s->irregularity.taper);
}

int mg_cmd_check(int argc, char **argv)
{
	struct mg_scene_args args = {0};
	const char *write = NULL;
	const struct mg_opt opts[] = {{.name = "--write", .what = "a file name", .value = &write},
	                              MG_OPT_END};
	if (mg_scan("check", argc, argv, &args, opts, NULL, 0, NULL))
		return MG_EXIT_USAGE;
	if (!args.path) {
		fprintf(stderr, "usage: maglev check SCENE [--set k=v ...] [--write FILE]\n");
		return MG_EXIT_USAGE;
	}
	struct mg_scene scene;
	int rc = mg_load_scene(&args, &scene);
	if (rc)
		return rc;
	/* --write lists every key anew, without the file's comments and layout */
	struct mg_input in[2];
	mg_scene_inputs(args.path, &scene, in);
	if (mg_refuse_input("check", "--write", write, &in[1], 1, NULL) ||
	    mg_refuse_input("check", "--write", write, &in[0], 1,
	                    "writing it would drop its comments; write to another file (or use "
	                    "maglev tune --write, which keeps them, for gains)"))
		return MG_EXIT_USAGE;
	if (write) {
		char err[512];
		if (mg_scene_write(write, &scene, err, sizeof err) != 0) {
			fprintf(stderr, "maglev: %s\n", err);
			return MG_EXIT_IO;
		}
	}
	printf("%s: ok\n", args.path);
	print_rail_file(&scene);
	return MG_EXIT_OK;
}
