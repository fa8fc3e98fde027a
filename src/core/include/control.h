/*
 * The levitation control of the EMS car, public to every face (mg.h's
 * scenes and runs are its inputs): the linearisation about the hovering
 * rest state and its poles (src/core/linear.c, docs/model.md sec. 8), the
 * open loop of one magnet's control (src/core/bode.c, M-8.3) and
 * Ziegler-Nichols tuning (src/core/tune.c, sec. 5.6).
 */
#ifndef MG_CONTROL_H
#define MG_CONTROL_H

#include "mg.h"

/* ---- linearisation about the hovering rest state (M-8) ---- */

/* What a pole's eigenvector moves most (M-8.2). */
enum mg_pole_kind {
	MG_POLE_FRAME_HEAVE,
	MG_POLE_FRAME_PITCH,
	MG_POLE_BODY_HEAVE,
	MG_POLE_BODY_PITCH,
	MG_POLE_FLUX,    /* flux and integrator states of the magnets */
	MG_POLE_COUPLER, /* a train's coupler elongation (M-3.4), more than any car's motion */
};

/* The poles of the largest train: 8 + 2K states a car (M-8.1). */
#define MG_MAX_POLES (8 * MG_MAX_CARS + 2 * MG_MAX_LOADS)

/** "frame heave", ..., "coupler", static storage. */
const char *mg_pole_kind_str(enum mg_pole_kind kind);

/* A closed-loop pole. */
struct mg_pole {
	double re, im;  /* 1/s; exactly 0 where round-off of a zero (below 1e-12 of the fastest) */
	double freq;    /* damped frequency |im| / (2 pi), Hz; exactly 0 for a real pole */
	double natural; /* natural frequency |lambda| / (2 pi), Hz (for a real pole: its rate) */
	double damping; /* -re / |lambda|, 1 */
	enum mg_pole_kind kind;
	int car;         /* 1..C: the car that moves the kind most; for MG_POLE_COUPLER the coupler
	                    (1..C-1, behind car `car`) that stretches most */
	int first, last; /* the cars (couplers) that take part: at least a tenth of `car`'s share */
};

/**
 * A pole's name into buf (size bytes): for one car its kind ("frame heave"),
 * for a train with its cars ("car 2 body heave", "cars 1-3 frame heave") or
 * its couplers ("coupler 1 (cars 1-2)"), M-8.2.
 */
void mg_pole_name(const struct mg_scene *scene, const struct mg_pole *p, char *buf, size_t size);

/** States of one car in the linear model: 8 + 2K, or 8 + K without integral action (Ki = 0). */
int mg_linear_car_size(const struct mg_scene *scene);
/** States of the linear model of the whole train: C mg_linear_car_size() (couplers add none). */
int mg_linear_size(const struct mg_scene *scene);

/**
 * The state matrix A (row-major, n x n, n = mg_linear_size) of the train's
 * vehicles, magnets and controllers and its couplers, linearised about rest
 * on a rigid smooth guideway (M-8.1).  State: car after car, each
 * [u_b, theta_b, u_v, theta_v, their rates, gamma'_1..K, z_1..K] (no z
 * when Ki = 0), car c's from row c mg_linear_car_size() on.
 */
void mg_linear_system(const struct mg_scene *scene, double *a);

/**
 * Eigenvalues of mg_linear_system() by LAPACK dgeev, sorted by decreasing
 * real part (ties by car), each named (M-8.2).  poles must hold
 * mg_linear_size() entries (MG_MAX_POLES always do).  A train without
 * couplers (k_c = c_c = 0) is C independent cars: each car's poles are its
 * own block's, C times the same values.
 */
enum mg_status mg_poles(const struct mg_scene *scene, struct mg_pole *poles);

/* ---- the open loop of the levitation control (src/core/bode.c, M-8.3) ---- */

#define MG_LOOP_ALL 0 /* mg_loop.magnet: every magnet's loop broken at once (heave) */

/* Where the loop is broken and what the plant holds. */
struct mg_loop {
	int magnet;    /* 1..K: at that magnet (the others closed), where the tuned gain acts:
	                  flux-pi at the coil voltage, flux-gap at the outer loop's flux reference;
	                  MG_LOOP_ALL: every magnet's loop gain scaled together (margins only) */
	bool flexible; /* with the modes of the girder under the car (its middle over the
	                  middle span's), else a rigid guideway */
	int car;       /* 1..C: the car of that magnet, whose middle stands over the middle
	                  span's (0: the first); the train's other cars and couplers in the plant */
};

/* The stability margins of a broken loop (M-8.3). */
struct mg_margins {
	double gain_up, f_up;     /* the loop's gain may rise by this factor (1); at f_up Hz the
	                             closed loop then oscillates; INFINITY: never */
	double gain_down, f_down; /* and fall to this factor (an unstable open loop); 0: any */
	double phase, f_phase;    /* phase margin, deg, at the gain crossover f_phase Hz;
	                             INFINITY: |L| never crosses 1; NAN for MG_LOOP_ALL */
	bool stable;              /* the closed loop at the nominal gain */
};

/** States of the broken loop: mg_linear_size() + 2 x the girder's modes if flexible. */
int mg_loop_size(const struct mg_scene *scene, const struct mg_loop *loop);
/**
 * The broken loop as x' = A x + B v, u = C x (A row-major n x n, n =
 * mg_loop_size): v the broken coils' voltage, u their controllers' output
 * (the mean over the coils for MG_LOOP_ALL).  L(s) = -C (sI - A)^-1 B;
 * A + B C is the closed loop.
 */
enum mg_status mg_loop_system(const struct mg_scene *scene, const struct mg_loop *loop, double *a,
                              double *b, double *c);
/** L(j 2 pi f) at count frequencies freq (Hz): real and imaginary parts (one magnet's loop). */
/**
 * The phase (deg) of re + j im at count points, continuous from the first:
 * each point's arg moved by whole turns to lie within 180 deg of the one
 * before (a Bode plot's phase).
 */
void mg_unwrap_phase(const double *re, const double *im, int count, double *deg);
enum mg_status mg_open_loop(const struct mg_scene *scene, const struct mg_loop *loop,
                            const double *freq, int count, double *re, double *im);
/**
 * The root locus of every loop's gain scaled together: the closed-loop
 * poles (1/s) at each of count gains (1 = nominal), mg_loop_size() each, in
 * re and im (count x n).
 */
enum mg_status mg_loop_locus(const struct mg_scene *scene, bool flexible, const double *gains,
                             int count, double *re, double *im);
/** The gain and phase margins of the broken loop and whether its closed loop is stable. */
enum mg_status mg_loop_margins(const struct mg_scene *scene, const struct mg_loop *loop,
                               struct mg_margins *out);
/**
 * What `maglev bode` reports, from one plant (the girder's modes found
 * once): the margins of loop (one magnet, not MG_LOOP_ALL) into one, those of
 * every loop together into all, and L(j 2 pi f) at count frequencies freq
 * (Hz; count may be 0) into re and im, each as mg_loop_margins() and
 * mg_open_loop() give it.
 */
enum mg_status mg_loop_bode(const struct mg_scene *scene, const struct mg_loop *loop,
                            const double *freq, int count, double *re, double *im,
                            struct mg_margins *one, struct mg_margins *all);

/* ---- Ziegler-Nichols tuning (src/core/tune.c, docs/model.md sec. 5.6) ---- */

struct mg_tune {
	bool found;    /* a classical crossing: stable below K_cr, oscillating above */
	double k_min;  /* poles: the smallest gain that holds the vehicle (0: all do; NAN: none) */
	double k_cr;   /* ultimate gain: Kp (V m/A) for flux-pi, a_p (1/m) for flux-gap */
	double t_cr;   /* period of the oscillation at K_cr, s */
	double kp, ki; /* flux-pi: Z-N PI, 0.45 K_cr and 0.54 K_cr / T_cr */
	double gap_gain;  /* flux-gap: 0.6 K_cr, 1/m */
	double rate_gain; /* flux-gap: gap_gain T_cr / 8, s/m */
	int runs;         /* simulations used (by simulation) */
	char why[320];    /* when !found: what there is instead */
};

/** K_cr and T_cr from the poles of the linear model (sec. 8). */
enum mg_status mg_tune_by_poles(const struct mg_scene *scene, struct mg_tune *out);
/** K_cr and T_cr by simulation as the paper did: one span at 600 km/h. */
enum mg_status mg_tune_by_simulation(const struct mg_scene *scene, struct mg_tune *out);
/** mg_tune_by_simulation() that cancel (may be NULL) can stop: then MG_CANCELLED. */
enum mg_status mg_tune_by_simulation_cancellable(const struct mg_scene *scene, struct mg_tune *out,
                                                 const struct mg_cancel *cancel);

#endif
