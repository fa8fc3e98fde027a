/*
 * The sweep's answer (docs/model.md sec. 9.9): along one axis of points (ascending values
 * of a swept key) and each criterion's use at each point, the allowed value, where the
 * first criterion first fails, interpolated on its use (M-9.9), the criterion that governs
 * it, and every band where each criterion fails.  A point whose run did not complete fails
 * as its outcome, at the point.  Pure: no I/O, the caller owns every array.  SI.
 */
#ifndef MG_ALLOWED_H
#define MG_ALLOWED_H

#include <stdbool.h>

#define MG_ALLOWED_OUTCOME (-1) /* a failure that is a run's outcome, not a criterion's */
#define MG_ALLOWED_NO_ONE (-2)  /* nothing fails */
#define MG_ALLOWED_MAX_BANDS 128
#define MG_ALLOWED_MAX_WINDOWS (MG_ALLOWED_MAX_BANDS + 1)

/* One axis of points and what each criterion says at each. */
struct mg_allowed_points {
	int n;                      /* points, >= 1 */
	const double *x;            /* n strictly ascending values of the swept key, SI */
	int n_crit;                 /* criteria: the columns of use */
	const double *use;          /* n x n_crit, use[i * n_crit + k]: 1 = 100 %, > 1 fails; NaN:
	                               no limit, or no value at that point (not judged there) */
	const bool *completed;      /* n: the point's run completed (its uses are judged) */
	const char *const *outcome; /* n: a point that did not complete: its outcome's name
	                               ("contact"); NULL entries (or the array) allowed */
};

enum mg_allowed_case {
	MG_ALLOWED_PASSES,      /* every point passes: allowed >= x[n-1], the range's top */
	MG_ALLOWED_FIRST_FAILS, /* the first point fails: allowed < x[0], the range's bottom */
	MG_ALLOWED_CROSSED,     /* the first failure is inside the range */
	MG_ALLOWED_PASSES_FROM, /* the first point fails and a later one passes: allowed >=
	                           value, where the range's first failing stretch ends (a key
	                           whose failures are at its low end: vehicle.gap) */
};

/* Where one criterion (or one outcome) fails: points first..last, the edges lo..hi. */
struct mg_fail_band {
	int crit;            /* the criterion (its column of use), or MG_ALLOWED_OUTCOME */
	const char *outcome; /* an outcome's band: the first point's outcome name, or NULL */
	int first, last;     /* the failing points, 0-based */
	double lo, hi;       /* SI: each edge interpolated to use = 1 (M-9.9) between the
	                        passing and the failing point; at the point itself where it is
	                        not (an outcome, a neighbour with no use, the range's end) */
	bool from_first;     /* fails from the range's first point (lo = x[0]) */
	bool to_last;        /* fails up to the range's last point (hi = x[n-1]) */
};

struct mg_allowed {
	enum mg_allowed_case what;
	double value;        /* SI: the crossing (CROSSED), x[n-1] (PASSES), x[0] (FIRST_FAILS), the
	                        edge it passes from (PASSES_FROM) */
	int governing;       /* the criterion failing first (PASSES_FROM: the last of the first
	                        failing stretch), MG_ALLOWED_OUTCOME, MG_ALLOWED_NO_ONE */
	const char *outcome; /* governed by an outcome: its name (or NULL if not given) */
	int point;           /* the first failing point (-1: none); PASSES_FROM: the first
	                        passing point */
	bool interpolated;   /* value is interpolated on the use between points point-1, point */
	double use_max;      /* the largest use at any completed point (NaN: none judged) */
	int n_bands;         /* bands in band[], by lo then criterion */
	int bands_left_off;  /* more bands than MG_ALLOWED_MAX_BANDS: how many are not listed */
	struct mg_fail_band band[MG_ALLOWED_MAX_BANDS];
	int n_windows; /* the passing windows: [x[0], x[n-1]] less every band, ascending */
	double window_lo[MG_ALLOWED_MAX_WINDOWS], window_hi[MG_ALLOWED_MAX_WINDOWS]; /* SI */
};

/** The allowed value, its governing criterion and the failing bands of points p into *out
 * (docs/model.md M-9.9).  p->n >= 1; p->x ascending. */
void mg_allowed_find(const struct mg_allowed_points *p, struct mg_allowed *out);

/** The edge where use crosses 1 between points at x0 (use u0) and x1 (use u1), one of them
 * failing (> 1) and the other not: linear in the use (M-9.9); an infinite use sits at its
 * own point's side. */
double mg_allowed_edge(double x0, double u0, double x1, double u1);

#endif
