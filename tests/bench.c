/*
 * Benchmark (meson test --benchmark): whole runs as `maglev run` does them
 * (set-up, every step, the peaks after each step), repeated, for the cases
 * that matter: the default scene (one car, 12 simply supported spans, 400
 * km/h), a 5-car train on the same guideway, two-span continuous girders at
 * equal modes (c n per girder for n per span), the same on elastic bearings,
 * and the default scene at 100 km/h (the long run).  Prints the minimum and
 * median wall time per run and per step, the set-up share (mg_sim_create:
 * rail table, modes, modal constants), and each case's ratio to the default
 * one, per run and per step.  Never asserts a time: it fails only if a run
 * does not complete.  Also the residual evaluations per step (each step's
 * Newton corrections + 1, M-7.3): the count most of a step's work scales
 * with.  `bench NAME...` runs only the named cases (ratios only with paper
 * among them).
 */
#include "harness.h"
#include "mg.h"
#include "scene_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { REPEATS = 21 };

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int by_value(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* One whole run; *setup gets the time spent in mg_sim_create, *evaluations the residual
 * evaluations of its steps (each step's corrections + 1, M-7.3).  Steps, or -1. */
static int run(const struct mg_scene *scene, double *setup, long *evaluations)
{
	double t0 = now_s();
	enum mg_status st;
	struct mg_sim *sim = mg_sim_create(scene, &st);
	if (!sim)
		return -1;
	*setup = now_s() - t0;
	struct mg_peaks peaks;
	mg_peaks_init(&peaks, scene);
	mg_peaks_update(&peaks, sim);
	int steps = 0;
	*evaluations = 0;
	while ((st = mg_sim_step(sim)) == MG_OK || st == MG_DONE) {
		steps++;
		*evaluations += mg_sim_frame(sim)->iterations + 1;
		mg_peaks_update(&peaks, sim);
		if (st == MG_DONE)
			break;
	}
	mg_sim_destroy(sim);
	return st == MG_DONE ? steps : -1;
}

static void paper(struct mg_scene *sc)
{
	(void)sc;
}

static void slow(struct mg_scene *sc)
{
	sc->run.speed = 100.0 / 3.6;
}

static void train5(struct mg_scene *sc)
{
	sc->train.cars = 5;
	sc->train.car_gap = 0.5;
	sc->train.coupler_stiffness = 2e6;
	sc->train.coupler_damping = 2e4;
}

static void continuous2(struct mg_scene *sc)
{
	sc->guideway.continuous = 2;
}

static void elastic2(struct mg_scene *sc)
{
	continuous2(sc);
	sc->guideway.support_stiffness.n = 1;
	sc->guideway.support_stiffness.v[0] = 2e9;
}

static const struct bench_case {
	const char *name, *what;
	void (*set)(struct mg_scene *);
} cases[] = {
    {"paper", "1 car, 12 simply supported spans, 20 modes each, 400 km/h", paper},
    {"train5", "5 cars, car_gap 0.5 m, couplers 2 MN/m, 20 kN s/m", train5},
    {"continuous2", "6 two-span continuous girders, 40 modes each, rigid", continuous2},
    {"elastic2", "the same on 2000 MN/m bearings", elastic2},
    {"slow", "the paper case at 100 km/h", slow},
};

struct result {
	double med, min, setup;
	int steps;
	long evaluations; /* residual evaluations of one run */
};

static bool measure(const struct bench_case *c, struct result *r)
{
	struct mg_scene scene = mg_test_scene("scenes/default.scene");
	c->set(&scene);
	double wall[REPEATS], setup[REPEATS];
	for (int i = 0; i < REPEATS; i++) {
		double t0 = now_s();
		r->steps = run(&scene, &setup[i], &r->evaluations);
		wall[i] = now_s() - t0;
		if (r->steps <= 0) {
			fprintf(stderr, "%s (%s): the run did not complete\n", c->name, c->what);
			return false;
		}
	}
	qsort(wall, REPEATS, sizeof wall[0], by_value);
	qsort(setup, REPEATS, sizeof setup[0], by_value);
	r->min = wall[0];
	r->med = wall[REPEATS / 2];
	r->setup = setup[REPEATS / 2];
	return true;
}

static bool wanted(const char *name, int argc, char **argv)
{
	if (argc < 2)
		return true;
	for (int i = 1; i < argc; i++)
		if (!strcmp(argv[i], name))
			return true;
	return false;
}

int main(int argc, char **argv)
{
	enum { N = sizeof cases / sizeof cases[0] };
	struct result base = {0};
	printf("scenes/default.scene with changes, %d runs each; ratios are medians against "
	       "paper\n",
	       REPEATS);
	for (int i = 0; i < N; i++) {
		struct result r;
		if (!wanted(cases[i].name, argc, argv))
			continue;
		if (!measure(&cases[i], &r))
			return 1;
		if (i == 0)
			base = r;
		bool ratio = i > 0 && base.steps > 0;
		double step = r.med / r.steps;
		printf("%-12s %s\n", cases[i].name, cases[i].what);
		printf(
		    "  %d steps; per run: min %.2f ms, median %.2f ms (set-up %.2f ms); per step: "
		    "median %.0f ns\n",
		    r.steps, 1e3 * r.min, 1e3 * r.med, 1e3 * r.setup, 1e9 * step);
		printf("  residual evaluations: %ld, %.3f per step\n", r.evaluations,
		       (double)r.evaluations / r.steps);
		if (ratio)
			printf("  vs paper: %.2fx per run, %.2fx per step\n", r.med / base.med,
			       step / (base.med / base.steps));
	}
	return 0;
}
