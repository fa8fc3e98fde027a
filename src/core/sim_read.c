/* What the faces read of a run: its frame, the guideway's deflection, the spans' middles. */
#include "sim_impl.h"

#include <math.h>
#include <string.h>

/* ---- guideway geometry ---- */

/* Static settlement line U(x): Eq. 19 on the spans, the girders' (M-6.6); the approach and
 * departure lie at the level of the end supports. */
void sim_static_line(const struct mg_sim *s, double x, double *u, double *u_x)
{
	s->ops->static_line(s->guideway, x, u, u_x);
}

int sim_span_of(const struct mg_sim *s, int k, double t)
{
	double x = s->x_start[k] + mg_run_travel(&s->scene.run, t), tol = s->at_support;
	int lo = 0, hi = s->N + 1; /* the first support at or past x - tol (N + 1: none) */
	while (lo < hi) {
		int mid = (lo + hi) / 2;
		if (s->support_x[mid] >= x - tol)
			hi = mid;
		else
			lo = mid + 1;
	}
	if (lo <= s->N && s->support_x[lo] <= x + tol)
		return lo + 1; /* at support lo: on the span it enters */
	return lo;             /* between supports lo - 1 and lo */
}

void sim_static_lines_on(const struct mg_sim *s, int n, const int *span, const double *x, double *u,
                         double *u_x)
{
	s->ops->static_lines_on(s->guideway, n, span, x, u, u_x);
	for (int k = 0; k < n; k++) {
		if (span[k] < 1 || span[k] > s->N) {
			/* the approach and departure lie at the end supports' level */
			u[k] = s->settle[span[k] < 1 ? 0 : s->N];
			u_x[k] = 0.0;
		}
	}
}

void mg_sim_midspan(const struct mg_sim *s, int span, double *u, double *deck, double *point)
{
	double ud, acc_deck, acc;
	s->ops->midspan(s->guideway, span, &ud, &acc_deck, &acc);
	if (u)
		*u = s->mid_static[span - 1] + ud;
	if (deck)
		*deck = acc_deck;
	if (point)
		*point = acc;
}

int mg_sim_span_under(const struct mg_sim *s, int car)
{
	int j = mg_span_at(&s->scene, s->frame.x_front - mg_car_front(&s->scene, car) -
	                                  0.5 * s->scene.vehicle.length);
	return j < 1 ? 1 : j > s->N ? s->N : j;
}

double mg_sim_midspan_static(const struct mg_sim *s, int span)
{
	return s->mid_static[span - 1];
}

void mg_sim_deflection(const struct mg_sim *s, double x, double *u, double *u_x)
{
	double us, usx, ud = 0.0, udx = 0.0;
	sim_static_line(s, x, &us, &usx);
	s->ops->deflection(s->guideway, x, &ud, &udx);
	if (u)
		*u = us + ud;
	if (u_x)
		*u_x = usx + udx;
}

double mg_sim_static_deflection(const struct mg_sim *s, double x)
{
	double us, usx;
	sim_static_line(s, x, &us, &usx);
	return us;
}

const struct mg_frame *mg_sim_frame(const struct mg_sim *s)
{
	return &s->frame;
}
const struct mg_derived *mg_sim_derived(const struct mg_sim *s)
{
	return &s->d;
}
const struct mg_contact *mg_sim_contact(const struct mg_sim *s)
{
	return &s->contact;
}

const struct mg_event *mg_sim_event(const struct mg_sim *s)
{
	return &s->event;
}
const struct mg_scene *mg_sim_scene(const struct mg_sim *s)
{
	return &s->scene;
}
int mg_sim_magnets(const struct mg_sim *s)
{
	return s->K;
}
bool mg_sim_done(const struct mg_sim *s)
{
	return s->done;
}
