/*
 * What the scene layer's files share and nothing above them sees
 * (src/scene/private, not exported: tests/check_layers.py keeps it so): message plumbing,
 * a scene's fields by parameter, and the value texts' parts.
 */
#ifndef MG_SCENE_TEXT_H
#define MG_SCENE_TEXT_H

#include "params.h"
#include "scene_io.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

enum {
	VALUE_MAX = 256, /* longest single value (a list item, a --set value) */
	WHY_MAX = 200,   /* reason text, before the "PATH:LINE: key: " prefix */
	NAME_MAX_LEN = 64,
};

/** Appends a message to d (NULL: dropped); non-printable bytes shown as '?'. */
void diag(struct mg_diags *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/** The field of parameter p in s. */
void *field_of(struct mg_scene *s, const struct mg_param *p);
const void *cfield_of(const struct mg_scene *s, const struct mg_param *p);
/** s[0..n) (or the string s) without surrounding white space; its length in *len. */
const char *trim_span(const char *s, int n, int *len);
const char *trim(const char *s, int *len);
/** s[0..n) equals word, ignoring case (word in lower case). */
bool equal_ci(const char *s, int n, const char *word);

/** The SI value v of p in p's show unit, as it reads back exactly. */
void format_value(const struct mg_param *p, double v, char *buf, size_t len);
/** p's range as "[0 mm, 200 mm]" or its choices; a bound to 4 digits. */
void describe_range(const struct mg_param *p, char *buf, size_t len);
void format_bound(const struct mg_param *p, double v, char *buf, size_t len);
/** Appends the comma-separated values text[0..n) of list p to *list (a bare number in
 * bare_unit, or SI if NULL); 0, or -1 with the reason in why. */
int list_append(const struct mg_param *p, const char *text, int n, const char *bare_unit,
                struct mg_list *list, char *why, size_t whylen);
/** The name of choice index in "a|b|c": true with *name, *len. */
bool choice_name(const char *choices, int index, const char **name, int *len);

/* Where a scene text sets each key (lines from 1; 0: not in the text). */
struct scene_lines {
	int first[MG_N_PARAMS];  /* the key's line */
	int last[MG_N_PARAMS];   /* its last continuation line (a list), else first */
	int header[MG_N_PARAMS]; /* the last [section] header of its section */
};
/** mg_scene_read_string() that also says where each key is (*lines). */
int scene_read_lines(const char *text, const char *name, struct mg_scene *scene,
                     struct mg_diags *diags, struct scene_lines *lines);

#endif
