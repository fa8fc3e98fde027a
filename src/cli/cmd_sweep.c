/*
 * maglev sweep: peak responses over a range of one parameter, optionally
 * crossed with a second, run in parallel (maglev merge, cmd_merge.c, joins
 * the shards of a sweep split over a cluster into the file one machine writes).
 */
#include "cli.h"
#include "json.h"
#include "output.h"
#include "params.h"
#include "pool.h"
#include "scene_io.h"
#include "seeds.h"
#include "sweep.h"
#include "sweep_allowed.h"
#include "sweep_file.h"
#include "sweep_resume.h"
#include "sweep_table.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- CSV ---- */

/*
 * The columns.  A train's (cars > 1, the most any run of the sweep has) add
 * the worst car (the largest car-body acceleration: its ride is in the
 * wk and sperling columns) and each car's car-body peak and mid-body W_z.
 */
static void csv_header(FILE *f, const struct mg_axis *ax, int n_axes, const struct mg_scene *sc,
                       int cars, int seeds)
{
	fputs("run", f);
	for (int a = 0; a < n_axes; a++) /* SI, as every other column */
		fprintf(f, ",%s [%s]", ax[a].p->name, ax[a].p->si_unit);
	fputs(",outcome,t_stop [s],event_magnet,event_magnet_x [m],event_span", f);
	if (seeds) /* statistics over each point's rails (sweep_seeds.c) */
		mg_sweep_seeds_header(f, sc, cars);
	else
		mg_sweep_result_header(f, sc, cars); /* results.def, sweep_file.c */
	/* criteria.def, sweep_allowed.c */
	mg_sweep_use_header(f, sc, ax, n_axes);
	fputs(",check\n", f); /* last, whatever columns come before it (sweep_file.h) */
}

static void csv_row(FILE *f, int index, const struct mg_job *point, const struct mg_axis *ax,
                    int n_axes, int cars, int seeds)
{
	/* --seeds: point[0..seeds) are its rails; the outcome is the first cut rail's */
	const struct mg_job *r = seeds ? mg_sweep_seeds_outcome(point, seeds) : point;
	const struct mg_summary *s = &r->sum;
	int dt = mg_decimals(r->scene.run.dt),
	    dx = mg_decimals(r->scene.run.speed * r->scene.run.dt);
	fprintf(f, "%d", index);
	for (int a = 0; a < n_axes; a++) /* the run's own value, in SI */
		fprintf(f, ",%.15g", mg_param_number(&r->scene, ax[a].p));
	const struct mg_event *e = &s->event;
	bool contact = e->status == MG_ERR_CONTACT || e->status == MG_ERR_LOST;
	fprintf(f, ",%s,%.*f,%d,%.*f,%d", mg_outcome_name(e->status), dt,
	        e->status == MG_OK ? s->steps * r->scene.run.dt : e->t, contact ? e->magnet : 0, dx,
	        contact ? e->x : 0.0, contact ? e->span : 0);
	if (seeds) { /* the rails' statistics, the uses of their X_k (sweep_seeds.c) */
		mg_sweep_seeds_cells(f, point, seeds, cars);
		mg_sweep_seeds_use_cells(f, point, seeds);
	} else {
		mg_sweep_result_cells(f, &r->scene, s, cars); /* results.def, sweep_file.c */
		/* criteria.def, sweep_allowed.c */
		mg_sweep_use_cells(f, &r->scene, s);
	}
}

/*
 * The rows in order, as their runs finish (a pool tick): the shard's runs
 * todo[0..n_todo), each either kept from an earlier file (--resume), run in
 * the batch now in the pool (slot[p] >= 0: batch[slot[p]]), or in a later
 * batch (slot[p] == SLOT_LATER: the writer waits there).
 */
enum { SLOT_KEPT = -1, SLOT_LATER = -2 };
struct row_writer {
	FILE *f;
	const int *todo;
	int n_todo, next;        /* next: the first of todo not yet written or passed over */
	const char *const *kept; /* by run index: an earlier file's row (--resume), or NULL */
	int *slot;               /* n_todo */
	const struct mg_job *batch;
	const struct mg_axis *ax;
	int n_axes;
	bool stopped; /* the batch is over: pass over its runs that were stopped */
	bool final;   /* no batch to come: pass over the runs not run */
	bool bar;     /* draw the progress bar (stderr is a terminal) */
	int written, contacts;
	int cars;    /* the most cars of any run: a train's columns */
	int seeds;   /* --seeds N: a point is N jobs of the batch (sweep_seeds.c); 0: one */
	uint64_t id; /* the sweep's: each row's check starts from it (sweep_file.h) */
	/* bytes of whole rows (and the lines before them) in the file; a write failed (a full
	 * disk, a size limit): nothing more is written, the sweep stops, that many are kept */
	long long good;
	bool failed;
	int error;                    /* the failed write's errno */
	const struct mg_file *file;   /* the output (NULL: standard output), for that errno */
	int kept_written;             /* of the rows kept from an earlier file */
	struct mg_sweep_note *note;   /* the rows' watched results (sweep_note.c), or NULL */
	struct mg_sweep_table *table; /* a terminal's table instead of the CSV (sweep_table.c) */
	/* the bar over every batch: runs to do, done before this batch, since when */
	int to_run, ran_before;
	double t0;

	/* the rows' uses (sweep_allowed.c), or NULL */
	struct mg_sweep_answer *answer;
};

/* One row, written whole and flushed.  A write that fails stops the sweep (its runs would
 * be lost): the rows before it are kept (run_and_write). */
static void put_row(struct row_writer *w, const char *text, size_t len)
{
	if (w->failed)
		return;
	/* whole rows reach the file as they finish */
	errno = 0;
	if (!w->table && (fwrite(text, 1, len, w->f) != len || fflush(w->f) != 0 || ferror(w->f))) {
		w->failed = true;
		w->error = w->file && mg_file_error(w->file) ? mg_file_error(w->file) : errno;
		mg_interrupted = -1; /* not a signal: stops the pool as Ctrl-C does */
		return;
	}
	w->good += (long long)len;
	w->written++;
	if (w->note)
		mg_sweep_note_row(w->note, text, len);
	if (w->answer)
		mg_sweep_answer_row(w->answer, text, len);
}

/* A computed row (no newline) with its check and newline, then put_row. */
static bool put_checked(struct row_writer *w, const char *text, size_t len)
{
	char *line = malloc(len + 19);
	if (!line)
		return false;
	memcpy(line, text, len);
	int n = snprintf(line + len, 19, ",%016" PRIx64 "\n", mg_sweep_row_check(w->id, text, len));
	put_row(w, line, len + (size_t)n);
	free(line);
	return true;
}

static void write_rows(const struct mg_pool_progress *progress, void *user)
{
	struct row_writer *w = user;
	if (progress && progress->last)
		w->stopped = true; /* every run that finished, in order; the stopped passed over */
	for (; w->next < w->n_todo; w->next++) {
		int slot = w->slot[w->next];
		if (slot == SLOT_KEPT) {
			const char *row = w->kept[w->todo[w->next]];
			size_t len = strlen(row);
			char *text = malloc(len + 1);
			if (!text)
				break; /* out of memory: the rows stay for the next tick */
			memcpy(text, row, len);
			text[len] = '\n';
			put_row(w, text, len + 1);
			free(text);
			w->kept_written += !w->failed;
			continue;
		}
		if (slot == SLOT_LATER) {
			if (w->final)
				continue;
			break;
		}
		int per = w->seeds ? w->seeds : 1;
		const struct mg_job *r = &w->batch[slot * per];
		bool over = true, done = true; /* every rail of the point's */
		for (int k = 0; k < per; k++) {
			over &= atomic_load(&r[k].over);
			done &= atomic_load(&r[k].done);
		}
		if (!over && !w->stopped)
			break; /* still running: the rows stay in order */
		if (!done)
			continue;
		const struct mg_job *point = r; /* --seeds: its rails */
		if (w->seeds) /* the rail whose outcome the row gives (and the contacts count) */
			r = mg_sweep_seeds_outcome(point, per);
		char *text = NULL;
		size_t len = 0;
		FILE *m = open_memstream(&text, &len);
		if (!m)
			break;
		csv_row(m, w->todo[w->next], point, w->ax, w->n_axes, w->cars, w->seeds);
		fclose(m);
		bool put = put_checked(w, text, len);
		free(text);
		if (!put)
			break; /* out of memory: the row stays for the next tick */
		if (w->table && w->seeds)
			mg_sweep_table_rails(w->table, point, per);
		else if (w->table)
			mg_sweep_table_row(w->table, w->todo[w->next], &r->scene, &r->sum);
		w->contacts += r->sum.event.status == MG_ERR_CONTACT;
	}
	if (w->bar && progress) {
		struct mg_pool_progress all = {
		    w->ran_before + progress->done, w->to_run, mg_now_s() - w->t0,
		    progress->last && w->ran_before + progress->total >= w->to_run};
		mg_progress_bar(&all);
	}
}

/* A long sweep says up front how long (the cost model of docs/model.md sec. 12). */
static void say_estimate(double seconds, int n_runs, int jobs, bool file)
{
	int threads = mg_pool_threads(jobs, n_runs);
	double wall = seconds / threads;
	if (wall < 10.0)
		return;
	fprintf(stderr, "maglev sweep: %d runs, about %.0f %s on %d thread%s (estimated%s)\n",
	        n_runs,
	        wall < 120    ? wall
	        : wall < 7200 ? wall / 60
	                      : wall / 3600,
	        wall < 120    ? "s"
	        : wall < 7200 ? "min"
	                      : "h",
	        threads, threads == 1 ? "" : "s",
	        file ? "; Ctrl-C keeps the finished rows" : "; no --csv: Ctrl-C keeps nothing");
}

static void usage(void)
{
	fprintf(
	    stderr,
	    "usage: maglev sweep SCENE [--set k=v ...] (--speed FROM:TO:STEP | --over "
	    "section.key=FROM:TO:STEP[UNIT]) [--over ...]\n"
	    "                    [--seeds N] [--jobs N] [--shard K/N] [--csv FILE [--resume | "
	    "--overwrite]] "
	    "[--json FILE] [--hold-gains] [--quiet]\n"
	    "  --speed 100:700:10    is --over run.speed=100:700:10 km/h\n"
	    "  a second --over crosses the first (first slow, second fast)\n"
	    "  --shard K/N           run only runs i with i %% N == K-1 (join with "
	    "maglev merge)\n"
	    "  --hold-gains          the base scene's auto controller gains for every point\n"
	    "  --json FILE           the allowed value, the failing bands and each point's uses\n");
}

/* What a sweep was asked: the scene, the axes, the shard, the output. */
struct sweep_args {
	struct mg_scene_args scene;
	struct mg_axis ax[2];
	int n_axes, jobs, shard_k, shard_n;
	int seeds; /* --seeds N: each point on N rails, its row their statistics (M-9.8) */
	const char *csv_path, *json_path;
	bool quiet, resume, overwrite; /* --overwrite: replace an earlier sweep's file */
	bool hold; /* --hold-gains: the base scene's auto gains for every point (M-5.3) */
	struct mg_scene unheld; /* --hold-gains: the base scene before its gains were held */
};

/* argv into *a: the options (one scanner), then the axes in their order (the first the
 * slow one), --jobs and --shard.  An exit code, MG_EXIT_OK to go on. */
static int parse_args(int argc, char **argv, struct sweep_args *a)
{
	const char *jobs_text = NULL, *shard = NULL, *seeds = NULL, *spec_of[2];
	char kind[2]; /* 's': --speed (km/h unless said), 'o': --over */
	int n_specs = 0;
	const struct mg_opt opts[] = {
	    {.name = "--speed",
	     .what = "FROM:TO:STEP in km/h",
	     .list = spec_of,
	     .count = &n_specs,
	     .max = 2,
	     .tags = kind,
	     .tag = 's'},
	    {.name = "--over",
	     .what = "section.key=FROM:TO:STEP[UNIT]",
	     .list = spec_of,
	     .count = &n_specs,
	     .max = 2,
	     .tags = kind,
	     .tag = 'o'},
	    {.name = "--jobs", .what = "a number", .value = &jobs_text},
	    {.name = "--seeds", .what = "a number", .value = &seeds},
	    {.name = "--shard", .what = "K/N", .value = &shard},
	    {.name = "--csv", .what = "a file name", .value = &a->csv_path},
	    {.name = "--json", .what = "a file name", .value = &a->json_path},
	    {.name = "--resume", .flag = &a->resume},
	    {.name = "--overwrite", .flag = &a->overwrite},
	    {.name = "--hold-gains", .flag = &a->hold},
	    {.name = "--quiet", .alias = "-q", .flag = &a->quiet},
	    MG_OPT_END};
	a->shard_k = a->shard_n = 1;
	if (mg_scan("sweep", argc, argv, &a->scene, opts, NULL, 0, NULL))
		return MG_EXIT_USAGE;
	for (; a->n_axes < n_specs; a->n_axes++) {
		char spec[256];
		snprintf(spec, sizeof spec, "%s%s", kind[a->n_axes] == 's' ? "run.speed=" : "",
		         spec_of[a->n_axes]);
		if (!mg_axis_parse("sweep", spec, &a->ax[a->n_axes]))
			return MG_EXIT_USAGE;
		if (a->n_axes == 1 && a->ax[1].p == a->ax[0].p) {
			fprintf(stderr, "maglev sweep: %s is swept twice\n", a->ax[0].p->name);
			return MG_EXIT_USAGE;
		}
	}
	if (!a->scene.path || a->n_axes == 0) {
		usage();
		return MG_EXIT_USAGE;
	}
	if (a->resume && !a->csv_path) {
		fprintf(stderr, "maglev sweep: --resume needs --csv FILE: the file to continue\n");
		return MG_EXIT_USAGE;
	}
	if (a->resume && a->overwrite) {
		fprintf(stderr, "maglev sweep: --resume continues the file, --overwrite replaces "
		                "it: give one\n");
		return MG_EXIT_USAGE;
	}
	if (a->json_path && shard) {
		fprintf(stderr, "maglev sweep: --json is of the whole sweep: not with --shard\n");
		return MG_EXIT_USAGE;
	}
	if (jobs_text && !mg_parse_jobs("sweep", jobs_text, &a->jobs))
		return MG_EXIT_USAGE;
	if (seeds && !mg_seeds_parse("sweep", seeds, &a->seeds))
		return MG_EXIT_USAGE;
	char extra;
	if (shard && (sscanf(shard, "%d/%d%c", &a->shard_k, &a->shard_n, &extra) != 2 ||
	              a->shard_n < 1 || a->shard_k < 1 || a->shard_k > a->shard_n)) {
		fprintf(stderr, "maglev sweep: --shard K/N needs 1 <= K <= N (got %s)\n", shard);
		return MG_EXIT_USAGE;
	}
	return MG_EXIT_OK;
}

/* Grid point i: the base scene with the axes set, in *r; false (and, if say, why on stderr)
 * if it is not a valid scene. */
static bool make_point(const struct sweep_args *a, const struct mg_scene *base, int i,
                       struct mg_scene *r, bool say)
{
	*r = *base;
	int at[2] = {a->n_axes > 1 ? i / a->ax[1].n : i, a->n_axes > 1 ? i % a->ax[1].n : 0};
	bool ok = true;
	for (int k = 0; k < a->n_axes; k++) {
		char why[256];
		const struct mg_axis *ax = &a->ax[k];
		double v = mg_axis_value(ax, at[k]);
		if (!mg_axis_set(r, ax, v, why, sizeof why)) {
			if (say)
				fprintf(stderr, "maglev sweep: run %d: %s = %.15g %s: %s\n", i,
				        ax->p->name, v, strcmp(ax->unit, "1") ? ax->unit : "", why);
			ok = false;
		}
	}
	struct mg_problem pr[4];
	int np = ok ? mg_scene_check(r, pr, 4) : 0;
	for (int k = 0; say && k < np && k < 4; k++)
		fprintf(stderr, "maglev sweep: run %d: %s: %s\n", i, pr[k].key, pr[k].message);
	return ok && np == 0;
}

/* What the whole grid holds, for the header and the footer. */
struct grid {
	int n_runs, cars;          /* the most cars of any run: a train's columns */
	double speed_lo, speed_hi; /* m/s */
	int *todo, n_todo;         /* this shard's runs */
	double *cost;              /* n_todo: each run's estimated seconds */
};

/* Every point set and checked before any run (errors first, all of them), none kept: the
 * shard's runs, the most cars, the speeds.  Returns the number of invalid points. */
static int check_points(const struct sweep_args *a, const struct mg_scene *base, struct grid *g)
{
	int bad = 0;
	g->n_todo = 0;
	g->cars = 1;
	g->speed_lo = INFINITY;
	g->speed_hi = -INFINITY;
	struct mg_scene sc;
	for (int i = 0; i < g->n_runs; i++) {
		bool ok = make_point(a, base, i, &sc, true);
		bad += !ok;
		g->cars = sc.train.cars > g->cars ? sc.train.cars : g->cars;
		double v_lo = sc.run.speed, v_hi = sc.run.speed;
		if (ok && sc.run.accel != 0.0) { /* M-1.2: the speeds a run passes through */
			struct mg_derived d;
			mg_derive(&sc, &d);
			double v_end = mg_run_speed_at(&sc.run, d.t_end);
			v_lo = fmin(v_lo, v_end);
			v_hi = fmax(v_hi, v_end);
		}
		g->speed_lo = fmin(g->speed_lo, v_lo);
		g->speed_hi = fmax(g->speed_hi, v_hi);
		if ((i - a->shard_k + 1) % a->shard_n == 0) {
			g->cost[g->n_todo] = ok ? mg_scene_cost(&sc).seconds : 0.0;
			g->todo[g->n_todo++] = i;
		}
	}
	return bad;
}

/* The sweep's id: of the resolved scene and the grid, and the rails of a point (--seeds). */
static uint64_t sweep_id(const struct sweep_args *a, const struct mg_scene *base)
{
	return mg_sweep_seeds_id(mg_sweep_id(base, a->ax, a->n_axes), a->seeds);
}

/* The identity line before the rows (sweep_file.h): the resolved scene and the grid by
 * hash, then the axes, the scene's path and the overrides as given. */
static void write_ident(FILE *f, const struct sweep_args *a, const struct mg_scene *base,
                        const struct grid *g)
{
	fprintf(f, MG_SWEEP_IDENT "%d shard=%d/%d id=%016" PRIx64 " params=%016" PRIx64, g->n_runs,
	        a->shard_k, a->shard_n, sweep_id(a, base), mg_sweep_params(base));
	for (int k = 0; k < a->n_axes; k++) {
		char spec[192];
		mg_axis_spec(&a->ax[k], spec, sizeof spec);
		fprintf(f, " over=%s", spec);
	}
	if (a->seeds) /* each point's rails: irregularity.seed s .. s + N - 1 */
		fprintf(f, " seeds=%d", a->seeds);
	fputs(" scene=", f);
	mg_comment_text(f, a->scene.path);          /* one line, whatever the path holds */
	for (int i = 0; i < a->scene.n_sets; i++) { /* what else the runs share */
		fputs(" set=", f);
		mg_comment_text(f, a->scene.sets[i]);
	}
	fputc('\n', f);
}

/* --hold-gains: the gains every point was given (the base scene's, M-5.3) */
static void write_held(FILE *f, const struct mg_scene *base)
{
	const struct mg_controller *c = &base->controller;
	fprintf(f, "# hold-gains: controller.kp=%.10g controller.ki=%.10g", c->kp, c->ki);
	if (c->law == MG_LAW_FLUX_GAP)
		fprintf(f, " controller.gap_gain=%.10g controller.rate_gain=%.10g", c->gap_gain,
		        c->rate_gain);
	fputs(" (SI; the base scene's gains, held for every point: M-5.3)\n", f);
}

/* The '#' lines after the rows: their number, the reference speeds inside the range, the
 * held gains, the criteria and the sweep's answer (a whole sweep's: sweep_allowed.c) and the
 * notes (a swept key that changes no response: sweep_note.c). */
static void write_end(FILE *f, const struct sweep_args *a, const struct mg_scene *base,
                      const struct grid *g, int rows, const struct mg_note_line *notes, int n_notes,
                      const struct mg_sweep_answer *answer)
{
	fprintf(f, MG_SWEEP_END "%d\n", rows);
	const struct mg_param *speed = mg_param_sweep_key();
	if (a->ax[0].p == speed || (a->n_axes > 1 && a->ax[1].p == speed))
		mg_sweep_reference_lines(f, base, g->speed_lo, g->speed_hi);
	char coarse[1024];
	if (mg_sweep_coarse_refs(base, a->ax, a->n_axes, coarse, sizeof coarse) > 0)
		fprintf(f, "# " MG_COARSE_TEXT "%s; refine the step there\n", coarse);
	if (a->hold)
		write_held(f, base);
	mg_sweep_criteria_lines(f, base, a->ax, a->n_axes);
	if (answer)
		mg_sweep_answer_write(f, answer, a->ax, a->n_axes);
	for (int k = 0; k < n_notes; k++) {
		char text[512];
		mg_note_text(&notes[k], text, sizeof text);
		fprintf(f, "# note: %s\n", text);
	}
}

/* A coarse step over a reference speed (M-9.9) said on stderr, before the table's answer;
 * not when the CSV, which has the line, is standard output. */
static void say_coarse(const struct sweep_args *a, const struct mg_scene *base, bool tabled,
                       bool failed)
{
	char coarse[1024];
	bool to_stdout = !tabled && (!a->csv_path || strcmp(a->csv_path, "-") == 0);
	if (!failed && !mg_interrupted && !to_stdout &&
	    mg_sweep_coarse_refs(base, a->ax, a->n_axes, coarse, sizeof coarse) > 0) {
		char text[1200];
		snprintf(text, sizeof text, MG_COARSE_TEXT "%s; refine the step there", coarse);
		mg_note_stderr("maglev sweep: note:", text);
	}
}

/* The notes of a whole sweep (every run of one shard-less sweep written): how many. */
static int find_notes(const struct sweep_args *a, const struct mg_scene *base,
                      const struct row_writer *rw, struct mg_note_line *notes)
{
	if (!rw->note || rw->failed || mg_interrupted || a->shard_n > 1)
		return 0;
	return mg_sweep_note_find(rw->note, a->ax, a->n_axes, base, a->hold ? &a->unheld : NULL,
	                          notes);
}

/* The resume reader's view of this sweep: its swept values of run i as a row writes them. */
struct point_values {
	const struct sweep_args *a;
	const struct mg_scene *base;
};

static void row_values(int i, char *buf, size_t len, void *user)
{
	const struct point_values *pv = user;
	struct mg_scene sc;
	make_point(pv->a, pv->base, i, &sc, false);
	size_t at = 0;
	buf[0] = '\0';
	for (int k = 0; k < pv->a->n_axes && at < len; k++)
		at += (size_t)snprintf(buf + at, len - at, ",%.15g",
		                       mg_param_number(&sc, pv->a->ax[k].p));
}

/* The header line as csv_header() writes it, without its newline (malloc'd; NULL: no memory). */
static char *header_text(const struct sweep_args *a, const struct mg_scene *base, int cars)
{
	char *text = NULL;
	size_t len = 0;
	FILE *m = open_memstream(&text, &len);
	if (!m)
		return NULL;
	csv_header(m, a->ax, a->n_axes, base, cars, a->seeds);
	fclose(m);
	if (len > 0 && text[len - 1] == '\n')
		text[len - 1] = '\0';
	return text;
}

/* --resume: the earlier file's rows into *kept (none if there is no file).  An exit code. */
static int read_kept(const struct sweep_args *a, const struct mg_scene *base, const struct grid *g,
                     struct mg_resume *kept)
{
	memset(kept, 0, sizeof *kept);
	if (!a->resume)
		return MG_EXIT_OK;
	char *header = header_text(a, base, g->cars);
	struct point_values pv = {a, base};
	struct mg_resume_want want = {.header = header,
	                              .fields = header ? mg_sweep_fields(header) : 0,
	                              .n_runs = g->n_runs,
	                              .shard_k = a->shard_k,
	                              .shard_n = a->shard_n,
	                              .id = sweep_id(a, base),
	                              .params = mg_sweep_params(base),
	                              .values = row_values,
	                              .user = &pv};
	bool missing = false;
	bool ok = header && mg_resume_read(kept, a->csv_path, &want, &missing);
	free(header);
	if (!ok)
		return MG_EXIT_USAGE;
	if (missing && !a->quiet)
		fprintf(stderr, "maglev sweep: --resume: %s does not exist yet: every run is run\n",
		        a->csv_path);
	return MG_EXIT_OK;
}

/* The next batch: up to cap of the runs still to run, their scenes set, their slots given. */
static int fill_batch(const struct sweep_args *a, const struct mg_scene *base, const struct grid *g,
                      struct row_writer *w, struct mg_job *batch, int cap, int *from)
{
	int m = 0, per = a->seeds ? a->seeds : 1;
	for (; *from < g->n_todo && m < cap; (*from)++) {
		if (w->slot[*from] != SLOT_LATER)
			continue;
		struct mg_job *j = &batch[m * per];
		memset(j, 0, sizeof *j);
		make_point(a, base, g->todo[*from], &j->scene, false); /* checked before */
		for (int k = 1; k < per; k++) { /* --seeds: the point's rails */
			memset(&j[k], 0, sizeof j[k]);
			j[k].scene = j->scene;
			j[k].scene.irregularity.seed = j->scene.irregularity.seed + (uint64_t)k;
		}
		w->slot[*from] = m++;
	}
	return m;
}

/* The header and the identity line (before the first row: a file cut anywhere says whose),
 * flushed; their bytes, or -1 if they could not be written. */
static long long write_top(FILE *f, const struct sweep_args *a, const struct mg_scene *base,
                           const struct grid *g)
{
	char *text = NULL;
	size_t len = 0;
	FILE *m = open_memstream(&text, &len);
	if (!m)
		return -1;
	csv_header(m, a->ax, a->n_axes, base, g->cars, a->seeds);
	write_ident(m, a, base, g);
	fclose(m);
	bool ok = fwrite(text, 1, len, f) == len && fflush(f) == 0;
	free(text);
	return ok ? (long long)len : -1;
}

/*
 * A write failed (a full disk, a file size limit): the whole rows written before it are
 * kept as the file (resumable, as after Ctrl-C) if they are at least the rows an earlier
 * file held, else the earlier file is left as it was.  Exit 1 either way.
 */
static int keep_after_failure(const struct sweep_args *a, struct mg_out *out,
                              const struct row_writer *rw, const struct mg_resume *kept)
{
	const char *path = a->csv_path;
	int e = path && mg_file_error(&out->file) ? mg_file_error(&out->file) : rw->error;
	const char *why = strerror(e ? e : EIO);
	if (!path) { /* standard output: what reached it is there */
		fprintf(stderr,
		        "maglev sweep: standard output: write failed: %s after %d of %d rows\n",
		        why, rw->written, rw->n_todo);
		return MG_EXIT_IO;
	}
	/* every row of the earlier file rewritten: the new file replaces it; else it is left
	 * beside it, where --resume finds it (PATH.tmp.PID.N of a process gone) */
	bool replace = rw->kept_written == kept->kept;
	char err[512];
	if (rw->written == 0) {
		mg_out_close(out, false, err, sizeof err);
		fprintf(stderr, "maglev sweep: %s: write failed: %s before any row (%s)\n", path,
		        why, out->file.replacing ? "the file is as it was" : "nothing written");
		return MG_EXIT_IO;
	}
	if (!mg_file_keep_prefix(&out->file, rw->good, replace, err, sizeof err)) {
		fprintf(stderr, "maglev sweep: %s: write failed: %s; %s\n", path, why, err);
		return MG_EXIT_IO;
	}
	if (replace)
		mg_resume_remove_leftovers(kept); /* every row they held is in the file */
	fprintf(stderr,
	        "maglev sweep: %s: write failed: %s after %d of %d rows: the %d whole rows are "
	        "kept%s%s (maglev sweep ... --resume continues it)\n",
	        path, why, rw->written, rw->n_todo, rw->written, replace ? "" : " in ",
	        replace ? "" : out->file.tmp);
	return MG_EXIT_IO;
}

/* The shard's points: which are kept (SLOT_KEPT) and which to run; the runs' count and cost. */
static int *plan_slots(const struct grid *g, const struct mg_resume *kept, int *to_run,
                       double *seconds)
{
	int *slot = malloc(sizeof(int) * (size_t)(g->n_todo > 0 ? g->n_todo : 1));
	*to_run = 0;
	*seconds = 0.0;
	for (int p = 0; slot && p < g->n_todo; p++) {
		bool have = kept->row && kept->row[g->todo[p]];
		slot[p] = have ? SLOT_KEPT : SLOT_LATER;
		*to_run += !have;
		*seconds += have ? 0.0 : g->cost[p];
	}
	return slot;
}

/* The runs in batches of cap, each batch's rows written as they finish; the threads used. */
static int run_batches(const struct sweep_args *a, const struct mg_scene *base,
                       const struct grid *g, struct row_writer *rw, struct mg_job *batch, int cap)
{
	int from = 0, used = 1, per = a->seeds ? a->seeds : 1;
	for (;;) {
		rw->stopped = false;
		int m = fill_batch(a, base, g, rw, batch, cap, &from);
		if (m == 0 || mg_interrupted)
			break;
		m *= per; /* --seeds: every rail of every point of the batch on the pool */
		used = mg_pool_run(batch, NULL, m, a->jobs, &mg_interrupted, write_rows, rw);
		for (int j = 0; j < m; j++)
			rw->ran_before += atomic_load(&batch[j].done);
		if (mg_interrupted)
			break;
	}
	/* the kept rows after the last run (interrupted: every kept row, the runs not run left out)
	 */
	rw->stopped = rw->final = true;
	write_rows(NULL, rw);
	return used;
}

/* After the rows: the file closed (or kept whole after a failure) and how it went said. */
static int finish_sweep(const struct sweep_args *a, struct mg_out *out, struct row_writer *rw,
                        const struct grid *g, const struct mg_resume *kept, int used, double wall)
{
	char err[512];
	const char *path = a->csv_path;
	if (rw->failed || (path && ferror(rw->f)))
		return keep_after_failure(a, out, rw, kept);
	if (path && !mg_out_close(out, true, err, sizeof err)) {
		fprintf(stderr, "maglev sweep: %s\n", err);
		return MG_EXIT_IO; /* the file is as it was */
	}
	if (path)
		mg_resume_remove_leftovers(kept); /* their rows are in the file now */
	if (!path)
		fflush(stdout); /* the rows before the message */
	if (mg_interrupted) {
		if (path)
			fprintf(
			    stderr,
			    "maglev sweep: interrupted: %d of %d runs finished and written to %s "
			    "(maglev sweep ... --resume continues it)\n",
			    rw->written, g->n_todo, path);
		else /* no file: --resume has nothing to continue */
			fprintf(
			    stderr,
			    "maglev sweep: interrupted: %d of %d runs %s; nothing was kept: give "
			    "--csv FILE to keep rows, then --resume continues\n",
			    rw->written, g->n_todo,
			    rw->table ? "shown" : "written to standard output");
		return MG_EXIT_INTERRUPTED;
	}
	if (!a->quiet) {
		fprintf(stderr,
		        "maglev sweep: %d runs (%d ended in contact) in %.2f s on %d thread%s",
		        rw->written - kept->kept, rw->contacts, wall, used, used == 1 ? "" : "s");
		if (a->seeds) /* a row: its point's rails */
			fprintf(stderr, ", each of %d rails", a->seeds);
		if (kept->kept)
			fprintf(stderr, ", %d rows kept from %s", kept->kept, path);
		fputc('\n', stderr);
	}
	return MG_EXIT_OK;
}

/* --json FILE: the sweep's answer (sweep_allowed.c) of a whole sweep.  An exit code. */
static int write_json(const struct sweep_args *a, const struct mg_scene *base,
                      const struct mg_sweep_answer *answer)
{
	char err[512];
	if (!answer || !mg_sweep_answer_whole(answer)) {
		fprintf(stderr,
		        "maglev sweep: %s: not written: the sweep's rows are not all there\n",
		        a->json_path);
		return MG_EXIT_IO;
	}
	if (!mg_sweep_answer_json(a->json_path, answer, a->ax, a->n_axes, base, err, sizeof err)) {
		fprintf(stderr, "maglev sweep: %s\n", err);
		return MG_EXIT_IO;
	}
	return MG_EXIT_OK;
}

/*
 * Runs the shard's points that are not kept, in batches of a bounded size
 * (the memory of a sweep does not grow with its runs), the rows written in
 * order as they finish, then the footer; closes the file and says how it
 * went.  An exit code.
 */
static int run_and_write(const struct sweep_args *a, const struct mg_scene *base,
                         const struct grid *g, const struct mg_resume *kept)
{
	char err[512];
	struct mg_out out = {0};
	FILE *f = stdout;
	int to_run;
	double seconds;
	int *slot = plan_slots(g, kept, &to_run, &seconds);
	int per = a->seeds ? a->seeds : 1; /* --seeds: a point's rails, jobs side by side */
	int threads = mg_pool_threads(a->jobs, to_run * per);
	int cap = (32 * threads + per - 1) / per; /* points of ~32 jobs a thread: ~2.6 MB */
	cap = to_run < cap ? to_run : cap;
	struct mg_job *batch = calloc((size_t)(cap > 0 ? cap : 1) * (size_t)per, sizeof *batch);
	if (!slot || !batch) {
		free(slot);
		free(batch);
		fprintf(stderr, "maglev sweep: out of memory\n");
		return MG_EXIT_IO;
	}
	if (!a->quiet)
		say_estimate(seconds * per, to_run * per, a->jobs, a->csv_path != NULL);
	mg_catch_interrupts(); /* before the file exists, so that Ctrl-C never leaves it behind */
	signal(SIGXFSZ, SIG_IGN); /* a file size limit: a failed write (EFBIG), rows kept */
	if (a->csv_path) {
		if (!mg_out_open(&out, a->csv_path, err, sizeof err)) {
			fprintf(stderr, "maglev sweep: %s\n", err);
			free(slot);
			free(batch);
			return MG_EXIT_IO;
		}
		f = out.f;
	}
	/* the header is the first line (numpy's genfromtxt takes it for the names); the rows
	 * follow as their runs finish, in order, each flushed whole (a second Ctrl-C keeps
	 * them: mg_file_keep_on_signal) */
	struct mg_sweep_table table;
	bool tabled = mg_sweep_table_wanted(a->csv_path);
	if (tabled)
		mg_sweep_table_start(&table, f, a->ax, a->n_axes, base, a->scene.path, g->n_runs,
		                     a->seeds, !a->quiet && isatty(STDERR_FILENO));
	long long good = tabled ? 0 : write_top(f, a, base, g);
	if (a->csv_path)
		mg_file_keep_on_signal(&out.file);
	struct row_writer rw = {.f = f,
	                        .todo = g->todo,
	                        .n_todo = g->n_todo,
	                        .kept = (const char *const *)kept->row,
	                        .slot = slot,
	                        .batch = batch,
	                        .ax = a->ax,
	                        .n_axes = a->n_axes,
	                        .cars = g->cars,
	                        .seeds = a->seeds,
	                        .id = sweep_id(a, base),
	                        .good = good > 0 ? good : 0,
	                        .file = a->csv_path ? &out.file : NULL,
	                        .failed = good < 0,
	                        .error = good < 0 ? errno : 0,
	                        .bar = !a->quiet && isatty(STDERR_FILENO),
	                        .to_run = to_run,
	                        .table = tabled ? &table : NULL,
	                        .t0 = mg_now_s()};
	if (rw.failed)
		mg_interrupted = -1; /* the header did not reach the file: nothing is run */
	rw.to_run *= per;            /* --seeds: the bar counts every rail */
	struct mg_sweep_note *note = calloc(1, sizeof *note);
	char *header = header_text(a, base, g->cars);
	if (note && mg_sweep_note_init(note, header, g->n_runs))
		rw.note = note;
	int columns = header ? mg_sweep_fields(header) : 0;
	struct mg_sweep_answer answer;
	if (mg_sweep_answer_init(&answer, header, a->n_axes, g->n_runs))
		rw.answer = &answer;
	free(header);
	int used = run_batches(a, base, g, &rw, batch, cap);
	mg_progress_clear(); /* interrupted: what follows on a line of its own, not after the bar */
	double wall = mg_now_s() - rw.t0;
	struct mg_note_line notes[2];
	int n_notes = find_notes(a, base, &rw, notes);
	say_coarse(a, base, tabled, rw.failed);
	if (tabled)
		mg_sweep_table_end(&table, columns, rw.answer);
	else if (!rw.failed)
		write_end(f, a, base, g, rw.written, notes, n_notes, rw.answer);
	int rc = finish_sweep(a, &out, &rw, g, kept, used, wall);
	if (rc == MG_EXIT_OK && a->json_path)
		rc = write_json(a, base, rw.answer);
	if (rw.answer)
		mg_sweep_answer_free(rw.answer);
	for (int k = 0; k < n_notes && rc == MG_EXIT_OK; k++) { /* even with --quiet */
		char text[512];
		mg_note_text(&notes[k], text, sizeof text);
		mg_note_stderr("maglev sweep: note:", text);
	}
	if (note)
		mg_sweep_note_free(note);
	free(note);
	free(slot);
	free(batch);
	return rc;
}

int mg_cmd_sweep(int argc, char **argv)
{
	struct sweep_args a = {0};
	int code = parse_args(argc, argv, &a);
	if (code)
		return code;
	struct mg_scene base;
	code = mg_load_scene(&a.scene, &base);
	if (code)
		return code;
	if (a.seeds && !mg_seeds_random("sweep", &base))
		return MG_EXIT_USAGE;
	/* M-5.3: resolved once on the base scene, explicit in every point (and in params=) */
	a.unheld = base;
	if (a.hold && mg_hold_gains(&base) == 0 && !a.quiet)
		fprintf(stderr, "maglev sweep: --hold-gains: the scene's gains are not auto: "
		                "every point has them already\n");
	long total = (long)a.ax[0].n * (a.n_axes > 1 ? a.ax[1].n : 1);
	if (total > MG_SWEEP_MAX_RUNS) {
		fprintf(stderr, "maglev sweep: %ld runs is too many (at most %d)\n", total,
		        MG_SWEEP_MAX_RUNS);
		return MG_EXIT_USAGE;
	}
	struct grid g = {.n_runs = (int)total};
	g.todo = calloc((size_t)total, sizeof *g.todo);
	g.cost = calloc((size_t)total, sizeof *g.cost);
	struct mg_resume kept = {0};
	int bad = 0;
	if (!g.todo || !g.cost) {
		fprintf(stderr, "maglev sweep: out of memory\n");
		code = MG_EXIT_IO;
	} else if ((bad = check_points(&a, &base, &g)) > 0) {
		fprintf(stderr, "maglev sweep: %d of %d points are not valid scenes\n", bad,
		        g.n_runs);
		code = MG_EXIT_USAGE;
	} else if (mg_refuse_outputs("sweep", a.scene.path, &base, "--csv", a.csv_path, "--json",
	                             a.json_path) ||
	           mg_refuse_replacing("sweep", "--csv", a.csv_path, a.resume || a.overwrite,
	                               "--resume continues it, --overwrite replaces it") ||
	           mg_refuse_replacing("sweep", "--json", a.json_path, a.overwrite,
	                               "choose another file (--overwrite replaces it)")) {
		code = MG_EXIT_USAGE;
	} else if (!mg_out_probe("sweep", a.json_path)) { /* found now, not after every run */
		code = MG_EXIT_IO;
	} else if ((code = read_kept(&a, &base, &g, &kept)) == MG_EXIT_OK) {
		code = run_and_write(&a, &base, &g, &kept);
	}
	mg_resume_free(&kept);
	free(g.todo);
	free(g.cost);
	return code;
}
