/* Analytic resonance speeds of a crossing (docs/model.md sec. 9.2). */
#include "control.h"
#include "mg.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/*
 * M-9.2b: the first-mode free vibration the train's loads leave on a simple
 * span, as a fraction of what the same loads would leave in phase and each at
 * its largest: |cos(pi f1 L / v)| (one load's, Xia et al.'s first kind of
 * cancellation) times |sum_k exp(i 2 pi f1 o_k / v)| / n (the intervals
 * between loads, the second kind), o_k the loads' positions along the train.
 */
double mg_layout_factor(const struct mg_scene *s, double v)
{
	const struct mg_guideway *g = &s->guideway;
	if (g->continuous > 1 || g->span_lengths.n > 0 || g->n_modes == 0 || !(v > 0))
		return NAN; /* a sine first mode on equal simple spans only */
	struct mg_derived d;
	mg_derive(s, &d);
	double L = g->span_length;
	double w = 2.0 * MG_PI * d.f1;
	double complex sum = 0.0;
	for (int c = 0; c < d.cars; c++)
		for (int k = 0; k < s->vehicle.n_magnets; k++) {
			double o = mg_car_front(s, c) + d.offset[k];
			sum += cexp(I * w * o / v);
		}
	return fabs(cos(0.5 * w * L / v)) * cabs(sum) / d.loads;
}

/* The guideway's f1 as the run's summary gives it: the lowest girder's (M-9.4), NAN if its modes
 * could not be found. */
static double guideway_f1(const struct mg_scene *s, double *f3)
{
	int n = mg_girder_count(s);
	struct mg_girder_band *b = calloc((size_t)n, sizeof *b);
	double f1 = NAN;
	*f3 = NAN;
	if (b && mg_girder_bands(s, b) == MG_OK) {
		const struct mg_girder_band *low = &b[mg_girder_band_lowest(b, n)];
		f1 = low->f1;
		if (low->modes >= 3) /* the third mode kept: the deck band's (M-9.4) */
			*f3 = low->f3;
	}
	free(b);
	return f1;
}

int mg_resonance_speeds(const struct mg_scene *s, double lo, double hi, struct mg_resonance *out,
                        int max)
{
	struct rule {
		const char *kind, *rule;
		double length, freq; /* m, Hz */
		bool layout;         /* a span f1 family: M-9.2b's factor applies */
	} rules[9];
	struct mg_derived d;
	mg_derive(s, &d);
	double f3, L = s->guideway.span_length, f1 = guideway_f1(s, &f3);
	int n = 0;
	/* the magnets pass a point every d/v; the car meets a new span every L/v */
	if (isfinite(f1)) {
		rules[n++] =
		    (struct rule){"magnet passing = span f1", "f1 d/i", d.spacing, f1, true};
		rules[n++] = (struct rule){"span passing = span f1", "f1 L/i", L, f1, true};
	}
	if (isfinite(f3)) /* the deck acceleration's: its band reaches f3 (M-9.4) */
		rules[n++] =
		    (struct rule){"magnet passing = span f3", "f3 d/i", d.spacing, f3, false};
	struct mg_pole poles[MG_MAX_POLES];
	char names[MG_POLE_COUPLER + 1][40];
	bool seen[MG_POLE_COUPLER + 1] = {false};
	int np = mg_linear_size(s);
	if (mg_poles(s, poles) == MG_OK)
		for (int i = 0; i < np && n < 9; i++) {
			enum mg_pole_kind k = poles[i].kind;
			if (poles[i].im <= 0.0 || k == MG_POLE_FLUX || seen[k])
				continue;
			seen[k] = true;
			snprintf(names[k], sizeof names[k], "span passing = %s",
			         mg_pole_kind_str(k));
			rules[n++] = (struct rule){names[k], "f L/i", L, poles[i].freq, false};
		}
	int m = 0;
	for (int r = 0; r < n; r++)
		for (int i = 1; i <= 50; i++) {
			double v = rules[r].freq * rules[r].length / i;
			if (v < lo * (1 - 1e-9))
				break;
			if (v <= hi * (1 + 1e-9) && m < max) {
				struct mg_resonance *o = &out[m++];
				snprintf(o->kind, sizeof o->kind, "%s", rules[r].kind);
				snprintf(o->rule, sizeof o->rule, "%s", rules[r].rule);
				o->order = i;
				o->freq = rules[r].freq;
				o->speed = v;
				o->layout = rules[r].length > 0 && rules[r].layout
				                ? mg_layout_factor(s, v)
				                : NAN;
			}
		}
	return m;
}
