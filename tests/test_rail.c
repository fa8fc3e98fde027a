/*
 * Rail irregularity (docs/model.md sec. 4):
 *  - the synthesised profile's variance over a long rail matches the
 *    integral of Eq. 27's PSD over the band, computed here independently by
 *    Simpson's rule, within 2 % (the sample of 100 km has about 1 % scatter
 *    from the beat of neighbouring waves, 1/(dW x) for dW ~ 1e-3 rad/m);
 *  - the same seed gives the same rail bit for bit, another seed another;
 *  - r = r' = 0 at the first support, 0 before it (t = 0 is a rest state);
 *  - the tabulated slope is the derivative of the tabulated profile.
 */
#include "harness.h"
#include "mg.h"

#include <math.h>
#include <stdio.h>

static double psd(const struct mg_irregularity *irr, double w)
{
	double wc2 = irr->omega_c * irr->omega_c, wr2 = irr->omega_r * irr->omega_r;
	return irr->a_v * wc2 / ((w * w + wr2) * (w * w + wc2));
}

/* Simpson's rule in ln(W), 20000 panels. */
static double psd_integral_simpson(const struct mg_irregularity *irr, double a, double b)
{
	int n = 20000;
	double la = log(a), lb = log(b), h = (lb - la) / n, sum = 0.0;
	for (int i = 0; i <= n; i++) {
		double w = exp(la + i * h), f = psd(irr, w) * w; /* dW = W d(ln W) */
		sum += f * (i == 0 || i == n ? 1.0 : i % 2 ? 4.0 : 2.0);
	}
	return sum * h / 3.0;
}

int main(void)
{
	struct mg_scene sc = mg_scene_default();
	struct mg_irregularity irr = sc.irregularity;
	double band = psd_integral_simpson(&irr, 2 * MG_PI / irr.wavelength_max,
	                                   2 * MG_PI / irr.wavelength_min);
	mg_check_rel(mg_rail_band_variance(&irr), band, 1e-6,
	             "closed-form band variance vs Simpson (m^2)");

	/* sample variance over 100 km, sampled every 0.1 m past the taper */
	double X = 1e5;
	struct mg_rail *rail = mg_rail_create(&irr, -1.0, X);
	double sum = 0.0, sum2 = 0.0;
	long n = 0;
	for (double x = irr.taper; x < X; x += 0.1) {
		double r, rx;
		mg_rail_eval(rail, x, &r, &rx);
		sum += r;
		sum2 += r * r;
		n++;
	}
	double mean = sum / n, var = sum2 / n - mean * mean;
	mg_check_rel(var, band, 0.02, "sample variance over 100 km vs PSD integral (m^2)");
	printf("   rms %.3f mm over the band %g..%g m\n", 1e3 * sqrt(var), irr.wavelength_min,
	       irr.wavelength_max);

	/* determinism */
	struct mg_rail *again = mg_rail_create(&irr, -1.0, X);
	bool same = true;
	for (double x = 0.0; x < 1000.0; x += 0.37) {
		double r1, r2, s1, s2;
		mg_rail_eval(rail, x, &r1, &s1);
		mg_rail_eval(again, x, &r2, &s2);
		same = same && r1 == r2 && s1 == s2;
	}
	mg_check(same, "same seed, same rail, bit for bit");
	mg_rail_destroy(again);
	struct mg_irregularity other = irr;
	other.seed = irr.seed + 1;
	again = mg_rail_create(&other, -1.0, 1000.0);
	double diff = 0.0;
	for (double x = 10.0; x < 1000.0; x += 0.37) {
		double r1, r2, s;
		mg_rail_eval(rail, x, &r1, &s);
		mg_rail_eval(again, x, &r2, &s);
		diff = fmax(diff, fabs(r1 - r2));
	}
	mg_check(diff > 1e-4, "another seed, another rail (largest difference %.3g mm)", diff * 1e3);
	mg_rail_destroy(again);

	/* rest at the first support */
	double r0, r0x, rm, rmx;
	mg_rail_eval(rail, 0.0, &r0, &r0x);
	mg_rail_eval(rail, -0.5, &rm, &rmx);
	mg_check(r0 == 0.0 && r0x == 0.0 && rm == 0.0 && rmx == 0.0,
	         "r = dr/dx = 0 at and before the first support");

	/* slope is the derivative of the profile (central differences, h = 1 mm) */
	double worst = 0.0, scale = 0.0;
	for (double x = 7.0; x < 300.0; x += 1.3) {
		double rp, rn, r, rx, s;
		mg_rail_eval(rail, x + 1e-3, &rp, &s);
		mg_rail_eval(rail, x - 1e-3, &rn, &s);
		mg_rail_eval(rail, x, &r, &rx);
		worst = fmax(worst, fabs((rp - rn) / 2e-3 - rx));
		scale = fmax(scale, fabs(rx));
	}
	mg_check(worst <= 1e-3 * scale, "dr/dx matches the profile's central difference (%.2e)",
	         worst / scale);
	mg_rail_destroy(rail);

	/* the rail reaches the car's front at any t_end: at the auto t_end the
	 * front is at N L + l; an explicit t_end = 6 s takes it to v t_end */
	struct mg_scene far = mg_scene_default();
	far.run.t_end = 6.0;
	struct mg_rail *long_rail = mg_rail_for_scene(&far);
	double front = far.run.speed * far.run.t_end, lo = 0.0, hi = 0.0;
	for (double x = front - 5.0; x <= front; x += 0.01) {
		double r, rx;
		mg_rail_eval(long_rail, x, &r, &rx);
		lo = fmin(lo, r);
		hi = fmax(hi, r);
	}
	mg_check(hi - lo > 1e-4,
	         "t_end = 6 s: the profile runs on to the front at %.0f m (range %.2f mm over "
	         "its last 5 m)",
	         front, 1e3 * (hi - lo));
	struct mg_scene auto_end = mg_scene_default();
	struct mg_rail *short_rail = mg_rail_for_scene(&auto_end);
	mg_check(mg_rail_fits(long_rail, &auto_end) && !mg_rail_fits(short_rail, &far),
	         "the longer table serves the auto t_end too, the auto one not t_end = 6 s");
	mg_rail_destroy(short_rail);
	mg_rail_destroy(long_rail);
	return mg_check_done();
}
