/*
 * Units of scene values: "400 km/h" in, 111.11... m/s out, and back.
 *
 * A unit is an expression over an explicit table of symbols (m, mm, km, t,
 * kN, Ohm, Hz, %, 1, ...) joined by '*' and '/', with optional integer
 * exponents ("m^2", "s^-1") and parentheses ("V*m/(A*s)").  It is held as
 * an exact ratio num/den to SI and a dimension vector over kg, m, s, A.
 * Numbers are read in the C locale whatever the program's locale is.
 */
#ifndef MG_UNITS_H
#define MG_UNITS_H

#include <stdbool.h>
#include <stddef.h>

enum mg_num_error { MG_NUM_NONE = -1, MG_NUM_NONFINITE = -2, MG_NUM_HEX = -3, MG_NUM_RANGE = -4 };

enum { MG_DIM_KG, MG_DIM_M, MG_DIM_S, MG_DIM_A, MG_N_DIMS };

enum {
	MG_UNIT_RAD = 1 << 0, /* the expression names rad (an angle) */
	MG_UNIT_HZ = 1 << 1,  /* the expression names Hz (cycles) */
};

struct mg_unit {
	/* value_si = value * num / den.  Symbols carry exact integers (mm is
	 * 1/1000, not 0.001) so that "15 mm" gives the same double as 0.015. */
	double num, den;
	int dim[MG_N_DIMS]; /* exponents of kg, m, s, A */
	unsigned flags;     /* MG_UNIT_RAD, MG_UNIT_HZ */
};

/**
 * Parses a unit expression such as "kN*m^2" or "V*m/(A*s)" (surrounding
 * white space allowed, "" is refused).  Returns 0, or -1 with the reason in
 * why (e.g. "unknown unit 'furlong'"), why may be NULL.
 */
int mg_unit_parse(const char *text, struct mg_unit *unit, char *why, size_t whylen);

/**
 * True if a value in unit b may be stored in a field of unit a: same
 * dimension, and not Hz against rad (1 Hz is 2 pi rad/s, not 1 rad/s).
 */
bool mg_unit_compatible(const struct mg_unit *a, const struct mg_unit *b);

/**
 * Reads a strict decimal number at text (optional sign, digits, optional
 * fraction and exponent), in the C locale.  No leading white space, no hex,
 * no "nan"/"inf".  On success returns 0, stores the value in *x and the
 * first unread character in *end.  Otherwise returns one of:
 *   MG_NUM_NONE     no decimal number there
 *   MG_NUM_NONFINITE "nan", "inf", "infinity" (any case, signed or not)
 *   MG_NUM_HEX      a hexadecimal number ("0x1p3")
 *   MG_NUM_RANGE    overflows or underflows a double ("1e999", "1e-400")
 */
int mg_number_parse(const char *text, const char **end, double *x);

/**
 * Reads "number [unit]" into SI units.  si_unit is the unit the value is
 * stored in and gives the dimension it must have; show_unit only words the
 * error message.  A bare number, without a unit, is taken in si_unit: this
 * is what the field comments in mg.h say, and what `maglev params` prints.
 * Returns 0 and *si, or -1 with a reason ending in "(got 'TEXT')" in why.
 */
int mg_quantity_parse(const char *text, const char *si_unit, const char *show_unit, double *si,
                      char *why, size_t whylen);

/**
 * Writes the SI value si as text in show_unit, e.g. 111.111 m/s as
 * "400 km/h" ("12" when show_unit is "1").  The text reads back through
 * mg_quantity_parse(..., si_unit, ...) to exactly the same double: %.15g if
 * that suffices, else more digits, else a neighbouring decimal, and as a last
 * resort the value in si_unit with %.17g.  NAN is written "nan" (callers
 * write "auto" themselves).  Returns 0, or -1 if len was too small (the
 * text is then truncated but terminated).
 */
int mg_quantity_format(double si, const char *show_unit, const char *si_unit, char *buf,
                       size_t len);

/** Writes a formatted reason into why (len bytes); why may be NULL. */
void mg_say(char *why, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

#endif
