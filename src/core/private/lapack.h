/*
 * LAPACK through a table bound on first use (docs/architecture.md, "LAPACK on
 * demand"): liblapacke pulls in liblapack, libblas, libgfortran and
 * libquadmath, ~2 ms of every process's start, while only the poles, the
 * loop's margins and locus (bode, tune), and the modes of continuous
 * girders solve with it; a run of simple spans never does.  The core names
 * LAPACKE only through this table, so the program is not linked with it.
 */
#ifndef MG_LAPACK_H
#define MG_LAPACK_H

#include "mg.h"

#include <lapacke.h>

/* The LAPACKE functions the core calls, with their own prototypes. */
struct mg_lapack {
	__typeof__(LAPACKE_dgeev) *dgeev;
	__typeof__(LAPACKE_zgesv) *zgesv;
	__typeof__(LAPACKE_dgesv) *dgesv;
	__typeof__(LAPACKE_dgbtrf) *dgbtrf;
	__typeof__(LAPACKE_dgbtrs) *dgbtrs;
	__typeof__(LAPACKE_dsytrf_rook) *dsytrf_rook;
	__typeof__(LAPACKE_zgeev) *zgeev;
};

/*
 * The table, bound on the first call of the process (any thread; once):
 * liblapacke.so.3 (or $MAGLEV_LAPACKE) opened, each function looked up, an
 * interposed one (LD_PRELOAD, or a program linked with LAPACKE) first.  NULL
 * when the library or one of the functions is missing: mg_status_str()
 * of MG_ERR_NO_LAPACK then says which.
 */
const struct mg_lapack *mg_lapack(void);

/* Why the table could not be bound (static storage), for mg_status_str(). */
const char *mg_lapack_why(void);

#endif
