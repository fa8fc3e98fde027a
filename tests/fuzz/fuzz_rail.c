/*
 * Fuzz target for the rail file reader (irregularity.profile = file, src/scene/rail_file.c,
 * docs/model.md M-4.6).
 *
 * Input: the bytes of a profile CSV ("x [m],r [mm]" then "x,r" lines).  They are written
 * to a file that a small scene names (one 2 m span, a 2 m car, wavelength_min 16 m: the
 * run reads the rail from 0 to 6 m at a spacing of at most 2 m, so that short inputs can
 * pass mg_scene_check), and the scene is read.  What must hold for every input:
 *
 *   - no crash, no leak, no undefined behaviour (the sanitizers);
 *   - a refusal: no samples, and every message printable text; the file's own messages
 *     are "FILE:LINE: what" with 1 <= LINE <= the input's lines, or "FILE: what" for the
 *     whole file, and the scene's "SCENE:LINE: irregularity.file: ... refused" follows;
 *   - an accepted file: one sample per line after the header (no blank line is taken),
 *     at least 2, each field a decimal number as scene files take them (no hex, no
 *     "inf"; checked here by a parser of its own, and x its value), x and r finite, x
 *     strictly increasing, the checksum FNV-1a 64 of the input's bytes, sample 0 on
 *     line 2;
 *   - a file read but refused by the scene (too coarse, too short): mg_scene_check's
 *     problems, said at the scene's line;
 *   - an accepted scene (mg_scene_check): the rail the run reads is finite, with a finite
 *     slope, over the whole stretch the run reads, and passes through every sample past
 *     the taper (a cubic Hermite at its node is the node's value).
 *
 * Built as fuzz_scene.c is (tests/fuzz/meson.build): for libFuzzer, and with replay.c for
 * the test suite, which replays corpus_rail/ and regressions_rail/.
 */
#include "fuzz_util.h"
#include "harness.h"
#include "mg.h"
#include "scene_io.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifdef MG_FUZZ_REPLAY /* beside fuzz_scene.c's in the one replay binary (replay.c) */
#define LLVMFuzzerTestOneInput mg_fuzz_rail_one
#endif
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The reader stops at MG_RAIL_FILE_MAX_BYTES; inputs are cut well before, for speed. */
enum { MAX_INPUT = 1 << 16, EVAL_POINTS = 257 };

#define require(cond)                                                                              \
	do {                                                                                       \
		if (!(cond)) {                                                                     \
			fprintf(stderr, "fuzz_rail: %s:%d: failed: %s\n", __FILE__, __LINE__,      \
			        #cond);                                                            \
			abort();                                                                   \
		}                                                                                  \
	} while (0)

static char dir[64], path[128];

/* The folder for the input's file, made once (removed at exit). */
static void cleanup(void)
{
	if (path[0])
		unlink(path);
	if (dir[0])
		rmdir(dir);
}

static void make_dir(void)
{
	if (dir[0])
		return;
	snprintf(dir, sizeof dir, "/tmp/fuzz_rail.XXXXXX");
	require(mkdtemp(dir) != NULL);
	snprintf(path, sizeof path, "%s/rail.csv", dir);
	atexit(cleanup);
}

/* The input's lines: its newlines, and one more if the last byte is not one. */
static int count_lines(const uint8_t *data, size_t size)
{
	int n = 0;
	for (size_t i = 0; i < size; i++)
		n += data[i] == '\n';
	return n + (size > 0 && data[size - 1] != '\n');
}

static uint64_t fnv1a(const uint8_t *data, size_t size)
{
	uint64_t h = 0xcbf29ce484222325ull;
	for (size_t i = 0; i < size; i++)
		h = (h ^ data[i]) * 0x100000001b3ull;
	return h;
}

/* A refusal: each message printable; the file's say where, then the scene's. */
static void check_refusal(const struct mg_diags *d, int lines)
{
	require(d->n >= 1 && d->n <= MG_DIAGS_MAX);
	size_t plen = strlen(path);
	bool file_said = false, scene_said = false;
	for (int i = 0; i < d->n; i++) {
		const char *t = d->text[i];
		require(memchr(t, '\0', MG_DIAG_LEN) != NULL);
		require(printable_utf8(t));
		if (strncmp(t, "fuzz-rail:", 10) == 0) {
			scene_said = scene_said || (file_said && strstr(t, "irregularity.file: "));
			continue;
		}
		require(strncmp(t, path, plen) == 0 && t[plen] == ':');
		const char *rest = t + plen + 1;
		if (rest[0] != ' ') { /* FILE:LINE: what */
			char *end;
			long line = strtol(rest, &end, 10);
			require(end != rest && *end == ':' && end[1] == ' ' && end[2] != '\0');
			require(line >= 1 && line <= (lines > 0 ? lines : 1));
		} else { /* FILE: what (the whole file) */
			require(rest[1] != '\0');
		}
		file_said = true;
	}
	require(file_said && scene_said);
}

/* Whether [p, end) is a decimal number as scene files take it, blanks around it allowed:
 * [+-] digits [. digits] [e [+-] digits], a digit somewhere before the exponent. */
static bool strict_decimal(const char *p, const char *end)
{
	while (p < end && (*p == ' ' || *p == '\t'))
		p++;
	while (end > p && (end[-1] == ' ' || end[-1] == '\t'))
		end--;
	if (p < end && (*p == '+' || *p == '-'))
		p++;
	int digits = 0;
	for (; p < end && *p >= '0' && *p <= '9'; p++)
		digits++;
	if (p < end && *p == '.')
		for (p++; p < end && *p >= '0' && *p <= '9'; p++)
			digits++;
	if (digits == 0)
		return false;
	if (p < end && (*p == 'e' || *p == 'E')) {
		p++;
		if (p < end && (*p == '+' || *p == '-'))
			p++;
		int e = 0;
		for (; p < end && *p >= '0' && *p <= '9'; p++)
			e++;
		if (e == 0)
			return false;
	}
	return p == end;
}

/* Sample line k of the input (0-based after the header, so line k + 2): both fields decimal
 * numbers, x the value read. */
static void check_line(const struct mg_rail_samples *s, int k, const char *line, size_t len)
{
	if (len > 0 && line[len - 1] == '\r')
		len--;
	const char *comma = memchr(line, ',', len);
	require(comma != NULL);
	require(strict_decimal(line, comma) && strict_decimal(comma + 1, line + len));
	char x[256];
	size_t n = (size_t)(comma - line);
	require(n < sizeof x);
	memcpy(x, line, n);
	x[n] = '\0';
	require(strtod(x, NULL) == s->x[k]);
}

/* An accepted file: the samples are the input's lines, finite, x rising. */
static void check_samples(const struct mg_rail_samples *s, const uint8_t *data, size_t size,
                          int lines)
{
	require(s->n >= 2);
	require(s->n == lines - 1);
	require(s->first_line == 2);
	require(strcmp(s->path, path) == 0);
	require(s->checksum == fnv1a(data, size));
	for (int i = 0; i < s->n; i++) {
		require(isfinite(s->x[i]) && isfinite(s->r[i]));
		require(i == 0 || s->x[i] > s->x[i - 1]);
	}
	const char *p = memchr(data, '\n', size), *end = (const char *)data + size;
	for (int k = 0; p && p + 1 < end; k++) { /* the lines after the header */
		const char *line = p + 1, *nl = memchr(line, '\n', (size_t)(end - line));
		require(k < s->n);
		check_line(s, k, line, (size_t)((nl ? nl : end) - line));
		p = nl;
	}
}

/* An accepted scene: the rail the run reads is finite and passes through the samples. */
static void check_rail(const struct mg_scene *sc)
{
	const struct mg_rail_samples *s = sc->irregularity.samples;
	struct mg_rail *rail = mg_rail_for_scene(sc);
	require(rail != NULL);
	double from, to, r, r_x;
	mg_rail_range(sc, &from, &to);
	for (int k = 0; k < EVAL_POINTS; k++) {
		double x = from + (to - from) * k / (EVAL_POINTS - 1);
		mg_rail_eval(rail, x, &r, &r_x);
		require(isfinite(r) && isfinite(r_x));
	}
	for (int i = 0; i < s->n; i++) {
		if (s->x[i] < sc->irregularity.taper || s->x[i] > to)
			continue;
		mg_rail_eval(rail, s->x[i], &r, &r_x);
		require(isfinite(r_x));
		require(r == s->r[i]);
	}
	mg_rail_destroy(rail);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	if (size > MAX_INPUT)
		size = MAX_INPUT;
	make_dir();
	FILE *f = fopen(path, "wb");
	require(f != NULL);
	require(fwrite(data, 1, size, f) == size && fclose(f) == 0);

	char text[512];
	snprintf(text, sizeof text,
	         "[guideway]\nspans = 1\nspan_length = 2 m\n[vehicle]\nlength = 2 m\n"
	         "[irregularity]\nprofile = file\nwavelength_min = 16 m\ntaper = 1 m\nfile = %s\n",
	         path);
	struct mg_scene scene = mg_scene_default();
	struct mg_diags diags;
	mg_diags_init(&diags);
	int errors = mg_scene_read_string(text, "fuzz-rail", &scene, &diags);
	int lines = count_lines(data, size);
	const struct mg_rail_samples *s = scene.irregularity.samples;
	if (!s) { /* the file refused */
		require(errors > 0);
		check_refusal(&diags, lines);
		return 0;
	}
	check_samples(s, data, size, lines);
	/* read, but the scene may still refuse it (spacing, extent): mg_scene_check's
	 * problems, which the reading reports too */
	struct mg_problem problems[8];
	int problems_n = mg_scene_check(&scene, problems, 8);
	require((errors == 0) == (problems_n == 0));
	for (int i = 0; i < diags.n; i++) {
		require(printable_utf8(diags.text[i]));
		require(strncmp(diags.text[i], "fuzz-rail:", 10) == 0);
	}
	if (problems_n == 0)
		check_rail(&scene);
	return 0;
}
