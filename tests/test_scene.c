/*
 * Scene module: units, strict numbers, error messages with line numbers,
 * and write -> read round trips that give back every double bit for bit.
 */
#define _XOPEN_SOURCE 700 /* mknod, S_IFCHR: a private /dev/full for root */
#include "harness.h"
#include "params.h"
#include "scene_io.h"
#include "units.h"

#include <ctype.h>
#include <dirent.h>
#include <inttypes.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

static bool same_bits(double a, double b)
{
	return memcmp(&a, &b, sizeof a) == 0;
}

/* Checks every parameter; returns how many differ, naming them if what is given. */
static int count_differences(const struct mg_scene *a, const struct mg_scene *b, const char *what)
{
	int n = 0;
	for (int i = 0; i < mg_param_count; i++)
		if (!mg_same_param(a, b, &mg_params[i])) {
			if (what)
				printf("#  %s: %s differs\n", what, mg_params[i].name);
			n++;
		}
	return n;
}

static bool has_diag(const struct mg_diags *d, const char *text)
{
	for (int i = 0; i < d->n; i++)
		if (strcmp(d->text[i], text) == 0)
			return true;
	return false;
}

static void print_diags(const struct mg_diags *d)
{
	for (int i = 0; i < d->n; i++)
		printf("#  | %s\n", d->text[i]);
}

static double parse_ok(const char *text, const char *si, const char *show)
{
	double v = NAN;
	char why[200] = "";
	if (mg_quantity_parse(text, si, show, &v, why, sizeof why) != 0)
		printf("#  unexpected: %s\n", why);
	return v;
}

static void check_refused(const char *text, const char *si, const char *show, const char *want)
{
	double v = 0.0;
	char why[200] = "";
	int r = mg_quantity_parse(text, si, show, &v, why, sizeof why);
	mg_check(r != 0 && strcmp(why, want) == 0, "'%s' in %s refused: \"%s\"", text, si, why);
}

static void test_units(void)
{
	/* Exact: each of these is one correctly rounded operation on exact integers. */
	mg_check(same_bits(parse_ok("400 km/h", "m/s", "km/h"), 400.0 / 3.6),
	         "400 km/h is the default 400.0/3.6 bit for bit");
	mg_check_rel(parse_ok("400 km/h", "m/s", "km/h"), 111.11111111111111, 1e-15,
	             "400 km/h in m/s");
	mg_check(parse_ok("2.5e7 kN*m^2", "N*m^2", "kN*m^2") == 2.5e10,
	         "2.5e7 kN*m^2 = 2.5e10 N*m^2");
	mg_check_rel(parse_ok("3.76 t/m", "kg/m", "t/m"), 3760.0, 1e-15, "3.76 t/m in kg/m");
	mg_check(same_bits(parse_ok("15 mm", "m", "mm"), 0.015), "15 mm is the literal 0.015");
	mg_check(same_bits(parse_ok("1 ms", "s", "ms"), 1e-3), "1 ms is the literal 1e-3");
	mg_check(parse_ok("4.1e3 N*s/m^2", "N*s/m^2", "N*s/m^2") == 4100.0, "4.1e3 N*s/m^2");
	mg_check(parse_ok("7.5 kN/m^2", "N/m^2", "N/m^2") == 7500.0, "7.5 kN/m^2 = 7500 N/m^2");
	mg_check(parse_ok("1.5 t/m", "kg/m", "t/m") == 1500.0, "1.5 t/m = 1500 kg/m");
	mg_check(parse_ok("0.17 V*m/A", "V*m/A", "V*m/A") == 0.17, "0.17 V*m/A");
	mg_check(parse_ok("0.15 V*m/(A*s)", "V*m/(A*s)", "V*m/(A*s)") == 0.15, "0.15 V*m/(A*s)");
	mg_check(parse_ok("0.15 V*m/A/s", "V*m/(A*s)", "V*m/(A*s)") == 0.15, "V*m/A/s = V*m/(A*s)");
	mg_check(parse_ok("0.15 V*m*A^-1*s^-1", "V*m/(A*s)", "V*m/(A*s)") == 0.15,
	         "negative exponents");
	mg_check(parse_ok("6 Hz", "Hz", "Hz") == 6.0, "6 Hz");
	mg_check(parse_ok("6 1/s", "Hz", "Hz") == 6.0, "6 1/s is 6 Hz");
	mg_check(parse_ok("2.06e-6 1/m", "1/m", "1/m") == 2.06e-6, "2.06e-6 1/m");
	mg_check(parse_ok("2.06e-6 rad/m", "1/m", "1/m") == 2.06e-6, "2.06e-6 rad/m");
	mg_check(parse_ok("1 Ohm", "Ohm", "Ohm") == 1.0 && parse_ok("1 ohm", "Ohm", "Ohm") == 1.0,
	         "1 Ohm and 1 ohm");
	mg_check(parse_ok("1500 mOhm", "Ohm", "Ohm") == 1.5, "1500 mOhm = 1.5 Ohm");
	mg_check(parse_ok("2 V/A", "Ohm", "Ohm") == 2.0, "V/A is Ohm");
	mg_check(parse_ok("9.81 m/s^2", "m/s^2", "m/s^2") == 9.81, "9.81 m/s^2");
	mg_check(parse_ok("60 %", "1", "1") == 0.6, "60 %% = 0.6");
	mg_check(parse_ok("2 min", "s", "s") == 120.0 && parse_ok("1 h", "s", "s") == 3600.0,
	         "min and h");
	mg_check(parse_ok("25m", "m", "m") == 25.0 && parse_ok("  -2.5e1   m  ", "m", "m") == -25.0,
	         "no space before the unit, blanks around");
	mg_check(parse_ok("25", "m", "mm") == 25.0, "a bare number is in the SI unit (25 = 25 m)");
	mg_check(parse_ok("0.2 GPa*m^4", "N*m^2", "kN*m^2") == 2e8, "GPa*m^4 is N*m^2");
	mg_check(parse_ok("3 kN * m^2", "N*m^2", "N*m^2") == 3000.0, "blanks around '*'");
	check_refused("3 kN*m ^2", "N*m^2", "N*m^2", "malformed unit 'kN*m ^2' (got '3 kN*m ^2')");

	check_refused("25 m", "N*m^2", "kN*m^2",
	              "must be in kN*m^2 or another unit of N*m^2 (got '25 m')");
	check_refused("6 rad/s", "Hz", "Hz",
	              "must be in Hz or another unit of the same kind (got '6 rad/s')");
	check_refused("3 m", "1", "1", "must be a plain number (got '3 m')");
	check_refused("nan", "m", "m", "must be a finite number (got 'nan')");
	check_refused("-inf m", "m", "m", "must be a finite number (got '-inf m')");
	check_refused("Infinity", "m", "m", "must be a finite number (got 'Infinity')");
	check_refused("0x10", "m", "m", "must be a decimal number (got '0x10')");
	check_refused("1e999", "m", "m", "is out of the range of a double (got '1e999')");
	check_refused("1e308 km", "m", "m", "is out of the range of a double (got '1e308 km')");
	check_refused("abc", "m", "m", "is not a number (got 'abc')");
	check_refused("1,5 m", "m", "m", "malformed unit ',5 m' (got '1,5 m')");
	check_refused("", "m", "m", "missing value");
	check_refused("3 furlong", "m", "m", "unknown unit 'furlong' (got '3 furlong')");
	/* did you mean: the key's unit typed another way, an alias, a word one letter off */
	check_refused("400kmh", "m/s", "km/h",
	              "unknown unit 'kmh' (got '400kmh'); did you mean '400 km/h'?");
	check_refused("400 KM/H", "m/s", "km/h",
	              "unknown unit 'KM' (got '400 KM/H'); did you mean '400 km/h'?");
	check_refused("400 kph", "m/s", "km/h",
	              "unknown unit 'kph' (got '400 kph'); did you mean '400 km/h'?");
	check_refused("400 m/sec", "m/s", "km/h",
	              "unknown unit 'sec' (got '400 m/sec'); did you mean '400 m/s'?");
	check_refused("15 MM", "m", "mm", "unknown unit 'MM' (got '15 MM'); did you mean '15 mm'?");
	check_refused("2 tonnes/m", "kg/m", "t/m",
	              "unknown unit 'tonnes' (got '2 tonnes/m'); did you mean '2 t/m'?");
	check_refused("400 km/H", "m/s", "km/h",
	              "must be in km/h or another unit of m/s (got '400 km/H'); did you mean "
	              "'400 km/h'?");
	/* no offer of a unit of another kind, nor of one far from what was typed */
	check_refused("3 kg", "m", "mm", "must be in mm or another unit of m (got '3 kg')");
	check_refused("3 kph", "m", "mm", "unknown unit 'kph' (got '3 kph')");
	/* every key's shown unit, typed in capitals without its '/' '*' '^', is offered back */
	for (int i = 0; i < mg_param_count; i++) {
		const struct mg_param *p = &mg_params[i];
		if (!p->show_unit || strcmp(p->show_unit, "1") == 0 || !p->si_unit ||
		    strcmp(p->si_unit, "") == 0)
			continue;
		char typed[64] = "7 ", want[200];
		size_t k = 2;
		for (const char *c = p->show_unit; *c && k + 1 < sizeof typed; c++)
			if (isalnum((unsigned char)*c))
				typed[k++] = (char)toupper((unsigned char)*c);
		typed[k] = '\0';
		if (k == 2 || p->show_unit[0] == '1')
			continue; /* "%" has no letters; "1/m" run together is no unit */
		double v;
		char why[200] = "";
		snprintf(want, sizeof want, "did you mean '7 %s'?", p->show_unit);
		bool exact = strcmp(typed + 2, p->show_unit) == 0;
		mg_check(exact || (mg_quantity_parse(typed, p->si_unit, p->show_unit, &v, why,
		                                     sizeof why) != 0 &&
		                   strstr(why, want)),
		         "%s: '%s' offers '%s' (\"%s\")", p->key, typed, p->show_unit, why);
	}
	check_refused("3 kN m", "N*m", "N*m",
	              "use '*' between the symbols of unit 'kN m' (got '3 kN m')");
	check_refused("3 m^", "m", "m", "malformed exponent in unit 'm^' (got '3 m^')");
	check_refused("3 V*m/(A*s", "V*m/(A*s)", "V*m/(A*s)",
	              "missing ')' in unit 'V*m/(A*s' (got '3 V*m/(A*s')");

	const char *end;
	double x;
	mg_check(mg_number_parse("1.5e3x", &end, &x) == 0 && x == 1500.0 && strcmp(end, "x") == 0,
	         "mg_number_parse stops after the exponent");
	mg_check(mg_number_parse("2em", &end, &x) == 0 && x == 2.0 && strcmp(end, "em") == 0,
	         "'2em' is 2 then 'em'");
	mg_check(mg_number_parse(" 1", &end, &x) == MG_NUM_NONE, "no leading blank");
	mg_check(mg_number_parse("0x1p3", &end, &x) == MG_NUM_HEX, "hex refused");
	mg_check(mg_number_parse("NaN", &end, &x) == MG_NUM_NONFINITE, "NaN refused");
	mg_check(mg_number_parse("1e-400", &end, &x) == MG_NUM_RANGE, "underflow refused");

	/* Formatting in the show unit, shortest text first. */
	char buf[64];
	mg_quantity_format(400.0 / 3.6, "km/h", "m/s", buf, sizeof buf);
	mg_check(strcmp(buf, "400 km/h") == 0, "111.11 m/s shows as \"%s\"", buf);
	mg_quantity_format(0.015, "mm", "m", buf, sizeof buf);
	mg_check(strcmp(buf, "15 mm") == 0, "0.015 m shows as \"%s\"", buf);
	mg_quantity_format(2.5e10, "kN*m^2", "N*m^2", buf, sizeof buf);
	mg_check(strcmp(buf, "25000000 kN*m^2") == 0, "2.5e10 N*m^2 shows as \"%s\"", buf);
	mg_quantity_format(12.0, "1", "1", buf, sizeof buf);
	mg_check(strcmp(buf, "12") == 0, "a dimensionless 12 shows as \"%s\"", buf);
	mg_check(mg_quantity_format(0.015, "mm", "m", buf, 4) == -1 && strlen(buf) == 3,
	         "a short buffer is reported and the text terminated");

	/* Any double reads back bit for bit, in any show unit. */
	static const char *const units[][2] = {
	    {"mm", "m"}, {"km/h", "m/s"}, {"t/m", "kg/m"},        {"kN*m^2", "N*m^2"},
	    {"ms", "s"}, {"1", "1"},      {"kN*s/m^2", "N*s/m^2"}};
	int bad = 0, tried = 0;
	unsigned long long state = 0x9E3779B97F4A7C15ull;
	for (int k = 0; k < 20000; k++) {
		state = state * 6364136223846793005ull + 1442695040888963407ull;
		double u = (double)(state >> 11) / 9007199254740992.0; /* [0, 1) */
		double v = (k % 3 == 0 ? -1 : 1) * u * pow(10.0, (k % 13) - 6);
		const char *const *un = units[k % 7];
		char text[64];
		double back = NAN;
		mg_quantity_format(v, un[0], un[1], text, sizeof text);
		tried++;
		if (mg_quantity_parse(text, un[1], un[0], &back, NULL, 0) != 0 ||
		    !same_bits(back, v)) {
			if (bad++ < 5)
				printf("#  %.17g %s -> '%s' -> %.17g\n", v, un[1], text, back);
		}
	}
	mg_check(bad == 0, "%d random values formatted and read back exactly (%d failures)", tried,
	         bad);

	/* The program's locale does not change numbers. */
	const char *names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "C.UTF-8"};
	const char *set = NULL;
	for (int i = 0; i < 4 && !set; i++)
		if (setlocale(LC_NUMERIC, names[i]) &&
		    strcmp(localeconv()->decimal_point, ",") == 0)
			set = names[i];
	if (set) {
		double v = parse_ok("1.5 m", "m", "m");
		mg_quantity_format(0.0125, "mm", "m", buf, sizeof buf);
		mg_check(v == 1.5 && strcmp(buf, "12.5 mm") == 0, "in %s, '1.5 m' = %g and \"%s\"",
		         set, v, buf);
	} else {
		mg_skip("a decimal-comma locale (none installed)");
	}
	setlocale(LC_NUMERIC, "C");
}

static void test_good_scene(void)
{
	const char *text = "# a scene\n"
	                   "[guideway]\n"
	                   "spans = 4\n"
	                   "  span_length = 30 m   ; indented, inline ';' comment\n"
	                   "ei = 2.5e7 kN*m^2 # inline '#' comment\n"
	                   "mass: 3.76 t/m\n"
	                   "[ settlement ]\n"
	                   "profile = list\n"
	                   "supports = 0 mm, 5 mm,\n"
	                   "# a comment inside the list\n"
	                   "    12 mm, 2 cm,\n"
	                   "\t0.004\n"
	                   "[controller]\n"
	                   "kp = 0.17 V*m/A\n"
	                   "ki = auto\n"
	                   "law = flux-pi\n"
	                   "[irregularity]\n"
	                   "enabled = off\n"
	                   "seed = 18446744073709551615\n"
	                   "[run]\n"
	                   "speed = 300 km/h\n"
	                   "dt = 0.5 ms\n"
	                   "t_end = auto\n";
	struct mg_scene s = mg_scene_default();
	struct mg_diags d;
	mg_diags_init(&d);
	int errors = mg_scene_read_string(text, "good.scene", &s, &d);
	print_diags(&d);
	mg_check(errors == 0 && d.n == 0, "a good scene reads without errors (%d)", errors);
	mg_check(s.guideway.n_spans == 4 && s.guideway.span_length == 30.0 &&
	             s.guideway.ei == 2.5e10 && fabs(s.guideway.mass - 3760.0) <= 3760.0 * 1e-15,
	         "guideway values, indented key and ':' separator");
	const struct mg_list *l = &s.settlement.supports;
	mg_check(s.settlement.profile == MG_SETTLE_LIST && l->n == 5 && l->v[0] == 0.0 &&
	             l->v[1] == 0.005 && l->v[2] == 0.012 && l->v[3] == 0.02 && l->v[4] == 0.004,
	         "a list over three lines, comment between: %d values", l->n);
	mg_check(s.controller.kp == 0.17 && isnan(s.controller.ki) &&
	             s.controller.law == MG_LAW_FLUX_PI,
	         "controller: value, auto, enum");
	mg_check(!s.irregularity.enabled && s.irregularity.seed == UINT64_MAX,
	         "bool off, seed 2^64-1");
	mg_check(same_bits(s.run.speed, 300.0 / 3.6) && s.run.dt == 5e-4 && isnan(s.run.t_end),
	         "run: km/h, ms, auto");
}

static void test_bad_scene(void)
{
	const char *text = "# one mistake a line\n" /* 1 */
	                   "[guideway]\n"           /* 2 */
	                   "spans = 12.5\n"         /* 3 */
	                   "span_length = 30 m\n"   /* 4 */
	                   "ei = 25 m\n"            /* 5 */
	                   "[vehicle]\n"            /* 6 */
	                   "gap = -0.01 m\n"        /* 7 */
	                   "gpa = 15 mm\n"          /* 8 */
	                   "length = 20 m\n"        /* 9 */
	                   "length = 21 m\n"        /* 10 */
	                   "magnets = 6\n"          /* 11 */
	                   "[controller]\n"         /* 12 */
	                   "kp = nan\n"             /* 13 */
	                   "ki = 0.15 V*m/(A*s)\n"  /* 14 */
	                   "law = flux-p\n"         /* 15 */
	                   "[run]\n"                /* 16 */
	                   "speed = auto\n"         /* 17 */
	                   "dt = 0x1p-10\n"         /* 18 */
	                   "[vehical]\n"            /* 19 */
	                   "gap = 1 mm\n"           /* 20 */
	                   "[irregularity]\n"       /* 21 */
	                   "enabled = maybe\n"      /* 22 */
	                   "seed = -1\n"            /* 23 */
	                   "this line is wrong\n"   /* 24 */
	                   "[settlement\n"          /* 25 */
	                   "max = 1 mm\n"           /* 26 */
	                   "[run]\n"                /* 27 */
	                   "gravity = 0 m/s^2\n"    /* 28 */
	                   "max_iter = 2000\n";     /* 29 */
	static const char *const want[] = {
	    "bad.scene:3: guideway.spans: must be an integer (got '12.5')",
	    "bad.scene:5: guideway.ei: must be in kN*m^2 or another unit of N*m^2 (got '25 m')",
	    "bad.scene:7: vehicle.gap: must be > 0 mm (got -0.01 m)",
	    "bad.scene:8: vehicle.gpa: unknown key, did you mean 'vehicle.gap'?",
	    "bad.scene:10: vehicle.length: given twice (first at line 9)",
	    "bad.scene:13: controller.kp: must be a finite number (got 'nan')",
	    "bad.scene:15: controller.law: must be one of flux-pi, flux-gap (got 'flux-p')",
	    "bad.scene:17: run.speed: cannot be auto (got 'auto')",
	    "bad.scene:18: run.dt: must be a decimal number (got '0x1p-10')",
	    "bad.scene:19: unknown section [vehical], did you mean [vehicle]?",
	    ("bad.scene:22: irregularity.enabled: must be yes or no (or true/false, on/off, 1/0) "
	     "(got 'maybe')"),
	    "bad.scene:23: irregularity.seed: must be an unsigned 64-bit integer (got '-1')",
	    "bad.scene:24: expected 'key = value' or '[section]' (got 'this line is wrong')",
	    "bad.scene:25: missing ']' after the section name",
	    "bad.scene:28: run.gravity: must be > 0 m/s^2 (got 0 m/s^2)",
	    "bad.scene:29: run.max_iter: must be <= 1000 (got 2000)",
	};
	int n_want = (int)(sizeof want / sizeof want[0]);
	struct mg_scene def = mg_scene_default();
	struct mg_scene s = def;
	struct mg_diags d;
	mg_diags_init(&d);
	int errors = mg_scene_read_string(text, "bad.scene", &s, &d);
	print_diags(&d);
	mg_check(errors == n_want && d.n == n_want && d.dropped == 0,
	         "every error of the bad scene reported at once: %d (want %d)", errors, n_want);
	bool in_order = d.n == n_want;
	for (int i = 0; i < n_want && in_order; i++)
		in_order = strcmp(d.text[i], want[i]) == 0;
	mg_check(in_order, "messages, in file order, with their lines");
	for (int i = 0; i < n_want; i++)
		if (!has_diag(&d, want[i]))
			mg_check(false, "missing: %s", want[i]);

	/* What was right is applied, what was wrong kept its default. */
	mg_check(s.guideway.span_length == 30.0 && s.vehicle.length == 20.0 &&
	             s.vehicle.n_magnets == 6 && s.controller.ki == 0.15,
	         "the good lines of a bad scene are applied");
	mg_check(s.guideway.n_spans == def.guideway.n_spans && s.guideway.ei == def.guideway.ei &&
	             s.vehicle.gap == def.vehicle.gap && isnan(s.controller.kp) &&
	             s.controller.law == def.controller.law && s.run.speed == def.run.speed &&
	             s.run.dt == def.run.dt && s.irregularity.enabled == def.irregularity.enabled &&
	             s.irregularity.seed == def.irregularity.seed &&
	             s.settlement.max == def.settlement.max && s.run.gravity == def.run.gravity,
	         "refused values and keys of a bad section keep their defaults");
	struct mg_problem pr[4];
	mg_check(mg_scene_check(&s, pr, 4) == 0, "the scene left behind passes mg_scene_check");
}

static void test_cross_checks(void)
{
	const char *text = "[guideway]\n"             /* 1 */
	                   "spans = 4\n"              /* 2 */
	                   "[settlement]\n"           /* 3 */
	                   "profile = list\n"         /* 4 */
	                   "supports = 0 mm, 5 mm,\n" /* 5 */
	                   "    12 mm\n"              /* 6 */
	                   "[irregularity]\n"         /* 7 */
	                   "wavelength_min = 10 m\n"  /* 8 */
	                   "wavelength_max = 5 m\n";  /* 9 */
	struct mg_scene s = mg_scene_default();
	struct mg_diags d;
	mg_diags_init(&d);
	int errors = mg_scene_read_string(text, "x.scene", &s, &d);
	print_diags(&d);
	mg_check(errors == 2 && d.n == 2, "two cross-check problems (%d)", errors);
	mg_check(has_diag(&d, "x.scene:5: settlement.supports: needs N+1 = 5 values for profile = "
	                      "list (got 3)"),
	         "list length checked, reported at the line of the list");
	mg_check(has_diag(&d, "x.scene:9: irregularity.wavelength_max: must be longer than "
	                      "wavelength_min = 10 m (got 5 m)"),
	         "band order checked, at the line of wavelength_max");

	s = mg_scene_default();
	mg_diags_init(&d);
	errors = mg_scene_read_string("[settlement]\nprofile = list\n", "y.scene", &s, &d);
	print_diags(&d);
	mg_check(errors == 1 && has_diag(&d, "y.scene: settlement.supports: needs N+1 = 13 values "
	                                     "for profile = list (got 0)"),
	         "a problem of a key the file did not set has no line");

	/* A refused list is said once, not again by the cross-check. */
	s = mg_scene_default();
	mg_diags_init(&d);
	errors = mg_scene_read_string("[settlement]\nprofile = list\nsupports = 0 mm, 2 m, 1 mm\n",
	                              "z.scene", &s, &d);
	print_diags(&d);
	mg_check(errors == 1 &&
	             has_diag(&d, "z.scene:3: settlement.supports: value number 2: must be <= "
	                          "1000 mm (got 2 m)"),
	         "a list value out of range, by its number");
	mg_check(s.settlement.supports.n == 0, "a refused list leaves the list unchanged");
}

static void test_lexical(void)
{
	struct mg_scene s = mg_scene_default();
	struct mg_diags d;
	char longline[400], longcomment[400], text[1200];
	memset(longline, 'x', sizeof longline);
	memcpy(longline, "taper = 5 m ;", 13);
	longline[250] = '\0';
	memset(longcomment, '-', sizeof longcomment);
	longcomment[0] = '#';
	longcomment[300] = '\0';
	snprintf(text, sizeof text,
	         "gap = 15 mm\n"      /* 1: before any section */
	         "[irregularity]\n"   /* 2 */
	         "%s\n"               /* 3: too long */
	         "%s\n"               /* 4: a long comment is fine */
	         "waves = 100\n"      /* 5 */
	         "= 3\n"              /* 6 */
	         "  taper = 6 m\n"    /* 7: indented, not a continuation */
	         "a_v = 2e-7 m,\n"    /* 8: not a list */
	         "  1e-7 m\n"         /* 9: so no continuation */
	         "[settlement]\n"     /* 10 */
	         "supports = 1 mm,\n" /* 11 */
	         "  2 mm\n"           /* 12 */
	         "  3 mm\n",          /* 13: not after a ',': a bad line */
	         longline, longcomment);
	mg_diags_init(&d);
	int errors = mg_scene_read_string(text, "lex.scene", &s, &d);
	print_diags(&d);
	mg_check(has_diag(&d, "lex.scene:1: gap: key outside any [section], did you mean "
	                      "'vehicle.gap'?"),
	         "a key before any section, with a suggestion from another section");
	mg_check(has_diag(&d, "lex.scene:3: line longer than 198 characters"), "an over-long line");
	mg_check(has_diag(&d, "lex.scene:6: missing key before '='"), "a missing key");
	mg_check(
	    has_diag(&d,
	             "lex.scene:8: irregularity.roughness: malformed unit 'm,' (got '2e-7 m,')"),
	    "a trailing comma on a number");
	mg_check(has_diag(&d, "lex.scene:13: expected 'key = value' or '[section]' (got '3 mm')"),
	         "an indented value after a finished list");
	mg_check(errors == 5 && d.n == 5, "five errors, the long comment is not one (%d)", errors);
	mg_check(s.irregularity.n_waves == 100 && s.irregularity.taper == 6.0,
	         "lines after an over-long line keep their numbers and apply");
	mg_check(s.settlement.supports.n == 2 && s.settlement.supports.v[1] == 0.002,
	         "the list is the two values of lines 11-12");

	/* A UTF-8 byte order mark and CRLF line ends. */
	s = mg_scene_default();
	mg_diags_init(&d);
	errors = mg_scene_read_string("\xEF\xBB\xBF[vehicle]\r\ngap = 12 mm\r\ngpa = 1\r\n", "crlf",
	                              &s, &d);
	print_diags(&d);
	mg_check(errors == 1 && s.vehicle.gap == 0.012 &&
	             has_diag(&d, "crlf:3: vehicle.gpa: unknown key, did you mean 'vehicle.gap'?"),
	         "BOM and CRLF: values read, lines counted");

	/* More errors than fit. */
	char many[4000] = "[vehicle]\n";
	for (int i = 0; i < 70; i++)
		strcat(many, "gap = x\n");
	s = mg_scene_default();
	mg_diags_init(&d);
	errors = mg_scene_read_string(many, "many", &s, &d);
	mg_check(errors == 70 && d.n == MG_DIAGS_MAX && d.dropped == 70 - MG_DIAGS_MAX,
	         "70 errors: %d kept, %d dropped, %d counted", d.n, d.dropped, errors);

	/* A list at its limit, and past it. */
	char list[6000];
	size_t used = (size_t)snprintf(list, sizeof list,
	                               "[guideway]\nspans = 200\n"
	                               "[settlement]\nprofile = list\nsupports = ");
	for (int i = 0; i < MG_MAX_SPANS + 1; i++)
		used += (size_t)snprintf(list + used, sizeof list - used, "%d mm%s", i % 10,
		                         i % 10 == 9 ? ",\n  " : ", ");
	list[used - 2] = '\n'; /* drop the last ", " */
	list[used - 1] = '\0';
	s = mg_scene_default();
	mg_diags_init(&d);
	errors = mg_scene_read_string(list, "list201", &s, &d);
	print_diags(&d);
	mg_check(errors == 0 && s.settlement.supports.n == MG_MAX_SPANS + 1 &&
	             s.settlement.supports.v[200] == 0.0 && s.settlement.supports.v[199] == 0.009,
	         "a list of N+1 = %d values over many lines", s.settlement.supports.n);
	char why[200];
	s = mg_scene_default();
	strcpy(list, "0");
	for (int i = 1; i < MG_MAX_SPANS + 2; i++)
		strcat(list, ", 0");
	mg_check(
	    mg_param_set_text(&s, mg_param_find("settlement.supports"), list, why, sizeof why) &&
	        strcmp(why, "has more than 201 values") == 0 && s.settlement.supports.n == 0,
	    "202 values refused: \"%s\"", why);
}

static void test_open_and_set(void)
{
	struct mg_scene s = mg_scene_default();
	struct mg_diags d;
	mg_diags_init(&d);
	int errors = mg_scene_read("/nonexistent/none.scene", &s, &d);
	mg_check(errors == 1 && d.n == 1 &&
	             strcmp(d.text[0], "/nonexistent/none.scene: cannot open: No such file or "
	                               "directory") == 0,
	         "missing file: \"%s\"", d.n ? d.text[0] : "");
	mg_diags_init(&d);
	errors = mg_scene_read("/", &s, &d);
	mg_check(errors == 1 && d.n == 1 &&
	             strcmp(d.text[0], "/: cannot read: Is a directory") == 0,
	         "a directory: \"%s\"", d.n ? d.text[0] : "");

	mg_diags_init(&d);
	errors = mg_scene_set(&s, " vehicle.gap = 12 mm ", "--set", &d);
	mg_check(errors == 0 && d.n == 0 && s.vehicle.gap == 0.012, "--set vehicle.gap=12 mm");
	errors = mg_scene_set(&s, "vehicle.gap=-1 mm", "--set", &d);
	errors += mg_scene_set(&s, "vehicle.gpa=1 mm", "--set", &d);
	errors += mg_scene_set(&s, "gap=1 mm", "--set", &d);
	errors += mg_scene_set(&s, "vehicle.gap", "--set", &d);
	errors += mg_scene_set(&s, "settlement.profile=list", "--set", &d);
	print_diags(&d);
	mg_check(errors == 5 && d.n == 5, "five bad --set (%d)", errors);
	mg_check(has_diag(&d, "--set: vehicle.gap: must be > 0 mm (got -1 mm)"), "--set range");
	mg_check(has_diag(&d, "--set: vehicle.gpa: unknown key, did you mean 'vehicle.gap'?"),
	         "--set misspelled key");
	mg_check(has_diag(&d, "--set: gap: unknown key, did you mean 'vehicle.gap'?"),
	         "--set key without section");
	mg_check(has_diag(&d, "--set: expected section.key=value (got 'vehicle.gap')"),
	         "--set without '='");
	mg_check(has_diag(&d, "--set: settlement.supports: needs N+1 = 13 values for profile = "
	                      "list (got 0)"),
	         "--set is cross-checked");
	mg_check(s.vehicle.gap == 0.012, "a refused --set leaves the value");

	/* The explorer's rows: every parameter's text reads back as the same value. */
	struct mg_scene def = mg_scene_default(), back = def;
	int bad = 0;
	for (int i = 0; i < mg_param_count; i++) {
		char text[4096], why[200];
		mg_param_get_text(&def, &mg_params[i], text, sizeof text);
		if (mg_param_set_text(&back, &mg_params[i], text, why, sizeof why) ||
		    !mg_same_param(&def, &back, &mg_params[i])) {
			printf("#  %s: '%s' %s\n", mg_params[i].name, text, why);
			bad++;
		}
	}
	mg_check(bad == 0, "get_text -> set_text of all %d parameters is exact", mg_param_count);
	char text[64], why[200];
	const struct mg_param *speed = mg_param_find("run.speed");
	mg_param_get_text(&def, speed, text, sizeof text);
	mg_check(strcmp(text, "400 km/h") == 0, "run.speed shows \"%s\"", text);
	mg_param_get_text(&def, mg_param_find("controller.kp"), text, sizeof text);
	mg_check(strcmp(text, "auto") == 0, "controller.kp shows \"%s\"", text);
	mg_param_get_text(&def, mg_param_find("settlement.profile"), text, sizeof text);
	mg_check(strcmp(text, "bowl") == 0, "settlement.profile shows \"%s\"", text);
	mg_check(mg_param_set_text(&back, speed, "301 m/s", why, sizeof why) != 0 &&
	             strcmp(why, "must be <= 1080 km/h (got 301 m/s)") == 0,
	         "bound in the show unit: \"%s\"", why);
	mg_check(
	    mg_param_set_text(&back, mg_param_find("guideway.ei"), "0 kN*m^2", why, sizeof why) &&
	        strcmp(why, "must be > 1000 kN*m^2 (got 0 kN*m^2)") == 0,
	    "strict lower bound: \"%s\"", why);
	mg_check(mg_param_set_text(&back, mg_param_find("vehicle.magnets"), "0", why, sizeof why) &&
	             strcmp(why, "must be >= 1 (got 0)") == 0,
	         "integer bound: \"%s\"", why);
	mg_check(mg_param_set_text(&back, mg_param_find("irregularity.seed"),
	                           "18446744073709551616", why, sizeof why) != 0,
	         "seed 2^64 refused: \"%s\"", why);

	/* a bare number is SI in files and --set; refused, it says so and how to write it */
	mg_check(mg_param_set_text(&back, speed, "400", why, sizeof why) != 0 &&
	             strcmp(why, "400 (a bare number is m/s = 1440 km/h) must be <= 1080 km/h; "
	                         "write 400km/h") == 0,
	         "bare 400 for run.speed: \"%s\"", why);
	const struct mg_param *gap = mg_param_find("vehicle.gap");
	mg_check(mg_param_set_text(&back, gap, "-3", why, sizeof why) != 0 &&
	             strcmp(why, "-3 (a bare number is m = -3000 mm) must be > 0 mm") == 0,
	         "bare -3 for vehicle.gap: no fix offered, -3 mm is refused too: \"%s\"", why);
	/* the explorer's reading: a bare number in the unit on screen */
	struct mg_scene typed = def;
	int rc = mg_param_set_shown(&typed, speed, "100", why, sizeof why);
	mg_check(rc == 0 && typed.run.speed == mg_scene_default().run.speed / 4.0,
	         "shown: 100 for run.speed is 100 km/h (%.9g m/s)", typed.run.speed);
	rc = mg_param_set_shown(&typed, gap, "20", why, sizeof why);
	mg_check(rc == 0 && typed.vehicle.gap == 0.02,
	         "shown: 20 for vehicle.gap is 20 mm (%.9g m)", typed.vehicle.gap);
	rc = mg_param_set_shown(&typed, gap, "0.03 m", why, sizeof why);
	mg_check(rc == 0 && typed.vehicle.gap == 0.03,
	         "shown: a number with a unit is read as written (%.9g m)", typed.vehicle.gap);
	rc = mg_param_set_shown(&typed, mg_param_find("guideway.spans"), "7", why, sizeof why);
	mg_check(rc == 0 && typed.guideway.n_spans == 7, "shown: a count stays a count");
}

/* A scene with every parameter away from its default, values that need all 17 digits. */
static struct mg_scene modified_scene(void)
{
	struct mg_scene s = mg_scene_default();
	s.guideway.n_spans = 200;
	s.guideway.span_length = 1.0 / 3.0 * 70.0;
	s.guideway.ei = 2.5e10 * (1.0 + 1e-13);
	s.guideway.mass = 3761.2345678901234;
	s.guideway.damping = 0.1 + 0.2;
	s.guideway.n_modes = 0;
	s.guideway.continuous = 4;
	s.guideway.span_lengths.n = MG_MAX_SPANS;
	for (int j = 0; j < MG_MAX_SPANS; j++)
		s.guideway.span_lengths.v[j] = 20.0 + 10.0 / 3.0 + 1e-3 * j;
	s.guideway.support_stiffness.n = MG_MAX_SPANS + 1;
	for (int j = 0; j <= MG_MAX_SPANS; j++) /* rigid, elastic, and a missing bearing */
		s.guideway.support_stiffness.v[j] = j % 3 == 0   ? INFINITY
		                                    : j % 3 == 1 ? 1.7e9 / 3.0
		                                                 : 0.0;
	s.guideway.support_rotation.n = MG_MAX_SPANS + 1;
	for (int j = 0; j <= MG_MAX_SPANS; j++) /* clamped, restrained, pinned */
		s.guideway.support_rotation.v[j] = j % 3 == 0   ? INFINITY
		                                   : j % 3 == 1 ? 2.9e9 / 7.0
		                                                : 0.0;
	s.guideway.damping_model = MG_DAMP_RATIO;
	s.guideway.damping_ratio = 0.02 / 3.0;
	s.settlement.profile = MG_SETTLE_LIST;
	s.settlement.max = -0.0123456789;
	s.settlement.supports.n = MG_MAX_SPANS + 1;
	for (int j = 0; j <= MG_MAX_SPANS; j++)
		s.settlement.supports.v[j] = 0.01 * sin(0.37 * j) + 1e-19 * j;
	s.vehicle.length = 24.999999999999996;
	s.vehicle.n_magnets = 64;
	s.vehicle.frame_mass = 1234.5;
	s.vehicle.body_mass = 600.0 / 7.0;
	s.vehicle.magnet_mass = 0.0;
	s.vehicle.susp_damping = 4100.0 * 1.1;
	s.vehicle.susp_stiffness = 1e-300;
	s.vehicle.gap = 0.015 + 1e-17;
	s.vehicle.current = 25.5;
	s.vehicle.resistance = 1.0 / 3.0;
	s.vehicle.layout = MG_LAYOUT_UNIFORM;
	s.vehicle.model = MG_MODEL_SPRUNG;
	s.vehicle.contact_stiffness = 1e9 / 3.0;
	s.vehicle.contact_damping = 2e6 / 3.0;
	s.vehicle.sprung_mass = 5750.0 / 7.0;
	s.vehicle.sprung_stiffness = 1595e3 / 3.0;
	s.vehicle.sprung_damping = 0.0;
	s.vehicle.unsprung_mass = 1.0 / 3.0;
	s.train.cars = 3;
	s.train.car_gap = 0.7 / 3.0;
	s.train.coupler_stiffness = 1.23e6 / 7.0;
	s.train.coupler_damping = 4.5e3 / 7.0;
	s.controller.law = MG_LAW_FLUX_PI;
	s.controller.kp = 0.17;
	s.controller.ki = 0.15 / 7.0;
	s.controller.gap_gain = 123.0;
	s.controller.rate_gain = 0.0;
	s.controller.heave_freq = 6.1;
	s.controller.heave_damping = 0.7;
	s.controller.inner_ratio = 11.0;
	s.controller.voltage_limit = 450.0;
	s.controller.gap_sign = MG_GAP_AS_PRINTED;
	s.irregularity.enabled = false;
	s.irregularity.profile = MG_IRR_STEP;
	s.irregularity.roughness = 1.5e-7 * 3.0;
	s.irregularity.height = -0.0031;
	s.irregularity.length = 0.7;
	s.irregularity.position = 123.25;
	s.irregularity.omega_r = 2.06e-6 * 1.0000001;
	s.irregularity.omega_c = 0.9;
	s.irregularity.wavelength_min = 2.0;
	s.irregularity.wavelength_max = 99.0;
	s.irregularity.n_waves = 100000;
	s.irregularity.seed = UINT64_MAX;
	s.irregularity.taper = 0.0;
	snprintf(s.irregularity.file, sizeof s.irregularity.file, "measured rail.csv");
	s.run.speed = 123.456789 / 3.6;
	s.run.dt = 1e-3 / 3.0;
	s.run.t_end = 4.2;
	s.run.accel = 0.25 / 3.0;
	s.run.approach = 100.0 / 3.0;
	s.run.tolerance = 1e-12;
	s.run.max_iter = 1000;
	s.run.gravity = 9.80665;
	s.criteria.deck_acc = NAN; /* none, and each limit set where the default has none */
	s.criteria.body_acc = 1.0 / 3.0;
	s.criteria.sperling = 3.25;
	s.criteria.wk_rms = 0.315;
	s.criteria.gap_min = 0.6 / 7.0;
	s.criteria.current_max = 75.5;
	s.criteria.voltage_max = 400.0 / 3.0;
	s.criteria.deflection_ratio = 1600.0;
	s.criteria.mid_moment_max = 2.5e6 / 3.0;
	return s;
}

static int count_temp_files(const char *dir)
{
	DIR *dp = opendir(dir);
	int n = 0;
	if (!dp)
		return -1;
	for (struct dirent *e; (e = readdir(dp));)
		if (strstr(e->d_name, ".tmp"))
			n++;
	closedir(dp);
	return n;
}

static int longest_line(const char *path)
{
	FILE *f = fopen(path, "r");
	int longest = 0, n = 0, c;
	if (!f)
		return -1;
	while ((c = getc(f)) != EOF) {
		if (c == '\n') {
			n = 0;
			continue;
		}
		if (++n > longest)
			longest = n;
	}
	fclose(f);
	return longest;
}

static void test_round_trip(void)
{
	char dir[] = "/tmp/mg_test_scene_XXXXXX";
	if (!mkdtemp(dir)) {
		mg_check(false, "mkdtemp");
		return;
	}
	char path[256], err[256];
	snprintf(path, sizeof path, "%s/default.scene", dir);
	struct mg_scene def = mg_scene_default(), mod = modified_scene();
	struct mg_problem pr[4];
	mg_check(mg_scene_check(&mod, pr, 4) == 0, "the modified scene is a valid scene");
	mg_check(count_differences(&def, &mod, NULL) == mg_param_count,
	         "the modified scene differs from the default in all %d parameters",
	         mg_param_count);

	/* default -> file -> read over the modified scene: gives the default back. */
	struct mg_diags d;
	mg_diags_init(&d);
	int w = mg_scene_write(path, &def, err, sizeof err);
	struct mg_scene got = mod;
	int errors = w == 0 ? mg_scene_read(path, &got, &d) : -1;
	print_diags(&d);
	mg_check(w == 0 && errors == 0, "default scene written and read back (%s)", w ? err : "ok");
	mg_check(count_differences(&got, &def, "default") == 0,
	         "default round trip exact, field by field");
	mg_check(memcmp(&got, &def, sizeof got) == 0,
	         "default round trip: the structs are bytewise equal");

	/* modified -> file (replacing the first) -> read over the default. */
	w = mg_scene_write(path, &mod, err, sizeof err);
	got = def;
	mg_diags_init(&d);
	errors = w == 0 ? mg_scene_read(path, &got, &d) : -1;
	print_diags(&d);
	mg_check(w == 0 && errors == 0, "modified scene written over the first and read back");
	mg_check(count_differences(&got, &mod, "modified") == 0,
	         "modified round trip exact, field by field (201-value list included)");
	mg_check(memcmp(&got, &mod, sizeof got) == 0, "modified round trip: bytewise equal");
	int longest = longest_line(path);
	mg_check(longest > 0 && longest <= MG_SCENE_MAX_LINE,
	         "the longest written line has %d characters (limit %d)", longest,
	         MG_SCENE_MAX_LINE);
	mg_check(count_temp_files(dir) == 0, "no temporary file left after writing");

	/* The text itself: comments with help and unit, show units. */
	char buf[65536];
	FILE *f = fopen(path, "r");
	size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
	buf[n] = '\0';
	if (f)
		fclose(f);
	mg_check(strstr(buf, "\n[vehicle]\n# car length l (SI unit m)\nlength = ") &&
	             strstr(buf, "\n# number K of magnets (load points) of a car, equally spaced "
	                         "(vehicle.magnet_layout); >= 2 for ems (integer)\nmagnets = 64\n"),
	         "each key after a comment with its help");
	mg_check(strstr(buf, "# nominal levitation gap h0 (SI unit m)\ngap = ") != NULL,
	         "the comment names the SI unit");
	mg_check(strstr(buf, "t_end = 4.2 s\n") && strstr(buf, "profile = list\n") &&
	             strstr(buf, "enabled = no\n") && strstr(buf, "seed = 18446744073709551615\n"),
	         "values in their show unit, enums by name");

	/* Unwritable targets: a message, the old file intact, no temporary file. */
	char sub[300];
	snprintf(sub, sizeof sub, "%s/no/such/dir/x.scene", dir);
	err[0] = '\0';
	w = mg_scene_write(sub, &def, err, sizeof err);
	mg_check(w == -1 && strstr(err, "x.scene: cannot write: No such file or directory"),
	         "a missing directory: \"%s\"", err);
	snprintf(sub, sizeof sub, "%s/isdir.scene", dir);
	mkdir(sub, 0755);
	err[0] = '\0';
	w = mg_scene_write(sub, &def, err, sizeof err);
	mg_check(w == -1 && strstr(err, "isdir.scene: cannot write: Is a directory") != NULL,
	         "a directory in the way: \"%s\"", err);
	mg_check(count_temp_files(dir) == 0, "no temporary file left after a failed write");
	struct stat st;
	/* root could rename over the system's /dev/full: it writes a node of its own (1:7) */
	char full[300] = "/dev/full";
	if (geteuid() == 0) {
		snprintf(full, sizeof full, "%s/full", dir);
		if (mknod(full, S_IFCHR | 0666, makedev(1, 7)) != 0)
			full[0] = '\0';
	}
	err[0] = '\0';
	w = full[0] ? mg_scene_write(full, &def, err, sizeof err) : -1;
	if (!full[0])
		mg_skip("a full device: no node of /dev/full could be made here");
	else
		mg_check(w == -1 && strstr(err, "full: write failed: No space left on device") &&
		             stat(full, &st) == 0 && S_ISCHR(st.st_mode),
		         "a full device: \"%s\" (written in place, not renamed over)", err);
	if (geteuid() == 0 && full[0])
		unlink(full);

	/* A symlink is written through and kept; the file replaced keeps its mode. */
	char link[300];
	snprintf(link, sizeof link, "%s/link.scene", dir);
	chmod(path, 0640);
	w = symlink("default.scene", link) == 0 ? mg_scene_write(link, &def, err, sizeof err) : -1;
	got = mod;
	mg_diags_init(&d);
	errors = w == 0 ? mg_scene_read(path, &got, &d) : -1;
	mg_check(w == 0 && errors == 0 && lstat(link, &st) == 0 && S_ISLNK(st.st_mode) &&
	             memcmp(&got, &def, sizeof got) == 0,
	         "written through a symlink: the link kept, its target replaced (%s)",
	         w ? err : "ok");
	int stat_rc = stat(path, &st);
	mg_check(stat_rc == 0 && (st.st_mode & 0777) == 0640,
	         "the replaced file keeps its mode (%o)", (unsigned)(st.st_mode & 0777));
	unlink(link);

	/* The stream writer and the table listing. */
	FILE *t = fopen("/dev/full", "w");
	if (t) {
		mg_check(mg_scene_write_stream(t, &def) == -1,
		         "mg_scene_write_stream to a full disk fails");
		fclose(t);
	} else {
		mg_skip("mg_scene_write_stream to a full disk: no /dev/full here");
	}
	t = tmpfile();
	if (t) {
		mg_params_print(t);
		rewind(t);
		n = fread(buf, 1, sizeof buf - 1, t);
		buf[n] = '\0';
		fclose(t);
		int lines = 0;
		for (char *c = buf; *c; c++)
			lines += *c == '\n';
		mg_check(lines == mg_param_count + 1 && strstr(buf, "vehicle.gap") &&
		             strstr(buf, "(0 mm, 200 mm]") && strstr(buf, "400 km/h") &&
		             strstr(buf, "none|bowl|parabola|list"),
		         "mg_params_print: a header and %d rows", lines - 1);
	}

	rmdir(sub);
	unlink(path);
	mg_check(rmdir(dir) == 0, "the test directory holds nothing else");
}

/* One rule for which span a position is on (docs/model.md sec. 1), for every face. */
static void test_span_at(void)
{
	struct mg_scene s = mg_scene_default(); /* 12 spans of 25 m */
	const double x[] = {-1.0, 0.0, 1e-9, 25.0, 25.0 + 1e-9, 150.0, 300.0, 300.0 + 1e-9, 1e6};
	const int want[] = {0, 0, 1, 1, 2, 6, 12, 13, 13};
	const char *name[] = {"approach", "approach", "span 1",    "span 1",   "span 2",
	                      "span 6",   "span 12",  "departure", "departure"};
	for (size_t i = 0; i < sizeof x / sizeof x[0]; i++) {
		char buf[16];
		int j = mg_span_at(&s, x[i]);
		const char *n = mg_span_name(&s, j, buf, sizeof buf);
		mg_check(j == want[i] && strcmp(n, name[i]) == 0,
		         "x = %.9g m is on %s (got %d, %s)", x[i], name[i], j, n);
	}
}

/* M-2.2: the bowl and the parabola settle a support by its position x_j / x_N. */
static void test_settlement_by_position(void)
{
	struct mg_scene s = mg_scene_default(); /* bowl, s_max = 0.1 m */
	s.guideway.n_spans = 3;
	s.guideway.span_lengths.n = 3;
	s.guideway.span_lengths.v[0] = 20.0;
	s.guideway.span_lengths.v[1] = 25.0;
	s.guideway.span_lengths.v[2] = 20.0;
	/* supports at 0, 20, 45, 65 m: by hand, 0.05 (1 - cos(2 pi 20/65)) = 67.730 mm */
	double by_hand = 0.05 * (1.0 - cos(2.0 * MG_PI * 20.0 / 65.0));
	double s1 = mg_support_settlement(&s, 1), s2 = mg_support_settlement(&s, 2);
	mg_check(fabs(s1 - by_hand) < 1e-15 && fabs(s2 - by_hand) < 1e-15 &&
	             fabs(by_hand - 0.0677302) < 1e-7 && mg_support_settlement(&s, 0) == 0.0 &&
	             fabs(mg_support_settlement(&s, 3)) < 1e-17,
	         "bowl on 20/25/20 m spans: the middle supports settle %.4f and %.4f mm "
	         "(0.05 (1 - cos(2 pi 20/65)) = %.4f mm by position, not 75 mm by index)",
	         1e3 * s1, 1e3 * s2, 1e3 * by_hand);
	s.settlement.profile = MG_SETTLE_PARABOLA; /* 4 s_max (20/65)(45/65) */
	double para = 0.4 * (20.0 / 65.0) * (45.0 / 65.0);
	mg_check(fabs(mg_support_settlement(&s, 1) - para) < 1e-15,
	         "parabola on 20/25/20 m spans: support 1 settles %.4f mm (by hand %.4f mm)",
	         1e3 * mg_support_settlement(&s, 1), 1e3 * para);
	/* and the run's settled line is that one: span 2 lies level at s_1 = s_2 */
	s.settlement.profile = MG_SETTLE_BOWL;
	s.guideway.n_modes = 0;
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&s, &st);
	double u = NAN;
	if (sim)
		mg_sim_midspan(sim, 2, &u, NULL, NULL);
	mg_sim_destroy(sim);
	mg_check(fabs(u - by_hand) < 1e-15, "the run's static line at span 2's middle: %.4f mm",
	         1e3 * u);
	/* identical spans: j / N, the numbers the paper's route always had */
	struct mg_scene d = mg_scene_default();
	bool same = true;
	for (int j = 0; j <= d.guideway.n_spans; j++)
		same = same && mg_support_settlement(&d, j) ==
		                   0.1 * 0.5 * (1.0 - cos(2.0 * MG_PI * ((double)j / 12.0)));
	d.guideway.span_length = 24.7; /* j L / (N L) would round differently from j / N */
	for (int j = 0; j <= d.guideway.n_spans; j++)
		same = same && mg_support_settlement(&d, j) ==
		                   0.1 * 0.5 * (1.0 - cos(2.0 * MG_PI * ((double)j / 12.0)));
	mg_check(same, "identical spans: the bowl at j / N, bit for bit");
}

/* An earlier scene's irregularity.a_v is read as roughness (a_v is the car body's
 * acceleration now), and written under its new name. */
static void test_alias(void)
{
	struct mg_scene s = mg_scene_default();
	struct mg_diags d;
	mg_diags_init(&d);
	int errors = mg_scene_read_string("[irregularity]\na_v = 3e-7 m\n", "old.scene", &s, &d);
	print_diags(&d);
	char *text = NULL;
	size_t len = 0;
	FILE *m = open_memstream(&text, &len);
	mg_scene_write_stream(m, &s);
	fclose(m);
	mg_check(errors == 0 && s.irregularity.roughness == 3e-7 &&
	             strstr(text, "\nroughness = ") && !strstr(text, "\na_v"),
	         "irregularity.a_v of an earlier scene is read as roughness (%g m) and written as "
	         "roughness",
	         s.irregularity.roughness);
	free(text);
}

int main(void)
{
	test_span_at();
	test_settlement_by_position();
	test_units();
	test_good_scene();
	test_bad_scene();
	test_cross_checks();
	test_lexical();
	test_open_and_set();
	test_round_trip();
	test_alias();
	return mg_check_done();
}
