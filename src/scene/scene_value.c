/*
 * Scene values as text (scene_io.h): a parameter's value read from text with
 * its unit and range, and written back so that it reads back exactly; the
 * messages' plumbing shared by the reader and the writer (scene_text.h).
 */
#include "scene_io.h"

#include "atomic_file.h"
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

void mg_diags_init(struct mg_diags *d)
{
	d->n = 0;
	d->dropped = 0;
}

/* Bytes of a UTF-8 sequence that starts with lead byte c (0: not a lead byte). */
static int utf8_length(unsigned char c)
{
	return c < 0x80                 ? 1
	       : c >= 0xc2 && c <= 0xdf ? 2
	       : c >= 0xe0 && c <= 0xef ? 3
	       : c >= 0xf0 && c <= 0xf4 ? 4
	                                : 0;
}

/* A message quotes what was read: control bytes and broken UTF-8 (binary
 * input, a latin-1 file) become '?', so the terminal shows text only. */
static void printable(char *text)
{
	unsigned char *p = (unsigned char *)text;
	while (*p) {
		int n = utf8_length(*p), ok = n > 0;
		for (int i = 1; ok && i < n; i++)
			ok = (p[i] & 0xc0) == 0x80;
		if (!ok || (n == 1 && (*p < 0x20 || *p == 0x7f))) {
			*p++ = '?';
			continue;
		}
		p += n;
	}
}

void diag(struct mg_diags *d, const char *fmt, ...)
{
	if (!d)
		return;
	if (d->n >= MG_DIAGS_MAX) {
		d->dropped++;
		return;
	}
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(d->text[d->n], MG_DIAG_LEN, fmt, ap);
	va_end(ap);
	printable(d->text[d->n++]);
}

void *field_of(struct mg_scene *s, const struct mg_param *p)
{
	return (char *)s + p->offset;
}

const void *cfield_of(const struct mg_scene *s, const struct mg_param *p)
{
	return (const char *)s + p->offset;
}

/* The span of s[0..n) without surrounding white space. */
const char *trim_span(const char *s, int n, int *len)
{
	while (n > 0 && isspace((unsigned char)*s))
		s++, n--;
	while (n > 0 && isspace((unsigned char)s[n - 1]))
		n--;
	*len = n;
	return s;
}

const char *trim(const char *s, int *len)
{
	return trim_span(s, (int)strlen(s), len);
}

bool equal_ci(const char *s, int n, const char *word)
{
	if ((int)strlen(word) != n)
		return false;
	for (int i = 0; i < n; i++)
		if (tolower((unsigned char)s[i]) != word[i])
			return false;
	return true;
}

/* ---- values ---- */

/* Formats an SI value of p in its show unit. */
void format_value(const struct mg_param *p, double v, char *buf, size_t len)
{
	if ((p->flags & MG_P_RIGID) && isinf(v) && v > 0.0)
		snprintf(buf, len, "rigid");
	else
		mg_quantity_format(v, p->show_unit, p->si_unit, buf, len);
}

/* The table's [min, max] (or (min, max] with MG_P_GT_MIN) for v, got is the text. */
static int check_range(const struct mg_param *p, double v, const char *got, int gotlen, char *why,
                       size_t whylen)
{
	char bound[64];
	bool gt = p->flags & MG_P_GT_MIN;
	if (gt ? !(v > p->min) : !(v >= p->min)) {
		format_value(p, p->min, bound, sizeof bound);
		mg_say(why, whylen, "must be %s %s (got %.*s)", gt ? ">" : ">=", bound, gotlen,
		       got);
		return -1;
	}
	if (!(v <= p->max)) {
		format_value(p, p->max, bound, sizeof bound);
		mg_say(why, whylen, "must be <= %s (got %.*s)", bound, gotlen, got);
		return -1;
	}
	return 0;
}

/* True if b[0..n) is a number without a unit. */
static bool bare_number(const char *b, int n)
{
	const char *end;
	double x;
	if (n <= 0 || mg_number_parse(b, &end, &x) != 0)
		return false;
	while (end < b + n && isspace((unsigned char)*end))
		end++;
	return end == b + n;
}

/*
 * A bare number b[0..n) = v in SI is out of p's range: the reason says what
 * it was taken as, and if the same number in the show unit is in range, how
 * to write that ("400 (a bare number is m/s = 1440 km/h) must be <= 1080
 * km/h; write 400km/h").
 */
static void bare_hint(const struct mg_param *p, double v, const char *b, int n, char *why,
                      size_t whylen)
{
	char shown[64], bound[64], meant[VALUE_MAX + 64], fix[VALUE_MAX + 80] = "";
	bool gt = p->flags & MG_P_GT_MIN, low = gt ? !(v > p->min) : !(v >= p->min);
	format_value(p, v, shown, sizeof shown);
	format_value(p, low ? p->min : p->max, bound, sizeof bound);
	snprintf(meant, sizeof meant, "%.*s %s", n, b, p->show_unit);
	double w;
	if (mg_quantity_parse(meant, p->si_unit, p->show_unit, &w, NULL, 0) == 0 &&
	    check_range(p, w, meant, (int)strlen(meant), NULL, 0) == 0)
		snprintf(fix, sizeof fix, "; write %.*s%s", n, b, p->show_unit);
	mg_say(why, whylen, "%.*s (a bare number is %s = %s) must be %s %s%s", n, b, p->si_unit,
	       shown, low ? (gt ? ">" : ">=") : "<=", bound, fix);
}

/*
 * A value of p: "auto", or a number with a unit of p's dimension.  A bare
 * number is in bare_unit (the explorer: the unit on screen) or, when NULL,
 * in SI (files and --set); a bare SI number out of range says what it was
 * taken as and how to write what was probably meant.
 */
/*
 * A share (SI "1", shown in %) given with a unit of something else, "7.5mm":
 * what it is a share of, rather than "must be a plain number".  criteria.gap_min
 * is one of vehicle.gap (criteria.def, M-9.7: its help says "a share of h0").
 */
static void share_hint(const struct mg_param *p, const char *b, int n, char *why, size_t whylen)
{
	if (strcmp(p->si_unit, "1") != 0 || strcmp(p->show_unit, "%") != 0 ||
	    strncmp(why, "must be a plain number", 22) != 0)
		return;
	mg_say(why, whylen,
	       "is a share%s: a plain number or a percentage, e.g. 0.5 or 50 %% (got "
	       "'%.*s')",
	       strstr(p->help, "share of h0") ? " of vehicle.gap" : "", n, b);
}

static int parse_real_in(const struct mg_param *p, const char *text, const char *bare_unit,
                         double *out, char *why, size_t whylen)
{
	int n;
	const char *b = trim(text, &n);
	if ((p->flags & MG_P_RIGID) && equal_ci(b, n, "rigid")) {
		*out = INFINITY;
		return 0;
	}
	if ((p->flags & MG_P_NONE) && equal_ci(b, n, "none")) {
		*out = NAN;
		return 0;
	}
	if (equal_ci(b, n, "auto")) {
		if (!(p->flags & MG_P_AUTO)) {
			mg_say(why, whylen, "cannot be auto (got '%.*s')", n, b);
			return -1;
		}
		*out = NAN;
		return 0;
	}
	bool bare = bare_number(b, n);
	char with_unit[VALUE_MAX + 64];
	if (bare && bare_unit && strcmp(bare_unit, "1") != 0 && n < VALUE_MAX) {
		snprintf(with_unit, sizeof with_unit, "%.*s %s", n, b, bare_unit);
		text = with_unit;
		b = trim(text, &n);
		bare = false;
	}
	double v;
	const char *end;
	if (mg_number_parse(b, &end, &v) ==
	    MG_NUM_RANGE) { /* 1e-320, 1e999: the key's range says */
		char range[160];
		describe_range(p, range, sizeof range);
		mg_say(why, whylen, "%.*s is beyond what a double holds: %s takes %s", n, b,
		       p->name, range);
		return -1;
	}
	if (mg_quantity_parse(text, p->si_unit, p->show_unit, &v, why, whylen)) {
		share_hint(p, b, n, why, whylen);
		return -1;
	}
	if (check_range(p, v, b, n, why, whylen)) {
		if (bare && strcmp(p->show_unit, p->si_unit) != 0)
			bare_hint(p, v, b, n, why, whylen);
		return -1;
	}
	*out = v;
	return 0;
}

/* Plain decimal digits, with a sign if allow_sign: no unit, no fraction, no exponent. */
static bool all_digits(const char *b, int n, bool allow_sign)
{
	int i = 0;
	if (allow_sign && i < n && (b[i] == '+' || b[i] == '-'))
		i++;
	if (i == n)
		return false;
	for (; i < n; i++)
		if (!isdigit((unsigned char)b[i]))
			return false;
	return true;
}

static int parse_int(const struct mg_param *p, const char *text, int *out, char *why, size_t whylen)
{
	int n;
	const char *b = trim(text, &n);
	if (n == 0) {
		mg_say(why, whylen, "missing value");
		return -1;
	}
	if (!all_digits(b, n, true)) {
		mg_say(why, whylen, "must be an integer (got '%.*s')", n, b);
		return -1;
	}
	long v = strtol(
	    b, NULL,
	    10); /* stops at the trailing blank or NUL; ERANGE gives LONG_MAX, out of range */
	if (check_range(p, (double)v, b, n, why, whylen))
		return -1;
	assert(v >= INT_MIN && v <= INT_MAX); /* the table's range is within int */
	*out = (int)v;
	return 0;
}

static int parse_seed(const char *text, uint64_t *out, char *why, size_t whylen)
{
	int n;
	const char *b = trim(text, &n);
	if (n == 0) {
		mg_say(why, whylen, "missing value");
		return -1;
	}
	errno = 0;
	unsigned long long v = all_digits(b, n, false) ? strtoull(b, NULL, 10) : 0;
	if (!all_digits(b, n, false) || errno == ERANGE || v > UINT64_MAX) {
		mg_say(why, whylen, "must be an unsigned 64-bit integer (got '%.*s')", n, b);
		return -1;
	}
	*out = (uint64_t)v;
	return 0;
}

static int parse_bool(const char *text, bool *out, char *why, size_t whylen)
{
	static const char *const yes[] = {"yes", "true", "on", "1"};
	static const char *const no[] = {"no", "false", "off", "0"};
	int n;
	const char *b = trim(text, &n);
	for (int i = 0; i < 4; i++) {
		if (equal_ci(b, n, yes[i])) {
			*out = true;
			return 0;
		}
		if (equal_ci(b, n, no[i])) {
			*out = false;
			return 0;
		}
	}
	mg_say(why, whylen, "must be yes or no (or true/false, on/off, 1/0) (got '%.*s')", n, b);
	return -1;
}

/* The index-th name of "a|b|c" as (start, length); false past the end. */
bool choice_name(const char *choices, int index, const char **name, int *len)
{
	const char *s = choices;
	for (int i = 0; i < index; i++) {
		s = strchr(s, '|');
		if (!s)
			return false;
		s++;
	}
	const char *bar = strchr(s, '|');
	*name = s;
	*len = bar ? (int)(bar - s) : (int)strlen(s);
	return *len > 0;
}

static int parse_enum(const struct mg_param *p, const char *text, int *out, char *why,
                      size_t whylen)
{
	int n;
	const char *b = trim(text, &n);
	const char *name;
	int len;
	for (int i = 0; choice_name(p->choices, i, &name, &len); i++)
		if (len == n && strncmp(name, b, (size_t)n) == 0) {
			*out = i;
			return 0;
		}
	char list[128] = "";
	size_t used = 0;
	for (int i = 0; choice_name(p->choices, i, &name, &len) && used < sizeof list; i++)
		used += (size_t)snprintf(list + used, sizeof list - used, "%s%.*s", i ? ", " : "",
		                         len, name);
	mg_say(why, whylen, "must be one of %s (got '%.*s')", list, n, b);
	return -1;
}

/*
 * Appends the comma-separated values of text[0..n) to *list, each with an
 * optional unit and range-checked.  An empty text appends nothing.
 */
int list_append(const struct mg_param *p, const char *text, int n, const char *bare_unit,
                struct mg_list *list, char *why, size_t whylen)
{
	text = trim_span(text, n, &n);
	if (n == 0)
		return 0;
	const char *s = text, *end = text + n;
	for (;;) {
		const char *comma = memchr(s, ',', (size_t)(end - s));
		const char *e = comma ? comma : end;
		int in;
		const char *ib = trim_span(s, (int)(e - s), &in);
		int index = list->n + 1;
		if (in == 0) {
			mg_say(why, whylen, "value %d is missing", index);
			return -1;
		}
		if (list->n >= MG_MAX_SPANS + 1) {
			mg_say(why, whylen, "has more than %d values", MG_MAX_SPANS + 1);
			return -1;
		}
		char item[VALUE_MAX];
		if (in >= (int)sizeof item) {
			mg_say(why, whylen, "value %d is too long", index);
			return -1;
		}
		memcpy(item, ib, (size_t)in);
		item[in] = '\0';
		char reason[WHY_MAX];
		double v;
		if (parse_real_in(p, item, bare_unit, &v, reason, sizeof reason)) {
			mg_say(why, whylen, "value number %d: %s", index, reason);
			return -1;
		}
		list->v[list->n++] = v;
		if (!comma)
			return 0;
		s = comma + 1;
	}
}

int mg_param_set_text(struct mg_scene *scene, const struct mg_param *p, const char *text, char *why,
                      size_t whylen)
{
	return mg_param_set_text_in(scene, p, text, NULL, why, whylen);
}

int mg_param_set_shown(struct mg_scene *scene, const struct mg_param *p, const char *text,
                       char *why, size_t whylen)
{
	return mg_param_set_text_in(scene, p, text, p->show_unit, why, whylen);
}

int mg_param_set_text_in(struct mg_scene *scene, const struct mg_param *p, const char *text,
                         const char *bare_unit, char *why, size_t whylen)
{
	void *f = field_of(scene, p);
	switch (p->kind) {
	case MG_KIND_REAL: {
		double v;
		if (parse_real_in(p, text, bare_unit, &v, why, whylen))
			return -1;
		*(double *)f = v;
		return 0;
	}
	case MG_KIND_INT: {
		int v;
		if (parse_int(p, text, &v, why, whylen))
			return -1;
		*(int *)f = v;
		return 0;
	}
	case MG_KIND_ENUM: {
		int v;
		if (parse_enum(p, text, &v, why, whylen))
			return -1;
		*(int *)f = v; /* as mg_scene_default() stores enums */
		return 0;
	}
	case MG_KIND_BOOL: {
		bool v;
		if (parse_bool(text, &v, why, whylen))
			return -1;
		*(bool *)f = v;
		return 0;
	}
	case MG_KIND_SEED: {
		uint64_t v;
		if (parse_seed(text, &v, why, whylen))
			return -1;
		*(uint64_t *)f = v;
		return 0;
	}
	case MG_KIND_LIST: {
		struct mg_list list;
		memset(&list, 0, sizeof list); /* unused tail zero: scenes compare with memcmp */
		if (list_append(p, text, (int)strlen(text), bare_unit, &list, why, whylen))
			return -1;
		*(struct mg_list *)f = list;
		return 0;
	}
	case MG_KIND_PATH: {
		size_t n = strlen(text);
		if (n >= MG_PATH_LEN) {
			snprintf(why, whylen, "path longer than %d bytes", MG_PATH_LEN - 1);
			return -1;
		}
		memset(f, 0, MG_PATH_LEN); /* unused tail zero: scenes compare with memcmp */
		memcpy(f, text, n);
		return 0;
	}
	}
	assert(!"unknown parameter kind");
	return -1;
}

double mg_param_shown(const struct mg_param *p, double si)
{
	struct mg_unit u;
	if (mg_unit_parse(p->show_unit, &u, NULL, 0) != 0 || u.num == u.den)
		return si;
	/* by the larger of the exact ratio's two integers: 400 km/h is v * 3.6 (3600 / 1000),
	 * 2.5e7 kN*m^2 is EI / 1000, as a hand-written conversion would give them */
	return u.num > u.den ? si / (u.num / u.den) : si * (u.den / u.num);
}

void mg_param_get_text(const struct mg_scene *scene, const struct mg_param *p, char *buf,
                       size_t len)
{
	const void *f = cfield_of(scene, p);
	const char *name;
	int n;
	assert(len > 0);
	switch (p->kind) {
	case MG_KIND_REAL: {
		double v = *(const double *)f;
		if (isnan(v))
			snprintf(buf, len, "%s", p->flags & MG_P_NONE ? "none" : "auto");
		else
			format_value(p, v, buf, len);
		return;
	}
	case MG_KIND_INT: snprintf(buf, len, "%d", *(const int *)f); return;
	case MG_KIND_ENUM:
		if (choice_name(p->choices, *(const int *)f, &name, &n))
			snprintf(buf, len, "%.*s", n, name);
		else
			snprintf(buf, len, "%d",
			         *(const int *)f); /* out of the table: refused on reading */
		return;
	case MG_KIND_BOOL: snprintf(buf, len, "%s", *(const bool *)f ? "yes" : "no"); return;
	case MG_KIND_SEED: snprintf(buf, len, "%" PRIu64, *(const uint64_t *)f); return;
	case MG_KIND_LIST: {
		const struct mg_list *list = f;
		size_t used = 0;
		buf[0] = '\0';
		for (int k = 0; k < list->n && used < len; k++) {
			char item[64];
			format_value(p, list->v[k], item, sizeof item);
			used +=
			    (size_t)snprintf(buf + used, len - used, "%s%s", k ? ", " : "", item);
		}
		return;
	}
	case MG_KIND_PATH: snprintf(buf, len, "%s", (const char *)f); return;
	}
	assert(!"unknown parameter kind");
}

/* ---- the table as text ---- */

/* A bound for people to read: 4 digits in the show unit (parsing uses the exact table value). */
void format_bound(const struct mg_param *p, double v, char *buf, size_t len)
{
	struct mg_unit u;
	if (p->kind != MG_KIND_INT && mg_unit_parse(p->show_unit, &u, NULL, 0) == 0 &&
	    strcmp(p->show_unit, "1") != 0)
		snprintf(buf, len, "%.4g %s", v * u.den / u.num, p->show_unit);
	else
		snprintf(buf, len, "%.4g", v);
}

void describe_range(const struct mg_param *p, char *buf, size_t len)
{
	char lo[64], hi[64];
	switch (p->kind) {
	case MG_KIND_REAL:
	case MG_KIND_LIST:
	case MG_KIND_INT:
		format_bound(p, p->min, lo, sizeof lo);
		format_bound(p, p->max, hi, sizeof hi);
		snprintf(buf, len, "%s%s, %s]%s", p->flags & MG_P_GT_MIN ? "(" : "[", lo, hi,
		         p->flags & MG_P_AUTO    ? " or auto"
		         : p->flags & MG_P_RIGID ? " or rigid"
		         : p->flags & MG_P_NONE  ? " or none"
		                                 : "");
		return;
	case MG_KIND_ENUM: snprintf(buf, len, "%s", p->choices); return;
	case MG_KIND_BOOL: snprintf(buf, len, "yes|no"); return;
	case MG_KIND_SEED: snprintf(buf, len, "[0, 2^64-1]"); return;
	case MG_KIND_PATH: snprintf(buf, len, "a file name"); return;
	}
}

void mg_params_print(FILE *f)
{
	struct mg_scene def = mg_scene_default();
	fprintf(f, "%-28s %-16s %-9s %-28s %s\n", "key", "default", "SI unit", "range", "help");
	for (int i = 0; i < mg_param_count; i++) {
		const struct mg_param *p = &mg_params[i];
		char value[VALUE_MAX], range[160];
		mg_param_get_text(&def, p, value, sizeof value);
		describe_range(p, range, sizeof range);
		fprintf(f, "%-28s %-16s %-9s %-28s %s\n", p->name,
		        (p->kind == MG_KIND_LIST || p->kind == MG_KIND_PATH) && !*value ? "(empty)"
		                                                                        : value,
		        p->si_unit, range, p->help);
	}
}
