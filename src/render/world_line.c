/*
 * The world's static line (world_impl.h): where a span's girder is drawn
 * between its joints, and the settled line of the supports that world.c
 * draws and camera.c aims at.
 */
#include "world_impl.h"

#include <math.h>
#include <stddef.h>

void mg_world_span_extent(const struct mg_world *w, int j, double *x0, double *len)
{
	double a = w->joint[j] ? JOINT : 0.0, b = w->joint[j + 1] ? JOINT : 0.0;
	*x0 = w->sx[j] + a;
	*len = w->sx[j + 1] - w->sx[j] - a - b;
}

double mg_world_settlement_at(const struct mg_world *w, double x)
{
	if (x <= 0.0)
		return w->settle[0];
	if (x >= w->sx[w->n_spans])
		return w->settle[w->n_spans];
	int j = 0;
	while (j + 1 < w->n_spans && x > w->sx[j + 1])
		j++;
	double x0, len;
	mg_world_span_extent(w, j, &x0, &len);
	double f = fmin(fmax((x - x0) / len, 0.0), 1.0) * NX;
	int i = (int)f < NX ? (int)f : NX - 1;
	const float *p = w->static_profile + (size_t)j * PROFILE;
	return p[2 * i] + (f - i) * (p[2 * i + 2] - p[2 * i]);
}
