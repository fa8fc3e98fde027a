/*
 * The default scene (flux-gap) completes all 12 spans at every speed from
 * 100 to 700 km/h in steps of 10 km/h, with and without the settlement
 * (suite 'slow': 122 whole runs), and never comes closer to the rail than
 * a third of h0.
 */
#include "harness.h"
#include "mg.h"
#include "scene_io.h"
#include "yau2009.h"

#include <math.h>
#include <stdio.h>

int main(void)
{
	struct mg_scene base = mg_test_scene("scenes/default.scene");
	for (int settled = 1; settled >= 0; settled--) {
		int done = 0, runs = 0;
		double worst_gap = INFINITY, worst_speed = 0.0;
		for (int i = 0; i < MG_Y09_SPEEDS; i++) { /* the paper's grid (yau2009.h) */
			int kmh = mg_y09_kmh(i);
			struct mg_scene s = base;
			mg_y09_case(&s, settled ? MG_Y09_SETTLED : MG_Y09_FLAT, i);
			enum mg_status st;
			struct mg_sim *sim = mg_sim_create(&s, &st);
			while ((st = mg_sim_step(sim)) == MG_OK)
				for (int k = 0; k < s.vehicle.n_magnets; k++)
					if (mg_sim_frame(sim)->gap[k] < worst_gap) {
						worst_gap = mg_sim_frame(sim)->gap[k];
						worst_speed = kmh;
					}
			runs++;
			done += st == MG_DONE;
			if (st != MG_DONE)
				printf("#   %d km/h: %s at t = %.3f s\n", kmh, mg_status_str(st),
				       mg_sim_event(sim)->t);
			mg_sim_destroy(sim);
		}
		mg_check(done == runs && worst_gap > base.vehicle.gap / 3.0,
		         "%s settlement: %d of %d speeds complete; smallest gap %.2f mm at %g km/h",
		         settled ? "with" : "without", done, runs, worst_gap * 1e3, worst_speed);
	}
	return mg_check_done();
}
