/* Units of scene values (see units.h). */
#include "units.h"

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct unit_symbol {
	const char *name;
	double num, den; /* exact integers: 1 mm = 1/1000 m */
	signed char dim[MG_N_DIMS];
	unsigned flags;
};

/* Dimensions as exponents of (kg, m, s, A). */
/* clang-format off */
#define D_NONE {0, 0, 0, 0}
#define D_LENGTH {0, 1, 0, 0}
#define D_MASS {1, 0, 0, 0}
#define D_TIME {0, 0, 1, 0}
#define D_FREQ {0, 0, -1, 0}
#define D_FORCE {1, 1, -2, 0}
#define D_CURRENT {0, 0, 0, 1}
#define D_VOLT {1, 2, -3, -1}
#define D_OHM {1, 2, -3, -2}
#define D_HENRY {1, 2, -2, -2}
#define D_WATT {1, 2, -3, 0}
#define D_PASCAL {1, -1, -2, 0}
/* clang-format on */

/* What people type; deliberately no generic prefix rule ("ms" is a
 * millisecond, never metre*second; "mm" a millimetre). */
static const struct unit_symbol unit_symbols[] = {
    {"1", 1, 1, D_NONE, 0},
    {"%", 1, 100, D_NONE, 0},
    {"rad", 1, 1, D_NONE, MG_UNIT_RAD},
    {"m", 1, 1, D_LENGTH, 0},
    {"mm", 1, 1000, D_LENGTH, 0},
    {"um", 1, 1000000, D_LENGTH, 0},
    {"\xc2\xb5"
     "m",
     1, 1000000, D_LENGTH, 0},
    {"\xce\xbc"
     "m",
     1, 1000000, D_LENGTH, 0}, /* Greek mu, U+03BC */
    {"nm", 1, 1000000000, D_LENGTH, 0},
    {"cm", 1, 100, D_LENGTH, 0},
    {"km", 1000, 1, D_LENGTH, 0},
    {"kg", 1, 1, D_MASS, 0},
    {"g", 1, 1000, D_MASS, 0},
    {"t", 1000, 1, D_MASS, 0},
    {"s", 1, 1, D_TIME, 0},
    {"ms", 1, 1000, D_TIME, 0},
    {"us", 1, 1000000, D_TIME, 0},
    {"\xc2\xb5"
     "s",
     1, 1000000, D_TIME, 0},
    {"\xce\xbc"
     "s",
     1, 1000000, D_TIME, 0},
    {"ns", 1, 1000000000, D_TIME, 0},
    {"min", 60, 1, D_TIME, 0},
    {"h", 3600, 1, D_TIME, 0},
    {"Hz", 1, 1, D_FREQ, MG_UNIT_HZ},
    {"N", 1, 1, D_FORCE, 0},
    {"kN", 1000, 1, D_FORCE, 0},
    {"MN", 1000000, 1, D_FORCE, 0},
    {"A", 1, 1, D_CURRENT, 0},
    {"mA", 1, 1000, D_CURRENT, 0},
    {"V", 1, 1, D_VOLT, 0},
    {"kV", 1000, 1, D_VOLT, 0},
    {"Ohm", 1, 1, D_OHM, 0},
    {"ohm", 1, 1, D_OHM, 0},
    {"mOhm", 1, 1000, D_OHM, 0},
    {"H", 1, 1, D_HENRY, 0},
    {"mH", 1, 1000, D_HENRY, 0},
    {"W", 1, 1, D_WATT, 0},
    {"kW", 1000, 1, D_WATT, 0},
    {"Pa", 1, 1, D_PASCAL, 0},
    {"kPa", 1000, 1, D_PASCAL, 0},
    {"MPa", 1000000, 1, D_PASCAL, 0},
    {"GPa", 1000000000, 1, D_PASCAL, 0},
};

enum { UNIT_MAX_DEPTH = 8, UNIT_MAX_EXPONENT = 16 };

/*
 * The C locale for the numbers of one call.  strtod and printf follow
 * LC_NUMERIC, and a face (the explorer, for curses) may have called
 * setlocale(LC_ALL, "") where the decimal point is a comma.  uselocale()
 * changes only this thread, so no global state is touched.
 */
struct c_numeric {
	locale_t c, old;
};

static void c_numeric_begin(struct c_numeric *l)
{
	l->c = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
	l->old = l->c ? uselocale(l->c) : (locale_t)0;
}

static void c_numeric_end(struct c_numeric *l)
{
	if (l->c) {
		uselocale(l->old);
		freelocale(l->c);
	}
}

/* Writes a reason into why (which may be NULL). */
void mg_say(char *why, size_t len, const char *fmt, ...)
{
	if (!why || len == 0)
		return;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(why, len, fmt, ap);
	va_end(ap);
}

/* ---- unit expressions ---- */

static void unit_one(struct mg_unit *u)
{
	memset(u, 0, sizeof *u);
	u->num = 1.0;
	u->den = 1.0;
}

/* u := u * v (sign 1) or u / v (sign -1). */
static void unit_combine(struct mg_unit *u, const struct mg_unit *v, int sign)
{
	if (sign > 0) {
		u->num *= v->num;
		u->den *= v->den;
	} else {
		u->num *= v->den;
		u->den *= v->num;
	}
	for (int i = 0; i < MG_N_DIMS; i++)
		u->dim[i] += sign * v->dim[i];
	u->flags |= v->flags;
}

static void unit_pow(struct mg_unit *u, int n)
{
	struct mg_unit base = *u;
	unit_one(u);
	u->flags = base.flags;
	for (int i = 0; i < (n < 0 ? -n : n); i++)
		unit_combine(u, &base, n < 0 ? -1 : 1);
}

struct unit_lexer {
	const char *text; /* the whole expression, for messages */
	const char *p;
	int depth;
	char *why;
	size_t whylen;
};

static int lex_fail(struct unit_lexer *lx, const char *what)
{
	mg_say(lx->why, lx->whylen, "%s '%s'", what, lx->text);
	return -1;
}

static void skip_blanks(const char **p)
{
	while (**p == ' ' || **p == '\t')
		(*p)++;
}

static int parse_product(struct unit_lexer *lx, struct mg_unit *u);

/* factor := symbol | '(' product ')', either followed by '^' [+-] digits */
static int parse_factor(struct unit_lexer *lx, struct mg_unit *u)
{
	skip_blanks(&lx->p);
	const char *p = lx->p;
	if (*p == '(') {
		if (lx->depth >= UNIT_MAX_DEPTH)
			return lex_fail(lx, "too many parentheses in unit");
		lx->p++;
		lx->depth++;
		if (parse_product(lx, u))
			return -1;
		skip_blanks(&lx->p);
		if (*lx->p != ')')
			return lex_fail(lx, "missing ')' in unit");
		lx->p++;
		lx->depth--;
	} else {
		size_t n = 0;
		if (*p == '%' || *p == '1')
			n = 1;
		else
			/* a byte above 0x7f belongs to a UTF-8 name such as "µm" (U+00B5) */
			while (isalpha((unsigned char)p[n]) || (unsigned char)p[n] >= 0x80)
				n++;
		if (n == 0)
			return lex_fail(lx, "malformed unit");
		const struct unit_symbol *sym = NULL;
		for (size_t i = 0; i < sizeof unit_symbols / sizeof unit_symbols[0]; i++)
			if (strlen(unit_symbols[i].name) == n &&
			    strncmp(unit_symbols[i].name, p, n) == 0)
				sym = &unit_symbols[i];
		if (!sym) {
			mg_say(lx->why, lx->whylen, "unknown unit '%.*s'", (int)n, p);
			return -1;
		}
		unit_one(u);
		u->num = sym->num;
		u->den = sym->den;
		for (int i = 0; i < MG_N_DIMS; i++)
			u->dim[i] = sym->dim[i];
		u->flags = sym->flags;
		lx->p += n;
	}
	if (*lx->p == '^') {
		const char *q = lx->p + 1;
		int sign = 1;
		if (*q == '-' || *q == '+')
			sign = *q++ == '-' ? -1 : 1;
		if (!isdigit((unsigned char)*q))
			return lex_fail(lx, "malformed exponent in unit");
		long e = 0;
		while (isdigit((unsigned char)*q) && e <= UNIT_MAX_EXPONENT)
			e = 10 * e + (*q++ - '0');
		if (e > UNIT_MAX_EXPONENT)
			return lex_fail(lx, "exponent too large in unit");
		unit_pow(u, sign * (int)e);
		lx->p = q;
	}
	return 0;
}

/* product := factor (('*' | '/') factor)*, left to right: a/b*c = (a/b)*c */
static int parse_product(struct unit_lexer *lx, struct mg_unit *u)
{
	if (parse_factor(lx, u))
		return -1;
	for (;;) {
		skip_blanks(&lx->p);
		char op = *lx->p;
		if (op != '*' && op != '/')
			return 0;
		lx->p++;
		struct mg_unit v;
		if (parse_factor(lx, &v))
			return -1;
		unit_combine(u, &v, op == '*' ? 1 : -1);
	}
}

int mg_unit_parse(const char *text, struct mg_unit *unit, char *why, size_t whylen)
{
	struct unit_lexer lx = {text, text, 0, why, whylen};
	struct mg_unit u;
	if (parse_product(&lx, &u))
		return -1;
	skip_blanks(&lx.p);
	if (*lx.p != '\0')
		return lex_fail(&lx, isalpha((unsigned char)*lx.p) || *lx.p == '%'
		                         ? "use '*' between the symbols of unit"
		                         : "malformed unit");
	*unit = u;
	return 0;
}

bool mg_unit_compatible(const struct mg_unit *a, const struct mg_unit *b)
{
	for (int i = 0; i < MG_N_DIMS; i++)
		if (a->dim[i] != b->dim[i])
			return false;
	bool a_hz = a->flags & MG_UNIT_HZ, b_hz = b->flags & MG_UNIT_HZ;
	bool a_rad = a->flags & MG_UNIT_RAD, b_rad = b->flags & MG_UNIT_RAD;
	return !((a_hz && b_rad) || (a_rad && b_hz));
}

/* ---- numbers ---- */

static bool starts_with_ci(const char *s, const char *word)
{
	for (; *word; s++, word++)
		if (tolower((unsigned char)*s) != *word)
			return false;
	return true;
}

/* mg_number_parse() in whatever locale is current (callers set C). */
static int number_parse_raw(const char *text, const char **end, double *x)
{
	const char *p = text;
	if (*p == '+' || *p == '-')
		p++;
	const char *mantissa = p;
	int digits = 0;
	while (isdigit((unsigned char)*p))
		p++, digits++;
	if (*p == '.')
		for (p++; isdigit((unsigned char)*p); p++)
			digits++;
	if (digits == 0)
		return starts_with_ci(mantissa, "nan") || starts_with_ci(mantissa, "inf")
		           ? MG_NUM_NONFINITE
		           : MG_NUM_NONE;
	if (mantissa[0] == '0' && (mantissa[1] == 'x' || mantissa[1] == 'X'))
		return MG_NUM_HEX;
	if (*p == 'e' || *p == 'E') {
		/* "2e" or "2em" is the number 2 followed by a unit, as strtod reads it */
		const char *q = p + 1;
		if (*q == '+' || *q == '-')
			q++;
		if (isdigit((unsigned char)*q)) {
			while (isdigit((unsigned char)*q))
				q++;
			p = q;
		}
	}
	errno = 0;
	char *stop;
	double v = strtod(text, &stop);
	int err = errno;
	if (stop != p)
		return MG_NUM_NONE; /* strtod disagrees: not in the C locale */
	if (err == ERANGE || !isfinite(v))
		return MG_NUM_RANGE;
	*x = v == 0.0 ? 0.0 : v; /* "-0" is 0: no key is printed as "-0 m" */
	*end = p;
	return 0;
}

int mg_number_parse(const char *text, const char **end, double *x)
{
	struct c_numeric loc;
	c_numeric_begin(&loc);
	int r = number_parse_raw(text, end, x);
	c_numeric_end(&loc);
	return r;
}

/* ---- quantities ---- */

/* value * num / den: exact-integer factors keep "15 mm" the same double as 0.015; divided
 * first where the product alone would overflow ("1e308 km/h" is 2.8e307 m/s) */
static double to_si(double value, const struct mg_unit *u)
{
	double x = value * u->num / u->den;
	return isfinite(x) ? x : value / u->den * u->num;
}

/* The no-break spaces people paste between a number and its unit (U+00A0,
 * U+202F), as plain spaces: "30\u00a0mm" reads as "30 mm".  False if too long. */
static bool plain_spaces(const char *text, char *out, size_t len)
{
	size_t o = 0;
	for (const char *p = text; *p; p++) {
		if (o + 1 >= len)
			return false;
		if ((unsigned char)p[0] == 0xc2 && (unsigned char)p[1] == 0xa0) {
			out[o++] = ' ';
			p++;
		} else if ((unsigned char)p[0] == 0xe2 && (unsigned char)p[1] == 0x80 &&
		           (unsigned char)p[2] == 0xaf) {
			out[o++] = ' ';
			p += 2;
		} else {
			out[o++] = *p;
		}
	}
	out[o] = '\0';
	return true;
}

/* ---- "did you mean": a unit of the right kind that was typed another way ---- */

/* text's letters, digits and UTF-8 bytes, lower case: "km/h" and "KMH" are both "kmh" */
static void squash(const char *text, char *out, size_t len)
{
	size_t k = 0;
	for (const unsigned char *p = (const unsigned char *)text; *p && k + 1 < len; p++)
		if (isalnum(*p) || *p >= 0x80)
			out[k++] = (char)tolower(*p);
	out[k] = '\0';
}

/* Whether a and b differ by at most one insertion, deletion or substitution. */
static bool one_edit(const char *a, const char *b)
{
	size_t na = strlen(a), nb = strlen(b);
	if (na < nb)
		return one_edit(b, a);
	if (na - nb > 1)
		return false;
	size_t i = 0;
	while (i < nb && a[i] == b[i])
		i++;
	if (i == na)
		return true;
	return strcmp(a + i + 1, na == nb ? b + i + 1 : b + i) == 0;
}

/* How near typed is to unit: 0 the same letters (case, '/', '*', '^' and blanks aside),
 * 1 one letter off (units of three letters or more), 2 not near. */
static int unit_nearness(const char *typed, const char *unit)
{
	char a[64], b[64];
	squash(typed, a, sizeof a);
	squash(unit, b, sizeof b);
	if (a[0] == '\0' || b[0] == '\0')
		return 2;
	if (strcmp(a, b) == 0)
		return 0;
	return strlen(b) >= 3 && strlen(a) >= 3 && one_edit(a, b) ? 1 : 2;
}

/* Spellings people use for a unit that is not one of ours. */
static const struct {
	const char *typed, *unit;
} unit_aliases[] = {
    {"kph", "km/h"}, {"kmph", "km/h"}, {"mps", "m/s"},  {"hertz", "Hz"},
    {"sec", "s"},    {"secs", "s"},    {"hr", "h"},     {"hrs", "h"},
    {"tonne", "t"},  {"tonnes", "t"},  {"ohms", "Ohm"},
};

static bool is_symbol(const char *name, size_t n)
{
	for (size_t i = 0; i < sizeof unit_symbols / sizeof unit_symbols[0]; i++)
		if (strlen(unit_symbols[i].name) == n &&
		    strncmp(unit_symbols[i].name, name, n) == 0)
			return true;
	return false;
}

/* The symbol (or alias's unit) nearest to the word w of n bytes, NULL if none is near. */
static const char *nearest_symbol(const char *w, size_t n)
{
	char word[64];
	snprintf(word, sizeof word, "%.*s", (int)n, w);
	for (size_t i = 0; i < sizeof unit_aliases / sizeof unit_aliases[0]; i++)
		if (unit_nearness(word, unit_aliases[i].typed) == 0)
			return unit_aliases[i].unit;
	const char *best = NULL;
	int near = 2;
	for (size_t i = 0; i < sizeof unit_symbols / sizeof unit_symbols[0]; i++) {
		int d = unit_nearness(word, unit_symbols[i].name);
		if (d < near)
			near = d, best = unit_symbols[i].name;
	}
	return best;
}

/* typed with each word that is not a symbol replaced by the nearest one, into out; false
 * if a word has none near. */
static bool respell(const char *typed, char *out, size_t len)
{
	size_t k = 0;
	for (const char *p = typed; *p;) {
		size_t n = 0;
		while (isalpha((unsigned char)p[n]) || (unsigned char)p[n] >= 0x80)
			n++;
		const char *put = p;
		size_t m = n ? n : 1;
		if (n && !is_symbol(p, n)) {
			put = nearest_symbol(p, n);
			if (!put)
				return false;
			m = strlen(put);
		}
		if (k + m + 1 > len)
			return false;
		memcpy(out + k, put, m);
		k += m;
		p += n ? n : 1;
	}
	out[k] = '\0';
	return true;
}

/* Offers in out a unit of want's kind that typed (an unknown unit) may have meant: the
 * key's show or SI unit typed another way, or typed with its unknown words respelt as the
 * nearest symbols; false if none is near or of the right kind. */
static bool suggest_unit(const char *typed, const struct mg_unit *want, const char *si_unit,
                         const char *show_unit, char *out, size_t len)
{
	const char *named[] = {show_unit, si_unit};
	for (size_t i = 0; i < sizeof named / sizeof named[0]; i++)
		if (strcmp(named[i], "1") != 0 && unit_nearness(typed, named[i]) == 0) {
			snprintf(out, len, "%s", named[i]);
			return true;
		}
	struct mg_unit u;
	for (size_t i = 0; i < sizeof unit_aliases / sizeof unit_aliases[0]; i++)
		if (unit_nearness(typed, unit_aliases[i].typed) == 0 &&
		    mg_unit_parse(unit_aliases[i].unit, &u, NULL, 0) == 0 &&
		    mg_unit_compatible(want, &u)) {
			snprintf(out, len, "%s", unit_aliases[i].unit);
			return true;
		}
	return respell(typed, out, len) && mg_unit_parse(out, &u, NULL, 0) == 0 &&
	       mg_unit_compatible(want, &u);
}

/* Adds to the message in why, about the unit typed after the number b..end, the value
 * written with a unit of want's kind near what was typed, if there is one. */
static void offer_unit(const char *b, int n, const char *end, const struct mg_unit *want,
                       const char *si_unit, const char *show_unit, char *why, size_t whylen)
{
	char unit[64], typed[64];
	snprintf(typed, sizeof typed, "%.*s", (int)(n - (end - b)), end);
	int digits = (int)(end - b);
	while (digits > 0 && isspace((unsigned char)b[digits - 1]))
		digits--;
	size_t k = why ? strlen(why) : 0;
	if (why && suggest_unit(typed, want, si_unit, show_unit, unit, sizeof unit) &&
	    strcmp(unit, typed) != 0)
		mg_say(why + k, whylen - k, "; did you mean '%.*s %s'?", digits, b, unit);
}

static int quantity_parse_raw(const char *text, const char *si_unit, const char *show_unit,
                              double *si, char *why, size_t whylen)
{
	char plain[1024];
	if (plain_spaces(text, plain, sizeof plain))
		text = plain;
	const char *b = text;
	while (isspace((unsigned char)*b))
		b++;
	int n = (int)strlen(b);
	while (n > 0 && isspace((unsigned char)b[n - 1]))
		n--;
	if (n == 0) {
		mg_say(why, whylen, "missing value");
		return -1;
	}
	double v;
	const char *end;
	switch (number_parse_raw(b, &end, &v)) {
	case 0: break;
	case MG_NUM_NONFINITE:
		mg_say(why, whylen, "must be a finite number (got '%.*s')", n, b);
		return -1;
	case MG_NUM_HEX:
		mg_say(why, whylen, "must be a decimal number (got '%.*s')", n, b);
		return -1;
	case MG_NUM_RANGE:
		mg_say(why, whylen, "is out of the range of a double (got '%.*s')", n, b);
		return -1;
	default: mg_say(why, whylen, "is not a number (got '%.*s')", n, b); return -1;
	}
	struct mg_unit want, got;
	if (mg_unit_parse(si_unit, &want, NULL, 0) != 0) {
		assert(!"params.def: bad si_unit");
		mg_say(why, whylen, "has a bad SI unit in the table (got '%.*s')", n, b);
		return -1;
	}
	while (isspace((unsigned char)*end))
		end++;
	if (*end == '\0') {
		got = want; /* a bare number is in the SI unit */
		got.num = got.den = 1.0;
	} else {
		char reason[96];
		if (mg_unit_parse(end, &got, reason, sizeof reason) != 0) {
			mg_say(why, whylen, "%s (got '%.*s')", reason, n, b);
			if (strncmp(reason, "unknown unit", 12) == 0)
				offer_unit(b, n, end, &want, si_unit, show_unit, why, whylen);
			return -1;
		}
		if (!mg_unit_compatible(&want, &got)) {
			if (strcmp(si_unit, "1") == 0)
				mg_say(why, whylen, "must be a plain number (got '%.*s')", n, b);
			else if (strcmp(show_unit, si_unit) == 0)
				mg_say(
				    why, whylen,
				    "must be in %s or another unit of the same kind (got '%.*s')",
				    si_unit, n, b);
			else
				mg_say(why, whylen,
				       "must be in %s or another unit of %s (got '%.*s')",
				       show_unit, si_unit, n, b);
			offer_unit(b, n, end, &want, si_unit, show_unit, why, whylen);
			return -1;
		}
	}
	double x = to_si(v, &got);
	if (!isfinite(x)) {
		mg_say(why, whylen, "is out of the range of a double (got '%.*s')", n, b);
		return -1;
	}
	*si = x;
	return 0;
}

int mg_quantity_parse(const char *text, const char *si_unit, const char *show_unit, double *si,
                      char *why, size_t whylen)
{
	struct c_numeric loc;
	c_numeric_begin(&loc);
	int r = quantity_parse_raw(text, si_unit, show_unit, si, why, whylen);
	c_numeric_end(&loc);
	return r;
}

static bool same_bits(double a, double b)
{
	return memcmp(&a, &b, sizeof a) == 0;
}

/*
 * Writes y with prec digits in unit (bare if "1") into out and says whether
 * it reads back as si exactly.
 */
static bool try_text(double si, double y, int prec, const char *unit, const char *si_unit,
                     char *out, size_t outlen)
{
	int n = strcmp(unit, "1") == 0 ? snprintf(out, outlen, "%.*g", prec, y)
	                               : snprintf(out, outlen, "%.*g %s", prec, y, unit);
	double back;
	return n > 0 && (size_t)n < outlen &&
	       quantity_parse_raw(out, si_unit, unit, &back, NULL, 0) == 0 && same_bits(back, si);
}

/* Finds a text for si in unit that reads back exactly; false if there is none nearby. */
static bool format_in(double si, const char *unit, const char *si_unit, char *out, size_t outlen)
{
	struct mg_unit u;
	if (mg_unit_parse(unit, &u, NULL, 0) != 0)
		return false;
	double y = si * u.den / u.num;
	if (!isfinite(y))
		return false;
	for (int prec = 15; prec <= 17; prec++)
		if (try_text(si, y, prec, unit, si_unit, out, outlen))
			return true;
	/* y * num / den rounds twice: a neighbour of y may be the one that maps to si. */
	double up = y, down = y;
	for (int k = 0; k < 8; k++) {
		up = nextafter(up, INFINITY);
		down = nextafter(down, -INFINITY);
		if (try_text(si, up, 17, unit, si_unit, out, outlen) ||
		    try_text(si, down, 17, unit, si_unit, out, outlen))
			return true;
	}
	return false;
}

int mg_quantity_format(double si, const char *show_unit, const char *si_unit, char *buf, size_t len)
{
	char text[192];
	struct c_numeric loc;
	c_numeric_begin(&loc);
	if (!isfinite(si))
		snprintf(text, sizeof text, "%s", isnan(si) ? "nan" : si > 0 ? "inf" : "-inf");
	else if (!format_in(si, show_unit, si_unit, text, sizeof text) &&
	         !format_in(si, si_unit, si_unit, text, sizeof text))
		snprintf(text, sizeof text, "%.17g%s%s", si, strcmp(si_unit, "1") == 0 ? "" : " ",
		         strcmp(si_unit, "1") == 0 ? "" : si_unit);
	c_numeric_end(&loc);
	int n = snprintf(buf, len, "%s", text);
	return n >= 0 && (size_t)n < len ? 0 : -1;
}
