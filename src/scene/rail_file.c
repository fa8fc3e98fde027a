/*
 * irregularity.file: a measured rail profile (docs/model.md M-4.6), read
 * bounded into memory for the core, which does no I/O.
 *
 *     x [m],r [mm]        <- line 1: the header; r in any length unit (after a UTF-8 BOM)
 *     0,0.00
 *     0.0625,0.013
 *
 * Every line after the header is one sample "x,r": numbers parsed strictly,
 * finite, x rising strictly, no secant steeper than 1 (M-4.6).  No blank or comment lines, so
 * sample i is on line i + 2.  Lines are at most RAIL_LINE_MAX bytes, the file at most
 * MG_RAIL_FILE_MAX_BYTES (README "Limits"): /dev/zero and binaries stop at
 * once.  The samples are kept for the life of the process (one per path and
 * content) and shared by every copy of a scene; the spacing and the extent
 * are mg_scene_check()'s (they depend on wavelength_min and the route).
 */
#include "rail_file.h"
#include "scene_text.h"
#include "units.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { RAIL_LINE_MAX = 200, RAIL_ERRORS_MAX = 8, RAIL_SLOPE_MAX = 1 };

struct cached {
	struct cached *next;
	char path[2 * MG_PATH_LEN]; /* as opened */
	char given[MG_PATH_LEN];    /* irregularity.file as written */
	struct mg_rail_samples samples;
	double *x, *r;
};

/* Reachable from here until exit: shared, immutable samples (mg.h). */
static struct cached *cache;

struct parse {
	FILE *f;
	const char *path;
	struct mg_diags *d;
	int errors;
	int lineno;
	long bytes;
	uint64_t hash;  /* FNV-1a 64 */
	double r_scale; /* the header's r unit to m */
	double *x, *r;
	int n, cap;
};

static void file_error(struct parse *p, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void file_error(struct parse *p, int line, const char *fmt, ...)
{
	char msg[MG_DIAG_LEN - 64];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	if (p->errors++ < RAIL_ERRORS_MAX) {
		if (line > 0)
			diag(p->d, "%s:%d: %s", p->path, line, msg);
		else
			diag(p->d, "%s: %s", p->path, msg);
	}
}

/* The next line into buf (no '\n'); 1, 0 at the end, -1 after saying why reading stops. */
static int next_line(struct parse *p, char *buf)
{
	int len = 0, c;
	p->lineno++;
	while ((c = getc(p->f)) != EOF && c != '\n') {
		p->hash = (p->hash ^ (unsigned char)c) * 0x100000001b3ull;
		if (++p->bytes > MG_RAIL_FILE_MAX_BYTES) {
			file_error(p, p->lineno, "file longer than %ld bytes: not a profile",
			           (long)MG_RAIL_FILE_MAX_BYTES);
			return -1;
		}
		if (c == '\0') {
			file_error(p, p->lineno, "NUL byte: not a text CSV");
			return -1;
		}
		if (len >= RAIL_LINE_MAX) {
			file_error(p, p->lineno, "line longer than %d bytes", RAIL_LINE_MAX);
			return -1;
		}
		buf[len++] = (char)c;
	}
	if (c == '\n')
		p->hash = (p->hash ^ '\n') * 0x100000001b3ull;
	if (ferror(p->f)) {
		file_error(p, 0, "cannot read: %s", strerror(errno));
		return -1;
	}
	if (len > 0 && buf[len - 1] == '\r')
		len--;
	buf[len] = '\0';
	return c == EOF && len == 0 ? 0 : 1;
}

/* "x [m],r [UNIT]": r's unit to m in p->r_scale. */
static bool parse_header(struct parse *p, const char *line)
{
	char unit[64];
	int used = 0;
	if (sscanf(line, " x [m] , r [%63[^]]] %n", unit, &used) != 1 || line[used] != '\0') {
		file_error(p, 1, "header must be 'x [m],r [mm]' (r in a length unit; got '%.60s')",
		           line);
		return false;
	}
	struct mg_unit u, m;
	char why[128];
	if (mg_unit_parse(unit, &u, why, sizeof why) != 0 || mg_unit_parse("m", &m, NULL, 0) != 0 ||
	    !mg_unit_compatible(&u, &m)) {
		file_error(p, 1, "r [%s]: not a length unit", unit);
		return false;
	}
	p->r_scale = u.num / u.den;
	return true;
}

/* A field [s, stop) holding one strict decimal number (mg_number_parse: no hex, no nan or
 * inf, no overflow or underflow), blanks around it allowed; a blank field is no number. */
static bool number(const char *s, const char *stop, double *v)
{
	while (s < stop && (*s == ' ' || *s == '\t'))
		s++;
	const char *end;
	if (s == stop || mg_number_parse(s, &end, v) != 0 || end > stop)
		return false;
	while (end < stop && (*end == ' ' || *end == '\t'))
		end++;
	return end == stop && isfinite(*v);
}

/* One sample line "x,r"; false after saying what is wrong. */
static bool parse_sample(struct parse *p, const char *line)
{
	const char *comma = strchr(line, ',');
	double x, r;
	if (!comma || strchr(comma + 1, ',')) {
		file_error(p, p->lineno, "expected 'x,r' (got '%.60s')", line);
		return false;
	}
	if (!number(line, comma, &x) || !number(comma + 1, line + strlen(line), &r)) {
		file_error(p, p->lineno, "x and r must be finite numbers (got '%.60s')", line);
		return false;
	}
	r *= p->r_scale;
	if (p->n > 0 && !(x > p->x[p->n - 1])) {
		file_error(p, p->lineno,
		           "x = %g m is not after the previous x = %g m (x must rise)", x,
		           p->x[p->n - 1]);
		return false;
	}
	/* M-4.6: a secant steeper than RAIL_SLOPE_MAX is no irregularity, and one that
	 * overflows (a huge step over a tiny spacing) would make the rail NaN */
	double rise = p->n > 0 ? fabs(r - p->r[p->n - 1]) / (x - p->x[p->n - 1]) : 0.0;
	if (!(rise <= RAIL_SLOPE_MAX)) {
		file_error(p, p->lineno,
		           "r changes by %g m over %g m from x = %g m: a slope above %g is no "
		           "rail irregularity (M-4.6)",
		           fabs(r - p->r[p->n - 1]), x - p->x[p->n - 1], p->x[p->n - 1],
		           (double)RAIL_SLOPE_MAX);
		return false;
	}
	if (p->n == p->cap) {
		if (p->cap >= MG_RAIL_FILE_MAX_SAMPLES) {
			file_error(p, p->lineno, "more than %d samples", MG_RAIL_FILE_MAX_SAMPLES);
			return false;
		}
		int cap = p->cap ? 2 * p->cap : 1024;
		double *nx = realloc(p->x, sizeof(double) * (size_t)cap);
		if (nx)
			p->x = nx;
		double *nr = nx ? realloc(p->r, sizeof(double) * (size_t)cap) : NULL;
		if (!nr) {
			file_error(p, p->lineno, "out of memory");
			return false;
		}
		p->r = nr, p->cap = cap;
	}
	p->x[p->n] = x, p->r[p->n] = r, p->n++;
	return true;
}

static void parse_file(struct parse *p)
{
	char line[RAIL_LINE_MAX + 1];
	int got = next_line(p, line);
	if (got == 0) {
		file_error(p, 0, "empty: no header 'x [m],r [mm]'");
		return;
	}
	/* a UTF-8 byte order mark (spreadsheets write one) is no part of the header */
	const char *header = strncmp(line, "\xEF\xBB\xBF", 3) == 0 ? line + 3 : line;
	if (got < 0 || !parse_header(p, header))
		return;
	while ((got = next_line(p, line)) > 0) {
		if (!line[0])
			file_error(p, p->lineno, "empty line");
		else if (!parse_sample(p, line) && p->errors >= RAIL_ERRORS_MAX)
			return;
	}
	if (got == 0 && p->errors == 0 && p->n < 2)
		file_error(p, 0, "fewer than 2 samples");
}

/* name resolved against the scene file's folder, if relative and there is one. */
static void resolve(const char *name, const char *scene_path, char *out, size_t len)
{
	const char *slash = scene_path ? strrchr(scene_path, '/') : NULL;
	if (name[0] == '/' || !slash)
		snprintf(out, len, "%s", name);
	else
		snprintf(out, len, "%.*s/%s", (int)(slash - scene_path), scene_path, name);
}

static const struct mg_rail_samples *keep(struct parse *p, const char *path, const char *given)
{
	for (struct cached *c = cache; c; c = c->next)
		if (!strcmp(c->path, path) && c->samples.checksum == p->hash &&
		    c->samples.n == p->n) {
			free(p->x);
			free(p->r);
			return &c->samples;
		}
	struct cached *c = calloc(1, sizeof *c);
	if (!c) {
		free(p->x);
		free(p->r);
		return NULL;
	}
	snprintf(c->path, sizeof c->path, "%s", path);
	snprintf(c->given, sizeof c->given, "%s", given);
	c->x = p->x, c->r = p->r;
	c->samples = (struct mg_rail_samples){
	    .n = p->n, .x = c->x, .r = c->r, .path = c->path, .first_line = 2, .checksum = p->hash};
	c->next = cache;
	cache = c;
	return &c->samples;
}

int scene_rail_file_attach(struct mg_scene *scene, const char *scene_path, struct mg_diags *d)
{
	struct mg_irregularity *ir = &scene->irregularity;
	if (!ir->enabled || ir->profile != MG_IRR_FILE || !ir->file[0]) {
		ir->samples = NULL;
		return 0;
	}
	/* the same key already read (an edit of another key): keep its samples */
	for (struct cached *c = cache; c && ir->samples; c = c->next)
		if (&c->samples == ir->samples && !strcmp(c->given, ir->file))
			return 0;
	ir->samples = NULL;
	char path[2 * MG_PATH_LEN];
	resolve(ir->file, scene_path, path, sizeof path);
	struct parse p = {.path = path, .d = d, .hash = 0xcbf29ce484222325ull, .r_scale = 1.0};
	struct stat st;
	if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
		file_error(&p, 0, "a directory, not a profile CSV");
		return p.errors;
	}
	if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
		/* checked before opening: opening a FIFO blocks, a device never ends */
		file_error(&p, 0, "not a regular file (a device or FIFO), not a profile CSV");
		return p.errors;
	}
	p.f = fopen(path, "r");
	if (!p.f) {
		file_error(&p, 0, "cannot open: %s", strerror(errno));
		return p.errors;
	}
	parse_file(&p);
	fclose(p.f);
	if (p.errors) {
		if (p.errors > RAIL_ERRORS_MAX)
			diag(d, "%s: %d more problems not shown", path, p.errors - RAIL_ERRORS_MAX);
		free(p.x);
		free(p.r);
		return p.errors;
	}
	ir->samples = keep(&p, path, ir->file);
	return ir->samples ? 0 : 1;
}

int mg_scene_read_rail_file(struct mg_scene *scene, const char *scene_path, struct mg_diags *d)
{
	return scene_rail_file_attach(scene, scene_path, d);
}
