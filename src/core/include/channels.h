/*
 * The output channels of a run (channels.def) as data: names, units, how
 * many (one, per magnet, per span), and their values at the sim's current
 * step.  SI always; show_unit is for the faces to convert (units.h).
 */
#ifndef MG_CHANNELS_H
#define MG_CHANNELS_H

#include "mg.h"

enum mg_per { MG_PER_RUN, MG_PER_CAR, MG_PER_COUPLER, MG_PER_MAGNET, MG_PER_SPAN };
enum mg_peak_rule { MG_PEAK_ABS, MG_PEAK_MIN, MG_PEAK_MAX };
enum mg_format { MG_FMT_VALUE, MG_FMT_TIME, MG_FMT_POSITION };
enum { MG_CH_CSV = 1 << 0, MG_CH_LIVE = 1 << 1, MG_CH_PLOT = 1 << 2 };

enum mg_channel_id {
#define MG_CHANNEL(id, ...) MG_CH_##id,
#include "channels.def"
#undef MG_CHANNEL
	MG_CH_COUNT
};

struct mg_channel {
	enum mg_channel_id id;
	const char *name;   /* CSV column, "%d" for the 1-based coupler, magnet or span */
	const char *symbol; /* docs/model.md's short name */
	const char *label;
	const char *si_unit, *show_unit;
	enum mg_per per;
	enum mg_peak_rule peak;
	enum mg_format format;
	unsigned flags; /* MG_CH_* */
};

extern const struct mg_channel mg_channels[MG_CH_COUNT];

/** How many values the channel has in a run of scene: 1, C, C - 1, C K or N. */
int mg_channel_count(const struct mg_channel *c, const struct mg_scene *scene);

/* The order of a run's time-history columns by instance: the run's own first, then per car,
 * per coupler, per magnet and per span (each instance's channels together). */
#define MG_CHANNEL_GROUPS 5
extern const enum mg_per mg_channel_groups[MG_CHANNEL_GROUPS];
/** How many instances of group per a run of scene has (1, C, C - 1, C K, N). */
int mg_channel_group_count(const struct mg_scene *scene, enum mg_per per);
/** Its i-th name in a run of scene ("gap_3" for i = 2, "car2_body_acc" for i = 1 of
 * a train, "body_acc" of one car) into buf. */
void mg_channel_name(const struct mg_channel *c, const struct mg_scene *scene, int i, char *buf,
                     size_t len);
/** Whether a run of scene has the channel: its vehicle model has every part (MG_HAS_*) the
 * channel's flags name.  A channel it has not is absent from every output, not 0. */
bool mg_channel_present(const struct mg_channel *c, const struct mg_scene *scene);
/** Its i-th value at the sim's current step (SI). */
double mg_channel_value(enum mg_channel_id id, const struct mg_sim *sim, int i);

#endif
