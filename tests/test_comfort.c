/*
 * Ride comfort (src/core/comfort.c) against closed forms:
 *  - the analytic |W_k| against the ISO 2631-1:1997 Table 3 values;
 *  - pure tones through the discrete W_k filter: after the transient the
 *    weighted r.m.s. is A/sqrt 2 |H(e^{i w dt})| of the designed biquads
 *    to round-off, and A/sqrt 2 |W_k(f)| within the bilinear transform's
 *    frequency warping (tolerance below);
 *  - Sperling's W_z of whole-period tones, alone and in pairs, against
 *    0.896 ((A_cm B(f))^3 / f)^(1/10) and the 10th-power sum;
 *  - the run object's book-keeping (three points kept apart, empty run).
 */
#include "comfort.h"
#include "harness.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

static const double PI = 3.14159265358979323846;

/*
 * ISO 2631-1:1997 Table 3, W_k in thousandths at the one-third-octave
 * band centres f = 10^(n/10) Hz, as copied into the WK_TABLE of a public
 * ISO 2631-1 weighting module ("ISO 2631-1 frequency weighting utilities",
 * found through the stored code index; the standard itself was not
 * reachable).  The table is |W_k| at the exact centres (at the nominal
 * 16 Hz the analytic value is 0.769, at 15.85 Hz it is 0.774 as tabulated),
 * rounded to three decimals: tolerance half a unit, 0.0005.
 */
static const struct {
	int n;        /* band number: f = 10^(n/10) Hz */
	double value; /* |W_k| */
} wk_table[] = {
    {-3, 0.419}, {-2, 0.459}, {-1, 0.477}, {0, 0.482},  {1, 0.485},  {2, 0.493},
    {3, 0.531},  {4, 0.633},  {5, 0.807},  {6, 0.965},  {7, 1.039},  {8, 1.054},
    {9, 1.037},  {10, 0.988}, {11, 0.899}, {12, 0.774}, {13, 0.637}, {14, 0.510},
    {15, 0.403}, {16, 0.316}, {17, 0.245}, {18, 0.186}, {19, 0.134},
};

static void check_table(void)
{
	for (size_t i = 0; i < sizeof wk_table / sizeof wk_table[0]; i++) {
		double f = pow(10.0, wk_table[i].n / 10.0);
		char what[64];
		snprintf(what, sizeof what, "|W_k(%.3g Hz)| vs ISO 2631-1 Table 3", f);
		mg_check_abs(mg_wk_magnitude(f), wk_table[i].value, 5e-4, what);
	}
}

/*
 * Tolerance for |discrete| vs |analytic|.  Pre-warped at f0, a section's
 * bilinear response at f is its analytic response at
 * f' = f0 tan(pi f dt) / tan(pi f0 dt), a relative frequency shift of
 * (pi dt)^2 (f^2 - f0^2)/3 to first order; its magnitude moves by that
 * times the section's log-slope d ln|H|/d ln f.  Above 12.5 Hz H_t falls
 * with slope -1 and the low-pass (warped at 100 Hz, shift of the other
 * sign) starts to fall, so the expected error is about
 * -(pi f dt)^2/3 (2.0 % at 80 Hz, 1 ms) less the low-pass's share
 * (+0.7 % at 80 Hz): -1.3 % at 80 Hz, -0.2 % at 31.5 Hz, < 1e-4 below
 * 5 Hz.  Allowed: 1.5 x (pi f dt)^2/3 + 1e-4.
 */
static double warp_tolerance(double f, double dt)
{
	double x = PI * f * dt;
	return 0.5 * x * x + 1e-4;
}

/* Weighted r.m.s. of A sin(2 pi f t) over `measure` s after `settle` s. */
static double tone_rms(struct mg_wk_filter *w, double A, double f, double settle, double measure)
{
	double dt = w->dt;
	long n_settle = lround(settle / dt), n_measure = lround(measure / dt);
	double sumsq = 0.0;
	for (long i = 0; i < n_settle + n_measure; i++) {
		double y = mg_wk_filter_step(w, A * sin(2.0 * PI * f * (double)i * dt));
		if (i >= n_settle)
			sumsq += y * y;
	}
	return sqrt(sumsq / (double)n_measure);
}

/*
 * The slowest pole is the 0.4 Hz high-pass's, decaying as
 * exp(-2 pi 0.4 t / (2 Q1)) = exp(-1.78 t): after 10 s the transient is
 * 2e-8 of the input, so against the designed filter's own gain the r.m.s.
 * must agree to 1e-6.  20 s of measurement hold a whole number of periods
 * of every tone below, so the mean of sin^2 is exactly 1/2.
 */
static void check_tones(double dt, const double *freqs, int n)
{
	const double A = 0.7; /* m/s^2 */
	for (int i = 0; i < n; i++) {
		double f = freqs[i];
		struct mg_wk_filter w;
		mg_wk_filter_init(&w, dt);
		double rms = tone_rms(&w, A, f, 10.0, 20.0);
		char what[96];
		snprintf(what, sizeof what, "dt %g ms, %g Hz: a_w vs designed filter's gain",
		         dt * 1e3, f);
		mg_check_rel(rms, A / sqrt(2.0) * mg_wk_filter_gain(&w, f), 1e-6, what);
		snprintf(what, sizeof what, "dt %g ms, %g Hz: a_w vs A/sqrt2 |W_k(f)|", dt * 1e3,
		         f);
		mg_check_rel(rms, A / sqrt(2.0) * mg_wk_magnitude(f), warp_tolerance(f, dt), what);
	}
}

static void check_filter(void)
{
	const double f_1ms[] = {0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0, 80.0};
	check_tones(1e-3, f_1ms, sizeof f_1ms / sizeof f_1ms[0]);
	const double f_fine[] = {1.0, 8.0, 80.0};
	check_tones(1e-4, f_fine, sizeof f_fine / sizeof f_fine[0]);
	/* 5 ms: Nyquist 100 Hz, the low-pass clamped to 0.45/dt = 90 Hz */
	const double f_coarse[] = {1.0, 4.0, 8.0, 16.0};
	check_tones(5e-3, f_coarse, sizeof f_coarse / sizeof f_coarse[0]);
	struct mg_wk_filter w;
	mg_wk_filter_init(&w, 5e-3);
	mg_check(w.f2_applied == 90.0, "dt 5 ms: low-pass corner clamped to 0.45/dt (got %g Hz)",
	         w.f2_applied);
	mg_wk_filter_init(&w, 1e-3);
	mg_check(w.f2_applied == 100.0, "dt 1 ms: low-pass corner 100 Hz (got %g Hz)",
	         w.f2_applied);
}

/* ---- Sperling ---- */

/* One harmonic with the weighting B(f): (a B(f))^0.3, a in cm/s^2 (comfort.c). */
static double sperling_tone(double A, double f)
{
	return pow(100.0 * A * mg_sperling_weight(f), 0.3);
}

/* Sperling's own vertical frequency-correction factor F(f) (Sperling and Betzhold 1956). */
static double sperling_correction(double f)
{
	return f < 5.9 ? 0.325 * f * f : f < 20.0 ? 400.0 / (f * f) : 1.0;
}

/* One harmonic by Sperling's original form 0.896 (a^3 F(f) / f)^(1/10), a in cm/s^2. */
static double sperling_original(double A, double f)
{
	double a = 100.0 * A;
	return 0.896 * pow(a * a * a * sperling_correction(f) / f, 0.1);
}

struct tone {
	double A, f, phase; /* m/s^2, Hz, rad */
};

static double signal(const struct tone *t, int n, double time)
{
	double a = 0.0;
	for (int i = 0; i < n; i++)
		a += t[i].A * sin(2.0 * PI * t[i].f * time + t[i].phase);
	return a;
}

/*
 * A 20 s record at 1 ms: every tone below has f T integer, so its
 * one-sided DFT line is exactly A and every other line is zero.  What is
 * left is Goertzel's round-off, about n eps / sin(w/2) of the amplitude
 * (1.4e-9 at 0.5 Hz, less above), which W_z ~ a^0.3 shrinks to 4e-10:
 * tolerance 1e-9.
 */
static void check_sperling(void)
{
	const double dt = 1e-3, T = 20.0;
	const int n = (int)lround(T / dt);

	/* three points at once, each its own tone */
	const struct tone mid[] = {{0.5, 1.0, 0.0}}, front[] = {{0.2, 5.5, 0.3}},
	                  rear[] = {{0.1, 10.0, 1.1}};
	const struct tone *tones[MG_COMFORT_POINTS] = {mid, front, rear};
	int counts[MG_COMFORT_POINTS] = {1, 1, 1};
	struct mg_comfort *c = mg_comfort_create(dt, n);
	struct mg_wk_filter ref[MG_COMFORT_POINTS];
	double ref_sumsq[MG_COMFORT_POINTS] = {0.0};
	for (int p = 0; p < MG_COMFORT_POINTS; p++)
		mg_wk_filter_init(&ref[p], dt);
	for (int i = 0; i < n; i++) {
		double a[MG_COMFORT_POINTS];
		for (int p = 0; p < MG_COMFORT_POINTS; p++) {
			a[p] = signal(tones[p], counts[p], i * dt);
			double y = mg_wk_filter_step(&ref[p], a[p]);
			ref_sumsq[p] += y * y;
		}
		mg_comfort_add(c, a);
	}
	struct mg_comfort_result r;
	mg_comfort_result(c, &r);
	mg_check(r.samples == n, "samples: got %d, want %d", r.samples, n);
	const char *name[] = {"mid 0.5 m/s^2 at 1 Hz", "front 0.2 m/s^2 at 5.5 Hz",
	                      "rear 0.1 m/s^2 at 10 Hz"};
	/*
	 * W_z of these tones computed by hand (python, from the formula alone:
	 * (100 A B(f))^0.3), so that a slip in the formula fails here and not
	 * only in sperling_tone() beside it; 1e-9 as above.
	 */
	const double by_hand[MG_COMFORT_POINTS] = {2.609257785, 2.306131042, 1.613788316};
	/*
	 * Sperling's original form with the correction factor F(f): B(f) is its
	 * fit, B^3 f / (0.896^10 F) = 1.080, 0.892, 0.898 at 1, 5.5, 10 Hz (and
	 * 1.048 at 2 Hz), so the two W_z differ by the tenth root of that:
	 * 0.77 %, 1.14 %, 1.07 % (0.47 %).  Tolerance 1.2 %; the old double
	 * count (0.896 f^-0.1 too much) was 10-30 % off.
	 */
	for (int p = 0; p < MG_COMFORT_POINTS; p++) {
		char what[128];
		snprintf(what, sizeof what, "W_z %s = %.6f by hand", name[p], by_hand[p]);
		mg_check_rel(r.sperling[p], by_hand[p], 1e-9, what);
		snprintf(what, sizeof what, "W_z %s vs Sperling's 0.896 (a^3 F(f)/f)^0.1 = %.4f",
		         name[p], sperling_original(tones[p][0].A, tones[p][0].f));
		mg_check_rel(r.sperling[p], sperling_original(tones[p][0].A, tones[p][0].f), 0.012,
		             what);
	}
	for (int p = 0; p < MG_COMFORT_POINTS; p++) {
		char what[96];
		snprintf(what, sizeof what, "W_z %s", name[p]);
		mg_check_rel(r.sperling[p], sperling_tone(tones[p][0].A, tones[p][0].f), 1e-9,
		             what);
		/* the run's a_w is the filter's over every sample, transient included */
		snprintf(what, sizeof what, "a_w %s = the W_k filter's over the run", name[p]);
		mg_check_rel(r.wk_rms[p], sqrt(ref_sumsq[p] / n), 1e-12, what);
	}
	mg_comfort_destroy(c);

	/* the band's lower end, a tone off the round frequencies, two tones in one signal */
	const struct tone low[] = {{0.3, 0.5, 0.0}}, odd[] = {{0.1, 12.35, 0.0}},
	                  pair[] = {{0.3, 2.0, 0.0}, {0.15, 8.0, 2.0}};
	const struct tone *tones2[MG_COMFORT_POINTS] = {low, odd, pair};
	int counts2[MG_COMFORT_POINTS] = {1, 1, 2};
	c = mg_comfort_create(dt, n);
	for (int i = 0; i < n; i++) {
		double a[MG_COMFORT_POINTS];
		for (int p = 0; p < MG_COMFORT_POINTS; p++)
			a[p] = signal(tones2[p], counts2[p], i * dt);
		mg_comfort_add(c, a);
	}
	mg_comfort_result(c, &r);
	/* a line stands for its bin f +- 1/(2T) and counts by the part of it inside 0.5..30 Hz
	 * (M-9.3c): a tone exactly at 0.5 Hz counts half its energy, a_b^2 = a^2 / 2 */
	mg_check_rel(r.sperling[MG_COMFORT_MID], sperling_tone(0.3 * sqrt(0.5), 0.5), 1e-9,
	             "W_z 0.3 m/s^2 at 0.5 Hz (the edge: half its bin, half its energy)");
	mg_check_rel(r.sperling[MG_COMFORT_FRONT], sperling_tone(0.1, 12.35), 1e-9,
	             "W_z 0.1 m/s^2 at 12.35 Hz (247 periods)");
	double w1 = sperling_tone(0.3, 2.0), w2 = sperling_tone(0.15, 8.0);
	mg_check_rel(r.sperling[MG_COMFORT_REAR], pow(pow(w1, 10.0) + pow(w2, 10.0), 0.1), 1e-9,
	             "W_z two tones (2 Hz, 8 Hz) = (W_z1^10 + W_z2^10)^(1/10)");
	mg_check_rel(w1, 2.391952319, 1e-9, "W_z of 0.3 m/s^2 at 2 Hz = 2.391952 by hand");
	mg_check_rel(w1, sperling_original(0.3, 2.0), 0.012,
	             "W_z of 0.3 m/s^2 at 2 Hz vs Sperling's original form (fit: 0.47 %)");
	mg_comfort_destroy(c);

	/*
	 * Outside 0.5..30 Hz nothing counts: what is left is round-off.  A
	 * W_z of 0.01 would take a line of about 3e-9 m/s^2 in the band, so
	 * < 0.01 says no line of the tone leaked in.
	 */
	c = mg_comfort_create(dt, n);
	for (int i = 0; i < n; i++) {
		double a[MG_COMFORT_POINTS] = {1.0 * sin(2.0 * PI * 40.0 * i * dt),
		                               1.0 * sin(2.0 * PI * 0.25 * i * dt), 0.2};
		mg_comfort_add(c, a);
	}
	mg_comfort_result(c, &r);
	mg_check(r.sperling[MG_COMFORT_MID] < 0.01, "W_z of 1 m/s^2 at 40 Hz (out of band): %.3g",
	         r.sperling[MG_COMFORT_MID]);
	mg_check(r.sperling[MG_COMFORT_FRONT] < 0.01,
	         "W_z of 1 m/s^2 at 0.25 Hz (out of band): %.3g", r.sperling[MG_COMFORT_FRONT]);
	mg_check(r.sperling[MG_COMFORT_REAR] < 0.01, "W_z of a constant 0.2 m/s^2: %.3g",
	         r.sperling[MG_COMFORT_REAR]);
	mg_comfort_destroy(c);
}

/*
 * Below 1 ms the record keeps 1 ms block means (comfort.c): a tone of
 * amplitude A at f is recorded as A sin(pi f m dt)/(m sin(pi f dt)) for
 * blocks of m samples (about sinc(pi f T_b)), so W_z ~ A^0.3 falls by that
 * factor to the 0.3 and nothing else changes (T_b = 1 ms divides the
 * tone's period count exactly).  25 Hz at dt = 0.1 ms: predicted -3.1e-4,
 * asserted to 1e-9 like the undecimated tone above.
 */
static void check_sperling_blocks(void)
{
	const double dt = 1e-4, T = 4.0, f = 25.0, A = 1.0, pi = MG_PI;
	const int n = (int)lround(T / dt);
	struct mg_comfort *c = mg_comfort_create(dt, n);
	for (int i = 0; i < n; i++) {
		double a = A * sin(2.0 * pi * f * i * dt);
		const double at[MG_COMFORT_POINTS] = {a, a, a};
		mg_comfort_add(c, at);
	}
	struct mg_comfort_result r;
	mg_comfort_result(c, &r);
	/* the mean of 10 samples dt apart: the discrete sinc (Dirichlet kernel) */
	const int m = 10;
	double sinc = sin(pi * f * m * dt) / (m * sin(pi * f * dt));
	/* the block mean of samples at t_i also shifts the phase: only |.| matters */
	char what[128];
	snprintf(what, sizeof what,
	         "W_z of a 25 Hz tone at dt = 0.1 ms from 1 ms block means (sinc^0.3 = 1 - %.2g)",
	         1.0 - pow(sinc, 0.3));
	mg_check_rel(r.sperling[MG_COMFORT_MID], sperling_tone(A * sinc, f), 1e-9, what);
	mg_check(r.samples == n, "every step counts for a_w (%d of %d)", r.samples, n);
	mg_comfort_destroy(c);
}

static void check_bookkeeping(void)
{
	struct mg_comfort *c = mg_comfort_create(1e-3, 10);
	struct mg_comfort_result r;
	mg_comfort_result(c, &r);
	mg_check(r.samples == 0 && r.wk_rms[0] == 0.0 && r.sperling[2] == 0.0,
	         "an empty run gives zeros");
#ifdef NDEBUG
	/* past max_samples is a programmer error; without asserts the extra samples are dropped */
	const double a[MG_COMFORT_POINTS] = {1.0, 2.0, 3.0};
	for (int i = 0; i < 12; i++)
		mg_comfort_add(c, a);
	mg_comfort_result(c, &r);
	mg_check(r.samples == 10, "samples past max_samples are dropped (kept %d of 12)",
	         r.samples);
#endif
	mg_comfort_destroy(c);
	mg_comfort_destroy(NULL);
}

/* W_z of uniform white noise (rms 1 m/s^2) over T seconds at dt = 1 ms. */
static double noise_wz(double T, uint64_t seed)
{
	int n = (int)lround(T / 1e-3);
	struct mg_comfort *c = mg_comfort_create(1e-3, n);
	uint64_t x = seed;
	for (int i = 0; i < n; i++) {
		double a[MG_COMFORT_POINTS];
		for (int p = 0; p < MG_COMFORT_POINTS; p++) {
			x = x * 6364136223846793005ull + 1442695040888963407ull;
			a[p] = sqrt(12.0) * ((double)(x >> 11) * 0x1.0p-53 - 0.5);
		}
		mg_comfort_add(c, a);
	}
	struct mg_comfort_result r;
	mg_comfort_result(c, &r);
	mg_comfort_destroy(c);
	return r.sperling[MG_COMFORT_MID];
}

/*
 * A broadband response: W_z must not drift with the record length (a speed
 * sweep's runs are 1.7 to 11.7 s long).  Summed line by line it would fall
 * as T^-0.05, 6.7 % from 8 s to 32 s; with 0.5 Hz bands only the estimate's
 * scatter remains (each band of 8 s holds 4 lines: about 1 % on W_z).
 */
static void check_sperling_length(void)
{
	double w8 = noise_wz(8.0, 1), w32 = noise_wz(32.0, 2);
	mg_check(
	    fabs(w32 / w8 - 1.0) < 0.02,
	    "W_z of white noise does not drift with the record: 8 s %.4f, 32 s %.4f (%+.2f %%)", w8,
	    w32, 100.0 * (w32 / w8 - 1.0));
}

/*
 * The spectrum against a direct DFT computed here in long double (twiddle
 * index k i reduced mod n, so no phase is lost), the bands and W_z summed
 * by docs/model.md sec. 9.3: records of prime, odd and power-of-two length,
 * white noise at dt = 1 ms.  The FFT's rounding is ~1e-15 relative; 1e-10
 * leaves room for the bands' sums and still catches any wrong line.
 */
static double direct_wz(const double *x, int n, double dt)
{
	/* bands: [0, 0.5) for lines whose bin reaches above 0.5 Hz, then 0.5 Hz wide from
	 * 0.5 to 30 Hz, then (30, ...) for those reaching below 30 Hz (M-9.3c) */
	double T = n * dt, energy[62] = {0}, moment[62] = {0};
	for (long k = 1; k <= (n - 1) / 2; k++) {
		double f = (double)k / T, bin_lo = f - 0.5 / T, bin_hi = f + 0.5 / T;
		double inside = fmin(bin_hi, 30.0) - fmax(bin_lo, 0.5); /* Hz of its bin in range */
		if (inside <= 0.0)
			continue;
		double share = fmin(1.0, inside * T);
		long double re = 0.0L, im = 0.0L;
		for (long i = 0; i < n; i++) {
			long double ph = 2.0L * 3.14159265358979323846264338327950288L *
			                 (long double)((k * i) % n) / (long double)n;
			re += (long double)x[i] * cosl(ph);
			im -= (long double)x[i] * sinl(ph);
		}
		double a2 =
		    share * (double)(4.0L * (re * re + im * im) / ((long double)n * n)) * 1e4;
		int b = f < 0.5 ? 0 : f > 30.0 ? 61 : 1 + (int)floor((f - 0.5) / 0.5 + 1e-9);
		b = b > 60 && f <= 30.0 ? 60 : b;
		energy[b] += a2;
		moment[b] += a2 * f;
	}
	double sum = 0.0;
	for (int b = 0; b < 62; b++)
		if (energy[b] > 0.0) {
			double w = sqrt(energy[b]) * mg_sperling_weight(moment[b] / energy[b]);
			sum += w * w * w;
		}
	return pow(sum, 0.1);
}

static void check_sperling_direct(void)
{
	const int lengths[] = {4099, 4096, 3001}; /* prime, 2^12, 3 x 1000.33: odd */
	for (size_t j = 0; j < sizeof lengths / sizeof lengths[0]; j++) {
		int n = lengths[j];
		double *x = malloc(sizeof(double) * (size_t)n);
		struct mg_comfort *c = mg_comfort_create(1e-3, n);
		uint64_t st = 77 + j;
		for (int i = 0; i < n; i++) {
			st = st * 6364136223846793005ull + 1442695040888963407ull;
			x[i] = sqrt(12.0) * ((double)(st >> 11) * 0x1.0p-53 - 0.5);
			double a[MG_COMFORT_POINTS] = {x[i], 0.5 * x[i], -x[i]};
			mg_comfort_add(c, a);
		}
		struct mg_comfort_result r;
		mg_comfort_result(c, &r);
		double want = direct_wz(x, n, 1e-3);
		double half = want * pow(0.5, 0.3); /* W_z scales as a^0.3 */
		double e0 = fabs(r.sperling[0] / want - 1.0), e1 = fabs(r.sperling[1] / half - 1.0),
		       e2 = fabs(r.sperling[2] / want - 1.0);
		mg_check(
		    e0 < 1e-10 && e1 < 1e-10 && e2 < 1e-10,
		    "W_z of a %d-sample record = the direct long-double DFT's %.12f (errors %.1e, "
		    "%.1e, %.1e)",
		    n, want, e0, e1, e2);
		mg_comfort_destroy(c);
		free(x);
	}
}

/*
 * W_z moves continuously with the record's length (M-9.3c).  A half-sine over the whole
 * record (the passage of a bowl: most of its energy in the lowest lines) plus a 3 Hz tone,
 * records of 1.980 to 2.020 s at dt = 1 ms: as T crosses 2 s the first line k = 1 crosses
 * 0.5 Hz.  With a hard cut there W_z jumped by a fifth in one step; by the lines' bins it
 * changes by less than 0.5 % a millisecond of record (the signal's own change is
 * smaller still).
 */
static void check_sperling_continuous(void)
{
	const double dt = 1e-3;
	double prev = NAN, worst = 0.0;
	int at = 0;
	for (int n = 1980; n <= 2020; n++) {
		double T = n * dt;
		struct mg_comfort *c = mg_comfort_create(dt, n);
		for (int i = 0; i < n; i++) {
			double t = i * dt,
			       a = 0.6 * sin(PI * t / T) + 0.05 * sin(2.0 * PI * 3.0 * t);
			const double x[MG_COMFORT_POINTS] = {a, a, a};
			mg_comfort_add(c, x);
		}
		struct mg_comfort_result r;
		mg_comfort_result(c, &r);
		mg_comfort_destroy(c);
		double w = r.sperling[MG_COMFORT_MID];
		if (isfinite(prev) && fabs(w - prev) / prev > worst) {
			worst = fabs(w - prev) / prev;
			at = n;
		}
		prev = w;
	}
	mg_check(worst < 5e-3,
	         "W_z continuous in the record's length across T = 2 s: largest step %.2g %% "
	         "(at n = %d)",
	         100.0 * worst, at);
}

int main(void)
{
	check_table();
	check_filter();
	check_sperling();
	check_sperling_blocks();
	check_sperling_length();
	check_sperling_direct();
	check_sperling_continuous();
	check_bookkeeping();
	return mg_check_done();
}
