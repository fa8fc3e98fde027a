/* The monotonic clock every face times itself with (run time, frames per second, progress). */
#include "mg.h"

#include <time.h>

double mg_now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
