/* The explorer's background work (jobs.h). */
#include "jobs.h"

#include "params.h"
#include "scene_io.h"
#include "term.h"
#include "units.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

/* Samples kept per run: more than any plot has dots; longer runs are decimated. */
enum { MAX_SAMPLES = 20000 };
/* The worker publishes peaks and wakes the UI at most this often (s). */
#define PUBLISH_EVERY 0.030
/* The frame rate of the explorer's background render (maglev render --fps). */
enum { RENDER_FPS = 30 };

struct channel_info channel_info[CH_COUNT];

/* The explorer's channels are the table's live rows: as many as enum channel names. */
enum {
	N_LIVE = 0
#define MG_CHANNEL(id, name, symbol, label, si, show, per, peak, format, flags, get)               \
	+!!((flags)&MG_CH_LIVE)
#include "channels.def"
#undef MG_CHANNEL
};
_Static_assert((int)N_LIVE == (int)CH_COUNT,
               "enum channel must name every MG_CH_LIVE row of channels.def");

void channels_init(void)
{
	int n = 0;
	for (int c = 0; c < MG_CH_COUNT && n < CH_COUNT; c++) {
		const struct mg_channel *ch = &mg_channels[c];
		if (!(ch->flags & MG_CH_LIVE))
			continue;
		struct mg_unit u;
		double scale = mg_unit_parse(ch->show_unit, &u, NULL, 0) == 0 ? u.den / u.num : 1.0;
		channel_info[n++] = (struct channel_info){
		    ch->id, ch->symbol, ch->label, ch->show_unit, scale, ch->peak == MG_PEAK_MIN};
	}
}

/* ---- runs ---- */

struct tui_run *run_create(const struct mg_scene *scene, int id, int car)
{
	struct tui_run *r = calloc(1, sizeof *r);
	if (!r)
		return NULL;
	r->id = id;
	r->car = car < 0 ? 0 : car >= scene->train.cars ? scene->train.cars - 1 : car;
	r->scene = *scene;
	mg_derive(scene, &r->derived);
	int steps = r->derived.n_steps + 1;
	r->stride = (steps + MAX_SAMPLES - 1) / MAX_SAMPLES;
	if (r->stride < 1)
		r->stride = 1;
	r->cap = steps / r->stride + 2;
	r->s = malloc((size_t)r->cap * sizeof *r->s);
	/* pictures at 60 a simulated second (smoother than a video), at most MAX_PICTURES: each
	 * is a profile of PIC_POINTS deflections, which on girders costs a mode shape each */
	r->pic_every = (steps + MAX_PICTURES - 1) / MAX_PICTURES;
	int per_60th = (int)lround(1.0 / (60.0 * scene->run.dt));
	if (r->pic_every < per_60th)
		r->pic_every = per_60th;
	if (r->pic_every < 1)
		r->pic_every = 1;
	r->pic_cap = steps / r->pic_every + 2;
	r->pic = malloc((size_t)r->pic_cap * sizeof *r->pic);
	/* from the train's rear at the start (on run.approach) to its front at the end */
	double lo = -scene->run.approach - r->derived.train_length,
	       hi = r->derived.route + r->derived.train_length;
	r->pic_x0 = lo;
	r->pic_dx = (hi - lo) / (PIC_POINTS - 1);
	if (!r->s || !r->pic) {
		free(r->s);
		free(r->pic);
		free(r);
		return NULL;
	}
	pthread_mutex_init(&r->lock, NULL);
	mg_peaks_init(&r->live.peaks, scene);
	atomic_init(&r->n, 0);
	atomic_init(&r->n_pic, 0);
	atomic_init(&r->state, RUN_RUNNING);
	atomic_init(&r->preparing, true);
	return r;
}

void run_destroy(struct tui_run *r)
{
	if (!r)
		return;
	pthread_mutex_destroy(&r->lock);
	free(r->s);
	free(r->pic);
	free(r);
}

void run_read_live(struct tui_run *r, struct run_live *out)
{
	pthread_mutex_lock(&r->lock);
	*out = r->live;
	pthread_mutex_unlock(&r->lock);
}

/* What the worker keeps while it runs. */
struct worker {
	struct runner *rn;
	struct tui_run *r;
	struct run_live live; /* private; copied to r->live when published */
	double last_publish, pace_origin, t_origin;
	int step;
};

static void publish(struct worker *w)
{
	pthread_mutex_lock(&w->r->lock);
	w->r->live = w->live;
	pthread_mutex_unlock(&w->r->lock);
	w->last_publish = mg_now_s();
	term_wake();
}

static void offer(struct ch_peak *p, double v, bool minimum, const struct sample *s)
{
	bool better = minimum ? v < p->v : fabs(v) > fabs(p->v);
	if (!p->set || better)
		*p = (struct ch_peak){.v = v, .t = s->t, .x = s->x, .span = s->span, .set = true};
}

/* The live channels of the run's car (channels.def's MG_PER_CAR rows take it as i). */
static void take_sample(const struct mg_sim *sim, int car, struct sample *s)
{
	const struct mg_frame *f = mg_sim_frame(sim);
	s->t = f->t;
	s->x = f->x_front;
	for (int c = 0; c < CH_COUNT; c++)
		s->v[c] = mg_channel_value(channel_info[c].id, sim, car);
	s->span = mg_sim_span_under(sim, car);
}

/* The crossing now, for the elevation view. */
static void take_picture(const struct mg_sim *sim, const struct tui_run *r, struct picture *p)
{
	const struct mg_frame *f = mg_sim_frame(sim);
	p->t = f->t;
	p->x = f->x_front;
	for (int i = 0; i < PIC_POINTS; i++) {
		double u;
		mg_sim_deflection(sim, r->pic_x0 + i * r->pic_dx, &u, NULL);
		p->u[i] = (float)u;
	}
	for (int c = 0; c < f->cars && c < MG_MAX_CARS; c++) {
		p->car[c][0] = (float)f->car[c].frame[0];
		p->car[c][1] = (float)f->car[c].frame_pitch[0];
		p->car[c][2] = (float)f->car[c].body[0];
		p->car[c][3] = (float)f->car[c].body_pitch[0];
	}
	double h0 = r->scene.vehicle.gap;
	for (int k = 0; k < f->magnets && k < MG_MAX_LOADS; k++) {
		double g = 64.0 * f->gap[k] / h0;
		p->gap[k] = (unsigned char)(g < 0.0 ? 0.0 : g > 255.0 ? 255.0 : g);
	}
}

static const double pace_factor[PACE_COUNT] = {0.0, 1.0, 0.1};

static bool on_step(const struct mg_sim *sim, void *user)
{
	struct worker *w = user;
	struct tui_run *r = w->r;
	struct sample s;
	atomic_store(&r->preparing, false);
	take_sample(sim, r->car, &s);
	mg_peaks_update(&w->live.peaks, sim);
	for (int c = 0; c < CH_COUNT; c++)
		offer(&w->live.ch[c], s.v[c], channel_info[c].minimum, &s);
	w->live.steps = w->step;
	w->live.t = s.t;
	w->live.x = s.x;
	int n = atomic_load_explicit(&r->n, memory_order_relaxed);
	if (w->step % r->stride == 0 && n < r->cap) {
		r->s[n] = s;
		atomic_store_explicit(&r->n, n + 1, memory_order_release);
		if (n == 1)
			r->first_sample = mg_now_s();
	}
	int np = atomic_load_explicit(&r->n_pic, memory_order_relaxed);
	bool last = w->step >= r->derived.n_steps; /* the end is always pictured */
	if ((w->step % r->pic_every == 0 || last) && np < r->pic_cap) {
		take_picture(sim, r, &r->pic[np]);
		atomic_store_explicit(&r->n_pic, np + 1, memory_order_release);
	}
	w->step++;
	double now = mg_now_s();
	if (w->step == 2 || now - w->last_publish >= PUBLISH_EVERY)
		publish(w);
	struct runner *rn = w->rn;
	if (atomic_load(&rn->paused)) {
		atomic_store(&r->state, RUN_PAUSED);
		publish(w);
		double t_paused = mg_now_s();
		pthread_mutex_lock(&rn->m);
		while (atomic_load(&rn->paused) && !atomic_load(&r->cancel))
			pthread_cond_wait(&rn->cv, &rn->m);
		pthread_mutex_unlock(&rn->m);
		w->pace_origin += mg_now_s() - t_paused;
		atomic_store(&r->state, RUN_RUNNING);
	}
	/* pacing: simulated time t shows after t / factor s of wall clock */
	int pace = atomic_load(&rn->pace);
	double factor = pace_factor[pace >= 0 && pace < PACE_COUNT ? pace : 0];
	if (factor > 0.0) {
		double due = w->pace_origin + (s.t - w->t_origin) / factor;
		while (!atomic_load(&r->cancel) && mg_now_s() < due) {
			double left = fmin(due - mg_now_s(), 0.02);
			if (left > 0) {
				struct timespec ts = {0, (long)(left * 1e9)};
				nanosleep(&ts, NULL);
			}
		}
	} else {
		w->pace_origin = now;
		w->t_origin = s.t;
	}
	return !atomic_load(&r->cancel);
}

/*
 * Workers yield to the UI thread: on Linux the nice value is per thread and
 * inherited by the threads it creates (the sweep's pool), so a keystroke is
 * answered at once even with every core busy.
 */
static void yield_to_ui(int nice)
{
	if (setpriority(PRIO_PROCESS, 0, nice) != 0) {
		/* not permitted or not per-thread here: the threads run at the UI's priority */
	}
}

/* The run's "stop", for its set-up (struct mg_cancel, rail_store_get). */
static bool run_cancelled(void *user)
{
	return atomic_load(&((struct tui_run *)user)->cancel);
}

static bool run_stop(void *user, double done)
{
	(void)done;
	return run_cancelled(user);
}

static void *run_thread(void *arg)
{
	struct tui_run *r = arg;
	struct runner *rn = r->runner;
	yield_to_ui(5);
	struct worker w = {.rn = rn, .r = r, .pace_origin = mg_now_s()};
	mg_peaks_init(&w.live.peaks, &r->scene);
	r->started = mg_now_s();
	enum mg_status st;
	const struct mg_rail *rail = rail_store_get(&rn->rails, &r->scene, run_cancelled, r, &st);
	if (rail) {
		struct mg_cancel cancel = {run_stop, r};
		st = mg_run_cancellable(&r->scene, rail, on_step, &w, &cancel, &r->sum);
		rail_store_put(&rn->rails, rail);
	} else {
		memset(&r->sum, 0, sizeof r->sum);
		r->sum.event.status = st;
	}
	r->wall = mg_now_s() - r->started;
	r->status = st;
	publish(&w);
	atomic_store(&r->state, st == MG_OK          ? RUN_DONE
	                        : st == MG_CANCELLED ? RUN_CANCELLED
	                                             : RUN_FAILED);
	term_wake();
	return NULL;
}

void runner_init(struct runner *rn)
{
	memset(rn, 0, sizeof *rn);
	rail_store_init(&rn->rails);
	pthread_mutex_init(&rn->m, NULL);
	pthread_cond_init(&rn->cv, NULL);
}

static bool run_going(struct tui_run *r)
{
	int st = atomic_load(&r->state);
	return st == RUN_RUNNING || st == RUN_PAUSED;
}

static void ask_to_stop(struct runner *rn, struct tui_run *r)
{
	pthread_mutex_lock(&rn->m);
	atomic_store(&r->cancel, true);
	pthread_cond_broadcast(&rn->cv);
	pthread_mutex_unlock(&rn->m);
}

static void join(struct tui_run *r)
{
	if (r->joinable) {
		pthread_join(r->thread, NULL);
		r->joinable = false;
	}
}

void runner_reap(struct runner *rn)
{
	int k = 0;
	for (int i = 0; i < rn->n_retired; i++) {
		struct tui_run *r = rn->retired[i];
		if (run_going(r)) {
			rn->retired[k] = r;
			rn->destroy[k++] = rn->destroy[i];
			continue;
		}
		join(r);
		if (rn->destroy[i])
			run_destroy(r);
	}
	rn->n_retired = k;
}

void runner_finish(struct runner *rn)
{
	rail_store_close(&rn->rails); /* every synthesis and every wait for one stops */
	if (rn->run) {
		ask_to_stop(rn, rn->run);
		join(rn->run);
	}
	for (int i = 0; i < rn->n_retired; i++) {
		ask_to_stop(rn, rn->retired[i]);
		join(rn->retired[i]);
		if (rn->destroy[i])
			run_destroy(rn->retired[i]);
	}
	rn->n_retired = 0;
	rn->run = NULL;
	rail_store_finish(&rn->rails);
	pthread_cond_destroy(&rn->cv);
	pthread_mutex_destroy(&rn->m);
}

void runner_cancel(struct runner *rn)
{
	if (rn->run)
		ask_to_stop(rn, rn->run);
}

int runner_start(struct runner *rn, struct tui_run *r, bool drop_old)
{
	struct tui_run *old = rn->run;
	runner_reap(rn);
	if (old && run_going(old) && rn->n_retired < 32) {
		ask_to_stop(rn, old);
		rn->retired[rn->n_retired] = old;
		rn->destroy[rn->n_retired++] = drop_old;
	} else if (old) {
		ask_to_stop(rn, old);
		join(old); /* ended already, or no room to keep it aside */
		if (drop_old)
			run_destroy(old);
	}
	runner_set_paused(rn, false);
	r->runner = rn;
	rn->run = r;
	if (pthread_create(&r->thread, NULL, run_thread, r) != 0) {
		atomic_store(&r->state, RUN_FAILED);
		r->status = MG_ERR_NOMEM;
		return -1;
	}
	r->joinable = true;
	return 0;
}

void runner_set_paused(struct runner *rn, bool paused)
{
	pthread_mutex_lock(&rn->m);
	atomic_store(&rn->paused, paused);
	pthread_cond_broadcast(&rn->cv);
	pthread_mutex_unlock(&rn->m);
}

bool runner_busy(struct runner *rn)
{
	return rn->run && run_going(rn->run);
}

/* ---- sweep ---- */

void sweep_init(struct sweep *sw)
{
	memset(sw, 0, sizeof *sw);
	sw->from = 100;
	sw->to = 700;
	sw->step = 10;
}

static void *sweep_thread(void *arg)
{
	struct sweep_pool *p = arg;
	yield_to_ui(10);
	mg_pool_run(p->jobs, NULL, p->n, 0, &p->stop, NULL, NULL);
	p->wall = mg_now_s() - p->started;
	atomic_store(&p->finished, true);
	term_wake();
	return NULL;
}

static void pool_free(struct sweep_pool *p)
{
	if (!p)
		return;
	p->stop = 1;
	pthread_join(p->thread, NULL);
	free(p->jobs);
	free(p->speed);
	free(p->value2);
	free(p->cell);
	free(p);
}

void sweep_stop(struct sweep *sw)
{
	if (sw->pool)
		sw->pool->stop = 1;
}

void sweep_reap(struct sweep *sw)
{
	int k = 0;
	for (int i = 0; i < sw->n_retired; i++)
		if (atomic_load(&sw->retired[i]->finished))
			pool_free(sw->retired[i]);
		else
			sw->retired[k++] = sw->retired[i];
	sw->n_retired = k;
}

void sweep_finish(struct sweep *sw)
{
	for (int i = 0; i < sw->n_retired; i++)
		pool_free(sw->retired[i]);
	sw->n_retired = 0;
	pool_free(sw->pool);
	sw->pool = NULL;
	sw->jobs = NULL;
	sw->speed = NULL;
	sw->value2 = NULL;
	sw->cell = NULL;
	sw->n = 0;
}

double sweep_wall(const struct sweep *sw)
{
	if (!sw->pool)
		return 0.0;
	return atomic_load(&sw->pool->finished) ? sw->pool->wall : mg_now_s() - sw->pool->started;
}

/* The current pool goes aside, stopping, or is freed if it has ended. */
static void retire(struct sweep *sw)
{
	struct sweep_pool *p = sw->pool;
	sw->pool = NULL;
	sw->jobs = NULL;
	sw->speed = NULL;
	sw->value2 = NULL;
	sw->cell = NULL;
	sw->n = 0;
	if (!p)
		return;
	p->stop = 1;
	sweep_reap(sw);
	if (!atomic_load(&p->finished) && sw->n_retired < 16)
		sw->retired[sw->n_retired++] = p;
	else
		pool_free(p);
}

/* The count of values in from:to:step, or 0 when the range is empty or past max. */
static int range_count(double from, double to, double step, int max)
{
	double span = (to - from) / step;
	if (!(step > 0) || !(span >= -1e-9) || span > max)
		return 0;
	return (int)floor(span + 1e-9) + 1;
}

static const char *shown_unit(const struct mg_param *par)
{
	return strcmp(par->show_unit, "1") ? par->show_unit : "";
}

/* The scene with key = value (its shown unit); -1 where the value is not one the key takes. */
static int set_value(struct mg_scene *s, const struct mg_param *par, double value)
{
	char text[64], err[256];
	snprintf(text, sizeof text, "%.15g %s", value, shown_unit(par));
	return mg_param_set_text(s, par, text, err, sizeof err);
}

/* The runs of the grid (one key: a row) into p; the count made, or -1 with why. */
static int make_runs(struct sweep *sw, struct sweep_pool *p, const struct mg_scene *scene,
                     const struct mg_param *par, char *why, size_t len)
{
	int n = sw->n1 * sw->n2;
	p->jobs = calloc((size_t)n, sizeof *p->jobs);
	p->speed = calloc((size_t)n, sizeof *p->speed);
	p->value2 = calloc((size_t)n, sizeof *p->value2);
	p->cell = calloc((size_t)n, sizeof *p->cell);
	if (!p->jobs || !p->speed || !p->value2 || !p->cell) {
		snprintf(why, len, "out of memory for %d runs", n);
		return -1;
	}
	int m = 0;
	for (int i2 = 0; i2 < sw->n2; i2++)
		for (int i1 = 0; i1 < sw->n1; i1++) {
			double v = sw->from + i1 * sw->step, v2 = sw->from2 + i2 * sw->step2;
			struct mg_scene s = *scene;
			struct mg_problem pr[1];
			p->cell[i1 + sw->n1 * i2] = -1;
			if (set_value(&s, par, v) != 0 ||
			    (sw->key2 && set_value(&s, sw->key2, v2) != 0) ||
			    mg_scene_check(&s, pr, 1))
				continue; /* outside a key's range: not a run */
			p->jobs[m].scene = s;
			atomic_init(&p->jobs[m].done, false);
			p->speed[m] = v;
			p->value2[m] = v2;
			p->cell[i1 + sw->n1 * i2] = m++;
		}
	return m;
}

/* The reference speeds of a speed sweep, and every family's first order. */
static void find_refs(struct sweep *sw, const struct mg_scene *scene, const struct sweep_pool *p)
{
	sw->n_refs = 0;
	sw->n_first = 0;
	if (sw->key && !(sw->key->flags & MG_P_SWEEP))
		return;
	sw->n_refs = mg_resonance_speeds(scene, p->speed[0] / 3.6, p->speed[p->n - 1] / 3.6,
	                                 sw->refs, (int)(sizeof sw->refs / sizeof sw->refs[0]));
	/* in or out of the range: what a rise without a peak meets */
	struct mg_resonance all[256];
	int na = mg_resonance_speeds(scene, 0.0, 1e4, all, 256);
	for (int i = 0; i < na && sw->n_first < 16; i++)
		if (all[i].order == 1)
			sw->first[sw->n_first++] = all[i];
}

int sweep_start(struct sweep *sw, const struct mg_scene *scene, double from, double to, double step,
                char *why, size_t len)
{
	retire(sw);
	sw->from = from;
	sw->to = to;
	sw->step = step;
	const struct mg_param *par = sw->key ? sw->key : mg_param_sweep_key();
	sw->n1 = range_count(from, to, step, 2000);
	sw->n2 = sw->key2 ? range_count(sw->from2, sw->to2, sw->step2, 2000) : 1;
	if (sw->n1 == 0 || sw->n2 == 0 || sw->n1 * sw->n2 > 2000) {
		if (sw->n1 == 0 || !sw->key2)
			snprintf(why, len,
			         "the range %g:%g:%g %s is empty or has more than 2000 runs", from,
			         to, step, shown_unit(par));
		else
			snprintf(why, len,
			         "%d x %d runs: the ranges are empty or make more than 2000",
			         sw->n1, sw->n2);
		return -1;
	}
	sw->cur1 = sw->cur1 < sw->n1 ? sw->cur1 : sw->n1 / 2;
	sw->cur2 = sw->cur2 < sw->n2 ? sw->cur2 : sw->n2 / 2;
	struct sweep_pool *p = calloc(1, sizeof *p);
	if (!p) {
		snprintf(why, len, "out of memory");
		return -1;
	}
	int m = make_runs(sw, p, scene, par, why, len);
	if (m < 0)
		goto fail;
	p->n = m;
	if (m == 0) {
		snprintf(why, len, "no value in %g:%g:%g %s is a valid %s%s", from, to, step,
		         shown_unit(par), par->name, sw->key2 ? " (with the second key)" : "");
		goto fail;
	}
	find_refs(sw, scene, p);
	atomic_init(&p->finished, false);
	p->started = sw->started = mg_now_s();
	if (pthread_create(&p->thread, NULL, sweep_thread, p) != 0) {
		snprintf(why, len, "cannot start a thread");
		goto fail;
	}
	sw->pool = p;
	sw->jobs = p->jobs;
	sw->speed = p->speed;
	sw->value2 = p->value2;
	sw->cell = p->cell;
	sw->n = m;
	return 0;
fail:
	free(p->jobs);
	free(p->speed);
	free(p->value2);
	free(p->cell);
	free(p);
	return -1;
}

int sweep_done_count(const struct sweep *sw)
{
	int n = 0;
	for (int i = 0; i < sw->n; i++)
		n += atomic_load(&sw->jobs[i].done);
	return n;
}

bool sweep_busy(const struct sweep *sw)
{
	return sw->pool && !atomic_load(&sw->pool->finished);
}

/* ---- tune ---- */

static bool tune_cancelled(void *user, double done)
{
	(void)done;
	return atomic_load(&((struct tune_job *)user)->cancel);
}

static void *tune_thread(void *arg)
{
	struct tune_job *tj = arg;
	struct mg_cancel cancel = {tune_cancelled, tj};
	tj->st_poles = mg_tune_by_poles(&tj->scene, &tj->poles);
	tj->st_sim = mg_tune_by_simulation_cancellable(&tj->scene, &tj->sim, &cancel);
	atomic_store(&tj->finished, true);
	term_wake();
	return NULL;
}

/* ---- the loop of view 5 ---- */

static void *loop_thread(void *arg)
{
	struct loop_job *lj = arg;
	struct mg_loop one = {1, lj->flexible, 1}, all = {MG_LOOP_ALL, lj->flexible, 1};
	double re[LOOP_POINTS], im[LOOP_POINTS];
	for (int i = 0; i < LOOP_POINTS; i++)
		lj->f[i] = 0.01 * pow(1e5, (double)i / (LOOP_POINTS - 1)); /* 0.01 .. 1000 Hz */
	lj->st = mg_open_loop(&lj->scene, &one, lj->f, LOOP_POINTS, re, im);
	mg_unwrap_phase(re, im, LOOP_POINTS, lj->phase);
	for (int i = 0; i < LOOP_POINTS; i++)
		lj->gain_db[i] = 20.0 * log10(hypot(re[i], im[i]));
	if (lj->st == MG_OK)
		lj->st = mg_loop_margins(&lj->scene, &one, &lj->one);
	if (lj->st == MG_OK)
		lj->st = mg_loop_margins(&lj->scene, &all, &lj->all);
	lj->n = mg_loop_size(&lj->scene, &one);
	free(lj->re);
	free(lj->im);
	lj->re = malloc(sizeof(double) * LOCUS_GAINS * (size_t)lj->n);
	lj->im = malloc(sizeof(double) * LOCUS_GAINS * (size_t)lj->n);
	for (int g = 0; g < LOCUS_GAINS; g++)
		lj->gains[g] = pow(10.0, -2.0 + 4.0 * g / (LOCUS_GAINS - 1));
	if (lj->st == MG_OK && (!lj->re || !lj->im))
		lj->st = MG_ERR_NOMEM;
	if (lj->st == MG_OK && lj->locus_gain == 0)
		lj->st =
		    mg_loop_locus(&lj->scene, lj->flexible, lj->gains, LOCUS_GAINS, lj->re, lj->im);
	else if (lj->st ==
	         MG_OK) { /* one gain alone: the closed loop of the scene with it scaled */
		struct mg_derived d;
		mg_derive(&lj->scene, &d);
		const double nominal[5] = {0.0, d.kp, d.ki, d.gap_gain, d.rate_gain};
		double unit_gain = 1.0;
		for (int g = 0; g < LOCUS_GAINS && lj->st == MG_OK; g++) {
			struct mg_scene s = lj->scene;
			s.controller.kp =
			    d.kp; /* every gain resolved, then the chosen one scaled */
			s.controller.ki = d.ki;
			s.controller.gap_gain = d.gap_gain;
			s.controller.rate_gain = d.rate_gain;
			double *field[5] = {NULL, &s.controller.kp, &s.controller.ki,
			                    &s.controller.gap_gain, &s.controller.rate_gain};
			*field[lj->locus_gain] = lj->gains[g] * nominal[lj->locus_gain];
			lj->st =
			    mg_loop_locus(&s, lj->flexible, &unit_gain, 1,
			                  lj->re + (size_t)g * lj->n, lj->im + (size_t)g * lj->n);
		}
	}
	/* where the rightmost pole crosses the axis, nearest the nominal gain */
	lj->cross = NAN;
	double right[LOCUS_GAINS];
	for (int g = 0; lj->st == MG_OK && g < LOCUS_GAINS; g++) {
		right[g] = -INFINITY;
		for (int i = 0; i < lj->n; i++)
			right[g] = fmax(right[g], lj->re[(size_t)g * lj->n + i]);
	}
	for (int k = 0; lj->st == MG_OK && k < LOCUS_GAINS / 2 && isnan(lj->cross); k++)
		for (int dir = 1; dir >= -1 && isnan(lj->cross); dir -= 2) {
			int a = LOCUS_GAINS / 2 + dir * k, b = a + dir;
			if (b < 0 || b >= LOCUS_GAINS || (right[a] < 0.0) == (right[b] < 0.0))
				continue;
			double f =
			    right[a] / (right[a] - right[b]); /* log-linear between the two */
			lj->cross = lj->gains[a] * pow(lj->gains[b] / lj->gains[a], f);
		}
	atomic_store(&lj->finished, true);
	term_wake();
	return NULL;
}

const char *loop_gain_name(int i)
{
	static const char *const name[] = {"every loop", "Kp", "Ki", "a_p", "a_d"};
	return name[i >= 0 && i < 5 ? i : 0];
}

int loop_start(struct loop_job *lj, const struct mg_scene *scene, bool flexible, int locus_gain)
{
	loop_join(lj);
	lj->scene = *scene;
	lj->flexible = flexible;
	lj->locus_gain = locus_gain;
	atomic_store(&lj->finished, false);
	if (pthread_create(&lj->thread, NULL, loop_thread, lj) != 0)
		return -1;
	lj->joinable = true;
	return 0;
}

void loop_join(struct loop_job *lj)
{
	if (lj->joinable)
		pthread_join(lj->thread, NULL);
	lj->joinable = false;
}

void loop_free(struct loop_job *lj)
{
	loop_join(lj);
	free(lj->re);
	free(lj->im);
	lj->re = lj->im = NULL;
}

int tune_start(struct tune_job *tj, const struct mg_scene *scene)
{
	tune_join(tj);
	memset(&tj->poles, 0, sizeof tj->poles);
	memset(&tj->sim, 0, sizeof tj->sim);
	tj->scene = *scene;
	atomic_store(&tj->finished, false);
	atomic_store(&tj->cancel, false);
	if (pthread_create(&tj->thread, NULL, tune_thread, tj) != 0)
		return -1;
	tj->joinable = true;
	return 0;
}

void tune_join(struct tune_job *tj)
{
	if (tj->joinable) {
		pthread_join(tj->thread, NULL);
		tj->joinable = false;
	}
}

void tune_stop(struct tune_job *tj)
{
	atomic_store(&tj->cancel, true);
}

/* ---- render ---- */

void render_init(struct render_job *rj)
{
	memset(rj, 0, sizeof *rj);
	rj->fd = -1;
}

bool render_busy(const struct render_job *rj)
{
	return rj->pid > 0;
}

int render_start(struct render_job *rj, const char *exe, const struct mg_scene *scene,
                 const char *out_dir, const char *view, char *why, size_t len)
{
	if (render_busy(rj)) {
		snprintf(why, len, "a render is already running");
		return -1;
	}
	/* the renderer writes into an existing folder */
	if (mkdir(out_dir, 0777) != 0 && errno != EEXIST) {
		snprintf(why, len, "cannot make the folder %s: %s", out_dir, strerror(errno));
		return -1;
	}
	const char *tmpdir = getenv("TMPDIR");
	snprintf(rj->scene_tmp, sizeof rj->scene_tmp, "%s/maglev-render-XXXXXX.scene",
	         tmpdir && *tmpdir ? tmpdir : "/tmp");
	int tfd = mkstemps(rj->scene_tmp, 6);
	if (tfd < 0) {
		snprintf(why, len, "cannot make a temporary scene: %s", strerror(errno));
		return -1;
	}
	FILE *f = fdopen(tfd, "w");
	if (!f || mg_scene_write_stream(f, scene) != 0) {
		snprintf(why, len, "cannot write the temporary scene %s", rj->scene_tmp);
		if (f)
			fclose(f);
		else
			close(tfd);
		unlink(rj->scene_tmp);
		return -1;
	}
	fclose(f);
	int p[2];
	if (pipe(p) != 0) {
		snprintf(why, len, "cannot make a pipe: %s", strerror(errno));
		unlink(rj->scene_tmp);
		return -1;
	}
	fcntl(p[0], F_SETFD, FD_CLOEXEC);
	posix_spawn_file_actions_t fa;
	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
	posix_spawn_file_actions_adddup2(&fa, p[1], 1);
	posix_spawn_file_actions_adddup2(&fa, p[1], 2);
	posix_spawn_file_actions_addclose(&fa, p[1]);
	posix_spawnattr_t at;
	posix_spawnattr_init(&at);
	/* its own process group: the terminal's Ctrl-C is ours to handle */
	posix_spawnattr_setpgroup(&at, 0);
	sigset_t def;
	sigemptyset(&def);
	sigaddset(&def, SIGINT);
	sigaddset(&def, SIGTERM);
	sigaddset(&def, SIGHUP);
	sigaddset(&def, SIGPIPE);
	posix_spawnattr_setsigdefault(&at, &def);
	posix_spawnattr_setflags(&at, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
	snprintf(rj->out_dir, sizeof rj->out_dir, "%s", out_dir);
	/* the frames of an earlier render into the folder are replaced (the prompt says so) */
	char fps[16];
	snprintf(fps, sizeof fps, "%d", RENDER_FPS);
	snprintf(rj->view, sizeof rj->view, "%s", view);
	rj->video[0] = '\0';
	char *argv[] = {(char *)exe, "render", rj->scene_tmp, "--out",       rj->out_dir, "--fps",
	                fps,         "--view", rj->view,      "--overwrite", NULL};
	pid_t pid;
	int rc = posix_spawn(&pid, exe, &fa, &at, argv, environ);
	posix_spawn_file_actions_destroy(&fa);
	posix_spawnattr_destroy(&at);
	close(p[1]);
	if (rc != 0) {
		snprintf(why, len, "cannot start %s render: %s", exe, strerror(rc));
		close(p[0]);
		unlink(rj->scene_tmp);
		return -1;
	}
	fcntl(p[0], F_SETFL, fcntl(p[0], F_GETFL) | O_NONBLOCK);
	rj->pid = pid;
	rj->fd = p[0];
	rj->line[0] = '\0';
	rj->blen = 0;
	rj->saw_unknown = false;
	rj->ended = false;
	rj->started = mg_now_s();
	rj->frames = 0;
	rj->counted = 0;
	struct mg_derived d;
	mg_derive(scene, &d);
	rj->frames_due = (int)floor(d.t_end * RENDER_FPS) + 1;
	return 0;
}

/* Keeps the last complete line (a '\r' ends a progress line too). */
static void take_output(struct render_job *rj, const char *data, size_t n)
{
	for (size_t i = 0; i < n; i++) {
		char c = data[i];
		if (c == '\n' || c == '\r') {
			if (rj->blen) {
				rj->buf[rj->blen] = '\0';
				str_copy(rj->line, sizeof rj->line, rj->buf);
				if (strncmp(rj->buf, "video: ", 7) == 0)
					str_copy(rj->video, sizeof rj->video, rj->buf + 7);
				if (strstr(rj->buf, "unknown command"))
					rj->saw_unknown = true;
			}
			rj->blen = 0;
		} else if (rj->blen + 1 < sizeof rj->buf) {
			rj->buf[rj->blen++] = (char)((unsigned char)c < 0x20 ? ' ' : c);
		}
	}
}

static void reap(struct render_job *rj, int options)
{
	int status;
	pid_t r = waitpid(rj->pid, &status, options);
	if (r == rj->pid) {
		rj->exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
		rj->pid = 0;
		rj->ended = true;
		rj->wall = mg_now_s() - rj->started;
		unlink(rj->scene_tmp);
	}
}

static int count_frames(const char *dir)
{
	DIR *d = opendir(dir);
	if (!d)
		return 0;
	int n = 0;
	for (struct dirent *e; (e = readdir(d));)
		n += strncmp(e->d_name, "frame_", 6) == 0 && strstr(e->d_name, ".png") != NULL;
	closedir(d);
	return n;
}

bool render_poll(struct render_job *rj)
{
	bool was_running = rj->pid > 0, changed = false;
	if (rj->pid > 0 && mg_now_s() - rj->counted > 0.5) {
		rj->frames = count_frames(rj->out_dir);
		rj->counted = mg_now_s();
	}
	if (rj->fd >= 0) {
		char data[4096];
		for (;;) {
			ssize_t n = read(rj->fd, data, sizeof data);
			if (n > 0) {
				take_output(rj, data, (size_t)n);
				changed = true;
			} else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
				take_output(rj, "\n", 1);
				close(rj->fd);
				rj->fd = -1;
				changed = true;
				break;
			} else {
				break;
			}
		}
	}
	if (rj->pid > 0 && rj->fd < 0)
		reap(rj, 0);
	if (was_running && rj->ended)
		rj->frames = count_frames(rj->out_dir);
	(void)changed;
	return was_running && rj->ended;
}

void render_stop(struct render_job *rj)
{
	if (rj->pid > 0) {
		kill(rj->pid, SIGTERM);
		/* it keeps its whole frames and ends; one inside a long set-up (a rich rail) may
		 * not see the signal for a while, and the explorer does not wait for it */
		double due = mg_now_s() + RENDER_STOP_GRACE;
		reap(rj, WNOHANG);
		while (rj->pid > 0 && mg_now_s() < due) {
			struct timespec ts = {0, 5000000L};
			nanosleep(&ts, NULL);
			reap(rj, WNOHANG);
		}
		if (rj->pid > 0) {
			kill(rj->pid, SIGKILL);
			reap(rj, 0);
		}
	}
	if (rj->fd >= 0) {
		close(rj->fd);
		rj->fd = -1;
	}
}
