/*
 * What an existing output file holds, for run and sweep before they replace
 * it (README "Outputs that are inputs"): a scene someone edited, or a sweep's
 * rows, is work that a mistyped --csv would lose.  A run's CSV or JSON is not:
 * rerunning over it is what people do.
 */
#include "output.h"
#include "sweep_file.h"

#include <ctype.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

enum { HELD_SCAN_MAX = 1 << 16 }; /* bytes read looking for a scene's first section */

enum held { HELD_OTHER, HELD_SCENE, HELD_SWEEP };

static bool ends_with(const char *s, const char *tail)
{
	size_t n = strlen(s), m = strlen(tail);
	return n >= m && strcmp(s + n - m, tail) == 0;
}

/* Whether the first line of f that is not blank or a ';' or '#' comment is "[name]". */
static bool first_is_section(FILE *f)
{
	int c;
	long read = 0;
	bool at_start = true, comment = false;
	while ((c = getc(f)) != EOF && read++ < HELD_SCAN_MAX) {
		if (c == '\n') {
			at_start = true, comment = false;
			continue;
		}
		if (comment || (at_start && isspace(c)))
			continue;
		if (at_start && (c == ';' || c == '#')) {
			comment = true;
			continue;
		}
		if (c != '[')
			return false;
		while ((c = getc(f)) != EOF && c != '\n' && c != ']' && read++ < HELD_SCAN_MAX)
			if (!isalnum(c) && c != '_' && c != '.')
				return false;
		return c == ']';
	}
	return false;
}

/* Whether line 2 of f (after a line 1 of any length) is a sweep's identity line. */
static bool second_is_ident(FILE *f)
{
	int c;
	while ((c = getc(f)) != EOF && c != '\n')
		;
	const char *ident = MG_SWEEP_IDENT;
	for (size_t k = 0; ident[k]; k++)
		if (getc(f) != (unsigned char)ident[k])
			return false;
	return true;
}

/* The rows after the identity line (f within it): lines that are not comments. */
static long count_rows(FILE *f)
{
	long rows = 0;
	int c;
	bool at_start = false, row = false;
	while ((c = getc(f)) != EOF) {
		if (at_start && c != '#' && c != '\n')
			row = true;
		at_start = c == '\n';
		if (at_start && row)
			rows++, row = false;
	}
	return rows + row; /* a last row cut before its newline */
}

static enum held what_file_holds(const char *path, long *rows)
{
	struct stat st;
	if (strcmp(path, "-") == 0 || stat(path, &st) != 0 || !S_ISREG(st.st_mode))
		return HELD_OTHER; /* stdout, none yet, or a device, FIFO or folder: not looked into
		                    */
	FILE *f = fopen(path, "r");
	if (!f)
		return ends_with(path, ".scene") ? HELD_SCENE : HELD_OTHER;
	enum held h = HELD_OTHER;
	if (second_is_ident(f)) {
		h = HELD_SWEEP;
		*rows = count_rows(f);
	} else if (ends_with(path, ".scene") || (rewind(f), first_is_section(f)))
		h = HELD_SCENE;
	fclose(f);
	return h;
}

bool mg_refuse_replacing(const char *cmd, const char *option, const char *out, bool sweep_ok,
                         const char *sweep_hint)
{
	long rows = 0;
	enum held h = out ? what_file_holds(out, &rows) : HELD_OTHER;
	if (h == HELD_SCENE) {
		fprintf(stderr, "maglev %s: %s %s holds a scene; choose another file\n", cmd,
		        option, out);
		return true;
	}
	if (h == HELD_SWEEP && !sweep_ok) {
		fprintf(stderr, "maglev %s: %s %s holds %ld row%s of a sweep: %s\n", cmd, option,
		        out, rows, rows == 1 ? "" : "s",
		        sweep_hint ? sweep_hint : "choose another file");
		return true;
	}
	return false;
}
