/*
 * The paper's numerical cases (Yau 2009, Sec. 6), defined once: the speed
 * grid, the controllers compared, the settlement of Sec. 6.4.  `maglev study
 * yau2009` runs them, tests/test_speeds.c checks the default over the same
 * grid, tests/bench_sweep.sh times them (it reads the grid from `maglev study
 * yau2009 --grid`), as Box2D shares its benchmark scenes.
 */
#ifndef MG_YAU2009_H
#define MG_YAU2009_H

#include "mg.h"

/* 100 to 700 km/h in steps of 10 km/h: the paper's Figs. 12, 13, 15, 16 */
enum {
	MG_Y09_KMH_MIN = 100,
	MG_Y09_KMH_MAX = 700,
	MG_Y09_KMH_STEP = 10,
	MG_Y09_SPEEDS = (MG_Y09_KMH_MAX - MG_Y09_KMH_MIN) / MG_Y09_KMH_STEP + 1
};

/* The controllers: the paper's flux-only PI with the physical gap sign, the same
 * with its sign as printed (Eq. 6), and flux-gap with its auto gains (sec. 5). */
enum mg_y09_law { MG_Y09_PAPER, MG_Y09_PRINTED, MG_Y09_GAP, MG_Y09_LAWS };
/* Without settlement, and with Sec. 6.4's bowl of 0.1 m. */
enum mg_y09_set { MG_Y09_FLAT, MG_Y09_SETTLED, MG_Y09_SETS };

/** The i-th speed of the grid, km/h. */
int mg_y09_kmh(int i);
/** Scene s (a vehicle of the paper, as its scene file gives it) with controller law. */
void mg_y09_law(struct mg_scene *s, enum mg_y09_law law);
/** Scene s with the settlement set and the i-th speed of the grid. */
void mg_y09_case(struct mg_scene *s, enum mg_y09_set set, int i);

#endif
