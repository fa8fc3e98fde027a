/* LAPACKE bound on first use (private/lapack.h). */
#define _GNU_SOURCE /* RTLD_DEFAULT: an interposed function first */
#include "lapack.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MG_LAPACKE_FILE "liblapacke.so.3" /* Debian's liblapacke (LAPACK 3's ABI) */

static struct mg_lapack table;
static bool bound;
static char why[512]; /* written once, before bound is read by anyone */
static pthread_once_t once = PTHREAD_ONCE_INIT;

/* name from an interposed library or the program if there is one, else from h */
static void *lookup(void *h, const char *name)
{
	void *f = dlsym(RTLD_DEFAULT, name);
	return f || !h ? f : dlsym(h, name);
}

static void bind(void)
{
	const char *file = getenv("MAGLEV_LAPACKE");
	if (!file || !*file)
		file = MG_LAPACKE_FILE;
	/* kept open for the process: the table points into it */
	void *h = dlopen(file, RTLD_NOW | RTLD_LOCAL);
	char open_error[400] = ""; /* copied now: the lookups below reuse dlerror's buffer */
	if (!h) {
		const char *e = dlerror();
		snprintf(open_error, sizeof open_error, "%s", e ? e : file);
	}
	static const char *const names[] = {
	    "LAPACKE_dgeev",  "LAPACKE_zgesv",       "LAPACKE_dgesv", "LAPACKE_dgbtrf",
	    "LAPACKE_dgbtrs", "LAPACKE_dsytrf_rook", "LAPACKE_zgeev"};
	void *f[sizeof names / sizeof names[0]];
	for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
		f[i] = lookup(h, names[i]);
		if (f[i])
			continue;
		if (h)
			snprintf(why, sizeof why, "LAPACK could not be loaded: %s has no %s", file,
			         names[i]);
		else
			snprintf(why, sizeof why,
			         "LAPACK could not be loaded: %s (apt-get install liblapacke)",
			         open_error);
		if (h)
			dlclose(h);
		return;
	}
	/* a data pointer to a function pointer: what dlsym's POSIX contract allows */
	_Static_assert(sizeof(void *) == sizeof table.dgeev, "function pointers fit dlsym's");
	memcpy(&table.dgeev, &f[0], sizeof table.dgeev);
	memcpy(&table.zgesv, &f[1], sizeof table.zgesv);
	memcpy(&table.dgesv, &f[2], sizeof table.dgesv);
	memcpy(&table.dgbtrf, &f[3], sizeof table.dgbtrf);
	memcpy(&table.dgbtrs, &f[4], sizeof table.dgbtrs);
	memcpy(&table.dsytrf_rook, &f[5], sizeof table.dsytrf_rook);
	memcpy(&table.zgeev, &f[6], sizeof table.zgeev);
	bound = true;
}

const struct mg_lapack *mg_lapack(void)
{
	pthread_once(&once, bind);
	return bound ? &table : NULL;
}

const char *mg_lapack_why(void)
{
	pthread_once(&once, bind);
	return bound ? "LAPACK loaded" : why;
}
