/*
 * A LAPACK whose dense solver always fails, for LD_PRELOAD in the tests:
 * mg_girder_create() then fails (its static line is solved by dgesv) while
 * the poles (dgeev) are still found, so a view can be seen showing the
 * girder's failure beside what still works.
 */
#include <lapacke.h>

lapack_int LAPACKE_dgesv(int matrix_layout, lapack_int n, lapack_int nrhs, double *a,
                         lapack_int lda, lapack_int *ipiv, double *b, lapack_int ldb)
{
	(void)matrix_layout, (void)n, (void)nrhs, (void)a, (void)lda, (void)ipiv, (void)b,
	    (void)ldb;
	return 1; /* U(1,1) is exactly zero: singular */
}
