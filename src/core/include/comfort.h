/*
 * Ride comfort of the car body from its vertical acceleration history:
 *  - the ISO 2631-1:1997 weighted r.m.s. acceleration a_w with the
 *    frequency weighting W_k (vertical, seated; Annex A), by a cascade of
 *    four biquads that runs beside the time loop;
 *  - Sperling's ride index W_z for vertical vibration, from the spectrum
 *    of the stored record once the run is over.
 * All quantities are SI (accelerations in m/s^2, frequencies in Hz,
 * times in s); W_z is dimensionless.  The module never prints.
 */
#ifndef MG_COMFORT_H
#define MG_COMFORT_H

#include <stdbool.h>

/* Where on the car body the vertical acceleration is taken. */
enum { MG_COMFORT_MID, MG_COMFORT_FRONT, MG_COMFORT_REAR, MG_COMFORT_POINTS };

/* ---- the W_k weighting on its own ---- */

/** |W_k(f)| of ISO 2631-1 Annex A (band limiting x H_t x H_s), f in Hz (> 0); 1 = unweighted. */
double mg_wk_magnitude(double f);

/* One second-order section, direct form II transposed. */
struct mg_biquad {
	double b0, b1, b2, a1, a2; /* normalised so that a0 = 1 */
	double z1, z2;             /* state */
};

/* W_k as a discrete filter: high-pass, low-pass, H_t, H_s in cascade. */
struct mg_wk_filter {
	struct mg_biquad section[4];
	double dt;         /* sample interval (s) */
	double f2_applied; /* low-pass corner actually used (Hz): 100, or 0.45/dt if lower */
};

/**
 * Designs W_k for sample interval dt (s, 1e-4..5e-3 intended; any dt > 0
 * gives a stable filter) and zeroes its state.  Caller-owned; no finish.
 */
void mg_wk_filter_init(struct mg_wk_filter *w, double dt);
/** Feeds one unweighted sample a (m/s^2); returns the weighted sample (m/s^2). */
double mg_wk_filter_step(struct mg_wk_filter *w, double a);
/** |H(e^{i 2 pi f dt})| of the designed discrete filter at f (Hz); compare mg_wk_magnitude(). */
double mg_wk_filter_gain(const struct mg_wk_filter *w, double f);

/* ---- Sperling's weighting on its own ---- */

/** Sperling's vertical weighting B(f), f in Hz (> 0); dimensionless. */
double mg_sperling_weight(double f);

/* ---- the comfort of one run ---- */

struct mg_comfort; /* opaque */

/**
 * dt: sample interval (s, > 0); max_samples: how many samples add() may
 * take (> 0).  The record for W_z keeps block means at about 1 ms (every
 * sample when dt >= 1 ms): 3 doubles per record sample, about
 * 24 max_samples max(dt, 1 ms)/1 ms bytes.  Returns NULL on allocation
 * failure.  Free with mg_comfort_destroy().
 */
struct mg_comfort *mg_comfort_create(double dt, int max_samples);
/** Frees c; NULL does nothing. */
void mg_comfort_destroy(struct mg_comfort *c);

/**
 * One sample of the car-body vertical acceleration at its midpoint and at
 * the front and rear ends (m/s^2), indexed by MG_COMFORT_*.  Allocation
 * free, O(1): it filters for W_k and stores the sample for W_z.  More than
 * max_samples calls is a programmer error (assert); with NDEBUG the extra
 * samples are dropped, so both measures describe the first max_samples.
 */
void mg_comfort_add(struct mg_comfort *c, const double a[MG_COMFORT_POINTS]);

struct mg_comfort_result {
	double wk_rms[MG_COMFORT_POINTS];   /* a_w = sqrt(mean(a_Wk^2)) over the run (m/s^2) */
	double sperling[MG_COMFORT_POINTS]; /* W_z, 1 */
	int samples;                        /* samples the measures are taken over */
};

/**
 * The measures over every sample added so far (0 for all when there is
 * none).  W_z costs one DFT bin per 1/T Hz in 0.5..30 Hz over the whole
 * record T (about 30 T^2/T_b operations for record step T_b); c is not
 * changed.  W_z groups the spectral lines into 0.5 Hz bands, so for a
 * broadband response it does not drift with the record length.
 */
void mg_comfort_result(const struct mg_comfort *c, struct mg_comfort_result *out);

struct mg_cancel; /* mg.h */
/**
 * mg_comfort_result() that asks cancel (may be NULL) between groups of
 * DFT lines (W_z of an hour's record is minutes of work): false, with out
 * zeroed, if it said stop.
 */
bool mg_comfort_result_cancellable(const struct mg_comfort *c, struct mg_comfort_result *out,
                                   const struct mg_cancel *cancel);

#endif
