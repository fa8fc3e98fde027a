/* The swept axes and the sweep's identity (sweep.h). */
#include "sweep.h"

#include "scene_io.h"
#include "units.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

bool mg_axis_parse(const char *cmd, const char *spec, struct mg_axis *ax)
{
	const char *eq = strchr(spec, '=');
	char name[96];
	if (!eq || eq - spec >= (long)sizeof name) {
		fprintf(stderr, "maglev %s: --over needs section.key=FROM:TO:STEP (got '%s')\n",
		        cmd, spec);
		return false;
	}
	snprintf(name, sizeof name, "%.*s", (int)(eq - spec), spec);
	ax->p = mg_param_find(name);
	if (!ax->p) {
		const char *near = mg_param_nearest(name);
		fprintf(stderr, "maglev %s: %s: unknown key%s%s%s\n", cmd, name,
		        near ? ", did you mean '" : " (see maglev params)", near ? near : "",
		        near ? "'?" : "");
		return false;
	}
	if (ax->p->kind != MG_KIND_REAL && ax->p->kind != MG_KIND_INT) {
		fprintf(stderr, "maglev %s: %s: only numeric keys can be swept\n", cmd, name);
		return false;
	}
	/* strict numbers, as in scene files: "0x64" or "nan" is no speed */
	const char *end = eq + 1;
	bool ok = mg_number_parse(end, &end, &ax->from) == 0 && *end == ':';
	if (ok)
		ok = mg_number_parse(end + 1, &end, &ax->to) == 0 && *end == ':';
	if (ok)
		ok = mg_number_parse(end + 1, &end, &ax->step) == 0;
	if (ok) {
		while (*end == ' ' || *end == '_')
			end++;
		ok = snprintf(ax->unit, sizeof ax->unit, "%s", *end ? end : ax->p->show_unit) <
		     (int)sizeof ax->unit;
	}
	if (!ok) {
		fprintf(
		    stderr,
		    "maglev %s: %s: range must be FROM:TO:STEP[UNIT], e.g. 100:700:10 (got '%s')\n",
		    cmd, name, eq + 1);
		return false;
	}
	/* the unit once, here, rather than once for every point */
	struct mg_unit want, got;
	char why[128];
	if (strcmp(ax->unit, "1") != 0) {
		if (mg_unit_parse(ax->unit, &got, why, sizeof why) != 0) {
			fprintf(stderr, "maglev %s: %s: %s after FROM:TO:STEP (got '%s')\n", cmd,
			        name, why, eq + 1);
			return false;
		}
		if (mg_unit_parse(ax->p->si_unit, &want, NULL, 0) != 0 ||
		    !mg_unit_compatible(&want, &got)) {
			fprintf(stderr, "maglev %s: %s: '%s' is not a unit of %s (got '%s')\n", cmd,
			        name, ax->unit, ax->p->show_unit, eq + 1);
			return false;
		}
	}
	if (ax->step == 0.0) { /* never leaves FROM (a STEP below 0 walks down to TO) */
		fprintf(stderr, "maglev %s: %s: STEP must be %s (got %g:%g:%g)\n", cmd, name,
		        ax->to >= ax->from ? "> 0" : "< 0, from FROM down to TO", ax->from, ax->to,
		        ax->step);
		return false;
	}
	double span = (ax->to - ax->from) / ax->step;
	if (span < -1e-9) {
		fprintf(
		    stderr,
		    "maglev %s: %s: the range %g:%g:%g is empty (STEP must lead from FROM to TO)\n",
		    cmd, name, ax->from, ax->to, ax->step);
		return false;
	}
	if (span + 1.0 > MG_SWEEP_MAX_RUNS) {
		fprintf(stderr, "maglev %s: %s: %.3g values is too many (at most %d runs)\n", cmd,
		        name, span + 1.0, MG_SWEEP_MAX_RUNS);
		return false;
	}
	ax->n = (int)floor(span + 1e-9) + 1;
	return true;
}

double mg_axis_value(const struct mg_axis *ax, int i)
{
	return ax->from + i * ax->step;
}

bool mg_axis_set(struct mg_scene *s, const struct mg_axis *ax, double v, char *why, size_t len)
{
	char text[96];
	if (strcmp(ax->unit, "1") == 0)
		snprintf(text, sizeof text, "%.15g", v); /* a plain number, e.g. a count */
	else
		snprintf(text, sizeof text, "%.15g %s", v, ax->unit);
	return mg_param_set_text(s, ax->p, text, why, len) == 0;
}

void mg_axis_spec(const struct mg_axis *ax, char *buf, size_t len)
{
	int n = snprintf(buf, len, "%s=%.10g:%.10g:%.10g", ax->p->name, ax->from, ax->to, ax->step);
	if (strcmp(ax->unit, "1") != 0 && n >= 0 && (size_t)n < len) {
		snprintf(buf + n, len - (size_t)n, "_%s", ax->unit);
		for (char *c = buf + n; *c; c++) /* one word on the '#' line */
			if (*c == ' ')
				*c = '_';
	}
}

uint64_t mg_fnv1a(uint64_t h, const void *data, size_t n)
{
	const unsigned char *p = data;
	for (size_t i = 0; i < n; i++) {
		h ^= p[i];
		h *= 0x100000001b3ull;
	}
	return h;
}

uint64_t mg_sweep_id(const struct mg_scene *base, const struct mg_axis *ax, int n_axes)
{
	char *text = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&text, &len);
	if (!f)
		return 0;
	mg_scene_write_listing(f, base, "");
	for (int a = 0; a < n_axes; a++) {
		char spec[192];
		mg_axis_spec(&ax[a], spec, sizeof spec);
		fprintf(f, "over=%s\n", spec);
	}
	fclose(f);
	uint64_t h = mg_fnv1a(MG_FNV_START, text, len);
	free(text);
	return h;
}

uint64_t mg_sweep_params(const struct mg_scene *base)
{
	return mg_sweep_id(base, NULL, 0);
}

/* The analytic resonance speeds inside the range as "# reference" lines (sec. 9.2). */
void mg_sweep_reference_lines(FILE *f, const struct mg_scene *s, double lo, double hi)
{
	struct mg_resonance r[64];
	int n = mg_resonance_speeds(s, lo, hi, r, 64);
	fputs("# reference speeds inside the swept range: kind,i,frequency [Hz],speed [m/s],speed "
	      "[km/h],layout leaves (M-9.2b; span families)\n",
	      f);
	for (int i = 0; i < n; i++) {
		fprintf(f, "# reference,%s (v = %s),%d,%.6g,%.6g,%.6g,", r[i].kind, r[i].rule,
		        r[i].order, r[i].freq, r[i].speed, r[i].speed * 3.6);
		if (isfinite(r[i].layout))
			fprintf(f, "%.4f", r[i].layout);
		fputc('\n', f);
	}
}

#define MG_COARSE_LISTED 4 /* the first (slowest orders i first per family) named */

/* A guideway family's mode ("... = span f3"): its damping ratio zeta = c_n / (2 m omega). */
static double family_zeta(const struct mg_scene *s, const struct mg_resonance *r)
{
	if (!strstr(r->kind, "= span f") || !(r->freq > 0.0))
		return NAN; /* a vehicle mode's: its damping is the controller's, not one zeta */
	double omega = 2.0 * MG_PI * r->freq;
	return mg_modal_damping(&s->guideway, omega) / (2.0 * omega);
}

/* The speeds of the swept axis's points, SI, ascending, into v (n of them); false if the
 * key swept is not the speed or a run's speed changes (run.accel). */
static bool speed_points(const struct mg_scene *s, const struct mg_axis *ax, double *v)
{
	static _Thread_local struct mg_scene sc; /* big: not on the stack */
	if (ax->p != mg_param_sweep_key() || s->run.accel != 0.0)
		return false;
	for (int i = 0; i < ax->n; i++) {
		char why[256];
		sc = *s;
		if (!mg_axis_set(&sc, ax, mg_axis_value(ax, i), why, sizeof why))
			return false;
		v[i] = sc.run.speed;
	}
	if (ax->n > 1 && v[0] > v[ax->n - 1])
		for (int i = 0; i < ax->n / 2; i++) {
			double t = v[i];
			v[i] = v[ax->n - 1 - i], v[ax->n - 1 - i] = t;
		}
	return true;
}

int mg_sweep_coarse_refs(const struct mg_scene *s, const struct mg_axis *ax, int n_axes, char *buf,
                         size_t len)
{
	const struct mg_axis *speed = NULL;
	for (int k = 0; k < n_axes; k++)
		speed = ax[k].p == mg_param_sweep_key() ? &ax[k] : speed;
	double *v = speed && speed->n > 1 ? calloc((size_t)speed->n, sizeof *v) : NULL;
	struct mg_resonance r[64];
	int found = 0, listed = 0, n_r = 0;
	size_t at = 0;
	buf[0] = '\0';
	if (v && speed_points(s, speed, v))
		n_r = mg_resonance_speeds(s, v[0], v[speed->n - 1], r, 64);
	for (int i = 0; i < n_r; i++) {
		double zeta = family_zeta(s, &r[i]), width = 2.0 * zeta * r[i].speed;
		int j = 0;
		while (j + 2 < speed->n && v[j + 1] <= r[i].speed)
			j++;
		bool between = v[j] < r[i].speed && r[i].speed < v[j + 1];
		if (isnan(zeta) || !between || v[j + 1] - v[j] <= width)
			continue;
		found++;
		if (listed == MG_COARSE_LISTED || at + 160 >= len) /* room for "and N more" */
			continue;
		int w = snprintf(buf + at, len - at,
		                 "%s%.6g km/h (%s, i = %d; zeta %.3g %%: width %.3g km/h, points "
		                 "%.6g and %.6g km/h)",
		                 listed ? ", " : "", r[i].speed * 3.6, r[i].kind, r[i].order,
		                 100.0 * zeta, width * 3.6, v[j] * 3.6, v[j + 1] * 3.6);
		at += w > 0 ? (size_t)w : 0;
		listed++;
	}
	if (found > listed)
		snprintf(buf + at, len - at, " and %d more", found - listed);
	free(v);
	return found;
}
