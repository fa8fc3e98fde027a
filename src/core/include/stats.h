/*
 * Statistics over an ensemble of runs (docs/model.md sec. 9.8): the mean, the sample
 * standard deviation, the worst value and the characteristic value of EN 1990 Annex D
 * (D7.2, Table D1, "V_X unknown"), and the Student-t quantile it needs.  No I/O.
 */
#ifndef MG_STATS_H
#define MG_STATS_H

#include <stdbool.h>

/** The p-quantile (0 < p < 1) of Student's t distribution with dof >= 1 degrees of
 * freedom: the t with P(T <= t) = p.  Accurate to about 1e-13 relative (bisection on the
 * distribution function, itself the regularised incomplete beta function). */
double mg_t_quantile(double p, int dof);
/** Student's t distribution function P(T <= t) with dof >= 1 degrees of freedom. */
double mg_t_cdf(double t, int dof);

/* The smallest ensemble with a characteristic value: Table D1 has no n below 3. */
#define MG_STATS_MIN_N 3

/** EN 1990 Annex D's k_n for the 5 % fractile from n samples, V_X unknown (M-9.8):
 * t_{0.95, n-1} sqrt(1 + 1/n); NaN for n < MG_STATS_MIN_N (Table D1 gives none). */
double mg_stats_kn(int n);

/* One result over an ensemble. */
struct mg_stat {
	int n;                 /* the values that were numbers (NaN ones are passed over) */
	double mean;           /* m, the values' unit */
	double sd;             /* s, the sample (n - 1) standard deviation; NaN for n < 2 */
	double worst;          /* the largest, or the smallest for a lower bound */
	double k_n;            /* mg_stats_kn(n) */
	double characteristic; /* m + k_n s, m - k_n s for a lower bound; NaN for n < 3 */
};

/** The statistics (M-9.8) of x[0..n) taken in that order (so that the same values give
 * the same numbers to the bit), as an upper value or (lower) a lower bound. */
void mg_stat_of(const double *x, int n, bool lower, struct mg_stat *out);

#endif
