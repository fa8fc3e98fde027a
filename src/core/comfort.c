/*
 * Ride comfort of the car body: ISO 2631-1 W_k weighted r.m.s. and
 * Sperling's ride index W_z (see comfort.h).
 *
 * W_k (ISO 2631-1:1997 Annex A; parameters as tabulated in ISO 8041,
 * Table 3.1 of the Larson Davis HVM200 manual, which also gives the
 * reference design "butter + bilinear" that this follows):
 *   band limiting  H_h = s^2 / (s^2 + w1 s/Q1 + w1^2),  f1 = 0.4 Hz, Q1 = 1/sqrt 2
 *                  H_l = w2^2 / (s^2 + w2 s/Q2 + w2^2), f2 = 100 Hz, Q2 = 1/sqrt 2
 *   a-v transition H_t = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2),
 *                  f3 = f4 = 12.5 Hz, Q4 = 0.63
 *   upward step    H_s = (s^2 + w5 s/Q5 + w5^2) / (s^2 + w6 s/Q6 + w6^2),
 *                  f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91
 *   gain K = 1.  (H_s -> (f5/f6)^2 = 0.50 below the step and 1 above it,
 *   which is why |W_k| is about 0.48 at 1 Hz and about 1.05 at 6.3 Hz.)
 *
 * Each section becomes a biquad by the bilinear transform pre-warped at
 * its own characteristic frequency w0 (s = K (1 - 1/z)/(1 + 1/z) with
 * K = w0 / tan(w0 dt/2)), so each section's response is exact at w0 and
 * the frequency axis is otherwise warped by tan(w dt/2)/tan(w0 dt/2):
 * a relative frequency error ~ (pi dt)^2 (f^2 - f0^2)/3, 2 % at 80 Hz
 * for dt = 1 ms.
 *
 * Sperling's ride index W_z (Sperling and Betzhold, "Beitrag zur
 * Beurteilung des Fahrkomforts in Schienenfahrzeugen", Glasers Annalen 80
 * (1956) 314-320; restated in Garg and Dukkipati, "Dynamics of Railway
 * Vehicle Systems", Academic Press 1984): for one harmonic of
 * amplitude a (cm/s^2) at f (Hz)
 *   W_z = 0.896 (a^3 F(f) / f)^(1/10),
 * with Sperling's vertical frequency-correction factor F(f) = 0.325 f^2
 * (0.5-5.9 Hz), 400/f^2 (5.9-20 Hz), 1 (above).  The continuous weighting
 *   B(f) = 0.588 sqrt((1.911 f^2 + (0.25 f^2)^2) /
 *                     ((1 - 0.277 f^2)^2 + (1.563 f - 0.0368 f^3)^2))
 * is the fit of that factor which already holds the 0.896 and the 1/f:
 * B(f)^3 = 0.896^10 F(f) / f to within 8 % (1.08, 1.05, 0.99, 1.00 at 1, 2,
 * 5 and 8 Hz; W_z moves by a tenth of that), so with B the index is
 *   W_z = (a B(f))^0.3,  and over harmonics W_z = (sum W_zi^10)^(1/10).
 * This is what janiex/SimulinkMatlab Matlab/sperling.m computes as
 * (integral of 2 P(f) B(f)^2 df)^(1/6.67) for a one-sided PSD P.  (An
 * earlier version here wrote 0.896 ((a B)^3 / f)^(1/10), which applies the
 * 0.896 and the 1/f twice and read 10-30 % low.)  Copies of B differ in
 * the last digit: some print 0.2777 for 0.277 (B changes by at most
 * 0.28 %, near 1.9 Hz), sperling.m has 0.737/1.25 = 0.5896 for 0.588
 * (0.27 %); W_z goes as B^0.3, so either moves it by under 0.1 %.
 */
#include "comfort.h"
#include "mg.h"

#include <assert.h>
#include <fftw3.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>

static const double pi = 3.14159265358979323846;

/* ISO 2631-1 Annex A, W_k */
static const double WK_F1 = 0.4, WK_F2 = 100.0, WK_F3 = 12.5, WK_F4 = 12.5, WK_F5 = 2.37,
                    WK_F6 = 3.35; /* Hz */
static const double WK_Q4 = 0.63, WK_Q5 = 0.91, WK_Q6 = 0.91;
#define WK_Q12 0.70710678118654752440 /* 1/sqrt 2: Butterworth */

/* The 100 Hz low-pass is at or above Nyquist for dt >= 5 ms, where the
 * pre-warped bilinear transform is undefined (tan(pi/2)): its corner is
 * clamped to 0.45/dt (0.9 Nyquist) whenever that is lower, i.e. for
 * dt > 4.5 ms.  At dt = 5 ms it sits at 90 Hz, which changes |W_k| by
 * under 0.1 % below 25 Hz; the record holds nothing above 100 Hz anyway. */
static const double NYQUIST_FRACTION = 0.45;

/* Sperling's band, the range it is usually evaluated over (sperling.m sums
 * 0.49..30 Hz): below 0.5 Hz a short run holds few periods and B(f) -> 0
 * as f; above 30 Hz B(f) is down to 0.14 and still falling. */
static const double SPERLING_F_MIN = 0.5, SPERLING_F_MAX = 30.0; /* Hz */

/* ---- analytic weightings ---- */

/* |w0^2 - w^2 + i w w0/Q| */
static double resonance(double w, double w0, double q)
{
	return hypot(w0 * w0 - w * w, w * w0 / q);
}

double mg_wk_magnitude(double f)
{
	double w = 2.0 * pi * f;
	double w1 = 2.0 * pi * WK_F1, w2 = 2.0 * pi * WK_F2, w3 = 2.0 * pi * WK_F3;
	double w4 = 2.0 * pi * WK_F4, w5 = 2.0 * pi * WK_F5, w6 = 2.0 * pi * WK_F6;
	double high = w * w / resonance(w, w1, WK_Q12);
	double low = w2 * w2 / resonance(w, w2, WK_Q12);
	double transition = hypot(1.0, w / w3) * w4 * w4 / resonance(w, w4, WK_Q4);
	double step = resonance(w, w5, WK_Q5) / resonance(w, w6, WK_Q6);
	return high * low * transition * step;
}

double mg_sperling_weight(double f)
{
	double f2 = f * f;
	double num = 1.911 * f2 + (0.25 * f2) * (0.25 * f2);
	double d1 = 1.0 - 0.277 * f2, d2 = 1.563 * f - 0.0368 * f2 * f;
	return 0.588 * sqrt(num / (d1 * d1 + d2 * d2));
}

/* ---- discrete W_k ---- */

/* (B2 s^2 + B1 s + B0) / (A2 s^2 + A1 s + A0), bilinear pre-warped at w0 (rad/s) */
static struct mg_biquad bilinear(double B2, double B1, double B0, double A2, double A1, double A0,
                                 double w0, double dt)
{
	double K = w0 / tan(0.5 * w0 * dt), K2 = K * K;
	double a0 = A2 * K2 + A1 * K + A0;
	struct mg_biquad q = {
	    .b0 = (B2 * K2 + B1 * K + B0) / a0,
	    .b1 = 2.0 * (B0 - B2 * K2) / a0,
	    .b2 = (B2 * K2 - B1 * K + B0) / a0,
	    .a1 = 2.0 * (A0 - A2 * K2) / a0,
	    .a2 = (A2 * K2 - A1 * K + A0) / a0,
	};
	return q;
}

void mg_wk_filter_init(struct mg_wk_filter *w, double dt)
{
	assert(dt > 0.0);
	double f2 = fmin(WK_F2, NYQUIST_FRACTION / dt);
	double w1 = 2.0 * pi * WK_F1, w2 = 2.0 * pi * f2, w3 = 2.0 * pi * WK_F3;
	double w4 = 2.0 * pi * WK_F4, w5 = 2.0 * pi * WK_F5, w6 = 2.0 * pi * WK_F6;
	w->dt = dt;
	w->f2_applied = f2;
	w->section[0] = bilinear(1.0, 0.0, 0.0, 1.0, w1 / WK_Q12, w1 * w1, w1, dt);
	w->section[1] = bilinear(0.0, 0.0, w2 * w2, 1.0, w2 / WK_Q12, w2 * w2, w2, dt);
	/* H_t times w4^2 / w4^2, so that A2 = 1 like the others */
	w->section[2] = bilinear(0.0, w4 * w4 / w3, w4 * w4, 1.0, w4 / WK_Q4, w4 * w4, w4, dt);
	/* the step lies between f5 and f6: warp at their geometric mean */
	w->section[3] =
	    bilinear(1.0, w5 / WK_Q5, w5 * w5, 1.0, w6 / WK_Q6, w6 * w6, sqrt(w5 * w6), dt);
}

double mg_wk_filter_step(struct mg_wk_filter *w, double a)
{
	double x = a;
	for (int i = 0; i < 4; i++) {
		struct mg_biquad *q = &w->section[i];
		double y = q->b0 * x + q->z1;
		q->z1 = q->b1 * x - q->a1 * y + q->z2;
		q->z2 = q->b2 * x - q->a2 * y;
		x = y;
	}
	return x;
}

double mg_wk_filter_gain(const struct mg_wk_filter *w, double f)
{
	double th = 2.0 * pi * f * w->dt;
	double c1 = cos(th), s1 = sin(th), c2 = cos(2.0 * th), s2 = sin(2.0 * th);
	double g = 1.0;
	for (int i = 0; i < 4; i++) {
		const struct mg_biquad *q = &w->section[i];
		double num = hypot(q->b0 + q->b1 * c1 + q->b2 * c2, q->b1 * s1 + q->b2 * s2);
		double den = hypot(1.0 + q->a1 * c1 + q->a2 * c2, q->a1 * s1 + q->a2 * s2);
		g *= num / den;
	}
	return g;
}

/* ---- one run ---- */

/*
 * W_z needs 0.5..30 Hz only, so the record keeps one sample per block of
 * `every` steps, the block's mean, at about MG_COMFORT_RECORD_DT (docs/model.md
 * M-9.3).  The block mean is a low-pass of gain sinc(pi f T_b): 0.9985 at
 * 30 Hz for 1 ms blocks, which moves W_z (~ a^0.3) by < 0.05 %.  A run at
 * dt = 1 us thus keeps 1/1000 of its steps, not 24 bytes per step.
 */
#define MG_COMFORT_RECORD_DT 1e-3 /* s */

struct mg_comfort {
	double dt;       /* step of add() (s) */
	int every;       /* steps per record sample */
	int max_records; /* capacity of record[] */
	int max_samples; /* samples add() takes */
	int n;           /* samples added */
	int n_rec;       /* record samples kept */
	int in_block;    /* samples summed into block[] */
	double block[MG_COMFORT_POINTS];
	struct mg_wk_filter wk[MG_COMFORT_POINTS];
	double wk_sumsq[MG_COMFORT_POINTS]; /* sum of a_Wk^2 (m^2/s^4) */
	double *record; /* n_rec x MG_COMFORT_POINTS, sample-major, block means (m/s^2) */
};

struct mg_comfort *mg_comfort_create(double dt, int max_samples)
{
	assert(dt > 0.0 && max_samples > 0);
	struct mg_comfort *c = calloc(1, sizeof *c);
	if (!c)
		return NULL;
	double every = floor(MG_COMFORT_RECORD_DT / dt * (1.0 + 1e-9));
	c->every = every < 1.0 ? 1 : every > max_samples ? max_samples : (int)every;
	c->max_records = max_samples / c->every + 1;
	c->record = malloc((size_t)c->max_records * MG_COMFORT_POINTS * sizeof *c->record);
	if (!c->record) {
		free(c);
		return NULL;
	}
	c->dt = dt;
	c->max_samples = max_samples;
	for (int p = 0; p < MG_COMFORT_POINTS; p++)
		mg_wk_filter_init(&c->wk[p], dt);
	return c;
}

void mg_comfort_destroy(struct mg_comfort *c)
{
	if (!c)
		return;
	free(c->record);
	free(c);
}

void mg_comfort_add(struct mg_comfort *c, const double a[MG_COMFORT_POINTS])
{
	assert(c->n < c->max_samples);
	if (c->n >= c->max_samples)
		return;
	for (int p = 0; p < MG_COMFORT_POINTS; p++) {
		double aw = mg_wk_filter_step(&c->wk[p], a[p]);
		c->wk_sumsq[p] += aw * aw;
		c->block[p] += a[p];
	}
	c->n++;
	if (++c->in_block < c->every)
		return;
	assert(c->n_rec < c->max_records);
	double *row = c->record + (size_t)c->n_rec++ * MG_COMFORT_POINTS;
	for (int p = 0; p < MG_COMFORT_POINTS; p++)
		row[p] = c->block[p] / c->every;
	c->in_block = 0;
	for (int p = 0; p < MG_COMFORT_POINTS; p++)
		c->block[p] = 0.0;
}

/*
 * Sperling from the record, spectrally.  Sperling's formula is stated per
 * harmonic, so the record is resolved by its one-sided DFT: at f_k = k/T
 * (T = n dt) the amplitude is a_k = 2 |X_k| / n, exact for a tone that fits
 * a whole number of periods in the record (no window: a window would spread
 * such a tone over several lines).  The DFT is FFTW's real-to-complex
 * transform of the record's own length n (any n, O(n log n); no zero
 * padding, which would move the lines off k/T); only the lines in 0.5..30
 * Hz are kept.
 *
 * The harmonics of the formula are taken as 0.5 Hz bands: a band's
 * amplitude is that of its energy, a_b = sqrt(sum_k a_k^2), at its
 * energy-weighted frequency.  A tone keeps its exact amplitude and
 * frequency; a broadband response no longer depends on the record length
 * (summed line by line, W_z would fall as T^-0.05, since a line's share of
 * a continuous spectrum falls as 1/T): runs of different speeds compare.
 *   W_z^10 = sum_b W_zb^10 = sum_b (a_b B(f_b))^3.
 */
#define SPERLING_BAND 0.5 /* Hz */
/* (30 - 0.5) / 0.5 + 1 bands from 0.5 Hz, and one each side for the lines whose bins only
 * reach into the range (line_share): a band of their own, not merged into the edge's */
#define SPERLING_BANDS 62

/* FFTW's planner is not thread-safe (its executor is): sweeps plan from many threads. */
static pthread_mutex_t planner = PTHREAD_MUTEX_INITIALIZER;

/*
 * The share of line k (f = k/T) inside Sperling's range (M-9.3c): the line stands for the
 * bin [f - 1/(2T), f + 1/(2T)] of the record's spectrum, and counts by the part of its bin
 * inside 0.5..30 Hz.  A hard cut at 0.5 Hz made W_z jump when a run's record length T
 * crossed 1/(0.5 Hz) = 2 s and its first line crossed the cut (11 % in 1 km/h); by the bin
 * it moves continuously with T, and a line whose whole bin is inside counts whole.
 */
static double line_share(long k, double T)
{
	double lo = k + 0.5 - SPERLING_F_MIN * T, hi = SPERLING_F_MAX * T - (k - 0.5);
	lo = lo < 0.0 ? 0.0 : lo > 1.0 ? 1.0 : lo;
	hi = hi < 0.0 ? 0.0 : hi > 1.0 ? 1.0 : hi;
	return lo * hi;
}

/* The bands' energy and first moment of one point's record (n samples, stride 3). */
static void bands_of(const double *x, int n, double T, double *in, fftw_complex *out,
                     fftw_plan plan, long k_lo, long k_hi, double energy[SPERLING_BANDS],
                     double moment[SPERLING_BANDS])
{
	for (int i = 0; i < n; i++)
		in[i] = x[(size_t)i * MG_COMFORT_POINTS];
	fftw_execute_dft_r2c(plan, in, out);
	for (long k = k_lo; k <= k_hi; k++) {
		double f = (double)k / T, w = line_share(k, T);
		int band = f < SPERLING_F_MIN ? 0
		           : f > SPERLING_F_MAX
		               ? SPERLING_BANDS - 1
		               : 1 + (int)floor((f - SPERLING_F_MIN) / SPERLING_BAND + 1e-9);
		band =
		    band >= SPERLING_BANDS - 1 && f <= SPERLING_F_MAX ? SPERLING_BANDS - 2 : band;
		double x2 = out[k][0] * out[k][0] + out[k][1] * out[k][1];
		double a2 = 4.0 * x2 / ((double)n * n) * 1e4; /* a_k^2, (cm/s^2)^2 */
		energy[band] += w * a2;
		moment[band] += w * a2 * f;
	}
}

static bool sperling(const struct mg_comfort *c, double out[MG_COMFORT_POINTS],
                     const struct mg_cancel *cancel)
{
	int n = c->n_rec; /* a last, partial block is left out */
	double T = n * c->every * c->dt;
	double energy[MG_COMFORT_POINTS][SPERLING_BANDS] = {{0.0}};
	double moment[MG_COMFORT_POINTS][SPERLING_BANDS] = {{0.0}};
	/* k/T in [f_min, f_max] and below Nyquist; the nudge keeps an exact k at the ends */
	/* every line whose bin reaches into 0.5..30 Hz (line_share) */
	long k_lo = (long)ceil(SPERLING_F_MIN * T - 0.5);
	long k_hi = (long)floor(SPERLING_F_MAX * T + 0.5);
	if (k_lo < 1)
		k_lo = 1;
	if (k_hi > (n - 1) / 2)
		k_hi = (n - 1) / 2;
	if (k_hi >= k_lo) {
		double *in = fftw_alloc_real((size_t)n);
		fftw_complex *spec = fftw_alloc_complex((size_t)n / 2 + 1);
		fftw_plan plan = NULL;
		if (in && spec) {
			pthread_mutex_lock(&planner);
			plan = fftw_plan_dft_r2c_1d(n, in, spec, FFTW_ESTIMATE);
			pthread_mutex_unlock(&planner);
		}
		bool ok = plan != NULL;
		for (int p = 0; ok && p < MG_COMFORT_POINTS; p++) {
			if (mg_cancel_asked(cancel, (double)p / MG_COMFORT_POINTS)) {
				ok = false;
				break;
			}
			bands_of(c->record + p, n, T, in, spec, plan, k_lo, k_hi, energy[p],
			         moment[p]);
		}
		pthread_mutex_lock(&planner);
		if (plan)
			fftw_destroy_plan(plan);
		pthread_mutex_unlock(&planner);
		fftw_free(in);
		fftw_free(spec);
		if (!ok)
			return false;
	}
	for (int p = 0; p < MG_COMFORT_POINTS; p++) {
		double sum = 0.0;
		for (int b = 0; b < SPERLING_BANDS; b++) {
			if (energy[p][b] <= 0.0)
				continue;
			double f = moment[p][b] / energy[p][b];
			double w = sqrt(energy[p][b]) * mg_sperling_weight(f);
			sum += w * w * w;
		}
		out[p] = pow(sum, 0.1);
	}
	return true;
}

void mg_comfort_result(const struct mg_comfort *c, struct mg_comfort_result *out)
{
	mg_comfort_result_cancellable(c, out, NULL);
}

bool mg_comfort_result_cancellable(const struct mg_comfort *c, struct mg_comfort_result *out,
                                   const struct mg_cancel *cancel)
{
	*out = (struct mg_comfort_result){.samples = c->n};
	if (c->n == 0)
		return true;
	for (int p = 0; p < MG_COMFORT_POINTS; p++)
		out->wk_rms[p] = sqrt(c->wk_sumsq[p] / c->n);
	if (!sperling(c, out->sperling, cancel)) {
		*out = (struct mg_comfort_result){0};
		return false;
	}
	return true;
}
