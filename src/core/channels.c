/* The output channels (channels.def) as data and values. */
#include "channels.h"

#include <math.h>
#include <stdio.h>

const struct mg_channel mg_channels[MG_CH_COUNT] = {
#define MG_CHANNEL(id, name, symbol, label, si, show, per, peak, format, flags, get)               \
	{MG_CH_##id, name, symbol, label, si, show, per, peak, format, flags},
#include "channels.def"
#undef MG_CHANNEL
};

const enum mg_per mg_channel_groups[MG_CHANNEL_GROUPS] = {MG_PER_RUN, MG_PER_CAR, MG_PER_COUPLER,
                                                          MG_PER_MAGNET, MG_PER_SPAN};

int mg_channel_group_count(const struct mg_scene *scene, enum mg_per per)
{
	const struct mg_channel c = {.per = per};
	return mg_channel_count(&c, scene);
}

int mg_channel_count(const struct mg_channel *c, const struct mg_scene *scene)
{
	int cars = mg_train_cars(scene);
	switch (c->per) {
	case MG_PER_RUN: return 1;
	case MG_PER_CAR: return cars;
	case MG_PER_COUPLER: return cars - 1;
	case MG_PER_MAGNET: return cars * scene->vehicle.n_magnets;
	case MG_PER_SPAN: return scene->guideway.n_spans;
	}
	return 1;
}

bool mg_channel_present(const struct mg_channel *c, const struct mg_scene *scene)
{
	unsigned need = c->flags & MG_HAS_MASK;
	return (mg_model_has(scene) & need) == need;
}

/* A name pattern with "%d" for the 1-based instance (patterns come from the table only);
 * a car's channel of a train gets "car%d_" (names), "%d:" (symbols), "car %d, " (labels). */
static void instance(const char *pattern, const char *car_prefix, const struct mg_channel *c,
                     const struct mg_scene *scene, int i, char *buf, size_t len)
{
	if (c->per == MG_PER_CAR && scene->train.cars > 1)
		snprintf(buf, len, car_prefix, i + 1, pattern);
	else if (c->per == MG_PER_RUN || c->per == MG_PER_CAR)
		snprintf(buf, len, "%s", pattern);
	else
		snprintf(buf, len, pattern, i + 1);
}

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
void mg_channel_name(const struct mg_channel *c, const struct mg_scene *scene, int i, char *buf,
                     size_t len)
{
	instance(c->name, "car%d_%s", c, scene, i, buf, len);
}

#pragma GCC diagnostic pop

/* The mid-span value of span i (0-based): 0 deflection u, 1 deck, 2 every-mode
 * acceleration, 3 the elastic deflection u_d (M-2.1, M-9.4). */
static double mid(const struct mg_sim *s, int i, int what)
{
	double u, deck, point;
	mg_sim_midspan(s, i + 1, &u, &deck, &point);
	return what == 0   ? u
	       : what == 1 ? deck
	       : what == 2 ? point
	                   : u - mg_sim_midspan_static(s, i + 1);
}

static double least(const double *v, int n)
{
	double m = v[0];
	for (int k = 1; k < n; k++)
		m = fmin(m, v[k]);
	return m;
}

/* -max(v): least of the negatives, so that a row reads as one expression */
static double least_neg(const double *v, int n)
{
	double m = -v[0];
	for (int k = 1; k < n; k++)
		m = fmin(m, -v[k]);
	return m;
}

double mg_channel_value(enum mg_channel_id id, const struct mg_sim *s, int i)
{
	const struct mg_frame *f = mg_sim_frame(s);
	int K = mg_sim_magnets(s), Kc = mg_sim_scene(s)->vehicle.n_magnets;
	(void)K;
	(void)Kc;
	(void)i;
	switch (id) {
#define MG_CHANNEL(cid, name, symbol, label, si, show, per, peak, format, flags, get)              \
	case MG_CH_##cid:                                                                          \
		return (get);
#include "channels.def"
#undef MG_CHANNEL
	case MG_CH_COUNT: break;
	}
	return NAN;
}
