/*
 * The loop of bode.c in the form its girder's modes reach it (M-8.3.1): the
 * vehicle's states, and each magnet's girder displacement u_m = sum_i
 * phi_mi q_i and its rate u'_m in place of the modal states, so that the
 * modes enter only through the C K x C K receptance of bode_modal.c.
 */
#ifndef MG_BODE_IMPL_H
#define MG_BODE_IMPL_H

#include "control.h"

#include <complex.h>
#include <stdbool.h>

/*
 * The probe: the closed loop built by bode.c's own code with the girder's
 * shapes replaced by the C K x C K identity (one pseudo-mode a magnet, w = c
 * = 0), exact because that code is linear in the shapes.  Its np x np a has
 * rows/columns [x_v (nv) | u (kt) | u' (kt)]: a[v][v] the vehicle block,
 * a[v][u] and a[v][u'] the vehicle's coefficients of u_m and u'_m (P, Q), the
 * u' rows' a[u'][v] the magnets' forcing of the girder per unit shape (F).
 */
struct mg_bode_probe {
	int nv, kt, np, nm; /* vehicle states, the train's magnets, nv + 2 kt, girder modes */
	int broken;         /* the single loop's magnet, 0-based in the train */
	double *a;          /* np x np: the nominal closed loop, probe form */
	double *b, *c;      /* kt x np each: magnet m's break (the closed loop is open + b c^T) */
	double *omega;      /* nm: w_i, rad/s */
	double *damp;       /* nm: c_i, 1/s */
	double *phi;        /* kt x nm: the magnets' mode shapes (0 off the girder), 1 */
};

/* The probe of loop (rigid: nm = 0); mg_bode_probe_free() after. */
enum mg_status mg_bode_probe_make(const struct mg_scene *scene, const struct mg_loop *loop,
                                  struct mg_bode_probe *pr);
void mg_bode_probe_free(struct mg_bode_probe *pr);

struct mg_bode_eval;
/* The evaluator of loop's L(j w) and closed-loop counts from its probe; NULL out of memory. */
enum mg_status mg_bode_eval_create(const struct mg_scene *scene, const struct mg_loop *loop,
                                   struct mg_bode_eval **out);
void mg_bode_eval_destroy(struct mg_bode_eval *e);
/* The single loop's L(j w), w rad/s; false where the vehicle's Schur complement is singular. */
bool mg_bode_eval_loop(struct mg_bode_eval *e, double w, double complex *l);
/*
 * The closed loop's poles in the right half-plane with every magnet's loop
 * gain scaled by g (1: nominal), by the argument principle (M-8.3.1); *origin
 * whether the real pole count at s = 0 differs from g = 1's parity, *w_cross
 * (rad/s) where the phase turned fastest; -1 on a failure.
 */
int mg_bode_eval_unstable(struct mg_bode_eval *e, double g, double *w_cross, bool *origin);

#endif
