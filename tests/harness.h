/* A tiny test harness speaking TAP (meson's protocol : 'tap'): each check prints
 * "ok N - ...", "not ok N - ..." or "ok N - ... # SKIP"; mg_check_done prints the
 * plan "1..N"; failures make the exit code 1. */
#ifndef MG_HARNESS_H
#define MG_HARNESS_H

#include "mg.h"
#include "params.h"

#include <stdbool.h>

/** Records a check; prints "ok N - ..."/"not ok N - ..." with the formatted description. */
bool mg_check(bool ok, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/** |got - want| <= tol * |want| (relative), printed with both values. */
bool mg_check_rel(double got, double want, double tol, const char *what);
/** |got - want| <= tol (absolute). */
bool mg_check_abs(double got, double want, double tol, const char *what);
/**
 * A shipped scene (path from the project root, the tests' working folder)
 * over the defaults; prints its errors and exits 1 if it does not read.
 */
struct mg_scene mg_test_scene(const char *path);
/** Parameter p of a and b is the same: doubles bit for bit (NAN = auto included), lists
 * element-wise. */
bool mg_same_param(const struct mg_scene *a, const struct mg_scene *b, const struct mg_param *p);
/** A check that cannot be made here: printed as "ok N - ... # SKIP", counted, never a pass. */
void mg_skip(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/** Gauss-Legendre nodes x and weights w on [-1, 1], n points (Newton on P_n). */
void mg_gauss_legendre(int n, double *x, double *w);
/** Nothing of the test can run here: prints "1..0 # SKIP ..."; returns the exit code, 0. */
int mg_skip_all(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/** Text beside the checks (tables, values seen): each line printed as a "# " comment. */
void mg_note(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/** Prints the plan "1..N" and "# N passed, M failed, K skipped"; returns the exit code. */
int mg_check_done(void);

#endif
