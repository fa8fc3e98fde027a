/*
 * Saving a scene into the text of its file, as a person edits it (scene_io.h):
 * only the keys whose value differs are touched.  A key the file sets gets
 * its new value on its own line, its indentation, spelling, '=' and trailing
 * comment kept (a list's continuation lines are replaced, the comments among
 * them kept); a key the file does not set goes after the last key of its
 * [section], or after the header of an empty one, or into a new section at
 * the end.  Every other byte, line ends (LF or CRLF) included, is kept.  The
 * result is read back and compared with the scene before anything is written.
 */
#include "scene_io.h"

#include "atomic_file.h"
#include "scene_text.h"

#include <ctype.h>
#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A growing output text. */
struct text {
	char *s;
	size_t n, cap;
	bool failed;
};

static void put(struct text *t, const char *s, size_t n)
{
	if (t->failed)
		return;
	if (t->n + n + 1 > t->cap) {
		size_t cap = (t->n + n + 1) * 2;
		char *more = realloc(t->s, cap);
		if (!more) {
			t->failed = true;
			return;
		}
		t->s = more;
		t->cap = cap;
	}
	memcpy(t->s + t->n, s, n);
	t->n += n;
	t->s[t->n] = '\0';
}

static void puts_text(struct text *t, const char *s)
{
	put(t, s, strlen(s));
}

/* One physical line of the file: its bytes without the line end, and the line end. */
struct line {
	const char *s;
	size_t len;
	const char *eol; /* "\n", "\r\n" or "" (the last line, unended) */
};

/* The text's lines (lines[1..n]: as the reader counts them); NULL if out of memory. */
static struct line *split_lines(const char *text, int *n_lines)
{
	size_t n = 0;
	for (const char *c = text; *c; c++)
		n += *c == '\n';
	struct line *lines = calloc(n + 2, sizeof *lines);
	if (!lines)
		return NULL;
	int k = 0;
	for (const char *c = text; *c;) {
		const char *nl = strchr(c, '\n');
		struct line *l = &lines[++k];
		l->s = c;
		l->len = nl ? (size_t)(nl - c) : strlen(c);
		l->eol = nl ? "\n" : "";
		if (nl && l->len > 0 && c[l->len - 1] == '\r') {
			l->len--;
			l->eol = "\r\n";
		}
		c = nl ? nl + 1 : c + l->len;
	}
	*n_lines = k;
	return lines;
}

/* The line end most of the file's lines have, for the lines added. */
static const char *usual_eol(const struct line *lines, int n)
{
	int crlf = 0, lf = 0;
	for (int l = 1; l <= n; l++) {
		crlf += strcmp(lines[l].eol, "\r\n") == 0;
		lf += strcmp(lines[l].eol, "\n") == 0;
	}
	return crlf > lf ? "\r\n" : "\n";
}

/* A blank line or a comment: what a list's continuation lines may hold among them. */
static bool blank_or_comment(const struct line *l)
{
	size_t i = 0;
	while (i < l->len && isspace((unsigned char)l->s[i]))
		i++;
	return i == l->len || l->s[i] == ';' || l->s[i] == '#';
}

/* The new value text of p, a list wrapped onto indented continuation lines. */
static void value_text(struct text *out, const struct mg_scene *scene, const struct mg_param *p,
                       size_t col, const char *eol)
{
	enum { WRAP = 96 };
	if (p->kind != MG_KIND_LIST) {
		char v[VALUE_MAX];
		mg_param_get_text(scene, p, v, sizeof v);
		puts_text(out, v);
		return;
	}
	const struct mg_list *list = cfield_of(scene, p);
	for (int k = 0; k < list->n; k++) {
		char item[64];
		format_value(p, list->v[k], item, sizeof item);
		size_t len = strlen(item);
		if (k > 0) {
			puts_text(out, ",");
			col++;
			if (col + 1 + len > WRAP) {
				puts_text(out, eol);
				puts_text(out, "   ");
				col = 3;
			}
			puts_text(out, " ");
			col++;
		}
		puts_text(out, item);
		col += len;
	}
}

/* Key p's line l with the new value: what leads to the value and the trailing comment kept. */
static void replace_value(struct text *out, const struct line *l, const struct mg_scene *scene,
                          const struct mg_param *p, const char *eol)
{
	size_t sep = 0;
	while (sep < l->len && l->s[sep] != '=' && l->s[sep] != ':')
		sep++;
	size_t start = sep < l->len ? sep + 1 : l->len;
	while (start < l->len && (l->s[start] == ' ' || l->s[start] == '\t'))
		start++;
	/* the comment: ';' or '#' after white space (the reader's rule) */
	size_t c = start;
	while (c < l->len && !((l->s[c] == ';' || l->s[c] == '#') && c > 0 &&
	                       isspace((unsigned char)l->s[c - 1])))
		c++;
	size_t gap = c; /* the white space before the comment stays as it was */
	while (c < l->len && gap > start && isspace((unsigned char)l->s[gap - 1]))
		gap--;
	put(out, l->s, start); /* "key = ", or "key=" as the file spells it */
	value_text(out, scene, p, start, eol);
	if (c < l->len && gap == start)
		puts_text(out, " "); /* the comment stood where the value was */
	if (c < l->len)
		put(out, l->s + gap, l->len - gap);
	puts_text(out, l->eol[0] ? l->eol : eol);
}

/* "key = value" for a key the file did not set. */
static void new_key(struct text *out, const struct mg_scene *scene, const struct mg_param *p,
                    const char *eol)
{
	puts_text(out, p->key);
	puts_text(out, " = ");
	value_text(out, scene, p, strlen(p->key) + 3, eol);
	puts_text(out, eol);
}

/* p says the same in a and b: a list value by value, anything else by its text. */
static bool same_value(const struct mg_scene *a, const struct mg_scene *b, const struct mg_param *p)
{
	if (p->kind == MG_KIND_LIST) {
		const struct mg_list *la = cfield_of(a, p), *lb = cfield_of(b, p);
		return la->n == lb->n && memcmp(la->v, lb->v, (size_t)la->n * sizeof la->v[0]) == 0;
	}
	char ta[VALUE_MAX], tb[VALUE_MAX];
	mg_param_get_text(a, p, ta, sizeof ta);
	mg_param_get_text(b, p, tb, sizeof tb);
	return strcmp(ta, tb) == 0;
}

/* Where the edit puts what: for each key, whether it changed and after which line a new one goes.
 */
struct plan {
	bool changed[MG_N_PARAMS];
	int after[MG_N_PARAMS]; /* a new key: after this line; 0: in a new section at the end */
	int n_changed;
};

static void make_plan(const struct mg_scene *was, const struct mg_scene *scene,
                      const struct scene_lines *at, struct plan *plan)
{
	memset(plan, 0, sizeof *plan);
	for (int i = 0; i < mg_param_count; i++) {
		plan->changed[i] = !same_value(was, scene, &mg_params[i]);
		plan->n_changed += plan->changed[i];
		if (!plan->changed[i] || at->first[i])
			continue;
		plan->after[i] = at->header[i]; /* an empty section: after its header */
		for (int q = 0; q < mg_param_count; q++)
			if (strcmp(mg_params[q].section, mg_params[i].section) == 0 &&
			    at->last[q] > plan->after[i])
				plan->after[i] = at->last[q];
	}
}

/* The file's lines with the plan carried out. */
static void edit_lines(struct text *out, const struct line *lines, int n,
                       const struct mg_scene *scene, const struct scene_lines *at,
                       const struct plan *plan)
{
	const char *eol = usual_eol(lines, n);
	for (int l = 1; l <= n; l++) {
		int key = -1;
		bool dropped = false;
		for (int i = 0; i < mg_param_count; i++) {
			if (!plan->changed[i] || !at->first[i])
				continue;
			if (at->first[i] == l)
				key = i;
			else if (l > at->first[i] && l <= at->last[i] &&
			         !blank_or_comment(&lines[l]))
				dropped = true; /* the old list's continuation */
		}
		if (key >= 0)
			replace_value(out, &lines[l], scene, &mg_params[key], eol);
		else if (!dropped) {
			put(out, lines[l].s, lines[l].len);
			puts_text(out, lines[l].eol);
		}
		for (int i = 0; i < mg_param_count; i++)
			if (plan->changed[i] && !at->first[i] && plan->after[i] == l) {
				if (!lines[l].eol[0])
					puts_text(out, eol); /* the last line had no end */
				new_key(out, scene, &mg_params[i], eol);
			}
	}
	const char *section = NULL;
	for (int i = 0; i < mg_param_count; i++) {
		if (!plan->changed[i] || at->first[i] || plan->after[i])
			continue;
		if (!section || strcmp(section, mg_params[i].section) != 0) {
			if (out->n && out->s[out->n - 1] != '\n')
				puts_text(out, eol);
			section = mg_params[i].section;
			puts_text(out, out->n ? eol : "");
			puts_text(out, "[");
			puts_text(out, section);
			puts_text(out, "]");
			puts_text(out, eol);
		}
		new_key(out, scene, &mg_params[i], eol);
	}
}

/* The edited text reads back as *scene; else the first key that does not, in err. */
static bool reads_back(const char *text, const char *name, const struct mg_scene *scene, char *err,
                       size_t errlen)
{
	struct mg_scene back = mg_scene_default();
	struct mg_diags *d = malloc(sizeof *d);
	if (!d) {
		snprintf(err, errlen, "%s: out of memory", name);
		return false;
	}
	mg_diags_init(d);
	int errors = mg_scene_read_string(text, name, &back, d);
	if (errors) {
		snprintf(err, errlen, "%s: edited in place it would not read: %s", name,
		         d->n ? d->text[0] : "an error");
		free(d);
		return false;
	}
	free(d);
	for (int i = 0; i < mg_param_count; i++) {
		if (!same_value(&back, scene, &mg_params[i])) {
			snprintf(err, errlen, "%s: edited in place, %s would not read as it is",
			         name, mg_params[i].name);
			return false;
		}
	}
	return true;
}

char *mg_scene_edit_text(const char *text, const char *name, const struct mg_scene *scene,
                         int *changed, char *err, size_t errlen)
{
	struct mg_scene was = mg_scene_default();
	struct scene_lines *at = malloc(sizeof *at);
	struct mg_diags *d = malloc(sizeof *d);
	struct plan *plan = malloc(sizeof *plan);
	struct text out = {0};
	int n = 0;
	struct line *lines = split_lines(text, &n);
	char *result = NULL;
	if (!at || !d || !plan || !lines) {
		snprintf(err, errlen, "%s: out of memory", name);
		goto done;
	}
	mg_diags_init(d);
	if (scene_read_lines(text, name, &was, d, at)) {
		snprintf(err, errlen, "%s",
		         d->n ? d->text[0] : "the file does not read as a scene");
		goto done;
	}
	make_plan(&was, scene, at, plan);
	edit_lines(&out, lines, n, scene, at, plan);
	puts_text(&out, "");
	if (out.failed) {
		snprintf(err, errlen, "%s: out of memory", name);
		goto done;
	}
	if (!reads_back(out.s, name, scene, err, errlen))
		goto done;
	if (changed)
		*changed = plan->n_changed;
	result = out.s;
	out.s = NULL;
done:
	free(out.s);
	free(lines);
	free(plan);
	free(d);
	free(at);
	return result;
}

/* The whole of the file path (at most MG_SCENE_MAX_BYTES), NUL-terminated; NULL said in err. */
static char *read_whole(const char *path, char *err, size_t errlen)
{
	FILE *f = fopen(path, "rb");
	if (!f) {
		snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
		return NULL;
	}
	char *buf = malloc((size_t)MG_SCENE_MAX_BYTES + 2);
	size_t got = buf ? fread(buf, 1, (size_t)MG_SCENE_MAX_BYTES + 1, f) : 0;
	bool bad = ferror(f);
	fclose(f);
	if (!buf || bad || got > (size_t)MG_SCENE_MAX_BYTES || memchr(buf, '\0', got)) {
		snprintf(err, errlen, "%s: %s", path,
		         !buf                               ? "out of memory"
		         : bad                              ? "cannot read"
		         : got > (size_t)MG_SCENE_MAX_BYTES ? "longer than a scene file may be"
		                                            : "a NUL byte: not a scene file");
		free(buf);
		return NULL;
	}
	buf[got] = '\0';
	return buf;
}

int mg_scene_save(const char *from, const char *to, const struct mg_scene *scene, int *changed,
                  char *err, size_t errlen)
{
	if (!from || !*from)
		return mg_scene_write(to, scene, err, errlen);
	char *text = read_whole(from, err, errlen);
	if (!text)
		return -1;
	char *edited = mg_scene_edit_text(text, from, scene, changed, err, errlen);
	free(text);
	if (!edited)
		return -1;
	struct mg_file out;
	int rc = -1;
	if (mg_file_open(&out, to, err, errlen)) {
		fputs(edited, out.f); /* a failed write fails the commit, with its errno */
		rc = mg_file_commit(&out, err, errlen) ? 0 : -1;
	}
	free(edited);
	return rc;
}
