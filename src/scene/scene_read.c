/*
 * Reading scene files and --set overrides (see scene_io.h).
 *
 * libinih does the INI syntax; it is built without INI_HANDLER_LINENO and
 * reports only the first bad line, so our reader (read_line) hands it one
 * physical line at a time, counts lines, and classifies each line itself
 * before inih sees it: syntax errors and over-long lines are reported here,
 * all of them, and blanked so inih ignores them.  The handler (on_pair) is
 * called by inih right after read_line returned that line, so r->lineno is
 * the handler's line.
 */
#include "scene_io.h"

#include "atomic_file.h"
#include "rail_file.h"
#include "scene_text.h"
#include "units.h"

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* ---- suggestions ---- */

/* Optimal string alignment distance: edits, a swap of neighbours counting one. */
static int edit_distance(const char *a, const char *b)
{
	int la = (int)strlen(a), lb = (int)strlen(b);
	if (la >= NAME_MAX_LEN || lb >= NAME_MAX_LEN)
		return INT_MAX / 2;
	int d[NAME_MAX_LEN + 1][NAME_MAX_LEN + 1];
	for (int i = 0; i <= la; i++)
		d[i][0] = i;
	for (int j = 0; j <= lb; j++)
		d[0][j] = j;
	for (int i = 1; i <= la; i++)
		for (int j = 1; j <= lb; j++) {
			int cost = a[i - 1] != b[j - 1];
			int best = d[i - 1][j - 1] + cost;
			if (d[i - 1][j] + 1 < best)
				best = d[i - 1][j] + 1;
			if (d[i][j - 1] + 1 < best)
				best = d[i][j - 1] + 1;
			if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
			    d[i - 2][j - 2] + 1 < best)
				best = d[i - 2][j - 2] + 1;
			d[i][j] = best;
		}
	return d[la][lb];
}

static int near_limit(const char *typed)
{
	int n = (int)strlen(typed) / 3;
	return n > 2 ? n : 2;
}

/*
 * The "section.key" nearest to what was typed (section may be ""), or NULL
 * if nothing is near.  A right key in the wrong section counts one edit.
 */
static const char *nearest_key(const char *section, const char *key)
{
	char full[2 * NAME_MAX_LEN + 2];
	snprintf(full, sizeof full, "%s%s%s", section, *section ? "." : "", key);
	const char *best = NULL;
	int best_d = INT_MAX;
	for (int i = 0; i < mg_param_count; i++) {
		const struct mg_param *p = &mg_params[i];
		int d = edit_distance(full, p->name);
		int dk = edit_distance(key, p->key) + (strcmp(section, p->section) != 0);
		if (dk < d)
			d = dk;
		if (d < best_d) {
			best_d = d;
			best = p->name;
		}
	}
	return best_d <= near_limit(key) ? best : NULL;
}

const char *mg_param_nearest(const char *name)
{
	char section[2 * NAME_MAX_LEN] = "";
	const char *key = name, *dot = strchr(name, '.');
	if (dot) {
		snprintf(section, sizeof section, "%.*s", (int)(dot - name), name);
		key = dot + 1;
	}
	return nearest_key(section, key);
}

static bool section_known(const char *name)
{
	for (int i = 0; i < mg_param_count; i++)
		if (strcmp(mg_params[i].section, name) == 0)
			return true;
	return false;
}

static const char *nearest_section(const char *name)
{
	const char *best = NULL;
	int best_d = INT_MAX;
	for (int i = 0; i < mg_param_count; i++) {
		int d = edit_distance(name, mg_params[i].section);
		if (d < best_d) {
			best_d = d;
			best = mg_params[i].section;
		}
	}
	return best_d <= near_limit(name) ? best : NULL;
}

/* ---- reading ---- */

enum line_kind { LINE_OTHER, LINE_KEY, LINE_CONT };
enum section_state { SECTION_NONE, SECTION_KNOWN, SECTION_UNKNOWN };

struct reader {
	const char *path; /* or the name given to mg_scene_read_string */
	struct mg_scene *scene;
	struct mg_diags *diags;
	int errors;

	FILE *file;       /* the source: a file... */
	const char *text; /* ...or a string */
	int read_errno;
	long bytes; /* read so far; past MG_SCENE_MAX_BYTES reading stops */

	int lineno;          /* of the line read_line returned last */
	enum line_kind kind; /* of that line */
	bool list_open;      /* the last key or continuation line ended with ',' */
	int syntax_errors;

	enum section_state section_state;
	char section[NAME_MAX_LEN];

	int line[MG_N_PARAMS];    /* line that set each key, 0 = not in the file */
	bool failed[MG_N_PARAMS]; /* its value was refused */

	const struct mg_param *last;    /* accepted key of the last key line */
	const struct mg_param *pending; /* list key that continues, or NULL */
	bool pending_bad;
	struct mg_list list; /* its values so far */

	struct scene_lines *lines; /* where each key and section is, if asked (scene_edit.c) */
};

static void line_error(struct reader *r, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

static void line_error(struct reader *r, const char *fmt, ...)
{
	char msg[MG_DIAG_LEN];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	diag(r->diags, "%s:%d: %s", r->path, r->lineno, msg);
	r->errors++;
}

static int next_char(struct reader *r)
{
	/* /dev/zero or a runaway pipe: no scene is this long */
	if (++r->bytes > MG_SCENE_MAX_BYTES) {
		r->read_errno = EFBIG;
		return EOF;
	}
	if (r->file) {
		int c = getc(r->file);
		if (c == EOF && ferror(r->file) && !r->read_errno)
			r->read_errno = errno ? errno : EIO;
		return c;
	}
	if (*r->text == '\0')
		return EOF;
	return (unsigned char)*r->text++;
}

/* inih's rule: the first of chars, or a ';' after white space (an inline comment), or the end. */
static char *find_chars_or_comment(char *s, const char *chars)
{
	bool was_space = false;
	while (*s && !(chars && strchr(chars, *s)) && !(was_space && *s == ';')) {
		was_space = isspace((unsigned char)*s);
		s++;
	}
	return s;
}

static bool ends_with_comma(char *value)
{
	char *e = find_chars_or_comment(value, NULL);
	while (e > value && isspace((unsigned char)e[-1]))
		e--;
	return e > value && e[-1] == ',';
}

static void blank_line(char *buf)
{
	buf[0] = '\n';
	buf[1] = '\0';
}

/*
 * Decides what the line in buf is, reports what inih would drop silently,
 * and rewrites the line so that inih reads it as we mean it.
 */
static void classify_line(struct reader *r, char *buf, bool too_long, bool nul)
{
	unsigned char *u = (unsigned char *)buf;
	if (r->lineno == 1 && u[0] == 0xEF && u[1] == 0xBB && u[2] == 0xBF)
		memmove(buf, buf + 3, strlen(buf + 3) + 1); /* UTF-8 byte order mark */
	char *p = buf;
	while (*p && isspace((unsigned char)*p))
		p++;
	bool comment = *p == '\0' || *p == ';' || *p == '#';
	if (too_long && !comment) {
		line_error(r, "line longer than %d characters", MG_SCENE_MAX_LINE);
		r->list_open = false;
		blank_line(buf);
		return;
	}
	if (comment)
		return; /* inih skips it too; a list may continue after it */
	if (nul) {
		line_error(r, "line contains a NUL byte");
		r->list_open = false;
		blank_line(buf);
		return;
	}
	/* '#' after white space starts a comment, as ';' does for inih. */
	for (char *q = p + 1; *q; q++)
		if (*q == '#' && isspace((unsigned char)q[-1]))
			*q = ';';
	bool indented = p > buf;
	char *sep = find_chars_or_comment(p, "=:");
	if (indented && r->list_open && *p != '[' && *sep != '=' && *sep != ':') {
		/* Left indented: inih passes it on as a continuation of the key. */
		r->kind = LINE_CONT;
		r->list_open = ends_with_comma(p);
		return;
	}
	if (indented) {
		/* Otherwise indentation means nothing (inih would glue the line to the last key).
		 */
		memmove(buf, p, strlen(p) + 1);
		p = buf;
	}
	r->list_open = false;
	if (*p == '[') {
		char *end = find_chars_or_comment(p + 1, "]");
		if (*end != ']') {
			line_error(r, "missing ']' after the section name");
			r->syntax_errors++;
			r->section_state =
			    SECTION_UNKNOWN; /* its keys would land in the last section */
			blank_line(buf);
			return;
		}
		int n;
		const char *name = trim_span(p + 1, (int)(end - p - 1), &n);
		snprintf(r->section, sizeof r->section, "%.*s", n, name);
		if ((size_t)n < sizeof r->section && section_known(r->section)) {
			r->section_state = SECTION_KNOWN;
			for (int i = 0; r->lines && i < mg_param_count; i++)
				if (strcmp(mg_params[i].section, r->section) == 0)
					r->lines->header[i] = r->lineno;
			return;
		}
		r->section_state = SECTION_UNKNOWN;
		const char *near = nearest_section(r->section);
		if (near)
			line_error(r, "unknown section [%.*s], did you mean [%s]?", n, name, near);
		else
			line_error(r, "unknown section [%.*s]", n, name);
		return;
	}
	sep = find_chars_or_comment(p, "=:");
	if (*sep != '=' && *sep != ':') {
		int n;
		const char *what = trim_span(p, (int)(sep - p), &n);
		line_error(r, "expected 'key = value' or '[section]' (got '%.*s')", n, what);
		r->syntax_errors++;
		blank_line(buf);
		return;
	}
	int n;
	trim_span(p, (int)(sep - p), &n);
	if (n == 0) {
		line_error(r, "missing key before '%c'", *sep);
		r->syntax_errors++;
		blank_line(buf);
		return;
	}
	r->kind = LINE_KEY;
	r->list_open = ends_with_comma(sep + 1);
}

/*
 * inih's reader: one physical line into buf (num bytes), without its "\r\n"
 * or "\n", then "\n".  A line longer than fits is consumed whole and blanked.
 */
static char *read_line(char *buf, int num, void *stream)
{
	struct reader *r = stream;
	int limit = num - 2 < MG_SCENE_MAX_LINE ? num - 2 : MG_SCENE_MAX_LINE;
	assert(limit > 8);
	int n = 0, c;
	bool any = false, too_long = false, nul = false, cr = false;
	while ((c = next_char(r)) != EOF) {
		any = true;
		if (c == '\n')
			break;
		if (cr) { /* a '\r' not before '\n' is kept */
			if (n < limit)
				buf[n++] = '\r';
			else
				too_long = true;
			cr = false;
		}
		if (c == '\r') {
			cr = true;
			continue;
		}
		if (c == '\0') {
			nul = true;
			c = ' ';
		}
		if (n < limit)
			buf[n++] = (char)c;
		else
			too_long = true;
	}
	if (!any || r->read_errno)
		return NULL;
	buf[n++] = '\n';
	buf[n] = '\0';
	r->lineno++;
	r->kind = LINE_OTHER;
	classify_line(r, buf, too_long, nul);
	return buf;
}

static void finish_list(struct reader *r)
{
	if (!r->pending)
		return;
	if (!r->pending_bad)
		*(struct mg_list *)field_of(r->scene, r->pending) = r->list;
	r->pending = NULL;
}

/* One line of the list r->pending: values, and a ',' at the end if more follow. */
static void list_line(struct reader *r, const char *value)
{
	int n;
	const char *b = trim(value, &n);
	bool more = n > 0 && b[n - 1] == ',';
	char why[WHY_MAX];
	if (r->lines)
		r->lines->last[r->pending - mg_params] = r->lineno;
	if (list_append(r->pending, b, more ? n - 1 : n, NULL, &r->list, why, sizeof why)) {
		line_error(r, "%s: %s", r->pending->name, why);
		r->pending_bad = true;
		r->failed[r->pending - mg_params] = true;
	}
	if (!more)
		finish_list(r);
}

static int on_pair(void *user, const char *section, const char *name, const char *value)
{
	struct reader *r = user;
	(void)section; /* r->section is the trimmed one */
	if (r->kind == LINE_CONT) {
		if (r->pending)
			list_line(r, value);
		else if (r->last)
			line_error(r, "%s: only a list continues on an indented line (got '%s')",
			           r->last->name, value);
		return 1;
	}
	finish_list(r);
	r->last = NULL;
	if (r->section_state == SECTION_UNKNOWN)
		return 1; /* reported at its header */
	if (r->section_state == SECTION_NONE) {
		const char *near = nearest_key("", name);
		line_error(r, "%s: key outside any [section]%s%s%s", name,
		           near ? ", did you mean '" : "", near ? near : "", near ? "'?" : "");
		return 1;
	}
	char full[2 * NAME_MAX_LEN + 2];
	snprintf(full, sizeof full, "%s.%s", r->section, name);
	const struct mg_param *p = mg_param_find(full);
	if (!p) {
		const char *near = nearest_key(r->section, name);
		line_error(r, "%s: unknown key%s%s%s", full, near ? ", did you mean '" : "",
		           near ? near : "", near ? "'?" : "");
		return 1;
	}
	int i = (int)(p - mg_params);
	if (r->line[i]) {
		line_error(r, "%s: given twice (first at line %d)", p->name, r->line[i]);
		return 1;
	}
	r->line[i] = r->lineno;
	if (r->lines)
		r->lines->first[i] = r->lines->last[i] = r->lineno;
	if (p->kind == MG_KIND_LIST) {
		memset(&r->list, 0, sizeof r->list);
		r->pending = p;
		r->pending_bad = false;
		list_line(r, value);
		return 1;
	}
	char why[WHY_MAX];
	if (mg_param_set_text(r->scene, p, value, why, sizeof why)) {
		line_error(r, "%s: %s", p->name, why);
		r->failed[i] = true;
		return 1;
	}
	r->last = p;
	return 1;
}

/*
 * Reports mg_scene_check()'s problems as "WHERE:LINE: key: message" (LINE
 * from line[], if given and set) or "WHERE: key: message", skipping keys
 * whose own value was refused (their problem is already said).
 */
/*
 * Reads irregularity.file for the core (rail_file.c); a file refused is said
 * "FILE:LINE: what", then "WHERE[:LINE]: irregularity.file: ...", and
 * *refused set so the check's own word on the key is not said again.
 */
static int attach_rail_file(struct mg_scene *scene, const char *scene_path, const char *where,
                            int line, struct mg_diags *d, bool *refused)
{
	int e = scene_rail_file_attach(scene, scene_path, d);
	*refused = e > 0;
	if (!e)
		return 0;
	if (line)
		diag(d, "%s:%d: irregularity.file: %s: refused (%d problem%s above)", where, line,
		     scene->irregularity.file, e, e == 1 ? "" : "s");
	else
		diag(d, "%s: irregularity.file: %s: refused (%d problem%s above)", where,
		     scene->irregularity.file, e, e == 1 ? "" : "s");
	return e + 1;
}

static int file_key(void)
{
	return (int)(mg_param_find("irregularity.file") - mg_params);
}

static int report_check(struct mg_scene *scene, const char *where, const int *line,
                        const bool *failed_in, struct mg_diags *d, const char *scene_path)
{
	bool failed[MG_N_PARAMS] = {0};
	if (failed_in)
		memcpy(failed, failed_in, sizeof failed);
	int fk = file_key();
	int errors = 0;
	if (!failed[fk])
		errors +=
		    attach_rail_file(scene, scene_path, where, line ? line[fk] : 0, d, &failed[fk]);
	struct mg_problem problems[MG_DIAGS_MAX];
	int n = mg_scene_check(scene, problems, MG_DIAGS_MAX);
	for (int k = 0; k < n && k < MG_DIAGS_MAX; k++) {
		const struct mg_param *p = mg_param_find(problems[k].key);
		int i = p ? (int)(p - mg_params) : -1;
		if (i >= 0 && failed[i])
			continue;
		if (i >= 0 && line && line[i])
			diag(d, "%s:%d: %s: %s", where, line[i], problems[k].key,
			     problems[k].message);
		else
			diag(d, "%s: %s: %s", where, problems[k].key, problems[k].message);
		errors++;
	}
	if (n > MG_DIAGS_MAX) {
		errors += n - MG_DIAGS_MAX;
		if (d)
			d->dropped += n - MG_DIAGS_MAX;
	}
	return errors;
}

static void reader_init(struct reader *r, const char *path, struct mg_scene *scene,
                        struct mg_diags *diags)
{
	memset(r, 0, sizeof *r);
	r->path = path;
	r->scene = scene;
	r->diags = diags;
}

static int parse_source(struct reader *r)
{
	assert(mg_param_count == MG_N_PARAMS);
	int rc = ini_parse_stream(read_line, r, on_pair, r);
	finish_list(r);
	if (r->read_errno == EFBIG) {
		diag(r->diags, "%s: longer than %d bytes: not a scene file", r->path,
		     MG_SCENE_MAX_BYTES);
		return r->errors + 1;
	}
	if (r->read_errno) {
		diag(r->diags, "%s: cannot read: %s", r->path, strerror(r->read_errno));
		return r->errors + 1;
	}
	if (rc == -2) {
		diag(r->diags, "%s: out of memory", r->path);
		return r->errors + 1;
	}
	if (rc > 0 && r->syntax_errors == 0) {
		/* inih refused a line that read_line let through: still say so */
		diag(r->diags, "%s:%d: syntax error", r->path, rc);
		r->errors++;
	}
	return r->errors;
}

static int read_source(struct reader *r)
{
	int errors = parse_source(r);
	return errors + report_check(r->scene, r->path, r->line, r->failed, r->diags, r->path);
}

int mg_scene_read(const char *path, struct mg_scene *scene, struct mg_diags *diags)
{
	FILE *f = fopen(path, "r");
	if (!f) {
		diag(diags, "%s: cannot open: %s", path, strerror(errno));
		return 1;
	}
	struct reader r;
	reader_init(&r, path, scene, diags);
	r.file = f;
	int errors = read_source(&r);
	fclose(f);
	return errors;
}

int mg_scene_read_string(const char *text, const char *name, struct mg_scene *scene,
                         struct mg_diags *diags)
{
	struct reader r;
	reader_init(&r, name, scene, diags);
	r.text = text;
	return read_source(&r);
}

int scene_read_lines(const char *text, const char *name, struct mg_scene *scene,
                     struct mg_diags *diags, struct scene_lines *lines)
{
	struct reader r;
	reader_init(&r, name, scene, diags);
	memset(lines, 0, sizeof *lines);
	r.text = text;
	r.lines = lines;
	return read_source(&r);
}

/* Applies one override; sets *which to the parameter's index, or -1. */
static int set_unchecked(struct mg_scene *scene, const char *assignment, const char *where,
                         struct mg_diags *diags, int *which)
{
	*which = -1;
	const char *eq = strchr(assignment, '=');
	int n = 0;
	const char *name = eq ? trim_span(assignment, (int)(eq - assignment), &n) : assignment;
	if (!eq || n == 0 || n >= 2 * NAME_MAX_LEN) {
		diag(diags, "%s: expected section.key=value (got '%s')", where, assignment);
		return 1;
	}
	char full[2 * NAME_MAX_LEN];
	snprintf(full, sizeof full, "%.*s", n, name);
	const struct mg_param *p = mg_param_find(full);
	if (!p) {
		const char *near = mg_param_nearest(full);
		diag(diags, "%s: %s: unknown key%s%s%s", where, full,
		     near ? ", did you mean '" : "", near ? near : "", near ? "'?" : "");
		return 1;
	}
	char why[WHY_MAX];
	*which = (int)(p - mg_params);
	if (mg_param_set_text(scene, p, eq + 1, why, sizeof why)) {
		diag(diags, "%s: %s: %s", where, p->name, why);
		return 1; /* the scene is unchanged */
	}
	return 0;
}

int mg_scene_set(struct mg_scene *scene, const char *assignment, const char *where,
                 struct mg_diags *diags)
{
	int which;
	if (set_unchecked(scene, assignment, where, diags, &which))
		return 1; /* its problems were said before */
	return report_check(scene, where, NULL, NULL, diags, NULL);
}

int mg_scene_load(const char *path, const char *const *sets, int n_sets, struct mg_scene *scene,
                  struct mg_diags *diags)
{
	struct reader r;
	reader_init(&r, path ? path : "--set", scene, diags);
	int errors = 0;
	if (path) {
		r.file = fopen(path, "r");
		if (!r.file) {
			diag(diags, "%s: cannot open: %s", path, strerror(errno));
			return 1;
		}
		errors += parse_source(&r);
		fclose(r.file);
		r.file = NULL;
	}
	/* an override moves a key's problems to "--set"; a refused one is said once */
	bool overridden[MG_N_PARAMS] = {0};
	for (int i = 0; i < n_sets; i++) {
		int which;
		int e = set_unchecked(scene, sets[i], "--set", diags, &which);
		errors += e;
		if (which >= 0) {
			overridden[which] = true;
			r.line[which] = 0;
			r.failed[which] = r.failed[which] || e;
		}
	}
	int fk = file_key();
	if (!r.failed[fk])
		errors +=
		    attach_rail_file(scene, r.line[fk] ? path : NULL, r.line[fk] ? r.path : "--set",
		                     r.line[fk], diags, &r.failed[fk]);
	struct mg_problem problems[MG_DIAGS_MAX];
	int n = mg_scene_check(scene, problems, MG_DIAGS_MAX);
	for (int k = 0; k < n && k < MG_DIAGS_MAX; k++) {
		const struct mg_param *p = mg_param_find(problems[k].key);
		int i = p ? (int)(p - mg_params) : -1;
		if (i >= 0 && r.failed[i])
			continue;
		if (i >= 0 && r.line[i])
			diag(diags, "%s:%d: %s: %s", r.path, r.line[i], problems[k].key,
			     problems[k].message);
		else if ((i >= 0 && overridden[i]) || !path)
			diag(diags, "--set: %s: %s", problems[k].key, problems[k].message);
		else
			diag(diags, "%s: %s: %s", r.path, problems[k].key, problems[k].message);
		errors++;
	}
	if (n > MG_DIAGS_MAX) {
		errors += n - MG_DIAGS_MAX;
		if (diags)
			diags->dropped += n - MG_DIAGS_MAX;
	}
	return errors;
}
