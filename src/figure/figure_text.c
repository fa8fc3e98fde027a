/* Text and ticks of the figures (figure_impl.h). */
#include "figure_impl.h"

#include <cairo-ft.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define FONT_PATH "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
#define FONT_BOLD_PATH "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf"

bool fonts_open(struct fonts *fo, char *err, size_t errlen)
{
	memset(fo, 0, sizeof *fo);
	if (FT_Init_FreeType(&fo->ft)) {
		snprintf(err, errlen, "FreeType does not start");
		return false;
	}
	const char *path[2] = {FONT_PATH, FONT_BOLD_PATH};
	for (int i = 0; i < 2; i++) {
		if (FT_New_Face(fo->ft, path[i], 0, &fo->face[i]) &&
		    (i == 0 || FT_New_Face(fo->ft, path[0], 0, &fo->face[i]))) {
			snprintf(err, errlen,
			         "font %s is missing: install fonts-dejavu-core (apt-get install "
			         "fonts-dejavu-core)",
			         path[i]);
			return false;
		}
		fo->cairo[i] = cairo_ft_font_face_create_for_ft_face(fo->face[i], 0);
	}
	return true;
}

void fonts_close(struct fonts *fo)
{
	for (int i = 0; i < 2; i++) {
		if (fo->cairo[i])
			cairo_font_face_destroy(fo->cairo[i]);
		if (fo->face[i])
			FT_Done_Face(fo->face[i]);
	}
	if (fo->ft)
		FT_Done_FreeType(fo->ft);
}

void font(cairo_t *cr, const struct fonts *fo, bool bold, double size)
{
	cairo_set_font_face(cr, fo->cairo[bold]);
	cairo_set_font_size(cr, size);
}

/*
 * Text as it is set: "^2", "^3" and "^-1" as superscripts, and inside a
 * unit's brackets "*" as a middle dot ("[kN*s/m^2]" -> "[kN·s/m²]"): the
 * CSV's ASCII units, typeset.
 */
static void typeset(const char *s, char *out, size_t n)
{
	static const struct {
		const char *from, *to;
	} sub[] = {{"^-1", "\u207b\u00b9"}, {"^2", "\u00b2"}, {"^3", "\u00b3"}};
	size_t o = 0;
	bool unit = false;
	while (*s && o + 8 < n) {
		unit = *s == '[' ? true : *s == ']' ? false : unit;
		size_t k = 0;
		while (k < sizeof sub / sizeof sub[0] &&
		       strncmp(s, sub[k].from, strlen(sub[k].from)))
			k++;
		if (k < sizeof sub / sizeof sub[0]) {
			o += (size_t)snprintf(out + o, n - o, "%s", sub[k].to);
			s += strlen(sub[k].from);
		} else if (unit && *s == '*') {
			o += (size_t)snprintf(out + o, n - o, "\u00b7");
			s++;
		} else {
			out[o++] = *s++;
		}
	}
	out[o] = '\0';
}

double text_w(cairo_t *cr, const char *s)
{
	char set[1024];
	typeset(s, set, sizeof set);
	cairo_text_extents_t e;
	cairo_text_extents(cr, set, &e);
	return e.x_advance;
}

/* text with its anchor: ax 0 left, 0.5 centre, 1 right; ay 0 top, 0.5 middle, 1 baseline */
void text_at(cairo_t *cr, const char *s, double x, double y, double ax, double ay)
{
	cairo_font_extents_t fe;
	cairo_font_extents(cr, &fe);
	double cap = fe.ascent * 0.78; /* DejaVu's capitals are about 0.78 of its ascent */
	char set[1024];
	typeset(s, set, sizeof set);
	cairo_move_to(cr, x - ax * text_w(cr, s), y + cap * (1 - ay));
	cairo_show_text(cr, set);
}

void text_fit(cairo_t *cr, const char *s, double w, char *buf, size_t n)
{
	snprintf(buf, n, "%s", s);
	if (text_w(cr, buf) <= w)
		return;
	size_t len = strlen(buf);
	while (len > 0) {
		do /* back one whole UTF-8 character */
			len--;
		while (len > 0 && ((unsigned char)buf[len] & 0xc0) == 0x80);
		char cut[1024];
		snprintf(cut, sizeof cut, "%.*s\u2026", (int)len, buf);
		if (text_w(cr, cut) <= w || len == 0) {
			snprintf(buf, n, "%s", cut);
			return;
		}
	}
}

/* ---- ticks ---- */

static double nice_step(double range, int target)
{
	double raw = range / target, p = pow(10.0, floor(log10(raw))), f = raw / p;
	return (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * p;
}

/* v with the decimals the step needs, or a mantissa and an exponent shared by the axis
 * ("2.2e5") where plain digits would be too many; a true minus sign */
static void fmt_tick(char *buf, size_t n, double v, double step, int exp10)
{
	if (fabs(v) < 1e-9 * step)
		v = 0.0;
	char tmp[40];
	if (v == 0.0) {
		snprintf(tmp, sizeof tmp, "0");
	} else if (exp10 != 0) {
		double m = v / pow(10.0, exp10), ms = step / pow(10.0, exp10);
		int dec = ms >= 1.0 ? 0 : (int)ceil(-log10(ms) - 1e-9);
		snprintf(tmp, sizeof tmp, "%.*fe%d", dec, m, exp10);
	} else {
		int dec = step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9);
		snprintf(tmp, sizeof tmp, "%.*f", dec, v);
	}
	if (tmp[0] == '-')
		snprintf(buf, n, "\u2212%s", tmp + 1);
	else
		snprintf(buf, n, "%s", tmp);
}

static void log_ticks(double lo, double hi, struct ticks *t)
{
	int k0 = (int)floor(log10(lo)), k1 = (int)ceil(log10(hi));
	bool minor = k1 - k0 < 3, every = log10(hi / lo) < 1.2; /* under a decade: 1 to 9 */
	for (int k = k0; k <= k1 && t->n < MAX_TICKS; k++)
		for (int m = 1; m <= 9; m++) {
			double v = m * pow(10.0, k);
			if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9) || t->n == MAX_TICKS)
				continue;
			bool major = m == 1;
			if (!major && !every && !(minor && (m == 2 || m == 5)))
				continue;
			t->v[t->n] = v;
			t->major[t->n] = true;
			if (abs(k) <= 4)
				snprintf(t->label[t->n], sizeof t->label[0], "%.*f", k < 0 ? -k : 0,
				         v);
			else
				snprintf(t->label[t->n], sizeof t->label[0], "%de%d", m, k);
			t->n++;
		}
}

void axis_ticks(double lo, double hi, bool log, int target, struct ticks *t)
{
	t->n = 0;
	if (log) {
		log_ticks(lo, hi, t);
		return;
	}
	double step = nice_step(hi - lo, target);
	double big = fmax(fabs(lo), fabs(hi));
	int exp10 = big >= 1e5 || step < 1e-3 ? (int)floor(log10(big)) : 0;
	for (double v = ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step && t->n < MAX_TICKS;
	     v += step) {
		t->v[t->n] = v;
		t->major[t->n] = true;
		fmt_tick(t->label[t->n], sizeof t->label[0], v, step, exp10);
		t->n++;
	}
}
