/*
 * The statistics over rails (docs/model.md sec. 9.8, src/core/stats.c): the Student-t
 * quantile against scipy over 2..1000 degrees of freedom and more, EN 1990 Table D1's
 * k_n ("V_X unknown") from t_{0.95,n-1} sqrt(1 + 1/n) both by scipy and by the code, and
 * the mean, sd, worst and characteristic value of a small sample computed here by hand.
 */
#include "harness.h"
#include "stats.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Table D1 (EN 1990:2002 Annex D, D7.2), the row "V_X unknown" of k_n for the 5 %
 * fractile: n = 3, 4, 5, 6, 8, 10, 20, 30, infinity (here n = 1e5).  Its two decimals
 * are not all the rounding of t_0.95,n-1 sqrt(1 + 1/n): n = 8 gives 2.0095 (2.00), n = 20
 * 1.7718 (1.76); the code rounds to the table to 0.015, not 0.005. */
static const struct {
	int n;
	double k;
} table_d1[] = {{3, 3.37},  {4, 2.63},  {5, 2.33},  {6, 2.18},     {8, 2.00},
                {10, 1.92}, {20, 1.76}, {30, 1.73}, {100000, 1.64}};
enum { N_D1 = sizeof table_d1 / sizeof table_d1[0] };

/*
 * scipy on our quantiles: for each dof 1..1000 and p of ps[], our t_p,dof goes to python
 * in a file; scipy answers "dof p t.ppf(p, dof) t.cdf(ours, dof) t.pdf(ours, dof)", and
 * "kn n k_n" of its own for Table D1's n.  NULL if python or scipy is missing.
 */
static const double ps[] = {0.95, 0.995, 0.75};
enum { N_P = sizeof ps / sizeof ps[0], MAX_DOF = 1000 };

static FILE *scipy_answers(char *path, size_t len)
{
	snprintf(path, len, "/tmp/maglev_test_stats_XXXXXX");
	int fd = mkstemp(path);
	FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
	if (!f)
		return NULL;
	for (int d = 1; d <= MAX_DOF; d++)
		for (int k = 0; k < N_P; k++)
			fprintf(f, "%d %.17g %.17g\n", d, ps[k], mg_t_quantile(ps[k], d));
	fclose(f);
	char cmd[512];
	snprintf(cmd, sizeof cmd,
	         "/usr/bin/python3 -c '\n"
	         "import sys, math\n"
	         "from scipy.stats import t\n"
	         "for line in open(sys.argv[1]):\n"
	         "    d, p, q = line.split(); d = int(d); p = float(p); q = float(q)\n"
	         "    print(d, p, repr(t.ppf(p, d)), repr(t.cdf(q, d)), repr(t.pdf(q, d)))\n"
	         "for n in (3, 4, 5, 6, 8, 10, 20, 30, 100000):\n"
	         "    print(\"kn\", n, repr(t.ppf(0.95, n - 1) * math.sqrt(1 + 1 / n)))\n"
	         "' %s 2>/dev/null",
	         path);
	return popen(cmd, "r");
}

static void against_scipy(void)
{
	char path[64];
	FILE *f = scipy_answers(path, sizeof path);
	int rows = 0, kn_rows = 0, bad_ppf = 0, bad_cdf = 0, bad_kn = 0, bad_d1 = 0;
	double worst_ppf = 0.0, worst_cdf = 0.0, worst_d1 = 0.0;
	char line[256];
	while (f && fgets(line, sizeof line, f)) {
		int d;
		double p, ppf, cdf, pdf;
		if (sscanf(line, "kn %d %lf", &d, &ppf) == 2) {
			kn_rows++;
			double ours = mg_stats_kn(d);
			bad_kn += !(fabs(ours - ppf) <= 1e-8 * ppf);
			for (int k = 0; k < N_D1; k++)
				if (table_d1[k].n == d ||
				    (table_d1[k].n > MAX_DOF && d > MAX_DOF)) {
					double off = fabs(ppf - table_d1[k].k);
					worst_d1 = off > worst_d1 ? off : worst_d1;
					bad_d1 += !(off <= 0.015);
					mg_note("n = %d: k_n %.4f, scipy %.4f, Table D1 %.2f", d,
					        ours, ppf, table_d1[k].k);
				}
			continue;
		}
		if (sscanf(line, "%d %lf %lf %lf %lf", &d, &p, &ppf, &cdf, &pdf) != 5)
			continue;
		rows++;
		double q = mg_t_quantile(p, d);
		double e_ppf = fabs(q - ppf) / ppf;       /* scipy's ppf is itself good to ~1e-8 */
		double e_cdf = fabs(cdf - p) / (pdf * q); /* the t our quantile is off, relative */
		worst_ppf = e_ppf > worst_ppf ? e_ppf : worst_ppf;
		worst_cdf = e_cdf > worst_cdf ? e_cdf : worst_cdf;
		bad_ppf += !(e_ppf <= 1e-8);
		bad_cdf += !(e_cdf <= 1e-11);
	}
	int rc = f ? pclose(f) : -1;
	remove(path);
	if (rc != 0 || rows != MAX_DOF * N_P || kn_rows != N_D1) {
		mg_skip(
		    "t quantile and k_n against scipy (no /usr/bin/python3 with scipy: %d rows)",
		    rows);
		return;
	}
	mg_check(bad_ppf == 0,
	         "t_p,dof for p = 0.95, 0.995, 0.75, dof 1..1000 within 1e-8 of scipy's t.ppf "
	         "(largest relative difference %.2g: scipy's ppf, whose t.ppf(0.75, 1) is "
	         "1 + 1.3e-11)",
	         worst_ppf);
	mg_check(bad_cdf == 0,
	         "scipy's t.cdf at our t_p,dof is p: (cdf - p)/(pdf t) <= 1e-11 over the same "
	         "3000 (largest %.2g)",
	         worst_cdf);
	mg_check(bad_kn == 0, "k_n = t_0.95,n-1 sqrt(1 + 1/n) within 1e-8 of scipy's at Table "
	                      "D1's n");
	mg_check(bad_d1 == 0,
	         "scipy's t_0.95,n-1 sqrt(1 + 1/n) is EN 1990 Table D1's row (V_X unknown) "
	         "within 0.015 at every n it gives (infinity: n = 1e5); largest off %.4f",
	         worst_d1);
}

/* The code's k_n rounds to Table D1 (two decimals) at each n the table gives. */
static void table_d1_rounding(void)
{
	int bad = 0, rounds = 0;
	for (int k = 0; k < N_D1; k++) {
		double off = fabs(mg_stats_kn(table_d1[k].n) - table_d1[k].k);
		bad += !(off <= 0.015);
		rounds += off <= 0.005 + 1e-12;
	}
	mg_check(bad == 0,
	         "mg_stats_kn within 0.015 of Table D1's 3.37 2.63 2.33 2.18 2.00 1.92 "
	         "1.76 1.73 1.64 (%d of %d to the rounding)",
	         rounds, N_D1);
	mg_check(isnan(mg_stats_kn(2)) && isnan(mg_stats_kn(1)),
	         "no k_n below n = 3 (Table D1 gives none)");
	/* closed forms: t_0.95,1 = tan(pi 0.45) (Cauchy), t_0.95,2 = 2 (p - 1/2)/sqrt(2 p q) */
	double p = 0.95, q = 0.05;
	mg_check_rel(mg_t_quantile(p, 1), tan(MG_PI * (p - 0.5)), 1e-13, "t_0.95,1 = tan(0.45 pi)");
	mg_check_rel(mg_t_quantile(p, 2), (2 * p - 1) / sqrt(2 * p * q), 1e-13,
	             "t_0.95,2 = (2p - 1)/sqrt(2 p (1 - p))");
	mg_check(mg_t_quantile(0.05, 7) == -mg_t_quantile(0.95, 7), "t_0.05 = -t_0.95");
}

/* mean, sd (n - 1), worst and characteristic of five values, by hand. */
static void small_sample(void)
{
	const double x[] = {1.0, 2.0, 4.0, NAN, 3.0, 5.0};
	struct mg_stat up, low;
	mg_stat_of(x, 6, false, &up);
	mg_stat_of(x, 6, true, &low);
	double sd = sqrt(10.0 / 4.0), kn = mg_stats_kn(5); /* mean 3, squares 4+1+1+0+4 */
	mg_check(up.n == 5 && low.n == 5, "a NaN value is passed over (n = 5 of 6)");
	mg_check_rel(up.mean, 3.0, 1e-15, "mean of 1 2 4 3 5");
	mg_check_rel(up.sd, sd, 1e-15, "sample sd sqrt(10/4)");
	mg_check(up.worst == 5.0 && low.worst == 1.0, "worst: the largest, the smallest for a "
	                                              "lower bound");
	mg_check_rel(up.characteristic, 3.0 + kn * sd, 1e-15, "X_k = m + k_n s");
	mg_check_rel(low.characteristic, 3.0 - kn * sd, 1e-15, "X_k = m - k_n s, a lower bound");
	struct mg_stat two;
	mg_stat_of(x, 2, false, &two);
	mg_check(two.n == 2 && isnan(two.characteristic) && two.worst == 2.0 &&
	             fabs(two.sd - sqrt(0.5)) < 1e-15,
	         "n = 2: a sd, the largest, no characteristic value");
}

int main(void)
{
	table_d1_rounding();
	small_sample();
	against_scipy();
	return mg_check_done();
}
