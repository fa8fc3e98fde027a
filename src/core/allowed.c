/* The sweep's answer: the allowed value and the failing bands along one axis (M-9.9). */
#include "allowed.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>

double mg_allowed_edge(double x0, double u0, double x1, double u1)
{
	if (isinf(u0))
		return x1; /* the failing point is x0, its use infinite: the edge at the other */
	if (isinf(u1))
		return x0;
	return x0 + (1.0 - u0) / (u1 - u0) * (x1 - x0);
}

static double use_at(const struct mg_allowed_points *p, int i, int k)
{
	return p->completed[i] ? p->use[(size_t)i * (size_t)p->n_crit + (size_t)k] : NAN;
}

static bool fails(const struct mg_allowed_points *p, int i, int k)
{
	return use_at(p, i, k) > 1.0; /* NaN: not judged there, not failing */
}

static const char *outcome_at(const struct mg_allowed_points *p, int i)
{
	return p->outcome ? p->outcome[i] : NULL;
}

/* The band's lower edge, failing from point first of criterion k (M-9.9). */
static double lower_edge(const struct mg_allowed_points *p, int first, int k, bool *interp)
{
	*interp = false;
	if (first == 0)
		return p->x[0];
	double u0 = use_at(p, first - 1, k);
	if (isnan(u0))
		return p->x[first];
	*interp = true;
	return mg_allowed_edge(p->x[first - 1], u0, p->x[first], use_at(p, first, k));
}

/* The band's upper edge, failing up to point last of criterion k. */
static double upper_edge(const struct mg_allowed_points *p, int last, int k)
{
	if (last == p->n - 1)
		return p->x[last];
	double u1 = use_at(p, last + 1, k);
	if (isnan(u1))
		return p->x[last];
	return mg_allowed_edge(p->x[last], use_at(p, last, k), p->x[last + 1], u1);
}

static void add_band(struct mg_allowed *out, struct mg_fail_band b)
{
	if (out->n_bands == MG_ALLOWED_MAX_BANDS) {
		out->bands_left_off++;
		return;
	}
	out->band[out->n_bands++] = b;
}

/* Every maximal run of failing points of criterion k (k = MG_ALLOWED_OUTCOME: of the points
 * whose run did not complete), as bands. */
static void bands_of(const struct mg_allowed_points *p, int k, struct mg_allowed *out)
{
	for (int i = 0; i < p->n; i++) {
		bool bad = k == MG_ALLOWED_OUTCOME ? !p->completed[i] : fails(p, i, k);
		if (!bad)
			continue;
		int j = i;
		while (j + 1 < p->n &&
		       (k == MG_ALLOWED_OUTCOME ? !p->completed[j + 1] : fails(p, j + 1, k)))
			j++;
		struct mg_fail_band b = {.crit = k,
		                         .first = i,
		                         .last = j,
		                         .from_first = i == 0,
		                         .to_last = j == p->n - 1};
		if (k == MG_ALLOWED_OUTCOME) { /* at the points: a cut run has no use to follow */
			b.outcome = outcome_at(p, i);
			b.lo = p->x[i];
			b.hi = p->x[j];
		} else {
			bool interp; /* the band's edge says nothing of it */
			b.lo = lower_edge(p, i, k, &interp);
			b.hi = upper_edge(p, j, k);
		}
		add_band(out, b);
		i = j;
	}
}

static int by_lo(const void *a, const void *b)
{
	const struct mg_fail_band *x = a, *y = b;
	if (x->lo != y->lo)
		return x->lo < y->lo ? -1 : 1;
	return (x->crit > y->crit) - (x->crit < y->crit);
}

/* The first failing point: the criterion failing there first (the lowest lower edge; a tie
 * to the larger use), or its outcome. */
static void first_failure(const struct mg_allowed_points *p, int i, struct mg_allowed *out)
{
	out->point = i;
	out->what = i == 0 ? MG_ALLOWED_FIRST_FAILS : MG_ALLOWED_CROSSED;
	if (!p->completed[i]) {
		out->governing = MG_ALLOWED_OUTCOME;
		out->outcome = outcome_at(p, i);
		out->value = p->x[i];
		return;
	}
	out->value = INFINITY;
	for (int k = 0; k < p->n_crit; k++) {
		if (!fails(p, i, k))
			continue;
		bool interp;
		double edge = lower_edge(p, i, k, &interp);
		bool better = edge < out->value || (edge == out->value && out->governing >= 0 &&
		                                    use_at(p, i, k) > use_at(p, i, out->governing));
		if (better) {
			out->value = edge;
			out->governing = k;
			out->interpolated = interp;
		}
	}
}

/* The passing windows: the range less the union of the bands.  An outcome's band is at its
 * points, with nothing known between them and their passing neighbours: it reaches to the
 * neighbours.  A band from the first point leaves no window before it, even of no width. */
static void windows_of(const struct mg_allowed_points *p, struct mg_allowed *out)
{
	double lo[MG_ALLOWED_MAX_BANDS], hi[MG_ALLOWED_MAX_BANDS];
	int n = 0;
	for (int b = 0; b < out->n_bands; b++, n++) {
		const struct mg_fail_band *d = &out->band[b];
		bool at_points = d->crit == MG_ALLOWED_OUTCOME;
		lo[n] = d->from_first               ? -INFINITY
		        : at_points && d->first > 0 ? p->x[d->first - 1]
		                                    : d->lo;
		hi[n] = d->to_last                        ? INFINITY
		        : at_points && d->last < p->n - 1 ? p->x[d->last + 1]
		                                          : d->hi;
		for (int i = n; i > 0 && lo[i - 1] > lo[i]; i--) { /* ascending lo */
			double t = lo[i];
			lo[i] = lo[i - 1], lo[i - 1] = t;
			t = hi[i];
			hi[i] = hi[i - 1], hi[i - 1] = t;
		}
	}
	double cur = p->x[0], top = p->x[p->n - 1];
	out->n_windows = 0;
	for (int b = 0; b < n; b++) {
		if (lo[b] > cur && out->n_windows < MG_ALLOWED_MAX_WINDOWS) {
			out->window_lo[out->n_windows] = cur;
			out->window_hi[out->n_windows++] = lo[b];
		}
		if (hi[b] > cur)
			cur = hi[b];
	}
	if ((cur < top || n == 0) && out->n_windows < MG_ALLOWED_MAX_WINDOWS) {
		out->window_lo[out->n_windows] = cur;
		out->window_hi[out->n_windows++] = top;
	}
}

/* The range fails at its first point and passes later: where it passes from, the end of its
 * first failing stretch (the first window's lower edge), and the band that ends there. */
static void passes_from(const struct mg_allowed_points *p, struct mg_allowed *out)
{
	if (out->what != MG_ALLOWED_FIRST_FAILS || out->n_windows == 0)
		return;
	double v = out->window_lo[0];
	out->what = MG_ALLOWED_PASSES_FROM;
	out->value = v;
	int best = -1;
	for (int b = 0; b < out->n_bands; b++)
		if (out->band[b].lo < v && out->band[b].hi <= v &&
		    (best < 0 || out->band[b].hi > out->band[best].hi))
			best = b;
	if (best >= 0) {
		out->governing = out->band[best].crit;
		out->outcome = out->band[best].outcome;
	}
	int i = 0;
	while (i < p->n - 1 && p->x[i] < v)
		i++;
	out->point = i;
	out->interpolated = p->x[i] != v;
}

void mg_allowed_find(const struct mg_allowed_points *p, struct mg_allowed *out)
{
	out->what = MG_ALLOWED_PASSES;
	out->value = p->x[p->n - 1];
	out->governing = MG_ALLOWED_NO_ONE;
	out->outcome = NULL;
	out->point = -1;
	out->interpolated = false;
	out->use_max = NAN;
	out->n_bands = out->bands_left_off = 0;
	for (int i = 0; i < p->n; i++)
		for (int k = 0; k < p->n_crit; k++) {
			double u = use_at(p, i, k);
			if (!isnan(u) && !(u <= out->use_max))
				out->use_max = u;
		}
	for (int i = 0; i < p->n && out->point < 0; i++) {
		bool bad = !p->completed[i];
		for (int k = 0; k < p->n_crit && !bad; k++)
			bad = fails(p, i, k);
		if (bad)
			first_failure(p, i, out);
	}
	for (int k = 0; k < p->n_crit; k++)
		bands_of(p, k, out);
	bands_of(p, MG_ALLOWED_OUTCOME, out);
	qsort(out->band, (size_t)out->n_bands, sizeof out->band[0], by_lo);
	windows_of(p, out);
	passes_from(p, out);
}
