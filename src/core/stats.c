/* Statistics over an ensemble of runs and the Student-t quantile (docs/model.md sec. 9.8). */
#include "stats.h"

#include <math.h>

/*
 * The continued fraction of the incomplete beta function (Abramowitz & Stegun 26.5.8),
 * evaluated by the modified Lentz method; it converges fast for x < (a + 1)/(a + b + 2).
 */
static double beta_fraction(double a, double b, double x)
{
	const double tiny = 1e-300, eps = 1e-16;
	double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
	d = 1.0 / (fabs(d) < tiny ? tiny : d);
	double h = d;
	for (int m = 1; m <= 100000; m++) {
		double even = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
		d = 1.0 + even * d;
		d = 1.0 / (fabs(d) < tiny ? tiny : d);
		c = 1.0 + even / c;
		c = fabs(c) < tiny ? tiny : c;
		h *= d * c;
		double odd = -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
		d = 1.0 + odd * d;
		d = 1.0 / (fabs(d) < tiny ? tiny : d);
		c = 1.0 + odd / c;
		c = fabs(c) < tiny ? tiny : c;
		double step = d * c;
		h *= step;
		if (fabs(step - 1.0) < eps)
			break;
	}
	return h;
}

/* The regularised incomplete beta function I_x(a, b), given x and y = 1 - x (each exact,
 * so that neither is a difference). */
static double beta_regularised(double a, double b, double x, double y)
{
	if (x <= 0.0)
		return 0.0;
	if (y <= 0.0)
		return 1.0;
	double front = exp(lgamma(a + b) - lgamma(a) - lgamma(b) + a * log(x) + b * log(y));
	if (x < (a + 1.0) / (a + b + 2.0))
		return front * beta_fraction(a, b, x) / a;
	return 1.0 - front * beta_fraction(b, a, y) / b;
}

double mg_t_cdf(double t, int dof)
{
	double nu = dof, t2 = t * t;
	/* P(|T| > |t|) = I_{nu/(nu + t^2)}(nu/2, 1/2) */
	double tails = beta_regularised(nu / 2.0, 0.5, nu / (nu + t2), t2 / (nu + t2));
	return t >= 0.0 ? 1.0 - tails / 2.0 : tails / 2.0;
}

double mg_t_quantile(double p, int dof)
{
	if (!(p > 0.0 && p < 1.0) || dof < 1)
		return NAN;
	if (p < 0.5)
		return -mg_t_quantile(1.0 - p, dof);
	double lo = 0.0, hi = 1.0;
	while (mg_t_cdf(hi, dof) < p && hi < 1e300)
		hi *= 2.0;
	/* bisection to the last bit: the distribution function rises monotonically */
	for (int i = 0; i < 2000 && hi - lo > 1e-15 * hi; i++) {
		double mid = 0.5 * (lo + hi);
		if (mg_t_cdf(mid, dof) < p)
			lo = mid;
		else
			hi = mid;
	}
	return 0.5 * (lo + hi);
}

double mg_stats_kn(int n)
{
	if (n < MG_STATS_MIN_N)
		return NAN;
	return mg_t_quantile(0.95, n - 1) * sqrt(1.0 + 1.0 / n);
}

void mg_stat_of(const double *x, int n, bool lower, struct mg_stat *out)
{
	double sum = 0.0, worst = NAN;
	int used = 0;
	for (int i = 0; i < n; i++) {
		if (isnan(x[i]))
			continue;
		sum += x[i];
		used++;
		if (isnan(worst) || (lower ? x[i] < worst : x[i] > worst))
			worst = x[i];
	}
	out->n = used;
	out->mean = used ? sum / used : NAN;
	double squares = 0.0; /* the second pass: deviations from the mean, no cancellation */
	for (int i = 0; i < n; i++)
		if (!isnan(x[i]))
			squares += (x[i] - out->mean) * (x[i] - out->mean);
	out->sd = used >= 2 ? sqrt(squares / (used - 1)) : NAN;
	out->worst = worst;
	out->k_n = mg_stats_kn(used);
	out->characteristic = isnan(out->k_n) ? NAN
	                      : lower         ? out->mean - out->k_n * out->sd
	                                      : out->mean + out->k_n * out->sd;
}
