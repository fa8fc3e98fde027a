/* maglev run: one scene, its peaks, its time histories (docs/model.md sec. 9). */
#include "channels.h"
#include "cli.h"
#include "girders_out.h"
#include "json.h"
#include "output.h"
#include "results.h"
#include "run_text.h"
#include "run_verdict.h"
#include "scene_io.h"
#include "seeds.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct run_opts {
	struct mg_scene_args scene;
	const char *csv, *json;
	int every;
	bool quiet;
	bool strict; /* --strict: a failed criterion exits MG_EXIT_CRITERIA */
	int seeds;   /* --seeds N: statistics over N rails (seeds.c); 0: one run */
	int jobs;    /* --jobs: the pool's threads for --seeds, 0: one per core */
};

/*
 * The time history's columns are the CSV rows of the channel table
 * (channels.def): the run's own first, then per car, per coupler, per
 * magnet and per span, each car's (magnet's, span's) channels together,
 * as 1-based name_k (a train's car channels as car2_name).  Every value SI.
 */
static void csv_header(FILE *f, const struct mg_scene *sc)
{
	bool first = true;
	for (int g = 0; g < MG_CHANNEL_GROUPS; g++) {
		int n = mg_channel_group_count(sc, mg_channel_groups[g]);
		for (int i = 0; i < n; i++)
			for (int c = 0; c < MG_CH_COUNT; c++) {
				const struct mg_channel *ch = &mg_channels[c];
				if (ch->per != mg_channel_groups[g] || !(ch->flags & MG_CH_CSV) ||
				    !mg_channel_present(ch, sc))
					continue;
				char name[64];
				mg_channel_name(ch, sc, i, name, sizeof name);
				fprintf(f, "%s%s [%s]", first ? "" : ",", name, ch->si_unit);
				first = false;
			}
	}
	fputc('\n', f);
}

static void csv_row(FILE *f, const struct mg_sim *sim, const struct mg_scene *sc, int t_digits,
                    int x_digits)
{
	bool first = true;
	for (int g = 0; g < MG_CHANNEL_GROUPS; g++) {
		int n = mg_channel_group_count(sc, mg_channel_groups[g]);
		for (int i = 0; i < n; i++)
			for (int c = 0; c < MG_CH_COUNT; c++) {
				const struct mg_channel *ch = &mg_channels[c];
				if (ch->per != mg_channel_groups[g] || !(ch->flags & MG_CH_CSV) ||
				    !mg_channel_present(ch, sc))
					continue;
				double v = mg_channel_value(ch->id, sim, i) + 0.0; /* -0 as 0 */
				const char *sep = first ? "" : ",";
				first = false;
				if (ch->format == MG_FMT_TIME)
					fprintf(f, "%s%.*f", sep, t_digits, v);
				else if (ch->format == MG_FMT_POSITION)
					fprintf(f, "%s%.*f", sep, x_digits, v);
				else
					fprintf(f, "%s%.9g", sep, v);
			}
	}
	fputc('\n', f);
}

struct csv_writer {
	FILE *f;
	const struct mg_scene *scene;
	int every, step;
	int t_digits, x_digits; /* mg_decimals() of dt and v dt */
	bool failed; /* a write failed (a full disk): the run stops, the file is dropped */
};

static bool write_row(const struct mg_sim *sim, void *user)
{
	struct csv_writer *w = user;
	if (w->f) {
		if (w->step == 0)
			csv_header(w->f, w->scene);
		/* every Nth step, and always the last one (t_end, contact or loss) */
		bool last = mg_sim_done(sim) || mg_sim_event(sim)->status != MG_OK;
		if (w->step % w->every == 0 || last)
			csv_row(w->f, sim, w->scene, w->t_digits, w->x_digits);
		if (ferror(w->f)) {
			w->failed = true;
			return false;
		}
	}
	w->step++;
	return !mg_interrupted;
}

/* Ctrl-C during the set-up (a rich rail takes seconds to make) stops it too. */
static bool interrupted(void *user, double done)
{
	(void)user;
	(void)done;
	return mg_interrupted != 0;
}

/*
 * After the rows, '#' lines: what made the file (pandas' comment='#' and
 * numpy's genfromtxt skip them, and the header stays the first line), the
 * scene and its overrides, how the run ended, then every key as run (strip "# " from the
 * listing and it is a scene file that reproduces the run).
 */
static void csv_footer(FILE *f, const struct run_opts *o, const struct mg_scene *sc,
                       const struct mg_event *ev, const struct mg_run_bands *bd)
{
	fprintf(f, "# maglev %s run scene=", MG_VERSION);
	mg_comment_text(f, o->scene.path);
	for (int i = 0; i < o->scene.n_sets; i++) {
		fputs(" set=", f);
		mg_comment_text(f, o->scene.sets[i]);
	}
	fputs("\n# outcome: ", f); /* maglev plot marks a run that did not complete */
	mg_print_outcome(f, ev);
	/* what the deck_acc columns hold: each girder's modes up to its band (M-9.4) */
	mg_print_bands(f, "# ", sc, bd->b, bd->n);
	fputs("# the scene as run, every key:\n", f);
	mg_scene_write_listing(f, sc, "# ");
}

static void json_snapshot(FILE *f, const struct mg_scene *sc, const char *name,
                          const struct mg_peak *p, const char *unit, bool last)
{
	fprintf(f, "    \"%s\": {", name);
	mg_json_field(f, "value", p->value, true);
	fprintf(f, ", \"unit\": \"%s\"", unit);
	mg_json_int(f, "index", p->index, false);
	mg_json_int(f, "car", p->at.car, false);
	/* x_train_front: the first car's front end; x_car_front: car "car"'s own */
	mg_json_field(f, "t", p->at.t, false);
	mg_json_field(f, "x_train_front", p->at.x_front, false);
	mg_json_field(f, "x_car_front", p->at.x_car, false);
	for (int r = 0; r < MG_RES_COUNT; r++) /* the values at that instant (MG_RES_SNAP) */
		if ((mg_results[r].flags & MG_RES_SNAP) && mg_result_present(&mg_results[r], sc))
			mg_json_field(f, mg_results[r].name, mg_result_at(mg_results[r].id, &p->at),
			              false);
	fprintf(f, "}%s\n", last ? "" : ",");
}

/* A car's peaks in the JSON (results.def: MG_IN_CAR, MG_RES_JSON), car -1 the train's. */
static bool json_car_peak(const struct mg_result *r, const struct mg_scene *sc)
{
	return r->where == MG_IN_CAR && (r->flags & MG_RES_JSON) && (r->flags & MG_RES_AT) &&
	       mg_result_present(r, sc);
}

static void json_peaks(FILE *f, const struct mg_scene *sc, const struct mg_summary *sum, int car)
{
	int last = -1;
	for (int r = 0; r < MG_RES_COUNT; r++)
		last = json_car_peak(&mg_results[r], sc) ? r : last;
	for (int r = 0; r <= last; r++) {
		const struct mg_result *x = &mg_results[r];
		const struct mg_peak *p = NULL;
		if (!json_car_peak(x, sc))
			continue;
		mg_result_value(x->id, sc, sum, car, &p);
		json_snapshot(f, sc, x->name, p, x->si_unit, r == last);
	}
}

/* Span j's object (or support j's, girder j's, as where says): each of its results' values,
 * and the time and train front at its peak. */
static void json_span(FILE *f, const struct mg_scene *sc, const struct mg_summary *sum, int j,
                      enum mg_where where)
{
	char key[64];
	fputs("    {", f);
	mg_json_int(f,
	            where == MG_IN_SPAN      ? "span"
	            : where == MG_IN_SUPPORT ? "support"
	                                     : "girder",
	            j + (where != MG_IN_SUPPORT), true);
	if (where == MG_IN_SUPPORT)
		mg_json_field(f, "x", sum->peaks.support_x[j], false);
	for (int r = 0; r < MG_RES_COUNT; r++) {
		const struct mg_result *x = &mg_results[r];
		const struct mg_peak *p = NULL;
		if (x->where != where || !(x->flags & MG_RES_JSON))
			continue;
		mg_json_field(f, x->name, mg_result_value(x->id, sc, sum, j, &p), false);
		if (!p)
			continue;
		/* the spans' peaks carry the first car's values: x is the train's front */
		snprintf(key, sizeof key, "t_%s", x->tag);
		mg_json_field(f, key, p->at.t, false);
		snprintf(key, sizeof key, "x_train_front_%s", x->tag);
		mg_json_field(f, key, p->at.x_front, false);
	}
	int count = where == MG_IN_GIRDER ? sum->peaks.n_girders
	                                  : sum->peaks.n_spans + (where == MG_IN_SUPPORT);
	fprintf(f, "}%s\n", j + 1 < count ? "," : "");
}

/* A ride of a car (results.def: MG_IN_CAR, no peak, MG_RES_JSON): a point of a JSON array. */
static bool json_ride(const struct mg_result *r, const struct mg_scene *sc)
{
	return r->where == MG_IN_CAR && !(r->flags & MG_RES_AT) && (r->flags & MG_RES_JSON) &&
	       mg_result_present(r, sc);
}

/* The point a ride is at: its label's last part ("mid" of "Sperling W_z, mid"). */
static const char *ride_point(const struct mg_result *r)
{
	const char *comma = strrchr(r->label, ',');
	return comma ? comma + 2 : r->label;
}

/* Car c's rides, an array of its points' values per tag ("wk_rms": [mid, front, rear]);
 * with points, the points' names after them (the train's). */
static void json_rides(FILE *f, const struct mg_scene *sc, const struct mg_summary *sum, int c,
                       bool points)
{
	const char *tag = NULL, *first = NULL;
	fputc('{', f);
	for (int r = 0; r < MG_RES_COUNT; r++) {
		const struct mg_result *x = &mg_results[r];
		if (!json_ride(x, sc))
			continue;
		bool same = tag && strcmp(tag, x->tag) == 0;
		if (!same)
			fprintf(f, "%s\"%s\": [", tag ? "], " : "", x->tag);
		first = first ? first : x->tag;
		tag = x->tag;
		fputs(same ? ", " : "", f);
		mg_json_number(f, mg_result_value(x->id, sc, sum, c, NULL));
	}
	fputs(tag ? "]" : "", f);
	for (int r = 0, n = 0; points && r < MG_RES_COUNT; r++)
		if (json_ride(&mg_results[r], sc) && strcmp(mg_results[r].tag, first) == 0)
			fprintf(f, "%s\"%s\"", n++ ? ", " : ", \"points\": [",
			        ride_point(&mg_results[r]));
	fputs(points && first ? "]}" : "}", f);
}

/* The contact of mass and sprung (M-3.6f): kept or lost (where first, for how long), and
 * the contact force's extremes; no key for the models without one. */
static void json_contact(FILE *f, const struct mg_contact *c)
{
	if (!c->modelled)
		return;
	fprintf(f, "  \"contact\": {\"lost\": %s", c->lost ? "true" : "false");
	if (c->lost) {
		mg_json_field(f, "t", c->t, false);
		mg_json_int(f, "load", c->load, false);
		mg_json_int(f, "car", c->car, false);
		mg_json_field(f, "x", c->x, false);
		mg_json_int(f, "span", c->span, false);
	}
	mg_json_field(f, "lost_time", c->lost_time, false);
	mg_json_field(f, "force_min", c->force_min, false);
	mg_json_field(f, "force_max", c->force_max, false);
	fputs("},\n", f);
}

/* Each car's peaks with their simultaneous values, and its ride comfort. */
static void write_json_cars(FILE *f, const struct mg_scene *sc, const struct mg_summary *sum)
{
	const struct mg_peaks *pk = &sum->peaks;
	fputs("  \"train\": {", f);
	mg_json_int(f, "cars", pk->n_cars, true);
	mg_json_field(f, "car_gap", sc->train.car_gap, false);
	mg_json_field(f, "coupler_stiffness", sc->train.coupler_stiffness, false);
	mg_json_field(f, "coupler_damping", sc->train.coupler_damping, false);
	mg_json_int(f, "worst_car", mg_peaks_worst_car(pk) + 1, false);
	fputs("},\n  \"cars\": [\n", f);
	for (int c = 0; c < pk->n_cars; c++) {
		fprintf(f, "   {\"car\": %d, \"peaks\": {\n", c + 1);
		json_peaks(f, sc, sum, c);
		fputs("    }, \"comfort\": ", f);
		json_rides(f, sc, sum, c, false);
		fprintf(f, "}%s\n", c + 1 < pk->n_cars ? "," : "");
	}
	fputs("  ],\n", f);
}

/* A derived key of the magnets or their controller: only a model with magnets has it. */
static bool magnet_key(const char *key)
{
	static const char *const keys[] = {"kappa0", "inductance", "gamma0",   "kp",
	                                   "ki",     "gap_gain",   "rate_gain"};
	for (int i = 0; i < (int)(sizeof keys / sizeof keys[0]); i++)
		if (strcmp(key, keys[i]) == 0)
			return true;
	return false;
}

/*
 * The summary as JSON (RFC 8259: json.h).  A value that is not finite (a run
 * that diverged) is null; result.nonfinite then says the state became so.
 */
static void write_json(FILE *f, const char *scene_path, const struct mg_scene *sc,
                       const struct mg_derived *d, const struct mg_summary *sum,
                       const struct mg_run_bands *bd, const struct mg_judgement *jd)
{
	const struct mg_event *ev = &sum->event;
	const struct mg_peaks *pk = &sum->peaks;
	int steps = sum->steps;
	fputs("{\n  \"scene\": ", f);
	mg_json_string(f, scene_path ? scene_path : "(defaults)");
	fputs(",\n  \"derived\": {", f);
	const struct mg_girder_band *low = &bd->b[bd->lowest]; /* "girders" has each one's */
	const double derived[] = {
	    low->f1,     d->frame_mass, d->frame_inertia, d->body_mass,  d->body_inertia, d->weight,
	    d->kappa0,   d->inductance, d->gamma0,        d->spacing,    d->kp,           d->ki,
	    d->gap_gain, d->rate_gain,  d->t_end,         low->deck_freq};
	const char *dkey[] = {
	    "f1",       "frame_mass", "frame_inertia", "body_mass", "body_inertia", "weight",
	    "kappa0",   "inductance", "gamma0",        "spacing",   "kp",           "ki",
	    "gap_gain", "rate_gain",  "t_end",         "deck_freq"};
	bool magnets = (mg_model_has(sc) & MG_HAS_MAGNETS) != 0;
	for (int i = 0; i < (int)(sizeof derived / sizeof derived[0]); i++)
		if (magnets || !magnet_key(dkey[i]))
			mg_json_field(f, dkey[i], derived[i], i == 0);
	mg_json_int(f, "steps", d->n_steps, false);
	mg_json_int(f, "deck_modes", low->deck_modes, false);
	fprintf(f, "},\n  \"result\": {\"outcome\": \"%s\"", mg_outcome_name(ev->status));
	mg_json_int(f, "steps", steps, false);
	mg_json_field(f, "t", ev->status == MG_OK ? steps * sc->run.dt : ev->t, false);
	mg_json_int(f, "magnet", ev->magnet, false);
	mg_json_field(f, "x", ev->x, false);
	mg_json_int(f, "span", ev->span, false);
	mg_json_field(f, "speed", sc->run.speed, false);
	/* a state that became non-finite has no unbalance to give: null, and nonfinite says why */
	mg_json_field(f, "unbalance", ev->status == MG_ERR_DIVERGED ? ev->residual : 0.0, false);
	mg_json_int(f, "iterations", ev->iterations, false);
	fprintf(f, ", \"nonfinite\": %s",
	        ev->status == MG_ERR_DIVERGED && ev->nonfinite ? "true" : "false");
	if (sc->run.accel != 0.0 && ev->status == MG_OK) { /* M-1.2: what ended it */
		static const char *const how[] = {"left_route", "stopped", "t_end"};
		fprintf(f, ", \"ended\": {\"how\": \"%s\"", how[d->end]);
		mg_json_field(f, "t", d->t_end, false);
		mg_json_field(f, "x_train_front",
		              mg_run_travel(&sc->run, d->t_end) - sc->run.approach, false);
		mg_json_field(f, "speed", mg_run_speed_at(&sc->run, d->t_end), false);
		fputc('}', f);
	}
	fputs("},\n", f);
	mg_run_json_verdict(f, sc, jd);
	fputs("  \"peaks\": {\n", f);
	json_peaks(f, sc, sum, -1);
	fputs("  },\n", f);
	fputs("  \"comfort\": ", f); /* the first car's */
	json_rides(f, sc, sum, 0, true);
	fputs(",\n", f);
	json_contact(f, &sum->contact);
	write_json_cars(f, sc, sum);
	mg_json_bands(f, sc, bd->b, bd->n);
	fputs(",\n", f);
	fputs("  \"spans\": [\n", f);
	for (int j = 0; j < pk->n_spans; j++)
		json_span(f, sc, sum, j, MG_IN_SPAN);
	fputs("  ],\n  \"supports\": [\n", f); /* moments over them and reactions (M-6.9) */
	for (int j = 0; j <= pk->n_spans; j++)
		json_span(f, sc, sum, j, MG_IN_SUPPORT);
	fputs("  ],\n  \"girder_moments\": [\n", f); /* the largest along each girder, where */
	for (int j = 0; j < pk->n_girders; j++)
		json_span(f, sc, sum, j, MG_IN_GIRDER);
	fputs("  ]\n}\n", f);
}

/* Parse: the options into o; MG_EXIT_OK or a usage error's status (said). */
static int run_parse(int argc, char **argv, struct run_opts *o)
{
	const char *every = NULL, *seeds = NULL, *jobs = NULL;
	const struct mg_opt opts[] = {{.name = "--csv", .what = "a file name", .value = &o->csv},
	                              {.name = "--seeds", .what = "a number", .value = &seeds},
	                              {.name = "--jobs", .what = "a number", .value = &jobs},
	                              {.name = "--json", .what = "a file name", .value = &o->json},
	                              {.name = "--every", .what = "a number", .value = &every},
	                              {.name = "--quiet", .alias = "-q", .flag = &o->quiet},
	                              {.name = "--strict", .flag = &o->strict},
	                              MG_OPT_END};
	if (mg_scan("run", argc, argv, &o->scene, opts, NULL, 0, NULL))
		return MG_EXIT_USAGE;
	if (!o->scene.path) {
		fprintf(stderr, "maglev run: which scene? e.g. maglev run scenes/default.scene\n");
		return MG_EXIT_USAGE;
	}
	if (every) {
		char *end;
		long n = strtol(every, &end, 10);
		if (*end || end == every || n < 1 || n > 1000000) {
			fprintf(stderr,
			        "maglev run: --every: must be a whole number >= 1 (got %s)\n",
			        every);
			return MG_EXIT_USAGE;
		}
		if (!o->csv) {
			fprintf(
			    stderr,
			    "maglev run: --every %s: thins the --csv rows, but there is no --csv\n",
			    every);
			return MG_EXIT_USAGE;
		}
		o->every = (int)n;
	}
	if (seeds && !mg_seeds_parse("run", seeds, &o->seeds))
		return MG_EXIT_USAGE;
	if (jobs && !mg_parse_jobs("run", jobs, &o->jobs))
		return MG_EXIT_USAGE;
	if ((o->csv && strcmp(o->csv, "-") == 0) || (o->json && strcmp(o->json, "-") == 0))
		o->quiet = true; /* standard output holds the file: the summary stays out of it */
	return MG_EXIT_OK;
}

/*
 * Open: both outputs before the run, so that an unwritable path fails at
 * once, and after the handler, so that Ctrl-C removes them.
 */
static int run_open(const struct run_opts *o, struct mg_out *csv, struct mg_out *js)
{
	char err[512];
	mg_catch_interrupts();
	if (o->csv && !mg_out_open(csv, o->csv, err, sizeof err)) {
		fprintf(stderr, "maglev run: %s\n", err);
		return MG_EXIT_IO;
	}
	if (o->json && !mg_out_open(js, o->json, err, sizeof err)) {
		fprintf(stderr, "maglev run: %s\n", err);
		mg_out_close(csv, false, err, sizeof err);
		return MG_EXIT_IO;
	}
	return MG_EXIT_OK;
}

/* The outputs removed, the files as they were. */
static void run_discard(struct mg_out *csv, struct mg_out *js)
{
	char err[512];
	mg_out_close(csv, false, err, sizeof err);
	mg_out_close(js, false, err, sizeof err);
}

/*
 * Compute: the run, its rows into the CSV as they come; MG_EXIT_OK when it
 * ended (completed or as a physical outcome), else the status, said, with
 * the outputs removed.
 */
static int run_compute(const struct run_opts *o, const struct mg_scene *sc, struct mg_out *csv,
                       struct mg_out *js, struct mg_summary *sum, double *wall)
{
	struct csv_writer w = {.f = csv->f,
	                       .scene = sc,
	                       .every = o->every,
	                       .t_digits = mg_decimals(sc->run.dt),
	                       .x_digits = mg_decimals(sc->run.speed * sc->run.dt)};
	double t0 = mg_now_s();
	struct mg_cancel on_interrupt = {interrupted, NULL};
	enum mg_status st = mg_run_cancellable(sc, NULL, write_row, &w, &on_interrupt, sum);
	*wall = mg_now_s() - t0;
	if (w.failed) { /* the commit fails, removes the file and says why */
		char err[512];
		mg_out_close(csv, true, err, sizeof err);
		mg_out_close(js, false, NULL, 0);
		fprintf(stderr, "maglev run: %s; the run stopped at t = %.4f s\n", err,
		        sum->event.t);
		return MG_EXIT_IO;
	}
	if (st == MG_CANCELLED) {
		run_discard(csv, js);
		fprintf(stderr, "maglev run: interrupted at t = %.4f s%s%s%s%s%s\n", sum->event.t,
		        o->csv || o->json ? "; not written: " : "", o->csv ? o->csv : "",
		        o->csv && o->json ? ", " : "", o->json ? o->json : "",
		        o->csv || o->json ? " (left as they were)" : "");
		return MG_EXIT_INTERRUPTED;
	}
	if (st != MG_OK) {
		fprintf(stderr, "maglev run: %s\n", mg_status_str(st));
		run_discard(csv, js);
		return MG_EXIT_IO;
	}
	return MG_EXIT_OK;
}

/* Report and write: the summary, the CSV's footer, the JSON; the exit status of the run. */
static int run_report(const struct run_opts *o, const struct mg_scene *sc,
                      const struct mg_summary *sum, double wall, struct mg_out *csv,
                      struct mg_out *js)
{
	const struct mg_event *ev = &sum->event;
	struct mg_derived d;
	mg_derive(sc, &d);
	struct mg_girder_band *band = mg_bands_of(sc, "run");
	if (!band) {
		run_discard(csv, js);
		return MG_EXIT_IO;
	}
	int n_bands = mg_girder_count(sc);
	struct mg_run_bands bd = {band, n_bands, mg_girder_band_lowest(band, n_bands)};
	int exit_code = mg_outcome_exit(ev->status);
	struct mg_judgement jd;
	mg_criteria_judge(sc, sum, &jd);
	if (o->strict && jd.failed && exit_code == MG_EXIT_OK) {
		exit_code = MG_EXIT_CRITERIA;
		mg_run_say_failed(stderr, &jd); /* why exit 6, under --quiet too */
	}
	char err[512];
	if (!o->quiet) {
		mg_run_print_summary(o->scene.path, sc, &d, sum, wall, &bd);
		mg_run_print_verdict(sc, &jd);
	} else if (ev->status != MG_OK)
		mg_print_outcome(stderr, ev); /* --quiet: stdout stays empty (or the files) */
	if (o->csv)
		csv_footer(csv->f, o, sc, ev, &bd);
	if (o->csv && !mg_out_close(csv, true, err, sizeof err)) {
		fprintf(stderr, "maglev run: %s\n", err);
		exit_code = MG_EXIT_IO;
	}
	if (o->json) {
		write_json(js->f, o->scene.path, sc, &d, sum, &bd, &jd);
		if (!mg_out_close(js, true, err, sizeof err)) {
			fprintf(stderr, "maglev run: %s\n", err);
			exit_code = MG_EXIT_IO;
		}
	}
	free(band);
	return exit_code;
}

int mg_cmd_run(int argc, char **argv)
{
	struct run_opts o = {.every = 1};
	int rc = run_parse(argc, argv, &o);
	struct mg_scene sc;
	if (rc == MG_EXIT_OK)
		rc = mg_load_scene(&o.scene, &sc);
	/* an output that is the scene or its rail being read would destroy it, one over a scene
	 * or a sweep's rows would lose them: refused before the run */
	if (rc == MG_EXIT_OK &&
	    (mg_refuse_outputs("run", o.scene.path, &sc, "--csv", o.csv, "--json", o.json) ||
	     mg_refuse_replacing("run", "--csv", o.csv, false, NULL) ||
	     mg_refuse_replacing("run", "--json", o.json, false, NULL)))
		rc = MG_EXIT_USAGE;
	if (rc == MG_EXIT_OK && o.seeds && !mg_seeds_random("run", &sc))
		rc = MG_EXIT_USAGE;
	struct mg_out csv = {0}, js = {0};
	if (rc == MG_EXIT_OK)
		rc = run_open(&o, &csv, &js);
	if (rc == MG_EXIT_OK && o.seeds) {
		struct mg_seeds_run sr = {.args = &o.scene,
		                          .n = o.seeds,
		                          .jobs = o.jobs,
		                          .every = o.every,
		                          .quiet = o.quiet,
		                          .strict = o.strict,
		                          .csv = &csv,
		                          .json = &js};
		return mg_run_seeds(&sr, &sc);
	}
	struct mg_summary sum;
	double wall = 0.0;
	if (rc == MG_EXIT_OK)
		rc = run_compute(&o, &sc, &csv, &js, &sum, &wall);
	if (rc != MG_EXIT_OK)
		return rc;
	return run_report(&o, &sc, &sum, wall, &csv, &js);
}
