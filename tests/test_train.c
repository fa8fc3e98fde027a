/*
 * Trains of cars (docs/model.md sec. 3.4), against facts derived apart from
 * the code:
 *  - three uncoupled cars far apart on a heavily damped guideway: each car,
 *    while it alone crosses, responds as a single car does (same states and
 *    peaks to 1e-9): the cars share only the guideway, whose vibration from
 *    the car before has died out (decay rate c/2m = 27/s over 3.7 s);
 *  - two coupled cars: each car body's equations of motion (M-3.1) give the
 *    forces at its ends; the coupler's on the first car's rear end and on
 *    the second's front end are equal and opposite, and equal the force the
 *    sim reports;
 *  - undamped suspension and coupler: the train's mechanical energy changes
 *    by exactly the work of the magnet forces, step by step (the average-
 *    acceleration rule's discrete energy identity), so the coupler is
 *    conservative and enters both bodies consistently.
 */
#include "harness.h"
#include "mg.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

enum { STATES = 3 + 8 }; /* body acc, frame acc, body pitch acc, then 8 gaps */

static void car_state(const struct mg_frame *f, int car, int K, double out[STATES])
{
	out[0] = f->car[car].body[2];
	out[1] = f->car[car].frame[2];
	out[2] = f->car[car].body_pitch[2];
	for (int k = 0; k < 8; k++)
		out[3 + k] = k < K ? f->gap[car * K + k] : 0.0;
}

static void test_far_apart(int continuous)
{
	struct mg_scene one = mg_test_scene("scenes/default.scene");
	one.guideway.n_spans = 4;
	one.guideway.damping = 2e5;
	one.guideway.continuous = continuous; /* 2: the girders' path (M-6.7) */
	/* v dt = 0.1 m, not exact in binary, divides the span and the cars' spacing: the
	 * magnets of every car reach each support at a step, their summed positions a
	 * rounding to either side of it, and take the span they enter (M-7.6); the
	 * single car too starts on the approach, and reaches x = 0 as the others do */
	one.run.speed = 100.0;
	one.run.dt = 1e-3;
	one.run.approach = 10.0;
	struct mg_scene three = one;
	three.train.cars = 3;
	three.train.car_gap = 575.0; /* car fronts 600 m = 6000 steps apart */
	int shift = 6000, K = one.vehicle.n_magnets;
	enum mg_status st;
	struct mg_sim *a = mg_sim_create(&one, &st);
	int n = mg_sim_derived(a)->n_steps;
	double(*ref)[STATES] = malloc(sizeof *ref * (size_t)(n + 1));
	for (int i = 0; i < n && mg_sim_step(a) <= MG_DONE; i++)
		car_state(mg_sim_frame(a), 0, K, ref[i]);
	mg_sim_destroy(a);
	struct mg_sim *b = mg_sim_create(&three, &st);
	double err[3] = {0}, size = 0.0, peak[3] = {0}, peak1 = 0.0;
	for (int i = 0; i < n; i++)
		peak1 = fmax(peak1, fabs(ref[i][0]));
	int total = mg_sim_derived(b)->n_steps;
	for (int i = 0; i < total && mg_sim_step(b) <= MG_DONE; i++)
		for (int c = 0; c < 3; c++) {
			int j = i - c * shift; /* the single car's step this one matches */
			if (j < 0 || j >= n)
				continue;
			double got[STATES];
			car_state(mg_sim_frame(b), c, K, got);
			for (int q = 0; q < STATES; q++) {
				err[c] = fmax(err[c], fabs(got[q] - ref[j][q]));
				size = fmax(size, fabs(ref[j][q]));
			}
			peak[c] = fmax(peak[c], fabs(got[0]));
		}
	mg_sim_destroy(b);
	free(ref);
	for (int c = 0; c < 3; c++)
		mg_check(
		    err[c] < 1e-9 * size && fabs(peak[c] - peak1) < 1e-9 * peak1,
		    "continuous %d: 3 uncoupled cars 575 m apart: car %d crossing alone = the "
		    "single "
		    "car, worst difference %.1e of the largest state, body peak %.6f vs %.6f m/s^2",
		    continuous, c + 1, err[c] / size, peak[c], peak1);
}

/*
 * Car 2 of an uncoupled train on a rigid guideway (guideway.modes = 0: car 1
 * leaves nothing behind) against car 1 shifted by the car spacing (l + g)/v:
 * the largest difference of their states (STATES) over the first `window`
 * seconds of car 1 and over the whole run, each over the largest state.
 */
static void entry_difference(const struct mg_scene *scene, double window, double *early,
                             double *whole, double *size)
{
	int K = scene->vehicle.n_magnets;
	double spacing = scene->vehicle.length + scene->train.car_gap;
	int shift = (int)lround(spacing / (scene->run.speed * scene->run.dt));
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(scene, &st);
	int n = mg_sim_derived(sim)->n_steps;
	double(*one)[STATES] = malloc(sizeof *one * (size_t)(n + 1));
	double(*two)[STATES] = malloc(sizeof *two * (size_t)(n + 1));
	int steps = 0;
	while (steps < n && mg_sim_step(sim) <= MG_DONE) {
		car_state(mg_sim_frame(sim), 0, K, one[steps]);
		car_state(mg_sim_frame(sim), 1, K, two[steps]);
		steps++;
	}
	mg_sim_destroy(sim);
	*early = *whole = *size = 0.0;
	for (int i = 0; i + shift < steps; i++)
		for (int q = 0; q < STATES; q++) {
			double d = fabs(two[i + shift][q] - one[i][q]);
			*whole = fmax(*whole, d);
			if ((i + 1) * scene->run.dt <= window)
				*early = fmax(*early, d);
			*size = fmax(*size, fabs(one[i][q]) * (q < 3)); /* of the accelerations */
		}
	free(one);
	free(two);
}

/* Uncoupled cars on a rigid, settled guideway, irregularity off. */
static struct mg_scene rigid_pair(double speed, double dt, double approach)
{
	struct mg_scene s = mg_test_scene("scenes/default.scene"); /* the 100 mm bowl */
	s.guideway.n_modes = 0;
	s.irregularity.enabled = false;
	s.train.cars = 2;
	s.run.speed = speed;
	s.run.dt = dt;
	s.run.approach = approach;
	s.run.tolerance = 1e-13; /* the steps' unbalance (M-7.4) 1000 times below the default */
	return s;
}

/*
 * M-2.2, M-7.6: the run starts with magnet 1 of car 1 on the first support,
 * where the bowl's first slope begins, its gap loop at rest as though on the
 * level approach; every later car reaches that support at a step and takes
 * the span it enters there.  With run.approach the first car too starts on
 * level track and reaches the support as the others do: car 2 is car 1
 * shifted, on simple spans and on girders (continuous, or of unequal spans),
 * also where v dt divides the spans and the cars' spacing and the summed
 * positions fall a rounding to either side of the supports.
 */
static void test_approach(void)
{
	double early, whole, size;
	struct mg_scene s = rigid_pair(100.0, 1e-3, 0.0); /* cars 26 m = 260 steps apart */
	entry_difference(&s, 0.5, &early, &whole, &size);
	mg_check(early > 1e-2 * size,
	         "approach 0: car 1 starts on the first span's slope, unlike car 2: a start "
	         "transient of %.3g m/s^2 (%.2g of the largest acceleration) in its first 0.5 s",
	         early, early / size);
	const char *what[] = {"simple spans", "girders of 2 spans", "unequal spans"};
	for (int c = 0; c < 3; c++) {
		for (int speed = 0; speed < 2; speed++) {
			/* 100 m/s: v dt = 0.1 m; 128 m/s: 1/8 m, exact in binary */
			s = rigid_pair(speed ? 128.0 : 100.0, speed ? 1.0 / 1024.0 : 1e-3, 10.0);
			s.guideway.continuous = c == 1 ? 2 : 1;
			if (c == 2) {
				s.guideway.span_lengths.n = s.guideway.n_spans;
				for (int j = 0; j < s.guideway.n_spans; j++)
					s.guideway.span_lengths.v[j] = j % 2 ? 25.0 : 20.0;
			}
			entry_difference(&s, 0.5, &early, &whole, &size);
			mg_check(
			    whole < 1e-9 * size,
			    "approach 10 m, %s, v dt = %g m: car 2 = car 1 shifted by (l + g)/v "
			    "over the whole run, within %.1e of the largest acceleration",
			    what[c], s.run.speed * s.run.dt, whole / size);
		}
	}

	/* the train starts at rest at x = -a and stays so on the level approach; t_end grows by a/v
	 */
	s = mg_test_scene("scenes/default.scene"); /* rough rail: it begins at the first support */
	s.run.approach = 50.0;
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&s, &st);
	const struct mg_derived *d = mg_sim_derived(sim);
	double want_end = (50.0 + 300.0 + 25.0) / s.run.speed, still = 0.0;
	bool start = mg_sim_frame(sim)->x_front == -50.0;
	for (int i = 0; i < 400 && mg_sim_step(sim) == MG_OK; i++) { /* 0.4 s: 44 m of travel */
		const struct mg_frame *f = mg_sim_frame(sim);
		still = fmax(still, fmax(fabs(f->car[0].body[2]), fabs(f->car[0].frame[2])));
		still = fmax(still, fabs(f->gap[0] - s.vehicle.gap));
	}
	mg_check(start && still == 0.0 && fabs(d->t_end - want_end) < 1e-12 * want_end,
	         "approach 50 m: the front starts at x = -50 m, the car at rest on the approach "
	         "(largest |a| or gap change %.1e in 0.4 s), t_end = (a + N L + l)/v = %.6f s",
	         still, d->t_end);
	mg_sim_destroy(sim);
}

/* Forces at the front and rear end of car c's body from its equations (M-3.1). */
static void end_forces(const struct mg_scene *s, const struct mg_frame *f, int c, double *front,
                       double *rear)
{
	const struct mg_vehicle *v = &s->vehicle;
	const struct mg_car_state *k = &f->car[c];
	double l = v->length, mv = v->body_mass * l, jv = v->body_mass * l * l * l / 12.0;
	double cs = v->susp_damping * l, ks = v->susp_stiffness * l;
	double ct = cs * l * l / 12.0, kt = ks * l * l / 12.0;
	double heave = mv * k->body[2] + cs * (k->body[1] - k->frame[1]) +
	               ks * (k->body[0] - k->frame[0]); /* = F_front + F_rear */
	double pitch = jv * k->body_pitch[2] + ct * (k->body_pitch[1] - k->frame_pitch[1]) +
	               kt * (k->body_pitch[0] - k->frame_pitch[0]); /* = l/2 (F_front - F_rear) */
	*front = 0.5 * (heave + 2.0 * pitch / l);
	*rear = 0.5 * (heave - 2.0 * pitch / l);
}

static void test_coupler_balance(void)
{
	struct mg_scene s = mg_test_scene("scenes/default.scene");
	s.guideway.n_spans = 4;
	s.train.cars = 2;
	s.train.coupler_stiffness = 2e6;
	s.train.coupler_damping = 2e4;
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&s, &st);
	double lead = 0.0, balance = 0.0, reported = 0.0, size = 0.0;
	while (mg_sim_step(sim) == MG_OK) {
		const struct mg_frame *f = mg_sim_frame(sim);
		double f1, r1, f2, r2;
		end_forces(&s, f, 0, &f1, &r1);
		end_forces(&s, f, 1, &f2, &r2);
		lead = fmax(lead, fmax(fabs(f1), fabs(r2)));
		balance = fmax(balance, fabs(r1 + f2));
		reported = fmax(reported, fabs(f2 - f->coupler[0]));
		size = fmax(size, fabs(f->coupler[0]));
	}
	mg_sim_destroy(sim);
	mg_check(size > 100.0 && balance < 1e-6 * size && reported < 1e-6 * size &&
	             lead < 1e-6 * size,
	         "2 coupled cars: coupler forces on the two bodies equal and opposite within %.1e, "
	         "equal to the reported one within %.1e, the free ends carry %.1e (of %.4g N)",
	         balance / size, reported / size, lead / size, size);
}

/* The train's mechanical energy: kinetic, suspension and couplers (M-3.1, M-3.4). */
static double energy(const struct mg_scene *s, const struct mg_derived *d, const struct mg_frame *f)
{
	const struct mg_vehicle *v = &s->vehicle;
	double l = v->length, ks = v->susp_stiffness * l, kt = ks * l * l / 12.0, e = 0.0;
	for (int c = 0; c < f->cars; c++) {
		const struct mg_car_state *k = &f->car[c];
		e += 0.5 * (d->frame_mass * k->frame[1] * k->frame[1] +
		            d->frame_inertia * k->frame_pitch[1] * k->frame_pitch[1] +
		            d->body_mass * k->body[1] * k->body[1] +
		            d->body_inertia * k->body_pitch[1] * k->body_pitch[1]);
		double du = k->body[0] - k->frame[0], dt = k->body_pitch[0] - k->frame_pitch[0];
		e += 0.5 * (ks * du * du + kt * dt * dt);
		if (c + 1 < f->cars) {
			const struct mg_car_state *b = &f->car[c + 1];
			double delta = (k->body[0] - 0.5 * l * k->body_pitch[0]) -
			               (b->body[0] + 0.5 * l * b->body_pitch[0]);
			e += 0.5 * s->train.coupler_stiffness * delta * delta;
		}
	}
	return e;
}

static void test_energy(void)
{
	struct mg_scene s = mg_test_scene("scenes/default.scene");
	s.guideway.n_spans = 4;
	s.vehicle.susp_damping = 0.0;
	s.train.cars = 3;
	s.train.coupler_stiffness = 5e6;
	s.train.coupler_damping = 0.0;
	s.run.tolerance = 1e-13;
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(&s, &st);
	const struct mg_derived *d = mg_sim_derived(sim);
	int K = s.vehicle.n_magnets;
	struct mg_frame prev = *mg_sim_frame(sim);
	double e0 = energy(&s, d, &prev), work = 0.0, worst = 0.0, largest = 0.0;
	while (mg_sim_step(sim) == MG_OK) {
		const struct mg_frame *f = mg_sim_frame(sim);
		for (int m = 0; m < f->magnets; m++) {
			int c = m / K;
			double chi = d->chi[m % K];
			double du = (f->car[c].frame[0] + chi * f->car[c].frame_pitch[0]) -
			            (prev.car[c].frame[0] + chi * prev.car[c].frame_pitch[0]);
			work +=
			    0.5 *
			    ((f->force[m] - d->magnet_load) + (prev.force[m] - d->magnet_load)) *
			    du;
		}
		double e = energy(&s, d, f);
		worst = fmax(worst, fabs(e - e0 - work));
		largest = fmax(largest, fabs(e - e0));
		prev = *f;
	}
	mg_sim_destroy(sim);
	mg_check(largest > 0.0 && worst < 1e-6 * largest,
	         "undamped suspension and couplers: energy - magnets' work constant within %.1e of "
	         "the energy's swing (%.4g J)",
	         worst / largest, largest);
}

int main(void)
{
	test_far_apart(1);
	test_far_apart(2);
	test_approach();
	test_coupler_balance();
	test_energy();
	return mg_check_done();
}
